"""``trambogie sweep SWEEP.toml [--scheduler ADDR] [--workers N] [--out DIR] [--json]``.

Computes the points of a sweep file (:mod:`trambogie.sweep`) on Dask distributed - a
LocalCluster of ``--workers`` process workers (one thread each) by default, or the workers
of an existing scheduler (``--scheduler tcp://HOST:8786``) - into a resumable Parquet table
``OUT/results.parquet`` (default OUT: ``results/sweeps/<sweep name>``), then writes its
figures into ``OUT/figures`` (:mod:`trambogie.viz.sweep_figures`).  Re-running the same
command computes only the points not stored yet.  Exit status: 0 done (failed points are
recorded in the table and counted in the summary), 130 interrupted (what finished is
stored), 2 bad input.
"""

from __future__ import annotations

import sys
from pathlib import Path

from trambogie.commands.common import add_json_option, print_json

EXIT_INTERRUPTED = 130


def register(sub) -> None:
    p = sub.add_parser(
        "sweep",
        help="compute an operating map (sweep file) on Dask distributed into a Parquet table",
        description="Compute the points of a sweep file (a path, or a shipped name: "
                    "`trambogie list sweeps`; base scenario or model, parameter axes, point "
                    "function) on a local Dask cluster or an existing "
                    "scheduler, store them in OUT/results.parquet (resumable: stored points "
                    "are skipped) and draw the map's figures into OUT/figures.",
    )
    p.add_argument("sweep", metavar="SWEEP.toml", help="sweep file, or the name of a shipped one")
    p.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="address of a running Dask scheduler (e.g. tcp://10.0.0.5:8786) or "
                        "its scheduler file (dask scheduler --scheduler-file FILE); default: "
                        "a LocalCluster on this machine")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="local worker processes, one thread each (default: the CPU count)")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="results directory (default: results/sweeps/<sweep name>)")
    p.add_argument("--set", metavar="NAME=VALUE", action="append", default=[], dest="overrides",
                   help="a parameter value for every point; on an axis: pin the axis to it "
                        "(repeatable)")
    p.add_argument("--num", metavar="AXIS=N", action="append", default=[],
                   help="resample a start/stop axis with N points, e.g. --num radius=4 "
                        "(repeatable)")
    p.add_argument("--batch-size", type=int, default=None, metavar="N",
                   help="points per task (default: the sweep file's or the point function's)")
    p.add_argument("--retry-failed", action="store_true",
                   help="recompute points stored as failed (lost points are always retried)")
    p.add_argument("--list", action="store_true",
                   help="print the points (resolved parameters) and whether they are stored, "
                        "then exit")
    p.add_argument("--no-figures", action="store_true", help="do not draw the figures")
    p.add_argument("--figures-only", action="store_true",
                   help="only redraw the figures from the stored results")
    add_json_option(p)
    p.set_defaults(func=run)


def _load(args):
    from trambogie.errors import UserError
    from trambogie.sweep import load_sweep, prepare
    if args.batch_size is not None and args.batch_size < 1:
        raise UserError(f"sweep: --batch-size {args.batch_size}: must be at least 1")
    spec = load_sweep(args.sweep).with_overrides(args.overrides, args.num)
    return prepare(spec)


def _figures(out_dir: Path) -> list[str]:
    from trambogie.viz.sweep_figures import write_sweep_figures
    return [str(p) for p in write_sweep_figures(out_dir, out_dir / "figures")]


def run(args) -> int:
    from trambogie.sweep import run_sweep
    from trambogie.sweep.store import stored_status
    prepared = _load(args)
    out = Path(args.out) if args.out else Path("results") / "sweeps" / prepared.spec.name
    if args.list:
        return _list(prepared, stored_status(out), args.json)
    if args.figures_only:
        figures = _figures(out)
        if args.json:
            print_json({"out_dir": str(out), "figures": figures})
        else:
            print("\n".join(figures))
        return 0
    outcome = run_sweep(prepared, out, scheduler=args.scheduler, workers=args.workers,
                        retry_failed=args.retry_failed, batch_size=args.batch_size)
    figures = [] if args.no_figures or outcome.status != "completed" else _figures(out)
    result = {**outcome.as_dict(), "figures": figures}
    if args.json:
        print_json(result)
    else:
        _print_summary(result)
    if outcome.status != "completed":
        print(f"trambogie: sweep {outcome.status}: {outcome.message}", file=sys.stderr)
        return EXIT_INTERRUPTED
    return 0


def _list(prepared, status: dict[str, str], as_json: bool) -> int:
    rows = [{"grid_index": i, **params, "stored": status.get(key)}
            for i, (key, params) in enumerate(zip(prepared.keys, prepared.params, strict=True))]
    if as_json:
        print_json({"sweep": prepared.spec.name, "compute": prepared.kind.name,
                    "points": rows})
        return 0
    for row in rows:
        print("  ".join(f"{k}={v:.6g}" if isinstance(v, float) else f"{k}={v}"
                        for k, v in row.items()))
    return 0


def _print_summary(r: dict) -> None:
    per_point = r["cpu_time_per_point_s"]
    print(f"sweep {r['status']}: {r['points']} points, {r['stored_before']} already stored, "
          f"{r['computed']} computed ({r['failed']} failed, {r['lost']} lost) on "
          f"{r['workers']} workers in {r['wall_time_s']:.1f} s"
          + (f"; {per_point:.3g} s CPU per point" if per_point is not None else ""))
    for failure in r["failures"][:5]:
        print(f"  point {failure['grid_index']}: {failure['status']}: {failure['message']}")
    print(f"results: {r['results']}")
    for path in r["figures"]:
        print(f"figure: {path}")
