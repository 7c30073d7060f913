"""``trambogie compare SCENARIO... [--set K=V]... [--out DIR] [--jobs N] [--resume]
[--settle S] [--band LO HI] [--perturbation DVR] [--json]``.

The detailed bogie against the minimal model reduced from it, per scenario (issue 10 §4;
:mod:`trambogie.scenario.compare`): each scenario is reduced to the minimal model's
parameters, the minimal model's linear analysis, (19), (23)/(21)-(22) and a simulation run on
them, and the detailed curve entry is run.  Writes ``DIR/report.md`` (the verdict table, the
reduced parameters, the damping budget of mode 1 per element, the measured reasons of the
disagreements), ``DIR/overlay.png``, ``comparison.png``, ``budget.png`` and
``DIR/compare.json`` (what ``--json`` prints), rewritten as each variant finishes; each
variant's stages in ``DIR/<variant>/`` (:mod:`trambogie.scenario.compare_runner`).
Default DIR: ``results/compare``.
"""

from __future__ import annotations

import math
import shlex
import sys
from pathlib import Path
from typing import Any

from trambogie.commands.common import add_json_option, print_json

EXIT_FAILED, EXIT_INTERRUPTED = 1, 130
REPORT = "report.md"


def register(sub) -> None:
    p = sub.add_parser(
        "compare",
        help="detailed bogie against its reduced minimal model, per scenario (report + PNGs)",
        description="For each scenario: reduce the detailed bogie to the minimal model's "
                    "parameters (as `trambogie reduce`), run the minimal model's linear "
                    "analysis, growth rate (19), limit cycle (23)/(21)-(22) and a simulation "
                    "on them, run the detailed curve entry (as `trambogie run`), and report "
                    "both models' verdicts, frequencies, growth rates and amplitudes with the "
                    "damping budget of mode 1 and, where the verdicts disagree, the measured "
                    "reason (trambogie/scenario/compare.py).",
    )
    p.add_argument("scenarios", nargs="+", metavar="SCENARIO",
                   help="scenario file or shipped name (`trambogie list scenarios`), optionally "
                        "labelled LABEL=SCENARIO (default label: the scenario's name)")
    p.add_argument("--set", metavar="NAME=VALUE", action="append", default=[], dest="overrides",
                   help="override a scenario, contact or model parameter of every scenario, "
                        "e.g. --set t_end=4 (repeatable)")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="output directory (default: results/compare)")
    p.add_argument("--jobs", type=int, default=2, metavar="N",
                   help="stages run at once, each in its own process (default 2)")
    p.add_argument("--resume", action="store_true",
                   help="reuse the finished stages in DIR computed from the same inputs")
    p.add_argument("--settle", type=float, default=0.5, metavar="S",
                   help="simulated time in the curve before the reduction [s] (default 0.5)")
    p.add_argument("--band", type=float, nargs=2, default=(30.0, 150.0), metavar=("LO", "HI"),
                   help="frequency band of the reduction's receptance fit [Hz] (default 30 150)")
    p.add_argument("--perturbation", type=float, default=0.01, metavar="DVR",
                   help="rim velocity step of the minimal simulation at the curve entry [m/s] "
                        "(default 0.01)")
    add_json_option(p)
    p.set_defaults(func=run)


def command_line(args) -> str:
    """The command that reproduces this comparison (for the report)."""
    words = ["trambogie", "compare", *args.scenarios]
    for o in args.overrides:
        words += ["--set", o]
    if args.out:
        words += ["--out", args.out]
    words += ["--settle", f"{args.settle:g}", "--band", *(f"{b:g}" for b in args.band),
              "--perturbation", f"{args.perturbation:g}"]
    return shlex.join(words)


def table1_reference() -> dict[str, float]:
    """Table 1's values for the report's parameter table (κ = k₂k₃/V₀, V₀ = Ω(r_C − l))."""
    from trambogie.minimal.params import load_minimal
    from trambogie.params import as_dict
    p = load_minimal()
    return {**as_dict(p), "creep_damping": p.k2 * p.k3 / (p.Omega * (p.rC - p.l))}


def write_report(result: dict[str, Any], out: Path, command: str) -> Path:
    """``report.md`` and the PNGs of ``result`` in ``out``."""
    from trambogie.scenario.compare_report import render_report
    from trambogie.viz.compare_figures import write_compare_figures
    figures = [p.name for p in write_compare_figures(result, out)]
    path = out / REPORT
    tmp = path.with_name(path.name + ".part")
    tmp.write_text(render_report(result, command, table1_reference(), figures), encoding="utf-8")
    tmp.replace(path)
    return path


def _print_summary(result: dict[str, Any], report: Path) -> None:
    def num(x, spec):
        return "–" if x is None or not math.isfinite(x) else format(x, spec)

    print(f"{'variant':28s} {'minimal':>10s} {'detailed':>13s} {'f min/det [Hz]':>16s} "
          f"{'σ (19)/run [1/s]':>17s} {'A (23)/run [m/s]':>17s}")
    for r in result["variants"]:
        if r["status"] != "complete":
            print(f"{r['name']:28s} {r['status']}: {r.get('message') or ''}")
            continue
        print(f"{r['name']:28s} {r['verdicts']['minimal']:>10s} {r['verdicts']['detailed']:>13s} "
              f"{num(r['minimal_frequency_hz'], '.2f'):>7s}/{num(r['detailed_frequency_hz'], '.2f'):<8s} "
              f"{num(r['predicted_growth_rate'], '+.2f'):>8s}/{num(r['detailed_growth_rate'], '+.2f'):<8s} "
              f"{num(r['predicted_amplitude'], '.3g'):>8s}/{num(r['detailed_amplitude'], '.3g'):<8s}")
    for r in result["variants"]:
        if r.get("disagreement"):
            print(f"\n{r['name']}: {r['disagreement']['text']}")
        for w in r.get("warnings") or []:
            print(f"\n{r['name']}: warning: {w}")
    print(f"\nreport: {report}")


def run(args) -> int:
    from trambogie.scenario.compare import CompareOptions, check_out_dir, load_variants
    from trambogie.scenario.compare_runner import Comparison, ProgressLog

    variants = load_variants(args.scenarios, args.overrides)
    options = CompareOptions(args.settle, tuple(args.band), args.perturbation)
    options.check()
    out = Path(args.out) if args.out else Path("results") / "compare"
    check_out_dir(out)
    command = command_line(args)
    log = ProgressLog(total=2 * len(variants))

    def update(result: dict[str, Any]) -> None:
        write_report(result, out, command)

    try:
        result = Comparison(variants, out, options, args.jobs, args.resume, log, update).run()
    finally:
        log.close()
    report = write_report(result, out, command)
    if args.json:
        print_json(result)
    else:
        _print_summary(result, report)
    if result["status"] == "complete":
        return 0
    print(f"trambogie: compare {result['status']}: finished variants are in {out} "
          "(re-run with --resume to continue)", file=sys.stderr)
    return EXIT_INTERRUPTED if result["status"] == "interrupted" else EXIT_FAILED
