"""How far a flow went: its runout from the top of the source, its path, its front.

:func:`runout_length` measures the straight distance from the top of the
release to the furthest node reached (largest depth ``>= depth``);
:func:`flow_path` the length of the flow's own path over its footprint;
:func:`front_distance` the runout reached so far at every snapshot of a
recorded run; :func:`runout_drop` the drop height to the furthest node and
the arrival time there; :func:`short_runout_warning` says when a slide
stopped within a few cells of its release. :mod:`.summary` gathers these with
the volumes into the figures of an event (and re-exports them).
"""

import math

import numpy as np

__all__ = ["RUNOUT_DEPTH", "SHORT_RUNOUT_CELLS", "top_of_source", "runout_length", "flow_path",
           "front_distance", "runout_drop", "short_runout_warning"]

#: Depth (m) above which a node counts as reached by the flow, for the runout length.
RUNOUT_DEPTH = 0.1

#: A slide whose flow ends within this many cells of its release gets a warning.
SHORT_RUNOUT_CELLS = 3


def top_of_source(grid, source):
    """The highest node of the source (by ``topographic__elevation``)."""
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
    top = top_of_source(grid, source)
    distance = np.hypot(grid.x_of_node[reached] - grid.x_of_node[top],
                        grid.y_of_node[reached] - grid.y_of_node[top])
    return float(distance.max())


