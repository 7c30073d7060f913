"""Running safety and track loading: Y, Q, Y/Q, Nadal, flange climb, ΣY and EN 14363 figures.

A plain numerical library: it takes contact forces (from the detailed model, a results file
or a synthetic series) and returns the quantities of an EN 14363-style assessment.

Conventions (frames of :mod:`trambogie.track`, forces of :mod:`trambogie.contact.tangential`)
----------------------------------------------------------------------------------------------
- Track frame at the wheel: x along the track, y to the left, z up (on a canted track: the
  rotated frame, :func:`to_track_frame` takes the roll).
- The contact model gives the force of the rail ON the wheel, per contact N n + Fx x_c + Fy y_c
  (contact frame: x_c the track tangent made normal to n, y_c = n × x_c); the wheel's force on
  the rail is its opposite.
- Per wheel (EN 14363 notation): Q [N] = vertical force of the wheel on the rail (> 0 when
  loaded); Y [N] = lateral force of the wheel on the rail, positive towards that rail's
  FIELD side (outwards).  A wheel pressing its flange against the gauge face has Y > 0.
  Y is the wheel's "guiding force" (EN 14363: Y, lateral wheel force); Y/Q the derailment
  quotient.
- Per wheelset: ΣY [N] = track-shifting force, the sum of both wheels' lateral forces on the
  track in track y (left positive) - the "guiding force of the wheelset on the track".
- Contact angle δ [rad] of a contact: angle of its normal (rail → wheel) from the track's z
  axis in the y-z plane, positive when the normal points towards the track centre (the
  flange side); the flange angle of a wheel is the largest δ among its loaded contacts.

Criteria
--------
- Nadal (1896), single-point flange contact on the point of climbing, the wheel sliding down
  the flange:  (Y/Q)_lim = (tan δ − μ)/(1 + μ tan δ) = tan(δ − arctan μ)  (:func:`nadal_limit`).
  For δ = 70° it gives 1.20 at μ = 0.36 (the basis of EN 14363's 1.2 on twisted track) and
  1.34 at μ = 0.3.  It only applies in flange contact: without one (δ below ``min_angle``)
  the limit is undefined (NaN) and no exceedance is counted.
- Weinstock (1984) axle-sum criterion: Σ|Y/Q| of an axle ≤ Nadal(δ_flange, μ_flange) + μ_other
  (:func:`weinstock_limit`).
- Flange climb as a run guard (:class:`FlangeClimbDetector`): Y/Q above its Nadal limit
  continuously over more than ``min_distance`` of travel (default 2 m, the evaluation length
  of (Y/Q)_2m in EN 14363 / UIC 518) or, if given, for longer than ``min_duration`` (a
  time-duration criterion such as the 50 ms of the AAR / JNR practice).  Crossings are
  interpolated linearly between samples, so the exceedance length is exact for a
  piecewise-linear series; short spikes are reported but not flagged.
- Prud'homme (SNCF) limit of the track-shifting force on ballasted track:
  (ΣY_2m)_lim = α (10 kN + 2 Q0/3), Q0 the static wheel force, α = 1 for locomotives and
  passenger vehicles, 0.85 for freight wagons (EN 14363, UIC 518) (:func:`prudhomme_limit`).

EN 14363 / UIC 518 processing (:func:`assessment`): forces low-pass filtered at 20 Hz (here
a zero-phase 4th-order Butterworth, our choice of filter); ΣY and Y/Q as sliding means over
2 m stepped every 0.5 m, their extreme values the 0.15 % / 99.85 % quantiles; quasi-static
values Y_qst, Q_qst the 50 % quantile (median) over the curve section; Q the 99.85 %
quantile.  Raw maxima are reported beside them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numba
import numpy as np
from numpy.typing import ArrayLike
from scipy.signal import butter, sosfiltfilt

from trambogie.params import ParameterError

SIDES = {"left": 1.0, "right": -1.0}
SLIDING_WINDOW = 2.0  # m, EN 14363 / UIC 518
SLIDING_STEP = 0.5  # m
LOWPASS_HZ = 20.0  # Hz, EN 14363 force filter
QUANTILE_MIN, QUANTILE_MAX, QUANTILE_QST = 0.0015, 0.9985, 0.5
MIN_FLANGE_ANGLE = math.radians(30.0)  # below: tread contact, Nadal not applicable
MIN_LOAD = 100.0  # N; below, the wheel counts as unloaded and Y/Q as undefined


# ---- limits ---------------------------------------------------------------------------------
@numba.njit(cache=True)
def _nadal(flange_angle: float, mu: float) -> float:
    tan = math.tan(flange_angle)
    return (tan - mu) / (1.0 + mu * tan)


def nadal_limit(flange_angle: ArrayLike, mu: ArrayLike) -> np.ndarray:
    """Nadal's limit (tan δ − μ)/(1 + μ tan δ) [-] for the flange angle δ [rad] and the
    friction coefficient μ [-] of the flange contact (module docstring)."""
    delta = np.asarray(flange_angle, dtype=float)
    mu = np.asarray(mu, dtype=float)
    if np.any(mu < 0):
        raise ParameterError(f"nadal: friction coefficient {mu} must be >= 0")
    if np.any((delta <= 0) | (delta >= 0.5 * math.pi)):
        raise ParameterError(f"nadal: flange angle {delta} rad must be in (0, π/2)")
    tan = np.tan(delta)
    return (tan - mu) / (1.0 + mu * tan)


def weinstock_limit(flange_angle: ArrayLike, mu_flange: ArrayLike, mu_other: ArrayLike) -> np.ndarray:
    """Weinstock's axle-sum limit Nadal(δ, μ_flange) + μ_other [-] for Σ|Y/Q| of an axle."""
    return nadal_limit(flange_angle, mu_flange) + np.asarray(mu_other, dtype=float)


