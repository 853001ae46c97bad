r"""The bed on the grid: columns of static soil, one per node.

The bed is stable where it lies (docs/model.md Section 5): it never moves by
itself, whatever the slope. Its thickness is the grid's ``soil__depth`` and
its top is ``topographic__elevation``. Each column has two parts:

- the **in-situ** bed below, what ``soil__depth`` held before any flow: soil
  at the concentration it came with, and the free water of its pores
  (``bed_saturation`` of the pore space; the rest is air, or water held by
  suction, which no flow can use). Its strength is ``bed_critical_slope``;
- the **loose deposit** on top, left by flows: saturated (a particle that
  stops brings its soil and water) and as weak as ``critical_slope``.

Per node the columns keep the soil and free-water volumes of each part, so
that the budgets are exact. A static bed costs no particles.

The flow's exchange with the bed is in :mod:`landlab_debris.physics`: the
uptake by the paper's mixing (:mod:`.physics.entrainment`) or by the flow's
shear (:mod:`.physics.erosion`), the columns' top taken away
(:mod:`.physics.columns`), and particles at rest joining the bed
(:mod:`.physics.deposition`); :func:`take_back_deposit` gives a deposit
back to the flow as particles.
"""

import math

import numpy as np

from ..physics.columns import take_top


class Bed:
    """Soil and free-water bookkeeping of the bed columns.

    Parameters
    ----------
    thickness : ndarray
        The grid's ``soil__depth`` (m), updated in place.
    cell_area : float
        Plan area of a node's cell (m2).
    max_concentration : float
        Soil concentration of in-situ soil and of soil added from outside.
    saturation : float
        Fraction of the in-situ pore space filled with free water.
    loose : ndarray, optional
        Thickness (m) of loose deposit at the top of each column (saturated,
        at ``max_concentration``), e.g. left by an earlier run.

    Examples
    --------
    >>> import numpy as np
    >>> bed = Bed(np.array([1.0, 2.0]), 4.0, 0.6, 0.5)
    >>> round(bed.soil_volume(), 12), round(bed.water_volume(), 12)
    (7.2, 2.4)
    """

    def __init__(self, thickness, cell_area, max_concentration, saturation, loose=None):
        self.cell_area = float(cell_area)
        self.max_concentration = float(max_concentration)
        self.saturation = float(saturation)
        # NODATA (NaN) is allowed at closed nodes: no bed there
        thickness = _finite(thickness)
        # thickness of loose deposit on top (m), saturated at max_concentration
        self.loose = (np.zeros(thickness.size) if loose is None
                      else np.minimum(_finite(loose), thickness))
        self.loose_soil = max_concentration * self.loose * cell_area
        self.loose_water = (1.0 - max_concentration) * self.loose * cell_area
        in_situ = thickness - self.loose
        self.soil = max_concentration * in_situ * cell_area + self.loose_soil
        self.water = self.pore_water(in_situ) * cell_area + self.loose_water
        self.last_thickness = thickness.copy()

    def pore_water(self, thickness):
        """Free water (m3 per m2 of bed) of in-situ soil ``thickness`` (m) thick."""
        return self.saturation * (1.0 - self.max_concentration) * thickness

    def soil_volume(self):
        """Soil in the bed (m3)."""
        return float(self.soil.sum())

    def water_volume(self):
        """Free water in the bed (m3)."""
        return float(self.water.sum())

    def loose_thickness(self):
        """Thickness of loose deposit at the top of each column (m), read-only."""
        view = self.loose.view()
        view.flags.writeable = False
        return view

    def take(self, nodes, depth, thickness, elevation):
        """Remove ``depth`` (m) from the top of the columns at ``nodes``.

        Loose deposit goes first, then in-situ soil at its own concentration.
        Returns the soil and free-water volumes removed (m3); what the removed
        volume holds beyond them is pore space without free water.
        """
        taken = np.zeros((2, nodes.size))
        take_top(nodes, depth, thickness, elevation, self.soil, self.water, self.loose,
                 self.loose_soil, self.loose_water, taken)
        return taken[0], taken[1]

    def absorb_external_change(self, thickness):
        """Account for changes another component made to the bed since our last write.

        Gains are in-situ soil at ``max_concentration`` with its pore water
        (regolith); losses are taken from the top of the column. Returns the
        soil and water volumes added (negative for a loss).
        """
        change = _finite(thickness) - _finite(self.last_thickness)
        changed = np.flatnonzero(change)
        if changed.size == 0:
            return 0.0, 0.0
        d = change[changed]
        soil_before = self.soil_volume()
        water_before = self.water_volume()
        gain = changed[d > 0.0]
        self.soil[gain] += self.max_concentration * d[d > 0.0] * self.cell_area
        self.water[gain] += self.pore_water(d[d > 0.0]) * self.cell_area
        loss = changed[d < 0.0]
        if loss.size:
            # undo the change, then take it off the top as the flow would
            restored = self.last_thickness.copy()
            restored[gain] = thickness[gain]
            elevation = np.zeros_like(restored)
            self.take(loss, -d[d < 0.0], restored, elevation)
        return self.soil_volume() - soil_before, self.water_volume() - water_before

    def remember(self, thickness):
        """Store the thickness we wrote, to detect outside changes next time."""
        self.last_thickness[:] = thickness

    # -- saved state (landlab_debris.component.state) -----------------------------------
    #: The node arrays that make up the bed's state.
    STATE_ARRAYS = ("soil", "water", "loose", "loose_soil", "loose_water", "last_thickness")

    def save_state(self):
        """The bed's state: a dict of copies of its node arrays (:attr:`STATE_ARRAYS`)."""
        return {name: getattr(self, name).copy() for name in self.STATE_ARRAYS}

    def restore_state(self, state):
        """Set the bed from a dict of :meth:`save_state`.

        Every array is checked (present, one finite value per node) before
        any is written: on ``ValueError`` the bed is unchanged.
        """
        from .checks import require_state

        shape = self.soil.shape
        checked = require_state(state, "bed", {name: shape for name in self.STATE_ARRAYS})
        for name, values in checked.items():
            getattr(self, name)[:] = values


