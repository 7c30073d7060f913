"""PNG figures of a run: ``trambogie figures RESULTS_DIR --out DIR``.

Written without a display (matplotlib's Agg canvas, no pyplot state):

- ``vRc_time.png``: ẏ_Rc of the inner leading wheel (minimal run: ẏ_R) over time with the
  minimal model's predictions, labelled with their source ("minimal model, Table 1"):
  the limit-cycle amplitudes (23), (21) as grey reference lines and, beside a run that is
  itself self-excited, the growth envelope (19) anchored to the run (over a decaying run a
  predicted growth would read as the run's envelope: it is named in the legend only);
  below, the last ten periods of the run's dominant (Welch) frequency as the deviation
  from the run's centre in mm/s.
- ``creep_characteristic.png``: the creep force law (Polach for a detailed run, the
  minimal run's own law) with the range of creepage the oscillation exploits shaded, and
  the run's samples.
- ``vRc_spectrum.png``: Welch PSD of ẏ_Rc with the dominant frequency marked (and the
  predicted one); a run at rest or too short for a spectrum says so instead of marking
  a "peak" (:func:`trambogie.viz.run_data.spectrum_problem`).
- ``curve_entry.png`` (detailed runs): angles of attack and normal forces of every wheel
  and contact slot through the curve entry.

What is drawn and how envelopes, ranges and spectra are obtained: :mod:`trambogie.viz.run_data`.
The predictions use the run's own parameters (minimal run) or ``--model``/``--set``
(default Table 1) for a detailed run.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from trambogie.bogie import names
from trambogie.viz import run_data as rd

DPI = 120
ENTRY_WINDOW = (-1.0, 2.0)  # s around the curve entry in curve_entry.png


def write_run_figures(args, out_dir: Path, notes: list[str] | None = None) -> list[Path]:
    """Write the figures of the run in ``args.target`` to ``out_dir``; return the paths.

    ``args`` needs ``target`` (results directory) and may carry ``model`` and
    ``overrides`` (``--model FILE``, ``--set NAME=VALUE``) for the predictions.  What a
    figure shows instead of a result (no dominant frequency, a run at rest) is appended
    to ``notes``, for the command to print.
    """
    run = rd.load_run(args.target)
    model, overrides = getattr(args, "model", None), getattr(args, "overrides", None) or ()
    params = rd.minimal_params_for(run, model, overrides)
    osc = rd.oscillation(run, params)
    pred = rd.prediction(params)
    ctx = RunContext(run, osc, pred, rd.prediction_source(run, model, overrides),
                     rd.amplitude_floor(run))
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    figures = {
        "vRc_time.png": figure_vrc(ctx),
        "creep_characteristic.png": figure_characteristic(ctx, params, rd.law_name(run)),
        "vRc_spectrum.png": figure_spectrum(ctx),
    }
    if run.kind == rd.DETAILED:
        figures["curve_entry.png"] = figure_curve_entry(run)
    if notes is not None:
        notes.extend(figure_notes(ctx))
    written = []
    for name, fig in figures.items():
        path = out_dir / name
        FigureCanvasAgg(fig)
        fig.savefig(path, dpi=DPI)
        written.append(path)
    return written


def figure_notes(ctx: RunContext) -> list[str]:
    """What the figures say instead of a number: no spectral peak, a run at rest."""
    notes = []
    problem = rd.spectrum_problem(ctx.osc, rd.spectrum(ctx.osc)[2], ctx.floor)
    if problem is not None:
        notes.append(f"vRc_spectrum.png: no dominant frequency: {problem}")
    if rd.at_rest(ctx.osc, ctx.floor, tail=True):
        notes.append(f"creep_characteristic.png: at rest over the last third (ẏ_Rc varies by "
                     f"less than {ctx.floor:g} m/s): no exploited creepage range")
    status = ctx.status_note()
    if status:
        notes.append(f"{status.lstrip(' —')}: the figures show the record up to there")
    return notes


@dataclass(frozen=True)
class RunContext:
    """What every figure of a run needs: the run, its oscillation, the minimal model's
    predictions (``pred``, None if unavailable) and where they come from (``source``, e.g.
    "minimal model, Table 1"), the run's at-rest amplitude ``floor`` [m/s]."""

    run: rd.Run
    osc: rd.Oscillation
    pred: dict[str, float] | None
    source: str
    floor: float

    @property
    def self_excited(self) -> bool:
        return rd.self_excited(self.run, self.osc)

    def status_note(self) -> str:
        s = self.run.summary
        status = s.get("status")
        if status in (None, "completed"):
            return ""
        t = s.get("simulated_time_s")
        return f" — run {status}" + (f" at t = {t:.3g} s" if isinstance(t, (int, float)) else "")


