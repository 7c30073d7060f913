"""The bogie calibrated to Table 1's two modes (issue 10 §2-§3), trambogie/bogie/calibrate.py.

- Targets: Table 1's two structural modes at the rim contact, computed by the library from
  minimal_baseline.toml (not typed in): checked against the 2-DOF closed forms, which holds
  independently of any calibration.
- The shipped calibrated model (tram_bogie_table1.toml, the headline scenario's) reduces to
  the targets: a DESIGN test of the calibration - it confirms what the parameters were fitted
  to give, not an independent reference.
- The calibrated model in the curve with creep forces: no mode of 20-200 Hz other than the
  self-excited mode 1 grows (hub tilt, rim camber, trailing axle: all must decay).  Not a
  target of the fit (growth rates never enter the objective): a check of the result.
- cA_scale: the solved section scale reaches the asked c_A ratio and c_A grows with it.
"""

import math

import numpy as np
import pytest

from trambogie.bogie import calibrate as cal
from trambogie.minimal.params import load_minimal

HEADLINE = "curve_entry_r25_4ms"


def test_targets_are_table1s_two_modes():
    # 2-DOF chain of Table 1 (structure only): the product and sum rules of the chain's
    # eigenvalues and 1/m1 + 1/m2 = 1/mR hold exactly for the undamped chain whatever the
    # numbers; the targets are the damped modes (poles and complex residues), which differ
    # from the undamped ones by O(zeta^2) (zeta2^2 = 5e-3): tolerance 5e-3.
    p = load_minimal()
    t = cal.table1_targets()
    w1, w2 = (2 * math.pi * t[k] for k in ("f1", "f2"))
    assert 1 / t["m1"] + 1 / t["m2"] == pytest.approx(1 / p.mR, rel=5e-3)
    assert (w1 * w2) ** 2 == pytest.approx(p.cA * p.cR / (p.mA * p.mR), rel=5e-3)
    assert w1**2 + w2**2 == pytest.approx((p.cA + p.cR) / p.mA + p.cR / p.mR, rel=5e-3)
    assert 0 < t["zeta1"] < t["zeta2"] < 0.2


@pytest.fixture(scope="module")
def calibrated():
    pytest.importorskip("trambogie.bogie.model")
    return cal.evaluate(HEADLINE, with_modes=True)


# Tolerances of the shipped fit: what the calibration reached (trambogie calibrate: every
# target within 1 %) plus the settle state's ringing between solver builds (~0.3 %).
TOLERANCE = {"f1": 0.02, "f2": 0.02, "m1": 0.03, "m2": 0.03, "zeta1": 0.05, "zeta2": 0.05}


@pytest.mark.design
def test_shipped_calibrated_model_reduces_to_the_targets(calibrated):
    """DESIGN test of the calibration: the headline scenario's model
    (tram_bogie_table1.toml) was fitted to these six numbers."""
    goal = cal.table1_targets()
    for k, v in goal.items():
        assert calibrated.targets[k] == pytest.approx(v, rel=TOLERANCE[k]), k
    # Table 1's own chain within 10 % (the issue's done-when): mA, mR, cA, cR
    p = load_minimal()
    for k in ("mA", "mR", "cA", "cR"):
        assert calibrated.chain[k] == pytest.approx(getattr(p, k), rel=0.10), k


@pytest.mark.design
def test_reduce_command_reproduces_table1_on_the_headline(tmp_path, capsys, calibrated):
    """DESIGN test (issue 10's done-when): ``trambogie reduce curve_entry_r25_4ms --json``
    (the rational fit, not the calibration's exact decomposition) gives the detailed model's
    two modes within 5 % in frequency and m_A, m_R, c_A, c_R within 10 % of Table 1; and the
    fit agrees with the calibration's cheap evaluation (the equivalence the calibration
    relies on) within 1 % (measured 0.05 %)."""
    import json

    from trambogie.cli import main
    capsys.readouterr()
    assert main(["reduce", HEADLINE, "--json", "--out", str(tmp_path)]) == 0
    r = json.loads(capsys.readouterr().out)
    f = r["mode_frequencies_hz"]
    for det, t1 in zip(f["detailed"], f["table1"], strict=True):
        assert det == pytest.approx(t1, rel=0.05)
    p = load_minimal()
    for k in ("mA", "mR", "cA", "cR"):
        assert r[k] == pytest.approx(getattr(p, k), rel=0.10), k
    for i, k in enumerate(("f", "m", "zeta"), start=0):
        table = ("mode_frequencies_hz", "modal_masses_kg", "damping_ratios")[i]
        for j in (0, 1):
            assert r[table]["detailed"][j] == pytest.approx(
                calibrated.targets[f"{k}{j + 1}"], rel=0.01), (k, j)


def test_no_other_mode_of_20_to_200_hz_grows_with_creep(calibrated):
    # every oscillatory mode of the full linearisation (all contacts' creep forces) in the
    # band; mode 1's members (the in-phase leading/trailing pair) are what self-excites
    others = calibrated.others()
    assert len(others) >= 10  # the band holds the hub-tilt/rim-camber cluster and more
    growing = [(round(m.frequency_hz, 2), round(m.growth_rate, 3), m.label)
               for m in calibrated.unstable()]
    assert not growing, growing


def test_cA_scale_reaches_its_ratio_and_grows_with_the_section():
    from trambogie.scenario import load_scenario
    sc = load_scenario(HEADLINE)
    sol = cal.solve_cA_scale(sc, 1.5)
    assert sol.ratio == pytest.approx(1.5, rel=cal.CA_TOLERANCE)
    assert sol.scale > 1.0
    s, r = np.array(sol.history).T
    order = np.argsort(s)
    assert np.all(np.diff(r[order]) > 0)  # c_A increases with the section scale
    # masses fixed: the reduced masses move little when only the sections change
    assert sol.reached["mR"] == pytest.approx(sol.baseline["mR"], rel=0.15)


def test_cA_scale_bad_value_is_one_line_error():
    from trambogie.bogie.params import load_bogie
    from trambogie.params import ParameterError
    with pytest.raises(ParameterError, match="cA_scale"):
        load_bogie(overrides=["cA_scale=-1"])
    with pytest.raises(ParameterError, match="not both"):
        load_bogie(overrides=["cA_scale=1.5", "axle_stiffness_scale=2"])


def test_calibrate_command_rejects_bad_options(capsys):
    from trambogie.cli import main
    assert main(["calibrate", "--starts", "-1"]) == 2
    assert "--starts" in capsys.readouterr().err
