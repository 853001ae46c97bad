"""The discharge through the outlet section, measured each sub-step.

:class:`OutletSection` is a part of :class:`.solver.ParticleSolver`: after a
sub-step's move it sums the SPH flux of the particles across the measuring
line a kernel support inside the outlets
(:func:`.physics.outlet.section_discharge`) and adds it, times the step, to
the volumes of soil and water discharged through the section. The budget's
outflow (what left, particle by particle) is not touched: the section's
volumes are a measure of it that a hydrograph can be drawn from. The lines
are set up once per set of node codes, and a grid without outlets does no
work.
"""

import numpy as np

from ..physics.outlet import node_uncrossed_shares, section_candidates, section_discharge
from ..physics.terrain import OUTLET


class OutletSection:
    """The outlet-section part of :class:`.solver.ParticleSolver` (a mix-in)."""

    def start_section(self):
        """No volume discharged yet; the lines are set up at the first measure."""
        #: soil and water discharge (m3/s) across the section after the last sub-step
        self.section_discharge = (0.0, 0.0)
        self.discharged_soil = 0.0  # m3 through the section since the start
        self.discharged_water = 0.0
        self._section = None
        self._section_code = None

    def outlet_section(self, node_code):
        """The candidates of the outlet section (:func:`.physics.outlet.section_candidates`)
        for ``node_code``, or None where there is no outlet; set up once per array."""
        if node_code is not self._section_code:
            geo = self.geometry
            self._section = None
            if (node_code == OUTLET).any():
                start, items = section_candidates(node_code, geo.nrows, geo.ncols, geo.dx,
                                                  4.0 * self.physics.smoothing_length)
                shares = np.zeros(geo.nrows * geo.ncols)
                node_uncrossed_shares(start, items, self.physics.smoothing_length,
                                      geo.raster, shares)
                self._section = (start, items, shares)
            self._section_code = node_code
        return self._section

    def measure_section(self, dt, node_code):
        """Add the discharge across the outlet section over the sub-step ``dt`` (s)."""
        section = self.outlet_section(node_code)
        if section is None:
            return
        p = self.particles
        # a light loop: the sub-step's own thread count (ParticleSolver.caller_threads)
        soil, water = section_discharge(p.data, p.n, section[0], section[1],
                                        self.physics.smoothing_length, self.geometry.raster)
        self.section_discharge = (float(soil), float(water))
        self.discharged_soil += soil * dt
        self.discharged_water += water * dt

    def credit_rain(self, volume_at_nodes, node_code):
        """Count the rain falling at the nodes (m3 each) for what of the section it
        will not cross: rain that falls inside the band leaves without crossing the
        line, or crosses only part of its kernel
        (:func:`.physics.outlet.uncrossed_share`)."""
        section = self.outlet_section(node_code)
        if section is not None:
            self.discharged_water += float(np.dot(section[2], volume_at_nodes))


__all__ = ["OutletSection"]
