"""Rerun recordings of runs, read back with rerun's own chunk reader (rerun-sdk 0.41).

rerun 0.41 has no ``rerun.dataframe`` module; its dataframe query (``ChunkStore.reader``)
needs the optional ``datafusion`` package, which is not a dependency.  The tests read the
.rrd with ``rerun.chunk.RrdReader(...).stream()`` and the chunks' Arrow record batches —
the same data the viewer and the dataframe API see.

Runs:

- minimal: a real ``trambogie.minimal.simulate`` run (bilinear law, 1.5 c_A, which grows
  at σ ≈ 1.1 1/s and reaches its limit cycle within 4 s);
- detailed, real: ``trambogie run curve_entry_r25_4ms --rrd`` shortened
  with ``--set`` to 0.16 s (curve entry at 0.05 s), about 10 s of wall time: the whole
  chain from the runner's results to the recording;
- detailed, kinematic: a results directory written by the real writer
  (:class:`trambogie.scenario.results.ResultsWriter`) from a kinematically prescribed
  bogie on a real :class:`trambogie.track.Track` (rigid bogie following the centre line,
  a 48 Hz lateral rim oscillation, flange contact, constant contact forces), for what a
  0.16 s real run does not reach (flange contact, visible vibration, a track without
  ``straight_length`` in the summary).

What is checked is that the recording shows exactly what the results directory holds, and
the track geometry.
"""

from __future__ import annotations

import colorsys
import json
import math
import tomllib
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest
import rerun.chunk as rc
from scipy.spatial.transform import Rotation

from trambogie.contact.wheel import GAUGE_HEIGHT
from trambogie.cli import main
from trambogie.creep import bilinear_force
from trambogie.errors import UserError
from trambogie.minimal.modal import limit_cycle_prediction
from trambogie.minimal.params import load_minimal
from trambogie.minimal.simulate import DEFAULT_OUTPUT_STEP, DEFAULT_STEP, save, simulate
from trambogie.resources import shipped_file
from trambogie.scenario.results import ResultsWriter
from trambogie.track import Track
from trambogie.viz import rerun_log, run_data, scene
from trambogie.viz.rerun_log import log_detailed_run, log_minimal_run

SCENARIO = shipped_file("scenarios", "curve_entry_r25_4ms")
SHORT_RUN = ("curve_entry_time=0.05", "transient=0.0", "steady_window=0.05", "t_end=0.16")
# float32 in Rerun's 3D components: 2^-24 relative; positions here are below 40 m.
F32_ATOL_M = 40.0 * 2.0**-23
NS = 1e-9

# ---- reading a recording back --------------------------------------------------------


def read_rrd(path: Path) -> dict[str, dict]:
    """{entity path: {"static": {component: value}, "temporal": {column: list}}}."""
    out: dict[str, dict] = {}
    for chunk in rc.RrdReader(path).stream():
        entry = out.setdefault(chunk.entity_path, {"static": {}, "temporal": {}})
        batch = chunk.to_record_batch()
        for name in batch.schema.names:
            if name.startswith("rerun.controls"):
                continue
            column = batch.column(name)
            if pa.types.is_duration(column.type):  # integer nanoseconds
                column = column.cast(pa.int64())
            values = column.to_pylist()
            if chunk.is_static:
                entry["static"][name] = values[-1]
            else:
                entry["temporal"].setdefault(name, []).extend(values)
    return out


def temporal(rec: dict, path: str, component: str):
    """(sim_time [s], step, values) of a temporal column, sorted by time."""
    cols = rec[path]["temporal"]
    t = np.asarray(cols["sim_time"], dtype=np.int64) * NS
    order = np.argsort(t, kind="stable")
    values = [cols[component][i] for i in order]
    return t[order], np.asarray(cols["step"])[order], values


def scalars(rec: dict, path: str):
    t, step, values = temporal(rec, path, "Scalars:scalars")
    return t, step, np.array([v[0] for v in values])


# ---- runs -------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def minimal_run(tmp_path_factory) -> Path:
    params = load_minimal(overrides=["cA=7.8e7"])
    out = tmp_path_factory.mktemp("minimal_run")
    save(simulate(params, law="bilinear", duration=4.0), out)
    return out


@pytest.fixture(scope="module")
def minimal_rrd(minimal_run, tmp_path_factory) -> Path:
    rrd = tmp_path_factory.mktemp("rrd") / "minimal.rrd"
    log_minimal_run(minimal_run, rrd=str(rrd))
    return rrd


KIN = dict(speed=4.0, curve_entry_time=0.4, radius=25.0, curve_length=20.0, t_end=1.2,
           output_period=1e-3, axle_offset=1.0, f_rim=48.0, rim_amp=2e-4, bend_amp=1e-4)
AXLES = ("bogie1.axle1", "bogie1.axle2")
WHEELS = ("bogie1.axle1.left", "bogie1.axle1.right", "bogie1.axle2.left", "bogie1.axle2.right")


