"""Calibration of physical model parameters to published targets: bounded least squares in
log space, with a regularisation towards the prior values and an identifiability report.

The problem (issue 10, §2: the detailed bogie calibrated to the two modes behind Table 1 of
Zehetbauer, Edelmann & Plöchl, VSD 2023): free parameters p_j > 0, each with a prior value
p_j⁰ (the generic, documented value) and plausible bounds [l_j, u_j]; targets y_i* > 0 with a
model y_i(p).  With x_j = ln(p_j / p_j⁰) the residual vector is

    r = [ w_i ln(y_i(p) / y_i*) ]_i  ∪  [ λ x_j ]_j

so that every target error counts as a relative error and the penalty λ (small, e.g. 0.02)
only decides where the targets leave the parameters free.  It is minimised by SciPy's
trust-region-reflective least squares within the bounds.  The Jacobian is taken by forward
differences in x (step ``diff_step``) through ``map_fn``, so that the ~n + 1 model
evaluations of one Jacobian can run in parallel processes.

Identifiability is read from the sensitivity matrix S_ij = ∂ ln y_i / ∂ ln p_j at the
solution (the target rows of the Jacobian without the weights): its singular values, its
numerical rank (singular values above ``rank_tolerance`` times the largest) and the right
singular vectors of the small singular values, i.e. the parameter combinations the targets
do not fix (they are held by the penalty alone).  A model evaluation that fails raises
:class:`CalibrationError` naming the parameter values.

Nothing here knows about railways; the bogie's evaluation lives in ``trambogie.bogie``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares


class CalibrationError(ValueError):
    """A calibration input is invalid or a model evaluation failed (message says which)."""


@dataclass(frozen=True)
class FreeParameter:
    """One parameter the calibration may change.

    name : key understood by the model's evaluation function; prior : documented value
    (starting point and centre of the penalty); lower, upper : plausible bounds (same unit,
    0 < lower <= prior <= upper); unit, reason : for the report and the written model file.
    """

    name: str
    prior: float
    lower: float
    upper: float
    unit: str = "-"
    reason: str = ""

    def check(self) -> None:
        vals = (self.prior, self.lower, self.upper)
        if not all(isinstance(v, (int, float)) and math.isfinite(v) and v > 0 for v in vals):
            raise CalibrationError(f"free parameter {self.name!r}: prior and bounds must be "
                                   f"finite and > 0, got prior {self.prior!r}, bounds "
                                   f"[{self.lower!r}, {self.upper!r}]")
        if not self.lower <= self.prior <= self.upper or self.lower == self.upper:
            raise CalibrationError(f"free parameter {self.name!r}: need lower < upper and the "
                                   f"prior {self.prior} inside [{self.lower}, {self.upper}]")


@dataclass(frozen=True)
class Target:
    """A published value the model must reproduce (> 0; compared as a log ratio)."""

    name: str
    value: float
    unit: str = "-"
    source: str = ""
    weight: float = 1.0

    def check(self) -> None:
        if not (math.isfinite(self.value) and self.value > 0):
            raise CalibrationError(f"target {self.name!r} = {self.value!r} must be finite and > 0")
        if not (math.isfinite(self.weight) and self.weight > 0):
            raise CalibrationError(f"target {self.name!r}: weight {self.weight!r} must be > 0")


@dataclass
class CalibrationResult:
    """Outcome of :func:`calibrate` (all dictionaries keyed by parameter / target name).

    parameters : calibrated values; achieved : y_i(p) at the solution; relative_errors :
    y_i / y_i* - 1; sensitivities : S_ij = ∂ ln y_i / ∂ ln p_j (targets × parameters);
    singular_values (descending) and rank of S; unidentified : for every singular value
    below the rank tolerance, the parameter combination (unit vector in ln p, largest
    components first) that the targets leave to the penalty; at_bound : parameters on a
    bound; evaluations : model evaluations used; success, message : SciPy's verdict.
    """

    parameters: dict[str, float]
    achieved: dict[str, float]
    relative_errors: dict[str, float]
    sensitivities: np.ndarray
    singular_values: np.ndarray
    rank: int
    unidentified: list[dict[str, float]]
    at_bound: dict[str, str]
    evaluations: int
    success: bool
    message: str
    parameter_names: list[str] = field(default_factory=list)
    target_names: list[str] = field(default_factory=list)

    def as_dict(self) -> dict:
        return {
            "parameters": self.parameters, "achieved": self.achieved,
            "relative_errors": self.relative_errors,
            "sensitivities": {t: dict(zip(self.parameter_names, map(float, row), strict=True))
                              for t, row in zip(self.target_names, self.sensitivities,
                                                strict=True)},
            "singular_values": [float(s) for s in self.singular_values], "rank": self.rank,
            "unidentified": self.unidentified, "at_bound": self.at_bound,
            "evaluations": self.evaluations, "success": self.success, "message": self.message,
        }


Evaluate = Callable[[dict[str, float]], Mapping[str, float]]


def _check_inputs(parameters: Sequence[FreeParameter], targets: Sequence[Target],
                  regularisation: float) -> None:
    if not parameters:
        raise CalibrationError("no free parameters given")
    if not targets:
        raise CalibrationError("no targets given")
    for items, kind in ((parameters, "parameter"), (targets, "target")):
        names = [it.name for it in items]
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise CalibrationError(f"{kind} names repeated: {sorted(dup)}")
        for it in items:
            it.check()
    if not (math.isfinite(regularisation) and regularisation >= 0):
        raise CalibrationError(f"regularisation {regularisation!r} must be finite and >= 0")


class _Problem:
    """Residuals and forward-difference Jacobian of the log-space problem (module doc)."""

    def __init__(self, evaluate: Evaluate, parameters: Sequence[FreeParameter],
                 targets: Sequence[Target], regularisation: float, diff_step: float,
                 map_fn: Callable, on_evaluation: Callable | None) -> None:
        self.evaluate, self.parameters, self.targets = evaluate, list(parameters), list(targets)
        self.lam, self.diff_step, self.map_fn = regularisation, diff_step, map_fn
        self.on_evaluation = on_evaluation
        self.prior = np.array([p.prior for p in parameters], float)
        self.weights = np.array([t.weight for t in targets], float)
        self.log_targets = np.log([t.value for t in targets])
        self.evaluations = 0
        self._cache: dict[bytes, np.ndarray] = {}

    def values(self, x: np.ndarray) -> dict[str, float]:
        return {p.name: float(v) for p, v in zip(self.parameters, self.prior * np.exp(x),
                                                 strict=True)}

    def _log_outputs(self, x: np.ndarray, outputs: Mapping[str, float]) -> np.ndarray:
        vals = self.values(x)
        out = []
        for t in self.targets:
            if t.name not in outputs:
                raise CalibrationError(f"the model evaluation returned no {t.name!r} at {vals}")
            y = float(outputs[t.name])
            if not (math.isfinite(y) and y > 0):
                raise CalibrationError(f"the model gave {t.name} = {y!r} (must be finite and "
                                       f"> 0) at {vals}")
            out.append(math.log(y))
        return np.array(out)

    def log_outputs_many(self, xs: list[np.ndarray]) -> list[np.ndarray]:
        """ln y(p) for several points; cached, new points evaluated through ``map_fn``."""
        keys = [np.asarray(x, float).tobytes() for x in xs]
        todo = [(k, x) for k, x in zip(keys, xs, strict=True) if k not in self._cache]
        unique = dict(todo)
        if unique:
            results = list(self.map_fn(self.evaluate, [self.values(x) for x in unique.values()]))
            for (k, x), res in zip(unique.items(), results, strict=True):
                self._cache[k] = self._log_outputs(x, res)
                self.evaluations += 1
                if self.on_evaluation is not None:
                    self.on_evaluation(self.evaluations, self.values(x), dict(res))
        return [self._cache[k] for k in keys]

    def residuals(self, x: np.ndarray) -> np.ndarray:
        (ly,) = self.log_outputs_many([x])
        return np.concatenate([self.weights * (ly - self.log_targets), self.lam * x])

    def sensitivities(self, x: np.ndarray, upper: np.ndarray) -> np.ndarray:
        """S = ∂ ln y / ∂ ln p by forward differences (backwards where a bound is near)."""
        n = x.size
        steps = np.where(x + self.diff_step <= upper, self.diff_step, -self.diff_step)
        points = [x] + [x + steps[j] * np.eye(n)[j] for j in range(n)]
        ly = self.log_outputs_many(points)
        return np.column_stack([(ly[j + 1] - ly[0]) / steps[j] for j in range(n)])

    def jacobian_factory(self, upper: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
        n = self.prior.size

        def jac(x: np.ndarray) -> np.ndarray:
            S = self.sensitivities(x, upper)
            return np.vstack([self.weights[:, None] * S, self.lam * np.eye(n)])
        return jac


@dataclass(frozen=True)
class _SafeEvaluate:
    """``evaluate`` with its failures reported as :class:`CalibrationError` naming the
    values; a module-level class, so that a process pool's ``map_fn`` can pickle it."""

    evaluate: Evaluate

    def __call__(self, values: dict[str, float]) -> Mapping[str, float]:
        try:
            return self.evaluate(values)
        except CalibrationError:
            raise
        except Exception as exc:  # noqa: BLE001 - reported with the values that caused it
            raise CalibrationError(f"model evaluation failed at {values}: "
                                   f"{type(exc).__name__}: {exc}") from exc


