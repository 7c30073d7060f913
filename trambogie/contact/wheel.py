"""One wheel on its rail in the track frame, and a rigid wheelset on both rails.

This is the interface the multibody model calls: :class:`WheelOnRail` places a wheel/rail
pair in the track cross-section frame (x along the track, y left, z up, origin on the track
centre line at top-of-rail height, see :mod:`trambogie.contact`) and answers
:meth:`WheelOnRail.evaluate` from a precomputed :class:`~trambogie.contact.table.
ContactTable` (compiled lookup, a few µs), falling back to the direct computation outside
the table.

Placement (CONTACT's convention for wheelsets, Vollebregt, user guide):

- rail: its profile origin lies at |y| = gauge/2 - u_g, where u_g < 0 is the profile u of
  the gauge point, the first point at ``gauge_height`` below the top of the head met when
  going from the top of the head towards the gauge side (on a grooved rail: the running
  head's gauge face, never the guard lip);
- wheel: its profile origin (the nominal radius r0, centre of the wheel's reference plane
  on the axle) lies at |y| = back_to_back/2 - flange_back (flange_back < 0 is the profile
  y of the wheel's back face), or at |y| = ``wheel_offset`` if that is given, and at height
  z = r0 in the nominal position.

Left and right are mirror images: for the right wheel the rail-local coordinates are
u = -(y - y_rail), roll and yaw change sign, x is unchanged.  Both sides therefore share
one table.  Slots, angles and curvatures are defined in :mod:`trambogie.contact.geometry`.
"""

from __future__ import annotations

import hashlib
import math
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numba
import numpy as np
from scipy.optimize import brentq

from trambogie.cache import cache_dir
from trambogie.contact import geometry
from trambogie.contact import table as table_module
from trambogie.contact.geometry import (
    K_SLOTS,
    NQ,
    Q_GAP,
    Q_RADIUS,
    Q_YWHEEL,
    SLOT_NAMES,
    WheelRailPair,
    local_minima,
    slot_contacts,
)
from trambogie.contact.profiles import Profile
from trambogie.contact.table import ContactTable, Grid, _lookup
from trambogie.params import ParameterError

# Columns of WheelContacts.data
(C_ACTIVE, C_PEN, C_PX, C_PY, C_PZ, C_NX, C_NY, C_NZ, C_ANGLE, C_RADIUS, C_A, C_B,
 C_YWHEEL, C_YRAIL, C_GAP, C_ZWHEEL, C_ZRAIL, C_INTERIOR) = range(18)
NC = 18


class WheelContacts:
    """Contacts of one wheel in K = 3 slots (0 tread, 1 flange, 2 flange back).

    All arrays are views of ``data`` (K, 18); vectors are in the track frame.

    Attributes
    ----------
    active : (K,) bool, the slot overlaps (gap < 0).
    penetration : (K,) overlap along the contact normal [m], > 0 when active, else 0.
    position : (K, 3) contact point on the rail [m], track frame, relative to the track
        origin at the wheel centre's x (x = the yaw-induced lead or lag; on a curve the
        track frame is the tangent frame there and y includes the rail's offset κ x²/2).
    normal : (K, 3) unit normal, rail -> wheel, track frame.
    contact_angle : (K,) [rad], positive on a flange (normal pointing to the track centre).
    rolling_radius : (K,) [m].
    A, B : (K,) Hertz relative curvatures, longitudinal and lateral [1/m].
    y_wheel, z_wheel : (K,) contact point in the wheel profile frame [m].
    y_rail, z_rail : (K,) contact point in the rail profile frame [m].
    gap : (K,) vertical gap [m] (negative: overlap); a slot with no rail below: about 1 m.
    interior : (K,) bool, the slot minimum is a true local minimum (a contact point); False
        when it lies on the slot region's edge (then an overlap there means the wheel is
        far too deep: the neighbouring slot carries the real contact).
    """

    __slots__ = ("data",)

    def __init__(self, data: np.ndarray) -> None:
        self.data = data

    active = property(lambda s: s.data[:, C_ACTIVE] > 0.5)
    penetration = property(lambda s: s.data[:, C_PEN])
    position = property(lambda s: s.data[:, C_PX:C_PZ + 1])
    normal = property(lambda s: s.data[:, C_NX:C_NZ + 1])
    contact_angle = property(lambda s: s.data[:, C_ANGLE])
    rolling_radius = property(lambda s: s.data[:, C_RADIUS])
    A = property(lambda s: s.data[:, C_A])
    B = property(lambda s: s.data[:, C_B])
    y_wheel = property(lambda s: s.data[:, C_YWHEEL])
    z_wheel = property(lambda s: s.data[:, C_ZWHEEL])
    y_rail = property(lambda s: s.data[:, C_YRAIL])
    z_rail = property(lambda s: s.data[:, C_ZRAIL])
    gap = property(lambda s: s.data[:, C_GAP])
    interior = property(lambda s: s.data[:, C_INTERIOR] > 0.5)

    def __repr__(self) -> str:
        rows = [f"{SLOT_NAMES[k]}: gap={self.gap[k]:.3e} m angle={self.contact_angle[k]:.4f}"
                for k in range(K_SLOTS)]
        return "WheelContacts(" + "; ".join(rows) + ")"


