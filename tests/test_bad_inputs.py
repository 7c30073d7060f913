"""Bad inputs through the real CLI (issue 9, sections 2 and 3): every case exits with the
user-error code 2 and one line that names the offending parameter, option or file, and no
traceback; output sinks fail before the simulation starts.

Each case is one command line (in-process ``trambogie.cli.main``), ``mention`` the words
the message must contain.  The fuller sweep over every command (about 250 cases, classified
clear / traceback / silent / hang) is ``tools/bad_input_tally.py``.
"""

from __future__ import annotations

import socket
from pathlib import Path

import pytest

from trambogie.cli import main
from trambogie.params import SCENARIOS_DIR
from trambogie.resources import data_dir

SCENARIO = str(SCENARIOS_DIR / "curve_entry_r25_4ms.toml")
WHEEL = str(data_dir("profiles") / "generic_tram_wheel.prw")
# a detailed run that (wrongly accepted) would end after 0.16 s of simulated time
SHORT = ["--set", "curve_entry_time=0.05", "--set", "transient=0", "--set",
         "steady_window=0.05", "--set", "t_end=0.16"]
TABLE = ["contact", "table", "--wheel", "builtin:tram-wheel", "--rail", "builtin:grooved-rail",
         "--gauge", "1.435", "--back-to-back", "1.39", "--nominal-radius", "0.34",
         "--shift-from", "-0.004", "--shift-to", "0.004", "--shift-step", "0.002"]
CREEP = ["contact", "creep", "--a", "6e-3", "--b", "4e-3", "--fn", "35000"]
HERTZ = ["contact", "hertz", "--A", "1.515", "--B", "1.667", "--fn", "35000"]


def _table(**repl: str) -> list[str]:
    argv = list(TABLE)
    for opt, val in repl.items():
        flag = "--" + opt.replace("_", "-")
        argv[argv.index(flag) + 1] = val
    return argv


@pytest.fixture(scope="module")
def files(tmp_path_factory) -> dict[str, str]:
    root = tmp_path_factory.mktemp("bad_inputs")
    (root / "bin.dat").write_bytes(bytes(range(256)) * 8)
    (root / "adir").mkdir()
    (root / "afile").write_text("x\n")
    text = Path(WHEEL).read_text()
    (root / "metres.prw").write_text(_rescaled(text, 1e-3, None))
    (root / "mm_as_m.prw").write_text(_rescaled(text, 1.0, 1.0))
    return {"binary": str(root / "bin.dat"), "dir": str(root / "adir"),
            "file": str(root / "afile"), "metres": str(root / "metres.prw"),
            "mm_as_m": str(root / "mm_as_m.prw"), "root": str(root)}


def _rescaled(text: str, factor: float, units: float | None) -> str:
    """A SIMPACK profile with its points times ``factor`` (and units.len.f replaced)."""
    out, points = [], False
    for line in text.splitlines():
        key = line.strip()
        if key.startswith("point.begin") or key.startswith("point.end"):
            points = key.startswith("point.begin")
        elif points and key and not key.startswith("!"):
            line = "  ".join(f"{float(v) * factor:.9g}" for v in key.split()[:2])
        if units is not None and key.startswith("units.len.f"):
            line = f"units.len.f = {units:g}"
        out.append(line)
    return "\n".join(out) + "\n"


