"""The "fast" solver preset against the "reference" preset (issue 11).

The fast preset (trambogie/bogie/solver.py) may be the default only where it reproduces the
reference (h = 1e-4 s, the verified settings) on the headline curve entry and on a
self-excited variant within the issue's tolerances: vibration frequency 0.5 %, growth or
decay rate 0.2 1/s, limit-cycle amplitude 3 %, angle of attack 1 %, flange-impact peak
normal force 10 %.

- The integrator's own error on the ~47 Hz mode, from the generalized-α amplification
  matrix (:func:`trambogie.bogie.solver.integrator_error`), checked against Exudyn
  integrating a linear oscillator: the step's period error is what the fast preset spends
  of the frequency tolerance, its numerical damping is negligible there.
- Short windows (CI, ~40 s of CPU, mostly the reference runs): the curve entry started
  0.2 m before the curve, 1.2 s into it (the flange impact and the ringing that follows),
  and the self-excited variant over its first second of growth, each run with both
  presets; the same analysis (:mod:`trambogie.scenario.metrics`, :mod:`trambogie.signals`)
  on both, frequencies and rates over the same windows.
- The full comparison (slow): both 8 s scenarios with both presets, the five metrics of the
  summaries.
"""

from __future__ import annotations

import json
import math

import exudyn as exu
import exudyn.utilities as eu
import numpy as np
import pytest
from scipy.signal import butter, sosfiltfilt

from trambogie import signals
from trambogie.bogie.solver import SolverSettings, integrator_error
from trambogie.params import SCENARIOS_DIR
from trambogie.scenario import load_scenario
from trambogie.scenario.runner import run_scenario

HEADLINE = SCENARIOS_DIR / "curve_entry_r25_4ms_generic.toml"  # pins the generic bogie
# the calibrated bogie of the headline scenario self-excites (the table1_modal variant did so
# only while the axle damping was not applied)
SELF_EXCITED = SCENARIOS_DIR / "curve_entry_r25_4ms.toml"
# Issue 11's tolerances of the fast preset against the reference.
FREQUENCY_REL = 0.005
RATE_ABS = 0.2  # 1/s
AMPLITUDE_REL = 0.03
AOA_REL = 0.01
FLANGE_PEAK_REL = 0.10


# ---- the integrator on a linear mode ---------------------------------------------------

def _simulated_oscillator(frequency_hz: float, step: float, rho: float) -> tuple[float, float]:
    """(frequency [Hz], growth rate [1/s]) of a mass on a spring integrated by Exudyn's
    generalized-α with the solver settings of SolverSettings (1 s, released at rest)."""
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground = mbs.CreateGround()
    mass = mbs.CreateMassPoint(referencePosition=[0.0, 0.0, 0.0], initialDisplacement=[1e-3, 0, 0],
                               mass=1.0, gravity=[0.0, 0.0, 0.0])
    mbs.CreateSpringDamper(itemNumbers=[ground, mass], localPosition0=[-1.0, 0.0, 0.0],
                           stiffness=(2 * math.pi * frequency_hz) ** 2, referenceLength=1.0)
    node = mbs.GetObject(mass)["nodeNumber"]
    sensor = mbs.AddSensor(eu.SensorNode(nodeNumber=node, storeInternal=True,
                                         outputVariableType=exu.OutputVariableType.Position))
    mbs.Assemble()
    settings = SolverSettings.preset("reference", step_size=step, spectral_radius=rho,
                                     relative_tolerance=1e-12, absolute_tolerance=1e-12
                                     ).exudyn(0.0, 1.0)
    settings.solution.sensors.writePeriod = step  # default 0.01 s
    mbs.SolveDynamic(settings)
    data = mbs.GetSensorStoredData(sensor)
    t, x = data[:, 0], data[:, 1]
    fit = signals.fit_growth_rate(t, x, min_period=0.5 / frequency_hz)
    return signals.dominant_frequency(t, x, fmin=0.5 * frequency_hz), fit.rate


@pytest.mark.parametrize("step", [5e-4, 1e-3])
def test_integrator_error_on_the_47_hz_mode(step):
    # The amplification-matrix prediction against Exudyn's integration of the same linear
    # oscillator: frequencies agree to 0.02 % of f (the FFT peak of 47 cycles is
    # interpolated; the predicted shifts are 0.18 % and 0.73 %), growth rates to 0.01 1/s.
    f, rho = 47.0, 0.9
    rel, sigma = integrator_error(f, step, rho)
    f_sim, sigma_sim = _simulated_oscillator(f, step, rho)
    assert f_sim / f - 1.0 == pytest.approx(rel, abs=2e-4)
    assert sigma_sim == pytest.approx(sigma, abs=0.01)


