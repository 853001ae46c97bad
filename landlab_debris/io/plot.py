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
animated GIF (through Pillow) or MP4 (when ffmpeg is installed).

Every function that is given a ``path`` draws with matplotlib's Agg renderer
and needs no display.
"""

import numpy as np
from landlab import NodeStatus

__all__ = ["plot_runout", "plot_maps", "plot_particles", "plot_time_series", "animate",
           "plot_two_step", "plot_probability"]

_PANELS = (
    ("debris_flow__max_flow_depth", "Largest flow depth", "viridis"),
    ("debris_flow__deposit_thickness", "Deposit thickness", "magma_r"),
)


def _units(name):
    from ..component import DebrisFlowParticles

    return DebrisFlowParticles.var_units(name)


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
        if path is not None:
            from matplotlib.backends.backend_agg import FigureCanvasAgg
            from matplotlib.figure import Figure

            fig = Figure(figsize=_figure_size(grid), layout="constrained")
            FigureCanvasAgg(fig)
        else:
            import matplotlib.pyplot as plt

            fig = plt.figure(figsize=_figure_size(grid), layout="constrained")
        axes = fig.subplots(1, 2, sharex=True, sharey=True)
    else:
        axes = list(ax)
        if len(axes) != 2:
            raise ValueError(f"ax: expected two Axes, got {len(axes)}")
        fig = axes[0].figure

    closed = (grid.status_at_node == NodeStatus.CLOSED).reshape(grid.shape)
    z = np.asarray(grid.at_node["topographic__elevation"], dtype=float).reshape(grid.shape)
    z_fill = _fill_closed(z, closed)
    shade = LightSource(azdeg=315, altdeg=50).hillshade(z_fill, vert_exag=1.0,
                                                        dx=grid.dx, dy=grid.dy)
    half = 0.5 * grid.dx
    extent = (grid.x_of_node.min() - half, grid.x_of_node.max() + half,
              grid.y_of_node.min() - half, grid.y_of_node.max() + half)
    xs = grid.x_of_node.reshape(grid.shape)[0]
    ys = grid.y_of_node.reshape(grid.shape)[:, 0]
    relief = np.nanmax(z_fill) - np.nanmin(z_fill)
    if contour_interval is None:
        contour_interval = _nice_interval(relief / 10.0) if relief > 0 else 1.0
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
        fig.colorbar(mappable, ax=axis, label=f"{title.lower()} ({_units(name)})",
                     shrink=0.85)
        axis.set_title(title)
        axis.set_aspect("equal")
        _coordinate_ticks(axis, fig, len(axes))
    axes[0].set_ylabel("y (m)")

    if path is not None:
        fig.savefig(path, dpi=dpi, format="png")
    return fig


def _coordinate_ticks(axis, fig, columns, *, ylabel=False):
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


def _figure_size(grid, width=10.0):
    """Width and height (inches) that fit two panels of the grid's aspect."""
    aspect = (grid.shape[0] * grid.dy) / (grid.shape[1] * grid.dx)
    height = 0.5 * width * 0.75 * aspect + 1.0
    return width, float(np.clip(height, 3.0, 10.0))


def _fill_closed(z, closed, passes=3):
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


def _nice_interval(step):
    """Round a positive step to 1, 2 or 5 times a power of ten."""
    power = 10.0 ** np.floor(np.log10(step))
    for factor in (1.0, 2.0, 5.0, 10.0):
        if step <= factor * power:
            return factor * power
    return 10.0 * power


_STYLE = {
    "debris_flow__max_speed": ("Largest speed", "plasma", False),
    "debris_flow__max_momentum_flux": ("Largest momentum flux", "inferno_r", False),
    "debris_flow__arrival_time": ("Arrival time", "viridis_r", False),
    "debris_flow__net_bed_change": ("Net bed change", "RdBu", True),
    "debris_flow__flow_depth": ("Flow depth", "viridis", False),
}


def _new_figure(path, size):
    if path is not None:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        fig = Figure(figsize=size, layout="constrained")
        FigureCanvasAgg(fig)
        return fig
    import matplotlib.pyplot as plt

    return plt.figure(figsize=size, layout="constrained")


def _hillshade(axis, grid, closed, extent):
    from matplotlib.colors import LightSource

    z = np.asarray(grid.at_node["topographic__elevation"], dtype=float).reshape(grid.shape)
    shade = LightSource(azdeg=315, altdeg=50).hillshade(_fill_closed(z, closed),
                                                        vert_exag=1.0, dx=grid.dx, dy=grid.dy)
    axis.imshow(np.ma.masked_array(shade, mask=closed), cmap="gray", origin="lower",
                extent=extent, vmin=-0.5, vmax=1.3, interpolation="nearest")


