"""Solver settings as data (issue 12): every setting a key of ``[solver]``, none hard-coded.

What is checked: the presets' values (a regression of the figures issue 11 measured and
chose, design-marked), that a key given explicitly replaces the preset's value, that every
key reaches Exudyn's ``SimulationSettings`` field it names, that a bad value is one error
naming the key, that ``--list-parameters`` and the resolved scenario carry every key (the
resolved file repeats the run's settings), and that the static solution uses its own keys.
"""

from __future__ import annotations

import dataclasses

import pytest

from trambogie.bogie.solver import PRESETS, SolverSettings, SolverTable
from trambogie.cli import main
from trambogie.params import ParameterError
from trambogie.scenario import load_scenario
from trambogie.scenario.config import dump_toml

SCENARIO = "curve_entry_r25_4ms"
KEYS = [f.name for f in dataclasses.fields(SolverTable)]


@pytest.mark.design
def test_presets_are_the_settings_issue_11_chose():
    # design/regression: the figures of solver.py's docstring (measured in issue 11)
    fast, ref = SolverSettings.preset("fast"), SolverSettings.preset("reference")
    assert (fast.step_size, fast.absolute_tolerance, fast.contractivity, fast.axle_mesh,
            fast.axle_model) == (5e-4, 1.0, 0.2, "attachments", "floating_frame")
    assert (ref.step_size, ref.absolute_tolerance, ref.contractivity, ref.axle_mesh,
            ref.axle_model) == (1e-4, 1e-2, 0.5, "uniform", "geometrically_exact")
    for s in (fast, ref):
        assert (s.integrator, s.spectral_radius, s.relative_tolerance, s.max_iterations,
                s.modified_newton, s.jacobian_every_step, s.minimum_step_factor,
                s.adaptive_step, s.linear_solver, s.threads) == (
            "generalized_alpha", 0.9, 1e-8, 12, True, False, 1e-3, True, "sparse", 1)
        assert (s.static_load_steps, s.static_relative_tolerance, s.static_absolute_tolerance,
                s.static_max_iterations) == (10, 1e-10, 1e-4, 50)


def test_the_scenario_default_is_the_fast_preset_and_an_explicit_key_wins():
    sc = load_scenario(SCENARIO)
    assert SolverSettings.from_scenario(sc.settings) == SolverSettings.preset("fast")
    ref = load_scenario(SCENARIO, ["accuracy=reference"]).settings
    assert SolverSettings.from_scenario(ref) == SolverSettings.preset("reference")
    # an explicit value replaces the preset's, whatever the preset
    for accuracy in PRESETS:
        s = load_scenario(SCENARIO, [f"accuracy={accuracy}", "solver.absolute_tolerance=0.5",
                                     "solver.axle_mesh=uniform", "solver.contractivity=0.3"]
                          ).settings
        assert (s.absolute_tolerance, s.axle_mesh, s.contractivity) == (0.5, "uniform", 0.3)
        assert s.step_size == PRESETS[accuracy]["step_size"]


def test_every_key_reaches_its_exudyn_setting():
    s = SolverSettings.preset(
        "reference", step_size=2e-4, integrator="generalized_alpha", spectral_radius=0.7,
        relative_tolerance=1e-7, absolute_tolerance=0.3, max_iterations=7,
        modified_newton=False, jacobian_every_step=True, contractivity=0.4,
        adaptive_step=False, minimum_step_factor=0.01, linear_solver="dense", threads=2,
        static_load_steps=4, static_relative_tolerance=1e-9, static_absolute_tolerance=1e-3,
        static_max_iterations=30)
    import exudyn as exu
    e = s.exudyn(0.1, 0.3)
    ti, newton = e.timeIntegration, e.timeIntegration.newton
    assert (ti.startTime, ti.endTime, ti.numberOfSteps) == (0.1, 0.3, 1000)
    assert ti.generalizedAlpha.spectralRadius == 0.7
    assert (newton.relativeTolerance, newton.absoluteTolerance, newton.maxIterations) == (
        1e-7, 0.3, 7)
    assert (newton.useModifiedNewton, newton.modifiedNewtonJacUpdatePerStep) == (False, True)
    assert newton.modifiedNewtonContractivity == 0.4
    assert (ti.adaptiveStep, ti.minimumStepSize) == (False, pytest.approx(2e-6))
    assert e.linearSolver.solverType == exu.LinearSolverType.EigenDense
    assert e.parallel.numberOfThreads == 2
    static = s.static_exudyn(0.0).staticSolver
    assert (static.numberOfLoadSteps, static.newton.relativeTolerance,
            static.newton.absoluteTolerance, static.newton.maxIterations) == (4, 1e-9, 1e-3, 30)
    # the trapezoidal rule is generalized-alpha without numerical damping
    trap = SolverSettings.preset("fast", integrator="trapezoidal", spectral_radius=0.5)
    assert trap.exudyn(0.0, 1.0).timeIntegration.generalizedAlpha.spectralRadius == 1.0


@pytest.mark.parametrize("setting, key", [
    ("solver.max_iterations=0", "max_iterations"),
    ("solver.static_load_steps=2.5", "static_load_steps"),
    ("solver.contractivity=1.5", "contractivity"),
    ("solver.relative_tolerance=-1e-8", "relative_tolerance"),
    ("solver.static_absolute_tolerance=0", "static_absolute_tolerance"),
    ("solver.linear_solver=lu", "linear_solver"),
    ("solver.modified_newton=1", "modified_newton"),
    ("solver.axle_model=rigid", "axle_model"),
    ("solver.threads=0", "threads"),
    ("solver.minimum_step_factor=2", "minimum_step_factor"),
])
def test_a_bad_value_is_one_error_naming_the_key(setting, key):
    with pytest.raises(ParameterError) as err:
        load_scenario(SCENARIO, [setting])
    message = str(err.value)
    assert f"'{key}'" in message and "\n" not in message


def test_a_bad_value_in_code_is_an_error_naming_the_key():
    with pytest.raises(ParameterError, match="'max_iterations'"):
        SolverSettings.preset("fast", max_iterations=-3)
    with pytest.raises(ParameterError, match="'accuracy'"):
        SolverSettings.preset("exact")


def test_list_parameters_shows_every_solver_key(capsys):
    assert main(["run", SCENARIO, "--list-parameters"]) == 0
    listed = capsys.readouterr().out
    for key in KEYS:
        assert f"solver.{key} " in listed, key


def test_the_resolved_scenario_repeats_the_solver_settings(tmp_path):
    sc = load_scenario(SCENARIO, ["solver.max_iterations=9", "accuracy=reference"])
    tables = sc.resolved()
    assert set(KEYS) <= set(tables["solver"])
    path = tmp_path / "scenario.toml"
    path.write_text(dump_toml(tables))
    again = load_scenario(path)
    assert SolverSettings.from_scenario(again.settings) == SolverSettings.from_scenario(sc.settings)


def test_the_static_solution_uses_its_own_settings():
    # one load step of one Newton iteration cannot find the equilibrium from the assembled,
    # unloaded state (the wheels carry 35 kN each): a hard-coded setting would pass
    from trambogie.bogie.model import SolverDiverged
    from trambogie.scenario.runner import build_model
    sc = load_scenario(SCENARIO, ["solver.static_load_steps=1", "solver.static_max_iterations=1"])
    model = build_model(sc)
    with pytest.raises(SolverDiverged, match="static equilibrium did not converge"):
        model.static_equilibrium()
