"""Contact tables: exact at the nodes, honest between them (no smearing across jumps),
continuous penetration, conicity closed forms, S1002/UIC60 figures."""

from __future__ import annotations

import json
import math
from functools import lru_cache

import numpy as np
import pytest

from trambogie import resources
from trambogie.contact.geometry import K_SLOTS, NQ, Q_GAP, Q_YWHEEL, slot_contacts
from trambogie.contact.profiles import grooved_rail, read_profile, tram_wheel
from trambogie.contact.table import ContactTable, Grid, equivalent_conicity
from trambogie.contact.wheel import TableSpec, Wheelset, WheelOnRail
from trambogie.params import ParameterError

DATA = resources.data_dir("profiles")  # shipped with the package (README.md there)

SMALL = TableSpec(u_range=(-0.004, 0.010), u_step=1e-3, roll_range=(-0.004, 0.004),
                  roll_step=4e-3, yaw_range=(-0.02, 0.02), yaw_step=0.02)


@pytest.fixture(autouse=True)
def _no_disk_cache(monkeypatch):
    monkeypatch.setenv("TRAMBOGIE_CACHE_DIR", "")


@lru_cache(maxsize=None)
def tram_wheels(spec: TableSpec = SMALL) -> tuple[WheelOnRail, WheelOnRail]:
    common = dict(nominal_radius=0.34, gauge=1.435, back_to_back=1.390, table=spec)
    wheel, rail = tram_wheel(), grooved_rail()
    return (WheelOnRail(wheel, rail, "left", **common),
            WheelOnRail(tram_wheel(), grooved_rail(), "right", **common))  # equal copies


def test_table_equals_direct_at_every_node():
    left, right = tram_wheels()
    tab = left.table
    assert right.table is tab  # mirror images share one table
    out = np.empty((K_SLOTS, NQ))
    for i in range(tab.u.count):
        for j in range(tab.roll.count):
            for k in range(tab.yaw.count):
                u, phi, psi = tab.node(i, j, k)
                assert tab.lookup(u, phi, psi, out)
                direct = slot_contacts(left.pair, u, left.nominal_radius, phi, psi)
                np.testing.assert_array_equal(out, direct)


def test_evaluate_equals_direct_at_nodes_in_the_track_frame():
    left, right = tram_wheels()
    tab = left.table
    for wheel in (left, right):
        for i, j, k in [(0, 0, 0), (5, 1, 1), (9, 2, 2), (14, 0, 2)]:
            u, phi, psi = tab.node(i, j, k)
            y_c = wheel.y_rail + wheel.sign * u
            args = (y_c, wheel.nominal_radius - 3e-4, wheel.sign * phi, wheel.sign * psi)
            # y_c -> u round trip moves the point off the node by ~1e-16 m: the lookup then
            # interpolates over ~1e-13 of a cell, changing values by < 1e-12
            np.testing.assert_allclose(wheel.evaluate(*args).data,
                                       wheel.evaluate_direct(*args).data, rtol=1e-10,
                                       atol=1e-12)


def test_interpolation_error_between_nodes_is_second_order():
    """Midway between nodes the error of linear interpolation is -h²g''/8 + O(h⁴)."""
    left, _ = tram_wheels()
    tab = left.table
    out = np.empty((K_SLOTS, NQ))
    h = tab.u.step
    for i in range(tab.u.count - 1):
        u0, phi, psi = tab.node(i, 1, 1)
        g = [slot_contacts(left.pair, u0 + t * h, left.nominal_radius, phi, psi)[0, Q_GAP]
             for t in (0.0, 0.5, 1.0)]
        assert tab.lookup(u0 + 0.5 * h, phi, psi, out)
        linear = 0.5 * (g[0] + g[2])
        assert out[0, Q_GAP] == pytest.approx(linear, abs=1e-15)  # it is multilinear
        second = 4.0 * (g[0] - 2.0 * g[1] + g[2]) / h**2  # central estimate of g''
        assert abs(linear - g[1]) <= abs(second) * h**2 / 8.0 * 1.05 + 1e-12


