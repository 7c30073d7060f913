"""The comparison's analysis without the detailed model's runs: the minimal predictions on a
reduced parameter file against the minimal library and Table 1's contact-point modes, the
disagreement reasoning on budgets with known answers, the reduction's combination rule,
resume fingerprints, figures from saved series, and bad input failing before any run.

The runs themselves (two deciding variants, shortened) are in tests/test_compare_run.py.
"""

from __future__ import annotations

import io
import json
import math

import numpy as np
import pytest

from trambogie.cli import main
from trambogie.errors import UserError
from trambogie.minimal.params import load_minimal
from trambogie.params import MODELS_DIR, ParameterError
from trambogie.scenario import compare as cmp

AXLES = ["bogie1.axle1", "bogie1.axle2"]  # the generic bogie's axles (trambogie.bogie.names)
REDUCED_GENERIC = MODELS_DIR / "minimal_reduced_generic.toml"


# ---- minimal model on a reduced parameter file --------------------------------------

def test_minimal_linear_reports_the_librarys_values_for_a_reduced_file():
    from trambogie.minimal.linear import linearise, modes, trace_condition
    from trambogie.minimal.modal import limit_cycle_prediction
    p = load_minimal(REDUCED_GENERIC)
    got = cmp.minimal_linear(p)
    dom = modes(linearise(p))[0]
    pred = limit_cycle_prediction(p)
    assert got["eigen_frequency_hz"] == dom.frequency_hz
    assert got["eigen_growth_rate_per_s"] == dom.growth_rate_per_s
    assert got["unstable"] is (dom.growth_rate_per_s > 0)
    assert got["prediction"]["growth_rate_per_s"] == pred["growth_rate_per_s"]
    assert got["trace_M_inv_D"] == trace_condition(linearise(p))
    # the class from Routh-Hurwitz agrees with the eigenvalues' verdict
    assert (got["class"] != "stable") is got["unstable"]


def test_contact_referred_modes_of_table1_are_the_notes_values_and_give_eq19():
    # Table 1 seen from the rim's contact point (computed from Table 1 alone, notes on
    # Table 1's modes): mode 1 358.8 kg, structural damping 4765 N s/m; mode 2 191.8 kg,
    # 20 064 N s/m; creep damping k2 k3 / V0 = -4925 N s/m with V0 ~ Omega (rC - l) (the
    # steady state's V0 differs from that estimate by < 0.1 %).  Four significant digits are
    # quoted there, hence 2e-3.  (19) in contact-point form must equal the modal library's
    # sigma_i to rounding: it is the same formula divided by k_F.
    from trambogie.minimal.modal import limit_cycle_prediction
    p = load_minimal()
    ref = cmp.contact_referred(p)
    m1, m2 = ref["modes"]
    assert m1["mass"] == pytest.approx(358.8, rel=2e-3)
    assert m1["structure_damping"] == pytest.approx(4765, rel=2e-3)
    assert m2["mass"] == pytest.approx(191.8, rel=2e-3)
    assert m2["structure_damping"] == pytest.approx(20064, rel=2e-3)
    assert ref["creep_damping"] == pytest.approx(-4925, rel=2e-3)
    pred = limit_cycle_prediction(p)["modes"]
    for mine, lib in zip(ref["modes"], pred, strict=True):
        assert mine["growth_rate_per_s"] == pytest.approx(lib["growth_rate_per_s"], rel=1e-12)
    # 1/m_R = 1/m_1 + 1/m_2 (the chain's rim mass is the sum rule of the two modes)
    assert 1 / m1["mass"] + 1 / m2["mass"] == pytest.approx(1 / p.mR, rel=1e-9)


