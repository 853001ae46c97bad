r"""Smoothing lengths: each particle's H from its spacing, and each cell's reach.

The variable smoothing length of docs/model.md Sections 1 and 3 (the model
is summed up in :mod:`.sph`): ``H_i`` follows the local particle spacing,
between the fixed smoothing length and ``MAX_SMOOTHING`` d0, and a particle
with a yield stress spreads no flatter than it can stand
(:func:`variable_smoothing_lengths`). The pair pass searches the cells
within a target's H plus the largest H within reach of its cell
(:func:`cell_reach`).
"""

import math

import numpy as np
from numba import njit, prange

from .bundles import DEPTH, SOIL, VOLUME, X, Y
from .friction import critical_slope_of
from .lanes import cube_root
from .terrain import node_of

#: Largest variable smoothing length, in units of d0: caps the depth floor of
#: an isolated particle at 0.56 / 16 = 0.035 particle heights, and the
#: neighbour search of the sparsest particles at (2 * 4 / 2)**2 = 16 times the
#: cell list's area.
MAX_SMOOTHING = 4.0


@njit(parallel=True, cache=True, error_model="numpy")
def variable_smoothing_lengths(data, n, factor, h_max, icr_max_at_node, const, raster, out):
    """``out[i] = clip(factor * sqrt(V_i / h_i), h_min, min(h_max, H_pile))``, first ``n``.

    ``data`` holds the particles (rows :mod:`.bundles`): ``data[DEPTH]`` is
    the kernel depth of the previous pass; a particle without one (0, just
    added) gets the largest value. ``h_min`` is the fixed smoothing length
    ``const.smoothing_length`` (:class:`.bundles.Constants`). A particle with
    a yield stress does not spread flatter than it can stand: its kernel's
    steepest slope, ``0.5874 V / H**3``, stays at least its critical slope
    ``i_cr(c)`` (``icr_max_at_node`` at the particle's node of ``raster``,
    and ``const``'s c_max, relation and density ratio), so ``H <= H_pile =
    (0.5874 V / i_cr)**(1/3)`` (a lone lump of debris keeps its depth, and
    its friction is that of a lump, not of a film); water has no such bound.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_debris.physics.bundles import (DEPTH, N_QUANTITIES, SOIL, VOLUME,
    ...                                             Raster, constants_of)
    >>> data = np.zeros((N_QUANTITIES, 3))
    >>> data[VOLUME], data[DEPTH] = 1.0, [4.0, 0.25, 0.0]
    >>> const = constants_of(smoothing_length=1.0, c_max=0.6, relation=0, density_ratio=1.65)
    >>> raster, out = Raster(0.0, 0.0, 1.0, 2, 2), np.empty(3)
    >>> variable_smoothing_lengths(data, 3, 1.0, 4.0, np.full(4, 0.5), const, raster, out)
    >>> out.tolist()
    [1.0, 2.0, 4.0]
    >>> data[SOIL] = 0.6
    >>> variable_smoothing_lengths(data, 3, 1.0, 4.0, np.full(4, 0.5), const, raster, out)
    >>> [round(float(v), 3) for v in out]
    [1.0, 1.055, 1.055]
    """
    volume = data[VOLUME]
    soil = data[SOIL]
    x = data[X]
    y = data[Y]
    last_depth = data[DEPTH]
    h_min = const.smoothing_length
    c_max = const.c_max
    relation = const.relation
    delta = const.density_ratio
    x0, y0, dx, nrows, ncols = raster
    # One pass without a branch on the data, so that it runs in vector
    # lanes (4x faster than the branches and the ``pow`` it had, measured):
    # every particle's bound is computed and selected in or out.
    for i in prange(n):
        h = last_depth[i]
        v = volume[i]
        wanted = min(max(factor * math.sqrt(v / h), h_min), h_max) if h > 0.0 else h_max
        node = node_of(x[i], y[i], x0, y0, dx, nrows, ncols)
        icr = critical_slope_of(soil[i] / v, icr_max_at_node[max(node, 0)], c_max, relation,
                                delta)
        binds = (soil[i] > 0.0) & (node >= 0) & (icr > 0.0) & (
            icr * wanted * wanted * wanted > PILE_SLOPE * v)
        pile = max(cube_root(PILE_SLOPE * v / icr), h_min)
        out[i] = pile if binds else wanted


#: Steepest slope of the kernel depth of one particle, ``max(-dW/dr) H**3``
#: (at r = H/2): 35/(4 pi) * 0.5 * 0.75**3.
PILE_SLOPE = 35.0 / (4.0 * math.pi) * 0.5 * 0.75**3


@njit(parallel=True, cache=True)
def cell_reach(smoothing, cell_list, cell_max, out):
    """Largest smoothing length in each cell of ``cell_list``, and within reach of each cell.

    ``cell_max[c]`` is the largest H of the points in cell ``c`` (0 if
    empty); ``out[c]`` the largest H of the points in the cells within
    ``ceil(2 H_max / cell_size)`` cells of ``c`` (H_max the largest H of
    all): every point that can interact with a point of cell ``c``
    (``r < H_i + H_j <= 2 H_max``) lies in that window, so a target of
    smoothing length ``H_i`` in cell ``c`` finds all its neighbours within
    ``H_i + out[c]``. Both hold ``ncx * ncy`` entries. Returns H_max.
    """
    _, _, ncx, ncy, cell_size, cell_start, cell_items = cell_list
    h_max = 0.0
    for c in prange(ncx * ncy):
        m = 0.0
        for k in range(cell_start[c], cell_start[c + 1]):
            m = max(m, smoothing[cell_items[k]])
        cell_max[c] = m
        h_max = max(h_max, m)
    work = np.empty(ncx * ncy)
    window = int(math.ceil(2.0 * h_max / cell_size))
    # A separable running maximum: along the rows, then along the columns,
    # each a maximum of whole rows shifted by up to ``window`` cells, which
    # runs in vector lanes (3-7 times faster than a maximum over each
    # cell's window, measured)
    for cy in prange(ncy):
        cells = cell_max[cy * ncx:(cy + 1) * ncx]
        along = work[cy * ncx:(cy + 1) * ncx]
        along[:] = cells
        for shift in range(1, min(window, ncx - 1) + 1):
            for cx in range(ncx - shift):
                along[cx] = max(along[cx], cells[cx + shift])
            for cx in range(shift, ncx):
                along[cx] = max(along[cx], cells[cx - shift])
    for cy in prange(ncy):
        reach = out[cy * ncx:(cy + 1) * ncx]
        reach[:] = 0.0
        for jy in range(max(cy - window, 0), min(cy + window + 1, ncy)):
            along = work[jy * ncx:(jy + 1) * ncx]
            for cx in range(ncx):
                reach[cx] = max(reach[cx], along[cx])
    return h_max
