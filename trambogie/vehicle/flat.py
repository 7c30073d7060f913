"""The flat parameter set (:class:`trambogie.bogie.params.BogieParams`, the model files
before issue 12) and the vehicle format, both ways, for the classic layout: one car body
on one bogie with two axles (independently rotating resilient wheels, linear bushings).

- :func:`vehicle_data`: a flat set as the data of a vehicle-format file (the loader reads
  a flat file through it; the calibration writes its model file through it);
- :func:`to_flat`: a vehicle of the classic layout as the flat set (the calibration's
  knobs are flat keys);
- :func:`flat_override`: one flat key as the vehicle keys it stands for (the
  calibration's ``--set`` strings).

The flat 6-vectors become named keys: bushings ``[x, y, z, rx, ry, rz]`` -> kx ... krz and
dx ... drz; the resilient layer ``[radial x, radial z, axial, camber, tilt, torsion]`` ->
layer_radial, layer_axial, layer_tilt, layer_torsion (the layer is axisymmetric: both
radial entries and camber = tilt must be equal).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from trambogie.params import ParameterError
from trambogie.vehicle.description import FORMAT, Vehicle

DIRECTIONS = ("x", "y", "z", "rx", "ry", "rz")
# flat key -> (slot, key) of a scalar; the slot "" is the top level
SCALARS = {
    "carbody_mass": ("carbody", "mass"), "carbody_inertia": ("carbody", "inertia"),
    "carbody_cg_height": ("carbody", "cg_height"),
    "frame_mass": ("frame", "mass"), "frame_inertia": ("frame", "inertia"),
    "frame_cg_height": ("frame", "cg_height"), "secondary_height": ("secondary", "height"),
    "primary_offset": ("primary", "lateral_offset"),
    "wheel_spacing": ("wheelset", "wheel_spacing"), "wheel_radius": ("wheel", "radius"),
    "hub_mass": ("wheel", "hub_mass"), "hub_inertia": ("wheel", "hub_inertia"),
    "rim_mass": ("wheel", "rim_mass"), "rim_inertia": ("wheel", "rim_inertia"),
    "axle_elements": ("axlebridge", "elements"),
    "axle_youngs_modulus": ("axlebridge", "youngs_modulus"),
    "axle_poisson_ratio": ("axlebridge", "poisson_ratio"),
    "axle_density": ("axlebridge", "density"), "axle_diameter": ("axlebridge", "diameter"),
    "axle_shear_factor": ("axlebridge", "shear_factor"),
    "axle_bending_stiffness": ("axlebridge", "bending_stiffness"),
    "axle_damping_time": ("axlebridge", "damping_time"), "axle_drop": ("axlebridge", "drop"),
    "leg_inset": ("axlebridge", "leg_inset"),
    "crossbeam_bending_stiffness": ("axlebridge", "crossbeam_bending_stiffness"),
    "crossbeam_mass_per_length": ("axlebridge", "crossbeam_mass_per_length"),
    "leg_bending_stiffness": ("axlebridge", "leg_bending_stiffness"),
    "leg_mass_per_length": ("axlebridge", "leg_mass_per_length"),
    "axle_stiffness_scale": ("", "axle_stiffness_scale"), "cA_scale": ("", "cA_scale"),
}
BUSHINGS = {"traction": "support", "secondary": "secondary", "primary": "primary"}
LAYER = ("layer_radial", "layer_axial", "layer_tilt", "layer_torsion")
LAYER_INDEX = (0, 2, 3, 5)  # of the flat [radial x, radial z, axial, camber, tilt, torsion]
PORTAL_ONLY = ("drop", "leg_inset", "leg_bending_stiffness", "leg_mass_per_length")


def flat_override(name: str, value: Any) -> list[tuple[str, Any]]:
    """The vehicle-format overrides (path suffixes) of the flat key ``name``."""
    if name in SCALARS:
        slot, key = SCALARS[name]
        suffix = {"": key, "wheelset": key}.get(slot, f"{slot}.{key}")
        if name == "axle_drop":  # the flat drop chose the axlebridge's shape
            portal = isinstance(value, (int, float)) and value > 0
            return [("axlebridge.type", "portal" if portal else "straight")] + (
                [(suffix, value)] if portal else [])
        return [(suffix, value)]
    for prefix, slot in BUSHINGS.items():
        for what, letter in (("stiffness", "k"), ("damping", "d")):
            if name == f"{prefix}_{what}":
                return [(f"{slot}.{letter}{a}", float(v))
                        for a, v in zip(DIRECTIONS, _six(name, value), strict=True)]
    if name in ("resilient_stiffness", "resilient_damping"):
        keys = LAYER if name == "resilient_stiffness" else tuple(f"{k}_damping" for k in LAYER)
        return [(f"wheel.{k}", v) for k, v in zip(keys, _layer(name, value), strict=True)]
    raise ParameterError(f"flat parameter {name!r} has no key in the vehicle format "
                         f"{'(set the axles positions)' if name == 'wheelbase' else ''}")


def _six(name: str, value: Any) -> list[float]:
    if not isinstance(value, (list, tuple)) or len(value) != 6:
        raise ParameterError(f"parameter {name!r} must have 6 entries [x, y, z, rx, ry, rz]")
    return [float(v) for v in value]


def _layer(name: str, value: Any) -> list[float]:
    v = _six(name, value)
    if v[0] != v[1] or v[3] != v[4]:
        raise ParameterError(f"parameter {name!r} = {v}: the resilient layer is axisymmetric "
                             "(radial x = radial z, camber = tilt)")
    return [v[i] for i in LAYER_INDEX]


def vehicle_data(p, sources: Mapping[str, str] | None = None, name: str = "",
                 description: str = "") -> dict[str, Any]:
    """The vehicle-format data (a dict for :func:`trambogie.vehicle.toml.dump`) of the flat
    set ``p``; ``sources``: {flat key: source text}, kept on each key it becomes."""
    sources = dict(sources or {})
    portal = p.axle_drop > 0.0
    blocks: dict[str, dict[str, Any]] = {
        "": {}, "carbody": {"type": "rigid"}, "support": {"type": "bushing"},
        "frame": {"type": "rigid"}, "secondary": {"type": "bushing"},
        "wheelset": {"type": "independent"}, "primary": {"type": "bushing"},
        "axlebridge": {"type": "portal" if portal else "straight"},
        "wheel": {"type": "resilient"}}

    def put(flat: str, suffix: str, value: Any) -> None:
        slot, key = suffix.rsplit(".", 1) if "." in suffix else ("", suffix)
        slot = "wheelset" if key == "wheel_spacing" else slot
        value = list(value) if isinstance(value, tuple) else value
        blocks[slot][key] = {"value": value, "source": sources[flat]} if flat in sources else value

    for prefix, slot in BUSHINGS.items():  # one source for the block (its 12 keys)
        notes = [f"{w}: {sources.pop(f'{prefix}_{w}')}" for w in ("stiffness", "damping")
                 if f"{prefix}_{w}" in sources]
        if notes:
            blocks[slot]["source"] = "; ".join(notes)
    for flat in (*SCALARS, *(f"{b}_{w}" for b in BUSHINGS for w in ("stiffness", "damping")),
                 "resilient_stiffness", "resilient_damping"):
        if not portal and SCALARS.get(flat, ("", ""))[1] in PORTAL_ONLY:
            continue
        for i, (suffix, value) in enumerate(flat_override(flat, getattr(p, flat))):
            put(flat, suffix, value)
            if i == 0 and flat in sources:  # the vector's other keys point at the first
                sources[flat] = f"see {suffix.rsplit('.', 1)[-1]}"
    half = 0.5 * p.wheelbase
    axle1 = {"name": "axle1", "position": {"value": half, "source": sources["wheelbase"]}
             if "wheelbase" in sources else half, **blocks["wheelset"],
             "axlebridge": blocks["axlebridge"], "primary": blocks["primary"],
             "wheel": blocks["wheel"]}
    out: dict[str, Any] = {"format": FORMAT}
    if name:
        out["name"] = name
    if description:
        out["description"] = description
    out.update(blocks[""])
    out["carbody"] = [{"name": "carbody", **blocks["carbody"], "support": blocks["support"]}]
    out["bogie"] = [{"name": "bogie1", "position": 0.0, "frame": blocks["frame"],
                     "secondary": blocks["secondary"],
                     "axle": [axle1, {"name": "axle2", "like": "axle1", "position": -half}]}]
    return out


def flat_data_to_vehicle(data: dict, source: str) -> dict[str, Any]:
    """A flat model file's data (module docstring) as vehicle-format data."""
    from trambogie.bogie.params import BogieParams
    from trambogie.params import build
    return vehicle_data(build(BogieParams, data, source))


