"""Polach's creep force method with spin (1999/2000) and falling friction (2005): the one
implementation, used by :mod:`trambogie.contact.tangential` (the multibody contact), by the
1-D laws of :mod:`trambogie.creep` and by the compiled kernel of the minimal model
(:mod:`trambogie.minimal.model`).

References
----------
* O. Polach, "A fast wheel-rail forces calculation computer code", Vehicle System Dynamics
  33 (Suppl.), 1999, 728-739 (the method with longitudinal, lateral and spin creepage).
* O. Polach, "Creep forces in simulations of traction vehicles running on adhesion
  limit", Wear 258 (2005) 992-1000 (friction falling with slip velocity, reduction
  factors k_A, k_S).

Sign convention (trambogie's one, written out in :mod:`trambogie.contact.tangential`)
-------------------------------------------------------------------------------------
Every force returned here is the force exerted BY THE RAIL ON THE WHEEL, in the contact
frame (x rolling direction, z the normal from the rail into the wheel, y = z × x), and the
creepages are those of the wheel relative to the rail.  Polach writes the magnitudes with
the sign of the creepage; here every force is negated so that it opposes the slip.

Equations:

    s_yC = η + φ a   if |η + φ a| > |η|,   else s_yC = η
    s_C  = √(ξ² + s_yC²),   s = √(ξ² + η²)
    μ    = μ0 [(1 − A) exp(−B w) + A],     w = V s_C  (slip velocity, m/s)
    k_jj = G a b √((C11 ξ/s)² + (C22 η/s)²)               (creep stiffness, N)
    ε    = (π/4) k_jj s_C / (Q μ)        [= (2/3) C π a² b s_C/(Q μ) with C = 3 G c_jj/(8a)]
    F    = (2 Q μ/π) h(ε),   h(ε) = k_A ε / (1 + (k_A ε)²) + arctan(k_S ε)
    Fx   = −F ξ / s_C
    Fy   = −F η / s_C + (9/16) a Q μ K_M [1 + 6.3 (1 − e^(−a/b))] φ / s_C
    ε_M  = (8/3) G b √(ab) C23 s_C / (Q μ [1 + 6.3 (1 − e^(−a/b))])
    δ    = (ε_M² − 1)/(ε_M² + 1),
    K_M  = |ε_M| (δ³/3 − δ²/2 + 1/6) − (1/3) √((1 − δ²)³)

(ε_M is written with s_C as in Polach 1999; some re-implementations use |s_yC| there,
which changes nothing in the linear regime and only the combined ξ-φ case beyond it.)
K_M is evaluated through h = 1 − δ = 2/(ε_M² + 1), δ³/3 − δ²/2 + 1/6 = h²/2 − h³/3 and
1 − δ² = h (2 − h), which avoids cancellation at large ε_M.  At small creepage
(k_A = k_S = 1) this reduces exactly to Kalker's linear theory for Fx, Fy (C11, C22, C23):
dF/ds → G a b c_jj and Fy,spin → −G c³ C23 φ.  Polach's method has no spin moment: Mz = 0.

Pure lateral creepage (ξ = φ = 0, the minimal model's case, :func:`polach_lateral_nb`):
Fy(η) = −(2 Q μ/π) h(ε) with ε = (π/4) k22 η/(Q μ), μ = μ(|η| V), and its analytic
derivative dFy/dη (μ depends on η through the slip velocity).

k_A = k_S = 1 is the 1999 form; the 2005 paper takes k_S <= k_A <= 1 (lower initial slope
(k_A + k_S)/2 of Kalker's and a lower force in the slip area).  The spin term uses the
same μ(w) and is not reduced by k_A, k_S (Polach 2005 treats no spin).
"""

from __future__ import annotations

import math

from numba import njit

from trambogie.contact.kalker import kalker_coefficients_nb


@njit(cache=True)
def friction_and_slope_nb(w: float, mu0: float, A: float, B: float) -> tuple[float, float]:
    """(μ(w), dμ/dw [s/m]) of :func:`friction_nb`."""
    e = math.exp(-B * w)
    return mu0 * ((1.0 - A) * e + A), -mu0 * (1.0 - A) * B * e


@njit(cache=True)
def friction_nb(w: float, mu0: float, A: float, B: float) -> float:
    """μ(w) = μ0 [(1 − A) e^(−B w) + A] for slip velocity w [m/s] (Polach 2005)."""
    return friction_and_slope_nb(w, mu0, A, B)[0]


