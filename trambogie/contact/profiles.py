"""Wheel and rail cross-section profiles: reading, smooth representation, built-in tram pair.

Profile frame (see :mod:`trambogie.contact` for the whole package): a profile is a curve
(y, z) in metres with y positive towards the FIELD side (away from the track centre) and z
positive UP.  The same frame serves the left and the right wheel/rail; the mirror to the
track frame is done once, in :mod:`trambogie.contact.wheel`.

- Rail: origin at the top of the rail head (z = 0 is the highest point of the running
  head), the gauge face on the negative-y side.  The profile is used as it stands: an
  inclination (1:40 or 0) is part of the profile points, never added here.
- Wheel: origin at the profile reference point (on the tape circle, radius = nominal
  radius r0), the flange on the negative-y side, the flange back at the most negative y.
  The rolling radius at y is r(y) = r0 - z(y) (the flange tip has z < 0).

Both profiles must be graphs over y (y strictly increasing along the curve): every face,
also a flange back or a guard lip, must be inclined, however steeply.  This is what lets
the contact search measure gaps vertically (:mod:`trambogie.contact.geometry`).

Smooth representation: cubic splines y(s), z(s) in the chord-length parameter s, either
interpolating (``smoothing=0``) or the penalised smoothing spline of
:func:`scipy.interpolate.make_smoothing_spline` (``smoothing`` = its λ in m^3).  The slope
angle and the signed curvature

    kappa = (y' z'' - z' y'') / (y'^2 + z'^2)^(3/2)      (> 0: curve turns left, concave up)

come from the spline derivatives.

SIMPACK files (.prw wheel, .prr rail), as documented with CONTACT (E.A.H. Vollebregt,
github.com/eve70a/CONTACT, user guide: profile files): blocks ``header.begin/end`` (``type``
0 rail, 1 wheel) and ``spline.begin/end`` with ``units.len.f`` (file units per metre),
``shift.y``, ``shift.z``, ``rotate`` (about x, in ``units.ang.f`` per rad), ``bound.*``
(active when min < max), ``mirror.y``, ``mirror.z``, ``inversion`` and the table
``point.begin`` ... ``point.end`` of y, z (and an optional weight).  The file's own frame
has z DOWN and, after its mirror flags are applied, y towards the field side with the
flange (gauge face) at negative y.  Processing follows the numbered order of the SIMPACK
header: shift, rotate, bounds, mirror, inversion, unit factor; then z is flipped to point
up and the points are sorted by y (inversion only changes the order).  ``point.dist.min``
and ``approx.smooth`` are read but not applied (smoothing is this module's own option).

Plain y-z text files: two (or three) numbers a line in millimetres, ``#``/``!``/``%``
comments, already in the profile frame above unless ``z_down``/``mirror_y`` are given.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
from scipy.interpolate import CubicSpline, make_smoothing_spline

from trambogie import resources
from trambogie.params import ParameterError

Kind = Literal["wheel", "rail"]

MIN_POINTS = 4


@dataclass(frozen=True, eq=False)
class Profile:
    """A wheel or rail profile in the profile frame (m, y to the field side, z up).

    Parameters
    ----------
    y, z : profile points [m], y strictly increasing.
    kind : "wheel" or "rail".
    name : label used in messages and outputs.
    smoothing : λ of the smoothing spline [m^3]; 0 interpolates the points.
    flange_back : wheel only: profile y of the flange back face [m] (the face whose
        distance from the other wheel's is the back-to-back distance); default: the
        smallest y of the points.
    """

    y: np.ndarray
    z: np.ndarray
    kind: Kind
    name: str = "profile"
    smoothing: float = 0.0
    flange_back: float | None = None
    _splines: tuple = field(init=False, repr=False)

    def __post_init__(self) -> None:
        y = np.asarray(self.y, dtype=float)
        z = np.asarray(self.z, dtype=float)
        _check_points(y, z, self.name)
        if self.kind not in ("wheel", "rail"):
            raise ParameterError(f"{self.name}: kind must be 'wheel' or 'rail', got {self.kind!r}")
        object.__setattr__(self, "y", y)
        object.__setattr__(self, "z", z)
        if self.kind == "wheel" and self.flange_back is None:
            object.__setattr__(self, "flange_back", float(y[0]))
        s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(y), np.diff(z)))])
        if self.smoothing > 0.0:
            sy = make_smoothing_spline(s, y, lam=self.smoothing)
            sz = make_smoothing_spline(s, z, lam=self.smoothing)
        else:
            sy, sz = CubicSpline(s, y), CubicSpline(s, z)
        object.__setattr__(self, "_splines", (s[-1], sy, sz))

    @property
    def length(self) -> float:
        """Chord length of the curve [m]."""
        return float(self._splines[0])

    def evaluate(self, s: np.ndarray) -> dict[str, np.ndarray]:
        """Points, slope dz/dy, slope angle [rad] and signed curvature [1/m] at parameters s."""
        _, sy, sz = self._splines
        s = np.asarray(s, dtype=float)
        y1, z1 = sy(s, 1), sz(s, 1)
        y2, z2 = sy(s, 2), sz(s, 2)
        speed2 = y1 * y1 + z1 * z1
        return {
            "y": sy(s), "z": sz(s),
            "slope": z1 / y1,
            "angle": np.arctan2(z1, y1),
            "curvature": (y1 * z2 - z1 * y2) / speed2**1.5,
        }

    def sample(self, step: float) -> dict[str, np.ndarray]:
        """Evaluate at chord-length spacing of at most ``step`` [m] (ends included)."""
        n = max(int(math.ceil(self.length / step)), 2) + 1
        out = self.evaluate(np.linspace(0.0, self.length, n))
        if np.any(np.diff(out["y"]) <= 0.0):
            bad = float(out["y"][1:][np.diff(out["y"]) <= 0.0][0])
            raise ParameterError(
                f"{self.name}: the smooth profile folds back near y = {bad * 1e3:.3f} mm "
                "(not a graph over y); reduce the smoothing or check the points")
        return out

    def mirrored(self) -> Profile:
        """The profile reflected about its z axis (y -> -y), e.g. to swap the field side."""
        return Profile(-self.y[::-1], self.z[::-1], self.kind, self.name + " (mirrored)",
                       self.smoothing,
                       None if self.flange_back is None else -float(self.y[-1]))


def _check_points(y: np.ndarray, z: np.ndarray, name: str, lines: list[int] | None = None) -> None:
    if y.ndim != 1 or y.shape != z.shape:
        raise ParameterError(f"{name}: y and z must be 1-D arrays of equal length")
    if y.size < MIN_POINTS:
        raise ParameterError(f"{name}: at least {MIN_POINTS} profile points needed, got {y.size}")
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
        raise ParameterError(f"{name}: profile points must be finite")
    bad = np.nonzero(np.diff(y) <= 0.0)[0]
    if bad.size:
        i = int(bad[0]) + 1
        where = f"line {lines[i]}" if lines else f"point {i}"
        raise ParameterError(
            f"{name}: {where}: y = {y[i] * 1e3:.6g} mm does not increase along the profile "
            "(profiles must be graphs over y; a vertical or overhanging face is not supported)")


# --------------------------------------------------------------------------------------
# Reading files
# --------------------------------------------------------------------------------------

_KEY_RE = re.compile(r"^\s*([A-Za-z][\w.]*)\s*=\s*(.*?)\s*$")
_SIMPACK_KEYS = {
    "units.len.f": 1.0, "units.ang.f": 1.0, "shift.y": 0.0, "shift.z": 0.0, "rotate": 0.0,
    "bound.y.min": 1.0, "bound.y.max": 0.0, "bound.z.min": 1.0, "bound.z.max": 0.0,
    "mirror.y": 0.0, "mirror.z": 0.0, "inversion": 0.0, "type": -1.0,
}


def _strip_comment(line: str) -> str:
    """Remove a ``!`` comment (SIMPACK) outside quotes."""
    out, quoted = [], False
    for ch in line:
        if ch == "'":
            quoted = not quoted
        if ch == "!" and not quoted:
            break
        out.append(ch)
    return "".join(out).strip()


def _parse_point(text: str, path: Path, lineno: int) -> tuple[float, float]:
    parts = text.replace(",", " ").split()
    if len(parts) not in (2, 3):
        raise ParameterError(f"{path}: line {lineno}: expected 'y z [weight]', got {text!r}")
    try:
        y, z = float(parts[0]), float(parts[1])
    except ValueError:
        raise ParameterError(f"{path}: line {lineno}: not a number in {text!r}") from None
    if not (math.isfinite(y) and math.isfinite(z)):
        raise ParameterError(f"{path}: line {lineno}: non-finite value in {text!r}")
    return y, z


def _commented_point(raw: str) -> tuple[float, float] | None:
    """(y, z) of a point line that is commented out (``! y z``), else None."""
    text = raw.strip()
    if not text.startswith("!"):
        return None
    parts = text[1:].replace(",", " ").split()
    if len(parts) not in (2, 3):
        return None
    try:
        y, z = float(parts[0]), float(parts[1])
    except ValueError:
        return None
    return (y, z) if math.isfinite(y) and math.isfinite(z) else None


def _read_simpack_blocks(path: Path,
                         commented: list | None = None) -> tuple[dict[str, float], list, list[int]]:
    """Keys (as floats) and the raw points with their line numbers; the points commented
    out inside the point table are appended to ``commented`` if given."""
    keys = dict(_SIMPACK_KEYS)
    points: list[tuple[float, float]] = []
    lines: list[int] = []
    in_points = False
    seen_end = False
    block = ""
    text = path.read_text(encoding="utf-8", errors="replace").splitlines()
    for lineno, raw in enumerate(text, start=1):
        line = _strip_comment(raw)
        if not line:
            point = _commented_point(raw) if in_points and commented is not None else None
            if point is not None:
                commented.append(point)
            continue
        low = line.lower()
        if low == "point.begin":
            if in_points or points:
                raise ParameterError(f"{path}: line {lineno}: second point.begin")
            in_points = True
        elif low == "point.end":
            if not in_points:
                raise ParameterError(f"{path}: line {lineno}: point.end without point.begin")
            in_points, seen_end = False, True
        elif in_points:
            points.append(_parse_point(line, path, lineno))
            lines.append(lineno)
        elif low.endswith(".begin") or low.endswith(".end"):
            block = low.rsplit(".", 1)[0] if low.endswith(".begin") else ""
        else:
            m = _KEY_RE.match(line)
            if not m:
                raise ParameterError(f"{path}: line {lineno}: cannot read {line!r}")
            key, value = m.group(1).lower(), m.group(2)
            if key == "type" and block != "header":
                continue  # spline.type is the original data file's type, not wheel/rail
            if key in keys:
                try:
                    keys[key] = float(value)
                except ValueError:
                    raise ParameterError(
                        f"{path}: line {lineno}: {key} must be a number, got {value!r}") from None
    if in_points or not seen_end:
        raise ParameterError(f"{path}: no complete point.begin ... point.end table")
    return keys, points, lines


def read_simpack(path: str | Path, smoothing: float = 0.0,
                 flange_back: float | None = None) -> Profile:
    """Read a SIMPACK .prw (wheel) or .prr (rail) profile file.

    Parameters
    ----------
    path : file name.
    smoothing : smoothing-spline λ [m^3], 0 to interpolate.
    flange_back : wheel only, profile y of the flange back face [m]; default: the smallest
        y of the points.

    Returns
    -------
    Profile in the profile frame (m, y to the field side, z up).
    """
    path = Path(path)
    _require_file(path)
    keys, pts, lines = _read_simpack_blocks(path)
    kind_code = int(keys["type"])
    if kind_code not in (0, 1):
        kind_code = 1 if path.suffix.lower() == ".prw" else 0
    kind: Kind = "wheel" if kind_code == 1 else "rail"
    if keys["units.len.f"] <= 0.0:
        raise ParameterError(f"{path}: units.len.f must be > 0, got {keys['units.len.f']}")
    if len(pts) < MIN_POINTS:
        raise ParameterError(f"{path}: at least {MIN_POINTS} points needed, got {len(pts)}")
    y, z, idx = _simpack_transform(keys, np.array(pts, dtype=float), np.array(lines))
    return _as_graph(y, z, idx, kind, path, smoothing, flange_back,
                     f"the file declares units.len.f = {keys['units.len.f']:g} file units per "
                     "metre: 1000 for mm, 1 for m")


def _simpack_transform(keys: dict[str, float], yz: np.ndarray,
                       lines: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """SIMPACK's processing (module docstring: shift, rotate, bounds, mirror, inversion,
    unit factor; z flipped to point up) of file points (n, 2) with their line numbers."""
    y = yz[:, 0] + keys["shift.y"]
    z = yz[:, 1] + keys["shift.z"]
    angle = keys["rotate"] / keys["units.ang.f"]
    if angle != 0.0:
        c, s = math.cos(angle), math.sin(angle)
        y, z = c * y - s * z, s * y + c * z
    keep = np.ones(y.size, dtype=bool)
    if keys["bound.y.min"] < keys["bound.y.max"]:
        keep &= (y >= keys["bound.y.min"]) & (y <= keys["bound.y.max"])
    if keys["bound.z.min"] < keys["bound.z.max"]:
        keep &= (z >= keys["bound.z.min"]) & (z <= keys["bound.z.max"])
    y, z, lines = y[keep], z[keep], lines[keep]
    if keys["mirror.y"] == 1.0:
        y = -y
    if keys["mirror.z"] == 1.0:
        z = -z
    if keys["inversion"] == 1.0:
        y, z, lines = y[::-1], z[::-1], lines[::-1]
    return y / keys["units.len.f"], -z / keys["units.len.f"], lines  # file z is down


def commented_points(path: str | Path) -> np.ndarray:
    """Points (k, 2) [m], profile frame, that a SIMPACK file's point table holds commented
    out (``! y z`` lines between point.begin and point.end), e.g. the back face of the
    Manchester benchmark's S1002 at y = -70 mm; empty for other files.  A wheel read from
    the file takes its flange back at its first real point unless told otherwise."""
    path = resources.locate("profiles", path)
    if path.suffix.lower() not in (".prw", ".prr") or not path.is_file():
        return np.empty((0, 2))
    found: list = []
    keys, _, _ = _read_simpack_blocks(path, found)
    if not found or keys["units.len.f"] <= 0.0:
        return np.empty((0, 2))
    y, z, _ = _simpack_transform(keys, np.array(found, dtype=float), np.arange(len(found)))
    return np.column_stack([y, z])


# Lateral extent of a wheel or rail profile: 60 ... 160 mm in practice; outside this range
# the file's length unit is wrong (metres read as millimetres or the reverse, a factor 1000)
PROFILE_WIDTH = (0.01, 0.5)  # m


def _check_size(y: np.ndarray, z: np.ndarray, path: Path, unit_hint: str) -> None:
    """Refuse a profile whose size says that its length unit was misread."""
    width, height = float(np.ptp(y)), float(np.ptp(z))
    lo, hi = PROFILE_WIDTH
    if lo <= width <= hi:
        return
    guess = ("metres read as millimetres" if width < lo else "millimetres read as metres")
    raise ParameterError(
        f"{path}: the profile spans {width * 1e3:.4g} mm laterally and {height * 1e3:.4g} mm "
        f"vertically, outside the {lo * 1e3:g} ... {hi * 1e3:g} mm of a wheel or rail "
        f"profile: its coordinates look like {guess} ({unit_hint})")


def _as_graph(y: np.ndarray, z: np.ndarray, lines: np.ndarray, kind: Kind, path: Path,
              smoothing: float, flange_back: float | None, unit_hint: str = "") -> Profile:
    """Order the points by increasing y (reject folds), check the size, build the Profile."""
    if y.size >= 2 and y[-1] < y[0]:
        y, z, lines = y[::-1], z[::-1], lines[::-1]
    _check_points(y, z, str(path), [int(v) for v in lines])
    _check_size(y, z, path, unit_hint)
    return Profile(y, z, kind, path.name, smoothing, flange_back)


def _require_file(path: Path) -> None:
    if path.is_dir():
        raise ParameterError(f"{path}: is a directory, expected a profile file")
    if not path.is_file():
        raise ParameterError(f"{path}: file not found")


def _read_text(path: Path) -> str:
    """The file's text; a binary or non-UTF-8 file is a ParameterError naming it."""
    try:
        return path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise ParameterError(f"{path}: not a text profile file (bytes that are not "
                             "UTF-8)") from None
    except OSError as exc:
        raise ParameterError(f"{path}: cannot read: {exc.strerror or exc}") from None


