"""Maps of a debris-flow run: the largest flow depth and the deposit over the terrain.

:func:`plot_runout` draws two panels, each over a hillshade of
``topographic__elevation`` with elevation contours: the largest flow depth
(``debris_flow__max_flow_depth``) and the deposit thickness
(``debris_flow__deposit_thickness``). The outline of the ground that was
released or entrained (``debris_flow__erosion_depth > 0``) is drawn on both.
"""

import numpy as np
from landlab import NodeStatus

__all__ = ["plot_runout"]

_PANELS = (
    ("debris_flow__max_flow_depth", "Largest flow depth", "viridis"),
    ("debris_flow__deposit_thickness", "Deposit thickness", "magma_r"),
)


def _units(name):
    from .component import DebrisFlowParticles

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
    >>> from landlab_debris.synthetic import valley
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
    from matplotlib.ticker import MaxNLocator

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
        fig.colorbar(mappable, ax=axis, label=f"{title.lower()} ({_units(name)})",
                     shrink=0.85)
        axis.set_title(title)
        axis.set_aspect("equal")
        axis.set_xlabel("x (m)")
        axis.xaxis.set_major_locator(MaxNLocator(nbins=4))
        axis.ticklabel_format(useOffset=False, style="plain")
    axes[0].set_ylabel("y (m)")

    if path is not None:
        fig.savefig(path, dpi=dpi, format="png")
    return fig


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
