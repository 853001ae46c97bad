"""Ensembles (issue 11): a cluster gives the serial maps, probabilities behave, failures,
resume, seeds, calibration."""

import numpy as np
import pytest
import xarray as xr

from landlab_debris.ensemble import (
    Base,
    LogUniform,
    Normal,
    Uniform,
    calibrate,
    grid_members,
    reduce_members,
    run_member,
    run_members,
    sample_members,
    table_members,
)
from landlab_debris.io import write_netcdf

from cases import small_valley
from cf_check import cf_failures

DEPTHS = (0.05, 0.2, 0.5, 1.0, 2.0)
SPEEDS = (0.5, 1.0, 2.0, 4.0)
DISTRIBUTIONS = {"critical_slope": Uniform(0.15, 0.45), "manning_n": LogUniform(0.05, 0.2),
                 "release_factor": Normal(1.0, 0.2, low=0.6, high=1.4)}


@pytest.fixture(scope="module")
def base():
    return Base.from_grid(small_valley(), duration=6.0, interval=2.0, particle_height=1.0,
                          relaxation_steps=30)


@pytest.fixture(scope="module")
def client():
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        yield client


@pytest.fixture(scope="module")
def members():
    return sample_members(DISTRIBUTIONS, 8, seed=11)


@pytest.fixture(scope="module")
def on_cluster(base, members, client):
    return run_members(base, members, scheduler=client)


@pytest.fixture(scope="module")
def serial(base, members):
    return run_members(base, members, scheduler="synchronous")


def reduce(base, results):
    return reduce_members(base, results, depth_thresholds=DEPTHS, speed_thresholds=SPEEDS)


MAP_VARIABLES = ("probability_of_depth_exceedance", "probability_of_speed_exceedance",
                 "probability_reached", "deposit_thickness_mean", "deposit_thickness_quantile",
                 "erosion_depth_mean")


def test_two_workers_give_the_serial_maps(base, on_cluster, serial):
    assert all(r.ok for r in on_cluster) and all(r.ok for r in serial)
    assert [r.member for r in on_cluster] == list(range(8))
    parallel, alone = reduce(base, on_cluster), reduce(base, serial)
    for name in MAP_VARIABLES:
        np.testing.assert_allclose(parallel[name], alone[name], rtol=1e-12, atol=1e-12,
                                   err_msg=name)
    for name in ("runout_length", "path_runout_length", "deposited_volume", "growth_factor",
                 "critical_slope", "release_factor"):
        np.testing.assert_allclose(parallel[name], alone[name], rtol=1e-12, err_msg=name)


def test_exceedance_probabilities(base, on_cluster):
    ds = reduce(base, on_cluster)
    depth = np.stack([r.maps["max_flow_depth"] for r in on_cluster])
    closed = base.status == 4
    for name, dim in (("probability_of_depth_exceedance", "depth_threshold"),
                      ("probability_of_speed_exceedance", "speed_threshold")):
        p = ds[name].values.reshape(ds[dim].size, -1)
        assert np.all(np.isnan(p[:, closed]))
        p = p[:, ~closed]
        assert np.all((p >= 0.0) & (p <= 1.0))
        assert np.all(np.diff(p, axis=0) <= 0.0)  # monotone in the threshold
        untouched = np.all(depth[:, ~closed] == 0.0, axis=0)
        assert untouched.any() and np.all(p[:, untouched] == 0.0)
    p = ds["probability_of_depth_exceedance"].values.reshape(len(DEPTHS), -1)
    for k, threshold in enumerate(DEPTHS):
        everyone = np.all(depth > threshold, axis=0)
        assert np.all(p[k, everyone] == 1.0)
        some = (depth > threshold).any(axis=0) & ~everyone
        np.testing.assert_array_equal(p[k, some], (depth[:, some] > threshold).mean(axis=0))
    assert np.any((p > 0.0) & (p < 1.0))  # the members differ
    assert ds.attrs["members_completed"] == 8 and ds.attrs["members_failed"] == 0
    growth = ds["delivered_volume"] / ds["released_volume"]
    np.testing.assert_allclose(ds["growth_factor"], growth)


