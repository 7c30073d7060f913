"""Running a comparison (:mod:`trambogie.scenario.compare`): the variants' stages in parallel
processes, each stage's result saved as it finishes, resumable, with progress.

Layout of the output directory ``DIR``::

    DIR/compare.json                      the whole comparison (what ``--json`` prints)
    DIR/<variant>/variant.json            the variant's row, once both stages are finished
    DIR/<variant>/reduction/stage.json    reduction, spectrum, damping budgets
    DIR/<variant>/reduction/minimal_reduced.toml
    DIR/<variant>/detailed/               the run's results (``docs/results-format.md``) + stage.json
    DIR/<variant>/minimal/                the minimal simulation (timeseries.npz, summary.json)

Each (variant, stage) pair with stage "detailed" (the curve entry, the longest) or
"reduction" is a task, run in its own process (``spawn``: a fresh interpreter, Exudyn's state
not shared) with at most ``jobs`` at once.  A stage writes ``stage.json`` with a fingerprint
of its inputs (:func:`trambogie.scenario.compare.fingerprint`) when it ends; with
``resume`` a finished stage with the same fingerprint is taken as it is.  A detailed run
that ended "completed", "diverged", "derailed" or "non_finite" is finished (a re-run would
end the same way); "interrupted" and failures are not.  The minimal stage (about a second)
runs in the parent once both stages of a variant are there, and the variant's row is written
at once.

Interrupts: the workers run in their own process group, so that a terminal's Ctrl-C reaches
the parent only, which forwards one SIGINT (the detailed run stops at its next sample and
saves, see :mod:`trambogie.scenario.runner`; a reduction stops at once) and on a second
Ctrl-C (or SIGTERM) a SIGTERM.  No new stage starts after an interrupt; what has finished
stays written and the comparison's ``status`` is "interrupted".
"""

from __future__ import annotations

import math
import multiprocessing
import os
import queue as queue_module
import signal
import sys
import time
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

from trambogie.errors import UserError
from trambogie.params import ParameterError
from trambogie.scenario.compare import (FINISHED_RUN, STAGE_FILE, VARIANT_FILE, CompareOptions,
                                        Variant, check_out_dir, compare_row, detailed_part,
                                        detailed_stage,
                                        fingerprint, minimal_stage, pending_row, read_stage,
                                        reduction_stage, save_stage, stage_options, write_json)

STAGES = ("detailed", "reduction")   # start order: the detailed run is the longer one
SUMMARY_FILE = "compare.json"
POLL_S = 0.5            # s between checks of the workers
LOST_POLLS = 6          # polls a dead worker may take to deliver its last message
PROGRESS_EVERY_S = 1.0  # s of wall time between progress messages of a detailed run

Event = Callable[..., None]


# ---- one stage (in a worker process) ------------------------------------------------

def _run_task(task: dict[str, Any], put: Callable[[tuple], None]) -> None:
    """Run one stage of one variant, save its ``stage.json`` and post the outcome."""
    from trambogie.scenario import load_scenario
    key = (task["slug"], task["stage"])
    scenario = load_scenario(task["source"], task["overrides"])
    stage_dir = Path(task["dir"])
    options = CompareOptions(**task["options"])
    if task["stage"] == "reduction":
        result = reduction_stage(scenario, stage_dir, options,
                                 report=lambda text: put(("progress", *key, None, text)))
        finished = True
    else:
        t_end, last = scenario.settings.t_end, [-math.inf]

        def progress(t: float) -> None:
            now = time.monotonic()
            if now - last[0] >= PROGRESS_EVERY_S:
                last[0] = now
                put(("progress", *key, t / t_end, f"t = {t:.2f}/{t_end:g} s"))

        result = detailed_stage(scenario, stage_dir, progress)
        finished = result["status"] in FINISHED_RUN
    save_stage(stage_dir, task["fingerprint"], finished, result)
    put(("done" if finished else "interrupted", *key, result))


