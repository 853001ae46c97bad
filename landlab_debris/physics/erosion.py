r"""Erosion and deposition driven by the flow's basal shear (docs/model.md Section 6b).

The flow's basal shear stress is that of its own resistance terms, Eq. (3) as
the move applies it along the bed (:mod:`.friction`, :mod:`.integrate`):

.. math::

    \tau_b = \rho g \left(R_h \cos\phi\, i_{cr}(c)\, |v_s|^m
    + \frac{n^2 |v_s|^2}{R_h^{1/3}}\right),
    \qquad \rho = \rho_w (1 + \Delta c),

with :math:`|v_s|` the speed along the bed and :math:`\cos\phi` the bed's
slope. The bed holds against a critical shear stress of the Mohr-Coulomb form
(as in OpenLISEM; the pore pressure as in Iverson et al. 2011):

.. math::

    \tau_c = \tau_0 + \left((1 - \lambda)\, c\, h_n + c_{max}\,\delta\right)
    \Delta \rho_w g \cos\phi\; i_{bed},

where :math:`\tau_0` is the bed's strength under no load (cohesion, roots,
a vegetated surface), :math:`c h_n` the grains of the flow (bed-normal depth
:math:`h_n`) whose submerged weight loads the bed, :math:`\lambda` the part
of that load the bed's pore water carries when the flow overrides it (a
saturated bed takes it in its pore pressure, the flume beds of Reid et al.
2011; a dry one not at all), :math:`\delta` the bed's top layer of grains,
whose own weight holds it whatever the flow, and :math:`i_{bed}` its
friction (a critical slope). The bed is lowered at

.. math::

    E = \varepsilon\, u_* \left(1 - \frac{\tau_c}{\tau_b}\right), \qquad
    u_* = \sqrt{\tau_b / \rho}, \qquad \tau_b > \tau_c,

towards the concentration the flow can carry and keep moving on the bed's
slope :math:`S` (over the flow's reach :math:`2H`, :func:`descent_over`),
that of a steady uniform flow,
:math:`c_{eq} = i_{cr}^{-1}(S - \tau_t/\rho g h_n)` with :math:`\tau_t`
its turbulent (Manning) shear (:func:`.shear_rates.equilibrium_concentration`:
Takahashi's :math:`i_{cr}^{-1}(S)` less the slope its drag spends, so that a
flow at capacity is not held by its yield). Bed material, taken up at its own
concentration with its free pore water, counts against it, so a flow at
:math:`c_{max}` takes up a saturated bed without bound and a dry one not at
all. A flow richer than :math:`c_{eq}` whose turbulent shear (the Manning
term) is below half of what moves the grains of a deposit (Krone's band,
where neither happens) lays saturated soil down at a bed rise of
:math:`w (c - c_{eq})/c_{max}`, with the settling speed
:math:`w = \varepsilon \sqrt{\tau_{c,dep}/\rho}`, at most down to
:math:`c_{eq}`; muddy water held at rest by its yield lays its soil at the
same rate (:func:`settle_suspended`), and debris that comes to rest joins
the bed as before.
Everything is in kinematic units (stresses over :math:`\rho_w`, m2/s2), so
the water density never enters.
"""

import math

import numpy as np
from numba import njit

from .bundles import DEPTH, REST_TIME, SOIL, VOLUME, VX, VY, X, Y
from .columns import take_from_column
from .friction import critical_slope_of
from .integrate import HALTED, MOVING, rest_speed_squared
from .shear_rates import (basal_shear_parts, capacity, critical_shear_stress,
                          equilibrium_concentration, erosion_rate, soil_laid)
from .terrain import INTERIOR, WALL, downhill_slope, node_of, surface_gradient

#: ``erosion_law`` codes.
MIXING = 0  # the paper's constant-D exchange across the flow depth (:func:`.entrainment.erode`)
SHEAR = 1  # this module

#: A particle that would keep less than this fraction of its volume after
#: laying soil down lays all of it: it is set at rest to join the bed.
WHOLE_DEPOSIT = 1e-3
#: Deposition only below this fraction of the stress that moves a deposit's
#: grains (Krone 1962: a band of shear with neither erosion nor deposition).
DEPOSITION_SHEAR = 0.5
#: Concentration above c_eq from which a flow lays soil down: a flow at
#: c_max on a slope steeper than its critical slope (c_eq = c_max) differs
#: from it by round-off.
EQUILIBRIUM_TOLERANCE = 1e-9
#: Rest time given to such a particle, so that the settling that follows the
#: exchange in the same sub-step lays it (any settle time is shorter).
LAID_NOW = 1e30