def flow_path(grid, source, depth=RUNOUT_DEPTH, max_depth=None):
    """The flow's own path: from the top of its source to the node farthest along its footprint.

    The footprint is the ground the flow passed over (largest depth > 0, and
    the source). The distance of a node along it is the length of the
    shortest line from the top of the source to that node that stays on the
    footprint (moves between neighbours, diagonals included, each its
    horizontal length). The path ends at the node reached (largest depth
    ``>= depth``) whose distance is largest, so that it follows the flow's
    bends and stops where the flow stopped: it is never shorter than
    :func:`runout_length` (a straight line is the shortest) and never goes
    where the flow did not. Parts of the footprint that touch the rest at no
    node are left out.

    Parameters
    ----------
    grid : RasterModelGrid
        After a run, with ``debris_flow__max_flow_depth`` (unless
        ``max_depth`` is given).
    source : ndarray of bool
        The released nodes.
    depth : float, optional
        Largest flow depth (m) from which a node counts as reached.
    max_depth : ndarray, optional
        The largest flow depth per node, instead of the grid's field.

    Returns
    -------
    length : float
        The length of the path (m); 0 when nothing was released or reached.
    nodes : ndarray of int
        The nodes of the path, from the top of the source to its end.

    Examples
    --------
    A flow that turns a corner: 40 m down, then 30 m across. Its straight
    runout is 50 m; along its path 64 m (the corner cut by a diagonal).

    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((5, 4), xy_spacing=10.0)
    >>> _ = grid.add_field("topographic__elevation", grid.y_of_node.copy(), at="node")
    >>> h = grid.add_zeros("debris_flow__max_flow_depth", at="node")
    >>> h[[16, 12, 8, 4, 0, 1, 2, 3]] = 1.0
    >>> source = np.zeros(20, dtype=bool)
    >>> source[16] = True
    >>> length, nodes = flow_path(grid, source)
    >>> float(runout_length(grid, source)), round(length, 2), nodes.tolist()
    (50.0, 64.14, [16, 12, 8, 4, 1, 2, 3])
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    source = np.asarray(source, dtype=bool)
    h = np.asarray(grid.at_node["debris_flow__max_flow_depth"] if max_depth is None
                   else max_depth, dtype=float)
    if not np.any(source):
        return 0.0, np.empty(0, dtype=np.int64)
    top = int(top_of_source(grid, source))
    passed = ((np.nan_to_num(h) > 0.0) | source) & (np.asarray(grid.status_at_node) != 4)
    reached = np.nan_to_num(h) >= depth
    nrows, ncols = grid.shape
    index = np.arange(nrows * ncols).reshape(nrows, ncols)
    heads, tails, lengths = [], [], []
    for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):  # each neighbour pair once
        a = index[max(0, -dr):nrows - max(0, dr), max(0, -dc):ncols - max(0, dc)]
        b = index[max(0, dr):nrows - max(0, -dr) or None, max(0, dc):ncols - max(0, -dc)
                  or None]
        a, b = a.ravel(), b.ravel()
        keep = passed[a] & passed[b]
        heads.append(a[keep])
        tails.append(b[keep])
        lengths.append(np.full(int(keep.sum()), math.hypot(dr * grid.dy, dc * grid.dx)))
    heads, tails = np.concatenate(heads), np.concatenate(tails)
    graph = coo_matrix((np.concatenate(lengths), (heads, tails)),
                       shape=(h.size, h.size)).tocsr()
    distance, previous = dijkstra(graph, directed=False, indices=top,
                                  return_predecessors=True)
    ends = np.flatnonzero(reached & np.isfinite(distance))
    if ends.size == 0:
        return 0.0, np.array([top], dtype=np.int64)
    end = int(ends[np.argmax(distance[ends])])
    nodes = [end]
    while nodes[-1] != top:
        nodes.append(int(previous[nodes[-1]]))
    return float(distance[end]), np.array(nodes[::-1], dtype=np.int64)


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
    top = top_of_source(grid, source)
    distance = np.hypot(grid.x_of_node - grid.x_of_node[top],
                        grid.y_of_node - grid.y_of_node[top])
    return np.array([distance[row >= depth].max() if np.any(row >= depth) else 0.0
                     for row in peaks])


def runout_drop(grid, source, depth=RUNOUT_DEPTH):
    """Drop height to the furthest node reached, and the time the flow arrived there.

    Parameters
    ----------
    grid : RasterModelGrid
        After a run, with ``debris_flow__max_flow_depth``,
        ``debris_flow__arrival_time`` and ``topographic__elevation``.
    source : ndarray of bool
        The released nodes (some).
    depth : float, optional
        See :func:`runout_length`; some node must have reached it.

    Returns
    -------
    drop : float
        Elevation of the top of the source less that of the furthest node
        reached (m).
    arrival : float or None
        ``debris_flow__arrival_time`` at that node (s); None where it is not finite.
    """
    f = grid.at_node
    top = top_of_source(grid, source)
    reached = np.flatnonzero(f["debris_flow__max_flow_depth"] >= depth)
    d = np.hypot(grid.x_of_node[reached] - grid.x_of_node[top],
                 grid.y_of_node[reached] - grid.y_of_node[top])
    far = reached[np.argmax(d)]
    drop = float(f["topographic__elevation"][top] - f["topographic__elevation"][far])
    arrival = float(f["debris_flow__arrival_time"][far])
    return drop, (arrival if math.isfinite(arrival) else None)


def short_runout_warning(flow, source, depth=RUNOUT_DEPTH, cells=SHORT_RUNOUT_CELLS):
    """A sentence when a slide stopped within ``cells`` cells of its release, else None.

    The reach is the largest distance from a reached node (largest depth
    ``>= depth``) to the nearest released node. A flow still moving gets no
    warning: it has not stopped.

    Parameters
    ----------
    flow : DebrisFlowParticles
        After the run.
    source : ndarray of bool
        The released nodes.
    depth : float, optional
        Depth (m) from which a node counts as reached.
    cells : float, optional
        The reach (in cells) below which the warning is given.

    Returns
    -------
    str or None
    """
    grid = flow.grid
    source = np.flatnonzero(np.asarray(source, dtype=bool))
    if source.size == 0 or flow.number_of_particles > 0:
        return None
    reached = np.flatnonzero(grid.at_node["debris_flow__max_flow_depth"] >= depth)
    x, y = grid.x_of_node, grid.y_of_node
    reach = 0.0
    for first in range(0, reached.size, 4096):  # reached x source distances, in chunks
        part = reached[first:first + 4096]
        d = np.hypot(x[part, None] - x[None, source], y[part, None] - y[None, source])
        reach = max(reach, float(d.min(axis=1).max()))
    if reach > cells * grid.dx:
        return None
    slope = getattr(flow, "critical_slope", None)
    said = ("" if slope is None else
            f" at critical_slope {float(np.max(np.broadcast_to(slope, x.shape)[source])):g}")
    return (f"the flow stopped {reach:.0f} m ({reach / grid.dx:.1f} cells) beyond its "
            f"release{said}: a deposit slope this steep may not suit the material "
            f"(see the typical values in docs/parameters.md)")
