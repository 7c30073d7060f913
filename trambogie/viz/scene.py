"""The 3D scene of a detailed run: grooved rails, bodies, deformed axles, contact forces.

Everything is logged in columns (one ``send_columns`` call per entity and component set)
under ``world/``:

- ``world/track/rail_<side>/...``: each rail as line strips along the simulated stretch
  (``lines``: the gauge point first, then the corners of the cross-section) and its full
  cross-section every :data:`SECTION_SPACING` m (``sections``), so that running head,
  groove and guard lip are visible.  The cross-section is the contact package's built-in
  grooved rail (:func:`trambogie.contact.profiles.grooved_rail`, 60R1-like), placed as the
  contact model places it (:mod:`trambogie.contact`): profile y to the field side, its
  gauge point :data:`GAUGE_HEIGHT` below the top at ±gauge/2 from the centre line.  Rails
  follow :class:`trambogie.track.Track` rebuilt from the run's scenario; without it, the
  centre line is estimated from the leading wheels' tread contact points (decimated every
  0.5 m of arc length).
- ``world/track/curve_entry``: a marked point at the curve entry.
- ``world/bodies/<name>``: a ``Transform3D`` per saved rigid body (translation and the
  rotation as quaternion) with static geometry: wire box for the car body, box for the
  bogie frame, cylinders for hubs and rims (axis = the body axis most aligned with the
  wheelset axle at t[0]) and a radius drawn on each rim face (``spoke``) to show the
  spin.  Rims are drawn at the hub plus ``rim_exaggeration`` (default ``exaggeration``)
  times their displacement relative to the hub (in the hub frame, from its value at
  t[0]), so the elastic layer's
  deflection — the vibration — becomes visible (contact points and force arrows stay at
  their true positions).
- ``world/axles/<axle>``: the beam's centre line, its deviation from the chord through
  its end points multiplied by ``exaggeration``.
- ``world/contacts/<wheel>/{points,normal_force,creep_force}``: active contact points and
  force arrows on the rim, :data:`FORCE_SCALE` m per N: N n and F_x e_x + F_y e_y in the
  contact frame of :mod:`trambogie.bogie.contact_force` (e_x the track tangent made normal
  to n, e_z = n from rail into wheel, e_y = n × e_x).  The tangent is the track's at the
  rim centre's projection; without a track, e_x = (a × n)/|a × n| with a the rim's axle
  direction (differs from the tangent by the angle of attack).

Body dimensions are for the picture only: wheel radius, wheelbase and wheel spacing come
from the run's resolved ``model.toml`` when the results directory has one
(:func:`geometry`), the rest are representative of a low-floor tram.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import rerun as rr
from scipy.spatial.transform import Rotation

from trambogie.bogie import names
from trambogie.viz.run_data import Run, find_key, track_of

FORCE_SCALE = 1.0 / 50e3  # m per N: a 35 kN normal force is a 0.7 m arrow
ARROW_RADIUS = 0.02  # m: force arrows stay a few pixels wide from the start camera (~8 m)
SECTION_SPACING = 2.0  # m between drawn rail cross-sections
SECTION_STEP = 2e-3  # m between the points of a drawn cross-section
HALF_SIZES = {"carbody": (4.5, 1.15, 1.2), "frame": (1.0, 0.6, 0.12)}
CYLINDERS = {"hub": (0.22, 0.12), "rim": (0.30, 0.10)}  # radius, length [m]
HUB_TO_RIM_RADIUS = 0.65  # hub drawn at this fraction of the wheel radius
# The frame is translucent (alpha 110): it sits around the axles and would hide their
# deformed centre lines.
COLOURS = {"carbody": (120, 120, 140), "frame": (70, 110, 170, 110), "hub": (150, 150, 150),
           "rim": (200, 140, 60), "axle": (230, 60, 60), "rail": (90, 90, 90),
           "normal": (60, 160, 255), "creep": (255, 80, 80), "point": (255, 230, 0)}


def log_scene(rec: rr.RecordingStream, run: Run, indexes: list, exaggeration: float,
              rim_exaggeration: float | None = None) -> None:
    """Log the whole 3D scene of a detailed run.

    ``exaggeration`` scales the axles' bending, ``rim_exaggeration`` (default: the same)
    the rims' displacement relative to their hubs.
    """
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    log_track(rec, run)
    axes = log_bodies(rec, run, indexes,
                      exaggeration if rim_exaggeration is None else rim_exaggeration)
    log_axles(rec, run, indexes, exaggeration)
    log_contacts(rec, run, indexes, axes)


# ---- track ------------------------------------------------------------------------------
def centre_line(run: Run) -> tuple[np.ndarray, np.ndarray, float, np.ndarray | None]:
    """Centre-line points (n, 3), left unit normals (n, 3), gauge [m], curve-entry point."""
    track = track_of(run)
    if track is not None:
        s = run["track_s"]
        margin = 10.0  # m: the bogie runs ahead of and behind the traction body
        rails = track.rail_lines(float(s.min()) - margin, float(s.max()) + margin,
                                 n=max(200, int((s.max() - s.min() + 2 * margin) / 0.25)))
        psi = track.headings(rails["s"])
        left = np.c_[-np.sin(psi), np.cos(psi), np.zeros_like(psi)]
        centre = 0.5 * (rails["left"] + rails["right"])
        return centre, left, track.gauge, track.position(track.curve_entry)
    return _centre_line_from_contacts(run)


def _centre_line_from_contacts(run: Run):
    leading = run.roles["leading_axle"]
    left = run[f"contact.{names.wheel_name(leading, 'left')}.position"][:, 0]
    right = run[f"contact.{names.wheel_name(leading, 'right')}.position"][:, 0]
    mid = 0.5 * (left + right)
    arc = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(mid, axis=0), axis=1))]
    keep = np.searchsorted(arc, np.arange(0.0, arc[-1] + 1e-9, 0.5))
    keep = np.unique(np.clip(keep, 0, len(arc) - 1))
    centre = mid[keep]
    tangent = np.gradient(centre, axis=0) if len(centre) > 1 else np.array([[1.0, 0, 0]])
    tangent[:, 2] = 0.0
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    normal = np.c_[-tangent[:, 1], tangent[:, 0], np.zeros(len(tangent))]
    gauge = float(np.median(np.linalg.norm(left - right, axis=1)))
    t_entry = run.summary.get("curve_entry_time_s")
    entry = None
    if t_entry is not None:
        entry = mid[min(int(np.searchsorted(run.t, t_entry)), len(mid) - 1)]
    return centre, normal, gauge, entry


def rail_section() -> tuple[np.ndarray, np.ndarray, float]:
    """Grooved rail: (lines (L, 2), section (P, 2)) as (profile y, z) [m], gauge point u_g.

    ``lines`` are the points drawn along the track: the gauge point first, then the
    vertices of the built-in profile (corners of guard lip, groove, head).
    """
    from trambogie.contact.profiles import GROOVED_RAIL_VERTICES_MM, grooved_rail
    from trambogie.contact.wheel import GAUGE_HEIGHT, gauge_point

    rail = grooved_rail()
    u_g = gauge_point(rail, GAUGE_HEIGHT)
    sampled = rail.sample(SECTION_STEP)
    section = np.c_[sampled["y"], sampled["z"]]
    ys = np.r_[u_g, [v[0] * 1e-3 for v in GROOVED_RAIL_VERTICES_MM]]
    lines = np.c_[ys, np.interp(ys, sampled["y"], sampled["z"])]
    return lines, section, u_g


def _rail_points(centre, left, gauge: float, sign: float, yz: np.ndarray, u_g: float):
    """Global points (n, P, 3) of profile points ``yz`` (P, 2) along one rail."""
    lateral = sign * (0.5 * gauge - u_g + yz[:, 0])  # profile y grows to the field side
    return (centre[:, None, :] + lateral[None, :, None] * left[:, None, :]
            + yz[None, :, 1, None] * np.array([0.0, 0.0, 1.0]))


def log_track(rec: rr.RecordingStream, run: Run) -> None:
    """Both grooved rails as static line strips, and the curve-entry marker."""
    centre, left, gauge, entry = centre_line(run)
    lines, section, u_g = rail_section()
    arc = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(centre, axis=0), axis=1))]
    cuts = np.unique(np.searchsorted(arc, np.arange(0.0, arc[-1], SECTION_SPACING)))
    for side, sign in (("left", 1.0), ("right", -1.0)):
        along = _rail_points(centre, left, gauge, sign, lines, u_g)  # (n, L, 3)
        rec.log(f"world/track/rail_{side}/lines",
                rr.LineStrips3D(list(along.transpose(1, 0, 2)), colors=COLOURS["rail"],
                                radii=0.004), static=True)
        across = _rail_points(centre[cuts], left[cuts], gauge, sign, section, u_g)
        rec.log(f"world/track/rail_{side}/sections",
                rr.LineStrips3D(list(across), colors=COLOURS["rail"], radii=0.003),
                static=True)
    if entry is not None:
        rec.log("world/track/curve_entry",
                rr.Points3D([entry], radii=0.08, colors=(255, 0, 255), labels=["curve entry"]),
                static=True)


# ---- bodies -------------------------------------------------------------------------------
def _kind(run: Run, name: str) -> str:
    """Drawing kind of body ``name`` (:func:`trambogie.bogie.names.body_kind`; a rigid
    wheel is drawn as a rim)."""
    kind = names.body_kind(name, run.axles)
    return "rim" if kind == "wheel" else kind


def _wheel_centre_key(run: Run, wheel: str) -> str:
    """Position key of the body that carries ``wheel``'s tread: its rim (rigid: the wheel)."""
    keys = [f"body.{wheel}.{part}.position" for part in ("rim", "wheel")]
    return next((k for k in keys if k in run.data), keys[0])


