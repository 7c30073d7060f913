"""`trambogie compare` on the full matrix of the shipped curve-entry variants (issue 10 §4):
the baseline, the axle bending stiffness EI × 0.8, 1.5, 4 (the raw EI factor until the c_A
variants of issue 10 §3 exist), Polach A = 0.2, 0.46, and the exploratory table1_modal
bogie, each with its full 8 s curve entry.

About 25 min CPU today (7 × a 60 s reduction and a 2-4 min run): slow-marked.  Set
TRAMBOGIE_COMPARE_MATRIX_DIR to a directory of an earlier matrix comparison to check it with
``--resume`` (its finished stages are reused, what is missing is run).

Every row is checked against its stages' files and the libraries (tests/compare_checks.py);
across the matrix: A changes only the contact, so the reduced structure stays and the creep
coefficient follows Polach's falling friction; EI changes the structure only.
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

MATRIX = ["baseline=curve_entry_r25_4ms", "EI x 0.8=curve_entry_r25_4ms_axle0.8",
          "EI x 1.5=curve_entry_r25_4ms_axle1.5", "EI x 4=curve_entry_r25_4ms_axle4",
          "A 0.2=curve_entry_r25_4ms_A0.2", "A 0.46=curve_entry_r25_4ms_A0.46",
          "table1_modal=curve_entry_r25_4ms_table1_modal"]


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
    assert code == 0
    return {r["name"]: r for r in json.loads(buf.getvalue())["variants"]}


def test_every_variant_matches_its_files_and_the_libraries(matrix):
    assert list(matrix) == [m.split("=")[0] for m in MATRIX]
    for row in matrix.values():
        check_row(row)


def test_friction_variants_change_the_creep_not_the_structure(matrix):
    # A (mu_inf/mu0) enters the contact law only: the state in the curve moves a little
    # (the creep forces set the angle of attack and the flange force), the structure of the
    # reduced chain within 2 % (bound: the settle check's drift of the operating point, 1 %,
    # doubled), while a lower A (steeper falling friction) makes the inner contact's creep
    # coefficient more negative: kappa(0.2) < kappa(0.36) < kappa(0.46) < 0.
    base = matrix["baseline"]["reduced_parameters"]
    for name in ("A 0.2", "A 0.46"):
        p = matrix[name]["reduced_parameters"]
        for k in ("mA", "mR", "cA", "cR"):
            assert p[k] == pytest.approx(base[k], rel=0.02), (name, k)
    kappa = [matrix[n]["minimal"]["creep_damping"] for n in ("A 0.2", "baseline", "A 0.46")]
    assert kappa[0] < kappa[1] < kappa[2] < 0


def test_stiffer_axle_raises_mode_1(matrix):
    # EI enters the structure: the detailed mode 1 (least damped in-phase mode at the inner
    # contact) rises monotonically with EI (how much is the bogie's measured property: +2 %
    # for x 1.5 on the generic bogie, notes on Table 1's modes).  The reduction's mode 1 is
    # not used: for EI x 4 its two modes of largest 1/m are others (the row's warning).
    f = [matrix[n]["detailed_linear"]["mode1"]["frequency_hz"]
         for n in ("EI x 0.8", "baseline", "EI x 1.5", "EI x 4")]
    assert f == sorted(f)
    for name in ("EI x 0.8", "baseline", "EI x 1.5"):
        assert matrix[name]["warnings"] == [], name
