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
wheel by r0 θ to the left) are evaluated in every mode between ``LABEL_BAND`` Hz:

- "wheelset lateral (minimal mode 1)": a mode whose hub moves with the rim
  (Re(u_A / u_R) >= 0.5): the minimal model's first mode (y_A/y_R ≈ 0.76 with Table 1;
  in the generic bogie the whole axlebridge moving laterally on its primary springs and
  the outer wheel's layer);
- "rim lateral (minimal mode 2)": a mode whose rim moves alone or against the hub
  (Re(u_A / u_R) <= 0.3): the minimal model's second mode (y_A/y_R ≈ -0.41);

each given to the least damped of its modes whose share u_R² / ω² of the rim's lateral
receptance at the contact point is at least half the largest share of its kind (the
leading and trailing axles' in-phase modes come as a near-degenerate pair; the one that
self-excites is the one that matters).

The labels are meaningful in the curve, where the inner wheel slides in the saturated part
of its creep characteristic, as in the minimal model.  On the straight every contact is in
the linear creep regime: the lateral creep damping (~k/V ≈ 1e6 N s/m per wheel at 4 m/s)
all but clamps the contact points, and the labelled modes there are low, heavily damped
motions that have no counterpart in the minimal model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla
from threadpoolctl import threadpool_limits

from trambogie.bogie.bodies import rotation_map

LABEL_BAND = (10.0, 400.0)  # Hz
MAX_REPORTED_HZ = 400.0
ZERO_MODE_HZ = 1e-2  # |λ| / 2π below this: a zero eigenvalue (free spin angles), not a mode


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


def _contact_lateral_rows(model, node: int, psi: float) -> np.ndarray:
    """Row vector: track-lateral displacement of the wheel's bottom point per δq (full q)."""
    mbs = model.mbs
    n = mbs.systemData.ODE2Size()
    idx = mbs.GetNodeODE2Index(node)
    row = np.zeros(n)
    ty = np.array([-math.sin(psi), math.cos(psi), 0.0])
    tx = np.array([math.cos(psi), math.sin(psi), 0.0])
    row[idx:idx + 3] = ty
    nd = mbs.GetNode(node)
    n_rot = 4 if nd["nodeType"] == "RigidBodyEP" else 3
    q = mbs.systemData.GetODE2Coordinates()
    rotation = q[idx + 3: idx + 3 + n_rot] + np.asarray(nd["referenceCoordinates"][3:3 + n_rot])
    dtheta_global = rotation_map(nd["nodeType"], rotation)  # 3 x n_rot
    row[idx + 3: idx + 3 + n_rot] = model.params.wheel_radius * (tx @ dtheta_global)
    return row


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
    """M, K, D of ``model`` linearised about its current state (constraint null space,
    q = basis z) and the rows giving the leading inner wheel's contact-point lateral
    displacement of the hub (``row_hub``) and the rim (``row_rim``) per z."""

    def __init__(self, model) -> None:
        self.model = model
        model._continue_from_current()
        self.settings = model._settings(model.time)
        M, K, D, N = self._matrices()
        self.M, self.K, self.D = M, K, D
        self.basis = N.T if N.shape[0] == M.shape[0] else N  # (n_full, m)
        self.inner = model.roles["inner_leading_wheel"]
        wheel = model.h.wheels[self.inner]
        centre = model._node_pose(wheel.rim_node)[0]
        _, _, psi = model.track.project(float(centre[0]), float(centre[1]))
        self.row_rim = _contact_lateral_rows(model, wheel.rim_node, psi) @ self.basis
        self.row_hub = _contact_lateral_rows(model, wheel.hub_node, psi) @ self.basis

    def _matrices(self) -> tuple[np.ndarray, ...]:
        """(M, K, D, N) from Exudyn at the current state and settings."""
        with threadpool_limits(1):  # see modes()
            M, K, D, _, N = self.model.mbs.ComputeLinearizedSystem(
                self.settings, projectIntoConstraintNullspace=True,
                returnConstraintJacobian=True, returnConstraintNullspace=True)
        return tuple(np.asarray(x) for x in (M, K, D, N))

    def modes(self, f_lo: float = 0.0, f_hi: float = MAX_REPORTED_HZ
              ) -> list[tuple[complex, np.ndarray]]:
        """(λ, mass-normalised z, zᴴ M z = 1) of the oscillatory modes (Im λ > 0) with
        f_lo <= Im λ / 2π <= f_hi [Hz], by increasing frequency; eigenvalues with
        |λ| < 2π ZERO_MODE_HZ are the rigid-body coordinates' zero eigenvalues (free spin
        angles), which the eigensolver returns as round-off pairs, not modes."""
        M, K, D = self.M, self.K, self.D
        m = M.shape[0]
        # One BLAS thread: the dense eigensolver of a few hundred unknowns takes ~40 ms on
        # one thread and 0.7-2.4 s CPU (4-13 s wall) on OpenBLAS's two threads when the
        # cores are shared (measured on the 2-core CI machine).
        with threadpool_limits(1):
            A = np.block([[np.zeros((m, m)), np.eye(m)],
                          [-np.linalg.solve(M, K), -np.linalg.solve(M, D)]])
            lam, vec = sla.eig(A)
            keep = [k for k in np.argsort(lam.imag)
                    if abs(lam[k]) >= 2 * math.pi * ZERO_MODE_HZ and lam[k].imag > 0
                    and f_lo <= lam[k].imag / (2 * math.pi) <= f_hi]
            z = vec[:m, keep]
            modal_mass = np.abs(np.real(np.einsum("ij,ik,kj->j", np.conj(z), M, z)))
        z = z / np.sqrt(modal_mass)
        return [(complex(lam[k]), z[:, j]) for j, k in enumerate(keep)]


