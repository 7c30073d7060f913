"""The vehicle format (trambogie-vehicle/1, docs/model-format.md): structure, ``like``,
overrides by path and suffix, sources and units, and one clear error per bad input naming
the file and the key path.  No Exudyn: the description only."""

from __future__ import annotations

import tomllib

import pytest

from trambogie.params import ParameterError
from trambogie.scenario import load_scenario
from trambogie.vehicle import load_vehicle
from trambogie.vehicle import toml as vtoml
from trambogie.vehicle.loader import vehicle_from_data

GENERIC = "tram_bogie_generic"


def _data(name: str = GENERIC) -> dict:
    from trambogie import resources
    with resources.find("models", name).open("rb") as fh:
        return tomllib.load(fh)


def test_generic_bogie_names_its_parts_and_keeps_sources():
    v = load_vehicle(GENERIC)
    assert v.axle_names == ("bogie1.axle1", "bogie1.axle2")
    assert v.wheel_names == ("bogie1.axle1.left", "bogie1.axle1.right",
                             "bogie1.axle2.left", "bogie1.axle2.right")
    assert "bogie1.axle2.right.rim" in v.body_names and "bogie1.frame" in v.body_names
    # like = "axle1": the second axle is the first one's copy but for its position
    a1, a2 = v.axles
    assert a2.wheel.params == a1.wheel.params and a2.position == -a1.position
    assert "tyre" in a2.wheel.sources["rim_mass"]
    # a block's source applies to each of its keys
    assert "chevron" in a1.primary.sources["ky"]


def test_overrides_by_path_and_by_suffix():
    v = load_vehicle(GENERIC, ["hub_mass=90"])  # a suffix: every instance it matches
    assert [a.wheel.params.hub_mass for a in v.axles] == [90.0, 90.0]
    assert v.axles[0].wheel.sources["hub_mass"].startswith("--set hub_mass")
    v = load_vehicle(GENERIC, ["bogie1.axle2.wheel.hub_mass=90"])  # one instance
    assert [a.wheel.params.hub_mass for a in v.axles] == [150.0, 90.0]
    v = load_vehicle(GENERIC, ["axle2.primary.ky=5e6", "axle_stiffness_scale=0.8"])
    assert [a.primary.params.ky for a in v.axles] == [1.0e7, 5.0e6]
    assert v.axle_stiffness_scale == 0.8
    with pytest.raises(ParameterError, match=r"'ky' matches different keys: "
                       r"bogie\.axle\.primary\.ky, bogie\.secondary\.ky, carbody\.support\.ky"):
        load_vehicle(GENERIC, ["ky=1e6"])
    with pytest.raises(ParameterError, match=r"--set hub_masss: unknown model parameter"):
        load_vehicle(GENERIC, ["hub_masss=90"])
    # another template by --set: its own keys, the old template's gone
    with pytest.raises(ParameterError, match=r"missing parameter 'bogie1\.axle1\.wheel\.mass'"):
        load_vehicle(GENERIC, ["bogie1.axle1.wheel.type=rigid"])
    v = load_vehicle(GENERIC, ["bogie1.axle1.wheel.type=rigid", "bogie1.axle1.wheel.mass=260",
                               "bogie1.axle1.wheel.inertia=[7.5, 13.5]"])
    assert [a.wheel.type for a in v.axles] == ["rigid", "resilient"]


def test_scenario_overrides_and_variants_reach_the_model():
    sc = load_scenario("curve_entry_r25_4ms_generic", ["rim_mass=100", "A=0.2"])
    assert {a.wheel.params.rim_mass for a in sc.model.axles} == {100.0}
    assert sc.contact.A == 0.2
    assert load_scenario("curve_entry_r25_4ms_axle0.8").model.axle_stiffness_scale == 0.8
    with pytest.raises(ParameterError, match=r"--set nonsense: unknown parameter 'nonsense'"):
        load_scenario("curve_entry_r25_4ms_generic", ["nonsense=1"])


