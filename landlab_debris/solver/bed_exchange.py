"""The flow's exchange with the bed, as the solver runs it each sub-step.

Moving particles take up soil from the bed or lay it down
(:func:`.physics.erosion.exchange` under the shear law,
:func:`.physics.entrainment.erode` under the paper's mixing), the event's
records are raised (:func:`.physics.records.raise_event_records`), particles
at rest join the bed once their body of flow is still
(:func:`.physics.bodies.restart_stirred_clocks`,
:func:`.physics.deposition.settle_and_remove`), and a dense moving flow takes
back the deposit it runs into (:func:`.physics.deposition.deposit_met_by_flow`,
:func:`.bed.take_back_deposit`). :class:`BedExchange` is a part of
:class:`.solver.ParticleSolver`, whose particles, geometry and physics it
uses.
"""

import math

import numpy as np

from ..physics import erosion
from ..physics.bodies import restart_stirred_clocks
from ..physics.bundles import EventRecords
from ..physics.deposition import deposit_met_by_flow, settle_and_remove
from ..physics.entrainment import erode
from ..physics.integrate import HALTED
from ..physics.records import raise_event_records
from .bed import take_back_deposit
from .particles import DEPTH

#: Fraction of a body of flow's volume that moving keeps the whole body in
#: the flow (:func:`.physics.bodies.restart_stirred_clocks`). Measured on St. Helens
#: (runout 743-750 m, at rest after 340-410 s, three seeds): 0.25 froze a
#: pausing front in one seed of three (595 m), 0.5 in all (576-597 m); 0.05
#: and 0.1 agree.
BODY_MOVING_FRACTION = 0.1
#: Particles at least this fraction of max_concentration count as debris,
#: which forms bodies of flow (:func:`.physics.bodies.restart_stirred_clocks`); muddier
#: water runs past a deposit without pushing it, and in a rain event it links
#: the deposits on a fan to the runoff in the channel for the whole storm.
DEBRIS_FRACTION = 0.5


