"""Solver settings of the detailed bogie model: one small data object, two accuracy presets.

:class:`SolverSettings` holds everything the run loop, the static solution and the
linearisation hand to Exudyn (integrator, step, Newton tolerances and Jacobian policy); it
is filled from a scenario's ``[solver]`` table (:meth:`SolverSettings.from_scenario`) and
turned into Exudyn's ``SimulationSettings`` by :meth:`SolverSettings.exudyn`.  No solver
setting is hard-coded in the run loop.

Presets (``[solver] accuracy``):

- ``"reference"``: the settings and model the detailed bogie was verified with (issues 4-9):
  h = 1e-4 s (200 steps per 50 Hz period), generalized-α ρ∞ = 0.9, modified Newton,
  relative tolerance 1e-8 and absolute tolerance 1e-2 N (Exudyn's test: the residual's
  2-norm), axlebridges of 8 geometrically exact beam elements each.
- ``"fast"`` (the default): h = 5e-4 s, absolute tolerance 1 N, the axlebridges as
  floating-frame linear Timoshenko beams (:mod:`.axle_kernel`) on the 6-element
  "attachments" mesh (:func:`~.axlebridge.crossbeam_stations`).  Why these: the step's
  period error on the ~47 Hz mode is -(ωh)²/12 = -0.18 % and its numerical damping
  1e-4 1/s (:func:`integrator_error`; h = 1e-3 s would cost 0.73 %, more than the 0.5 %
  tolerance); tolerances of 1 and 3 N gave the same decay rate of the 8 s headline run as
  1e-2 N (within 0.005 1/s) while 5 and 10 N shifted it by +0.04 and +0.13 1/s (a stale
  Jacobian's one-iteration error acts as negative damping); the floating-frame axle moves
  the linearised 47 Hz mode by +0.05 % and its decay by +0.03 1/s and costs a few
  µs per residual where the geometrically exact elements cost ~6 µs each; modified Newton
  takes a new Jacobian when an iteration leaves more than 0.2 of the previous residual
  (the reference: 0.5): the same tolerances, reached in fewer iterations - measured over
  0.8 s of the headline curve entry (calibrated portal bogie) 2.75 -> 2.26 iterations per
  step for 14 -> 25 Jacobians of ~1 ms each, about -10 % CPU (0.1: 2.23 iterations and 33
  Jacobians; 0.8: 4.4 iterations); the 8 s run's frequency, growth rate and angle of
  attack move by < 1e-5 relative, 1e-4 1/s.  Checked
  against the reference on the headline and the self-excited scenario by
  tests/test_bogie_speed_accuracy.py (README table).

Every setting is a key of the scenario's ``[solver]`` table (:class:`SolverTable`, with
unit, check and meaning; ``--set solver.KEY=VALUE``, ``trambogie run --list-parameters``).
The keys a preset fixes (``PRESET_KEYS``: step, absolute tolerance, contractivity, axle mesh
and axle model) default to the preset's value (0 or "preset" in a file: "the preset's"); a
value given explicitly replaces it, whatever the preset.  The other keys have one default
for both presets.  The static solution (:meth:`SolverSettings.static_exudyn`) has its own
load steps and Newton tolerances (``static_*``): it starts from the assembled, unloaded
configuration, gravity ramped over the load steps, and ends at 1e-4 N, far below the dynamic
run's tolerance, so that the run starts from rest and not from a force imbalance.

This module does not import Exudyn at module level (the scenario layer reads the presets
without loading it).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Literal

from trambogie.params import ParameterError, build, param
from trambogie.time_integration import step_accuracy

ACCURACIES = ("fast", "reference")
INTEGRATORS = ("generalized_alpha", "trapezoidal")
PRESET = "preset"  # a string key's "the accuracy preset's value"
# What each preset fixes (module docstring); every other key has one default.
PRESETS: dict[str, dict[str, Any]] = {
    "reference": {"step_size": 1e-4, "absolute_tolerance": 1e-2, "contractivity": 0.5,
                  "axle_mesh": "uniform", "axle_model": "geometrically_exact"},
    "fast": {"step_size": 5e-4, "absolute_tolerance": 1.0, "contractivity": 0.2,
             "axle_mesh": "attachments", "axle_model": "floating_frame"},
}
PRESET_KEYS = tuple(PRESETS["reference"])
DEFAULT_ACCURACY = "fast"
# integer keys: (low, high) both included
INTEGER_RANGES = {"max_iterations": (1, 1000), "static_load_steps": (1, 10000),
                  "static_max_iterations": (1, 1000), "threads": (1, 256)}


def _preset_doc(key: str, unit: str = "") -> str:
    """"(0 or absent: the accuracy preset's, ...)" of a key that a preset fixes."""
    numeric = isinstance(PRESETS["fast"][key], float)
    values = ", ".join(f"{PRESETS[a][key]:g}{unit} {a}" if numeric else f"{PRESETS[a][key]!r} {a}"
                       for a in ACCURACIES)
    return f"({'0' if numeric else repr(PRESET)} or absent: the accuracy preset's, {values})"


@dataclass(frozen=True, kw_only=True)
class SolverTable:
    """The solver keys of a scenario's ``[solver]`` table (SI units; Exudyn's names of the
    settings in brackets; module docstring for the presets)."""

    accuracy: Literal["fast", "reference"] = param(
        "solver", "-", "solver preset: 'fast' (h = 5e-4 s, checked against the reference) or "
        "'reference' (h = 1e-4 s, the verified settings); trambogie/bogie/solver.py",
        default=DEFAULT_ACCURACY)
    step_size: float = param(
        "solver", "s", "integrator step (0: the step of the accuracy preset)", "nonnegative",
        default=0.0)
    integrator: Literal["generalized_alpha", "trapezoidal"] = param(
        "solver", "-", "implicit integrator", default="generalized_alpha")
    spectral_radius: float = param(
        "solver", "-", "spectral radius at infinity of the generalized-alpha method",
        "unit_interval", default=0.9)
    relative_tolerance: float = param(
        "solver", "-", "Newton's relative tolerance: the reduction of the residual it aims "
        "for [newton.relativeTolerance]", "positive", default=1e-8, bounds=(1e-16, 0.1))
    absolute_tolerance: float = param(
        "solver", "N", "Newton's absolute tolerance on the residual's 2-norm over the number "
        f"of coordinates [newton.absoluteTolerance] {_preset_doc('absolute_tolerance', ' N')}",
        "nonnegative", default=0.0, bounds=(0.0, 1e4))
    max_iterations: int = param(
        "solver", "-", "Newton iterations per step before the step is halved "
        "[newton.maxIterations]", default=12)
    modified_newton: bool = param(
        "solver", "-", "Jacobian policy: modified Newton, the Jacobian kept over iterations and "
        "steps while Newton contracts (false: full Newton, a new Jacobian at every iteration) "
        "[newton.useModifiedNewton]", default=True)
    jacobian_every_step: bool = param(
        "solver", "-", "Jacobian policy of modified Newton: a new Jacobian at the start of every "
        "step [newton.modifiedNewtonJacUpdatePerStep]", default=False)
    contractivity: float = param(
        "solver", "-", "Jacobian update of modified Newton: a new Jacobian when an iteration "
        "leaves more than this fraction of the previous residual "
        f"[newton.modifiedNewtonContractivity] {_preset_doc('contractivity')}",
        "unit_interval", default=0.0)
    adaptive_step: bool = param(
        "solver", "-", "halve the step where Newton fails (a flange contact closing), regrow "
        "it after [timeIntegration.adaptiveStep]", default=True)
    minimum_step_factor: float = param(
        "solver", "-", "smallest step as a fraction of step_size; Newton failing there stops "
        "the run as diverged [timeIntegration.minimumStepSize]", "fraction", default=1e-3)
    linear_solver: Literal["sparse", "dense"] = param(
        "solver", "-", "linear solver of Newton's steps: Eigen's sparse LU or dense LU "
        "[linearSolver.solverType]", default="sparse")
    threads: int = param(
        "solver", "-", "solver threads [parallel.numberOfThreads]; with the Python user "
        "functions of the contacts more than one is slower", default=1)
    axle_mesh: Literal["preset", "uniform", "attachments"] = param(
        "solver", "-", "beam mesh of the axlebridges: 'uniform' (axle_elements of the model) or "
        "'attachments' (nodes at hubs, primaries, mid-span and between; "
        f"trambogie/bogie/axlebridge.py) {_preset_doc('axle_mesh')}", default=PRESET)
    axle_model: Literal["preset", "geometrically_exact", "floating_frame"] = param(
        "solver", "-", "beam model of the axlebridges: Exudyn's geometrically exact elements or "
        "compiled linear Timoshenko elements in a frame moving with the axle "
        f"(trambogie/bogie/axle_kernel.py) {_preset_doc('axle_model')}", default=PRESET)
    static_load_steps: int = param(
        "solver", "-", "load steps of the static equilibrium, gravity ramped over them "
        "[staticSolver.numberOfLoadSteps]", default=10)
    static_relative_tolerance: float = param(
        "solver", "-", "Newton's relative tolerance of the static equilibrium "
        "[staticSolver.newton.relativeTolerance]", "positive", default=1e-10,
        bounds=(1e-16, 0.1))
    static_absolute_tolerance: float = param(
        "solver", "N", "Newton's absolute tolerance of the static equilibrium "
        "[staticSolver.newton.absoluteTolerance]", "positive", default=1e-4, bounds=(1e-14, 1e4))
    static_max_iterations: int = param(
        "solver", "-", "Newton iterations per load step of the static equilibrium "
        "[staticSolver.newton.maxIterations]", default=50)

    def __post_init__(self) -> None:
        """The keys left to the preset get the preset's values (so that everything
        downstream, the resolved scenario file included, sees what is run)."""
        preset = PRESETS.get(self.accuracy)
        if preset is None:  # built in code with a bad name; a file's is checked by its type
            raise ParameterError(f"solver: parameter 'accuracy' = {self.accuracy!r} must be one "
                                 f"of {', '.join(ACCURACIES)}")
        for key, value in preset.items():
            if getattr(self, key) in (0.0, PRESET):
                object.__setattr__(self, key, value)

    def validate_solver(self, source: str) -> None:
        """The checks a field's own ``check`` cannot make (integer ranges)."""
        for key, (lo, hi) in INTEGER_RANGES.items():
            value = getattr(self, key)
            if not lo <= value <= hi:
                raise ParameterError(f"{source}: parameter {key!r} = {value!r} must be an "
                                     f"integer in {lo} .. {hi}")

    def solver_values(self) -> dict[str, Any]:
        """{key: value} of the solver keys (of this class, not of a subclass)."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(SolverTable)}


@dataclass(frozen=True, kw_only=True)
class SolverSettings(SolverTable):
    """The solver settings of a run (the keys of :class:`SolverTable`, resolved), turned
    into Exudyn's ``SimulationSettings`` by :meth:`exudyn` and :meth:`static_exudyn`."""

    def validate(self, source: str) -> None:
        self.validate_solver(source)

    @classmethod
    def preset(cls, accuracy: str, **overrides) -> SolverSettings:
        """The preset ``accuracy`` ("fast" | "reference") with some keys replaced, each
        checked as in a scenario file."""
        if accuracy not in PRESETS:
            raise ParameterError(f"solver: parameter 'accuracy' = {accuracy!r} must be one of "
                                 f"{', '.join(ACCURACIES)}")
        return build(cls, {"solver": {"accuracy": accuracy, **overrides}}, "solver settings")

    @classmethod
    def from_scenario(cls, settings: SolverTable) -> SolverSettings:
        """The solver keys of a scenario's (resolved) parameters."""
        return cls(**settings.solver_values())

    def as_dict(self) -> dict:
        return self.solver_values()

    def exudyn(self, start: float, end: float):
        """Exudyn ``SimulationSettings`` for a dynamic solution from ``start`` to ``end`` [s]
        (also used by the linearisation)."""
        import exudyn as exu

        s = exu.SimulationSettings()
        ti = s.timeIntegration
        ti.startTime = start
        ti.endTime = end
        ti.numberOfSteps = max(1, int(round((end - start) / self.step_size)))
        ti.verboseMode = 0
        ti.adaptiveStep = self.adaptive_step
        ti.minimumStepSize = self.minimum_step_factor * self.step_size
        newton = ti.newton
        newton.relativeTolerance = self.relative_tolerance
        newton.absoluteTolerance = self.absolute_tolerance
        newton.useModifiedNewton = self.modified_newton
        newton.modifiedNewtonJacUpdatePerStep = self.jacobian_every_step
        newton.maxIterations = self.max_iterations
        newton.modifiedNewtonContractivity = self.contractivity
        ti.generalizedAlpha.spectralRadius = (1.0 if self.integrator == "trapezoidal"
                                              else self.spectral_radius)
        # consistent initial accelerations: a run starts from a state, not from rest
        ti.generalizedAlpha.computeInitialAccelerations = True
        s.linearSolver.solverType = (exu.LinearSolverType.EigenSparse
                                     if self.linear_solver == "sparse"
                                     else exu.LinearSolverType.EigenDense)
        s.parallel.numberOfThreads = self.threads
        s.solution.file.write = False
        s.show.statistics = False
        return s

    def static_exudyn(self, time: float):
        """Exudyn ``SimulationSettings`` of the static equilibrium at ``time`` [s] (gravity
        ramped over ``static_load_steps``)."""
        s = self.exudyn(time, 0.0)
        static = s.staticSolver
        static.numberOfLoadSteps = self.static_load_steps
        static.newton.relativeTolerance = self.static_relative_tolerance
        static.newton.absoluteTolerance = self.static_absolute_tolerance
        static.newton.maxIterations = self.static_max_iterations
        static.verboseMode = 0
        return s


