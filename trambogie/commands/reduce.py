"""``trambogie reduce SCENARIO [--set K=V]… [--settle S] [--settle-check S2] [--band LO HI]
[--out DIR] [--json]``.

Reduces the scenario's detailed bogie to the minimal model's parameters the way the paper
derived Table 1 (:mod:`trambogie.bogie.reduce`, :mod:`trambogie.reduction`): linearised
``--settle`` seconds into the curve with the inner leading contact's creep damping removed,
the lateral receptance at the inner leading rim's contact point is fitted over the band and
its two dominant modes give the 2-DOF chain.  Prints the modes and parameters against Table 1
and writes ``DIR/minimal_reduced.toml`` (accepted by every ``trambogie minimal …`` command via
``--model``), ``DIR/reduction.json`` and ``DIR/receptance.csv`` (default DIR:
``results/<scenario name>/reduction``).
"""

from __future__ import annotations

import sys
from pathlib import Path

from trambogie.commands.common import (
    add_json_option,
    add_settled_scenario_options,
    print_json,
    scenario_overrides,
)
from trambogie.errors import UserError

PARAMETER_FILE = "minimal_reduced.toml"
STRUCTURAL = ("mA", "mR", "cA", "cR", "dA", "dR")


def register(sub) -> None:
    p = sub.add_parser(
        "reduce",
        help="reduce the detailed bogie to the minimal model's parameters (Table 1's way)",
        description="Linearise the scenario's detailed bogie in the curve (inner leading "
                    "contact's creep damping removed), fit the lateral receptance at the inner "
                    "leading rim's contact point, identify its two dominant modes and write the "
                    "minimal model's 2-DOF chain as a parameter file "
                    "(trambogie/bogie/reduce.py, trambogie/reduction/).",
    )
    add_settled_scenario_options(p)
    p.add_argument("--settle-check", type=float, default=None, metavar="S2",
                   help="also reduce after S2 seconds of the same run and report the change")
    p.add_argument("--band", type=float, nargs=2, default=(30.0, 150.0), metavar=("LO", "HI"),
                   help="frequency band of the fit [Hz] (default 30 150)")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="output directory (default: results/<scenario name>/reduction)")
    add_json_option(p)
    p.set_defaults(func=run)


def _check_args(args, out: Path) -> None:
    if not args.settle > 0:
        raise UserError(f"--settle {args.settle}: must be > 0 s")
    if args.settle_check is not None and not args.settle_check > args.settle:
        raise UserError(f"--settle-check {args.settle_check}: must be after --settle "
                        f"{args.settle} s")
    lo, hi = args.band
    if not 0 < lo < hi:
        raise UserError(f"--band {lo:g} {hi:g}: need 0 < LO < HI [Hz]")
    if out.exists() and not out.is_dir():
        raise UserError(f"--out {out}: exists and is not a directory")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UserError(f"--out {out}: cannot create the directory ({exc.strerror})") from None


def _modes(modes) -> dict[str, list[float]]:
    return {"f": [m.frequency_hz for m in modes], "m": [m.mass for m in modes],
            "zeta": [m.damping_ratio for m in modes], "d": [m.damping for m in modes]}


def compute(scenario, settle: float, band: tuple[float, float], out: Path,
            settle_check: float | None = None) -> dict:
    """Reduce a loaded scenario, write the files into ``out`` and return the result dict."""
    from trambogie.bogie import reduce as bogie_reduce
    from trambogie.minimal.params import load_minimal
    from trambogie.reduction.parameter_file import minimal_structure_modes, write_minimal
    from trambogie.scenario.runner import settled_in_curve

    from trambogie.bogie.model import StopRun

    print(f"reduce: settling {settle:g} s in the curve ...", file=sys.stderr, flush=True)
    try:
        if settle_check is None:
            red = bogie_reduce.reduce_model(settled_in_curve(scenario, settle), tuple(band))
            later = None
        else:
            red, later = bogie_reduce.settle_check(scenario, settle, settle_check,
                                                   band_hz=tuple(band))
    except StopRun as exc:
        raise UserError(f"reduce: the settling run in the curve stopped ({exc})") from None
    baseline = load_minimal()
    values, sources = bogie_reduce.minimal_values(red, scenario.contact, baseline)
    path = out / PARAMETER_FILE
    reduced = write_minimal(path, values, sources, _header(scenario, settle, red))
    table1 = minimal_structure_modes(baseline)
    result = _result(red, reduced, baseline, table1, minimal_structure_modes(reduced))
    result.update(scenario=scenario.name, settle_s=settle, parameter_file=str(path))
    if later is not None:
        result["settle_check"] = _settle_change(red, later, settle_check)
    print_to = out / "reduction.json"
    import json

    from trambogie.jsonable import to_jsonable
    print_to.write_text(json.dumps(to_jsonable(result), indent=2) + "\n", encoding="utf-8")
    _write_receptance(out / "receptance.csv", red, reduced)
    return result


