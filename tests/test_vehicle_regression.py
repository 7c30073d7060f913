"""Regression: the bogies written in the vehicle format (trambogie-vehicle/1) give the
numbers the flat parameter files gave (issue 12, "same results to round-off").

The reference data (tests/data/vehicle_regression_<scenario>.npz) were made on main at
6e3d5f8, before the vehicle format existed, by ``python tests/test_vehicle_regression.py
--write`` (the same collector as below: it reads parts by their order, not by name, so
that it runs on both the old and the new naming).  Each run: static equilibrium with the
leading axle 0.05 m before the R = 25 m curve (fast preset), 0.5 s into the curve sampled
every 10 ms (flange contact, creep saturation and the axle bending all active), then the
modes of the linearisation about that state (the state of ``trambogie modes``), and the
modes on the straight about the static equilibrium at the scenario's start.

Tolerances: locally the assembly makes the same Exudyn objects in the same order, so the
results agree to the last bit.  On another machine, OpenBLAS may pick other kernels: the
round-off then differs at 1e-16 relative per operation, and the modified Newton iteration
(relative tolerance ~1e-8 of the fast preset) may take another number of iterations at a
step, which moves the state by up to its tolerance.  So arrays are compared to 1e-5 of
their own range (three orders above Newton's tolerance, three orders below what a 0.1 %
change of any parameter does to them), frequencies to 1e-5 relative and damping ratios
to 1e-4 absolute.  A design/regression test: it confirms previously computed figures of
our own models, not an independent reference.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

DATA = Path(__file__).parent / "data"
SCENARIOS = ("curve_entry_r25_4ms_generic", "curve_entry_r25_4ms")
SETTLE_S = 0.5
PERIOD_S = 0.01
FMAX_HZ = 200.0
REL_ARRAY = 1e-5
REL_FREQUENCY = 1e-5
ABS_DAMPING = 1e-4


def collect(scenario_name: str) -> dict[str, np.ndarray]:
    """Arrays of one run (module docstring), keyed by part order, not part names."""
    from trambogie.scenario import load_scenario
    from trambogie.scenario.runner import CURVE_LEAD, build_model

    scenario = load_scenario(scenario_name)
    s0 = scenario.track().curve_entry - scenario.model.front_extent - CURVE_LEAD
    model = build_model(scenario, s0)
    loads = model.static_equilibrium()
    samples: list[dict] = []
    model.run(SETTLE_S, PERIOD_S, samples.append)
    wheels = list(model.h.contacts)
    axles = list(model.h.axles)
    bodies = list(model.sampler.body_names)
    out = {"static_load": np.array([loads[w] for w in wheels])}
    stack = {
        "normal_force": [[smp[f"contact.{w}.normal_force"] for w in wheels] for smp in samples],
        "creep_force": [[smp[f"contact.{w}.creep_force"] for w in wheels] for smp in samples],
        "spin": [[smp[f"wheel.{w}.spin_angle"] for w in wheels] for smp in samples],
        "aoa": [[smp[f"aoa.{a}"] for a in axles] for smp in samples],
        "centreline": [np.concatenate([smp[f"axle.{a}.centreline"].ravel() for a in axles])
                       for smp in samples],
        "body_position": [[smp[f"body.{b}.position"] for b in bodies] for smp in samples],
        "body_rotation": [[smp[f"body.{b}.rotation"] for b in bodies] for smp in samples],
        "yRc_dot": [smp["yRc_dot"] for smp in samples],
        "t": [smp["t"] for smp in samples],
    }
    out.update({k: np.asarray(v, dtype=float) for k, v in stack.items()})
    modes = [m for m in model.modes("curve") if m.frequency_hz <= FMAX_HZ]
    out["mode_frequency"] = np.array([m.frequency_hz for m in modes])
    out["mode_damping"] = np.array([m.damping_ratio for m in modes])
    straight = build_model(scenario)
    straight.static_equilibrium()
    modes = [m for m in straight.modes("straight") if m.frequency_hz <= FMAX_HZ]
    out["straight_mode_frequency"] = np.array([m.frequency_hz for m in modes])
    out["straight_mode_damping"] = np.array([m.damping_ratio for m in modes])
    return out


def compare(after: dict[str, np.ndarray], before: dict[str, np.ndarray]) -> dict[str, tuple]:
    """{array: (max abs difference, max abs difference / range of the reference)}."""
    out = {}
    for key, ref in before.items():
        new = after[key]
        assert new.shape == ref.shape, f"{key}: shape {new.shape} != reference {ref.shape}"
        diff = float(np.max(np.abs(new - ref))) if ref.size else 0.0
        scale = float(np.max(np.abs(ref))) if ref.size else 1.0
        out[key] = (diff, diff / scale if scale > 0 else diff)
    return out


@pytest.mark.design
@pytest.mark.parametrize("scenario_name", SCENARIOS)
def test_vehicle_format_reproduces_flat_bogie(scenario_name):
    with np.load(DATA / f"vehicle_regression_{scenario_name}.npz") as ref:
        before = {k: ref[k] for k in ref.files}
    after = collect(scenario_name)
    diffs = compare(after, before)
    for key, (_, rel) in diffs.items():
        if key.endswith(("mode_frequency", "mode_damping")):
            continue
        assert rel <= REL_ARRAY, f"{key}: differs by {rel:.3g} of its range from the flat file's"
    for where in ("", "straight_"):
        np.testing.assert_allclose(after[f"{where}mode_frequency"],
                                   before[f"{where}mode_frequency"], rtol=REL_FREQUENCY)
        np.testing.assert_allclose(after[f"{where}mode_damping"], before[f"{where}mode_damping"],
                                   atol=ABS_DAMPING)


if __name__ == "__main__":  # python tests/test_vehicle_regression.py --write | --compare
    for name in SCENARIOS:
        path = DATA / f"vehicle_regression_{name}.npz"
        arrays = collect(name)
        if "--write" in sys.argv:
            np.savez_compressed(path, **arrays)
            print(f"wrote {path}")
        else:
            with np.load(path) as ref:
                for key, (diff, rel) in compare(arrays, {k: ref[k] for k in ref.files}).items():
                    print(f"{name:32s} {key:16s} max|diff| {diff:.3g}  relative {rel:.3g}")