@numba.njit(cache=True)
def _to_track(slots, dz, side, y_rail, curvature, table_curvature, out, full=True):
    """Rail-local slot contacts (K, NQ) -> track-frame WheelContacts columns (K, NC).

    ``curvature`` κ [1/m] of the track in plan (positive: curving to the left, +y): the
    rail at the contact's x is displaced laterally by κ x²/2 (the contact point moves with
    it, the normal turns with the rail's heading κ x).  The slots were computed for
    ``table_curvature`` κ_t; the difference enters the gap to first order, by the envelope
    theorem: Δgap = tan δ side (κ - κ_t) x²/2 (side κ is the curvature in the rail-local
    frame), and Hertz A gains the rail's curvature along the track, side (κ - κ_t) sin δ / 2.
    ``full=False`` (a force evaluation): a slot without overlap gets its gap, active and
    penetration columns only.
    """
    for k in range(slots.shape[0]):
        angle = slots[k, 6]
        x = slots[k, 1]
        shift, heading, correction = 0.0, 0.0, 0.0
        if x == x:  # not NaN (a slot with no rail below)
            shift = 0.5 * curvature * x * x
            heading = curvature * x
            if curvature != table_curvature:
                correction = math.tan(angle) * side * 0.5 * (curvature - table_curvature) * x * x
        gap = slots[k, 0] + dz + correction
        out[k, 0] = 1.0 if gap < 0.0 else 0.0
        out[k, 1] = -gap * slots[k, 11] if gap < 0.0 else 0.0  # continuous cos δ column
        out[k, 14] = gap
        if not (full or gap < 0.0):
            continue
        ca, sa = math.cos(angle), math.sin(angle)
        ny = -side * sa
        out[k, 2] = x
        out[k, 3] = y_rail + side * slots[k, 2] + shift
        out[k, 4] = slots[k, 3]
        out[k, 5] = -ny * math.sin(heading)
        out[k, 6] = ny * math.cos(heading)
        out[k, 7] = ca
        out[k, 8] = angle
        out[k, 9] = slots[k, 7]
        out[k, 10] = slots[k, 8] + 0.5 * side * (curvature - table_curvature) * sa
        out[k, 11] = slots[k, 9]
        out[k, 12] = slots[k, 4]
        out[k, 13] = slots[k, 2]
        out[k, 15] = slots[k, 5]
        out[k, 16] = slots[k, 3]
        out[k, 17] = slots[k, 10]


