"""Part names and roles (trambogie.bogie.names, issue 12 contract §1)."""

import pytest

from trambogie.bogie import names as nm
from trambogie.params import ParameterError

ONE = nm.default_axle_names((2,))
TWO = nm.default_axle_names((2, 2))


def test_default_names_of_one_and_two_bogies():
    assert ONE == ("bogie1.axle1", "bogie1.axle2")
    assert TWO == ("bogie1.axle1", "bogie1.axle2", "bogie2.axle1", "bogie2.axle2")
    assert nm.wheel_names(ONE) == ("bogie1.axle1.left", "bogie1.axle1.right",
                                   "bogie1.axle2.left", "bogie1.axle2.right")
    assert len(nm.wheel_names(TWO)) == 8
    assert nm.bogie_names(TWO) == ("bogie1", "bogie2")


def test_body_names_of_the_generic_bogie():
    bodies = nm.body_names(ONE)
    assert bodies[:4] == ("carbody", "bogie1.frame", "bogie1.axle1", "bogie1.axle2")
    assert bodies[4:6] == ("bogie1.axle1.left.hub", "bogie1.axle1.left.rim")
    assert len(bodies) == 4 + 8
    assert len(set(nm.body_names(TWO))) == 1 + 2 + 4 + 16
    assert nm.body_names(ONE, resilient=False)[4] == "bogie1.axle1.left.wheel"


def test_key_splits_at_its_first_dot_and_names_invert():
    assert nm.split_key("contact.bogie1.axle1.left.normal_force") == (
        "contact", "bogie1.axle1.left.normal_force")
    assert nm.split_key("aoa.bogie2.axle1") == ("aoa", "bogie2.axle1")
    assert nm.split_key("yRc_dot") == ("yRc_dot", "")
    assert nm.axle_of("bogie2.axle1.right") == "bogie2.axle1"
    assert nm.side_of("bogie2.axle1.right") == "right"
    assert nm.bogie_of("bogie2.axle1") == "bogie2"


@pytest.mark.parametrize("direction, inner, outer", [("left", "left", "right"),
                                                     ("right", "right", "left")])
def test_roles_of_one_bogie(direction, inner, outer):
    roles = nm.resolve_roles(ONE, direction)
    assert roles == {"leading_axle": "bogie1.axle1", "trailing_axle": "bogie1.axle2",
                     "inner_leading_wheel": f"bogie1.axle1.{inner}",
                     "outer_leading_wheel": f"bogie1.axle1.{outer}",
                     "inner_trailing_wheel": f"bogie1.axle2.{inner}",
                     "outer_trailing_wheel": f"bogie1.axle2.{outer}"}


def test_roles_of_two_bogies_stay_on_the_leading_bogie():
    """The trailing axle of the bogie pair is the last one of the *leading* bogie (its
    wheelbase decides the angle of attack), not the vehicle's last axle."""
    roles = nm.resolve_roles(TWO, "right")
    assert roles["leading_axle"] == "bogie1.axle1"
    assert roles["trailing_axle"] == "bogie1.axle2"
    assert roles["inner_leading_wheel"] == "bogie1.axle1.right"
    # running the other way the last bogie leads, its last axle first
    back = nm.resolve_roles(TWO, "left", reverse=True)
    assert back["leading_axle"] == "bogie2.axle2"
    assert back["trailing_axle"] == "bogie2.axle1"
    assert back["inner_trailing_wheel"] == "bogie2.axle1.left"


def test_roles_of_single_axle_bogies_and_one_axle():
    axles = nm.default_axle_names((1, 1))
    assert nm.resolve_roles(axles, "left")["trailing_axle"] == "bogie2.axle1"
    single = nm.resolve_roles(("bogie1.axle1",), "left")
    assert set(single) == {"leading_axle", "inner_leading_wheel", "outer_leading_wheel"}


