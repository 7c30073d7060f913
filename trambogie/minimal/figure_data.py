"""Everything the minimal-model figures draw, computed here (``trambogie figures minimal``).

:func:`minimal_figure_data` runs the analyses of :mod:`trambogie.minimal` for one parameter
set and returns plain arrays and numbers; :mod:`trambogie.viz.minimal_figures` only draws
them (the drawing layer never runs a model).  What is computed, by figure:

- creep characteristics: the bilinear law (16) and Polach's law (4) at V_0 over
  0 … 2 ν_y0, Polach's force and gradient at ν_y0 (the fit of ``minimal_baseline.toml``);
- stability maps: Routh–Hurwitz classes and H_3 of the linearisation (7) on a 200 × 200
  (c_R, c_A) grid for the gradient variants (0.8/1/1.2 k_2, 0.8/1.2 F_N) and whether each
  variant's slope lies beyond the critical slope (12);
- root locus over c_A = 0.1 … 5 c_A with the unstable ranges;
- energy balance W(η, ε) of (11), the W = 0 boundaries for 0.9/1/1.2 k_2 and the dominant
  eigenmode's (η, ε);
- time histories: simulations of (1)–(3) (bilinear law: baseline and 1.5 c_A; Polach),
  their envelopes, the growth predictions e^(Re λ t) and (19) anchored where the run's
  growth fit starts, and the limit-cycle amplitudes (23), (21)–(22);
- creepage range: the creepage interval of each limit cycle's last ``LIMIT_CYCLES`` cycles
  on its law.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from trambogie import signals
from trambogie.minimal import energy, linear, modal, stability_map
from trambogie.minimal.laws import lateral_law
from trambogie.minimal.params import MinimalParams
from trambogie.minimal.simulate import LIMIT_CYCLES, SimulationResult, simulate
from trambogie.minimal.steady import SteadyState, steady_state
from trambogie.params import scanned

SIM_DURATION = 30.0  # s, long enough for the baseline limit cycle (growth ~0.23 1/s)
MAP_N = 200
CA_FACTOR_SECOND_RUN = 1.5  # the second bilinear run: a stiffer axle grows faster
ENERGY_K2_FACTORS = (0.9, 1.0, 1.2)


@dataclass(frozen=True)
class Characteristics:
    """Both laws over ``nu`` [-]: forces [N]; Polach's force and gradient at ν_y0 [N]."""

    nu: np.ndarray
    bilinear: np.ndarray
    polach: np.ndarray
    polach_force_at_nu0: float
    polach_gradient_at_nu0: float


@dataclass(frozen=True)
class MapVariant:
    label: str
    gradient: float  # dF_y/dν_y [N]
    classes: np.ndarray
    h3: np.ndarray
    unstable_share: float
    beyond_critical_slope: bool  # the variant's slope is steeper than k2c of eq. (12)


@dataclass(frozen=True)
class EnergyMap:
    eta: np.ndarray  # (n_eta,)
    eps: np.ndarray  # (n_eps,) [rad]
    W: np.ndarray  # (n_eps, n_eta): W / (A² ω π) [N s/m]
    k2_critical: float
    boundaries: list[tuple[float, tuple[np.ndarray, np.ndarray] | None]]  # (k2 factor, curve)
    mode_eta: float
    mode_eps: float


@dataclass(frozen=True)
class SimulatedCase:
    """One simulation with what its time-history panel needs."""

    name: str
    run: SimulationResult
    envelope_t: np.ndarray
    envelope: np.ndarray
    prediction: dict  # modal.limit_cycle_prediction of the case's parameters
    eigen_growth_rate: float  # Re λ of the dominant mode [1/s]
    predicted_eigen: np.ndarray  # anchored e^(Re λ t) envelope over run.t [m/s]
    predicted_modal: np.ndarray  # anchored e^(σ t) envelope, σ of (19) [m/s]


