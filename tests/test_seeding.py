"""Seeding a layer into particles (landlab_debris/grid/seeding.py)."""

import numpy as np
import pytest

from landlab_debris.grid.seeding import square_layer
from landlab_debris.physics.terrain import node_of


@pytest.mark.parametrize("jitter", [0.15, 0.45])
def test_every_particle_is_seeded_inside_its_own_cell(jitter):
    """From 1 to 40 particles per cell, each particle lies in the cell it came from.

    A cell of k sites that is not a square number is seeded on a rank-1
    lattice, whose sites come within dx / (2k) of the cell's edge: less than
    the jitter (a fraction of dx / sqrt(k)) from k = 12 at the default 0.15.
    Until 20 Dec 2026 such a shift carried particles out of their cell, into
    the wall beside a deep lake (20 % tilt, 18 particles per cell), where
    they could never move again and held its relaxation short of rest.
    """
    dx, nrows, ncols = 2.0, 5, 9
    counts = np.arange(1, 41)
    nodes = np.array([1 * ncols + 1, 1 * ncols + 7, 3 * ncols + 4])
    node_x = (nodes % ncols) * dx
    node_y = (nodes // ncols) * dx
    rng = np.random.default_rng(3)
    for k in counts:
        volume = 0.1
        thickness = np.full(nodes.size, k * volume / dx**2)
        x, y, v, owner = square_layer(nodes, thickness, node_x, node_y, dx, volume, jitter, rng)
        assert x.size == k * nodes.size
        home = np.array([node_of(px, py, 0.0, 0.0, dx, nrows, ncols) for px, py in zip(x, y)])
        np.testing.assert_array_equal(home, owner, err_msg=f"{k} particles per cell")
        assert v.sum() == pytest.approx(thickness.sum() * dx**2, rel=1e-12)