#: Rows of the per-node work array of :func:`exchange`.
NODE_ROWS = 9
_AREA, _SOIL, _VOLUME, _SHEAR, _DEPTH, _SPEED2, _COS, _SHARE, _FLUID = range(NODE_ROWS)


def node_work(number_of_nodes):
    """The zeroed per-node work array of :func:`exchange` (it leaves it zeroed)."""
    return np.zeros((number_of_nodes, NODE_ROWS))  # a node's sums in one cache line


@njit(cache=True)
def exchange(data, state, n, dt, bed, nodes, raster, const, work, node_of_particle):
    """The flow over each node erodes its bed, or lays soil on it (module docstring).

    The moving particles over an interior node are one column of flow
    (:func:`gather_columns`). Where the column carries more than c_eq of the
    bed's descent from the node over the flow's reach ``2 H``
    (:func:`descent_over`), less the slope its turbulent drag spends
    (:func:`.shear_rates.equilibrium_concentration`), and its
    turbulent shear is below :data:`DEPOSITION_SHEAR` of what moves a
    deposit's grains, it lays saturated soil (at ``c_max``) there at the rate
    of :func:`.shear_rates.deposition_rate`, at most down to c_eq; where it carries no
    more, if it moves faster than ``rest_froude`` times ``sqrt(g h)`` and its
    shear stress exceeds the critical shear stress of the layer exposed there
    (loose deposit: no strength, saturated, ``critical_slope``; in-situ soil:
    the node's strength, ``bed_saturation``, ``bed_critical_slope``), it
    takes up the bed at the rate of :func:`erosion_rate` over its footprint,
    within its :func:`capacity` (:func:`exchange_at_nodes`). One exchange per
    node and step: particles of different concentrations over one node do not
    lay down and take up the same soil (they are one flow). Each particle
    gives in proportion to its soil, or takes in proportion to its footprint
    (:func:`share_with_particles`).

    It takes the particles ``data, state, n`` and the bundles (:mod:`.bundles`)
    of the bed columns (updated in place), node parameters, raster and
    constants; ``work`` is the zeroed array of :func:`node_work` (left
    zeroed), ``node_of_particle`` an integer work vector of at least ``n``.

    Returns
    -------
    entrained_soil, entrained_water, deposited_soil, deposited_water : float
        Volumes (m3) taken from the bed and laid on it.
    """
    gather_columns(data, state, n, bed, nodes, raster, const, work, node_of_particle)
    ent_soil, ent_water = exchange_at_nodes(n, dt, bed, nodes, raster, const, work,
                                            node_of_particle)
    dep_soil, dep_water = share_with_particles(data, state, n, bed, const, work,
                                               node_of_particle)
    # leave the work array zeroed
    for i in range(n):
        node = node_of_particle[i]
        if node >= 0:
            for q in range(NODE_ROWS):
                work[node, q] = 0.0
    return ent_soil, ent_water, dep_soil, dep_water


@njit(cache=True)
def gather_columns(data, state, n, bed, nodes, raster, const, work, node_of_particle):
    """Step 1 of :func:`exchange`: the column of flow over each interior node.

    Sums into ``work`` (:func:`node_work`) each node's footprint ``A`` (the
    sum of the particles' ``V/h``), soil, volume and the footprint-weighted
    sums of their basal shear stress, turbulent shear, bed-normal depth,
    squared speed and slope cosine; writes each moving particle's node in
    ``node_of_particle`` (-1 for a particle in no column).
    """
    x0, y0, dx, nrows, ncols = raster
    x, y, vx, vy, volume, soil, depth = (data[X], data[Y], data[VX], data[VY], data[VOLUME],
                                         data[SOIL], data[DEPTH])
    surface = bed.surface
    node_code, manning_at_node, icr_loose_at_node = nodes.node_code, nodes.manning, nodes.icr_max
    c_max, relation, density_ratio = const.c_max, const.relation, const.density_ratio
    grav_accel, yield_exponent = const.grav_accel, const.yield_exponent
    hydraulic_radius_is_depth, particle_spacing, project_on_slope = (
        const.hydraulic_radius_is_depth, const.particle_spacing, const.project_on_slope)
    for i in range(n):
        node_of_particle[i] = -1
        if state[i] != MOVING:
            continue
        node = node_of(x[i], y[i], x0, y0, dx, nrows, ncols)
        if node < 0 or node_code[node] != INTERIOR:
            continue
        h = depth[i]
        v = volume[i]
        if h <= 0.0 or v <= 0.0:
            continue
        c = soil[i] / v
        u2 = vx[i] * vx[i] + vy[i] * vy[i]
        gx, gy = surface_gradient(x[i], y[i], surface, node_code, x0, y0, dx, nrows, ncols)
        cos2 = 1.0
        stretch2 = 1.0
        if project_on_slope:
            cos2 = 1.0 / (1.0 + gx * gx + gy * gy)
            if u2 > 0.0:
                rise = gx * vx[i] + gy * vy[i]
                stretch2 = 1.0 + rise * rise / u2
        cos_phi = math.sqrt(cos2)
        normal_depth = h * cos_phi
        rh = normal_depth if hydraulic_radius_is_depth else particle_spacing
        icr = critical_slope_of(c, icr_loose_at_node[node], c_max, relation, density_ratio)
        # the turbulent (Manning) part apart: what keeps grains off the bed
        coulomb, turbulent = basal_shear_parts(c, icr, manning_at_node[node],
                                               math.sqrt(u2 * stretch2), rh, cos_phi,
                                               density_ratio, grav_accel, yield_exponent)
        shear = coulomb + turbulent
        a = v / h
        node_of_particle[i] = node
        work[node, _AREA] += a
        work[node, _SOIL] += soil[i]
        work[node, _VOLUME] += v
        work[node, _SHEAR] += a * shear
        work[node, _FLUID] += a * turbulent
        work[node, _DEPTH] += a * normal_depth
        work[node, _SPEED2] += a * u2
        work[node, _COS] += a * cos_phi


