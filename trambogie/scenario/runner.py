"""Run a scenario on the detailed bogie model and write its results.

:func:`run_scenario` builds the track and the model (:class:`trambogie.bogie.model.BogieModel`),
finds the static equilibrium on the straight, integrates to ``t_end`` and writes the results
directory of ``docs/results-format.md`` (:mod:`trambogie.scenario.results`):
``timeseries.npz``, ``summary.json`` (status, metrics of :mod:`trambogie.scenario.metrics`,
timings, the resolved scenario and derived track) and ``scenario.toml`` + ``model.toml``,
the resolved scenario and model parameters, so that ``trambogie run DIR/scenario.toml``
repeats the run.

However the run ends, what was computed is saved and the summary's ``status`` says how it
ended: "completed"; "interrupted" (Ctrl-C or SIGTERM: the first one stops the run at the
next saved sample, a second one aborts at once); "diverged", "derailed", "non_finite" (the model's
guards raise ``StopRun``); "error" (any other exception, re-raised after saving).
"""

from __future__ import annotations

import math
import signal
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

from trambogie.bogie import names
from trambogie.scenario.config import Scenario, bogie_module, dump_toml, tables_of
from trambogie.scenario.metrics import AnalysisSettings, assessment_summary, run_metrics
from trambogie.scenario.results import ResultsWriter
from trambogie.scenario.step_accuracy import resolved_frequency

COMPLETED, INTERRUPTED, ERROR = "completed", "interrupted", "error"


@dataclass(frozen=True)
class RunOutcome:
    """How a run ended: ``status`` (see the module docstring), the summary and its directory."""

    status: str
    message: str
    summary: dict[str, Any]
    out_dir: Path

    @property
    def ok(self) -> bool:
        return self.status == COMPLETED


class ProgressBar:
    """One-line progress bar on a terminal (silent when ``stream`` is not a tty)."""

    def __init__(self, t_end: float, stream: TextIO | None = None, width: int = 30,
                 min_interval: float = 0.25, delay: float = 0.0) -> None:
        self.t_end, self.width, self.min_interval = t_end, width, min_interval
        self.stream = sys.stderr if stream is None else stream
        self.enabled = bool(getattr(self.stream, "isatty", lambda: False)())
        self._created = self._start = time.monotonic()
        self._last = -math.inf
        self._t0: float | None = None
        self.delay = delay  # wall seconds before the first draw: short runs show no bar
        self._drawn = False

    def __call__(self, t: float) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if self._t0 is None:
            self._t0, self._start = t, now
        if now - self._created < self.delay:
            return
        if now - self._last < self.min_interval and t < self.t_end:
            return
        self._drawn = True
        self._last = now
        frac = min(max(t / self.t_end, 0.0), 1.0)
        fill = int(round(frac * self.width))
        wall = now - self._start
        rtf = (t - self._t0) / wall if wall > 0 else 0.0
        eta = (self.t_end - t) / rtf if rtf > 0 else math.inf
        eta_txt = f"{eta:5.0f} s" if math.isfinite(eta) else "    ? s"
        self.stream.write(f"\r[{'#' * fill}{'.' * (self.width - fill)}] {t:7.3f}/{self.t_end:g} s"
                          f"  {rtf:6.3f} sim s/wall s  ETA {eta_txt}")
        self.stream.flush()

    def close(self) -> None:
        if self.enabled and self._drawn:
            self.stream.write("\n")
            self.stream.flush()


class _Interrupt:
    """First Ctrl-C (SIGINT) or SIGTERM sets a flag (the run stops at the next sample); a
    second one aborts at once.  Both end the run as "interrupted", results saved."""

    SIGNALS = {signal.SIGINT: "interrupted by the user (Ctrl-C)",
               signal.SIGTERM: "terminated (SIGTERM)"}

    def __init__(self) -> None:
        self.requested = False
        self.message = self.SIGNALS[signal.SIGINT]
        self._previous: dict[int, Any] = {}

    def __enter__(self) -> _Interrupt:
        for signum in self.SIGNALS:
            try:
                self._previous[signum] = signal.signal(signum, self._handle)
            except ValueError:  # not the main thread: keep the default behaviour
                break
        return self

    def _handle(self, signum, frame) -> None:
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True
        self.message = self.SIGNALS[signum]

    def __exit__(self, *exc) -> None:
        for signum, previous in self._previous.items():
            signal.signal(signum, previous)


