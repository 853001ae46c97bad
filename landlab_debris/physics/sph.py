r"""Flow depth and the pressure gradient of the depth-integrated particles.

Every particle is a column of mixture of volume ``V_j``. The local flow depth
is the kernel sum (docs/model.md Section 1)

.. math::

    h_i = \sum_j V_j \, W(r_{ij}; H)

with the 2-D Wendland C2 kernel of support :math:`2H`, normalised to a unit
integral over the plane,

.. math::

    W(q) = \frac{7}{4 \pi H^2} \left(1 - \frac{q}{2}\right)^4 (2q + 1),
    \qquad q = r / H \le 2 .

The default pressure model (``"sph"``) is shallow-water SPH: the pair force is
the gradient of that depth (Eq. 2 of the paper with :math:`F = -dW/dr` and
:math:`K = g h_0/d_0`, docs/model.md Section 3),

.. math::

    \mathbf{a}_i = -g \nabla h_i = -g \sum_j V_j \frac{dW}{dr}(r_{ij})\,
    \mathbf{e}_{ij}, \qquad \mathbf{e}_{ij} = (\mathbf{x}_i - \mathbf{x}_j)/r_{ij}.

The alternative (``"paper"``) is the paper's pair force with the sign of its
attractive branch corrected,

.. math::

    \mathbf{a}_i = K \sum_j \frac{V_j}{V_0} F(r_{ij}/d_0)\,\mathbf{e}_{ij},\quad
    F(r) = \begin{cases} (1 - r)/(1 + r) & r < 1 \\
    (r - 1.25)^2 - 0.0625 & 1 \le r < 1.5 \\ 0 & r \ge 1.5 \end{cases}

with :math:`K = 2.134\, g h_0 / d_0`: stable only on a hexagonal lattice of one
particle per :math:`d_0^2`, it does not scale with depth and is cohesive (zero
pressure at spacing :math:`d_0`); it is kept so that users can compare.

Both pair terms are antisymmetric in the volumes, so momentum is conserved.

Smoothing length (docs/model.md Sections 1 and 3). With a fixed H, an isolated
particle reads :math:`V W(0; H) \approx 0.56 V/H^2` however thin the real
sheet: a sparse front paints a depth floor ahead of the true contour. The
default is a variable smoothing length that follows the local particle
spacing,

.. math::

    H_i = \min\left(H_{max}, \max\left(H_{min}, \sqrt{2 V_i / h_i}\right)\right),
    \qquad H_{ij} = (H_i + H_j)/2,

computed from the depth of the previous pass, carried over the move by the
continuity equation (``depth_rate_out`` of :func:`depth_and_pressure`), so
that it follows the flow without a step's lag; a new particle, of no depth
yet, starts at :math:`H_{max}`, and a particle with a yield stress no flatter
than it can stand (:func:`variable_smoothing_lengths`),
with :math:`H_{min}` the fixed smoothing length (``kernel_support * d0 / 2``:
where particles are at least that dense nothing changes) and
:math:`H_{max}` = ``MAX_SMOOTHING`` d0. Every pair uses the symmetric
:math:`H_{ij}` in the depth, the pressure gradient and the mixing, so the
pair forces stay antisymmetric. An isolated particle then reads
:math:`0.56 V/H_{max}^2` (0.035 of ``particle_height``), and a sparse sheet,
whose particles lie about :math:`\sqrt{V/h}` apart, reads its true depth.
The neighbour search uses a cell list of side :math:`H_{min}` (half the
fixed support). Each target searches the rows of cells within its own H
plus the largest H within reach (:func:`cell_reach`), one loop over the
consecutive cells of each row that the disc of reach meets; where a larger
H than its own is within reach, it skips the cells further than its own H
plus the largest H in the cell. The points are copied in cell order once
a pass (:func:`pack_points`); a target lists the copies within its reach
and sums over the list in vector lanes (:func:`_pair_sums`).
"""

import math

import numba
import numpy as np
from numba import njit, prange