def test_fast_step_spends_little_of_the_tolerances_on_the_integrator():
    # The fast preset's step on the ~47 Hz mode: the period error must leave most of the
    # 0.5 % frequency tolerance to the model's nonlinear response, and the numerical
    # damping must be far below the 0.2 1/s rate tolerance (closed form: -(ωh)²/12 =
    # -0.18 % at h = 5e-4 s); h = 1e-3 s would exceed the frequency tolerance alone.
    fast = SolverSettings.preset("fast")
    rel, sigma = integrator_error(47.0, fast.step_size, fast.spectral_radius)
    assert abs(rel) < 0.5 * FREQUENCY_REL
    assert abs(sigma) < 0.01 * RATE_ABS
    rel_1ms, _ = integrator_error(47.0, 1e-3, fast.spectral_radius)
    assert abs(rel_1ms) > FREQUENCY_REL
    assert rel == pytest.approx(-(2 * math.pi * 47.0 * fast.step_size) ** 2 / 12, rel=0.05)


# ---- short windows of the real model ---------------------------------------------------

# entry after 0.2 m of straight; the vibration band from 30 Hz: in 0.6 s after the entry the
# quasi-static ~13 Hz response of the entry would otherwise be the dominant frequency
SHORT = ["curve_entry_time=0.05", "transient=0.1", "steady_window=0.25", "f_min=30",
         "f_max=400"]


def _run(tmp_path, scenario, accuracy: str, overrides: list[str]) -> dict:
    """One run of ``scenario`` with the preset ``accuracy``: scenario, summary, arrays."""
    sc = load_scenario(scenario, overrides + [f"accuracy={accuracy}"])
    out = tmp_path / f"{scenario.stem}_{accuracy}"
    outcome = run_scenario(sc, out, flush_interval=None)
    assert outcome.status == "completed", outcome.message
    data = dict(np.load(out / "timeseries.npz"))
    return {"scenario": sc, "summary": outcome.summary, "data": data}


IMPACT_WINDOW = 0.5  # s after the curve entry: the outer leading flange's impact (~0.16 s)


def _flange_peak(run: dict) -> float:
    """Peak normal force [N] of the outer leading wheel's flange slot in the impact window
    (later peaks of the self-excited variant's limit cycle are not the impact)."""
    sc = run["scenario"]
    t = run["data"]["t"]
    entry = sc.settings.curve_entry_time
    window = (t >= entry) & (t <= entry + IMPACT_WINDOW)
    flange = run["data"][f"contact.bogie1.axle1.{sc.track().outer_side}.normal_force"][:, 1]
    return float(np.max(flange[window]))


def _band_passed(run: dict, frequency: float) -> tuple[np.ndarray, np.ndarray]:
    t, v = run["data"]["t"], run["data"]["yRc_dot"]
    fs = 1.0 / float(np.median(np.diff(t)))
    sos = butter(4, [frequency / 1.25, frequency * 1.25], btype="bandpass", fs=fs, output="sos")
    return t, sosfiltfilt(sos, v - np.mean(v))


def _both(tmp_path, scenario, overrides: list[str]) -> dict:
    return {a: _run(tmp_path, scenario, a, overrides) for a in ("fast", "reference")}


def _mean_frequency(t: np.ndarray, x: np.ndarray, t_start: float, t_end: float) -> float:
    """Mean frequency [Hz] of a band-passed signal over [t_start, t_end]: whole cycles
    between its first and last upward zero crossings (linearly interpolated; 25 cycles
    at 2 kHz sampling resolve 1e-4 of f, where the FFT peak of a short decaying record
    is no better than ~0.5 %)."""
    sel = (t >= t_start) & (t <= t_end)
    t, x = t[sel], x[sel]
    up = np.nonzero((x[:-1] < 0.0) & (x[1:] >= 0.0))[0]
    crossings = t[up] - x[up] * (t[up + 1] - t[up]) / (x[up + 1] - x[up])
    return (crossings.size - 1) / (crossings[-1] - crossings[0])


# s: the ringing's final decay; after the impact (~0.21 s) the envelope beats down to a node
# at ~0.5 s (two modes), rises to its last maximum at ~0.72 s and decays; the window ends 8
# periods before the record's end (the zero-phase filter's edge)
RINGING = (0.72, 1.08)


@pytest.fixture(scope="module")
def headline_short(tmp_path_factory):
    return _both(tmp_path_factory.mktemp("headline_short"), HEADLINE, SHORT + ["t_end=1.25"])


def test_fast_preset_through_the_curve_entry(headline_short):
    fast, ref = headline_short["fast"], headline_short["reference"]
    sf, sr = fast["summary"], ref["summary"]
    # the flange impact of the outer leading wheel (~0.17 s after the entry)
    assert _flange_peak(fast) == pytest.approx(_flange_peak(ref), rel=FLANGE_PEAK_REL)
    assert sf["angle_of_attack_leading"] == pytest.approx(sr["angle_of_attack_leading"],
                                                          rel=AOA_REL)
    # the ringing after the impact: the ~47 Hz in-phase mode, its frequency and decay
    # (in one window after the impact for both runs, band-passed about the reference's
    # frequency: the metrics' own decay fit starts at each record's envelope maximum, which
    # in 0.6 s of record moves the window between the two runs)
    f_ref = sr["vibration_frequency_hz"]
    assert f_ref == pytest.approx(47.1, abs=1.0)
    freqs, rates = [], []
    for run in (fast, ref):
        t, x = _band_passed(run, f_ref)
        freqs.append(_mean_frequency(t, x, RINGING[0], RINGING[1]))
        rates.append(signals.fit_growth_rate(t, x, t_start=RINGING[0], t_end=RINGING[1],
                                             min_period=0.5 / f_ref).rate)
    assert freqs[0] == pytest.approx(freqs[1], rel=FREQUENCY_REL)
    assert rates[1] < -1.0  # decaying, as the 8 s run from its last envelope maximum
    assert rates[0] == pytest.approx(rates[1], abs=RATE_ABS)