def prudhomme_limit(static_wheel_force: ArrayLike, alpha: float = 1.0) -> np.ndarray:
    """Prud'homme's limit α (10 kN + 2 Q0/3) [N] of the track-shifting force ΣY_2m.

    static_wheel_force : Q0 [N] (half the static axle load); alpha : 1.0 (locomotives,
    passenger vehicles) or 0.85 (freight wagons).
    """
    q0 = np.asarray(static_wheel_force, dtype=float)
    if np.any(q0 <= 0) or not 0 < alpha <= 1:
        raise ParameterError(f"prudhomme: need Q0 > 0 N and 0 < alpha <= 1, got {q0}, {alpha}")
    return alpha * (10e3 + 2.0 * q0 / 3.0)


# ---- forces in the track frame --------------------------------------------------------------
def _side(side: str) -> float:
    if side not in SIDES:
        raise ParameterError(f"safety: side {side!r} must be 'left' or 'right'")
    return SIDES[side]


def to_track_frame(vectors: ArrayLike, heading: ArrayLike, roll: ArrayLike = 0.0) -> np.ndarray:
    """Components (..., 3) in the track frame of global vectors (..., 3).

    heading : track heading ψ [rad] (broadcast against vectors[..., 0]); roll : track roll ρ
    [rad] about its x axis (:meth:`trambogie.track_cant.Cant.roll`).  Track → global is
    Rz(ψ) Rx(ρ); the components are its transpose applied.
    """
    v = np.asarray(vectors, dtype=float)
    c, s = np.cos(heading), np.sin(heading)
    cr, sr = np.cos(roll), np.sin(roll)
    along = c * v[..., 0] + s * v[..., 1]
    lateral_h = -s * v[..., 0] + c * v[..., 1]
    return np.stack([along, cr * lateral_h + sr * v[..., 2], -sr * lateral_h + cr * v[..., 2]],
                    axis=-1)