from .terrain import node_of, surface_gradient, surface_value
from .friction import critical_slope_of
from .kernel import wendland, wendland_pair
from .lanes import cube_root, maximum
from .mixing import pair_coefficient
from .neighbours import cell_coordinates

SPH = 0
PAPER = 1

#: Stiffness of the paper's force on a hexagonal lattice, in units of g h0/d0:
#: the value at which it carries waves at sqrt(g h0) (docs/model.md Section 3;
#: tests/test_sph.py::test_paper_force_wave_speed_on_hexagonal_lattice).
PAPER_STIFFNESS = 2.134
#: Cut-off of the paper's force, in units of d0.
PAPER_CUTOFF = 1.5
#: Largest variable smoothing length, in units of d0: caps the depth floor of
#: an isolated particle at 0.56 / 16 = 0.035 particle heights, and the
#: neighbour search of the sparsest particles at (2 * 4 / 2)**2 = 16 times the
#: cell list's area.
MAX_SMOOTHING = 4.0


@njit(parallel=True, cache=True, error_model="numpy")
def variable_smoothing_lengths(volume, soil, x, y, last_depth, n, factor, h_min, h_max,
                               icr_max_at_node, c_max, relation, delta, x0, y0, dx, nrows,
                               ncols, out):
    """``out[i] = clip(factor * sqrt(V_i / h_i), h_min, min(h_max, H_pile))``, first ``n``.

    ``last_depth`` is the kernel depth of the previous pass; a particle without
    one (0, just added) gets the largest value. A particle with a yield stress
    does not spread flatter than it can stand: its kernel's steepest slope,
    ``0.5874 V / H**3``, stays at least its critical slope ``i_cr(c)``, so
    ``H <= H_pile = (0.5874 V / i_cr)**(1/3)`` (a lone lump of debris keeps its
    depth, and its friction is that of a lump, not of a film); water has no
    such bound.

    Examples
    --------
    >>> import numpy as np
    >>> out = np.empty(3)
    >>> variable_smoothing_lengths(np.full(3, 1.0), np.zeros(3), np.zeros(3), np.zeros(3),
    ...                            np.array([4.0, 0.25, 0.0]), 3, 1.0, 1.0, 4.0,
    ...                            np.full(4, 0.5), 0.6, 0, 1.65, 0.0, 0.0, 1.0, 2, 2, out)
    >>> out.tolist()
    [1.0, 2.0, 4.0]
    >>> variable_smoothing_lengths(np.full(3, 1.0), np.full(3, 0.6), np.zeros(3), np.zeros(3),
    ...                            np.array([4.0, 0.25, 0.0]), 3, 1.0, 1.0, 4.0,
    ...                            np.full(4, 0.5), 0.6, 0, 1.65, 0.0, 0.0, 1.0, 2, 2, out)
    >>> [round(float(v), 3) for v in out]
    [1.0, 1.055, 1.055]
    """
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
def cell_reach(smoothing, ncx, ncy, cell_start, cell_items, cell_size, cell_max, out):
    """Largest smoothing length in each cell, and within reach of each cell.

    ``cell_max[c]`` is the largest H of the points in cell ``c`` (0 if
    empty); ``out[c]`` the largest H of the points in the cells within
    ``ceil(2 H_max / cell_size)`` cells of ``c`` (H_max the largest H of
    all): every point that can interact with a point of cell ``c``
    (``r < H_i + H_j <= 2 H_max``) lies in that window, so a target of
    smoothing length ``H_i`` in cell ``c`` finds all its neighbours within
    ``H_i + out[c]``. Both hold ``ncx * ncy`` entries. Returns H_max.
    """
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


@njit(cache=True, inline="always")
def paper_pair_force(r):
    """The paper's pair function F(r) of Eq. (2), attractive branch corrected.

    ``r`` is the distance in units of d0. F is continuous, ``F(1) = F(1.5) = 0``
    and its minimum is -0.0625 at r = 1.25 (docs/model.md Section 10.1).

    Examples
    --------
    >>> paper_pair_force(1.0), paper_pair_force(1.25), paper_pair_force(1.5)
    (0.0, -0.0625, 0.0)
    """
    if r < 1.0:
        return (1.0 - r) / (1.0 + r)
    if r < PAPER_CUTOFF:
        return (r - 1.25) ** 2 - 0.0625
    return 0.0


