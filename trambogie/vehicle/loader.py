"""Read a model file in the vehicle format (``format = "trambogie-vehicle/1"``,
docs/model-format.md) into a :class:`~.description.Vehicle`, with overrides.

Steps: read the TOML; a file without ``format`` is the flat format of
:class:`trambogie.bogie.params.BogieParams` and is translated (:mod:`.flat`); name the
parts (defaults ``carbody``, ``bogie1``, ``axle1`` ...) and resolve ``like = "<sibling>"``
(a copy of the sibling's table, the keys given replacing its own; a sub-table with another
``type`` replaces the sibling's whole); index every key by its full dotted path; apply the
overrides (a full path, or a suffix that names one key of the structure in every instance
it matches); build each block's template parameters, checking type, unit and range.

A value is bare or ``{ value = ..., source = "...", unit = "..." }``: the source is kept
(:attr:`~.description.Element.sources`), the unit checked against the template's (never
converted).  Every error is one :class:`~trambogie.params.ParameterError` naming the file
(or the ``--set``/``model_overrides`` entry) and the key path.
"""

from __future__ import annotations

import copy
import dataclasses
import typing
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from trambogie import resources
from trambogie.params import ParameterError, check_value, parse_override, read_toml
from trambogie.vehicle import registry
from trambogie.vehicle.description import (AXLE_SLOTS, BOGIE_SLOTS, CARBODY_SLOTS, FORMAT,
                                           Axle, AxleKeys, Bogie, BogieKeys, CarBody, Element,
                                           Vehicle, VehicleKeys)

META_KEYS = {"value", "source", "unit"}
TOP_KEYS = {"format", "name", "description", "carbody", "bogie"}
# structural keys of a part's table besides its template's and its slots
PART_KEYS = {"carbody": {"name", "like", "type"},
             "bogie": {"name", "like", "carbody", "axle"},
             "axle": {"name", "like", "type"}}


def is_value_table(value: Any) -> bool:
    """An inline ``{ value = ..., source = ..., unit = ... }`` (not a sub-table)."""
    return isinstance(value, dict) and "value" in value and set(value) <= META_KEYS


def plain(value: Any) -> Any:
    """The value of a bare or annotated entry."""
    return value["value"] if is_value_table(value) else value


@dataclass
class _Key:
    """One key of the resolved tree: the table holding it, its name there, its generic key
    (the path with instance names replaced by their kind, for the suffix rule) and the
    parameter field checking it (None for the ``type`` key)."""

    table: dict
    key: str
    generic: str
    field: dataclasses.Field | None
    cls: type | None


def load_vehicle(path: str | Path, overrides: Iterable[str | tuple[str, Any]] = (),
                 origin: str | None = None) -> Vehicle:
    """Load a model file (a path or a shipped model's name) and apply overrides.

    Parameters
    ----------
    path : model file.
    overrides : ``NAME=VALUE`` strings or (name, value) pairs; NAME a full dotted path
        (``bogie1.axle1.wheel.hub_mass``) or a suffix naming one key of the structure
        (``hub_mass``, ``primary.ky``), applied to every instance it matches.
    origin : how the overrides were given, for messages (default ``--set NAME``).
    """
    path = resources.find("models", path)
    data = read_toml(path)
    return vehicle_from_data(data, str(path), overrides, origin)


def vehicle_from_data(data: dict, source: str, overrides: Iterable[str | tuple[str, Any]] = (),
                      origin: str | None = None) -> Vehicle:
    """:func:`load_vehicle` of TOML data already read from ``source``."""
    tree = resolve_tree(data, source)
    index = key_index(tree, source)
    for item in overrides:
        name, value = parse_override(item) if isinstance(item, str) else item
        index = apply_override(index, name, value, origin or f"--set {name}", tree, source)
    return build_vehicle(tree, source)


