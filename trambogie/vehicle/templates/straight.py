"""Straight axlebridge (kind "axlebridge"): one flexible beam between the two hub centres,
geometrically exact (Simo-Reissner) elements or the floating-frame Timoshenko beam of the
fast preset (:mod:`trambogie.bogie.axlebridge`, which cites the closed forms).

Section: the solid circle of ``diameter`` (mass, EA, GA, GJ, rotary inertia), its EI
replaced by ``bending_stiffness`` when given (the equivalent EI of a cranked axlebridge),
or a given section (``crossbeam_bending_stiffness`` [about x, about the other axis] and
``crossbeam_mass_per_length``).  The vehicle's ``axle_stiffness_scale`` multiplies every EI.
"""

from __future__ import annotations

from dataclasses import dataclass

from trambogie.params import param

KIND = "axlebridge"
TYPE = "straight"


@dataclass(frozen=True, kw_only=True)
class Params:
    elements: int = param("axlebridge", "-", "number of beam elements of the crossbeam")
    youngs_modulus: float = param("axlebridge", "Pa", "Young's modulus", "positive")
    poisson_ratio: float = param("axlebridge", "-", "Poisson's ratio", "poisson")
    density: float = param("axlebridge", "kg/m^3", "density", "positive")
    diameter: float = param(
        "axlebridge", "m", "diameter of the equivalent solid circular section", "positive")
    shear_factor: float = param("axlebridge", "-", "shear correction factor of the section",
                                "fraction")
    bending_stiffness: float = param(
        "axlebridge", "N m^2", "equivalent bending stiffness EI (0: that of the solid circle "
        "of diameter)", "nonnegative", default=0.0)
    crossbeam_bending_stiffness: tuple[float, ...] = param(
        "axlebridge", "N m^2", "EI of the beam [about the longitudinal axis x (wheel camber), "
        "about its other principal axis]; empty: bending_stiffness or the circle", default=())
    crossbeam_mass_per_length: float = param(
        "axlebridge", "kg/m", "mass per length of the beam (0: steel circle of diameter)",
        "nonnegative", default=0.0)
    damping_time: float = param(
        "axlebridge", "s", "stiffness-proportional material and joint damping D = t K "
        "(damping ratio t w / 2 at w)", "nonnegative")

    # portal keys: none on a straight axle
    drop = 0.0
    leg_inset = 0.0
    leg_bending_stiffness = ()
    leg_mass_per_length = 0.0


def axle_view(p: Params, wheel_spacing: float, primary_offset: float, wheel_radius: float,
              stiffness_scale: float):
    """The axle in the names :mod:`trambogie.bogie.axlebridge` reads
    (:class:`trambogie.bogie.params.AxleView`)."""
    from trambogie.bogie.params import AxleView
    return AxleView(
        axle_elements=p.elements, axle_youngs_modulus=p.youngs_modulus,
        axle_poisson_ratio=p.poisson_ratio, axle_density=p.density, axle_diameter=p.diameter,
        axle_shear_factor=p.shear_factor, axle_bending_stiffness=p.bending_stiffness,
        axle_stiffness_scale=stiffness_scale, axle_drop=p.drop,
        axle_damping_time=p.damping_time, leg_inset=p.leg_inset,
        crossbeam_bending_stiffness=tuple(p.crossbeam_bending_stiffness),
        crossbeam_mass_per_length=p.crossbeam_mass_per_length,
        leg_bending_stiffness=tuple(p.leg_bending_stiffness),
        leg_mass_per_length=p.leg_mass_per_length, wheel_spacing=wheel_spacing,
        primary_offset=primary_offset, wheel_radius=wheel_radius)


def build(mbs, view, centre, speed: float, mesh: str, model: str):
    """The axlebridge centred at ``centre`` (global, hub height) from its ``view``."""
    from trambogie.bogie.axlebridge import build_axlebridge
    return build_axlebridge(mbs, view, centre, speed, mesh=mesh, model=model)