@njit(cache=True)
def exchange_at_nodes(n, dt, bed, nodes, raster, const, work, node_of_particle):
    """Step 2 of :func:`exchange`: one exchange per node, the first time one of its particles comes.

    Sets ``work[node, _SHARE]``: > 0 the fraction of its soil each particle
    lays down, < 0 minus the soil each takes up per m2 of footprint
    (``work[node, _SOIL]`` is then the water per soil taken), NaN nothing.
    Returns the soil and water (m3) taken from the bed.
    """
    dx, nrows, ncols = raster.dx, raster.nrows, raster.ncols
    surface, thickness, bed_soil, bed_water = bed.surface, bed.thickness, bed.soil, bed.water
    loose, loose_soil, loose_water, cell_area = (bed.loose, bed.loose_soil, bed.loose_water,
                                                 bed.cell_area)
    node_code, icr_loose_at_node, icr_bed_at_node, strength_at_node = (
        nodes.node_code, nodes.icr_max, nodes.icr_bed, nodes.strength)
    saturation, layer_thickness = const.bed_saturation, const.bed_layer_thickness
    coefficient, c_max, relation = const.erosion_coefficient, const.c_max, const.relation
    density_ratio, grav_accel, rest_froude = (const.density_ratio, const.grav_accel,
                                              const.rest_froude)
    ent_soil = 0.0
    ent_water = 0.0
    for i in range(n):
        node = node_of_particle[i]
        if node < 0 or work[node, _SHARE] != 0.0:
            continue
        area = work[node, _AREA]
        s = work[node, _SOIL]
        v = work[node, _VOLUME]
        c = s / v
        shear = work[node, _SHEAR] / area
        normal_depth = work[node, _DEPTH] / area
        cos_phi = work[node, _COS] / area
        density = 1.0 + density_ratio * c
        slope = descent_over(node, surface, node_code, dx, nrows, ncols,
                             2.0 * const.smoothing_length)  # over the flow's reach
        # what it can carry and keep moving (Takahashi's c_eq less its drag)
        c_eq = equilibrium_concentration(slope, work[node, _FLUID] / area, normal_depth, density,
                                         grav_accel, icr_loose_at_node[node], c_max, relation,
                                         density_ratio)
        work[node, _SHARE] = math.nan
        if c > c_eq + EQUILIBRIUM_TOLERANCE and c_eq < c_max:
            # richer than the slope can carry: where its shear cannot hold
            # the grains (move those of a deposit), it lays saturated soil
            # down; where it can, it carries them on
            hold = critical_shear_stress(0.0, c, normal_depth, cos_phi, icr_loose_at_node[node],
                                         1.0, layer_thickness, c_max, density_ratio, grav_accel)
            if work[node, _FLUID] / area >= DEPOSITION_SHEAR * hold:
                continue
            laid = soil_laid(s, v, c_eq, hold, coefficient, dt, area, c_max, density_ratio)
            if laid > 0.0:
                work[node, _SHARE] = laid / s
            continue
        if thickness[node] <= 0.0:
            continue
        if work[node, _SPEED2] / area < rest_speed_squared(normal_depth / cos_phi, grav_accel,
                                                           rest_froude):
            continue  # still water: only a flow takes up its bed
        on_loose = loose[node] > 0.0
        if on_loose:
            layer_soil = loose_soil[node]
            layer_water = loose_water[node]
            layer_volume = loose[node] * cell_area
            critical = critical_shear_stress(0.0, c, normal_depth, cos_phi,
                                             icr_loose_at_node[node], 1.0, layer_thickness, c_max,
                                             density_ratio, grav_accel)
        else:
            layer_soil = bed_soil[node] - loose_soil[node]
            layer_water = bed_water[node] - loose_water[node]
            layer_volume = (thickness[node] - loose[node]) * cell_area
            critical = critical_shear_stress(strength_at_node[node], c, normal_depth, cos_phi,
                                             icr_bed_at_node[node], saturation, layer_thickness,
                                             c_max, density_ratio, grav_accel)
        if layer_soil <= 0.0 or layer_volume <= 0.0:
            continue
        rate = erosion_rate(shear, critical, density, coefficient)
        if rate <= 0.0:
            continue
        water_per_soil = layer_water / layer_soil
        taken = rate * dt * area * layer_soil / layer_volume
        taken = min(taken, capacity(s, v, c_eq, water_per_soil), layer_soil)
        if taken <= 0.0:
            continue
        taken, water = take_from_column(node, taken, layer_soil, layer_water, layer_volume,
                                        on_loose, bed)
        ent_soil += taken
        ent_water += water
        work[node, _SHARE] = -taken / area
        work[node, _SOIL] = water / taken  # water per soil of what was taken
    return ent_soil, ent_water


