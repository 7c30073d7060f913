"""One interface to the tangential wheel-rail contact: FASTSIM, Polach, linear theory.

Sign convention (the one place where it is written; hertz.py defines a, b, A, B)
-------------------------------------------------------------------------------------
Contact frame at the contact point: x in the rolling direction (direction of travel of the
contact point along the rail), z the contact normal pointing from the rail INTO the wheel,
y = z × x (to the left of the direction of travel for a tread contact).  The semi-axis a
lies along x, b along y.

Creepages (CONTACT / Kalker convention), V the rolling speed [m/s] (> 0):

    ξ = (v_wheel − v_rail)·x / V            longitudinal creepage [-]
    η = (v_wheel − v_rail)·y / V            lateral creepage [-]
    φ = (ω_wheel − ω_rail)·z / V            spin creepage [1/m]

where v are the velocities of the material points of wheel and rail at the contact point
and ω the angular velocities.  The rigid slip at a point (x, y) of the contact area is
then (ξ − φ y, η + φ x) (per unit rolling distance).

Forces: Fx, Fy [N] and the spin moment Mz [N m] about the contact point, exerted BY THE
RAIL ON THE WHEEL, in the contact frame.  They oppose the slip: in the linear theory
Fx = −G ab C11 ξ, Fy = −G ab (C22 η + √(ab) C23 φ), Mz = −G (ab)^(3/2)(−C23 η + √(ab) C33 φ)
(:mod:`trambogie.contact.kalker`).  The force on the rail is the opposite.

Methods
-------
* ``"fastsim"``: Kalker's FASTSIM (:mod:`trambogie.contact.fastsim`) with the parabolic
  (``bound="parabolic"``, Kalker's original) or the elliptic (Hertzian) traction bound,
  flexibilities "blended" (default: L1, L2, L3 at small creepage, one combined L at large
  creepage, as CONTACT), "three" (L1, L2, L3) or "weighted" (Kalker's single L); mx × my
  grid, the traction bound normalised to the normal force on that grid (a sliding
  contact carries exactly μ N).
* ``"polach"``: Polach's method with spin and falling friction
  (:mod:`trambogie.contact.polach`); Mz = 0.
* ``"linear"``: Kalker's linear theory (no friction limit).

Friction μ(w) = μ0 [(1 − A) e^(−B w) + A] with the slip velocity w [m/s] (A = 1 or B = 0:
constant μ0).  For the multibody model, :func:`creep_forces_nb` is a compiled entry point
with plain floats in and a tuple out (also callable from other numba code).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from trambogie.contact.fastsim import (
    BOUND_ELLIPTIC,
    BOUND_PARABOLIC,
    FLEX_BLENDED,
    FLEX_THREE,
    FLEX_WEIGHTED,
    fastsim_field,
    fastsim_nb,
    model_flexibilities_nb,
)
from trambogie.contact.kalker import linear_creep_forces_nb
from trambogie.contact.polach import friction_nb, polach_nb

METHODS = ("fastsim", "polach", "linear")
BOUNDS = ("parabolic", "elliptic")
FLEXIBILITIES = {"blended": FLEX_BLENDED, "three": FLEX_THREE, "weighted": FLEX_WEIGHTED}

# integer codes of creep_forces_nb
METHOD_POLACH = 0
METHOD_FASTSIM = 1
METHOD_FASTSIM_ELLIPTIC = 2
METHOD_LINEAR = 3


@dataclass(frozen=True)
class Friction:
    """Friction falling with slip velocity: μ(w) = μ0 [(1 − A) e^(−B w) + A].

    mu0 : friction coefficient at zero slip velocity [-], > 0.
    A : ratio μ∞/μ0 [-], 0 <= A <= 1 (1: constant friction).
    B : coefficient of exponential friction decrease [s/m], >= 0.
    """

    mu0: float
    A: float = 1.0
    B: float = 0.0

    def __post_init__(self) -> None:
        _require(self.mu0 > 0, "mu0", self.mu0, "must be positive")
        _require(0.0 <= self.A <= 1.0, "A", self.A, "must be in [0, 1]")
        _require(self.B >= 0.0, "B", self.B, "must be non-negative")

    def mu(self, slip_velocity: float) -> float:
        """Friction coefficient at slip velocity w [m/s] (:func:`~trambogie.contact.polach.friction_nb`)."""
        return float(friction_nb(float(slip_velocity), float(self.mu0), float(self.A), float(self.B)))


@dataclass(frozen=True)
class PolachFactors:
    """Polach's (2005) reduction factors in the adhesion (k_A) and slip (k_S) area, in (0, 1]."""

    kA: float = 1.0
    kS: float = 1.0

    def __post_init__(self) -> None:
        _require(0.0 < self.kA <= 1.0, "kA", self.kA, "must be in (0, 1]")
        _require(0.0 < self.kS <= 1.0, "kS", self.kS, "must be in (0, 1]")


