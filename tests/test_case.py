"""``landlab-debris run CASE.toml``: case files, rasters in and out, bad cases refused."""

import contextlib
import io
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import rasterio
import xarray as xr

from landlab_debris import __version__
from landlab_debris.workflows.case import RASTER_NAMES, CaseError, load_case, run_case
from landlab_debris.workflows.cli import main
from landlab_debris.io.rasters import (
    NODATA,
    grid_from_dem,
    raster_of_grid,
    read_raster,
    write_raster,
)
from landlab_debris.workflows.synthetic import landslide, valley

from cf_check import cf_failures

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "valley" / "case.toml"
STHELENS = ROOT / "examples" / "sthelens"  # Landlab's tutorial data, MIT

FAST_FLOW = """
[flow]
critical_slope = 0.15
particle_height = 1.0
relaxation_steps = 30
"""


def write_inputs(folder, suffix=".asc", crs=None, hole=False):
    """A small valley, its soil and a landslide as rasters; returns the grid."""
    grid = valley((30, 12), 5.0)
    landslide(grid, (27.5, 110.0), 12.0, 2.0)
    closed = np.asarray(grid.status_at_node) == 4
    if hole:  # NODATA pixels inside the DEM: closed nodes
        closed[[5 * 12 + 3, 5 * 12 + 4]] = True
    template = raster_of_grid(grid, crs=crs, driver="GTiff" if suffix == ".tif" else "AAIGrid")
    for stem, name in (("dem", "topographic__elevation"), ("soil", "soil__depth"),
                       ("release", "debris_flow__release_thickness")):
        write_raster(folder / f"{stem}{suffix}", grid.at_node[name], template, closed=closed)
    return grid


def case_text(suffix=".asc", run="duration = 4.0\ninterval = 2.0", output="animation = true",
              flow=FAST_FLOW, extra=""):
    return f"""
[dem]
path = "dem{suffix}"

[soil]
depth = "soil{suffix}"

[release]
thickness = "release{suffix}"
{flow}
[run]
{run}

[output]
folder = "out"
{output}
{extra}"""


def run_cli(*args):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(list(args))
    return status, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def asc_case(tmp_path_factory):
    folder = tmp_path_factory.mktemp("asc")
    write_inputs(folder)
    (folder / "case.toml").write_text(case_text())
    status, out, err = run_cli("run", str(folder / "case.toml"))
    return folder, status, out, err


@pytest.fixture(scope="module")
def tif_case(tmp_path_factory):
    folder = tmp_path_factory.mktemp("tif")
    write_inputs(folder, ".tif", crs="EPSG:32610", hole=True)
    (folder / "case.toml").write_text(case_text(".tif", output=""))
    status, out, err = run_cli("run", str(folder / "case.toml"), "--quiet")
    return folder, status, out, err


EVERY_OUTPUT = ["run.nc", "runout.png", "hazard.png", "timeseries.png", "animation.gif",
                "summary.txt", "summary.json"]