def _axle_direction(run: Run, wheel: str) -> np.ndarray:
    """Unit vector right → left wheel of the wheelset of ``wheel`` at t[0]."""
    axle = names.axle_of(wheel)
    pos = {}
    for side in names.SIDES:
        other = names.wheel_name(axle, side)
        bodies = names.wheel_body_names(other) + names.wheel_body_names(other, resilient=False)
        for body in bodies:
            key = f"body.{body}.position"
            if key in run.data:
                pos[side] = run.data[key][0]
                break
    if len(pos) < 2:
        return np.array([0.0, 1.0, 0.0])
    d = pos["left"] - pos["right"]
    return d / np.linalg.norm(d)


def spin_axis_index(run: Run, name: str) -> int:
    """Local axis (0, 1, 2) of a wheel body most aligned with its wheelset axle at t[0]."""
    wheel = names.wheel_of_body(name)
    R0 = run[f"body.{name}.rotation"][0]
    return int(np.argmax(np.abs(R0.T @ _axle_direction(run, wheel))))


def _plain(value: Any) -> Any:
    """A model file's value: bare, or the ``value`` of ``{value, unit, source}``."""
    return value.get("value") if isinstance(value, dict) else value


def _drawn_sizes(model: dict) -> tuple[Any, Any, Any]:
    """(wheel radius, wheelbase, wheel spacing) of the leading bogie from a run's resolved
    ``model.toml``: the vehicle format (docs/model-format.md), else the flat keys of results
    written before issue 12; None where the file does not say."""
    bogies = model.get("bogie") if isinstance(model, dict) else None
    if isinstance(bogies, list) and bogies and isinstance(bogies[0].get("axle"), list):
        axles = bogies[0]["axle"]
        first = axles[0]
        radius = _plain(first.get("wheel", {}).get("radius"))
        positions = [_plain(a.get("position")) for a in axles]
        base = (max(positions) - min(positions)
                if all(isinstance(x, (int, float)) for x in positions) and len(axles) > 1
                else None)
        return radius, base, _plain(first.get("wheel_spacing"))
    return (find_key(model, "wheel_radius"), find_key(model, "wheelbase"),
            find_key(model, "wheel_spacing"))


