"""The axlebridge as linear Timoshenko beams in a floating frame (compiled forces).

An alternative to the geometrically exact beam elements of :mod:`.axlebridge` for the fast
solver preset: the same nodes (``NodeRigidBodyRxyz``), the beam's mass lumped at them
(rigid bodies), and its elasticity as linear Timoshenko elements in a frame that moves with
the axle.  The axle rotates by up to 1.3 rad in a curve but deforms by fractions of a
millimetre, so linear elasticity relative to a floating frame is exact to first order in
the deformation (the floating frame of reference idea, e.g. Shabana, *Dynamics of
Multibody Systems*, ch. 5), and its forces are a few hundred flops per axle in compiled
code instead of the ~6 µs per geometrically exact element and residual of Exudyn's SE(3)
beam (measured).

Kinematics, with the frame F at the middle node f (R_F = R_f R_f0ᵀ, origin p_f):

    u_i = R_Fᵀ (p_i - p_f) - (X_i - X_f),     θ_i = vee(R_Fᵀ R_i R_i0ᵀ)     (i ≠ f)

(X, R_0: reference positions and rotations; vee the axial vector of the antisymmetric part,
exact to first order).  With d = (u_i, θ_i) the elastic energy is ½ dᵀ K d, K the free-free
stiffness of the elements with the frame node's rows removed (it is the rigid reference),
and the generalized forces are Q = -Tᵀ (K d + D ḋ), ḋ = T q̇, with T = ∂d/∂q to first order:

    ∂u_i/∂p_i = R_Fᵀ,  ∂u_i/∂p_f = -R_Fᵀ,  ∂u_i/∂θ_f = R_Fᵀ [p_i - p_f]ₓ G_f,
    ∂θ_i/∂θ_i = R_Fᵀ G_i,  ∂θ_i/∂θ_f = -R_Fᵀ G_f

(G the Tait-Bryan angular-velocity matrix, ω = G θ̇).  The Jacobian is Tᵀ K T and
Tᵀ D T; the geometric terms left out are of the order of the internal forces over the
element length (~1e5 N/m against bending stiffnesses of 1e7-1e10 N/m).

The axle may be straight or a portal (legs, stubs and crossbeam, each element with its own
axes and section): K is assembled in global axes, and the node rotations θ_i are global
rotation vectors relative to each node's reference, so the nodes' own frames do not enter.

Both axle models have K = α S and D = t S (floating frame: S = K, α = 1; the geometrically
exact axle's damping: α = 0), so the forces are one product S (α d + t ḋ), taken over S's
compressed rows: a chain couples each node with its neighbours only (measured on the
calibrated portal bogie's two 11-node axles: 16.8 µs per call with two dense products,
6.9 µs with one sparse one).

Element stiffness: the exact 12×12 matrix of a prismatic shear-deformable (Timoshenko)
element (Przemieniecki, *Theory of Matrix Structural Analysis*, 1968, sec. 5.6) with
Φ = 12 EI / (k G A L²), exact for end loads, so the beam's static compliance between its
attachments does not depend on the mesh; D = t K (``axle_damping_time``; the geometrically
exact axle gets the same through connectors, :mod:`.axlebridge`).  The masses are lumped on
the nodes by the HRZ scheme (:func:`trambogie.bogie.axlebridge._lumped_masses`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

NODE_COORDINATES = 6


def timoshenko_element(length: float, EA: float, GAy: float, GAz: float, GJ: float,
                       EIy: float, EIz: float) -> np.ndarray:
    """Stiffness (12, 12) of a prismatic Timoshenko element along its local x axis.

    DOF order per node (u, v, w, θx, θy, θz); bending in x-y (v, θz) uses EIz and GAy,
    in x-z (w, θy) EIy and GAz [N, N m²].
    """
    L = length
    k = np.zeros((12, 12))
    for a, b, val in ((0, 0, EA / L), (3, 3, GJ / L)):
        k[a, b] = k[a + 6, b + 6] = val
        k[a, b + 6] = k[a + 6, b] = -val
    for v, th, EI, GA, sign in ((1, 5, EIz, GAy, 1.0), (2, 4, EIy, GAz, -1.0)):
        phi = 12.0 * EI / (GA * L * L)
        c = EI / (L**3 * (1.0 + phi))
        dofs = (v, th, v + 6, th + 6)
        block = c * np.array([
            [12.0, 6 * L * sign, -12.0, 6 * L * sign],
            [6 * L * sign, (4 + phi) * L * L, -6 * L * sign, (2 - phi) * L * L],
            [-12.0, -6 * L * sign, 12.0, -6 * L * sign],
            [6 * L * sign, (2 - phi) * L * L, -6 * L * sign, (4 + phi) * L * L]])
        for r, dr in enumerate(dofs):
            for s, ds in enumerate(dofs):
                k[dr, ds] = block[r, s]
    return k


def constant_strain_element(length: float, EA: float, GAy: float, GAz: float, GJ: float,
                            EIy: float, EIz: float) -> np.ndarray:
    """Stiffness (12, 12) of Exudyn's geometrically exact (SE(3)) element linearised about its
    straight, unstressed reference: strains constant along the element,
    ε = Δu/L, γ_y = Δv/L - θ̄_z, γ_z = Δw/L + θ̄_y, κ = Δθ/L (θ̄ the mean of the end
    rotations), energy ½ L Σ C_k e_k²: a one-point-integrated Timoshenko element.  Same DOF
    order and section arguments as :func:`timoshenko_element` (checked against Exudyn's
    linearisation in tests/test_bogie_beam.py)."""
    L = length
    rows = []  # (section stiffness, strain row B (12,))
    for a, C in ((0, EA), (3, GJ), (4, EIy), (5, EIz)):
        B = np.zeros(12)
        B[a], B[a + 6] = -1.0 / L, 1.0 / L
        rows.append((C, B))
    for v, th, GA, sign in ((1, 5, GAy, -1.0), (2, 4, GAz, 1.0)):
        B = np.zeros(12)
        B[v], B[v + 6] = -1.0 / L, 1.0 / L
        B[th] = B[th + 6] = 0.5 * sign
        rows.append((GA, B))
    return sum(L * C * np.outer(B, B) for C, B in rows)


def assemble_chain_stiffness(positions: np.ndarray, element_axes, sections,
                             element=timoshenko_element) -> np.ndarray:
    """Free-free stiffness (6n, 6n) in global axes of a chain of elements between
    consecutive ``positions`` (n, 3) [m].  ``element_axes``: per element a (3, 3) matrix
    whose columns are its local (x, y, z) in global axes, x along the element;
    ``sections``: per element a :class:`~.axlebridge.Section` (EI about local y, EI_other
    about local z); ``element``: :func:`timoshenko_element` or
    :func:`constant_strain_element`.
    """
    n = positions.shape[0]
    K = np.zeros((NODE_COORDINATES * n, NODE_COORDINATES * n))
    for i, (axes, sec) in enumerate(zip(element_axes, sections, strict=True)):
        rot = np.kron(np.eye(4), np.asarray(axes, float))  # local -> global, 12 x 12
        L = float(np.linalg.norm(positions[i + 1] - positions[i]))
        k_local = element(L, sec.EA, sec.GA_shear, sec.GA_shear, sec.GJ, sec.EI, sec.EI_other)
        sl = slice(NODE_COORDINATES * i, NODE_COORDINATES * (i + 2))
        K[sl, sl] += rot @ k_local @ rot.T
    return K


def assemble_stiffness(positions: np.ndarray, local_axes: np.ndarray, section) -> np.ndarray:
    """:func:`assemble_chain_stiffness` of a straight chain of one section, every element
    with the local axes ``local_axes``."""
    m = positions.shape[0] - 1
    return assemble_chain_stiffness(positions, [local_axes] * m, [section] * m)


@njit(cache=True)
def tait_bryan_g_nb(ca, sa, cb, sb):
    """G (ω = G θ̇, global axes) of Tait-Bryan angles a, b, c (R = Rx(a) Ry(b) Rz(c)) from
    cos a, sin a, cos b, sin b (G does not depend on c); its third column is the body's
    z axis.  The one implementation (the rim contact kernel calls it too); Exudyn's
    RotXYZ2G is the same matrix."""
    G = np.empty((3, 3))
    G[0, 0], G[0, 1], G[0, 2] = 1.0, 0.0, sb
    G[1, 0], G[1, 1], G[1, 2] = 0.0, ca, -sa * cb
    G[2, 0], G[2, 1], G[2, 2] = 0.0, sa, ca * cb
    return G


@njit(cache=True)
def rotation_and_g_nb(a, b, c):
    """R = Rx(a) Ry(b) Rz(c) and G (ω = G θ̇) of Tait-Bryan angles."""
    ca, sa, cb, sb, cc, sc = (math.cos(a), math.sin(a), math.cos(b), math.sin(b),
                              math.cos(c), math.sin(c))
    R = np.empty((3, 3))
    R[0, 0], R[0, 1], R[0, 2] = cb * cc, -cb * sc, sb
    R[1, 0] = ca * sc + sa * sb * cc
    R[1, 1] = ca * cc - sa * sb * sc
    R[1, 2] = -sa * cb
    R[2, 0] = sa * sc - ca * sb * cc
    R[2, 1] = sa * cc + ca * sb * sc
    R[2, 2] = ca * cb
    return R, tait_bryan_g_nb(ca, sa, cb, sb)


@njit(cache=True)
def _angular_velocity(G, qt, start, out):
    """ω = G θ̇ of the node whose coordinates start at ``start`` into ``out``."""
    for a in range(3):
        out[a] = G[a, 0] * qt[start + 3] + G[a, 1] * qt[start + 4] + G[a, 2] * qt[start + 5]


@njit(cache=True)
def deformation_nb(q, reference, frame):
    """(d, T): deformation (6(n-1),) and its Jacobian T = ∂d/∂q (6(n-1), 6n) of the nodes
    with coordinates ``q`` (6n,) and reference coordinates ``reference`` (n, 6) in the
    frame of node ``frame`` (module docstring)."""
    n = reference.shape[0]
    pos = np.empty((n, 3))
    Rs = np.empty((n, 3, 3))
    Gs = np.empty((n, 3, 3))
    R0s = np.empty((n, 3, 3))
    for i in range(n):
        j = NODE_COORDINATES * i
        for k in range(3):
            pos[i, k] = reference[i, k] + q[j + k]
        R, G = rotation_and_g_nb(reference[i, 3] + q[j + 3], reference[i, 4] + q[j + 4],
                               reference[i, 5] + q[j + 5])
        Rs[i], Gs[i] = R, G
        R0s[i], _ = rotation_and_g_nb(reference[i, 3], reference[i, 4], reference[i, 5])
    RF = Rs[frame] @ R0s[frame].T
    RFt = RF.T
    d = np.zeros(NODE_COORDINATES * (n - 1))
    T = np.zeros((NODE_COORDINATES * (n - 1), NODE_COORDINATES * n))
    cf = NODE_COORDINATES * frame
    row = 0
    for i in range(n):
        if i == frame:
            continue
        ci = NODE_COORDINATES * i
        r = pos[i] - pos[frame]
        x0 = np.empty(3)
        for k in range(3):
            x0[k] = reference[i, k] - reference[frame, k]
        u = RFt @ r - x0
        Rrel = RFt @ Rs[i] @ R0s[i].T
        d[row + 0], d[row + 1], d[row + 2] = u[0], u[1], u[2]
        d[row + 3] = 0.5 * (Rrel[2, 1] - Rrel[1, 2])
        d[row + 4] = 0.5 * (Rrel[0, 2] - Rrel[2, 0])
        d[row + 5] = 0.5 * (Rrel[1, 0] - Rrel[0, 1])
        skew = np.zeros((3, 3))
        skew[0, 1], skew[0, 2] = -r[2], r[1]
        skew[1, 0], skew[1, 2] = r[2], -r[0]
        skew[2, 0], skew[2, 1] = -r[1], r[0]
        u_frame = RFt @ skew @ Gs[frame]
        th_node = RFt @ Gs[i]
        th_frame = RFt @ Gs[frame]
        for a in range(3):
            for b in range(3):
                T[row + a, ci + b] = RFt[a, b]
                T[row + a, cf + b] = -RFt[a, b]
                T[row + a, cf + 3 + b] = u_frame[a, b]
                T[row + 3 + a, ci + 3 + b] = th_node[a, b]
                T[row + 3 + a, cf + 3 + b] = -th_frame[a, b]
        row += NODE_COORDINATES
    return d, T


@njit(cache=True)
def reference_rotations_nb(reference):
    """Rotation matrices (n, 3, 3) of the nodes' reference angles (constant: computed once)."""
    n = reference.shape[0]
    R0 = np.empty((n, 3, 3))
    for i in range(n):
        R0[i], _ = rotation_and_g_nb(reference[i, 3], reference[i, 4], reference[i, 5])
    return R0


