"""Solid wheelset (kind "wheelset"): two wheels fixed on one axle shaft, their spins tied
by the shaft's torsion (the other case the paper names beside independently rotating
wheels; Zehetbauer, Edelmann & Plöchl, VSD 2023, for y_A).

The non-rotating carrier of the independent wheelset stays (block ``axlebridge``: it
stands for the axle boxes and the axle's bending, which does not depend on whether the
shaft turns - the gyroscopic terms of the shaft's own spin are left out, the wheels' spin
inertia is in the wheels).  The two wheels' spins are tied by a torsion spring-damper of
the shaft between the wheel seats, k_t = G J / L (not a rigid constraint: the shaft's
torsion is a real mode of a solid wheelset, the one that stick-slip excites in curves,
and a spring keeps it; a rigid tie would also remove it from the linearisation).  Steel
shaft of 0.17 m between wheel seats 1.5 m apart: G π d⁴ / 32 / L = 8.1e10 x 8.2e-5 / 1.5
= 4.4e6 N m/rad, the free wheelset's torsion mode sqrt(2 k_t / I_spin) / 2π about 130 Hz
with 13.5 kg m² per wheel.  On the rail at tram speeds the longitudinal creep damping of
each wheel, f11 r0² / V ~ 3e5 N m s/rad at 4 m/s, is far above the torsion mode's critical
2 sqrt(k_t I_spin / 2) ~ 1e4 N m s/rad: it is overdamped (the linearisation shows no
oscillatory mode that moves with k_t) - it rings only where the creep saturates.
The coupling makes the longitudinal creep forces of the two wheels
act against each other: a lateral shift with the conicity λ gives the rolling-radius
difference 2 λ y, the steering moment, and the kinematic (Klingel) hunting motion.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from trambogie.params import param
from trambogie.vehicle.templates import independent

KIND = "wheelset"
TYPE = "rigid_axle"


@dataclass(frozen=True, kw_only=True)
class Params(independent.Params):
    torsion_stiffness: float = param(
        "wheelset", "N m/rad", "torsional stiffness G J / L of the shaft between the wheel "
        "seats", "positive")
    torsion_damping: float = param(
        "wheelset", "N m s/rad", "torsional damping of the shaft", "nonnegative", default=0.0)


def build(mbs, p: Params, wheels, name: str) -> list[int]:
    """The shaft: a torsion spring-damper between the two wheels' bodies (``wheels``: the
    (left, right) Wheel handles) about their common spin axis.  Both markers are in the
    wheel frame (z = spin axis) and both bodies spin, so the relative rotation is the
    shaft's twist (small), never the spin itself."""
    import exudyn.utilities as eu

    from trambogie.bogie.bodies import WHEEL_FRAME, body_marker
    left, right = wheels
    stiffness = np.diag([0.0, 0.0, 0.0, 0.0, 0.0, p.torsion_stiffness])
    damping = np.diag([0.0, 0.0, 0.0, 0.0, 0.0, p.torsion_damping])
    return [mbs.AddObject(eu.RigidBodySpringDamper(
        name=f"shaft_{name}",
        markerNumbers=[body_marker(mbs, left.hub, rotation=WHEEL_FRAME),
                       body_marker(mbs, right.hub, rotation=WHEEL_FRAME)],
        stiffness=stiffness, damping=damping))]
