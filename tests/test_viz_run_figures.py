"""Run figures (Agg, no display) and the signal reductions they draw.

The runs are those of tests/test_viz_rerun.py: a real minimal simulation, a short real
detailed curve-entry run (shared with that module within a session) and a detailed results
directory written by the real results writer (kinematic bogie on a real track).
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from matplotlib.image import imread
from test_viz_rerun import real_detailed_run, write_kinematic_run

from trambogie.cli import main
from trambogie.minimal.params import load_minimal
from trambogie.minimal.simulate import save, simulate
from trambogie.viz import run_data
from trambogie.viz.run_figures import write_run_figures


@pytest.fixture(scope="module")
def minimal_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("minimal_run")
    save(simulate(load_minimal(overrides=["cA=7.8e7"]), law="polach", duration=4.0), out)
    return out


@pytest.fixture(scope="module")
def detailed_run(tmp_path_factory):
    return write_kinematic_run(tmp_path_factory.mktemp("detailed_run"))


def assert_non_trivial_png(path) -> None:
    img = imread(path)
    assert img.shape[0] >= 400 and img.shape[1] >= 800, img.shape
    grey = img[..., :3].mean(axis=2)
    # A blank (or single-colour) canvas has zero variance; curves, text and axes on white
    # give a standard deviation of several per cent of full scale, and a fair share of
    # pixels that are not background.
    assert grey.std() > 0.05
    assert np.mean(grey < 0.9) > 0.01


def test_minimal_run_figures(minimal_run, tmp_path):
    args = SimpleNamespace(target=str(minimal_run), model=None, overrides=[])
    written = write_run_figures(args, tmp_path)
    assert sorted(p.name for p in written) == [
        "creep_characteristic.png", "vRc_spectrum.png", "vRc_time.png"]
    for path in written:
        assert_non_trivial_png(path)


def test_detailed_run_figures_through_the_cli(detailed_run, tmp_path):
    assert main(["figures", str(detailed_run), "--out", str(tmp_path)]) == 0
    names = {"vRc_time.png", "creep_characteristic.png", "vRc_spectrum.png", "curve_entry.png"}
    assert names <= {p.name for p in tmp_path.iterdir()}
    for name in names:
        assert_non_trivial_png(tmp_path / name)


def test_real_detailed_run_figures(tmp_path_factory, tmp_path):
    out, _ = real_detailed_run(tmp_path_factory)
    args = SimpleNamespace(target=str(out), model=None, overrides=[])
    written = write_run_figures(args, tmp_path)
    assert {p.name for p in written} == {"vRc_time.png", "creep_characteristic.png",
                                         "vRc_spectrum.png", "curve_entry.png"}
    for path in written:
        assert_non_trivial_png(path)


def test_figures_of_a_non_results_directory_is_a_user_error(tmp_path, capsys):
    assert main(["figures", str(tmp_path), "--out", str(tmp_path / "f")]) == 2
    assert "missing timeseries.npz" in capsys.readouterr().err


def _oscillation(t, v, t0=0.0):
    ones = np.ones_like(t)
    return run_data.Oscillation(t, v, 0.04 + 0.0 * v, ones, ones, 3.9, t0, "inner")


@pytest.mark.parametrize("f0", [48.35, 57.93])
def test_spectrum_of_a_sine(f0):
    """Welch with 1 s Hann segments and the log-parabola peak refinement: a sine in 10 %
    noise is located to a tenth of the 1 Hz bin (Gaussian approximation of the Hann main
    lobe; measured errors stay below 0.05 Hz)."""
    rng = np.random.default_rng(1)
    t = np.arange(0.0, 6.0, 2.5e-4)
    v = 0.1 * np.sin(2 * math.pi * f0 * t) + 0.01 * rng.standard_normal(t.size)
    _, _, f_peak = run_data.spectrum(_oscillation(t, v))
    assert f_peak == pytest.approx(f0, abs=0.1)


def test_growth_envelope_follows_an_exponentially_growing_sine():
    """For v = a0 e^{σt} sin ωt with σ of the prediction, the envelope (19) must lie on the
    true amplitude a0 e^{σt}.  The anchor is the peak of one cycle, placed at the cycle's
    centre, so it may be off by up to e^{σ T/2} − 1 (0.6 % here); below the cap."""
    sigma, f = 1.1, 50.0
    t = np.arange(0.0, 3.0, 2.5e-4)
    v = 0.01 * np.exp(sigma * t) * np.sin(2 * math.pi * f * t)
    pred = {"growth_rate_per_s": sigma, "frequency_hz": f, "vR_amplitude_closed_form": 1.0}
    t_env, env = run_data.growth_envelope(_oscillation(t, v), pred)
    np.testing.assert_allclose(env, 0.01 * np.exp(sigma * t_env), rtol=math.exp(sigma / f / 2) - 1)
    capped = run_data.growth_envelope(_oscillation(t, v), {**pred,
                                                           "vR_amplitude_closed_form": 0.1})[1]
    assert capped.max() == pytest.approx(0.1)


def test_growth_envelope_below_the_anchor_level_follows_the_growing_mode():
    """A growing mode that never reaches the anchor level (10 % of the cap) under a second,
    decaying mode that dominates the first cycles (as the initial perturbation of a short
    minimal run leaves it): the envelope is fitted to the later half and lies on the growing
    mode's amplitude there, not on the first cycles' peaks (which are 10 times larger)."""
    sigma, f = 0.23, 48.0
    t = np.arange(0.0, 5.0, 2.5e-4)
    v = (0.001 * np.exp(sigma * t) * np.sin(2 * math.pi * f * t)
         + 0.01 * np.exp(-5.0 * t) * np.sin(2 * math.pi * 31.0 * t))
    pred = {"growth_rate_per_s": sigma, "frequency_hz": f, "vR_amplitude_closed_form": 0.13}
    t_env, env = run_data.growth_envelope(_oscillation(t, v), pred)
    later = t_env > 2.5  # the decaying mode is below 4e-8 there
    np.testing.assert_allclose(env[later], 0.001 * np.exp(sigma * t_env[later]),
                               rtol=math.exp(sigma / f / 2) - 1 + 1e-3)


def test_characteristic_sign_follows_the_saved_force_convention():
    """A run that saves the force on the wheel (opposite to the creepage) gets the law
    mirrored, so that its samples lie on the curve."""
    t = np.linspace(0.0, 1.0, 200)
    nu = 0.04 + 0.01 * np.sin(2 * math.pi * 5 * t)
    p = load_minimal()
    from trambogie.creep import bilinear_force

    F = bilinear_force(nu, p.FN, p.k1, p.k2, p.k3)[0]
    for sign in (1.0, -1.0):
        osc = run_data.Oscillation(t, 0 * t, nu, sign * F, np.full(t.size, p.FN), 3.9, 0.0, "x")
        grid, law = run_data.characteristic(osc, p, "bilinear", n=4001)
        np.testing.assert_allclose(np.interp(nu, grid, law), sign * F, rtol=1e-9)


def test_a_very_short_run_still_logs_and_draws(tmp_path):
    """5 samples, stopped before the curve entry: no spectrum, but no failure either."""
    from test_viz_rerun import read_rrd

    from trambogie.viz.rerun_log import log_detailed_run

    out = write_kinematic_run(tmp_path / "short", t_end=0.004)
    assert math.isnan(run_data.spectrum(run_data.oscillation(run_data.load_run(out)))[2])
    rrd = tmp_path / "short.rrd"
    log_detailed_run(out, rrd=str(rrd))
    rec = read_rrd(rrd)
    assert "/world/bodies/bogie1.frame" in rec and "/spectrum/psd" not in rec
    args = SimpleNamespace(target=str(out), model=None, overrides=[])
    assert len(write_run_figures(args, tmp_path / "figs")) == 4


def test_force_sign_ignores_spin_driven_samples_near_zero_creepage():
    """Straight-track samples of a detailed run: ν ≈ 0 with a spin-driven lateral force of
    the other sign; the convention must come from the curving samples (ν ≈ 0.03)."""
    nu = np.r_[np.full(300, 2e-6), np.full(100, 0.03)]
    Fy = np.r_[np.full(300, 700.0), np.full(100, -9000.0)]
    t = np.arange(nu.size) * 1e-3
    osc = run_data.Oscillation(t, 0 * t, nu, Fy, np.full(t.size, 35e3), 3.9, 0.0, "x")
    assert run_data.force_sign(osc) == -1.0


def _sine_run(f0: float, amplitude: float, centre: float) -> run_data.Oscillation:
    t = np.arange(0.0, 3.0, 5e-4)
    v = centre + amplitude * np.sin(2 * np.pi * f0 * t)
    return run_data.Oscillation(t, v, v / 4.0, -1e4 * np.ones_like(t), 3e4 * np.ones_like(t),
                                4.0, 0.0, "bogie1.axle1.left", centre=centre)


def _context(osc, pred, summary=None):
    from pathlib import Path

    from trambogie.viz.run_figures import RunContext

    run = run_data.Run(Path("run"), run_data.DETAILED, {}, summary or {"self_excited": False})
    return RunContext(run, osc, pred, "minimal model, Table 1", 1e-3)


def test_vrc_zoom_spans_ten_of_the_runs_periods_on_its_own_y_range():
    """A 48 Hz run beside a minimal model predicting 82 Hz (the 4 c_A axle): the zoom shows
    ten periods of the run, as its deviation from the centre in mm/s (the wave's ±20 mm/s
    with matplotlib's 5 % margins), with no offset on the axis (an offset axis read
    "1e−5+1.742e−1")."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from trambogie.viz.run_figures import figure_vrc, last_periods

    osc = _sine_run(48.0, 0.02, 0.174)
    pred = {"growth_rate_per_s": -0.5, "frequency_hz": 81.9}
    ctx = _context(osc, pred)
    lo, hi = last_periods(ctx, 10)
    assert hi - lo == pytest.approx(10 / 48.0, rel=0.02)
    fig = figure_vrc(ctx)
    FigureCanvasAgg(fig)
    fig.canvas.draw()
    ax, zoom = fig.axes[:2]
    y_lo, y_hi = zoom.get_ylim()
    assert -22.5 < y_lo < -20.0 and 20.0 < y_hi < 22.5
    assert zoom.yaxis.get_offset_text().get_text() == ""
    assert "0.1740 m/s" in zoom.get_ylabel() and "[mm/s]" in zoom.get_ylabel()
    # every title lies inside the figure (the long top title ran off the right edge)
    box = fig.bbox
    renderer = fig.canvas.get_renderer()
    for a in (ax, zoom):
        extent = a.title.get_window_extent(renderer)
        assert box.x0 <= extent.x0 and extent.x1 <= box.x1, a.get_title()


