"""Terrain seen by the particles: bed-surface gradient, walls and outlets.

The raster is described to the kernels by plain numbers and arrays: the
lower-left node ``(x0, y0)``, the spacing ``dx`` (square cells), the shape
``(nrows, ncols)`` and a per-node code:

- ``INTERIOR``: a core node, the flow moves freely over its cell;
- ``OUTLET``: an open boundary node; a particle entering its cell leaves;
- ``WALL``: a closed node; its cell is a wall (mirror ghosts and reflection).

A particle belongs to the cell of its nearest node. The wall treatment is the
mirror-ghost method of docs/model.md Section 3: every particle within the kernel
support of a wall face gets an image behind it, so that the depth next to a
wall is that of the interior and a lake stays at rest.
"""

import math

import numpy as np
from landlab import NodeStatus
from numba import njit, prange

from .bundles import AX, AY, VOLUME, VX, VY, X, Y

INTERIOR = 0
OUTLET = 1
WALL = 2


def node_codes(status_at_node):
    """The per-node code of a Landlab ``status_at_node``: walls, outlets, interior.

    Closed nodes are walls; fixed-value and fixed-gradient boundary nodes are
    outlets; core nodes are interior.
    """
    status = np.asarray(status_at_node)
    code = np.full(status.size, INTERIOR, dtype=np.int8)
    code[(status == NodeStatus.FIXED_VALUE) | (status == NodeStatus.FIXED_GRADIENT)] = OUTLET
    code[status == NodeStatus.CLOSED] = WALL
    return code


@njit(cache=True, inline="always")
def node_of(px, py, x0, y0, dx, nrows, ncols):
    """Index of the node whose cell holds ``(px, py)``; -1 outside the raster."""
    col = int(math.floor((px - x0) / dx + 0.5))
    row = int(math.floor((py - y0) / dx + 0.5))
    if col < 0 or col >= ncols or row < 0 or row >= nrows:
        return -1
    return row * ncols + col


@njit(cache=True, inline="always")
def _open_value(node, across_row, across_col, fallback, surface, node_code):
    """Surface at a corner of the interpolation cell, or a stand-in for a wall.

    A wall corner takes the value of its neighbour across the wall's row, then
    across its column: the gradient along a wall is kept and the gradient into
    it vanishes.
    """
    if node_code[node] != WALL:
        return surface[node]
    if node_code[across_row] != WALL:
        return surface[across_row]
    if node_code[across_col] != WALL:
        return surface[across_col]
    return fallback


@njit(cache=True, inline="always")
def _bilinear_cell(px, py, surface, node_code, x0, y0, dx, nrows, ncols):
    """The interpolation cell of a point: its four corner values and the offsets in it.

    Returns ``z00, z10, z01, z11, tx, ty, inside``; corners that are walls
    take the surface of an open corner beside them (:func:`_open_value`), and
    ``inside`` is False where the point's own cell is a wall or off the raster
    (the gradient is then 0 and the value that of the nearest node).
    """
    fx = (px - x0) / dx
    fy = (py - y0) / dx
    i0 = min(max(int(math.floor(fx)), 0), ncols - 2)
    j0 = min(max(int(math.floor(fy)), 0), nrows - 2)
    tx = min(max(fx - i0, 0.0), 1.0)
    ty = min(max(fy - j0, 0.0), 1.0)
    n00 = j0 * ncols + i0
    n10 = n00 + 1
    n01 = n00 + ncols
    n11 = n01 + 1
    own = node_of(px, py, x0, y0, dx, nrows, ncols)
    if own < 0 or node_code[own] == WALL:
        near = n00 if own < 0 else own
        z = surface[near]
        return z, z, z, z, tx, ty, False
    z_own = surface[own]
    z00 = _open_value(n00, n01, n10, z_own, surface, node_code)
    z10 = _open_value(n10, n11, n00, z_own, surface, node_code)
    z01 = _open_value(n01, n00, n11, z_own, surface, node_code)
    z11 = _open_value(n11, n10, n01, z_own, surface, node_code)
    return z00, z10, z01, z11, tx, ty, True


