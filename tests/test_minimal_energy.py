"""Tests of trambogie.minimal.energy: eq. (11) against numerical integration of (10), eq. (12)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad
from scipy.optimize import minimize

from trambogie.creep import bilinear_force
from trambogie.minimal import energy as E
from trambogie.minimal import linear as L
from trambogie.minimal.params import load_minimal
from trambogie.minimal.steady import steady_state
from trambogie.params import with_values

P = load_minimal()
S0 = steady_state(P)


def energy_by_quadrature(eta, eps, amp, omega, p=P, s=S0):
    """Eq. (10) integrated numerically with the bilinear law (16) itself, not its linearisation."""

    def power(t):
        vR = amp * omega * math.cos(omega * t)
        vA = amp * eta * omega * math.cos(omega * t + eps)
        nu = (vR - s.Vc) / s.V0  # eq. (3)
        F_rim = float(bilinear_force(nu, p.FN, p.k1, p.k2, p.k3)[0])  # by the rail: −F_y
        return F_rim * vR - p.dR * (vR - vA) ** 2 - p.dA * vA**2

    period = 2 * math.pi / omega
    # absolute tolerance 1e-11 of the work of the mean force, which nearly cancels over a cycle
    tol = 1e-11 * s.Fy0 * amp * omega * period
    value, _ = quad(power, 0.0, period, limit=200, epsabs=tol, epsrel=1e-11)
    return value


@settings(max_examples=40, deadline=None)
@given(
    eta=st.floats(0.0, 3.0),
    eps=st.floats(-math.pi, math.pi),
    omega=st.floats(50.0, 1000.0),
    vamp=st.floats(1e-4, 0.02),
)
def test_eq11_equals_quadrature_of_eq10(eta, eps, omega, vamp):
    # Velocity amplitude <= 0.02 m/s keeps ν in regime III (ν0 − ν_yc = 0.034 ≫ 0.02/V0),
    # where (16) is affine, so (11) must be exact up to the quadrature error.
    amp = vamp / omega
    w11 = E.cycle_energy(eta, eps, P.dA, P.dR, E.creep_damping(P, S0.V0), amp, omega)
    wq = energy_by_quadrature(eta, eps, amp, omega)
    # the integrand is of size (d_A + d_R)(1+η)² v² + F_y0 v; the mean is a small difference
    scale = (P.dA + P.dR) * (1 + eta) ** 2 * vamp**2 * 2 * math.pi / omega
    assert abs(float(w11) - wq) <= 1e-8 * (scale + S0.Fy0 * vamp * 2 * math.pi / omega)


def test_boundary_curve_has_zero_energy():
    kappa = E.creep_damping(P)
    eta, eps = E.zero_energy_boundary(P.dA, P.dR, kappa)
    w = E.cycle_energy(eta, eps, P.dA, P.dR, kappa)
    assert np.max(np.abs(w)) < 1e-9 * math.pi * (P.dA + P.dR)
    # and the interior (ε = 0 between η±) gains energy, the outside loses it
    lo, hi = E.eta_range(P.dA, P.dR, kappa)
    assert E.cycle_energy(0.5 * (lo + hi), 0.0, P.dA, P.dR, kappa) > 0
    assert E.cycle_energy(hi * 1.01, 0.0, P.dA, P.dR, kappa) < 0
    assert E.cycle_energy(0.5 * (lo + hi), math.pi / 2, P.dA, P.dR, kappa) < 0


def numerical_max_bracket(kappa: float) -> float:
    """max over (η, ε) of W/(A² ω π) by a multistart optimiser (independent of the algebra)."""
    best = -np.inf
    for x0 in ((0.2, 0.3), (0.6, -0.2), (1.5, 1.0), (0.05, 2.5)):
        res = minimize(
            lambda x: -float(E.cycle_energy(abs(x[0]), x[1], P.dA, P.dR, kappa)) / math.pi,
            x0,
            method="Nelder-Mead",
            options={"xatol": 1e-12, "fatol": 1e-10, "maxiter": 4000},
        )
        best = max(best, -res.fun)
    return best


@pytest.mark.parametrize("factor, gains", [(1.001, True), (0.999, False)])
def test_critical_slope_eq12_is_where_the_unstable_region_vanishes(factor, gains):
    k2c = E.critical_slope(P, S0.V0)
    kappa = factor * k2c * P.k3 / S0.V0
    # 0.1 % beyond k2c the maximum bracket is ≈ ±1e-3 |κ| ≈ ±4 N s/m; the optimiser resolves
    # 1e-10 N s/m.
    assert (numerical_max_bracket(kappa) > 0) == gains
    assert (E.eta_range(P.dA, P.dR, kappa) is not None) == gains
    assert numerical_max_bracket(kappa) == pytest.approx(
        E.max_cycle_energy(P.dA, P.dR, kappa), abs=1e-6
    )


def test_marginal_eigenmode_has_zero_cycle_energy():
    # At k2 = k2* the critical eigenmode is exactly harmonic; over one cycle the conservative
    # forces do no work, so W of (11) with the eigenvector's η = |ŷ_A/ŷ_R|, ε = arg(ŷ_A/ŷ_R)
    # must vanish: an independent link between the eigenvalue problem and (11).
    k2s = L.marginal_k2(P)
    q = with_values(P, k2=k2s)
    s = L.linearise(q)
    mode = L.dominant_mode(s)
    ratio = mode.shape[0] / mode.shape[1]
    w = E.cycle_energy(abs(ratio), np.angle(ratio), q.dA, q.dR, s.kappa)
    assert abs(float(w)) < 1e-8 * math.pi * (q.dA + q.dR)
    # k2* is beyond the energy criterion's critical slope: (12) is a necessary condition.
    assert k2s < E.critical_slope(q)


def test_unstable_baseline_mode_lies_inside_the_region():
    s = L.linearise(P)
    mode = L.dominant_mode(s)
    ratio = mode.shape[0] / mode.shape[1]
    assert E.cycle_energy(abs(ratio), np.angle(ratio), P.dA, P.dR, s.kappa) > 0
