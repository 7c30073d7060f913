"""The public linearisation (issue 12): ``linearise(model, state)`` -> M, D, K and the maps of
the named points, and the one rule that picks the minimal model's two modes.

- the rule (:func:`trambogie.bogie.modes.select_contact_modes`) on a constructed set of
  eigenvalues, flexibilities and amplitude ratios, each case one clause of the rule;
- the maps: the rim contact point's lateral input and output are collocated, and their
  high-frequency inertance c M⁻¹ b is that of the rim alone, 1/m_rim + r0²/I_radial: a
  lateral force at the bottom of a rigid rim accelerates its centre by F/m and turns it
  about the track tangent by F r0/I, the point moving by F (1/m + r0²/I) (the resilient
  layer and everything behind it are springs and dampers, which the inertance does not see);
- the state: a linearisation about a saved state after the model has moved on equals the
  one made at that state.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from trambogie.bogie.modes import IN_PHASE, MASS_FACTOR, RIM_ALONE, select_contact_modes


def _lam(f_hz: float, zeta: float) -> complex:
    """Eigenvalue of damped frequency ``f_hz`` and damping ratio ``zeta``."""
    w_n = 2 * math.pi * f_hz / math.sqrt(1 - zeta**2)
    return complex(-zeta * w_n, 2 * math.pi * f_hz)


def test_the_mode_rule_on_constructed_eigenvalues():
    # (frequency Hz, zeta, eta, 1/m [1/kg]) and what the rule makes of each
    modes = [
        (48.0, 0.001, 0.8, 1 / 400),      # 0 axle candidate, the most flexible
        (49.0, -0.002, 0.7, 1 / 700),     # 1 axle: flexible enough (>= 1/800), least damped
        (47.0, -0.010, 0.9, 1 / 2000),    # 2 axle-like but stiff (< 1/800): not a candidate
        (30.0, -0.050, 0.6, -1 / 300),    # 3 negative flexibility: not a resonance there
        (5.0, -0.100, 0.9, 1 / 50),       # 4 outside the band
        (118.0, 0.030, -0.4, 1 / 190),    # 5 rim, the only flexible rim candidate
        (150.0, 0.020, 0.1, 1 / 5000),    # 6 rim-like, stiff
        (100.0, -0.200, 0.4, 1 / 100),    # 7 between the thresholds: neither kind
        (80.0, -0.300, math.nan, 1 / 10),  # 8 no rim motion (eta undefined)
    ]
    lam = [_lam(f, z) for f, z, _, _ in modes]
    eta = [e for _, _, e, _ in modes]
    flex = [m for _, _, _, m in modes]
    assert select_contact_modes(lam, eta, flex, (10.0, 400.0)) == {"axle": 1, "rim": 5}
    # the band decides: without mode 4's exclusion it is the least damped flexible axle mode
    assert select_contact_modes(lam, eta, flex, (1.0, 400.0))["axle"] == 4
    # the flexibility threshold is relative to the largest candidate of the kind
    stiffer = list(flex)
    stiffer[0] = 1 / 300  # now 1/700 < (1/300)/MASS_FACTOR: mode 1 drops out, mode 0 wins
    assert MASS_FACTOR == 2.0 and select_contact_modes(lam, eta, stiffer, (10.0, 400.0))["axle"] == 0
    # the thresholds themselves belong to their kind; nothing found, nothing returned
    edge = [_lam(50.0, 0.01), _lam(120.0, 0.02)]
    assert select_contact_modes(edge, [IN_PHASE, RIM_ALONE], [1e-3, 1e-3], (10.0, 400.0)) == {
        "axle": 0, "rim": 1}
    assert select_contact_modes(edge, [0.4, 0.4], [1e-3, 1e-3], (10.0, 400.0)) == {}
    assert select_contact_modes([], [], [], (10.0, 400.0)) == {}
    # of equally damped candidates the first (lowest frequency) is taken
    twins = [_lam(48.0, 0.01), _lam(48.5, 0.01)]
    assert select_contact_modes(twins, [0.8, 0.8], [1e-3, 1e-3], (10.0, 400.0)) == {"axle": 0}


@pytest.fixture(scope="module")
def straight_model():
    from trambogie.scenario import load_scenario
    from trambogie.scenario.runner import build_model
    model = build_model(load_scenario("curve_entry_r25_4ms"))
    model.static_equilibrium()
    return model


def test_the_rim_contact_maps_have_the_rims_inertance(straight_model):
    model = straight_model
    lin = model.linearise()
    wheel_of = {w: axle.wheel.params for axle in model.vehicle.axles for w in axle.wheel_names}
    assert set(lin.inputs) == {f"lateral_force.{w}" for w in model.wheel_names}
    for wheel in model.wheel_names:
        b = lin.inputs[f"lateral_force.{wheel}"]
        c = lin.outputs[f"rim_contact_lateral.{wheel}"]
        np.testing.assert_array_equal(b, c)  # collocated: b = c^T by virtual work
        p = wheel_of[wheel]
        expected = 1.0 / p.rim_mass + p.radius**2 / p.rim_inertia[0]
        # I about the tangent is the radial one while the tangent is normal to the spin
        # axis: a yaw a of the wheel against the track mixes in the spin inertia by sin^2 a,
        # nil on the straight (1e-6: the static solution's tolerance, not an approximation)
        assert c @ np.linalg.solve(lin.M, b) == pytest.approx(expected, rel=1e-6), wheel
        assert lin.second_order(f"lateral_force.{wheel}",
                                f"rim_contact_lateral.{wheel}").b is b
    n_full, m = lin.basis.shape
    assert m == lin.size == lin.K.shape[0] == lin.D.shape[0]
    assert len(lin.coordinate_labels) == n_full and len(lin.labels) == m
    assert "bogie1.axle1.left.rim y" in lin.coordinate_labels
    A, B, C, names = lin.state_space(["lateral_force.bogie1.axle1.left"],
                                     ["rim_contact_lateral.bogie1.axle1.left"])
    assert names == ["rim_contact_lateral.bogie1.axle1.left",
                     "rim_contact_lateral.bogie1.axle1.left_velocity"]
    assert A.shape == (2 * m, 2 * m) and B.shape == (2 * m, 1) and C.shape == (2, 2 * m)
    # the velocity output is the displacement row on the velocities
    np.testing.assert_array_equal(C[1, m:], C[0, :m])
    assert not C[1, :m].any() and not C[0, m:].any()


def test_linearising_about_a_saved_state_after_moving_on(straight_model):
    model = straight_model
    sim = model.simulation
    state = sim.state()
    first = model.linearise(state)
    model.run(state.time + 0.01, 0.01, lambda sample: None)
    assert model.time > state.time
    again = model.linearise(state)
    assert model.time == state.time
    for name in ("M", "D", "K", "basis"):
        a, b = getattr(first, name), getattr(again, name)
        # the same state, the same computation: equal to round-off of the numerical
        # differentiation (its steps are relative to the same coordinates)
        assert np.max(np.abs(a - b)) <= 1e-9 * np.max(np.abs(a)), name
    for key, row in first.outputs.items():
        np.testing.assert_allclose(again.outputs[key], row, rtol=0, atol=1e-12)


def test_modes_of_a_system_with_a_massless_coordinate():
    """A mass m on a parallel spring k_p and a Maxwell branch (spring k_s in series with a
    damper c through a massless stroke node s): M is singular, and the modes come from the
    generalised eigenproblem.  Closed form: the characteristic polynomial
    m c λ³ + m k_s λ² + c (k_p + k_s) λ + k_p k_s = 0 (from m λ² + k_p + k_s c λ / (k_s + c λ)
    = 0); its complex pair is the one mode."""
    from trambogie.bogie.linear_system import LinearSystem
    m, kp, ks, c = 10.0, 4.0e4, 1.0e5, 300.0
    M = np.diag([m, 0.0])
    K = np.array([[kp + ks, -ks], [-ks, ks]])
    D = np.array([[0.0, 0.0], [0.0, c]])
    lin = LinearSystem(M=M, D=D, K=K, basis=np.eye(2), coordinate_labels=("x", "s"),
                       inputs={}, outputs={}, time=0.0, track_s=0.0)
    found = lin.modes()
    roots = np.roots([m * c, m * ks, c * (kp + ks), kp * ks])
    pair = roots[roots.imag > 0]
    assert len(found) == 1 and len(pair) == 1
    assert found[0][0] == pytest.approx(complex(pair[0]), rel=1e-9)  # round-off of a 4x4 QZ
