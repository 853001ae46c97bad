"""``surface_water__depth`` is the grid's sheet (issue 21): Landlab's infiltration couples.

With ``runoff_model="grid"`` the component writes its sheet of runoff into
``surface_water__depth`` at construction and at the end of every call, and at
the start of the next call takes in what another component changed there: a
rise joins the sheet (``budget.water.added``), a fall is taken off it
(``budget.water.removed``). So Landlab's ``SoilInfiltrationGreenAmpt``, run
between our calls, infiltrates the runoff, and the budget counts the water it
took.
"""

import numpy as np
import pytest
from landlab import RasterModelGrid
from landlab.components import SoilInfiltrationGreenAmpt

from landlab_debris import DebrisFlowParticles

#: Rain (mm/hr) and its rate (m/s).
INTENSITY = 50.0
RAIN_RATE = INTENSITY * 1e-3 / 3600.0
#: Length of a coupled step (s), and of the storm (s).
DT, STORM = 5.0, 600.0
#: Initial infiltrated depth (m): Green-Ampt divides by it.
WETTED = 1e-3


def _plane(**keywords):
    """A 50 x 100 m plane of gradient 0.1, open at its low end (x = 105 m), raining."""
    grid = RasterModelGrid((12, 22), xy_spacing=5.0)
    grid.add_field("topographic__elevation", 0.1 * (105.0 - grid.x_of_node), at="node")
    grid.add_zeros("soil__depth", at="node")
    grid.set_closed_boundaries_at_grid_edges(False, True, True, True)
    flow = DebrisFlowParticles(grid, manning_n=0.05, rainfall_intensity=INTENSITY,
                               diffusion_coefficient=0.0, particle_height=0.5, **keywords)
    return grid, flow


def _storm(conductivity):
    """The storm on the plane, coupled with Green-Ampt of ``conductivity`` (m/s; None:
    no infiltration) in a loop; returns the flow and the water infiltrated (m3)."""
    grid, flow = _plane()
    infiltrated = 0.0
    if conductivity is not None:
        soil_water = grid.add_full("soil_water_infiltration__depth", WETTED, at="node")
        infiltration = SoilInfiltrationGreenAmpt(grid, hydraulic_conductivity=conductivity)
    field = grid.at_node["surface_water__depth"]
    for _ in range(int(STORM / DT)):
        flow.run_one_step(DT)
        # the field is the sheet, the same array the user and Green-Ampt hold
        assert grid.at_node["surface_water__depth"] is field
        np.testing.assert_array_equal(field, flow.runoff_depth)
        if conductivity is not None:
            infiltration.run_one_step(DT)
    flow.rainfall_intensity = 0.0
    flow.run_one_step(DT)  # takes in the last infiltration
    if conductivity is not None:
        infiltrated = float((soil_water - WETTED).sum()) * grid.dx * grid.dy
    return flow, infiltrated


@pytest.fixture(scope="module")
def without_infiltration():
    return _storm(None)[0]


def test_infiltration_takes_its_water_off_the_sheet_and_the_budget_counts_it(
        without_infiltration):
    # a loam-like conductivity: 7.2 mm/hr, more while the wetting front is shallow
    flow, infiltrated = _storm(2e-6)
    water = flow.budget.water
    assert infiltrated > 0.1 * water.added  # infiltration did take a share
    # what the soil gained is what the budget says other components took
    assert water.removed == pytest.approx(infiltrated, rel=1e-9)
    assert flow.budget.relative_error < 1e-9
    assert water.added == pytest.approx(without_infiltration.budget.water.added, rel=1e-12)
    # the water it took does not reach the outlet
    assert water.outflow < without_infiltration.budget.water.outflow - 0.5 * infiltrated
    assert without_infiltration.budget.water.removed == 0.0


def test_a_soil_that_takes_the_rain_faster_than_it_falls_lets_nothing_run_off(
        without_infiltration):
    conductivity = 5e-5  # 180 mm/hr, against 50 mm/hr of rain
    assert conductivity > RAIN_RATE
    flow, infiltrated = _storm(conductivity)
    water = flow.budget.water
    rain = water.added
    assert without_infiltration.budget.water.outflow > 0.3 * rain  # 52 % runs off there
    # The soil sees the rain of a call (5 s, a film of 0.07 mm) only after the
    # sheet has routed it for that call: the column by the outlet (a tenth of
    # the plane) loses a trace of it (0.18 % of the rain, measured), and the
    # sheet keeps about Green-Ampt's residual (1e-8 m per node)
    assert water.outflow < 5e-3 * rain
    assert water.runoff < 1e-4 * rain
    assert water.removed == pytest.approx(infiltrated, rel=1e-9)
    assert infiltrated > 0.998 * rain
    assert flow.budget.relative_error < 1e-9


