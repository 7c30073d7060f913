"""Reduction of the detailed bogie to the minimal model's parameters (issue 10 §1).

The paper's Table 1 was derived from its detailed model "so as to meet its two relevant
lateral modes" (Zehetbauer, Edelmann & Plöchl, VSD 2023, minimal-model spec, last section).
This module does the same with our bogie, using the plain library :mod:`trambogie.reduction`:

1. **State.**  The scenario's model after ``settle`` seconds in the curve
   (:func:`trambogie.scenario.runner.settled_in_curve`: static equilibrium 5 cm before the
   curve, then the curve entry; default 0.5 s, after which the quasi-static entry transient
   has decayed, see the settle check of :func:`settle_check`).
2. **Linearisation** (:func:`trambogie.bogie.linear_system.linearise`: Exudyn's M, K, D in
   the constraint null space, contact forces differentiated numerically) twice: as is, and with
   the inner leading contact's velocity dependence removed (its rim velocity frozen,
   :attr:`WheelContact.frozen_velocity`) — "structure only": the minimal model adds that
   contact's creep damping k₂k₃/V₀ itself.  Every other contact keeps its creep forces.
3. **Driving point.**  b = c = the lateral displacement of the inner leading rim's contact
   point per generalised coordinate (rim translation plus r₀ × rotation about the track
   tangent, ``row_rim`` of the linearisation): H(ω) is the lateral receptance there.
4. **Reduction** (:mod:`trambogie.reduction`): H over the band (default 30–150 Hz) from the
   exact decomposition (checked against direct solves), rational fit with residual terms,
   the two dominant modes with near-degenerate ones combined, the 2-DOF chain.
5. **Operating point** for the non-structural values of the parameter file: the angle of
   attack γ of the leading axle, the inner leading tread contact's normal force F_N, its
   rolling speed V₀ (rim centre speed along the track, what the contact law uses), the
   curve radii of the two leading tread contact points (r_C and l), the yaw rate
   Ω = speed × curvature, and the contact's own creep coefficient
   κ = −∂F_lat/∂v_lat [N s/m] (lateral force on the rim per lateral rim velocity, central
   difference of the contact law at the state), the minimal model's k₂k₃/V₀.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trambogie.bogie.linear_system import LinearSystem, linearise
from trambogie.bogie.modes import Linearisation
from trambogie.reduction import (DEFAULT_BAND_HZ, ChainFit, Identification, ModeGroup,
                                 ReductionError, band_grid, chain_from_modes, decompose,
                                 identify_modes, rank_modes)
from trambogie.reduction.identify import DEGENERATE_HZ

SETTLE_S = 0.5          # s in the curve before linearising (see settle_check)
CREEP_DV = 1e-4         # m/s: velocity step of the creep coefficient's central difference
CHECK_POINTS = 7        # direct solves checking the decomposition's receptance


@dataclass(frozen=True)
class OperatingPoint:
    """The detailed model's steady state in the curve at the linearisation (SI units)."""

    time_s: float
    track_s: float
    gamma: float            # rad, angle of attack of the leading axle
    FN: float               # N, normal force of the inner leading tread contact
    creepage: tuple[float, float, float]  # (ξ, η, φ) of that contact [-, -, 1/m]
    V0: float               # m/s, its rolling speed (rim centre along the track)
    Omega: float            # rad/s, yaw rate of the track frame, speed × curvature
    rC: float               # m, curve radius of the outer leading tread contact point
    l: float                # m, radial distance of the two leading tread contact points
    creep_damping: float    # N s/m, κ = −∂F_lat/∂v_lat of the inner leading contact
    outer_flange: bool      # the outer leading wheel is in flange contact

    @property
    def creep_gradient(self) -> float:
        """∂F_y/∂ν_y = κ V₀ [N] (the minimal model's k₂k₃ at this point)."""
        return self.creep_damping * self.V0

    def as_dict(self) -> dict:
        out = {k: getattr(self, k) for k in ("time_s", "track_s", "gamma", "FN", "V0", "Omega",
                                             "rC", "l", "creep_damping", "outer_flange")}
        out["creepage"] = list(self.creepage)
        out["creep_gradient"] = self.creep_gradient
        return out


def _lateral(model, node: int) -> tuple[np.ndarray, float]:
    """Track-lateral unit vector (global) at a node and the track heading there."""
    pos = model.node_pose(node)[0]
    _, _, psi = model.track.project(float(pos[0]), float(pos[1]))
    return np.array([-math.sin(psi), math.cos(psi), 0.0]), psi


