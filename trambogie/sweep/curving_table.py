"""The detailed bogie's steady curving as smooth functions of curve radius and speed.

Map 1 of issue 13 (``trambogie sweep curving_map`` or ``self_excitation_map``, whose tables
hold the same curving outputs) stores, per point, the leading wheelset's angle of attack γ
and the inner leading wheel's tread normal force F_N at the track-centre radius R and the
running speed v.  The minimal model's two-parameter continuation in (r_C, v_outer)
(:mod:`trambogie.minimal.bifurcation2`, Zehetbauer, Edelmann & Plöchl, VSD 2023, Table 1:
r_C = R + l/2, v_outer = v r_C / R) needs γ and F_N between the stored points and with
derivatives, so they are interpolated here.

Interpolation
-------------
Coordinates x = (ln R − mean)/spread and y = (ln v − mean)/spread of the stored points
(centred and scaled to unit spread, so that neither axis dominates the radial distances).
In (ln R, ln v) the presets' grids are nearly uniform (log radius axis, speeds 4 … 100 km/h
roughly geometric) and their domain is convex: the lateral-acceleration limit
v²/R = const is a straight line there.
Interpolated quantities: ln|γ| (|γ| falls nearly as a power of R: ln|γ| is close to linear
in ln R, which the polynomial tail of the interpolant carries exactly) and F_N [N].
Interpolant: a radial-basis-function interpolant with the polyharmonic kernel r³ and a
linear polynomial tail (:class:`scipy.interpolate.RBFInterpolator`, ``kernel="cubic"``,
``degree=1``), which passes through every stored value (smoothing 0), is twice
continuously differentiable everywhere (the continuation differentiates f(x; r_C, v_outer)
numerically in the parameters) and, outside the stored points, continues as the best
linear fit plus decaying r³ corrections: a power law of R in γ.

Where it extrapolates
---------------------
Outside the convex hull of the stored (ln R, ln v) points: below the table's slowest speed
(the 4 km/h line of the presets, which stands for the quasi-static limit), above its
largest radius or speed, below its smallest radius, and beyond the sweep's ``where``
limit (v²/R ≤ 0.8 m/s² in the presets).  :meth:`CurvingTable.inside` tells; the R × V
continuation reports for every point of its curves whether it lies inside.

The angle of attack's kink where the leading wheelset leaves the two-flange (diagonal)
position for the outer flange alone (R ≈ 120 m for the generic bogie) is rounded by the
interpolant over about one grid spacing.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
from scipy.interpolate import RBFInterpolator
from scipy.spatial import Delaunay

from trambogie.errors import UserError

REQUIRED = ("radius", "speed", "aoa_leading", "inner_normal_force")
# Fewest stored points for a two-dimensional interpolant with a linear tail that is more
# than a plane through three points.
MIN_POINTS = 6


@dataclass(frozen=True)
class CurvingTable:
    """γ(R, v) and F_N(R, v) of a stored steady-curving map (module docstring).

    Attributes
    ----------
    radius, speed : the stored points, track-centre radius [m] and running speed [m/s].
    gamma : angle of attack of the leading wheelset [rad] (one sign throughout).
    normal_force : tread normal force of the inner leading wheel [N].
    source : the file read (for messages).
    """

    radius: np.ndarray
    speed: np.ndarray
    gamma: np.ndarray
    normal_force: np.ndarray
    source: str

    def __post_init__(self):
        x = self._coordinates(self.radius, self.speed, fit=True)
        sign = np.sign(self.gamma[0])
        object.__setattr__(self, "_sign", float(sign))
        object.__setattr__(self, "_gamma", RBFInterpolator(
            x, np.log(np.abs(self.gamma)), kernel="cubic", degree=1))
        object.__setattr__(self, "_force", RBFInterpolator(
            x, self.normal_force, kernel="cubic", degree=1))
        object.__setattr__(self, "_hull", Delaunay(x))

    def _coordinates(self, radius, speed, fit: bool = False) -> np.ndarray:
        u = np.log(np.asarray(radius, dtype=float))
        v = np.log(np.asarray(speed, dtype=float))
        if fit:
            object.__setattr__(self, "_centre", (u.mean(), v.mean()))
            object.__setattr__(self, "_spread", (max(u.std(), 1e-12), max(v.std(), 1e-12)))
        (cu, cv), (su, sv) = self._centre, self._spread
        return np.column_stack([(u - cu) / su, (v - cv) / sv])

    def gamma_at(self, radius, speed) -> np.ndarray:
        """Angle of attack [rad] at track-centre radius [m] and speed [m/s] (arrays)."""
        x = self._coordinates(np.atleast_1d(radius), np.atleast_1d(speed))
        return self._sign * np.exp(self._gamma(x))

    def normal_force_at(self, radius, speed) -> np.ndarray:
        """Inner leading tread normal force [N] at radius [m] and speed [m/s] (arrays)."""
        return self._force(self._coordinates(np.atleast_1d(radius), np.atleast_1d(speed)))

    def inside(self, radius, speed) -> np.ndarray:
        """Whether (radius, speed) lies in the convex hull of the stored points (bool
        array): outside, the values are extrapolated."""
        x = self._coordinates(np.atleast_1d(radius), np.atleast_1d(speed))
        return self._hull.find_simplex(x) >= 0

    # -- the minimal model's curve parameters (Table 1: r_C at the outer wheel) --------------

    def overrides(self, track_width: float) -> Callable[[float, float], dict[str, float]]:
        """``derived`` of :class:`~trambogie.minimal.bifurcation2.Family2` in
        (rC, v_outer): {gamma, FN} at R = rC − l/2, v = v_outer R / rC (``track_width`` = l
        of the minimal model [m])."""

        def derived(rC: float, v_outer: float) -> dict[str, float]:
            radius, speed = track_centre(rC, v_outer, track_width)
            return {"gamma": float(self.gamma_at(radius, speed)[0]),
                    "FN": float(self.normal_force_at(radius, speed)[0])}

        return derived

    def outer_box(self, track_width: float) -> tuple[tuple[float, float], tuple[float, float]]:
        """The stored points' range in (rC [m], v_outer [m/s])."""
        rC = self.radius + 0.5 * track_width
        v = self.speed * rC / self.radius
        return (float(rC.min()), float(rC.max())), (float(v.min()), float(v.max()))


