"""Sweep files: which point function, on which base, over which parameter grid.

A sweep file (a path, or the name of a shipped one in ``trambogie/data/sweeps``) is TOML::

    name = "curving_map"                 # default: the file name without .toml
    description = "one line"
    compute = "curving"                  # the point function (trambogie.sweep.kinds.KINDS)
    base = "../scenarios/curve_entry_r25_4ms.toml"   # scenario or model file, relative to
                                         # this file (the kind says which)
    batch_size = 1                       # points per task (default: the kind's)
    where = "speed > 0.2"                # optional: keep only the points where it is true

    [axes.radius]                        # one table per axis; the grid is their product,
    start = 15.0                         # the first axis outermost
    stop = 1000.0
    num = 20
    scale = "log"                        # "linear" (default) or "log" (geometric spacing)

    [axes.A]
    values = [0.2, 0.36, 0.46]           # or an explicit list

    [[points]]                           # optional: listed points (each a table of values);
    radius = 25.0                        # the grid is then the listed points times the
    speed = 4.0                          # product of the axes (if any)

    [derived]                            # values computed per point, in file order
    speed = "speed_fraction * sqrt(0.65 * radius)"

    [set]                                # the same value at every point (like --set)
    mu0 = 0.35

    [options]                            # settings of the point function (its docstring)
    settle_max = 4.0

Every name of ``[axes]``, ``[set]`` and ``[derived]`` is a column of the results table.
A name is passed to the point function's base (scenario, contact or model parameter) if
the base knows it; a name the base does not know is *auxiliary* and allowed only if a
``[derived]`` expression or ``where`` uses it (e.g. ``speed_fraction`` above).  Axis values
are rounded to 12 significant digits so that the same file gives the same points (and
result keys) on every machine.  Expressions: :mod:`trambogie.sweep.expressions`.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from trambogie.params import ParameterError, parse_override, read_toml
from trambogie.sweep.expressions import Expression

TOP_KEYS = ("name", "description", "compute", "base", "batch_size", "where", "axes",
            "points", "derived", "set", "options")
AXIS_KEYS = ("values", "start", "stop", "num", "scale")
SCALES = ("linear", "log")
MAX_POINTS = 1_000_000
SIGNIFICANT = 12  # digits kept of generated axis values


def _rounded(x: float) -> float:
    return float(f"{x:.{SIGNIFICANT}g}")


@dataclass(frozen=True)
class Axis:
    """One parameter axis: its values in grid order (``spacing`` for the record)."""

    name: str
    values: tuple[Any, ...]
    start: float | None = None
    stop: float | None = None
    scale: str = "linear"

    @property
    def num(self) -> int:
        return len(self.values)

    def resampled(self, num: int, where: str) -> Axis:
        """The same range with ``num`` points (``--num``); explicit value lists cannot."""
        if self.start is None:
            raise ParameterError(f"{where}: axis {self.name!r} is a list of values; --num "
                                 "needs an axis given by start, stop and num")
        return _range_axis(self.name, self.start, self.stop, num, self.scale, where)

    def as_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"name": self.name, "values": list(self.values),
                               "scale": self.scale}
        if self.start is not None:
            out.update(start=self.start, stop=self.stop, num=self.num)
        return out


def _range_axis(name: str, start: Any, stop: Any, num: Any, scale: str, where: str) -> Axis:
    for key, value in (("start", start), ("stop", stop)):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ParameterError(f"{where}: axis {name!r}: {key!r} must be a finite number, "
                                 f"got {value!r}")
    if isinstance(num, bool) or not isinstance(num, int) or num < 1:
        raise ParameterError(f"{where}: axis {name!r}: 'num' must be an integer >= 1, got {num!r}")
    if scale not in SCALES:
        raise ParameterError(f"{where}: axis {name!r}: 'scale' must be one of "
                             f"{', '.join(SCALES)}, got {scale!r}")
    if scale == "log" and not (start > 0 and stop > 0):
        raise ParameterError(f"{where}: axis {name!r}: a log axis needs start and stop > 0, "
                             f"got {start!r} and {stop!r}")
    if num == 1:
        values = (float(start),)
    else:
        grid = (np.geomspace(start, stop, num) if scale == "log"
                else np.linspace(start, stop, num))
        values = tuple(_rounded(v) for v in grid)
    return Axis(name, values, float(start), float(stop), scale)


def _axis(name: str, table: Any, where: str) -> Axis:
    if not isinstance(table, dict):
        raise ParameterError(f"{where}: [axes.{name}] must be a table, got {table!r}")
    unknown = [k for k in table if k not in AXIS_KEYS]
    if unknown:
        raise ParameterError(f"{where}: [axes.{name}]: unknown key {unknown[0]!r} "
                             f"(known: {', '.join(AXIS_KEYS)})")
    if "values" in table:
        extra = [k for k in ("start", "stop", "num") if k in table]
        if extra:
            raise ParameterError(f"{where}: [axes.{name}]: give either 'values' or "
                                 f"start/stop/num, not both ({extra[0]!r})")
        values = table["values"]
        if not isinstance(values, list) or not values:
            raise ParameterError(f"{where}: [axes.{name}]: 'values' must be a non-empty "
                                 f"array, got {values!r}")
        if len(set(map(repr, values))) != len(values):
            raise ParameterError(f"{where}: [axes.{name}]: 'values' repeats a value")
        for v in values:
            if isinstance(v, (dict, list)):
                raise ParameterError(f"{where}: [axes.{name}]: values must be numbers, "
                                     f"strings or booleans, got {v!r}")
        return Axis(name, tuple(values), scale=table.get("scale", "linear"))
    missing = [k for k in ("start", "stop", "num") if k not in table]
    if missing:
        raise ParameterError(f"{where}: [axes.{name}]: missing {missing[0]!r} "
                             "(give 'values' or start, stop and num)")
    return _range_axis(name, table["start"], table["stop"], table["num"],
                       table.get("scale", "linear"), where)


@dataclass(frozen=True)
class Point:
    """One point of a sweep: its position in the grid order and its parameter values."""

    index: int
    params: dict[str, Any]


@dataclass(frozen=True)
class SweepSpec:
    """A loaded sweep file (see the module docstring); ``base`` is an absolute path."""

    path: Path
    name: str
    description: str
    compute: str
    base: Path
    axes: tuple[Axis, ...]
    listed: tuple[dict[str, Any], ...] = ()
    derived: tuple[tuple[str, Expression], ...] = ()
    fixed: dict[str, Any] = field(default_factory=dict)
    where: Expression | None = None
    options: dict[str, Any] = field(default_factory=dict)
    batch_size: int | None = None

    @property
    def names(self) -> list[str]:
        """Parameter columns: listed-point values, axes, fixed values, derived values."""
        listed = list(self.listed[0]) if self.listed else []
        return (listed + [a.name for a in self.axes] + list(self.fixed)
                + [n for n, _ in self.derived])

    @property
    def expression_names(self) -> set[str]:
        """Names read by ``[derived]`` or ``where``."""
        used: set[str] = set()
        for _, expr in self.derived:
            used.update(expr.names)
        if self.where is not None:
            used.update(self.where.names)
        return used

    @property
    def grid_size(self) -> int:
        return max(len(self.listed), 1) * math.prod(a.num for a in self.axes)

    def points(self) -> list[Point]:
        """The points of the grid (``where`` applied), in grid order."""
        return list(self._iter_points())

    def _iter_points(self) -> Iterator[Point]:
        index = 0
        for listed, combo in itertools.product(self.listed or ({},),
                                               itertools.product(*(a.values for a in self.axes))):
            values = dict(listed)
            values.update(zip((a.name for a in self.axes), combo, strict=True))
            values.update(self.fixed)
            for name, expr in self.derived:
                values[name] = _plain(expr(values))
            if self.where is not None and not self.where(values):
                continue
            yield Point(index, values)
            index += 1

    def with_overrides(self, overrides: Iterable[str] = (),
                       nums: Iterable[str] = ()) -> SweepSpec:
        """``--set NAME=VALUE`` (a fixed value; on an axis: the axis pinned to that value)
        and ``--num AXIS=N`` (resample a start/stop axis)."""
        axes = {a.name: a for a in self.axes}
        fixed = dict(self.fixed)
        derived = {n for n, _ in self.derived}
        for text in overrides:
            name, value = parse_override(text)
            if name in derived:
                raise ParameterError(f"--set {name}: {name!r} is a [derived] value of "
                                     f"{self.path}; set the names its expression uses")
            if self.listed and name in self.listed[0]:
                raise ParameterError(f"--set {name}: {name!r} is set by the [[points]] of "
                                     f"{self.path}")
            if name in axes:
                axes[name] = Axis(name, (value,))
            else:
                fixed[name] = value
        for text in nums:
            name, num = parse_override(text)
            if name not in axes:
                raise ParameterError(f"--num {text}: {name!r} is not an axis of {self.path} "
                                     f"(axes: {', '.join(axes)})")
            axes[name] = axes[name].resampled(num, f"--num {text}")
        return replace(self, axes=tuple(axes.values()), fixed=fixed)

    def as_dict(self) -> dict[str, Any]:
        """The resolved sweep definition (written beside the results as manifest.json)."""
        return {"name": self.name, "description": self.description, "compute": self.compute,
                "source": str(self.path), "base": str(self.base),
                "axes": [a.as_dict() for a in self.axes], "points": list(self.listed),
                "derived": {n: e.text for n, e in self.derived}, "set": dict(self.fixed),
                "where": self.where.text if self.where is not None else None,
                "options": dict(self.options), "batch_size": self.batch_size}


def _plain(value: Any) -> Any:
    """Expression results as plain Python scalars (floats rounded like axis values)."""
    if isinstance(value, bool):
        return value
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return _rounded(float(value))
    return value


def _listed(points: Any, where: str) -> tuple[dict[str, Any], ...]:
    """The ``[[points]]`` tables: each a table of scalars, all with the same names."""
    if not isinstance(points, list) or not all(isinstance(p, dict) for p in points):
        raise ParameterError(f"{where}: 'points' must be an array of tables [[points]]")
    for k, point in enumerate(points):
        if set(point) != set(points[0]):
            raise ParameterError(f"{where}: [[points]] number {k + 1} sets "
                                 f"{sorted(point)}, the first one {sorted(points[0])}: every "
                                 "listed point must set the same names")
        for name, value in point.items():
            if isinstance(value, (dict, list)):
                raise ParameterError(f"{where}: [[points]] number {k + 1}: {name!r} must be "
                                     f"a number, string or boolean, got {value!r}")
    return tuple(dict(p) for p in points)


def _check_names(expr: Expression, known: set[str], where: str) -> None:
    unknown = [n for n in expr.names if n not in known]
    if unknown:
        raise ParameterError(f"{where}: {expr.text!r} uses {unknown[0]!r}, which is not an "
                             "axis, a [set] value or an earlier [derived] value")


def _base_file(spec: str, folder: Path) -> Path:
    """The base file: a path relative to the sweep file, or a shipped scenario or model name."""
    from trambogie import resources
    for kind in ("scenarios", "models"):
        path = resources.locate(kind, spec, base=folder)
        if path.is_file():
            return path.resolve()
    return (folder / spec).resolve()


def load_sweep(path: str | Path) -> SweepSpec:
    """Read and check a sweep file; every problem is a :class:`ParameterError` naming it."""
    from trambogie import resources
    path = resources.find("sweeps", path)
    if path.is_dir():
        raise ParameterError(f"{path}: is a directory, expected a sweep file (.toml)")
    data = read_toml(path)
    where = str(path)
    unknown = [k for k in data if k not in TOP_KEYS]
    if unknown:
        raise ParameterError(f"{where}: unknown key {unknown[0]!r} (known: {', '.join(TOP_KEYS)})")
    for key in ("compute", "base"):
        if not isinstance(data.get(key), str):
            raise ParameterError(f"{where}: {key!r} must be given as a string"
                                 + (f", got {data[key]!r}" if key in data else ""))
    base = _base_file(data["base"], path.resolve().parent)
    if not base.is_file():
        raise ParameterError(f"{where}: 'base' file {data['base']!r} not found (looked at {base})")
    axes_table = data.get("axes", {})
    listed = _listed(data.get("points", []), where)
    if not isinstance(axes_table, dict) or not (axes_table or listed):
        raise ParameterError(f"{where}: needs at least one axis table [axes.NAME] or a list "
                             "of [[points]]")
    axes = tuple(_axis(name, table, where) for name, table in axes_table.items())
    tables = {}
    for key in ("derived", "set", "options"):
        tables[key] = data.get(key, {})
        if not isinstance(tables[key], dict):
            raise ParameterError(f"{where}: {key!r} must be a table [{key}]")
    derived = tuple((name, Expression(text, f"{where}: [derived] {name}"))
                    for name, text in tables["derived"].items())
    names = (list(listed[0]) if listed else []) + [a.name for a in axes] + list(tables["set"])
    names += [n for n, _ in derived]
    dup = [n for n in names if names.count(n) > 1]
    if dup:
        raise ParameterError(f"{where}: {dup[0]!r} is defined twice (axes, [set] and "
                             "[derived] names must be distinct)")
    known = {a.name for a in axes} | set(tables["set"]) | set(listed[0] if listed else ())
    for name, expr in derived:
        _check_names(expr, known, f"{where}: [derived] {name}")
        known.add(name)
    cond = data.get("where")
    if cond is not None:
        _check_names(Expression(cond, f"{where}: where"), known, f"{where}: where")
    batch = data.get("batch_size")
    if batch is not None and (isinstance(batch, bool) or not isinstance(batch, int) or batch < 1):
        raise ParameterError(f"{where}: 'batch_size' must be an integer >= 1, got {batch!r}")
    spec = SweepSpec(
        path=path, name=str(data.get("name") or path.stem),
        description=str(data.get("description", "")), compute=data["compute"], base=base,
        axes=axes, listed=listed, derived=derived, fixed=dict(tables["set"]),
        where=Expression(cond, f"{where}: where") if cond is not None else None,
        options=dict(tables["options"]), batch_size=batch)
    if spec.grid_size > MAX_POINTS:
        raise ParameterError(f"{where}: the grid has {spec.grid_size} points, more than "
                             f"{MAX_POINTS}")
    return spec
