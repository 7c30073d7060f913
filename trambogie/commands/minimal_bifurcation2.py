"""``trambogie minimal bifurcation2``: two-parameter continuation of Hopf points, Bautin
points and the fold-of-cycles curve.

    trambogie minimal bifurcation2 [--parameters cA_scale A] [--range 0.1 5 0.05 0.95]
        [--start VALUE] [--law polach|bilinear] [--smoothing NU] [--no-lpc]
        [--model FILE] [--set NAME=VALUE]... [--out DIR] [--json]
    trambogie minimal bifurcation2 --curving RESULTS [--range RC0 RC1 V0 V1] ...

``--curving RESULTS`` (a sweep results directory or its ``results.parquet`` of
``trambogie sweep curving_map`` or ``self_excitation_map``) continues the Hopf curve in
(rC, v_outer) — curve radius and speed at the outer wheel, Table 1's convention — with the
angle of attack γ and the inner normal force F_N of the detailed bogie's steady curving
interpolated from the table at every point (:mod:`trambogie.sweep.curving_table`: how, and
where it extrapolates); the default box is the table's range.

Registered into the ``minimal`` group by :func:`trambogie.commands.minimal_bifurcation.register`.
Method and conventions: :mod:`trambogie.minimal.bifurcation2`,
:mod:`trambogie.continuation.codim2`, :mod:`trambogie.continuation.lpc`.  ``--out DIR``
writes ``summary.json`` (what ``--json`` prints) and each curve as NPZ + JSON
(``hopf_<k>.*``, ``lpc_<k>.*``, see :class:`trambogie.continuation.branch.Curve`).
Text output: y_R amplitudes in mm; the JSON keeps SI units.

:func:`write_figures` is what ``trambogie figures bifurcation2 --out DIR`` runs: it computes
the (c_A*, A) and (c_A*, μ0) diagrams and a Routh–Hurwitz map of each plane here and hands
them to :mod:`trambogie.viz.bifurcation_figures`, which only draws.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from trambogie.errors import UserError

# Default ranges of the parameters the README documents; others need --range.
DEFAULT_RANGES = {"cA_scale": (0.1, 5.0), "A": (0.05, 0.95), "mu0": (0.1, 0.8)}
FIGURE_PLANES = (("cA_scale", "A"), ("cA_scale", "mu0"))
CURVING_PLANE = ("rC", "v_outer")
MAP_POINTS = 40          # grid points per axis of the figures' Routh–Hurwitz shading


def register(minimal_sub) -> None:
    """Add ``bifurcation2`` to the subparsers of the ``minimal`` command group."""
    from trambogie.commands.minimal_bifurcation import add_law_options, add_output_options

    p = minimal_sub.add_parser(
        "bifurcation2",
        help="two-parameter continuation: Hopf curves, Bautin points, fold-of-cycles curve",
        description="Continue the Hopf points of the steady state in two parameters, locate "
                    "generalised-Hopf (Bautin) points (l1 = 0, with l2), Bogdanov-Takens and "
                    "zero-Hopf points, and continue the curve of folds of cycles that starts "
                    "at each Bautin point (collocation).",
    )
    p.add_argument("--parameters", nargs=2, default=("cA_scale", "A"), metavar=("P1", "P2"),
                   help="the two parameters: cA_scale or model parameter names "
                        "(default cA_scale A)")
    p.add_argument("--range", type=float, nargs=4, default=None,
                   metavar=("P1MIN", "P1MAX", "P2MIN", "P2MAX"),
                   help="parameter box (default for cA_scale 0.1 5, A 0.05 0.95, "
                        "mu0 0.1 0.8)")
    p.add_argument("--start", type=float, default=None, metavar="VALUE",
                   help="value of P2 at which the Hopf points are found along P1 "
                        "(default: the model's own value)")
    add_law_options(p)
    p.add_argument("--curving", metavar="RESULTS", default=None,
                   help="continue in (rC, v_outer) with gamma and FN interpolated from a "
                        "steady-curving sweep's results (directory or results.parquet of "
                        "`trambogie sweep curving_map`); default box: the table's range")
    p.add_argument("--no-lpc", action="store_true",
                   help="do not continue the folds of cycles from the Bautin points")
    add_output_options(p, "the curves")
    p.set_defaults(func=run)


def _box(parameters, values) -> tuple[tuple[float, float], tuple[float, float]]:
    if values is None:
        missing = [n for n in parameters if n not in DEFAULT_RANGES]
        if missing:
            raise UserError(f"--range: no default range for {', '.join(missing)}; give "
                            "P1MIN P1MAX P2MIN P2MAX")
        return DEFAULT_RANGES[parameters[0]], DEFAULT_RANGES[parameters[1]]
    if not all(math.isfinite(v) for v in values):
        raise UserError(f"--range {' '.join(map(str, values))}: must be finite")
    box = ((values[0], values[1]), (values[2], values[3]))
    for name, (lo, hi) in zip(parameters, box, strict=True):
        if not lo < hi:
            raise UserError(f"--range of {name}: need MIN < MAX, got {lo:g} {hi:g}")
    return box


def compute(args, parameters=None, box=None):
    """The diagram for the options in ``args`` (``parameters``/``box`` override them)."""
    from trambogie.minimal.bifurcation2 import Family2, two_parameter_diagram
    from trambogie.minimal.params import load_minimal

    parameters = tuple(parameters or args.parameters)
    if not (math.isfinite(args.smoothing) and args.smoothing > 0):
        raise UserError(f"--smoothing must be a positive creepage, got {args.smoothing}")
    if args.start is not None and not math.isfinite(args.start):
        raise UserError(f"--start {args.start}: must be finite")
    params = load_minimal(args.model, args.overrides)
    table, derived = None, None
    if getattr(args, "curving", None):
        parameters, table = CURVING_PLANE, _curving_table(args)
        derived = table.overrides(params.l)
        box = box or (_box(parameters, args.range) if args.range else table.outer_box(params.l))
    box = box or _box(parameters, args.range)
    family = Family2(params, args.law, parameters, args.smoothing, derived)
    diag = two_parameter_diagram(family, box, args.start, lpc=not args.no_lpc)
    diag.curving = table
    return diag


def _curving_table(args):
    from trambogie.sweep.curving_table import load_curving_table

    if tuple(args.parameters) not in (("cA_scale", "A"), CURVING_PLANE):
        raise UserError(f"--curving: continues in {' '.join(CURVING_PLANE)}, not "
                        f"--parameters {' '.join(args.parameters)}")
    return load_curving_table(args.curving)


def curving_summary(diag, result: dict) -> dict:
    """Add to the summary of an R × V diagram, for every curve point, the interpolated γ
    and F_N and whether the table is extrapolated there, and the table's description."""
    from trambogie.sweep.curving_table import track_centre

    table, l = diag.curving, diag.family.params.l
    for c in result["hopf_curves"] + result["lpc_curves"]:
        for p in c["points"]:
            radius, speed = track_centre(p["rC"], p["v_outer"], l)
            p["radius"], p["speed"] = float(radius), float(speed)
            p["gamma"] = float(table.gamma_at(radius, speed)[0])
            p["FN"] = float(table.normal_force_at(radius, speed)[0])
            p["inside_table"] = bool(table.inside(radius, speed)[0])
    result["track_width"] = l
    result["curving"] = {
        "source": table.source, "points": len(table.radius),
        "radius_range": [float(table.radius.min()), float(table.radius.max())],
        "speed_range": [float(table.speed.min()), float(table.speed.max())],
        "interpolation": "cubic RBF (r^3 kernel, linear tail, exact at the stored points) "
                         "of ln|gamma| and FN over (ln R, ln v) scaled to unit spread; "
                         "extrapolated outside the stored points' convex hull",
    }
    return result