def test_minimal_duration_covers_a_growing_mode_up_to_its_cycle():
    assert cmp.minimal_duration(-2.0, 5.0) == 5.0
    assert cmp.minimal_duration(0.3, 5.0) == pytest.approx(cmp.MINIMAL_GROWTH_SPAN / 0.3)
    assert cmp.minimal_duration(1e-4, 5.0) == cmp.MAX_MINIMAL_S
    assert cmp.minimal_duration(50.0, 5.0) == 5.0


# ---- disagreement reasoning -----------------------------------------------------------

BUDGET = {"contact_bogie1.axle1.left": -4000.0, "layer_bogie1.axle1.right": 5000.0,
          "primary_bogie1.axle1_+1": 500.0, "contact_bogie1.axle2.right": -300.0, "total": 1200.0}


def test_the_element_whose_removal_flips_the_sign_is_named():
    # decays (+1200 N s/m); towards "grows": only the 5000 N s/m layer flips it alone
    flip = cmp.sign_flipping_elements(BUDGET, to_unstable=True, inner="contact_bogie1.axle1.left")
    assert flip["flips"]
    assert [e["element"] for e in flip["single"]] == ["layer_bogie1.axle1.right"]
    assert flip["named"] == ["layer_bogie1.axle1.right"]
    assert flip["total_without_named"] == pytest.approx(-3800.0)


def test_the_inner_contact_is_named_only_when_nothing_else_flips():
    # towards "decays" from -1000: removing the inner contact (-4000) or the trailing one
    # (-1500) flips it; the minimal model carries the inner contact itself, so the other
    budget = {"contact_bogie1.axle1.left": -4000.0, "contact_bogie1.axle2.right": -1500.0,
              "layer_bogie1.axle1.right": 4500.0, "total": -1000.0}
    flip = cmp.sign_flipping_elements(budget, to_unstable=False, inner="contact_bogie1.axle1.left")
    assert [e["element"] for e in flip["single"]] == ["contact_bogie1.axle1.left",
                                                      "contact_bogie1.axle2.right"]
    assert flip["named"] == ["contact_bogie1.axle2.right"]
    only_inner = {"contact_bogie1.axle1.left": -4000.0, "layer_bogie1.axle1.right": 3000.0, "total": -1000.0}
    assert cmp.sign_flipping_elements(only_inner, False, "contact_bogie1.axle1.left")["named"] == [
        "contact_bogie1.axle1.left"]


def test_without_a_single_flipping_element_the_smallest_set_of_the_largest_is_named():
    # +700 N s/m, no element above 700: removing the largest positive ones in turn,
    # 700 - 600 = +100, - 500 = -400: the first two are named
    budget = {"a": 600.0, "b": 500.0, "c": 400.0, "d": -800.0, "total": 700.0}
    flip = cmp.sign_flipping_elements(budget, to_unstable=True)
    assert flip["single"] == []
    assert flip["named"] == ["a", "b"]
    assert flip["total_without_named"] == pytest.approx(-400.0)


def test_no_flip_when_the_budget_already_has_the_sign():
    flip = cmp.sign_flipping_elements(BUDGET, to_unstable=False)
    assert not flip["flips"] and flip["named"] == []


def test_damping_swaps_are_eq19_with_one_part_exchanged():
    mode = {"mass": 500.0, "damping_budget": BUDGET}
    minimal = {"mass": 400.0, "structure_damping": 6000.0, "creep_damping": -3000.0,
               "growth_rate_per_s": -3.75}
    s = cmp.damping_swaps(mode, minimal, "contact_bogie1.axle1.left")
    assert s["detailed"] == pytest.approx(-1200.0 / 1000.0)
    assert s["with_minimal_creep"] == pytest.approx(-(5200.0 - 3000.0) / 1000.0)
    assert s["with_minimal_structure"] == pytest.approx(-(-4000.0 + 6000.0) / 1000.0)
    assert s["minimal"] == -3.75


