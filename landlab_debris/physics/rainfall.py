r"""Rain onto the flow: the runoff of a wet cell joins the particles that wet it.

A node is *wet* where the flow has depth on the grid's own kernel, the 2-D
Wendland kernel of smoothing length one node spacing (support :math:`2\Delta x`,
:mod:`.kernel`):

.. math::

    h_k = \sum_j V_j \, W(|\mathbf{x}_k - \mathbf{x}_j|; \Delta x) .

The runoff waiting on a wet node, :math:`P_k` (m), joins the particles in
proportion to their share of that depth: particle ``j`` gains

.. math::

    \delta V_j = \sum_k P_k A \, \frac{V_j W_{jk}}{h_k},

so that the whole of each wet node's runoff joins (the shares add up to one)
and none goes to a node's neighbours' particles in excess. Rain falls with no
horizontal momentum: a particle's momentum is kept, so its velocity falls by
:math:`V_j / (V_j + \delta V_j)`, as the depth-averaged velocity of a sheet
of water does when rain adds to its depth at a fixed discharge (the source
term of the shallow-water equations that Landlab's ``OverlandFlow`` also
applies). Its soil is kept, so it is diluted.
"""

import math

import numpy as np
from numba import njit, prange

from .bundles import VOLUME, VX, VY, X, Y
from .terrain import WALL, node_of
from .kernel import wendland

#: The grid kernel's support, in node spacings: a particle wets the nodes
#: within two spacings of it.
REACH = 2.0


@njit(cache=True, inline="always")
def _reach(px, py, x0, y0, dx, nrows, ncols):
    """Rows and columns ``[lo, hi)`` of the nodes within :data:`REACH` cells of a point's
    node (none for a point off the raster)."""
    home = node_of(px, py, x0, y0, dx, nrows, ncols)
    if home < 0:
        return 0, 0, 0, 0
    span = int(math.ceil(REACH))
    row = home // ncols
    col = home - row * ncols
    return (max(row - span, 0), min(row + span + 1, nrows), max(col - span, 0),
            min(col + span + 1, ncols))


@njit(cache=True)
def wet_depth_at_nodes(data, n, raster, out):
    """Depth of the flow at the nodes on the grid's kernel (m), into ``out``.

    Of the first ``n`` particles of ``data`` (rows of :mod:`.bundles`), at
    the nodes of the :class:`.bundles.Raster` ``raster``. ``out`` (one value
    per node) is overwritten; nodes no particle reaches read 0. Serial: each
    particle adds to the nodes around it.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_debris.physics.bundles import N_QUANTITIES, Raster
    >>> out = np.zeros(9)
    >>> wet_depth_at_nodes(np.ones((N_QUANTITIES, 1)), 1, Raster(0.0, 0.0, 1.0, 3, 3), out)
    >>> bool(out[4] > out[1] > out[0] > 0.0)
    True
    """
    x = data[X]
    y = data[Y]
    volume = data[VOLUME]
    x0, y0, dx, nrows, ncols = raster
    out[:] = 0.0
    for j in range(n):
        row_lo, row_hi, col_lo, col_hi = _reach(x[j], y[j], x0, y0, dx, nrows, ncols)
        for row in range(row_lo, row_hi):
            for col in range(col_lo, col_hi):
                r = math.hypot(x0 + col * dx - x[j], y0 + row * dx - y[j])
                out[row * ncols + col] += volume[j] * wendland(r, dx)


@njit(parallel=True, cache=True)
def join_runoff(data, n, wet_depth, runoff, cell_area, raster, runoff_vx, runoff_vy):
    """The runoff ``runoff`` (m per node) of the wet nodes into the first ``n`` particles.

    ``wet_depth`` is :func:`wet_depth_at_nodes` of the same particles, on
    nodes of ``cell_area`` (m2) of the :class:`.bundles.Raster` ``raster``. Each
    particle gains its share of the runoff of the nodes it wets (module
    docstring), and the momentum that share brings: ``runoff_vx`` and
    ``runoff_vy`` (m/s per node) are the runoff's velocity, zero for rain,
    which keeps the particle's momentum as it is. Returns nothing: the caller
    zeroes the runoff of the wet nodes, which has all joined.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_debris.physics.bundles import N_QUANTITIES, VOLUME, VX, X, Y, Raster
    >>> data = np.zeros((N_QUANTITIES, 2))
    >>> data[X], data[Y], data[VX], data[VOLUME] = [1.0, 1.5], 1.0, [1.0, 0.0], [1.0, 3.0]
    >>> depth, runoff, raster = np.zeros(9), np.full(9, 0.01), Raster(0.0, 0.0, 1.0, 3, 3)
    >>> wet_depth_at_nodes(data, 2, raster, depth)
    >>> join_runoff(data, 2, depth, runoff, 1.0, raster, np.zeros(9), np.zeros(9))
    >>> round(float(data[VOLUME].sum()), 12)      # the nine wet nodes' 0.01 m each joined
    4.09
    >>> bool(data[VX, 0] * data[VOLUME, 0] == 1.0)    # momentum kept
    True
    """
    x = data[X]
    y = data[Y]
    vx = data[VX]
    vy = data[VY]
    volume = data[VOLUME]
    x0, y0, dx, nrows, ncols = raster
    for j in prange(n):
        row_lo, row_hi, col_lo, col_hi = _reach(x[j], y[j], x0, y0, dx, nrows, ncols)
        gained = 0.0
        momentum_x = 0.0
        momentum_y = 0.0
        for row in range(row_lo, row_hi):
            for col in range(col_lo, col_hi):
                k = row * ncols + col
                if runoff[k] > 0.0 and wet_depth[k] > 0.0:
                    r = math.hypot(x0 + col * dx - x[j], y0 + row * dx - y[j])
                    share = runoff[k] * cell_area * volume[j] * wendland(r, dx) / wet_depth[k]
                    gained += share
                    momentum_x += share * runoff_vx[k]
                    momentum_y += share * runoff_vy[k]
        if gained > 0.0:
            total = volume[j] + gained
            keep = volume[j] / total
            vx[j] = vx[j] * keep + momentum_x / total
            vy[j] = vy[j] * keep + momentum_y / total
            volume[j] += gained


@njit(cache=True)
def halves_fit(data, parents, offset_x, offset_y, node_code, raster):
    """Whether both halves of each split parent, ``offset`` (m) either side, lie in open cells.

    ``parents`` are columns of ``data`` (rows of :mod:`.bundles`), ``node_code``
    the code of each node of the :class:`.bundles.Raster` ``raster``.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_debris.physics.bundles import N_QUANTITIES, X, Raster
    >>> from landlab_debris.physics.terrain import WALL
    >>> code = np.array([0, 0, WALL], dtype=np.int8)    # the third node a wall
    >>> data = np.zeros((N_QUANTITIES, 2))
    >>> data[X] = [0.0, 1.2]
    >>> fits = halves_fit(data, np.array([0, 1]), np.full(2, 0.4), np.zeros(2), code,
    ...                   Raster(0.0, 0.0, 1.0, 1, 3))
    >>> fits.tolist()                   # the second one's right half (x = 1.6) is in the wall
    [True, False]
    """
    x = data[X]
    y = data[Y]
    x0, y0, dx, nrows, ncols = raster
    fits = np.ones(parents.size, dtype=np.bool_)
    for k in range(parents.size):
        i = parents[k]
        for sign in (-1.0, 1.0):
            node = node_of(x[i] + sign * offset_x[k], y[i] + sign * offset_y[k], x0, y0, dx,
                           nrows, ncols)
            if node < 0 or node_code[node] == WALL:
                fits[k] = False
    return fits
