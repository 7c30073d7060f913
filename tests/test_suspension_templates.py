"""Suspension element templates against closed forms, each in a small Exudyn system.

One rigid body (500 kg) on the element to the ground, its other directions held by a
stiff linear bushing where a test needs one direction alone:

- nonlinear_bushing: the static deflection under a known load is the table's inverse, the
  linearised stiffness at an operating point is the table's slope there, a two-point
  (linear) table reproduces the linear RigidBodySpringDamper;
- spring_damper_series: the complex stiffness K(iω) = k_p + k_s c iω / (k_s + c iω) by
  harmonic motion at 5 and 50 Hz, the eigenvalues of a mass on it (roots of the cubic
  m c λ³ + m k_s λ² + (k_p + k_s) c λ + k_p k_s = 0), no static load in the damper;
- bump_stop: no force inside the clearance, k p^n (and a table) outside, an elastic impact
  rebounds at its approach speed and penetrates to ((n+1) m v² / 2k)^(1/(n+1)), a damped
  one rebounds with the Kelvin-Voigt restitution of a stop that only pushes;
- bad input: one ParameterError naming the template and the key.
"""

from __future__ import annotations

import math

import exudyn as exu
import exudyn.utilities as eu
import numpy as np
import pytest
import scipy.linalg as sla
from scipy.optimize import brentq

from trambogie.bogie.solver import SolverSettings
from trambogie.params import ParameterError, build
from trambogie.vehicle import piecewise
from trambogie.vehicle.templates import bump_stop, nonlinear_bushing, spring_damper_series

MASS = 500.0  # kg
HOLD = [1e7, 1e7, 1e7, 1e6, 1e6, 1e6]  # N/m, N m/rad: the directions a test does not study
TABLE_Y = [[-0.02, -4e4], [-0.01, -1e4], [0.0, 0.0], [0.01, 1e4], [0.02, 4e4]]  # m, N
TABLE_RZ = [[-0.02, -1e4], [-0.01, -2e3], [0.0, 0.0], [0.01, 2e3], [0.02, 1e4]]  # rad, N m
Y, RZ = 1, 5


def make(module, **values):
    """A template's parameter set, checked like a model file's block."""
    return build(module.Params, {"suspension": values}, "test.toml")


class OneBody:
    """A body on an element to the ground; ``free``: the directions the hold leaves free."""

    def __init__(self, module, p, free=(Y,), velocity=(0.0, 0.0, 0.0), soft=0.0):
        self.sc = exu.SystemContainer()
        mbs = self.mbs = self.sc.AddSystem()
        ground = mbs.AddObject(eu.ObjectGround())
        self.body = mbs.CreateRigidBody(
            inertia=eu.InertiaCuboid(MASS / 0.008, [0.2, 0.2, 0.2]), referencePosition=[0, 0, 0],
            initialVelocity=list(velocity), gravity=[0, 0, 0], nodeType=exu.NodeType.RotationRxyz)
        self.node = mbs.GetObject(self.body)["nodeNumber"]
        m0 = mbs.AddMarker(eu.MarkerBodyRigid(bodyNumber=ground))
        self.marker = mbs.AddMarker(eu.MarkerBodyRigid(bodyNumber=self.body))
        hold = [soft if i in free else k for i, k in enumerate(HOLD)]
        if any(hold):
            mbs.AddObject(eu.RigidBodySpringDamper(markerNumbers=[m0, self.marker],
                                                   stiffness=np.diag(hold),
                                                   damping=np.zeros((6, 6))))
        self.objects = module.build(mbs, m0, self.marker, p, "element")

    def load(self, force=(0.0, 0.0, 0.0), torque=(0.0, 0.0, 0.0)) -> None:
        self.mbs.AddLoad(eu.LoadForceVector(markerNumber=self.marker, loadVector=list(force)))
        self.mbs.AddLoad(eu.LoadTorqueVector(markerNumber=self.marker, loadVector=list(torque)))

    def coordinates(self) -> np.ndarray:
        return np.asarray(self.mbs.GetNodeOutput(self.node, exu.OutputVariableType.Coordinates))

    def statics(self) -> np.ndarray:
        self.mbs.Assemble()
        s = quiet_settings()
        s.staticSolver.newton.relativeTolerance = 1e-12
        s.staticSolver.newton.absoluteTolerance = 1e-9  # N: far below every load here
        self.mbs.SolveStatic(s)
        return self.coordinates()