def test_combined_growth_rate_is_the_reductions_combination_rule():
    # the reduction combines a near-degenerate group by sigma = sum(sigma_i/m_i)/sum(1/m_i)
    # (trambogie.reduction.identify.combine); the comparison's estimate of the group's growth
    # with creep must use the same rule
    from trambogie.reduction import PairMode, combine
    pairs = [PairMode(complex(0.9, 289.25), residue=complex(0, -1.0 / (2 * 289.25 * 950.0)),
                      inverse_mass=1 / 950.0),
             PairMode(complex(-1.36, 290.70), residue=complex(0, -1.0 / (2 * 290.70 * 592.0)),
                      inverse_mass=1 / 592.0)]
    members = [{"frequency_hz": p.damped_frequency_hz, "growth_rate_per_s": p.eigenvalue.real,
                "mass": p.mass} for p in pairs]
    assert cmp.combined_growth_rate(members) == pytest.approx(combine(pairs).eigenvalue.real,
                                                              rel=1e-9)
    assert cmp.combined_growth_rate([{"mass": None, "growth_rate_per_s": 1.0}]) is None


def _reduction(spectrum, window=(45.5, 47.3)):
    axle = {**spectrum[0]}
    return {"inner_side": "left", "axle_names": AXLES, "contact_modes": {"axle": axle},
            "mode1_group": {"window_hz": list(window)}, "spectrum": spectrum,
            "operating_point": {"time_s": 0.5}}


def _minimal(unstable: bool, sigma: float):
    return {"unstable": unstable, "eigen_growth_rate_per_s": sigma,
            "contact_referred": {"modes": [{"mass": 363.0, "structure_damping": 4950.0,
                                            "creep_damping": -3388.0, "damping": 1562.0,
                                            "growth_rate_per_s": sigma}]}}


PAIR = [{"frequency_hz": 46.04, "growth_rate_per_s": 0.90, "mass": 950.0, "eta": 0.92,
         "damping_budget": {"contact_bogie1.axle1.left": -4621.0, "contact_bogie1.axle2.right": -6749.0,
                            "layer_bogie1.axle2.left": 2924.0, "rest": 6732.0, "total": -1714.0}},
        {"frequency_hz": 46.27, "growth_rate_per_s": -1.36, "mass": 592.0, "eta": 0.92}]


def test_reason_of_a_growing_member_of_a_pair_names_the_pair_and_the_feeding_element():
    # measured figures of the table1_modal variant (reduction at 0.5 s): the run self-excites
    # in the 46.04 Hz member (+0.90 1/s) while the reduction combines it with the 46.27 Hz
    # one (-1.36 1/s) into a decaying mode; the trailing outer contact's -6749 N s/m is the
    # largest element whose removal alone makes the mode decay
    red = _reduction(PAIR)
    det = {"self_excited": True, "vibration_frequency_hz": 46.03, "growth_rate_per_s": 0.66}
    reason = cmp.disagreement_reason(red, det, _minimal(False, -2.1))
    kinds = [f["kind"] for f in reason["findings"]]
    assert "near-degenerate pair" in kinds and "elements" in kinds
    assert reason["deciding_mode"]["frequency_hz"] == 46.04
    assert reason["element"] == ["contact_bogie1.axle2.right"]
    assert reason["sign_flip"]["total_without_named"] == pytest.approx(-1714.0 + 6749.0)
    pair = next(f for f in reason["findings"] if f["kind"] == "near-degenerate pair")
    expected = (0.90 / 950 - 1.36 / 592) / (1 / 950 + 1 / 592)
    assert pair["combined_growth_rate_per_s"] == pytest.approx(expected)
    assert "contact_bogie1.axle2.right" in reason["text"]


def test_reason_when_the_run_self_excites_with_no_growing_linear_mode():
    red = _reduction([{**PAIR[1]}])
    det = {"self_excited": True, "vibration_frequency_hz": 46.2, "growth_rate_per_s": 0.2}
    reason = cmp.disagreement_reason(red, det, _minimal(False, -2.1))
    assert reason["deciding_mode"] is None
    assert [f["kind"] for f in reason["findings"]] == ["no growing mode"]


