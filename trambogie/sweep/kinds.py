"""Point functions of a sweep (``compute = "..."`` in the sweep file).

A point kind says what its base file is, which parameter names it accepts, its options
(a typed parameter set, validated like every other: :mod:`trambogie.params`) and how one
point is computed.  Kinds are looked up by name and imported only when used, so that a
minimal-model sweep never loads Exudyn.

========================  ===============  ====================================================
kind                      base             one point
========================  ===============  ====================================================
``minimal_linear``        minimal model    eigenvalues of eq. (7), Routh-Hurwitz, polygon order
                                           (``[options] curving``: γ, F_N of a map-1 table)
``curving``               scenario         steady curving of the detailed bogie (Fig. 2)
``self_excitation``       scenario         ``curving`` + linearisation at the steady state
                                           (least-damped mode 20-200 Hz, polygon order) + the
                                           minimal model at the same operating point
``time_check``            scenario         ``self_excitation`` + a time simulation of the curve
                                           entry: the linear verdict against the simulated one
========================  ===============  ====================================================
"""

from __future__ import annotations

import dataclasses
import importlib
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from trambogie.params import ParameterError, build

# whether a name (bare or ``table.name``) is a field of a parameter set: the routing test
# of ``--set`` overrides
from trambogie.scenario.config import _knows as knows_field  # noqa: F401, E402

KINDS = {
    "minimal_linear": "trambogie.sweep.minimal_points:MINIMAL_LINEAR",
    "curving": "trambogie.sweep.detailed_points:CURVING",
    "self_excitation": "trambogie.sweep.detailed_points:SELF_EXCITATION",
    "time_check": "trambogie.sweep.detailed_points:TIME_CHECK",
}


@dataclass(frozen=True)
class PointKind:
    """What a kind provides (module docstring).

    Attributes
    ----------
    name : the ``compute`` name.
    options : parameter-set class of the ``[options]`` table (all keys with defaults).
    batch_size : default points per task (a task should take at least ~0.1 s).
    knows : whether the base accepts a parameter name.
    base_record : the resolved base (with the fixed values applied) as plain data: it
        enters every point's key.
    check : validate one point's parameters on the client (raises ParameterError).
    compute : the point on a worker: (base file, {name: value}, options, artefact
        directory or None) -> {output: scalar}.
    """

    name: str
    options: type
    batch_size: int
    knows: Callable[[str], bool]
    base_record: Callable[[Path, dict[str, Any], Any], dict[str, Any]]
    check: Callable[[Path, dict[str, Any], Any], None]
    compute: Callable[[Path, dict[str, Any], Any, Path | None], dict[str, Any]]


def get_kind(name: str, where: str = "sweep") -> PointKind:
    """The kind called ``name`` (imported on first use)."""
    if name not in KINDS:
        raise ParameterError(f"{where}: 'compute' = {name!r} is not a point function "
                             f"(known: {', '.join(KINDS)})")
    module, attr = KINDS[name].split(":")
    return getattr(importlib.import_module(module), attr)


def build_options(kind: PointKind, table: dict[str, Any], source: str) -> Any:
    """The kind's options from the ``[options]`` table (unknown keys name the file)."""
    try:
        return build(kind.options, table, f"{source}: [options]")
    except ParameterError as exc:
        raise ParameterError(str(exc).replace("unknown parameter", "unknown option")) from None


def options_record(options: Any) -> dict[str, Any]:
    return dataclasses.asdict(options)


def override_text(name: str, value: Any) -> str:
    """``NAME=VALUE`` in the ``--set`` syntax (TOML value) for a parameter value."""
    if isinstance(value, bool):
        return f"{name}={'true' if value else 'false'}"
    if isinstance(value, float):
        return f"{name}={value!r}" if math.isfinite(value) else f"{name}={value}"
    return f"{name}={value}"