def quiet_settings() -> exu.SimulationSettings:
    """Exudyn's defaults without console output and solution files."""
    s = exu.SimulationSettings()
    s.staticSolver.verboseMode = 0
    s.solution.file.write = False
    return s


def integrate(system: OneBody, end: float, solver: SolverSettings, sensors=()) -> list:
    """Run to ``end`` [s]; the stored data of sensors (objects/nodes, output types)."""
    mbs = system.mbs
    ids = [mbs.AddSensor(make_sensor(*spec)) for spec in sensors]
    mbs.Assemble()
    s = solver.exudyn(0.0, end)
    s.solution.sensors.writePeriod = solver.step_size
    mbs.SolveDynamic(s)
    return [np.asarray(mbs.GetSensorStoredData(i)) for i in ids]


def make_sensor(kind: str, number: int, output):
    if kind == "object":
        return eu.SensorObject(objectNumber=number, outputVariableType=output, storeInternal=True)
    return eu.SensorNode(nodeNumber=number, outputVariableType=output, storeInternal=True)


# ---- nonlinear bushing ----------------------------------------------------------------------

@pytest.mark.parametrize("load", [-3.5e4, -1.5e4, -5e3, 5e3, 1.5e4, 3.5e4, 6e4])
def test_nonlinear_static_deflection_is_table_inverse(load):
    """Inside the table and beyond its end (extrapolated with the end slope, 6e4 N)."""
    p = make(nonlinear_bushing, table_y=TABLE_Y)
    system = OneBody(nonlinear_bushing, p)
    system.load(force=(0.0, load, 0.0))
    y = system.statics()[Y]
    x, f = np.array(TABLE_Y).T
    # Newton converged to 1e-9 N on a >= 1e6 N/m spring: the deflection is exact to 1e-12 m
    assert y == pytest.approx(piecewise.inverse(x, f, load), abs=1e-10)


def test_nonlinear_preload_static_deflection():
    """A table with a stated preload: under no load the spring relaxes to where F = 0."""
    table = [[-0.02, -2e4], [0.0, 5e3], [0.02, 4e4]]
    p = make(nonlinear_bushing, table_y=table, preload_y=5e3)
    y = OneBody(nonlinear_bushing, p).statics()[Y]
    assert y == pytest.approx(-0.02 * 5e3 / 2.5e4, abs=1e-10)


@pytest.mark.parametrize("load, slope", [(5e3, 1e6), (2.5e4, 3e6), (-2.5e4, 3e6)])
def test_nonlinear_small_amplitude_stiffness_is_table_slope(load, slope):
    """Linearised about the static state under ``load``: K_yy = the slope of the table's
    segment there (N/m); the rotational table likewise for K_rz,rz."""
    p = make(nonlinear_bushing, table_y=TABLE_Y, table_rz=TABLE_RZ)
    system = OneBody(nonlinear_bushing, p, free=(Y, RZ))
    system.load(force=(0.0, load, 0.0), torque=(0.0, 0.0, load / 5.0))
    q = system.statics()
    mbs = system.mbs
    mbs.systemData.SetODE2Coordinates(mbs.systemData.GetODE2Coordinates(), exu.ConfigurationType.Initial)
    _, K, _ = (np.asarray(a) for a in mbs.ComputeLinearizedSystem(quiet_settings())[:3])
    x_rz, f_rz = np.array(TABLE_RZ).T
    # Exudyn differentiates the connector numerically (relative step ~1e-7 on a kink-free
    # segment of a piecewise-linear law): 1e-5 relative
    assert K[Y, Y] == pytest.approx(slope, rel=1e-5)
    assert K[RZ, RZ] == pytest.approx(piecewise.slope(x_rz, f_rz, q[RZ]), rel=1e-5)