def write_kinematic_run(out_dir: Path, t_end: float = KIN["t_end"]) -> Path:
    """A detailed results directory (real writer) of a bogie following the track exactly.

    The straight is ``speed·curve_entry_time + axle_offset`` long, as the scenario
    convention makes it; the summary's scenario tables carry no ``straight_length`` (as
    ``Scenario.resolved()``), so the viewer must derive it.
    """
    k = KIN
    track = Track(straight_length=k["speed"] * k["curve_entry_time"] + k["axle_offset"],
                  radius=k["radius"], curve_length=k["curve_length"])
    writer = ResultsWriter(out_dir, static={
        "body_names": ["carbody", "bogie1.frame", *AXLES]
        + [f"{w}.{p}" for w in WHEELS for p in ("hub", "rim")],
        "axle_names": list(AXLES), "wheel_names": list(WHEELS)}, flush_interval=None)
    n = int(round(t_end / k["output_period"])) + 1
    for i in range(n):
        t = i * k["output_period"]
        writer.add(kinematic_sample(track, t, i))
    writer.finish({
        "status": "completed", "message": "", "curve_entry_time_s": k["curve_entry_time"],
        "wall_time_s": 10.0, "simulated_time_s": t_end,
        "scenario": {"running": {"speed": k["speed"]},
                     "track": {"curve_entry_time": k["curve_entry_time"],
                               "radius": k["radius"], "curve_length": k["curve_length"],
                               "curve_direction": "left", "transition_length": 0.0,
                               "gauge": track.gauge},
                     "contact": {"method": "polach", "mu0": 0.3, "A": 0.2, "B": 0.7,
                                 "kA": 1.0, "kS": 1.0}},
    })
    return out_dir


def kinematic_sample(track: Track, t: float, i: int) -> dict:
    k = KIN
    s = k["speed"] * t
    w = 2 * math.pi * k["f_rim"]
    in_curve = t > k["curve_entry_time"]
    vib = k["rim_amp"] * math.sin(w * t) if in_curve else 0.0
    sample = {"t": t, "step": 10 * i, "track_s": s, "yRc_dot": w * k["rim_amp"] * math.cos(w * t)
              * in_curve, "aoa.bogie1.axle1": -0.04 * in_curve, "aoa.bogie1.axle2": 0.01 * in_curve}

    def pose(s_at, lateral=0.0, z=0.0):
        origin, R = track.frame(s_at)
        return track.to_global(s_at, lateral, z), np.asarray(R)

    for name, s_at, z in (("carbody", s, 1.6), ("bogie1.frame", s + 0.0, 0.55)):
        p, R = pose(s_at, 0.0, z)
        sample[f"body.{name}.position"], sample[f"body.{name}.rotation"] = p, R
    for axle, offset in zip(AXLES, (k["axle_offset"], k["axle_offset"] - 1.8), strict=True):
        s_ax = s + offset
        pts = [pose(s_ax, y, 0.3)[0] for y in np.linspace(-0.75, 0.75, 9)]
        bend = k["bend_amp"] * math.sin(w * t)
        pts = np.array(pts)
        _, R_ax = pose(s_ax)
        pts += bend * np.sin(np.linspace(0, math.pi, 9))[:, None] * R_ax[:, 1]
        sample[f"axle.{axle}.centreline"] = pts
        sample[f"axle.{axle}.bending"] = bend
        for side, sign in (("left", 1.0), ("right", -1.0)):
            wheel = f"{axle}.{side}"
            hub, R = pose(s_ax, sign * 0.75, 0.3)
            sample[f"body.{wheel}.hub.position"], sample[f"body.{wheel}.hub.rotation"] = hub, R
            rim = hub + (vib if wheel == "bogie1.axle1.left" else 0.0) * R[:, 1]
            sample[f"body.{wheel}.rim.position"], sample[f"body.{wheel}.rim.rotation"] = rim, R
            active = np.array([True, wheel == "bogie1.axle1.right" and in_curve, False])
            point = pose(s_ax, sign * track.gauge / 2)[0]
            sample[f"contact.{wheel}.active"] = active
            sample[f"contact.{wheel}.position"] = np.array([point, point + [0, 0, -0.01], point])
            sample[f"contact.{wheel}.normal"] = np.tile([0.0, 0.0, 1.0], (3, 1))
            sample[f"contact.{wheel}.normal_force"] = np.array([35e3, 20e3, 0.0]) * active
            nu = 0.04 + vib * w / 4.0 if in_curve else 0.0
            creep = np.zeros((3, 3))
            creep[0, 1] = nu
            force = np.zeros((3, 3))
            force[0] = [800.0, bilinear_force(nu, 35e3, 0.345, -0.0033, 5.8333e6)[0], 0.0]
            sample[f"contact.{wheel}.creepage"] = creep * active[:, None]
            sample[f"contact.{wheel}.creep_force"] = force * active[:, None]
            sample[f"contact.{wheel}.lateral_position_rail"] = np.zeros(3)
    return sample


