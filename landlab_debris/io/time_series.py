"""Pictures of a recorded run against time: its volumes, front and hydrograph, and its animation.

:func:`plot_time_series` draws the volumes of a recorded run
(:func:`landlab_debris.io.run_and_record`) against time, with the front of a
slide or the outlet hydrograph of a rain event; :func:`animate` writes the
snapshots of one field as an animated GIF (through Pillow) or MP4 (when ffmpeg
is installed). Both are also in :mod:`landlab_debris.io.plot`.
"""

import numpy as np

from .figures import STYLE, fill_closed, new_figure

__all__ = ["plot_time_series", "animate"]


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

    fig = new_figure(path, (7.0, 6.5 if hydrograph else 4.0))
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
    shade = LightSource(azdeg=315, altdeg=50).hillshade(fill_closed(z, closed),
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
                        cmap=STYLE.get(field, (None, "viridis"))[1], origin="lower",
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
