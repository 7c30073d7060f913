"""Summary metrics of a detailed run, from the saved time histories.

The observed quantity is ẏ_Rc (``yRc_dot``), the lateral velocity of the inner leading
wheel's contact point in the track frame (docs/results-format.md).  Times are measured from
the curve entry t_e (the leading axle reaches the curve, :mod:`trambogie.scenario.config`).
With the analysis settings of the scenario (``transient`` τ, ``steady_window`` T):

- **first window** ``[t_e + τ, t_e + τ + T]``: the oscillation just after the curve entry,
  the quasi-static transient of the entry (flange contact, angle of attack building up)
  left out;
- **last window** ``[t_end − T, t_end]``: the steady state in the curve.

Metrics (signal analysis by :mod:`trambogie.signals`):

- at rest: a window whose ẏ_Rc varies by less than ``amplitude_floor`` about its trend
  (least-squares line) holds no oscillation of interest; its amplitude is that half range.
  The default 1e-3 m/s is about 1 % of the limit-cycle amplitude the minimal model predicts
  (A_R ω ≈ 0.13 m/s by eq. (23) with Table 1), well above the integrator's noise and below
  any vibration that matters (3 µm of lateral motion at 50 Hz).
- ``vibration_frequency_hz``: dominant frequency of ẏ_Rc over ``[t_e, t_end]`` in the band
  ``[f_min, f_max]`` (interpolated FFT peak, linear drift removed): the self-excited
  vibration, or the ringing after the entry when it decays.  None if ẏ_Rc is at rest over
  the whole of ``[t_e, t_end]``.
- amplitudes: the "peaks" envelope of ẏ_Rc (half the distance of each extremum from the mean
  of its neighbours, which removes a slowly drifting offset); a window's amplitude is the
  median of its envelope points.
- ``limit_cycle_vRc_amplitude`` [m/s]: half the peak-to-peak ẏ_Rc over the last window
  (:func:`trambogie.signals.limit_cycle_amplitude` over all its cycles); the at-rest half
  range when the oscillation has died out.
- ``self_excited``: the oscillation after the curve entry grows or persists rather than
  decays.  With Δ the distance between the two windows' centres and
  σ* = ln(``self_excited_ratio``)/Δ (the decay rate that shrinks the amplitude by that ratio
  between the windows), it is self-excited when amplitude(last window) > ``amplitude_floor``
  and either amplitude(last) >= ``self_excited_ratio`` × amplitude(first) (grows or
  persists) or the envelope's rate fitted over the last window is >= σ* (it has settled on
  a limit cycle, possibly below a large ringing just after the entry).  With the default
  ratio 0.8 and the 8 s scenario (Δ = 3.7 s) a mode counts as decaying when σ < −0.06 1/s,
  i.e. damping ratios down to 2e-4 at 50 Hz.  A last window at rest is never self-excited.
- ``growth_rate_per_s`` [1/s]: least-squares slope of log(envelope)
  (:func:`trambogie.signals.fit_growth_rate`) over envelope points after the curve entry
  t_e (the instability may set in before t_e + τ):

  * self-excited: the growth phase, from the first envelope point that reaches
    ``GROWTH_BAND[0]`` = 10 % of the limit-cycle amplitude up to (excluding) the first that
    exceeds ``GROWTH_BAND[1]`` = 50 % of it, points within that band: the small-amplitude
    regime that eq. (19) of the paper describes, above the numerical noise and below
    saturation (for an amplitude law dA/dt = σA(1 − A²/A_lc²) the local rate there is
    0.75σ … 0.99σ).  None (with a note) when fewer than 3 points qualify, i.e. the
    oscillation starts at or above half its limit cycle and no growth is observable;
  * otherwise: the decay of the dominant mode, the "peaks" envelope of ẏ_Rc band-passed
    (zero-phase Butterworth, [f/1.25, 1.25 f] about the dominant frequency f: the entry's
    quasi-static transient and the other modes left out), from the largest envelope point
    after the last renewed rise (a later contact event re-exciting the mode) down to
    ``DECAY_FLOOR`` = 1e-3 of it (details in :func:`_decay_fit`).  On the baseline
    scenario this gives -1.8281 and -1.8285 1/s for steps of 1e-4 and 5e-5 s, against
    -1.90 1/s of the linearised mode; before the contact-table fix the unfiltered fit from
    the entry scattered -1.99, -1.60, -1.13 1/s over steps 1e-4, 2e-4, 5e-5 s where this
    one gave -1.80, -1.84, -1.85.

  ``growth_fit_rms_log_residual`` is the fit's RMS residual of log(envelope): near 0 for
  exponential growth or decay, large when the amplitude changes irregularly (an impact,
  a change of contact), which the user should see before comparing with eq. (19).
- ``angle_of_attack_leading`` [rad]: mean of ``aoa.<leading axle>`` over the last window
  (the part that plays a role: ``roles`` of the results,
  :func:`trambogie.bogie.names.resolve_roles`).
- ``flange_contact_outer_leading``: the outer leading wheel's flange slot (1) is active in
  at least half of the last window's samples (the fraction is reported too).
- ``inner_leading_normal_force`` [N]: mean over the last window of the inner leading wheel's
  normal force summed over its contact slots.

A metric that cannot be computed from the record (run stopped early, no oscillation) is
None, and ``metric_notes`` says why.
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.signal import butter, sosfiltfilt

from trambogie import signals
from trambogie.bogie import names
from trambogie.params import ParameterError

FLANGE_SLOT = 1
FLANGE_FRACTION = 0.5  # share of the last window with flange contact to report "in contact"
DECAY_FLOOR = 1e-3  # of the largest amplitude after the entry: lower points are noise
DECAY_BAND = 1.25  # decay fit: band-pass [f / 1.25, 1.25 f] about the dominant frequency f
DECAY_RISE = 0.1  # envelope growing by more than 10 % between extrema: a renewed excitation
DECAY_MIN_POINTS = 20  # envelope points (10 cycles) the final decay must hold to be used
DECAY_EDGE_PERIODS = 8  # periods left out at both ends of the band-passed record
GROWTH_BAND = (0.1, 0.5)  # of the limit cycle: the small-amplitude growth phase


@dataclass(frozen=True)
class AnalysisSettings:
    """Windows and thresholds of the metrics (see the module docstring)."""

    curve_entry_time: float
    transient: float = 0.3
    steady_window: float = 1.0
    self_excited_ratio: float = 0.8
    amplitude_floor: float = 1e-3
    f_min: float = 10.0
    f_max: float = 400.0

    @classmethod
    def from_scenario(cls, settings: Any) -> AnalysisSettings:
        return cls(settings.curve_entry_time, settings.transient, settings.steady_window,
                   settings.self_excited_ratio, settings.amplitude_floor, settings.f_min,
                   settings.f_max)


def _window(t: np.ndarray, start: float, end: float) -> np.ndarray:
    return (t >= start - 1e-12) & (t <= end + 1e-12)


def _window_amplitude(t: np.ndarray, v: np.ndarray, start: float, end: float,
                      min_period: float, floor: float) -> float:
    """Median "peaks" envelope of ``v`` over [start, end]; the half range about the trend
    when the window is at rest (below ``floor``)."""
    sel = _window(t, start, end)
    rest = _at_rest_amplitude(t[sel], v[sel])
    if rest < floor:
        return rest
    _, a_env = signals.envelope(t[sel], v[sel], "peaks", min_period=min_period)
    return float(np.median(a_env))


def oscillation_metrics(t: np.ndarray, v: np.ndarray, a: AnalysisSettings) -> dict[str, Any]:
    """Frequency, growth rate, limit cycle and self-excitation of ẏ_Rc (module docstring).

    Parameters
    ----------
    t : (N,) uniformly sampled times [s].
    v : (N,) ẏ_Rc [m/s].
    a : analysis settings.

    Returns
    -------
    dict with vibration_frequency_hz, growth_rate_per_s, growth_fit_window_s,
    limit_cycle_vRc_amplitude, first_window_vRc_amplitude, last_window_vRc_amplitude,
    self_excited; raises ParameterError when the record is too short or does not oscillate.
    """
    t, v = uniform_samples(np.asarray(t, float), np.asarray(v, float))
    start = a.curve_entry_time + a.transient
    t_last = float(t[-1])
    if t_last < start + 2.0 * a.steady_window - 1e-9:
        raise ParameterError(
            f"record ends at {t_last:g} s, before curve entry + transient + 2 windows "
            f"({start + 2 * a.steady_window:g} s)")
    entry = t >= a.curve_entry_time - 1e-12
    in_last = _window(t, t_last - a.steady_window, t_last)
    rest_last = _at_rest_amplitude(t[in_last], v[in_last])
    if _at_rest_amplitude(t[entry], v[entry]) < a.amplitude_floor:
        return {"vibration_frequency_hz": None, "growth_rate_per_s": None,
                "growth_fit_window_s": None, "growth_fit_rms_log_residual": None,
                "limit_cycle_vRc_amplitude": rest_last, "first_window_vRc_amplitude": None,
                "last_window_vRc_amplitude": rest_last, "last_window_growth_rate_per_s": None,
                "self_excited": False,
                "growth_note": f"at rest: ẏ_Rc varies by less than amplitude_floor = "
                               f"{a.amplitude_floor:g} m/s after the curve entry"}
    freq = signals.dominant_frequency(t[entry], v[entry], fmin=a.f_min, fmax=a.f_max)
    min_period = 1.0 / (1.5 * freq)
    first = _window_amplitude(t, v, start, start + a.steady_window, min_period,
                              a.amplitude_floor)
    if rest_last < a.amplitude_floor:  # decayed to rest
        last, limit, settled, self_excited = rest_last, rest_last, None, False
    else:
        last = _window_amplitude(t, v, t_last - a.steady_window, t_last, min_period,
                                 a.amplitude_floor)
        # envelope points are extrema, two a cycle; one cycle less for the window's edges
        t_env, _ = signals.envelope(t[in_last], v[in_last], "peaks", min_period=min_period)
        cycles = max(1, t_env.size // 2 - 1)
        limit = signals.limit_cycle_amplitude(t[in_last], v[in_last], cycles=cycles,
                                              min_period=min_period)
        sigma_star = math.log(a.self_excited_ratio) / (t_last - start - a.steady_window)
        settled = signals.fit_growth_rate(t[in_last], v[in_last], min_period=min_period).rate
        self_excited = bool(last >= a.self_excited_ratio * first or settled >= sigma_star)
    out: dict[str, Any] = {
        "vibration_frequency_hz": freq,
        "limit_cycle_vRc_amplitude": limit,
        "first_window_vRc_amplitude": first,
        "last_window_vRc_amplitude": last,
        "last_window_growth_rate_per_s": settled,
        "self_excited": self_excited,
    }
    try:
        fit = _growth_fit(t, v, a.curve_entry_time, self_excited, limit, min_period, freq)
    except ParameterError as exc:
        out.update(growth_rate_per_s=None, growth_fit_window_s=None,
                   growth_fit_rms_log_residual=None,
                   growth_note=_note("growth rate of ẏ_Rc", exc))
    else:
        out.update(growth_rate_per_s=fit.rate, growth_fit_window_s=[fit.t_start, fit.t_end],
                   growth_fit_rms_log_residual=fit.rms_log_residual)
    return out


def uniform_samples(t: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(t, v)`` on a uniform time grid (the signal analysis needs one).

    Samples of an adaptive-step run may fall off the output grid; they are then linearly
    interpolated onto the grid of the median sample spacing h.  At f = 50 Hz and h = 0.5 ms
    linear interpolation lowers a peak by at most (π f h)²/2 = 0.3 %.
    """
    dt = np.diff(t)
    h = float(np.median(dt)) if dt.size else 0.0
    if dt.size == 0 or np.max(np.abs(dt - h)) <= 1e-6 * h:
        return t, v
    grid = t[0] + h * np.arange(int(np.floor((t[-1] - t[0]) / h + 1e-9)) + 1)
    return grid, np.interp(grid, t, v)


