"""PNG figures of a detailed ↔ minimal comparison (``trambogie compare``).

Drawn from what the comparison saved (``compare.json`` and the variants' time histories,
:mod:`trambogie.scenario.compare_runner`), never by running a model:

- ``overlay.png``: a row per variant: ẏ_Rc of the detailed run and ẏ_R − V_c (= V₀ν_y, the
  same lateral slip velocity, :func:`overlay_series`) of the minimal model on the reduced
  parameters over the time since the curve entry (the detailed run's t − t_e; the minimal
  model starts at its perturbed steady state at t = 0), and their "peaks"
  envelopes on a log scale with the growth rates of (19) and of the detailed linearisation's
  mode 1 drawn from the first envelope point after the transient;
- ``comparison.png``: frequency, growth rate and ẏ_Rc amplitude per variant: the minimal
  model (eigenvalue, (19), (23), simulation) against the detailed model (linearised mode 1,
  run); filled markers where the model's verdict is "unstable" / "self-excited";
- ``budget.png``: the damping budget of mode 1 at the inner leading contact per variant,
  elements grouped (positive: dissipate; negative: feed the mode), the total, and the
  minimal model's structural and creep damping beside it.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from trambogie import signals
from trambogie.bogie import names
from trambogie.errors import UserError
from trambogie.params import ParameterError

DPI = 120
ENVELOPE_FLOOR = 1e-7   # m/s: envelope points below are integrator noise, not drawn
BEFORE_ENTRY_S = 0.3    # s of the straight shown before the curve entry


def complete_rows(result: Mapping[str, Any]) -> list[dict[str, Any]]:
    return [r for r in result.get("variants", []) if r.get("status") == "complete"]


def overlay_series(row: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """The saved series of one variant on the common time axis (time since the curve
    entry [s]): ``detailed_t``, ``detailed_v`` (``yRc_dot`` of the detailed run, from
    ``BEFORE_ENTRY_S`` before the entry) and ``minimal_t``, ``minimal_v`` (the minimal
    simulation up to the end of the detailed run).

    The detailed ẏ_Rc is the lateral slip velocity of the inner leading contact point
    (V₀ × its lateral creepage, :mod:`trambogie.bogie.model`); its counterpart in the minimal
    model (3) is ẏ_R − V_c = V₀ ν_y, so ``minimal_v`` is ``vR`` minus the steady V_c of the
    simulation's summary (``steady_state.Vc``): the same oscillation on the same offset.
    """
    det_dir = Path(row["detailed"]["results_dir"])
    min_dir = Path(row["minimal"]["simulation"]["results_dir"])
    t_e = float(row["detailed"]["curve_entry_time_s"])
    try:
        with np.load(det_dir / "timeseries.npz") as npz:
            t, v = npz["t"] - t_e, npz["yRc_dot"]
        with np.load(min_dir / "timeseries.npz") as npz:
            tm, vm = npz["t"], npz["vR"]
        Vc = float(json.loads((min_dir / "summary.json").read_text())["steady_state"]["Vc"])
    except (OSError, KeyError, ValueError, TypeError) as exc:
        raise UserError(f"compare figures: cannot read the saved series of {row['name']!r} "
                        f"({exc})") from None
    keep = t >= -BEFORE_ENTRY_S
    end = float(t[-1]) if t.size else 0.0
    keep_m = tm <= end + 1e-9
    return {"detailed_t": t[keep], "detailed_v": v[keep], "minimal_t": tm[keep_m],
            "minimal_v": vm[keep_m] - Vc}


def _envelope(t: np.ndarray, v: np.ndarray, f_hz: float | None) -> tuple[np.ndarray, np.ndarray]:
    """"peaks" envelope after the entry; empty where there is no oscillation."""
    sel = t >= 0
    try:
        te, ae = signals.envelope(t[sel], v[sel], "peaks",
                                  min_period=0.7 / f_hz if f_hz else None)
    except ParameterError:
        return np.empty(0), np.empty(0)
    ok = ae > ENVELOPE_FLOOR
    return te[ok], ae[ok]


def _growth_line(ax, te: np.ndarray, ae: np.ndarray, t_from: float, sigma: float | None,
                 end: float, style: dict[str, Any]) -> None:
    """Line a₀ e^{σ(t − t₀)} from the first envelope point at or after ``t_from``."""
    if sigma is None or not math.isfinite(sigma):
        return
    idx = np.nonzero(te >= t_from)[0]
    if idx.size == 0:
        return
    t0, a0 = float(te[idx[0]]), float(ae[idx[0]])
    tt = np.linspace(t0, end, 50)
    ax.semilogy(tt, a0 * np.exp(sigma * (tt - t0)), **style)


def _sigma_mode1(row: Mapping[str, Any]) -> float | None:
    mode1 = (row.get("detailed_linear") or {}).get("mode1") or {}
    return mode1.get("growth_rate_per_s")


def figure_overlay(result: Mapping[str, Any]) -> Figure:
    """ẏ_Rc histories and envelopes of both models, a row per complete variant."""
    rows = complete_rows(result)
    fig = Figure(figsize=(11.0, 2.6 * max(len(rows), 1)), layout="constrained")
    if not rows:
        fig.text(0.5, 0.5, "no finished variant yet", ha="center")
        return fig
    axes = np.atleast_2d(fig.subplots(len(rows), 2, squeeze=False))
    for (ax, ax_env), row in zip(axes, rows, strict=True):
        s = overlay_series(row)
        ax.plot(s["detailed_t"], s["detailed_v"], color="tab:blue", lw=0.5, label="detailed ẏ_Rc")
        ax.plot(s["minimal_t"], s["minimal_v"], color="tab:orange", lw=0.5, alpha=0.8,
                label="minimal ẏ_R − V_c (reduced parameters)")
        ax.axvline(0.0, color="k", ls="-.", lw=0.8)
        ax.set_ylabel("[m/s]")
        ax.set_title(f"{row['name']}: detailed {row['verdicts']['detailed']}, "
                     f"minimal {row['verdicts']['minimal']}", fontsize=9)
        ax.grid(alpha=0.3)
        end = float(s["detailed_t"][-1]) if s["detailed_t"].size else 1.0
        f_det, f_min = row.get("detailed_frequency_hz"), row.get("minimal_frequency_hz")
        te, ae = _envelope(s["detailed_t"], s["detailed_v"], f_det)
        tm, am = _envelope(s["minimal_t"], s["minimal_v"], f_min)
        if te.size:
            ax_env.semilogy(te, ae, ".", ms=1.5, color="tab:blue", label="detailed envelope")
        if tm.size:
            ax_env.semilogy(tm, am, ".", ms=1.5, color="tab:orange", label="minimal envelope")
        transient = float(row["detailed"].get("transient_s") or 0.3)
        _growth_line(ax_env, tm, am, 0.0, row.get("predicted_growth_rate"), end,
                     {"color": "tab:red", "ls": "--", "lw": 1.0,
                      "label": f"(19) σ = {_fmt(row.get('predicted_growth_rate'), '+.2f')} 1/s"})
        _growth_line(ax_env, te, ae, transient, _sigma_mode1(row), end,
                     {"color": "tab:green", "ls": ":", "lw": 1.2,
                      "label": f"detailed mode 1 σ = {_fmt(_sigma_mode1(row), '+.2f')} 1/s"})
        top = max([float(np.max(a)) for a in (ae, am) if a.size] or [1.0])
        ax_env.set_ylim(max(ENVELOPE_FLOOR, 1e-7 * top), 3.0 * top)  # seven decades
        ax_env.set_ylabel("amplitude [m/s]")
        ax_env.grid(alpha=0.3, which="both")
        ax_env.set_xlim(-0.05 * end, end)
        ax_env.legend(fontsize=6, loc="lower left")
    axes[0, 0].legend(fontsize=7, loc="upper right")
    for ax in axes[-1]:
        ax.set_xlabel("time since the curve entry [s]")
    return fig


def _fmt(value: Any, spec: str) -> str:
    return "n/a" if value is None or not math.isfinite(float(value)) else format(float(value), spec)


def _value(x: Any) -> float:
    return math.nan if x is None else float(x)


def comparison_series(rows: Sequence[Mapping[str, Any]]) -> dict[str, dict[str, list[float]]]:
    """Per quantity (frequency, growth, amplitude) the series of both models over the rows."""
    def get(row, *path):
        node: Any = row
        for key in path:
            node = (node or {}).get(key) if isinstance(node, Mapping) else None
        return _value(node)

    series = {
        "frequency [Hz]": {
            "minimal eigenvalue": [get(r, "minimal_frequency_hz") for r in rows],
            "minimal simulation": [get(r, "minimal", "simulation", "compared", "frequency_hz")
                                   for r in rows],
            "detailed mode 1 (linearised)": [get(r, "detailed_linear", "mode1", "frequency_hz")
                                             for r in rows],
            "detailed run": [get(r, "detailed_frequency_hz") for r in rows]},
        "growth rate [1/s]": {
            "minimal eigenvalue": [get(r, "minimal", "eigen_growth_rate_per_s") for r in rows],
            "minimal (19)": [get(r, "predicted_growth_rate") for r in rows],
            "detailed mode 1 (linearised)": [get(r, "detailed_linear", "mode1", "growth_rate_per_s")
                                             for r in rows],
            "detailed run": [get(r, "detailed_growth_rate") for r in rows]},
        "ẏ_Rc amplitude [m/s]": {
            "minimal (23)": [get(r, "predicted_amplitude") for r in rows],
            "minimal (21)-(22)": [get(r, "minimal", "prediction", "vR_amplitude_exact") for r in rows],
            "minimal simulation": [get(r, "minimal", "simulation", "compared", "amplitude")
                                   for r in rows],
            "detailed run": [get(r, "detailed_amplitude") for r in rows]},
    }
    return series


MARKERS = {"minimal eigenvalue": ("o", "tab:orange"), "minimal (19)": ("s", "tab:red"),
           "minimal (23)": ("s", "tab:red"), "minimal (21)-(22)": ("^", "tab:red"),
           "minimal simulation": ("D", "tab:orange"),
           "detailed mode 1 (linearised)": ("v", "tab:green"), "detailed run": ("o", "tab:blue")}


def figure_comparison(result: Mapping[str, Any]) -> Figure:
    """Frequencies, growth rates and amplitudes of both models per variant."""
    rows = complete_rows(result)
    fig = Figure(figsize=(max(6.0, 1.2 * len(rows) + 3.0), 9.0), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    x = np.arange(len(rows))
    mode1 = comparison_series(rows)["growth rate [1/s]"]["detailed mode 1 (linearised)"]
    filled = {"minimal": [bool(r["minimal_unstable"]) for r in rows],
              "detailed mode 1 (linearised)": [sigma > 0 for sigma in mode1],
              "detailed run": [bool(r["detailed_self_excited"]) for r in rows]}
    for ax, (quantity, series) in zip(axes, comparison_series(rows).items(), strict=True):
        for k, (label, values) in enumerate(series.items()):
            marker, color = MARKERS[label]
            fill = filled[label] if label in filled else filled["minimal"]
            offset = (k - 1.5) * 0.08
            for xi, value, solid in zip(x, values, fill, strict=True):
                ax.plot(xi + offset, value, marker, color=color, ms=6,
                        mfc=color if solid else "white",
                        label=label if xi == 0 else None)
        if quantity.startswith("growth"):
            ax.axhline(0.0, color="k", lw=0.6)
        ax.set_ylabel(quantity)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
    axes[0].set_title("detailed model against the minimal model on its reduced parameters\n"
                      "(filled: unstable / growing / self-excited)", fontsize=9)
    axes[-1].set_xticks(x, [r["name"] for r in rows], rotation=20, ha="right", fontsize=8)
    return fig


def element_group(element: str, roles: Mapping[str, str]) -> str:
    """The group of a budget element in ``budget.png`` by the role of its part (``roles``:
    :func:`trambogie.bogie.names.resolve_roles`; element names ``contact_<wheel>``,
    ``layer_<wheel>``, ``primary_<axle>_<±1>``)."""
    kind, _, part = element.partition("_")
    if kind == "contact":
        if part == roles.get("inner_leading_wheel"):
            return "inner leading contact"
        if part == roles.get("outer_leading_wheel"):
            return "outer leading contact"
    if kind in ("contact", "layer", "primary") and part:
        axle = names.axle_of(part) if kind != "primary" else part.rpartition("_")[0]
        # the leading axle's two contacts are named above
        role = ("leading" if axle == roles.get("leading_axle") else
                "trailing" if axle == roles.get("trailing_axle") else "other")
        return {"contact": f"{role} contacts", "layer": f"{role} wheels' layers",
                "primary": f"{role} primaries"}[kind]
    return "secondary, traction, rest"


GROUP_ORDER = ("inner leading contact", "outer leading contact", "trailing contacts",
               "other contacts", "leading wheels' layers", "trailing wheels' layers",
               "other wheels' layers", "leading primaries", "trailing primaries",
               "other primaries", "secondary, traction, rest")
OTHER_GROUPS = ("other contacts", "other wheels' layers", "other primaries")  # > 2 axles


def budget_groups(row: Mapping[str, Any]) -> dict[str, float]:
    """Mode 1's damping budget [N s/m] summed per group of :func:`element_group`."""
    budget = row.get("damping_budget_mode1") or {}
    reduction = row["reduction"]
    roles = names.roles_of(reduction, reduction.get("inner_side"))
    out = dict.fromkeys(GROUP_ORDER, 0.0)
    for element, value in budget.items():
        if element != "total":
            out[element_group(element, roles)] += float(value)
    return {k: v for k, v in out.items() if v or k not in OTHER_GROUPS}


