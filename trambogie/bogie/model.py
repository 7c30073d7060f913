"""The detailed Exudyn tram model: construction from a vehicle description, its run loop and
its guards.

The model (issue 4; the detailed system model the paper reduced its minimal model from),
assembled from a model file (:mod:`trambogie.vehicle`, docs/model-format.md) by
:mod:`.assembly`; the shipped bogie is one non-driven low-floor tram module, reduced as in
Zehetbauer, Edelmann & Plöchl (VSD 2023):

- a massless-in-effect *traction body* whose six coordinates are prescribed
  (``CoordinateConstraint`` offsets set every step): it moves at constant ``speed``
  along the track centre line, its x axis on the tangent, z up;
- the rigid car body hangs on the traction body through its ``support`` element (for the
  bogie under the car body's centre stiff in x, y and yaw, free in z, with the torsional
  roll and pitch supports that replace the omitted neighbouring modules; the traction
  body is level, so its frame is the inertial frame for roll and pitch);
- per bogie, the rigid frame under the car body on the secondary suspension (one element
  at the bogie centre);
- per axle, the axlebridge (:mod:`.axlebridge`: straight or portal beam) on two primary
  elements, two wheels on bearings at its ends (:mod:`.wheel`: resilient or rigid), the
  wheelset's coupling of the two (none: independently rotating; a solid axle's shaft);
- wheel-rail contact at every rim (:mod:`.contact_force`): one ``ObjectGenericODE2``
  over the rim nodes whose user functions evaluate the compiled contact chain of
  :mod:`.contact_kernel` for all wheels in one call, inside Newton's iteration (no lagged
  loads), with its Jacobian by compiled central differences.

Rigid bodies have Tait-Bryan (``NodeRigidBodyRxyz``) nodes; the wheels' nodes sit in the
wheel frame, so that the spin is their third angle and no Jacobian depends on it
(:mod:`.bodies`).

Frames and names: :mod:`.bodies` (body frames, the wheel frame of every spinning marker),
``docs/results-format.md`` (wheel and body names, sample keys), :mod:`trambogie.track`
(track frame, left/right, inner/outer).  Part names (contract of issue 12): axles
``bogie1.axle1`` ... in running order (:attr:`BogieModel.axle_names`: the first leads),
wheels ``bogie1.axle1.left`` ..., bodies :attr:`BogieModel.body_names`.  The model is
assembled on the straight at the traction body's arc length ``initial_track_s``
(default: the last axle's distance behind the car body's centre plus one wheel radius, so
the last wheels are on the track).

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

import exudyn as exu
import numpy as np

from trambogie.bogie.assembly import Assembly, Handles, body_nodes, build_traction
from trambogie.bogie.bodies import IDENTITY
from trambogie.bogie import names
from trambogie.bogie.contact_force import CONTACT_SLOTS, WheelSample, wheel_sample
from trambogie.bogie.params import GRAVITY, BogieParams, ContactSettings
from trambogie.bogie.sampling import StateSampler
from trambogie.bogie.solver import INTEGRATORS, SolverSettings
from trambogie.params import ParameterError
from trambogie.vehicle.description import Vehicle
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


_Handles = Handles  # the name the modules reading ``model.h`` knew


class BogieModel:
    """The detailed bogie in Exudyn (see the module docstring).

    Parameters
    ----------
    params : the vehicle (:class:`~trambogie.vehicle.description.Vehicle`, from a model
        file: :func:`trambogie.vehicle.load_vehicle`), or a flat bogie parameter set
        (:class:`~.params.BogieParams`: the classic two-axle bogie, translated).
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

    def __init__(self, params: Vehicle | BogieParams, track, speed: float, contact: ContactSettings,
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
        if isinstance(params, BogieParams):
            from trambogie.vehicle.flat import from_flat
            params = from_flat(params)
        self.vehicle = params
        self.params, self.track, self.speed, self.contact = params, track, speed, contact
        self.step_size, self.integrator = solver.step_size, solver.integrator
        self.spectral_radius = solver.spectral_radius
        self.derailment_lift_threshold = derailment_lift_threshold
        s0 = (params.rear_extent + params.wheel_radius if initial_track_s is None
              else initial_track_s)
        if abs(track.curvature(s0 + params.front_extent)) > 0 or abs(track.heading(s0)) > 0:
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
        self.h = Handles()
        self._spin_locks: list[int] = []
        self._frames: dict[int, np.ndarray] = {}  # node frame in vehicle axes (wheels)
        self._body_nodes: dict[str, int] | None = None
        self._sampler: StateSampler | None = None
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
    def axle_names(self) -> tuple[str, ...]:
        """Axles in running order over the whole vehicle (contract §1: ``bogie1.axle1``, ...)."""
        return self.vehicle.axle_names

    @property
    def wheel_names(self) -> list[str]:
        """Wheels per axle in running order, left then right (``bogie1.axle1.left``, ...)."""
        return list(self.vehicle.wheel_names)

    @property
    def body_names(self) -> list[str]:
        """Bodies with a pose in the samples (``body.<name>.position``), in sample order."""
        return list(self.body_nodes())

    def body_nodes(self) -> dict[str, int]:
        """{body name: Exudyn node} (:func:`~.assembly.body_nodes`)."""
        if self._body_nodes is None:
            self._body_nodes = body_nodes(self)
        return self._body_nodes

    @property
    def roles(self) -> dict[str, str]:
        """Part names of the roles on this track (:func:`.names.resolve_roles`)."""
        return names.resolve_roles(self.axle_names, self.track.inner_side)

    @property
    def inner_leading_wheel(self) -> str:
        """The leading axle's wheel on the curve's inner side (left in a left curve)."""
        return self.roles["inner_leading_wheel"]

    @property
    def outer_leading_wheel(self) -> str:
        return self.roles["outer_leading_wheel"]

    def _build(self) -> None:
        """The system from the vehicle (:class:`~.assembly.Assembly`)."""
        mbs, s0 = self.mbs, self.initial_track_s
        self.ground = mbs.CreateGround()
        self._build_traction(s0)
        assembly = Assembly(mbs, self.vehicle, s0, self.speed, self.solver.axle_mesh,
                            self.solver.axle_model, self.track, self.contact, self.profiles,
                            h=self.h, spin_locks=self._spin_locks, frames=self._frames)
        assembly.carbodies_and_bogies(self.h.traction_node)

    def _build_traction(self, s0: float) -> None:
        """Traction body with all six coordinates prescribed along the centre line.

        The offsets of its x, y and yaw constraints are set to the path at the end of each
        step by the run's pre-step function (Exudyn calls it with the step's end time, again
        after a step reduction), not by offset user functions: those cost three Python calls
        per residual evaluation, the pre-step function three parameter writes per step.
        """
        path = range(6) if self._canted else TRACTION_PATH_COORDINATES
        node, self._traction_constraints = build_traction(
            self.mbs, (s0, 0.0, self.params.carbody_cg_height), self.speed, path)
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
           "CONTACT_SLOTS", "GRAVITY", "IDENTITY"]
