r"""Entrainment by the paper's mixing across the flow depth (docs/model.md Section 6a).

The bed (:mod:`landlab_debris.solver.bed`) is stable where it lies; a
moving particle of depth :math:`h` over an erodible bed takes up soil at

.. math::

    \frac{ds}{dt} = \frac{D}{h^2}\, V\, (c_{lim} - c), \qquad c < c_{lim},

i.e. a soil flux of :math:`(D/h)(c_{lim} - c)` per unit bed area under its
footprint :math:`V/h`, where D is the mixing coefficient (m2/s) and
:math:`c_{lim}` the most it can take up on the bed's slope :math:`S`:
Takahashi's equilibrium concentration :math:`c_{eq} = i_{cr}^{-1}(S)` of the
loose material, or less where the flow cannot set the bed moving. The top
layer of the bed, :math:`\delta` thick (``bed_layer_thickness``) at
concentration :math:`c_b`, gives way only if the flow mixed with it would be
diluted below :math:`c_{hold}`, the concentration whose critical slope (that
of the layer: ``bed_critical_slope`` for in-situ soil, ``critical_slope`` for
deposits) no longer holds it on the slope:

.. math::

    c_{lim} = \min\left(c_{eq},\;
    \frac{c_{hold} (h + \delta) - c_b \delta}{h}\right).

So a film much thinner than :math:`\delta` cannot erode a slope gentler than
the bed's critical slope, a deep flow erodes it towards :math:`c_{hold}`,
and a stronger bed loses less.
What it takes up brings the layer's free water with it and counts against the
same limit, so the eroded soil is bounded by the flow's own water; the bed
under it drops by the eroded thickness, and the particle's momentum is shared
with the material it picked up at rest. Nothing here depends on the particle
size, the nominal particle height or the node spacing.
"""

import math

from numba import njit

from .bundles import DEPTH, SOIL, VOLUME, VX, VY, X, Y
from .columns import take_from_column
from .friction import concentration_of
from .integrate import MOVING, rest_speed_squared
from .terrain import INTERIOR, downhill_slope, node_of


@njit(cache=True)
def uptake(deficit, excess, rate, dt):
    """Soil (m3) a particle takes up in ``dt`` towards its carrying limit.

    ``deficit`` is ``c_lim V - s`` (m3), ``excess`` is ``c_lim (1 + p) - 1``
    for material bringing ``p`` m3 of water per m3 of soil (negative when it
    is denser than ``c_lim``), ``rate`` is ``D/h**2`` (1/s). Exact solution of
    ``ds/dt = rate * (c_lim V - s)`` while ``V`` grows by ``(1 + p) ds``:
    the deficit decays as ``exp(-rate (-excess) t)``, so the uptake tends to
    the carrying capacity ``deficit / -excess`` and never passes it.

    Examples
    --------
    >>> round(uptake(0.6, -0.4, 1e9, 1.0), 12)   # a thin film: all it can carry
    1.5
    >>> round(uptake(0.6, 0.0, 0.01, 1.0), 12)   # no limit: linear in time
    0.006
    """
    a = -excess * rate * dt
    if abs(a) < 1e-9:
        return deficit * rate * dt
    return deficit * -math.expm1(-a) / -excess


