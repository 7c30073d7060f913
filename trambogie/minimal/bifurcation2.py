"""Two-parameter (codimension-2) bifurcation analysis of the minimal wheelset model.

Continues the Hopf points of :mod:`trambogie.minimal.bifurcation` in two parameters — e.g.
(c_A*, A) or (c_A*, μ0) — with :func:`trambogie.continuation.codim2.continue_hopf_curve`,
locates the generalised-Hopf (Bautin) points where the first Lyapunov coefficient changes
sign (Hopf points subcritical on one side, supercritical on the other), the
Bogdanov–Takens and zero-Hopf points if any, and continues the curve of folds of cycles
(LPC) that starts at each Bautin point (:mod:`trambogie.continuation.lpc`).  Between the
Hopf curve and the LPC curve, on the subcritical side, stable steady running and a stable
large limit cycle coexist (with an unstable cycle between them): the region where a
finite disturbance can start the self-excited vibration although the linearisation says
"stable".

Conventions as in :mod:`trambogie.minimal.bifurcation`: scaled states z = (x − x_ref)/s
with s = ``STATE_SCALE``, the parameters scaled by their baseline values (cA_scale by 1);
l1 and l2 are reported for the scaled states (only their signs are coordinate-independent:
l1 < 0 supercritical; l2 < 0 at a Bautin point means the fold of cycles lies on the side of
the Hopf curve where the steady state is stable, on the subcritical branch).

Parameters derived from the two continued ones (for the R × V continuation with the
angle of attack γ(R, V), the normal force F_N(R, V) and the creep gradient of the detailed
model's steady-curving map) are plugged in by ``derived``: a function of the two parameter
values returning overrides of :class:`~trambogie.minimal.params.MinimalParams`; see
:func:`curving_overrides`.  The model (and its steady state, hence V_0) is rebuilt at every
parameter pair, as in the one-parameter analysis.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
from scipy.optimize import brentq

from trambogie.continuation import StepControl, continue_equilibria
from trambogie.continuation.arclength import ConvergenceError
from trambogie.continuation.branch import Curve
from trambogie.continuation.codim2 import continue_hopf_curve
from trambogie.continuation.collocation import CycleSettings
from trambogie.continuation.lpc import LPCSettings, continue_lpc_curve, lpc_start_near_bautin
from trambogie.continuation.system import System, fix_parameters
from trambogie.minimal import linear
from trambogie.minimal.bifurcation import (
    DEFAULT_SMOOTHING,
    EQ_STEPS,
    L1_DEGENERATE,
    STATE_NAMES,
    STATE_SCALE,
    baseline_value,
    build_law_model,
    check_family,
    parameter_change,
    scaled_system,
)
from trambogie.minimal.laws import lateral_law
from trambogie.minimal.model import MinimalModel
from trambogie.minimal.params import MinimalParams
from trambogie.params import ParameterError, with_values

Derived = Callable[[float, float], dict[str, float]]


@dataclass(frozen=True)
class Family2:
    """The minimal model as a two-parameter family x' = f(x; v1, v2).

    Parameters
    ----------
    params : base parameter set.
    law : "polach" or "bilinear" (continued with the smoothed bilinear law).
    parameters : two names, each ``cA_scale`` or a field of MinimalParams.
    smoothing : rounding width of the smoothed bilinear law [-].
    derived : optional ``derived(v1, v2) -> {name: value}`` overrides applied after the two
        parameters (e.g. γ, F_N, k_2 as functions of curve radius and speed).
    """

    params: MinimalParams
    law: str = "polach"
    parameters: tuple[str, str] = ("cA_scale", "A")
    smoothing: float = DEFAULT_SMOOTHING
    derived: Derived | None = None

    def __post_init__(self):
        if len(self.parameters) != 2 or self.parameters[0] == self.parameters[1]:
            raise ParameterError(f"--parameters {' '.join(self.parameters)}: need two "
                                 "different parameter names")
        check_family(self.params, self.law, tuple(self.parameters), self.smoothing)

    @property
    def baseline_values(self) -> np.ndarray:
        return np.array([baseline_value(self.params, n) for n in self.parameters])

    @property
    def scales(self) -> np.ndarray:
        """The library continues q_i = v_i / scale_i (baseline values, 1 for cA_scale)."""
        b = np.abs(self.baseline_values)
        return np.where(b > 0, b, 1.0)

    def params_at(self, values) -> MinimalParams:
        """The parameter set at (v1, v2), validated once (with the derived overrides)."""
        changes = {}
        for name, value in zip(self.parameters, values, strict=True):
            changes.update(parameter_change(self.params, name, value))
        if self.derived is not None:
            changes.update(self.derived(*map(float, values)))
        return with_values(self.params, f"--parameters {' '.join(self.parameters)}", **changes)

    def model_at(self, values) -> MinimalModel:
        return _cached_model(self, float(values[0]), float(values[1]))

    @property
    def x_ref(self) -> np.ndarray:
        return self.model_at(self.baseline_values).x0

    def system(self) -> System:
        """ż = f(x_ref + s z; q ∘ scales)/s with the parameter vector q (vectorised)."""
        sc = self.scales
        return scaled_system(lambda q: self.model_at(np.asarray(q) * sc), self.x_ref)

    def to_physical(self, z: np.ndarray) -> np.ndarray:
        return self.x_ref + STATE_SCALE * np.asarray(z)

    def to_scaled(self, x: np.ndarray) -> np.ndarray:
        return (np.asarray(x) - self.x_ref) / STATE_SCALE

    def characteristic(self, values) -> np.ndarray:
        """a_0 … a_4 of the linearisation (7) at the steady state with the family's law
        (:mod:`trambogie.minimal.linear`, independent of the continuation code)."""
        model = self.model_at(values)
        law = lateral_law(model.params, model.law, model.smoothing)
        return linear.system_coefficients(linear.linearise(model.params, law))

    def hurwitz_h3(self, values) -> float:
        """Routh–Hurwitz H_3 relative to |a_1 a_2 a_3|: zero on the Hopf curve."""
        a = self.characteristic(values)
        return float(linear.hurwitz_h3(a) / abs(a[1] * a[2] * a[3]))

    def stability_class(self, values) -> int:
        """linear.STABLE / OSCILLATORY / DIVERGENT of the steady state (Routh–Hurwitz)."""
        return int(linear.classify(self.characteristic(values)))


@lru_cache(maxsize=1024)
def _cached_model(family: Family2, v1: float, v2: float) -> MinimalModel:
    return build_law_model(family.params_at((v1, v2)), family.law, family.smoothing)


def curving_overrides(gamma: Callable[[float, float], float] | None = None,
                      normal_force: Callable[[float, float], float] | None = None,
                      gradient: Callable[[float, float], float] | None = None,
                      k3: float | None = None) -> Derived:
    """``derived`` for a continuation in (rC, v_outer) with the steady-curving map's values.

    gamma(R, V) [rad], normal_force(R, V) [N] and gradient(R, V) = ∂F_y/∂ν_y [N] of the inner
    leading wheel (R: curve radius at the outer wheel [m], V: speed of the outer wheel
    [m/s]).  The gradient is imposed on the bilinear law as k_2 = gradient / k_3 (``k3`` of
    the parameter set): Polach's law has no free gradient — its slope follows from μ0, A,
    B and the contact parameters — so use the bilinear law with ``gradient``.
    """
    if gradient is not None and k3 is None:
        raise ParameterError("curving_overrides: a creep gradient needs k3 (bilinear law)")

    def derived(r: float, v: float) -> dict[str, float]:
        out = {}
        if gamma is not None:
            out["gamma"] = float(gamma(r, v))
        if normal_force is not None:
            out["FN"] = float(normal_force(r, v))
        if gradient is not None:
            out["k2"] = float(gradient(r, v)) / k3
        return out

    return derived


# Steps in the scaled variables (z, q = value/baseline); the curves are O(1) long in q.
HOPF_STEPS = StepControl(ds=0.02, ds_min=1e-7, ds_max=0.1, max_steps=400)
LPC_STEPS = StepControl(ds=0.01, ds_min=1e-6, ds_max=0.05, max_steps=300, max_iter=12)
LPC_START_STEPS = StepControl(ds=0.005, ds_min=1e-8, ds_max=0.02, max_steps=300)
LPC_SETTINGS = LPCSettings(intervals=24, degree=4, adapt_every=3, n_samples=96,
                           min_amplitude=0.03)
# Predicted amplitude (scaled units: 1 mm, 0.3 m/s) of the fold of cycles at which the LPC
# curve is started near the Bautin point: small enough for the normal form's prediction to
# hold, large enough for the collocation problem to be well conditioned.
LPC_START_AMPLITUDE = 0.05


@dataclass
class Diagram2:
    """Result of :func:`two_parameter_diagram` in physical units."""

    family: Family2
    box: tuple[tuple[float, float], tuple[float, float]]
    start: float
    hopf: list[Curve] = field(default_factory=list)
    lpc: list[Curve] = field(default_factory=list)
    messages: list[str] = field(default_factory=list)
    wall_time_s: float = 0.0
    cpu_time_s: float = 0.0
    # the steady-curving table whose γ, F_N the R × V family interpolates (commands only)
    curving: object | None = None


def two_parameter_diagram(family: Family2, box: tuple[tuple[float, float], tuple[float, float]],
                          start: float | None = None, lpc: bool = True,
                          hopf_steps: StepControl = HOPF_STEPS,
                          lpc_steps: StepControl = LPC_STEPS,
                          lpc_settings: LPCSettings = LPC_SETTINGS) -> Diagram2:
    """Hopf curves through the Hopf points of the steady-state branches along the first
    parameter at ``start`` (value of the second; default its baseline) and along the second
    at the baseline of the first, with their codim-2 points, and the LPC curve of every
    Bautin point.

    Parameters
    ----------
    family : model, law and the two parameters.
    box : ((v1_min, v1_max), (v2_min, v2_max)) in the parameters' units.
    start : value of the second parameter for the first branch.
    lpc : continue the folds of cycles from the Bautin points.
    """
    box = _check_box(family, box)
    start = float(family.baseline_values[1] if start is None else start)
    if not box[1][0] <= start <= box[1][1]:
        raise ParameterError(f"--start {start}: outside the range of {family.parameters[1]} "
                             f"{box[1][0]:g} … {box[1][1]:g}")
    t0, c0 = time.perf_counter(), time.process_time()
    system, sc = family.system(), family.scales
    qbox = tuple((lo / s, hi / s) for (lo, hi), s in zip(box, sc, strict=True))
    diag = Diagram2(family, box, start)
    # Hopf points on two lines through the box: along v1 at v2 = start, and along v2 at the
    # baseline v1 (or the middle of its range), so that a Hopf curve which does not cross
    # the first line is found too
    mid1 = family.baseline_values[0]
    mid1 = mid1 if box[0][0] <= mid1 <= box[0][1] else 0.5 * (box[0][0] + box[0][1])
    for free, q0 in ((0, np.array([box[0][0] / sc[0], start / sc[1]])),
                     (1, np.array([mid1 / sc[0], box[1][0] / sc[1]]))):
        for hopf in _hopf_points(family, system, q0, free, qbox):
            q = q0.copy()
            q[free] = hopf.parameter
            if any(_on_curve(c, q, free) for c in diag.hopf):
                continue                  # reached already along an earlier Hopf curve
            diag.hopf.append(continue_hopf_curve(system, hopf, q0, free, qbox, hopf_steps,
                                                 family.parameters, STATE_NAMES,
                                                 degenerate_l1=L1_DEGENERATE))
    if not diag.hopf:
        diag.messages.append(f"no Hopf point of the steady state on the lines "
                             f"{family.parameters[1]} = {start:g} and "
                             f"{family.parameters[0]} = {mid1:g} through the box")
    degenerate = [c for c in diag.hopf
                  if np.all(np.abs(c.values["lyapunov"][np.isfinite(c.values["lyapunov"])])
                            <= L1_DEGENERATE)]
    if degenerate:
        diag.messages.append(f"{len(degenerate)} Hopf curve(s) with |l1| <= {L1_DEGENERATE:g} "
                             "everywhere (degenerate Hopf points, e.g. of the bilinear law): "
                             "no Bautin points; the one-parameter cycle branches type them")
    if lpc:
        for curve in diag.hopf:
            for gh in curve.specials("bautin"):
                if any(_ends_at(c, gh) for c in diag.lpc):
                    continue      # the fold-of-cycles curve of another Bautin point ends here
                diag.lpc += _lpc_from(system, curve, gh, qbox, lpc_steps, lpc_settings,
                                      diag.messages)
    diag.hopf = [_to_physical(family, c) for c in diag.hopf]
    diag.lpc = [_to_physical(family, c) for c in diag.lpc]
    diag.wall_time_s = time.perf_counter() - t0
    diag.cpu_time_s = time.process_time() - c0
    return diag


def _check_box(family: Family2, box) -> tuple[tuple[float, float], tuple[float, float]]:
    out = []
    for name, rng in zip(family.parameters, box, strict=True):
        lo, hi = float(min(rng)), float(max(rng))
        if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
            raise ParameterError(f"--range of {name}: need two finite values, min < max")
        if name == "cA_scale" and lo <= 0:
            raise ParameterError(f"--range of cA_scale: must stay positive, got {lo:g}")
        out.append((lo, hi))
    return out[0], out[1]


def _hopf_points(family: Family2, system: System, q0: np.ndarray, free: int, qbox) -> list:
    """Hopf points of the steady-state branch in q[free] from q0 across the box."""
    try:
        model0 = family.model_at(q0 * family.scales)
    except ParameterError as exc:
        raise ParameterError(f"range start {tuple(q0 * family.scales)}: {exc}") from None
    eq = continue_equilibria(fix_parameters(system, q0, free), family.to_scaled(model0.x0),
                             q0[free], qbox[free], EQ_STEPS,
                             parameter_name=family.parameters[free])
    return eq.specials("hopf")


def _on_curve(curve: Curve, q: np.ndarray, free: int) -> bool:
    """Whether the (scaled) Hopf point q = (q1, q2), found along q[free], lies on a computed
    (scaled) Hopf curve: the curve crosses the line q[other] = const at q[free], to the
    accuracy of linear interpolation between its points (steps ≤ 0.1: ≲ 1e-2 where the
    curve bends)."""
    other = 1 - free
    par = curve.parameters
    g = par[:, other] - q[other]
    for k in range(len(par) - 1):
        if g[k] == 0 and abs(par[k, free] - q[free]) < 1e-6 * (1 + abs(q[free])):
            return True
        if g[k] * g[k + 1] < 0:
            w = g[k] / (g[k] - g[k + 1])
            x = (1 - w) * par[k, free] + w * par[k + 1, free]
            if abs(x - q[free]) < 1e-2 * (1 + abs(q[free])):
                return True
    return False


# Scaled parameter distance within which an LPC curve stopped for vanishing amplitude
# (LPC_SETTINGS.min_amplitude) counts as ending at a Bautin point: the measured gaps are
# 0.005 … 0.03 (the LPC approaches the Bautin point tangentially to the Hopf curve, its
# amplitude growing like the square root of the distance).
BAUTIN_GAP = 0.05


def _ends_at(lpc: Curve, gh) -> bool:
    """Whether the (scaled) LPC curve ends next to the Bautin point ``gh``."""
    q = np.asarray(gh.data["parameters"])
    for end, reason in zip((lpc.parameters[0], lpc.parameters[-1]), lpc.info["stop_reasons"],
                           strict=True):
        if reason == "amplitude_vanished" and np.max(np.abs(end - q)) < BAUTIN_GAP:
            return True
    return False


def _lpc_from(system, curve: Curve, gh, qbox, steps, settings, messages) -> list[Curve]:
    try:
        fold, alpha = lpc_start_near_bautin(system, curve, gh, 0, qbox, LPC_START_AMPLITUDE,
                                            LPC_START_STEPS,
                                            CycleSettings(intervals=settings.intervals,
                                                          degree=settings.degree,
                                                          adapt_every=settings.adapt_every,
                                                          n_samples=settings.n_samples))
        out = continue_lpc_curve(system, fold, alpha, 0, qbox, steps, settings,
                                 curve.parameter_names, STATE_NAMES)
    except ConvergenceError as exc:
        messages.append(f"fold-of-cycles curve from the Bautin point at "
                        f"{gh.data['parameters']}: {exc}")
        return []
    out.info["bautin"] = np.asarray(gh.data["parameters"]).tolist()
    return [out]


def _to_physical(family: Family2, c: Curve) -> Curve:
    s, sc = STATE_SCALE, family.scales
    c.parameters = c.parameters * sc[None, :]
    c.state = family.to_physical(c.state)
    for key in ("state_min", "state_max", "profile"):
        if key in c.values:
            c.values[key] = family.to_physical(c.values[key])
    if "amplitude" in c.values:
        c.values["amplitude"] = c.values["amplitude"] * s
    if "lyapunov" in c.values:
        c.values["lyapunov_scaled"] = c.values.pop("lyapunov")
    for sp_ in c.special:
        sp_.data["parameters"] = np.asarray(sp_.data["parameters"]) * sc
        sp_.parameter = float(sp_.data["parameters"][0])
        sp_.state = family.to_physical(sp_.state)
        if "amplitude" in sp_.data:
            sp_.data["amplitude"] = np.asarray(sp_.data["amplitude"]) * s
        for key in ("l1", "l2", "c1", "c2", "eigenvector"):
            if key in sp_.data:
                sp_.data[key + "_scaled"] = sp_.data.pop(key)
    c.info["state_scale"] = s.tolist()
    c.info["parameter_scales"] = sc.tolist()
    return c


def summary(diag: Diagram2) -> dict:
    """JSON-ready result (CLI contract): hopf_curves, bautin, bogdanov_takens, zero_hopf,
    lpc_curves, messages, wall_time_s, cpu_time_s."""
    fam = diag.family
    names = fam.parameters
    out: dict = {"parameters": list(names), "range": [list(b) for b in diag.box],
                 "start": diag.start, "law": fam.law,
                 "smoothing": fam.smoothing if fam.law == "bilinear" else None,
                 "hopf_curves": [], "bautin": [], "bogdanov_takens": [], "zero_hopf": [],
                 "lpc_curves": [], "messages": diag.messages}
    for b, c in enumerate(diag.hopf):
        pts = [{names[0]: c.parameters[k, 0], names[1]: c.parameters[k, 1],
                "frequency_hz": c.values["frequency_hz"][k],
                "lyapunov_scaled": c.values["lyapunov_scaled"][k],
                "neutral_saddle": bool(c.values["kappa"][k] <= 0),
                "hurwitz_h3_relative": fam.hurwitz_h3(c.parameters[k])}
               for k in range(len(c))]
        out["hopf_curves"].append({"points": pts, "stop_reasons": c.info["stop_reasons"]})
        for sp_ in c.special:
            if sp_.kind == "end":
                continue
            item = {"curve": b, names[0]: sp_.data["parameters"][0],
                    names[1]: sp_.data["parameters"][1],
                    "frequency_hz": sp_.data.get("frequency_hz"),
                    "at_range_end": sp_.data.get("at_range_end", False)}
            if sp_.kind == "bautin":
                l2 = sp_.data["l2_scaled"]
                item.update({"l2_scaled": l2, "l2_sign": int(np.sign(l2)),
                             "fold_of_cycles_side": "subcritical Hopf points (stable steady "
                             "state)" if l2 < 0 else "supercritical Hopf points (unstable "
                             "steady state)"})
            out[sp_.kind].append(item)
    for c in diag.lpc:
        pts = [{names[0]: c.parameters[k, 0], names[1]: c.parameters[k, 1],
                "amplitude_yR": c.values["amplitude"][k, 1],
                "amplitude_vR": c.values["amplitude"][k, 3],
                "period_s": c.values["period"][k], "frequency_hz": 1 / c.values["period"][k],
                "unit_multiplier_error": c.values["unit_multiplier_error"][k]}
               for k in range(len(c))]
        out["lpc_curves"].append({"points": pts, "stop_reasons": c.info["stop_reasons"],
                                  "from_bautin": (np.asarray(c.info["bautin"])
                                                  * fam.scales).tolist()})
    out["wall_time_s"] = diag.wall_time_s
    out["cpu_time_s"] = diag.cpu_time_s
    return out


def fold_offsets(diag: Diagram2) -> list[np.ndarray]:
    """For each LPC curve, v2(LPC) − v2(Hopf) at the same v1: the width, in the second
    parameter, of the band between the Hopf curve and the fold of cycles (where a stable
    steady state and a stable cycle coexist on the subcritical side).  v2(Hopf) is the root
    of the Routh–Hurwitz H_3(v1, v2) = 0 (brentq) next to the Hopf curve; NaN where no
    Hopf point lies within 5 % of the second parameter's range."""
    fam = diag.family
    width = diag.box[1][1] - diag.box[1][0]
    out = []
    for c in diag.lpc:
        offsets = []
        for v1, v2 in c.parameters:
            guess = _nearest_crossing(diag.hopf, v1, v2)
            lo = max(guess - 0.05 * width, diag.box[1][0])
            hi = min(guess + 0.05 * width, diag.box[1][1])
            try:
                root = brentq(lambda y, v1=v1: fam.hurwitz_h3((v1, y)), lo, hi, xtol=1e-13)
            except ValueError:
                root = np.nan
            offsets.append(v2 - root)
        out.append(np.array(offsets))
    return out


def _nearest_crossing(curves: list[Curve], v1: float, v2: float) -> float:
    """The v2 of the Hopf curves' crossing of v1 = const nearest to v2 (linear between
    curve points), or v2 itself if there is none."""
    best, dist = v2, np.inf
    for c in curves:
        p = c.parameters
        g = p[:, 0] - v1
        for k in np.flatnonzero(g[:-1] * g[1:] <= 0):
            if g[k] == g[k + 1]:
                continue
            w = g[k] / (g[k] - g[k + 1])
            y = (1 - w) * p[k, 1] + w * p[k + 1, 1]
            if abs(y - v2) < dist:
                best, dist = y, abs(y - v2)
    return float(best)
