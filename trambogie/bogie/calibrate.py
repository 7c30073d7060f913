"""The detailed bogie calibrated to the two modes behind Table 1, and the paper's c_A variants
(issue 10 §2-§3).

Table 1 of Zehetbauer, Edelmann & Plöchl (VSD 2023) was derived from their detailed model
"so as to meet its two relevant lateral modes".  The targets here are those two modes as the
reduction of :mod:`trambogie.bogie.reduce` sees them - frequency, receptance modal mass at
the inner leading rim's contact point and damping ratio, structure only - computed from
Table 1 by the same library (:func:`trambogie.reduction.parameter_file.minimal_structure_modes`
of the minimal model's own M, D, K), not typed in.

This module holds the evaluation of one parameter point (settle in the curve, reduce, and
every mode of 20-200 Hz with the creep forces), the free parameters with their bounds and
reasons, the calibration driver around :func:`trambogie.calibration.calibrate` and the
solve for ``cA_scale``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from trambogie.bogie import names
from trambogie.bogie import reduce as bogie_reduce
from trambogie.bogie.modes import Linearisation
from trambogie.reduction import (DEFAULT_BAND_HZ, band_grid, chain_from_modes,
                                 decompose, rank_modes)
from trambogie.reduction.identify import DEGENERATE_HZ

TARGET_NAMES = ("f1", "m1", "zeta1", "f2", "m2", "zeta2")
STABILITY_BAND_HZ = (20.0, 200.0)


def table1_targets() -> dict[str, float]:
    """Table 1's two structural modes at the rim contact (f [Hz], m [kg], ζ [-])."""
    from trambogie.minimal.params import load_minimal
    from trambogie.reduction.parameter_file import minimal_structure_modes
    m1, m2 = minimal_structure_modes(load_minimal())
    return {"f1": m1.frequency_hz, "m1": m1.mass, "zeta1": m1.damping_ratio,
            "f2": m2.frequency_hz, "m2": m2.mass, "zeta2": m2.damping_ratio}


@dataclass
class CurveMode:
    """A mode of the full linearisation (creep forces included) about the curve state.

    frequency_hz, growth_rate [1/s], damping_ratio [-]; energy: share of the mode's kinetic
    energy per body group (largest first); eta: Re(u_A/u_R) at the inner leading contact.
    """

    frequency_hz: float
    growth_rate: float
    damping_ratio: float
    energy: dict[str, float]
    eta: float

    @property
    def label(self) -> str:
        top = list(self.energy.items())[:2]
        return ", ".join(f"{k} {v:.0%}" for k, v in top)

    def as_dict(self) -> dict:
        return {"frequency_hz": self.frequency_hz, "growth_rate_per_s": self.growth_rate,
                "damping_ratio": self.damping_ratio, "energy": self.energy, "eta": self.eta,
                "label": self.label}


def _body_groups(model) -> dict[str, list[int]]:
    """Full ODE2 coordinate indices per body group (car body, frame, axles, hubs, rims)."""
    mbs, h = model.mbs, model.h

    def coords(node: int) -> list[int]:
        start = mbs.GetNodeODE2Index(node)
        return list(range(start, start + 6))

    groups = {names.CARBODY: coords(model.body_node(h.carbody)),
              names.frame_name(names.bogie_of(next(iter(h.axles)))): coords(
                  model.body_node(h.frame))}
    for a, beam in h.axles.items():
        nodes = sorted({int(n) for n in list(beam.line) + list(beam.nodes)})
        groups[a] = [c for n in nodes for c in coords(n)]
    for w, wheel in h.wheels.items():
        hub, rim = names.wheel_body_names(w)
        groups[hub], groups[rim] = coords(wheel.hub_node), coords(wheel.rim_node)
    return groups


def curve_modes(model, band_hz: tuple[float, float] = STABILITY_BAND_HZ,
                lin: Linearisation | None = None) -> list[CurveMode]:
    """Every oscillatory mode in ``band_hz`` of ``model`` linearised about its current state
    with all contact forces, by frequency, with its kinetic-energy split per body group
    (full mass matrix, q = basis z)."""
    lin = lin or Linearisation(model)
    with _one_thread():
        M_full = np.asarray(model.mbs.ComputeLinearizedSystem(
            lin.settings, projectIntoConstraintNullspace=False)[0])
    groups = _body_groups(model)
    out = []
    for lam, z in lin.modes(*band_hz):
        q = lin.basis @ z
        energy = {}
        for name, idx in groups.items():
            qg = q[idx]
            energy[name] = float(np.real(np.conj(qg) @ M_full[np.ix_(idx, idx)] @ qg))
        total = sum(energy.values())
        energy = dict(sorted(((k, v / total) for k, v in energy.items()), key=lambda kv: -kv[1]))
        uR, uA = complex(lin.row_rim @ z), complex(lin.row_hub @ z)
        out.append(CurveMode(lam.imag / (2 * math.pi), lam.real, -lam.real / abs(lam),
                             energy, (uA / uR).real if abs(uR) > 0 else math.nan))
    return out