def test_reason_when_the_minimal_model_grows_and_the_detailed_mode_decays():
    mode = {"frequency_hz": 47.0, "growth_rate_per_s": -1.9, "mass": 1059.0, "eta": 0.92,
            "damping_budget": {"contact_bogie1.axle1.left": -4665.0, "layer_bogie1.axle1.right": 1917.0,
                               "primary_bogie1.axle2_+1": 2042.0, "layer_bogie1.axle2.left": 2023.0,
                               "rest": 2710.0, "total": 4027.0}}
    red = _reduction([mode])
    det = {"self_excited": False, "vibration_frequency_hz": 47.0, "growth_rate_per_s": -1.83}
    reason = cmp.disagreement_reason(red, det, _minimal(True, 0.3))
    # no element alone exceeds the total: the two largest positive ones are named
    assert reason["sign_flip"]["single"] == []
    assert reason["element"] == ["rest", "primary_bogie1.axle2_+1"]
    assert reason["sign_flip"]["total_without_named"] < 0


def test_detailed_verdict_follows_the_metric_only_for_a_completed_run():
    assert cmp.detailed_verdict({"status": "completed", "self_excited": True}) is True
    assert cmp.detailed_verdict({"status": "completed", "self_excited": False}) is False
    assert cmp.detailed_verdict({"status": "derailed", "self_excited": True}) is None
    assert cmp.detailed_verdict({"status": "completed", "self_excited": None}) is None
    assert cmp.verdict_words(True, None, "derailed") == ("unstable", "n/a (derailed)")
    assert cmp.verdict_words(False, True) == ("stable", "self-excited")


# ---- variants, fingerprints, stages on disk ---------------------------------------------

def test_labels_and_slugs():
    assert cmp.split_label("cA x 1.5=curve_entry_r25_4ms") == ("cA x 1.5", "curve_entry_r25_4ms")
    assert cmp.split_label("curve_entry_r25_4ms") == (None, "curve_entry_r25_4ms")
    assert cmp.slug_of("c_A × 1.5") == "c_A_1.5"
    v = cmp.load_variants(["base=curve_entry_r25_4ms", "curve_entry_r25_4ms_A0.2"])
    assert [x.label for x in v] == ["base", "curve_entry_r25_4ms_A0.2"]
    with pytest.raises(UserError, match="two variants are labelled 'x'"):
        cmp.load_variants(["x=curve_entry_r25_4ms", "x=curve_entry_r25_4ms_A0.2"])
    with pytest.raises(ParameterError, match="no_such_scenario"):
        cmp.load_variants(["no_such_scenario"])


def test_fingerprint_follows_the_inputs_and_resume_needs_a_finished_stage(tmp_path):
    base = cmp.load_variants(["curve_entry_r25_4ms"])[0].scenario
    other = cmp.load_variants(["curve_entry_r25_4ms"], ["A=0.2"])[0].scenario
    opts = cmp.CompareOptions()
    fp = cmp.fingerprint("reduction", base, cmp.stage_options("reduction", opts))
    assert fp == cmp.fingerprint("reduction", base, cmp.stage_options("reduction", opts))
    assert fp != cmp.fingerprint("reduction", other, cmp.stage_options("reduction", opts))
    assert fp != cmp.fingerprint("reduction", base, cmp.stage_options(
        "reduction", cmp.CompareOptions(settle=1.0)))
    # the detailed run does not depend on the reduction's settings
    assert cmp.fingerprint("detailed", base, cmp.stage_options("detailed", opts)) == \
        cmp.fingerprint("detailed", base, cmp.stage_options("detailed", cmp.CompareOptions(settle=1.0)))
    # values, not paths: the same model from another file gives the same fingerprint
    import shutil
    copy = tmp_path / "copy.toml"
    shutil.copy(base.model_path, copy)
    moved = cmp.load_variants(["curve_entry_r25_4ms"], [f"model={copy}"])[0].scenario
    assert fp == cmp.fingerprint("reduction", moved, cmp.stage_options("reduction", opts))
    cmp.save_stage(tmp_path, fp, True, {"x": 1.0, "y": math.nan})
    assert cmp.read_stage(tmp_path, fp) == {"x": 1.0, "y": None}
    assert cmp.read_stage(tmp_path, "other") is None
    cmp.save_stage(tmp_path, fp, False, {"x": 1.0})
    assert cmp.read_stage(tmp_path, fp) is None


