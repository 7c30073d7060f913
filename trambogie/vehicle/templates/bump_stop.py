"""Bump stop: a clearance, then a progressive stiffness, per direction (kind "suspension").

The classic one is the lateral bump stop between a bogie frame and an axlebridge (or a
car body and a bogie): free over the clearance, then a rubber buffer that stiffens as it
is compressed.  Per direction i of [x, y, z, rx, ry, rz] (the upper marker's frame and the
relative coordinates of the linear ``bushing``, contract §2 of issue 12), with the
clearance g_i on both sides and the penetration p = |Δ_i| - g_i::

    f_i = 0                                              |Δ_i| <= g_i
    f_i = sign(Δ_i) max(0, F_i(p) + d_i r(p) ṗ)           |Δ_i| >  g_i

acting as -f on the lower marker.  F_i is either the power law k_i p^(n_i) (keys ``k<i>``
[N/m^n or N m/rad^n] and ``exponent_<i>``, n >= 1; n = 1 a linear buffer) or the table
``table_<i>`` = [[penetration, force], ...] from [0, 0], linear between its points and
continued with its last slope (:mod:`trambogie.vehicle.piecewise`).  The damping acts only
in contact, on the rate of penetration ṗ, and rises linearly over the first
``damping_depth`` (translations) or ``damping_angle`` (rotations) of penetration,
r(p) = min(1, p / depth), so that the force does not jump by d v at first touch (a jump
that Newton's method cannot follow and that is not physical: the buffer's contact area
grows from zero).  The buffer only pushes: max(0, ...) keeps a fast separation from pulling
the bodies together.  Without damping the contact is elastic: a mass rebounds at its
approach speed (tests/test_suspension_templates.py).

Like the nonlinear bushing, the law is compiled into an Exudyn symbolic user function
(C++ expression tree, no Python call per residual).
"""

from __future__ import annotations

from trambogie.params import ParameterError, param
from trambogie.vehicle import piecewise
from trambogie.vehicle import suspension_common as common
from trambogie.vehicle.suspension_common import DIRECTIONS, TABLE, Key

KIND = "suspension"
TYPE = "bump_stop"


KEYS = (
    Key("gap_", float, ("m", "rad"), "clearance on each side, {}", "nonnegative"),
    Key("k", float, ("N/m^n", "N m/rad^n"), "coefficient k of the contact force k p^n, {} "
        "(0 and no table: no stop)", "nonnegative"),
    Key("exponent_", float, ("-", "-"), "exponent n >= 1 of the contact force k p^n, {}",
        "positive", default=1.0),
    Key("table_", TABLE, ("[m, N]", "[rad, N m]"), "contact force table, {}: [[penetration, "
        "force], ...] from [0, 0], linear between points, last slope continued; instead of "
        "k, n", default=()),
    Key("d", float, ("N s/m", "N m s/rad"), "damping in contact, {}", "nonnegative"),
)
EXTRA = (
    ("damping_depth", float, param(
        "suspension", "m", "penetration over which the contact damping rises from 0 to d "
        "(translations)", "positive", default=1e-3)),
    ("damping_angle", float, param(
        "suspension", "rad", "penetration angle over which the contact damping rises from 0 "
        "to d (rotations)", "positive", default=1e-3)),
)


class _Methods(common.TableDirections):
    """Parameters of a bump stop (per direction: gap, k and n or a table, d)."""

    def validate(self, source: str) -> None:
        """One law per direction, exponents >= 1, tables from [0, 0], damping on a stop."""
        where = f"{source}: {TYPE}"
        for axis in DIRECTIONS:
            n = getattr(self, f"exponent_{axis}")
            if n < 1.0:
                raise ParameterError(f"{where}: parameter 'exponent_{axis}' = {n!r} must be "
                                     ">= 1 (a stop that softens as it is compressed)")
            checked = self.table(axis, where, instead={"k": 0.0, "exponent_": 1.0})
            if checked is not None:
                x, f = checked
                if x[0] != 0.0 or f[0] != 0.0:
                    raise ParameterError(f"{where}: parameter 'table_{axis}' must start at "
                                         f"[0, 0] (no force at first touch), got "
                                         f"[{x[0]:g}, {f[0]:g}]")
            elif getattr(self, f"d{axis}") > 0.0 and getattr(self, f"k{axis}") == 0.0:
                raise ParameterError(f"{where}: parameter 'd{axis}' needs a stop in that "
                                     f"direction ('k{axis}' or 'table_{axis}')")
        if not any(self.active(a) for a in DIRECTIONS):
            raise ParameterError(f"{where}: no stop in any direction: give a "
                                 "'k<direction>' (e.g. 'ky') or a 'table_<direction>'")

    def active(self, axis: str) -> bool:
        """Whether direction ``axis`` has a stop."""
        return bool(getattr(self, f"table_{axis}")) or getattr(self, f"k{axis}") > 0.0

    def contact_law(self, axis: str):
        """F_i(p, maximum, power) for p >= 0: the table's ramps or k p^n."""
        checked = self.table(axis, TYPE)
        if checked is not None:
            curve = piecewise.ramps(*checked)
            return lambda p, maximum, power: curve(p, maximum)
        k, n = getattr(self, f"k{axis}"), getattr(self, f"exponent_{axis}")
        if n == 1.0:
            return lambda p, maximum, power: k * p
        return lambda p, maximum, power: k * power(p, n)


Params = common.parameter_class(__name__, _Methods, KEYS, EXTRA)


def force_function(p, maximum=None, minimum=None, power=None):
    """The springForceTorqueUserFunction of ``p``: recorded symbolically by :func:`build`
    (Exudyn's symbolic max, min, pow), or plain Python with ``max, min, pow``."""
    if maximum is None:
        import exudyn as exu
        maximum, minimum, power = exu.symbolic.max, exu.symbolic.min, exu.symbolic.pow
    stops = []
    for i, axis in enumerate(DIRECTIONS):
        if p.active(axis):
            depth = p.damping_angle if common.rotational(axis) else p.damping_depth
            stops.append((i, getattr(p, f"gap_{axis}"), p.contact_law(axis),
                          getattr(p, f"d{axis}"), depth))

    def side(pen, rate, law, d, depth):
        """max(0, F(p) + d r(p) ṗ) of one side (p = 0 off contact gives 0)."""
        force = law(pen, maximum, power)
        if d > 0.0:
            force = force + d * minimum(pen / depth, 1.0) * rate
        return maximum(force, 0.0)

    def bump_stop_force(mbs, t, itemNumber, displacement, rotation, velocity,
                        angularVelocity, stiffness, damping, rotJ0, rotJ1, offset):
        out = [0.0] * 6
        for i, gap, law, d, depth in stops:
            q, v = common.coordinates(displacement, rotation, velocity, angularVelocity, i)
            upper = side(maximum(q - gap, 0.0), v, law, d, depth)
            lower = side(maximum(-q - gap, 0.0), -v, law, d, depth)
            out[i] = upper - lower
        return out

    return bump_stop_force


def build(mbs, marker0: int, marker1: int, p, name: str) -> list[int]:
    """One ``RigidBodySpringDamper`` with the compiled contact law (contract §2)."""
    import exudyn.utilities as eu
    import numpy as np

    function = common.record_symbolic(mbs, force_function(p))
    return [mbs.AddObject(eu.RigidBodySpringDamper(
        name=name, markerNumbers=[marker0, marker1], stiffness=np.zeros((6, 6)),
        damping=np.zeros((6, 6)), springForceTorqueUserFunction=function))]
