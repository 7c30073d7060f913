"""One-dimensional creep force laws for pure lateral creepage, with analytic gradients.

These are the laws of the minimal wheelset model (Zehetbauer, Edelmann & Plöchl, VSD 2023,
bilinear and Polach); the general wheel-rail laws with longitudinal, lateral and spin
creepage live in :mod:`trambogie.contact`.  Polach's law is not written here: it is
:func:`trambogie.contact.polach.polach_lateral_nb`, the one implementation of Polach's
method (also used by the multibody contact and the minimal model's compiled kernel).

Sign convention (trambogie's one, :mod:`trambogie.contact.tangential`)
---------------------------------------------------------------------
``nu`` is the lateral creepage ν_y = η of the wheel relative to the rail (dimensionless)
and every law returns the lateral force exerted BY THE RAIL ON THE WHEEL along the lateral
axis y of the contact frame (the wheelset axis in the minimal model), i.e. it opposes the
creepage: F(ν) has the sign of −ν and every law is odd, F(−ν) = −F(ν).  The paper's
F_y(ν_y) of eq. (2) and (16) (sign of ν_y, entering the rim's equation as −F_y) is the
force of the wheel on the rail, −F; :func:`trambogie.minimal.laws.lateral_law` returns it.

All functions accept scalars or arrays (broadcast together) and return ``(F, dF/dnu)``
as float arrays (0-d for scalar input).

Laws
----
* :func:`bilinear_force`: eq. (16), normalised creepage ν' = ν k_3/F_N, linear gradient
  k_1 k_3 of |F| up to ν' = 1, falling gradient k_2 k_3 beyond.
* :func:`smoothed_bilinear_force`: eq. (16) with the kinks at ν' = ±1 rounded by a
  softplus of width ``width`` (in creepage units); it tends to (16) as width → 0, with a
  maximum deviation of width·(k_1 − k_2)·k_3·ln 2 at the kink.  Needed where a smooth
  right-hand side is required (continuation).
* :func:`friction_coefficient`: eq. (4), μ(w) = μ0[(1 − A) e^(−B w) + A], with the slip
  velocity w in m/s (:func:`trambogie.contact.polach.friction_and_slope_nb`).
* :func:`polach_force`: Polach's law (Polach 1999/2005) for pure creepage with the
  friction (4) evaluated at w = |ν| V_0:
  |F| = (2 Q μ/π)[k_A ε/(1 + (k_A ε)²) + arctan(k_S ε)],  ε = (2/3) C π a² b ν / (Q μ),
  i.e. :func:`~trambogie.contact.polach.polach_lateral_nb` with the creep stiffness
  k22 = (8/3) C a² b.  With k_S ≤ k_A ≤ 1 (Polach 2005) |F| < μ Q ≤ μ0 Q for every ν.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import ArrayLike

from trambogie.contact.polach import friction_and_slope_nb, polach_lateral_array_nb


# ---- scalar kernels (numba): the one implementation, also called by the compiled
# integrator of trambogie.minimal.model -------------------------------------------------
@njit(cache=True)
def bilinear_regime_nb(nu: float, FN: float, k3: float) -> int:
    """Regime of eq. (16) at ν: 0 (ν < −ν_yc), 1 (|ν| ≤ ν_yc), 2 (ν > ν_yc); ν_yc = F_N/k_3."""
    nuc = FN / k3
    if nu > nuc:
        return 2
    if nu < -nuc:
        return 0
    return 1


@njit(cache=True)
def bilinear_branch_nb(nu, regime, FN, k1, k2, k3):
    """(F, dF/dν) [N] of eq. (16) on the affine branch of ``regime`` (extended beyond its
    ends, so that an integrator may stay on one branch across the kink); F on the wheel."""
    x = nu * k3 / FN
    if regime == 1:
        return -FN * k1 * x, -k1 * k3
    if regime == 2:
        return -FN * (k1 + k2 * (x - 1.0)), -k2 * k3
    return FN * (k1 + k2 * (-x - 1.0)), -k2 * k3


@njit(cache=True)
def _softplus_nb(z: float) -> tuple[float, float]:
    """ln(1 + e^z) (overflow-safe) and its derivative, the logistic function."""
    slope = 0.5 * (1.0 + math.tanh(0.5 * z))
    if z > 0.0:
        return z + math.log1p(math.exp(-z)), slope
    return math.log1p(math.exp(z)), slope


@njit(cache=True)
def smoothed_bilinear_nb(nu, FN, k1, k2, k3, width):
    """(F, dF/dν) [N] of :func:`smoothed_bilinear_force` at one creepage (no checks)."""
    x = nu * k3 / FN
    w = width * k3 / FN
    r_plus, s_plus = _softplus_nb((x - 1.0) / w)
    r_minus, s_minus = _softplus_nb((-x - 1.0) / w)
    F = FN * (k1 * x + (k2 - k1) * (w * (r_plus - r_minus)))
    dF = k3 * (k1 + (k2 - k1) * (s_plus + s_minus))
    return -F, -dF


@njit(cache=True)
def _bilinear_array_nb(nu, FN, k1, k2, k3, F, dF):
    for i in range(nu.shape[0]):
        F[i], dF[i] = bilinear_branch_nb(nu[i], bilinear_regime_nb(nu[i], FN, k3), FN, k1, k2, k3)


@njit(cache=True)
def _smoothed_array_nb(nu, FN, k1, k2, k3, width, F, dF):
    for i in range(nu.shape[0]):
        F[i], dF[i] = smoothed_bilinear_nb(nu[i], FN, k1, k2, k3, width)


@njit(cache=True)
def _friction_array_nb(w, mu0, A, B, mu, dmu):
    for i in range(w.shape[0]):
        mu[i], dmu[i] = friction_and_slope_nb(w[i], mu0, A, B)


def _on_array(kernel, nu: ArrayLike, *args: float):
    """Evaluate ``kernel(flat_nu, *args, F, dF)`` over ``nu`` of any shape; 0-d for a scalar."""
    nu = np.asarray(nu, dtype=float)
    flat = np.ascontiguousarray(nu.ravel())
    F, dF = np.empty_like(flat), np.empty_like(flat)
    kernel(flat, *map(float, args), F, dF)
    return F.reshape(nu.shape), dF.reshape(nu.shape)


# ---- array functions ------------------------------------------------------------------
def bilinear_force(nu: ArrayLike, FN: float, k1: float, k2: float, k3: float):
    """Bilinear creep force law, eq. (16), extended as an odd function.

    Parameters
    ----------
    nu : lateral creepage ν_y [-].
    FN : normal force F_N [N].
    k1, k2 : slope parameters of regions (I) and (III) [-].
    k3 : creep contact parameter [N]; the critical creepage is ν_yc = F_N/k_3.

    Returns
    -------
    F : creep force on the wheel [N], sign of ``-nu``.
    dF : dF/dν [N]: −k_1 k_3 for |ν| ≤ ν_yc, −k_2 k_3 beyond (at |ν| = ν_yc exactly the
        linear-regime slope is returned).
    """
    return _on_array(_bilinear_array_nb, nu, FN, k1, k2, k3)


def smoothed_bilinear_force(
    nu: ArrayLike, FN: float, k1: float, k2: float, k3: float, width: float
):
    """Bilinear law (16) with the kinks rounded over a creepage ``width`` [-].

    −F/F_N = k_1 ν' + (k_2 − k_1)[r(ν' − 1) − r(−ν' − 1)], r the softplus ramp of width
    w' = width·k_3/F_N in normalised creepage; exactly odd and C^∞.  F is the force on the
    wheel (module docstring).
    """
    if not width > 0:
        raise ValueError(f"smoothing width must be positive, got {width!r}")
    return _on_array(_smoothed_array_nb, nu, FN, k1, k2, k3, width)


def friction_coefficient(w: ArrayLike, mu0: float, A: float, B: float):
    """Friction falling with slip velocity, eq. (4): returns (μ, dμ/dw).

    Parameters
    ----------
    w : slip velocity [m/s], w >= 0.
    mu0 : friction coefficient at zero slip velocity [-].
    A : ratio μ∞/μ0 [-].
    B : coefficient of exponential friction decrease [s/m].
    """
    return _on_array(_friction_array_nb, w, mu0, A, B)


def polach_stiffness(C: float, a: float, b: float) -> float:
    """Lateral creep stiffness k22 = (8/3) C a² b [N] of the 1-D Polach law, from the
    gradient of tangential stress C [N/m^3] and the semi-axes a, b [m]: Polach's
    ε = (2/3) C π a² b ν/(Q μ) is then (π/4) k22 ν/(Q μ) as in the general method."""
    return (8.0 / 3.0) * C * a * a * b


def polach_force(
    nu: ArrayLike,
    FN: float,
    V0: float,
    mu0: float,
    A: float,
    B: float,
    C: float,
    a: float,
    b: float,
    kA: float = 1.0,
    kS: float = 1.0,
):
    """Polach's creep force for pure lateral creepage with falling friction.

    Parameters
    ----------
    nu : lateral creepage ν_y [-].
    FN : normal force Q [N].
    V0 : rolling speed [m/s]; slip velocity w = |ν| V_0 enters eq. (4).
    mu0, A, B : friction law (4).
    C : gradient of tangential stress [N/m^3].
    a, b : contact ellipse semi-axes [m].
    kA, kS : Polach's reduction factors in the adhesion and slip areas (kS <= kA <= 1).

    Returns
    -------
    F, dF/dν in N: the force on the wheel (sign of −ν) and its derivative, from
    :func:`trambogie.contact.polach.polach_lateral_nb`.
    """
    return _on_array(polach_lateral_array_nb, nu, FN, V0, mu0, A, B, polach_stiffness(C, a, b),
                     kA, kS)