#: Floating-point licence of the pair loop: fused multiply-adds and
#: reciprocals (12 % faster, measured); no assumption that values are
#: finite, so a NaN still propagates to the checks of the step.
PAIR_FASTMATH = {"contract", "arcp"}
#: That of the sums over a target's candidates (:func:`_pair_sums`), which
#: may also reassociate, so that LLVM can sum them in vector lanes (the pair
#: pass 1.4x faster, measured): each sum is then taken in an order set by
#: the list of candidates alone, the same on any number of threads, and it
#: differs from the serial order by round-off.
PAIR_SUM_FASTMATH = {"contract", "arcp", "reassoc"}
#: Candidates a target lists before it sums them, a multiple of
#: ``PAIR_LANES``; a target with more sums them in chunks of this many.
PAIR_CHUNK = 256
#: The list is padded to a multiple of this many with a null point
#: (:func:`pack_points`): a vector loop of that many lanes then has no
#: scalar remainder (LLVM takes 4 lanes of 2 interleaved iterations here).
PAIR_LANES = 8
#: Points a target lists at a time from a run of cells (most runs hold fewer).
RUN_COPY = 8


@njit(cache=True, inline="always")
def _cell_beyond(column, gap_y, xi, hi, origin_x, cell_size, largest):
    """Whether the cell of ``column`` (in a row ``gap_y`` away) lies beyond ``hi + largest``."""
    gap_x = max(origin_x + column * cell_size - xi, xi - origin_x - (column + 1) * cell_size, 0.0)
    limit = hi + largest
    return gap_x * gap_x + gap_y * gap_y >= limit * limit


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
def pack_points(cell_items, n_points, n_targets, x, y, vx, vy, volume, smoothing, soil,
                last_depth, ax, ay, out):
    """Copy what the pair loop reads of the points into ``out``, in cell order.

    ``out[PACK_*, k]`` holds the values of point ``cell_items[k]``, for the
    first ``n_points`` entries of the cell list: the pair loop reads its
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
    >>> out = np.empty((PACK_ROWS, 3))
    >>> v = np.array([1.0, 2.0])
    >>> pack_points(np.array([1, 0]), 2, 1, v, v, v, v, v, v, v, v, v, v, out)
    >>> out[PACK_X].tolist(), out[PACK_C].tolist(), out[PACK_D].tolist()
    ([2.0, 1.0, 1e+150], [0.0, 1.0, 0.0], [-inf, 1.0, 0.0])
    """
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
def _pair_sums(candidates, n, packed, xi, yi, hi, vxi, vyi, axi, ayi, ci, depth_i,
               diffusion, vi, grav_accel, sph, paper_stiffness, particle_spacing,
               particle_volume):
    """The pair sums of one target over the packed points ``candidates[:n]``.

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
def _add_sums(total, sums):
    """``total`` plus the sums of :func:`_pair_sums`, and the larger maximum."""
    return (total[0] + sums[0], total[1] + sums[1], total[2] + sums[2], total[3] + sums[3],
            total[4] + sums[4], total[5] + sums[5], total[6] + sums[6], max(total[7], sums[7]))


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
def _surface_sums(candidates, n, packed, xi, yi, hi, eta_i, bx, by):
    """The sums of the well-balanced surface gradient of one target (:func:`_pair_pass`).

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
def pack_surface(cell_items, n_points, n_targets, ghost_source, x, y, volume, depth,
                 surface, node_code, x0, y0, dx, nrows, ncols, eta, packed):
    """The weights and free surface of the surface pass, written into ``packed``.

    ``eta[i] = depth[i] + z(x_i)`` for each target, with ``z`` the bilinear
    bed of :func:`.terrain.surface_value` (that of the gravity term); a wall
    image (``cell_items[k] >= n_targets``) takes the free surface and the
    depth of its particle (``ghost_source``), so that a flat surface stays
    flat up to the wall whatever the bed does behind it. The null point
    (column ``n_points``) weighs nothing.
    """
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
def _add_moments(total, sums):
    """``total`` plus the sums of :func:`_surface_sums`."""
    return (total[0] + sums[0], total[1] + sums[1], total[2] + sums[2], total[3] + sums[3],
            total[4] + sums[4], total[5] + sums[5], total[6] + sums[6])


