"""Precomputed contact tables and the quantities derived from a sweep of lateral shifts.

A :class:`ContactTable` holds the slot contacts of :func:`trambogie.contact.geometry.
slot_contacts` (rail-local frame, see :mod:`trambogie.contact`) on a regular grid of the
wheel centre's lateral position u_c (relative to its nominal position), roll φ and yaw ψ,
computed at the reference height z_c = r0.  A lookup interpolates linearly in u_c and roll and
with Catmull-Rom cubics in yaw (the gap of a flange contact is nearly quadratic in yaw, so
linear interpolation would err by about r tan²δ h²/8: 0.14 mm at h = 0.02 rad; the cubic is
C1, exact at the nodes, one-sided quadratic in the end cells).  The grid resolution is a
parameter.  At the nodes the table returns exactly the direct computation.  Two rules keep
the interpolation honest:

- the gap of each slot is always interpolated (it is continuous, being a minimum over a
  fixed region), and the actual height enters additively: gap(z_c) = gap(r0) + z_c - r0;
  so is cos δ, from which the penetration -gap cos δ is formed: it stays continuous;
- the other quantities of a slot are interpolated only over nodes whose slot minimum is a
  real contact point (an interior local minimum, not the region's edge), and only when the
  contact points of those nodes lie within ``jump_tol`` on the wheel profile (then with
  linear weights renormalised over them if some nodes were not real); otherwise the cell
  spans a jump of the contact point within the slot and the values of the real node of
  largest weight are used, so a jump is never smeared into points that do not exist (it is
  then located to within half a grid step).

Equivalent conicity (EN 15302:2008+A1:2010 style) from the rolling radius difference
Δr(y) of a wheelset over its lateral shift y:

- "harmonic": the describing-function (first-harmonic) linearisation of a sinusoidal
  wheelset motion y = ŷ sin τ:  λ_e(ŷ) = (1/(2π ŷ)) ∫_0^{2π} Δr(ŷ sin τ) sin τ dτ,
  exact (= λ) for a linear Δr = 2 λ y;
- "regression": half the slope of the least-squares line through Δr(y), |y| <= ŷ (the
  linear-regression method of EN 15302, Annex on the calculation methods).

Both return λ_e = Δr/(2y) for profiles with constant conicity; they differ for the
nonlinear Δr of worn or S1002 profiles, as the standard also notes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from trambogie.contact.geometry import (
    K_SLOTS,
    NQ,
    Q_COS,
    Q_GAP,
    Q_INTERIOR,
    Q_YWHEEL,
    WheelRailPair,
    slot_contacts,
)
from trambogie.params import ParameterError


@dataclass(frozen=True)
class Grid:
    """Regular grid start, step, count of one table axis (count 1: a single value)."""

    start: float
    step: float
    count: int

    @classmethod
    def span(cls, lo: float, hi: float, step: float, name: str) -> Grid:
        if hi < lo or (hi > lo and not step > 0.0):
            raise ParameterError(f"table axis {name}: need lo <= hi and step > 0, got "
                                 f"{lo}, {hi}, {step}")
        if hi == lo:
            return cls(lo, 1.0, 1)
        n = int(round((hi - lo) / step)) + 1
        return cls(lo, (hi - lo) / (n - 1), n)

    def values(self) -> np.ndarray:
        return self.start + self.step * np.arange(self.count)


@dataclass(frozen=True, eq=False)
class ContactTable:
    """Slot contacts of one wheel/rail pair on a (u_c, roll, yaw) grid (rail-local frame).

    ``values`` has shape (n_u, n_roll, n_yaw, K_SLOTS, NQ); ``u_nominal`` is the wheel
    centre's nominal u_c [m], the u axis is relative to it; ``rail_curvature`` [1/m] is the
    rail's curvature in plan the table was computed for (rail-local sign).
    """

    pair: WheelRailPair
    u_nominal: float
    u: Grid
    roll: Grid
    yaw: Grid
    values: np.ndarray
    jump_tol: float = 2e-3
    rail_curvature: float = 0.0

    @classmethod
    def build(cls, pair: WheelRailPair, u_nominal: float, u: Grid, roll: Grid, yaw: Grid,
              jump_tol: float = 2e-3, rail_curvature: float = 0.0) -> ContactTable:
        """Compute the table directly at every node (cost: one slot search per node).

        ``rail_curvature``: the rail's curvature in plan in the rail-local frame [1/m]
        (see :func:`~trambogie.contact.geometry.slice_gaps`), 0 for straight track.
        """
        r0 = pair.nominal_radius
        vals = np.empty((u.count, roll.count, yaw.count, K_SLOTS, NQ))
        for i, du in enumerate(u.values()):
            for j, phi in enumerate(roll.values()):
                for k, psi in enumerate(yaw.values()):
                    vals[i, j, k] = slot_contacts(pair, u_nominal + du, r0, phi, psi,
                                                  rail_curvature)
        return cls(pair, u_nominal, u, roll, yaw, vals, jump_tol, rail_curvature)

    def node(self, i: int, j: int, k: int) -> tuple[float, float, float]:
        """(u_c, roll, yaw) of a grid node, u_c absolute [m]."""
        return (self.u_nominal + self.u.start + i * self.u.step,
                self.roll.start + j * self.roll.step, self.yaw.start + k * self.yaw.step)

    def lookup(self, u_c: float, roll: float, yaw: float, out: np.ndarray) -> bool:
        """Interpolate the slot contacts at (u_c, roll, yaw) into ``out`` (K_SLOTS, NQ).

        Returns False (``out`` untouched) outside the table; the gap is at z_c = r0.
        """
        return _lookup(self.values, self.u.start, self.u.step, self.u.count,
                       self.roll.start, self.roll.step, self.roll.count,
                       self.yaw.start, self.yaw.step, self.yaw.count,
                       u_c - self.u_nominal, roll, yaw, self.jump_tol, out)


@numba.njit(cache=True)
def _linear_weights(x, start, step, count, idx, w):
    """Nodes and weights of linear interpolation on a regular axis; 0 nodes if outside."""
    if count == 1:
        idx[0], w[0] = 0, 1.0
        return 1
    t = (x - start) / step
    if t < -1e-9 or t > count - 1 + 1e-9:
        return 0
    i = min(max(int(math.floor(t)), 0), count - 2)
    f = min(max(t - i, 0.0), 1.0)
    idx[0], w[0], idx[1], w[1] = i, 1.0 - f, i + 1, f
    return 2


@numba.njit(cache=True)
def _cubic_weights(x, start, step, count, idx, w):
    """Catmull-Rom (cubic, C1, exact at nodes) weights; one-sided quadratic in end cells."""
    if count < 3:
        return _linear_weights(x, start, step, count, idx, w)
    t = (x - start) / step
    if t < -1e-9 or t > count - 1 + 1e-9:
        return 0
    i = min(max(int(math.floor(t)), 0), count - 2)
    f = min(max(t - i, 0.0), 1.0)
    if i == 0:  # quadratic through nodes 0, 1, 2
        idx[0], w[0] = 0, 0.5 * (f - 1.0) * (f - 2.0)
        idx[1], w[1] = 1, -f * (f - 2.0)
        idx[2], w[2] = 2, 0.5 * f * (f - 1.0)
        return 3
    if i == count - 2:  # quadratic through nodes i-1, i, i+1
        idx[0], w[0] = i - 1, 0.5 * f * (f - 1.0)
        idx[1], w[1] = i, 1.0 - f * f
        idx[2], w[2] = i + 1, 0.5 * f * (f + 1.0)
        return 3
    f2, f3 = f * f, f * f * f
    idx[0], w[0] = i - 1, 0.5 * (-f3 + 2.0 * f2 - f)
    idx[1], w[1] = i, 0.5 * (3.0 * f3 - 5.0 * f2 + 2.0)
    idx[2], w[2] = i + 1, 0.5 * (-3.0 * f3 + 4.0 * f2 + f)
    idx[3], w[3] = i + 2, 0.5 * (f3 - f2)
    return 4


@numba.njit(cache=True)
def _weighted_sum(values, k, q, iu, wu, n_u, ir, wr, n_r, iy, wy, n_y):
    """Σ wu wr wy · values[iu, ir, iy, k, q] over the interpolation nodes of one query."""
    acc = 0.0
    for a in range(n_u):
        for b in range(n_r):
            for c in range(n_y):
                acc += wu[a] * wr[b] * wy[c] * values[iu[a], ir[b], iy[c], k, q]
    return acc


@numba.njit(cache=True)
def _lookup(values, u0, du, nu, r0, dr, nr, y0, dy, ny, u, roll, yaw, jump_tol, out):
    iu = np.empty(4, np.int64)
    ir = np.empty(4, np.int64)
    iy = np.empty(4, np.int64)
    jy = np.empty(4, np.int64)
    wu = np.empty(4)
    wr = np.empty(4)
    wy = np.empty(4)
    vy = np.empty(4)
    n_u = _linear_weights(u, u0, du, nu, iu, wu)
    n_r = _linear_weights(roll, r0, dr, nr, ir, wr)
    n_y = _cubic_weights(yaw, y0, dy, ny, iy, wy)
    m_y = _linear_weights(yaw, y0, dy, ny, jy, vy)
    if n_u == 0 or n_r == 0 or n_y == 0:
        return False
    nk = values.shape[3]
    for k in range(nk):
        # gap (column 0) and cos δ (11): always the full interpolation over all nodes, so
        # that the penetration -gap cos δ is continuous
        for q in (0, 11):
            out[k, q] = _weighted_sum(values, k, q, iu, wu, n_u, ir, wr, n_r, iy, wy, n_y)
        # the other quantities: only from nodes whose slot minimum is a real contact
        # (interior flag, column 10), and only if their contact points lie within jump_tol
        lo, hi = 1e300, -1e300
        n_real, n_all = 0, 0
        for a in range(n_u):
            for b in range(n_r):
                for c in range(n_y):
                    n_all += 1
                    node = values[iu[a], ir[b], iy[c], k]
                    if node[10] > 0.5:
                        n_real += 1
                        lo, hi = min(lo, node[4]), max(hi, node[4])
        if n_real == n_all and hi - lo <= jump_tol:
            for q in range(1, 11):
                out[k, q] = _weighted_sum(values, k, q, iu, wu, n_u, ir, wr, n_r, iy, wy, n_y)
            continue
        # mixed cell, nearest node real: linear weights renormalised over the real nodes,
        # or the real node of largest weight when they span a jump; nearest node not
        # real (the query sits where the slot has no contact point): that node
        total, best, best_real = 0.0, -1.0, 0.0
        ba, bb, bc = iu[0], ir[0], jy[0]
        ra, rb, rc = iu[0], ir[0], jy[0]
        for a in range(n_u):
            for b in range(n_r):
                for c in range(m_y):
                    w = wu[a] * wr[b] * vy[c]
                    real = values[iu[a], ir[b], jy[c], k, 10] > 0.5
                    if real:
                        total += w
                        if w > best_real:
                            best_real, ra, rb, rc = w, iu[a], ir[b], jy[c]
                    if w > best:
                        best, ba, bb, bc = w, iu[a], ir[b], jy[c]
        nearest_real = values[ba, bb, bc, k, 10] > 0.5
        if best_real > 0.0 and nearest_real:
            ba, bb, bc = ra, rb, rc
        if nearest_real and hi - lo <= jump_tol and total > 0.0:
            for q in range(1, 11):
                acc = 0.0
                for a in range(n_u):
                    for b in range(n_r):
                        for c in range(m_y):
                            node = values[iu[a], ir[b], jy[c], k]
                            if node[10] > 0.5:
                                acc += wu[a] * wr[b] * vy[c] * node[q]
                out[k, q] = acc / total
        else:
            for q in range(1, 11):
                out[k, q] = values[ba, bb, bc, k, q]
    return True


assert (Q_GAP, Q_YWHEEL, Q_INTERIOR, Q_COS) == (0, 4, 10, 11)  # hard-coded in _lookup

# Compiled entry point for compiled callers (the bogie's contact kernel): the arguments of
# ContactTable.lookup unpacked, (values, u0, du, nu, roll0, droll, nroll, yaw0, dyaw, nyaw,
# u_c - u_nominal, roll, yaw, jump_tol, out) -> inside.
lookup_nb = _lookup


# --------------------------------------------------------------------------------------
# Wheelset sweep quantities
# --------------------------------------------------------------------------------------

def equivalent_conicity(shifts: np.ndarray, delta_r: np.ndarray, amplitude: float,
                        method: str = "harmonic") -> float:
    """Equivalent conicity λ_e [-] at wheelset amplitude ŷ [m] from Δr(y) [m].

    Parameters
    ----------
    shifts : lateral wheelset shifts y [m], increasing, covering [-ŷ, ŷ].
    delta_r : rolling radius difference r_left - r_right [m] at ``shifts``
        (positive for a shift to the left on a centring profile).
    amplitude : ŷ [m] > 0.
    method : "harmonic" or "regression" (see the module docstring).
    """
    y = np.asarray(shifts, dtype=float)
    dr = np.asarray(delta_r, dtype=float)
    if not amplitude > 0.0:
        raise ParameterError(f"conicity amplitude must be > 0, got {amplitude}")
    if y[0] > -amplitude + 1e-12 or y[-1] < amplitude - 1e-12:
        raise ParameterError(
            f"shifts cover [{y[0]:.4g}, {y[-1]:.4g}] m, amplitude {amplitude:.4g} m needs more")
    if method == "harmonic":
        tau = np.linspace(0.0, 2.0 * np.pi, 2001)
        f = np.interp(amplitude * np.sin(tau), y, dr) * np.sin(tau)
        return float(np.trapezoid(f, tau) / (2.0 * np.pi * amplitude))
    if method == "regression":
        sel = np.abs(y) <= amplitude + 1e-12
        slope = np.polyfit(y[sel], dr[sel], 1)[0]
        return float(0.5 * slope)
    raise ParameterError(f"conicity method must be 'harmonic' or 'regression', got {method!r}")
