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

import gc
import re
import time
from collections.abc import Callable

import exudyn as exu
import numpy as np

from trambogie.bogie.assembly import Assembly, Handles, body_nodes, build_traction
from trambogie.bogie.bodies import IDENTITY, rotation_rates
from trambogie.bogie.contact_kernel import D_ACTIVE, D_PZ, W_Z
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

    # ---- solver settings ------------------------------------------------------------------
    def _settings(self, t_end: float) -> exu.SimulationSettings:
        """Exudyn settings of :attr:`solver` from the current time to ``t_end``."""
        return self.solver.exudyn(self.time, t_end)

    # ---- state access ---------------------------------------------------------------------
    def _node_pose(self, node: int):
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

    def _body_node(self, body: int) -> int:
        return self.mbs.GetObject(body)["nodeNumber"]

    @property
    def sampler(self) -> StateSampler:
        """The :class:`~.sampling.StateSampler` of this model (made on first use)."""
        if self._sampler is None:
            self._sampler = StateSampler(self)
        return self._sampler

    def _state(self) -> tuple[np.ndarray, np.ndarray]:
        """Current ODE2 coordinates and velocities (bulk reads)."""
        sd = self.mbs.systemData
        return sd.GetODE2Coordinates(), sd.GetODE2Coordinates_t()

    def wheel_samples(self) -> dict[str, WheelSample]:
        """Contact state of every wheel at the current (converged) state."""
        detail, forces = self.sampler.wheel_details(*self._state())
        return {name: wheel_sample(detail[i], forces[i])
                for i, name in enumerate(self.h.contacts)}

    def track_s(self, t: float | None = None) -> float:
        """Arc length of the traction body at time ``t`` (default: now) [m]."""
        return self.initial_track_s + self.speed * (self.time if t is None else t)

    def sample(self) -> dict:
        """One instant in the keys of docs/results-format.md (without the N axis)."""
        return self.sampler.sample(*self._state())

    def angle_of_attack(self, axle: str) -> float:
        """Angle of attack of ``axle`` [rad] (module docstring)."""
        return float(self.sample()[f"aoa.{axle}"])

    # ---- static equilibrium ---------------------------------------------------------------
    def static_equilibrium(self) -> dict[str, float]:
        """Find the equilibrium on the straight and start from it travelling at ``speed``.

        Solves Exudyn's static problem (velocities zero, so no creep forces) with the
        gravity ramped over load steps, then sets every body's velocity to the forward
        speed and the wheels' spin to v / r0.  Returns the wheel loads [N].
        """
        mbs = self.mbs
        s = self._settings(0.0)
        s.staticSolver.numberOfLoadSteps = 10
        s.staticSolver.newton.relativeTolerance = 1e-10
        s.staticSolver.newton.absoluteTolerance = 1e-4
        s.staticSolver.newton.maxIterations = 50
        s.staticSolver.verboseMode = 0
        sd = mbs.systemData
        for config in (exu.ConfigurationType.Initial, exu.ConfigurationType.Current):
            sd.SetODE2Coordinates_t(np.zeros(sd.ODE2Size()), configuration=config)
        self._set_spin_locks(True)
        try:
            mbs.SolveStatic(s)
        except (exu.ExudynError, RuntimeError) as exc:
            if _USER_FUNCTION_INTERRUPT.search(str(exc)):  # Ctrl-C inside a user function
                raise KeyboardInterrupt from None
            if not isinstance(exc, RuntimeError):
                raise
            raise SolverDiverged(message="static equilibrium did not converge: "
                                 f"{_first_line(exc)}") from None
        finally:
            self._set_spin_locks(False)
        q = mbs.systemData.GetODE2Coordinates()
        mbs.systemData.SetODE2Coordinates(q, configuration=exu.ConfigurationType.Initial)
        radii = self._rolling_radii(q)
        qt = self._travelling_velocities(radii)
        mbs.systemData.SetODE2Coordinates_t(qt, configuration=exu.ConfigurationType.Initial)
        mbs.systemData.SetODE2Coordinates_tt(np.zeros_like(qt),
                                             configuration=exu.ConfigurationType.Initial)
        mbs.systemData.SetODE2Coordinates(q, configuration=exu.ConfigurationType.Current)
        mbs.systemData.SetODE2Coordinates_t(qt, configuration=exu.ConfigurationType.Current)
        self.time, self.step = 0.0, 0
        loads = {}
        heights = self._rim_heights(*self._state())
        for i, (name, smp) in enumerate(self.wheel_samples().items()):
            loads[name] = float(np.sum(smp.normal_force * smp.normal[:, 2]))
            self.static_rim_height[name] = float(heights[i])
        return loads

    def _rim_heights(self, q: np.ndarray, qt: np.ndarray) -> np.ndarray:
        """(n,) height [m] of each rim centre above its rail frame's origin plane (the top
        of the rails; global z on a plane track), from the contact's poses."""
        g = self.sampler._rim_gather
        return self.h.rims.poses_at(q[g], qt[g])[:, W_Z]

    def _set_spin_locks(self, active: bool) -> None:
        for obj in self._spin_locks:
            self.mbs.SetObjectParameter(obj, "activeConnector", active)

    def _rolling_radii(self, q: np.ndarray) -> dict[str, float]:
        """Height [m] of each rim centre above its tread contact point (static state ``q``,
        at rest), from one evaluation of all rims' contacts."""
        g = self.sampler._rim_gather
        detail, _ = self.h.rims.details(q[g], np.zeros(g.size))
        radii = {}
        for i, name in enumerate(self.h.contacts):
            z = self._node_pose(self.h.wheels[name].rim_node)[0][2]
            radii[name] = (float(z - detail[i, 0, D_PZ]) if detail[i, 0, D_ACTIVE] > 0.5
                           else self.params.wheel_radius)
        return radii

    def _travelling_velocities(self, radii: dict[str, float]) -> np.ndarray:
        """ODE2 velocities of rigid forward motion at ``speed``, wheels rolling without
        longitudinal creepage on their tread contacts (spin v / rolling radius)."""
        mbs, v = self.mbs, self.speed
        qt = np.zeros(mbs.systemData.ODE2Size())
        for node in range(mbs.systemData.NumberOfNodes()):
            nd = mbs.GetNode(node)
            idx = mbs.GetNodeODE2Index(node)
            if nd["nodeType"] == "PointGround" or idx < 0:
                continue
            qt[idx] = v
        q = mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Initial)
        for name, wheel in self.h.wheels.items():
            spin = v / radii[name]
            for node in (wheel.hub_node, wheel.rim_node):
                idx = mbs.GetNodeODE2Index(node)
                nd = mbs.GetNode(node)
                n_rot = 4 if nd["nodeType"] == "RigidBodyEP" else 3
                rotation = q[idx + 3: idx + 3 + n_rot] + nd["referenceCoordinates"][3:3 + n_rot]
                axle = self._node_pose(node)[1][:, 1]  # spin about the wheel's own axle
                qt[idx + 3: idx + 3 + n_rot] = rotation_rates(nd["nodeType"], rotation,
                                                              spin * axle)
        return qt

    # ---- time integration -----------------------------------------------------------------
    def run(self, t_end: float, output_period: float, on_sample: Callable[[dict], None],
            on_progress: Callable[[float], None] | None = None) -> None:
        """Integrate from the current time to ``t_end`` [s], sampling every ``output_period``.

        ``on_sample`` receives :meth:`sample` dicts (the first at the current time) and may
        raise :class:`StopRun`; guards raise :class:`Derailed`, :class:`NonFinite` and
        :class:`SolverDiverged` (the samples delivered so far are kept by the caller).
        """
        if not t_end > self.time:
            raise ParameterError(f"model: t_end = {t_end} s must be after the current time "
                                 f"{self.time} s")
        heading = abs(self.track.heading(self.track_s(t_end) + 0.5 * self.params.wheelbase))
        if heading > MAX_HEADING:
            raise ParameterError(
                f"model: the track heading reaches {heading:.2f} rad by t_end = {t_end} s; the "
                f"model's Tait-Bryan angles allow at most {MAX_HEADING} rad of turning "
                "(shorten t_end or the curve)")
        if not output_period >= self.step_size:
            raise ParameterError(f"model: output_period = {output_period} s must be at least "
                                 f"the step size {self.step_size} s")
        mbs, sd = self.mbs, self.mbs.systemData
        stop: list[BaseException] = []
        first = self.sample()
        on_sample(first)  # saved before a guard may stop the run on it
        for guard in self.sample_guards:
            guard(first)
        next_sample = [self.time + output_period]
        tol = 1e-6 * self.step_size  # float slack of the solver's time

        def post_step(mbs_, t):
            self.step += 1
            self.time = t
            try:
                q, qt = sd.GetODE2Coordinates(), sd.GetODE2Coordinates_t()
                self._guards(q, qt)  # every step: the run stops where it trips
                if t < next_sample[0] - tol:
                    return True
                while next_sample[0] <= t + tol:
                    next_sample[0] += output_period
                sample = self.sampler.sample(q, qt)
                on_sample(sample)
                for guard in self.sample_guards:
                    guard(sample)
                if on_progress is not None:
                    on_progress(t)
            except BaseException as exc:  # noqa: BLE001 - re-raised after the solver returns
                stop.append(_as_interrupt(exc))
                return False
            return True

        def pre_step(mbs_, t):
            self._set_traction(t)  # t: the end of the step being solved
            return True

        mbs.SetPreStepUserFunction(pre_step)
        mbs.SetPostStepUserFunction(post_step)
        settings = self._settings(t_end)
        started = time.perf_counter()
        # No cyclic garbage collection inside the solver: the user functions allocate small
        # objects at every call, and the collector's passes over the whole heap cost ~10 %
        # of the run (measured); reference counting still frees everything they allocate.
        collecting = gc.isenabled()
        gc.disable()
        try:
            mbs.SolveDynamic(settings)
        except (exu.ExudynError, RuntimeError) as exc:
            # SolverError when Newton fails at the minimum step (or a post-step stop above);
            # ModelError when a user function raised, e.g. on a NaN coordinate
            if not stop:
                if _USER_FUNCTION_INTERRUPT.search(str(exc)):  # Ctrl-C inside a user function
                    raise KeyboardInterrupt from None
                failure = self._solver_failure(exc)
                if failure is None:
                    raise
                raise failure from None
        finally:
            if collecting:
                gc.enable()
            mbs.SetPreStepUserFunction(0)
            mbs.SetPostStepUserFunction(0)
            self.wall_time = time.perf_counter() - started
        if stop:
            raise stop[0]
        self._continue_from_current()

    def _continue_from_current(self) -> None:
        """Make the current state the initial state of a following ``run`` or ``modes``."""
        sd = self.mbs.systemData
        ct, it = exu.ConfigurationType.Current, exu.ConfigurationType.Initial
        sd.SetODE2Coordinates(sd.GetODE2Coordinates(configuration=ct), configuration=it)
        sd.SetODE2Coordinates_t(sd.GetODE2Coordinates_t(configuration=ct), configuration=it)
        sd.SetAECoordinates(sd.GetAECoordinates(configuration=ct), configuration=it)

    def _guards(self, q: np.ndarray | None = None, qt: np.ndarray | None = None) -> None:
        """Raise :class:`NonFinite` or :class:`Derailed` if the state (default: the current
        one) calls for it."""
        if q is None or qt is None:
            q, qt = self._state()
        if not (np.isfinite(q).all() and np.isfinite(qt).all()):
            quantity = self._non_finite_quantity(q, qt)
            raise NonFinite(message=f"non-finite state at t = {self.time:.6f} s: {quantity}")
        if self._rim_height is None:  # (ODE2 index of each rim's z, its reference z)
            self._rim_height = {name: (self.mbs.GetNodeODE2Index(w.rim_node) + 2,
                                       self.mbs.GetNode(w.rim_node)["referenceCoordinates"][2])
                                for name, w in self.h.wheels.items()}
        # on a plane track without irregularities the rail frame's height is global z
        plane = self.track.geometry_table[0] == 0.0
        heights = None if plane else self._rim_heights(q, qt)
        for i, (name, (index, z_ref)) in enumerate(self._rim_height.items()):
            z = z_ref + q[index] if plane else heights[i]
            lift = z - self.static_rim_height.get(name, self.params.wheel_radius)
            if lift > self.derailment_lift_threshold:
                raise Derailed(message=f"wheel {name} lifted {lift * 1e3:.5g} mm above its static "
                               f"height (threshold {self.derailment_lift_threshold * 1e3:.5g} mm) "
                               f"at t = {self.time:.6f} s")

    def _coordinate_label(self, index: int) -> str:
        """Body and coordinate of ODE2 coordinate ``index``, e.g. "bogie1.axle1.left.rim y"."""
        if not hasattr(self, "_labels"):
            h = self.h
            nodes = {h.traction_node: "traction", self._body_node(h.carbody): names.CARBODY,
                     self._body_node(h.frame): names.frame_name(names.bogie_of(next(iter(h.axles))))}
            for a, beam in h.axles.items():
                for k, node in enumerate(beam.line):
                    nodes.setdefault(node, f"{a} node {k} of {len(beam.line)}")
            for w, wheel in h.wheels.items():
                nodes[wheel.hub_node], nodes[wheel.rim_node] = names.wheel_body_names(w)
            self._labels: dict[int, str] = {}
            for node, name in nodes.items():
                start = self.mbs.GetNodeODE2Index(node)
                rotation = (("ep0", "ep1", "ep2", "ep3")
                            if self.mbs.GetNode(node)["nodeType"] == "RigidBodyEP"
                            else ("rx", "ry", "rz"))
                for k, coord in enumerate(("x", "y", "z") + rotation):
                    self._labels[start + k] = f"{name} {coord}"
        return self._labels.get(index, f"coordinate {index}")

    def _non_finite_quantity(self, q: np.ndarray | None = None,
                             qt: np.ndarray | None = None) -> str | None:
        """The first non-finite coordinate or velocity, named (None if all are finite)."""
        if q is None or qt is None:
            q, qt = self._state()
        for what, values in (("position", q), ("velocity", qt)):
            bad = np.flatnonzero(~np.isfinite(values))
            if bad.size:
                return (f"{what} coordinate {self._coordinate_label(int(bad[0]))} = "
                        f"{values[bad[0]]} ({bad.size} of {values.size} {what} coordinates "
                        "non-finite)")
        return None

    def _solver_failure(self, exc: BaseException) -> StopRun | None:
        """What a failed ``SolveDynamic`` means: :class:`NonFinite` if the state is not
        finite, :class:`SolverDiverged` if Newton failed, None for any other error (a bug
        in a user function: the caller re-raises it)."""
        first = _first_line(exc)
        quantity = self._non_finite_quantity()
        if quantity is not None:
            return NonFinite(message=f"non-finite state after t = {self.time:.6f} s: {quantity} "
                             f"(the integrator stopped: {first})")
        if not isinstance(exc, RuntimeError):
            return None
        solver = self.mbs.sys.get("dynamicSolver")
        reason = first
        if solver is not None:
            conv, it = solver.conv, solver.it
            residual = np.asarray(solver.GetSystemResidual())[: solver.GetODE2size()]
            where = (f", largest at {self._coordinate_label(int(np.argmax(np.abs(residual))))}"
                     if residual.size and np.all(np.isfinite(residual)) else "")
            if conv.linearSolverFailed:
                reason = "the linear solver failed (singular system matrix"
                if conv.linearSolverCausingRow >= 0:
                    reason += f", equation of {self._coordinate_label(conv.linearSolverCausingRow)}"
                reason += ")"
            elif conv.newtonSolutionDiverged:
                reason = f"Newton's iteration diverged (residual {conv.residual:.3g}{where})"
            elif conv.stepReductionFailed:
                reason = (f"Newton did not converge even at the minimum step "
                          f"{it.currentStepSize:.3g} s (residual {conv.residual:.3g}{where})")
        return SolverDiverged(message=f"integrator failed after t = {self.time:.6f} s: {reason}")

    def modes(self, where: str):
        """Eigen-analysis linearised about the current state (see :mod:`.modes`)."""
        from trambogie.bogie.modes import linearised_modes
        return linearised_modes(self, where)


