"""Assembly of the detailed Exudyn tram bogie model, its run loop and its guards.

The model (issue 4; the detailed system model the paper reduced its minimal model from):
one non-driven low-floor tram module, reduced as in Zehetbauer, Edelmann & Plöchl (VSD 2023):

- a massless-in-effect *traction body* whose six coordinates are prescribed
  (``CoordinateConstraint`` with ``offsetUserFunction``): it moves at constant ``speed``
  along the track centre line, its x axis on the tangent, z up;
- the rigid car body hangs on the traction body through a bushing that is stiff in x, y and
  yaw, free in z and carries the torsional roll and pitch supports that replace the
  omitted neighbouring modules (the traction body is level, so its frame is the inertial
  frame for roll and pitch);
- the rigid bogie frame under the car body on the secondary suspension (one bushing at the
  bogie centre);
- two axlebridges (:mod:`.axlebridge`, geometrically exact beams), each on two primary
  bushings;
- four independently rotating resilient wheels (:mod:`.wheel`);
- wheel-rail contact at the four rims (:mod:`.contact_force`): one ``ObjectGenericODE2``
  over the rim nodes whose user functions evaluate the compiled contact chain of
  :mod:`.contact_kernel` for all wheels in one call, inside Newton's iteration (no lagged
  loads), with its Jacobian by compiled central differences.

Rigid bodies have Tait-Bryan (``NodeRigidBodyRxyz``) nodes; the wheels' nodes sit in the
wheel frame, so that the spin is their third angle and no Jacobian depends on it
(:mod:`.bodies`).

Frames and names: :mod:`.bodies` (body frames, the wheel frame of every spinning marker),
``docs/results-format.md`` (wheel and body names, sample keys), :mod:`trambogie.track`
(track frame, left/right, inner/outer).  ``leading`` is the axle at +x (running direction).
The model is assembled on the straight at the traction body's arc length
``initial_track_s`` (default: half the wheelbase plus one wheel radius, so the trailing
wheels are on the track).

Angle of attack: ``aoa.<axle>`` = heading of the wheelset's rolling direction (normal to its
axle, in the plane) minus the track heading at the wheelset, counter-clockwise positive.
In a left curve the leading wheelset of a rigid bogie points outwards, aoa < 0, the sign of
Table 1's γ = -0.04 rad.

Solver: Exudyn's implicit generalized-α (or trapezoidal) integrator with modified Newton,
the EigenSparse solver, one thread and adaptive step reduction only where Newton fails
(closing flange contacts), all set by a :class:`~.solver.SolverSettings` (presets
"reference" and "fast"); samples are taken in a post-step function at the first step at
or after each multiple of ``output_period``.

Interface used by :mod:`trambogie.scenario`::

    model = BogieModel(params, track, speed, contact, solver=SolverSettings(...),
                       derailment_lift_threshold=...)
    model.static_equilibrium()
    model.run(t_end, output_period, on_sample, on_progress)   # may raise StopRun
    model.modes("straight" | "curve")                          # see trambogie.bogie.modes
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import exudyn as exu
import exudyn.utilities as eu
import numpy as np

from trambogie.bogie.axlebridge import NODE_ROTATION, Axlebridge, build_axlebridge
from trambogie.bogie.bodies import (
    IDENTITY,
    RXYZ,
    WHEEL_FRAME,
    body_marker,
    node_frame,
    node_marker,
    rigid_body,
)
from trambogie.bogie.axle_kernel import FloatingFrameAxle
from trambogie.bogie.compiled_forces import CompiledForces
from trambogie.bogie.contact_force import (
    CONTACT_SLOTS,
    RimContacts,
    WheelContact,
    WheelSample,
    wheel_sample,
)
from trambogie.bogie.params import GRAVITY, BogieParams, ContactSettings
from trambogie.bogie.sampling import StateSampler
from trambogie.bogie.solver import INTEGRATORS, SolverSettings
from trambogie.bogie.suspension import bushing
from trambogie.bogie.wheel import Wheel, build_wheel
from trambogie.params import ParameterError

AXLES = ("leading", "trailing")
SIDES = ("left", "right")
WHEEL_NAMES = tuple(f"{a}_{s}" for a in AXLES for s in SIDES)
TRACTION_MASS = 100.0  # kg; any value: all six coordinates are prescribed
# x, y, yaw follow the centre line; z, roll, pitch 0 (all six on a canted or graded track)
TRACTION_PATH_COORDINATES = (0, 1, 5)
# The second Tait-Bryan angle of the rim contact connectors and of the axle nodes equals the
# (negative) heading; it must stay clear of pi/2 (R = 25 m: about 32 m of curve).
MAX_HEADING = 1.3  # rad


class StopRun(Exception):
    """Stop a run cleanly; ``status`` as in docs/results-format.md, ``message`` for the user."""

    status = "interrupted"

    def __init__(self, status: str | None = None, message: str = "") -> None:
        if status is not None:
            self.status = status
        self.message = message
        super().__init__(f"{self.status}: {message}")


class SolverDiverged(StopRun):
    status = "diverged"


class Derailed(StopRun):
    status = "derailed"


class NonFinite(StopRun):
    status = "non_finite"


class FlangeClimb(StopRun):
    """A sample guard found Y/Q above the Nadal limit for longer than the criterion allows
    (:mod:`trambogie.safety`); raised by the guard the runner installs."""

    status = "flange_climb"


@dataclass
class _Handles:
    traction_node: int = -1
    carbody: int = -1
    frame: int = -1
    axles: dict[str, Axlebridge] = field(default_factory=dict)
    wheels: dict[str, Wheel] = field(default_factory=dict)
    contacts: dict[str, WheelContact] = field(default_factory=dict)
    rims: RimContacts | None = None
    compiled: CompiledForces | None = None
    rim_object: int = -1  # the compiled forces' ObjectGenericODE2


class BogieModel:
    """The detailed bogie in Exudyn (see the module docstring).

    Parameters
    ----------
    params : bogie parameter set.
    track : :class:`trambogie.track.Track`.
    speed : forward speed of the traction body [m/s] (> 0).
    contact : contact settings (friction law, method).
    step_size, integrator, spectral_radius : shorthand for ``solver`` = the "reference"
        preset of :class:`~.solver.SolverSettings` with this step [s], integrator
        ("generalized_alpha", numerical damping by ``spectral_radius`` ρ∞ in 0..1, or
        "trapezoidal", no numerical damping); ignored when ``solver`` is given.
    derailment_lift_threshold : lift of a rim centre above its static height [m] that stops
        the run as "derailed".
    initial_track_s : arc length of the bogie centre at t = 0 [m] (on the straight).
    profiles : optional (wheel, rail) profiles for the contact geometry, or a dict
        {"left": (wheel, rail), "right": (wheel, rail)} per side (default: the built-in
        tram wheel on the grooved rail of :mod:`trambogie.contact`).
    solver : the solver settings (:class:`~.solver.SolverSettings`).
    sample_guards : callables receiving every sample (the dict of :meth:`sample`) during
        :meth:`run`; they may raise :class:`StopRun` (e.g. :class:`FlangeClimb`).
    """

    def __init__(self, params: BogieParams, track, speed: float, contact: ContactSettings,
                 step_size: float | None = None, integrator: str = "generalized_alpha",
                 spectral_radius: float = 0.8, derailment_lift_threshold: float = 0.01,
                 initial_track_s: float | None = None, profiles=None,
                 solver: SolverSettings | None = None, sample_guards=()) -> None:
        if solver is None:
            if step_size is None:
                raise ParameterError("model: give 'step_size' or 'solver'")
            self._check_inputs(speed, step_size, integrator, spectral_radius,
                               derailment_lift_threshold)
            solver = SolverSettings.preset("reference", step_size=float(step_size),
                                           integrator=integrator,
                                           spectral_radius=float(spectral_radius))
        self._check_inputs(speed, solver.step_size, solver.integrator, solver.spectral_radius,
                           derailment_lift_threshold)
        self.solver = solver
        self.params, self.track, self.speed, self.contact = params, track, speed, contact
        self.step_size, self.integrator = solver.step_size, solver.integrator
        self.spectral_radius = solver.spectral_radius
        self.derailment_lift_threshold = derailment_lift_threshold
        s0 = (0.5 * params.wheelbase + params.wheel_radius if initial_track_s is None
              else initial_track_s)
        if abs(track.curvature(s0 + 0.5 * params.wheelbase)) > 0 or abs(track.heading(s0)) > 0:
            raise ParameterError(f"model: the bogie must start on the initial straight; "
                                 f"initial_track_s = {s0} m is in the curve")
        self.initial_track_s = s0
        self.profiles = profiles
        self.sample_guards = list(sample_guards)
        self.time = 0.0
        self.step = 0
        self.static_rim_height: dict[str, float] = {}
        self.SC = exu.SystemContainer()
        self.mbs = self.SC.AddSystem()
        self.h = _Handles()
        self._spin_locks: list[int] = []
        self._frames: dict[int, np.ndarray] = {}  # node frame in vehicle axes (wheels)
        self._sampler: StateSampler | None = None
        self._rim_height: dict[str, tuple[int, float]] | None = None
        self._build()
        self.mbs.Assemble()
        self._initial_state = self.mbs.systemData.GetSystemState()

    # ---- construction -------------------------------------------------------------------
    @staticmethod
    def _check_inputs(speed, step_size, integrator, rho, lift) -> None:
        if not (isinstance(speed, (int, float)) and 0 < speed < 40):
            raise ParameterError(f"model: parameter 'speed' = {speed!r} m/s must be in (0, 40)")
        if not (isinstance(step_size, (int, float)) and 1e-6 <= step_size <= 1e-2):
            raise ParameterError(f"model: parameter 'step_size' = {step_size!r} s must be in "
                                 "[1e-6, 1e-2]")
        if integrator not in INTEGRATORS:
            raise ParameterError(f"model: parameter 'integrator' = {integrator!r} must be one "
                                 f"of {', '.join(INTEGRATORS)}")
        if not 0 <= rho <= 1:
            raise ParameterError(f"model: parameter 'spectral_radius' = {rho!r} must be in [0, 1]")
        if not lift > 0:
            raise ParameterError(f"model: parameter 'derailment_lift_threshold' = {lift!r} m "
                                 "must be > 0")

    @property
    def body_names(self) -> list[str]:
        names = ["carbody", "frame"] + [f"axle_{a}" for a in AXLES]
        names += [f"hub_{w}" for w in WHEEL_NAMES] + [f"rim_{w}" for w in WHEEL_NAMES]
        return names

    @property
    def wheel_names(self) -> list[str]:
        return list(WHEEL_NAMES)

    def _build(self) -> None:
        p, mbs, v = self.params, self.mbs, self.speed
        s0 = self.initial_track_s
        self.ground = mbs.CreateGround()
        self._build_traction(s0)
        h = self.h
        h.carbody = rigid_body(mbs, p.carbody_mass, tuple(p.carbody_inertia),
                               (s0, 0.0, p.carbody_cg_height), (v, 0.0, 0.0), node_type=RXYZ)
        bushing(mbs, node_marker(mbs, h.traction_node), body_marker(mbs, h.carbody),
                p.traction_stiffness, p.traction_damping, name="traction")
        h.frame = rigid_body(mbs, p.frame_mass, tuple(p.frame_inertia),
                             (s0, 0.0, p.frame_cg_height), (v, 0.0, 0.0), node_type=RXYZ)
        bushing(mbs, body_marker(mbs, h.carbody, (0.0, 0.0, p.secondary_height
                                                  - p.carbody_cg_height)),
                body_marker(mbs, h.frame, (0.0, 0.0, p.secondary_height - p.frame_cg_height)),
                p.secondary_stiffness, p.secondary_damping, name="secondary")
        for axle, sign in zip(AXLES, (1.0, -1.0), strict=True):
            self._build_axle(axle, s0 + sign * 0.5 * p.wheelbase, sign)
        self._build_contacts()

    def _build_contacts(self) -> None:
        """The compiled forces (one ObjectGenericODE2): the four rims' contact and the
        floating-frame axles' elasticity, if any."""
        mbs, h = self.mbs, self.h
        nodes = [h.wheels[name].rim_node for name in h.contacts]
        reference = np.array([mbs.GetNode(n)["referenceCoordinates"] for n in nodes])
        h.rims = RimContacts(list(h.contacts.values()), reference)
        providers = [(h.rims, nodes)]
        elastic = [beam for beam in h.axles.values() if beam.elastic is not None]
        if elastic:
            providers.append((FloatingFrameAxle.combine([b.elastic for b in elastic]),
                              [n for b in elastic for n in b.line]))
        h.compiled = CompiledForces(providers)
        h.rim_object = h.compiled.add_to(mbs, "contact")

    def _build_traction(self, s0: float) -> None:
        """Traction body with all six coordinates prescribed along the centre line.

        The offsets of its x, y and yaw constraints are set to the path at the end of each
        step by the run's pre-step function (Exudyn calls it with the step's end time, again
        after a step reduction), not by offset user functions: those cost three Python calls
        per residual evaluation, the pre-step function three parameter writes per step.
        """
        mbs, p = self.mbs, self.params
        ref = [s0, 0.0, p.carbody_cg_height, 0.0, 0.0, 0.0]
        node = mbs.AddNode(eu.NodeRigidBodyRxyz(referenceCoordinates=ref,
                                                initialVelocities=[self.speed, 0, 0, 0, 0, 0]))
        mbs.AddObject(eu.ObjectRigidBody(nodeNumber=node, mass=TRACTION_MASS,
                                         inertia=[TRACTION_MASS] * 3 + [0.0] * 3))
        ground_node = mbs.AddNode(eu.NodePointGround())
        g_marker = mbs.AddMarker(eu.MarkerNodeCoordinate(nodeNumber=ground_node, coordinate=0))
        self._traction_constraints = []
        path = range(6) if self._canted else TRACTION_PATH_COORDINATES
        for coord in range(6):
            marker = mbs.AddMarker(eu.MarkerNodeCoordinate(nodeNumber=node, coordinate=coord))
            obj = mbs.AddObject(eu.CoordinateConstraint(markerNumbers=[g_marker, marker]))
            if coord in path:
                self._traction_constraints.append(obj)
        self.h.traction_node = node
        self._set_traction(0.0)

    def _set_traction(self, t: float) -> None:
        """Constraint offsets of the traction body: its displacement along the centre line
        at time ``t`` [s] (x and y from the start position, heading); on a canted or graded
        track all six, from the track frame (:meth:`traction_path`)."""
        s = self.initial_track_s + self.speed * t
        for obj, value in zip(self._traction_constraints, self.traction_path(s), strict=True):
            self.mbs.SetObjectParameter(obj, "offset", value)

    @property
    def _canted(self) -> bool:
        return self.track.cant is not None or self.track.gradient is not None

    def traction_path(self, s: float) -> tuple[float, ...]:
        """Offsets of the traction body's prescribed coordinates at arc length ``s`` [m]:
        (x, y, yaw) of the centre line on a plane track; on a canted or graded track the
        six of its pose in the track frame (:meth:`trambogie.track.Track.frame`) at the car
        body's centre-of-gravity height above the (canted) track plane, the rotation as the
        node's Tait-Bryan angles R = Rx(a) Ry(b) Rz(c)."""
        if not self._canted:
            x, y, psi = self.track.pose(s)
            return x - self.initial_track_s, y, psi
        origin, rot = self.track.frame(s)
        h = self.params.carbody_cg_height
        pos = origin + rot[:, 2] * h
        a = float(np.arctan2(-rot[1, 2], rot[2, 2]))
        b = float(np.arcsin(np.clip(rot[0, 2], -1.0, 1.0)))
        c = float(np.arctan2(-rot[0, 1], rot[0, 0]))
        return pos[0] - self.initial_track_s, pos[1], pos[2] - h, a, b, c

    def _build_axle(self, axle: str, x: float, sign: float) -> None:
        """Axlebridge at longitudinal position ``x`` with its primaries and two wheels."""
        p, mbs, v, h = self.params, self.mbs, self.speed, self.h
        beam = build_axlebridge(mbs, p, (x, 0.0, p.wheel_radius), v, mesh=self.solver.axle_mesh,
                                model=self.solver.axle_model)
        h.axles[axle] = beam
        rel_x = sign * 0.5 * p.wheelbase
        for side_sign in (1.0, -1.0):
            node = beam.node_at(side_sign * p.primary_offset)
            y = float(beam.node_y[beam.nodes.index(node)])
            bushing(mbs, body_marker(mbs, h.frame, (rel_x, y, beam.node_z - p.frame_cg_height)),
                    node_marker(mbs, node, NODE_ROTATION.T),
                    p.primary_stiffness, p.primary_damping, name=f"primary_{axle}_{side_sign:+.0f}")
        half = 0.5 * p.wheel_spacing
        for side, end in zip(SIDES, (beam.ends[1], beam.ends[0]), strict=True):
            name = f"{axle}_{side}"
            y = half if side == "left" else -half
            wheel = build_wheel(mbs, p, name, end, (x, y, p.wheel_radius), v,
                                end_rotation=beam.end_rotation)
            h.wheels[name] = wheel
            for node in (wheel.hub_node, wheel.rim_node):
                self._frames[node] = node_frame(mbs, node)
            # statics only: the free spin of the hub is undetermined without creep forces
            self._spin_locks.append(mbs.AddObject(eu.RigidBodySpringDamper(
                name=f"spin_lock_{name}",
                markerNumbers=[node_marker(mbs, end, beam.end_rotation.T @ WHEEL_FRAME),
                               body_marker(mbs, wheel.hub, rotation=WHEEL_FRAME)],
                stiffness=np.diag([0, 0, 0, 0, 0, 1e6]), damping=np.zeros((6, 6)),
                activeConnector=False)))
            pair = (self.profiles.get(side) if isinstance(self.profiles, dict)
                    else self.profiles)
            h.contacts[name] = WheelContact(name, side, self.track, p, self.contact, pair)

    # ---- solver settings ------------------------------------------------------------------
    def _settings(self, t_end: float) -> exu.SimulationSettings:
        """Exudyn settings of :attr:`solver` from the current time to ``t_end``."""
        return self.solver.exudyn(self.time, t_end)

    # ---- state access ---------------------------------------------------------------------
    def node_pose(self, node: int):
        """Position, rotation (the body's vehicle axes -> global for wheel nodes, node axes
        otherwise), velocity and angular velocity (global) of a node."""
        get = self.mbs.GetNodeOutput
        ot = exu.OutputVariableType
        rot = np.asarray(get(node, ot.RotationMatrix)).reshape(3, 3)
        frame = self._frames.get(node)
        if frame is not None:
            rot = rot @ frame.T
        return (np.asarray(get(node, ot.Position)), rot, np.asarray(get(node, ot.Velocity)),
                np.asarray(get(node, ot.AngularVelocity)))

    def body_node(self, body: int) -> int:
        """The node of the rigid body object ``body``."""
        return self.mbs.GetObject(body)["nodeNumber"]

    @property
    def node_frames(self) -> dict[int, np.ndarray]:
        """{node: fixed frame of the node in its body's vehicle axes} (the wheels' nodes)."""
        return self._frames

    @property
    def sampler(self) -> StateSampler:
        """The :class:`~.sampling.StateSampler` of this model (made on first use)."""
        if self._sampler is None:
            self._sampler = StateSampler(self)
        return self._sampler

    def state_vectors(self) -> tuple[np.ndarray, np.ndarray]:
        """Current ODE2 coordinates and velocities (bulk reads)."""
        sd = self.mbs.systemData
        return sd.GetODE2Coordinates(), sd.GetODE2Coordinates_t()

    def wheel_samples(self) -> dict[str, WheelSample]:
        """Contact state of every wheel at the current (converged) state."""
        detail, forces = self.sampler.wheel_details(*self.state_vectors())
        return {name: wheel_sample(detail[i], forces[i])
                for i, name in enumerate(self.h.contacts)}

    def track_s(self, t: float | None = None) -> float:
        """Arc length of the traction body at time ``t`` (default: now) [m]."""
        return self.initial_track_s + self.speed * (self.time if t is None else t)

    def sample(self) -> dict:
        """One instant in the keys of docs/results-format.md (without the N axis)."""
        return self.sampler.sample(*self.state_vectors())

    def angle_of_attack(self, axle: str) -> float:
        """Angle of attack of ``axle`` [rad] (module docstring)."""
        return float(self.sample()[f"aoa.{axle}"])

    def set_spin_locks(self, active: bool) -> None:
        """Lock (statics) or free the wheels' spin about their axles."""
        for obj in self._spin_locks:
            self.mbs.SetObjectParameter(obj, "activeConnector", active)

    # ---- statics, run, linearisation: trambogie.bogie.simulation, .linear_system ----------
    @property
    def simulation(self):
        """The :class:`~.simulation.Simulation` of this model (made on first use)."""
        sim = self.__dict__.get("_simulation")
        if sim is None:
            from trambogie.bogie.simulation import Simulation  # it imports this module
            sim = self.__dict__["_simulation"] = Simulation(self)
        return sim

    def static_equilibrium(self) -> dict[str, float]:
        """Equilibrium on the straight, then travelling at ``speed``
        (:meth:`.simulation.Simulation.static_equilibrium`); the wheel loads [N]."""
        return self.simulation.static_equilibrium()

    def run(self, t_end: float, output_period: float, on_sample: Callable[[dict], None],
            on_progress: Callable[[float], None] | None = None) -> None:
        """Integrate to ``t_end`` [s], sampling every ``output_period`` [s]
        (:meth:`.simulation.Simulation.run`)."""
        self.simulation.run(t_end, output_period, on_sample, on_progress)

    def linearise(self, state=None):
        """M, D, K and the named points' maps about ``state`` (default: the current one),
        :func:`.linear_system.linearise`."""
        from trambogie.bogie.linear_system import linearise
        return linearise(self, state)

    def modes(self, where: str):
        """Eigen-analysis linearised about the current state (see :mod:`.modes`)."""
        from trambogie.bogie.modes import linearised_modes
        return linearised_modes(self, where)


__all__ = ["BogieModel", "StopRun", "SolverDiverged", "Derailed", "NonFinite", "FlangeClimb",
           "WHEEL_NAMES",
           "CONTACT_SLOTS", "GRAVITY", "IDENTITY"]
