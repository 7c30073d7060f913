"""The lateral creep force law of the minimal model as a callable ``law(nu, V0) -> (F, dF/dnu)``.

Selects one of the laws of :mod:`trambogie.creep` with the parameters of a
:class:`~trambogie.minimal.params.MinimalParams` and returns the paper's F_y(ν_y) of
eqs. (2) and (16): the force of the wheel ON THE RAIL, with the sign of ν_y.  It is minus
the force on the wheel by the rail that :mod:`trambogie.creep` (trambogie's one sign
convention, :mod:`trambogie.contact.tangential`) returns; this is the one place where the
minimal model turns one into the other, so that its equations read as in the paper
(ÿ_R = [... − F_y]/m_R) and its reported F_y0, ∂F_y/∂ν_y are the paper's.

* ``"bilinear"`` — eq. (16) with k_1, k_2, k_3, F_N;
* ``"bilinear_smooth"`` — eq. (16) rounded over ``smoothing`` (creepage units);
* ``"polach"`` — Polach's law with the friction decrease (4), μ0, A, B, C, a, b, k_A, k_S.

The rolling speed V0 enters only Polach's law (slip velocity w = |ν| V_0).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from trambogie.creep import bilinear_force, polach_force, smoothed_bilinear_force
from trambogie.minimal.params import MinimalParams
from trambogie.params import ParameterError

LAWS = ("bilinear", "bilinear_smooth", "polach")
Law = Callable[[np.ndarray | float, float], tuple[np.ndarray, np.ndarray]]


def lateral_law(p: MinimalParams, name: str = "bilinear", smoothing: float | None = None) -> Law:
    """Return ``law(nu, V0) -> (F, dF/dnu)`` for the named creep force law.

    The bilinear laws check their k1, k2 against the friction limit first
    (:meth:`MinimalParams.check_bilinear_law`).
    """
    if name in ("bilinear", "bilinear_smooth"):
        p.check_bilinear_law()
    if name == "bilinear":
        return _on_rail(lambda nu, V0: bilinear_force(nu, p.FN, p.k1, p.k2, p.k3))
    if name == "bilinear_smooth":
        if smoothing is None or not smoothing > 0:
            raise ParameterError(
                f"law 'bilinear_smooth': smoothing width must be a positive creepage, got {smoothing!r}"
            )
        return _on_rail(lambda nu, V0: smoothed_bilinear_force(nu, p.FN, p.k1, p.k2, p.k3,
                                                               smoothing))
    if name == "polach":
        return _on_rail(lambda nu, V0: polach_force(
            nu, p.FN, V0, p.mu0, p.A, p.B, p.C, p.a, p.b, p.kA, p.kS
        ))
    raise ParameterError(f"unknown creep force law {name!r}; choose one of {', '.join(LAWS)}")


def _on_rail(on_wheel: Law) -> Law:
    """The paper's F_y = −(force on the wheel) and its gradient (module docstring)."""
    def law(nu, V0):
        F, dF = on_wheel(nu, V0)
        return -F, -dF
    return law
