"""Point functions of the detailed bogie: steady curving, its linearisation, time checks.

Steady curving (the paper's Fig. 2, issue 13 map 1).  The base is a scenario file; the
point's parameters (``radius``, ``speed``, ``mu0``, ``A``, any scenario, contact or model
parameter) are applied as ``--set`` overrides.  The bogie is started at static
equilibrium with its leading axle just before the curve and run into it
(:func:`trambogie.scenario.runner.settled_in_curve`) until the trailing axle has run
``settle_min_distance`` past the end of the entry (curve entry + transition), then in
chunks of ``chunk_distance`` (between ``chunk_min_time`` and ``chunk_max_time``) until the
steady state stops drifting: the chunk means of the monitored quantities - angles of
attack and lateral offsets of both wheelsets, the twelve slot normal forces (tread, flange,
flange back of each wheel) - differ from the previous chunk's by less than their
tolerances (``aoa_tolerance``, ``lateral_tolerance``, ``force_tolerance``) twice in a row.
``convergence`` is the last chunk-to-chunk drift in units of the tolerances (<= 1:
converged); a point that does not converge within ``settle_max_time`` (or before the
track heading reaches the model's limit) is kept with ``converged = false``.  The chunk
means (not the last sample) are the steady state: a lightly damped or self-excited 47 Hz
ring averages out.

The steady state does not depend on the integrator step: ``settle_step_size`` (default
5e-4 s, the scenario's own 1e-4 s for time checks) gives the R = 25 m, 4 m/s state within
1e-5 rad and 10 N of h = 1e-4 s at a quarter of the cost (measured; the test suite checks
it), and the linearisation (which does not involve the step) gives the same least-damped
mode within 0.5 %.

Contact condition: a slot is in contact when its mean normal force exceeds
``contact_threshold``.  ``curving_regime``: "free" (no flange contact), "leading flange"
(the outer leading wheel on its flange, the trailing axle free), "diagonal" (and the
trailing inner wheel on its flange: the rigid bogie wedged between the rails, classical
constrained curving), "chord" (both outer wheels on their flanges, at high cant
deficiency); " + guard lip" is added when a flange back runs against a guard lip (the
inner leading wheel's against the inner rail's: the leading axle guided on both sides of
its outward play; ``guard_lip_inner_leading``).  Outward offsets are positive towards the
outer rail.  Sign conventions: :mod:`trambogie.track`, :mod:`trambogie.contact.tangential`.

Self-excitation (map 2): the same steady state, linearised with
:class:`trambogie.bogie.crosscheck.Linearisation` (M, K, D in the constraint null space):
the least-damped mode between ``f_min`` and ``f_max`` (growth rate Re λ [1/s], damped
frequency, polygon order (24) f π D / V on the inner leading wheel, V its rolling speed)
and the "axle" mode, the minimal model's mode 1 as
:func:`trambogie.bogie.crosscheck.pick_modes` picks it from the same modes (hub moving with
the rim at the inner contact, easily moved by the creep force there, the least damped of
those: :func:`trambogie.bogie.modes.select_contact_modes`), with
its modal mass at the contact and the damping the inner leading contact contributes to it,
d_c [N s/m].  The minimal model at
the same point (map 3, :func:`trambogie.sweep.minimal_points.minimal_at_operating_point`)
is evaluated twice: with its own Polach characteristic at ν_y0 = −sin γ ("minimal_*") and
with the detailed contact's effective gradient d_c V ("minimal_eff_*"), which isolates the
difference in structure (modal mass and damping) from that of the contact.

Time check: the self-excitation point plus a run of the scenario (curve entry after
``entry_time``, the scenario's step) with the metrics of :mod:`trambogie.scenario.metrics`;
``verdict_agrees`` compares its ``self_excited`` with the linear growth rate's sign.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from trambogie.contact.polach import friction_nb
from trambogie.params import ParameterError, param
from trambogie.scenario.config import bogie_module, load_scenario, tables_of
from trambogie.scenario.runner import CURVE_LEAD, run_scenario, settled_in_curve
from trambogie.sweep.kinds import PointKind, knows_field, override_text
from trambogie.sweep.minimal_points import minimal_at_operating_point

SLOTS = ("tread", "flange", "back")  # contact slots 0, 1, 2 (docs/results-format.md)
POSITIONS = ("leading_outer", "leading_inner", "trailing_outer", "trailing_inner")
MAX_HEADING = 1.25  # rad of curve the settle may use (the model allows 1.3, the track frame
#                     turning through its Tait-Bryan angles)


@dataclass(frozen=True)
class CurvingOptions:
    """``[options]`` of the detailed kinds (module docstring)."""

    settle_step_size: float = param(
        "", "s", "integrator step while settling (0: the scenario's)", "nonnegative",
        default=5e-4)
    sample_period: float = param("", "s", "sampling of the monitored quantities (250 Hz: "
                                 "the 47 Hz ring averages out of the chunk means)", "positive",
                                 default=4e-3)
    settle_min_distance: float = param(
        "", "m", "run past the curve entry after the trailing axle is in the curve",
        "nonnegative", default=1.0)
    settle_max_time: float = param("", "s", "longest simulated settle in the curve",
                                   "positive", default=12.0)
    chunk_distance: float = param("", "m", "distance of one convergence chunk", "positive",
                                  default=0.5)
    chunk_min_time: float = param("", "s", "shortest chunk (0.25 s: 12 periods of a 47 Hz "
                                  "ring, whose residue in a chunk mean is then < 3 %)",
                                  "positive", default=0.25)
    chunk_max_time: float = param("", "s", "longest chunk", "positive", default=0.5)
    aoa_tolerance: float = param("", "rad", "converged: chunk-to-chunk change of the angles "
                                 "of attack", "positive", default=2e-5)
    lateral_tolerance: float = param("", "m", "converged: change of the wheelsets' lateral "
                                     "offsets", "positive", default=2e-5)
    force_tolerance: float = param("", "N", "converged: change of every slot normal force",
                                   "positive", default=100.0)
    contact_threshold: float = param("", "N", "mean slot normal force counted as contact",
                                     "positive", default=100.0)
    f_min: float = param("", "Hz", "lower end of the modes searched", "positive", default=20.0)
    f_max: float = param("", "Hz", "upper end of the modes searched", "positive", default=200.0)
    minimal_model: str = param("", "-", "minimal-model file for map 3 (empty: Table 1, "
                               "models/minimal_baseline.toml)", default="")
    entry_time: float = param("", "s", "time_check: curve entry time of the simulation",
                              "positive", default=1.0)

    def validate(self, source: str) -> None:
        if self.chunk_max_time < self.chunk_min_time:
            raise ParameterError(f"{source}: 'chunk_max_time' must be at least 'chunk_min_time'")
        if self.f_max <= self.f_min:
            raise ParameterError(f"{source}: 'f_max' must exceed 'f_min'")


# ---- scenario of a point ----------------------------------------------------------------
def _knows(name: str) -> bool:
    """True for a parameter of the scenario, its contact table or the model: a flat model
    name, or a dotted path of the vehicle format (``bogie1.axle1.primary.ky``,
    ``primary.ky``; docs/model-format.md), which each point's scenario load then checks
    against the base's vehicle (an unknown path is that point's one-line error)."""
    bogie = bogie_module("params")
    from trambogie.scenario.config import ScenarioParams
    if any(knows_field(cls, name) for cls in (ScenarioParams, bogie.ContactSettings,
                                              bogie.BogieParams)):
        return True
    return "." in name and all(part.isidentifier() for part in name.split("."))


CURVE_MARGIN = 5.0  # m of curve beyond what the run needs (the bogie is a wheelbase long)


def _settings_of(base: Path, params: dict[str, Any]) -> dict[str, float]:
    """The timing and track settings of a point: the point's value where it sets one, else
    the base file's (read from the valid base alone: the point's speed and radius may not
    fit the base's curve length and end time, which the point's run replaces)."""
    from trambogie.params import resolve_override_name
    from trambogie.scenario.config import ScenarioParams
    s = _base_settings(str(base))
    own = {}
    for name, value in params.items():
        if knows_field(ScenarioParams, name):
            own[resolve_override_name(ScenarioParams, name)] = value
    names = ("speed", "radius", "transient", "steady_window", "curve_entry_time",
             "output_period", "step_size", "transition_length")
    return {n: float(own.get(n, getattr(s, n))) for n in names}


@lru_cache(maxsize=8)
def _base_settings(base: str):
    return load_scenario(base).settings


def _run_overrides(base: Path, params: dict[str, Any], options: CurvingOptions,
                   for_simulation: bool) -> list[str]:
    """Track length, end time and step of the point's run so that the scenario validates
    whatever the speed and radius: the curve is as long as the run needs."""
    s = _settings_of(base, params)
    v, windows = s["speed"], s["transient"] + 2.0 * s["steady_window"]
    if for_simulation:
        entry = options.entry_time
        t_end = entry + windows
        overrides = [f"curve_entry_time={entry!r}", f"t_end={t_end!r}", "save_bodies=false",
                     "save_axle_centreline=false", "compressed=true"]
        in_curve = v * windows
    else:
        step = options.settle_step_size or s["step_size"]
        period = step * math.ceil(s["output_period"] / step - 1e-9)
        in_curve = v * max(settle_time_limit(s, options), windows)
        overrides = [f"step_size={step!r}", f"output_period={period!r}",
                     f"t_end={s['curve_entry_time'] + in_curve / v!r}"]
    return overrides + [f"curve_length={in_curve + CURVE_MARGIN!r}"]


def settle_time_limit(s: dict[str, float], options: CurvingOptions) -> float:
    """Longest settle [s]: ``settle_max_time`` or less where the curve would turn the bogie
    through more than ``MAX_HEADING`` (the model's Tait-Bryan limit)."""
    return min(options.settle_max_time,
               (MAX_HEADING * s["radius"] + 0.5 * s["transition_length"]) / s["speed"])


def point_scenario(base: Path, params: dict[str, Any], options: CurvingOptions,
                   for_simulation: bool = False):
    """The scenario of one point: the base with the point's values and the run settings."""
    sets = [override_text(k, v) for k, v in params.items()]
    return load_scenario(base, sets + _run_overrides(base, params, options, for_simulation))


def _base_record(base: Path, fixed: dict[str, Any], options: CurvingOptions) -> dict[str, Any]:
    """The resolved base scenario and model with the fixed values and the run settings."""
    sc = point_scenario(base, fixed, options)
    resolved = sc.resolved()
    resolved.pop("name", None)
    resolved.pop("description", None)
    resolved.get("model", {}).pop("model", None)  # a path; its values are in "model_values"
    return {"scenario": resolved, "model_values": tables_of(sc.model)}


def _check(base: Path, params: dict[str, Any], options: CurvingOptions) -> None:
    point_scenario(base, params, options)


# ---- settling ------------------------------------------------------------------------------
class Monitor:
    """Collects the monitored quantities of the samples of one chunk; the columns are named
    by role (``aoa_leading``, ``N_leading_inner_tread``, ...), the samples' keys by the part
    that plays it (``roles``: :func:`trambogie.bogie.names.resolve_roles`)."""

    def __init__(self, track, roles: dict[str, str]) -> None:
        self.track = track
        self.outward = -track.sign  # track-lateral y of "towards the outer rail"
        # position "leading_outer" -> role "outer_leading_wheel" -> e.g. "bogie1.axle1.right"
        self.names = {pos: roles["{1}_{0}_wheel".format(*pos.split("_"))] for pos in POSITIONS}
        self.axles = {"leading": roles["leading_axle"], "trailing": roles["trailing_axle"]}
        self.rows: list[dict[str, Any]] = []

    def __call__(self, smp: dict[str, Any]) -> None:
        row = {"t": smp["t"], "aoa_leading": smp[f"aoa.{self.axles['leading']}"],
               "aoa_trailing": smp[f"aoa.{self.axles['trailing']}"], "yRc_dot": smp["yRc_dot"]}
        for role, axle in self.axles.items():
            x, y = smp[f"body.{axle}.position"][:2]
            row[f"offset_{role}"] = self.outward * self.track.project(float(x), float(y))[1]
        for pos, wheel in self.names.items():
            normal = np.asarray(smp[f"contact.{wheel}.normal_force"], float)
            for k, slot in enumerate(SLOTS):
                row[f"N_{pos}_{slot}"] = float(normal[k])
        inner = self.names["leading_inner"]
        row["creepage"] = np.asarray(smp[f"contact.{inner}.creepage"], float)[0]
        row["creep_force"] = np.asarray(smp[f"contact.{inner}.creep_force"], float)[0]
        outer = self.names["leading_outer"]
        row["yq_outer_leading"] = self._y_over_q(smp, outer)
        self.rows.append(row)

    def _y_over_q(self, smp: dict[str, Any], wheel: str) -> float:
        """Y/Q of a wheel: the lateral force of the wheel on the rail (outward positive) over
        the vertical one, summed over its contact slots (the contact frame of
        :mod:`trambogie.contact.tangential`: x the track tangent made normal to n, z = n)."""
        total = np.zeros(3)
        lateral = None
        for k in range(len(SLOTS)):
            N = float(smp[f"contact.{wheel}.normal_force"][k])
            if N <= 0.0:
                continue
            n = np.asarray(smp[f"contact.{wheel}.normal"][k], float)
            P = np.asarray(smp[f"contact.{wheel}.position"][k], float)
            psi = self.track.project(float(P[0]), float(P[1]))[2]
            tangent = np.array([math.cos(psi), math.sin(psi), 0.0])
            lateral = np.array([-math.sin(psi), math.cos(psi), 0.0])
            xc = tangent - (tangent @ n) * n
            xc /= np.linalg.norm(xc)
            fx, fy, _ = smp[f"contact.{wheel}.creep_force"][k]
            total += N * n + fx * xc + fy * np.cross(n, xc)
        if lateral is None or total[2] <= 0.0:
            return math.nan
        return float(-(total @ lateral) * self.outward / total[2])

    def chunk(self) -> dict[str, Any]:
        """Means and standard deviations of the chunk's samples (then cleared)."""
        rows, self.rows = self.rows, []
        keys = [k for k in rows[0] if k != "t"]
        means = {k: np.mean([r[k] for r in rows], axis=0) for k in keys}
        means["std_aoa_leading"] = float(np.std([r["aoa_leading"] for r in rows]))
        means["std_yRc_dot"] = float(np.std([r["yRc_dot"] for r in rows]))
        return means


def _drift(new: dict[str, Any], old: dict[str, Any], options: CurvingOptions) -> dict[str, float]:
    """Largest chunk-to-chunk change per group of monitored quantities."""
    def largest(prefix: str) -> float:
        return max(abs(float(new[k]) - float(old[k])) for k in new if k.startswith(prefix))
    return {"aoa": largest("aoa_") / options.aoa_tolerance,
            "lateral": largest("offset_") / options.lateral_tolerance,
            "force": largest("N_") / options.force_tolerance}


def settle(scenario, options: CurvingOptions) -> tuple[Any, dict[str, Any], dict[str, Any]]:
    """The model settled in the curve, its steady chunk means and the settle figures."""
    s, p = scenario.settings, scenario.model
    track = scenario.track()
    entry_run = CURVE_LEAD + p.wheelbase + s.transition_length + options.settle_min_distance
    t_max = settle_time_limit({"radius": s.radius, "speed": s.speed,
                               "transition_length": s.transition_length}, options)
    model = settled_in_curve(scenario, min(entry_run / s.speed, t_max))
    monitor = Monitor(track, model.roles)
    chunk = min(max(options.chunk_distance / s.speed, options.chunk_min_time),
                options.chunk_max_time)
    history: list[dict[str, Any]] = []
    drift = {"aoa": math.inf, "lateral": math.inf, "force": math.inf}
    quiet = 0
    while quiet < 2 and model.time + 0.5 * chunk < t_max:
        model.run(min(model.time + chunk, t_max), options.sample_period, monitor)
        history.append(monitor.chunk())
        if len(history) >= 2:
            drift = _drift(history[-1], history[-2], options)
            quiet = quiet + 1 if max(drift.values()) <= 1.0 else 0
    if not history:
        raise ParameterError(f"settle: no room for a convergence chunk before the track heading "
                             f"limit ({t_max:.3g} s in the curve at {s.speed} m/s)")
    figures = {"settle_time_s": model.time, "settle_distance_m": model.time * s.speed,
               "converged": quiet >= 2, "convergence": max(drift.values()),
               "drift_aoa_rad": drift["aoa"] * options.aoa_tolerance,
               "drift_lateral_m": drift["lateral"] * options.lateral_tolerance,
               "drift_force_N": drift["force"] * options.force_tolerance,
               "chunks": len(history)}
    return model, history[-1], figures


# ---- outputs ------------------------------------------------------------------------------
def _rolling_speed(scenario, offset_leading: float) -> float:
    """Rolling speed [m/s] of the inner leading wheel: v times its radius over R."""
    s, p = scenario.settings, scenario.model
    inner_distance = 0.5 * p.wheel_spacing - offset_leading  # towards the curve centre
    return s.speed * (s.radius - inner_distance) / s.radius


def _regime(flags: dict[str, bool]) -> str:
    if not flags["flange_leading_outer"]:
        name = "free"
    elif flags["flange_trailing_inner"]:
        name = "diagonal"
    elif flags["flange_trailing_outer"]:
        name = "chord"
    else:
        name = "leading flange"
    lips = any(flags[f"back_{pos}"] for pos in POSITIONS)
    return name + (" + guard lip" if lips else "")


def curving_outputs(scenario, steady: dict[str, Any], options: CurvingOptions) -> dict[str, Any]:
    """Steady-curving outputs from the chunk means (module docstring)."""
    s, contact = scenario.settings, scenario.contact
    out: dict[str, Any] = {
        "lateral_acceleration": s.speed**2 / s.radius,
        "wheelbase_m": scenario.model.wheelbase,
        "aoa_leading": float(steady["aoa_leading"]), "aoa_trailing": float(steady["aoa_trailing"]),
        "aoa_leading_std": steady["std_aoa_leading"],
        "offset_leading": float(steady["offset_leading"]),
        "offset_trailing": float(steady["offset_trailing"]),
        "yq_outer_leading": float(steady["yq_outer_leading"]),
        "vRc_rms": steady["std_yRc_dot"],
    }
    flags = {}
    for pos in POSITIONS:
        for slot in SLOTS:
            force = float(steady[f"N_{pos}_{slot}"])
            out[f"N_{pos}_{slot}"] = force
            flags[f"{'flange' if slot == 'flange' else slot}_{pos}"] = force > options.contact_threshold
    out["flange_outer_leading"] = flags["flange_leading_outer"]
    out["flange_inner_trailing"] = flags["flange_trailing_inner"]
    out["guard_lip_inner_leading"] = flags["back_leading_inner"]
    out["curving_regime"] = _regime(flags)
    xi, eta, phi = (float(c) for c in steady["creepage"])
    fx, fy, _ = (float(c) for c in steady["creep_force"])
    normal = out["N_leading_inner_tread"]
    V = _rolling_speed(scenario, out["offset_leading"])
    w = math.hypot(xi, eta) * V
    mu = friction_nb(w, float(contact.mu0), float(contact.A), float(contact.B))
    out.update({
        "inner_creepage_lateral": eta, "inner_creepage_longitudinal": xi,
        "inner_spin_per_m": phi, "inner_normal_force": normal,
        "inner_creep_force_lateral": fy, "inner_slip_velocity": w,
        "inner_adhesion_utilisation": math.hypot(fx, fy) / (mu * normal) if normal > 0 else math.nan,
        "inner_rolling_speed": V,
    })
    return out


def _mode_record(prefix: str, lam: complex, lin, z, V: float, D: float) -> dict[str, Any]:
    cm = lin.contact_mode(lam, z)
    f = lam.imag / (2.0 * math.pi)
    return {f"{prefix}frequency_hz": f, f"{prefix}growth_rate_per_s": lam.real,
            f"{prefix}damping_ratio": -lam.real / abs(lam), f"{prefix}eta": cm.eta,
            f"{prefix}contact_mass_kg": cm.mass, f"{prefix}polygon_order": f * math.pi * D / V}


def linear_outputs(model, scenario, curving: dict[str, Any],
                   options: CurvingOptions) -> dict[str, Any]:
    """Least-damped mode and the axle mode at the steady state (module docstring)."""
    crosscheck = bogie_module("crosscheck")
    lin = crosscheck.Linearisation(model)
    found = lin.modes(options.f_min, options.f_max)
    if not found:
        raise ParameterError(f"linearisation: no mode between {options.f_min} and "
                             f"{options.f_max} Hz")
    V, D = curving["inner_rolling_speed"], 2.0 * scenario.model.wheel_radius
    lam, z = max(found, key=lambda m: m[0].real)
    out = _mode_record("", lam, lin, z, V, D)
    out["unstable_modes"] = sum(1 for m in found if m[0].real > 0)
    out["self_excited_linear"] = lam.real > 0
    axle = crosscheck.pick_modes(lin, (options.f_min, options.f_max), found).get("axle")
    out["axle_inner_contact_damping_Ns_per_m"] = math.nan
    if axle is not None:
        _, lam_a, z_a = axle
        out.update(_mode_record("axle_", lam_a, lin, z_a, V, D))
        element = f"contact_{lin.inner}"
        out["axle_inner_contact_damping_Ns_per_m"] = lin.budget(lam_a, z_a, [element])[element]
    out["effective_creep_gradient_N"] = out["axle_inner_contact_damping_Ns_per_m"] * V
    return out


def minimal_outputs(scenario, curving: dict[str, Any], linear: dict[str, Any] | None,
                    options: CurvingOptions) -> dict[str, Any]:
    """The minimal model at this operating point (map 3), own and effective gradient."""
    s, c = scenario.settings, scenario.contact
    args = dict(radius=s.radius, speed=s.speed, angle_of_attack=curving["aoa_leading"],
                normal_force=curving["inner_normal_force"],
                friction={"mu0": c.mu0, "A": c.A, "B": c.B},
                wheel_diameter=2.0 * scenario.model.wheel_radius,
                model_file=options.minimal_model or None)
    out = minimal_at_operating_point(**args)
    gradient = (linear or {}).get("effective_creep_gradient_N", math.nan)
    if math.isfinite(gradient):
        eff = minimal_at_operating_point(**args, gradient=gradient)
        out.update({k.replace("minimal_", "minimal_eff_", 1): v for k, v in eff.items()
                    if k in ("minimal_frequency_hz", "minimal_growth_rate_per_s",
                             "minimal_stability")})
    return out


# ---- the kinds ---------------------------------------------------------------------------
def _curving(base: Path, params: dict[str, Any], options: CurvingOptions,
             artefacts: Path | None) -> dict[str, Any]:
    scenario = point_scenario(base, params, options)
    _, steady, figures = settle(scenario, options)
    return {**curving_outputs(scenario, steady, options), **figures}


def _self_excitation(base: Path, params: dict[str, Any], options: CurvingOptions,
                     artefacts: Path | None) -> dict[str, Any]:
    scenario = point_scenario(base, params, options)
    model, steady, figures = settle(scenario, options)
    curving = curving_outputs(scenario, steady, options)
    linear = linear_outputs(model, scenario, curving, options)
    return {**curving, **figures, **linear, **minimal_outputs(scenario, curving, linear, options)}


def _time_check(base: Path, params: dict[str, Any], options: CurvingOptions,
                artefacts: Path | None) -> dict[str, Any]:
    out = _self_excitation(base, params, options, artefacts)
    scenario = point_scenario(base, params, options, for_simulation=True)
    if artefacts is None:
        raise ParameterError("time_check: needs a results directory for its runs")
    started = time.perf_counter()
    outcome = run_scenario(scenario, artefacts, flush_interval=None)
    summary = outcome.summary
    sim = {f"sim_{k}": summary.get(k) for k in (
        "vibration_frequency_hz", "growth_rate_per_s", "self_excited",
        "limit_cycle_vRc_amplitude", "angle_of_attack_leading", "inner_leading_normal_force")}
    sim["sim_status"] = outcome.status
    sim["sim_wall_time_s"] = time.perf_counter() - started
    sim["sim_results"] = str(artefacts)
    excited = sim["sim_self_excited"]
    sim["verdict_agrees"] = (None if excited is None
                             else bool(excited) == bool(out["self_excited_linear"]))
    return {**out, **sim}


def _kind(name: str, compute) -> PointKind:
    return PointKind(name=name, options=CurvingOptions, batch_size=1, knows=_knows,
                     base_record=_base_record, check=_check, compute=compute)


CURVING = _kind("curving", _curving)
SELF_EXCITATION = _kind("self_excitation", _self_excitation)
TIME_CHECK = _kind("time_check", _time_check)