def _header(scenario, settle: float, red) -> list[str]:
    fit = red.identification.fit
    m1, m2 = (g.mode for g in red.identification.modes)
    return [
        "Minimal 2-DOF model reduced from the detailed bogie (trambogie reduce).",
        f"Scenario: {scenario.name}; linearised {settle:g} s into the curve with the inner",
        "leading contact's velocity dependence removed; driving-point lateral receptance at",
        "the inner leading rim's contact point, fitted over "
        f"{red.identification.band_hz[0]:g}-{red.identification.band_hz[1]:g} Hz "
        f"({fit.n_pairs} pole pairs, relative RMS error {fit.error_rms:.2g}).",
        f"Mode 1: {m1.frequency_hz:.3f} Hz, {m1.mass:.1f} kg, zeta {m1.damping_ratio:.4f}; "
        f"mode 2: {m2.frequency_hz:.3f} Hz, {m2.mass:.1f} kg, zeta {m2.damping_ratio:.4f}.",
        "The structural values reproduce these two modes exactly (reduce --json: exact_match);",
        "the others come from the detailed model's steady state or the baseline, as noted.",
        f"Made with: trambogie reduce {_relative(scenario.path)} --settle {settle:g}"
        + "".join(f" --set {o}" for o in scenario.overrides) + ".  SI units throughout.",
    ]


