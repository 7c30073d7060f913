"""Nonlinear bushing: a force-deflection table per direction (kind "suspension").

The element of a primary or secondary rubber spring whose stiffness rises with deflection
(a chevron or conical rubber spring, a rubber-metal bush with progressive end zones).  Per
direction i of [x, y, z, rx, ry, rz], in the upper marker's frame (x along the track, y left,
z up) and like the linear ``bushing`` (contract §2 of issue 12)::

    f_i = F_i(Δ_i) + d_i Δ̇_i

acting as -f on the lower marker and +f on the upper one, with Δ the relative displacement
and the relative Tait-Bryan angles of the lower marker against the upper one and Δ̇ the
relative velocity and angular velocity (Exudyn's ``RigidBodySpringDamper``).  F_i is

- the table ``table_<i>`` = [[deflection, force], ...] (m and N, or rad and N m): linear
  interpolation between its points, the end segments' slopes continued outside the table
  (:mod:`trambogie.vehicle.piecewise`); deflections strictly increasing, forces not falling;
  its value at zero deflection is ``preload_<i>`` (0: the table passes through the origin), or
- k_i Δ_i (key ``k<i>``) in a direction without a table.

The directions are uncoupled, as in the linear bushing; the Jacobian of Newton's method is
Exudyn's numerical differentiation of the connector's force.

Speed: the characteristic is compiled once into an Exudyn symbolic user function
(``exudyn.symbolic``: an expression tree evaluated in C++, no Python call per residual) in
the ramp form f(x) = f0 + s0 (x - x0) + Σ Δs_k max(0, x - x_k), which is exactly the
interpolated and extrapolated table.  ``benchmarks/bench_suspension_elements.py`` measures
its cost per call against the linear bushing.
"""

from __future__ import annotations

from trambogie.params import ParameterError
from trambogie.vehicle import piecewise
from trambogie.vehicle.suspension_common import (
    DIRECTIONS,
    TABLE,
    Key,
    TableDirections,
    coordinates,
    parameter_class,
    record_symbolic,
)

KIND = "suspension"
TYPE = "nonlinear_bushing"

KEYS = (
    Key("k", float, ("N/m", "N m/rad"), "linear stiffness, {} (a direction without a table)",
        "nonnegative"),
    Key("d", float, ("N s/m", "N m s/rad"), "viscous damping, {}", "nonnegative"),
    Key("table_", TABLE, ("[m, N]", "[rad, N m]"), "force-deflection table, {}: "
        "[[deflection, force], ...], linear between points, end slopes continued outside; "
        "empty: linear with the direction's k", default=()),
    Key("preload_", float, ("N", "N m"), "force of the table at zero deflection, {} "
        "(0: the table passes through the origin)"),
)


class _Methods(TableDirections):
    """Parameters of a nonlinear bushing (per direction: k or table, preload, d)."""

    def validate(self, source: str) -> None:
        """Tables well formed and through (0, preload); a table or a k per direction."""
        where = f"{source}: {TYPE}"
        for axis in DIRECTIONS:
            preload = getattr(self, f"preload_{axis}")
            checked = self.table(axis, where, instead={"k": 0.0})
            if checked is None:
                if preload != 0.0:
                    raise ParameterError(f"{where}: parameter 'preload_{axis}' needs a table "
                                         f"'table_{axis}' (a linear direction has no preload)")
                continue
            x, f = checked
            at_zero = float(piecewise.evaluate(x, f, 0.0))
            scale = max(float(abs(f).max()), abs(preload), 1.0)
            # relative round-off of the interpolation, not a physical tolerance
            if abs(at_zero - preload) > 1e-9 * scale:
                raise ParameterError(
                    f"{where}: parameter 'table_{axis}' gives {at_zero:.6g} at zero deflection "
                    f"but 'preload_{axis}' is {preload:.6g}: a table must pass through the "
                    "origin or state its preload")

    def characteristic(self, axis: str) -> piecewise.Ramps:
        """F_i of direction ``axis`` in ramp form (a linear k is a one-segment table)."""
        checked = self.table(axis, TYPE)
        if checked is None:
            k = getattr(self, f"k{axis}")
            return piecewise.Ramps(x0=0.0, value=0.0, slope=k, breaks=(), kinks=())
        return piecewise.ramps(*checked)

    @property
    def damping(self) -> tuple[float, ...]:
        """[dx, dy, dz, drx, dry, drz] (N s/m, N m s/rad)."""
        return tuple(getattr(self, f"d{a}") for a in DIRECTIONS)


Params = parameter_class(__name__, _Methods, KEYS)


def force_function(p, maximum=None):
    """The springForceTorqueUserFunction of ``p``: recorded symbolically by :func:`build`
    (``maximum`` = ``exudyn.symbolic.max``), or a plain-Python one with ``maximum=max``."""
    if maximum is None:
        import exudyn as exu
        maximum = exu.symbolic.max
    curves = [p.characteristic(a) for a in DIRECTIONS]
    damping = p.damping

    # the argument names are Exudyn's (the recorder reads them from the code object)
    def nonlinear_bushing_force(mbs, t, itemNumber, displacement, rotation, velocity,
                                angularVelocity, stiffness, damping_matrix, rotJ0, rotJ1,
                                offset):
        out = []
        for i, curve in enumerate(curves):
            q, v = coordinates(displacement, rotation, velocity, angularVelocity, i)
            out.append(curve(q, maximum) + damping[i] * v)
        return out

    return nonlinear_bushing_force


def build(mbs, marker0: int, marker1: int, p, name: str) -> list[int]:
    """One ``RigidBodySpringDamper`` with the compiled characteristic (contract §2)."""
    import exudyn.utilities as eu
    import numpy as np

    function = record_symbolic(mbs, force_function(p))
    # K and D only inform Exudyn's drawing and reports: the user function is the force
    return [mbs.AddObject(eu.RigidBodySpringDamper(
        name=name, markerNumbers=[marker0, marker1],
        stiffness=np.diag([p.characteristic(a).slope for a in DIRECTIONS]),
        damping=np.diag(p.damping), springForceTorqueUserFunction=function))]
