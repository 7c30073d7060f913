"""The templates a model file's ``type = "..."`` keys choose (issue 12, contract §2).

Adding a template: write its module in :mod:`trambogie.vehicle.templates` (``KIND``,
``TYPE``, ``Params``, ``build``) and add it to the one ``register(...)`` line below.
"""

from __future__ import annotations

from types import ModuleType

from trambogie.vehicle.templates import (bump_stop, bushing, independent, nonlinear_bushing, portal,
                                         resilient, rigid_axle, rigid_body, rigid_wheel,
                                         spring_damper_series, straight)


def register(*modules: ModuleType) -> dict[tuple[str, str], ModuleType]:
    """{(kind, type): template module}; a module may fill several kinds (``KIND`` a tuple)."""
    out: dict[tuple[str, str], ModuleType] = {}
    for module in modules:
        kinds = (module.KIND,) if isinstance(module.KIND, str) else tuple(module.KIND)
        for kind in kinds:
            if (kind, module.TYPE) in out:
                raise ValueError(f"template {kind}/{module.TYPE} registered twice")
            out[(kind, module.TYPE)] = module
    return out


TEMPLATES = register(rigid_body, bushing, independent, rigid_axle, straight, portal, resilient,
                     rigid_wheel, nonlinear_bushing, spring_damper_series, bump_stop)


def template(kind: str, type_: str) -> ModuleType | None:
    """The template of ``kind`` and ``type_`` (None if there is none)."""
    return TEMPLATES.get((kind, type_))


def types_of(kind: str) -> list[str]:
    """The registered types of ``kind``."""
    return sorted(t for k, t in TEMPLATES if k == kind)
