"""Cell lists: O(N) neighbour search for particles in the plane.

The particles are binned into square cells whose side is the interaction
radius, so that every neighbour of a particle lies in the 3 x 3 block of cells
around it. The bins are built with a counting sort (two passes over the
particles), so building them costs O(N) whatever the spread of the particles,
and only the bounding box of the particles is covered, not the grid.
"""

import numpy as np
from numba import njit


@njit(cache=True)
def build_cell_list(x, y, n, cell_size):
    """Bin the first ``n`` points into square cells.

    Parameters
    ----------
    x, y : ndarray of float
        Coordinates (m); only the first ``n`` entries are binned.
    n : int
        Number of points to bin.
    cell_size : float
        Side of a cell (m): the largest interaction radius.

    Returns
    -------
    origin_x, origin_y : float
        Lower-left corner of cell (0, 0).
    ncx, ncy : int
        Number of cells along x and y.
    cell_start : ndarray of int64, shape (ncx * ncy + 1,)
        Points of cell ``c`` are ``cell_items[cell_start[c]:cell_start[c + 1]]``.
    cell_items : ndarray of int64, shape (n,)
        Point indices ordered by cell (stable: ascending index within a cell).

    Examples
    --------
    >>> import numpy as np
    >>> x = np.array([0.1, 2.5, 0.2]); y = np.array([0.1, 0.1, 0.3])
    >>> ox, oy, ncx, ncy, start, items = build_cell_list(x, y, 3, 1.0)
    >>> int(ncx), int(ncy)
    (3, 1)
    >>> items[start[0]:start[1]].tolist()
    [0, 2]
    """
    cell_items = np.empty(n, dtype=np.int64)
    ox, oy, ncx, ncy, cell_start = fill_cell_list(x, y, n, cell_size,
                                                  np.empty(n, dtype=np.int64), cell_items)
    return ox, oy, ncx, ncy, cell_start, cell_items


@njit(cache=True)
def fill_cell_list(x, y, n, cell_size, cell_of, cell_items):
    """:func:`build_cell_list` into work arrays of at least ``n`` entries.

    ``cell_of`` is scratch; ``cell_items[:n]`` receives the point indices
    ordered by cell. Only the cell offsets are allocated. Returns
    ``origin_x, origin_y, ncx, ncy, cell_start``.
    """
    if n == 0:
        return 0.0, 0.0, 1, 1, np.zeros(2, dtype=np.int64)
    xmin = x[0]
    xmax = x[0]
    ymin = y[0]
    ymax = y[0]
    for i in range(1, n):
        xmin = min(xmin, x[i])
        xmax = max(xmax, x[i])
        ymin = min(ymin, y[i])
        ymax = max(ymax, y[i])
    ncx = int((xmax - xmin) / cell_size) + 1
    ncy = int((ymax - ymin) / cell_size) + 1
    cell_start = np.zeros(ncx * ncy + 1, dtype=np.int64)
    for i in range(n):
        cx = min(int((x[i] - xmin) / cell_size), ncx - 1)
        cy = min(int((y[i] - ymin) / cell_size), ncy - 1)
        c = cy * ncx + cx
        cell_of[i] = c
        cell_start[c + 1] += 1
    for c in range(ncx * ncy):
        cell_start[c + 1] += cell_start[c]
    # Fill each cell from its end, walking the points backwards (so the order
    # within a cell stays ascending): cell_start[c + 1] then ends at the
    # start of cell c, and one shift restores the offsets without a copy.
    for i in range(n - 1, -1, -1):
        c = cell_of[i]
        cell_start[c + 1] -= 1
        cell_items[cell_start[c + 1]] = i
    for c in range(ncx * ncy):
        cell_start[c] = cell_start[c + 1]
    cell_start[ncx * ncy] = n
    return xmin, ymin, ncx, ncy, cell_start


@njit(cache=True, inline="always")
def cell_coordinates(px, py, origin_x, origin_y, cell_size, ncx, ncy):
    """Cell column and row holding the point ``(px, py)``, clamped to the grid."""
    cx = int(np.floor((px - origin_x) / cell_size))
    cy = int(np.floor((py - origin_y) / cell_size))
    return min(max(cx, 0), ncx - 1), min(max(cy, 0), ncy - 1)