@njit(cache=True)
def _frame_kinematics_nb(q, qt, reference, R0, frame, damped, d, dd, r, R, G, RF):
    """Deformation ``d`` and its rate ``dd`` (6(n-1),) in the floating frame, the node
    offsets from the frame node ``r`` (n, 3), node rotations ``R`` and ``G`` (n, 3, 3) and
    the frame's rotation ``RF`` (3, 3), all filled in place (module docstring); T applied by
    its block structure instead of as a matrix: scalar 3×3 products only, no temporaries (a
    dense T cost ~10 µs per axle)."""
    n = reference.shape[0]
    for i in range(n):
        j = NODE_COORDINATES * i
        R[i], G[i] = rotation_and_g_nb(reference[i, 3] + q[j + 3], reference[i, 4] + q[j + 4],
                                     reference[i, 5] + q[j + 5])
    cf = NODE_COORDINATES * frame
    for a in range(3):  # R_F = R_f R_f0^T
        for b in range(3):
            RF[a, b] = (R[frame, a, 0] * R0[frame, b, 0] + R[frame, a, 1] * R0[frame, b, 1]
                        + R[frame, a, 2] * R0[frame, b, 2])
    wf = np.empty(3)  # frame angular velocity (global)
    _angular_velocity(G[frame], qt, cf, wf)
    M = np.empty((3, 3))
    wi = np.empty(3)
    rel = np.empty(3)
    row = 0
    for i in range(n):
        if i == frame:
            continue
        ci = NODE_COORDINATES * i
        for a in range(3):
            r[i, a] = reference[i, a] + q[ci + a] - reference[frame, a] - q[cf + a]
        for a in range(3):  # u = R_F^T r - (X_i - X_f)
            d[row + a] = (RF[0, a] * r[i, 0] + RF[1, a] * r[i, 1] + RF[2, a] * r[i, 2]
                          - (reference[i, a] - reference[frame, a]))
        # R_rel = R_F^T R_i R_i0^T: only its antisymmetric part is needed
        for a in range(3):
            for b in range(3):
                acc = 0.0
                for k in range(3):
                    rik0 = R[i, k, 0] * R0[i, b, 0] + R[i, k, 1] * R0[i, b, 1] + R[i, k, 2] * R0[i, b, 2]
                    acc += RF[k, a] * rik0
                M[a, b] = acc
        d[row + 3] = 0.5 * (M[2, 1] - M[1, 2])
        d[row + 4] = 0.5 * (M[0, 2] - M[2, 0])
        d[row + 5] = 0.5 * (M[1, 0] - M[0, 1])
        if damped:
            _angular_velocity(G[i], qt, ci, wi)
            # u_dot = R_F^T (v_i - v_f + r x w_f)
            rel[0] = qt[ci] - qt[cf] + r[i, 1] * wf[2] - r[i, 2] * wf[1]
            rel[1] = qt[ci + 1] - qt[cf + 1] + r[i, 2] * wf[0] - r[i, 0] * wf[2]
            rel[2] = qt[ci + 2] - qt[cf + 2] + r[i, 0] * wf[1] - r[i, 1] * wf[0]
            for a in range(3):
                dd[row + a] = RF[0, a] * rel[0] + RF[1, a] * rel[1] + RF[2, a] * rel[2]
                dd[row + 3 + a] = (RF[0, a] * (wi[0] - wf[0]) + RF[1, a] * (wi[1] - wf[1])
                                   + RF[2, a] * (wi[2] - wf[2]))
        row += NODE_COORDINATES


