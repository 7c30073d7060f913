"""The detailed model against the minimal model reduced from it, per scenario (issue 10 §4).

For each scenario of a comparison (a *variant*: the baseline curve entry and the paper's
variants c_A × 0.8, 1.5, 4 and Polach A = 0.2, 0.36, 0.46 of Zehetbauer, Edelmann & Plöchl,
VSD 2023, §4; any scenario file or shipped name, labelled by its ``name`` or ``LABEL=``):

1. **Reduction stage** (detailed model): the state ``settle`` seconds into the curve
   (:func:`trambogie.scenario.runner.settled_in_curve`), reduced to the minimal model's
   parameters (:func:`trambogie.bogie.reduce.reduce_model`, :func:`~trambogie.bogie.reduce.
   minimal_values`; written as a minimal-model parameter file).  About the same state, with
   every contact's creep forces: the modes 20-200 Hz seen from the inner leading contact
   (:class:`trambogie.bogie.crosscheck.Linearisation`) and the damping budget per element
   of mode 1 and mode 2 (:func:`trambogie.bogie.crosscheck.leading_inner_modes`) and of
   every other growing mode.
2. **Detailed stage**: the curve entry itself (:func:`trambogie.scenario.runner.run_scenario`;
   metrics of :mod:`trambogie.scenario.metrics`, ``docs/results-format.md``).
3. **Minimal stage**, on the reduced parameter file: the linear analysis (7) (eigenvalues,
   trace (8), Routh-Hurwitz class; :mod:`trambogie.minimal.linear`), the modal predictions
   (19) growth rate and (23) / (21)-(22) limit-cycle amplitude of the dominant mode
   (:func:`trambogie.minimal.modal.limit_cycle_prediction`), and a nonlinear simulation
   (:func:`trambogie.minimal.simulate.simulate`, bilinear law) started at the curve entry
   (t = 0 ≙ t_e of the detailed run) from the perturbed steady state; its ẏ_R is analysed
   with the library's own metrics and, over the detailed run's time in the curve, with the
   detailed run's (:func:`trambogie.scenario.metrics.oscillation_metrics`, same windows).

Verdicts (the row of a variant, :func:`compare_row`):

- ``minimal_unstable``: the dominant eigenvalue of (7) on the reduced parameters has
  Re λ > 0 (the linear analysis; (19) is its modal approximation, reported beside it);
- ``detailed_self_excited``: the detailed run's ``self_excited`` metric; None when the run
  did not complete (its ``status`` says why).

Where they disagree, :func:`disagreement_reason` measures why (module section below).
Everything is SI: frequencies Hz, growth rates 1/s, ẏ_Rc amplitudes m/s, dampings N s/m at
the inner leading rim's contact point.

Disagreement reasons
--------------------
The detailed mode that decides is the one the run shows: if the run is self-excited, the
growing mode of the linearisation nearest the run's frequency, else mode 1 (the least damped
in-phase mode the inner contact moves easily, ``leading_inner_modes``).  Its damping budget
(d_k per element, Σ d_k = d, σ = −d/(2m), :mod:`trambogie.bogie.crosscheck`) is compared
with the minimal model's mode 1 seen from the same point: mass m₁/k_F1, structural damping
d₁/k_F1 and creep damping κ = k₂k₃/V₀ of (17), so that (19) reads σ = −(d₁/k_F1 + κ)/(2m₁/k_F1).
The findings, each measured:

- **elements** (:func:`sign_flipping_elements`): the elements whose removal from the budget
  alone gives the total the sign of the minimal model's verdict; the one named is the
  largest of them other than the inner leading contact (the minimal model carries that one
  itself, as κ), else the inner contact; if no single element flips the sign, the smallest
  set of the largest ones that does;
- **creep or structure** (:func:`damping_swaps`): the detailed mode's growth rate with its
  inner leading contact's entry replaced by the minimal model's κ, and with the rest
  replaced by the minimal model's structural damping; a swap that flips the sign names the
  part that makes the difference;
- **modes**: the deciding mode is one member of the reduction's mode-1 group of
  near-degenerate modes (the leading and trailing axles' in-phase pair), which the 2-DOF
  reduction combines into one mode with the residue-weighted decay rate
  σ̄ = Σ(σ_i/m_i)/Σ(1/m_i) (:mod:`trambogie.reduction.identify`); or it lies outside both
  identified modes; or no mode of the linearisation grows although the run is self-excited,
  or mode 1 grows although the run decays (the run then differs from the linearisation's
  state or is nonlinear).
"""

from __future__ import annotations

import hashlib
import json
import math
import re
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from trambogie import __version__
from trambogie.bogie import names
from trambogie.errors import UserError
from trambogie.jsonable import to_jsonable
from trambogie.params import ParameterError, as_dict
from trambogie.scenario.config import Scenario, bogie_module, load_scenario, tables_of
from trambogie.scenario.metrics import AnalysisSettings, oscillation_metrics