def test_path_runout_follows_each_members_flow():
    """By default each member's runout along its own path. On a valley with a pit 3 m
    deep below the release, a D8 steepest-descent line stops in the pit (the old default:
    25 m for most members while their runouts range 18-36 m); the flow's own path gives
    members that went farther a longer path runout, never shorter than the straight runout
    and, on this straight valley, not much longer."""
    from landlab_debris.ensemble import steepest_descent_path

    grid = small_valley()
    grid.at_node["topographic__elevation"][19 * 12 + 5] -= 3.0  # (25, 95): a pit
    top = 22 * 12 + 5  # (25, 110)
    assert steepest_descent_path(grid, top)[-1].tolist() == [25.0, 95.0]
    pit_base = Base.from_grid(grid, duration=6.0, interval=2.0, particle_height=1.0,
                              relaxation_steps=30)
    results = run_members(pit_base, sample_members(DISTRIBUTIONS, 8, seed=11),
                          scheduler="synchronous")
    runout = np.array([r.summary["runout_length"] for r in results])
    along = np.array([r.summary["path_runout_length"] for r in results])
    spacing = pit_base.spacing
    assert np.ptp(runout) > 2 * spacing  # the members' runouts differ
    assert np.all(along >= runout - 1e-9)
    # 8-neighbour steps overstate a straight line by at most 8 % (at 22.5 degrees)
    assert np.all(along <= 1.09 * runout + spacing)
    for i in range(len(results)):
        for j in range(len(results)):
            if runout[i] > runout[j] + spacing:
                assert along[i] > along[j], (i, j)


def test_flow_path_stays_on_the_footprint():
    """A flow down a valley that bends: its path goes round the bend, stops where the flow
    stopped and leaves out a patch the flow never joined."""
    from landlab import RasterModelGrid

    from landlab_debris.io.summary import flow_path, runout_length

    grid = RasterModelGrid((12, 12), xy_spacing=10.0)
    grid.add_field("topographic__elevation", grid.y_of_node + grid.x_of_node, at="node")
    h = grid.add_zeros("debris_flow__max_flow_depth", at="node")
    rows, cols = grid.shape
    h[[r * cols + 2 for r in range(2, 11)]] = 1.0       # down column 2 ...
    h[[2 * cols + c for c in range(2, 10)]] = 1.0       # ... then along row 2
    h[9 * cols + 9] = 5.0                                # a patch apart from the rest
    source = np.zeros(grid.number_of_nodes, dtype=bool)
    source[10 * cols + 2] = True
    length, nodes = flow_path(grid, source)
    assert nodes[0] == 10 * cols + 2 and nodes[-1] == 2 * cols + 9
    assert np.all(h[nodes] > 0.0)                        # never off the footprint
    steps = np.hypot(np.diff(grid.x_of_node[nodes]), np.diff(grid.y_of_node[nodes]))
    assert length == pytest.approx(steps.sum())
    assert length == pytest.approx(70.0 + 10.0 * np.sqrt(2.0) + 60.0)  # the corner cut
    assert length > runout_length(grid, source)  # the straight line ends at the patch
    h[:] = 0.0
    assert flow_path(grid, source)[0] == 0.0


def test_netcdf_and_plot(base, on_cluster, tmp_path):
    from landlab_debris.io.plot import plot_probability

    ds = reduce(base, on_cluster)
    write_netcdf(ds, tmp_path / "ensemble.nc")
    back = xr.load_dataset(tmp_path / "ensemble.nc")
    assert back.attrs["Conventions"] == "CF-1.8"
    assert back["probability_reached"].attrs["units"] == "1"
    assert cf_failures(tmp_path / "ensemble.nc") == []  # the IOOS checker, cf:1.8
    np.testing.assert_array_equal(back["probability_of_depth_exceedance"],
                                  ds["probability_of_depth_exceedance"])
    fig = plot_probability(back, tmp_path / "p.png", thresholds=[0.5, 1.0])
    assert (tmp_path / "p.png").stat().st_size > 0 and len(fig.axes) == 6


