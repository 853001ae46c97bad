"""Rain on the cells: what falls becomes water to seed, with the pending carry-over.

Rain falls on core nodes at ``rainfall_intensity`` (mm/hr, scalar or one value
per node, settable between calls so that a hyetograph is a loop) plus the
node field ``rainfall__flux`` (mm/hr, as Landlab's
``SpatialPrecipitationDistribution`` writes it), times the runoff coefficient
(the fraction that runs off; the rest infiltrates and leaves the model).

The runoff joins the flow as it falls (:meth:`Rain.join`): on a *wet* cell,
one the flow already covers, it joins the particles there
(:mod:`.physics.rainfall`). A dry cell holds it back until
``rain_particle_depth`` (m) has gathered there, then it becomes water
particles (one or more, of any volume; docs/model.md Section 8) that start a
film. When no rain falls, what any cell still holds back is released
(:meth:`Rain.release`): nothing of a storm waits for ever. Until then it is
*pending*, and carried to the next call, so that nothing is lost to rounding:

    moving + bed + outflow + pending == initial_bed + added + external

The hold-back depth bounds what is pending: at most ``rain_particle_depth``
over the dry cells. (Until 19 Dec 2026 every cell held its rain back until
``rain_particle_depth`` had gathered, wet or not: a 50 mm/hr storm did not
move for six minutes, then entered in pulses, and 39 % of a 10-minute storm
was still pending at its end, for ever.)

Rain falls in event time, not by the call: the component adds the rain of
each ``RAIN_INTERVAL`` seconds of simulated time at its end, and seeds the
cells that are ready then (:meth:`Rain.ticks` gives those times within a
call). Which particles enter, and when, therefore does not depend on how a
user splits a run into calls of ``run_one_step``. (Until 15 Dec 2026 the rain
of a whole call was on the ground at the call's start: the soil a one-hour
storm delivered then moved by 4 % between calls of 30 s and of 60 s, and by
0.5 % once the 30 s calls were given the rain in 60 s lumps.)
"""

import math

import numpy as np

from ..solver.particles import DEPTH, VOLUME, VX, VY
from ..physics.rainfall import halves_fit, join_runoff, wet_depth_at_nodes
from .runoff import Sheet
from .validate import node_parameter, require_choice, require_number

#: mm/hr to m/s.
MM_PER_HR = 1e-3 / 3600.0
#: Simulated time (s) between two additions of rain: the rain that falls
#: within one is seeded at its end. Much shorter than the time a cell takes to
#: gather ``rain_particle_depth`` (3 minutes at 97 mm/hr and 5 mm), so that
#: the depth a cell seeds overshoots that threshold by little; the work per
#: addition is one pass over the core nodes.
RAIN_INTERVAL = 5.0
#: Relative tolerance on event times: a tick within it of a call's end
#: belongs to that call (the times are sums of the calls' lengths).
TIME_TOLERANCE = 1e-9


