"""Recording a run as an xarray Dataset, and writing it to NetCDF."""

import io
import sys

import numpy as np
import pytest
import xarray as xr

from landlab_debris import DebrisFlowParticles
from landlab_debris.io import (
    DEFAULT_FIELDS,
    Recorder,
    run_and_record,
    write_netcdf,
)
from landlab_debris.workflows.synthetic import landslide, valley

DURATION = 12.0
INTERVAL = 4.0


def small_run():
    grid = valley((30, 12), 5.0)
    landslide(grid, (25.0, 110.0), 12.0, 2.0)
    flow = DebrisFlowParticles(grid, critical_slope=0.15, particle_height=0.5,
                               relaxation_steps=50)
    return grid, flow


@pytest.fixture(scope="module")
def recorded():
    grid, flow = small_run()
    ds = run_and_record(flow, DURATION, INTERVAL, progress=False)
    return grid, flow, ds


def test_dims_and_coords(recorded):
    grid, _, ds = recorded
    ny, nx = grid.shape
    for name in DEFAULT_FIELDS:
        assert ds[name].dims == ("time", "y", "x")
        assert ds[name].shape == (4, ny, nx)
    np.testing.assert_array_equal(ds["time"], [0.0, 4.0, 8.0, 12.0])
    np.testing.assert_array_equal(ds["x"], grid.x_of_node[:nx])
    np.testing.assert_array_equal(ds["y"], grid.y_of_node[::nx])
    # (y, x) indexing puts each node value at its coordinates
    fresh, _ = small_run()
    node = 7 * nx + 5
    z = ds["topographic__elevation"].isel(time=0).sel(x=grid.x_of_node[node],
                                                       y=grid.y_of_node[node])
    assert float(z) == fresh.at_node["topographic__elevation"][node]
    # CF time units need a date: a nominal one, said so in the comment
    assert ds["time"].attrs["units"] == "seconds since 1970-01-01 00:00:00"
    assert ds["time"].attrs["standard_name"] == "time"
    assert "since the component was created" in ds["time"].attrs["long_name"]
    assert "nominal" in ds["time"].attrs["comment"]
    assert ds["x"].attrs["units"] == ds["y"].attrs["units"] == "m"
    assert ds["status_at_node"].dims == ("y", "x")
    np.testing.assert_array_equal(ds["status_at_node"].values.ravel(), grid.status_at_node)


def test_field_attrs_from_component_info(recorded):
    _, _, ds = recorded
    for name in DEFAULT_FIELDS:
        units = DebrisFlowParticles.var_units(name)
        assert ds[name].attrs["units"] == ("1" if units == "-" else units)
        assert ds[name].attrs["long_name"] == DebrisFlowParticles.var_definition(name)
    assert ds["debris_flow__speed"].attrs["units"] == "m/s"
    assert ds["soil_moving"].attrs["units"] == "m3"
    assert ds.attrs["component"] == "DebrisFlowParticles"
    assert ds.attrs["critical_slope"] == pytest.approx(0.15)
    assert ds.attrs["particle_height"] == pytest.approx(0.5)
    assert ds.attrs["pressure_model"] == "sph"


def test_snapshots_are_copies_of_the_fields(recorded):
    grid, _, ds = recorded
    last = ds.isel(time=-1)
    open_ = grid.status_at_node != 4
    for name in DEFAULT_FIELDS:
        np.testing.assert_array_equal(last[name].values.ravel()[open_],
                                      grid.at_node[name][open_])
        assert np.all(np.isnan(last[name].values.ravel()[~open_]))  # closed: missing
    first = ds.isel(time=0)
    # before the run: the release is in place and nothing has flowed yet
    assert float(first["debris_flow__release_thickness"].max()) == pytest.approx(2.0)
    assert float(first["debris_flow__max_flow_depth"].max()) == 0.0
    assert float(last["debris_flow__release_thickness"].max()) == 0.0
    assert float(last["debris_flow__max_flow_depth"].max()) > 0.0
    # the maximum depth never decreases in time
    peak = ds["debris_flow__max_flow_depth"].values[:, open_.reshape(grid.shape)]
    assert np.all(np.diff(peak, axis=0) >= 0.0)


def test_particles_and_budget_series(recorded):
    _, flow, ds = recorded
    n = ds["number_of_particles"].values
    assert n[0] == 0 and n[1] > 0
    assert n[-1] == flow.number_of_particles
    assert ds["number_of_particles"].dims == ("time",)
    for material in ("soil", "water"):
        assert np.all(ds[f"{material}_relative_error"].values < 1e-9)
        total = (ds[f"{material}_moving"] + ds[f"{material}_bed"] + ds[f"{material}_outflow"])
        inputs = (ds[f"{material}_initial_bed"] + ds[f"{material}_added"]
                  + ds[f"{material}_external"])
        np.testing.assert_allclose(total, inputs, rtol=1e-9)
    # the soil moved: released at the first step, in the particles afterwards
    assert ds["soil_released"][0] == 0.0
    assert ds["soil_released"][1] > 0.0
    assert ds["soil_moving"][1] > 0.0
    assert float(ds["soil_released"][-1]) == pytest.approx(flow.budget.soil.released)


