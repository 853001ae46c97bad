"""Rain and step 1 of the two-step method (docs/model.md Section 8)."""

import numpy as np
import pytest
from landlab import RasterModelGrid

from cases import COURANT, HALF_COURANT, flat_grid, plane
from landlab_debris import DebrisFlowParticles
from landlab_debris.workflows.loose_deposit import settle_loose_deposit, steepest_descent


def rain_in(grid, flow):
    """Every volume store of the water budget, and what rain brought (m3)."""
    b = flow.budget.water
    return b.moving + b.bed + b.outflow + b.pending + b.runoff - b.initial_bed, b.added


@pytest.mark.parametrize("model", ["particles", "grid"])
@pytest.mark.parametrize("how", ["constant", "field", "hyetograph", "runoff"])
def test_rain_in_is_water_out_plus_pending(how, model):
    """Rain in = water in particles + bed + outflow + pending (or on the grid's sheet), to
    1e-9."""
    grid = plane((10, 20), 0.2, dx=2.0, open_foot=True)
    core = grid.core_nodes
    runoff = np.where(grid.x_of_node > 20.0, 0.3, 1.0) if how == "runoff" else 1.0
    flow = DebrisFlowParticles(grid, rainfall_intensity=97.0 if how != "field" else 0.0,
                               runoff_coefficient=runoff, particle_height=0.01,
                               runoff_model=model)
    if how == "field":
        grid.add_field("rainfall__flux", 60.0 + 4.0 * grid.y_of_node, at="node")
    expected = 0.0
    largest_pending = 0.0
    area = grid.dx * grid.dy
    for k in range(40):
        if how == "hyetograph":
            flow.rainfall_intensity = 50.0 * (k % 5)
        rate = flow.rainfall_intensity[core]
        if how == "field":
            rate = rate + grid.at_node["rainfall__flux"][core]
        expected += float((rate * flow.runoff_coefficient[core]).sum()) * area * 1e-3 / 3600 * 30
        flow.run_one_step(30.0)
        stored, added = rain_in(grid, flow)
        assert stored == pytest.approx(added, rel=1e-9), k
        largest_pending = max(largest_pending,
                              flow.budget.water.pending + flow.budget.water.runoff)
    assert added == pytest.approx(expected, rel=1e-12)
    assert flow.budget.relative_error < 1e-9
    # rain gathered on the cells before it made particles, or ran on the grid
    assert largest_pending > 0.0
    assert flow.budget.water.outflow > 0.0  # and some has run off the plane


def test_a_cumulative_rainfall_is_one_call():
    grid = plane((8, 12), 0.1, dx=2.0, open_foot=True)
    flow = DebrisFlowParticles(grid, particle_height=0.01, runoff_coefficient=0.5,
                               runoff_model="particles")
    flow.add_rainfall(38.0)
    cells = grid.core_nodes.size * grid.dx * grid.dy
    assert flow.budget.water.pending == pytest.approx(0.019 * cells, rel=1e-12)
    flow.run_one_step(1.0)
    # 19 mm per cell passed the 5 mm threshold: all of it is particles now
    assert flow.budget.water.pending == 0.0
    assert flow.budget.water.moving == pytest.approx(0.019 * cells, rel=1e-12)


@pytest.mark.parametrize("calls", [(60.0,), (20.0, 20.0, 20.0), (7.5,) * 8,
                                   (13.0, 0.5, 31.0, 15.5)])
def test_rain_enters_in_event_time_whatever_the_calls(calls):
    """The rain in the flow by t = 60 s does not depend on how the minute is split.

    97 mm/hr gathers the 1 mm hold-back depth on the dry cells in 37 s: they
    start their films at the tick of 40 s, and from then on every cell is wet
    and its rain joins the flow at each tick (every 5 s), so by 60 s all the
    rain is particles, to round-off. (Before rain fell in event time, one
    call of 60 s seeded 1.6 mm at once at t = 0; before rain joined wet
    cells, the rain of 40 to 60 s was still pending.)
    """
    grid = flat_grid((8, 8), dx=2.0)
    flow = DebrisFlowParticles(grid, rainfall_intensity=97.0, rain_particle_depth=0.001,
                               particle_height=0.01, runoff_model="particles")
    for dt in calls:
        flow.run_one_step(dt)
    cells = grid.core_nodes.size * grid.dx * grid.dy
    per_second = 97.0e-3 / 3600.0 * cells
    assert flow.time == pytest.approx(60.0, rel=1e-12)
    assert flow.budget.water.moving == pytest.approx(60.0 * per_second, rel=1e-12)
    assert flow.budget.water.pending == 0.0
    assert flow.budget.relative_error < 1e-12


