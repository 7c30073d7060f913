"""Compiled kernels of the fast bogie model against their definitions (issue 11).

- :func:`trambogie.track.project_nb` against :meth:`Track.project` (straight, clothoid, arc;
  round-off only) and its power-series Fresnel integrals against SciPy's;
- the floating-frame axle (:mod:`trambogie.bogie.axle_kernel`): its kinematic Jacobian T
  against central differences of the deformation, its forces against -Tᵀ(K d + D T q̇),
  no force for a rigid motion (objectivity: a large rotation and a translation of the
  undeformed axle leave d = 0), and its Exudyn-convention Jacobian against differences of
  the forces;
- the rims' contact Jacobian (:func:`trambogie.bogie.contact_kernel.rims_jacobian`) against
  independent differences of the generalized forces at a state in the curve.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.special import fresnel

from trambogie.bogie import axle_kernel as ak
from trambogie.track import Track, fresnel_nb, project_nb


def test_fresnel_series_matches_scipy():
    # |x| < 2 covers every clothoid of a valid track (trambogie.track.fresnel_nb); the
    # series' round-off there stays below 1e-13.
    for x in np.linspace(-2.0, 2.0, 801):
        s, c = fresnel_nb(float(x))
        s_ref, c_ref = fresnel(x)
        assert s == pytest.approx(s_ref, abs=1e-13) and c == pytest.approx(c_ref, abs=1e-13)


@pytest.mark.parametrize("track", [
    Track(10.0, 25.0, 30.0),
    Track(10.0, 25.0, 30.0, transition_length=8.0),
    Track(5.0, 40.0, 60.0, direction="right", transition_length=20.0),
], ids=["arc", "clothoid_arc", "right_clothoid"])
def test_compiled_projection_is_the_python_one(track):
    # Points up to 3 m off the centre line along and beyond the whole track (the segments'
    # extensions included): same arc length, offset and heading to round-off (1e-12 m).
    rng = np.random.default_rng(7)
    table = track.segment_table
    for _ in range(3000):
        p = track.to_global(rng.uniform(-3.0, track.length + 3.0), rng.uniform(-3.0, 3.0))
        expected = track.project(float(p[0]), float(p[1]))
        got = project_nb(table, float(p[0]), float(p[1]))
        assert got == pytest.approx(expected, abs=1e-12)


def _axle(n: int = 7, damping: float = 2e-4):
    """A random symmetric positive semi-definite K on a straight 7-node axle along y."""
    rng = np.random.default_rng(1)
    ys = np.linspace(-0.75, 0.75, n)
    reference = np.array([[2.0, y, 0.34, 0.0, 0.0, 0.5 * math.pi] for y in ys])
    A = rng.standard_normal((6 * (n - 1), 6 * (n - 1)))
    K = A @ A.T * 1e6
    return reference, n // 2, K, damping * K


def test_axle_kinematic_jacobian_matches_differences_of_the_deformation():
    # T = ∂d/∂q is exact at the reference (d = 0) and to first order in d elsewhere: at a
    # state with 1e-3 deformations (0.7 rad of yaw) central differences agree to 1e-2 of
    # T's entries (the neglected terms are O(d) relative).
    reference, frame, _, _ = _axle()
    rng = np.random.default_rng(2)
    q = 1e-3 * rng.standard_normal(reference.shape[0] * 6)
    q[5::6] += 0.7
    d, T = ak.deformation_nb(q, reference, frame)
    eps = 1e-7
    numeric = np.empty_like(T)
    for k in range(q.size):
        dq = np.zeros_like(q)
        dq[k] = eps
        numeric[:, k] = (ak.deformation_nb(q + dq, reference, frame)[0]
                         - ak.deformation_nb(q - dq, reference, frame)[0]) / (2 * eps)
    assert np.max(np.abs(numeric - T)) < 1e-2 * np.max(np.abs(T))


def test_axle_forces_are_objective_and_consistent():
    reference, frame, K, D = _axle()
    n = reference.shape[0]
    out = np.zeros(6 * n)
    # a rigid motion of the undeformed axle: translation, 1.1 rad of yaw about the frame
    # node, a velocity of rigid translation and yaw rate: no elastic or damping force
    psi = 1.1
    Rz = np.array([[math.cos(psi), -math.sin(psi), 0.0], [math.sin(psi), math.cos(psi), 0.0],
                   [0.0, 0.0, 1.0]])
    q = np.zeros(6 * n)
    qt = np.zeros(6 * n)
    centre = reference[frame, :3]
    for i in range(n):
        r = reference[i, :3] - centre
        q[6 * i:6 * i + 3] = Rz @ r - r + np.array([3.0, -1.0, 0.2])
        q[6 * i + 5] = psi
        qt[6 * i:6 * i + 3] = np.array([4.0, 0.0, 0.0]) + np.cross([0.0, 0.0, 0.3], Rz @ r)
        qt[6 * i + 5] = 0.3
    d, _ = ak.deformation_nb(q, reference, frame)
    assert np.max(np.abs(d)) < 1e-12
    ak.axle_force_nb(q, qt, reference, frame, K, D, True, out)
    assert np.max(np.abs(out)) < 1e-9 * np.max(np.abs(K))
    # a deformed, moving state: the compiled forces are -T^T (K d + D T q_dot) exactly
    rng = np.random.default_rng(3)
    q += 1e-4 * rng.standard_normal(q.size)
    qt += rng.standard_normal(q.size)
    ak.axle_force_nb(q, qt, reference, frame, K, D, True, out)
    d, T = ak.deformation_nb(q, reference, frame)
    expected = -(T.T @ (K @ d + D @ (T @ qt)))
    assert np.max(np.abs(out - expected)) < 1e-12 * np.max(np.abs(expected))
    # the Jacobian in Exudyn's convention: -∂Q/∂q (stiffness) and -∂Q/∂q_dot (damping)
    jac_k = np.zeros((6 * n, 6 * n))
    jac_d = np.zeros((6 * n, 6 * n))
    ak.axle_jacobian_nb(q, reference, frame, K, D, 1.0, 0.0, jac_k)
    ak.axle_jacobian_nb(q, reference, frame, K, D, 0.0, 1.0, jac_d)
    plus, minus = np.zeros(6 * n), np.zeros(6 * n)
    for k in range(0, 6 * n, 5):
        dv = np.zeros(6 * n)
        dv[k] = 1e-6
        ak.axle_force_nb(q, qt + dv, reference, frame, K, D, True, plus)
        ak.axle_force_nb(q, qt - dv, reference, frame, K, D, True, minus)
        assert -(plus - minus) / 2e-6 == pytest.approx(jac_d[:, k], rel=1e-6, abs=1e-6)
        ak.axle_force_nb(q + dv, qt, reference, frame, K, D, True, plus)
        ak.axle_force_nb(q - dv, qt, reference, frame, K, D, True, minus)
        # stiffness: exact to O(d) (geometric terms left out), d ~ 1e-4 here
        scale = np.max(np.abs(jac_k))
        assert np.max(np.abs(-(plus - minus) / 2e-6 - jac_k[:, k])) < 1e-3 * scale


@pytest.mark.parametrize("damping_stiffness", [False, True], ids=["floating_frame", "damping_only"])
def test_provider_sparse_forces_are_the_dense_ones(damping_stiffness):
    # The provider's compressed-row product S (alpha d + t d_dot) against the dense
    # -T^T (K d + D T q_dot) of axle_force_nb for two axles in one call, on a chain's sparse
    # (block-tridiagonal) S with zero blocks: same forces to round-off (1e-12 relative),
    # for the floating-frame axle (K = S, D = t S) and the damping-only one (K = 0, D = t S).
    reference, frame, _, _ = _axle()
    n = reference.shape[0]
    rng = np.random.default_rng(4)
    K = np.zeros((6 * n, 6 * n))
    for i in range(n - 1):  # element i couples nodes i and i + 1
        A = rng.standard_normal((12, 12))
        K[6 * i:6 * i + 12, 6 * i:6 * i + 12] += A @ A.T * 1e6
    t = 2e-4
    zero = np.zeros_like(K)
    axle = (ak.FloatingFrameAxle(reference, frame, zero, t, damping_stiffness=K)
            if damping_stiffness else ak.FloatingFrameAxle(reference, frame, K, t))
    both = ak.FloatingFrameAxle.combine([axle, axle])
    assert both.values.shape[1] < 0.5 * (6 * (n - 1))**2  # the sparse path is taken
    keep = [k for k in range(6 * n) if k // 6 != frame]
    Kr = K[np.ix_(keep, keep)]
    Kdense = np.zeros_like(Kr) if damping_stiffness else Kr
    q = 1e-4 * rng.standard_normal(12 * n)
    q[5::6] += 0.9  # the axles yawed
    qt = rng.standard_normal(12 * n)
    out = np.zeros(12 * n)
    both.force(q, qt, out)
    for k in range(2):
        sl = slice(6 * n * k, 6 * n * (k + 1))
        expected = np.zeros(6 * n)
        ak.axle_force_nb(q[sl], qt[sl], reference, frame, Kdense, t * Kr, True, expected)
        assert np.max(np.abs(out[sl] - expected)) < 1e-12 * np.max(np.abs(expected))


def test_rim_contact_jacobian_against_differences_of_the_forces():
    # The compiled central-difference Jacobian of the four rims' generalized contact forces
    # (steps 1e-8 m/rad and 1e-6 m/s, rad/s) against differences with 10x larger steps,
    # taken here from the forces, at a state 0.3 s into the R = 25 m curve (outer leading
    # wheel on its flange): the two agree to 1e-3 of the largest entry of each block
    # (the Hertz law's curvature over 1e-7 m of a ~1e-4 m approach is ~1e-3 relative).
    from trambogie.bogie.model import BogieModel
    from trambogie.bogie.params import ContactSettings, load_bogie
    from trambogie.bogie.solver import SolverSettings
    p = load_bogie()
    track = Track(straight_length=3.0, radius=25.0, curve_length=20.0)
    model = BogieModel(p, track, 4.0, ContactSettings(),
                       solver=SolverSettings.preset("fast"),
                       initial_track_s=track.curve_entry - 0.5 * p.wheelbase - 0.05)
    model.static_equilibrium()
    model.run(0.3, 0.1, lambda sample: None)
    rims = model.h.rims
    q_all, qt_all = model.state_vectors()
    g = model.sampler._rim_gather
    q, qt = q_all[g].copy(), qt_all[g].copy()
    size = rims.size
    for level, eps in ((0, 1e-7), (1, 1e-5)):
        jac = np.zeros((size, size))
        rims.jacobian(q, qt, 1.0 if level == 0 else 0.0, 1.0 if level == 1 else 0.0, jac)
        plus, minus = np.zeros(size), np.zeros(size)
        for k in range(size):
            if level == 0 and k % 6 == 5:  # no dependence on the spin angle
                assert np.all(jac[:, k] == 0.0)
                continue
            dv = np.zeros(size)
            dv[k] = eps
            args_p = (q + dv, qt) if level == 0 else (q, qt + dv)
            args_m = (q - dv, qt) if level == 0 else (q, qt - dv)
            rims.force(*args_p, plus)
            rims.force(*args_m, minus)
            block = slice(6 * (k // 6), 6 * (k // 6) + 6)
            scale = np.max(np.abs(jac[block, 6 * (k // 6):6 * (k // 6) + 6]))
            assert np.max(np.abs(-(plus - minus) / (2 * eps) - jac[:, k])) <= 1e-3 * scale
