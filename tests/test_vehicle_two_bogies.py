"""A tram module on two bogies (tram_module_two_bogies.toml: one car body on a leading and a
trailing generic bogie 6 m apart): the assembly of several bogies, from theory.

1. Statics: the wheels carry the whole weight (nothing else supports the car body
   vertically: the traction body only pulls it along), and on the straight every axle's
   left and right wheel carry the same load (the vehicle and the track are symmetric).
2. Curve entry: the trailing bogie meets the same track (bogie distance) / V later, so its
   leading axle's angle of attack follows the leading bogie's with that delay and settles
   at the same value but for the car body's yaw relative to each bogie.
"""

from __future__ import annotations

import numpy as np
import pytest

from trambogie.bogie.params import GRAVITY
from trambogie.scenario import load_scenario
from trambogie.scenario.runner import CURVE_LEAD, build_model

SCENARIO = "curve_entry_r25_4ms_two_bogies"
PERIOD_S = 0.01


def test_static_loads_carry_the_weight_symmetrically():
    scenario = load_scenario(SCENARIO)
    model = build_model(scenario)
    assert model.axle_names == ("bogie1.axle1", "bogie1.axle2", "bogie2.axle1", "bogie2.axle2")
    assert set(model.body_names) >= {"carbody", "bogie1.frame", "bogie2.frame",
                                     "bogie2.axle2.right.rim"}
    loads = model.static_equilibrium()
    assert list(loads) == model.wheel_names
    weight = model.vehicle.supported_mass * GRAVITY
    # the static Newton iteration stops at a relative residual of 1e-10 of the load steps:
    # 1e-8 leaves two orders for the sum of eight wheels
    assert sum(loads.values()) == pytest.approx(weight, rel=1e-8)
    for axle in model.axle_names:
        assert loads[f"{axle}.left"] == pytest.approx(loads[f"{axle}.right"], rel=1e-8)
    # the car body's centre of gravity midway between the bogies: equal bogie loads
    front = sum(v for k, v in loads.items() if k.startswith("bogie1."))
    assert front == pytest.approx(0.5 * weight, rel=1e-6)


def _half_time(t: np.ndarray, a: np.ndarray, steady: float) -> float:
    """First time [s] at which ``a`` reaches half of ``steady`` (linear interpolation)."""
    k = int(np.argmax(np.abs(a) >= 0.5 * abs(steady)))
    return float(np.interp(0.5 * steady, [a[k - 1], a[k]], [t[k - 1], t[k]]))


def test_trailing_bogie_follows_the_leading_one_by_bogie_distance_over_speed():
    scenario = load_scenario(SCENARIO)
    vehicle = scenario.model
    distance = vehicle.bogies[0].position - vehicle.bogies[1].position
    delay = distance / scenario.settings.speed
    s0 = scenario.track().curve_entry - vehicle.front_extent - CURVE_LEAD
    model = build_model(scenario, s0)
    model.static_equilibrium()
    samples: list[dict] = []
    model.run(delay + 1.0, PERIOD_S, samples.append)
    t = np.array([s["t"] for s in samples])
    lead = np.array([s["aoa.bogie1.axle1"] for s in samples])
    trail = np.array([s["aoa.bogie2.axle1"] for s in samples])
    last = t > t[-1] - 0.3
    steady_lead, steady_trail = float(lead[last].mean()), float(trail[last].mean())
    # both bogies curve as rigid-frame bogies do: the leading axle points outwards
    assert steady_lead < -0.03 and steady_trail < -0.03
    # same curving but for the secondary yaw moment of the car body turned against each
    # bogie by +-distance / (2 R) = 0.12 rad (0.1 MN m/rad x 0.12 rad = 12 kN m, opposite
    # on the two bogies): 5 % (measured 2.7 %)
    assert steady_trail == pytest.approx(steady_lead, rel=0.05)
    # the delay of the entry: two output periods (2 % of the 1.5 s delay)
    lag = _half_time(t, trail, steady_trail) - _half_time(t, lead, steady_lead)
    assert lag == pytest.approx(delay, abs=2 * PERIOD_S)
