"""Particles join the bed, and a dense flow meets the deposit it laid (docs/model.md Section 6).

:func:`settle_and_remove` lays the particles held at rest for the settle
time on the bed as loose deposit (:func:`spread_onto_bed`) and tallies those
that left through an outlet; :func:`deposit_met_by_flow` marks the nodes
whose deposit of this event a dense moving flow runs into, which the bed
gives back as particles (:func:`landlab_debris.solver.bed.take_back_deposit`).
Whether a body of flow is still enough to settle is decided before
(:func:`.bodies.restart_stirred_clocks`); the event's records are raised
apart (:func:`.records.raise_event_records`).
"""

import math

from numba import njit

from .bundles import DEPTH, REST_TIME, SOIL, VOLUME, VX, VY, X, Y
from .friction import concentration_of
from .integrate import HALTED, LEFT, MOVING, rest_speed_squared
from .kernel import wendland
from .terrain import INTERIOR, downhill_slope, node_of


@njit(cache=True)
def settle_and_remove(data, state, n, settle_time, bed, node_code, raster, spread_length, c_max,
                      suspended_below=0.0):
    """Remove the particles that left or came to rest; those at rest join the bed.

    One ordered pass over the particles ``data, state, n`` (:mod:`.bundles`).
    A particle that crossed an outlet is tallied as outflow. A particle held
    at rest for ``settle_time`` seconds joins the bed (``bed``, the
    :class:`.bundles.BedColumns`, updated in place) as loose deposit, spread
    over the interior nodes (``node_code``) under its kernel
    (:func:`spread_onto_bed`, smoothing length ``spread_length``), so that
    deposits are smooth and exactly conservative. The bed takes its soil with
    the water that the pores hold at ``c_max`` (a deposit is saturated soil,
    not a puddle): a particle wetter than that leaves the rest of its water
    as a water particle where it was, moving again, which runs on or ponds
    (water has no yield, so it never joins the bed this way). ``c_max`` 0
    lays every particle whole (the end of a run). A particle poorer in soil
    than ``suspended_below`` (muddy water, under the shear law) stays a
    particle: its soil settles at the law's rate
    (:func:`.erosion.settle_suspended`). The remaining particles
    are compacted to the front, keeping their order.

    Returns
    -------
    n_kept : int
    out_soil, out_water, deposited_soil, deposited_water : float
        Volumes (m3) that left through outlets and that joined the bed.
    """
    x0, y0, dx, nrows, ncols = raster
    keep = 0
    out_soil = 0.0
    out_water = 0.0
    dep_soil = 0.0
    dep_water = 0.0
    nq = data.shape[0]
    for i in range(n):
        st = state[i]
        if st == LEFT:
            out_soil += data[SOIL, i]
            out_water += data[VOLUME, i] - data[SOIL, i]
            continue
        if (st == HALTED and data[REST_TIME, i] >= settle_time
                and data[SOIL, i] >= suspended_below * data[VOLUME, i]):
            px = data[X, i]
            py = data[Y, i]
            node = node_of(px, py, x0, y0, dx, nrows, ncols)
            volume = data[VOLUME, i]
            soil = data[SOIL, i]
            # The bed takes the soil with the water its pores hold at c_max; a
            # particle wetter than that leaves the rest as water, which runs on.
            excess = volume - soil / c_max if c_max > 0.0 else 0.0
            sheds = excess > 1e-9 * volume
            if sheds:
                volume = soil / c_max
                data[VOLUME, i] = excess
                data[SOIL, i] = 0.0
                data[REST_TIME, i] = 0.0
            spread_onto_bed(px, py, node, volume, soil, bed, node_code, raster, spread_length)
            dep_soil += soil
            dep_water += volume - soil
            if sheds:
                if keep != i:
                    for q in range(nq):
                        data[q, keep] = data[q, i]
                state[keep] = MOVING
                keep += 1
            continue
        if keep != i:
            for q in range(nq):
                data[q, keep] = data[q, i]
            state[keep] = st
        keep += 1
    return keep, out_soil, out_water, dep_soil, dep_water


