"""Runoff references: Landlab's ``OverlandFlow`` and our component, water only, on the same grid.

Issue 21 asks for runoff from real terrain to be checked against Landlab's
``OverlandFlow`` (de Almeida et al. 2012, with ``steep_slopes=True``) on the
same grid, Manning n and rain. This module runs either model for one storm
(a constant intensity for a duration, then none until the total time) and
returns the same record, :class:`RunoffRecord`, so that tests and
``benchmarks/bench_runoff.py`` compare them field by field:

- the hydrograph at the open boundary: the mean outflow discharge over each
  recording interval (m3/s) and the cumulative volume out (m3);
- the peak of that hydrograph and its time;
- the rain volume, the water still on the grid, and the fraction of the rain
  that is on the grid and moves faster than :data:`STILL_SPEED` (0.05 m/s).

Grids: :func:`dem_grid` reads an ESRI ASCII (or GeoTIFF) DEM with the
project's reader (:func:`landlab_debris.io.rasters.read_raster` and
:func:`~landlab_debris.io.rasters.grid_from_dem`), closes its NODATA nodes and
opens the watershed's outlet with Landlab's
``set_watershed_boundary_condition`` (the lowest node next to the boundary);
:func:`tilted_v_grid` builds the tilted V-catchment of the overland-flow
benchmarks (Di Giammarco et al. 1996; Panday and Huyakorn 2004): two planes
of 800 m x 1000 m sloping at 0.05 towards a 20 m wide channel that slopes at
0.02 towards its outlet, Manning n 0.015 on the planes and 0.15 in the
channel, rain of 10.8 mm/hr for 90 minutes (:data:`TILTED_V_STORM`).

The mass balance of :func:`run_overland_flow` is exact: ``rain + initial +
adjustment == on_grid + out`` to round-off, with the outflow summed from the
discharge on the links into open nodes at every internal step, and the
``adjustment`` the water that ``OverlandFlow`` itself creates or removes when
``steep_slopes`` resets depths below ``h_init`` (measured at every step
against the continuity update, not taken as a residual).

``OverlandFlow`` runs with ``theta`` 1 and ``alpha`` 0.35 (:data:`THETA`,
:data:`ALPHA`), not Landlab's 0.8 and 0.7: with those its outflow on a real
DEM changes by a factor of two as its own time step changes, and a reference
must not depend on its step.

References
----------
Bates, P. D., Horritt, M. S., Fewtrell, T. J. (2010). A simple inertial
formulation of the shallow water equations for efficient two-dimensional
flood inundation modelling. Journal of Hydrology 387, 33-45.

de Almeida, G. A. M., Bates, P., Freer, J. E., Souvignet, M. (2012). Improving
the stability of a simple formulation of the shallow water equations for 2-D
flood modeling. Water Resources Research 48, W05528.

Di Giammarco, P., Todini, E., Lamberti, P. (1996). A conservative finite
elements approach to overland flow: the control volume finite element
formulation. Journal of Hydrology 175, 267-291.

Panday, S., Huyakorn, P. S. (2004). A fully coupled physically-based
spatially-distributed model for evaluating surface/subsurface flow. Advances
in Water Resources 27, 361-382.
"""

import time
from dataclasses import dataclass, field

import numpy as np
from landlab import NodeStatus, RasterModelGrid

from landlab_debris.io.rasters import NODATA, grid_from_dem, read_raster