def test_no_interpolation_across_a_jump_of_the_contact_point():
    """S1002/UIC60 tread slot jumps between two tread points near zero shift."""
    wheel = read_profile(DATA / "MBench_S1002_v3.prw", flange_back=-0.070)
    rail = read_profile(DATA / "MBench_UIC60_v3.prr")
    left = WheelOnRail(wheel, rail, "left", 0.46, 1.435, back_to_back=1.360,
                       table=TableSpec(u_range=(-0.004, 0.004), u_step=5e-4,
                                       roll_range=(0.0, 0.0), yaw_range=(0.0, 0.0)))
    tab = left.table
    nodes = tab.values[:, 0, 0, 0, Q_YWHEEL]
    jumps = np.nonzero(np.abs(np.diff(nodes)) > tab.jump_tol)[0]
    assert jumps.size >= 1  # the table does span a jump
    out = np.empty((K_SLOTS, NQ))
    for i in jumps:
        for t in np.linspace(0.05, 0.95, 19):
            u = tab.u_nominal + tab.u.start + (i + t) * tab.u.step
            assert tab.lookup(u, 0.0, 0.0, out)
            expect = nodes[i] if t <= 0.5 else nodes[i + 1]
            assert out[0, Q_YWHEEL] == expect  # a real contact point, never a blend
            # the gap itself is still interpolated (continuous)
            g0, g1 = tab.values[i, 0, 0, 0, Q_GAP], tab.values[i + 1, 0, 0, 0, Q_GAP]
            assert out[0, Q_GAP] == pytest.approx(g0 + t * (g1 - g0), abs=1e-15)


def test_penetration_continuous_through_flange_contact_onset():
    """Wheel held 50 µm into the tread while it moves towards the flange contact and the
    flange overlap grows to a few tenths of a mm (the range a Newton iteration visits)."""
    left, _ = tram_wheels()
    y0, z0 = left.nominal_centre
    roll, yaw = 0.001, 0.01
    ys = y0 + np.linspace(0.0055, 0.0063, 801)
    pen = []
    for y in ys:
        tread_gap = left.evaluate(y, z0, roll, yaw).gap[0]
        pen.append(left.evaluate(y, z0 - tread_gap - 5e-5, roll, yaw).penetration)
    pen = np.array(pen)
    assert pen[0, 1] == 0.0 and 5e-5 < pen[-1, 1] < 1e-3  # the flange comes into contact
    dy = ys[1] - ys[0]
    # penetration = -gap cos δ and |d gap/dy| <= tan δ (+ the tread's own slope, tiny),
    # so |d pen/dy| <= sin δ < 1: no jump larger than one step's worth
    assert np.max(np.abs(np.diff(pen, axis=0))) <= dy * 1.0 + 1e-9


def test_outside_the_table_falls_back_to_direct():
    left, _ = tram_wheels()
    y0, z0 = left.nominal_centre
    args = (y0 + 0.015, z0, 0.0, 0.0)  # beyond the +10 mm of SMALL
    np.testing.assert_array_equal(left.evaluate(*args).data, left.evaluate_direct(*args).data)


def test_grid_validation():
    with pytest.raises(ParameterError, match="lateral"):
        Grid.span(0.01, -0.01, 1e-3, "lateral")
    g = Grid.span(-0.01, 0.01, 3e-3, "yaw")
    assert g.count == 8 and g.values()[-1] == pytest.approx(0.01)


def test_conicity_closed_forms_for_a_cubic_delta_r():
    """Δr = 2λy + c y³: harmonic λ_e = λ + (3/8) c ŷ² (first Fourier coefficient of
    sin³ is 3/4); regression over uniform points -> λ + (c/2) Σy⁴/Σy²."""
    lam, c, amp = 0.15, 400.0, 0.004
    y = np.linspace(-0.006, 0.006, 1201)
    dr = 2 * lam * y + c * y**3
    assert equivalent_conicity(y, dr, amp, "harmonic") == pytest.approx(
        lam + 0.375 * c * amp**2, rel=1e-6)
    sel = np.abs(y) <= amp + 1e-12
    expect = lam + 0.5 * c * np.sum(y[sel] ** 4) / np.sum(y[sel] ** 2)
    assert equivalent_conicity(y, dr, amp, "regression") == pytest.approx(expect, rel=1e-9)
    with pytest.raises(ParameterError, match="amplitude"):
        equivalent_conicity(y, dr, 0.01)


