"""The sheet: runoff carried on the grid until it gathers, meets loose soil or erodes.

With ``runoff_model="grid"`` the rain that runs off does not wait on its
cell: it is a sheet of water on the nodes that flows over the grid
(:mod:`landlab_debris.physics.runoff`, the local inertial scheme of
Landlab's ``OverlandFlow``), drains through the open boundaries and ponds in
pits, and it becomes particles (is *handed over*) only where the particle
method is needed (docs/model.md Section 8):

- on a node the particles already wet, it joins them, with its volume and
  its momentum;
- on a node whose sheet has gathered ``handover_depth``, if one is given
  (by default none: a pond is not a flow, and particles hold a pond at rest
  less well than the grid does);
- on a node of loose deposit, or where its shear would erode the bed
  (:func:`erodes`), once the node holds the hold-back depth
  (``rain_particle_depth``), so that a trickle does not seed specks.

A node's sheet becomes particles whole, with the velocity of its discharge,
so that volume and momentum are exact at the hand-over; particles never go
back to the sheet. The sheet is advanced at the rain's times (every
:data:`.rain.RAIN_INTERVAL` of event time), by its own steps, so that it
does not depend on the length of the calls either.
"""

import numpy as np

from ..physics.runoff import STEP_FACTOR, node_discharge, route_sheet
from ..physics.terrain import INTERIOR, descent_at_nodes


class Sheet:
    """Runoff on the grid: a depth per node (shared with :class:`.rain.Rain`) and a discharge
    per face.

    Parameters
    ----------
    depth : ndarray
        The depth of runoff on each node (m): :class:`.rain.Rain`'s pending
        depth, updated in place.
    shape : tuple of int
        Rows and columns of nodes.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_debris.physics.bundles import Raster
    >>> depth = np.array([0.0, 0.01, 0.01, 0.01, 0.0])
    >>> sheet = Sheet(depth, (1, 5))
    >>> code = np.array([1, 0, 0, 0, 2], dtype=np.int8)     # outlet, interior, wall
    >>> _ = sheet.route(60.0, 0.1 * np.arange(5.0), np.full(5, 0.05), code,
    ...             Raster(0.0, 0.0, 1.0, 1, 5), 9.81)
    >>> round(float(sheet.outflow + depth.sum()), 12)       # m3 on 1 m2 cells
    0.03
    """

    def __init__(self, depth, shape):
        nrows, ncols = shape
        self.depth = depth
        self.flux_x = np.zeros(nrows * (ncols - 1))
        self.flux_y = np.zeros((nrows - 1) * ncols)
        self._limit = np.zeros(nrows * ncols)
        self._descent = np.zeros(nrows * ncols)
        #: fraction of a cell's crossing time that one step of the sheet lasts
        self.step_factor = STEP_FACTOR
        self.time = 0.0  # s: the sheet has been routed until then
        self.dry = not depth.any()  # whether it held no water at the end of its last routing
        self.outflow = 0.0  # m3 that left through open boundaries
        self.outflow_rate = 0.0  # m3/s over the last routing
        self.steps = 0

    def route(self, until, bed, manning, node_code, raster, grav_accel):
        """Advance the sheet from :attr:`time` to ``until`` (s) over the bed elevation
        ``bed`` (m); returns the volume (m3) that left through the open boundaries."""
        if self.dry:
            # nothing flowed since the last routing: the water on it now (rain of
            # the last interval, a cumulative rainfall) starts from here
            self.time = max(self.time, until)
            self.dry = not self.depth.any()
            return 0.0
        duration = until - self.time
        if duration <= 0.0:
            return 0.0
        left, steps = route_sheet(self.depth, bed, self.flux_x, self.flux_y, manning,
                                  node_code, raster, float(duration),
                                  (float(grav_accel), float(self.step_factor)), self._limit)
        self.time = until
        self.dry = not self.depth.any()
        self.outflow += left
        self.outflow_rate = left / duration
        self.steps += steps
        return left

    def velocity_at(self, nodes, raster):
        """The sheet's velocity (m/s, x and y) at ``nodes``: discharge over depth."""
        qx, qy = node_discharge(self.flux_x, self.flux_y, nodes, raster)
        depth = self.depth[nodes]
        wet = depth > 0.0
        safe = np.where(wet, depth, 1.0)
        return np.where(wet, qx / safe, 0.0), np.where(wet, qy / safe, 0.0)

    def take(self, nodes):
        """The depth (m) at ``nodes``, now handed over: the sheet there is emptied."""
        taken = self.depth[nodes].copy()
        self.depth[nodes] = 0.0
        return taken

    def to_hand_over(self, node_code, handover_depth, hold_back, erodible):
        """Nodes whose sheet becomes particles now: at least ``handover_depth`` deep, or at
        least ``hold_back`` deep where ``erodible`` (a node mask) is true (``handover_depth``
        None: by depth alone never)."""
        depth = self.depth
        ready = (node_code == INTERIOR) & (depth > 0.0)
        gathered = False if handover_depth is None else depth >= handover_depth
        ready &= gathered | ((depth >= hold_back) & erodible)
        return np.flatnonzero(ready)

    def descent(self, surface, node_code, raster):
        """Steepest descent (:func:`.terrain.descent_at_nodes`) of the bed, per node."""
        descent_at_nodes(surface, node_code, raster.dx, raster.nrows, raster.ncols,
                         self._descent)
        return self._descent

    # -- saved state -------------------------------------------------------------
    def save_state(self):
        """The faces' discharges and the outflow so far (the depth is the rain's)."""
        return {"flux_x": self.flux_x.copy(), "flux_y": self.flux_y.copy(), "time": self.time,
                "dry": self.dry, "outflow": self.outflow, "outflow_rate": self.outflow_rate}

    def restore_state(self, state):
        """Set the faces and the outflow from a dict of :meth:`save_state`, checked first."""
        from .validate import require_state

        checked = require_state(state, "rain sheet",
                                {"flux_x": self.flux_x.shape, "flux_y": self.flux_y.shape},
                                numbers={"time": float, "dry": bool, "outflow": float,
                                         "outflow_rate": float})
        self.flux_x[:] = checked["flux_x"]
        self.flux_y[:] = checked["flux_y"]
        self.time = checked["time"]
        self.dry = checked["dry"]
        self.outflow = checked["outflow"]
        self.outflow_rate = checked["outflow_rate"]


