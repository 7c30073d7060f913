"""The vehicle as data: car bodies, bogies at positions, axles, each subsystem an
:class:`Element` of a template with its validated parameters and their sources (issue 12;
the format: docs/model-format.md, the loader: :mod:`.loader`).

No Exudyn here: :mod:`trambogie.bogie.assembly` builds the system from a :class:`Vehicle`.

Frames and positions: x along the track in the running direction, y left, z up.  A
bogie's ``position`` is its centre ahead of the car body's centre of gravity (where the
traction body guides the car body), an axle's ``position`` its centre ahead of its bogie's
centre.  Names (contract of issue 12, §1): axle ``<bogie>.<axle>``, wheel
``<axle>.<left|right>``, bodies ``<carbody>``, ``<bogie>.frame``, ``<axle>`` (the axlebridge),
``<wheel>.hub`` and ``<wheel>.rim`` (resilient wheel) or ``<wheel>.wheel`` (rigid wheel).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import ModuleType
from typing import Any

from trambogie.bogie import names
from trambogie.params import ParameterError, param

FORMAT = "trambogie-vehicle/1"
SIDES = names.SIDES
GRAVITY = 9.81  # m/s^2 (trambogie.bogie.params.GRAVITY)


# ---- the keys of the structure (not of a template) ------------------------------------
@dataclass(frozen=True, kw_only=True)
class VehicleKeys:
    """Top-level keys of a model file (the scenario-level variants of issue 10)."""

    axle_stiffness_scale: float = param(
        "vehicle", "-", "factor on the bending stiffness EI of every axlebridge section "
        "(variants 0.8, 1.5, 4)", "positive", default=1.0)
    cA_scale: float = param(
        "vehicle", "-", "the paper's effective axle stiffness variant: target factor on the "
        "reduced c_A of the minimal model; axle_stiffness_scale is solved for when a "
        "scenario is loaded (trambogie/bogie/calibrate.py; masses unchanged)", "positive",
        default=1.0)

    def validate(self, source: str) -> None:
        if self.cA_scale != 1.0 and self.axle_stiffness_scale != 1.0:
            raise ParameterError(f"{source}: give 'cA_scale' (solved for the section scale) or "
                                 "'axle_stiffness_scale' (the raw EI factor), not both")


@dataclass(frozen=True, kw_only=True)
class BogieKeys:
    position: float = param("bogie", "m", "bogie centre ahead of the car body's centre of "
                            "gravity (the traction body)", default=0.0)


@dataclass(frozen=True, kw_only=True)
class AxleKeys:
    position: float = param("axle", "m", "axle centre ahead of its bogie's centre")


@dataclass(frozen=True, kw_only=True)
class SecondaryMount:
    height: float = param("mount", "m", "height of the secondary suspension above the rail "
                          "top (one element at the bogie centre)", "positive")


@dataclass(frozen=True, kw_only=True)
class PrimaryMount:
    lateral_offset: float = param(
        "mount", "m", "lateral distance of each of the two primary elements from the axle "
        "centre (on the axlebridge's crossbeam node nearest it)", "positive")


@dataclass(frozen=True, kw_only=True)
class NoMount:
    pass


# slot name -> (kind, mount keys) for the sub-blocks of car bodies, bogies and axles
CARBODY_SLOTS: dict[str, tuple[str, type]] = {"support": ("suspension", NoMount)}
BOGIE_SLOTS: dict[str, tuple[str, type]] = {"frame": ("frame", NoMount),
                                            "secondary": ("suspension", SecondaryMount)}
AXLE_SLOTS: dict[str, tuple[str, type]] = {"axlebridge": ("axlebridge", NoMount),
                                           "primary": ("suspension", PrimaryMount),
                                           "wheel": ("wheel", NoMount)}


@dataclass(frozen=True)
class Element:
    """One subsystem: ``path`` (e.g. "bogie1.axle1.primary"), its template (``kind``,
    ``type``, module), its validated ``params`` (the template's Params), ``mount`` (the
    slot's placement keys) and ``sources`` {key: source text} of the keys that have one."""

    path: str
    kind: str
    type: str
    template: ModuleType
    params: Any
    mount: Any = None
    sources: Mapping[str, str] = field(default_factory=dict, compare=False)


@dataclass(frozen=True)
class Axle:
    """An axle: ``name`` "<bogie>.<axle>", ``position`` ahead of its bogie's centre [m],
    the wheelset (the axle's own block) and its axlebridge, primary and wheel blocks."""

    name: str
    position: float
    wheelset: Element
    axlebridge: Element
    primary: Element
    wheel: Element
    sources: Mapping[str, str] = field(default_factory=dict, compare=False)

    @property
    def wheel_names(self) -> tuple[str, str]:
        return names.wheel_names((self.name,))  # type: ignore[return-value]

    @property
    def wheel_radius(self) -> float:
        return float(self.wheel.params.radius)

    @property
    def resilient(self) -> bool:
        """True if the wheels have hub and rim (a resilient layer)."""
        return hasattr(self.wheel.params, "rim_mass")

    def view(self, stiffness_scale: float):
        """The axle in the flat names :mod:`trambogie.bogie.axlebridge` and the contact read
        (:class:`trambogie.bogie.params.AxleView`)."""
        return self.axlebridge.template.axle_view(
            self.axlebridge.params, self.wheelset.params.wheel_spacing,
            self.primary.mount.lateral_offset, self.wheel_radius, stiffness_scale)

    @property
    def wheel_mass(self) -> float:
        return float(self.wheel.params.mass)

    @property
    def mass(self) -> float:
        """Axlebridge + two wheels [kg]."""
        return self.view(1.0).axle_mass + 2.0 * self.wheel_mass


@dataclass(frozen=True)
class Bogie:
    """A bogie: ``name``, the car body it carries (``carbody``), its centre ``position``
    ahead of that car body's centre [m], its frame and secondary suspension, its axles in
    running order (the first leads)."""

    name: str
    carbody: str
    position: float
    frame: Element
    secondary: Element
    axles: tuple[Axle, ...]
    sources: Mapping[str, str] = field(default_factory=dict, compare=False)

    @property
    def wheelbase(self) -> float:
        """Distance of the first and the last axle [m]."""
        return self.axles[0].position - self.axles[-1].position


@dataclass(frozen=True)
class CarBody:
    name: str
    body: Element
    support: Element


@dataclass(frozen=True)
class Vehicle:
    """A vehicle read from a model file (:func:`trambogie.vehicle.loader.load_vehicle`).

    ``keys``: the top-level variant keys (:class:`VehicleKeys`: ``axle_stiffness_scale``,
    ``cA_scale``, also readable as attributes); ``source``: the file it came from.
    """

    name: str
    description: str
    carbodies: tuple[CarBody, ...]
    bogies: tuple[Bogie, ...]
    axle_stiffness_scale: float = 1.0
    cA_scale: float = 1.0
    source: str = field(default="", compare=False)
    sources: Mapping[str, str] = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        VehicleKeys(axle_stiffness_scale=self.axle_stiffness_scale,
                    cA_scale=self.cA_scale).validate(self.source or "vehicle")

    # ---- parts and names ------------------------------------------------------------
    @property
    def axles(self) -> tuple[Axle, ...]:
        """Every axle in running order (the leading bogie's first)."""
        return tuple(a for b in self.bogies for a in b.axles)

    @property
    def axle_names(self) -> tuple[str, ...]:
        return tuple(a.name for a in self.axles)

    @property
    def wheel_names(self) -> tuple[str, ...]:
        return tuple(w for a in self.axles for w in a.wheel_names)

    @property
    def body_names(self) -> tuple[str, ...]:
        """Car bodies, frames, axlebridges, then each wheel's bodies (in the order of the
        model's samples, :func:`trambogie.bogie.assembly.body_nodes`)."""
        out = [c.name for c in self.carbodies] + [names.frame_name(b.name) for b in self.bogies]
        out += list(self.axle_names)
        for axle in self.axles:
            for w in axle.wheel_names:
                out += names.wheel_body_names(w, axle.resilient)
        return tuple(out)

    def carbody(self, name: str) -> CarBody:
        return next(c for c in self.carbodies if c.name == name)

    def axle_x(self, axle: Axle) -> float:
        """Axle centre ahead of the (first) car body's centre of gravity [m]."""
        bogie = next(b for b in self.bogies if axle in b.axles)
        return bogie.position + axle.position

    # ---- the figures the scenario and the consumers read ------------------------------
    @property
    def leading_axle(self) -> Axle:
        return self.axles[0]

    @property
    def wheelbase(self) -> float:
        """The leading bogie's wheelbase [m]."""
        return self.bogies[0].wheelbase

    @property
    def wheel_radius(self) -> float:
        """The leading axle's nominal wheel radius [m]."""
        return self.leading_axle.wheel_radius

    @property
    def wheel_spacing(self) -> float:
        """The leading axle's distance of its two wheels' profile reference planes [m]."""
        return float(self.leading_axle.wheelset.params.wheel_spacing)

    @property
    def carbody_cg_height(self) -> float:
        return float(self.carbodies[0].body.params.cg_height)

    @property
    def front_extent(self) -> float:
        """Leading axle ahead of the car body's centre [m]."""
        return max(self.axle_x(a) for a in self.axles)

    @property
    def rear_extent(self) -> float:
        """Last axle behind the car body's centre [m] (positive)."""
        return -min(self.axle_x(a) for a in self.axles)

    @property
    def supported_mass(self) -> float:
        """Everything the wheels carry [kg]: car bodies, frames, wheelsets."""
        return (sum(c.body.params.mass for c in self.carbodies)
                + sum(b.frame.params.mass for b in self.bogies)
                + sum(a.mass for a in self.axles))

    @property
    def static_wheel_load(self) -> float:
        """Mean static normal load per wheel [N]."""
        return self.supported_mass * GRAVITY / (2 * len(self.axles))

    def elements(self) -> list[Element]:
        """Every element in file order (car bodies, then each bogie with its axles)."""
        out: list[Element] = []
        for c in self.carbodies:
            out += [c.body, c.support]
        for b in self.bogies:
            out += [b.frame, b.secondary]
            for a in b.axles:
                out += [a.wheelset, a.axlebridge, a.primary, a.wheel]
        return out

    def flat(self):
        """The classic layout (one car body on one bogie with two axles of resilient
        wheels and linear bushings) as the flat :class:`~trambogie.bogie.params.BogieParams`
        (the calibration's parameter set); other layouts raise :class:`ParameterError`."""
        from trambogie.vehicle.flat import to_flat
        return to_flat(self)
