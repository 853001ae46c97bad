r"""Particles to node fields: flow depth, speed, concentration and their maxima.

The flow depth at a node is the same kernel sum that the particles feel
(docs/model.md Section 1), evaluated at the node with each particle's own
smoothing length (variable or fixed, :mod:`.physics.sph`), at least the node
spacing, :math:`H_{r,j} = \max(H_j, \Delta x)`:

.. math::

    h(\mathbf{x}_k) = \sum_j V_j W(|\mathbf{x}_k - \mathbf{x}_j|; H_{r,j})

Each particle spreads its volume over its own kernel, of unit integral, so
the depth summed over the nodes times the cell area is the particles' volume
(to the quadrature error of a kernel at least a node spacing wide, well
below 1 %); wall images return what a kernel would spread behind a wall.

Speed and concentration are the volume-weighted kernel means of the particles'
speeds and concentrations. Only nodes within reach of a particle are
evaluated. The maxima since the event began are kept from the particles
themselves at every sub-step (the depth and speed of the particles in each
node's cell, :func:`.physics.records.raise_event_records`), which costs O(N) and no grid
work.
"""

import math

import numpy as np

from ..solver.particles import SOIL, SOIL_GAIN, VOLUME, VX, VY, X, Y
from ..physics.kernel import kernel_sums_at_points
from ..physics.terrain import WALL


def flow_at_nodes(solver, node_code, depth, speed, concentration):
    """Write the current flow depth, speed and concentration at the nodes.

    Wall images are included, so that the depth next to a wall is not
    under-read. Fields are zero where no particle reaches.
    """
    depth.fill(0.0)
    speed.fill(0.0)
    concentration.fill(0.0)
    p = solver.particles
    n = p.n
    if n == 0:
        return
    geo = solver.geometry
    h_r = np.maximum(solver.smoothing_lengths(p), geo.dx)
    reach = 2.0 * float(h_r.max())
    n_ghosts = solver.build_ghosts(p, node_code, reach)
    total = n + n_ghosts
    smoothing = solver.smoothing_with_ghosts(n, n_ghosts)
    np.maximum(smoothing, geo.dx, out=smoothing)
    data = p.data
    # The images' columns are free space: give them their particles' soil and
    # velocity too, so that every weight is a plain row of the particle array.
    images = slice(n, total)
    mirrored = solver.ghost_source[:n_ghosts]
    for q in (SOIL, VX, VY):
        data[q, images] = data[q, mirrored]
    x = data[X, :total]
    y = data[Y, :total]
    # Momentum (volume times speed) goes into the soil-gain row, which the
    # next force pass rewrites before it is read (not the pressure
    # acceleration's: the next pass reads it): no copy of the particles.
    momentum = data[SOIL_GAIN, :total]
    np.hypot(data[VX, :total], data[VY, :total], out=momentum)
    momentum *= data[VOLUME, :total]
    cols = np.arange(
        max(int(math.floor((x[:n].min() - reach - geo.x0) / geo.dx)), 0),
        min(int(math.ceil((x[:n].max() + reach - geo.x0) / geo.dx)) + 1, geo.ncols),
    )
    rows = np.arange(
        max(int(math.floor((y[:n].min() - reach - geo.y0) / geo.dx)), 0),
        min(int(math.ceil((y[:n].max() + reach - geo.y0) / geo.dx)) + 1, geo.nrows),
    )
    nodes = (rows[:, None] * geo.ncols + cols[None, :]).ravel()
    nodes = nodes[node_code[nodes] != WALL]
    px = geo.x0 + (nodes % geo.ncols) * geo.dx
    py = geo.y0 + (nodes // geo.ncols) * geo.dx
    cells = solver.cell_list(p, total, reach)
    sums = np.empty((3, nodes.size))
    kernel_sums_at_points(px, py, x, y, data, np.array([VOLUME, SOIL_GAIN, SOIL]), total, cells,
                          smoothing, sums)
    depth[nodes] = sums[0]
    wet = sums[0] > 0.0
    speed[nodes[wet]] = sums[1][wet] / sums[0][wet]
    concentration[nodes[wet]] = sums[2][wet] / sums[0][wet]
