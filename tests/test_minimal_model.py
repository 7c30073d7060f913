"""Tests of trambogie.minimal.model: equilibrium, Jacobian, compiled kernel, eq. (7), energy."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from trambogie.creep import bilinear_force
from trambogie.minimal.model import build_model, integrate_rk4, rhs_and_jacobian
from trambogie.minimal.params import load_minimal
from trambogie.params import ParameterError, with_values

P = load_minimal()
LAWS = [("bilinear", None), ("polach", None), ("bilinear_smooth", 2e-4)]


@pytest.mark.parametrize(("law", "smoothing"), LAWS)
@pytest.mark.parametrize("cA_scale", [0.5, 1.0, 1.5, 4.0])
def test_steady_state_is_equilibrium(law, smoothing, cA_scale):
    """f(x0) = 0: the terms of (1)-(2) are ~c_A l/m_A = 2e5 m/s^2, cancel to round-off."""
    m = build_model(with_values(P, cA=cA_scale * P.cA), law, smoothing)
    scale = m.params.cA * m.params.l / m.params.mA
    assert np.max(np.abs(m.rhs(m.x0))) < 1e-13 * scale
    assert np.max(np.abs(m.rhs_compiled(m.x0))) < 1e-13 * scale
    # the steady creepage is -sin(gamma), in the falling regime of the bilinear law
    assert m.creepage(0.0) == pytest.approx(-np.sin(P.gamma), rel=1e-12)


states = st.tuples(
    st.floats(-2e-3, 2e-3), st.floats(-2e-3, 2e-3), st.floats(-0.3, 0.3), st.floats(-0.3, 0.3)
)


def _away_from_kinks(m, x, margin):
    nu = m.creepage(x[3])
    return m.law != "bilinear" or min(abs(nu - m.params.nu_yc), abs(nu + m.params.nu_yc)) > margin


@settings(max_examples=60, deadline=None)
@given(dx=states, law_index=st.integers(0, 2))
def test_jacobian_equals_finite_differences(dx, law_index):
    """Central differences: error (h²/6) f''' is far below the 1e-6 relative bound."""
    law, smoothing = LAWS[law_index]
    m = build_model(P, law, smoothing)
    x = m.x0 + np.array(dx)
    steps = np.array([1e-7, 1e-7, 1e-7, 1e-7])
    if not _away_from_kinks(m, x, 10 * steps[3] / m.steady.V0):
        return
    J = m.jacobian(x)
    fd = np.column_stack([(m.rhs(x + e) - m.rhs(x - e)) / (2 * e.sum()) for e in np.diag(steps)])
    scale = np.max(np.abs(J), axis=1, keepdims=True)
    assert np.allclose(J, fd, rtol=0, atol=1e-6 * np.broadcast_to(scale, J.shape))
    # the vectorised path gives the same for a batch of states
    Jb = m.jacobian(np.column_stack([x, x]))
    assert Jb.shape == (2, 4, 4) and np.allclose(Jb[1], J, rtol=1e-14, atol=0)


@settings(max_examples=60, deadline=None)
@given(dx=states, law_index=st.integers(0, 2))
def test_compiled_kernel_equals_numpy_path(dx, law_index):
    """The numba laws re-implement trambogie.creep: equal to round-off, i.e. 1e-12 of the
    magnitude of the terms that are summed (|A||x| + |b| + |F|/m_R), not of f itself (f
    vanishes at the equilibrium)."""
    law, smoothing = LAWS[law_index]
    m = build_model(P, law, smoothing)
    x = m.x0 + np.array(dx)
    f, fc = m.rhs(x), m.rhs_compiled(x)
    F, _ = m.creep_force(m.creepage(x[3]))
    terms = np.abs(m.A) @ np.abs(x) + np.abs(m.b) + np.array([0, 0, 0, abs(F) / P.mR])
    assert np.all(np.abs(fc - f) <= 1e-12 * terms)


def test_rhs_is_eq_1_2_written_out():
    """Independent transcription of (1)-(2) for one state (bilinear law of trambogie.creep,
    which returns the force on the rim by the rail, F = −F_y)."""
    m = build_model(P, "bilinear")
    p, s = P, m.steady
    yA, yR, vA, vR = m.x0 + [1e-4, -2e-4, 0.05, -0.08]
    W2 = p.Omega**2
    rc = p.rC * np.cos(p.gamma)
    F, _ = bilinear_force((vR - s.Vc) / s.V0, p.FN, p.k1, p.k2, p.k3)  # on the rim: −F_y
    aA = (-p.cA * (yA - p.l) - p.dA * vA + p.cR * (yR - yA) + p.dR * (vR - vA)) / p.mA
    aR = (-p.cR * (yR - yA) - p.dR * (vR - vA) + F) / p.mR
    expected = [vA, vR, aA - W2 * rc + W2 * yA, aR - W2 * rc + W2 * yR]
    assert np.allclose(m.rhs([yA, yR, vA, vR]), expected, rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("cA_scale", [1.0, 1.5])
def test_linearisation_is_eq_7(cA_scale):
    """Eigenvalues of ∂f/∂x at the steady state = those of M, D, C of (7) built here."""
    p = with_values(P, cA=cA_scale * P.cA)
    m = build_model(p, "bilinear")
    V0, W2 = m.steady.V0, p.Omega**2
    M = np.diag([p.mA, p.mR])
    D = np.array([[p.dA + p.dR, -p.dR], [-p.dR, p.dR + p.k2 * p.k3 / V0]])
    C = np.array([[p.cA + p.cR - p.mA * W2, -p.cR], [-p.cR, p.cR - p.mR * W2]])
    Minv = np.linalg.inv(M)
    S = np.block([[np.zeros((2, 2)), np.eye(2)], [-Minv @ C, -Minv @ D]])
    lam_7 = np.sort_complex(np.linalg.eigvals(S))
    lam = np.sort_complex(np.linalg.eigvals(m.jacobian(m.x0)))
    assert np.allclose(lam, lam_7, rtol=1e-10)
    # baseline: one unstable oscillatory mode near 48 Hz (the paper's ~50 Hz)
    if cA_scale == 1.0:
        unstable = lam[lam.real > 0]
        assert unstable.size == 2 and 45 < abs(unstable[0].imag) / (2 * np.pi) < 52


def test_undamped_energy_conserved():
    """No damping and a constant creep force (k_2 = 0 in the falling regime): the energy

        E = ½ m_A ẏ_A² + ½ m_R ẏ_R² + ½ c_A (y_A − l)² + ½ c_R (y_R − y_A)²
            − ½ Ω² (m_A y_A² + m_R y_R²) + Ω² r_C cos γ (m_A y_A + m_R y_R) + F_y0 y_R

    is a first integral.  RK4 damps a mode of frequency ω by (ωh)^6/144 per step in
    amplitude, so over N steps the energy changes by at most 2 N (ω_max h)^6/144 of the
    oscillation energy; the bound uses that, with ω_max the larger natural frequency.
    """
    # dataclasses.replace skips the validation on purpose: zero damping is non-physical
    p = dataclasses.replace(P, dA=0.0, dR=0.0, k2=0.0)
    m = build_model(p, "bilinear")
    W2, rc = p.Omega**2, p.rC * np.cos(p.gamma)
    F0 = p.FN * p.k1

    def energy(x):
        yA, yR, vA, vR = x.T
        return (0.5 * p.mA * vA**2 + 0.5 * p.mR * vR**2 + 0.5 * p.cA * (yA - p.l) ** 2
                + 0.5 * p.cR * (yR - yA) ** 2 - 0.5 * W2 * (p.mA * yA**2 + p.mR * yR**2)
                + W2 * rc * (p.mA * yA + p.mR * yR) + F0 * yR)

    h, n = 5e-5, 100_000
    x0 = m.x0 + [2e-5, -3e-5, 0.0, 0.02]  # creepage stays in the falling regime
    states, done, crossings = integrate_rk4(m, x0, h, n, out_every=100)
    assert done == n and crossings == 0
    E = energy(states)
    E_osc = energy(x0[None, :])[0] - energy(m.x0[None, :])[0]
    omega_max = np.max(np.abs(np.linalg.eigvals(m.jacobian(m.x0))))
    bound = 2 * n * (omega_max * h) ** 6 / 144
    assert np.max(np.abs(E - E[0])) / E_osc < bound
    assert bound < 1e-4  # the test is meaningful: drift bound far below the energy itself


def test_rhs_and_jacobian_for_continuation():
    f, jac, x0 = rhs_and_jacobian(P, "polach")
    assert np.max(np.abs(f(x0))) < 1e-13 * P.cA * P.l / P.mA
    assert jac(x0).shape == (4, 4)


def test_bad_law_is_one_clear_error():
    with pytest.raises(ParameterError, match="unknown creep force law 'coulomb'"):
        build_model(P, "coulomb")
    with pytest.raises(ParameterError, match="smoothing"):
        build_model(P, "bilinear_smooth")
    with pytest.raises(ParameterError, match="step"):
        integrate_rk4(build_model(P), build_model(P).x0, -1.0, 10)


def test_integrator_stops_on_blow_up():
    """RK4 beyond its stability limit (h |λ| = 41 > 2.8) blows up: the guard stops the run at
    the bound instead of returning overflowed numbers."""
    m = build_model(P)
    n = 2000
    states, done, _ = integrate_rk4(m, m.x0 + [0, 0, 0, 0.01], 1e-2, n, bound=1.0)
    assert done < n
    assert np.all(np.isnan(states[done + 1:]))
    assert np.all(np.isfinite(states[: done]))
