r"""The smoothing kernel: 2-D Wendland C2, normalised over the plane.

.. math::

    W(q) = \frac{7}{4 \pi H^2} \left(1 - \frac{q}{2}\right)^4 (2q + 1),
    \qquad q = r / H \le 2
"""

import math

from numba import njit, prange

from .neighbours import cell_coordinates

#: ``W(r; H) H**2`` at q = 0 over the polynomial: 7 / (4 pi).
WENDLAND_NORM = 7.0 / (4.0 * math.pi)
#: ``-dW/dr H**3 / (q (1 - q/2)**3)``: 35 / (4 pi).
WENDLAND_SLOPE_NORM = 35.0 / (4.0 * math.pi)


@njit(cache=True, inline="always")
def wendland(r, smoothing_length):
    """2-D Wendland C2 kernel ``W(r; H)`` with support ``2H`` (1/m2).

    Examples
    --------
    >>> round(wendland(0.0, 1.0) * math.pi * 4 / 7, 12)
    1.0
    >>> wendland(2.0, 1.0)
    0.0
    """
    q = r / smoothing_length
    if q >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * q
    return 7.0 / (4.0 * math.pi * smoothing_length**2) * a**4 * (2.0 * q + 1.0)


@njit(cache=True)
def wendland_slope(r, smoothing_length):
    """Minus the radial derivative of the kernel, ``-dW/dr`` (1/m3), >= 0."""
    q = r / smoothing_length
    if q >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * q
    return 35.0 / (4.0 * math.pi * smoothing_length**3) * q * a**3


@njit(cache=True, inline="always")
def wendland_pair(r, inverse_length):
    """``W(r; H)`` and ``-dW/dr / r`` (1/m2, 1/m4) for ``inverse_length = 1/H``.

    Both vanish beyond the support ``r >= 2H`` without a branch, and the
    second needs no division by ``r`` (``-W'/r = 35/(4 pi H**4) (1 - q/2)**3``),
    so a pair's pressure term ``V_j (-W'/r) (x_i - x_j)`` is defined at
    ``r = 0`` too (it is zero there). The pair loops call it for every
    candidate in a cell, inside the support or not: a test that half of the
    candidates fail would cost more in mispredicted branches than the
    arithmetic it saves.

    Examples
    --------
    >>> w, s = wendland_pair(0.5, 1.0)
    >>> bool(abs(w - wendland(0.5, 1.0)) < 1e-15), bool(abs(s - wendland_slope(0.5, 1.0) / 0.5) < 1e-15)
    (True, True)
    >>> wendland_pair(2.5, 1.0)
    (0.0, 0.0)
    """
    q = r * inverse_length
    a = max(1.0 - 0.5 * q, 0.0)
    a3 = a * a * a
    inv2 = inverse_length * inverse_length
    return WENDLAND_NORM * inv2 * a3 * a * (2.0 * q + 1.0), WENDLAND_SLOPE_NORM * inv2 * inv2 * a3


@njit(parallel=True, cache=True)
def kernel_sums_at_points(px, py, x, y, weights, rows, n_sources, cells, smoothing, out):
    """Kernel sums ``out[q, k] = sum_j weights[rows[q], j] W(|p_k - x_j|; H_j)`` at points.

    One pass over the neighbours for the chosen rows of ``weights``: used to
    map particle volume (depth), momentum and soil volume to grid nodes at
    once. Each source spreads its weight over its own kernel (``smoothing[j]``,
    a scatter sum), so the integral of the sum over the plane is exactly the
    sum of the weights. The sources are the first ``n_sources`` points of the
    :class:`.bundles.CellList` ``cells``, whose cell size must be at least the
    largest support 2H.
    """
    origin_x, origin_y, ncx, ncy, cell_size, cell_start, cell_items = cells
    n_weights = rows.shape[0]
    for k in prange(px.shape[0]):
        cx, cy = cell_coordinates(px[k], py[k], origin_x, origin_y, cell_size, ncx, ncy)
        for q in range(n_weights):
            out[q, k] = 0.0
        for jy in range(max(cy - 1, 0), min(cy + 2, ncy)):
            for jx in range(max(cx - 1, 0), min(cx + 2, ncx)):
                c = jy * ncx + jx
                for m in range(cell_start[c], cell_start[c + 1]):
                    j = cell_items[m]
                    if j >= n_sources:
                        continue
                    dx = px[k] - x[j]
                    dy = py[k] - y[j]
                    r2 = dx * dx + dy * dy
                    h = smoothing[j]
                    if r2 < 4.0 * h * h:
                        w = wendland(math.sqrt(r2), h)
                        for q in range(n_weights):
                            out[q, k] += weights[rows[q], j] * w