def resolve_tree(data: dict, source: str) -> dict:
    """The file's data with the flat format translated, parts named, ``like`` resolved
    and the structure checked (a deep copy; the caller's data is not changed)."""
    data = copy.deepcopy(data)
    if "format" not in data:
        from trambogie.vehicle.flat import flat_data_to_vehicle
        data = flat_data_to_vehicle(data, source)
    if data.get("format") != FORMAT:
        raise ParameterError(f"{source}: parameter 'format' = {data.get('format')!r}: this "
                             f"version reads {FORMAT!r}")
    unknown = set(data) - TOP_KEYS - {f.name for f in dataclasses.fields(VehicleKeys)}
    if unknown:
        raise ParameterError(f"{source}: unknown parameter {sorted(unknown)[0]!r} at the top "
                             f"level (known: carbody, bogie, {', '.join(_field_names(VehicleKeys))})")
    for kind in ("carbody", "bogie"):
        if not isinstance(data.get(kind), list) or not data[kind]:
            raise ParameterError(f"{source}: missing table [[{kind}]] (at least one)")
    data["carbody"] = _named_parts(data["carbody"], "carbody", "carbody", source)
    data["bogie"] = _named_parts(data["bogie"], "bogie", "bogie", source)
    for bogie in data["bogie"]:
        axles = bogie.get("axle")
        if not isinstance(axles, list) or not axles:
            raise ParameterError(f"{source}: {bogie['name']}: missing table [[bogie.axle]] "
                                 "(at least one)")
        bogie["axle"] = _named_parts(axles, "axle", f"{bogie['name']}.", source)
    return data


def _field_names(cls: type) -> list[str]:
    return [f.name for f in dataclasses.fields(cls)]


def _named_parts(parts: list, kind: str, prefix: str, source: str) -> list[dict]:
    """Name each table (default ``<kind><i>``, the single car body ``carbody``) and resolve
    ``like`` against the siblings before it or after it."""
    named: list[dict] = []
    for i, part in enumerate(parts, start=1):
        if not isinstance(part, dict):
            raise ParameterError(f"{source}: [[{kind}]] entry {i} must be a table")
        default = "carbody" if kind == "carbody" and len(parts) == 1 else f"{kind}{i}"
        name = part.get("name", default)
        if not (isinstance(name, str) and name and "." not in name):
            raise ParameterError(f"{source}: [[{kind}]] entry {i}: parameter 'name' = {name!r} "
                                 "must be a non-empty string without dots")
        named.append({**part, "name": name})
    names = [p["name"] for p in named]
    if len(set(names)) != len(names):
        raise ParameterError(f"{source}: two [[{kind}]] tables named "
                             f"{next(n for n in names if names.count(n) > 1)!r}")
    by_name = {p["name"]: p for p in named}
    out = []
    for part in named:
        out.append(_resolve_like(part, by_name, kind, prefix, source, ()))
    return out


def _resolve_like(part: dict, siblings: dict, kind: str, prefix: str, source: str,
                  chain: tuple[str, ...]) -> dict:
    like = part.get("like")
    if like is None:
        return part
    where = f"{source}: {_path(prefix, part['name'], kind)}.like"
    if like not in siblings:
        raise ParameterError(f"{where} = {like!r}: no sibling [[{kind}]] of that name "
                             f"(there are {', '.join(siblings)})")
    if like in chain or like == part["name"]:
        raise ParameterError(f"{where} = {like!r} makes a cycle")
    base = _resolve_like(siblings[like], siblings, kind, prefix, source, chain + (part["name"],))
    merged = _merge(copy.deepcopy(base), {k: v for k, v in part.items() if k != "like"})
    if kind == "bogie" and "axle" not in part:
        # a copied bogie keeps its sibling's axles, renamed under its own name
        merged["axle"] = copy.deepcopy(base.get("axle"))
    return merged


def _merge(base: dict, given: dict) -> dict:
    """``base`` with ``given``'s keys; a sub-table of the same ``type`` is merged key by
    key, one of another type replaces the sibling's."""
    for key, value in given.items():
        old = base.get(key)
        if (isinstance(value, dict) and isinstance(old, dict) and not is_value_table(value)
                and not is_value_table(old) and value.get("type", old.get("type")) == old.get("type")):
            base[key] = _merge(old, value)
        else:
            base[key] = value
    return base


def _path(prefix: str, name: str, kind: str) -> str:
    return name if kind == "carbody" else (name if kind == "bogie" else f"{prefix}{name}")


