"""Track irregularities along the arc length: read from a survey file or generated from a PSD.

Four channels, each a function of the arc length ``s`` [m] of :mod:`trambogie.track` and
given in its track frame (x along the track, y to the left, z up), SI units:

- ``alignment`` [m]: lateral deviation of the track centre line (mean of the two rails'
  lateral deviations), positive to the left (+y);
- ``level`` [m]: vertical deviation of the centre line (mean of the rails' vertical
  deviations), positive up (+z);
- ``cross_level`` [m]: height of the left rail minus the height of the right rail, over the
  rail-centre distance (a deviation from the design cant, not the cant itself);
- ``gauge`` [m]: deviation of the track gauge from its nominal value, positive wider.

The channel names follow EN 13848-1 (alignment, longitudinal level, cross level, track gauge);
the signs are ours.  Each rail's deviation in the track frame (what the contact adds to the
rail's nominal position, :meth:`Irregularities.rail_deviations`) is

    left rail:  lateral = alignment + gauge/2,   vertical = level + cross_level/2
    right rail: lateral = alignment - gauge/2,   vertical = level - cross_level/2.

Sources
-------
:func:`read_irregularities` reads CSV or Parquet files with the columns ``s`` (strictly
increasing, uniformly spaced) and any of the four channels (missing channels are zero);
every problem raises :class:`~trambogie.params.ParameterError` naming the file, the line or
row and the column.

:func:`generate` synthesises a stationary Gaussian-like realisation from a one-sided power
spectral density S(Ω) [m²/(rad/m)] of the spatial angular frequency Ω = 2π/λ [rad/m]
(variance σ² = ∫₀^∞ S dΩ) by a sum of cosines with deterministic amplitudes and random
phases (Shinozuka & Jan 1972), evaluated with an inverse FFT: the frequencies are the
harmonics Ω_k = 2π k / L of the generated length L inside the wavelength band, and

    x(s) = Σ_k sqrt(2 S(Ω_k) ΔΩ) cos(Ω_k s + φ_k),   ΔΩ = 2π/L,   φ_k ~ U[0, 2π),

so the realisation is L-periodic, its periodogram over L equals S(Ω_k) at every harmonic, and
its variance over L equals Σ_k S(Ω_k) ΔΩ exactly (the midpoint rule of ∫ S dΩ over the band).
The phases of each channel come from their own stream of ``numpy.random.SeedSequence(seed)``:
the same seed gives the same track.

Spectra (:data:`SPECTRA`)
-------------------------
ERRI / ORE B176 "low" and "high" levels (ORE B176 RP1, 1989; the form and constants used in
the European literature, e.g. for the "German" low/high disturbance spectra), Ω in rad/m,
S in m²/(rad/m), Ω_c = 0.8246, Ω_r = 0.0206, Ω_s = 0.4380 rad/m, b = 0.75 m (half the
rail-centre distance):

    S_alignment = A_a Ω_c² / ((Ω² + Ω_r²)(Ω² + Ω_c²))
    S_level     = A_v Ω_c² / ((Ω² + Ω_r²)(Ω² + Ω_c²))
    S_cross     = (A_v / b²) Ω_c² Ω² / ((Ω² + Ω_r²)(Ω² + Ω_c²)(Ω² + Ω_s²))   [rad²/(rad/m)]
    S_gauge     = A_g Ω_c² Ω² / ((Ω² + Ω_r²)(Ω² + Ω_c²)(Ω² + Ω_s²))

    low:  A_a = 2.119e-7, A_v = 4.032e-7, A_g = 5.32e-8  m·rad
    high: A_a = 6.125e-7, A_v = 1.080e-6, A_g = 1.032e-7 m·rad

S_cross is the spectrum of the cross-level *angle* (height difference / 2b); our channel is the
height difference, so it is multiplied by (2b)².

FRA track classes 1-6 (US Federal Railroad Administration; Hamid & Yang's analyses of
FRA track geometry, FRA report 1983, in the metric form with k = 0.25 used e.g. in Zhai,
*Vehicle-Track Coupled Dynamics*), Ω in rad/m, A in cm²·rad/m, S in cm²/(rad/m)
(converted to m² here), Ω_c = 0.8245 rad/m:

    S_level     = k A_v Ω_c² / (Ω² (Ω² + Ω_c²))
    S_alignment = k A_a Ω_c² / (Ω² (Ω² + Ω_c²))
    S_cross = S_gauge = 4 k A_v Ω_c² / ((Ω² + Ω_c²)(Ω² + Ω_s²))

    class       1       2       3       4       5       6
    A_v     1.2107  1.0181  0.6816  0.5376  0.2095  0.0339
    A_a     3.3634  1.2107  0.4128  0.3027  0.0762  0.0339
    Ω_s     0.6046  0.9308  0.8520  1.1312  0.8209  0.4380

(class 6 is the best track).  The FRA level and alignment spectra grow as Ω⁻⁴ at long
wavelengths: the wavelength band is what makes their variance finite.

Evaluation
----------
:class:`Irregularities` holds the channels on a uniform grid and a not-a-knot cubic spline
through them (C², exact at the samples); :meth:`Irregularities.evaluate` is vectorised
numpy, :func:`evaluate_nb` is the same evaluation as a compiled kernel taking the plain
arrays of :attr:`Irregularities.coefficients` (for the contact kernel: about 20 ns a call
from numba code, 2 µs from Python).
Outside the sampled range the channels hold their end values with zero derivative; check
:meth:`Irregularities.require_covers` before a run.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

import numpy as np
from numba import njit
from numpy.typing import ArrayLike
from scipy.interpolate import CubicSpline
from scipy.signal import welch

from trambogie.params import ParameterError

CHANNELS = ("alignment", "level", "cross_level", "gauge")
N_CHANNELS = len(CHANNELS)
DEFAULT_BAND = (3.0, 150.0)  # m: EN 13848-1 wavelength ranges D1 (3-25), D2 (25-70), D3 (70-150)
MAX_DEVIATION = 0.1  # m; larger values in a file are taken as a unit mistake (mm given as m)
_UNITS = {"m": 1.0, "mm": 1e-3}
_SPACING_TOL = 1e-6  # relative tolerance of the uniform sample spacing


# ---- spectra --------------------------------------------------------------------------------
_ERRI = {"omega_c": 0.8246, "omega_r": 0.0206, "omega_s": 0.4380, "b": 0.75}
_ERRI_LEVELS = {"low": (2.119e-7, 4.032e-7, 5.32e-8), "high": (6.125e-7, 1.080e-6, 1.032e-7)}
_FRA_OMEGA_C, _FRA_K, _CM2 = 0.8245, 0.25, 1e-4
_FRA_CLASSES = {  # class: (A_v, A_a) [cm² rad/m], Ω_s [rad/m]
    1: (1.2107, 3.3634, 0.6046),
    2: (1.0181, 1.2107, 0.9308),
    3: (0.6816, 0.4128, 0.8520),
    4: (0.5376, 0.3027, 1.1312),
    5: (0.2095, 0.0762, 0.8209),
    6: (0.0339, 0.0339, 0.4380),
}


def _erri_psd(level: str, channel: str, omega: np.ndarray) -> np.ndarray:
    a_a, a_v, a_g = _ERRI_LEVELS[level]
    oc, o_r, o_s, b = (_ERRI[k] for k in ("omega_c", "omega_r", "omega_s", "b"))
    w2 = omega * omega
    base = oc * oc / ((w2 + o_r * o_r) * (w2 + oc * oc))
    if channel == "alignment":
        return a_a * base
    if channel == "level":
        return a_v * base
    high_pass = w2 / (w2 + o_s * o_s)
    if channel == "cross_level":  # angle spectrum (A_v/b²)…, times (2b)² for the height difference
        return 4.0 * a_v * base * high_pass
    return a_g * base * high_pass


def _fra_psd(track_class: int, channel: str, omega: np.ndarray) -> np.ndarray:
    a_v, a_a, o_s = _FRA_CLASSES[track_class]
    oc, k = _FRA_OMEGA_C, _FRA_K
    w2 = omega * omega
    if channel in ("alignment", "level"):
        amp = a_a if channel == "alignment" else a_v
        return _CM2 * k * amp * oc * oc / (w2 * (w2 + oc * oc))
    return _CM2 * 4.0 * k * a_v * oc * oc / ((w2 + oc * oc) * (w2 + o_s * o_s))


SPECTRA: dict[str, Callable[[str, np.ndarray], np.ndarray]] = {
    "erri-low": partial(_erri_psd, "low"),
    "erri-high": partial(_erri_psd, "high"),
    **{f"fra-{c}": partial(_fra_psd, c) for c in _FRA_CLASSES},
}


def psd(spectrum: str, channel: str, omega: ArrayLike) -> np.ndarray:
    """One-sided PSD S(Ω) [m²/(rad/m)] of a named spectrum (module docstring).

    Parameters
    ----------
    spectrum : one of :data:`SPECTRA` ("erri-low", "erri-high", "fra-1" … "fra-6").
    channel : one of :data:`CHANNELS`.
    omega : spatial angular frequency Ω = 2π/λ [rad/m] (> 0).
    """
    if spectrum not in SPECTRA:
        raise ParameterError(f"irregularities: unknown spectrum {spectrum!r}; "
                             f"choose one of {', '.join(SPECTRA)}")
    _check_channel(channel)
    omega = np.asarray(omega, dtype=float)
    if np.any(omega <= 0):
        raise ParameterError("irregularities: the frequency omega must be > 0 rad/m")
    return SPECTRA[spectrum](channel, omega)


def _check_channel(channel: str) -> None:
    if channel not in CHANNELS:
        raise ParameterError(f"irregularities: unknown channel {channel!r}; "
                             f"choose one of {', '.join(CHANNELS)}")


def band_variance(spectrum: str, channel: str, band: tuple[float, float] = DEFAULT_BAND) -> float:
    """σ² = ∫ S dΩ [m²] over the wavelength band (λ_min, λ_max) [m] (adaptive quadrature)."""
    from scipy.integrate import quad

    lo, hi = _band_omegas(band)
    value, _ = quad(lambda w: float(psd(spectrum, channel, w)), lo, hi, limit=200,
                    epsabs=0.0, epsrel=1e-10)
    return value


def _band_omegas(band: tuple[float, float]) -> tuple[float, float]:
    lam_min, lam_max = band
    if not 0.0 < lam_min < lam_max:
        raise ParameterError(f"irregularities: wavelength band {band!r} m must satisfy "
                             "0 < lambda_min < lambda_max")
    return 2.0 * math.pi / lam_max, 2.0 * math.pi / lam_min


def welch_psd(x: ArrayLike, ds: float, segment_length: float) -> tuple[np.ndarray, np.ndarray]:
    """One-sided PSD estimate of a sampled channel in the units of :func:`psd`.

    Welch's method (Hann window, 50 % overlap, linear detrending per segment) of
    ``scipy.signal.welch``, converted from m²/(cycle/m) to m²/(rad/m) (divided by 2π).

    Returns
    -------
    omega : (M,) spatial angular frequencies [rad/m], without the zero frequency.
    S : (M,) PSD [m²/(rad/m)].
    """
    nper = int(round(segment_length / ds))
    f, g = welch(np.asarray(x, dtype=float), fs=1.0 / ds, window="hann", nperseg=nper,
                 noverlap=nper // 2, detrend="linear", scaling="density")
    return 2.0 * math.pi * f[1:], g[1:] / (2.0 * math.pi)


# ---- the evaluator --------------------------------------------------------------------------
@njit(cache=True)
def evaluate_nb(coefficients: np.ndarray, s0: float, ds: float, s: float):
    """Channels and their first two s-derivatives at ``s`` (compiled; plain arrays in, a
    tuple out).

    Parameters
    ----------
    coefficients : (n-1, 4, 4) cubic coefficients per cell, channel and power (highest
        first), :attr:`Irregularities.coefficients`.
    s0, ds : first sample [m] and sample spacing [m].
    s : arc length [m].

    Returns
    -------
    (alignment, level, cross_level, gauge, d_alignment, d_level, d_cross_level, d_gauge,
    dd_alignment, dd_level, dd_cross_level, dd_gauge): values [m], first derivatives d/ds
    [-] and second derivatives d²/ds² [1/m]; outside the samples the end values with zero
    derivatives.
    """
    n_cells = coefficients.shape[0]
    x = (s - s0) / ds
    slope = 1.0
    if x <= 0.0:
        i, u, slope = 0, 0.0, 0.0
    elif x >= n_cells:
        i, u, slope = n_cells - 1, ds, 0.0
    else:
        i = int(x)
        u = s - (s0 + i * ds)
    c = coefficients[i]
    v0 = ((c[0, 0] * u + c[0, 1]) * u + c[0, 2]) * u + c[0, 3]
    v1 = ((c[1, 0] * u + c[1, 1]) * u + c[1, 2]) * u + c[1, 3]
    v2 = ((c[2, 0] * u + c[2, 1]) * u + c[2, 2]) * u + c[2, 3]
    v3 = ((c[3, 0] * u + c[3, 1]) * u + c[3, 2]) * u + c[3, 3]
    d0 = slope * ((3.0 * c[0, 0] * u + 2.0 * c[0, 1]) * u + c[0, 2])
    d1 = slope * ((3.0 * c[1, 0] * u + 2.0 * c[1, 1]) * u + c[1, 2])
    d2 = slope * ((3.0 * c[2, 0] * u + 2.0 * c[2, 1]) * u + c[2, 2])
    d3 = slope * ((3.0 * c[3, 0] * u + 2.0 * c[3, 1]) * u + c[3, 2])
    e0 = slope * (6.0 * c[0, 0] * u + 2.0 * c[0, 1])
    e1 = slope * (6.0 * c[1, 0] * u + 2.0 * c[1, 1])
    e2 = slope * (6.0 * c[2, 0] * u + 2.0 * c[2, 1])
    e3 = slope * (6.0 * c[3, 0] * u + 2.0 * c[3, 1])
    return v0, v1, v2, v3, d0, d1, d2, d3, e0, e1, e2, e3


@dataclass(frozen=True)
class IrregularitySample:
    """Channels at arc lengths: (4, ...) arrays in the order of :data:`CHANNELS`.

    values [m]; first [-] = d/ds; second [1/m] = d²/ds².
    """

    values: np.ndarray
    first: np.ndarray
    second: np.ndarray

    def channel(self, name: str, derivative: int = 0) -> np.ndarray:
        """One channel's value (0), first (1) or second (2) derivative."""
        _check_channel(name)
        return (self.values, self.first, self.second)[derivative][CHANNELS.index(name)]


