"""Portal (cranked) axlebridge of a low-floor bogie (kind "axlebridge"): a crossbeam
``drop`` below the hub centres between two vertical legs, each ``leg_inset`` inboard of its
wheel's hub centre with a stub axle of that length on its top; every part with its own
section (:mod:`trambogie.bogie.axlebridge`: the legs, not the primary springs, set the
wheel's lateral compliance c_A; issue 10)."""

from __future__ import annotations

from dataclasses import dataclass

from trambogie.params import param
from trambogie.vehicle.templates import straight

KIND = "axlebridge"
TYPE = "portal"
axle_view = straight.axle_view
build = straight.build


@dataclass(frozen=True, kw_only=True)
class Params(straight.Params):
    drop: float = param(
        "axlebridge", "m", "crossbeam axis below the hub centres: the length of the legs",
        "positive")
    leg_inset: float = param(
        "axlebridge", "m", "lateral distance of each leg's axis inboard of its wheel's hub "
        "centre: the stub axle's length (0: the leg stands in the wheel plane)",
        "nonnegative", default=0.0)
    leg_bending_stiffness: tuple[float, ...] = param(
        "axlebridge", "N m^2", "EI of each leg and stub axle [about the longitudinal axis x, "
        "about its other principal axis]; empty: the crossbeam's", default=())
    leg_mass_per_length: float = param(
        "axlebridge", "kg/m", "mass per length of the legs and stub axles (0: the crossbeam's)",
        "nonnegative", default=0.0)
