"""The flexible axlebridge: a straight beam between the hub centres, or a portal (cranked)
axlebridge of a low-floor bogie, as Exudyn ``ObjectBeamGeometricallyExact`` elements or
(``model="floating_frame"``, the fast solver preset) as lumped masses on the same kind of
nodes with linear Timoshenko elasticity in a frame moving with the axle (:mod:`.axle_kernel`).

Geometry (axle frame: y lateral, z up, hub centres at y = ±w/2, z = r0):

- straight (``axle_drop`` = 0): one chain of elements from the right hub centre to the left;
- portal (``axle_drop`` = d > 0, the low-floor design whose legs, not the primary springs,
  set the wheel's lateral compliance c_A; issue 10): a crossbeam d below the hub centres
  between two vertical legs of length d; each leg stands ``leg_inset`` e inboard of its
  wheel's hub centre and carries on its top a stub axle of length e on which the hub's
  bearing sits (e = 0: the hub sits on the leg top); all corners rigid.  The primary springs
  sit on the crossbeam at ±``primary_offset``.

Each part has its own section (:func:`section_of`): the crossbeam ``crossbeam_*``, legs and
stubs ``leg_*`` - bending stiffness EI about the vehicle's longitudinal axis x (the y-z
plane: camber of the wheel, lateral bending of a leg) and about the element's third axis,
mass per length, each free of the others; without these keys the whole axle is the solid
circle of ``axle_diameter`` (with ``axle_bending_stiffness`` if given), the generic bogie.
``axle_stiffness_scale`` multiplies every EI (masses unchanged): the paper's variants.

Geometrically exact (shear-deformable, Simo-Reissner) beam, interpolated on SE(3) (constant
strain per element); section stiffness diag(EA, k_s GA, k_s GA, GJ, EI_x, EI_other) in the
element's axes (x along the element, local y = -vehicle x), rotary inertia per length.
Material and joint damping D = t K (``axle_damping_time``): Exudyn 1.13.6's element ignores
the section's damping matrix (``SECTION_DAMPING_APPLIED``), and a damping-only
``RigidBodySpringDamper`` per element does not give t K either (measured: its markers must
sit on the nodes - a ``MarkerNodeRigid`` takes no offset - so that a rigid rotation of the
element moves them relative to each other and is damped; its intrinsic formulation leaves
the shear-rotation coupling out of the force rows and damps the first bending mode 1.94
times too much).  So the damping of the geometrically exact axle is applied by the same
compiled floating-frame forces as the fast axle's (:mod:`.axle_kernel`), with zero stiffness
and D = t K of the elements' own linearised stiffness (a constant-strain element,
:func:`~.axle_kernel.constant_strain_element`, checked against Exudyn's): invariant under
rigid motion, exact to first order in the deformation.  Closed form (tests): a free-free
bending mode ω decays at σ = t ω² / 2 (ζ = t ω / 2).

Nodes are ``NodeRigidBodyRxyz``: the crossbeam's and the stubs' with reference rotation
Rz(π/2) (node x = global y), the legs' (geometrically exact only) Rx(∓π/2) Rz(π/2) (node x
along the leg, from the right hub down and up to the left hub), so that the yaw of the axle
in a curve is their third angle and no Tait-Bryan singularity is reached; the
floating-frame axle's nodes are all Rz(π/2).

Why the sections set the *lateral* stiffness of the wheel: a lateral force at the rail acts
r0 below the hub centre; on a straight axle its moment bends the axle in the vertical plane
and the wheel cambers, the contact point moving by r0 θ; on a portal axle the moment F z
(z: height above the rail) bends the leg laterally between the stub and the crossbeam.
Euler-Bernoulli closed form used in the tests: free-free bending,
f_n = (β_n L)² / (2π L²) sqrt(EI / (ρA)), β_1 L = 4.730041.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import exudyn as exu
import exudyn.utilities as eu
import numpy as np
from exudyn.rigidBodyUtilities import RotXYZ2RotationMatrix

from trambogie.bogie.axle_kernel import (
    FloatingFrameAxle,
    assemble_chain_stiffness,
    constant_strain_element,
)
from trambogie.bogie.params import GRAVITY, BogieParams

NODE_ROTATION = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # Rz(pi/2)
NODE_ANGLES = (0.0, 0.0, 0.5 * math.pi)
BETA1_FREE_FREE = 4.730040745  # first root of cos(x) cosh(x) = 1


@dataclass(frozen=True)
class Section:
    """Beam section in the element's axes (x along it, local y = -vehicle x), SI units.

    mass_per_length [kg/m]; EA, GA_shear (with the shear factor, both directions) [N];
    GJ [N m²]; EI about local y = the vehicle's x axis (camber plane) and EI_other about
    local z [N m²], both with ``axle_stiffness_scale``; inertia: rotary inertia per length
    (polar, about local y, about local z) [kg m].
    """

    mass_per_length: float
    EA: float
    GA_shear: float
    GJ: float
    EI: float
    EI_other: float
    inertia: tuple[float, float, float]

    def stiffness(self) -> np.ndarray:
        """diag(EA, GA, GA, GJ, EI_y, EI_z): Exudyn's section order (strains ε, γ, κ)."""
        return np.diag([self.EA, self.GA_shear, self.GA_shear, self.GJ, self.EI, self.EI_other])


