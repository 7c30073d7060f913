"""Cross-check of the detailed bogie against the minimal model: modal quantities at the
leading inner wheel's contact point and the damping budget of each mode.

The minimal model (spec eqs. (1)-(2), (14)-(17)) lumps the leading inner wheel into two
lateral coordinates, the hub/axle y_A and the rim y_R, with the outer wheel held by its
flange.  Its modes, referred to the rim's contact point (rim amplitude 1, i.e. the spec's
m_i / k_Fi, d_i / k_Fi), are what the creep force at the inner wheel "sees": with Table 1,
mode 1 (48.3 Hz) m = 359 kg, d = 4765 N s/m, y_A/y_R = 0.76; mode 2 (118.3 Hz) m = 192 kg,
d = 20064 N s/m, y_A/y_R = -0.41; the falling-friction slope adds k_2 k_3 / V_0 ≈ -4.9e3
N s/m to either.

The same quantities of the detailed model come from its linearisation
(:mod:`.modes`: M, K, D in the constraint null space, mass-normalised complex shapes z with
zᴴ M z = 1, eigenvalue λ = σ + jω) and u_R, u_A the lateral displacement of the inner rim's /
hub's bottom point per unit z:

- modal mass at the contact  1/m = Re(2jω R)  [1/kg], R the residue of the driving-point
  lateral receptance at the rim's contact point at λ (:mod:`trambogie.reduction.receptance`,
  state-space eigenvectors; the mass a unit force at the contact "sees" in this mode).  It
  replaces 1/|u_R|², which is the same only for a normal mode of a symmetric, proportionally
  damped system: with the wheels' gyroscopic terms, the creep forces and the leading and
  trailing axles' near-degenerate pair, |u_R|² of a mass-normalised mode overstates the mode's
  mass (generic bogie, in-phase mode: 1261 kg where the residue gives 1059 kg, and the pair
  together 520 kg, ``trambogie reduce``).  A member of a near-degenerate pair can even have
  1/m ≤ 0; the pair's sum is what the contact sees;
- modal stiffness            c = m |λ|²      [N/m];
- modal damping              d = −2 σ m      [N s/m], so that eq. (19), σ = −d/(2m), holds
  exactly with this mass;
- amplitude ratio            η = Re(u_A / u_R).

The damping budget splits d by the energy each velocity-dependent element k dissipates in the
mode, e_k = Re(zᴴ D_k z) + Im(zᴴ K_k z)/ω with D_k = D − D(without k), K_k likewise (π ω e_k
per cycle for zᴴMz = 1; the spec's W of eq. (10) for that element): d_k = e_k · s with
s = 2m / (2 + Im(zᴴ D z)/ω), because zᴴ(λ²M + λD + K)z = 0 gives exactly
σ = −(Σ_k e_k)/(2 + Im(zᴴ D z)/ω), so Σ_k d_k = d.  A contact's velocity (and position)
dependence is removed by freezing its rim velocity and pose
(:attr:`WheelContact.frozen_velocity`, ``frozen_pose``), a bushing's by zeroing its damping
matrix; what remains (beams' material damping, geometric stiffness) is the "rest" row.
Negative d_k feed energy into the mode (the falling friction of the inner wheel).  For a
lateral damper κ acting at the contact point alone, e_k = κ |u_R|², so its entry is
κ |u_R|² s — κ itself for a normal mode, less where the mode's receptance mass is below
1/|u_R|².
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trambogie.bogie import modes as modes_module
from trambogie.bogie.linear_system import linearise


@dataclass
class ContactMode:
    """One mode seen from the leading inner wheel's contact point (SI units)."""

    frequency_hz: float
    damping_ratio: float
    mass: float        # kg, receptance modal mass at the contact, 1/Re(2j w R)
    stiffness: float   # N/m, m |lambda|^2
    damping: float     # N s/m, -2 sigma m
    eta: float         # Re(u_A/u_R)
    energy_mass: float  # kg, 1/|u_R|^2 of the mass-normalised shape (what `mass` replaced)
    budget_scale: float  # kg, s = 2m/(2 + Im(z^H D z)/w): budget entry per dissipated energy
    budget: dict[str, float] | None = None  # N s/m per element

    def point_damping(self, element: str) -> float:
        """The lateral damping [N s/m] a damper at the contact point alone would need to
        dissipate what ``element`` dissipates in this mode, e_k/|u_R|² (module docstring);
        independent of the modal-mass definition."""
        if self.budget is None:
            raise ValueError("point_damping: the mode was computed without its budget")
        return self.budget[element] * self.energy_mass / self.budget_scale

    @property
    def growth_rate(self) -> float:
        """Growth rate [1/s] -d/(2m) of the spec's eq. (19) with the modal damping."""
        return -self.damping / (2.0 * self.mass)

    def as_dict(self) -> dict:
        out = {k: getattr(self, k) for k in ("frequency_hz", "damping_ratio", "mass",
                                             "stiffness", "damping", "eta", "energy_mass",
                                             "budget_scale")}
        out["growth_rate_per_s"] = self.growth_rate
        if self.budget is not None:
            out["damping_budget"] = dict(self.budget)
        return out