def test_netcdf_round_trip(recorded, tmp_path):
    _, _, ds = recorded
    path = write_netcdf(ds, tmp_path / "run.nc")
    assert path.stat().st_size > 0
    with xr.open_dataset(path, decode_times=False) as back:  # times as seconds
        xr.testing.assert_identical(back.load(), ds)


def test_netcdf_round_trip_scipy(recorded, tmp_path):
    pytest.importorskip("scipy")
    _, _, ds = recorded
    path = write_netcdf(ds, tmp_path / "run3.nc", engine="scipy")
    with xr.open_dataset(path, engine="scipy", decode_times=False) as back:
        for name in ds.data_vars:
            np.testing.assert_array_equal(back[name].values, ds[name].values)
            assert back[name].attrs.keys() == ds[name].attrs.keys()
            for key, value in ds[name].attrs.items():
                np.testing.assert_array_equal(back[name].attrs[key], value)
        np.testing.assert_array_equal(back["time"], ds["time"])


def test_duration_not_a_multiple_of_interval():
    _, flow = small_run()
    ds = run_and_record(flow, 5.0, 2.0, progress=False)
    np.testing.assert_allclose(ds["time"], [0.0, 2.0, 4.0, 5.0])
    assert flow.time == pytest.approx(5.0)


def test_chosen_fields_only():
    _, flow = small_run()
    ds = run_and_record(flow, 1.0, 1.0, fields=["debris_flow__flow_depth"], progress=False)
    fields = [name for name in ds.data_vars if ds[name].ndim == 3]
    assert fields == ["debris_flow__flow_depth"]


def test_unknown_field_is_refused():
    _, flow = small_run()
    with pytest.raises(ValueError, match="no_such_field"):
        Recorder(flow, fields=["no_such_field"])


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_duration_or_interval(bad):
    _, flow = small_run()
    with pytest.raises(ValueError):
        run_and_record(flow, bad, 1.0, progress=False)
    with pytest.raises(ValueError):
        run_and_record(flow, 1.0, bad, progress=False)
    assert flow.time == 0.0  # nothing ran


def test_recorder_continues_a_run():
    _, flow = small_run()
    recorder = Recorder(flow, interval=1.0)
    recorder.run(2.0, progress=False)
    recorder.run(1.0, progress=False)  # no duplicate snapshot at t = 2
    assert recorder.times == (0.0, 1.0, 2.0, 3.0)
    assert recorder.to_dataset()["time"].size == 4


def test_progress_bar_on_request(capsys):
    _, flow = small_run()
    run_and_record(flow, 2.0, 1.0, progress=True)
    err = capsys.readouterr().err
    assert "100%" in err and "[" in err and err.endswith("\n")


def test_no_progress_bar_by_default_when_not_a_terminal(capsys):
    _, flow = small_run()
    run_and_record(flow, 1.0, 1.0)  # pytest's captured stderr is not a TTY
    assert capsys.readouterr().err == ""
    run_and_record(flow, 1.0, 1.0, progress=False)
    assert capsys.readouterr().err == ""


def test_progress_bar_by_default_on_a_terminal(monkeypatch):
    class Terminal(io.StringIO):
        def isatty(self):
            return True

    terminal = Terminal()
    monkeypatch.setattr("sys.stderr", terminal)
    _, flow = small_run()
    run_and_record(flow, 2.0, 1.0)
    assert "100%" in terminal.getvalue()


def test_netcdf_falls_back_to_scipy_without_netcdf4(recorded, tmp_path, monkeypatch):
    pytest.importorskip("scipy")
    _, _, ds = recorded
    monkeypatch.setitem(sys.modules, "netCDF4", None)  # import netCDF4 now fails
    path = write_netcdf(ds, tmp_path / "fallback.nc")
    assert path.read_bytes()[:3] == b"CDF"  # NetCDF-3 classic, not HDF5
    with xr.open_dataset(path, engine="scipy") as back:
        np.testing.assert_array_equal(back["debris_flow__max_flow_depth"],
                                      ds["debris_flow__max_flow_depth"])


def test_netcdf4_by_default(recorded, tmp_path):
    pytest.importorskip("netCDF4")
    _, _, ds = recorded
    path = write_netcdf(ds, tmp_path / "default.nc")
    assert path.read_bytes()[:4] == b"\x89HDF"  # NetCDF-4 is HDF5


def test_cf_attributes(recorded):
    _, _, ds = recorded
    assert ds.attrs["Conventions"] == "CF-1.8"
    assert "history" in ds.attrs and "docs/model.md" in ds.attrs["references"]
    assert ds["topographic__elevation"].attrs["standard_name"] == "surface_altitude"
    assert ds["debris_flow__soil_concentration"].attrs["units"] == "1"
    assert ds["number_of_particles"].attrs["units"] == "1"
    assert ds["debris_flow__arrival_time"].attrs["units"] == "s"
    assert ds["debris_flow__max_momentum_flux"].attrs["units"] == "m3/s2"
    for name in ds.data_vars:
        assert ds[name].attrs.get("units") != "-", name
    assert ds["status_at_node"].attrs["flag_meanings"].split()[-1] == "closed"
    assert "spatial_ref" not in ds  # no CRS given