def geometry(run: Run) -> tuple[dict, dict]:
    """(HALF_SIZES, CYLINDERS) for drawing, sized from the run's ``model.toml`` if there.

    Rim radius = the leading axle's wheel radius; the frame spans the leading bogie's
    wheelbase (+ 0.25 m each end) and reaches to 0.12 m inside the wheels (wheel spacing).
    """
    half, cyl = dict(HALF_SIZES), dict(CYLINDERS)
    radius, base, spacing = _drawn_sizes(run.model)
    if isinstance(radius, (int, float)) and radius > 0:
        cyl["rim"] = (float(radius), CYLINDERS["rim"][1])
        cyl["hub"] = (HUB_TO_RIM_RADIUS * float(radius), CYLINDERS["hub"][1])
    if isinstance(base, (int, float)) and isinstance(spacing, (int, float)):
        half["frame"] = (0.5 * base + 0.25, max(0.5 * spacing - 0.12, 0.1), 0.12)
    return half, cyl


def _cylinder(name: str, kind: str, axis: int, size: tuple[float, float]) -> rr.Cylinders3D:
    radius, length = size
    # Cylinders3D are along local z; rotate z onto the spin axis.
    turn = {0: rr.RotationAxisAngle(axis=(0, 1, 0), degrees=90.0),
            1: rr.RotationAxisAngle(axis=(1, 0, 0), degrees=90.0),
            2: rr.RotationAxisAngle(axis=(0, 0, 1), degrees=0.0)}[axis]
    return rr.Cylinders3D(lengths=[length], radii=[radius], rotation_axis_angles=[turn],
                          colors=COLOURS[kind], labels=[name], show_labels=False)


