"""The runner on the real bogie model: a stopped or interrupted run keeps what it saved.

Short runs on the straight (a few output samples after the static equilibrium), so the
cost is the model's build and static solution (a few seconds).
"""

from __future__ import annotations

import json
import signal

import numpy as np
import pytest

from trambogie.resources import shipped_file
from trambogie.scenario import load_scenario
from trambogie.scenario.runner import run_scenario

SCENARIO = shipped_file("scenarios", "curve_entry_r25_4ms")

model_module = pytest.importorskip("trambogie.bogie.model")


def _stop_after(n: int, how: str):
    count = {"n": 0}

    def on_sample(sample):
        count["n"] += 1
        if count["n"] == n:
            if how == "sigint":
                signal.raise_signal(signal.SIGINT)  # what Ctrl-C delivers
            else:
                raise model_module.StopRun("derailed", "test guard")
    return on_sample


@pytest.mark.parametrize("how, status", [("sigint", "interrupted"), ("guard", "derailed")])
def test_stopped_run_keeps_partial_results(tmp_path, how, status):
    sc = load_scenario(SCENARIO)
    out = run_scenario(sc, tmp_path / "run", on_sample=_stop_after(4, how),
                       flush_interval=None)
    assert out.status == status and not out.ok
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["status"] == status
    data = np.load(tmp_path / "run" / "timeseries.npz")
    # the sample during which the stop was requested is stored, then the run ends
    assert data["t"].size == 4
    h = sc.settings.output_period
    assert data["t"] == pytest.approx(h * np.arange(4), abs=1e-9)
    assert list(data["wheel_names"]) == ["bogie1.axle1.left", "bogie1.axle1.right",
                                         "bogie1.axle2.left", "bogie1.axle2.right"]
    assert list(data["axle_names"]) == ["bogie1.axle1", "bogie1.axle2"]
    assert dict(data["roles"].tolist())["inner_leading_wheel"] == summary["roles"][
        "inner_leading_wheel"] == f"bogie1.axle1.{summary['inner_side']}"
    assert summary["body_names"] == [str(b) for b in data["body_names"]]
    assert data["contact.bogie1.axle1.left.normal_force"].shape == (4, 3)
    assert data["track_s"] == pytest.approx(sc.initial_track_s + sc.settings.speed * data["t"])
    # too short for metrics: they are None, with the reason
    assert summary["vibration_frequency_hz"] is None and summary["metric_notes"]
    assert summary["scenario"]["track_geometry"]["straight_length"] == sc.straight_length
    # the saved scenario reproduces the run's parameters
    again = load_scenario(tmp_path / "run" / "scenario.toml")
    assert again.model == sc.model and again.contact == sc.contact
    assert again.track() == sc.track()
