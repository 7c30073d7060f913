"""Assembly of the Exudyn system of a vehicle from its description (issue 12).

:func:`assemble` builds what a :class:`~trambogie.vehicle.description.Vehicle` describes,
each subsystem by its template's ``build`` (:mod:`trambogie.vehicle.templates`):

- the traction body (all six coordinates prescribed, :func:`build_traction`) at the car
  body's centre of gravity, and the car body on it through its ``support`` element;
- per bogie, its frame under the car body at the bogie's position and the secondary
  suspension (one element at the bogie centre, at ``height`` above the rail);
- per axle, its axlebridge at the axle's position, the two primary elements at
  ±``lateral_offset`` on the crossbeam, the left and the right wheel on the bearings at
  its ends (the wheel template), the wheelset template's coupling of the two wheels (none
  for independently rotating wheels, the shaft of a solid axle), the spin locks of the
  static equilibrium and the wheel-rail contact of each wheel;
- the compiled forces (one ``ObjectGenericODE2``: every rim's contact and the
  floating-frame axles' elasticity).

The Exudyn items are created in the order the two-axle bogie had before the vehicle
format (car body, support, frame, secondary, then per axle: beam, primaries, left wheel,
right wheel), so that its numbers are unchanged to the last bit.

Names (contract §1): axles ``<bogie>.<axle>``, wheels ``<axle>.<side>``; the handles'
dicts (``h.axles``, ``h.wheels``, ``h.contacts``, ``h.frames``, ``h.carbodies``) are keyed
by them, in running order, left before right.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import exudyn.utilities as eu
import numpy as np

from trambogie.bogie import names
from trambogie.bogie.axlebridge import NODE_ROTATION, Axlebridge
from trambogie.bogie.axle_kernel import FloatingFrameAxle
from trambogie.bogie.bodies import WHEEL_FRAME, body_marker, node_frame, node_marker
from trambogie.bogie.compiled_forces import CompiledForces
from trambogie.bogie.contact_force import RimContacts, WheelContact
from trambogie.bogie.wheel import Wheel
from trambogie.vehicle.description import SIDES, Axle, Bogie, Vehicle

TRACTION_MASS = 100.0  # kg; any value: all six coordinates are prescribed
SPIN_LOCK_STIFFNESS = 1e6  # N m/rad, statics only: fixes the free spin of each hub


@dataclass
class Handles:
    """Exudyn numbers of the assembled parts (``carbody``/``frame``: the first car body's
    and the leading bogie's body; every one by name in ``carbodies``/``frames``)."""

    traction_node: int = -1
    carbody: int = -1
    frame: int = -1
    carbodies: dict[str, int] = field(default_factory=dict)
    frames: dict[str, int] = field(default_factory=dict)
    axles: dict[str, Axlebridge] = field(default_factory=dict)
    wheels: dict[str, Wheel] = field(default_factory=dict)
    contacts: dict[str, WheelContact] = field(default_factory=dict)
    couplings: dict[str, list[int]] = field(default_factory=dict)  # wheelset: shaft etc.
    rims: RimContacts | None = None
    compiled: CompiledForces | None = None
    rim_object: int = -1  # the compiled forces' ObjectGenericODE2


def build_traction(mbs, position, speed: float, path_coordinates) -> tuple[int, list[int]]:
    """Traction body at ``position`` (x, y, z) moving at ``speed``, its six coordinates
    constrained to the ground; returns its node and the constraints of
    ``path_coordinates`` (whose offsets the run sets to the path)."""
    node = mbs.AddNode(eu.NodeRigidBodyRxyz(referenceCoordinates=[*position, 0.0, 0.0, 0.0],
                                            initialVelocities=[speed, 0, 0, 0, 0, 0]))
    mbs.AddObject(eu.ObjectRigidBody(nodeNumber=node, mass=TRACTION_MASS,
                                     inertia=[TRACTION_MASS] * 3 + [0.0] * 3))
    ground_node = mbs.AddNode(eu.NodePointGround())
    g_marker = mbs.AddMarker(eu.MarkerNodeCoordinate(nodeNumber=ground_node, coordinate=0))
    constraints = []
    for coord in range(6):
        marker = mbs.AddMarker(eu.MarkerNodeCoordinate(nodeNumber=node, coordinate=coord))
        obj = mbs.AddObject(eu.CoordinateConstraint(markerNumbers=[g_marker, marker]))
        if coord in path_coordinates:
            constraints.append(obj)
    return node, constraints


@dataclass
class Assembly:
    """The build context: the system, the vehicle, where it starts and how fast it runs,
    the solver's axle options, the track, contact settings and profiles."""

    mbs: object
    vehicle: Vehicle
    s0: float
    speed: float
    axle_mesh: str
    axle_model: str
    track: object
    contact: object
    profiles: object = None
    h: Handles = field(default_factory=Handles)
    spin_locks: list[int] = field(default_factory=list)
    frames: dict[int, np.ndarray] = field(default_factory=dict)  # wheel nodes' frames

    def carbodies_and_bogies(self, traction_node: int) -> None:
        """Car body on the traction body, then every bogie with its axles."""
        mbs, v, h = self.mbs, self.speed, self.h
        h.traction_node = traction_node
        for car in self.vehicle.carbodies:
            p = car.body.params
            body = car.body.template.build(mbs, p, (self.s0, 0.0, p.cg_height), (v, 0.0, 0.0))
            h.carbodies[car.name] = body
            car.support.template.build(mbs, node_marker(mbs, traction_node),
                                       body_marker(mbs, body), car.support.params, "traction")
        h.carbody = next(iter(h.carbodies.values()))
        for bogie in self.vehicle.bogies:
            self.bogie(bogie)
        h.frame = next(iter(h.frames.values()))
        self.contacts()

    def bogie(self, bogie: Bogie) -> None:
        mbs, h = self.mbs, self.h
        car = self.vehicle.carbody(bogie.carbody)
        x = self.s0 + bogie.position
        fp = bogie.frame.params
        frame = bogie.frame.template.build(mbs, fp, (x, 0.0, fp.cg_height), (self.speed, 0.0, 0.0))
        h.frames[bogie.name] = frame
        height = bogie.secondary.mount.height
        bogie.secondary.template.build(
            mbs, body_marker(mbs, h.carbodies[car.name],
                             (bogie.position, 0.0, height - car.body.params.cg_height)),
            body_marker(mbs, frame, (0.0, 0.0, height - fp.cg_height)),
            bogie.secondary.params, f"secondary_{bogie.name}")
        for axle in bogie.axles:
            self.axle(axle, bogie, frame)

    def axle(self, axle: Axle, bogie: Bogie, frame: int) -> None:
        """Axlebridge at the axle's position with its primaries, two wheels and their
        contacts."""
        mbs, v, h = self.mbs, self.speed, self.h
        x = self.s0 + bogie.position + axle.position
        radius = axle.wheel_radius
        view = axle.view(self.vehicle.axle_stiffness_scale)
        beam = axle.axlebridge.template.build(mbs, view, (x, 0.0, radius), v,
                                              mesh=self.axle_mesh, model=self.axle_model)
        h.axles[axle.name] = beam
        offset = axle.primary.mount.lateral_offset
        frame_cg = bogie.frame.params.cg_height
        for side_sign in (1.0, -1.0):
            node = beam.node_at(side_sign * offset)
            y = float(beam.node_y[beam.nodes.index(node)])
            axle.primary.template.build(
                mbs, body_marker(mbs, frame, (axle.position, y, beam.node_z - frame_cg)),
                node_marker(mbs, node, NODE_ROTATION.T), axle.primary.params,
                f"primary_{axle.name}_{side_sign:+.0f}")
        half = 0.5 * view.wheel_spacing
        wheels = []
        for side, end in zip(SIDES, (beam.ends[1], beam.ends[0]), strict=True):
            name = f"{axle.name}.{side}"
            y = half if side == "left" else -half
            wheel = axle.wheel.template.build(mbs, axle.wheel.params, name, end, (x, y, radius),
                                              v, end_rotation=beam.end_rotation)
            h.wheels[name] = wheel
            wheels.append(wheel)
            for node in dict.fromkeys((wheel.hub_node, wheel.rim_node)):
                self.frames[node] = node_frame(mbs, node)
            # statics only: the free spin of the hub is undetermined without creep forces
            self.spin_locks.append(mbs.AddObject(eu.RigidBodySpringDamper(
                name=f"spin_lock_{name}",
                markerNumbers=[node_marker(mbs, end, beam.end_rotation.T @ WHEEL_FRAME),
                               body_marker(mbs, wheel.hub, rotation=WHEEL_FRAME)],
                stiffness=np.diag([0, 0, 0, 0, 0, SPIN_LOCK_STIFFNESS]),
                damping=np.zeros((6, 6)), activeConnector=False)))
            pair = (self.profiles.get(side) if isinstance(self.profiles, dict)
                    else self.profiles)
            h.contacts[name] = WheelContact(name, side, self.track, view, self.contact, pair)
        h.couplings[axle.name] = axle.wheelset.template.build(mbs, axle.wheelset.params,
                                                              tuple(wheels), axle.name)

    def contacts(self) -> None:
        """The compiled forces (one ObjectGenericODE2): the rims' contact and the
        floating-frame axles' elasticity, if any."""
        mbs, h = self.mbs, self.h
        nodes = [h.wheels[name].rim_node for name in h.contacts]
        reference = np.array([mbs.GetNode(n)["referenceCoordinates"] for n in nodes])
        h.rims = RimContacts(list(h.contacts.values()), reference)
        providers = [(h.rims, nodes)]
        elastic = [beam for beam in h.axles.values() if beam.elastic is not None]
        if elastic:
            providers.append((FloatingFrameAxle.combine([b.elastic for b in elastic]),
                              [n for b in elastic for n in b.line]))
        h.compiled = CompiledForces(providers)
        h.rim_object = h.compiled.add_to(mbs, "contact")


def body_nodes(model) -> dict[str, int]:
    """{body name: node} of a built model: car bodies, frames, axlebridges (their
    crossbeam's mid node), then per wheel its hub and rim (resilient) or its one body."""
    h, vehicle = model.h, model.vehicle
    out = {name: model.body_node(b) for name, b in h.carbodies.items()}
    out.update({names.frame_name(name): model.body_node(b) for name, b in h.frames.items()})
    out.update({name: beam.nodes[len(beam.nodes) // 2] for name, beam in h.axles.items()})
    for axle in vehicle.axles:
        for w in axle.wheel_names:
            wheel = h.wheels[w]
            nodes = (wheel.hub_node, wheel.rim_node) if axle.resilient else (wheel.rim_node,)
            out.update(zip(names.wheel_body_names(w, axle.resilient), nodes, strict=True))
    return out
