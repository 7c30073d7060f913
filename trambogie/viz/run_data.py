"""Load a run's results directory and derive what the viewers show.

Reads the layout of ``docs/results-format.md`` (``timeseries.npz`` + ``summary.json``) of a
detailed run (``trambogie run``) or a minimal run (``trambogie minimal simulate``) and
reduces both to one :class:`Oscillation`: the lateral velocity of the inner (leading)
wheel, its lateral creepage, creep force and normal force.

Quantities and their sources
----------------------------
- ẏ_Rc: detailed ``yRc_dot`` (inner leading wheel's contact point, track frame); minimal
  ``vR`` (ẏ_R of eq. 2).  The minimal ẏ_R oscillates about 0.  The detailed ``yRc_dot`` is
  the lateral slip velocity η V of the tread contact, which carries the steady curving
  creepage (about 0.045 × 4 m/s = 0.18 m/s in the R = 25 m curve): it oscillates about that
  offset, :attr:`Oscillation.centre` (the median over the last third of the observed
  phase), and envelopes, amplitudes and predictions are drawn about the centre.
- Inner-wheel creepage / creep force / normal force: detailed tread slot 0 of
  ``contact.<inner leading wheel>`` (lateral components, index 1); minimal ``creepage`` (ν_y of
  eq. 3), ``Fy`` and the constant F_N.  Inner side: ``left`` for a left curve (the default,
  see :mod:`trambogie.track`).
- Predictions of the minimal model (:func:`prediction`): growth rate of eq. (19),
  limit-cycle velocity amplitude A_R ω of (21)/(23) and the frequency, from
  ``trambogie.minimal.figure_data.run_prediction`` (computed in the minimal package: viz
  draws, it runs no model).
- Growth envelope (:func:`growth_envelope`): Ŷ(t) = Ŷ(t_a) exp(σ (t − t_a)) with σ of (19),
  anchored at the first oscillation cycle after the start of the observed phase ``t0`` and
  its entry transient (``settle``) whose amplitude reaches 10 % of the predicted limit
  cycle (the small-amplitude regime where the linearisation behind (19) holds); if none
  does, fitted to the cycle amplitudes of the record's later half (:func:`_fitted_anchor`);
  capped at the limit-cycle amplitude.
- Exploited range of the characteristic (:func:`exploited_range`): the creepage interval
  visited in the last third of the observed phase (the limit cycle, once reached).
- Spectrum (:func:`spectrum`): Welch's averaged periodogram of ẏ_Rc over the second half of
  the observed phase, resampled to a uniform grid if the samples are not equidistant.
"""

from __future__ import annotations

import json
import math
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from scipy.signal import welch

from trambogie.bogie import names
from trambogie.errors import UserError
from trambogie.minimal.params import MinimalParams, load_minimal
from trambogie.params import as_dict, with_values

DETAILED, MINIMAL = "detailed", "minimal"
SLOTS = ("tread", "flange", "flange_back")
_REQUIRED = {  # and a detailed run's aoa.<axle> of each of its axles
    DETAILED: ("t", "step", "track_s", "body_names", "wheel_names", "yRc_dot"),
    MINIMAL: ("t", "yA", "yR", "vA", "vR", "creepage", "Fy"),
}
ANCHOR_FRACTION = 0.1  # of the limit-cycle amplitude, see the module docstring
EXPLOITED_FRACTION = 1.0 / 3.0  # last third of the observed phase
MIN_SPECTRUM_SAMPLES = 8
# at rest: ẏ_Rc varies about its trend by less than this (the scenario's
# analysis.amplitude_floor when the run has one, trambogie.scenario.metrics)
DEFAULT_AMPLITUDE_FLOOR = 1e-3  # m/s
# a spectral peak in the first bins says "trend", not "oscillation": the record must hold
# at least this many periods of the peak frequency
MIN_SPECTRUM_PERIODS = 3