@njit(cache=True)
def _generalized_forces_nb(f, r, RF, G, frame, out):
    """Q = -Tᵀ f into ``out`` (6n,) from the deformation forces ``f`` (6(n-1),)."""
    n = r.shape[0]
    for k in range(out.shape[0]):
        out[k] = 0.0
    cf = NODE_COORDINATES * frame
    fu = np.empty(3)  # R_F f_u, R_F f_theta (global)
    ft = np.empty(3)
    m = np.empty(3)  # r x fu + ft: moment about the frame node (global)
    for k in range(n - 1):  # the deformation rows of node i (all but the frame node)
        i = k if k < frame else k + 1
        ci, row = NODE_COORDINATES * i, NODE_COORDINATES * k
        for a in range(3):
            fu[a] = RF[a, 0] * f[row] + RF[a, 1] * f[row + 1] + RF[a, 2] * f[row + 2]
            ft[a] = RF[a, 0] * f[row + 3] + RF[a, 1] * f[row + 4] + RF[a, 2] * f[row + 5]
        m[0] = r[i, 1] * fu[2] - r[i, 2] * fu[1] + ft[0]
        m[1] = r[i, 2] * fu[0] - r[i, 0] * fu[2] + ft[1]
        m[2] = r[i, 0] * fu[1] - r[i, 1] * fu[0] + ft[2]
        for a in range(3):
            out[ci + a] -= fu[a]
            out[cf + a] += fu[a]
            out[ci + 3 + a] -= G[i, 0, a] * ft[0] + G[i, 1, a] * ft[1] + G[i, 2, a] * ft[2]
            out[cf + 3 + a] += G[frame, 0, a] * m[0] + G[frame, 1, a] * m[1] + G[frame, 2, a] * m[2]


