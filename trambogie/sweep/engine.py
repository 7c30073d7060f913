"""The sweep engine: the points of a sweep file computed on Dask distributed.

:func:`prepare` loads a sweep file (:mod:`.spec`), checks every point on the client (a bad
value fails before any work is sent) and gives each point its key (:func:`.store.point_key`).
:func:`run_sweep` computes the points not yet stored (:mod:`.store`) on

- a ``LocalCluster`` of process workers with one thread each (``workers`` of them; Exudyn
  and numba are never shared between threads), started with SIGINT ignored so that a
  Ctrl-C in the terminal reaches only this process; or
- an existing scheduler (``scheduler = "tcp://host:8786"``, or the JSON file written by
  ``dask scheduler --scheduler-file FILE``) with whatever workers it has (``dask worker``,
  dask-jobqueue on a batch system); they must import the same trambogie, and the results
  directory must be on a file system they share only for ``time_check`` (its run
  directories are written by the workers; every other output goes through the client).

Points travel in batches (``batch_size``, one task each); at most as many tasks are in
flight as the cluster has threads, so the scheduler never holds a queue that an interrupt
would have to cancel.  Every finished task is written at once as one Parquet part file:
whatever stops the client - Ctrl-C, SIGTERM, SIGKILL, a lost network - the finished points
are kept and the next run with the same file and directory computes only the rest.  The
first Ctrl-C (or SIGTERM) stops submitting and waits for the tasks in flight (their points
are stored); a second one stops at once.  An exception in a point function is recorded
with the point ("failed", with its message); a worker that dies takes its batch with it
("lost", retried by the next run).
"""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import socket
import time
import traceback
import uuid
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from trambogie.errors import UserError
from trambogie.params import ParameterError
from trambogie.sweep.kinds import PointKind, build_options, get_kind, options_record
from trambogie.sweep.progress import SweepProgress
from trambogie.sweep.spec import SweepSpec
from trambogie.sweep.store import (
    BOOKKEEPING,
    FAILED,
    LOST,
    OK,
    Store,
    needs_computing,
    point_key,
    stored_status,
)
from trambogie.sweep.version import code_version

INTERRUPTED, COMPLETED = "interrupted", "completed"
RUNS_DIR = "runs"  # per-point artefacts (time_check's run directories)
POLL_S = 0.5


@dataclass(frozen=True)
class Prepared:
    """A sweep ready to run: its kind and options, and every point with its key."""

    spec: SweepSpec
    kind: PointKind
    options: Any
    passed: tuple[str, ...]      # parameter names handed to the base
    keys: tuple[str, ...]
    params: tuple[dict[str, Any], ...]
    code_version: str


def prepare(spec: SweepSpec, check_points: bool = True) -> Prepared:
    """Resolve the kind, options and keys of ``spec``; check each point (ParameterError)."""
    where = str(spec.path)
    kind = get_kind(spec.compute, where)
    options = build_options(kind, spec.options, where)
    used = spec.expression_names
    passed = []
    for name in spec.names:
        if kind.knows(name):
            passed.append(name)
        elif name not in used:
            raise ParameterError(f"{where}: {name!r} is not a parameter of the base "
                                 f"{spec.base.name} ({spec.compute}) and no [derived] "
                                 "expression or 'where' uses it")
    points = spec.points()
    if not points:
        raise ParameterError(f"{where}: no point left (the 'where' condition rejects all)")
    fixed = {k: v for k, v in spec.fixed.items() if k in passed}
    try:
        base = kind.base_record(spec.base, fixed, options)
    except ParameterError as exc:
        raise ParameterError(f"{where}: [set]: {exc}") from None
    version = code_version()
    opts = options_record(options)
    keys, params = [], []
    for point in points:
        values = {k: point.params[k] for k in passed}
        if check_points:
            try:
                kind.check(spec.base, values, options)
            except ParameterError as exc:
                raise ParameterError(f"{where}: point {point.index} "
                                     f"({_describe(point.params)}): {exc}") from None
        keys.append(point_key(kind.name, base, opts, values, version))
        params.append(point.params)
    if len(set(keys)) != len(keys):
        raise ParameterError(f"{where}: two points resolve to the same parameters (an axis "
                             "or derived value repeats)")
    return Prepared(spec, kind, options, tuple(passed), tuple(keys), tuple(params), version)