@njit(cache=True)
def saturation_nb(eps: float, kA: float, kS: float) -> tuple[float, float]:
    """Polach's h(ε) = k_A ε/(1 + (k_A ε)²) + arctan(k_S ε) = F/(2 Q μ/π) and dh/dε."""
    ua = kA * eps
    us = kS * eps
    h = ua / (1.0 + ua * ua) + math.atan(us)
    dh = kA * (1.0 - ua * ua) / (1.0 + ua * ua) ** 2 + kS / (1.0 + us * us)
    return h, dh


@njit(cache=True)
def polach_lateral_nb(eta, fn, V, mu0, A, B, k22, kA, kS):
    """Polach's lateral force for pure lateral creepage and its derivative (ξ = φ = 0).

    Parameters
    ----------
    eta : lateral creepage η [-].  fn : normal force Q [N] (> 0).
    V : rolling speed [m/s]; the slip velocity w = |η| V enters the friction law.
    mu0, A, B : friction law (:func:`friction_nb`).
    k22 : lateral creep stiffness G a b C22 [N] (the 1-D law's (8/3) C a² b).
    kA, kS : reduction factors (kS <= kA <= 1).

    Returns
    -------
    (Fy, dFy/dη) [N]: the force on the wheel by the rail, opposing η (module docstring).
    """
    mu, dmu_dw = friction_and_slope_nb(abs(eta) * V, mu0, A, B)
    # dμ/dη = dμ/dw · V · sign(η); η·dμ/dη = |η| V dμ/dw (continuous at 0).
    dmu = dmu_dw * V * (1.0 if eta > 0.0 else (-1.0 if eta < 0.0 else 0.0))
    K = 0.25 * math.pi * k22 / fn
    eps = K * eta / mu
    deps = (K / mu) * (1.0 - eta * dmu / mu)
    h, dh = saturation_nb(eps, kA, kS)
    scale = 2.0 * fn / math.pi
    return -scale * mu * h, -scale * (dmu * h + mu * dh * deps)


@njit(cache=True)
def polach_lateral_array_nb(eta, fn, V, mu0, A, B, k22, kA, kS, force, slope):
    """:func:`polach_lateral_nb` over a flat array ``eta`` into ``force`` and ``slope``."""
    for i in range(eta.shape[0]):
        force[i], slope[i] = polach_lateral_nb(eta[i], fn, V, mu0, A, B, k22, kA, kS)


@njit(cache=True)
def _spin_factor(eps_m: float) -> float:
    """K_M of Polach's spin term (module docstring), cancellation-free."""
    h = 2.0 / (eps_m * eps_m + 1.0)
    one_minus_d2 = h * (2.0 - h)
    return abs(eps_m) * (0.5 * h * h - h * h * h / 3.0) - math.sqrt(one_minus_d2**3) / 3.0


@njit(cache=True)
def polach_stiff_nb(fn, a, b, k11, k22, k23, xi, eta, phi, V, mu0, A, B, kA, kS):
    """Polach's forces from the linear creep stiffnesses.

    k11 = G a b C11, k22 = G a b C22 [N], k23 = G (ab)^(3/2) C23 [N m].
    Returns (Fx, Fy, Mz) with Mz = 0; see the module docstring.
    """
    if fn <= 0.0:
        return 0.0, 0.0, 0.0
    syc = eta + phi * a
    if abs(syc) <= abs(eta):
        syc = eta
    sc = math.sqrt(xi * xi + syc * syc)
    if sc == 0.0:
        return 0.0, 0.0, 0.0
    mu = friction_nb(V * sc, mu0, A, B)
    qmu = fn * mu
    s = math.sqrt(xi * xi + eta * eta)
    fx = 0.0
    fy = 0.0
    if s > 0.0:
        kjj = math.sqrt((k11 * xi) ** 2 + (k22 * eta) ** 2) / s
        eps = 0.25 * math.pi * kjj * sc / qmu
        force = (2.0 * qmu / math.pi) * saturation_nb(eps, kA, kS)[0]
        fx = -force * xi / sc
        fy = -force * eta / sc
    if phi != 0.0:
        ks = 1.0 + 6.3 * (1.0 - math.exp(-a / b))
        eps_m = (8.0 / 3.0) * k23 * sc / (a * qmu * ks)
        fy += (9.0 / 16.0) * a * qmu * _spin_factor(eps_m) * ks * phi / sc
    return fx, fy, 0.0


@njit(cache=True)
def polach_nb(fn, a, b, xi, eta, phi, V, mu0, A, B, G, nu, kA, kS):
    """Polach's forces with Kalker's coefficients for a/b and ν (compiled, no checks)."""
    c11, c22, c23, _ = kalker_coefficients_nb(a / b, nu)
    gab = G * a * b
    return polach_stiff_nb(fn, a, b, gab * c11, gab * c22, gab * math.sqrt(a * b) * c23,
                           xi, eta, phi, V, mu0, A, B, kA, kS)