def read_yz(path: str | Path, kind: Kind, z_down: bool = False, mirror_y: bool = False,
            scale: float = 1e-3, smoothing: float = 0.0,
            flange_back: float | None = None) -> Profile:
    """Read a plain two-column y z text file (default millimetres, profile frame).

    Parameters
    ----------
    path : file name.
    kind : "wheel" or "rail".
    z_down : the file's z points down (as in SIMPACK/CONTACT); flipped on reading.
    mirror_y : the file's y points to the track centre; mirrored on reading.
    scale : metres per file unit (1e-3 for mm).
    smoothing, flange_back : see :class:`Profile`.
    """
    path = Path(path)
    _require_file(path)
    pts, lines = [], []
    for lineno, raw in enumerate(_read_text(path).splitlines(), start=1):
        line = re.split(r"[#!%]", raw, maxsplit=1)[0].strip()
        if line:
            pts.append(_parse_point(line, path, lineno))
            lines.append(lineno)
    if len(pts) < MIN_POINTS:
        raise ParameterError(f"{path}: at least {MIN_POINTS} points needed, got {len(pts)}")
    yz = np.array(pts) * scale
    y = -yz[:, 0] if mirror_y else yz[:, 0]
    z = -yz[:, 1] if z_down else yz[:, 1]
    return _as_graph(y, z, np.array(lines), kind, path, smoothing, flange_back,
                     f"y-z text files are read with {scale:g} m per file unit (millimetres)")