def test_s1002_uic60_equivalent_conicity_at_3mm():
    wheel = read_profile(DATA / "MBench_S1002_v3.prw", flange_back=-0.070)
    rail = read_profile(DATA / "MBench_UIC60_v3.prr")
    ws = Wheelset(wheel, rail, 0.46, 1.435, back_to_back=1.360)
    shifts = np.linspace(-0.004, 0.004, 33)
    dr = np.array([ws.contacts(s)["rolling_radius_difference"] for s in shifts])
    lam = equivalent_conicity(shifts, dr, 0.003, "harmonic")
    lam_reg = equivalent_conicity(shifts, dr, 0.003, "regression")
    # Typical S1002 on UIC60 1:40 at 1435/1360 mm: 0.1-0.3 (EN 15302 reference cases and
    # Polach's published ranges); the two linearisations differ for a nonlinear Δr.
    assert 0.1 < lam < 0.3 and 0.1 < lam_reg < 0.3
    assert math.isclose(lam, lam_reg, rel_tol=0.3)


def test_yaw_interpolation_accuracy_where_the_flange_touches():
    """Along the curve where flange and tread gaps are equal (flange just touching), the
    Catmull-Rom yaw interpolation at 5 mrad keeps the flange gap within 3 µm and the
    contact's lead x within 0.2 mm of the direct search (linear interpolation: ~10 µm;
    the gap is nearly quadratic in yaw, d²g/dψ² ~ r tan²δ ~ 2.5 m)."""
    from scipy.optimize import brentq

    wheel = tram_wheels()[0]
    pair, un = wheel.pair, wheel.u_nominal
    tab = ContactTable.build(pair, un, Grid.span(0.0045, 0.0070, 2.5e-4, "u"), Grid(0.0, 1.0, 1),
                             Grid.span(-0.06, 0.06, 0.005, "yaw"))
    out = np.empty((K_SLOTS, NQ))

    def flange_minus_tread(d: float, psi: float) -> float:
        s = slot_contacts(pair, un + d, wheel.nominal_radius, 0.0, psi)
        return s[1, Q_GAP] - s[0, Q_GAP]

    for psi in np.linspace(-0.0475, 0.0475, 9):
        du = brentq(flange_minus_tread, 0.0, 0.012, args=(psi,), xtol=1e-9)
        direct = slot_contacts(pair, un + du, wheel.nominal_radius, 0.0, psi)
        assert tab.lookup(un + du, 0.0, psi, out)
        assert out[1, Q_GAP] == pytest.approx(direct[1, Q_GAP], abs=3e-6)
        assert out[1, 1] == pytest.approx(direct[1, 1], abs=2e-4)


def _run_cli(capsys, *argv):
    from trambogie.cli import main

    code = main(["contact", "table", *argv])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


TRAM_ARGS = ("--wheel", "builtin:tram-wheel", "--rail", "builtin:grooved-rail", "--gauge", "1.435",
             "--back-to-back", "1.39", "--nominal-radius", "0.34")


def test_cli_table_json_layout_and_symmetry(capsys, tmp_path):
    import json

    out_csv = tmp_path / "t.csv"
    code, out, err = _run_cli(capsys, *TRAM_ARGS, "--shift-from", "-0.008", "--shift-to",
                              "0.008", "--shift-step", "0.004", "--out", str(out_csv), "--json")
    assert code == 0, err
    res = json.loads(out)
    shifts = res["shifts"]
    assert [s["shift"] for s in shifts] == pytest.approx([-0.008, -0.004, 0.0, 0.004, 0.008])
    for s in shifts:
        assert {c["side"] for c in s["contacts"]} == {"left", "right"}
        for c in s["contacts"]:
            assert {"side", "y_rail", "z_rail", "y_wheel", "z_wheel", "contact_angle",
                    "rolling_radius"} <= set(c)
    dr = [s["rolling_radius_difference"] for s in shifts]
    assert dr == pytest.approx([-d for d in dr[::-1]], abs=1e-12)
    assert dr[-1] > 0.01  # left flange contact at +8 mm: much larger left radius
    assert 0.005 < res["flange_contact_onset"] < 0.007
    assert out_csv.read_text().startswith("shift,z,roll,yaw,rolling_radius_difference,side")