def _spoke(axis: int, size: tuple[float, float]) -> rr.LineStrips3D:
    """A radius on both faces of the rim, so that its spin shows."""
    radius, length = size
    radial = np.zeros(3)
    radial[(axis + 1) % 3] = radius
    strips = []
    for face in (-0.5, 0.5):
        offset = np.zeros(3)
        offset[axis] = face * length * 1.02
        strips.append([offset, offset + radial])
    return rr.LineStrips3D(strips, colors=(40, 40, 40), radii=0.01)


def rim_display_positions(run: Run, rim: str, exaggeration: float) -> np.ndarray:
    """Rim positions with the rim-to-hub displacement exaggerated (see module docstring)."""
    hub = names.wheel_body_names(names.wheel_of_body(rim))[0]
    p_rim = run[f"body.{rim}.position"]
    if f"body.{hub}.position" not in run.data:
        return p_rim
    p_hub, R_hub = run[f"body.{hub}.position"], run[f"body.{hub}.rotation"]
    d = np.einsum("nji,nj->ni", R_hub, p_rim - p_hub)  # in the hub frame
    d_show = d[0] + exaggeration * (d - d[0])
    return p_hub + np.einsum("nij,nj->ni", R_hub, d_show)


def log_bodies(rec: rr.RecordingStream, run: Run, indexes: list,
               exaggeration: float) -> dict[str, np.ndarray]:
    """Transforms and geometry of the rigid bodies; returns the wheels' global axle axes."""
    axes: dict[str, np.ndarray] = {}
    half_sizes, cylinders = geometry(run)
    for name in run.names:
        kind = _kind(run, name)
        if kind == "axle" or f"body.{name}.position" not in run.data:
            continue  # axles are drawn as deformed centre lines
        R = run[f"body.{name}.rotation"]
        pos = run[f"body.{name}.position"]
        path = f"world/bodies/{name}"
        if kind in cylinders:
            axis = spin_axis_index(run, name)
            rec.log(path, _cylinder(name, kind, axis, cylinders[kind]), static=True)
            if kind == "rim":
                axes[names.wheel_of_body(name)] = R[:, :, axis]
                pos = rim_display_positions(run, name, exaggeration)
                rec.log(f"{path}/spoke", _spoke(axis, cylinders["rim"]), static=True)
        else:
            half = half_sizes.get(kind, (0.1, 0.1, 0.1))
            fill = "MajorWireframe" if kind == "carbody" else "Solid"
            rec.log(path, rr.Boxes3D(half_sizes=[half], colors=COLOURS.get(kind, (200, 200, 200)),
                                     fill_mode=fill, labels=[name], show_labels=False),
                    static=True)
        quat = Rotation.from_matrix(R).as_quat()  # (x, y, z, w), Rerun's order
        rec.send_columns(path, indexes=indexes,
                         columns=rr.Transform3D.columns(translation=pos, quaternion=quat))
    return axes


