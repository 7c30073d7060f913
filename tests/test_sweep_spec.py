"""Sweep files, expressions, point keys and the Parquet store (no cluster: cheap)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from trambogie.errors import UserError
from trambogie.params import MODELS_DIR, ParameterError
from trambogie.sweep.engine import prepare
from trambogie.sweep.expressions import Expression
from trambogie.sweep.spec import load_sweep
from trambogie.sweep.store import (
    FAILED,
    LOST,
    OK,
    Store,
    needs_computing,
    point_key,
    read_parts,
    stored_status,
)
from trambogie.sweep.version import code_version

MINIMAL = MODELS_DIR / "minimal_baseline.toml"


def write(tmp_path: Path, text: str, name: str = "s.toml") -> Path:
    path = tmp_path / name
    path.write_text(text.replace("MINIMAL", str(MINIMAL)))
    return path


GRID = """
compute = "minimal_linear"
base = "MINIMAL"
[axes.cA_scale]
start = 0.5
stop = 2.0
num = 3
scale = "log"
[axes.k2]
values = [-0.004, -0.002]
[derived]
cA = "cA_scale * 5.2e7"
"""


def test_grid_order_log_axis_and_derived_values(tmp_path):
    spec = load_sweep(write(tmp_path, GRID))
    points = spec.points()
    assert len(points) == 6 == spec.grid_size
    # the first axis outermost; a log axis is geometric: the middle value is the geometric mean
    assert [p.params["cA_scale"] for p in points[:2]] == [0.5, 0.5]
    assert math.isclose(points[2].params["cA_scale"], 1.0)
    assert [p.params["k2"] for p in points[:2]] == [-0.004, -0.002]
    assert all(math.isclose(p.params["cA"], p.params["cA_scale"] * 5.2e7) for p in points)
    prepared = prepare(spec)
    # cA_scale is auxiliary (the model has no such parameter): kept as a column, not passed
    assert prepared.passed == ("k2", "cA")


def test_where_filter_and_listed_points(tmp_path):
    text = 'where = "cA_scale * -k2 > 0.0015"\n' + GRID
    spec = load_sweep(write(tmp_path, text))
    kept = [(p.params["cA_scale"], p.params["k2"]) for p in spec.points()]
    assert all(c * -k > 0.0015 for c, k in kept) and len(kept) == 5
    listed = load_sweep(write(tmp_path, """
