"""Properties of the 1-D creep force laws (trambogie.creep) and the minimal steady state.

The laws are taken as the minimal model uses them, the paper's F_y(ν_y) (sign of ν_y) of
:func:`trambogie.minimal.laws.lateral_law`; that it is minus trambogie.creep's force on the
wheel is checked once, in test_creep_returns_the_force_on_the_wheel.
"""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from trambogie.creep import (
    bilinear_force,
    friction_coefficient,
    polach_force,
    smoothed_bilinear_force,
)
from trambogie.minimal.laws import lateral_law
from trambogie.minimal.params import load_minimal
from trambogie.minimal.steady import steady_state, stiffness_matrix
from trambogie.params import ParameterError

P = load_minimal()
V0 = 3.905
creepage = st.floats(min_value=-0.3, max_value=0.3, allow_nan=False)
# Polach parameter space around the baseline, respecting kS <= kA <= 1.
factors = st.tuples(st.floats(0.05, 1.0), st.floats(0.05, 1.0)).map(lambda t: (max(t), min(t)))


def polach(nu, kA=P.kA, kS=P.kS, A=P.A):
    return lateral_law(dataclasses.replace(P, kA=kA, kS=kS, A=A), "polach")(nu, V0)


def bilinear(nu):
    return lateral_law(P, "bilinear")(nu, V0)


def smoothed_bilinear(nu, width):
    return lateral_law(P, "bilinear_smooth", width)(nu, V0)


@pytest.mark.parametrize("nu", [-0.2, -0.04, -1e-4, 1e-4, 0.003, 0.04])
def test_creep_returns_the_force_on_the_wheel(nu):
    """trambogie.creep: the force by the rail on the wheel opposes the creepage, and the
    paper's F_y (force on the rail) is its opposite (exact negation)."""
    for on_wheel, name, extra in (
            (bilinear_force(nu, P.FN, P.k1, P.k2, P.k3), "bilinear", ()),
            (smoothed_bilinear_force(nu, P.FN, P.k1, P.k2, P.k3, 1e-3), "bilinear_smooth",
             (1e-3,)),
            (polach_force(nu, P.FN, V0, P.mu0, P.A, P.B, P.C, P.a, P.b, P.kA, P.kS), "polach",
             ())):
        F, dF = on_wheel
        Fy, dFy = lateral_law(P, name, *extra)(nu, V0)
        assert np.sign(F) == -np.sign(nu)
        assert (F, dF) == (-Fy, -dFy)


@given(creepage)
def test_odd_symmetry(nu):
    for law in (bilinear, polach, lambda n: smoothed_bilinear(n, 1e-3)):
        f_pos, d_pos = law(nu)
        f_neg, d_neg = law(-nu)
        assert f_neg == pytest.approx(-f_pos, abs=1e-9)
        assert d_neg == pytest.approx(d_pos, rel=1e-12, abs=1e-6)


@given(creepage, factors, st.floats(0.0, 1.0))
def test_polach_below_friction_limit(nu, ks, A):
    kA, kS = ks
    F, _ = polach(nu, kA, kS, A)
    mu, _ = friction_coefficient(abs(nu) * V0, P.mu0, A, P.B)
    assert abs(F) <= mu * P.FN * (1 + 1e-12) <= P.mu0 * P.FN * (1 + 1e-12)


@given(st.floats(min_value=-0.1, max_value=0.1))
def test_bilinear_below_friction_limit_in_its_range(nu):
    # Table 1: k1 = 0.345 < mu0 = 0.35, and the falling branch only decreases.
    assert abs(bilinear(nu)[0]) <= P.mu0 * P.FN


def test_bilinear_continuous_at_critical_creepage():
    nuc = P.nu_yc
    left, _ = bilinear(nuc * (1 - 1e-12))
    right, _ = bilinear(nuc * (1 + 1e-12))
    assert left == pytest.approx(P.FN * P.k1, rel=1e-9)
    assert right == pytest.approx(left, rel=1e-9)
    # Slopes of the two regimes: k1 k3 and k2 k3 (eq. 16).
    assert bilinear(0.5 * nuc)[1] == pytest.approx(P.k1 * P.k3)
    assert bilinear(3 * nuc)[1] == pytest.approx(P.k2 * P.k3)


def central_difference(law, nu, h):
    return (law(nu + h)[0] - law(nu - h)[0]) / (2 * h)


