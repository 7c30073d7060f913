"""The detailed Exudyn tram bogie model (issue 4); the only package that imports Exudyn.

Modules: :mod:`.params` (parameter sets), :mod:`.bodies` (rigid bodies and marker frames),
:mod:`.axlebridge` (the axle: geometrically exact beam elements or the floating-frame beam
of :mod:`.axle_kernel`), :mod:`.suspension` (bushings), :mod:`.wheel` (hub, rim and
resilient layer), :mod:`.contact_force` (wheel-rail contact; its compiled chain in
:mod:`.contact_kernel`), :mod:`.compiled_forces` (the compiled forces as one Exudyn object),
:mod:`.solver` (solver settings and their presets), :mod:`.sampling` (results samples from
the state vector), :mod:`.model` (:class:`~.model.BogieModel` assembly and state access),
:mod:`.simulation` (static equilibrium, run loop, guards), :mod:`.linear_system` (the public
linearisation: M, D, K and the named points' maps) and :mod:`.modes` (linearised
eigen-analysis).
"""
