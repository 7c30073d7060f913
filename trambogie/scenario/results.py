"""Results writer of a detailed run: ``timeseries.npz``, ``summary.json``, scenario copy.

Layout and keys: ``docs/results-format.md``.  The model hands over one sample (a dict of
arrays without the time axis N) per output instant; :class:`ResultsWriter` stacks them
along a new first axis.  What it has is written

- when the run finishes, however it ends (:meth:`ResultsWriter.finish`: completed,
  interrupted, stopped by a guard, or failed), and
- every ``flush_interval`` seconds of wall time while it runs, so that a run killed
  without warning still leaves its earlier samples.

Files are written to a temporary name and renamed, so a reader never sees a half-written
file.  ``summary.json`` is written at the start with ``status = "running"``.
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from trambogie.jsonable import to_jsonable

STATUSES = ("running", "completed", "interrupted", "diverged", "derailed", "non_finite",
            "flange_climb", "error")


def _atomic_write(path: Path, write: Callable[[Path], None]) -> None:
    tmp = path.with_name(path.name + ".part")
    write(tmp)
    os.replace(tmp, path)


def write_json(path: Path, obj: Any) -> None:
    """Write ``obj`` as indented JSON (non-finite floats become null), atomically."""
    text = json.dumps(to_jsonable(obj), indent=2) + "\n"
    _atomic_write(path, lambda p: p.write_text(text))


class ResultsWriter:
    """Collect samples of a run and write them in the results format.

    Parameters
    ----------
    out_dir : results directory (created).
    static : arrays without time axis saved as they are (``body_names``, ``wheel_names``).
    keep : predicate on a sample key; samples' keys for which it is False are not saved.
    compressed : use ``numpy.savez_compressed``.
    flush_interval : wall-time seconds between intermediate writes of the npz (None: never).
    """

    def __init__(
        self,
        out_dir: str | Path,
        static: Mapping[str, Any] | None = None,
        keep: Callable[[str], bool] | None = None,
        compressed: bool = False,
        flush_interval: float | None = 60.0,
    ) -> None:
        self.out_dir = Path(out_dir)
        self.out_dir.mkdir(parents=True, exist_ok=True)
        # a previous run's time histories must not sit beside this run's summary
        self.timeseries_path.unlink(missing_ok=True)
        self.static: dict[str, Any] = dict(static or {})
        self.keep = keep or (lambda key: True)
        self.compressed = compressed
        self.flush_interval = flush_interval
        self._columns: dict[str, list[np.ndarray]] = {}
        self._n = 0
        self._last_t: float | None = None
        self.repeated = 0
        self._last_flush = time.monotonic()

    @property
    def timeseries_path(self) -> Path:
        return self.out_dir / "timeseries.npz"

    @property
    def summary_path(self) -> Path:
        return self.out_dir / "summary.json"

    def __len__(self) -> int:
        return self._n

    def add(self, sample: Mapping[str, Any]) -> bool:
        """Append one sample; every sample must carry the keys of the first.

        Times must increase; a sample at exactly the previous sample's time (Exudyn calls a
        post-step function once more at the start) is skipped and counted in
        :attr:`repeated`.  Returns whether the sample was stored.
        """
        t = float(sample["t"]) if "t" in sample else None
        if t is not None and self._last_t is not None:
            if t == self._last_t:
                self.repeated += 1
                return False
            if t < self._last_t:
                raise ValueError(f"sample time {t} s is before the previous one {self._last_t} s")
        self._last_t = t
        if not self._columns:
            self._columns = {k: [] for k in sample if self.keep(k)}
        elif len(sample) < len(self._columns) or any(k not in sample for k in self._columns):
            missing = sorted(k for k in self._columns if k not in sample)
            raise ValueError(f"sample {self._n} lacks keys {missing}")
        for key, column in self._columns.items():
            column.append(np.array(sample[key], copy=True))
        self._n += 1
        if (self.flush_interval is not None
                and time.monotonic() - self._last_flush > self.flush_interval):
            self.write_timeseries()
        return True

    def arrays(self) -> dict[str, np.ndarray]:
        """Stacked arrays (N, ...) of every saved key plus the static arrays."""
        out = {k: np.asarray(v) for k, v in self.static.items()}
        for key, column in self._columns.items():
            out[key] = np.stack(column) if column else np.empty((0,))
        return out

    def write_timeseries(self) -> None:
        """Write ``timeseries.npz`` with all samples collected so far."""
        arrays = self.arrays()
        save = np.savez_compressed if self.compressed else np.savez
        # np.savez appends ".npz" to names without it: write to a ".part.npz" file.
        tmp = self.timeseries_path.with_name("timeseries.part.npz")
        save(tmp, **arrays)
        os.replace(tmp, self.timeseries_path)
        self._last_flush = time.monotonic()

    def write_summary(self, summary: Mapping[str, Any]) -> None:
        status = summary.get("status")
        if status not in STATUSES:
            raise ValueError(f"summary status must be one of {STATUSES}, got {status!r}")
        write_json(self.summary_path, summary)

    def write_text(self, name: str, text: str) -> Path:
        """Write a text file (e.g. the resolved scenario) into the results directory."""
        path = self.out_dir / name
        _atomic_write(path, lambda p: p.write_text(text))
        return path

    def finish(self, summary: Mapping[str, Any]) -> None:
        """Write everything collected and the final summary."""
        self.write_timeseries()
        self.write_summary(summary)
