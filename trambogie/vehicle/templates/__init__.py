"""Subsystem templates of the vehicle format (``trambogie-vehicle/1``, docs/model-format.md).

One module per template (contract of issue 12): ``KIND`` (the block it fills: carbody,
frame, suspension, wheelset, axlebridge, wheel), ``TYPE`` (the ``type = "..."`` value of a
model file), a frozen dataclass ``Params`` of :func:`trambogie.params.param` fields and a
``build`` function that adds the Exudyn items (Exudyn is imported inside ``build`` only,
so that loading a model file never loads Exudyn).  Registered by one line in
:mod:`trambogie.vehicle.registry`.
"""