def _at_rest_amplitude(t: np.ndarray, v: np.ndarray) -> float:
    """Half the range of ``v`` about its least-squares line (drift removed) [unit of v]."""
    resid = v - np.polyval(np.polyfit(t - t[0], v, 1), t - t[0])
    return 0.5 * float(np.max(resid) - np.min(resid))


def _growth_fit(t: np.ndarray, v: np.ndarray, t_entry: float, self_excited: bool,
                limit: float, min_period: float, freq: float) -> signals.GrowthFit:
    """Growth-phase fit (self-excited) or decay fit after the entry (module docstring)."""
    after = t >= t_entry - 1e-12
    t, v = t[after], v[after]
    if self_excited:
        t_env, a_env = signals.envelope(t, v, "peaks", min_period=min_period)
        lo, hi = GROWTH_BAND[0] * limit, GROWTH_BAND[1] * limit
        reached = np.nonzero(a_env >= lo)[0]
        if reached.size == 0:
            raise ParameterError("the envelope never reaches 10 % of the limit cycle")
        t0 = float(t_env[reached[0]])
        above = np.nonzero((t_env >= t0) & (a_env > hi))[0]
        t1 = float(t_env[above[0]]) if above.size else float(t[-1])
        band = (t_env >= t0) & (t_env < t1) & (a_env >= lo) & (a_env <= hi)
        if np.count_nonzero(band) < 3:
            raise ParameterError(
                f"no growth phase observed: only {np.count_nonzero(band)} envelope points "
                f"between 10 % and 50 % of the limit cycle before t = {t1:g} s")
        return signals.fit_growth_rate(t, v, t_start=t0, t_end=t1 - 1e-12, amp_min=lo,
                                       amp_max=hi, min_period=min_period)
    return _decay_fit(t, v, freq, min_period)


