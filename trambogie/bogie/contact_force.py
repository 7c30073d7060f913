"""Wheel-rail contact forces on a rim, evaluated inside Exudyn's Newton iteration.

The four rims' contact forces are one Exudyn ``ObjectGenericODE2`` over the rim nodes
(:class:`RimContacts`): its force user function returns the generalized contact forces of
all four wheels from one compiled call (:mod:`.contact_kernel`), its Jacobian user function
their derivatives by central differences in compiled code.  The contact is evaluated at
every Newton iteration at the iterate (implicit: a lagged pre-step load acts as a negative
damping of about -k h, see the notes), and no Python runs per wheel.  The rim nodes use the
wheel frame of :mod:`.bodies` (spin = third Tait-Bryan angle), so the axle direction and
the force mapping do not depend on the spin angle.

The contact geometry is the contact library's (:class:`trambogie.contact.wheel.WheelOnRail`,
checked against a 3-D brute force with the track's curvature): one wheel/rail pair per
side, its rail placed by the library's gauge point, its tables built (and cached on disk,
:mod:`trambogie.cache`) for each curvature of the track in plan.  Per wheel and time:

1. the rail frame at the rim centre (:func:`trambogie.track.rail_frame_nb`): the plan
   projection onto the centre line gives s, the lateral offset, the heading and the
   curvature κ(s); cant and gradient rotate the frame, the irregularities shift and turn
   each rail (:mod:`trambogie.track`);
2. the wheel pose in that frame (centre y_c, z_c, roll, yaw of the axle) and the slot
   contacts (tread, flange, flange back) of :meth:`WheelOnRail.evaluate`: the table of the
   nearest track curvature (exact at its nodes; the library's first-order correction for
   the rest of the curvature), outside the tables :meth:`WheelOnRail.evaluate_direct`;
3. normal force per slot: Hertz, N = K_H(A, B) δ^(3/2) with the normal approach
   δ = -gap cos(contact angle) (:mod:`trambogie.contact.hertz`, tabulated over B/A by
   :class:`trambogie.contact.hertz.HertzTable`), plus viscous damping c_n δ̇, clipped at
   N >= 0;
4. creepages from the velocity of the rim's material point at the contact point
   v_P = v + ω × (P - C) (the rail is at rest) in the contact frame of
   :mod:`trambogie.contact.tangential` (x rolling direction = the rail's tangent at the
   contact made normal to n, z = n from rail into wheel, y = z × x), divided by the
   rolling speed V = the rim centre's speed along the track (at least
   ``MIN_ROLLING_SPEED``): ξ = v_P·x / V, η = v_P·y / V, φ = ω·n / V;
5. creep forces Fx, Fy, Mz by Polach or FASTSIM with the falling friction μ0, A, B
   (:func:`trambogie.contact.tangential.creep_forces_nb`); force on the rim
   N n + Fx x + Fy y at P, and the spin moment Mz n.

Steps 1-5 run in the compiled kernel :func:`.contact_kernel.wheel_force` (plain floats,
numba); :class:`WheelContact` is its per-wheel Python face (samples, tests, the direct
geometry outside the tables).

Rail and wheel placement (:mod:`trambogie.contact.wheel`): the rail profile origin (top of
the head) at |y| = gauge/2 - u_g, u_g (< 0) the rail profile's gauge point
:data:`~trambogie.contact.wheel.GAUGE_HEIGHT` below the top (EN 13848-1); the wheel profile
origin in the plane of the rim centre
(``wheel_spacing`` / 2 from the axle centre).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from trambogie.bogie import contact_kernel as kernel
from trambogie.bogie.contact_kernel import (  # noqa: F401 - re-exported: sample columns
    D_ACTIVE,
    D_ANGLE,
    D_ETA,
    D_FTX,
    D_FTZ,
    D_FX,
    D_MZ,
    D_N,
    D_NX,
    D_NZ,
    D_PHI,
    D_PX,
    D_PZ,
    D_SEMI_A,
    D_SEMI_B,
    D_URAIL,
    D_VLAT,
    D_XI,
    MIN_CURVATURE,
    MIN_ROLLING_SPEED,
    N_DETAIL,
    N_POSE,
    RIM_COORDINATES,
)
from trambogie.bogie.params import BogieParams, ContactSettings
from trambogie.contact import tangential
from trambogie.contact.geometry import K_SLOTS, NQ
from trambogie.contact.hertz import HertzTable, hertz_table  # noqa: F401 - re-exported
from trambogie.contact.profiles import Profile, grooved_rail, tram_wheel
from trambogie.contact.wheel import GAUGE_HEIGHT, NC, TableSpec, WheelOnRail, stack_tables

CONTACT_SLOTS = K_SLOTS
# Contact table grid of the bogie (lo, hi, step), the wheel centre's u_c relative to the
# rail profile origin (rail-local, absolute: the nodes do not move with the profiles'
# nominal offset).  The roll step matters most: linear interpolation of the tread gap
# across a roll cell errs by ~ h² (2.9 um at 6 mrad, 0.08 um at 1 mrad, against a static
# Hertz approach of ~90 um); at 6 mrad the kinks at the nodes excited a spurious 110 Hz
# vertical stick-slip chatter that the direct geometry does not show.
TABLE_U = (-0.014, 0.014, 2e-4)  # m
TABLE_ROLL = (-0.006, 0.006, 0.001)  # rad
# Yaw: 5 mrad.  With 20 mrad (cubic in yaw) the 4x-stiffer-axle variant of the curve entry
# showed a sustained 47 Hz "self-excited" oscillation at h = 1e-4 s and 2.5e-5 s (not at
# 5e-5 s): the trailing inner wheel chattering between tread and flange contact (tread
# active 77-87 % of the time, flange normal force std 40-60 kN); with 5 mrad it runs in
# steady two-point contact at every step tried and the variant decays (-3 1/s at 50 Hz).
TABLE_YAW = (-0.06, 0.06, 0.005)  # rad
TABLE_JUMP_TOL = 2e-3  # m; contact-point spread on the wheel beyond which a cell is a "jump"
METHOD_CODES = {"polach": tangential.METHOD_POLACH, "fastsim": tangential.METHOD_FASTSIM}


def table_spec(u_nominal: float) -> TableSpec:
    """The bogie's :class:`~trambogie.contact.wheel.TableSpec` for a wheel whose centred
    position lies ``u_nominal`` [m] field-side of its rail origin (the TABLE_* grid)."""
    lo, hi, step = TABLE_U
    return TableSpec(u_range=(lo - u_nominal, hi - u_nominal), u_step=step,
                     roll_range=TABLE_ROLL[:2], roll_step=TABLE_ROLL[2],
                     yaw_range=TABLE_YAW[:2], yaw_step=TABLE_YAW[2], jump_tol=TABLE_JUMP_TOL)


def table_curvatures(track) -> tuple[float, ...]:
    """Track curvatures in plan [1/m] to build contact tables for: the straight's and the
    circular curve's (the clothoid and the irregularities' curvature lie between or near
    them and take the library's first-order correction from the nearer one)."""
    return (0.0, track.sign / track.radius)


