"""Bifurcation analysis of the minimal wheelset model (the paper's MatCont study).

Zehetbauer, Edelmann & Plöchl, VSD (2023), their nonlinear analyses (MatCont):
continuation in c_A* = c_A / c_A,baseline (parameter
name ``cA_scale``; any other field of :class:`~trambogie.minimal.params.MinimalParams` may
be used by its name) of

- the steady state (1)–(3) with its stability and Hopf points (type from the first
  Lyapunov coefficient, Kuznetsov's sign convention: l1 < 0 supercritical), and
- the periodic orbits born at each Hopf point (orthogonal collocation, Floquet stability,
  folds of cycles), with the amplitudes of y_R (in m and normalised with y_R0) and of ẏ_R.

The equations are those of :mod:`trambogie.minimal.model` (states x = [y_A, y_R, ẏ_A, ẏ_R]
in m, m, m/s, m/s, analytic Jacobian).  The model's constants V_0, V_c are those of the
steady state of the current parameter value, so the model is rebuilt (and cached) for each
parameter value, exactly as the linear analysis of :mod:`trambogie.minimal.linear` does.

Scaling.  The continuation library works on the scaled states z = (x − x_ref) / s with
s = ``STATE_SCALE`` = (1 mm, 1 mm, 0.3 m/s, 0.3 m/s), the order of the limit-cycle
amplitudes, so that arclength steps weigh displacements, velocities and the parameter
alike.  ż = f(x_ref + s z)/s: eigenvalues, periods and multipliers are unchanged.

Laws.  ``"polach"``: Polach's law with the friction decrease (4), smooth.  ``"bilinear"``:
the bilinear law (16) has kinks at ν_y = ±ν_yc where the Jacobian jumps; collocation and
the Lyapunov coefficient need a smooth right-hand side, so the continuation uses the
smoothed bilinear law of :func:`trambogie.creep.smoothed_bilinear_force` with the rounding
width ``smoothing`` (creepage units, default ``DEFAULT_SMOOTHING`` = 5e-5 = ν_yc / 120; the
force deviates from (16) by at most width·(k_1 − k_2)·k_3·ln 2 = 70 N at the kink).  The
cycle amplitude converges about quadratically as the width shrinks (amplitude of ẏ_R at
c_A* = 1: 0.13121, 0.13304, 0.13362, 0.13377, 0.13381 m/s for widths 4, 2, 1, 0.5,
0.25 × 1e-4, against 0.13383 m/s from the time simulation of the kinked law (16)); this is
checked in ``tests/test_minimal_bifurcation.py``.
The first Lyapunov coefficient of the bilinear law at a Hopf point in the falling regime
(where the law is affine) is exactly 0 up to the smoothing: the type of such a Hopf point
is decided by the kink, i.e. by the cycle branch (a "degenerate" Hopf: the branch leaves
it with finite amplitude).  ``type`` then reports what the cycle branch shows.

Amplitude = (max − min)/2 over the orbit (half peak-to-peak).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from trambogie.continuation import (
    Branch,
    CycleSettings,
    StepControl,
    System,
    continue_cycles_from_hopf,
    continue_equilibria,
)
from trambogie.continuation.arclength import ConvergenceError
from trambogie.continuation.lyapunov import first_lyapunov_coefficient
from trambogie.minimal.model import MinimalModel, build_model
from trambogie.minimal.params import MinimalParams
from trambogie.params import ParameterError, as_dict, with_values

STATE_NAMES = ("yA", "yR", "vA", "vR")
STATE_SCALE = np.array([1e-3, 1e-3, 0.3, 0.3])        # m, m, m/s, m/s
DEFAULT_SMOOTHING = 5e-5                              # creepage [-]
LAW_CHOICES = ("polach", "bilinear")
# |l1| of the scaled states below which a Hopf point counts as degenerate.  Polach's law gives
# |l1| = 3e-6 … 3e-5 for A = 0.2 … 0.4, resolved to three digits by the finite differences
# (step study in the tests); the smoothed bilinear law gives |l1| < 1e-12.
L1_DEGENERATE = 1e-9


@dataclass(frozen=True)
class Family:
    """The minimal model as a one-parameter family x' = f(x; value).

    Parameters
    ----------
    params : base parameter set.
    law : "polach" or "bilinear" (continued with the smoothed bilinear law).
    parameter : ``cA_scale`` or the name of a MinimalParams field.
    smoothing : rounding width of the smoothed bilinear law [-].
    """

    params: MinimalParams
    law: str = "polach"
    parameter: str = "cA_scale"
    smoothing: float = DEFAULT_SMOOTHING

    def __post_init__(self):
        check_family(self.params, self.law, (self.parameter,), self.smoothing)

    @property
    def baseline_value(self) -> float:
        """The parameter's value in ``params`` (1 for cA_scale)."""
        return baseline_value(self.params, self.parameter)

    @property
    def parameter_scale(self) -> float:
        """The library continues q = value / parameter_scale, so that q = O(1) and the
        arclength weighs the parameter like the scaled states (1 for cA_scale)."""
        return abs(self.baseline_value) or 1.0

    def params_at(self, value: float) -> MinimalParams:
        return apply_parameter(self.params, self.params, self.parameter, value)

    def model_at(self, value: float) -> MinimalModel:
        return _cached_model(self, float(value))

    @property
    def x_ref(self) -> np.ndarray:
        return self.model_at(self.baseline_value).x0

    def system(self) -> System:
        """The scaled system ż = f(x_ref + s z; q·parameter_scale)/s in the scaled
        parameter q (vectorised, analytic ∂f/∂x)."""
        ps = self.parameter_scale
        return scaled_system(lambda q: self.model_at(q * ps), self.x_ref)

    def physical_system(self) -> System:
        """x' = f(x; value) in SI states and the unscaled parameter value."""
        return System(lambda x, value: self.model_at(value).rhs(x), 4,
                      jac=lambda x, value: self.model_at(value).jacobian(x))

    def to_physical(self, z: np.ndarray) -> np.ndarray:
        return self.x_ref + STATE_SCALE * np.asarray(z)

    def to_scaled(self, x: np.ndarray) -> np.ndarray:
        return (np.asarray(x) - self.x_ref) / STATE_SCALE


