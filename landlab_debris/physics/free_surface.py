r"""The well-balanced pressure: the renormalised slope of the free surface.

With ``pressure_model="balanced"`` (docs/model.md Section 3) a second pass
over the neighbours of the pair pass (:mod:`.sph`) takes the slope of the
free surface :math:`\eta = h + z` instead of the gradient of the depth, so
that a lake at rest over any bed feels no force: the weights and the free
surface are packed over the first pass's rows (:func:`pack_surface`), each
target sums :func:`surface_sums` over the same neighbours and writes its
pressure (:func:`write_surface_pressure`).
"""

import math

from numba import njit, prange

from .bundles import VOLUME, X, Y
from .kernel import wendland_pair
from .pair_sums import PACK_C, PACK_D, PACK_H, PACK_X, PACK_Y, PAIR_SUM_FASTMATH
from .terrain import surface_value

#: Rows of the packed points that the surface pass reads, written over the
#: rows of concentration and last depth once the first pass is done
#: (:func:`pack_surface`): the weight ``V_j / h_j`` and the free surface
#: ``eta_j = h_j + z_j``.
PACK_W, PACK_E = PACK_C, PACK_D
#: Smallest eigenvalue of the moment matrix ``M_i`` that the renormalised
#: gradient inverts (:func:`renormalised`): ``M_i`` is about the identity
#: inside a flow, a half of it along a straight edge; where the neighbours
#: are too few or too one-sided for it (a lone particle, a thin front) the
#: correction fades out and the bed's own slope takes over. Measured on
#: Ritter's dam break (variable H): at 0.5 the 0.1 h0 contour ran 12 and 15 %
#: ahead at d0 = h0 and h0/2, at 0.8 within 8 %; at 0.3 a particle at the
#: rim of a lake in a bowl left it in the relaxation.
RENORMALISATION_FLOOR = 0.8


@njit(cache=True, fastmath=PAIR_SUM_FASTMATH, error_model="numpy")
def surface_sums(candidates, n, packed, xi, yi, hi, eta_i, bx, by):
    """The sums of the well-balanced surface gradient of one target (:func:`.sph._pair_pass`).

    Over the packed points ``candidates[:n]``, with ``f_j - f_i = eta_j -
    eta_i - b_i . (x_j - x_i)`` the free surface less the bed's tangent
    plane at the target (slope ``b_i = (bx, by)``): ``sum_j w_j (f_j - f_i)
    (-W'/r) (x_i - x_j)`` and the moment matrix ``M_i = sum_j w_j (-W'/r)
    (x_i - x_j) (x_i - x_j)^T`` (xx, xy, yy), ``w_j = V_j / h_j``.
    """
    px = packed[PACK_X]
    py = packed[PACK_Y]
    ph = packed[PACK_H]
    pw = packed[PACK_W]
    pe = packed[PACK_E]
    gx = 0.0
    gy = 0.0
    mxx = 0.0
    mxy = 0.0
    myy = 0.0
    sx = 0.0
    sy = 0.0
    for m in range(n):
        k = candidates[m]
        dx = xi - px[k]
        dy = yi - py[k]
        r = math.sqrt(dx * dx + dy * dy)
        w, slope_r = wendland_pair(r, 2.0 / (hi + ph[k]))
        f = pw[k] * slope_r
        df = f * (pe[k] - eta_i + bx * dx + by * dy)
        gx += df * dx
        gy += df * dy
        fx = f * dx
        mxx += fx * dx
        mxy += fx * dy
        myy += f * dy * dy
        sx += fx
        sy += f * dy
    return gx, gy, mxx, mxy, myy, sx, sy


