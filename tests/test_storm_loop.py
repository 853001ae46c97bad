"""A coupling loop of storms on a real DEM costs the same storm after storm (issue 21).

One component on hugo_site (examples/hugo_site, 10 m cells, its watershed
outlet; water only, Manning n 0.05, ``particle_height`` 0.05) takes five
storms in a row, as a landscape-evolution loop would give it: each 10 minutes
of 50 mm/hr and 20 minutes of drainage, in calls of 30 s. Before rain joined
the flow as it fell, the water left on the grid piled up from storm to storm
and each storm took longer than the last (5.5, 28.6 and 56.3 s for three).
The work of each storm is measured by its particle-steps (sub-steps times
particles) plus the node-steps of the grid's sheet of runoff (its steps
times the nodes; the default ``runoff_model="grid"`` carries this water-only
storm on the grid), which the wall time follows on an unloaded machine and
which do not depend on the machine's load; its CPU time is printed beside it.
"""

import time
from pathlib import Path

import numpy as np
import pytest

from overland_reference import dem_grid
from landlab_debris import DebrisFlowParticles

DEM = Path(__file__).resolve().parent.parent / "examples" / "hugo_site" / "hugo_site.asc"
STORMS = 5
INTENSITY = 50.0
RAIN_CALLS, DRAIN_CALLS, CALL = 20, 40, 30.0
#: issue 21: each storm's cost within 1.5 times the first's
COST_RATIO = 1.5


@pytest.mark.slow
def test_each_storm_of_a_loop_costs_about_what_the_first_did():
    grid, _ = dem_grid(DEM)
    grid.add_zeros("soil__depth", at="node")
    flow = DebrisFlowParticles(grid, manning_n=0.05, particle_height=0.05,
                               diffusion_coefficient=0.0)
    work, lines = [], []
    for storm in range(STORMS):
        steps0, psteps0, sheet0 = flow.number_of_substeps, flow.particle_steps, flow.runoff_steps
        out0, added0 = flow.budget.water.outflow, flow.budget.water.added
        cpu = time.process_time()
        flow.rainfall_intensity = INTENSITY
        for _ in range(RAIN_CALLS):
            flow.run_one_step(CALL)
        flow.rainfall_intensity = 0.0
        for _ in range(DRAIN_CALLS):
            flow.run_one_step(CALL)
        work.append(flow.particle_steps - psteps0
                    + (flow.runoff_steps - sheet0) * grid.number_of_nodes)
        water = flow.budget.water
        lines.append(f"storm {storm + 1}: {time.process_time() - cpu:5.1f} s CPU, "
                     f"{flow.number_of_substeps - steps0} sub-steps, {flow.runoff_steps - sheet0} steps "
                     f"of the sheet, {work[-1]} particle- and node-steps, "
                     f"{(water.outflow - out0) / (water.added - added0):.2f} of its rain out, "
                     f"{water.moving + water.pending + water.runoff:.0f} m3 left on the grid")
    print("\n".join(lines))
    ratios = np.array(work) / work[0]
    assert ratios.max() <= COST_RATIO, lines
    assert flow.budget.relative_error < 1e-12
