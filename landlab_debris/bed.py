"""The bed on the grid: columns of static soil-water mixture, one per node.

The bed is stable where it lies (docs/model.md Section 5): it never moves by
itself, whatever the slope. Its thickness is the grid's ``soil__depth`` and
its top is ``topographic__elevation``. Beside them each node keeps the soil
volume of its whole column (the water volume is ``thickness * area - soil``)
and the soil volume of its top layer, which holds at most one particle volume
and is what a flow mixes with. A static bed costs no particles: material
becomes particles only when it is released or entrained, and particles that
stop join the column of their node as its new top layer.
"""

import numpy as np
from numba import njit

from .particles import DEPTH, REST_TIME, SOIL, VOLUME, VX, VY, X, Y
from .physics.friction import concentration_of, critical_slope_of
from .physics.integrate import HALTED, LEFT
from .physics.mixing import exchange_volume
from .terrain import downhill_slope, node_of, surface_gradient


#: Concentrations closer than this are the same (round-off of soil / volume).
SAME_CONCENTRATION = 1e-12


class Bed:
    """Soil and water bookkeeping of the bed columns.

    Parameters
    ----------
    thickness : ndarray
        The grid's ``soil__depth`` (m), updated in place.
    cell_area : float
        Plan area of a node's cell (m2).
    max_concentration : float
        Concentration of in-situ soil and of soil added from outside.
    layer_volume : float
        Volume of the top layer (m3): one nominal particle volume.
    """

    def __init__(self, thickness, cell_area, max_concentration, layer_volume):
        self.cell_area = float(cell_area)
        self.max_concentration = float(max_concentration)
        self.layer_volume = float(layer_volume)
        self.soil = max_concentration * thickness * cell_area
        self.top_soil = np.zeros_like(self.soil)
        self.reset_top_layer(np.arange(thickness.size), thickness)
        self.last_thickness = thickness.copy()

    def concentration(self, nodes, thickness):
        """Mean soil concentration of the columns at ``nodes``."""
        volume = thickness[nodes] * self.cell_area
        safe = np.where(volume > 0.0, volume, 1.0)
        return np.where(volume > 0.0, self.soil[nodes] / safe, self.max_concentration)

    def reset_top_layer(self, nodes, thickness):
        """Make the top layer at ``nodes`` as rich in soil as the column."""
        top = np.minimum(self.layer_volume, thickness[nodes] * self.cell_area)
        self.top_soil[nodes] = self.concentration(nodes, thickness) * top

    def soil_volume(self):
        """Soil in the bed (m3)."""
        return float(self.soil.sum())

    def water_volume(self, thickness):
        """Water in the bed (m3)."""
        return float(thickness.sum() * self.cell_area - self.soil.sum())

    def take(self, nodes, depth, thickness, elevation):
        """Remove ``depth`` (m) of bed at ``nodes``; return its soil volumes (m3).

        The removed layer has the column's mean concentration, so that no soil
        is created or lost whatever the column holds.
        """
        soil = self.concentration(nodes, thickness) * depth * self.cell_area
        soil = np.minimum(soil, self.soil[nodes])
        self.soil[nodes] -= soil
        thickness[nodes] -= depth
        elevation[nodes] -= depth
        self.reset_top_layer(nodes, thickness)
        return soil

    def absorb_external_change(self, thickness):
        """Account for changes another component made to the bed since our last write.

        Gains are taken as soil at ``max_concentration`` (regolith); losses
        remove the column's mean concentration. Returns the soil and water
        volumes added (negative for a loss).
        """
        change = thickness - self.last_thickness
        changed = np.flatnonzero(change)
        if changed.size == 0:
            return 0.0, 0.0
        d = change[changed]
        c_old = self.concentration(changed, self.last_thickness)
        c = np.where(d > 0.0, self.max_concentration, c_old)
        soil = c * d * self.cell_area
        soil = np.maximum(soil, -self.soil[changed])
        self.soil[changed] += soil
        self.reset_top_layer(changed, thickness)
        total = float(d.sum() * self.cell_area)
        return float(soil.sum()), total - float(soil.sum())

    def remember(self, thickness):
        """Store the thickness we wrote, to detect outside changes next time."""
        self.last_thickness[:] = thickness


