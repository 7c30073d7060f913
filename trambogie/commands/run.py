"""``trambogie run SCENARIO [--model FILE] [--set K=V]… [--duration S|--quick] [--out DIR]
[--json] [--verbose] [--rerun|--connect ADDR|--rrd FILE]``.

Runs a scenario file on the detailed bogie model (:func:`trambogie.scenario.runner.run_scenario`)
and writes its results directory (``docs/results-format.md``; default
``results/<scenario name>``).  Every output (results directory, recording, viewer) is
checked before the simulation starts.  A run stopped by a guard or by Ctrl-C keeps what it
saved and exits non-zero with a one-line message (1: stopped by a guard or failed, 130:
interrupted).  Exudyn's own messages go into ``summary.json`` (``solver_messages``);
``--verbose`` prints them.
"""

from __future__ import annotations

import contextlib
import math
import os
import sys
from pathlib import Path

from trambogie.commands.common import (
    EXIT_INTERRUPTED,
    EXIT_STOPPED,
    add_json_option,
    add_rerun_options,
    add_scenario_options,
    add_verbose_option,
    check_rerun_options,
    print_json,
    scenario_overrides,
    wants_rerun,
)
from trambogie.errors import UserError
from trambogie.outputs import writable_dir
from trambogie.scenario.config import QUICK_DURATION


def register(sub) -> None:
    p = sub.add_parser(
        "run",
        help="run a scenario on the detailed bogie model and save its results",
        description="Run a scenario (a file, or a shipped one by name, e.g. curve_entry_r25_4ms: "
                    "`trambogie list scenarios`) on the "
                    "detailed Exudyn bogie model.  Parameters and units: "
                    "trambogie/scenario/config.py and the scenario file's comments.",
    )
    p.add_argument("scenario", metavar="SCENARIO", nargs="?", default=None,
                   help="scenario file (TOML) or name of a shipped scenario")
    p.add_argument("--list-parameters", action="store_true",
                   help="list every scenario, contact and model parameter with its table, "
                        "unit and meaning (with SCENARIO: also its value), then exit")
    add_scenario_options(p)
    length = p.add_mutually_exclusive_group()
    length.add_argument("--duration", type=float, default=None, metavar="S",
                        help="shorten the run to S seconds of simulated time; the curve entry "
                             "and the analysis windows are moved and shrunk to fit (a smoke "
                             "run that computes every metric)")
    length.add_argument("--quick", action="store_true",
                        help=f"a smoke run: --duration {QUICK_DURATION:g}")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="results directory (default: results/<scenario name>)")
    add_json_option(p)
    add_verbose_option(p)
    add_rerun_options(p)
    p.set_defaults(func=run)


def _summary_line(summary: dict) -> str:
    def fmt(key: str, spec: str, unit: str) -> str:
        value = summary.get(key)
        return f"{key} = {'n/a' if value is None else format(value, spec)}{unit}"

    return "\n".join([
        fmt("vibration_frequency_hz", ".2f", " Hz"),
        fmt("growth_rate_per_s", ".3g", " 1/s"),
        fmt("limit_cycle_vRc_amplitude", ".4g", " m/s"),
        f"self_excited = {summary.get('self_excited')}",
        fmt("angle_of_attack_leading", ".4f", " rad"),
        f"flange_contact_outer_leading = {summary.get('flange_contact_outer_leading')}",
        fmt("inner_leading_normal_force", ".0f", " N"),
        *_roles_line(summary),
        fmt("simulated_time_s", ".3f", " s") + ", " + fmt("wall_time_s", ".1f", " s")
        + ", " + fmt("real_time_factor", ".3f", ""),
        *_assessment_lines(summary),
    ])


def _roles_line(summary: dict) -> list[str]:
    """Which parts the role-named figures above are (summary.json ``roles``)."""
    roles = summary.get("roles") or {}
    keys = ("leading_axle", "inner_leading_wheel", "outer_leading_wheel")
    if not all(k in roles for k in keys):
        return []
    return ["roles: " + ", ".join(f"{k} = {roles[k]}" for k in keys)]


def _assessment_lines(summary: dict) -> list[str]:
    """Cant deficiency, the largest Y/Q against its Nadal limit, the guiding force and the
    polygon order of summary.json (issue 14), where the run has them."""
    lines = []
    design = summary.get("track_design") or {}
    if design:
        lines.append(f"cant_deficiency = {design['cant_deficiency_m'] * 1e3:.1f} mm, "
                     f"uncompensated lateral acceleration = "
                     f"{design['uncompensated_lateral_acceleration_m_s2']:.3f} m/s^2")
    wheels = (summary.get("assessment") or {}).get("wheels") or {}
    rated = [(w, v) for w, v in wheels.items() if v.get("yq_max") is not None]
    if rated:
        wheel, v = max(rated, key=lambda wv: wv[1]["yq_max"])
        nadal = v.get("nadal_min")
        lines.append(f"yq_max = {v['yq_max']:.3f} ({wheel}; Nadal limit "
                     f"{'n/a' if nadal is None else format(nadal, '.3f')})")
    axles = (summary.get("assessment") or {}).get("axles") or {}
    leading = (summary.get("roles") or {}).get("leading_axle")
    if leading in axles:
        lines.append(f"guiding_force_leading ({leading}) max |sum Y| = "
                     f"{axles[leading]['guiding_force_max_abs_N']:.0f} N")
    poly = summary.get("polygon") or {}
    if poly:
        pred = poly.get("predicted_order_eq24")
        lines.append(f"polygon {poly['wheel']}: dominant order {poly['dominant_order']}, eq. (24) "
                     f"{'n/a' if pred is None else format(pred, '.1f')} "
                     f"(`trambogie polygon` for the spectrum)")
    return lines


