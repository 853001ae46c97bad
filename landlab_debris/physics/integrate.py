r"""The time step: Eq. (1) integrated by symplectic Euler.

.. math::

    \frac{D\mathbf{v}}{Dt} = \mathbf{g}_h - \frac{1}{\rho}\nabla p
    - \frac{\boldsymbol{\tau}_b}{\rho h}

Per particle: driving acceleration (gravity along the bed surface plus
pressure), then the yield clamp and the implicit Manning term, then the new
position, then the walls and outlets (docs/model.md Section 9).

Gravity along the terrain is :math:`-g \nabla z_s`. With the default slope
projection both gravity and the yield term are multiplied by
:math:`\cos^2\phi = 1/(1 + |\nabla z_s|^2)`, so that a block on a plane of
angle :math:`\phi` accelerates horizontally at the exact Coulomb value
:math:`g\cos\phi(\sin\phi - \cos\phi\, i_{cr})` (docs/model.md Section 2).
"""

import math

import numpy as np
from numba import njit, prange

from ..terrain import confine, downhill_slope, node_of, surface_gradient
from .friction import basal_update, critical_slope_of

#: Particle states written by :func:`advance`.
MOVING = 0
HALTED = 1  # held at rest by the yield term, or creeping under it
LEFT = 2  # crossed an outlet


@njit(parallel=True, cache=True)
def advance(
    x,
    y,
    vx,
    vy,
    volume,
    soil,
    depth,
    ax_pressure,
    ay_pressure,
    rest_time,
    state,
    n,
    dt,
    surface,
    node_code,
    manning_at_node,
    icr_max_at_node,
    x0,
    y0,
    dx,
    nrows,
    ncols,
    grav_accel,
    c_max,
    relation,
    delta,
    yield_exponent,
    hydraulic_radius_is_depth,
    particle_spacing,
    project_on_slope,
    gravity_on,
    reset_speed,
):
    """Advance the first ``n`` particles by one step of length ``dt``.

    ``state`` receives ``MOVING``, ``HALTED`` or ``LEFT`` for each particle.
    A particle with a yield stress is ``HALTED`` when the yield term holds it
    or when it creeps slower than ``reset_speed`` (m/s) where the steepest
    descent from its node is no steeper than its ``i_cr``;
    ``rest_time`` accumulates the time it has been so and is reset when it
    moves faster than ``reset_speed``.
    ``gravity_on`` is False only while freshly seeded particles relax (pressure
    alone: no gravity, no yield, no Manning). Returns the number of particles that left
    through an outlet.
    """
    n_left = 0
    for i in prange(n):
        px = x[i]
        py = y[i]
        node = node_of(px, py, x0, y0, dx, nrows, ncols)
        axi = ax_pressure[i]
        ayi = ay_pressure[i]
        projection = 1.0
        if gravity_on:
            gx, gy = surface_gradient(px, py, surface, node_code, x0, y0, dx, nrows, ncols)
            if project_on_slope:
                projection = 1.0 / (1.0 + gx * gx + gy * gy)
            axi -= grav_accel * gx * projection
            ayi -= grav_accel * gy * projection
        ux = vx[i] + dt * axi
        uy = vy[i] + dt * ayi
        h = depth[i]
        rh = h if hydraulic_radius_is_depth else particle_spacing
        c = soil[i] / volume[i]
        yield_accel = 0.0
        icr = 0.0
        if gravity_on:
            icr = critical_slope_of(c, icr_max_at_node[node], c_max, relation, delta)
            yield_accel = grav_accel * (rh / h) * icr * projection
        manning = manning_at_node[node] if gravity_on else 0.0
        ux, uy, halted = basal_update(
            ux, uy, dt, yield_accel, manning, grav_accel, h, rh, yield_exponent
        )
        nx = px + dt * ux
        ny = py + dt * uy
        nx, ny, ux, uy, left = confine(nx, ny, ux, uy, px, py, node_code, x0, y0, dx, nrows, ncols)
        speed2 = ux * ux + uy * uy
        if left:
            state[i] = LEFT
            n_left += 1
        elif halted or (yield_accel > 0.0 and speed2 < reset_speed * reset_speed
                        and downhill_slope(node, surface, node_code, dx, nrows, ncols) <= icr):
            # Held by the yield term, or creeping where the bed around it
            # cannot let it slide away: a particle rattling in a hollow of the
            # bed (where the bilinear gradient does not vanish) is as much at
            # rest as one the clamp holds. One sliding off a slope steeper
            # than its i_cr is not, however slow.
            state[i] = HALTED
            rest_time[i] += dt
        else:
            state[i] = MOVING
            if speed2 > reset_speed * reset_speed:
                rest_time[i] = 0.0  # a real flow speed restarts the clock
        x[i] = nx
        y[i] = ny
        vx[i] = ux
        vy[i] = uy
    return n_left


@njit(parallel=True, cache=True)
def stable_time_step(vx, vy, depth, n, grav_accel, particle_spacing, courant_number):
    """CFL bound ``C d0 / (sqrt(g h_max) + |v|_max)`` (s); inf with no particles."""
    h_max = 0.0
    v2_max = 0.0
    for i in prange(n):
        h_max = max(h_max, depth[i])
        v2_max = max(v2_max, vx[i] * vx[i] + vy[i] * vy[i])
    signal = math.sqrt(grav_accel * h_max) + math.sqrt(v2_max)
    if signal <= 0.0:
        return np.inf
    return courant_number * particle_spacing / signal


@njit(cache=True)
def fire_turn(vx, vy, ax, ay, n, alpha):
    """The FIRE velocity update used to relax a seeded packing.

    If the power ``P = sum(a . v)`` is positive, turn every velocity towards
    its force, ``v <- (1 - alpha) v + alpha |v| a/|a|`` with global norms;
    otherwise stop every particle. Returns whether P <= 0 (an uphill step) and
    the largest acceleration magnitude.
    """
    power = 0.0
    v2 = 0.0
    a2 = 0.0
    a_max2 = 0.0
    for i in range(n):
        power += ax[i] * vx[i] + ay[i] * vy[i]
        v2 += vx[i] * vx[i] + vy[i] * vy[i]
        ai2 = ax[i] * ax[i] + ay[i] * ay[i]
        a2 += ai2
        a_max2 = max(a_max2, ai2)
    uphill = power <= 0.0 and v2 > 0.0
    if uphill:
        for i in range(n):
            vx[i] = 0.0
            vy[i] = 0.0
    elif a2 > 0.0:
        scale = alpha * math.sqrt(v2 / a2)
        for i in range(n):
            vx[i] = (1.0 - alpha) * vx[i] + scale * ax[i]
            vy[i] = (1.0 - alpha) * vy[i] + scale * ay[i]
    return uphill, math.sqrt(a_max2)