def _one_thread():
    from threadpoolctl import threadpool_limits
    return threadpool_limits(1)


@dataclass
class Evaluation:
    """One parameter point: the reduction's two modes and every 20-200 Hz mode with creep.

    targets : {f1, m1, zeta1, f2, m2, zeta2} of the two identified modes; chain : the 2-DOF
    chain from them (mA, mR, cA, cR, dA, dR); hub_rim_ratio : η of the two modes;
    modes : :class:`CurveMode` list (empty unless asked for); mode1_members /
    mode2_members : frequencies [Hz] of the decomposition's members of each mode (a
    near-degenerate pair has two); creep_damping : the inner leading contact's κ [N s/m];
    wheel_load : static mean wheel load [N].
    """

    targets: dict[str, float]
    chain: dict[str, float]
    hub_rim_ratio: tuple[float, float]
    modes: list[CurveMode]
    mode1_members: list[float]
    mode2_members: list[float]
    creep_damping: float
    wheel_load: float
    extra: dict = field(default_factory=dict)

    def others(self) -> list[CurveMode]:
        """The 20-200 Hz modes with creep other than mode 1's members."""
        return [m for m in self.modes
                if not any(abs(m.frequency_hz - f) < 0.6 for f in self.mode1_members)]

    def unstable(self, margin: float = 0.0) -> list[CurveMode]:
        """Modes other than mode 1's with growth rate above ``-margin`` [1/s]."""
        return [m for m in self.others() if m.growth_rate > -margin]

    def mode1_growth(self) -> float:
        """The largest growth rate [1/s] with creep among mode 1's members (reported only)."""
        rates = [m.growth_rate for m in self.modes
                 if any(abs(m.frequency_hz - f) < 0.6 for f in self.mode1_members)]
        return max(rates) if rates else math.nan

    def as_dict(self) -> dict:
        return {"targets": self.targets, "chain": self.chain,
                "hub_rim_ratio": list(self.hub_rim_ratio),
                "mode1_members_hz": self.mode1_members, "mode2_members_hz": self.mode2_members,
                "mode1_growth_rate_with_creep": self.mode1_growth(),
                "creep_damping": self.creep_damping, "wheel_load_N": self.wheel_load,
                "modes_with_creep": [m.as_dict() for m in self.modes],
                "other_unstable": [m.as_dict() for m in self.unstable()], **self.extra}


def exact_reduction(model, band_hz: tuple[float, float] = DEFAULT_BAND_HZ,
                    with_modes: bool = False) -> Evaluation:
    """The reduction's two modes of a model settled in the curve, from the exact modal
    decomposition instead of the rational fit (the calibration's cheap evaluation).

    What is equivalent: :func:`trambogie.bogie.reduce.reduce_model` samples the receptance
    H(s) = Σ C vᵢ wᵢᵀ B / (s − λᵢ) of the same structure-only linearisation
    (:func:`~trambogie.bogie.reduce.structure_linearisation`: the inner leading contact's
    velocity dependence frozen) from this decomposition and fits it; here the decomposition's
    pole pairs are ranked and their near-degenerate members combined by the same
    :func:`trambogie.reduction.rank_modes` (``degenerate_hz``, modal masses from the
    residues), and the 2-DOF chain is built by the same :func:`chain_from_modes`.  The two
    differ only by the fit's error, which ``trambogie reduce`` reports; checked on the
    calibrated model (``trambogie reduce curve_entry_r25_4ms --json``: frequencies, modal
    masses and damping ratios of the fit within 0.05 % of these, measured;
    tests/test_bogie_calibrate.py).  Each evaluation settles its own model (the curve state
    depends on the parameters: the settled state is not reused).  Cost: one settle (~1-2 s
    CPU, fast preset) and one eigen-decomposition (~1 s) instead of the fit's tens of
    seconds.
    """
    point = bogie_reduce.operating_point(model)
    lin, frozen = bogie_reduce.structure_linearisation(model)
    with _one_thread():
        structure = lin.driving_point(frozen)
        dec = decompose(structure, outputs={"hub": frozen.outputs[f"hub_contact_lateral.{lin.inner}"]})
        H = dec.receptance(band_grid(*band_hz, 601))
        (g1, g2), groups = rank_modes(list(dec.pairs), band_hz, float(np.max(np.abs(H))),
                                      DEGENERATE_HZ, source="exact decomposition")
        chain = chain_from_modes(g1.mode, g2.mode, Omega=point.Omega)
    targets = {}
    for i, g in enumerate((g1, g2), start=1):
        targets[f"f{i}"] = g.mode.frequency_hz
        targets[f"m{i}"] = g.mode.mass
        targets[f"zeta{i}"] = g.mode.damping_ratio
    return Evaluation(
        targets=targets, chain=chain.chain.as_dict(),
        hub_rim_ratio=tuple(dec.transfer_ratio("hub", g.members) for g in (g1, g2)),  # type: ignore[arg-type]
        modes=curve_modes(model, lin=lin) if with_modes else [],
        mode1_members=[p.frequency_hz for p in g1.members],
        mode2_members=[p.frequency_hz for p in g2.members],
        creep_damping=point.creep_damping, wheel_load=model.params.static_wheel_load,
        extra={"groups_in_band": [
            {"frequency_hz": g.mode.frequency_hz, "mass": g.mode.mass,
             "damping_ratio": g.mode.damping_ratio, "members": len(g.members)}
            for g in groups]})


