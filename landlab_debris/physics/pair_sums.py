"""The pair loop's copy of the points, and the pair sums of one target.

The points are copied in cell order once a pass (:func:`pack_points`), so
that the pair loop of :mod:`.sph` reads its candidates from ten contiguous
rows; a target lists the copies within its reach and sums over the list in
vector lanes (:func:`pair_sums`): the kernel depth, the pressure (SPH or
the paper's force, :mod:`.paper_force`), the depth's rates, the closing
speed and the soil-water exchange of :mod:`.mixing`.
"""

import math

import numpy as np
from numba import njit, prange

from .bundles import AX, AY, DEPTH, SOIL, VOLUME, VX, VY, X, Y
from .kernel import wendland_pair
from .lanes import maximum
from .mixing import pair_coefficient
from .paper_force import paper_pair_force

#: Floating-point licence of the sums over a target's candidates
#: (:func:`pair_sums`): that of the pair loop (:data:`.sph.PAIR_FASTMATH`), which
#: may also reassociate, so that LLVM can sum them in vector lanes (the pair
#: pass 1.4x faster, measured): each sum is then taken in an order set by
#: the list of candidates alone, the same on any number of threads, and it
#: differs from the serial order by round-off.
PAIR_SUM_FASTMATH = {"contract", "arcp", "reassoc"}
#: The list is padded to a multiple of this many with a null point
#: (:func:`pack_points`): a vector loop of that many lanes then has no
#: scalar remainder (LLVM takes 4 lanes of 2 interleaved iterations here).
PAIR_LANES = 8


#: Rows of the packed copy of the points that the pair loop reads
#: (:func:`pack_points`): position, velocity, volume, smoothing length, for
#: the mixing soil concentration and last depth, and the last pressure
#: acceleration (for the depth's second derivative).
PACK_X, PACK_Y, PACK_VX, PACK_VY, PACK_V, PACK_H, PACK_C, PACK_D, PACK_AX, PACK_AY = range(10)
PACK_ROWS = 10
#: Coordinate of the null point: far enough from any target that every pair
#: term is exactly 0, near enough that its squared distance is finite.
NULL_DISTANCE = 1e150


@njit(parallel=True, cache=True)
def pack_points(cells, n_targets, data, smoothing, out):
    """Copy what the pair loop reads of the points into ``out``, in cell order.

    ``out[PACK_*, k]`` holds the values of point ``cell_items[k]`` of the
    :class:`.bundles.CellList` ``cells``, for its ``n_points`` entries: the
    particles' rows of ``data`` (:mod:`.bundles`; the pressure acceleration
    ``data[AX], data[AY]`` is that of the last pass) and ``smoothing``, their
    H. The pair loop reads its
    candidates from these ten contiguous rows, one gather per point and
    sub-step instead of one per pair through ``cell_items``. The
    concentration ``soil / volume`` is taken here once per point. A wall
    image (``cell_items[k] >= n_targets``) is closed to soil and water: its
    concentration is 0 and its depth minus infinity, so that the pair's depth
    sum is not positive and :func:`.mixing.pair_coefficient` gives 0 (one row
    fewer for the pair loop to gather than a mixing volume of 0 would take,
    5 % of the pass, measured). Column ``n_points`` (``out`` has at least
    ``n_points + 1``) is the null point that pads a list of candidates: no
    volume, no depth, at ``NULL_DISTANCE``, so that each of its terms is
    exactly 0 (not a NaN).

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_debris.physics.bundles import N_QUANTITIES, CellList
    >>> out = np.empty((PACK_ROWS, 3))
    >>> v = np.array([1.0, 2.0])
    >>> data = np.tile(v, (N_QUANTITIES, 1))
    >>> cells = CellList(0.0, 0.0, 1, 1, 1.0, np.array([0, 2]), np.array([1, 0]))
    >>> pack_points(cells, 1, data, v, out)
    >>> out[PACK_X].tolist(), out[PACK_C].tolist(), out[PACK_D].tolist()
    ([2.0, 1.0, 1e+150], [0.0, 1.0, 0.0], [-inf, 1.0, 0.0])
    """
    _, _, ncx, ncy, _, cell_start, cell_items = cells
    n_points = cell_start[ncx * ncy]
    x = data[X]
    y = data[Y]
    vx = data[VX]
    vy = data[VY]
    volume = data[VOLUME]
    soil = data[SOIL]
    last_depth = data[DEPTH]
    ax = data[AX]
    ay = data[AY]
    for k in prange(n_points):
        j = cell_items[k]
        out[PACK_X, k] = x[j]
        out[PACK_Y, k] = y[j]
        out[PACK_VX, k] = vx[j]
        out[PACK_VY, k] = vy[j]
        out[PACK_V, k] = volume[j]
        out[PACK_H, k] = smoothing[j]
        out[PACK_AX, k] = ax[j]
        out[PACK_AY, k] = ay[j]
        if j < n_targets:
            out[PACK_C, k] = soil[j] / volume[j]
            out[PACK_D, k] = last_depth[j]
        else:
            out[PACK_C, k] = 0.0
            out[PACK_D, k] = -np.inf
    for q in range(PACK_ROWS):
        out[q, n_points] = 0.0
    out[PACK_X, n_points] = NULL_DISTANCE
    out[PACK_Y, n_points] = NULL_DISTANCE
    out[PACK_H, n_points] = 1.0