def contact_forces_global(normal_force: ArrayLike, creep_force: ArrayLike, normal: ArrayLike,
                          heading: ArrayLike) -> np.ndarray:
    """Force of the rail on the wheel at each contact, global (..., 3) [N].

    normal_force : (...,) N [N]; creep_force : (..., 3) Fx, Fy [N] (and Mz, unused) in the
    contact frame; normal : (..., 3) global unit normal rail → wheel; heading : track heading
    [rad] broadcast to (...,) (the rolling direction is the track tangent made normal to n).
    """
    n = np.asarray(normal, dtype=float)
    f = np.asarray(creep_force, dtype=float)
    psi = np.broadcast_to(np.asarray(heading, dtype=float), n.shape[:-1])
    t = np.stack([np.cos(psi), np.sin(psi), np.zeros_like(psi)], axis=-1)
    x = t - np.sum(t * n, axis=-1, keepdims=True) * n
    x /= np.linalg.norm(x, axis=-1, keepdims=True)
    y = np.cross(n, x)
    return np.asarray(normal_force)[..., None] * n + f[..., 0:1] * x + f[..., 1:2] * y


def contact_angle(normal_track: ArrayLike, side: str) -> np.ndarray:
    """Contact angle δ [rad] of normals (..., 3) given in the track frame (module docstring)."""
    n = np.asarray(normal_track, dtype=float)
    return np.arctan2(-_side(side) * n[..., 1], n[..., 2])


def wheel_forces(force_track: ArrayLike, side: str) -> tuple[np.ndarray, np.ndarray]:
    """(Y, Q) [N] of a wheel from the total force of the rail on it, track frame (..., 3).

    Y = lateral force of the wheel on the rail, positive towards the field side; Q = vertical
    force of the wheel on the rail.
    """
    f = np.asarray(force_track, dtype=float)
    return -_side(side) * f[..., 1], f[..., 2]


@numba.njit(cache=True)
def _quotient(Y: float, Q: float, min_load: float) -> float:
    return Y / Q if Q >= min_load else math.nan


def derailment_quotient(Y: ArrayLike, Q: ArrayLike, min_load: float = MIN_LOAD) -> np.ndarray:
    """Y/Q [-]; NaN where the wheel is unloaded (Q < ``min_load`` [N])."""
    Y = np.asarray(Y, dtype=float)
    Q = np.asarray(Q, dtype=float)
    out = np.full(np.broadcast(Y, Q).shape, np.nan)
    np.divide(Y, Q, out=out, where=Q >= min_load)
    return out


@numba.njit(cache=True)
def _flange_angle_nb(delta, normal_force, min_angle: float, min_load: float) -> float:
    """The largest contact angle among the contacts (K,) carrying at least min_load; NaN
    below min_angle (no flange contact)."""
    best = -math.inf
    for k in range(delta.shape[0]):
        if normal_force[k] >= min_load and delta[k] > best:
            best = delta[k]
    return best if best >= min_angle else math.nan


@numba.njit(cache=True)
def _flange_angles_nb(delta, normal_force, min_angle: float, min_load: float, out) -> None:
    for i in range(delta.shape[0]):
        out[i] = _flange_angle_nb(delta[i], normal_force[i], min_angle, min_load)


def flange_angle(delta: ArrayLike, normal_force: ArrayLike, min_angle: float = MIN_FLANGE_ANGLE,
                 min_load: float = MIN_LOAD) -> np.ndarray:
    """Flange angle [rad] per sample: the largest contact angle δ (..., K) among the contacts
    carrying at least ``min_load`` [N]; NaN when it is below ``min_angle`` (no flange contact)."""
    delta = np.asarray(delta, dtype=float)
    nf = np.broadcast_to(np.asarray(normal_force, dtype=float), delta.shape)
    k = delta.shape[-1]
    out = np.empty(int(np.prod(delta.shape[:-1], dtype=np.int64)))
    _flange_angles_nb(np.ascontiguousarray(delta.reshape(-1, k)),
                      np.ascontiguousarray(nf.reshape(-1, k)), float(min_angle),
                      float(min_load), out)
    return out.reshape(delta.shape[:-1])


