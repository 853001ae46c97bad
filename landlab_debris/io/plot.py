"""Pictures of a debris-flow run: maps over the terrain, particles, time series, animation.

:func:`plot_runout` draws two panels, each over a hillshade of
``topographic__elevation`` with elevation contours: the largest flow depth
(``debris_flow__max_flow_depth``) and the deposit thickness
(``debris_flow__deposit_thickness``). The outline of the ground that was
released or entrained (``debris_flow__erosion_depth > 0``) is drawn on both.
:func:`plot_maps` maps any node fields the same way (one panel each),
:func:`plot_probability` the probability maps of an ensemble
(:mod:`landlab_debris.ensemble`),
:func:`plot_particles` draws the particles coloured by their soil
concentration, :func:`plot_time_series` the volumes and the front of a
recorded run against time, :func:`plot_two_step` the two steps of a rainfall
event (:mod:`landlab_debris.workflows.two_step`), and :func:`animate` writes a recorded run as an
animated GIF (through Pillow) or MP4 (when ffmpeg is installed). The two
pictures against time live in :mod:`.time_series` and the pieces every
picture shares (figure, hillshade, ticks) in :mod:`.figures`; all are here.

Every function that is given a ``path`` draws with matplotlib's Agg renderer
and needs no display.
"""

import numpy as np
from landlab import NodeStatus

from .figures import (STYLE, coordinate_ticks, extent_of, field_units, figure_size, fill_closed,
                      hillshade, new_figure, nice_interval)
from .time_series import animate, plot_time_series

__all__ = ["plot_runout", "plot_maps", "plot_particles", "plot_time_series", "animate",
           "plot_two_step", "plot_probability"]

_PANELS = (
    ("debris_flow__max_flow_depth", "Largest flow depth", "viridis"),
    ("debris_flow__deposit_thickness", "Deposit thickness", "magma_r"),
)


def plot_runout(grid, path=None, ax=None, *, threshold=0.01, contour_interval=None, dpi=150):
    """Map the largest flow depth and the deposit of a run over the terrain.

    Parameters
    ----------
    grid : RasterModelGrid
        After a run of :class:`~landlab_debris.DebrisFlowParticles`: with
        ``topographic__elevation``, ``debris_flow__max_flow_depth`` and
        ``debris_flow__deposit_thickness`` at nodes.
    path : str or path-like, optional
        Save the figure there as PNG (with matplotlib's Agg renderer, so no
        display is needed).
    ax : sequence of two matplotlib Axes, optional
        Draw into these; by default a new figure with two panels is made.
    threshold : float, optional
        Depths and thicknesses below this (m) are left transparent.
    contour_interval : float, optional
        Elevation contour interval (m); by default about ten contours over
        the relief.
    dpi : int, optional
        Resolution of the saved PNG.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from landlab_debris.workflows.synthetic import valley
    >>> grid = valley((30, 12), 5.0)
    >>> for name in ("debris_flow__max_flow_depth", "debris_flow__deposit_thickness"):
    ...     _ = grid.add_zeros(name, at="node")
    >>> grid.at_node["debris_flow__max_flow_depth"][100:110] = 1.0
    >>> fig = plot_runout(grid)
    >>> len(fig.axes)  # two maps and their colour bars
    4
    >>> fig.axes[0].get_aspect()
    1.0
    >>> import matplotlib.pyplot as plt
    >>> plt.close(fig)
    """
    from matplotlib.colors import LightSource
    from matplotlib.lines import Line2D

    for name in ("topographic__elevation",) + tuple(name for name, _, _ in _PANELS):
        if name not in grid.at_node:
            raise ValueError(f"{name}: required node field is missing from the grid")

    if ax is None:
        fig = new_figure(path, figure_size(grid))
        axes = fig.subplots(1, 2, sharex=True, sharey=True)
    else:
        axes = list(ax)
        if len(axes) != 2:
            raise ValueError(f"ax: expected two Axes, got {len(axes)}")
        fig = axes[0].figure

    closed = (grid.status_at_node == NodeStatus.CLOSED).reshape(grid.shape)
    z = np.asarray(grid.at_node["topographic__elevation"], dtype=float).reshape(grid.shape)
    z_fill = fill_closed(z, closed)
    shade = LightSource(azdeg=315, altdeg=50).hillshade(z_fill, vert_exag=1.0,
                                                        dx=grid.dx, dy=grid.dy)
    extent = extent_of(grid)
    xs = grid.x_of_node.reshape(grid.shape)[0]
    ys = grid.y_of_node.reshape(grid.shape)[:, 0]
    relief = np.nanmax(z_fill) - np.nanmin(z_fill)
    if contour_interval is None:
        contour_interval = nice_interval(relief / 10.0) if relief > 0 else 1.0
    levels = np.arange(np.floor(np.nanmin(z_fill) / contour_interval) * contour_interval,
                       np.nanmax(z_fill) + contour_interval, contour_interval)
    eroded = None
    if "debris_flow__erosion_depth" in grid.at_node:
        eroded = (grid.at_node["debris_flow__erosion_depth"] > 0.0).reshape(grid.shape)

    for axis, (name, title, cmap) in zip(axes, _PANELS):
        axis.imshow(np.ma.masked_array(shade, mask=closed), cmap="gray", origin="lower",
                    extent=extent, vmin=-0.5, vmax=1.3, interpolation="nearest")
        if len(levels) > 1:
            axis.contour(xs, ys, np.ma.masked_array(z, mask=closed), levels=levels,
                         colors="k", linewidths=0.4, alpha=0.5)
        values = np.asarray(grid.at_node[name], dtype=float).reshape(grid.shape)
        image = np.ma.masked_array(values, mask=closed | (values < threshold))
        vmax = float(values[~closed].max()) if np.any(~closed) else 0.0
        mappable = axis.imshow(image, cmap=cmap, origin="lower", extent=extent,
                               vmin=0.0, vmax=max(vmax, threshold), interpolation="nearest")
        if eroded is not None and np.any(eroded) and not np.all(eroded):
            axis.contour(xs, ys, eroded.astype(float), levels=[0.5], colors="tab:red",
                         linewidths=1.0)
            axis.legend(handles=[Line2D([], [], color="tab:red", linewidth=1.0,
                                        label="released or eroded ground")],
                        loc="lower right", fontsize="small", framealpha=0.8)
        fig.colorbar(mappable, ax=axis,
                     label=f"{title.lower()} ({field_units(grid, name)})", shrink=0.85)
        axis.set_title(title)
        axis.set_aspect("equal")
        coordinate_ticks(axis, fig, len(axes))
    axes[0].set_ylabel("y (m)")

    if path is not None:
        fig.savefig(path, dpi=dpi, format="png")
    return fig


