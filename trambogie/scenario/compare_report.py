"""The Markdown report of a comparison (:mod:`trambogie.scenario.compare`), from its result.

Sections: the verdict table (a row per variant: both models' verdicts, frequencies, growth
rates and ẏ_Rc amplitudes), the reduced parameters against Table 1, the damping budget of
mode 1 per element at the inner leading contact for every variant (with the minimal model's
structural and creep damping), the measured reasons of the disagreements, how each stage
ran, and the figures of :mod:`trambogie.viz.compare_figures`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

TABLE1_MODES = {"f": (48.35, 118.27), "m": (358.8, 191.8), "zeta": (0.0219, 0.070)}  # notes/table1


def _f(value: Any, spec: str = ".3g") -> str:
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    try:
        x = float(value)
    except (TypeError, ValueError):
        return str(value)
    return "–" if not math.isfinite(x) else format(x, spec)


def _table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return lines


def _bold(word: str) -> str:
    """Instability in bold."""
    return f"**{word}**" if word in ("unstable", "self-excited") else word


def _get(row: Mapping[str, Any], *path: str) -> Any:
    node: Any = row
    for key in path:
        node = node.get(key) if isinstance(node, Mapping) else None
    return node


def verdict_rows(rows: Sequence[Mapping[str, Any]]) -> list[str]:
    header = ["variant", "minimal (reduced)", "detailed run", "agree", "f min. [Hz]",
              "f det. run [Hz]", "f det. mode 1 [Hz]", "σ (19) [1/s]", "σ min. eig. [1/s]",
              "σ min. sim. [1/s]", "σ det. mode 1 [1/s]", "σ det. run [1/s]", "A (23) [m/s]",
              "A (21) [m/s]", "A min. sim. [m/s]", "A det. run [m/s]"]
    body = []
    for r in rows:
        if r.get("status") != "complete":
            body.append([r["name"], f"*{r['status']}*", r.get("message") or ""] + [""] * (len(header) - 3))
            continue
        body.append([
            r["name"], _bold(r["verdicts"]["minimal"]), _bold(r["verdicts"]["detailed"]),
            _f(r.get("agree")),
            _f(r["minimal_frequency_hz"], ".2f"), _f(r["detailed_frequency_hz"], ".2f"),
            _f(_get(r, "detailed_linear", "mode1", "frequency_hz"), ".2f"),
            _f(r["predicted_growth_rate"], "+.2f"),
            _f(_get(r, "minimal", "eigen_growth_rate_per_s"), "+.2f"),
            _f(_get(r, "minimal", "simulation", "compared", "growth_rate_per_s"), "+.2f"),
            _f(_get(r, "detailed_linear", "mode1", "growth_rate_per_s"), "+.2f"),
            _f(r["detailed_growth_rate"], "+.2f"), _f(r["predicted_amplitude"], ".3g"),
            _f(_get(r, "minimal", "prediction", "vR_amplitude_exact"), ".3g"),
            _f(_get(r, "minimal", "simulation", "compared", "amplitude"), ".3g"),
            _f(r["detailed_amplitude"], ".3g")])
    return _table(header, body)


PARAMETER_COLUMNS = (("mA", "m_A [kg]", ".1f"), ("mR", "m_R [kg]", ".1f"), ("cA", "c_A [N/m]", ".4g"),
                     ("cR", "c_R [N/m]", ".4g"), ("dA", "d_A [N s/m]", ".0f"),
                     ("dR", "d_R [N s/m]", ".0f"), ("k2", "k_2 [-]", ".4g"), ("FN", "F_N [N]", ".0f"),
                     ("gamma", "γ [rad]", ".4f"), ("A", "A [-]", ".2f"))


def parameter_rows(rows: Sequence[Mapping[str, Any]],
                   table1: Mapping[str, float] | None) -> list[str]:
    header = ["variant"] + [c[1] for c in PARAMETER_COLUMNS] + [
        "κ = k₂k₃/V₀ [N s/m]", "f₁, f₂ [Hz]", "m₁, m₂ [kg]", "ζ₁, ζ₂ [-]"]
    body = []
    for r in rows:
        p = r.get("reduced_parameters")
        if not p:
            continue
        modes = _get(r, "reduction", "modes", "identified") or []
        pair = [(m["frequency_hz"], m["mass_kg"], m["damping_ratio"]) for m in modes]
        body.append([r["name"]] + [_f(p[k], spec) for k, _, spec in PARAMETER_COLUMNS] + [
            _f(_get(r, "minimal", "creep_damping"), ".0f"),
            ", ".join(_f(x[0], ".2f") for x in pair), ", ".join(_f(x[1], ".0f") for x in pair),
            ", ".join(_f(x[2], ".4f") for x in pair)])
    if table1:
        body.append(["*Table 1*"] + [_f(table1.get(k), spec) for k, _, spec in PARAMETER_COLUMNS]
                    + [_f(table1.get("creep_damping"), ".0f"),
                       ", ".join(_f(x, ".2f") for x in TABLE1_MODES["f"]),
                       ", ".join(_f(x, ".0f") for x in TABLE1_MODES["m"]),
                       ", ".join(_f(x, ".4f") for x in TABLE1_MODES["zeta"])])
    return _table(header, body)


def element_label(element: str, inner: str) -> str:
    """A budget element's name with the inner/outer side of its wheel."""
    for side in ("left", "right"):
        if element.startswith(("contact_", "layer_")) and element.endswith(side):
            return f"{element} ({'inner' if side == inner else 'outer'})"
    return element