def _describe(params: dict[str, Any]) -> str:
    return ", ".join(f"{k} = {v:.6g}" if isinstance(v, float) else f"{k} = {v!r}"
                     for k, v in params.items())


# ---- worker side ------------------------------------------------------------------------
def _one_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0] if text else ''}".rstrip(": ")


def compute_batch(kind_name: str, base: str, options: Any, passed: Sequence[str],
                  items: Sequence[tuple[str, int, dict[str, Any]]], runs_dir: str,
                  version: str, run_id: str) -> list[dict[str, Any]]:
    """Compute a batch of points on a worker; never raises for a failing point."""
    kind = get_kind(kind_name)
    worker = f"{socket.gethostname()}:{os.getpid()}"
    rows = []
    for key, index, params in items:
        wall, cpu = time.perf_counter(), time.process_time()
        status, message, outputs = OK, "", {}
        try:
            values = {k: params[k] for k in passed}
            artefacts = Path(runs_dir) / key
            outputs = kind.compute(Path(base), values, options, artefacts)
            clash = set(outputs) & (set(params) | set(BOOKKEEPING))
            if clash:
                raise RuntimeError(f"point function {kind_name} returned {sorted(clash)[0]!r}, "
                                   "the name of a parameter or bookkeeping column")
        except Exception as exc:  # noqa: BLE001 - recorded with the point, not fatal
            status, message, outputs = FAILED, _one_line(exc), {}
            logging.getLogger("trambogie.sweep").debug("point %s failed:\n%s", key,
                                                       traceback.format_exc())
        rows.append({"key": key, "grid_index": index, **params, **outputs, "status": status,
                     "message": message, "wall_time_s": time.perf_counter() - wall,
                     "cpu_time_s": time.process_time() - cpu, "worker": worker,
                     "code_version": version, "run_id": run_id, "finished_at": time.time()})
    return rows


def lost_rows(items: Sequence[tuple[str, int, dict[str, Any]]], message: str, version: str,
              run_id: str) -> list[dict[str, Any]]:
    """Rows of a batch whose task did not return (its worker died)."""
    return [{"key": key, "grid_index": index, **params, "status": LOST, "message": message,
             "wall_time_s": None, "cpu_time_s": None, "worker": None, "code_version": version,
             "run_id": run_id, "finished_at": time.time()} for key, index, params in items]


# ---- the cluster --------------------------------------------------------------------------
@contextlib.contextmanager
def _sigint_ignored():
    """SIGINT ignored while local workers are spawned: a child started so keeps it
    ignored (Python installs its KeyboardInterrupt handler only over the default), so a
    Ctrl-C in the terminal does not kill the points in flight."""
    try:
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:  # not the main thread
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


@contextlib.contextmanager
def dask_client(scheduler: str | None, workers: int | None):
    """A ``distributed.Client``: to ``scheduler`` or to a new LocalCluster of ``workers``
    process workers with one thread each."""
    from distributed import Client, LocalCluster
    _check_cluster_options(scheduler, workers)
    if scheduler is not None:
        by_file = Path(scheduler).is_file()  # a scheduler file (dask scheduler --scheduler-file)
        try:
            client = (Client(scheduler_file=scheduler, timeout="20s") if by_file
                      else Client(scheduler, timeout="20s"))
        except (OSError, TimeoutError) as exc:
            raise UserError(f"sweep: cannot connect to the scheduler {scheduler}: "
                            f"{_one_line(exc)}") from None
        try:
            yield client
        finally:
            client.close(timeout=10)
        return
    n = workers or os.cpu_count() or 1
    with _sigint_ignored():
        # ":0": the scheduler's HTTP server on a free port (8787 may be taken by another)
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               dashboard_address=":0", silence_logs=logging.ERROR)
    client = Client(cluster)
    try:
        yield client
    finally:
        with contextlib.suppress(Exception):
            client.close(timeout=10)
        with contextlib.suppress(Exception):
            cluster.close(timeout=10)