def evaluate(scenario: str, overrides: list[str] | tuple[str, ...] = (),
             settle: float = bogie_reduce.SETTLE_S, with_modes: bool = False) -> Evaluation:
    """Load ``scenario`` with ``overrides``, settle ``settle`` s in the curve (the fast
    preset unless the scenario says otherwise) and :func:`exact_reduction`."""
    from trambogie.scenario import load_scenario
    from trambogie.scenario.runner import settled_in_curve
    sc = load_scenario(scenario, list(overrides))
    with _one_thread():
        model = settled_in_curve(sc, settle)
    return exact_reduction(model, with_modes=with_modes)


def relative_errors(achieved: Mapping[str, float], targets: Mapping[str, float]) -> dict:
    return {k: achieved[k] / targets[k] - 1.0 for k in targets}


# ---- free parameters -------------------------------------------------------------------

BASE_SCENARIO = "curve_entry_r25_4ms_generic"
WHEEL_LOAD_N = None  # None: the base model's static wheel load is kept (car body share)


@dataclass(frozen=True)
class Knob:
    """A free parameter of the bogie: its :class:`~trambogie.calibration.FreeParameter`
    (prior, bounds, unit, reason) and the model keys it sets (``apply``)."""

    name: str
    prior: float
    lower: float
    upper: float
    unit: str
    reason: str

    def free(self):
        from trambogie.calibration import FreeParameter
        return FreeParameter(self.name, self.prior, self.lower, self.upper, self.unit,
                             self.reason)


def _vector(base, index_values: Mapping[int, float]) -> list[float]:
    out = list(base)
    for i, v in index_values.items():
        out[i] = float(v)
    return out


def model_values(values: Mapping[str, float], base) -> dict[str, object]:
    """The model keys of a calibration point: {key: value} for ``--set`` / the model file.

    ``values``: the knobs (:data:`KNOBS` names); ``base``: the base model (BogieParams)
    whose other values stay.  The car body share is set so that the static wheel load
    stays the base model's: the unsprung masses change, the load on the rail must not
    (the contact's operating point, Table 1's F_N = 35 kN).
    """
    v = dict(values)
    out: dict[str, object] = {
        "axle_drop": v["axle_drop"], "leg_inset": v["leg_inset"],
        "leg_bending_stiffness": [v["leg_EI"], v["leg_EI"]],
        "leg_mass_per_length": v["leg_mass_per_length"],
        "crossbeam_bending_stiffness": [v["crossbeam_EI"], v["crossbeam_EI"]],
        "crossbeam_mass_per_length": v["crossbeam_mass_per_length"],
        "hub_mass": v["hub_mass"],
        "hub_inertia": [v["hub_inertia"], v["hub_inertia"] * base.hub_inertia[1]
                        / base.hub_inertia[0]],
        "rim_mass": v["rim_mass"],
        "rim_inertia": [v["rim_inertia"], v["rim_inertia"] * base.rim_inertia[1]
                        / base.rim_inertia[0]],
    }
    stiff = _vector(base.resilient_stiffness, {0: v["layer_radial"], 1: v["layer_radial"],
                                               2: v["layer_axial"], 3: v["layer_tilt"],
                                               4: v["layer_tilt"]})
    out["resilient_stiffness"] = stiff
    out["resilient_damping"] = [v["layer_damping_time"] * k for k in stiff]
    out["primary_stiffness"] = _vector(base.primary_stiffness, {1: v["primary_lateral"]})
    out["primary_damping"] = _vector(base.primary_damping,
                                     {1: v["primary_damping_time"] * v["primary_lateral"]})
    out["carbody_mass"] = _carbody_mass(out, base)
    return out


def _carbody_mass(keys: Mapping[str, object], base) -> float:
    """Car body share [kg] keeping the base model's static wheel load with new masses."""
    from dataclasses import replace
    trial = replace(base, **{k: tuple(v) if isinstance(v, list) else v for k, v in keys.items()})
    return base.carbody_mass + (base.supported_mass - trial.supported_mass)


def overrides(values: Mapping[str, float], base) -> list[str]:
    """``--set`` strings of :func:`model_values`, in the vehicle format's keys (suffixes
    applied to both axles: :func:`trambogie.vehicle.flat.flat_override`)."""
    from trambogie.vehicle.flat import flat_override
    return [f"{key}={_toml(value)}" for k, v in model_values(values, base).items()
            for key, value in flat_override(k, v)]