@dataclass(frozen=True)
class Run:
    """A loaded results directory: arrays of ``timeseries.npz`` and ``summary.json``."""

    path: Path
    kind: str  # DETAILED or MINIMAL
    data: dict[str, np.ndarray]
    summary: dict[str, Any]
    model: dict[str, Any] = field(default_factory=dict)  # model.toml of a detailed run

    def __getitem__(self, key: str) -> np.ndarray:
        try:
            return self.data[key]
        except KeyError:
            raise UserError(f"{self.path / 'timeseries.npz'}: missing array {key!r}") from None

    @property
    def t(self) -> np.ndarray:
        return self.data["t"]

    @property
    def step(self) -> np.ndarray:
        """Integrator step number of each sample.

        Detailed runs save it (``step``).  A minimal run saves every
        ``output_step_s / step_s``-th fixed RK4 step (``summary.json``); without those
        keys (or for the adaptive "radau" method) the sample number is used.
        """
        if "step" in self.data:
            return np.asarray(self.data["step"], dtype=np.int64)
        h, h_out = self.summary.get("step_s"), self.summary.get("output_step_s")
        stride = 1
        if self.summary.get("method", "rk4") == "rk4" and h and h_out:
            stride = max(1, int(round(h_out / h)))
        return stride * np.arange(self.t.size, dtype=np.int64)

    @property
    def names(self) -> list[str]:
        return [str(b) for b in self.data.get("body_names", [])]

    @property
    def wheels(self) -> list[str]:
        return [str(w) for w in self.data.get("wheel_names", [])]

    @property
    def axles(self) -> list[str]:
        """Axle names in running order (:mod:`trambogie.bogie.names`)."""
        return [str(a) for a in self.data.get("axle_names", [])]

    @property
    def roles(self) -> dict[str, str]:
        """The parts that play the roles (leading axle, inner leading wheel, ...): the run's
        own ``roles``, else resolved from its axle names and curve direction."""
        for source in (self.data, self.summary):
            if source.get("roles") is not None and len(source["roles"]):
                return names.roles_of(source)
        return names.roles_of(self.data, inner_side(self))


@dataclass(frozen=True)
class Oscillation:
    """The inner (leading) wheel's lateral oscillation, common to both kinds of run.

    Arrays are (N,) over ``t`` [s]: ``v`` ẏ_Rc [m/s], ``nu`` lateral creepage [-], ``Fy``
    lateral creep force [N], ``FN`` normal force [N].  ``V0`` is the inner wheel's rolling
    speed [m/s], ``t0`` the start of the observed phase [s] (curve entry or t[0]),
    ``centre`` the value ẏ_Rc oscillates about [m/s] (module docstring), ``settle`` the
    entry transient after ``t0`` that the growth envelope's anchor skips [s] (the
    scenario's ``analysis.transient``; 0 for minimal runs).
    """

    t: np.ndarray
    v: np.ndarray
    nu: np.ndarray
    Fy: np.ndarray
    FN: np.ndarray
    V0: float
    t0: float
    wheel: str
    centre: float = 0.0
    settle: float = 0.0