PARTS = ("crossbeam", "leg")


def _shear_modulus(p: BogieParams) -> float:
    return p.axle_youngs_modulus / (2 * (1 + p.axle_poisson_ratio))


def _solid_circle(p: BogieParams) -> Section:
    """The generic axle: mass, rotary inertia, EA, GA and GJ of the solid circle of
    ``axle_diameter``; EI = ``axle_bending_stiffness`` when given (the equivalent EI of a
    cranked axlebridge, whose wheel-camber compliance a solid straight bar of the same mass
    does not have), else E I of the circle; EI scaled by ``axle_stiffness_scale``."""
    d = p.axle_diameter
    area = math.pi * d**2 / 4
    second = math.pi * d**4 / 64
    bending = p.axle_stiffness_scale * (p.axle_bending_stiffness or p.axle_youngs_modulus * second)
    rho = p.axle_density
    return Section(mass_per_length=rho * area, EA=p.axle_youngs_modulus * area,
                   GA_shear=p.axle_shear_factor * _shear_modulus(p) * area,
                   GJ=_shear_modulus(p) * 2 * second, EI=bending, EI_other=bending,
                   inertia=(rho * 2 * second, rho * second, rho * second))


def _given_section(p: BogieParams, bending: tuple[float, float], mass_per_length: float) -> Section:
    """A section from its two EI (before the scale) and its mass per length: steel area
    A = m'/ρ (EA = E A, k_s G A), second moments I_k = EI_k / E (rotary inertia ρ I_k,
    polar ρ (I_1 + I_2)), GJ = G (I_1 + I_2) - the polar moment, exact for a circle or a
    ring and 25 % above a thin-walled square box's; torsion hardly enters: the hubs turn
    freely on their stubs."""
    E, rho = p.axle_youngs_modulus, p.axle_density
    area = mass_per_length / rho
    i1, i2 = (b / E for b in bending)
    s = p.axle_stiffness_scale
    return Section(mass_per_length=mass_per_length, EA=E * area,
                   GA_shear=p.axle_shear_factor * _shear_modulus(p) * area,
                   GJ=_shear_modulus(p) * (i1 + i2), EI=s * bending[0], EI_other=s * bending[1],
                   inertia=(rho * (i1 + i2), rho * i1, rho * i2))


def _crossbeam_bending(p: BogieParams) -> tuple[float, float]:
    """EI pair of the crossbeam before the scale [N m²]."""
    if p.crossbeam_bending_stiffness:
        return tuple(p.crossbeam_bending_stiffness)  # type: ignore[return-value]
    d = p.axle_diameter
    b = p.axle_bending_stiffness or p.axle_youngs_modulus * math.pi * d**4 / 64
    return (b, b)


def section_of(p: BogieParams, part: str) -> Section:
    """Section of a part of the axlebridge: "crossbeam" (the straight axle, or a portal
    axle's crossbeam) or "leg" (a portal axle's legs and stub axles).  Without the part's
    keys: the solid circle of the generic axle (crossbeam) or the crossbeam's (legs)."""
    if part not in PARTS:
        raise ValueError(f"axle part must be one of {', '.join(PARTS)}, got {part!r}")
    if part == "leg":
        if not (p.leg_bending_stiffness or p.leg_mass_per_length):
            return section_of(p, "crossbeam")
        bending = tuple(p.leg_bending_stiffness) or _crossbeam_bending(p)
        return _given_section(p, bending, p.leg_mass_per_length_used)  # type: ignore[arg-type]
    if not (p.crossbeam_bending_stiffness or p.crossbeam_mass_per_length):
        return _solid_circle(p)
    return _given_section(p, _crossbeam_bending(p), p.crossbeam_mass_per_length_used)


