"""A straight flume with a loose bed and steady water inflow (docs/model.md 10.6)."""

import numpy as np
from landlab import RasterModelGrid

from landlab_debris import DebrisFlowParticles


def flume(gradient, length=120, width=4, bed_from=10, bed_to=100, soil=1.0, dx=1.0):
    """Flume dipping towards x = 0, open at its low end, with a loose bed.

    The surface is one plane: the loose bed fills a trench cut into the base.
    """
    grid = RasterModelGrid((width + 2, length + 2), xy_spacing=dx)
    grid.set_closed_boundaries_at_grid_edges(True, True, False, True)
    grid.add_field("topographic__elevation", gradient * grid.x_of_node, at="node")
    depth = grid.add_zeros("soil__depth", at="node")
    loose = (grid.x_of_node >= bed_from) & (grid.x_of_node <= bed_to)
    depth[loose] = soil
    grid.add_zeros("surface_water__depth", at="node")
    return grid


def run_inflow(grid, duration, inflow_depth=0.05, inflow_at=(105, 112), step=1.0,
               **kwargs):
    """Add ``inflow_depth`` of water on the inflow cells every ``step`` seconds.

    Returns the component and the outflow soil and water volumes per step.
    """
    flow = DebrisFlowParticles(grid, **kwargs)
    water = grid.at_node["surface_water__depth"]
    core = grid.core_nodes
    source = core[(grid.x_of_node[core] >= inflow_at[0]) & (grid.x_of_node[core] <= inflow_at[1])]
    out = []
    for _ in range(int(round(duration / step))):
        water[source] = inflow_depth
        before = flow.budget
        flow.run_one_step(step)
        after = flow.budget
        out.append((after.soil.outflow - before.soil.outflow,
                    after.water.outflow - before.water.outflow))
    return flow, np.array(out)


def loose_channel(dx, length=96.0, width=16.0, gradient=0.25, soil=2.0):
    """A walled channel of ``length`` x ``width`` m dipping towards x = 0, open there.

    Loose in-situ soil ``soil`` m thick lies from x = 8 m to ``length - 24`` m;
    water is added above it (:func:`pour`). The same channel at any node
    spacing ``dx`` (which must divide the width).
    """
    grid = RasterModelGrid((int(round(width / dx)) + 2, int(round(length / dx)) + 2),
                           xy_spacing=dx, xy_of_lower_left=(-dx, -dx))
    grid.set_closed_boundaries_at_grid_edges(True, True, False, True)
    grid.add_field("topographic__elevation", gradient * grid.x_of_node, at="node")
    depth = grid.add_zeros("soil__depth", at="node")
    x = grid.x_of_node
    depth[(x >= 8.0) & (x <= length - 24.0)] = soil
    grid.add_zeros("surface_water__depth", at="node")
    return grid


def pour(grid, flow, discharge, pour_time, total_time, at=(-20.0, -8.0)):
    """Add ``discharge`` m3/s of water on the cells between ``at`` m from the top end.

    Runs ``total_time`` seconds in 1 s calls, pouring for the first
    ``pour_time``; returns the bed soil lost per m3 of water added.
    """
    x = grid.x_of_node
    top = x[grid.core_nodes].max()
    core = grid.core_nodes
    source = core[(x[core] >= top + at[0]) & (x[core] <= top + at[1])]
    water = grid.at_node["surface_water__depth"]
    soil_before = flow.budget.soil.bed
    for second in range(int(total_time)):
        if second < pour_time:
            water[source] = discharge / (source.size * grid.dx * grid.dx)
        flow.run_one_step(1.0)
    budget = flow.budget
    return (soil_before - budget.soil.bed) / budget.water.added