def load_run(results_dir: str | Path) -> Run:
    """Load ``results_dir/timeseries.npz``, ``summary.json`` (and a detailed run's resolved
    ``model.toml``, if there); detect the kind of run.

    Raises
    ------
    UserError
        if a file is missing or unreadable, or an array of the layout is missing or has
        a length different from ``t``.
    """
    path = Path(results_dir)
    npz_path, summary_path = path / "timeseries.npz", path / "summary.json"
    for f in (npz_path, summary_path):
        if not f.is_file():
            raise UserError(f"{path}: not a results directory (missing {f.name})")
    try:
        with np.load(npz_path, allow_pickle=False) as npz:
            # results written before issue 12 load under today's part names
            data = names.upgrade_legacy({k: npz[k] for k in npz.files})
    except (OSError, ValueError) as exc:
        raise UserError(f"{npz_path}: cannot read: {exc}") from None
    try:
        summary = json.loads(summary_path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise UserError(f"{summary_path}: cannot read: {exc}") from None
    kind = DETAILED if "yRc_dot" in data else MINIMAL if "vR" in data else None
    if kind is None:
        raise UserError(f"{npz_path}: neither a detailed (yRc_dot) nor a minimal (vR) run")
    _check_arrays(npz_path, data, kind)
    model: dict[str, Any] = {}
    if (path / "model.toml").is_file():
        try:
            model = tomllib.loads((path / "model.toml").read_text())
        except (OSError, tomllib.TOMLDecodeError) as exc:
            raise UserError(f"{path / 'model.toml'}: cannot read: {exc}") from None
    return Run(path, kind, data, summary, model)


def _check_arrays(source: Path, data: dict[str, np.ndarray], kind: str) -> None:
    required = list(_REQUIRED[kind])
    if kind == DETAILED:
        required += [f"aoa.{a}" for a in data.get("axle_names", [])]
    for key in required:
        if key not in data:
            raise UserError(f"{source}: missing array {key!r} of a {kind} run")
    n = data["t"].shape[0]
    if n < 2:
        raise UserError(f"{source}: array 't' has {n} samples; need at least 2")
    if not np.all(np.diff(data["t"]) > 0):
        raise UserError(f"{source}: array 't' is not strictly increasing")
    per_sample = ("body.", "contact.", "aoa.", "axle.", "yRc_dot", "track_s", "step",
                  "yA", "yR", "vA", "vR", "creepage", "Fy")
    for key, arr in data.items():
        if key.startswith(per_sample) and arr.shape[:1] != (n,):
            raise UserError(f"{source}: array {key!r} has shape {arr.shape}; expected ({n}, ...)")


def find_key(tree: Any, key: str) -> Any:
    """First value stored under ``key`` anywhere in nested dicts (depth first), or None."""
    if isinstance(tree, dict):
        if key in tree:
            return tree[key]
        for value in tree.values():
            found = find_key(value, key)
            if found is not None:
                return found
    return None


def inner_side(run: Run) -> str:
    """'left' or 'right': the inner side of the curve (left curves by default)."""
    direction = find_key(run.summary, "curve_direction") or find_key(run.summary, "direction")
    return "right" if direction == "right" else "left"


def track_of(run: Run):
    """The run's :class:`trambogie.track.Track` rebuilt from ``summary.json``, or None.

    Uses the table (of ``summary['scenario']``) holding ``straight_length``, ``radius`` and
    ``curve_length`` (the runner's ``track_geometry``), else one with ``radius`` and
    ``curve_length``, with ``curve_direction``/``direction``, ``transition_length`` and
    ``gauge`` if there.
    ``straight_length`` is taken from that table when present; otherwise it follows from
    the scenario's timing convention (:mod:`trambogie.scenario.config`: the leading axle
    reaches the curve entry at ``curve_entry_time_s``) and the straight running along +x
    from the origin (:mod:`trambogie.track`): it is the x coordinate of the leading axle's
    centre at that time.
    """
    from trambogie.track import Track  # plain numerics; imported late to keep viz light

    tree = run.summary.get("scenario", run.summary)
    table = (_table_with(tree, ("straight_length", "radius", "curve_length"))
             or _table_with(tree, ("radius", "curve_length")))
    if table is None:
        return None
    straight = table.get("straight_length")
    if straight is None:
        straight = _leading_axle_x_at_entry(run)
    if straight is None:
        return None
    kwargs = {k: table[k] for k in ("transition_length", "gauge") if k in table}
    direction = table.get("curve_direction", table.get("direction", "left"))
    return Track(straight_length=float(straight), radius=float(table["radius"]),
                 curve_length=float(table["curve_length"]), direction=direction, **kwargs)


def _leading_axle_x_at_entry(run: Run) -> float | None:
    t_entry = run.summary.get("curve_entry_time_s")
    if t_entry is None:
        return None
    i = min(int(np.searchsorted(run.t, t_entry)), run.t.size - 1)
    leading = run.roles["leading_axle"]
    if f"axle.{leading}.centreline" in run.data:
        return float(np.mean(run.data[f"axle.{leading}.centreline"][i, :, 0]))
    hubs = [f"body.{names.wheel_name(leading, side)}.hub.position" for side in names.SIDES]
    if all(h in run.data for h in hubs):
        return float(np.mean([run.data[h][i, 0] for h in hubs]))
    return None


def _table_with(tree: Any, keys: tuple[str, ...]) -> dict | None:
    if isinstance(tree, dict):
        if all(k in tree for k in keys):
            return tree
        for value in tree.values():
            found = _table_with(value, keys)
            if found is not None:
                return found
    return None


def minimal_params_for(run: Run, model: str | None = None, overrides=()) -> MinimalParams:
    """The minimal-model parameters whose predictions go beside the run.

    A minimal run's own parameters (any table of ``summary.json`` that holds every field
    of :class:`MinimalParams`) are used as they are.  A detailed run is compared with the
    parameter file ``model`` (default: the Table 1 baseline, which the paper derived from
    the detailed model), with ``overrides`` (``--set`` strings) applied, with the run's
    own friction law parameters μ0, A, B, k_A, k_S (its characteristic is drawn with
    those; the contact stiffness C a² b of the Polach law stays the minimal model's fit)
    and with its axle variant (:func:`_with_axle_variant`).
    """
    if run.kind == MINIMAL and model is None and not overrides:
        fields = tuple(as_dict(load_minimal()).keys())
        table = _table_with(run.summary, fields)
        if table is not None:
            return with_values(load_minimal(), f"{run.path / 'summary.json'}",
                               **{k: table[k] for k in fields})
    params = load_minimal(model, overrides)
    if run.kind == DETAILED:
        params = _with_run_friction(run, params, overrides)
        params = _with_axle_variant(run, params, overrides)
    return params


def prediction_source(run: Run, model: str | None = None, overrides=()) -> str:
    """How the predictions beside ``run`` are labelled: which minimal-model parameters
    (:func:`minimal_params_for`) they come from, e.g. "minimal model, Table 1" or
    "minimal model, Table 1, A = 0.2, 1.5 cA (the run's)"."""
    if run.kind == MINIMAL and model is None and not overrides:
        return "minimal model (this run's parameters)"
    parts = [f"minimal model, {Path(model).name if model else 'Table 1'}"]
    parts += [str(o) for o in overrides]
    if run.kind == DETAILED:
        base = load_minimal(model)
        table = _table_with(run.summary.get("scenario", {}), ("mu0", "A", "B")) or {}
        given = _given(overrides)
        changed = [f"{k} = {table[k]:g}" for k in ("mu0", "A", "B", "kA", "kS")
                   if k in table and k not in given and isinstance(table[k], (int, float))
                   and not math.isclose(float(table[k]), float(getattr(base, k)))]
        scale = find_key(run.model, "axle_stiffness_scale")
        if isinstance(scale, (int, float)) and scale != 1.0 and "cA" not in given:
            changed.append(f"{scale:g} cA")
        if changed:
            parts.append(", ".join(changed) + " (the run's)")
    return ", ".join(parts)


def _given(overrides) -> set[str]:
    """Bare parameter names set by ``--set`` strings."""
    return {str(o).split("=", 1)[0].strip().rsplit(".", 1)[-1] for o in overrides}


def _with_axle_variant(run: Run, params: MinimalParams, overrides) -> MinimalParams:
    """c_A scaled by the detailed model's ``axle_stiffness_scale`` (``model.toml``).

    The paper's variants 0.8, 1.5 and 4 c_A are made in the detailed model by changing the
    beam's cross section; the minimal model's counterpart is the same factor on c_A.  An
    explicit ``--set cA=…`` wins.
    """
    scale = find_key(run.model, "axle_stiffness_scale")
    if not isinstance(scale, (int, float)) or scale == 1.0 or "cA" in _given(overrides):
        return params
    return with_values(params, f"{run.path / 'model.toml'} axle_stiffness_scale",
                       cA=params.cA * float(scale))


def _with_run_friction(run: Run, params: MinimalParams, overrides) -> MinimalParams:
    """Take μ0, A, B (and k_A, k_S) of the detailed run's contact settings (the table of
    ``summary['scenario']`` holding mu0, A and B), unless ``--set`` gave them.

    The bilinear law (16) is a fit of the saturated Polach curve, whose force is μ F_N
    times a function of the creepage: with another μ0 its peak k_1 F_N and its falling
    slope k_2 k_3 scale with μ0 too (k_1, k_2 multiplied by μ0,run/μ0), unless ``--set``
    gave k1 or k2.  (Otherwise a run at μ0 = 0.3 would be compared with a bilinear law
    peaking at 0.345 F_N, above its friction limit.)
    """
    table = _table_with(run.summary.get("scenario", {}), ("mu0", "A", "B"))
    if table is None:
        return params
    given = _given(overrides)
    values = {k: table[k] for k in ("mu0", "A", "B", "kA", "kS")
              if k in table and k not in given}
    ratio = float(values["mu0"]) / params.mu0 if "mu0" in values else 1.0
    for k in ("k1", "k2"):
        if k not in given and ratio != 1.0:
            values[k] = ratio * getattr(params, k)
    return with_values(params, f"{run.path / 'summary.json'} [contact]", **values)


def law_name(run: Run) -> str:
    """Creep force law of the run: the minimal run's ``law``; Polach for a detailed run."""
    name = run.summary.get("law") if run.kind == MINIMAL else None
    if name is None and run.kind == MINIMAL and "law" in run.data:
        name = str(run.data["law"])
    return str(name) if name else "polach"


def oscillation(run: Run, params: MinimalParams | None = None) -> Oscillation:
    """Reduce a run to the inner (leading) wheel's :class:`Oscillation`."""
    if run.kind == MINIMAL:
        p = params if params is not None else minimal_params_for(run)
        V0 = find_key(run.summary.get("steady_state", {}), "V0")
        if V0 is None:  # V_0 = Ω (r_C cos γ − y_R0), eq. (3), y_R0 from the samples
            V0 = p.Omega * (p.rC * math.cos(p.gamma) - float(np.median(run["yR"])))
        return Oscillation(run.t, run["vR"], run["creepage"], run["Fy"],
                           np.full(run.t.shape, p.FN), float(V0), float(run.t[0]), "inner")
    wheel = run.roles["inner_leading_wheel"]
    key = f"contact.{wheel}"
    t0 = run.summary.get("curve_entry_time_s")
    osc = Oscillation(
        run.t, run["yRc_dot"], run[f"{key}.creepage"][:, 0, 1],
        run[f"{key}.creep_force"][:, 0, 1], run[f"{key}.normal_force"][:, 0],
        _inner_rolling_speed(run), float(run.t[0] if t0 is None else t0), wheel,
    )
    settle = find_key(run.summary.get("scenario", {}), "transient")
    return replace(osc, centre=float(np.median(_tail(osc.v[observed_phase(osc)]))),
                   settle=float(settle) if isinstance(settle, (int, float)) else 0.0)


def _tail(x: np.ndarray) -> np.ndarray:
    """The last :data:`EXPLOITED_FRACTION` of ``x`` (the limit cycle, once reached)."""
    return x[int(len(x) * (1.0 - EXPLOITED_FRACTION)):]


def _inner_rolling_speed(run: Run) -> float:
    """Median d(track_s)/dt, scaled to the inner rail's radius when the track is known."""
    v_centre = float(np.median(np.gradient(run["track_s"], run.t)))
    track = track_of(run)
    if track is None:
        return v_centre
    return v_centre * track.radius_inner_rail / track.radius


def prediction(params: MinimalParams) -> dict[str, float] | None:
    """The minimal model's predictions (19), (21)–(23) (computed by
    :func:`trambogie.minimal.figure_data.run_prediction`: the drawing layer runs no model)."""
    from trambogie.minimal.figure_data import run_prediction
    return run_prediction(params)


def observed_phase(osc: Oscillation) -> np.ndarray:
    """Boolean mask of the samples at or after ``t0``."""
    mask = osc.t >= osc.t0
    return mask if mask.sum() >= 2 else np.ones_like(mask)


def cycle_amplitudes(t: np.ndarray, v: np.ndarray, period: float) -> tuple[np.ndarray, np.ndarray]:
    """Peak |v| in consecutive windows of one ``period`` [s]: (window centres, amplitudes)."""
    edges = np.arange(t[0], t[-1] + period, period)
    idx = np.searchsorted(t, edges)
    centres, amps = [], []
    for i0, i1 in zip(idx[:-1], idx[1:], strict=True):
        if i1 > i0:
            centres.append(0.5 * (t[i0] + t[i1 - 1]))
            amps.append(float(np.max(np.abs(v[i0:i1]))))
    return np.asarray(centres), np.asarray(amps)


def growth_envelope(osc: Oscillation, pred: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """Predicted envelope of eq. (19) over the observed phase: (t, amplitude) [s, m/s].

    The amplitude is about ``osc.centre`` (draw ``centre ± amplitude``).

    Anchored as in the module docstring and capped at the limit-cycle amplitude (23)
    (the exact (21) when the closed form is missing).
    """
    sigma = pred["growth_rate_per_s"]
    cap = pred.get("vR_amplitude_closed_form", pred.get("vR_amplitude_exact", math.inf))
    mask = observed_phase(osc)
    t, v = osc.t[mask], osc.v[mask] - osc.centre
    period = 1.0 / pred["frequency_hz"] if pred.get("frequency_hz") else (t[-1] - t[0]) / 20
    centres, amps = cycle_amplitudes(t, v, period)
    settled = centres >= t[0] + osc.settle
    if not settled.any():
        settled[:] = True
    reached = np.nonzero(settled & (amps >= ANCHOR_FRACTION * cap))[0] if sigma > 0 else []
    if len(reached):
        t_a, a_a = centres[reached[0]], amps[reached[0]]
    else:
        t_a, a_a = _fitted_anchor(centres[settled], amps[settled], sigma)
    env = a_a * np.exp(np.clip(sigma * (t - t_a), -700.0, 700.0))
    return t, np.minimum(env, cap)


def _fitted_anchor(centres: np.ndarray, amps: np.ndarray, sigma: float) -> tuple[float, float]:
    """(t_a, a_a): amplitude at the first cycle of the exponential of rate ``sigma`` fitted
    (least squares in log) to the cycle amplitudes of the later half of the record.

    Used when the oscillation never reaches the anchor level: the first cycles still hold
    what the initial perturbation or the entry put into the other, decaying modes, so the
    later half says better where the mode of (19) stands.
    """
    later = slice(len(amps) // 2, None)
    c, a = centres[later], amps[later]
    good = a > 0
    if not good.any():
        return float(centres[0]), float(amps[0])
    t_a = float(centres[0])
    return t_a, float(np.exp(np.mean(np.log(a[good]) - sigma * (c[good] - t_a))))


def exploited_range(osc: Oscillation) -> tuple[float, float]:
    """Creepage interval (min, max) [-] visited in the last third of the observed phase."""
    tail = _tail(osc.nu[observed_phase(osc)])
    return float(np.min(tail)), float(np.max(tail))


def observed_amplitude(osc: Oscillation) -> float:
    """Peak |ẏ_Rc − centre| [m/s] over the last third of the observed phase (limit cycle)."""
    return float(np.max(np.abs(_tail(osc.v[observed_phase(osc)]) - osc.centre)))


def uniform(t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Samples on an equidistant grid (linear interpolation if needed): (t, y, fs [Hz])."""
    dt = float(np.median(np.diff(t)))
    if np.allclose(np.diff(t), dt, rtol=1e-6, atol=0.0):
        return t, y, 1.0 / dt
    tu = np.arange(t[0], t[-1], dt)
    return tu, np.interp(tu, t, y), 1.0 / dt


def amplitude_floor(run: Run) -> float:
    """ẏ_Rc amplitude [m/s] below which the run counts as at rest (its analysis setting)."""
    floor = find_key(run.summary.get("scenario", {}), "amplitude_floor")
    return float(floor) if isinstance(floor, (int, float)) and floor > 0 else DEFAULT_AMPLITUDE_FLOOR


def at_rest(osc: Oscillation, floor: float, tail: bool = False) -> bool:
    """True when ẏ_Rc varies by less than ``floor`` [m/s] about its least-squares line over
    the observed phase (``tail``: over its last third, where :func:`exploited_range` is
    taken), i.e. there is no oscillation to analyse there."""
    mask = observed_phase(osc)
    t, v = osc.t[mask], osc.v[mask]
    if tail:
        t, v = _tail(t), _tail(v)
    if t.size < 3:
        return True
    resid = v - np.polyval(np.polyfit(t - t[0], v, 1), t - t[0])
    return 0.5 * float(np.ptp(resid)) < floor


def self_excited(run: Run, osc: Oscillation) -> bool:
    """The run's own verdict (``summary.json``: ``self_excited`` of a detailed run) or, for
    a minimal run, a growth rate > 0 of a run that is not at rest."""
    verdict = run.summary.get("self_excited")
    if isinstance(verdict, bool):
        return verdict
    rate = run.summary.get("growth_rate_per_s")
    return (not at_rest(osc, amplitude_floor(run)) and isinstance(rate, (int, float))
            and rate > 0)


def spectrum_problem(osc: Oscillation, f_peak: float, floor: float) -> str | None:
    """Why the spectrum has no dominant frequency to report (None if it has one).

    "no oscillation": ẏ_Rc at rest after t0; "too short": the peak holds fewer than
    ``MIN_SPECTRUM_PERIODS`` periods of the analysed record, i.e. it is the first
    frequency bins of a trend (a derailed run stopped 35 ms after the entry put its "peak"
    at 125 Hz, the first bin of an 8 ms record).
    """
    mask = observed_phase(osc)
    span = float(osc.t[mask][-1] - osc.t[mask][0]) if mask.any() else 0.0
    if at_rest(osc, floor):
        return (f"no oscillation: ẏ_Rc varies by less than {floor:g} m/s after t0 = "
                f"{osc.t0:g} s")
    if not math.isfinite(f_peak) or f_peak * 0.5 * span < MIN_SPECTRUM_PERIODS:
        return (f"record too short for a spectrum: {span:.3g} s after t0 = {osc.t0:g} s "
                f"(the second half must hold {MIN_SPECTRUM_PERIODS} periods)")
    return None


def spectrum(osc: Oscillation) -> tuple[np.ndarray, np.ndarray, float]:
    """Welch PSD of ẏ_Rc over the second half of the observed phase.

    Returns
    -------
    f : frequencies [Hz]; psd : power spectral density [(m/s)²/Hz]; f_peak : the dominant
    frequency [Hz], refined by a parabola through the log-PSD at the peak bin and its
    neighbours (a Hann window's peak is close to a Gaussian, whose log is a parabola).
    Records shorter than ``MIN_SPECTRUM_SAMPLES`` give f_peak = NaN (and a single zero
    bin); with fewer than twice that, the whole observed phase is used.
    """
    mask = observed_phase(osc)
    t, v = osc.t[mask], osc.v[mask]
    half = len(t) // 2 if len(t) >= 2 * MIN_SPECTRUM_SAMPLES else 0
    if len(t) - half < MIN_SPECTRUM_SAMPLES:
        return np.zeros(1), np.zeros(1), math.nan
    t, v, fs = uniform(t[half:], v[half:])
    # Segments of at most 1 s (1 Hz bins) with 50 % overlap; at least 4 segments if the
    # record is short so the estimate is averaged.
    nperseg = int(min(fs * 1.0, max(16, len(v) // 4)))
    f, psd = welch(v - np.mean(v), fs=fs, nperseg=min(nperseg, len(v)))
    k = int(np.argmax(psd[1:]) + 1) if len(psd) > 1 else 0
    f_peak = float(f[k])
    if 0 < k < len(psd) - 1 and np.all(psd[k - 1:k + 2] > 0):
        lm, l0, lp = np.log(psd[k - 1:k + 2])
        denom = lm - 2.0 * l0 + lp
        if denom < 0:
            f_peak += 0.5 * (lm - lp) / denom * float(f[1] - f[0])
    return f, psd, f_peak


def characteristic(osc: Oscillation, params: MinimalParams, law: str,
                   n: int = 600) -> tuple[np.ndarray, np.ndarray]:
    """The creep force law as a curve over the creepages of the run: (ν [-], F_y [N]).

    Evaluated with the run's mean normal force in the observed phase and rolling speed V0,
    from 1.25 times the smallest to 1.25 times the largest creepage of the run, always
    including ±0.25 max |ν| around 0 (so the adhesion peak shows).  The law is odd; its sign
    is flipped when the saved force opposes the saved creepage (a force-on-the-wheel
    convention), so curve and samples match.
    """
    from trambogie.minimal.figure_data import law_curve

    mask = observed_phase(osc)
    nu, F = law_curve(params, law, float(np.mean(osc.FN[mask])), osc.V0, osc.nu[mask], n)
    return nu, force_sign(osc) * np.asarray(F)


def force_sign(osc: Oscillation) -> float:
    """+1 if the saved creep force has the sign of the creepage (median), else −1.

    Only samples with |ν| of at least a tenth of the largest count: near ν = 0 a
    detailed run's lateral force is dominated by spin creepage and says nothing about the
    convention.
    """
    big = np.abs(osc.nu) >= 0.1 * float(np.max(np.abs(osc.nu)))
    prod = (osc.Fy * osc.nu)[big]
    prod = prod[prod != 0]
    return -1.0 if prod.size and np.median(prod) < 0 else 1.0
