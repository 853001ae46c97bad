"""Soil and water volume budgets, as users read them.

For each of soil and water (m3)::

    moving + bed + outflow + pending + runoff == initial_bed + added + external - removed

``released``, ``entrained`` and ``deposited`` are the cumulative transfers
between the bed and the flow; they appear on neither side because they move
volume from one store to another.
"""

from dataclasses import dataclass


@dataclass(frozen=True)
class VolumeBudget:
    """The budget of one material (soil or water), volumes in m3.

    Attributes
    ----------
    moving : float
        In moving particles now.
    bed : float
        In the bed columns now (for water: free water only).
    outflow : float
        Left through open boundaries since the start.
    initial_bed : float
        In the bed when the component was created.
    added : float
        Entered from outside: ``surface_water__depth`` (with the grid's sheet:
        what other components raised it by between calls), rain that ran off
        (pending or seeded), and the water that fills the pores of released
        soil (it moves saturated).
    external : float
        Net change of the bed made by other components between calls.
    pending : float
        Rain held back on the cells, not yet turned into particles (water only).
    runoff : float
        Water flowing on the grid as the sheet of runoff (``runoff_model="grid"``;
        water only): part of the flow, not held back.
    removed : float
        Water that other components took off the sheet between calls by
        lowering ``surface_water__depth`` (``runoff_model="grid"``, where that
        field is the sheet; e.g. Landlab's ``SoilInfiltrationGreenAmpt``);
        water they put there by raising it is ``added``. Water only.
    released, entrained, deposited : float
        Cumulative transfers bed -> flow (release, entrainment) and flow -> bed.
        ``released`` is all that a release set moving, the water that
        saturates its pores included (that water is also ``added``).
    """

    moving: float
    bed: float
    outflow: float
    initial_bed: float
    added: float
    external: float
    released: float
    entrained: float
    deposited: float
    pending: float = 0.0
    runoff: float = 0.0
    removed: float = 0.0

    @property
    def imbalance(self):
        """What the stores hold beyond what came in (m3); zero to round-off."""
        stores = self.moving + self.bed + self.outflow + self.pending + self.runoff
        return stores - (self.initial_bed + self.added + self.external - self.removed)

    @property
    def relative_error(self):
        """``|imbalance|`` relative to everything that ever entered the stores."""
        scale = abs(self.initial_bed) + abs(self.added) + abs(self.external)
        return abs(self.imbalance) / scale if scale > 0.0 else abs(self.imbalance)


@dataclass(frozen=True)
class Budget:
    """Soil and water budgets of a run.

    Examples
    --------
    >>> b = VolumeBudget(1.0, 2.0, 0.5, 3.5, 0.0, 0.0, 1.0, 0.0, 0.0)
    >>> Budget(soil=b, water=b).soil.imbalance
    0.0
    """

    soil: VolumeBudget
    water: VolumeBudget

    @property
    def relative_error(self):
        """The larger of the soil and water relative errors."""
        return max(self.soil.relative_error, self.water.relative_error)
