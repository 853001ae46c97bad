"""The bed on the grid: columns of static soil-water mixture, one per node.

The bed is stable where it lies (MODEL.md Section 5): it never moves by
itself, whatever the slope. Its thickness is the grid's ``soil__depth`` and
its top is ``topographic__elevation``; beside them each node keeps the soil
volume of its column, so that the water volume is ``thickness * area - soil``
and both are conserved exactly. A static bed costs no particles: material
becomes particles only when it is released or entrained, and particles that
stop join the column of their node.
"""

import numpy as np
from numba import njit

from .particles import REST_TIME, SOIL, VOLUME, X, Y
from .physics.integrate import HALTED, LEFT
from .terrain import node_of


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
    """

    def __init__(self, thickness, cell_area, max_concentration):
        self.cell_area = float(cell_area)
        self.max_concentration = float(max_concentration)
        self.soil = max_concentration * thickness * cell_area
        self.last_thickness = thickness.copy()

    def concentration(self, nodes, thickness):
        """Mean soil concentration of the columns at ``nodes``."""
        volume = thickness[nodes] * self.cell_area
        safe = np.where(volume > 0.0, volume, 1.0)
        return np.where(volume > 0.0, self.soil[nodes] / safe, self.max_concentration)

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
        old = self.last_thickness[changed] * self.cell_area
        safe = np.where(old > 0.0, old, 1.0)
        c_old = np.where(old > 0.0, self.soil[changed] / safe, self.max_concentration)
        c = np.where(d > 0.0, self.max_concentration, c_old)
        soil = c * d * self.cell_area
        soil = np.maximum(soil, -self.soil[changed])
        self.soil[changed] += soil
        total = float(d.sum() * self.cell_area)
        return float(soil.sum()), total - float(soil.sum())

    def remember(self, thickness):
        """Store the thickness we wrote, to detect outside changes next time."""
        self.last_thickness[:] = thickness


@njit(cache=True)
def settle_and_remove(
    data,
    state,
    n,
    settle_time,
    thickness,
    elevation,
    bed_soil,
    deposit,
    cell_area,
    x0,
    y0,
    dx,
    nrows,
    ncols,
):
    """Remove the particles that left or came to rest, in one ordered pass.

    A particle that crossed an outlet is tallied as outflow. A particle held at
    rest by the yield term for ``settle_time`` seconds joins the bed column of
    its node: the column thickens by its volume over the cell area, and its
    soil joins the column's soil. The remaining particles are compacted to the
    front, keeping their order.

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
        st = state[i]
        if st == LEFT:
            out_soil += data[SOIL, i]
            out_water += data[VOLUME, i] - data[SOIL, i]
            continue
        if st == HALTED and data[REST_TIME, i] >= settle_time:
            node = node_of(data[X, i], data[Y, i], x0, y0, dx, nrows, ncols)
            rise = data[VOLUME, i] / cell_area
            thickness[node] += rise
            elevation[node] += rise
            deposit[node] += rise
            bed_soil[node] += data[SOIL, i]
            dep_soil += data[SOIL, i]
            dep_water += data[VOLUME, i] - data[SOIL, i]
            continue
        if keep != i:
            for q in range(nq):
                data[q, keep] = data[q, i]
            state[keep] = st
        keep += 1
    return keep, out_soil, out_water, dep_soil, dep_water
