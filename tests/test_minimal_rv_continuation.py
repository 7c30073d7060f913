"""The minimal model's Hopf curve over curve radius and speed with the detailed bogie's angle
of attack γ(R, V) and normal force F_N(R, V) interpolated from its steady-curving map
(issue 13, maps 3 and 4: ``trambogie minimal bifurcation2 --curving RESULTS``).

The table ``tests/data/curving_map_generic.parquet`` holds the curving columns of a real
map: ``trambogie sweep self_excitation_map --workers 2`` (240 points, R = 15 … 1000 m,
4 … 100 km/h up to v²/R = 0.8 m/s², generic bogie, Polach μ0 = 0.35, A = 0.36, B = 0.7;
code version 0.1.0+26486526465c0c90, 4043 s wall on 2 cores), with its map-3 columns
(``minimal_*``: the minimal model evaluated point by point at the stored γ, F_N).

Known answers:

- Routh–Hurwitz: H_3 = a1 a2 a3 − a0 a3² − a1² a4 = 0 at every point of the continued curve,
  with γ, F_N interpolated there and the coefficients a_i from :mod:`trambogie.minimal.linear`
  (not the continuation's augmented system);
- the Hopf frequency solves a3 = a1 ω² (imaginary part of the characteristic equation,
  a0 = m_A m_R the leading coefficient); and because R, V, γ and F_N enter eq. (7) only
  through the creep damping κ = (∂F_y/∂ν_y)/V_0 of the rim, the Hopf curve is the level set
  κ(R, V) = κ_H of the one-parameter Hopf value: κ and the frequency are the same at every
  point of the curve;
- at the stored points the interpolant returns the stored values, so the Routh–Hurwitz
  class of the family there is the point-wise map-3 result stored in the table.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from trambogie.cli import main
from trambogie.minimal import linear
from trambogie.minimal.bifurcation2 import Family2, two_parameter_diagram
from trambogie.minimal.params import load_minimal
from trambogie.params import with_values
from trambogie.sweep.curving_table import CurvingTable, load_curving_table, track_centre

TABLE = Path(__file__).parent / "data" / "curving_map_generic.parquet"
BASE = load_minimal()


@pytest.fixture(scope="module")
def table() -> CurvingTable:
    return load_curving_table(TABLE)


@pytest.fixture(scope="module")
def diagram(table):
    family = Family2(BASE, "polach", ("rC", "v_outer"), derived=table.overrides(BASE.l))
    return two_parameter_diagram(family, table.outer_box(BASE.l), lpc=False)


def _linear(table: CurvingTable, rC: float, v_outer: float) -> linear.LinearSystem:
    """Eq. (7) with γ, F_N interpolated at (rC, v_outer), the parameter set built by hand."""
    radius, speed = track_centre(rC, v_outer, BASE.l)
    p = with_values(BASE, "test", rC=rC, v_outer=v_outer,
                    gamma=float(table.gamma_at(radius, speed)[0]),
                    FN=float(table.normal_force_at(radius, speed)[0]))
    return linear.linearise(p, "polach")


def test_interpolant_passes_through_the_stored_points_and_predicts_left_out_ones(table):
    assert np.allclose(table.gamma_at(table.radius, table.speed), table.gamma, rtol=1e-9)
    assert np.allclose(table.normal_force_at(table.radius, table.speed), table.normal_force,
                       rtol=0, atol=1e-4)
    assert table.inside(table.radius, table.speed).all()
    # leave every 5th point out: the others predict it.  Bounds: the steady states are
    # converged to 2e-5 rad in γ and 100 N in the normal forces (detailed_points), i.e. up
    # to 1 % of γ at the widest curves (2 mrad), and the kink where the diagonal position
    # ends (R ≈ 120 m) is rounded over one grid spacing: measured at most 1.24 % in γ (at
    # R = 110 m, next to the kink; median 0.035 %) and 21 N (of 34 kN) in F_N.
    for k in range(0, len(table.radius), 5):
        keep = np.arange(len(table.radius)) != k
        sub = CurvingTable(table.radius[keep], table.speed[keep], table.gamma[keep],
                           table.normal_force[keep], "test")
        r, v = table.radius[k], table.speed[k]
        assert sub.gamma_at(r, v)[0] == pytest.approx(table.gamma[k], rel=0.02)
        assert sub.normal_force_at(r, v)[0] == pytest.approx(table.normal_force[k], abs=100.0)


def test_extrapolation_is_flagged_outside_the_stored_points(table):
    # beyond the map's v²/R <= 0.8 m/s², below its 4 km/h line and outside 15 … 1000 m
    assert not table.inside([25.0, 100.0, 500.0, 12.0, 1200.0],
                            [10.0, 12.0, 0.5, 2.0, 5.0]).any()
    # a power law of R beyond the largest radius: |γ| keeps falling
    assert abs(table.gamma_at(2000.0, 5.0)[0]) < abs(table.gamma_at(1000.0, 5.0)[0])


def test_hopf_curve_satisfies_routh_hurwitz_with_the_interpolated_angle_of_attack(
        table, diagram):
    (curve,) = diagram.hopf
    assert len(curve) > 50
    omegas, kappas = [], []
    for rC, v in curve.parameters:
        system = _linear(table, rC, v)
        a = linear.system_coefficients(system)
        kappas.append(system.kappa)
        # |H3| relative to the size of its terms: the Hopf system is solved to ~1e-10, the
        # coefficients are O(1e12…1e20): 1e-8 leaves four decades to spare
        assert abs(linear.hurwitz_h3(a)) <= 1e-8 * abs(a[1] * a[2] * a[3])
        omegas.append(np.sqrt(a[3] / a[1]))
    f = np.array(omegas) / (2 * np.pi)
    assert curve.values["frequency_hz"] == pytest.approx(f, rel=1e-6)
    # the level set of the creep damping: one κ and one frequency along the whole curve
    # (to the Hopf system's solution accuracy, ~1e-9 relative)
    assert np.ptp(kappas) <= 1e-6 * abs(np.mean(kappas))
    assert np.ptp(f) <= 1e-6 * f.mean()
    assert 40.0 < f.mean() < 60.0      # the paper's ~50 Hz self-excited vibration


def test_hopf_curve_bounds_the_pointwise_minimal_map(table, diagram):
    """The steady state of the family at each stored point has the Routh–Hurwitz class the
    map-3 computation stored there; the continued curve separates the two classes."""
    rows = pq.read_table(TABLE).to_pydict()
    family = diagram.family
    checked = 0
    for R, v, stab, growth in zip(rows["radius"], rows["speed"], rows["minimal_stability"],
                                  rows["minimal_growth_rate_per_s"], strict=True):
        if abs(growth) < 1e-3:     # 1/s: too close to the boundary to tell by a sign
            continue
        rC = R + 0.5 * BASE.l
        cls = linear.CLASS_NAMES[family.stability_class((rC, v * rC / R))]
        assert cls == stab, (R, v)
        checked += 1
    assert checked > 200
    # the unstable points lie on the small-radius, low-speed side of the curve (the curve
    # runs from R = 15 m at the limit speed round to R ~ 180 m and back to the 4 km/h line)
    (curve,) = diagram.hopf
    radius, _ = track_centre(curve.parameters[:, 0], curve.parameters[:, 1], BASE.l)
    unstable = [R for R, s in zip(rows["radius"], rows["minimal_stability"], strict=True)
                if s != "stable"]
    assert max(unstable) < radius.max() < 1.2 * max(unstable)


def test_cli_curving_plane_json_curves_and_figure(capsys, tmp_path):
    assert main(["minimal", "bifurcation2", "--curving", str(TABLE), "--no-lpc",
                 "--out", str(tmp_path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert (tmp_path / "hopf_0.npz").is_file()
    assert (tmp_path / "rv_hopf.png").stat().st_size > 20_000
    assert json.loads((tmp_path / "summary.json").read_text())["curving"]["points"] == 240
    assert out["parameters"] == ["rC", "v_outer"]
    assert out["curving"]["points"] == 240
    pts = out["hopf_curves"][0]["points"]
    assert {"radius", "speed", "gamma", "FN", "inside_table"} <= set(pts[0])
    # inside the stored points' hull: within 15 … 1000 m, from the 4 km/h line up to the
    # map's v²/R <= 0.8 m/s² (the hull's edges run between grid points below that line)
    for p in pts:
        a_lat = p["speed"] ** 2 / p["radius"]
        if a_lat > 0.81:
            assert not p["inside_table"], p
        elif a_lat < 0.6 and p["speed"] > 1.15 and 15.5 < p["radius"] < 990:
            assert p["inside_table"], p
    assert 0 < sum(p["inside_table"] for p in pts) < len(pts)


@pytest.mark.parametrize("make, word", [
    (lambda d: d / "missing.parquet", "no such file"),
    (lambda d: _write(d, {"radius": [1.0], "speed": [2.0]}), "no column"),
    (lambda d: _write(d, {"radius": [20.0, 30.0], "speed": [2.0, 3.0],
                          "aoa_leading": [-0.04, -0.03],
                          "inner_normal_force": [3e4, 3e4]}), "converged points"),
])
def test_cli_bad_table_is_one_clear_error(tmp_path, capsys, make, word):
    assert main(["minimal", "bifurcation2", "--curving", str(make(tmp_path))]) == 2
    err = capsys.readouterr().err
    assert word in err and "Traceback" not in err


def _write(d: Path, cols: dict) -> Path:
    import pyarrow as pa

    path = d / "t.parquet"
    pq.write_table(pa.table(cols), path)
    return path


def test_cli_text_names_the_table_and_the_extrapolated_points(capsys):
    from trambogie.commands.minimal_bifurcation2 import _lines

    result = json.loads(json.dumps({
        "parameters": ["rC", "v_outer"], "range": [[15.75, 1000.75], [1.1, 27.8]],
        "start": 4.15, "law": "polach", "messages": [], "bautin": [], "bogdanov_takens": [],
        "zero_hopf": [], "lpc_curves": [], "wall_time_s": 1.0, "cpu_time_s": 1.0,
        "curving": {"source": "t.parquet", "points": 240, "radius_range": [15, 1000],
                    "speed_range": [1.1, 27.8], "interpolation": "cubic RBF"},
        "hopf_curves": [{"stop_reasons": ["parameter_range", "parameter_range"], "points": [
            {"rC": 15.75, "v_outer": 2.2, "radius": 15.0, "speed": 2.1, "gamma": -0.067,
             "FN": 33369.0, "frequency_hz": 48.36, "hurwitz_h3_relative": 1e-10,
             "inside_table": True},
            {"rC": 100.75, "v_outer": 10.0, "radius": 100.0, "speed": 9.9, "gamma": -0.016,
             "FN": 34200.0, "frequency_hz": 48.36, "hurwitz_h3_relative": 1e-10,
             "inside_table": False}]}]}))
    text = "\n".join(_lines(result))
    assert "gamma(R, v), FN(R, v) from t.parquet (240 points" in text
    assert "(extrapolated)" in text and "1 of 2 points outside the table" in text


def test_preset_minimal_rv_map_on_two_workers_agrees_with_the_continued_curve(
        tmp_path, diagram):
    """The shipped preset ``minimal_rv_map`` (20 x 20 points, a 2-worker LocalCluster, a few
    seconds) on this table: each grid point is unstable exactly when it lies inside the
    region the continued Hopf curve cuts off the small-radius, low-speed corner."""
    from matplotlib.path import Path as Polygon

    from trambogie import resources
    from trambogie.params import MODELS_DIR
    from trambogie.sweep import load_sweep, prepare, run_sweep

    text = (resources.data_dir("sweeps") / "minimal_rv_map.toml").read_text()
    sweep = tmp_path / "minimal_rv_map.toml"
    sweep.write_text(text.replace('curving = "results/sweeps/self_excitation_map"',
                                  f'curving = "{TABLE}"').replace(
        '"../models/minimal_baseline.toml"', f'"{MODELS_DIR / "minimal_baseline.toml"}"'))
    outcome = run_sweep(prepare(load_sweep(sweep)), tmp_path / "out", workers=2)
    assert outcome.status == "completed" and outcome.computed == 400 and outcome.failed == 0
    rows = pq.read_table(tmp_path / "out" / "results.parquet").to_pylist()
    (curve,) = diagram.hopf
    radius, speed = track_centre(curve.parameters[:, 0], curve.parameters[:, 1], BASE.l)
    # close the curve along the bottom of the map (it runs from the left edge R = 15 m round
    # to the slowest speed line); in (ln R, v), where it is smooth
    corner = [(np.log(radius[-1]), 0.0), (np.log(0.99 * radius[0]), 0.0),
              (np.log(0.99 * radius[0]), speed[0])]
    region = Polygon(np.vstack([np.column_stack([np.log(radius), speed]), corner]))
    decided = 0
    for r in rows:
        # the interpolated gamma, FN at the point (the table's, not the model file's)
        assert r["gamma"] == pytest.approx(float(_table_gamma(r["radius"], r["speed"])))
        if abs(r["growth_rate_per_s"]) < 0.02:   # 1/s: within ~one grid step of the curve
            continue
        inside = region.contains_point((np.log(r["radius"]), r["speed"]))
        assert inside == (r["growth_rate_per_s"] > 0), (r["radius"], r["speed_kmh"])
        decided += 1
    assert decided > 350


def _table_gamma(radius: float, speed: float) -> float:
    return load_curving_table(TABLE).gamma_at(radius, speed)[0]


def test_cli_curving_with_other_parameters_is_one_clear_error(capsys):
    assert main(["minimal", "bifurcation2", "--curving", str(TABLE),
                 "--parameters", "cA_scale", "mu0"]) == 2
    err = capsys.readouterr().err
    assert "--curving: continues in rC v_outer" in err and "Traceback" not in err