@numba.njit(cache=True, inline="always")
def _lookup_to_track(values, u0, du, nu, r0, dr, nr, y0, dy, ny, u, roll, yaw, jump_tol,
                     dz, side, y_rail, curvature, table_curvature, slots, out, full=True):
    """Table lookup and track-frame conversion in one compiled call; False outside."""
    if not _lookup(values, u0, du, nu, r0, dr, nr, y0, dy, ny, u, roll, yaw, jump_tol, slots):
        return False
    _to_track(slots, dz, side, y_rail, curvature, table_curvature, out, full)
    return True


@numba.njit(cache=True)
def nearest_curvature_nb(curvatures, curvature: float) -> int:
    """Index of the table curvature nearest to ``curvature`` (the first of equals)."""
    best = 0
    for j in range(1, curvatures.shape[0]):
        if abs(curvatures[j] - curvature) < abs(curvatures[best] - curvature):
            best = j
    return best


# Entries of the placement-and-grid vector of a wheel (WheelOnRail.placement) that compiled
# callers hand to table_contacts_nb.
(P_SIDE, P_Y_RAIL, P_RADIUS, P_U_NOMINAL, P_U0, P_DU, P_NU, P_R0, P_DR, P_NR, P_Y0, P_DY,
 P_NY, P_JUMP_TOL) = range(14)
N_PLACEMENT = 14


@numba.njit(cache=True, inline="always")
def table_contacts_nb(stack, index, curvatures, placement, y_c, z_c, roll, yaw, curvature,
                      slots, out, full=True):
    """:meth:`WheelOnRail.evaluate` compiled: the contacts (K, NC) of a wheel in the track
    frame from the table of the nearest curvature; False (``out`` untouched) outside it.

    ``stack`` (T, n_u, n_roll, n_yaw, K, NQ) holds tables of one grid; the wheel's tables are
    ``stack[index[j]]`` for the track curvatures ``curvatures[j]`` [1/m] (track sign);
    ``placement`` is :attr:`WheelOnRail.placement`.  Pose (y_c, z_c, roll, yaw) and
    ``curvature`` as in :meth:`WheelOnRail.evaluate`; ``full=False``: the rows of slots
    without overlap hold their gap, active and penetration columns only (a force
    evaluation needs no more).
    """
    j = nearest_curvature_nb(curvatures, curvature)
    g = placement
    side = g[P_SIDE]
    y_rail = g[P_Y_RAIL]
    return _lookup_to_track(
        stack[index[j]], g[P_U0], g[P_DU], int(g[P_NU]), g[P_R0], g[P_DR], int(g[P_NR]),
        g[P_Y0], g[P_DY], int(g[P_NY]), side * (y_c - y_rail) - g[P_U_NOMINAL], side * roll,
        side * yaw, g[P_JUMP_TOL], z_c - g[P_RADIUS], side, y_rail, curvature, curvatures[j],
        slots, out, full)


GAUGE_HEIGHT = 0.014  # m below the top of the rail: the gauge measuring point (EN 13848-1)


def gauge_point(rail: Profile, gauge_height: float = GAUGE_HEIGHT, step: float = 1e-5) -> float:
    """Rail profile u [m] of the gauge point, ``gauge_height`` [m] below the top of the head."""
    s = rail.sample(step)
    u, z = s["y"], s["z"]
    top = int(np.argmax(z))
    level = z[top] - gauge_height
    below = np.nonzero(z[: top + 1][::-1] <= level)[0]
    if below.size == 0:
        raise ParameterError(f"{rail.name}: no gauge point {gauge_height * 1e3:g} mm below the "
                             "top of the rail on its gauge side")
    i = top - int(below[0])  # first sample at or below the level, going to the gauge side
    t = (level - z[i]) / (z[i + 1] - z[i])
    return float(u[i] + t * (u[i + 1] - u[i]))


_TABLE_CACHE: dict[tuple, object] = {}
_ONE = np.zeros(1, dtype=np.int64)


