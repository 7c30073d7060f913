"""Linear bushing: six uncoupled spring-dampers in the element's frame (kind "suspension").

Force = -K Δ - D Δ̇ with K = diag(kx, ky, kz, krx, kry, krz), D likewise, Δ the relative
displacement and the relative Tait-Bryan angles of the lower marker against the upper one
in the upper marker's frame (x along the track, y left, z up): the linear element of every
suspension of the tram bogie (:mod:`trambogie.bogie.suspension`).  A zero stiffness and
damping leaves that direction free (the car body's vertical support).
"""

from __future__ import annotations

from dataclasses import dataclass, fields

from trambogie.params import param

KIND = "suspension"
TYPE = "bushing"
DIRECTIONS = ("x", "y", "z", "rx", "ry", "rz")


def _direction(axis: str, damping: bool = False) -> float:
    """The stiffness (or damping) key of one direction: N/m or N m/rad (per velocity)."""
    rotation = axis.startswith("r")
    unit = ("N m/rad" if rotation else "N/m").replace("/", " s/" if damping else "/")
    what = f"rotation about {axis[1]}" if rotation else f"translation along {axis}"
    kind = "viscous damping" if damping else "stiffness"
    return param("suspension", unit, f"{kind}, {what}", "nonnegative", default=0.0)


def _k(axis: str) -> float:
    return _direction(axis)


def _d(axis: str) -> float:
    return _direction(axis, damping=True)


@dataclass(frozen=True, kw_only=True)
class Params:
    kx: float = _k("x")
    ky: float = _k("y")
    kz: float = _k("z")
    krx: float = _k("rx")
    kry: float = _k("ry")
    krz: float = _k("rz")
    dx: float = _d("x")
    dy: float = _d("y")
    dz: float = _d("z")
    drx: float = _d("rx")
    dry: float = _d("ry")
    drz: float = _d("rz")

    @property
    def stiffness(self) -> tuple[float, ...]:
        """[kx, ky, kz, krx, kry, krz] (N/m, N m/rad)."""
        return tuple(getattr(self, f"k{a}") for a in DIRECTIONS)

    @property
    def damping(self) -> tuple[float, ...]:
        """[dx, dy, dz, drx, dry, drz] (N s/m, N m s/rad)."""
        return tuple(getattr(self, f"d{a}") for a in DIRECTIONS)

    @classmethod
    def from_vectors(cls, stiffness, damping) -> dict[str, float]:
        """The keys of two 6-vectors [x, y, z, rx, ry, rz] (the flat format's)."""
        names = [f.name for f in fields(cls)]
        return dict(zip(names, [float(v) for v in (*stiffness, *damping)], strict=True))


def build(mbs, marker0: int, marker1: int, p: Params, name: str) -> list[int]:
    """One ``RigidBodySpringDamper`` between the two markers (contract §2)."""
    from trambogie.bogie.suspension import bushing
    return [bushing(mbs, marker0, marker1, p.stiffness, p.damping, name=name)]
