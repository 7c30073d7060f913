"""Resilient wheel (kind "wheel"): rigid hub on the axle's bearing, rigid rim (tyre) on the
hub through the rubber layer (:mod:`trambogie.bogie.wheel`).

The layer is axisymmetric: one radial stiffness (both radial directions), one tilt
stiffness (rotation about any radial axis: camber about x and tilt about z are the same
by symmetry), the axial and the torsional (about the spin axis) stiffness, each with its
viscous damping.  Closed forms (rim on a fixed hub, small motion): axial mode
f = sqrt(layer_axial / rim_mass) / 2π, camber mode f = sqrt(layer_tilt / rim_inertia[0]) / 2π;
lateral stiffness at the contact point 1 / (1/layer_axial + r0²/layer_tilt).
"""

from __future__ import annotations

from dataclasses import dataclass

from trambogie.params import param
from trambogie.vehicle.templates.rigid_wheel import check_inertia_pair

KIND = "wheel"
TYPE = "resilient"


@dataclass(frozen=True, kw_only=True)
class Params:
    radius: float = param("wheel", "m", "nominal rolling radius", "positive")
    hub_mass: float = param("wheel", "kg", "hub (with bearing) mass", "positive")
    hub_inertia: tuple[float, ...] = param(
        "wheel", "kg m^2", "hub inertias [about a radial axis, about the spin axis]")
    rim_mass: float = param("wheel", "kg", "rim (tyre) mass", "positive")
    rim_inertia: tuple[float, ...] = param(
        "wheel", "kg m^2", "rim inertias [about a radial axis, about the spin axis]")
    layer_radial: float = param("wheel", "N/m", "resilient layer radial stiffness", "positive")
    layer_axial: float = param("wheel", "N/m", "resilient layer axial stiffness", "positive")
    layer_tilt: float = param(
        "wheel", "N m/rad", "resilient layer tilt stiffness about a radial axis (camber)",
        "nonnegative")
    layer_torsion: float = param(
        "wheel", "N m/rad", "resilient layer torsional stiffness about the spin axis",
        "nonnegative")
    layer_radial_damping: float = param("wheel", "N s/m", "layer radial damping", "nonnegative")
    layer_axial_damping: float = param("wheel", "N s/m", "layer axial damping", "nonnegative")
    layer_tilt_damping: float = param("wheel", "N m s/rad", "layer tilt damping", "nonnegative")
    layer_torsion_damping: float = param("wheel", "N m s/rad", "layer torsional damping",
                                         "nonnegative")

    def validate(self, source: str) -> None:
        for name in ("hub_inertia", "rim_inertia"):
            check_inertia_pair(self, name, source)

    # the names of trambogie.bogie.wheel (layer order [radial x, radial z, axial, camber,
    # tilt, torsion] in the wheel frame)
    @property
    def wheel_radius(self) -> float:
        return self.radius

    @property
    def resilient_stiffness(self) -> tuple[float, ...]:
        return (self.layer_radial, self.layer_radial, self.layer_axial, self.layer_tilt,
                self.layer_tilt, self.layer_torsion)

    @property
    def resilient_damping(self) -> tuple[float, ...]:
        return (self.layer_radial_damping, self.layer_radial_damping, self.layer_axial_damping,
                self.layer_tilt_damping, self.layer_tilt_damping, self.layer_torsion_damping)

    @property
    def mass(self) -> float:
        """Hub + rim [kg]."""
        return self.hub_mass + self.rim_mass

    @property
    def spin_inertia(self) -> float:
        """Hub + rim about the spin axis [kg m^2]."""
        return self.hub_inertia[1] + self.rim_inertia[1]


def build(mbs, p: Params, name: str, end_node: int, centre, speed: float, end_rotation):
    """Hub on the bearing of the axle's end node ``end_node``, rim on the hub
    (:func:`trambogie.bogie.wheel.build_wheel`); returns its :class:`~trambogie.bogie.wheel.Wheel`."""
    from trambogie.bogie.wheel import build_wheel
    return build_wheel(mbs, p, name, end_node, centre, speed, end_rotation=end_rotation)
