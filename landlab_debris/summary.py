"""Figures of a run: volumes, growth factor and runout, from the grid and the component.

:func:`runout_length` measures how far the flow went from the top of its
source; :func:`front_distance` does so at every snapshot of a recorded run;
:func:`event_summary` gathers the figures that ``landlab-debris run`` prints
and writes as ``summary.json``.

Volumes are of mixture (soil and water) in m3. The *delivered* volume is what
the flow laid down on the bed (``debris_flow__deposit_thickness`` times the
cell area), carried out of the grid through open boundaries, or still carries;
the *growth factor* is the delivered volume over the released one (1 without
entrainment or added water, larger when the flow grew by entraining its bed).
"""

import math

import numpy as np

__all__ = ["RUNOUT_DEPTH", "runout_length", "front_distance", "event_summary", "format_summary"]

#: Depth (m) above which a node counts as reached by the flow, for the runout length.
RUNOUT_DEPTH = 0.1


def _top_of_source(grid, source):
    nodes = np.flatnonzero(source)
    return nodes[np.argmax(grid.at_node["topographic__elevation"][nodes])]


def runout_length(grid, source, depth=RUNOUT_DEPTH):
    """Horizontal distance from the top of the source to the furthest node reached.

    Parameters
    ----------
    grid : RasterModelGrid
        After a run, with ``debris_flow__max_flow_depth`` and ``topographic__elevation``.
    source : ndarray of bool
        The released nodes.
    depth : float, optional
        Largest flow depth (m) from which a node counts as reached.

    Returns
    -------
    float
        The distance (m) from the highest released node to the furthest
        node whose largest flow depth reached ``depth``; zero if none did.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((5, 3), xy_spacing=10.0)
    >>> _ = grid.add_field("topographic__elevation", grid.y_of_node.copy(), at="node")
    >>> h = grid.add_zeros("debris_flow__max_flow_depth", at="node")
    >>> h[[1, 4, 7]] = 1.0
    >>> source = np.zeros(15, dtype=bool)
    >>> source[[10, 13]] = True
    >>> float(runout_length(grid, source))
    40.0
    """
    source = np.asarray(source, dtype=bool)
    reached = np.flatnonzero(grid.at_node["debris_flow__max_flow_depth"] >= depth)
    if reached.size == 0 or not np.any(source):
        return 0.0
    top = _top_of_source(grid, source)
    distance = np.hypot(grid.x_of_node[reached] - grid.x_of_node[top],
                        grid.y_of_node[reached] - grid.y_of_node[top])
    return float(distance.max())


def front_distance(dataset, grid, source, depth=RUNOUT_DEPTH):
    """Distance of the flow front from the top of the source at each snapshot (m).

    Parameters
    ----------
    dataset : xarray.Dataset
        A recorded run (:func:`landlab_debris.io.run_and_record`) with
        ``debris_flow__max_flow_depth``.
    grid : RasterModelGrid
        The grid of the run.
    source : ndarray of bool
        The released nodes.
    depth : float, optional
        See :func:`runout_length`.

    Returns
    -------
    ndarray
        One distance per snapshot: the runout reached so far.
    """
    source = np.asarray(source, dtype=bool)
    peaks = np.nan_to_num(dataset["debris_flow__max_flow_depth"].values, nan=0.0)
    peaks = peaks.reshape(peaks.shape[0], -1)
    if not np.any(source):
        return np.zeros(peaks.shape[0])
    top = _top_of_source(grid, source)
    distance = np.hypot(grid.x_of_node - grid.x_of_node[top],
                        grid.y_of_node - grid.y_of_node[top])
    return np.array([distance[row >= depth].max() if np.any(row >= depth) else 0.0
                     for row in peaks])


def event_summary(flow, source, released, depth=RUNOUT_DEPTH):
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

    Returns
    -------
    dict
        Volumes (m3), the growth factor, runout length (m), drop height
        (m) and travel angle (degrees) from the top of the source to the
        furthest node reached, the largest depth, speed and momentum flux,
        the time to reach the furthest node, the budget errors.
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
    length = runout_length(grid, source, depth)
    drop = 0.0
    arrival_far = float("nan")
    if length > 0.0:
        top = _top_of_source(grid, source)
        reached = np.flatnonzero(f["debris_flow__max_flow_depth"] >= depth)
        d = np.hypot(grid.x_of_node[reached] - grid.x_of_node[top],
                     grid.y_of_node[reached] - grid.y_of_node[top])
        far = reached[np.argmax(d)]
        drop = float(f["topographic__elevation"][top] - f["topographic__elevation"][far])
        arrival_far = float(f["debris_flow__arrival_time"][far])
    open_nodes = grid.status_at_node != 4
    return {
        "released_volume": float(released),
        "entrained_volume": budget.soil.entrained + budget.water.entrained,
        "water_added": budget.water.added,
        "deposited_volume": deposited,
        "eroded_volume": eroded,
        "outflow_volume": outflow,
        "moving_volume": moving,
        "delivered_volume": delivered,
        "growth_factor": delivered / released if released > 0.0 else float("nan"),
        "net_volume_change": float(np.sum(f["debris_flow__net_bed_change"][open_nodes]) * area),
        "runout_length": length,
        "drop_height": drop,
        "travel_angle": math.degrees(math.atan2(drop, length)) if length > 0.0 else float("nan"),
        "arrival_time_at_runout": arrival_far,
        "max_flow_depth": float(f["debris_flow__max_flow_depth"].max()),
        "max_speed": float(f["debris_flow__max_speed"].max()),
        "max_momentum_flux": float(f["debris_flow__max_momentum_flux"].max()),
        "simulated_time": float(flow.time),
        "moving_particles": int(flow.number_of_particles),
        "soil_relative_error": budget.soil.relative_error,
        "water_relative_error": budget.water.relative_error,
        "runout_depth": float(depth),
    }


_LINES = (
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
    ("simulated_time", "simulated time", "{:12.1f} s"),
    ("soil_relative_error", "soil budget error", "{:12.1e}"),
    ("water_relative_error", "water budget error", "{:12.1e}"),
)


def format_summary(summary):
    """The summary as aligned text lines (one figure a line)."""
    lines = []
    for key, label, fmt in _LINES:
        if key in summary:
            lines.append(f"  {label:<20s}" + fmt.format(summary[key]))
    return "\n".join(lines)
