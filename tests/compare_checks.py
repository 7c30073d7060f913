"""Checks of a comparison's rows against the files its stages wrote (shared by
tests/test_compare_run.py and tests/test_compare_matrix.py)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from trambogie.minimal.linear import linearise, modes
from trambogie.minimal.modal import limit_cycle_prediction
from trambogie.minimal.params import load_minimal
from trambogie.scenario.compare import REQUIRED, inner_contact
from trambogie.viz.compare_figures import BEFORE_ENTRY_S, overlay_series


def same(a, b, rel=1e-12) -> bool:
    """Equal numbers, or both missing (NaN is written as null)."""
    if a is None or (isinstance(a, float) and math.isnan(a)):
        return b is None or (isinstance(b, float) and math.isnan(b))
    return b is not None and a == pytest.approx(b, rel=rel)


def check_minimal_predictions(row: dict) -> None:
    """The row's minimal values are the minimal library's for the written parameter file."""
    p = load_minimal(row["reduction"]["parameter_file"])
    dom = modes(linearise(p))[0]
    pred = limit_cycle_prediction(p)
    assert row["minimal_unstable"] is (dom.growth_rate_per_s > 0)
    assert same(row["minimal_frequency_hz"], dom.frequency_hz)
    assert same(row["predicted_growth_rate"], pred["growth_rate_per_s"])
    assert same(row["predicted_amplitude"], pred["vR_amplitude_closed_form"])
    assert same(row["minimal"]["prediction"]["vR_amplitude_exact"], pred["vR_amplitude_exact"])
    for key, value in row["reduced_parameters"].items():
        assert same(value, getattr(p, key)), key


def check_detailed_follows_the_run(row: dict) -> None:
    """Verdict, frequency, growth and amplitude are the run's summary metrics."""
    summary = json.loads((Path(row["detailed"]["results_dir"]) / "summary.json").read_text())
    assert row["detailed"]["status"] == summary["status"]
    expected = summary["self_excited"] if summary["status"] == "completed" else None
    assert row["detailed_self_excited"] is expected
    for mine, theirs in (("detailed_frequency_hz", "vibration_frequency_hz"),
                         ("detailed_growth_rate", "growth_rate_per_s"),
                         ("detailed_amplitude", "limit_cycle_vRc_amplitude")):
        assert same(row[mine], summary[theirs]), mine
    if expected is not None:
        assert row["agree"] is (expected == row["minimal_unstable"])
        assert (row["disagreement"] is None) is row["agree"]


def check_overlay_is_the_saved_series(row: dict) -> None:
    s = overlay_series(row)
    with np.load(Path(row["detailed"]["results_dir"]) / "timeseries.npz") as npz:
        t, v = npz["t"] - row["detailed"]["curve_entry_time_s"], npz["yRc_dot"]
    keep = t >= -BEFORE_ENTRY_S
    np.testing.assert_array_equal(s["detailed_t"], t[keep])
    np.testing.assert_array_equal(s["detailed_v"], v[keep])
    minimal_dir = Path(row["minimal"]["simulation"]["results_dir"])
    Vc = json.loads((minimal_dir / "summary.json").read_text())["steady_state"]["Vc"]
    assert Vc == row["minimal"]["steady_state"]["Vc"]
    with np.load(minimal_dir / "timeseries.npz") as npz:
        n = s["minimal_t"].size
        np.testing.assert_array_equal(s["minimal_t"], npz["t"][:n])
        np.testing.assert_array_equal(s["minimal_v"], npz["vR"][:n] - Vc)
        # ẏ_R - V_c is V0 nu_y (eq. 3): the saved creepage says the same to rounding
        np.testing.assert_allclose(s["minimal_v"], row["minimal"]["steady_state"]["V0"]
                                   * npz["creepage"][:n], rtol=1e-9, atol=1e-12)
    # the detailed ẏ_Rc sits on the same offset: its median in the curve is within 15 % of
    # the minimal model's -V_c (both the lateral slip velocity V0 nu_y of the steady state;
    # the reduction's operating point and the run's later state differ by the drift of the
    # angle of attack)
    in_curve = s["detailed_t"] > 0.5 * s["detailed_t"][-1]
    assert float(np.median(s["detailed_v"][in_curve])) == pytest.approx(-Vc, rel=0.15)
    # the minimal model covers the detailed run's whole time in the curve
    assert s["minimal_t"][-1] == pytest.approx(s["detailed_t"][-1], abs=1e-3)


def check_budget(row: dict) -> None:
    """Mode 1's budget is the labelled mode's, in the spectrum, with the minimal's beside."""
    mode1 = row["detailed_linear"]["mode1"]
    budget = row["damping_budget_mode1"]
    assert budget == mode1["damping_budget"]
    inner = inner_contact(row["reduction"])
    # falling friction: the inner leading contact feeds the mode in both models
    assert budget[inner] < 0 and row["minimal"]["creep_damping"] < 0
    twins = [m for m in row["reduction"]["spectrum"]
             if m["frequency_hz"] == pytest.approx(mode1["frequency_hz"], rel=1e-6)]
    assert len(twins) == 1 and twins[0]["growth_rate_per_s"] == pytest.approx(
        mode1["growth_rate_per_s"], rel=1e-6)


def check_disagreement(row: dict) -> None:
    """A disagreement's named element(s) flip the deciding mode's budget to the minimal
    model's sign, and the deciding mode grows exactly when the run is self-excited."""
    reason = row["disagreement"]
    if reason is None:
        return
    mode = reason["deciding_mode"]
    assert reason["text"]
    if mode is None:
        assert row["detailed_self_excited"] and not row["detailed_linear"]["growing_modes"]
        return
    assert (mode["growth_rate_per_s"] > 0) is row["detailed_self_excited"]
    budget = mode["damping_budget"]
    assert reason["element"], reason["text"]
    rest = budget["total"] - sum(budget[k] for k in reason["element"])
    assert (rest < 0) is row["minimal_unstable"]
    for k in reason["element"]:
        assert k in reason["text"]


def check_row(row: dict) -> None:
    assert row["status"] == "complete", row.get("message")
    assert set(REQUIRED) <= set(row)
    check_minimal_predictions(row)
    check_detailed_follows_the_run(row)
    check_overlay_is_the_saved_series(row)
    check_budget(row)
    check_disagreement(row)
