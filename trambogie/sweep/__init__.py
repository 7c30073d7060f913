"""Parameter sweeps (operating maps) on Dask distributed, results as Parquet.

``trambogie sweep SWEEP.toml`` (:mod:`trambogie.commands.sweep`).  Layers:

- :mod:`.spec` - the sweep file: base, axes, derived values, fixed values, options;
- :mod:`.kinds` - what a point computes (:mod:`.minimal_points`, :mod:`.detailed_points`);
- :mod:`.engine` - the points on a Dask ``LocalCluster`` or an external scheduler;
- :mod:`.store` - the Parquet results directory, resumable;
- :mod:`.version` - the code version that enters every point's key.

From Python::

    from trambogie.sweep import load_sweep, prepare, run_sweep
    outcome = run_sweep(prepare(load_sweep("curving_map")), "results/curving_map",
                        workers=2)
"""

from trambogie.sweep.engine import SweepOutcome, prepare, run_sweep
from trambogie.sweep.spec import SweepSpec, load_sweep
from trambogie.sweep.store import read_results

__all__ = ["SweepOutcome", "SweepSpec", "load_sweep", "prepare", "read_results", "run_sweep"]
