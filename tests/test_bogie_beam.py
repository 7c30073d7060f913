"""The axlebridge beam and the resilient wheel against closed forms.

- Free-free geometrically exact beam (no gravity) against Euler-Bernoulli's first bending
  frequency f1 = (β1 L)² / (2π L²) sqrt(EI/ρA), β1 L = 4.7300.  The model's section
  (d/L = 0.11) is shear-deformable: with 32 elements it converges to 0.969 f1_EB (shear and
  rotary inertia, Timoshenko), with the model's 8 elements it gives 0.990 f1_EB (the
  discretisation's stiffening partly cancels that): tolerance 3 %.
- A slender section converges to Euler-Bernoulli, and the stiffness scale scales f1 by
  sqrt(scale) (EI scaled, mass unchanged).
- Rim on a clamped hub: axial mode sqrt(k_axial/m), camber mode sqrt(k_camber/I_radial)
  (the layer's axes are decoupled, so these are exact eigenvalues up to the solver).
"""

import math

import exudyn as exu
import exudyn.utilities as eu
import numpy as np
import pytest

from trambogie.bogie import bodies, wheel
from trambogie.bogie.axlebridge import build_axlebridge, free_free_bending_frequency
from trambogie.bogie.params import load_bogie


def _frequencies(mbs) -> np.ndarray:
    mbs.Assemble()
    vals, _ = mbs.ComputeODE2Eigenvalues(computeComplexEigenvalues=False,
                                         useAbsoluteValues=True)
    return np.sqrt(np.abs(np.asarray(vals))) / (2 * math.pi)


def _beam_frequencies(p) -> np.ndarray:
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    mbs.CreateGround()
    build_axlebridge(mbs, p, (0.0, 0.0, p.wheel_radius), 0.0, gravity=0.0)
    return _frequencies(mbs)


def test_free_free_beam_matches_euler_bernoulli():
    p = load_bogie()
    f = _beam_frequencies(p)
    assert np.all(f[:6] < 1.0)  # six rigid-body modes
    f1 = f[6]
    assert f[7] == pytest.approx(f1, rel=1e-6)  # round section: two equal bending planes
    assert f1 == pytest.approx(free_free_bending_frequency(p), rel=0.03)


def test_slender_beam_converges_to_euler_bernoulli_and_scales():
    # d/L = 0.027: shear and rotary inertia lower f1 by ~ (β1 r_g / L)² (1 + E/(k_s G)) ~ 4e-4,
    # so the shear-deformable beam must converge to Euler-Bernoulli; linear elements converge
    # with h² (measured errors +8.4 %, +2.1 %, +0.4 % for 4, 8, 16 elements): 32 elements
    # within 0.5 %, and the error falls at least 3.5x from 8 to 16 elements (2nd order: 4x).
    def f1(n, scale=1.0):
        p = load_bogie(overrides=["axle_diameter=0.04", f"axle_elements={n}",
                                  f"axle_stiffness_scale={scale}"])
        return _beam_frequencies(p)[6], free_free_bending_frequency(p)

    (f8, eb), (f16, _), (f32, _) = f1(8), f1(16), f1(32)
    assert f32 == pytest.approx(eb, rel=0.005)
    assert f8 > f16 > eb and (f8 - eb) / (f16 - eb) >= 3.5  # at least second order
    f32_stiff, eb_stiff = f1(32, 4.0)
    assert eb_stiff / eb == pytest.approx(2.0, rel=1e-12)
    assert f32_stiff / f32 == pytest.approx(2.0, rel=0.005)


def test_rim_on_clamped_hub_closed_forms():
    p = load_bogie()
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground = mbs.CreateGround()
    centre = (0.0, 0.0, p.wheel_radius)
    hub = bodies.rigid_body(mbs, 1e3, (1.0, 1.0, 1.0), centre, (0.0, 0.0, 0.0), gravity=0.0)
    mbs.AddObject(eu.RigidBodySpringDamper(
        markerNumbers=[bodies.ground_marker(mbs, ground, centre), bodies.body_marker(mbs, hub)],
        stiffness=np.eye(6) * 1e14))  # clamps the hub (≥ 1e5 x the layer's stiffness)
    rim = wheel.build_rim(mbs, p, centre, 0.0, gravity=0.0)
    wheel.resilient_layer(mbs, p, hub, rim)
    f = _frequencies(mbs)[:6]
    k = p.resilient_stiffness
    expected = sorted([
        math.sqrt(k[0] / p.rim_mass), math.sqrt(k[1] / p.rim_mass),
        math.sqrt(k[2] / p.rim_mass), math.sqrt(k[3] / p.rim_inertia[0]),
        math.sqrt(k[4] / p.rim_inertia[0]), math.sqrt(k[5] / p.rim_inertia[1])])
    # the clamp spring (1e14) adds a compliance k/k_clamp <= 2e-6: frequency error <= 1e-6
    assert f == pytest.approx(np.array(expected) / (2 * math.pi), rel=1e-5)