@njit(cache=True, inline="always")
def surface_gradient(px, py, surface, node_code, x0, y0, dx, nrows, ncols):
    """Gradient of the bilinear interpolant of the bed surface at a point.

    Corners that are walls take the surface of an open corner beside them, so
    that a wall's elevation (often a NODATA value) never drives the flow.

    Examples
    --------
    >>> import numpy as np
    >>> z = np.array([0.0, 1.0, 0.0, 1.0])          # 2 x 2 nodes, dz/dx = 1
    >>> code = np.zeros(4, dtype=np.int8)
    >>> surface_gradient(0.3, 0.6, z, code, 0.0, 0.0, 1.0, 2, 2)
    (1.0, 0.0)
    """
    z00, z10, z01, z11, tx, ty, inside = _bilinear_cell(px, py, surface, node_code, x0, y0,
                                                        dx, nrows, ncols)
    if not inside:
        return 0.0, 0.0
    gx = ((1.0 - ty) * (z10 - z00) + ty * (z11 - z01)) / dx
    gy = ((1.0 - tx) * (z01 - z00) + tx * (z11 - z10)) / dx
    return gx, gy


@njit(cache=True, inline="always")
def surface_value(px, py, surface, node_code, x0, y0, dx, nrows, ncols):
    """The bilinear interpolant of the bed surface at a point, of which
    :func:`surface_gradient` is the gradient (the same stand-ins for walls).

    Examples
    --------
    >>> import numpy as np
    >>> z = np.array([0.0, 1.0, 0.0, 1.0])          # 2 x 2 nodes, dz/dx = 1
    >>> code = np.zeros(4, dtype=np.int8)
    >>> round(surface_value(0.3, 0.6, z, code, 0.0, 0.0, 1.0, 2, 2), 12)
    0.3
    """
    z00, z10, z01, z11, tx, ty, inside = _bilinear_cell(px, py, surface, node_code, x0, y0,
                                                        dx, nrows, ncols)
    return ((1.0 - ty) * ((1.0 - tx) * z00 + tx * z10)
            + ty * ((1.0 - tx) * z01 + tx * z11))


@njit(cache=True, inline="always")
def downhill_slope(node, surface, node_code, dx, nrows, ncols):
    """Steepest descent gradient from a node to its eight neighbours (>= 0).

    Walls are skipped. A node lower than all its neighbours has slope 0: the
    bottom of a hollow cannot slide out of it.
    """
    row = node // ncols
    col = node % ncols
    z = surface[node]
    steepest = 0.0
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            if dr == 0 and dc == 0:
                continue
            r = row + dr
            c = col + dc
            if r < 0 or r >= nrows or c < 0 or c >= ncols:
                continue
            other = r * ncols + c
            if node_code[other] == WALL:
                continue
            distance = dx * math.sqrt(dr * dr + dc * dc)
            steepest = max(steepest, (z - surface[other]) / distance)
    return steepest


@njit(cache=True)
def descent_at_nodes(surface, node_code, dx, nrows, ncols, out):
    """:func:`downhill_slope` from every node of the raster, into ``out``.

    Examples
    --------
    >>> import numpy as np
    >>> out = np.empty(3)
    >>> descent_at_nodes(np.array([2.0, 1.0, 1.5]), np.zeros(3, dtype=np.int8), 0.5, 1, 3, out)
    >>> out.tolist()
    [2.0, 0.0, 1.0]
    """
    for node in range(surface.size):
        out[node] = downhill_slope(node, surface, node_code, dx, nrows, ncols)


