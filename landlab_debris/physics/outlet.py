r"""The discharge through the outlet section: the SPH flux of the particles across a line.

A particle leaves the grid when it enters an outlet cell (:mod:`.terrain`), so
the volume that left jumps by a whole particle at a time: counted between
snapshots, it is the noise of the particle count, not a discharge. The
outlet section is instead a measuring line a kernel support ``2H`` inside the
outlets, the level line ``phi = 2H`` of the distance ``phi`` from a point to
the nearest outlet cell (a straight line along an open edge, rounded at its
ends), and its discharge is the SPH flux across it

.. math::

    Q = \sum_i V_i \, (\mathbf{u}_i \cdot \mathbf{n}_i) \, w(2H - \phi_i),

with ``n_i`` the unit vector from particle i towards its nearest outlet cell
and ``w`` the 1-D Wendland C2 kernel of the flow's (fixed) smoothing length,
normalised to integrate to 1 across the line (:func:`section_weight`). A
particle crossing the band ``0 < phi < 4H`` at any speed so adds exactly its
volume to the time integral of ``Q``, spread over its crossing; the kernel
vanishes at the outlet face, so it has been counted whole when it leaves.
Water that enters the flow inside the band (rain) is counted, when it
enters, for the share of the kernel it will not cross on its way out
(:func:`uncrossed_share`, :func:`node_uncrossed_shares`): the rain that falls
between the line and the outlets is discharged too, as it is on its way out.

The lines are set up once per set of node codes (:func:`section_candidates`:
each interior node within reach of an outlet lists the outlet nodes near it),
and the sum touches only the particles over those nodes.
"""

import math

import numpy as np
from numba import njit, prange

from .bundles import SOIL, VOLUME, VX, VY, X, Y
from .terrain import INTERIOR, OUTLET, node_of

#: Normalisation of the 1-D Wendland C2 kernel of support 2H:
#: ``w(d) = 5 / (8 H) (1 - q/2)**3 (1 + 3 q / 2)``, ``q = |d| / H``.
SECTION_NORM = 5.0 / 8.0


@njit(cache=True, inline="always")
def section_weight(d, smoothing_length):
    """The 1-D Wendland C2 kernel ``w(d; H)`` across the line (1/m), support ``|d| < 2H``.

    It integrates to 1 over ``d``, so that a particle crossing the line adds
    its whole volume to the time integral of the discharge.

    Examples
    --------
    >>> import numpy as np
    >>> d = np.linspace(-2.0, 2.0, 40001)
    >>> w = np.array([section_weight(v, 1.0) for v in d])
    >>> round(float(np.sum(w) * (d[1] - d[0])), 6), section_weight(2.0, 1.0)
    (1.0, 0.0)
    """
    q = abs(d) / smoothing_length
    if q >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * q
    return SECTION_NORM / smoothing_length * a * a * a * (1.0 + 1.5 * q)


def section_candidates(node_code, nrows, ncols, dx, band):
    """For each node, the outlet nodes whose cells lie within ``band`` (m) of its cell.

    Only interior nodes get candidates: particles are only over them.

    Returns
    -------
    start, items : ndarray of int64
        The candidates of node k are ``items[start[k]:start[k + 1]]``.

    Examples
    --------
    >>> import numpy as np
    >>> code = np.zeros(12, dtype=np.int8)
    >>> code[[3, 7, 11]] = OUTLET  # the east column of a 3 x 4 raster is open
    >>> start, items = section_candidates(code, 3, 4, 1.0, 1.5)
    >>> items[start[6]:start[7]].tolist(), items[start[4]:start[5]].tolist()
    ([3, 7, 11], [])
    """
    code = np.asarray(node_code).reshape(nrows, ncols)
    reach = int(math.floor(band / dx)) + 1  # cells apart, nearest faces (reach - 1) dx apart
    outlet_rows, outlet_cols = np.nonzero(code == OUTLET)
    pairs_node, pairs_outlet = [], []
    for di in range(-reach, reach + 1):
        for dj in range(-reach, reach + 1):
            gap = max(abs(di), abs(dj)) - 1
            if gap * dx >= band:
                continue
            r, c = outlet_rows + di, outlet_cols + dj
            ok = (r >= 0) & (r < nrows) & (c >= 0) & (c < ncols)
            r, c = r[ok], c[ok]
            inside = code[r, c] == INTERIOR
            pairs_node.append((r * ncols + c)[inside])
            pairs_outlet.append((outlet_rows[ok] * ncols + outlet_cols[ok])[inside])
    nodes = np.concatenate(pairs_node) if pairs_node else np.zeros(0, dtype=np.int64)
    outlets = np.concatenate(pairs_outlet) if pairs_outlet else np.zeros(0, dtype=np.int64)
    order = np.lexsort((outlets, nodes))
    counts = np.bincount(nodes, minlength=nrows * ncols)
    start = np.zeros(nrows * ncols + 1, dtype=np.int64)
    np.cumsum(counts, out=start[1:])
    return start, outlets[order].astype(np.int64)