def creep_damping(model, wheel: str) -> float:
    """κ = −∂F_lat/∂v_lat [N s/m] of ``wheel``'s contact at the current state (central
    difference over ±``CREEP_DV`` of the rim centre's track-lateral velocity)."""
    contact = model.h.contacts[wheel]
    node = model.h.wheels[wheel].rim_node
    pos, rot, v, w = model.node_pose(node)
    ty, _ = _lateral(model, node)
    args = (tuple(map(float, pos)), tuple(map(float, rot[:, 1])))
    wt = tuple(map(float, w))
    f = [np.dot(contact.evaluate(*args, tuple(map(float, v + sign * CREEP_DV * ty)), wt)[:3], ty)
         for sign in (1.0, -1.0)]
    contact.evaluate(*args, tuple(map(float, v)), wt)  # leave the contact's details at the state
    return float(-(f[0] - f[1]) / (2.0 * CREEP_DV))


def operating_point(model) -> OperatingPoint:
    """The steady state the model is linearised about (module docstring, step 5)."""
    track = model.track
    roles = model.roles
    inner, outer = roles["inner_leading_wheel"], roles["outer_leading_wheel"]
    samples = model.wheel_samples()
    s_in, s_out = samples[inner], samples[outer]
    if not s_in.active[0]:
        raise ReductionError(f"reduction: the inner leading wheel has no tread contact at "
                             f"t = {model.time:.3f} s (lifted?)")
    radius = {}
    for name, smp in ((inner, s_in), (outer, s_out)):
        px, py = (float(x) for x in smp.position[0][:2])
        radius[name] = track.radius_at(track.project(px, py)[1])
    node = model.h.wheels[inner].rim_node
    v = model.node_pose(node)[2]
    _, psi = _lateral(model, node)
    s = model.track_s()
    curvature = abs(track.curvature(s))
    if curvature == 0:
        raise ReductionError(f"reduction: the model is not in the curve (track_s = {s:.2f} m)")
    return OperatingPoint(
        time_s=float(model.time), track_s=float(s), gamma=float(model.angle_of_attack(roles["leading_axle"])),
        FN=float(s_in.normal_force[0]), creepage=tuple(float(x) for x in s_in.creepage[0]),
        V0=float(abs(v[0] * math.cos(psi) + v[1] * math.sin(psi))),
        Omega=float(model.speed * curvature), rC=float(radius[outer]),
        l=float(radius[outer] - radius[inner]), creep_damping=creep_damping(model, inner),
        outer_flange=bool(s_out.active[1]))


def structure_linearisation(model) -> tuple[Linearisation, LinearSystem]:
    """(linearisation as is, the linear system with the inner leading contact's velocity
    frozen: structure only)."""
    lin = Linearisation(model)
    return lin, linearise(model, frozen_velocity=[lin.inner])


@dataclass(frozen=True)
class BogieReduction:
    """What :func:`reduce_model` found (SI units).

    point : operating point; identification : the fitted modes (used for the chain);
    exact : the same ranking from the exact decomposition (the check of the fit);
    chain : the 2-DOF chain; hub_rim_ratio : in-phase hub/rim contact-point amplitude of the
    two modes [-] (exact decomposition; minimal model: y_A/y_R); with_creep : the two modes'
    members' eigenvalues [1/s] of the full linearisation (creep damping included);
    receptance_check : max relative difference of the decomposition's H from direct solves;
    omega, H, H_fit : the band's angular frequencies [rad/s], receptance and fit [m/N].
    """

    point: OperatingPoint
    identification: Identification
    exact: tuple[ModeGroup, ModeGroup]
    exact_groups: tuple[ModeGroup, ...]
    chain: ChainFit
    hub_rim_ratio: tuple[float, float]
    with_creep: tuple[list[complex], list[complex]]
    receptance_check: float
    omega: np.ndarray
    H: np.ndarray
    H_fit: np.ndarray


def _with_creep(dec_full, groups: tuple[ModeGroup, ModeGroup]) -> tuple[list[complex], list[complex]]:
    """Eigenvalues of the full system in each structure mode's frequency window."""
    out = []
    for g in groups:
        f = [m.frequency_hz for m in g.members]
        lo, hi = min(f) - DEGENERATE_HZ, max(f) + DEGENERATE_HZ
        out.append([p.eigenvalue for p in dec_full.in_band(lo, hi)])
    return out[0], out[1]


