"""The vehicle as data (issue 12): a model file in the format ``trambogie-vehicle/1``
(docs/model-format.md) describes car bodies, bogies at positions and axles, each
subsystem a template chosen by its ``type`` with its own parameter block.

Modules: :mod:`.description` (the :class:`~.description.Vehicle` and its parts),
:mod:`.loader` (reading, ``like``, overrides, validation), :mod:`.registry` (the
templates), :mod:`.templates` (one module per template), :mod:`.toml` (writing),
:mod:`.flat` (the flat parameter set of the earlier model files, both ways).  No Exudyn
here except inside the templates' ``build`` functions (:mod:`trambogie.bogie.assembly`
calls them).
"""

from trambogie.vehicle.description import FORMAT, Vehicle
from trambogie.vehicle.loader import load_vehicle

__all__ = ["FORMAT", "Vehicle", "load_vehicle"]