@pytest.fixture(scope="module")
def detailed_run(tmp_path_factory) -> Path:
    return write_kinematic_run(tmp_path_factory.mktemp("detailed_run"))


@pytest.fixture(scope="module")
def detailed_recordings(detailed_run, tmp_path_factory) -> dict[float, dict]:
    out = {}
    for factor in (1.0, 50.0):
        rrd = tmp_path_factory.mktemp("rrd") / f"detailed_x{factor:g}.rrd"
        log_detailed_run(detailed_run, rrd=str(rrd), exaggeration=factor)
        out[factor] = read_rrd(rrd)
    return out


def real_detailed_run(tmp_path_factory) -> tuple[Path, Path]:
    """(results dir, .rrd) of a short real curve-entry run, made once per test session."""
    base = tmp_path_factory.getbasetemp() / "real_detailed"
    out, rrd = base / "results", base / "run.rrd"
    if not rrd.exists():
        argv = ["run", str(SCENARIO), "--out", str(out), "--rrd", str(rrd)]
        for item in SHORT_RUN:
            argv += ["--set", item]
        assert main(argv) == 0
    return out, rrd


@pytest.fixture(scope="module")
def real_run(tmp_path_factory) -> tuple[Path, dict]:
    out, rrd = real_detailed_run(tmp_path_factory)
    return out, read_rrd(rrd)


# ---- real detailed run --------------------------------------------------------------------


def test_real_run_recording_has_every_body_wheel_and_plot(real_run):
    out, rec = real_run
    with np.load(out / "timeseries.npz") as npz:
        bodies = [str(b) for b in npz["body_names"]]
        wheels = [str(w) for w in npz["wheel_names"]]
    axles = [str(a) for a in np.load(out / "timeseries.npz")["axle_names"]]
    expected = {f"/world/bodies/{b}" for b in bodies if b not in axles}
    expected |= {f"/world/contacts/{w}/{c}" for w in wheels
                 for c in ("points", "normal_force", "creep_force")}
    expected |= {f"/plots/creepage/{w}/tread" for w in wheels}
    expected |= {"/world/axles/bogie1.axle1", "/world/track/rail_left/lines",
                 "/world/track/curve_entry", "/plots/vRc/measured", "/plots/aoa/bogie1.axle2",
                 "/plots/bending/bogie1.axle1", "/characteristic/law", "/spectrum/psd", "/summary"}
    assert expected <= set(rec)


def blueprint_views(rrd: Path) -> dict[str, str]:
    """{space origin: view class} of the default blueprint stored in ``rrd``."""
    reader = rc.RrdReader(rrd)
    views = {}
    for chunk in reader.stream(store=reader.blueprints()[0]):
        batch = chunk.to_record_batch()
        if "ViewBlueprint:space_origin" in batch.schema.names:
            origin = batch.column("ViewBlueprint:space_origin").to_pylist()[-1][0]
            views[origin] = batch.column("ViewBlueprint:class_identifier").to_pylist()[-1][0]
    return views


def test_real_run_blueprint_shows_logged_entities(tmp_path_factory, real_run):
    """The first look: 3D scene, ẏ_Rc plot, characteristic, spectrum, creepage plots — and
    every view's origin holds logged data."""
    _, rrd = real_detailed_run(tmp_path_factory)
    _, rec = real_run
    views = blueprint_views(rrd)
    assert {"world": "3D", "plots/vRc": "TimeSeries", "characteristic": "2D",
            "spectrum": "2D", "plots/creepage": "TimeSeries"}.items() <= views.items()
    for origin in views:
        assert any(path == f"/{origin}" or path.startswith(f"/{origin}/") for path in rec), origin


def test_real_run_wheels_drawn_with_the_models_radius(real_run):
    out, rec = real_run
    model = tomllib.loads((out / "model.toml").read_text())  # the vehicle format (issue 12)
    radius = model["bogie"][0]["axle"][0]["wheel"]["radius"]["value"]
    drawn = rec["/world/bodies/bogie1.axle1.left.rim"]["static"]["Cylinders3D:radii"]
    assert drawn[0] == pytest.approx(radius, rel=1e-7)  # float32