def test_ascii_case_writes_every_output(asc_case):
    folder, status, out, err = asc_case
    assert status == 0, err
    names = EVERY_OUTPUT + [f"{stem}.asc" for stem in RASTER_NAMES]
    for name in names:
        path = folder / "out" / name
        assert path.stat().st_size > 0, name
        assert f"Wrote {path}" in out
    assert (folder / "out" / "runout.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "growth factor" in out and "runout length" in out


def test_peak_rasters_match_the_netcdf(asc_case):
    folder, _, _, _ = asc_case
    dem = read_raster(folder / "dem.asc")
    with xr.open_dataset(folder / "out" / "run.nc") as ds:
        for stem, name in RASTER_NAMES.items():
            raster = read_raster(folder / "out" / f"{stem}.asc")
            assert raster.shape == dem.shape and raster.transform == dem.transform
            expected = ds[name].values[-1]
            both = np.isfinite(expected) & np.isfinite(raster.values)
            np.testing.assert_allclose(raster.values[both], expected[both], rtol=1e-6,
                                       atol=1e-9, err_msg=stem)
            if stem != "arrival_time":  # NaN only where closed
                assert np.array_equal(np.isfinite(raster.values), np.isfinite(expected))
        assert float(ds["debris_flow__max_flow_depth"][-1].max()) > 0.0


def test_summary_json(asc_case):
    folder, _, _, _ = asc_case
    summary = json.loads((folder / "out" / "summary.json").read_text())
    assert summary["released_volume"] > 400.0
    assert summary["growth_factor"] == pytest.approx(summary["delivered_volume"]
                                                     / summary["released_volume"])
    # no water: what is delivered is what was released and what the slide
    # took up, here only of its own fresh deposit (the shear law takes up
    # none of the dry in-situ soil: docs/model.md Section 6b), a few %
    released = summary["released_volume"]
    assert summary["growth_factor"] == pytest.approx(
        1.0 + summary["entrained_volume"] / released, rel=1e-9)
    assert summary["entrained_volume"] <= 0.05 * released
    assert summary["runout_length"] > 0.0
    assert summary["soil_relative_error"] < 1e-9
    assert summary["simulated_time"] == pytest.approx(4.0)
    assert "run.nc" in summary["files"]
    text = (folder / "out" / "summary.txt").read_text()
    assert "released volume" in text and "delivered" in text


def test_animation_has_frames(asc_case):
    from PIL import Image

    folder, _, _, _ = asc_case
    with Image.open(folder / "out" / "animation.gif") as gif:
        assert gif.n_frames == 3  # t = 0, 2, 4 s
        gif.seek(2)
        frame = np.asarray(gif.convert("L"))
        assert frame.std() > 5.0  # not blank


def test_geotiff_case_keeps_crs_and_transform(tif_case):
    folder, status, out, err = tif_case
    assert status == 0 and out == "" and err == ""
    dem = read_raster(folder / "dem.tif")
    assert dem.crs.to_epsg() == 32610
    for stem in RASTER_NAMES:
        with rasterio.open(folder / "out" / f"{stem}.tif") as src:
            assert src.crs.to_epsg() == 32610, stem
            assert src.transform == dem.transform, stem
            assert src.nodata == NODATA
            band = src.read(1, masked=True)[::-1]
            # the DEM's NODATA pixels are NODATA in every output
            assert np.all(band.mask[~np.isfinite(dem.values)]), stem
    for name in EVERY_OUTPUT:
        if name != "animation.gif":  # not asked for
            assert (folder / "out" / name).stat().st_size > 0, name
    assert not (folder / "out" / "animation.gif").exists()
    with xr.open_dataset(folder / "out" / "run.nc") as ds:
        assert "UTM zone 10N" in ds["spatial_ref"].attrs["spatial_ref"]
        z = ds["topographic__elevation"].values[0]
        assert np.isnan(z[5, 3]) and np.isnan(z[5, 4])  # the hole: missing, not -9999


def test_nodata_nodes_are_closed(tmp_path):
    write_inputs(tmp_path, hole=True)
    (tmp_path / "case.toml").write_text(case_text())
    case = load_case(tmp_path / "case.toml")
    assert case.grid.status_at_node[5 * 12 + 3] == 4
    assert case.grid.status_at_node[6 * 12 + 3] == 0
    assert case.grid.at_node["soil__depth"][5 * 12 + 3] == 0.0


def test_until_rest_and_constants(tmp_path):
    """Soil and release as numbers; runs until rest."""
    grid = valley((20, 9), 5.0)
    write_raster(tmp_path / "dem.asc", grid.at_node["topographic__elevation"],
                 raster_of_grid(grid), closed=grid.status_at_node == 4)
    (tmp_path / "case.toml").write_text("""
[dem]
path = "dem.asc"
edges = "closed"
[soil]
depth = 1.0
[release]
thickness = 0.3
[flow]
critical_slope = 0.7
particle_height = 0.5
[run]
until_rest = true
max_time = 200.0
interval = 5.0
[output]
maps = false
""")
    case = load_case(tmp_path / "case.toml")
    assert case.output == tmp_path / "case_output"
    assert case.released == pytest.approx(0.3 * 25.0 * len(case.grid.core_nodes))
    summary = run_case(case)
    assert summary["simulated_time"] < 200.0
    assert not case.flow.is_moving
    assert summary["at_rest"] is True and "rest_warning" not in summary
    assert (tmp_path / "case_output" / "max_flow_depth.asc").exists()
    assert (tmp_path / "case_output" / "run.nc").exists()
    assert not (tmp_path / "case_output" / "runout.png").exists()  # maps = false


def test_example_case_checks_and_runs(tmp_path):
    folder = tmp_path / "valley"
    shutil.copytree(EXAMPLE.parent, folder, ignore=shutil.ignore_patterns("output"))
    case = load_case(folder / "case.toml")
    assert case.grid.shape == (80, 40) and case.released > 1000.0
    case.tables["run"].update(until_rest=False, duration=2.0, max_time=None)
    case.tables["output"]["animation"] = False
    summary = run_case(case)
    assert summary["max_flow_depth"] > 0.0
    assert (folder / "output" / "summary.json").exists()
    # the IOOS checker, cf:1.8: no high- or medium-priority failure (there
    # were four before issue 24: _FillValue and units of time, standard names)
    assert cf_failures(folder / "output" / "run.nc") == []


def test_version():
    with pytest.raises(SystemExit) as error:
        run_cli("--version")
    assert error.value.code == 0


def test_version_text(capsys):
    with pytest.raises(SystemExit):
        main(["--version"])
    assert capsys.readouterr().out.strip() == f"landlab-debris {__version__}"


# -- bad case files ------------------------------------------------------------------
BAD_CASES = {
    "unknown table": (case_text(extra="[plot]\ncolour = 'red'\n"), "plot"),
    "unknown key": (case_text(run="duration = 4.0\nlength = 3.0"), "run.length"),
    "unknown flow key": (case_text(flow="[flow]\nfriction = 0.2\n"), "flow.friction"),
    "missing raster": (case_text().replace('"soil.asc"', '"no_such_soil.asc"'), "soil.depth"),
    "missing dem": (case_text().replace('"dem.asc"', '"nothing.asc"'), "dem.path"),
    "wrong shape": (case_text().replace('"release.asc"', '"small.asc"'), "release.thickness"),
    "negative duration": (case_text(run="duration = -4.0"), "run.duration"),
    "duration as text": (case_text(run='duration = "long"'), "run.duration"),
    "bad component value": (case_text(flow="[flow]\ncritical_slope = -1.0\n"),
                            "flow.critical_slope"),
    "bad component choice": (case_text(flow="[flow]\npressure_model = 'magic'\n"),
                             "flow.pressure_model"),
    "release exceeds soil": (case_text().replace('"soil.asc"', "0.5"), "release.thickness"),
    "negative soil": (case_text().replace('"soil.asc"', "-1.0"), "soil.depth"),
    "no duration": (case_text(run="interval = 2.0"), "run.duration"),
    "both durations": (case_text(run="duration = 4.0\nuntil_rest = true\nmax_time = 9.0"),
                       "run.duration"),
    "missing soil": (case_text().replace('[soil]\ndepth = "soil.asc"', ""), "soil.depth"),
    "bad edges": (case_text().replace('path = "dem.asc"', 'path = "dem.asc"\nedges = "up"'),
                  "dem.edges"),
    "bad time": (case_text(run="duration = 4.0\nreference_time = 'yesterday'"),
                 "run.reference_time"),
    "unknown rain key": (case_text(extra="[rain]\nrainfall__flux = 20.0\n"),
                         "rain.rainfall__flux"),
    "negative rain": (case_text(extra="[rain]\nintensity = -3.0\n"), "rain.intensity"),
    "runoff above one": (case_text(extra="[rain]\nrunoff_coefficient = 1.5\n"),
                         "rain.runoff_coefficient"),
    "rain in flow": (case_text(flow="[flow]\nrainfall_intensity = 3.0\n"),
                     "flow.rainfall_intensity"),
    "not toml": ("[dem\npath = 1", "case"),
}


@pytest.fixture(scope="module")
def bad_folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("bad")
    write_inputs(folder)
    small = valley((10, 5), 5.0)
    write_raster(folder / "small.asc", small.at_node["soil__depth"], raster_of_grid(small))
    return folder


@pytest.mark.parametrize("kind", list(BAD_CASES))
def test_bad_case_exits_2_with_one_line_and_writes_nothing(bad_folder, kind):
    text, key = BAD_CASES[kind]
    path = bad_folder / f"{kind.replace(' ', '_')}.toml"
    path.write_text(text)
    before = sorted(p.name for p in bad_folder.iterdir())
    status, out, err = run_cli("run", str(path))
    assert status == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"landlab-debris: error: {path}: {key}:"), lines[0]
    assert sorted(p.name for p in bad_folder.iterdir()) == before  # nothing written
    assert not (bad_folder / "out").exists()


