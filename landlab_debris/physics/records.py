"""The event's records at the nodes: the largest depth, speed and flux, and the arrival.

Raised from the particles once a sub-step (:func:`raise_event_records`), at
the positions after the move, before any particle settles or is removed; the
component turns them into its ``debris_flow__max_*`` and arrival fields.
"""

import numpy as np
from numba import njit

from .bundles import DEPTH, VX, VY, X, Y
from .terrain import node_of


@njit(cache=True)
def raise_event_records(data, n, records, arrival_depth, time, raster):
    """Raise the node maxima of the first ``n`` particles; mark the nodes they reach.

    The maxima of depth, speed and momentum flux (depth * speed**2) at each
    node (``records``, the :class:`.bundles.EventRecords`, raised in place)
    take those of the particles in its cell (``data``, :mod:`.bundles`), and
    a node whose ``arrival`` is still NaN takes ``time`` (the end of this
    sub-step, in event time) once a particle in its cell is at least
    ``arrival_depth`` (m) deep. ``raster`` is the :class:`.bundles.Raster`.
    """
    x0, y0, dx, nrows, ncols = raster
    max_depth = records.max_depth
    max_speed = records.max_speed
    max_flux = records.max_flux
    arrival = records.arrival
    for i in range(n):
        node = node_of(data[X, i], data[Y, i], x0, y0, dx, nrows, ncols)
        if node >= 0:
            speed = np.sqrt(data[VX, i] ** 2 + data[VY, i] ** 2)
            max_depth[node] = max(max_depth[node], data[DEPTH, i])
            max_speed[node] = max(max_speed[node], speed)
            max_flux[node] = max(max_flux[node], data[DEPTH, i] * speed * speed)
            if np.isnan(arrival[node]) and data[DEPTH, i] >= arrival_depth:
                arrival[node] = time