def test_real_run_values_equal_the_saved_results(real_run):
    out, rec = real_run
    with np.load(out / "timeseries.npz") as npz:
        saved = {k: npz[k] for k in npz.files}
    t, step, v = scalars(rec, "/plots/vRc/measured")
    np.testing.assert_allclose(t, saved["t"], atol=NS)
    np.testing.assert_array_equal(step, saved["step"])
    np.testing.assert_array_equal(v, saved["yRc_dot"])
    _, _, aoa = scalars(rec, "/plots/aoa/bogie1.axle1")
    np.testing.assert_array_equal(aoa, saved["aoa.bogie1.axle1"])
    _, _, trans = temporal(rec, "/world/bodies/bogie1.axle1.left.hub", "Transform3D:translation")
    np.testing.assert_allclose(np.array([p[0] for p in trans]),
                               saved["body.bogie1.axle1.left.hub.position"], atol=F32_ATOL_M)
    _, _, pts = temporal(rec, "/world/contacts/bogie1.axle1.left/points", "Points3D:positions")
    active = saved["contact.bogie1.axle1.left.active"]
    assert [len(p) for p in pts] == list(active.sum(axis=1))
    flat = np.concatenate([np.array(p).reshape(-1, 3) for p in pts])
    np.testing.assert_allclose(flat, saved["contact.bogie1.axle1.left.position"][active],
                               atol=F32_ATOL_M)
    _, _, arrows = temporal(rec, "/world/contacts/bogie1.axle1.left/normal_force", "Arrows3D:vectors")
    length = np.concatenate([np.linalg.norm(np.array(a).reshape(-1, 3), axis=1) for a in arrows])
    FN = saved["contact.bogie1.axle1.left.normal_force"][active]
    np.testing.assert_allclose(length, scene.FORCE_SCALE * FN, rtol=1e-6, atol=1e-7)


def test_real_run_beam_drawn_with_the_default_exaggeration(real_run):
    out, rec = real_run
    with np.load(out / "timeseries.npz") as npz:
        line = npz["axle.bogie1.axle1.centreline"]
    _, _, strips = temporal(rec, "/world/axles/bogie1.axle1", "LineStrips3D:strips")
    shown = np.array([s[0] for s in strips])  # (N, M, 3)
    u = np.linspace(0.0, 1.0, line.shape[1])[None, :, None]
    chord = line[:, :1] + u * (line[:, -1:] - line[:, :1])
    np.testing.assert_allclose(shown - chord, 50.0 * (line - chord), atol=2 * F32_ATOL_M)


def test_real_run_curve_entry_marker_on_the_runs_track(real_run):
    out, rec = real_run
    geometry = json.loads((out / "summary.json").read_text())["scenario"]["track_geometry"]
    track = Track(straight_length=geometry["straight_length"], radius=geometry["radius"],
                  curve_length=geometry["curve_length"], gauge=geometry["gauge"])
    entry = np.array(rec["/world/track/curve_entry"]["static"]["Points3D:positions"][0])
    np.testing.assert_allclose(entry, track.position(geometry["curve_entry_s"]), atol=1e-6)


# ---- minimal run ------------------------------------------------------------------------


def test_minimal_recording_has_the_entities_and_a_blueprint(minimal_rrd):
    rec = read_rrd(minimal_rrd)
    expected = {"/plots/vRc/measured", "/plots/vRc/predicted/envelope_upper",
                "/plots/vRc/predicted/amplitude_23_upper", "/plots/creepage/inner",
                "/plots/creep_force/inner", "/plots/displacement/yA", "/plots/velocity/vR",
                "/characteristic/law", "/characteristic/exploited",
                "/characteristic/operating_point", "/spectrum/psd", "/spectrum/peak", "/summary"}
    assert expected <= set(rec)
    assert rc.RrdReader(minimal_rrd).blueprints(), "the default blueprint is stored"


def blueprint_settings(rrd: Path) -> dict[str, dict]:
    """{entity path in the blueprint store: {component: last value}} (timestamps left out)."""
    reader = rc.RrdReader(rrd)
    out: dict[str, dict] = {}
    for chunk in reader.stream(store=reader.blueprints()[0]):
        batch = chunk.to_record_batch()
        entry = out.setdefault(chunk.entity_path, {})
        for name in batch.schema.names:
            if not (name.startswith("rerun.controls") or pa.types.is_timestamp(batch.column(name).type)):
                entry[name] = batch.column(name).to_pylist()[-1]
    return out