def section_properties(p: BogieParams) -> Section:
    """The crossbeam's section (the whole axle's when it is straight)."""
    return section_of(p, "crossbeam")


def beam_section(sec: Section, damping_time: float = 0.0) -> exu.BeamSection:
    """Exudyn section data (stiffness, damping t K - which the element ignores, see
    ``SECTION_DAMPING_APPLIED`` -, rotary inertia, mass per length)."""
    out = exu.BeamSection()
    out.massPerLength = sec.mass_per_length
    out.stiffnessMatrix = sec.stiffness()
    out.dampingMatrix = damping_time * sec.stiffness()
    out.inertia = np.diag(sec.inertia)
    return out


def free_free_bending_frequency(p: BogieParams) -> float:
    """Euler-Bernoulli first free-free bending frequency [Hz] of the bare straight axle."""
    s = section_properties(p)
    L = p.wheel_spacing
    return BETA1_FREE_FREE**2 / (2 * math.pi * L**2) * math.sqrt(s.EI / s.mass_per_length)


# Leg nodes (geometrically exact only): node x along the element from its first to its
# second node, as Exudyn's element needs (its strains are measured along the nodes' x), y =
# -vehicle x as on the crossbeam.  The right leg runs down from the hub (Rx(-pi/2) Rz(pi/2):
# x = global -z), the left leg up to the hub (Rx(pi/2) Rz(pi/2): x = +z); both keep the
# second Tait-Bryan angle away from +-pi/2 when the axle yaws.
LEG_DOWN_ANGLES = (-0.5 * math.pi, 0.0, 0.5 * math.pi)
LEG_UP_ANGLES = (0.5 * math.pi, 0.0, 0.5 * math.pi)
# Elements per leg and per stub axle.  Geometrically exact elements have constant strain:
# a leg under the wheel's lateral force carries the moment F z, linear along it, and four
# elements put its tip compliance within 0.3 % of Timoshenko's closed form (two: 1.2 %;
# tests/test_bogie_portal.py).  The floating frame's Timoshenko element is exact for end
# loads, so one element per leg and stub (half its mass lumped at each end): measured on the
# calibrated bogie, two leg elements instead of one move its modes by < 0.01 % and cost 5 %
# more CPU per simulated second (benchmarks/bench_curve_entry.py --baseline).
LEG_ELEMENTS = {"geometrically_exact": 4, "floating_frame": 1}
STUB_ELEMENTS = {"geometrically_exact": 2, "floating_frame": 1}


@dataclass
class Axlebridge:
    """Handles of one axle.

    ``nodes`` / ``node_y`` / ``node_z``: the crossbeam's nodes (right to left), their lateral
    positions and height [m]; ``ends``: the (right, left) hub nodes with their node
    rotations ``end_rotation``; ``line``: every node from the right hub to the left hub;
    ``elements``: the geometrically exact beam elements, or the lumped-mass bodies of a
    floating-frame axle; ``elastic``: the compiled forces over the nodes of ``line``
    (:class:`~.axle_kernel.FloatingFrameAxle`, added by the model to its compiled forces) -
    a floating-frame axle's elasticity and damping, a geometrically exact axle's damping
    (None when undamped).
    """

    nodes: list[int]
    elements: list[int]
    node_y: np.ndarray
    node_z: float
    ends: tuple[int, int]
    end_rotation: np.ndarray
    line: list[int]
    elastic: FloatingFrameAxle | None = None

    def node_at(self, y: float) -> int:
        """The crossbeam node closest to the lateral position ``y`` [m] (axle frame)."""
        return self.nodes[int(np.argmin(np.abs(self.node_y - y)))]


def _beam_nodes(mbs, points, angles, speed: float) -> list[int]:
    return [mbs.AddNode(eu.NodeRigidBodyRxyz(
        referenceCoordinates=[float(c) for c in pt] + list(angles),
        initialVelocities=[float(speed), 0.0, 0.0, 0.0, 0.0, 0.0])) for pt in points]


def _gravity_load(mbs, body: int, gravity: float) -> None:
    if gravity:
        marker = mbs.AddMarker(eu.MarkerBodyMass(bodyNumber=body))
        mbs.AddLoad(eu.LoadMassProportional(markerNumber=marker, loadVector=[0.0, 0.0, -gravity]))


