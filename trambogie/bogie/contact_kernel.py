"""Compiled wheel-rail contact chain: one wheel (:func:`wheel_force`) and the four rims of the
bogie as generalized forces with their Jacobian (:func:`rims_force`, :func:`rims_jacobian`).

The physics is that of :mod:`.contact_force` (its module docstring: steps 1-5, sign
conventions, rail placement); this module is the same chain with plain floats and arrays
only, so that Exudyn's Newton iteration costs one compiled call per residual for all four
wheels instead of four Python user functions:

1. the rail frame of the wheel at its arc length (:func:`trambogie.track.rail_frame_nb`:
   track projection, curvature in plan, cant, gradient, irregularities);
2. the wheel pose in that frame and the contacts of the contact library
   (:func:`trambogie.contact.wheel.table_contacts_nb`: the table of the nearest track
   curvature with the first-order correction for the rest; outside the tables the caller
   falls back to :meth:`trambogie.contact.wheel.WheelOnRail.evaluate_direct`);
3-5. Hertz normal force with damping, creepages, Polach/FASTSIM creep forces
   (:func:`forces_from_contacts_nb`).

Per wheel the interface is :func:`wheel_force`: the rim centre ``p`` [m], the unit axle
direction pointing to the left ``axle``, the centre velocity ``v`` [m/s] and the angular
velocity ``w`` [rad/s] (all global) in; the force [N] and the moment about the rim centre
[N m] on the rim (global) out, one detail row per slot (columns ``D_*``) in ``detail`` and
the wheel's pose in its rail frame (columns ``W_*``) in ``pose``.

Rim coordinates (:func:`rims_force`): each rim node is an Exudyn ``NodeRigidBodyRxyz``,
q = (x, y, z, a, b, c) with R = Rx(a) Ry(b) Rz(c) and the node's z axis on the axle (the
wheel frame of :mod:`.bodies`: the spin is the third angle).  Then

    axle = R e_z = (sin b, -sin a cos b, cos a cos b),   ω = G(a, b) (ȧ, ḃ, ċ),
    G = [e_x, Rx(a) e_y, Rx(a) Ry(b) e_z],

and the generalized forces are Q = (F, Gᵀ M) (virtual work M·δφ = M·G δθ).  Nothing here
depends on the spin angle c, so neither does the Jacobian: a Newton Jacobian stays valid
while the wheels turn.  :func:`rims_jacobian` differentiates Q by central differences
in compiled code (Exudyn's ObjectGenericODE2 convention: J = -f_ODE2 ∂Q/∂q - f_ODE2_t ∂Q/∂q̇).

Arguments are grouped in tuples: ``track`` = (segment table, geometry table, irregularity
table) of :class:`trambogie.track.Track`; ``tables`` = (stack, index, curvatures,
placement) of :func:`trambogie.contact.wheel.stack_tables` and the wheels' placements;
``hertz`` = (lo, step, a, b, K) of a :class:`trambogie.contact.hertz.HertzTable`;
``work`` = (slots (K, NQ), contacts (K, NC), R (n, 3, 3), O (n, 3)) buffers.  Contact
settings are one float vector per wheel (:func:`pack_parameters`, indices ``CP_*``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from trambogie.bogie.axle_kernel import tait_bryan_g_nb
from trambogie.contact import tangential
from trambogie.contact.hertz import hertz_table_nb
from trambogie.contact.wheel import (
    C_A,
    C_ANGLE,
    C_B,
    C_NX,
    C_NY,
    C_NZ,
    C_PEN,
    C_PX,
    C_PY,
    C_PZ,
    C_YRAIL,
    table_contacts_nb,
)
from trambogie.track import rail_frame_nb

MIN_ROLLING_SPEED = 0.1  # m/s; creepage denominator floor (standstill, static solution)
MIN_CURVATURE = 1e-3  # 1/m; floor of the Hertz relative curvatures (conformal contact)

# Columns of the per-slot detail rows written by forces_from_contacts_nb: normal force,
# creepages, creep forces (contact frame), contact point and normal (global), contact point
# on the rail profile, lateral slip velocity, active flag, Hertz semi-axes a (rolling
# direction) and b [m], contact angle δ [rad] (rail frame, + on the flange), the contact's
# force on the wheel in the rail frame [N].
(D_N, D_XI, D_ETA, D_PHI, D_FX, D_FY, D_MZ, D_PX, D_PY, D_PZ, D_NX, D_NY, D_NZ, D_URAIL,
 D_VLAT, D_ACTIVE, D_SEMI_A, D_SEMI_B, D_ANGLE, D_FTX, D_FTY, D_FTZ) = range(22)
N_DETAIL = 22

# Columns of a wheel's pose row: arc length s [m] of its rail frame, rim centre (x, y, z)
# and axle roll, yaw [rad] in the rail frame, the rail's curvature in plan [1/m], the
# rolling speed V [m/s], 1 if the pose lay inside the contact tables.
(W_S, W_X, W_Y, W_Z, W_ROLL, W_YAW, W_CURVATURE, W_SPEED, W_INSIDE) = range(9)
N_POSE = 9

# Entries of the packed contact-settings vector of a wheel.
(CP_MU0, CP_A, CP_B, CP_G, CP_NU, CP_KA, CP_KS, CP_GRID, CP_METHOD,
 CP_NORMAL_DAMPING) = range(10)
N_PARAMETERS = 10

# Central-difference steps of the Jacobian: far above round-off (1e-16 of 1e5 N over 1e-8 m
# is 1e-3 N/m against contact stiffnesses of 1e8 N/m) and far below the scales of the
# force laws (Hertz approach ~1e-4 m, contact-table cells 2e-4 m / 1 mrad, creepage
# saturation ~1e-3 of 4 m/s).
EPS_POSITION = 1e-8  # m and rad
EPS_VELOCITY = 1e-6  # m/s and rad/s
RIM_COORDINATES = 6


def pack_parameters(settings, G: float, method: int) -> np.ndarray:
    """The contact-settings vector ``CP_*`` of a wheel."""
    cp = np.zeros(N_PARAMETERS)
    cp[CP_MU0], cp[CP_A], cp[CP_B] = settings.mu0, settings.A, settings.B
    cp[CP_G], cp[CP_NU] = G, settings.poisson_ratio
    cp[CP_KA], cp[CP_KS] = settings.kA, settings.kS
    cp[CP_GRID], cp[CP_METHOD] = settings.fastsim_grid, method
    cp[CP_NORMAL_DAMPING] = settings.normal_damping
    return cp


@njit(cache=True)
def same_nb(a, b) -> bool:
    """a == b elementwise for all entries (NaN never equal)."""
    for i in range(a.shape[0]):
        if a[i] != b[i]:
            return False
    return True


@njit(cache=True, inline="always")
def forces_from_contacts_nb(contacts, R, O, x_local, curvature, px, py, pz, vx, vy, vz,
                            wx, wy, wz, cp, hertz, detail, pose):
    """Steps 3-5 of :mod:`.contact_force` for the K slot contacts of one wheel (compiled).

    ``contacts`` (K, NC): the contact library's rows (:class:`trambogie.contact.wheel.
    WheelContacts` columns) in the rail frame (R, O) at the rim centre's local
    x = ``x_local``; ``curvature``: the rail's curvature in plan [1/m].  Writes one detail
    row per slot into ``detail`` (K, N_DETAIL) and the rolling speed into ``pose``; returns
    the force and moment on the rim about its centre (global).
    """
    fx = fy = fz = mx = my = mz = 0.0
    h_lo, h_step, h_a, h_b, h_k = hertz
    # rolling speed: the rim centre's speed along the track
    V = max(abs(vx * R[0, 0] + vy * R[1, 0] + vz * R[2, 0]), MIN_ROLLING_SPEED)
    pose[W_SPEED] = V
    for k in range(contacts.shape[0]):
        row = detail[k]
        for j in range(row.shape[0]):
            row[j] = 0.0
        approach = contacts[k, C_PEN]
        if not (approach > 0.0):
            continue
        xk = contacts[k, C_PX]
        lx, ly, lz = x_local + xk, contacts[k, C_PY], contacts[k, C_PZ]
        Px = O[0] + R[0, 0] * lx + R[0, 1] * ly + R[0, 2] * lz
        Py = O[1] + R[1, 0] * lx + R[1, 1] * ly + R[1, 2] * lz
        Pz = O[2] + R[2, 0] * lx + R[2, 1] * ly + R[2, 2] * lz
        ln0, ln1, ln2 = contacts[k, C_NX], contacts[k, C_NY], contacts[k, C_NZ]
        nx = R[0, 0] * ln0 + R[0, 1] * ln1 + R[0, 2] * ln2
        ny = R[1, 0] * ln0 + R[1, 1] * ln1 + R[1, 2] * ln2
        nz = R[2, 0] * ln0 + R[2, 1] * ln1 + R[2, 2] * ln2
        rx, ry, rz = Px - px, Py - py, Pz - pz
        vPx = vx + wy * rz - wz * ry
        vPy = vy + wz * rx - wx * rz
        vPz = vz + wx * ry - wy * rx
        Ac = max(contacts[k, C_A], MIN_CURVATURE)
        Bc = max(contacts[k, C_B], MIN_CURVATURE)
        a_unit, b_unit, stiff = hertz_table_nb(h_lo, h_step, h_a, h_b, h_k, Ac, Bc)
        N = stiff * approach * math.sqrt(approach) - cp[CP_NORMAL_DAMPING] * (
            vPx * nx + vPy * ny + vPz * nz)
        if N <= 0.0:
            continue
        # rolling direction: the rail's tangent at the contact (heading κ x in the rail
        # frame) made normal to n; y = n × x
        ch, sh = math.cos(curvature * xk), math.sin(curvature * xk)
        tgx = R[0, 0] * ch + R[0, 1] * sh
        tgy = R[1, 0] * ch + R[1, 1] * sh
        tgz = R[2, 0] * ch + R[2, 1] * sh
        tn = tgx * nx + tgy * ny + tgz * nz
        xcx, xcy, xcz = tgx - tn * nx, tgy - tn * ny, tgz - tn * nz
        xl = math.sqrt(xcx * xcx + xcy * xcy + xcz * xcz)
        xcx, xcy, xcz = xcx / xl, xcy / xl, xcz / xl
        ycx = ny * xcz - nz * xcy
        ycy = nz * xcx - nx * xcz
        ycz = nx * xcy - ny * xcx
        xi = (vPx * xcx + vPy * xcy + vPz * xcz) / V
        eta = (vPx * ycx + vPy * ycy + vPz * ycz) / V
        phi = (wx * nx + wy * ny + wz * nz) / V
        cb = N ** (1.0 / 3.0)
        a, b = a_unit * cb, b_unit * cb
        Fx, Fy, Mz = tangential.creep_forces_nb(
            int(cp[CP_METHOD]), a, b, N, xi, eta, phi, V, cp[CP_MU0], cp[CP_A], cp[CP_B],
            cp[CP_G], cp[CP_NU], cp[CP_KA], cp[CP_KS], int(cp[CP_GRID]))
        Fgx = N * nx + Fx * xcx + Fy * ycx
        Fgy = N * ny + Fx * xcy + Fy * ycy
        Fgz = N * nz + Fx * xcz + Fy * ycz
        fx += Fgx
        fy += Fgy
        fz += Fgz
        mx += ry * Fgz - rz * Fgy + Mz * nx
        my += rz * Fgx - rx * Fgz + Mz * ny
        mz += rx * Fgy - ry * Fgx + Mz * nz
        row[D_N], row[D_XI], row[D_ETA], row[D_PHI] = N, xi, eta, phi
        row[D_FX], row[D_FY], row[D_MZ] = Fx, Fy, Mz
        row[D_PX], row[D_PY], row[D_PZ] = Px, Py, Pz
        row[D_NX], row[D_NY], row[D_NZ] = nx, ny, nz
        row[D_URAIL] = contacts[k, C_YRAIL]
        row[D_VLAT] = vPx * R[0, 1] + vPy * R[1, 1] + vPz * R[2, 1]
        row[D_ACTIVE] = 1.0
        row[D_SEMI_A], row[D_SEMI_B] = a, b
        row[D_ANGLE] = contacts[k, C_ANGLE]
        row[D_FTX] = R[0, 0] * Fgx + R[1, 0] * Fgy + R[2, 0] * Fgz
        row[D_FTY] = R[0, 1] * Fgx + R[1, 1] * Fgy + R[2, 1] * Fgz
        row[D_FTZ] = R[0, 2] * Fgx + R[1, 2] * Fgy + R[2, 2] * Fgz
    return fx, fy, fz, mx, my, mz


@njit(cache=True, inline="always")
def wheel_pose_nb(i, px, py, pz, ax0, ax1, ax2, side, track, R, O, pose):
    """Steps 1-2a: the rail frame (R, O) of wheel ``i`` at its rim centre p and the pose
    (s, centre in the frame, roll, yaw, the rail's curvature) into ``pose`` (``W_*``)."""
    seg, geo, irr = track
    s, kappa, xl, yl, zl = rail_frame_nb(seg, geo, irr, px, py, pz, side, R, O)
    # the axle (pointing to the left) in the rail frame: a = (-sin ψ cos φ, cos ψ cos φ,
    # sin φ) of trambogie.contact
    a0 = R[0, 0] * ax0 + R[1, 0] * ax1 + R[2, 0] * ax2
    a1 = R[0, 1] * ax0 + R[1, 1] * ax1 + R[2, 1] * ax2
    a2 = R[0, 2] * ax0 + R[1, 2] * ax1 + R[2, 2] * ax2
    pose[W_S], pose[W_X], pose[W_Y], pose[W_Z] = s, xl, yl, zl
    pose[W_ROLL] = math.asin(max(-1.0, min(1.0, a2)))
    pose[W_YAW] = math.atan2(-a0, a1)
    pose[W_CURVATURE] = kappa


@njit(cache=True, inline="always")
def wheel_force(i, px, py, pz, ax0, ax1, ax2, vx, vy, vz, wx, wy, wz, side, cp, track, tables,
                hertz, work, detail, pose):
    """Force and moment on rim ``i`` (module docstring); the last value is False (and the
    rest zero, ``detail`` untouched) when the wheel pose lies outside the contact tables."""
    slots, contacts, Rs, Os = work
    R, O = Rs[i], Os[i]
    wheel_pose_nb(i, px, py, pz, ax0, ax1, ax2, side, track, R, O, pose)
    stack, index, curvatures, placement = tables
    inside = table_contacts_nb(stack, index[i], curvatures[i], placement[i], pose[W_Y],
                               pose[W_Z], pose[W_ROLL], pose[W_YAW], pose[W_CURVATURE],
                               slots, contacts, False)
    pose[W_INSIDE] = 1.0 if inside else 0.0
    if not inside:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, False
    fx, fy, fz, mx, my, mz = forces_from_contacts_nb(
        contacts, R, O, pose[W_X], pose[W_CURVATURE], px, py, pz, vx, vy, vz, wx, wy, wz, cp,
        hertz, detail, pose)
    return fx, fy, fz, mx, my, mz, True


@njit(cache=True)
def rim_state_nb(ref, q, qt, i):
    """Rim centre, axle direction, velocity, angular velocity (global) and G of rim ``i``
    (coordinates q[6i:6i+6] of a RigidBodyRxyz node with reference coordinates ref[i])."""
    j = RIM_COORDINATES * i
    a = ref[i, 3] + q[j + 3]
    b = ref[i, 4] + q[j + 4]
    G = tait_bryan_g_nb(math.cos(a), math.sin(a), math.cos(b), math.sin(b))
    state = np.empty(12)
    for k in range(3):
        state[k] = ref[i, k] + q[j + k]
        state[6 + k] = qt[j + k]
        state[9 + k] = G[k, 0] * qt[j + 3] + G[k, 1] * qt[j + 4] + G[k, 2] * qt[j + 5]
    state[3], state[4], state[5] = G[0, 2], G[1, 2], G[2, 2]  # the axle: the rim's z axis
    return state, G


@njit(cache=True, inline="always")
def _rim_generalized(ref, q, qt, i, signs, freeze, frozen, cp, track, tables, hertz, work,
                     detail, pose, out, offset):
    """Q of rim ``i`` into out[offset:offset+6]; False if outside the contact tables."""
    state, G = rim_state_nb(ref, q, qt, i)
    if freeze[i, 0]:  # frozen pose (damping budget of trambogie.bogie.crosscheck)
        state[:6] = frozen[i, :6]
    if freeze[i, 1]:  # frozen velocities
        state[6:] = frozen[i, 6:]
    fx, fy, fz, mx, my, mz, inside = wheel_force(
        i, state[0], state[1], state[2], state[3], state[4], state[5], state[6], state[7],
        state[8], state[9], state[10], state[11], signs[i], cp[i], track, tables, hertz,
        work, detail, pose)
    out[offset], out[offset + 1], out[offset + 2] = fx, fy, fz
    for k in range(3):
        out[offset + 3 + k] = G[0, k] * mx + G[1, k] * my + G[2, k] * mz
    return inside


@njit(cache=True)
def rims_force(q, qt, ref, signs, freeze, frozen, cp, track, tables, hertz, work, detail,
               poses, out):
    """Generalized contact forces of all rims into ``out`` (6 per rim, the order of ``ref``).

    ``freeze`` (n, 2) flags and ``frozen`` (n, 12) values replace a rim's pose (p, axle) and
    velocities (v, w); ``detail`` (n, K, N_DETAIL), ``poses`` (n, N_POSE).  Returns a bit
    mask of the rims outside the contact tables (their entries are zero: the caller
    evaluates them directly).
    """
    outside = 0
    for i in range(ref.shape[0]):
        if not _rim_generalized(ref, q, qt, i, signs, freeze, frozen, cp, track, tables, hertz,
                                work, detail[i], poses[i], out, RIM_COORDINATES * i):
            outside |= 1 << i
    return outside


@njit(cache=True)
def rims_evaluate(q, qt, ref, signs, cp, track, tables, hertz, work, detail, poses, forces):
    """Force and moment about the centre (global) of every rim into ``forces`` (n, 6), the
    detail rows into ``detail`` (n, K, N_DETAIL) and the poses into ``poses``; returns the
    bit mask of the rims outside the contact tables (their force rows are untouched)."""
    outside = 0
    for i in range(ref.shape[0]):
        state, _ = rim_state_nb(ref, q, qt, i)
        fx, fy, fz, mx, my, mz, inside = wheel_force(
            i, state[0], state[1], state[2], state[3], state[4], state[5], state[6], state[7],
            state[8], state[9], state[10], state[11], signs[i], cp[i], track, tables, hertz,
            work, detail[i], poses[i])
        if not inside:
            outside |= 1 << i
            continue
        forces[i, 0], forces[i, 1], forces[i, 2] = fx, fy, fz
        forces[i, 3], forces[i, 4], forces[i, 5] = mx, my, mz
    return outside


@njit(cache=True)
def rims_jacobian(q, qt, ref, signs, freeze, frozen, cp, track, tables, hertz, work, detail,
                  poses, f_ode2, f_ode2_t, out):
    """-f_ODE2 ∂Q/∂q - f_ODE2_t ∂Q/∂q̇ by central differences into ``out`` (n·6, n·6).

    Q of a rim depends on its own coordinates only (block diagonal) and not on its spin
    angle c (module docstring), whose column is zero.  Returns the bit mask of the rims
    outside the contact tables at any of the evaluations (their blocks are zero).
    """
    out[:, :] = 0.0
    qp = q.copy()
    qtp = qt.copy()
    plus = np.empty(RIM_COORDINATES)
    minus = np.empty(RIM_COORDINATES)
    outside = 0
    for i in range(ref.shape[0]):
        j = RIM_COORDINATES * i
        ok = True
        for level in range(2):
            factor = f_ode2 if level == 0 else f_ode2_t
            if factor == 0.0:
                continue
            eps = EPS_POSITION if level == 0 else EPS_VELOCITY
            vec = qp if level == 0 else qtp
            columns = 5 if level == 0 else RIM_COORDINATES  # no dependence on the spin angle
            for k in range(columns):
                x0 = vec[j + k]
                vec[j + k] = x0 + eps
                ok &= _rim_generalized(ref, qp, qtp, i, signs, freeze, frozen, cp, track,
                                       tables, hertz, work, detail[i], poses[i], plus, 0)
                vec[j + k] = x0 - eps
                ok &= _rim_generalized(ref, qp, qtp, i, signs, freeze, frozen, cp, track,
                                       tables, hertz, work, detail[i], poses[i], minus, 0)
                scale = -factor / ((x0 + eps) - (x0 - eps))
                vec[j + k] = x0
                for r in range(RIM_COORDINATES):
                    out[j + r, j + k] += scale * (plus[r] - minus[r])
        if not ok:
            outside |= 1 << i
            out[j:j + RIM_COORDINATES, j:j + RIM_COORDINATES] = 0.0
    return outside
