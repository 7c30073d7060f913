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

from trambogie.bogie import reduce as bogie_reduce
from trambogie.bogie.modes import Linearisation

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

    groups = {"carbody": coords(model._body_node(h.carbody)),
              "frame": coords(model._body_node(h.frame))}
    for a, beam in h.axles.items():
        nodes = sorted({int(n) for n in list(beam.line) + list(beam.nodes)})
        groups[f"axle_{a}"] = [c for n in nodes for c in coords(n)]
    for w, wheel in h.wheels.items():
        groups[f"hub_{w}"] = coords(wheel.hub_node)
        groups[f"rim_{w}"] = coords(wheel.rim_node)
    return groups


def curve_modes(model, band_hz: tuple[float, float] = STABILITY_BAND_HZ) -> list[CurveMode]:
    """Every oscillatory mode in ``band_hz`` of ``model`` linearised about its current state
    with all contact forces, by frequency, with its kinetic-energy split per body group
    (full mass matrix, q = basis z)."""
    lin = Linearisation(model)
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

    targets : {f1, m1, zeta1, f2, m2, zeta2} of the reduction (identified modes);
    chain : the reduced 2-DOF chain (mA, mR, cA, cR, dA, dR); hub_rim_ratio : η of the two
    modes; modes : :class:`CurveMode` list; mode1_members : frequencies [Hz] of the exact
    decomposition's members of mode 1 (a near-degenerate pair has two); wheel_load : static
    mean wheel load [N].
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

    def unstable(self, exclude_mode1: bool = True, margin: float = 0.0) -> list[CurveMode]:
        """Modes with growth rate above ``-margin`` [1/s], without mode 1's members."""
        skip = self.mode1_members if exclude_mode1 else []
        return [m for m in self.modes if m.growth_rate > -margin
                and not any(abs(m.frequency_hz - f) < 0.6 for f in skip)]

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


def evaluate_model(model, with_modes: bool = True) -> Evaluation:
    """Reduce a model settled in the curve and list its modes (the calibration's model)."""
    red = bogie_reduce.reduce_model(model)
    modes = [g.mode for g in red.identification.modes]
    targets = {}
    for i, m in enumerate(modes, start=1):
        targets[f"f{i}"] = m.frequency_hz
        targets[f"m{i}"] = m.mass
        targets[f"zeta{i}"] = m.damping_ratio
    members = [[p.frequency_hz for p in g.members] for g in red.exact]
    return Evaluation(targets=targets, chain=red.chain.chain.as_dict(),
                      hub_rim_ratio=tuple(red.hub_rim_ratio),  # type: ignore[arg-type]
                      modes=curve_modes(model) if with_modes else [],
                      mode1_members=members[0], mode2_members=members[1],
                      creep_damping=red.point.creep_damping,
                      wheel_load=model.params.static_wheel_load,
                      extra={"exact_modes_in_band": [
                          {"frequency_hz": g.mode.frequency_hz, "mass": g.mode.mass,
                           "damping_ratio": g.mode.damping_ratio, "members": len(g.members)}
                          for g in red.exact_groups]})


def evaluate(scenario: str, overrides: list[str] | tuple[str, ...] = (),
             settle: float = bogie_reduce.SETTLE_S, with_modes: bool = True) -> Evaluation:
    """Load ``scenario`` with ``overrides``, settle in the curve and evaluate."""
    from trambogie.scenario import load_scenario
    from trambogie.scenario.runner import settled_in_curve
    sc = load_scenario(scenario, list(overrides))
    # One BLAS thread: the reduction's rational fit (a few hundred small least-squares
    # solves) takes 8.5 s of CPU on OpenBLAS's two threads and 0.3 s on one (measured).
    with _one_thread():
        return evaluate_model(settled_in_curve(sc, settle), with_modes)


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
    """``--set`` strings of :func:`model_values`."""
    return [f"{k}={_toml(v)}" for k, v in model_values(values, base).items()]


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


def other_growth(ev: Evaluation) -> float:
    """Largest growth rate [1/s] with creep of the 20-200 Hz modes other than mode 1's."""
    others = ev.unstable(margin=math.inf)
    return max((m.growth_rate for m in others), default=-math.inf)


@dataclass(frozen=True)
class PointEvaluator:
    """The calibration's model as a picklable callable (for a process pool):
    knob values -> {target name: value, "stability": ...} (see :func:`calibrate_bogie`)."""

    scenario: str
    base: object
    stability_margin: float
    stability_scale: float

    def __call__(self, values: Mapping[str, float]) -> dict[str, float]:
        ev = evaluate(self.scenario, overrides(values, self.base))
        out = dict(ev.targets)
        excess = max(0.0, other_growth(ev) + self.stability_margin)
        out["stability"] = math.exp(min(excess / self.stability_scale, 500.0))
        return out


