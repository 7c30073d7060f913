"""Rigid (monobloc) wheel (kind "wheel"): one body on the axle's bearing, which is also the
body in contact with the rail (no resilient layer).  Wheel handles: hub = rim = the body."""

from __future__ import annotations

from dataclasses import dataclass

from trambogie.params import ParameterError, param

KIND = "wheel"
TYPE = "rigid"


def check_inertia_pair(p, name: str, source: str) -> None:
    """``p.<name>`` is [about a radial axis, about the spin axis], both > 0."""
    vals = getattr(p, name)
    if len(vals) != 2 or min(vals) <= 0:
        raise ParameterError(f"{source}: parameter {name!r} must be 2 positive values "
                             "[radial, spin] kg m^2")


@dataclass(frozen=True, kw_only=True)
class Params:
    radius: float = param("wheel", "m", "nominal rolling radius", "positive")
    mass: float = param("wheel", "kg", "wheel mass (disc, tyre, hub)", "positive")
    inertia: tuple[float, ...] = param(
        "wheel", "kg m^2", "inertias [about a radial axis, about the spin axis]")

    def validate(self, source: str) -> None:
        check_inertia_pair(self, "inertia", source)

    @property
    def wheel_radius(self) -> float:
        return self.radius

    @property
    def spin_inertia(self) -> float:
        return self.inertia[1]


def build(mbs, p: Params, name: str, end_node: int, centre, speed: float, end_rotation):
    """The wheel body on the bearing of ``end_node``; returns its
    :class:`~trambogie.bogie.wheel.Wheel` (hub = rim, no layer)."""
    from trambogie.bogie.wheel import build_rigid_wheel
    return build_rigid_wheel(mbs, p, name, end_node, centre, speed, end_rotation=end_rotation)
