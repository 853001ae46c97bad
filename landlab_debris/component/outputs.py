"""What :class:`.DebrisFlowParticles` gives back: the node fields and views of its state.

At the end of each call the bed's record and the node fields are brought up to
date with the particles (:meth:`OutputsMixIn._write_fields`); the event maps
(maxima, arrival time, deposit, erosion) are raised at every sub-step by the
solver, in the node arrays that :meth:`OutputsMixIn._grid_arrays` hands it.
"""

import numpy as np

from ..grid.fields import LOOSE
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