def _decay_fit(t: np.ndarray, v: np.ndarray, freq: float, min_period: float) -> signals.GrowthFit:
    """Decay rate of the dominant mode after the entry (module docstring).

    ẏ_Rc is band-passed about the dominant frequency (zero-phase, ``DECAY_BAND``), which
    leaves out the quasi-static entry transient and the other modes, and the envelope is
    fitted over its final decay: from the largest envelope point after the last renewed rise
    (the envelope growing by more than ``DECAY_RISE`` between neighbouring extrema - a
    later impact of a contact re-exciting the mode) down to ``DECAY_FLOOR`` of it; over
    the whole record after the largest point when that final decay holds fewer than
    ``DECAY_MIN_POINTS`` points.
    """
    x = v - np.mean(v)
    fs = 1.0 / float(np.median(np.diff(t)))
    lo, hi = freq / DECAY_BAND, freq * DECAY_BAND
    edge = 0.0
    if hi < 0.45 * fs and t.size > 30 * fs / freq:
        x = sosfiltfilt(butter(4, [lo, hi], btype="bandpass", fs=fs, output="sos"), x)
        edge = DECAY_EDGE_PERIODS / freq  # the filter's own ringing at the record's ends
    t_env, a_env = signals.envelope(t, x, "peaks", min_period=min_period)
    keep = (t_env >= t[0] + edge) & (t_env <= t[-1] - edge)
    t_env, a_env = t_env[keep], a_env[keep]
    rises = np.nonzero(a_env[1:] > (1.0 + DECAY_RISE) * a_env[:-1])[0]
    start = int(rises[-1]) + 1 if rises.size else 0
    peak = start + int(np.argmax(a_env[start:]))
    floor = DECAY_FLOOR * float(a_env[peak])
    if np.count_nonzero((t_env >= t_env[peak]) & (a_env >= floor)) < DECAY_MIN_POINTS:
        peak = int(np.argmax(a_env))
        floor = DECAY_FLOOR * float(a_env[peak])
    return signals.fit_growth_rate(t, x, t_start=float(t_env[peak]), t_end=float(t_env[-1]),
                                   amp_min=floor, min_period=min_period)