FORMAT = 1                   # layout of the stage files; a change invalidates --resume
PARAMETER_FILE = "minimal_reduced.toml"
STAGE_FILE = "stage.json"
VARIANT_FILE = "variant.json"
SPECTRUM_BAND_HZ = (20.0, 200.0)   # modes listed (and checked for growth) about the settled state
DEFAULT_SETTLE_S = 0.5             # s, as `trambogie reduce` (settle check there)
DEFAULT_PERTURBATION_VR = 0.01     # m/s, Δẏ_R of the minimal simulation (its library default)
MINIMAL_GROWTH_SPAN = 12.0         # e-folds of a growing minimal mode simulated (reaches its cycle)
MAX_MINIMAL_S = 60.0               # s, longest minimal simulation
STRUCTURE_KEYS = ("mA", "mR", "cA", "cR", "dA", "dR")
FINISHED_RUN = ("completed", "diverged", "derailed", "non_finite")  # deterministic ends
# relative frequency within which two linearisations of one state give "the same" mode (they
# are deterministic: measured identical to the last bit)
SAME_MODE = 1e-6


@dataclass(frozen=True)
class CompareOptions:
    """Settings shared by the variants: ``settle`` [s] in the curve before the reduction,
    the fit ``band_hz`` [Hz], and the minimal simulation's ``perturbation_vR`` [m/s]."""

    settle: float = DEFAULT_SETTLE_S
    band_hz: tuple[float, float] = (30.0, 150.0)
    perturbation_vR: float = DEFAULT_PERTURBATION_VR

    def check(self) -> None:
        if not self.settle > 0:
            raise UserError(f"--settle {self.settle:g}: must be > 0 s")
        lo, hi = self.band_hz
        if not 0 < lo < hi:
            raise UserError(f"--band {lo:g} {hi:g}: need 0 < LO < HI [Hz]")
        if not (math.isfinite(self.perturbation_vR) and self.perturbation_vR != 0):
            raise UserError(f"--perturbation {self.perturbation_vR:g}: must be a non-zero "
                            "rim velocity [m/s]")

    def as_dict(self) -> dict[str, Any]:
        return {"settle_s": self.settle, "band_hz": list(self.band_hz),
                "perturbation_vR_m_per_s": self.perturbation_vR}


# ---- variants -------------------------------------------------------------------------

@dataclass(frozen=True)
class Variant:
    """One row of a comparison: ``label`` (the row's name), ``slug`` (its directory),
    ``source`` (the SCENARIO argument), ``overrides`` (--set) and the loaded ``scenario``."""

    label: str
    slug: str
    source: str
    overrides: tuple[str, ...]
    scenario: Scenario


def split_label(text: str) -> tuple[str | None, str]:
    """``"LABEL=SCENARIO"`` → (LABEL, SCENARIO); a plain scenario (or an existing file whose
    name holds '=') → (None, text)."""
    label, sep, rest = text.partition("=")
    if sep and label.strip() and rest and not Path(text).exists():
        return label.strip(), rest
    return None, text


def slug_of(label: str) -> str:
    """A directory name for a label (letters, digits, '.', '_', '-')."""
    slug = re.sub(r"[^A-Za-z0-9._-]+", "_", label).strip("._")
    return slug or "variant"


def load_variants(specs: Sequence[str], overrides: Sequence[str] = ()) -> list[Variant]:
    """Load every scenario of a comparison (one clear error for the first bad one).

    ``specs``: scenario files or shipped names, each optionally ``LABEL=SCENARIO``;
    ``overrides``: ``NAME=VALUE`` applied to every scenario (e.g. shortened runs).
    """
    if not specs:
        raise UserError("compare: give at least one SCENARIO (`trambogie list scenarios`)")
    variants: list[Variant] = []
    labels: dict[str, str] = {}
    slugs: set[str] = set()
    for text in specs:
        label, source = split_label(text)
        scenario = load_scenario(source, tuple(overrides))
        label = label or scenario.name
        if label in labels:
            raise UserError(f"compare: two variants are labelled {label!r} ({labels[label]} and "
                            f"{text}); label one with LABEL=SCENARIO")
        labels[label] = text
        slug, n = slug_of(label), 2
        while slug in slugs:
            slug, n = f"{slug_of(label)}_{n}", n + 1
        slugs.add(slug)
        variants.append(Variant(label, slug, source, tuple(overrides), scenario))
    return variants


def check_out_dir(out: Path) -> None:
    """Create ``out`` and check that files can be written there (before any run)."""
    if out.exists() and not out.is_dir():
        raise UserError(f"--out {out}: exists and is not a directory")
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".compare-write-check"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        raise UserError(f"--out {out}: cannot write there ({exc.strerror or exc})") from None


