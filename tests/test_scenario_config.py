"""Scenario files: validation errors name key and file; --set routing; derived track."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import pytest

from trambogie.params import ParameterError, read_toml
from trambogie.resources import shipped_file
from trambogie.scenario import load_scenario
from trambogie.scenario.config import dump_toml

SCENARIO = shipped_file("scenarios", "curve_entry_r25_4ms")
MODEL = shipped_file("models", "tram_bogie_table1")  # the headline scenario's model


def _write(tmp_path: Path, text: str, name: str = "s.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def _variant(tmp_path: Path, old: str, new: str) -> Path:
    """The shipped scenario with one line changed, its model path made absolute."""
    text = SCENARIO.read_text().replace('"../models/tram_bogie_table1.toml"', f'"{MODEL}"')
    assert old in text
    return _write(tmp_path, text.replace(old, new, 1))


def test_shipped_scenario_and_curve_entry_timing():
    sc = load_scenario(SCENARIO)
    s = sc.settings
    assert (s.speed, s.radius, s.curve_entry_time) == (4.0, 25.0, 3.0)
    assert sc.contact.method == "polach"
    assert (sc.contact.mu0, sc.contact.A, sc.contact.B) == (0.35, 0.36, 0.7)
    # The leading axle, half a wheelbase ahead of the traction body that starts at
    # initial_track_s and runs at `speed`, reaches the curve entry exactly at
    # curve_entry_time; the trailing wheels start on the track.
    track = sc.track()
    wb, r = sc.model.wheelbase, sc.model.wheel_radius
    assert sc.initial_track_s == pytest.approx(0.5 * wb + r)
    lead_at_entry = sc.initial_track_s + 0.5 * wb + s.speed * s.curve_entry_time
    assert lead_at_entry == pytest.approx(track.curve_entry)
    assert track.straight_length == pytest.approx(12.0 + wb + r)
    assert sc.initial_track_s - 0.5 * wb == pytest.approx(r)  # trailing axle at s = r > 0
    assert track.radius == 25.0 and track.direction == "left"
    # the leading axle stays on the track until t_end
    assert sc.leading_axle_start + s.speed * s.t_end <= track.length


@pytest.mark.parametrize(
    "old, new, pattern",
    [
        ("speed = 4.0 ", "sped = 4.0 ", r"unknown parameter running.sped"),
        ("speed = 4.0 ", 'speed = "fast" ', r"parameter 'speed' must be number"),
        ("speed = 4.0 ", "speed = -4.0 ", r"parameter 'speed' = -4.0 m/s must be positive"),
        ("radius = 25.0 ", "", r"missing parameter 'radius' in table \[track\]"),
        ('curve_direction = "left"', 'curve_direction = "up"', r"'curve_direction' must be one"),
        ("mu0 = 0.35 ", "mu = 0.35 ", r"unknown parameter contact.mu"),
        ("A = 0.36 ", "A = 1.36 ", r"'A' = 1.36 - must be in \[0, 1\]"),
        ("kS = 1.0 ", "kS = 0.5 \nkA_ = 1", r"unknown parameter contact.kA_"),
        ("t_end = 8.0 ", "t_end = 4.0 ", r"'t_end' = 4.0 s is too short"),
        ("curve_length = 30.0 ", "curve_length = 10.0 ", r"'curve_length' = 10.0 m is too short"),
        ("output_period = 5.0e-4 ", "output_period = 2.0e-3 ", r"'f_max' .* above the Nyquist"),
        # 1.5 steps of the default ("fast") preset's 5e-4 s
        ("output_period = 5.0e-4 ", "output_period = 7.5e-4 ", r"whole multiple of step_size"),
    ],
)
def test_file_errors_name_key_and_file(tmp_path, old, new, pattern):
    path = _variant(tmp_path, old, new)
    with pytest.raises(ParameterError) as info:
        load_scenario(path)
    message = str(info.value)
    assert re.search(pattern, message), message
    assert str(path) in message


def test_model_path_relative_to_scenario_file_and_missing_model(tmp_path):
    (tmp_path / "models").mkdir()
    (tmp_path / "models" / "bogie.toml").write_text(MODEL.read_text())
    text = SCENARIO.read_text().replace("../models/tram_bogie_table1.toml", "models/bogie.toml")
    (tmp_path / "sub").mkdir()
    path = _write(tmp_path, text.replace("models/bogie.toml", "../models/bogie.toml"),
                  "sub/s.toml")
    assert load_scenario(path).model_path == (tmp_path / "models" / "bogie.toml").resolve()
    bad = _write(tmp_path, text.replace("models/bogie.toml", "models/nothing.toml"))
    with pytest.raises(ParameterError, match=r"s.toml: parameter 'model': model file "
                                             r"'models/nothing.toml' not found"):
        load_scenario(bad)


def test_overrides_are_routed_to_scenario_contact_and_model():
    sc = load_scenario(SCENARIO, ["axle_stiffness_scale=0.8", "A=0.2", "t_end=9",
                                  "contact.B=0.5", "solver.step_size=5e-5"])
    assert sc.model.axle_stiffness_scale == 0.8
    assert sc.contact.A == 0.2 and sc.contact.B == 0.5
    assert sc.settings.t_end == 9.0 and sc.settings.step_size == 5e-5
    assert sc.overrides[0] == "axle_stiffness_scale=0.8"
    # speed override keeps the leading axle's curve entry at curve_entry_time
    fast = load_scenario(SCENARIO, ["speed=5"])
    assert fast.track().curve_entry == pytest.approx(fast.leading_axle_start + 5.0 * 3.0)


@pytest.mark.parametrize(
    "override, pattern",
    [
        ("nonsense=1", r"--set nonsense: unknown parameter 'nonsense'.*scenario"),
        ("speed=abc", r"--set speed: parameter 'speed' must be number, got 'abc'"),
        ("A=1.5", r"--set A: parameter 'A' = 1.5 - must be in \[0, 1\]"),
        ("axle_stiffness_scale=-1", r"--set axle_stiffness_scale: parameter "
                                    r"'axle_stiffness_scale' = -1.0 - must be positive"),
        ("kA=0.5", r"parameter 'kS' = 1.0 must be <= 'kA' = 0.5"),  # Polach: kS <= kA
        ("speed", r"--set 'speed': expected NAME=VALUE"),
        ("track.A=0.2", r"--set track.A: unknown parameter 'track.A'"),
    ],
)
def test_bad_overrides_name_the_option(override, pattern):
    with pytest.raises(ParameterError, match=pattern):
        load_scenario(SCENARIO, [override])


def test_model_override_from_cli_is_relative_to_cwd(tmp_path, monkeypatch):
    (tmp_path / "m.toml").write_text(MODEL.read_text())
    monkeypatch.chdir(tmp_path)
    assert load_scenario(SCENARIO, ["model=m.toml"]).model_path == tmp_path / "m.toml"
    with pytest.raises(ParameterError, match=r"--set model: model file 'x.toml' not found"):
        load_scenario(SCENARIO, ["model=x.toml"])


def test_resolved_scenario_round_trips_through_toml(tmp_path):
    sc = load_scenario(SCENARIO, ["A=0.2", "axle_stiffness_scale=1.5"])
    tables = sc.resolved()
    path = _write(tmp_path, dump_toml(tables))
    assert read_toml(path) == tables
    again = load_scenario(path, ["axle_stiffness_scale=1.5"])
    assert again.name == sc.name and again.model_path == sc.model_path
    same = {"name": sc.name, "model": str(sc.model_path)}
    assert dataclasses.replace(again.settings, **same) == dataclasses.replace(sc.settings, **same)
    assert again.contact == sc.contact
    assert again.model == sc.model


def test_directory_instead_of_file(tmp_path):
    with pytest.raises(ParameterError, match="is a directory"):
        load_scenario(tmp_path)


@pytest.mark.parametrize(
    "variant, override",
    [("axle0.8", "axle_stiffness_scale=0.8"), ("axle1.5", "axle_stiffness_scale=1.5"),
     ("axle4", "axle_stiffness_scale=4"), ("A0.2", "A=0.2"), ("A0.46", "A=0.46")],
)
def test_variant_files_equal_baseline_with_override(variant, override):
    file_variant = load_scenario(SCENARIO.with_name(f"curve_entry_r25_4ms_{variant}.toml"))
    cli_variant = load_scenario(SCENARIO, [override])
    assert file_variant.model == cli_variant.model
    assert file_variant.contact == cli_variant.contact
    assert file_variant.track() == cli_variant.track()
    assert file_variant.name == f"curve_entry_r25_4ms_{variant}"


def test_extends_resolves_model_against_the_base_file(tmp_path):
    (tmp_path / "elsewhere").mkdir()
    derived = _write(tmp_path, f'extends = "{SCENARIO}"\n[solver]\nt_end = 9.0\n',
                     "elsewhere/v.toml")
    sc = load_scenario(derived, ["t_end=10"])
    assert sc.model_path == MODEL.resolve()
    assert sc.settings.t_end == 10.0 and sc.settings.speed == 4.0


@pytest.mark.parametrize(
    "text, pattern",
    [
        ('extends = "loop.toml"\n', r"makes a cycle"),
        ('extends = "none.toml"\n', r"'extends': file 'none.toml' not found"),
        ('extends = 3\n', r"'extends' must be string"),
        (f'extends = "{SCENARIO}"\n[model]\nmodel_overrides = ["nope=1"]\n',
         r"'model_overrides' entry 'nope=1': unknown model parameter 'nope'"),
        (f'extends = "{SCENARIO}"\n[model]\nmodel_overrides = ["axle_stiffness_scale=-2"]\n',
         r"parameter 'axle_stiffness_scale' = -2.0 - must be positive"),
        (f'extends = "{SCENARIO}"\n[running]\nsped = 3\n', r"loop.toml \(extends .*"
                                                           r"curve_entry_r25_4ms.toml\): "
                                                           r"unknown parameter running.sped"),
    ],
)
def test_extends_and_model_overrides_errors(tmp_path, text, pattern):
    path = _write(tmp_path, text, "loop.toml")
    with pytest.raises(ParameterError, match=pattern):
        load_scenario(path)
