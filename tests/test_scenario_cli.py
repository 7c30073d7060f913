"""``trambogie run``: bad input gives one line naming key and file, exit code 2."""

from __future__ import annotations

import json

import pytest

from trambogie.bogie.modes import LABEL_RIM, LABEL_WHEELSET
from trambogie.cli import build_parser, main
from trambogie.resources import shipped_file

SCENARIO = str(shipped_file("scenarios", "curve_entry_r25_4ms"))


@pytest.mark.parametrize(
    "argv, expected",
    [
        (["--set", "foo=1"], "--set foo: unknown parameter 'foo'"),
        (["--set", "A=2"], "--set A: parameter 'A' = 2.0 - must be in [0, 1]"),
        (["--set", "axle_stiffness_scale=abc"], "--set axle_stiffness_scale: parameter "
                                                "'axle_stiffness_scale' must be number"),
        (["--set", "t_end=1"], "parameter 't_end' = 1.0 s is too short"),
    ],
)
def test_bad_input_is_one_line_exit_2(capsys, argv, expected):
    assert main(["run", SCENARIO, *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("trambogie: error: ")
    assert expected in err
    assert "Traceback" not in err


def test_unknown_key_in_file_names_key_and_file(tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(open(SCENARIO).read().replace("[running]", "[running]\nspeeed = 3.0"))
    assert main(["run", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}: unknown parameter running.speeed" in err


def test_missing_file_and_directory(tmp_path, capsys):
    assert main(["run", str(tmp_path / "none.toml")]) == 2
    assert "none.toml: file not found" in capsys.readouterr().err
    assert main(["run", str(tmp_path)]) == 2
    assert "is a directory" in capsys.readouterr().err


def test_run_parser_options():
    args = build_parser().parse_args(["run", SCENARIO, "--set", "A=0.2", "--set", "B=0.5",
                                      "--out", "x", "--json", "--rrd", "r.rrd"])
    assert args.overrides == ["A=0.2", "B=0.5"]
    assert (args.out, args.json, args.rrd, args.rerun) == ("x", True, "r.rrd", False)


def test_list_parameters_shows_all_three_sets_with_values(capsys):
    assert main(["run", SCENARIO, "--list-parameters", "--set", "A=0.2", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    by_name = {(r["set"], r["name"]): r for r in rows}
    assert by_name[("contact", "A")]["value"] == 0.2
    assert by_name[("scenario", "speed")]["unit"] == "m/s"
    assert ("model", "axle_stiffness_scale") in by_name


def test_scenario_required(capsys):
    assert main(["run"]) == 2
    err = capsys.readouterr().err
    assert "SCENARIO is required" in err and "trambogie list scenarios" in err


def test_run_end_to_end_json_and_rrd(tmp_path, capsys):
    # A 30 ms run (entry at 10 ms) through the real model: the results directory, the JSON
    # summary on stdout (nothing else there) and a Rerun recording.
    pytest.importorskip("trambogie.bogie.model")
    out, rrd = tmp_path / "res", tmp_path / "run.rrd"
    argv = ["run", SCENARIO, "--out", str(out), "--json", "--rrd", str(rrd),
            "--set", "curve_entry_time=0.01", "--set", "transient=0", "--set",
            "steady_window=0.01", "--set", "t_end=0.03", "--set", "f_max=200"]
    assert main(argv) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["status"] == "completed"
    assert summary["simulated_time_s"] == pytest.approx(0.03, abs=1e-6)
    assert summary["scenario"]["overrides"][0] == "curve_entry_time=0.01"
    for name in ("timeseries.npz", "summary.json", "scenario.toml", "model.toml"):
        assert (out / name).is_file()
    assert rrd.is_file() and rrd.stat().st_size > 0


@pytest.mark.design
def test_modes_budget_json_labels_agree_with_the_contact_modes(capsys):
    # `trambogie modes --budget --json`: the labelled modes (ranked by their share of the
    # inner rim's lateral receptance, trambogie.bogie.modes) and the contact-point modes
    # (smallest modal mass at the inner contact, trambogie.bogie.crosscheck) are chosen by
    # two different rules; both must find the same curve modes, and the minimal model's
    # reference must be Table 1's (48.35 / 118.27 Hz, trambogie minimal stability).  Design:
    # the labels' agreement is a consistency check, but the reference figures are this
    # code's previously computed ones.
    assert main(["modes", SCENARIO, "--budget", "--json", "--settle", "0.3"]) == 0
    out = json.loads(capsys.readouterr().out)
    labelled = {m["label"]: m for m in out["curve"] if m["label"]}
    assert set(labelled) == {LABEL_WHEELSET, LABEL_RIM}
    contact = out["contact_modes"]
    for label, key in ((LABEL_WHEELSET, "axle"), (LABEL_RIM, "rim")):
        assert contact[key]["frequency_hz"] == pytest.approx(labelled[label]["frequency_hz"],
                                                             rel=1e-9)
        assert contact[key]["damping_budget"]["contact_bogie1.axle1.left"] < 0  # inner wheel
    assert out["minimal_contact_modes"]["axle"]["frequency_hz"] == pytest.approx(48.35, abs=0.01)
    assert out["minimal_contact_modes"]["rim"]["frequency_hz"] == pytest.approx(118.27, abs=0.01)
