"""Generated terrain: the valley's shape and boundaries, and the landslide's release."""

import numpy as np
import pytest
from landlab import NodeStatus

from landlab_debris import DebrisFlowParticles
from landlab_debris.workflows.synthetic import (BRANCH, CHANNEL, FAN, HILLSLOPE, ZONE, catchment,
                                       landslide, valley)


@pytest.fixture(scope="module")
def default_valley():
    return valley()


def test_valley_grid_and_fields(default_valley):
    grid = default_valley
    assert grid.shape == (120, 60)
    assert grid.dx == grid.dy == 5.0
    assert grid.at_node["soil__depth"].shape == (grid.number_of_nodes,)
    np.testing.assert_array_equal(grid.at_node["soil__depth"], 1.0)
    assert np.all(np.isfinite(grid.at_node["topographic__elevation"]))


def test_valley_boundaries(default_valley):
    grid = default_valley
    status = grid.status_at_node
    for edge in (grid.nodes_at_left_edge, grid.nodes_at_right_edge, grid.nodes_at_top_edge):
        assert np.all(status[edge] == NodeStatus.CLOSED)
    bottom = grid.nodes_at_bottom_edge
    assert np.all(status[bottom[1:-1]] == NodeStatus.FIXED_VALUE)
    assert np.all(status[bottom[[0, -1]]] == NodeStatus.CLOSED)  # the walls reach the outlet
    assert np.all(status[grid.core_nodes] == NodeStatus.CORE)
    assert grid.core_nodes.size == (grid.shape[0] - 2) * (grid.shape[1] - 2)


