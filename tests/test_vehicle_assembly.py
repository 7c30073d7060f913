"""The assembly of layouts the shipped files do not have: three axles in a bogie, and axles
of different templates in one bogie.  Statics from theory: the wheels carry the whole
weight (the traction body carries none vertically), and each axle's two wheels carry
equal loads on the straight (symmetric vehicle and track)."""

from __future__ import annotations

import copy
import dataclasses
import tomllib

import pytest

from trambogie import resources
from trambogie.bogie.params import GRAVITY
from trambogie.scenario import load_scenario
from trambogie.scenario.runner import build_model
from trambogie.vehicle.loader import vehicle_from_data


def _generic() -> dict:
    with resources.find("models", "tram_bogie_generic").open("rb") as fh:
        return tomllib.load(fh)


def _static(data: dict):
    vehicle = vehicle_from_data(data, "test vehicle")
    scenario = dataclasses.replace(load_scenario("curve_entry_r25_4ms_generic"), model=vehicle)
    model = build_model(scenario)
    return model, model.static_equilibrium()


def _check_statics(model, loads) -> None:
    assert list(loads) == model.wheel_names
    # the static Newton iteration's relative tolerance is 1e-10 of the load steps
    assert sum(loads.values()) == pytest.approx(model.vehicle.supported_mass * GRAVITY, rel=1e-8)
    for axle in model.axle_names:
        assert loads[f"{axle}.left"] == pytest.approx(loads[f"{axle}.right"], rel=1e-8)


def test_a_bogie_with_three_axles():
    data = _generic()
    axles = data["bogie"][0]["axle"]
    axles.insert(1, {"name": "axle2", "like": "axle1", "position": 0.0})
    axles[2]["name"], axles[2]["like"] = "axle3", "axle1"
    model, loads = _static(data)
    assert model.axle_names == ("bogie1.axle1", "bogie1.axle2", "bogie1.axle3")
    assert len(model.h.wheels) == 6 and len(model.h.contacts) == 6
    _check_statics(model, loads)


def test_axles_of_different_templates_in_one_bogie():
    """The leading axle on independently rotating resilient wheels, the trailing one a solid
    wheelset of rigid wheels of the same mass (the rigid-axle file's blocks)."""
    data = _generic()
    with resources.find("models", "tram_bogie_rigid_axle").open("rb") as fh:
        rigid = tomllib.load(fh)["bogie"][0]["axle"][0]
    trailing = copy.deepcopy(rigid)
    trailing.update(name="axle2", position=-0.9)
    data["bogie"][0]["axle"][1] = trailing
    model, loads = _static(data)
    assert "bogie1.axle1.left.rim" in model.body_names
    assert "bogie1.axle2.left.wheel" in model.body_names
    assert model.h.couplings["bogie1.axle1"] == [] and len(model.h.couplings["bogie1.axle2"]) == 1
    _check_statics(model, loads)
    # (the split between the axles is not exactly half: the resilient layer lets the
    # leading axle sink 0.2 mm more, the frame pitches, and the car body's pitch support
    # - statically indeterminate - takes a little moment: measured 0.02 %)
