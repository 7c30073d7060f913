"""Parameter sets of the detailed tram bogie model and of its wheel-rail contact settings.

:class:`BogieParams` is the typed parameter set of ``trambogie/data/models/tram_bogie_generic.toml`` (one
non-driven low-floor tram module on a two-axle bogie with an axlebridge and independently
rotating resilient wheels, the kind of system Zehetbauer, Edelmann & Plöchl, VSD 2023,
reduced their minimal model from);
every value in that file carries its source or reasoning.  :class:`ContactSettings` holds the
friction law and contact options a scenario chooses (``trambogie.scenario`` builds it with
:func:`trambogie.params.build`).

Bushing stiffness and damping are 6-vectors ``[x, y, z, rx, ry, rz]`` in the bushing's own
frame (N/m, N/m, N/m, N m/rad, N m/rad, N m/rad; damping per velocity).  The frames are
written once in :mod:`trambogie.bogie.model`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Literal

from trambogie.params import MODELS_DIR, ParameterError, param

GENERIC = MODELS_DIR / "tram_bogie_generic.toml"
GRAVITY = 9.81  # m/s^2


def _check_vector(source: str, name: str, values: tuple[float, ...], positive: bool) -> None:
    """Six finite entries, all > 0 (stiffness) or >= 0 (damping)."""
    if len(values) != 6:
        raise ParameterError(f"{source}: parameter {name!r} must have 6 entries "
                             f"[x, y, z, rx, ry, rz], got {len(values)}")
    for i, v in enumerate(values):
        if not math.isfinite(v) or v < 0 or (positive and v == 0):
            need = "> 0" if positive else ">= 0"
            raise ParameterError(f"{source}: parameter {name!r} entry {i} = {v!r} must be {need}")


class AxleQuantities:
    """Quantities derived from an axlebridge's keys (the flat names of :class:`BogieParams`,
    which :mod:`.axlebridge` reads): mixed into :class:`BogieParams` and :class:`AxleView`."""

    @property
    def crossbeam_length(self) -> float:
        """Length of the crossbeam between the legs (the whole axle if straight) [m]."""
        return self.wheel_spacing - 2.0 * self.leg_inset

    @property
    def crossbeam_mass_per_length_used(self) -> float:
        """ρ A of the crossbeam [kg/m] (the solid circle unless given)."""
        return (self.crossbeam_mass_per_length
                or self.axle_density * math.pi * self.axle_diameter**2 / 4)

    @property
    def leg_mass_per_length_used(self) -> float:
        """ρ A of a leg and stub axle [kg/m] (the crossbeam's unless given)."""
        return self.leg_mass_per_length or self.crossbeam_mass_per_length_used

    @property
    def axle_mass(self) -> float:
        """Mass of one axlebridge [kg]: crossbeam, two legs of the drop's length and two stub
        axles of ``leg_inset``."""
        legs = 2.0 * (self.axle_drop + self.leg_inset) * self.leg_mass_per_length_used
        return self.crossbeam_mass_per_length_used * self.crossbeam_length + legs


@dataclass(frozen=True, kw_only=True)
class AxleView(AxleQuantities):
    """One axle of a vehicle in the names :mod:`.axlebridge`, :mod:`.wheel` and the contact
    read (the flat names of :class:`BogieParams`): its axlebridge's section and geometry,
    the wheelset's wheel spacing, the primary springs' lateral offset, the wheels' radius
    and the vehicle's EI factor.  Made by :mod:`trambogie.vehicle` from an axle's blocks."""

    axle_elements: int
    axle_youngs_modulus: float
    axle_poisson_ratio: float
    axle_density: float
    axle_diameter: float
    axle_shear_factor: float
    axle_bending_stiffness: float
    axle_stiffness_scale: float
    axle_drop: float
    axle_damping_time: float
    leg_inset: float
    crossbeam_bending_stiffness: tuple[float, ...]
    crossbeam_mass_per_length: float
    leg_bending_stiffness: tuple[float, ...]
    leg_mass_per_length: float
    wheel_spacing: float
    primary_offset: float
    wheel_radius: float


def validate_axle(p, source: str, names: dict[str, str] | None = None) -> None:
    """Checks across one axle's keys (``p``: :class:`BogieParams` or :class:`AxleView`):
    primaries inside the axle, wheel radius, portal legs above the rail and outside the
    primaries, the portal keys only on a portal.  ``names``: the keys as the user wrote
    them ({flat name: key}, e.g. the vehicle format's ``primary.lateral_offset``)."""
    source = _renamed(source, names)
    try:
        _validate_axle(p, source)
    except ParameterError as exc:
        raise ParameterError(_renamed(str(exc), names)) from None


def _renamed(text: str, names: dict[str, str] | None) -> str:
    for flat, key in (names or {}).items():
        text = text.replace(f"'{flat}'", f"'{key}'")
    return text


def _validate_axle(p, source: str) -> None:
    if p.axle_elements < 2 or p.axle_elements > 40:
        raise ParameterError(f"{source}: parameter 'axle_elements' = {p.axle_elements} "
                             "must be in 2..40")
    if not 0 < p.primary_offset < 0.5 * p.wheel_spacing:
        raise ParameterError(f"{source}: parameter 'primary_offset' = {p.primary_offset} m "
                             f"must lie inside the axle (0, {0.5 * p.wheel_spacing}) m")
    if not 0.2 <= p.wheel_radius <= 0.6:
        raise ParameterError(f"{source}: parameter 'wheel_radius' = {p.wheel_radius} m "
                             "is outside 0.2..0.6 m")
    if not p.axle_drop < p.wheel_radius - 0.05:
        raise ParameterError(f"{source}: parameter 'axle_drop' = {p.axle_drop} m must "
                             f"leave 50 mm above the rail (< {p.wheel_radius - 0.05} m)")
    for name in ("crossbeam_bending_stiffness", "leg_bending_stiffness"):
        vals = getattr(p, name)
        if vals and (len(vals) != 2 or not all(math.isfinite(v) and v > 0 for v in vals)):
            raise ParameterError(f"{source}: parameter {name!r} must be empty or 2 positive "
                                 "values [about x, about the other axis] N m^2")
    if p.axle_drop == 0.0 and (p.leg_inset > 0 or p.leg_bending_stiffness
                               or p.leg_mass_per_length > 0):
        raise ParameterError(f"{source}: parameters 'leg_inset', 'leg_bending_stiffness' and "
                             "'leg_mass_per_length' need a portal axlebridge (axle_drop > 0)")
    if not p.leg_inset < 0.5 * p.wheel_spacing - p.primary_offset + 1e-12:
        raise ParameterError(
            f"{source}: parameter 'leg_inset' = {p.leg_inset} m puts the legs inside the "
            f"primary springs (primary_offset {p.primary_offset} m); at most "
            f"{0.5 * p.wheel_spacing - p.primary_offset:.6g} m")


@dataclass(frozen=True, kw_only=True)
class BogieParams(AxleQuantities):
    # ---- geometry -------------------------------------------------------------------
    wheel_radius: float = param("geometry", "m", "nominal rolling radius of the wheels", "positive")
    wheel_spacing: float = param(
        "geometry", "m", "lateral distance of the two wheels' profile reference planes", "positive")
    wheelbase: float = param("geometry", "m", "distance of the two axlebridges", "positive")
    # ---- car body (the share of the module carried by this bogie) -------------------------
    carbody_mass: float = param("carbody", "kg", "car body mass carried by the bogie", "positive")
    carbody_inertia: tuple[float, ...] = param(
        "carbody", "kg m^2", "principal inertias [Ixx, Iyy, Izz] about the centre of gravity")
    carbody_cg_height: float = param("carbody", "m", "car body centre of gravity above rail",
                                     "positive")
    traction_stiffness: tuple[float, ...] = param(
        "carbody", "N/m, N m/rad", "traction body -> car body bushing stiffness (6)")
    traction_damping: tuple[float, ...] = param(
        "carbody", "N s/m, N m s/rad", "traction body -> car body bushing damping (6)")
    # ---- bogie frame ----------------------------------------------------------------------
    frame_mass: float = param("frame", "kg", "bogie frame mass", "positive")
    frame_inertia: tuple[float, ...] = param("frame", "kg m^2", "principal inertias [Ixx, Iyy, Izz]")
    frame_cg_height: float = param("frame", "m", "frame centre of gravity above rail", "positive")
    secondary_height: float = param("frame", "m", "secondary suspension above rail", "positive")
    secondary_stiffness: tuple[float, ...] = param(
        "frame", "N/m, N m/rad", "secondary suspension (car body -> frame) stiffness (6)")
    secondary_damping: tuple[float, ...] = param(
        "frame", "N s/m, N m s/rad", "secondary suspension damping (6)")
    primary_offset: float = param(
        "frame", "m", "lateral distance of each primary bushing from the axle centre", "positive")
    primary_stiffness: tuple[float, ...] = param(
        "frame", "N/m, N m/rad", "primary suspension (frame -> axlebridge) stiffness per side (6)")
    primary_damping: tuple[float, ...] = param(
        "frame", "N s/m, N m s/rad", "primary suspension damping per side (6)")
    # ---- axlebridge beam ----------------------------------------------------------------
    axle_elements: int = param("axle", "-", "number of beam elements per axlebridge")
    axle_youngs_modulus: float = param("axle", "Pa", "Young's modulus of the axle", "positive")
    axle_poisson_ratio: float = param("axle", "-", "Poisson's ratio of the axle", "poisson")
    axle_density: float = param("axle", "kg/m^3", "density of the axle", "positive")
    axle_diameter: float = param(
        "axle", "m", "diameter of the equivalent solid circular cross-section", "positive")
    axle_shear_factor: float = param("axle", "-", "shear correction factor of the section",
                                     "fraction")
    axle_bending_stiffness: float = param(
        "axle", "N m^2", "equivalent bending stiffness EI of the axlebridge before the scale "
        "(0: that of the solid circle of axle_diameter)", "nonnegative", default=0.0)
    axle_stiffness_scale: float = param(
        "axle", "-", "factor on the bending stiffness EI of the section (variants 0.8, 1.5, 4)",
        "positive", default=1.0)
    axle_drop: float = param(
        "axle", "m", "portal axlebridge: crossbeam axis below the hub centres, the length of "
        "its legs (0: straight beam)",
        "nonnegative", default=0.0)
    axle_damping_time: float = param(
        "axle", "s", "stiffness-proportional material and joint damping of the axlebridge's "
        "elasticity (D = t K: damping ratio t w / 2 at w)", "nonnegative")
    # ---- portal (cranked) axlebridge: separate parts, each with its own section ----------
    leg_inset: float = param(
        "axle", "m", "portal axlebridge: lateral distance of each leg's axis inboard of its "
        "wheel's hub centre; the hub's bearing sits on a stub axle of this length on the leg "
        "top (0: the leg stands in the wheel plane)", "nonnegative", default=0.0)
    crossbeam_bending_stiffness: tuple[float, ...] = param(
        "axle", "N m^2", "EI of the crossbeam before axle_stiffness_scale [about the "
        "longitudinal axis x (vertical bending: wheel camber), about its other principal axis "
        "(horizontal bending)]; empty: axle_bending_stiffness or the circle of axle_diameter",
        default=())
    crossbeam_mass_per_length: float = param(
        "axle", "kg/m", "mass per length of the crossbeam (0: steel circle of axle_diameter); "
        "its steel area is this over axle_density", "nonnegative", default=0.0)
    leg_bending_stiffness: tuple[float, ...] = param(
        "axle", "N m^2", "EI of each leg and stub axle before axle_stiffness_scale [about the "
        "longitudinal axis x (the leg's lateral bending, the stub's camber), about its other "
        "principal axis]; empty: the crossbeam's", default=())
    leg_mass_per_length: float = param(
        "axle", "kg/m", "mass per length of the legs and stub axles (0: the crossbeam's)",
        "nonnegative", default=0.0)
    cA_scale: float = param(
        "axle", "-", "the paper's effective axle stiffness variant: target factor on the "
        "reduced c_A of the minimal model; axle_stiffness_scale is solved for when a scenario "
        "is loaded (trambogie/bogie/calibrate.py; masses unchanged)", "positive", default=1.0)
    # ---- wheels ---------------------------------------------------------------------------
    hub_mass: float = param("wheel", "kg", "wheel hub (with bearing) mass", "positive")
    hub_inertia: tuple[float, ...] = param(
        "wheel", "kg m^2", "hub inertias [about radial axis, about spin axis]")
    rim_mass: float = param("wheel", "kg", "wheel rim (tyre) mass", "positive")
    rim_inertia: tuple[float, ...] = param(
        "wheel", "kg m^2", "rim inertias [about radial axis, about spin axis]")
    resilient_stiffness: tuple[float, ...] = param(
        "wheel", "N/m, N m/rad",
        "resilient layer rim -> hub stiffness [radial x, radial z, axial, camber, rz tilt, torsion]")
    resilient_damping: tuple[float, ...] = param(
        "wheel", "N s/m, N m s/rad", "resilient layer damping (same order)")

    def validate(self, source: str) -> None:
        for name in ("carbody_inertia", "frame_inertia"):
            vals = getattr(self, name)
            if len(vals) != 3 or min(vals) <= 0:
                raise ParameterError(f"{source}: parameter {name!r} must be 3 positive values")
        for name in ("hub_inertia", "rim_inertia"):
            vals = getattr(self, name)
            if len(vals) != 2 or min(vals) <= 0:
                raise ParameterError(f"{source}: parameter {name!r} must be 2 positive values "
                                     "[radial, spin]")
        for name in ("traction", "secondary", "primary", "resilient"):
            _check_vector(source, f"{name}_stiffness", getattr(self, f"{name}_stiffness"), False)
            _check_vector(source, f"{name}_damping", getattr(self, f"{name}_damping"), False)
        for name in ("secondary", "primary", "resilient"):
            stiff = getattr(self, f"{name}_stiffness")
            if min(stiff[:3]) <= 0:
                raise ParameterError(f"{source}: parameter '{name}_stiffness' translational "
                                     "entries must be > 0")
        validate_axle(self, source)
        if self.wheelbase < 2.0 * self.wheel_radius:
            raise ParameterError(f"{source}: parameter 'wheelbase' = {self.wheelbase} m is "
                                 "smaller than a wheel diameter")

    def _validate_portal(self, source: str) -> None:
        """cA_scale not combined with the raw EI factor it solves for."""
        if self.cA_scale != 1.0 and self.axle_stiffness_scale != 1.0:
            raise ParameterError(f"{source}: give 'cA_scale' (solved for the section scale) or "
                                 "'axle_stiffness_scale' (the raw EI factor), not both")

    # ---- derived quantities -------------------------------------------------------------
    @property
    def wheelset_mass(self) -> float:
        """Axlebridge + two hubs + two rims [kg]."""
        return self.axle_mass + 2 * (self.hub_mass + self.rim_mass)

    @property
    def supported_mass(self) -> float:
        """Everything the four wheels carry [kg]: car body share, frame, two wheelsets."""
        return self.carbody_mass + self.frame_mass + 2 * self.wheelset_mass

    @property
    def static_wheel_load(self) -> float:
        """Mean static normal load per wheel, supported_mass g / 4 [N]."""
        return self.supported_mass * GRAVITY / 4


@dataclass(frozen=True)
class ContactSettings:
    """Wheel-rail contact options of a run (friction law (4) of the spec, Polach or FASTSIM)."""

    method: Literal["polach", "fastsim"] = param(
        "contact", "-", "creep force method", default="polach")
    mu0: float = param("contact", "-", "friction coefficient at zero slip velocity", "positive",
                       default=0.35)
    A: float = param("contact", "-", "ratio mu_inf/mu0 of Polach's friction law", "unit_interval",
                     default=0.36)
    B: float = param("contact", "s/m", "exponential friction decrease with slip velocity",
                     "nonnegative", default=0.7)
    kA: float = param("contact", "-", "Polach reduction factor in the adhesion area", "fraction",
                      default=1.0)
    kS: float = param("contact", "-", "Polach reduction factor in the slip area", "fraction",
                      default=1.0)
    fastsim_grid: int = param("contact", "-", "FASTSIM grid (elements per semi-axis)", default=20)
    normal_damping: float = param(
        "contact", "N s/m", "viscous damping of the normal contact (per contact point)",
        "nonnegative", default=1.0e5)
    youngs_modulus: float = param("contact", "Pa", "Young's modulus of wheel and rail", "positive",
                                  default=2.1e11)
    poisson_ratio: float = param("contact", "-", "Poisson's ratio of wheel and rail", "poisson",
                                 default=0.28)

    def validate(self, source: str) -> None:
        if self.kS > self.kA:
            raise ParameterError(f"{source}: parameter 'kS' = {self.kS} must be <= 'kA' = {self.kA}")
        if not 4 <= self.fastsim_grid <= 200:
            raise ParameterError(f"{source}: parameter 'fastsim_grid' = {self.fastsim_grid} "
                                 "must be in 4..200")


def load_bogie(path: str | Path | None = None, overrides=()) -> BogieParams:
    """The flat parameter set of a model file of the classic layout (default:
    ``trambogie/data/models/tram_bogie_generic.toml``; :meth:`Vehicle.flat
    <trambogie.vehicle.description.Vehicle.flat>`); ``overrides`` in flat names or in the
    vehicle format's keys."""
    from trambogie.params import parse_override
    from trambogie.vehicle import load_vehicle
    from trambogie.vehicle.flat import flat_override
    flat_names = {f.name for f in fields(BogieParams)}
    items = []
    for item in overrides:
        name, value = parse_override(item) if isinstance(item, str) else item
        if name not in flat_names:
            items.append((name, value))
            continue
        try:
            items += flat_override(name, value)
        except ParameterError as exc:
            raise ParameterError(f"--set {name}: {exc}") from None
    return load_vehicle(GENERIC if path is None else path, items).flat()
