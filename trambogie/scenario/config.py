"""Scenario files: what to run, on which model, on which track, for how long, what to save.

A scenario file (``trambogie/data/scenarios/*.toml``) holds two typed parameter sets, both validated by
:mod:`trambogie.params` (unknown, missing and mistyped keys and non-physical values raise
:class:`~trambogie.params.ParameterError` naming key and file):

- its ``[contact]`` table is the bogie model's ``ContactSettings`` (friction law and its
  parameters: ``method`` = "polach" | "fastsim", ``mu0``, ``A``, ``B``, ``kA``, ``kS``, ...;
  see :mod:`trambogie.bogie.params`);
- every other key is a :class:`ScenarioParams` field.

It names the model file of the detailed model (a vehicle, ``format =
"trambogie-vehicle/1"``: :mod:`trambogie.vehicle`, docs/model-format.md).  ``--set
NAME=VALUE`` overrides are routed to whichever of the three sets (scenario, contact, model)
has the key: for the scenario and contact bare ``NAME`` or qualified ``table.NAME``, for the
model a full dotted path (``bogie1.axle1.wheel.hub_mass``) or a suffix naming one key in
every instance it matches (``hub_mass``); a key in none of them, or a bare key of both the
scenario and the contact set, is an error; a bare name of the scenario or contact set is
theirs even where a model key ends with it (``radius``: the track's; ``wheel.radius``).

Timing of the curve entry
-------------------------
"Curve entry at 3 s" means: the **leading axle** reaches the start of the curve
(:attr:`trambogie.track.Track.curve_entry`, where the curvature departs from zero) at
``curve_entry_time``.  The traction body (at the car body's centre) starts at arc length
``initial_track_s = rear_extent + wheel_radius`` (:func:`initial_track_s`: the last axle's
wheels one wheel radius past the start of the track; rear_extent = wheelbase/2 for one
bogie under the car body's centre) and runs at constant ``speed``; the leading axle starts
``front_extent`` (wheelbase/2) ahead of it (:func:`leading_axle_start`).  The straight is
therefore ``straight_length = speed * curve_entry_time + leading_axle_start`` long.  It is
derived, not set, so that ``--set speed=...`` or a different wheelbase keeps the entry at
the stated time.

Paths, variants
---------------
A relative ``model`` path in a file is resolved against the directory of that scenario
file; given with ``--set model=PATH`` it is resolved against the working directory.  A bare
name that is no such file names a shipped model or scenario (``model = "tram_bogie_generic"``,
``extends = "curve_entry_r25_4ms"``; :mod:`trambogie.resources`), and so does the scenario
argument of :func:`load_scenario`.
``model_overrides = ["axle_stiffness_scale=0.8"]`` in ``[model]`` sets model parameters
(validated like ``--set``, which is applied after it).  ``extends = "base.toml"`` at the
top of a file takes every table of the base scenario and replaces only the keys the file
sets, so that a variant file lists its differences only.

Sign conventions of the track (left/right, inner/outer, curvature) are those of
:mod:`trambogie.track`.
"""

from __future__ import annotations

import dataclasses
import functools
import importlib
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from trambogie import resources
# the solver keys only (no Exudyn): trambogie/bogie/solver.py imports Exudyn where it runs
from trambogie.bogie.solver import SolverTable
from trambogie.params import (
    ParameterError,
    build,
    param,
    parse_override,
    read_toml,
    resolve_override_name,
)
from trambogie.scenario.step_accuracy import step_check
from trambogie.track import STANDARD_GAUGE, Track

CONTACT_TABLE = "contact"


