"""Write a vehicle as a model file (``trambogie-vehicle/1``): the resolved ``model.toml``
of every run and the calibration's model file.  Every key of every template is written
(defaults included), with its source as ``{ value = ..., source = "..." }`` where it has
one, so that a run's ``model.toml`` says where each number came from."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from trambogie.vehicle.description import FORMAT, Element, Vehicle, VehicleKeys


def _entry(value: Any, source: str | None, unit: str = "") -> Any:
    value = list(value) if isinstance(value, tuple) else value
    if not source:
        return value
    out = {"value": value}
    if unit:
        out["unit"] = unit
    out["source"] = source
    return out


def _fields(obj: Any, sources) -> dict[str, Any]:
    return {f.name: _entry(getattr(obj, f.name), sources.get(f.name), f.metadata.get("unit", ""))
            for f in dataclasses.fields(obj)}


def element_table(e: Element) -> dict[str, Any]:
    """The keys of one element: ``type``, its template's, its mount's."""
    out: dict[str, Any] = {"type": e.type, **_fields(e.params, e.sources)}
    if e.mount is not None:
        out.update(_fields(e.mount, e.sources))
    return out


def vehicle_tables(vehicle: Vehicle) -> dict[str, Any]:
    """The vehicle as nested data (the structure of a model file)."""
    top = VehicleKeys(axle_stiffness_scale=vehicle.axle_stiffness_scale,
                      cA_scale=vehicle.cA_scale)
    out: dict[str, Any] = {"format": FORMAT, "name": vehicle.name,
                           "description": vehicle.description, **_fields(top, vehicle.sources)}
    out["carbody"] = [{"name": c.name, **element_table(c.body), "support": element_table(c.support)}
                      for c in vehicle.carbodies]
    out["bogie"] = []
    for b in vehicle.bogies:
        axles = []
        for a in b.axles:
            axles.append({"name": a.name.split(".", 1)[1],
                          "position": _entry(a.position, a.sources.get("position"), "m"),
                          **element_table(a.wheelset),
                          "axlebridge": element_table(a.axlebridge),
                          "primary": element_table(a.primary), "wheel": element_table(a.wheel)})
        out["bogie"].append({"name": b.name, "carbody": b.carbody,
                             "position": _entry(b.position, b.sources.get("position"), "m"),
                             "frame": element_table(b.frame),
                             "secondary": element_table(b.secondary), "axle": axles})
    return out


def describe(vehicle: Vehicle) -> list[dict[str, Any]]:
    """One row per key of the vehicle (``--list-parameters``): name (full dotted path),
    section (the block), unit, check, bounds, doc, value and source ("" if none)."""
    rows = []

    def add(path: str, obj: Any, sources) -> None:
        for f in dataclasses.fields(obj):
            rows.append({"name": f"{path}.{f.name}" if path else f.name, "section": path,
                         "unit": f.metadata.get("unit", ""), "check": f.metadata.get("check", "any"),
                         "bounds": f.metadata.get("bounds"), "doc": f.metadata.get("doc", ""),
                         "value": _plain(getattr(obj, f.name)), "source": sources.get(f.name, "")})

    add("", VehicleKeys(axle_stiffness_scale=vehicle.axle_stiffness_scale,
                        cA_scale=vehicle.cA_scale), vehicle.sources)
    for e in vehicle.elements():
        add(e.path, e.params, e.sources)
        if e.mount is not None:
            add(e.path, e.mount, e.sources)
    return rows


def _plain(value: Any) -> Any:
    return list(value) if isinstance(value, tuple) else value


def dump(data: dict[str, Any], header: str = "") -> str:
    """TOML text of vehicle data: top-level keys, then ``[[carbody]]`` and ``[[bogie]]``
    with their sub-tables and ``[[bogie.axle]]`` (the order TOML needs: a sub-table header
    refers to the last array element above it)."""
    lines = [f"# {line}" if line else "#" for line in header.splitlines()] if header else []
    lines += _keys(data)
    for kind in ("carbody", "bogie"):
        for part in data.get(kind, []):
            lines += _array_table(kind, part)
    return "\n".join(lines) + "\n"


def _array_table(prefix: str, part: dict[str, Any]) -> list[str]:
    lines = ["", f"[[{prefix}]]"] + _keys(part)
    for key, value in part.items():
        if isinstance(value, dict) and "value" not in value:
            lines += ["", f"[{prefix}.{key}]"] + _keys(value)
    for key, value in part.items():
        if isinstance(value, list) and value and isinstance(value[0], dict):
            for sub in value:
                lines += _array_table(f"{prefix}.{key}", sub)
    return lines


def _keys(table: dict[str, Any]) -> list[str]:
    out = []
    for key, value in table.items():
        if isinstance(value, dict) and "value" not in value:
            continue
        if isinstance(value, list) and value and isinstance(value[0], dict):
            continue
        if key in ("carbody", "bogie") and isinstance(value, list):
            continue
        out.append(f"{key} = {value_text(value)}")
    return out


def value_text(value: Any) -> str:
    """One TOML value (inline tables for annotated values)."""
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{k} = {value_text(v)}" for k, v in value.items()) + " }"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        if isinstance(value, float) and not math.isfinite(value):
            return "nan" if value != value else ("inf" if value > 0 else "-inf")
        return repr(value)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(value_text(v) for v in value) + "]"
    raise TypeError(f"cannot write {value!r} as TOML")