def test_minimal_blueprint_opens_on_sim_time_and_on_the_curves(minimal_run, minimal_rrd):
    """Checked in the web viewer (docs/viewing-results.md): the time panel starts on
    ``sim_time``, every time-series view on the whole record but the ẏ_R view around the
    cursor (a few periods, so the wave form shows), and the 2D views' bounds hold the whole
    logged law curve and spectrum (the viewer's own guess cut them)."""
    bp = blueprint_settings(minimal_rrd)
    assert bp["/time_panel"]["TimePanelBlueprint:timeline"] == ["sim_time"]
    origins = {path: entry["ViewBlueprint:space_origin"][0] for path, entry in bp.items()
               if "ViewBlueprint:space_origin" in entry}
    series = [path for path, entry in bp.items() if entry.get("ViewBlueprint:class_identifier")
              == ["TimeSeries"]]
    assert series
    around = [view for view in series
              if bp[view]["ViewBlueprint:display_name"][0].startswith("around the cursor")]
    assert len(around) == 1 and origins[around[0]] == "plots/vRc"
    for view in series:
        if view not in around:
            assert bp[f"{view}/TimeAxis"]["TimeAxis:view_range"] == [{"start": None, "end": None}]
    # the second ẏ_R view: five periods of the run's own Welch peak either side of the cursor
    _, _, f_peak = run_data.spectrum(run_data.oscillation(run_data.load_run(minimal_run)))
    window = bp[f"{around[0]}/TimeAxis"]["TimeAxis:view_range"][0]
    assert window["end"] == -window["start"]
    assert window["end"] * NS == pytest.approx(rerun_log.CURSOR_PERIODS / f_peak, rel=1e-6)
    rec = read_rrd(minimal_rrd)
    for origin, curve_path in (("characteristic", "/characteristic/law"),
                               ("spectrum", "/spectrum/psd")):
        view = next(path for path, o in origins.items() if o == origin)
        bounds = bp[f"{view}/VisualBounds2D"]["VisualBounds2D:range"][0]
        curve = np.array(rec[curve_path]["static"]["LineStrips2D:strips"][0])
        assert bounds["x_range"][0] < curve[:, 0].min() and curve[:, 0].max() < bounds["x_range"][1]
        assert bounds["y_range"][0] < curve[:, 1].min() and curve[:, 1].max() < bounds["y_range"][1]


def test_every_time_series_aggregates_min_max(minimal_rrd, detailed_recordings):
    """Seen over the whole record, a 50 Hz oscillation has many samples per pixel column;
    the viewer's default aggregation (average) drew the minimal run's ±0.13 m/s limit cycle
    as ±0.03 m/s (web viewer, docs/viewing-results.md).  Min-max keeps the envelope."""
    minmax = rerun_log.AGGREGATION.value
    for rec in (read_rrd(minimal_rrd), detailed_recordings[1.0]):
        series = [path for path, entry in rec.items() if "Scalars:scalars" in entry["temporal"]]
        assert series
        for path in series:
            assert rec[path]["static"].get("SeriesLines:aggregation_policy") == [minmax], path


def test_minimal_scalars_equal_the_saved_results(minimal_run, minimal_rrd):
    rec = read_rrd(minimal_rrd)
    with np.load(minimal_run / "timeseries.npz") as npz:
        saved = {k: npz[k] for k in npz.files}
    for path, key in (("/plots/vRc/measured", "vR"), ("/plots/creepage/inner", "creepage"),
                      ("/plots/creep_force/inner", "Fy"), ("/plots/displacement/yR", "yR")):
        t, step, y = scalars(rec, path)
        # durations are stored in integer nanoseconds
        np.testing.assert_allclose(t, saved["t"], rtol=0, atol=NS)
        # every (output step / RK4 step)-th integrator step is saved
        stride = round(DEFAULT_OUTPUT_STEP / DEFAULT_STEP)
        np.testing.assert_array_equal(step, stride * np.arange(saved["t"].size))
        np.testing.assert_array_equal(y, saved[key])  # float64 round trip: exact