def identifiability(S: np.ndarray, names: Sequence[str], rank_tolerance: float = 1e-2
                    ) -> tuple[np.ndarray, int, list[dict[str, float]]]:
    """Singular values, numerical rank and unidentified directions of a sensitivity matrix.

    Parameters
    ----------
    S : (targets, parameters) matrix ∂ ln y / ∂ ln p.
    names : parameter names (columns).
    rank_tolerance : singular values below this fraction of the largest count as zero.

    Returns
    -------
    (singular values, rank, directions): one direction per parameter-space dimension that the
    targets do not fix — the right singular vectors of the small singular values and, if there
    are more parameters than targets, of the null space — each as {name: component} with
    components above 0.1 in magnitude, largest first, sign fixed so the largest is positive.
    """
    _, s, vt = np.linalg.svd(np.asarray(S, float), full_matrices=True)
    rank = int(np.sum(s > rank_tolerance * s[0])) if s.size and s[0] > 0 else 0
    directions = []
    for row in vt[rank:]:
        row = row * np.sign(row[np.argmax(np.abs(row))])
        order = np.argsort(-np.abs(row))
        directions.append({names[k]: float(row[k]) for k in order if abs(row[k]) > 0.1})
    return s, rank, directions


def calibrate(evaluate: Evaluate, parameters: Sequence[FreeParameter],
              targets: Sequence[Target], regularisation: float = 0.02,
              diff_step: float = 1e-3, max_evaluations: int = 400,
              rank_tolerance: float = 1e-2, initial: Mapping[str, float] | None = None,
              map_fn: Callable = map, on_evaluation: Callable | None = None,
              tolerance: float = 1e-6) -> CalibrationResult:
    """Fit ``parameters`` so that ``evaluate`` reproduces ``targets`` (module docstring).

    Parameters
    ----------
    evaluate : {parameter name: value} -> {target name: model value}; may raise
        :class:`CalibrationError` (or any exception, which is reported with the values).
    parameters, targets : the free parameters (priors, bounds) and the targets.
    regularisation : λ, the weight of ln(p / prior) against the target log errors.
    diff_step : forward-difference step in ln p.
    max_evaluations : budget of model evaluations (each Jacobian costs n + 1, cached).
    rank_tolerance : relative singular-value threshold of the identifiability report.
    initial : optional starting values (default: the priors), clipped into the bounds.
    map_fn : ``map``-like callable used for batches of evaluations (e.g. a process pool's).
    on_evaluation : called as f(count, parameter values, outputs) after each evaluation.
    tolerance : SciPy's ftol/xtol/gtol.

    Returns
    -------
    CalibrationResult
    """
    _check_inputs(parameters, targets, regularisation)
    if not (diff_step > 0 and max_evaluations > len(parameters) + 1):
        raise CalibrationError(f"diff_step {diff_step!r} must be > 0 and max_evaluations "
                               f"{max_evaluations!r} above the {len(parameters) + 1} of one "
                               "Jacobian")
    names = [p.name for p in parameters]
    prior = np.array([p.prior for p in parameters], float)
    lower = np.log(np.array([p.lower for p in parameters]) / prior)
    upper = np.log(np.array([p.upper for p in parameters]) / prior)

    problem = _Problem(_SafeEvaluate(evaluate), parameters, targets, regularisation, diff_step,
                       map_fn, on_evaluation)
    x0 = np.zeros(len(parameters))
    if initial is not None:
        unknown = set(initial) - set(names)
        if unknown:
            raise CalibrationError(f"initial values for unknown parameters {sorted(unknown)}")
        x0 = np.array([math.log(initial.get(n, p) / p) for n, p in zip(names, prior,
                                                                        strict=True)])
    margin = 2 * diff_step
    x0 = np.clip(x0, lower + margin, upper - margin)
    jac = problem.jacobian_factory(upper)
    # each least_squares iteration asks for one residual and one Jacobian (n evaluations)
    max_nfev = max(1, max_evaluations // (len(parameters) + 1))
    sol = least_squares(problem.residuals, x0, jac=jac, bounds=(lower, upper), method="trf",
                        x_scale=1.0, ftol=tolerance, xtol=tolerance, gtol=tolerance,
                        max_nfev=max_nfev)
    S = problem.sensitivities(sol.x, upper)
    s, rank, directions = identifiability(S, names, rank_tolerance)
    (ly,) = problem.log_outputs_many([sol.x])
    achieved = {t.name: float(math.exp(v)) for t, v in zip(targets, ly, strict=True)}
    values = problem.values(sol.x)
    at_bound = {}
    for p in parameters:
        v = values[p.name]
        # within two difference steps (in ln p) of a bound: the bound, not the targets,
        # holds the value (a fixed 20 % margin flagged values in the middle of narrow bounds)
        if v <= p.lower * math.exp(2 * diff_step):
            at_bound[p.name] = "lower"
        elif v >= p.upper * math.exp(-2 * diff_step):
            at_bound[p.name] = "upper"
    return CalibrationResult(
        parameters=values, achieved=achieved,
        relative_errors={t.name: achieved[t.name] / t.value - 1.0 for t in targets},
        sensitivities=S, singular_values=s, rank=rank, unidentified=directions,
        at_bound=at_bound, evaluations=problem.evaluations, success=bool(sol.success),
        message=str(sol.message), parameter_names=names, target_names=[t.name for t in targets])


def parameters_table(result: CalibrationResult, parameters: Iterable[FreeParameter]) -> list[dict]:
    """Rows (name, prior, calibrated, ratio, bounds, unit, reason) for reports and files."""
    rows = []
    for p in parameters:
        v = result.parameters[p.name]
        rows.append({"name": p.name, "prior": p.prior, "calibrated": v, "ratio": v / p.prior,
                     "lower": p.lower, "upper": p.upper, "unit": p.unit, "reason": p.reason,
                     "at_bound": result.at_bound.get(p.name, "")})
    return rows


__all__ = ["CalibrationError", "CalibrationResult", "FreeParameter", "Target", "calibrate",
           "identifiability", "parameters_table"]
