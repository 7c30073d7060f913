"""Detailed bogie model on the straight: static equilibrium and symmetric straight running.

One model (built once per module: ~2 s) serves all tests here.
"""

import numpy as np
import pytest

from trambogie.bogie import axlebridge

from trambogie.bogie.contact_force import HertzTable
from trambogie.bogie.model import BogieModel
from trambogie.bogie.params import GRAVITY, ContactSettings, load_bogie
from trambogie.contact.hertz import hertz_constants
from trambogie.params import ParameterError
from trambogie.track import Track

SPEED = 4.0


@pytest.fixture(scope="module")
def straight_run():
    p = load_bogie()
    track = Track(straight_length=30.0, radius=25.0, curve_length=10.0)
    model = BogieModel(p, track, SPEED, ContactSettings(), step_size=2e-4)
    loads = model.static_equilibrium()
    samples = []
    model.run(0.06, 2e-3, samples.append)
    return p, model, loads, samples


def test_static_wheel_loads_carry_the_weight(straight_run):
    p, _, loads, _ = straight_run
    weight = p.supported_mass * GRAVITY
    # Newton's relative tolerance 1e-10 on ~1e5 N residuals: the vertical balance must close
    # to far better than 1e-6 (measured 3e-12); the sum includes the normal force's
    # vertical components of every active slot.
    assert sum(loads.values()) == pytest.approx(weight, rel=1e-6)
    # centre of gravity above the bogie centre and a symmetric vehicle: equal wheel loads
    for load in loads.values():
        assert load == pytest.approx(weight / 4, rel=1e-6)


def test_straight_running_stays_centred_and_symmetric(straight_run):
    _, model, _, samples = straight_run
    assert samples[-1]["t"] == pytest.approx(0.06)
    for smp in samples:
        for body in model.body_names:
            if "left" in body or "right" in body:
                continue
            # bodies on the centre line stay there: round-off only (1e-9 m)
            assert abs(smp[f"body.{body}.position"][1]) < 1e-9
        for axle in model.axle_names:
            assert abs(smp[f"aoa.{axle}"]) < 1e-9
            left = smp[f"body.{axle}.left.rim.position"]
            right = smp[f"body.{axle}.right.rim.position"]
            assert left[1] == pytest.approx(-right[1], abs=1e-9)
            assert left[2] == pytest.approx(right[2], abs=1e-9)
            nl = smp[f"contact.{axle}.left.normal_force"]
            nr = smp[f"contact.{axle}.right.normal_force"]
            assert nl == pytest.approx(nr, rel=1e-6)
            # mirrored lateral creep forces (spin creep of the coned treads)
            fl = smp[f"contact.{axle}.left.creep_force"][0]
            fr = smp[f"contact.{axle}.right.creep_force"][0]
            assert fl[1] == pytest.approx(-fr[1], rel=1e-6, abs=1e-6)
        # forward motion at the prescribed speed
        assert smp["track_s"] == pytest.approx(model.initial_track_s + SPEED * smp["t"])
        assert smp["body.carbody.position"][0] == pytest.approx(smp["track_s"], abs=1e-5)


def test_only_treads_in_contact_on_the_straight(straight_run):
    _, model, _, samples = straight_run
    for w in model.wheel_names:
        assert samples[-1][f"contact.{w}.active"].tolist() == [True, False, False]


def test_hertz_table_matches_direct_solution():
    G, nu = 8.2e10, 0.28
    table = HertzTable(G, nu)
    rng = np.random.default_rng(1)
    for A, B in zip(10 ** rng.uniform(-1, 2, 20), 10 ** rng.uniform(-1, 2, 20), strict=True):
        hc = hertz_constants(A, B, G, nu)
        a, b, k = table.constants(A, B)
        # linear interpolation in ln(B/A) with step 0.025 of smooth functions: h²/8 |f''| ~ 1e-4
        assert a == pytest.approx(hc.a_unit, rel=2e-4)
        assert b == pytest.approx(hc.b_unit, rel=2e-4)
        assert k == pytest.approx(hc.stiffness, rel=2e-4)


def test_bad_model_inputs_raise_parameter_error():
    p = load_bogie()
    track = Track(straight_length=30.0, radius=25.0, curve_length=10.0)
    with pytest.raises(ParameterError, match="speed"):
        BogieModel(p, track, -1.0, ContactSettings(), 1e-4)
    with pytest.raises(ParameterError, match="integrator"):
        BogieModel(p, track, 4.0, ContactSettings(), 1e-4, integrator="euler")
    with pytest.raises(ParameterError, match="initial_track_s"):
        BogieModel(p, track, 4.0, ContactSettings(), 1e-4, initial_track_s=35.0)


def test_on_sample_can_stop_the_run_cleanly(straight_run):
    from trambogie.bogie.model import StopRun
    _, model, _, _ = straight_run
    t_start = model.time
    seen = []

    def on_sample(smp):
        seen.append(smp["t"])
        if smp["t"] >= t_start + 0.01 - 1e-9:
            raise StopRun("interrupted", "user stop")

    with pytest.raises(StopRun) as err:
        model.run(t_start + 1.0, 2e-3, on_sample)
    assert err.value.status == "interrupted"
    # stopped at the first sample at or after +0.01 s: samples every 2 ms from t_start
    assert seen[-1] == pytest.approx(t_start + 0.01, abs=1e-9)
    assert model.time == pytest.approx(seen[-1], abs=1e-9)
    assert np.diff(seen) == pytest.approx(2e-3, abs=1e-9)


def test_portal_axlebridge_carries_the_weight_symmetrically():
    # the cranked axle (legs under the hubs, rigid corners) must give the same vertical
    # balance as the straight one: sum of wheel loads = weight to the solver's tolerance
    p = load_bogie(overrides=["axle_drop=0.2"])
    track = Track(straight_length=30.0, radius=25.0, curve_length=10.0)
    model = BogieModel(p, track, SPEED, ContactSettings(), step_size=2e-4)
    loads = model.static_equilibrium()
    weight = p.supported_mass * GRAVITY
    assert sum(loads.values()) == pytest.approx(weight, rel=1e-6)
    assert loads["bogie1.axle1.left"] == pytest.approx(loads["bogie1.axle1.right"], rel=1e-6)
    smp = model.sample()
    line = smp["axle.bogie1.axle1.centreline"]
    # right hub, leg down, crossbeam, leg up, left hub (no stub axles: leg_inset 0) with the
    # reference preset's mesh: 4 + 12 + 4 elements (axlebridge.LEG_ELEMENTS, the uniform
    # portal crossbeam) -> 21 points
    legs = axlebridge.LEG_ELEMENTS["geometrically_exact"]
    assert line.shape == (2 * legs + 13, 3)
    assert line[0, 2] == pytest.approx(line[-1, 2], abs=1e-9)
    assert line[legs, 2] == pytest.approx(line[0, 2] - 0.2, abs=2e-3)  # the drop (sag < 2 mm)


def test_run_refuses_more_turning_than_the_rotation_coordinates_allow():
    p = load_bogie()
    track = Track(straight_length=3.0, radius=25.0, curve_length=60.0)
    model = BogieModel(p, track, SPEED, ContactSettings(), step_size=2e-4)
    with pytest.raises(ParameterError, match="heading"):
        model.run(15.0, 1e-3, lambda smp: None)
