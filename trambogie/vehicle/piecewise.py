"""Piecewise-linear characteristics of suspension elements: checks, evaluation, ramp form.

A characteristic is a table of points ``[[x0, f0], [x1, f1], ...]`` (deflection, force)
with strictly increasing x.  Inside the table it is the linear interpolation; outside it
continues the end segments' slopes (linear extrapolation), so that a deflection beyond the
measured range stays stiff instead of going flat or jumping.

Every such function equals a sum of ramps (the hinge form of a continuous piecewise-linear
function)::

    f(x) = f0 + s0 (x - x0) + sum_i (s_i - s_(i-1)) max(0, x - x_i),   i = 1 .. n-2

with s_i the slope of segment i (between x_i and x_(i+1)): only additions, products and
``max``, which Exudyn's symbolic user functions (``exudyn.symbolic``) evaluate in C++
without calling Python.  The same form with ``max`` from NumPy is :func:`evaluate`.

Nothing here knows Exudyn: the templates in :mod:`trambogie.vehicle.templates` pass the
symbolic ``max`` in.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from trambogie.params import ParameterError


@dataclass(frozen=True)
class Ramps:
    """f(x) = value + slope (x - x0) + sum(kinks[i] max(0, x - breaks[i]))."""

    x0: float
    value: float
    slope: float
    breaks: tuple[float, ...]
    kinks: tuple[float, ...]

    def __call__(self, x, maximum: Callable = np.maximum):
        """Evaluate at ``x`` with ``maximum`` (NumPy's, or ``exudyn.symbolic.max``)."""
        out = self.value + self.slope * (x - self.x0)
        for b, k in zip(self.breaks, self.kinks, strict=True):
            out = out + k * maximum(x - b, 0.0)
        return out


def check_table(table: Sequence[Sequence[float]], where: str, key: str,
                increasing: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Validate a characteristic and return (x, f) arrays.

    Parameters
    ----------
    table : points [[deflection, force], ...], at least two, deflections strictly
        increasing, all finite.
    where : the source and template for the message ("file.toml: nonlinear_bushing").
    key : the parameter's name (``table_y``).
    increasing : also require non-decreasing forces (a falling segment is a negative
        stiffness: a passive spring that pushes harder the less it is deflected).

    Raises
    ------
    ParameterError naming ``where`` and ``key``.
    """
    pts = [tuple(p) for p in table]
    if len(pts) < 2:
        raise ParameterError(f"{where}: parameter {key!r} needs at least two points "
                             f"[[deflection, force], ...], got {len(pts)}")
    for i, p in enumerate(pts):
        if len(p) != 2:
            raise ParameterError(f"{where}: parameter {key!r} point {i} must be [deflection, "
                                 f"force], got {list(p)!r}")
        if not all(math.isfinite(v) for v in p):
            raise ParameterError(f"{where}: parameter {key!r} point {i} = {list(p)!r} "
                                 "must be finite")
    x = np.array([p[0] for p in pts], float)
    f = np.array([p[1] for p in pts], float)
    bad = np.flatnonzero(np.diff(x) <= 0)
    if bad.size:
        i = int(bad[0]) + 1
        raise ParameterError(f"{where}: parameter {key!r} deflections must increase strictly: "
                             f"point {i} ({x[i]:g}) does not lie beyond point {i - 1} "
                             f"({x[i - 1]:g})")
    falling = np.flatnonzero(np.diff(f) < 0)
    if increasing and falling.size:
        i = int(falling[0])
        raise ParameterError(f"{where}: parameter {key!r} force falls between points {i} and "
                             f"{i + 1} ({f[i]:g} -> {f[i + 1]:g}): a negative stiffness")
    return x, f


def ramps(x: np.ndarray, f: np.ndarray) -> Ramps:
    """The ramp (hinge) form of the table (x, f), extrapolated with its end slopes."""
    slopes = np.diff(f) / np.diff(x)
    return Ramps(x0=float(x[0]), value=float(f[0]), slope=float(slopes[0]),
                 breaks=tuple(float(v) for v in x[1:-1]),
                 kinks=tuple(float(v) for v in np.diff(slopes)))


def evaluate(x: np.ndarray, f: np.ndarray, at) -> np.ndarray:
    """The characteristic at deflections ``at`` (linear inside, end slopes outside)."""
    return np.asarray(ramps(x, f)(np.asarray(at, float)), float)


def slope(x: np.ndarray, f: np.ndarray, at: float) -> float:
    """The tangent stiffness at ``at`` (the right-hand slope at a table point)."""
    slopes = np.diff(f) / np.diff(x)
    i = int(np.clip(np.searchsorted(x, at, side="right") - 1, 0, len(slopes) - 1))
    return float(slopes[i])


def inverse(x: np.ndarray, f: np.ndarray, force: float) -> float:
    """The deflection at which the (strictly increasing) characteristic gives ``force``."""
    slopes = np.diff(f) / np.diff(x)
    if np.any(slopes <= 0):
        raise ValueError("inverse: the characteristic must increase strictly")
    if force <= f[0]:
        return float(x[0] + (force - f[0]) / slopes[0])
    if force >= f[-1]:
        return float(x[-1] + (force - f[-1]) / slopes[-1])
    return float(np.interp(force, f, x))