def _check_cluster_options(scheduler: str | None, workers: int | None) -> None:
    if scheduler is not None and workers is not None:
        raise UserError("sweep: --workers applies to the local cluster; the workers of "
                        f"{scheduler} are started with `dask worker {scheduler}`")
    if workers is not None and workers < 1:
        raise UserError(f"sweep: --workers {workers}: need at least 1")


def _threads(client) -> int:
    try:
        return int(sum(client.nthreads().values()))
    except Exception:  # noqa: BLE001 - scheduler busy or reconnecting: keep going with one
        return 0


# ---- the run ------------------------------------------------------------------------------
@dataclass
class SweepOutcome:
    """What a run did: counts, timings, where the results are."""

    status: str
    message: str
    out_dir: Path
    points: int
    stored_before: int
    computed: int = 0
    failed: int = 0
    lost: int = 0
    wall_time_s: float = 0.0
    point_cpu_time_s: float = 0.0
    point_wall_time_s: float = 0.0
    workers: int = 0
    run_id: str = ""
    remaining: int = 0
    failures: list[dict[str, Any]] = field(default_factory=list)

    def as_dict(self) -> dict[str, Any]:
        n = max(self.computed, 1)
        return {"status": self.status, "message": self.message, "out_dir": str(self.out_dir),
                "results": str(self.out_dir / "results.parquet"), "points": self.points,
                "stored_before": self.stored_before, "computed": self.computed,
                "failed": self.failed, "lost": self.lost, "remaining": self.remaining,
                "wall_time_s": self.wall_time_s, "point_cpu_time_s": self.point_cpu_time_s,
                "point_wall_time_s": self.point_wall_time_s,
                "cpu_time_per_point_s": self.point_cpu_time_s / n if self.computed else None,
                "workers": self.workers, "run_id": self.run_id,
                "failures": self.failures[:20]}


def _batches(items: list, size: int) -> list[list]:
    return [items[i:i + size] for i in range(0, len(items), size)]


def run_sweep(prepared: Prepared, out_dir: str | Path, scheduler: str | None = None,
              workers: int | None = None, retry_failed: bool = False,
              batch_size: int | None = None, progress_stream=None,
              on_rows: Callable[[list[dict[str, Any]]], None] | None = None) -> SweepOutcome:
    """Compute the points of ``prepared`` not stored in ``out_dir`` (module docstring)."""
    from trambogie.scenario.runner import _Interrupt
    _check_cluster_options(scheduler, workers)
    spec = prepared.spec
    run_id = uuid.uuid4().hex[:12]
    out = Path(out_dir)
    size = batch_size or spec.batch_size or prepared.kind.batch_size
    started = time.perf_counter()
    with Store(out) as store:
        store.write_manifest(_manifest(prepared, run_id))
        status = stored_status(out)
        todo = [(k, i, p) for i, (k, p) in enumerate(zip(prepared.keys, prepared.params,
                                                         strict=True))
                if needs_computing(status.get(k), retry_failed)]
        outcome = SweepOutcome(COMPLETED, "", out, len(prepared.keys),
                               len(prepared.keys) - len(todo), run_id=run_id)
        queue = deque(_batches(todo, size))
        progress = SweepProgress(len(todo), outcome.stored_before, progress_stream)
        if queue:
            _compute(prepared, store, queue, scheduler, workers, outcome, progress,
                     str(out.resolve() / RUNS_DIR), run_id, _Interrupt, on_rows)
        progress.close()
        store.consolidate(prepared.keys)
    outcome.wall_time_s = time.perf_counter() - started
    after = stored_status(out)
    outcome.remaining = sum(1 for k in prepared.keys if needs_computing(after.get(k), retry_failed))
    if outcome.status == INTERRUPTED:
        outcome.message += (f"; {len(prepared.keys) - outcome.remaining} of "
                            f"{len(prepared.keys)} points stored, run the same command to "
                            "compute the rest")
    return outcome