def steady_state_metrics(data: Mapping[str, np.ndarray], roles: Mapping[str, str],
                         a: AnalysisSettings) -> dict[str, Any]:
    """Means over the last window: angle of attack, flange contact, inner normal force.

    Parameters
    ----------
    data : arrays of timeseries.npz (``t``, ``aoa.<axle>``, ``contact.<wheel>.*``).
    roles : part names of the roles (``leading_axle``, ``inner_leading_wheel``,
        ``outer_leading_wheel``; :func:`trambogie.bogie.names.resolve_roles`).
    a : analysis settings.
    """
    t = np.asarray(data["t"], float)
    t_last = float(t[-1])
    if t_last < a.curve_entry_time + a.transient + a.steady_window - 1e-9:
        raise ParameterError(f"record ends at {t_last:g} s, before a steady window in the curve")
    sel = _window(t, t_last - a.steady_window, t_last)
    flange = np.asarray(data[f"contact.{roles['outer_leading_wheel']}.active"])[sel, FLANGE_SLOT]
    fraction = float(np.mean(flange))
    normal = np.asarray(data[f"contact.{roles['inner_leading_wheel']}.normal_force"], float)[sel]
    aoa = np.asarray(data[f"aoa.{roles['leading_axle']}"])[sel]
    return {
        "angle_of_attack_leading": float(np.mean(aoa)),
        "flange_contact_outer_leading": bool(fraction >= FLANGE_FRACTION),
        "flange_contact_outer_leading_fraction": fraction,
        "inner_leading_normal_force": float(np.mean(np.sum(normal, axis=1))),
        "steady_window_s": [t_last - a.steady_window, t_last],
    }


# Run notes speak of the run, not of the signal functions' arguments: ``signals`` names its
# inputs 't' and 'x' (right for a Python caller); a note names ẏ_Rc and the window.
_SECTIONS = {"oscillation": "oscillation metrics of ẏ_Rc (inner leading wheel)",
             "steady state": "steady-state means over the last window"}
_PLAIN = (("fewer than 3 extrema in 'x' (no oscillation?)",
           "ẏ_Rc has fewer than 3 extrema there: no oscillation to measure"),
          ("signal 'x' has no oscillating part", "ẏ_Rc does not oscillate"),
          ("in 'x'", "in ẏ_Rc"), ("'t' and 'x'", "the samples"), ("'x'", "ẏ_Rc"),
          ("'t'", "the sample times"), ("for this record", "for the analysed record"),
          (", amplitude=[None, None]", ""), ("empty band", "empty frequency band f_min, f_max ="))
_CYCLES = re.compile(r"fewer than cycles=(\d+)")
_FUNCTIONS = re.compile(r"\b(?:envelope|extrema|fit_growth_rate|dominant_frequency|"
                        r"limit_cycle_amplitude): ")


def _note(section: str, exc: Exception) -> str:
    """A metric note in the words of the run (see ``_PLAIN``)."""
    if isinstance(exc, KeyError):
        text = f"the results hold no array {exc.args[0]!r}"
    else:
        text = _FUNCTIONS.sub("", str(exc))
        for internal, plain in _PLAIN:
            text = text.replace(internal, plain)
        text = _CYCLES.sub(r"fewer than the \1 needed", text)
    return f"{_SECTIONS.get(section, section)}: {text}"


SUMMARY_KEYS = (
    "vibration_frequency_hz", "growth_rate_per_s", "limit_cycle_vRc_amplitude", "self_excited",
    "angle_of_attack_leading", "flange_contact_outer_leading", "inner_leading_normal_force",
)


