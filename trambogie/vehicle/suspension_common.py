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
