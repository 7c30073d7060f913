"""A suspension template of branch `elements` in a whole vehicle (issue 12: a contributor's
element type, registered by one line, fills a slot of the model file).

The generic bogie's four primaries switched from the linear ``bushing`` to
``nonlinear_bushing`` without tables (every direction linear with the same k and d) are the
same physical element: the curve entry must agree with the linear run to the solver's
tolerance.  What this checks is the plumbing (the slot takes any suspension template, the
type switch by ``--set`` keeps the shared keys, the element's frame and its compiled force
law match RigidBodySpringDamper's), not a physical prediction: a design/regression test.

Tolerance: the two force laws are evaluated by different code (Exudyn's C++ spring-damper
vs a compiled symbolic expression), so they agree to round-off per evaluation; the fast
preset's modified Newton (relative tolerance ~1e-8) may then stop at another iterate, so
the time series agree to ~1e-8 of their range, not to the last bit: 1e-6 leaves two orders
of margin and is still four orders below what a 1 % change of the lateral primary
stiffness does to the leading wheel's lateral force.
"""

from __future__ import annotations

import numpy as np
import pytest

from trambogie.scenario import load_scenario
from trambogie.scenario.runner import CURVE_LEAD, build_model

SCENARIO = "curve_entry_r25_4ms_generic"
DURATION_S = 0.3
PERIOD_S = 0.005
KEYS = ("contact.{w}.normal_force", "contact.{w}.creep_force")


def _run(overrides: tuple[str, ...]) -> tuple[dict[str, np.ndarray], object]:
    scenario = load_scenario(SCENARIO, overrides)
    s0 = scenario.track().curve_entry - scenario.model.front_extent - CURVE_LEAD
    model = build_model(scenario, s0)
    model.static_equilibrium()
    samples: list[dict] = []
    model.run(DURATION_S, PERIOD_S, samples.append)
    out = {}
    for w in model.wheel_names:
        for key in KEYS:
            k = key.format(w=w)
            out[k] = np.asarray([s[k] for s in samples], dtype=float)
    for a in model.axle_names:
        out[f"aoa.{a}"] = np.asarray([s[f"aoa.{a}"] for s in samples])
    return out, model


@pytest.mark.design
def test_primary_as_nonlinear_bushing_without_tables_is_the_linear_bushing():
    linear, _ = _run(())
    switched, model = _run(("primary.type=nonlinear_bushing",))
    # the switch reached all four primaries (one element per side and axle)
    assert model.vehicle.axles[0].primary.type == "nonlinear_bushing"
    assert all(a.primary.type == "nonlinear_bushing" for a in model.vehicle.axles)
    for key, ref in linear.items():
        scale = float(np.max(np.abs(ref)))
        assert scale > 0, key
        err = float(np.max(np.abs(switched[key] - ref))) / scale
        assert err < 1e-6, f"{key}: {err:.3g} of its range"