def test_a_stage_names_its_files_relative_to_itself_so_the_directory_can_move(tmp_path):
    stage = tmp_path / "a" / "reduction"
    cmp.save_stage(stage, "fp", True, {"parameter_file": str(stage / cmp.PARAMETER_FILE),
                                       "results_dir": "/elsewhere/run"})
    saved = json.loads((stage / cmp.STAGE_FILE).read_text())["result"]
    assert saved == {"parameter_file": cmp.PARAMETER_FILE, "results_dir": "/elsewhere/run"}
    (tmp_path / "a").rename(tmp_path / "b")
    moved = tmp_path / "b" / "reduction"
    assert cmp.read_stage(moved, "fp")["parameter_file"] == str(moved.resolve() / cmp.PARAMETER_FILE)


# ---- figures from saved series ----------------------------------------------------------

def _saved_row(tmp_path):
    """A complete row whose series are files written here (the formats of the runs)."""
    det, mini = tmp_path / "detailed", tmp_path / "minimal"
    det.mkdir()
    mini.mkdir()
    t = np.arange(0.0, 4.0, 5e-4)
    t_e = 1.0
    v = np.where(t >= t_e, 0.02 * np.exp(-1.5 * (t - t_e)) * np.sin(2 * np.pi * 47 * (t - t_e)), 0)
    np.savez(det / "timeseries.npz", t=t, yRc_dot=v, step=np.arange(t.size))
    tm = np.arange(0.0, 10.0, 2.5e-4)
    vm = 0.01 * np.exp(-5.3 * tm) * np.cos(2 * np.pi * 47.7 * tm)
    np.savez(mini / "timeseries.npz", t=tm, vR=vm)
    (mini / "summary.json").write_text(json.dumps({"steady_state": {"Vc": -0.168}}))
    budget = {"contact_bogie1.axle1.left": -4665.0, "layer_bogie1.axle1.right": 1917.0,
              "primary_bogie1.axle2_+1": 2042.0, "secondary": 1469.0, "total": 763.0}
    row = {"name": "synthetic", "status": "complete", "minimal_unstable": False,
           "detailed_self_excited": False, "agree": True, "minimal_frequency_hz": 47.7,
           "verdicts": {"minimal": "stable", "detailed": "decays"},
           "detailed_frequency_hz": 47.0, "predicted_growth_rate": -5.3,
           "detailed_growth_rate": -1.5, "predicted_amplitude": None, "detailed_amplitude": 1e-4,
           "damping_budget_mode1": budget, "reduction": {"inner_side": "left", "axle_names": AXLES},
           "detailed_linear": {"mode1": {"frequency_hz": 47.0, "growth_rate_per_s": -1.9,
                                         "mass": 1059.0}},
           "detailed": {"results_dir": str(det), "curve_entry_time_s": t_e, "transient_s": 0.3},
           "minimal": {"eigen_growth_rate_per_s": -5.3,
                       "prediction": {"vR_amplitude_exact": None},
                       "simulation": {"results_dir": str(mini), "frequency_hz": 47.7,
                                      "compared": {"frequency_hz": 47.7, "amplitude": 1e-5}},
                       "contact_referred": {"modes": [{"structure_damping": 9000.0,
                                                       "creep_damping": -3543.0,
                                                       "damping": 5457.0}]}}}
    return row, (t, v, t_e), (tm, vm)