@njit(cache=True)
def spread_onto_bed(px, py, node, volume, soil, bed, node_code, raster, spread_length):
    """Lay ``volume`` m3 of deposit (``soil`` m3 of it soil) at ``(px, py)`` on the bed.

    It is spread over the interior nodes (``node_code``) under the particle's
    kernel, Wendland weights of smoothing length ``spread_length`` normalised
    to one, or laid whole on its own ``node`` where no interior node is under
    the kernel. Each node's thickness, surface, deposit and loose deposit
    rise by its share of the volume over the cell area, and the loose and
    the bed's soil and water take its share of each (``bed``, the
    :class:`.bundles.BedColumns`).
    """
    x0, y0, dx, nrows, ncols = raster
    thickness = bed.thickness
    elevation = bed.surface
    bed_soil = bed.soil
    bed_water = bed.water
    loose = bed.loose
    loose_soil = bed.loose_soil
    loose_water = bed.loose_water
    deposit = bed.deposit
    cell_area = dx * dx
    reach = int(math.ceil(2.0 * spread_length / dx))
    row = node // ncols
    col = node % ncols
    total = 0.0
    for r in range(max(row - reach, 0), min(row + reach + 1, nrows)):
        for c in range(max(col - reach, 0), min(col + reach + 1, ncols)):
            k = r * ncols + c
            if node_code[k] == INTERIOR:
                total += wendland(math.hypot(x0 + c * dx - px, y0 + r * dx - py),
                                  spread_length)
    for r in range(max(row - reach, 0), min(row + reach + 1, nrows)):
        for c in range(max(col - reach, 0), min(col + reach + 1, ncols)):
            k = r * ncols + c
            if total > 0.0:
                if node_code[k] != INTERIOR:
                    continue
                w = wendland(math.hypot(x0 + c * dx - px, y0 + r * dx - py),
                             spread_length) / total
                if w <= 0.0:
                    continue
            elif k == node:
                w = 1.0
            else:
                continue
            rise = w * volume / cell_area
            thickness[k] += rise
            elevation[k] += rise
            deposit[k] += rise
            loose[k] += rise
            loose_soil[k] += w * soil
            loose_water[k] += w * (volume - soil)
            bed_soil[k] += w * soil
            bed_water[k] += w * (volume - soil)


@njit(cache=True)
def deposit_met_by_flow(data, state, n, bed, nodes, raster, const, met):
    """Mark the nodes whose deposit of this event a dense moving flow runs into.

    A moving particle (faster than its rest speed, with a velocity head
    ``|v|**2 / 2g`` at least the deposit's thickness) at least as concentrated
    as the most the erosion law lets it carry on its node's slope
    (:func:`.entrainment.erode`'s equilibrium concentration: such a flow
    cannot take the deposit up by mixing) meets the deposit as a body, not
    as a bed to scour: the deposit laid in this event that is still loose
    at its node (``min(bed.deposit, bed.loose)``) is marked in ``met`` (1),
    to be taken back into the flow as particles
    (:func:`landlab_debris.solver.bed.take_back_deposit`), where the
    pressure field and the yield decide again whether it moves. The
    particles are ``data, state, n``; ``bed``, ``nodes``, ``raster`` and
    ``const`` the :class:`.bundles.BedColumns`,
    :class:`.bundles.NodeParameters`, :class:`.bundles.Raster` and
    :class:`.bundles.Constants`. Returns the number of nodes marked.
    """
    x0, y0, dx, nrows, ncols = raster
    deposit = bed.deposit
    loose = bed.loose
    elevation = bed.surface
    node_code = nodes.node_code
    icr_loose_at_node = nodes.icr_max
    c_max = const.c_max
    relation = const.relation
    delta = const.density_ratio
    grav_accel = const.grav_accel
    rest_froude = const.rest_froude
    marked = 0
    for i in range(n):
        if state[i] != MOVING or data[SOIL, i] <= 0.0:
            continue
        node = node_of(data[X, i], data[Y, i], x0, y0, dx, nrows, ncols)
        if node < 0 or node_code[node] != INTERIOR or met[node]:
            continue
        if min(deposit[node], loose[node]) <= 0.0:
            continue
        # it must be able to run up the deposit it meets: a velocity head
        # |v|**2 / 2g of at least its thickness (a flow creeping at the edge
        # of a resting body does not push the body's deposit)
        speed2 = data[VX, i] ** 2 + data[VY, i] ** 2
        if speed2 < 2.0 * grav_accel * min(deposit[node], loose[node]):
            continue
        if speed2 <= rest_speed_squared(data[DEPTH, i], grav_accel, rest_froude):
            continue
        slope = downhill_slope(node, elevation, node_code, dx, nrows, ncols)
        c_eq = concentration_of(slope, icr_loose_at_node[node], c_max, relation, delta)
        if data[SOIL, i] < c_eq * data[VOLUME, i]:
            continue  # a flow that can still load itself erodes the deposit instead
        met[node] = 1
        marked += 1
    return marked