@dataclass(frozen=True, kw_only=True)
class ScenarioParams(SolverTable):
    """Parameters of a scenario file; the TOML table of each key is given by ``section``.

    The ``[solver]`` table's solver keys (integrator, step, tolerances, Jacobian policy,
    static solution, accuracy preset) are those of
    :class:`trambogie.bogie.solver.SolverTable`, inherited so that they are declared once."""

    name: str = param("", "-", "scenario name (default: the file name without .toml)", default="")
    description: str = param("", "-", "one-line description", default="")
    # [model]
    model: str = param("model", "-", "model parameter file (relative to the scenario file) or "
                       "name of a shipped model")
    model_overrides: tuple[str, ...] = param(
        "model", "-", "NAME=VALUE settings of model parameters applied before --set",
        default=())
    # [running]
    speed: float = param("running", "m/s", "constant running speed of the traction body",
                         "positive")
    # [track]
    curve_entry_time: float = param(
        "track", "s", "time at which the leading axle reaches the curve entry", "positive")
    radius: float = param("track", "m", "radius of the curve's centre line", "positive")
    curve_length: float = param("track", "m", "length of the circular curve", "positive")
    curve_direction: Literal["left", "right"] = param(
        "track", "-", "direction of the curve", default="left")
    transition_length: float = param(
        "track", "m", "length of the clothoid before the curve (0: none)", "nonnegative",
        default=0.0)
    gauge: float = param("track", "m", "track gauge", "positive", default=STANDARD_GAUGE)
    cant: float = param(
        "track", "m", "cant (superelevation) of the circular curve: the outer rail's height over "
        "the inner one, over rail_centre_distance; runs out linearly along the clothoid",
        "nonnegative", default=0.0, bounds=(0.0, 0.2))
    cant_run_out: float = param(
        "track", "m", "length of the linear cant ramp ending at the curve start, for a curve "
        "without clothoid (with one the run-out is the clothoid)", "nonnegative", default=0.0)
    cant_pivot: Literal["inner", "centre"] = param(
        "track", "-", "the canted plane turns about the inner rail or the centre line",
        default="inner")
    rail_centre_distance: float = param(
        "track", "m", "distance of the rails' centres over which cant is measured (EN 13803: "
        "1.5 m for standard gauge)", "positive", default=1.5, bounds=(0.5, 2.5))
    gradient: float = param(
        "track", "-", "longitudinal gradient after the vertical curve (rising in the running "
        "direction > 0; 0.04 = 40 per mille)", default=0.0, bounds=(-0.1, 0.1))
    gradient_start: float = param(
        "track", "m", "arc length from the curve entry to the middle of the vertical curve into "
        "the gradient (negative: before the entry)", default=0.0)
    vertical_curve_radius: float = param(
        "track", "m", "radius of the parabolic vertical curve into the gradient", "positive",
        default=1000.0, bounds=(10.0, 1e6))
    # [irregularities]
    irregularity_file: str = param(
        "irregularities", "-", "track survey (CSV or Parquet: s, alignment, level, cross_level, "
        "gauge), relative to the scenario file; '' for none", default="")
    irregularity_unit: Literal["m", "mm"] = param(
        "irregularities", "-", "unit of the survey's four channels (s is in metres)",
        default="m")
    spectrum: str = param(
        "irregularities", "-", "generate the irregularities from this PSD instead: 'erri-low', "
        "'erri-high', 'fra-1' ... 'fra-6' (trambogie/irregularities.py); '' for none",
        default="")
    seed: int = param("irregularities", "-", "seed of the generated irregularities (same seed, "
                      "same track)", default=0)
    wavelength_min: float = param(
        "irregularities", "m", "shortest generated wavelength", "positive", default=3.0)
    wavelength_max: float = param(
        "irregularities", "m", "longest generated wavelength", "positive", default=150.0)
    irregularity_step: float = param(
        "irregularities", "m", "sample spacing of the generated irregularities (0: "
        "wavelength_min / 10)", "nonnegative", default=0.0)
    channels: tuple[str, ...] = param(
        "irregularities", "-", "channels applied: alignment, level, cross_level, gauge",
        default=("alignment", "level", "cross_level", "gauge"))
    irregularity_scale: float = param(
        "irregularities", "-", "factor on every channel", "nonnegative", default=1.0)
    fade_in: float = param(
        "irregularities", "m", "the irregularities rise over this length (raised cosine) after "
        "the leading axle's start, so the run starts on the design track", "nonnegative",
        default=5.0)
    # [profiles]
    wheel_profile: str = param(
        "profiles", "-", "wheel profile of both wheels: SIMPACK .prw or a y-z text file (mm, "
        "profile frame) relative to the scenario file, a shipped profile name or "
        "'builtin:tram-wheel'", default="builtin:tram-wheel")
    rail_profile: str = param(
        "profiles", "-", "rail profile of both rails (.prr, y-z text, shipped name or "
        "'builtin:grooved-rail')", default="builtin:grooved-rail")
    wheel_profile_left: str = param("profiles", "-", "left wheels' profile ('': wheel_profile)",
                                    default="")
    wheel_profile_right: str = param("profiles", "-", "right wheels' profile ('': wheel_profile)",
                                     default="")
    rail_profile_left: str = param("profiles", "-", "left rail's profile ('': rail_profile)",
                                   default="")
    rail_profile_right: str = param("profiles", "-", "right rail's profile ('': rail_profile)",
                                    default="")
    profile_smoothing: float = param(
        "profiles", "m^3", "smoothing-spline lambda of profiles read from files (0: "
        "interpolating)", "nonnegative", default=0.0)
    text_z_down: bool = param("profiles", "-", "y-z text profiles have z pointing down",
                              default=False)
    text_mirror_y: bool = param("profiles", "-", "y-z text profiles have y pointing to the "
                                "track centre", default=False)
    # [assessment]
    flange_climb_guard: bool = param(
        "assessment", "-", "stop the run as 'flange_climb' when Y/Q of a wheel stays above its "
        "Nadal limit over flange_climb_distance of travel", default=True)
    flange_climb_distance: float = param(
        "assessment", "m", "travel above the Nadal limit that counts as flange climbing "
        "(EN 14363: the 2 m of (Y/Q)_2m)", "positive", default=2.0)
    yq_filter: float = param(
        "assessment", "Hz", "low-pass cut-off of Y and Q before the flange-climb criterion "
        "(EN 14363 filters the forces at 20 Hz; causal 2nd-order Butterworth, trambogie/"
        "safety.py); 0: unfiltered", "nonnegative", default=20.0, bounds=(0.0, 1000.0))
    nadal_friction: float = param(
        "assessment", "-", "friction coefficient of Nadal's limit (0: mu0 of [contact], the "
        "conservative choice with falling friction)", "nonnegative", default=0.0,
        bounds=(0.0, 1.0))
    min_flange_angle: float = param(
        "assessment", "rad", "contact angle above which a contact counts as flange contact "
        "(Nadal applies)", "positive", default=0.5235987755982988, bounds=(0.1, 1.5))
    wear_law: Literal["usfd", "archard"] = param(
        "assessment", "-", "wear law of the rim wear (trambogie/wear.py): USFD T-gamma/A or "
        "Archard with Jendel's map", default="usfd")
    wheel_hardness: float = param(
        "assessment", "Pa", "wheel steel hardness for Archard's law", "positive",
        default=2.8e9, bounds=(1e8, 1e10))
    polygon_passes: int = param(
        "assessment", "-", "repeated passes of the curve for the rim's polygon (random wheel "
        "angle at the curve entry each)", default=100)
    polygon_seed: int = param("assessment", "-", "seed of the passes' random wheel angles",
                              default=0)
    polygon_bins: int = param("assessment", "-", "circumferential bins of the rim wear",
                              default=720)
    # [solver]: the solver keys of SolverTable (trambogie/bogie/solver.py), and
    t_end: float = param("solver", "s", "simulated duration", "positive")
    derailment_lift_threshold: float = param(
        "solver", "m", "wheel lift above the rail that stops the run as derailed", "positive",
        default=0.01)
    # [output]
    output_period: float = param("output", "s", "period of the saved samples", "positive")
    save_bodies: bool = param("output", "-", "save positions and rotations of all bodies",
                              default=True)
    save_axle_centreline: bool = param(
        "output", "-", "save the axle beams' centre-line points", default=True)
    compressed: bool = param("output", "-", "write timeseries.npz compressed", default=False)
    # [analysis]
    transient: float = param(
        "analysis", "s", "time after the curve entry left out of the oscillation analysis",
        "nonnegative", default=0.3)
    steady_window: float = param(
        "analysis", "s", "length of the windows compared for self-excitation; the last one "
        "gives the steady-state means and the limit cycle", "positive", default=1.0)
    self_excited_ratio: float = param(
        "analysis", "-", "self-excited if the last window's amplitude is at least this "
        "fraction of the first window's", "fraction", default=0.8)
    amplitude_floor: float = param(
        "analysis", "m/s", "ẏ_Rc amplitude below which the wheelset counts as at rest",
        "positive", default=1e-3)
    f_min: float = param("analysis", "Hz", "lower end of the vibration frequency band",
                         "positive", default=10.0)
    f_max: float = param("analysis", "Hz", "upper end of the vibration frequency band",
                         "positive", default=400.0)

    @property
    def spectral_radius_used(self) -> float:
        """ρ∞ of the integrator as run: 1 for the trapezoidal rule."""
        return 1.0 if self.integrator == "trapezoidal" else self.spectral_radius

    def warnings(self) -> list[str]:
        """What the run may get wrong although it is allowed (the step's period error and
        numerical damping at the mode of interest, :mod:`trambogie.scenario.step_accuracy`)."""
        return step_check(self.step_size, self.spectral_radius_used, self.f_min, self.f_max)[1]

    def validate(self, source: str) -> None:
        def fail(key: str, msg: str) -> None:
            raise ParameterError(f"{source}: parameter {key!r} = {getattr(self, key)!r} {msg}")

        self.validate_solver(source)
        refusal, _ = step_check(self.step_size, self.spectral_radius_used, self.f_min,
                                self.f_max)
        if refusal:
            fail("step_size", refusal)

        if self.output_period < self.step_size * (1.0 - 1e-9):
            fail("output_period", f"s must be at least step_size = {self.step_size} s")
        ratio = self.output_period / self.step_size
        if abs(ratio - round(ratio)) > 1e-6 * ratio:
            fail("output_period", f"s must be a whole multiple of step_size = {self.step_size} s")
        if self.f_max <= self.f_min:
            fail("f_max", f"Hz must exceed f_min = {self.f_min} Hz")
        if self.f_max > 0.5 / self.output_period:
            fail("f_max", f"Hz is above the Nyquist frequency {0.5 / self.output_period:g} Hz "
                 "of output_period")
        need = self.curve_entry_time + self.transient + 2.0 * self.steady_window
        if self.t_end < need * (1.0 - 1e-12):  # 0.05 + 0 + 2 x 0.15 is 0.35000000000000003
            fail("t_end", f"s is too short: the analysis needs curve_entry_time + transient + "
                 f"2 steady_window = {need:g} s")

        in_curve = self.speed * (self.t_end - self.curve_entry_time)
        if in_curve > self.transition_length + self.curve_length:
            fail("curve_length", f"m is too short: the leading axle runs {in_curve:g} m past "
                 f"the curve entry by t_end (transition_length {self.transition_length:g} m)")
        if self.gauge >= 2.0 * self.radius:
            fail("gauge", f"m must be below twice the radius {self.radius} m")
        turn = (self.curve_length + 0.5 * self.transition_length) / self.radius
        if turn >= 2.0 * math.pi:
            fail("curve_length", f"m turns {turn:.2f} rad, a full circle or more")
        self._validate_track_extras(fail)
        self._validate_assessment(fail)

    def _validate_track_extras(self, fail) -> None:
        """Cant, irregularity and profile keys that check each other."""
        if self.cant > 0 and self.transition_length == 0 and self.cant_run_out == 0:
            fail("cant_run_out", "m: a cant on a curve without clothoid needs a run-out "
                 "length > 0 (the ramp ending at the curve start)")
        if self.transition_length > 0 and self.cant_run_out > 0:
            fail("cant_run_out", f"m: the curve has a clothoid ({self.transition_length:g} m), "
                 "along which the cant runs out; set cant_run_out = 0")
        if 2.0 * self.cant >= self.rail_centre_distance:
            fail("cant", f"m must be below half the rail_centre_distance "
                 f"{self.rail_centre_distance:g} m")
        if self.irregularity_file and self.spectrum:
            fail("spectrum", f"and irregularity_file = {self.irregularity_file!r} are both set; "
                 "give one source of irregularities")
        from trambogie.irregularities import CHANNELS, SPECTRA
        if self.spectrum and self.spectrum not in SPECTRA:
            fail("spectrum", f"is not a known spectrum ({', '.join(SPECTRA)})")
        if not self.wavelength_min < self.wavelength_max:
            fail("wavelength_max", f"m must exceed wavelength_min = {self.wavelength_min:g} m")
        if self.irregularity_step > 0.5 * self.wavelength_min:
            fail("irregularity_step", f"m must be at most wavelength_min / 2 = "
                 f"{0.5 * self.wavelength_min:g} m (Nyquist)")
        unknown = [c for c in self.channels if c not in CHANNELS]
        if unknown or not self.channels:
            fail("channels", f"must name some of {', '.join(CHANNELS)}")
        if self.seed < 0:
            fail("seed", "must be >= 0")

    def _validate_assessment(self, fail) -> None:
        if not 1 <= self.polygon_passes <= 100_000:
            fail("polygon_passes", "must be in 1 .. 100000")
        if self.polygon_seed < 0:
            fail("polygon_seed", "must be >= 0")
        if not (8 <= self.polygon_bins <= 100_000 and self.polygon_bins % 2 == 0):
            fail("polygon_bins", "must be an even number in 8 .. 100000")


