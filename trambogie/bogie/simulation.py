"""The run of a built bogie model: static equilibrium, time integration, guards, states.

:class:`Simulation` works on an assembled :class:`~.model.BogieModel` (its Exudyn system,
handles, track and :class:`~.solver.SolverSettings`); the model keeps what it is (bodies,
contacts, the current time) and delegates ``static_equilibrium``, ``run`` and
``linearise`` here.

- **Static equilibrium** (:meth:`Simulation.static_equilibrium`): Exudyn's static problem
  on the straight with the velocities zero (so no creep forces), the wheels' free spin
  locked by a torsion spring, gravity ramped over ``static_load_steps``
  (:meth:`~.solver.SolverSettings.static_exudyn`); then every body moves at the forward
  speed and each wheel spins at v / r with r its rolling radius at the tread contact (no
  longitudinal creepage at the start).
- **Run loop** (:meth:`Simulation.run`): Exudyn's ``SolveDynamic`` with the settings of
  :meth:`~.solver.SolverSettings.exudyn`; a pre-step function moves the traction body to
  the step's end, a post-step function applies the guards at every step and takes a sample
  (:class:`~.sampling.StateSampler`) at the first step at or after each multiple of
  ``output_period``, hands it to ``on_sample`` and the model's ``sample_guards``.
- **Guards**: :class:`~.model.NonFinite` (a non-finite coordinate or velocity, named),
  :class:`~.model.Derailed` (a rim centre lifted more than ``derailment_lift_threshold``
  above its static height), :class:`~.model.SolverDiverged` (Newton failed at the minimum
  step or the linear solver failed: the largest residual's coordinate named); a Ctrl-C
  inside a user function stays a KeyboardInterrupt.
- **States** (:class:`State`): the time and the ODE2 and algebraic coordinates, to go back
  to a state or linearise about one (:func:`trambogie.bogie.linear_system.linearise`).
"""

from __future__ import annotations

import gc
import re
import time
from collections.abc import Callable
from dataclasses import dataclass

import exudyn as exu
import numpy as np

from trambogie.bogie.bodies import rotation_rates
from trambogie.bogie.contact_kernel import D_ACTIVE, D_PZ, W_Z
from trambogie.bogie.model import MAX_HEADING, Derailed, NonFinite, SolverDiverged, StopRun
from trambogie.params import ParameterError

_CURRENT, _INITIAL = exu.ConfigurationType.Current, exu.ConfigurationType.Initial


@dataclass(frozen=True)
class State:
    """A state of the model: time [s], step count, ODE2 coordinates q, velocities q̇ and
    algebraic coordinates (Lagrange multipliers) of the Exudyn system (SI units)."""

    time: float
    step: int
    q: np.ndarray
    qt: np.ndarray
    ae: np.ndarray


