"""The detailed bogie's point functions on the sweep engine (slow: each point settles the
Exudyn model in a curve, ~10 s of CPU).

Physics checked on a 2 x 2 map (R = 25, 200 m; 8, 14 km/h) computed by the real engine:

- rigid-bogie kinematics: the two wheelsets of a rigid bogie are parallel, so their angles
  of attack differ by the angle the track turns between them, aoa_L - aoa_T = -2a/R
  (a = half the wheelbase); the leading one is aoa_L = -a/R - (y_L - y_T)/(2a) with y the
  wheelsets' outward offsets: the closed form |aoa_L| = a/R = wheelbase/(2R) of a bogie
  whose axles sit at the same offset, plus the share of the lateral play they use;
- independently rotating wheels cannot steer by longitudinal creep, so the leading outer
  wheel runs on its flange in every curve, and |aoa_L| lies between a/R and a/R plus the
  whole play 2σ/(2a) (σ: flange clearance of the wheel-rail geometry, computed here from
  the profiles) plus the elastic deflection at the flanges;
- the inner wheel slides laterally with a creepage close to |aoa_L| (spec eq. (3):
  ν_y0 = -sin γ);
- the steady state does not depend on the integrator step (the settle step 5e-4 s).
"""

from __future__ import annotations

import math
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from trambogie.contact.profiles import grooved_rail, tram_wheel
from trambogie.contact.wheel import Wheelset
from trambogie.params import SCENARIOS_DIR
from trambogie.scenario import load_scenario
from trambogie.sweep import load_sweep, prepare, run_sweep
from trambogie.sweep.kinds import build_options, get_kind
from trambogie.viz.sweep_figures import write_sweep_figures

BASE = SCENARIOS_DIR / "curve_entry_r25_4ms.toml"

pytestmark = pytest.mark.slow

# Primary yaw compliance: the axles yaw against the frame under the flange force's and the
# spin creep's moments (~1 kN m on ~1e7 N m/rad of primary yaw stiffness): ~1e-4 rad.
YAW_TOL = 3e-4  # rad
# Elastic lateral deflection at the flanges beyond the geometric play: Hertz approach at
# the flange (~0.1 mm) and the resilient layer's axial deflection (~0.3 mm at 25 kN).
ELASTIC = 1e-3  # m


@pytest.fixture(scope="module")
def small_map(tmp_path_factory) -> tuple[list[dict], Path]:
    tmp = tmp_path_factory.mktemp("map")
    path = tmp / "map.toml"
    path.write_text(f"""
compute = "self_excitation"
base = "{BASE}"
[axes.radius]
values = [25.0, 200.0]
[axes.speed_kmh]
values = [8.0, 14.0]
[derived]
speed = "speed_kmh / 3.6"
""")
    out = tmp / "out"
    outcome = run_sweep(prepare(load_sweep(path)), out, workers=2)
    assert outcome.status == "completed" and outcome.failed == 0, outcome.failures
    return pq.read_table(out / "results.parquet").to_pylist(), out


def test_rigid_bogie_geometry_and_flange_contact(small_map):
    rows, _ = small_map
    from trambogie.vehicle.flat import to_flat
    model = to_flat(load_scenario(BASE).model)  # the two-axle bogie in flat names
    a = 0.5 * model.wheelbase
    sigma = Wheelset(tram_wheel(), grooved_rail(), model.wheel_radius, 1.435,
                     wheel_offset=0.5 * model.wheel_spacing).flange_contact_onset()
    assert 0.004 < sigma < 0.010  # sanity of the geometry: tram wheel in a grooved rail
    for r in rows:
        assert r["converged"], r
        R, aoa_l, aoa_t = r["radius"], r["aoa_leading"], r["aoa_trailing"]
        assert aoa_l - aoa_t == pytest.approx(-2.0 * a / R, abs=YAW_TOL)
        play = r["offset_leading"] - r["offset_trailing"]
        assert -aoa_l == pytest.approx(a / R + play / (2.0 * a), abs=YAW_TOL)
        assert r["flange_outer_leading"] and r["N_leading_outer_flange"] > 1e3
        assert a / R - YAW_TOL <= -aoa_l <= a / R + (2 * sigma + ELASTIC) / (2 * a) + YAW_TOL
        assert r["inner_creepage_lateral"] == pytest.approx(-aoa_l, rel=0.05, abs=1e-4)
        assert r["lateral_acceleration"] == pytest.approx(r["speed"] ** 2 / R)


def test_map_outputs_and_figures(small_map):
    rows, out = small_map
    for r in rows:
        assert 20.0 <= r["frequency_hz"] <= 200.0
        # polygon order (24) on the inner leading wheel's running circle
        assert r["polygon_order"] == pytest.approx(
            r["frequency_hz"] * math.pi * 0.68 / r["inner_rolling_speed"], rel=1e-9)
        assert r["self_excited_linear"] == (r["growth_rate_per_s"] > 0)
        # the minimal model sees the same operating point: its creepage is -sin(gamma)
        assert r["minimal_nu_y0"] == pytest.approx(-math.sin(r["aoa_leading"]), rel=1e-12)
    written = {p.name for p in write_sweep_figures(out, out / "figures")}
    assert {"curving_map.png", "self_excitation_map.png"} <= written


def test_steady_state_does_not_depend_on_the_settle_step():
    kind = get_kind("curving")
    params = {"radius": 25.0, "speed": 4.0}
    results = {}
    for step in (1e-4, 5e-4):
        options = build_options(kind, {"settle_step_size": step}, "test")
        results[step] = kind.compute(BASE, params, options, None)
    fine, coarse = results[1e-4], results[5e-4]
    assert fine["converged"] and coarse["converged"]
    # both are converged to the tolerances (2e-5 rad, 2e-5 m, 100 N per chunk)
    for name in ("aoa_leading", "aoa_trailing"):
        assert coarse[name] == pytest.approx(fine[name], abs=4e-5)
    for name in ("offset_leading", "offset_trailing"):
        assert coarse[name] == pytest.approx(fine[name], abs=4e-5)
    for name in (k for k in fine if k.startswith("N_")):
        assert coarse[name] == pytest.approx(fine[name], abs=200.0)
    assert coarse["curving_regime"] == fine["curving_regime"]


@pytest.mark.parametrize("preset", ["curving_map", "self_excitation_map"])
def test_shipped_preset_runs_by_name_on_a_coarse_grid(preset, tmp_path, capsys):
    """The presets themselves (by name, as from an installed package) on the coarse grid of
    CI: two radii of the log axis (15 m and 1000 m) on the 10 km/h line, 2 workers.  The
    full 240-point grids are the documented commands (README)."""
    import json

    from trambogie.cli import main

    assert main(["sweep", preset, "--num", "radius=2", "--set", "speed_kmh=10",
                 "--workers", "2", "--out", str(tmp_path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "completed" and out["computed"] == 2 and out["failed"] == 0
    rows = {r["radius"]: r for r in pq.read_table(tmp_path / "results.parquet").to_pylist()}
    assert set(rows) == {15.0, 1000.0}
    # the tight curve wedges the bogie (constrained: outer leading + inner trailing flange),
    # the wide one runs on the outer leading flange alone (the regimes of Fig. 2)
    assert rows[15.0]["curving_regime"].startswith("diagonal")
    assert rows[1000.0]["curving_regime"].startswith("leading flange")
    assert abs(rows[15.0]["aoa_leading"]) > 10 * abs(rows[1000.0]["aoa_leading"])
    if preset == "self_excitation_map":
        assert all(20.0 <= r["frequency_hz"] <= 200.0 for r in rows.values())