@pytest.fixture(scope="module")
def self_excited_short(tmp_path_factory):
    return _both(tmp_path_factory.mktemp("self_excited_short"), SELF_EXCITED,
                 SHORT + ["t_end=1.25"])


def test_fast_preset_keeps_the_self_excited_growth(self_excited_short):
    # The calibrated bogie's ~48.2 Hz mode grows (+0.33 1/s linearised, beating with its
    # decaying trailing partner at 48.5 Hz): the growth rate and frequency fitted over the same
    # window after the entry transient, band-passed about the reference's frequency,
    # must agree.
    fast, ref = self_excited_short["fast"], self_excited_short["reference"]
    f_ref = ref["summary"]["vibration_frequency_hz"]
    assert f_ref == pytest.approx(48.2, abs=1.0)
    rates, freqs = [], []
    for run in (fast, ref):
        t, x = _band_passed(run, f_ref)
        rates.append(signals.fit_growth_rate(t, x, t_start=0.4, t_end=1.05,
                                             min_period=0.5 / f_ref).rate)
        freqs.append(_mean_frequency(t, x, 0.4, 1.05))
    assert freqs[0] == pytest.approx(freqs[1], rel=FREQUENCY_REL)
    assert rates[0] == pytest.approx(rates[1], abs=RATE_ABS)
    assert fast["summary"]["angle_of_attack_leading"] == pytest.approx(
        ref["summary"]["angle_of_attack_leading"], rel=AOA_REL)
    assert _flange_peak(fast) == pytest.approx(_flange_peak(ref), rel=FLANGE_PEAK_REL)


# ---- the full comparison ---------------------------------------------------------------

FULL_METRICS = ("vibration_frequency_hz", "growth_rate_per_s", "limit_cycle_vRc_amplitude",
                "angle_of_attack_leading")


@pytest.mark.slow
@pytest.mark.parametrize("scenario", [HEADLINE, SELF_EXCITED], ids=["headline", "self_excited"])
def test_fast_preset_matches_the_reference_over_the_whole_run(tmp_path, scenario):
    runs = _both(tmp_path, scenario, [])
    fast, ref = runs["fast"]["summary"], runs["reference"]["summary"]
    table = {k: (fast[k], ref[k]) for k in FULL_METRICS}
    table["flange_peak_N"] = (_flange_peak(runs["fast"]), _flange_peak(runs["reference"]))
    print(json.dumps({"scenario": scenario.name, "fast, reference": table}))
    assert fast["self_excited"] == ref["self_excited"]
    assert fast["vibration_frequency_hz"] == pytest.approx(ref["vibration_frequency_hz"],
                                                           rel=FREQUENCY_REL)
    if ref["self_excited"]:
        assert fast["growth_rate_per_s"] == pytest.approx(ref["growth_rate_per_s"], abs=RATE_ABS)
    else:
        # A decaying run: both records' decay over the reference's fit window, band-passed
        # about its frequency.  Not the summaries' own rates: their window starts after the
        # last >10 % rise of the envelope, and near a beat node of the in-phase pair (< 1 Hz
        # apart) such rises come and go with small differences, so the window moved by a
        # beat between the presets (generic bogie: fast -2.63 from 3.20 s, reference -2.90
        # from 3.62 s; with the fast preset's tolerance at 0.1 N it too starts at 3.62 s and
        # gives -2.89), while the linearised modes agree (-2.909 / -2.931 1/s).
        t0, t1 = ref["growth_fit_window_s"]
        f_ref = ref["vibration_frequency_hz"]
        rates = [signals.fit_growth_rate(*_band_passed(runs[a], f_ref), t_start=t0, t_end=t1,
                                         min_period=0.5 / f_ref).rate
                 for a in ("fast", "reference")]
        print(json.dumps({"decay over the reference's window": rates}))
        assert rates[0] == pytest.approx(rates[1], abs=RATE_ABS)
    assert fast["angle_of_attack_leading"] == pytest.approx(ref["angle_of_attack_leading"],
                                                            rel=AOA_REL)
    assert table["flange_peak_N"][0] == pytest.approx(table["flange_peak_N"][1],
                                                      rel=FLANGE_PEAK_REL)
    if ref["self_excited"]:  # a limit cycle to compare (the headline run decays to rest)
        assert fast["limit_cycle_vRc_amplitude"] == pytest.approx(
            ref["limit_cycle_vRc_amplitude"], rel=AMPLITUDE_REL)