@dataclass
class MinimalFigureData:
    """Inputs of every figure of :mod:`trambogie.viz.minimal_figures`."""

    params: MinimalParams
    steady: SteadyState
    characteristics: Characteristics
    map_cR: np.ndarray = field(default_factory=lambda: np.zeros(0))
    map_cA: np.ndarray = field(default_factory=lambda: np.zeros(0))
    map_variants: list[MapVariant] = field(default_factory=list)
    root_locus: linear.RootLocus | None = None
    baseline_eigenvalues: np.ndarray = field(default_factory=lambda: np.zeros(0))
    energy: EnergyMap | None = None
    time_cases: list[SimulatedCase] = field(default_factory=list)
    limit_cycles: dict[str, SimulationResult] = field(default_factory=dict)


def characteristics(p: MinimalParams, nu_max: float) -> Characteristics:
    s = steady_state(p)
    nu = np.linspace(0.0, nu_max, 1500)
    Fb = lateral_law(p, "bilinear")(nu, s.V0)[0]
    Fp = lateral_law(p, "polach")(nu, s.V0)[0]
    F0, dF0 = (float(v) for v in lateral_law(p, "polach")(s.nu_y0, s.V0))
    return Characteristics(nu, np.asarray(Fb), np.asarray(Fp), F0, dF0)


def _maps(p: MinimalParams) -> tuple[np.ndarray, np.ndarray, list[MapVariant]]:
    grid = stability_map.default_grid(p, MAP_N)
    out = []
    for label, grad in stability_map.gradient_variants(p):
        smap = stability_map.stability_map(p, *grid, gradient=grad)
        beyond = grad / p.k3 > energy.critical_slope(p, smap.V0)
        out.append(MapVariant(label, grad, smap.classes, smap.h3,
                              1.0 - smap.fractions()["stable"], bool(beyond)))
    return grid[0], grid[1], out


def _energy(p: MinimalParams) -> EnergyMap:
    V0 = steady_state(p).V0
    kappa = energy.creep_damping(p, V0)
    eta = np.linspace(0.0, 1.5, 300)
    eps = np.linspace(-math.pi, 3 * math.pi, 600)
    W = energy.cycle_energy(eta[None, :], eps[:, None], p.dA, p.dR, kappa) / math.pi
    boundaries = [(f, energy.zero_energy_boundary(p.dA, p.dR, f * kappa))
                  for f in ENERGY_K2_FACTORS]
    mode = linear.dominant_mode(linear.linearise(p))
    ratio = complex(mode.shape[0] / mode.shape[1])
    return EnergyMap(eta, eps, W, energy.critical_slope(p, V0), boundaries, abs(ratio),
                     math.atan2(ratio.imag, ratio.real))


def _anchored(t: np.ndarray, run: SimulationResult, te: np.ndarray, ae: np.ndarray,
              sigma: float, limit: float) -> np.ndarray:
    """a(t) = a(t_s) e^{σ (t − t_s)} anchored where the run's growth fit starts (t_s),
    capped at twice the limit cycle so that the curve leaves the panel at its top."""
    t_s = run.metrics["growth_fit_window_s"][0]
    if not math.isfinite(t_s):
        return np.full(t.shape, np.nan)
    a0 = float(np.interp(t_s, te, ae))
    return np.minimum(a0 * np.exp(np.clip(sigma * (t - t_s), -700.0, 700.0)), 2.0 * limit)


def _time_case(name: str, q: MinimalParams, run: SimulationResult) -> SimulatedCase:
    f = run.metrics.get("frequency_hz")
    min_period = 0.7 / f if f and math.isfinite(f) else None
    te, ae = signals.envelope(run.t, run.vR, min_period=min_period)
    pred = modal.limit_cycle_prediction(q)
    lam = float(linear.dominant_mode(linear.linearise(q)).growth_rate_per_s)
    limit = pred["vR_amplitude_exact"]
    limit = limit if limit is not None and math.isfinite(limit) else float(np.max(ae))
    return SimulatedCase(name, run, te, ae, pred, lam,
                         _anchored(run.t, run, te, ae, lam, limit),
                         _anchored(run.t, run, te, ae, pred["growth_rate_per_s"], limit))