@dataclass(frozen=True)
class Scenario:
    """A loaded scenario: its settings, the model parameters and where they came from.

    Attributes
    ----------
    name : scenario name (file stem unless the file sets ``name``).
    path : the scenario file.
    settings : the validated scenario parameters (overrides applied).
    contact : the validated ``ContactSettings`` of the ``[contact]`` table.
    model_path : resolved model parameter file.
    model : the validated vehicle (:class:`~trambogie.vehicle.description.Vehicle`,
        overrides applied).
    overrides : the ``--set`` strings applied, in order.
    """

    name: str
    path: Path
    settings: ScenarioParams
    contact: Any
    model_path: Path
    model: Any
    overrides: tuple[str, ...] = ()

    @property
    def initial_track_s(self) -> float:
        """Arc length [m] of the traction body (bogie centre) at t = 0."""
        return initial_track_s(self.model)

    @property
    def leading_axle_start(self) -> float:
        """Arc length [m] of the leading axle at t = 0."""
        return leading_axle_start(self.model)

    @property
    def straight_length(self) -> float:
        """Length [m] of the straight before the curve (see the module docstring)."""
        s = self.settings
        return s.speed * s.curve_entry_time + self.leading_axle_start

    def track(self) -> Track:
        """The scenario's :class:`~trambogie.track.Track`, with its cant, gradient and
        irregularities (made once)."""
        return self._track

    @functools.cached_property
    def _track(self) -> Track:
        s = self.settings
        base = Track(
            straight_length=self.straight_length,
            radius=s.radius,
            curve_length=s.curve_length,
            direction=s.curve_direction,
            transition_length=s.transition_length,
            gauge=s.gauge,
        )
        cant = gradient = None
        if s.cant > 0:
            from trambogie.track_cant import Cant
            cant = Cant.for_track(base, s.cant, s.cant_run_out or None, s.rail_centre_distance,
                                  s.cant_pivot)
            ramp_start = float(cant.profile.stations[0])
            if ramp_start < self.leading_axle_start:
                # the static equilibrium is found on level track (its Newton iteration fails
                # with wheels on a cant ramp)
                raise ParameterError(
                    f"{self.path}: parameter 'cant_run_out' = {s.cant_run_out!r} m: the cant "
                    f"ramp would begin at s = {ramp_start:.3f} m, before the leading axle's "
                    f"start {self.leading_axle_start:.3f} m (the vehicle is assembled on level "
                    "track); shorten it or enter the curve later (curve_entry_time)")
        if s.gradient != 0:
            gradient = self._gradient(base)
        irregular = self._irregularities(base)
        if cant is None and gradient is None and irregular is None:
            return base
        return dataclasses.replace(base, cant=cant, gradient=gradient, irregularities=irregular)

    def _gradient(self, track: Track):
        """The gradient profile: level, then a parabolic vertical curve into ``gradient``
        centred ``gradient_start`` after the curve entry."""
        from trambogie.track_cant import Gradient
        s = self.settings
        centre = track.curve_entry + s.gradient_start
        start = centre - 0.5 * s.vertical_curve_radius * abs(s.gradient)
        if start < self.leading_axle_start:
            raise ParameterError(
                f"{self.path}: parameter 'gradient_start' = {s.gradient_start!r} m: the vertical "
                f"curve would begin at s = {start:.3f} m, before the leading axle's start "
                f"{self.leading_axle_start:.3f} m (the vehicle is assembled on level track); "
                "move it later or reduce vertical_curve_radius")
        return Gradient.with_vertical_curves(0.0, [0.0, s.gradient], [centre],
                                             s.vertical_curve_radius)

    @property
    def wheel_travel(self) -> tuple[float, float]:
        """Arc lengths [m] from the trailing axle's start to the leading axle's position at
        t_end: the stretch every wheel sees."""
        s = self.settings
        return (self.initial_track_s - float(self.model.rear_extent),
                self.leading_axle_start + s.speed * s.t_end)

    def _irregularities(self, track: Track):
        """The irregularities of ``[irregularities]`` (file or generated), channels kept,
        scaled and faded in; None without a source."""
        from trambogie import irregularities as ir
        s = self.settings
        if not (s.irregularity_file or s.spectrum):
            return None
        lo, hi = self.wheel_travel
        if s.irregularity_file:
            path = resources.locate("scenarios", s.irregularity_file, self.path.resolve().parent)
            try:
                irr = ir.read_irregularities(path, s.irregularity_unit)
                irr.require_covers(lo, hi, "the run's wheels")
            except ParameterError as exc:
                raise ParameterError(f"{self.path}: parameter 'irregularity_file' = "
                                     f"{s.irregularity_file!r}: {exc}") from None
        else:
            irr = ir.generate(s.spectrum, max(hi + 5.0, s.wavelength_max), s.seed,
                              ds=s.irregularity_step or None,
                              band=(s.wavelength_min, s.wavelength_max))
        keep = np.array([[1.0 if c in s.channels else 0.0] for c in ir.CHANNELS])
        if not np.all(keep):
            irr = ir.Irregularities(irr.s0, irr.ds, irr.values * keep,
                                    f"{irr.source}, channels {', '.join(s.channels)}",
                                    irr.periodic)
        if s.irregularity_scale != 1.0:
            irr = irr.scaled(s.irregularity_scale)
        return irr.faded_in(self.leading_axle_start, s.fade_in) if s.fade_in > 0 else irr

    @property
    def builtin_profiles(self) -> bool:
        """Whether ``[profiles]`` names the built-in wheel and rail on both sides (the
        model's default contact tables)."""
        s = self.settings
        names = [getattr(s, f"{kind}_profile{side}") or getattr(s, f"{kind}_profile")
                 for kind in ("wheel", "rail") for side in ("_left", "_right")]
        return names == ["builtin:tram-wheel"] * 2 + ["builtin:grooved-rail"] * 2

    def profiles(self) -> dict[str, tuple[Any, Any]]:
        """{side: (wheel profile, rail profile)} of ``[profiles]``, read once."""
        return self._profiles

    @functools.cached_property
    def _profiles(self) -> dict[str, tuple[Any, Any]]:
        from trambogie.contact.profiles import load_profile
        s = self.settings
        base = self.path.resolve().parent
        cache: dict[tuple[str, str], Any] = {}

        def read(key: str, kind: str):
            name = getattr(s, key) or getattr(s, f"{kind}_profile")
            if (name, kind) not in cache:
                try:
                    cache[(name, kind)] = load_profile(name, kind, base, s.profile_smoothing,
                                                       s.text_z_down, s.text_mirror_y)
                except ParameterError as exc:
                    used = key if getattr(s, key) else f"{kind}_profile"
                    raise ParameterError(f"{self.path}: parameter {used!r} = {name!r}: "
                                         f"{exc}") from None
            return cache[(name, kind)]

        return {side: (read(f"wheel_profile_{side}", "wheel"), read(f"rail_profile_{side}", "rail"))
                for side in ("left", "right")}

    def resolved(self) -> dict[str, Any]:
        """Nested {table: {key: value}} of the scenario with defaults and overrides applied
        (``model`` as an absolute path, ``[contact]`` included)."""
        out = tables_of(self.settings)
        out["name"] = self.name
        out.setdefault("model", {})["model"] = str(self.model_path)
        out.update(tables_of(self.contact))
        return out

    def track_geometry(self) -> dict[str, Any]:
        """The derived track: the :class:`Track` arguments plus the curve-entry stations."""
        trk = self.track()
        return {
            "straight_length": trk.straight_length,
            "radius": trk.radius,
            "curve_length": trk.curve_length,
            "direction": trk.direction,
            "transition_length": trk.transition_length,
            "gauge": trk.gauge,
            "initial_track_s": self.initial_track_s,
            "leading_axle_start_s": self.leading_axle_start,
            "curve_entry_s": trk.curve_entry,
            "curve_entry_time_s": self.settings.curve_entry_time,
            "cant": self.settings.cant,
            "gradient": self.settings.gradient,
            "irregularities": None if trk.irregularities is None else trk.irregularities.source,
        }