def _toml(v) -> str:
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(f"{float(x):.10g}" for x in v) + "]"
    return f"{float(v):.10g}"


# Free parameters: prior (the generic bogie's value, or for the portal's parts the typical
# value named), plausible bounds and why.  Bounds are what a tram designer could build,
# not what makes the fit easy.
KNOBS = (
    Knob("axle_drop", 0.12, 0.05, 0.20, "m",
         "crossbeam axis below the hub centres (leg length).  Low-floor portal axlebridges "
         "drop the crossbeam under the 350 mm floor; its underside must clear the rail top "
         "by ~60-80 mm (grooved rail, road surface) with a section ~0.1-0.15 m high: axis at "
         "0.14-0.29 m above the rail with r0 = 0.34 m"),
    Knob("leg_inset", 0.08, 0.03, 0.15, "m",
         "leg axis inboard of the wheel's hub centre = stub axle length: the hub's bearing "
         "pair (tapered roller, ~0.1-0.15 m long) sits on the stub, the leg inside the wheel "
         "disc"),
    Knob("leg_EI", 2.0e6, 2.0e5, 2.0e7, "N m^2",
         "EI of a leg (both planes): steel sections from a 60 mm solid square (2.3e5) to a "
         "160 mm one or an equivalent box (1.1e7); prior: ~100 mm solid (1.75e6)"),
    Knob("leg_mass_per_length", 80.0, 30.0, 250.0, "kg/m",
         "leg mass per length: steel areas of 38-320 cm^2 (60-180 mm solid square, cast "
         "legs with bosses); prior: 100 mm solid square (78.5 kg/m)"),
    Knob("crossbeam_EI", 8.61e6, 2.0e6, 6.0e7, "N m^2",
         "crossbeam EI (both planes): generic bogie's equivalent solid 170 mm circle (8.6e6); "
         "bounds: a 130 mm solid circle (3e6) to a 200 x 160 mm box with 15 mm walls (6e7)"),
    Knob("crossbeam_mass_per_length", 178.2, 80.0, 300.0, "kg/m",
         "crossbeam mass per length incl. spring seats and brackets: generic 178 kg/m "
         "(solid 170 mm circle); a welded box 100-300 kg/m"),
    Knob("hub_mass", 150.0, 60.0, 180.0, "kg",
         "hub with its bearing: 60-90 kg without, up to 150-180 kg with a brake disc on the "
         "wheel (generic 150 kg)"),
    Knob("hub_inertia", 2.0, 0.8, 5.0, "kg m^2",
         "hub inertia about a radial axis (the spin inertia keeps the generic ratio 1.5): "
         "0.8-5 kg m^2 for 60-180 kg at radii of gyration 0.12-0.17 m"),
    Knob("rim_mass", 110.0, 70.0, 160.0, "kg",
         "steel tyre of a 660-680 mm resilient wheel: 70-160 kg (thickness 50-75 mm new to "
         "worn; generic 110 kg)"),
    Knob("rim_inertia", 5.5, 3.0, 9.0, "kg m^2",
         "rim inertia about a radial axis (spin inertia: generic ratio 1.9): thin ring "
         "m r^2/2 with r = 0.28-0.33 m and 70-160 kg"),
    Knob("layer_radial", 2.0e8, 5.0e7, 3.0e8, "N/m",
         "resilient layer radial stiffness: 50-200 kN/mm for rubber-block wheels "
         "(Continental, wheel springs data sheet), to 300 kN/mm for compression-type "
         "rings (generic 200 kN/mm)"),
    Knob("layer_axial", 6.0e7, 1.0e7, 3.0e8, "N/m",
         "resilient layer axial stiffness: 10-300 kN/mm (shear- to compression-loaded "
         "rubber; generic 60 kN/mm)"),
    Knob("layer_tilt", 3.1e7, 2.0e6, 6.0e7, "N m/rad",
         "resilient layer camber/tilt stiffness: a ring of axial stiffness k_a at mean "
         "radius 0.2-0.3 m gives k_a r^2/2; 2-60 MN m/rad (generic 31 MN m/rad)"),
    Knob("layer_damping_time", 1.6e-4, 5.0e-5, 5.0e-4, "s",
         "one loss factor of the whole layer, D = t K: t w = 3-30 % at 100 Hz (natural "
         "rubber 5-15 %, high-damping compounds to 30 %; generic 1.6e-4 s)"),
    Knob("primary_lateral", 1.0e7, 2.0e6, 2.0e7, "N/m",
         "primary spring lateral stiffness per side: tram rubber/chevron springs 2-20 MN/m "
         "(generic 10 MN/m)"),
    Knob("primary_damping_time", 1.6e-4, 5.0e-5, 5.0e-4, "s",
         "loss factor of the primary springs laterally, D = t K: 3-30 % at 100 Hz (rubber; "
         "generic 1.6e-4 s)"),
)
KNOB_NAMES = tuple(k.name for k in KNOBS)


