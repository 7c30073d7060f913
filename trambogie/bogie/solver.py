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

An explicit ``step_size`` replaces the preset's step; the other keys of ``[solver]``
(``integrator``, ``spectral_radius``) apply to both presets.

This module does not import Exudyn at module level (the scenario layer reads the presets
without loading it).
"""

from __future__ import annotations

from dataclasses import dataclass, replace


from trambogie.time_integration import step_accuracy

ACCURACIES = ("fast", "reference")
INTEGRATORS = ("generalized_alpha", "trapezoidal")


@dataclass(frozen=True)
class SolverSettings:
    """Integrator and Newton settings of a run (SI units; Exudyn names in brackets).

    step_size : integrator step h [s].
    integrator : "generalized_alpha" or "trapezoidal" (Newmark, no numerical damping).
    spectral_radius : ρ∞ of the generalized-α method, 0..1 [generalizedAlpha.spectralRadius].
    relative_tolerance : Newton's residual reduction goal [newton.relativeTolerance].
    absolute_tolerance : Newton's absolute residual tolerance [N] (Exudyn divides the
        residual's 2-norm by the number of coordinates) [newton.absoluteTolerance].
    max_iterations : Newton iterations per step before the step is halved.
    modified_newton : keep the Jacobian over steps while Newton contracts fast enough.
    jacobian_every_step : a fresh Jacobian at every step [modifiedNewtonJacUpdatePerStep].
    minimum_step_factor : the smallest step as a fraction of ``step_size``; the step is
        halved only where Newton fails (a flange contact closing), then regrows.
    contractivity : modified Newton takes a new Jacobian when an iteration reduces the
        residual by less than this factor [newton.modifiedNewtonContractivity].
    axle_mesh : the axlebridges' beam mesh, "uniform" (``axle_elements`` of the model) or
        "attachments" (nodes at the hubs, primaries, mid-span and halfway between;
        :func:`trambogie.bogie.axlebridge.crossbeam_stations`).
    axle_model : "geometrically_exact" (Exudyn's SE(3) beam elements) or
        "floating_frame" (linear Timoshenko elements in a frame moving with the axle,
        compiled: :mod:`trambogie.bogie.axle_kernel`).
    accuracy : the preset's name ("reference", "fast"), for reports.
    """

    step_size: float
    integrator: str = "generalized_alpha"
    spectral_radius: float = 0.9
    relative_tolerance: float = 1e-8
    absolute_tolerance: float = 1e-2
    max_iterations: int = 12
    modified_newton: bool = True
    jacobian_every_step: bool = False
    minimum_step_factor: float = 1e-3
    contractivity: float = 0.5
    axle_mesh: str = "uniform"
    axle_model: str = "geometrically_exact"
    accuracy: str = "reference"

    @classmethod
    def preset(cls, accuracy: str, **overrides) -> SolverSettings:
        """The preset ``accuracy`` ("fast" | "reference") with some fields replaced."""
        if accuracy not in PRESETS:
            raise ValueError(f"solver: accuracy must be one of {', '.join(ACCURACIES)}, "
                             f"got {accuracy!r}")
        return replace(PRESETS[accuracy], **overrides)

    @classmethod
    def from_scenario(cls, settings) -> SolverSettings:
        """From a scenario's parameters (``accuracy``, ``step_size``, ``integrator``,
        ``spectral_radius`` of :class:`trambogie.scenario.config.ScenarioParams`)."""
        return cls.preset(settings.accuracy, step_size=settings.step_size,
                          integrator=settings.integrator,
                          spectral_radius=settings.spectral_radius)

    def as_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}

    def exudyn(self, start: float, end: float):
        """Exudyn ``SimulationSettings`` for a dynamic solution from ``start`` to ``end`` [s]
        (also used by the static solution and the linearisation)."""
        import exudyn as exu

        s = exu.SimulationSettings()
        ti = s.timeIntegration
        ti.startTime = start
        ti.endTime = end
        ti.numberOfSteps = max(1, int(round((end - start) / self.step_size)))
        ti.verboseMode = 0
        ti.adaptiveStep = True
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
        ti.generalizedAlpha.computeInitialAccelerations = True
        s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
        s.parallel.numberOfThreads = 1  # with Python user functions more threads are slower
        s.solution.file.write = False
        s.show.statistics = False
        return s


PRESETS = {
    "reference": SolverSettings(step_size=1e-4, accuracy="reference"),
    "fast": SolverSettings(step_size=5e-4, absolute_tolerance=1.0, contractivity=0.2,
                           axle_mesh="attachments", axle_model="floating_frame",
                           accuracy="fast"),
}
DEFAULT_ACCURACY = "fast"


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


def preset_step(accuracy: str) -> float:
    """The step [s] of a preset (for a scenario that does not set ``step_size``)."""
    return SolverSettings.preset(accuracy).step_size
