"""Names of a vehicle's parts and the roles they play on a given track (issue 12, contract §1).

A vehicle has car bodies, bogies and axles, each named in its model file; the defaults are
``carbody``, ``bogie1``, ``bogie2``, ... and within a bogie ``axle1``, ``axle2``, ...
numbered in the running direction (``axle1`` leads).  Sides are ``left`` / ``right`` (track
y to the left).  From these the names of the results:

- axle ``<bogie>.<axle>`` (``bogie1.axle1``), wheel ``<axle name>.<side>``
  (``bogie1.axle1.left``);
- bodies ``<carbody>``, ``<bogie>.frame``, ``<axle name>`` (axlebridge / axle carrier),
  ``<wheel>.hub`` and ``<wheel>.rim`` (resilient wheel) or ``<wheel>.wheel`` (rigid wheel);
- sample keys ``<quantity>.<part>`` (``aoa.bogie1.axle1``,
  ``contact.bogie1.axle1.left.normal_force``): a quantity name never holds a dot, so a key
  splits at its *first* dot (:func:`split_key`).

A part's *role* depends on the track and the running direction, not on its name: the
**leading axle** is the first in the running direction, the **trailing axle** the last one
of the leading bogie, and the **inner** wheels are those on the curve's side (left in a left
curve).  :func:`resolve_roles` maps the roles that the metrics, the reduction and the
figures speak of ("the inner leading wheel", Zehetbauer et al. 2023, sec. 2) to part names.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from trambogie.params import ParameterError

SIDES = ("left", "right")
CARBODY = "carbody"
FRAME = "frame"
# suffixes of a wheel's bodies: a resilient wheel has a hub and a rim, a rigid one one body
RESILIENT_PARTS = ("hub", "rim")
RIGID_PARTS = ("wheel",)
ROLE_KEYS = ("leading_axle", "trailing_axle", "inner_leading_wheel", "outer_leading_wheel",
             "inner_trailing_wheel", "outer_trailing_wheel")


def bogie_name(index: int) -> str:
    """Default name of bogie number ``index`` (1-based, in the running direction)."""
    return f"bogie{index}"


def axle_name(bogie: str, axle: str | int) -> str:
    """``<bogie>.<axle>``; an int ``axle`` is the default ``axle<n>`` (1-based)."""
    local = f"axle{axle}" if isinstance(axle, int) else axle
    return f"{bogie}.{local}"


def wheel_name(axle: str, side: str) -> str:
    """``<axle name>.<side>`` for side ``left`` or ``right``."""
    if side not in SIDES:
        raise ParameterError(f"names: side {side!r} must be one of {', '.join(SIDES)}")
    return f"{axle}.{side}"


def frame_name(bogie: str) -> str:
    """Body name of a bogie's frame."""
    return f"{bogie}.{FRAME}"


def bogie_of(axle: str) -> str:
    """The bogie of axle name ``<bogie>.<axle>``."""
    bogie, dot, _ = axle.rpartition(".")
    if not dot:
        raise ParameterError(f"names: axle name {axle!r} is not '<bogie>.<axle>'")
    return bogie


def axle_of(wheel: str) -> str:
    """The axle of wheel name ``<axle name>.<side>``."""
    axle, dot, side = wheel.rpartition(".")
    if not dot or side not in SIDES:
        raise ParameterError(f"names: wheel name {wheel!r} is not '<axle name>.left|right'")
    return axle


def side_of(wheel: str) -> str:
    """``left`` or ``right``: the side of wheel name ``<axle name>.<side>``."""
    axle_of(wheel)  # checks the form
    return wheel.rpartition(".")[2]


def default_axle_names(axles_per_bogie: Sequence[int] = (2,)) -> tuple[str, ...]:
    """Axle names of a vehicle with the default bogie and axle names, in running order:
    ``axles_per_bogie[i]`` axles on ``bogie<i+1>``."""
    return tuple(axle_name(bogie_name(i + 1), k + 1)
                 for i, n in enumerate(axles_per_bogie) for k in range(n))


def wheel_names(axle_names: Iterable[str]) -> tuple[str, ...]:
    """Wheel names per axle in the order of ``axle_names``, left then right."""
    return tuple(wheel_name(a, s) for a in axle_names for s in SIDES)


def bogie_names(axle_names: Iterable[str]) -> tuple[str, ...]:
    """The bogies of ``axle_names`` in order of first appearance."""
    return tuple(dict.fromkeys(bogie_of(a) for a in axle_names))


def wheel_body_names(wheel: str, resilient: bool = True) -> tuple[str, ...]:
    """Body names of one wheel: ``<wheel>.hub``, ``<wheel>.rim`` or ``<wheel>.wheel``."""
    return tuple(f"{wheel}.{part}" for part in (RESILIENT_PARTS if resilient else RIGID_PARTS))


