"""Benchmark: the per-step costs the assessment libraries add to a detailed run.

What the bogie run will call (issue 14), per wheel per step or per output sample:

- ``irregularities.evaluate_nb`` (4 channels and their slopes) from numba code;
- ``safety.FlangeClimbDetector.update`` for four wheels, from Python;
- ``wear.RimWear.add_pass`` per contact-history sample (post-processing).

Baseline measured in the same run, printed as ratios: ``Track.project`` (the closest-point
projection the contact already calls per wheel per step), from Python.  Process CPU time
(``time.process_time``) and wall time.

Run: ``python benchmarks/bench_assessment_libs.py``.
"""

from __future__ import annotations

import time

import numpy as np
from numba import njit

from trambogie import irregularities as ir
from trambogie import safety as sf
from trambogie import wear as wr
from trambogie.track import Track


def _timed(fn, repeats: int) -> tuple[float, float]:
    """(CPU, wall) seconds per call of fn() over ``repeats`` calls."""
    c0, w0 = time.process_time(), time.perf_counter()
    fn()
    return (time.process_time() - c0) / repeats, (time.perf_counter() - w0) / repeats


@njit(cache=True)
def _irregularity_loop(coefficients, s0, ds, n):
    acc = 0.0
    for i in range(n):
        v = ir.evaluate_nb(coefficients, s0, ds, 5.0 + 1e-4 * i)
        acc += v[0] + v[4]
    return acc


def main() -> None:
    track = Track(10.0, 25.0, 40.0, transition_length=8.0)
    n_proj = 200_000
    pts = [(float(x), float(y)) for x, y in np.random.default_rng(0).uniform(0, 30, (n_proj, 2))]

    def project():
        for x, y in pts:
            track.project(x, y)

    base_cpu, base_wall = _timed(project, n_proj)

    irr = ir.generate("erri-low", 2000.0, seed=1)
    _irregularity_loop(irr.coefficients, irr.s0, irr.ds, 10)  # compile
    n_irr = 5_000_000
    irr_cpu, irr_wall = _timed(lambda: _irregularity_loop(irr.coefficients, irr.s0, irr.ds, n_irr),
                               n_irr)

    wheels = ("bogie1.axle1.left", "bogie1.axle1.right", "bogie1.axle2.left", "bogie1.axle2.right")
    det = sf.FlangeClimbDetector(wheels)
    n_det = 50_000
    yq = np.random.default_rng(1).uniform(0.0, 1.5, (n_det, 4))
    lim = {w: 1.2 for w in wheels}

    def detect():
        for i in range(n_det):
            det.update(i * 1e-3, i * 4e-3, dict(zip(wheels, yq[i], strict=True)), lim)

    det_cpu, det_wall = _timed(detect, n_det)

    rim = wr.RimWear(720, 0.34)
    n_rim = 200_000
    t = np.arange(n_rim) * 1e-4
    q = np.full(n_rim, 1e-12)
    rim.add_pass(t[:100], 4.0 * t[:100] / 0.34, q[:100], 5e-3)  # compile
    rim_cpu, rim_wall = _timed(lambda: rim.add_pass(t, 4.0 * t / 0.34, q, 5e-3), n_rim)

    print(f"baseline Track.project from Python: {base_cpu * 1e6:.2f} us CPU "
          f"({base_wall * 1e6:.2f} us wall) per call")
    for name, cpu, wall in (("irregularities.evaluate_nb (from numba)", irr_cpu, irr_wall),
                            ("FlangeClimbDetector.update (4 wheels)", det_cpu, det_wall),
                            ("RimWear.add_pass per sample", rim_cpu, rim_wall)):
        print(f"{name}: {cpu * 1e6:.3f} us CPU ({wall * 1e6:.3f} us wall) = "
              f"{cpu / base_cpu:.3f} x Track.project")


if __name__ == "__main__":
    main()