def check_family(params: MinimalParams, law: str, parameters: tuple[str, ...],
                 smoothing: float) -> None:
    """One-line errors for a law, continuation parameter names and smoothing width."""
    if law not in LAW_CHOICES:
        raise ParameterError(f"--law {law!r}: choose one of {', '.join(LAW_CHOICES)}")
    names = set(as_dict(params))
    for name in parameters:
        if name != "cA_scale" and name not in names:
            raise ParameterError(
                f"--parameter {name!r}: not 'cA_scale' nor a model parameter "
                f"({', '.join(sorted(names))})")
    if not smoothing > 0:
        raise ParameterError(f"smoothing = {smoothing!r}: must be a positive creepage")


def baseline_value(params: MinimalParams, name: str) -> float:
    """A continuation parameter's value in ``params`` (1 for cA_scale)."""
    return 1.0 if name == "cA_scale" else float(getattr(params, name))


def parameter_change(base: MinimalParams, name: str, value: float) -> dict[str, float]:
    """The MinimalParams field(s) that continuation parameter ``name`` = ``value`` sets
    (cA_scale multiplies the c_A of ``base``)."""
    if name == "cA_scale":
        return {"cA": float(value) * base.cA}
    return {name: float(value)}


def apply_parameter(params: MinimalParams, base: MinimalParams, name: str, value: float
                    ) -> MinimalParams:
    """``params`` with the continuation parameter ``name`` set to ``value`` (cA_scale
    multiplies the c_A of ``base``)."""
    return with_values(params, f"--parameter {name}", **parameter_change(base, name, value))


