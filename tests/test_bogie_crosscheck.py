"""Detailed bogie against the minimal model: the ~50 Hz mode seen from the inner contact.

The detailed model is linearised (Exudyn's ComputeLinearizedSystem, contact forces by
numerical differentiation) 0.5 s into the R = 25 m curve, where the leading inner wheel
slides in the falling part of its creep characteristic; :mod:`trambogie.bogie.crosscheck`
refers the modes to that wheel's contact point (receptance modal mass) and splits their
damping by element.
"""


import pytest

from trambogie.bogie.crosscheck import leading_inner_modes, minimal_reference
from trambogie.minimal.params import load_minimal
from trambogie.scenario import load_scenario
from trambogie.scenario.runner import settled_in_curve


@pytest.fixture(scope="module")
def curve_modes():
    # the reference solver preset (h = 1e-4 s, geometrically exact 8-element axles): the
    # figures below are those of the verified model; the contact-point pick of the "rim"
    # mode among the near-degenerate leading/trailing pairs depends on the settled state
    sc = load_scenario("curve_entry_r25_4ms_generic", ["accuracy=reference"])
    model = settled_in_curve(sc, 0.5)
    return model, leading_inner_modes(model, with_budget=True)


def test_inner_contact_feeds_energy_like_the_minimal_models_falling_slope(curve_modes):
    # The minimal model's only energy source is the inner wheel's falling creep slope,
    # k2 k3 / V0 = -4925 N s/m (Table 1), a lateral damper at the rim's contact point.  The
    # detailed model's inner contact, linearised with its full creepage set (longitudinal,
    # lateral, spin) and Polach's law at its own operating point (normal force ~34 kN
    # instead of 35 kN, creepage and V0 from the simulation), must feed energy into both
    # lateral modes (negative budget entry), and as a damper at the contact point alone
    # (e_k / |u_R|^2, independent of the modal-mass definition) by about the same amount.
    # 25 %: the fit of Table 1's k2 to Polach's curve is itself only local (spec), and the
    # operating points differ by several per cent in normal force and creepage.  Measured:
    # -5.5 kN s/m in both modes (the contact's own lateral coefficient dFy/dvy is -3.5 kN s/m,
    # trambogie reduce; the rest is its dependence on the rim's other motions).
    model, modes = curve_modes
    ref = minimal_reference(load_minimal())["axle"]["creep_damping"]
    inner = f"contact_bogie1.axle1.{model.track.inner_side}"
    for key in ("axle", "rim"):
        assert modes[key].budget[inner] < 0, (key, modes[key].budget[inner])
        d = modes[key].point_damping(inner)
        assert d == pytest.approx(ref, rel=0.25), (key, d, ref)


def test_damping_budget_formula_reproduces_the_eigenvalue(curve_modes):
    # Formula check.  For the mass-normalised eigenvector z of lambda = sigma + j w,
    # z^H (lambda^2 M + lambda D + K) z = 0 gives exactly sigma = -e / (2 + Im z^H D z / w),
    # e = Re z^H D z + Im z^H K z / w: the budget's total (the energy split, scaled to the
    # receptance modal mass) must equal the modal damping d = -2 sigma m, i.e. predict the
    # eigenvalue through eq. (19), sigma = -d / (2m), to rounding (1e-6: z is accurate to
    # ~1e-12 of the largest stiffness terms, which cancel to the small damping part; the
    # old energy-mass version, sigma ~ -e/2, held only to ~0.3 %).
    # (The budget's rows sum to its total by construction, the "rest" row being the
    # remainder; that is not checked here.)
    _, modes = curve_modes
    for key, cm in modes.items():
        assert cm.budget["total"] == pytest.approx(cm.damping, rel=1e-6), key


def test_modes_in_the_minimal_models_frequency_bands(curve_modes):
    # Design check, not a validation: Table 1 was reduced from a detailed model so as to
    # meet its two lateral modes, 48.3 Hz (axle, hub with the rim) and 118.3 Hz (rim on its
    # layer), and the generic bogie is designed to meet them within 10 %
    # (models/tram_bogie_generic.toml).
    _, modes = curve_modes
    ref = minimal_reference(load_minimal())
    for key in ("axle", "rim"):
        assert modes[key].frequency_hz == pytest.approx(ref[key]["frequency_hz"], rel=0.10), key


def test_receptance_modal_masses_obey_the_inertance_sum_rule(curve_modes):
    # The receptance modal masses come from the state-space residues R_k of the inner rim's
    # driving-point receptance.  Exactly, sum_k R_k lambda_k = c M^-1 b (the high-frequency
    # inertance; trambogie.reduction.receptance): checked on the full linearisation to
    # rounding (1e-8 relative; 296 states), with the selected modes' masses among them.
    import numpy as np

    from trambogie.bogie.crosscheck import Linearisation
    model, modes = curve_modes
    lin = Linearisation(model)
    dec = lin.decomposition
    inertance = lin.row_rim @ np.linalg.solve(lin.M, lin.row_rim)
    assert dec.sum_rules()["inertance"].real == pytest.approx(inertance, rel=1e-8)
    for key, cm in modes.items():
        pair = min(dec.pairs, key=lambda p: abs(p.damped_frequency_hz - cm.frequency_hz))
        assert pair.mass == pytest.approx(cm.mass, rel=1e-9), key