@njit(cache=True)
def _wall_face(px, py, step_col, step_row, reach, node_code, raster):
    """Distance-defining face of the first wall cell along one axis direction.

    Walks from the point's cell in the direction (step_col, step_row) up to
    ``reach`` metres and returns the coordinate of the face of the first wall
    cell met, or NaN if none lies within reach.
    """
    x0, y0, dx, nrows, ncols = raster
    col = int(math.floor((px - x0) / dx + 0.5))
    row = int(math.floor((py - y0) / dx + 0.5))
    ncell = int(math.ceil(reach / dx)) + 1
    for k in range(1, ncell + 1):
        c = col + k * step_col
        r = row + k * step_row
        if c < 0 or c >= ncols or r < 0 or r >= nrows:
            return np.nan
        if node_code[r * ncols + c] == WALL:
            if step_col != 0:
                face = x0 + (c - 0.5 * step_col) * dx
                if abs(face - px) < reach:
                    return face
                return np.nan
            face = y0 + (r - 0.5 * step_row) * dx
            if abs(face - py) < reach:
                return face
            return np.nan
    return np.nan


@njit(cache=True)
def _wall_faces(px, py, reach, node_code, raster):
    """The wall faces within ``reach`` of a point: west, east, south, north.

    Each is the coordinate of the nearest wall face in that direction, or NaN.
    """
    west = _wall_face(px, py, -1, 0, reach, node_code, raster)
    east = _wall_face(px, py, 1, 0, reach, node_code, raster)
    south = _wall_face(px, py, 0, -1, reach, node_code, raster)
    north = _wall_face(px, py, 0, 1, reach, node_code, raster)
    return west, east, south, north


@njit(cache=True)
def _image_count(west, east, south, north):
    nfx = (0 if np.isnan(west) else 1) + (0 if np.isnan(east) else 1)
    nfy = (0 if np.isnan(south) else 1) + (0 if np.isnan(north) else 1)
    return nfx + nfy + nfx * nfy


def near_wall_mask(node_code, nrows, ncols, dx, reach):
    """Nodes whose cell lies within ``reach`` of a wall face along a row or column.

    Only particles in these cells can have mirror images, so the ghost search
    skips every other particle in O(1).
    """
    wall = (node_code == WALL).reshape(nrows, ncols)
    near = np.zeros_like(wall)
    k = int(np.ceil(reach / dx)) + 1
    for shift in range(1, k + 1):
        near[:, :-shift] |= wall[:, shift:]
        near[:, shift:] |= wall[:, :-shift]
        near[:-shift, :] |= wall[shift:, :]
        near[shift:, :] |= wall[:-shift, :]
    return near.ravel() & ~wall.ravel()


@njit(parallel=True, cache=True)
def count_ghosts(data, n, reach, node_code, near_wall, raster, counts):
    """Number of wall images of each of the first ``n`` particles of ``data``.

    One image behind the nearest wall face in each axis direction within
    ``reach``, and one behind each corner that an x face and a y face make.
    ``near_wall`` is :func:`near_wall_mask` of the ``node_code`` of the
    :class:`.bundles.Raster` ``raster``.
    """
    x = data[X]
    y = data[Y]
    x0, y0, dx, nrows, ncols = raster
    for i in prange(n):
        node = node_of(x[i], y[i], x0, y0, dx, nrows, ncols)
        if node < 0 or not near_wall[node]:
            counts[i] = 0
            continue
        west, east, south, north = _wall_faces(x[i], y[i], reach, node_code, raster)
        counts[i] = _image_count(west, east, south, north)


@njit(cache=True)
def image_offsets(counts, n, offsets):
    """Where the images of each of the first ``n`` particles start; returns their total.

    ``offsets[i] = n + counts[0] + ... + counts[i - 1]``: the images are
    stored after the particles, in the order of their particles. One serial
    pass (numpy's running sum and two array updates took 3 passes and 0.3 ms
    at 1e5 particles, measured).

    Examples
    --------
    >>> import numpy as np
    >>> offsets = np.empty(3, dtype=np.int64)
    >>> int(image_offsets(np.array([2, 0, 1]), 3, offsets)), offsets.tolist()
    (3, [3, 5, 5])
    """
    total = 0
    for i in range(n):
        offsets[i] = n + total
        total += counts[i]
    return total