# ---- the calibration -------------------------------------------------------------------

REGULARISATION = 0.02   # weight of ln(p / prior) against the targets' log errors
STABILITY_MARGIN = 0.5  # 1/s: other modes must decay at least this fast with creep
STABILITY_SCALE = 0.25  # 1/s: growth excess per unit of the stability residual
TARGET_SOURCE = ("Table 1 of Zehetbauer, Edelmann & Ploechl (VSD 2023) reduced by "
                 "trambogie.reduction (minimal_structure_modes of minimal_baseline)")
UNITS = {"f": "Hz", "m": "kg", "zeta": "-"}


def targets(with_stability: bool = True):
    """The six :class:`~trambogie.calibration.Target` values (and the stability term)."""
    from trambogie.calibration import Target
    out = [Target(k, v, UNITS[k.rstrip("12")], TARGET_SOURCE)
           for k, v in table1_targets().items()]
    if with_stability:
        # exp(excess / scale) = 1 when every other mode decays faster than the margin: a
        # one-sided penalty, zero inside the feasible region (growth rates are never aimed
        # at: the self-excited mode 1 is excluded, the others only kept stable)
        out.append(Target("stability", 1.0, "-", "all 20-200 Hz modes but mode 1 decay"))
    return out


def process_map(workers: int):
    """A ``map`` over ``workers`` forked processes (None: the builtin map) and its pool."""
    if workers <= 1:
        return map, None
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("fork"))
    return pool.map, pool


def calibrate_bogie(scenario: str = BASE_SCENARIO, workers: int = 2, max_evaluations: int = 400,
                    regularisation: float = REGULARISATION, initial: Mapping[str, float] | None = None,
                    knobs=KNOBS, on_evaluation=None, with_stability: bool = True):
    """Fit :data:`KNOBS` so that the reduction reproduces Table 1's two modes.

    Returns the :class:`~trambogie.calibration.CalibrationResult`.
    """
    from trambogie.calibration import calibrate
    from trambogie.scenario import load_scenario
    base = load_scenario(scenario).model
    model = PointEvaluator(scenario, base, STABILITY_MARGIN, STABILITY_SCALE)
    mapper, pool = process_map(workers)
    try:
        return calibrate(model, [k.free() for k in knobs], targets(with_stability),
                         regularisation=regularisation, max_evaluations=max_evaluations,
                         initial=initial, map_fn=mapper, on_evaluation=on_evaluation,
                         diff_step=2e-2, tolerance=1e-4)
    finally:
        if pool is not None:
            pool.shutdown()


# ---- pre-fit to Table 1's receptance (a start inside the basin of the two modes) ---------

PREFIT_BAND_HZ = (25.0, 160.0)
PREFIT_POINTS = 55


def table1_receptance(omega: np.ndarray) -> np.ndarray:
    """Structure-only lateral receptance [m/N] of Table 1's minimal model at the rim."""
    from trambogie.minimal.linear import linearise
    from trambogie.minimal.params import load_minimal
    from trambogie.reduction import SecondOrderSystem
    ls = linearise(load_minimal())
    rim = np.array([0.0, 1.0])
    return SecondOrderSystem(ls.M, ls.D0, ls.C, rim, rim).receptance(omega)


def structure_receptance(model, omega: np.ndarray) -> np.ndarray:
    """The detailed model's structure-only receptance at the inner leading rim contact."""
    from trambogie.reduction import SecondOrderSystem
    lin, K, D = bogie_reduce.structure_linearisation(model)
    return SecondOrderSystem(lin.M, D, K, lin.row_rim, lin.row_rim).receptance(omega)


@dataclass(frozen=True)
class ReceptanceMisfit:
    """Knob values -> complex log ratio of the detailed to Table 1's receptance over
    ``PREFIT_BAND_HZ`` (real: log magnitude, imaginary: phase), as a real vector."""

    scenario: str
    base: object

    def __call__(self, values: Mapping[str, float]) -> np.ndarray:
        from trambogie.scenario import load_scenario
        from trambogie.scenario.runner import settled_in_curve
        omega = 2 * math.pi * np.geomspace(*PREFIT_BAND_HZ, PREFIT_POINTS)
        sc = load_scenario(self.scenario, overrides(values, self.base))
        with _one_thread():
            H = structure_receptance(settled_in_curve(sc, bogie_reduce.SETTLE_S), omega)
        r = np.log(H / table1_receptance(omega))
        return np.concatenate([r.real, np.angle(H / table1_receptance(omega))])