def exaggerated_centreline(points: np.ndarray, exaggeration: float) -> np.ndarray:
    """Centre lines (N, M, 3) with their deviation from the end-point chord scaled."""
    u = np.linspace(0.0, 1.0, points.shape[1])[None, :, None]
    chord = points[:, :1] + u * (points[:, -1:] - points[:, :1])
    return chord + exaggeration * (points - chord)


def log_axles(rec: rr.RecordingStream, run: Run, indexes: list, exaggeration: float) -> None:
    for axle in run.axles:
        key = f"axle.{axle}.centreline"
        if key not in run.data:
            continue
        pts = exaggerated_centreline(run[key], exaggeration)
        n = pts.shape[0]
        rec.log(f"world/axles/{axle}", rr.LineStrips3D.from_fields(
            colors=COLOURS["axle"], radii=0.03), static=True)
        rec.send_columns(f"world/axles/{axle}", indexes=indexes,
                         columns=rr.LineStrips3D.columns(strips=pts).partition(np.ones(n, int)))


# ---- contacts -----------------------------------------------------------------------------
def contact_frame_vectors(run: Run, wheel: str, axle_axis: np.ndarray | None,
                          track=None) -> tuple[np.ndarray, np.ndarray]:
    """Global e_x, e_y (N, K, 3) of each contact slot's frame (module docstring)."""
    n = run[f"contact.{wheel}.normal"]
    centre_key = _wheel_centre_key(run, wheel)
    if track is not None and centre_key in run.data:
        psi = np.array([track.project(float(x), float(y))[2]
                        for x, y in run[centre_key][:, :2].tolist()])
        tangent = np.c_[np.cos(psi), np.sin(psi), np.zeros_like(psi)][:, None, :]
        ex = tangent - np.sum(tangent * n, axis=2, keepdims=True) * n
    else:
        if axle_axis is None:
            axle_axis = np.broadcast_to(_axle_direction(run, wheel), (n.shape[0], 3))
        ex = np.cross(axle_axis[:, None, :], n)
    ex = ex / np.maximum(np.linalg.norm(ex, axis=2, keepdims=True), 1e-12)
    return ex, np.cross(n, ex)


def log_contacts(rec: rr.RecordingStream, run: Run, indexes: list,
                 axes: dict[str, np.ndarray]) -> None:
    """Contact points and normal / tangential force arrows of every wheel."""
    track = track_of(run)
    for wheel in run.wheels:
        key = f"contact.{wheel}"
        if f"{key}.position" not in run.data:
            continue
        active = np.asarray(run[f"{key}.active"], dtype=bool)
        lengths = active.sum(axis=1)
        pos = run[f"{key}.position"][active]
        normal = (run[f"{key}.normal"] * run[f"{key}.normal_force"][..., None])[active]
        ex, ey = contact_frame_vectors(run, wheel, axes.get(wheel), track)
        F = run[f"{key}.creep_force"]
        tangential = (F[..., 0, None] * ex + F[..., 1, None] * ey)[active]
        path = f"world/contacts/{wheel}"
        rec.log(f"{path}/points", rr.Points3D.from_fields(colors=COLOURS["point"], radii=0.03),
                static=True)
        rec.send_columns(f"{path}/points", indexes=indexes,
                         columns=rr.Points3D.columns(positions=pos).partition(lengths))
        for name, vec, colour in (("normal_force", normal, "normal"),
                                  ("creep_force", tangential, "creep")):
            rec.log(f"{path}/{name}", rr.Arrows3D.from_fields(colors=COLOURS[colour],
                                                              radii=ARROW_RADIUS), static=True)
            rec.send_columns(f"{path}/{name}", indexes=indexes, columns=rr.Arrows3D.columns(
                origins=pos, vectors=FORCE_SCALE * vec).partition(lengths))