def run_metrics(data: Mapping[str, np.ndarray], roles: Mapping[str, str],
                a: AnalysisSettings) -> dict[str, Any]:
    """All summary metrics; those that cannot be computed are None, with ``metric_notes``.
    ``roles``: the part names of the roles (:func:`trambogie.bogie.names.resolve_roles`)."""
    out: dict[str, Any] = dict.fromkeys(SUMMARY_KEYS)
    notes: list[str] = []
    if len(data.get("t", ())) < 8:
        notes.append("fewer than 8 samples saved: no metrics")
    else:
        for name, compute in (
            ("oscillation", lambda: oscillation_metrics(data["t"], data["yRc_dot"], a)),
            ("steady state", lambda: steady_state_metrics(data, roles, a)),
        ):
            try:
                values = compute()
            except (ParameterError, KeyError) as exc:
                notes.append(_note(name, exc))
                continue
            note = values.pop("growth_note", None)
            if note:
                notes.append(_FUNCTIONS.sub("", note))
            out.update(values)
    out["metric_notes"] = notes
    return out


# ---- safety, wear, energy and the polygon (issue 14) -------------------------------------
WHEEL_SERIES = ("Y", "Q", "yq", "flange_angle", "nadal", "tgamma")
POLYGON_MAX_ORDER = 100  # orders reported in summary.json (eq. (24) gives ~26 at 4 m/s)
POLYGON_STRONGEST = 8  # the strongest orders listed by amplitude


@dataclass(frozen=True)
class AssessmentSettings:
    """Settings of the safety and wear figures (``[assessment]`` of a scenario)."""

    mu: float  # friction coefficient of Nadal's limit
    min_flange_angle: float = 0.5235987755982988
    flange_climb_distance: float = 2.0
    yq_filter: float = 20.0
    wear_law: str = "usfd"
    wheel_hardness: float = 2.8e9
    polygon_passes: int = 100
    polygon_seed: int = 0
    polygon_bins: int = 720

    @classmethod
    def from_scenario(cls, settings: Any, contact: Any) -> AssessmentSettings:
        return cls(settings.nadal_friction or contact.mu0, settings.min_flange_angle,
                   settings.flange_climb_distance, settings.yq_filter, settings.wear_law,
                   settings.wheel_hardness,
                   settings.polygon_passes, settings.polygon_seed, settings.polygon_bins)


def assessment_settings_of(summary: Mapping[str, Any]) -> AssessmentSettings | None:
    """The :class:`AssessmentSettings` of a saved run from its ``summary.json`` (the
    resolved ``[assessment]`` table and mu0 of ``[contact]``); None for a run made before
    the table existed."""
    scenario = summary.get("scenario", {})
    table = scenario.get("assessment")
    mu0 = scenario.get("contact", {}).get("mu0")
    if not isinstance(table, Mapping) or mu0 is None:
        return None
    fields = {f.name for f in dataclasses.fields(AssessmentSettings)} - {"mu"}
    return AssessmentSettings(mu=table.get("nadal_friction") or mu0,
                              **{k: v for k, v in table.items() if k in fields})


def _wheels(data: Mapping[str, np.ndarray]) -> list[str]:
    return [str(w) for w in data.get("wheel_names", [])
            if f"contact.{w}.force_track" in data]


def _axles(data: Mapping[str, np.ndarray]) -> list[str]:
    """The axle names of the results (those of its wheels for results without them)."""
    axles = [str(a) for a in data.get("axle_names", [])]
    return axles or list(dict.fromkeys(names.axle_of(w) for w in _wheels(data)))


def _axle_wheels(axle: str) -> tuple[str, str]:
    """(left, right) wheel names of ``axle``."""
    return names.wheel_name(axle, "left"), names.wheel_name(axle, "right")


def assessment_series(data: Mapping[str, np.ndarray], a: AssessmentSettings) -> dict[str, np.ndarray]:
    """Derived time series of a detailed run (docs/results-format.md): per wheel Y, Q, Y/Q,
    the flange angle and its Nadal limit (:func:`trambogie.safety.wheel_series_track`), the
    wear number Tγ per contact and per wheel (:func:`trambogie.wear.wear_number`); per
    wheelset the guiding force ΣY (:func:`trambogie.safety.track_shift_force`)."""
    from trambogie import safety, wear

    out: dict[str, np.ndarray] = {}
    forces = {}
    for w in _wheels(data):
        ws = safety.wheel_series_track(data[f"contact.{w}.force_track"],
                                       data[f"contact.{w}.contact_angle"],
                                       data[f"contact.{w}.normal_force"], names.side_of(w), a.mu,
                                       a.min_flange_angle)
        tg = wear.wear_number(data[f"contact.{w}.creep_force"], data[f"contact.{w}.creepage"])
        tg = np.where(np.asarray(data[f"contact.{w}.active"], bool), tg, 0.0)
        for key, value in (("Y", ws.Y), ("Q", ws.Q), ("yq", ws.yq),
                           ("flange_angle", ws.flange_angle), ("nadal", ws.nadal),
                           ("tgamma", np.sum(tg, axis=1))):
            out[f"wheel.{w}.{key}"] = value
        out[f"contact.{w}.tgamma"] = tg
        forces[w] = ws.force_track
    for axle in _axles(data):
        left, right = _axle_wheels(axle)
        if left in forces and right in forces:
            out[f"axle.{axle}.guiding_force"] = safety.track_shift_force(forces[left],
                                                                         forces[right])
    return out