def run(args) -> int:
    from trambogie.commands.minimal_bifurcation import check_out, emit
    from trambogie.minimal import bifurcation2 as bif2

    check_out(args)
    diag = compute(args)
    curves = ([(f"hopf_{k}", c) for k, c in enumerate(diag.hopf)]
              + [(f"lpc_{k}", c) for k, c in enumerate(diag.lpc)])
    result = bif2.summary(diag)
    if diag.curving is not None:
        result = curving_summary(diag, result)
        if args.out:
            result["figure"] = str(_rv_figure(args, diag, result))
    return emit(args, result, curves, _lines)


def _rv_figure(args, diag, result) -> Path:
    """``rv_hopf.png`` in ``--out``: the curves over the curving map's points."""
    import pyarrow.parquet as pq

    from trambogie.viz.sweep_figures import write_rv_hopf_figure

    table = diag.curving
    stored = pq.read_table(table.source)
    stability = None
    if "minimal_stability" in stored.column_names:
        # the map's point-wise classes, on the points the table kept (ok and converged)
        rows = stored.to_pydict()
        keep = {(r, v): s for r, v, s in zip(rows["radius"], rows["speed"],
                                             rows["minimal_stability"], strict=True)}
        stability = [keep.get((r, v), "stable") for r, v in zip(table.radius, table.speed,
                                                                 strict=True)]
    return write_rv_hopf_figure(result, table.radius, table.speed, stability,
                                Path(args.out) / "rv_hopf.png")


def _point(names, item) -> str:
    return f"{names[0]} = {item[names[0]]:.5g}, {names[1]} = {item[names[1]]:.5g}"


