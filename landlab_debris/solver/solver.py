"""The particle solver: sub-steps of the dynamics over a raster, no Landlab objects.

One sub-step (docs/model.md Section 9):

1. every ``SORT_INTERVAL`` sub-steps, the particles are reordered by place;
2. wall ghosts and the cell list of particles and ghosts;
3. one pass over the neighbours: kernel depth, pressure acceleration and the
   soil-water exchange between particles (:mod:`.physics.sph`);
4. the stable time step, and the exchange applied over it
   (:mod:`.physics.mixing`, split into shorter steps past its bound);
5. gravity, pressure, friction, new positions, walls and outlets
   (:mod:`.physics.integrate`);
6. the exchange with the bed: moving particles take up soil from the bed
   beneath them or lay it down (:mod:`.physics.erosion` under the shear law,
   :mod:`.physics.entrainment` under the paper's mixing), and a dense flow
   takes back the deposit it meets (:mod:`.physics.deposition`);
7. the node maxima of depth and speed are raised (:mod:`.physics.records`),
   particles that left are tallied, and particles whose body of flow
   (:mod:`.physics.bodies`) has been still for the settle time join the bed
   as saturated soil, their other water running on (:mod:`.physics.deposition`);
8. where the grid has outlets, the discharge across the outlet section
   (:mod:`.section`).

:mod:`.bed_exchange`, :mod:`.relax` and :mod:`.section` are parts of the
solver: the exchange with the bed, the relaxation of a seeded batch and the
outlet section.

The solver works on plain arrays handed to it by the component: the surface
elevation, the bed thickness and the per-node parameters, all updated in place.
"""

import math
from contextlib import contextmanager

import numba
import numpy as np

from ..physics.bundles import CellList, FreeSurfaceBed, NodeParameters, PairOutputs, Supports
from ..physics.integrate import advance, carry_depth, stable_time_step
from ..physics.particle_arrays import first_non_finite as _first_non_finite  # the benchmarks' name
from ..physics.mixing import MIXING_STABILITY, mix_particles
from ..physics.neighbours import fill_cell_list
from ..physics.sph import cell_reach, depth_and_pressure, pair_work, variable_smoothing_lengths
from ..physics.terrain import count_ghosts, fill_ghosts, image_offsets, near_wall_mask
from .bed_exchange import BedExchange
from .particles import (
    AX,
    AY,
    DEPTH,
    SOIL,
    SOIL_GAIN,
    VX,
    VY,
    X,
    Y,
    ParticleSet,
)
from .relax import Relaxation
from .section import OutletSection