@njit(cache=True, fastmath=PAIR_SUM_FASTMATH, error_model="numpy")
def pair_sums(candidates, n, packed, target, params):
    """The pair sums of one target over the packed points ``candidates[:n]``.

    ``target`` is ``(x, y, H, vx, vy, ax, ay, c, last depth, V)`` of the
    target (its last pressure acceleration, its soil concentration), and
    ``params`` ``(D, g, sph, K, d0, V0)``: the diffusion (m2/s; 0 leaves the
    mixing sums 0), gravity (m/s2), whether the pressure is SPH's (else the
    paper's force, of stiffness K (1/s2 m), particle spacing d0 (m) and
    volume V0 (m3)).

    ``n`` is a multiple of ``PAIR_LANES`` (the list padded with the null
    point). One loop without a branch on the data over all of them, so that
    LLVM vectorises it: the numpy error model drops the check of a division
    by zero (no H is 0), and the pair's mixing terms are selected out rather
    than branched over, and the largest closing speed is taken with
    :func:`.lanes.maximum`.

    Returns the sums of depth, pressure acceleration (x, y), soil gain,
    exchange rate, depth rate and the depth's second derivative, and the
    largest squared closing speed.
    """
    xi, yi, hi, vxi, vyi, axi, ayi, ci, depth_i, vi = target
    diffusion, grav_accel, sph, paper_stiffness, particle_spacing, particle_volume = params
    px = packed[PACK_X]
    py = packed[PACK_Y]
    pvx = packed[PACK_VX]
    pvy = packed[PACK_VY]
    pv = packed[PACK_V]
    ph = packed[PACK_H]
    pc = packed[PACK_C]
    pd = packed[PACK_D]
    pax = packed[PACK_AX]
    pay = packed[PACK_AY]
    depth = 0.0
    ax = 0.0
    ay = 0.0
    gain = 0.0
    rate = 0.0
    depth_rate = 0.0
    depth_accel = 0.0
    closing2 = 0.0
    for m in range(n):
        k = candidates[m]
        dx = xi - px[k]
        dy = yi - py[k]
        r2 = dx * dx + dy * dy
        r = math.sqrt(r2)
        # Every candidate is summed, in its support or not
        # (:func:`.kernel.wendland_pair` is zero beyond it): no branch
        # on the distance.
        w, slope_r = wendland_pair(r, 2.0 / (hi + ph[k]))
        vj = pv[k]
        depth += vj * w
        dvx = vxi - pvx[k]
        dvy = vyi - pvy[k]
        # |v_i - v_j|**2 of the pairs within the support (w > 0): min(w *
        # 1e300, 1) is 1 there and 0 beyond, without a branch
        closing2 = maximum(closing2, (dvx * dvx + dvy * dvy) * min(w * 1e300, 1.0))
        depth_rate -= vj * slope_r * (dx * dvx + dy * dvy)
        depth_accel -= vj * slope_r * (dx * (axi - pax[k]) + dy * (ayi - pay[k]))
        if sph:
            f = grav_accel * vj * slope_r
        elif r > 1e-12 * hi:
            f = (paper_stiffness * vj / particle_volume
                 * paper_pair_force(r / particle_spacing) / r)
        else:
            f = 0.0  # itself, or a coincident point: no direction
        ax += f * dx
        ay += f * dy
        # 0 for a wall image (its depth is -inf), and selected out for a
        # point with itself
        k_ij = pair_coefficient(diffusion, vi, vj, slope_r, depth_i + pd[k])
        k_ij = k_ij if r2 > 0.0 else 0.0
        gain += k_ij * (pc[k] - ci)
        rate += k_ij
    return depth, ax, ay, gain, rate, depth_rate, depth_accel, closing2


@njit(cache=True)
def add_sums(total, sums):
    """``total`` plus the sums of :func:`pair_sums`, and the larger maximum."""
    return (total[0] + sums[0], total[1] + sums[1], total[2] + sums[2], total[3] + sums[3],
            total[4] + sums[4], total[5] + sums[5], total[6] + sums[6], max(total[7], sums[7]))