def run(args) -> int:
    from trambogie.scenario.runner import INTERRUPTED, ProgressBar, run_scenario

    if args.list_parameters:
        return _list_parameters(args)
    if args.scenario is None:
        raise UserError("run: a SCENARIO is required, e.g. curve_entry_r25_4ms "
                        "(`trambogie list scenarios`) or a scenario file")
    scenario = load(args)
    out = writable_dir(Path(args.out) if args.out else Path("results") / scenario.name, "--out")
    warnings = check_rerun_options(args)
    for warning in scenario.settings.warnings():
        print(f"trambogie: warning: {warning}", file=sys.stderr)
    if args.quick or args.duration is not None:
        s = scenario.settings
        print(f"trambogie: note: shortened run: t_end = {s.t_end:g} s, curve entry at "
              f"{s.curve_entry_time:g} s, transient {s.transient:g} s, analysis windows "
              f"{s.steady_window:g} s (a smoke run: its metrics are not the scenario's)",
              file=sys.stderr)
    bar = ProgressBar(scenario.settings.t_end)
    quiet = _stdout_to_stderr() if args.json else contextlib.nullcontext()
    try:
        with quiet:
            outcome = run_scenario(scenario, out, progress=bar)
    finally:
        bar.close()
    if args.json:
        print_json(outcome.summary)
    else:
        print(f"{scenario.name}: {outcome.status}; results in {out}")
        print(_summary_line(outcome.summary))
    print_solver_messages(outcome.summary.get("solver_messages", []), args.verbose,
                          f"{out / 'summary.json'}")
    for note in outcome.summary.get("metric_notes", []):
        print(f"trambogie: note: {note}", file=sys.stderr)
    if wants_rerun(args):
        _log_rerun(args, out, warnings)
    if outcome.ok:
        return 0
    print(f"trambogie: run {outcome.status}: {outcome.message} (partial results in {out})",
          file=sys.stderr)
    return EXIT_INTERRUPTED if outcome.status == INTERRUPTED else EXIT_STOPPED


def load(args):
    """The scenario of ``args`` (SCENARIO, --model, --set, --duration/--quick)."""
    from trambogie.scenario import load_scenario

    duration = QUICK_DURATION if getattr(args, "quick", False) else getattr(args, "duration", None)
    if duration is not None and not (math.isfinite(duration) and duration > 0):
        raise UserError(f"--duration {duration:g}: must be a positive number of seconds")
    return load_scenario(args.scenario, scenario_overrides(args), duration=duration)


def print_solver_messages(lines: list[str], verbose: bool, where: str) -> None:
    """Exudyn's messages: all of them with ``--verbose``; otherwise a pointer to them when
    one is not a known hint (:func:`trambogie.bogie.console.is_known_hint`)."""
    if verbose:
        for line in lines:
            print(f"trambogie: exudyn: {line}", file=sys.stderr)
        return
    from trambogie.scenario.config import bogie_module

    unexpected = [ln for ln in lines if not bogie_module("console").is_known_hint(ln)]
    if unexpected:
        print(f"trambogie: note: Exudyn printed {len(unexpected)} message line(s), e.g. "
              f"{unexpected[0][:120]!r}; --verbose shows them (kept in {where}, "
              "'solver_messages')", file=sys.stderr)


def _list_parameters(args) -> int:
    """Print the parameters of the three sets --set can reach (values from SCENARIO; the
    model's keys by full path, with their sources; without SCENARIO the generic model's)."""
    from trambogie.bogie.params import ContactSettings
    from trambogie.params import describe
    from trambogie.scenario import ScenarioParams
    from trambogie.vehicle import load_vehicle
    from trambogie.vehicle.toml import describe as describe_vehicle

    scenario = load(args) if args.scenario else None
    sets = (("scenario", ScenarioParams, scenario and scenario.settings),
            ("contact", ContactSettings, scenario and scenario.contact))
    rows = [{"set": label, **row, **({"value": getattr(obj, row["name"])} if obj else {})}
            for label, cls, obj in sets for row in describe(cls)]
    vehicle = scenario.model if scenario else load_vehicle("tram_bogie_generic")
    rows += [{"set": "model", **row} for row in describe_vehicle(vehicle)]
    if args.json:
        print_json(rows)
        return 0
    for r in rows:
        where = (f"{r['section']}.{r['name']}" if r["section"] and r["set"] != "model"
                 else r["name"])
        value = f" = {r['value']!r}" if "value" in r else ""
        source = f"  [source: {r['source']}]" if r.get("source") else ""
        print(f"{r['set']:8s} {where:40s} [{r['unit']}] {r['doc']}{value}{source}")
    return 0


@contextlib.contextmanager
def _stdout_to_stderr():
    """Send everything written to file descriptor 1 (Exudyn's C++ messages included) to
    stderr, so that ``--json`` output on stdout stays parseable."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


def _log_rerun(args, out: Path, warnings: list[str]) -> None:
    from trambogie.viz.rerun_log import log_detailed_run

    for warning in warnings:
        print(f"trambogie: warning: {warning}", file=sys.stderr)
    log_detailed_run(out, rrd=args.rrd, spawn=args.rerun and not warnings, connect=args.connect)