def read_profile(path: str | Path, kind: Kind | None = None, **options) -> Profile:
    """Read a profile by extension: .prw/.prr SIMPACK, anything else plain y-z text.

    ``path`` may also be the file name of a shipped profile (``MBench_S1002_v3.prw``;
    :mod:`trambogie.resources`).  ``kind`` is required for y-z files; for SIMPACK files it
    is checked against the header.
    """
    path = resources.locate("profiles", path)
    if path.suffix.lower() in (".prw", ".prr"):
        prof = read_simpack(path, **options)
        if kind is not None and prof.kind != kind:
            raise ParameterError(f"{path}: expected a {kind} profile, the file holds a {prof.kind}")
        return prof
    if kind is None:
        raise ParameterError(f"{path}: say whether it is a wheel or a rail profile")
    return read_yz(path, kind, **options)


def write_simpack(profile: Profile, path: str | Path, comment: str = "") -> None:
    """Write a profile as a SIMPACK file in mm (z down, no mirroring, ascending y)."""
    code = 1 if profile.kind == "wheel" else 0
    lines = [
        "! SIMPACK rail-wheel profile written by trambogie.contact.profiles.write_simpack",
        f"! {comment}" if comment else "!",
        "  header.begin",
        "    version = 1",
        f"    type = {code}   ! 0=rail profile, 1=wheel profile",
        "  header.end",
        "  spline.begin",
        f"    comment = '{profile.name}'",
        "    mirror.y = 0",
        "    mirror.z = 0",
        "    inversion = 0",
        "    units.len.f = +1.0e+03   ! mm",
        "    units.ang.f = +1.0e+00",
        "    point.begin",
    ]
    lines += [f"      {y * 1e3:+.9e}  {-z * 1e3:+.9e}"
              for y, z in zip(profile.y, profile.z, strict=True)]
    lines += ["    point.end", "  spline.end", ""]
    Path(path).write_text("\n".join(lines), encoding="utf-8")


