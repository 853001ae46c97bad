"""A pile of loose soil on flat ground relaxes to its repose slope (docs/model.md 10.5)."""

import numpy as np

from cases import flat_grid
from landlab_debris import DebrisFlowParticles


def test_pile_relaxes_to_slopes_no_steeper_than_critical():
    icr = 0.5
    grid = flat_grid((30, 30))
    soil = grid.at_node["soil__depth"]
    z = grid.at_node["topographic__elevation"]
    release = grid.add_zeros("debris_flow__release_thickness", at="node")
    column = (np.abs(grid.x_of_node - 14.5) < 2.5) & (np.abs(grid.y_of_node - 14.5) < 2.5)
    soil[column] = 4.0
    z[column] = 4.0
    release[column] = 4.0
    flow = DebrisFlowParticles(grid, critical_slope=icr, particle_height=0.25)
    initial = flow.budget.soil.initial_bed
    for _ in range(60):
        flow.run_one_step(1.0)
        if flow.number_of_particles == 0:
            break
    assert flow.number_of_particles == 0
    surface = z.reshape(grid.shape)
    # it spread: lower and wider than the column
    assert surface.max() < 4.0
    assert np.count_nonzero(surface > 0) > 2 * np.count_nonzero(column)
    # no node stands higher above another than i_cr times their distance
    # plus one particle spacing (docs/model.md 10.5)
    xs = grid.x_of_node
    ys = grid.y_of_node
    wet = np.flatnonzero(z > 0)
    distance = np.hypot(xs[wet, None] - xs[None, :], ys[wet, None] - ys[None, :])
    rise = z[wet, None] - z[None, :]
    assert np.all(rise <= icr * (distance + flow.particle_spacing) + 1e-12)
    budget = flow.budget
    assert budget.soil.bed == np.float64(budget.soil.bed)
    assert abs(budget.soil.bed - initial) / initial < 1e-9
    assert budget.relative_error < 1e-9