class ParticleSolver(BedExchange, Relaxation, OutletSection):
    """Particles moving over a raster whose bed they may join.

    Parameters
    ----------
    geometry : RasterGeometry
    physics : Physics
    yield_slope : ndarray
        ``critical_slope`` at each node (i_cr at c_max).
    """

    def __init__(self, geometry, physics, yield_slope):
        self.geometry = geometry
        self.physics = physics
        self.yield_slope = yield_slope  # critical_slope at each node
        self.particles = ParticleSet()
        self.ghost_source = np.zeros(0, dtype=np.int64)
        self.smoothing = np.zeros(0)
        self.ghost_counts = np.zeros((2, 0), dtype=np.int64)  # counts, offsets
        self._near_wall = None
        self._near_wall_code = None
        self._near_wall_reach = 0.0
        self.substeps = 0
        self.particle_steps = 0
        self.outflow_soil = 0.0
        self.outflow_water = 0.0
        self.deposited_soil = 0.0
        self.deposited_water = 0.0
        self.entrained_soil = 0.0
        self.entrained_water = 0.0
        self.mixing_substeps = 0
        self.taken_back_soil = 0.0  # soil of deposits taken back into the flow (m3)
        self.start_section()
        self._met = None
        self.scratch = np.zeros((SCRATCH_ROWS, 0))
        self.cell_work = np.zeros((2, 0), dtype=np.int64)
        self._threads = None  # the caller's numba thread count, while a step runs
        self.pair_work = pair_work(0)

    # -- forces -----------------------------------------------------------------
    def build_ghosts(self, particles, node_code, reach=None):
        """Write the wall images of ``particles`` after them; return their count.

        Images are made within ``reach`` (m) of a wall, by default the
        interaction reach of the fixed smoothing length.
        """
        n = particles.n
        geo = self.geometry
        if reach is None:
            reach = self.physics.reach
        if node_code is not self._near_wall_code or reach > self._near_wall_reach:
            # one mask for every reach up to the largest support a particle can have
            mask_reach = max(reach, 2.0 * self.physics.max_smoothing_length)
            self._near_wall = near_wall_mask(node_code, geo.nrows, geo.ncols, geo.dx,
                                             mask_reach)
            self._near_wall_code = node_code
            self._near_wall_reach = mask_reach
        if self.ghost_counts.shape[1] < n:
            self.ghost_counts = np.zeros((2, max(n, int(1.25 * self.ghost_counts.shape[1]))),
                                         dtype=np.int64)
        counts = self.ghost_counts[0, :n]
        offsets = self.ghost_counts[1, :n]
        data = particles.data
        count_ghosts(data, n, reach, node_code, self._near_wall, geo.raster, counts)
        n_ghosts = int(image_offsets(counts, n, offsets))
        particles.reserve(n + n_ghosts)
        data = particles.data
        if self.ghost_source.size < n_ghosts:
            self.ghost_source = np.zeros(max(n_ghosts, 2 * self.ghost_source.size), dtype=np.int64)
        fill_ghosts(data, n, counts, offsets, reach, node_code, geo.raster, self.ghost_source)
        return n_ghosts

    def cell_work_rows(self, n):
        """The (2, >= n) integer work array of the cell lists, reused between steps."""
        if self.cell_work.shape[1] < n:
            self.cell_work = np.zeros((2, max(n, int(1.25 * self.cell_work.shape[1]))),
                                      dtype=np.int64)
        return self.cell_work

    def cell_list(self, particles, n_points, cell_size=None):
        """Cell list of the first ``n_points`` points, in reused work arrays.

        The cells are ``cell_size`` wide, by default the interaction reach.
        Returns a :class:`.physics.bundles.CellList`.
        """
        work = self.cell_work_rows(n_points)
        data = particles.data
        cell_size = float(cell_size or self.physics.reach)
        ox, oy, ncx, ncy, start = fill_cell_list(data[X], data[Y], n_points, cell_size, work[0],
                                                 work[1])
        return CellList(ox, oy, ncx, ncy, cell_size, start, work[1])

    def smoothing_lengths(self, particles):
        """H (m) of the first ``n`` particles, in a reused work vector.

        Variable: from each particle's volume and last kernel depth
        (:func:`.physics.smoothing.variable_smoothing_lengths`); fixed: all equal.
        The vector has room for the particles' wall images after them.
        """
        n = particles.n
        ph = self.physics
        if self.smoothing.size < n:
            self.smoothing = np.zeros(max(n, int(1.25 * self.smoothing.size)))
        h = self.smoothing[:n]
        if ph.variable_smoothing:
            variable_smoothing_lengths(particles.data, n, SMOOTHING_FACTOR,
                                       ph.max_smoothing_length, self.yield_slope, ph.constants,
                                       self.geometry.raster, h)
        else:
            h.fill(ph.smoothing_length)
        return h

    def smoothing_with_ghosts(self, n, n_ghosts):
        """The work vector of :meth:`smoothing_lengths`, extended to the images."""
        total = n + n_ghosts
        if self.smoothing.size < total:
            grown = np.zeros(max(total, int(1.25 * self.smoothing.size)))
            grown[:n] = self.smoothing[:n]
            self.smoothing = grown
        self.smoothing[n:total] = self.smoothing[self.ghost_source[:n_ghosts]]
        return self.smoothing[:total]

    def compute_forces(self, particles, node_code, mixing=False, surface=None):
        """Kernel depth, pressure acceleration and (if ``mixing``) soil gain rates.

        With the bed ``surface`` (m, at the nodes) and ``physics.surface_pressure``
        the acceleration is the well-balanced one, gravity included
        (:func:`.physics.sph.depth_and_pressure`); without, ``-g grad h``.

        Returns the cell list used (a :class:`.physics.bundles.CellList`),
        and the largest mixing rate (1/s).
        """
        n = particles.n
        if n == 0:
            return None, 0.0
        ph = self.physics
        h_max = float(self.smoothing_lengths(particles).max())
        n_ghosts = self.build_ghosts(particles, node_code, max(2.0 * h_max, ph.reach))
        smoothing = self.smoothing_with_ghosts(n, n_ghosts)
        data = particles.data
        # Cells of half the fixed support: the search then covers the disc of
        # reach with 5 x 5 cells less their corners (21 cells of H**2 against
        # 3 x 3 of 4 H**2: 40 % fewer candidates, measured 25 % faster), and
        # larger variable supports take more cells, not larger ones.
        cells = self.cell_list(particles, n + n_ghosts, 0.5 * ph.reach)
        n_cells = cells.ncx * cells.ncy
        if ph.variable_smoothing:
            cell_max = np.empty(n_cells)
            reach_of_cell = np.empty(n_cells)
            cell_reach(smoothing, cells, cell_max, reach_of_cell)
        else:
            reach_of_cell = np.full(n_cells, ph.smoothing_length)
            cell_max = reach_of_cell
        new_depth = self.scratch_row(n, 0)
        rates = self.scratch_row(n, 1)
        # the last pressure acceleration (data[AX], data[AY]) is read before it is written
        out = PairOutputs(new_depth, data[AX], data[AY], data[SOIL_GAIN], rates,
                          self.scratch_row(n, 2), self.scratch_row(n, 3), self.scratch_row(n, 4))
        const = ph.constants if mixing else ph.constants._replace(diffusion=0.0)
        bed = None
        if surface is not None and ph.surface_pressure:
            bed = FreeSurfaceBed(surface, node_code, self.ghost_source[:max(n_ghosts, 1)],
                                 self.geometry.raster)
        with self.kernel_threads(n, heavy=True):
            depth_and_pressure(data, n, cells, Supports(smoothing, cell_max, reach_of_cell),
                               const, out, self.pair_work_for(n + n_ghosts), bed)
        data[DEPTH, :n] = new_depth
        return cells, float(rates.max()) if mixing else 0.0

    def pair_work_for(self, n_points):
        """The work arrays of the pair pass (:func:`.physics.sph.pair_work`), reused."""
        if self.pair_work.packed.shape[1] <= n_points:
            self.pair_work = pair_work(max(n_points, int(1.25 * self.pair_work.packed.shape[1])))
        return self.pair_work

    def scratch_row(self, n, which=0):
        """Work vector number ``which`` of length ``n``, reused between steps.

        Rows 0 and 1 are free between two uses; row 2 holds the signal speeds
        of the last force pass, for :meth:`time_step`, rows 3 and 4 its depth
        rates and the depth's second derivatives, for the depth carried over
        the move.
        """
        if self.scratch.shape[1] < n:
            grown = np.zeros((SCRATCH_ROWS, max(n, int(1.25 * self.scratch.shape[1]))))
            grown[:, :self.scratch.shape[1]] = self.scratch
            self.scratch = grown
        return self.scratch[which, :n]

    def time_step(self, particles, courant_number=None):
        """The stable step (s) of ``particles``, whose forces must be current.

        ``courant_number`` defaults to the flow's own.
        """
        data = particles.data
        ph = self.physics
        if courant_number is None:
            courant_number = ph.courant_number
        return stable_time_step(self.scratch_row(particles.n, 2), data[VX], data[VY],
                                particles.n, ph.smoothing_length, self.geometry.dx,
                                courant_number)

    @contextmanager
    def kernel_threads(self, n, heavy):
        """Within it, numba runs kernels over ``n`` particles on as many threads as pay.

        Waking the second thread of a parallel loop costs about 100 us on
        this project's 2-core virtual machines (libgomp's threads sleep
        between loops, ``OMP_WAIT_POLICY=passive`` as the package sets it:
        measured 115 us for a loop that takes 15 us on one thread), and a
        sub-step runs a dozen loops. The pair pass and the move (``heavy``)
        use every thread of the caller from ``HEAVY_PARALLEL_MIN`` particles,
        the light loops (smoothing lengths, wall images, cell reach, time
        step, depth carried over, finite check) only from
        ``LIGHT_PARALLEL_MIN``; below, one thread. Results do not depend on
        the number of threads. The caller's own count (remembered by
        :meth:`caller_threads` while a sub-step or relaxation runs) is the
        most used, and the count on entry is restored on exit.
        """
        before = numba.get_num_threads()
        threads = self._threads or before
        limit = HEAVY_PARALLEL_MIN if heavy else LIGHT_PARALLEL_MIN
        numba.set_num_threads(threads if n >= limit else 1)
        try:
            yield
        finally:
            numba.set_num_threads(before)

    @contextmanager
    def caller_threads(self, n):
        """Within it, the caller's thread count bounds :meth:`kernel_threads`; light loops.

        Used around a whole sub-step or relaxation of ``n`` particles: the
        count the caller set is remembered (the heavy loops use it) and the
        loops in between run as light ones.
        """
        self._threads = numba.get_num_threads()
        try:
            with self.kernel_threads(n, heavy=False):
                yield
        finally:
            self._threads = None

    def move(self, particles, dt, surface, node_code, manning, icr_max, gravity_on=True):
        """One application of :func:`advance` (forces must be current).

        ``node_code``, ``manning`` and ``icr_max`` are the node arrays it
        reads (the relaxation passes its own node codes, with walls around
        the seeded cells).
        """
        ph = self.physics
        # advance reads these three of the node parameters (not icr_bed, strength)
        nodes = NodeParameters(node_code, manning, icr_max, icr_max, icr_max)
        with self.kernel_threads(particles.n, heavy=True):
            return advance(particles.data, particles.state, particles.n, dt, surface, nodes,
                           self.geometry.raster, ph.constants, gravity_on, ph.surface_pressure)

    # -- the flow ------------------------------------------------------------------
    def step(self, dt_max, arrays, bed):
        """One sub-step of at most ``dt_max`` seconds; returns its length.

        ``arrays`` is a :class:`GridArrays`, ``bed`` the :class:`.bed.Bed`.
        """
        # Dynamic scheduling in chunks: a spreading flow has thick and thin
        # parts, and the particles are ordered by place, so equal halves of
        # the index range are unequal work. Every particle's result is its
        # own, so the result does not depend on the schedule.
        with numba.parallel_chunksize(PARALLEL_CHUNK), self.caller_threads(self.particles.n):
            return self._step(dt_max, arrays, bed)

    def _step(self, dt_max, arrays, bed):
        p = self.particles
        ph = self.physics
        mixing = ph.diffusion > 0.0
        if self.substeps % SORT_INTERVAL == 0:
            p.sort_by_cell(ph.reach, self.scratch_row(p.n), self.cell_work_rows(p.n))
        cells, rate = self.compute_forces(p, arrays.node_code, mixing, arrays.surface)
        dt = min(dt_max, self.time_step(p))
        if mixing:
            if dt * rate <= MIXING_STABILITY:
                # the exchange gathered in the force pass, applied over dt
                gain = self.scratch_row(p.n)
                np.multiply(p.data[SOIL_GAIN, : p.n], dt, out=gain)
                p.data[SOIL, : p.n] += gain
                self.mixing_substeps += 1
            else:
                self.mix(p, cells, dt, rate)
        n = p.n
        self.move(p, dt, arrays.surface, arrays.node_code, arrays.manning, arrays.icr_max)
        if mixing:
            self.exchange_with_bed(p, dt, arrays, bed)
        if ph.variable_smoothing:
            carry_depth(p.data[DEPTH], self.scratch_row(n, 3), self.scratch_row(n, 4), n, dt)
        self.take_back(arrays, bed)
        self.settle(arrays, bed, ph.settle_time, arrays.clock[0] + dt)
        self.measure_section(dt, arrays.node_code)
        arrays.clock[0] += dt
        self.substeps += 1
        self.particle_steps += n
        return dt

    def first_non_finite(self):
        """Index of the first particle with a non-finite quantity, -1 if none.

        A counter of the budget that is not finite counts as particle ``n``
        (the particle that made it is gone). One cheap pass over the live
        columns.
        """
        for name in ("outflow_soil", "outflow_water", "deposited_soil", "deposited_water",
                     "entrained_soil", "entrained_water", "discharged_soil", "discharged_water"):
            if not math.isfinite(getattr(self, name)):
                return self.particles.n
        with self.kernel_threads(self.particles.n, heavy=False):
            return int(_first_non_finite(self.particles.data, self.particles.n))

    def mix(self, particles, cells, dt, rate):
        """Soil-water exchange between particles over ``dt``, in shorter steps.

        Used when ``dt`` exceeds the explicit bound of the exchange gathered
        in the force pass (``rate``, 1/s, is its largest rate): the exchange
        is repeated over equal steps within the bound, on the same neighbours
        (the particles do not move meanwhile).
        """
        n = particles.n
        ph = self.physics
        data = particles.data
        out = self.scratch_row(n)
        if cells.cell_size < ph.reach:
            # the exchange searches 3 x 3 cells of the fixed support
            cells = self.cell_list(particles, n, ph.reach)
        parts = max(1, int(math.ceil(dt * rate / MIXING_STABILITY)))
        soil = data[SOIL]
        const = ph.constants
        for _ in range(parts):
            mix_particles(data, n, n, cells, const, dt / parts, out)
            soil[:n] = out
        self.mixing_substeps += parts

    def add_particles(self, batch):
        """Let a (relaxed) batch join the flow; it becomes the flow if there is none."""
        if self.particles.n == 0:
            self.particles = batch
        else:
            self.particles.extend(batch)

    # -- saved state (landlab_debris.component.state) -----------------------------------
    #: The budget counters that make up the solver's state, with their types.
    STATE_COUNTERS = {"substeps": int, "particle_steps": int, "mixing_substeps": int,
                      "outflow_soil": float, "outflow_water": float,
                      "deposited_soil": float, "deposited_water": float,
                      "entrained_soil": float, "entrained_water": float,
                      "discharged_soil": float, "discharged_water": float}

    def save_state(self):
        """The solver's state: copies of the live particles and the budget counters.

        ``particle_data`` is the (quantity, particle) array of the ``n`` live
        particles, ``particle_state`` their state codes; the other keys are
        :attr:`STATE_COUNTERS`. Work arrays are not state: each step sizes
        and fills its own.
        """
        p = self.particles
        state = {"particle_data": p.data[:, : p.n].copy(),
                 "particle_state": p.state[: p.n].copy()}
        for name in self.STATE_COUNTERS:
            state[name] = getattr(self, name)
        return state

    def restore_state(self, state):
        """Set the particles and counters from a dict of :meth:`save_state`.

        Everything is checked (the particles' quantities, finite values, one
        state code per particle, every counter) before anything is written:
        on ``ValueError`` the solver is unchanged.
        """
        from .checks import require_state

        quantities = self.particles.data.shape[0]
        if hasattr(state, "keys") and "discharged_water" not in state:
            # saved before the outlet section was measured: what passed it is
            # taken as what left (they differ by the water near the outlets)
            state = dict(state)
            for material in ("soil", "water"):
                state.setdefault(f"discharged_{material}", state.get(f"outflow_{material}"))
        checked = require_state(state, "solver",
                                {"particle_data": (quantities, None),
                                 "particle_state": (None,)}, self.STATE_COUNTERS)
        data, codes = checked.pop("particle_data"), checked.pop("particle_state")
        if codes.shape[0] != data.shape[1]:
            raise ValueError(f"solver state: {codes.shape[0]} particle_state codes for "
                             f"{data.shape[1]} particles")
        particles = ParticleSet(capacity=data.shape[1])
        particles.data[:, : data.shape[1]] = data
        particles.state[: data.shape[1]] = codes.astype(np.int8)
        particles.n = data.shape[1]
        self.particles = particles
        for name, value in checked.items():
            setattr(self, name, value)