def test_a_failing_member_is_reported_and_the_rest_complete(base, client):
    table = table_members({"critical_slope": [0.2, -1.0, 0.3]})
    results = run_members(base, table, scheduler=client)
    assert [r.ok for r in results] == [True, False, True]
    assert results[1].attempts == 2  # retried once
    assert results[1].error.startswith("ValueError: critical_slope")
    ds = reduce(base, results)
    assert ds.attrs["members_failed"] == 1
    assert ds["failed"].values.tolist() == [0, 1, 0]
    assert np.isnan(ds["runout_length"].values[1])
    assert np.nanmax(ds["probability_reached"]) == 1.0  # from the two that ran


def _kill_the_worker_for_negative_slopes(base, member, parameters):
    """In place of the worker task: a member with critical_slope < 0 ends its worker's process."""
    import os

    from landlab_debris.ensemble import run

    if parameters["critical_slope"] < 0:
        os._exit(1)
    return run._task(base, member, parameters)


@pytest.mark.slow
def test_a_lost_worker_is_retried_once_then_reported(base, monkeypatch):
    """A member whose worker dies is run again once, then reported; the others are kept.

    The task function is swapped for one that ends its worker's process for
    the middle member (pickled by value, so the workers run it). Dask's own
    retries are off (``allowed-failures`` 0), so each death is one attempt, and
    a worker holds one task at a time (``worker-saturation`` 1), so that no
    other member waits on the worker that dies (it would be lost with it).
    """
    import sys

    import cloudpickle
    import dask
    from distributed import Client, LocalCluster

    from landlab_debris.ensemble import run

    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    # the workers import the real module: there run._task is the real task
    monkeypatch.setattr(run, "_task", _kill_the_worker_for_negative_slopes)
    table = table_members({"critical_slope": [0.2, -1.0, 0.3]})
    try:
        with dask.config.set({"distributed.scheduler.allowed-failures": 0,
                              "distributed.scheduler.worker-saturation": 1.0}), \
                LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                             dashboard_address=None) as cluster, Client(cluster) as client:
            results = run_members(base, table, scheduler=client)
    finally:
        cloudpickle.unregister_pickle_by_value(sys.modules[__name__])
    assert [r.ok for r in results] == [True, False, True]
    assert results[1].attempts == 2
    assert "KilledWorker" in results[1].error
    assert results[0].summary["released_volume"] > 0