@dataclass(frozen=True)
class PointEvaluator:
    """The calibration's model as a picklable callable (for a process pool): knob values ->
    the six targets of :func:`exact_reduction`.  Only the two structural modes enter:
    growth rates, self-excitation and amplitudes are what the calibrated model predicts,
    never what it is fitted to (issue 10 §2)."""

    scenario: str
    base: object

    def __call__(self, values: Mapping[str, float]) -> dict[str, float]:
        return dict(evaluate(self.scenario, overrides(values, self.base)).targets)


# ---- the calibration -------------------------------------------------------------------

REGULARISATION = 0.02   # weight of ln(p / prior) against the targets' log errors
TARGET_SOURCE = ("Table 1 of Zehetbauer, Edelmann & Ploechl (VSD 2023) reduced by "
                 "trambogie.reduction (minimal_structure_modes of minimal_baseline)")
UNITS = {"f": "Hz", "m": "kg", "zeta": "-"}


def targets():
    """The six :class:`~trambogie.calibration.Target` values (Table 1's two modes)."""
    from trambogie.calibration import Target
    return [Target(k, v, UNITS[k.rstrip("12")], TARGET_SOURCE)
            for k, v in table1_targets().items()]


def process_map(workers: int):
    """A ``map`` over ``workers`` forked processes (1: the builtin map) and its pool."""
    if workers <= 1:
        return map, None
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("fork"))
    return pool.map, pool


def calibrate_bogie(scenario: str = BASE_SCENARIO, workers: int = 2, max_evaluations: int = 400,
                    regularisation: float = REGULARISATION,
                    initial: Mapping[str, float] | None = None, knobs=KNOBS,
                    on_evaluation=None):
    """Fit :data:`KNOBS` so that the reduction of ``scenario``'s bogie reproduces Table 1's
    two modes (:func:`targets`), by :func:`trambogie.calibration.calibrate`: squared log
    errors of the six targets plus ``regularisation`` × the log distance from the priors;
    the Jacobian's forward differences run on ``workers`` processes (each evaluation settles
    its own model: the curve state depends on the parameters).

    Returns the :class:`~trambogie.calibration.CalibrationResult`.
    """
    from trambogie.calibration import calibrate
    from trambogie.scenario import load_scenario
    base = load_scenario(scenario).model.flat()  # the knobs are flat keys
    mapper, pool = process_map(workers)
    try:
        return calibrate(PointEvaluator(scenario, base), [k.free() for k in knobs], targets(),
                         regularisation=regularisation, max_evaluations=max_evaluations,
                         initial=initial, map_fn=mapper, on_evaluation=on_evaluation,
                         diff_step=2e-2, tolerance=1e-4)
    finally:
        if pool is not None:
            pool.shutdown()


def objective(achieved: Mapping[str, float], goal: Mapping[str, float]) -> float:
    """Σ ln²(y / y*) over the six targets (the calibration's target part)."""
    return float(sum(math.log(achieved[k] / goal[k]) ** 2 for k in goal))


def start_points(n: int, knobs=KNOBS, seed: int = 0) -> list[dict[str, float]]:
    """``n`` scrambled-Sobol points in log space within the knobs' bounds (a multi-start:
    the identified modes change identity across the parameter space - a soft leg moves
    mode 1 from the axlebridge on its primaries to the hub on its leg - so a local
    least-squares start at the priors can sit in the wrong basin)."""
    from scipy.stats import qmc
    lo = np.log([k.lower for k in knobs])
    hi = np.log([k.upper for k in knobs])
    u = qmc.Sobol(len(knobs), scramble=True, seed=seed).random(n)
    return [{k.name: float(math.exp(v)) for k, v in zip(knobs, lo + (hi - lo) * row, strict=True)}
            for row in u]


@dataclass(frozen=True)
class _Scored:
    evaluator: PointEvaluator
    goal: dict

    def __call__(self, values: Mapping[str, float]) -> float:
        try:
            return objective(self.evaluator(values), self.goal)
        except Exception:  # noqa: BLE001 - a start point the reduction cannot read scores worst
            return math.inf


def best_start(scenario: str = BASE_SCENARIO, n: int = 32, workers: int = 2, seed: int = 0,
               knobs=KNOBS) -> tuple[dict[str, float], float, list[float]]:
    """The best of the priors and :func:`start_points` by :func:`objective`:
    (values, its objective, every point's objective)."""
    from trambogie.scenario import load_scenario
    base = load_scenario(scenario).model.flat()  # the knobs are flat keys
    points = [{k.name: k.prior for k in knobs}] + start_points(n, knobs, seed)
    score = _Scored(PointEvaluator(scenario, base), table1_targets())
    mapper, pool = process_map(workers)
    try:
        scores = list(mapper(score, points))
    finally:
        if pool is not None:
            pool.shutdown()
    i = int(np.argmin(scores))
    return points[i], scores[i], scores