def _lines(r: dict) -> list[str]:
    names = r["parameters"]
    (a0, a1), (b0, b1) = r["range"]
    lines = [f"two-parameter continuation in ({names[0]}, {names[1]}) over {a0:g} … {a1:g} × "
             f"{b0:g} … {b1:g}, law {r['law']}, Hopf points found along {names[0]} at "
             f"{names[1]} = {r['start']:g}"]
    lines += r["messages"]
    if "curving" in r:
        cv = r["curving"]
        lines.append(f"gamma(R, v), FN(R, v) from {cv['source']} ({cv['points']} points, R "
                     f"{cv['radius_range'][0]:g} … {cv['radius_range'][1]:g} m, v "
                     f"{cv['speed_range'][0]:.3g} … {cv['speed_range'][1]:.3g} m/s): "
                     f"{cv['interpolation']}")
    for k, c in enumerate(r["hopf_curves"]):
        pts = c["points"]
        h3 = max(abs(p["hurwitz_h3_relative"]) for p in pts)
        if "curving" in r:
            out = sum(not p["inside_table"] for p in pts)
            lines.append(f"Hopf curve {k} over track-centre radius and speed:")
            lines += [f"  R = {p['radius']:8.2f} m  v = {p['speed']:6.3f} m/s "
                      f"({3.6 * p['speed']:5.1f} km/h)  gamma = {1e3 * p['gamma']:7.2f} mrad  "
                      f"FN = {p['FN']:7.0f} N  {p['frequency_hz']:6.2f} Hz"
                      + ("" if p["inside_table"] else "  (extrapolated)")
                      for p in pts[::max(1, len(pts) // 12)]]
            lines.append(f"  {out} of {len(pts)} points outside the table (extrapolated)")
        lines.append(f"Hopf curve {k}: {len(pts)} points from ({pts[0][names[0]]:.4g}, "
                     f"{pts[0][names[1]]:.4g}) to ({pts[-1][names[0]]:.4g}, "
                     f"{pts[-1][names[1]]:.4g}), ends: {', '.join(c['stop_reasons'])}; "
                     f"Routh-Hurwitz |H3|/(a1 a2 a3) <= {h3:.1e} on it")
    for b in r["bautin"]:
        lines.append(f"  Bautin (generalised Hopf) point at {_point(names, b)}: "
                     f"{b['frequency_hz']:.4g} Hz, l2 = {b['l2_scaled']:.3e} (scaled states): "
                     f"fold of cycles on the side of the {b['fold_of_cycles_side']}")
    for kind, label in (("bogdanov_takens", "Bogdanov-Takens"), ("zero_hopf", "zero-Hopf")):
        for b in r[kind]:
            lines.append(f"  {label} point at {_point(names, b)}")
        if not r[kind]:
            lines.append(f"  no {label} point on the curves")
    for k, c in enumerate(r["lpc_curves"]):
        pts = c["points"]
        amp = [1e3 * p["amplitude_yR"] for p in pts]
        lines.append(f"fold-of-cycles curve {k} (from the Bautin point at "
                     f"{c['from_bautin'][0]:.4g}, {c['from_bautin'][1]:.4g}): {len(pts)} "
                     f"points from ({pts[0][names[0]]:.4g}, {pts[0][names[1]]:.4g}) to "
                     f"({pts[-1][names[0]]:.4g}, {pts[-1][names[1]]:.4g}), ends: "
                     f"{', '.join(c['stop_reasons'])}; amplitude of yR {min(amp):.3g} … "
                     f"{max(amp):.3g} mm")
    lines.append(f"wall time {r['wall_time_s']:.1f} s, CPU time {r['cpu_time_s']:.1f} s")
    return lines


def write_figures(args, out_dir: Path) -> list[Path]:
    """``trambogie figures bifurcation2``: the diagrams of FIGURE_PLANES for the model of
    ``args`` (``--model``, ``--set``), each with a Routh–Hurwitz map of its box, drawn."""
    from argparse import Namespace

    from trambogie.minimal.bifurcation import DEFAULT_SMOOTHING
    from trambogie.viz.bifurcation_figures import write_codim2_figures

    opts = Namespace(model=getattr(args, "model", None),
                     overrides=getattr(args, "overrides", []) or [], law="polach",
                     smoothing=DEFAULT_SMOOTHING, start=None, no_lpc=False, range=None,
                     parameters=None)
    from trambogie.minimal.bifurcation2 import fold_offsets

    diagrams, maps, offsets = [], [], []
    for plane in FIGURE_PLANES:
        diag = compute(opts, plane, (DEFAULT_RANGES[plane[0]], DEFAULT_RANGES[plane[1]]))
        diagrams.append(diag)
        maps.append(hurwitz_map(diag))
        offsets.append(fold_offsets(diag))
    return write_codim2_figures(diagrams, maps, offsets, Path(out_dir))


def hurwitz_map(diag, n: int = MAP_POINTS) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(v1 grid, v2 grid, unstable) of the steady state over the diagram's box by the
    Routh–Hurwitz criterion of the linearisation (7)."""
    from trambogie.minimal.linear import STABLE

    (a0, a1), (b0, b1) = diag.box
    v1, v2 = np.linspace(a0, a1, n), np.linspace(b0, b1, n)
    unstable = np.array([[diag.family.stability_class((x, y)) != STABLE for x in v1]
                         for y in v2])
    return v1, v2, unstable