def filtered_yq(t: np.ndarray, series: Mapping[str, np.ndarray], wheel: str,
                cutoff: float) -> np.ndarray:
    """Y/Q of ``wheel`` from Y and Q low-pass filtered like the run guard's
    (:func:`trambogie.safety.causal_lowpass`; ``cutoff`` 0: unfiltered)."""
    from trambogie import safety

    y, q = series[f"wheel.{wheel}.Y"], series[f"wheel.{wheel}.Q"]
    return safety.derailment_quotient(safety.causal_lowpass(t, y, cutoff),
                                      safety.causal_lowpass(t, q, cutoff))


def _last(t: np.ndarray, a: AnalysisSettings) -> np.ndarray:
    return _window(t, float(t[-1]) - a.steady_window, float(t[-1]))


def _finite_stat(values: np.ndarray, reduce) -> float | None:
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    return float(reduce(v)) if v.size else None


def assessment_metrics(data: Mapping[str, np.ndarray], series: Mapping[str, np.ndarray],
                       a: AnalysisSettings, s: AssessmentSettings,
                       section: tuple[float, float] | None) -> dict:
    """Summary figures of the safety and wear quantities (docs/results-format.md):

    per wheel over the record and the last window: Y (max, mean), Q (mean), Y/Q (max,
    mean), the Nadal limit met in flange contact (min, mean), the flange angle (mean), Tγ
    (mean per contact and wheel); per wheelset the guiding force ΣY (max |ΣY|, mean over
    the last window; keyed by axle name); the flange-climb stretches of the criterion (post-processed); the
    EN 14363-style figures over ``section`` (track s, e.g. the circular curve).
    """
    from trambogie import safety

    t = np.asarray(data["t"], float)
    last = _last(t, a)
    wheels: dict[str, dict] = {}
    for w in _wheels(data):
        g = {k: np.asarray(series[f"wheel.{w}.{k}"]) for k in WHEEL_SERIES}
        tg_slot = np.asarray(series[f"contact.{w}.tgamma"])
        wheels[w] = {
            "Y_max_N": _finite_stat(g["Y"], np.max),
            "Y_mean_last_window_N": _finite_stat(g["Y"][last], np.mean),
            "Q_mean_last_window_N": _finite_stat(g["Q"][last], np.mean),
            "yq_max": _finite_stat(g["yq"], np.max),
            "yq_mean_last_window": _finite_stat(g["yq"][last], np.mean),
            "nadal_min": _finite_stat(g["nadal"], np.min),
            "nadal_mean_last_window": _finite_stat(g["nadal"][last], np.mean),
            "flange_angle_mean_last_window_rad": _finite_stat(g["flange_angle"][last], np.mean),
            "flange_contact_fraction_last_window": float(np.mean(np.isfinite(
                g["flange_angle"][last]))),
            "tgamma_mean_last_window_N": _finite_stat(g["tgamma"][last], np.mean),
            "tgamma_per_contact_mean_last_window_N": [float(np.mean(tg_slot[last, k]))
                                                       for k in range(tg_slot.shape[1])],
        }
    axles = {}
    for axle in _axles(data):
        key = f"axle.{axle}.guiding_force"
        if key in series:
            sy = np.asarray(series[key])
            axles[axle] = {"guiding_force_max_abs_N": float(np.max(np.abs(sy))),
                           "guiding_force_mean_last_window_N": float(np.mean(sy[last]))}
    s_track = np.asarray(data["track_s"], float)
    episodes = safety.flange_climb_episodes(
        t, s_track, {w: filtered_yq(t, series, w, s.yq_filter) for w in wheels},
        {w: series[f"wheel.{w}.nadal"] for w in wheels}, s.flange_climb_distance)
    out = {"wheels": wheels, "axles": axles, "nadal_friction": s.mu,
           "flange_climb": [e.as_dict() for e in episodes if e.flagged],
           "yq_above_nadal_stretches": len(episodes),
           "longest_stretch_above_nadal_m": max((e.distance for e in episodes), default=0.0)}
    if section is not None:
        try:
            ws = {w: safety.wheel_series_track(data[f"contact.{w}.force_track"],
                                               data[f"contact.{w}.contact_angle"],
                                               data[f"contact.{w}.normal_force"], names.side_of(w), s.mu,
                                               s.min_flange_angle) for w in wheels}
            q0 = float(np.mean([np.mean(ws[w].Q[:max(2, int(0.05 * t.size))]) for w in ws]))
            out["en14363"] = safety.assessment(
                t, s_track, ws, {ax: _axle_wheels(ax) for ax in axles}, q0,
                section=section)
        except ParameterError as exc:
            out["en14363"] = None
            out["en14363_note"] = str(exc)
    return out