def test_overlay_series_are_the_saved_series_aligned_at_the_curve_entry(tmp_path):
    from trambogie.viz.compare_figures import BEFORE_ENTRY_S, overlay_series
    row, (t, v, t_e), (tm, vm) = _saved_row(tmp_path)
    s = overlay_series(row)
    keep = t - t_e >= -BEFORE_ENTRY_S
    np.testing.assert_array_equal(s["detailed_t"], t[keep] - t_e)
    np.testing.assert_array_equal(s["detailed_v"], v[keep])
    n = s["minimal_t"].size
    np.testing.assert_array_equal(s["minimal_t"], tm[:n])
    np.testing.assert_array_equal(s["minimal_v"], vm[:n] + 0.168)  # ẏ_R - V_c
    assert s["minimal_t"][-1] <= s["detailed_t"][-1] + 1e-9 < tm[n]


def test_budget_groups_sum_to_the_total_and_figures_are_written(tmp_path):
    from trambogie.viz.compare_figures import budget_groups, write_compare_figures
    row, _, _ = _saved_row(tmp_path)
    groups = budget_groups(row)
    assert sum(groups.values()) == pytest.approx(row["damping_budget_mode1"]["total"])
    assert groups["inner leading contact"] == -4665.0
    assert groups["outer leading contact"] == 0.0
    written = write_compare_figures({"variants": [row]}, tmp_path)
    assert sorted(p.name for p in written) == ["budget.png", "comparison.png", "overlay.png"]
    assert all(p.stat().st_size > 10_000 for p in written)
    assert write_compare_figures({"variants": [{**row, "status": "pending"}]}, tmp_path) == []


def test_report_has_a_row_per_variant_and_the_budget_table(tmp_path):
    from trambogie.scenario.compare_report import render_report
    row, _, _ = _saved_row(tmp_path)
    row["minimal"]["contact_referred"]["modes"][0].update(mass=500.0, growth_rate_per_s=-5.0)
    pending = {"name": "later", "status": "pending", "message": ""}
    text = render_report({"status": "partial", "variants": [row, pending], "options": {}},
                         "trambogie compare x", figures=["overlay.png"])
    assert "| synthetic | stable | decays | yes |" in text
    assert "| later | *pending* |" in text
    assert "| contact_bogie1.axle1.left (inner) | -4665 |" in text
    assert "| layer_bogie1.axle1.right (outer) | +1917 |" in text
    assert "![overlay.png](overlay.png)" in text


def test_progress_log_without_a_terminal_prints_stage_lines():
    from trambogie.scenario.compare_runner import ProgressLog
    buf = io.StringIO()
    log = ProgressLog(buf, total=2)
    log("start", "base", "detailed")
    for t in (0.1, 0.2, 0.3, 0.55, 0.8):
        log("progress", "base", "detailed", t, f"t = {t}")
    log("done", "base", "detailed", text="completed")
    lines = buf.getvalue().splitlines()
    assert lines[0] == "compare: base: detailed started"
    # one line per quarter of the run, not per call
    assert [ln for ln in lines if "%" in ln] == [
        "compare: base: detailed 10 % (t = 0.1)", "compare: base: detailed 30 % (t = 0.3)",
        "compare: base: detailed 55 % (t = 0.55)", "compare: base: detailed 80 % (t = 0.8)"]
    assert lines[-1] == "compare: base: detailed done (completed)"


# ---- bad input: one line, before any run ------------------------------------------------