@njit(cache=True)
def erode(data, state, n, dt, bed, nodes, raster, const):
    """Moving particles take up soil from the bed beneath them (module docstring).

    The particles are ``data, state, n`` (:mod:`.bundles`), ``bed`` the
    :class:`.bundles.BedColumns`, updated in place, ``nodes`` the
    :class:`.bundles.NodeParameters`, ``raster`` the :class:`.bundles.Raster`
    and ``const`` the :class:`.bundles.Constants` (D is ``const.diffusion``).

    Only a flow takes up its bed: a particle slower than ``rest_froude``
    times ``sqrt(g h)`` (still water in a hollow, or the water a deposit has
    just shed) does not, so that the same water cannot take up a deposit,
    lay it down at rest and take it up again without end.

    The slope that sets the carrying limit is the steepest descent from the
    particle's node: a hollow's floor cannot be carried out of it, so erosion
    cuts back scarps instead of digging pits. The layer exposed at the top of
    the column (loose deposit, then in-situ soil) is eroded, one at a time.

    Serial on purpose: several particles share one column.

    Returns
    -------
    entrained_soil, entrained_water : float
        Volumes (m3) taken from the bed.
    """
    x0, y0, dx, nrows, ncols = raster
    thickness = bed.thickness
    elevation = bed.surface
    bed_soil = bed.soil
    bed_water = bed.water
    loose = bed.loose
    loose_soil = bed.loose_soil
    loose_water = bed.loose_water
    cell_area = bed.cell_area
    node_code = nodes.node_code
    icr_loose_at_node = nodes.icr_max
    icr_bed_at_node = nodes.icr_bed
    diffusion = const.diffusion
    layer_thickness = const.bed_layer_thickness
    c_max = const.c_max
    relation = const.relation
    delta = const.density_ratio
    grav_accel = const.grav_accel
    rest_froude = const.rest_froude
    ent_soil = 0.0
    ent_water = 0.0
    for i in range(n):
        if state[i] != MOVING:
            continue
        node = node_of(data[X, i], data[Y, i], x0, y0, dx, nrows, ncols)
        if node < 0 or node_code[node] != INTERIOR or thickness[node] <= 0.0:
            continue
        h = data[DEPTH, i]
        volume = data[VOLUME, i]
        soil = data[SOIL, i]
        if h * h <= 0.0:
            continue  # no depth, or a film so thin that its rate D / h**2 overflows
        if data[VX, i] ** 2 + data[VY, i] ** 2 < rest_speed_squared(h, grav_accel, rest_froude):
            continue  # still water: only a flow takes up its bed
        slope = downhill_slope(node, elevation, node_code, dx, nrows, ncols)
        on_loose = loose[node] > 0.0
        if on_loose:
            strength = icr_loose_at_node[node]
            layer_soil = loose_soil[node]
            layer_water = loose_water[node]
            layer_volume = loose[node] * cell_area
        else:
            strength = icr_bed_at_node[node]
            layer_soil = bed_soil[node] - loose_soil[node]
            layer_water = bed_water[node] - loose_water[node]
            layer_volume = (thickness[node] - loose[node]) * cell_area
        if layer_soil <= 0.0:
            continue
        c_lim = concentration_of(slope, icr_loose_at_node[node], c_max, relation, delta)
        # The layer gives way only if the flow, mixed with the top layer of
        # the bed, would dilute it below the concentration that holds it on
        # the slope: a film much thinner than that layer cannot.
        c_layer = layer_soil / layer_volume
        c_hold = concentration_of(slope, strength, c_max, relation, delta)
        c_lim = min(c_lim, (c_hold * (h + layer_thickness) - c_layer * layer_thickness) / h)
        deficit = c_lim * volume - soil
        if deficit <= 1e-12 * soil:
            continue  # (a particle at c_lim to round-off, e.g. deposit taken back)
        water_per_soil = layer_water / layer_soil
        taken = uptake(deficit, c_lim * (1.0 + water_per_soil) - 1.0, diffusion / (h * h), dt)
        taken = min(taken, layer_soil)
        if taken <= 0.0:
            continue
        taken, water = take_from_column(node, taken, layer_soil, layer_water, layer_volume,
                                        on_loose, bed)
        # the picked-up material was at rest: momentum is shared
        grown = volume + taken + water
        data[VX, i] *= volume / grown
        data[VY, i] *= volume / grown
        data[VOLUME, i] = grown
        data[SOIL, i] = soil + taken
        ent_soil += taken
        ent_water += water
    return ent_soil, ent_water