@lru_cache(maxsize=1)
def default_profiles() -> tuple[Profile, Profile]:
    """The built-in generic tram wheel and grooved rail of :mod:`trambogie.contact.profiles`."""
    return tram_wheel(), grooved_rail()


@dataclass
class WheelSample:
    """Contact state of one wheel (slots 0 tread, 1 flange, 2 flange back), SI units.

    Arrays as in docs/results-format.md without the time axis; ``lateral_slip_velocity``
    is the track-lateral velocity [m/s] of the rim's material point at the tread contact
    (= η V; the minimal model's ẏ_R - V_c).
    """

    active: np.ndarray
    normal_force: np.ndarray
    creepage: np.ndarray
    creep_force: np.ndarray
    position: np.ndarray
    normal: np.ndarray
    lateral_position_rail: np.ndarray
    lateral_slip_velocity: float
    force: np.ndarray   # total force on the rim (global) [N]
    moment: np.ndarray  # total moment on the rim about its centre (global) [N m]

    def as_dict(self) -> dict[str, np.ndarray]:
        return {k: getattr(self, k) for k in ("active", "normal_force", "creepage",
                                              "creep_force", "position", "normal",
                                              "lateral_position_rail")}


class WheelContact:
    """Contact of one wheel with its rail (see the module docstring).

    Parameters
    ----------
    name : wheel name.  side : "left" or "right" (which rail).
    track : :class:`trambogie.track.Track`.  params : bogie parameters.
    settings : contact settings.  profiles : (wheel, rail) of this side or None for the
    built-in pair.
    """

    def __init__(self, name: str, side: str, track, params: BogieParams,
                 settings: ContactSettings, profiles=None) -> None:
        wheel, rail = profiles if profiles is not None else default_profiles()
        self.name, self.side, self.track = name, side, track
        self.sign = 1.0 if side == "left" else -1.0  # global y of the rail's field direction
        self.radius = params.wheel_radius
        placement = dict(nominal_radius=params.wheel_radius, gauge=track.gauge,
                         wheel_offset=0.5 * params.wheel_spacing, gauge_height=GAUGE_HEIGHT)
        centred = WheelOnRail(wheel, rail, side, table=False, **placement)
        self.wheel = WheelOnRail(wheel, rail, side, table=table_spec(centred.u_nominal),
                                 table_curvatures=table_curvatures(track), **placement)
        self.rail_origin = self.wheel.rail_offset
        self.settings = settings
        self.method = METHOD_CODES[settings.method]
        self.G = settings.youngs_modulus / (2.0 * (1.0 + settings.poisson_ratio))
        self.hertz = hertz_table(self.G, settings.poisson_ratio)
        self.parameters = kernel.pack_parameters(settings, self.G, self.method)
        self.detail = np.zeros((K_SLOTS, N_DETAIL))
        self.pose = np.zeros(N_POSE)
        self._rims: RimContacts | None = None  # a one-wheel evaluator, made on first use
        self._frozen_velocity: tuple | None = None
        self._frozen_pose: tuple | None = None

    # Linearisation aids for the damping budget of :mod:`trambogie.bogie.crosscheck` (None
    # in every run): global rim velocities (v, w) used instead of the actual ones removes
    # this contact's damping; a pose (p, axle) its stiffness as well.  ``frozen`` counts the
    # contacts with either set, so that the force evaluation checks one number.
    frozen = 0

    @property
    def frozen_velocity(self) -> tuple | None:
        return self._frozen_velocity

    @frozen_velocity.setter
    def frozen_velocity(self, value: tuple | None) -> None:
        self._set_frozen(value, self._frozen_pose)

    @property
    def frozen_pose(self) -> tuple | None:
        return self._frozen_pose

    @frozen_pose.setter
    def frozen_pose(self, value: tuple | None) -> None:
        self._set_frozen(self._frozen_velocity, value)

    def _set_frozen(self, velocity: tuple | None, pose: tuple | None) -> None:
        was = self._frozen_velocity is not None or self._frozen_pose is not None
        self._frozen_velocity, self._frozen_pose = velocity, pose
        now = velocity is not None or pose is not None
        WheelContact.frozen += int(now) - int(was)

    # ---- evaluation -----------------------------------------------------------------------
    def evaluate(self, p, axle, v, w):
        """Force and moment on the rim (global) for its centre state; details in ``self.detail``.

        Parameters
        ----------
        p : rim centre [m]; axle : unit axle direction pointing to the LEFT [-];
        v : centre velocity [m/s]; w : angular velocity [rad/s]; all global 3-sequences of
        floats.

        Returns
        -------
        (fx, fy, fz, mx, my, mz): force [N] and moment about the rim centre [N m].  The
        per-slot rows (columns ``D_*``) of the last call are in ``self.detail``, the pose in
        its rail frame (``W_*``) in ``self.pose``.
        """
        if self._rims is None:
            self._rims = RimContacts([self], np.zeros((1, RIM_COORDINATES)))
        force = self._rims.evaluate_state(0, tuple(map(float, p)), tuple(map(float, axle)),
                                          tuple(map(float, v)), tuple(map(float, w)),
                                          self.detail, self.pose)
        return tuple(force)

    def direct_contacts(self, pose: np.ndarray) -> np.ndarray:
        """The contact library's direct rows (K, NC) at a pose row (``W_*``) outside the
        tables (:meth:`WheelOnRail.evaluate_direct`, the curvature exact)."""
        k = kernel
        return self.wheel.evaluate_direct(float(pose[k.W_Y]), float(pose[k.W_Z]),
                                          float(pose[k.W_ROLL]), float(pose[k.W_YAW]),
                                          float(pose[k.W_CURVATURE])).data

    def sample(self, p, axle, v, w) -> WheelSample:
        """Per-slot contact quantities at a converged state (global vectors, numpy ok)."""
        f = self.evaluate(p, axle, v, w)
        return wheel_sample(self.detail, f)


