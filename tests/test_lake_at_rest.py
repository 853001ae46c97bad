"""A lake with a flat surface over a tilted bed stays at rest (issue 21, docs/model.md Section 3).

Closed 20 x 20 node boxes of 1 m cells, the bed tilted along x, water to a
level 1 m above the highest core node (1 m deep at the shallow end), Manning
n 0.03, the default slope projection, ``pressure_model="balanced"`` (its
default fixed smoothing length). Measured on 20 Dec 2026, largest speed after
60 s / 10 minutes at 1, 2 and 4 particles per cell (at the shallow end; the
deep end of the 20 % lake holds 18): 1 % 9.6e-6 / 1.9e-5, 8.4e-5 / 1.1e-4,
6.8e-4 / 6.8e-4 m/s; 5 % 8.4e-5 / 4.0e-5, 9.3e-5 / 8.4e-5, 3.1e-4 / 4.3e-4;
20 % 5.3e-5 / 1.5e-4, 1.8e-4 / 1.1e-4, 2.3e-4 / 2.3e-4 (medians 8e-6 to
8e-5). The four-per-cell lakes over 5 % and 20 % are still since the
relaxation waits 4,000 steps for progress and a seeded particle stays in its
cell (docs/model.md Section 3; they moved at 1.7e-2 and 1.6e-2 m/s before).
With ``pressure_model="sph"`` the same lakes reached 4.5e-3 to 0.45 m/s after
60 s, and 2.7e-3 to 6.5 m/s after 10 minutes. The bound is the issue's 1e-3
m/s, on the fastest particle, not the median. Not covered, and failing: the
same lakes in a box half as wide (10 x 20 nodes) pass at every tilt and count
but 5 % at four per cell, whose relaxation reaches 3e-6 g and which still
moves at 2.8e-3 m/s after a minute and 1.3e-2 after ten: a growth from
1.6e-4 at 10 s, e-folding in about 25 s, the same at ``courant_number`` 0.2 (so
of the operator, not the step), which starts in the deep corner, 7 particles
per cell, and saturates at 1-2e-2 (seed 1: 4e-3); the 20 % lake there is at
9.3e-4 after ten. A lake whose
shoreline lies inside the domain (a bowl, :func:`bowl_lake`) is not at rest
either: its tests below hold the speeds it reaches today, and the issue's
bound is kept as an expected failure.
"""

import functools

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_debris import DebrisFlowParticles

STILL = 1e-3  # m/s, the bound