# --------------------------------------------------------------------------------------
# Profiles built from lines and arcs
# --------------------------------------------------------------------------------------

def fillet_polyline(vertices: list[tuple[float, float]], radii: list[float],
                    step: float = 1e-4) -> tuple[np.ndarray, np.ndarray]:
    """Points of a polyline whose interior corners are rounded by tangent circular arcs.

    Parameters
    ----------
    vertices : (y, z) corners [m], y increasing.
    radii : fillet radius at each interior vertex [m] (len(vertices) - 2 values; 0 = sharp).
    step : point spacing along lines and arcs [m].

    Returns
    -------
    y, z : points of the G1-continuous curve made of straight lines and arcs.
    """
    v = np.asarray(vertices, dtype=float)
    if len(radii) != len(v) - 2:
        raise ValueError("one radius per interior vertex")
    pieces = [v[:1]]
    start = v[0]
    for i in range(1, len(v) - 1):
        d_in = v[i] - v[i - 1]
        d_out = v[i + 1] - v[i]
        d_in, d_out = d_in / np.linalg.norm(d_in), d_out / np.linalg.norm(d_out)
        turn = math.atan2(d_in[0] * d_out[1] - d_in[1] * d_out[0], float(d_in @ d_out))
        r = radii[i - 1]
        t = r * math.tan(abs(turn) / 2.0)
        p_in, p_out = v[i] - t * d_in, v[i] + t * d_out
        if float((p_in - start) @ d_in) < 0.0 or t > np.linalg.norm(v[i + 1] - v[i]):
            raise ValueError(f"fillet at vertex {i} does not fit between its neighbours")
        pieces.append(_line(start, p_in, step))
        if r > 0.0 and turn != 0.0:
            normal = np.array([-d_in[1], d_in[0]]) * math.copysign(1.0, turn)
            centre = p_in + r * normal
            a0 = math.atan2(p_in[1] - centre[1], p_in[0] - centre[0])
            n = max(int(abs(turn) * r / step), 2)
            ang = a0 + np.linspace(0.0, turn, n + 1)[1:]
            pieces.append(np.column_stack([centre[0] + r * np.cos(ang),
                                           centre[1] + r * np.sin(ang)]))
        start = p_out
    pieces.append(_line(start, v[-1], step))
    pts = np.vstack(pieces)
    keep = np.concatenate([[True], np.hypot(*np.diff(pts, axis=0).T) > 1e-9])
    return pts[keep, 0], pts[keep, 1]


