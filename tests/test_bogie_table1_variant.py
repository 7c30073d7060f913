"""Exploratory bogie variant matched to Table 1's modal quantities: its ~50 Hz mode self-excites.

Design tests (marked ``design``): the variant's three changes were searched for exactly this
instability (listed in its scenario file), so these tests confirm the choice, they do not
validate the model.  The shipped scenario curve_entry_r25_4ms_table1_modal (lighter hubs and
axlebridge at the same EI, softer primary lateral springs at the same loss factor) is the
generic bogie changed so that the leading inner
wheel's in-phase mode comes closer to Table 1's mode 1 seen from the inner contact.  Linearised
0.5 s into the R = 25 m curve as in tests/test_bogie_crosscheck.py, the inner wheel's falling
friction must then outweigh the rest of the vehicle's damping in that mode (the paper's
self-excitation), and in that mode only: no other mode between 20 and 200 Hz may be unstable
(lighter axlebridges destabilise a ~143 Hz hub-tilt mode as well, see the scenario file).
"""

import pytest

from trambogie.bogie.crosscheck import Linearisation, minimal_reference
from trambogie.scenario.runner import settled_in_curve
from trambogie.minimal.params import load_minimal
from trambogie.scenario import load_scenario

SCENARIO = "curve_entry_r25_4ms_table1_modal"  # the shipped scenario, by name
pytestmark = pytest.mark.design


@pytest.fixture(scope="module")
def curve_modes():
    sc = load_scenario(SCENARIO)
    model = settled_in_curve(sc, 0.5)
    lin = Linearisation(model)
    return [(lam, lin.contact_mode(lam, z)) for lam, z in lin.modes(20.0, 200.0)]


@pytest.mark.xfail(strict=True, reason=(
    "the variant's self-excitation relied on the axle damping that Exudyn's beam ignored "
    "(axle_damping_time was never applied, issue 10); with D = t K applied (1.6e-4 s) its "
    "in-phase mode decays (measured 45.99 Hz, -0.43 1/s). The Table 1 bogie is now the "
    "calibrated headline (tests/test_bogie_calibrate.py); this variant is kept as explored"))
def test_in_phase_axle_mode_is_self_excited_near_the_minimal_models_frequency(curve_modes):
    # The in-phase modes (hub moving with the rim, eta >= 0.5, the threshold of
    # trambogie.bogie.crosscheck) below 80 Hz: the leading and trailing axles' near-degenerate
    # pair.  The least damped of them must grow (Re lambda > 0, eigenvalue itself, no modal
    # approximation) at a frequency within 10 % of Table 1's mode 1 (48.3 Hz).
    ref = minimal_reference(load_minimal())["axle"]["frequency_hz"]
    in_phase = [(lam, cm) for lam, cm in curve_modes if cm.eta >= 0.5 and cm.frequency_hz < 80.0]
    assert in_phase, [round(cm.frequency_hz, 2) for _, cm in curve_modes]
    lam, cm = max(in_phase, key=lambda item: item[0].real)
    assert lam.real > 0.0, (cm.frequency_hz, lam.real)
    assert cm.frequency_hz == pytest.approx(ref, rel=0.10)
    # The modal damping at the inner contact is negative: the falling friction wins.
    assert cm.damping < 0.0


def test_no_other_mode_is_unstable(curve_modes):
    # Only the paper's ~50 Hz mode may be self-excited; a growing mode elsewhere in the band
    # (e.g. the hub-tilt mode near 140 Hz) would be a different, non-paper instability.
    others = [(lam, cm) for lam, cm in curve_modes if abs(cm.frequency_hz - 48.3) > 0.2 * 48.3]
    growing = [(round(cm.frequency_hz, 2), round(lam.real, 3)) for lam, cm in others
               if lam.real > 0.0]
    assert not growing