def test_missing_case_file(tmp_path):
    status, _, err = run_cli("run", str(tmp_path / "none.toml"))
    assert status == 2 and "case: no such file" in err
    assert list(tmp_path.iterdir()) == []


def test_case_error_names_the_key(bad_folder):
    path = bad_folder / "direct.toml"
    path.write_text(case_text(run="duration = 0"))
    with pytest.raises(CaseError, match=r"^run.duration: must be > 0") as error:
        load_case(path)
    assert error.value.key == "run.duration"


def test_flow_parameter_from_a_raster(bad_folder):
    grid = valley((30, 12), 5.0)
    n = np.full(grid.number_of_nodes, 0.05)
    n[grid.y_of_node < 50.0] = 0.2
    write_raster(bad_folder / "manning.asc", n, raster_of_grid(grid))
    path = bad_folder / "manning.toml"
    path.write_text(case_text(flow='[flow]\nmanning_n = "manning.asc"\n'))
    case = load_case(path)
    open_ = case.grid.status_at_node != 4
    np.testing.assert_allclose(case.flow.manning_n[open_], n[open_])


def test_grid_from_dem_round_trip(tmp_path):
    grid = valley((12, 7), 10.0)
    template = raster_of_grid(grid, crs="EPSG:32610", driver="GTiff")
    write_raster(tmp_path / "z.tif", grid.at_node["topographic__elevation"], template)
    dem = read_raster(tmp_path / "z.tif")
    back = grid_from_dem(dem)
    np.testing.assert_array_equal(back.x_of_node, grid.x_of_node)
    np.testing.assert_array_equal(back.y_of_node, grid.y_of_node)
    np.testing.assert_allclose(back.at_node["topographic__elevation"],
                               grid.at_node["topographic__elevation"], rtol=1e-6)


