"""Results samples of the bogie model from the state vector, without per-body Exudyn calls.

One sample (the keys of ``docs/results-format.md``) is computed from the ODE2 coordinates
and velocities read in bulk (``GetODE2Coordinates``): every node is a
``NodeRigidBodyRxyz``, so a node's position is its reference plus its displacement
coordinates and its rotation Rx(a) Ry(b) Rz(c) of its total angles (:func:`node_poses_nb`,
compiled); the contact quantities come from one call of the compiled contact kernel for
all rims (:meth:`.contact_force.RimContacts.evaluate`).  Reading the same quantities through
``GetNodeOutput`` cost about 1 ms of CPU per sample (measured), which at 2 kHz output
alone capped the real-time factor near 0.6.

Rotations are reported in each body's vehicle axes (:mod:`.bodies`): R_report = R_node Fᵀ
with F the node's fixed frame in vehicle axes (the wheel frame for hubs and rims, Rz(π/2)
for beam nodes, the identity otherwise).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from trambogie.bogie import contact_kernel as ck
from trambogie.bogie.axle_kernel import rotation_and_g_nb
from trambogie.contact.geometry import K_SLOTS
from trambogie.track import project_nb

CONTACT_KEYS = ("active", "normal_force", "creepage", "creep_force", "position", "normal",
                "lateral_position_rail", "semi_axes", "contact_angle", "force_track")
WHEEL_KEYS = ("spin_angle", "rolling_speed", "track_s")

@njit(cache=True)
def node_poses_nb(q, index, reference, frames):
    """Positions (n, 3) and reported rotations (n, 3, 3) of RigidBodyRxyz nodes.

    ``index`` (n,) ODE2 index of each node's first coordinate, ``reference`` (n, 6) its
    reference coordinates, ``frames`` (n, 3, 3) its fixed frame F in vehicle axes.
    """
    n = index.shape[0]
    pos = np.empty((n, 3))
    rot = np.empty((n, 3, 3))
    for i in range(n):
        j = index[i]
        for k in range(3):
            pos[i, k] = reference[i, k] + q[j + k]
        R, _ = rotation_and_g_nb(reference[i, 3] + q[j + 3], reference[i, 4] + q[j + 4],
                                 reference[i, 5] + q[j + 5])
        for r in range(3):
            for s in range(3):
                acc = 0.0
                for k in range(3):
                    acc += R[r, k] * frames[i, s, k]
                rot[i, r, s] = acc
    return pos, rot


@njit(cache=True)
def axle_outputs_nb(pos, cross, seg):
    """(angle of attack [rad], mid-span deflection [m]) of an axle from the positions of its
    crossbeam nodes ``pos[cross]`` (right to left).

    Angle of attack: heading of the rolling direction normal to the axle from the right to
    the left end, minus the track heading at the axle centre, wrapped to ±π.  Deflection:
    height of the middle node above the chord of the ends (the vertical bending that
    cambers the wheels, see :mod:`.axlebridge`).
    """
    left, right, mid = pos[cross[-1]], pos[cross[0]], pos[cross[cross.shape[0] // 2]]
    ax, ay = left[0] - right[0], left[1] - right[1]
    _, _, psi = project_nb(seg, 0.5 * (left[0] + right[0]), 0.5 * (left[1] + right[1]))
    angle = math.atan2(-ax, ay) - psi
    return ((angle + math.pi) % (2.0 * math.pi) - math.pi,
            mid[2] - 0.5 * (left[2] + right[2]))


class StateSampler:
    """Samples of a built :class:`~.model.BogieModel` from its state vectors.

    Parameters
    ----------
    model : the assembled model (its handles, track, rims' contact object).
    """

    def __init__(self, model) -> None:
        from trambogie.bogie.axlebridge import NODE_ROTATION

        mbs, h = model.mbs, model.h
        bodies = model.body_nodes()
        self.body_names = list(bodies)
        # the same objects as in ``bodies``: Exudyn's NodeIndex neither hashes nor compares
        # by its value ("in" finds these by identity)
        rigid = [bodies[n] for n in (*h.carbodies, *(f"{b}.frame" for b in h.frames))]
        nodes = list(bodies.values())
        self._line: dict[str, slice] = {}
        self._cross: dict[str, np.ndarray] = {}
        for a, beam in h.axles.items():
            start = len(nodes)
            nodes += list(beam.line)
            self._line[a] = slice(start, len(nodes))
            cross = []
            for n in beam.nodes:  # a portal axle's corner nodes are not on its line
                if n not in beam.line:
                    nodes.append(n)
                cross.append(nodes.index(n, start))
            self._cross[a] = np.array(cross)
        frames = []
        for node in nodes:
            if node in model.node_frames:
                frames.append(model.node_frames[node])
            elif mbs.GetNode(node)["nodeType"] == "RigidBodyRxyz" and node not in rigid:
                frames.append(NODE_ROTATION)  # beam nodes
            else:
                frames.append(np.eye(3))
        self._index = np.array([mbs.GetNodeODE2Index(n) for n in nodes], dtype=np.int64)
        self._reference = np.array([mbs.GetNode(n)["referenceCoordinates"] for n in nodes],
                                   dtype=float)
        self._frames = np.ascontiguousarray(frames, dtype=float)
        rims = h.rims
        self._rims = rims
        rim_index = np.array([mbs.GetNodeODE2Index(h.wheels[w].rim_node) for w in h.contacts])
        self._rim_gather = (rim_index[:, None] + np.arange(ck.RIM_COORDINATES)).ravel()
        # the rims' spin: the third Tait-Bryan angle of the wheel frame, unwrapped
        self._spin_index = rim_index + 5
        self._spin_reference = np.array([mbs.GetNode(h.wheels[w].rim_node)["referenceCoordinates"][5]
                                         for w in h.contacts], dtype=float)
        self.last_detail = np.zeros((len(h.contacts), K_SLOTS, ck.N_DETAIL))
        self._wheels = list(h.contacts)
        # yRc_dot: the inner leading wheel's contact (:func:`.names.resolve_roles`)
        self._inner = self._wheels.index(model.roles["inner_leading_wheel"])
        self._seg = model.track.segment_table
        self._model = model
        # the sample's keys, made once (docs/results-format.md)
        self._body_keys = [(f"body.{b}.position", f"body.{b}.rotation") for b in self.body_names]
        self._contact_keys = [tuple(f"contact.{w}.{key}" for key in CONTACT_KEYS)
                              for w in self._wheels]
        self._wheel_keys = [tuple(f"wheel.{w}.{key}" for key in WHEEL_KEYS) for w in self._wheels]
        self._axles = [(self._line[a], self._cross[a]) for a in self._line]
        self._axle_keys = [(f"aoa.{a}", f"axle.{a}.centreline", f"axle.{a}.bending")
                           for a in self._line]

    def wheel_details(self, q: np.ndarray, qt: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(detail (n, K, N_DETAIL), forces (n, 6): force and moment about the rim centre,
        global) of every rim at the state (q, qt) (full ODE2 vectors)."""
        g = self._rim_gather
        detail, forces, _ = self._rims.evaluate(q[g], qt[g])
        return detail, forces

    def sample(self, q: np.ndarray, qt: np.ndarray) -> dict:
        """One instant in the keys of docs/results-format.md (without the N axis)."""
        m = self._model
        out: dict = {"t": m.time, "step": m.step, "track_s": m.track_s()}
        pos, rot = node_poses_nb(q, self._index, self._reference, self._frames)
        for k, (pos_key, rot_key) in enumerate(self._body_keys):
            out[pos_key] = pos[k]
            out[rot_key] = rot[k]
        g = self._rim_gather
        detail, poses = self._rims.details(q[g], qt[g])
        self.last_detail = detail  # for sample guards (the flange-climb criterion)
        # one array per quantity for all wheels, then a view per wheel
        columns = (detail[:, :, ck.D_ACTIVE] > 0.5, detail[:, :, ck.D_N],
                   detail[:, :, ck.D_XI:ck.D_PHI + 1], detail[:, :, ck.D_FX:ck.D_MZ + 1],
                   detail[:, :, ck.D_PX:ck.D_PZ + 1], detail[:, :, ck.D_NX:ck.D_NZ + 1],
                   detail[:, :, ck.D_URAIL], detail[:, :, ck.D_SEMI_A:ck.D_SEMI_B + 1],
                   detail[:, :, ck.D_ANGLE], detail[:, :, ck.D_FTX:ck.D_FTZ + 1])
        wheel = (q[self._spin_index] + self._spin_reference, poses[:, ck.W_SPEED],
                 poses[:, ck.W_S])
        for i, keys in enumerate(self._contact_keys):
            for key, column in zip(keys, columns, strict=True):
                out[key] = column[i]
        for i, keys in enumerate(self._wheel_keys):
            for key, column in zip(keys, wheel, strict=True):
                out[key] = float(column[i])
        for (line, cross), keys in zip(self._axles, self._axle_keys, strict=True):
            out[keys[0]], out[keys[2]] = axle_outputs_nb(pos, cross, self._seg)
            out[keys[1]] = pos[line]
        inner = detail[self._inner, 0]
        out["yRc_dot"] = float(inner[ck.D_VLAT]) if inner[ck.D_ACTIVE] > 0.5 else 0.0
        return out


class FlangeClimbGuard:
    """Sample guard of a run: the flange-climb criterion of :mod:`trambogie.safety` (Y/Q of
    a wheel above its Nadal limit over ``distance`` of travel) on every sample, raising
    :class:`~.model.FlangeClimb` with the criterion's message.  Y and Q are low-pass
    filtered first (causal, ``cutoff``; EN 14363 filters the forces at 20 Hz), so that the
    ~50 Hz vibration's force ripple does not cut a stretch above the limit into pieces.

    Parameters
    ----------
    model : the :class:`~.model.BogieModel` (its sampler's last contact rows are read).
    mu : friction coefficient of Nadal's limit [-].
    min_angle : contact angle [rad] above which a contact is a flange contact.
    distance : travel [m] above the limit that counts as climbing.
    cutoff : low-pass cut-off of Y and Q [Hz] (0: unfiltered).
    """

    def __init__(self, model, mu: float, min_angle: float, distance: float,
                 cutoff: float = 20.0) -> None:
        from trambogie import safety  # here, not at import: the run without a guard skips it

        self._safety = safety
        self.model = model
        self.wheels = list(model.h.contacts)
        self.sides = np.array([c.sign for c in model.h.contacts.values()])
        self.mu, self.min_angle = float(mu), float(min_angle)
        self.detector = safety.FlangeClimbDetector(self.wheels, distance)
        self.filter = safety.CausalLowPass(cutoff)
        self._out = np.empty((len(self.wheels), 5))

    def __call__(self, sample: dict) -> None:
        sf = self._safety
        d = self.model.sampler.last_detail
        out = self._out
        sf.wheel_quantities_nb(d[:, :, ck.D_FTX:ck.D_FTZ + 1], d[:, :, ck.D_ANGLE],
                               d[:, :, ck.D_N], self.sides, self.mu, self.min_angle, sf.MIN_LOAD,
                               out)
        n = len(self.wheels)
        yq_filtered = self.filter(float(sample["t"]),
                                  np.concatenate([out[:, sf.WQ_Y], out[:, sf.WQ_Q]]))
        yq = sf.derailment_quotient(yq_filtered[:n], yq_filtered[n:])
        climb = self.detector.update(float(sample["t"]), float(sample["track_s"]),
                                     dict(zip(self.wheels, yq, strict=True)),
                                     dict(zip(self.wheels, out[:, sf.WQ_NADAL], strict=True)))
        if climb is not None:
            from trambogie.bogie.model import FlangeClimb  # model imports this module

            raise FlangeClimb(message=climb.message)