def budget_rows(rows: Sequence[Mapping[str, Any]]) -> list[str]:
    done = [r for r in rows if r.get("damping_budget_mode1")]
    if not done:
        return ["(no budget yet)"]
    inner = done[0]["reduction"]["inner_side"]
    elements = [k for k in done[0]["damping_budget_mode1"] if k != "total"]
    header = ["mode 1 at the inner leading contact"] + [r["name"] for r in done]
    body = []
    for el in elements:
        body.append([element_label(el, inner)]
                    + [_f(r["damping_budget_mode1"].get(el), "+.0f") for r in done])
    m1 = [_get(r, "detailed_linear", "mode1") or {} for r in done]
    mm = [_get(r, "minimal", "contact_referred", "modes")[0] for r in done]
    body += [
        ["**total d [N s/m]**"] + [f"**{_f(r['damping_budget_mode1']['total'], '+.0f')}**" for r in done],
        ["modal mass m [kg]"] + [_f(m.get("mass"), ".0f") for m in m1],
        ["frequency [Hz]"] + [_f(m.get("frequency_hz"), ".2f") for m in m1],
        ["growth rate −d/(2m) [1/s]"] + [_f(m.get("growth_rate_per_s"), "+.3f") for m in m1],
        ["*minimal: structure d₁/k_F1*"] + [_f(m["structure_damping"], "+.0f") for m in mm],
        ["*minimal: creep κ*"] + [_f(m["creep_damping"], "+.0f") for m in mm],
        ["*minimal: total*"] + [_f(m["damping"], "+.0f") for m in mm],
        ["*minimal: mass m₁/k_F1 [kg]*"] + [_f(m["mass"], ".0f") for m in mm],
        ["*minimal: (19) [1/s]*"] + [_f(m["growth_rate_per_s"], "+.3f") for m in mm],
    ]
    return _table(header, body)


GAP_COLUMNS = (("detailed", "detailed mode 1"), ("with_minimal_creep", "… with κ"),
               ("with_minimal_structure", "… with d₁/k_F1"), ("with_minimal_mass", "… with m₁/k_F1"),
               ("minimal", "minimal (19)"))


def gap_rows(rows: Sequence[Mapping[str, Any]]) -> list[str]:
    """Mode 1's growth rate with one part at a time taken from the minimal model."""
    done = [r for r in rows if r.get("mode1_gap")]
    if not done:
        return []
    header = ["variant"] + [c[1] + " [1/s]" for c in GAP_COLUMNS] + [
        "inner contact: det. / κ [N s/m]", "rest: det. / d₁/k_F1 [N s/m]", "mass: det. / m₁/k_F1 [kg]"]
    body = []
    for r in done:
        g = r["mode1_gap"]
        body.append([r["name"]] + [_f(g[k], "+.2f") for k, _ in GAP_COLUMNS] + [
            f"{_f(g['detailed_inner_contact_damping'], '+.0f')} / {_f(g['minimal_creep_damping'], '+.0f')}",
            f"{_f(g['detailed_rest_damping'], '+.0f')} / {_f(g['minimal_structure_damping'], '+.0f')}",
            f"{_f(g['detailed_mass'], '.0f')} / {_f(g['minimal_mass'], '.0f')}"])
    return ["", "What separates the growth rates of mode 1 (σ = −d/(2m) with one part exchanged "
            "for the minimal model's):", ""] + _table(header, body)