def body_names(axle_names: Sequence[str], carbodies: Sequence[str] = (CARBODY,),
               resilient: bool = True) -> tuple[str, ...]:
    """Body names of a vehicle: car bodies, bogie frames, axles, then each wheel's bodies
    (hub and rim of a resilient wheel, in the order of :func:`wheel_names`)."""
    names = list(carbodies) + [frame_name(b) for b in bogie_names(axle_names)]
    names += list(axle_names)
    for w in wheel_names(axle_names):
        names += wheel_body_names(w, resilient)
    return tuple(names)


BODY_KINDS = ("carbody", FRAME, "axle") + RESILIENT_PARTS + RIGID_PARTS


def body_kind(body: str, axle_names: Iterable[str] = ()) -> str:
    """What body name ``body`` names: ``frame`` (``<bogie>.frame``), ``hub``, ``rim`` or
    ``wheel`` (``<wheel>.<part>``), ``axle`` (one of ``axle_names``; without them, any
    ``<bogie>.axle<n>``), else ``carbody`` (a name without a dot)."""
    head, dot, last = body.rpartition(".")
    if dot and last == FRAME:
        return FRAME
    if dot and last in RESILIENT_PARTS + RIGID_PARTS and head.rpartition(".")[2] in SIDES:
        return last
    axles = set(axle_names)
    if body in axles or (not axles and dot and last.startswith("axle")):
        return "axle"
    return "carbody" if not dot else "other"


def wheel_of_body(body: str) -> str:
    """The wheel of a wheel body ``<wheel>.hub|rim|wheel``."""
    wheel, _, part = body.rpartition(".")
    if part not in RESILIENT_PARTS + RIGID_PARTS:
        raise ParameterError(f"names: body {body!r} is not a wheel's hub, rim or wheel")
    axle_of(wheel)
    return wheel


def role_label(part: str, roles: Mapping[str, str]) -> str:
    """``part`` with the roles it plays, for labels: ``bogie1.axle1.left (inner leading)``."""
    played = [k.removesuffix("_wheel").removesuffix("_axle").replace("_", " ")
              for k, v in roles.items() if v == part]
    return f"{part} ({', '.join(played)})" if played else part


def split_key(key: str) -> tuple[str, str]:
    """(quantity, part) of a sample key ``<quantity>.<part>``; part '' for a key without a
    part (``t``, ``yRc_dot``)."""
    quantity, _, part = key.partition(".")
    return quantity, part


def resolve_roles(axle_names: Sequence[str], curve_direction: str,
                  reverse: bool = False) -> dict[str, str]:
    """Part names of the roles on a curve.

    Parameters
    ----------
    axle_names : axle names in running order of the vehicle as written (``<bogie>.<axle>``,
        the leading bogie's axles first).
    curve_direction : ``left`` or ``right``: the curve's direction (its inner side).
    reverse : True if the vehicle runs the other way (the last axle leads).

    Returns
    -------
    dict with the keys of :data:`ROLE_KEYS`: ``leading_axle`` (first axle in the running
    direction), ``trailing_axle`` (last axle of the leading bogie; of a single-axle bogie, the
    next axle of the vehicle), ``inner_leading_wheel``, ``outer_leading_wheel``,
    ``inner_trailing_wheel``, ``outer_trailing_wheel`` (inner = the curve side).  A vehicle
    with one axle has no trailing roles.
    """
    axles = list(axle_names)[::-1] if reverse else list(axle_names)
    if not axles:
        raise ParameterError("names: the vehicle has no axles")
    if curve_direction not in SIDES:
        raise ParameterError(f"names: curve direction {curve_direction!r} must be one of "
                         f"{', '.join(SIDES)}")
    if len(set(axles)) != len(axles):
        raise ParameterError(f"names: axle names {axles} are not unique")
    inner = curve_direction
    outer = SIDES[1 - SIDES.index(inner)]
    leading = axles[0]
    bogie = bogie_of(leading)
    same_bogie = [a for a in axles[1:] if bogie_of(a) == bogie]
    roles = {"leading_axle": leading,
             "inner_leading_wheel": wheel_name(leading, inner),
             "outer_leading_wheel": wheel_name(leading, outer)}
    trailing = same_bogie[-1] if same_bogie else (axles[1] if len(axles) > 1 else None)
    if trailing is not None:
        roles.update(trailing_axle=trailing,
                     inner_trailing_wheel=wheel_name(trailing, inner),
                     outer_trailing_wheel=wheel_name(trailing, outer))
    return {k: roles[k] for k in ROLE_KEYS if k in roles}


