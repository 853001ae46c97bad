"""What enters the flow of :class:`.DebrisFlowParticles`, and the budget that counts it.

At the start of each call the source fields (``debris_flow__release_thickness``,
and ``surface_water__depth`` with ``runoff_model="particles"``) become
particles at the core nodes (:func:`.sources.take_source`), a change another
component made to ``soil__depth`` is taken in as external, and rain held back
on the cells enters once it has stopped or after a cumulative rainfall. With
``runoff_model="grid"``, ``surface_water__depth`` is the grid's sheet of
runoff: written at construction and at the end of every call, and what
another component changed there since (a rise: water added; a fall: water
removed, e.g. by infiltration) is taken onto the sheet
(:meth:`InputsMixIn._take_surface_water`). Each input is counted, so that
:attr:`InputsMixIn.budget` closes to round-off.
"""

from ..grid.fields import RELEASE, WATER
from ..grid.sources import seed_layer, take_source
from ..solver.budget import Budget, VolumeBudget


class InputsMixIn:
    """The inputs of :class:`.DebrisFlowParticles`: source fields, external change, budget."""

    def _start_inputs(self):
        """Count from the bed as it is now, with nothing added yet; with the grid's sheet,
        the water in ``surface_water__depth`` (added if missing) joins it at once."""
        self._initial_bed_soil = self._bed.soil_volume()
        self._initial_bed_water = self._bed.water_volume()
        self._added_water = 0.0
        self._removed_water = 0.0
        self._external_soil = 0.0
        self._external_water = 0.0
        self._released_soil = 0.0
        self._released_water = 0.0
        if self._rain.sheet is not None:
            if WATER not in self._grid.at_node:
                self._grid.add_zeros(WATER, at="node")
            self._take_surface_water()
            self._rain.write_surface_water(self._grid.at_node[WATER])

    @property
    def budget(self):
        """Soil and water volumes (m3): moving, bed, outflow, inputs and transfers.

        ``flow.budget.relative_error`` is zero to round-off in every run.
        """
        s = self._solver
        soil = VolumeBudget(
            moving=s.particles.soil_volume,
            bed=self._bed.soil_volume(),
            outflow=s.outflow_soil,
            initial_bed=self._initial_bed_soil,
            added=0.0,
            external=self._external_soil,
            released=self._released_soil,
            entrained=s.entrained_soil,
            deposited=s.deposited_soil,
        )
        water = VolumeBudget(
            moving=s.particles.water_volume,
            bed=self._bed.water_volume(),
            outflow=s.outflow_water + self._sheet_outflow(),
            initial_bed=self._initial_bed_water,
            added=self._added_water,
            external=self._external_water,
            released=self._released_water,
            entrained=s.entrained_water,
            deposited=s.deposited_water,
            pending=self._rain.pending_volume if self._rain.sheet is None else 0.0,
            runoff=0.0 if self._rain.sheet is None else self._rain.pending_volume,
            removed=self._removed_water,
        )
        return Budget(soil=soil, water=water)


    def _sheet_outflow(self):
        """Water (m3) that left through the open boundaries as the grid's sheet of runoff."""
        return 0.0 if self._rain.sheet is None else self._rain.sheet.outflow

    def _take_inputs(self, flux):
        """What enters at the start of a call, after every check has passed.

        The bed takes in what another component changed in ``soil__depth``,
        the source fields become particles, and the rain that the cells hold
        back enters if a cumulative rainfall fell before this call or the rain
        (``flux``: ``rainfall__flux`` or None) has stopped.
        """
        grid = self._grid
        thickness = grid.at_node["soil__depth"]
        soil_change, water_change = self._bed.absorb_external_change(thickness)
        self._external_soil += soil_change
        self._external_water += water_change
        for name in (RELEASE, WATER):
            if name == WATER and self._rain.sheet is not None:
                self._take_surface_water()  # (the field is the sheet: no particles)
            elif name in grid.at_node:
                self._seed(name)
        # (the grid's sheet drains on its own: only a cumulative rainfall is
        # handed over at once, where the particles need it)
        stopped = (self._rain.sheet is None and self._rain.holds_back
                   and not self._rain.falls(flux))
        if self._rain.take_poured() or stopped:
            # a cumulative rainfall (add_rainfall) fell before this call, or
            # the rain has stopped: what the cells hold back enters now
            self._seed_rain(release=not self._rain.falls(flux))

    def _take_surface_water(self):
        """With the grid's sheet: what another component changed in ``surface_water__depth``
        since it was last written joins the sheet (a rise, ``budget.water.added``) or is
        taken off it (a fall, ``budget.water.removed``): :meth:`.Rain.take_surface_water`."""
        added, removed = self._rain.take_surface_water(self._grid.at_node[WATER])
        self._added_water += added
        self._removed_water += removed

    def _seed(self, name):
        """Turn a source field into particles at core nodes, and zero it there."""
        taken = take_source(self._grid, name, self._bed, self._critical_slope)
        if taken is None:
            return
        self._released_soil += taken.released_soil
        self._released_water += taken.released_water
        self._added_water += taken.added_water
        self._seed_layer(taken.nodes, taken.layer, taken.soil, taken.tolerance)

    def _seed_layer(self, nodes, layer, soil, tolerance):
        """Particles for a layer at ``nodes`` into the flow (:func:`.sources.seed_layer`)."""
        seed_layer(self._grid, self._solver, nodes, layer, soil, tolerance,
                   node_code=self._node_code, relaxation_steps=self._relaxation_steps,
                   manning_n=self._manning_n, critical_slope=self._critical_slope,
                   jitter=self._jitter, rng=self._rng)
