"""Track geometry: a straight, an optional clothoid transition and a circular curve, with
optional cant, gradient and track irregularities.

The centre line in plan is made of three segments laid end to end with continuous position
and heading:

1. a straight of length ``straight_length`` from the origin along the global x axis,
2. an optional clothoid (Euler spiral) of length ``transition_length`` whose curvature grows
   linearly with arc length from 0 to the curve's curvature,
3. a circular curve of radius ``radius`` and length ``curve_length``.

With ``transition_length = 0`` the curvature jumps at the curve entry (the paper's
curve-entry scenario: "entered ... without transition curve").  Beyond its ends the
geometry continues the first segment backwards and the last one forwards, so that
evaluations slightly outside the track stay smooth; a scenario must keep the vehicle on
``[0, length]`` (see :mod:`trambogie.scenario`).

Conventions (the one place they are written down; other modules link here)
-------------------------------------------------------------------------
- Global frame: z up; the straight starts at the origin heading along +x.
- Arc length ``s`` [m] along the centre line, 0 at the start of the straight.
- Track frame at ``s``: origin on the centre line, x along the track (tangent, running
  direction), y to the left, z up (= global z).  Its rotation matrix (track -> global) has
  the columns ``[tangent, left normal, e_z]``.
- Heading ``psi(s)`` [rad]: angle of the tangent from global +x, counter-clockwise about z.
- Signed curvature ``kappa(s) = dpsi/ds`` [1/m]: positive for a **left** curve (turning
  counter-clockwise seen from above), negative for a right curve.
- ``radius`` is the radius of the **centre line** (midway between the rails).  A point at
  lateral offset ``y`` (left positive) lies on the radius ``radius - y`` in a left curve and
  ``radius + y`` in a right curve (:meth:`Track.radius_at`).  The rails' reference lines are
  at ``y = +gauge/2`` (left rail) and ``y = -gauge/2`` (right rail), so the outer rail's
  radius is ``radius + gauge/2`` (:attr:`Track.radius_outer_rail`) and the inner one's
  ``radius - gauge/2``.
- Inner / outer: in a left curve the **inner** rail and wheels are the left ones, the outer
  the right ones; the other way round in a right curve (:attr:`Track.inner_side`).
- Curve entry ``s = straight_length`` is where the curvature first departs from zero (start
  of the transition if there is one); the full radius is reached at
  :attr:`Track.curve_start`.

Cant, gradient, irregularities (optional, :class:`Track` fields): the cant D(s) and the
gradient i(s) of :mod:`trambogie.track_cant` make the track frame at s the canted, graded
frame Rz(ψ) Ry(−θ) Rx(ρ) (:meth:`Track.frame`; ρ the cant roll, negative in a left curve,
θ = atan i); the irregularities of :mod:`trambogie.irregularities` move each rail
(:func:`rail_frame_nb`, the frame the contact of one wheel is evaluated in):

- the cross level c(s) rolls the cross-section by c/e about the centre line (e the
  rail-centre distance), on top of the cant: raising the left rail by c/2, lowering the
  right one by c/2 (the channels' definition, to first order in c/e);
- the rail of side σ (+1 left, −1 right) is displaced by Δy = alignment + σ gauge/2
  laterally and Δz = level vertically in that rolled frame, and turned in plan by the
  slope Δy' (its heading); its curvature in plan is κ(s) + Δy''.

The rail's pitch Δz' (a few mrad at most) and the deviations' variation over the
contact's lead x (mm against wavelengths of metres) are neglected.  Points are projected
onto the centre line in plan; on a gradient the rim centre's along-track offset
(z sin θ, about 14 mm at 4 %) is kept as the local x of the wheel (:func:`rail_frame_nb`).

Clothoid positions use the Fresnel integrals,
``∫_0^u cos(c t²) dt = sqrt(π/2c) C(u sqrt(2c/π))`` (and ``S`` for the sine), with
``c = kappa_curve / (2 transition_length)`` (Abramowitz & Stegun 7.3).

:meth:`Track.project` (closest centre-line point of a global point) is on the contact
model's hot path: it uses plain ``math`` on floats, no numpy.  The same projection compiled
(:func:`project_nb` on the array :attr:`Track.segment_table`) serves compiled callers (the
bogie's contact kernel); there the Fresnel integrals are their power series, exact to
round-off for the arguments a valid track can reach (|x| < 2, see :func:`fresnel_nb`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numba
import numpy as np
from scipy.special import fresnel

from trambogie.irregularities import Irregularities, evaluate_nb
from trambogie.params import ParameterError
from trambogie.track_cant import Cant, Gradient, piecewise_linear_nb, track_frame_nb

STANDARD_GAUGE = 1.435  # m, between the rails' gauge faces (EN 13848-1, standard gauge)
_SIDES = ("left", "right")
_NEWTON_TOL = 1e-12  # m; arc-length tolerance of the clothoid projection
_NEWTON_MAX = 30
_HALF_PI, _TWO_PI = 0.5 * math.pi, 2.0 * math.pi


class _Segment:
    """One piece of centre line starting at arc length ``s0`` with pose (x0, y0, psi0).

    Curvature varies linearly from ``kappa0`` to ``kappa1`` over ``length``; a clothoid
    (``kappa0 != kappa1``) must start from ``kappa0 = 0``; ``kappa0 == kappa1`` is a straight
    (0) or an arc.
    """

    __slots__ = ("s0", "length", "kappa0", "kappa1", "x0", "y0", "psi0", "c0", "sn0",
                 "rate", "is_clothoid", "scale", "centre", "end", "c1", "sn1")

    def __init__(self, s0: float, length: float, kappa0: float, kappa1: float,
                 x0: float, y0: float, psi0: float) -> None:
        self.s0, self.length, self.kappa0, self.kappa1 = s0, length, kappa0, kappa1
        self.x0, self.y0, self.psi0 = x0, y0, psi0
        self.c0, self.sn0 = math.cos(psi0), math.sin(psi0)
        self.is_clothoid = kappa0 != kappa1
        if self.is_clothoid and kappa0 != 0.0:
            raise ValueError("a clothoid segment must start with zero curvature")
        self.rate = (kappa1 - kappa0) / length if self.is_clothoid else 0.0
        # Clothoid: heading ψ0 + c u² with c = rate/2; Fresnel scale sqrt(π / 2|c|).
        self.scale = math.sqrt(math.pi / abs(self.rate)) if self.is_clothoid else 0.0
        self.end = self.position(length)
        psi1 = self.heading(length)
        self.c1, self.sn1 = math.cos(psi1), math.sin(psi1)
        k = kappa0
        # centre of an arc; the radial vector centre -> point is (sin ψ, -cos ψ)/κ
        self.centre = ((x0 - self.sn0 / k, y0 + self.c0 / k)
                       if k != 0.0 and not self.is_clothoid else None)

    def kappa(self, u: float) -> float:
        return self.kappa0 + self.rate * u

    def heading(self, u: float) -> float:
        return self.psi0 + self.kappa0 * u + 0.5 * self.rate * u * u

    def position(self, u: float) -> tuple[float, float]:
        """Global (x, y) at local arc length ``u`` (may lie outside [0, length])."""
        if self.is_clothoid:
            fs, fc = fresnel(abs(u) / self.scale)
            # Both integrals are odd in u; the sine one is odd in the curvature rate too.
            lx = math.copysign(self.scale * float(fc), u)
            ly = math.copysign(self.scale * float(fs), self.rate * u)
        elif self.kappa0 == 0.0:
            lx, ly = u, 0.0
        else:
            k = self.kappa0
            lx = math.sin(k * u) / k
            ly = (1.0 - math.cos(k * u)) / k
        return self.x0 + self.c0 * lx - self.sn0 * ly, self.y0 + self.sn0 * lx + self.c0 * ly

    def along(self, x: float, y: float) -> float:
        """Distance of (x, y) along the start tangent from the segment's start [m]."""
        return (x - self.x0) * self.c0 + (y - self.y0) * self.sn0

    def in_slab(self, x: float, y: float) -> bool:
        """(x, y) lies between the normal lines at the segment's start and end."""
        x1, y1 = self.end
        return self.along(x, y) >= 0.0 and (x - x1) * self.c1 + (y - y1) * self.sn1 <= 0.0

    def closest_u(self, x: float, y: float) -> float:
        """Clothoid: local arc length of the point closest to (x, y), by Newton from the
        projection on the start tangent (straights and arcs: closed forms in
        :meth:`Track.project`).  Not clamped."""
        return self._newton(x, y, min(max(self.along(x, y), 0.0), self.length))

    def _newton(self, x: float, y: float, u: float) -> float:
        """Solve (P - r(u))·t(u) = 0; derivative -(1 - κ(u) d_n), d_n the lateral offset."""
        for _ in range(_NEWTON_MAX):
            px, py = self.position(u)
            psi = self.heading(u)
            tx, ty = math.cos(psi), math.sin(psi)
            dx, dy = x - px, y - py
            step = (dx * tx + dy * ty) / (1.0 - self.kappa(u) * (dy * tx - dx * ty))
            u += step
            if abs(step) < _NEWTON_TOL:
                break
        return u