def test_linear_table_reproduces_linear_bushing():
    """Two-point tables of slope k in every direction, same damping: the same motion as
    Exudyn's linear RigidBodySpringDamper under harmonic forces and torques."""
    k = dict(kx=2e6, ky=1e6, kz=3e6, krx=2e5, kry=3e5, krz=1e5)
    d = dict(dx=2e3, dy=1e3, dz=3e3, drx=200.0, dry=300.0, drz=100.0)
    tables = {f"table_{a}": [[-0.1, -0.1 * v], [0.1, 0.1 * v]]
              for a, v in zip(nonlinear_bushing.DIRECTIONS, k.values(), strict=True)}
    solver = SolverSettings.preset("reference", step_size=1e-4)
    runs = []
    for p in (make(nonlinear_bushing, **k, **d), make(nonlinear_bushing, **tables, **d)):
        system = OneBody(nonlinear_bushing, p, free=range(6))
        mbs = system.mbs
        mbs.AddLoad(eu.LoadForceVector(markerNumber=system.marker, loadVector=[0, 0, 0],
                                       loadVectorUserFunction=lambda mbs, t, load: [
                                           2e4 * math.sin(20 * t), 1e4 * math.sin(30 * t),
                                           3e4 * math.cos(25 * t) - 3e4]))
        mbs.AddLoad(eu.LoadTorqueVector(markerNumber=system.marker, loadVector=[0, 0, 0],
                                        loadVectorUserFunction=lambda mbs, t, load: [
                                            2e3 * math.sin(15 * t), 3e3 * math.sin(35 * t),
                                            1e3 * math.sin(40 * t)]))
        (data,) = integrate(system, 0.3, solver,
                            [("node", system.node, exu.OutputVariableType.Coordinates)])
        runs.append(data[:, 1:])
    linear, table = runs
    assert np.abs(linear).max() > 5e-3  # a motion of several mm / mrad was compared
    # same equations, differing Jacobians (analytic vs numerical): the solutions agree to
    # Newton's tolerance 1e-2 N over >= 1e5 N/m, i.e. 1e-7 m
    np.testing.assert_allclose(table, linear, rtol=0, atol=1e-7)


# ---- series spring-damper -------------------------------------------------------------------

SERIES = dict(cy=2e4, ksy=4e6, kpy=5e5)  # N s/m, N/m, N/m: relaxation time c/k_s = 5 ms


@pytest.mark.parametrize("frequency", [5.0, 50.0])
def test_series_complex_stiffness_by_harmonic_motion(frequency):
    """Prescribed y = U sin ωt; the element's force fitted over the last 5 periods as
    U (Re K sin ωt + Im K cos ωt): |K| and the loss angle against the closed form."""
    p = make(spring_damper_series, **SERIES)
    system = OneBody(spring_damper_series, p)
    mbs, omega, amplitude = system.mbs, 2 * math.pi * frequency, 1e-3
    ground = mbs.AddNode(eu.NodePointGround())
    mbs.AddObject(eu.CoordinateConstraint(
        markerNumbers=[mbs.AddMarker(eu.MarkerNodeCoordinate(nodeNumber=ground, coordinate=0)),
                       mbs.AddMarker(eu.MarkerNodeCoordinate(nodeNumber=system.node,
                                                             coordinate=Y))],
        offsetUserFunction=lambda mbs, t, item, offset: amplitude * math.sin(omega * t)))
    end = max(20 / frequency, 50 * 5e-3)  # > 50 relaxation times: the transient is gone
    solver = SolverSettings.preset("reference", step_size=1e-4)
    forces = integrate(system, end, solver, [("object", o, exu.OutputVariableType.ForceLocal)
                                             for o in system.objects[1:]])  # mount + parallel
    t = forces[0][:, 0]
    f = sum(data[:, 1 + Y] for data in forces)
    sel = t >= end - 5 / frequency
    basis = np.column_stack([np.sin(omega * t[sel]), np.cos(omega * t[sel])])
    a, b = np.linalg.lstsq(basis, f[sel], rcond=None)[0]
    measured = complex(a, b) / amplitude
    expected = p.complex_stiffness("y", omega)
    assert abs(expected) > 1.2 * SERIES["kpy"]  # the damper branch carries a real share
    # h = 1e-4 s: the integrators' phase error ~ (ωh)²/12 = 8e-5 at 50 Hz; 3e-4 covers it
    assert abs(measured) == pytest.approx(abs(expected), rel=3e-4)
    assert np.angle(measured) == pytest.approx(np.angle(expected), abs=3e-4)