@njit(cache=True)
def _work_arrays(n):
    nd = NODE_COORDINATES * (n - 1)
    return (np.empty(nd), np.zeros(nd), np.zeros((n, 3)), np.empty((n, 3, 3)),
            np.empty((n, 3, 3)), np.empty((3, 3)))


@njit(cache=True)
def axle_force_nb(q, qt, reference, frame, K, D, damped, out):
    """Generalized elastic and damping forces Q = -Tᵀ (K d + D T q̇) into ``out`` (6n,)
    for any K and D (6(n-1), 6(n-1)) - the dense form, against which the sparse
    :func:`axle_force_csr_nb` the solver uses is tested."""
    n = reference.shape[0]
    nd = NODE_COORDINATES * (n - 1)
    d, dd, r, R, G, RF = _work_arrays(n)
    _frame_kinematics_nb(q, qt, reference, reference_rotations_nb(reference), frame, damped,
                         d, dd, r, R, G, RF)
    f = np.empty(nd)
    for a in range(nd):
        acc = 0.0
        for b in range(nd):
            acc += K[a, b] * d[b]
            if damped:
                acc += D[a, b] * dd[b]
        f[a] = acc
    _generalized_forces_nb(f, r, RF, G, frame, out)


@njit(cache=True)
def axle_force_csr_nb(q, qt, reference, R0, frame, indptr, indices, S, alpha, tau, out):
    """Q = -Tᵀ S (α d + τ ḋ) into ``out`` (6n,): the forces of K = α S and proportional
    damping D = τ S, with S (6(n-1), 6(n-1)) in compressed rows (``indptr``, ``indices``,
    values ``S``) - one sparse product instead of two dense ones (a chain's S couples a node
    with its neighbours only: ~18 of 60 entries per row of a portal axle) - and the
    reference rotations ``R0`` (:func:`reference_rotations_nb`) given."""
    n = reference.shape[0]
    nd = NODE_COORDINATES * (n - 1)
    d, dd, r, R, G, RF = _work_arrays(n)
    _frame_kinematics_nb(q, qt, reference, R0, frame, tau > 0.0, d, dd, r, R, G, RF)
    e = np.empty(nd)
    for a in range(nd):
        e[a] = alpha * d[a] + tau * dd[a]
    f = np.empty(nd)
    for a in range(nd):
        acc = 0.0
        for k in range(indptr[a], indptr[a + 1]):
            acc += S[k] * e[indices[k]]
        f[a] = acc
    _generalized_forces_nb(f, r, RF, G, frame, out)


