"""Curve entry of the detailed bogie (short): flange contact, angle of attack, friction bound.

The bogie starts on the straight 5 cm before the leading axle reaches an R = 25 m left curve
(no transition) and runs 0.3 s at 4 m/s; the leading wheelset reaches the outer flange after
about 0.17 s (measured).  Sign conventions: :mod:`trambogie.bogie.model` (aoa < 0 for the
leading wheelset of a rigid bogie in a left curve, Table 1's γ = -0.04 rad) and
docs/results-format.md (left curve: inner = left, outer = right; slot 1 = flange).
"""

import numpy as np
import pytest

from curving_bounds import aoa_bands, flangeway_clearance, flexibility_allowance

from trambogie.bogie.model import BogieModel
from trambogie.bogie.modes import LABEL_RIM, LABEL_WHEELSET
from trambogie.bogie.params import ContactSettings, load_bogie
from trambogie.track import Track

RADIUS = 25.0
SPEED = 4.0


@pytest.fixture(scope="module")
def curve_run():
    p = load_bogie()
    track = Track(straight_length=3.0, radius=RADIUS, curve_length=20.0)
    s0 = track.curve_entry - 0.5 * p.wheelbase - 0.05
    settings = ContactSettings()
    model = BogieModel(p, track, SPEED, settings, step_size=2e-4, initial_track_s=s0)
    model.static_equilibrium()
    samples = []
    model.run(0.3, 1e-3, samples.append)
    return p, model, settings, samples


def test_outer_leading_wheel_in_flange_contact(curve_run):
    _, _, _, samples = curve_run
    last = samples[-20:]
    for smp in last:
        assert smp["contact.bogie1.axle1.right.active"][1]           # outer leading: flange
        assert smp["contact.bogie1.axle1.right.normal_force"][1] > 5e3
        assert not smp["contact.bogie1.axle1.left.active"][2]        # inner: no guard-lip contact


def test_angle_of_attack_within_the_rigid_bogie_band(curve_run):
    """Both angles of attack lie in the band of rigid-bogie kinematics (tests/curving_bounds.py)
    at each of the last 20 samples: the leading axle 1.1-1.2 m into the curve against the
    outer flange, the trailing one still on the straight between its flanges, σ from the
    contact geometry, the allowance the flange force over the primary lateral springs.  A
    radial (aoa ~ 0) or a free leading axle would fall outside: the band is 9 mrad wide."""
    p, model, _, samples = curve_run
    sigma = flangeway_clearance(p, model.track.gauge)
    a = 0.5 * p.wheelbase
    for smp in samples[-20:]:
        outer = "contact.bogie1.axle1.right"
        flange = smp[f"{outer}.normal_force"][1] * smp[f"{outer}.normal"][1, 1]
        allowance = flexibility_allowance(p, flange)
        s_centre = smp["track_s"] - model.track.curve_entry
        lead, trail = aoa_bands(a, RADIUS, s_centre + a, s_centre - a, sigma, allowance)
        assert lead[0] <= smp["aoa.bogie1.axle1"] <= lead[1], (smp["t"], smp["aoa.bogie1.axle1"], lead)
        assert trail[0] <= smp["aoa.bogie1.axle2"] <= trail[1], (smp["t"], smp["aoa.bogie1.axle2"], trail)


def test_creep_forces_within_friction_bound(curve_run):
    _, model, settings, samples = curve_run
    for smp in samples:
        for w in model.wheel_names:
            N = smp[f"contact.{w}.normal_force"]
            F = smp[f"contact.{w}.creep_force"]
            ft = np.hypot(F[:, 0], F[:, 1])
            # Polach with falling friction: |F| < mu(w) N <= mu0 N (1e-9: round-off)
            assert np.all(ft <= settings.mu0 * N * (1 + 1e-9) + 1e-9)
            assert np.all(N >= 0)


def _minimal_frequencies() -> tuple[float, float]:
    """Undamped eigenfrequencies [Hz] of the minimal model (7) with Table 1."""
    from trambogie.minimal.params import load_minimal
    t1 = load_minimal()
    W2 = t1.Omega**2
    M = np.diag([t1.mA, t1.mR])
    C = np.array([[t1.cA + t1.cR - t1.mA * W2, -t1.cR], [-t1.cR, t1.cR - t1.mR * W2]])
    lam = np.sort(np.linalg.eigvals(np.linalg.solve(M, C)).real)
    return tuple(np.sqrt(lam) / (2 * np.pi))


@pytest.mark.design
def test_curve_modes_labelled_near_minimal_model(curve_run):
    """Design test: the generic bogie's parameters were chosen to put its two lateral modes
    near Table 1's (and 48.35/118.27 Hz are this code's own figures for Table 1)."""
    _, model, _, _ = curve_run
    modes = model.modes("curve")
    labelled = {m.label: m for m in modes if m.label}
    f_axle, f_rim = _minimal_frequencies()   # 48.3 Hz, 118.3 Hz
    assert f_axle == pytest.approx(48.35, abs=0.05) and f_rim == pytest.approx(118.27, abs=0.05)
    # The generic parameter set was chosen to meet the minimal model's two lateral modes
    # (trambogie/data/models/tram_bogie_generic.toml); the detailed model adds camber, the car body and the
    # flange contact, so "close" is taken as within 20 %.
    assert labelled[LABEL_WHEELSET].frequency_hz == pytest.approx(f_axle, rel=0.2)
    assert labelled[LABEL_RIM].frequency_hz == pytest.approx(f_rim, rel=0.2)
    assert labelled[LABEL_WHEELSET].frequency_hz < labelled[LABEL_RIM].frequency_hz