def _line(p0: np.ndarray, p1: np.ndarray, step: float) -> np.ndarray:
    n = max(int(np.linalg.norm(p1 - p0) / step), 1)
    return p0 + np.outer(np.linspace(0.0, 1.0, n + 1)[1:], p1 - p0)


# Generic tram wheel (profile frame, mm).  Not a standard profile: a plausible low-floor
# tram wheel for grooved rail, sized so that its flange fits the groove of GROOVED_RAIL.
# Typical tram values (VDV/BOStrab practice): flange height 20 mm, flange thickness about
# 15-20 mm, flange angle 70 deg, 1:40 tread, wheel width about 100 mm.  The exact
# vertices below are this project's choice (approximation, no drawing copied).
TRAM_WHEEL_VERTICES_MM = [
    (-55.0, 8.0),      # top of the flange back face (back-to-back reference, y = -55 mm)
    (-47.5, -20.0),    # flange back face, 75 deg, meets the flange tip
    (-41.5, -20.0),    # flat flange tip, 20 mm below the tape circle
    (-34.535, -0.863),  # flange face at 70 deg (tan 70 = 2.747) meets the 1:40 tread line
    (45.0, 1.125),     # 1:40 tread to the field-side edge (z = y / 40)
]
TRAM_WHEEL_RADII_MM = [3.0, 4.0, 12.0]  # flange-back/tip, tip/flange-face, throat fillets