# Columns of wheel_quantities_nb's output
(WQ_Y, WQ_Q, WQ_YQ, WQ_FLANGE, WQ_NADAL) = range(5)


@numba.njit(cache=True)
def wheel_quantities_nb(force_track, delta, normal_force, sides, mu: float, min_angle: float,
                        min_load: float, out) -> None:
    """Y, Q, Y/Q, the flange angle and its Nadal limit of n wheels (compiled; the run guard
    calls it every sample, :func:`wheel_series` over whole records).

    force_track : (n, K, 3) force of the rail on each contact, track frame [N];
    delta : (n, K) contact angles [rad]; normal_force : (n, K) [N]; sides : (n,) +1 left,
    −1 right; mu : friction coefficient of Nadal's limit; out : (n, 5), columns ``WQ_*``.
    """
    for i in range(force_track.shape[0]):
        fy = fz = 0.0
        for k in range(force_track.shape[1]):
            fy += force_track[i, k, 1]
            fz += force_track[i, k, 2]
        Y = -sides[i] * fy
        Q = fz
        flange = _flange_angle_nb(delta[i], normal_force[i], min_angle, min_load)
        out[i, WQ_Y], out[i, WQ_Q] = Y, Q
        out[i, WQ_YQ] = _quotient(Y, Q, min_load)
        out[i, WQ_FLANGE] = flange
        out[i, WQ_NADAL] = _nadal(flange, mu) if flange == flange else math.nan


def track_shift_force(force_left_track: ArrayLike, force_right_track: ArrayLike) -> np.ndarray:
    """ΣY [N] of a wheelset on the track, track y (left positive), from the forces of the rails
    on its left and right wheels (track frame, (..., 3))."""
    return -(np.asarray(force_left_track)[..., 1] + np.asarray(force_right_track)[..., 1])


@dataclass(frozen=True)
class WheelSeries:
    """Safety quantities of one wheel over time (arrays (N,)): Y, Q [N], Y/Q [-], the flange
    angle [rad] (NaN: no flange contact) and its Nadal limit [-] (NaN likewise), and the
    total rail force on the wheel in the track frame (N, 3) [N]."""

    Y: np.ndarray
    Q: np.ndarray
    yq: np.ndarray
    flange_angle: np.ndarray
    nadal: np.ndarray
    force_track: np.ndarray


def wheel_series(normal_force: ArrayLike, creep_force: ArrayLike, normal: ArrayLike,
                 heading: ArrayLike, side: str, mu: float, roll: ArrayLike = 0.0,
                 min_angle: float = MIN_FLANGE_ANGLE) -> WheelSeries:
    """Y, Q, Y/Q and the Nadal limit of a wheel from its contacts' arrays.

    Parameters
    ----------
    normal_force : (N, K) [N]; creep_force : (N, K, 3); normal : (N, K, 3) global (the
        ``contact.<wheel>.*`` arrays of docs/results-format.md; inactive slots have N = 0).
    heading : (N,) track heading at the wheel [rad]; roll : (N,) track roll [rad].
    side : "left" or "right"; mu : friction coefficient of the flange contact for Nadal
        (μ0 is the conservative choice with falling friction: the limit falls with μ).
    """
    nf = np.asarray(normal_force, dtype=float)
    psi = np.asarray(heading, dtype=float)[..., None]
    rho = np.asarray(roll, dtype=float)
    rho_k = rho[..., None] if rho.ndim else rho
    per_contact = to_track_frame(contact_forces_global(nf, creep_force, normal, psi), psi, rho_k)
    delta = contact_angle(to_track_frame(normal, psi, rho_k), side)
    return wheel_series_track(per_contact, delta, nf, side, mu, min_angle)