def scaled_system(model_at, x_ref: np.ndarray) -> System:
    """ż = f(x_ref + s z)/s of the model ``model_at(q)`` for the (scaled) parameter q — a
    float or a vector — with s = STATE_SCALE (vectorised, analytic ∂f/∂x).

    f is evaluated in deviations from the model's steady state x_0,
    f(x) = A (x − x_0) − e_4 (F_y(ν_y) − F_y0)/m_R, which is the model's A x + b − e_4 F_y/m_R
    with A x_0 + b = e_4 F_y0/m_R used exactly: the lateral positions are ~1.5 m (measured
    from the outer wheel) and A x + b cancels to ~1e-11 m/s² of round-off, which would be
    the noise floor of every residual; in deviations the round-off scales with the
    deviation (this matters for the ill-conditioned fold-of-cycles system near a Bautin
    point).
    """
    s = STATE_SCALE

    def f(z, q):
        z = np.asarray(z)
        model = model_at(q)
        shift = x_ref - model.x0
        dx = (shift[:, None] + s[:, None] * z) if z.ndim == 2 else shift + s * z
        force, _ = model.creep_force(model.creepage(dx[3]))     # ẏ_R0 = 0
        out = model.A @ dx
        out[3] -= (force - model.steady.Fy0) / model.params.mR
        return out / (s[:, None] if z.ndim == 2 else s)

    def jac(z, q):
        z = np.asarray(z)
        if z.ndim == 1:
            return model_at(q).jacobian(x_ref + s * z) * s[None, :] / s[:, None]
        j = model_at(q).jacobian(x_ref[:, None] + s[:, None] * z)          # (K, 4, 4)
        return np.moveaxis(j * s[None, None, :] / s[None, :, None], 0, 2)

    return System(f, 4, jac=jac, vectorized=True)


def build_law_model(params: MinimalParams, law: str, smoothing: float) -> MinimalModel:
    """The model with Polach's law or the bilinear law smoothed over ``smoothing``."""
    if law == "polach":
        return build_model(params, "polach")
    return build_model(params, "bilinear_smooth", smoothing)


@lru_cache(maxsize=256)
def _cached_model(family: Family, value: float) -> MinimalModel:
    return build_law_model(family.params_at(value), family.law, family.smoothing)


@dataclass
class Diagram:
    """Result of :func:`bifurcation_diagram` (branches in physical units)."""

    family: Family
    p_range: tuple[float, float]
    equilibria: Branch
    cycles: list[Branch] = field(default_factory=list)
    wall_time_s: float = 0.0


# Step control tuned to the scaled variables: the parameter range is O(1), cycle
# amplitudes O(0.1 … 1) in z.
EQ_STEPS = StepControl(ds=0.05, ds_min=1e-7, ds_max=0.25, max_steps=400)
CYCLE_STEPS = StepControl(ds=0.02, ds_min=1e-7, ds_max=0.1, max_steps=300)
CYCLE_SETTINGS = CycleSettings(intervals=24, degree=4, adapt_every=3, n_samples=96)


def bifurcation_diagram(family: Family, p_range: tuple[float, float] = (0.1, 5.0),
                        targets: tuple[float, ...] | None = None,
                        eq_steps: StepControl = EQ_STEPS,
                        cycle_steps: StepControl = CYCLE_STEPS,
                        cycle_settings: CycleSettings = CYCLE_SETTINGS) -> Diagram:
    """Equilibrium branch over ``p_range`` and the cycle branch of every Hopf point.

    Parameters
    ----------
    family : model, law and continuation parameter.
    p_range : (min, max) of the parameter.
    targets : parameter values at which the cycles are located exactly ("target" special
        points); default: the baseline value (cA_scale = 1) when inside the range.
    """
    lo, hi = float(min(p_range)), float(max(p_range))
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise ParameterError(f"--range {p_range}: need two finite values, min < max")
    if family.parameter == "cA_scale" and lo <= 0:
        raise ParameterError(f"--range {p_range}: cA_scale must stay positive")
    if targets is None:
        targets = (family.baseline_value,) if lo <= family.baseline_value <= hi else ()
    t0 = time.perf_counter()
    system = family.system()
    ps = family.parameter_scale
    try:
        family.model_at(lo)
    except ParameterError as exc:
        raise ParameterError(f"--range start {lo}: {exc}") from None
    x_lo = family.to_scaled(family.model_at(lo).x0)
    q_range = (lo / ps, hi / ps)
    eq = continue_equilibria(system, x_lo, lo / ps, q_range, eq_steps, direction=1,
                             parameter_name=family.parameter, state_names=STATE_NAMES)
    cycles: list[Branch] = []
    for hopf in eq.specials("hopf"):
        joined = _branch_ending_at(cycles, hopf, q_range[1] - q_range[0])
        if joined is not None:
            hopf.data["cycle_branch"] = joined   # already reached from another Hopf point
            continue
        try:
            cyc = continue_cycles_from_hopf(system, hopf, q_range, cycle_steps, cycle_settings,
                                            family.parameter, STATE_NAMES,
                                            tuple(t / ps for t in targets))
        except ConvergenceError as exc:
            hopf.data["cycle_error"] = str(exc)
            continue
        hopf.data["cycle_branch"] = len(cycles)
        cycles.append(cyc)
    eq = _to_physical(family, eq)
    cycles = [_to_physical(family, c) for c in cycles]
    for hopf in eq.specials("hopf"):
        hopf.data["amplitude_coefficient_vR"] = _amplitude_coefficient(hopf.data, 3)
    _classify_hopf(eq, cycles)
    return Diagram(family, (lo, hi), eq, cycles, time.perf_counter() - t0)


