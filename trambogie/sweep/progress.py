"""One-line progress bar of a sweep on a terminal: points done/failed, workers, ETA."""

from __future__ import annotations

import math
import sys
import time
from typing import TextIO


def _duration(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "?"
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


class SweepProgress:
    """Draws ``[####....] done/total points (failed) | workers | s/point | ETA`` on a tty.

    ``total`` counts the points to compute in this run (stored ones are shown as
    ``stored``); the rate is this run's: completed points over wall time since the cluster
    was up (:meth:`start`).  Silent when ``stream`` is not a terminal.
    """

    def __init__(self, total: int, skipped: int, stream: TextIO | None = None,
                 width: int = 28, min_interval: float = 0.5) -> None:
        self.total, self.skipped, self.width = total, skipped, width
        self.stream = sys.stderr if stream is None else stream
        self.enabled = bool(getattr(self.stream, "isatty", lambda: False)())
        self.min_interval = min_interval
        self.done = self.failed = 0
        self.workers = 0
        self.note = ""
        self._start = time.monotonic()
        self._last = -math.inf

    def start(self) -> None:
        """The cluster is up: the rate and ETA count from now."""
        self._start = time.monotonic()
        self.draw(force=True)

    def update(self, done: int = 0, failed: int = 0, workers: int | None = None) -> None:
        self.done += done
        self.failed += failed
        if workers is not None:
            self.workers = workers
        self.draw(force=bool(done))

    def eta(self) -> float:
        elapsed = time.monotonic() - self._start
        if self.done == 0:
            return math.inf
        return (self.total - self.done) * elapsed / self.done

    def draw(self, force: bool = False) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if not force and now - self._last < self.min_interval:
            return
        self._last = now
        frac = self.done / self.total if self.total else 1.0
        fill = int(round(frac * self.width))
        per_point = (now - self._start) / self.done if self.done else math.nan
        rate = f"{per_point:.2f} s/point" if math.isfinite(per_point) else "- s/point"
        text = (f"\r[{'#' * fill}{'.' * (self.width - fill)}] {self.done}/{self.total} points"
                f" ({self.failed} failed{f', {self.skipped} stored' if self.skipped else ''})"
                f" | {self.workers} workers | {rate} | ETA {_duration(self.eta())}"
                f"{'  ' + self.note if self.note else ''}")
        self.stream.write(text + "\x1b[K")
        self.stream.flush()

    def close(self) -> None:
        if self.enabled:
            self.draw(force=True)
            self.stream.write("\n")
            self.stream.flush()
