"""A column of loose soil collapses on flat ground into a pile (docs/model.md 10.5).

What the pile does, measured: the column (5 x 5 m, 4 m high, at c_max) does not
creep down to its repose slope; it collapses, runs out with the momentum it
gained and stops from motion, leaving a pile much flatter than i_cr. Its mean
flank slope, the height over the radius of the circle of its area, is
0.27-0.37 i_cr for i_cr = 0.1 to 1.0 (1 m particles, default step; 0.30 at
i_cr = 0.5, 0.30 at half the step or half the particle height, 0.24 with
0.5 m particles), and no two neighbouring nodes are steeper than i_cr (the
steepest at i_cr = 0.5: 0.29, diagonals included; 0.24-0.29 in every case
here). The model's check 10.5, no slope steeper than i_cr, is the upper
bound; the band of the mean slope is what makes the pile's height follow
i_cr (a yield 5x too weak leaves a pile of 0.05 i_cr). At i_cr = 0.1 the
check does not hold node to node: the thin toe ends in steps of one
particle's deposit (0.185 at 0.25 m particles on 1 m nodes), so the bound is
tested at i_cr = 0.5, and the band at 0.1 and 1.0 as well.
"""

import numpy as np
import pytest

from cases import COURANT, HALF_COURANT, flat_grid, release
from landlab_debris import DebrisFlowParticles

ICR = 0.5


def collapse(icr, **keywords):
    """The column's collapse on a closed 30 x 30 m flat grid; the surface and the component."""
    grid = flat_grid((30, 30))
    column = (np.abs(grid.x_of_node - 14.5) < 2.5) & (np.abs(grid.y_of_node - 14.5) < 2.5)
    release(grid, column, 4.0)
    flow = DebrisFlowParticles(grid, critical_slope=icr, **keywords)
    for _ in range(60):
        flow.run_one_step(1.0)
        if flow.number_of_particles == 0:
            break
    return grid.at_node["topographic__elevation"].reshape(grid.shape), column, flow


def steepest_neighbour_slope(surface, dx):
    """The largest slope between two nodes of a raster, its diagonals included."""
    along = max(np.abs(np.diff(surface, axis=0)).max(), np.abs(np.diff(surface, axis=1)).max())
    diagonal = max(np.abs(surface[1:, 1:] - surface[:-1, :-1]).max(),
                   np.abs(surface[1:, :-1] - surface[:-1, 1:]).max()) / np.sqrt(2.0)
    return max(along, diagonal) / dx


def mean_flank_slope(surface, dx):
    """The pile's height over the radius of a circle of the area it covers."""
    area = np.count_nonzero(surface > 0.0) * dx * dx
    return surface.max() / np.sqrt(area / np.pi)


@pytest.mark.parametrize("keywords", [
    {"particle_height": 0.25, "courant_number": COURANT},
    {"particle_height": 0.25, "courant_number": HALF_COURANT},
    {"particle_height": 0.125, "courant_number": COURANT},
    {"particle_height": 0.25, "particle_spacing": 0.5, "courant_number": COURANT},
], ids=["d0=1", "half-step", "half-height", "d0=0.5"])
def test_a_column_collapses_into_a_pile_flatter_than_its_critical_slope(keywords):
    surface, column, flow = collapse(ICR, **keywords)
    grid = flow.grid
    assert flow.number_of_particles == 0  # it stopped, all of it back in the bed
    # it spread: lower and wider than the column
    assert surface.max() < 4.0
    assert np.count_nonzero(surface > 0) > 2 * np.count_nonzero(column)
    # check 10.5: nowhere steeper than i_cr (measured at most 0.58 i_cr)
    assert steepest_neighbour_slope(surface, grid.dx) <= ICR
    # the pile stopped from motion: its flank 0.24-0.30 i_cr in these cases
    # (band 0.2-0.45 i_cr: the 0.27-0.37 i_cr of i_cr = 0.1-1.0 and the 0.24
    # of 0.5 m particles, with 0.03 i_cr to spare below and 0.08 above)
    assert 0.2 * ICR < mean_flank_slope(surface, grid.dx) < 0.45 * ICR
    budget = flow.budget
    initial = budget.soil.initial_bed
    assert abs(budget.soil.bed - initial) / initial < 1e-9
    assert budget.relative_error < 1e-9


@pytest.mark.parametrize("icr", [0.1, 1.0])
def test_the_pile_follows_its_critical_slope(icr):
    """At i_cr = 0.1 and 1.0 the flank is 0.27 and 0.37 i_cr, within the same band."""
    surface, _, flow = collapse(icr, particle_height=0.25)
    assert 0.2 * icr < mean_flank_slope(surface, flow.grid.dx) < 0.45 * icr