@njit(cache=True)
def _top_volume(thickness, cell_area, layer_volume):
    return min(layer_volume, thickness * cell_area)


@njit(cache=True)
def exchange_and_entrain(
    data,
    n,
    dt,
    rate,
    thickness,
    elevation,
    bed_soil,
    top_soil,
    erosion,
    cell_area,
    layer_volume,
    icr_max_at_node,
    c_max,
    relation,
    delta,
    node_code,
    x0,
    y0,
    dx,
    nrows,
    ncols,
    new_particles,
):
    """Mix each particle with its node's top layer, and mobilise what gives way.

    Each particle swaps equal volumes of mixture with the top layer of the
    column beneath it (:func:`.physics.mixing.exchange_volume`): soil moves
    into the water-rich flow, water into the bed, until the particle reaches
    the equilibrium concentration ``i_cr^-1(slope)`` of the bed gradient under
    it (a saturated flow takes up no more soil; a richer one still gives soil
    to a poorer bed). A top layer whose soil the
    flow has just diluted, and whose critical slope ``i_cr(c_top)`` no longer
    holds it on the steepest descent from its node, leaves the bed as a new
    particle (entrainment). The descent
    slope, not the local gradient, is what holds a layer: a hollow's floor
    cannot slide out of it, so erosion cuts back scarps instead of digging
    pits. The new particle takes
    the mirror position of the mobilising particle in the node's cell and
    shares its momentum. Bedrock (zero thickness) neither mixes nor erodes.

    Serial on purpose: several particles share one top layer. When
    ``new_particles`` is full, the remaining layers stay for the next step.

    Returns
    -------
    n_new : int
        Rows written to ``new_particles`` (x, y, vx, vy, volume, soil).
    entrained_soil, entrained_water : float
        Volumes (m3) that left the bed as new particles.
    """
    n_new = 0
    ent_soil = 0.0
    ent_water = 0.0
    for i in range(n):
        px = data[X, i]
        py = data[Y, i]
        node = node_of(px, py, x0, y0, dx, nrows, ncols)
        if node < 0 or thickness[node] <= 0.0:
            continue
        v_top = _top_volume(thickness[node], cell_area, layer_volume)
        volume = data[VOLUME, i]
        c_top = top_soil[node] / v_top
        c_i = data[SOIL, i] / volume
        if abs(c_top - c_i) <= SAME_CONCENTRATION:
            # equal up to round-off: nothing to exchange, and a layer that
            # was not diluted is not entrained
            continue
        q = exchange_volume(volume, v_top, rate, dt)
        moved = q * (c_top - c_i)  # soil from the bed into the particle
        if moved > 0.0:
            # A flow takes up soil only until it is saturated: past the
            # concentration whose i_cr equals the slope under it, it could
            # no longer move (Takahashi's equilibrium concentration).
            gx, gy = surface_gradient(px, py, elevation, node_code, x0, y0, dx, nrows, ncols)
            c_eq = concentration_of(np.sqrt(gx * gx + gy * gy), icr_max_at_node[node], c_max,
                                    relation, delta)
            moved = min(moved, max(c_eq * volume - data[SOIL, i], 0.0))
        data[SOIL, i] += moved
        top_soil[node] -= moved
        bed_soil[node] -= moved
        if moved <= 0.0 or n_new == new_particles.shape[1]:
            continue
        slope = downhill_slope(node, elevation, node_code, dx, nrows, ncols)
        c_top = top_soil[node] / v_top
        if critical_slope_of(c_top, icr_max_at_node[node], c_max, relation, delta) >= slope:
            continue
        # the top layer gives way
        soil = top_soil[node]
        node_x = x0 + (node % ncols) * dx
        node_y = y0 + (node // ncols) * dx
        nx = 2.0 * node_x - px
        ny = 2.0 * node_y - py
        if abs(nx - px) + abs(ny - py) < 1e-6 * dx:
            nx += 0.25 * dx
        share = volume / (volume + v_top)
        vx = data[VX, i] * share
        vy = data[VY, i] * share
        data[VX, i] = vx
        data[VY, i] = vy
        new_particles[0, n_new] = nx
        new_particles[1, n_new] = ny
        new_particles[2, n_new] = vx
        new_particles[3, n_new] = vy
        new_particles[4, n_new] = v_top
        new_particles[5, n_new] = soil
        n_new += 1
        ent_soil += soil
        ent_water += v_top - soil
        whole_column = v_top >= thickness[node] * cell_area
        if whole_column:
            erosion[node] += thickness[node]
            elevation[node] -= thickness[node]
            thickness[node] = 0.0
            bed_soil[node] = 0.0
            top_soil[node] = 0.0
            continue
        drop = v_top / cell_area
        erosion[node] += drop
        elevation[node] -= drop
        thickness[node] -= drop
        bed_soil[node] = max(bed_soil[node] - soil, 0.0)
        column = thickness[node] * cell_area
        top_soil[node] = bed_soil[node] / column * _top_volume(thickness[node], cell_area,
                                                                layer_volume)
    return n_new, ent_soil, ent_water


@njit(cache=True)
def settle_and_remove(
    data,
    state,
    n,
    settle_time,
    thickness,
    elevation,
    bed_soil,
    top_soil,
    deposit,
    max_depth,
    max_speed,
    max_flux,
    arrival,
    arrival_depth,
    time,
    cell_area,
    layer_volume,
    x0,
    y0,
    dx,
    nrows,
    ncols,
):
    """Raise the node maxima, then remove the particles that left or came to rest.

    One ordered pass. The maxima of depth, speed and momentum flux
    (depth * speed**2) at each node take those of the particles in its cell,
    and a node whose ``arrival`` is still NaN takes ``time`` (the end of this
    sub-step, in event time) once a particle in its cell is at least
    ``arrival_depth`` deep.

    A particle that crossed an outlet is tallied as outflow. A particle held at
    rest by the yield term for ``settle_time`` seconds joins the bed column of
    its node: the column thickens by its volume over the cell area, its soil
    joins the column's, and it becomes the column's top layer (topped up from
    the old top layer if it is smaller than one layer). The remaining
    particles are compacted to the front, keeping their order.

    Returns
    -------
    n_kept : int
    out_soil, out_water, deposited_soil, deposited_water : float
        Volumes (m3) that left through outlets and that joined the bed.
    """
    keep = 0
    out_soil = 0.0
    out_water = 0.0
    dep_soil = 0.0
    dep_water = 0.0
    nq = data.shape[0]
    for i in range(n):
        node = node_of(data[X, i], data[Y, i], x0, y0, dx, nrows, ncols)
        if node >= 0:
            speed = np.sqrt(data[VX, i] ** 2 + data[VY, i] ** 2)
            max_depth[node] = max(max_depth[node], data[DEPTH, i])
            max_speed[node] = max(max_speed[node], speed)
            max_flux[node] = max(max_flux[node], data[DEPTH, i] * speed * speed)
            if np.isnan(arrival[node]) and data[DEPTH, i] >= arrival_depth:
                arrival[node] = time
        st = state[i]
        if st == LEFT:
            out_soil += data[SOIL, i]
            out_water += data[VOLUME, i] - data[SOIL, i]
            continue
        if st == HALTED and data[REST_TIME, i] >= settle_time:
            volume = data[VOLUME, i]
            soil = data[SOIL, i]
            old_top = _top_volume(thickness[node], cell_area, layer_volume)
            c_old = top_soil[node] / old_top if old_top > 0.0 else 0.0
            rise = volume / cell_area
            thickness[node] += rise
            elevation[node] += rise
            deposit[node] += rise
            bed_soil[node] += soil
            new_top = _top_volume(thickness[node], cell_area, layer_volume)
            if volume >= new_top:
                top_soil[node] = soil * new_top / volume
            else:
                top_soil[node] = soil + c_old * (new_top - volume)
            dep_soil += soil
            dep_water += volume - soil
            continue
        if keep != i:
            for q in range(nq):
                data[q, keep] = data[q, i]
            state[keep] = st
        keep += 1
    return keep, out_soil, out_water, dep_soil, dep_water