def _keep(settings) -> Callable[[str], bool]:
    """Which sample keys to save (``[output]`` of the scenario)."""
    def keep(key: str) -> bool:
        if key.startswith("body.") and not settings.save_bodies:
            return False
        if key.endswith(".centreline") and not settings.save_axle_centreline:
            return False
        return True
    return keep


CURVE_LEAD = 0.05  # m before the curve where the leading axle starts for the curve state


def build_model(scenario: Scenario, initial_track_s: float | None = None):
    """The :class:`BogieModel` of a scenario (track, speed, contact and solver settings,
    the profiles of ``[profiles]``), its bogie centre at ``initial_track_s`` [m] (default:
    the scenario's start).  A model ``cA_scale`` is first solved for its axlebridge section
    scale (issue 10 §3)."""
    scenario = bogie_module("calibrate").resolve_cA_scale(scenario)
    s = scenario.settings
    model_module = bogie_module("model")
    solver = bogie_module("solver").SolverSettings.from_scenario(s)
    return model_module.BogieModel(
        scenario.model, scenario.track(), s.speed, contact=scenario.contact, solver=solver,
        derailment_lift_threshold=s.derailment_lift_threshold,
        initial_track_s=(scenario.initial_track_s if initial_track_s is None
                         else initial_track_s),
        profiles=None if scenario.builtin_profiles else scenario.profiles(),
    )


def install_guards(scenario: Scenario, model) -> None:
    """The flange-climb criterion of ``[assessment]`` as a sample guard of ``model``."""
    s = scenario.settings
    if s.flange_climb_guard:
        guard = bogie_module("sampling").FlangeClimbGuard(
            model, s.nadal_friction or scenario.contact.mu0, s.min_flange_angle,
            s.flange_climb_distance, s.yq_filter)
        model.sample_guards.append(guard)


def settled_in_curve(scenario: Scenario, settle: float):
    """The scenario's model after running ``settle`` seconds into its curve: started from
    static equilibrium with the leading axle ``CURVE_LEAD`` before the curve (no time spent
    on the straight), sampled every settle/10 s.  The state that ``trambogie modes`` and the
    cross-checks linearise about, with the scenario's solver preset (``[solver] accuracy``:
    the fast default settles 0.5 s in about 0.5 s of CPU; the state still rings after the
    flange impact, so a linearisation about it depends a little on the integrator's phase
    error - ``accuracy = "reference"`` gives the verified model's figures)."""
    s0 = scenario.track().curve_entry - scenario.model.front_extent - CURVE_LEAD
    model = build_model(scenario, s0)
    model.static_equilibrium()
    model.run(settle, max(settle / 10, scenario.settings.step_size), lambda smp: None)
    return model


def save_resolved(scenario: Scenario, writer: ResultsWriter) -> None:
    """``scenario.toml`` (pointing at ``model.toml`` beside it) and ``model.toml``."""
    tables = scenario.resolved()
    tables["model"]["model"] = "model.toml"
    tables["model"]["model_overrides"] = []  # already applied in model.toml
    header = (f"# Resolved scenario {scenario.name!r} from {scenario.path}"
              f"{' with --set ' + ' '.join(scenario.overrides) if scenario.overrides else ''}\n")
    writer.write_text("scenario.toml", header + dump_toml(tables))
    from trambogie.vehicle.toml import dump
    writer.write_text("model.toml", dump(tables_of(scenario.model),
                                         f"Resolved model from {scenario.model_path}"))