def roles_table(roles: Mapping[str, str]) -> list[list[str]]:
    """``roles`` as rows [role, part] (the (R, 2) string array ``roles`` of timeseries.npz)."""
    return [[k, str(v)] for k, v in roles.items()]


def roles_of(data: Mapping[str, Any], curve_direction: str | None = None) -> dict[str, str]:
    """The roles of a run's results: its ``roles`` (the summary's dict or the (R, 2) array of
    timeseries.npz), else resolved from its ``axle_names`` (else those of its
    ``wheel_names``) and ``curve_direction``."""
    table = data.get("roles")
    if table is not None and len(table):
        if isinstance(table, Mapping):
            return {str(k): str(v) for k, v in table.items()}
        return {str(k): str(v) for k, v in table}
    axles = [str(a) for a in data.get("axle_names", ())]
    if not axles:
        axles = list(dict.fromkeys(axle_of(str(w)) for w in data.get("wheel_names", ())))
    if not axles or curve_direction is None:
        raise ParameterError("names: the results hold no 'roles' (nor 'axle_names' and a curve "
                             "direction to resolve them)")
    return resolve_roles(axles, curve_direction)


def part_names(model: Any) -> dict[str, list]:
    """The names a run's results carry (docs/results-format.md): ``axle_names``,
    ``wheel_names``, ``body_names`` (lists) and ``roles`` (rows of :func:`roles_table`) of a
    model exposing them (contract §1)."""
    return {"axle_names": list(model.axle_names), "wheel_names": list(model.wheel_names),
            "body_names": list(model.body_names), "roles": roles_table(model.roles)}


def summary_names(static: Mapping[str, Any]) -> dict[str, Any]:
    """The names of :func:`part_names` for summary.json (``roles`` as a dict); empty if the
    model was never built."""
    out: dict[str, Any] = {k: [str(x) for x in static[k]]
                           for k in ("axle_names", "wheel_names", "body_names") if k in static}
    if "roles" in static:
        out["roles"] = roles_of(static)
    return out


# Part names of results written before issue 12 (one bogie: "leading"/"trailing" axles,
# "leading_left" wheels, "hub_leading_left" bodies), mapped on load (:func:`upgrade_legacy`).
_LEGACY_AXLES = dict(zip(("leading", "trailing"), default_axle_names((2,)), strict=True))
LEGACY_PARTS: dict[str, str] = {"frame": frame_name(bogie_name(1)), **_LEGACY_AXLES}
for _old, _new in _LEGACY_AXLES.items():
    LEGACY_PARTS[f"axle_{_old}"] = _new
    for _side in SIDES:
        LEGACY_PARTS[f"{_old}_{_side}"] = wheel_name(_new, _side)
        for _part in RESILIENT_PARTS:
            LEGACY_PARTS[f"{_part}_{_old}_{_side}"] = f"{wheel_name(_new, _side)}.{_part}"


def legacy_key(key: str) -> str:
    """The sample key of today for a key of results written before issue 12
    (``contact.leading_left.normal_force`` -> ``contact.bogie1.axle1.left.normal_force``);
    other keys unchanged."""
    quantity, part = split_key(key)
    old, dot, rest = part.partition(".")
    new = LEGACY_PARTS.get(old)
    return key if new is None else f"{quantity}.{new}{dot}{rest}"


def upgrade_legacy(data: Mapping[str, Any]) -> dict[str, Any]:
    """Results arrays with pre-issue-12 keys and part names renamed (:func:`legacy_key`,
    the values of ``wheel_names`` and ``body_names``) and ``axle_names`` added; results of
    today are returned unchanged (as a dict)."""
    wheels = [str(w) for w in data.get("wheel_names", ())]
    if not any(w in LEGACY_PARTS for w in wheels):
        return dict(data)
    out = {legacy_key(k): v for k, v in data.items()}
    for key in ("wheel_names", "body_names"):
        if key in out:
            out[key] = [LEGACY_PARTS.get(str(x), str(x)) for x in out[key]]
    out.setdefault("axle_names", list(dict.fromkeys(axle_of(w) for w in out["wheel_names"])))
    return out


__all__ = ["SIDES", "CARBODY", "ROLE_KEYS", "bogie_name", "axle_name", "wheel_name",
           "frame_name", "bogie_of", "axle_of", "side_of", "default_axle_names", "wheel_names",
           "bogie_names", "wheel_body_names", "body_names", "body_kind", "wheel_of_body",
           "role_label", "split_key", "resolve_roles", "roles_table", "roles_of", "part_names",
           "summary_names", "LEGACY_PARTS", "legacy_key", "upgrade_legacy"]