def pair_work(n_points):
    """Work arrays of :func:`depth_and_pressure` for ``n_points`` points.

    The packed copy of the points (with the null point after them) and,
    per numba thread, a list of candidates. Returns ``(packed, candidates)``.
    """
    return (np.empty((PACK_ROWS, n_points + 1)),
            np.empty((numba.config.NUMBA_NUM_THREADS, PAIR_CHUNK + RUN_COPY), dtype=np.int64))


def depth_and_pressure(
    x,
    y,
    vx,
    vy,
    volume,
    soil,
    last_depth,
    n_targets,
    origin_x,
    origin_y,
    ncx,
    ncy,
    cell_size,
    cell_start,
    cell_items,
    smoothing,
    cell_max,
    reach_of_cell,
    grav_accel,
    pressure_model,
    paper_stiffness,
    particle_spacing,
    particle_volume,
    diffusion,
    depth_out,
    ax_out,
    ay_out,
    gain_out,
    rate_out,
    signal_out,
    depth_rate_out,
    work=None,
    last_ax=None,
    last_ay=None,
    depth_accel_out=None,
    surface=None,
    node_code=None,
    geometry=None,
    ghost_source=None,
):
    """Kernel depth, pressure acceleration and mixing rate of the first ``n_targets`` points.

    The neighbours are all points of the cell list (particles and their wall
    ghosts); each target gathers its own sums, so the loop is free of races and
    its result does not depend on the number of threads.

    With ``diffusion`` > 0 the same pass gathers the soil-water exchange of
    :mod:`.mixing` between the particles (ghosts excluded): ``gain_out[i]``
    is the rate (m3/s) at which particle ``i`` gains soil, with the pair
    coefficients built on ``last_depth`` (the depths of the previous pass),
    so that no second pass over the neighbours is needed.

    The points are first copied in cell order (:func:`pack_points`); each
    target lists the packed points of the cells within its reach and sums
    over the list (:func:`_pair_sums`).

    Parameters
    ----------
    x, y, vx, vy, volume : ndarray of float
        Positions (m), velocities (m/s) and volumes (m3) of particles
        followed by ghosts (an image moves as the mirror image of its
        particle).
    soil, last_depth : ndarray of float
        Soil volume (m3) and previous kernel depth (m) of the particles
        (mixing only).
    n_targets : int
        Number of real particles (the first entries).
    origin_x, origin_y, ncx, ncy, cell_size, cell_start, cell_items
        The cell list of all points (:func:`build_cell_list`), of any cell
        size: each target searches the cells within ``H_i +
        reach_of_cell[its cell]``.
    smoothing : ndarray of float
        H (m) of every point (particles and ghosts); a pair uses
        ``H_ij = (H_i + H_j) / 2``, support ``2 H_ij``. All equal for a fixed
        smoothing length.
    cell_max, reach_of_cell : ndarray of float
        The largest H in each cell, and within reach of each cell
        (:func:`cell_reach`).
    grav_accel : float
        g (m/s2).
    pressure_model : int
        ``SPH`` or ``PAPER``.
    paper_stiffness : float
        K (1/s2 m) of the paper's force; unused for ``SPH``.
    particle_spacing, particle_volume : float
        d0 (m) and V0 (m3), the nominal particle size (paper's force only).
    diffusion : float
        D (m2/s); 0 skips the mixing sums.
    depth_out, ax_out, ay_out, gain_out, rate_out : ndarray of float
        Written: depth (m), pressure acceleration (m/s2), and, only if
        ``diffusion`` > 0, the soil gain rate (m3/s) and the exchange rate
        ``sum_j k_ij / V_i`` (1/s) of each target. ``depth_out`` must not be
        ``last_depth``.
    signal_out : ndarray of float
        Written: the signal speed of each target (m/s), ``sqrt(g h_i) +
        max_j |v_i - v_j|`` over the points within the support of the pair
        (the wave speed plus the fastest closing or parting of its
        neighbours): what its pair forces can change by within a step,
        whatever the speed of the flow as a whole
        (:func:`.integrate.stable_time_step`).
    depth_rate_out : ndarray of float
        Written: the rate of change of each target's depth (m/s) that the
        relative motion of its neighbours makes, ``dh_i/dt = sum_j V_j
        dW_ij/dt = -sum_j V_j (-W'/r) (x_i - x_j) . (v_i - v_j)`` (the SPH
        continuity equation of the summed depth): with it the depth is carried
        to the particles' new positions after a step, so that the next
        smoothing lengths do not lag one step behind the flow.
    work : tuple of ndarray, optional
        :func:`pair_work` of at least as many points, reused between calls;
        allocated if not given.
    last_ax, last_ay : ndarray of float, optional
        The pressure acceleration of every point (particles and images) at
        the last pass (m/s2); they may be ``ax_out`` and ``ay_out`` (each
        is read before it is written). 0 if not given.
    depth_accel_out : ndarray of float, optional
        Written: the depth's second derivative that the change of the
        relative velocities over a step makes, ``-sum_j V_j (-W'/r) (x_i -
        x_j) . (a_i - a_j)`` with the last accelerations (m/s2): the depth
        rate after a step of ``dt`` is ``depth_rate + dt depth_accel``, so
        that the depth carried over the move follows the velocities the
        particles move with, not those before the step.
    surface, node_code, geometry, ghost_source : optional
        The bed elevation (m) and the code of each node, the raster's
        ``(x0, y0, dx, nrows, ncols)`` and the particle each wall image
        mirrors. Given with ``SPH``, the pressure is well balanced
        (``pressure_model="balanced"``, docs/model.md Section 3): a second
        pass over the same neighbours writes into ``ax_out, ay_out`` the
        pressure ``-g (e_i - b_i)`` that, with gravity ``-g b_i`` (the
        caller's, ``b_i`` the bed's bilinear slope), makes ``-g e_i``, ``e_i
        = b_i + M_i^-1 sum_j (V_j/h_j) (eta_j - eta_i - b_i . (x_j - x_i))
        grad W_ij`` the renormalised slope of the free surface ``eta = h +
        z`` on this pass's depths (``M_i`` the moment matrix,
        :func:`renormalised`), plus ``g h_i Gamma_i``: a flat free surface
        gives exactly no force where ``M_i`` is inverted, over any bed and
        beside walls, whose images mirror ``eta``, but for ``Gamma_i``,
        which vanishes in a regular packing. Without them ``ax_out, ay_out``
        are ``-g grad h`` (antisymmetric).
    """
    n_points = int(cell_start[ncx * ncy])
    if work is None or work[0].shape[1] <= n_points:
        work = pair_work(n_points)
    packed, candidates = work
    if last_ax is None or last_ay is None:
        last_ax = last_ay = np.zeros(n_points)
    if depth_accel_out is None:
        depth_accel_out = np.empty(n_targets)
    pack_points(cell_items, n_points, n_targets, x, y, vx, vy, volume, smoothing, soil,
                last_depth, last_ax, last_ay, packed)
    balanced = surface is not None and pressure_model == SPH
    if balanced:
        eta = np.empty(n_targets)
        x0, y0, dx, nrows, ncols = geometry
    else:
        eta = surface = np.zeros(1)
        node_code = np.zeros(1, dtype=np.int8)
        x0, y0, dx, nrows, ncols = 0.0, 0.0, 1.0, 1, 1
    args = (origin_x, origin_y, ncx, ncy, cell_size, cell_start, smoothing, cell_max,
            reach_of_cell, grav_accel, pressure_model, paper_stiffness, particle_spacing,
            particle_volume, diffusion, depth_out, ax_out, ay_out, gain_out, rate_out,
            signal_out, depth_rate_out, depth_accel_out, candidates)
    geo = (eta, surface, node_code, x0, y0, dx, nrows, ncols)
    _pair_pass(packed, n_points, n_targets, x, y, vx, vy, last_ax, last_ay, volume, soil,
               last_depth, *args, False, *geo)
    if balanced:
        pack_surface(cell_items, n_points, n_targets, ghost_source, x, y, volume, depth_out,
                     surface, node_code, x0, y0, dx, nrows, ncols, eta, packed)
        _pair_pass(packed, n_points, n_targets, x, y, vx, vy, last_ax, last_ay, volume, soil,
                   last_depth, *args, True, *geo)