def integrator_error(frequency_hz: float, step_size: float, spectral_radius: float = 0.9,
                     integrator: str = "generalized_alpha") -> tuple[float, float]:
    """The integrator's own error on an undamped linear mode: (relative frequency error
    [-], numerical growth rate [1/s]; negative: numerical damping).

    Generalized-α of Chung & Hulbert (J. Appl. Mech. 60, 1993) with α_m = (2ρ∞ - 1)/(ρ∞ + 1),
    α_f = ρ∞/(ρ∞ + 1), γ = 1/2 - α_m + α_f, β = (1 - α_m + α_f)²/4 (ρ∞ = 1: the
    trapezoidal rule), on ẍ + ω² x = 0 (:func:`trambogie.time_integration.step_accuracy`):
    the numerical frequency ω̄ = ω/(1 + ε_T) and growth rate σ̄ = ln|λ| / h.  For small ωh the
    frequency error is about -(ωh)²/12 (period elongation) and the numerical damping is of
    order (ωh)³ ω.  At 47 Hz: h = 5e-4 s, ρ∞ = 0.9: -0.18 % and -1e-4 1/s; h = 1e-3 s:
    -0.73 % and -5e-4 1/s (tests/test_bogie_speed_accuracy.py checks these against a
    simulated oscillator).
    """
    rho = 1.0 if integrator == "trapezoidal" else float(spectral_radius)
    acc = step_accuracy(frequency_hz, step_size, rho)
    return 1.0 / (1.0 + acc.period_error) - 1.0, acc.growth_rate_bias
