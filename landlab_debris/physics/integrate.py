r"""The time step: Eq. (1) integrated by symplectic Euler.

.. math::

    \frac{D\mathbf{v}}{Dt} = \mathbf{g}_h - \frac{1}{\rho}\nabla p
    - \frac{\boldsymbol{\tau}_b}{\rho h}

Per particle: driving acceleration (gravity along the bed surface plus
pressure), then the yield clamp and the implicit Manning term, then the new
position, then the walls and outlets (docs/model.md Section 9).

Particles move in horizontal coordinates; their depth ``h`` is the vertical
thickness of the flow. With the default slope projection (docs/model.md
Sections 2 and 6a) every term is what it is on the inclined bed, seen in the
horizontal plane. With :math:`G^{-1} = I - \nabla z_s \nabla z_s^T/(1 + |\nabla
z_s|^2)` (the inverse metric of the bed surface), :math:`\cos^2\phi = 1/(1 +
|\nabla z_s|^2)` and the speed along the bed :math:`|v_s| = \sqrt{|v|^2 +
(\nabla z_s \cdot v)^2}`:

- gravity: :math:`-g \cos^2\phi\, \nabla z_s`;
- pressure, from the normal load :math:`g\cos\phi` and the bed-normal depth
  :math:`h\cos\phi`: :math:`-g \cos^2\phi\, G^{-1} \nabla h`;
- Coulomb yield :math:`g \cos\phi\, i_{cr}` and Manning
  :math:`g n^2 |v_s|^2 / R_h^{1/3} (h \cos\phi)` along the bed, against the
  velocity; their horizontal parts are those magnitudes times
  :math:`|v|/|v_s|`.

So a block on a plane of angle :math:`\phi` accelerates horizontally at the
exact Coulomb value :math:`g\cos\phi(\sin\phi - \cos\phi\, i_{cr})`, and
a dam break on an incline spreads as Mangeney et al. (2000) found, with waves
at :math:`\sqrt{g\cos\phi\, h_n}` along the bed.
"""

import math

import numpy as np
from numba import njit, prange

from .bundles import AX, AY, DEPTH, REST_TIME, SOIL, VOLUME, VX, VY, X, Y
from .friction import basal_update, critical_slope_of
from .terrain import confine, downhill_slope, node_of, surface_gradient

#: Particle states written by :func:`advance`.
MOVING = 0
HALTED = 1  # held at rest by the yield term, or creeping under it
LEFT = 2  # crossed an outlet

#: Froude number below which a particle with a yield stress, on a node it
#: cannot slide away from, counts as at rest: it creeps far slower than its
#: own waves, as a deposit settling does, not a flow.
REST_FROUDE = 0.1


@njit(cache=True)
def rest_speed_squared(depth, grav_accel, rest_froude):
    """Square of the rest speed ``rest_froude sqrt(g h)`` (m2/s2) of a particle ``depth`` deep.

    Slower than it, a particle creeps (:func:`advance` may count it at rest)
    and takes up no bed (:func:`.entrainment.erode`).
    """
    return rest_froude * rest_froude * grav_accel * depth


