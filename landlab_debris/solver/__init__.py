"""The model over plain arrays, with no Landlab objects.

:mod:`.solver` runs the sub-steps on their own clock, :mod:`.particles` holds
the particle state (a structure of arrays), :mod:`.bed` the bed columns,
:mod:`.bed_exchange` their exchange with the flow, :mod:`.budget` the volume budgets and
:mod:`.checks` the checks of plain values and saved states. The numba
kernels they call are in :mod:`landlab_debris.physics`.
"""
