"""The bogie on solid wheelsets (tram_bogie_rigid_axle.toml: wheelset type rigid_axle,
rigid wheels) against the same bogie on independently rotating wheels
(tram_bogie_generic.toml): what the shaft changes, from theory.

1. On the straight the solid wheelsets have the kinematic (Klingel) mode of a rigid
   bogie: f = V / (2π) sqrt(λ / (r0 b0) / (1 + (a / b0)²)) (Wickens, Fundamentals of Rail
   Vehicle Dynamics, 2003, §4; Knothe & Stichel, Rail Vehicle Dynamics, 2017, §7), λ the
   equivalent conicity of the profile pair (`trambogie contact table`, 1:40 tread: 0.0255),
   r0 the rolling radius, b0 half the contact points' distance, a half the wheelbase - a
   frequency proportional to the speed.  Independently rotating wheels have no such mode:
   without the shaft, a lateral shift gives no rolling-radius difference moment.
2. In the curve the shaft makes the two wheels of an axle carry opposite longitudinal creep
   forces (the steering moment); an independently rotating wheel on one contact point can
   only carry the longitudinal force its bearing lets through: ~0 (its spin balances it).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from trambogie.cli import main
from trambogie.scenario import load_scenario
from trambogie.scenario.runner import build_model, settled_in_curve

RIGID = "curve_entry_r25_4ms_rigid_axle"
IRW = "curve_entry_r25_4ms_generic"


def _conicity(capsys, vehicle) -> float:
    """λ_e of the built-in profiles at the model's wheel placement, 2 mm amplitude, from
    `trambogie contact table` (back-to-back = wheel spacing - 2 x 55 mm, the model file's
    placement of the profile reference planes)."""
    axle = vehicle.leading_axle
    spacing = axle.wheelset.params.wheel_spacing
    argv = ["contact", "table", "--wheel", "builtin:tram-wheel", "--rail", "builtin:grooved-rail",
            "--gauge", "1.435", "--back-to-back", f"{spacing - 0.11:.6f}", "--nominal-radius",
            f"{axle.wheel_radius}", "--shift-from", "-0.003", "--shift-to", "0.003",
            "--shift-step", "0.0005", "--conicity-amplitude", "0.002", "--json"]
    capsys.readouterr()
    assert main(argv) == 0
    return float(json.loads(capsys.readouterr().out)["equivalent_conicity"]["harmonic"])


def _straight_modes(name: str, speed: float, f_max: float = 1.0):
    model = build_model(load_scenario(name, [f"speed={speed}"]))
    model.static_equilibrium()
    half_gauge = _half_contact_distance(model)
    return [m for m in model.modes("straight") if m.frequency_hz < f_max], model, half_gauge


def _half_contact_distance(model) -> float:
    """b0 [m]: half the lateral distance of the leading axle's two tread contacts (static)."""
    smp = model.sample()
    left, right = (f"contact.{model.axle_names[0]}.{s}" for s in ("left", "right"))
    yl = smp[f"{left}.position"][smp[f"{left}.active"]][0][1]
    yr = smp[f"{right}.position"][smp[f"{right}.active"]][0][1]
    return 0.5 * float(yl - yr)


def test_solid_wheelsets_have_the_kinematic_mode_of_a_rigid_bogie(capsys):
    slow, model, b0 = _straight_modes(RIGID, 2.0)
    fast, _, _ = _straight_modes(RIGID, 4.0)
    vehicle = model.vehicle
    lam = _conicity(capsys, vehicle)
    r0, a = vehicle.wheel_radius, 0.5 * vehicle.wheelbase
    klingel = 4.0 / (2 * math.pi) * math.sqrt(lam / (r0 * b0) / (1 + (a / b0) ** 2))
    # the lowest oscillatory mode with a damping ratio below 0.5 (the other kinematic
    # root, near it, is almost critically damped)
    f4 = min(m.frequency_hz for m in fast if m.damping_ratio < 0.5)
    f2 = min(m.frequency_hz for m in slow if m.damping_ratio < 0.5)
    # 10 %: the formula ignores the secondary suspension's lateral (0.3 MN/m) and yaw
    # (0.1 MN m/rad) restraint of the bogie (a few % stiffer) and the creep forces' finite
    # stiffness against inertia (O(V²), small at 4 m/s); measured +3 %.
    assert f4 == pytest.approx(klingel, rel=0.10)
    # kinematic: the frequency is proportional to the speed (the wavelength is fixed);
    # 2 % for the O(V²) inertia correction
    assert f4 / f2 == pytest.approx(2.0, rel=0.02)


def test_independently_rotating_wheels_have_no_kinematic_mode():
    modes, _, _ = _straight_modes(IRW, 4.0)
    # nothing oscillates below 1 Hz: the lowest modes are the car body's and the bogie's
    # on their suspension (1.39 Hz and up), no wheelset hunting
    assert modes == []


def _longitudinal(model) -> dict[str, tuple[float, float, int]]:
    """{wheel: (longitudinal contact force [N] (track x, all contacts), normal load [N],
    number of contacts)} of the leading axle, current state."""
    smp = model.sample()
    out = {}
    for side in ("left", "right"):
        key = f"contact.{model.axle_names[0]}.{side}"
        act = smp[f"{key}.active"]
        force = smp[f"{key}.force_track"][act]
        out[side] = (float(force[:, 0].sum()), float(force[:, 2].sum()), int(act.sum()))
    return out


def test_in_the_curve_the_shaft_carries_a_steering_moment():
    rigid = _longitudinal(settled_in_curve(load_scenario(RIGID), 1.0))
    irw = _longitudinal(settled_in_curve(load_scenario(IRW), 1.0))
    (fl, ql, _), (fr, _, _) = rigid["left"], rigid["right"]
    # solid axle: opposite longitudinal forces, each more than 5 % of the wheel load (the
    # rolling-radius difference of the curve is not matched by the lateral shift a
    # flange-limited tram wheelset can take: the shaft's creep moment steers it)
    assert fl * fr < 0
    assert min(abs(fl), abs(fr)) > 0.05 * ql
    # independently rotating: the inner (left) wheel runs on one tread contact, its free
    # spin leaves it no longitudinal force but the spin creep's share: below 2 % of its load
    f_in, q_in, n_in = irw["left"]
    assert n_in == 1
    assert abs(f_in) < 0.02 * q_in
    # and the longitudinal forces' yaw moment on the axle is a small fraction of the solid
    # axle's
    moment = {k: abs(d["left"][0] - d["right"][0]) for k, d in (("rigid", rigid), ("irw", irw))}
    assert moment["irw"] < 0.2 * moment["rigid"]
    assert np.isfinite(list(moment.values())).all()
