"""Log a run's results directory to Rerun: a viewer (spawned or connected) and/or an .rrd file.

Called after a run by ``trambogie run … --rerun/--connect ADDR/--rrd FILE`` and
``trambogie minimal simulate … --rrd FILE``; reads the layout of ``docs/results-format.md``
and logs everything in columns (``send_columns``, one call per entity), which keeps the
cost to a small fraction of the simulation's wall time
(``benchmarks/bench_rerun_logging.py``).

Timelines: ``sim_time`` (duration, the simulation clock t [s]) and ``step`` (sequence, the
integrator step number of each saved sample, :attr:`trambogie.viz.run_data.Run.step`).

Entities (layout in :mod:`trambogie.viz.blueprint`, 3D scene in :mod:`trambogie.viz.scene`):

- ``plots/vRc/measured``: ẏ_Rc [m/s] (detailed ``yRc_dot``; minimal ``vR``), with
  ``plots/vRc/predicted/{envelope_upper,envelope_lower}`` (eq. 19, anchored as in
  :mod:`trambogie.viz.run_data`) and ``plots/vRc/predicted/{amplitude_23,amplitude_21}_
  {upper,lower}`` (the limit-cycle amplitude A_R ω of (23) and of the exact balance (21)).
- ``plots/creepage/<wheel>/<slot>``, ``plots/creep_force/<wheel>/<slot>`` (lateral
  components), ``plots/normal_force/<wheel>/<slot>`` — only at steps where the slot is in
  contact; ``plots/aoa/<axle>`` [rad]; ``plots/bending/<axle>`` [m].  Minimal runs:
  ``plots/creepage/inner``, ``plots/creep_force/inner``, ``plots/displacement/{yA,yR}``,
  ``plots/velocity/{vA,vR}``.
- ``characteristic/...``: the creep force law (2D: x = 100 ν [%], y = −10 F_y/F_N, negated
  because 2D views point y down), the exploited range highlighted, the run's samples and
  the moving operating point.
- ``spectrum/...``: Welch PSD of ẏ_Rc (x = f [Hz], y = −0.6 f_span PSD/max: equal scales
  in a 2D view), the peak and round frequencies (``ticks``) labelled.
- ``summary``: markdown with the measured and predicted frequency, growth and amplitude.
"""

from __future__ import annotations

import math
import sys
import uuid
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import rerun as rr

from trambogie.bogie import names
from trambogie.errors import UserError
from trambogie.minimal.params import MinimalParams
from trambogie.viz import blueprint as bp
from trambogie.viz import run_data as rd
from trambogie.viz.scene import log_scene
from trambogie.viz.sinks import spawn_message, viewer_problem

APP_ID = "trambogie"
DEFAULT_PORT = 9876
MAX_STATIC_POINTS = 5000  # samples drawn on the characteristic (decimated beyond)
ENVELOPE_SAMPLES_PER_PERIOD = 4
SPECTRUM_ASPECT = 0.6  # height / frequency span of the drawn spectrum
AGGREGATION = rr.components.AggregationPolicy.MinMax  # of every time series, see _scalars
CURSOR_PERIODS = 5  # periods of the Welch peak either side of the cursor in the ẏ_Rc zoom
# Per-wheel series (creepage, creep and normal force): one hue per wheel, the slots
# (tread, flange, flange back) in a full, a dark and a light shade of it.
# by the wheel's place in the run's wheel names (axle by axle, left then right)
WHEEL_PALETTE = ((30, 110, 230), (220, 50, 40), (30, 160, 60), (150, 60, 190),
                 (0, 170, 170), (230, 140, 0), (120, 80, 40), (200, 60, 160))
DEFAULT_WHEELS = names.wheel_names(names.default_axle_names((2,)))
SLOT_SHADES = (1.0, 0.55, 1.6)
COLOURS = {"measured": (30, 120, 220), "envelope": (240, 130, 0), "amp23": (220, 30, 30),
           "amp21": (150, 30, 150), "law": (140, 140, 140), "exploited": (255, 120, 0),
           "samples": (30, 120, 220), "point": (255, 0, 0), "axes": (90, 90, 90)}


