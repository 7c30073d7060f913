"""The detailed bogie with FASTSIM creep forces, against the same run with Polach (slow).

Two short runs of the quick curve-entry scenario (leading axle at the R = 25 m curve at
0.2 s, 1.5 s in the curve; steady-state window 1.2-1.7 s), identical except for
``method``.  What must hold, and why:

- the steady curving state is set by the flange-guided kinematics and the statics, not by
  the creep-force method: both angles of attack lie in the rigid-bogie band
  (tests/curving_bounds.py) and agree with each other to 1e-4 rad (the method changes them
  only through the flexible give of the axles, ~1 mm over the 1.8 m wheelbase ~ 6e-4 rad,
  times the relative change of the flange force, ~10 %); the inner leading wheel load
  agrees to 1 % (lateral forces of ~1 kN more or less move ~1 kN x 0.34 m / 1.5 m of load);
- the inner leading wheel slides at |ν| ≈ 0.045, 7 times the creepage at which the creep
  force saturates (ν_yc = 0.006): in full sliding Polach's curve is μ(w) N up to
  (2/π)/ε ~ 1e-3 and FASTSIM is μ(w) N up to the grid's quadrature of the pressure
  (20 x 20 elements: < 0.5 %) and the spread of sliding directions from spin
  (φ a / |ν| ≈ 0.032 1/m x 6 mm / 0.045 = 0.4 %): so |F| = μ(w) N within 1 % for each,
  with w = |ν| V, V the wheel's speed along the track on its radius R ∓ y;
- the ~47 Hz ringing after the entry is the same structural mode: the creep damping moves
  a lightly damped mode's frequency only at second order (ζ² ~ 1e-3): 1 %.

Measured (polach / fastsim): aoa -0.04360 / -0.04361 rad, inner leading N 33 718 / 33 717 N,
|F|/(μ N) 0.9998 / 1.0014, 46.78 / 46.82 Hz; the decay rate differs (-1.84 / -1.47 1/s),
as does the flange's lateral creep force (the flange contact's spin, ~0.11 1/m, is where
the two methods part: Polach's spin term is an approximation of the simplified theory).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from curving_bounds import run_aoa_bands, steady_window

from trambogie.contact.tangential import Friction
from trambogie.scenario import load_scenario
from trambogie.scenario.runner import run_scenario

pytestmark = pytest.mark.slow
SHORT = ["curve_entry_time=0.2", "t_end=1.7", "transient=0.5", "steady_window=0.5"]


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    pytest.importorskip("trambogie.bogie.model")
    out = {}
    for method in ("polach", "fastsim"):
        sc = load_scenario("curve_entry_r25_4ms_quick", SHORT + [f"method={method}"])
        folder = tmp_path_factory.mktemp(method)
        outcome = run_scenario(sc, folder, flush_interval=None)
        assert outcome.status == "completed", outcome.message
        with np.load(folder / "timeseries.npz") as npz:
            data = {k: npz[k] for k in npz.files}
        out[method] = (sc, outcome.summary, data)
    return out


def test_angles_of_attack_in_the_kinematic_band_and_equal(runs):
    aoa = {}
    for method, (sc, _, data) in runs.items():
        sel = steady_window(sc, data)
        lead, trail = run_aoa_bands(sc, data)
        aoa[method] = (float(np.mean(data["aoa.bogie1.axle1"][sel])),
                       float(np.mean(data["aoa.bogie1.axle2"][sel])))
        assert lead[0] <= aoa[method][0] <= lead[1], (method, aoa[method], lead)
        assert trail[0] <= aoa[method][1] <= trail[1], (method, aoa[method], trail)
    assert aoa["fastsim"] == pytest.approx(aoa["polach"], abs=1e-4)


def test_inner_leading_wheel_slides_at_mu_of_its_slip_velocity(runs):
    loads = {}
    for method, (sc, summary, data) in runs.items():
        sel = steady_window(sc, data)
        track = sc.track()
        inner = track.inner_side
        assert data[f"contact.bogie1.axle1.{inner}.active"][sel][:, 0].all()  # on its tread
        creep = data[f"contact.bogie1.axle1.{inner}.creepage"][sel, 0]          # ξ, η, φ
        force = data[f"contact.bogie1.axle1.{inner}.creep_force"][sel, 0]       # Fx, Fy, Mz
        normal = data[f"contact.bogie1.axle1.{inner}.normal_force"][sel, 0]
        rim = data[f"body.bogie1.axle1.{inner}.rim.position"][sel]
        lateral = np.array([track.project(float(x), float(y))[1] for x, y, _ in rim])
        sign = 1.0 if track.direction == "left" else -1.0
        speed = sc.settings.speed * (1.0 - sign * lateral / track.radius)  # on its radius
        slip = np.hypot(creep[:, 0], creep[:, 1])
        assert np.all(slip > 5 * 0.006)  # far beyond saturation: full sliding
        friction = Friction(sc.contact.mu0, sc.contact.A, sc.contact.B)
        mu = np.array([friction.mu(w) for w in slip * speed])
        ratio = np.hypot(force[:, 0], force[:, 1]) / (mu * normal)
        assert np.mean(ratio) == pytest.approx(1.0, abs=0.01), method
        loads[method] = summary["inner_leading_normal_force"]
    assert loads["fastsim"] == pytest.approx(loads["polach"], rel=0.01)


def test_ringing_is_the_same_structural_mode(runs):
    f = {method: summary["vibration_frequency_hz"] for method, (_, summary, _) in runs.items()}
    assert all(v is not None and math.isfinite(v) for v in f.values()), f
    assert f["fastsim"] == pytest.approx(f["polach"], rel=0.01)
    assert 40.0 < f["polach"] < 55.0  # the axle mode near the minimal model's 48 Hz