def wheel_series_track(force_track: ArrayLike, contact_angle: ArrayLike,
                       normal_force: ArrayLike, side: str, mu: float,
                       min_angle: float = MIN_FLANGE_ANGLE) -> WheelSeries:
    """:func:`wheel_series` from the contacts' forces already in the track frame
    (N, K, 3) [N], their contact angles (N, K) [rad] and normal forces (N, K) [N] (the
    ``contact.<wheel>.force_track`` and ``contact_angle`` arrays of a detailed run)."""
    ft = np.ascontiguousarray(force_track, dtype=float)
    delta = np.ascontiguousarray(contact_angle, dtype=float)
    nf = np.ascontiguousarray(normal_force, dtype=float)
    if not (ft.ndim == 3 and ft.shape[2] == 3 and delta.shape == nf.shape == ft.shape[:2]):
        raise ParameterError(f"safety: forces {ft.shape}, angles {delta.shape} and normal forces "
                             f"{nf.shape} must be (N, K, 3), (N, K), (N, K)")
    out = np.empty((ft.shape[0], 5))
    wheel_quantities_nb(ft, delta, nf, np.full(ft.shape[0], _side(side)), float(mu),
                        float(min_angle), MIN_LOAD, out)
    return WheelSeries(out[:, WQ_Y], out[:, WQ_Q], out[:, WQ_YQ], out[:, WQ_FLANGE],
                       out[:, WQ_NADAL], np.sum(ft, axis=1))


# ---- flange climb ---------------------------------------------------------------------------
@dataclass
class Exceedance:
    """One stretch of Y/Q above its limit on one wheel.

    s_start, t_start : where/when Y/Q rose above the limit [m, s] (interpolated); s_end,
    t_end : where it fell back (or the last sample while ``open``); peak : largest Y/Q;
    limit_at_peak : the limit there; flagged : longer than the criterion.
    """

    wheel: str
    s_start: float
    t_start: float
    s_end: float
    t_end: float
    peak: float
    limit_at_peak: float
    flagged: bool = False
    open: bool = True

    @property
    def distance(self) -> float:
        """Length of travel above the limit [m]."""
        return self.s_end - self.s_start

    @property
    def duration(self) -> float:
        """Time above the limit [s]."""
        return self.t_end - self.t_start

    @property
    def message(self) -> str:
        return (f"flange climb: wheel {self.wheel} Y/Q above the Nadal limit over "
                f"{self.distance:.3g} m ({self.duration:.3g} s) from s = {self.s_start:.3f} m, "
                f"t = {self.t_start:.4f} s; peak Y/Q {self.peak:.3g} against a limit of "
                f"{self.limit_at_peak:.3g}")

    def as_dict(self) -> dict:
        return {"wheel": self.wheel, "s_start_m": self.s_start, "t_start_s": self.t_start,
                "distance_m": self.distance, "duration_s": self.duration, "peak_yq": self.peak,
                "limit_at_peak": self.limit_at_peak, "flagged": self.flagged}


@dataclass
class _WheelState:
    s: float = math.nan
    t: float = math.nan
    margin: float = math.nan
    current: Exceedance | None = None


