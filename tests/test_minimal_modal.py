"""Tests of trambogie.minimal.modal ((14)–(23)) and trambogie.minimal.polygon ((24))."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from trambogie.creep import bilinear_force
from trambogie.minimal import linear as L
from trambogie.minimal import modal as Mo
from trambogie.minimal.params import load_minimal
from trambogie.minimal.polygon import polygon_order, polygon_order_range
from trambogie.params import with_values

P = load_minimal()
# A set whose upper (rim) mode is the unstable one: soft axle, strong axle damping, steep
# falling slope (found by scanning; the full eigenvalues confirm it, see the test).
MODE2 = with_values(P, cA=5.2e6, dA=40000.0, k2=-0.016)


@pytest.fixture(scope="module")
def modal():
    return Mo.modal_model(P)


def test_modal_matrices_are_diagonal_and_normalised(modal):
    U, s = modal.U, modal.system
    assert U[0, 0] == 1.0 and U[1, 1] == 1.0
    for K in (s.M, s.C):
        Km = U.T @ K @ U
        assert abs(Km[0, 1]) < 1e-12 * np.sqrt(Km[0, 0] * Km[1, 1])
    np.testing.assert_allclose(modal.stiffness / modal.mass, modal.omega**2, rtol=1e-12)
    np.testing.assert_allclose(modal.kF, U[1, :] ** 2)
    assert modal.kF[1] == 1.0


def test_critical_slope_eq18_both_ways(modal):
    a = Mo.critical_slopes_modal(P, modal)
    b = Mo.critical_slopes_closed_form(P, modal.system.steady.V0)
    np.testing.assert_allclose(a, b, rtol=1e-10)
    # At k2 = k2^s the modal total damping of (17), hence the growth rate (19), vanishes.
    for i in range(2):
        sigma = modal.growth_rates(a[i] * P.k3)[i]
        assert abs(sigma) < 1e-10 * modal.omega[i]


def test_modal_growth_rate_vs_eigenvalue_second_order(modal):
    # The modal approximation drops the off-diagonal damping D12 of UᵀDU.  Second-order
    # perturbation of (m1λ²+D11λ+c1)(m2λ²+D22λ+c2) = D12²λ² about the uncoupled root λ1⁰
    # gives δ = D12² λ1⁰² / (p2(λ1⁰) (2 m1 λ1⁰ + D11)); it must explain the difference between
    # (19) and Re λ up to third-order terms (≲ 1 % of δ here, since |δ/λ1⁰| ~ 3e-4).
    U, s = modal.U, modal.system
    Dm = U.T @ s.D @ U
    m1, m2, c1, c2 = modal.mass[0], modal.mass[1], modal.stiffness[0], modal.stiffness[1]
    lam0 = complex(-Dm[0, 0] / (2 * m1), math.sqrt(c1 / m1 - (Dm[0, 0] / (2 * m1)) ** 2))
    assert lam0.real == pytest.approx(modal.growth_rates(P.k2 * P.k3)[0], rel=1e-12)
    p2 = m2 * lam0**2 + Dm[1, 1] * lam0 + c2
    delta = Dm[0, 1] ** 2 * lam0**2 / (p2 * (2 * m1 * lam0 + Dm[0, 0]))
    exact = L.eigenvalues(s)[0]
    assert abs((lam0 + delta).real - exact.real) < 0.01 * abs(delta.real)


def test_limit_cycle_exact_vs_closed_form_within_the_expansion_bound(modal):
    lc = Mo.limit_cycle(P, modal, 0)
    assert lc.valid and lc.mode_index == 1
    xe = lc.x_exact
    # (2x)³/6 − (2x)⁵/120 <= 2x − sin 2x <= (2x)³/6  ⇒  xe (1 − (2xe)²/20)^(1/3) <= x23 <= xe
    assert xe * (1 - (2 * xe) ** 2 / 20) ** (1 / 3) <= lc.x_closed_form <= xe
    s = modal.system.steady
    base = abs(s.V0 * P.nu_yc + s.Vc)
    low = base / math.cos(xe * (1 - (2 * xe) ** 2 / 20) ** (1 / 3))
    assert low <= lc.vR_amplitude_closed_form <= lc.vR_amplitude_exact


def single_mode_cycle_energy(p, modal, i, a):
    """W = −∫F_y ẏ_R dt − d_i ∫Ẏ_i² dt over one cycle of ẏ_R = −a cos ωt (quadrature, law (16))."""
    s = modal.system.steady
    w = modal.omega[i]
    kF = modal.kF[i]

    def power(t):
        vR = -a * math.cos(w * t)
        nu = (vR - s.Vc) / s.V0
        F_rim = float(bilinear_force(nu, p.FN, p.k1, p.k2, p.k3)[0])  # by the rail: −F_y
        return F_rim * vR - modal.damping[i] * vR * vR / kF

    tau = 2 * math.pi / w
    cosx = (s.V0 * p.nu_yc + s.Vc) / -a
    points = [math.acos(cosx) / w, tau - math.acos(cosx) / w] if abs(cosx) <= 1 else None
    scale = modal.damping[i] * a * a * math.pi / (w * kF)  # energy dissipated per cycle
    value, _ = quad(power, 0.0, tau, points=points, limit=200, epsrel=1e-12, epsabs=1e-12 * scale)
    return value, scale


@pytest.mark.parametrize("params, index", [(P, 0), (MODE2, 1)])
def test_exact_amplitude_balances_the_cycle_energy(params, index):
    # Independent of the algebra of (21)-(22): integrate the energy of the prescribed
    # single-mode cycle with the bilinear law; it vanishes at the exact amplitude and changes
    # sign from gain (smaller amplitude) to loss (larger).
    modal = Mo.modal_model(params)
    lc = Mo.limit_cycle(params, modal, index)
    assert lc.valid
    w0, scale = single_mode_cycle_energy(params, modal, index, lc.vR_amplitude_exact)
    assert abs(w0) < 1e-8 * scale
    assert single_mode_cycle_energy(params, modal, index, 0.98 * lc.vR_amplitude_exact)[0] > 0
    assert single_mode_cycle_energy(params, modal, index, 1.02 * lc.vR_amplitude_exact)[0] < 0


def test_prediction_picks_the_unstable_mode_whatever_its_index():
    base = Mo.limit_cycle_prediction(P)
    assert base["mode_index"] == 1 and base["unstable"]
    other = Mo.limit_cycle_prediction(MODE2)
    assert other["mode_index"] == 2 and other["unstable"]
    assert other["modes"][0]["growth_rate_per_s"] < 0 < other["modes"][1]["growth_rate_per_s"]
    # the full linear model agrees on which mode grows: the upper-frequency one
    dom = L.dominant_mode(L.linearise(MODE2))
    assert dom.growth_rate_per_s > 0
    assert dom.frequency_hz == pytest.approx(other["frequency_hz"], rel=0.05)
    for key in ("growth_rate_per_s", "vR_amplitude_closed_form", "vR_amplitude_exact",
                "frequency_hz", "mode_index"):
        assert key in base


def test_stable_case_has_no_limit_cycle():
    pred = Mo.limit_cycle_prediction(with_values(P, k2=0.5 * P.k2))
    assert not pred["unstable"] and pred["growth_rate_per_s"] < 0
    assert math.isnan(pred["vR_amplitude_exact"]) and math.isnan(pred["vR_amplitude_closed_form"])


def test_polygon_order_closed_form():
    # order × wavelength = perimeter, wavelength = v/f
    f, v, D = 48.0, 15 / 3.6, 0.6
    order = float(polygon_order(f, v, D))
    assert order * (v / f) == pytest.approx(math.pi * D, rel=1e-14)
    r = polygon_order_range(f, 15 / 3.6, 19 / 3.6, D)
    assert r["order_min"] == pytest.approx(f * math.pi * D / (19 / 3.6))
    assert r["order_max"] == pytest.approx(order)
    assert all(r["order_min"] <= n <= r["order_max"] for n in r["integer_orders"])
    assert len(r["integer_orders"]) == math.floor(r["order_max"]) - math.ceil(r["order_min"]) + 1
    with pytest.raises(ValueError):
        polygon_order(f, 0.0, D)


def test_mirrored_curve_gives_the_same_prediction():
    # The creep laws are odd, so γ → −γ (ν_y0 → −ν_y0) mirrors the motion; only the static
    # deflection, hence V_0, changes (F_y0 now pushes the other way), by δ = ΔV_0/V_0 ~ 4e-5.
    # σ of (19) = −(d_1 + k_F1 k_2 k_3/V_0)/(2 m_1) moves by |k_F1 κ/(2 m_1 σ)| δ relative
    # (the net damping is a small difference), the amplitude ∝ V_0 (|ν_y0| − ν_yc) by ~δ.
    a = Mo.limit_cycle_prediction(P)
    mirrored = with_values(P, gamma=-P.gamma)
    b = Mo.limit_cycle_prediction(mirrored)
    m = Mo.modal_model(P)
    V0a, V0b = m.system.steady.V0, Mo.modal_model(mirrored).system.steady.V0
    delta = abs(V0b / V0a - 1)
    assert 0 < delta < 1e-4
    sens = abs(m.kF[0] * m.system.kappa / (2 * m.mass[0] * a["growth_rate_per_s"]))
    assert b["growth_rate_per_s"] == pytest.approx(a["growth_rate_per_s"], rel=2 * sens * delta)
    for key in ("vR_amplitude_exact", "vR_amplitude_closed_form"):
        assert b[key] == pytest.approx(a[key], rel=3 * delta)
    lo, hi = a["modes"][0]["creepage_range"]
    assert b["modes"][0]["creepage_range"] == pytest.approx([-hi, -lo], rel=3 * delta)


def test_operating_point_in_regime_I_uses_the_linear_slope():
    # |γ| < ν_yc puts the steady creepage in regime I: (19) must use k_12 = k_1 k_3 > 0, i.e.
    # decay.  (The creep damping k_1 k_3/V_0 ≈ 5e5 N s/m then dwarfs d_R and clamps the rim:
    # the light-damping modal approximation is far off the eigenvalue there, -724 vs -44 1/s,
    # so only the sign is checked.)
    q = with_values(P, gamma=-0.004)
    pred = Mo.limit_cycle_prediction(q)
    assert not pred["unstable"] and pred["growth_rate_per_s"] < 0
    assert L.dominant_mode(L.linearise(q)).growth_rate_per_s < 0
    assert Mo.modal_model(q).system.steady.dFy0 == pytest.approx(q.k1 * q.k3)


@settings(max_examples=40, deadline=None)
@given(
    mA=st.floats(100.0, 2000.0), mR=st.floats(30.0, 500.0),
    cA=st.floats(5e6, 5e8), cR=st.floats(5e6, 5e8),
    dA=st.floats(500.0, 5e4), dR=st.floats(500.0, 5e4),
)
def test_closed_form_eq18_matches_numerical_modes_for_any_parameters(mA, mR, cA, cR, dA, dR):
    q = with_values(P, mA=mA, mR=mR, cA=cA, cR=cR, dA=dA, dR=dR)
    m = Mo.modal_model(q)
    np.testing.assert_allclose(
        Mo.critical_slopes_closed_form(q, m.system.steady.V0), Mo.critical_slopes_modal(q, m),
        rtol=1e-7)  # eigh vs quadratic formula; the modes are well separated (chain system)
