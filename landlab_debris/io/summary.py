"""Figures of a run, per kind of event: volumes, runout of a slide, hydrograph of rain.

:func:`runout_length` measures how far the flow went from the top of its
source; :func:`front_distance` does so at every snapshot of a recorded run;
:func:`outlet_hydrograph` gives the discharge of water and soil through the
grid's open boundaries against time; :func:`by_zone` splits erosion and
deposition between slope zones; :func:`event_summary` gathers the figures
that ``landlab-debris run`` prints and writes as ``summary.json``, and
:func:`format_summary` prints them, never as NaN. The runout measures
(:func:`runout_length`, :func:`flow_path`, :func:`front_distance`,
:func:`short_runout_warning`) live in :mod:`.runout` and are also here.

The figures depend on the kind of event (``event_kind``): a *slide* (a
release, no rain) gets the runout length, drop height, travel angle and
growth factor; *rain* (rain, no release) gets the outlet hydrograph (peak
discharge and the time to it) and the volumes, since a runout "from the top
of the release" has no meaning without a release; a *slide and rain* event
gets both. Every event gets erosion and deposition by zone.

Volumes are of mixture (soil and water) in m3. The *delivered* volume is what
the flow laid down on the bed (``debris_flow__deposit_thickness`` times the
cell area), carried out of the grid through open boundaries, or still carries;
the *growth factor* is the delivered volume over the released one (1 without
entrainment or added water, larger when the flow grew by entraining its bed).
"""

import math

import numpy as np

from ..grid.fields import ZONE, ZONES
from .runout import (RUNOUT_DEPTH, SHORT_RUNOUT_CELLS, flow_path, front_distance,  # noqa: F401
                     runout_drop, runout_length, short_runout_warning)

__all__ = ["RUNOUT_DEPTH", "SHORT_RUNOUT_CELLS", "SLOPE_ZONES", "runout_length",
           "flow_path", "front_distance", "outlet_hydrograph", "by_zone", "event_summary",
           "short_runout_warning", "format_summary"]

#: Slope zones of a terrain without ``catchment__zone``: name to (lowest, highest)
#: slope (tan). The bounds, 15 and 10 degrees, are the field rule of Hungr, Morgan &
#: Kellerhals (1984, Can. Geotech. J. 21, 663-677): debris flows erode their channel
#: where it is steeper than about 15 degrees and begin to deposit below about 10
#: degrees (unconfined).
SLOPE_ZONES = {
    "steeper than 15 deg (erosion)": (math.tan(math.radians(15.0)), math.inf),
    "10 to 15 deg (transport)": (math.tan(math.radians(10.0)), math.tan(math.radians(15.0))),
    "gentler than 10 deg (deposition)": (0.0, math.tan(math.radians(10.0))),
}


def outlet_hydrograph(dataset):
    """Discharge of water and of soil through the outlets, between snapshots.

    The discharge is the mean over each interval of the one measured across
    the outlet section (``water_discharged`` and ``soil_discharged``: the
    SPH flux across the line a kernel support inside the open boundaries,
    :attr:`DebrisFlowParticles.outlet_discharged_volume`), which rises
    smoothly as particles cross it. A dataset without them (recorded without
    this measure) gives the volume that left (``water_outflow``, ``soil_outflow``)
    over each interval instead: that jumps by a particle at a time.

    Parameters
    ----------
    dataset : xarray.Dataset
        A recorded run (:func:`landlab_debris.io.run_and_record`) with
        ``water_discharged`` and ``soil_discharged``, or the budget terms
        ``water_outflow`` and ``soil_outflow`` (m3 since the start).

    Returns
    -------
    dict
        ``time`` (s, the end of each interval between snapshots),
        ``water_discharge`` and ``soil_discharge`` (m3/s, the mean over the
        interval: the volume discharged divided by its length).

    Examples
    --------
    >>> import xarray as xr
    >>> ds = xr.Dataset({"water_outflow": ("time", [0.0, 10.0, 40.0]),
    ...                  "soil_outflow": ("time", [0.0, 0.0, 5.0])},
    ...                 coords={"time": [0.0, 5.0, 10.0]})
    >>> q = outlet_hydrograph(ds)
    >>> q["time"].tolist(), q["water_discharge"].tolist(), q["soil_discharge"].tolist()
    ([5.0, 10.0], [2.0, 6.0], [0.0, 1.0])
    >>> ds["water_discharged"] = ("time", [0.0, 15.0, 35.0])
    >>> ds["soil_discharged"] = ("time", [0.0, 1.0, 4.0])
    >>> outlet_hydrograph(ds)["water_discharge"].tolist()
    [3.0, 4.0]
    """
    t = _seconds(dataset["time"].values)
    term = "discharged" if "water_discharged" in dataset else "outflow"
    water = np.asarray(dataset[f"water_{term}"].values, dtype=float)
    soil = np.asarray(dataset[f"soil_{term}"].values, dtype=float)
    span = np.diff(t)
    keep = span > 0.0
    return {"time": t[1:][keep], "water_discharge": np.diff(water)[keep] / span[keep],
            "soil_discharge": np.diff(soil)[keep] / span[keep]}