def _worker_main(task: dict[str, Any], queue) -> None:
    """Entry point of a worker process (module docstring: process group, stdout)."""
    os.setpgrp()
    os.dup2(2, 1)  # Exudyn's C++ messages go to fd 1: keep the parent's stdout (--json) clean
    key = (task["slug"], task["stage"])
    try:
        _run_task(task, queue.put)
    except KeyboardInterrupt:
        queue.put(("interrupted", *key, {"message": "interrupted"}))
    except (ParameterError, UserError) as exc:
        queue.put(("error", *key, {"message": str(exc)}))
    except Exception as exc:  # a bug or a failed numerical step: one line here, trace on disk
        path = Path(task["dir"]) / "error.txt"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(traceback.format_exc())
        queue.put(("error", *key, {"message": f"{type(exc).__name__}: {exc} (traceback in {path})"}))


# ---- progress ---------------------------------------------------------------------------

class ProgressLog:
    """Progress of a comparison on ``stream`` (default stderr): on a terminal one status
    line of the running stages (fraction, ETA) below the finished ones; otherwise a line per
    stage start and end and per quarter of a detailed run."""

    def __init__(self, stream: TextIO | None = None, total: int = 0) -> None:
        self.stream = sys.stderr if stream is None else stream
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.total, self.done = total, 0
        self.running: dict[tuple[str, str], dict[str, Any]] = {}
        self._shown = False

    def _line(self, text: str) -> None:
        if self.tty and self._shown:
            self.stream.write("\r\x1b[2K")
        self.stream.write(f"compare: {text}\n")
        self._shown = False
        self._status()

    def _status(self) -> None:
        if not self.tty or not self.running:
            self.stream.flush()
            return
        parts = []
        for (slug, stage), info in self.running.items():
            frac = info.get("fraction")
            text = f"{slug} {stage}"
            if frac is not None:
                elapsed = time.monotonic() - info["start"]
                eta = elapsed * (1 - frac) / frac if frac > 0.01 else math.nan
                text += f" {100 * frac:3.0f} %" + (f" ETA {eta:4.0f} s" if math.isfinite(eta) else "")
            elif info.get("text"):
                text += f": {info['text']}"
            parts.append(text)
        self.stream.write(f"\r\x1b[2K[{self.done}/{self.total}] " + " | ".join(parts))
        self.stream.flush()
        self._shown = True

    def __call__(self, kind: str, slug: str = "", stage: str = "", fraction: float | None = None,
                 text: str = "") -> None:
        key = (slug, stage)
        if kind == "start":
            self.running[key] = {"start": time.monotonic(), "fraction": None, "text": ""}
            self._line(f"{slug}: {stage} started")
        elif kind == "progress":
            info = self.running.setdefault(key, {"start": time.monotonic()})
            quarter = None if fraction is None else int(4 * fraction)
            if not self.tty and (text and fraction is None or quarter != info.get("quarter")):
                self.stream.write(f"compare: {slug}: {stage} "
                                  + (f"{100 * fraction:.0f} % ({text})" if fraction is not None
                                     else text) + "\n")
                self.stream.flush()
            info.update(fraction=fraction, text=text, quarter=quarter)
            self._status()
        elif kind in ("done", "reused", "interrupted", "error"):
            if self.running.pop(key, None) is not None or kind == "reused":
                self.done += 1  # stages only (an error of the minimal stage is not one)
            self._line(f"{slug}: {stage} {kind}" + (f" ({text})" if text else ""))
        else:
            self._line(f"{slug}: {text}" if slug else text)

    def close(self) -> None:
        if self.tty and self._shown:
            self.stream.write("\r\x1b[2K")
            self.stream.flush()


# ---- the comparison -------------------------------------------------------------------

@dataclass
class _VariantState:
    variant: Variant
    stages: dict[str, dict[str, Any]] = field(default_factory=dict)
    failed: dict[str, str] = field(default_factory=dict)
    row: dict[str, Any] | None = None
    started: bool = False


@dataclass
class _Running:
    process: Any
    task: dict[str, Any]
    dead_polls: int = 0


