"""Damper with its end-mount stiffness in series, plus a parallel spring (kind "suspension").

A hydraulic lateral or yaw damper is mounted on rubber bushes: at the ~50 Hz of the
wheelset's self-excited vibration their stiffness k_s, in series with the damping c, lets
the damper act as a spring rather than a damper.  Per direction i it acts in (the upper
marker's frame and the relative coordinates of the linear ``bushing``, contract §2 of
issue 12), with the deflection u = Δ_i and the damper's stroke s (an internal coordinate)::

    f = k_p u + k_s (u - s),      c ṡ = k_s (u - s)          (Maxwell element + spring)

acting as -f on the lower marker.  Its complex (dynamic) stiffness at angular frequency ω
is the closed form

    K(iω) = k_p + k_s c iω / (k_s + c iω),   |K| and loss angle arg K,

a spring k_p at ω → 0 (the damper does not carry a static load) and k_p + k_s at ω → ∞;
the loss angle is largest at ω = (k_s / c) sqrt(k_p / (k_p + k_s)).  Directions without a
damper (c_i = 0) may still carry a parallel spring k_p,i.

Implementation: the stroke is the relative motion of one *massless* Exudyn rigid node
(``NodeRigidBodyRxyz`` without a body, i.e. no mass at all) that starts at the upper
marker's pose and velocity:

- upper marker -> node: ``RigidBodySpringDamper`` with the damping c in the damper
  directions and a stiffness that ties the node to the upper marker in every other
  direction (``tie_stiffness``; those directions carry no force, so its value does not
  enter the result, only the conditioning: the default is the element's stiffest k_s);
- node -> lower marker: the end-mount stiffness k_s in the damper directions;
- upper -> lower marker: the parallel spring k_p.

Every force is Exudyn's C++ linear element: no user function.  A massless coordinate has
no inertia, so it adds no eigenfrequency and does not limit the step: the implicit
integrator solves c ṡ = k_s (u - s) at every step (first order, the relaxation time
c / k_s).  Consequences to know: the system's mass matrix is singular in the node's
coordinates, so (i) Exudyn's computation of consistent initial accelerations
(``generalizedAlpha.computeInitialAccelerations``) reports a singular system and starts
from zero accelerations (what a run started from static equilibrium has anyway), and (ii) a
modal analysis must solve the generalized eigenproblem (λ² M + λ D + K) z = 0 with singular
M (e.g. ``scipy.linalg.eig(A, B)`` of the first-order form), not invert M.  The node
numbers are listed in ``mbs.variables["trambogie_massless_nodes"]`` for both.
"""

from __future__ import annotations

from trambogie.params import ParameterError, param
from trambogie.vehicle.suspension_common import DIRECTIONS, Key, parameter_class

KIND = "suspension"
TYPE = "spring_damper_series"


KEYS = (
    Key("c", float, ("N s/m", "N m s/rad"), "damper coefficient c, {} (0: no damper in this "
        "direction)", "nonnegative"),
    Key("ks", float, ("N/m", "N m/rad"), "end-mount (bush) stiffness k_s in series with the "
        "damper, {}", "nonnegative"),
    Key("kp", float, ("N/m", "N m/rad"), "parallel spring k_p, {}", "nonnegative"),
)
EXTRA = (
    ("tie_stiffness", float, param(
        "suspension", "N/m, N m/rad", "stiffness that holds the massless internal node to the "
        "upper marker in the directions without a damper (carries no force; 0: the stiffest "
        "k_s)", "nonnegative", default=0.0)),
)


class _Methods:
    """Parameters of a damper with end-mount stiffness (per direction: c, k_s, k_p)."""

    def validate(self, source: str) -> None:
        """A damper needs its mount stiffness (k_s = 0 would be no connection at all)."""
        where = f"{source}: {TYPE}"
        for axis in DIRECTIONS:
            c, ks = getattr(self, f"c{axis}"), getattr(self, f"ks{axis}")
            if c > 0.0 and ks == 0.0:
                raise ParameterError(f"{where}: parameter 'ks{axis}' must be > 0 where "
                                     f"'c{axis}' = {c!r} > 0 (the damper's end-mount "
                                     "stiffness; a rigid mount is a plain bushing damping)")
            if ks > 0.0 and c == 0.0:
                raise ParameterError(f"{where}: parameter 'ks{axis}' = {ks!r} without a "
                                     f"damper 'c{axis}' carries no force (a parallel spring "
                                     f"is 'kp{axis}')")
        if not any(getattr(self, f"c{a}") > 0.0 or getattr(self, f"kp{a}") > 0.0
                   for a in DIRECTIONS):
            raise ParameterError(f"{where}: no damper and no spring: give e.g. 'cy' with "
                                 "'ksy', and 'kpy'")

    def vector(self, prefix: str) -> list[float]:
        """[x, y, z, rx, ry, rz] of the keys ``<prefix><direction>``."""
        return [getattr(self, f"{prefix}{a}") for a in DIRECTIONS]

    def complex_stiffness(self, axis: str, omega: float) -> complex:
        """K(iω) = k_p + k_s c iω / (k_s + c iω) of one direction [N/m or N m/rad]."""
        c, ks, kp = (getattr(self, f"{k}{axis}") for k in ("c", "ks", "kp"))
        if c == 0.0:
            return complex(kp)
        return kp + ks * c * 1j * omega / (ks + c * 1j * omega)