def tables_of(obj: Any) -> dict[str, Any]:
    """Nested {table: {key: value}} of a parameter set (top-level keys stay at the top); a
    vehicle's nested tables (:func:`trambogie.vehicle.toml.vehicle_tables`)."""
    from trambogie.vehicle.description import Vehicle
    if isinstance(obj, Vehicle):
        from trambogie.vehicle.toml import vehicle_tables
        return vehicle_tables(obj)
    out: dict[str, Any] = {}
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        value = list(value) if isinstance(value, tuple) else value
        section = f.metadata.get("section", "")
        if section:
            out.setdefault(section, {})[f.name] = value
        else:
            out[f.name] = value
    return out


def bogie_module(name: str):
    """``trambogie.bogie.<name>``, imported when a scenario first needs it (so that the
    minimal model's commands never load Exudyn); a missing module is a clear error."""
    full = f"trambogie.bogie.{name}"
    try:
        return importlib.import_module(full)
    except ModuleNotFoundError as exc:
        if exc.name in (full, "trambogie.bogie"):
            raise ParameterError(f"the detailed bogie model ({full}) is not available in "
                                 "this version") from None
        raise


def initial_track_s(vehicle: Any) -> float:
    """Arc length [m] of the traction body (the car body's centre) at t = 0: the last axle's
    distance behind it plus a wheel radius (wheelbase/2 + wheel radius for one bogie).

    The last axle's wheels then start one wheel radius past the start of the track.
    """
    return float(vehicle.rear_extent) + float(vehicle.wheel_radius)


