"""The bogie model linearised about a state: M, D, K and the maps of its named points.

Exudyn's ``ComputeLinearizedSystem`` differentiates the model's residual about the state
(the wheel-rail contact forces with their creep damping by the compiled central differences
of :mod:`.contact_kernel`) and projects M, D, K into the null space of the constraints,
q = N z (N: ``basis``, n_full x m); the linear system is

    M z̈ + D ż + K z = Σ_i b_i f_i,   y_j = c_j z  (displacements),  ẏ_j = c_j ż  (velocities).

Named points (:func:`contact_rows`): for every wheel ``w`` the track-lateral displacement of
the bottom point of its rim, at the contact, u_R = t_y·δx_rim + r0 t_x·δθ_rim, and of its hub,
u_A likewise (t_x, t_y the track's tangent and lateral unit vectors at the rim centre's
projection; a rotation θ about the tangent moves the bottom of the wheel by r0 θ to the
left; spec eqs. (1)-(2): y_R and y_A of the minimal model).  Outputs
``rim_contact_lateral.<w>`` and ``hub_contact_lateral.<w>`` are these rows c [m per z]; the
input ``lateral_force.<w>`` is a track-lateral force [N] on the rim at its contact point,
whose generalised force is b = cᵀ (virtual work f δu_R = f c δz): input and output are
collocated, so c (K − ω² M + jωD)⁻¹ b is the driving-point receptance there.

Optional removals (for the reduction and the damping budget, :mod:`.reduce`,
:mod:`.crosscheck`): ``frozen_velocity`` wheels' contacts see their rim's velocity fixed at
the state (no creep damping), ``frozen_pose`` wheels' their pose as well (no contact
stiffness), ``undamped`` bushings have their damping matrix zeroed.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from trambogie.params import ParameterError
import scipy.linalg as sla
from threadpoolctl import threadpool_limits

from trambogie.bogie.bodies import rotation_map
from trambogie.reduction import SecondOrderSystem

MAX_REPORTED_HZ = 400.0
ZERO_MODE_HZ = 1e-2  # |λ| / 2π below this: a zero eigenvalue (free spin angles), not a mode


@dataclass
class LinearSystem:
    """M z̈ + D ż + K z = Σ b_i f_i, y_j = c_j z about a state of the bogie model (module
    docstring; SI units, z the constraint null-space coordinates, q = basis z).

    Attributes
    ----------
    M, D, K : (m, m) mass, damping and stiffness matrices.
    basis : (n_full, m) the constraint null space N (q = N z).
    coordinate_labels : (n_full,) "<body> <coordinate>" of each ODE2 coordinate q.
    inputs : {name: b (m,)} generalised force per unit force at a named point.
    outputs : {name: c (m,)} displacement of a named point per unit z (its velocity: c ż).
    time, track_s : the state's time [s] and the traction body's arc length [m].
    settings : the Exudyn ``SimulationSettings`` of the linearisation (for a further
        ``ComputeLinearizedSystem`` at the same state, e.g. the unprojected mass matrix).
    """

    M: np.ndarray
    D: np.ndarray
    K: np.ndarray
    basis: np.ndarray
    coordinate_labels: tuple[str, ...]
    inputs: dict[str, np.ndarray]
    outputs: dict[str, np.ndarray]
    time: float
    track_s: float
    settings: Any = field(default=None, repr=False)

    @property
    def size(self) -> int:
        return self.M.shape[0]

    @property
    def labels(self) -> tuple[str, ...]:
        """(m,) for each z: the label of the full coordinate it moves most (the null space
        of the traction body's constraints is mostly a selection of coordinates)."""
        return tuple(self.coordinate_labels[int(k)] for k in np.argmax(np.abs(self.basis), axis=0))

    def second_order(self, input: str, output: str) -> SecondOrderSystem:
        """The single-input single-output system from ``input`` to ``output``."""
        return SecondOrderSystem(self.M, self.D, self.K, self.inputs[input], self.outputs[output])

    def state_space(self, inputs: Iterable[str], outputs: Iterable[str]
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[str]]:
        """(A, B, C, output names) of ẋ = A x + B f, y = C x, x = [z, ż]: each output's
        displacement ``<name>`` and velocity ``<name>_velocity`` [m, m/s]."""
        m = self.size
        A = np.block([[np.zeros((m, m)), np.eye(m)],
                      [-np.linalg.solve(self.M, self.K), -np.linalg.solve(self.M, self.D)]])
        b = np.column_stack([self.inputs[name] for name in inputs])
        B = np.vstack([np.zeros_like(b), np.linalg.solve(self.M, b)])
        rows, names = [], []
        for name in outputs:
            c = self.outputs[name]
            rows += [np.concatenate([c, np.zeros(m)]), np.concatenate([np.zeros(m), c])]
            names += [name, f"{name}_velocity"]
        return A, B, np.vstack(rows), names

    def modes(self, f_lo: float = 0.0, f_hi: float = MAX_REPORTED_HZ
              ) -> list[tuple[complex, np.ndarray]]:
        """(λ, mass-normalised z, zᴴ M z = 1) of the oscillatory modes (Im λ > 0) with
        f_lo <= Im λ / 2π <= f_hi [Hz], by increasing frequency; eigenvalues with
        |λ| < 2π ZERO_MODE_HZ are the rigid-body coordinates' zero eigenvalues (free spin
        angles), which the eigensolver returns as round-off pairs, not modes."""
        M, K, D = self.M, self.K, self.D
        m = M.shape[0]
        # One BLAS thread: the dense eigensolver of a few hundred unknowns takes ~40 ms on
        # one thread and 0.7-2.4 s CPU (4-13 s wall) on OpenBLAS's two threads when the
        # cores are shared (measured on the 2-core CI machine).
        with threadpool_limits(1):
            lam, vec = _eigen(M, D, K)
            keep = [k for k in np.argsort(lam.imag)
                    if np.isfinite(lam[k]) and abs(lam[k]) >= 2 * math.pi * ZERO_MODE_HZ
                    and lam[k].imag > 0 and f_lo <= lam[k].imag / (2 * math.pi) <= f_hi]
            z = vec[:m, keep]
            modal_mass = np.abs(np.real(np.einsum("ij,ik,kj->j", np.conj(z), M, z)))
        z = z / np.sqrt(modal_mass)
        return [(complex(lam[k]), z[:, j]) for j, k in enumerate(keep)]


def _eigen(M: np.ndarray, D: np.ndarray, K: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues and vectors ([z; λ z]) of M z̈ + D ż + K z = 0.

    With a regular M the standard problem of A = [[0, I], [-M⁻¹K, -M⁻¹D]] (what every
    model without massless coordinates uses); with a singular M - massless internal nodes,
    e.g. the stroke of a ``spring_damper_series`` - the generalised problem A x = λ B x with
    A = [[0, I], [-K, -D]], B = [[I, 0], [0, M]], whose massless directions come out as
    infinite eigenvalues (dropped by the caller: they are first-order states, not modes).
    """
    m = M.shape[0]
    try:
        A = np.block([[np.zeros((m, m)), np.eye(m)],
                      [-np.linalg.solve(M, K), -np.linalg.solve(M, D)]])
    except np.linalg.LinAlgError:
        A = np.block([[np.zeros((m, m)), np.eye(m)], [-K, -D]])
        B = np.block([[np.eye(m), np.zeros((m, m))], [np.zeros((m, m)), M]])
        return sla.eig(A, B)
    return sla.eig(A)


def inner_leading_wheel(model) -> str:
    """Name of the leading axle's wheel on the inner (curve) side of ``model``'s track."""
    roles = getattr(model, "roles", None)
    if roles and "inner_leading_wheel" in roles:
        return roles["inner_leading_wheel"]
    return f"leading_{model.track.inner_side}"


def linearise(model, state=None, *, frozen_velocity: Iterable[str] = (),
              frozen_pose: Iterable[str] = (), undamped: Iterable[str] = ()) -> LinearSystem:
    """The :class:`LinearSystem` of ``model`` about ``state`` (a
    :class:`~.simulation.State`; default: the current state), which becomes the model's
    current and initial state.

    ``frozen_velocity`` / ``frozen_pose``: wheel names whose contact's velocity / pose
    dependence is removed; ``undamped``: bushing names whose damping is zeroed (module
    docstring).
    """
    sim = model.simulation
    if state is not None:
        sim.set_state(state)
    sim.continue_from_current()
    settings = model.solver.exudyn(model.time, model.time)
    with _removed(model, frozen_velocity, frozen_pose, undamped):
        with threadpool_limits(1):  # see LinearSystem.modes
            M, K, D, _, N = model.mbs.ComputeLinearizedSystem(
                settings, projectIntoConstraintNullspace=True,
                returnConstraintJacobian=True, returnConstraintNullspace=True)
    M, K, D, N = (np.asarray(x) for x in (M, K, D, N))
    basis = N.T if N.shape[0] == M.shape[0] else N  # (n_full, m)
    inputs, outputs = {}, {}
    for wheel, (row_hub, row_rim) in contact_rows(model).items():
        outputs[f"rim_contact_lateral.{wheel}"] = row_rim @ basis
        outputs[f"hub_contact_lateral.{wheel}"] = row_hub @ basis
        inputs[f"lateral_force.{wheel}"] = outputs[f"rim_contact_lateral.{wheel}"]
    labels = sim.coordinate_labels()
    names = tuple(labels.get(i, f"coordinate {i}") for i in range(basis.shape[0]))
    return LinearSystem(M, D, K, basis, names, inputs, outputs, float(model.time),
                        float(model.track_s()), settings)


@contextlib.contextmanager
def _removed(model, frozen_velocity: Iterable[str], frozen_pose: Iterable[str],
             undamped: Iterable[str]) -> Iterator[None]:
    """The model with the named contacts frozen and bushings undamped, restored after."""
    h, mbs = model.h, model.mbs
    frozen_velocity, frozen_pose = list(frozen_velocity), list(frozen_pose)
    saved = {}
    try:
        for wheel in set(frozen_velocity) | set(frozen_pose):
            pos, rot, v, w = model.node_pose(h.wheels[wheel].rim_node)
            if wheel in frozen_velocity:
                h.contacts[wheel].frozen_velocity = (tuple(map(float, v)), tuple(map(float, w)))
            if wheel in frozen_pose:
                h.contacts[wheel].frozen_pose = (tuple(map(float, pos)), tuple(map(float, rot[:, 1])))
        for name in undamped:
            obj = mbs.GetObjectNumber(name)
            if mbs.GetObjectParameter(obj, "springForceTorqueUserFunction") != 0:
                # a template's own force law (e.g. nonlinear_bushing) holds its damping: zeroing
                # the connector's matrix would leave it acting, a silently wrong budget
                raise ParameterError(
                    f"damping budget: element {name!r} has its own force law (a user function); "
                    "its damping cannot be taken out of the linearisation - leave --budget off "
                    "or use the linear bushing there")
            saved[obj] = np.asarray(mbs.GetObjectParameter(obj, "damping"))
            mbs.SetObjectParameter(obj, "damping", np.zeros_like(saved[obj]))
        yield
    finally:
        for wheel in set(frozen_velocity) | set(frozen_pose):
            h.contacts[wheel].frozen_velocity = h.contacts[wheel].frozen_pose = None
        for obj, damping in saved.items():
            mbs.SetObjectParameter(obj, "damping", damping)


def contact_rows(model) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """{wheel: (hub row, rim row)}: the track-lateral displacement of the hub's and the
    rim's bottom point per δq (full ODE2 coordinates; module docstring)."""
    out = {}
    for name, wheel in model.h.wheels.items():
        centre = model.node_pose(wheel.rim_node)[0]
        _, _, psi = model.track.project(float(centre[0]), float(centre[1]))
        out[name] = (_contact_lateral_row(model, wheel.hub_node, psi),
                     _contact_lateral_row(model, wheel.rim_node, psi))
    return out


def _contact_lateral_row(model, node: int, psi: float) -> np.ndarray:
    """Row vector: track-lateral displacement of the wheel's bottom point per δq (full q)."""
    mbs = model.mbs
    n = mbs.systemData.ODE2Size()
    idx = mbs.GetNodeODE2Index(node)
    row = np.zeros(n)
    ty = np.array([-math.sin(psi), math.cos(psi), 0.0])
    tx = np.array([math.cos(psi), math.sin(psi), 0.0])
    row[idx:idx + 3] = ty
    nd = mbs.GetNode(node)
    n_rot = 4 if nd["nodeType"] == "RigidBodyEP" else 3
    q = mbs.systemData.GetODE2Coordinates()
    rotation = q[idx + 3: idx + 3 + n_rot] + np.asarray(nd["referenceCoordinates"][3:3 + n_rot])
    dtheta_global = rotation_map(nd["nodeType"], rotation)  # 3 x n_rot
    row[idx + 3: idx + 3 + n_rot] = model.params.wheel_radius * (tx @ dtheta_global)
    return row


__all__ = ["LinearSystem", "contact_rows", "inner_leading_wheel", "linearise"]