@dataclass(frozen=True)
class Sensitivity:
    """Central-difference sensitivities S_ij = ∂ ln y_i / ∂ ln p_j at a point (targets ×
    knobs) and where they cannot be trusted: ``jumps`` lists the knobs whose forward and
    backward differences disagree by more than a factor 2 on some target (the identified
    modes change identity within ±``step``: the objective is not smooth there)."""

    S: np.ndarray
    names: tuple[str, ...]
    targets: tuple[str, ...]
    step: float
    jumps: dict[str, list[str]]

    def identifiability(self, rank_tolerance: float = 1e-2):
        """(singular values, rank, unidentified directions) of the smooth columns
        (:func:`trambogie.calibration.identifiability`)."""
        from trambogie.calibration import identifiability
        keep = [j for j, n in enumerate(self.names) if n not in self.jumps]
        return identifiability(self.S[:, keep], [self.names[j] for j in keep], rank_tolerance)


def sensitivities(scenario: str, values: Mapping[str, float], step: float = 5e-3,
                  workers: int = 2, knobs=KNOBS) -> Sensitivity:
    """:class:`Sensitivity` of the six targets to the knobs at ``values`` (2 n + 1
    evaluations, steps ±``step`` in ln p).  Replaces the optimiser's last forward-difference
    Jacobian in the identifiability report: that one used the optimiser's larger step
    (2 %), which can straddle a change of mode identity."""
    from trambogie.scenario import load_scenario
    base = load_scenario(scenario).model.flat()  # the knobs are flat keys
    names = tuple(k.name for k in knobs)
    points = [dict(values)]
    for n in names:
        for sign in (1.0, -1.0):
            points.append({**values, n: values[n] * math.exp(sign * step)})
    mapper, pool = process_map(workers)
    try:
        outs = list(mapper(PointEvaluator(scenario, base), points))
    finally:
        if pool is not None:
            pool.shutdown()
    tnames = tuple(TARGET_NAMES)
    y0 = np.log([outs[0][t] for t in tnames])
    S = np.zeros((len(tnames), len(names)))
    jumps: dict[str, list[str]] = {}
    for j, n in enumerate(names):
        yp = np.log([outs[1 + 2 * j][t] for t in tnames])
        ym = np.log([outs[2 + 2 * j][t] for t in tnames])
        S[:, j] = (yp - ym) / (2 * step)
        fwd, bwd = (yp - y0) / step, (y0 - ym) / step
        bad = [t for t, a, b in zip(tnames, fwd, bwd, strict=True)
               if abs(a - b) > 0.5 * max(abs(a), abs(b)) and max(abs(a), abs(b)) > 0.05]
        if bad:
            jumps[n] = bad
    return Sensitivity(S, names, tnames, step, jumps)


# ---- the calibrated model file ---------------------------------------------------------

# which knobs set which model key (for the comments of the written file)
KEY_KNOBS = {
    "axle_drop": ("axle_drop",), "leg_inset": ("leg_inset",),
    "leg_bending_stiffness": ("leg_EI",), "leg_mass_per_length": ("leg_mass_per_length",),
    "crossbeam_bending_stiffness": ("crossbeam_EI",),
    "crossbeam_mass_per_length": ("crossbeam_mass_per_length",),
    "hub_mass": ("hub_mass",), "hub_inertia": ("hub_inertia",), "rim_mass": ("rim_mass",),
    "rim_inertia": ("rim_inertia",),
    "resilient_stiffness": ("layer_radial", "layer_axial", "layer_tilt"),
    "resilient_damping": ("layer_damping_time",),
    "primary_stiffness": ("primary_lateral",), "primary_damping": ("primary_damping_time",),
}
DERIVED_NOTES = {
    "hub_inertia": "[radial, spin]: spin keeps the generic ratio spin/radial",
    "rim_inertia": "[radial, spin]: spin keeps the generic ratio spin/radial",
    "resilient_stiffness": "[radial x, radial z, axial, camber, tilt, torsion]: torsion generic",
    "resilient_damping": "D = layer_damping_time x resilient_stiffness (one loss factor)",
    "primary_stiffness": "only the lateral (2nd) value calibrated, the others generic",
    "primary_damping": "lateral (2nd) = primary_damping_time x primary_lateral; others generic",
    "carbody_mass": "not free: set so that the static wheel load stays the generic bogie's "
                    "(the unsprung masses changed; the contact's operating point is fixed)",
}


def _knob_comment(knob: Knob, value: float) -> list[str]:
    return [f"# {knob.name} = {value:.6g} {knob.unit}  (prior {knob.prior:.4g}, bounds "
            f"[{knob.lower:.4g}, {knob.upper:.4g}]): {knob.reason}"]


