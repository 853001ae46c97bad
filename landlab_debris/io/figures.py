"""The drawing pieces that every picture of :mod:`.plot` and :mod:`.time_series` shares.

A figure that needs no display (:func:`new_figure`), its size for the grid's
aspect, the hillshade of the terrain with closed nodes filled in, the map's
extent and readable coordinate ticks, the style of each field (title, colour
map, diverging or not) and its units.
"""

import numpy as np

#: Title, colour map and whether the colour map is diverging, per node field.
STYLE = {
    "debris_flow__max_speed": ("Largest speed", "plasma", False),
    "debris_flow__max_momentum_flux": ("Largest momentum flux", "inferno_r", False),
    "debris_flow__arrival_time": ("Arrival time", "viridis_r", False),
    "debris_flow__net_bed_change": ("Net bed change", "RdBu", True),
    "debris_flow__flow_depth": ("Flow depth", "viridis", False),
}


def coordinate_ticks(axis, fig, columns, *, ylabel=False):
    """Map coordinates that stay readable: few x ticks, plain numbers, turned when long.

    Projected coordinates have six or seven digits; on a panel a few inches
    wide, more than about three of them run into each other, so the number
    of x ticks follows the panel's width and long labels are turned.
    """
    from matplotlib.ticker import MaxNLocator

    width = fig.get_size_inches()[0] / max(1, columns)
    axis.xaxis.set_major_locator(MaxNLocator(nbins=max(2, int(width // 1.6)), prune=None))
    axis.yaxis.set_major_locator(MaxNLocator(nbins=5))
    axis.ticklabel_format(useOffset=False, style="plain")
    axis.tick_params(axis="x", labelrotation=30)
    for label in axis.get_xticklabels():
        label.set_horizontalalignment("right")
    axis.set_xlabel("x (m)")
    if ylabel:
        axis.set_ylabel("y (m)")


def figure_size(grid, width=10.0):
    """Width and height (inches) that fit two panels of the grid's aspect."""
    aspect = (grid.shape[0] * grid.dy) / (grid.shape[1] * grid.dx)
    height = 0.5 * width * 0.75 * aspect + 1.0
    return width, float(np.clip(height, 3.0, 10.0))


def fill_closed(z, closed, passes=3):
    """Elevations with closed nodes filled from their open neighbours, for shading.

    A few passes of neighbour means fill the margin that the hillshade's
    gradient sees; what remains is set to the mean of the open nodes.
    """
    z = np.where(closed, np.nan, np.asarray(z, dtype=float))
    if not np.any(~np.isnan(z)):
        return np.zeros_like(z)
    for _ in range(passes):
        missing = np.isnan(z)
        if not np.any(missing):
            break
        padded = np.pad(z, 1, constant_values=np.nan)
        neighbours = np.stack([padded[:-2, 1:-1], padded[2:, 1:-1],
                               padded[1:-1, :-2], padded[1:-1, 2:]])
        count = np.sum(~np.isnan(neighbours), axis=0)
        total = np.nansum(neighbours, axis=0)
        fill = missing & (count > 0)
        z[fill] = total[fill] / count[fill]
    return np.where(np.isnan(z), np.nanmean(z), z)


def nice_interval(step):
    """Round a positive step to 1, 2 or 5 times a power of ten."""
    power = 10.0 ** np.floor(np.log10(step))
    for factor in (1.0, 2.0, 5.0, 10.0):
        if step <= factor * power:
            return factor * power
    return 10.0 * power


def new_figure(path, size):
    """A figure of ``size`` inches: on the Agg canvas when it is to be saved, else pyplot's."""
    if path is not None:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        fig = Figure(figsize=size, layout="constrained")
        FigureCanvasAgg(fig)
        return fig
    import matplotlib.pyplot as plt

    return plt.figure(figsize=size, layout="constrained")


def hillshade(axis, grid, closed, extent):
    """Draw the hillshade of ``topographic__elevation`` on ``axis``, closed nodes blank."""
    from matplotlib.colors import LightSource

    z = np.asarray(grid.at_node["topographic__elevation"], dtype=float).reshape(grid.shape)
    shade = LightSource(azdeg=315, altdeg=50).hillshade(fill_closed(z, closed),
                                                        vert_exag=1.0, dx=grid.dx, dy=grid.dy)
    axis.imshow(np.ma.masked_array(shade, mask=closed), cmap="gray", origin="lower",
                extent=extent, vmin=-0.5, vmax=1.3, interpolation="nearest")


def extent_of(grid):
    """The map's (left, right, bottom, top) in m: the nodes' cells, edges included."""
    half = 0.5 * grid.dx
    return (grid.x_of_node.min() - half, grid.x_of_node.max() + half,
            grid.y_of_node.min() - half, grid.y_of_node.max() + half)


def field_units(grid, name):
    """Units of a node field: the component's, else the grid's, else ``"-"``."""
    from ..component.debris_flow_particles import DebrisFlowParticles

    if name in DebrisFlowParticles._info:
        return DebrisFlowParticles.var_units(name)
    units = grid.at_node.units.get(name) if hasattr(grid.at_node, "units") else None
    return units if units and units != "?" else "-"