@dataclass(frozen=True)
class TractionField:
    """FASTSIM traction distribution on the (my, mx) grid of element centres.

    x, y : element centres [m]; px, py : tangential traction on the wheel [Pa];
    pz : traction bound's pressure [Pa]; slip : True where the element slips;
    element_area : (my, mx) element areas [m²].
    """

    x: np.ndarray
    y: np.ndarray
    px: np.ndarray
    py: np.ndarray
    pz: np.ndarray
    slip: np.ndarray
    element_area: np.ndarray

    @property
    def slip_area(self) -> float:
        """Area of the slip zone [m²]."""
        return float(self.element_area[self.slip].sum())

    @property
    def adhesion_area(self) -> float:
        """Area of the adhesion zone [m²]."""
        return float(self.element_area[~self.slip].sum())


@dataclass(frozen=True)
class CreepResult:
    """Creep forces on the wheel: Fx, Fy [N], Mz [N m]; ``traction`` on request (FASTSIM)."""

    Fx: float
    Fy: float
    Mz: float
    traction: TractionField | None = None


def _require(ok: bool, name: str, value, what: str) -> None:
    if not ok:
        raise ValueError(f"{name} = {value!r} {what}")


def _check_inputs(a, b, normal_force, xi, eta, phi, rolling_speed, G, poisson, grid) -> tuple:
    for name, value in (("a", a), ("b", b), ("G", G)):
        _require(math.isfinite(value) and value > 0, name, value, "must be positive")
    _require(math.isfinite(normal_force) and normal_force >= 0, "normal_force", normal_force,
             "must be non-negative")
    for name, value in (("xi", xi), ("eta", eta), ("phi", phi)):
        _require(math.isfinite(value), name, value, "must be finite")
    _require(math.isfinite(rolling_speed) and rolling_speed >= 0, "rolling_speed",
             rolling_speed, "must be non-negative")
    _require(0.0 <= poisson <= 0.5, "poisson", poisson, "must be in [0, 0.5]")
    mx, my = (grid, grid) if isinstance(grid, (int, np.integer)) else tuple(grid)
    for name, value in (("grid (mx)", mx), ("grid (my)", my)):
        _require(isinstance(value, (int, np.integer)) and value >= 1, name, value,
                 "must be an integer >= 1")
    return int(mx), int(my)


