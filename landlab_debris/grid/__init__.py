"""The exchange between the Landlab grid and the particles.

:mod:`.fields` is the component's field table, :mod:`.validate` checks the
grid and its fields before anything is written, :mod:`.sources`,
:mod:`.seeding` and :mod:`.rain` turn layers, surface water and rain into
particles, and :mod:`.raster` turns the particles back into node fields.
"""