def _finite(thickness):
    """``thickness`` with its non-finite values (NODATA at closed nodes) as zero."""
    if np.all(np.isfinite(thickness)):
        return thickness
    return np.where(np.isfinite(thickness), thickness, 0.0)


def take_back_deposit(nodes, thickness, elevation, bed_soil, bed_water, loose, loose_soil,
                      loose_water, deposit, x0, y0, dx, ncols, particle_volume,
                      smallest=0.1, shift=0):
    """Take this event's loose deposit at ``nodes`` off the bed, as particles at rest.

    Each node gives ``min(deposit, loose)`` (m) of loose deposit (its soil and
    water in proportion), as ``max(1, round(volume / particle_volume))``
    particles on a regular sub-lattice of its cell, shifted within a
    sub-cell by a point of a golden-ratio sequence that ``shift`` (the
    component passes the event time in ms) picks, so that particles taken
    back at one node at different times do not coincide (coincident
    particles exert no pressure on each other); a node whose share is
    below ``smallest`` of a particle's volume keeps it. Returns the
    particles' x, y, volume, soil and depth (arrays), and the soil and water
    (m3) taken.
    """
    cell_area = dx * dx
    t = np.minimum(deposit[nodes], loose[nodes])
    keep = t * cell_area >= smallest * particle_volume
    nodes = nodes[keep]
    t = t[keep]
    if nodes.size == 0:
        empty = np.zeros(0)
        return empty, empty, empty, empty, empty, 0.0, 0.0
    fraction = t / loose[nodes]
    soil = fraction * loose_soil[nodes]
    water = fraction * loose_water[nodes]
    whole = fraction >= 1.0 - 1e-12
    loose_soil[nodes] = np.where(whole, 0.0, loose_soil[nodes] - soil)
    loose_water[nodes] = np.where(whole, 0.0, loose_water[nodes] - water)
    loose[nodes] = np.where(whole, 0.0, loose[nodes] - t)
    bed_soil[nodes] = np.maximum(bed_soil[nodes] - soil, 0.0)
    bed_water[nodes] = np.maximum(bed_water[nodes] - water, 0.0)
    thickness[nodes] = np.maximum(thickness[nodes] - t, 0.0)
    elevation[nodes] -= t
    deposit[nodes] -= t
    counts = np.maximum(1, np.rint(t * cell_area / particle_volume)).astype(np.int64)
    xs, ys, vs, ss, hs = [], [], [], [], []
    golden = 0.5 * (math.sqrt(5.0) - 1.0)
    for j, (node, k, depth, s, w) in enumerate(zip(nodes, counts, t, soil, water)):
        m = int(math.ceil(math.sqrt(k)))
        u = ((shift + j + 1) * golden) % 1.0 - 0.5
        v = ((shift + j + 1) * golden * golden) % 1.0 - 0.5
        a = (np.arange(k) % m + 0.5 + 0.8 * u) / m - 0.5
        b = (np.arange(k) // m + 0.5 + 0.8 * v) / m - 0.5
        xs.append(x0 + (node % ncols + a) * dx)
        ys.append(y0 + (node // ncols + b) * dx)
        vs.append(np.full(k, (s + w) / k))
        ss.append(np.full(k, s / k))
        hs.append(np.full(k, depth))
    return (np.concatenate(xs), np.concatenate(ys), np.concatenate(vs), np.concatenate(ss),
            np.concatenate(hs), float(soil.sum()), float(water.sum()))