def fingerprint(stage: str, scenario: Scenario, options: Mapping[str, Any]) -> str:
    """Hash of what a stage's result depends on: the resolved scenario and model parameters
    (values, not where the files are: the model file's path is left out, its values are in),
    the stage's options, the package version and this module's file format."""
    tables = scenario.resolved()
    tables["model"] = {k: v for k, v in tables["model"].items() if k != "model"}
    payload = {"format": FORMAT, "version": __version__, "stage": stage, "scenario": tables,
               "model": tables_of(scenario.model), "options": dict(options)}
    text = json.dumps(to_jsonable(payload), sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def stage_options(stage: str, options: CompareOptions) -> dict[str, Any]:
    """The options a stage's result depends on (the detailed run on none of them)."""
    if stage == "reduction":
        return {"settle_s": options.settle, "band_hz": list(options.band_hz)}
    return {}


def write_json(path: Path, obj: Any) -> None:
    """Indented JSON (NaN → null), written to a temporary name and renamed."""
    from trambogie.scenario.results import write_json as atomic
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic(path, obj)


PATH_KEYS = ("parameter_file", "results_dir")  # file names in a stage's result


def read_stage(stage_dir: Path, expected: str) -> dict | None:
    """A finished stage's result if ``stage_dir`` holds one with fingerprint ``expected``
    (its file names made absolute again, see :func:`save_stage`)."""
    try:
        data = json.loads((stage_dir / STAGE_FILE).read_text())
    except (OSError, ValueError):
        return None
    if data.get("fingerprint") != expected or not data.get("finished"):
        return None
    result = dict(data.get("result") or {})
    for key in PATH_KEYS:
        if isinstance(result.get(key), str):
            result[key] = str((stage_dir / result[key]).resolve())
    return result


def save_stage(stage_dir: Path, fp: str, finished: bool, result: Mapping[str, Any]) -> None:
    """Write ``stage.json``; the stage's own files are named relative to ``stage_dir``, so
    that a comparison's directory can be moved and resumed elsewhere."""
    result = dict(result)
    for key in PATH_KEYS:
        path = result.get(key)
        if isinstance(path, str) and Path(path).is_absolute():
            try:
                result[key] = str(Path(path).resolve().relative_to(stage_dir.resolve()))
            except ValueError:
                pass  # outside the stage's directory: kept as it is
    write_json(stage_dir / STAGE_FILE, {"fingerprint": fp, "finished": finished, "result": result})


# ---- stage 1: reduction, spectrum and damping budgets (detailed model) ----------------

def _timer() -> tuple[float, float]:
    return time.process_time(), time.perf_counter()


def _elapsed(start: tuple[float, float]) -> dict[str, float]:
    cpu, wall = _timer()
    return {"cpu_s": cpu - start[0], "wall_s": wall - start[1]}


def _pair_modes(modes) -> list[dict[str, float]]:
    return [{"frequency_hz": m.frequency_hz, "mass_kg": m.mass, "damping_ratio": m.damping_ratio,
             "damping_Ns_per_m": m.damping, "growth_rate_per_s": -m.decay_rate} for m in modes]


def _reduction_header(scenario: Scenario, settle: float, red) -> list[str]:
    m1, m2 = (g.mode for g in red.identification.modes)
    return [
        "Minimal 2-DOF model reduced from the detailed bogie by `trambogie compare`",
        f"(trambogie.bogie.reduce; the same as `trambogie reduce`).  Scenario {scenario.name}"
        + (f" with --set {' '.join(scenario.overrides)}" if scenario.overrides else "") + ";",
        f"linearised {settle:g} s into the curve, inner leading contact's creep damping removed;",
        f"mode 1: {m1.frequency_hz:.3f} Hz, {m1.mass:.1f} kg, zeta {m1.damping_ratio:.4f}; "
        f"mode 2: {m2.frequency_hz:.3f} Hz, {m2.mass:.1f} kg, zeta {m2.damping_ratio:.4f}.",
        "SI units throughout.",
    ]


def _contact_mode_row(cm, lam: complex) -> dict[str, Any]:
    out = cm.as_dict()
    out["eigenvalue"] = [lam.real, lam.imag]
    out["growth_rate_per_s"] = lam.real  # exact also where 1/m = 0 makes -d/(2m) undefined
    return out


def _spectrum(model, labelled: Mapping[str, Any]) -> list[dict[str, Any]]:
    """Modes 20-200 Hz of the full linearisation seen from the inner leading contact; every
    growing one with its damping budget (mode 1's from ``labelled`` when it is that one)."""
    from trambogie.bogie.crosscheck import Linearisation, damping_elements
    lin = Linearisation(model)
    elements = damping_elements(model)
    out = []
    for lam, z in lin.modes(*SPECTRUM_BAND_HZ):
        cm = lin.contact_mode(lam, z)
        if lam.real > 0:
            known = [m for m in labelled.values()
                     if abs(m.frequency_hz - cm.frequency_hz) < SAME_MODE * cm.frequency_hz
                     and m.budget is not None]
            cm.budget = known[0].budget if known else lin.budget(lam, z, elements)
        out.append(_contact_mode_row(cm, lam))
    return out


def _group_window(group) -> tuple[float, float]:
    """Frequency window [Hz] of a near-degenerate group's members (± the grouping distance)."""
    from trambogie.reduction.identify import DEGENERATE_HZ
    f = [m.damped_frequency_hz for m in group.members]
    return min(f) - DEGENERATE_HZ, max(f) + DEGENERATE_HZ


def reduction_stage(scenario: Scenario, out_dir: Path, options: CompareOptions,
                    report: Callable[[str], None] = lambda text: None) -> dict[str, Any]:
    """Reduce the scenario's detailed model and measure its modes and damping budgets.

    Writes ``out_dir/minimal_reduced.toml`` and returns the stage result (module docstring,
    stage 1): ``parameter_file``, ``parameters`` (the reduced minimal set), ``modes``
    (identified, exact, reduced, each [mode 1, mode 2]), ``mode1_group`` (the members of the
    near-degenerate group behind mode 1, structure only, and its window [Hz]),
    ``operating_point``, ``contact_modes`` (mode 1 "axle" and mode 2 "rim" with their
    budgets), ``spectrum`` (every mode 20-200 Hz), ``timings_s``.
    """
    from trambogie.bogie import reduce as bogie_reduce
    from trambogie.bogie.crosscheck import leading_inner_modes
    from trambogie.minimal.params import load_minimal
    from trambogie.reduction.parameter_file import minimal_structure_modes, write_minimal
    from trambogie.scenario.runner import settled_in_curve

    timings: dict[str, dict[str, float]] = {}
    start = _timer()
    report(f"settling {options.settle:g} s in the curve")
    stop_run = bogie_module("model").StopRun
    try:
        model = settled_in_curve(scenario, options.settle)
    except stop_run as exc:
        raise UserError(f"reduction: the settling run in the curve stopped ({exc})") from None
    timings["settle"] = _elapsed(start)
    start = _timer()
    report("reducing (linearisation, receptance fit, 2-DOF chain)")
    red = bogie_reduce.reduce_model(model, tuple(options.band_hz))
    values, sources = bogie_reduce.minimal_values(red, scenario.contact, load_minimal())
    path = out_dir / PARAMETER_FILE
    params = write_minimal(path, values, sources, _reduction_header(scenario, options.settle, red))
    timings["reduce"] = _elapsed(start)
    start = _timer()
    report("modes 20-200 Hz and damping budgets")
    labelled = leading_inner_modes(model, with_budget=True)
    spectrum = _spectrum(model, labelled)
    timings["budget"] = _elapsed(start)
    group = red.exact[0]
    return {
        "parameter_file": str(path),
        "parameters": as_dict(params),
        "modes": {"identified": _pair_modes(g.mode for g in red.identification.modes),
                  "exact": _pair_modes(g.mode for g in red.exact),
                  "reduced": _pair_modes(minimal_structure_modes(params))},
        "mode1_group": {"structure": _pair_modes(group.members),
                        "window_hz": list(_group_window(group))},
        "fit_error_rms": red.identification.fit.error_rms,
        "identification": red.identification.as_dict(),
        "exact_match": bool(red.chain.exact),
        "hub_rim_ratio": list(red.hub_rim_ratio),
        "operating_point": red.point.as_dict(),
        "inner_side": model.track.inner_side,
        "outer_side": model.track.outer_side,
        "axle_names": list(model.axle_names),
        "roles": model.roles,
        "contact_modes": {k: cm.as_dict() for k, cm in labelled.items()},
        "spectrum": spectrum,
        "timings_s": timings,
    }


# ---- stage 2: the detailed curve entry ------------------------------------------------

DETAILED_KEYS = ("vibration_frequency_hz", "growth_rate_per_s", "limit_cycle_vRc_amplitude",
                 "self_excited", "first_window_vRc_amplitude", "last_window_vRc_amplitude",
                 "last_window_growth_rate_per_s", "growth_fit_window_s",
                 "growth_fit_rms_log_residual", "angle_of_attack_leading",
                 "flange_contact_outer_leading", "inner_leading_normal_force", "metric_notes",
                 "simulated_time_s", "curve_entry_time_s", "wall_time_s", "real_time_factor")


def detailed_stage(scenario: Scenario, out_dir: Path,
                   progress: Callable[[float], None] | None = None) -> dict[str, Any]:
    """Run the scenario's curve entry into ``out_dir`` (the results directory of
    ``trambogie run``) and return its status, message and summary metrics."""
    from trambogie.scenario.runner import run_scenario
    start = _timer()
    outcome = run_scenario(scenario, out_dir, progress=progress)
    summary = {k: outcome.summary.get(k) for k in DETAILED_KEYS}
    s = scenario.settings
    return {"status": outcome.status, "message": outcome.message, "results_dir": str(out_dir),
            "t_end_s": s.t_end, "transient_s": s.transient, "steady_window_s": s.steady_window,
            **summary, "timings_s": {"run": _elapsed(start)}}


# ---- stage 3: the minimal model on the reduced parameters -----------------------------

def minimal_duration(growth_rate: float, curve_time: float) -> float:
    """Simulated time [s] of the minimal model: the detailed run's time in the curve, and
    for a growing mode long enough (``MINIMAL_GROWTH_SPAN`` e-folds, at most
    ``MAX_MINIMAL_S``) to reach its limit cycle."""
    if growth_rate > 0:
        return max(curve_time, min(MAX_MINIMAL_S, MINIMAL_GROWTH_SPAN / growth_rate))
    return curve_time


def contact_referred(p) -> dict[str, Any]:
    """The minimal model's modes seen from the rim's contact point, eq. (17) divided by
    k_Fi: mass m_i/k_Fi [kg], structural damping d_i/k_Fi and creep damping κ [N s/m], so
    that (19) is σ_i = −(d_i/k_Fi + κ)/(2 m_i/k_Fi)."""
    from trambogie.minimal.modal import modal_model
    mm = modal_model(p)
    kappa = mm.system.kappa
    out = []
    for i in range(2):
        kF = float(mm.kF[i])
        mass, structure = float(mm.mass[i]) / kF, float(mm.damping[i]) / kF
        out.append({"mode_index": i + 1, "frequency_hz": float(mm.omega[i] / (2 * math.pi)),
                    "mass": mass, "structure_damping": structure, "creep_damping": kappa,
                    "damping": structure + kappa,
                    "growth_rate_per_s": -(structure + kappa) / (2.0 * mass)})
    return {"modes": out, "creep_damping": kappa}


def minimal_linear(p) -> dict[str, Any]:
    """Linear analysis (7)-(8) and the modal predictions (19), (21)-(23) of a parameter set."""
    from trambogie.minimal.linear import (CLASS_NAMES, classify, linearise, modes,
                                          system_coefficients, trace_condition)
    from trambogie.minimal.modal import limit_cycle_prediction
    ls = linearise(p)
    eig = modes(ls)
    dominant = eig[0]
    pred = limit_cycle_prediction(p)
    return {
        "unstable": bool(dominant.growth_rate_per_s > 0),
        "class": CLASS_NAMES[int(classify(system_coefficients(ls)))],
        "eigen_frequency_hz": float(dominant.frequency_hz),
        "eigen_growth_rate_per_s": float(dominant.growth_rate_per_s),
        "eigen_damping_ratio": float(dominant.damping_ratio),
        "eigenvalues": [m.eigenvalue for m in eig],
        "trace_M_inv_D": trace_condition(ls),
        "creep_damping": float(ls.kappa),
        "steady_state": {"V0": ls.steady.V0, "Vc": ls.steady.Vc, "nu_y0": ls.steady.nu_y0,
                         "Fy0": ls.steady.Fy0, "dFy0": ls.steady.dFy0},
        "prediction": pred,
        "contact_referred": contact_referred(p),
    }


def _analysis_for_minimal(settings) -> AnalysisSettings:
    """The detailed run's analysis windows with t = 0 at the curve entry."""
    a = AnalysisSettings.from_scenario(settings)
    return AnalysisSettings(0.0, a.transient, a.steady_window, a.self_excited_ratio,
                            a.amplitude_floor, a.f_min, a.f_max)


def minimal_stage(params_path: str | Path, scenario: Scenario, out_dir: Path,
                  options: CompareOptions) -> dict[str, Any]:
    """The minimal model on the reduced parameters (module docstring, stage 3); writes the
    simulation into ``out_dir`` (``timeseries.npz``, ``summary.json`` of
    ``trambogie minimal simulate``)."""
    from trambogie.minimal.params import load_minimal
    from trambogie.minimal.simulate import save, simulate
    start = _timer()
    p = load_minimal(params_path)
    linear = minimal_linear(p)
    s = scenario.settings
    curve_time = s.t_end - s.curve_entry_time
    duration = minimal_duration(linear["eigen_growth_rate_per_s"], curve_time)
    sim = simulate(p, duration=duration, perturbation=(0.0, 0.0, 0.0, options.perturbation_vR))
    save(sim, out_dir)
    in_curve = sim.t <= curve_time + 1e-9
    try:
        as_detailed = oscillation_metrics(sim.t[in_curve], sim.vR[in_curve],
                                          _analysis_for_minimal(s))
    except ParameterError as exc:
        as_detailed = {"self_excited": None, "note": str(exc)}
    keys = ("frequency_hz", "growth_rate_per_s", "growth_fit_window_s",
            "limit_cycle_vR_amplitude", "limit_cycle_reached", "limit_cycle_relative_drift",
            "creepage_range")
    own = {k: sim.metrics.get(k) for k in keys}
    return {**linear,
            "simulation": {"results_dir": str(out_dir), "duration_s": duration,
                           "status": sim.run["status"], "message": sim.run["message"],
                           "perturbation": sim.run["perturbation"], **own,
                           "as_detailed_run": as_detailed,
                           "compared": compared_simulation(own, as_detailed, linear["unstable"])},
            "timings_s": {"minimal": _elapsed(start)}}


def compared_simulation(own: Mapping[str, Any], as_detailed: Mapping[str, Any],
                        unstable: bool) -> dict[str, Any]:
    """The minimal simulation's numbers set beside the detailed run's: the frequency by the
    detailed run's metrics over the same time in the curve (None at rest, where the
    library's FFT of the decayed end of a record is noise); the growth rate by the library's
    own fit, which starts once the second mode has decayed (the detailed run's decay fit
    would mix in the minimal model's fast second mode); the amplitude of the limit cycle
    where the model is unstable and the long simulation reached it, else the detailed
    metrics' (the at-rest half range of a decayed record)."""
    reached = unstable and own.get("limit_cycle_reached")
    return {"frequency_hz": as_detailed.get("vibration_frequency_hz"),
            "growth_rate_per_s": own.get("growth_rate_per_s"),
            "amplitude": own.get("limit_cycle_vR_amplitude") if reached
            else as_detailed.get("limit_cycle_vRc_amplitude"),
            "self_excited": as_detailed.get("self_excited")}


# ---- the comparison row and the reasons of a disagreement ------------------------------

def inner_contact(reduction: Mapping[str, Any]) -> str:
    """Budget name of the inner leading wheel's contact in a reduction's results (its
    ``roles``, :func:`trambogie.bogie.names.resolve_roles`)."""
    wheel = names.roles_of(reduction, reduction.get("inner_side"))["inner_leading_wheel"]
    return f"contact_{wheel}"


def _elements(budget: Mapping[str, float]) -> dict[str, float]:
    return {k: float(v) for k, v in budget.items() if k != "total"}


def sign_flipping_elements(budget: Mapping[str, float], to_unstable: bool,
                           inner: str | None = None) -> dict[str, Any]:
    """Which elements' removal from a damping budget gives it the sign ``to_unstable`` asks.

    Parameters
    ----------
    budget : {element: d_k [N s/m], ..., "total": Σ d_k}.
    to_unstable : the sign wanted: total < 0 (grows) if True, > 0 (decays) if False.
    inner : the inner leading contact's name (named only if no other element flips).

    Returns
    -------
    dict with ``flips`` (bool: the total does not have that sign already), ``single``
    (every element whose removal alone flips it, largest |d_k| first, each with
    ``total_without``), ``named`` (the element(s) named, module docstring) and
    ``total_without_named`` [N s/m].
    """
    total = float(budget["total"])
    wrong = (total >= 0) if to_unstable else (total <= 0)
    out: dict[str, Any] = {"total": total, "flips": bool(wrong), "single": [], "named": [],
                           "total_without_named": total}
    if not wrong:
        return out
    elements = _elements(budget)

    def right(value: float) -> bool:
        return value < 0 if to_unstable else value > 0

    single = sorted(({"element": k, "damping": d, "total_without": total - d}
                     for k, d in elements.items() if right(total - d)),
                    key=lambda e: -abs(e["damping"]))
    out["single"] = single
    if single:
        others = [e for e in single if e["element"] != inner]
        named = (others or single)[:1]
        out["named"] = [e["element"] for e in named]
        out["total_without_named"] = named[0]["total_without"]
        return out
    # no single element: remove the largest that work towards the sign until it flips
    helpful = sorted(((k, d) for k, d in elements.items() if (d > 0) == to_unstable),
                     key=lambda kv: -abs(kv[1]))
    rest = total
    for k, d in helpful:
        out["named"].append(k)
        rest -= d
        if right(rest):
            break
    out["total_without_named"] = rest
    return out


def damping_swaps(mode: Mapping[str, Any], minimal_mode: Mapping[str, Any],
                  inner: str) -> dict[str, float]:
    """Growth rates [1/s] of a detailed mode with one of its parts taken from the minimal
    model's mode (module docstring): ``detailed``, ``with_minimal_creep`` (inner contact's
    entry → κ), ``with_minimal_structure`` (the rest → d₁/k_F1), ``with_minimal_mass``
    (m → m₁/k_F1) and ``minimal``, with the parts themselves [N s/m, kg]."""
    budget = mode["damping_budget"]
    d_inner = float(budget.get(inner, 0.0))
    d_rest = float(budget["total"]) - d_inner
    m = float(mode["mass"])

    def sigma(d: float) -> float:
        return -d / (2.0 * m)

    return {"detailed": sigma(d_inner + d_rest),
            "with_minimal_creep": sigma(minimal_mode["creep_damping"] + d_rest),
            "with_minimal_structure": sigma(d_inner + minimal_mode["structure_damping"]),
            "with_minimal_mass": -(d_inner + d_rest) / (2.0 * float(minimal_mode["mass"])),
            "minimal": float(minimal_mode["growth_rate_per_s"]),
            "detailed_inner_contact_damping": d_inner, "detailed_rest_damping": d_rest,
            "minimal_creep_damping": float(minimal_mode["creep_damping"]),
            "minimal_structure_damping": float(minimal_mode["structure_damping"]),
            "detailed_mass": m, "minimal_mass": float(minimal_mode["mass"])}


def _same(a: Mapping[str, Any], b: Mapping[str, Any] | None) -> bool:
    return b is not None and abs(a["frequency_hz"] - b["frequency_hz"]) <= SAME_MODE * a["frequency_hz"]


def deciding_mode(reduction: Mapping[str, Any], detailed: Mapping[str, Any]) -> dict | None:
    """The detailed mode the run shows (module docstring): the growing mode of the
    linearisation nearest the run's frequency if the run is self-excited, else mode 1."""
    mode1 = reduction["contact_modes"].get("axle")
    if not detailed.get("self_excited"):
        return mode1
    growing = [m for m in reduction["spectrum"] if m["growth_rate_per_s"] > 0]
    f_run = detailed.get("vibration_frequency_hz")
    if not growing:
        return None
    if f_run is None:
        return max(growing, key=lambda m: m["growth_rate_per_s"])
    return min(growing, key=lambda m: abs(m["frequency_hz"] - f_run))


def group_members(reduction: Mapping[str, Any]) -> list[dict[str, Any]]:
    """The modes of the full linearisation (creep included) in the window of the
    reduction's mode-1 group."""
    lo, hi = reduction["mode1_group"]["window_hz"]
    return [m for m in reduction["spectrum"] if lo <= m["frequency_hz"] <= hi]


def combined_growth_rate(members: Sequence[Mapping[str, Any]]) -> float | None:
    """σ̄ = Σ(σ_i/m_i)/Σ(1/m_i) [1/s] of a group (the reduction's combination rule)."""
    weighted = [(1.0 / m["mass"], m["growth_rate_per_s"]) for m in members
                if m.get("mass") and math.isfinite(m["mass"])]  # 1/m = 0 (null): no weight
    total = sum(w for w, _ in weighted)
    if not weighted or total <= 0:
        return None
    return sum(w * sigma for w, sigma in weighted) / total


NOTICEABLE = 0.01  # share of the largest |1/m| of a group below which a member is not listed


def _noticeable(members: Sequence[Mapping[str, Any]]) -> list[Mapping[str, Any]]:
    """The members the inner contact moves noticeably (|1/m| >= NOTICEABLE of the largest)."""
    inv = [abs(1.0 / m["mass"]) if m.get("mass") else 0.0 for m in members]
    top = max(inv, default=0.0)
    return [m for m, x in zip(members, inv, strict=True) if x >= NOTICEABLE * top]


def _fmt_mode(m: Mapping[str, Any]) -> str:
    return (f"{m['frequency_hz']:.2f} Hz, {m['growth_rate_per_s']:+.2f} 1/s, "
            f"{_num(m.get('mass'), '.0f')} kg at the contact")


def _mode_findings(reduction, detailed, minimal, mode) -> list[dict[str, Any]]:
    """Findings about which mode decides (module docstring, 'modes')."""
    out: list[dict[str, Any]] = []
    run_grows = bool(detailed.get("self_excited"))
    if mode is None:
        out.append({"kind": "no growing mode", "text": (
            f"the run is self-excited at {detailed.get('vibration_frequency_hz') or float('nan'):.2f} Hz "
            f"but no mode of the linearisation {reduction['operating_point']['time_s']:.2f} s into "
            "the curve grows: the run leaves that state or saturates nonlinearly")})
        return out
    members = group_members(reduction)
    in_group = any(_same(mode, m) for m in members)
    combined = combined_growth_rate(members) if in_group and len(members) > 1 else None
    if combined is not None and (combined > 0) != (mode["growth_rate_per_s"] > 0):
        shown = _noticeable(members)
        others = "; ".join(_fmt_mode(m) for m in shown if not _same(mode, m))
        out.append({"kind": "near-degenerate pair", "members": members,
                    "combined_growth_rate_per_s": combined, "text": (
                        f"the deciding mode ({_fmt_mode(mode)}) is one of {len(shown)} "
                        f"near-degenerate modes of the reduction's mode 1 ({others}); the 2-DOF "
                        "reduction combines them into one mode, residue-weighted growth "
                        f"{combined:+.2f} 1/s, minimal model "
                        f"{minimal['eigen_growth_rate_per_s']:+.2f} 1/s")})
    elif not in_group:
        out.append({"kind": "other mode", "mode": mode, "text": (
            f"the deciding mode ({_fmt_mode(mode)}, hub/rim ratio {mode['eta']:+.2f}) is not "
            "the reduction's mode 1 (window "
            + "-".join(f"{f:.2f}" for f in reduction["mode1_group"]["window_hz"]) + " Hz)")})
    grows = mode["growth_rate_per_s"] > 0
    if grows != run_grows:
        out.append({"kind": "linearisation against run", "text": (
            f"the linearised mode {'grows' if grows else 'decays'} "
            f"({mode['growth_rate_per_s']:+.2f} 1/s) but the run "
            f"{'is self-excited' if run_grows else 'decays'} (fitted "
            f"{_num(detailed.get('growth_rate_per_s'), '+.2f')} 1/s): the run's state differs "
            "from the linearisation's or the vibration is nonlinear")})
    return out


def _num(value: Any, spec: str) -> str:
    return "n/a" if value is None or (isinstance(value, float) and not math.isfinite(value)) \
        else format(value, spec)


def disagreement_reason(reduction: Mapping[str, Any], detailed: Mapping[str, Any],
                        minimal: Mapping[str, Any]) -> dict[str, Any]:
    """Why the minimal model's verdict and the detailed run's differ (module docstring).

    Returns a dict with ``text`` (one paragraph), ``element`` (the named element(s) of
    the deciding mode's budget), ``deciding_mode``, ``sign_flip``
    (:func:`sign_flipping_elements`), ``swaps`` (:func:`damping_swaps`) and ``findings``.
    """
    inner = inner_contact(reduction)
    to_unstable = bool(minimal["unstable"])
    mode = deciding_mode(reduction, detailed)
    findings = _mode_findings(reduction, detailed, minimal, mode)
    out: dict[str, Any] = {"deciding_mode": mode, "findings": findings, "element": [],
                           "sign_flip": None, "swaps": None}
    if mode is not None and mode.get("damping_budget"):
        flip = sign_flipping_elements(mode["damping_budget"], to_unstable, inner)
        swaps = damping_swaps(mode, minimal["contact_referred"]["modes"][0], inner)
        out.update(sign_flip=flip, swaps=swaps, element=flip["named"])
        if flip["flips"] and flip["named"]:
            what = " + ".join(f"{k} ({mode['damping_budget'][k]:+.0f} N s/m)" for k in flip["named"])
            findings.append({"kind": "elements", "text": (
                f"its damping budget totals {flip['total']:+.0f} N s/m; without {what} it is "
                f"{flip['total_without_named']:+.0f} N s/m, the minimal model's sign")})
        parts = []
        for key, part in (("with_minimal_creep", "the inner contact's creep damping"),
                          ("with_minimal_structure", "the structural damping")):
            if (swaps[key] > 0) == to_unstable and (swaps["detailed"] > 0) != to_unstable:
                parts.append(f"{part} (with the minimal model's: {swaps[key]:+.2f} 1/s)")
        if parts:
            findings.append({"kind": "creep or structure", "text": (
                "replacing " + " or ".join(parts) + " flips the detailed mode: inner contact "
                f"{swaps['detailed_inner_contact_damping']:+.0f} against the minimal model's "
                f"{swaps['minimal_creep_damping']:+.0f} N s/m, rest "
                f"{swaps['detailed_rest_damping']:+.0f} against "
                f"{swaps['minimal_structure_damping']:+.0f} N s/m")})
    verdicts = (f"minimal model {'unstable' if to_unstable else 'stable'} "
                f"({minimal['eigen_growth_rate_per_s']:+.2f} 1/s), detailed run "
                f"{'self-excited' if detailed.get('self_excited') else 'decays'}")
    out["text"] = verdicts + ": " + "; ".join(f["text"] for f in findings) + "."
    return out


REQUIRED = ("name", "minimal_unstable", "detailed_self_excited", "minimal_frequency_hz",
            "detailed_frequency_hz", "predicted_amplitude", "detailed_amplitude",
            "predicted_growth_rate", "detailed_growth_rate")


def pending_row(variant: Variant, status: str, message: str = "") -> dict[str, Any]:
    """The row of a variant that has no result (yet): the required keys are None."""
    return {**dict.fromkeys(REQUIRED), "name": variant.label, "scenario": variant.scenario.name,
            "source": variant.source, "description": variant.scenario.settings.description,
            "status": status, "message": message}


def verdict_words(minimal_unstable: bool | None, detailed_self_excited: bool | None,
                  detailed_status: str | None = "completed") -> tuple[str, str]:
    """The two verdicts in words: ("unstable" | "stable", "self-excited" | "decays" | the
    run's status when it did not complete)."""
    minimal = "n/a" if minimal_unstable is None else "unstable" if minimal_unstable else "stable"
    if detailed_self_excited is None:
        detailed = f"n/a ({detailed_status})" if detailed_status != "completed" else "n/a"
    else:
        detailed = "self-excited" if detailed_self_excited else "decays"
    return minimal, detailed


def detailed_verdict(detailed: Mapping[str, Any]) -> bool | None:
    """The run's ``self_excited`` metric, None when the run did not complete."""
    if detailed.get("status") != "completed":
        return None
    value = detailed.get("self_excited")
    return None if value is None else bool(value)


def reduction_warnings(reduction: Mapping[str, Any]) -> list[str]:
    """What makes a reduction a poor stand-in for the detailed mode 1: the least damped
    in-phase mode at the inner contact (``leading_inner_modes``) outside the window of the
    reduction's mode-1 group (the two modes of largest 1/m were others)."""
    mode1 = reduction["contact_modes"].get("axle")
    identified = reduction["modes"]["identified"]
    if mode1 is None:
        return ["the detailed linearisation has no in-phase mode at the inner contact (mode 1)"]
    lo, hi = reduction["mode1_group"]["window_hz"]
    if lo <= mode1["frequency_hz"] <= hi:
        return []
    return [f"the reduction's two modes ({identified[0]['frequency_hz']:.2f} and "
            f"{identified[1]['frequency_hz']:.2f} Hz, the largest 1/m at the contact) do not "
            f"include the detailed model's mode 1 ({mode1['frequency_hz']:.2f} Hz, "
            f"{mode1['mass']:.0f} kg, {mode1['growth_rate_per_s']:+.2f} 1/s): the minimal "
            "model on these parameters stands for other modes"]


def detailed_part(detailed: Mapping[str, Any]) -> dict[str, Any]:
    """The row's keys that come from the detailed run alone."""
    return {"detailed_self_excited": detailed_verdict(detailed),
            "detailed_frequency_hz": detailed.get("vibration_frequency_hz"),
            "detailed_amplitude": detailed.get("limit_cycle_vRc_amplitude"),
            "detailed_growth_rate": detailed.get("growth_rate_per_s"), "detailed": detailed}


def compare_row(variant: Variant, reduction: Mapping[str, Any], detailed: Mapping[str, Any],
                minimal: Mapping[str, Any]) -> dict[str, Any]:
    """The comparison row of one variant (module docstring): the required keys of
    ``--json`` plus the stages' details, the mode-1 damping budget and, where the verdicts
    disagree, ``disagreement`` (:func:`disagreement_reason`)."""
    pred = minimal["prediction"]
    verdict = detailed_verdict(detailed)
    mode1 = reduction["contact_modes"].get("axle")
    row = {
        **pending_row(variant, "complete"),
        **detailed_part(detailed),
        "minimal_unstable": minimal["unstable"],
        "minimal_frequency_hz": minimal["eigen_frequency_hz"],
        "predicted_amplitude": pred["vR_amplitude_closed_form"],
        "predicted_growth_rate": pred["growth_rate_per_s"],
        "agree": None if verdict is None else verdict == minimal["unstable"],
        "verdicts": dict(zip(("minimal", "detailed"), verdict_words(
            minimal["unstable"], verdict, detailed.get("status")), strict=True)),
        "overrides": list(variant.overrides),
        "warnings": reduction_warnings(reduction),
        "reduced_parameters": reduction["parameters"],
        "damping_budget_mode1": None if mode1 is None else mode1.get("damping_budget"),
        "mode1_gap": (None if not (mode1 and mode1.get("damping_budget")) else damping_swaps(
            mode1, minimal["contact_referred"]["modes"][0], inner_contact(reduction))),
        "detailed_linear": {"mode1": mode1, "mode2": reduction["contact_modes"].get("rim"),
                            "growing_modes": [m for m in reduction["spectrum"]
                                              if m["growth_rate_per_s"] > 0]},
        "minimal": minimal,
        "reduction": {k: v for k, v in reduction.items() if k not in ("parameters",)},
        "disagreement": None,
    }
    if detailed.get("status") != "completed":
        row["message"] = f"detailed run {detailed.get('status')}: {detailed.get('message')}"
    if verdict is not None and verdict != minimal["unstable"]:
        row["disagreement"] = disagreement_reason(reduction, detailed, minimal)
    return row


__all__ = ["CompareOptions", "Variant", "check_out_dir", "compare_row", "damping_swaps",
           "deciding_mode", "detailed_part", "detailed_stage", "detailed_verdict",
           "disagreement_reason", "fingerprint", "load_variants", "minimal_linear",
           "minimal_stage", "pending_row", "reduction_stage", "reduction_warnings",
           "sign_flipping_elements",
           "split_label", "verdict_words"]