def _labels(ax) -> list[str]:
    return [ln.get_label() for ln in ax.get_lines()]


def test_vrc_never_draws_a_predicted_growth_over_a_decaying_run():
    """Issue 9 §4: over a run that does not grow, the minimal model's growth (19) is named
    in the legend but not drawn; its limit-cycle lines are labelled as the prediction."""
    from trambogie.viz.run_figures import figure_vrc

    osc = _sine_run(47.0, 0.02, 0.174)
    pred = {"growth_rate_per_s": 0.23, "frequency_hz": 48.4, "vR_amplitude_closed_form": 0.1336,
            "vR_amplitude_exact": 0.1336}
    fig = figure_vrc(_context(osc, pred, {"self_excited": False, "growth_rate_per_s": -1.83}))
    ax = fig.axes[0]
    drawn = [ln for ln in ax.get_lines() if ln.get_label().startswith("growth (19)")]
    assert all(len(ln.get_xdata()) == 0 for ln in drawn)  # a legend entry only
    titles = [leg.get_title().get_text() for leg in ax.findobj(lambda o: hasattr(o, "get_title")
                                                               and hasattr(o, "legend_handles"))]
    assert any("prediction, not this run" in t and "Table 1" in t for t in titles)
    assert "decaying" in ax.get_title() and "-1.83" in ax.get_title()
    # beside a self-excited run the growth is drawn, anchored to it
    fig = figure_vrc(_context(osc, pred, {"self_excited": True, "growth_rate_per_s": 0.2}))
    drawn = [ln for ln in fig.axes[0].get_lines() if ln.get_label().startswith("growth (19)")]
    assert drawn and len(drawn[0].get_xdata()) > 100