def _beam_model(p, mesh="uniform", model="geometrically_exact", compiled=True):
    from trambogie.bogie.compiled_forces import CompiledForces
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    mbs.CreateGround()
    beam = build_axlebridge(mbs, p, (0.0, 0.0, p.wheel_radius), 0.0, gravity=0.0, mesh=mesh,
                            model=model)
    if compiled and beam.elastic is not None:
        CompiledForces([(beam.elastic, beam.line)]).add_to(mbs)
    mbs.Assemble()
    return sc, mbs, beam


def _complex_modes(mbs) -> np.ndarray:
    """Eigenvalues λ (Im λ > 1 rad/s) of the linearised beam, by increasing frequency."""
    M, K, D = (np.asarray(x) for x in mbs.ComputeLinearizedSystem())
    m = M.shape[0]
    A = np.block([[np.zeros((m, m)), np.eye(m)],
                  [-np.linalg.solve(M, K), -np.linalg.solve(M, D)]])
    lam = np.linalg.eigvals(A)
    lam = lam[lam.imag > 1.0]
    return lam[np.argsort(lam.imag)]


def test_geometrically_exact_beam_is_undamped_whatever_the_section_says():
    # Exudyn 1.13.6's ObjectBeamGeometricallyExact does not use BeamSection.dampingMatrix
    # (trambogie.bogie.axlebridge.SECTION_DAMPING_APPLIED): the model's axle_damping_time
    # (D = t K, zeta = t w / 2 = 0.17 at the 345 Hz bending mode) has no effect on the
    # element itself, in the linearisation (below) as in time integration; the model adds
    # D = t K as compiled forces (tests/test_bogie_axle_damping.py checks the decay rate).
    # If a new Exudyn starts applying the section's damping, it would count twice.
    from trambogie.bogie import axlebridge
    p = load_bogie()
    assert p.axle_damping_time > 0
    _, mbs, beam = _beam_model(p, compiled=False)
    assert beam.elastic is not None  # the damping the model adds instead
    lam = _complex_modes(mbs)[:2]  # the first bending pair
    assert np.all(np.abs(lam.real) < 1e-6 * np.abs(lam))
    assert axlebridge.SECTION_DAMPING_APPLIED is False


def test_floating_frame_axle_statics_and_modes_against_the_beam():
    # Statics: the Timoshenko element is exact for end loads, so its free-free stiffness
    # restricted to the attachment nodes is mesh-independent: a vertical end load on the
    # beam clamped at mid-span deflects it by F a^3/(3 EI) + F a/(k G A) (a = half length)
    # with either mesh, to 1e-9.  Dynamics: its first free-free bending pair (HRZ-lumped
    # masses at the 7 attachment nodes) lies within 10 % of the geometrically exact beam's
    # (8 elements; the lumping lowers it, the linear SE(3) element raises it by ~2 %), far
    # above the 47 and 122 Hz modes of the bogie that it carries; the rigid-body modes stay
    # at zero.
    from trambogie.bogie.axle_kernel import assemble_stiffness
    from trambogie.bogie.axlebridge import NODE_ROTATION, crossbeam_stations, section_properties
    p = load_bogie()
    s = section_properties(p)
    a = 0.5 * p.wheel_spacing
    expected = a**3 / (3 * s.EI) + a / s.GA_shear  # per unit force
    for mesh in ("uniform", "attachments"):
        ys = crossbeam_stations(p, mesh)
        K = assemble_stiffness(np.column_stack([np.zeros_like(ys), ys, np.zeros_like(ys)]),
                               NODE_ROTATION, s)
        mid = int(np.argmin(np.abs(ys)))
        free = [k for k in range(K.shape[0]) if k // 6 != mid]
        f = np.zeros(K.shape[0])
        f[6 * (len(ys) - 1) + 2] = 1.0  # unit z force at the left end
        u = np.zeros(K.shape[0])
        u[free] = np.linalg.solve(K[np.ix_(free, free)], f[free])
        assert u[6 * (len(ys) - 1) + 2] == pytest.approx(expected, rel=1e-9), mesh
    _, mbs_ge, _ = _beam_model(p)
    _, mbs_ff, _ = _beam_model(p, "attachments", "floating_frame")
    f_ge = _frequencies(mbs_ge)
    f_ff = _frequencies(mbs_ff)
    assert np.all(f_ff[:6] < 1.0)
    assert f_ff[6] == pytest.approx(f_ge[6], rel=0.10)
    assert f_ff[7] == pytest.approx(f_ff[6], rel=1e-6)