class Comparison:
    """A comparison of ``variants`` into ``out`` (module docstring).

    ``events(kind, slug, stage, fraction, text)`` receives progress (e.g. a
    :class:`ProgressLog`); ``on_update(result)`` is called with the whole result each time a
    variant is finished (after ``compare.json`` is written), e.g. to rewrite a report.
    """

    def __init__(self, variants: Sequence[Variant], out: Path, options: CompareOptions,
                 jobs: int = 2, resume: bool = False, events: Event | None = None,
                 on_update: Callable[[dict[str, Any]], None] | None = None) -> None:
        if jobs < 1:
            raise UserError(f"--jobs {jobs}: must be at least 1")
        options.check()
        check_out_dir(out)
        # absolute: the stages' results name their files, and a worker's cwd must not matter
        self.out, self.options, self.jobs, self.resume = Path(out).resolve(), options, jobs, resume
        self.events: Event = events or (lambda *a, **k: None)
        self.on_update = on_update or (lambda result: None)
        self.states = {v.slug: _VariantState(v) for v in variants}
        self.interrupts = 0

    # -- tasks
    def _task(self, state: _VariantState, stage: str) -> dict[str, Any]:
        v = state.variant
        return {"slug": v.slug, "stage": stage, "source": v.source, "overrides": list(v.overrides),
                "dir": str(self.out / v.slug / stage),
                "options": {"settle": self.options.settle, "band_hz": tuple(self.options.band_hz),
                            "perturbation_vR": self.options.perturbation_vR},
                "fingerprint": fingerprint(stage, v.scenario, stage_options(stage, self.options))}

    def _tasks(self) -> list[dict[str, Any]]:
        tasks = []
        for state in self.states.values():
            for stage in STAGES:
                task = self._task(state, stage)
                found = read_stage(Path(task["dir"]), task["fingerprint"]) if self.resume else None
                if found is None:
                    tasks.append(task)
                    continue
                state.stages[stage] = found
                self.events("reused", state.variant.slug, stage, text=f"{task['dir']}/{STAGE_FILE}")
        return tasks

    # -- a variant's row
    def _finish(self, state: _VariantState) -> None:
        if state.row is not None or len(state.stages) + len(state.failed) < len(STAGES):
            return
        v = state.variant
        if state.failed:
            state.row = pending_row(v, "failed", "; ".join(f"{s}: {m}" for s, m in state.failed.items()))
            if "detailed" in state.stages:  # the run's own verdict stands without a reduction
                state.row.update(detailed_part(state.stages["detailed"]))
        else:
            self.events("note", v.slug, "minimal", text="minimal model on the reduced "
                        "parameters (linear analysis, (19), (23), simulation)")
            state.row = self._row(state)
        write_json(self.out / v.slug / VARIANT_FILE, state.row)
        try:
            self.on_update(self.result())
        except Exception as exc:  # a report that fails must not stop the running stages
            self.events("note", text=f"the report could not be updated ({type(exc).__name__}: "
                        f"{exc}); the results are saved, the final report is tried at the end")

    def _row(self, state: _VariantState) -> dict[str, Any]:
        """The minimal stage and the row; a failure there fails this variant only (the
        other stages keep running): one line for bad input, the traceback on disk for a bug."""
        v = state.variant
        red, det = state.stages["reduction"], state.stages["detailed"]
        try:
            minimal = minimal_stage(red["parameter_file"], v.scenario,
                                    self.out / v.slug / "minimal", self.options)
            return compare_row(v, red, det, minimal)
        except (ParameterError, UserError) as exc:
            message = f"minimal stage: {exc}"
        except Exception as exc:
            path = self.out / v.slug / "error.txt"
            path.write_text(traceback.format_exc())
            message = f"minimal stage: {type(exc).__name__}: {exc} (traceback in {path})"
        self.events("error", v.slug, "minimal", text=message)
        return pending_row(v, "failed", message)

    def _handle(self, key: tuple[str, str], kind: str, payload: dict[str, Any]) -> None:
        slug, stage = key
        state = self.states[slug]
        if kind == "done":
            state.stages[stage] = payload
            self.events("done", slug, stage, text=_stage_note(stage, payload))
        elif kind == "interrupted":
            self.events("interrupted", slug, stage, text=payload.get("message", ""))
        else:
            state.failed[stage] = payload.get("message", "failed")
            self.events("error", slug, stage, text=state.failed[stage])
        self._finish(state)

    # -- processes
    def _on_signal(self, signum, frame) -> None:
        self.interrupts += 1
        forward = signal.SIGINT if self.interrupts == 1 else signal.SIGTERM
        self.events("note", text="interrupted: stopping the running stages (they save what they "
                    "have)" + ("; again to abort them" if self.interrupts == 1 else ""))
        for entry in self._running.values():
            if entry.process.is_alive():
                try:
                    os.kill(entry.process.pid, forward)
                except ProcessLookupError:
                    pass

    def _start(self, ctx, queue, task: dict[str, Any]) -> None:
        process = ctx.Process(target=_worker_main, args=(task, queue), daemon=True,
                              name=f"compare-{task['slug']}-{task['stage']}")
        process.start()
        self._running[(task["slug"], task["stage"])] = _Running(process, task)
        self.states[task["slug"]].started = True
        self.events("start", task["slug"], task["stage"])

    def _poll(self, queue) -> None:
        try:
            kind, slug, stage, *payload = queue.get(timeout=POLL_S)
        except queue_module.Empty:
            kind = None
        if kind == "progress":
            self.events("progress", slug, stage, payload[0], payload[1])
        elif kind is not None:
            entry = self._running.pop((slug, stage), None)
            if entry is not None:
                entry.process.join()
            self._handle((slug, stage), kind, payload[0])
        for key, entry in list(self._running.items()):
            if entry.process.is_alive():
                continue
            entry.dead_polls += 1
            if entry.dead_polls > LOST_POLLS:  # died without a word (killed, out of memory)
                del self._running[key]
                code = entry.process.exitcode
                self._handle(key, "interrupted" if self.interrupts else "error",
                             {"message": f"worker process ended (exit code {code}) without a result"})

    def _execute(self, tasks: list[dict[str, Any]]) -> None:
        ctx = multiprocessing.get_context("spawn")
        queue = ctx.Queue()
        self._running: dict[tuple[str, str], _Running] = {}
        previous = {s: signal.signal(s, self._on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
        try:
            while tasks or self._running:
                while not self.interrupts and tasks and len(self._running) < self.jobs:
                    self._start(ctx, queue, tasks.pop(0))
                if self.interrupts:
                    tasks.clear()
                self._poll(queue)
        finally:
            for s, handler in previous.items():
                signal.signal(s, handler)

    # -- public
    def run(self) -> dict[str, Any]:
        """Run what is not finished yet and return the result (also in ``compare.json``)."""
        tasks = self._tasks()
        for state in self.states.values():
            self._finish(state)
        if tasks:
            self._execute(tasks)
        return self.result()

    def result(self) -> dict[str, Any]:
        """Rows in the variants' order (unfinished ones "pending"/"interrupted") and status."""
        rows = []
        for state in self.states.values():
            if state.row is not None:
                rows.append(state.row)
            else:
                touched = state.stages or state.started
                rows.append(pending_row(state.variant, "interrupted" if self.interrupts and touched
                                        else "pending"))
        statuses = {r["status"] for r in rows}
        status = ("interrupted" if self.interrupts else "complete" if statuses == {"complete"}
                  else "failed" if "failed" in statuses else "partial")
        out = {"status": status, "out_dir": str(self.out), "options": self.options.as_dict(),
               "variants": rows}
        write_json(self.out / SUMMARY_FILE, out)
        return out


def _stage_note(stage: str, result: dict[str, Any]) -> str:
    wall = sum(t.get("wall_s", 0.0) for t in result.get("timings_s", {}).values())
    if stage == "detailed":
        return f"{result.get('status')}, self-excited {result.get('self_excited')}, {wall:.0f} s"
    return f"{wall:.0f} s"


def run_compare(variants: Sequence[Variant], out: str | Path, options: CompareOptions | None = None,
                jobs: int = 2, resume: bool = False, events: Event | None = None,
                on_update: Callable[[dict[str, Any]], None] | None = None) -> dict[str, Any]:
    """Compare ``variants`` into ``out`` (:class:`Comparison`; module docstring)."""
    return Comparison(variants, Path(out), options or CompareOptions(), jobs, resume, events,
                      on_update).run()


__all__ = ["Comparison", "ProgressLog", "SUMMARY_FILE", "run_compare"]