def render_model(result, base, ev: Evaluation | None = None, knobs=KNOBS,
                 base_file: str = "tram_bogie_generic.toml", command: str = "",
                 sens: Sensitivity | None = None) -> str:
    """The calibrated bogie as a model file in the vehicle format: every key of ``base``
    (the flat BogieParams, :func:`trambogie.vehicle.flat.vehicle_data`), the calibrated ones
    with their knobs' values, bounds and reasons as their sources, a header with
    what was fitted, the achieved targets and the identifiability (``result``: the
    :class:`~trambogie.calibration.CalibrationResult`)."""
    import textwrap
    from dataclasses import fields, replace

    from trambogie.vehicle.flat import vehicle_data
    from trambogie.vehicle.toml import dump
    values = model_values(result.parameters, base)
    params = replace(base, **{k: tuple(v) if isinstance(v, list) else v
                              for k, v in values.items()})
    by_name = {k.name: k for k in knobs}
    goal = table1_targets()
    head = [
        "# The detailed tram bogie calibrated to the two lateral modes behind Table 1 of",
        "# Zehetbauer, Edelmann & Ploechl (VSD 2023) - issue 10 section 2.  Written by",
        f"# `{command or 'trambogie calibrate'}` (trambogie/bogie/calibrate.py).",
        "#",
        "# Fitted to: Table 1's two structural modes at the inner leading rim's contact as the",
        "# reduction sees them (trambogie.reduction.minimal_structure_modes of",
        "# minimal_baseline.toml): frequency, receptance modal mass, damping ratio of each.",
        "# Model side: settled 0.5 s into the R = 25 m curve (fast preset), inner leading",
        "# contact's velocity dependence frozen, exact modal decomposition of the structure-only",
        "# linearisation, near-degenerate pairs combined (trambogie/bogie/calibrate.py,",
        "# exact_reduction); objective: squared log errors of the six + "
        f"{REGULARISATION} x squared log",
        f"# distance from the priors ({base_file}).  Growth rates, self-excitation and",
        "# amplitudes were NOT fitted: they are what this model predicts.",
        "#",
        "# target       Table 1      achieved   error",
    ]
    for k, v in goal.items():
        a = result.achieved.get(k, math.nan)
        head.append(f"#   {k:<8} {v:12.5g} {a:12.5g} {a / v - 1:+8.2%}")
    svals, rank, unidentified = ((result.singular_values, result.rank, result.unidentified)
                                 if sens is None else sens.identifiability())
    how = ("the optimiser's last forward differences" if sens is None else
           f"central differences, step {sens.step:g} in ln p")
    head += ["#", f"# Sensitivities d ln(target) / d ln(parameter) ({how}): rank {rank} of "
             f"{len(svals) if sens is None else len(sens.names) - len(sens.jumps)} smooth "
             "parameters (singular values " + ", ".join(f"{s:.3g}" for s in svals) + ")."]
    if sens is not None and sens.jumps:
        head.append("# Not smooth here (a mode changes identity within the step; left out of "
                    "the rank): " + "; ".join(f"{k} ({', '.join(v)})"
                                              for k, v in sens.jumps.items()))
    for d in unidentified:
        top = ", ".join(f"{n} {c:+.2f}" for n, c in list(d.items())[:4])
        head.append(f"#   not fixed by the targets (held by the prior): {top}")
    if result.at_bound:
        head.append("# at a bound: " + ", ".join(f"{k} ({v})" for k, v in result.at_bound.items()))
    if ev is not None:
        head.append("# reduced 2-DOF chain (exact decomposition): " + ", ".join(
            f"{k} {v:.4g}" for k, v in ev.chain.items()))
    head.append("# Fixed (generic): geometry, car body inertia, frame, secondary, primary "
                "offset, wheel profile; contact and friction are the scenario's.")
    sources = {}
    for key in (f.name for f in fields(params)):
        notes = [" ".join(_knob_comment(by_name[n], result.parameters[n]))[2:]
                 for n in KEY_KNOBS.get(key, ()) if n in by_name]
        notes += [f"({DERIVED_NOTES[key]})"] if key in DERIVED_NOTES else []
        sources[key] = " ".join(notes) if notes else f"the base model's value ({base_file})"
    wrapped = []
    for line in head:
        if len(line) > 100:
            wrapped += textwrap.wrap(line, 100, subsequent_indent="#     ")
        else:
            wrapped.append(line)
    text = "\n".join(line[2:] if line.startswith("# ") else line.lstrip("#") for line in wrapped)
    return dump(vehicle_data(params, sources, name="tram_bogie_calibrated",
                             description="the detailed tram bogie calibrated to Table 1's two "
                             "lateral modes"), text)


# ---- the paper's c_A variants (issue 10 §3) ---------------------------------------------

CA_TOLERANCE = 0.01     # relative error of the reached c_A ratio
CA_MAX_SCALE = 100.0    # section scale beyond which c_A is taken as unreachable
CA_ITERATIONS = 8


