"""Paths along which an ensemble's runout is measured, AIMEC-style.

:func:`along_and_across` gives each node's distance along a polyline and from
it (AIMEC's s and l); :func:`steepest_descent_path` draws the D8
steepest-descent line from a node, a path a user may give the members
(:class:`~landlab_debris.ensemble.base.Base`'s ``path``).
"""

import math

import numpy as np
from landlab import NodeStatus

__all__ = ["along_and_across", "steepest_descent_path"]


def along_and_across(nodes_x, nodes_y, path):
    """Distance along a polyline and from it of each node (AIMEC's s and l).

    Examples
    --------
    >>> import numpy as np
    >>> s, l = along_and_across(np.array([5.0, 12.0]), np.array([1.0, 3.0]),
    ...                          [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]])
    >>> s.tolist(), l.tolist()
    ([5.0, 13.0], [1.0, 2.0])
    """
    path = np.asarray(path, dtype=float)
    a, b = path[:-1], path[1:]
    keep = np.any(a != b, axis=1)  # no zero-length segments
    a, seg = a[keep], (b - a)[keep]
    length = np.hypot(seg[:, 0], seg[:, 1])
    start = np.concatenate([[0.0], np.cumsum(length)[:-1]])
    along = np.empty(nodes_x.size)
    across = np.empty(nodes_x.size)
    chunk = max(1, 2_000_000 // max(1, len(a)))  # nodes x segments held at once
    for first in range(0, nodes_x.size, chunk):
        x = nodes_x[first:first + chunk, None] - a[None, :, 0]
        y = nodes_y[first:first + chunk, None] - a[None, :, 1]
        t = np.clip((x * seg[:, 0] + y * seg[:, 1]) / length ** 2, 0.0, 1.0)
        distance = np.hypot(x - t * seg[:, 0], y - t * seg[:, 1])
        nearest = np.argmin(distance, axis=1)
        rows = np.arange(nearest.size)
        along[first:first + chunk] = start[nearest] + t[rows, nearest] * length[nearest]
        across[first:first + chunk] = distance[rows, nearest]
    return along, across


def steepest_descent_path(grid, start):
    """The D8 steepest-descent line from node ``start`` to a pit or an open edge.

    Parameters
    ----------
    grid : RasterModelGrid
        With ``topographic__elevation``.
    start : int
        The first node.

    Returns
    -------
    ndarray of shape (n, 2)
        The (x, y) of the nodes passed.

    Examples
    --------
    >>> from landlab_debris.workflows.synthetic import valley
    >>> grid = valley((20, 9), 5.0)
    >>> line = steepest_descent_path(grid, 17 * 9 + 4)
    >>> line[0].tolist(), line[-1].tolist()
    ([20.0, 85.0], [20.0, 0.0])
    """
    z = np.asarray(grid.at_node["topographic__elevation"], dtype=float)
    closed = np.asarray(grid.status_at_node) == NodeStatus.CLOSED
    nrows, ncols = grid.shape
    node = int(start)
    nodes = [node]
    seen = {node}
    while True:
        r, c = divmod(node, ncols)
        best, drop = None, 0.0
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                rr, cc = r + dr, c + dc
                if (dr, dc) == (0, 0) or not (0 <= rr < nrows and 0 <= cc < ncols):
                    continue
                other = rr * ncols + cc
                if closed[other] or other in seen:
                    continue
                slope = (z[node] - z[other]) / (grid.dx * math.hypot(dr, dc))
                if slope > drop:
                    best, drop = other, slope
        if best is None:
            break
        node = best
        nodes.append(node)
        seen.add(node)
        if grid.status_at_node[node] != 0:  # an open boundary: the flow leaves here
            break
    return np.column_stack([grid.x_of_node[nodes], grid.y_of_node[nodes]])
