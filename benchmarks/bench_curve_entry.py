"""Speed of the curve-entry scenario: real-time factor of the default and the reference solver
settings, measured in the same run, on process CPU time and on wall time.

Usage::

    python benchmarks/bench_curve_entry.py            # shortened: entry at 0.2 s, 0.8 s simulated
    python benchmarks/bench_curve_entry.py --full     # the whole scenario file (8 s)
    python benchmarks/bench_curve_entry.py --only fast --set step_size=2.5e-4 --profile 25
    python benchmarks/bench_curve_entry.py --only fast --baseline curve_entry_r25_4ms_generic
    python benchmarks/bench_curve_entry.py --only fast --baseline curve_entry_r25_4ms_generic --repeat 5

For each accuracy preset (``[solver] accuracy``, :mod:`trambogie.bogie.solver`) the
scenario is run through :func:`trambogie.scenario.runner.run_scenario` as ``trambogie run``
does (results written to a temporary directory) and the script prints the settings, the
integration's CPU and wall time (from the first to the last saved sample: build, static
solution and result writing left out), the real-time factor on both (simulated seconds per
second), steps per second and Newton iterations per step, and the ratio of the default's
real-time factor to the reference's.  Wall time on a shared machine is inflated by the other
users; the CPU figures are the ones to compare.  A fixed single-threaded calibration
workload timed in the same run is printed beside them, so that figures from different
machines can be compared as ratios.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import json
import math
import pstats
import statistics
import sys
import tempfile
import time
from pathlib import Path


from trambogie.resources import shipped_file
from trambogie.scenario import load_scenario
from trambogie.scenario.runner import run_scenario

SCENARIO = shipped_file("scenarios", "curve_entry_r25_4ms")
SHORT = ["curve_entry_time=0.2", "transient=0.1", "steady_window=0.25", "t_end=0.8"]
PRESETS = ("fast", "reference")
METRICS = ("vibration_frequency_hz", "growth_rate_per_s", "limit_cycle_vRc_amplitude",
           "angle_of_attack_leading", "inner_leading_normal_force")


def calibration(repeat: int = 3) -> float:
    """CPU time [s] of a fixed single-threaded workload (best of ``repeat``)."""
    return min(_calibration_once() for _ in range(repeat))


def _calibration_once() -> float:
    """200 000 scalar evaluations in plain Python.  Single-threaded on purpose: a
    multi-threaded workload measures the other users of a shared machine more than it."""
    t0 = time.process_time()
    acc = 0.0
    for i in range(200_000):
        x = 1e-5 * i
        acc += math.sqrt(1.0 + x * x) * math.cos(x) - math.atan2(x, 1.0 + x)
    return time.process_time() - t0 + 0.0 * acc


class _Clock:
    """CPU and wall time at the first and the last saved sample of a run."""

    def __init__(self) -> None:
        self.first: tuple[float, float] | None = None
        self.last: tuple[float, float] | None = None
        self.t_first = self.t_last = 0.0

    def __call__(self, sample: dict) -> None:
        now = (time.process_time(), time.perf_counter())
        if self.first is None:
            self.first, self.t_first = now, float(sample["t"])
        self.last, self.t_last = now, float(sample["t"])

    @property
    def cpu(self) -> float:
        return self.last[0] - self.first[0]

    @property
    def wall(self) -> float:
        return self.last[1] - self.first[1]

    @property
    def simulated(self) -> float:
        return self.t_last - self.t_first


def run_once(scenario_path: str, overrides: list[str], profile: int = 0) -> dict:
    """Run one scenario; return its timings, solver settings and metrics."""
    scenario = load_scenario(scenario_path, overrides)
    clock = _Clock()
    profiler = cProfile.Profile() if profile else None
    with tempfile.TemporaryDirectory() as tmp:
        if profiler:
            profiler.enable()
        outcome = run_scenario(scenario, Path(tmp) / "run", on_sample=clock, flush_interval=None)
        if profiler:
            profiler.disable()
    summary = outcome.summary
    s = scenario.settings
    steps = summary.get("steps") or 0
    result = {
        "accuracy": s.accuracy, "step_size": s.step_size, "integrator": s.integrator,
        "spectral_radius": s.spectral_radius, "output_period": s.output_period,
        "status": outcome.status, "message": outcome.message,
        "simulated_s": clock.simulated, "integration_cpu_s": clock.cpu,
        "integration_wall_s": clock.wall,
        "real_time_factor_cpu": clock.simulated / clock.cpu if clock.cpu > 0 else None,
        "real_time_factor_wall": clock.simulated / clock.wall if clock.wall > 0 else None,
        "steps_per_cpu_second": steps / clock.cpu if clock.cpu > 0 else None,
        "build_s": summary["timings_s"]["build_s"],
        "static_equilibrium_s": summary["timings_s"]["static_equilibrium_s"],
        **{k: summary.get(k) for k in METRICS},
    }
    if profiler:
        _report_profile(profiler, clock.wall, profile)
    return result


def _print(r: dict) -> None:
    print(f"[{r['accuracy']}] {r['integrator']}, step {r['step_size']:g} s, spectral radius "
          f"{r['spectral_radius']:g}, output period {r['output_period']:g} s: {r['status']} "
          f"{r['message']}")
    print(f"  simulated {r['simulated_s']:.3f} s in {r['integration_cpu_s']:.2f} s CPU / "
          f"{r['integration_wall_s']:.2f} s wall (build {r['build_s']:.1f} s, static "
          f"equilibrium {r['static_equilibrium_s']:.1f} s wall)")
    print(f"  real-time factor: {r['real_time_factor_cpu']:.3f} (CPU), "
          f"{r['real_time_factor_wall']:.3f} (wall); "
          f"{r['steps_per_cpu_second']:.0f} steps per CPU second")
    print("  " + ", ".join(f"{k} = {r[k]:.6g}" if isinstance(r[k], float) else f"{k} = {r[k]}"
                           for k in METRICS))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--full", action="store_true", help="run the scenario file unshortened")
    ap.add_argument("--scenario", default=str(SCENARIO))
    ap.add_argument("--set", action="append", default=[], dest="overrides")
    ap.add_argument("--only", choices=PRESETS, help="run one preset only")
    ap.add_argument("--profile", type=int, default=0, metavar="N",
                    help="print the N most expensive Python functions of each run")
    ap.add_argument("--baseline", metavar="SCENARIO", default=None,
                    help="also run this scenario's fast preset (same shortening and --set) "
                         "and print the real-time factors' ratio, measured in the same process "
                         "(e.g. the calibrated portal bogie against the generic one)")
    ap.add_argument("--repeat", type=int, default=1, metavar="N",
                    help="with --baseline: run the scenario's and the baseline's fast preset "
                         "N times each, alternately, and print the best and the median "
                         "real-time factors and their ratios (a shared machine's load "
                         "changes CPU time by up to 2x between runs)")
    ap.add_argument("--json", action="store_true", help="print the results as JSON")
    args = ap.parse_args(argv)
    base = ([] if args.full else SHORT)
    cal = calibration()
    results = {}
    for preset in PRESETS if args.only is None else (args.only,):
        results[preset] = run_once(args.scenario, base + [f"accuracy={preset}"] + args.overrides,
                                   args.profile)
    if args.baseline:
        results["baseline_fast"] = run_once(args.baseline, base + ["accuracy=fast"]
                                            + args.overrides, args.profile)
        if "fast" in results:  # the scenario again: load drifts on a shared machine
            again = run_once(args.scenario, base + ["accuracy=fast"] + args.overrides)
            results["fast_again"] = again
    if args.baseline and args.repeat > 1:
        results["repeated"] = _repeated(args.scenario, args.baseline,
                                        base + ["accuracy=fast"] + args.overrides, args.repeat)
    if args.json:
        print(json.dumps({"calibration_cpu_s": cal, "runs": results}, indent=2))
    else:
        print(f"scenario: {Path(args.scenario).name} "
              f"{'(full)' if args.full else '(shortened: ' + ' '.join(SHORT) + ')'}"
              f"{' ' + ' '.join(args.overrides) if args.overrides else ''}")
        for k, r in results.items():
            if k != "repeated":
                _print(r)
        if "repeated" in results:
            rep = results["repeated"]
            for k in ("scenario", "baseline"):
                print(f"{k} fast, {args.repeat} runs: real-time factor (CPU) best "
                      f"{rep[k]['best']:.3f}, median {rep[k]['median']:.3f}")
            print(f"ratio to the baseline: best {rep['ratio_best']:.3f}, median "
                  f"{rep['ratio_median']:.3f} (CPU)")
        if "baseline_fast" in results and "fast" in results:
            b = results["baseline_fast"]["real_time_factor_cpu"]
            ratios = [results[k]["real_time_factor_cpu"] / b for k in ("fast", "fast_again")]
            print(f"fast real-time factor / baseline's ({args.baseline}): "
                  + ", ".join(f"{x:.2f}" for x in ratios) + " (CPU; before and after it)")
        if "reference" in results and "fast" in results:
            fast, ref = results["fast"], results["reference"]
            print(f"default (fast) / reference real-time factor: "
                  f"{fast['real_time_factor_cpu'] / ref['real_time_factor_cpu']:.2f} (CPU), "
                  f"{fast['real_time_factor_wall'] / ref['real_time_factor_wall']:.2f} (wall)")
        print(f"calibration workload: {cal * 1e3:.1f} ms CPU; CPU per simulated second / "
              "calibration = " + ", ".join(
                  f"{k} {1.0 / r['real_time_factor_cpu'] / cal:.0f}" for k, r in results.items()
                  if k != "repeated"))
    return 0 if all(r["status"] == "completed" for k, r in results.items()
                    if k != "repeated") else 1


def _repeated(scenario: str, baseline: str, overrides: list[str], n: int) -> dict:
    """Real-time factors (CPU) of ``scenario`` and ``baseline`` run alternately ``n`` times
    each: best, median, all, and the ratios of the bests and of the medians."""
    rtf: dict[str, list[float]] = {"scenario": [], "baseline": []}
    for _ in range(n):
        for key, path in (("scenario", scenario), ("baseline", baseline)):
            rtf[key].append(run_once(path, overrides)["real_time_factor_cpu"])
    out: dict = {k: {"best": max(v), "median": statistics.median(v), "all": v}
                 for k, v in rtf.items()}
    out["ratio_best"] = out["scenario"]["best"] / out["baseline"]["best"]
    out["ratio_median"] = out["scenario"]["median"] / out["baseline"]["median"]
    return out


def _report_profile(profiler: cProfile.Profile, integration: float, top: int) -> None:
    buf = io.StringIO()
    pstats.Stats(profiler, stream=buf).sort_stats("tottime").print_stats(top)
    print("\n".join(buf.getvalue().splitlines()[:top + 12]))


if __name__ == "__main__":
    sys.exit(main())
