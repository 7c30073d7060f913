"""The reduction applied to the detailed bogie: `trambogie reduce` on the generic curve entry.

One reduction (about a minute: the 0.5 s settling run in the curve) feeds the fast tests; the
settle-time check (two states of one run) is slow-marked.  What the generic bogie reduces to
is measured, not prescribed: these tests check the method (fit against the exact
decomposition, the written file against the identified modes, the contact's creep coefficient
against creep-force theory), not a target value.
"""

import json

import pytest

from trambogie.cli import main

GENERIC = "curve_entry_r25_4ms_generic"


@pytest.fixture(scope="module")
def reduced(tmp_path_factory):
    out = tmp_path_factory.mktemp("reduce")
    capture = pytest.MonkeyPatch()
    import io
    import sys
    buf = io.StringIO()
    capture.setattr(sys, "stdout", buf)
    try:
        assert main(["reduce", GENERIC, "--json", "--out", str(out)]) == 0
    finally:
        capture.undo()
    return json.loads(buf.getvalue()), out


def test_json_has_the_minimal_models_names_and_the_file_is_accepted(reduced, capsys):
    r, out = reduced
    for key in ("mA", "mR", "cA", "cR", "dA", "dR", "V0", "gamma", "FN", "k2", "creep_damping"):
        assert isinstance(r[key], float), key
    for table in ("mode_frequencies_hz", "modal_masses_kg", "damping_ratios"):
        assert len(r[table]["detailed"]) == len(r[table]["reduced"]) == 2, table
    for name in ("minimal_reduced.toml", "reduction.json", "receptance.csv"):
        assert (out / name).is_file(), name
    assert main(["minimal", "stability", "--model", str(out / "minimal_reduced.toml"),
                 "--json"]) == 0
    stability = json.loads(capsys.readouterr().out)
    assert stability["frequency_hz"] == pytest.approx(r["mode_frequencies_hz"]["detailed"][0],
                                                      rel=0.05)


def test_the_written_minimal_model_has_the_detailed_models_two_modes(reduced):
    # The minimal model loaded from the written file (10 significant digits, its own steady
    # state and centrifugal terms) must have, structure only, the two identified modes of the
    # detailed model: the chain is solved for an exact match (1e-9) and the file rounds at
    # 1e-10, so 1e-7 is the bound.
    r, _ = reduced
    assert r["exact_match"]
    for table in ("mode_frequencies_hz", "modal_masses_kg", "damping_ratios"):
        for got, want in zip(r[table]["reduced"], r[table]["detailed"], strict=True):
            assert got == pytest.approx(want, rel=1e-7), table


def test_the_fit_agrees_with_the_exact_decomposition(reduced):
    # The rational fit over 30-150 Hz is the identification; the exact state-space
    # decomposition of the same linearisation, ranked the same way, is its check.  The fit
    # reaches its error floor (< 1e-4 relative RMS), so its poles are accurate to about that;
    # but the in-phase group also holds a heavily damped member (~46.6 Hz, zeta ~17 %, 0.2 %
    # of the group's 1/m, ~1 % of its decay rate) that the fit need not resolve: bounds 0.1 %
    # on frequencies, 2 % on modal masses, 3 % on damping ratios (measured 4e-5, 0.15 %, 1 %).
    r, _ = reduced
    assert r["identification"]["fit"]["error_rms"] < 1e-4
    # decomposition against direct solves: limited by the conditioning of the stiff
    # high-frequency pairs of the state matrix (eigenvalue condition numbers up to ~3e5 at
    # 5-14 kHz, ||A|| ~ 5e9-4e10 1/s^2 in the Tait-Bryan coordinates of the bogie): eps x
    # cond x ||A||/|lambda| ~ 2e-6, measured 1.6e-6 (fast) / 2.1e-6 (reference); the
    # identification needs far less than the fit's own floor of 1e-4
    assert r["receptance_check"] < 1e-5
    for table, rel in (("mode_frequencies_hz", 1e-3), ("modal_masses_kg", 0.02),
                       ("damping_ratios", 0.03)):
        for got, want in zip(r[table]["detailed"], r[table]["exact_decomposition"], strict=True):
            assert got == pytest.approx(want, rel=rel), table