#: Speed (m/s) below which water counts as still (issue 21).
STILL_SPEED = 0.05
#: mm/hr to m/s.
MM_PER_HR = 1e-3 / 3600.0
#: ``OverlandFlow``'s weighting of the discharge with its neighbours'. Landlab's
#: default 0.8 (de Almeida et al. 2012) smooths the discharge at every step,
#: so the smoothing grows as the step shrinks, and on real DEMs the result
#: depends on ``alpha``: hugo_site, 50 mm/hr for 10 min, the outflow at 30 min
#: is 0.292 / 0.267 / 0.220 / 0.165 of the rain at alpha 0.7 / 0.35 / 0.175 /
#: 0.0875 and the peak 0.73 to 0.33 m3/s. With 1 (Bates et al. 2010: no
#: smoothing) it is 0.316 / 0.316 / 0.316 / 0.316 and the peak 0.795 / 0.786
#: / 0.785 / 0.785 m3/s (the St. Helens DEM: 0.139 to 0.140, peak 1.59 to
#: 1.56 m3/s), and ``steep_slopes`` keeps it stable.
THETA = 1.0
#: ``OverlandFlow``'s step coefficient (Landlab's default 0.7). At 0.7 the
#: tilted V-catchment's hydrograph overshoots its equilibrium (rain times
#: area, 4.86 m3/s) by 4.5 % (10 % with theta 0.8) before settling; at 0.35 and
#: below its peak is the equilibrium to 1e-3 and the figures above hold.
ALPHA = 0.35
#: ``OverlandFlow`` without its Froude cap (``steep_slopes=False``), the reference where the
#: cap binds (intense storms on steep slopes). Its step follows the deepest water only, so
#: on a grid still dry it is tens of seconds long while the rain falls; without the cap's
#: limiters that makes depths go negative (-24 mm on hugo_site at alpha 0.05) and the outflow
#: depend on where the harness cuts its steps (by half at the storm's end). With steps of at
#: most 1 s no depth goes below zero in hugo_site's intense storm (-0.02 mm in its weak
#: one, -0.4 mm at most on the St. Helens DEM),
#: and alpha 0.35, 0.1, 0.05 or 0.025, or steps of at most 0.25 s, move its outflow there by
#: < 0.4 %; alpha 0.1 keeps the St. Helens DEM within 0.2 % of 0.05 (0.35 is 8 % off there).
UNCAPPED = {"alpha": 0.1, "steep_slopes": False, "max_step": 1.0}


@dataclass(frozen=True)
class Storm:
    """Constant rain of ``intensity`` mm/hr for ``duration`` s, then none until ``total`` s."""

    intensity: float
    duration: float
    total: float

    def __post_init__(self):
        if not (self.intensity >= 0.0 and np.isfinite(self.intensity)):
            raise ValueError(f"intensity: must be finite and >= 0, got {self.intensity!r}")
        if not (self.duration > 0.0 and np.isfinite(self.duration)):
            raise ValueError(f"duration: must be finite and > 0, got {self.duration!r}")
        if not (self.total >= self.duration and np.isfinite(self.total)):
            raise ValueError(f"total: must be finite and >= duration, got {self.total!r}")


#: The tilted V-catchment's storm: 10.8 mm/hr (3e-6 m/s) for 90 minutes, watched for 3 hours.
TILTED_V_STORM = Storm(intensity=10.8, duration=5400.0, total=10800.0)