def test_resume_skips_finished_members(base, tmp_path):
    table = table_members({"critical_slope": [0.2, 0.3, 0.4]})
    first = run_members(base, table.iloc[:2], scheduler="synchronous", folder=tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["member_000000.npz",
                                                          "member_000001.npz"]
    again = run_members(base, table, scheduler="synchronous", folder=tmp_path)
    assert [r.attempts for r in again] == [0, 0, 1]  # 0: read from its file
    for old, new in zip(first, again):
        for key in old.maps:
            np.testing.assert_array_equal(old.maps[key], new.maps[key])
        assert old.summary["runout_length"] == new.summary["runout_length"]
    # another parameter, or another base, is run again
    changed = table_members({"critical_slope": [0.25, 0.3, 0.4]})
    assert [r.attempts for r in run_members(base, changed, scheduler="synchronous",
                                            folder=tmp_path)] == [1, 0, 0]
    other = Base.from_grid(small_valley(), duration=4.0, interval=2.0, particle_height=1.0,
                           relaxation_steps=30)
    assert other.fingerprint != base.fingerprint
    assert all(r.attempts == 1 for r in run_members(other, table.iloc[:1],
                                                    scheduler="synchronous", folder=tmp_path))


def test_seed_fixes_the_members(base):
    same = sample_members(DISTRIBUTIONS, 8, seed=11)
    assert same.equals(sample_members(DISTRIBUTIONS, 8, seed=11))
    other = sample_members(DISTRIBUTIONS, 8, seed=12)
    assert not np.any(np.isclose(same.values, other.values))
    # member k does not depend on the number of members: an ensemble can grow
    assert sample_members(DISTRIBUTIONS, 3, seed=11).equals(same.iloc[:3])
    latin = sample_members({"critical_slope": Uniform(0.0, 1.0)}, 10, seed=4, sampling="latin")
    assert sorted(np.floor(latin["critical_slope"] * 10).astype(int)) == list(range(10))
    one = reduce(base, run_members(base, same.iloc[:2], scheduler="synchronous"))
    two = reduce(base, run_members(base, same.iloc[:2], scheduler="synchronous"))
    three = reduce(base, run_members(base, other.iloc[:2], scheduler="synchronous"))
    for name in MAP_VARIABLES:
        np.testing.assert_array_equal(one[name], two[name])
    # other members, other maps (after 6 s little has joined the bed yet: since
    # issue 22 stopped debris stays in the flow until its body is still)
    assert any(not np.array_equal(one[name], three[name], equal_nan=True)
               for name in MAP_VARIABLES)


def test_factors_scale_the_release_and_the_rain():
    grid = small_valley()
    base = Base.from_grid(grid, duration=2.0, particle_height=1.0, relaxation_steps=30,
                          rainfall_intensity=200.0, rain_particle_depth=0.002)
    deeper = run_member(base, {"release_factor": 2.0})["summary"]
    assert deeper["released_volume"] == pytest.approx(2.0 * base.released)
    dry = run_member(base, {"rain_factor": 0.0})["summary"]
    wet = run_member(base, {"rain_factor": 1.0})["summary"]
    assert dry["water_added"] < wet["water_added"]
    # the base is not changed by its members
    np.testing.assert_array_equal(base.fields["soil__depth"], grid.at_node["soil__depth"])


@pytest.mark.parametrize("call, match", [
    (lambda b: sample_members({"friction": Uniform(0, 1)}, 4), "friction"),
    (lambda b: sample_members({"critical_slope": Uniform(0.3, 0.1)}, 4), "high"),
    (lambda b: sample_members({"critical_slope": 0.2}, 0), "members"),
    (lambda b: sample_members({"critical_slope": 0.2}, 4, sampling="sobol"), "sampling"),
    (lambda b: table_members({"critical_slope": ["steep"]}), "critical_slope"),
    (lambda b: grid_members({"manning_n": []}), "manning_n"),
    (lambda b: run_members(b, {"critical_slope": [0.2]}, scheduler=3), "scheduler"),
    (lambda b: run_members(b, {"critical_slope": [0.2]}, scheduler="synchronous", workers=2),
     "workers"),
    (lambda b: reduce_members(b, [], depth_thresholds=[-1.0]), "depth_thresholds"),
    (lambda b: Base.from_grid(small_valley()), "duration"),
    (lambda b: Base.from_grid(small_valley(), until_rest=True), "max_time"),
    (lambda b: calibrate(b, np.zeros(3), {"critical_slope": [0.2]}), "observed"),
])
def test_bad_input_is_refused_before_anything_runs(base, call, match):
    with pytest.raises((TypeError, ValueError), match=match):
        call(base)


def test_calibration_recovers_known_parameters(client):
    base = Base.from_grid(small_valley(), duration=10.0, interval=2.0, particle_height=1.0,
                          relaxation_steps=30)
    truth = {"critical_slope": 0.3, "manning_n": 0.1}
    maps = run_member(base, truth)["maps"]
    observed = (maps["deposit_thickness"] - maps["erosion_depth"]).reshape(base.shape)
    slopes, mannings = [0.15, 0.2, 0.25, 0.3, 0.35, 0.4], [0.05, 0.1, 0.2]
    found = calibrate(base, observed, grid_members({"critical_slope": slopes,
                                                    "manning_n": mannings}),
                      scheduler=client, tolerance=0.02)
    assert len(found.table) == 18 and found.table["error"].eq("").all()
    assert abs(found.best["critical_slope"] - truth["critical_slope"]) < 0.05 / 2
    assert abs(found.best["manning_n"] - truth["manning_n"]) < 0.05
    assert found.table["score"].iloc[0] == pytest.approx(1.0)
    assert found.table["f1"].iloc[0] == pytest.approx(1.0)
    spread = found.spread
    assert spread.loc["critical_slope", "min"] <= 0.3 <= spread.loc["critical_slope", "max"]
    assert spread.loc["critical_slope", "max"] - spread.loc["critical_slope", "min"] <= 0.1 + 1e-9
    assert found.table["score"].iloc[-1] < 0.9  # far parameters score worse


def test_calibration_warns_when_the_dod_holds_only_the_scar(recwarn):
    """A DoD of the scar alone (no deposit): calibrate says so, and does not call the
    deposit or the runout evidence for any parameter."""
    # until rest: since issue 22 stopped debris joins the bed once its body is still
    base = Base.from_grid(small_valley(), until_rest=True, max_time=120.0, interval=2.0,
                          particle_height=1.0, relaxation_steps=30)
    maps = run_member(base, {"critical_slope": 0.3})["maps"]
    scar = -maps["erosion_depth"]
    assert np.any(scar <= -0.1) and not np.any(scar >= 0.1)
    candidates = grid_members({"critical_slope": [0.15, 0.3, 0.6]})
    with pytest.warns(UserWarning, match="observed: no deposition") as caught:
        found = calibrate(base, scar, candidates, scheduler="synchronous")
    assert not any("no erosion" in str(w.message) for w in caught)
    assert len(found.warnings) == 1 and "no deposition" in found.warnings[0]
    assert set(found.constraints.columns) >= {"constrained", "profile_range", "good_values"}
    # the whole DoD: nothing lacking, no warning
    whole = maps["deposit_thickness"] - maps["erosion_depth"]
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)
        found = calibrate(base, whole, candidates, scheduler="synchronous")
    assert found.warnings == []
    assert found.constraints.loc["critical_slope", "constrained"]


