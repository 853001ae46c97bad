"""A sheet of water on a plane runs at its Manning speed, at any time step.

Manning's resistance (docs/model.md Section 4) balances gravity on a uniform
sheet of depth h on a plane of gradient S at the normal speed
``v = h**(2/3) S**(1/2) / n`` (R_h = h). The friction term is stiff for thin
sheets (its rate ``g n**2 v / h**(4/3)`` is 1.5 /s here, so that the default
step is 0.7 of its time scale): integrated with the speed at the start of
the step, the sheet ran 28 % slower at the default step and 14 % at half of
it (speed / Manning speed 0.72 and 0.86, measured before the fix). This
checks the speed of the uniform middle of a draining sheet against that
formula, with each particle's own kernel depth, at both steps.
"""

import numpy as np
import pytest
from landlab import RasterModelGrid

from cases import COURANT, HALF_COURANT
from landlab_debris import DebrisFlowParticles

SLOPE = 0.05
MANNING = 0.05
DEPTH = 0.02


def draining_sheet(courant, dx=1.0, duration=30.0, particle_spacing=None):
    """A 60 m sheet of 2 cm of water on a plane with an open foot, after ``duration`` s.

    ``particle_spacing`` is d0 (m), by default ``dx``.
    """
    grid = RasterModelGrid((8, int(round(80 / dx)) + 1), xy_spacing=dx)
    grid.set_closed_boundaries_at_grid_edges(True, True, False, True)  # foot at x = 0 open
    grid.add_field("topographic__elevation", SLOPE * grid.x_of_node, at="node")
    grid.add_zeros("soil__depth", at="node")
    water = grid.add_zeros("surface_water__depth", at="node")
    core = grid.core_nodes
    water[core[(grid.x_of_node[core] >= 10.0) & (grid.x_of_node[core] <= 70.0)]] = DEPTH
    flow = DebrisFlowParticles(grid, manning_n=MANNING, courant_number=courant,
                               particle_spacing=particle_spacing, runoff_model="particles")
    flow.run_one_step(duration)
    return flow


@pytest.mark.parametrize("courant, dx, d0", [(COURANT, 1.0, None), (HALF_COURANT, 1.0, None),
                                             (COURANT, 1.0, 0.5), (COURANT, 2.0, None)])
def test_a_sheet_runs_at_its_manning_speed(courant, dx, d0):
    """At the default step and half of it, d0 = dx and dx/2, on 1 m and 2 m cells."""
    flow = draining_sheet(courant, dx=dx, particle_spacing=d0)
    p = flow.particles
    # the middle of the sheet: behind the front, ahead of the thinning tail
    # (the kinematic wave runs up at 5/3 v, 17 m in 30 s), away from the walls
    width = (flow.grid.shape[0] - 1) * dx
    middle = ((p["x"] > 25.0) & (p["x"] < 45.0) & (p["y"] > 1.5 * dx)
              & (p["y"] < width - 1.5 * dx))
    assert middle.sum() > 100
    speed = np.hypot(p["vx"], p["vy"])[middle]
    manning_speed = p["depth"][middle] ** (2.0 / 3.0) * np.sqrt(SLOPE) / MANNING
    ratio = speed / manning_speed
    # 1 %: the slope projection (the speed along the bed is the formula's;
    # the horizontal one is cos(phi) = 0.9988 of it) and the sheet's own
    # pressure gradient are below 0.5 % (measured 0.9973 at C 0.1, 0.2 and 0.4,
    # at d0 = dx/2 and on 2 m cells)
    assert np.median(ratio) == pytest.approx(1.0, abs=0.01)
    assert np.percentile(ratio, 90) - np.percentile(ratio, 10) < 0.02
    assert flow.budget.relative_error < 1e-12