# Generic grooved rail resembling 60R1 (Ri60N), profile frame, mm, 0 inclination (rails in
# paved street track are laid vertically; the running surface has its own crown).
# Published 60R1 values used: groove width about 36 mm at the top, groove depth 47 mm,
# gauge-corner radius 13 mm, head (running) width about 55-60 mm, total head width about
# 113 mm.  Crown radius 300 mm, lip height (3 mm below the running surface), face angles
# and the smaller fillets are approximations chosen here.  Heights are relative to the
# crown vertex; the R 300 crown arc lies 0.375 mm below it and the profile is re-zeroed at
# its top, so the guard lip ends 2.63 mm and the groove bottom 46.6 mm below the top.
GROOVED_RAIL_VERTICES_MM = [
    (-85.0, -3.0),     # guard lip top (3 mm below the top of the running head)
    (-62.0, -3.0),     # guard lip corner
    (-58.0, -47.0),    # guard lip face (about 85 deg) down to the groove bottom, 47 mm deep
    (-33.5, -47.0),    # groove bottom
    (-27.0, -1.35),    # gauge face (about 82 deg) up to the gauge corner
    (0.0, 0.0),        # 1:20 flank to the crown vertex
    (35.0, -1.75),     # 1:20 flank to the field corner
    (37.0, -30.0),     # field face
]
GROOVED_RAIL_RADII_MM = [4.0, 8.0, 10.0, 13.0, 300.0, 8.0]


