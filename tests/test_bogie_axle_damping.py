"""Material damping of the axlebridge, D = t K (``axle_damping_time``), against its closed form.

Exudyn 1.13.6's geometrically exact beam ignores the section's damping matrix, so the model
applies D = t K itself (:mod:`trambogie.bogie.axlebridge`, :mod:`trambogie.bogie.axle_kernel`):
in the floating-frame (fast) axle together with its elasticity, in the geometrically exact
(reference) axle as damping-only compiled forces with the elements' linearised stiffness.
Stiffness-proportional damping keeps the undamped mode shapes, so a free-free bending mode
of undamped angular frequency ω decays at σ = t ω² / 2 and oscillates at ω sqrt(1 - (t ω/2)²)
(Rayleigh damping, e.g. Géradin & Rixen, *Mechanical Vibrations*, sec. 2.7).  Both axle
models, straight and portal, are checked against this: the decay rate must follow from the
same model's undamped frequency, so the tolerance (1 %) only covers the difference between
Exudyn's linearised element stiffness and the constant-strain element of the damping.
"""

import math

import exudyn as exu
import numpy as np
import pytest

from trambogie.bogie.axlebridge import build_axlebridge
from trambogie.bogie.compiled_forces import CompiledForces
from trambogie.bogie.params import load_bogie

PORTAL = ["axle_drop=0.12", "leg_inset=0.08", "leg_bending_stiffness=[1.5e6, 1.5e6]",
          "leg_mass_per_length=90", "crossbeam_bending_stiffness=[8e6, 8e6]",
          "crossbeam_mass_per_length=180"]


def _eigenvalues(p, model: str) -> np.ndarray:
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    mbs.CreateGround()
    beam = build_axlebridge(mbs, p, (0.0, 0.0, p.wheel_radius), 0.0, gravity=0.0,
                            mesh="attachments" if model == "floating_frame" else "uniform",
                            model=model)
    if beam.elastic is not None:
        CompiledForces([(beam.elastic, beam.line)]).add_to(mbs)
    mbs.Assemble()
    # the portal's rigid corners are constraints: project into their null space
    M, K, D = (np.asarray(x) for x in mbs.ComputeLinearizedSystem(
        projectIntoConstraintNullspace=True)[:3])
    m = M.shape[0]
    A = np.block([[np.zeros((m, m)), np.eye(m)],
                  [-np.linalg.solve(M, K), -np.linalg.solve(M, D)]])
    lam = np.linalg.eigvals(A)
    lam = lam[lam.imag > 2 * math.pi * 1.0]  # the flexible modes (rigid ones at zero)
    return lam[np.argsort(lam.imag)]


@pytest.mark.parametrize("model", ["floating_frame", "geometrically_exact"])
@pytest.mark.parametrize("portal", [False, True], ids=["straight", "portal"])
def test_free_bending_mode_decays_at_the_rate_of_the_loss_factor(model, portal):
    t = 2.0e-4  # s: zeta = t w / 2 = 5 % at 80 Hz
    extra = PORTAL if portal else []
    undamped = _eigenvalues(load_bogie(overrides=extra + ["axle_damping_time=0"]), model)
    damped = _eigenvalues(load_bogie(overrides=extra + [f"axle_damping_time={t}"]), model)
    assert np.all(np.abs(undamped.real) < 1e-6 * np.abs(undamped))  # the element alone: none
    w = undamped[0].imag
    lam = damped[0]
    assert -lam.real == pytest.approx(t * w**2 / 2, rel=0.01)
    assert lam.imag == pytest.approx(w * math.sqrt(1 - (t * w / 2) ** 2), rel=0.01)


def test_damping_is_invariant_under_rigid_motion():
    # D = t K acts on the deformation only: a rigid rotation of the whole axle (the yaw of
    # the axle in a curve) must not be damped.  The six rigid-body eigenvalues stay at zero.
    p = load_bogie(overrides=PORTAL + ["axle_damping_time=2e-4"])
    for model in ("floating_frame", "geometrically_exact"):
        sc = exu.SystemContainer()
        mbs = sc.AddSystem()
        mbs.CreateGround()
        beam = build_axlebridge(mbs, p, (0.0, 0.0, p.wheel_radius), 0.0, gravity=0.0,
                                model=model)
        CompiledForces([(beam.elastic, beam.line)]).add_to(mbs)
        mbs.Assemble()
        M, K, D = (np.asarray(x) for x in mbs.ComputeLinearizedSystem(
            projectIntoConstraintNullspace=True)[:3])
        ev = np.linalg.eigvals(np.linalg.solve(M, D))
        # as many zero damping eigenvalues as rigid-body motions (6), relative to the largest
        small = np.sort(np.abs(ev))[:6]
        assert np.all(small < 1e-8 * np.max(np.abs(ev))), model