@njit(cache=True, inline="always")
def renormalised(gx, gy, mxx, mxy, myy, floor):
    """``M^-1 (gx, gy)`` with the eigenvalues of the symmetric ``M`` raised to ``floor``.

    For a 2 x 2 symmetric matrix of eigenvalues ``l1 >= l2``, any function of
    it is ``p I + q M``; here ``f(l) = 1 / max(l, floor)``.

    Examples
    --------
    >>> renormalised(1.0, 2.0, 2.0, 0.0, 4.0, 0.25)
    (0.5, 0.5)
    >>> renormalised(1.0, 1.0, 1.0, 0.0, 0.0, 0.25)   # no moment along y: 1/floor
    (1.0, 4.0)
    """
    half_trace = 0.5 * (mxx + myy)
    half_gap = math.sqrt(0.25 * (mxx - myy) * (mxx - myy) + mxy * mxy)
    l1 = half_trace + half_gap
    l2 = half_trace - half_gap
    f1 = 1.0 / max(l1, floor)
    f2 = 1.0 / max(l2, floor)
    if half_gap > 1e-12 * max(abs(half_trace), floor):
        q = (f1 - f2) / (l1 - l2)
        p = f1 - q * l1
    else:
        q = 0.0
        p = f1
    return p * gx + q * (mxx * gx + mxy * gy), p * gy + q * (mxy * gx + myy * gy)


@njit(parallel=True, cache=True)
def pack_surface(cells, n_targets, data, depth, bed, eta, packed):
    """The weights and free surface of the surface pass, written into ``packed``.

    ``eta[i] = depth[i] + z(x_i)`` for each target (``depth`` that of the
    first pass, ``data`` the particles' rows, :mod:`.bundles`), with ``z``
    the bilinear bed of :func:`.terrain.surface_value` (that of the gravity
    term) on the :class:`.bundles.FreeSurfaceBed` ``bed``; for the points of
    the :class:`.bundles.CellList` ``cells`` (particles, then images), a wall
    image (``cell_items[k] >= n_targets``) takes the free surface and the
    depth of its particle (``ghost_source``), so that a flat surface stays
    flat up to the wall whatever the bed does behind it. The null point
    (column ``n_points``) weighs nothing.
    """
    _, _, ncx, ncy, _, cell_start, cell_items = cells
    n_points = cell_start[ncx * ncy]
    surface, node_code, ghost_source, raster = bed
    x0, y0, dx, nrows, ncols = raster
    x = data[X]
    y = data[Y]
    volume = data[VOLUME]
    for i in prange(n_targets):
        eta[i] = depth[i] + surface_value(x[i], y[i], surface, node_code, x0, y0, dx, nrows,
                                          ncols)
    for k in prange(n_points):
        j = cell_items[k]
        src = j if j < n_targets else ghost_source[j - n_targets]
        packed[PACK_W, k] = volume[j] / depth[src]
        packed[PACK_E, k] = eta[src]
    packed[PACK_W, n_points] = 0.0
    packed[PACK_E, n_points] = 0.0


@njit(cache=True)
def add_moments(total, sums):
    """``total`` plus the sums of :func:`surface_sums`."""
    return (total[0] + sums[0], total[1] + sums[1], total[2] + sums[2], total[3] + sums[3],
            total[4] + sums[4], total[5] + sums[5], total[6] + sums[6])


@njit(cache=True, inline="always")
def write_surface_pressure(i, moments, depth, ax_out, ay_out, grav_accel):
    """Write the well-balanced pressure of target ``i`` from its sums ``moments``.

    Into ``ax_out, ay_out``, from the ``depth`` of the first pass: ``-g
    (M_i^-1 G_i - h_i Gamma_i)`` (the docstring of
    :func:`.sph.depth_and_pressure`).
    """
    gx, gy, mxx, mxy, myy, sx, sy = moments
    # G_i = sum_j w_j (f_j - f_i) grad_i W_ij = -(gx, gy), and M_i^-1 G_i is
    # the slope of f = eta less the bed's tangent plane
    fx, fy = renormalised(-gx, -gy, mxx, mxy, myy, RENORMALISATION_FLOOR)
    # plus h_i Gamma_i, Gamma_i = sum_j w_j grad_i W_ij = -(sx, sy): the part
    # of the antisymmetric -g grad h that the difference form drops, and
    # without which nothing keeps particles from pairing (a seeded lake
    # went to 4 m/s in 10 s). The bed's own slope, -g b_i, is gravity's,
    # added by :func:`.integrate.advance`: this is the pressure, -g (e - b).
    ax_out[i] = -grav_accel * (fx - depth[i] * sx)
    ay_out[i] = -grav_accel * (fy - depth[i] * sy)
