"""``trambogie calibrate [SCENARIO] [--starts N] [--workers N] [--max-evaluations N]
[--out FILE] [--json]``.

Calibrates the scenario's detailed bogie (default: the generic bogie,
``curve_entry_r25_4ms_generic``) so that its reduction reproduces the two lateral modes
behind Table 1 (issue 10 §2; :mod:`trambogie.bogie.calibrate`, :mod:`trambogie.calibration`):
a multi-start over ``--starts`` Sobol points within the free parameters' bounds, then bounded
least squares in log space from the best one.  Prints the calibrated parameters against the
priors, the achieved targets, the Jacobian's rank and the parameter combinations the targets
do not fix, and the modes 20-200 Hz of the result in the curve with the creep forces; writes
the model file ``FILE`` (default ``results/calibration/tram_bogie_table1.toml``) and
``FILE`` with ``.json``.  Check the result afterwards with the real reduction:
``trambogie reduce SCENARIO --set model=FILE``.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from trambogie.commands.common import add_json_option, print_json
from trambogie.errors import UserError

DEFAULT_OUT = Path("results") / "calibration" / "tram_bogie_table1.toml"


def register(sub) -> None:
    p = sub.add_parser(
        "calibrate",
        help="calibrate the detailed bogie to Table 1's two modes (issue 10)",
        description="Fit the bogie's axlebridge, wheel and suspension parameters (within "
                    "documented bounds) so that its reduction at the inner leading rim "
                    "contact reproduces Table 1's two structural modes; growth rates are not "
                    "fitted (trambogie/bogie/calibrate.py).",
    )
    p.add_argument("scenario", nargs="?", default="curve_entry_r25_4ms_generic",
                   help="scenario whose bogie is the prior (default: %(default)s)")
    p.add_argument("--starts", type=int, default=32, metavar="N",
                   help="Sobol start points scored before the local fit (default 32; 0: priors)")
    p.add_argument("--workers", type=int, default=2, metavar="N",
                   help="parallel processes for the start points and finite differences")
    p.add_argument("--max-evaluations", type=int, default=400, metavar="N",
                   help="model evaluations of the local fit (default 400)")
    p.add_argument("--out", metavar="FILE", default=None,
                   help=f"model file to write (default {DEFAULT_OUT})")
    add_json_option(p)
    p.set_defaults(func=run)


def _check(args) -> None:
    if args.starts < 0:
        raise UserError(f"--starts {args.starts}: must be >= 0")
    if args.workers < 1:
        raise UserError(f"--workers {args.workers}: must be >= 1")
    if args.max_evaluations < 20:
        raise UserError(f"--max-evaluations {args.max_evaluations}: at least 20 (one Jacobian "
                        "costs 17)")


def compute(args, progress=None) -> dict:
    """Run the calibration of ``args`` and write its files; the result as a dict."""
    from trambogie.bogie import calibrate as cal
    from trambogie.calibration import parameters_table
    from trambogie.scenario import load_scenario
    base = load_scenario(args.scenario).model
    initial = None
    if args.starts:
        initial, score, _ = cal.best_start(args.scenario, args.starts, args.workers)
        if progress:
            progress(f"best of {args.starts + 1} start points: objective {score:.4g}")
    res = cal.calibrate_bogie(args.scenario, workers=args.workers,
                              max_evaluations=args.max_evaluations, initial=initial,
                              on_evaluation=_reporter(progress))
    ev = cal.evaluate(args.scenario, cal.overrides(res.parameters, base), with_modes=True)
    sens = cal.sensitivities(args.scenario, res.parameters, workers=args.workers)
    out = Path(args.out) if args.out else DEFAULT_OUT
    out.parent.mkdir(parents=True, exist_ok=True)
    command = "trambogie calibrate " + " ".join(sys.argv[2:]) if len(sys.argv) > 2 else ""
    out.write_text(cal.render_model(res, base, ev, command=command, sens=sens),
                   encoding="utf-8")
    svals, rank, unidentified = sens.identifiability()
    result = {"scenario": args.scenario, "model_file": str(out), **res.as_dict(),
              "singular_values": [float(x) for x in svals], "rank": rank,
              "unidentified": unidentified, "not_smooth": sens.jumps,
              "sensitivities": {t: dict(zip(sens.names, map(float, row), strict=True))
                                for t, row in zip(sens.targets, sens.S, strict=True)},
              "targets": cal.table1_targets(),
              "parameter_table": parameters_table(res, [k.free() for k in cal.KNOBS]),
              "evaluation": ev.as_dict(),
              "other_modes_unstable": [m.as_dict() for m in ev.unstable()]}
    out.with_suffix(".json").write_text(json.dumps(result, indent=1, default=float),
                                        encoding="utf-8")
    return result


def _reporter(progress):
    if progress is None:
        return None
    t0 = time.monotonic()

    def report(count, values, outputs) -> None:
        if count % 17 == 0:
            progress(f"{count} evaluations, {time.monotonic() - t0:.0f} s")
    return report


def run(args) -> int:
    _check(args)
    result = compute(args, None if args.json else lambda s: print(s, file=sys.stderr, flush=True))
    if args.json:
        print_json(result)
        return 0
    _print(result)
    return 0


def _print(r: dict) -> None:
    print(f"calibrated bogie -> {r['model_file']}  ({r['evaluations']} evaluations; "
          f"{r['message']})")
    print(f"{'parameter':<26}{'prior':>11}{'calibrated':>12}{'ratio':>7}   bounds")
    for row in r["parameter_table"]:
        print(f"{row['name']:<26}{row['prior']:>11.4g}{row['calibrated']:>12.4g}"
              f"{row['ratio']:>7.2f}   [{row['lower']:.3g}, {row['upper']:.3g}] {row['unit']}"
              f" {row['at_bound']}")
    print(f"{'target':<10}{'Table 1':>11}{'achieved':>11}{'error':>9}")
    for k, v in r["targets"].items():
        a = r["achieved"][k]
        print(f"{k:<10}{v:>11.5g}{a:>11.5g}{a / v - 1:>+9.2%}")
    print(f"Jacobian rank {r['rank']} of {len(r['parameter_table'])}; not fixed by the "
          "targets (held by the prior):")
    for d in r["unidentified"]:
        print("  " + ", ".join(f"{n} {c:+.2f}" for n, c in list(d.items())[:4]))
    print("modes 20-200 Hz in the curve with creep forces (f Hz, growth 1/s, main energy):")
    for m in r["evaluation"]["modes_with_creep"]:
        flag = "  UNSTABLE" if m["growth_rate_per_s"] > 0 else ""
        print(f"  {m['frequency_hz']:8.2f} {m['growth_rate_per_s']:+9.3f}  {m['label']}{flag}")
