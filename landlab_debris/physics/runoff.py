r"""Runoff on the grid: the local inertial shallow-water scheme of the sheet (docs/model.md Section 8).

Thin runoff over hillslopes is most of a storm's water, and particles carry
it badly: a film a centimetre deep is a handful of particles per cell whose
depth the kernel reads from their spacing, so its speed, its arrival at the
channels and its rest follow the particle size. On the grid it is a depth
per node, :math:`h`, and a discharge per unit width on each face between two
nodes, :math:`q` (m2/s), advanced by the local inertial form of the shallow-
water equations (Bates et al. 2010), the scheme of Landlab's ``OverlandFlow``
with its weighting :math:`\theta = 1`:

.. math::

    q^{t+\Delta t} = \frac{q^t - g\, h_f\, \Delta t\, \partial_x \eta}
                          {1 + g\, \Delta t\, n^2 |q^t| / h_f^{7/3}},
    \qquad
    h^{t+\Delta t} = h^t - \Delta t\, \nabla\cdot q ,

on the raster's faces, with :math:`\eta = z + h` the water surface,
:math:`h_f = \max(\eta_a, \eta_b) - \max(z_a, z_b)` the depth that can flow
across a face (Bates et al. 2010) and :math:`n` the mean of the two nodes'
Manning n. Friction is implicit, so a film on a steep slope relaxes to
Manning's velocity without the Froude cap that ``OverlandFlow`` needs with
``steep_slopes``. Each step is :data:`STEP_FACTOR` of the time a wave at
:math:`\sqrt{g h_f} + |q|/h_f` takes to cross a cell. Where a node's
outflows over a step would take more water than it holds they are scaled
down to what it holds (a face's discharge is limited by its donor), so no
depth goes negative and the volume is conserved to round-off: what the
faces take from one node they give to the other. Water on an open boundary
node has left the grid: it is counted as outflow and the node is emptied;
faces to walls carry nothing.

The faces are stored as two flat arrays: ``flux_x`` for the faces between
node ``(row, col)`` and ``(row, col + 1)``, at ``row * (ncols - 1) + col``
(positive towards +x), and ``flux_y`` for the faces between ``(row, col)``
and ``(row + 1, col)``, at ``row * ncols + col`` (positive towards +y).

References
----------
Bates, P. D., Horritt, M. S., Fewtrell, T. J. (2010). A simple inertial
formulation of the shallow water equations for efficient two-dimensional
flood inundation modelling. Journal of Hydrology 387, 33-45.

de Almeida, G. A. M., Bates, P., Freer, J. E., Souvignet, M. (2012).
Improving the stability of a simple formulation of the shallow water
equations for 2-D flood modeling. Water Resources Research 48, W05528.
"""

import math

import numpy as np
from numba import njit, prange

from .lanes import cube_root
from .terrain import OUTLET, WALL

#: Fraction of the time the fastest signal takes to cross a cell that one step
#: lasts. A raining plane at Froude 1 with 10 m cells pulses by +-50 % at 0.5,
#: +-0.5 % at 0.25 and +-0.2 % at 0.2, and is steady to 1e-6 at 0.1: the
#: scheme's own limit, below the wave Courant limit of 0.7 that
#: ``OverlandFlow`` uses. On a steep plane (0.3, 10 m cells) the volume out at
#: the kinematic wave's equilibrium time is 1.001 / 0.979 / 0.970 / 0.968 of
#: the kinematic wave's at 0.2 / 0.1 / 0.05 / 0.025 (with 5 m cells 1.002 /
#: 0.981 / 0.980 / 0.978): at 0.1 it is within 1 % of the step's limit.
STEP_FACTOR = 0.1
#: Depth (m) that can flow across a face below which the face is dry.
DRY_DEPTH = 1e-9
#: Longest step (s), for a sheet that is nearly still.
LONGEST_STEP = 5.0


@njit(cache=True, inline="always")
def _face(q, depth_a, depth_b, bed_a, bed_b, manning, dx, dt, grav_accel):
    """New discharge (m2/s) across a face from node a to node b."""
    surface_a = bed_a + depth_a
    surface_b = bed_b + depth_b
    flowing = max(surface_a, surface_b) - max(bed_a, bed_b)
    if flowing <= DRY_DEPTH:
        return 0.0
    gradient = (surface_b - surface_a) / dx
    # flowing ** (7/3), without pow
    drag = grav_accel * dt * manning * manning * abs(q) / (flowing * flowing
                                                           * cube_root(flowing))
    return (q - grav_accel * flowing * dt * gradient) / (1.0 + drag)


@njit(cache=True, inline="always")
def _signal(depth_a, depth_b, bed_a, bed_b, q, grav_accel):
    """``sqrt(g h_f) + |q| / h_f`` across a face (m/s), 0 where it is dry."""
    flowing = max(bed_a + depth_a, bed_b + depth_b) - max(bed_a, bed_b)
    if flowing <= DRY_DEPTH:
        return 0.0
    return math.sqrt(grav_accel * flowing) + abs(q) / flowing


