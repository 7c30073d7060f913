"""Tests of trambogie.minimal.simulate and `trambogie minimal simulate`.

Physics: in the linear regime the simulated growth rate and frequency are the eigenvalue of
(7); the integrator converges with fourth order through the bilinear kinks; it agrees with
an independent SciPy Radau integration of the NumPy right-hand side; the steady state stays
put.  The comparison with (19) and (21)–(23) is in tests/test_minimal_crosscheck.py.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from trambogie.cli import main
from trambogie.minimal.laws import lateral_law
from trambogie.minimal.model import build_model, integrate_rk4
from trambogie.minimal.params import load_minimal
from trambogie.minimal.simulate import TIMESERIES_KEYS, save, simulate
from trambogie.params import ParameterError, with_values

P = load_minimal()


def eigenvalue_eq7(p, dF):
    """Dominant eigenvalue of M, D, C of (7) with creep gradient dF = ∂F_y/∂ν_y [N]."""
    m = build_model(p, "bilinear")  # only for V_0 of the steady state
    V0, W2 = m.steady.V0, p.Omega**2
    M = np.diag([p.mA, p.mR])
    D = np.array([[p.dA + p.dR, -p.dR], [-p.dR, p.dR + dF / V0]])
    C = np.array([[p.cA + p.cR - p.mA * W2, -p.cR], [-p.cR, p.cR - p.mR * W2]])
    S = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(M, C), -np.linalg.solve(M, D)]])
    lam = np.linalg.eigvals(S)
    return lam[np.argmax(lam.real)]


def falling_gradient(p, law):
    if law == "bilinear":
        return p.k2 * p.k3
    V0 = build_model(p, law).steady.V0
    nu0 = -np.sin(p.gamma)
    return float(lateral_law(p, "polach")(nu0, V0)[1])


@pytest.mark.parametrize(
    ("law", "cA_scale", "dvR", "duration"),
    [
        ("bilinear", 1.0, 1e-3, 8.0),   # unstable, slow growth
        ("bilinear", 1.5, 1e-3, 4.0),   # unstable, faster
        ("bilinear", 0.5, 1e-3, 6.0),   # stable: decay
        ("bilinear", 0.1, 1e-3, 6.0),   # stable, low frequency (~16 Hz)
        ("bilinear", 4.0, 1e-3, 8.0),   # stable again above the unstable c_A range
        ("polach", 1.0, 1e-4, 8.0),     # Polach's local gradient at ν_y0
    ],
)
def test_linear_regime_growth_and_frequency_are_eigenvalue_of_eq7(law, cA_scale, dvR, duration):
    """The bilinear law is exactly affine for ν_y > ν_yc, so the envelope is the linear
    solution; Polach's law with Δν ≈ 3e-5 deviates from its tangent by O(Δν²), a relative
    gradient change below 1e-4.  The fit starts after 8/|Re λ₂|, leaving e⁻⁸ ≈ 3e-4 of the
    second mode, whose effect on a log-envelope fitted over ≥ 4 s is < 2e-4 1/s: hence
    1e-3 1/s.  The frequency (extrema spacing) is exact for an exponential sinusoid up to the
    sub-sample interpolation of the extrema (~1e-7 s over ≥ 100 periods): 1e-3 Hz."""
    p = with_values(P, cA=cA_scale * P.cA)
    lam = eigenvalue_eq7(p, falling_gradient(p, law))
    r = simulate(p, law, duration=duration, perturbation=(0, 0, 0, dvR))
    assert r.run["status"] == "completed"
    assert r.metrics["growth_rate_per_s"] == pytest.approx(lam.real, abs=1e-3)
    assert r.metrics["growth_fit_frequency_hz"] == pytest.approx(abs(lam.imag) / (2 * np.pi),
                                                                 abs=1e-3)
    # FFT over the final 2 s: Gaussian-interpolated Hann peak, bias < 0.01 bin = 5e-3 Hz
    assert r.metrics["frequency_hz"] == pytest.approx(abs(lam.imag) / (2 * np.pi), abs=5e-3)
    assert r.run["kink_crossings"] == 0


@pytest.fixture(scope="module")
def limit_cycle_state():
    """A state on the baseline's limit cycle (bilinear law), after 20 s of growth."""
    r = simulate(P, "bilinear", duration=20.0)
    assert r.metrics["limit_cycle_reached"]
    return np.array([r.yA[-1], r.yR[-1], r.vA[-1], r.vR[-1]])


def test_fourth_order_convergence_through_the_kinks(limit_cycle_state):
    """0.5 s on the limit cycle (≈ 48 kink crossings).  RK4 with located kinks must show its
    order 4 (observed ≥ 3.7 in the asymptotic range, so the bound is 3.5); plain RK4 loses
    it at the kinks (local error O(h³) per crossing) and is at least 10× less accurate at
    the default step (observed 50×).  Reference: h/8, whose own error is 8⁻⁴ of h's."""
    m = build_model(P, "bilinear")
    T = 0.5

    def final(h, locate=True):
        n = round(T / h)
        states, done, crossings = integrate_rk4(m, limit_cycle_state, h, n, n,
                                                locate_kinks=locate)
        assert done == n
        return states[-1], crossings

    ref, crossings = final(6.25e-6)
    assert crossings > 40
    err = {h: abs(final(h)[0][3] - ref[3]) for h in (1e-4, 5e-5, 2.5e-5)}
    assert np.log2(err[1e-4] / err[5e-5]) > 3.5
    assert np.log2(err[5e-5] / err[2.5e-5]) > 3.5
    err_plain = abs(final(5e-5, locate=False)[0][3] - ref[3])
    assert err_plain > 10 * err[5e-5]
    # the default step: error of ẏ_R far below 1e-6 of the limit-cycle amplitude (0.134 m/s)
    assert err[5e-5] < 1e-6 * 0.134


