"""Rain joins the flow as it falls, is released when it stops, and still water is still.

These are the rules of ``runoff_model="particles"``, where runoff waits on its cell until
it joins the particles (the grid's sheet: tests/test_grid_runoff.py).

Rain on a wet cell (one the flow covers on the grid's kernel) joins the
particles there at the next rain tick; a dry cell holds back at most
``rain_particle_depth``; when the rain stops, whatever is held back enters the
flow at the next call (landlab_debris/rain.py).
"""

import numpy as np
import pytest

from cases import flat_grid, plane
from landlab_debris import DebrisFlowParticles
from landlab_debris.component.events import STILL_WATER_SPEED
from landlab_debris.solver.particles import ParticleSet

#: mm/hr for 10 minutes: 8.3 mm, of which the 5 mm hold-back of a dry cell
#: is 60 % (what a cell held back for ever before rain joined wet cells).
INTENSITY = 50.0
STORM = 600.0
HOLD_BACK = 0.005


def raining_plane(dx=5.0, shape=(12, 42), gradient=0.1):
    """A plane draining to its open foot (x = 0) under the storm."""
    grid = plane(shape, gradient, dx=dx, open_foot=True)
    flow = DebrisFlowParticles(grid, manning_n=0.05, rainfall_intensity=INTENSITY,
                               rain_particle_depth=HOLD_BACK, diffusion_coefficient=0.0,
                               particle_height=0.05, runoff_model="particles")
    return grid, flow


@pytest.mark.parametrize("call", [30.0, 120.0])
def test_a_storm_joins_the_flow_and_nothing_is_kept_when_it_stops(call):
    """At the storm's end at most 2 % of its rain is pending; one call after it, none.

    Before rain joined wet cells, 4 of the storm's 10 minutes (the rain after
    the 5 mm hold-back was first reached at 6 minutes) were pending at its
    end, and the last of it for ever.
    """
    grid, flow = raining_plane()
    for _ in range(int(round(STORM / call))):
        flow.run_one_step(call)
        # no cell holds back more than the hold-back depth
        assert flow.budget.water.pending <= HOLD_BACK * grid.dx**2 * grid.number_of_core_nodes
    rain = INTENSITY * 1e-3 / 3600.0 * STORM * grid.dx**2 * grid.number_of_core_nodes
    assert flow.budget.water.added == pytest.approx(rain, rel=1e-12)
    assert flow.budget.water.pending <= 0.02 * rain
    flow.rainfall_intensity = 0.0
    flow.run_one_step(call)
    assert flow.budget.water.pending == 0.0
    assert flow.budget.relative_error < 1e-12


def test_rain_on_wet_cells_joins_at_once_and_the_particles_stay_fine_enough():
    """Rain on a sheet joins it at each tick, and splits what grows too large.

    A 1 cm lake on a flat closed grid, two particles of 2e-2 m3 a cell, under
    1200 mm/hr for a minute less half a second (19.8 mm, twice its depth):
    every cell is wet, so nothing is pending at a tick, and no particle grows
    past twice the hold-back volume of a cell (4e-2 m3; without splitting
    they would hold 6e-2). (That rain keeps a
    particle's momentum, and the shares of a node's rain add up to it, is
    :func:`.physics.rainfall.join_runoff`'s doctest.)
    """
    grid = flat_grid((12, 12), dx=2.0)
    water = grid.add_zeros("surface_water__depth", at="node")
    water[grid.core_nodes] = 0.01
    flow = DebrisFlowParticles(grid, manning_n=0.0, rainfall_intensity=0.0,
                               rain_particle_depth=HOLD_BACK, particle_height=0.005,
                               runoff_model="particles")
    flow.run_one_step(0.5)  # the lake joins the flow
    flow.rainfall_intensity = 1200.0
    flow.run_one_step(59.5)  # to t = 60 s, a rain tick: all of its rain has joined
    assert flow.budget.water.pending == 0.0
    lake = grid.number_of_core_nodes * grid.dx**2 * (0.01 + 1200.0 / 3.6e6 * 59.5)
    assert flow.budget.water.moving == pytest.approx(lake, rel=1e-12)
    volume = flow.particles["volume"]
    assert volume.max() <= 2.0 * HOLD_BACK * grid.dx**2
    assert flow.budget.relative_error < 1e-12


def test_split_keeps_volume_soil_and_momentum():
    p = ParticleSet()
    p.append(np.array([1.0, 5.0]), np.array([2.0, 2.0]), np.array([2.0, 4.0]),
             np.array([0.5, 0.0]), vx=np.array([1.0, -2.0]), vy=np.array([0.0, 3.0]))
    before = {k: v.copy() for k, v in p.views().items()}
    p.split(np.array([1]), np.array([0.25]), np.array([-0.5]))
    after = p.views()
    assert p.n == 3
    assert after["volume"].tolist() == [2.0, 2.0, 2.0]
    assert p.soil_volume == 0.5
    assert (after["volume"] * after["vx"]).sum() == (before["volume"] * before["vx"]).sum()
    assert (after["volume"] * after["vy"]).sum() == (before["volume"] * before["vy"]).sum()
    assert after["x"].tolist() == [1.0, 4.75, 5.25]
    assert after["y"].tolist() == [2.0, 2.5, 1.5]


def test_still_water_is_still_and_runoff_is_not():
    """A lake in a closed flat basin is at rest with its particles; draining runoff is not."""
    grid = flat_grid((12, 12))
    water = grid.add_zeros("surface_water__depth", at="node")
    water[grid.core_nodes] = 0.5
    lake = DebrisFlowParticles(grid, particle_height=0.5, runoff_model="particles")
    elapsed, at_rest = lake.run_until_rest(60.0, dt=5.0)
    assert at_rest and elapsed == 5.0
    assert not lake.is_moving and lake.moving_volume == pytest.approx(50.0, rel=1e-12)
    speeds = np.hypot(lake.particles["vx"], lake.particles["vy"])
    assert speeds.max() < STILL_WATER_SPEED

    _, runoff = raining_plane()
    runoff.run_one_step(STORM)
    assert runoff.is_moving
    with pytest.warns(RuntimeWarning, match="still moving"):
        _, at_rest = runoff.run_until_rest(10.0, dt=5.0)
    assert not at_rest