def _new(rows: int = 1, height: float = 4.0) -> tuple[Figure, np.ndarray]:
    fig = Figure(figsize=(8.0, height * rows), layout="constrained")
    axes = np.atleast_1d(fig.subplots(rows, 1))
    return fig, axes


def _predictions(ax, ctx: RunContext) -> list:
    """The minimal model's predictions, labelled as such: the growth envelope (19) only
    beside a run that is itself self-excited (anchored to it, a comparison of growth), the
    limit-cycle amplitudes (23), (21) as grey reference lines.  Returns the legend handles
    (their source is the legend's title)."""
    osc, pred = ctx.osc, ctx.pred
    handles: list = []
    if not pred:
        return handles
    sigma = pred.get("growth_rate_per_s")
    if sigma is not None and ctx.self_excited:
        t, env = rd.growth_envelope(osc, pred)
        handles += ax.plot(t, osc.centre + env, color="tab:orange", lw=1.2,
                           label=f"growth (19), σ = {sigma:+.2f} 1/s, anchored to the run")
        ax.plot(t, osc.centre - env, color="tab:orange", lw=1.2)
    elif sigma is not None:
        # a predicted growth drawn over a decaying run would read as the run's envelope
        handles += ax.plot([], [], " ", label=f"growth (19) at σ = {sigma:+.2f} 1/s: not "
                                              "drawn, this run does not grow")
    for key, eq, style in (("vR_amplitude_closed_form", "23", "--"),
                           ("vR_amplitude_exact", "21", ":")):
        if key in pred:
            for sign in (1.0, -1.0):
                line = ax.axhline(osc.centre + sign * pred[key], color="0.45", ls=style, lw=1.0,
                                  label=f"limit cycle ({eq}): ±{pred[key]:.4f} m/s about the "
                                        "run's centre")
                if sign > 0:
                    handles.append(line)
    return handles


def _run_verdict(ctx: RunContext) -> str:
    s = ctx.run.summary
    f, rate = s.get("vibration_frequency_hz"), s.get("growth_rate_per_s")
    if rd.at_rest(ctx.osc, ctx.floor):
        return f"at rest after t0 (varies by less than {ctx.floor:g} m/s)"
    parts = ["self-excited" if ctx.self_excited else "decaying"]
    if isinstance(f, (int, float)):
        parts.append(f"{f:.2f} Hz")
    if isinstance(rate, (int, float)):
        parts.append(f"σ = {rate:+.2f} 1/s (fit)")
    return ", ".join(parts)


def figure_vrc(ctx: RunContext) -> Figure:
    """ẏ_Rc over the whole run and over the last ten periods, with the predictions."""
    osc = ctx.osc
    fig, (ax, zoom) = _new(2, 3.4)
    run_handles = ax.plot(osc.t, osc.v, color="tab:blue", lw=0.6, label="ẏ_Rc (run)")
    predicted = _predictions(ax, ctx)
    if osc.t0 > osc.t[0]:
        run_handles.append(ax.axvline(osc.t0, color="k", ls="-.", lw=0.8, label="curve entry"))
    ax.set_xlabel("t [s]")
    ax.set_ylabel("ẏ_Rc [m/s]")
    ax.grid(alpha=0.3)
    ax.set_title(f"lateral velocity of the {osc.wheel} wheel's contact point{ctx.status_note()}\n"
                 f"run: {_run_verdict(ctx)}; peak over the last third "
                 f"{rd.observed_amplitude(osc):.3g} m/s", fontsize=10)
    ax.add_artist(ax.legend(handles=run_handles, fontsize=7, loc="upper left"))
    if predicted:  # below the panel: the reference lines span the whole width
        ax.legend(handles=predicted, fontsize=7, loc="upper center", title=f"{ctx.source} "
                  "(prediction, not this run)", title_fontsize=7, bbox_to_anchor=(0.5, -0.2),
                  frameon=False)
    _zoom(zoom, ctx)
    return fig


