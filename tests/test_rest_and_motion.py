"""Rest and motion thresholds: docs/model.md Section 10, checks 2 and 9."""

import math

import numpy as np
import pytest
from landlab import RasterModelGrid

from cases import COURANT, HALF_COURANT, flat_grid, interior_speed, plane, release
from landlab_debris import DebrisFlowParticles


def release_block(grid, x_lo, x_hi, thickness):
    """Soil of the given thickness on a block of core nodes, all released."""
    core = grid.status_at_node == 0
    block = (grid.x_of_node >= x_lo) & (grid.x_of_node <= x_hi) & core
    release(grid, block, thickness)
    return block


def lake_at_rest(per_cell, **keywords):
    """A 1 m lake on a closed 22 x 22 flat grid, seeded at ``per_cell`` particles per cell."""
    grid = flat_grid((22, 22))
    water = grid.add_zeros("surface_water__depth", at="node")
    water[grid.core_nodes] = 1.0
    return grid, DebrisFlowParticles(grid, particle_height=1.0 / per_cell,
                                     runoff_model="particles", **keywords)


@pytest.mark.parametrize("per_cell", [1, 1.6, 2, 3, 4])
def test_lake_at_rest_stays_at_rest(per_cell):
    """A 1 m lake at rest stays so, whatever the number of particles per cell.

    (1.6 per cell rounds to 2 particles of 0.5 m3 each: particle volumes are
    set so that each cell's volume is exact.)
    """
    grid, flow = lake_at_rest(per_cell)
    for _ in range(6):
        flow.run_one_step(10.0)
    p = flow.particles
    assert np.max(np.hypot(p["vx"], p["vy"])) < 1e-3
    # the seeded, relaxed layer reads its true depth within 5 %
    assert abs(np.mean(p["depth"]) - 1.0) < 0.05
    depth = grid.at_node["debris_flow__flow_depth"][grid.core_nodes]
    assert np.all(np.abs(depth - 1.0) < 0.05)
    assert np.all(grid.at_node["surface_water__depth"] == 0.0)
    assert flow.budget.water.moving == pytest.approx(400.0, rel=1e-12)
    assert flow.budget.relative_error < 1e-9


@pytest.mark.parametrize("courant", [COURANT, HALF_COURANT])
@pytest.mark.parametrize("per_cell", [1, 2])
def test_a_lake_at_one_or_two_particles_per_cell_stays_at_rest_for_minutes(per_cell, courant):
    """Three minutes of a lake at rest at the fewest particles per cell.

    There the smoothing length follows the depth (H = sqrt(2 V / h) = 1.4 m
    and 1 m, the fixed one 1 m), and a depth carried over the move at the
    velocities before the step, not those the particles move with, let
    the lake ripple: at ``courant_number`` 0.4 it reached 2e-2 m/s after
    100 s and 0.6 m/s after 150 s at one particle per cell, 6e-3 m/s at
    two; at 0.3 still 5e-3 m/s after 150 s. The one-minute test above did
    not see it. Now it stays near 1e-4 m/s, as at 0.1.
    """
    _, flow = lake_at_rest(per_cell, courant_number=courant)
    speeds = []
    for _ in range(6):
        flow.run_one_step(30.0)
        p = flow.particles
        speeds.append(float(np.max(np.hypot(p["vx"], p["vy"]))))
    assert max(speeds) < 1e-3, speeds
    assert flow.budget.relative_error < 1e-9


@pytest.mark.parametrize("gradient, moves", [(0.25, False), (0.5, True)])
def test_released_layer_moves_only_above_critical_slope(gradient, moves):
    grid = plane((12, 40), gradient)
    block = release_block(grid, 10, 30, 0.5)
    flow = DebrisFlowParticles(grid, critical_slope=0.35, particle_height=0.25)
    x_start = grid.x_of_node[block].mean()
    flow.run_one_step(0.05)
    x_start = np.average(flow.particles["x"], weights=flow.particles["volume"])
    flow.run_one_step(3.0)
    p = flow.particles
    if not moves:
        # (edge particles pushed out by the pressure creep a few seconds over
        # the deposit's rim, whose surface is near i_cr)
        flow.run_one_step(12.0)
    if moves:
        assert flow.number_of_particles > 0
        x_now = np.average(p["x"], weights=p["volume"])
        assert x_start - x_now > 2.0  # slid at least two cells downhill
    else:
        # everything stopped and joined the bed again, where it was released;
        # only the edges, whose surface (bed + flow) is steeper than i_cr,
        # slump by a few cells
        assert flow.number_of_particles == 0
        deposit = grid.at_node["debris_flow__deposit_thickness"]
        moved_out = deposit[~block].sum() / deposit.sum()
        assert moved_out < 0.05
        # (a particle that stops spreads over the nodes under its kernel,
        # support 2 d0 = 2 m)
        assert grid.x_of_node[deposit > 0].min() > 10 - 4 - 2
        assert grid.at_node["soil__depth"].sum() == pytest.approx(0.5 * block.sum(), rel=1e-12)
    assert flow.budget.relative_error < 1e-9