def run_scenario(
    scenario: Scenario,
    out_dir: str | Path,
    progress: Callable[[float], None] | None = None,
    on_sample: Callable[[dict[str, Any]], None] | None = None,
    flush_interval: float | None = 60.0,
) -> RunOutcome:
    """Run ``scenario`` and write its results into ``out_dir``.

    Parameters
    ----------
    scenario : from :func:`trambogie.scenario.load_scenario`.
    out_dir : results directory (created; existing result files are replaced).
    progress : called with the simulated time [s] as the run advances.
    on_sample : extra callback on every saved sample (after it is stored); may raise the
        model's ``StopRun`` to end the run early.
    flush_interval : wall seconds between intermediate writes of ``timeseries.npz``.

    Returns
    -------
    RunOutcome (status "completed" or why the run stopped).  Exceptions other than the
    model's ``StopRun`` and Ctrl-C are re-raised after the partial results are saved.
    """
    s = scenario.settings
    model_module = bogie_module("model")
    stop_run = model_module.StopRun
    writer = ResultsWriter(out_dir, compressed=s.compressed, keep=_keep(s),
                           flush_interval=flush_interval)
    save_resolved(scenario, writer)
    context = {"scenario": {**scenario.resolved(), "track_geometry": scenario.track_geometry(),
                            "overrides": list(scenario.overrides),
                            "source": str(scenario.path)}}
    writer.write_summary({"status": "running", "message": "", **context})
    track = scenario.track()
    timings = {"build_s": 0.0, "static_equilibrium_s": 0.0, "integration_s": 0.0}
    status, message, error = COMPLETED, "", None
    start = time.perf_counter()
    console = bogie_module("console")
    with _Interrupt() as interrupt, console.exudyn_messages() as solver_messages:

        def sample(values: dict[str, Any]) -> None:
            if writer.add(values) and on_sample is not None:
                on_sample(values)
            if interrupt.requested:
                raise stop_run(INTERRUPTED, interrupt.message)

        phase, t0 = "build_s", start
        try:
            model = build_model(scenario)
            install_guards(scenario, model)
            writer.static = names.part_names(model)
            timings[phase] = time.perf_counter() - t0
            phase, t0 = "static_equilibrium_s", time.perf_counter()
            model.static_equilibrium()
            timings[phase] = time.perf_counter() - t0
            phase, t0 = "integration_s", time.perf_counter()
            model.run(s.t_end, s.output_period, on_sample=sample, on_progress=progress)
        except stop_run as exc:
            status, message = exc.status, str(exc.message)
        except KeyboardInterrupt:
            status, message = INTERRUPTED, interrupt.message
        except Exception as exc:  # saved, then re-raised below
            status, message, error = ERROR, f"{type(exc).__name__}: {exc}", exc
        finally:
            timings[phase] = time.perf_counter() - t0
    wall = time.perf_counter() - start
    summary = _summary(scenario, track, writer, status, message, wall, timings, context)
    summary["warnings"] = s.warnings()
    # Exudyn's own console output (solver hints; kept out of the progress bar)
    summary["solver_messages"] = solver_messages.lines
    summary["solver_messages_unexpected"] = solver_messages.unexpected
    writer.finish(summary)
    if error is not None:
        raise error
    return RunOutcome(status, message, summary, writer.out_dir)


def _summary(scenario: Scenario, track, writer: ResultsWriter, status: str, message: str,
             wall: float, timings: dict[str, float], context: dict[str, Any]) -> dict[str, Any]:
    """The summary.json content (docs/results-format.md)."""
    s = scenario.settings
    data = writer.arrays()
    n = len(writer)
    t_sim = float(data["t"][-1]) if n else 0.0
    steps = int(data["step"][-1]) if n and "step" in data else None
    metrics = (run_metrics(data, names.roles_of(data, track.inner_side),
                           AnalysisSettings.from_scenario(s))
               if n else {"metric_notes": ["no samples saved"]})
    if n > 2:
        metrics.update(assessment_summary(scenario, data, metrics))
    f = metrics.get("vibration_frequency_hz")
    f_ok = resolved_frequency(s.step_size, s.spectral_radius_used)
    if f is not None and f > f_ok:
        metrics["metric_notes"].append(
            f"the dominant frequency {f:.1f} Hz lies above the {f_ok:.0f} Hz that the step "
            f"size {s.step_size:g} s resolves within 1 % period error: reduce step_size to "
            "trust it")
    integration = timings["integration_s"]
    return {
        "status": status,
        "message": message,
        **metrics,
        "wall_time_s": wall,
        "simulated_time_s": t_sim,
        "curve_entry_time_s": s.curve_entry_time,
        "real_time_factor": t_sim / integration if integration > 0 else None,
        "steps": steps,
        "steps_per_second": steps / integration if steps and integration > 0 else None,
        "samples": n,
        "repeated_samples_skipped": writer.repeated,
        "timings_s": timings,
        "solver": {"integrator": s.integrator, "step_size": s.step_size,
                   "spectral_radius": s.spectral_radius, "output_period": s.output_period},
        "inner_side": track.inner_side,
        "outer_side": track.outer_side,
        **names.summary_names(writer.static),
        **context,
    }