@pytest.mark.parametrize("law", ["bilinear", "polach"])
def test_limit_cycle_amplitude_converged_at_default_step(law):
    """Halving the default step changes the amplitude by < 1e-6 (fourth order: 1/15 of the
    default step's error, itself ~1e-8 by the convergence test).  Polach's law is smooth on
    the visited creepage (ν_y > 0) and its stiffest point there is softer than k_1 k_3."""
    a = simulate(P, law, duration=20.0).metrics["limit_cycle_vR_amplitude"]
    b = simulate(P, law, duration=20.0, step=2.5e-5).metrics["limit_cycle_vR_amplitude"]
    assert b == pytest.approx(a, rel=1e-6)


def test_agrees_with_scipy_radau_on_the_limit_cycle(limit_cycle_state):
    """Independent integrator (Radau IIA, adaptive, rtol 1e-8) on the NumPy right-hand side:
    ẏ_R agrees to 1e-6 m/s (1e-5 of the amplitude) over 0.3 s through ~28 kink crossings."""
    dx = limit_cycle_state - build_model(P).x0
    r = simulate(P, duration=0.3, perturbation=dx)
    ref = simulate(P, duration=0.3, perturbation=dx, method="radau", rtol=1e-8)
    assert r.run["kink_crossings"] > 20
    assert r.t.shape == ref.t.shape and np.allclose(r.t, ref.t, rtol=0, atol=1e-12)
    assert np.max(np.abs(r.vR - ref.vR)) < 1e-6
    assert np.max(np.abs(r.yR - ref.yR)) < 1e-8


def test_steady_state_stays_put():
    r = simulate(P, duration=2.0, perturbation=(0, 0, 0, 0))
    assert r.run["status"] == "completed"
    # round-off only: f(x0) ~ 1e-11 m/s² over 2 s
    assert np.max(np.abs(r.vR)) < 1e-9 and np.max(np.abs(r.yR - r.model.steady.yR0)) < 1e-10
    assert np.isnan(r.metrics["growth_rate_per_s"])


@pytest.mark.parametrize("cA_scale", [1.0, 1.5])
def test_polach_limit_cycle(cA_scale):
    """Both cases reach a limit cycle in 30 s; the cycle exploits the characteristic from
    near its peak (ν ≈ 0.006) to beyond ν_y0, never reversing the sliding (ν_y > 0)."""
    r = simulate(with_values(P, cA=cA_scale * P.cA), "polach", duration=30.0)
    assert r.metrics["limit_cycle_reached"]
    lo, hi = r.metrics["creepage_range"]
    assert 0 < lo < P.nu_yc < -np.sin(P.gamma) < hi
    assert r.metrics["step_stiffness_product"] < 0.5


def test_save_writes_the_results_format(tmp_path):
    r = simulate(P, duration=3.0)
    save(r, tmp_path / "run")
    data = np.load(tmp_path / "run" / "timeseries.npz")
    assert set(data.files) == set(TIMESERIES_KEYS)
    assert all(data[k].shape == r.t.shape for k in TIMESERIES_KEYS)
    assert np.array_equal(data["vR"], r.vR)
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    for key in ("frequency_hz", "growth_rate_per_s", "limit_cycle_vR_amplitude",
                "creepage_range", "wall_time_s", "law", "status", "parameters", "steady_state"):
        assert key in summary
    assert summary["parameters"]["cA"] == P.cA and summary["law"] == "bilinear"


def test_bad_input_is_one_clear_error():
    with pytest.raises(ParameterError, match="'step'"):
        simulate(P, duration=1.0, step=2e-3)
    with pytest.raises(ParameterError, match="'output_step'"):
        simulate(P, duration=1.0, output_step=5e-3)
    with pytest.raises(ParameterError, match="'duration'"):
        simulate(P, duration=-1.0)
    with pytest.raises(ParameterError, match="'perturbation'"):
        simulate(P, duration=1.0, perturbation=(0.0, 1.0))
    with pytest.raises(ParameterError, match="method"):
        simulate(P, duration=1.0, method="euler")


def test_cli_json_and_out(tmp_path, capsys):
    rc = main(["minimal", "simulate", "--duration", "3", "--set", "cA=7.8e7", "--json",
               "--out", str(tmp_path / "o")])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    for key in ("frequency_hz", "growth_rate_per_s", "limit_cycle_vR_amplitude",
                "creepage_range", "wall_time_s"):
        assert key in out
    assert out["parameters"]["cA"] == 7.8e7
    assert (tmp_path / "o" / "timeseries.npz").exists()


def test_cli_errors_exit_2(capsys):
    assert main(["minimal", "simulate", "--set", "cA=-5"]) == 2
    assert "cA" in capsys.readouterr().err
    assert main(["minimal", "simulate", "--duration", "0"]) == 2
    assert "--duration" in capsys.readouterr().err


def test_cli_rrd_without_out(tmp_path, capsys):
    """--rrd without --out saves to a temporary directory and hands it to the viz logger."""
    rrd = tmp_path / "run.rrd"
    assert main(["minimal", "simulate", "--duration", "1", "--rrd", str(rrd)]) == 0
    assert rrd.exists() and rrd.stat().st_size > 0
    assert "frequency_hz" in capsys.readouterr().out