def _seconds(times):
    """Times of a dataset as seconds from the first (numbers, or CF dates decoded)."""
    times = np.asarray(times)
    if np.issubdtype(times.dtype, np.datetime64):
        return (times - times[0]) / np.timedelta64(1, "s")
    return times.astype(float)


def _slope(grid, z):
    closed = (grid.status_at_node == 4).reshape(grid.shape)
    z = np.where(closed, np.nan, np.asarray(z, dtype=float).reshape(grid.shape))
    fill = np.nanmean(z) if np.any(~closed) else 0.0
    dzdy, dzdx = np.gradient(np.where(closed, fill, z), grid.dy, grid.dx)
    return np.hypot(dzdx, dzdy).ravel()


def by_zone(grid):
    """Erosion and deposition (m3) in each zone of the terrain.

    The zones are those of the field ``catchment__zone`` where the grid has
    it (:data:`landlab_debris.workflows.synthetic.ZONES`), else the slope zones of
    :data:`SLOPE_ZONES`, from the terrain before the event
    (``topographic__elevation`` less ``debris_flow__net_bed_change``).

    Parameters
    ----------
    grid : RasterModelGrid
        After a run, with ``debris_flow__erosion_depth`` and
        ``debris_flow__deposit_thickness``.

    Returns
    -------
    dict
        Zone name to ``{"eroded": m3, "deposited": m3}``.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((4, 4), xy_spacing=10.0)
    >>> _ = grid.add_field("topographic__elevation", grid.y_of_node * 0.5, at="node")
    >>> for name in ("debris_flow__erosion_depth", "debris_flow__deposit_thickness",
    ...              "debris_flow__net_bed_change"):
    ...     _ = grid.add_zeros(name, at="node")
    >>> grid.at_node["debris_flow__erosion_depth"][5] = 1.0
    >>> zones = by_zone(grid)
    >>> zones["steeper than 15 deg (erosion)"]
    {'eroded': 100.0, 'deposited': 0.0}
    """
    f = grid.at_node
    area = grid.dx * grid.dy
    open_nodes = grid.status_at_node != 4
    if ZONE in f:
        masks = {name: f[ZONE] == code for code, name in ZONES.items()}
    else:
        start = f["topographic__elevation"] - f.get("debris_flow__net_bed_change", 0.0)
        slope = _slope(grid, start)
        masks = {name: (slope >= low) & (slope < high)
                 for name, (low, high) in SLOPE_ZONES.items()}
    return {name: {"eroded": float(np.sum(f["debris_flow__erosion_depth"][mask & open_nodes])
                                   * area),
                   "deposited": float(np.sum(f["debris_flow__deposit_thickness"][
                       mask & open_nodes]) * area)}
            for name, mask in masks.items()}


def _raining(flow):
    grid = flow.grid
    if np.any(np.asarray(flow.rainfall_intensity)[grid.core_nodes] > 0.0):
        return True
    return bool("rainfall__flux" in grid.at_node
                and np.any(grid.at_node["rainfall__flux"][grid.core_nodes] > 0.0))