class Linearisation(modes_module.Linearisation):
    """The linearisation of :mod:`.modes` with the contact-point quantities and the
    damping budget of this module."""

    def without(self, element: str) -> tuple[np.ndarray, np.ndarray]:
        """(K, D) with the velocity (contacts: and position) dependence of ``element``
        removed (module docstring).  ``element``: "contact_<wheel>" or a bushing name."""
        if element.startswith("contact_"):
            wheel = [element[len("contact_"):]]
            system = linearise(self.model, frozen_velocity=wheel, frozen_pose=wheel)
            return system.K, system.D
        # a bushing's damping matrix zeroed: its stiffness stays in K_k = 0
        return self.K, linearise(self.model, undamped=[element]).D

    @staticmethod
    def _effective(z: np.ndarray, omega: float, K: np.ndarray, D: np.ndarray) -> float:
        """Re(zᴴ D z) + Im(zᴴ K z) / ω: the part of a (K, D) pair that damps the mode."""
        return float(np.real(np.conj(z) @ D @ z) + np.imag(np.conj(z) @ K @ z) / omega)

    def _scale(self, lam: complex, z: np.ndarray, inv_m: float) -> float:
        """s = 2m / (2 + Im(zᴴ D z)/ω): energy e [N s/m per unit modal mass] to d (module
        docstring)."""
        return 2.0 / (inv_m * (2.0 + float(np.imag(np.conj(z) @ self.D @ z)) / lam.imag))

    def contact_mode(self, lam: complex, z: np.ndarray) -> ContactMode:
        uR = complex(self.row_rim @ z)
        uA = complex(self.row_hub @ z)
        inv_m = self.inverse_mass(lam)
        mass = 1.0 / inv_m if inv_m != 0 else math.inf
        return ContactMode(
            frequency_hz=lam.imag / (2 * math.pi), damping_ratio=-lam.real / abs(lam),
            mass=mass, stiffness=mass * abs(lam) ** 2, damping=-2.0 * lam.real * mass,
            eta=(uA / uR).real, energy_mass=1.0 / abs(uR) ** 2,
            budget_scale=self._scale(lam, z, inv_m))

    def budget(self, lam: complex, z: np.ndarray, elements: list[str]) -> dict[str, float]:
        """Modal damping [N s/m] at the inner contact per element (module docstring)."""
        scale = self._scale(lam, z, self.inverse_mass(lam))
        w = lam.imag
        total = self._effective(z, w, self.K, self.D) * scale
        out, rest = {}, total
        for el in elements:
            K_k, D_k = self.without(el)
            out[el] = self._effective(z, w, self.K - K_k, self.D - D_k) * scale
            rest -= out[el]
        out["rest (beams, geometric stiffness)"] = rest
        out["total"] = total
        return out


def damping_elements(model) -> list[str]:
    """Names of the velocity-dependent elements of the budget (contacts, bushings)."""
    names = [f"contact_{w}" for w in model.h.wheels]
    # resilient wheels' layers; solid wheelsets' shafts (their torsion damping)
    names += [f"layer_{w}" for axle in model.vehicle.axles if axle.resilient
              for w in axle.wheel_names]
    names += [f"shaft_{axle.name}" for axle in model.vehicle.axles
              if axle.wheelset.type == "rigid_axle"]
    names += [f"primary_{a}_{s:+.0f}" for a in model.axle_names for s in (1.0, -1.0)]
    return names + [f"secondary_{b.name}" for b in model.vehicle.bogies] + ["traction"]


def pick_modes(lin: Linearisation, band: tuple[float, float] = modes_module.CONTACT_MODE_BAND,
               found: list[tuple[complex, np.ndarray]] | None = None
               ) -> dict[str, tuple[ContactMode, complex, np.ndarray]]:
    """{"axle" | "rim": (contact mode, λ, z)}: the detailed model's counterparts of the
    minimal model's two modes among the modes between ``band`` Hz, chosen by
    :func:`.modes.select_contact_modes` (the hub moving with the rim, η >= 0.5, or the rim
    alone, η <= 0.3; of those through which the creep force moves the inner rim easily the
    least damped: the leading and trailing axles' in-phase modes are a near-degenerate pair,
    and the lighter of the two need not be the one that self-excites).  ``found``: the
    modes ``lin.modes(*band)`` computed already."""
    found = lin.modes(*band) if found is None else found
    return {key: (lin.contact_mode(*found[i]), *found[i])
            for key, i in lin.contact_modes(found, band).items()}


def leading_inner_modes(model, with_budget: bool = True,
                        band: tuple[float, float] = modes_module.CONTACT_MODE_BAND,
                        lin: Linearisation | None = None) -> dict[str, ContactMode]:
    """The detailed model's counterparts of the minimal model's two modes (:func:`pick_modes`),
    with their damping budgets if ``with_budget``; ``lin``: a linearisation of ``model`` at
    its current state made already."""
    lin = Linearisation(model) if lin is None else lin
    out = {}
    elements = damping_elements(model) if with_budget else []
    for key, (cm, lam, z) in pick_modes(lin, band).items():
        if with_budget:
            cm.budget = lin.budget(lam, z, elements)
        out[key] = cm
    return out


def minimal_reference(p) -> dict[str, dict]:
    """The minimal model's modes referred to the rim's contact point (module docstring)."""
    from trambogie.minimal.modal import modal_model
    mm = modal_model(p)
    V0 = p.Omega * (p.rC - p.l)
    out = {}
    for key, i in (("axle", 0), ("rim", 1)):
        kF = mm.kF[i]
        mass = mm.mass[i] / kF
        out[key] = {"frequency_hz": mm.omega[i] / (2 * math.pi), "mass": mass,
                    "stiffness": mm.stiffness[i] / kF, "damping": mm.damping[i] / kF,
                    "eta": mm.U[0, i] / mm.U[1, i],
                    "creep_damping": p.k2 * p.k3 / V0,
                    "growth_rate_per_s": -(mm.damping[i] / kF + p.k2 * p.k3 / V0) / (2 * mass)}
    return out


__all__ = ["ContactMode", "Linearisation", "damping_elements", "leading_inner_modes",
           "minimal_reference", "pick_modes"]