def _built(vertices_mm, radii_mm, kind: Kind, name: str, flange_back: float | None) -> Profile:
    y, z = fillet_polyline([(a * 1e-3, b * 1e-3) for a, b in vertices_mm],
                           [r * 1e-3 for r in radii_mm], step=2e-4)
    if kind == "rail":
        z = z - z.max()  # origin at the top of the head
    return Profile(y, z, kind, name, 0.0, flange_back)


def tram_wheel() -> Profile:
    """Built-in generic tram wheel (flange, flange back), see TRAM_WHEEL_VERTICES_MM."""
    return _built(TRAM_WHEEL_VERTICES_MM, TRAM_WHEEL_RADII_MM, "wheel", "generic tram wheel",
                  TRAM_WHEEL_VERTICES_MM[0][0] * 1e-3)


def grooved_rail() -> Profile:
    """Built-in generic grooved rail resembling 60R1/Ri60N, see GROOVED_RAIL_VERTICES_MM."""
    return _built(GROOVED_RAIL_VERTICES_MM, GROOVED_RAIL_RADII_MM, "rail",
                  "generic grooved rail (60R1-like)", None)


BUILTIN_PROFILES = {"builtin:tram-wheel": tram_wheel, "builtin:grooved-rail": grooved_rail}


def load_profile(spec: str | Path, kind: Kind, base: Path | None = None,
                 smoothing: float = 0.0, z_down: bool = False,
                 mirror_y: bool = False, **options) -> Profile:
    """A profile named in a scenario or on the command line: a built-in
    (:data:`BUILTIN_PROFILES`), a SIMPACK file, a y-z text file (millimetres, profile frame
    unless ``z_down`` / ``mirror_y``) or a shipped profile's name; relative paths against
    ``base``.  ``kind`` ("wheel" or "rail") is checked; ``options`` go to
    :func:`read_profile` (e.g. ``flange_back``)."""
    name = str(spec)
    if name in BUILTIN_PROFILES:
        prof = BUILTIN_PROFILES[name]()
        if prof.kind != kind:
            raise ParameterError(f"{name} is a {prof.kind} profile, not a {kind} profile")
        return prof
    if name.startswith("builtin:"):
        raise ParameterError(f"{name}: no such built-in profile (built-ins: "
                             f"{', '.join(BUILTIN_PROFILES)})")
    path = resources.find("profiles", name, base)
    if path.suffix.lower() not in (".prw", ".prr"):
        options.update(z_down=z_down, mirror_y=mirror_y)
    return read_profile(path, kind, smoothing=smoothing, **options)