# ---- public API ---------------------------------------------------------------------------
def log_detailed_run(results_dir: str | Path, *, rrd: str | None = None, spawn: bool = False,
                     connect: str | None = None, exaggeration: float = 50.0,
                     minimal_params: MinimalParams | None = None,
                     rim_exaggeration: float | None = None) -> None:
    """Log a detailed run (``trambogie run --out DIR``) to Rerun.

    Parameters
    ----------
    results_dir : the run's results directory (``timeseries.npz`` + ``summary.json``).
    rrd : save the recording to this .rrd file (no viewer needed).
    spawn : spawn a Rerun viewer and stream to it (fails with a clear message, or only
        warns when ``rrd`` is also given, on a machine without display or viewer).
    connect : stream to a running viewer at ``host:port`` or a ``rerun+http://…/proxy`` URL.
    exaggeration : factor [-] on the axle's bending and the rims' displacement relative to
        the hubs in the 3D scene (1 = true scale).
    minimal_params : the minimal-model parameters of the predictions (default: Table 1).
    rim_exaggeration : factor [-] on the rims' displacement relative to the hubs alone
        (default: ``exaggeration``).  The axle's bending vibration is a few µm: it shows at
        ``exaggeration`` ~5000, where the rims' static deflection of the elastic layer
        (~0.2 mm, from straight running to curving) would lift them ~1 m off their hubs;
        keep them at e.g. 50.
    """
    rim_exaggeration = exaggeration if rim_exaggeration is None else rim_exaggeration
    for name, value in (("exaggeration", exaggeration), ("rim_exaggeration", rim_exaggeration)):
        if not (isinstance(value, (int, float)) and value > 0 and math.isfinite(value)):
            raise UserError(f"rerun: {name} must be a positive number, got {value!r}")
    run = rd.load_run(results_dir)
    if run.kind != rd.DETAILED:
        raise UserError(f"{results_dir}: a minimal run; use log_minimal_run")
    rec = _open(run, rrd, spawn, connect, bp.detailed_blueprint(view_hints(run, minimal_params)))
    try:
        indexes = _indexes(run)
        log_oscillation(rec, run, minimal_params, indexes)
        _log_detailed_series(rec, run)
        _log_assessment(rec, run)
        log_scene(rec, run, indexes, exaggeration, rim_exaggeration)
    finally:
        _close(rec, connect)


def log_minimal_run(results_dir: str | Path, *, rrd: str | None = None, spawn: bool = False,
                    connect: str | None = None,
                    minimal_params: MinimalParams | None = None) -> None:
    """Log a minimal run (``trambogie minimal simulate --out DIR``) to Rerun.

    Parameters as :func:`log_detailed_run`; ``minimal_params`` defaults to the run's own
    parameters saved in ``summary.json``.
    """
    run = rd.load_run(results_dir)
    if run.kind != rd.MINIMAL:
        raise UserError(f"{results_dir}: a detailed run; use log_detailed_run")
    rec = _open(run, rrd, spawn, connect, bp.minimal_blueprint(view_hints(run, minimal_params)))
    try:
        indexes = _indexes(run)
        log_oscillation(rec, run, minimal_params, indexes)
        for group, keys in (("displacement", ("yA", "yR")), ("velocity", ("vA", "vR"))):
            for key in keys:
                _scalars(rec, f"plots/{group}/{key}", indexes, run[key])
    finally:
        _close(rec, connect)


