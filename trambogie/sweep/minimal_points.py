"""Point functions of the minimal 2-DOF model (spec eqs. (7), (8), (24)).

``minimal_linear``: the base is a minimal-model parameter file (``models/minimal_baseline.toml``,
Table 1); every parameter of :class:`~trambogie.minimal.params.MinimalParams` can be an
axis.  Per point: the steady state and the linearisation (7) with the chosen creep law,
the dominant (least stable) mode and the other one, the Routh-Hurwitz determinant H_3 and
class, the trace condition (8) and the polygon order (24) of the dominant mode at the
inner wheel's rolling speed V_0.  About a millisecond per point: the engine's test load.

:func:`minimal_at_operating_point` evaluates the same model at an operating point of the
detailed bogie (angle of attack, inner normal force, radius and speed from its steady
curving), the third map of issue 13.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any, Literal

from trambogie.minimal.linear import (
    CLASS_NAMES,
    classify,
    hurwitz_h3,
    linearise,
    modes,
    system_coefficients,
    trace_condition,
)
from trambogie.minimal.params import BASELINE, MinimalParams, load_minimal
from trambogie.minimal.polygon import polygon_order
from trambogie.params import as_dict, param
from trambogie.sweep.kinds import PointKind, knows_field


@dataclass(frozen=True)
class MinimalOptions:
    """``[options]`` of ``minimal_linear``."""

    law: Literal["bilinear", "polach"] = param(
        "", "-", "creep force law of the steady state and its gradient", default="bilinear")
    wheel_diameter: float = param(
        "", "m", "running-circle diameter for the polygon order (24); 0.68 m = 2 x the "
        "generic bogie's wheel_radius", "positive", default=0.68)
    curving: str = param(
        "", "-", "steady-curving results (directory or results.parquet) whose gamma, FN "
        "replace the model's at each point's (rC, v_outer); empty: the model's own",
        default="")


def linear_outputs(p: MinimalParams, law: str, wheel_diameter: float,
                   gradient: float | None = None) -> dict[str, Any]:
    """Linear analysis of ``p`` (eq. 7) as flat outputs; ``gradient`` [N] replaces the
    law's ∂F_y/∂ν_y at the operating point if given."""
    system = linearise(p, law, gradient)
    first, second = modes(system)[:2]
    a = system_coefficients(system)
    V0 = system.steady.V0
    return {
        "frequency_hz": first.frequency_hz,
        "growth_rate_per_s": first.growth_rate_per_s,
        "damping_ratio": first.damping_ratio,
        "second_frequency_hz": second.frequency_hz,
        "second_growth_rate_per_s": second.growth_rate_per_s,
        "hurwitz_h3": float(hurwitz_h3(a)),
        "stability": CLASS_NAMES[int(classify(a))],
        "trace_condition_per_s": trace_condition(system),
        "creep_gradient_N": float(system.kappa * V0),
        "creep_damping_Ns_per_m": float(system.kappa),
        "V0_m_per_s": V0,
        "nu_y0": system.steady.nu_y0,
        "polygon_order": float(polygon_order(first.frequency_hz, V0, wheel_diameter)),
    }


def _params(base: Path, params: dict[str, Any], options: MinimalOptions | None = None
            ) -> MinimalParams:
    p = load_minimal(base, list(params.items()))
    if options is None or not options.curving:
        return p
    derived = _curving_table(options.curving).overrides(p.l)
    return load_minimal(base, [*params.items(), *derived(p.rC, p.v_outer).items()])


@lru_cache(maxsize=4)
def _curving_table(path: str):
    # read once per worker process (the table is small; the interpolant is built once)
    from trambogie.sweep.curving_table import load_curving_table

    return load_curving_table(path, "[options] curving")


def _base_record(base: Path, fixed: dict[str, Any], options: MinimalOptions) -> dict[str, Any]:
    """The resolved base for the points' keys; with ``curving``, the table's content hash
    too (a recomputed map 1 recomputes the points, a moved one does not)."""
    record = as_dict(_params(base, fixed))
    if options.curving:
        import hashlib

        record["curving_sha256"] = hashlib.sha256(
            Path(_curving_table(options.curving).source).read_bytes()).hexdigest()
    return record


def _compute(base: Path, params: dict[str, Any], options: MinimalOptions,
             artefacts: Path | None) -> dict[str, Any]:
    p = _params(base, params, options)
    out = linear_outputs(p, options.law, options.wheel_diameter)
    if options.curving:
        out.update({"gamma": p.gamma, "FN": p.FN})
    return out


MINIMAL_LINEAR = PointKind(
    name="minimal_linear",
    options=MinimalOptions,
    batch_size=200,
    knows=lambda name: knows_field(MinimalParams, name),
    base_record=lambda base, fixed, options: _base_record(base, fixed, options),
    check=lambda base, params, options: _params(base, params, options) and None,
    compute=_compute,
)


def minimal_at_operating_point(radius: float, speed: float, angle_of_attack: float,
                               normal_force: float, friction: dict[str, float],
                               wheel_diameter: float, gradient: float | None = None,
                               model_file: str | Path | None = None) -> dict[str, Any]:
    """The minimal model (Table 1 structure, Polach law) at a detailed operating point.

    r_C = R + l/2 (Table 1: 25.75 m at R = 25 m, l = 1.5 m), Ω r_C = v r_C / R (the bogie
    turns at v/R), γ = the leading wheelset's angle of attack, F_N = the inner leading
    wheel's tread normal force, μ0, A, B of the detailed contact; the creep gradient is
    Polach's at ν_y0 = -sin γ unless ``gradient`` [N] is given.

    Returns the outputs of :func:`linear_outputs` with the prefix ``minimal_``.
    """
    base = load_minimal(model_file or BASELINE)
    rC = radius + 0.5 * base.l
    values = {"rC": rC, "v_outer": speed * rC / radius, "gamma": angle_of_attack,
              "FN": normal_force, **friction}
    p = load_minimal(model_file or BASELINE, list(values.items()))
    out = linear_outputs(p, "polach", wheel_diameter, gradient)
    return {f"minimal_{k}": v for k, v in out.items()}


__all__ = ["MINIMAL_LINEAR", "MinimalOptions", "linear_outputs", "minimal_at_operating_point"]