def creep_forces(
    method: str,
    a: float,
    b: float,
    normal_force: float,
    xi: float,
    eta: float,
    phi: float,
    rolling_speed: float,
    friction: Friction,
    G: float,
    poisson: float,
    polach: PolachFactors | None = None,
    grid: int | tuple[int, int] = 20,
    bound: str = "parabolic",
    flexibility: str = "blended",
    detail: bool = False,
) -> CreepResult:
    """Creep forces on the wheel by ``method`` (sign convention: module docstring).

    Parameters
    ----------
    method : "fastsim", "polach" or "linear".
    a, b : contact semi-axes along x (rolling) and y [m].
    normal_force : normal force N [N].
    xi, eta : longitudinal, lateral creepage [-]; phi : spin creepage [1/m].
    rolling_speed : V [m/s]; slip velocity = V × slip, used by the falling friction.
    friction : friction law.
    G : shear modulus [Pa]; poisson : Poisson's ratio [-] (Kalker's coefficients).
    polach : Polach's reduction factors (default k_A = k_S = 1); Polach only.
    grid : FASTSIM grid, mx = my = grid or (mx, my).
    bound : FASTSIM traction bound, "parabolic" or "elliptic".
    flexibility : FASTSIM flexibilities, "blended", "three" (L1, L2, L3) or "weighted"
        (single L); see :mod:`trambogie.contact.fastsim`.
    detail : FASTSIM only: also return the traction field and adhesion/slip areas.

    Raises
    ------
    ValueError naming the offending argument.
    """
    _require(method in METHODS, "method", method, f"must be one of {', '.join(METHODS)}")
    _require(bound in BOUNDS, "bound", bound, f"must be one of {', '.join(BOUNDS)}")
    _require(flexibility in FLEXIBILITIES, "flexibility", flexibility,
             f"must be one of {', '.join(FLEXIBILITIES)}")
    mx, my = _check_inputs(a, b, normal_force, xi, eta, phi, rolling_speed, G, poisson, grid)
    # plain floats: one compiled specialisation of the kernels whatever the caller passes
    a, b, normal_force, xi, eta, phi, rolling_speed, G, poisson = map(
        float, (a, b, normal_force, xi, eta, phi, rolling_speed, G, poisson))
    polach = polach or PolachFactors()
    mu0, fa, fb = float(friction.mu0), float(friction.A), float(friction.B)
    if method == "polach":
        out = polach_nb(normal_force, a, b, xi, eta, phi, rolling_speed, mu0, fa, fb,
                        G, poisson, float(polach.kA), float(polach.kS))
        return CreepResult(*map(float, out))
    if method == "linear":
        return CreepResult(*map(float, linear_creep_forces_nb(a, b, G, poisson, xi, eta, phi)))
    code = BOUND_PARABOLIC if bound == "parabolic" else BOUND_ELLIPTIC
    flex = FLEXIBILITIES[flexibility]
    if not detail:
        out = fastsim_nb(a, b, normal_force, xi, eta, phi, rolling_speed, mu0, fa, fb,
                         G, poisson, mx, my, code, flex)
        return CreepResult(*map(float, out))
    L1, L2, L3 = model_flexibilities_nb(a, b, normal_force, xi, eta, phi, mu0, G, poisson,
                                        flex)
    out, x, y, px, py, pz, slip = fastsim_field(a, b, normal_force, xi, eta, phi,
                                                rolling_speed, mu0, fa, fb, L1, L2, L3,
                                                mx, my, code)
    strip_dx = 2.0 * a * np.sqrt(1.0 - (y[:, :1] / b) ** 2) / mx
    area = np.broadcast_to(strip_dx * (2.0 * b / my), x.shape).copy()
    field = TractionField(x, y, px, py, pz, slip, area)
    return CreepResult(*map(float, out), traction=field)


# explicit signature: one compiled version (integers passed for floats are converted)
_NB_SIGNATURE = "UniTuple(float64, 3)(int64, " + "float64, " * 14 + "int64)"


@njit(_NB_SIGNATURE, cache=True)
def creep_forces_nb(method, a, b, fn, xi, eta, phi, V, mu0, A, B, G, nu, kA, kS, grid):
    """Compiled entry point for the multibody model: plain floats in, (Fx, Fy, Mz) out.

    ``method`` is an integer code: METHOD_POLACH (0), METHOD_FASTSIM (1, parabolic bound,
    blended flexibilities), METHOD_FASTSIM_ELLIPTIC (2), METHOD_LINEAR (3); ``grid`` the
    FASTSIM grid (mx = my).  No input checks: a, b, G > 0, fn >= 0, 0 <= nu <= 0.5.
    Sign convention and units as in :func:`creep_forces`.
    """
    if method == METHOD_POLACH:
        return polach_nb(fn, a, b, xi, eta, phi, V, mu0, A, B, G, nu, kA, kS)
    if method == METHOD_LINEAR:
        return linear_creep_forces_nb(a, b, G, nu, xi, eta, phi)
    bound = BOUND_ELLIPTIC if method == METHOD_FASTSIM_ELLIPTIC else BOUND_PARABOLIC
    return fastsim_nb(a, b, fn, xi, eta, phi, V, mu0, A, B, G, nu, grid, grid, bound,
                      FLEX_BLENDED)
