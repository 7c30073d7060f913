"""Run guards of the detailed bogie model (issue 4), on real short runs of the real model.

"The run stops with a clear message (and keeps what it has saved) when the integrator
diverges, a wheel lifts off beyond a threshold (derailment), or a state becomes
non-finite."  Each test triggers one guard and checks that the message names the cause
(wheel or coordinate, time, quantity), that the run stops at once (the saved histories end
within one output period of the reported time) and that ``summary.json`` and
``timeseries.npz`` are written and readable.  How each guard is triggered:

- derailment: the curve-entry scenario with ``derailment_lift_threshold`` = 10 um; after
  the entry at 10 ms a rim rises by tens of um within 0.1 s (measured: the outer leading
  rim 66 um, 10 um at 0.045 s), which the guard must catch;
- divergence: a contact far too soft (``youngs_modulus`` = 1 MPa instead of 210 GPa) with
  h = 1 ms: the wheels sit ~0.13 m deep in the rail in the static equilibrium, tread,
  flange and flange back all in contact, and soon after the curve entry Newton fails even
  at the minimum step (measured: 0.06-0.1 s simulated, depending on the model file's
  version; 2-4 s wall time);
- non-finite: a NaN put into one velocity coordinate of the real model's state between two
  steps (from the sample callback): the next step must end the run as "non_finite" naming
  that body, not as an unexplained user-function error;
- Ctrl-C: ``trambogie run`` in a subprocess receives SIGINT (or SIGTERM, as a batch
  system's time limit sends it) during the integration.
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

from trambogie.cli import main
from trambogie.resources import shipped_file
from trambogie.scenario import load_scenario
from trambogie.scenario import runner

model_module = pytest.importorskip("trambogie.bogie.model")

SCENARIO = shipped_file("scenarios", "curve_entry_r25_4ms")
# entry at 10 ms and analysis windows short enough for runs of a tenth of a second
SHORT = ["curve_entry_time=0.01", "transient=0", "steady_window=0.01", "f_max=200"]
TIME = re.compile(r"t = (\d+\.\d+) s")


def _cli_run(out, capsys, overrides):
    argv = ["run", str(SCENARIO), "--out", str(out)]
    for item in SHORT + overrides:
        argv += ["--set", item]
    rc = main(argv)
    captured = capsys.readouterr()
    return rc, captured.out, captured.err


def _saved(out):
    """summary.json and timeseries.npz as a user would read them (no trambogie)."""
    summary = json.loads((out / "summary.json").read_text())
    with np.load(out / "timeseries.npz") as npz:
        data = {k: npz[k] for k in npz.files}
    return summary, data


def _check_kept(summary, data, status, stop_time, output_period):
    assert summary["status"] == status
    t = data["t"]
    assert summary["samples"] == t.size > 1
    assert summary["simulated_time_s"] == pytest.approx(t[-1])
    assert np.all(np.diff(t) > 0)
    # stopped at once: the last saved sample is the last one due before the stop
    assert t[-1] <= stop_time + 1e-9
    assert stop_time - t[-1] < output_period + 1e-9
    for key in ("yRc_dot", "aoa.bogie1.axle1", "contact.bogie1.axle1.left.normal_force",
                "body.bogie1.axle1.right.rim.position"):
        assert data[key].shape[0] == t.size
        assert np.all(np.isfinite(data[key])), key


def test_derailment_stops_the_run_and_names_the_wheel(tmp_path, capsys):
    threshold, period = 1e-5, 5e-4
    out = tmp_path / "derailed"
    rc, printed, err = _cli_run(out, capsys, ["t_end=0.1",
                                                    f"derailment_lift_threshold={threshold}"])
    assert rc == 1
    summary, data = _saved(out)
    assert f": derailed; results in {out}" in printed
    message = summary["message"]
    m = re.fullmatch(r"wheel ([\w.]+) lifted ([\d.]+) mm above its static height "
                     r"\(threshold 0\.01 mm\) at t = (\d+\.\d+) s", message)
    assert m, message
    wheel, lift, stop_time = m.group(1), float(m.group(2)) * 1e-3, float(m.group(3))
    assert wheel in summary["wheel_names"]
    # checked at every step (h = 0.1 ms), so the reported lift is only just above it
    assert threshold < lift < 1.2 * threshold
    assert 0.01 < stop_time < 0.1  # after the curve entry, before t_end
    assert f"run derailed: {message}" in err and str(out) in err
    _check_kept(summary, data, "derailed", stop_time, period)
    # the guard looks at every step: no saved sample is above the threshold yet
    for name in data["wheel_names"]:
        z = data[f"body.{name}.rim.position"][:, 2]
        assert np.max(z - z[0]) <= threshold
    z = data[f"body.{wheel}.rim.position"][:, 2]
    assert z[-1] - z[0] > 0.5 * threshold  # the named wheel was on its way up


def test_divergence_stops_the_run_and_says_where(tmp_path, capsys):
    period = 1e-3
    out = tmp_path / "diverged"
    rc, printed, err = _cli_run(out, capsys, [
        "t_end=0.3", "youngs_modulus=1e6", "step_size=1e-3", f"output_period={period}"])
    assert rc == 1
    summary, data = _saved(out)
    message = summary["message"]
    assert summary["status"] == "diverged" and f": diverged; results in {out}" in printed
    assert message.startswith("integrator failed after t = ")
    assert "Newton did not converge even at the minimum step 1e-06 s" in message
    # the coordinate with the largest residual: a body and a coordinate name
    assert re.search(r"largest at [\w.]+( node \d+ of \d+)? (x|y|z|rx|ry|rz|ep[0-3])\)$", message), \
        message
    stop_time = float(TIME.search(message).group(1))
    assert 0.01 < stop_time < 0.3
    assert f"run diverged: {message}" in err
    _check_kept(summary, data, "diverged", stop_time, period)
    assert summary["scenario"]["contact"]["youngs_modulus"] == 1e6


def test_non_finite_state_stops_the_run_and_names_the_coordinate(tmp_path, monkeypatch):
    sc = load_scenario(SCENARIO, SHORT + ["t_end=0.05"])
    period, inject_at = sc.settings.output_period, 10
    seen: list[float] = []

    def poison(sample):
        seen.append(float(sample["t"]))
        if len(seen) == inject_at:  # after this sample is stored: NaN into the state
            model = poison.model
            sd = model.mbs.systemData
            v = sd.GetODE2Coordinates_t()
            index = model.mbs.GetNodeODE2Index(model.h.wheels["bogie1.axle1.left"].rim_node) + 1
            v[index] = np.nan
            sd.SetODE2Coordinates_t(v)

    real_build = runner.build_model

    def keep_model(scenario):  # the runner's own build_model; only remember the model
        poison.model = real_build(scenario)
        return poison.model

    monkeypatch.setattr("trambogie.scenario.runner.build_model", keep_model)
    out_dir = tmp_path / "nan"
    outcome = runner.run_scenario(sc, out_dir, on_sample=poison, flush_interval=None)
    assert outcome.status == "non_finite", outcome.message
    message = outcome.message
    assert message.startswith(f"non-finite state after t = {seen[-1]:.6f} s: ")
    assert "bogie1.axle1.left.rim" in message and "= nan" in message
    summary, data = _saved(out_dir)
    assert summary["message"] == message
    stop_time = float(TIME.search(message).group(1))
    assert stop_time == pytest.approx((inject_at - 1) * period, abs=1e-9)
    _check_kept(summary, data, "non_finite", stop_time, period)
    assert data["t"].size == inject_at
    # the per-step guard (the net for a NaN that the solver would not notice) names it too
    with pytest.raises(model_module.NonFinite, match=r"^non_finite: non-finite state at t = "
                       r"0\.004500 s: \w+ coordinate bogie1.axle1.left.rim y = nan"):
        poison.model.simulation.check_guards()


def test_ctrl_c_inside_a_contact_user_function_is_an_interruption():
    # Exudyn re-raises a Python user function's exception as ModelError; a KeyboardInterrupt
    # there (Ctrl-C lands in the contact code about half of the time) must stay one.
    # A process started in the background by a non-interactive shell (as CI scripts may
    # be) inherits SIGINT ignored, and Python then leaves it ignored: install Python's
    # default handler for the test, as an interactive `trambogie run` has it.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        _interrupt_at_four_times()
    finally:
        signal.signal(signal.SIGINT, previous)


def _interrupt_at_four_times():
    sc = load_scenario(SCENARIO, SHORT + ["t_end=1.0"])
    for delay in (0.05, 0.0637, 0.0871, 0.1113):
        model = runner.build_model(sc)
        model.static_equilibrium()
        timer = threading.Timer(delay, os.kill, (os.getpid(), signal.SIGINT))
        with pytest.raises(KeyboardInterrupt):
            timer.start()
            try:
                model.run(1.0, sc.settings.output_period, lambda sample: None)
            finally:
                timer.join()
        assert 0 < model.time < 1.0


def _wait_for(predicate, timeout):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.05)
    return False


# long enough to be integrating 2 s after the start whatever the solver preset: the default
# ("fast") preset runs faster than real time (issue 11), so 0.5 s would already be done
INTERRUPTED_END = "t_end=7.0"


@pytest.mark.parametrize("signum, reason", [(signal.SIGINT, "interrupted by the user (Ctrl-C)"),
                                            (signal.SIGTERM, "terminated (SIGTERM)")])
def test_ctrl_c_or_sigterm_keeps_what_was_computed(tmp_path, signum, reason):
    # warm the caches (numba kernels, contact tables) so that the subprocess is integrating
    # when the signal comes, even on a fresh checkout
    runner.build_model(load_scenario(SCENARIO, SHORT + [INTERRUPTED_END])).static_equilibrium()
    out = tmp_path / "interrupted"
    argv = [sys.executable, "-m", "trambogie.cli", "run", str(SCENARIO), "--out", str(out)]
    for item in SHORT + [INTERRUPTED_END]:
        argv += ["--set", item]
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONUNBUFFERED": "1"})
    try:
        summary_path = out / "summary.json"
        assert _wait_for(summary_path.is_file, 30), "the run did not start"
        time.sleep(2.0)  # into the integration (build + static solution: ~0.2 s)
        assert proc.poll() is None, proc.communicate()
        proc.send_signal(signum)
        # a hang guard, not a speed check: the run stops at its next sample (0.5 ms simulated)
        stdout, stderr = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 130, stderr
    assert f"run interrupted: {reason}" in stderr
    summary, data = _saved(out)
    assert summary["status"] == "interrupted"
    assert summary["message"] == reason
    assert 0 < summary["simulated_time_s"] < float(INTERRUPTED_END.split("=")[1])
    assert summary["samples"] == data["t"].size > 1
    assert data["t"][-1] == pytest.approx(summary["simulated_time_s"])
    assert np.all(np.isfinite(data["yRc_dot"]))


def test_ctrl_c_inside_a_compiled_call_is_an_interruption():
    # A SIGINT that lands while a numba function runs surfaces as numba's SystemError
    # "... returned a result with an exception set" with the KeyboardInterrupt as its
    # context (seen in a loaded test run); the run must still end as "interrupted".
    from trambogie.bogie.simulation import _USER_FUNCTION_INTERRUPT, _as_interrupt

    try:
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt:
            raise SystemError("CPUDispatcher(<function f>) returned a result with an "
                              "exception set") from None
    except SystemError as exc:
        chained = exc
    assert isinstance(_as_interrupt(chained), KeyboardInterrupt)
    bare = SystemError("CPUDispatcher(<function f>) returned a result with an exception set")
    assert isinstance(_as_interrupt(bare), KeyboardInterrupt)
    assert _USER_FUNCTION_INTERRUPT.search(f"ModelError: ...\nSystemError: {bare}\n")
    other = ValueError("a bug")
    assert _as_interrupt(other) is other
    assert not _USER_FUNCTION_INTERRUPT.search("ModelError:\nValueError: a bug\n")
