"""Issue 14 in the detailed run: cant, gradient, irregularities, measured profiles per side,
the flange-climb guard, the assessment figures of the summary and `trambogie polygon`.

Each test checks a closed form or a known input: the balanced speed's zero cant deficiency
and symmetric wheel loads, a sinusoidal alignment of wavelength λ exciting the wheelset at
V/λ, profile files identical to the built-ins giving the same contact, a synthetic rim
history giving the polygon order of eq. (24), and a provoked flange climb stopped by the
criterion (not by the 10 mm lift threshold).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from trambogie import signals
from trambogie.cli import main
from trambogie.params import ParameterError
from trambogie.scenario import load_scenario
from trambogie.scenario.runner import build_model, run_scenario, settled_in_curve
from trambogie.track_cant import GRAVITY, equilibrium_speed

HEADLINE = "curve_entry_r25_4ms"
GENERIC = "curve_entry_r25_4ms_generic"  # the provoked flange climb was measured on it
FILE_PROFILES = ("wheel_profile=generic_tram_wheel.prw", "rail_profile=generic_grooved_rail.prr")


def _scenario_file(tmp_path: Path, body: str, name: str = "s.toml") -> Path:
    path = tmp_path / name
    path.write_text(f'extends = "{HEADLINE}"\n{body}')
    return path


# ---- bad input: one line naming the key and the file ----------------------------------------
def _one_line_error(action, *fragments: str) -> None:
    with pytest.raises(ParameterError) as err:
        action()
    text = str(err.value)
    assert "\n" not in text
    for fragment in fragments:
        assert fragment in text


def test_unknown_profile_file_names_key_and_file(tmp_path):
    path = _scenario_file(tmp_path, '[profiles]\nwheel_profile_left = "no_such_wheel.prw"\n')
    _one_line_error(lambda: load_scenario(path), str(path), "'wheel_profile_left'",
                    "no_such_wheel.prw")


def test_unknown_spectrum_names_key_and_file(tmp_path):
    path = _scenario_file(tmp_path, '[irregularities]\nspectrum = "fra-9"\n')
    _one_line_error(lambda: load_scenario(path), str(path), "spectrum", "fra-9")


def test_malformed_irregularity_file_names_key_and_file(tmp_path):
    (tmp_path / "survey.csv").write_text("s,alignment,bogus\n0,0,0\n1,0.001,0\n")
    path = _scenario_file(tmp_path, '[irregularities]\nirregularity_file = "survey.csv"\n')
    _one_line_error(lambda: load_scenario(path), "'irregularity_file'", "survey.csv", "bogus")


# ---- the traction body on the canted track ----------------------------------------------------
def test_traction_body_follows_the_canted_track_frame():
    """The Tait-Bryan angles the traction constraints prescribe rebuild the canted, graded
    track frame R = Rx(a) Ry(b) Rz(c) (to round-off), its origin lifted by the car body's
    centre-of-gravity height along the canted z."""
    from trambogie.bogie.model import BogieModel

    sc = load_scenario("curve_entry_r25_4ms_track")
    track = sc.track()
    fake = SimpleNamespace(track=track, params=sc.model, initial_track_s=sc.initial_track_s,
                           _canted=True)
    for s in (track.curve_entry + 4.0, track.curve_start + 3.0):
        x, y, z, a, b, c = BogieModel.traction_path(fake, s)
        ca, sa, cb, sb, cc, sc_ = (math.cos(a), math.sin(a), math.cos(b), math.sin(b),
                                   math.cos(c), math.sin(c))
        rx = np.array([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
        ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
        rz = np.array([[cc, -sc_, 0], [sc_, cc, 0], [0, 0, 1]])
        origin, rot = track.frame(s)
        np.testing.assert_allclose(rx @ ry @ rz, rot, atol=1e-12)
        h = sc.model.carbody_cg_height
        np.testing.assert_allclose([x + sc.initial_track_s, y, z + h], origin + rot[:, 2] * h,
                                   atol=1e-12)
    # in the curve the track's y axis (to the left, the inside) dips by the cant angle
    # asin(D/e), within the plane rotated by the gradient's pitch atan(g): the outer (right)
    # rail is D cos(atan g) above the inner one in global z
    d = sc.settings.cant / sc.settings.rail_centre_distance
    _, rot = track.frame(track.curve_start + 3.0)
    pitch = math.atan(sc.settings.gradient)
    assert rot[2, 1] == pytest.approx(-d * math.cos(pitch), rel=1e-9)


# ---- measured profiles --------------------------------------------------------------------------
def test_profile_files_identical_to_the_builtins_give_the_same_contact():
    """The shipped SIMPACK files generic_tram_wheel.prw / generic_grooved_rail.prr hold the
    built-in profiles' shapes (trambogie/data/profiles/make_profiles.py): read from the files
    per side, the contact after 0.2 s in the R = 25 m curve (tread and flange contacts) is
    the built-in's.  Tolerance: the files reproduce the built-in vertices to ~1e-11 m; the
    dynamic state after 400 steps agrees to 1e-6 relative."""
    states = []
    for overrides in ((), FILE_PROFILES):
        sc = load_scenario(HEADLINE, overrides)
        assert sc.builtin_profiles == (not overrides)
        states.append(settled_in_curve(sc, 0.2).sample())
    builtin, files = states
    for w in ("bogie1.axle1.left", "bogie1.axle1.right", "bogie1.axle2.left", "bogie1.axle2.right"):
        n0 = np.asarray(builtin[f"contact.{w}.normal_force"])
        n1 = np.asarray(files[f"contact.{w}.normal_force"])
        np.testing.assert_allclose(n1, n0, rtol=1e-6, atol=1e-6 * float(np.max(n0)))
        np.testing.assert_allclose(files[f"contact.{w}.position"], builtin[f"contact.{w}.position"],
                                   atol=1e-8)
        np.testing.assert_allclose(files[f"contact.{w}.contact_angle"],
                                   builtin[f"contact.{w}.contact_angle"], atol=1e-7)
    # the outer leading wheel is in flange contact: the comparison covers the flange
    assert np.nanmax(np.asarray(builtin["contact.bogie1.axle1.right.contact_angle"])) > 1.0


def test_profile_files_same_static_loads():
    """The static wheel loads with the profile files equal the built-ins' (1e-9 relative:
    the files reproduce the shapes to ~1e-11 m)."""
    loads = []
    for overrides in ((), FILE_PROFILES):
        loads.append(build_model(load_scenario(HEADLINE, overrides)).static_equilibrium())
    for w, q in loads[0].items():
        assert loads[1][w] == pytest.approx(q, rel=1e-9)


# ---- runs -----------------------------------------------------------------------------------
def test_provoked_flange_climb_stops_with_the_criterion(tmp_path):
    """High constant friction (μ = 0.8, no friction decrease: A = 1) in the R = 25 m curve
    (generic bogie: the band where the 2 m criterion fires before the 10 mm lift, μ ≈
    0.78-0.82, was measured on it):
    the outer leading wheel's Y/Q (20 Hz filtered) exceeds Nadal's 0.61 for 70° and μ = 0.8
    (against 1.22 at μ = 0.35) and stays above it; the guard stops the run after 2 m of
    travel as "flange_climb", before the wheel has lifted 10 mm (the lift threshold)."""
    sc = load_scenario(GENERIC, ("mu0=0.8", "A=1.0"), duration=3.0)
    outcome = run_scenario(sc, tmp_path / "climb", flush_interval=None)
    assert outcome.status == "flange_climb", outcome.message
    assert outcome.message.startswith("flange climb: wheel bogie1.axle1.right Y/Q above the Nadal limit")
    assert "lifted" not in outcome.message
    a = outcome.summary["assessment"]
    nadal = (math.tan(math.radians(70)) - 0.8) / (1 + 0.8 * math.tan(math.radians(70)))
    # the flange angle of the built-in wheel is 70.1° (1.224 rad): its Nadal limit
    assert a["wheels"]["bogie1.axle1.right"]["nadal_min"] == pytest.approx(nadal, abs=0.01)
    # the saved record holds the stretch the guard stopped on (post-processed alike)
    assert a["longest_stretch_above_nadal_m"] >= 2.0 - 1e-9
    assert [e["wheel"] for e in a["flange_climb"]] == ["bogie1.axle1.right"]


@pytest.mark.slow
def test_balanced_cant_gives_zero_deficiency_and_symmetric_loads(tmp_path):
    """At the balanced speed V = sqrt(g R D / e) of a 50 mm cant the cant deficiency is zero
    (closed form) and the quasi-static loads of the inner and outer wheels agree within 5 %:
    what remains is the roll moment of the flange and creep forces (lateral forces of ~10 kN
    at rail level; measured 2.8 %).  Without cant at the same speed the outer wheels carry
    more (measured 3.3 %).  The difference is far below the 4.7 % that the whole vehicle's
    centrifugal force a_q Σm h/(g b Σm) would shift: the prescribed traction body's stiff
    lateral and roll bushing carries most of the car body's lateral load (a property of the
    model, issue-14 report)."""
    cant, radius = 0.05, 25.0
    v = float(equilibrium_speed(radius, cant, 1.5))
    assert v == pytest.approx(math.sqrt(GRAVITY * radius * cant / 1.5), rel=1e-12)
    common = ("transition_length=0", "cant_run_out=4", f"speed={v!r}", "t_end=4.6",
              "curve_entry_time=2.0", "curve_length=20")
    loads = {}
    for label, extra in (("balanced", (f"cant={cant}",)), ("level", ())):
        overrides = common + extra
        if not extra:
            overrides = tuple(o for o in common if not o.startswith("cant_run_out"))
        sc = load_scenario(HEADLINE, overrides)
        out = run_scenario(sc, tmp_path / label, flush_interval=None)
        assert out.status == "completed", out.message
        design = out.summary["track_design"]
        if extra:
            assert design["cant_deficiency_m"] == pytest.approx(0.0, abs=1e-12)
            assert design["uncompensated_lateral_acceleration_m_s2"] == pytest.approx(0, abs=1e-10)
        wheels = out.summary["assessment"]["wheels"]
        loads[label] = {w: wheels[w]["Q_mean_last_window_N"] for w in wheels}
    for label, q in loads.items():
        inner = q["bogie1.axle1.left"] + q["bogie1.axle2.left"]
        outer = q["bogie1.axle1.right"] + q["bogie1.axle2.right"]
        loads[label] = (outer - inner) / (outer + inner)
    assert abs(loads["balanced"]) < 0.05
    assert loads["level"] > loads["balanced"]


def _sinusoidal_survey(path: Path, wavelength: float, amplitude: float, length: float) -> None:
    s = np.arange(0.0, length, wavelength / 40)
    rows = "\n".join(f"{si:.6f},{amplitude * math.sin(2 * math.pi * si / wavelength):.9e},0,0,0"
                     for si in s)
    path.write_text("s,alignment,level,cross_level,gauge\n" + rows + "\n")


def test_sinusoidal_alignment_excites_the_wheelset_at_v_over_lambda(tmp_path):
    """A lateral alignment A sin(2π s/λ) of λ = 0.8 m on the straight at V = 4 m/s forces the
    wheelsets at V/λ = 5 Hz: the lateral rail force on the leading left wheel oscillates at
    that frequency (interpolated FFT peak over 2 s: ±0.1 Hz, the peak's interpolation error
    with 10 periods and the record's slow drift removed)."""
    wavelength, speed = 0.8, 4.0
    _sinusoidal_survey(tmp_path / "sine.csv", wavelength, 1e-3, 40.0)
    path = _scenario_file(tmp_path, '[irregularities]\nirregularity_file = "sine.csv"\n'
                          'fade_in = 1.0\n[track]\ncurve_entry_time = 3.0\n'
                          '[analysis]\ntransient = 0.1\nsteady_window = 0.1\n'
                          '[solver]\nt_end = 3.3\n')
    sc = load_scenario(path)
    out = run_scenario(sc, tmp_path / "run", flush_interval=None)
    assert out.status == "completed", out.message
    data = dict(np.load(tmp_path / "run" / "timeseries.npz"))
    t = data["t"]
    fy = np.sum(data["contact.bogie1.axle1.left.force_track"][:, :, 1], axis=1)
    sel = (t > 1.0) & (t < 2.9)  # after the fade-in (1 m), before the curve entry at 3 s
    f = signals.dominant_frequency(t[sel], fy[sel], fmin=1.0, fmax=30.0)
    f = f[0] if isinstance(f, tuple) else f
    assert float(f) == pytest.approx(speed / wavelength, abs=0.1)


# ---- the shipped track scenario and the polygon command -----------------------------------------
@pytest.fixture(scope="module")
def track_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("track") / "run"
    sc = load_scenario("curve_entry_r25_4ms_track", duration=2.0)
    return run_scenario(sc, out, flush_interval=None)


def test_track_scenario_runs_with_every_figure(track_run):
    s = track_run.summary
    assert track_run.status == "completed", track_run.message
    d = s["track_design"]
    e = 1.5
    # closed form: I = e V²/(g R) − D, a_q = g I / e (EN 13803)
    deficiency = e * 4.0**2 / (GRAVITY * 25.0) - 0.05
    assert d["cant_deficiency_m"] == pytest.approx(deficiency, rel=1e-9)
    assert d["uncompensated_lateral_acceleration_m_s2"] == pytest.approx(
        GRAVITY * deficiency / e, rel=1e-9)
    assert s["scenario"]["track_geometry"]["irregularities"].startswith("generated: erri-low")
    assert set(s["assessment"]["wheels"]) == set(s["wheel_names"]) == {
        "bogie1.axle1.left", "bogie1.axle1.right", "bogie1.axle2.left", "bogie1.axle2.right"}
    leading = s["roles"]["leading_axle"]
    assert leading == "bogie1.axle1"
    assert s["assessment"]["axles"][leading]["guiding_force_max_abs_N"] > 0
    assert s["cycle_energy"]["period_s"] == pytest.approx(1 / s["vibration_frequency_hz"])
    assert s["polygon"]["predicted_order_eq24"] > 0


def _synthetic_results(path: Path, order: int, speed: float = 4.0, radius: float = 0.34) -> float:
    """A results directory whose inner leading rim rolls at ``speed`` with a normal force
    modulated at the frequency f that eq. (24) maps to ``order``: f = order v / (2π r)."""
    path.mkdir()
    f = order * speed / (2 * math.pi * radius)
    dt = 5e-4
    t = np.arange(0.0, 4.0, dt)
    n = t.size
    k = 3  # contact slots
    theta = speed * t / radius
    normal = np.zeros((n, k))
    normal[:, 0] = 30e3 * (1 + 0.3 * np.sin(2 * math.pi * f * t))
    creep = np.zeros((n, k, 3))
    creep[:, 0, 1] = 0.005  # lateral creepage
    force = np.zeros((n, k, 3))
    force[:, 0, 1] = -0.3 * normal[:, 0]  # a saturated lateral creep force
    ab = np.zeros((n, k, 2))
    ab[:, 0] = (6e-3, 4e-3)
    position = np.zeros((n, k, 3))
    position[:, :, 0] = speed * t[:, None]
    centre = position[:, 0].copy()
    centre[:, 2] = radius
    w = "bogie1.axle1.left"
    data = {"t": t, "wheel_names": np.array([w]), f"wheel.{w}.spin_angle": theta,
            f"wheel.{w}.rolling_speed": np.full(n, speed), f"contact.{w}.normal_force": normal,
            f"contact.{w}.creepage": creep, f"contact.{w}.creep_force": force,
            f"contact.{w}.semi_axes": ab, f"contact.{w}.active": normal > 0,
            f"contact.{w}.position": position, f"body.{w}.rim.position": centre}
    np.savez(path / "timeseries.npz", **data)
    summary = {"status": "completed", "vibration_frequency_hz": f, "curve_entry_time_s": 0.0,
               "inner_side": "left",
               "scenario": {"contact": {"mu0": 0.35},
                            "assessment": {"wear_law": "usfd", "polygon_passes": 20,
                                           "polygon_seed": 0, "polygon_bins": 720}}}
    (path / "summary.json").write_text(json.dumps(summary))
    return f


def test_polygon_command_finds_the_order_of_eq24(tmp_path, capsys):
    """A synthetic contact history with the frequency of order 30 at 4 m/s on a 0.34 m rim:
    `trambogie polygon --json` reports the dominant order 30 and eq. (24) gives 30."""
    f = _synthetic_results(tmp_path / "res", order=30)
    assert main(["polygon", str(tmp_path / "res"), "--passes", "8", "--seed", "2", "--json",
                 "--figure", str(tmp_path / "rim.png")]) == 0
    p = json.loads(capsys.readouterr().out)
    assert p["passes"] == 8 and p["seed"] == 2
    assert p["frequency_hz"] == pytest.approx(f)
    assert p["predicted_order_eq24"] == pytest.approx(30.0, rel=1e-3)
    assert p["dominant_order"] == 30
    assert (tmp_path / "rim.png").stat().st_size > 0


def test_polygon_command_bad_input(tmp_path, capsys):
    assert main(["polygon", str(tmp_path)]) == 2
    assert "summary.json: no such file" in capsys.readouterr().err
    _synthetic_results(tmp_path / "res", order=10)
    assert main(["polygon", str(tmp_path / "res"), "--wheel", "leading_middle"]) == 2
    assert "--wheel 'leading_middle'" in capsys.readouterr().err


def test_guard_filter_streaming_equals_the_series_filter():
    """The guard's streaming low-pass is the post-processing's causal filter (1e-12), with
    unit gain at DC and the 2nd-order Butterworth's 1/sqrt(1 + (f/fc)^4) at 47 Hz."""
    from trambogie.safety import CausalLowPass, causal_lowpass

    t = np.arange(0.0, 2.0, 5e-4)
    x = np.stack([1 + np.sin(2 * math.pi * 47 * t), np.full(t.size, 2.0)], axis=1)
    series = np.stack([causal_lowpass(t, x[:, i]) for i in range(2)], axis=1)
    stream = CausalLowPass(20.0)
    streamed = np.array([stream(ti, xi) for ti, xi in zip(t, x, strict=True)])
    np.testing.assert_allclose(streamed, series, atol=1e-12)
    np.testing.assert_allclose(series[:, 1], 2.0, rtol=1e-12)
    gain = 0.5 * np.ptp(series[t > 1.0, 0])
    # bilinear-transform warping at 47 Hz with 2 kHz sampling: < 1 % of the analogue gain
    assert gain == pytest.approx(1 / math.sqrt(1 + (47 / 20) ** 4), rel=0.02)


def test_cant_ramp_under_the_vehicle_start_is_refused(tmp_path):
    """A cant run-out reaching back under the vehicle at t = 0 is a one-line error naming
    the key (the static equilibrium is found on level track)."""
    with pytest.raises(ParameterError, match="'cant_run_out' = 13.0 m: the cant ramp would begin"):
        load_scenario(HEADLINE, ("cant=0.05", "cant_run_out=13"))


def test_cycle_energy_metric_recovers_a_linear_contact_damping():
    """A contact whose lateral force on the wheel follows F = −κ ẏ (the minimal model's rim
    feels −F_y, F_y = κ ẏ about the steady state; κ < 0 on the falling friction branch)
    under ẏ = Â sin ωt feeds W = −π Â² κ/ω per period into the vibration,
    the contact term of eq. (11); the metric's effective damping recovers κ (trapezoidal
    quadrature with 40 samples per period: 1e-3), and the minimal model's figure of the same
    Â is the formula with Table 1's κ."""
    from trambogie.minimal import energy
    from trambogie.minimal.params import load_minimal
    from trambogie.scenario.metrics import AnalysisSettings, cycle_energy_metrics

    f, amp, kappa = 50.0, 0.05, -3000.0
    t = np.arange(0.0, 1.0, 1 / (40 * f))
    v = 0.01 + amp * np.sin(2 * math.pi * f * t)  # a steady slip part as well
    force = np.zeros((t.size, 3, 3))
    force[:, 0, 1] = 500.0 - kappa * (v - 0.01)
    data = {"t": t, "yRc_dot": v, "contact.bogie1.axle1.left.creep_force": force}
    a = AnalysisSettings(curve_entry_time=0.0, transient=0.1, steady_window=0.3)
    e = cycle_energy_metrics(data, "bogie1.axle1.left", f, True, a)
    omega = 2 * math.pi * f
    assert e["fed_into_vibration_J"] == pytest.approx(-math.pi * amp**2 * kappa / omega, rel=1e-3)
    assert e["contact_damping_N_s_m"] == pytest.approx(kappa, rel=1e-3)
    p = load_minimal()
    assert e["minimal_model_kappa_N_s_m"] == pytest.approx(energy.creep_damping(p), rel=1e-12)
    assert e["minimal_model_fed_J"] == pytest.approx(
        -math.pi * e["vRc_amplitude"]**2 * energy.creep_damping(p) / omega, rel=1e-12)
