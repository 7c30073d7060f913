"""The results store of a sweep: a directory of Parquet part files, one row per point.

Layout of ``OUT/`` (``trambogie sweep SWEEP.toml --out OUT``)::

    manifest.json         the resolved sweep definition, code version, last run's figures
    points/part-*.parquet one file per finished task (batch of points), written as each
                          task finishes: written to a hidden temporary file and renamed,
                          so a part file is complete or absent, whatever kills the process
    results.parquet       the points of the current sweep definition, one row each, in
                          grid order (rewritten at the end of every run from the parts)
    .lock                 held (``fcntl.flock``) while a sweep writes here

Row columns: ``key`` (hash of the resolved parameters, the base, the kind's options and
the code version, :func:`point_key`), ``grid_index``, the parameter columns, the point
function's outputs, ``status`` ("ok" | "failed": the point function raised, deterministic
| "lost": its worker died), ``message`` (why it failed, one line), ``wall_time_s``,
``cpu_time_s`` (process CPU time of the point on its worker), ``worker``, ``code_version``,
``run_id`` (one per ``trambogie sweep`` invocation) and ``finished_at`` (Unix time [s]).

A key stored with status "ok" or "failed" is not computed again (``--retry-failed``
recomputes "failed"); "lost" is always retried.  When a key was stored more than once (a
retried point) the latest row counts.  Read the table without trambogie:
``pyarrow.parquet.read_table("OUT/results.parquet")`` (or ``pandas.read_parquet``).
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import os
import time
import uuid
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from trambogie.errors import UserError

OK, FAILED, LOST = "ok", "failed", "lost"
STATUSES = (OK, FAILED, LOST)
BOOKKEEPING = ("key", "grid_index", "status", "message", "wall_time_s", "cpu_time_s", "worker",
               "code_version", "run_id", "finished_at")
PARTS = "points"
RESULTS = "results.parquet"
MANIFEST = "manifest.json"


def _canonical(obj: Any) -> Any:
    """JSON-stable form: floats by repr (exact), tuples as lists, keys sorted by json."""
    if isinstance(obj, dict):
        return {str(k): _canonical(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_canonical(v) for v in obj]
    if isinstance(obj, float):
        return repr(obj)
    return obj


def point_key(kind: str, base: dict[str, Any], options: dict[str, Any],
              params: dict[str, Any], code_version: str) -> str:
    """Hash [hex, 24 digits] of everything a point's outputs depend on."""
    blob = json.dumps(_canonical({"kind": kind, "base": base, "options": options,
                                  "params": params, "code": code_version}),
                      sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(blob.encode()).hexdigest()[:24]


class Store:
    """The results directory of one sweep, locked while open (``with Store(dir) as s``)."""

    def __init__(self, out_dir: str | Path) -> None:
        self.dir = Path(out_dir)
        self.parts = self.dir / PARTS
        self._lock_fh = None

    def __enter__(self) -> Store:
        self.parts.mkdir(parents=True, exist_ok=True)
        self._lock_fh = open(self.dir / ".lock", "a+")  # noqa: SIM115 - held until __exit__
        try:
            fcntl.flock(self._lock_fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self._lock_fh.close()
            self._lock_fh = None
            raise UserError(f"sweep: {self.dir} is in use by another running sweep "
                            "(its .lock is held); wait for it or use another --out") from None
        for tmp in self.parts.glob(".tmp-*"):  # left by a process killed while writing
            tmp.unlink(missing_ok=True)
        return self

    def __exit__(self, *exc) -> None:
        if self._lock_fh is not None:
            fcntl.flock(self._lock_fh, fcntl.LOCK_UN)
            self._lock_fh.close()
            self._lock_fh = None

    # ---- writing ------------------------------------------------------------------------
    def append(self, rows: Sequence[dict[str, Any]]) -> Path | None:
        """Write ``rows`` as one new part file (atomic: temporary file, then rename)."""
        if not rows:
            return None
        table = pa.Table.from_pylist(list(rows))
        name = f"part-{time.time_ns():020d}-{uuid.uuid4().hex[:8]}.parquet"
        tmp = self.parts / f".tmp-{name}"
        pq.write_table(table, tmp)
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        final = self.parts / name
        os.replace(tmp, final)
        return final

    def write_manifest(self, manifest: dict[str, Any]) -> None:
        tmp = self.dir / f".{MANIFEST}.tmp"
        tmp.write_text(json.dumps(manifest, indent=2, default=str) + "\n")
        os.replace(tmp, self.dir / MANIFEST)

    def consolidate(self, keys: Sequence[str]) -> pa.Table:
        """``results.parquet``: the latest stored row of each of ``keys``, in their order
        (``grid_index`` = position in ``keys``); keys not stored yet are left out."""
        latest = latest_rows(read_parts(self.dir))
        order = {k: i for i, k in enumerate(keys)}
        rows = []
        for row in latest.values():
            if row["key"] in order:
                row = dict(row)
                row["grid_index"] = order[row["key"]]
                rows.append(row)
        rows.sort(key=lambda r: r["grid_index"])
        table = pa.Table.from_pylist(rows) if rows else pa.table({"key": pa.array([], pa.string())})
        tmp = self.dir / f".{RESULTS}.tmp"
        pq.write_table(table, tmp)
        os.replace(tmp, self.dir / RESULTS)
        return table


# ---- reading --------------------------------------------------------------------------
def read_parts(out_dir: str | Path) -> pa.Table | None:
    """All part files of a store as one table (None if there are none)."""
    files = sorted((Path(out_dir) / PARTS).glob("part-*.parquet"))
    if not files:
        return None
    tables = [pq.read_table(f) for f in files]
    return pa.concat_tables(tables, promote_options="permissive")


def latest_rows(table: pa.Table | None) -> dict[str, dict[str, Any]]:
    """{key: row} keeping each key's most recently finished row."""
    if table is None:
        return {}
    out: dict[str, dict[str, Any]] = {}
    for row in table.to_pylist():
        old = out.get(row["key"])
        if old is None or (row.get("finished_at") or 0) >= (old.get("finished_at") or 0):
            out[row["key"]] = row
    return out


def stored_status(out_dir: str | Path) -> dict[str, str]:
    """{key: status} of the latest row of every stored key."""
    table = read_parts(out_dir)
    if table is None:
        return {}
    keys = table.column("key").to_pylist()
    status = table.column("status").to_pylist()
    done = table.column("finished_at").to_pylist()
    out: dict[str, tuple[float, str]] = {}
    for k, s, t in zip(keys, status, done, strict=True):
        if k not in out or (t or 0) >= out[k][0]:
            out[k] = (t or 0, s)
    return {k: s for k, (_, s) in out.items()}


def needs_computing(status: str | None, retry_failed: bool) -> bool:
    """Whether a key with this stored status is (re)computed."""
    return status is None or status == LOST or (status == FAILED and retry_failed)


def read_results(out_dir: str | Path) -> tuple[dict[str, Any], pa.Table]:
    """(manifest, results table) of a sweep directory, for figures and users."""
    out_dir = Path(out_dir)
    manifest_path, results_path = out_dir / MANIFEST, out_dir / RESULTS
    if not manifest_path.is_file() or not results_path.is_file():
        raise UserError(f"{out_dir}: not a sweep results directory (no {MANIFEST} and "
                        f"{RESULTS}; run `trambogie sweep SWEEP.toml --out {out_dir}` first)")
    return json.loads(manifest_path.read_text()), pq.read_table(results_path)


def columns(table: pa.Table, names: Iterable[str]) -> dict[str, list]:
    """Selected columns as Python lists (missing ones as lists of None)."""
    n = table.num_rows
    return {name: (table.column(name).to_pylist() if name in table.column_names else [None] * n)
            for name in names}