def figure_budget(result: Mapping[str, Any]) -> Figure:
    """Stacked damping budget of mode 1 per variant, the minimal model's beside it."""
    rows = [r for r in complete_rows(result) if r.get("damping_budget_mode1")]
    fig = Figure(figsize=(max(6.0, 1.3 * len(rows) + 2.0) + 3.0, 5.0), layout="constrained")
    ax = fig.subplots()
    colors = dict(zip(GROUP_ORDER, ("tab:red", "tab:pink", "tab:purple", "plum", "tab:blue",
                                    "tab:cyan", "lightblue", "tab:green", "tab:olive",
                                    "yellowgreen", "tab:gray"), strict=True))
    for xi, row in enumerate(rows):
        up = down = 0.0
        for group, value in budget_groups(row).items():
            base = up if value >= 0 else down
            ax.bar(xi - 0.17, value, 0.3, bottom=base, color=colors[group],
                   label=group if xi == 0 else None)
            up, down = (up + value, down) if value >= 0 else (up, down + value)
        total = float(row["damping_budget_mode1"]["total"])
        ax.plot(xi - 0.17, total, "k_", ms=22, mew=2, label="detailed total" if xi == 0 else None)
        mm = row["minimal"]["contact_referred"]["modes"][0]
        ax.bar(xi + 0.17, mm["structure_damping"], 0.3, color="tab:orange", alpha=0.7,
               label="minimal structure d₁/k_F1" if xi == 0 else None)
        ax.bar(xi + 0.17, mm["creep_damping"], 0.3, color="tab:brown", alpha=0.7,
               label="minimal creep κ" if xi == 0 else None)
        ax.plot(xi + 0.17, mm["damping"], "_", ms=22, mew=1, color="0.4",
                label="minimal total" if xi == 0 else None)
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xticks(np.arange(len(rows)), [r["name"] for r in rows], rotation=20, ha="right",
                  fontsize=8)
    ax.set_ylabel("modal damping at the inner leading contact [N s/m]")
    ax.set_title("damping budget of mode 1 at the inner leading contact\n(left bar: detailed, "
                 "per element group; right bar: minimal model on the reduced parameters)",
                 fontsize=9)
    ax.grid(alpha=0.3, axis="y")
    fig.legend(*ax.get_legend_handles_labels(), fontsize=7, loc="outside right upper")
    return fig


FIGURES = {"overlay.png": figure_overlay, "comparison.png": figure_comparison,
           "budget.png": figure_budget}


def write_compare_figures(result: Mapping[str, Any], out_dir: str | Path) -> list[Path]:
    """Write the figures of a comparison result into ``out_dir``; return their paths (none
    while no variant is finished)."""
    if not complete_rows(result):
        return []
    out = Path(out_dir)
    written = []
    for name, draw in FIGURES.items():
        fig = draw(result)
        FigureCanvasAgg(fig)
        fig.savefig(out / name, dpi=DPI)
        written.append(out / name)
    return written


__all__ = ["budget_groups", "comparison_series", "element_group", "figure_budget",
           "figure_comparison", "figure_overlay", "overlay_series", "write_compare_figures"]