# ---- the index of keys -----------------------------------------------------------------
def _blocks(tree: dict):
    """(path, generic path, table, kind of template or None, structural keys class, slots)
    of every block of the tree, in file order."""
    yield "", "", tree, None, VehicleKeys, {}
    for car in tree["carbody"]:
        name = car["name"]
        yield name, "carbody", car, "carbody", None, CARBODY_SLOTS
        yield from _slot_blocks(car, name, "carbody", CARBODY_SLOTS)
    for bogie in tree["bogie"]:
        name = bogie["name"]
        yield name, "bogie", bogie, None, BogieKeys, BOGIE_SLOTS
        yield from _slot_blocks(bogie, name, "bogie", BOGIE_SLOTS)
        for axle in bogie["axle"]:
            path = f"{name}.{axle['name']}"
            yield path, "bogie.axle", axle, "wheelset", AxleKeys, AXLE_SLOTS
            yield from _slot_blocks(axle, path, "bogie.axle", AXLE_SLOTS)


def _slot_blocks(table: dict, path: str, generic: str, slots: dict):
    for slot, (kind, mount) in slots.items():
        if slot in table:
            yield f"{path}.{slot}", f"{generic}.{slot}", table[slot], kind, mount, {}


def _template_of(table: dict, kind: str, where: str):
    type_ = plain(table.get("type"))
    if type_ is None:
        raise ParameterError(f"{where}: missing parameter 'type' (a {kind} template: "
                             f"{', '.join(registry.types_of(kind))})")
    module = registry.template(kind, type_)
    if module is None:
        raise ParameterError(f"{where}.type = {type_!r}: unknown {kind} template (known: "
                             f"{', '.join(registry.types_of(kind))})")
    return module


def key_index(tree: dict, source: str) -> dict[str, _Key]:
    """{full dotted path: _Key} of every key a block may have (given or defaulted)."""
    index: dict[str, _Key] = {}
    for path, generic, table, kind, keys_cls, slots in _blocks(tree):
        if not isinstance(table, dict) or is_value_table(table):
            raise ParameterError(f"{source}: {path} must be a table")
        classes = [c for c in (keys_cls,) if c is not None]
        if kind is not None:
            classes.insert(0, _template_of(table, kind, f"{source}: {path}").Params)
            index[_join(path, "type")] = _Key(table, "type", _join(generic, "type"), None, None)
        for cls in classes:
            for f in dataclasses.fields(cls):
                index[_join(path, f.name)] = _Key(table, f.name, _join(generic, f.name), f, cls)
        known = set(_field_names_of(classes)) | set(slots) | {"type", "source"}
        known |= PART_KEYS.get(generic.rsplit(".", 1)[-1] if generic else "", set())
        if path == "":
            known |= TOP_KEYS
        for key in table:
            if key not in known:
                hint = f" (a {kind} of type {plain(table.get('type'))!r} has: " \
                       f"{', '.join(_field_names_of(classes))})" if kind else ""
                raise ParameterError(f"{source}: unknown parameter {_join(path, key)!r}{hint}")
        for slot in slots:
            if slot not in table:
                raise ParameterError(f"{source}: {path}: missing table [{_join(path, slot)}]")
    return index


def _field_names_of(classes) -> list[str]:
    return [f.name for cls in classes for f in dataclasses.fields(cls)]


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def matches(index: dict[str, _Key], name: str) -> list[str]:
    """Full paths that ``name`` (full path or dotted suffix) selects."""
    if name in index:
        return [name]
    return [p for p in index if p.endswith("." + name)]


