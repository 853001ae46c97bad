"""Set-ups shared by the physics tests: grids, layers and analytic solutions."""

import inspect

import numpy as np
from landlab import RasterModelGrid

from landlab_debris import DebrisFlowParticles
from landlab_debris.workflows.synthetic import landslide, valley

G = 9.81
#: The component's default courant_number, and half of it: every physical
#: result is tested at both steps.
COURANT = inspect.signature(DebrisFlowParticles).parameters["courant_number"].default
HALF_COURANT = 0.5 * COURANT


def flat_grid(shape, dx=1.0, closed=True):
    """A flat raster with zero soil; closed edges by default."""
    grid = RasterModelGrid(shape, xy_spacing=dx)
    if closed:
        grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    grid.add_zeros("topographic__elevation", at="node")
    grid.add_zeros("soil__depth", at="node")
    return grid


def plane(shape, gradient, dx=1.0, closed=True, open_foot=False, soil=0.0, along="x"):
    """A plane rising at ``gradient`` along +x (or +y), under ``soil`` m of soil.

    ``closed`` closes the four edges, all but the foot (the low edge, at
    x = 0 or y = 0) with ``open_foot``; ``closed=False`` leaves them open.
    The bed is the plane plus the soil.
    """
    grid = RasterModelGrid(shape, xy_spacing=dx)
    if closed:
        foot = not open_foot
        grid.set_closed_boundaries_at_grid_edges(True, True, foot if along == "x" else True,
                                                 foot if along == "y" else True)
    rise = grid.x_of_node if along == "x" else grid.y_of_node
    grid.add_field("topographic__elevation", gradient * rise + soil, at="node")
    grid.add_full("soil__depth", soil, at="node")
    return grid


def release(grid, where, thickness):
    """Lay ``thickness`` m of new soil on the nodes ``where`` and release it.

    The soil and the bed rise by ``thickness`` there and
    ``debris_flow__release_thickness`` (made if the grid has none) holds it.
    """
    grid.at_node["soil__depth"][where] += thickness
    grid.at_node["topographic__elevation"][where] += thickness
    if "debris_flow__release_thickness" not in grid.at_node:
        grid.add_zeros("debris_flow__release_thickness", at="node")
    grid.at_node["debris_flow__release_thickness"][where] = thickness


def interior_speed(flow):
    """Mean ``vx`` of the particles between the 35th and 65th percentiles of x."""
    x = flow.particles["x"]
    lo, hi = np.percentile(x, [35, 65])
    inside = (x > lo) & (x < hi)
    return flow.particles["vx"][inside].mean()


def small_valley():
    """The synthetic valley of 30 x 12 nodes at 5 m with a 12 m landslide, 2 m deep."""
    grid = valley((30, 12), 5.0)
    landslide(grid, (27.5, 110.0), 12.0, 2.0)
    return grid


def ritter_depth(xi, t, h0, g=G):
    """Ritter's dam-break depth at distance ``xi`` past the dam (dry bed)."""
    c0 = np.sqrt(g * h0)
    h = (2.0 * c0 - xi / t) ** 2 / (9.0 * g)
    h = np.where(xi <= -c0 * t, h0, h)
    return np.where(xi >= 2.0 * c0 * t, 0.0, h)


def dam_break(particle_spacing, particle_height, times, reservoir=40, length=120, width=8,
              h_res=1.0, dx=1.0, **kwargs):
    """Frictionless water dam break in a closed flat channel of ``dx`` cells.

    The channel is ``length`` x ``width`` m of core cells (walls all round).
    The reservoir fills the cells of the first ``reservoir`` metres; the dam is
    the face ``reservoir`` m from the channel's upstream wall. Returns the node
    positions past the dam, for each time the profile of the flow depth that
    the component writes (``debris_flow__flow_depth``) averaged across the
    channel, and the component.
    """
    nx = int(round(length / dx))
    ny = int(round(width / dx))
    grid = flat_grid((ny + 2, nx + 2), dx=dx)
    water = grid.add_zeros("surface_water__depth", at="node")
    core = grid.core_nodes
    wall = 0.5 * dx  # the upstream wall face
    dam = wall + reservoir
    water[core[grid.x_of_node[core] < dam]] = h_res
    if particle_height is not None:  # None: the component's default
        kwargs["particle_height"] = particle_height
    # (the reservoir is water particles: with the grid's sheet the field would be the sheet)
    kwargs.setdefault("runoff_model", "particles")
    flow = DebrisFlowParticles(grid, manning_n=0.0, particle_spacing=particle_spacing, **kwargs)
    depth = grid.at_node["debris_flow__flow_depth"].reshape(grid.shape)
    profiles = []
    elapsed = 0.0
    for t in times:
        flow.run_one_step(t - elapsed)
        elapsed = t
        profiles.append(depth[1:-1, 1:-1].mean(axis=0))
    return grid.x_of_node[1 : nx + 1] - dam, profiles, flow