@njit(parallel=True, cache=True)
def sheet_step(depth, bed, flux_x, flux_y, manning, node_code, raster, dt, grav_accel, limit):
    """Advance the sheet by one step of ``dt`` (s); returns the volume (m3) that left and
    the fastest signal speed (m/s) on the faces afterwards.

    ``depth`` (m per node), ``flux_x`` and ``flux_y`` (m2/s per face, module
    docstring) are updated in place; ``bed`` is the bed elevation (m) and
    ``manning`` Manning's n of each node, ``node_code`` its code
    (:mod:`.terrain`), ``raster`` the :class:`.bundles.Raster`, ``limit`` a
    work array of one value per node. Each loop runs over the rows in
    parallel and gathers what it writes from the faces or nodes around it,
    so the result does not depend on the threads.

    Examples
    --------
    Water 0.1 m deep on the middle node of a flat row of three, between two
    open ends: it flows out both ways, and what left plus what is left is
    what was there.

    >>> import numpy as np
    >>> from landlab_debris.physics.bundles import Raster
    >>> depth, bed = np.array([0.0, 0.1, 0.0]), np.zeros(3)
    >>> fx, fy, code = np.zeros(2), np.zeros(0), np.array([1, 0, 1], dtype=np.int8)
    >>> out, speed = sheet_step(depth, bed, fx, fy, np.full(3, 0.05), code,
    ...                         Raster(0.0, 0.0, 1.0, 1, 3), 0.1, 9.81, np.zeros(3))
    >>> bool(fx[0] < 0.0 < fx[1]), round(float(out + depth.sum()), 12)
    (True, 0.1)
    """
    dx = raster.dx
    nrows = raster.nrows
    ncols = raster.ncols
    # the faces' new discharges, from the depths at the start of the step
    for row in prange(nrows):
        for col in range(ncols - 1):
            a = row * ncols + col
            f = row * (ncols - 1) + col
            if node_code[a] == WALL or node_code[a + 1] == WALL:
                flux_x[f] = 0.0
            else:
                flux_x[f] = _face(flux_x[f], depth[a], depth[a + 1], bed[a], bed[a + 1],
                                  0.5 * (manning[a] + manning[a + 1]), dx, dt, grav_accel)
        if row < nrows - 1:
            for col in range(ncols):
                a = row * ncols + col
                b = a + ncols
                if node_code[a] == WALL or node_code[b] == WALL:
                    flux_y[a] = 0.0
                else:
                    flux_y[a] = _face(flux_y[a], depth[a], depth[b], bed[a], bed[b],
                                      0.5 * (manning[a] + manning[b]), dx, dt, grav_accel)
    _limit_to_what_nodes_hold(depth, flux_x, flux_y, nrows, ncols, dt / dx, limit)
    return _apply_fluxes(depth, bed, flux_x, flux_y, node_code, raster, dt, grav_accel)


@njit(parallel=True, cache=True)
def _limit_to_what_nodes_hold(depth, flux_x, flux_y, nrows, ncols, dt_over_dx, limit):
    """Scale each face's discharge so that no node gives more than it holds in a step."""
    for row in prange(nrows):
        for col in range(ncols):
            k = row * ncols + col
            given = 0.0  # the depth the node would give through its four faces
            if col > 0:
                given += max(-flux_x[row * (ncols - 1) + col - 1], 0.0)
            if col < ncols - 1:
                given += max(flux_x[row * (ncols - 1) + col], 0.0)
            if row > 0:
                given += max(-flux_y[k - ncols], 0.0)
            if row < nrows - 1:
                given += max(flux_y[k], 0.0)
            given *= dt_over_dx
            limit[k] = depth[k] / given if given > depth[k] else 1.0
    for row in prange(nrows):
        for col in range(ncols - 1):
            a = row * ncols + col
            f = row * (ncols - 1) + col
            flux_x[f] *= limit[a if flux_x[f] > 0.0 else a + 1]
        if row < nrows - 1:
            for col in range(ncols):
                a = row * ncols + col
                flux_y[a] *= limit[a if flux_y[a] > 0.0 else a + ncols]


@njit(parallel=True, cache=True)
def _apply_fluxes(depth, bed, flux_x, flux_y, node_code, raster, dt, grav_accel):
    """The depths after the faces' discharges; the open nodes' water leaves. Returns the
    volume that left (m3) and the fastest signal speed (m/s) on the faces."""
    dx = raster.dx
    nrows = raster.nrows
    ncols = raster.ncols
    step = dt / dx
    left_in_row = np.zeros(nrows)
    for row in prange(nrows):
        for col in range(ncols):
            k = row * ncols + col
            change = 0.0
            if col > 0:
                change += flux_x[row * (ncols - 1) + col - 1]
            if col < ncols - 1:
                change -= flux_x[row * (ncols - 1) + col]
            if row > 0:
                change += flux_y[k - ncols]
            if row < nrows - 1:
                change -= flux_y[k]
            h = depth[k] + change * step
            if h < 0.0:
                h = 0.0  # round-off of a node the limiter emptied
            if node_code[k] == OUTLET:
                left_in_row[row] += h
                h = 0.0
            elif node_code[k] == WALL:
                h = 0.0
            depth[k] = h
    fastest = _fastest_signal(depth, bed, flux_x, flux_y, nrows, ncols, grav_accel)
    left = 0.0
    for row in range(nrows):
        left += left_in_row[row]
    return left * dx * dx, fastest