@pytest.mark.parametrize("args, message", [
    (["no_such_scenario"], "no_such_scenario: file not found"),
    (["curve_entry_r25_4ms", "--set", "no_such_key=1"], "unknown parameter 'no_such_key'"),
    (["curve_entry_r25_4ms", "--band", "150", "30"], "--band 150 30: need 0 < LO < HI"),
    (["curve_entry_r25_4ms", "--settle", "0"], "--settle 0: must be > 0 s"),
    (["curve_entry_r25_4ms", "--jobs", "0"], "--jobs 0: must be at least 1"),
    (["curve_entry_r25_4ms", "--perturbation", "0"], "--perturbation 0: must be a non-zero"),
])
def test_bad_input_is_one_line_before_any_stage(args, message, capsys, tmp_path):
    assert main(["compare", *args, "--out", str(tmp_path / "c")]) == 2
    err = capsys.readouterr().err
    assert message in err and "started" not in err
    assert len(err.strip().splitlines()) == 1


def test_out_under_a_file_fails_before_any_stage(capsys, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["compare", "curve_entry_r25_4ms", "--out", str(blocker / "sub")]) == 2
    err = capsys.readouterr().err
    assert "--out" in err and "started" not in err
    assert main(["compare", "curve_entry_r25_4ms", "--out", str(blocker)]) == 2
    assert "exists and is not a directory" in capsys.readouterr().err


def test_json_of_a_fully_resumed_comparison_without_runs(tmp_path, capsys, monkeypatch):
    # every stage found finished: nothing is run; the minimal stage and the row are built
    # from the stage files (here the reduction of the shipped generic snapshot with a
    # synthetic detailed result), so --json is the required structure
    v = cmp.load_variants(["curve_entry_r25_4ms"])[0]
    opts = cmp.CompareOptions()
    out = tmp_path / "c"
    row, _, _ = _saved_row(tmp_path)
    red_dir, det_dir = out / v.slug / "reduction", out / v.slug / "detailed"
    mode1 = {"frequency_hz": 47.04, "growth_rate_per_s": -1.90, "mass": 1059.0, "eta": 0.92,
             "damping_budget": row["damping_budget_mode1"]}
    reduction = {"parameter_file": str(REDUCED_GENERIC), "parameters": {}, "inner_side": "left",
                 "axle_names": AXLES,
                 "contact_modes": {"axle": mode1}, "spectrum": [mode1],
                 "mode1_group": {"window_hz": [45.0, 48.0]}, "operating_point": {"time_s": 0.5},
                 "modes": {"identified": [{"frequency_hz": 47.74}, {"frequency_hz": 122.05}]}}
    detailed = {**row["detailed"], "status": "completed", "self_excited": False,
                "vibration_frequency_hz": 47.0, "growth_rate_per_s": -1.83,
                "limit_cycle_vRc_amplitude": 2e-4}
    for stage, d, result in (("reduction", red_dir, reduction), ("detailed", det_dir, detailed)):
        cmp.save_stage(d, cmp.fingerprint(stage, v.scenario, cmp.stage_options(stage, opts)),
                       True, result)
    import shutil
    shutil.copy(tmp_path / "detailed" / "timeseries.npz", det_dir / "timeseries.npz")
    detailed["results_dir"] = str(det_dir)
    assert main(["compare", "curve_entry_r25_4ms", "--out", str(out), "--resume", "--json"]) == 0
    captured = capsys.readouterr()
    result = json.loads(captured.out)
    assert "started" not in captured.err and "reused" in captured.err
    (r,) = result["variants"]
    assert set(cmp.REQUIRED) <= set(r)
    p = load_minimal(REDUCED_GENERIC)
    from trambogie.minimal.modal import limit_cycle_prediction
    assert r["predicted_growth_rate"] == pytest.approx(limit_cycle_prediction(p)["growth_rate_per_s"],
                                                       rel=1e-12)
    assert r["detailed_self_excited"] is False and r["agree"] is True and r["warnings"] == []
    assert (out / "report.md").is_file() and (out / "overlay.png").is_file()