@dataclass
class FlangeClimbDetector:
    """Streaming flange-climb criterion (module docstring): feed samples one at a time.

    Parameters
    ----------
    wheels : wheel names.
    min_distance : travel above the limit [m] that flags a climb (default 2 m).
    min_duration : if given, time above the limit [s] that flags a climb instead.

    :meth:`update` returns the :class:`Exceedance` that has just become a flange climb (once
    per stretch; None otherwise), so a run guard can stop on it; :attr:`episodes` collects
    every finished stretch, flagged or not.
    """

    wheels: Sequence[str]
    min_distance: float = SLIDING_WINDOW
    min_duration: float | None = None
    episodes: list[Exceedance] = field(default_factory=list)
    _state: dict[str, _WheelState] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        if not self.min_distance > 0:
            raise ParameterError(f"flange climb: min_distance {self.min_distance!r} m must be > 0")
        if self.min_duration is not None and not self.min_duration > 0:
            raise ParameterError(f"flange climb: min_duration {self.min_duration!r} s must be > 0")
        self._state = {w: _WheelState() for w in self.wheels}

    def update(self, t: float, s: float, yq: Mapping[str, float],
               limit: Mapping[str, float]) -> Exceedance | None:
        """One sample: time t [s], travelled arc length s [m], Y/Q and limit per wheel
        (NaN: undefined, not an exceedance).  Returns a newly flagged stretch or None."""
        verdict = None
        for wheel, st in self._state.items():
            margin = float(yq[wheel]) - float(limit[wheel])
            flagged = self._step(wheel, st, t, s, margin, float(yq[wheel]), float(limit[wheel]))
            verdict = verdict or flagged
            st.s, st.t, st.margin = s, t, margin
        return verdict

    def _step(self, wheel: str, st: _WheelState, t: float, s: float, margin: float,
              yq: float, lim: float) -> Exceedance | None:
        above = margin > 0.0  # False for NaN
        cur = st.current
        if above and cur is None:
            s0, t0 = s, t
            if math.isfinite(st.margin):  # interpolate the upward crossing
                w = -st.margin / (margin - st.margin)
                s0, t0 = st.s + w * (s - st.s), st.t + w * (t - st.t)
            cur = st.current = Exceedance(wheel, s0, t0, s, t, yq, lim)
        elif above:
            cur.s_end, cur.t_end = s, t
            if yq > cur.peak:
                cur.peak, cur.limit_at_peak = yq, lim
        elif cur is not None:
            if math.isfinite(margin):  # interpolate the downward crossing
                w = st.margin / (st.margin - margin)
                cur.s_end, cur.t_end = st.s + w * (s - st.s), st.t + w * (t - st.t)
            return self._close(st)
        return self._flag(cur) if cur is not None else None

    def _long_enough(self, exc: Exceedance) -> bool:
        if self.min_duration is not None:
            return exc.duration > self.min_duration
        return exc.distance > self.min_distance

    def _flag(self, exc: Exceedance) -> Exceedance | None:
        if not exc.flagged and self._long_enough(exc):
            exc.flagged = True
            return exc
        return None

    def _close(self, st: _WheelState) -> Exceedance | None:
        exc = st.current
        st.current = None
        verdict = self._flag(exc)
        exc.open = False
        self.episodes.append(exc)
        return verdict

    def finish(self) -> list[Exceedance]:
        """Close the open stretches at the last sample; return all stretches in time order."""
        for st in self._state.values():
            if st.current is not None:
                self._close(st)
        return sorted(self.episodes, key=lambda e: (e.t_start, e.wheel))

    @property
    def flagged(self) -> list[Exceedance]:
        """The stretches flagged so far (finished ones and the open one of each wheel)."""
        open_ = [st.current for st in self._state.values() if st.current is not None]
        return [e for e in self.episodes + open_ if e.flagged]


def flange_climb_episodes(t: ArrayLike, s: ArrayLike, yq: Mapping[str, ArrayLike],
                          limit: Mapping[str, ArrayLike], min_distance: float = SLIDING_WINDOW,
                          min_duration: float | None = None) -> list[Exceedance]:
    """Post-processing form of :class:`FlangeClimbDetector` over whole time series (N,)."""
    t = np.asarray(t, dtype=float)
    s = np.asarray(s, dtype=float)
    yq = {w: np.asarray(v, dtype=float) for w, v in yq.items()}
    limit = {w: np.broadcast_to(np.asarray(v, dtype=float), t.shape) for w, v in limit.items()}
    det = FlangeClimbDetector(tuple(yq), min_distance, min_duration)
    for i in range(t.size):
        det.update(float(t[i]), float(s[i]), {w: v[i] for w, v in yq.items()},
                   {w: v[i] for w, v in limit.items()})
    return det.finish()


