"""Cost of the suspension element templates against the linear bushing, per call and per step.

Run:  python benchmarks/bench_suspension_elements.py [--bodies 20] [--steps 2000]

Each variant is the same small Exudyn system: ``--bodies`` rigid bodies, each held to the
ground by one suspension element and driven by a harmonic lateral and yaw load
(generalized-α, h = 5e-4 s, modified Newton: the detailed model's fast preset).  Measured
in the same process, in process CPU time (``time.process_time``) and wall time:

* ``linear``: Exudyn's ``RigidBodySpringDamper`` with diagonal K and D (the ``bushing``
  template) - the baseline of every ratio;
* ``linear table``: ``nonlinear_bushing`` with two-point tables of the same slopes: the
  same motion as the baseline, so the difference is the symbolic user function's cost per
  call (calls counted by the Python variant of the same force);
* ``nonlinear table``: ``nonlinear_bushing`` with 5-point progressive tables, compiled
  (symbolic) and as a plain-Python springForceTorqueUserFunction (``math`` on scalars: the
  cheapest Python form), the route the symbolic one avoids;
* ``linear + bump stop``: the baseline plus a lateral and yaw bump stop (clearance 10 mm
  and 5 mrad, reached by the loads), compiled and in Python;
* ``linear + series damper``: the baseline plus a lateral damper with end-mount stiffness
  (three linear connectors and a massless 6-coordinate node).

``--bogie``: the detailed model's curve entry (shortened as in bench_curve_entry.py:
entry at 0.2 s, 0.8 s simulated, fast preset) as it is, and with its four primary bushings
built by ``nonlinear_bushing`` from two-point tables of the same stiffness (the same
physics, so the time series must agree to Newton's tolerance): the CPU ratio of the
integration (after a warm-up run) and the largest difference of the saved time series.

Per call = (CPU - CPU of the variant it is measured against) / calls, calls =
user-function calls (residuals plus the Jacobian's numerical differentiation) counted in
the Python variant of the same force: "linear table (symbolic)" against "linear" is the
symbolic function's own cost; a "(Python)" row against its "(symbolic)" twin is the cost
of calling Python instead.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import exudyn as exu
import exudyn.utilities as eu
import numpy as np

from trambogie.bogie.solver import SolverSettings
from trambogie.params import build
from trambogie.vehicle.templates import bump_stop, nonlinear_bushing, spring_damper_series

K_LIN = {"kx": 2e6, "ky": 1e6, "kz": 2e6, "krx": 1e5, "kry": 1e5, "krz": 2e5}
D_LIN = {"dx": 2e3, "dy": 2e3, "dz": 2e3, "drx": 200.0, "dry": 200.0, "drz": 200.0}
TABLE_Y = [[-0.02, -4e4], [-0.01, -1e4], [0.0, 0.0], [0.01, 1e4], [0.02, 4e4]]
TABLE_RZ = [[-0.02, -1e4], [-0.01, -2e3], [0.0, 0.0], [0.01, 2e3], [0.02, 1e4]]


def params(cls, **values):
    """A template's parameter set from keyword values, checked like a model file."""
    return build(cls, {"suspension": values}, "benchmark")


def linear_table(k: float, span: float = 0.05) -> list[list[float]]:
    return [[-span, -k * span], [span, k * span]]


def python_force(p, counter: list[int]):
    """A template's force as a plain-Python user function (its own force function with the
    built-in ``max``, ``min``, ``pow``), counting its calls."""
    if isinstance(p, bump_stop.Params):
        inner = bump_stop.force_function(p, maximum=max, minimum=min, power=pow)
    else:
        inner = nonlinear_bushing.force_function(p, maximum=max)

    def force(mbs, t, itemNumber, displacement, rotation, velocity, angularVelocity,
              stiffness, damping_matrix, rotJ0, rotJ1, offset):
        counter[0] += 1
        return inner(mbs, t, itemNumber, displacement, rotation, velocity, angularVelocity,
                     stiffness, damping_matrix, rotJ0, rotJ1, offset)

    return force


def system(n_bodies: int, add_element):
    """n bodies on elements to ground, harmonic lateral force and yaw torque."""
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground = mbs.AddObject(eu.ObjectGround())
    for i in range(n_bodies):
        body = mbs.CreateRigidBody(inertia=eu.InertiaCuboid(7850.0, [0.4, 0.3, 0.2]),
                                   referencePosition=[2.0 * i, 0.0, 0.0], gravity=[0, 0, 0],
                                   nodeType=exu.NodeType.RotationRxyz)
        m0 = mbs.AddMarker(eu.MarkerBodyRigid(bodyNumber=ground, localPosition=[2.0 * i, 0, 0]))
        m1 = mbs.AddMarker(eu.MarkerBodyRigid(bodyNumber=body))
        add_element(mbs, m0, m1)
        phase = 0.3 * i
        mbs.AddLoad(eu.LoadForceVector(
            markerNumber=m1, loadVector=[0, 0, 0],
            loadVectorUserFunction=lambda mbs, t, load, ph=phase: [
                0.0, 2.5e4 * np.sin(2 * np.pi * 3.0 * t + ph), 0.0]))
        mbs.AddLoad(eu.LoadTorqueVector(
            markerNumber=m1, loadVector=[0, 0, 0],
            loadVectorUserFunction=lambda mbs, t, load, ph=phase: [
                0.0, 0.0, 3e3 * np.sin(2 * np.pi * 2.0 * t + ph)]))
    mbs.Assemble()
    return sc, mbs


