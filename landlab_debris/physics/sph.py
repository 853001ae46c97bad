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
"""

import math

from numba import njit, prange

from .kernel import wendland, wendland_slope
from .mixing import pair_coefficient
from .neighbours import cell_coordinates

SPH = 0
PAPER = 1

#: Stiffness of the paper's force on a hexagonal lattice, in units of g h0/d0
#: (notes/prototype.md, Section 1).
PAPER_STIFFNESS = 2.134
#: Cut-off of the paper's force, in units of d0.
PAPER_CUTOFF = 1.5


@njit(cache=True)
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


@njit(parallel=True, cache=True)
def depth_and_pressure(
    x,
    y,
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
    smoothing_length,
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

    Parameters
    ----------
    x, y, volume : ndarray of float
        Positions (m) and volumes (m3) of particles followed by ghosts.
    soil, last_depth : ndarray of float
        Soil volume (m3) and previous kernel depth (m) of the particles
        (mixing only).
    n_targets : int
        Number of real particles (the first entries).
    origin_x, origin_y, ncx, ncy, cell_size, cell_start, cell_items
        The cell list of all points (:func:`build_cell_list`).
    smoothing_length : float
        H (m); the kernel support is 2H.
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
    """
    support2 = (2.0 * smoothing_length) ** 2
    mixing = diffusion > 0.0
    for i in prange(n_targets):
        xi = x[i]
        yi = y[i]
        cx, cy = cell_coordinates(xi, yi, origin_x, origin_y, cell_size, ncx, ncy)
        depth = 0.0
        ax = 0.0
        ay = 0.0
        gain = 0.0
        rate = 0.0
        ci = soil[i] / volume[i]
        for jy in range(max(cy - 1, 0), min(cy + 2, ncy)):
            for jx in range(max(cx - 1, 0), min(cx + 2, ncx)):
                c = jy * ncx + jx
                for k in range(cell_start[c], cell_start[c + 1]):
                    j = cell_items[k]
                    dx = xi - x[j]
                    dy = yi - y[j]
                    r2 = dx * dx + dy * dy
                    if r2 >= support2:
                        if pressure_model == SPH:
                            continue
                    r = math.sqrt(r2)
                    depth += volume[j] * wendland(r, smoothing_length)
                    if r <= 1e-12 * smoothing_length:
                        continue  # itself, or a coincident point: no direction
                    slope = wendland_slope(r, smoothing_length)
                    if pressure_model == SPH:
                        f = grav_accel * volume[j] * slope
                    else:
                        f = (
                            paper_stiffness
                            * volume[j]
                            / particle_volume
                            * paper_pair_force(r / particle_spacing)
                        )
                    ax += f * dx / r
                    ay += f * dy / r
                    if mixing and j < n_targets:
                        k_ij = pair_coefficient(diffusion, volume[i], volume[j], slope, r,
                                                last_depth[i] + last_depth[j])
                        gain += k_ij * (soil[j] / volume[j] - ci)
                        rate += k_ij
        depth_out[i] = depth
        ax_out[i] = ax
        ay_out[i] = ay
        if mixing:
            gain_out[i] = gain
            rate_out[i] = rate / volume[i]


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
    smoothing_length,
    out,
):
    """Kernel sums ``out[q, k] = sum_j weights[rows[q], j] W(|p_k - x_j|)`` at points.

    One pass over the neighbours for the chosen rows of ``weights``: used to
    map particle volume (depth), momentum and soil volume to grid nodes at
    once. ``cell_size`` must be at least the support 2H.
    """
    support2 = (2.0 * smoothing_length) ** 2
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
                    if r2 < support2:
                        w = wendland(math.sqrt(r2), smoothing_length)
                        for q in range(n_weights):
                            out[q, k] += weights[rows[q], j] * w