@pytest.mark.parametrize("args, word", [((ONE, "up"), "curve direction"),
                                        (((), "left"), "no axles"),
                                        ((("a.b", "a.b"), "left"), "not unique"),
                                        ((("axle1",), "left"), "axle1")])
def test_bad_names_get_one_line(args, word):
    with pytest.raises(ParameterError, match=word):
        nm.resolve_roles(*args)


def test_legacy_keys_map_onto_todays():
    """Results written before issue 12 load under today's names (one bogie, two axles)."""
    assert nm.legacy_key("aoa.leading") == "aoa.bogie1.axle1"
    assert nm.legacy_key("axle.trailing.centreline") == "axle.bogie1.axle2.centreline"
    assert nm.legacy_key("contact.leading_right.normal_force") == (
        "contact.bogie1.axle1.right.normal_force")
    assert nm.legacy_key("body.rim_trailing_left.position") == "body.bogie1.axle2.left.rim.position"
    assert nm.legacy_key("body.frame.rotation") == "body.bogie1.frame.rotation"
    assert nm.legacy_key("body.carbody.position") == "body.carbody.position"
    assert nm.legacy_key("yRc_dot") == "yRc_dot"
    old = {"wheel_names": ["leading_left", "leading_right", "trailing_left", "trailing_right"],
           "body_names": ["carbody", "frame", "axle_leading", "hub_leading_left"],
           "aoa.leading": 1.0}
    new = nm.upgrade_legacy(old)
    assert new["wheel_names"] == list(nm.wheel_names(ONE))
    assert new["body_names"] == ["carbody", "bogie1.frame", "bogie1.axle1",
                                 "bogie1.axle1.left.hub"]
    assert new["axle_names"] == list(ONE) and new["aoa.bogie1.axle1"] == 1.0
    assert nm.roles_of(new, "right")["inner_leading_wheel"] == "bogie1.axle1.right"
    assert nm.upgrade_legacy(new) == new


def test_body_kinds():
    axles = nm.default_axle_names((2, 2))
    kinds = {b: nm.body_kind(b, axles) for b in nm.body_names(axles)}
    assert kinds["carbody"] == "carbody" and kinds["bogie2.frame"] == "frame"
    assert kinds["bogie2.axle1"] == "axle" and kinds["bogie1.axle2.right.rim"] == "rim"
    assert nm.body_kind("bogie1.axle1.left.wheel") == "wheel"
    assert nm.body_kind("bogie1.axle1") == "axle"
    assert nm.wheel_of_body("bogie1.axle2.right.hub") == "bogie1.axle2.right"


def test_results_of_before_issue_12_load_under_todays_names(tmp_path):
    """A results directory with the old keys loads renamed, its roles resolved from the
    summary's curve direction (the viewer, the run figures and `trambogie polygon`)."""
    import json

    import numpy as np

    from trambogie.viz.run_data import load_run

    t = np.linspace(0.0, 1.0, 5)
    old = ["leading_left", "leading_right", "trailing_left", "trailing_right"]
    np.savez(tmp_path / "timeseries.npz", t=t, step=np.arange(5), track_s=4.0 * t,
             yRc_dot=0.0 * t, body_names=np.array(["carbody", "frame"]), wheel_names=np.array(old),
             **{"aoa.leading": 0.0 * t, "aoa.trailing": 0.0 * t,
                "contact.leading_right.normal_force": np.ones((5, 3)),
                "body.frame.position": np.zeros((5, 3))})
    (tmp_path / "summary.json").write_text(json.dumps(
        {"status": "completed", "scenario": {"track": {"curve_direction": "right"}}}))
    run = load_run(tmp_path)
    assert run.axles == list(ONE) and run.wheels == list(nm.wheel_names(ONE))
    assert run.names == ["carbody", "bogie1.frame"]
    assert run.roles["inner_leading_wheel"] == "bogie1.axle1.right"
    assert run["contact.bogie1.axle1.right.normal_force"].shape == (5, 3)
    assert "body.bogie1.frame.position" in run.data and "aoa.bogie1.axle2" in run.data
