"""Event outputs and the event API: arrival time, momentum flux, net change, rest, reset."""

import numpy as np
import pytest

from cases import small_valley
from landlab_debris import DebrisFlowParticles
from landlab_debris.workflows.synthetic import landslide, valley

EVENT_MAPS = (
    "debris_flow__max_flow_depth",
    "debris_flow__max_speed",
    "debris_flow__max_momentum_flux",
    "debris_flow__arrival_time",
    "debris_flow__deposit_thickness",
    "debris_flow__erosion_depth",
    "debris_flow__net_bed_change",
)


def make_flow(grid, **kwargs):
    kwargs.setdefault("critical_slope", 0.15)
    kwargs.setdefault("particle_height", 0.5)
    kwargs.setdefault("relaxation_steps", 50)
    kwargs.setdefault("diffusion_coefficient", 0.0)
    kwargs.setdefault("seed_jitter", 0.0)
    return DebrisFlowParticles(grid, **kwargs)


@pytest.fixture(scope="module")
def ran():
    grid = small_valley()
    flow = make_flow(grid)
    for _ in range(14):
        flow.run_one_step(1.0)
    return grid, flow


def test_new_fields_are_declared_with_six_keys():
    for name in ("debris_flow__arrival_time", "debris_flow__max_momentum_flux",
                 "debris_flow__net_bed_change"):
        info = DebrisFlowParticles._info[name]
        assert set(info) == {"dtype", "intent", "optional", "units", "mapping", "doc"}
        assert info["intent"] == "out" and info["mapping"] == "node"
    assert DebrisFlowParticles.var_units("debris_flow__arrival_time") == "s"
    assert DebrisFlowParticles.var_units("debris_flow__max_momentum_flux") == "m3/s2"


def test_arrival_time_is_nan_before_any_flow():
    grid = small_valley()
    make_flow(grid)
    assert np.all(np.isnan(grid.at_node["debris_flow__arrival_time"]))
    assert np.all(grid.at_node["debris_flow__max_momentum_flux"] == 0.0)


def test_arrival_time_where_and_when(ran):
    grid, flow = ran
    arrival = grid.at_node["debris_flow__arrival_time"]
    reached = ~np.isnan(arrival)
    assert np.any(reached) and not np.all(reached)
    assert np.all(arrival[reached] >= 0.0) and np.all(arrival[reached] <= flow.time)
    # every node reached was at least arrival_depth deep at some time, and no other
    peak = grid.at_node["debris_flow__max_flow_depth"]
    assert np.all(peak[reached] >= flow.arrival_depth - 1e-12)
    assert np.all(peak[~reached] < flow.arrival_depth)


def test_arrival_time_monotone_along_the_channel(ran):
    grid, _ = ran
    arrival = grid.at_node["debris_flow__arrival_time"].reshape(grid.shape)
    # the earliest arrival in each row below the landslide, down the valley (low y)
    rows = np.arange(2, 23)
    first = np.array([np.nanmin(arrival[r]) if np.any(~np.isnan(arrival[r])) else np.nan
                      for r in rows])
    reached = ~np.isnan(first)
    assert reached.sum() >= 5
    downstream = first[reached][::-1]  # from high y to low y
    assert np.all(np.diff(downstream) >= 0.0)
    assert downstream[-1] > downstream[0]


def test_momentum_flux_bounded_by_depth_and_speed(ran):
    grid, _ = ran
    flux = grid.at_node["debris_flow__max_momentum_flux"]
    f = grid.at_node
    bound = f["debris_flow__max_flow_depth"] * f["debris_flow__max_speed"] ** 2
    assert flux.max() > 0.0
    assert np.all(flux <= bound * (1 + 1e-9) + 1e-12)


def test_net_bed_change_is_deposit_minus_erosion(ran):
    grid, _ = ran
    f = grid.at_node
    np.testing.assert_allclose(
        f["debris_flow__net_bed_change"],
        f["debris_flow__deposit_thickness"] - f["debris_flow__erosion_depth"])
    assert f["debris_flow__net_bed_change"].min() < 0.0  # the scar