# Exudyn re-raises an exception of a Python user function as ModelError, its text holding
# "<Type>: <message>" on a line of its own.  A Ctrl-C that lands while a compiled (numba)
# function runs surfaces as numba's "SystemError: ... returned a result with an exception
# set" (the pending KeyboardInterrupt is its context); SIGINT is the only asynchronous
# exception in a run (SIGTERM sets a flag), so that text is an interruption too.
_NUMBA_INTERRUPTED = "returned a result with an exception set"
_USER_FUNCTION_INTERRUPT = re.compile(
    rf"^KeyboardInterrupt\b|{re.escape(_NUMBA_INTERRUPTED)}", re.MULTILINE)


def _as_interrupt(exc: BaseException) -> BaseException:
    """``exc``, or a KeyboardInterrupt if it is one that a compiled call wrapped."""
    cause = exc
    while cause is not None:
        if isinstance(cause, KeyboardInterrupt):
            return cause
        cause = cause.__cause__ or cause.__context__
    if isinstance(exc, SystemError) and _NUMBA_INTERRUPTED in str(exc):
        return KeyboardInterrupt()
    return exc
_PYTHON_ERROR_LINE = re.compile(r"^\w+(Error|Exception): .*$", re.MULTILINE)


def _first_line(exc: BaseException) -> str:
    """One line saying what ``exc`` is: the user function's own error if Exudyn wrapped one."""
    text = str(exc).strip()
    inner = _PYTHON_ERROR_LINE.search(text)
    if isinstance(exc, exu.ModelError) and inner:
        return f"{inner.group(0)} in a user function"
    return text.splitlines()[0] if text else type(exc).__name__


__all__ = ["BogieModel", "StopRun", "SolverDiverged", "Derailed", "NonFinite", "FlangeClimb",
           "CONTACT_SLOTS", "GRAVITY", "IDENTITY"]