Params = parameter_class(__name__, _Methods, KEYS, EXTRA)


def marker_state(mbs, marker: int):
    """(position, rotation matrix, velocity, angular velocity), global, of a rigid marker at
    the initial state (reference + initial coordinates), from the item data (before
    ``Assemble``).  Handles ``MarkerBodyRigid`` on a rigid body or the ground and
    ``MarkerNodeRigid``, on Tait-Bryan (Rxyz) and Euler-parameter nodes."""
    import exudyn.rigidBodyUtilities as rbu
    import numpy as np

    data = mbs.GetMarker(marker)
    ht = np.asarray(data.get("localHT", np.eye(4)), float)
    local_r, local_p = ht[:3, :3], ht[:3, 3]
    if data["markerType"] == "BodyRigid":
        body = mbs.GetObject(data["bodyNumber"])
        if "nodeNumber" not in body:  # the ground
            p0 = np.asarray(body.get("referencePosition", [0.0, 0.0, 0.0]), float)
            r0 = np.asarray(body.get("referenceRotation", np.eye(3)), float)
            return p0 + r0 @ local_p, r0 @ local_r, np.zeros(3), np.zeros(3)
        node = body["nodeNumber"]
    elif data["markerType"] == "NodeRigid":
        node = data["nodeNumber"]
    else:
        raise TypeError(f"{TYPE}: marker {marker} is a {data['markerType']} marker; a "
                        "suspension element needs a rigid (body or node) marker")
    nd = mbs.GetNode(node)
    q = np.asarray(nd["referenceCoordinates"], float) + np.asarray(nd["initialCoordinates"],
                                                                   float)
    qt = np.asarray(nd["initialVelocities"], float)
    if nd["nodeType"] == "RigidBodyRxyz":
        r0 = np.asarray(rbu.RotXYZ2RotationMatrix(q[3:6]))
        omega = np.asarray(rbu.RotXYZ2G(q[3:6])) @ qt[3:6]
    elif nd["nodeType"] == "RigidBodyEP":
        r0 = np.asarray(rbu.EulerParameters2RotationMatrix(q[3:7]))
        omega = np.asarray(rbu.EulerParameters2G(q[3:7])) @ qt[3:7]
    else:
        raise TypeError(f"{TYPE}: marker {marker} sits on a {nd['nodeType']} node; "
                        "supported: RigidBodyRxyz, RigidBodyEP")
    arm = r0 @ local_p
    return q[:3] + arm, r0 @ local_r, qt[:3] + np.cross(omega, arm), omega


def build(mbs, marker0: int, marker1: int, p, name: str) -> list[int]:
    """The massless stroke node and its three linear connectors (contract §2).

    Returns the connectors' object numbers [damper (upper -> node), mount (node -> lower),
    parallel spring (upper -> lower, if any k_p)]; the node is ``<name>.stroke``."""
    import exudyn.rigidBodyUtilities as rbu
    import exudyn.utilities as eu
    import numpy as np

    c, ks, kp = (np.array(p.vector(k)) for k in ("c", "ks", "kp"))
    damper = c > 0.0
    objects = []
    if damper.any():
        tie = p.tie_stiffness or float(ks.max())
        position, rotation, velocity, omega = marker_state(mbs, marker0)
        angles = np.asarray(rbu.RotationMatrix2RotXYZ(rotation))
        rates = np.linalg.solve(np.asarray(rbu.RotXYZ2G(angles)), omega)
        node = mbs.AddNode(eu.NodeRigidBodyRxyz(
            name=f"{name}.stroke" if name else "", referenceCoordinates=[*position, *angles],
            initialCoordinates=[0.0] * 6, initialVelocities=[*velocity, *rates]))
        # for the run loop and the modal analysis: coordinates without inertia (see above)
        mbs.variables.setdefault("trambogie_massless_nodes", []).append(int(node))
        stroke = mbs.AddMarker(eu.MarkerNodeRigid(nodeNumber=node))
        objects.append(mbs.AddObject(eu.RigidBodySpringDamper(
            name=f"{name}.damper" if name else "", markerNumbers=[marker0, stroke],
            stiffness=np.diag(np.where(damper, 0.0, tie)), damping=np.diag(c))))
        objects.append(mbs.AddObject(eu.RigidBodySpringDamper(
            name=f"{name}.mount" if name else "", markerNumbers=[stroke, marker1],
            stiffness=np.diag(ks), damping=np.zeros((6, 6)))))
    if kp.any():
        objects.append(mbs.AddObject(eu.RigidBodySpringDamper(
            name=f"{name}.parallel" if name else "", markerNumbers=[marker0, marker1],
            stiffness=np.diag(kp), damping=np.zeros((6, 6)))))
    return objects