def leading_axle_start(vehicle: Any) -> float:
    """Arc length [m] of the leading axle at t = 0 (``front_extent`` ahead of the traction
    body)."""
    return initial_track_s(vehicle) + float(vehicle.front_extent)


def _knows(cls: type, name: str) -> bool:
    try:
        resolve_override_name(cls, name)
    except ParameterError:
        return False
    return True


def route_overrides(
    overrides: tuple[str, ...], targets: dict[str, type], source: str
) -> dict[str, list[tuple[str, Any]]]:
    """Split ``--set`` strings by the parameter set that knows the key.

    Parameters
    ----------
    overrides : ``NAME=VALUE`` strings.
    targets : {label: parameter-set class}, e.g. scenario, contact, model.
    source : the scenario file (for messages).

    Returns
    -------
    {label: [(name, value), ...]}; a bare key known to several sets is ambiguous and must
    be qualified with its table (``table.key``).
    """
    routed: dict[str, list[tuple[str, Any]]] = {label: [] for label in targets}
    for text in overrides:
        name, value = parse_override(text)
        owners = [label for label, cls in targets.items() if _knows(cls, name)]
        if len(owners) > 1:
            raise ParameterError(
                f"--set {name}: {name!r} is a parameter of both {owners[0]} and {owners[1]}; "
                f"qualify it with its table, e.g. --set <table>.{name}={value}"
            )
        if not owners:
            raise ParameterError(
                f"--set {name}: unknown parameter {name!r}: not a parameter of the scenario "
                f"({source}), of its [contact] table or of the model"
            )
        routed[owners[0]].append((name, value))
    return routed