@dataclass(frozen=True)
class Track:
    """A straight, an optional clothoid and a circular curve (see the module docstring).

    Parameters
    ----------
    straight_length : length of the initial straight [m] (>= 0).
    radius : radius of the curve's centre line [m] (> 0).
    curve_length : length of the circular curve along the centre line [m] (> 0).
    direction : "left" (counter-clockwise, default) or "right".
    transition_length : length of the clothoid between straight and curve [m] (0: none).
    gauge : track gauge [m]; the rails' reference lines are at ±gauge/2.
    cant : optional :class:`trambogie.track_cant.Cant` (e.g. ``Cant.for_track``).
    gradient : optional :class:`trambogie.track_cant.Gradient`.
    irregularities : optional :class:`trambogie.irregularities.Irregularities`.
    """

    straight_length: float
    radius: float
    curve_length: float
    direction: Literal["left", "right"] = "left"
    transition_length: float = 0.0
    gauge: float = STANDARD_GAUGE
    cant: Cant | None = None
    gradient: Gradient | None = None
    irregularities: Irregularities | None = field(default=None, compare=False)
    _segments: tuple[_Segment, ...] = field(init=False, repr=False, compare=False)
    _bounds: tuple = field(init=False, repr=False, compare=False)
    _segment_table: np.ndarray = field(init=False, repr=False, compare=False)
    _geometry_table: np.ndarray = field(init=False, repr=False, compare=False)
    _irregularity_table: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        self._check()
        kappa = self.sign / self.radius
        segs = [_Segment(0.0, self.straight_length, 0.0, 0.0, 0.0, 0.0, 0.0)]
        if self.transition_length > 0.0:
            segs.append(self._next(segs[-1], self.transition_length, 0.0, kappa))
        segs.append(self._next(segs[-1], self.curve_length, kappa, kappa))
        object.__setattr__(self, "_segments", tuple(segs))
        last = len(segs) - 1
        object.__setattr__(self, "_bounds", tuple(
            (seg, -math.inf if i == 0 else 0.0, math.inf if i == last else seg.length)
            for i, seg in enumerate(segs)))
        object.__setattr__(self, "_segment_table", _segment_table(self._bounds))
        object.__setattr__(self, "_geometry_table", _geometry_table(self))
        irr = self.irregularities
        coef = (np.zeros((1, 4, 4)) if irr is None else np.ascontiguousarray(irr.coefficients))
        coef.flags.writeable = False
        object.__setattr__(self, "_irregularity_table", coef)

    def _check(self) -> None:
        checks = [
            ("straight_length", self.straight_length >= 0.0, "must be >= 0 m"),
            ("radius", self.radius > 0.0, "must be > 0 m"),
            ("curve_length", self.curve_length > 0.0, "must be > 0 m"),
            ("transition_length", self.transition_length >= 0.0, "must be >= 0 m"),
            ("gauge", 0.0 < self.gauge < 2.0 * self.radius, "must be in (0, 2 radius) m"),
            ("direction", self.direction in _SIDES, "must be 'left' or 'right'"),
        ]
        for name, ok, msg in checks:
            if not ok:
                raise ParameterError(f"track: parameter {name!r} = {getattr(self, name)!r} {msg}")
        if self.cant is not None and self.cant.curve_sign != self.sign:
            raise ParameterError(f"track: the cant's curve_sign {self.cant.curve_sign:+g} does not "
                                 f"match the {self.direction} curve")
        turn = self.curve_length / self.radius + 0.5 * self.transition_length / self.radius
        if turn >= 2.0 * math.pi:
            raise ParameterError(
                f"track: curve_length {self.curve_length} m turns {turn:.2f} rad >= 2π "
                "(a full circle); shorten the curve"
            )

    @staticmethod
    def _next(prev: _Segment, length: float, kappa0: float, kappa1: float) -> _Segment:
        x, y = prev.position(prev.length)
        return _Segment(prev.s0 + prev.length, length, kappa0, kappa1, x, y,
                        prev.heading(prev.length))

    # ---- sides and radii -------------------------------------------------------------
    @property
    def sign(self) -> float:
        """+1 for a left curve, -1 for a right curve (sign of the curvature)."""
        return 1.0 if self.direction == "left" else -1.0

    @property
    def inner_side(self) -> str:
        """"left" or "right": the side of the curve's inner rail and wheels."""
        return "left" if self.direction == "left" else "right"

    @property
    def outer_side(self) -> str:
        """"left" or "right": the side of the curve's outer rail and wheels."""
        return "right" if self.direction == "left" else "left"

    def radius_at(self, lateral_offset: float) -> float:
        """Radius [m] in the curve of a line at ``lateral_offset`` [m] (left positive)."""
        return self.radius - self.sign * lateral_offset

    @property
    def radius_outer_rail(self) -> float:
        """Radius of the outer rail's reference line, ``radius + gauge/2`` [m]."""
        return self.radius + 0.5 * self.gauge

    @property
    def radius_inner_rail(self) -> float:
        """Radius of the inner rail's reference line, ``radius - gauge/2`` [m]."""
        return self.radius - 0.5 * self.gauge

    def rail_offset(self, side: str) -> float:
        """Lateral offset [m] of the ``side`` ("left"/"right") rail's reference line."""
        if side not in _SIDES:
            raise ValueError(f"side must be 'left' or 'right', got {side!r}")
        return 0.5 * self.gauge if side == "left" else -0.5 * self.gauge

    # ---- stations ---------------------------------------------------------------------
    @property
    def curve_entry(self) -> float:
        """Arc length [m] where the curvature departs from zero (= straight_length)."""
        return self.straight_length

    @property
    def curve_start(self) -> float:
        """Arc length [m] where the full curvature 1/radius is reached."""
        return self.straight_length + self.transition_length

    @property
    def length(self) -> float:
        """Total length of the track [m]."""
        return self.curve_start + self.curve_length

    # ---- evaluation at arc length -----------------------------------------------------
    def _locate(self, s: float) -> tuple[_Segment, float]:
        segs = self._segments
        for seg in reversed(segs[1:]):
            if s >= seg.s0:
                return seg, s - seg.s0
        return segs[0], s

    def curvature(self, s: float) -> float:
        """Signed curvature κ(s) [1/m] (positive: turning left)."""
        seg, u = self._locate(s)
        return seg.kappa(u)

    def heading(self, s: float) -> float:
        """Heading ψ(s) [rad] of the tangent from global +x, counter-clockwise."""
        seg, u = self._locate(s)
        return seg.heading(u)

    def pose(self, s: float) -> tuple[float, float, float]:
        """Plain-float (x, y, heading) [m, m, rad] of the centre line at ``s`` (fast path)."""
        seg, u = self._locate(s)
        x, y = seg.position(u)
        return x, y, seg.heading(u)

    def position(self, s: float) -> np.ndarray:
        """Global position (x, y, 0) [m] of the centre line at ``s``."""
        seg, u = self._locate(s)
        x, y = seg.position(u)
        return np.array([x, y, 0.0])

    def frame(self, s: float) -> tuple[np.ndarray, np.ndarray]:
        """Track frame at ``s``: origin (3,) [m] and rotation matrix (3, 3) track -> global;
        canted and graded when the track has cant or a gradient (module docstring; the
        irregularities are not part of it)."""
        if self.cant is None and self.gradient is None:
            psi = self.heading(s)
            c, si = math.cos(psi), math.sin(psi)
            rot = np.array([[c, -si, 0.0], [si, c, 0.0], [0.0, 0.0, 1.0]])
            return self.position(s), rot
        from trambogie.track_cant import track_frame
        return track_frame(self, s, self.cant, self.gradient)

    def rail_frame(self, x: float, y: float, z: float, side: str) -> dict:
        """The rail frame of side ``side`` at the global point (x, y, z) [m]
        (:func:`rail_frame_nb`): ``s`` [m], ``curvature`` of the rail in plan [1/m],
        ``local`` (3,) the point in the rail frame [m], ``rotation`` (3, 3) rail frame ->
        global, ``origin`` (3,) [m]."""
        R, O = np.empty((3, 3)), np.empty(3)
        s_, kappa, xl, yl, zl = rail_frame_nb(self._segment_table, self._geometry_table,
                                              self._irregularity_table, float(x), float(y),
                                              float(z), 1.0 if side == "left" else -1.0, R, O)
        return {"s": s_, "curvature": kappa, "local": np.array([xl, yl, zl]), "rotation": R,
                "origin": O}

    @property
    def geometry_table(self) -> np.ndarray:
        """Cant, gradient and irregularity header as a read-only float array (``G_*``) for
        :func:`rail_frame_nb`."""
        return self._geometry_table

    @property
    def irregularity_table(self) -> np.ndarray:
        """The irregularities' spline coefficients (n-1, 4, 4) for :func:`rail_frame_nb`
        (zeros (1, 4, 4) without irregularities)."""
        return self._irregularity_table

    def to_global(self, s: float, lateral: float, vertical: float = 0.0) -> np.ndarray:
        """Global position [m] of the point (s, lateral, vertical) given in track coordinates."""
        origin, rot = self.frame(s)
        return origin + rot[:, 1] * lateral + rot[:, 2] * vertical

    # ---- projection -------------------------------------------------------------------
    def project(self, x: float, y: float) -> tuple[float, float, float]:
        """Closest centre-line point of the global point (x, y) (z is irrelevant).

        Parameters
        ----------
        x, y : global coordinates [m] (plain floats).

        Returns
        -------
        s : arc length [m] of the closest centre-line point.
        lateral : signed distance [m] from the centre line, left positive.
        heading : track heading ψ(s) [rad] at that point.

        Valid for points closer to the centre line than the radius (the closest point is
        then unique); the first segment is extended backwards and the last forwards.
        """
        best = math.inf
        best_clamped = True
        s_best = lat_best = psi_best = 0.0
        # Candidates of every segment, clamped to its range (the first extended backwards,
        # the last forwards); the nearest wins.  Straights and arcs are inlined (closed
        # forms) because this runs millions of times per simulation.
        for seg, lo, hi in self._bounds:
            if seg.centre is not None:  # arc: angle about the centre
                k = seg.kappa0
                cx, cy = seg.centre
                dpsi = math.atan2(y - cy, x - cx) + math.copysign(_HALF_PI, k) - seg.psi0
                dpsi -= _TWO_PI * round((dpsi - 0.5 * k * seg.length) / _TWO_PI)
                u = min(max(dpsi / k, lo), hi)
                psi = seg.psi0 + k * u
                sp, cp = math.sin(psi), math.cos(psi)
                px, py = cx + sp / k, cy - cp / k
            elif not seg.is_clothoid:  # straight
                u = min(max((x - seg.x0) * seg.c0 + (y - seg.y0) * seg.sn0, lo), hi)
                psi, sp, cp = seg.psi0, seg.sn0, seg.c0
                px, py = seg.x0 + cp * u, seg.y0 + sp * u
            elif seg.in_slab(x, y):  # clothoid: Newton (else an end point, covered above)
                u = min(max(seg.closest_u(x, y), lo), hi)
                px, py = seg.position(u)
                psi = seg.heading(u)
                sp, cp = math.sin(psi), math.cos(psi)
            else:
                continue
            dx, dy = x - px, y - py
            d2 = dx * dx + dy * dy
            # At a segment junction a clamped end point and the true foot point on the
            # next segment can tie to rounding (1e-18 m^2): the foot point wins the tie.
            clamped = u == lo or u == hi
            if d2 < best or (best_clamped and not clamped and d2 <= best * (1 + 1e-12)):
                best, s_best, lat_best, psi_best = d2, seg.s0 + u, dy * cp - dx * sp, psi
                best_clamped = clamped
        return s_best, lat_best, psi_best

    @property
    def segment_table(self) -> np.ndarray:
        """The segments as a read-only float array (one row per segment, columns ``SEG_*``)
        for :func:`project_nb`."""
        return self._segment_table

    # ---- vectorised helpers (viz, tests) -----------------------------------------------
    def positions(self, s: np.ndarray) -> np.ndarray:
        """Centre-line positions (N, 3) [m] at the arc lengths ``s`` (N,)."""
        return np.array([self.position(float(si)) for si in np.ravel(s)]).reshape(-1, 3)

    def headings(self, s: np.ndarray) -> np.ndarray:
        """Headings (N,) [rad] at the arc lengths ``s`` (N,)."""
        return np.array([self.heading(float(si)) for si in np.ravel(s)])

    def rail_lines(self, s_from: float, s_to: float, n: int = 200) -> dict[str, np.ndarray]:
        """Both rails' reference lines over a stretch, for drawing.

        Returns
        -------
        dict with "left" and "right": global points (n, 3) [m] at lateral ±gauge/2, and
        "s": the arc lengths (n,) [m].
        """
        s = np.linspace(s_from, s_to, n)
        out: dict[str, np.ndarray] = {"s": s}
        for side in _SIDES:
            off = self.rail_offset(side)
            out[side] = np.array([self.to_global(float(si), off) for si in s])
        return out