def wheel_sample(detail: np.ndarray, force) -> WheelSample:
    """:class:`WheelSample` from the detail rows (K, N_DETAIL) and the 6 force values."""
    active = detail[:, D_ACTIVE] > 0.5
    return WheelSample(
        active=active, normal_force=detail[:, D_N].copy(),
        creepage=detail[:, D_XI:D_PHI + 1].copy(), creep_force=detail[:, D_FX:D_MZ + 1].copy(),
        position=detail[:, D_PX:D_PZ + 1].copy(), normal=detail[:, D_NX:D_NZ + 1].copy(),
        lateral_position_rail=detail[:, D_URAIL].copy(),
        lateral_slip_velocity=float(detail[0, D_VLAT]) if active[0] else 0.0,
        force=np.array(force[:3], dtype=float), moment=np.array(force[3:], dtype=float))


class RimContacts:
    """The contact forces of all rims, a force provider of
    :class:`.compiled_forces.CompiledForces` (one ``ObjectGenericODE2``).

    Parameters
    ----------
    contacts : the :class:`WheelContact` of every rim, in the order of the rim nodes (one
        track, one set of contact settings; the profiles may differ per wheel, their tables
        share one grid).
    reference : (n, 6) reference coordinates of the rims' ``NodeRigidBodyRxyz`` nodes.

    :meth:`force` and :meth:`jacobian` work on the rims' coordinates (6 per rim); a wheel
    outside its contact tables is evaluated by the contact library's direct geometry
    (:meth:`WheelContact.direct_contacts`) and differentiated the same way.  A contact's
    ``frozen_pose`` / ``frozen_velocity`` (the damping budget) are honoured.
    """

    def __init__(self, contacts: list[WheelContact], reference: np.ndarray) -> None:
        first = contacts[0]
        for c in contacts[1:]:
            if c.settings != first.settings or c.track is not first.track:
                raise ValueError("RimContacts: all wheels must share the track and the contact "
                                 "settings")
        self.contacts = list(contacts)
        n = len(contacts)
        self.reference = np.ascontiguousarray(reference, dtype=float).reshape(n, RIM_COORDINATES)
        self.signs = np.array([c.sign for c in contacts])
        self.size = RIM_COORDINATES * n
        self._freeze = np.zeros((n, 2), dtype=np.bool_)
        self._frozen = np.zeros((n, 12))
        self.detail = np.zeros((n, K_SLOTS, N_DETAIL))
        self.poses = np.zeros((n, N_POSE))
        self._jac_detail = np.zeros((n, K_SLOTS, N_DETAIL))
        self._jac_poses = np.zeros((n, N_POSE))
        # the state of the last force evaluation, whose detail rows a sample may reuse
        self._last_q = np.full(self.size, np.nan)
        self._last_qt = np.full(self.size, np.nan)
        self._last_plain = False
        stack, index, curvatures = stack_tables([c.wheel for c in contacts])
        placement = np.array([c.wheel.placement for c in contacts])
        h = first.hertz
        track = first.track
        self._track = (track.segment_table, track.geometry_table, track.irregularity_table)
        self._tables = (stack, index, curvatures, placement)
        self._hertz = (h.lo, h.step, h.a, h.b, h.k)
        self._work = (np.empty((K_SLOTS, NQ)), np.empty((K_SLOTS, NC)), np.zeros((n, 3, 3)),
                      np.zeros((n, 3)))
        self._cp = np.array([c.parameters for c in contacts])
        self._static_args = (self._cp, self._track, self._tables, self._hertz, self._work)

    def _frozen_state(self):
        """(freeze flags, frozen values) from the contacts' linearisation aids."""
        freeze, frozen = self._freeze, self._frozen
        if not WheelContact.frozen:
            freeze[:] = False
            return freeze, frozen
        for i, c in enumerate(self.contacts):
            pose, vel = c.frozen_pose, c.frozen_velocity
            freeze[i, 0], freeze[i, 1] = pose is not None, vel is not None
            if pose is not None:
                frozen[i, 0:3], frozen[i, 3:6] = pose
            if vel is not None:
                frozen[i, 6:9], frozen[i, 9:12] = vel
        return freeze, frozen

    def force(self, q: np.ndarray, q_t: np.ndarray, out: np.ndarray) -> None:
        """Generalized contact forces (6 per rim) at the coordinates q, q_t into ``out``."""
        freeze, frozen = self._frozen_state()
        outside = kernel.rims_force(q, q_t, self.reference, self.signs, freeze, frozen,
                                    *self._static_args, self.detail, self.poses, out)
        if outside:
            for i in _bits(outside, len(self.contacts)):
                out[RIM_COORDINATES * i:RIM_COORDINATES * (i + 1)] = self._direct(
                    i, q, q_t, self.detail[i], self.poses[i])
        self._last_q[:], self._last_qt[:] = q, q_t
        self._last_plain = not WheelContact.frozen

    def details(self, q, q_t) -> tuple[np.ndarray, np.ndarray]:
        """(detail rows (n, K, N_DETAIL), poses (n, N_POSE)) at the rim coordinates q, q_t
        (new arrays): those of the last force evaluation when it was at this state (the
        converged state of a step, so a sample costs no contact evaluation), else from
        :meth:`evaluate`."""
        if (self._last_plain and kernel.same_nb(q, self._last_q)
                and kernel.same_nb(q_t, self._last_qt)):
            return self.detail.copy(), self.poses.copy()
        detail, _, poses = self.evaluate(q, q_t)
        return detail, poses

    def poses_at(self, q, q_t) -> np.ndarray:
        """Poses (n, N_POSE) at the rim coordinates q, q_t: the last force evaluation's
        (not a copy) when it was at this state, else evaluated."""
        if (self._last_plain and kernel.same_nb(q, self._last_q)
                and kernel.same_nb(q_t, self._last_qt)):
            return self.poses
        return self.evaluate(q, q_t)[2]

    def jacobian(self, q: np.ndarray, q_t: np.ndarray, f_ode2: float, f_ode2_t: float,
                 out: np.ndarray) -> None:
        """-f_ODE2 ∂Q/∂q - f_ODE2_t ∂Q/∂q̇ into ``out`` (Exudyn's ObjectGenericODE2 sign)."""
        freeze, frozen = self._frozen_state()
        outside = kernel.rims_jacobian(q, q_t, self.reference, self.signs, freeze, frozen,
                                       *self._static_args, self._jac_detail, self._jac_poses,
                                       f_ode2, f_ode2_t, out)
        if outside:
            for i in _bits(outside, len(self.contacts)):
                self._direct_jacobian(i, q, q_t, f_ode2, f_ode2_t, out)

    def evaluate(self, q, q_t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(detail (n, K, N_DETAIL), forces (n, 6), poses (n, N_POSE)) of every rim at the
        rim coordinates q, q_t (6 per rim): the per-slot rows, the force and moment about
        the rim centre (global) and the pose in the rail frame, new arrays (for samples)."""
        q, q_t = np.asarray(q, dtype=float), np.asarray(q_t, dtype=float)
        n = len(self.contacts)
        detail = np.zeros((n, K_SLOTS, N_DETAIL))
        forces = np.zeros((n, RIM_COORDINATES))
        poses = np.zeros((n, N_POSE))
        outside = kernel.rims_evaluate(q, q_t, self.reference, self.signs, *self._static_args,
                                       detail, poses, forces)
        for i in _bits(outside, n):
            state, _ = kernel.rim_state_nb(self.reference, q, q_t, i)
            forces[i] = self._direct_state(i, state, detail[i], poses[i])
        return detail, forces, poses

    def evaluate_state(self, i: int, p, axle, v, w, detail: np.ndarray,
                       pose: np.ndarray) -> np.ndarray:
        """Force and moment on rim ``i`` (global, about its centre) for a centre state
        (p, axle, v, w as in :meth:`WheelContact.evaluate`); rows into detail and pose."""
        state = np.array([*p, *axle, *v, *w], dtype=float)
        return self._direct_state(i, state, detail, pose, table_first=True)

    # ---- the direct path (outside the contact tables) -----------------------------------
    def _direct_state(self, i: int, state: np.ndarray, detail: np.ndarray, pose: np.ndarray,
                      table_first: bool = False) -> np.ndarray:
        """Force and moment of rim ``i`` at a centre state (12,): the tables if
        ``table_first`` and inside, else the contact library's direct geometry."""
        cp, track, tables, hertz, work = self._static_args
        args = (i, *state, self.signs[i], cp[i], track, tables, hertz, work, detail, pose)
        if table_first:
            *force, inside = kernel.wheel_force(*args)
            if inside:
                return np.array(force)
        else:
            kernel.wheel_pose_nb(i, *state[:6], self.signs[i], track, work[2][i], work[3][i],
                                 pose)
        rows = np.ascontiguousarray(self.contacts[i].direct_contacts(pose))
        force = kernel.forces_from_contacts_nb(
            rows, work[2][i], work[3][i], pose[kernel.W_X], pose[kernel.W_CURVATURE],
            *state[:3], *state[6:], cp[i], hertz, detail, pose)
        return np.array(force)

    def _direct(self, i: int, q, q_t, detail: np.ndarray, pose: np.ndarray) -> np.ndarray:
        contact = self.contacts[i]
        state, G = kernel.rim_state_nb(self.reference, np.asarray(q, float),
                                       np.asarray(q_t, float), i)
        if contact.frozen_pose is not None:
            state[0:3], state[3:6] = contact.frozen_pose
        if contact.frozen_velocity is not None:
            state[6:9], state[9:12] = contact.frozen_velocity
        f = self._direct_state(i, state, detail, pose)
        return np.concatenate([f[:3], G.T @ np.asarray(f[3:])])

    def _direct_jacobian(self, i, q, q_t, f_ode2, f_ode2_t, out) -> None:
        """Block of rim ``i`` in :meth:`jacobian` by the central differences of the kernel."""
        j = RIM_COORDINATES * i
        q, q_t = np.array(q, float), np.array(q_t, float)
        detail, pose = self._jac_detail[i], self._jac_poses[i]
        for vec, factor, eps, columns in ((q, f_ode2, kernel.EPS_POSITION, 5),
                                          (q_t, f_ode2_t, kernel.EPS_VELOCITY, RIM_COORDINATES)):
            if factor == 0.0:
                continue
            for k in range(columns):
                x0 = vec[j + k]
                vec[j + k] = x0 + eps
                plus = self._direct(i, q, q_t, detail, pose)
                vec[j + k] = x0 - eps
                minus = self._direct(i, q, q_t, detail, pose)
                vec[j + k] = x0
                out[j:j + RIM_COORDINATES, j + k] += (-factor * (plus - minus)
                                                      / ((x0 + eps) - (x0 - eps)))


def _bits(mask: int, n: int) -> list[int]:
    return [i for i in range(n) if mask >> i & 1]
