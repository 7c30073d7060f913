"""Polach's method (trambogie.contact.polach via trambogie.contact.tangential).

Physics checked: Kalker's linear theory at small creepage, saturation at μN, falling
friction towards A μ0 N, odd symmetry, lateral mirror symmetry, the spin term, the
reduction factors' initial slope, and agreement with the 1-D law of trambogie.creep.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from trambogie.contact.kalker import kalker_coefficients, linear_creep_forces
from trambogie.contact.polach import polach_stiff_nb
from trambogie.contact.tangential import Friction, PolachFactors, creep_forces

A_, B_, N, G, NU, MU = 6e-3, 4e-3, 5e4, 8e10, 0.28, 0.3
FR = Friction(MU)
C11, C22, C23, C33 = kalker_coefficients(A_ / B_, NU)
SAT = MU * N / (G * A_ * B_ * C22)  # creepage scale where the linear force reaches μN


def polach(xi, eta, phi, friction=FR, V=1.0, factors=None):
    return creep_forces("polach", A_, B_, N, xi, eta, phi, V, friction, G, NU, polach=factors)


@pytest.mark.parametrize("creep", [(1, 0, 0), (0, 1, 0), (0, 0, 1 / A_), (0, 1, 1 / A_)])
def test_linear_theory_at_small_creepage(creep):
    # creepages 1e-4 of saturation: F = (2μN/π)(2ε − (2/3)ε³ ...) -> relative deviation
    # ~ε²/3 ~ 1e-9; the spin term's K_M deviates by O(ε_M) ~ 1e-4
    s = 1e-4 * SAT
    xi, eta, phi = (s * c for c in creep)
    got = polach(xi, eta, phi)
    fx, fy, _ = linear_creep_forces(A_, B_, G, NU, xi, eta, phi)
    tol = 5e-4 if phi else 1e-8
    assert got.Fx == pytest.approx(fx, rel=tol, abs=1e-12)
    assert got.Fy == pytest.approx(fy, rel=tol, abs=1e-12)
    assert got.Mz == 0.0


def test_combined_creepage_linear_magnitude_along_creepage():
    # Polach weights c_jj = √((C11 ξ/s)² + (C22 η/s)²): at small creepage the force has
    # the magnitude of Kalker's linear force vector but points along the creepage (with
    # C11 ≠ C22 Kalker's points slightly off it): a known simplification of the method.
    s = 1e-4 * SAT
    xi, eta = 0.6 * s, -0.8 * s
    got = polach(xi, eta, 0.0)
    fx, fy, _ = linear_creep_forces(A_, B_, G, NU, xi, eta, 0.0)
    assert math.hypot(got.Fx, got.Fy) == pytest.approx(math.hypot(fx, fy), rel=1e-8)
    assert got.Fx * eta - got.Fy * xi == pytest.approx(0.0, abs=1e-12 * abs(fx))


@pytest.mark.parametrize("direction", [(1, 0), (0, 1), (0.6, 0.8), (-0.8, 0.6)])
def test_saturation_at_mu_n(direction):
    # F/(μN) = (2/π)(ε/(1+ε²) + arctan ε) = 1 − O(1/ε²)... at ε ~ 1e4: 1 − 2/(π ε) + ...
    s = 1e4 * SAT
    r = polach(s * direction[0], s * direction[1], 0.0)
    assert math.hypot(r.Fx, r.Fy) == pytest.approx(MU * N, rel=1e-3)
    # the force opposes the creepage
    assert np.dot((r.Fx, r.Fy), direction) < 0
    assert abs(r.Fx * direction[1] - r.Fy * direction[0]) < 1e-9 * MU * N


def test_falling_friction_tends_to_mu_infinity():
    fr = Friction(0.35, A=0.36, B=0.7)
    V = 4.15
    s = 5.0  # slip velocity 20 m/s: exp(−14) ~ 1e-6
    r = polach(0.0, s, 0.0, friction=fr, V=V)
    mu_w = fr.mu(V * s)
    assert -r.Fy == pytest.approx(mu_w * N, rel=1e-3)
    assert mu_w == pytest.approx(0.36 * 0.35, rel=1e-5)


def test_odd_symmetry_and_lateral_mirror():
    for xi, eta, phi in ((1e-3, 2e-3, 0.4), (-4e-3, 1e-3, -2.0), (2e-4, -3e-4, 5.0)):
        r = polach(xi, eta, phi)
        m = polach(-xi, -eta, -phi)
        assert (m.Fx, m.Fy) == pytest.approx((-r.Fx, -r.Fy), rel=1e-14, abs=1e-12)
        # y -> −y mirrors η and φ: Fx unchanged, Fy reversed
        y = polach(xi, -eta, -phi)
        assert (y.Fx, y.Fy) == pytest.approx((r.Fx, -r.Fy), rel=1e-14, abs=1e-12)


def test_spin_increases_lateral_force_of_same_sign():
    # Polach's F_yS: spin of the same sign as η raises |Fy| (and s_yC = η + φ a)
    eta = 0.3 * SAT
    base = polach(0.0, eta, 0.0).Fy
    for phi in (0.2, 0.5, 1.0):
        assert polach(0.0, eta, phi).Fy < base < 0


def test_reduction_factors_lower_initial_slope():
    # dF/ds at 0 = (k_A + k_S)/2 × Kalker's slope (Polach 2005)
    s = 1e-5 * SAT
    ref = -G * A_ * B_ * C22 * s
    for kA, kS in ((1.0, 1.0), (1.0, 0.4), (0.3, 0.1)):
        got = polach(0.0, s, 0.0, factors=PolachFactors(kA, kS)).Fy
        assert got == pytest.approx(0.5 * (kA + kS) * ref, rel=1e-6)


def test_force_never_exceeds_mu_n():
    rng = np.random.default_rng(3)
    for _ in range(200):
        xi, eta = rng.normal(scale=3 * SAT, size=2)
        r = polach(xi, eta, 0.0)
        assert math.hypot(r.Fx, r.Fy) <= MU * N * (1 + 1e-12)


def test_zero_creepage_and_zero_load():
    assert polach(0.0, 0.0, 0.0).Fy == 0.0
    r = creep_forces("polach", A_, B_, 0.0, 1e-3, 1e-3, 0.1, 1.0, FR, G, NU)
    assert (r.Fx, r.Fy, r.Mz) == (0.0, 0.0, 0.0)


def test_matches_one_dimensional_law_of_minimal_model():
    """Pure lateral creepage: same force as trambogie.creep.polach_force (1-D law), in the
    same sign convention (force on the wheel by the rail).

    The 1-D law is written with C [N/m^3]: ε = (2/3) C π a² b ν/(Q μ); the general method
    with the creep stiffness k22 = G a b C22 has ε = (π/4) k22 s/(Q μ), so both agree for
    k22 = (8/3) C a² b.  Both evaluate closed forms: agreement to round-off (1e-12).
    """
    creep = pytest.importorskip("trambogie.creep", reason="trambogie/creep.py not present")
    minimal = pytest.importorskip("trambogie.minimal.params")
    p = minimal.load_minimal()
    V0 = p.v_outer
    k22 = 8.0 / 3.0 * p.C * p.a**2 * p.b
    for kA, kS in ((p.kA, p.kS), (0.8, 0.4)):
        for nu in (1e-4, 0.002, 0.006, 0.04, 0.2, -0.04):
            F1, _ = creep.polach_force(nu, p.FN, V0, p.mu0, p.A, p.B, p.C, p.a, p.b, kA, kS)
            fx, fy, _ = polach_stiff_nb(p.FN, p.a, p.b, k22, k22, 0.0, 0.0, nu, 0.0, V0,
                                        p.mu0, p.A, p.B, kA, kS)
            assert fx == 0.0
            assert fy == pytest.approx(float(F1), rel=1e-12)
