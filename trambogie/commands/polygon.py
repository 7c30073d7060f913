"""``trambogie polygon RESULTS_DIR [--passes N] [--seed S] [--wheel W] [--figure FILE] [--json]``:
the polygon a detailed run imprints on a rim, from its saved results.

Reads ``timeseries.npz`` and ``summary.json`` of ``trambogie run`` (docs/results-format.md),
accumulates the wear of one rim (default: the inner leading one) over its circumference from
the rim's rotation angle, over N passes of the run's record from the curve entry, each with a
random wheel angle at the entry (seeded), with the scenario's wear law (``[assessment]``:
USFD Tγ/A or Archard; :mod:`trambogie.wear`), and prints the order spectrum's dominant
order against eq. (24) of the paper for the run's frequency and the rim's rolling speed and
radius (:func:`trambogie.scenario.metrics.polygon_metrics`).  ``--figure`` draws the worn
rim (polar) and its order spectrum (:func:`trambogie.viz.assessment_figures.draw_rim_wear`).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from trambogie.bogie import names
from trambogie.errors import UserError

def register(sub) -> None:
    p = sub.add_parser(
        "polygon",
        help="rim wear around the circumference and its polygon order, from saved results",
        description="Accumulate the wear of a rim over N passes with random wheel angle at "
                    "the curve entry from a `trambogie run` results directory; its order "
                    "spectrum and the dominant order against eq. (24).",
    )
    p.add_argument("results", metavar="RESULTS_DIR", help="results directory of trambogie run")
    p.add_argument("--passes", type=int, default=None, metavar="N",
                   help="passes of the curve (default: the scenario's polygon_passes)")
    p.add_argument("--seed", type=int, default=None, metavar="S",
                   help="seed of the random entry phases (default: the scenario's polygon_seed)")
    p.add_argument("--wheel", default=None, metavar="W",
                   help="wheel, e.g. bogie1.axle1.left (default: the inner leading wheel)")
    p.add_argument("--from", dest="t_from", type=float, default=None, metavar="T",
                   help="start of the accumulated record [s] (default: the curve entry)")
    p.add_argument("--figure", default=None, metavar="FILE",
                   help="write the polar wear plot and the order spectrum as PNG")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _load(results: Path) -> tuple[dict, dict]:
    summary_path, series_path = results / "summary.json", results / "timeseries.npz"
    for path in (summary_path, series_path):
        if not path.is_file():
            raise UserError(f"polygon: {path}: no such file (not a results directory of "
                            "`trambogie run`?)")
    try:
        summary = json.loads(summary_path.read_text())
    except json.JSONDecodeError as exc:
        raise UserError(f"polygon: {summary_path}: not valid JSON ({exc})") from None
    import numpy as np

    with np.load(series_path, allow_pickle=False) as npz:
        data = names.upgrade_legacy({k: npz[k] for k in npz.files})
    return summary, data


def _settings(summary: dict, results: Path):
    from trambogie.scenario.metrics import assessment_settings_of

    settings = assessment_settings_of(summary)
    if settings is None:
        raise UserError(f"polygon: {results / 'summary.json'}: no [assessment] table or mu0 in "
                        "its scenario (a run made before the assessment existed: run it again)")
    return settings


def run(args) -> int:
    results = Path(args.results)
    for name in ("passes", "seed"):
        value = getattr(args, name)
        if value is not None and value < (1 if name == "passes" else 0):
            raise UserError(f"polygon: --{name} {value}: must be >= {1 if name == 'passes' else 0}")
    summary, data = _load(results)
    settings = _settings(summary, results)
    inner = summary.get("inner_side", "left")
    wheel = args.wheel or names.roles_of(data, inner)["inner_leading_wheel"]
    wheels = [str(w) for w in data.get("wheel_names", [])]
    if wheel not in wheels:
        raise UserError(f"polygon: --wheel {wheel!r}: not a wheel of this run ({', '.join(wheels)})")
    if f"wheel.{wheel}.spin_angle" not in data:
        raise UserError(f"polygon: {results / 'timeseries.npz'} holds no wheel.{wheel}.spin_angle "
                        "(a run made before the rim angle was saved: run it again)")
    t_from = summary.get("curve_entry_time_s", 0.0) if args.t_from is None else args.t_from
    from trambogie.scenario.metrics import polygon_metrics

    poly, rim = polygon_metrics(data, wheel, float(t_from), summary.get("vibration_frequency_hz"),
                                settings, args.passes, args.seed)
    if args.figure:
        from trambogie.viz.assessment_figures import draw_rim_wear, save

        save(lambda fig: draw_rim_wear(fig, rim, poly["band_width_m"],
                                       poly["predicted_order_eq24"]), args.figure)
        poly["figure"] = str(args.figure)
    if args.json:
        from trambogie.jsonable import to_jsonable

        print(json.dumps(to_jsonable(poly)))
        return 0
    _print(poly)
    return 0


def _print(p: dict) -> None:
    pred = p["predicted_order_eq24"]
    print(f"rim {p['wheel']}: {p['passes']} passes (seed {p['seed']}), {p['wear_law']} wear law, "
          f"record from t = {p['t_from_s']:g} s")
    print(f"  rolling radius {p['rolling_radius_m'] * 1e3:.1f} mm, speed {p['rolling_speed_m_s']:.3f} "
          f"m/s, frequency {p['frequency_hz'] or math.nan:.2f} Hz")
    print(f"  worn volume per pass {p['worn_volume_per_pass_m3'] * 1e9:.4g} mm^3, mean depth per "
          f"pass {p['mean_depth_per_pass_m'] * 1e9:.4g} nm")
    print(f"  dominant order {p['dominant_order']} ({p['dominant_amplitude_m'] * 1e9:.4g} nm per "
          f"pass); eq. (24): {'-' if pred is None else f'{pred:.2f}'}")
    amp = p["amplitude_m"]
    print("  strongest orders: " + ", ".join(f"{o} ({amp[o] * 1e9:.3g} nm)"
                                            for o in p["strongest_orders"]))
    if p["eq24_nearest_order"] is not None:
        print(f"  order {p['eq24_nearest_order']} (nearest to eq. (24)): rank "
              f"{p['eq24_nearest_order_rank']}, {p['eq24_nearest_order_amplitude_m'] * 1e9:.3g} nm")
    if "figure" in p:
        print(f"  figure: {p['figure']}")