# ---- EN 14363 processing --------------------------------------------------------------------
def lowpass(t: ArrayLike, x: ArrayLike, cutoff: float = LOWPASS_HZ, order: int = 4) -> np.ndarray:
    """Zero-phase Butterworth low-pass of a uniformly sampled series (unchanged, if the
    sampling cannot resolve the cut-off).  NaN samples are not allowed."""
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if t.size < 3 * (order + 1) * 2:
        return x.copy()
    dt = float(np.mean(np.diff(t)))
    nyquist = 0.5 / dt
    if cutoff >= nyquist:
        return x.copy()
    if not np.all(np.isfinite(x)):
        raise ParameterError("lowpass: the series contains non-finite values")
    sos = butter(order, cutoff / nyquist, output="sos")
    return sosfiltfilt(sos, x)


GUARD_FILTER_ORDER = 2  # causal Butterworth of the run guard: ~11 ms group delay at 20 Hz


def _guard_sos(dt: float, cutoff: float) -> np.ndarray | None:
    """Second-order sections of the guard's causal low-pass (None: no filtering)."""
    if cutoff <= 0 or cutoff >= 0.5 / dt:
        return None
    return butter(GUARD_FILTER_ORDER, 2.0 * cutoff * dt, output="sos")


def causal_lowpass(t: ArrayLike, x: ArrayLike, cutoff: float = LOWPASS_HZ) -> np.ndarray:
    """The run guard's filter over a whole uniformly sampled series: a causal
    2nd-order Butterworth low-pass at ``cutoff`` [Hz] started at rest on the first value
    (EN 14363 filters forces at 20 Hz; causal, so that the streaming guard
    (:class:`CausalLowPass`) and the post-processed record see the same signal)."""
    from scipy.signal import sosfilt, sosfilt_zi

    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if t.size < 3:
        return x.copy()
    sos = _guard_sos(float(np.mean(np.diff(t))), cutoff)
    if sos is None:
        return x.copy()
    return sosfilt(sos, x, zi=sosfilt_zi(sos) * x[0])[0]


class CausalLowPass:
    """Streaming form of :func:`causal_lowpass` for one vector of channels: call with each
    sample's values (n,) and time; returns the filtered values (the input until the
    sampling interval is known from the second sample).  The one second-order section in
    transposed direct form II, in numpy (a run guard calls it every sample)."""

    def __init__(self, cutoff: float = LOWPASS_HZ) -> None:
        self.cutoff = float(cutoff)
        self._t: float | None = None
        self._sos: np.ndarray | None = None
        self._z: np.ndarray | None = None  # (2, n) the section's state
        self._first: np.ndarray | None = None

    def __call__(self, t: float, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if self._t is None:
            self._t, self._first = t, x.copy()
            return x
        if self._z is None:
            from scipy.signal import sosfilt_zi

            self._sos = _guard_sos(t - self._t, self.cutoff)
            if self._sos is None:
                self.cutoff = 0.0
                self._z = np.zeros(0)
                return x
            self._z = sosfilt_zi(self._sos)[0][:, None] * self._first[None, :]
            self._step(self._first)  # the first sample, as the series filter sees it
        if self._sos is None:
            return x
        return self._step(x)

    def _step(self, x: np.ndarray) -> np.ndarray:
        b0, b1, b2, _, a1, a2 = self._sos[0]
        z = self._z
        y = b0 * x + z[0]
        z[0] = b1 * x - a1 * y + z[1]
        z[1] = b2 * x - a2 * y
        return y


def sliding_mean(s: ArrayLike, x: ArrayLike, window: float = SLIDING_WINDOW,
                 step: float = SLIDING_STEP) -> tuple[np.ndarray, np.ndarray]:
    """Means of ``x`` over windows of ``window`` metres of travel, centred every ``step`` m.

    The mean is the integral of x over s (trapezoidal, exact for a piecewise-linear x)
    divided by the window length; s must increase strictly.  Returns (centres [m], means).
    """
    s = np.asarray(s, dtype=float)
    x = np.asarray(x, dtype=float)
    if s.size < 2 or np.any(np.diff(s) <= 0):
        raise ParameterError("sliding_mean: the travelled distance s must increase strictly")
    if s[-1] - s[0] < window:
        return np.empty(0), np.empty(0)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (x[1:] + x[:-1]) * np.diff(s))])
    centres = np.arange(s[0] + 0.5 * window, s[-1] - 0.5 * window + 1e-9 * window, step)
    means = (np.interp(centres + 0.5 * window, s, cum)
             - np.interp(centres - 0.5 * window, s, cum)) / window
    return centres, means


