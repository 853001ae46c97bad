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
continuity equation (``out.depth_rate`` of :func:`depth_and_pressure`), so
that it follows the flow without a step's lag; a new particle, of no depth
yet, starts at :math:`H_{max}`, and a particle with a yield stress no flatter
than it can stand (:func:`.smoothing.variable_smoothing_lengths`),
with :math:`H_{min}` the fixed smoothing length (``kernel_support * d0 / 2``:
where particles are at least that dense nothing changes) and
:math:`H_{max}` = ``MAX_SMOOTHING`` d0. Every pair uses the symmetric
:math:`H_{ij}` in the depth, the pressure gradient and the mixing, so the
pair forces stay antisymmetric. An isolated particle then reads
:math:`0.56 V/H_{max}^2` (0.035 of ``particle_height``), and a sparse sheet,
whose particles lie about :math:`\sqrt{V/h}` apart, reads its true depth.
The neighbour search uses a cell list of side :math:`H_{min}` (half the
fixed support). Each target searches the rows of cells within its own H
plus the largest H within reach (:func:`.smoothing.cell_reach`), one loop over the
consecutive cells of each row that the disc of reach meets; where a larger
H than its own is within reach, it skips the cells further than its own H
plus the largest H in the cell. The points are copied in cell order once
a pass (:func:`.pair_sums.pack_points`); a target lists the copies within its
reach and sums over the list in vector lanes (:func:`.pair_sums.pair_sums`). The
well-balanced pressure's second pass is in :mod:`.free_surface`, the paper's
force in :mod:`.paper_force`.
"""

import math

import numba
import numpy as np
from numba import njit, prange

from .bundles import AX, AY, DEPTH, SOIL, VOLUME, VX, VY, X, Y, FreeSurfaceBed, PairWork, Raster
from .free_surface import add_moments, pack_surface, surface_sums, write_surface_pressure
from .kernel import wendland
from .neighbours import cell_coordinates
from .pair_sums import PACK_ROWS, PAIR_LANES, add_sums, pack_points, pair_sums
from .paper_force import PAPER_CUTOFF, PAPER_STIFFNESS, paper_pair_force
from .smoothing import (
    MAX_SMOOTHING,
    PILE_SLOPE,
    cell_reach,
    variable_smoothing_lengths,
)
from .terrain import surface_gradient

SPH = 0
PAPER = 1

#: Floating-point licence of the pair loop: fused multiply-adds and
#: reciprocals (12 % faster, measured); no assumption that values are
#: finite, so a NaN still propagates to the checks of the step.
PAIR_FASTMATH = {"contract", "arcp"}
#: Candidates a target lists before it sums them, a multiple of
#: ``PAIR_LANES``; a target with more sums them in chunks of this many.
PAIR_CHUNK = 256
#: Points a target lists at a time from a run of cells (most runs hold fewer).
RUN_COPY = 8


def pair_work(n_points):
    """Work arrays of :func:`depth_and_pressure` for ``n_points`` points.

    The packed copy of the points (with the null point after them), per
    numba thread a list of candidates, and the free surface of the targets
    (the well-balanced pass). Returns a :class:`.bundles.PairWork`.
    """
    return PairWork(np.empty((PACK_ROWS, n_points + 1)),
                    np.empty((numba.config.NUMBA_NUM_THREADS, PAIR_CHUNK + RUN_COPY),
                             dtype=np.int64),
                    np.empty(n_points + 1))


#: What the pair pass is given in place of the bed where the pressure is not
#: the well-balanced one (no node is read): arrays of the bed's types.
_NO_BED = FreeSurfaceBed(np.zeros(1), np.zeros(1, dtype=np.int8), np.zeros(1, dtype=np.int64),
                         Raster(0.0, 0.0, 1.0, 1, 1))


def depth_and_pressure(data, n_targets, cells, supports, const, out, work=None, bed=None):
    """Kernel depth, pressure acceleration and mixing rate of the first ``n_targets`` points.

    The neighbours are all points of the cell list (particles and their wall
    ghosts); each target gathers its own sums, so the loop is free of races and
    its result does not depend on the number of threads.

    With ``const.diffusion`` > 0 the same pass gathers the soil-water
    exchange of :mod:`.mixing` between the particles (ghosts excluded):
    ``out.gain[i]`` is the rate (m3/s) at which particle ``i`` gains soil,
    with the pair coefficients built on ``data[DEPTH]`` (the depths of the
    previous pass), so that no second pass over the neighbours is needed.

    The points are first copied in cell order (:func:`.pair_sums.pack_points`);
    each target lists the packed points of the cells within its reach and
    sums over the list (:func:`.pair_sums.pair_sums`).

    Parameters
    ----------
    data : ndarray of float, shape (N_QUANTITIES, >= number of points)
        The particles followed by their ghosts, one row per quantity
        (:mod:`.bundles`): positions (m), velocities (m/s) and volumes (m3)
        of every point (an image moves as the mirror image of its
        particle), and, of the particles, the soil volume (m3) and the
        previous kernel depth (m) (mixing only). ``data[AX], data[AY]`` is
        the pressure acceleration of every point at the last pass (m/s2):
        it may be ``out.ax, out.ay`` (each is read before it is written).
    n_targets : int
        Number of real particles (the first columns).
    cells : CellList
        The cell list of all points (:class:`.bundles.CellList`,
        :func:`.neighbours.build_cell_list`), of any cell size: each target
        searches the cells within ``H_i + reach_of_cell[its cell]``.
    supports : Supports
        H (m) of every point (particles and ghosts); a pair uses ``H_ij =
        (H_i + H_j) / 2``, support ``2 H_ij``; all equal for a fixed
        smoothing length. And the largest H in each cell, and within reach
        of each cell (:class:`.bundles.Supports`,
        :func:`.smoothing.cell_reach`).
    const : Constants
        The model's constants (:class:`.bundles.Constants`): g (m/s2), the
        pressure model (``SPH`` or ``PAPER``), d0 (m), h0 (m) and V0 (m3)
        (the paper's force only, of stiffness ``PAPER_STIFFNESS g h0 /
        d0``), and the diffusion D (m2/s), 0 to skip the mixing sums.
    out : PairOutputs
        Written (:class:`.bundles.PairOutputs`): depth (m), pressure
        acceleration (m/s2), and, only if ``const.diffusion`` > 0, the soil
        gain rate (m3/s) and the exchange rate ``sum_j k_ij / V_i`` (1/s) of
        each target; ``out.depth`` must not be ``data[DEPTH]``. The signal
        speed of each target (m/s), ``sqrt(g h_i) + max_j |v_i - v_j|`` over
        the points within the support of the pair (the wave speed plus the
        fastest closing or parting of its neighbours): what its pair forces
        can change by within a step, whatever the speed of the flow as a
        whole (:func:`.integrate.stable_time_step`). The rate of change of
        each target's depth (m/s) that the relative motion of its neighbours
        makes, ``dh_i/dt = sum_j V_j dW_ij/dt = -sum_j V_j (-W'/r) (x_i -
        x_j) . (v_i - v_j)`` (the SPH continuity equation of the summed
        depth): with it the depth is carried to the particles' new positions
        after a step, so that the next smoothing lengths do not lag one step
        behind the flow. And the depth's second derivative that the change
        of the relative velocities over a step makes, ``-sum_j V_j (-W'/r)
        (x_i - x_j) . (a_i - a_j)`` with the last accelerations (m/s2): the
        depth rate after a step of ``dt`` is ``depth_rate + dt
        depth_accel``, so that the depth carried over the move follows the
        velocities the particles move with, not those before the step.
    work : PairWork, optional
        :func:`pair_work` of more points, reused between calls; allocated if
        not given.
    bed : FreeSurfaceBed, optional
        The bed elevation (m) and the code of each node, the particle each
        wall image mirrors and the raster (:class:`.bundles.FreeSurfaceBed`).
        Given with ``SPH``, the pressure is well balanced
        (``pressure_model="balanced"``, docs/model.md Section 3,
        :mod:`.free_surface`): a second pass over the same neighbours writes
        into ``out.ax, out.ay`` the pressure ``-g (e_i - b_i)`` that, with
        gravity ``-g b_i`` (the caller's, ``b_i`` the bed's bilinear slope),
        makes ``-g e_i``, ``e_i = b_i + M_i^-1 sum_j (V_j/h_j) (eta_j - eta_i
        - b_i . (x_j - x_i)) grad W_ij`` the renormalised slope of the free
        surface ``eta = h + z`` on this pass's depths (``M_i`` the moment
        matrix, :func:`.free_surface.renormalised`), plus ``g h_i
        Gamma_i``: a flat free surface gives exactly no force where ``M_i``
        is inverted, over any bed and beside walls, whose images mirror
        ``eta``, but for ``Gamma_i``, which vanishes in a regular packing.
        Without it ``out.ax, out.ay`` are ``-g grad h`` (antisymmetric).
    """
    n_points = int(cells.start[cells.ncx * cells.ncy])
    if work is None or work.packed.shape[1] <= n_points:
        work = pair_work(n_points)
    pack_points(cells, n_targets, data, supports.smoothing, work.packed)
    paper_stiffness = (PAPER_STIFFNESS * const.grav_accel * const.particle_height
                       / const.particle_spacing)
    balanced = bed is not None and const.pressure_model == SPH
    if not balanced:
        bed = _NO_BED
    _pair_pass(work, data, n_targets, cells, supports, const, paper_stiffness, out, bed, False)
    if balanced:
        pack_surface(cells, n_targets, data, out.depth, bed, work.eta, work.packed)
        _pair_pass(work, data, n_targets, cells, supports, const, paper_stiffness, out, bed, True)


@njit(cache=True, inline="always")
def _cell_beyond(column, gap_y, xi, hi, origin_x, cell_size, largest):
    """Whether the cell of ``column`` (in a row ``gap_y`` away) lies beyond ``hi + largest``."""
    gap_x = max(origin_x + column * cell_size - xi, xi - origin_x - (column + 1) * cell_size, 0.0)
    limit = hi + largest
    return gap_x * gap_x + gap_y * gap_y >= limit * limit


@njit(cache=True, inline="always")
def _row_strip(jy, xi, yi, reach, origin_x, origin_y, cell_size, ncx):
    """The cells ``[lo, end)`` of row ``jy`` that a target's disc of ``reach`` meets.

    Returns the row's distance from the target, its first cell, and ``lo``
    and ``end`` (equal where the disc misses the row). The cells are
    consecutive, and so are their points.
    """
    gap_y = max(origin_y + jy * cell_size - yi, yi - origin_y - (jy + 1) * cell_size, 0.0)
    row = jy * ncx
    if gap_y >= reach:
        return gap_y, row, row, row
    half = math.sqrt(reach * reach - gap_y * gap_y)
    lo = row + max(int(math.floor((xi - half - origin_x) / cell_size)), 0)
    end = row + min(int(math.floor((xi + half - origin_x) / cell_size)), ncx - 1) + 1
    return gap_y, row, lo, end


@njit(cache=True, inline="always")
def _next_run(c, end, row, skip, gap_y, xi, hi, origin_x, cell_size, cell_max):
    """The next run ``[a, b)`` of cells from ``c`` to list, in a row strip ending at ``end``.

    The whole strip, or (``skip``: a larger H than the target's own is
    within reach) the next run of cells within ``hi`` plus the largest H in
    each (``cell_max``).
    """
    a = c
    b = end
    if skip:
        while a < end and _cell_beyond(a - row, gap_y, xi, hi, origin_x, cell_size, cell_max[a]):
            a += 1
        b = a
        while b < end and not _cell_beyond(b - row, gap_y, xi, hi, origin_x, cell_size,
                                           cell_max[b]):
            b += 1
    return a, b


@njit(cache=True, inline="always")
def _add_chunk(surface_pass, total, moments, listed, n, packed, target, slope, params):
    """The sums of the listed candidates ``listed[:n]`` added to the target's.

    :func:`.free_surface.surface_sums` to ``moments`` with ``surface_pass``
    (``slope`` the target's free surface and bed slope), else
    :func:`.pair_sums.pair_sums` to ``total``. Returns both.
    """
    if surface_pass:
        eta_i, bx, by = slope
        moments = add_moments(moments, surface_sums(listed, n, packed, target[0], target[1],
                                                    target[2], eta_i, bx, by))
    else:
        total = add_sums(total, pair_sums(listed, n, packed, target, params))
    return total, moments


@njit(cache=True, inline="always")
def _target_sums(listed, packed, cells, cell_max, reach_of_cell, target, slope, params,
                 surface_pass):
    """The sums of one target over the packed points within its reach (:func:`_pair_pass`).

    The target (``target``, :func:`.pair_sums.pair_sums`) searches the rows
    of cells within its own H plus the largest H within reach of its cell
    (``reach_of_cell``), one strip of consecutive cells a row; it lists
    their points in ``listed`` (its thread's row of candidates) and sums
    them (:func:`_add_chunk`) whenever the list is full, and the rest,
    padded with the null point, at the end. Returns the sums of the pair
    pass and of the surface pass (one of them left at 0).
    """
    origin_x, origin_y, ncx, ncy, cell_size, cell_start, _ = cells
    xi, yi, hi = target[0], target[1], target[2]
    n_points = cell_start[ncx * ncy]
    cx, cy = cell_coordinates(xi, yi, origin_x, origin_y, cell_size, ncx, ncy)
    reach = hi + reach_of_cell[cy * ncx + cx]
    # a larger H within reach than the target's own: test each cell
    # against H_i + the largest H in it, and skip those beyond
    skip = reach > 2.0 * hi
    span = max(int(math.ceil(reach / cell_size)), 1)
    # depth, ax, ay, gain, rate, depth rate, depth accel, largest squared
    # closing speed
    total = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    moments = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    n = 0
    for jy in range(max(cy - span, 0), min(cy + span + 1, ncy)):
        # the whole strip of the row, or (``skip``) the runs of cells
        # within reach of a larger H
        gap_y, row, c, end = _row_strip(jy, xi, yi, reach, origin_x, origin_y, cell_size, ncx)
        while c < end:
            a, b = _next_run(c, end, row, skip, gap_y, xi, hi, origin_x, cell_size, cell_max)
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
                    total, moments = _add_chunk(surface_pass, total, moments, listed, n, packed,
                                                target, slope, params)
                    n = 0
            c = b
    if n > 0:
        while n % PAIR_LANES:
            listed[n] = n_points  # the null point
            n += 1
        total, moments = _add_chunk(surface_pass, total, moments, listed, n, packed, target,
                                    slope, params)
    return total, moments


@njit(parallel=True, cache=True, fastmath=PAIR_FASTMATH)
def _pair_pass(work, data, n_targets, cells, supports, const, paper_stiffness, out, bed,
               surface_pass):
    """The loop over the targets of :func:`depth_and_pressure`.

    ``work.candidates`` holds a row per numba thread (:func:`pair_work`):
    each target lists the packed points of the cells within its reach in its
    thread's row, and sums over them in chunks of ``PAIR_CHUNK``
    (:func:`_target_sums`).

    With ``surface_pass`` it is the second pass of the well-balanced
    pressure instead (:func:`.free_surface.pack_surface` has packed the
    weights and free surface): each target sums
    :func:`.free_surface.surface_sums` over the same neighbours and writes
    only ``out.ax, out.ay``, the pressure of :func:`depth_and_pressure`
    (``work.eta`` the free surface of the targets).

    The arrays it writes are taken from their bundles here, before the
    loop, one by one: a parallel loop of numba (0.68) drops the writes to
    an array that it takes from a bundle within the loop, or that is
    unpacked from one (``a, b = bundle``), as if it were a copy.
    """
    packed = work.packed
    candidates = work.candidates
    eta = work.eta
    smoothing = supports.smoothing
    cell_max = supports.cell_max
    reach_of_cell = supports.reach_of_cell
    depth_out = out.depth
    ax_out = out.ax
    ay_out = out.ay
    gain_out = out.gain
    rate_out = out.rate
    signal_out = out.signal
    depth_rate_out = out.depth_rate
    depth_accel_out = out.depth_accel
    surface, node_code, _, raster = bed
    x0, y0, dx, nrows, ncols = raster
    x, y, vx, vy = data[X], data[Y], data[VX], data[VY]
    volume, soil, last_depth = data[VOLUME], data[SOIL], data[DEPTH]
    last_ax, last_ay = data[AX], data[AY]
    grav_accel = const.grav_accel
    mixing = const.diffusion > 0.0
    params = (const.diffusion, grav_accel, const.pressure_model == SPH, paper_stiffness,
              const.particle_spacing, const.particle_volume)
    for i in prange(n_targets):
        listed = candidates[numba.get_thread_id()]
        xi = x[i]
        yi = y[i]
        vi = volume[i]
        # read before ``ax_out[i]``, which may be the same array, is written
        target = (xi, yi, smoothing[i], vx[i], vy[i], last_ax[i], last_ay[i], soil[i] / vi,
                  last_depth[i], vi)
        slope = (0.0, 0.0, 0.0)
        if surface_pass:
            bx, by = surface_gradient(xi, yi, surface, node_code, x0, y0, dx, nrows, ncols)
            slope = (eta[i], bx, by)
        total, moments = _target_sums(listed, packed, cells, cell_max, reach_of_cell, target,
                                      slope, params, surface_pass)
        if surface_pass:
            write_surface_pressure(i, moments, depth_out, ax_out, ay_out, grav_accel)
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

#: The names of the pass, and those of its parts that the solver, the
#: component's checks and the tests import from here.
__all__ = ["SPH", "PAPER", "PAPER_STIFFNESS", "PAPER_CUTOFF", "MAX_SMOOTHING", "PILE_SLOPE",
           "depth_and_pressure", "pair_work", "cell_reach", "variable_smoothing_lengths",
           "paper_pair_force", "wendland"]
