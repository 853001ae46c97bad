"""Frictionless water dam break against Ritter's solution (docs/model.md Section 10.4).

Judged on the 0.1 h0 contour (at 1.051 sqrt(g h0) t past the dam), the depth at
the dam site (4/9 h0) and the mean depth error over the wave, all read from the
flow depth the component writes to the grid, averaged across the channel.
"""

import numpy as np
import pytest

from cases import G, contour_position, dam_break, ritter_depth

TIMES = (2.0, 4.0, 6.0)


@pytest.mark.parametrize(
    "particle_spacing, particle_height",
    [(1.0, 0.25), (0.5, 0.5)],
    ids=["d0=h0", "d0=h0/2"],
)
def test_dam_break_follows_ritter(particle_spacing, particle_height):
    h_res = 1.0
    xi, profiles, flow = dam_break(particle_spacing, particle_height, TIMES, h_res=h_res)
    c0 = np.sqrt(G * h_res)
    for t, depth in zip(TIMES, profiles):
        contour = contour_position(xi, depth, 0.1 * h_res)
        assert contour == pytest.approx(1.051 * c0 * t, rel=0.10), t
        dam_depth = np.interp(0.0, xi, depth)
        assert dam_depth == pytest.approx(4.0 / 9.0 * h_res, rel=0.15), t
        wave = (xi > -c0 * t) & (xi < 2.0 * c0 * t)
        error = np.mean(np.abs(depth[wave] - ritter_depth(xi[wave], t, h_res)))
        assert error < 0.1 * h_res, t
    assert flow.budget.relative_error < 1e-9
    assert flow.budget.water.outflow == 0.0