# Keys that --duration sets (shortened runs: the analysis windows follow the duration)
DURATION_KEYS = ("t_end", "curve_entry_time", "transient", "steady_window")
QUICK_DURATION = 1.0  # s: --quick; 0.3 s windows hold 14 cycles of a 47 Hz mode
DURATION_ENTRY_SHARE = 0.25  # of a shortened run spent on the straight, at most
DURATION_TRANSIENT_SHARE = 0.2  # of the time in the curve, at most, left out as transient


def duration_overrides(settings: ScenarioParams, duration: float) -> list[str]:
    """``--set`` strings that shorten a scenario to ``duration`` [s] of simulated time.

    The curve entry stays where it is if it leaves three quarters of the run for the
    curve, else it moves to a quarter of the run; the entry transient and the two analysis
    windows shrink to fit what is left (transient at most a fifth of it, the windows
    sharing the rest), never growing beyond the scenario's own values.  So
    ``--duration 1`` gives the entry at 0.25 s, a 0.15 s transient and two 0.3 s windows
    of the 8 s curve-entry scenario: a smoke run whose metrics are computed the same way.

    Raises
    ------
    ParameterError : ``duration`` not a positive number of seconds.
    """
    if isinstance(duration, bool) or not isinstance(duration, (int, float)) or not (
            math.isfinite(duration) and duration > 0):
        raise ParameterError(f"--duration {duration!r}: must be a positive number of seconds")
    entry = min(settings.curve_entry_time, DURATION_ENTRY_SHARE * duration)
    in_curve = duration - entry
    transient = min(settings.transient, DURATION_TRANSIENT_SHARE * in_curve)
    window = min(settings.steady_window, 0.5 * (in_curve - transient))
    values = dict(zip(DURATION_KEYS, (duration, entry, transient, window), strict=True))
    return [f"{key}={value:.12g}" for key, value in values.items()]