class Simulation:
    """Statics, time integration and guards of a built bogie model (module docstring).

    Parameters
    ----------
    model : the assembled :class:`~.model.BogieModel`.
    """

    def __init__(self, model) -> None:
        self.model = model
        self._rim_height: dict[str, tuple[int, float]] | None = None
        self._labels: dict[int, str] | None = None

    # ---- states -------------------------------------------------------------------------
    def state(self) -> State:
        """The current state (a copy)."""
        m = self.model
        sd = m.mbs.systemData
        return State(float(m.time), int(m.step), np.array(sd.GetODE2Coordinates()),
                     np.array(sd.GetODE2Coordinates_t()), np.array(sd.GetAECoordinates()))

    def set_state(self, state: State) -> None:
        """Make ``state`` the current and initial state (of a following run or
        linearisation), the traction body at its time."""
        m = self.model
        sd = m.mbs.systemData
        for config in (_CURRENT, _INITIAL):
            sd.SetODE2Coordinates(state.q, configuration=config)
            sd.SetODE2Coordinates_t(state.qt, configuration=config)
            sd.SetAECoordinates(state.ae, configuration=config)
        m.time, m.step = state.time, state.step
        m._set_traction(state.time)

    def continue_from_current(self) -> None:
        """Make the current state the initial state of a following run or linearisation."""
        sd = self.model.mbs.systemData
        sd.SetODE2Coordinates(sd.GetODE2Coordinates(configuration=_CURRENT), configuration=_INITIAL)
        sd.SetODE2Coordinates_t(sd.GetODE2Coordinates_t(configuration=_CURRENT),
                                configuration=_INITIAL)
        sd.SetAECoordinates(sd.GetAECoordinates(configuration=_CURRENT), configuration=_INITIAL)

    # ---- static equilibrium ---------------------------------------------------------------
    def static_equilibrium(self) -> dict[str, float]:
        """Find the equilibrium on the straight and start from it travelling at ``speed``
        (module docstring).  Returns the wheel loads [N]."""
        m = self.model
        mbs = m.mbs
        settings = m.solver.static_exudyn(m.time)
        sd = mbs.systemData
        for config in (_INITIAL, _CURRENT):
            sd.SetODE2Coordinates_t(np.zeros(sd.ODE2Size()), configuration=config)
        m.set_spin_locks(True)
        try:
            mbs.SolveStatic(settings)
        except (exu.ExudynError, RuntimeError) as exc:
            if _USER_FUNCTION_INTERRUPT.search(str(exc)):  # Ctrl-C inside a user function
                raise KeyboardInterrupt from None
            if not isinstance(exc, RuntimeError):
                raise
            raise SolverDiverged(message="static equilibrium did not converge: "
                                 f"{_first_line(exc)}") from None
        finally:
            m.set_spin_locks(False)
        q = sd.GetODE2Coordinates()
        sd.SetODE2Coordinates(q, configuration=_INITIAL)
        qt = self.travelling_velocities(self.rolling_radii(q))
        sd.SetODE2Coordinates_t(qt, configuration=_INITIAL)
        sd.SetODE2Coordinates_tt(np.zeros_like(qt), configuration=_INITIAL)
        sd.SetODE2Coordinates(q, configuration=_CURRENT)
        sd.SetODE2Coordinates_t(qt, configuration=_CURRENT)
        m.time, m.step = 0.0, 0
        loads = {}
        heights = self.rim_heights(*m.state_vectors())
        for i, (name, smp) in enumerate(m.wheel_samples().items()):
            loads[name] = float(np.sum(smp.normal_force * smp.normal[:, 2]))
            m.static_rim_height[name] = float(heights[i])
        return loads

    def rim_heights(self, q: np.ndarray, qt: np.ndarray) -> np.ndarray:
        """(n,) height [m] of each rim centre above its rail frame's origin plane (the top
        of the rails; global z on a plane track), from the contact's poses."""
        m = self.model
        g = m.sampler._rim_gather
        return m.h.rims.poses_at(q[g], qt[g])[:, W_Z]

    def rolling_radii(self, q: np.ndarray) -> dict[str, float]:
        """Height [m] of each rim centre above its tread contact point (static state ``q``,
        at rest), from one evaluation of all rims' contacts."""
        m = self.model
        g = m.sampler._rim_gather
        detail, _ = m.h.rims.details(q[g], np.zeros(g.size))
        radii = {}
        for i, name in enumerate(m.h.contacts):
            z = m.node_pose(m.h.wheels[name].rim_node)[0][2]
            radii[name] = (float(z - detail[i, 0, D_PZ]) if detail[i, 0, D_ACTIVE] > 0.5
                           else m.params.wheel_radius)
        return radii

    def travelling_velocities(self, radii: dict[str, float]) -> np.ndarray:
        """ODE2 velocities of rigid forward motion at ``speed``, wheels rolling without
        longitudinal creepage on their tread contacts (spin v / rolling radius)."""
        m = self.model
        mbs, v = m.mbs, m.speed
        qt = np.zeros(mbs.systemData.ODE2Size())
        for node in range(mbs.systemData.NumberOfNodes()):
            nd = mbs.GetNode(node)
            idx = mbs.GetNodeODE2Index(node)
            if nd["nodeType"] == "PointGround" or idx < 0:
                continue
            qt[idx] = v
        q = mbs.systemData.GetODE2Coordinates(configuration=_INITIAL)
        for name, wheel in m.h.wheels.items():
            spin = v / radii[name]
            for node in (wheel.hub_node, wheel.rim_node):
                idx = mbs.GetNodeODE2Index(node)
                nd = mbs.GetNode(node)
                n_rot = 4 if nd["nodeType"] == "RigidBodyEP" else 3
                rotation = q[idx + 3: idx + 3 + n_rot] + nd["referenceCoordinates"][3:3 + n_rot]
                axle = m.node_pose(node)[1][:, 1]  # spin about the wheel's own axle
                qt[idx + 3: idx + 3 + n_rot] = rotation_rates(nd["nodeType"], rotation,
                                                              spin * axle)
        return qt

    # ---- time integration -----------------------------------------------------------------
    def run(self, t_end: float, output_period: float, on_sample: Callable[[dict], None],
            on_progress: Callable[[float], None] | None = None) -> None:
        """Integrate from the current time to ``t_end`` [s], sampling every ``output_period``.

        ``on_sample`` receives :meth:`~.model.BogieModel.sample` dicts (the first at the
        current time) and may raise :class:`~.model.StopRun`; guards raise
        :class:`~.model.Derailed`, :class:`~.model.NonFinite` and
        :class:`~.model.SolverDiverged` (the samples delivered so far are kept by the caller).
        """
        m = self.model
        self._check_run(t_end, output_period)
        mbs, sd = m.mbs, m.mbs.systemData
        stop: list[BaseException] = []
        first = m.sample()
        on_sample(first)  # saved before a guard may stop the run on it
        for guard in m.sample_guards:
            guard(first)
        next_sample = [m.time + output_period]
        tol = 1e-6 * m.step_size  # float slack of the solver's time
        sampler = m.sampler

        def post_step(mbs_, t):
            m.step += 1
            m.time = t
            try:
                q, qt = sd.GetODE2Coordinates(), sd.GetODE2Coordinates_t()
                self.check_guards(q, qt)  # every step: the run stops where it trips
                if t < next_sample[0] - tol:
                    return True
                while next_sample[0] <= t + tol:
                    next_sample[0] += output_period
                sample = sampler.sample(q, qt)
                on_sample(sample)
                for guard in m.sample_guards:
                    guard(sample)
                if on_progress is not None:
                    on_progress(t)
            except BaseException as exc:  # noqa: BLE001 - re-raised after the solver returns
                stop.append(_as_interrupt(exc))
                return False
            return True

        def pre_step(mbs_, t):
            m._set_traction(t)  # t: the end of the step being solved
            return True

        mbs.SetPreStepUserFunction(pre_step)
        mbs.SetPostStepUserFunction(post_step)
        settings = m.solver.exudyn(m.time, t_end)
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
                failure = self.solver_failure(exc)
                if failure is None:
                    raise
                raise failure from None
        finally:
            if collecting:
                gc.enable()
            mbs.SetPreStepUserFunction(0)
            mbs.SetPostStepUserFunction(0)
            m.wall_time = time.perf_counter() - started
        if stop:
            raise stop[0]
        self.continue_from_current()

    def _check_run(self, t_end: float, output_period: float) -> None:
        """``t_end`` after now, within the model's heading limit; ``output_period`` at least
        one step."""
        m = self.model
        if not t_end > m.time:
            raise ParameterError(f"model: t_end = {t_end} s must be after the current time "
                                 f"{m.time} s")
        heading = abs(m.track.heading(m.track_s(t_end) + m.params.front_extent))
        if heading > MAX_HEADING:
            raise ParameterError(
                f"model: the track heading reaches {heading:.2f} rad by t_end = {t_end} s; the "
                f"model's Tait-Bryan angles allow at most {MAX_HEADING} rad of turning "
                "(shorten t_end or the curve)")
        if not output_period >= m.step_size:
            raise ParameterError(f"model: output_period = {output_period} s must be at least "
                                 f"the step size {m.step_size} s")

    # ---- guards ---------------------------------------------------------------------------
    def check_guards(self, q: np.ndarray | None = None, qt: np.ndarray | None = None) -> None:
        """Raise :class:`~.model.NonFinite` or :class:`~.model.Derailed` if the state
        (default: the current one) calls for it."""
        m = self.model
        if q is None or qt is None:
            q, qt = m.state_vectors()
        if not (np.isfinite(q).all() and np.isfinite(qt).all()):
            quantity = self.non_finite_quantity(q, qt)
            raise NonFinite(message=f"non-finite state at t = {m.time:.6f} s: {quantity}")
        if self._rim_height is None:  # (ODE2 index of each rim's z, its reference z)
            self._rim_height = {name: (m.mbs.GetNodeODE2Index(w.rim_node) + 2,
                                       m.mbs.GetNode(w.rim_node)["referenceCoordinates"][2])
                                for name, w in m.h.wheels.items()}
        # on a plane track without irregularities the rail frame's height is global z
        plane = m.track.geometry_table[0] == 0.0
        heights = None if plane else self.rim_heights(q, qt)
        for i, (name, (index, z_ref)) in enumerate(self._rim_height.items()):
            z = z_ref + q[index] if plane else heights[i]
            lift = z - m.static_rim_height.get(name, m.params.wheel_radius)
            if lift > m.derailment_lift_threshold:
                raise Derailed(message=f"wheel {name} lifted {lift * 1e3:.5g} mm above its static "
                               f"height (threshold {m.derailment_lift_threshold * 1e3:.5g} mm) "
                               f"at t = {m.time:.6f} s")

    def coordinate_labels(self) -> dict[int, str]:
        """{ODE2 index: "<body> <coordinate>"} (:func:`coordinate_labels`, made once)."""
        if self._labels is None:
            self._labels = coordinate_labels(self.model)
        return self._labels

    def coordinate_label(self, index: int) -> str:
        """Body and coordinate of ODE2 coordinate ``index``, e.g. "rim_leading_left y"."""
        return self.coordinate_labels().get(index, f"coordinate {index}")

    def non_finite_quantity(self, q: np.ndarray | None = None,
                            qt: np.ndarray | None = None) -> str | None:
        """The first non-finite coordinate or velocity, named (None if all are finite)."""
        if q is None or qt is None:
            q, qt = self.model.state_vectors()
        for what, values in (("position", q), ("velocity", qt)):
            bad = np.flatnonzero(~np.isfinite(values))
            if bad.size:
                return (f"{what} coordinate {self.coordinate_label(int(bad[0]))} = "
                        f"{values[bad[0]]} ({bad.size} of {values.size} {what} coordinates "
                        "non-finite)")
        return None

    def solver_failure(self, exc: BaseException) -> StopRun | None:
        """What a failed ``SolveDynamic`` means: :class:`~.model.NonFinite` if the state is
        not finite, :class:`~.model.SolverDiverged` if Newton failed, None for any other
        error (a bug in a user function: the caller re-raises it)."""
        m = self.model
        first = _first_line(exc)
        quantity = self.non_finite_quantity()
        if quantity is not None:
            return NonFinite(message=f"non-finite state after t = {m.time:.6f} s: {quantity} "
                             f"(the integrator stopped: {first})")
        if not isinstance(exc, RuntimeError):
            return None
        solver = m.mbs.sys.get("dynamicSolver")
        reason = first
        if solver is not None:
            conv, it = solver.conv, solver.it
            residual = np.asarray(solver.GetSystemResidual())[: solver.GetODE2size()]
            where = (f", largest at {self.coordinate_label(int(np.argmax(np.abs(residual))))}"
                     if residual.size and np.all(np.isfinite(residual)) else "")
            if conv.linearSolverFailed:
                reason = "the linear solver failed (singular system matrix"
                if conv.linearSolverCausingRow >= 0:
                    reason += f", equation of {self.coordinate_label(conv.linearSolverCausingRow)}"
                reason += ")"
            elif conv.newtonSolutionDiverged:
                reason = f"Newton's iteration diverged (residual {conv.residual:.3g}{where})"
            elif conv.stepReductionFailed:
                reason = (f"Newton did not converge even at the minimum step "
                          f"{it.currentStepSize:.3g} s (residual {conv.residual:.3g}{where})")
        return SolverDiverged(message=f"integrator failed after t = {m.time:.6f} s: {reason}")


