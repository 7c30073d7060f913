"""Summary metrics on signals with known answers (frequency, growth, limit cycle, means)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from trambogie.bogie.names import default_axle_names, resolve_roles
from trambogie.scenario.metrics import (
    AnalysisSettings,
    oscillation_metrics,
    run_metrics,
    steady_state_metrics,
)

H = 5e-4  # s, the scenario's output period
T_ENTRY = 1.0
SETTINGS = AnalysisSettings(curve_entry_time=T_ENTRY, transient=0.2, steady_window=0.5)
F = 48.0  # Hz


def _time(t_end: float) -> np.ndarray:
    return np.arange(0.0, t_end + 0.5 * H, H)


def _oscillation(t: np.ndarray, amplitude: np.ndarray) -> np.ndarray:
    """ẏ_Rc-like signal after the entry: amplitude · sin, plus an offset drifting slowly
    (the quasi-static part the metrics must ignore); zero before the entry."""
    tau = np.clip(t - T_ENTRY, 0.0, None)
    v = amplitude * np.sin(2 * np.pi * F * tau + 0.3)
    drift = 0.02 + 0.004 * tau
    return np.where(t >= T_ENTRY, v + drift, 0.0)


def test_decaying_oscillation_rate_and_frequency():
    # a e^{σ τ} sin(2π f τ): the metrics must return f and σ.  FFT-peak interpolation with
    # 8x padding over 1.8 s: bias well below 0.1 Hz; the peaks-envelope fit of an exact
    # exponential sinusoid is unbiased (bias correction in trambogie.signals): 1 %.
    t = _time(3.0)
    sigma = -2.0
    v = _oscillation(t, 0.05 * np.exp(sigma * np.clip(t - T_ENTRY, 0, None)))
    m = oscillation_metrics(t, v, SETTINGS)
    assert m["vibration_frequency_hz"] == pytest.approx(F, abs=0.1)
    assert m["growth_rate_per_s"] == pytest.approx(sigma, rel=0.01)
    assert m["last_window_growth_rate_per_s"] == pytest.approx(sigma, rel=0.01)
    assert m["self_excited"] is False
    # last window [2.5, 3] s: amplitudes 0.05 e^{-2 τ}, τ in [1.5, 2] -> between 2.5e-3 and
    # 9.2e-4 m/s; half peak-to-peak averaged over the window lies inside that range.
    assert 0.05 * math.exp(-4.0) < m["limit_cycle_vRc_amplitude"] < 0.05 * math.exp(-3.0)


def test_decay_rate_of_the_dominant_mode_after_a_renewed_excitation():
    # What the detailed runs show: a large quasi-static step at the entry, a faster-decaying
    # second mode at 14 Hz, and the 48 Hz mode kicked again 1.2 s after the entry (a
    # contact event).  The decay fit must return the 48 Hz mode's rate from its final decay
    # (1 %, as for the clean signal above), not a mixture of the ringing, the step and the kick.
    t = _time(5.0)
    tau = np.clip(t - T_ENTRY, 0.0, None)
    sigma = -1.8
    kick = 1.2
    a48 = 0.05 * np.exp(sigma * tau) + np.where(tau >= kick, 0.01 * np.exp(sigma * (tau - kick)), 0)
    v = (a48 * np.sin(2 * np.pi * F * tau) + 0.03 * np.exp(-8 * tau) * np.sin(2 * np.pi * 14 * tau)
         + 0.17 * (1 - np.exp(-20 * tau)))
    v = np.where(t >= T_ENTRY, v, 0.0)
    m = oscillation_metrics(t, v, SETTINGS)
    assert m["vibration_frequency_hz"] == pytest.approx(F, abs=0.1)
    assert m["growth_rate_per_s"] == pytest.approx(sigma, rel=0.01)
    assert m["growth_fit_window_s"][0] >= T_ENTRY + kick


def test_growth_to_a_hard_limit_cycle():
    # exponential growth at σ until it reaches A_lc, then constant: the fit over amplitudes
    # below A_lc/2 sees the pure exponential (rate σ within 1 %); the limit cycle is A_lc
    # (parabolic peak refinement at 42 samples a cycle: error < 0.1 %).
    t = _time(4.0)
    sigma, a0, a_lc = 5.0, 2e-4, 0.12
    amp = np.minimum(a0 * np.exp(sigma * np.clip(t - T_ENTRY, 0, None)), a_lc)
    m = oscillation_metrics(t, _oscillation(t, amp), SETTINGS)
    assert m["growth_rate_per_s"] == pytest.approx(sigma, rel=0.01)
    assert m["limit_cycle_vRc_amplitude"] == pytest.approx(a_lc, rel=1e-3)
    assert m["vibration_frequency_hz"] == pytest.approx(F, abs=0.1)
    assert m["self_excited"] is True


def test_stuart_landau_growth_rate_bounds():
    # Amplitude of dA/dt = σ A (1 - A²/A_lc²): A = a0 e^{στ}/sqrt(1 + (a0/A_lc)²(e^{2στ}-1)).
    # Its local log-slope falls from σ to 0.75 σ at A = A_lc/2 (the fit's upper amplitude),
    # so the fitted rate must lie in [0.75 σ, σ]; the limit cycle is A_lc.
    t = _time(4.0)
    sigma, a0, a_lc = 6.0, 1e-4, 0.1
    e = np.exp(sigma * np.clip(t - T_ENTRY, 0, None))
    amp = a0 * e / np.sqrt(1 + (a0 / a_lc) ** 2 * (e**2 - 1))
    m = oscillation_metrics(t, _oscillation(t, amp), SETTINGS)
    assert 0.75 * sigma <= m["growth_rate_per_s"] <= sigma
    assert m["limit_cycle_vRc_amplitude"] == pytest.approx(a_lc, rel=1e-3)
    assert m["self_excited"] is True


def test_persisting_oscillation_is_self_excited_without_growth_phase():
    # Constant amplitude from the entry on: "persists"; no growth is observable, so the
    # growth rate is None with a note (not a misleading 0); the last window's rate is 0
    # (|σ| < 1e-3 1/s for an exact constant envelope).
    t = _time(3.0)
    m = oscillation_metrics(t, _oscillation(t, np.full_like(t, 0.08)), SETTINGS)
    assert m["self_excited"] is True
    assert m["growth_rate_per_s"] is None and "no growth phase" in m["growth_note"]
    assert abs(m["last_window_growth_rate_per_s"]) < 1e-3
    assert m["limit_cycle_vRc_amplitude"] == pytest.approx(0.08, rel=1e-3)


def test_limit_cycle_below_entry_ringing_is_self_excited():
    # Ringing after the entry decays at 3 1/s onto a limit cycle of 0.1 m/s:
    # A = 0.1 + 0.2 e^{-3τ}.  The first window (τ in [0.2, 0.7]) has a median amplitude
    # ≈ 0.15, the last ≈ 0.1 (ratio 0.66 < 0.8), but the last window's rate
    # d ln A/dτ ≈ -0.04 1/s is above σ* = ln 0.8 / 1.3 = -0.17 1/s: settled, self-excited.
    t = _time(3.0)
    tau = np.clip(t - T_ENTRY, 0, None)
    m = oscillation_metrics(t, _oscillation(t, 0.1 + 0.2 * np.exp(-3 * tau)), SETTINGS)
    assert m["last_window_vRc_amplitude"] < 0.8 * m["first_window_vRc_amplitude"]
    assert m["self_excited"] is True


def test_slow_decay_just_below_ratio_is_not_self_excited():
    # Windows 1.3 s apart: σ = ln(0.7)/1.3 gives an amplitude ratio 0.7 < 0.8 -> decays.
    t = _time(3.0)
    sigma = math.log(0.7) / 1.3
    amp = 0.05 * np.exp(sigma * np.clip(t - T_ENTRY, 0, None))
    assert oscillation_metrics(t, _oscillation(t, amp), SETTINGS)["self_excited"] is False
    sigma = math.log(0.9) / 1.3  # ratio 0.9 >= 0.8: persists
    amp = 0.05 * np.exp(sigma * np.clip(t - T_ENTRY, 0, None))
    assert oscillation_metrics(t, _oscillation(t, amp), SETTINGS)["self_excited"] is True


def test_oscillation_decaying_to_rest_keeps_frequency_and_rate():
    # σ = -8 1/s: the last window (τ in [1.5, 2] s) holds 0.05 e^{-12} = 3e-7 m/s < floor:
    # at rest, not self-excited; frequency and decay rate come from the ringing after the
    # entry (exact exponential sinusoid: 0.1 Hz and 1 % as in the decay test).
    t = _time(3.0)
    amp = 0.05 * np.exp(-8.0 * np.clip(t - T_ENTRY, 0, None))
    m = oscillation_metrics(t, _oscillation(t, amp), SETTINGS)
    assert m["self_excited"] is False
    assert m["last_window_vRc_amplitude"] < SETTINGS.amplitude_floor
    assert m["vibration_frequency_hz"] == pytest.approx(F, abs=0.1)
    assert m["growth_rate_per_s"] == pytest.approx(-8.0, rel=0.01)


def test_rest_below_floor_is_not_self_excited():
    t = _time(3.0)
    # 1e-6 m/s of ripple on a drifting offset: at rest (floor 1e-3 m/s), not self-excited
    m = oscillation_metrics(t, _oscillation(t, np.full_like(t, 1e-6)), SETTINGS)
    assert m["self_excited"] is False
    # the drift line fitted over the 0.5 s window also takes up part of the sinusoid:
    # up to 6/(ω T) = 4 % of its amplitude at the window's ends
    assert m["limit_cycle_vRc_amplitude"] == pytest.approx(1e-6, rel=6 / (2 * np.pi * F * 0.5))
    assert m["vibration_frequency_hz"] is None


AXLES = default_axle_names((2,))
LEFT_CURVE = resolve_roles(AXLES, "left")


def _steady_data(t: np.ndarray) -> dict[str, np.ndarray]:
    n = t.size
    flange = np.zeros((n, 3), bool)
    flange[:, 0] = True
    flange[t > T_ENTRY + 0.1, 1] = True  # outer (right) leading flange after entry
    normal_inner = np.zeros((n, 3))
    normal_inner[:, 0] = 35e3 + 2e3 * np.sin(2 * np.pi * F * t)  # mean 35 kN (whole cycles)
    return {
        "t": t,
        "aoa.bogie1.axle1": np.where(t > T_ENTRY, -0.04 + 1e-3 * np.sin(2 * np.pi * F * t), 0.0),
        "contact.bogie1.axle1.right.active": flange,
        "contact.bogie1.axle1.left.normal_force": normal_inner,
        "contact.bogie1.axle1.right.normal_force": np.zeros((n, 3)),
        "contact.bogie1.axle1.left.active": flange[:, [0, 0, 0]] & np.array([True, False, False]),
    }


def test_steady_state_means():
    # Last window [2.5, 3] s = 24 whole cycles at 48 Hz: ripples average out exactly up to
    # one sample (2 kHz sampling of the window end): 1e-5 rad and 1 N.
    t = _time(3.0)
    m = steady_state_metrics(_steady_data(t), LEFT_CURVE, SETTINGS)
    assert m["angle_of_attack_leading"] == pytest.approx(-0.04, abs=1e-5)
    assert m["flange_contact_outer_leading"] is True
    assert m["flange_contact_outer_leading_fraction"] == 1.0
    assert m["inner_leading_normal_force"] == pytest.approx(35e3, abs=5.0)
    # the other side (swap inner/outer) has no flange contact
    swapped = steady_state_metrics(_steady_data(t), resolve_roles(AXLES, "right"), SETTINGS)
    assert swapped["flange_contact_outer_leading"] is False
    assert swapped["inner_leading_normal_force"] == 0.0


def test_run_metrics_on_short_record_gives_none_and_notes():
    t = _time(1.2)  # ends before entry + transient + 2 windows
    data = {**_steady_data(t), "yRc_dot": _oscillation(t, np.full_like(t, 0.05))}
    m = run_metrics(data, LEFT_CURVE, SETTINGS)
    assert m["vibration_frequency_hz"] is None
    assert m["angle_of_attack_leading"] is None
    assert len(m["metric_notes"]) == 2
    assert all("record ends" in note for note in m["metric_notes"])


def test_irregular_samples_are_put_on_a_uniform_grid():
    # An adaptive-step run samples at the first step past each output instant: jitter of
    # up to a quarter output period.  Linear interpolation back onto the grid lowers the
    # 48 Hz peaks by at most (π f h)²/2 = 0.3 %, so the limit cycle is within 0.5 %; the
    # growth fit spans ln(0.06/2e-4) = 5.7 log units, so 0.3 % amplitude errors move its
    # slope by far less than the 1 % allowed.
    rng = np.random.default_rng(1)
    t = _time(4.0)
    t = np.sort(t + rng.uniform(0.0, 0.25 * H, t.size))
    sigma, a0, a_lc = 5.0, 2e-4, 0.12
    amp = np.minimum(a0 * np.exp(sigma * np.clip(t - T_ENTRY, 0, None)), a_lc)
    m = oscillation_metrics(t, _oscillation(t, amp), SETTINGS)
    assert m["vibration_frequency_hz"] == pytest.approx(F, abs=0.1)
    assert m["limit_cycle_vRc_amplitude"] == pytest.approx(a_lc, rel=5e-3)
    assert m["growth_rate_per_s"] == pytest.approx(sigma, rel=0.01)


def test_assessment_iterates_over_every_axle_of_a_two_bogie_vehicle():
    """A module on two bogies (8 wheels): the guiding force ΣY = -(Y_left + Y_right) of the
    rails on each wheelset (EN 14363's track-shift force) is found for all four axles, each
    from its own wheels, and the roles of a right curve pick the leading bogie's first axle."""
    from trambogie.scenario.metrics import AssessmentSettings, assessment_series

    axles = default_axle_names((2, 2))
    wheels = [f"{a}.{s}" for a in axles for s in ("left", "right")]
    n = 50
    data: dict = {"t": np.linspace(0.0, 1.0, n), "axle_names": np.array(axles),
                  "wheel_names": np.array(wheels)}
    lateral = {}
    for i, w in enumerate(wheels):
        force = np.zeros((n, 3, 3))
        force[:, 0, 1] = lateral[w] = 1e3 * (i + 1) * (1 if w.endswith("left") else -0.5)
        force[:, 0, 2] = 35e3  # tread only, vertical load
        data[f"contact.{w}.force_track"] = force
        data[f"contact.{w}.contact_angle"] = np.zeros((n, 3))
        data[f"contact.{w}.normal_force"] = np.c_[np.full(n, 35e3), np.zeros((n, 2))]
        data[f"contact.{w}.creep_force"] = np.zeros((n, 3, 3))
        data[f"contact.{w}.creepage"] = np.zeros((n, 3, 3))
        data[f"contact.{w}.active"] = np.c_[np.ones(n, bool), np.zeros((n, 2), bool)]
    series = assessment_series(data, AssessmentSettings(mu=0.36))
    for a in axles:
        expected = -(lateral[f"{a}.left"] + lateral[f"{a}.right"])
        np.testing.assert_allclose(series[f"axle.{a}.guiding_force"], expected, rtol=1e-12)
    assert {k for k in series if k.startswith("wheel.") and k.endswith(".Y")} == {
        f"wheel.{w}.Y" for w in wheels}
    roles = resolve_roles(axles, "right")
    assert roles["inner_leading_wheel"] == "bogie1.axle1.right"
    assert roles["trailing_axle"] == "bogie1.axle2"