@dataclass(frozen=True)
class CAScaleSolution:
    """The section scale s (``axle_stiffness_scale``: every EI of the axlebridge, masses
    unchanged) at which the reduced c_A is ``target`` × the baseline's.

    baseline, reached : the reduced 2-DOF chains at s = 1 and at the solution; ratio : the
    reached c_A / baseline c_A; history : the (s, ratio) pairs evaluated.
    """

    target: float
    scale: float
    ratio: float
    baseline: dict[str, float]
    reached: dict[str, float]
    history: tuple[tuple[float, float], ...]

    def as_dict(self) -> dict:
        return {"cA_scale": self.target, "axle_stiffness_scale": self.scale,
                "cA_ratio_reached": self.ratio,
                "baseline_chain": {k: float(v) for k, v in self.baseline.items()},
                "reached_chain": {k: float(v) for k, v in self.reached.items()},
                "history": [list(h) for h in self.history]}


def solve_cA_scale(scenario, target: float, settle: float = bogie_reduce.SETTLE_S
                   ) -> CAScaleSolution:
    """Solve ln c_A(s) = ln(target c_A(1)) for the section scale s by the secant method in
    ln s (c_A from :func:`exact_reduction` of the scenario settled in the curve; start
    s = target, exact when the sections are the only compliance behind c_A).

    ``scenario``: a loaded :class:`~trambogie.scenario.Scenario` (its ``cA_scale`` and
    ``axle_stiffness_scale`` are replaced).  Raises :class:`ReductionError` if c_A does not
    reach the target with s within [1/``CA_MAX_SCALE``, ``CA_MAX_SCALE``]: the sections are
    then not the dominant compliance behind c_A.
    """
    from dataclasses import replace

    from trambogie.reduction import ReductionError
    from trambogie.scenario.runner import settled_in_curve
    if not (math.isfinite(target) and target > 0):
        raise ReductionError(f"cA_scale = {target!r}: must be a positive number")

    def chain(s: float) -> dict[str, float]:
        model = replace(scenario.model, cA_scale=1.0, axle_stiffness_scale=s)
        with _one_thread():
            m = settled_in_curve(replace(scenario, model=model), settle)
        return exact_reduction(m).chain

    base = chain(1.0)
    if target == 1.0:
        return CAScaleSolution(1.0, 1.0, 1.0, base, base, ((1.0, 1.0),))
    history = [(0.0, 0.0)]  # (ln s, ln ratio)
    x, reached = math.log(target), None
    for _ in range(CA_ITERATIONS):
        if abs(x) > math.log(CA_MAX_SCALE):
            break
        reached = chain(math.exp(x))
        history.append((x, math.log(reached["cA"] / base["cA"])))
        err = history[-1][1] - math.log(target)
        if abs(err) < CA_TOLERANCE:
            return CAScaleSolution(target, math.exp(x), math.exp(history[-1][1]), base, reached,
                                   tuple((math.exp(a), math.exp(b)) for a, b in history))
        (x0, y0), (x1, y1) = history[-2], history[-1]
        slope = (y1 - y0) / (x1 - x0) if x1 != x0 else 1.0
        if slope <= 0.05 or slope > 3.0:  # c_A no longer follows the sections, or jumps
            break
        x = x1 - err / slope
    tried = ", ".join(f"s {math.exp(a):.3g} -> x{math.exp(b):.3g}" for a, b in history)
    (x0, y0), (x1, y1) = history[-2], history[-1]
    if x1 != x0 and (y1 - y0) / (x1 - x0) > 3.0 or (y1 - y0) * (x1 - x0) < 0:
        why = ("the reduction's mode 1 changes identity on the way (c_A jumps): this structure "
               "has no continuous mode 1 down to that c_A")
    else:
        why = "the sections are not the dominant compliance behind c_A"
    raise ReductionError(
        f"cA_scale = {target:g}: the axlebridge's section scale cannot bring the reduced c_A "
        f"to {target:g} x the baseline's ({tried}); {why}")


_SOLVED: dict[tuple, tuple] = {}


def resolve_cA_scale(scenario):
    """The scenario with ``cA_scale`` turned into the ``axle_stiffness_scale`` that realises
    it (:func:`solve_cA_scale`, cached per scenario file and overrides); reports the scale
    and the reached chain on stderr.  Scenarios with ``cA_scale`` = 1 are returned as is."""
    import sys
    from dataclasses import replace
    S = scenario.model.cA_scale
    if S == 1.0:
        return scenario
    key = (str(scenario.path), tuple(scenario.overrides))
    if key not in _SOLVED:
        print(f"cA_scale = {S:g}: solving for the axlebridge section scale (a few settled "
              "linearisations) ...", file=sys.stderr, flush=True)
        sol = solve_cA_scale(scenario, S)
        r = sol.reached
        print(f"cA_scale = {S:g}: axle_stiffness_scale = {sol.scale:.4g} gives c_A x"
              f"{sol.ratio:.3f} (mA {r['mA']:.4g} kg, mR {r['mR']:.4g} kg, cA {r['cA']:.4g} N/m, "
              f"cR {r['cR']:.4g} N/m)", file=sys.stderr, flush=True)
        _SOLVED[key] = (sol.scale, sol)
    return replace(scenario, model=replace(scenario.model, cA_scale=1.0,
                                           axle_stiffness_scale=_SOLVED[key][0]))