def apply_override(index: dict[str, _Key], name: str, value: Any, origin: str,
                   tree: dict | None = None, source: str = "") -> dict[str, _Key]:
    """Set ``name`` (module docstring) to ``value`` in every instance it matches; the
    source metadata says where the value came from.  Returns the index, made anew from
    ``tree`` when a ``type`` changed (another template has other keys)."""
    found = matches(index, name)
    if not found:
        raise ParameterError(f"{origin}: unknown model parameter {name!r}")
    generic = sorted({index[p].generic for p in found})
    if len(generic) > 1:
        raise ParameterError(f"{origin}: {name!r} matches different keys: "
                             f"{', '.join(generic)}; give more of the path")
    for p in found:
        k = index[p]
        old = k.table.get(k.key)
        note = f"{origin}" + (f" (file: {old['source']})" if is_value_table(old)
                              and old.get("source") else "")
        k.table[k.key] = {"value": value, "source": note}
    if tree is not None and any(index[p].key == "type" for p in found):
        for p in found:  # the keys of the old template go with it
            table = index[p].table
            keep = set(_field_names(_template_of(table, _kind_of(index[p].generic),
                                                 f"{origin}: {p.rsplit('.', 1)[0]}").Params))
            old = {f.generic.rsplit(".", 1)[-1] for q, f in index.items()
                   if f.table is table and f.field is not None and f.cls is not None}
            for key in old - keep - _MOUNT_KEYS:
                table.pop(key, None)
        return key_index(tree, source)
    return index


_MOUNT_KEYS = {f.name for slots in (CARBODY_SLOTS, BOGIE_SLOTS, AXLE_SLOTS)
               for _, mount in slots.values() for f in dataclasses.fields(mount)}
_MOUNT_KEYS |= {"position", "name", "like", "carbody"}


def _kind_of(generic_type_path: str) -> str:
    """The template kind of a block from the generic path of its ``type`` key."""
    block = generic_type_path.rsplit(".", 1)[0]
    slot = block.rsplit(".", 1)[-1]
    for slots in (CARBODY_SLOTS, BOGIE_SLOTS, AXLE_SLOTS):
        if slot in slots:
            return slots[slot][0]
    return {"carbody": "carbody", "axle": "wheelset"}[slot]


def knows(tree: dict, source: str, name: str) -> bool:
    """True if ``name`` selects a key of the model (for routing ``--set``)."""
    return bool(matches(key_index(tree, source), name))


# ---- building the description ----------------------------------------------------------
def _params(cls: type, table: dict, path: str, source: str) -> tuple[Any, dict[str, str]]:
    """``cls`` from the keys of ``table`` it declares (type, check, unit), and the
    sources of those keys."""
    hints = typing.get_type_hints(cls)
    values, sources = {}, {}
    block_source = table.get("source")  # the block's note: the source of its keys without one
    if block_source is not None and not isinstance(block_source, str):
        raise ParameterError(f"{source}: parameter {_join(path, 'source')!r} must be a string")
    for f in dataclasses.fields(cls):
        if block_source:
            sources[f.name] = block_source
        if f.name not in table:
            if f.default is dataclasses.MISSING:
                raise ParameterError(f"{source}: missing parameter {_join(path, f.name)!r} "
                                     f"[{f.metadata.get('unit', '')}] ({f.metadata.get('doc', '')})")
            continue
        raw = table[f.name]
        where = source
        if is_value_table(raw):
            unit = raw.get("unit")
            declared = f.metadata.get("unit", "")
            if unit is not None and " ".join(str(unit).split()) != declared:
                raise ParameterError(f"{source}: parameter {_join(path, f.name)!r} has unit "
                                     f"{unit!r}; the template declares {declared!r} (units are "
                                     "checked, never converted)")
            if raw.get("source"):
                sources[f.name] = str(raw["source"])
                if str(raw["source"]).startswith(("--set", "model_overrides")):
                    where = str(raw["source"]).split(" (file:")[0]
        values[f.name] = check_value(f.name, plain(raw), f, hints,
                                     f"{where}: {path}" if path else where)
    obj = cls(**values)
    validate = getattr(obj, "validate", None)
    if validate is not None:
        validate(f"{source}: {path}" if path else source)
    return obj, sources


def _element(table: dict, path: str, kind: str, mount_cls: type | None, source: str) -> Element:
    module = _template_of(table, kind, f"{source}: {path}")
    params, sources = _params(module.Params, table, path, source)
    mount = None
    if mount_cls is not None:
        mount, more = _params(mount_cls, table, path, source)
        sources = {**sources, **more}
    return Element(path, kind, module.TYPE, module, params, mount, sources)


