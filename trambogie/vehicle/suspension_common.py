"""What the suspension element templates share: directions, their units, compiled forces.

Directions are those of the linear ``bushing`` (issue 12, contract §2): [x, y, z, rx, ry,
rz] in the upper marker's frame, translations in m and rotations (relative Tait-Bryan
angles) in rad.  A template's per-direction key is its letter(s) plus the direction
(``ky``, ``table_rz``, ``gap_y``).

Forces that are not linear are handed to Exudyn as *symbolic* user functions
(``exudyn.symbolic``): the Python function is run once with symbolic arguments, which
records an expression tree that Exudyn evaluates in C++ at every residual, without calling
Python (measured by ``benchmarks/bench_suspension_elements.py``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from trambogie.params import ParameterError, param
from trambogie.vehicle import piecewise

DIRECTIONS = ("x", "y", "z", "rx", "ry", "rz")
# springForceTorqueUserFunction(mbs, t, itemNumber, displacement, rotation, velocity,
# angularVelocity, stiffness, damping, rotJ0, rotJ1, offset)
RBSD_FORCE_ARGS = 12


def rotational(axis: str) -> bool:
    """True for rx, ry, rz."""
    return axis.startswith("r")


def describe(axis: str) -> str:
    """'translation along y' / 'rotation about z'."""
    return f"rotation about {axis[1]}" if rotational(axis) else f"translation along {axis}"


def unit(axis: str, translation: str, rotation: str) -> str:
    """The unit of a per-direction key: ``translation`` or ``rotation``'s."""
    return rotation if rotational(axis) else translation


def coordinates(displacement, rotation, velocity, angular_velocity, i: int):
    """(deflection, rate) of direction i from a RigidBodySpringDamper's arguments: the
    relative displacement / Tait-Bryan angle and the relative velocity / angular velocity
    (the linear element's damping acts on the angular velocity too)."""
    if i < 3:
        return displacement[i], velocity[i]
    return rotation[i - 3], angular_velocity[i - 3]


def record_symbolic(mbs, function):
    """Record ``function`` as an Exudyn symbolic springForceTorqueUserFunction of a
    RigidBodySpringDamper, kept alive in ``mbs.variables`` (Exudyn holds only a reference
    to the expression tree)."""
    import exudyn.advancedUtilities as eau

    if function.__code__.co_argcount != RBSD_FORCE_ARGS:
        raise TypeError(f"{function.__name__}: a springForceTorqueUserFunction takes "
                        f"{RBSD_FORCE_ARGS} arguments")
    symbolic = eau.CreateSymbolicUserFunction(
        mbs, function, "springForceTorqueUserFunction",
        itemTypeName="ObjectConnectorRigidBodySpringDamper")
    mbs.variables.setdefault("trambogie_symbolic_functions", []).append(symbolic)
    return symbolic


TABLE = tuple[tuple[float, ...], ...]  # [[deflection, force], ...]


@dataclass(frozen=True)
class Key:
    """A per-direction parameter ``<prefix><direction>`` of a template (``ky``, ``table_rz``).

    ``units``: (translation's, rotation's); ``doc``: its meaning with ``{}`` where the
    direction goes ("translation along y"); ``check`` and ``default`` as in
    :func:`trambogie.params.param`.
    """

    prefix: str
    annotation: Any
    units: tuple[str, str]
    doc: str
    check: str = "any"
    default: Any = 0.0

    def fields(self) -> list[tuple[str, Any, Any]]:
        """(name, type, field) of the six directions, for ``dataclasses.make_dataclass``."""
        return [(f"{self.prefix}{a}", self.annotation,
                 param("suspension", unit(a, *self.units), self.doc.format(describe(a)),
                       self.check, default=self.default)) for a in DIRECTIONS]


def parameter_class(module: str, methods: type, keys: Sequence[Key], extra=()) -> type:
    """The frozen ``Params`` dataclass of a template: the six fields of every key, direction
    by direction, then ``extra`` (name, type, param(...)) fields; its methods (``validate``
    ...) from the plain class ``methods``."""
    fields = [f for key in keys for f in key.fields()] + list(extra)
    cls = dataclasses.make_dataclass("Params", fields, bases=(methods,), frozen=True,
                                     kw_only=True)
    cls.__module__ = module
    cls.__doc__ = (methods.__doc__ or "") + "\n\nKeys: " + ", ".join(f[0] for f in fields)
    return cls


class TableDirections:
    """Methods base of a template whose directions take a ``table_<direction>`` or
    another law (``k<direction>`` ...), not both."""

    def table(self, axis: str, where: str, instead: dict[str, Any] | None = None):
        """The checked (x, f) arrays of ``table_<axis>``, or None if it is empty.

        ``instead``: {key prefix: its default} of the keys that give the other law; a key
        set away from its default next to a table is an error naming both."""
        table = getattr(self, f"table_{axis}")
        if not table:
            return None
        for prefix, default in (instead or {}).items():
            value = getattr(self, f"{prefix}{axis}")
            if value != default:
                raise ParameterError(f"{where}: give 'table_{axis}' or '{prefix}{axis}', "
                                     f"not both ({prefix}{axis} = {value!r}; set it to "
                                     f"{default!r} to leave the direction to the table, e.g. "
                                     "after switching a bushing's type)")
        return piecewise.check_table(table, where, f"table_{axis}")