def view_hints(run: rd.Run, params: MinimalParams | None = None) -> bp.ViewHints:
    """Start bounds of the 2D views and the 3D camera's start for ``run``."""
    p = params if params is not None else rd.minimal_params_for(run)
    osc = rd.oscillation(run, p)
    nu, F = rd.characteristic(osc, p, rd.law_name(run))
    xy = _xy(nu, F, _mean_normal_force(osc, p))
    x_lo, x_hi = float(xy[:, 0].min()), float(xy[:, 0].max())
    y_max = float(np.max(np.abs(xy[:, 1]))) or 1.0
    pad = 0.05 * (x_hi - x_lo)
    characteristic = ((x_lo - pad, x_hi + pad), (-1.2 * y_max, 1.2 * y_max))
    spectrum = None
    f, psd, f_peak = rd.spectrum(osc)
    shape = _spectrum_curve(f, psd, f_peak)
    if shape is not None:
        x_top, height = float(shape[0][-1, 0]), float(-shape[0][:, 1].min())
        spectrum = ((-0.05 * x_top, 1.05 * x_top), (-1.15 * height, 0.15 * height))
    # the camera follows the leading bogie's frame
    frame_body = (names.frame_name(names.bogie_of(run.roles["leading_axle"]))
                  if run.kind == rd.DETAILED else None)
    frame = run.data.get(f"body.{frame_body}.position")
    start = None if frame is None else tuple(float(v) for v in np.asarray(frame)[0])
    window = bp.DEFAULT_CURSOR_WINDOW
    if math.isfinite(f_peak) and f_peak > 0:
        window = min(CURSOR_PERIODS / f_peak, 0.5 * float(run.t[-1] - run.t[0]))
    return bp.ViewHints(characteristic=characteristic, spectrum=spectrum, frame_start=start,
                        cursor_window=window,
                        follow=bp.FOLLOW if frame_body is None else f"world/bodies/{frame_body}")


# ---- sinks --------------------------------------------------------------------------------
def grpc_url(address: str) -> str:
    """``host:port`` → ``rerun+http://host:port/proxy``; full URLs pass unchanged."""
    return address if "://" in address else f"rerun+http://{address}/proxy"


def _open(run: rd.Run, rrd, spawn: bool, connect, blueprint) -> rr.RecordingStream:
    if not (rrd or spawn or connect):
        raise UserError("rerun: nothing to log to; give rrd=FILE, spawn=True or connect=ADDR")
    rec = rr.RecordingStream(APP_ID, recording_id=str(uuid.uuid5(uuid.NAMESPACE_URL,
                                                                 str(run.path.resolve()))))
    sinks = []
    if rrd:
        rrd_path = Path(rrd)
        try:
            rrd_path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UserError(f"--rrd {rrd}: cannot create the directory: {exc}") from None
        sinks.append(rr.FileSink(str(rrd_path)))
    if connect:
        sinks.append(rr.GrpcSink(grpc_url(connect)))
    elif spawn:
        sinks.extend(_spawn_sink(rec, have_file=bool(rrd)))
    rec.set_sinks(*sinks, default_blueprint=blueprint)
    rec.send_recording_name(f"{run.kind} run {run.path.name}")
    return rec


def _spawn_sink(rec: rr.RecordingStream, have_file: bool) -> list:
    problem = viewer_problem()
    if problem is None:
        try:
            rec.spawn(port=DEFAULT_PORT, connect=False)
            return [rr.GrpcSink(grpc_url(f"127.0.0.1:{DEFAULT_PORT}"))]
        except Exception as exc:  # the viewer's own start-up errors vary by platform
            problem = f"spawning the viewer failed: {exc}"
    message = spawn_message(problem)
    if not have_file:
        raise UserError(message)
    print(f"trambogie: warning: {message}; writing the .rrd file only", file=sys.stderr)
    return []


def _close(rec: rr.RecordingStream, connect: str | None) -> None:
    try:
        rec.flush(timeout_sec=60.0)
    except RuntimeError as exc:  # an unreachable viewer (gRPC sink) fails the flush
        raise UserError(f"--connect {connect}: could not stream to a Rerun viewer: {exc}") from None
    finally:
        rec.disconnect()  # closes the file sink and writes the .rrd footer