@njit(cache=True)
def axle_jacobian_nb(q, reference, frame, K, D, f_ode2, f_ode2_t, out):
    """f_ODE2 Tᵀ K T + f_ODE2_t Tᵀ D T into ``out`` (6n, 6n) (ObjectGenericODE2 sign)."""
    _, T = deformation_nb(q, reference, frame)
    out[:, :] = T.T @ (f_ode2 * K + f_ode2_t * D) @ T


@njit(cache=True)
def axles_force_nb(q, qt, references, R0s, frames, indptrs, indices, Ss, alpha, tau, out):
    """:func:`axle_force_csr_nb` for several axles of equal node count, one after the
    other in ``q`` (one compiled call for all; the rows of each axle's S padded to the
    largest count of entries)."""
    size = NODE_COORDINATES * references.shape[1]
    for k in range(references.shape[0]):
        sl = slice(size * k, size * (k + 1))
        axle_force_csr_nb(q[sl], qt[sl], references[k], R0s[k], frames[k], indptrs[k],
                          indices[k], Ss[k], alpha, tau, out[sl])


class FloatingFrameAxle:
    """Elastic forces of the nodes of one or more axlebridges (module docstring), a force
    provider of :class:`.compiled_forces.CompiledForces`.

    Parameters
    ----------
    reference : (n, 6) reference coordinates of the nodes (position, Tait-Bryan angles).
    frame : index of the node that carries the floating frame (the middle node).
    K : (6n, 6n) free-free stiffness in global axes at the reference; damping_time : t of
        D = t K [s].
    damping_stiffness : the K of D = t K if it is not ``K`` (the geometrically exact axle:
        ``K`` zero - Exudyn's elements carry the elasticity - and the damping that of their
        linearised stiffness, :func:`constant_strain_element`).

    :meth:`combine` joins axles of equal node count into one provider (one compiled call).
    """

    def __init__(self, reference: np.ndarray, frame: int, K: np.ndarray,
                 damping_time: float, damping_stiffness: np.ndarray | None = None) -> None:
        reference = np.ascontiguousarray(reference, dtype=float)
        n = reference.shape[0]
        keep = np.array([k for k in range(NODE_COORDINATES * n)
                         if k // NODE_COORDINATES != frame])
        # both cases are K = alpha S, D = t S: S = K (alpha 1) or the damping's (alpha 0)
        alpha, S = 1.0, K
        if damping_stiffness is not None:
            if np.any(K):
                raise ValueError("FloatingFrameAxle: damping_stiffness is for an axle whose "
                                 "elasticity is elsewhere (K zero)")
            alpha, S = 0.0, damping_stiffness
        self._set([reference], [int(frame)], [S[np.ix_(keep, keep)]], alpha, damping_time)

    def _set(self, references, frames, Ss, alpha: float, damping_time: float) -> None:
        self.references = np.ascontiguousarray(references)
        self.R0s = np.ascontiguousarray([reference_rotations_nb(r) for r in self.references])
        self.frames = np.array(frames, dtype=np.int64)
        self.Ss = np.ascontiguousarray(Ss)
        self.alpha = float(alpha)
        self.damping_time = float(damping_time)
        self.Ks = self.alpha * self.Ss
        self.Ds = self.damping_time * self.Ss
        self.nodes_per_axle = self.references.shape[1]
        self.size = NODE_COORDINATES * self.nodes_per_axle * self.references.shape[0]
        # compressed rows of each S, padded to the largest number of entries
        rows = [np.nonzero(S) for S in self.Ss]
        width = max(len(r) for r, _ in rows)
        nd = self.Ss.shape[1]
        self.indptr = np.zeros((len(rows), nd + 1), dtype=np.int64)
        self.indices = np.zeros((len(rows), width), dtype=np.int64)
        self.values = np.zeros((len(rows), width))
        for k, (r, c) in enumerate(rows):
            self.indptr[k, 1:] = np.cumsum(np.bincount(r, minlength=nd))
            self.indices[k, :len(c)] = c
            self.values[k, :len(c)] = self.Ss[k][r, c]

    @classmethod
    def combine(cls, axles: list[FloatingFrameAxle]) -> FloatingFrameAxle:
        """One provider for the axles' nodes, in the given order."""
        if (len({a.nodes_per_axle for a in axles}) != 1
                or len({(a.alpha, a.damping_time) for a in axles}) != 1):
            raise ValueError("FloatingFrameAxle.combine: axles must have the same node count, "
                             "model and damping")
        out = cls.__new__(cls)
        out._set([r for a in axles for r in a.references], [f for a in axles for f in a.frames],
                 [k for a in axles for k in a.Ss], axles[0].alpha, axles[0].damping_time)
        return out

    def force(self, q: np.ndarray, qt: np.ndarray, out: np.ndarray) -> None:
        """Generalized forces of the nodes (6 per node) into ``out``."""
        axles_force_nb(q, qt, self.references, self.R0s, self.frames, self.indptr, self.indices,
                       self.values, self.alpha, self.damping_time, out)

    def jacobian(self, q: np.ndarray, qt: np.ndarray, f_ode2: float, f_ode2_t: float,
                 out: np.ndarray) -> None:
        """-f_ODE2 ∂Q/∂q - f_ODE2_t ∂Q/∂q̇ into ``out`` (size, size), block diagonal."""
        out[:, :] = 0.0
        size = NODE_COORDINATES * self.nodes_per_axle
        for k in range(self.references.shape[0]):
            sl = slice(size * k, size * (k + 1))
            block = np.zeros((size, size))
            axle_jacobian_nb(q[sl], self.references[k], int(self.frames[k]), self.Ks[k],
                             self.Ds[k], f_ode2, f_ode2_t, block)
            out[sl, sl] = block