def test_cli_table_errors_are_one_line(capsys, tmp_path):
    code, _, err = _run_cli(capsys, *TRAM_ARGS, "--shift-from", "0", "--shift-to", "0.01",
                            "--shift-step", "0")
    assert code == 2 and "--shift-step" in err and "Traceback" not in err
    bad = tmp_path / "bad.prr"
    bad.write_text("point.begin\n 1 2\n 2 x\n 3 4\n 4 5\npoint.end\n")
    code, _, err = _run_cli(capsys, "--wheel", "builtin:tram-wheel", "--rail", str(bad),
                            "--gauge", "1.435", "--back-to-back", "1.39", "--nominal-radius",
                            "0.34", "--shift-from", "0", "--shift-to", "0", "--shift-step", "1")
    assert code == 2 and "line 3" in err


def test_wheelset_centres_follow_the_yaw():
    """Each wheel centre lies d from the wheelset centre along the yawed, rolled axle
    a = (-sin psi cos phi, cos psi cos phi, sin phi): y = shift +- d cos(phi) cos(psi)
    (issue 10: the yaw was ignored, moving a yawed wheel outwards by d (1 - cos psi))."""
    from trambogie.contact.profiles import grooved_rail, tram_wheel
    from trambogie.contact.wheel import Wheelset
    ws = Wheelset(tram_wheel(), grooved_rail(), 0.34, 1.435, back_to_back=1.39)
    d = ws.offset
    shift, z, roll, yaw = 0.002, 0.34, 0.003, 0.04
    (yl, zl), (yr, zr) = ws.centres(shift, z, roll, yaw)
    for y, zz, sign in ((yl, zl, 1.0), (yr, zr, -1.0)):
        x = -sign * d * math.sin(yaw) * math.cos(roll)
        assert math.hypot(math.hypot(x, y - shift), zz - z) == pytest.approx(d, rel=1e-14)
        assert (y - shift) * sign == pytest.approx(d * math.cos(roll) * math.cos(yaw), rel=1e-14)
    assert ws.centres(shift, z, roll) == ws.centres(shift, z, roll, 0.0)


def test_flange_back_default_warns_about_a_commented_back_face(capsys):
    """The shipped S1002 has its back face (-70 mm) commented out: without --flange-back the
    first point (-69.61 mm) is used, with a warning naming the commented point."""
    from trambogie.cli import main
    args = ["contact", "table", "--wheel", "MBench_S1002_v3.prw", "--rail", "MBench_UIC60_v3.prr",
            "--gauge", "1.435", "--back-to-back", "1.360", "--nominal-radius", "0.46",
            "--shift-from", "0", "--shift-to", "0", "--shift-step", "0.001", "--json"]
    assert main(args) == 0
    out = capsys.readouterr()
    assert "--flange-back -0.07" in out.err and "-70.000 mm" in out.err
    res = json.loads(out.out)
    assert res["flange_back"] == pytest.approx(-0.0696126, abs=1e-6)
    assert res["flange_back_source"] == "first profile point" and res["warnings"]
    assert main(args + ["--flange-back", "-0.070"]) == 0
    out = capsys.readouterr()
    assert "warning" not in out.err
    res = json.loads(out.out)
    assert res["flange_back"] == -0.070 and not res["warnings"]
    # the wheel sits 0.39 mm further out: the offset is back_to_back/2 - flange_back
    assert res["wheel_offset"] == pytest.approx(0.680 + 0.070, abs=1e-12)