def reduce_model(model, band_hz: tuple[float, float] = DEFAULT_BAND_HZ, points: int = 601,
                 degenerate_hz: float = DEGENERATE_HZ) -> BogieReduction:
    """Reduce ``model`` (settled in the curve) to the 2-DOF chain (module docstring)."""
    point = operating_point(model)
    lin, frozen = structure_linearisation(model)
    structure = lin.driving_point(frozen)
    dec = decompose(structure, outputs={"hub": frozen.outputs[f"hub_contact_lateral.{lin.inner}"]})
    omega = band_grid(*band_hz, points)
    H = dec.receptance(omega)
    check_w = omega[np.linspace(0, omega.size - 1, CHECK_POINTS).astype(int)]
    direct = structure.receptance(check_w)
    check = float(np.max(np.abs(direct - dec.receptance(check_w))) / np.max(np.abs(direct)))
    ident = identify_modes(omega, H, band_hz, degenerate_hz=degenerate_hz)
    exact, exact_groups = rank_modes(list(dec.pairs), band_hz, float(np.max(np.abs(H))),
                                     degenerate_hz, source="exact decomposition")
    ratio = tuple(dec.transfer_ratio("hub", g.members) for g in exact)
    full = decompose(lin.driving_point())
    chain = chain_from_modes(ident.modes[0].mode, ident.modes[1].mode, Omega=point.Omega)
    return BogieReduction(point, ident, exact, tuple(exact_groups), chain, ratio,  # type: ignore[arg-type]
                          _with_creep(full, exact), check, omega, H,
                          ident.fit.evaluate(omega))


def minimal_values(red: BogieReduction, contact, baseline) -> tuple[dict[str, float], dict[str, str]]:
    """Values and sources of the minimal-model parameter file of a reduction.

    ``contact``: the scenario's contact settings (μ0, A, B, k_A, k_S of the detailed model's
    Polach law); ``baseline``: the minimal parameter set for what the detailed model does not
    provide (k_1, k_3 and Polach's C, a, b).
    """
    pt, ch = red.point, red.chain.chain
    at = f"detailed model at t = {pt.time_s:.3f} s in the curve"
    values = dict(ch.as_dict())
    sources = {k: "reduction (2-DOF chain from the two modes at the inner leading rim contact)"
               for k in values}
    values.update(rC=pt.rC, gamma=pt.gamma, v_outer=pt.Omega * pt.rC, l=pt.l, FN=pt.FN,
                  mu0=contact.mu0, A=contact.A, B=contact.B, kA=contact.kA, kS=contact.kS,
                  k1=baseline.k1, k3=baseline.k3, k2=pt.creep_gradient / baseline.k3,
                  C=baseline.C, a=baseline.a, b=baseline.b)
    sources.update(
        rC=f"curve radius of the outer leading tread contact point, {at}",
        gamma=f"angle of attack of the leading axle, {at}",
        v_outer=f"Omega*rC, Omega = speed x curvature = {pt.Omega:.6g} rad/s",
        l=f"radial distance of the two leading tread contact points, {at}",
        FN=f"normal force of the inner leading tread contact, {at}",
        k2=f"local creep gradient of the inner leading contact: dFy/dnu_y = kappa*V0 = "
           f"{pt.creep_gradient:.5g} N (kappa = {pt.creep_damping:.5g} N s/m, V0 = {pt.V0:.5g} "
           f"m/s), over k3",
        **{k: "scenario [contact], the detailed model's Polach law" for k in
           ("mu0", "A", "B", "kA", "kS")},
        **{k: "not from the detailed model: baseline (Table 1)" for k in ("k1", "k3")},
        **{k: "not from the detailed model (its contact patches are Hertzian per slot): "
              "baseline" for k in ("C", "a", "b")})
    return values, sources


def settle_check(scenario, settle: float, later: float, **kwargs) -> tuple[BogieReduction, BogieReduction]:
    """Reductions of the same run after ``settle`` and ``later`` seconds in the curve."""
    from trambogie.scenario.runner import settled_in_curve
    if not later > settle:
        raise ReductionError(f"reduction: settle check at {later} s must be after {settle} s")
    model = settled_in_curve(scenario, settle)
    first = reduce_model(model, **kwargs)
    model.run(later, max((later - settle) / 10, scenario.settings.step_size), lambda smp: None)
    return first, reduce_model(model, **kwargs)


__all__ = ["BogieReduction", "OperatingPoint", "creep_damping", "operating_point",
           "reduce_model", "settle_check", "structure_linearisation"]
