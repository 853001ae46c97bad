"""The particle state: a structure of arrays that grows by batches.

All per-particle floats live in one 2-D array, one contiguous row per
quantity, so that kernels read each quantity as a contiguous vector and a
compaction moves every quantity in one pass. Capacity grows geometrically when
particles are added; nothing is allocated per time step.
"""

import numpy as np

from ..physics.bundles import (  # noqa: F401  (the rows, named where the particles are)
    AX,
    AY,
    DEPTH,
    N_QUANTITIES,
    REST_TIME,
    SOIL,
    SOIL_GAIN,
    VOLUME,
    VX,
    VY,
    X,
    Y,
)
from ..physics.particle_arrays import permute_columns
from ..physics.neighbours import fill_cell_list


class ParticleSet:
    """Moving particles of soil-water mixture.

    Each particle has a position and velocity in the horizontal plane (m,
    m/s), a volume of mixture (m3) of which ``soil`` is soil (so that its
    concentration is ``soil / volume``), its kernel depth (m), its pressure
    acceleration (m/s2), the time it has been held at rest (s) and the rate
    at which mixing with its neighbours brings it soil (m3/s).

    Examples
    --------
    >>> import numpy as np
    >>> p = ParticleSet()
    >>> p.append(np.array([1.0, 2.0]), np.array([0.0, 0.0]),
    ...          np.array([0.5, 0.5]), np.array([0.3, 0.0]))
    >>> p.n, p.soil_volume, p.water_volume
    (2, 0.3, 0.7)
    """

    def __init__(self, capacity=1024):
        self._data = np.zeros((N_QUANTITIES, max(int(capacity), 1)))
        self._state = np.zeros(self._data.shape[1], dtype=np.int8)
        self.n = 0

    @property
    def capacity(self):
        """Number of particles the arrays can hold without growing."""
        return self._data.shape[1]

    @property
    def data(self):
        """The (quantity, particle) array, capacity wide (kernels only)."""
        return self._data

    @property
    def state(self):
        """Per-particle state codes written by the time step (kernels only)."""
        return self._state

    def row(self, quantity):
        """Writable view of one quantity for the first ``n`` particles."""
        return self._data[quantity, : self.n]

    def reserve(self, capacity):
        """Grow the arrays to hold at least ``capacity`` particles."""
        if capacity <= self.capacity:
            return
        # modest growth: the particle arrays are most of the memory
        new_capacity = max(int(capacity), int(1.25 * self.capacity))
        data = np.zeros((N_QUANTITIES, new_capacity))
        data[:, : self.n] = self._data[:, : self.n]
        state = np.zeros(new_capacity, dtype=np.int8)
        state[: self.n] = self._state[: self.n]
        self._data = data
        self._state = state

    def append(self, x, y, volume, soil, vx=None, vy=None):
        """Add particles at rest (or with the given velocity)."""
        k = len(x)
        self.reserve(self.n + k)
        s = slice(self.n, self.n + k)
        self._data[:, s] = 0.0
        self._data[X, s] = x
        self._data[Y, s] = y
        self._data[VOLUME, s] = volume
        self._data[SOIL, s] = soil
        if vx is not None:
            self._data[VX, s] = vx
            self._data[VY, s] = vy
        self._state[s] = 0
        self.n += k

    def extend(self, other):
        """Append all particles of another set, keeping their state."""
        k = other.n
        self.reserve(self.n + k)
        self._data[:, self.n : self.n + k] = other._data[:, :k]
        self._state[self.n : self.n + k] = other._state[:k]
        self.n += k

    def sort_by_cell(self, cell_size, scratch, cell_work):
        """Reorder the particles by square cells of ``cell_size`` (m).

        Neighbours then sit close in memory, so the neighbour loops stream
        through the arrays instead of jumping around them. ``scratch`` is a
        work vector of at least ``n`` floats and ``cell_work`` a (2, >= n)
        integer work array.
        """
        if self.n < 2:
            return
        order = cell_work[1]
        fill_cell_list(self._data[X], self._data[Y], self.n, cell_size, cell_work[0], order)
        permute_columns(self._data, self._state, self.n, order, scratch)

    def split(self, parents, offset_x, offset_y):
        """Split each of ``parents`` into two halves, ``offset`` (m) either side of it.

        Each half keeps the parent's velocity, concentration, depth and
        state, so volume, soil and momentum are kept exactly; the second half
        of each is appended at the end.
        """
        k = len(parents)
        if k == 0:
            return
        self.reserve(self.n + k)
        new = slice(self.n, self.n + k)
        self._data[:, new] = self._data[:, parents]
        self._state[new] = self._state[parents]
        for rows in (parents, new):
            self._data[VOLUME, rows] *= 0.5
            self._data[SOIL, rows] *= 0.5
        self._data[X, parents] -= offset_x
        self._data[Y, parents] -= offset_y
        self._data[X, new] += offset_x
        self._data[Y, new] += offset_y
        self.n += k

    @property
    def soil_volume(self):
        """Total soil volume of the particles (m3)."""
        return float(self._data[SOIL, : self.n].sum())

    @property
    def water_volume(self):
        """Total water volume of the particles (m3)."""
        return float(self._data[VOLUME, : self.n].sum() - self._data[SOIL, : self.n].sum())

    def views(self):
        """Read-only views of the particle state, keyed by name."""
        out = {}
        for name, q in (("x", X), ("y", Y), ("vx", VX), ("vy", VY), ("volume", VOLUME),
                        ("depth", DEPTH)):
            out[name] = self._data[q, : self.n]
        vol = self._data[VOLUME, : self.n]
        out["c"] = self._data[SOIL, : self.n] / np.where(vol > 0.0, vol, 1.0)
        out["moving"] = self._state[: self.n] == 0
        for value in out.values():
            value.flags.writeable = False
        return out
