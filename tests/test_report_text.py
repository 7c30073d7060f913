"""Text an engineer reads (issue 9 §4): what ``minimal stability``, ``minimal energy``,
``minimal polach-fit``, run notes and ``modes`` print."""

from __future__ import annotations

import json
import re

import pytest

from trambogie.cli import main
from trambogie.minimal import linear
from trambogie.minimal.params import load_minimal
from trambogie.minimal.steady import steady_state
from trambogie.params import SCENARIOS_DIR, ParameterError

SCENARIO = SCENARIOS_DIR / "curve_entry_r25_4ms.toml"


def test_stability_prints_the_deflections_not_the_positions(capsys):
    # y_A0 = 1.499774 m read like a 1.5 m offset: it is measured from the outer wheel, and
    # the hub's deflection under the curving force is y_A0 - l
    assert main(["minimal", "stability"]) == 0
    text = capsys.readouterr().out
    assert "hub deflection y_A0 - l = -0.2260 mm" in text
    assert "rim on its layer y_R0 - y_A0 = -0.2347 mm" in text
    assert "1.499" not in text
    assert main(["minimal", "stability", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    p = load_minimal()
    s = steady_state(p)
    assert r["hub_deflection"] == pytest.approx(s.yA0 - p.l, rel=1e-12)
    assert r["rim_deflection_on_hub"] == pytest.approx(s.yR0 - s.yA0, rel=1e-12)


@pytest.mark.parametrize("argv", [["minimal", "stability"], ["minimal", "polach-fit"],
                                  ["minimal", "energy"], ["minimal", "map", "--n", "8"]])
def test_one_notation_for_the_creepage(capsys, argv):
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert not re.search(r"\bnu(_y|_yc|_y0)?\b", text), text  # ν_y, never "nu_y"
    assert "dF/dnu" not in text


@pytest.mark.parametrize("cA_factor", [0.5, 1.0, 2.0, 4.5])
def test_energy_explains_eta_and_eps_and_the_mode_gains_iff_it_grows(capsys, cA_factor):
    cA = cA_factor * load_minimal().cA
    assert main(["minimal", "energy", "--set", f"cA={cA!r}"]) == 0
    text = capsys.readouterr().out
    assert "around eps" not in text
    assert "η = |y_A|/|y_R|" in text and "phase ε" in text
    assert main(["minimal", "energy", "--set", f"cA={cA!r}", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    # over one cycle of a linear mode the energy gained equals 2σ × its energy: W of (11)
    # at the eigenmode's (η, ε) has the sign of the eigenvalue's real part (0.5 and 4.5 cA
    # lie outside the unstable range 0.89 ... 3.76 cA)
    growth = linear.dominant_mode(linear.linearise(load_minimal(overrides=[f"cA={cA!r}"])))
    assert (r["dominant_mode_energy_coefficient"] > 0) == (growth.growth_rate_per_s > 0)


def test_cross_key_check_names_the_set_option():
    # the bilinear law's friction check runs where the law is used (a Polach-law analysis
    # does not use k1, k2) and names the file and the --set option that changed it
    from trambogie.minimal.laws import lateral_law

    p = load_minimal(overrides=["k2=0.01"])
    with pytest.raises(ParameterError, match=r"\(with --set k2\): parameter 'k2' = 0.01"):
        lateral_law(p, "bilinear")


def test_bilinear_friction_limit_at_its_closed_form_ends():
    # F_y0 = F_N (k1 + k2 (x0 - 1)), x0 = |sin γ| k3 / F_N: 0 <= F_y0 <= μ0 F_N gives
    # k2 in [-k1/(x0 - 1), (μ0 - k1)/(x0 - 1)]
    import math

    p = load_minimal()
    x0 = abs(math.sin(p.gamma)) * p.k3 / p.FN
    lo, hi = -p.k1 / (x0 - 1.0), (p.mu0 - p.k1) / (x0 - 1.0)
    from trambogie.minimal.steady import steady_state

    for k2 in (lo * (1 - 1e-9), hi * (1 - 1e-9)):
        steady_state(load_minimal(overrides=[f"k2={k2!r}"]), "bilinear")
    for k2 in (lo * (1 + 1e-6), hi * (1 + 1e-6)):
        with pytest.raises(ParameterError, match="'k2'"):
            steady_state(load_minimal(overrides=[f"k2={k2!r}"]), "bilinear")


def test_run_notes_use_the_runs_words():
    import numpy as np

    from trambogie.bogie.names import default_axle_names, resolve_roles
    from trambogie.scenario.metrics import AnalysisSettings, run_metrics

    t = np.arange(0.0, 3.0, 5e-4)
    data = {"t": t, "yRc_dot": np.where(t < 1.0, 0.0, 1e-2 * np.exp(-(t - 1.0) / 0.01))
            + 0.17}
    roles = resolve_roles(default_axle_names((2,)), "left")
    notes = run_metrics(data, roles, AnalysisSettings(0.5, 0.3, 0.5)).get(
        "metric_notes")
    assert notes
    for note in notes:
        assert "'x'" not in note and "'t'" not in note and "envelope:" not in note, note
        assert not re.match(r"^(oscillation|steady state): ", note), note


def test_modes_label_the_curve_only(capsys):
    from trambogie.bogie.modes import LABEL_RIM, LABEL_WHEELSET

    assert main(["modes", str(SCENARIO), "--settle", "0.3", "--json", "--fmax", "150"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert not [m for m in out["straight"] if m["label"]]  # no counterpart on the straight
    labels = {m["label"]: m for m in out["curve"] if m["label"]}
    assert set(labels) == {LABEL_WHEELSET, LABEL_RIM}
    assert all(m["frequency_hz"] <= 150 or m["label"] for m in out["curve"])
    assert main(["modes", str(SCENARIO), "--fmax", "-1"]) == 2