def erodes(sheet_depth, speed, thickness, loose, descent, erosion):
    """Whether the sheet at each node would take up its bed (a node mask).

    ``erosion`` is a dict of the exchange: ``law`` ("shear" or "mixing"),
    and for the shear law ``critical`` (the clear-water critical shear
    stress over the water density per node, m2/s2), ``manning``,
    ``grav_accel`` and ``coefficient``; for the mixing law ``diffusion``,
    ``layer`` (the bed's top layer, m) and ``icr_bed`` (per node). Loose
    deposit is always erodible; the in-situ bed, where the law would erode
    it: under the shear law where the sheet's turbulent shear
    ``g n^2 u^2 / h^(1/3)`` exceeds the bed's critical shear stress; under
    the mixing law where a layer of the sheet's depth ``h`` can dilute the
    top layer ``delta`` below the concentration that holds it on its
    descent ``S``: ``h > delta (i_bed / S - 1)`` (the linear relation).
    """
    soil = thickness > 0.0
    if erosion["law"] == "shear":
        if erosion["coefficient"] <= 0.0:
            return loose > 0.0
        n = erosion["manning"]
        shear = (erosion["grav_accel"] * n * n * speed * speed
                 / np.cbrt(np.maximum(sheet_depth, 1e-12)))
        return (loose > 0.0) | (soil & (shear > erosion["critical"]))
    if erosion["diffusion"] <= 0.0:
        return loose > 0.0
    steep = descent > 0.0
    needed = erosion["layer"] * (erosion["icr_bed"] / np.where(steep, descent, 1.0) - 1.0)
    return (loose > 0.0) | (soil & steep & (sheet_depth > needed))


__all__ = ["Sheet", "erodes"]