def load_scenario(path: str | Path, overrides: list[str] | tuple[str, ...] = (),
                  duration: float | None = None) -> Scenario:
    """Load and validate a scenario file and its model file, applying ``--set`` overrides.

    Parameters
    ----------
    path : scenario TOML file.
    overrides : ``NAME=VALUE`` strings, each routed to the scenario, its contact settings or
        the model parameters (module docstring).
    duration : shorten the run to this simulated time [s] with the analysis windows
        adapted (:func:`duration_overrides`); the ``--set`` strings it adds are recorded
        in ``Scenario.overrides`` like the user's.  Cannot be combined with an override of
        one of ``DURATION_KEYS``.

    Returns
    -------
    Scenario

    Raises
    ------
    ParameterError : any problem, naming the key and the file or ``--set`` option.
    """
    if duration is None:
        return _load_scenario(path, tuple(overrides))
    given = [n for n, _ in map(parse_override, overrides) if n.rsplit(".", 1)[-1] in DURATION_KEYS]
    if given:
        raise ParameterError(f"--duration {duration!r}: sets {', '.join(DURATION_KEYS)} itself; "
                             f"drop --set {given[0]} or --duration")
    base = _load_scenario(path, tuple(overrides))
    shortened = tuple(duration_overrides(base.settings, duration))
    try:
        return _load_scenario(path, tuple(overrides) + shortened)
    except ParameterError as exc:
        raise ParameterError(f"--duration {duration:g} (sets {', '.join(shortened)}): "
                             f"{exc}") from None


def _load_scenario(path: str | Path, overrides: tuple[str, ...]) -> Scenario:
    path = resources.find("scenarios", path)
    if path.is_dir():
        raise ParameterError(f"{path}: is a directory, expected a scenario file (.toml)")
    data, source = _read_scenario_data(path, ())
    bogie = bogie_module("params")
    targets = {"scenario": ScenarioParams, "contact": bogie.ContactSettings}
    routed, pending = _route_settings(tuple(overrides), targets)
    contact_table = data.pop(CONTACT_TABLE, {})
    if not isinstance(contact_table, dict):
        raise ParameterError(f"{source}: {CONTACT_TABLE!r} must be a table [{CONTACT_TABLE}]")
    contact = build(bogie.ContactSettings, {CONTACT_TABLE: contact_table}, source,
                    routed["contact"])
    settings = build(ScenarioParams, data, source, routed["scenario"])
    model_from_cli = any(resolve_override_name(ScenarioParams, n) == "model"
                         for n, _ in routed["scenario"])
    base = Path.cwd() if model_from_cli else path.resolve().parent
    model_path = resources.locate("models", settings.model, base).resolve()
    if not model_path.is_file():
        where = "--set model" if model_from_cli else f"{source}: parameter 'model'"
        raise ParameterError(f"{where}: model file {settings.model!r} not found "
                             f"(looked at {model_path})")
    model = _load_model(model_path, settings.model_overrides, pending, source)
    name = settings.name or path.stem
    scenario = Scenario(name, path, settings, contact, model_path, model, tuple(overrides))
    # the files the scenario names are read now, so that a bad one stops before any run
    scenario.track()
    if not scenario.builtin_profiles:
        scenario.profiles()
    return scenario


def _route_settings(overrides: tuple[str, ...], targets: dict[str, type]
                    ) -> tuple[dict[str, list[tuple[str, Any]]], list[tuple[str, Any]]]:
    """``--set`` strings of the scenario and contact sets (:func:`route_overrides`), and the
    others (model keys or unknown: checked when the model file is read)."""
    routed: dict[str, list[tuple[str, Any]]] = {label: [] for label in targets}
    pending = []
    for text in overrides:
        name, value = parse_override(text)
        if any(_knows(cls, name) for cls in targets.values()):
            for label, items in route_overrides((text,), targets, "").items():
                routed[label] += items
        else:
            pending.append((name, value))
    return routed, pending