def test_closed_nodes_are_missing_values_in_the_file(recorded, tmp_path):
    grid, _, ds = recorded
    path = write_netcdf(ds, tmp_path / "cf.nc")
    netCDF4 = pytest.importorskip("netCDF4")
    with netCDF4.Dataset(path) as nc:
        var = nc.variables["topographic__elevation"]
        assert np.isnan(var._FillValue)
        z = var[-1]
        closed = (grid.status_at_node == 4).reshape(grid.shape)
        assert np.all(np.ma.getmaskarray(z)[closed])
        assert not np.any(np.ma.getmaskarray(z)[~closed])
        assert float(z.min()) > -9999.0


def test_crs_as_grid_mapping_and_reference_time(tmp_path):
    _, flow = small_run()
    ds = run_and_record(flow, 2.0, 1.0, progress=False, crs="EPSG:32610",
                        reference_time="2021-12-01T06:00:00")
    assert ds["spatial_ref"].attrs["grid_mapping_name"] == "transverse_mercator"
    assert "UTM zone 10N" in ds["spatial_ref"].attrs["spatial_ref"]
    assert ds["debris_flow__max_flow_depth"].attrs["grid_mapping"] == "spatial_ref"
    assert ds["x"].attrs["standard_name"] == "projection_x_coordinate"
    assert ds["time"].attrs["units"] == "seconds since 2021-12-01 06:00:00"
    assert ds["time"].attrs["standard_name"] == "time"
    path = write_netcdf(ds, tmp_path / "crs.nc")
    with xr.open_dataset(path) as back:  # times decoded as dates
        assert str(back["time"].values[1])[:19] == "2021-12-01T06:00:01"
    with xr.open_dataset(path, decode_times=False) as back:
        xr.testing.assert_identical(back.load(), ds)


def test_netcdf_readable_by_gdal(tmp_path):
    rasterio = pytest.importorskip("rasterio")
    grid, flow = small_run()
    ds = run_and_record(flow, 2.0, 2.0, progress=False, crs="EPSG:32610")
    path = write_netcdf(ds, tmp_path / "gdal.nc")
    try:
        src = rasterio.open(f'netcdf:"{path}":debris_flow__max_flow_depth')
    except rasterio.errors.RasterioIOError:
        pytest.skip("this GDAL has no netCDF driver")
    with src:
        assert src.crs.to_epsg() == 32610
        assert src.count == 2  # one band per time
        assert src.res == (grid.dx, grid.dx)
        band = src.read(2)[::-1]  # GDAL puts north up
        expected = ds["debris_flow__max_flow_depth"].values[-1]
        open_ = np.isfinite(expected)
        np.testing.assert_allclose(band[open_], expected[open_])


def test_run_until_rest_stops_the_recording():
    grid = valley((30, 12), 5.0)
    landslide(grid, (25.0, 60.0), 10.0, 1.0)
    flow = DebrisFlowParticles(grid, critical_slope=0.5, relaxation_steps=50)
    recorder = Recorder(flow, interval=5.0)
    done = recorder.run(300.0, progress=False, until_rest=True)
    assert done < 300.0 and not flow.is_moving
    assert recorder.times[-1] == pytest.approx(done)
    assert int(recorder.to_dataset()["number_of_particles"][-2]) > 0  # moving one snapshot before


def test_progress_shows_particles_and_moving_volume(capsys):
    _, flow = small_run()
    run_and_record(flow, 2.0, 1.0, progress=True)
    err = capsys.readouterr().err
    assert "particles" in err and "m3 moving" in err and "2/2 s" in err


@pytest.mark.parametrize("epsg", [32610, 27700])
def test_crs_round_trip_through_geotiff_and_netcdf(tmp_path, epsg):
    """The CRS written is the CRS read back: GeoTIFF tags, and the NetCDF grid mapping."""
    from pyproj import CRS

    from landlab_debris.io.rasters import raster_of_grid, read_raster, write_raster

    grid, flow = small_run()
    crs = CRS.from_epsg(epsg)
    template = raster_of_grid(grid, crs=f"EPSG:{epsg}", driver="GTiff")
    write_raster(tmp_path / "z.tif", grid.at_node["topographic__elevation"], template)
    assert CRS.from_wkt(read_raster(tmp_path / "z.tif").crs.to_wkt()).equals(crs)
    ds = run_and_record(flow, 1.0, 1.0, progress=False, crs=crs)
    write_netcdf(ds, tmp_path / "crs.nc")
    with xr.open_dataset(tmp_path / "crs.nc") as back:
        mapping = back[back["debris_flow__flow_depth"].attrs["grid_mapping"]].attrs
        assert CRS.from_wkt(mapping["spatial_ref"]).equals(crs)  # as GDAL reads it
        assert CRS.from_cf(mapping).equals(crs)  # as CF readers rebuild it
