"""Results writer: round trip of the results format, partial writes, summary JSON."""

from __future__ import annotations

import io
import json
import math

import numpy as np
import pytest

from trambogie.scenario.results import ResultsWriter
from trambogie.scenario.runner import ProgressBar

WHEELS = ["bogie1.axle1.left", "bogie1.axle1.right", "bogie1.axle2.left", "bogie1.axle2.right"]


def _sample(i: int) -> dict[str, np.ndarray]:
    """One instant with the shapes of docs/results-format.md (K = 3 slots, M = 5 nodes)."""
    t = 1e-3 * i
    out = {"t": t, "step": 10 * i, "track_s": 4.0 * t, "yRc_dot": math.sin(300 * t),
           "aoa.bogie1.axle1": -0.04, "aoa.bogie1.axle2": 0.01,
           "body.bogie1.frame.position": np.array([4.0 * t, 0.0, 0.6]),
           "body.bogie1.frame.rotation": np.eye(3),
           "axle.bogie1.axle1.centreline": np.full((5, 3), t),
           "axle.bogie1.axle1.bending": 1e-4 * t}
    for k, wheel in enumerate(WHEELS):
        out[f"contact.{wheel}.active"] = np.array([True, k == 1, False])
        out[f"contact.{wheel}.normal_force"] = np.array([35e3 + i, 0.0, 0.0])
        out[f"contact.{wheel}.creepage"] = np.full((3, 3), 1e-3 * i)
    return out


def test_round_trip_shapes_and_values(tmp_path):
    w = ResultsWriter(tmp_path / "r", static={"body_names": ["bogie1.frame"], "wheel_names": WHEELS},
                      flush_interval=None)
    samples = [_sample(i) for i in range(7)]
    for s in samples:
        w.add(s)
    # the writer copies: changing the caller's arrays afterwards must not alter the record
    samples[0]["body.bogie1.frame.position"][0] = 99.0
    w.finish({"status": "completed", "message": "", "value": np.float64(1.5),
              "bad": float("nan"), "flag": np.bool_(True)})
    data = np.load(w.timeseries_path)
    assert data["t"].shape == (7,)
    assert data["t"] == pytest.approx(1e-3 * np.arange(7))
    assert data["body.bogie1.frame.rotation"].shape == (7, 3, 3)
    assert data["axle.bogie1.axle1.centreline"].shape == (7, 5, 3)
    assert data["contact.bogie1.axle1.right.active"].dtype == bool
    assert data["contact.bogie1.axle1.right.active"][:, 1].all()
    assert data["contact.bogie1.axle2.left.creepage"].shape == (7, 3, 3)
    assert data["body.bogie1.frame.position"][0, 0] == 0.0
    assert list(data["wheel_names"]) == WHEELS
    summary = json.loads(w.summary_path.read_text())
    assert summary == {"status": "completed", "message": "", "value": 1.5, "bad": None,
                       "flag": True}
    assert not list(w.out_dir.glob("*.part*"))  # temporary files renamed away


def test_keep_predicate_drops_keys(tmp_path):
    w = ResultsWriter(tmp_path, keep=lambda k: not k.startswith("body."), flush_interval=None)
    w.add(_sample(0))
    w.write_timeseries()
    keys = set(np.load(w.timeseries_path).files)
    assert "t" in keys and not any(k.startswith("body.") for k in keys)


def test_partial_results_are_on_disk_before_finish(tmp_path):
    # flush_interval = 0: every sample rewrites the npz, so a run killed at any point
    # leaves all samples so far; finish() then records how it ended.
    w = ResultsWriter(tmp_path, flush_interval=0.0)
    for i in range(4):
        w.add(_sample(i))
        assert np.load(w.timeseries_path)["t"].size == i + 1
    w.finish({"status": "interrupted", "message": "interrupted by the user (Ctrl-C)"})
    assert json.loads(w.summary_path.read_text())["status"] == "interrupted"
    assert np.load(w.timeseries_path)["t"].size == 4


def test_inconsistent_samples_and_bad_status_are_rejected(tmp_path):
    w = ResultsWriter(tmp_path, flush_interval=None)
    w.add(_sample(0))
    broken = _sample(1)
    del broken["yRc_dot"]
    with pytest.raises(ValueError, match="lacks keys \\['yRc_dot'\\]"):
        w.add(broken)
    with pytest.raises(ValueError, match="status"):
        w.write_summary({"status": "fine"})


def test_empty_run_writes_valid_files(tmp_path):
    w = ResultsWriter(tmp_path, static={"wheel_names": WHEELS}, flush_interval=None)
    w.finish({"status": "diverged", "message": "Newton failed at t = 0"})
    assert list(np.load(w.timeseries_path)["wheel_names"]) == WHEELS
    assert json.loads(w.summary_path.read_text())["status"] == "diverged"


def test_repeated_instant_is_stored_once_and_time_must_increase(tmp_path):
    w = ResultsWriter(tmp_path, flush_interval=None)
    w.add(_sample(0))
    w.add(_sample(0))  # the same instant again (Exudyn's extra post-step call at t = 0)
    w.add(_sample(1))
    assert len(w) == 2 and w.repeated == 1
    with pytest.raises(ValueError, match="before the previous"):
        w.add(_sample(0))


def test_previous_runs_timeseries_is_removed(tmp_path):
    w = ResultsWriter(tmp_path, flush_interval=None)
    w.add(_sample(0))
    w.write_timeseries()
    ResultsWriter(tmp_path)
    assert not (tmp_path / "timeseries.npz").exists()


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_bar_only_on_a_terminal():
    tty, pipe = _Tty(), io.StringIO()
    for stream in (tty, pipe):
        bar = ProgressBar(2.0, stream=stream, min_interval=0.0)
        bar(0.0)
        bar(1.0)
        bar(2.0)
        bar.close()
    assert pipe.getvalue() == ""
    text = tty.getvalue()
    assert text.count("\r") == 3 and text.endswith("\n")
    assert "2.000/2 s" in text and "#" * 30 in text