def settings(steps: int) -> exu.SimulationSettings:
    """The detailed model's fast preset (h = 5e-4 s, modified Newton, 1 N tolerance)."""
    preset = SolverSettings.preset("fast")
    return preset.exudyn(0.0, steps * preset.step_size)


def run(n_bodies: int, steps: int, add_element) -> tuple[float, float, dict]:
    """(CPU s, wall s, solver statistics) of one integration."""
    sc, mbs = system(n_bodies, add_element)
    s = settings(steps)
    c0, w0 = time.process_time(), time.perf_counter()
    mbs.SolveDynamic(s)
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    it = mbs.sys["dynamicSolver"].it
    return cpu, wall, {"newton": it.newtonStepsCount, "jacobians": it.newtonJacobiCount}


def variants() -> dict:
    lin = params(nonlinear_bushing.Params, **K_LIN, **D_LIN)
    lin_table = params(nonlinear_bushing.Params,
                       **{k: v for k, v in K_LIN.items() if k not in ("ky", "krz")},
                       table_y=linear_table(K_LIN["ky"]), table_rz=linear_table(K_LIN["krz"]),
                       **D_LIN)
    nonlin = params(nonlinear_bushing.Params,
                    **{k: v for k, v in K_LIN.items() if k not in ("ky", "krz")},
                    table_y=TABLE_Y, table_rz=TABLE_RZ, **D_LIN)

    def linear(mbs, m0, m1):
        mbs.AddObject(eu.RigidBodySpringDamper(
            markerNumbers=[m0, m1], stiffness=np.diag([lin.characteristic(a).slope
                                                       for a in nonlinear_bushing.DIRECTIONS]),
            damping=np.diag(lin.damping)))

    def template(p, module):
        return lambda mbs, m0, m1: module.build(mbs, m0, m1, p, "")

    out = {"linear": (linear, None),
           "linear table (symbolic)": (template(lin_table, nonlinear_bushing), None)}
    counter_lin: list[int] = [0]
    out["linear table (Python)"] = (lambda mbs, m0, m1: mbs.AddObject(eu.RigidBodySpringDamper(
        markerNumbers=[m0, m1], stiffness=np.eye(6), damping=np.eye(6),
        springForceTorqueUserFunction=python_force(lin_table, counter_lin))), counter_lin)
    out["nonlinear table (symbolic)"] = (template(nonlin, nonlinear_bushing), None)
    counter: list[int] = [0]
    out["nonlinear table (Python)"] = (lambda mbs, m0, m1: mbs.AddObject(eu.RigidBodySpringDamper(
        markerNumbers=[m0, m1], stiffness=np.eye(6), damping=np.eye(6),
        springForceTorqueUserFunction=python_force(nonlin, counter))), counter)
    stop = params(bump_stop.Params, gap_y=0.01, ky=1e6, exponent_y=1.5, dy=2e3,
                  gap_rz=0.005, krz=1e5, exponent_rz=1.5)
    series = params(spring_damper_series.Params, cy=2e4, ksy=4e6, kpy=5e5)

    def with_linear(add):
        def both(mbs, m0, m1):
            linear(mbs, m0, m1)
            add(mbs, m0, m1)
        return both

    out["linear + bump stop (symbolic)"] = (with_linear(template(stop, bump_stop)), None)
    counter_stop: list[int] = [0]
    out["linear + bump stop (Python)"] = (with_linear(
        lambda mbs, m0, m1: mbs.AddObject(eu.RigidBodySpringDamper(
            markerNumbers=[m0, m1], stiffness=np.eye(6), damping=np.eye(6),
            springForceTorqueUserFunction=python_force(stop, counter_stop)))), counter_stop)
    out["linear + series damper"] = (with_linear(template(series, spring_damper_series)), None)
    return out


SHORT = ["curve_entry_time=0.2", "transient=0.1", "steady_window=0.25", "t_end=0.8"]