@njit(parallel=True, cache=True)
def _fastest_signal(depth, bed, flux_x, flux_y, nrows, ncols, grav_accel):
    """Largest ``sqrt(g h_f) + |q| / h_f`` over the faces (m/s)."""
    in_row = np.zeros(nrows)
    for row in prange(nrows):
        fastest = 0.0
        for col in range(ncols - 1):
            a = row * ncols + col
            fastest = max(fastest, _signal(depth[a], depth[a + 1], bed[a], bed[a + 1],
                                           flux_x[row * (ncols - 1) + col], grav_accel))
        if row < nrows - 1:
            for col in range(ncols):
                a = row * ncols + col
                fastest = max(fastest, _signal(depth[a], depth[a + ncols], bed[a],
                                               bed[a + ncols], flux_y[a], grav_accel))
        in_row[row] = fastest
    return in_row.max()


@njit(cache=True)
def route_sheet(depth, bed, flux_x, flux_y, manning, node_code, raster, duration, scheme,
                limit):
    """Advance the sheet by ``duration`` (s); returns the volume (m3) that left and the
    number of steps.

    ``scheme`` is ``(grav_accel, step_factor)``: each step lasts
    ``step_factor`` (:data:`STEP_FACTOR`) of the time the fastest signal
    takes to cross a cell. The other arguments are those of
    :func:`sheet_step`. The first step's speed is read from the sheet as it
    is.

    Examples
    --------
    A 1 cm sheet on a 10 % plane of five nodes, open at its foot, drains.

    >>> import numpy as np
    >>> from landlab_debris.physics.bundles import Raster
    >>> depth, bed = np.array([0.0, 0.01, 0.01, 0.01, 0.0]), 0.1 * np.arange(5.0)
    >>> code = np.array([1, 0, 0, 0, 2], dtype=np.int8)   # outlet, 3 interior, wall
    >>> out, steps = route_sheet(depth, bed, np.zeros(4), np.zeros(0), np.full(5, 0.05),
    ...                          code, Raster(0.0, 0.0, 1.0, 1, 5), 60.0, (9.81, STEP_FACTOR),
    ...                          np.zeros(5))
    >>> round(float(out + depth.sum()), 12), bool(out > 0.02)
    (0.03, True)
    """
    grav_accel, step_factor = scheme
    dx = raster.dx
    speed = _fastest_signal(depth, bed, flux_x, flux_y, raster.nrows, raster.ncols,
                            grav_accel)
    elapsed = 0.0
    left = 0.0
    steps = 0
    while elapsed < duration:
        dt = LONGEST_STEP if speed <= 0.0 else min(LONGEST_STEP, step_factor * dx / speed)
        dt = min(dt, duration - elapsed)
        out, speed = sheet_step(depth, bed, flux_x, flux_y, manning, node_code, raster, dt,
                                grav_accel, limit)
        left += out
        elapsed += dt
        steps += 1
    return left, steps


@njit(cache=True)
def node_discharge(flux_x, flux_y, nodes, raster):
    """Discharge per unit width (m2/s) at ``nodes``, x and y: the mean of each node's two
    faces along that axis (a face off the raster counts as 0).

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_debris.physics.bundles import Raster
    >>> qx, qy = node_discharge(np.array([0.2, 0.4]), np.zeros(0), np.array([1]),
    ...                         Raster(0.0, 0.0, 1.0, 1, 3))
    >>> round(float(qx[0]), 12), float(qy[0])
    (0.3, 0.0)
    """
    ncols = raster.ncols
    nrows = raster.nrows
    qx = np.zeros(nodes.size)
    qy = np.zeros(nodes.size)
    for i in range(nodes.size):
        row = nodes[i] // ncols
        col = nodes[i] - row * ncols
        west = flux_x[row * (ncols - 1) + col - 1] if col > 0 else 0.0
        east = flux_x[row * (ncols - 1) + col] if col < ncols - 1 else 0.0
        south = flux_y[(row - 1) * ncols + col] if row > 0 else 0.0
        north = flux_y[row * ncols + col] if row < nrows - 1 else 0.0
        qx[i] = 0.5 * (west + east)
        qy[i] = 0.5 * (south + north)
    return qx, qy


__all__ = ["route_sheet", "sheet_step", "node_discharge", "STEP_FACTOR", "DRY_DEPTH"]
