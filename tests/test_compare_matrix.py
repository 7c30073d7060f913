"""`trambogie compare` on the matrix of the shipped curve-entry variants (issue 10 §4): the
calibrated baseline (tram_bogie_table1), the paper's c_A × 1.5 (section scale solved for,
issue 10 §3; × 0.8 and × 4 cannot be reached by this structure and are refused when built),
Polach A = 0.2, 0.46, and the generic bogie, each with its full 8 s curve entry.

About 10 min CPU (5 × a 20-60 s reduction and an 8 s run at real-time factor ~0.8, the
c_A solve's reductions on top): slow-marked.  Set TRAMBOGIE_COMPARE_MATRIX_DIR to a
directory of an earlier matrix comparison to check it with ``--resume`` (its finished stages
are reused, what is missing is run).

Every row is checked against its stages' files and the libraries (tests/compare_checks.py);
across the matrix: A changes only the contact, so the reduced structure stays and the creep
coefficient follows Polach's falling friction; c_A × 1.5 changes the structure only.
"""

from __future__ import annotations

import io
import json
import os
import sys
from pathlib import Path

import pytest

from compare_checks import check_row
from trambogie.cli import main

pytestmark = pytest.mark.slow

MATRIX = ["baseline=curve_entry_r25_4ms", "cA x 1.5=curve_entry_r25_4ms_cA1.5",
          "A 0.2=curve_entry_r25_4ms_A0.2", "A 0.46=curve_entry_r25_4ms_A0.46",
          "generic=curve_entry_r25_4ms_generic"]


@pytest.fixture(scope="module")
def matrix(tmp_path_factory):
    given = os.environ.get("TRAMBOGIE_COMPARE_MATRIX_DIR")
    out = Path(given) if given else tmp_path_factory.mktemp("matrix")
    buf = io.StringIO()
    patch = pytest.MonkeyPatch()
    patch.setattr(sys, "stdout", buf)
    try:
        code = main(["compare", *MATRIX, "--out", str(out), "--jobs", "2", "--json", "--resume"])
    finally:
        patch.undo()
    rows = {r["name"]: r for r in json.loads(buf.getvalue())["variants"]}
    # exit 1 only for the known failure below (A 0.46's reduction), 0 once it is mended
    failed = [n for n, r in rows.items() if r["status"] != "complete"]
    assert code == (1 if failed else 0) and set(failed) <= {"A 0.46"}, (code, failed)
    return rows


def test_every_variant_matches_its_files_and_the_libraries(matrix):
    assert list(matrix) == [m.split("=")[0] for m in MATRIX]
    for row in matrix.values():
        if row["status"] == "complete":
            check_row(row)


@pytest.mark.xfail(strict=True, reason="known defect: on the calibrated bogie at A = 0.46 the "
                   "reduction's rational fit identifies the 109 and 118 Hz hub/rim modes as its "
                   "two modes (the 48 Hz in-phase group is not among them) and the chain has "
                   "m_A = 16 t, refused by the parameter bounds")
def test_the_A046_variant_reduces(matrix):
    assert matrix["A 0.46"]["status"] == "complete"


def test_friction_variants_change_the_creep_not_the_structure(matrix):
    # A (mu_inf/mu0) enters the contact law only: the state in the curve moves a little
    # (the creep forces set the angle of attack and the flange force), the structure of the
    # reduced chain within 2 % (bound: the settle check's drift of the operating point, 1 %,
    # doubled), while a lower A (steeper falling friction) makes the inner contact's creep
    # coefficient more negative: kappa(0.2) < kappa(0.36) < 0 (A 0.46: see the xfail above).
    base = matrix["baseline"]["reduced_parameters"]
    p = matrix["A 0.2"]["reduced_parameters"]
    for k in ("mA", "mR", "cA", "cR"):
        assert p[k] == pytest.approx(base[k], rel=0.02), k
    kappa = [matrix[n]["minimal"]["creep_damping"] for n in ("A 0.2", "baseline")]
    assert kappa[0] < kappa[1] < 0


def test_stiffer_axle_raises_mode_1(matrix):
    # c_A x 1.5 (section scale solved for) enters the structure only: the reduced c_A is
    # 1.5 x the baseline's, and the detailed mode 1 rises (the minimal model: 48.4 -> 57.9 Hz
    # for c_A x 1.5 at fixed masses; the detailed structure's other members make it less,
    # but it must rise).  5 %: the solve reaches x 1.494 on the exact modal decomposition
    # (trambogie/bogie/calibrate.py), while compare's rational fit splits the stiffened
    # bogie's 114-125 Hz hub/rim cluster into mode 2 differently (measured x 1.56).
    base, stiff = matrix["baseline"], matrix["cA x 1.5"]
    assert stiff["reduced_parameters"]["cA"] == pytest.approx(
        1.5 * base["reduced_parameters"]["cA"], rel=0.05)
    assert (stiff["detailed_linear"]["mode1"]["frequency_hz"]
            > base["detailed_linear"]["mode1"]["frequency_hz"])


def test_the_linearised_mode_1_predicts_the_generic_runs_decay(matrix):
    # Independent methods on the full 8 s run of the generic bogie (decaying): the eigenvalue
    # of the linearisation 0.5 s into the curve against the decay fitted to the run's
    # band-passed envelope.  10 %: the operating point drifts after 0.5 s
    # (tests/test_reduction_bogie.py); the fit window spans several beat periods of the
    # in-phase pair here, unlike the shortened runs of tests/test_compare_run.py.
    row = matrix["generic"]
    assert row["detailed_self_excited"] is False
    assert row["detailed_growth_rate"] == pytest.approx(
        row["detailed_linear"]["mode1"]["growth_rate_per_s"], rel=0.10)
