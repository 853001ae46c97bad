"""Events of :class:`.DebrisFlowParticles`: when one begins, and running until the flow rests.

An event begins when the component is created and again at each
:meth:`~EventsMixIn.start_event`; the event maps (the maxima, the arrival time,
the deposit, the erosion and the net bed change) describe the event so far.
The component takes these methods from :class:`EventsMixIn`, as Landlab's
grids take theirs from mix-ins: they read its particles, clock and fields and
call its ``run_one_step``, and keep no state of their own.
"""

import warnings
from typing import NamedTuple

import numpy as np

from ..solver.particles import SOIL, VX, VY
from ..physics.integrate import still_or_moving
from ..grid.validate import require_number

#: Speed (m/s) below which water counts as still: a pond in a pit, the slack
#: water behind a deposit. Water has no yield, so it never joins the bed by
#: stopping; a seiche of a lake at rest over a slope stays below 1e-3 m/s
#: (tests/test_rest_and_motion.py), runoff still draining runs at 0.05 m/s and
#: more (the speed by which the runoff tests count water as moving).
STILL_WATER_SPEED = 0.01
#: The grid's sheet of runoff counts as still once less than
#: :data:`STILL_SHEET_SHARE` of the water that entered the model
#: (``budget.water.added``) runs faster than :data:`STILL_SHEET_SPEED` (m/s) in
#: it: issue 21's measure of still runoff, by which ``OverlandFlow``'s water
#: is judged too. A draining film's recession has no end (its speed falls as
#: its depth to the power 2/3: on hugo_site 1 % of a 10-minute storm still runs
#: faster than 1 cm/s three hours later), so a sheet whose moving part is a
#: trickle is still; ponds in pits are still.
STILL_SHEET_SHARE = 0.05
STILL_SHEET_SPEED = 0.05


class RestRun(NamedTuple):
    """What :meth:`EventsMixIn.run_until_rest` ran: its time, and whether it ended at rest."""

    elapsed: float
    at_rest: bool