def growing_mode_lines(rows: Sequence[Mapping[str, Any]]) -> list[str]:
    lines = []
    for r in rows:
        growing = _get(r, "detailed_linear", "growing_modes") or []
        if growing:
            lines.append(f"- {r['name']}: " + "; ".join(
                f"{m['frequency_hz']:.2f} Hz, {m['growth_rate_per_s']:+.2f} 1/s, "
                f"{_f(m.get('mass'), '.0f')} kg, hub/rim {_f(m.get('eta'), '+.2f')}" for m in growing))
    return lines or ["- none in any finished variant"]


def run_rows(rows: Sequence[Mapping[str, Any]]) -> list[str]:
    header = ["variant", "status", "detailed run", "run wall [s]", "real-time factor",
              "reduction wall [s]", "notes"]
    body = []
    for r in rows:
        det = r.get("detailed") or {}
        red = _get(r, "reduction", "timings_s") or {}
        wall_red = sum(v.get("wall_s", 0.0) for v in red.values()) if red else None
        body.append([r["name"], r.get("status", ""), det.get("status", "–"),
                     _f(_get(det, "timings_s", "run", "wall_s"), ".0f"),
                     _f(det.get("real_time_factor"), ".3f"), _f(wall_red, ".0f"),
                     "; ".join(det.get("metric_notes") or []) or (r.get("message") or "")])
    return _table(header, body)


def render_report(result: Mapping[str, Any], command: str = "",
                  table1: Mapping[str, float] | None = None,
                  figures: Sequence[str] = ()) -> str:
    """The report's Markdown text."""
    rows = result.get("variants", [])
    opts = result.get("options", {})
    done = [r for r in rows if r.get("status") == "complete"]
    lines = ["# Detailed bogie against its reduced minimal model", ""]
    if command:
        lines += [f"Made with `{command}`.", ""]
    lines += [
        f"Status: **{result.get('status')}** ({len(done)} of {len(rows)} variants finished).  "
        f"Reduction {opts.get('settle_s')} s into the curve, fit band "
        f"{'-'.join(_f(x, 'g') for x in opts.get('band_hz', []))} Hz; minimal simulation from "
        f"the steady state with Δẏ_R = {opts.get('perturbation_vR_m_per_s')} m/s at the curve entry.",
        "",
        "Minimal verdict: dominant eigenvalue of (7) on the reduced parameters; detailed "
        "verdict: the run's `self_excited` metric (trambogie/scenario/metrics.py).  σ: growth "
        "rates (negative: decay); A: ẏ_Rc (minimal: ẏ_R) amplitudes; mode 1: the detailed "
        "model linearised about the state of the reduction, all contacts' creep included.",
        "", "## Verdicts", ""]
    lines += verdict_rows(rows)
    lines += ["", "## Reduced parameters (trambogie reduce)", ""]
    lines += parameter_rows(rows, table1)
    lines += ["", "## Damping budget of mode 1 [N s/m]", "",
              "Per element, at the inner leading rim's contact point "
              "(trambogie/bogie/crosscheck.py): positive dissipates, negative feeds the mode.", ""]
    lines += budget_rows(rows)
    lines += gap_rows(rows)
    lines += ["", "Growing modes of the detailed linearisation (20-200 Hz):", ""]
    lines += growing_mode_lines(rows)
    lines += ["", "## Disagreements", ""]
    reasons = [f"- **{r['name']}**: {r['disagreement']['text']}" for r in done if r.get("disagreement")]
    lines += reasons or ["None among the finished variants."]
    warnings = [f"- **{r['name']}**: {w}" for r in done for w in r.get("warnings") or []]
    if warnings:
        lines += ["", "## Warnings", ""] + warnings
    lines += ["", "## Runs", ""]
    lines += run_rows(rows)
    if figures:
        lines += ["", "## Figures", ""] + [f"![{name}]({name})" for name in figures]
    return "\n".join(lines) + "\n"


__all__ = ["element_label", "render_report"]