def _amplitude_coefficient(d: dict, i: int) -> float:
    """Weakly nonlinear prediction amp_i ≈ K √|p − p_H| of the cycle amplitude of state i
    (physical units per √parameter), from |z|² = −Re λ/(ω l1), amp_i = 2 |q_i| |z| with
    l1 and q of the scaled states."""
    if d["lyapunov_scaled"] == 0 or not np.isfinite(d["dre_dp"]):
        return float("inf")
    q = np.asarray(d["eigenvector_scaled"])
    ratio = abs(d["dre_dp"] / (d["omega"] * d["lyapunov_scaled"]))
    return float(2 * abs(q[i]) * STATE_SCALE[i] * math.sqrt(ratio))


def _to_physical(family: Family, br: Branch) -> Branch:
    s, ps = STATE_SCALE, family.parameter_scale
    br.parameter = br.parameter * ps
    br.state = family.to_physical(br.state)
    br.state_min = family.to_physical(br.state_min)
    br.state_max = family.to_physical(br.state_max)
    br.amplitude = br.amplitude * s
    if br.profiles is not None:
        br.profiles = family.to_physical(br.profiles)
    for sp in br.special:
        sp.parameter = sp.parameter * ps
        sp.state = family.to_physical(sp.state)
        if "dre_dp" in sp.data:
            sp.data["dre_dp"] = sp.data["dre_dp"] / ps
        if "amplitude" in sp.data:
            sp.data["amplitude"] = np.asarray(sp.data["amplitude"]) * s
        for key in ("state_min", "state_max", "mean", "profile"):
            if key in sp.data:
                sp.data[key] = family.to_physical(sp.data[key])
        if "eigenvector" in sp.data:
            sp.data["eigenvector_scaled"] = np.asarray(sp.data["eigenvector"])
            q = np.asarray(sp.data["eigenvector"]) * s
            sp.data["eigenvector"] = q / np.linalg.norm(q)
        if "lyapunov" in sp.data:
            # l1 depends on the coordinates through the normalisation ⟨q, q⟩ = 1; only its
            # sign is invariant.  Report it for the SI states (what MatCont gives for the
            # model written in SI units) and keep the value of the scaled states.
            sp.data["lyapunov_scaled"] = sp.data["lyapunov"]
            sp.data["lyapunov"], _ = first_lyapunov_coefficient(
                family.physical_system(), sp.state, sp.parameter)
            sp.data["lyapunov_units"] = ("SI states [yA, yR, vA, vR] in m, m, m/s, m/s with "
                                         "<q, q> = 1")
    br.info["state_scale"] = s.tolist()
    return br


def _branch_ending_at(cycles: list[Branch], hopf, width: float) -> int | None:
    """Index of a cycle branch that shrank to zero amplitude at this Hopf point."""
    for b, cyc in enumerate(cycles):
        if (cyc.info.get("stop_reason") == "amplitude_vanished" and len(cyc)
                and abs(cyc.parameter[-1] - hopf.parameter) < 0.02 * width):
            return b
    return None


