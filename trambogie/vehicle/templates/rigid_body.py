"""Rigid body (kinds "carbody" and "frame"): mass, principal inertias about the centre of
gravity in the vehicle's axes (x along the track, y left, z up) and the height of the
centre of gravity above the rail top.  Tait-Bryan node (:mod:`trambogie.bogie.bodies`).

One template for both kinds (a deviation from one-KIND-per-module of the contract: the
car body and the bogie frame are the same rigid body, and a copy would be a duplicate).
"""

from __future__ import annotations

from dataclasses import dataclass

from trambogie.params import ParameterError, param

KIND = ("carbody", "frame")
TYPE = "rigid"


@dataclass(frozen=True, kw_only=True)
class Params:
    mass: float = param("body", "kg", "mass", "positive")
    inertia: tuple[float, ...] = param(
        "body", "kg m^2", "principal inertias [Ixx roll, Iyy pitch, Izz yaw] about the centre "
        "of gravity")
    cg_height: float = param("body", "m", "centre of gravity above the rail top", "positive")

    def validate(self, source: str) -> None:
        if len(self.inertia) != 3 or min(self.inertia) <= 0:
            raise ParameterError(f"{source}: parameter 'inertia' must be 3 positive values "
                                 "[Ixx, Iyy, Izz] kg m^2")


def build(mbs, p: Params, position, velocity) -> int:
    """The body at ``position`` (global, its centre of gravity) moving at ``velocity``."""
    from trambogie.bogie.bodies import RXYZ, rigid_body
    return rigid_body(mbs, p.mass, tuple(p.inertia), position, velocity, node_type=RXYZ)