def test_unreleased_soil_stays_put_on_any_slope():
    """1 m of soil on a 45-degree slope with no release and no water."""
    grid = plane((10, 10), 1.0, closed=False)
    grid.at_node["soil__depth"][:] = 1.0
    grid.at_node["topographic__elevation"] += 1.0
    before = {k: grid.at_node[k].copy() for k in ("soil__depth", "topographic__elevation")}
    flow = DebrisFlowParticles(grid, critical_slope=0.2)
    for _ in range(60):
        flow.run_one_step(1.0)
    for name, values in before.items():
        np.testing.assert_array_equal(grid.at_node[name], values)
    assert flow.number_of_particles == 0


@pytest.mark.parametrize("yield_exponent, tolerance", [(0.0, 1e-3), (0.01, 0.03)])
def test_block_on_steep_plane_has_coulomb_acceleration(yield_exponent, tolerance):
    """A wide block on a 30-degree plane, i_cr = tan 20, n = 0 (docs/model.md 10.2).

    The interior accelerates horizontally at g cos(phi)(sin(phi) - cos(phi) i_cr);
    with the default m = 0.01 the factor |v|**m shifts it by about 1.5 %.
    """
    phi = math.radians(30.0)
    icr = math.tan(math.radians(20.0))
    grid = plane((12, 80), math.tan(phi))
    release_block(grid, 40, 75, 1.0)
    flow = DebrisFlowParticles(grid, manning_n=0.0, critical_slope=icr, particle_height=0.5,
                               settle_time=100.0, yield_exponent=yield_exponent)
    flow.run_one_step(1.0)
    v1, t1 = interior_speed(flow), flow.flow_time  # (the particles' own clock)
    flow.run_one_step(1.0)
    v2, t2 = interior_speed(flow), flow.flow_time
    expected = -9.81 * math.cos(phi) * (math.sin(phi) - math.cos(phi) * icr)
    assert (v2 - v1) / (t2 - t1) == pytest.approx(expected, rel=tolerance)
    assert flow.budget.relative_error < 1e-9


def test_small_slope_form_overstates_steep_acceleration():
    """The alternative gravity model gives g (tan(phi) - i_cr), as documented."""
    phi = math.radians(30.0)
    icr = math.tan(math.radians(20.0))
    grid = plane((12, 80), math.tan(phi))
    release_block(grid, 40, 75, 1.0)
    flow = DebrisFlowParticles(grid, manning_n=0.0, critical_slope=icr, particle_height=0.5,
                               settle_time=100.0, yield_exponent=0.0,
                               gravity_model="small_slope")
    flow.run_one_step(1.0)
    v1, t1 = interior_speed(flow), flow.flow_time
    flow.run_one_step(1.0)
    v2, t2 = interior_speed(flow), flow.flow_time
    assert (v2 - v1) / (t2 - t1) == pytest.approx(-9.81 * (math.tan(phi) - icr), rel=1e-3)


def test_slow_start_on_a_plane_just_steeper_than_critical_is_not_rest():
    """Soil released on a slope a little above i_cr accelerates slowly, and slides.

    A particle slower than the rest speed counts as at rest only where the bed
    cannot let it slide away; here it can (slope 0.3 > i_cr 0.25, 5 m cells).
    """
    grid = RasterModelGrid((60, 30), xy_spacing=5.0)
    grid.add_field("topographic__elevation", 0.3 * grid.y_of_node, at="node")
    grid.add_ones("soil__depth", at="node")
    release = grid.add_zeros("debris_flow__release_thickness", at="node")
    block = (grid.y_of_node > 220) & (grid.status_at_node == 0)
    release[block] = 1.0
    flow = DebrisFlowParticles(grid, manning_n=0.1, critical_slope=0.25)
    y_start = grid.y_of_node[block].mean()
    for _ in range(10):
        flow.run_one_step(1.0)
    budget = flow.budget.soil
    # only the tail, where the block's own pressure gradient opposes gravity,
    # stops; before the rest rule looked at the bed, all of it did within 2 s
    assert budget.deposited < 0.25 * budget.released
    assert flow.number_of_particles > 0
    assert np.average(flow.particles["y"], weights=flow.particles["volume"]) < y_start - 5.0
    assert flow.budget.relative_error < 1e-9