def cycle_energy_metrics(data: Mapping[str, np.ndarray], wheel: str, frequency: float | None,
                         self_excited: bool | None, a: AnalysisSettings,
                         minimal_params: Any = None) -> dict:
    """The energy of ``wheel``'s tread contact (the inner leading wheel's, whose contact point
    ẏ_Rc follows) over one vibration period
    (:func:`trambogie.wear.cycle_energy` with the lateral creep force and ẏ_Rc), against the
    contact term of the minimal model's energy balance (10)-(11) for the same velocity
    amplitude Â: W_contact = −π Â² κ / ω with κ = k₂k₃/V₀ (Table 1, or ``minimal_params``),
    and the critical κ_c = −d_A d_R/(d_A + d_R) of (12).  The period: the last of the record
    for a self-excited run, else the last one of the first analysis window (the ringing
    after the entry)."""
    from trambogie import wear
    from trambogie.minimal import energy
    from trambogie.minimal.params import load_minimal

    if not frequency:
        raise ParameterError("no vibration frequency: no period to integrate over")
    t = np.asarray(data["t"], float)
    period = 1.0 / frequency
    t_end = float(t[-1]) if self_excited else min(
        float(t[-1]), a.curve_entry_time + a.transient + a.steady_window)
    fy = np.asarray(data[f"contact.{wheel}.creep_force"])[:, 0, 1]
    v = np.asarray(data["yRc_dot"], float)
    e = wear.cycle_energy(t, fy, v, period, t_end)
    sel = _window(t, t_end - period, t_end)
    amplitude = 0.5 * float(np.ptp(v[sel]))
    omega = 2.0 * math.pi * frequency
    p = load_minimal() if minimal_params is None else minimal_params
    kappa = energy.creep_damping(p)
    kappa_c = -p.dA * p.dR / (p.dA + p.dR)
    kappa_eff = -e.fed_into_vibration * omega / (math.pi * amplitude**2) if amplitude > 0 else None
    return {"window_s": [e.t_start, e.t_start + e.period], "period_s": e.period,
            "vRc_amplitude": amplitude, "dissipated_J": e.dissipated,
            "steady_part_J": e.steady_part, "fed_into_vibration_J": e.fed_into_vibration,
            "minimal_model_fed_J": -math.pi * amplitude**2 * kappa / omega,
            "contact_damping_N_s_m": kappa_eff, "minimal_model_kappa_N_s_m": kappa,
            "minimal_model_critical_kappa_N_s_m": kappa_c}


