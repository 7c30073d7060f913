"""Shipped data (trambogie/resources.py): one copy of each file, package data that points at
it, and every way of naming it - by path, by name from any directory, a local file winning.

The built wheel itself is installed into a fresh virtual environment and run from outside
the source tree by CI (.ci/run); here the same resolution is checked in-process, and
pyproject's package-data globs against the files that exist.
"""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import pytest

import trambogie
from trambogie import resources
from trambogie.cli import main
from trambogie.contact.profiles import read_profile
from trambogie.minimal.params import load_minimal
from trambogie.params import MODELS_DIR, SCENARIOS_DIR, ParameterError
from trambogie.scenario import load_scenario

PACKAGE = Path(trambogie.__file__).resolve().parent
PYPROJECT = PACKAGE.parent / "pyproject.toml"


@pytest.fixture
def elsewhere(tmp_path, monkeypatch):
    """Work from a directory that is not the source tree."""
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_the_data_lives_inside_the_package_once():
    root = resources.data_root()
    assert root == PACKAGE / "data"
    assert MODELS_DIR == root / "models" and SCENARIOS_DIR == root / "scenarios"
    assert set(resources.names("models")) >= {"minimal_baseline", "tram_bogie_generic"}
    assert "curve_entry_r25_4ms" in resources.names("scenarios")
    assert set(resources.names("profiles")) >= {"MBench_S1002_v3.prw", "MBench_UIC60_v3.prr",
                                                 "generic_tram_wheel.prw",
                                                 "generic_grooved_rail.prr"}
    if PYPROJECT.is_file():  # a source tree: no second copy of the old top-level folders
        for old in ("models", "scenarios"):
            assert not (PACKAGE.parent / old).exists(), old


@pytest.mark.skipif(not PYPROJECT.is_file(), reason="an installed copy has no pyproject.toml")
def test_package_data_globs_cover_every_shipped_file():
    globs = tomllib.loads(PYPROJECT.read_text())["tool"]["setuptools"]["package-data"]["trambogie"]
    covered = {p for g in globs for p in PACKAGE.glob(g) if p.is_file()}
    shipped = {p for p in (PACKAGE / "data").rglob("*")
               if p.is_file() and "__pycache__" not in p.parts}
    assert shipped <= covered, sorted(str(p.relative_to(PACKAGE)) for p in shipped - covered)
    for g in globs:
        assert list(PACKAGE.glob(g)), f"package-data pattern {g!r} matches nothing"


def test_benchmark_profiles_carry_their_licence_and_source():
    folder = resources.data_dir("profiles")
    licence = (folder / "LICENSE-CONTACT-Apache-2.0.md").read_text()
    assert "Apache License" in licence and "Version 2.0" in licence
    readme = (folder / "README.md").read_text()
    for fact in ("MBench_S1002_v3.prw", "Apache License 2.0", "github.com/eve70a/CONTACT",
                 "Vollebregt"):
        assert fact in readme, fact


def test_names_resolve_from_any_directory(elsewhere):
    sc = load_scenario("curve_entry_r25_4ms_A0.2")  # a variant: extends its base file
    assert sc.path == SCENARIOS_DIR / "curve_entry_r25_4ms_A0.2.toml"
    assert sc.model_path == (MODELS_DIR / "tram_bogie_table1.toml").resolve()
    assert sc.contact.A == 0.2
    assert load_minimal("minimal_baseline") == load_minimal()
    assert read_profile("MBench_S1002_v3.prw").kind == "wheel"
    assert read_profile("MBench_UIC60_v3").kind == "rail"  # the extension may be left off


def test_a_file_in_the_working_directory_wins(elsewhere):
    text = (SCENARIOS_DIR / "curve_entry_r25_4ms.toml").read_text()
    assert '"../models/tram_bogie_table1.toml"' in text
    # a user's own copy: its model given by name, since ../models is not beside it
    mine = text.replace('"../models/tram_bogie_table1.toml"', '"tram_bogie_table1"')
    (elsewhere / "curve_entry_r25_4ms").write_text(mine.replace("speed = 4.0 ", "speed = 3.0 "))
    sc = load_scenario("curve_entry_r25_4ms")
    assert sc.path == Path("curve_entry_r25_4ms") and sc.settings.speed == 3.0
    assert sc.model_path == (MODELS_DIR / "tram_bogie_table1.toml").resolve()
    # a variant of a shipped scenario, extending it by name
    (elsewhere / "slow.toml").write_text('extends = "curve_entry_r25_4ms_quick"\n'
                                         "[running]\nspeed = 2.0\n")
    slow = load_scenario("slow.toml")
    assert slow.settings.speed == 2.0 and slow.settings.curve_entry_time == 1.0


def test_unknown_names_list_what_is_shipped(elsewhere):
    with pytest.raises(ParameterError, match=r"nonesuch: file not found .*curve_entry_r25_4ms"):
        load_scenario("nonesuch")
    with pytest.raises(ParameterError, match=r"no shipped model file .*minimal_baseline"):
        load_minimal("no_such_model")
    # a path (with a directory part) is only ever a path
    with pytest.raises(ParameterError, match="not found"):
        load_scenario("scenarios/curve_entry_r25_4ms.toml")
    with pytest.raises(ParameterError, match="not found"):
        read_profile("profiles/MBench_S1002_v3.prw")


def test_cli_by_name_and_list(elsewhere, capsys):
    assert main(["list", "--json"]) == 0
    listing = json.loads(capsys.readouterr().out)
    assert set(listing) == {"models", "scenarios", "sweeps", "profiles"}
    assert "curving_map" in {r["name"] for r in listing["sweeps"]}
    rows = {r["name"]: r for r in listing["scenarios"]}
    assert rows["curve_entry_r25_4ms"]["path"] == str(SCENARIOS_DIR / "curve_entry_r25_4ms.toml")
    assert "R = 25 m" in rows["curve_entry_r25_4ms"]["description"]
    assert main(["list", "profiles"]) == 0
    assert "MBench_S1002_v3.prw" in capsys.readouterr().out
    assert main(["minimal", "stability", "--model", "minimal_baseline", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["unstable"] is True
    assert main(["run", "--list-parameters", "curve_entry_r25_4ms_axle1.5", "--json"]) == 0
    values = {(r["set"], r["name"]): r.get("value") for r in json.loads(capsys.readouterr().out)}
    assert values[("model", "axle_stiffness_scale")] == 1.5
    assert main(["run", "nonesuch"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "trambogie list scenarios" in err


def test_readme_contact_table_example_runs_by_name(elsewhere, capsys):
    """The README's S1002/UIC60 table, with the shipped profiles given by name."""
    argv = ["contact", "table", "--wheel", "MBench_S1002_v3.prw", "--flange-back", "-0.070",
            "--rail", "MBench_UIC60_v3.prr", "--gauge", "1.435", "--back-to-back", "1.360",
            "--nominal-radius", "0.46", "--shift-from", "-0.01", "--shift-to", "0.01",
            "--shift-step", "0.0005", "--conicity-amplitude", "0.003", "--json"]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["shifts"]) == 41
    # mirror symmetry of the rigid wheelset: Δr(-y) = -Δr(y) (profiles and placement are
    # mirror images; the root finding converges to 1e-12 in roll)
    dr = [s["rolling_radius_difference"] for s in out["shifts"]]
    assert dr == pytest.approx([-d for d in dr[::-1]], abs=1e-9)