def test_constraints_tell_a_parameter_the_score_ignores():
    """A score that depends on one parameter only: that one is constrained, the other not."""
    import pandas as pd

    from landlab_debris.ensemble.calibrate import constraints

    table = grid_members({"critical_slope": [0.1, 0.2, 0.3, 0.4],
                          "manning_n": [0.05, 0.1, 0.2]})
    table = pd.DataFrame(table)
    table["score"] = 1.0 - np.abs(table["critical_slope"] - 0.2)
    found = constraints(table, ["critical_slope", "manning_n"], tolerance=0.05)
    assert found.loc["critical_slope", "constrained"]
    assert found.loc["critical_slope", "good_values"] == 1
    assert found.loc["critical_slope", "profile_range"] == pytest.approx(0.2)
    assert not found.loc["manning_n", "constrained"]
    assert found.loc["manning_n", "profile_range"] == pytest.approx(0.0)


# -- the command line -------------------------------------------------------------------
ENSEMBLE_TABLES = """
[ensemble]
members = 6
seed = 3
depth_thresholds = [0.2, 1.0]
speed_thresholds = [1.0]

[ensemble.parameters]
critical_slope = { distribution = "uniform", low = 0.15, high = 0.4 }
release_factor = { distribution = "normal", mean = 1.0, sd = 0.2, low = 0.6, high = 1.4 }

[calibration.parameters]
critical_slope = { low = 0.15, high = 0.35, steps = 5 }
manning_n = [0.1]
"""


def write_case(folder, flow_slope=0.25, tables=ENSEMBLE_TABLES,
               run="duration = 6.0\ninterval = 2.0"):
    from test_case import case_text, write_inputs

    write_inputs(folder, ".tif", crs="EPSG:32610")
    flow = f"[flow]\ncritical_slope = {flow_slope}\nparticle_height = 1.0\nrelaxation_steps = 30\n"
    path = folder / "case.toml"
    path.write_text(case_text(".tif", run=run, output="",
                              flow=flow) + tables)
    return path


def test_command_line_ensemble_resumes(tmp_path, client):
    import pandas as pd
    import rasterio
    from test_case import run_cli

    case = write_case(tmp_path)
    address = client.scheduler.address
    status, out, err = run_cli("ensemble", str(case), "--members", "4", "--scheduler", address)
    assert status == 0, err
    assert "4 completed, 0 failed" in out
    folder = tmp_path / "out"
    ds = xr.load_dataset(folder / "ensemble.nc")
    assert ds.sizes["member"] == 4 and ds["depth_threshold"].values.tolist() == [0.2, 1.0]
    assert "spatial_ref" in ds and ds["probability_reached"].attrs["grid_mapping"] == "spatial_ref"
    assert cf_failures(folder / "ensemble.nc") == []  # with its grid mapping
    with rasterio.open(folder / "probability_depth_above_0.2m.tif") as src:
        assert src.crs.to_epsg() == 32610
        p = src.read(1, masked=True)
    assert 0.0 <= p.min() and p.max() == 1.0
    np.testing.assert_allclose(p.filled(np.nan)[::-1],
                               ds["probability_of_depth_exceedance"].values[0], rtol=1e-6)
    assert len(list((folder / "members").glob("member_*.npz"))) == 4
    status, out, err = run_cli("ensemble", str(case), "--members", "6", "--scheduler", address,
                               "--quiet")
    assert status == 0, err
    table = pd.read_csv(folder / "members.csv", index_col="member")
    assert table["attempts"].tolist() == [0, 0, 0, 0, 1, 1]  # the first four were read back