def test_start_event_resets_the_maps_and_keeps_the_bed():
    grid = small_valley()
    flow = make_flow(grid)
    flow.run_until_rest(120.0, dt=4.0)
    bed = grid.at_node["soil__depth"].copy()
    budget = flow.budget.soil.released
    flow.start_event()
    for name in EVENT_MAPS:
        values = grid.at_node[name]
        if name == "debris_flow__arrival_time":
            assert np.all(np.isnan(values))
        else:
            assert np.all(values == 0.0), name
    np.testing.assert_array_equal(grid.at_node["soil__depth"], bed)
    assert flow.event_time == 0.0 and flow.time > 0.0
    assert flow.budget.soil.released == budget


def test_second_event_maps_equal_a_fresh_component():
    grid = small_valley()
    flow = make_flow(grid)
    flow.run_until_rest(120.0, dt=4.0)
    assert not flow.is_moving

    def second_release(g):
        landslide(g, (27.5, 80.0), 8.0, 0.8)

    # the same bed, copied onto a fresh grid and component
    fresh = valley((30, 12), 5.0)
    for name in ("topographic__elevation", "soil__depth"):
        fresh.at_node[name][:] = grid.at_node[name]
    flow.start_event()
    second_release(grid)
    second_release(fresh)
    np.testing.assert_array_equal(grid.at_node["debris_flow__release_thickness"],
                                  fresh.at_node["debris_flow__release_thickness"])
    other = make_flow(fresh)
    for _ in range(4):
        flow.run_one_step(1.5)
        other.run_one_step(1.5)
    for name in EVENT_MAPS:
        np.testing.assert_allclose(grid.at_node[name], fresh.at_node[name], rtol=1e-6,
                                   atol=1e-9, err_msg=name)
    assert grid.at_node["debris_flow__max_flow_depth"].max() > 0.5
    assert np.nanmax(grid.at_node["debris_flow__arrival_time"]) <= 6.0


def test_maps_accumulate_without_start_event():
    grid = small_valley()
    flow = make_flow(grid)
    flow.run_one_step(3.0)
    peak = grid.at_node["debris_flow__max_flow_depth"].copy()
    flow.run_one_step(3.0)
    assert np.all(grid.at_node["debris_flow__max_flow_depth"] >= peak)


def test_run_until_rest_stops_within_one_call_of_rest():
    dt = 3.0
    grid = small_valley()
    flow = make_flow(grid)
    calls = 0
    while flow.is_moving or calls == 0:
        flow.run_one_step(dt)
        calls += 1
        assert calls < 60
    reference = flow.time

    grid2 = small_valley()
    flow2 = make_flow(grid2)
    elapsed, at_rest = flow2.run_until_rest(500.0, dt=dt)
    assert elapsed == pytest.approx(reference) and at_rest
    assert not flow2.is_moving and flow2.moving_volume == 0.0
    np.testing.assert_array_equal(grid2.at_node["soil__depth"], grid.at_node["soil__depth"])


def test_run_until_rest_honours_max_time_and_speed():
    grid = small_valley()
    flow = make_flow(grid)
    with pytest.warns(RuntimeWarning, match=r"still moving after max_time = 2.5 s"):
        elapsed, at_rest = flow.run_until_rest(2.5, dt=1.0)
    assert elapsed == pytest.approx(2.5) and not at_rest
    assert flow.time == pytest.approx(2.5)
    assert flow.is_moving and flow.moving_volume > 0.0
    # with a speed threshold above every particle's speed, one call is enough
    assert flow.run_until_rest(10.0, speed=1e6, dt=1.0) == (pytest.approx(1.0), True)
    assert flow.at_rest(speed=1e6) and not flow.at_rest()


@pytest.mark.parametrize("kwargs", [{"max_time": 0.0}, {"max_time": 1.0, "dt": -1.0},
                                    {"max_time": 1.0, "speed": -0.5}])
def test_run_until_rest_bad_arguments(kwargs):
    flow = make_flow(small_valley())
    with pytest.raises(ValueError):
        flow.run_until_rest(**kwargs)
    assert flow.time == 0.0


def test_bad_arrival_depth():
    with pytest.raises(ValueError, match="arrival_depth"):
        make_flow(small_valley(), arrival_depth=0.0)
