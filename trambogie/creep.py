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

import numpy as np
from numpy.typing import ArrayLike

from trambogie.contact.polach import friction_and_slope_nb, polach_lateral_array_nb


def _ramp_soft(x: np.ndarray, w: float) -> tuple[np.ndarray, np.ndarray]:
    """Softplus ramp w·ln(1 + e^(x/w)) and its derivative (logistic), overflow-safe."""
    z = x / w
    value = w * np.logaddexp(0.0, z)
    slope = 0.5 * (1.0 + np.tanh(0.5 * z))
    return value, slope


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
    dF : dF/dν [N]: −k_1 k_3 for |ν| < ν_yc, −k_2 k_3 beyond (the left-hand value at the
        kink is not special-cased: at |ν| = ν_yc exactly the linear-regime slope is returned).
    """
    nu = np.asarray(nu, dtype=float)
    x = np.abs(nu) * (k3 / FN)
    linear = x <= 1.0
    g = np.where(linear, k1 * x, k1 + k2 * (x - 1.0))
    F = np.sign(nu) * FN * g
    dF = np.where(linear, k1 * k3, k2 * k3)
    return -F, -dF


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
    nu = np.asarray(nu, dtype=float)
    x = nu * (k3 / FN)
    w = width * (k3 / FN)
    r_plus, s_plus = _ramp_soft(x - 1.0, w)
    r_minus, s_minus = _ramp_soft(-x - 1.0, w)
    F = FN * (k1 * x + (k2 - k1) * (r_plus - r_minus))
    dF = k3 * (k1 + (k2 - k1) * (s_plus + s_minus))
    return -F, -dF


def friction_coefficient(w: ArrayLike, mu0: float, A: float, B: float):
    """Friction falling with slip velocity, eq. (4): returns (μ, dμ/dw).

    Parameters
    ----------
    w : slip velocity [m/s], w >= 0.
    mu0 : friction coefficient at zero slip velocity [-].
    A : ratio μ∞/μ0 [-].
    B : coefficient of exponential friction decrease [s/m].
    """
    w = np.asarray(w, dtype=float)
    mu, dmu = np.frompyfunc(lambda v: friction_and_slope_nb(v, mu0, A, B), 1, 2)(w)
    return np.asarray(mu, dtype=float), np.asarray(dmu, dtype=float)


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
    nu = np.asarray(nu, dtype=float)
    flat = np.ascontiguousarray(nu.ravel())
    F, dF = np.empty_like(flat), np.empty_like(flat)
    k22 = (8.0 / 3.0) * C * a * a * b
    polach_lateral_array_nb(flat, float(FN), float(V0), float(mu0), float(A), float(B),
                            float(k22), float(kA), float(kS), F, dF)
    return F.reshape(nu.shape), dF.reshape(nu.shape)