def test_a_storm_runs_off_the_same_in_short_and_long_calls():
    """Outflow of 5 minutes of rain on a 0.2 plane within 2 % for calls of 60 s and 10 s."""
    outflow = []
    for dt in (60.0, 10.0):
        grid = plane((8, 16), 0.2, dx=2.0, open_foot=True)
        flow = DebrisFlowParticles(grid, rainfall_intensity=97.0, particle_height=0.01,
                                   rain_particle_depth=0.001)
        for _ in range(int(round(300.0 / dt))):
            flow.run_one_step(dt)
        assert flow.budget.relative_error < 1e-9
        outflow.append(flow.budget.water.outflow)
    assert outflow[0] > 0.0
    assert outflow[1] == pytest.approx(outflow[0], rel=0.02)


@pytest.mark.parametrize("model", ["particles", "grid"])
@pytest.mark.parametrize("runoff", [1.0, 0.4])
def test_rain_on_a_closed_basin_makes_a_lake_at_rest(runoff, model):
    """Depth = rain x runoff coefficient (within one threshold depth), and at rest: as
    particles, or as the grid's sheet (where it is exact: a flat sheet does not move)."""
    grid = flat_grid((14, 14), dx=2.0)
    flow = DebrisFlowParticles(grid, rainfall_intensity=90.0, runoff_coefficient=runoff,
                               particle_height=0.02, rain_particle_depth=0.005,
                               runoff_model=model)
    for _ in range(20):
        flow.run_one_step(60.0)  # 20 minutes of 90 mm/hr: 30 mm of rain
    flow.rainfall_intensity = 0.0
    for _ in range(6):
        flow.run_one_step(10.0)
    rain = 0.030 * runoff
    depth = (grid.at_node["debris_flow__flow_depth"] + flow.runoff_depth)[grid.core_nodes]
    assert np.mean(depth) == pytest.approx(rain, abs=0.005)
    assert np.all(np.abs(depth - rain) < 0.1 * rain + 0.005)
    p = flow.particles
    assert p["vx"].size == 0 or np.max(np.hypot(p["vx"], p["vy"])) < 1e-2
    assert flow.runoff_speed.max() < 1e-2
    assert not flow.is_moving
    assert flow.budget.relative_error < 1e-9


def test_rain_on_bedrock_moves_no_soil():
    grid = plane((10, 20), 0.5, dx=2.0, open_foot=True, soil=0.0)
    flow = DebrisFlowParticles(grid, rainfall_intensity=97.0, critical_slope=0.15)
    for _ in range(30):
        flow.run_one_step(20.0)
    assert flow.budget.soil.moving == 0.0 and flow.budget.soil.outflow == 0.0
    assert np.all(grid.at_node["soil__depth"] == 0.0)
    assert flow.budget.water.outflow > 0.0


def test_rain_on_soil_on_a_gentle_slope_moves_none():
    """0.1 under 1 m of soil, both critical slopes 0.7: a rain film cannot dilute the bed.

    (It could carry soil up to c_eq = 0.086, but the bed's top 1 cm gives way
    only if the film, mixed with it, would fall below that concentration.)
    """
    grid = plane((10, 20), 0.1, dx=2.0, open_foot=True, soil=1.0)
    before = grid.at_node["soil__depth"].copy()
    flow = DebrisFlowParticles(grid, rainfall_intensity=97.0, critical_slope=0.7)
    for _ in range(30):
        flow.run_one_step(20.0)
    np.testing.assert_array_equal(grid.at_node["soil__depth"], before)
    assert flow.budget.soil.moving == 0.0 and flow.budget.soil.outflow == 0.0
    assert flow.budget.water.outflow > 0.0
    assert flow.budget.relative_error < 1e-9


def hillside_with_hollow(dx):
    """A 35-degree hillside of 1 m soil above a flat valley floor, closed all round."""
    grid = RasterModelGrid((int(40 / dx) + 2, int(80 / dx) + 2), xy_spacing=dx,
                           xy_of_lower_left=(-dx, -dx))
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    x = grid.x_of_node
    grid.add_field("topographic__elevation", np.where(x > 30, 0.7 * (x - 30), 0.0), at="node")
    soil = grid.add_zeros("soil__depth", at="node")
    soil[(x > 32) & (x < 60)] = 1.0
    grid.at_node["topographic__elevation"] += soil
    return grid


