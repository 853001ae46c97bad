"""Turning layers on the grid (released soil, surface water) into particles.

A layer of thickness ``T`` on a node's cell of area ``A`` becomes
``k = max(1, round(T A / V0))`` particles sharing its volume exactly, so that
no volume is lost to rounding and the particle volume stays close to the
nominal ``V0 = h0 d0**2``. They sit on a lattice of ``k`` sites per cell that
tiles the plane when neighbouring cells hold the same number: a square
sub-lattice where ``k`` is a square, otherwise the rank-1 lattice
``((j + 1/2)/k, (j g mod k + 1/2)/k)`` whose generator ``g`` keeps the sites
furthest apart. So a uniform layer is one regular packing, close to an
equilibrium of its pressure at any number of particles per cell (a random pick
of sites did not relax in time at 2 and 3 per cell, and the lake sloshed). A
random jitter of a fraction of the sub-spacing is added: never perfectly
aligned rows, which stick in a dam break (docs/model.md Section 3). Every
particle stays inside the cell it came from.

For the paper's pair force the particles sit on one hexagonal lattice of one
particle per ``d0**2`` (the only packing on which that force is stable), and a
cell's volume is shared among the lattice points that fall in it.
"""

import functools
import math

import numpy as np

from ..solver.particles import ParticleSet

#: Lattice sites seeded at once: bounds the seeding's temporary arrays.
CHUNK_SITES = 1 << 17
#: Capacity of a new batch, relative to its particles.
HEADROOM = 1.1


def layer_particles(nodes, thickness, soil, node_x, node_y, dx, *, particle_volume=None,
                    jitter=0.15, rng=None, hexagonal=False, particle_spacing=None):
    """A batch of particles for a layer, carrying exactly the layer's soil.

    Parameters
    ----------
    nodes, thickness, soil, node_x, node_y : ndarray
        The nodes holding the layer (sorted), its thickness (m), its soil
        volume (m3) and the node coordinates (m).
    dx : float
        Node spacing (m).
    particle_volume, jitter, rng
        For the square sub-lattice (:func:`square_layer`).
    hexagonal, particle_spacing
        For the paper's hexagonal lattice (:func:`hexagonal_layer`).

    Returns
    -------
    ParticleSet
        Each node's soil is shared among its particles in proportion to
        their volumes. The square lattice is seeded in chunks of nodes, so
        that the temporary arrays stay small whatever the layer.

    Examples
    --------
    >>> import numpy as np
    >>> batch = layer_particles(np.array([3, 4]), np.array([1.0, 0.5]),
    ...                         np.array([0.6, 0.3]), np.array([0.0, 1.0]),
    ...                         np.zeros(2), 1.0, particle_volume=0.25,
    ...                         rng=np.random.default_rng(0))
    >>> batch.n, round(batch.soil_volume, 12)
    (6, 0.9)
    """
    area = dx * dx
    if hexagonal:
        chunks = [np.arange(nodes.size)]
    else:
        count = np.maximum(1, np.rint(thickness * area / particle_volume)).astype(np.int64)
        bounds = np.searchsorted(np.cumsum(count), np.arange(CHUNK_SITES, count.sum(),
                                                            CHUNK_SITES))
        chunks = np.split(np.arange(nodes.size), np.unique(bounds))
    # room for the wall images and entrained layers the batch will meet, so
    # that the arrays need not grow (and be copied) in the first steps
    expected = count.sum() if not hexagonal else nodes.size * area / particle_spacing**2
    batch = ParticleSet(int(HEADROOM * expected) + 256)
    for part in chunks:
        if part.size == 0:
            continue
        if hexagonal:
            x, y, volume, owner = hexagonal_layer(nodes[part], thickness[part], node_x[part],
                                                  node_y[part], dx, particle_spacing)
        else:
            x, y, volume, owner = square_layer(nodes[part], thickness[part], node_x[part],
                                               node_y[part], dx, particle_volume, jitter, rng)
        index = part[np.searchsorted(nodes[part], owner)]
        share = volume / (thickness[index] * area)
        batch.append(x, y, volume, soil[index] * share)
    return batch


def square_layer(nodes, thickness, node_x, node_y, dx, particle_volume, jitter, rng):
    """Particles for a layer, on a jittered square sub-lattice of each cell.

    Parameters
    ----------
    nodes : ndarray of int
        Nodes that hold the layer.
    thickness : ndarray of float
        Layer thickness at those nodes (m), > 0.
    node_x, node_y : ndarray of float
        Coordinates of those nodes (m).
    dx : float
        Node spacing (m).
    particle_volume : float
        Nominal particle volume V0 (m3).
    jitter : float
        Largest displacement from a lattice site, as a fraction of the
        sub-spacing (< 0.5 keeps each particle in its cell).
    rng : numpy.random.Generator

    Returns
    -------
    x, y, volume : ndarray of float
    node : ndarray of int
        The node each particle came from.

    Examples
    --------
    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> x, y, v, node = square_layer(np.array([7]), np.array([1.0]), np.array([5.0]),
    ...                              np.array([5.0]), 2.0, 1.0, 0.15, rng)
    >>> len(x), float(v.sum())
    (4, 4.0)
    >>> bool(np.all(np.abs(x - 5.0) < 1.0) and np.all(np.abs(y - 5.0) < 1.0))
    True
    """
    volume = thickness * dx * dx
    count = np.maximum(1, np.rint(volume / particle_volume)).astype(np.int64)
    owner = np.repeat(np.arange(len(nodes)), count)
    site = np.arange(owner.size) - np.repeat(np.cumsum(count) - count, count)
    fx, fy = _cell_sites(count[owner], site)
    spacing = dx / np.sqrt(count[owner])
    shift = jitter * spacing * (2.0 * rng.random((2, owner.size)) - 1.0)
    # A rank-1 lattice of k sites keeps only dx/(2k) of its cell from the edge,
    # less than the jitter for k > 11: a shift that would leave the cell is
    # taken the other way (a particle seeded in a wall cell could never move).
    x = _jittered(node_x[owner] - 0.5 * dx, fx * dx, shift[0], dx)
    y = _jittered(node_y[owner] - 0.5 * dx, fy * dx, shift[1], dx)
    return x, y, (volume / count)[owner], nodes[owner]