@njit(parallel=True, cache=True)
def advance(data, state, n, dt, surface, nodes, raster, const, gravity_on, level_lakes=False):
    """Advance the first ``n`` particles by one step of length ``dt``.

    The particles are ``data, state, n`` (:mod:`.bundles`: positions,
    velocities and rest times are updated in place, from the pressure
    accelerations ``AX``, ``AY``); ``surface`` is the bed surface (m) per
    node, ``nodes`` the :class:`.bundles.NodeParameters` (node codes,
    Manning's n and i_cr at c_max are read), ``raster`` the
    :class:`.bundles.Raster` and ``const`` the :class:`.bundles.Constants`.

    ``state`` receives ``MOVING``, ``HALTED`` or ``LEFT`` for each particle.
    A particle with a yield stress is ``HALTED`` when the yield term holds it
    or when it creeps at a Froude number below ``const.rest_froude``
    (``|v| < rest_froude sqrt(g h)``) where the steepest descent from its node
    is no steeper than its ``i_cr`` and its pressure acceleration is below
    the yield deceleration; ``REST_TIME`` accumulates the time it has
    been so and is reset when it moves faster.
    ``gravity_on`` is False only while freshly seeded particles relax (pressure
    alone: no gravity, no yield, no Manning). With ``level_lakes`` and the
    slope projection, the projection's residual under a flat free surface is
    taken back (:func:`lake_lift`). Returns the number of particles that left
    through an outlet.
    """
    # One row a line: under parallel=True, numba 0.68 loses the writes into
    # arrays unpacked four or more at a time (``x, y, vx, vy = ...``), as it
    # does into the arrays of a namedtuple (seen with numba 0.68.1: physics/bundles.py).
    x = data[X]
    y = data[Y]
    vx = data[VX]
    vy = data[VY]
    volume = data[VOLUME]
    soil = data[SOIL]
    depth = data[DEPTH]
    ax_pressure = data[AX]
    ay_pressure = data[AY]
    rest_time = data[REST_TIME]
    x0, y0, dx, nrows, ncols = raster
    node_code, manning_at_node, icr_max_at_node = nodes.node_code, nodes.manning, nodes.icr_max
    grav_accel, c_max, relation, delta = (const.grav_accel, const.c_max, const.relation,
                                          const.density_ratio)
    yield_exponent = const.yield_exponent
    hydraulic_radius_is_depth = const.hydraulic_radius_is_depth
    particle_spacing, project_on_slope = const.particle_spacing, const.project_on_slope
    rest_froude = const.rest_froude
    n_left = 0
    for i in prange(n):
        px = x[i]
        py = y[i]
        node = node_of(px, py, x0, y0, dx, nrows, ncols)
        axi, ayi, gx, gy, cos2, pressure2 = driving_acceleration(
            px, py, ax_pressure[i], ay_pressure[i], surface, node_code, raster, const,
            gravity_on, level_lakes)
        ux = vx[i] + dt * axi
        uy = vy[i] + dt * ayi
        h = depth[i]
        cos_phi = math.sqrt(cos2)
        # speed along the bed over horizontal speed (>= 1)
        stretch = 1.0
        if project_on_slope and gravity_on:
            u2 = ux * ux + uy * uy
            if u2 > 0.0:
                rise = gx * ux + gy * uy
                stretch = math.sqrt(1.0 + rise * rise / u2)
        normal_depth = h * cos_phi
        rh = normal_depth if hydraulic_radius_is_depth else particle_spacing
        c = soil[i] / volume[i]
        yield_accel = 0.0
        icr = 0.0
        if gravity_on:
            icr = critical_slope_of(c, icr_max_at_node[node], c_max, relation, delta)
            yield_accel = grav_accel * (rh / normal_depth) * icr * cos_phi / stretch
        manning = manning_at_node[node] if gravity_on else 0.0
        ux, uy, halted = basal_update(
            ux, uy, dt, yield_accel, manning, grav_accel, normal_depth / stretch, rh,
            yield_exponent
        )
        nx = px + dt * ux
        ny = py + dt * uy
        nx, ny, ux, uy, left = confine(nx, ny, ux, uy, px, py, node_code, raster)
        speed2 = ux * ux + uy * uy
        rest_speed2 = rest_speed_squared(h, grav_accel, rest_froude)
        if left:
            state[i] = LEFT
            n_left += 1
        elif halted or (yield_accel > 0.0 and speed2 < rest_speed2
                        and pressure2 <= yield_accel * yield_accel
                        and downhill_slope(node, surface, node_code, dx, nrows, ncols) <= icr):
            # Held by the yield term, or creeping where neither the bed around
            # it nor the flow's own depth can push it away: a particle
            # rattling in a hollow of the bed (where the bilinear gradient
            # does not vanish) is as much at rest as one the clamp holds. One
            # sliding off a slope steeper than its i_cr, or at the front of a
            # pile still slumping, is not, however slow.
            state[i] = HALTED
            rest_time[i] += dt
        else:
            state[i] = MOVING
            if speed2 > rest_speed2:
                rest_time[i] = 0.0  # a real flow speed restarts the clock
        x[i] = nx
        y[i] = ny
        vx[i] = ux
        vy[i] = uy
    return n_left