def _beam_elements(mbs, nodes, lengths, sec: Section, gravity: float) -> list[int]:
    """Geometrically exact elements between consecutive ``nodes``."""
    bs = beam_section(sec)
    elements = []
    for a, b, length in zip(nodes[:-1], nodes[1:], lengths, strict=True):
        elements.append(mbs.AddObject(eu.ObjectBeamGeometricallyExact(
            nodeNumbers=[a, b], length=float(length), sectionData=bs)))
        _gravity_load(mbs, elements[-1], gravity)
    return elements


def _rigid_corner(mbs, node_a: int, rot_a, node_b: int, rot_b) -> int:
    """Join two nodes at the same point rigidly (all six relative motions constrained)."""
    ma = mbs.AddMarker(eu.MarkerNodeRigid(nodeNumber=node_a,
                                          localHT=exu.HT(rotation=np.asarray(rot_a).T,
                                                         translation=[0.0, 0.0, 0.0])))
    mb = mbs.AddMarker(eu.MarkerNodeRigid(nodeNumber=node_b,
                                          localHT=exu.HT(rotation=np.asarray(rot_b).T,
                                                         translation=[0.0, 0.0, 0.0])))
    return mbs.AddObject(eu.ObjectJointGeneric(markerNumbers=[ma, mb],
                                               constrainedAxes=[1, 1, 1, 1, 1, 1]))


# Exudyn 1.13.6's ObjectBeamGeometricallyExact does not use BeamSection.dampingMatrix (its
# section setter copies only the stiffness diagonal, the inertia and the mass per length;
# measured: a free-free bending vibration does not decay, the linearised damping is zero).
# So the damping D = t K of ``axle_damping_time`` is applied by compiled forces (module
# docstring), as the floating-frame axle applies it.  tests/test_bogie_beam.py
# fails when a new Exudyn starts damping the element (the damping would then count twice).
SECTION_DAMPING_APPLIED = False
MESHES = ("uniform", "attachments")
AXLE_MODELS = ("geometrically_exact", "floating_frame")


def crossbeam_stations(p: BogieParams, mesh: str = "uniform") -> np.ndarray:
    """Lateral node positions [m] of the crossbeam, right to left.

    Straight axle - "uniform": ``axle_elements`` equal elements.  "attachments": nodes where
    something is attached or reported - the hubs, the primary springs (at the uniform
    mesh's node nearest ``primary_offset``, so that both meshes carry the springs at the
    same points) and mid-span - plus one node halfway between each primary and mid-span:
    6 elements.  The crossbeam carries no load between its attachments but its own weight
    and inertia, so its bending moment is piecewise linear: a linear (SE(3)) element is
    exact for the constant moment of the overhang's end load only, and a wheel's lateral
    force (a moment at one end of the span between the primaries) bends that span with a
    linear moment, hence two elements per half-span.  Measured against the uniform
    8-element mesh (linearised 0.5 s into the R = 25 m curve, generic bogie): in-phase axle
    mode 47.052 vs 47.036 Hz, growth -1.904 vs -1.903 1/s; rim-lateral mode 123.06 vs
    122.87 Hz (one element per half-span: 47.18 Hz and 124.0 Hz with 27 % more rim
    damping).  What the coarser mesh loses is the distribution of the beam's own mass: its
    ~210 Hz free-free bending mode.

    Portal axle (crossbeam between the legs at ±``crossbeam_length``/2): the primaries sit
    exactly at ±``primary_offset``; "attachments" = legs, primaries, mid-span and halfway
    between primary and mid-span; "uniform" (the reference) halves every one of these
    elements.
    """
    if mesh not in MESHES:
        raise ValueError(f"axle mesh must be one of {', '.join(MESHES)}, got {mesh!r}")
    half = 0.5 * p.crossbeam_length
    if p.axle_drop > 0.0:
        a = p.primary_offset
        stations = np.unique(np.round([-half, -a, -0.5 * a, 0.0, 0.5 * a, a, half], 12))
        if mesh == "attachments":
            return stations
        mids = 0.5 * (stations[:-1] + stations[1:])
        return np.sort(np.concatenate([stations, mids]))
    uniform = np.linspace(-half, half, p.axle_elements + 1)
    if mesh == "uniform":
        return uniform
    primary = float(uniform[np.argmin(np.abs(uniform - p.primary_offset))])
    return np.unique(np.array([-half, -primary, -0.5 * primary, 0.0, 0.5 * primary, primary,
                               half]))