def test_series_eigenvalues_of_a_mass_on_it():
    """The linearised system's lateral eigenvalues are the roots of
    m c λ³ + m k_s λ² + (k_p + k_s) c λ + k_p k_s = 0 (generalized eigenproblem: the
    internal node is massless)."""
    c, ks, kp = SERIES["cy"], SERIES["ksy"], SERIES["kpy"]
    p = make(spring_damper_series, **SERIES)
    system = OneBody(spring_damper_series, p)
    system.mbs.Assemble()
    M, K, D = (np.asarray(a) for a in system.mbs.ComputeLinearizedSystem(
        quiet_settings())[:3])
    n = M.shape[0]
    assert np.linalg.matrix_rank(M) < n  # massless: no inertia in the stroke node
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-K, -D]])
    B = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), M]])
    lam = sla.eig(A, B, right=False)
    lam = lam[np.isfinite(lam)]
    expected = np.roots([MASS * c, MASS * ks, (kp + ks) * c, kp * ks])
    for root in expected:  # the held directions' modes are far away (>= 140 rad/s, undamped)
        assert np.min(np.abs(lam - root)) < 1e-6 * abs(root)


def test_series_static_load_goes_to_the_parallel_spring():
    """The damper carries no static force: under F the deflection is F / k_p."""
    p = make(spring_damper_series, **SERIES)
    system = OneBody(spring_damper_series, p)
    system.load(force=(0.0, 1e4, 0.0))
    assert system.statics()[Y] == pytest.approx(1e4 / SERIES["kpy"], rel=1e-9)


def test_series_mounted_on_a_moving_rotated_body():
    """The stroke node starts at the upper marker's pose and velocity: a pair of bodies
    moving together at 4 m/s, yawed, stays unloaded (no spurious force at the start)."""
    p = make(spring_damper_series, **SERIES)
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    bodies = [mbs.CreateRigidBody(
        inertia=eu.InertiaCuboid(MASS / 0.008, [0.2, 0.2, 0.2]), referencePosition=[1.0, 2.0, z],
        referenceRotationMatrix=eu.RotationMatrixZ(0.4), initialVelocity=[4.0, 0.0, 0.0],
        gravity=[0, 0, 0], nodeType=exu.NodeType.RotationRxyz) for z in (0.5, 0.0)]
    m0 = mbs.AddMarker(eu.MarkerBodyRigid(bodyNumber=bodies[0], localPosition=[0.0, 0.0, -0.5]))
    m1 = mbs.AddMarker(eu.MarkerBodyRigid(bodyNumber=bodies[1]))
    mbs.AddObject(eu.RigidBodySpringDamper(markerNumbers=[m0, m1], stiffness=np.diag(HOLD),
                                           damping=np.zeros((6, 6))))
    objects = spring_damper_series.build(mbs, m0, m1, p, "damper")
    sensor = mbs.AddSensor(make_sensor("object", objects[1], exu.OutputVariableType.ForceLocal))
    mbs.Assemble()
    s = SolverSettings.preset("fast").exudyn(0.0, 0.05)
    mbs.SolveDynamic(s)
    force = np.asarray(mbs.GetSensorStoredData(sensor))[:, 1:]
    assert np.abs(force).max() < 1e-6  # N: round-off of a 4e6 N/m mount


# ---- bump stop ------------------------------------------------------------------------------

GAP, K_STOP, N_STOP, K_SOFT = 0.01, 1e6, 1.5, 1e3  # m, N/m^1.5, -, N/m


@pytest.mark.parametrize("load", [-9.0, 5.0, 9.9, 20.0, -20.0, 500.0])
def test_bump_stop_gap_then_power_law(load):
    """A soft spring K_SOFT in parallel: inside the clearance the stop gives no force
    (y = F / K_SOFT), outside K_SOFT y + k (|y| - g)^n = F (solved by bracketing)."""
    p = make(bump_stop, gap_y=GAP, ky=K_STOP, exponent_y=N_STOP)
    system = OneBody(bump_stop, p, soft=K_SOFT)
    system.load(force=(0.0, load, 0.0))
    y = system.statics()[Y]
    stop_force = system.mbs.GetObjectOutput(system.objects[0], exu.OutputVariableType.ForceLocal)
    if abs(load) / K_SOFT <= GAP:
        assert y == pytest.approx(load / K_SOFT, abs=1e-12)
        assert np.all(np.asarray(stop_force) == 0.0)  # exactly: max(0, ...) is zero
    else:
        s = math.copysign(1.0, load)
        expected = s * brentq(lambda u: K_SOFT * u + K_STOP * (u - GAP) ** N_STOP - abs(load),
                              GAP, 1.0, xtol=1e-15)
        assert y == pytest.approx(expected, abs=1e-11)
        assert stop_force[Y] == pytest.approx(s * K_STOP * (abs(y) - GAP) ** N_STOP, rel=1e-9)