class BedExchange:
    """The bed-exchange part of :class:`.solver.ParticleSolver` (a mix-in)."""

    def settle(self, arrays, bed, settle_time, time, deposit_concentration=None):
        """Raise the event's records, tally the particles that left and let those
        at rest ``settle_time`` join the bed.

        ``time`` is the event time at the end of the sub-step (for arrival times).
        Deposits are laid at ``deposit_concentration`` (by default c_max: the
        water beyond the pores stays a particle; 0: particles join whole),
        see :func:`.physics.deposition.settle_and_remove`.
        """
        p = self.particles
        ph = self.physics
        geo = self.geometry
        suspended_below = 0.0
        if deposit_concentration is None:
            deposit_concentration = ph.max_concentration
            suspended_below = self.suspended_below
        raster = geo.raster
        restart_stirred_clocks(p.data, p.state, p.n, raster, self.body_reach, ph.constants,
                               BODY_MOVING_FRACTION, DEBRIS_FRACTION * ph.max_concentration)
        records = EventRecords(arrays.max_depth, arrays.max_speed, arrays.max_flux,
                               arrays.arrival)
        raise_event_records(p.data, p.n, records, arrays.arrival_depth, time, raster)
        kept, out_s, out_w, dep_s, dep_w = settle_and_remove(
            p.data, p.state, p.n, settle_time, arrays.bed_columns(bed, geo.cell_area),
            arrays.node_code, raster, max(ph.smoothing_length, geo.dx), deposit_concentration,
            suspended_below)
        p.n = kept
        self.outflow_soil += out_s
        self.outflow_water += out_w
        self.deposited_soil += dep_s
        self.deposited_water += dep_w

    @property
    def suspended_below(self):
        """Concentration below which a particle at rest is muddy water, whose soil settles at
        the shear law's rate (:func:`.physics.erosion.settle_suspended`) rather than joining
        the bed with it: ``DEBRIS_FRACTION`` of c_max while that law's exchange runs (D and
        ``erosion_coefficient`` above 0), else 0 (every particle at rest joins the bed)."""
        ph = self.physics
        if (ph.erosion_law == erosion.SHEAR and ph.diffusion > 0.0
                and ph.erosion_coefficient > 0.0):
            return DEBRIS_FRACTION * ph.max_concentration
        return 0.0

    @property
    def body_reach(self):
        """Nodes (in rows and in columns) within which two soil particles belong to one
        body of flow (:func:`.physics.bodies.restart_stirred_clocks`): the pair forces' reach."""
        return max(1, int(math.ceil(self.physics.reach / self.geometry.dx - 1e-9)))

    def take_back(self, arrays, bed):
        """The deposit a dense moving flow runs into rejoins the flow as particles.

        :func:`.physics.deposition.deposit_met_by_flow` marks the nodes, and
        :func:`.bed.take_back_deposit` turns their deposit of this event
        into particles at rest, so that a deposit is not a wall: the flow
        pushes it through the pressure field, or it holds by its own yield
        and joins the bed again once the flow around it is still.
        """
        p = self.particles
        ph = self.physics
        geo = self.geometry
        if p.n == 0:
            return
        if self._met is None or self._met.size != geo.nrows * geo.ncols:
            self._met = np.zeros(geo.nrows * geo.ncols, dtype=np.int8)
        met = self._met
        marked = deposit_met_by_flow(p.data, p.state, p.n, arrays.bed_columns(bed, geo.cell_area),
                                     arrays.node_parameters(), geo.raster, ph.constants, met)
        if marked == 0:
            return
        nodes = np.flatnonzero(met)
        met[nodes] = 0
        x, y, volume, soil, depth, soil_taken, water_taken = take_back_deposit(
            nodes, arrays.thickness, arrays.surface, bed.soil, bed.water, bed.loose,
            bed.loose_soil, bed.loose_water, arrays.deposit, geo.x0, geo.y0, geo.dx,
            geo.ncols, ph.particle_volume, shift=int(round(1e3 * arrays.clock[0])))
        if x.size == 0:
            return
        first = p.n
        p.append(x, y, volume, soil)
        p.data[DEPTH, first:p.n] = depth
        # the bed gives back what the flow laid in it: deposition undone, not erosion
        self.deposited_soil -= soil_taken
        self.deposited_water -= water_taken
        self.taken_back_soil += soil_taken

    def deposit_all(self, arrays, bed):
        """Let every particle join the bed where it is, now (a run whose time is up).

        Whole: the water of a wet particle joins the bed with its soil.
        """
        p = self.particles
        p.state[: p.n] = HALTED
        self.settle(arrays, bed, 0.0, arrays.clock[0], deposit_concentration=0.0)

    def exchange_with_bed(self, particles, dt, arrays, bed):
        """Moving particles take up soil from the bed beneath them, or lay it down.

        By the flow's basal shear (:func:`.physics.erosion.exchange`,
        ``erosion_law="shear"``) or by the paper's mixing across the flow
        depth (:func:`.physics.entrainment.erode`, ``"mixing"``).
        """
        ph = self.physics
        if ph.erosion_law == erosion.SHEAR:
            self._exchange_by_shear(particles, dt, arrays, bed)
            return
        geo = self.geometry
        ent_s, ent_w = erode(particles.data, particles.state, particles.n, dt,
                             arrays.bed_columns(bed, geo.cell_area), arrays.node_parameters(),
                             geo.raster, ph.constants)
        self.entrained_soil += ent_s
        self.entrained_water += ent_w

    def _exchange_by_shear(self, particles, dt, arrays, bed):
        """:func:`.physics.erosion.exchange` over ``dt``, and the soil muddy water at rest
        lays (:func:`.physics.erosion.settle_suspended`); tallies both ways."""
        geo = self.geometry
        ph = self.physics
        columns, nodes = arrays.bed_columns(bed, geo.cell_area), arrays.node_parameters()
        ent_s, ent_w, dep_s, dep_w = erosion.exchange(
            particles.data, particles.state, particles.n, dt, columns, nodes, geo.raster,
            ph.constants, self._exchange_work(), self.cell_work_rows(particles.n)[0])
        still_s, still_w = erosion.settle_suspended(
            particles.data, particles.state, particles.n, dt, columns, nodes, geo.raster,
            ph.constants, self.suspended_below)
        dep_s += still_s
        dep_w += still_w
        self.entrained_soil += ent_s
        self.entrained_water += ent_w
        self.deposited_soil += dep_s
        self.deposited_water += dep_w

    def _exchange_work(self):
        """The per-node work array of :func:`.physics.erosion.exchange`, made once."""
        if getattr(self, "_erosion_work", None) is None:
            geo = self.geometry
            self._erosion_work = erosion.node_work(geo.nrows * geo.ncols)
        return self._erosion_work