def _zoom(zoom, ctx: RunContext) -> None:
    """The last ten periods as the deviation from the run's centre in mm/s: a small
    oscillation about 0.17 m/s stays readable (an offset axis read "1e−5+1.742e−1")."""
    osc = ctx.osc
    lo, hi = last_periods(ctx, 10)
    shown = (osc.t >= lo) & (osc.t <= hi)
    dev = osc.v[shown] - osc.centre
    # mm/s, or µm/s for a decayed ringing (a few µm/s at the end of a decaying run)
    small = dev.size and float(np.max(np.abs(dev))) < 1e-4
    scale, unit = (1e6, "µm/s") if small else (1e3, "mm/s")
    zoom.plot(osc.t[shown], scale * dev, color="tab:blue", lw=0.8)
    zoom.set_xlim(lo, hi)
    zoom.ticklabel_format(useOffset=False)
    zoom.axhline(0.0, color="k", lw=0.5)
    zoom.set_xlabel("t [s]")
    about = f" − {osc.centre:.4f} m/s" if osc.centre != 0.0 else ""
    zoom.set_ylabel(f"ẏ_Rc{about} [{unit}]")
    zoom.grid(alpha=0.3)
    periods = "last ten periods" if lo > osc.t[0] else "whole record"
    zoom.set_title(f"{periods}, about the run's centre {osc.centre:.4f} m/s" if about
                   else periods, fontsize=10)


def last_periods(ctx: RunContext, periods: int) -> tuple[float, float]:
    """(t_start, t_end) of the last ``periods`` periods of the run's own oscillation.

    The period is the run's Welch peak, or its summary's vibration frequency, or the
    minimal model's predicted frequency when the record has neither (the prediction can be
    far off: 82 Hz for the 4 c_A axle, whose detailed run vibrates at 48 Hz).
    """
    osc = ctx.osc
    _, _, f_peak = rd.spectrum(osc)
    f_run = ctx.run.summary.get("vibration_frequency_hz")
    if rd.spectrum_problem(osc, f_peak, ctx.floor) is None:
        f_ref = f_peak
    elif isinstance(f_run, (int, float)) and f_run > 0:
        f_ref = float(f_run)
    else:
        f_ref = (ctx.pred or {}).get("frequency_hz")
    span = periods / f_ref if f_ref else osc.t[-1] - osc.t[0]
    return float(max(osc.t[-1] - span, osc.t[0])), float(osc.t[-1])