def test_progress_log_on_a_terminal_keeps_one_status_line():
    from trambogie.scenario.compare_runner import ProgressLog

    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    term = Terminal()
    log = ProgressLog(term, total=4)
    log("start", "base", "detailed")
    log("start", "base", "reduction")
    log("progress", "base", "reduction", None, "reducing")
    log("progress", "base", "detailed", 0.4, "t = 3.2/8 s")
    status = term.getvalue().rsplit("\r\x1b[2K", 1)[-1]
    assert status.startswith("[0/4] base detailed  40 % ETA")
    assert status.endswith(" | base reduction: reducing")
    log("done", "base", "reduction", text="25 s")
    log.close()
    text = term.getvalue()
    assert "compare: base: reduction done (25 s)\n" in text
    assert text.endswith("\r\x1b[2K")  # the status line is cleared at the end


def test_a_failed_reduction_keeps_the_runs_own_verdict(tmp_path):
    from trambogie.scenario.compare_runner import Comparison
    v = cmp.load_variants(["curve_entry_r25_4ms"])[0]
    comparison = Comparison([v], tmp_path / "c", cmp.CompareOptions())
    state = comparison.states[v.slug]
    state.failed["reduction"] = "reduction: the band holds one resonance only"
    state.stages["detailed"] = {"status": "completed", "self_excited": True,
                                "vibration_frequency_hz": 46.0, "growth_rate_per_s": 0.6,
                                "limit_cycle_vRc_amplitude": 0.13}
    comparison._finish(state)
    row = json.loads((tmp_path / "c" / v.slug / cmp.VARIANT_FILE).read_text())
    assert row["status"] == "failed" and "one resonance only" in row["message"]
    assert row["detailed_self_excited"] is True and row["detailed_frequency_hz"] == 46.0
    assert row["minimal_unstable"] is None
    assert json.loads((tmp_path / "c" / "compare.json").read_text())["status"] == "failed"


def test_a_reduction_without_the_detailed_mode_1_is_flagged():
    # measured on EI x 4: the in-phase group at 50.6 Hz (547 kg) ranks third by 1/m behind
    # 112.6 Hz (331 kg) and 125.5 Hz (258 kg), so the chain stands for those two
    reduction = {"contact_modes": {"axle": {"frequency_hz": 50.09, "mass": 998.0,
                                            "growth_rate_per_s": -3.76}},
                 "modes": {"identified": [{"frequency_hz": 112.55}, {"frequency_hz": 125.48}]},
                 "mode1_group": {"window_hz": [111.5, 113.6]}}
    (warning,) = cmp.reduction_warnings(reduction)
    assert "112.55 and 125.48 Hz" in warning and "mode 1 (50.09 Hz" in warning
    reduction["mode1_group"]["window_hz"] = [49.5, 51.7]
    assert cmp.reduction_warnings(reduction) == []


def test_the_simulation_is_set_beside_the_run_by_the_runs_metrics():
    own = {"frequency_hz": 0.4, "growth_rate_per_s": -5.3, "limit_cycle_vR_amplitude": 1e-12,
           "limit_cycle_reached": True}
    at_rest = {"vibration_frequency_hz": None, "growth_rate_per_s": None,
               "limit_cycle_vRc_amplitude": 3e-5, "self_excited": False}
    c = cmp.compared_simulation(own, at_rest, unstable=False)
    assert c == {"frequency_hz": None, "growth_rate_per_s": -5.3, "amplitude": 3e-5,
                 "self_excited": False}
    cycle = {**own, "limit_cycle_vR_amplitude": 0.128}
    growing = {"vibration_frequency_hz": 48.3, "growth_rate_per_s": 0.22,
               "limit_cycle_vRc_amplitude": 0.02, "self_excited": True}
    assert cmp.compared_simulation(cycle, growing, unstable=True)["amplitude"] == 0.128
    assert cmp.compared_simulation({**cycle, "limit_cycle_reached": False}, growing,
                                   unstable=True)["amplitude"] == 0.02
