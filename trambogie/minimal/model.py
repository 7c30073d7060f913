"""The minimal 2-DOF lateral wheelset model, eqs. (1)–(3), as a first-order system.

Zehetbauer, Edelmann, Plöchl, VSD (2023), doi 10.1080/00423114.2022.2139728.
States x = [y_A, y_R, ẏ_A, ẏ_R] (m, m, m/s, m/s),
lateral coordinates measured from the outer wheel along the wheelset axis (the frame of
:mod:`trambogie.minimal.steady`).  Writing a = Ω² r_C cos γ − Ω² y + ÿ in (1)–(2):

    ÿ_A = [−c_A (y_A − l) − d_A ẏ_A + c_R (y_R − y_A) + d_R (ẏ_R − ẏ_A)] / m_A − Ω² r_C cos γ + Ω² y_A
    ÿ_R = [−c_R (y_R − y_A) − d_R (ẏ_R − ẏ_A) − F_y(ν_y)] / m_R − Ω² r_C cos γ + Ω² y_R
    ν_y = (ẏ_R − V_c) / V_0                                                            (3)

i.e. ẋ = f(x) = A x + b − e_4 F_y(ν_y)/m_R with the constant matrix A and vector b of
:func:`linear_part`.  V_0 = Ω (r_C cos γ − y_R0) and V_c = V_0 sin γ are constants, taken
at the steady state (:func:`trambogie.minimal.steady.steady_state`, exact trigonometric
forms), so that the steady state is an exact equilibrium f(x_0) = 0 and the linearisation
in the falling regime is eq. (7).  F_y is the paper's: the force of the wheel on the rail,
with the sign of ν_y (:func:`trambogie.minimal.laws.lateral_law`; the force on the rim by
the rail, trambogie's sign convention, is −F_y).

Analytic Jacobian: ∂f/∂x = A − e_4 e_4ᵀ (∂F_y/∂ν_y)/(m_R V_0).

Creep laws (names as :data:`trambogie.minimal.laws.LAWS`): "bilinear" (16),
"bilinear_smooth" (16) with the kinks rounded (needs ``smoothing``), "polach" (Polach with
the friction decrease (4)).  The NumPy path (:meth:`MinimalModel.rhs`,
:meth:`MinimalModel.jacobian`) evaluates the laws of :mod:`trambogie.creep`; the compiled
kernel used by the integrator (:func:`integrate_rk4`) evaluates the force on the rim by the
rail, −F_y, with the same scalar kernels that :mod:`trambogie.creep` evaluates over arrays
(:func:`trambogie.creep.bilinear_branch_nb`, :func:`trambogie.creep.smoothed_bilinear_nb`,
Polach's :func:`trambogie.contact.polach.polach_lateral_nb`), the bilinear law branch by
branch (regime-locked, below); the tests check the two paths against each other.

Integrator: classical fixed-step RK4.  The bilinear law has kinks at ν_y = ±ν_yc; across
a kink the solution's third derivative jumps and plain RK4 drops to O(h³) there.  The
kernel therefore integrates each regime of the law with that regime's affine branch
extended beyond the kink ("regime-locked" evaluation), detects a step whose end lies in
another regime, locates the crossing time by regula falsi (Illinois) on the step fraction
θ so that ν_y(RK4(x, θh)) = ±ν_yc, steps to it and continues with the new branch.  This
restores fourth order (verified in tests/test_minimal_simulate.py).  A crossing and
re-crossing inside one step (grazing the kink) is not detected; its effect is of higher
order in h.  The other two laws need no event location: the smoothed law is C^∞, and in
Polach's law the |ν| of (4) enters the force only through a term ∝ ν³|ν| (μ cancels at
first order in ε), so F is C³ at ν = 0 — and the simulated cycles never reach ν = 0.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numba
import numpy as np

from trambogie.contact.polach import polach_lateral_nb
from trambogie.creep import (
    bilinear_branch_nb,
    bilinear_regime_nb,
    polach_stiffness,
    smoothed_bilinear_nb,
)
from trambogie.minimal.laws import LAWS, lateral_law
from trambogie.minimal.params import MinimalParams
from trambogie.minimal.steady import SteadyState, steady_state
from trambogie.params import ParameterError

__all__ = ["IntegrationInterrupted", "MinimalModel", "build_model", "rhs_and_jacobian",
           "integrate_rk4", "linear_part", "warm_up"]

LAW_IDS = {"bilinear": 0, "bilinear_smooth": 1, "polach": 2}
# indices into the law coefficient vector of the compiled kernel
_FN, _K1, _K2, _K3, _W, _V0, _MU0, _A, _B, _K22, _KA, _KS = range(12)


def linear_part(p: MinimalParams, st: SteadyState) -> tuple[np.ndarray, np.ndarray]:
    """Constant matrix A (4×4, SI) and vector b (m/s²) of ẋ = A x + b − e_4 F_y/m_R."""
    W2 = p.Omega**2
    rc = p.rC * math.cos(p.gamma)
    A = np.zeros((4, 4))
    A[0, 2] = A[1, 3] = 1.0
    A[2] = [-(p.cA + p.cR) / p.mA + W2, p.cR / p.mA, -(p.dA + p.dR) / p.mA, p.dR / p.mA]
    A[3] = [p.cR / p.mR, -p.cR / p.mR + W2, p.dR / p.mR, -p.dR / p.mR]
    b = np.array([0.0, 0.0, p.cA * p.l / p.mA - W2 * rc, -W2 * rc])
    return A, b


@dataclass(frozen=True)
class MinimalModel:
    """Equations (1)–(3) for one parameter set and creep force law.

    Attributes
    ----------
    params : the parameter set.
    law : law name, one of :data:`trambogie.minimal.laws.LAWS`.
    smoothing : rounding width of "bilinear_smooth" [-] (None otherwise).
    steady : steady state (V_0, V_c, y_A0, y_R0, F_y0 …).
    A, b : linear part of the right-hand side (see :func:`linear_part`).
    law_id : integer code of the law for the compiled kernel.
    law_coeffs : (12,) coefficient vector of the compiled kernel.
    """

    params: MinimalParams
    law: str
    smoothing: float | None
    steady: SteadyState
    A: np.ndarray
    b: np.ndarray
    law_id: int
    law_coeffs: np.ndarray

    # -- NumPy path -------------------------------------------------------------------
    @property
    def x0(self) -> np.ndarray:
        """Steady state [y_A0, y_R0, 0, 0] (m, m, m/s, m/s)."""
        return np.array([self.steady.yA0, self.steady.yR0, 0.0, 0.0])

    def creepage(self, vR):
        """ν_y = (ẏ_R − V_c)/V_0 [-], eq. (3); ``vR`` in m/s (scalar or array)."""
        return (np.asarray(vR, dtype=float) - self.steady.Vc) / self.steady.V0

    def creep_force(self, nu):
        """(F_y, ∂F_y/∂ν_y) in N from :mod:`trambogie.creep` (vectorised)."""
        return lateral_law(self.params, self.law, self.smoothing)(nu, self.steady.V0)

    def rhs(self, x) -> np.ndarray:
        """f(x) [m/s, m/s, m/s², m/s²]; ``x`` of shape (4,) or (4, N)."""
        x = np.asarray(x, dtype=float)
        F, _ = self.creep_force(self.creepage(x[3]))
        f = self.A @ x + (self.b if x.ndim == 1 else self.b[:, None])
        f[3] -= F / self.params.mR
        return f

    def jacobian(self, x) -> np.ndarray:
        """Analytic ∂f/∂x, shape (4, 4) for x of shape (4,), (N, 4, 4) for (4, N)."""
        x = np.asarray(x, dtype=float)
        _, dF = self.creep_force(self.creepage(x[3]))
        J = np.broadcast_to(self.A, np.shape(dF) + (4, 4)).copy()
        J[..., 3, 3] -= dF / (self.params.mR * self.steady.V0)
        return J

    # -- compiled path ----------------------------------------------------------------
    def rhs_compiled(self, x) -> np.ndarray:
        """f(x) from the numba kernel (regime chosen from x itself); ``x`` of shape (4,)."""
        x = np.ascontiguousarray(x, dtype=float)
        region = _region(self.law_id, _nu(x, self.steady.V0, self.steady.Vc), self.law_coeffs)
        out = np.empty(4)
        _rhs(x, region, self.A, self.b, self.params.mR, self.steady.V0, self.steady.Vc,
             self.law_id, self.law_coeffs, out)
        return out


def _law_coeffs(p: MinimalParams, st: SteadyState, smoothing: float | None) -> np.ndarray:
    c = np.zeros(12)
    c[_FN], c[_K1], c[_K2], c[_K3] = p.FN, p.k1, p.k2, p.k3
    c[_W] = 0.0 if smoothing is None else smoothing
    c[_V0], c[_MU0], c[_A], c[_B] = st.V0, p.mu0, p.A, p.B
    c[_K22] = polach_stiffness(p.C, p.a, p.b)
    c[_KA], c[_KS] = p.kA, p.kS
    return c


def build_model(params: MinimalParams, law: str = "bilinear",
                smoothing: float | None = None) -> MinimalModel:
    """Assemble the model for a parameter set and law.

    Parameters
    ----------
    params : minimal-model parameters (Table 1 units).
    law : "bilinear", "bilinear_smooth" or "polach".
    smoothing : rounding width of "bilinear_smooth" in creepage [-], required for it.
    """
    if law not in LAW_IDS:
        raise ParameterError(f"unknown creep force law {law!r}; choose one of {', '.join(LAWS)}")
    if law == "bilinear_smooth":
        if smoothing is None or not smoothing > 0:
            raise ParameterError(
                f"law 'bilinear_smooth': 'smoothing' must be a positive creepage, got {smoothing!r}"
            )
    else:
        smoothing = None
    st = steady_state(params, lateral_law(params, law, smoothing))
    A, b = linear_part(params, st)
    return MinimalModel(params, law, smoothing, st, A, b, LAW_IDS[law],
                        _law_coeffs(params, st, smoothing))


def rhs_and_jacobian(params: MinimalParams, law: str = "polach",
                     smoothing: float | None = None):
    """Convenience for continuation: ``(f, jac, x0)`` for ẋ = f(x), states [y_A, y_R, ẏ_A, ẏ_R].

    ``f(x) -> (4,)`` and ``jac(x) -> (4, 4)`` are the NumPy path of :class:`MinimalModel`;
    x0 is the steady state (an equilibrium, f(x0) = 0).  V_0 and V_c are those of the
    steady state of ``params``: rebuild for every new parameter value.
    """
    m = build_model(params, law, smoothing)
    return m.rhs, m.jacobian, m.x0


# ---- compiled kernel ------------------------------------------------------------------
_JIT = dict(cache=True, nogil=True, fastmath=False)


@numba.njit(**_JIT)
def _nu(x, V0, Vc):
    return (x[3] - Vc) / V0


@numba.njit(inline="always", **_JIT)
def _region(law_id, nu, c):
    """Regime of the law at ν: bilinear 0 (ν < −ν_yc), 1 (|ν| ≤ ν_yc), 2 (ν > ν_yc); else 1."""
    if law_id != 0:
        return 1
    return bilinear_regime_nb(nu, c[_FN], c[_K3])


@numba.njit(inline="always", **_JIT)
def _force(law_id, nu, region, c):
    """Creep force on the rim by the rail, −F_y(ν) [N], on the given regime's branch
    (extended beyond its ends): the laws of :mod:`trambogie.creep`."""
    if law_id == 0:
        if region < 0:  # no regime locking: the branch of ν itself
            region = _region(law_id, nu, c)
        return bilinear_branch_nb(nu, region, c[_FN], c[_K1], c[_K2], c[_K3])[0]
    if law_id == 1:
        return smoothed_bilinear_nb(nu, c[_FN], c[_K1], c[_K2], c[_K3], c[_W])[0]
    return polach_lateral_nb(nu, c[_FN], c[_V0], c[_MU0], c[_A], c[_B], c[_K22], c[_KA],
                             c[_KS])[0]


@numba.njit(inline="always", **_JIT)
def _rhs(x, region, A, b, mR, V0, Vc, law_id, c, out):
    for i in range(4):
        out[i] = b[i] + A[i, 0] * x[0] + A[i, 1] * x[1] + A[i, 2] * x[2] + A[i, 3] * x[3]
    out[3] += _force(law_id, (x[3] - Vc) / V0, region, c) / mR


@numba.njit(**_JIT)
def _rk4_step(x, h, region, A, b, mR, V0, Vc, law_id, c, k1, k2, k3, k4, tmp, out):
    _rhs(x, region, A, b, mR, V0, Vc, law_id, c, k1)
    for i in range(4):
        tmp[i] = x[i] + 0.5 * h * k1[i]
    _rhs(tmp, region, A, b, mR, V0, Vc, law_id, c, k2)
    for i in range(4):
        tmp[i] = x[i] + 0.5 * h * k2[i]
    _rhs(tmp, region, A, b, mR, V0, Vc, law_id, c, k3)
    for i in range(4):
        tmp[i] = x[i] + h * k3[i]
    _rhs(tmp, region, A, b, mR, V0, Vc, law_id, c, k4)
    for i in range(4):
        out[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@numba.njit(**_JIT)
def _integrate(x0, region0, xref, h, n_steps, out_every, A, b, mR, V0, Vc, law_id, c, bound,
               locate, out, xend):
    """Fixed-step RK4 with regime switching; returns (steps done, kink crossings, regime).

    Starts from ``x0`` in regime ``region0`` (< -1: the regime of x0's own ν); the
    divergence bound is measured from ``xref``; the final state goes to ``xend``.  So a
    long run is integrated as consecutive calls (chunks) that continue exactly where the
    previous one stopped.  ``locate`` False: plain RK4, every stage evaluates the law's
    branch of its own ν.
    """
    k1 = np.empty(4)
    k2 = np.empty(4)
    k3 = np.empty(4)
    k4 = np.empty(4)
    tmp = np.empty(4)
    xn = np.empty(4)
    xt = np.empty(4)
    x = x0.copy()
    nuc = c[_FN] / c[_K3]
    if not locate:
        region = -1
    elif region0 < -1:
        region = _region(law_id, (x[3] - Vc) / V0, c)
    else:
        region = region0
    for i in range(4):
        out[0, i] = x[i]
    crossings = 0
    k_out = 1
    for step in range(n_steps):
        rem = h
        for attempt in range(4):
            _rk4_step(x, rem, region, A, b, mR, V0, Vc, law_id, c, k1, k2, k3, k4, tmp, xn)
            new_region = _region(law_id, (xn[3] - Vc) / V0, c) if locate else -1
            if new_region == region or attempt == 3:
                for i in range(4):
                    x[i] = xn[i]
                region = new_region
                break
            # crossing of ν = ν_b inside the step: regula falsi (Illinois) on θ ∈ (0, 1]
            up = new_region > region
            nub = (nuc if region == 1 else -nuc) if up else (-nuc if region == 1 else nuc)
            vb = Vc + V0 * nub
            lo, hi = 0.0, 1.0
            glo, ghi = x[3] - vb, xn[3] - vb
            side = 0
            theta = 1.0
            for _it in range(60):
                theta = lo - glo * (hi - lo) / (ghi - glo)
                _rk4_step(x, theta * rem, region, A, b, mR, V0, Vc, law_id, c,
                          k1, k2, k3, k4, tmp, xt)
                g = xt[3] - vb
                if abs(g) <= 1e-14 * (abs(vb) + 1e-3) or hi - lo < 1e-15:
                    break
                if (g > 0.0) == (ghi > 0.0):
                    hi, ghi = theta, g
                    if side == 1:
                        glo *= 0.5
                    side = 1
                else:
                    lo, glo = theta, g
                    if side == -1:
                        ghi *= 0.5
                    side = -1
            for i in range(4):
                x[i] = xt[i]
            rem -= theta * rem
            region = region + 1 if up else region - 1
            crossings += 1
            if rem <= 1e-12 * h:
                break
        ok = True
        for i in range(4):
            if not math.isfinite(x[i]):
                ok = False
        if not ok or abs(x[1] - xref[1]) > bound or abs(x[0] - xref[0]) > bound:
            for i in range(4):
                xend[i] = x[i]
            return step + 1, crossings, region
        if (step + 1) % out_every == 0:
            for i in range(4):
                out[k_out, i] = x[i]
            k_out += 1
    for i in range(4):
        xend[i] = x[i]
    return n_steps, crossings, region


# steps per call of the compiled kernel: 2^17 steps take about 50 ms, so that Ctrl-C (which
# Python sees only between calls) and the progress report respond within a fraction of a second
CHUNK_STEPS = 1 << 17


class IntegrationInterrupted(KeyboardInterrupt):
    """Ctrl-C between two chunks of :func:`integrate_rk4`.

    ``partial`` holds what was integrated: (states, steps done, kink crossings) as the
    function returns them, the rows not reached being NaN.
    """

    def __init__(self, partial: tuple[np.ndarray, int, int]) -> None:
        super().__init__("integration interrupted")
        self.partial = partial


def integrate_rk4(model: MinimalModel, x0, step: float, n_steps: int, out_every: int = 1,
                  bound: float = 1.0, locate_kinks: bool = True,
                  progress: Callable[[int], None] | None = None
                  ) -> tuple[np.ndarray, int, int]:
    """Integrate ẋ = f(x) from x0 with the compiled fixed-step RK4 (regime-switching).

    The steps are taken in chunks of ``CHUNK_STEPS`` (a multiple of ``out_every``), each
    continuing from the state and creep-law regime where the previous one ended, so that
    the result does not depend on the chunking.

    Parameters
    ----------
    model : the assembled model.
    x0 : (4,) initial state [m, m, m/s, m/s].
    step : time step h [s].
    n_steps : number of steps.
    out_every : store every ``out_every``-th state (the initial state is row 0).
    bound : stop when |y_A − y_A(0)| or |y_R − y_R(0)| exceeds it [m] (divergence guard).
    locate_kinks : locate the bilinear law's kink crossings (default); False gives plain
        RK4 (for the convergence comparison only).
    progress : called with the number of steps done after every chunk.

    Returns
    -------
    states : (n_steps // out_every + 1, 4) stored states (rows after a stop are NaN).
    steps_done : number of steps completed (< n_steps if stopped by non-finite state/bound).
    crossings : number of kink crossings located (bilinear law).

    Raises
    ------
    IntegrationInterrupted : on Ctrl-C, with the states integrated so far.
    """
    if not (step > 0 and math.isfinite(step)):
        raise ParameterError(f"integrator step must be positive and finite, got {step!r}")
    if n_steps < 0 or out_every < 1:
        raise ParameterError("n_steps must be >= 0 and out_every >= 1")
    x0 = np.ascontiguousarray(x0, dtype=float)
    out = np.full((n_steps // out_every + 1, 4), np.nan)
    out[0] = x0
    st = model.steady
    chunk = max(1, CHUNK_STEPS // out_every) * out_every
    x, region, xend = x0.copy(), -2, np.empty(4)
    done = crossings = 0
    try:
        while done < n_steps:
            n = min(chunk, n_steps - done)
            row = done // out_every
            steps, cross, region = _integrate(
                x, region, x0, float(step), int(n), int(out_every), model.A, model.b,
                model.params.mR, st.V0, st.Vc, model.law_id, model.law_coeffs, float(bound),
                bool(locate_kinks), out[row:row + n // out_every + 1], xend)
            done += steps
            crossings += cross
            if steps < n:
                break  # stopped: non-finite state or beyond the bound
            x = xend.copy()
            if progress is not None:
                progress(done)
    except KeyboardInterrupt:
        raise IntegrationInterrupted((out, done, crossings)) from None
    return out, int(done), int(crossings)


def warm_up() -> float:
    """Compile (or load from numba's on-disk cache) the integrator kernel; return the seconds
    it took (0 once done in this process).  Lets callers time a simulation without the
    one-off JIT cost."""
    if _integrate.signatures:
        return 0.0
    t0 = time.perf_counter()
    z4 = np.zeros(4)
    _integrate(z4, -2, z4, 1e-3, 0, 1, np.zeros((4, 4)), z4, 1.0, 1.0, 0.0, 0, np.ones(12), 1.0,
               True, np.zeros((1, 4)), np.zeros(4))
    return time.perf_counter() - t0
