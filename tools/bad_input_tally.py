"""Bad-input tally: run a broad set of bad inputs through the real ``trambogie`` CLI.

Every case is one command line (a subprocess, the ``trambogie`` of the active Python
environment and ``PYTHONPATH``) with what a user should get:

- ``error``: a non-zero exit and an error message that names every word of ``mention``
  (case-insensitive; ``a|b`` accepts either), no traceback;
- ``flag``: any exit, but the output (stdout or stderr) says ``mention`` - a warning, a
  note, "at rest" - instead of a silently absurd number;
- ``accept``: a valid input the command must accept (exit 0).

Each case is classified as

- ``clear``: as expected;
- ``unclear``: refused, but the message does not name the parameter, file or option;
- ``traceback``: a Python traceback (or "internal error") reached the user;
- ``silent``: exit 0 without the expected error or flag (a silently wrong result);
- ``hang``: no answer within the case's timeout;
- ``late``: the right error, but only after the simulation ran (``fast`` cases must fail
  within ``FAST_S`` seconds: output sinks are checked before a run starts);
- ``absent``: the command or option does not exist in this version.

Usage::

    python tools/bad_input_tally.py                 # all cases, a table and the tally
    python tools/bad_input_tally.py --only contact  # cases whose id contains "contact"
    python tools/bad_input_tally.py --json tally.json

Run it against another checkout by pointing ``PYTHONPATH`` at that tree.  The fixtures
(binary file, directory, damaged results, a minimal and a derailed detailed run, profile
files in the wrong units) are made in a temporary directory with the CLI itself.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
DATA = REPO / "trambogie" / "data"
SCEN = str(DATA / "scenarios" / "curve_entry_r25_4ms.toml")
QUICK = str(DATA / "scenarios" / "curve_entry_r25_4ms_quick.toml")
# a detailed run short enough that a case which (wrongly) passes the checks ends in seconds
SHORT = ["--set", "curve_entry_time=0.05", "--set", "transient=0", "--set", "steady_window=0.05",
         "--set", "t_end=0.16"]
FAST_S = 20.0  # s: a sink or parameter error must come before the simulation
DEFAULT_TIMEOUT = 120.0
DEAD = "127.0.0.1:9"  # discard port: nothing listens there
CLASSES = ("clear", "unclear", "traceback", "silent", "hang", "late", "absent")


@dataclass
class Case:
    id: str
    argv: list[str]
    expect: str = "error"  # error | flag | accept
    mention: tuple[str, ...] = ()
    fast: bool = False
    timeout: float = DEFAULT_TIMEOUT


def _cases(fx: dict[str, str]) -> list[Case]:
    """All cases; ``fx`` maps fixture names to paths."""
    c: list[Case] = []

    def add(id_, argv, expect="error", mention=(), fast=False, timeout=DEFAULT_TIMEOUT):
        c.append(Case(id_, list(argv), expect, tuple(mention), fast, timeout))

    # ---- minimal: parameters (every subcommand shares load_minimal) ----------------------
    for sub in ("stability", "energy", "rootlocus", "polach-fit"):
        add(f"minimal {sub} --set cA=abc", ["minimal", sub, "--set", "cA=abc"], mention=["cA"])
        add(f"minimal {sub} --set cA=-1", ["minimal", sub, "--set", "cA=-1"], mention=["cA"])
        add(f"minimal {sub} --set cA=nan", ["minimal", sub, "--set", "cA=nan"], mention=["cA"])
        add(f"minimal {sub} --set cA=1e300", ["minimal", sub, "--set", "cA=1e300"],
            mention=["cA"])
        add(f"minimal {sub} --model BINARY", ["minimal", sub, "--model", fx["binary"]],
            mention=["bin.dat"])
        add(f"minimal {sub} --model DIR", ["minimal", sub, "--model", fx["dir"]],
            mention=["adir"])
    for item, key in (("cA=inf", "cA"), ("cA=0", "cA"), ("mA=1e-30", "mA"), ("l=1e-9", "l"),
                      ("l=1e9", "l"), ("gamma=0.6", "gamma"), ("k2=0.01", "k2"),
                      ("A=2", "A"), ("mu0=-1", "mu0"), ("FN=0", "FN"), ("dA=0", "dA"),
                      ("kS=2", "kS"), ("v_outer=1e9", "v_outer"), ("rC=1", "rC"),
                      ("k1=0.9", "k1"), ("a=10", "a"), ("nosuch=1", "nosuch")):
        add(f"minimal stability --set {item}", ["minimal", "stability", "--set", item],
            mention=[key])
    add("minimal stability --set cA", ["minimal", "stability", "--set", "cA"], mention=["cA"])
    add("minimal stability --model MISSING", ["minimal", "stability", "--model", "nosuch.toml"],
        mention=["nosuch.toml"])
    add("minimal stability --model EMPTY", ["minimal", "stability", "--model", fx["empty"]],
        mention=["empty.toml"])
    add("minimal stability --model BADTOML", ["minimal", "stability", "--model", fx["badtoml"]],
        mention=["bad.toml"])
    add("minimal stability --model PNG", ["minimal", "stability", "--model", fx["png"]],
        mention=["image.png"])
    add("minimal stability --law foo", ["minimal", "stability", "--law", "foo"],
        mention=["--law"])
    # map, rootlocus sizes and outputs
    for n in ("1", "-5", "abc", "100000"):
        add(f"minimal map --n {n}", ["minimal", "map", "--n", n], mention=["--n"], fast=True)
    add("minimal rootlocus --n 0", ["minimal", "rootlocus", "--n", "0"], mention=["--n"])
    add("minimal rootlocus --n 100000000", ["minimal", "rootlocus", "--n", "100000000"],
        mention=["--n"], fast=True)
    add("minimal map --out UNDER_FILE", ["minimal", "map", "--n", "5", "--out",
                                         fx["file"] + "/m.npz"], mention=["--out"])
    add("minimal map --out DIR", ["minimal", "map", "--n", "5", "--out", fx["dir"]],
        mention=["--out"])
    add("minimal map --out /proc", ["minimal", "map", "--n", "5", "--out", "/proc/tb/m.npz"],
        mention=["--out"])
    # polygon
    for argv, opt in ((["--speed-kmh", "0", "10"], "--speed-kmh"),
                      (["--speed-kmh", "-5", "10"], "--speed-kmh"),
                      (["--speed-kmh", "nan", "10"], "--speed-kmh"),
                      (["--diameter", "0"], "--diameter"), (["--diameter", "nan"], "--diameter"),
                      (["--diameter", "50"], "--diameter"),
                      (["--frequency", "0"], "--frequency"), (["--frequency", "inf"], "--frequency")):
        add("minimal polygon " + " ".join(argv), ["minimal", "polygon", *argv], mention=[opt])
    # simulate
    sim = ["minimal", "simulate"]
    for opt, val in (("--duration", "0"), ("--duration", "-1"), ("--duration", "nan"),
                     ("--duration", "inf"), ("--step", "0"), ("--step", "nan"), ("--step", "1"),
                     ("--output-step", "0"), ("--output-step", "1e-6"),
                     ("--output-step", "1.2e-4"), ("--perturbation", "nan"),
                     ("--perturbation", "inf"), ("--smoothing", "-1")):
        extra = ["--law", "bilinear_smooth"] if opt == "--smoothing" else []
        add(f"minimal simulate {opt} {val}", [*sim, "--duration", "2", *extra, opt, val]
            if opt != "--duration" else [*sim, opt, val], mention=[opt.lstrip("-")
                                                               .replace("-", "_") + "|" + opt])
    add("minimal simulate --duration 100000", [*sim, "--duration", "100000"],
        mention=["--duration|duration"], fast=True, timeout=60)
    add("minimal simulate --method radau --duration 100000",
        [*sim, "--method", "radau", "--duration", "100000"], mention=["--duration|duration"],
        fast=True, timeout=60)
    add("minimal simulate --law bilinear_smooth (no smoothing)",
        [*sim, "--law", "bilinear_smooth", "--duration", "2"], mention=["smoothing"])
    add("minimal simulate --law foo", [*sim, "--law", "foo"], mention=["--law"])
    add("minimal simulate --set gamma=0", [*sim, "--duration", "5", "--set", "gamma=0"],
        expect="flag", mention=["at rest"])
    add("minimal simulate --perturbation 5", [*sim, "--duration", "2", "--perturbation", "5"],
        expect="flag", mention=["perturbation"])
    add("minimal simulate --out UNDER_FILE", [*sim, "--duration", "2", "--out",
                                             fx["file"] + "/r"], mention=["--out"], fast=True)
    add("minimal simulate --rrd /proc", [*sim, "--duration", "2", "--rrd", "/proc/tb/x.rrd"],
        mention=["--rrd"], fast=True)
    add("minimal simulate --rrd DIR", [*sim, "--duration", "2", "--rrd", fx["dir"]],
        mention=["--rrd"], fast=True)
    add("minimal simulate --rrd UNDER_FILE", [*sim, "--duration", "2", "--rrd",
                                             fx["file"] + "/x.rrd"], mention=["--rrd"], fast=True)
    add("minimal simulate --connect DEAD", [*sim, "--duration", "2", "--connect", DEAD],
        mention=["--connect"], fast=True)
    add("minimal simulate --connect BADADDR", [*sim, "--duration", "2", "--connect", "nohost:"],
        mention=["--connect"], fast=True)
    add("minimal simulate --rerun (no display)", [*sim, "--duration", "2", "--rerun"],
        mention=["--rerun|viewer"], fast=True)
    # bifurcation
    bif = ["minimal", "bifurcation"]
    add("minimal bifurcation --range 5 0.1", [*bif, "--range", "5", "0.1"], mention=["--range"])
    add("minimal bifurcation --range nan 1", [*bif, "--range", "nan", "1"], mention=["--range"])
    add("minimal bifurcation --parameter foo", [*bif, "--parameter", "foo"],
        mention=["foo"])
    add("minimal bifurcation --smoothing -1", [*bif, "--law", "bilinear", "--smoothing", "-1"],
        mention=["smoothing"])
    add("minimal bifurcation --out UNDER_FILE", [*bif, "--out", fx["file"] + "/b"],
        mention=["--out"], fast=True)
    add("minimal bifurcation --set cA=-1", [*bif, "--set", "cA=-1"], mention=["cA"])

    # ---- contact hertz -----------------------------------------------------------------
    hz = ["contact", "hertz", "--A", "1.515", "--B", "1.667", "--fn", "35000"]
    for opt, val in (("--fn", "0"), ("--fn", "-1"), ("--fn", "nan"), ("--fn", "abc"),
                     ("--fn", "1e30"), ("--A", "0"), ("--A", "-1"), ("--A", "nan"),
                     ("--B", "inf"), ("--G", "0"), ("--nu", "0.6"), ("--nu", "-0.1"),
                     ("--G", "1e30")):
        add(f"contact hertz {opt} {val}", [*hz, opt, val], mention=[opt])
    # ---- contact creep -----------------------------------------------------------------
    cr = ["contact", "creep", "--a", "6e-3", "--b", "4e-3", "--fn", "35000"]
    for opt, val in (("--grid", "0"), ("--grid", "3"), ("--grid", "100000"), ("--a", "0"),
                     ("--a", "1"), ("--b", "nan"), ("--fn", "0"), ("--mu", "0"), ("--mu", "5"),
                     ("--fric-A", "2"), ("--fric-B", "-1"), ("--speed", "-1"),
                     ("--speed", "nan"), ("--xi", "nan"), ("--phi", "inf"), ("--kA", "0"),
                     ("--kS", "2"), ("--nu", "0.7"), ("--G", "-1")):
        add(f"contact creep {opt} {val}", [*cr, opt, val], mention=[opt],
            fast=(opt == "--grid"), timeout=60 if opt == "--grid" else DEFAULT_TIMEOUT)
    add("contact creep --kS 1 --kA 0.5", [*cr, "--method", "polach", "--kA", "0.5", "--kS", "1"],
        mention=["kS"])
    add("contact creep --eta 1e6 (fastsim)", [*cr, "--eta", "1e6", "--json"], expect="flag",
        mention=['"Fy_over_muFn": -1.0,|"Fy_over_muFn": -0.9999999999|"Fy_over_muFn": -1.000000000'])
    # ---- contact table -----------------------------------------------------------------
    tab = ["contact", "table", "--wheel", "builtin:tram-wheel", "--rail", "builtin:grooved-rail",
           "--gauge", "1.435", "--back-to-back", "1.39", "--nominal-radius", "0.34",
           "--shift-from", "-0.004", "--shift-to", "0.004", "--shift-step", "0.002"]

    def tab_with(**repl):
        argv = list(tab)
        for opt, val in repl.items():
            flag = "--" + opt.replace("_", "-")
            if flag in argv:
                argv[argv.index(flag) + 1] = val
            else:
                argv += [flag, val]
        return argv

    for opt, val in (("wheel", "nosuch.prw"), ("wheel", fx["dir"]), ("wheel", fx["binary_prw"]),
                     ("wheel", fx["empty"]), ("wheel", fx["rail_prr"]), ("wheel", fx["png"]),
                     ("rail", "builtin:tram-wheel"), ("rail", "builtin:nosuch")):
        add(f"contact table --{opt} {Path(val).name}", tab_with(**{opt: val}),
            mention=[Path(val).name if not val.startswith("builtin:") else val.split(":")[1]])
    add("contact table --wheel METRES_AS_MM", tab_with(wheel=fx["metres_prw"]),
        mention=["metres.prw"])
    add("contact table --wheel MM_AS_METRES", tab_with(wheel=fx["mm_as_m_prw"]),
        mention=["mm_as_m.prw"])
    for opt, val in (("gauge", "0"), ("gauge", "nan"), ("gauge", "10"), ("nominal_radius", "0"),
                     ("nominal_radius", "0.01"), ("nominal_radius", "5"), ("shift_step", "0"),
                     ("shift_step", "1e-9"), ("gauge_height", "-1"), ("max_gap", "nan"),
                     ("yaw_per_shift", "nan"), ("conicity_amplitude", "-0.003"),
                     ("conicity_amplitude", "0.5"), ("flange_back", "nan")):
        flag = "--" + opt.replace("_", "-")
        add(f"contact table {flag} {val}", tab_with(**{opt: val}), mention=[flag])
    add("contact table --shift-from 1 --shift-to 0", tab_with(shift_from="1", shift_to="0"),
        mention=["--shift"])
    add("contact table --back-to-back 1.50", tab_with(back_to_back="1.50"), mention=["back-to-back"])
    # 1.2 m leaves a wide flangeway but the wheels still run on their treads: valid geometry
    add("contact table --back-to-back 1.2", tab_with(back_to_back="1.2"), expect="accept")
    add("contact table shifts +-0.5 m", tab_with(shift_from="-0.5", shift_to="0.5",
                                                 shift_step="0.5"), mention=["shift"])
    add("contact table --out UNDER_FILE", tab_with(out=fx["file"] + "/t.json"), mention=["--out"])
    add("contact table --out DIR", tab_with(out=fx["dir"]), mention=["--out"])
    add("contact table --out /proc", tab_with(out="/proc/tb/t.csv"), mention=["--out"])

    # ---- run ------------------------------------------------------------------------------
    run = ["run"]
    add("run (no scenario)", run, mention=["SCENARIO"])
    for name, path in (("MISSING", "nosuch.toml"), ("DIR", fx["dir"]), ("BINARY", fx["binary"]),
                       ("EMPTY", fx["empty"]), ("BADTOML", fx["badtoml"]), ("PNG", fx["png"])):
        add(f"run {name}", [*run, path, *SHORT], mention=[Path(path).name], fast=True)
    add("run --list-parameters BINARY", [*run, "--list-parameters", fx["binary"]],
        mention=["bin.dat"])
    for item, key in (("nosuch=1", "nosuch"), ("speed=-1", "speed"), ("speed=nan", "speed"),
                      ("speed=0", "speed"), ("speed=abc", "speed"), ("radius=0", "radius"),
                      ("radius=0.5", "radius|gauge"), ("curve_length=0.1", "curve_length"),
                      ("poisson_ratio=0.6", "poisson_ratio"), ("youngs_modulus=0",
                                                               "youngs_modulus"),
                      ("mu0=-1", "mu0"), ("A=2", "A"), ("method=foo", "method"),
                      ("axle_elements=1000", "axle_elements"), ("wheelbase=-1", "wheelbase"),
                      ("output_period=1e-5", "output_period"), ("step_size=-1e-4", "step_size"),
                      ("step_size=0.01", "step_size"), ("f_max=1e6", "f_max"),
                      ("spectral_radius=2", "spectral_radius"), ("model=nosuch.toml",
                                                                 "nosuch.toml"),
                      ("axle_poisson_ratio=0.7", "axle_poisson_ratio"),
                      ("t_end=1e6", "curve_length|t_end"), ("fastsim_grid=1000", "fastsim_grid")):
        add(f"run --set {item}", [*run, SCEN, *SHORT, "--set", item], mention=[key], fast=True)
    # step_size = 0 is the documented "step of the accuracy preset" (scenario/config.py)
    add("run --set step_size=0 (the preset's step)", [*run, SCEN, *SHORT, "--set", "step_size=0",
                                                      "--out", fx["tmp"] + "/step0"],
        expect="accept")
    add("run --set step_size=2e-3 (warn: period error)",
        [*run, SCEN, "--set", "step_size=2e-3", "--set", "output_period=2e-3", "--set",
         "f_max=200", *SHORT, "--out", fx["tmp"] + "/step2e-3"],
        expect="flag", mention=["step_size"], timeout=300)
    add("run --set t_end=0.35 (round-off)", [*run, "--list-parameters", SCEN, "--set",
                                             "curve_entry_time=0.05", "--set", "transient=0",
                                             "--set", "steady_window=0.15", "--set",
                                             "t_end=0.35"], expect="accept")
    for name, opts in (("--out UNDER_FILE", ["--out", fx["file"] + "/r"]),
                       ("--out /proc", ["--out", "/proc/tb/r"]),
                       ("--rrd /proc", ["--rrd", "/proc/tb/x.rrd"]),
                       ("--rrd DIR", ["--rrd", fx["dir"]]),
                       ("--rrd UNDER_FILE", ["--rrd", fx["file"] + "/x.rrd"]),
                       ("--rerun (no display)", ["--rerun"]),
                       ("--connect DEAD", ["--connect", DEAD]),
                       ("--connect BADADDR", ["--connect", "nohost:"])):
        opt = opts[0]
        add(f"run {name}", [*run, SCEN, *SHORT, "--out", fx["tmp"] + "/run_" + str(len(c)),
                            *opts] if opt != "--out" else [*run, SCEN, *SHORT, *opts],
            mention=[opt + "|viewer" if opt == "--rerun" else opt], fast=True)
    add("run --model MISSING", [*run, SCEN, *SHORT, "--model", "nosuch.toml"],
        mention=["nosuch.toml"], fast=True)
    add("run --model BINARY", [*run, SCEN, *SHORT, "--model", fx["binary"]],
        mention=["bin.dat"], fast=True)
    for val in ("0", "-1", "nan", "abc", "1e9"):
        add(f"run --duration {val}", [*run, SCEN, "--duration", val], mention=["--duration"],
            fast=True)
    add("run --duration with --set t_end", [*run, SCEN, "--duration", "1", "--set", "t_end=2"],
        mention=["--duration", "t_end"], fast=True)

    # ---- modes ----------------------------------------------------------------------------
    md = ["modes"]
    add("modes MISSING", [*md, "nosuch.toml"], mention=["nosuch.toml"])
    add("modes DIR", [*md, fx["dir"]], mention=["adir"])
    add("modes BINARY", [*md, fx["binary"]], mention=["bin.dat"])
    for opt, val in (("--settle", "0"), ("--settle", "-1"), ("--settle", "nan"),
                     ("--settle", "1e6"), ("--fmax", "0"), ("--fmax", "-1"), ("--fmax", "nan")):
        add(f"modes {opt} {val}", [*md, SCEN, opt, val], mention=[opt], fast=True)
    add("modes --set poisson_ratio=0.6", [*md, SCEN, "--set", "poisson_ratio=0.6"],
        mention=["poisson_ratio"], fast=True)
    add("modes --set speed=0", [*md, SCEN, "--set", "speed=0"], mention=["speed"], fast=True)
    add("modes --model MISSING", [*md, SCEN, "--model", "nosuch.toml"], mention=["nosuch.toml"],
        fast=True)

    # ---- figures -----------------------------------------------------------------------
    fig = ["figures"]
    add("figures minimal --out EXISTING_FILE", [*fig, "minimal", "--out", fx["file"]],
        mention=["--out"], fast=True)
    add("figures minimal --out UNDER_FILE", [*fig, "minimal", "--out", fx["file"] + "/f"],
        mention=["--out"], fast=True)
    add("figures minimal --out /proc", [*fig, "minimal", "--out", "/proc/tb/f"],
        mention=["--out"], fast=True)
    add("figures minimal --set cA=abc", [*fig, "minimal", "--out", fx["tmp"] + "/f1",
                                         "--set", "cA=abc"], mention=["cA"])
    add("figures minimal --model BINARY", [*fig, "minimal", "--out", fx["tmp"] + "/f2",
                                           "--model", fx["binary"]], mention=["bin.dat"])
    add("figures bifurcation --out EXISTING_FILE", [*fig, "bifurcation", "--out", fx["file"]],
        mention=["--out"], fast=True)
    add("figures MISSING_DIR", [*fig, fx["tmp"] + "/nosuch", "--out", fx["tmp"] + "/f3"],
        mention=["nosuch"])
    add("figures EMPTY_DIR", [*fig, fx["dir"], "--out", fx["tmp"] + "/f4"], mention=["adir"])
    add("figures FILE", [*fig, fx["file"], "--out", fx["tmp"] + "/f5"], mention=["afile"])
    add("figures DAMAGED_NPZ", [*fig, fx["damaged_npz"], "--out", fx["tmp"] + "/f6"],
        mention=["timeseries.npz"])
    add("figures DAMAGED_SUMMARY", [*fig, fx["damaged_summary"], "--out", fx["tmp"] + "/f7"],
        mention=["summary.json"])
    add("figures DERAILED_RUN", [*fig, fx["derailed"], "--out", fx["tmp"] + "/f8"],
        expect="flag", mention=["no oscillation|derailed"])
    add("figures MINIMAL_RUN --out EXISTING_FILE", [*fig, fx["minimal_run"], "--out", fx["file"]],
        mention=["--out"])
    add("figures MINIMAL_RUN --set cA=-1", [*fig, fx["minimal_run"], "--out", fx["tmp"] + "/f9",
                                            "--set", "cA=-1"], mention=["cA"])

    # ---- log (a recording from saved results) ----------------------------------------
    lg = ["log"]
    add("log MISSING_DIR", [*lg, fx["tmp"] + "/nosuch", "--rrd", fx["tmp"] + "/l.rrd"],
        mention=["nosuch"])
    add("log EMPTY_DIR", [*lg, fx["dir"], "--rrd", fx["tmp"] + "/l.rrd"], mention=["adir"])
    add("log MINIMAL_RUN (no sink)", [*lg, fx["minimal_run"]], mention=["--rrd"])
    add("log MINIMAL_RUN --rrd /proc", [*lg, fx["minimal_run"], "--rrd", "/proc/tb/l.rrd"],
        mention=["--rrd"], fast=True)
    add("log MINIMAL_RUN --rrd DIR", [*lg, fx["minimal_run"], "--rrd", fx["dir"]],
        mention=["--rrd"], fast=True)
    add("log MINIMAL_RUN --connect DEAD", [*lg, fx["minimal_run"], "--connect", DEAD],
        mention=["--connect"], fast=True)
    add("log MINIMAL_RUN --rerun (no display)", [*lg, fx["minimal_run"], "--rerun"],
        mention=["--rerun|viewer"], fast=True)
    add("log DAMAGED_NPZ", [*lg, fx["damaged_npz"], "--rrd", fx["tmp"] + "/l2.rrd"],
        mention=["timeseries.npz"])
    return c


# ---- fixtures ------------------------------------------------------------------------------
def _cli(*argv: str, timeout: float = 600.0) -> subprocess.CompletedProcess:
    return subprocess.run(["trambogie", *argv], capture_output=True, text=True, timeout=timeout)


def make_fixtures(root: Path) -> dict[str, str]:
    """Bad files and results directories under ``root``; returns {name: path}."""
    fx = {"tmp": str(root)}
    (root / "bin.dat").write_bytes(bytes(range(256)) * 8)
    fx["binary"] = str(root / "bin.dat")
    (root / "binary.prw").write_bytes(bytes(range(256)) * 8)
    fx["binary_prw"] = str(root / "binary.prw")
    (root / "adir").mkdir()
    fx["dir"] = str(root / "adir")
    (root / "empty.toml").write_text("")
    fx["empty"] = str(root / "empty.toml")
    (root / "afile").write_text("x\n")
    fx["file"] = str(root / "afile")
    (root / "bad.toml").write_text("[wheelset\ncA = = 1\n")
    fx["badtoml"] = str(root / "bad.toml")
    (root / "image.png").write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(200))
    fx["png"] = str(root / "image.png")
    shutil.copy(DATA / "profiles" / "generic_grooved_rail.prr", root / "rail.prr")
    fx["rail_prr"] = str(root / "rail.prr")
    wheel = (DATA / "profiles" / "generic_tram_wheel.prw").read_text()
    # the wheel's points (mm, units.len.f = 1000) written in metres but still declared mm
    fx["metres_prw"] = str(_rescaled_profile(wheel, root / "metres.prw", 1e-3, None))
    # the same points in mm declared as metres (units.len.f = 1)
    fx["mm_as_m_prw"] = str(_rescaled_profile(wheel, root / "mm_as_m.prw", 1.0, 1.0))
    minimal = root / "minimal_run"
    _cli("minimal", "simulate", "--duration", "3", "--out", str(minimal))
    fx["minimal_run"] = str(minimal)
    for name, broken in (("damaged_npz", "timeseries.npz"), ("damaged_summary", "summary.json")):
        shutil.copytree(minimal, root / name)
        (root / name / broken).write_bytes(b"\x00garbage")
        fx[name] = str(root / name)
    fx["derailed"] = str(_derailed_run(root / "derailed"))
    return fx


def _rescaled_profile(text: str, path: Path, factor: float, units: float | None) -> Path:
    """A copy of a SIMPACK profile with its points multiplied by ``factor`` and, if given,
    ``units.len.f`` replaced."""
    out, in_points = [], False
    for line in text.splitlines():
        stripped = line.strip()
        if stripped.startswith("point.begin"):
            in_points = True
        elif stripped.startswith("point.end"):
            in_points = False
        elif in_points and stripped and not stripped.startswith("!"):
            nums = stripped.split()
            line = "    " + "  ".join(f"{float(v) * factor:.9g}" for v in nums[:2])
        if units is not None and stripped.startswith("units.len.f"):
            line = f"    units.len.f = {units:g}"
        out.append(line)
    path.write_text("\n".join(out) + "\n")
    return path


def _derailed_run(out: Path) -> Path:
    """A real detailed run stopped by the derailment guard just after the curve entry (a
    lift threshold of 10 um trips some 35 ms after an entry at 10 ms)."""
    _cli("run", SCEN, "--set", "derailment_lift_threshold=1e-5", "--set", "curve_entry_time=0.01",
         "--set", "transient=0", "--set", "steady_window=0.01", "--set", "f_max=200",
         "--set", "t_end=0.1", "--out", str(out))
    return out


# ---- classification -----------------------------------------------------------------------
TRACEBACK = re.compile(r"Traceback \(most recent call last\)|internal error")


def _mentions(text: str, words: tuple[str, ...]) -> bool:
    low = text.lower()
    return all(any(alt.lower() in low for alt in w.split("|")) for w in words)


def classify(case: Case, rc: int | None, out: str, err: str, wall: float) -> str:
    if rc is None:
        return "hang"
    if TRACEBACK.search(err):
        return "traceback"
    if "invalid choice: 'log'" in err or ("unrecognized arguments" in err
                                          and any(o in err for o in ("--duration", "--model",
                                                                     "--quick", "--verbose"))):
        return "absent"
    if case.expect == "accept":
        return "clear" if rc == 0 else "unclear"
    if case.expect == "flag":
        if _mentions(out + err, case.mention):
            return "clear"
        return "silent" if rc == 0 else "unclear"
    if rc == 0:
        return "silent"
    if not _mentions(err, case.mention):
        return "unclear"
    return "late" if case.fast and wall > FAST_S else "clear"


def run_case(case: Case) -> dict:
    start = time.perf_counter()
    try:
        proc = subprocess.run(["trambogie", *case.argv], capture_output=True, text=True,
                              timeout=case.timeout, stdin=subprocess.DEVNULL,
                              env={**os.environ, "DISPLAY": "", "WAYLAND_DISPLAY": ""})
        rc, out, err = proc.returncode, proc.stdout, proc.stderr
    except subprocess.TimeoutExpired as exc:
        rc, out, err = None, str(exc.stdout or ""), str(exc.stderr or "")
    wall = time.perf_counter() - start
    verdict = classify(case, rc, out, err, wall)
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    return {"id": case.id, "class": verdict, "rc": rc, "wall_s": round(wall, 2),
            "message": lines[-1][:300] if lines else out.strip()[-300:]}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", default=None, help="run the cases whose id contains this text")
    ap.add_argument("--json", default=None, metavar="FILE", help="also write the results")
    ap.add_argument("--list", action="store_true", help="list the cases and exit")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="tb-tally-") as tmp:
        root = Path(tmp)
        placeholder = {k: str(root / k) for k in ("tmp", "binary", "binary_prw", "dir", "empty",
                                                  "file", "badtoml", "png", "rail_prr",
                                                  "metres_prw", "mm_as_m_prw", "minimal_run",
                                                  "damaged_npz", "damaged_summary", "derailed")}
        cases = _cases(placeholder)
        if args.only:
            cases = [c for c in cases if args.only in c.id]
        if args.list:
            for c in cases:
                print(f"{c.id}  [{c.expect}: {', '.join(c.mention)}]")
            print(f"{len(cases)} cases")
            return 0
        print(f"making fixtures in {root} ...", file=sys.stderr, flush=True)
        fx = make_fixtures(root)
        cases = _cases(fx)
        if args.only:
            cases = [c for c in cases if args.only in c.id]
        results = []
        for i, case in enumerate(cases, 1):
            res = run_case(case)
            results.append(res)
            print(f"{i:3d}/{len(cases)} {res['class']:9s} {res['wall_s']:6.1f}s  {case.id}"
                  f"  -> {res['message'][:140]}", flush=True)
    tally = {k: sum(r["class"] == k for r in results) for k in CLASSES}
    print("\ntally: " + ", ".join(f"{k} {v}" for k, v in tally.items()) + f" (of {len(results)})")
    if args.json:
        Path(args.json).write_text(json.dumps({"tally": tally, "cases": results}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