# ---- columns ------------------------------------------------------------------------------
def _indexes(run: rd.Run, mask: np.ndarray | None = None) -> list:
    t, step = run.t, run.step
    if mask is not None:
        t, step = t[mask], step[mask]
    return [rr.TimeColumn("sim_time", duration=t), rr.TimeColumn("step", sequence=step)]


def _scalars(rec: rr.RecordingStream, path: str, indexes: list, values: np.ndarray,
             colour=None, name: str | None = None) -> None:
    # MinMax: where several samples fall on one pixel column the viewer draws their range.
    # Its default (Average) shrinks a 50 Hz oscillation seen over the whole record to a
    # fraction of its amplitude (the minimal run's ±0.13 m/s limit cycle looked ±0.03).
    rec.log(path, rr.SeriesLines(colors=colour, names=name, aggregation_policy=AGGREGATION),
            static=True)
    rec.send_columns(path, indexes=indexes,
                     columns=rr.Scalars.columns(scalars=np.asarray(values, dtype=np.float64)))


# ---- what both kinds of run show ----------------------------------------------------------
def log_oscillation(rec: rr.RecordingStream, run: rd.Run, params: MinimalParams | None,
                    indexes: list) -> None:
    """ẏ_Rc with predictions, inner-wheel creepage and force, characteristic, spectrum."""
    p = params if params is not None else rd.minimal_params_for(run)
    osc = rd.oscillation(run, p)
    pred = rd.prediction(p)
    _scalars(rec, f"{bp.VRC}/measured", indexes, osc.v, COLOURS["measured"], "ẏ_Rc measured")
    if pred is not None:
        _log_predictions(rec, run, osc, pred)
    if run.kind == rd.MINIMAL:
        _scalars(rec, "plots/creepage/inner", indexes, osc.nu, name="ν_y inner wheel")
        _scalars(rec, "plots/creep_force/inner", indexes, osc.Fy, name="F_y inner wheel")
    nu_range = rd.exploited_range(osc)
    _log_characteristic(rec, run, osc, p, nu_range, indexes)
    f, psd, f_peak = rd.spectrum(osc)
    _log_spectrum(rec, f, psd, f_peak)
    text = summary_markdown(run, osc, pred, f_peak, nu_range)
    if run.kind == rd.DETAILED and run.summary.get("assessment"):
        text += "\n\n" + assessment_markdown(run.summary)
    rec.log(bp.SUMMARY, rr.TextDocument(text, media_type=rr.MediaType.MARKDOWN), static=True)


def _log_predictions(rec, run: rd.Run, osc: rd.Oscillation, pred: dict[str, float]) -> None:
    mask = rd.observed_phase(osc)
    path = f"{bp.VRC}/predicted"
    # a predicted growth drawn over a run that does not grow would read as its envelope
    if "growth_rate_per_s" in pred and rd.self_excited(run, osc):
        t_env, env = rd.growth_envelope(osc, pred)
        # A smooth exponential: a sample every quarter period draws it (linear
        # interpolation error (σ T/4)²/8 < 1e-5 relative for σ < 5/s, f > 20 Hz).
        stride = ENVELOPE_SAMPLES_PER_PERIOD
        if pred.get("frequency_hz"):
            dt = float(np.median(np.diff(t_env)))
            stride = max(1, int(1.0 / (pred["frequency_hz"] * dt * ENVELOPE_SAMPLES_PER_PERIOD)))
        keep = np.flatnonzero(mask)[::stride]
        sub = np.zeros_like(mask)
        sub[keep] = True
        for sign, tag in ((1.0, "upper"), (-1.0, "lower")):
            _scalars(rec, f"{path}/envelope_{tag}", _indexes(run, sub),
                     osc.centre + sign * env[::stride],
                     COLOURS["envelope"],
                     f"minimal model: growth (19), σ = {pred['growth_rate_per_s']:+.2f} 1/s "
                     "(prediction)")
    # constant lines: two samples (first and last of the observed phase) draw them
    ends = np.flatnonzero(mask)[[0, -1]]
    ends_mask = np.zeros_like(mask)
    ends_mask[ends] = True
    idx_ends = _indexes(run, ends_mask)
    for key, eq, colour in (("vR_amplitude_closed_form", "23", "amp23"),
                            ("vR_amplitude_exact", "21", "amp21")):
        if key in pred:
            for sign, tag in ((1.0, "upper"), (-1.0, "lower")):
                _scalars(rec, f"{path}/amplitude_{eq}_{tag}", idx_ends,
                         np.full(2, osc.centre + sign * pred[key]), COLOURS[colour],
                         f"minimal model: limit cycle ({eq}) ±{pred[key]:.4f} m/s (prediction)")