class Rain:
    """Rain and its pending depth on the cells of a raster.

    Parameters
    ----------
    grid : RasterModelGrid
    intensity : float or array_like
        Rainfall intensity (mm/hr), scalar or per node.
    runoff_coefficient : float or array_like
        Fraction of the rain that runs off (0 to 1), scalar or per node.
    particle_depth : float
        Depth of rain (m) a cell gathers before it becomes water particles.
    model : {"particles", "grid"}, optional
        Where the runoff goes: onto its cell, to wait there until it becomes
        particles, or onto the grid's :class:`.runoff.Sheet`, to flow there
        until it is handed over (``"grid"``; the pending depth is then the
        sheet's depth).
    handover_depth : float, optional
        Depth (m) at which the sheet becomes particles wherever it is
        (``"grid"`` only); None: never by its depth alone.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 4), xy_spacing=10.0)
    >>> rain = Rain(grid, 36.0, 0.5, 0.005)
    >>> round(rain.fall(600.0), 9)              # 10 minutes of 36 mm/hr, half runs off
    0.6
    >>> nodes, depth = rain.ready()             # 3 mm per cell: below 5 mm, pending
    >>> nodes.size, round(rain.pending_volume, 9)
    (0, 0.6)
    >>> _ = rain.fall(600.0)
    >>> nodes, depth = rain.ready()
    >>> nodes.tolist(), depth.round(6).tolist(), rain.pending_volume
    ([5, 6], [0.006, 0.006], 0.0)
    """

    def __init__(self, grid, intensity, runoff_coefficient, particle_depth, model="particles",
                 handover_depth=None):
        self._grid = grid
        self._core = grid.core_nodes
        self._area = grid.dx * grid.dy
        self.intensity = intensity
        self._runoff = node_parameter("runoff_coefficient", runoff_coefficient, grid, 0.0)
        if np.any(self._runoff > 1.0):
            raise ValueError("runoff_coefficient: every value must be <= 1")
        self._particle_depth = require_number("rain_particle_depth", particle_depth, low=0.0,
                                              low_open=True)
        self._pending = np.zeros(grid.number_of_nodes)
        self._wet_depth = np.zeros(grid.number_of_nodes)  # work array of join()
        self._model = require_choice("runoff_model", model, {"particles", "grid"})
        self._handover_depth = None if handover_depth is None else require_number(
            "runoff_handover_depth", handover_depth, low=0.0, low_open=True)
        #: the runoff on the grid (runoff_model "grid"), or None
        self.sheet = Sheet(self._pending, grid.shape) if self._model == "grid" else None
        # the sheet's depth as last written into surface_water__depth (the
        # reference against which another component's change is measured)
        self._written = np.zeros(grid.number_of_nodes) if self.sheet is not None else None
        # the velocity of rain that waited on its cell: none (join())
        self._still = np.zeros(grid.number_of_nodes) if self.sheet is None else None
        self._any_pending = False  # nothing to scan for until rain has fallen
        self._poured = False  # a cumulative rainfall waits to be seeded

    @property
    def intensity(self):
        """Rainfall intensity at each node (mm/hr), read-only; assign to change it."""
        view = self._intensity.view()
        view.flags.writeable = False
        return view

    @intensity.setter
    def intensity(self, value):
        self._intensity = node_parameter("rainfall_intensity", value, self._grid, 0.0)
        self._raining = bool(np.any(self._intensity[self._core] > 0.0))

    @property
    def runoff_coefficient(self):
        """Fraction of the rain that runs off, at each node, read-only."""
        view = self._runoff.view()
        view.flags.writeable = False
        return view

    @property
    def particle_depth(self):
        """Depth of rain (m) a cell gathers before it becomes water particles."""
        return self._particle_depth

    @property
    def pending_depth(self):
        """Rain held on each cell (m of runoff) that has not yet joined the flow, read-only."""
        view = self._pending.view()
        view.flags.writeable = False
        return view

    @property
    def model(self):
        """Where the runoff goes: ``"particles"`` or ``"grid"`` (the sheet)."""
        return self._model

    @property
    def handover_depth(self):
        """Depth (m) at which the sheet becomes particles wherever it is (None: never by
        its depth alone)."""
        return self._handover_depth

    @property
    def sheet_holds_water(self):
        """Whether the sheet (``"grid"`` runoff) holds any water to route."""
        return self.sheet is not None and self._any_pending and bool(self._pending.any())

    @property
    def cell_area(self):
        """Area of a cell (m2)."""
        return self._area

    @property
    def pending_volume(self):
        """Rain on the cells (m3) not yet turned into particles."""
        return float(self._pending.sum() * self._area)

    def fall(self, duration, flux=None):
        """Rain for ``duration`` seconds at the intensity (plus ``flux``, mm/hr, per node).

        Returns the volume (m3) that ran off onto the cells.
        """
        if not self.falls(flux):
            return 0.0  # no rain: no work over the grid
        core = self._core
        rate = self._intensity[core]
        if flux is not None:
            rate = rate + flux[core]
        depth = rate * self._runoff[core] * (MM_PER_HR * duration)
        self._pending[core] += depth
        self._any_pending = True
        return float(depth.sum() * self._area)

    def falls(self, flux=None):
        """Whether any rain falls: a positive intensity on a core node, or a ``flux`` field."""
        return flux is not None or self._raining

    @staticmethod
    def ticks(start, end):
        """The event times within ``(start, end]`` (s) at which rain is added.

        Multiples of :data:`RAIN_INTERVAL`; a multiple within round-off of
        ``end`` belongs to this call, one within round-off of ``start`` to the
        call before.

        Examples
        --------
        >>> Rain.ticks(0.0, 12.0)
        [5.0, 10.0]
        >>> Rain.ticks(5.0, 10.0 - 1e-12)
        [10.0]
        >>> Rain.ticks(10.0 - 1e-12, 12.0)
        []
        """
        eps = TIME_TOLERANCE * max(1.0, abs(end))
        first = math.floor((start + eps) / RAIN_INTERVAL) + 1
        last = math.floor((end + eps) / RAIN_INTERVAL)
        return [k * RAIN_INTERVAL for k in range(first, last + 1)]

    def add(self, depth_mm):
        """A cumulative rainfall of ``depth_mm`` (mm, scalar or per node) at once.

        Returns the volume (m3) that ran off onto the cells.
        """
        depth = node_parameter("rainfall depth", depth_mm, self._grid, 0.0)
        core = self._core
        added = depth[core] * 1e-3 * self._runoff[core]
        self._pending[core] += added
        self._any_pending = True
        self._poured = True
        return float(added.sum() * self._area)

    def take_poured(self):
        """Whether :meth:`add` was called since the last call of this (then reset).

        A cumulative rainfall is seeded at the start of the next call, not at
        the next tick: it fell before the run goes on.
        """
        poured, self._poured = self._poured, False
        return poured

    def restore_pending(self, depth):
        """Set the pending depth (m) at every node, e.g. from a saved state."""
        self._pending[:] = depth
        self._any_pending = bool(np.any(self._pending > 0.0))

    def take_surface_water(self, field):
        """What another component changed in ``field`` (``surface_water__depth``) since
        :meth:`write_surface_water`, taken onto the sheet (``"grid"`` only).

        A rise joins the sheet (water from outside, handed over at once where
        the particles need it, as a cumulative rainfall is); a fall takes water
        off it (another component removed it: infiltration, evaporation).
        Returns the volumes (m3) that joined and that were taken off, counted
        from the change of the sheet itself so that the budget closes exactly.

        Examples
        --------
        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((3, 4), xy_spacing=10.0)
        >>> rain = Rain(grid, 0.0, 1.0, 0.005, model="grid")
        >>> field = grid.add_zeros("surface_water__depth", at="node")
        >>> field[5] = 0.01                         # water poured on by hand
        >>> rain.take_surface_water(field)
        (1.0, 0.0)
        >>> rain.write_surface_water(field)
        >>> field[5] -= 0.004                       # infiltration took 4 mm
        >>> added, removed = rain.take_surface_water(field)
        >>> round(removed, 12), round(rain.pending_volume, 12)
        (0.4, 0.6)
        """
        core = self._core
        before = self._pending[core]
        written = self._written[core]
        given = field[core]
        # where the sheet is as it was written (no add() since), it is the field
        # itself, so that the two stay equal to the bit
        after = np.where(before == written, given, np.maximum(before + (given - written), 0.0))
        change = after - before
        if not change.any():
            return 0.0, 0.0
        self._pending[core] = after
        added = float(change[change > 0.0].sum() * self._area)
        removed = 0.0 - float(change[change < 0.0].sum() * self._area)  # (never -0.0)
        if added > 0.0:
            self._any_pending = True
            self._poured = True
        return added, removed

    def write_surface_water(self, field):
        """Write the sheet's depth into ``field`` (``surface_water__depth``, in place) and
        keep it as the reference of :meth:`take_surface_water` (``"grid"`` only)."""
        field[:] = self._pending
        self._written[:] = self._pending

    def ready(self):
        """Nodes whose pending rain reached ``particle_depth``, and that depth (m).

        Their pending depth is reset to zero: it is now the caller's to seed.
        """
        return self._take(self._particle_depth)

    def release(self):
        """Every node still holding rain back, and that depth (m): the rain has stopped.

        Their pending depth is reset to zero: it is now the caller's to seed.
        """
        nodes, depth = self._take(0.0)
        self._any_pending = False
        return nodes, depth

    def _take(self, threshold):
        core = self._core
        if not self._any_pending:
            return core[:0], np.zeros(0)
        pending = self._pending[core]
        nodes = core[(pending >= threshold) & (pending > 0.0)]
        depth = self._pending[nodes].copy()
        self._pending[nodes] = 0.0
        return nodes, depth

    @property
    def holds_back(self):
        """Whether any cell holds rain back (pending)."""
        return self._any_pending

    def join(self, particles, geometry, node_code, nominal_volume):
        """The pending rain of the wet cells joins the ``particles`` that wet them.

        ``geometry`` is the raster's :class:`~landlab_debris.solver.arrays.RasterGeometry`. A cell
        is wet where the flow has depth on the grid's kernel
        (:mod:`.physics.rainfall`). A particle that the rain made larger
        than it can resolve is split in two (:meth:`split_grown`). Returns
        the volume (m3) that joined.
        """
        n = particles.n
        if not self._any_pending or n == 0:
            return 0.0
        data = particles.data
        wet = self._wet_depth
        wet_depth_at_nodes(data, n, geometry.raster, wet)
        covered = wet > 0.0
        joined = np.where(covered, self._pending, 0.0)
        volume = float(joined.sum() * self._area)
        if volume == 0.0:
            return 0.0
        before = data[VOLUME, :n].copy()
        vx, vy = self._runoff_velocity(covered, geometry)
        join_runoff(data, n, wet, joined, self._area, geometry.raster, vx, vy)
        self._pending[covered] = 0.0
        self.split_grown(particles, np.flatnonzero(data[VOLUME, :n] > before), geometry,
                         node_code, nominal_volume)
        return volume

    def _runoff_velocity(self, covered, geometry):
        """Velocity (m/s, per node) of the runoff that joins at the ``covered`` nodes: the
        sheet's, or none for rain that waited on its cell."""
        if self.sheet is None:
            return self._still, self._still
        vx = np.zeros(self._pending.size)
        vy = np.zeros(self._pending.size)
        nodes = np.flatnonzero(covered)
        vx[nodes], vy[nodes] = self.sheet.velocity_at(nodes, geometry.raster)
        return vx, vy

    def split_grown(self, particles, grown, geometry, node_code, nominal_volume):
        """Split the particles of ``grown`` that the rain made too large, in two.

        Rain that joins the flow would otherwise gather a storm into ever
        fewer, larger particles (on a raining plane, 400 particles became 13
        in 20 minutes, and the sheet ran as rivulets, 16 % short of its
        kinematic-wave equilibrium). A grown particle is split if it holds
        more than twice the larger of the hold-back volume of a cell and the
        smaller of ``nominal_volume`` (the flow's own particle size) and one
        cell's water at its depth, ``h A``: a sheet keeps at least a particle
        per two cells, a deep flow particles of its nominal size. (Splitting
        at half that, to two particles a cell, gave the same water on the
        raining plane, 0.96 of the equilibrium, with 1.7 times the
        particles.) The halves lie across its motion, half the sheet's
        particle spacing ``sqrt(V/h)`` (at most half a node spacing) either
        side; a particle whose halves would lie in a wall cell or off the
        raster waits.
        """
        data = particles.data
        depth = np.maximum(data[DEPTH, grown], 1e-300)
        limit = 2.0 * np.maximum(self._particle_depth * self._area,
                                 np.minimum(nominal_volume, depth * self._area))
        big = data[VOLUME, grown] > limit
        grown = grown[big]
        if grown.size == 0:
            return
        vx, vy = data[VX, grown], data[VY, grown]
        speed = np.hypot(vx, vy)
        moving = speed > 0.0
        # across the motion (along x for a particle at rest)
        across_x = np.where(moving, -vy / np.where(moving, speed, 1.0), 1.0)
        across_y = np.where(moving, vx / np.where(moving, speed, 1.0), 0.0)
        # half the spacing of the sheet it belongs to, sqrt(V/h), at most
        # half a node spacing: halves closer than the sheet's spacing read
        # its depth high, and the sheet ran fast (at an eighth of a node
        # spacing, 0.88 of the equilibrium water on the plane of
        # tests/test_rain_runoff.py; at a quarter of the spacing 0.93, at
        # half of it 0.96)
        spacing = np.sqrt(data[VOLUME, grown] / depth[big])
        offset = 0.5 * np.minimum(spacing, geometry.dx)
        offset_x = offset * across_x
        offset_y = offset * across_y
        fits = halves_fit(data, grown, offset_x, offset_y, node_code, geometry.raster)
        particles.split(grown[fits], offset_x[fits], offset_y[fits])

    # -- saved state (landlab_debris.component.state) -----------------------------------
    def save_state(self):
        """The rain's state: the depth (m) each node holds back, and whether a
        cumulative rainfall (:meth:`add`) waits to be seeded; with the grid's
        sheet, its state (:meth:`.runoff.Sheet.save_state`) under ``sheet_``,
        and the depth last written into ``surface_water__depth``
        (``surface_written``), so that a restored run goes on taking in what
        another component changed there.

        The intensity and the runoff coefficient are parameters of the
        component, saved with them.
        """
        state = {"pending": self._pending.copy(), "poured": self._poured}
        if self.sheet is not None:
            state["surface_written"] = self._written.copy()
            state.update({f"sheet_{key}": value
                          for key, value in self.sheet.save_state().items()})
        return state

    def restore_state(self, state):
        """Set the rain from a dict of :meth:`save_state`, checked before anything changes.

        ``poured`` may be missing (files saved before it was kept): False;
        ``surface_written`` (the sheet as last written into
        ``surface_water__depth``) too: the pending depth, as it was written
        at the end of the last call.
        """
        from .validate import require_state

        checked = require_state(state, "rain", {"pending": self._pending.shape})
        if "poured" in state:
            checked.update(require_state(state, "rain", numbers={"poured": bool}))
        if self.sheet is not None and "surface_written" in state:
            checked.update(require_state(state, "rain",
                                         {"surface_written": self._pending.shape}))
        for key in ("pending", "surface_written"):
            if key in checked and np.any(checked[key] < 0.0):
                raise ValueError(f"rain state: {key} is negative")
        if self.sheet is not None:
            self.sheet.restore_state({key[len("sheet_"):]: value for key, value in state.items()
                                      if key.startswith("sheet_")})
        self.restore_pending(checked["pending"])
        self._poured = checked.get("poured", False)
        if self.sheet is not None:
            self._written[:] = checked.get("surface_written", checked["pending"])
