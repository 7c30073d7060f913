"""Figures of a sweep directory drawn from a results table (no model run: the table is
written here, in the format of trambogie/sweep/store.py)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from trambogie.errors import UserError
from trambogie.sweep.store import Store
from trambogie.viz.sweep_figures import LATERAL_LIMIT, SweepTable, _limit_line, write_sweep_figures

A = 0.9  # m, half wheelbase


def _curving_rows():
    """A steady-curving table of a rigid bogie: |aoa| = a/R + 7 mm / (2a), diagonal below
    100 m, leading flange above; the growth rate changes sign at R = 40 m."""
    rows = []
    radii = np.geomspace(15.0, 1000.0, 6)
    speeds = np.array([4.0, 10.0, 12.0, 14.0, 17.0, 20.0, 25.0, 30.0, 40.0, 50.0, 60.0, 75.0,
                       90.0]) / 3.6
    for i, (R, v) in enumerate((R, v) for R in radii for v in speeds):
        if v**2 / R > 0.8:
            continue
        aoa = -(A / R + 0.007 / (2 * A)) * (1 - 0.02 * v**2 / R)
        rows.append({"key": f"k{i}", "grid_index": i, "radius": float(R), "speed": float(v),
                     "speed_kmh": float(v * 3.6), "status": "ok", "message": "",
                     "finished_at": float(i), "aoa_leading": aoa, "wheelbase_m": 2 * A,
                     "curving_regime": "diagonal" if R < 100 else "leading flange",
                     "inner_creepage_lateral": -aoa, "inner_creep_force_lateral": -1e4,
                     "inner_normal_force": 3.4e4, "growth_rate_per_s": (R - 40.0) / -20.0,
                     "frequency_hz": 47.0, "polygon_order": 47.0 * math.pi * 0.68 / v,
                     "minimal_growth_rate_per_s": (R - 60.0) / -20.0,
                     "minimal_eff_growth_rate_per_s": (R - 80.0) / -20.0})
    return rows


def _write(tmp_path, rows, kind="self_excitation"):
    out = tmp_path / "out"
    with Store(out) as store:
        store.append(rows)
        store.consolidate([r["key"] for r in rows])
        store.write_manifest({"kind": kind, "sweep": {"name": "test", "axes": [
            {"name": "radius", "values": sorted({r["radius"] for r in rows}), "scale": "log"},
            {"name": "speed_kmh", "values": sorted({r["speed_kmh"] for r in rows}),
             "scale": "linear"}]}})
    return out


def test_curving_and_self_excitation_figures_are_written(tmp_path):
    out = _write(tmp_path, _curving_rows())
    written = write_sweep_figures(out, tmp_path / "figs")
    assert sorted(p.name for p in written) == ["curving_map.png", "self_excitation_map.png"]
    assert all(p.stat().st_size > 20_000 for p in written)


def test_limit_line_interpolates_at_the_lateral_acceleration_limit(tmp_path):
    out = _write(tmp_path, _curving_rows())
    table = SweepTable(out)
    radii, aoa = _limit_line(table, "aoa_leading")
    assert radii.size >= 3
    for R, value in zip(radii, aoa, strict=True):
        # the synthetic aoa is quadratic in v: linear interpolation (or the short
        # extrapolation) between grid speeds lies within 2 % of the value at v^2 = 0.65 R
        exact = -(A / R + 0.007 / (2 * A)) * (1 - 0.02 * LATERAL_LIMIT)
        assert value == pytest.approx(exact, rel=0.02)


def test_not_a_sweep_directory_is_a_clear_error(tmp_path):
    with pytest.raises(UserError, match="not a sweep results directory"):
        write_sweep_figures(tmp_path, tmp_path / "figs")
    (tmp_path / "manifest.json").write_text(json.dumps({}))
    with pytest.raises(UserError):
        write_sweep_figures(tmp_path, tmp_path / "figs")


def test_one_speed_line_is_drawn_as_a_line_without_layout_warnings(tmp_path):
    """A coarse map over radius at one speed (the CI grid of the presets) is a curve of
    growth rate against R, not a plane one row high (whose layout collapses)."""
    import warnings

    rows = [r for r in _curving_rows() if abs(r["speed_kmh"] - 10.0) < 1e-9]
    assert len(rows) == 6
    out = _write(tmp_path, rows)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        written = write_sweep_figures(out, tmp_path / "figs")
    assert [p.name for p in written] == ["self_excitation_map.png"]