@pytest.mark.parametrize("dx, courant", [(2.0, COURANT), (1.0, COURANT), (2.0, HALF_COURANT)])
def test_step_one_settles_the_source_as_loose_deposit(dx, courant):
    """Volume to 1e-9, surface <= critical slope + 10 % (95 % of the nodes), centroid lower."""
    grid = hillside_with_hollow(dx)
    z0 = grid.at_node["topographic__elevation"].copy()
    result = settle_loose_deposit(grid, steeper_than=0.5, critical_slope=0.3, max_time=300.0,
                                  dt=5.0, courant_number=courant)
    source = result["source"]
    assert result["released_volume"] > 0.0 and result["outflow_volume"] == 0.0
    assert result["settled_volume"] == pytest.approx(result["released_volume"], rel=1e-9)
    deposit = grid.at_node["debris_flow__deposit_thickness"]
    loose = grid.at_node["debris_flow__loose_deposit_thickness"]
    np.testing.assert_allclose(loose, deposit, atol=1e-12)  # all of it marked loose
    centroid = np.average(z0 - source / 2, weights=source)
    settled = np.average(grid.at_node["topographic__elevation"] - deposit / 2, weights=deposit)
    assert settled < centroid - 5.0
    core = np.asarray(grid.status_at_node == 0).reshape(grid.shape)
    inner = np.zeros(grid.shape, dtype=bool)
    inner[1:-1, 1:-1] = core[:-2, 1:-1] & core[2:, 1:-1] & core[1:-1, :-2] & core[1:-1, 2:]
    surface = grid.at_node["topographic__elevation"].reshape(grid.shape)
    gy, gx = np.gradient(surface, dx)
    on_floor = (deposit > 0.01) & inner.ravel() & (grid.x_of_node < 29)
    assert on_floor.sum() > 10
    # the bulk within 10 %, the single steepest node (which scatters by a
    # few per cent with the rounding and the step) within 35 %: since issue
    # 22 a body of particles joins the bed at once, once it is all still, and
    # its pile's slope is read through the kernels (steepest node 0.39 at 1 m
    # cells, 0.29 at 2 m; 0.33 and 0.30 before)
    slope = np.hypot(gx, gy).ravel()[on_floor]
    assert np.percentile(slope, 95) <= 1.1 * 0.3
    assert slope.max() <= 1.35 * 0.3
    assert result["component"].budget.relative_error < 1e-9


def test_the_next_component_reads_the_loose_deposit():
    """Soil settled in step 1 erodes as loose deposit; the soil left in place does not."""
    grid = hillside_with_hollow(2.0)
    settle_loose_deposit(grid, steeper_than=0.5, critical_slope=0.3, max_time=300.0)
    loose = grid.at_node["debris_flow__loose_deposit_thickness"].copy()
    flow = DebrisFlowParticles(grid, critical_slope=0.3, bed_critical_slope=2.0)
    np.testing.assert_array_equal(flow.loose_deposit_thickness, loose)
    assert flow.budget.relative_error < 1e-12


def test_step_one_refuses_two_sources_or_none():
    grid = hillside_with_hollow(2.0)
    with pytest.raises(ValueError, match="exactly one"):
        settle_loose_deposit(grid)
    with pytest.raises(ValueError, match="exactly one"):
        settle_loose_deposit(grid, sources=np.zeros(grid.number_of_nodes), steeper_than=0.5)
    with pytest.raises(ValueError, match="sources: exceeds soil__depth"):
        settle_loose_deposit(grid, sources=np.full(grid.number_of_nodes, 5.0))
    assert steepest_descent(grid).max() == pytest.approx(0.7 + 1.0 / 2.0, rel=1e-12)


def test_another_component_may_take_soil_off_a_loose_deposit():
    """A diffuser lowering soil below the loose thickness takes it off the deposit first."""
    grid = hillside_with_hollow(2.0)
    settle_loose_deposit(grid, steeper_than=0.5, critical_slope=0.3, max_time=300.0)
    flow = DebrisFlowParticles(grid, critical_slope=0.3)
    loose = grid.at_node["debris_flow__loose_deposit_thickness"]
    node = int(np.argmax(loose))
    thick = float(loose[node])
    assert thick > 0.1
    soil = grid.at_node["soil__depth"]
    soil[node] -= 0.5 * thick  # as another component would
    grid.at_node["topographic__elevation"][node] -= 0.5 * thick
    flow.run_one_step(1.0)
    assert loose[node] == pytest.approx(0.5 * thick, rel=1e-9)
    assert flow.budget.relative_error < 1e-9
