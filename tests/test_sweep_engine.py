"""The sweep engine on real Dask clusters, with the minimal model's linear analysis as the
point function (about a millisecond per point, so the engine's behaviour is what is tested):

- a 2-worker LocalCluster: every point computed once, each result the minimal model's own
  (Table 1's point: 48.36 Hz, +0.234 1/s; Routh-Hurwitz agrees with the eigenvalues), a
  re-run computes nothing;
- a scheduler and a worker started as real processes (``dask scheduler``, ``dask worker``),
  the ``trambogie sweep`` command connecting by address;
- ``trambogie sweep`` killed halfway (SIGKILL, and Ctrl-C = SIGINT) and run again: exactly
  the full table, no point stored twice, no worker process left behind;
- a point that raises is recorded with its message and is not fatal.
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import psutil
import pyarrow.parquet as pq
import pytest

from trambogie.minimal.linear import dominant_mode, linearise
from trambogie.minimal.params import load_minimal
from trambogie.params import MODELS_DIR
from trambogie.sweep import load_sweep, prepare, run_sweep
from trambogie.sweep.store import read_parts, stored_status

ROOT = Path(__file__).resolve().parents[1]
MINIMAL = MODELS_DIR / "minimal_baseline.toml"
ENV = {**os.environ, "PYTHONPATH": os.pathsep.join(
    [str(ROOT)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p])}


def sweep_file(tmp_path: Path, n_ca: int, n_k2: int, batch: int = 8, extra: str = "") -> Path:
    path = tmp_path / "minimal_map.toml"
    path.write_text(f"""
name = "minimal_map"
compute = "minimal_linear"
base = "{MINIMAL}"
batch_size = {batch}
{extra}
[axes.cA_scale]
start = 0.25
stop = 4.0
num = {n_ca}
scale = "log"
[axes.k2]
start = -0.0066
stop = -0.0033
num = {n_k2}
[derived]
cA = "cA_scale * 5.2e7"
""")
    return path


def table_rows(out: Path) -> list[dict]:
    return pq.read_table(out / "results.parquet").to_pylist()


def test_local_cluster_of_two_workers_computes_every_point_once(tmp_path):
    # 5 x 6 grid: cA_scale passes through 1 (0.25 * 4^(2/4)) and k2 through Table 1's -0.0033
    prepared = prepare(load_sweep(sweep_file(tmp_path, 5, 6, batch=4)))
    out = tmp_path / "out"
    outcome = run_sweep(prepared, out, workers=2)
    assert outcome.status == "completed" and outcome.computed == 30 and outcome.failed == 0
    rows = table_rows(out)
    assert [r["grid_index"] for r in rows] == list(range(30))
    assert len({r["key"] for r in rows}) == 30
    assert len({r["worker"] for r in rows}) == 2       # both worker processes took batches
    assert all(int(r["worker"].rsplit(":", 1)[1]) != os.getpid() for r in rows)
    base = load_minimal()
    for r in rows:
        expected = dominant_mode(linearise(load_minimal(None, [("cA", r["cA"]), ("k2", r["k2"])])))
        assert r["growth_rate_per_s"] == pytest.approx(expected.growth_rate_per_s, rel=1e-12)
        # Routh-Hurwitz (H3 > 0 with a_i > 0) against the eigenvalues: independent verdicts
        assert (r["stability"] == "stable") == (r["growth_rate_per_s"] < 0)
    table1 = [r for r in rows if math.isclose(r["cA"], base.cA) and math.isclose(r["k2"], base.k2)]
    assert len(table1) == 1
    # the README's baseline (Table 1, bilinear law): 48.36 Hz, +0.234 1/s
    assert table1[0]["frequency_hz"] == pytest.approx(48.36, abs=0.01)
    assert table1[0]["growth_rate_per_s"] == pytest.approx(0.234, abs=0.001)
    again = run_sweep(prepared, out, workers=2)
    assert again.computed == 0 and again.stored_before == 30 and again.status == "completed"
    assert table_rows(out) == rows


def test_failed_point_is_recorded_not_fatal(tmp_path):
    path = tmp_path / "bad.toml"
    # with k2 = -0.01 the bilinear law (16) falls below zero before the operating creepage
    # |sin 0.45| (it stays positive up to |sin 0.04|): only that point's computation, which
    # uses the law, fails (the check runs where the law is used, see MinimalParams)
    path.write_text(f"""