def test_command_line_calibrate_finds_the_run_of_the_case(tmp_path, client):
    import json

    from test_case import run_cli

    # until rest: since issue 22 stopped debris joins the bed once its body is still
    case = write_case(tmp_path, flow_slope=0.25,
                      run="until_rest = true\nmax_time = 120.0\ninterval = 2.0")
    status, _, err = run_cli("run", str(case), "--quiet")  # the "observed" DoD
    assert status == 0, err
    dod = tmp_path / "out" / "net_bed_change.tif"
    status, out, err = run_cli("calibrate", str(case), "--observed", str(dod), "--scheduler",
                               client.scheduler.address, "--output", str(tmp_path / "cal"))
    assert status == 0, err
    record = json.loads((tmp_path / "cal" / "calibration.json").read_text())
    assert record["best"] == {"critical_slope": 0.25, "manning_n": 0.1}
    assert record["best_scores"]["f1"] == 1.0 and record["best_scores"]["score"] > 0.999
    assert record["spread"]["critical_slope"]["min"] <= 0.25
    assert record["warnings"] == [] and record["constrained"]["critical_slope"] is True


@pytest.mark.parametrize("tables, key", [
    ("[ensemble.parameters]\nfriction = 1.0\n", "ensemble.parameters.friction"),
    ('[ensemble.parameters]\ncritical_slope = { distribution = "uniform", low = 0.3, '
     'high = 0.1 }\n', "ensemble.parameters.critical_slope.high"),
    ('[ensemble.parameters]\ncritical_slope = { distribution = "beta" }\n',
     "ensemble.parameters.critical_slope.distribution"),
    ("[ensemble]\nquantiles = [0.5, 2.0]\n", "ensemble.quantiles"),
    ("[ensemble]\nmembers = 0\n", "ensemble.members"),
    ("[ensemble]\nspread = 1\n", "ensemble.spread"),
    ("[calibration.parameters]\nmanning_n = { low = 0.1, high = 0.2 }\n",
     "calibration.parameters.manning_n.steps"),
    ("[calibration.weights]\nrunout = -1.0\n", "calibration.weights"),
    ('[ensemble]\npath = "no_such_path.csv"\n[ensemble.parameters]\ncritical_slope = 0.2\n',
     "ensemble.path"),
])
def test_command_line_refuses_bad_tables_naming_the_key(tmp_path, tables, key):
    from test_case import run_cli

    case = write_case(tmp_path, tables=tables)
    status, _, err = run_cli("ensemble", str(case), "--scheduler", "synchronous")
    assert status == 2
    assert f": {key}: " in err, err
    assert not (tmp_path / "out").exists()


def test_path_from_a_file_is_the_path_given_inline(tmp_path):
    from landlab_debris.workflows.case import load_case
    from landlab_debris.workflows.case_ensemble import _base_of

    (tmp_path / "path.csv").write_text("x,y\n27.5,120.0\n27.5,60.0\n30.0,5.0\n")
    inline = write_case(tmp_path, tables="[ensemble]\npath = [[27.5, 120.0], [27.5, 60.0], "
                                         "[30.0, 5.0]]\n")
    from_inline = _base_of(load_case(inline)).path
    from_file = _base_of(load_case(write_case(tmp_path, tables='[ensemble]\npath = '
                                                               '"path.csv"\n'))).path
    np.testing.assert_array_equal(from_file, from_inline)
    assert from_file.shape == (3, 2)
    (tmp_path / "path.csv").write_text("27.5 120.0\n")  # one point: not a path
    with pytest.raises(ValueError, match="ensemble.path: path.csv: expected at least two"):
        _base_of(load_case(write_case(tmp_path, tables='[ensemble]\npath = "path.csv"\n')))
