"""A sweep over a key of the vehicle format (issue 12): a detailed sweep's axis or [set] may
name a model key by its dotted path (``bogie1.axle1.primary.ky``) or a unique suffix; each
point's scenario is loaded with it, so an unknown path is a one-line error before anything
runs (nothing is computed here: ``prepare`` checks every point)."""

from __future__ import annotations

import pytest

from trambogie.params import SCENARIOS_DIR, ParameterError
from trambogie.sweep import load_sweep, prepare

BASE = SCENARIOS_DIR / "curve_entry_r25_4ms.toml"


def _spec(tmp_path, key: str):
    path = tmp_path / "primary_map.toml"
    path.write_text(f'''name = "primary_map"
compute = "curving"
base = "{BASE.as_posix()}"
[axes]
"{key}" = {{ values = [8.0e6, 1.2e7] }}
''')
    return load_sweep(path)


@pytest.mark.parametrize("key", ["bogie1.axle1.primary.ky", "primary.ky"])
def test_a_vehicle_path_is_a_sweep_parameter(tmp_path, key):
    prepared = prepare(_spec(tmp_path, key))
    assert key in prepared.passed
    assert [p[key] for p in prepared.params] == [8.0e6, 1.2e7]


def test_an_unknown_vehicle_path_is_refused_by_name(tmp_path):
    with pytest.raises(ParameterError, match=r"bogie1\.axle1\.primary\.kyy"):
        prepare(_spec(tmp_path, "bogie1.axle1.primary.kyy"))