@dataclass(frozen=True)
class RunoffRecord:
    """What one run of a runoff model measured; the same fields for each model.

    Attributes
    ----------
    model : str
        ``"OverlandFlow"`` or ``"DebrisFlowParticles"``.
    storm : Storm
        The storm run.
    times : ndarray
        Ends of the recording intervals (s); the first interval starts at 0.
    discharge : ndarray
        Mean outflow discharge through the open boundary over each interval (m3/s).
    volume_out : ndarray
        Cumulative volume out (m3) at each of ``times``.
    moving_fraction : ndarray
        Fraction of the rain volume on the grid moving faster than
        :data:`STILL_SPEED`, at each of ``times``.
    rain_volume : float
        Rain that fell on the core cells over the whole storm (m3).
    on_grid : float
        Water on the grid at the end (m3): for ``OverlandFlow`` the depth on the
        core cells less the initial film; for ours moving + bed + pending + runoff.
    imbalance : float
        ``on_grid + volume_out[-1] - rain_volume - adjustment`` (m3): round-off.
    adjustment : float
        Water the model made or removed by itself (m3): for ``OverlandFlow``
        the resetting of depths below ``h_init``; zero for ours.
    wall_time : float
        Seconds of wall time for the run (grid building excluded).
    cpu_time : float
        Seconds of CPU time of this process over the run, all threads
        (``time.process_time``): a check on the wall time when other work
        shares the machine.
    extra : dict
        Model-specific figures (time steps, particle counts, pending rain).
    """

    model: str
    storm: Storm
    times: np.ndarray
    discharge: np.ndarray
    volume_out: np.ndarray
    moving_fraction: np.ndarray
    rain_volume: float
    on_grid: float
    imbalance: float
    adjustment: float
    wall_time: float
    cpu_time: float
    extra: dict = field(default_factory=dict)

    @property
    def peak_discharge(self):
        """Largest interval-mean outflow discharge (m3/s)."""
        return float(self.discharge.max()) if self.discharge.size else 0.0

    def peak_discharge_over(self, window):
        """Largest mean outflow discharge (m3/s) over consecutive ``window`` s from 0.

        Records at a finer interval give a comparable peak this way (the
        outflow is interpolated linearly between records).
        """
        if not (window > 0.0 and np.isfinite(window)):
            raise ValueError(f"window: must be finite and > 0, got {window!r}")
        ends = window * np.arange(int(self.times[-1] / window * (1.0 + 1e-12)) + 1)
        volume = [self.outflow_fraction_at(t) * self.rain_volume for t in ends]
        return float(np.max(np.diff(volume) / window))

    @property
    def peak_time(self):
        """Middle of the interval of the peak discharge (s)."""
        if not self.discharge.size:
            return float("nan")
        k = int(np.argmax(self.discharge))
        start = self.times[k - 1] if k > 0 else 0.0
        return 0.5 * float(start + self.times[k])

    @property
    def final_moving_fraction(self):
        """Fraction of the rain on the grid moving faster than :data:`STILL_SPEED` at the end."""
        return float(self.moving_fraction[-1])

    def outflow_fraction_at(self, t):
        """Fraction of the rain volume that has left by time ``t`` (s), linear between records."""
        times = np.concatenate(([0.0], self.times))
        out = np.concatenate(([0.0], self.volume_out))
        if t < 0.0 or t > times[-1] * (1.0 + 1e-12):
            raise ValueError(f"t: must be within 0 and {times[-1]} s, got {t!r}")
        return float(np.interp(t, times, out)) / self.rain_volume


# -- grids ---------------------------------------------------------------------------------
def dem_grid(path, *, boundaries="watershed"):
    """A RasterModelGrid of a DEM: NODATA closed, and the watershed outlet open.

    Parameters
    ----------
    path : str or path-like
        An ESRI ASCII grid (or any raster GDAL reads).
    boundaries : {"watershed", "open"}, optional
        ``"watershed"``: every perimeter and NODATA node closed except the
        outlet, the lowest node next to a closed one (Landlab's
        ``set_watershed_boundary_condition``; ``FIXED_VALUE``). ``"open"``:
        the DEM's outer edge open, NODATA closed.

    Returns
    -------
    grid : RasterModelGrid
        With ``topographic__elevation`` (NODATA nodes hold :data:`NODATA`).
    outlet : int or None
        The outlet node (``"watershed"``), or None.
    """
    if boundaries not in ("watershed", "open"):
        raise ValueError(f"boundaries: must be 'watershed' or 'open', got {boundaries!r}")
    grid = grid_from_dem(read_raster(path), edges="open")
    if boundaries == "open":
        return grid, None
    z = grid.at_node["topographic__elevation"]
    outlet = grid.set_watershed_boundary_condition(z, nodata_value=NODATA,
                                                   return_outlet_id=True)
    return grid, int(np.asarray(outlet).ravel()[0])


