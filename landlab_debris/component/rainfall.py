"""The rain of :class:`.DebrisFlowParticles`: its intensity, runoff and cumulative rainfall.

Rain falls on the core nodes at ``rainfall_intensity`` (mm/hr) plus the
optional field ``rainfall__flux``, times the runoff coefficient, and gathers
on the cells (:class:`.rain.Rain`); it joins the flow at the rain's times
(:data:`.rain.RAIN_INTERVAL`), on wet cells as it falls, on dry ones as films
of water particles once they hold ``rain_particle_depth``.
"""

import numpy as np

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

    def add_rainfall(self, depth):
        """A cumulative rainfall of ``depth`` mm (scalar or per node) at once.

        It runs off (times the runoff coefficient) onto the core nodes and
        enters the flow at the next :meth:`run_one_step`, as the paper's
        follow-up study started its flows from 38 mm of cumulative rain.

        Examples
        --------
        >>> from landlab import RasterModelGrid
        >>> from landlab_debris import DebrisFlowParticles
        >>> grid = RasterModelGrid((5, 5))
        >>> _ = grid.add_zeros("topographic__elevation", at="node")
        >>> _ = grid.add_zeros("soil__depth", at="node")
        >>> flow = DebrisFlowParticles(grid, runoff_coefficient=0.5)
        >>> flow.add_rainfall(38.0)
        >>> round(flow.budget.water.pending, 6)    # 19 mm on each of 9 core cells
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
        counted = self._solver.outlet_section(self._node_code) is not None
        before = self._rain.pending_depth.copy() if counted else None
        volume = self._rain.fall(duration, flux)
        if counted and volume > 0.0:
            fallen = (self._rain.pending_depth - before) * self._rain.cell_area
            self._solver.credit_rain(fallen, self._node_code)
        return volume

    def _seed_rain(self, release=False):
        """The rain on the cells joins the flow (:meth:`.rain.Rain.join`).

        On wet cells it joins the particles there; a dry cell that has
        gathered the hold-back depth (every dry cell that holds any, with
        ``release``) starts a film of water particles, not relaxed: rain
        drops onto the flow as it comes.
        """
        self._rain.join(self._solver.particles, self._solver.geometry, self._node_code,
                        self._solver.physics.particle_volume)
        nodes, depth = self._rain.release() if release else self._rain.ready()
        if nodes.size:
            self._seed_layer(nodes, depth, np.zeros(nodes.size), None)