# ---- compiled projection ------------------------------------------------------------------
# Columns of Track.segment_table: kind (SEG_STRAIGHT/ARC/CLOTHOID), start arc length, length,
# curvature at the start, curvature rate, start pose (x, y, psi, cos, sin), Fresnel scale,
# arc centre, end point, end tangent (cos, sin), clamp range of the local arc length.
(SEG_KIND, SEG_S0, SEG_LENGTH, SEG_KAPPA0, SEG_RATE, SEG_X0, SEG_Y0, SEG_PSI0, SEG_C0, SEG_SN0,
 SEG_SCALE, SEG_CX, SEG_CY, SEG_X1, SEG_Y1, SEG_C1, SEG_SN1, SEG_LO, SEG_HI) = range(19)
SEG_COLUMNS = 19
SEG_STRAIGHT, SEG_ARC, SEG_CLOTHOID = 0.0, 1.0, 2.0


def _segment_table(bounds) -> np.ndarray:
    rows = []
    for seg, lo, hi in bounds:
        kind = (SEG_CLOTHOID if seg.is_clothoid else SEG_ARC if seg.centre is not None
                else SEG_STRAIGHT)
        cx, cy = seg.centre if seg.centre is not None else (0.0, 0.0)
        rows.append([kind, seg.s0, seg.length, seg.kappa0, seg.rate, seg.x0, seg.y0, seg.psi0,
                     seg.c0, seg.sn0, seg.scale, cx, cy, seg.end[0], seg.end[1], seg.c1,
                     seg.sn1, lo, hi])
    table = np.array(rows, dtype=np.float64)
    table.flags.writeable = False
    return table