@pytest.mark.parametrize("edit, message", [
    (lambda d: d["bogie"][0]["axle"][0]["wheel"].update(type="pneumatic"),
     r"bogie1\.axle1\.wheel\.type = 'pneumatic': unknown wheel template \(known: resilient, rigid\)"),
    (lambda d: d["bogie"][0]["axle"][0]["wheel"].update(rim_mas=1.0),
     r"unknown parameter 'bogie1\.axle1\.wheel\.rim_mas'"),
    (lambda d: d["bogie"][0]["axle"][0]["wheel"].update(hub_mass={"value": 150.0, "unit": "g"}),
     r"'bogie1\.axle1\.wheel\.hub_mass' has unit 'g'; the template declares 'kg'"),
    (lambda d: d["bogie"][0]["axle"][1].update(like="axle9"),
     r"bogie1\.axle2\.like = 'axle9': no sibling \[\[axle\]\]"),
    (lambda d: d["bogie"][0].pop("secondary"), r"bogie1: missing table \[bogie1\.secondary\]"),
    (lambda d: d["bogie"][0]["axle"][0]["wheel"].pop("rim_mass"),
     r"missing parameter 'bogie1\.axle1\.wheel\.rim_mass'"),
    (lambda d: d["bogie"][0]["axle"][0]["wheel"].update(rim_mass=-1.0),
     r"bogie1\.axle1\.wheel: parameter 'rim_mass' = -1\.0 kg must be positive"),
    (lambda d: d["bogie"][0]["axle"][1].update(position=1.0),
     r"axle 'bogie1\.axle2' \(position 1 m\) must be behind 'bogie1\.axle1'"),
    (lambda d: d["bogie"][0]["axle"][0]["primary"].update(lateral_offset=0.9),
     r"bogie1\.axle1: parameter 'primary\.lateral_offset' = 0\.9 m must lie inside the axle"),
    (lambda d: d.update(format="trambogie-vehicle/9"), r"'format' = 'trambogie-vehicle/9'"),
])
def test_bad_input_is_one_error_naming_file_and_key(edit, message):
    data = _data()
    edit(data)
    with pytest.raises(ParameterError, match=message) as err:
        vehicle_from_data(data, "bad_model.toml")
    assert str(err.value).startswith("bad_model.toml")


def test_written_model_reads_back_with_its_sources():
    v = load_vehicle("tram_bogie_table1", ["hub_mass=90"])
    text = vtoml.dump(vtoml.vehicle_tables(v), "resolved")
    back = vehicle_from_data(tomllib.loads(text), "model.toml")
    assert back == v
    assert back.axles[1].wheel.sources == v.axles[1].wheel.sources
    assert "hub_mass = { value = 90.0, unit = \"kg\", source = \"--set hub_mass" in text


def test_flat_files_still_load_and_mean_the_same(tmp_path):
    """A model file of the flat format (before issue 12) is translated on reading."""
    from trambogie.scenario.config import dump_toml, tables_of
    v = load_vehicle(GENERIC)
    flat = tmp_path / "flat.toml"
    flat.write_text(dump_toml(tables_of(v.flat())))
    back = load_vehicle(flat)
    assert back.bogies == v.bogies and back.carbodies == v.carbodies
    assert back.flat() == v.flat()


def test_list_parameters_shows_paths_and_sources(capsys):
    from trambogie.cli import main
    import json
    assert main(["run", "--list-parameters", "curve_entry_r25_4ms", "--json"]) == 0
    rows = [r for r in json.loads(capsys.readouterr().out) if r["set"] == "model"]
    by_name = {r["name"]: r for r in rows}
    row = by_name["bogie1.axle1.axlebridge.drop"]
    assert row["unit"] == "m" and row["value"] > 0 and "prior" in row["source"]
    assert "bogie1.axle2.wheel.layer_tilt" in by_name


def test_calibration_writes_the_vehicle_format():
    """render_model (trambogie calibrate's model file): the vehicle format, the calibrated
    keys with their knob's value and reason as source, readable back."""
    from types import SimpleNamespace

    from trambogie.bogie.calibrate import KNOBS, render_model
    base = load_vehicle(GENERIC).flat()
    values = {k.name: k.prior for k in KNOBS}
    values["hub_mass"] = 95.0
    result = SimpleNamespace(parameters=values, achieved={}, singular_values=[1.0], rank=1,
                             unidentified=[], at_bound={})
    text = render_model(result, base)
    v = vehicle_from_data(tomllib.loads(text), "calibrated.toml")
    assert {a.wheel.params.hub_mass for a in v.axles} == {95.0}
    assert "prior" in v.axles[0].wheel.sources["hub_mass"]
    assert v.axles[0].axlebridge.type == "portal"
    # the car body share keeps the base's static wheel load
    assert v.static_wheel_load == pytest.approx(base.static_wheel_load, rel=1e-12)