@settings(max_examples=200)
@given(creepage, factors)
def test_polach_gradient_equals_finite_difference(nu, ks):
    law = lambda n: polach(n, *ks)
    h = 1e-7
    if abs(nu) < 2 * h:
        nu = 2 * h  # |nu| is not differentiable in the friction law at exactly 0
    assert law(nu)[1] == pytest.approx(central_difference(law, nu, h), rel=1e-5, abs=1e-2 * P.FN)


@given(creepage)
def test_bilinear_gradients_equal_finite_difference(nu):
    h = 1e-8
    x = abs(nu) * P.k3 / P.FN
    if abs(x - 1) < 1e-5:
        return  # the kink itself
    assert bilinear(nu)[1] == pytest.approx(central_difference(bilinear, nu, h), rel=1e-5)
    smooth = lambda n: smoothed_bilinear(n, 5e-4)
    assert smooth(nu)[1] == pytest.approx(central_difference(smooth, nu, h), rel=1e-5, abs=1.0)


def test_smoothed_bilinear_tends_to_bilinear():
    nu = np.linspace(-0.1, 0.1, 4001)
    exact = bilinear(nu)[0]
    for width in (1e-3, 1e-4, 1e-5):
        smooth = smoothed_bilinear(nu, width)[0]
        at_kink = smoothed_bilinear(P.nu_yc, width)[0]
        w = width * P.k3 / P.FN  # width in normalised creepage
        bound = width * (P.k1 - P.k2) * P.k3 * math.log(2)
        # deviation at the kink: F_N (k1 - k2) [w ln 2 - w ln(1 + exp(-2/w))], the second
        # term being the tail of the softplus at the opposite kink
        expected = P.FN * (P.k1 - P.k2) * w * (math.log(2) - math.log1p(math.exp(-2 / w)))
        assert bilinear(P.nu_yc)[0] - at_kink == pytest.approx(expected, rel=1e-9)
        assert np.max(np.abs(smooth - exact)) <= bound * (1 + 1e-9)


def test_polach_linear_limit_and_saturation():
    # Small creepage: slope (4/(3 pi)) (kA + kS) C pi a^2 b  (eps -> 0 expansion).
    slope0 = 4 / (3 * math.pi) * (P.kA + P.kS) * P.C * math.pi * P.a**2 * P.b
    assert polach(1e-7)[1] == pytest.approx(slope0, rel=1e-4)
    # Large creepage: F -> mu(w) Q.
    nu = 5.0
    mu, _ = friction_coefficient(nu * V0, P.mu0, P.A, P.B)
    assert polach(nu)[0] == pytest.approx(mu * P.FN, rel=1e-3)


@pytest.mark.design
def test_polach_fit_consistent_with_table_1():
    """Design test: the documented Polach set (fitted, see the TOML) reproduces the bilinear
    fit's anchors it was fitted to."""
    s = steady_state(P, "polach")
    nu = np.linspace(1e-5, 0.05, 50001)
    F = lateral_law(P, "polach")(nu, s.V0)[0]
    assert nu[np.argmax(F)] == pytest.approx(P.nu_yc, rel=0.05)   # peak near nu_yc
    assert F.max() == pytest.approx(P.FN * P.k1, rel=0.01)        # peak value ~ FN k1
    assert s.dFy0 == pytest.approx(P.k2 * P.k3, rel=0.01)         # falling gradient at 0.04


def test_kS_above_kA_rejected():
    with pytest.raises(ParameterError, match="kS <= kA"):
        load_minimal(overrides=["kA=0.5", "kS=0.8"])


@pytest.mark.parametrize("law", ["bilinear", "polach"])
def test_steady_state_balances_forces(law):
    s = steady_state(P, law)
    W2 = P.Omega**2
    rc = P.rC * math.cos(P.gamma)
    # eq. (1) and (2) with all derivatives zero
    r1 = P.mA * W2 * (rc - s.yA0) - (-P.cA * (s.yA0 - P.l) + P.cR * (s.yR0 - s.yA0))
    r2 = P.mR * W2 * (rc - s.yR0) - (-P.cR * (s.yR0 - s.yA0) - s.Fy0)
    assert abs(r1) < 1e-6 and abs(r2) < 1e-6
    assert s.nu_y0 == pytest.approx(-math.sin(P.gamma))
    assert s.V0 == pytest.approx(P.Omega * (rc - s.yR0))
    assert s.Fy0 == pytest.approx(float(lateral_law(P, law)(s.nu_y0, s.V0)[0]))
    assert stiffness_matrix(P)[0, 1] == -P.cR


def test_unknown_law():
    with pytest.raises(ParameterError, match="unknown creep force law"):
        lateral_law(P, "coulomb")