@njit(cache=True, inline="always")
def driving_acceleration(px, py, ax, ay, surface, node_code, raster, const, gravity_on,
                         level_lakes):
    """What drives a particle at ``(px, py)`` with pressure acceleration ``(ax, ay)`` (m/s2).

    Gravity along the bed surface (``surface``, none into walls) and the
    pressure, both on the inclined bed with the slope projection
    (``const.project_on_slope``; module docstring), with :func:`lake_lift`
    where ``level_lakes``; pressure alone without ``gravity_on``. ``raster``
    and ``const`` are the :class:`.bundles.Raster` and
    :class:`.bundles.Constants`.

    Returns
    -------
    ax, ay : float
        The driving acceleration (m/s2).
    gx, gy : float
        The bed surface's gradient (zero without ``gravity_on``).
    cos2 : float
        The squared cosine of the bed's slope (1 without the projection).
    pressure2 : float
        The squared pressure acceleration on the bed (m2/s4).
    """
    x0, y0, dx, nrows, ncols = raster
    grav_accel, project_on_slope = const.grav_accel, const.project_on_slope
    axi = ax
    ayi = ay
    cos2 = 1.0
    gx = 0.0
    gy = 0.0
    if gravity_on:
        gx, gy = surface_gradient(px, py, surface, node_code, x0, y0, dx, nrows, ncols)
        if project_on_slope:
            g2 = gx * gx + gy * gy
            cos2 = 1.0 / (1.0 + g2)
            # pressure on the bed: G^-1 grad h, times the normal load's cos^2
            along = (gx * axi + gy * ayi) * cos2
            axi = cos2 * (axi - along * gx)
            ayi = cos2 * (ayi - along * gy)
    pressure2 = axi * axi + ayi * ayi
    if gravity_on:
        if project_on_slope and level_lakes:
            lift = lake_lift(ax, ay, gx, gy, grav_accel)
            axi += lift * gx
            ayi += lift * gy
        axi -= grav_accel * gx * cos2
        ayi -= grav_accel * gy * cos2
    return axi, ayi, gx, gy, cos2, pressure2


@njit(cache=True, inline="always")
def lake_lift(ax, ay, bx, by, grav_accel):
    """What a flat free surface needs beyond the projected form, over the bed's slope ``b``.

    Returns ``lift`` (m/s2 per unit slope): the acceleration ``lift * b`` is
    added to gravity and the projected pressure. That pair, gravity ``-g cos2
    b`` and pressure ``-g cos2 G^-1 grad h`` along the bed (docs/model.md
    Section 2), leaves a lake with a flat free surface (``grad h = -b``) the
    residual ``-g cos2 sin2 b`` (1.2e-3 m/s2 at 5 %, 0.07 at 20 %): its
    surface at rest would tilt. It is taken back in proportion to ``chi =
    max(1 - s, 0)**2``, with ``s = b . e / |b|**2`` the share of the bed's
    slope that the free surface ``e = b + grad h`` keeps along it (``grad h =
    -a / g`` from the pressure acceleration ``a``): a flat surface (``s = 0``)
    is exactly at rest, and a sheet parallel to its bed (the sliding block,
    ``s = 1``) or any surface at least as steep as its bed (the front of a dam
    break on an incline) keeps the projected form, to first order about
    ``s = 1``.

    Examples
    --------
    >>> g = 9.81
    >>> lift = lake_lift(g * 0.3, 0.0, 0.3, 0.0, g)   # a lake: grad h = -b
    >>> round(lift * 0.3, 6) == round(g * 0.3 / 1.09 * 0.09 / 1.09, 6)
    True
    >>> lake_lift(0.0, 0.0, 0.3, 0.0, g)   # a sheet parallel to the bed
    0.0
    """
    b2 = bx * bx + by * by
    if b2 == 0.0:
        return 0.0
    cos2 = 1.0 / (1.0 + b2)
    # b . e / |b|**2, e = b - a / g
    keep = max(1.0 - (bx * (bx - ax / grav_accel) + by * (by - ay / grav_accel)) / b2, 0.0)
    return grav_accel * cos2 * cos2 * b2 * keep * keep


#: Largest fraction of a grid cell a particle crosses in one step: every
#: node under its path is visited at least twice (its slope, bed and
#: maxima), and :func:`.terrain.confine` needs less than one cell.
ADVECTION_COURANT = 0.5