def stack_tables(wheels) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One stack of the distinct tables of several :class:`WheelOnRail` (for a compiled
    caller evaluating them all, :func:`table_contacts_nb`).

    Returns
    -------
    stack : (T, n_u, n_roll, n_yaw, K, NQ), each distinct table once.
    index : (n_wheels, M) int, the stack entries of each wheel's tables (M the largest
        number of tables of a wheel; shorter lists repeat their last entry).
    curvatures : (n_wheels, M) [1/m], the track curvature of each entry.
    """
    tables: list[ContactTable] = []
    rows = []
    for w in wheels:
        if not w.tables:
            raise ParameterError("stack_tables: a wheel without contact tables")
        row = []
        for kappa, tab in w.tables.items():
            ids = [id(t) for t in tables]
            if id(tab) not in ids:
                tables.append(tab)
            row.append(([id(t) for t in tables].index(id(tab)), kappa))
        rows.append(row)
    shapes = {t.values.shape for t in tables}
    grids = {(t.u, t.roll, t.yaw, t.jump_tol) for t in tables}
    if len(shapes) > 1 or len(grids) > 1:
        raise ParameterError("stack_tables: all contact tables must share one grid (TableSpec)")
    m = max(len(r) for r in rows)
    index = np.array([[e[0] for e in r] + [r[-1][0]] * (m - len(r)) for r in rows], np.int64)
    curvatures = np.array([[e[1] for e in r] + [r[-1][1]] * (m - len(r)) for r in rows])
    return np.stack([t.values for t in tables]), index, curvatures


@dataclass(frozen=True)
class TableSpec:
    """Table resolution and ranges (u relative to the nominal position).

    Defaults: ±20 mm lateral at 0.25 mm, roll ±5 mrad at 2.5 mrad, yaw ±50 mrad at 5 mrad
    (161 x 5 x 21 nodes, about 10 s to build, then cached on disk).  Measured
    on the tram pair where the flange just touches: flange gap within 1.6 µm and contact
    lead x within 0.07 mm of the direct search; the same with a 10 (20) mrad yaw step: 19
    (120) µm, and about 0.5 µm in the tread gap from the roll step (tests and report).
    """

    u_range: tuple[float, float] = (-0.020, 0.020)
    u_step: float = 2.5e-4
    roll_range: tuple[float, float] = (-0.005, 0.005)
    roll_step: float = 2.5e-3
    yaw_range: tuple[float, float] = (-0.05, 0.05)
    yaw_step: float = 5e-3
    jump_tol: float = 2e-3

    def grids(self) -> tuple[Grid, Grid, Grid]:
        return (Grid.span(*self.u_range, self.u_step, "lateral"),
                Grid.span(*self.roll_range, self.roll_step, "roll"),
                Grid.span(*self.yaw_range, self.yaw_step, "yaw"))


class WheelOnRail:
    """One (independently rotating) wheel on its rail.

    Frames: track cross-section frame at the wheel's longitudinal position: x along the
    track, y left, z up, origin on the track centre line at top-of-rail height.

    Parameters
    ----------
    wheel, rail : profiles (profile frame, :mod:`trambogie.contact.profiles`).
    side : "left" or "right".
    nominal_radius : r0 at the wheel profile origin [m].
    gauge : track gauge [m], measured ``gauge_height`` below the top of the rails.
    back_to_back : distance between the wheels' back faces [m]; or give ``wheel_offset``.
    wheel_offset : |y| of the wheel profile origin in the nominal position [m].
    gauge_height : [m], default 14 mm.
    table : a :class:`TableSpec` (resolution and ranges) or False for direct computation
        only.  Tables are cached per profile pair and spec (left and right share one), in
        memory and on disk (:func:`table_cache_dir`); building the default table takes
        about 10 s on one core.
    sample_step : profile sampling step of the direct computation [m].
    flange_angle : slope angle [rad] ending the flange slot (see geometry).
    table_curvatures : track curvatures in plan [1/m] (positive: curving left) to build
        tables for, e.g. (0.0, 1/25) for straight track and a 25 m curve; ``evaluate``
        uses the nearest one.  ``table`` is the one for 0 (or the first).
    """

    def __init__(self, wheel: Profile, rail: Profile, side: str, nominal_radius: float,
                 gauge: float, back_to_back: float | None = None,
                 wheel_offset: float | None = None, gauge_height: float = GAUGE_HEIGHT,
                 table: TableSpec | bool = True, sample_step: float = 5e-5,
                 flange_angle: float = 0.8,
                 table_curvatures: tuple[float, ...] = (0.0,)) -> None:
        if side not in ("left", "right"):
            raise ParameterError(f"side must be 'left' or 'right', got {side!r}")
        if not gauge > 0.0:
            raise ParameterError(f"gauge must be > 0, got {gauge}")
        if (back_to_back is None) == (wheel_offset is None):
            raise ParameterError("give exactly one of back_to_back and wheel_offset")
        if wheel_offset is None:
            if not back_to_back > 0.0:
                raise ParameterError(f"back_to_back must be > 0, got {back_to_back}")
            wheel_offset = 0.5 * back_to_back - float(wheel.flange_back)
        self.side = side
        self.sign = 1.0 if side == "left" else -1.0
        self.nominal_radius = float(nominal_radius)
        self.pair = _pair(wheel, rail, float(nominal_radius), sample_step, flange_angle)
        self.rail_offset = 0.5 * gauge - gauge_point(rail, gauge_height)
        self.wheel_offset = float(wheel_offset)
        self.u_nominal = self.wheel_offset - self.rail_offset
        self.y_rail = self.sign * self.rail_offset
        self.tables: dict[float, ContactTable] = {}
        if table is not False:
            spec = TableSpec() if table is True else table
            if not table_curvatures:
                raise ParameterError("table_curvatures: give at least one curvature")
            for kappa in table_curvatures:
                self.tables[float(kappa)] = _table(self.pair, self.u_nominal, spec,
                                                   self.sign * float(kappa))
        self.table = self.tables.get(0.0, next(iter(self.tables.values()), None))
        self._slots = np.empty((K_SLOTS, NQ))
        self.table_curvatures = np.array(list(self.tables), dtype=float)
        self.placement = self._placement()

    def _placement(self) -> np.ndarray:
        """The vector ``P_*`` of :func:`table_contacts_nb` (grid of this wheel's tables)."""
        g = np.zeros(N_PLACEMENT)
        g[P_SIDE], g[P_Y_RAIL], g[P_RADIUS] = self.sign, self.y_rail, self.nominal_radius
        g[P_U_NOMINAL] = self.u_nominal
        if self.table is not None:
            tab = self.table
            for base, grid in ((P_U0, tab.u), (P_R0, tab.roll), (P_Y0, tab.yaw)):
                g[base], g[base + 1], g[base + 2] = grid.start, grid.step, grid.count
            g[P_JUMP_TOL] = tab.jump_tol
        return g

    @property
    def nominal_centre(self) -> tuple[float, float]:
        """(y_c, z_c) of the wheel centre in the nominal (centred) position [m]."""
        return self.sign * self.wheel_offset, self.nominal_radius

    def _local(self, y_c: float, roll: float, yaw: float) -> tuple[float, float, float]:
        s = self.sign
        return s * (y_c - self.y_rail), s * roll, s * yaw

    def evaluate(self, y_c: float, z_c: float, roll: float, yaw: float,
                 curvature: float = 0.0) -> WheelContacts:
        """Contacts at wheel centre (y_c, z_c) [m], roll and yaw [rad] of the wheel axis.

        (y_c, z_c) is the centre of the wheel's profile reference plane on the axle in the
        track frame, roll the rotation about the track x axis, yaw about z; ``curvature``
        [1/m] is the track's curvature in plan at the wheel (positive curving to the left).
        Uses the table built for the nearest of ``table_curvatures`` (exact there) and the
        first-order correction of ``_to_track`` for the difference (on R = 25 m the curve
        moves a flange gap 40 mm ahead of the axle by about 0.09 mm, and the first-order
        term alone leaves 4 % of that); outside the table the direct computation.  Returns
        fixed-size arrays over the three slots, see :class:`WheelContacts`.
        """
        out = np.empty((K_SLOTS, NC))
        if self.tables:
            j = nearest_curvature_nb(self.table_curvatures, float(curvature))
            kt = float(self.table_curvatures[j])
            # the one table as a stack of one (a view, no copy)
            if table_contacts_nb(self.tables[kt].values[None], _ONE, self.table_curvatures[j:j + 1],
                                 self.placement, float(y_c), float(z_c), float(roll),
                                 float(yaw), float(curvature), self._slots, out):
                return WheelContacts(out)
        return self.evaluate_direct(y_c, z_c, roll, yaw, curvature)

    def evaluate_direct(self, y_c: float, z_c: float, roll: float, yaw: float,
                        curvature: float = 0.0) -> WheelContacts:
        """As :meth:`evaluate`, always by the direct computation (no table; the curvature
        enters the contact search exactly)."""
        u, phi, psi = self._local(y_c, roll, yaw)
        kappa = float(curvature)
        slots = slot_contacts(self.pair, u, self.nominal_radius, phi, psi, self.sign * kappa)
        out = np.empty((K_SLOTS, NC))
        _to_track(slots, z_c - self.nominal_radius, self.sign, self.y_rail, kappa, kappa, out)
        return WheelContacts(out)

    def min_gap(self, y_c: float, z_c: float, roll: float, yaw: float) -> float:
        """Smallest vertical gap over the slots [m] (direct computation)."""
        u, phi, psi = self._local(y_c, roll, yaw)
        slots = slot_contacts(self.pair, u, self.nominal_radius, phi, psi)
        return float(np.nanmin(slots[:, Q_GAP])) + z_c - self.nominal_radius

    def all_contacts(self, y_c: float, z_c: float, roll: float, yaw: float,
                     max_gap: float) -> list[dict[str, float]]:
        """Every local gap minimum with gap <= max_gap [m], as dicts (profile coordinates).

        Keys: slot, gap, x, y_rail, z_rail, y_wheel, z_wheel, contact_angle, rolling_radius,
        A, B (units as in :class:`WheelContacts`).
        """
        u, phi, psi = self._local(y_c, roll, yaw)
        dz = z_c - self.nominal_radius
        tip, throat = self.pair.slot_bounds
        out = []
        for c in local_minima(self.pair, u, self.nominal_radius, phi, psi, max_gap - dz):
            yw = float(c[Q_YWHEEL])
            slot = 2 if yw < tip else (1 if yw < throat else 0)
            out.append({"slot": SLOT_NAMES[slot], "gap": float(c[Q_GAP]) + dz,
                        "x": float(c[1]), "y_rail": float(c[2]), "z_rail": float(c[3]),
                        "y_wheel": yw, "z_wheel": float(c[5]), "contact_angle": float(c[6]),
                        "rolling_radius": float(c[Q_RADIUS]), "A": float(c[8]),
                        "B": float(c[9])})
        return out


def _profile_digest(prof: Profile) -> str:
    h = hashlib.sha256(prof.y.tobytes())
    h.update(prof.z.tobytes())
    h.update(repr((prof.kind, prof.smoothing)).encode())
    return h.hexdigest()


def _pair(wheel: Profile, rail: Profile, r0: float, step: float, angle: float) -> WheelRailPair:
    """One WheelRailPair per profile content and settings (so both sides share a table)."""
    key = ("pair", _profile_digest(wheel), _profile_digest(rail), r0, step, angle)
    pair = _TABLE_CACHE.get(key)
    if pair is None:
        pair = WheelRailPair(wheel, rail, r0, step, angle)
        _TABLE_CACHE[key] = pair
    return pair


def _table(pair: WheelRailPair, u_nominal: float, spec: TableSpec,
           rail_curvature: float = 0.0) -> ContactTable:
    key = ("table", id(pair), round(u_nominal, 12), spec, rail_curvature)
    hit = _TABLE_CACHE.get(key)
    if hit is None or hit[0] is not pair:
        hit = (pair, _disk_cached_table(pair, u_nominal, spec, rail_curvature))
        _TABLE_CACHE[key] = hit  # pairs live in the cache too, so id(pair) is not reused
    return hit[1]


def _table_digest(pair: WheelRailPair, u_nominal: float, spec: TableSpec,
                  rail_curvature: float) -> str:
    """Hash of everything a table depends on, including the geometry code itself."""
    h = hashlib.sha256()
    for prof in (pair.wheel, pair.rail):
        h.update(_profile_digest(prof).encode())
    h.update(repr((pair.nominal_radius, pair.step, pair.flange_angle, round(u_nominal, 12),
                   spec, rail_curvature)).encode())
    for module in (geometry, table_module):
        h.update(Path(module.__file__).read_bytes())
    return h.hexdigest()[:32]


def table_cache_dir() -> Path | None:
    """Directory of cached tables: the ``contact`` folder of :mod:`trambogie.cache`
    ($TRAMBOGIE_CACHE_DIR/contact, default ~/.cache/trambogie/contact); None when
    TRAMBOGIE_CACHE_DIR is set to an empty string (no disk cache)."""
    return cache_dir("contact")


def _disk_cached_table(pair: WheelRailPair, u_nominal: float, spec: TableSpec,
                       rail_curvature: float) -> ContactTable:
    grids = spec.grids()
    folder = table_cache_dir()
    digest = _table_digest(pair, u_nominal, spec, rail_curvature)
    path = None if folder is None else folder / f"table-{digest}.npy"
    if path is not None and path.is_file():
        try:
            values = np.load(path)
            if values.shape == (grids[0].count, grids[1].count, grids[2].count, K_SLOTS, NQ):
                return ContactTable(pair, u_nominal, *grids, values, spec.jump_tol,
                                    rail_curvature)
        except (OSError, ValueError):
            pass  # unreadable cache entry: rebuild it
    table = ContactTable.build(pair, u_nominal, *grids, jump_tol=spec.jump_tol,
                               rail_curvature=rail_curvature)
    if path is not None:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".npy")
            with os.fdopen(fd, "wb") as fh:
                np.save(fh, table.values)
            os.replace(tmp, path)  # atomic: concurrent processes never read a partial file
        except OSError:
            pass  # a read-only home is no reason to fail
    return table