def test_spectrum_problem_instead_of_a_false_peak():
    """Issue 9 §3: a derailed run stopped 35 ms after the entry labelled an empty spectrum
    "dominant 125.0 Hz" (the first bin of a 17 ms half record)."""
    t = np.arange(0.0, 0.044, 5e-4)
    rest = run_data.Oscillation(t, 2e-4 + 1e-6 * t, 0 * t, 0 * t, 3e4 + 0 * t, 3.9, 0.01, "x")
    f_peak = run_data.spectrum(rest)[2]
    assert "no oscillation" in run_data.spectrum_problem(rest, f_peak, 1e-3)
    short = run_data.Oscillation(t, 0.01 * np.sin(2 * np.pi * 20 * t), 0 * t, 0 * t,
                                 3e4 + 0 * t, 3.9, 0.01, "x")
    f_peak = run_data.spectrum(short)[2]
    assert "too short" in run_data.spectrum_problem(short, f_peak, 1e-3)
    osc = _sine_run(48.0, 0.02, 0.174)
    assert run_data.spectrum_problem(osc, run_data.spectrum(osc)[2], 1e-3) is None


def test_characteristic_says_at_rest_instead_of_a_zero_width_range():
    """Issue 9 §4: "exploited: ν ∈ [0.0449, 0.0449]" for a run at rest."""
    from trambogie.minimal.params import load_minimal
    from trambogie.viz.run_figures import figure_characteristic

    t = np.arange(0.0, 2.0, 5e-4)
    osc = run_data.Oscillation(t, 0.175 + 0 * t, 0.0449 + 0 * t, -1.1e4 + 0 * t, 3.4e4 + 0 * t,
                               3.9, 0.5, "bogie1.axle1.left", centre=0.175)
    fig = figure_characteristic(_context(osc, None), load_minimal(), "polach")
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert any(lbl.startswith("at rest over the last third: ν_y = 0.0449") for lbl in labels), \
        labels
    assert not any("exploited" in lbl for lbl in labels)


def test_figure_notes_say_what_the_figures_show_instead_of_numbers():
    """A derailed run stopped at rest 35 ms after the entry: the figures command prints why
    its spectrum and characteristic have no result (issue 9 §3)."""
    from trambogie.viz.run_figures import figure_notes

    t = np.arange(0.0, 0.044, 5e-4)
    rest = run_data.Oscillation(t, 2e-4 + 1e-6 * t, 0 * t, 0 * t, 3e4 + 0 * t, 3.9, 0.01, "x")
    notes = figure_notes(_context(rest, None, {"status": "derailed", "simulated_time_s": 0.044}))
    assert any(n.startswith("vRc_spectrum.png: no dominant frequency: no oscillation")
               for n in notes), notes
    assert any(n.startswith("creep_characteristic.png: at rest") for n in notes)
    assert any(n.startswith("run derailed at t = 0.044 s") for n in notes)
    assert figure_notes(_context(_sine_run(48.0, 0.02, 0.174), None)) == []
