"""The relaxation of a freshly seeded batch into a packing at rest (FIRE).

:class:`Relaxation` is a part of :class:`.solver.ParticleSolver`: it moves the
batch with the solver's own forces and move, before the batch joins the flow.
"""

import numpy as np

from ..physics.integrate import fire_turn, subtract_layer_pressure
from .particles import AX, AY, REST_TIME, VX, VY, X, Y

FIRE_ALPHA_START = 0.1
#: Relaxation steps without progress (the largest residual falling below
#: FIRE_PROGRESS of its best) after which it stops. A small lake's relaxation
#: stalls for up to about 500 steps before it goes on converging; a deep one's
#: (a 20 x 20 box tilted 20 %, 18 particles per cell at its deep end) for up
#: to 2,500, and it reaches its tolerance after 5,000 steps.
FIRE_PATIENCE = 4000
FIRE_PROGRESS = 0.95
FIRE_DT_GROWTH_LIMIT = 4.0
#: Courant number of the relaxation's first step, whatever the flow's own: a
#: FIRE started at the flow's step of 0.3-0.4 stalled short of its tolerance
#: at 2-3 particles per cell, and the lake then moved at 1e-2 m/s.
RELAX_COURANT = 0.2


class Relaxation:
    """The relaxation part of :class:`.solver.ParticleSolver` (a mix-in)."""

    def relax(self, batch, node_code, max_steps, surface, manning, icr_max, layer,
              tolerance=3e-6):
        """Let a freshly seeded batch settle into a packing at rest.

        The batch moves alone under what its pressure has beyond that of the
        layer it was seeded from (``layer``, the thickness per node: its own
        slope is physics for the flow to keep, the rest is seeding noise),
        inside the cells it was seeded in (all other cells act as walls, so
        the free edges of the layer do not spread before the flow starts),
        and is driven to a minimum of that residual with FIRE (Bitzek et al.
        2006, Phys. Rev. Lett. 97, 170201): inertial steps whose velocity is
        turned towards the force and reset whenever it points uphill. It
        stops once every particle's residual acceleration is below
        ``tolerance * g`` (the component asks 3e-6 for water, 1 % of the
        weakest yield for soil), once the largest residual has not fallen by
        5 % in ``FIRE_PATIENCE`` steps, or after ``max_steps``; velocities are then
        zero (docs/model.md Section 3: the seeding noise must not slosh
        through the flow).

        Returns the number of steps taken.
        """
        if max_steps <= 0 or batch.n == 0:
            return 0
        with self.caller_threads(batch.n):
            return self._relax(batch, node_code, max_steps, surface, manning, icr_max, layer,
                               tolerance)

    def _relax(self, batch, node_code, max_steps, surface, manning, icr_max, layer, tolerance):
        """The FIRE loop of :meth:`relax`."""
        ph = self.physics
        geo = self.geometry
        alpha = FIRE_ALPHA_START
        since_uphill = 0

        def residual_forces():
            self.compute_forces(batch, node_code, surface=surface)
            subtract_layer_pressure(batch.data, batch.n, layer, node_code, geo.raster,
                                    ph.grav_accel)

        residual_forces()
        dt = self.time_step(batch, RELAX_COURANT)  # FIRE's own, whatever the flow's
        dt_max = FIRE_DT_GROWTH_LIMIT * dt
        best, best_step = np.inf, 0
        # FIRE's residual rises and falls by tenfold on its way down: where it
        # stops short of the tolerance, the packing kept is the best one seen
        lowest, kept = np.inf, np.empty((2, batch.n))
        for step in range(max_steps):
            uphill, a_max = fire_turn(batch.data[VX], batch.data[VY], batch.data[AX],
                                      batch.data[AY], batch.n, alpha)
            if a_max < tolerance * ph.grav_accel:
                break
            if a_max < lowest:
                lowest = a_max
                kept[0] = batch.data[X, : batch.n]
                kept[1] = batch.data[Y, : batch.n]
            if a_max < FIRE_PROGRESS * best:
                best, best_step = a_max, step
            elif step - best_step > FIRE_PATIENCE:
                # no progress: what is left is not noise (the mirror images at
                # the inner corners of a ragged release are approximate)
                break
            if uphill:
                dt *= 0.5
                alpha = FIRE_ALPHA_START
                since_uphill = 0
            else:
                since_uphill += 1
                if since_uphill > 5:
                    dt = min(1.1 * dt, dt_max)
                    alpha *= 0.99
            self.move(batch, dt, surface, node_code, manning, icr_max, gravity_on=False)
            residual_forces()
        self._keep_lowest(batch, kept, lowest, residual_forces)
        batch.row(VX)[:] = 0.0
        batch.row(VY)[:] = 0.0
        batch.row(REST_TIME)[:] = 0.0
        batch.state[: batch.n] = 0
        return step + 1

    @staticmethod
    def _keep_lowest(batch, kept, lowest, residual_forces):
        """Put the batch back in the packing of the ``lowest`` residual if it has moved on."""
        last = float(np.hypot(batch.data[AX, : batch.n], batch.data[AY, : batch.n]).max())
        if np.isfinite(lowest) and lowest < last:
            batch.data[X, : batch.n] = kept[0]
            batch.data[Y, : batch.n] = kept[1]
            residual_forces()