def plot_maps(grid, names, path=None, *, threshold=1e-3, columns=2, dpi=120, titles=None,
              limits=None, cmap=None):
    """Map node fields over a hillshade, one panel each.

    Values whose magnitude is below ``threshold`` and NaN values (an
    arrival time where the flow never came) are left transparent. A field
    that changes sign (``debris_flow__net_bed_change``) gets a diverging
    colour map centred on zero.

    Parameters
    ----------
    grid : RasterModelGrid
        With ``topographic__elevation`` and the fields to map.
    names : sequence of str
        Node fields.
    path : str or path-like, optional
        Save the figure there as PNG.
    threshold : float, optional
        Smallest magnitude drawn.
    columns : int, optional
        Panels per row.
    dpi : int, optional
        Resolution of the saved PNG.
    titles : sequence of str, optional
        A title per panel, instead of one made from the field's name.
    limits : tuple of float, optional
        (low, high) of every colour bar, instead of each field's range.
    cmap : str, optional
        The colour map of every panel, instead of each field's own.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from landlab_debris.workflows.synthetic import valley
    >>> grid = valley((30, 12), 5.0)
    >>> speed = grid.add_zeros("debris_flow__max_speed", at="node")
    >>> speed[100:110] = 3.0
    >>> fig = plot_maps(grid, ["debris_flow__max_speed", "soil__depth"])
    >>> len(fig.axes)  # two maps and their colour bars
    4
    >>> import matplotlib.pyplot as plt
    >>> plt.close(fig)
    """
    names = list(names)
    for name in ["topographic__elevation"] + names:
        if name not in grid.at_node:
            raise ValueError(f"{name}: required node field is missing from the grid")
    rows = -(-len(names) // columns)
    cols = min(columns, len(names))
    width, height = figure_size(grid, width=5.0 * cols)
    fig = new_figure(path, (width, height * rows))
    axes = np.atleast_1d(fig.subplots(rows, cols, sharex=True, sharey=True, squeeze=False)
                         ).ravel()
    closed = (grid.status_at_node == NodeStatus.CLOSED).reshape(grid.shape)
    extent = extent_of(grid)
    if titles is not None and len(titles) != len(names):
        raise ValueError(f"titles: expected {len(names)}, got {len(titles)}")
    for k, (axis, name) in enumerate(zip(axes, names)):
        title, colours, diverging = STYLE.get(name, (name.split("__")[-1].replace("_", " ")
                                                      .capitalize(), "viridis", False))
        title = title if titles is None else titles[k]
        colours = colours if cmap is None else cmap
        hillshade(axis, grid, closed, extent)
        values = np.asarray(grid.at_node[name], dtype=float).reshape(grid.shape)
        hidden = closed | ~np.isfinite(values) | (np.abs(np.nan_to_num(values)) < threshold)
        shown = values[~hidden]
        if limits is not None:
            low, high = limits
        elif diverging:
            top = float(np.abs(shown).max()) if shown.size else 1.0
            low, high = -top, top
        else:
            low, high = ((float(shown.min()), float(shown.max())) if shown.size else (0.0, 1.0))
            if low == high:
                high = low + 1.0
        image = axis.imshow(np.ma.masked_array(values, mask=hidden), cmap=colours,
                            origin="lower", extent=extent, vmin=low, vmax=high,
                            interpolation="nearest")
        units = field_units(grid, name)
        fig.colorbar(image, ax=axis, label=f"{title.lower()} ({units})", shrink=0.85)
        axis.set_title(title)
        axis.set_aspect("equal")
        coordinate_ticks(axis, fig, cols, ylabel=k % cols == 0)
    for axis in axes[len(names):]:
        axis.set_visible(False)
    if path is not None:
        fig.savefig(path, dpi=dpi, format="png")
    return fig


def _grid_of_maps(dataset):
    """A raster grid with the ``topographic__elevation`` and node status of a map dataset."""
    from landlab import RasterModelGrid

    x, y = dataset["x"].values, dataset["y"].values
    grid = RasterModelGrid((y.size, x.size), xy_spacing=float(x[1] - x[0]),
                           xy_of_lower_left=(float(x[0]), float(y[0])))
    grid.status_at_node[:] = dataset["status_at_node"].values.ravel()
    grid.add_field("topographic__elevation",
                   np.nan_to_num(dataset["topographic__elevation"].values.ravel()), at="node")
    return grid


def plot_probability(dataset, path=None, *, thresholds=None, speed=False, dpi=120):
    """Map the probabilities of an ensemble: exceedance of thresholds, and being reached.

    Parameters
    ----------
    dataset : xarray.Dataset
        From :func:`landlab_debris.ensemble.reduce_members` (or the NetCDF
        it was written to).
    path : str or path-like, optional
        Save the figure there as PNG.
    thresholds : sequence of float, optional
        The thresholds mapped, among the dataset's (default: all).
    speed : bool, optional
        Map the exceedance of the largest speed instead of the largest depth.
    dpi : int, optional
        Resolution of the saved PNG.

    Returns
    -------
    matplotlib.figure.Figure
        One panel per threshold and one of the probability of being reached;
        zero probabilities are transparent.

    Examples
    --------
    >>> import numpy as np, xarray as xr
    >>> from landlab_debris.workflows.synthetic import valley
    >>> grid = valley((30, 12), 5.0)
    >>> p = np.zeros((2, 30, 12))
    >>> p[:, 10:20, 4:8] = [[[0.5]], [[0.25]]]
    >>> ds = xr.Dataset({
    ...     "probability_of_depth_exceedance": (("depth_threshold", "y", "x"), p),
    ...     "probability_reached": (("y", "x"), p[0]),
    ...     "topographic__elevation": (("y", "x"),
    ...                                grid.at_node["topographic__elevation"].reshape(30, 12)),
    ...     "status_at_node": (("y", "x"), grid.status_at_node.reshape(30, 12))},
    ...     coords={"depth_threshold": [0.5, 1.0], "y": np.arange(30) * 5.0,
    ...             "x": np.arange(12) * 5.0})
    >>> fig = plot_probability(ds)
    >>> [axis.get_title() for axis in fig.axes[:3]]  # then the colour bars
    ['P(largest depth > 0.5 m)', 'P(largest depth > 1 m)', 'P(reached)']
    >>> import matplotlib.pyplot as plt
    >>> plt.close(fig)
    """
    variable, dim, label, units = (
        ("probability_of_speed_exceedance", "speed_threshold", "largest speed", "m/s")
        if speed else ("probability_of_depth_exceedance", "depth_threshold", "largest depth",
                       "m"))
    available = dataset[dim].values
    chosen = available if thresholds is None else np.atleast_1d(thresholds)
    grid = _grid_of_maps(dataset)
    names, titles = [], []
    for k, value in enumerate(chosen):
        if not np.any(np.isclose(available, value)):
            raise ValueError(f"thresholds: {value:g} is not one of the dataset's "
                             f"({', '.join(f'{v:g}' for v in available)})")
        name = f"probability__{dim}_{k}"
        values = dataset[variable].values[np.argmin(np.abs(available - value))]
        grid.add_field(name, values.ravel(), at="node", units="1")
        names.append(name)
        titles.append(f"P({label} > {value:g} {units})")
    grid.add_field("probability__reached", dataset["probability_reached"].values.ravel(),
                   at="node", units="1")
    return plot_maps(grid, names + ["probability__reached"], path, threshold=1e-9,
                     columns=min(3, len(names) + 1), dpi=dpi, titles=titles + ["P(reached)"],
                     limits=(0.0, 1.0), cmap="YlOrRd")


def plot_particles(flow, path=None, *, size=4.0, dpi=120):
    """Draw the moving particles over a hillshade, coloured by soil concentration.

    Parameters
    ----------
    flow : DebrisFlowParticles
        A component (its grid gives the terrain).
    path : str or path-like, optional
        Save the figure there as PNG.
    size : float, optional
        Marker size (points squared).
    dpi : int, optional
        Resolution of the saved PNG.

    Returns
    -------
    matplotlib.figure.Figure
    """
    grid = flow.grid
    fig = new_figure(path, figure_size(grid, width=6.0))
    axis = fig.subplots()
    closed = (grid.status_at_node == NodeStatus.CLOSED).reshape(grid.shape)
    extent = extent_of(grid)
    hillshade(axis, grid, closed, extent)
    p = flow.particles
    points = axis.scatter(p["x"], p["y"], c=p["c"], s=size, cmap="copper_r", vmin=0.0,
                          vmax=flow.max_concentration, linewidths=0)
    fig.colorbar(points, ax=axis, label="soil concentration (1)", shrink=0.85)
    axis.set_xlim(extent[:2])
    axis.set_ylim(extent[2:])
    axis.set_aspect("equal")
    axis.set_title(f"{flow.number_of_particles} particles at t = {flow.time:g} s")
    axis.ticklabel_format(useOffset=False, style="plain")
    if path is not None:
        fig.savefig(path, dpi=dpi, format="png")
    return fig


def plot_two_step(result, path=None, *, threshold=0.05, dpi=120):
    """Four panels of a two-step run (:func:`landlab_debris.workflows.two_step.two_step_event`).

    Step 1's loose deposit (the change of ``soil__depth`` it made), step 2's
    largest flow depth and net bed change, each over a hillshade with the
    valley mouth drawn, and the soil that has passed the mouth against time.

    Parameters
    ----------
    result : dict
        What ``two_step_event`` returned (its component holds the grid).
    path : str or path-like, optional
        Save the figure there as PNG.
    threshold : float, optional
        Smallest thickness or depth (m) drawn on the maps.
    dpi : int, optional
        Resolution of the saved PNG.

    Returns
    -------
    matplotlib.figure.Figure
    """
    grid = result["component"].grid
    width, height = figure_size(grid, width=10.0)
    fig = new_figure(path, (width, 2.0 * height))
    axes = fig.subplots(2, 2).ravel()
    closed = (grid.status_at_node == NodeStatus.CLOSED).reshape(grid.shape)
    extent = extent_of(grid)
    mouth = result["mouth"]
    panels = (
        (result["step1_bed_change"], "Step 1: loose deposit and scars", "RdBu", True),
        (grid.at_node["debris_flow__max_flow_depth"], "Step 2: largest flow depth", "viridis",
         False),
        (grid.at_node["debris_flow__net_bed_change"], "Step 2: net bed change", "RdBu", True),
    )
    for axis, (values, title, cmap, diverging) in zip(axes, panels):
        hillshade(axis, grid, closed, extent)
        values = np.asarray(values, dtype=float).reshape(grid.shape)
        hidden = closed | ~np.isfinite(values) | (np.abs(np.nan_to_num(values)) < threshold)
        shown = values[~hidden]
        top = float(np.abs(shown).max()) if shown.size else 1.0
        limits = (-top, top) if diverging else (0.0, top)
        image = axis.imshow(np.ma.masked_array(values, mask=hidden), cmap=cmap, origin="lower",
                            extent=extent, vmin=limits[0], vmax=limits[1],
                            interpolation="nearest")
        fig.colorbar(image, ax=axis, label="m", shrink=0.85)
        axis.plot(grid.x_of_node[mouth], grid.y_of_node[mouth], ".", color="orange",
                  markersize=2, label="valley mouth")
        axis.set_title(title)
        axis.set_aspect("equal")
    axes[0].legend(loc="lower left", fontsize="small")
    axis = axes[3]
    minutes = result["times"] / 60.0
    axis.plot(minutes, result["soil_past_mouth"], color="tab:brown",
              label="soil past the mouth")
    axis.set_xlabel("time since the rain began (min)")
    axis.set_ylabel("soil past the valley mouth (m3 of solids)")
    axis.set_title("Step 2: soil delivered past the mouth")
    twin = axis.twinx()
    twin.plot(minutes, result["mouth_concentration"], color="tab:blue", alpha=0.6,
              label="concentration at the mouth")
    twin.set_ylabel("soil concentration at the mouth", color="tab:blue")
    twin.set_ylim(0.0, 0.7)
    handles = [line for a in (axis, twin) for line in a.get_lines()]
    axis.legend(handles=handles, loc="upper left", fontsize="small")
    if path is not None:
        fig.savefig(path, dpi=dpi, format="png")
    return fig
