"""`trambogie compare` on two deciding variants with shortened runs (the CI test of issue 10).

The generic bogie (its detailed run decays) and the calibrated bogie with Polach A = 0.2
(its detailed run self-excites at +1.4 1/s, clearly within a short record: the headline's
+0.2-0.3 1/s is too marginal for a 1.3 s record, whose verdict flipped with a 0.2 % change
of the contact path), each entering the curve at 0.5 s and run
to 1.8 s with 0.5 s analysis windows and the frequency search from 30 Hz (a 1.3 s record
after the entry would otherwise pick the entry's quasi-static transient near 13 Hz).  One
comparison, two stages in parallel: about 4 min CPU with the resume and interrupt tests
(slow-marked).  The checks compare every reported number with the file its stage wrote and
with the libraries that compute it (tests/compare_checks.py); the resume and interrupt tests
reuse the same directory.
"""

from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from compare_checks import check_row
from trambogie.cli import main

pytestmark = pytest.mark.slow

VARIANTS = ["curve_entry_r25_4ms_generic", "curve_entry_r25_4ms_A0.2"]
SHORT = ["--set", "curve_entry_time=0.5", "--set", "t_end=1.8", "--set", "steady_window=0.5",
         "--set", "curve_length=10", "--set", "f_min=30"]


def _compare(args: list[str]) -> tuple[int, dict, str]:
    out, err = io.StringIO(), io.StringIO()
    patch = pytest.MonkeyPatch()
    patch.setattr(sys, "stdout", out)
    patch.setattr(sys, "stderr", err)
    try:
        code = main(["compare", *VARIANTS, *SHORT, *args, "--json"])
    finally:
        patch.undo()
    return code, json.loads(out.getvalue()), err.getvalue()


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    out = tmp_path_factory.mktemp("compare")
    code, result, err = _compare(["--out", str(out), "--jobs", "2"])
    assert code == 0, err
    return result, out, err


def test_every_row_matches_its_stages_files_and_the_libraries(compared):
    result, out, _ = compared
    assert result["status"] == "complete"
    assert [r["name"] for r in result["variants"]] == VARIANTS
    for row in result["variants"]:
        check_row(row)
    assert json.loads((out / "compare.json").read_text())["variants"][0]["name"] == VARIANTS[0]


def test_progress_was_shown_per_stage(compared):
    _, _, err = compared
    for v in VARIANTS:
        for stage in ("detailed", "reduction"):
            assert f"compare: {v}: {stage} started" in err
            assert f"compare: {v}: {stage} done" in err
    assert "% (t = " in err


def test_the_linearised_mode_1_predicts_the_runs_decay(compared):
    # Independent methods on the generic bogie: the eigenvalue of the linearisation 0.5 s
    # into the curve against the decay fitted to the run's band-passed envelope.  Measured
    # -2.91 against -2.66 1/s here (axle damping applied), -2.94 against -2.66 on the full
    # 8 s run (tests/test_compare_matrix.py).  10 %: the operating point still drifts after
    # 0.5 s (tests/test_reduction_bogie.py), and the fit window holds the beat of the
    # leading and trailing axles' in-phase pair (< 1 Hz apart); the gap is the same on the
    # short and the full record, so it is the linearisation point, not the record length.
    base = compared[0]["variants"][0]
    assert base["detailed_self_excited"] is False
    assert base["detailed_growth_rate"] == pytest.approx(
        base["detailed_linear"]["mode1"]["growth_rate_per_s"], rel=0.10)
    # the frequency: run against linearised mode 1, within the record's resolution
    assert base["detailed_frequency_hz"] == pytest.approx(
        base["detailed_linear"]["mode1"]["frequency_hz"], abs=1.0)


@pytest.mark.design
def test_the_two_variants_decide_differently_and_both_models_agree(compared):
    # Regression of the measured verdicts (not a validation): the generic run decays and its
    # reduced minimal model is stable (-6.2 1/s by (19)); with A = 0.2 the calibrated bogie's
    # run self-excites, the inner leading contact being the element that feeds mode 1.  (Its
    # reduced minimal model sits on the boundary, +0.07 1/s on the full matrix: its verdict
    # is not asserted here.)
    base, steep = compared[0]["variants"]
    assert base["detailed_self_excited"] is False and steep["detailed_self_excited"] is True
    assert base["minimal_unstable"] is False and base["agree"] is True
    budget = steep["damping_budget_mode1"]
    feeding = min((v, k) for k, v in budget.items() if k not in ("total",))
    assert feeding[1] == "contact_bogie1.axle1.left", feeding


def test_report_and_figures_are_written(compared):
    result, out, _ = compared
    text = (out / "report.md").read_text()
    for row in result["variants"]:
        assert f"| {row['name']} |" in text
    assert "## Damping budget of mode 1" in text and "contact_bogie1.axle2.right (outer)" in text
    for name in ("overlay.png", "comparison.png", "budget.png"):
        assert (out / name).stat().st_size > 10_000


def test_resume_reuses_every_stage(compared):
    result, out, _ = compared
    code, again, err = _compare(["--out", str(out), "--resume"])
    assert code == 0
    assert "started" not in err and err.count(" reused (") == 4
    for a, b in zip(result["variants"], again["variants"], strict=True):
        for key in ("minimal_unstable", "detailed_self_excited", "predicted_growth_rate",
                    "detailed_growth_rate", "damping_budget_mode1"):
            assert a[key] == b[key], key


def test_an_interrupted_comparison_keeps_the_finished_variant(compared):
    # The A = 0.2 detailed stage is made unfinished and resumed in a subprocess, which
    # is interrupted (SIGINT, as Ctrl-C) once its run shows progress: it exits 130, the
    # generic variant's row stays complete, the run saves its samples as "interrupted" and
    # its stage stays unfinished for the next --resume.
    result, out, _ = compared
    slug = VARIANTS[1]
    stage = out / slug / "detailed" / "stage.json"
    stage.unlink()
    cmd = [sys.executable, "-m", "trambogie.cli", "compare", *VARIANTS, *SHORT,
           "--out", str(out), "--resume"]
    proc = subprocess.Popen(cmd, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True,
                            env={**os.environ, "PYTHONUNBUFFERED": "1"})
    deadline = time.monotonic() + 600
    seen = []
    for line in proc.stderr:
        seen.append(line)
        if f"{slug}: detailed" in line and "% (t = " in line and " 0 %" not in line:
            proc.send_signal(signal.SIGINT)
            break
        assert time.monotonic() < deadline, "".join(seen)
    rest = proc.communicate(timeout=300)[1]
    assert proc.returncode == 130, "".join(seen) + rest
    saved = json.loads((out / "compare.json").read_text())
    assert saved["status"] == "interrupted"
    rows = {r["name"]: r for r in saved["variants"]}
    assert rows[VARIANTS[0]]["status"] == "complete"
    assert rows[slug]["status"] == "interrupted"
    summary = json.loads((out / slug / "detailed" / "summary.json").read_text())
    assert summary["status"] == "interrupted" and summary["samples"] > 0
    assert json.loads(stage.read_text())["finished"] is False
