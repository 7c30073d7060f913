"""``trambogie contact table``: contact points of a rigid wheelset over lateral shifts.

The wheelset rests on both rails (height and roll solved at each shift, optional yaw
proportional to the shift); every contact point of both wheels is listed, in the profile
frames of :mod:`trambogie.contact` (metres, y to the field side, z up, angles in rad).
Registered by ``trambogie.commands.contact`` through :func:`register_table`.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from trambogie.errors import UserError
from trambogie.commands.common import add_json_option, print_json, to_jsonable
import sys

from trambogie.contact.profiles import (
    BUILTIN_PROFILES,
    Profile,
    commented_points,
    load_profile,
)
from trambogie.contact.table import equivalent_conicity
from trambogie.contact.wheel import GAUGE_HEIGHT, Wheelset
from trambogie.outputs import writable_file
from trambogie.params import ParameterError

MAX_SHIFTS = 20001
BUILTIN = BUILTIN_PROFILES
CONTACT_KEYS = ("side", "slot", "y_rail", "z_rail", "y_wheel", "z_wheel", "contact_angle",
                "rolling_radius", "gap", "x", "A", "B")


def register_table(contact_subparsers) -> None:
    p = contact_subparsers.add_parser(
        "table", help="contact points of a wheelset over lateral shifts",
        description="Rigid wheelset resting on both rails at each lateral shift (positive to "
                    "the left): every contact point of both wheels, rolling radius "
                    "difference, flange contact onset and equivalent conicity.  Profile "
                    "files: SIMPACK .prw/.prr or y-z text (mm); built-ins: "
                    + ", ".join(BUILTIN) + ".")
    p.add_argument("--wheel", required=True, metavar="FILE", help="wheel profile")
    p.add_argument("--rail", required=True, metavar="FILE", help="rail profile")
    p.add_argument("--gauge", type=float, required=True, metavar="M", help="track gauge [m]")
    p.add_argument("--back-to-back", type=float, required=True, metavar="M",
                   help="distance between the wheels' back faces [m]")
    p.add_argument("--nominal-radius", type=float, required=True, metavar="M",
                   help="wheel radius at the wheel profile origin [m]")
    p.add_argument("--gauge-height", type=float, default=GAUGE_HEIGHT, metavar="M",
                   help=f"gauge measured this far below the top of the rail [m] ({GAUGE_HEIGHT})")
    p.add_argument("--flange-back", type=float, default=None, metavar="M",
                   help="wheel profile y [m] of the flange's back face, from which "
                        "--back-to-back is measured (default: the profile's first point, its "
                        "most negative y; a file whose real back face is commented out, such "
                        "as the shipped MBench_S1002_v3.prw at -70 mm, needs it: "
                        "--flange-back -0.070; a warning names such points)")
    p.add_argument("--shift-from", type=float, required=True, metavar="M")
    p.add_argument("--shift-to", type=float, required=True, metavar="M")
    p.add_argument("--shift-step", type=float, required=True, metavar="M")
    p.add_argument("--yaw-per-shift", type=float, default=0.0, metavar="RAD_PER_M",
                   help="wheelset yaw = this x shift [rad/m] (0)")
    p.add_argument("--max-gap", type=float, default=1e-5, metavar="M",
                   help="list local gap minima up to this gap [m] as contacts (1e-5)")
    p.add_argument("--conicity-amplitude", type=float, default=None, metavar="M",
                   help="also give the equivalent conicity at this amplitude [m]")
    p.add_argument("--out", metavar="FILE", default=None,
                   help="also write the result: .json (same layout) or .csv (one row per "
                        "contact)")
    add_json_option(p)
    p.set_defaults(func=run_table)


# plausible ranges of the geometry options (m); outside them the result is not a wheelset
GAUGE_RANGE = (0.3, 2.0)        # narrowest industrial gauges ... broad gauge 1.676 m
RADIUS_RANGE = (0.1, 1.0)       # wheel radius at the profile origin
GAUGE_HEIGHT_RANGE = (0.0, 0.05)  # gauge measured 14 mm below the top of the rail (EN 13848)


def _profile(name: str, kind: str, flange_back: float | None) -> Profile:
    options = {"flange_back": flange_back} if kind == "wheel" else {}
    try:
        return load_profile(name, kind, **options)
    except ParameterError as exc:
        raise UserError(f"--{kind}: {exc}") from None


def flange_back_warning(name: str, wheel: Profile) -> str | None:
    """The warning for a wheel file read without --flange-back whose point table holds
    commented-out points beyond its first point (a back face left out of the profile): the
    default flange back (the first point) is then probably not the back face."""
    if name in BUILTIN:
        return None
    beyond = [y for y, _ in commented_points(name) if y < wheel.flange_back - 1e-9]
    if not beyond:
        return None
    back = min(beyond)
    return (f"--wheel {name}: the flange back (from which --back-to-back is measured) is "
            f"taken at the profile's first point, y = {wheel.flange_back * 1e3:.3f} mm, but the "
            f"file's point table has commented-out points beyond it down to y = "
            f"{back * 1e3:.3f} mm; if that is the real back face, give --flange-back "
            f"{back:.4g}")


def _option(name: str) -> str:
    return "--" + name.replace("_", "-")


def _check(args) -> np.ndarray:
    """The shifts [m] of the table after checking every numeric option."""
    for option in ("gauge", "back_to_back", "nominal_radius", "shift_step", "shift_from",
                   "shift_to", "gauge_height", "max_gap", "yaw_per_shift", "flange_back",
                   "conicity_amplitude"):
        value = getattr(args, option)
        if value is not None and not math.isfinite(value):
            raise UserError(f"contact table: {_option(option)} must be a finite number, "
                            f"got {value!r}")
    for option, (lo, hi) in (("gauge", GAUGE_RANGE), ("nominal_radius", RADIUS_RANGE),
                             ("gauge_height", GAUGE_HEIGHT_RANGE)):
        value = getattr(args, option)
        if not lo <= value <= hi:
            raise UserError(f"contact table: {_option(option)} {value:g} m is outside "
                            f"{lo:g} ... {hi:g} m")
    for option in ("back_to_back", "shift_step"):
        if not getattr(args, option) > 0.0:
            raise UserError(f"contact table: {_option(option)} must be > 0, "
                            f"got {getattr(args, option)!r}")
    if not args.back_to_back < args.gauge:
        raise UserError(f"contact table: --back-to-back {args.back_to_back:g} m must be smaller "
                        f"than --gauge {args.gauge:g} m (the flanges run inside the rails)")
    if not args.max_gap >= 0.0:
        raise UserError("contact table: --max-gap must be >= 0")
    if not args.shift_to >= args.shift_from:
        raise UserError("contact table: --shift-to must be >= --shift-from")
    n = int(math.floor((args.shift_to - args.shift_from) / args.shift_step + 1e-9)) + 1
    if n > MAX_SHIFTS:
        raise UserError(f"contact table: {n} shifts requested, at most {MAX_SHIFTS}; raise "
                        "--shift-step or narrow --shift-from/--shift-to")
    if args.conicity_amplitude is not None and not args.conicity_amplitude > 0.0:
        raise UserError(f"contact table: --conicity-amplitude must be > 0 m, got "
                        f"{args.conicity_amplitude!r}")
    return args.shift_from + args.shift_step * np.arange(n)


def _check_wheelset(ws: Wheelset, args) -> None:
    """The centred wheelset must run on both treads: a back-to-back distance or gauge that
    puts a wheel on its flange or flange back at zero shift is not a wheelset on a track."""
    try:
        centred = ws.contacts(0.0, 0.0, args.max_gap)
    except ParameterError as exc:
        raise UserError(f"contact table: --gauge {args.gauge:g} m, --back-to-back "
                        f"{args.back_to_back:g} m: {exc}") from None
    for side in ("left", "right"):
        slots = sorted({c["slot"] for c in centred["contacts"] if c["side"] == side})
        if "tread" not in slots:
            where = " and ".join(slots) if slots else "no contact at all"
            raise UserError(
                f"contact table: with --gauge {args.gauge:g} m and --back-to-back "
                f"{args.back_to_back:g} m the centred wheelset's {side} wheel touches its rail "
                f"on the {where}, not on the tread: the wheels do not fit the track (check "
                "--back-to-back, --gauge and --flange-back)")


def _check_rows(rows: list[dict]) -> None:
    """Every shift must leave both wheels on their rails."""
    for r in rows:
        sides = {c["side"] for c in r["contacts"]}
        missing = [s for s in ("left", "right") if s not in sides]
        if missing or not math.isfinite(r["rolling_radius_difference"]):
            raise UserError(
                f"contact table: at shift {r['shift'] * 1e3:+.4g} mm the {missing[0] if missing else 'one'} "
                "wheel has no contact with its rail within --max-gap (the wheelset is off the "
                "rail head); keep the shifts within the flangeway, e.g. +-10 mm")


def compute_table(args) -> dict:
    """The result dictionary of ``trambogie contact table`` (also for use from Python)."""
    shifts = _check(args)
    wheel = _profile(args.wheel, "wheel", args.flange_back)
    rail = _profile(args.rail, "rail", None)
    warning = None if args.flange_back is not None else flange_back_warning(args.wheel, wheel)
    if warning:
        print(f"trambogie: warning: {warning}", file=sys.stderr)
    ws = Wheelset(wheel, rail, args.nominal_radius, args.gauge, back_to_back=args.back_to_back,
                  gauge_height=args.gauge_height)
    _check_wheelset(ws, args)
    rows = []
    for shift in shifts:
        res = ws.contacts(float(shift), args.yaw_per_shift * float(shift), args.max_gap)
        res["contacts"] = [{k: c[k] for k in CONTACT_KEYS} for c in res["contacts"]]
        rows.append(res)
    _check_rows(rows)
    out = {
        "wheel": wheel.name, "rail": rail.name,
        "gauge": args.gauge, "back_to_back": args.back_to_back,
        "nominal_radius": args.nominal_radius, "gauge_height": args.gauge_height,
        "flange_back": wheel.flange_back,
        "flange_back_source": ("--flange-back" if args.flange_back is not None
                               else "first profile point"),
        "warnings": [warning] if warning else [],
        "yaw_per_shift": args.yaw_per_shift,
        "wheel_offset": ws.offset, "rail_offset": ws.left.rail_offset,
        "shifts": rows,
    }
    try:
        out["flange_contact_onset"] = ws.flange_contact_onset(args.yaw_per_shift)
    except ParameterError:
        out["flange_contact_onset"] = None
    if args.conicity_amplitude is not None:
        dr = np.array([r["rolling_radius_difference"] for r in rows])
        try:
            out["equivalent_conicity"] = {
                "amplitude": args.conicity_amplitude,
                "harmonic": equivalent_conicity(shifts, dr, args.conicity_amplitude),
                "regression": equivalent_conicity(shifts, dr, args.conicity_amplitude,
                                                  "regression"),
            }
        except ParameterError as exc:
            raise UserError(f"contact table: --conicity-amplitude: {exc}") from None
    return out


def _write(path: Path, result: dict) -> None:
    try:
        if path.suffix.lower() == ".csv":
            with path.open("w", newline="") as fh:
                w = csv.writer(fh)
                w.writerow(("shift", "z", "roll", "yaw", "rolling_radius_difference")
                           + CONTACT_KEYS)
                for r in result["shifts"]:
                    head = [r["shift"], r["z"], r["roll"], r["yaw"],
                            r["rolling_radius_difference"]]
                    for c in r["contacts"]:
                        w.writerow(head + [c[k] for k in CONTACT_KEYS])
        else:
            path.write_text(json.dumps(to_jsonable(result), indent=1) + "\n")
    except OSError as exc:
        raise UserError(f"--out {path}: {exc.strerror}") from None


def _summary(result: dict) -> str:
    lines = [f"wheel {result['wheel']} on rail {result['rail']}: gauge {result['gauge']} m, "
             f"back-to-back {result['back_to_back']} m, r0 {result['nominal_radius']} m",
             "  shift[mm]  dr[mm]   contacts (side slot y_wheel[mm] angle[rad])"]
    for r in result["shifts"]:
        cs = "  ".join(f"{c['side'][0]} {c['slot']} {c['y_wheel'] * 1e3:7.2f} "
                       f"{c['contact_angle']:.3f}" for c in r["contacts"])
        lines.append(f"  {r['shift'] * 1e3:8.3f} {r['rolling_radius_difference'] * 1e3:8.4f}"
                     f"   {cs}")
    onset = result["flange_contact_onset"]
    lines.append("flange contact onset: "
                 + ("none within 30 mm" if onset is None else f"{onset * 1e3:.3f} mm"))
    if "equivalent_conicity" in result:
        e = result["equivalent_conicity"]
        lines.append(f"equivalent conicity at {e['amplitude'] * 1e3:g} mm: harmonic "
                     f"{e['harmonic']:.4f}, regression {e['regression']:.4f}")
    return "\n".join(lines)


def run_table(args) -> int:
    if args.out:
        writable_file(args.out, "--out")
    result = compute_table(args)
    if args.out:
        _write(Path(args.out), result)
    if args.json:
        print_json(result)
    else:
        print(_summary(result))
    return 0