# (id, argv with {placeholders} for the files, words the message must name)
CASES = [
    # §3 tracebacks of the issue
    ("stability cA=1e300", ["minimal", "stability", "--set", "cA=1e300"], ["'cA'", "1e+300"]),
    ("model binary", ["minimal", "stability", "--model", "{binary}"], ["bin.dat", "UTF-8"]),
    ("model directory", ["minimal", "stability", "--model", "{dir}"], ["adir", "directory"]),
    ("creep grid 100000", [*CREEP, "--grid", "100000"], ["--grid", "100000"]),
    ("run poisson_ratio=0.6", ["run", SCENARIO, *SHORT, "--set", "poisson_ratio=0.6"],
     ["'poisson_ratio'", "0.5"]),
    ("figures minimal --out FILE", ["figures", "minimal", "--out", "{file}"], ["--out", "afile"]),
    # §3 silent or absurd results of the issue
    ("k2=0.01 above mu0 FN", ["minimal", "stability", "--set", "k2=0.01"],
     ["'k2'", "friction limit"]),
    ("l=1e-9", ["minimal", "stability", "--set", "l=1e-9"], ["'l'", "outside"]),
    ("output step below step", ["minimal", "simulate", "--duration", "2", "--output-step", "1e-6"],
     ["'output_step'", "step"]),
    ("output step not a multiple", ["minimal", "simulate", "--duration", "2", "--output-step",
                                    "1.2e-4"], ["'output_step'", "multiple"]),
    ("hertz fn 1e30", [*HERTZ, "--fn", "1e30"], ["--fn", "Hertz"]),
    ("back-to-back above gauge", _table(back_to_back="1.50"), ["--back-to-back", "--gauge"]),
    ("shifts off the rails", _table(shift_from="-0.5", shift_to="0.5", shift_step="0.5"),
     ["shift", "no contact"]),
    ("run 10 ms step", ["run", SCENARIO, *SHORT, "--set", "step_size=0.01", "--set",
                        "output_period=0.01", "--set", "f_max=40"], ["'step_size'", "resolve"]),
    ("modes fmax 0", ["modes", SCENARIO, "--fmax", "0"], ["--fmax"]),
    ("profile metres declared mm", _table(wheel="{metres}"), ["metres.prw", "metres read as"]),
    ("profile mm declared metres", _table(wheel="{mm_as_m}"), ["mm_as_m.prw", "millimetres read"]),
    ("simulate duration 100000", ["minimal", "simulate", "--duration", "100000"],
     ["'duration'", "samples"]),
    # more of the same kinds
    ("mA tiny", ["minimal", "stability", "--set", "mA=1e-30"], ["'mA'"]),
    ("k1 above mu0", ["minimal", "stability", "--set", "k1=0.4"], ["'k1'", "friction limit"]),
    ("map n huge", ["minimal", "map", "--n", "100000"], ["--n"]),
    ("rootlocus n huge", ["minimal", "rootlocus", "--n", "100000000"], ["--n"]),
    ("map out under file", ["minimal", "map", "--n", "5", "--out", "{file}/m.npz"], ["--out"]),
    ("polygon diameter", ["minimal", "polygon", "--diameter", "50"], ["--diameter"]),
    ("polygon speed nan", ["minimal", "polygon", "--speed-kmh", "nan", "10"], ["--speed-kmh"]),
    ("creep semi-axis 1 m", [*CREEP, "--a", "1"], ["--a"]),
    ("creep kS > kA", [*CREEP, "--method", "polach", "--kA", "0.5", "--kS", "1"], ["--kS"]),
    ("creep G huge", [*CREEP, "--G", "1e30"], ["--G"]),
    ("table nominal radius", _table(nominal_radius="0.01"), ["--nominal-radius"]),
    ("table wheel binary", _table(wheel="{binary}"), ["bin.dat"]),
    ("table wheel directory", _table(wheel="{dir}"), ["adir", "directory"]),
    ("table builtin typo", _table(wheel="builtin:nosuch"), ["builtin:nosuch"]),
    ("table out /proc", [*TABLE, "--out", "/proc/tb/t.csv"], ["--out"]),
    ("run binary scenario", ["run", "{binary}"], ["bin.dat"]),
    ("run axle_poisson_ratio", ["run", SCENARIO, *SHORT, "--set", "axlebridge.poisson_ratio=0.7"],
     ["--set axlebridge.poisson_ratio", "'poisson_ratio'"]),
    ("run --model missing", ["run", SCENARIO, *SHORT, "--model", "nosuch.toml"], ["nosuch.toml"]),
    ("run --duration 0", ["run", SCENARIO, "--duration", "0"], ["--duration"]),
    ("run --duration with t_end", ["run", SCENARIO, "--duration", "1", "--set", "t_end=2"],
     ["--duration", "t_end"]),
    ("run --duration too long for the curve", ["run", SCENARIO, "--duration", "1e6"],
     ["--duration", "curve_length"]),
    ("modes settle", ["modes", SCENARIO, "--settle", "1e6"], ["--settle"]),
    ("figures missing results", ["figures", "{root}/nosuch", "--out", "{root}/f"], ["nosuch"]),
    ("log without a sink", ["log", "{dir}"], ["--rrd"]),
    ("log not a results dir", ["log", "{dir}", "--rrd", "{root}/l.rrd"], ["adir"]),
]


def _fill(argv: list[str], files: dict[str, str]) -> list[str]:
    return [a.format(**files) for a in argv]


