"""Eigenvalues and mode shapes of the bogie model linearised about its current state.

Exudyn's ``ComputeLinearizedSystem`` (the wheel-rail contact forces with their creep damping
differentiated by the compiled central differences of :mod:`.contact_kernel`) returns M, K, D
projected into the null space of the constraints, q = Nᵀ z.  The quadratic eigenproblem
(λ² M + λ D + K) z = 0 is solved in first-order form with SciPy; a mode is reported by its
damped frequency f = |Im λ| / 2π [Hz] and damping ratio ζ = -Re λ / |λ|, with mass-
normalised shapes (zᴴ M z = 1).

Labels (the two lateral modes of the minimal model, spec eqs. (1)-(2)): for the leading
inner wheel the lateral displacement of the contact point of the hub,
u_A = δy_hub + r0 δθ_x,hub, and of the rim, u_R = δy_rim + r0 δθ_x,rim (track-lateral y,
rotation about the track tangent; a rotation θ about the tangent moves the bottom of the
wheel by r0 θ to the left) are evaluated in every mode between ``CONTACT_MODE_BAND`` Hz
(20-200 Hz: the minimal model's two modes, 48.3 and 118.3 Hz with Table 1, and a factor of
about two either side; a mode outside it is neither of them, whatever it does at the
contact - in the reference model 0.3 s into the R = 25 m curve an in-phase mode at 214 Hz,
10 % damped, moves the inner rim 2.8 times as easily as the 48 Hz wheelset mode):

- "wheelset lateral (minimal mode 1)": a mode whose hub moves with the rim
  (Re(u_A / u_R) >= 0.5): the minimal model's first mode (y_A/y_R ≈ 0.76 with Table 1;
  in the generic bogie the whole axlebridge moving laterally on its primary springs and
  the outer wheel's layer);
- "rim lateral (minimal mode 2)": a mode whose rim moves alone or against the hub
  (Re(u_A / u_R) <= 0.3): the minimal model's second mode (y_A/y_R ≈ -0.41);

each given to the least damped of its modes through which a lateral force at the rim's
contact point moves the rim easily: a positive receptance modal flexibility 1/m at the
contact (the in-phase part of the mode's residue, :mod:`trambogie.reduction.receptance`) at
least 1/``MASS_FACTOR`` of the largest of its kind (the leading and trailing axles'
in-phase modes come as a near-degenerate pair; the one that self-excites is the one that
matters).  :func:`select_contact_modes` is that rule, the one rule by which the labels here,
the cross-check's contact modes (:func:`.crosscheck.leading_inner_modes`) and the sweep's
axle mode (:mod:`trambogie.sweep.detailed_points`) are chosen.  (Until issue 12 the labels
here ranked the modes by |u_R|²/ω² of the mass-normalised shape over 10-400 Hz instead;
1/|u_R|² overstates the mass of a mode of this non-proportionally damped, gyroscopic
system, :mod:`.crosscheck`.  Both rules give the same two modes in the headline and the
reference curve states, tests/test_bogie_curve.py, tests/test_scenario_cli.py.)

The labels are meaningful in the curve, where the inner wheel slides in the saturated part
of its creep characteristic, as in the minimal model.  On the straight every contact is in
the linear creep regime: the lateral creep damping (~k/V ≈ 1e6 N s/m per wheel at 4 m/s)
all but clamps the contact points, and the labelled modes there are low, heavily damped
motions that have no counterpart in the minimal model.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from trambogie.bogie.linear_system import (
    MAX_REPORTED_HZ,
    ZERO_MODE_HZ,
    LinearSystem,
    inner_leading_wheel,
    linearise,
)
from trambogie.reduction import SecondOrderSystem, decompose

CONTACT_MODE_BAND = (20.0, 200.0)  # Hz (module docstring)


@dataclass
class Mode:
    """One eigenmode: damped frequency [Hz], damping ratio [-], label, shape amplitudes."""

    frequency_hz: float
    damping_ratio: float
    label: str
    shape: dict[str, complex] = field(default_factory=dict)

    def as_dict(self) -> dict:
        return {"frequency_hz": self.frequency_hz, "damping_ratio": self.damping_ratio,
                "label": self.label, "shape": self.shape}


def _check_where(model, where: str) -> None:
    from trambogie.params import ParameterError
    if where not in ("straight", "curve"):
        raise ParameterError(f"modes: 'where' must be 'straight' or 'curve', got {where!r}")
    s = model.track_s() + model.vehicle.front_extent  # the leading axle
    in_curve = abs(model.track.curvature(s)) > 0
    if in_curve != (where == "curve"):
        state = "in the curve" if in_curve else "on the straight"
        raise ParameterError(f"modes: asked for {where!r} but the model is {state} "
                             f"(leading axle at track_s = {s:.2f} m)")


class Linearisation:
    """The model's :class:`~.linear_system.LinearSystem` about its current state seen from
    the leading inner wheel's contact: M, K, D (constraint null space, q = basis z) and the
    rows giving that wheel's contact-point lateral displacement of the hub (``row_hub``)
    and the rim (``row_rim``) per z.

    Parameters
    ----------
    model : the bogie model (linearised about its current state unless ``system`` is given).
    system : a linearisation of ``model`` made already.
    """

    def __init__(self, model, system: LinearSystem | None = None) -> None:
        self.model = model
        self.system = linearise(model) if system is None else system
        self.M, self.K, self.D = self.system.M, self.system.K, self.system.D
        self.basis, self.settings = self.system.basis, self.system.settings
        self.inner = inner_leading_wheel(model)
        self.row_rim = self.system.outputs[f"rim_contact_lateral.{self.inner}"]
        self.row_hub = self.system.outputs[f"hub_contact_lateral.{self.inner}"]

    def modes(self, f_lo: float = 0.0, f_hi: float = MAX_REPORTED_HZ
              ) -> list[tuple[complex, np.ndarray]]:
        """(λ, mass-normalised z) of the oscillatory modes in [f_lo, f_hi] Hz
        (:meth:`.linear_system.LinearSystem.modes`)."""
        return self.system.modes(f_lo, f_hi)

    def driving_point(self, system: LinearSystem | None = None) -> SecondOrderSystem:
        """The inner rim's lateral driving point (force and displacement at its contact) of
        ``system`` (default: this linearisation's)."""
        system = self.system if system is None else system
        return system.second_order(f"lateral_force.{self.inner}",
                                   f"rim_contact_lateral.{self.inner}")

    @property
    def decomposition(self):
        """Modal decomposition of the inner rim's driving-point lateral receptance (cached)."""
        if not hasattr(self, "_decomposition"):
            self._decomposition = decompose(self.driving_point())
        return self._decomposition

    def inverse_mass(self, lam: complex) -> float:
        """1/m = Re(2jω R) [1/kg] of the eigenvalue ``lam``: the receptance modal
        flexibility at the inner rim's contact (:mod:`.crosscheck`)."""
        pairs = self.decomposition.pairs
        pair = min(pairs, key=lambda p: abs(p.eigenvalue - lam))
        if abs(pair.eigenvalue - lam) > 1e-6 * abs(lam):
            raise RuntimeError(f"linearisation: eigenvalue {lam} not in the decomposition")
        return pair.inverse_mass

    def eta(self, z: np.ndarray) -> float:
        """Re(u_A / u_R) of the shape ``z`` at the inner contact (NaN where u_R = 0)."""
        uR = complex(self.row_rim @ z)
        return (complex(self.row_hub @ z) / uR).real if uR != 0 else math.nan

    def contact_modes(self, found: Sequence[tuple[complex, np.ndarray]],
                      band: tuple[float, float]) -> dict[str, int]:
        """:func:`select_contact_modes` of the modes ``found`` (of :meth:`modes`)."""
        return select_contact_modes([lam for lam, _ in found], [self.eta(z) for _, z in found],
                                    [self.inverse_mass(lam) for lam, _ in found], band)


def linearised_modes(model, where: str) -> list[Mode]:
    """Modes of ``model`` about its current state, sorted by frequency (see module doc)."""
    _check_where(model, where)
    lin = Linearisation(model)
    inner = lin.inner
    found = lin.modes()
    modes = []
    for lam, z in found:
        shape = {f"{inner}.hub_contact_lateral": complex(lin.row_hub @ z),
                 f"{inner}.rim_contact_lateral": complex(lin.row_rim @ z)}
        modes.append(Mode(lam.imag / (2 * math.pi), -lam.real / abs(lam), "", shape))
    for key, index in lin.contact_modes(found, CONTACT_MODE_BAND).items():
        modes[index].label = LABELS[key]
    return modes


MASS_FACTOR = 2.0  # a kind's candidates: 1/m at least the largest's over this factor
IN_PHASE = 0.5    # Re(u_A / u_R) at or above: the hub moves with the rim (wheelset lateral)
RIM_ALONE = 0.3   # Re(u_A / u_R) at or below: the rim moves on its layer (rim lateral)
# The labels name what moves (in the generic bogie the 47 Hz mode is the whole axlebridge
# moving laterally on its primary springs, not a bending of the axle) and which of the
# minimal model's two modes it stands for.
LABEL_WHEELSET = "wheelset lateral (minimal mode 1)"
LABEL_RIM = "rim lateral (minimal mode 2)"
AXLE, RIM = "axle", "rim"
LABELS = {AXLE: LABEL_WHEELSET, RIM: LABEL_RIM}


def select_contact_modes(eigenvalues: Sequence[complex], eta: Sequence[float],
                         inverse_mass: Sequence[float], band: tuple[float, float]
                         ) -> dict[str, int]:
    """The detailed model's counterparts of the minimal model's two modes (module docstring).

    Of the modes with damped frequency Im λ / 2π in ``band`` [Hz], "axle" candidates have
    the hub moving with the rim at the inner contact (η = Re(u_A/u_R) >= ``IN_PHASE``;
    minimal model 0.76), "rim" candidates the rim moving alone or against the hub
    (η <= ``RIM_ALONE``; minimal model -0.41).  Of those through which the creep force
    moves the rim easily - a positive receptance modal flexibility 1/m [1/kg] at the contact
    of at least the largest candidate's over ``MASS_FACTOR`` - the least damped
    (ζ = -Re λ / |λ|; the first of equals) is the one that matters.

    Returns {"axle": index, "rim": index} into the inputs, for the kinds found.
    """
    lo, hi = band
    candidates: dict[str, list[int]] = {AXLE: [], RIM: []}
    for i, (lam, e, flex) in enumerate(zip(eigenvalues, eta, inverse_mass, strict=True)):
        f = lam.imag / (2 * math.pi)
        if not (lo <= f <= hi and flex > 0 and math.isfinite(flex)):
            continue
        if e >= IN_PHASE:
            candidates[AXLE].append(i)
        elif e <= RIM_ALONE:
            candidates[RIM].append(i)
    picked = {}
    for kind, members in candidates.items():
        if members:
            largest = max(inverse_mass[i] for i in members)
            easy = [i for i in members if inverse_mass[i] >= largest / MASS_FACTOR]
            picked[kind] = min(easy, key=lambda i: -eigenvalues[i].real / abs(eigenvalues[i]))
    return picked


__all__ = ["CONTACT_MODE_BAND", "LABEL_RIM", "LABEL_WHEELSET", "Linearisation", "Mode", "ZERO_MODE_HZ",
           "linearised_modes", "select_contact_modes"]
