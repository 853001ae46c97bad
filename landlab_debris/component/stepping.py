"""How :class:`.DebrisFlowParticles` runs its flow: its own clock, and the stop on a bad state.

The flow keeps its own clock, apart from the calls: a call of
:meth:`~.DebrisFlowParticles.run_one_step` sub-steps the flow until it has
passed the call's end, each sub-step as long as the flow's stability allows
and cut only at the rain's times (:meth:`SteppingMixIn._run_flow_until`). A
state that turns non-finite stops the component for good, with the fields put
back as they were at the start of the call (:meth:`SteppingMixIn._stop`).
"""

import math

import numpy as np

from ..grid.fields import RAIN, RELEASE, WATER
from ..grid.rain import RAIN_INTERVAL, TIME_TOLERANCE
from ..grid.validate import active_nodes, require_bed, require_source, require_supported_boundaries
from .parameters import _value
from ..solver.particles import X, Y


class SteppingMixIn:
    """The clock and the sub-stepping of :class:`.DebrisFlowParticles`."""

    time = _value("_time", "Simulated time since the component was created (s).")

    @property
    def flow_time(self):
        """Time of the particles' state (s since the component was created).

        The flow keeps its own clock (:meth:`run_one_step`): its last
        sub-step ends at or after the end of a call, so this is :attr:`time`
        or up to one sub-step (hundredths of a second) later.
        """
        return float(self._event_start + self._clock[0])

    number_of_substeps = _value("_solver.substeps", "Internal time steps taken so far.")
    particle_steps = _value("_solver.particle_steps",
                            "Sum over the internal time steps of the number of particles moved.")

    def _check_call(self):
        """Raise before any field changes: a stopped component, or a bad input field."""
        if self._stopped is not None:
            raise FloatingPointError(f"{self._stopped}; the component cannot go on: build a "
                                     "new one, or load a saved state")
        grid = self._grid
        if grid.bc_set_code != self._bc_code:
            require_supported_boundaries(grid)
        require_bed(grid)
        # (the loose-deposit field is read once, at construction: between calls
        # the bed's own record holds, whatever another component did to the soil)
        for name in (RELEASE, WATER, RAIN):
            if name in grid.at_node:
                require_source(grid, name)

    def _run_flow_until(self, end, flux, arrays, last_good):
        """Sub-step the flow on its own clock until it has passed the time ``end`` (s).

        The flow keeps its own clock (``self._clock``: the event time at the
        end of its last sub-step), apart from the calls: each sub-step is as
        long as the flow's stability allows, cut only at the rain's times
        (every :data:`.rain.RAIN_INTERVAL` of simulated time, when the rain
        gathered on the cells joins the flow), never at the end of a call.
        The last sub-step of a call ends at or after ``end`` (by less than one
        sub-step, hundredths of a second), and the next call goes on from
        there, so that a run in calls of 1 s and in calls of 300 s takes the
        same sub-steps and gives the same answer (issue 22: cutting the
        last sub-step at each call's end moved St. Helens' runout by 10 %
        between calls of 1 s and 30 s). Without particles the clock jumps to
        ``end``. A non-finite state stops the component (:meth:`_stop`)
        with the fields of ``last_good``.
        """
        # the rain's times also advance the grid's sheet of runoff while it holds water
        raining = self._rain.falls(flux) or self._rain.sheet_holds_water
        tolerance = TIME_TOLERANCE * max(1.0, abs(end))
        now = self._event_start + self._clock[0]
        # Rain falls in the calls' time, at each call's intensity: what has
        # fallen on the cells is the rain until ``fallen_until``, never past
        # the end of this call; it joins the flow at each rain time the flow
        # reaches, once it has fallen until then.
        fallen_until = self._time

        def rain_until(t):
            nonlocal fallen_until
            if t > fallen_until:
                self._added_water += self._rain_falls(t - fallen_until, flux)
                fallen_until = t

        # A rain time that the last call's flow reached after that call's
        # end: its rain has fallen now, until then.
        due = math.floor((now + tolerance) / RAIN_INTERVAL) * RAIN_INTERVAL
        if raining and self._time + tolerance < due <= end + tolerance:
            rain_until(due)
            self._seed_rain(at=due)
        while now < end - tolerance:
            tick = math.inf
            if raining:
                tick = (math.floor((now + tolerance) / RAIN_INTERVAL) + 1) * RAIN_INTERVAL
            if self._solver.particles.n == 0:
                self._clock[0] += min(end, tick) - now
            else:
                step = self._solver.step(tick - now, arrays, self._bed)
                bad = self._solver.first_non_finite()
                if bad >= 0:
                    self._stop(last_good, now + step, bad)
            now = self._event_start + self._clock[0]
            if raining and now >= tick - tolerance and tick <= end + tolerance:
                rain_until(tick)
                self._seed_rain(at=tick)
            # (a rain time after ``end`` that the flow has reached: the next call's)
        if self._solver.particles.n == 0:
            # nothing left to run on: the clock waits at the end of the call
            self._clock[0] = end - self._event_start
        rain_until(end)


    def _check_finite_bed(self, last_good, time):
        """Stop (:meth:`_stop`) if the bed of an active node is not finite at ``time``."""
        fields = self._grid.at_node
        active = active_nodes(self._grid)
        for name in ("soil__depth", "topographic__elevation"):
            values = fields[name][active]
            if not np.all(np.isfinite(values)):
                self._stop(last_good, time, None, name,
                           int(np.flatnonzero(active)[np.flatnonzero(~np.isfinite(values))[0]]))

    def _stop(self, last_good, time, particle, field=None, node=None):
        """Put the fields back as they were at the start of the call and raise.

        ``particle`` is the index of a particle whose state is not finite
        (:meth:`.ParticleSolver.first_non_finite`), or None with the ``field``
        and ``node`` that are not finite.
        """
        grid = self._grid
        if particle is None:
            place = f"{field} at node {node} (x = {grid.x_of_node[node]!r}, " \
                    f"y = {grid.y_of_node[node]!r})"
        elif particle >= self._solver.particles.n:
            place = "a particle that left the flow (a budget counter)"
        else:
            p = self._solver.particles.data
            x, y = float(p[X, particle]), float(p[Y, particle])
            place = f"particle {particle} at x = {x!r}, y = {y!r}"
            if np.isfinite(x) and np.isfinite(y):
                col = int(round((x - grid.x_of_node[0]) / grid.dx))
                row = int(round((y - grid.y_of_node[0]) / grid.dx))
                if 0 <= row < grid.shape[0] and 0 <= col < grid.shape[1]:
                    place += f" (node {row * grid.shape[1] + col})"
        for name, values in last_good.items():
            grid.at_node[name][:] = values
        self._stopped = f"non-finite state at t = {float(time)!r} s: {place}"
        raise FloatingPointError(f"{self._stopped}; the grid fields are those of the start "
                                 "of this call")


    def deposit_moving(self):
        """Let every particle join the bed where it is, now.

        Ends a run whose time is up (step 1 of the two-step method does so at
        its time limit): the bed takes the particles as loose deposit, spread
        over the nodes under their kernels; particles in outlet cells are
        tallied as outflow. The fields and the budget are updated.
        """
        self._solver.deposit_all(self._grid_arrays(), self._bed)
        self._write_fields()