class Wheelset:
    """A rigid wheelset: two wheels on one axle, resting on both rails (direct computation).

    Parameters as for :class:`WheelOnRail` (without side and table).  The wheelset centre
    is at (shift, z) with roll φ and yaw ψ: the wheel centres at (shift ± d cos φ cos ψ,
    z ± d sin φ), d = the wheel offset (:meth:`centres`).
    """

    def __init__(self, wheel: Profile, rail: Profile, nominal_radius: float, gauge: float,
                 back_to_back: float | None = None, wheel_offset: float | None = None,
                 gauge_height: float = GAUGE_HEIGHT, sample_step: float = 5e-5,
                 flange_angle: float = 0.8) -> None:
        common = dict(nominal_radius=nominal_radius, gauge=gauge, back_to_back=back_to_back,
                      wheel_offset=wheel_offset, gauge_height=gauge_height, table=False,
                      sample_step=sample_step, flange_angle=flange_angle)
        self.left = WheelOnRail(wheel, rail, "left", **common)
        self.right = WheelOnRail(wheel, rail, "right", **common)
        self.offset = self.left.wheel_offset
        self.nominal_radius = float(nominal_radius)

    def centres(self, shift: float, z: float, roll: float,
                yaw: float = 0.0) -> tuple[tuple, tuple]:
        """(y, z) [m] of the left and right wheel centres of the wheelset at (shift, z) with
        roll φ and yaw ψ [rad]: the centre ± d a with the axle direction
        a = (−sin ψ cos φ, cos ψ cos φ, sin φ) of :mod:`trambogie.contact` (Rz(ψ) Rx(φ) e_y),
        i.e. y = shift ± d cos φ cos ψ, z ± d sin φ (the x offsets ∓ d sin ψ cos φ do not
        matter on straight rails)."""
        d = self.offset
        dy = d * math.cos(roll) * math.cos(yaw)
        dz = d * math.sin(roll)
        return (shift + dy, z + dz), (shift - dy, z - dz)

    def rest(self, shift: float, yaw: float = 0.0) -> tuple[float, float]:
        """Height z and roll φ [m, rad] at which the rigid wheelset touches both rails."""
        r0 = self.nominal_radius

        def gaps(phi: float) -> tuple[float, float]:
            (yl, zl), (yr, zr) = self.centres(shift, r0, phi, yaw)
            return (self.left.min_gap(yl, zl, phi, yaw), self.right.min_gap(yr, zr, phi, yaw))

        def diff(phi: float) -> float:
            gl, gr = gaps(phi)
            return gl - gr

        lim = 0.05
        if diff(-lim) * diff(lim) > 0.0:
            raise ParameterError(f"no rest position of the wheelset at shift {shift:g} m "
                                 "(roll beyond 50 mrad); check gauge and back-to-back")
        phi = brentq(diff, -lim, lim, xtol=1e-12)
        return r0 - gaps(phi)[0], phi

    def contacts(self, shift: float, yaw: float = 0.0,
                 max_gap: float = 1e-5) -> dict[str, object]:
        """Rest position and every contact point (gap <= max_gap) of both wheels."""
        z, phi = self.rest(shift, yaw)
        (yl, zl), (yr, zr) = self.centres(shift, z, phi, yaw)
        result = {"shift": shift, "z": z, "roll": phi, "yaw": yaw, "contacts": []}
        radii = {}
        for side, wheel, (yc, zc) in (("left", self.left, (yl, zl)),
                                      ("right", self.right, (yr, zr))):
            found = wheel.all_contacts(yc, zc, phi, yaw, max_gap)
            for c in found:
                c["side"] = side
            result["contacts"] += found
            radii[side] = min(found, key=lambda c: c["gap"])["rolling_radius"] if found else math.nan
        result["rolling_radius_difference"] = radii["left"] - radii["right"]
        return result

    def slot_gaps_at_rest(self, shift: float, yaw: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Slot gaps (K,) [m] of the left and right wheel with the wheelset at rest."""
        z, phi = self.rest(shift, yaw)
        (yl, zl), (yr, zr) = self.centres(shift, z, phi, yaw)
        return (self.left.evaluate_direct(yl, zl, phi, yaw).gap.copy(),
                self.right.evaluate_direct(yr, zr, phi, yaw).gap.copy())

    def flange_contact_onset(self, yaw_per_shift: float = 0.0, limit: float = 0.03,
                             tol: float = 1e-7) -> float:
        """Smallest shift to the left [m] at which the left flange touches its rail at rest.

        Found by bisection on "the flange slot's gap at rest is below ``tol`` [m]" between
        0 and ``limit``; ParameterError if the flange never touches within ``limit``.
        """
        def touches(shift: float) -> bool:
            return bool(self.slot_gaps_at_rest(shift, yaw_per_shift * shift)[0][1] <= tol)

        lo, hi = 0.0, limit
        if touches(lo) or not touches(hi):
            raise ParameterError(f"no flange contact onset between 0 and {limit} m")
        while hi - lo > 1e-7:
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if touches(mid) else (mid, hi)
        return hi
