"""Cant (superelevation), gradient and the quasi-static lateral balance in curves.

A plain numerical library, to be plugged into :class:`trambogie.track.Track` (which is still
plane); it uses the track's conventions (x along the track, y to the left, z up; signed
curvature κ > 0 in a left curve).

Definitions (EN 13803 "Track alignment design parameters", symbols of the standard)
--------------------------------------------------------------------------------------
- Cant D [m]: height of the outer rail's running table above the inner one, measured over
  the rail-centre distance e [m] (e = 1.500 m for standard gauge, :data:`RAIL_CENTRE_DISTANCE`);
  cant angle φ = arcsin(D/e).
- Equilibrium cant D_eq = e V²/(g R); cant deficiency I = D_eq − D (cant excess when < 0).
- Uncompensated lateral acceleration in the track plane, EN 13803's linearised form
  a_q = V²/R − g D/e = g I/e; exact for a rigid canted plane:
  a_q = (V²/R) cos φ − g sin φ (:func:`uncompensated_lateral_acceleration`, ``exact=True``).
- Equilibrium speed V_eq = sqrt(g R D/e) (exact: sqrt(g R tan φ)), where a_q = 0.
  In practical units I [mm] = 11.8 V[km/h]²/R[m] − D[mm] for e = 1500 mm.

Along the track (:class:`Cant`): D(s) is 0 on the straight, runs out linearly along the
clothoid (the usual "linear cant run-out coinciding with the transition curve") and is
constant in the circular curve; with no transition it runs out over a given length ending
at the curve start.  On a clothoid with linear run-out both V²κ(s) and g D(s)/e are linear in
s, so a_q ramps linearly from 0 to its value in the curve.  The cant is made by rotating the
track plane about the inner rail (``pivot="inner"``, the usual practice: the low rail keeps
the longitudinal profile; the centre line rises by D/2) or about the centre line
(``pivot="centre"``).  Signed roll of the track plane about its x axis (right-hand rule,
positive when the left rail is higher): ρ = −sign(κ) φ, negative in a left curve.

Gradient (:class:`Gradient`): longitudinal slope i(s) = dz/ds [-] (positive rising in the
running direction), piecewise linear in s, so that a change of gradient with a vertical
curve of radius R_v is the standard parabola of length R_v |Δi| centred on the point of
intersection (its offset from the intersection is R_v Δi²/8).

:func:`track_frame` composes the canted, graded track frame: origin and rotation
Rz(ψ) Ry(−θ) Rx(ρ) (heading ψ, pitch θ = atan i, roll ρ), rotated about the pivot.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal

import numba
import numpy as np
from numpy.typing import ArrayLike

from trambogie.params import ParameterError

GRAVITY = 9.80665  # m/s², standard gravity
RAIL_CENTRE_DISTANCE = 1.500  # m, standard gauge (EN 13803)
PIVOTS = ("inner", "centre")


# ---- closed forms ---------------------------------------------------------------------------
def _positive(name: str, value: ArrayLike) -> np.ndarray:
    value = np.asarray(value, dtype=float)
    if np.any(~(value > 0)):
        raise ParameterError(f"cant: {name} must be > 0, got {value}")
    return value


def cant_angle(cant: ArrayLike, rail_centre_distance: float = RAIL_CENTRE_DISTANCE) -> np.ndarray:
    """Cant angle φ = arcsin(D/e) [rad] of the cant D [m] over the rail-centre distance e [m]."""
    e = float(_positive("rail_centre_distance", rail_centre_distance))
    cant = np.asarray(cant, dtype=float)
    if np.any(np.abs(cant) >= e):
        raise ParameterError(f"cant: cant {cant} m must be smaller than the rail-centre "
                             f"distance {e} m")
    return np.arcsin(cant / e)


def equilibrium_cant(speed: ArrayLike, radius: ArrayLike,
                     rail_centre_distance: float = RAIL_CENTRE_DISTANCE) -> np.ndarray:
    """Equilibrium cant D_eq = e V²/(g R) [m] (EN 13803) at the speed V [m/s] on radius R [m]."""
    radius = _positive("radius", radius)
    return rail_centre_distance * np.asarray(speed, dtype=float) ** 2 / (GRAVITY * radius)


def cant_deficiency(speed: ArrayLike, radius: ArrayLike, cant: ArrayLike,
                    rail_centre_distance: float = RAIL_CENTRE_DISTANCE) -> np.ndarray:
    """Cant deficiency I = D_eq − D [m] (negative: cant excess)."""
    return equilibrium_cant(speed, radius, rail_centre_distance) - np.asarray(cant, dtype=float)


def uncompensated_lateral_acceleration(speed: ArrayLike, radius: ArrayLike, cant: ArrayLike,
                                       rail_centre_distance: float = RAIL_CENTRE_DISTANCE,
                                       exact: bool = False) -> np.ndarray:
    """Uncompensated lateral acceleration a_q [m/s²] in the track plane, positive outwards.

    ``exact=False``: EN 13803's a_q = V²/R − g D/e; ``exact=True``: the rigid canted plane's
    (V²/R) cos φ − g sin φ (they differ by O(φ²)).
    """
    radius = _positive("radius", radius)
    v2 = np.asarray(speed, dtype=float) ** 2
    if not exact:
        return v2 / radius - GRAVITY * np.asarray(cant, dtype=float) / rail_centre_distance
    phi = cant_angle(cant, rail_centre_distance)
    return v2 / radius * np.cos(phi) - GRAVITY * np.sin(phi)


def equilibrium_speed(radius: ArrayLike, cant: ArrayLike,
                      rail_centre_distance: float = RAIL_CENTRE_DISTANCE,
                      exact: bool = False) -> np.ndarray:
    """Speed [m/s] at which a_q = 0: sqrt(g R D/e) (exact: sqrt(g R tan φ))."""
    radius = _positive("radius", radius)
    cant = np.asarray(cant, dtype=float)
    if np.any(cant < 0):
        raise ParameterError(f"cant: cant {cant} m must be >= 0 for an equilibrium speed")
    if not exact:
        return np.sqrt(GRAVITY * radius * cant / rail_centre_distance)
    return np.sqrt(GRAVITY * radius * np.tan(cant_angle(cant, rail_centre_distance)))


# ---- profiles along the track ---------------------------------------------------------------
@numba.njit(cache=True)
def piecewise_linear_nb(stations, values, cumulative, s: float) -> tuple[float, float]:
    """(value, integral from the first station) at ``s`` of a :class:`PiecewiseLinear`
    (its arrays :attr:`PiecewiseLinear.arrays`; right-continuous at a step, constant beyond
    the ends).  The one evaluation of the profiles: the numpy methods call it too."""
    n = stations.shape[0]
    s0, v0 = stations[0], values[0]
    if n == 1:
        return v0, v0 * (s - s0)
    if s < s0:
        return v0, v0 * (s - s0)
    if s > stations[n - 1]:
        return values[n - 1], cumulative[n - 1] + values[n - 1] * (s - stations[n - 1])
    i = np.searchsorted(stations, s, side="right") - 1  # the last knot <= s
    i = min(max(i, 0), n - 2)
    length = stations[i + 1] - stations[i]
    u = 1.0  # a zero-length piece (a step) is only met at the ends: take its far side
    if length > 0.0:
        u = min(max((s - stations[i]) / length, 0.0), 1.0)
    value = values[i] + u * (values[i + 1] - values[i])
    return value, cumulative[i] + 0.5 * (values[i] + value) * (s - stations[i])


@numba.njit(cache=True)
def _piecewise_many_nb(stations, values, cumulative, s, out_value, out_integral) -> None:
    for k in range(s.shape[0]):
        out_value[k], out_integral[k] = piecewise_linear_nb(stations, values, cumulative, s[k])


@dataclass(frozen=True)
class PiecewiseLinear:
    """A function of arc length, linear between knots and constant beyond the ends.

    stations : (K,) non-decreasing arc lengths [m]; values : (K,) values (any unit).
    A repeated station is a step.
    """

    stations: tuple[float, ...]
    values: tuple[float, ...]
    _s: np.ndarray = field(init=False, repr=False, compare=False)
    _v: np.ndarray = field(init=False, repr=False, compare=False)
    _cum: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        s = np.asarray(self.stations, dtype=float)
        v = np.asarray(self.values, dtype=float)
        if s.ndim != 1 or s.shape != v.shape or s.size < 1:
            raise ParameterError("profile: stations and values must be 1-D of equal length >= 1")
        if not (np.all(np.isfinite(s)) and np.all(np.isfinite(v))):
            raise ParameterError("profile: stations and values must be finite")
        if np.any(np.diff(s) < 0):
            raise ParameterError(f"profile: stations {self.stations} must not decrease")
        object.__setattr__(self, "_s", s)
        object.__setattr__(self, "_v", v)
        object.__setattr__(self, "_cum", np.concatenate(
            [[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(s))]))

    @classmethod
    def constant(cls, value: float) -> PiecewiseLinear:
        return cls((0.0,), (float(value),))

    @property
    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(stations, values, cumulative integral at the stations) for
        :func:`piecewise_linear_nb`."""
        return self._s, self._v, self._cum

    def _both(self, s: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        s = np.asarray(s, dtype=float)
        flat = np.ascontiguousarray(s.reshape(-1))
        value, integral = np.empty(flat.size), np.empty(flat.size)
        _piecewise_many_nb(self._s, self._v, self._cum, flat, value, integral)
        return value.reshape(s.shape), integral.reshape(s.shape)

    def __call__(self, s: ArrayLike) -> np.ndarray:
        """Value at ``s`` [m] (right-continuous at a step)."""
        return self._both(s)[0]

    def left(self, s: ArrayLike) -> np.ndarray:
        """Left-hand limit at ``s`` (differs from the value at a step)."""
        return self._evaluate(np.asarray(s, dtype=float), "left")

    def _evaluate(self, s: np.ndarray, side: str) -> np.ndarray:
        st, v = self._s, self._v
        if st.size == 1:
            return np.full(s.shape, v[0])
        # the piece (i, i+1) holding s: the last knot <= s (right) or the first >= s (left)
        i = np.searchsorted(st, s, side="right") - 1 if side == "right" else \
            np.searchsorted(st, s, side="left") - 1
        i = np.clip(i, 0, st.size - 2)
        length = st[i + 1] - st[i]
        # a zero-length piece (a step) is only met at the ends: take its far side
        step = np.full_like(s, 1.0 if side == "right" else 0.0)
        u = np.clip(np.divide(s - st[i], length, out=step, where=length > 0), 0.0, 1.0)
        out = v[i] + u * (v[i + 1] - v[i])
        return np.where(s < st[0], v[0], np.where(s > st[-1], v[-1], out))

    def slope(self, s: ArrayLike) -> np.ndarray:
        """d/ds at ``s`` (the right-hand value at a knot; 0 beyond the ends)."""
        s = np.asarray(s, dtype=float)
        ds, dv = np.diff(self._s), np.diff(self._v)
        seg = np.divide(dv, ds, out=np.zeros_like(dv), where=ds > 0)
        i = np.searchsorted(self._s, s, side="right") - 1
        inside = (i >= 0) & (i < seg.size)
        return np.where(inside, seg[np.clip(i, 0, seg.size - 1)], 0.0) if seg.size else \
            np.zeros(s.shape)

    def segment_slopes(self) -> np.ndarray:
        """(K-1,) slope of each piece; ±inf for a step (repeated station, different values)."""
        ds, dv = np.diff(self._s), np.diff(self._v)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(ds > 0, dv / np.where(ds > 0, ds, 1.0), np.sign(dv) * np.inf)

    def integral(self, s: ArrayLike) -> np.ndarray:
        """∫ from the first station to ``s`` [value · m] (exact for the linear pieces)."""
        return self._both(s)[1]


@dataclass(frozen=True)
class Cant:
    """Cant D(s) [m] along a track (module docstring).

    Parameters
    ----------
    profile : D(s) [m], >= 0 (the outer rail is the higher one).
    curve_sign : +1 for a left curve, −1 for a right curve (which rail is outer).
    rail_centre_distance : e [m].
    pivot : "inner" (rotate about the inner rail) or "centre".
    """

    profile: PiecewiseLinear
    curve_sign: float = 1.0
    rail_centre_distance: float = RAIL_CENTRE_DISTANCE
    pivot: Literal["inner", "centre"] = "inner"

    def __post_init__(self) -> None:
        if self.curve_sign not in (1.0, -1.0):
            raise ParameterError(f"cant: curve_sign {self.curve_sign!r} must be +1 or -1")
        if self.pivot not in PIVOTS:
            raise ParameterError(f"cant: pivot {self.pivot!r} must be one of {PIVOTS}")
        e = self.rail_centre_distance
        if not e > 0:
            raise ParameterError(f"cant: rail_centre_distance {e!r} m must be > 0")
        values = np.asarray(self.profile.values)
        if np.any(values < 0) or np.any(values >= 0.5 * e):
            raise ParameterError(f"cant: cant values {tuple(values)} m must be in [0, e/2)")

    @classmethod
    def for_track(cls, track, cant: float, run_out_length: float | None = None,
                  rail_centre_distance: float = RAIL_CENTRE_DISTANCE,
                  pivot: Literal["inner", "centre"] = "inner") -> Cant:
        """Cant ``cant`` [m] in the circular curve of a :class:`trambogie.track.Track`.

        The run-out is linear along the clothoid; a track without one needs
        ``run_out_length`` [m], and the run-out then ends at the curve start (on the
        straight: a cant ramp without a transition curve).
        """
        if not cant >= 0:
            raise ParameterError(f"cant: cant = {cant!r} m must be >= 0")
        start, end = track.curve_entry, track.curve_start
        if track.transition_length > 0.0:
            if run_out_length is not None and abs(run_out_length - track.transition_length) > 1e-9:
                raise ParameterError(
                    f"cant: run_out_length {run_out_length} m differs from the transition "
                    f"length {track.transition_length} m; the run-out follows the clothoid")
        else:
            if cant > 0 and not (run_out_length is not None and run_out_length > 0):
                raise ParameterError("cant: a track without a transition curve needs "
                                     "run_out_length > 0 m for its cant ramp")
            start = end - (run_out_length or 0.0)
        profile = PiecewiseLinear((start, end), (0.0, float(cant))) if end > start else \
            PiecewiseLinear.constant(0.0 if cant == 0 else float(cant))
        return cls(profile, track.sign, rail_centre_distance, pivot)

    def cant(self, s: ArrayLike) -> np.ndarray:
        """D(s) [m]."""
        return self.profile(s)

    def cant_gradient(self, s: ArrayLike) -> np.ndarray:
        """dD/ds [m/m] (the run-out ramp's slope; EN 13803 limits it in mm/m)."""
        return self.profile.slope(s)

    def cant_rate(self, s: ArrayLike, speed: float) -> np.ndarray:
        """Rate of change of cant dD/dt = V dD/ds [m/s] at speed V [m/s]."""
        return speed * self.cant_gradient(s)

    def angle(self, s: ArrayLike) -> np.ndarray:
        """Cant angle φ(s) = arcsin(D/e) [rad], >= 0."""
        return cant_angle(self.cant(s), self.rail_centre_distance)

    def roll(self, s: ArrayLike) -> np.ndarray:
        """Signed roll ρ(s) of the track plane about its x axis [rad] (left side up > 0)."""
        return -self.curve_sign * self.angle(s)

    def origin_shift(self, s: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """(lateral, vertical) shift [m] of the centre line by the rotation about the pivot,
        in the un-canted track frame: y_p (1 − cos ρ), −y_p sin ρ, with the pivot at
        y_p = sign(κ) e/2 (inner rail) or 0 (centre); the centre line rises by D/2 for
        ``pivot="inner"``."""
        rho = self.roll(s)
        y_p = self.pivot_lateral
        return y_p * (1.0 - np.cos(rho)), -y_p * np.sin(rho)

    @property
    def pivot_lateral(self) -> float:
        """Lateral position y_p [m] of the pivot in the un-canted frame: the inner rail's
        sign(κ) e/2 (``pivot="inner"``) or 0 (the centre line)."""
        return self.curve_sign * 0.5 * self.rail_centre_distance if self.pivot == "inner" else 0.0


@dataclass(frozen=True)
class Gradient:
    """Longitudinal gradient i(s) = dz/ds [-] of the centre line (module docstring).

    profile : i(s), piecewise linear (a linear piece between two constant gradients is a
    parabolic vertical curve).  Elevation z(s) is 0 at the first station.
    """

    profile: PiecewiseLinear

    def __post_init__(self) -> None:
        if np.any(np.abs(np.asarray(self.profile.values)) >= 1.0):
            raise ParameterError(f"gradient: values {self.profile.values} must be |i| < 1")

    @classmethod
    def constant(cls, gradient: float) -> Gradient:
        """A constant gradient [-] (e.g. 0.04 for 40 ‰), elevation 0 at s = 0."""
        return cls(PiecewiseLinear.constant(float(gradient)))

    @classmethod
    def with_vertical_curves(cls, s_start: float, gradients: Sequence[float],
                             changes: Sequence[float], radius: float) -> Gradient:
        """Constant ``gradients`` [-] changing at the stations ``changes`` [m] (one fewer),
        each change rounded by a parabolic vertical curve of radius ``radius`` [m] centred
        on it; the elevation is 0 at ``s_start``."""
        if len(changes) != len(gradients) - 1:
            raise ParameterError("gradient: need one change station fewer than gradients")
        if not radius > 0:
            raise ParameterError(f"gradient: vertical curve radius {radius!r} m must be > 0")
        stations, values = [float(s_start)], [float(gradients[0])]
        for s_c, i0, i1 in zip(changes, gradients[:-1], gradients[1:], strict=True):
            half = 0.5 * radius * abs(i1 - i0)
            if s_c - half < stations[-1]:
                raise ParameterError(f"gradient: the vertical curve at s = {s_c} m overlaps the "
                                     "previous one or the start")
            stations += [s_c - half, s_c + half]
            values += [float(i0), float(i1)]
        return cls(PiecewiseLinear(tuple(stations), tuple(values)))

    def gradient(self, s: ArrayLike) -> np.ndarray:
        """i(s) [-]."""
        return self.profile(s)

    def elevation(self, s: ArrayLike) -> np.ndarray:
        """z(s) [m] of the centre line relative to the first station."""
        return self.profile.integral(s)

    def pitch(self, s: ArrayLike) -> np.ndarray:
        """θ(s) = atan i(s) [rad], nose up when rising."""
        return np.arctan(self.gradient(s))


# ---- along the track ------------------------------------------------------------------------
def lateral_acceleration(track, cant: Cant | None, speed: float, s: ArrayLike,
                         exact: bool = False) -> np.ndarray:
    """Uncompensated lateral acceleration a_q(s) [m/s²] at speed V [m/s], positive outwards
    (cant deficiency), from the track's curvature and the cant (module docstring)."""
    s = np.asarray(s, dtype=float)
    kappa = np.abs(np.vectorize(track.curvature, otypes=[float])(s))
    d = np.zeros_like(s) if cant is None else cant.cant(s)
    e = RAIL_CENTRE_DISTANCE if cant is None else cant.rail_centre_distance
    if not exact:
        return speed * speed * kappa - GRAVITY * d / e
    phi = np.arcsin(d / e)
    return speed * speed * kappa * np.cos(phi) - GRAVITY * np.sin(phi)


@numba.njit(cache=True)
def track_frame_nb(x: float, y: float, psi: float, rho: float, theta: float, z: float,
                   y_pivot: float, R, O) -> None:
    """The canted, graded track frame (compiled; :func:`track_frame`): rotation
    R = Rz(ψ) Ry(−θ) Rx(ρ) (3, 3) track → global and origin O (3,) of the centre line at
    plan position (x, y) [m], elevation z [m], rotated by the roll ρ about the pivot at
    lateral y_pivot [m] of the un-canted frame (0: the centre line)."""
    cz, sz = math.cos(psi), math.sin(psi)
    ct, st = math.cos(theta), math.sin(theta)
    cr, sr = math.cos(rho), math.sin(rho)
    # Rg = Rz(psi) Ry(-theta): columns t (along), n (lateral, horizontal), k (normal)
    tx, ty, tz = cz * ct, sz * ct, st
    nx, ny = -sz, cz
    kx, ky, kz = -cz * st, -sz * st, ct
    R[0, 0], R[1, 0], R[2, 0] = tx, ty, tz
    R[0, 1], R[1, 1], R[2, 1] = cr * nx + sr * kx, cr * ny + sr * ky, sr * kz
    R[0, 2], R[1, 2], R[2, 2] = -sr * nx + cr * kx, -sr * ny + cr * ky, cr * kz
    lateral = y_pivot * (1.0 - cr)
    vertical = -y_pivot * sr
    O[0] = x + nx * lateral + kx * vertical
    O[1] = y + ny * lateral + ky * vertical
    O[2] = z + kz * vertical


def track_frame(track, s: float, cant: Cant | None = None,
                gradient: Gradient | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Canted, graded track frame at ``s``: origin (3,) [m] and rotation (3, 3) track → global.

    Rotation Rz(ψ) Ry(−θ) Rx(ρ); the plane is rotated about the cant pivot and lifted by the
    elevation z(s).  Without cant and gradient this is :meth:`trambogie.track.Track.frame`.
    """
    x, y, psi = track.pose(s)
    rho = 0.0 if cant is None else float(cant.roll(s))
    theta = 0.0 if gradient is None else float(gradient.pitch(s))
    z = 0.0 if gradient is None else float(gradient.elevation(s))
    R, O = np.empty((3, 3)), np.empty(3)
    track_frame_nb(x, y, psi, rho, theta, z, 0.0 if cant is None else cant.pivot_lateral,
                   R, O)
    return O, R


def deficiency_profile(track, cant: Cant | None, speed: float) -> PiecewiseLinear:
    """Cant deficiency I(s) = e V² |κ(s)|/g − D(s) [m] as a piecewise-linear profile (exact:
    |κ| and D are piecewise linear along straight, clothoid and arc); a curvature jump
    without transition is a step."""
    e = RAIL_CENTRE_DISTANCE if cant is None else cant.rail_centre_distance
    kappa = PiecewiseLinear((track.curve_entry, track.curve_start), (0.0, 1.0 / track.radius))
    d = PiecewiseLinear.constant(0.0) if cant is None else cant.profile
    scale = e * speed * speed / GRAVITY
    knots_s: list[float] = []
    knots_v: list[float] = []
    for si in np.unique(np.concatenate([kappa.stations, d.stations])):
        left = scale * float(kappa.left(si)) - float(d.left(si))
        right = scale * float(kappa(si)) - float(d(si))
        knots_s.append(float(si))
        knots_v.append(left)
        if right != left:  # a step: the station twice
            knots_s.append(float(si))
            knots_v.append(right)
    return PiecewiseLinear(tuple(knots_s), tuple(knots_v))


def cant_summary(track, cant: Cant | None, speed: float) -> dict:
    """EN 13803 design figures of a curve passed at ``speed`` [m/s] (SI values).

    Keys: ``cant_m``, ``cant_deficiency_m`` and ``uncompensated_lateral_acceleration_m_s2``
    in the circular curve (positive outwards), ``equilibrium_speed_m_s``,
    ``max_cant_gradient`` [m/m], ``max_cant_rate_m_s`` (dD/dt) and
    ``max_cant_deficiency_rate_m_s`` (dI/dt; infinite at a curvature jump).
    """
    e = RAIL_CENTRE_DISTANCE if cant is None else cant.rail_centre_distance
    d_curve = 0.0 if cant is None else float(cant.cant(track.curve_start))
    grad = 0.0 if cant is None else float(np.max(np.abs(cant.profile.segment_slopes()),
                                                 initial=0.0))
    rates = deficiency_profile(track, cant, speed).segment_slopes()
    return {
        "cant_m": d_curve,
        "cant_deficiency_m": float(cant_deficiency(speed, track.radius, d_curve, e)),
        "uncompensated_lateral_acceleration_m_s2": float(
            uncompensated_lateral_acceleration(speed, track.radius, d_curve, e)),
        "equilibrium_speed_m_s": float(equilibrium_speed(track.radius, d_curve, e)),
        "max_cant_gradient": grad,
        "max_cant_rate_m_s": grad * speed,
        "max_cant_deficiency_rate_m_s": float(np.max(np.abs(rates), initial=0.0)) * speed,
    }
