"""What :class:`.DebrisFlowParticles` gives back: the node fields and views of its state.

At the end of each call the bed's record and the node fields are brought up to
date with the particles (:meth:`OutputsMixIn._write_fields`); the event maps
(maxima, arrival time, deposit, erosion) are raised at every sub-step by the
solver, in the node arrays that :meth:`OutputsMixIn._grid_arrays` hands it.
"""

import numpy as np

from ..grid.fields import LOOSE, WATER
from ..grid.raster import flow_at_nodes
from .parameters import _node_array, _value
from ..solver.arrays import GridArrays


class OutputsMixIn:
    """The output fields of :class:`.DebrisFlowParticles`, and read-only views of its state."""

    number_of_particles = _value("_solver.particles.n", "Number of moving particles.")
    bed_soil = _node_array("_bed.soil", "Soil volume (m3) in each node's bed column, read-only.")

    @property
    def loose_deposit_thickness(self):
        """Thickness of loose deposit (left by flows) at the top of each column (m)."""
        return self._bed.loose_thickness()

    @property
    def outlet_discharge(self):
        """Discharge (m3/s) of ``"water"`` and ``"soil"`` across the outlet section, now.

        The outlet section is the line a kernel support (``2H``) inside the
        open boundaries, and the discharge the SPH flux of the particles
        across it (:mod:`landlab_debris.physics.outlet`), measured at the
        end of the last sub-step; zero on a grid without open boundaries. With
        ``runoff_model="grid"``, the water adds the grid's sheet that left
        through the open boundaries, at its mean rate over the last 5 s.
        """
        soil, water = self._solver.section_discharge
        if self._rain.sheet is not None:
            water += self._rain.sheet.outflow_rate
        return {"water": water, "soil": soil}

    @property
    def outlet_discharged_volume(self):
        """Volumes (m3) of ``"water"`` and ``"soil"`` discharged across the outlet section.

        The time integral of :attr:`outlet_discharge` over every sub-step since
        the component was created: it rises smoothly as particles cross the
        section, where ``budget.water.outflow`` (what left the grid) jumps by a
        particle at a time. Rain that falls inside the section's band is
        counted as it falls, for the share of the line it will not cross, so
        over a long run the two agree.

        Examples
        --------
        >>> from landlab import RasterModelGrid
        >>> from landlab_debris import DebrisFlowParticles
        >>> grid = RasterModelGrid((12, 42), xy_spacing=5.0)
        >>> _ = grid.add_field("topographic__elevation", 0.1 * (205.0 - grid.x_of_node),
        ...                    at="node")
        >>> _ = grid.add_zeros("soil__depth", at="node")
        >>> grid.set_closed_boundaries_at_grid_edges(False, True, True, True)
        >>> flow = DebrisFlowParticles(grid, manning_n=0.05, rainfall_intensity=91.0,
        ...                            diffusion_coefficient=0.0, particle_height=0.5)
        >>> flow.run_one_step(900.0)
        >>> out = flow.outlet_discharged_volume["water"]
        >>> bool(0.8 < out / flow.budget.water.outflow < 1.2)
        True
        """
        s = self._solver
        return {"water": s.discharged_water, "soil": s.discharged_soil}

    @property
    def particles(self):
        """Read-only views of the particles: x, y, vx, vy, volume, depth, c, moving."""
        return self._solver.particles.views()

    def _write_fields(self):
        """Bring the bed's record and the node fields up to date with the particles."""
        fields = self._grid.at_node
        self._bed.remember(fields["soil__depth"])
        fields[LOOSE][:] = self._bed.loose
        flow_at_nodes(self._solver, self._node_code, fields["debris_flow__flow_depth"],
                      fields["debris_flow__speed"], fields["debris_flow__soil_concentration"])
        if self._rain.sheet is not None:
            # surface_water__depth is the sheet (the particles' depth is flow_depth's)
            self._rain.write_surface_water(fields[WATER])
        # The event maps (maxima, arrival) are raised at every sub-step from
        # the particles (.physics.records.raise_event_records), and only there: folding in
        # the node map above at the end of each call made them depend on how
        # often a user calls (a node's peak 0.07 m with calls of 300 s, 0.12 m
        # with calls of 100 s).
        np.subtract(fields["debris_flow__deposit_thickness"],
                    fields["debris_flow__erosion_depth"],
                    out=fields["debris_flow__net_bed_change"])

    def _grid_arrays(self):
        """The node arrays a sub-step reads and updates in place."""
        fields = self._grid.at_node
        return GridArrays(
            surface=fields["topographic__elevation"],
            thickness=fields["soil__depth"],
            deposit=fields["debris_flow__deposit_thickness"],
            erosion=fields["debris_flow__erosion_depth"],
            max_depth=fields["debris_flow__max_flow_depth"],
            max_speed=fields["debris_flow__max_speed"],
            max_flux=fields["debris_flow__max_momentum_flux"],
            arrival=fields["debris_flow__arrival_time"],
            node_code=self._node_code,
            manning=self._manning_n,
            icr_max=self._critical_slope,
            icr_bed=self._bed_critical_slope,
            arrival_depth=self._arrival_depth,
            clock=self._clock,
            bed_strength=self._bed_critical_shear_stress / self._options["water_density"],
        )