def test_bump_stop_table_law():
    """A penetration table with the soft spring: K_SOFT y + F(|y| - g) = load, F the
    table interpolated (and beyond its end its last slope continued)."""
    table = [[0.0, 0.0], [0.005, 2e3], [0.01, 1e4]]
    x, f = np.array(table).T
    p = make(bump_stop, gap_y=GAP, table_y=table)
    for load in (1e3, 6e3, 2e4):
        system = OneBody(bump_stop, p, soft=K_SOFT)
        system.load(force=(0.0, load, 0.0))
        expected = brentq(lambda u, F=load: K_SOFT * u + piecewise.evaluate(x, f, u - GAP) - F,
                          GAP, 1.0, xtol=1e-15)
        assert system.statics()[Y] == pytest.approx(expected, abs=1e-10)


def impact(p, v0: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(y, v_y, index after leaving the stop) of a body thrown at the stop at ``v0``;
    trapezoidal rule (energy-conserving for the smooth part), h = 1e-4 s."""
    system = OneBody(bump_stop, p, velocity=(0.0, v0, 0.0))
    solver = SolverSettings.preset("reference", integrator="trapezoidal", step_size=1e-4)
    pos, vel = integrate(system, 0.3, solver, [
        ("node", system.node, exu.OutputVariableType.Displacement),
        ("node", system.node, exu.OutputVariableType.Velocity)])
    y, vy = pos[:, 1 + Y], vel[:, 1 + Y]
    leave = np.flatnonzero((y[:-1] > GAP) & (y[1:] <= GAP))
    assert leave.size == 1  # one contact, and it ended
    return y, vy, leave[0] + 1


@pytest.mark.parametrize("exponent", [1.0, 1.5])
def test_bump_stop_elastic_impact(exponent):
    """A 500 kg body at 0.3 m/s hits the undamped stop: it leaves at 0.3 m/s (energy
    balance) after penetrating ((n+1) m v² / 2k)^(1/(n+1))."""
    v0 = 0.3
    y, vy, after = impact(make(bump_stop, gap_y=GAP, ky=K_STOP, exponent_y=exponent), v0)
    penetration = ((exponent + 1) * MASS * v0**2 / (2 * K_STOP)) ** (1 / (exponent + 1))
    # the trapezoidal rule conserves the energy of the smooth motion; what is left is the
    # force's kink at touch and release inside a step (measured 7e-7 in speed, 4e-6 in
    # penetration at h = 1e-4 s): 1e-4
    assert vy[after] == pytest.approx(-v0, rel=1e-4)
    assert y.max() - GAP == pytest.approx(penetration, rel=1e-4)


def test_bump_stop_damped_impact_restitution():
    """Linear stop with contact damping d (ramp depth 1 µm, i.e. none): m p'' = -(k p + d p')
    while k p + d p' > 0 (the stop only pushes), then free flight.  Closed form: p(t) =
    v0/ω_d e^(-ζωt) sin ω_d t; the body leaves where k p + d p' = 0, at the speed
    -p'(t*) = e v0.  The free flight before contact keeps its speed (no damping off
    contact)."""
    v0, d = 0.3, 2e4
    p = make(bump_stop, gap_y=GAP, ky=K_STOP, dy=d, damping_depth=1e-6)
    y, vy, after = impact(p, v0)
    omega = math.sqrt(K_STOP / MASS)
    zeta = d / (2 * math.sqrt(K_STOP * MASS))
    omega_d = omega * math.sqrt(1 - zeta**2)

    def rate(t):
        return v0 * math.exp(-zeta * omega * t) * (
            math.cos(omega_d * t) - zeta * omega / omega_d * math.sin(omega_d * t))

    def push(t):
        return (K_STOP * v0 / omega_d * math.exp(-zeta * omega * t) * math.sin(omega_d * t)
                + d * rate(t))

    t_peak = math.atan2(omega_d, zeta * omega) / omega_d
    t_leave = brentq(push, t_peak, math.pi / omega_d, xtol=1e-14)
    restitution = -rate(t_leave) / v0
    assert 0.3 < restitution < 0.7  # a real share of the energy is dissipated (ζ = 0.45)
    # the 1 µm ramp and the damping force's jump at touch inside a step (d v0 over one
    # step of 30 µm travel; measured 7e-4): 3e-3
    assert -vy[after] / v0 == pytest.approx(restitution, rel=3e-3)
    before = y < GAP - v0 * 1e-4
    assert np.all(vy[: np.argmax(~before)] == pytest.approx(v0, rel=1e-12))


# ---- bad input ------------------------------------------------------------------------------

@pytest.mark.parametrize("module, values, words", [
    (nonlinear_bushing, {"table_y": [[0.0, 0.0], [-0.01, 1e3]]}, ["table_y", "increase"]),
    (nonlinear_bushing, {"table_y": [[-0.01, -1e3], [0.01, 2e3]]}, ["table_y", "preload_y"]),
    (nonlinear_bushing, {"table_y": [[-0.01, 1e3], [0.0, 0.0], [0.01, 1e3]]},
     ["table_y", "negative stiffness"]),
    (nonlinear_bushing, {"table_y": [[0.0, 0.0]]}, ["table_y", "two points"]),
    (nonlinear_bushing, {"table_y": [[0.0, 0.0, 1.0], [0.1, 1.0]]}, ["table_y", "point 0"]),
    (nonlinear_bushing, {"table_y": [[0.0, 0.0], [0.1, float("nan")]]}, ["table_y", "finite"]),
    (nonlinear_bushing, {"table_y": [[0.0, 0.0], [0.1, 1.0]], "ky": 1e6}, ["table_y", "ky"]),
    (nonlinear_bushing, {"preload_y": 1e3}, ["preload_y", "table_y"]),
    (nonlinear_bushing, {"ky": -1.0}, ["ky"]),
    (spring_damper_series, {"cy": 1e4}, ["ksy"]),
    (spring_damper_series, {"ksy": 1e6}, ["ksy", "cy"]),
    (spring_damper_series, {}, ["no damper"]),
    (bump_stop, {"ky": 1e6, "exponent_y": 0.5}, ["exponent_y"]),
    (bump_stop, {"table_y": [[0.001, 0.0], [0.01, 1e3]]}, ["table_y", "[0, 0]"]),
    (bump_stop, {"table_y": [[0.0, 0.0], [0.01, 1e3]], "ky": 1e6}, ["table_y", "ky"]),
    (bump_stop, {"gap_y": 0.01, "dy": 1e3}, ["dy"]),
    (bump_stop, {"gap_y": 0.01}, ["no stop"]),
    (bump_stop, {"gap_y": -0.01, "ky": 1e6}, ["gap_y"]),
])
def test_bad_input_names_template_and_key(module, values, words):
    with pytest.raises(ParameterError) as err:
        make(module, **values)
    message = str(err.value)
    assert "test.toml" in message and "\n" not in message
    # the checks of one field (sign, type) come from trambogie.params and name the key and
    # the file (whose table names the element); the template's own checks name it as well
    if not message.startswith("test.toml: parameter"):
        assert module.TYPE in message
    for word in words:
        assert word in message


@pytest.mark.parametrize("module", [nonlinear_bushing, spring_damper_series, bump_stop])
def test_template_contract(module):
    """Contract §2 of issue 12: KIND, TYPE = the file's name, build, and a frozen keyword-only
    Params whose every field carries a section, a unit and a meaning (what
    --list-parameters shows) and has a default (a direction may be left out)."""
    import dataclasses
    import inspect

    from trambogie.params import describe

    assert module.KIND == "suspension"
    assert module.TYPE == module.__name__.rsplit(".", 1)[1]
    assert list(inspect.signature(module.build).parameters) == [
        "mbs", "marker0", "marker1", "p", "name"]
    assert dataclasses.is_dataclass(module.Params)
    assert module.Params.__dataclass_params__.frozen
    for row in describe(module.Params):
        assert row["section"] == "suspension" and row["unit"] and row["doc"], row
    for f in dataclasses.fields(module.Params):
        assert f.kw_only and f.default is not dataclasses.MISSING, f.name