def tilted_lake(gradient, per_cell, shape=(20, 20), **kw):
    """A closed box tilted at ``gradient`` along x, flooded 1 m above its highest core node."""
    grid = RasterModelGrid(shape, xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    z = gradient * grid.x_of_node
    grid.add_field("topographic__elevation", z, at="node")
    grid.add_zeros("soil__depth", at="node")
    water = grid.add_zeros("surface_water__depth", at="node")
    core = grid.core_nodes
    water[core] = z[core].max() + 1.0 - z[core]
    flow = DebrisFlowParticles(grid, particle_height=1.0 / per_cell, manning_n=0.03,
                               pressure_model="balanced", runoff_model="particles", **kw)
    return grid, flow, float(water.sum())  # 1 m2 cells


def bowl_lake(per_cell, shape=(20, 20), curvature=0.01, level=0.5, **kw):
    """A lake in a closed box over the bowl ``z = curvature r**2``, its surface at ``level``.

    ``r`` from the centre of the box; the shoreline is the circle ``r =
    sqrt(level / curvature)`` (7.07 m), 1.4 cells inside the core nodes at its
    nearest. ``surface_water__depth`` is ``level - z`` where positive, seeded
    by the component itself (one particle at least per wet cell, ``per_cell``
    at the deepest: ``particle_height = level / per_cell``).
    """
    grid = RasterModelGrid(shape, xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    centre_x = 0.5 * (shape[1] - 1)
    centre_y = 0.5 * (shape[0] - 1)
    z = curvature * ((grid.x_of_node - centre_x) ** 2 + (grid.y_of_node - centre_y) ** 2)
    grid.add_field("topographic__elevation", z, at="node")
    grid.add_zeros("soil__depth", at="node")
    water = grid.add_zeros("surface_water__depth", at="node")
    core = grid.core_nodes
    water[core] = np.maximum(level - z[core], 0.0)
    flow = DebrisFlowParticles(grid, particle_height=level / per_cell, manning_n=0.03,
                               pressure_model="balanced", runoff_model="particles", **kw)
    return grid, flow, float(water.sum())  # 1 m2 cells


def largest_speed(flow):
    p = flow.particles
    return float(np.hypot(p["vx"], p["vy"]).max())


CASES = [(g, k) for g in (0.01, 0.05, 0.2) for k in (1, 2, 4)]


@functools.cache
def _lake(gradient, per_cell):
    grid, flow, volume = tilted_lake(gradient, per_cell)
    return {"flow": flow, "volume": volume, "speed": {}}


def tilted_lake_after(gradient, per_cell, duration):
    """The lake of :func:`tilted_lake` and its largest speed after ``duration`` s.

    One lake per case, run on from a minute to ten (the relaxation of the
    deepest, 18 particles per cell, takes longest); the speed at each time is
    kept when it is reached, whatever order the tests ask in.
    """
    lake = _lake(gradient, per_cell)
    flow = lake["flow"]
    for time in (60.0, 600.0):
        if time > duration:
            break
        if time not in lake["speed"]:
            flow.run_one_step(time - flow.time)
            lake["speed"][time] = largest_speed(flow)
    return lake, lake["speed"][duration]


@pytest.mark.parametrize("duration", [60.0, pytest.param(600.0, marks=pytest.mark.slow)],
                         ids=["a minute", "ten minutes"])
@pytest.mark.parametrize("gradient, per_cell", CASES)
def test_tilted_lake_is_still(gradient, per_cell, duration):
    lake, speed = tilted_lake_after(gradient, per_cell, duration)
    flow = lake["flow"]
    print(f"lake over {gradient:.0%} at {per_cell} per cell, after {duration:g} s: "
          f"largest speed {speed:.1e} m/s")
    assert speed < STILL
    assert flow.particles["volume"].sum() == pytest.approx(lake["volume"], rel=1e-12)
    assert flow.budget.water.outflow == 0.0


def test_the_steep_lake_needs_the_lake_lift():
    """Over 20 % the projected form alone leaves a flat lake 0.07 m/s2 (g cos2 sin2 |b|).

    With the lift of :func:`.physics.integrate.lake_lift` switched off the
    same lake is not still after a minute (measured: median 4.7e-2, largest
    0.14 m/s; over 5 % 9.5e-4 and 2.3e-3), with it it is (above).
    """
    import landlab_debris.solver.solver as solver_module

    grid, flow, _ = tilted_lake(0.2, 1)
    physics = flow._solver.physics
    assert physics.surface_pressure
    original = solver_module.advance

    def without_lift(*args):
        return original(*args[:-1], False)

    solver_module.advance = without_lift
    try:
        flow.run_one_step(60.0)
    finally:
        solver_module.advance = original
    assert largest_speed(flow) > 10 * STILL


@pytest.fixture
def balanced(monkeypatch):
    """The component with ``pressure_model="balanced"``, in the other tests' set-ups."""
    import functools

    import test_deposits_and_incline
    import test_rest_and_motion

    made = functools.partial(DebrisFlowParticles, pressure_model="balanced")
    for module in (test_deposits_and_incline, test_rest_and_motion):
        monkeypatch.setattr(module, "DebrisFlowParticles", made)
    return test_deposits_and_incline, test_rest_and_motion


def test_the_balanced_block_slides_as_the_coulomb_block(balanced):
    """docs/model.md check 2 with ``"balanced"``: the lift is 0 for a sheet parallel to its bed."""
    balanced[1].test_block_on_steep_plane_has_coulomb_acceleration(0.0, 1e-3)


def test_the_balanced_dam_break_on_an_incline_follows_mangeney(balanced):
    """docs/model.md check 13 with ``"balanced"``, d0 = 1 m: within 5 % at 3 and 4 s.

    Measured: +1.0 % and -1.2 % (the default form: +1.9 % and -1.3 %).
    """
    for found, exact in balanced[0].mangeney_contour(1.0, 1.0, 30.0, (3.0, 4.0)):
        assert found == pytest.approx(exact, rel=0.05)


#: Largest speed (m/s) the bowl's lake reaches today after a minute
#: (:func:`test_the_bowl_keeps_its_water_and_the_speeds_it_reaches`).
BOWL_REACHED = 0.5


@functools.cache
def bowl_after_a_minute(per_cell):
    """The bowl's lake after 60 s, run once for the guard and the expected failure."""
    grid, flow, volume = bowl_lake(per_cell)
    flow.run_one_step(60.0)
    return flow, volume


@pytest.mark.parametrize("per_cell", [1, 2, 4])
def test_the_bowl_keeps_its_water_and_the_speeds_it_reaches(per_cell):
    """A lake whose shoreline lies inside the box: volume exact, and the bound reached.

    Not at rest (docs/model.md Section 3, "A shoreline inside the domain"):
    measured on 20 Dec 2026 (fixed smoothing length, the default seed),
    largest speed after 60 s at 1 / 2 / 4 particles per cell 0.17 / 0.41 /
    0.22 m/s (medians 0.033 / 0.066 / 0.057), after 10 minutes 0.35 / 0.42 /
    0.57 (0.080 / 0.089 / 0.11); with ``pressure_model="sph"`` 0.68 / 0.40 /
    0.40 and 0.88 / 0.70 / 0.40. The bound is the minute's figures with a
    margin (``BOWL_REACHED``): a guard against the rim getting worse, not the
    issue's 1e-3 m/s, which :func:`test_the_bowl_is_still` keeps. (The
    ten-minute guard was dropped on 20 Dec 2026 to keep the suite inside its
    time: it guarded a failure, not a result.)
    """
    flow, volume = bowl_after_a_minute(per_cell)
    assert flow.particles["volume"].sum() == pytest.approx(volume, rel=1e-12)
    assert flow.budget.water.outflow == 0.0
    assert largest_speed(flow) < BOWL_REACHED


@pytest.mark.xfail(strict=True, reason="issue 21: the shoreline of the bowl is not balanced "
                   "(docs/model.md Section 3): 0.17 / 0.41 / 0.22 m/s after 60 s")
@pytest.mark.parametrize("per_cell", [1, 2, 4])
def test_the_bowl_is_still(per_cell):
    """The issue's bound over the bowl, after a minute: an expected failure until it holds."""
    flow, _ = bowl_after_a_minute(per_cell)
    assert largest_speed(flow) < STILL