@njit(cache=True, inline="always")
def uncrossed_share(phi, smoothing_length):
    """The share of the section's kernel that water entering at ``phi`` (m) from the
    nearest outlet cell has still to cross, ``C(2H - phi)``: 1 at the outlet face,
    1/2 on the line, 0 beyond ``4H``; ``C`` is the kernel's cumulative integral.

    Examples
    --------
    >>> import numpy as np
    >>> [round(uncrossed_share(phi, 1.0), 12) for phi in (0.0, 2.0, 4.0, 9.0)]
    [1.0, 0.5, 0.0, 0.0]
    >>> d = np.linspace(-2.0, 1.0, 30001)   # the kernel from -2H to 2H - phi, phi = 1
    >>> w = np.array([section_weight(v, 1.0) for v in d])
    >>> bool(abs(np.sum(w) * (d[1] - d[0]) - uncrossed_share(1.0, 1.0)) < 1e-4)
    True
    """
    a = 2.0 * smoothing_length - phi  # where on the kernel's axis the water enters
    q = min(abs(a) / smoothing_length, 2.0)
    u = 0.5 * q
    # the integral of w from 0 to |a|: 5/4 (u - 2 u^3 + 2 u^4 - 3/5 u^5), 1/2 at u = 1
    half = 1.25 * u * (1.0 - u * u * (2.0 - 2.0 * u + 0.6 * u * u))
    return 0.5 + half if a >= 0.0 else 0.5 - half


@njit(cache=True)
def node_uncrossed_shares(start, items, smoothing_length, raster, out):
    """:func:`uncrossed_share` at every node's centre (0 where no outlet is within reach).

    Rain falls on a node's cell and enters the flow there (:mod:`.rainfall`),
    so a node's share is what of the rain falling there the section has yet to
    count (:meth:`landlab_debris.solver.section.OutletSection.credit_rain`).
    """
    x0, y0, dx, nrows, ncols = raster
    for k in range(nrows * ncols):
        out[k] = 0.0
        if start[k + 1] > start[k]:
            dist, _, _ = _to_nearest_outlet(x0 + (k % ncols) * dx, y0 + (k // ncols) * dx,
                                            start, items, raster)
            out[k] = uncrossed_share(dist, smoothing_length)


# Not inline="always": inlined, its own loop over the candidates breaks numba's
# reduction of the discharge in section_discharge ("unexpected cycle in lookup()").
@njit(cache=True)
def _to_nearest_outlet(px, py, start, items, raster):
    """Distance (m) and unit direction from a point to the nearest candidate outlet cell."""
    x0, y0, dx, nrows, ncols = raster
    node = node_of(px, py, x0, y0, dx, nrows, ncols)
    best, nx, ny = math.inf, 0.0, 0.0
    if node < 0:
        return best, nx, ny
    half = 0.5 * dx
    for m in range(start[node], start[node + 1]):
        o = items[m]
        ox = x0 + (o % ncols) * dx
        oy = y0 + (o // ncols) * dx
        # the nearest point of the outlet's cell (a square of side dx)
        qx = min(max(px, ox - half), ox + half)
        qy = min(max(py, oy - half), oy + half)
        gx, gy = qx - px, qy - py
        dist = math.sqrt(gx * gx + gy * gy)
        if dist < best:
            best = dist
            if dist > 0.0:
                nx, ny = gx / dist, gy / dist
            else:
                nx, ny = 0.0, 0.0
    return best, nx, ny


@njit(parallel=True, cache=True)
def section_discharge(data, n, start, items, smoothing_length, raster):
    """Soil and water discharge (m3/s) across the outlet section, now.

    ``start`` and ``items`` are the candidates of :func:`section_candidates`
    (for a band of ``4 * smoothing_length``), ``raster`` the
    :class:`.bundles.Raster`. The section is the line a kernel support
    ``2H`` inside the outlets.

    Examples
    --------
    One water particle of 2 m3 at 2H from an open east edge, running east at
    0.5 m/s: the discharge is ``V u w(0) = 2 * 0.5 * 5 / (8 H)``.

    >>> import numpy as np
    >>> from landlab_debris.physics.bundles import N_QUANTITIES, Raster
    >>> code = np.zeros(5 * 10, dtype=np.int8)
    >>> code[9::10] = OUTLET
    >>> start, items = section_candidates(code, 5, 10, 1.0, 4.0)
    >>> data = np.zeros((N_QUANTITIES, 1))
    >>> data[[X, Y, VX, VOLUME], 0] = 8.5 - 2.0, 2.0, 0.5, 2.0
    >>> soil, water = section_discharge(data, 1, start, items, 1.0, Raster(0.0, 0.0, 1.0, 5, 10))
    >>> float(soil), round(float(water), 12), 2.0 * 0.5 * 5.0 / 8.0
    (0.0, 0.625, 0.625)
    """
    x = data[X]
    y = data[Y]
    vx = data[VX]
    vy = data[VY]
    volume = data[VOLUME]
    soil = data[SOIL]
    line = 2.0 * smoothing_length
    q_soil = 0.0
    q_water = 0.0
    for i in prange(n):
        dist, nx, ny = _to_nearest_outlet(x[i], y[i], start, items, raster)
        if dist < 2.0 * line:  # in the band (over no candidate, dist is inf)
            flux = (vx[i] * nx + vy[i] * ny) * section_weight(line - dist, smoothing_length)
            q_soil += soil[i] * flux
            q_water += (volume[i] - soil[i]) * flux
    return q_soil, q_water


__all__ = ["section_weight", "section_candidates", "section_discharge", "SECTION_NORM"]
