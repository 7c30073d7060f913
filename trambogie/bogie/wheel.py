"""Wheels on the axle's bearing: the resilient wheel (rigid hub + rigid rim + elastic layer)
and the rigid (monobloc) wheel (one body).

- The hub turns freely about the axle: ``ObjectJointRevoluteZ`` between the beam's end node
  and the hub, both markers in the wheel frame (z along the axle, see
  :mod:`trambogie.bogie.bodies`).
- The rim sits on the hub through the resilient layer, a 6-DOF bushing whose markers are in
  the wheel frame, so that the (small) relative spin of rim and hub is the third Tait-Bryan
  angle.  Stiffness/damping order: [radial x, radial z, axial, camber, tilt, torsion].

Hub and rim have ``NodeRigidBodyRxyz`` nodes in the wheel frame (spin = third angle; see
:mod:`trambogie.bogie.bodies`).

Closed forms used in the tests (rim on a fixed hub, small motion): axial mode
f = sqrt(k_axial / m_rim) / 2π, camber mode f = sqrt(k_camber / I_radial) / 2π.
"""

from __future__ import annotations

from dataclasses import dataclass

import exudyn.utilities as eu

from trambogie.bogie.axlebridge import NODE_ROTATION
from trambogie.bogie.bodies import RXYZ, WHEEL_FRAME, body_marker, node_marker, rigid_body
from trambogie.bogie.params import GRAVITY
from trambogie.bogie.suspension import bushing


@dataclass
class Wheel:
    """Handles of one wheel (Exudyn body, node and object numbers)."""

    name: str
    hub: int
    rim: int
    hub_node: int
    rim_node: int
    joint: int
    layer: int


def _inertia(radial_spin) -> tuple[float, float, float]:
    radial, spin = radial_spin
    return (radial, spin, radial)


def build_rim(mbs, p, centre, speed: float, gravity: float = GRAVITY) -> int:
    """Rim body at ``centre`` (global, m) rolling forward at ``speed`` (spin v/r0)."""
    return _spinning_body(mbs, p.rim_mass, p.rim_inertia, p.wheel_radius, centre, speed, gravity)


def resilient_layer(mbs, p, hub: int, rim: int, name: str = "") -> int:
    """The elastic layer rim -> hub (bushing in the wheel frame)."""
    return bushing(mbs, body_marker(mbs, hub, rotation=WHEEL_FRAME),
                   body_marker(mbs, rim, rotation=WHEEL_FRAME),
                   p.resilient_stiffness, p.resilient_damping, name=name)


def _bearing(mbs, body: int, end_node: int, end_rotation, name: str) -> int:
    """The revolute joint of ``body`` on the axle's end node (its bearing)."""
    # Marker 0 on the spinning body, marker 1 on the beam's end node: the joint keeps marker
    # 1's x and y axes normal to marker 0's z axis (the spin axis), so its constraint rows do
    # not turn with the body (the other way round they do, and the Newton Jacobian goes stale
    # within a fraction of a turn: measured 6.1 instead of 2.2 iterations per step).
    return mbs.AddObject(eu.ObjectJointRevoluteZ(
        name=f"bearing_{name}",
        markerNumbers=[body_marker(mbs, body, rotation=WHEEL_FRAME),
                       node_marker(mbs, end_node, end_rotation.T @ WHEEL_FRAME)]))


def _spinning_body(mbs, mass: float, radial_spin, radius: float, centre, speed: float,
                   gravity: float) -> int:
    """A body in the wheel frame at ``centre`` rolling forward at ``speed`` (spin v/r0)."""
    return rigid_body(mbs, mass, _inertia(radial_spin), centre, (speed, 0.0, 0.0),
                      (0.0, speed / radius, 0.0), gravity, RXYZ, WHEEL_FRAME)


def build_wheel(mbs, p, name: str, end_node: int, centre, speed: float,
                gravity: float = GRAVITY, end_rotation=NODE_ROTATION) -> Wheel:
    """Hub on the beam end node ``end_node`` (revolute joint) and the rim on the hub.

    ``p``: anything with ``hub_mass``, ``hub_inertia``, ``rim_mass``, ``rim_inertia``,
    ``wheel_radius``, ``resilient_stiffness`` and ``resilient_damping`` (the resilient wheel
    template's parameters, or a flat :class:`BogieParams`).  ``end_rotation``: the end
    node's reference rotation (node -> global).
    """
    hub = _spinning_body(mbs, p.hub_mass, p.hub_inertia, p.wheel_radius, centre, speed, gravity)
    joint = _bearing(mbs, hub, end_node, end_rotation, name)
    rim = build_rim(mbs, p, centre, speed, gravity)
    layer = resilient_layer(mbs, p, hub, rim, name=f"layer_{name}")
    return Wheel(name=name, hub=hub, rim=rim, hub_node=mbs.GetObject(hub)["nodeNumber"],
                 rim_node=mbs.GetObject(rim)["nodeNumber"], joint=joint, layer=layer)


def build_rigid_wheel(mbs, p, name: str, end_node: int, centre, speed: float,
                      gravity: float = GRAVITY, end_rotation=NODE_ROTATION) -> Wheel:
    """One wheel body (``mass``, ``inertia`` [radial, spin], ``wheel_radius``) on the
    bearing of ``end_node``: hub and rim are the same body, there is no layer (-1)."""
    body = _spinning_body(mbs, p.mass, p.inertia, p.wheel_radius, centre, speed, gravity)
    joint = _bearing(mbs, body, end_node, end_rotation, name)
    node = mbs.GetObject(body)["nodeNumber"]
    return Wheel(name=name, hub=body, rim=body, hub_node=node, rim_node=node, joint=joint,
                 layer=-1)