compute = "minimal_linear"
base = "MINIMAL"
[[points]]
cA = 5.2e7
dA = 7250.0
[[points]]
cA = 7.8e7
dA = 5000.0
[axes.A]
values = [0.2, 0.36]
""", "l.toml"))
    pts = [p.params for p in listed.points()]
    assert pts == [{"cA": 5.2e7, "dA": 7250.0, "A": 0.2}, {"cA": 5.2e7, "dA": 7250.0, "A": 0.36},
                   {"cA": 7.8e7, "dA": 5000.0, "A": 0.2}, {"cA": 7.8e7, "dA": 5000.0, "A": 0.36}]


def test_overrides_pin_an_axis_and_resample(tmp_path):
    spec = load_sweep(write(tmp_path, GRID)).with_overrides(["k2=-0.003", "A=0.2"],
                                                            ["cA_scale=5"])
    points = spec.points()
    assert len(points) == 5
    assert {p.params["k2"] for p in points} == {-0.003}
    assert all(p.params["A"] == 0.2 for p in points)
    with pytest.raises(ParameterError, match="list of values"):
        load_sweep(write(tmp_path, GRID)).with_overrides((), ["k2=4"])
    with pytest.raises(ParameterError, match="derived"):
        load_sweep(write(tmp_path, GRID)).with_overrides(["cA=1e7"])


@pytest.mark.parametrize("edit, message", [
    (("compute = \"minimal_linear\"", "compute = \"nonsense\""), "not a point function"),
    (("num = 3", "num = 0"), "'num' must be an integer >= 1"),
    (("start = 0.5", "start = -0.5"), "log axis needs start and stop > 0"),
    (("cA = \"cA_scale * 5.2e7\"", "cA = \"cA_scale * __import__('os')\""), "not allowed"),
    (("cA = \"cA_scale * 5.2e7\"", "cA = \"cA_scale * bogus\""), "uses 'bogus'"),
    (("[axes.k2]", "[axes.k2]\nstep = 1"), "unknown key 'step'"),
    (("base = \"MINIMAL\"", "base = \"nowhere.toml\""), "not found"),
    (("[derived]", "[derived]\nfoo = \"2\"\n"), "'foo' is not a parameter of the base"),
])
def test_errors_name_the_file_and_the_key(tmp_path, edit, message):
    text = GRID.replace(*edit)
    path = write(tmp_path, text)
    with pytest.raises(ParameterError, match=message) as info:
        prepare(load_sweep(path))
    assert str(path) in str(info.value) or "nowhere" in str(info.value)


def test_client_check_rejects_a_bad_point_before_any_work(tmp_path):
    path = write(tmp_path, GRID + "[axes.mA]\nvalues = [400.0, -400.0]\n")
    with pytest.raises(ParameterError, match=r"point 1 \(.*mA = -400.*'mA' = -400.0 kg must be positive"):
        prepare(load_sweep(path))
    path = write(tmp_path, GRID + "[set]\nmA = -400.0\n")
    with pytest.raises(ParameterError, match=r"s.toml: \[set\].*'mA'"):
        prepare(load_sweep(path))


def test_expressions_are_arithmetic_only():
    e = Expression("sqrt(0.65 * radius) if radius > 10 else 1.0", "x")
    assert math.isclose(e({"radius": 25.0}), math.sqrt(16.25))
    assert e({"radius": 4.0}) == 1.0
    for bad in ("radius.__class__", "open('f')", "[1][0]", "'text'", "lambda: 1"):
        with pytest.raises(ParameterError):
            Expression(bad, "x")
    with pytest.raises(ParameterError, match="fails at radius = -1"):
        Expression("sqrt(radius)", "x")({"radius": -1.0})


def test_point_key_depends_on_everything_that_changes_an_output():
    base = {"cA": 5.2e7}
    k = point_key("minimal_linear", base, {"law": "bilinear"}, {"k2": -0.0033}, "v1")
    assert k == point_key("minimal_linear", dict(base), {"law": "bilinear"}, {"k2": -0.0033}, "v1")
    others = [point_key("curving", base, {"law": "bilinear"}, {"k2": -0.0033}, "v1"),
              point_key("minimal_linear", {"cA": 5.3e7}, {"law": "bilinear"}, {"k2": -0.0033}, "v1"),
              point_key("minimal_linear", base, {"law": "polach"}, {"k2": -0.0033}, "v1"),
              point_key("minimal_linear", base, {"law": "bilinear"}, {"k2": -0.00330000001}, "v1"),
              point_key("minimal_linear", base, {"law": "bilinear"}, {"k2": -0.0033}, "v2")]
    assert len({k, *others}) == 6
    assert code_version().startswith("0.") and "+" in code_version()


def rows(keys, status=OK, t0=0.0):
    return [{"key": k, "grid_index": i, "x": float(i), "y": float(i) ** 2, "status": status,
             "message": "", "finished_at": t0 + i} for i, k in enumerate(keys)]


def test_store_appends_atomically_and_the_latest_row_wins(tmp_path):
    with Store(tmp_path / "out") as store:
        store.append(rows(["a", "b"], status=FAILED))
        store.append(rows(["b", "c"], t0=100.0))           # b retried and now ok
        leftover = store.parts / ".tmp-part-x.parquet"      # as a killed writer leaves it
        leftover.write_bytes(b"partial")
    assert sorted(stored_status(tmp_path / "out").items()) == [("a", FAILED), ("b", OK), ("c", OK)]
    with Store(tmp_path / "out") as store:
        assert not leftover.exists()                        # cleaned on the next open
        table = store.consolidate(["c", "b", "a", "d"])
    assert table.column("key").to_pylist() == ["c", "b", "a"]
    assert table.column("grid_index").to_pylist() == [0, 1, 2]
    assert pq.read_table(tmp_path / "out" / "results.parquet").num_rows == 3
    assert read_parts(tmp_path / "out").num_rows == 4       # parts keep the history


def test_store_is_locked_while_a_sweep_writes(tmp_path):
    with Store(tmp_path / "out"):
        with pytest.raises(UserError, match="in use by another running sweep"):
            with Store(tmp_path / "out"):
                pass
    with Store(tmp_path / "out"):                           # released
        pass


def test_which_stored_points_are_computed_again():
    assert needs_computing(None, False) and needs_computing(LOST, False)
    assert not needs_computing(OK, True)
    assert not needs_computing(FAILED, False) and needs_computing(FAILED, True)


def test_mixed_schemas_of_parts_are_read_together(tmp_path):
    with Store(tmp_path / "out") as store:
        store.append([{"key": "a", "status": FAILED, "message": "boom", "finished_at": 1.0,
                       "growth": None}])
        store.append([{"key": "b", "status": OK, "message": "", "finished_at": 2.0,
                       "growth": -1.5, "frequency": 47.0}])
        table = store.consolidate(["a", "b"])
    values = table.column("growth").to_pylist()
    assert values[0] is None and values[1] == -1.5
    assert np.isnan(np.array(table.column("frequency").to_pylist(), float)[0])


def test_cli_lists_points_and_reports_bad_input_in_one_line(tmp_path, capsys):
    import json

    from trambogie.cli import main
    path = write(tmp_path, GRID)
    assert main(["sweep", str(path), "--list", "--json", "--out", str(tmp_path / "o")]) == 0
    listed = json.loads(capsys.readouterr().out)
    assert listed["compute"] == "minimal_linear" and len(listed["points"]) == 6
    assert all(p["stored"] is None for p in listed["points"])
    assert main(["sweep", str(tmp_path / "missing.toml")]) == 2
    assert "missing.toml: file not found" in capsys.readouterr().err
    assert main(["sweep", str(path), "--set", "mA=-1.0", "--list"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "'mA'" in err and "Traceback" not in err
    assert main(["sweep", str(path), "--scheduler", "tcp://127.0.0.1:1", "--workers", "2"]) == 2
    assert "--workers applies to the local cluster" in capsys.readouterr().err


def test_shipped_sweeps_load_by_name_and_list_their_description(tmp_path, monkeypatch):
    """Every preset is found by its name (as from an installed package) and `trambogie
    list sweeps` shows its ``description``; minimal_rv_map, run before map 1 exists, says
    which results it needs."""
    from trambogie.commands.listing import listing

    monkeypatch.chdir(tmp_path)
    rows = {r["name"]: r for r in listing(("sweeps",))["sweeps"]}
    assert {"curving_map", "self_excitation_map", "friction_map", "time_checks",
            "minimal_rv_map"} <= set(rows)
    for name, row in rows.items():
        spec = load_sweep(name)
        assert row["description"] == spec.description and spec.description, name
        if name == "minimal_rv_map":
            with pytest.raises(UserError, match=r"\[options\] curving results/sweeps/"
                                                r"self_excitation_map: no such file"):
                prepare(spec)
            continue
        assert prepare(spec).keys, name