def _load_model(model_path: Path, model_overrides: tuple[str, ...],
                pending: list[tuple[str, Any]], source: str):
    """The vehicle of ``model_path`` with the scenario's ``model_overrides`` and the
    ``--set`` options no scenario or contact key took.  A bare name of the scenario or
    contact set stays theirs (``radius`` is the track's, ``poisson_ratio`` the contact's, as
    before the vehicle format); the model's keys of the same name take a longer path
    (``wheel.radius``, ``axlebridge.poisson_ratio``)."""
    from trambogie.vehicle import loader
    path_text = str(model_path)
    tree = loader.resolve_tree(read_toml(model_path), path_text)
    index = loader.key_index(tree, path_text)
    for item in model_overrides:
        try:
            name, value = parse_override(item)
        except ParameterError:
            raise ParameterError(f"{source}: parameter 'model_overrides' entry {item!r} must "
                                 "be NAME=VALUE") from None
        for key, v in _model_keys(index, name, value):
            if not loader.matches(index, key):
                raise ParameterError(f"{source}: parameter 'model_overrides' entry {item!r}: "
                                     f"unknown model parameter {name!r}")
            index = loader.apply_override(index, key, v, f"{source}: model_overrides {item!r}",
                                          tree, path_text)
    for name, value in pending:
        for key, v in _model_keys(index, name, value):
            if not loader.matches(index, key):
                raise ParameterError(
                    f"--set {name}: unknown parameter {name!r}: not a parameter of the scenario "
                    f"({source}), of its [contact] table or of the model ({model_path.name})")
            index = loader.apply_override(index, key, v, f"--set {name}", tree, path_text)
    return loader.build_vehicle(tree, path_text)


def _model_keys(index, name: str, value: Any) -> list[tuple[str, Any]]:
    """The model keys of a ``--set``: the name itself, or a flat name of the model files
    before the vehicle format (``primary_stiffness=[...]``) as the keys it became."""
    from trambogie.bogie.params import BogieParams
    from trambogie.vehicle import loader
    from trambogie.vehicle.flat import flat_override
    if loader.matches(index, name) or name not in {f.name for f in dataclasses.fields(BogieParams)}:
        return [(name, value)]
    try:
        return flat_override(name, value)
    except ParameterError as exc:
        raise ParameterError(f"--set {name}: {exc}") from None


MAX_EXTENDS = 8
# (table, key) of file names in a scenario, relative to the file that sets them
FILE_KEYS = (("irregularities", "irregularity_file"),) + tuple(
    ("profiles", f"{kind}_profile{side}") for kind in ("wheel", "rail")
    for side in ("", "_left", "_right"))


def _absolute_files(data: dict[str, Any], base: Path) -> None:
    """Make the relative file names of FILE_KEYS in a base scenario's data absolute against
    its directory (a variant elsewhere inherits them), where such a file exists."""
    for table, key in FILE_KEYS:
        body = data.get(table)
        value = body.get(key) if isinstance(body, dict) else None
        if isinstance(value, str) and value and not value.startswith("builtin:"):
            candidate = base / value
            if candidate.exists():
                body[key] = str(candidate.resolve())


def _read_scenario_data(path: Path, chain: tuple[Path, ...],
                        absolute_model: bool = False) -> tuple[dict[str, Any], str]:
    """TOML data of a scenario file with its ``extends`` chain merged in.

    ``extends = "base.toml"`` (relative to the file) takes every table of the base file
    (except its ``name``) and replaces the keys the file sets.  A relative ``model`` path is made absolute
    against the directory of the base file that sets it (``absolute_model``; the top file's
    stays as written, for messages).  Returns (data, source for messages).
    """
    data = read_toml(path)
    model_table = data.get("model")
    if (absolute_model and isinstance(model_table, dict)
            and isinstance(model_table.get("model"), str)):
        model_table["model"] = str(resources.locate("models", model_table["model"],
                                                    path.resolve().parent).resolve())
    if absolute_model:
        _absolute_files(data, path.resolve().parent)
    parent = data.pop("extends", None)
    if parent is None:
        return data, str(path)
    if not isinstance(parent, str):
        raise ParameterError(f"{path}: parameter 'extends' must be string, got {parent!r}")
    base_path = resources.locate("scenarios", parent, path.resolve().parent).resolve()
    chain = chain + (path.resolve(),)
    if base_path in chain or len(chain) > MAX_EXTENDS:
        raise ParameterError(f"{path}: parameter 'extends' = {parent!r} makes a cycle or a "
                             f"chain longer than {MAX_EXTENDS} files")
    if not base_path.is_file():
        raise ParameterError(f"{path}: parameter 'extends': file {parent!r} not found "
                             f"(looked at {base_path})")
    base, base_source = _read_scenario_data(base_path, chain, absolute_model=True)
    base.pop("name", None)  # a variant is named after its own file unless it says otherwise
    for key, value in data.items():
        if isinstance(value, dict) and isinstance(base.get(key), dict):
            base[key] = {**base[key], **value}
        else:
            base[key] = value
    return base, f"{path} (extends {base_source})"


def dump_toml(tables: dict[str, Any]) -> str:
    """Serialise {key: scalar | list, table: {key: scalar | list}} as TOML text."""
    lines: list[str] = []
    scalars = {k: v for k, v in tables.items() if not isinstance(v, dict)}
    for key, value in scalars.items():
        lines.append(f"{key} = {_toml_value(value)}")
    for table, body in tables.items():
        if isinstance(body, dict):
            lines.append("")
            lines.append(f"[{table}]")
            lines.extend(f"{k} = {_toml_value(v)}" for k, v in body.items())
    return "\n".join(lines) + "\n"


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value) if math.isfinite(value) else ("nan" if value != value else
                                                          ("inf" if value > 0 else "-inf"))
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {value!r} as TOML")