def coordinate_labels(model) -> dict[int, str]:
    """{ODE2 index: "<body> <coordinate>"} of every node coordinate of ``model``, e.g.
    "bogie1.axle1.left.rim y" ("bogie1.axle1 node 3 of 7 rz" for a beam node)."""
    h, mbs = model.h, model.mbs
    nodes = {h.traction_node: "traction"}
    bodies = model.body_nodes()
    axles = set(h.axles)
    for name, node in bodies.items():  # an axle's beam nodes are labelled one by one below
        if name not in axles:
            nodes[node] = name
    for a, beam in h.axles.items():
        for k, node in enumerate(beam.line):
            nodes.setdefault(node, f"{a} node {k} of {len(beam.line)}")
    labels: dict[int, str] = {}
    for node, name in nodes.items():
        start = mbs.GetNodeODE2Index(node)
        rotation = (("ep0", "ep1", "ep2", "ep3") if mbs.GetNode(node)["nodeType"] == "RigidBodyEP"
                    else ("rx", "ry", "rz"))
        for k, coord in enumerate(("x", "y", "z") + rotation):
            labels[start + k] = f"{name} {coord}"
    return labels


# Exudyn re-raises an exception of a Python user function as ModelError, its text holding
# "<Type>: <message>" on a line of its own.  A Ctrl-C that lands while a compiled (numba)
# function runs surfaces as numba's "SystemError: ... returned a result with an exception
# set" (the pending KeyboardInterrupt is its context); SIGINT is the only asynchronous
# exception in a run (SIGTERM sets a flag), so that text is an interruption too.
_NUMBA_INTERRUPTED = "returned a result with an exception set"
_USER_FUNCTION_INTERRUPT = re.compile(
    rf"^KeyboardInterrupt\b|{re.escape(_NUMBA_INTERRUPTED)}", re.MULTILINE)
_PYTHON_ERROR_LINE = re.compile(r"^\w+(Error|Exception): .*$", re.MULTILINE)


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


def _first_line(exc: BaseException) -> str:
    """One line saying what ``exc`` is: the user function's own error if Exudyn wrapped one."""
    text = str(exc).strip()
    inner = _PYTHON_ERROR_LINE.search(text)
    if isinstance(exc, exu.ModelError) and inner:
        return f"{inner.group(0)} in a user function"
    return text.splitlines()[0] if text else type(exc).__name__


__all__ = ["Simulation", "State", "coordinate_labels"]