compute = "minimal_linear"
base = "{MINIMAL}"
[axes.gamma]
values = [-0.04, -0.45]
[set]
k2 = -0.01
""")
    out = tmp_path / "out"
    outcome = run_sweep(prepare(load_sweep(path)), out, workers=1)
    assert outcome.status == "completed" and outcome.failed == 1
    ok, bad = table_rows(out)
    assert ok["status"] == "ok" and ok["growth_rate_per_s"] is not None
    assert bad["status"] == "failed" and bad["growth_rate_per_s"] is None
    assert bad["message"].startswith("ParameterError: ") and "'k2' = -0.01" in bad["message"]
    assert "is negative" in bad["message"]
    assert run_sweep(prepare(load_sweep(path)), out, workers=1).computed == 0
    retried = run_sweep(prepare(load_sweep(path)), out, workers=1, retry_failed=True)
    assert retried.computed == 1 and retried.failed == 1


def _dask(*args: str) -> list[str]:
    exe = Path(sys.executable).with_name("dask")
    return [str(exe), *args] if exe.exists() else [sys.executable, "-m", "dask", *args]


def _wait_for(predicate, timeout: float, what: str):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.2)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def _stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def test_external_scheduler_and_worker_processes(tmp_path):
    info = tmp_path / "scheduler.json"
    scheduler = subprocess.Popen(
        _dask("scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
              "--scheduler-file", str(info)), env=ENV, stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL)
    worker = None
    try:
        _wait_for(lambda: info.exists() and info.stat().st_size > 0, 120, "the scheduler")
        address = json.loads(info.read_text())["address"]
        worker = subprocess.Popen(
            _dask("worker", address, "--nthreads", "1", "--nworkers", "1", "--no-dashboard"),
            env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        out = tmp_path / "out"
        result = subprocess.run(
            [sys.executable, "-m", "trambogie.cli", "sweep", str(sweep_file(tmp_path, 3, 4)),
             "--scheduler", address, "--out", str(out), "--json", "--no-figures"],
            env=ENV, capture_output=True, text=True, timeout=600)
        assert result.returncode == 0, result.stderr
        summary = json.loads(result.stdout)
        assert summary["status"] == "completed" and summary["computed"] == 12
        assert summary["workers"] == 1
        rows = table_rows(out)
        pids = {int(r["worker"].rsplit(":", 1)[1]) for r in rows}
        assert len(rows) == 12 and len(pids) == 1
        children = {p.pid for p in psutil.Process(worker.pid).children(recursive=True)}
        assert pids <= children | {worker.pid}          # computed by the `dask worker` process
        by_file = subprocess.run(                       # the scheduler file instead of the address
            [sys.executable, "-m", "trambogie.cli", "sweep", str(sweep_file(tmp_path, 3, 4)),
             "--scheduler", str(info), "--set", "dA=5000.0", "--out", str(out), "--json",
             "--no-figures"], env=ENV, capture_output=True, text=True, timeout=600)
        assert by_file.returncode == 0, by_file.stderr
        assert json.loads(by_file.stdout)["computed"] == 12   # dA changed: new keys
        bad = subprocess.run(
            [sys.executable, "-m", "trambogie.cli", "sweep", str(sweep_file(tmp_path, 3, 4)),
             "--scheduler", address, "--workers", "2", "--out", str(out)],
            env=ENV, capture_output=True, text=True, timeout=300)
        assert bad.returncode == 2 and "--workers applies to the local cluster" in bad.stderr
    finally:
        if worker is not None:
            _stop(worker)
        _stop(scheduler)


def _interrupted_run(tmp_path: Path, sig: int) -> tuple[Path, Path, int, set[int], str]:
    """Start ``trambogie sweep`` (1 worker, one point per task), send ``sig`` once some
    points are stored; return (sweep file, out dir, exit code, its processes, stderr)."""
    path = sweep_file(tmp_path, 20, 15, batch=1)           # 300 points, one task each
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "trambogie.cli", "sweep", str(path), "--workers", "1",
         "--out", str(out), "--no-figures"], env=ENV, stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, text=True)
    parts = out / "points"
    try:
        _wait_for(lambda: parts.is_dir() and len(list(parts.glob("part-*"))) >= 20, 300,
                  "20 stored points")
        family = {proc.pid} | {p.pid for p in psutil.Process(proc.pid).children(recursive=True)}
        proc.send_signal(sig)
        _, stderr = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    return path, out, proc.returncode, family, stderr


def _gone(pids: set[int]) -> bool:
    return not any(psutil.pid_exists(p) and psutil.Process(p).status() != psutil.STATUS_ZOMBIE
                   for p in pids)


def _resume_and_check(path: Path, out: Path) -> None:
    before = stored_status(out)
    assert 20 <= len(before) < 300, "the sweep was to be stopped halfway"
    prepared = prepare(load_sweep(path))
    outcome = run_sweep(prepared, out, workers=1)
    assert outcome.status == "completed"
    assert outcome.computed == 300 - len(before)       # only the missing points
    rows = table_rows(out)
    assert [r["key"] for r in rows] == list(prepared.keys)
    assert all(r["status"] == "ok" for r in rows)
    stored = read_parts(out).column("key").to_pylist()
    assert len(stored) == len(set(stored)) == 300        # no point stored (computed) twice


def test_sweep_killed_with_sigkill_resumes_to_the_full_table(tmp_path):
    path, out, code, family, _ = _interrupted_run(tmp_path, signal.SIGKILL)
    assert code == -signal.SIGKILL
    # the LocalCluster's worker processes follow their parent
    _wait_for(lambda: _gone(family), 60, "the killed sweep's worker processes to exit")
    _resume_and_check(path, out)


def test_sweep_interrupted_with_ctrl_c_keeps_what_finished(tmp_path):
    path, out, code, family, stderr = _interrupted_run(tmp_path, signal.SIGINT)
    assert code == 130, stderr
    assert "interrupted by the user (Ctrl-C)" in stderr and "run the same command" in stderr
    _wait_for(lambda: _gone(family), 60, "the sweep's worker processes to exit")
    statuses = set(stored_status(out).values())
    assert statuses == {"ok"}                            # the points in flight finished
    consolidated = table_rows(out)
    assert len(consolidated) == len(stored_status(out))  # results.parquet written on the way out
    _resume_and_check(path, out)


def test_table_reads_without_trambogie(tmp_path):
    """The results are a plain Parquet table: numpy arrays straight from pyarrow."""
    out = tmp_path / "out"
    run_sweep(prepare(load_sweep(sweep_file(tmp_path, 2, 2))), out, workers=1)
    table = pq.read_table(out / "results.parquet", columns=["cA", "k2", "growth_rate_per_s"])
    growth = table.column("growth_rate_per_s").to_numpy()
    assert growth.shape == (4,) and np.all(np.isfinite(growth))
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["kind"] == "minimal_linear" and len(manifest["keys"]) == 4


def test_local_workers_ignore_a_terminal_ctrl_c():
    """A Ctrl-C in a terminal reaches the whole process group: the LocalCluster's workers
    must survive it so that the points in flight finish (the client decides)."""
    from trambogie.sweep.engine import dask_client
    with dask_client(None, 1) as client:
        workers = [p.pid for p in psutil.Process().children(recursive=True)
                   if "spawn_main" in " ".join(p.cmdline())]
        assert len(workers) == 1
        os.kill(workers[0], signal.SIGINT)
        time.sleep(2.0)
        assert psutil.Process(workers[0]).status() != psutil.STATUS_ZOMBIE
        assert client.submit(abs, -3).result(timeout=60) == 3
        assert sum(client.nthreads().values()) == 1