def test_real_dem_case(tmp_path):
    dem = read_raster(STHELENS / "dem.asc")
    depth = read_raster(STHELENS / "landslide_depth.asc")
    release = np.nan_to_num(-depth.values, nan=0.0).clip(min=0.0)
    shutil.copy(STHELENS / "dem.asc", tmp_path / "dem.asc")
    write_raster(tmp_path / "release.asc", release.ravel(), dem)
    (tmp_path / "case.toml").write_text("""
[dem]
path = "dem.asc"
[soil]
depth = "release.asc"
[release]
thickness = "release.asc"
[flow]
critical_slope = 0.2
diffusion_coefficient = 0.0
relaxation_steps = 30
[run]
duration = 6.0
interval = 3.0
[output]
maps = false
""")
    status, _, err = run_cli("run", str(tmp_path / "case.toml"), "-q")
    assert status == 0, err
    summary = json.loads((tmp_path / "case_output" / "summary.json").read_text())
    assert summary["released_volume"] == pytest.approx(float(release.sum()) * 100.0)
    assert summary["max_flow_depth"] > 0.0


def test_example_rasters_come_from_the_synthetic_valley(tmp_path):
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_valley",
                                                  ROOT / "examples" / "make_valley.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    module.make(tmp_path)
    for name in ("dem.asc", "soil.asc", "release.asc"):
        ours = read_raster(tmp_path / name)
        shipped = read_raster(EXAMPLE.parent / name)
        np.testing.assert_array_equal(ours.values, shipped.values, err_msg=name)
        assert ours.transform == shipped.transform


def test_a_run_until_rest_that_stops_at_max_time_says_so(tmp_path):
    """The summary, its text and a warning say that the flow still moved at max_time."""
    write_inputs(tmp_path)
    run = "until_rest = true\nmax_time = 2.0\ninterval = 1.0"
    text = case_text(run=run, output="maps = false\nrasters = false\nnetcdf = false")
    (tmp_path / "case.toml").write_text(text)
    case = load_case(tmp_path / "case.toml")
    with pytest.warns(UserWarning, match="still moving at max_time = 2 s"):
        summary = run_case(case)
    assert summary["at_rest"] is False
    text = (case.output / "summary.txt").read_text()
    assert "came to rest" in text and "False" in text and "raise run.max_time" in text
    assert json.loads((case.output / "summary.json").read_text())["at_rest"] is False


def test_water_and_rest_speed(tmp_path):
    write_inputs(tmp_path)
    run = "until_rest = true\nmax_time = 30.0\nrest_speed = 1000.0\ninterval = 2.0"
    text = case_text(run=run,
                     output="maps = false\nrasters = false\nnetcdf = false",
                     extra="[water]\ndepth = 0.02\n")
    (tmp_path / "case.toml").write_text(text)
    case = load_case(tmp_path / "case.toml")
    water = case.grid.at_node["surface_water__depth"]
    assert np.all(water[case.grid.core_nodes] == 0.02)
    assert np.all(water[case.grid.boundary_nodes] == 0.0)
    summary = run_case(case)
    # every particle is slower than 1000 m/s: at rest after the first interval
    assert summary["simulated_time"] == pytest.approx(2.0)
    # the surface water, and the water that saturates the released soil's
    # (dry, by default) pores, 1 - c_max of its volume
    assert summary["water_added"] == pytest.approx(
        0.02 * 25.0 * len(case.grid.core_nodes) + 0.4 * summary["released_volume"])
    assert sorted(p.name for p in case.output.iterdir()) == ["summary.json", "summary.txt"]