def _classify_hopf(eq: Branch, cycles: list[Branch]) -> None:
    """Type of each Hopf point, cross-checked with the stability of the nearby cycles.

    ``type`` follows the sign of l1 (Kuznetsov) when |l1| > ``L1_DEGENERATE``.  Otherwise
    (the bilinear law is affine around the operating point, so l1 = 0 up to the smoothing)
    the Hopf point is degenerate and ``type`` says what the cycle branch does just off the
    Hopf parameter: stable cycles — "supercritical", unstable — "subcritical".
    """
    for hopf in eq.specials("hopf"):
        d = hopf.data
        b = d.get("cycle_branch")
        d["first_cycles_stable"] = None
        if b is not None and len(cycles[b]):
            cyc = cycles[b]
            off = np.abs(cyc.parameter - hopf.parameter) > 1e-6 * max(1.0, abs(hopf.parameter))
            near = np.flatnonzero(off)
            if len(near):
                k = near[np.argmin(np.abs(cyc.parameter[near] - hopf.parameter))]
                d["first_cycles_stable"] = bool(cyc.stable[k])
        d["degenerate"] = abs(d["lyapunov_scaled"]) <= L1_DEGENERATE
        if d["degenerate"] and d["first_cycles_stable"] is not None:
            d["type"] = "supercritical" if d["first_cycles_stable"] else "subcritical"
            d["type_source"] = "cycle branch (l1 = 0: degenerate Hopf point)"
        else:
            d["type_source"] = "sign of the first Lyapunov coefficient"


# The study drawn by ``trambogie figures bifurcation``: the paper's c_A* range and the three
# friction ratios A around the Bautin point (subcritical at 0.2, supercritical at 0.36, 0.4).
FIGURE_RANGE = (0.1, 5.0)
FIGURE_A_VALUES = (0.2, 0.36, 0.4)


@dataclass
class CreepageData:
    """What the creepage figure draws for one diagram, evaluated here so that the figure
    code does not run the model.

    nu, force : creep characteristic F_y(ν_y) [-, N] at the family's baseline value;
    nu_y0, nu_yc : steady creepage and the bilinear law's critical creepage [-];
    targets : (parameter, min ν_y, max ν_y) of each located cycle ("target");
    branches : (min ν_y, max ν_y) arrays over the orbits of each cycle branch.
    """

    nu: np.ndarray
    force: np.ndarray
    nu_y0: float
    nu_yc: float
    targets: list[tuple[float, float, float]]
    branches: list[tuple[np.ndarray, np.ndarray]]


def creepage_data(diag: Diagram, nu_max: float = 0.1, n: int = 2001) -> CreepageData:
    """Creep characteristic and the creepage ranges exploited by the cycles of ``diag``."""
    fam = diag.family
    model = fam.model_at(fam.baseline_value)
    nu = np.linspace(0.0, nu_max, n)
    force, _ = model.creep_force(nu)
    targets = []
    for cyc in diag.cycles:
        for tgt in cyc.specials("target"):
            prof_nu = fam.model_at(tgt.parameter).creepage(tgt.data["profile"][:, 3])
            targets.append((tgt.parameter, float(prof_nu.min()), float(prof_nu.max())))
    return CreepageData(nu, np.asarray(force), model.steady.nu_y0, fam.params.nu_yc, targets,
                        [creepage_range(fam, cyc) for cyc in diag.cycles])


def figure_diagrams(params: MinimalParams) -> tuple[dict[str, Diagram], dict[str, Diagram]]:
    """The diagrams of ``trambogie figures bifurcation``: Polach for each of
    FIGURE_A_VALUES, and Polach (A of ``params``) with the smoothed bilinear law."""
    polach = {f"Polach, A = {A:g}": bifurcation_diagram(
        Family(with_values(params, A=A), "polach"), FIGURE_RANGE) for A in FIGURE_A_VALUES}
    pair = {f"Polach, A = {params.A:g}": bifurcation_diagram(Family(params, "polach"),
                                                             FIGURE_RANGE),
            "bilinear (smoothed)": bifurcation_diagram(Family(params, "bilinear"), FIGURE_RANGE)}
    return polach, pair


def creepage_range(family: Family, br: Branch) -> tuple[np.ndarray, np.ndarray]:
    """Minimum and maximum lateral creepage ν_y over each orbit of a cycle branch."""
    lo, hi = [], []
    for value, prof in zip(br.parameter, br.profiles, strict=True):
        nu = family.model_at(value).creepage(prof[:, 3])
        lo.append(nu.min())
        hi.append(nu.max())
    return np.array(lo), np.array(hi)