@pytest.mark.parametrize("argv, mention", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input_is_one_clear_line(files, capsys, argv, mention):
    assert main(_fill(argv, files)) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "internal error" not in err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("trambogie: error: "), err
    for word in mention:
        assert word in lines[0], (word, lines[0])


def test_t_end_at_the_analysis_minimum_is_accepted(capsys):
    # 0.05 + 0 + 2 x 0.15 is 0.35000000000000003 in floating point: refused before
    assert main(["run", "--list-parameters", SCENARIO, "--set", "curve_entry_time=0.05",
                 "--set", "transient=0", "--set", "steady_window=0.15", "--set",
                 "t_end=0.35"]) == 0


# ---- §2: every output is checked before the simulation starts --------------------------


def _dead_address() -> str:
    """host:port where nothing listens (a port just released by the OS)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    return f"127.0.0.1:{port}"


SINKS = [
    ("rrd under /proc", ["--rrd", "/proc/tb/x.rrd"], ["--rrd"]),
    ("rrd is a directory", ["--rrd", "{dir}"], ["--rrd", "directory"]),
    ("rrd under a file", ["--rrd", "{file}/x.rrd"], ["--rrd", "afile"]),
    ("connect dead address", ["--connect", "{dead}"], ["--connect", "no Rerun viewer"]),
    ("connect malformed", ["--connect", "nohost:"], ["--connect", "HOST:PORT"]),
    ("rerun without display", ["--rerun"], ["--rerun", "display"]),
]


@pytest.mark.parametrize("command", ["run", "minimal"])
@pytest.mark.parametrize("sink, mention", [s[1:] for s in SINKS], ids=[s[0] for s in SINKS])
def test_sinks_fail_before_the_run(files, capsys, monkeypatch, tmp_path, command, sink, mention):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    out = tmp_path / "results"
    head = (["run", SCENARIO, *SHORT] if command == "run"
            else ["minimal", "simulate", "--duration", "2"])
    argv = [*head, "--out", str(out), *_fill(sink, {**files, "dead": _dead_address()})]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    for word in mention:
        assert word in err, (word, err)
    # nothing was simulated: no results were written
    assert not (out / "summary.json").exists()


@pytest.mark.parametrize("where", ["{file}/r", "/proc/tb/r"])
def test_results_directory_fails_before_the_run(files, capsys, where):
    assert main(["run", SCENARIO, *SHORT, "--out", where.format(**files)]) == 2
    assert "--out" in capsys.readouterr().err


@pytest.mark.parametrize("command", [["minimal", "bifurcation"], ["minimal", "bifurcation2"]])
def test_bifurcation_output_fails_before_the_continuation(files, capsys, command):
    # checked before the (seconds-long) continuation: nothing is computed or written
    assert main([*command, "--out", "{file}/r".format(**files)]) == 2
    err = capsys.readouterr().err
    assert "--out" in err and "is a file" in err and "Traceback" not in err


def test_log_makes_the_recording_of_saved_results(tmp_path, capsys):
    # `trambogie log DIR --rrd FILE` gives the recording `minimal simulate --rrd` gives
    # (the same logger on the same saved results): the same entities, the same ẏ_R
    from test_viz_rerun import read_rrd, scalars

    out, direct, later = tmp_path / "run", tmp_path / "direct.rrd", tmp_path / "later.rrd"
    assert main(["minimal", "simulate", "--duration", "2", "--out", str(out),
                 "--rrd", str(direct)]) == 0
    assert main(["log", str(out), "--rrd", str(later)]) == 0
    assert f"logged to recording {later}" in capsys.readouterr().out
    a, b = read_rrd(direct), read_rrd(later)
    assert set(a) == set(b)
    ta, _, va = scalars(a, "/plots/vRc/measured")
    tb, _, vb = scalars(b, "/plots/vRc/measured")
    assert list(ta) == list(tb) and list(va) == list(vb)


def test_log_of_a_detailed_run(tmp_path, capsys):
    from test_viz_rerun import read_rrd, write_kinematic_run

    run = write_kinematic_run(tmp_path / "detailed")
    rrd = tmp_path / "d.rrd"
    assert main(["log", str(run), "--rrd", str(rrd), "--exaggeration", "10"]) == 0
    rec = read_rrd(rrd)
    assert "/plots/vRc/measured" in rec and "/plots/aoa/bogie1.axle1" in rec
    assert main(["log", str(run), "--rrd", str(rrd), "--exaggeration", "-1"]) == 2
    assert "--exaggeration" in capsys.readouterr().err


def test_a_bug_of_ours_is_one_internal_error_line(monkeypatch, capsys):
    # anything that is not the user's error: one line naming the exception, exit 3, and the
    # traceback on demand (TRAMBOGIE_DEBUG); the tally counts these as tracebacks
    import trambogie.commands.minimal as cmd

    def broken(args):
        raise RuntimeError("solver state lost\nsecond line")

    monkeypatch.setattr(cmd, "run_energy", broken)
    monkeypatch.delenv("TRAMBOGIE_DEBUG", raising=False)
    assert main(["minimal", "energy"]) == 3
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "internal error: RuntimeError: solver state lost" in err
    monkeypatch.setenv("TRAMBOGIE_DEBUG", "1")
    with pytest.raises(RuntimeError, match="solver state lost"):
        main(["minimal", "energy"])
