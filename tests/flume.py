"""Flumes: a straight flume with a loose bed and steady water inflow (docs/model.md
Section 10, check 6), a walled channel, and the USGS debris-flow flume in kind."""

import math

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
    kwargs.setdefault("runoff_model", "particles")  # the inflow is water particles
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


def channel_uptake(dx, d0, courant, erosion_law):
    """Bed soil taken up per m3 of water: 4 m3/s poured for 30 s into :func:`loose_channel`
    (``dx``), watched for 45 s, at particle spacing ``d0`` and ``courant``, under
    ``erosion_law``; the budget closes to 1e-9."""
    grid = loose_channel(dx)
    flow = DebrisFlowParticles(grid, particle_spacing=d0, courant_number=courant,
                               erosion_law=erosion_law, runoff_model="particles")
    per_water = pour(grid, flow, 4.0, 30, 45)
    assert flow.budget.relative_error < 1e-9
    return per_water


#: The USGS debris-flow flume in kind (Reid et al. 2011; Iverson et al. 2011):
#: 95 m long at 31 degrees, 2 m wide, ending on a 2-degree runout pad; 6 m3
#: of saturated debris behind a gate at its head; a bed 12 cm thick (normal
#: to the flume) from 6 m to 53 m below the gate.
USGS = dict(length=95.0, angle=31.0, width=2.0, pad_angle=2.0, release=6.0, bed=0.12,
            bed_from=6.0, bed_to=53.0)


def usgs_flume(dx=0.5, pad_length=30.0, pad_width=10.0, bed=True, release_length=3.0):
    """The USGS flume (:data:`USGS`) on a raster of spacing ``dx``, dipping towards x = 0.

    The runout pad spans x = 0 to ``pad_length`` (open at x = 0, walled
    elsewhere) and is ``pad_width`` wide; the flume rises from its end, with
    walls beside it. The release (``debris_flow__release_thickness``) fills
    the top ``release_length`` m (horizontal) of the flume with 6 m3; the
    erodible bed (``bed`` False: a rigid flume) is in-situ soil. Returns the
    grid and the x of the slope break (m).
    """
    u = USGS
    tan_flume = math.tan(math.radians(u["angle"]))
    cos_flume = math.cos(math.radians(u["angle"]))
    run = u["length"] * cos_flume  # the flume's horizontal length
    ncols = int(round((pad_length + run) / dx)) + 3
    nrows = int(round(pad_width / dx)) + 3
    grid = RasterModelGrid((nrows, ncols), xy_spacing=dx, xy_of_lower_left=(-dx, -dx))
    grid.set_closed_boundaries_at_grid_edges(True, True, False, True)
    x = grid.x_of_node
    y = grid.y_of_node
    middle = 0.5 * (nrows - 3) * dx
    in_flume = np.abs(y - middle) < 0.5 * u["width"]
    base = np.where(x <= pad_length, math.tan(math.radians(u["pad_angle"])) * x,
                    math.tan(math.radians(u["pad_angle"])) * pad_length
                    + tan_flume * (x - pad_length))
    closed = (x > pad_length) & ~in_flume & (grid.status_at_node == 0)
    grid.status_at_node[closed] = 4
    top = pad_length + run
    core = grid.status_at_node == 0
    depth = np.zeros(grid.number_of_nodes)
    if bed:
        below_gate = (top - x) / cos_flume
        bedded = core & in_flume & (below_gate >= u["bed_from"]) & (below_gate <= u["bed_to"])
        depth[bedded] = u["bed"] / cos_flume  # vertical thickness of a 12 cm normal bed
    gate = core & in_flume & (x > top - release_length)
    thickness = u["release"] / (gate.sum() * dx * dx)
    depth[gate] = thickness
    grid.add_field("topographic__elevation", base + depth, at="node")
    grid.add_field("soil__depth", depth, at="node")
    release = grid.add_zeros("debris_flow__release_thickness", at="node")
    release[gate] = thickness
    return grid, pad_length
