"""Set-ups shared by the physics tests: grids, layers and analytic solutions."""

import numpy as np
from landlab import RasterModelGrid

from landlab_debris import DebrisFlowParticles

G = 9.81


def flat_grid(shape, dx=1.0, closed=True):
    """A flat raster with zero soil; closed edges by default."""
    grid = RasterModelGrid(shape, xy_spacing=dx)
    if closed:
        grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    grid.add_zeros("topographic__elevation", at="node")
    grid.add_zeros("soil__depth", at="node")
    return grid


def ritter_depth(xi, t, h0, g=G):
    """Ritter's dam-break depth at distance ``xi`` past the dam (dry bed)."""
    c0 = np.sqrt(g * h0)
    h = (2.0 * c0 - xi / t) ** 2 / (9.0 * g)
    h = np.where(xi <= -c0 * t, h0, h)
    return np.where(xi >= 2.0 * c0 * t, 0.0, h)


def dam_break(particle_spacing, particle_height, times, reservoir=40, length=120, width=8,
              h_res=1.0, **kwargs):
    """Frictionless water dam break in a closed flat channel of 1 m cells.

    The reservoir fills the cells of x = 1 .. ``reservoir`` m; the dam is the
    face at x = reservoir + 0.5 m. Returns the node positions past the dam,
    for each time the profile of the flow depth that the component writes
    (``debris_flow__flow_depth``) averaged across the channel, and the
    component.
    """
    grid = flat_grid((width + 2, length + 2))
    water = grid.add_zeros("surface_water__depth", at="node")
    core = grid.core_nodes
    water[core[grid.x_of_node[core] <= reservoir]] = h_res
    flow = DebrisFlowParticles(grid, manning_n=0.0, particle_spacing=particle_spacing,
                               particle_height=particle_height, **kwargs)
    dam = reservoir + 0.5
    depth = grid.at_node["debris_flow__flow_depth"].reshape(grid.shape)
    profiles = []
    elapsed = 0.0
    for t in times:
        flow.run_one_step(t - elapsed)
        elapsed = t
        profiles.append(depth[1:-1, 1:-1].mean(axis=0))
    return grid.x_of_node[1 : length + 1] - dam, profiles, flow


def contour_position(xi, depth, level):
    """Furthest position where the depth still reaches ``level``."""
    wet = np.flatnonzero(depth >= level)
    if wet.size == 0:
        return np.nan
    k = wet.max()
    if k + 1 == depth.size:
        return xi[k]
    # linear interpolation between the last node above the level and the next
    return xi[k] + (depth[k] - level) / (depth[k] - depth[k + 1]) * (xi[k + 1] - xi[k])