#: H_i = SMOOTHING_FACTOR * sqrt(V_i / h_i) where it exceeds the fixed H:
#: a support of 2 sqrt(2) particle spacings (about 25 neighbours), where the
#: Wendland depth of a disordered layer is within 1 % (notes: support 2 d0 at
#: 2 particles per d0**2), against 4 % at 2 spacings. Measured on Ritter's
#: dam break (benchmarks/bench_dam_break.py): 1.0 and 1.25 leave the depth at
#: the dam 10 % low at every d0, 1.5 and 2 smear the front (contour +6 to
#: +23 % at d0 = 1 m).
SMOOTHING_FACTOR = math.sqrt(2.0)
#: Particles per chunk of the parallel loops' dynamic schedule.
PARALLEL_CHUNK = 512
#: Work vectors of a sub-step (:meth:`ParticleSolver.scratch_row`).
SCRATCH_ROWS = 5
#: Fewest particles for which the pair pass and the move, and the light
#: loops of a sub-step, run on more than one thread
#: (:meth:`ParticleSolver.kernel_threads`).
HEAVY_PARALLEL_MIN = 2_000
LIGHT_PARALLEL_MIN = 50_000
#: Sub-steps between two reorderings of the particles by cell (they move less
#: than 0.2 d0 a step, so the order stays local for many steps; the reordering
#: is serial).
SORT_INTERVAL = 40


__all__ = ["ParticleSolver"]