def event_summary(flow, source, released, depth=RUNOUT_DEPTH, *, dataset=None, rain=None):
    """The figures of a finished run.

    Parameters
    ----------
    flow : DebrisFlowParticles
        After the run (one event, from the component's creation).
    source : ndarray of bool
        The released nodes.
    released : float
        Volume released (m3).
    depth : float, optional
        Depth (m) from which a node counts as reached, for the runout.
    dataset : xarray.Dataset, optional
        The recorded run (:func:`landlab_debris.io.run_and_record`): with
        it, a rain event gets its outlet hydrograph.
    rain : bool, optional
        Whether rain fell (the component's ``rainfall_intensity`` or
        ``rainfall__flux``, or a cumulative rainfall); by default, whether
        the component has a rainfall intensity or flux anywhere.

    Returns
    -------
    dict
        ``event_kind`` ("slide", "rain", "slide and rain" or "none"); the
        volumes (m3), the largest depth, speed and momentum flux, the budget
        errors and ``by_zone`` (:func:`by_zone`). A slide adds the growth
        factor, runout length (m), drop height (m) and travel angle (degrees)
        from the top of the source to the furthest node reached, the time
        to reach that node, and ``short_runout_warning`` (a sentence, or
        None: :func:`short_runout_warning`). Rain with ``dataset`` adds
        ``peak_water_discharge``, ``peak_soil_discharge`` (m3/s, through the
        open boundaries), ``time_to_peak`` (s, of the water) and
        ``outlet_hydrograph`` (:func:`outlet_hydrograph`, as lists).
        Figures that have no value are left out, never NaN.
    """
    grid = flow.grid
    f = grid.at_node
    area = grid.dx * grid.dy
    budget = flow.budget
    deposited = float(np.sum(f["debris_flow__deposit_thickness"]) * area)
    eroded = float(np.sum(f["debris_flow__erosion_depth"]) * area)
    outflow = budget.soil.outflow + budget.water.outflow
    moving = flow.moving_volume
    delivered = deposited + outflow + moving
    source = np.asarray(source, dtype=bool)
    slide = released > 0.0 and bool(np.any(source))
    rained = _raining(flow) if rain is None else bool(rain)
    length = runout_length(grid, source, depth) if slide else 0.0
    drop, arrival_far = runout_drop(grid, source, depth) if length > 0.0 else (0.0, None)
    open_nodes = grid.status_at_node != 4
    kind = ("slide and rain" if slide and rained else "slide" if slide
            else "rain" if rained else "none")
    summary = {
        "event_kind": kind,
        "released_volume": float(released),
        "entrained_volume": budget.soil.entrained + budget.water.entrained,
        "water_added": budget.water.added,
        "deposited_volume": deposited,
        "eroded_volume": eroded,
        "outflow_volume": outflow,
        "moving_volume": moving,
        "delivered_volume": delivered,
        "net_volume_change": float(np.sum(f["debris_flow__net_bed_change"][open_nodes]) * area),
        "max_flow_depth": float(f["debris_flow__max_flow_depth"].max()),
        "max_speed": float(f["debris_flow__max_speed"].max()),
        "max_momentum_flux": float(f["debris_flow__max_momentum_flux"].max()),
        "simulated_time": float(flow.time),
        "moving_particles": int(flow.number_of_particles),
        "soil_relative_error": budget.soil.relative_error,
        "water_relative_error": budget.water.relative_error,
        "runout_depth": float(depth),
        "by_zone": by_zone(grid),
    }
    if slide:
        summary.update(growth_factor=delivered / released, runout_length=length,
                       drop_height=drop)
        if length > 0.0:
            summary["travel_angle"] = math.degrees(math.atan2(drop, length))
        if arrival_far is not None:
            summary["arrival_time_at_runout"] = arrival_far
        summary["short_runout_warning"] = short_runout_warning(flow, source, depth)
    if rained and dataset is not None:
        q = outlet_hydrograph(dataset)
        summary["outlet_hydrograph"] = {key: values.tolist() for key, values in q.items()}
        if q["time"].size:
            peak = int(np.argmax(q["water_discharge"]))
            summary.update(peak_water_discharge=float(q["water_discharge"][peak]),
                           time_to_peak=float(q["time"][peak]),
                           peak_soil_discharge=float(q["soil_discharge"].max()))
    return summary