def _jittered(cell_start, site, shift, dx):
    """``cell_start + site + shift``, or ``- shift`` where that leaves the cell."""
    inside = (site + shift >= 0.0) & (site + shift < dx)
    return cell_start + site + np.where(inside, shift, -shift)


def _cell_sites(k, j):
    """Position in the unit cell (0-1, 0-1) of site ``j`` of a cell with ``k`` sites.

    Examples
    --------
    >>> fx, fy = _cell_sites(np.array([2, 2, 4]), np.array([0, 1, 3]))
    >>> fx.tolist(), fy.tolist()
    ([0.25, 0.75, 0.75], [0.25, 0.75, 0.75])
    """
    side = np.rint(np.sqrt(k)).astype(np.int64)
    square = side * side == k
    fx = np.empty(k.size)
    fy = np.empty(k.size)
    fx[square] = (j[square] % side[square] + 0.5) / side[square]
    fy[square] = (j[square] // side[square] + 0.5) / side[square]
    other = ~square
    if np.any(other):
        g = np.array([_rank1_generator(int(m)) for m in k[other]])
        fx[other] = (j[other] + 0.5) / k[other]
        fy[other] = ((j[other] * g) % k[other] + 0.5) / k[other]
    return fx, fy


@functools.lru_cache(maxsize=None)
def _rank1_generator(k):
    """Generator g of the rank-1 lattice of k points per unit cell with the widest spacing.

    Examples
    --------
    >>> _rank1_generator(2), _rank1_generator(5)
    (1, 2)
    """
    if k <= 2:
        return 1
    j = np.arange(1, k)
    best, best_gap = 1, -1.0
    for g in range(1, k):
        dxs = j / k
        dys = (j * g % k) / k
        dxs = np.minimum(dxs, 1.0 - dxs)
        dys = np.minimum(dys, 1.0 - dys)
        gap = float(np.min(dxs * dxs + dys * dys))
        if gap > best_gap + 1e-12:
            best, best_gap = g, gap
    return best


def hexagonal_layer(nodes, thickness, node_x, node_y, dx, particle_spacing):
    """Particles for a layer on one hexagonal lattice of one particle per d0**2.

    Each cell's volume is shared equally by the lattice points inside it; a
    cell too small to hold a point gets one at its node.

    Examples
    --------
    >>> import numpy as np
    >>> x, y, v, node = hexagonal_layer(np.array([0, 1]), np.array([1.0, 1.0]),
    ...                                 np.array([0.0, 4.0]), np.array([0.0, 0.0]),
    ...                                 4.0, 1.0)
    >>> round(float(v.sum()), 12)
    32.0
    """
    a = particle_spacing * math.sqrt(2.0 / math.sqrt(3.0))
    row_step = a * math.sqrt(3.0) / 2.0
    half = 0.5 * dx
    x_lo, x_hi = node_x.min() - half, node_x.max() + half
    y_lo, y_hi = node_y.min() - half, node_y.max() + half
    rows = np.arange(int((y_hi - y_lo) / row_step) + 1)
    cols = np.arange(int((x_hi - x_lo) / a) + 2)
    px = x_lo + 0.25 * a + cols[None, :] * a + 0.5 * a * (rows[:, None] % 2)
    py = y_lo + 0.5 * row_step + rows[:, None] * row_step + 0.0 * cols[None, :]
    px = px.ravel()
    py = py.ravel()
    node_col = np.rint((node_x - x_lo) / dx - 0.5).astype(np.int64)
    node_row = np.rint((node_y - y_lo) / dx - 0.5).astype(np.int64)
    cell_map = np.full((node_row.max() + 1, node_col.max() + 1), -1, dtype=np.int64)
    cell_map[node_row, node_col] = np.arange(len(nodes))
    ci = np.floor((px - x_lo) / dx).astype(np.int64)
    cj = np.floor((py - y_lo) / dx).astype(np.int64)
    valid = (ci >= 0) & (ci < cell_map.shape[1]) & (cj >= 0) & (cj < cell_map.shape[0])
    owner = np.full(px.size, -1, dtype=np.int64)
    owner[valid] = cell_map[cj[valid], ci[valid]]
    inside = owner >= 0
    px, py, owner = px[inside], py[inside], owner[inside]
    count = np.bincount(owner, minlength=len(nodes))
    empty = np.flatnonzero(count == 0)
    px = np.concatenate([px, node_x[empty]])
    py = np.concatenate([py, node_y[empty]])
    owner = np.concatenate([owner, empty])
    count[empty] = 1
    volume = thickness * dx * dx
    return px, py, (volume / count)[owner], nodes[owner]
