"""The bogie's wheel-rail contact: the contact library's path (tables per curvature, one
gauge point, one cache), its resolution and the force assembly.

The bogie's tables (trambogie.bogie.contact_force.TABLE_*) must resolve the tread gap far
below the Hertz approach (~90 um at 35 kN), since interpolation kinks act as a rough running
surface: a 6 mrad roll step (2.9 um error) excited a spurious 110 Hz chatter.  In the curve
they are those of the track's curvature: a straight-rail table misplaces a flange contact
40 mm ahead of the axle on R = 25 m by about 0.09 mm, as much as the Hertz approach.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from trambogie.bogie import contact_force as cf
from trambogie.bogie.params import ContactSettings, load_bogie
from trambogie.contact.geometry import Q_GAP, slot_contacts
from trambogie.contact.hertz import hertz_constants
from trambogie.contact.wheel import C_A, C_B, C_GAP, C_PEN, C_PX, C_PZ, C_NX, C_NZ
from trambogie.track import Track

R_CURVE = 25.0
# Penetration tolerance of the bogie's tables against the direct contact search: the
# interpolation over the bogie grid (0.2 mm, 1 mrad, 5 mrad, cubic in yaw) of a yawed
# flange's gap (the library's TableSpec: 1.6 um where the flange just touches) plus that of
# cos(delta) times the overlap (the penetration is -gap cos delta): measured 2.3 um at
# 40-100 um and 2.8 um at 80-150 um of vertical overlap, two-point contact, yaw to -0.05 rad.
PEN_TOL = 3.0e-6


@pytest.fixture(scope="module")
def curve():
    return Track(straight_length=5.0, radius=R_CURVE, curve_length=20.0)


@pytest.fixture(scope="module")
def bogie():
    return load_bogie()


def test_table_resolves_the_tread_gap(curve, bogie):
    contact = cf.WheelContact("bogie1.axle1.left", "left", curve, bogie, ContactSettings())
    table = contact.wheel.tables[0.0]
    rng = np.random.default_rng(3)
    out = np.empty_like(table.values[0, 0, 0])
    worst = 0.0
    for _ in range(100):
        u, roll, yaw = rng.uniform(-0.006, 0.006), rng.uniform(-0.005, 0.005), rng.uniform(-0.05, 0.05)
        assert table.lookup(u, roll, yaw, out)
        direct = slot_contacts(table.pair, u, 0.34, roll, yaw)
        worst = max(worst, abs(out[0, Q_GAP] - direct[0, Q_GAP]))
    # 0.5 um = 0.6 % of the static approach; h² interpolation error at 1 mrad is ~0.08 um,
    # the yaw and u cells add less (measured maximum below 0.3 um)
    assert worst < 0.5e-6


def _pose_in_curve(track, s, y_c, z_c, roll, yaw):
    """Global rim centre and axle direction of a wheel at (y_c, z_c, roll, yaw) in the track
    frame at arc length s (trambogie.contact's pose convention)."""
    origin, rot = track.frame(s)
    axle = rot @ np.array([-math.sin(yaw) * math.cos(roll), math.cos(yaw) * math.cos(roll),
                           math.sin(roll)])
    return origin + rot @ np.array([0.0, y_c, z_c]), axle, origin, rot


@pytest.mark.parametrize("side", ["right", "left"])
def test_bogie_contact_equals_the_direct_3d_contact_in_the_curve(curve, bogie, side):
    """At R = 25 m, outer wheel on its flange (right, yawed as in curving) and inner wheel on
    its tread, the bogie's contact points, normals and Hertz normal forces equal those of
    WheelOnRail.evaluate_direct with the rail's curvature (the contact search with the
    bent rail, checked against a 3-D brute force in tests/test_contact_geometry.py)."""
    contact = cf.WheelContact(f"bogie1.axle1.{side}", side, curve, bogie, ContactSettings())
    wheel = contact.wheel
    kappa = curve.curvature(15.0)
    y0, _ = wheel.nominal_centre
    rng = np.random.default_rng(7 if side == "right" else 8)
    flange_seen = tread_seen = 0
    max_dpen = max_dpos = max_dx = max_dn = max_dN = 0.0
    lead = []
    for _ in range(25):
        s = rng.uniform(10.0, 20.0)
        # outer wheel against its flange in two-point contact (the shift where the flange
        # and the tread touch together, +-20 um), yawed by the angle of attack of curving
        # (-0.04 rad: the flange contact leads the axle by 30-50 mm); inner wheel centred
        yaw = rng.uniform(-0.05, -0.03)
        roll = rng.uniform(-0.003, 0.003)
        if side == "right":
            def two_point(shift, roll=roll, yaw=yaw):
                g = wheel.evaluate_direct(y0 - shift, wheel.nominal_radius, roll, yaw, kappa).gap
                return g[1] - g[0]
            shift = -brentq(two_point, 0.003, 0.009, xtol=1e-9) + rng.uniform(-20e-6, 20e-6)
        else:
            shift = rng.uniform(-0.002, 0.002)
        y_c = y0 + shift
        # sink the wheel 80-150 um below touching (as loaded; the outer wheel on both its
        # tread and its flange: the flange's penetration is the sink times cos 70 deg)
        touch = wheel.evaluate_direct(y_c, wheel.nominal_radius, roll, yaw, kappa).gap
        top = max(touch[0], touch[1]) if side == "right" else touch[0]
        z_c = wheel.nominal_radius - top - rng.uniform(80e-6, 150e-6)
        p, axle, origin, rot = _pose_in_curve(curve, s, y_c, z_c, roll, yaw)
        contact.evaluate(p, axle, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
        detail = contact.detail
        direct = wheel.evaluate_direct(y_c, z_c, roll, yaw, kappa).data
        straight = wheel.evaluate_direct(y_c, z_c, roll, yaw, 0.0).data
        for k in range(3):
            if not direct[k, C_PEN] > 0:
                continue
            pen = direct[k, C_PEN]
            assert detail[k, cf.D_ACTIVE] == 1.0
            if k == 1:
                flange_seen += 1
                lead.append(direct[k, C_PX])
                # the test resolves what the curvature does: a straight rail's flange gap
                # differs by tens of um
                assert abs(straight[k, C_GAP] - direct[k, C_GAP]) > 20e-6
            else:
                tread_seen += 1
            P = origin + rot @ direct[k, C_PX:C_PZ + 1]
            n = rot @ direct[k, C_NX:C_NZ + 1]
            hc = hertz_constants(direct[k, C_A], direct[k, C_B], contact.G,
                                 ContactSettings().poisson_ratio)
            N = hc.stiffness * pen**1.5
            # along the track (x) the yawed flange's contact point moves by r tan(delta) per
            # radian of yaw (~0.9 m/rad): compare it separately
            d_pos = rot.T @ (detail[k, cf.D_PX:cf.D_PZ + 1] - P)
            max_dx = max(max_dx, abs(float(d_pos[0])))
            max_dpos = max(max_dpos, float(np.hypot(d_pos[1], d_pos[2])))
            max_dn = max(max_dn, float(np.linalg.norm(detail[k, cf.D_NX:cf.D_NZ + 1] - n)))
            N_bogie = detail[k, cf.D_N]
            pen_bogie = (N_bogie / hc.stiffness) ** (2.0 / 3.0)
            max_dpen = max(max_dpen, abs(pen_bogie - pen))
            # the normal force follows from the penetration: 1.5 dpen/pen relative
            max_dN = max(max_dN, abs(N_bogie - N) / N / (1.5 * PEN_TOL / pen + 1e-3))
    assert tread_seen >= 10
    if side == "right":
        assert flange_seen >= 10
        assert 0.02 < abs(np.mean(lead)) < 0.06
    # Tolerances: the penetration within PEN_TOL, the normal force within what that means
    # (1.5 PEN_TOL/pen, plus 1e-3 for the Hertz table; max_dN is the ratio to that bound);
    # the contact point within 0.1 mm across the rail and 2.5 mm along it (half a yaw
    # cell's movement of the flange's lead r tan(delta) psi, ~0.9 m/rad), the normal
    # within 5 mrad.
    summary = (f"penetration {max_dpen * 1e6:.2f} um, position {max_dpos * 1e3:.3f} mm across "
               f"and {max_dx * 1e3:.3f} mm along, normal {max_dn * 1e3:.2f} mrad, normal "
               f"force {max_dN:.2f} of its bound")
    assert max_dpen < PEN_TOL, summary
    assert max_dpos < 0.1e-3, summary
    assert max_dx < 2.5e-3, summary
    assert max_dn < 5e-3, summary
    assert max_dN < 1.0, summary
    print(side, summary)


def test_force_on_a_wheel_at_rest_is_the_hertz_load_along_the_normal(curve, bogie):
    contact = cf.WheelContact("bogie1.axle1.left", "left", curve, bogie, ContactSettings())
    wheel = contact.wheel
    y_c, r0 = wheel.nominal_centre
    # centred left wheel 50 um into the rail on the straight: only the tread is in contact
    gap = wheel.evaluate(y_c, r0, 0.0, 0.0).gap[0]
    centre = (2.0, y_c, r0 - gap - 50e-6)
    f = contact.evaluate(centre, (0.0, 1.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    smp = contact.sample(centre, (0.0, 1.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    assert smp.active.tolist() == [True, False, False]
    n = smp.normal[0]
    N = smp.normal_force[0]
    rows = wheel.evaluate(centre[1], centre[2], 0.0, 0.0)
    approach = rows.penetration[0]
    assert approach == pytest.approx(50e-6 * math.cos(rows.contact_angle[0]), rel=1e-9)
    a_unit, b_unit, stiff = contact.hertz.constants(rows.A[0], rows.B[0])
    assert N == pytest.approx(stiff * approach**1.5, rel=1e-9)  # Hertz N = K_H δ^(3/2)
    # at rest no creepage, so the force is N along the rail -> wheel normal
    assert np.allclose(f[:3], N * n, rtol=0, atol=1e-9 * N)
    # the normal of the left rail's 1:40-ish tread tilts towards the track centre (-y)
    assert n[1] < 0 < n[2]
    # its moment about the rim centre is r x F with r the contact point offset
    r = smp.position[0] - np.array(centre)
    assert np.allclose(f[3:], np.cross(r, N * n), atol=1e-9 * N)
    # the Hertz semi-axes of the patch: a = a_unit N^(1/3)
    assert contact.detail[0, cf.D_SEMI_A] == pytest.approx(a_unit * N ** (1 / 3), rel=1e-12)
    assert contact.detail[0, cf.D_SEMI_B] == pytest.approx(b_unit * N ** (1 / 3), rel=1e-12)


def test_one_gauge_point_and_one_table_cache(curve, bogie):
    """The bogie places its rails with the contact library's gauge point and shares its
    tables (and their disk cache): left and right wheels use one straight-track table."""
    from trambogie.contact.wheel import GAUGE_HEIGHT, gauge_point
    left = cf.WheelContact("bogie1.axle1.left", "left", curve, bogie, ContactSettings())
    right = cf.WheelContact("bogie1.axle1.right", "right", curve, bogie, ContactSettings())
    wheel, rail = cf.default_profiles()
    assert left.rail_origin == pytest.approx(0.5 * curve.gauge - gauge_point(rail, GAUGE_HEIGHT),
                                             abs=0)
    assert left.wheel.tables[0.0] is right.wheel.tables[0.0]
    assert left.wheel.tables[1 / R_CURVE] is not right.wheel.tables[1 / R_CURVE]
    assert not hasattr(cf, "_contact_table") and not hasattr(cf, "gauge_point")