def primary_as_tables(original):
    """A ``bushing`` function that builds the primary bushings (names ``primary_...``) as
    nonlinear bushings with linear two-point tables; the others as before."""
    def bushing(mbs, marker0, marker1, stiffness, damping, name=""):
        if not name.startswith("primary"):
            return original(mbs, marker0, marker1, stiffness, damping, name=name)
        values = {f"table_{a}": linear_table(float(k))
                  for a, k in zip(nonlinear_bushing.DIRECTIONS, stiffness, strict=True)}
        values.update({f"d{a}": float(d)
                       for a, d in zip(nonlinear_bushing.DIRECTIONS, damping, strict=True)})
        return nonlinear_bushing.build(mbs, marker0, marker1,
                                       params(nonlinear_bushing.Params, **values), name)[0]
    return bushing


def bogie_run(tables: bool) -> tuple[float, float, dict]:
    """(integration CPU s, simulated s, time series) of the shortened curve entry."""
    import trambogie.bogie.model as model_module
    from trambogie.resources import shipped_file
    from trambogie.scenario import load_scenario
    from trambogie.scenario.runner import run_scenario

    scenario = load_scenario(shipped_file("scenarios", "curve_entry_r25_4ms"), SHORT)
    clock: list[tuple[float, float]] = []
    original = model_module.bushing
    if tables:
        model_module.bushing = primary_as_tables(original)
    try:
        with tempfile.TemporaryDirectory() as tmp:
            run_scenario(scenario, Path(tmp) / "run", flush_interval=None,
                         on_sample=lambda sample: clock.append((time.process_time(),
                                                                float(sample["t"]))))
            with np.load(Path(tmp) / "run" / "timeseries.npz") as data:
                series = {k: data[k] for k in data.files if data[k].dtype.kind == "f"}
    finally:
        model_module.bushing = original
    return clock[-1][0] - clock[0][0], clock[-1][1] - clock[0][1], series


def bogie_main(repeat: int) -> None:
    bogie_run(False)  # warm-up: the compiled kernels load their caches on the first run
    base_cpu, cpu = [], []
    for _ in range(repeat):  # alternating, best of each: the machine's load varies
        c, simulated, base = bogie_run(False)
        base_cpu.append(c)
        c, _, table = bogie_run(True)
        cpu.append(c)
    worst = max((float(np.max(np.abs(table[k] - base[k])) / (np.max(np.abs(base[k])) or 1.0)),
                 k) for k in base)
    print(f"curve entry, {simulated:.2f} s simulated (fast preset), integration CPU (best of "
          f"{repeat}): linear primaries {min(base_cpu):.2f} s, nonlinear_bushing primaries "
          f"(linear tables) {min(cpu):.2f} s, ratio {min(cpu) / min(base_cpu):.3f}")
    print(f"  all runs: linear {', '.join(f'{c:.2f}' for c in base_cpu)}; tables "
          f"{', '.join(f'{c:.2f}' for c in cpu)}")
    print(f"largest difference of the {len(base)} time series, relative to the series' "
          f"largest value: {worst[0]:.2e} ({worst[1]})")


# (variant, the variant its per-call cost is measured against, the counted variant)
PER_CALL = {
    "linear table (symbolic)": ("linear", "linear table (Python)"),
    "linear table (Python)": ("linear", "linear table (Python)"),
    "nonlinear table (Python)": ("nonlinear table (symbolic)", "nonlinear table (Python)"),
    "linear + bump stop (Python)": ("linear + bump stop (symbolic)",
                                    "linear + bump stop (Python)"),
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bodies", type=int, default=20)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--bogie", action="store_true",
                    help="the detailed model's curve entry with nonlinear_bushing primaries")
    ap.add_argument("--repeat", type=int, default=3, help="--bogie: runs of each variant")
    args = ap.parse_args()
    if args.bogie:
        bogie_main(args.repeat)
        return
    results = {}
    for name, (add, counter) in variants().items():
        cpu, wall, stats = run(args.bodies, args.steps, add)
        results[name] = (cpu, wall, stats, counter[0] if counter else None)
    base_cpu = results["linear"][0]
    print(f"{args.bodies} bodies x {args.steps} steps (fast preset); CPU and wall seconds; "
          "ratio = CPU / CPU(linear); us/call = (CPU - CPU(against)) / calls")
    print(f"{'variant':31s} {'CPU s':>7s} {'wall s':>7s} {'ratio':>6s} {'Newton':>7s} "
          f"{'Jac':>4s} {'us/call':>8s}  against")
    for name, (cpu, wall, stats, _) in results.items():
        against, counted = PER_CALL.get(name, (None, None))
        if against:
            calls = results[counted][3]
            shown = f"{(cpu - results[against][0]) / calls * 1e6:8.2f}  {against}"
        else:
            shown = f"{'-':>8s}"
        print(f"{name:31s} {cpu:7.3f} {wall:7.3f} {cpu / base_cpu:6.2f} {stats['newton']:7d} "
              f"{stats['jacobians']:4d} {shown}")
    for name, (*_, n) in results.items():
        if n:
            print(f"calls of {name}: {n} ({n / args.steps / args.bodies:.1f} per element "
                  "and step)")


if __name__ == "__main__":
    main()