def coarsened_dem_grid(path, factor=2):
    """The watershed of :func:`dem_grid` on cells ``factor`` times as wide: block means.

    Each ``factor x factor`` block of the DEM's pixels (from the lower left;
    a last partial row or column is dropped) becomes one cell with their mean
    elevation, or NODATA (closed) if any of them is NODATA, so that every
    coarse cell is terrain; the outlet is the block that holds the fine grid's
    outlet, opened with ``set_watershed_boundary_condition_outlet_id`` (every
    other perimeter and NODATA node closed), the same layout as the fine grid.

    Parameters
    ----------
    path : str or path-like
        An ESRI ASCII grid (or any raster GDAL reads).
    factor : int, optional
        Cells per side of a block.

    Returns
    -------
    grid : RasterModelGrid
        With ``topographic__elevation``, ``dx`` the DEM's times ``factor``.
    outlet : int
        The outlet node.

    Examples
    --------
    >>> from pathlib import Path
    >>> hugo = Path(__file__).resolve().parent.parent / "examples/hugo_site/hugo_site.asc"
    >>> grid, outlet = coarsened_dem_grid(hugo)
    >>> grid.shape, grid.dx, int(grid.status_at_node[outlet])
    ((27, 38), 20.0, 1)
    """
    if not (isinstance(factor, int) and factor >= 1):
        raise ValueError(f"factor: must be an integer >= 1, got {factor!r}")
    fine, fine_outlet = dem_grid(path)
    rows, cols = fine.shape[0] // factor, fine.shape[1] // factor
    # the perimeter is closed but is terrain; NODATA nodes hold NODATA (grid_from_dem)
    dem = fine.at_node["topographic__elevation"].reshape(fine.shape)
    z = np.where(dem == NODATA, np.nan, dem)
    row, col = divmod(fine_outlet, fine.shape[1])
    blocks = z[:rows * factor, :cols * factor].reshape(rows, factor, cols, factor)
    coarse = blocks.mean(axis=(1, 3))  # NaN where any pixel of the block is NODATA
    if not (row // factor < rows and col // factor < cols):
        raise ValueError("factor: the outlet falls in the rows or columns it drops")
    outlet = (row // factor) * cols + col // factor
    if np.isnan(coarse.flat[outlet]):
        raise ValueError("factor: the outlet's block holds NODATA")
    grid = RasterModelGrid((rows, cols), xy_spacing=fine.dx * factor,
                           xy_of_lower_left=(fine.x_of_node[0] + 0.5 * (factor - 1) * fine.dx,
                                             fine.y_of_node[0] + 0.5 * (factor - 1) * fine.dx))
    elevation = np.where(np.isnan(coarse), NODATA, coarse).ravel()
    grid.add_field("topographic__elevation", elevation, at="node")
    grid.set_watershed_boundary_condition_outlet_id(outlet, elevation, nodata_value=NODATA)
    return grid, int(outlet)


def tilted_v_grid(dx=20.0, *, plane_width=800.0, length=1000.0, channel_width=20.0,
                  plane_slope=0.05, channel_slope=0.02, plane_n=0.015, channel_n=0.15):
    """The tilted V-catchment: two planes draining into a sloping channel, outlet at its foot.

    The channel runs along y, one row of cells ``channel_width`` wide (so
    ``dx`` must equal ``channel_width``, 20 m by default: the benchmark's 20 m
    channel); each plane is ``plane_width / dx`` columns wide and slopes at
    ``plane_slope`` towards the channel and ``channel_slope`` along it, so
    ``z = plane_slope * |x| + channel_slope * y`` at the node centres, the
    channel's nodes at ``x = 0`` (the planes' slope holds from node to node;
    the 10 m of half-channel on each side make each plane's drop 0.5 m less
    than in the continuous benchmark). The perimeter is closed except the
    node below the channel's lowest one, the outlet (``FIXED_VALUE``).

    Parameters
    ----------
    dx : float, optional
        Cell size (m); must equal ``channel_width``.
    plane_width, length, channel_width : float, optional
        Sizes (m) of each plane across and along the channel, and of the channel.
    plane_slope, channel_slope : float, optional
        Gradients across the planes towards the channel and along the channel.
    plane_n, channel_n : float, optional
        Manning n on the planes and in the channel (s m^-1/3).

    Returns
    -------
    grid : RasterModelGrid
        With ``topographic__elevation``.
    outlet : int
        The outlet node.
    manning_n : ndarray
        Manning n at each node.

    Examples
    --------
    >>> grid, outlet, n = tilted_v_grid()
    >>> grid.shape, grid.number_of_core_nodes * grid.dx ** 2  # 1620 m x 1000 m
    ((52, 83), 1620000.0)
    >>> float(grid.x_of_node[outlet]), float(grid.y_of_node[outlet])
    (0.0, -20.0)
    """
    if not np.isclose(dx, channel_width):
        raise ValueError(f"dx: must equal channel_width ({channel_width} m), got {dx!r}")
    half = int(round(plane_width / dx))
    ncols = 2 * half + 1 + 2
    nrows = int(round(length / dx)) + 2
    grid = RasterModelGrid((nrows, ncols), xy_spacing=dx,
                           xy_of_lower_left=(-(half + 1) * dx, -dx))
    x, y = grid.x_of_node, grid.y_of_node
    grid.add_field("topographic__elevation", plane_slope * np.abs(x) + channel_slope * y,
                   at="node")
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    outlet = int(np.flatnonzero((np.abs(x) < 0.5 * dx) & (y < 0.0))[0])
    grid.status_at_node[outlet] = NodeStatus.FIXED_VALUE
    manning = np.where(np.abs(x) < 0.5 * dx, channel_n, plane_n)
    return grid, outlet, manning


def _record_times(storm, interval):
    """Ends of the recording intervals: every ``interval`` s, and the total time."""
    if not (interval > 0.0 and np.isfinite(interval)):
        raise ValueError(f"interval: must be finite and > 0, got {interval!r}")
    count = int(np.floor(storm.total / interval * (1.0 + 1e-12)))
    times = interval * np.arange(1, count + 1)
    if count == 0 or times[-1] < storm.total * (1.0 - 1e-12):
        times = np.append(times, storm.total)
    return times


# -- OverlandFlow --------------------------------------------------------------------------
def _boundary_links(grid):
    """Active links with one open-boundary node, and the sign that makes outflow positive."""
    links = grid.active_links
    tail, head = grid.nodes_at_link[links, 0], grid.nodes_at_link[links, 1]
    open_head = grid.status_at_node[head] != NodeStatus.CORE
    open_tail = grid.status_at_node[tail] != NodeStatus.CORE
    # discharge is positive from tail to head: out of the grid where the head is open
    return links[open_head | open_tail], np.where(open_head, 1.0, -1.0)[open_head | open_tail]


def _speed_at_nodes(grid, q_at_link, h_at_node):
    """Water speed at nodes (m/s): the mean unit discharge of each node's links over its depth."""
    qx = grid.map_mean_of_horizontal_links_to_node(q_at_link)
    qy = grid.map_mean_of_vertical_links_to_node(q_at_link)
    return np.hypot(qx, qy) / np.maximum(h_at_node, 1e-30)


def run_overland_flow(grid, storm, *, mannings_n, interval=30.0, h_init=1e-5, alpha=ALPHA,
                      theta=THETA, steep_slopes=True, max_step=None):
    """Run Landlab's ``OverlandFlow`` on ``grid`` for ``storm``; record the outflow.

    Each internal step is one call of ``run_one_step`` with the component's
    own stable step (``calc_time_step``) cut to the next record or the storm's
    end, so that the outflow and the depths are read at every step.

    Parameters
    ----------
    grid : RasterModelGrid
        With ``topographic__elevation``, boundaries set; ``surface_water__depth``
        is added (zero, then ``OverlandFlow``'s ``h_init``).
    storm : Storm
    mannings_n : float or array_like
        Manning n, scalar or one value per node (mapped to links as the mean of
        each link's two nodes).
    interval : float, optional
        Recording interval (s).
    h_init, alpha, theta, steep_slopes : optional
        ``OverlandFlow``'s parameters: its default ``h_init``, but
        ``steep_slopes=True`` and the step-independent :data:`ALPHA` and
        :data:`THETA` (Landlab's defaults are 0.7 and 0.8; see the module's
        notes).
    max_step : float, optional
        Longest step (s). ``OverlandFlow``'s step follows the deepest water
        only, so on a grid still dry (``h_init`` deep) it is tens of seconds
        long while rain falls and the flow on steep slopes is fast; with
        ``steep_slopes`` its limiters keep that stable, without them it is not.

    Returns
    -------
    RunoffRecord
        ``extra`` holds ``steps`` (internal steps), ``min_dt``, ``median_dt``
        (s), ``max_depth`` and ``min_depth`` (m, the deepest and the shallowest
        water at any record: without ``steep_slopes`` a depth below zero says
        that ``alpha`` is too large for the terrain).

    Examples
    --------
    A V-catchment at 100 m cells (channel 100 m wide), a few minutes of rain:

    >>> grid, outlet, n = tilted_v_grid(100.0, channel_width=100.0)
    >>> record = run_overland_flow(grid, Storm(10.8, 600.0, 900.0), mannings_n=n,
    ...                            interval=60.0)
    >>> abs(record.imbalance) < 1e-9 * record.rain_volume
    True
    >>> 0.0 < record.outflow_fraction_at(900.0) < 1.0
    True
    """
    from landlab.components import OverlandFlow

    if "surface_water__depth" not in grid.at_node:
        grid.add_zeros("surface_water__depth", at="node")
    n_node = np.broadcast_to(np.asarray(mannings_n, dtype=float), (grid.number_of_nodes,))
    n_link = grid.map_mean_of_link_nodes_to_link(np.array(n_node))
    of = OverlandFlow(grid, h_init=h_init, alpha=alpha, mannings_n=n_link, theta=theta,
                      steep_slopes=steep_slopes, rainfall_intensity=0.0)
    h = grid.at_node["surface_water__depth"]
    q = grid.at_link["surface_water__discharge"]
    core = grid.core_nodes
    area = grid.dx * grid.dy
    links, sign = _boundary_links(grid)
    initial = float(h[core].sum()) * area
    rain_rate = storm.intensity * MM_PER_HR
    rain_volume = rain_rate * storm.duration * core.size * area

    records = _record_times(storm, interval)
    t, out, adjustment = 0.0, 0.0, 0.0
    times, volume_out, moving = [], [], []
    dts, max_depth, min_depth = [], 0.0, np.inf
    start, cpu = time.perf_counter(), time.process_time()
    for record in records:
        while t < record:
            raining = t < storm.duration
            stop = min(record, storm.duration) if raining else record
            dt = min(of.calc_time_step(), stop - t, max_step or np.inf)
            of.rainfall_intensity = rain_rate if raining else 0.0
            before = h[core].copy()
            of.run_one_step(dt)
            # continuity on the core cells as OverlandFlow updates them; the
            # difference is its reset of the depths below h_init
            expected = before + (of.rainfall_intensity
                                 - grid.calc_flux_div_at_node(q)[core]) * dt
            adjustment += float((h[core] - expected).sum()) * area
            out += float((sign * q[links]).sum()) * grid.dx * dt
            dts.append(dt)
            t = stop if dt == stop - t else t + dt  # land exactly on the record / storm end
        times.append(t)
        volume_out.append(out)
        fast = _speed_at_nodes(grid, q, h)[core] > STILL_SPEED
        moving.append(float((np.maximum(h[core] - h_init, 0.0) * fast).sum()) * area / rain_volume)
        max_depth = max(max_depth, float(h[core].max()))
        min_depth = min(min_depth, float(h[core].min()))
    wall = time.perf_counter() - start
    on_grid = float(h[core].sum()) * area - initial
    times, volume_out = np.array(times), np.array(volume_out)
    discharge = np.diff(np.concatenate(([0.0], volume_out))) / np.diff(
        np.concatenate(([0.0], times)))
    dts = np.array(dts)
    return RunoffRecord(
        model="OverlandFlow", storm=storm, times=times, discharge=discharge,
        volume_out=volume_out, moving_fraction=np.array(moving), rain_volume=rain_volume,
        on_grid=on_grid, imbalance=on_grid + out - rain_volume - adjustment,
        adjustment=adjustment, wall_time=wall, cpu_time=time.process_time() - cpu,
        extra={"steps": int(dts.size), "min_dt": float(dts.min()),
               "median_dt": float(np.median(dts)), "max_depth": max_depth,
               "min_depth": min_depth},
    )


# -- KinwaveImplicitOverlandFlow ----------------------------------------------------------
def run_kinwave(grid, storm, *, mannings_n, dt=5.0, interval=30.0):
    """Run Landlab's ``KinwaveImplicitOverlandFlow`` (Manning, implicit) on ``grid`` for ``storm``.

    A kinematic wave: the friction slope is the bed's, so there is no Froude
    cap, but water on a flat or in a pit has no bed slope to leave by and
    stays (the component routes over the bed by ``FlowAccumulator``'s MFD).
    Its steps are all ``dt`` (the component computes its coefficients from
    the first step's length), which must divide ``interval`` and the storm's
    duration. The outflow is the discharge it sends into the open nodes.

    Parameters
    ----------
    grid : RasterModelGrid
        With ``topographic__elevation``, boundaries set.
    storm : Storm
    mannings_n : float
    dt, interval : float, optional
        Step and recording interval (s).

    Returns
    -------
    RunoffRecord
        ``moving_fraction`` is NaN (the component gives no velocities);
        ``extra`` holds ``steps`` and ``max_depth`` (m). The imbalance is the
        tolerance of its Newton solve (about 1e-8 of the rain).

    Examples
    --------
    >>> grid, outlet, n = tilted_v_grid(100.0, channel_width=100.0)
    >>> record = run_kinwave(grid, Storm(10.8, 600.0, 900.0), mannings_n=0.015,
    ...                      dt=60.0, interval=300.0)
    >>> 0.0 < record.outflow_fraction_at(900.0) < 1.0
    True
    """
    from landlab.components import KinwaveImplicitOverlandFlow

    records = _record_times(storm, interval)
    for name, length in (("interval", records), ("duration", storm.duration)):
        if not np.allclose(np.round(np.asarray(length) / dt) * dt, length):
            raise ValueError(f"dt: must divide the {name}, got {dt!r}")
    flow = KinwaveImplicitOverlandFlow(grid, runoff_rate=storm.intensity,
                                       roughness=mannings_n, depth_exp=5.0 / 3.0)
    h = grid.at_node["surface_water__depth"]
    inflow = grid.at_node["surface_water_inflow__discharge"]
    status = grid.status_at_node
    opened = np.flatnonzero((status != NodeStatus.CORE) & (status != NodeStatus.CLOSED))
    core, area = grid.core_nodes, grid.dx * grid.dy
    rain_volume = storm.intensity * MM_PER_HR * storm.duration * core.size * area
    steps, out, volume_out = 0, 0.0, []
    start, cpu = time.perf_counter(), time.process_time()
    for record in records:
        while steps * dt < record * (1.0 - 1e-12):
            flow.runoff_rate = storm.intensity if steps * dt < storm.duration * (
                1.0 - 1e-12) else 0.0
            flow.run_one_step(dt)
            out += float(inflow[opened].sum()) * dt
            steps += 1
        volume_out.append(out)
    wall = time.perf_counter() - start
    on_grid = float(h[core].sum()) * area
    volume_out = np.array(volume_out)
    discharge = np.diff(np.concatenate(([0.0], volume_out))) / np.diff(
        np.concatenate(([0.0], records)))
    return RunoffRecord(
        model="KinwaveImplicitOverlandFlow", storm=storm, times=records, discharge=discharge,
        volume_out=volume_out, moving_fraction=np.full(records.size, np.nan),
        rain_volume=rain_volume, on_grid=on_grid, imbalance=on_grid + out - rain_volume,
        adjustment=0.0, wall_time=wall, cpu_time=time.process_time() - cpu,
        extra={"steps": steps, "max_depth": float(h[core].max())},
    )


# -- ours ----------------------------------------------------------------------------------
def run_particles(grid, storm, *, manning_n, interval=30.0, progress=None, max_wall=None,
                  **kwargs):
    """Run :class:`landlab_debris.DebrisFlowParticles`, water only, for ``storm``.

    No soil (``soil__depth`` 0), no release; the rain enters through
    ``rainfall_intensity``, set to zero at the storm's end (the storm's end
    falls on a call boundary). The outflow is the budget's water outflow.

    Parameters
    ----------
    grid : RasterModelGrid
        With ``topographic__elevation``, boundaries set; ``soil__depth`` is
        added (zero) if missing.
    storm : Storm
    manning_n : float or array_like
        Manning n, scalar or one value per node.
    interval : float, optional
        Recording interval (s): the length of each ``run_one_step`` call.
    progress : callable, optional
        Called as ``progress(t, wall_seconds, number_of_particles)`` after each call.
    max_wall : float, optional
        Stop (after the current call) once the run has taken this many seconds;
        the record then ends early and ``extra["complete"]`` is False.
    **kwargs
        Other parameters of the component (e.g. ``particle_height``).

    Returns
    -------
    RunoffRecord
        ``extra`` holds ``complete``, ``simulated`` (s), ``rain_added`` (m3,
        the budget's rain so far: the imbalance is against it), ``particles`` (the
        count at each record), ``pending`` (m3 of rain not yet in the flow, at
        each record), ``substeps`` and ``flow`` (the component).
    """
    from landlab_debris import DebrisFlowParticles

    if "soil__depth" not in grid.at_node:
        grid.add_zeros("soil__depth", at="node")
    kwargs.setdefault("diffusion_coefficient", 0.0)
    flow = DebrisFlowParticles(grid, manning_n=manning_n,
                               rainfall_intensity=storm.intensity, **kwargs)
    area = grid.dx * grid.dy
    rain_volume = storm.intensity * MM_PER_HR * storm.duration * grid.number_of_core_nodes * area
    records = _record_times(storm, interval)
    calls = np.union1d(records, [storm.duration])
    times, volume_out, moving, counts, pending = [], [], [], [], []
    t, complete = 0.0, True
    start, cpu = time.perf_counter(), time.process_time()
    for stop in calls:
        flow.rainfall_intensity = storm.intensity if t < storm.duration else 0.0
        flow.run_one_step(stop - t)
        t = float(stop)
        if not np.any(records == stop):
            continue  # the storm ended inside an interval: record at the interval's end
        water = flow.budget.water
        times.append(t)
        volume_out.append(water.outflow)
        p = flow.particles
        fast = np.hypot(p["vx"], p["vy"]) > STILL_SPEED
        sheet = flow.runoff_depth[flow.runoff_speed > STILL_SPEED].sum() * area
        moving.append((float(p["volume"][fast].sum()) + sheet) / rain_volume)
        counts.append(flow.number_of_particles)
        pending.append(water.pending)
        wall = time.perf_counter() - start
        if progress is not None:
            progress(t, wall, flow.number_of_particles)
        if max_wall is not None and wall > max_wall and t < storm.total:
            complete = False
            break
    wall = time.perf_counter() - start
    water = flow.budget.water
    on_grid = water.moving + water.bed + water.pending + water.runoff
    times, volume_out = np.array(times), np.array(volume_out)
    discharge = np.diff(np.concatenate(([0.0], volume_out))) / np.diff(
        np.concatenate(([0.0], times)))
    rain_so_far = water.added  # what fell by the time the run stopped
    return RunoffRecord(
        model="DebrisFlowParticles", storm=storm, times=times, discharge=discharge,
        volume_out=volume_out, moving_fraction=np.array(moving), rain_volume=rain_volume,
        on_grid=on_grid, imbalance=on_grid + water.outflow - rain_so_far, adjustment=0.0,
        wall_time=wall, cpu_time=time.process_time() - cpu,
        extra={"complete": complete, "simulated": t, "rain_added": rain_so_far,
               "particles": np.array(counts),
               "pending": np.array(pending), "substeps": flow.number_of_substeps,
               "flow": flow},
    )