def build_axlebridge(mbs, p: BogieParams, centre, speed: float,
                     gravity: float = GRAVITY, mesh: str = "uniform",
                     model: str = "geometrically_exact") -> Axlebridge:
    """Add the axle centred at ``centre`` (global, hub height, m), moving at ``speed`` [m/s].

    Straight (``axle_drop`` = 0) or portal (module docstring).  ``mesh``: the crossbeam's
    nodes (:func:`crossbeam_stations`).  ``model``: "geometrically_exact" (Exudyn's SE(3)
    beam elements with damping connectors) or "floating_frame" (lumped masses and the
    compiled Timoshenko elasticity of :mod:`.axle_kernel`).
    """
    if model not in AXLE_MODELS:
        raise ValueError(f"axle model must be one of {', '.join(AXLE_MODELS)}, got {model!r}")
    geometry = _Geometry(p, centre, mesh, model)
    if model == "floating_frame":
        return _floating_frame(mbs, p, geometry, speed, gravity)
    return _geometrically_exact(mbs, p, geometry, speed, gravity)


@dataclass(eq=False)
class _Part:
    """A run of nodes of one part: positions (global, in element order), the part's
    section and, for the geometrically exact model, the node angles."""

    points: np.ndarray
    section: Section
    angles: tuple[float, float, float]


class _Geometry:
    """Node positions of the axle's parts in the order of its line (right hub to left hub).

    ``parts``: the right stub (hub -> leg top), the right leg (top -> corner), the crossbeam
    (right corner -> left corner), the left leg (corner -> top) and the left stub (leg top
    -> hub), those that exist; consecutive parts share their end point.
    """

    def __init__(self, p: BogieParams, centre, mesh: str, model: str) -> None:
        x, y0, z0 = (float(c) for c in centre)
        self.ys = crossbeam_stations(p, mesh)
        self.zc = z0 - p.axle_drop
        cross = section_of(p, "crossbeam")
        self.cross = _Part(np.array([(x, y0 + y, self.zc) for y in self.ys]), cross, NODE_ANGLES)
        self.parts: list[_Part] = [self.cross]
        if p.axle_drop == 0.0:
            return
        leg = section_of(p, "leg")
        zs = np.linspace(z0, self.zc, LEG_ELEMENTS[model] + 1)
        half_c, half_w = 0.5 * p.crossbeam_length, 0.5 * p.wheel_spacing
        right_leg = _Part(np.array([(x, y0 - half_c, z) for z in zs]), leg, LEG_DOWN_ANGLES)
        left_leg = _Part(np.array([(x, y0 + half_c, z) for z in zs[::-1]]), leg, LEG_UP_ANGLES)
        self.parts = [right_leg, self.cross, left_leg]
        if p.leg_inset > 0.0:
            ys = np.linspace(half_w, half_c, STUB_ELEMENTS[model] + 1)
            right = _Part(np.array([(x, y0 - y, z0) for y in ys]), leg, NODE_ANGLES)
            left = _Part(np.array([(x, y0 + y, z0) for y in ys[::-1]]), leg, NODE_ANGLES)
            self.parts = [right] + self.parts + [left]

    def chain(self) -> tuple[np.ndarray, list[Section], int]:
        """(positions of the line's nodes (n, 3), the section of each of the n - 1
        elements, index of the crossbeam's mid-span node)."""
        points, sections = [self.parts[0].points[0]], []
        mid = None
        for part in self.parts:
            for pt in part.points[1:]:
                points.append(pt)
                sections.append(part.section)
            if part is self.cross:
                mid = len(points) - len(part.points) + int(np.argmin(np.abs(self.ys)))
        return np.array(points), sections, int(mid)  # type: ignore[arg-type]


def _element_axes(direction: np.ndarray) -> np.ndarray:
    """Columns: the element's local x (along it), y = -vehicle x, z = x × y (global)."""
    ex = direction / np.linalg.norm(direction)
    ey = np.array([-1.0, 0.0, 0.0])
    return np.column_stack([ex, ey, np.cross(ex, ey)])