def _extent(grid):
    half = 0.5 * grid.dx
    return (grid.x_of_node.min() - half, grid.x_of_node.max() + half,
            grid.y_of_node.min() - half, grid.y_of_node.max() + half)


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
    width, height = _figure_size(grid, width=5.0 * cols)
    fig = _new_figure(path, (width, height * rows))
    axes = np.atleast_1d(fig.subplots(rows, cols, sharex=True, sharey=True, squeeze=False)
                         ).ravel()
    closed = (grid.status_at_node == NodeStatus.CLOSED).reshape(grid.shape)
    extent = _extent(grid)
    if titles is not None and len(titles) != len(names):
        raise ValueError(f"titles: expected {len(names)}, got {len(titles)}")
    for k, (axis, name) in enumerate(zip(axes, names)):
        title, colours, diverging = _STYLE.get(name, (name.split("__")[-1].replace("_", " ")
                                                      .capitalize(), "viridis", False))
        title = title if titles is None else titles[k]
        colours = colours if cmap is None else cmap
        _hillshade(axis, grid, closed, extent)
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
        units = _field_units(grid, name)
        fig.colorbar(image, ax=axis, label=f"{title.lower()} ({units})", shrink=0.85)
        axis.set_title(title)
        axis.set_aspect("equal")
        _coordinate_ticks(axis, fig, cols, ylabel=k % cols == 0)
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


def _field_units(grid, name):
    from ..component import DebrisFlowParticles

    if name in DebrisFlowParticles._info:
        return DebrisFlowParticles.var_units(name)
    units = grid.at_node.units.get(name) if hasattr(grid.at_node, "units") else None
    return units if units and units != "?" else "-"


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
    fig = _new_figure(path, _figure_size(grid, width=6.0))
    axis = fig.subplots()
    closed = (grid.status_at_node == NodeStatus.CLOSED).reshape(grid.shape)
    extent = _extent(grid)
    _hillshade(axis, grid, closed, extent)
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


def plot_time_series(dataset, path=None, *, front=None, hydrograph=False, dpi=120):
    """Volumes of a recorded run against time, with the front of a slide or the outlet hydrograph.

    Parameters
    ----------
    dataset : xarray.Dataset
        From :func:`landlab_debris.io.run_and_record` (budget variables).
    path : str or path-like, optional
        Save the figure there as PNG.
    front : array_like, optional
        Distance of the front at each snapshot (m), e.g. from
        :func:`landlab_debris.io.summary.front_distance`: drawn on a second axis.
    hydrograph : bool, optional
        Add a panel of the discharge of water and of soil through the open
        boundaries against time (:func:`landlab_debris.io.summary.outlet_hydrograph`),
        with its peak marked: the figure of a rain event.
    dpi : int, optional
        Resolution of the saved PNG.

    Returns
    -------
    matplotlib.figure.Figure
        Its axes: the volumes, then the front's (if given), then the
        hydrograph's (if asked).

    Examples
    --------
    >>> import xarray as xr
    >>> zero = ("time", [0.0, 0.0, 0.0])
    >>> ds = xr.Dataset({f"{m}_{t}": zero for m in ("soil", "water")
    ...                  for t in ("moving", "deposited", "outflow", "entrained")},
    ...                 coords={"time": [0.0, 5.0, 10.0]})
    >>> ds["water_outflow"] = ("time", [0.0, 10.0, 15.0])
    >>> fig = plot_time_series(ds, hydrograph=True)
    >>> fig.axes[1].get_ylabel(), fig.axes[1].get_legend() is not None
    ('discharge (m3/s)', True)
    >>> import matplotlib.pyplot as plt
    >>> plt.close(fig)
    """
    from .summary import _seconds, outlet_hydrograph

    fig = _new_figure(path, (7.0, 6.5 if hydrograph else 4.0))
    axes = np.atleast_1d(fig.subplots(2 if hydrograph else 1, 1, sharex=bool(hydrograph)))
    axis = axes[0]
    t = _seconds(dataset["time"].values)
    for label, terms in (("moving", ("moving",)), ("deposited", ("deposited",)),
                         ("out of the grid", ("outflow",)), ("entrained", ("entrained",))):
        volume = sum(dataset[f"{m}_{term}"].values for m in ("soil", "water") for term in terms)
        axis.plot(t, volume, label=label)
    if not hydrograph:  # else the hydrograph below carries the shared time axis
        axis.set_xlabel("time (s)")
    axis.set_ylabel("volume of mixture (m3)")
    lines = axis.get_legend_handles_labels()
    if front is not None:
        other = axis.twinx()
        other.plot(t, np.asarray(front, dtype=float), "k--", label="front (runout so far)")
        other.set_ylabel("distance from the top of the source (m)")
        more = other.get_legend_handles_labels()
        lines = (lines[0] + more[0], lines[1] + more[1])
    axis.legend(*lines, loc="best", fontsize="small")
    axis.set_title("Volumes and front" if front is not None else "Volumes")
    if hydrograph:
        q = outlet_hydrograph(dataset)
        lower = axes[1]
        # a step per interval between snapshots: the mean discharge over it
        edges = np.concatenate([[t[0]], q["time"]]) if q["time"].size else t[:1]
        for key, label, colour in (("water_discharge", "water", "tab:blue"),
                                   ("soil_discharge", "soil", "tab:brown")):
            values = q[key]
            lower.stairs(values, edges, color=colour, label=label) if values.size else (
                lower.plot([], [], color=colour, label=label))
        if q["time"].size and np.max(q["water_discharge"]) > 0.0:
            k = int(np.argmax(q["water_discharge"]))
            lower.plot(q["time"][k], q["water_discharge"][k], "v", color="tab:blue",
                       label=f"water peak {q['water_discharge'][k]:.3g} m3/s at "
                             f"{q['time'][k]:g} s")
        lower.set_xlabel("time (s)")
        lower.set_ylabel("discharge (m3/s)")
        lower.set_title("Outlet hydrograph (through the open boundaries)")
        lower.legend(loc="best", fontsize="small")
    if path is not None:
        fig.savefig(path, dpi=dpi, format="png")
    return fig


