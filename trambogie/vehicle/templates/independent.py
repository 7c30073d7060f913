"""Wheelset with independently rotating wheels (kind "wheelset"): a non-rotating
axlebridge (block ``axlebridge``: straight or portal) on two primary springs (block
``primary``), a wheel (block ``wheel``: resilient or rigid) on a bearing at each end, the
two wheels' spins free of each other (Zehetbauer, Edelmann & Plöchl, VSD 2023: the
independently rotating wheels of the low-floor tram; no kinematic hunting mode)."""

from __future__ import annotations

from dataclasses import dataclass

from trambogie.params import param

KIND = "wheelset"
TYPE = "independent"


@dataclass(frozen=True, kw_only=True)
class Params:
    wheel_spacing: float = param(
        "wheelset", "m", "lateral distance of the two wheels' profile reference planes",
        "positive")


def build(mbs, p: Params, wheels, name: str) -> list[int]:
    """Nothing couples the two wheels (``wheels``: the (left, right) Wheel handles)."""
    return []