def test_minimal_predictions_are_the_modal_closed_forms(minimal_run, minimal_rrd):
    rec = read_rrd(minimal_rrd)
    pred = limit_cycle_prediction(load_minimal(overrides=["cA=7.8e7"]))
    _, _, amp = scalars(rec, "/plots/vRc/predicted/amplitude_23_upper")
    np.testing.assert_array_equal(amp, pred["vR_amplitude_closed_form"])
    t, _, env = scalars(rec, "/plots/vRc/predicted/envelope_upper")
    # between two times below the cap, the envelope grows exactly as exp(σ Δt), eq. (19)
    below = np.nonzero(env < 0.9 * pred["vR_amplitude_closed_form"])[0]
    i, j = below[len(below) // 4], below[3 * len(below) // 4]
    assert env[j] / env[i] == pytest.approx(
        math.exp(pred["growth_rate_per_s"] * (t[j] - t[i])), rel=1e-12)


def test_minimal_characteristic_is_the_run_law_in_the_logged_scaling(minimal_run, minimal_rrd):
    rec = read_rrd(minimal_rrd)
    p = load_minimal(overrides=["cA=7.8e7"])
    curve = np.array(rec["/characteristic/law"]["static"]["LineStrips2D:strips"][0])
    nu, y = curve[:, 0] / 100.0, curve[:, 1]
    F, _ = bilinear_force(nu, p.FN, p.k1, p.k2, p.k3)
    # float32 storage: |x|, |y| < 10 carry up to 10·2^-24 ≈ 6e-7 rounding, and the linear
    # regime's slope dy/dx = 0.1 k1 k3/F_N ≈ 5.75 turns that of x into ≤ 4e-6 in y.
    np.testing.assert_allclose(y, 10.0 * F / p.FN, rtol=0, atol=5e-6)
    with np.load(minimal_run / "timeseries.npz") as npz:
        saved_nu, saved_F = npz["creepage"], npz["Fy"]
    t, _, pts = temporal(rec, "/characteristic/operating_point", "Points2D:positions")
    pts = np.array([p_[0] for p_ in pts])
    np.testing.assert_allclose(pts[:, 0], 100.0 * saved_nu, rtol=1e-7)  # float32 storage
    np.testing.assert_allclose(pts[:, 1], -10.0 * saved_F / p.FN, rtol=1e-6, atol=1e-6)


def test_minimal_limit_cycle_exploits_the_range_across_the_kink(minimal_run):
    """The bilinear limit cycle saturates only by entering regime (I): the exploited range
    reaches below ν_yc while containing the operating point ν_y0 = −sin γ (eqs. 16, 21)."""
    run = run_data.load_run(minimal_run)
    p = run_data.minimal_params_for(run)
    lo, hi = run_data.exploited_range(run_data.oscillation(run, p))
    assert lo < p.nu_yc < -math.sin(p.gamma) < hi


def test_minimal_spectrum_peak_matches_the_runs_own_frequency(minimal_run):
    run = run_data.load_run(minimal_run)
    _, _, f_peak = run_data.spectrum(run_data.oscillation(run))
    f_run = json.loads((minimal_run / "summary.json").read_text())["frequency_hz"]
    # Welch bins are 1 Hz; the log-parabola refinement is good to a tenth of a bin for a
    # clean periodic signal (see test_spectrum_of_a_sine), the run's FFT estimate likewise.
    assert f_peak == pytest.approx(f_run, abs=0.2)


# ---- detailed run -----------------------------------------------------------------------


def test_detailed_recording_has_every_entity(detailed_recordings):
    rec = detailed_recordings[1.0]
    expected = {"/world/track/rail_left/lines", "/world/track/rail_right/sections",
                "/world/track/curve_entry", "/world/axles/bogie1.axle1", "/world/axles/bogie1.axle2",
                "/plots/vRc/measured", "/plots/aoa/bogie1.axle1", "/plots/bending/bogie1.axle2",
                "/plots/creepage/bogie1.axle1.left/tread", "/plots/normal_force/bogie1.axle1.right/flange",
                "/plots/creep_force/bogie1.axle2.right/tread", "/characteristic/law",
                "/spectrum/psd", "/summary"}
    expected |= {f"/world/bodies/{b}" for b in ("carbody", "bogie1.frame")}
    expected |= {f"/world/bodies/{w}.{p}" for w in WHEELS for p in ("hub", "rim")}
    expected |= {f"/world/contacts/{w}/{c}" for w in WHEELS
                 for c in ("points", "normal_force", "creep_force")}
    assert expected <= set(rec)
    assert "/plots/creepage/bogie1.axle1.left/flange_back" not in rec  # never in contact


def test_detailed_transforms_equal_the_saved_poses(detailed_run, detailed_recordings):
    rec = detailed_recordings[1.0]  # true scale: rims drawn where they are
    with np.load(detailed_run / "timeseries.npz") as npz:
        t_saved = npz["t"]
        for body in ("carbody", "bogie1.axle2.right.hub", "bogie1.axle1.left.rim"):
            t, step, trans = temporal(rec, f"/world/bodies/{body}", "Transform3D:translation")
            _, _, quat = temporal(rec, f"/world/bodies/{body}", "Transform3D:quaternion")
            np.testing.assert_allclose(t, t_saved, atol=NS)
            np.testing.assert_array_equal(step, npz["step"])
            np.testing.assert_allclose(np.array([v[0] for v in trans]),
                                       npz[f"body.{body}.position"], atol=F32_ATOL_M)
            R = Rotation.from_quat(np.array([q[0] for q in quat])).as_matrix()
            np.testing.assert_allclose(R, npz[f"body.{body}.rotation"], atol=1e-6)


def test_detailed_exaggeration_scales_rim_and_beam_deflection(detailed_run, detailed_recordings):
    with np.load(detailed_run / "timeseries.npz") as npz:
        hub, rim = npz["body.bogie1.axle1.left.hub.position"], npz["body.bogie1.axle1.left.rim.position"]
        line = npz["axle.bogie1.axle1.centreline"]
    for factor, rec in detailed_recordings.items():
        _, _, trans = temporal(rec, "/world/bodies/bogie1.axle1.left.rim", "Transform3D:translation")
        shown = np.array([v[0] for v in trans])
        # the rim's offset from the hub is zero at t[0]: shown = hub + factor (rim − hub)
        np.testing.assert_allclose(shown - hub, factor * (rim - hub), atol=2 * F32_ATOL_M)
        _, _, strips = temporal(rec, "/world/axles/bogie1.axle1", "LineStrips3D:strips")
        mid = np.array([s[0][4] for s in strips])
        chord_mid = 0.5 * (line[:, 0] + line[:, -1])
        np.testing.assert_allclose(mid - chord_mid, factor * (line[:, 4] - chord_mid),
                                   atol=2 * F32_ATOL_M)


def test_detailed_rim_exaggeration_apart_from_the_beams(detailed_run, tmp_path):
    """rim_exaggeration scales the rims' offset from their hubs alone: the beam keeps
    ``exaggeration`` (its µm bending needs ~5000, where the rims would leave the hubs)."""
    rrd = tmp_path / "x.rrd"
    log_detailed_run(detailed_run, rrd=str(rrd), exaggeration=5000.0, rim_exaggeration=50.0)
    rec = read_rrd(rrd)
    with np.load(detailed_run / "timeseries.npz") as npz:
        hub, rim = npz["body.bogie1.axle1.left.hub.position"], npz["body.bogie1.axle1.left.rim.position"]
        line = npz["axle.bogie1.axle1.centreline"]
    _, _, trans = temporal(rec, "/world/bodies/bogie1.axle1.left.rim", "Transform3D:translation")
    shown = np.array([v[0] for v in trans])
    np.testing.assert_allclose(shown - hub, 50.0 * (rim - hub), atol=2 * F32_ATOL_M)
    _, _, strips = temporal(rec, "/world/axles/bogie1.axle1", "LineStrips3D:strips")
    mid = np.array([s[0][4] for s in strips])
    chord_mid = 0.5 * (line[:, 0] + line[:, -1])
    np.testing.assert_allclose(mid - chord_mid, 5000.0 * (line[:, 4] - chord_mid),
                               atol=2 * 5000.0 * F32_ATOL_M)
    for bad in (0.0, -1.0, math.nan):
        with pytest.raises(UserError, match="rim_exaggeration"):
            log_detailed_run(detailed_run, rrd=str(tmp_path / "y.rrd"), rim_exaggeration=bad)


def test_detailed_wheel_series_one_hue_per_wheel_shaded_by_slot(detailed_run, detailed_recordings):
    """Creepage and force lines: each (wheel, slot) its own colour, a wheel's slots in
    shades of its hue (the viewer's default palette gave neighbouring wheels one green)."""
    rec = detailed_recordings[1.0]
    colours = {}
    for path, entry in rec.items():
        if path.startswith("/plots/creepage/"):
            _, _, _, wheel, slot = path.split("/")
            packed = int(entry["static"]["SeriesLines:colors"][0])  # 0xRRGGBBAA
            colour = (packed >> 24 & 255, packed >> 16 & 255, packed >> 8 & 255)
            colours[(wheel, slot)] = colour
            assert colour == rerun_log.series_colour(wheel, run_data.SLOTS.index(slot))
    assert len(colours) >= 2 and len(set(colours.values())) == len(colours)
    wheels = list(rerun_log.DEFAULT_WHEELS)
    all_colours = {(w, k): rerun_log.series_colour(w, k) for w in wheels for k in range(3)}
    assert len(set(all_colours.values())) == len(all_colours)
    for w in wheels:  # a slot's shade keeps the wheel's hue
        hues = [colorsys.rgb_to_hsv(*(c / 255 for c in all_colours[(w, k)]))[0] for k in range(3)]
        assert max(hues) - min(hues) < 0.02, w


def test_detailed_contacts_and_force_arrows(detailed_run, detailed_recordings):
    rec = detailed_recordings[1.0]
    with np.load(detailed_run / "timeseries.npz") as npz:
        active = npz["contact.bogie1.axle1.right.active"]
        FN = npz["contact.bogie1.axle1.right.normal_force"]
        F = npz["contact.bogie1.axle1.right.creep_force"]
        rot = npz["body.bogie1.axle1.right.rim.rotation"]
    _, _, pts = temporal(rec, "/world/contacts/bogie1.axle1.right/points", "Points3D:positions")
    assert [len(p) for p in pts] == list(active.sum(axis=1))
    _, _, vec = temporal(rec, "/world/contacts/bogie1.axle1.right/normal_force", "Arrows3D:vectors")
    _, _, tang = temporal(rec, "/world/contacts/bogie1.axle1.right/creep_force", "Arrows3D:vectors")
    i = int(np.nonzero(active[:, 1])[0][0])  # a step in flange contact
    np.testing.assert_allclose(np.array(vec[i])[:, 2], scene.FORCE_SCALE * FN[i, :2], rtol=1e-6)
    # normal = z: the contact frame is the rim's (track) frame, e_x along the track
    e_x, e_y = rot[i][:, 0], rot[i][:, 1]
    expected = scene.FORCE_SCALE * (F[i, 0, 0] * e_x + F[i, 0, 1] * e_y)
    np.testing.assert_allclose(np.array(tang[i])[0], expected, atol=1e-6)


def test_detailed_track_is_rebuilt_from_the_scenario(detailed_recordings):
    """Without straight_length in the summary the viewer derives it from the timing
    convention; the curve-entry marker must land on the true track's curve entry and the
    rails' gauge-face lines at ±gauge/2 from the centre line."""
    rec = detailed_recordings[1.0]
    k = KIN
    track = Track(straight_length=k["speed"] * k["curve_entry_time"] + k["axle_offset"],
                  radius=k["radius"], curve_length=k["curve_length"])
    entry = np.array(rec["/world/track/curve_entry"]["static"]["Points3D:positions"][0])
    np.testing.assert_allclose(entry, track.position(track.curve_entry), atol=1e-3)
    for side, sign in (("left", 1.0), ("right", -1.0)):
        lines = rec[f"/world/track/rail_{side}/lines"]["static"]["LineStrips3D:strips"]
        gauge_point = np.array(lines[0])  # first line: the gauge point, 14 mm below the top
        for x, y, z in gauge_point[:: max(1, len(gauge_point) // 20)]:
            _, lateral, _ = track.project(float(x), float(y))
            assert lateral == pytest.approx(sign * track.gauge / 2, abs=1e-5)
            assert z == pytest.approx(-GAUGE_HEIGHT, abs=1e-5)


def test_detailed_scalars_only_where_the_slot_is_in_contact(detailed_run, detailed_recordings):
    rec = detailed_recordings[50.0]
    with np.load(detailed_run / "timeseries.npz") as npz:
        active = npz["contact.bogie1.axle1.right.active"][:, 1]
        t_saved, FN = npz["t"], npz["contact.bogie1.axle1.right.normal_force"][:, 1]
        vrc = npz["yRc_dot"]
    t, _, y = scalars(rec, "/plots/normal_force/bogie1.axle1.right/flange")
    np.testing.assert_allclose(t, t_saved[active], atol=NS)
    np.testing.assert_array_equal(y, FN[active])
    _, _, v = scalars(rec, "/plots/vRc/measured")
    np.testing.assert_array_equal(v, vrc)


# ---- errors and sinks -------------------------------------------------------------------


def test_not_a_results_directory_is_one_clear_error(tmp_path):
    with pytest.raises(UserError, match="missing timeseries.npz"):
        log_minimal_run(tmp_path, rrd=str(tmp_path / "x.rrd"))


def test_wrong_kind_and_no_sink_are_user_errors(minimal_run, detailed_run, tmp_path):
    with pytest.raises(UserError, match="a minimal run"):
        log_detailed_run(minimal_run, rrd=str(tmp_path / "x.rrd"))
    with pytest.raises(UserError, match="nothing to log to"):
        log_minimal_run(minimal_run)
    with pytest.raises(UserError, match="exaggeration"):
        log_detailed_run(detailed_run, rrd=str(tmp_path / "y.rrd"), exaggeration=0.0)


def test_spawn_without_display_degrades_to_a_clear_message(minimal_run, tmp_path, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr("sys.platform", "linux")
    with pytest.raises(UserError, match="cannot spawn a Rerun viewer.*--rrd FILE"):
        log_minimal_run(minimal_run, spawn=True)
    rrd = tmp_path / "still_written.rrd"
    log_minimal_run(minimal_run, spawn=True, rrd=str(rrd))  # warns, writes the file
    assert "/plots/vRc/measured" in read_rrd(rrd)


def test_grpc_address_forms():
    assert rerun_log.grpc_url("127.0.0.1:9876") == "rerun+http://127.0.0.1:9876/proxy"
    url = "rerun+http://host:1234/proxy"
    assert rerun_log.grpc_url(url) == url


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_connect_streams_to_a_grpc_server_and_writes_the_file_too(minimal_run, tmp_path):
    import rerun as rr

    server = rr.RecordingStream("trambogie-test-server")
    url = server.serve_grpc(grpc_port=_free_port())
    rrd = tmp_path / "both.rrd"
    try:
        log_minimal_run(minimal_run, connect=url, rrd=str(rrd))
    finally:
        server.disconnect()
    assert "/plots/vRc/measured" in read_rrd(rrd)


def test_unreachable_viewer_is_one_clear_error(minimal_run):
    # rerun gives up connecting after about 6 s and fails the flush
    with pytest.raises(UserError, match="--connect 127.0.0.1:.*could not stream"):
        log_minimal_run(minimal_run, connect=f"127.0.0.1:{_free_port()}")


def test_detailed_predictions_use_the_runs_friction_and_axle_variant(tmp_path):
    """μ0, A, B of the run's [contact]; c_A scaled like the detailed axle (the paper's
    0.8/1.5/4 c_A variants); explicit --set values win."""
    out = write_kinematic_run(tmp_path / "variant", t_end=0.01)
    (out / "model.toml").write_text("[axle]\naxle_stiffness_scale = 1.5\n")
    run = run_data.load_run(out)
    base = load_minimal()
    p = run_data.minimal_params_for(run)
    assert (p.mu0, p.A, p.B) == (0.3, 0.2, 0.7)
    assert p.cA == pytest.approx(1.5 * base.cA, rel=1e-15)
    q = run_data.minimal_params_for(run, overrides=["A=0.46", "wheelset.cA=6e7"])
    assert (q.A, q.cA, q.mu0) == (0.46, 6e7, 0.3)