def track_centre(rC, v_outer, track_width: float):
    """(R, v) of the track centre for the outer wheel's (r_C, v_outer) (Table 1 convention:
    the bogie turns at v/R = v_outer/r_C)."""
    radius = np.asarray(rC, dtype=float) - 0.5 * track_width
    return radius, np.asarray(v_outer, dtype=float) * radius / np.asarray(rC, dtype=float)


def load_curving_table(path: str | Path, what: str = "--curving") -> CurvingTable:
    """The converged, successful points of a steady-curving sweep.

    ``path``: a sweep results directory (``OUT`` of ``trambogie sweep``) or its
    ``results.parquet``; ``what`` names the option in messages.  Errors name the file and
    what is missing.
    """
    path = Path(path)
    file = path / "results.parquet" if path.is_dir() else path
    if not file.is_file():
        raise UserError(f"{what} {path}: no such file or sweep results directory (run "
                        "`trambogie sweep curving_map` or `self_excitation_map` first)")
    try:
        table = pq.read_table(file)
    except Exception as exc:  # noqa: BLE001 - pyarrow raises several types for a bad file
        raise UserError(f"{what} {file}: not a Parquet table ({exc})") from None
    missing = [c for c in REQUIRED if c not in table.column_names]
    if missing:
        raise UserError(f"{what} {file}: no column {', '.join(missing)} (a table of "
                        "`compute = \"curving\"` or \"self_excitation\" is needed)")
    data = table.to_pydict()
    n = table.num_rows
    status = data.get("status", ["ok"] * n)
    converged = data.get("converged", [True] * n)
    rows = [k for k in range(n) if status[k] == "ok" and converged[k]
            and all(data[c][k] is not None and np.isfinite(data[c][k]) for c in REQUIRED)]
    if len(rows) < MIN_POINTS:
        raise UserError(f"{what} {file}: {len(rows)} converged points, need at least "
                        f"{MIN_POINTS} over radius and speed")
    cols = {c: np.array([data[c][k] for k in rows], dtype=float) for c in REQUIRED}
    gamma = cols["aoa_leading"]
    if not (np.all(gamma < 0) or np.all(gamma > 0)):
        raise UserError(f"{what} {file}: the angle of attack changes sign or is zero "
                        "(the map is not one of steady curving in one direction)")
    if np.any(cols["radius"] <= 0) or np.any(cols["speed"] <= 0):
        raise UserError(f"{what} {file}: radius and speed must be positive (the "
                        "interpolation is over their logarithms)")
    if np.ptp(np.log(cols["radius"])) == 0 or np.ptp(cols["speed"]) == 0:
        raise UserError(f"{what} {file}: the points do not span radius and speed (a map "
                        "over both is needed)")
    return CurvingTable(cols["radius"], cols["speed"], gamma, cols["inner_normal_force"],
                        str(file))


__all__ = ["CurvingTable", "load_curving_table", "track_centre"]