def polygon_metrics(data: Mapping[str, np.ndarray], wheel: str, t_from: float,
                    frequency: float | None, s: AssessmentSettings,
                    passes: int | None = None, seed: int | None = None) -> tuple[dict, Any]:
    """Rim wear of ``wheel`` accumulated over repeated passes of the record from ``t_from``
    (random wheel angle at the start of each, seeded; :func:`trambogie.wear.accumulate_passes`)
    with the scenario's wear law (USFD Tγ/A or Archard), its circumferential order spectrum
    of the depth per pass (band: the mean tread contact width 2b), and the dominant order
    against eq. (24) for the run's frequency, the wheel's rolling speed and rolling radius.

    Returns (summary dict, the :class:`trambogie.wear.RimWear`)."""
    from trambogie import wear

    t = np.asarray(data["t"], float)
    sel = t >= t_from - 1e-12
    if np.count_nonzero(sel) < 3:
        raise ParameterError(f"no samples after t = {t_from:g} s for the rim wear")
    key = f"contact.{wheel}"
    theta = np.asarray(data[f"wheel.{wheel}.spin_angle"], float)[sel]
    speed = np.asarray(data[f"wheel.{wheel}.rolling_speed"], float)[sel]
    normal = np.asarray(data[f"{key}.normal_force"], float)[sel]
    creep = np.asarray(data[f"{key}.creepage"], float)[sel]
    force = np.asarray(data[f"{key}.creep_force"], float)[sel]
    ab = np.asarray(data[f"{key}.semi_axes"], float)[sel]
    active = np.asarray(data[f"{key}.active"], bool)[sel]
    tg = np.where(active, wear.wear_number(force, creep), 0.0)
    area = math.pi * ab[..., 0] * ab[..., 1]
    if s.wear_law == "usfd":
        rate = wear.USFDWear().volume_rate(np.maximum(tg, 0.0), area, speed[:, None])
    else:
        rate = wear.ArchardWear(s.wheel_hardness).volume_rate(normal, creep, speed[:, None], ab)
    rate = np.where(active, rate, 0.0)
    main = np.argmax(normal, axis=1)  # the patch of the most loaded contact smears the wear
    half_length = ab[np.arange(ab.shape[0]), main, 0]
    position = np.asarray(data[f"{key}.position"], float)[sel]
    rim_key = f"body.{names.wheel_body_names(wheel)[-1]}.position"
    centre = np.asarray(data.get(rim_key, np.full((t.size, 3), np.nan)),
                        float)[sel]
    radius = float(np.nanmedian(np.linalg.norm(
        (centre - position[np.arange(main.size), main])[:, [0, 2]], axis=1)))
    if not math.isfinite(radius):
        raise ParameterError(f"the results hold no {rim_key} (save_bodies)")
    passes = s.polygon_passes if passes is None else passes
    seed = s.polygon_seed if seed is None else seed
    rim = wear.accumulate_passes(t[sel], theta, np.sum(rate, axis=1), half_length, passes, seed,
                                 s.polygon_bins, radius)
    band = 2.0 * float(np.median(ab[np.arange(main.size), main, 1]))
    spec = rim.spectrum(band_width=band)
    v = float(np.mean(speed))
    predicted = wear.predicted_order(frequency, v, 2.0 * radius) if frequency else None
    top = min(POLYGON_MAX_ORDER, int(spec.orders[-1]))
    dominant, amp = spec.dominant(1, top)
    depth = rim.depth(band) / rim.passes
    amplitudes = np.asarray(spec.amplitude[1:top + 1], dtype=float)
    ranked = [int(k) + 1 for k in np.argsort(-amplitudes)]
    near = None if predicted is None or not 1 <= round(predicted) <= top else int(round(predicted))
    return ({"wheel": wheel, "wear_law": s.wear_law, "passes": passes, "seed": seed,
             "bins": s.polygon_bins, "t_from_s": t_from, "rolling_radius_m": radius,
             "rolling_speed_m_s": v, "band_width_m": band,
             "frequency_hz": frequency, "predicted_order_eq24": predicted,
             "dominant_order": dominant, "dominant_amplitude_m": amp,
             "strongest_orders": ranked[:POLYGON_STRONGEST],
             "eq24_nearest_order": near,
             "eq24_nearest_order_rank": None if near is None else ranked.index(near) + 1,
             "eq24_nearest_order_amplitude_m": None if near is None else float(amplitudes[near - 1]),
             "mean_depth_per_pass_m": float(np.mean(depth)),
             "worn_volume_per_pass_m3": rim.total_volume / rim.passes,
             "orders": [int(o) for o in spec.orders[:top + 1]],
             "amplitude_m": [float(x) for x in spec.amplitude[:top + 1]]}, rim)


def _noted(notes: list[str], what: str, compute):
    """``compute()``, or None with a note when its input does not allow it."""
    try:
        return compute()
    except ParameterError as exc:
        notes.append(f"{what}: {exc}")
        return None


def assessment_summary(scenario: Any, data: Mapping[str, np.ndarray], metrics: Mapping) -> dict:
    """The issue-14 part of ``summary.json`` for a run of ``scenario``: the track's cant
    figures (:func:`trambogie.track_cant.cant_summary`: cant deficiency, uncompensated
    lateral acceleration), ``assessment`` (:func:`assessment_metrics` over the circular
    curve), ``cycle_energy`` of the inner leading contact (:func:`cycle_energy_metrics`)
    and ``polygon`` of the inner leading rim from the curve entry (:func:`polygon_metrics`,
    without the spectrum's raw lists beyond ``POLYGON_MAX_ORDER``)."""
    from trambogie.track_cant import cant_summary

    track = scenario.track()
    s = scenario.settings
    a = AnalysisSettings.from_scenario(s)
    settings = AssessmentSettings.from_scenario(s, scenario.contact)
    notes: list[str] = []
    out: dict[str, Any] = {"track_design": cant_summary(track, track.cant, s.speed)}
    if not _wheels(data):
        return {**out, "assessment_notes": ["the results hold no contact force_track rows"]}
    series = assessment_series(data, settings)
    section = (track.curve_start, track.curve_start + track.curve_length)
    inner = names.roles_of(data, track.inner_side)["inner_leading_wheel"]
    out["assessment"] = _noted(notes, "assessment", lambda: assessment_metrics(
        data, series, a, settings, section))
    f = metrics.get("vibration_frequency_hz")
    out["cycle_energy"] = _noted(notes, "cycle_energy", lambda: cycle_energy_metrics(
        data, inner, f, metrics.get("self_excited"), a))
    poly = _noted(notes, "polygon", lambda: polygon_metrics(
        data, inner, s.curve_entry_time, f, settings))
    out["polygon"] = None if poly is None else poly[0]
    out["assessment_notes"] = notes
    return out
