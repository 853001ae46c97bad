"""The paper's pair force (Eq. 2), its attractive branch's sign corrected.

Kept so that users can compare it with the default SPH pressure (docs/model.md
Section 3; the pair pass of :mod:`.sph` sums it with ``pressure_model="paper"``).
"""

from numba import njit

#: Stiffness of the paper's force on a hexagonal lattice, in units of g h0/d0:
#: the value at which it carries waves at sqrt(g h0) (docs/model.md Section 3;
#: tests/test_sph.py::test_paper_force_wave_speed_on_hexagonal_lattice).
PAPER_STIFFNESS = 2.134
#: Cut-off of the paper's force, in units of d0.
PAPER_CUTOFF = 1.5


@njit(cache=True, inline="always")
def paper_pair_force(r):
    """The paper's pair function F(r) of Eq. (2), attractive branch corrected.

    ``r`` is the distance in units of d0. F is continuous, ``F(1) = F(1.5) = 0``
    and its minimum is -0.0625 at r = 1.25 (docs/model.md Section 10.1).

    Examples
    --------
    >>> paper_pair_force(1.0), paper_pair_force(1.25), paper_pair_force(1.5)
    (0.0, -0.0625, 0.0)
    """
    if r < 1.0:
        return (1.0 - r) / (1.0 + r)
    if r < PAPER_CUTOFF:
        return (r - 1.25) ** 2 - 0.0625
    return 0.0