def summary(diag: Diagram) -> dict:
    """JSON-ready result: hopf, cycles, folds (of cycles), wall_time_s (CLI contract)."""
    fam = diag.family
    hopf = []
    for sp in diag.equilibria.specials("hopf"):
        d = sp.data
        hopf.append({
            "parameter": sp.parameter, "frequency_hz": d["frequency_hz"],
            "lyapunov": d["lyapunov"], "lyapunov_scaled": d["lyapunov_scaled"],
            "type": d["type"],
            "first_cycles_stable": d.get("first_cycles_stable"),
            "degenerate": d["degenerate"], "type_source": d["type_source"],
            "dre_dp": d["dre_dp"], "amplitude_coefficient_vR": d["amplitude_coefficient_vR"],
            "yA": sp.state[0], "yR": sp.state[1],
        })
    cycles, folds, others, at = [], [], [], []
    for b, br in enumerate(diag.cycles):
        nu_lo, nu_hi = creepage_range(fam, br)
        yr0 = np.array([fam.model_at(v).steady.yR0 for v in br.parameter])
        for k in range(len(br)):
            cycles.append({
                "branch": b, "parameter": br.parameter[k],
                "amplitude_yR": br.amplitude[k, 1],
                "amplitude_yR_normalised": br.amplitude[k, 1] / yr0[k],
                "amplitude_vR": br.amplitude[k, 3], "period_s": br.period[k],
                "frequency_hz": 1.0 / br.period[k], "stable": bool(br.stable[k]),
                "creepage_min": nu_lo[k], "creepage_max": nu_hi[k],
            })
        for sp in br.special:
            item = {"branch": b, "kind": sp.kind, "parameter": sp.parameter,
                    "period_s": sp.data.get("period")}
            if sp.kind in ("cycle_fold", "target"):
                yr0 = fam.model_at(sp.parameter).steady.yR0
                item.update(_cycle_item(sp.data["amplitude"], yr0, sp.data["stable"]))
                nu = fam.model_at(sp.parameter).creepage(sp.data["profile"][:, 3])
                item["creepage_min"], item["creepage_max"] = nu.min(), nu.max()
            if sp.kind == "cycle_fold":
                item["at_degenerate_hopf"] = _at_degenerate_hopf(diag.equilibria, sp.parameter)
                folds.append(item)
            elif sp.kind == "target":
                at.append(item)
            else:
                others.append(item)
    eq = diag.equilibria
    return {
        "parameter": fam.parameter, "range": list(diag.p_range), "law": fam.law,
        "smoothing": fam.smoothing if fam.law == "bilinear" else None,
        "hopf": hopf, "cycles": cycles, "folds": folds, "cycle_bifurcations": others,
        "cycles_at": at,
        "equilibria": {"parameter": eq.parameter, "yR0": eq.state[:, 1],
                       "stable": eq.stable,
                       "max_real_eigenvalue": np.real(eq.spectrum[:, 0])},
        "cycle_stop_reasons": [c.info.get("stop_reason") for c in diag.cycles],
        "wall_time_s": diag.wall_time_s,
    }


def _at_degenerate_hopf(eq: Branch, value: float) -> bool:
    """A fold of cycles within 1e-6 (relative) of a degenerate Hopf point: the turning of a
    vertical family caused by the smoothing of the bilinear law's kink, not a physical fold
    of the kinked law."""
    return any(h.data.get("degenerate") and abs(h.parameter - value) <= 1e-6 * abs(h.parameter)
               for h in eq.specials("hopf"))


def _cycle_item(amp: np.ndarray, yr0: float, stable: bool) -> dict:
    return {"amplitude_yR": amp[1], "amplitude_yR_normalised": amp[1] / yr0,
            "amplitude_vR": amp[3], "stable": bool(stable)}


def cycle_at(diag: Diagram, value: float, stable_only: bool = False) -> list[dict]:
    """Cycles at a parameter value, interpolated along each monotone piece of each branch."""
    out = []
    for b, br in enumerate(diag.cycles):
        par = br.parameter
        for k in range(len(br) - 1):
            if (par[k] - value) * (par[k + 1] - value) > 0 or par[k] == par[k + 1]:
                continue
            w = (value - par[k]) / (par[k + 1] - par[k])
            stable = bool(br.stable[k] if w < 0.5 else br.stable[k + 1])
            if stable_only and not stable:
                continue
            amp = (1 - w) * br.amplitude[k] + w * br.amplitude[k + 1]
            out.append({"branch": b, "index": k, "amplitude": amp, "stable": stable,
                        "period_s": (1 - w) * br.period[k] + w * br.period[k + 1]})
    return out