@dataclass(frozen=True)
class Irregularities:
    """The four channels on a uniform grid ``s0 + k ds``, k = 0 … n-1 (module docstring).

    Parameters
    ----------
    s0 : arc length of the first sample [m].
    ds : sample spacing [m] (> 0).
    values : (4, n) channels [m] in the order of :data:`CHANNELS` (n >= 4).
    source : where they came from (file name or spectrum and seed), for summaries.
    periodic : the samples are one period of a periodic signal (the last sample repeats the
        first, as :func:`generate` makes them): periodic spline end conditions.
    """

    s0: float
    ds: float
    values: np.ndarray
    source: str = ""
    periodic: bool = False
    _spline: CubicSpline = field(init=False, repr=False, compare=False)
    _coefficients: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        values = np.ascontiguousarray(self.values, dtype=float)
        if values.ndim != 2 or values.shape[0] != N_CHANNELS or values.shape[1] < 4:
            raise ParameterError(f"irregularities: values must have shape (4, n >= 4), "
                                 f"got {values.shape}")
        if not self.ds > 0.0:
            raise ParameterError(f"irregularities: sample spacing ds = {self.ds!r} m must be > 0")
        if not np.all(np.isfinite(values)):
            raise ParameterError("irregularities: values must be finite")
        object.__setattr__(self, "values", values)
        if self.periodic and not np.array_equal(values[:, 0], values[:, -1]):
            raise ParameterError("irregularities: periodic samples must end with the first one")
        spline = CubicSpline(self.s, values, axis=1,
                             bc_type="periodic" if self.periodic else "not-a-knot")
        object.__setattr__(self, "_spline", spline)
        # scipy's c has shape (4 powers, n-1 cells, 4 channels): reorder to (cell, channel, power)
        object.__setattr__(self, "_coefficients",
                           np.ascontiguousarray(np.transpose(spline.c, (1, 2, 0))))

    # ---- grid ---------------------------------------------------------------------------
    @property
    def n(self) -> int:
        """Number of samples."""
        return self.values.shape[1]

    @property
    def s(self) -> np.ndarray:
        """(n,) sample arc lengths [m]."""
        return self.s0 + self.ds * np.arange(self.n)

    @property
    def s_end(self) -> float:
        """Arc length of the last sample [m]."""
        return self.s0 + self.ds * (self.n - 1)

    @property
    def coefficients(self) -> np.ndarray:
        """(n-1, 4, 4) spline coefficients (cell, channel, power, highest first) for
        :func:`evaluate_nb`; in cell i, value = Σ_p c[i, ch, p] (s - s_i)^(3-p)."""
        return self._coefficients

    def require_covers(self, s_from: float, s_to: float, what: str = "the run") -> None:
        """Raise :class:`ParameterError` unless [s_from, s_to] lies inside the samples."""
        if s_from < self.s0 - 1e-9 or s_to > self.s_end + 1e-9:
            raise ParameterError(
                f"irregularities {self.source or ''}: cover s = {self.s0:.6g} … "
                f"{self.s_end:.6g} m but {what} needs {s_from:.6g} … {s_to:.6g} m")

    def channel(self, name: str) -> np.ndarray:
        """(n,) samples of one channel [m]."""
        _check_channel(name)
        return self.values[CHANNELS.index(name)]

    # ---- evaluation ---------------------------------------------------------------------
    def evaluate(self, s: ArrayLike) -> IrregularitySample:
        """All channels and their first two s-derivatives at ``s`` [m] (any shape).

        Outside [s0, s_end] the end values with zero derivatives (as :func:`evaluate_nb`).
        """
        s = np.asarray(s, dtype=float)
        inside = (s >= self.s0) & (s <= self.s_end)
        clamped = np.clip(s, self.s0, self.s_end)
        out = [self._spline(clamped, nu=k) for k in range(3)]
        for k in (1, 2):
            out[k] = np.where(inside, out[k], 0.0)
        return IrregularitySample(*out)

    def rail_deviations(self, s: ArrayLike) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Each rail's (lateral, vertical) deviation [m] in the track frame at ``s``.

        "left": (alignment + gauge/2, level + cross_level/2), "right": (alignment - gauge/2,
        level - cross_level/2) (module docstring).
        """
        a, lev, cross, g = self.evaluate(s).values
        return {"left": (a + 0.5 * g, lev + 0.5 * cross),
                "right": (a - 0.5 * g, lev - 0.5 * cross)}

    def variance(self) -> np.ndarray:
        """(4,) variance of each channel's samples over the grid [m²] (population variance;
        of a periodic set the last sample, a repeat of the first, is left out)."""
        n = self.n - 1 if self.periodic else self.n
        return np.var(self.values[:, :n], axis=1)

    def scaled(self, factor: float) -> Irregularities:
        """The same track with every channel multiplied by ``factor`` [-]."""
        if not (math.isfinite(factor) and factor >= 0):
            raise ParameterError(f"irregularities: scale {factor!r} must be a finite number >= 0")
        return Irregularities(self.s0, self.ds, self.values * factor,
                              f"{self.source}, scaled x{factor:g}", self.periodic)

    def faded_in(self, s_from: float, length: float) -> Irregularities:
        """The channels multiplied by a raised-cosine ramp: 0 before ``s_from`` [m], rising
        as (1 − cos(π (s − s_from)/length))/2 over ``length`` [m] (C¹), 1 after; so a run
        can start on the ideal track.  ``length`` 0: a step at ``s_from``."""
        if not (length >= 0 and math.isfinite(s_from)):
            raise ParameterError(f"irregularities: fade-in length {length!r} m must be >= 0")
        x = (self.s - s_from) / length if length > 0 else np.where(self.s >= s_from, 1.0, 0.0)
        ramp = np.where(x <= 0, 0.0, np.where(x >= 1, 1.0, 0.5 * (1.0 - np.cos(np.pi * x))))
        return Irregularities(self.s0, self.ds, self.values * ramp,
                              f"{self.source}, faded in over {s_from:g}-{s_from + length:g} m")

    # ---- output -------------------------------------------------------------------------
    def write_csv(self, path: str | Path) -> Path:
        """Write the samples as CSV with the columns ``s`` and :data:`CHANNELS` [m]."""
        path = Path(path)
        with path.open("w", newline="") as fh:
            fh.write(f"# trambogie track irregularities [m]; {self.source}\n")
            writer = csv.writer(fh)
            writer.writerow(("s",) + CHANNELS)
            for si, row in zip(self.s, self.values.T, strict=True):
                writer.writerow([repr(float(si))] + [repr(float(v)) for v in row])
        return path

    def write_parquet(self, path: str | Path) -> Path:
        """Write the samples as Parquet with the columns ``s`` and :data:`CHANNELS` [m]."""
        pa, pq = _pyarrow(Path(path))
        table = pa.table({"s": self.s, **{c: self.values[i] for i, c in enumerate(CHANNELS)}})
        pq.write_table(table, str(path))
        return Path(path)


# ---- generation -----------------------------------------------------------------------------
def generate(spectrum: str, length: float, seed: int, ds: float | None = None,
             band: tuple[float, float] = DEFAULT_BAND, start: float = 0.0,
             channels: Iterable[str] = CHANNELS) -> Irregularities:
    """A realisation of a named PSD spectrum over at least ``length`` metres (module
    docstring): L = n ds with n the next even number of samples, the last sample repeating
    the first (an L-periodic track).

    Parameters
    ----------
    spectrum : a name of :data:`SPECTRA`.
    length : generated length L [m]; at least the longest wavelength of the band.
    seed : non-negative integer; the same seed gives the same track.
    ds : sample spacing [m]; default λ_min/10 (cubic interpolation error of the shortest
        wave ≈ 1e-3 of its amplitude); at most λ_min/2 (Nyquist).
    band : wavelength band (λ_min, λ_max) [m] of the synthesis (default 3-150 m).
    start : arc length of the first sample [m].
    channels : channels to generate; the others are zero.  A channel's realisation does not
        depend on which other channels are generated.
    """
    lam_min, lam_max = band
    omega_lo, omega_hi = _band_omegas(band)
    ds = lam_min / 10.0 if ds is None else float(ds)
    if not 0.0 < ds <= 0.5 * lam_min:
        raise ParameterError(f"irregularities: ds = {ds!r} m must be in (0, lambda_min/2 = "
                             f"{0.5 * lam_min:g}] m")
    if not length >= lam_max:
        raise ParameterError(f"irregularities: length = {length!r} m must be at least the "
                             f"longest wavelength {lam_max:g} m")
    if not (isinstance(seed, int | np.integer) and seed >= 0):
        raise ParameterError(f"irregularities: seed = {seed!r} must be a non-negative integer")
    n = 2 * math.ceil(0.5 * length / ds)  # even number of cells: the FFT grid
    period = n * ds
    k = np.arange(n // 2 + 1)
    omega = 2.0 * math.pi * k / period
    in_band = (omega >= omega_lo * (1 - 1e-12)) & (omega <= omega_hi * (1 + 1e-12)) & (k > 0) \
        & (k < n // 2)
    d_omega = 2.0 * math.pi / period
    wanted = tuple(channels)
    for c in wanted:
        _check_channel(c)
    streams = np.random.SeedSequence(int(seed)).spawn(N_CHANNELS)
    values = np.zeros((N_CHANNELS, n + 1))
    for i, channel in enumerate(CHANNELS):
        phases = np.random.default_rng(streams[i]).uniform(0.0, 2.0 * math.pi, k.size)
        if channel not in wanted:
            continue
        amp = np.zeros(k.size)
        amp[in_band] = np.sqrt(2.0 * psd(spectrum, channel, omega[in_band]) * d_omega)
        x = np.fft.irfft(0.5 * n * amp * np.exp(1j * phases), n)
        values[i, :n] = x
        values[i, n] = x[0]  # periodic: the sample at L repeats the one at 0
    source = (f"generated: {spectrum}, seed {seed}, band {lam_min:g}-{lam_max:g} m, "
              f"ds {ds:g} m")
    return Irregularities(float(start), ds, values, source, periodic=True)


# ---- files ----------------------------------------------------------------------------------
def read_irregularities(path: str | Path, unit: str = "m") -> Irregularities:
    """Read a survey from CSV (``.csv``, ``.txt``) or Parquet (``.parquet``, ``.pq``).

    Columns: ``s`` [m] (strictly increasing, uniformly spaced) and any of ``alignment``,
    ``level``, ``cross_level``, ``gauge`` (missing channels are zero; other columns are an
    error).  CSV: one header line, comma, semicolon or tab separated, ``#`` comment lines.

    Parameters
    ----------
    path : the file.
    unit : "m" or "mm", the unit of the four channels (``s`` is always in metres).
    """
    path = Path(path)
    if unit not in _UNITS:
        raise ParameterError(f"{path}: unit {unit!r} must be 'm' or 'mm'")
    if not path.is_file():
        raise ParameterError(f"{path}: file not found")
    suffix = path.suffix.lower()
    if suffix in (".csv", ".txt"):
        columns, locate = _read_csv_columns(path)
    elif suffix in (".parquet", ".pq"):
        columns, locate = _read_parquet_columns(path)
    else:
        raise ParameterError(f"{path}: unknown irregularity file type {suffix!r} "
                             "(use .csv or .parquet)")
    return _from_columns(path, columns, locate, _UNITS[unit])


def _check_header(path: Path, names: Sequence[str]) -> None:
    known = ("s",) + CHANNELS
    unknown = [n for n in names if n not in known]
    if unknown:
        raise ParameterError(f"{path}: unknown column(s) {', '.join(map(repr, unknown))}; "
                             f"allowed: {', '.join(known)}")
    if "s" not in names:
        raise ParameterError(f"{path}: missing column 's' (arc length in m)")
    dup = sorted({n for n in names if list(names).count(n) > 1})
    if dup:
        raise ParameterError(f"{path}: duplicate column(s) {', '.join(map(repr, dup))}")
    if not any(c in names for c in CHANNELS):
        raise ParameterError(f"{path}: no irregularity column; give at least one of "
                             f"{', '.join(CHANNELS)}")


def _read_csv_columns(path: Path) -> tuple[dict[str, np.ndarray], Callable[[int], str]]:
    header: list[str] | None = None
    rows: list[list[str]] = []
    line_numbers: list[int] = []
    delimiter = ","
    with path.open(newline="") as fh:
        for lineno, line in enumerate(fh, start=1):
            text = line.strip()
            if not text or text.startswith("#"):
                continue
            if header is None:
                delimiter = next((d for d in (",", ";", "\t") if d in text), None) or " "
                header = [h.strip().lower() for h in _split(text, delimiter)]
                _check_header(path, header)
                continue
            fields = _split(text, delimiter)
            if len(fields) != len(header):
                raise ParameterError(f"{path}: line {lineno}: {len(fields)} fields, the header "
                                     f"has {len(header)}")
            rows.append(fields)
            line_numbers.append(lineno)
    if header is None:
        raise ParameterError(f"{path}: empty file (no header line)")
    columns: dict[str, np.ndarray] = {}
    for j, name in enumerate(header):
        col = np.empty(len(rows))
        for i, fields in enumerate(rows):
            try:
                col[i] = float(fields[j])
            except ValueError:
                raise ParameterError(f"{path}: line {line_numbers[i]}, column {name!r}: "
                                     f"{fields[j]!r} is not a number") from None
        columns[name] = col
    return columns, lambda i: f"line {line_numbers[i]}"


def _split(text: str, delimiter: str) -> list[str]:
    if delimiter == " ":
        return text.split()
    return [f.strip() for f in next(csv.reader([text], delimiter=delimiter))]


def _pyarrow(path: Path):
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:  # pragma: no cover - pyarrow is installed with the project
        raise ParameterError(f"{path}: reading Parquet needs the 'pyarrow' package "
                             "(pip install pyarrow)") from None
    return pa, pq


def _read_parquet_columns(path: Path) -> tuple[dict[str, np.ndarray], Callable[[int], str]]:
    pa, pq = _pyarrow(path)
    try:
        table = pq.read_table(str(path))
    except (OSError, pa.ArrowException) as exc:
        raise ParameterError(f"{path}: not a readable Parquet file ({exc})") from None
    names = [n.lower() for n in table.column_names]
    _check_header(path, names)
    columns: dict[str, np.ndarray] = {}
    for name, col in zip(names, table.columns, strict=True):
        if not (pa.types.is_floating(col.type) or pa.types.is_integer(col.type)):
            raise ParameterError(f"{path}: column {name!r} has type {col.type}, not a number")
        if col.null_count:
            row = int(np.flatnonzero(col.is_null().to_numpy(zero_copy_only=False))[0])
            raise ParameterError(f"{path}: row {row + 1}, column {name!r}: missing value")
        columns[name] = col.to_numpy(zero_copy_only=False).astype(float)
    return columns, lambda i: f"row {i + 1}"


def _from_columns(path: Path, columns: dict[str, np.ndarray], locate: Callable[[int], str],
                  scale: float) -> Irregularities:
    s = columns["s"]
    if s.size < 4:
        raise ParameterError(f"{path}: need at least 4 samples, got {s.size}")
    for name, col in columns.items():
        bad = np.flatnonzero(~np.isfinite(col))
        if bad.size:
            raise ParameterError(f"{path}: {locate(int(bad[0]))}, column {name!r}: "
                                 f"value {col[bad[0]]} is not finite")
    steps = np.diff(s)
    if np.any(steps <= 0):
        i = int(np.flatnonzero(steps <= 0)[0]) + 1
        raise ParameterError(f"{path}: {locate(i)}, column 's': {s[i]!r} m does not increase "
                             f"(previous {s[i - 1]!r} m)")
    ds = (s[-1] - s[0]) / (s.size - 1)
    off = np.abs(steps - ds) > _SPACING_TOL * ds
    if np.any(off):
        i = int(np.flatnonzero(off)[0]) + 1
        raise ParameterError(f"{path}: {locate(i)}, column 's': spacing {steps[i - 1]!r} m "
                             f"differs from the mean spacing {ds!r} m; resample the survey "
                             "to a uniform spacing")
    values = np.zeros((N_CHANNELS, s.size))
    for i, name in enumerate(CHANNELS):
        if name in columns:
            values[i] = columns[name] * scale
    big = np.abs(values) > MAX_DEVIATION
    if np.any(big):
        ch, row = (int(v[0]) for v in np.nonzero(big))
        hint = " (an absolute gauge? give the deviation from nominal)" if CHANNELS[ch] == \
            "gauge" else " (values in mm? pass unit='mm')"
        raise ParameterError(f"{path}: {locate(row)}, column {CHANNELS[ch]!r}: deviation "
                             f"{values[ch, row]:.6g} m exceeds {MAX_DEVIATION} m{hint}")
    return Irregularities(float(s[0]), float(ds), values, f"file {path.name}")