def _mean_normal_force(osc: rd.Oscillation, p: MinimalParams) -> float:
    return float(np.mean(osc.FN[rd.observed_phase(osc)])) or p.FN


def _xy(nu: np.ndarray, F: np.ndarray, FN: float) -> np.ndarray:
    """Characteristic plane: x = 100 ν [%], y = −10 F/F_N (2D views point y down)."""
    return np.c_[100.0 * np.asarray(nu), -10.0 * np.asarray(F) / FN]


def _log_characteristic(rec, run: rd.Run, osc: rd.Oscillation, p: MinimalParams,
                        nu_range: tuple[float, float], indexes: list) -> None:
    law = rd.law_name(run)
    nu, F = rd.characteristic(osc, p, law)
    FN = _mean_normal_force(osc, p)
    base = bp.CHARACTERISTIC
    rec.log(f"{base}/law", rr.LineStrips2D([_xy(nu, F, FN)], colors=COLOURS["law"], radii=0.02,
                                           labels=[f"{law} law"]), static=True)
    inside = (nu >= nu_range[0]) & (nu <= nu_range[1])
    if inside.sum() >= 2:
        rec.log(f"{base}/exploited", rr.LineStrips2D(
            [_xy(nu[inside], F[inside], FN)], colors=COLOURS["exploited"], radii=0.08,
            labels=[f"exploited ν_y {nu_range[0]:.4f} to {nu_range[1]:.4f}"]), static=True)
    stride = max(1, osc.nu.size // MAX_STATIC_POINTS)
    rec.log(f"{base}/samples", rr.Points2D(_xy(osc.nu[::stride], osc.Fy[::stride], FN),
                                           colors=COLOURS["samples"], radii=0.015), static=True)
    rec.log(f"{base}/operating_point", rr.Points2D.from_fields(colors=COLOURS["point"],
                                                                radii=0.08), static=True)
    rec.send_columns(f"{base}/operating_point", indexes=indexes,
                     columns=rr.Points2D.columns(positions=_xy(osc.nu, osc.Fy, FN)))
    x_max, y_max = 100.0 * float(np.max(np.abs(nu))), 10.0 * float(np.max(np.abs(F))) / FN
    rec.log(f"{base}/axes", rr.LineStrips2D(
        [[[-x_max, 0.0], [x_max, 0.0]], [[0.0, y_max], [0.0, -y_max]]],
        colors=COLOURS["axes"], radii=0.01), static=True)  # axis names: in the view's title


def _spectrum_curve(f: np.ndarray, psd: np.ndarray,
                    f_peak: float) -> tuple[np.ndarray, float] | None:
    """(curve (K, 2), y of the peak) in the spectrum plane, or None without a spectrum.

    x = f [Hz] up to max(4 f_peak, 50 Hz); y = −h PSD/max with the height h a fixed
    fraction :data:`SPECTRUM_ASPECT` of the frequency span, so the 2D view (equal scales on
    both axes) shows a curve of sensible proportions whatever the frequency.
    """
    if not math.isfinite(f_peak):
        return None  # record too short for a spectrum
    top = float(np.max(psd)) or 1.0
    keep = f <= max(4.0 * f_peak, 50.0)
    height = SPECTRUM_ASPECT * float(f[keep][-1])
    curve = np.c_[f[keep], -height * psd[keep] / top]
    return curve, -height * float(np.interp(f_peak, f, psd)) / top


def _tick_step(span: float) -> float:
    """A round step (1, 2 or 5 × 10^k) giving about five ticks over ``span``."""
    raw = span / 5.0
    decade = 10.0 ** math.floor(math.log10(raw))
    return next(m * decade for m in (1.0, 2.0, 5.0, 10.0) if m * decade >= raw)


def _log_spectrum(rec, f: np.ndarray, psd: np.ndarray, f_peak: float) -> None:
    shape = _spectrum_curve(f, psd, f_peak)
    if shape is None:
        return
    curve, y_peak = shape
    x_top = float(curve[-1, 0])
    width = 0.004 * x_top  # line and marker sizes follow the plane's scale
    rec.log(f"{bp.SPECTRUM}/psd", rr.LineStrips2D([curve], colors=COLOURS["measured"],
                                                  radii=width), static=True)
    rec.log(f"{bp.SPECTRUM}/peak", rr.Points2D([[f_peak, y_peak]], radii=3.0 * width,
                                               colors=COLOURS["point"],
                                               labels=[f"{f_peak:.1f} Hz"]), static=True)
    rec.log(f"{bp.SPECTRUM}/axis", rr.LineStrips2D([[[0.0, 0.0], [x_top, 0.0]]],
                                                   colors=COLOURS["axes"], radii=0.5 * width),
            static=True)
    ticks = np.arange(0.0, x_top + 1e-9, _tick_step(x_top))
    rec.log(f"{bp.SPECTRUM}/ticks", rr.Points2D(np.c_[ticks, np.zeros_like(ticks)],
                                                radii=1.5 * width, colors=COLOURS["axes"],
                                                labels=[f"{t:g}" for t in ticks[:-1]]
                                                + [f"{ticks[-1]:g} Hz"]), static=True)


def summary_markdown(run: rd.Run, osc: rd.Oscillation, pred: dict[str, float] | None,
                     f_peak: float, nu_range: tuple[float, float]) -> str:
    """The summary document: measured against predicted frequency, growth, amplitude."""
    s = run.summary

    def fmt(value, spec: str) -> str:
        return "–" if value is None else format(value, spec)

    pred = pred or {}
    # the run's own estimate (band-limited FFT of the scenario metrics) beside the Welch peak
    f_run = s.get("vibration_frequency_hz")
    run_frequency = f"{f_run:.2f} (run), " if isinstance(f_run, (int, float)) else ""
    rows = [
        ("dominant frequency [Hz]", run_frequency
         + fmt(f_peak if math.isfinite(f_peak) else None, ".2f") + " (Welch)",
         fmt(pred.get("frequency_hz"), ".2f")),
        ("growth rate [1/s]", fmt(s.get("growth_rate_per_s"), ".2f"),
         fmt(pred.get("growth_rate_per_s"), ".2f") + " (19)"),
        ("limit-cycle amplitude of ẏ_Rc [m/s]" if s.get("self_excited") is not False
         else "ẏ_Rc amplitude at the end, decayed [m/s]", f"{rd.observed_amplitude(osc):.4f}",
         fmt(pred.get("vR_amplitude_closed_form"), ".4f") + " (23), "
         + fmt(pred.get("vR_amplitude_exact"), ".4f") + " (21)"),
    ]
    lines = [f"## {run.kind} run `{run.path.name}`", "",
             f"status: **{s.get('status', '–')}** {s.get('message', '') or ''}", "",
             "| quantity | measured | minimal model |", "|---|---|---|"]
    lines += [f"| {a} | {b} | {c} |" for a, b, c in rows]
    lines += ["", f"exploited creepage range ({osc.wheel} wheel): "
              f"{nu_range[0]:.4f} … {nu_range[1]:.4f}",
              f"simulated {fmt(s.get('simulated_time_s'), '.3f')} s in "
              f"{fmt(s.get('wall_time_s'), '.1f')} s wall time"]
    if not pred:
        lines.append("\n(minimal-model predictions not available in this version)")
    return "\n".join(lines)


# ---- detailed-run series ------------------------------------------------------------------
def series_colour(wheel: str, slot: int, wheels: Sequence[str] = DEFAULT_WHEELS
                  ) -> tuple[int, int, int]:
    """Colour of a wheel's contact-slot series: the hue of the wheel's place in ``wheels``
    (the run's wheel names), shaded by slot."""
    hue = (WHEEL_PALETTE[wheels.index(wheel) % len(WHEEL_PALETTE)] if wheel in wheels
           else (120, 120, 120))
    base = np.array(hue, dtype=float)
    shade = SLOT_SHADES[slot % len(SLOT_SHADES)]
    rgb = base * shade if shade <= 1.0 else 255.0 - (255.0 - base) / shade
    return tuple(int(round(c)) for c in np.clip(rgb, 0.0, 255.0))


def _log_detailed_series(rec: rr.RecordingStream, run: rd.Run) -> None:
    """Per-wheel contact quantities (active slots only), angles of attack, axle bending
    (entity paths by part name, labels with the roles the part plays)."""
    roles = run.roles
    for wheel in run.wheels:
        key = f"contact.{wheel}"
        if f"{key}.active" not in run.data:
            continue
        active = np.asarray(run[f"{key}.active"], dtype=bool)
        series = {"creepage": run[f"{key}.creepage"][..., 1],
                  "creep_force": run[f"{key}.creep_force"][..., 1],
                  "normal_force": run[f"{key}.normal_force"]}
        for k in range(active.shape[1]):
            rows = active[:, k]
            if not rows.any():
                continue
            slot = rd.SLOTS[k] if k < len(rd.SLOTS) else f"slot{k}"
            idx = _indexes(run, rows)
            for group, values in series.items():
                _scalars(rec, f"plots/{group}/{wheel}/{slot}", idx, values[rows, k],
                         colour=series_colour(wheel, k, run.wheels),
                         name=f"{names.role_label(wheel, roles)} {slot}")
    full = _indexes(run)
    for axle in run.axles:
        label = names.role_label(axle, roles)
        _scalars(rec, f"plots/aoa/{axle}", full, run[f"aoa.{axle}"], name=label)
        if f"axle.{axle}.bending" in run.data:
            _scalars(rec, f"plots/bending/{axle}", full, run[f"axle.{axle}.bending"],
                     name=label)


# ---- safety and wear (issue 14) -------------------------------------------------------------
def _log_assessment(rec: rr.RecordingStream, run: rd.Run) -> None:
    """Y/Q per wheel against its Nadal limit (where in flange contact), the guiding force of
    each wheelset, the wear number Tγ per contact slot and the order spectrum of the inner
    leading rim's polygon (summary.json; its figures also in the summary document); nothing
    for a run saved before these existed."""
    from trambogie.scenario.metrics import assessment_series, assessment_settings_of

    settings = assessment_settings_of(run.summary)
    if settings is None or not any(f"contact.{w}.force_track" in run.data for w in run.wheels):
        return
    series = assessment_series(run.data, settings)
    full = _indexes(run)
    for wheel in run.wheels:
        if f"wheel.{wheel}.yq" not in series:
            continue
        colour = series_colour(wheel, 0, run.wheels)
        yq = np.nan_to_num(series[f"wheel.{wheel}.yq"], nan=0.0)
        _scalars(rec, f"plots/yq/{wheel}/yq", full, yq, colour=colour, name=f"{wheel} Y/Q")
        nadal = series[f"wheel.{wheel}.nadal"]
        flange = np.isfinite(nadal)
        if flange.any():
            _scalars(rec, f"plots/yq/{wheel}/nadal", _indexes(run, flange), nadal[flange],
                     colour=series_colour(wheel, 2, run.wheels), name=f"{wheel} Nadal limit")
        tg = series[f"contact.{wheel}.tgamma"]
        active = np.asarray(run[f"contact.{wheel}.active"], dtype=bool)
        for k in range(tg.shape[1]):
            if active[:, k].any():
                slot = rd.SLOTS[k] if k < len(rd.SLOTS) else f"slot{k}"
                _scalars(rec, f"plots/tgamma/{wheel}/{slot}", _indexes(run, active[:, k]),
                         tg[active[:, k], k], colour=series_colour(wheel, k, run.wheels),
                         name=f"{wheel} {slot}")
    for axle in run.axles:
        key = f"axle.{axle}.guiding_force"
        if key in series:
            _scalars(rec, f"plots/guiding_force/{axle}", full, series[key],
                     name=names.role_label(axle, run.roles))
    poly = run.summary.get("polygon")
    if isinstance(poly, dict) and poly.get("amplitude_m"):
        rec.log(bp.POLYGON, rr.BarChart(np.asarray(poly["amplitude_m"][1:], dtype=float) * 1e9),
                static=True)


def assessment_markdown(summary: dict) -> str:
    """Safety, energy and polygon figures of summary.json as a markdown section."""
    def num(value, spec: str) -> str:
        return "–" if not isinstance(value, (int, float)) else format(value, spec)

    lines = ["## safety and wear", ""]
    design = summary.get("track_design") or {}
    lines.append(f"cant {num(design.get('cant_m'), '.3f')} m, cant deficiency "
                 f"{num(design.get('cant_deficiency_m'), '.4f')} m, uncompensated lateral "
                 f"acceleration {num(design.get('uncompensated_lateral_acceleration_m_s2'), '.3f')}"
                 " m/s²")
    a = summary.get("assessment") or {}
    lines += ["", "| wheel | Y/Q max | Nadal min | Y max [kN] | Tγ mean [N] |", "|---|---|---|---|---|"]
    for wheel, w in (a.get("wheels") or {}).items():
        y = w.get("Y_max_N")
        lines.append(f"| {wheel} | {num(w.get('yq_max'), '.3f')} | {num(w.get('nadal_min'), '.3f')} "
                     f"| {num(None if y is None else y / 1e3, '.2f')} "
                     f"| {num(w.get('tgamma_mean_last_window_N'), '.1f')} |")
    for axle, g in (a.get("axles") or {}).items():
        lines.append(f"\nguiding force {axle}: max |ΣY| {num(g.get('guiding_force_max_abs_N'), '.0f')} N")
    e = summary.get("cycle_energy") or {}
    if e:
        lines.append(f"\ninner leading contact over one period: dissipated "
                     f"{num(e.get('dissipated_J'), '.3f')} J, fed into the vibration "
                     f"{num(e.get('fed_into_vibration_J'), '.3g')} J (minimal model (11): "
                     f"{num(e.get('minimal_model_fed_J'), '.3g')} J); contact damping "
                     f"{num(e.get('contact_damping_N_s_m'), '.0f')} N s/m against κ = "
                     f"{num(e.get('minimal_model_kappa_N_s_m'), '.0f')} and κ_c = "
                     f"{num(e.get('minimal_model_critical_kappa_N_s_m'), '.0f')} N s/m (12)")
    poly = summary.get("polygon") or {}
    if poly:
        lines.append(f"\npolygon of the {poly.get('wheel')} rim over {poly.get('passes')} passes: "
                     f"dominant order {poly.get('dominant_order')}, eq. (24) "
                     f"{num(poly.get('predicted_order_eq24'), '.2f')}")
    return "\n".join(lines)