def test_rain_table(tmp_path):
    """[rain]: an intensity through the run and a cumulative start, times the runoff."""
    write_inputs(tmp_path)
    text = case_text(output="maps = false\nrasters = false\nnetcdf = false",
                     extra="[rain]\nintensity = 36.0\nrunoff_coefficient = 0.5\n"
                           "cumulative = 10.0\n")
    (tmp_path / "case.toml").write_text(text)
    case = load_case(tmp_path / "case.toml")
    np.testing.assert_array_equal(case.flow.rainfall_intensity[case.grid.core_nodes], 36.0)
    cells = len(case.grid.core_nodes) * case.grid.dx * case.grid.dy
    # the cumulative start is on the ground: on the grid's sheet of runoff
    water = case.flow.budget.water
    assert water.pending + water.runoff == pytest.approx(0.005 * cells, rel=1e-12)
    summary = run_case(case)
    rain = 0.5 * (10.0 + 36.0 * 4.0 / 3600.0) * 1e-3 * cells
    assert summary["water_added"] == pytest.approx(rain + 0.4 * summary["released_volume"])
    assert case.flow.budget.relative_error < 1e-9


def _finite_everywhere(value, where="summary"):
    """No NaN or infinity in a JSON record (null is how it says "no value")."""
    if isinstance(value, dict):
        for key, item in value.items():
            _finite_everywhere(item, f"{where}.{key}")
    elif isinstance(value, list):
        for k, item in enumerate(value):
            _finite_everywhere(item, f"{where}[{k}]")
    elif isinstance(value, float):
        assert np.isfinite(value), where


def test_rain_case_summary_has_a_hydrograph_and_no_nan(tmp_path):
    """Rain on the valley, no release: the figures of rain, none of a slide, no NaN."""
    write_inputs(tmp_path)
    text = case_text(run="duration = 20.0\ninterval = 2.0",
                     output="rasters = false\nnetcdf = false",
                     extra="[rain]\nintensity = 200.0\ncumulative = 30.0\n")
    text = text.replace('thickness = "release.asc"', "thickness = 0.0")
    (tmp_path / "case.toml").write_text(text)
    case = load_case(tmp_path / "case.toml")
    summary = run_case(case)
    record = json.loads((case.output / "summary.json").read_text())
    _finite_everywhere(record)
    assert record["event_kind"] == "rain"
    for key in ("runout_length", "travel_angle", "growth_factor", "drop_height"):
        assert key not in record  # a runout from the top of no release means nothing
    q = record["outlet_hydrograph"]
    assert len(q["time"]) == len(q["water_discharge"]) == len(q["soil_discharge"]) == 10
    assert record["peak_water_discharge"] == max(q["water_discharge"]) > 0.0
    assert record["time_to_peak"] == q["time"][int(np.argmax(q["water_discharge"]))]
    # the hydrograph integrates to what was discharged through the outlet section
    spans = np.diff([0.0] + q["time"])
    discharged = case.flow.outlet_discharged_volume
    assert np.sum(np.array(q["water_discharge"]) * spans) == pytest.approx(
        discharged["water"], rel=1e-9)
    assert np.sum(np.array(q["soil_discharge"]) * spans) == pytest.approx(
        discharged["soil"], rel=1e-9)
    zones = record["by_zone"]
    assert sum(z["eroded"] for z in zones.values()) == pytest.approx(
        summary["eroded_volume"], rel=1e-9)
    text = (case.output / "summary.txt").read_text()
    assert "nan" not in text.lower() and "peak water discharge" in text
    assert "runout length" not in text


def test_summary_wall_time_counts_reading_and_writing(tmp_path):
    """The wall time of summary.json is the whole run: reading, running and the outputs."""
    import time

    write_inputs(tmp_path)
    (tmp_path / "case.toml").write_text(case_text())  # with the animation: slow to write
    start = time.perf_counter()
    case = load_case(tmp_path / "case.toml")
    run_case(case)
    elapsed = time.perf_counter() - start
    record = json.loads((tmp_path / "out" / "summary.json").read_text())
    # only the two summary files are written after it is taken
    assert 0.9 * elapsed <= record["wall_time"] <= elapsed
    assert record["simulation_wall_time"] < record["wall_time"]
