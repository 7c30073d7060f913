"""Hertzian normal contact of two elastic bodies with an elliptic contact area.

Geometry and sign convention (written once here; :mod:`trambogie.contact.tangential` links
to it).  In the contact frame x points in the rolling direction, y laterally and z along
the contact normal.  Near the initial contact point the undeformed gap is

    h(x, y) = A x² + B y²,     A, B > 0  [1/m]

with the *relative* principal curvatures A = (1/R_wheel,x + 1/R_rail,x)/2 and
B = (1/R_wheel,y + 1/R_rail,y)/2 (a concave rail or wheel radius counts negative).  The
contact ellipse has semi-axis ``a`` along x and ``b`` along y; the larger semi-axis lies in
the direction of the smaller relative curvature.  The approach δ > 0 is the mutual
approach of distant points of the two bodies (penetration of the undeformed surfaces).

Equations (Johnson, *Contact Mechanics*, 1985, §3.4 and §4.2, eqs. 3.63-3.64 and 4.39-4.41;
Hertz 1882).  Let a1 ≥ b1 be the semi-axes along the directions of the smaller curvature
A1 = min(A, B) and the larger B1 = max(A, B), k = b1/a1 and m = e² = 1 − k².  With the
complete elliptic integrals K(m), E(m) (SciPy's parameter convention, m = e²):

    B1/A1 = [K(m) − D(m)] / [(1 − m) D(m)],    D(m) = (K(m) − E(m)) / m        (shape)
    a1³   = 3 N D(m) / (2 π A1 E*)                                               (size)
    p_max = 3 N / (2 π a1 b1)
    δ     = 3 N K(m) / (2 π a1 E*)

The shape equation is solved for k by Brent's method (no table).  For m → 0 the ratio
D(m) is evaluated from its series, D = (π/2)(1/2 + 3m/16 + 15m²/128 + 175m³/2048 + ...),
which removes the cancellation in K − E.  Both bodies have the same elastic constants
(shear modulus G, Poisson's ratio ν), so the contact modulus is

    E* = E / (2 (1 − ν²)) = G / (1 − ν),    1/E* = (1−ν1²)/E1 + (1−ν2²)/E2.

Since a, b ∝ N^(1/3) and δ ∝ N^(2/3), the normal force as a function of the approach is

    N(δ) = K_H δ^(3/2),   K_H = (2 π E*/3) √(D/A1) / K(m)^(3/2),   dN/dδ = (3/2) K_H δ^(1/2),

the nonlinear normal stiffness for the multibody model.  Sphere limit A = B = 1/(2R):
a = b = (3 N R / (4 E*))^(1/3), δ = a²/R, K_H = (4/3) E* √R.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numba
import numpy as np
from scipy.optimize import brentq
from scipy.special import ellipe, ellipkm1

# Smallest semi-axis ratio b1/a1 the shape equation is solved for: the ratio of relative
# curvatures is then about 1e7, far beyond any wheel-rail contact (flange contact ~1e3).
MIN_AXIS_RATIO = 1e-5
_SERIES_LIMIT = 1e-3  # below this m the series of D(m) is used (error < m^4 ~ 1e-12)


def contact_modulus(G: float, poisson: float) -> float:
    """Contact modulus E* = G / (1 − ν) [Pa] of two bodies of the same material.

    Parameters
    ----------
    G : shear modulus [Pa].
    poisson : Poisson's ratio ν [-], 0 <= ν <= 0.5 (0.5: incompressible, E* = 2 G).
    """
    if not G > 0:
        raise ValueError(f"shear modulus G must be positive, got {G!r}")
    if not 0.0 <= poisson <= 0.5:
        raise ValueError(f"Poisson's ratio must be in [0, 0.5], got {poisson!r}")
    return G / (1.0 - poisson)


def _elliptic_terms(k: float) -> tuple[float, float, float]:
    """Return (m, K(m), D(m) = (K − E)/m) for the axis ratio k = b1/a1 in (0, 1]."""
    p = k * k  # complementary parameter 1 − m, kept exact for slender ellipses
    m = 1.0 - p
    K = float(ellipkm1(p))
    if m < _SERIES_LIMIT:
        D = 0.5 * math.pi * (0.5 + m * (3.0 / 16.0 + m * (15.0 / 128.0 + m * 175.0 / 2048.0)))
    else:
        D = (K - float(ellipe(m))) / m
    return m, K, D


def _curvature_ratio(k: float) -> float:
    """B1/A1 produced by an ellipse of axis ratio k = b1/a1 (the shape equation)."""
    m, K, D = _elliptic_terms(k)
    return (K - D) / ((1.0 - m) * D)


def axis_ratio(A: float, B: float) -> float:
    """Semi-axis ratio b1/a1 <= 1 of the Hertz ellipse for relative curvatures A, B [1/m].

    Solves the exact shape equation of the module docstring for k = b1/a1 by Brent's
    method on log k; b1 lies along the larger curvature.
    """
    if not (A > 0 and B > 0 and math.isfinite(A) and math.isfinite(B)):
        raise ValueError(f"relative curvatures must be positive and finite, got A={A!r}, B={B!r}")
    ratio = max(A, B) / min(A, B)
    if ratio - 1.0 < 1e-12:
        return 1.0
    if ratio > _curvature_ratio(MIN_AXIS_RATIO):
        raise ValueError(
            f"curvature ratio {ratio:.3g} too large: contact ellipse more slender than "
            f"b/a = {MIN_AXIS_RATIO}"
        )
    target = math.log(ratio)

    def residual(t: float) -> float:
        return math.log(_curvature_ratio(math.exp(t))) - target

    t = brentq(residual, math.log(MIN_AXIS_RATIO), 0.0, xtol=1e-14, rtol=1e-14)
    return math.exp(t)


def relative_curvatures(
    wheel_long: float, wheel_lat: float, rail_long: float = 0.0, rail_lat: float = 0.0
) -> tuple[float, float]:
    """Relative curvatures (A, B) [1/m] of the gap h = A x² + B y² from the bodies' ones.

    Parameters
    ----------
    wheel_long, wheel_lat : principal normal curvatures of the wheel surface at the contact
        point in the rolling (x) and lateral (y) directions [1/m], positive where the
        surface is convex (for a wheel of rolling radius r at contact angle δ,
        wheel_long = cos δ / r by Meusnier's theorem; a concave (hollow) profile is < 0).
    rail_long, rail_lat : the same for the rail (0 along a straight rail; the rail head's
        crown curvature laterally, negative for a concave flank or groove).

    The principal directions of both bodies are assumed aligned with x, y (small yaw).
    Raises ValueError if the surfaces are not locally convex against each other
    (A <= 0 or B <= 0): conformal contact is outside Hertz's theory.
    """
    A = 0.5 * (wheel_long + rail_long)
    B = 0.5 * (wheel_lat + rail_lat)
    if not (A > 0 and B > 0):
        raise ValueError(
            f"relative curvatures A = {A!r}, B = {B!r} 1/m must be positive (non-conformal "
            "contact) for Hertz's theory"
        )
    return A, B


@dataclass(frozen=True)
class HertzConstants:
    """Force-independent Hertz constants of one contact (curvatures and material fixed).

    Every quantity scales with the normal force N [N] as a = a1 N^(1/3), b = b1 N^(1/3),
    δ = δ1 N^(2/3), so these constants can be computed once per contact geometry and used
    every time step.

    Attributes
    ----------
    A, B : relative curvatures along x (rolling) and y (lateral) [1/m].
    E_star : contact modulus [Pa].
    axis_ratio_ab : a/b [-] (>1 when the ellipse is long in the rolling direction).
    a_unit, b_unit : semi-axes along x and y at N = 1 N [m N^(-1/3)].
    approach_unit : approach at N = 1 N [m N^(-2/3)].
    stiffness : K_H in N = K_H δ^(3/2) [N m^(-3/2)].
    """

    A: float
    B: float
    E_star: float
    axis_ratio_ab: float
    a_unit: float
    b_unit: float
    approach_unit: float
    stiffness: float

    def semi_axes(self, normal_force: float) -> tuple[float, float]:
        """Semi-axes (a along x, b along y) [m] at normal force N [N] >= 0."""
        c = _cbrt_nonneg(normal_force)
        return self.a_unit * c, self.b_unit * c

    def approach(self, normal_force: float) -> float:
        """Approach δ [m] for a normal force N [N] >= 0."""
        return self.approach_unit * _cbrt_nonneg(normal_force) ** 2

    def normal_force(self, approach: float) -> float:
        """Normal force N = K_H δ^(3/2) [N] for an approach δ [m] (0 for δ <= 0)."""
        return self.stiffness * approach * math.sqrt(approach) if approach > 0.0 else 0.0

    def normal_force_and_stiffness(self, approach: float) -> tuple[float, float]:
        """(N [N], dN/dδ [N/m]) at approach δ [m]; both 0 for δ <= 0 (separation)."""
        if approach <= 0.0:
            return 0.0, 0.0
        root = math.sqrt(approach)
        return self.stiffness * approach * root, 1.5 * self.stiffness * root

    def max_pressure(self, normal_force: float) -> float:
        """Maximum contact pressure p_max = 3N/(2π a b) [Pa]."""
        if normal_force <= 0.0:
            return 0.0
        a, b = self.semi_axes(normal_force)
        return 1.5 * normal_force / (math.pi * a * b)


def _cbrt_nonneg(x: float) -> float:
    if x < 0.0:
        raise ValueError(f"normal force must be non-negative, got {x!r}")
    return x ** (1.0 / 3.0)


def hertz_constants(A: float, B: float, G: float, poisson: float) -> HertzConstants:
    """Hertz constants for relative curvatures A (along x), B (along y) [1/m].

    Parameters
    ----------
    A, B : relative principal curvatures of the gap h = A x² + B y² [1/m], > 0.
    G : shear modulus of wheel and rail [Pa].
    poisson : Poisson's ratio [-].
    """
    E_star = contact_modulus(G, poisson)
    k = axis_ratio(A, B)
    A1 = min(A, B)
    _, K, D = _elliptic_terms(k)
    major = (3.0 * D / (2.0 * math.pi * A1 * E_star)) ** (1.0 / 3.0)
    minor = k * major
    a_unit, b_unit = (major, minor) if A <= B else (minor, major)
    approach_unit = 3.0 * K / (2.0 * math.pi * major * E_star)
    stiffness = (2.0 * math.pi * E_star / 3.0) * math.sqrt(D / A1) / K**1.5
    return HertzConstants(A, B, E_star, a_unit / b_unit, a_unit, b_unit, approach_unit, stiffness)


@dataclass(frozen=True)
class HertzContact:
    """Hertz solution at one normal force: semi-axes a (x), b (y) [m], p_max [Pa],
    approach δ [m], normal force N [N] and the tangent stiffness dN/dδ [N/m]."""

    a: float
    b: float
    p_max: float
    approach: float
    normal_force: float
    tangent_stiffness: float


def hertz_contact(A: float, B: float, normal_force: float, G: float, poisson: float) -> HertzContact:
    """Solve the Hertz problem for a given normal force N [N] > 0 (see module docstring)."""
    if not normal_force > 0:
        raise ValueError(f"normal force must be positive, got {normal_force!r}")
    hc = hertz_constants(A, B, G, poisson)
    a, b = hc.semi_axes(normal_force)
    delta = hc.approach(normal_force)
    _, dN = hc.normal_force_and_stiffness(delta)
    return HertzContact(a, b, hc.max_pressure(normal_force), delta, normal_force, dN)


def hertz_from_approach(A: float, B: float, approach: float, G: float, poisson: float) -> HertzContact:
    """Solve the Hertz problem for a given approach δ [m] > 0."""
    if not approach > 0:
        raise ValueError(f"approach must be positive, got {approach!r}")
    hc = hertz_constants(A, B, G, poisson)
    N, dN = hc.normal_force_and_stiffness(approach)
    a, b = hc.semi_axes(N)
    return HertzContact(a, b, hc.max_pressure(N), approach, N, dN)


# ---- tabulated constants for compiled callers (the multibody contact kernel) -------------
HERTZ_LOG_RATIO = (-9.0, 9.0, 0.025)  # ln(B/A) grid of HertzTable: lo, hi, step


@numba.njit(cache=True)
def hertz_table_nb(lo: float, step: float, a_tab, b_tab, k_tab, A: float, B: float):
    """(a_unit [m N^-1/3], b_unit, K_H [N m^-3/2]) from a :class:`HertzTable`'s arrays.

    Linear interpolation in ln(B/A) (clamped to the table), then the exact scaling of
    Hertz's formulas with the curvature: a, b ∝ A^(-1/3), K_H ∝ A^(-1/2).  A, B > 0.
    """
    n = a_tab.shape[0]
    x = (math.log(B / A) - lo) / step
    x = min(max(x, 0.0), n - 1.000001)
    i = int(x)
    t = x - i
    sa = A ** (-1.0 / 3.0)
    a_unit = (a_tab[i] + t * (a_tab[i + 1] - a_tab[i])) * sa
    b_unit = (b_tab[i] + t * (b_tab[i + 1] - b_tab[i])) * sa
    stiff = (k_tab[i] + t * (k_tab[i + 1] - k_tab[i])) / math.sqrt(A)
    return a_unit, b_unit, stiff


class HertzTable:
    """Hertz constants of :func:`hertz_constants` tabulated over the curvature ratio q = B/A
    (the shape depends on q only), for compiled callers (:func:`hertz_table_nb`).

    At A = 1 1/m the table holds a_unit, b_unit and K_H; for a curvature A the scaling
    a, b ∝ A^(-1/3), K_H ∝ A^(-1/2) of Hertz's formulas (all curvatures multiplied by A)
    restores them exactly.  Linear interpolation in ln q with step 0.025: relative error
    below 1e-4 (tests/test_bogie_model.py); exact at the nodes; q is clamped to
    [e^-9, e^9] (axis ratios beyond any wheel-rail contact).
    """

    def __init__(self, G: float, poisson: float) -> None:
        lo, hi, step = HERTZ_LOG_RATIO
        self.lo, self.step = lo, step
        self.n = int(round((hi - lo) / step)) + 1
        consts = [hertz_constants(1.0, math.exp(lo + i * step), G, poisson)
                  for i in range(self.n)]
        self.a = np.array([hc.a_unit for hc in consts])
        self.b = np.array([hc.b_unit for hc in consts])
        self.k = np.array([hc.stiffness for hc in consts])

    def constants(self, A: float, B: float) -> tuple[float, float, float]:
        """(a_unit [m N^-1/3], b_unit, K_H [N m^-3/2]) for curvatures A, B [1/m] > 0."""
        return hertz_table_nb(self.lo, self.step, self.a, self.b, self.k, float(A), float(B))


@lru_cache(maxsize=8)
def hertz_table(G: float, poisson: float) -> HertzTable:
    """Cached :class:`HertzTable` per material (shear modulus G [Pa], Poisson's ratio)."""
    return HertzTable(G, poisson)
