"""The portal (cranked) axlebridge's statics against the closed form of its frame.

A lateral force F at a hub centre of the floating-frame axle, the crossbeam held at mid-span:
the stub carries F axially, the leg (length d) bends as a cantilever with shear, its moment
F d at the corner turns the half crossbeam (length c/2) in the vertical plane, which swings
the leg sideways, and the half crossbeam carries F axially:

    u / F = d³/(3 EI_leg) + d/(k G A_leg) + d² (c/2)/EI_cross + (c/2)/EA_cross + e/EA_leg

(unit-load method for a frame, e.g. Przemieniecki 1968, ch. 5).  The Timoshenko element is
exact for end loads, so the assembled stiffness must give this to rounding (1e-9), with the
legs' and crossbeam's own sections.  The mass of the portal is the sum of its parts.
"""

import numpy as np
import pytest

from trambogie.bogie.axle_kernel import assemble_chain_stiffness
from trambogie.bogie.axlebridge import _element_axes, _Geometry, section_of
from trambogie.bogie.params import load_bogie

PORTAL = ["axle_drop=0.12", "leg_inset=0.08", "leg_bending_stiffness=[1.5e6, 3e6]",
          "leg_mass_per_length=90", "crossbeam_bending_stiffness=[8e6, 2e7]",
          "crossbeam_mass_per_length=180"]


def test_portal_hub_lateral_compliance_matches_the_frame_closed_form():
    p = load_bogie(overrides=PORTAL)
    g = _Geometry(p, (0.0, 0.0, p.wheel_radius), "attachments", "floating_frame")
    points, sections, mid = g.chain()
    axes = [_element_axes(b - a) for a, b in zip(points[:-1], points[1:], strict=True)]
    K = assemble_chain_stiffness(points, axes, sections)
    free = [k for k in range(K.shape[0]) if k // 6 != mid]
    f = np.zeros(K.shape[0])
    f[1] = 1.0  # unit lateral force at the right hub (node 0, global y)
    u = np.zeros(K.shape[0])
    u[free] = np.linalg.solve(K[np.ix_(free, free)], f[free])
    leg, cross = section_of(p, "leg"), section_of(p, "crossbeam")
    d, e, half = p.axle_drop, p.leg_inset, 0.5 * p.crossbeam_length
    expected = (d**3 / (3 * leg.EI) + d / leg.GA_shear + d**2 * half / cross.EI
                + half / cross.EA + e / leg.EA)
    assert u[1] == pytest.approx(expected, rel=1e-9)


def test_geometrically_exact_legs_converge_to_the_closed_form():
    # The reference preset's elements have constant strain (one-point integrated, the
    # linearisation of Exudyn's SE(3) element: constant_strain_element, the same stiffness the
    # axle damping uses, tests/test_bogie_axle_damping.py).  Along a leg the moment F z is
    # linear, so the mesh matters: with LEG_ELEMENTS (4) the hub's lateral compliance must lie
    # within 0.5 % of the closed form (measured -0.31 %), and stiffer, as a constant-strain
    # mesh under a linear moment is.
    from trambogie.bogie.axle_kernel import constant_strain_element
    p = load_bogie(overrides=PORTAL)
    u = {}
    for model, mesh, element in (("floating_frame", "attachments", None),
                                 ("geometrically_exact", "uniform", constant_strain_element)):
        g = _Geometry(p, (0.0, 0.0, p.wheel_radius), mesh, model)
        points, sections, mid = g.chain()
        axes = [_element_axes(b - a) for a, b in zip(points[:-1], points[1:], strict=True)]
        K = (assemble_chain_stiffness(points, axes, sections, element) if element
             else assemble_chain_stiffness(points, axes, sections))
        free = [k for k in range(K.shape[0]) if k // 6 != mid]
        f = np.zeros(K.shape[0])
        f[1] = 1.0
        x = np.linalg.solve(K[np.ix_(free, free)], f[free])
        u[model] = x[free.index(1)]
    assert u["geometrically_exact"] == pytest.approx(u["floating_frame"], rel=5e-3)
    assert u["geometrically_exact"] < u["floating_frame"]


def test_portal_mass_is_the_sum_of_its_parts():
    p = load_bogie(overrides=PORTAL)
    legs = 2 * (p.axle_drop + p.leg_inset) * 90.0
    assert p.axle_mass == pytest.approx(180.0 * (p.wheel_spacing - 2 * p.leg_inset) + legs,
                                        rel=1e-12)