def animate(dataset, path, *, field="debris_flow__flow_depth", threshold=0.01, fps=5, dpi=80):
    """Write a recorded run as an animation: one frame per snapshot of ``field``.

    Parameters
    ----------
    dataset : xarray.Dataset
        From :func:`landlab_debris.io.run_and_record`, with
        ``topographic__elevation`` and ``field``.
    path : str or path-like
        ``.gif`` (Pillow) or ``.mp4`` (needs ffmpeg; a GIF beside it is
        written instead when ffmpeg is missing).
    field : str, optional
        The field drawn over the hillshade.
    threshold : float, optional
        Values below this are left transparent.
    fps : int, optional
        Frames per second.
    dpi : int, optional
        Resolution.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    from pathlib import Path

    from matplotlib import animation
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.colors import LightSource
    from matplotlib.figure import Figure

    path = Path(path)
    values = np.asarray(dataset[field].values, dtype=float)
    z = np.asarray(dataset["topographic__elevation"].values[0], dtype=float)
    closed = ~np.isfinite(z)
    x = dataset["x"].values
    y = dataset["y"].values
    dx = float(x[1] - x[0]) if x.size > 1 else 1.0
    extent = (x[0] - dx / 2, x[-1] + dx / 2, y[0] - dx / 2, y[-1] + dx / 2)
    shade = LightSource(azdeg=315, altdeg=50).hillshade(_fill_closed(z, closed),
                                                        vert_exag=1.0, dx=dx, dy=dx)
    aspect = (y[-1] - y[0] + dx) / (x[-1] - x[0] + dx)
    fig = Figure(figsize=(5.0, float(np.clip(5.0 * aspect, 3.0, 9.0)) + 0.6),
                 layout="constrained")
    FigureCanvasAgg(fig)
    axis = fig.subplots()
    axis.imshow(np.ma.masked_array(shade, mask=closed), cmap="gray", origin="lower",
                extent=extent, vmin=-0.5, vmax=1.3, interpolation="nearest")
    top = float(np.nanmax(values)) if np.any(np.isfinite(values)) else 1.0
    image = axis.imshow(np.ma.masked_less(np.nan_to_num(values[0]), threshold),
                        cmap=_STYLE.get(field, (None, "viridis"))[1], origin="lower",
                        extent=extent, vmin=0.0, vmax=max(top, threshold),
                        interpolation="nearest")
    units = dataset[field].attrs.get("units", "")
    fig.colorbar(image, ax=axis, label=f"{field} ({units})", shrink=0.85)
    axis.set_aspect("equal")
    title = axis.set_title("")
    times = dataset["time"].values

    def draw(k):
        image.set_data(np.ma.masked_less(np.nan_to_num(values[k]), threshold))
        title.set_text(f"t = {float(np.asarray(times[k], dtype=float)):g} s"
                       if np.issubdtype(np.asarray(times).dtype, np.number)
                       else f"{times[k]}")
        return image, title

    movie = animation.FuncAnimation(fig, draw, frames=len(times), blit=False)
    if path.suffix.lower() == ".mp4":
        if animation.writers.is_available("ffmpeg"):
            movie.save(path, writer=animation.FFMpegWriter(fps=fps), dpi=dpi)
            return path
        path = path.with_suffix(".gif")
    movie.save(path, writer=animation.PillowWriter(fps=fps), dpi=dpi)
    return path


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
    width, height = _figure_size(grid, width=10.0)
    fig = _new_figure(path, (width, 2.0 * height))
    axes = fig.subplots(2, 2).ravel()
    closed = (grid.status_at_node == NodeStatus.CLOSED).reshape(grid.shape)
    extent = _extent(grid)
    mouth = result["mouth"]
    panels = (
        (result["step1_bed_change"], "Step 1: loose deposit and scars", "RdBu", True),
        (grid.at_node["debris_flow__max_flow_depth"], "Step 2: largest flow depth", "viridis",
         False),
        (grid.at_node["debris_flow__net_bed_change"], "Step 2: net bed change", "RdBu", True),
    )
    for axis, (values, title, cmap, diverging) in zip(axes, panels):
        _hillshade(axis, grid, closed, extent)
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