@njit(parallel=True, cache=True)
def stable_time_step(signal, vx, vy, n, smoothing_length, cell_size, courant_number):
    """The step (s) of the first ``n`` particles; inf with no particles.

    The smaller of two bounds:

    - the SPH bound ``C H / max_i s_i``, with ``s_i`` the signal speed of
      each particle (``sqrt(g h_i)`` plus the fastest relative speed of its
      neighbours, from :func:`.sph.depth_and_pressure`) and ``H`` the
      smallest smoothing length (half the kernel support): no wave and no
      pair crosses more than ``C`` of a smoothing length within a step.
      It does not depend on the speed of the flow as a whole: a flow sliding
      fast and unsheared has the step of one at rest;
    - the advection bound ``ADVECTION_COURANT dx / |v|_max``: no particle
      crosses more than half a grid cell of ``cell_size`` (m).
    """
    signal_max = 0.0
    v2_max = 0.0
    for i in prange(n):
        signal_max = max(signal_max, signal[i])
        v2_max = max(v2_max, vx[i] * vx[i] + vy[i] * vy[i])
    dt = np.inf
    if signal_max > 0.0:
        dt = courant_number * smoothing_length / signal_max
    if v2_max > 0.0:
        dt = min(dt, ADVECTION_COURANT * cell_size / math.sqrt(v2_max))
    return dt


@njit(parallel=True, cache=True)
def carry_depth(depth, depth_rate, depth_accel, n, dt):
    """Carry each depth over a step: ``h <- h exp(dt (dh/dt + dt d2h/dt2) / h)``.

    ``depth_rate`` is the SPH continuity rate of the summed depth at the
    velocities before the step, ``depth_accel`` its change with the
    velocities over the step (:func:`.sph.depth_and_pressure`): the particles
    move with the velocities after the step, so ``dh/dt + dt d2h/dt2`` is the
    rate of the move itself. The exponential form keeps the depth positive
    for any step and is exact for a uniform divergence. Used only to set the
    next smoothing lengths (``H = sqrt(2 V / h)``): taken from the depth
    before the move, they lag one step behind the flow, which feeds the
    motion back into the pressure and bounds the stable step; carried at
    the rate before the step, they lag by ``dt`` in the velocities, which
    let a lake at one particle per cell start to ripple after a minute at
    ``courant_number`` 0.3 (docs/model.md Section 9).

    Examples
    --------
    >>> import numpy as np
    >>> h = np.array([1.0, 0.5, 0.0])
    >>> carry_depth(h, np.array([0.1, -0.5, 1.0]), np.array([0.5, 0.0, 0.0]), 3, 0.2)
    >>> [round(float(v), 6) for v in h]
    [1.040811, 0.409365, 0.0]
    """
    for i in prange(n):
        h = depth[i]
        if h > 0.0:
            depth[i] = h * math.exp(dt * (depth_rate[i] + dt * depth_accel[i]) / h)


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


@njit(parallel=True, cache=True)
def subtract_layer_pressure(data, n, layer, node_code, raster, grav_accel):
    """Take the seeded layer's own pressure out of the pressure accelerations.

    ``layer`` is the thickness (m) the batch was seeded from, per node. Its
    pressure, ``-g grad(layer)`` (the bilinear gradient, none into walls), is
    physics that the flow must keep; what remains is the seeding noise that a
    relaxation removes. A uniform layer keeps all of its acceleration. The
    particles are ``data, n`` (:mod:`.bundles`: ``AX``, ``AY`` are updated),
    ``raster`` the :class:`.bundles.Raster`.
    """
    x = data[X]  # one row a line (see advance)
    y = data[Y]
    ax = data[AX]
    ay = data[AY]
    x0, y0, dx, nrows, ncols = raster
    for i in prange(n):
        gx, gy = surface_gradient(x[i], y[i], layer, node_code, x0, y0, dx, nrows, ncols)
        ax[i] += grav_accel * gx
        ay[i] += grav_accel * gy


@njit(cache=True)
def still_or_moving(soil, vx, vy, n, still_speed):
    """Whether any of the first ``n`` particles carries soil or is water faster than
    ``still_speed`` (m/s)."""
    limit = still_speed * still_speed
    for i in range(n):
        if soil[i] > 0.0 or vx[i] * vx[i] + vy[i] * vy[i] > limit:
            return True
    return False