@njit(cache=True)
def share_with_particles(data, state, n, bed, const, work, node_of_particle):
    """Step 3 of :func:`exchange`: each particle's part of its node's exchange.

    A particle over a node that lays soil down gives its share of its soil,
    with the water of the deposit's pores, to the bed's loose deposit (or is
    set at rest to join the bed whole, if little of it would be left); one
    over a node that takes up its bed grows by its share, its momentum
    shared with what it took at rest (laid-down material leaves at the
    particle's velocity). Returns the soil and water (m3) laid on the bed.
    """
    vx, vy, volume, soil, depth, rest_time = (data[VX], data[VY], data[VOLUME], data[SOIL],
                                              data[DEPTH], data[REST_TIME])
    c_max = const.c_max
    dep_soil = 0.0
    dep_water = 0.0
    for i in range(n):
        node = node_of_particle[i]
        if node < 0:
            continue
        share = work[node, _SHARE]
        v = volume[i]
        s = soil[i]
        if share > 0.0:
            laid = share * s
            water = min(laid * (1.0 / c_max - 1.0), v - s)
            if v - laid - water < WHOLE_DEPOSIT * v:
                # what is left joins the bed in this sub-step (settling follows)
                state[i] = HALTED
                rest_time[i] = LAID_NOW
                continue
            lay_on_bed(node, laid, water, bed)
            volume[i] = v - laid - water
            soil[i] = s - laid
            dep_soil += laid
            dep_water += water
        elif share < 0.0:
            taken = -share * v / depth[i]
            water = taken * work[node, _SOIL]
            grown = v + taken + water
            vx[i] *= v / grown
            vy[i] *= v / grown
            volume[i] = grown
            soil[i] = s + taken
    return dep_soil, dep_water


@njit(cache=True)
def lay_on_bed(node, soil, water, bed):
    """Lay ``soil`` and ``water`` (m3) on the loose deposit of ``node`` (``bed`` updated)."""
    thickness, surface, deposit, loose = bed.thickness, bed.surface, bed.deposit, bed.loose
    loose_soil, loose_water, bed_soil, bed_water = (bed.loose_soil, bed.loose_water, bed.soil,
                                                    bed.water)
    rise_by = (soil + water) / bed.cell_area
    thickness[node] += rise_by
    surface[node] += rise_by
    deposit[node] += rise_by
    loose[node] += rise_by
    loose_soil[node] += soil
    loose_water[node] += water
    bed_soil[node] += soil
    bed_water[node] += water


