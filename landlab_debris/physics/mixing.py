r"""Soil-water mixing: equal-volume exchange between particles and with the bed.

The paper lets particles "exchange the soil mass with the neighbouring
particles according to the diffusion equation" (docs/model.md Section 6), with the
continuum target :math:`\partial c/\partial t = D \nabla^2 c`.

**Between particles** the SPH Laplacian of Cleary and Monaghan (1999) gives,
with the particle's plan area :math:`A_j = V_j/h_j`,

.. math::

    \frac{dc_i}{dt} = D \sum_j \frac{2 A_j |W'(r_{ij})|}{r_{ij}} (c_j - c_i).

It is applied as a pairwise exchange: soil
:math:`dt\,k_{ij}(c_j - c_i)` moves from j to i and the same volume of water
from i to j, with the symmetric coefficient
:math:`k_{ij} = 2 D V_i V_j |W'(r_{ij})| / (r_{ij} \bar h_{ij})`,
:math:`\bar h_{ij} = (h_i + h_j)/2`. Every particle keeps its volume, and soil
and water are each conserved exactly (the pair terms are antisymmetric). The
explicit update keeps every c within the range of its neighbours when
:math:`dt \sum_j k_{ij}/V_i \le 1/2`; longer steps are split.

Between a particle and the bed (entrainment) the same D sets an exchange across
the flow depth; it lives with the bed columns in :mod:`landlab_debris.solver.bed`.
"""

import math

from numba import njit, prange

from .bundles import DEPTH, SOIL, VOLUME, X, Y
from .kernel import wendland_pair
from .neighbours import cell_coordinates

#: Largest explicit mixing step, as a fraction of the inverse exchange rate.
MIXING_STABILITY = 0.5


@njit(cache=True, inline="always", error_model="numpy")
def pair_coefficient(diffusion, volume_i, volume_j, slope_over_r, depth_sum):
    """Exchange coefficient ``k_ij`` (m3/s) of a pair: soil moves at ``k_ij (c_j - c_i)``.

    ``slope_over_r`` is ``-dW/dr / r`` at the pair's distance (the second
    value of :func:`.kernel.wendland_pair`) and ``depth_sum`` is
    ``h_i + h_j``; symmetric in i and j, zero for a pair without depth or
    beyond the support. Computed for every pair and selected, not branched
    over, so that the pair sums of :mod:`.sph` stay in vector lanes (the
    quotient of a pair without depth is discarded).
    """
    k_ij = 4.0 * diffusion * volume_i * volume_j * slope_over_r / depth_sum
    return k_ij if depth_sum > 0.0 else 0.0


@njit(parallel=True, cache=True)
def mix_particles(data, n, n_sources, cells, const, dt, soil_out):
    """One explicit exchange step of the first ``n`` particles.

    Neighbours are the first ``n_sources`` points of the
    :class:`.bundles.CellList` ``cells`` (cells of at least the fixed
    support): the particles themselves (``n_sources = n``: wall ghosts,
    stored after them, are skipped, so walls are closed to soil and water),
    or particles and their periodic images. Reads the positions, volumes,
    ``data[SOIL]`` and ``data[DEPTH]`` of all sources (rows of
    :mod:`.bundles`), the fixed smoothing length and the diffusion D of
    ``const`` (:class:`.bundles.Constants`), and writes ``soil_out`` for the
    first ``n``; returns the largest exchange rate ``sum_j k_ij / V_i``
    (1/s) met, so that the caller can check the explicit bound.
    """
    origin_x, origin_y, ncx, ncy, cell_size, cell_start, cell_items = cells
    x = data[X]
    y = data[Y]
    volume = data[VOLUME]
    soil = data[SOIL]
    depth = data[DEPTH]
    smoothing_length = const.smoothing_length
    diffusion = const.diffusion
    inverse_length = 1.0 / smoothing_length
    rate_max = 0.0
    for i in prange(n):
        xi = x[i]
        yi = y[i]
        ci = soil[i] / volume[i]
        cx, cy = cell_coordinates(xi, yi, origin_x, origin_y, cell_size, ncx, ncy)
        gain = 0.0
        rate = 0.0
        for jy in range(max(cy - 1, 0), min(cy + 2, ncy)):
            for jx in range(max(cx - 1, 0), min(cx + 2, ncx)):
                c = jy * ncx + jx
                for k in range(cell_start[c], cell_start[c + 1]):
                    j = cell_items[k]
                    if j >= n_sources:
                        continue
                    dx = xi - x[j]
                    dy = yi - y[j]
                    r2 = dx * dx + dy * dy
                    if r2 == 0.0:
                        continue  # itself, or a coincident point
                    slope_r = wendland_pair(math.sqrt(r2), inverse_length)[1]
                    k_ij = pair_coefficient(diffusion, volume[i], volume[j], slope_r,
                                            depth[i] + depth[j])
                    gain += k_ij * (soil[j] / volume[j] - ci)
                    rate += k_ij
        soil_out[i] = soil[i] + dt * gain
        rate_max = max(rate_max, rate / volume[i])
    return rate_max