def _relative(path) -> str:
    """``path`` relative to the working directory where possible (the file is portable)."""
    try:
        return str(Path(path).resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return Path(path).name


def _result(red, reduced, baseline, table1, reduced_modes) -> dict:
    detailed = [g.mode for g in red.identification.modes]
    exact = [g.mode for g in red.exact]
    kappa_table1 = baseline.k2 * baseline.k3 / (baseline.Omega * (baseline.rC - baseline.l))
    from trambogie.minimal.steady import steady_state
    pt = red.point
    out = {k: getattr(reduced, k) for k in STRUCTURAL}
    out.update(V0=pt.V0, gamma=pt.gamma, FN=pt.FN, k2=reduced.k2, k3=reduced.k3,
               creep_damping=pt.creep_damping, creep_damping_table1=kappa_table1,
               V0_minimal=steady_state(reduced).V0)
    groups = {"detailed": _modes(detailed), "exact_decomposition": _modes(exact),
              "reduced": _modes(reduced_modes), "table1": _modes(table1)}
    out["mode_frequencies_hz"] = {k: v["f"] for k, v in groups.items()}
    out["modal_masses_kg"] = {k: v["m"] for k, v in groups.items()}
    out["damping_ratios"] = {k: v["zeta"] for k, v in groups.items()}
    out["modal_dampings_Ns_per_m"] = {k: v["d"] for k, v in groups.items()}
    out["table1"] = {k: getattr(baseline, k) for k in STRUCTURAL}
    out["closed_form"] = red.chain.closed_form.as_dict()
    out["exact_match"] = red.chain.exact
    out["match_mismatch"] = red.chain.mismatch
    out["hub_rim_ratio"] = list(red.hub_rim_ratio)
    out["with_creep_eigenvalues"] = [[complex(x) for x in lams] for lams in red.with_creep]
    out["growth_rates_with_creep_per_s"] = _with_creep(red, reduced)
    out["creep_damping_polach_2d"] = _polach_2d(pt, baseline)
    out["receptance_check"] = red.receptance_check
    out["operating_point"] = pt.as_dict()
    out["identification"] = red.identification.as_dict()
    out["exact_modes_in_band"] = [g.as_dict() for g in red.exact_groups]
    return out


def _with_creep(red, reduced) -> dict[str, list[float]]:
    """Growth rates [1/s] of the two modes with the inner contact's creep: the detailed
    model's least damped eigenvalue in each mode's window, the reduced minimal model's
    (bilinear law with the local k2) and its frequencies."""
    from trambogie.minimal.linear import linearise, modes
    minimal = sorted(modes(linearise(reduced)), key=lambda m: m.frequency_hz)
    return {"detailed": [max(lam.real for lam in lams) if lams else float("nan")
                         for lams in red.with_creep],
            "reduced": [m.growth_rate_per_s for m in minimal],
            "reduced_frequency_hz": [m.frequency_hz for m in minimal]}


def _polach_2d(pt, baseline) -> float:
    """κ [N s/m] of the minimal model's Polach law (pure lateral creepage, baseline C, a, b)
    at the detailed contact's normal force, lateral creepage and rolling speed: what the
    operating point alone makes of Table 1's creep damping."""
    import dataclasses

    from trambogie.minimal.laws import lateral_law
    law = lateral_law(dataclasses.replace(baseline, FN=float(pt.FN)), "polach")
    _, grad = law(abs(pt.creepage[1]), pt.V0)
    return float(grad) / pt.V0


def _settle_change(first, later, t_later: float) -> dict:
    """Relative change of the reduced quantities from the first to the later state."""
    a, b = first.chain.chain.as_dict(), later.chain.chain.as_dict()
    fa = [g.mode for g in first.identification.modes]
    fb = [g.mode for g in later.identification.modes]
    change = {k: b[k] / a[k] - 1.0 for k in a}
    change.update({f"f{i + 1}": fb[i].frequency_hz / fa[i].frequency_hz - 1.0 for i in range(2)})
    change.update({f"m{i + 1}": fb[i].mass / fa[i].mass - 1.0 for i in range(2)})
    change.update({f"zeta{i + 1}": fb[i].damping_ratio / fa[i].damping_ratio - 1.0
                   for i in range(2)})
    change["creep_damping"] = later.point.creep_damping / first.point.creep_damping - 1.0
    return {"later_settle_s": t_later, "relative_change": change,
            "later": {**b, "f": [m.frequency_hz for m in fb], "m": [m.mass for m in fb],
                      "zeta": [m.damping_ratio for m in fb],
                      "creep_damping": later.point.creep_damping}}


def _write_receptance(path: Path, red, reduced) -> None:
    """f [Hz], detailed H, its fit and the reduced chain's H [m/N] (real, imaginary parts)."""
    import numpy as np

    from trambogie.minimal.linear import linearise
    from trambogie.reduction import SecondOrderSystem
    ls = linearise(reduced)
    rim = np.array([0.0, 1.0])
    H_red = SecondOrderSystem(ls.M, ls.D0, ls.C, rim, rim).receptance(red.omega)
    data = np.column_stack([red.omega / (2 * np.pi), red.H.real, red.H.imag, red.H_fit.real,
                            red.H_fit.imag, H_red.real, H_red.imag])
    np.savetxt(path, data, delimiter=",", fmt="%.10g",
               header="f_hz,H_re_m_per_N,H_im_m_per_N,fit_re,fit_im,reduced_re,reduced_im",
               comments="")


def run(args) -> int:
    from trambogie.scenario import load_scenario
    scenario = load_scenario(args.scenario, scenario_overrides(args))
    out = Path(args.out) if args.out else Path("results") / scenario.name / "reduction"
    _check_args(args, out)
    result = compute(scenario, args.settle, tuple(args.band), out, args.settle_check)
    if args.json:
        print_json(result)
        return 0
    _print_table(result)
    return 0


def _print_table(r: dict) -> None:
    f, m, z = r["mode_frequencies_hz"], r["modal_masses_kg"], r["damping_ratios"]
    d = r["modal_dampings_Ns_per_m"]
    print(f"{'':10s} {'detailed':>12s} {'exact':>12s} {'reduced':>12s} {'Table 1':>12s}")
    for i in range(2):
        for label, table, fmt in ((f"f{i + 1} [Hz]", f, ".3f"), (f"m{i + 1} [kg]", m, ".1f"),
                                  (f"zeta{i + 1} [-]", z, ".4f"), (f"d{i + 1} [Ns/m]", d, ".0f")):
            cells = [format(table[k][i], fmt) for k in ("detailed", "exact_decomposition",
                                                       "reduced", "table1")]
            print(f"{label:10s} " + " ".join(f"{c:>12s}" for c in cells))
    print(f"\n{'':10s} {'reduced':>12s} {'closed form':>12s} {'Table 1':>12s}")
    for k in STRUCTURAL:
        print(f"{k:10s} {r[k]:12.5g} {r['closed_form'][k]:12.5g} {r['table1'][k]:12.5g}")
    op = r["operating_point"]
    print(f"\ninner leading contact: creep coefficient {r['creep_damping']:.0f} N s/m "
          f"(Table 1 k2 k3 / V0 = {r['creep_damping_table1']:.0f} N s/m; Polach pure lateral at "
          f"this point {r['creep_damping_polach_2d']:.0f} N s/m), V0 {op['V0']:.3f} m/s, "
          f"F_N {op['FN']:.0f} N, gamma {op['gamma']:.4f} rad, creepage eta {op['creepage'][1]:.4f}")
    g = r["growth_rates_with_creep_per_s"]
    print("with creep: growth rates detailed " + ", ".join(f"{x:+.2f}" for x in g["detailed"])
          + " 1/s, reduced minimal model " + ", ".join(f"{x:+.2f}" for x in g["reduced"])
          + " 1/s")
    fit = r["identification"]["fit"]
    print(f"fit: {fit['n_pairs']} pole pairs, relative RMS error {fit['error_rms']:.2g}; "
          f"hub/rim ratio {r['hub_rim_ratio'][0]:+.3f}, {r['hub_rim_ratio'][1]:+.3f}; "
          f"exact match {r['exact_match']}")
    if "settle_check" in r:
        ch = r["settle_check"]["relative_change"]
        worst = max(ch, key=lambda k: abs(ch[k]))
        print(f"settle check at {r['settle_check']['later_settle_s']:g} s: largest relative change "
              f"{worst} {ch[worst]:+.2%}")
    print(f"written: {r['parameter_file']}")