def _compute(prepared: Prepared, store: Store, queue: deque, scheduler, workers, outcome,
             progress: SweepProgress, runs_dir: str, run_id: str, interrupt_cls,
             on_rows) -> None:
    """The submit/collect loop (module docstring)."""
    from distributed import wait
    spec = prepared.spec
    args = (prepared.kind.name, str(spec.base), prepared.options, prepared.passed)
    in_flight: dict[Any, list] = {}
    with interrupt_cls() as interrupt, dask_client(scheduler, workers) as client:
        progress.start()
        try:
            while queue or in_flight:
                threads = _threads(client)
                outcome.workers = max(outcome.workers, len(client.nthreads() or {}))
                if interrupt.requested and queue:
                    progress.note = "stopping: finishing the points in flight (Ctrl-C again: now)"
                    queue.clear()
                while queue and len(in_flight) < max(1, threads):
                    batch = queue.popleft()
                    fut = client.submit(compute_batch, *args, batch, runs_dir,
                                        prepared.code_version, run_id,
                                        key=f"trambogie-sweep-{batch[0][0]}-{run_id}",
                                        retries=0)
                    in_flight[fut] = batch
                if not in_flight:
                    break
                try:
                    done, _ = wait(list(in_flight), timeout=POLL_S, return_when="FIRST_COMPLETED")
                except TimeoutError:  # nothing finished within POLL_S
                    done = ()
                for fut in done:
                    rows = _collect(fut, in_flight.pop(fut), prepared, run_id)
                    store.append(rows)
                    _count(outcome, rows)
                    if on_rows is not None:
                        on_rows(rows)
                    progress.update(done=len(rows),
                                    failed=sum(r["status"] != OK for r in rows),
                                    workers=len(client.nthreads() or {}))
                progress.draw()
        except KeyboardInterrupt:
            outcome.status = INTERRUPTED
            outcome.message = interrupt.message + ", stopped at once"
            return
        if interrupt.requested:
            outcome.status = INTERRUPTED
            outcome.message = interrupt.message


def _collect(fut, batch: list, prepared: Prepared, run_id: str) -> list[dict[str, Any]]:
    try:
        return fut.result()
    except Exception as exc:  # noqa: BLE001 - the worker died or the task was lost
        return lost_rows(batch, f"task lost: {_one_line(exc)}", prepared.code_version, run_id)


def _count(outcome: SweepOutcome, rows: list[dict[str, Any]]) -> None:
    for row in rows:
        outcome.computed += 1
        if row["status"] == FAILED:
            outcome.failed += 1
        elif row["status"] == LOST:
            outcome.lost += 1
        if row["status"] != OK and len(outcome.failures) < 100:
            outcome.failures.append({"grid_index": row["grid_index"], "key": row["key"],
                                     "status": row["status"], "message": row["message"]})
        if row.get("cpu_time_s") is not None:
            outcome.point_cpu_time_s += row["cpu_time_s"]
            outcome.point_wall_time_s += row["wall_time_s"]


def _manifest(prepared: Prepared, run_id: str) -> dict[str, Any]:
    spec = prepared.spec
    return {"sweep": spec.as_dict(), "kind": prepared.kind.name,
            "options": options_record(prepared.options), "passed": list(prepared.passed),
            "code_version": prepared.code_version, "points": len(prepared.keys),
            "keys": list(prepared.keys), "last_run_id": run_id,
            "written_at": time.time()}


__all__ = ["prepare", "run_sweep", "compute_batch", "SweepOutcome", "Prepared", "dask_client"]
