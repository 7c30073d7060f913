"""Parameter set of the detailed bogie: the generic file loads, matches the minimal model's
wheel load (a design target of the file, marked design), and bad values give one
ParameterError naming the key and the source."""

import pytest

from trambogie.bogie.params import GENERIC, ContactSettings, load_bogie
from trambogie.minimal.params import load_minimal
from trambogie.params import ParameterError, build


@pytest.mark.design
def test_generic_file_loads_and_carries_35_kN_per_wheel():
    """Design test: the generic file's masses were chosen for Table 1's wheel load."""
    p = load_bogie()
    table1 = load_minimal()
    # Table 1's F_N = 35 kN; the file's masses are chosen for it: within 2 % (a rounded
    # car body share), the tolerance of "about 35 kN" in the issue.
    assert p.static_wheel_load == pytest.approx(table1.FN, rel=0.02)


@pytest.mark.parametrize("override, key", [
    ("axlebridge.diameter=-0.1", "diameter"),
    ("rim_mass=0", "rim_mass"),
    ("lateral_offset=0.9", "lateral_offset"),
    ("axlebridge.elements=1", "elements"),
    ("layer_axial=0.0", "layer_axial"),
    ("secondary.dy=-1.0", "dy"),
    # flat names are translated (the calibration's and older scripts' overrides)
    ("axle_diameter=-0.1", "diameter"),
    ("resilient_stiffness=[1e8, 1e8, 0.0, 1e7, 1e7, 1e6]", "layer_axial"),
    ("secondary_damping=[1.0, 2.0]", "secondary_damping"),
])
def test_bad_values_name_key_and_source(override, key):
    with pytest.raises(ParameterError, match=key) as err:
        load_bogie(overrides=[override])
    assert "--set" in str(err.value) or str(GENERIC) in str(err.value)


def test_stiffness_scale_override_and_file_name_in_errors(tmp_path):
    assert load_bogie(overrides=["axle_stiffness_scale=1.5"]).axle_stiffness_scale == 1.5
    bad = tmp_path / "bad.toml"
    text = GENERIC.read_text()
    assert "density = { value = 7850.0" in text
    bad.write_text(text.replace("density = { value = 7850.0", "density = { value = -1.0"))
    with pytest.raises(ParameterError, match=r"bad\.toml.*density"):
        load_bogie(bad)


def test_contact_settings_validate():
    assert ContactSettings().method == "polach"
    with pytest.raises(ParameterError, match="kS"):
        build(ContactSettings, {"contact": {"kA": 0.3, "kS": 0.5}}, "scenario.toml")
    with pytest.raises(ParameterError, match="method"):
        build(ContactSettings, {"contact": {"method": "kalker"}}, "scenario.toml")