def test_water_placed_before_the_first_call_joins_the_sheet():
    grid = RasterModelGrid((8, 8), xy_spacing=2.0)
    grid.add_zeros("topographic__elevation", at="node")
    grid.add_zeros("soil__depth", at="node")
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    field = grid.add_zeros("surface_water__depth", at="node")
    field[grid.core_nodes] = 0.01
    flow = DebrisFlowParticles(grid, particle_height=0.01)
    assert grid.at_node["surface_water__depth"] is field
    placed = 0.01 * 4.0 * grid.number_of_core_nodes
    assert flow.budget.water.runoff == pytest.approx(placed, rel=1e-12)
    assert flow.budget.water.added == pytest.approx(placed, rel=1e-12)
    flow.run_one_step(10.0)
    # a still pond on a bare bed, walled in: it stays on the grid, as the field shows
    assert flow.number_of_particles == 0
    np.testing.assert_array_equal(field, flow.runoff_depth)
    assert field[grid.core_nodes] == pytest.approx(0.01, rel=1e-9)
    assert flow.budget.relative_error < 1e-12
    # a grid without the field gets it, holding the sheet
    bare = RasterModelGrid((4, 4))
    bare.add_zeros("topographic__elevation", at="node")
    bare.add_zeros("soil__depth", at="node")
    DebrisFlowParticles(bare)
    assert np.all(bare.at_node["surface_water__depth"] == 0.0)


def test_a_change_of_the_field_between_calls_is_taken_in_and_counted():
    grid, flow = _plane()
    field = grid.at_node["surface_water__depth"]
    for _ in range(6):
        flow.run_one_step(DT)
    core = grid.core_nodes
    wet, emptied = core[30], core[120]
    assert field[emptied] > 0.0
    added, removed = flow.budget.water.added, flow.budget.water.removed
    taken = float(field[emptied]) * 25.0
    field[wet] += 0.2  # a bucket of water, by hand ...
    field[emptied] = 0.0  # ... and a node mopped dry
    rain = flow.rainfall_intensity[wet] * 1e-3 / 3600.0 * DT * 25.0 * core.size
    flow.run_one_step(DT)
    np.testing.assert_array_equal(field, flow.runoff_depth)
    assert flow.budget.water.added - added == pytest.approx(0.2 * 25.0 + rain, rel=1e-12)
    assert flow.budget.water.removed - removed == pytest.approx(taken, rel=1e-12)
    assert flow.budget.relative_error < 1e-12
    # the bucket flows on: it is the sheet's now, not something the field holds apart
    assert field[wet] < 0.2


def test_bad_water_in_the_field_raises_naming_it_before_anything_changes():
    grid, flow = _plane()
    for _ in range(4):
        flow.run_one_step(DT)
    field = grid.at_node["surface_water__depth"]
    sheet = flow.runoff_depth.copy()
    for bad in (-1e-3, np.nan):
        field[grid.core_nodes[7]] = bad
        before = {name: grid.at_node[name].copy() for name in grid.at_node}
        with pytest.raises(ValueError, match="surface_water__depth"):
            flow.run_one_step(DT)
        for name, values in before.items():
            np.testing.assert_array_equal(grid.at_node[name], values, err_msg=name)
        np.testing.assert_array_equal(flow.runoff_depth, sheet)
        field[grid.core_nodes[7]] = sheet[grid.core_nodes[7]]


def test_a_restored_run_goes_on_taking_in_what_another_component_changed(tmp_path):
    def coupled():
        grid, flow = _plane()
        soil_water = grid.add_full("soil_water_infiltration__depth", WETTED, at="node")
        return grid, flow, soil_water, SoilInfiltrationGreenAmpt(
            grid, hydraulic_conductivity=2e-6)

    def steps(grid, flow, soil_water, infiltration, n):
        for _ in range(n):
            flow.run_one_step(DT)
            infiltration.run_one_step(DT)

    reference = coupled()
    steps(*reference, 8)
    # a cumulative rainfall after the infiltration: the sheet is then not what
    # was last written, and only the saved reference tells the two apart
    reference[1].add_rainfall(2.0)
    first = coupled()
    steps(*first, 8)
    first[1].add_rainfall(2.0)
    path = tmp_path / "state.nc"
    first[1].save(path)
    grid = RasterModelGrid((12, 22), xy_spacing=5.0)
    resumed = DebrisFlowParticles.load(grid, path)
    soil_water = grid.add_field("soil_water_infiltration__depth", first[2].copy(), at="node")
    again = (grid, resumed, soil_water,
             SoilInfiltrationGreenAmpt(grid, hydraulic_conductivity=2e-6))
    steps(*reference, 4)
    steps(*again, 4)
    for flow in (reference[1], resumed):
        flow.run_one_step(DT)
    np.testing.assert_array_equal(grid.at_node["surface_water__depth"],
                                  reference[0].at_node["surface_water__depth"])
    np.testing.assert_array_equal(soil_water, reference[2])
    assert resumed.budget == reference[1].budget
    assert resumed.budget.water.removed > 0.0
    assert resumed.budget.relative_error < 1e-9


def test_with_particles_runoff_the_field_stays_a_source_of_particles():
    grid = RasterModelGrid((8, 8), xy_spacing=2.0)
    grid.add_zeros("topographic__elevation", at="node")
    grid.add_zeros("soil__depth", at="node")
    field = grid.add_zeros("surface_water__depth", at="node")
    field[grid.core_nodes] = 0.01
    flow = DebrisFlowParticles(grid, particle_height=0.01, runoff_model="particles",
                               relaxation_steps=10)
    assert flow.budget.water.added == 0.0  # taken at the first call, as before
    flow.run_one_step(1.0)
    assert flow.number_of_particles > 0
    assert np.all(field == 0.0)
    assert flow.budget.water.moving == pytest.approx(0.01 * 4.0 * 36, rel=1e-12)
    field[grid.core_nodes[0]] = 0.01  # more water: more particles, nothing removed
    flow.run_one_step(1.0)
    assert field[grid.core_nodes[0]] == 0.0
    assert flow.budget.water.removed == 0.0
    assert flow.budget.relative_error < 1e-12