@njit(parallel=True, cache=True, fastmath=PAIR_FASTMATH)
def _pair_pass(packed, n_points, n_targets, x, y, vx, vy, last_ax, last_ay, volume, soil,
               last_depth, origin_x, origin_y, ncx, ncy, cell_size, cell_start, smoothing,
               cell_max, reach_of_cell, grav_accel, pressure_model, paper_stiffness,
               particle_spacing, particle_volume, diffusion, depth_out, ax_out, ay_out,
               gain_out, rate_out, signal_out, depth_rate_out, depth_accel_out, candidates,
               surface_pass, eta, surface, node_code, x0, y0, dx, nrows, ncols):
    """The loop over the targets of :func:`depth_and_pressure`.

    ``candidates`` holds a row per numba thread (:func:`pair_work`): each
    target lists the packed points of the cells
    within its reach in its thread's row, and sums over them in chunks of
    ``PAIR_CHUNK`` (:func:`_pair_sums`).

    With ``surface_pass`` it is the second pass of the well-balanced
    pressure instead (:func:`pack_surface` has packed the weights and free
    surface): each target sums :func:`_surface_sums` over the same
    neighbours and writes only ``ax_out, ay_out``, the pressure of
    :func:`depth_and_pressure` (``eta`` the free surface of the targets).
    """
    mixing = diffusion > 0.0
    sph = pressure_model == SPH
    for i in prange(n_targets):
        listed = candidates[numba.get_thread_id()]
        xi = x[i]
        yi = y[i]
        hi = smoothing[i]
        vi = volume[i]
        vxi = vx[i]
        vyi = vy[i]
        # read before ``ax_out[i]``, which may be the same array, is written
        axi = last_ax[i]
        ayi = last_ay[i]
        cx, cy = cell_coordinates(xi, yi, origin_x, origin_y, cell_size, ncx, ncy)
        reach = hi + reach_of_cell[cy * ncx + cx]
        # a larger H within reach than the target's own: test each cell
        # against H_i + the largest H in it, and skip those beyond
        skip = reach > 2.0 * hi
        span = max(int(math.ceil(reach / cell_size)), 1)
        ci = soil[i] / vi
        depth_i = last_depth[i]
        # depth, ax, ay, gain, rate, depth rate, depth accel, largest squared
        # closing speed
        total = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        moments = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        eta_i = 0.0
        bx = 0.0
        by = 0.0
        if surface_pass:
            eta_i = eta[i]
            bx, by = surface_gradient(xi, yi, surface, node_code, x0, y0, dx, nrows, ncols)
        n = 0
        for jy in range(max(cy - span, 0), min(cy + span + 1, ncy)):
            gap_y = max(origin_y + jy * cell_size - yi, yi - origin_y - (jy + 1) * cell_size, 0.0)
            if gap_y >= reach:
                continue
            # The cells of this row that the disc of reach meets are
            # consecutive, and so are their points: the whole strip, or
            # (``skip``) the runs of cells within reach of a larger H
            half = math.sqrt(reach * reach - gap_y * gap_y)
            row = jy * ncx
            lo = row + max(int(math.floor((xi - half - origin_x) / cell_size)), 0)
            end = row + min(int(math.floor((xi + half - origin_x) / cell_size)), ncx - 1) + 1
            c = lo
            while c < end:
                a = c
                b = end
                if skip:
                    while a < end and _cell_beyond(a - row, gap_y, xi, hi, origin_x, cell_size,
                                                   cell_max[a]):
                        a += 1
                    b = a
                    while b < end and not _cell_beyond(b - row, gap_y, xi, hi, origin_x,
                                                       cell_size, cell_max[b]):
                        b += 1
                # listed, not summed: a row's run is a few points, too
                # short for a vector loop; the whole list is not. A run is
                # listed RUN_COPY points at a time, a copy of fixed length
                # (what lies past the run is overwritten or padded over):
                # the exit of a loop of the run's length, mispredicted at
                # every row, cost more (6 % of the pass, measured)
                k = cell_start[a]
                kb = cell_start[b]
                while k < kb:
                    m = min(kb - k, PAIR_CHUNK - n, RUN_COPY)
                    for t in range(RUN_COPY):
                        listed[n + t] = k + t
                    n += m
                    k += m
                    if n == PAIR_CHUNK:
                        if surface_pass:
                            moments = _add_moments(moments, _surface_sums(
                                listed, n, packed, xi, yi, hi, eta_i, bx, by))
                        else:
                            total = _add_sums(total, _pair_sums(
                                listed, n, packed, xi, yi, hi, vxi, vyi, axi, ayi, ci,
                                depth_i, diffusion, vi, grav_accel, sph, paper_stiffness,
                                particle_spacing, particle_volume))
                        n = 0
                c = b
        if n > 0:
            while n % PAIR_LANES:
                listed[n] = n_points  # the null point
                n += 1
            if surface_pass:
                moments = _add_moments(moments, _surface_sums(listed, n, packed, xi, yi, hi,
                                                              eta_i, bx, by))
            else:
                total = _add_sums(total, _pair_sums(
                    listed, n, packed, xi, yi, hi, vxi, vyi, axi, ayi, ci, depth_i, diffusion,
                    vi, grav_accel, sph, paper_stiffness, particle_spacing, particle_volume))
        if surface_pass:
            gx, gy, mxx, mxy, myy, sx, sy = moments
            # G_i = sum_j w_j (f_j - f_i) grad_i W_ij = -(gx, gy), and M_i^-1 G_i is
            # the slope of f = eta less the bed's tangent plane
            fx, fy = renormalised(-gx, -gy, mxx, mxy, myy, RENORMALISATION_FLOOR)
            # plus h_i Gamma_i, Gamma_i = sum_j w_j grad_i W_ij = -(sx, sy): the part
            # of the antisymmetric -g grad h that the difference form drops, and
            # without which nothing keeps particles from pairing (a seeded lake
            # went to 4 m/s in 10 s). The bed's own slope, -g b_i, is gravity's,
            # added by :func:`.integrate.advance`: this is the pressure, -g (e - b).
            ax_out[i] = -grav_accel * (fx - depth_out[i] * sx)
            ay_out[i] = -grav_accel * (fy - depth_out[i] * sy)
        else:
            depth, ax, ay, gain, rate, depth_rate, depth_accel, closing2 = total
            depth_out[i] = depth
            ax_out[i] = ax
            ay_out[i] = ay
            signal_out[i] = math.sqrt(grav_accel * depth) + math.sqrt(closing2)
            depth_rate_out[i] = depth_rate
            depth_accel_out[i] = depth_accel
            if mixing:
                gain_out[i] = gain
                rate_out[i] = rate / vi


@njit(parallel=True, cache=True)
def kernel_sums_at_points(
    px,
    py,
    x,
    y,
    weights,
    rows,
    n_sources,
    origin_x,
    origin_y,
    ncx,
    ncy,
    cell_size,
    cell_start,
    cell_items,
    smoothing,
    out,
):
    """Kernel sums ``out[q, k] = sum_j weights[rows[q], j] W(|p_k - x_j|; H_j)`` at points.

    One pass over the neighbours for the chosen rows of ``weights``: used to
    map particle volume (depth), momentum and soil volume to grid nodes at
    once. Each source spreads its weight over its own kernel (``smoothing[j]``,
    a scatter sum), so the integral of the sum over the plane is exactly the
    sum of the weights. ``cell_size`` must be at least the largest support 2H.
    """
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