def ritter_errors(xi, depth, t, h_res, g=G):
    """Contour, dam-depth and mean errors of a profile against Ritter's solution.

    Returns the relative error of the 0.1 ``h_res`` contour (judged against
    ``1.051 sqrt(g h_res) t``), the depth at the dam site over ``h_res`` (exact:
    4/9) and the mean absolute depth error over the wave
    (``-c0 t < xi < 2 c0 t``) over ``h_res``.
    """
    c0 = np.sqrt(g * h_res)
    contour = contour_position(xi, depth, 0.1 * h_res)
    contour_error = contour / (1.051 * c0 * t) - 1.0
    dam_depth = float(np.interp(0.0, xi, depth)) / h_res
    wave = (xi > -c0 * t) & (xi < 2.0 * c0 * t)
    mean_error = float(np.mean(np.abs(depth[wave] - ritter_depth(xi[wave], t, h_res)))) / h_res
    return contour_error, dam_depth, mean_error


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


#: tan(30 degrees), the incline of the block and Mangeney cases.
TAN30 = float(np.tan(np.radians(30.0)))


def plane_onto_flat(dx=1.0, slope=TAN30, length=80.0, width=20.0, foot=40.0):
    """A closed box: a plane of ``slope`` above x = ``foot`` m, flat (a fan) below it."""
    grid = RasterModelGrid((int(round(width / dx)) + 2, int(round(length / dx)) + 2),
                           xy_spacing=dx, xy_of_lower_left=(-dx, -dx))
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    x = grid.x_of_node
    grid.add_field("topographic__elevation", np.where(x > foot, slope * (x - foot), 0.0),
                   at="node")
    grid.add_zeros("soil__depth", at="node")
    return grid


def hillside_with_film(film, gradient, **kwargs):
    """1 m of soil on a 12 x 40 plane of ``gradient`` (1 m cells), open at its foot
    (x = 0), under a water film ``film`` m deep; the component at ``critical_slope`` 0.15
    and ``kwargs``."""
    grid = RasterModelGrid((12, 40), xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, False, True)
    grid.add_field("topographic__elevation", gradient * grid.x_of_node + 1.0, at="node")
    grid.add_ones("soil__depth", at="node")
    water = grid.add_zeros("surface_water__depth", at="node")
    water[grid.core_nodes] = film
    kwargs.setdefault("runoff_model", "particles")  # the film is water particles
    return grid, DebrisFlowParticles(grid, critical_slope=0.15, **kwargs)


#: The raining plane of the runoff tests (tests/test_rain_runoff.py,
#: tests/test_outlet_section.py): gradient, Manning n, rain (mm/hr: 5 mm takes
#: 197.8 s, so with the rain added every 5 s a cell releases 5.06 mm at every
#: 200 s, clear of round-off in the sums of the rain), length and width (m).
RAIN_SLOPE, RAIN_MANNING, RAIN_INTENSITY = 0.1, 0.05, 91.0
RAIN_LENGTH, RAIN_WIDTH = 200.0, 50.0


def raining_plane_flow(dx, rain_particle_depth=0.005, courant_number=COURANT, **keywords):
    """The plane under steady rain, its foot (the right edge, x max) open, with ``dx`` cells:
    the component.

    Water only (no soil, no mixing), ``particle_height`` 0.5 m; ``keywords``
    go to the component.
    """
    grid = RasterModelGrid((int(RAIN_WIDTH / dx) + 2, int(RAIN_LENGTH / dx) + 2),
                           xy_spacing=dx)
    grid.add_field("topographic__elevation",
                   RAIN_SLOPE * (grid.x_of_node.max() - grid.x_of_node), at="node")
    grid.add_zeros("soil__depth", at="node")
    grid.set_closed_boundaries_at_grid_edges(False, True, True, True)  # the foot is open
    return DebrisFlowParticles(grid, manning_n=RAIN_MANNING, rainfall_intensity=RAIN_INTENSITY,
                               rain_particle_depth=rain_particle_depth,
                               diffusion_coefficient=0.0, courant_number=courant_number,
                               particle_height=0.5, **keywords)