def _quantiles(x: np.ndarray) -> tuple[float, float, float]:
    x = x[np.isfinite(x)]
    if x.size == 0:
        return math.nan, math.nan, math.nan
    lo, med, hi = np.quantile(x, [QUANTILE_MIN, QUANTILE_QST, QUANTILE_MAX])
    return float(lo), float(med), float(hi)


def assessment(t: ArrayLike, s: ArrayLike, wheels: Mapping[str, WheelSeries],
               axles: Mapping[str, tuple[str, str]], static_wheel_force: float,
               section: tuple[float, float] | None = None, alpha: float = 1.0,
               cutoff: float = LOWPASS_HZ) -> dict:
    """EN 14363-style summary figures (module docstring), SI units.

    Parameters
    ----------
    t, s : (N,) time [s] and travelled arc length [m] (strictly increasing).
    wheels : per wheel its :class:`WheelSeries`.
    axles : per axle the names of its (left, right) wheels, for ΣY.
    static_wheel_force : Q0 [N] for Prud'homme's limit.
    section : (s_from, s_to) [m] of the evaluated section (e.g. the circular curve); default
        the whole record.
    alpha : Prud'homme's α.

    Returns
    -------
    dict with "wheels": per wheel Y_max_N, Y_qst_N, Q_qst_N, Q_max_N, yq_max, yq_2m_max,
    nadal_min (the lowest Nadal limit met in flange contact), and "axles": per axle
    sumY_max_N, sumY_2m_max_N, sumY_2m_limit_N and their ratio.
    """
    t = np.asarray(t, dtype=float)
    s = np.asarray(s, dtype=float)
    sel = np.ones(t.size, bool) if section is None else (s >= section[0]) & (s <= section[1])
    if sel.sum() < 2:
        raise ParameterError(f"assessment: section {section} holds fewer than 2 samples")
    out: dict = {"wheels": {}, "axles": {}, "section_m": [float(s[sel][0]), float(s[sel][-1])],
                 "lowpass_hz": cutoff}
    for name, w in wheels.items():
        Yf, Qf = lowpass(t, w.Y, cutoff)[sel], lowpass(t, w.Q, cutoff)[sel]
        yq_f = derailment_quotient(Yf, Qf)
        _, yq_2m = sliding_mean(s[sel], np.nan_to_num(yq_f))
        out["wheels"][name] = {
            "Y_max_N": float(np.max(w.Y[sel])),
            "Y_qst_N": _quantiles(Yf)[1],
            "Q_qst_N": _quantiles(Qf)[1],
            "Q_max_N": _quantiles(Qf)[2],
            "yq_max": float(np.nanmax(w.yq[sel])) if np.any(np.isfinite(w.yq[sel])) else math.nan,
            "yq_2m_max": _quantiles(yq_2m)[2],
            "nadal_min": float(np.nanmin(w.nadal[sel])) if np.any(np.isfinite(w.nadal[sel]))
            else math.nan,
        }
    limit = float(prudhomme_limit(static_wheel_force, alpha))
    for axle, (left, right) in axles.items():
        sum_y = track_shift_force(wheels[left].force_track, wheels[right].force_track)
        sum_f = lowpass(t, sum_y, cutoff)[sel]
        _, sum_2m = sliding_mean(s[sel], sum_f)
        lo, _, hi = _quantiles(sum_2m)
        extreme = max(abs(lo), abs(hi)) if math.isfinite(lo) else math.nan
        out["axles"][axle] = {
            "sumY_max_N": float(np.max(np.abs(sum_y[sel]))),
            "sumY_2m_max_N": extreme,
            "sumY_2m_limit_N": limit,
            "sumY_2m_ratio": extreme / limit if math.isfinite(extreme) else math.nan,
        }
    return out