@njit(parallel=True, cache=True)
def fill_ghosts(data, n, counts, offsets, reach, node_code, raster, source):
    """Append the wall images after the ``n`` particles of ``data``.

    ``offsets[i]`` is where the images of particle ``i`` start (``n`` plus the
    running sum of :func:`count_ghosts`); ``source`` receives, for each image,
    the particle it mirrors. An image moves as the mirror image of its
    particle (the velocity component normal to the face reversed), so that
    a particle running at a wall closes on its image at twice its normal
    speed; its acceleration ``ax, ay`` (the last pressure acceleration, which
    the depth carried over a step reads) is mirrored the same way. ``data``
    (rows of :mod:`.bundles`) must hold room for the images.
    """
    x = data[X]
    y = data[Y]
    vx = data[VX]
    vy = data[VY]
    ax = data[AX]
    ay = data[AY]
    volume = data[VOLUME]
    for i in prange(n):
        if counts[i] == 0:
            continue
        px = x[i]
        py = y[i]
        faces = _wall_faces(px, py, reach, node_code, raster)
        g = offsets[i]
        for a in range(2):
            if not np.isnan(faces[a]):
                x[g] = 2.0 * faces[a] - px
                y[g] = py
                vx[g] = -vx[i]
                vy[g] = vy[i]
                ax[g] = -ax[i]
                ay[g] = ay[i]
                g += 1
        for b in range(2, 4):
            if not np.isnan(faces[b]):
                x[g] = px
                y[g] = 2.0 * faces[b] - py
                vx[g] = vx[i]
                vy[g] = -vy[i]
                ax[g] = ax[i]
                ay[g] = -ay[i]
                g += 1
        for a in range(2):
            for b in range(2, 4):
                if not (np.isnan(faces[a]) or np.isnan(faces[b])):
                    x[g] = 2.0 * faces[a] - px
                    y[g] = 2.0 * faces[b] - py
                    vx[g] = -vx[i]
                    vy[g] = -vy[i]
                    ax[g] = -ax[i]
                    ay[g] = -ay[i]
                    g += 1
        for k in range(offsets[i], g):
            volume[k] = volume[i]
            source[k - n] = i


@njit(cache=True, inline="always")
def confine(px, py, vx, vy, old_x, old_y, node_code, raster):
    """Keep a moved particle out of wall cells; tell whether it left the raster.

    A particle whose new cell is a wall is reflected across the face it
    crossed (position mirrored, normal velocity reversed), one axis at a time;
    if it still lands in a wall (a corner), it is put back where it was and
    stopped. ``raster`` is the :class:`.bundles.Raster`.

    Returns
    -------
    px, py, vx, vy : float
        The position and velocity after reflection.
    outlet : bool
        True if the particle is now in an outlet cell or off the raster.
    """
    x0, y0, dx, nrows, ncols = raster
    node = node_of(px, py, x0, y0, dx, nrows, ncols)
    if node < 0:
        return px, py, vx, vy, True
    code = node_code[node]
    if code == OUTLET:
        return px, py, vx, vy, True
    if code == INTERIOR:
        return px, py, vx, vy, False
    old_col = int(math.floor((old_x - x0) / dx + 0.5))
    old_row = int(math.floor((old_y - y0) / dx + 0.5))
    new_col = int(math.floor((px - x0) / dx + 0.5))
    new_row = int(math.floor((py - y0) / dx + 0.5))
    if new_col != old_col:
        n_x = node_of(px, old_y, x0, y0, dx, nrows, ncols)
        if n_x >= 0 and node_code[n_x] == WALL:
            face = x0 + (0.5 * (old_col + new_col)) * dx
            px = 2.0 * face - px
            vx = -vx
    if new_row != old_row:
        n_y = node_of(px, py, x0, y0, dx, nrows, ncols)
        if n_y >= 0 and node_code[n_y] == WALL:
            face = y0 + (0.5 * (old_row + new_row)) * dx
            py = 2.0 * face - py
            vy = -vy
    node = node_of(px, py, x0, y0, dx, nrows, ncols)
    if node < 0:
        return px, py, vx, vy, True
    if node_code[node] == WALL:
        return old_x, old_y, 0.0, 0.0, False
    return px, py, vx, vy, node_code[node] == OUTLET