def test_inner_contact_creep_coefficient_lies_between_zero_and_the_pure_lateral_law(reduced):
    # kappa = -dF_lat/dv_lat of the inner leading contact (the minimal model's k2 k3 / V0).
    # It must be negative (falling friction) and less negative than Polach's law for pure
    # lateral creepage at the same normal force, creepage and speed: with a total creepage
    # s > eta (longitudinal and spin creepage present), F_y = F(s) eta/s and
    # dF_y/d eta = F'(s) (eta/s)^2 + (F(s)/s)(1 - (eta/s)^2), where the second term is
    # positive.  Measured: -3543 N s/m against -4656 N s/m (Table 1: -4925 N s/m).
    r, _ = reduced
    assert r["creep_damping_polach_2d"] < r["creep_damping"] < 0
    op = r["operating_point"]
    assert op["outer_flange"]
    # the inner tread contact rolls on its own radius: V0 = Omega (rC - l) within 2 % (the
    # rim centre's speed is measured, the contact points' radii are measured separately)
    assert op["V0"] == pytest.approx(op["Omega"] * (op["rC"] - op["l"]), rel=0.02)
    assert r["V0_minimal"] == pytest.approx(op["V0"], rel=0.02)


@pytest.mark.slow
def test_reduction_does_not_change_between_half_a_second_and_one_second_of_settling():
    # The state linearised about is quasi-steady: between 0.5 s and 1.0 s in the curve the
    # structural parameters move by <= 0.3 % and the frequencies by <= 0.15 % (measured);
    # the dampings move more (dA -1.8 %, zeta1 -1.8 %, the creep coefficient +3.6 %) because
    # the operating point still drifts slowly (the curve-entry test: growth -1.90 1/s at
    # 0.5 s, -1.83 1/s at 2 s).  Bounds: 1 % structure and modes, 5 % dampings.
    from trambogie.bogie.reduce import settle_check
    from trambogie.scenario import load_scenario
    first, later = settle_check(load_scenario(GENERIC), 0.5, 1.0)
    a, b = first.chain.chain.as_dict(), later.chain.chain.as_dict()
    for k in ("mA", "mR", "cA", "cR"):
        assert b[k] == pytest.approx(a[k], rel=0.01), k
    for k in ("dA", "dR"):
        assert b[k] == pytest.approx(a[k], rel=0.05), k
    for ma, mb in zip(first.identification.modes, later.identification.modes, strict=True):
        assert mb.mode.frequency_hz == pytest.approx(ma.mode.frequency_hz, rel=0.01)
        assert mb.mode.mass == pytest.approx(ma.mode.mass, rel=0.01)
        assert mb.mode.damping_ratio == pytest.approx(ma.mode.damping_ratio, rel=0.05)
    assert later.point.creep_damping == pytest.approx(first.point.creep_damping, rel=0.05)


@pytest.mark.parametrize("args, message", [
    (["--band", "150", "30"], "--band 150 30: need 0 < LO < HI"),
    (["--settle", "0"], "--settle 0.0: must be > 0 s"),
    (["--settle-check", "0.3"], "--settle-check 0.3: must be after --settle 0.5 s"),
])
def test_bad_options_fail_before_the_settling_run(args, message, capsys, tmp_path):
    assert main(["reduce", GENERIC, "--out", str(tmp_path / "r"), *args]) == 2
    err = capsys.readouterr().err
    assert message in err and "settling" not in err


def test_out_under_a_file_fails_before_the_settling_run(capsys, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["reduce", GENERIC, "--out", str(blocker / "sub")]) == 2
    assert "--out" in capsys.readouterr().err


def test_shipped_generic_reduction_is_current(reduced):
    # Regression test (not a validation): models/minimal_reduced_generic.toml is this
    # command's output for the generic bogie.  Within 1 % of a fresh reduction, or the bogie
    # (or the reduction) has changed and the file must be regenerated (its header says how).
    from trambogie.minimal.params import load_minimal
    from trambogie.params import MODELS_DIR
    r, _ = reduced
    shipped = load_minimal(MODELS_DIR / "minimal_reduced_generic.toml")
    for k in ("mA", "mR", "cA", "cR", "dA", "dR", "gamma", "FN", "k2"):
        assert getattr(shipped, k) == pytest.approx(r[k], rel=0.01), k