def test_valley_drains_south(default_valley):
    grid = default_valley
    z = grid.at_node["topographic__elevation"].reshape(grid.shape)
    axis = z[:, grid.shape[1] // 2]
    assert np.all(np.diff(axis) > 0.0)  # always downhill towards the outlet row
    # the lowest open node lies on the outlet edge
    open_nodes = np.flatnonzero(grid.status_at_node != NodeStatus.CLOSED)
    lowest = open_nodes[np.argmin(grid.at_node["topographic__elevation"][open_nodes])]
    assert lowest in grid.nodes_at_bottom_edge


def test_valley_longitudinal_gradient(default_valley):
    grid = default_valley
    z = grid.at_node["topographic__elevation"].reshape(grid.shape)
    axis = z[:, grid.shape[1] // 2]
    gradient = np.diff(axis) / grid.dy
    assert gradient[-10:].mean() == pytest.approx(0.2, abs=0.01)
    assert gradient[:5].mean() == pytest.approx(0.05, abs=0.01)
    assert np.all(np.diff(gradient) > -1e-9)  # eases monotonically towards the fan


def test_valley_side_slopes_upstream(default_valley):
    grid = default_valley
    z = grid.at_node["topographic__elevation"].reshape(grid.shape)
    row = z[100]
    mid = grid.shape[1] // 2
    angle = np.degrees(np.arctan(np.abs(np.diff(row[mid:])) / grid.dx))
    assert np.all((angle > 30.0) & (angle < 35.0))
    # the fan is much gentler across than the upstream valley
    fan_angle = np.degrees(np.arctan(np.abs(np.diff(z[3, mid:])) / grid.dx))
    assert fan_angle.max() < 10.0


def test_u_valley_steepens_away_from_axis():
    grid = valley((60, 41), 5.0, cross_section="U", side_slope=30.0)
    z = grid.at_node["topographic__elevation"].reshape(grid.shape)
    side = np.diff(z[50, 20:]) / grid.dx
    assert np.all(np.diff(side) > 0.0)
    assert side[-1] == pytest.approx(np.tan(np.radians(30.0)), rel=0.05)
    assert side[0] < 0.1


def test_v_valley_floor_width():
    grid = valley((60, 41), 5.0, floor_width=40.0)
    z = grid.at_node["topographic__elevation"].reshape(grid.shape)
    row = z[50]
    # a flat floor 40 m wide: the 9 nodes at |x - centre| <= 20 m are level
    np.testing.assert_allclose(row[16:25], row[20])
    assert row[26] > row[25] > row[24]


def test_valley_soil_depth_array_and_surface():
    soil = np.linspace(0.0, 2.0, 20 * 10)
    grid = valley((20, 10), 5.0, soil_depth=soil)
    bare = valley((20, 10), 5.0, soil_depth=0.0)
    np.testing.assert_allclose(grid.at_node["soil__depth"], soil)
    # the soil is part of the surface: the bedrock is the same
    np.testing.assert_allclose(grid.at_node["topographic__elevation"] - soil,
                               bare.at_node["topographic__elevation"])


@pytest.mark.parametrize(
    "kwargs",
    [
        {"shape": (2, 10)},
        {"spacing": 0.0},
        {"side_slope": 90.0},
        {"cross_section": "W"},
        {"soil_depth": -1.0},
        {"transition": 0.0},
    ],
)
def test_valley_rejects_bad_arguments(kwargs):
    with pytest.raises(ValueError):
        valley(**{"shape": (20, 10), **kwargs})


def test_landslide_shape():
    grid = valley((40, 21), 5.0, soil_depth=10.0)
    release = landslide(grid, (50.0, 150.0), 20.0, 3.0)
    assert release is grid.at_node["debris_flow__release_thickness"]
    centre = np.flatnonzero((grid.x_of_node == 50.0) & (grid.y_of_node == 150.0))[0]
    assert release[centre] == pytest.approx(3.0)
    assert release.max() == pytest.approx(3.0)
    r = np.hypot(grid.x_of_node - 50.0, grid.y_of_node - 150.0)
    assert np.all(release[r >= 20.0] == 0.0)
    assert np.all(release[r < 20.0] > 0.0)
    np.testing.assert_allclose(release[r < 20.0], 3.0 * (1.0 - (r[r < 20.0] / 20.0) ** 2))
    # tapers: thinner further from the centre
    inside = np.flatnonzero(r < 20.0)
    order = np.argsort(r[inside])
    assert np.all(np.diff(release[inside][order]) <= 1e-12)


def test_landslide_ellipse():
    grid = valley((40, 21), 5.0, soil_depth=10.0)
    release = landslide(grid, (50.0, 100.0), (10.0, 30.0), 2.0)
    wet_x = grid.x_of_node[release > 0.0]
    wet_y = grid.y_of_node[release > 0.0]
    assert wet_x.max() - wet_x.min() == pytest.approx(10.0)  # |dx| < 10 m: 45..55
    assert wet_y.max() - wet_y.min() == pytest.approx(50.0)  # |dy| < 30 m: 75..125


def test_landslide_never_exceeds_soil_and_keeps_bedrock():
    grid = valley((40, 21), 5.0, soil_depth=1.0)
    bedrock = grid.at_node["topographic__elevation"] - grid.at_node["soil__depth"]
    release = landslide(grid, (50.0, 150.0), 25.0, 4.0)
    soil = grid.at_node["soil__depth"]
    assert np.all(release <= soil)
    assert soil.max() == pytest.approx(4.0)  # raised where the release is deeper
    assert np.all(soil >= 1.0)
    np.testing.assert_allclose(grid.at_node["topographic__elevation"] - soil, bedrock)
    # the component accepts it: no "exceeds soil__depth" error
    DebrisFlowParticles(grid)


def test_landslide_core_nodes_only():
    grid = valley((20, 10), 5.0, soil_depth=5.0)
    release = landslide(grid, (0.0, 50.0), 30.0, 2.0)  # centred on the closed left edge
    assert np.any(release > 0.0)
    assert np.all(release[grid.boundary_nodes] == 0.0)


def test_landslides_combine_by_maximum():
    grid = valley((40, 21), 5.0, soil_depth=10.0)
    first = landslide(grid, (50.0, 100.0), 20.0, 2.0).copy()
    second = landslide(grid, (50.0, 110.0), 20.0, 3.0)
    alone = valley((40, 21), 5.0, soil_depth=10.0)
    only_second = landslide(alone, (50.0, 110.0), 20.0, 3.0)
    np.testing.assert_allclose(second, np.maximum(first, only_second))


@pytest.mark.parametrize(
    "args",
    [((50.0, 100.0), 0.0, 1.0), ((50.0, 100.0), (10.0, -1.0), 1.0), ((50.0, 100.0), 10.0, 0.0)],
)
def test_landslide_rejects_bad_arguments(args):
    grid = valley((20, 10), 5.0)
    with pytest.raises(ValueError):
        landslide(grid, *args)


def test_landslide_needs_soil():
    grid = valley((20, 10), 5.0)
    grid.at_node.pop("soil__depth")
    with pytest.raises(ValueError, match="soil__depth"):
        landslide(grid, (25.0, 50.0), 10.0, 1.0)


def test_released_volume_is_what_the_component_releases():
    grid = valley((30, 12), 5.0)
    release = landslide(grid, (25.0, 110.0), 12.0, 2.0)
    volume = release.sum() * grid.dx * grid.dy
    flow = DebrisFlowParticles(grid, critical_slope=0.15, relaxation_steps=10)
    flow.run_one_step(0.5)
    budget = flow.budget
    # the soil and pore water taken from the bed, and the water that saturates
    # the rest of its pores (counted as added too), move as the released volume
    assert budget.soil.released + budget.water.released == pytest.approx(volume, rel=1e-12)
    assert budget.water.added == pytest.approx(0.4 * volume, rel=1e-12)  # dry pores
    assert budget.soil.moving + budget.water.moving == pytest.approx(volume, rel=1e-12)


# -- catchment -----------------------------------------------------------------------


def _branch_fits(grid):
    """Gradient (m/m) of each upper branch: a straight-line fit of the floor's surface
    against the distance from the junction, the branches told apart by their bearing."""
    zone = grid.at_node[ZONE]
    channel = np.flatnonzero(zone == CHANNEL)
    xc = grid.x_of_node[channel].mean()
    yj = grid.y_of_node[channel].max() + 0.5 * grid.dy  # the junction: the channel's top
    floor = np.flatnonzero(zone == BRANCH)
    dx = grid.x_of_node[floor] - xc
    dy = grid.y_of_node[floor] - yj
    r = np.hypot(dx, dy)
    bearing = np.sign(np.round(np.degrees(np.arctan2(dx, dy)) / 10.0))  # left, middle, right
    z = grid.at_node["topographic__elevation"][floor]
    fits = []
    for b in np.unique(bearing[r > 60.0]):
        pick = (bearing == b) & (r > 60.0)
        if pick.sum() >= 8:
            fits.append(np.polyfit(r[pick], z[pick], 1)[0])
    return fits


@pytest.fixture(scope="module")
def default_catchment():
    return catchment()


@pytest.mark.parametrize("branches", [2, 3])
def test_catchment_branch_and_channel_gradients(branches):
    grid = catchment(branches=branches)
    fits = _branch_fits(grid)
    # the fit's distance is the straight-line distance from the junction, within
    # half a floor width of the axis: 2 % off at 60 m or more, hence 0.01 (4 %)
    assert len(fits) == branches
    np.testing.assert_allclose(fits, 0.27, atol=0.01)
    zone = grid.at_node[ZONE]
    z = grid.at_node["topographic__elevation"]
    channel = zone == CHANNEL
    # the lower channel's floor is level across: its gradient is exact along y
    slope = np.polyfit(grid.y_of_node[channel], z[channel], 1)[0]
    assert slope == pytest.approx(0.09, abs=1e-9)


def test_catchment_fan_below_the_mouth():
    grid = catchment(fan_length=175.0, outlet_elevation=3.0)
    zone = grid.at_node[ZONE]
    z = grid.at_node["topographic__elevation"]
    fan = zone == FAN
    assert fan.sum() > 0.1 * grid.number_of_nodes
    channel = zone == CHANNEL
    assert grid.y_of_node[fan].max() < 175.0 < grid.y_of_node[channel].min()
    # a cone of gradient 0.05 from the mouth (x of the axis, y = fan_length),
    # except where the mountain front stands above it beside the mouth
    xc = grid.x_of_node[channel].mean()
    r = np.hypot(grid.x_of_node - xc, grid.y_of_node - 175.0)
    cone = 3.0 + 0.05 * 175.0 - 0.05 * r
    assert np.all(z[fan] >= cone[fan] - 1e-9)
    below = fan & (grid.y_of_node < 160.0)
    np.testing.assert_allclose(z[below], cone[below], atol=1e-9)
    # everything on the fan is lower than the channel, and the outlet edge is lowest
    assert z[fan].max() <= z[channel].min()
    open_nodes = np.flatnonzero(grid.status_at_node != NodeStatus.CLOSED)
    assert open_nodes[np.argmin(z[open_nodes])] in grid.nodes_at_bottom_edge


def test_catchment_side_slopes_steeper_than_channel(default_catchment):
    grid = default_catchment
    zone = grid.at_node[ZONE].reshape(grid.shape)
    z = grid.at_node["topographic__elevation"].reshape(grid.shape)
    gy, gx = np.gradient(z, grid.dy, grid.dx)
    steepness = np.hypot(gx, gy)
    # along the lower channel, the hillslopes two or more nodes from its floor
    # (central differences straddle the floor's edge before that) are steeper
    # than the 0.27 branches, and steepen away from it (the front cuts them
    # before they reach 0.9 here); the
    # lowest row is left out (its differences straddle the fan's edge)
    rows = np.unique(np.flatnonzero(zone == CHANNEL) // grid.shape[1])[1:]
    floor = zone == CHANNEL
    near = floor.copy()
    for shift in (-1, 1):
        near |= np.roll(floor, shift, axis=1)
    hill = (zone == HILLSLOPE) & ~near
    hill[:, [0, 1, -2, -1]] = False  # the closed edges and their neighbours
    values = steepness[rows][hill[rows]]
    assert values.min() > 0.3  # central differences across the creases with the front: 0.33
    assert values.max() > 0.6


def test_catchment_fields_soil_and_boundaries(default_catchment):
    grid = default_catchment
    assert 2000 < grid.number_of_nodes < 6000 and grid.dx == 10.0
    soil = grid.at_node["soil__depth"]
    zone = grid.at_node[ZONE]
    assert np.all(np.isfinite(grid.at_node["topographic__elevation"]))
    assert np.all(soil >= 0.0)
    assert soil[zone == CHANNEL].min() > soil[zone == HILLSLOPE].max()  # thicker on the floor
    assert soil[zone == BRANCH].min() > soil[zone == HILLSLOPE].max()
    assert set(np.unique(zone).tolist()) == {HILLSLOPE, BRANCH, CHANNEL, FAN}
    status = grid.status_at_node
    for edge in (grid.nodes_at_left_edge, grid.nodes_at_right_edge, grid.nodes_at_top_edge):
        assert np.all(status[edge] == NodeStatus.CLOSED)
    bottom = grid.nodes_at_bottom_edge
    assert np.all(status[bottom[1:-1]] == NodeStatus.FIXED_VALUE)
    assert np.all(zone[bottom] == FAN)  # the outlet lies beyond the fan


@pytest.mark.parametrize(
    "kwargs",
    [{"shape": (10, 30)}, {"branches": 4}, {"side_gradient": (0.2, 0.9)},
     {"slope_soil": -1.0}, {"channel_gradient": 0.0}, {"fan_length": 900.0}],
)
def test_catchment_rejects_bad_arguments(kwargs):
    with pytest.raises(ValueError):
        catchment(**kwargs)