@numba.njit(cache=True)
def fresnel_nb(x: float) -> tuple[float, float]:
    """(S(x), C(x)) = (∫_0^x sin(π t²/2) dt, ∫_0^x cos(π t²/2) dt), scipy's convention.

    Power series (Abramowitz & Stegun 7.3.11, 7.3.13) summed over the terms z^k / k! with
    z = π x²/2: the largest term is about e^z/√(2πz), so the round-off stays below 1e-14 for
    |x| <= 2.  A clothoid of a valid :class:`Track` turns by θ < 2π and needs x <= √(2θ/π) < 2.
    """
    ax = abs(x)
    z = 0.5 * math.pi * ax * ax
    term = 1.0  # z^k / k!
    c = s = 0.0
    k = 0
    while k < 400:
        sign = 1.0 if (k // 2) % 2 == 0 else -1.0
        if k % 2 == 0:
            c += sign * term / (2 * k + 1)
        else:
            s += sign * term / (2 * k + 1)
        k += 1
        term *= z / k
        if term < 1e-18 * (abs(c) + abs(s) + 1e-300) and k > 2:
            break
    return math.copysign(ax * s, x), math.copysign(ax * c, x)


@numba.njit(cache=True)
def _clothoid_position(row, u: float) -> tuple[float, float]:
    fs, fc = fresnel_nb(abs(u) / row[SEG_SCALE])
    lx = math.copysign(row[SEG_SCALE] * fc, u)
    ly = math.copysign(row[SEG_SCALE] * fs, row[SEG_RATE] * u)
    c0, sn0 = row[SEG_C0], row[SEG_SN0]
    return row[SEG_X0] + c0 * lx - sn0 * ly, row[SEG_Y0] + sn0 * lx + c0 * ly


@numba.njit(cache=True)
def _clothoid_closest(row, x: float, y: float) -> float:
    """Newton of :meth:`_Segment._newton` from the projection on the start tangent."""
    along = (x - row[SEG_X0]) * row[SEG_C0] + (y - row[SEG_Y0]) * row[SEG_SN0]
    u = min(max(along, 0.0), row[SEG_LENGTH])
    for _ in range(_NEWTON_MAX):
        px, py = _clothoid_position(row, u)
        psi = row[SEG_PSI0] + row[SEG_KAPPA0] * u + 0.5 * row[SEG_RATE] * u * u
        tx, ty = math.cos(psi), math.sin(psi)
        dx, dy = x - px, y - py
        kappa = row[SEG_KAPPA0] + row[SEG_RATE] * u
        step = (dx * tx + dy * ty) / (1.0 - kappa * (dy * tx - dx * ty))
        u += step
        if abs(step) < _NEWTON_TOL:
            break
    return u


@numba.njit(cache=True)
def project_full_nb(table, x: float, y: float) -> tuple[float, float, float, float]:
    """:meth:`Track.project` compiled, with the curvature: (s, lateral, heading, κ(s)) of the
    global point (x, y).

    ``table`` is :attr:`Track.segment_table`; same candidates, clamping and tie rule.
    """
    best = math.inf
    best_clamped = True
    s_best = lat_best = psi_best = kappa_best = 0.0
    for i in range(table.shape[0]):
        row = table[i]
        lo, hi = row[SEG_LO], row[SEG_HI]
        kind = row[SEG_KIND]
        if kind == SEG_ARC:
            k = row[SEG_KAPPA0]
            cx, cy = row[SEG_CX], row[SEG_CY]
            dpsi = math.atan2(y - cy, x - cx) + math.copysign(_HALF_PI, k) - row[SEG_PSI0]
            # Python's round(): half to even, as np.rint
            dpsi -= _TWO_PI * np.rint((dpsi - 0.5 * k * row[SEG_LENGTH]) / _TWO_PI)
            u = min(max(dpsi / k, lo), hi)
            psi = row[SEG_PSI0] + k * u
            sp, cp = math.sin(psi), math.cos(psi)
            px, py = cx + sp / k, cy - cp / k
        elif kind == SEG_STRAIGHT:
            u = min(max((x - row[SEG_X0]) * row[SEG_C0] + (y - row[SEG_Y0]) * row[SEG_SN0], lo),
                    hi)
            psi, sp, cp = row[SEG_PSI0], row[SEG_SN0], row[SEG_C0]
            px, py = row[SEG_X0] + cp * u, row[SEG_Y0] + sp * u
        else:
            along = (x - row[SEG_X0]) * row[SEG_C0] + (y - row[SEG_Y0]) * row[SEG_SN0]
            beyond = (x - row[SEG_X1]) * row[SEG_C1] + (y - row[SEG_Y1]) * row[SEG_SN1]
            if not (along >= 0.0 and beyond <= 0.0):
                continue
            u = min(max(_clothoid_closest(row, x, y), lo), hi)
            px, py = _clothoid_position(row, u)
            psi = row[SEG_PSI0] + row[SEG_KAPPA0] * u + 0.5 * row[SEG_RATE] * u * u
            sp, cp = math.sin(psi), math.cos(psi)
        dx, dy = x - px, y - py
        d2 = dx * dx + dy * dy
        clamped = u == lo or u == hi
        if d2 < best or (best_clamped and not clamped and d2 <= best * (1 + 1e-12)):
            best, s_best, lat_best, psi_best = d2, row[SEG_S0] + u, dy * cp - dx * sp, psi
            # beyond the ends the first/last segment continues (its curvature held)
            kappa_best = row[SEG_KAPPA0] + row[SEG_RATE] * min(max(u, 0.0), row[SEG_LENGTH])
            best_clamped = clamped
    return s_best, lat_best, psi_best, kappa_best


@numba.njit(cache=True)
def project_nb(table, x: float, y: float) -> tuple[float, float, float]:
    """:meth:`Track.project` compiled: (s, lateral, heading) of the global point (x, y)
    (:func:`project_full_nb` without the curvature)."""
    s, lateral, psi, _ = project_full_nb(table, x, y)
    return s, lateral, psi


# ---- cant, gradient, irregularities for compiled callers ----------------------------------
# Header of Track.geometry_table, then the cant profile's stations, values and cumulative
# integral (G_N_CANT each) and the gradient profile's (G_N_GRADIENT each).
(G_GENERAL, G_RAIL_CENTRE_DISTANCE, G_PIVOT, G_CURVE_SIGN, G_N_CANT, G_N_GRADIENT, G_IRREGULAR,
 G_IRR_S0, G_IRR_DS) = range(9)
G_HEADER = 9


def _geometry_table(track: Track) -> np.ndarray:
    from trambogie.track_cant import RAIL_CENTRE_DISTANCE

    cant, grad, irr = track.cant, track.gradient, track.irregularities
    head = np.zeros(G_HEADER)
    head[G_GENERAL] = float(cant is not None or grad is not None or irr is not None)
    head[G_RAIL_CENTRE_DISTANCE] = (RAIL_CENTRE_DISTANCE if cant is None
                                    else cant.rail_centre_distance)
    head[G_PIVOT] = 0.0 if cant is None else cant.pivot_lateral
    head[G_CURVE_SIGN] = track.sign
    parts = [head]
    for index, profile in ((G_N_CANT, None if cant is None else cant.profile),
                           (G_N_GRADIENT, None if grad is None else grad.profile)):
        arrays = ((np.zeros(1), np.zeros(1), np.zeros(1)) if profile is None
                  else profile.arrays)
        head[index] = arrays[0].size
        parts += list(arrays)
    if irr is not None:
        head[G_IRREGULAR], head[G_IRR_S0], head[G_IRR_DS] = 1.0, irr.s0, irr.ds
    table = np.concatenate(parts).astype(np.float64)
    table.flags.writeable = False
    return table


@numba.njit(cache=True)
def _profile_nb(geo, start: int, n: int, s: float) -> tuple[float, float]:
    return piecewise_linear_nb(geo[start:start + n], geo[start + n:start + 2 * n],
                               geo[start + 2 * n:start + 3 * n], s)


@numba.njit(cache=True, inline="always")
def rail_frame_nb(seg, geo, irr, px: float, py: float, pz: float, side: float, R, O):
    """The frame of one rail at the global point p = (px, py, pz) (module docstring).

    Projects p onto the centre line in plan and builds, at that arc length s, the canted,
    graded track frame rolled by the cross level and, for the rail of ``side`` (+1 left,
    −1 right), shifted by its irregular deviation and turned by its heading.  Writes the
    rotation rail frame → global into ``R`` (3, 3) and its origin into ``O`` (3,).

    Returns
    -------
    (s [m], curvature of the rail in plan [1/m], x, y, z of p in the rail frame [m]).
    On a plane track without irregularities this is the track frame of the plan
    projection: x = 0, y = the lateral offset, z = pz.
    """
    s, lateral, psi, kappa = project_full_nb(seg, px, py)
    c, sn = math.cos(psi), math.sin(psi)
    if geo[G_GENERAL] == 0.0:
        R[0, 0], R[0, 1], R[0, 2] = c, -sn, 0.0
        R[1, 0], R[1, 1], R[1, 2] = sn, c, 0.0
        R[2, 0], R[2, 1], R[2, 2] = 0.0, 0.0, 1.0
        O[0], O[1], O[2] = px + lateral * sn, py - lateral * c, 0.0
        return s, kappa, 0.0, lateral, pz
    e = geo[G_RAIL_CENTRE_DISTANCE]
    n_c, n_g = int(geo[G_N_CANT]), int(geo[G_N_GRADIENT])
    cant, _ = _profile_nb(geo, G_HEADER, n_c, s)
    gradient, elevation = _profile_nb(geo, G_HEADER + 3 * n_c, n_g, s)
    rho = -geo[G_CURVE_SIGN] * math.asin(cant / e)
    dy = dz = yaw = dkappa = 0.0
    if geo[G_IRREGULAR] != 0.0:
        v = evaluate_nb(irr, geo[G_IRR_S0], geo[G_IRR_DS], s)
        dy = v[0] + 0.5 * side * v[3]
        dz = v[1]
        yaw = v[4] + 0.5 * side * v[7]
        dkappa = v[8] + 0.5 * side * v[11]
        roll_irr = v[2] / e
    else:
        roll_irr = 0.0
    # the cross-section of the graded, canted track at s
    track_frame_nb(px + lateral * sn, py - lateral * c, psi, rho, math.atan(gradient),
                   elevation, geo[G_PIVOT], R, O)
    # rolled by the cross level about its origin, then the rail's offset and heading
    cr, sr = math.cos(roll_irr), math.sin(roll_irr)
    cy, sy = math.cos(yaw), math.sin(yaw)
    for r in range(3):
        a1 = cr * R[r, 1] + sr * R[r, 2]
        a2 = -sr * R[r, 1] + cr * R[r, 2]
        O[r] += a1 * dy + a2 * dz
        a0 = R[r, 0]
        R[r, 0] = cy * a0 + sy * a1
        R[r, 1] = -sy * a0 + cy * a1
        R[r, 2] = a2
    dx0, dx1, dx2 = px - O[0], py - O[1], pz - O[2]
    return (s, kappa + dkappa, R[0, 0] * dx0 + R[1, 0] * dx1 + R[2, 0] * dx2,
            R[0, 1] * dx0 + R[1, 1] * dx1 + R[2, 1] * dx2,
            R[0, 2] * dx0 + R[1, 2] * dx1 + R[2, 2] * dx2)