_LINES = (
    ("event_kind", "event", "{:>12s}"),
    ("released_volume", "released volume", "{:12,.0f} m3"),
    ("entrained_volume", "entrained volume", "{:12,.0f} m3  (soil and water taken from the bed)"),
    ("water_added", "water added", "{:12,.0f} m3"),
    ("deposited_volume", "deposited volume", "{:12,.0f} m3"),
    ("outflow_volume", "outflow volume", "{:12,.0f} m3  (left through open boundaries)"),
    ("moving_volume", "still moving", "{:12,.0f} m3"),
    ("delivered_volume", "delivered volume", "{:12,.0f} m3  (deposited + outflow + moving)"),
    ("growth_factor", "growth factor", "{:12.2f}     (delivered / released)"),
    ("runout_length", "runout length", "{:12,.0f} m   (top of the release to the furthest "
                                       "node reached)"),
    ("drop_height", "drop height", "{:12,.0f} m"),
    ("travel_angle", "travel angle", "{:12.1f} deg"),
    ("arrival_time_at_runout", "arrival at runout", "{:12.1f} s"),
    ("max_flow_depth", "max flow depth", "{:12.2f} m"),
    ("max_speed", "max speed", "{:12.2f} m/s"),
    ("max_momentum_flux", "max momentum flux", "{:12.2f} m3/s2"),
    ("peak_water_discharge", "peak water discharge", "{:12,.2f} m3/s  (through the open "
                                                    "boundaries)"),
    ("time_to_peak", "time to peak", "{:12.1f} s"),
    ("peak_soil_discharge", "peak soil discharge", "{:12,.2f} m3/s"),
    ("simulated_time", "simulated time", "{:12.1f} s"),
    ("at_rest", "came to rest", "{!s:>12}  (run until rest)"),
    ("simulation_wall_time", "wall time, run", "{:12.1f} s"),
    ("wall_time", "wall time, all", "{:12.1f} s   (reading, running and writing)"),
    ("soil_relative_error", "soil budget error", "{:12.1e}"),
    ("water_relative_error", "water budget error", "{:12.1e}"),
)


#: Why a figure may have no value, for the line that says so instead of NaN.
_NO_VALUE = {
    "growth_factor": "nothing was released",
    "travel_angle": "the flow reached no node",
    "arrival_time_at_runout": "the furthest node was never reached",
}


def format_summary(summary):
    """The summary as aligned text lines (one figure a line); no NaN is ever printed.

    A figure that is missing is left out; one that is NaN, infinite or None
    is printed as "n/a" with the reason. Erosion and deposition by zone and
    any warning follow the figures.

    Examples
    --------
    >>> print(format_summary({"released_volume": 10.0, "growth_factor": float("nan")}))
      released volume               10 m3
      growth factor                n/a     (nothing was released)
    """
    lines = []
    for key, label, fmt in _LINES:
        if key not in summary:
            continue
        value = summary[key]
        if value is None or (isinstance(value, float) and not math.isfinite(value)):
            lines.append(f"  {label:<20s}{'n/a':>12s}     ({_NO_VALUE.get(key, 'no value')})")
        else:
            lines.append(f"  {label:<20s}" + fmt.format(value))
    zones = {name: v for name, v in (summary.get("by_zone") or {}).items()
             if v["eroded"] > 0.0 or v["deposited"] > 0.0}
    if zones:
        lines.append(f"  {'by zone':<36s}{'eroded':>12s}  {'deposited':>12s}")
        for name, v in zones.items():
            lines.append(f"    {name:<34s}{v['eroded']:9,.0f} m3  {v['deposited']:9,.0f} m3")
    for key in ("short_runout_warning", "rest_warning"):
        if summary.get(key):
            lines.append(f"  warning: {summary[key]}")
    return "\n".join(lines)