def _geometrically_exact(mbs, p: BogieParams, g: _Geometry, speed: float,
                         gravity: float) -> Axlebridge:
    """Exudyn beam elements per part; parts meeting at a corner or a leg top joined
    rigidly (their nodes' axes differ); the damping D = t K of the elements' linearised
    stiffness by the compiled floating-frame forces over the line's nodes."""
    handles, elements = [], []
    for part in g.parts:
        nodes = _beam_nodes(mbs, part.points, part.angles, speed)
        lengths = np.linalg.norm(np.diff(part.points, axis=0), axis=1)
        elements += _beam_elements(mbs, nodes, lengths, part.section, gravity)
        handles.append((nodes, part))
    for (na, pa), (nb, pb) in zip(handles[:-1], handles[1:], strict=True):
        _rigid_corner(mbs, na[-1], _rotation(pa.angles), nb[0], _rotation(pb.angles))
    cross = next(nodes for nodes, part in handles if part is g.cross)
    line = list(handles[0][0])
    for nodes, _ in handles[1:]:
        line += nodes[1:]  # the previous part's end node stands for the rigid joint
    elastic = None
    if p.axle_damping_time > 0.0:
        points, sections, mid = g.chain()
        axes = [_element_axes(b - a) for a, b in zip(points[:-1], points[1:], strict=True)]
        Kd = assemble_chain_stiffness(points, axes, sections, constant_strain_element)
        reference = np.array([mbs.GetNode(n)["referenceCoordinates"] for n in line])
        elastic = FloatingFrameAxle(reference, mid, np.zeros_like(Kd), p.axle_damping_time,
                                    damping_stiffness=Kd)
    return Axlebridge(cross, elements, g.ys, g.zc, (line[0], line[-1]),
                      _rotation(g.parts[0].angles), line, elastic)


def _rotation(angles) -> np.ndarray:
    """Rotation matrix Rx(a) Ry(b) Rz(c) of a node's reference angles."""
    return np.asarray(RotXYZ2RotationMatrix(list(angles)))


def _floating_frame(mbs, p: BogieParams, g: _Geometry, speed: float,
                    gravity: float) -> Axlebridge:
    """One node per station (corners shared, all with Rz(π/2)), HRZ-lumped masses and the
    compiled Timoshenko elasticity in the frame of the crossbeam's mid-span node."""
    points, sections, mid = g.chain()
    nodes = _beam_nodes(mbs, points, NODE_ANGLES, speed)
    axes = [_element_axes(b - a) for a, b in zip(points[:-1], points[1:], strict=True)]
    bodies = _lumped_masses(mbs, nodes, points, axes, sections, gravity)
    K = assemble_chain_stiffness(points, axes, sections)
    reference = np.array([mbs.GetNode(n)["referenceCoordinates"] for n in nodes])
    elastic = FloatingFrameAxle(reference, mid, K, p.axle_damping_time)
    before = next(i for i, part in enumerate(g.parts) if part is g.cross)
    start = sum(len(part.points) - 1 for part in g.parts[:before])
    cross = nodes[start:start + len(g.ys)]
    return Axlebridge(cross, bodies, g.ys, g.zc, (nodes[0], nodes[-1]), NODE_ROTATION, nodes,
                      elastic)


def _lumped_masses(mbs, nodes, points, axes, sections, gravity: float) -> list[int]:
    """Rigid bodies on the floating-frame axle's nodes: the elements' masses lumped by the
    HRZ scheme (Hinton, Rock & Zienkiewicz, Earthq. Eng. Struct. Dyn. 4, 1976): each element
    gives half its mass ρA L to each node and, about its two bending axes, the diagonal
    rotational term of its consistent (Euler-Bernoulli) mass matrix scaled by the same
    ratio, ρA L³/78, plus half its rotary inertia ρ I L; about its own axis half of ρ J L.
    The nodes' inertia tensors are summed in global axes and given in the node frame."""
    mass = np.zeros(len(nodes))
    inertia = np.zeros((len(nodes), 3, 3))
    for i, (R, sec) in enumerate(zip(axes, sections, strict=True)):
        L = float(np.linalg.norm(points[i + 1] - points[i]))
        polar, iy, iz = sec.inertia
        m = sec.mass_per_length
        local = np.diag([0.5 * polar * L, m * L**3 / 78.0 + 0.5 * iy * L,
                         m * L**3 / 78.0 + 0.5 * iz * L])
        for k in (i, i + 1):
            mass[k] += 0.5 * m * L
            inertia[k] += R @ local @ R.T
    bodies = []
    for node, m, J in zip(nodes, mass, inertia, strict=True):
        Jn = NODE_ROTATION.T @ J @ NODE_ROTATION
        body = mbs.AddObject(eu.ObjectRigidBody(
            nodeNumber=node, mass=float(m),
            inertia=[float(Jn[0, 0]), float(Jn[1, 1]), float(Jn[2, 2]), float(Jn[1, 2]),
                     float(Jn[0, 2]), float(Jn[0, 1])]))
        _gravity_load(mbs, body, gravity)
        bodies.append(body)
    return bodies