def to_flat(vehicle: Vehicle):
    """The flat :class:`~trambogie.bogie.params.BogieParams` of a classic-layout vehicle."""
    from trambogie.bogie.params import BogieParams
    from trambogie.vehicle.templates import bushing, independent, resilient
    bogies, where = vehicle.bogies, vehicle.source or "vehicle"
    if len(bogies) != 1 or len(bogies[0].axles) != 2:
        raise ParameterError(f"{where}: a flat parameter set describes one bogie with two "
                             f"axles; this vehicle has {len(vehicle.axles)} axles on "
                             f"{len(bogies)} bogie(s)")
    bogie = bogies[0]
    a1, a2 = bogie.axles
    same = all(x.params == y.params for x, y in
               ((a1.axlebridge, a2.axlebridge), (a1.primary, a2.primary), (a1.wheel, a2.wheel),
                (a1.wheelset, a2.wheelset))) and a1.primary.mount == a2.primary.mount
    modules = {e.template for e in (bogie.secondary, a1.primary, vehicle.carbodies[0].support)}
    if not (same and modules == {bushing} and a1.wheel.template is resilient
            and a1.wheelset.template is independent and a1.position == -a2.position
            and bogie.position == 0.0):
        raise ParameterError(f"{where}: not the classic layout a flat parameter set describes "
                             "(two equal axles of resilient wheels on linear bushings, "
                             "symmetric about the bogie centre under the car body's centre)")
    car, ab, w = vehicle.carbodies[0], a1.axlebridge.params, a1.wheel.params
    view = a1.view(vehicle.axle_stiffness_scale)
    return BogieParams(
        wheel_radius=w.radius, wheel_spacing=a1.wheelset.params.wheel_spacing,
        wheelbase=bogie.wheelbase, carbody_mass=car.body.params.mass,
        carbody_inertia=tuple(car.body.params.inertia),
        carbody_cg_height=car.body.params.cg_height,
        traction_stiffness=car.support.params.stiffness,
        traction_damping=car.support.params.damping,
        frame_mass=bogie.frame.params.mass, frame_inertia=tuple(bogie.frame.params.inertia),
        frame_cg_height=bogie.frame.params.cg_height,
        secondary_height=bogie.secondary.mount.height,
        secondary_stiffness=bogie.secondary.params.stiffness,
        secondary_damping=bogie.secondary.params.damping,
        primary_offset=a1.primary.mount.lateral_offset,
        primary_stiffness=a1.primary.params.stiffness, primary_damping=a1.primary.params.damping,
        axle_elements=ab.elements, axle_youngs_modulus=ab.youngs_modulus,
        axle_poisson_ratio=ab.poisson_ratio, axle_density=ab.density, axle_diameter=ab.diameter,
        axle_shear_factor=ab.shear_factor, axle_bending_stiffness=ab.bending_stiffness,
        axle_stiffness_scale=vehicle.axle_stiffness_scale, axle_drop=view.axle_drop,
        axle_damping_time=ab.damping_time, leg_inset=view.leg_inset,
        crossbeam_bending_stiffness=view.crossbeam_bending_stiffness,
        crossbeam_mass_per_length=view.crossbeam_mass_per_length,
        leg_bending_stiffness=view.leg_bending_stiffness,
        leg_mass_per_length=view.leg_mass_per_length, cA_scale=vehicle.cA_scale,
        hub_mass=w.hub_mass, hub_inertia=tuple(w.hub_inertia), rim_mass=w.rim_mass,
        rim_inertia=tuple(w.rim_inertia), resilient_stiffness=w.resilient_stiffness,
        resilient_damping=w.resilient_damping)


def from_flat(p) -> Vehicle:
    """The :class:`Vehicle` of a flat set (a model built from a :class:`BogieParams`)."""
    from trambogie.vehicle.loader import vehicle_from_data
    return vehicle_from_data(vehicle_data(p), "flat parameter set")