def figure_characteristic(ctx: RunContext, params, law: str) -> Figure:
    """Creep force law, the run's samples and the exploited creepage range."""
    osc = ctx.osc
    fig, (ax,) = _new(1, 4.5)
    nu, F = rd.characteristic(osc, params, law)
    lo, hi = rd.exploited_range(osc)
    mask = rd.observed_phase(osc)
    stride = max(1, int(mask.sum()) // 5000)
    ax.plot(nu, F, color="0.3", lw=1.2, label=f"{law} law")
    ax.plot(osc.nu[mask][::stride], osc.Fy[mask][::stride], ".", ms=1.5, color="tab:blue",
            alpha=0.5, zorder=3, label="run (after t0)")
    if rd.at_rest(osc, ctx.floor, tail=True):
        ax.axvline(0.5 * (lo + hi), color="tab:orange", lw=1.5,
                   label=f"at rest over the last third: ν_y = {0.5 * (lo + hi):.4g} "
                         f"(ẏ_Rc varies by less than {ctx.floor:g} m/s)")
    else:
        inside = (nu >= lo) & (nu <= hi)
        ax.plot(nu[inside], F[inside], color="tab:orange", lw=3.0)
        ax.axvspan(lo, hi, color="tab:orange", alpha=0.2,
                   label=f"exploited: ν_y from {lo:.4f} to {hi:.4f}")
    ax.axhline(0.0, color="k", lw=0.5)
    ax.axvline(0.0, color="k", lw=0.5)
    ax.set_xlabel("lateral creepage ν_y [-]")
    ax.set_ylabel("lateral creep force F_y [N]")
    ax.set_title(f"creep force characteristic, {osc.wheel} wheel "
                 f"(F_N = {np.mean(osc.FN[mask]):.0f} N, V_0 = {osc.V0:.2f} m/s)"
                 + (f"\n{ctx.status_note().lstrip(' —')}" if ctx.status_note() else ""),
                 fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def figure_spectrum(ctx: RunContext) -> Figure:
    """Welch PSD of ẏ_Rc, the dominant and the predicted frequency marked."""
    osc, pred = ctx.osc, ctx.pred
    fig, (ax,) = _new(1, 4.0)
    f, psd, f_peak = rd.spectrum(osc)
    problem = rd.spectrum_problem(osc, f_peak, ctx.floor)
    ax.set_title(f"spectrum of ẏ_Rc over the second half after t0{ctx.status_note()}",
                 fontsize=10)
    if problem is not None:
        ax.text(0.5, 0.5, f"no dominant frequency:\n{problem}", ha="center", va="center",
                transform=ax.transAxes, wrap=True)
        ax.set_xticks([])
        ax.set_yticks([])
        return fig
    ax.semilogy(f[1:], psd[1:], color="tab:blue", lw=1.0, label="Welch PSD of ẏ_Rc")
    ax.axvline(f_peak, color="tab:red", lw=1.0, label=f"dominant {f_peak:.1f} Hz")
    if pred and pred.get("frequency_hz"):
        ax.axvline(pred["frequency_hz"], color="tab:orange", ls="--", lw=1.0,
                   label=f"{ctx.source}: {pred['frequency_hz']:.1f} Hz")
    ax.set_xlim(0.0, min(float(f[-1]), max(4.0 * f_peak, 50.0)))
    top = float(np.max(psd[1:]))
    if top > 0:
        ax.set_ylim(top * 1e-12, top * 10.0)  # twelve decades below the peak
    ax.set_xlabel("f [Hz]")
    ax.set_ylabel("PSD [(m/s)²/Hz]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    return fig


def figure_curve_entry(run: rd.Run) -> Figure:
    """Angles of attack and normal forces (every wheel and slot) through the curve entry."""
    fig, (ax_aoa, ax_fn) = _new(2, 3.2)
    t = run.t
    t_entry = run.summary.get("curve_entry_time_s")
    roles = run.roles
    for axle in run.axles:
        ax_aoa.plot(t, run[f"aoa.{axle}"], lw=1.0, label=names.role_label(axle, roles))
    for wheel in run.wheels:
        key = f"contact.{wheel}.normal_force"
        if key not in run.data:
            continue
        FN = run[key]
        for k in range(FN.shape[1]):
            if np.any(FN[:, k] > 0):
                slot = rd.SLOTS[k] if k < len(rd.SLOTS) else f"slot {k}"
                ax_fn.plot(t, FN[:, k], lw=0.8, label=f"{names.role_label(wheel, roles)} {slot}")
    for ax, label in ((ax_aoa, "angle of attack [rad]"), (ax_fn, "normal force [N]")):
        if t_entry is not None:
            ax.axvline(t_entry, color="k", ls="-.", lw=0.8, label="curve entry")
            ax.set_xlim(max(t[0], t_entry + ENTRY_WINDOW[0]), min(t[-1], t_entry + ENTRY_WINDOW[1]))
        ax.set_xlabel("t [s]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
    ax_aoa.set_title("through the curve entry")
    return fig