class EventsMixIn:
    """The event part of :class:`.DebrisFlowParticles` (see its Notes)."""

    @property
    def is_moving(self):
        """True while any soil is in the flow (moving, or halted but not yet settled) or
        any water is faster than :data:`STILL_WATER_SPEED`.

        Water slower than that counts as still: it has no yield to stop it,
        and a pond in a pit stays as particles. The grid's sheet of runoff
        (``runoff_model="grid"``) moves while more than
        :data:`STILL_SHEET_SHARE` of the water that entered runs faster
        than :data:`STILL_SHEET_SPEED` in it.
        """
        if self._sheet_moves():
            return True
        p = self._solver.particles
        if p.n == 0:
            return False
        return bool(still_or_moving(p.row(SOIL), p.row(VX), p.row(VY), p.n, STILL_WATER_SPEED))

    def _sheet_moves(self):
        """Whether the grid's sheet of runoff still moves (:attr:`is_moving`)."""
        if self._rain.sheet is None or not self._rain.sheet_holds_water:
            return False
        fast = self.runoff_speed > STILL_SHEET_SPEED
        moving = float(self._rain.pending_depth[fast].sum()) * self._rain.cell_area
        return moving > STILL_SHEET_SHARE * self._added_water

    @property
    def moving_volume(self):
        """Volume of soil and water in the particles (m3), still water included."""
        p = self._solver.particles
        return float(p.soil_volume + p.water_volume)

    @property
    def event_time(self):
        """Simulated time since the event began (s): since creation or :meth:`start_event`."""
        return self._time - self._event_start

    def start_event(self):
        """Begin a new event: reset the event maps, keep the bed and the budget.

        The maxima of depth, speed and momentum flux, the deposit, the
        erosion and the net bed change are set to zero and the arrival time
        to NaN, and :attr:`event_time` restarts from zero. Particles still
        moving carry on. Without this call the maps accumulate over every
        run since the component was created.

        Examples
        --------
        >>> from landlab_debris import DebrisFlowParticles
        >>> from landlab_debris.workflows.synthetic import landslide, valley
        >>> grid = valley((30, 12), 5.0)
        >>> _ = landslide(grid, (25.0, 110.0), 12.0, 2.0)
        >>> flow = DebrisFlowParticles(grid, critical_slope=0.15)
        >>> flow.run_one_step(2.0)
        >>> float(grid.at_node["debris_flow__max_flow_depth"].max()) > 0.0
        True
        >>> flow.start_event()
        >>> float(grid.at_node["debris_flow__max_flow_depth"].max()), flow.event_time
        (0.0, 0.0)
        """
        fields = self._grid.at_node
        for name in ("debris_flow__max_flow_depth", "debris_flow__max_speed",
                     "debris_flow__max_momentum_flux", "debris_flow__deposit_thickness",
                     "debris_flow__erosion_depth", "debris_flow__net_bed_change"):
            fields[name].fill(0.0)
        fields["debris_flow__arrival_time"].fill(np.nan)
        # the flow's own clock (the end of its last sub-step, at or a little
        # after the end of the last call) counts from the new start
        self._clock[0] += self._event_start - self._time
        self._event_start = self._time

    def run_until_rest(self, max_time, speed=None, dt=1.0):
        """Run in steps of ``dt`` until the flow is at rest, or for ``max_time`` seconds.

        Parameters
        ----------
        max_time : float
            Longest time to run (s), > 0.
        speed : float, optional
            Count the flow as at rest once no particle is faster than this
            (m/s). By default the flow is at rest when every particle has
            joined the bed or left the grid (:attr:`is_moving` is False).
        dt : float, optional
            Duration of each call of :meth:`run_one_step` (s); the run stops
            after the first call at whose end the flow is at rest, and the
            last call is shortened so as not to pass ``max_time``.

        Returns
        -------
        RestRun
            ``(elapsed, at_rest)``: the time run (s), and whether the flow was
            at rest at its end. If it was not (the run stopped at
            ``max_time``), a ``RuntimeWarning`` says how much still moves.

        Examples
        --------
        >>> from landlab_debris import DebrisFlowParticles
        >>> from landlab_debris.workflows.synthetic import landslide, valley
        >>> grid = valley((30, 12), 5.0)
        >>> _ = landslide(grid, (25.0, 60.0), 10.0, 1.0)
        >>> flow = DebrisFlowParticles(grid, critical_slope=0.5)
        >>> elapsed, at_rest = flow.run_until_rest(200.0, dt=5.0)
        >>> flow.is_moving, at_rest, elapsed < 200.0
        (False, True, True)
        """
        max_time = require_number("max_time", max_time, low=0.0, low_open=True)
        dt = require_number("dt", dt, low=0.0, low_open=True)
        if speed is not None:
            speed = require_number("speed", speed, low=0.0)
        elapsed = 0.0
        rested = False
        # at least one call: sources on the grid join the flow in a call
        while not rested and elapsed < max_time * (1.0 - 1e-12):
            step = min(dt, max_time - elapsed)
            self.run_one_step(step)
            elapsed += step
            rested = self.at_rest(speed)
        if not rested:
            p = self._solver.particles
            warnings.warn(f"run_until_rest: the flow is still moving after max_time = "
                          f"{max_time:g} s ({p.n} particles, {self.moving_volume:.6g} m3); "
                          "run longer, or give a rest speed", RuntimeWarning, stacklevel=2)
        return RestRun(elapsed, rested)

    def at_rest(self, speed=None):
        """Whether the flow is at rest: nothing moving (:attr:`is_moving`), or no particle
        faster than ``speed`` (m/s) and the grid's sheet still (:attr:`is_moving`)."""
        if not self.is_moving:
            return True
        if speed is None:
            return False
        p = self._solver.particles.views()
        return bool(np.all(np.hypot(p["vx"], p["vy"]) <= speed)) and not self._sheet_moves()