def linearised_modes(model, where: str) -> list[Mode]:
    """Modes of ``model`` about its current state, sorted by frequency (see module doc)."""
    _check_where(model, where)
    lin = Linearisation(model)
    inner = lin.inner
    modes = []
    for lam, z in lin.modes():
        shape = {f"{inner}.hub_contact_lateral": complex(lin.row_hub @ z),
                 f"{inner}.rim_contact_lateral": complex(lin.row_rim @ z)}
        modes.append(Mode(lam.imag / (2 * math.pi), -lam.real / abs(lam), "", shape))
    _label(modes, inner)
    return modes


SHARE_FRACTION = 0.5  # a label's candidates: receptance share within this of the largest
IN_PHASE = 0.5    # Re(u_A / u_R) at or above: the hub moves with the rim (wheelset lateral)
RIM_ALONE = 0.3   # Re(u_A / u_R) at or below: the rim moves on its layer (rim lateral)
# The labels name what moves (in the generic bogie the 47 Hz mode is the whole axlebridge
# moving laterally on its primary springs, not a bending of the axle) and which of the
# minimal model's two modes it stands for.
LABEL_WHEELSET = "wheelset lateral (minimal mode 1)"
LABEL_RIM = "rim lateral (minimal mode 2)"


def _label(modes: list[Mode], inner: str) -> None:
    """Label the two modes that dominate the inner rim's lateral contact receptance.

    With mass-normalised shapes a lateral force at the rim's contact point contributes
    u_R² / ω² to the static receptance of mode ω.  Of the modes in ``LABEL_BAND`` with the
    hub moving with the rim (Re(u_A/u_R) >= ``IN_PHASE``; minimal model 0.76), those with
    at least ``SHARE_FRACTION`` of the largest share among them are candidates and the
    least damped is ``LABEL_WHEELSET``; likewise ``LABEL_RIM`` of the modes with the rim
    moving alone or against the hub (Re(u_A/u_R) <= ``RIM_ALONE``; minimal model -0.41).
    """
    lo, hi = LABEL_BAND
    hub_key, rim_key = f"{inner}.hub_contact_lateral", f"{inner}.rim_contact_lateral"
    band = [md for md in modes if lo <= md.frequency_hz <= hi and abs(md.shape[rim_key]) > 0]
    groups: dict[str, list[Mode]] = {LABEL_WHEELSET: [], LABEL_RIM: []}
    for md in band:
        ratio = (md.shape[hub_key] / md.shape[rim_key]).real
        label = (LABEL_WHEELSET if ratio >= IN_PHASE else
                 LABEL_RIM if ratio <= RIM_ALONE else "")
        if label:
            groups[label].append(md)
    for label, group in groups.items():
        if not group:
            continue
        share = {id(md): abs(md.shape[rim_key]) ** 2 / md.frequency_hz**2 for md in group}
        largest = max(share.values())
        # of the modes with a large share, the least damped: the leading and trailing axles'
        # in-phase modes are a near-degenerate pair and the one that self-excites matters
        main = [md for md in group if share[id(md)] >= SHARE_FRACTION * largest]
        min(main, key=lambda md: md.damping_ratio).label = label