@njit(cache=True)
def settle_suspended(data, state, n, dt, bed, nodes, raster, const, below):
    """Muddy water at rest lays its soil down by the law's deposition rate, not at once.

    A particle ``HALTED`` (held by the yield of its soil, in a pool or at
    the slow edge of a flow) whose concentration is below ``below`` (it is
    muddy water, not debris) lays saturated soil on the loose deposit of
    its node at the rate of :func:`.shear_rates.soil_laid`, towards the
    c_eq of the node's steepest descent (still: no drag), over its
    footprint ``V/h``, with the water of the deposit's pores; the rest of
    its water stays in it. It settles as the moving flow's surplus does
    (:func:`exchange_at_nodes`): over ``h / w``, not in one settle time, so
    that water pausing in a pool does not drop a load that the next
    surge takes up again (issue 23). Returns the soil and water (m3) laid.
    """
    x0, y0, dx, nrows, ncols = raster
    x, y, volume, soil, depth = data[X], data[Y], data[VOLUME], data[SOIL], data[DEPTH]
    surface, node_code = bed.surface, nodes.node_code
    c_max, density_ratio, grav_accel = const.c_max, const.density_ratio, const.grav_accel
    dep_soil = 0.0
    dep_water = 0.0
    for i in range(n):
        v = volume[i]
        s = soil[i]
        h = depth[i]
        if state[i] != HALTED or s <= 0.0 or v <= 0.0 or h <= 0.0 or s >= below * v:
            continue
        node = node_of(x[i], y[i], x0, y0, dx, nrows, ncols)
        if node < 0 or node_code[node] != INTERIOR:
            continue
        gx, gy = surface_gradient(x[i], y[i], surface, node_code, x0, y0, dx, nrows, ncols)
        cos_phi = 1.0 / math.sqrt(1.0 + gx * gx + gy * gy) if const.project_on_slope else 1.0
        c = s / v
        icr_loose = nodes.icr_max[node]
        slope = downhill_slope(node, surface, node_code, dx, nrows, ncols)
        c_eq = equilibrium_concentration(slope, 0.0, h * cos_phi, 1.0 + density_ratio * c,
                                         grav_accel, icr_loose, c_max, const.relation,
                                         density_ratio)
        hold = critical_shear_stress(0.0, c, h * cos_phi, cos_phi, icr_loose, 1.0,
                                     const.bed_layer_thickness, c_max, density_ratio, grav_accel)
        laid = soil_laid(s, v, c_eq, hold, const.erosion_coefficient, dt, v / h, c_max,
                         density_ratio)
        if laid <= 0.0:
            continue
        water = min(laid * (1.0 / c_max - 1.0), v - s)
        lay_on_bed(node, laid, water, bed)
        volume[i] = v - laid - water
        soil[i] = s - laid
        dep_soil += laid
        dep_water += water
    return dep_soil, dep_water


@njit(cache=True)
def descent_over(node, surface, node_code, dx, nrows, ncols, length):
    """Steepest descent from ``node`` over ``length`` (m): the slope a flow of that reach feels.

    The descent to the nodes ``k = max(1, round(length / dx))`` away in the
    eight directions (>= 0; walls and nodes off the raster skipped, and
    :func:`.terrain.downhill_slope` where none is left). The flow's depth and
    pressure are kernel means over its reach ``2 H``: it resolves the bed no
    finer than that, and carries what the bed's slope over it lets it carry.
    From node to node, a DEM of whole-metre steps alternates between flats
    (no descent: a flow lays its load down) and risers (twice the mean
    descent: it takes it up again), issue 23's churn on hugo_site.

    Examples
    --------
    >>> import numpy as np
    >>> z = np.array([3.0, 3.0, 2.0, 2.0, 1.0])      # steps of 1 m every 2 nodes
    >>> code = np.zeros(5, dtype=np.int8)
    >>> descent_over(1, z, code, 1.0, 1, 5, 1.0), descent_over(1, z, code, 1.0, 1, 5, 2.0)
    (1.0, 0.5)
    >>> descent_over(0, z, code, 1.0, 1, 5, 1.0), descent_over(0, z, code, 1.0, 1, 5, 2.0)
    (0.0, 0.5)
    """
    k = max(1, int(round(length / dx)))
    row = node // ncols
    col = node % ncols
    z = surface[node]
    steepest = -1.0
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            if dr == 0 and dc == 0:
                continue
            r = row + k * dr
            c = col + k * dc
            if r < 0 or r >= nrows or c < 0 or c >= ncols:
                continue
            other = r * ncols + c
            if node_code[other] == WALL:
                continue
            distance = k * dx * math.sqrt(dr * dr + dc * dc)
            steepest = max(steepest, (z - surface[other]) / distance)
    if steepest < 0.0:
        return downhill_slope(node, surface, node_code, dx, nrows, ncols)
    return steepest