def minimal_figure_data(p: MinimalParams, duration: float = SIM_DURATION) -> MinimalFigureData:
    """Compute the inputs of all minimal-model figures for the parameter set ``p``."""
    s = steady_state(p)
    data = MinimalFigureData(p, s, characteristics(p, 2.2 * s.nu_y0))
    data.map_cR, data.map_cA, data.map_variants = _maps(p)
    data.root_locus = linear.root_locus(p)
    data.baseline_eigenvalues = linear.eigenvalues(linear.linearise(p))
    data.energy = _energy(p)
    stiff = scanned(p, cA=CA_FACTOR_SECOND_RUN * p.cA)
    runs = {"bilinear": (p, simulate(p, law="bilinear", duration=duration)),
            f"bilinear, {CA_FACTOR_SECOND_RUN:g} cA": (stiff, simulate(stiff, law="bilinear",
                                                                         duration=duration)),
            "polach": (p, simulate(p, law="polach", duration=duration))}
    data.time_cases = [_time_case(name, q, run) for name, (q, run) in runs.items()
                       if name != "polach"]
    data.limit_cycles = {name: run for name, (_, run) in runs.items()
                         if name in ("bilinear", "polach")}
    return data


def last_cycles_mask(run: SimulationResult, cycles: int = LIMIT_CYCLES) -> np.ndarray:
    """Samples of the run's last ``cycles`` periods (all samples if it has no frequency)."""
    f = run.metrics.get("frequency_hz")
    if not f or not math.isfinite(f):
        return np.ones(run.t.shape, dtype=bool)
    return run.t >= run.t[-1] - cycles / f


# ---- what a run's figures draw over the run (trambogie.viz.run_data) ----------------------
PREDICTION_KEYS = ("growth_rate_per_s", "vR_amplitude_closed_form", "vR_amplitude_exact",
                   "frequency_hz")


def run_prediction(params) -> dict[str, float]:
    """The minimal model's predictions (19), (21)–(23) for a run's figures: growth rate σ
    of (19) [1/s], A_R ω of (23) and of (21)–(22) [m/s], frequency [Hz]; a prediction whose
    assumptions fail (NaN: no unstable mode) is left out."""
    pred = modal.limit_cycle_prediction(params)
    return {k: float(pred[k]) for k in PREDICTION_KEYS
            if pred.get(k) is not None and math.isfinite(float(pred[k]))}


def law_curve(params, law: str, FN: float, V0: float, nu_run: np.ndarray,
              n: int = 600) -> tuple[np.ndarray, np.ndarray]:
    """(ν, F_y) of the lateral creep law ``law`` at normal force ``FN`` [N] (the parameter
    set's if not > 0) and rolling speed ``V0`` [m/s], from 1.25 times the smallest to 1.25
    times the largest of a run's creepages ``nu_run``, always including ±0.25 max |ν| around
    0 (so the adhesion peak shows); n points.  The smoothed bilinear law is drawn as the
    bilinear one (its kinks are what the figure shows)."""
    from trambogie.minimal.laws import lateral_law
    from trambogie.params import with_values
    p = with_values(params, "characteristic", FN=FN) if FN > 0 else params
    m = float(np.max(np.abs(nu_run))) or 2.0 * p.nu_yc
    lo = min(1.25 * float(np.min(nu_run)), -0.25 * m)
    hi = max(1.25 * float(np.max(nu_run)), 0.25 * m)
    nu = np.linspace(lo, hi, n)
    F, _ = lateral_law(p, law if law != "bilinear_smooth" else "bilinear")(nu, V0)
    return nu, np.asarray(F)
