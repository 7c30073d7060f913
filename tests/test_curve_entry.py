"""The curve-entry scenario on the detailed model (slow: minutes of wall time).

Runs the headline scenario ``curve_entry_r25_4ms`` as it is (8 s, the leading
axle at the R = 25 m curve at 3 s) once (module fixture) and checks the physics of the
result: the outer leading wheel in flange contact in the curve, the angle of attack's sign
and magnitude, the friction bound |F_t| <= μ N at every saved step and contact slot, the
wheel loads against the weight, that the summary holds every field of
docs/results-format.md with finite values, and that the ringing after the entry is the
~50 Hz mode of the model's own linearisation (frequency and growth rate).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from curving_bounds import run_aoa_bands, steady_window

from trambogie.resources import shipped_file
from trambogie.scenario import load_scenario
from trambogie.scenario.runner import run_scenario

pytestmark = pytest.mark.slow
SCENARIO = shipped_file("scenarios", "curve_entry_r25_4ms")
SUMMARY_FIELDS = ("status", "message", "angle_of_attack_leading", "flange_contact_outer_leading",
                  "inner_leading_normal_force", "vibration_frequency_hz",
                  "limit_cycle_vRc_amplitude", "growth_rate_per_s", "self_excited",
                  "wall_time_s", "simulated_time_s", "curve_entry_time_s", "scenario")


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    pytest.importorskip("trambogie.bogie.model")
    sc = load_scenario(SCENARIO)
    out_dir = tmp_path_factory.mktemp("curve_entry")
    outcome = run_scenario(sc, out_dir, flush_interval=None)
    data = dict(np.load(out_dir / "timeseries.npz"))
    summary = json.loads((out_dir / "summary.json").read_text())
    return sc, outcome, data, summary


def test_run_completes_with_finite_summary(run):
    sc, outcome, data, summary = run
    assert outcome.status == "completed", outcome.message
    for key in SUMMARY_FIELDS:
        assert key in summary, key
    for key in ("angle_of_attack_leading", "inner_leading_normal_force",
                "vibration_frequency_hz", "limit_cycle_vRc_amplitude", "growth_rate_per_s",
                "wall_time_s", "simulated_time_s", "curve_entry_time_s"):
        assert summary[key] is not None and math.isfinite(summary[key]), key
    assert isinstance(summary["self_excited"], bool)
    assert isinstance(summary["flange_contact_outer_leading"], bool)
    assert summary["simulated_time_s"] == pytest.approx(sc.settings.t_end, abs=1e-6)
    assert np.all(np.diff(data["t"]) > 0)


def test_outer_leading_wheel_in_flange_contact_in_the_curve(run):
    sc, _, data, summary = run
    outer = sc.track().outer_side
    assert summary["flange_contact_outer_leading"] is True
    t = data["t"]
    flange = data[f"contact.bogie1.axle1.{outer}.active"][:, 1]
    # on the straight before the entry the centred wheelset runs on its treads
    before = t < sc.settings.curve_entry_time
    assert not flange[before].any()


def test_angles_of_attack_in_the_rigid_bogie_band(run):
    # Left curve: the leading wheelset of a flange-guided bogie points outwards, aoa < 0
    # (Table 1's γ = -0.04 rad).  Steady curving of a rigid two-axle bogie with the leading
    # axle at the outer flange and the trailing one between its flanges puts the leading
    # aoa in [-a/R - σ/a, -a/R] and the trailing one in [a/R - σ/a, a/R] (σ the flangeway
    # clearance from the contact geometry, 6.7 mm), widened by the axles' flexible give
    # under the flange force (tests/curving_bounds.py): [-0.0447, -0.0348] rad for the
    # leading axle, which a radial (0) or unguided bogie misses.  Measured: -0.0436 and
    # +0.0285 rad (the trailing axle runs at its inner flange).
    sc, _, data, summary = run
    lead, trail = run_aoa_bands(sc, data)
    aoa = summary["angle_of_attack_leading"]
    assert lead[0] <= aoa <= lead[1], (aoa, lead)
    aoa_trailing = float(np.mean(data["aoa.bogie1.axle2"][steady_window(sc, data)]))
    assert trail[0] <= aoa_trailing <= trail[1], (aoa_trailing, trail)


def test_friction_bound_at_every_saved_step(run):
    # Polach (kS <= kA <= 1) and FASTSIM saturate at μ(w) N <= μ0 N; 1e-9 relative and
    # 1e-6 N absolute cover round-off.
    sc, _, data, _ = run
    mu0 = sc.contact.mu0
    for wheel in data["wheel_names"]:
        normal = data[f"contact.{wheel}.normal_force"]
        force = data[f"contact.{wheel}.creep_force"]
        active = data[f"contact.{wheel}.active"]
        tangential = np.hypot(force[..., 0], force[..., 1])
        assert np.all(normal >= 0.0)
        assert np.all(tangential <= mu0 * normal * (1 + 1e-9) + 1e-6), wheel
        assert np.all(tangential[~active] == 0.0) and np.all(normal[~active] == 0.0)


def test_wheel_loads_carry_the_weight_on_the_straight(run):
    # Before the entry the vertical contact forces balance the weight of everything the
    # wheels carry (the car body's roll/pitch supports carry no vertical force); 1 % covers
    # the vertical components of the small tread creep forces and the start's oscillation.
    sc, _, data, _ = run
    t = data["t"]
    sel = (t > 0.2) & (t < sc.settings.curve_entry_time)
    vertical = sum(np.sum(data[f"contact.{w}.normal_force"][sel]
                          * data[f"contact.{w}.normal"][sel][..., 2], axis=1)
                   for w in data["wheel_names"])
    weight = sc.model.supported_mass * 9.81
    assert np.mean(vertical) == pytest.approx(weight, rel=0.01)


def test_vibration_after_entry_is_the_linearised_50hz_mode(run):
    # Time domain against the model's own linearisation (trambogie.bogie.crosscheck) 0.5 s
    # into the curve: the run's dominant frequency and the decay (or growth) rate of that
    # mode (band-passed envelope, trambogie.scenario.metrics) must be those of the leading
    # inner wheel's in-phase ("axle") mode.  Measured on the baseline: 47.11 vs 47.04 Hz,
    # -1.83 vs -1.90 1/s (step 5e-5 s: -1.83 1/s).  Bounds: 3 % in frequency
    # (FFT peak of a decaying signal) and 0.2 1/s, about 10 %, in rate (the linearisation is
    # taken at one state; the operating point still drifts slowly: -1.83 1/s at 2 s).
    from trambogie.bogie.crosscheck import leading_inner_modes
    from trambogie.scenario.runner import settled_in_curve
    sc, _, _, summary = run
    model = settled_in_curve(sc, 0.5)
    axle = leading_inner_modes(model, with_budget=False)["axle"]
    assert summary["vibration_frequency_hz"] == pytest.approx(axle.frequency_hz, rel=0.03)
    sigma = -axle.damping_ratio * 2 * math.pi * axle.frequency_hz
    assert summary["growth_rate_per_s"] == pytest.approx(sigma, abs=0.2)
    if abs(sigma) > 0.2:
        assert summary["self_excited"] == (sigma > 0)
