"""The rain of :class:`.DebrisFlowParticles`: its intensity, runoff and cumulative rainfall.

Rain falls on the core nodes at ``rainfall_intensity`` (mm/hr) plus the
optional field ``rainfall__flux``, times the runoff coefficient, and gathers
on the cells (:class:`.rain.Rain`); it joins the flow at the rain's times
(:data:`.rain.RAIN_INTERVAL`), on wet cells as it falls, on dry ones as films
of water particles once they hold ``rain_particle_depth``. With
``runoff_model="grid"`` it flows on the grid as a sheet (:mod:`.grid.runoff`)
and becomes particles where it gathers, meets loose soil or would erode.
"""

import numpy as np

from ..grid.runoff import erodes
from ..physics.shear_rates import critical_shear_stress
from ..solver.particles import VX, VY, X, Y
from .parameters import _value


class RainfallMixIn:
    """The rainfall API of :class:`.DebrisFlowParticles`, and the rain joining its flow."""

    @property
    def rainfall_intensity(self):
        """Rain (mm/hr) at each node, read-only; assign a scalar or node array to change it."""
        return self._rain.intensity

    @rainfall_intensity.setter
    def rainfall_intensity(self, value):
        self._rain.intensity = value

    runoff_coefficient = _value("_rain.runoff_coefficient",
                                "Fraction of the rain that runs off, at each node, read-only.")
    rain_particle_depth = _value(
        "_rain.particle_depth",
        "Depth of runoff (m) a cell gathers before it becomes water particles.")

    @property
    def runoff_model(self):
        """Where the runoff flows: ``"particles"`` or ``"grid"`` (a sheet on the nodes)."""
        return self._rain.model

    runoff_handover_depth = _value(
        "_rain.handover_depth",
        "Depth (m) at which the grid's sheet of runoff becomes particles wherever it is.")

    @property
    def runoff_depth(self):
        """Depth (m) of the runoff on each node not yet in the particles, read-only: the
        grid's sheet with ``runoff_model="grid"`` (which the field ``surface_water__depth``
        holds after each call), else the rain each cell holds back."""
        return self._rain.pending_depth

    @property
    def runoff_steps(self):
        """Steps the grid's sheet of runoff has taken so far (0 with ``"particles"``)."""
        return 0 if self._rain.sheet is None else self._rain.sheet.steps

    @property
    def runoff_speed(self):
        """Speed (m/s) of the grid's sheet of runoff at each node (zero where it is dry, and
        everywhere with ``runoff_model="particles"``, whose runoff waits on its cell)."""
        sheet = self._rain.sheet
        if sheet is None:
            return np.zeros(self._grid.number_of_nodes)
        vx, vy = sheet.velocity_at(np.arange(self._grid.number_of_nodes),
                                   self._solver.geometry.raster)
        return np.hypot(vx, vy)

    def add_rainfall(self, depth):
        """A cumulative rainfall of ``depth`` mm (scalar or per node) at once.

        It runs off (times the runoff coefficient) onto the core nodes and
        enters the flow at the next :meth:`run_one_step`, as the paper's
        follow-up study started its flows from 38 mm of cumulative rain: onto
        the grid's sheet of runoff (``budget.water.runoff``), or, with
        ``runoff_model="particles"``, onto the cells, pending until then.

        Examples
        --------
        >>> from landlab import RasterModelGrid
        >>> from landlab_debris import DebrisFlowParticles
        >>> grid = RasterModelGrid((5, 5))
        >>> _ = grid.add_zeros("topographic__elevation", at="node")
        >>> _ = grid.add_zeros("soil__depth", at="node")
        >>> flow = DebrisFlowParticles(grid, runoff_coefficient=0.5)
        >>> flow.add_rainfall(38.0)
        >>> round(flow.budget.water.runoff, 6)     # 19 mm on each of 9 core cells
        0.171
        """
        # Water placed at once, as the surface_water__depth field places it, is
        # counted by the outlet section only as it crosses (no band credit).
        self._added_water += self._rain.add(depth)

    def _rain_falls(self, duration, flux=None):
        """Rain falls on the cells for ``duration`` s (:meth:`.rain.Rain.fall`); returns the
        volume (m3). Where the grid has outlets, the outlet section counts at once the
        share of it that falls inside its band and will leave without crossing its line
        (:meth:`.section.OutletSection.credit_rain`): as it falls, so that its count
        follows the rain, not the cells' hold-back."""
        # (the sheet's water is counted where it leaves the grid or is handed over)
        counted = (self._rain.sheet is None
                   and self._solver.outlet_section(self._node_code) is not None)
        before = self._rain.pending_depth.copy() if counted else None
        volume = self._rain.fall(duration, flux)
        if counted and volume > 0.0:
            fallen = (self._rain.pending_depth - before) * self._rain.cell_area
            self._solver.credit_rain(fallen, self._node_code)
        return volume

    def _seed_rain(self, release=False, at=None):
        """The rain on the cells joins the flow (:meth:`.rain.Rain.join`).

        On wet cells it joins the particles there; a dry cell that has
        gathered the hold-back depth (every dry cell that holds any, with
        ``release``) starts a film of water particles, not relaxed: rain
        drops onto the flow as it comes. With the grid's sheet, the sheet is
        routed until the time ``at`` (s; the component's time by default)
        and handed over instead (:meth:`_hand_over_sheet`).
        """
        if self._rain.sheet is not None:
            self._hand_over_sheet(self._time if at is None else at)
            return
        self._rain.join(self._solver.particles, self._solver.geometry, self._node_code,
                        self._solver.physics.particle_volume)
        nodes, depth = self._rain.release() if release else self._rain.ready()
        if nodes.size:
            self._seed_layer(nodes, depth, np.zeros(nodes.size), None)

    def _hand_over_sheet(self, now):
        """Route the grid's sheet until ``now`` (s), then hand it over where the particles
        need it (:mod:`.grid.runoff`): it joins the particles on the nodes they wet, and
        becomes particles where it has gathered ``runoff_handover_depth`` or holds the
        hold-back depth over loose soil or a bed it would erode. Volume and momentum
        are handed over exactly; the outlet section counts the sheet where it leaves
        the grid, and what is handed over for the share of the line it will not cross.
        """
        rain = self._rain
        sheet = rain.sheet
        solver = self._solver
        raster = solver.geometry.raster
        surface = self._grid.at_node["topographic__elevation"]
        solver.discharged_water += sheet.route(now, surface, self._manning_n, self._node_code,
                                               raster, solver.physics.grav_accel)
        section = solver.outlet_section(self._node_code)
        before = rain.pending_depth.copy() if section is not None else None
        rain.join(solver.particles, solver.geometry, self._node_code,
                  solver.physics.particle_volume)
        nodes = sheet.to_hand_over(self._node_code, rain.handover_depth, rain.particle_depth,
                                   self._sheet_erodes(surface, raster))
        if nodes.size:
            vx, vy = sheet.velocity_at(nodes, raster)
            velocity = np.zeros((2, rain.pending_depth.size))
            velocity[0, nodes], velocity[1, nodes] = vx, vy
            first = solver.particles.n
            self._seed_layer(nodes, sheet.take(nodes), np.zeros(nodes.size), None)
            self._give_velocity(first, velocity, raster)
        if section is not None:
            solver.credit_rain((before - rain.pending_depth) * rain.cell_area, self._node_code)

    def _sheet_erodes(self, surface, raster):
        """Node mask: where the sheet would take up its bed (:func:`.grid.runoff.erodes`),
        evaluated on the nodes that hold at least the hold-back depth; nowhere when the
        bed exchange is off (``diffusion_coefficient`` 0: the particles would not either)."""
        rain = self._rain
        depth = rain.pending_depth
        mask = np.zeros(depth.size, dtype=bool)
        ph = self._solver.physics
        nodes = np.flatnonzero(depth >= rain.particle_depth)
        if nodes.size == 0 or ph.diffusion <= 0.0:
            return mask
        vx, vy = rain.sheet.velocity_at(nodes, raster)
        exchange = {"law": self._options["erosion_law"]}
        if exchange["law"] == "shear":
            # the in-situ bed's, under clear water (no load: only its top layer's weight)
            strength = self._bed_critical_shear_stress[nodes] / self._options["water_density"]
            critical = critical_shear_stress(strength, 0.0, 0.0, 1.0,
                                             self._bed_critical_slope[nodes], ph.bed_saturation,
                                             ph.bed_layer_thickness, ph.max_concentration,
                                             ph.density_ratio, ph.grav_accel)
            exchange.update(critical=critical, manning=self._manning_n[nodes],
                            grav_accel=ph.grav_accel, coefficient=ph.erosion_coefficient)
            descent = None
        else:
            exchange.update(diffusion=ph.diffusion, layer=ph.bed_layer_thickness,
                            icr_bed=self._bed_critical_slope[nodes])
            descent = rain.sheet.descent(surface, self._node_code, raster)[nodes]
        mask[nodes] = erodes(depth[nodes], np.hypot(vx, vy),
                             self._grid.at_node["soil__depth"][nodes], self._bed.loose[nodes],
                             descent, exchange)
        return mask

    def _give_velocity(self, first, velocity, raster):
        """The particles from index ``first`` on take the velocity (m/s, per node, x and y
        rows of ``velocity``) of the node they lie on."""
        p = self._solver.particles
        if p.n <= first:
            return
        x0, y0, dx, nrows, ncols = raster
        col = np.clip(np.rint((p.data[X, first:p.n] - x0) / dx).astype(int), 0, ncols - 1)
        row = np.clip(np.rint((p.data[Y, first:p.n] - y0) / dx).astype(int), 0, nrows - 1)
        node = row * ncols + col
        p.data[VX, first:p.n] = velocity[0, node]
        p.data[VY, first:p.n] = velocity[1, node]