def build_vehicle(tree: dict, source: str) -> Vehicle:
    """The :class:`Vehicle` of a resolved and indexed tree."""
    top, top_sources = _params(VehicleKeys, tree, "", source)
    carbodies = []
    for car in tree["carbody"]:
        name = car["name"]
        carbodies.append(CarBody(name, _element(car, name, "carbody", None, source),
                                 _element(car["support"], f"{name}.support", "suspension",
                                          CARBODY_SLOTS["support"][1], source)))
    if len(carbodies) != 1:
        raise ParameterError(f"{source}: {len(carbodies)} [[carbody]] tables: this version "
                             "assembles one car body (on any number of bogies)")
    bogies = [_bogie(b, {c.name for c in carbodies}, carbodies[0].name, source)
              for b in tree["bogie"]]
    _check_order([b.position for b in bogies], [b.name for b in bogies], "bogie", source)
    vehicle = Vehicle(name=str(plain(tree.get("name", ""))),
                      description=str(plain(tree.get("description", ""))),
                      carbodies=tuple(carbodies), bogies=tuple(bogies),
                      axle_stiffness_scale=top.axle_stiffness_scale, cA_scale=top.cA_scale,
                      source=source, sources=top_sources)
    from trambogie.bogie.params import validate_axle
    from trambogie.vehicle.flat import SCALARS
    names = {flat: ".".join(key) for flat, key in SCALARS.items()}
    for axle in vehicle.axles:
        try:
            validate_axle(axle.view(vehicle.axle_stiffness_scale), f"{source}: {axle.name}",
                          names)
        except ParameterError as exc:
            raise ParameterError(_with_origin(str(exc), axle)) from None
    return vehicle


def _with_origin(text: str, axle) -> str:
    """An axle check's message with where the offending value came from, when that was an
    override (``--set axle_elements=1000`` is reported under the key it became,
    ``axlebridge.elements``: say which option set it)."""
    blocks = (("", axle.wheelset), ("axlebridge.", axle.axlebridge), ("primary.", axle.primary),
              ("wheel.", axle.wheel))
    for prefix, element in blocks:
        for key, origin in element.sources.items():
            if f"'{prefix}{key}'" in text and origin.startswith(("--set", "model_overrides")):
                return f"{text} (set by {origin.split(' (file:')[0]})"
    return text


def _bogie(table: dict, carbody_names: set[str], default_carbody: str, source: str) -> Bogie:
    name = table["name"]
    keys, sources = _params(BogieKeys, table, name, source)
    carbody = plain(table.get("carbody", default_carbody))
    if carbody not in carbody_names:
        raise ParameterError(f"{source}: {name}.carbody = {carbody!r}: no [[carbody]] of that "
                             f"name ({', '.join(sorted(carbody_names))})")
    axles = []
    for axle in table["axle"]:
        path = f"{name}.{axle['name']}"
        position, more = _params(AxleKeys, axle, path, source)
        slots = {slot: _element(axle[slot], f"{path}.{slot}", kind, mount, source)
                 for slot, (kind, mount) in AXLE_SLOTS.items()}
        axles.append(Axle(path, position.position, _element(axle, path, "wheelset", None, source),
                          slots["axlebridge"], slots["primary"], slots["wheel"], more))
    _check_order([a.position for a in axles], [a.name for a in axles], "axle", source)
    return Bogie(name, carbody, keys.position,
                 _element(table["frame"], f"{name}.frame", "frame", None, source),
                 _element(table["secondary"], f"{name}.secondary", "suspension",
                          BOGIE_SLOTS["secondary"][1], source),
                 tuple(axles), sources)


def _check_order(positions: list[float], names: list[str], kind: str, source: str) -> None:
    """Parts are numbered in the running direction: the first leads."""
    pairs = list(zip(names, positions, strict=True))
    for (a, pa), (b, pb) in zip(pairs[:-1], pairs[1:], strict=True):
        if not pb < pa:
            raise ParameterError(f"{source}: {kind} {b!r} (position {pb:g} m) must be behind "
                                 f"{a!r} (position {pa:g} m): [[{kind}]] tables are listed in "
                                 "the running direction, the leading one first")
