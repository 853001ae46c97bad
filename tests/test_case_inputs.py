"""The case file's inputs under the API's rules (issue 24): refusals, NODATA, DoDs, CRS, rain.

Every refusal of the Python API has a case-file twin here: the same grid
refused by ``DebrisFlowParticles`` and, through ``landlab-debris run``, exit
status 2, one line naming the key, the raster, the node count and the first
node, and no output folder.
"""

import json
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
import rasterio
import xarray as xr
from affine import Affine
from pyproj import CRS

from landlab_debris import DebrisFlowParticles
from landlab_debris.workflows.case import load_case, run_case
from landlab_debris.io.rasters import NODATA, grid_from_dem, read_raster
from landlab_debris.grid.rain import MM_PER_HR

from test_case import run_cli

SHAPE = (8, 6)  # rows, columns: a tiny tilted plane
DX = 5.0
TRANSFORM = Affine(DX, 0.0, 1000.0, 0.0, -DX, 2000.0 + SHAPE[0] * DX)
FAST = "[flow]\ncritical_slope = 0.3\nparticle_height = 1.0\nrelaxation_steps = 10\n"


def write_tif(path, rows, crs="EPSG:32610", nodata=NODATA):
    """A GeoTIFF of ``rows`` (top row first, as in the file); NaN written as NaN."""
    rows = np.asarray(rows, dtype="float32")
    with rasterio.open(path, "w", driver="GTiff", height=rows.shape[0], width=rows.shape[1],
                       count=1, dtype="float32", crs=crs, transform=TRANSFORM,
                       nodata=nodata) as dst:
        dst.write(rows, 1)
    return path


def plane():
    """Elevations of the plane (top row first): 1 m lower per row towards the south."""
    return np.repeat(np.arange(SHAPE[0], 0, -1, dtype=float)[:, None], SHAPE[1], axis=1)


def write_case(folder, dem=None, soil=None, release=None, dem_keys="", soil_value=None,
               release_value=None, extra="", run="duration = 2.0\ninterval = 1.0",
               crs="EPSG:32610", flow=FAST):
    """dem.tif, soil.tif, release.tif and case.toml in ``folder``; returns the case path."""
    write_tif(folder / "dem.tif", plane() if dem is None else dem, crs=crs)
    write_tif(folder / "soil.tif", np.full(SHAPE, 2.0) if soil is None else soil, crs=crs)
    write_tif(folder / "release.tif",
              release if release is not None else _default_release(), crs=crs)
    soil_value = soil_value or '"soil.tif"'
    release_value = release_value or '"release.tif"'
    path = folder / "case.toml"
    path.write_text(f"""
[dem]
path = "dem.tif"
{dem_keys}
[soil]
depth = {soil_value}

[release]
thickness = {release_value}

{flow}
[run]
{run}

[output]
folder = "out"
maps = false
{extra}""")
    return path


def _default_release():
    rows = np.zeros(SHAPE)
    rows[2:4, 2:4] = 1.0  # four core nodes
    return rows


def refused(path, key, *pieces):
    """Exit status 2, one line on stderr starting with the key and holding the pieces."""
    status, out, err = run_cli("run", str(path))
    assert status == 2, err
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"landlab-debris: error: {path}: {key}: "), lines[0]
    for piece in pieces:
        assert piece in lines[0], (piece, lines[0])
    assert not (path.parent / "out").exists()  # nothing written
    return lines[0]


def api_grid(folder):
    """The grid of folder's rasters as a user of the Python API would build it."""
    grid = grid_from_dem(read_raster(folder / "dem.tif"))
    grid.add_field("soil__depth", np.nan_to_num(read_raster(folder / "soil.tif").values.ravel()),
                   at="node")
    grid.add_field("debris_flow__release_thickness",
                   np.nan_to_num(read_raster(folder / "release.tif").values.ravel()), at="node")
    return grid


def node_of(row, col):
    """Node id of the file's pixel (row counted from the top)."""
    return (SHAPE[0] - 1 - row) * SHAPE[1] + col


# -- the twins of the API's refusals -----------------------------------------------
def test_release_on_the_dem_edge(tmp_path):
    release = _default_release()
    release[0, 2] = release[0, 3] = 0.5  # two pixels of the northern (open) edge
    path = write_case(tmp_path, release=release)
    with pytest.raises(ValueError, match=f"must be zero on boundary nodes.*node "
                                         f"{node_of(0, 2)}: 0.5"):
        DebrisFlowParticles(api_grid(tmp_path))
    refused(path, "release.thickness", "release.tif", "must be zero on boundary nodes",
            f"node {node_of(0, 2)}: 0.5", "2 node(s) in all")


def test_release_inside_the_dem_nodata(tmp_path):
    dem = plane()
    dem[4, 3] = NODATA  # a hole, declared NODATA
    release = _default_release()
    release[4, 3] = 0.75
    path = write_case(tmp_path, dem=dem, release=release)
    grid = api_grid(tmp_path)
    assert grid.status_at_node[node_of(4, 3)] == 4  # the hole is a wall ...
    with pytest.raises(ValueError, match=f"boundary nodes.*node {node_of(4, 3)}: 0.75"):
        DebrisFlowParticles(grid)  # ... and the API refuses a release on it
    refused(path, "release.thickness", "release.tif", f"node {node_of(4, 3)}: 0.75",
            "1 node(s) in all")


def test_nan_in_the_dem_that_is_not_nodata(tmp_path):
    dem = plane()
    dem[5, 1] = np.nan  # NODATA is -9999: this NaN is a bad value, not a hole
    path = write_case(tmp_path, dem=dem)
    grid = api_grid(tmp_path)
    assert grid.status_at_node[node_of(5, 1)] == 0  # not made a wall behind the user's back
    with pytest.raises(ValueError, match=f"topographic__elevation: contains NaN.*node "
                                         f"{node_of(5, 1)}: nan"):
        DebrisFlowParticles(grid)
    refused(path, "dem.path", "dem.tif", "contains NaN", f"node {node_of(5, 1)}: nan",
            "1 node(s) in all", "declare them NODATA")


def test_nan_declared_nodata_is_a_wall(tmp_path):
    dem = plane()
    dem[5, 1] = np.nan
    write_tif(tmp_path / "dem_nan.tif", dem, nodata=np.nan)  # NaN *is* the NODATA value
    path = write_case(tmp_path)
    path.write_text(path.read_text().replace('"dem.tif"', '"dem_nan.tif"'))
    case = load_case(path)
    assert case.grid.status_at_node[node_of(5, 1)] == 4


def test_release_thicker_than_the_soil(tmp_path):
    soil = np.full(SHAPE, 2.0)
    soil[2, 2] = soil[3, 3] = soil[3, 2] = 0.25
    path = write_case(tmp_path, soil=soil)
    with pytest.raises(ValueError, match=f"exceeds soil__depth at 3 node\\(s\\) \\(node "
                                         f"{node_of(3, 2)}: 1.0\\)"):
        DebrisFlowParticles(api_grid(tmp_path))
    refused(path, "release.thickness", "release.tif", "exceeds soil__depth at 3 node(s)",
            f"node {node_of(3, 2)}: 1.0")


def test_negative_soil(tmp_path):
    soil = np.full(SHAPE, 2.0)
    soil[6, 4] = -1.0
    path = write_case(tmp_path, soil=soil)
    refused(path, "soil.depth", "soil.tif", "must not be negative",
            f"node {node_of(6, 4)}: -1.0", "1 node(s) in all")


# -- NODATA per raster -------------------------------------------------------------
def soil_with_holes():
    soil = np.full(SHAPE, 2.0)
    soil[5, 2] = soil[5, 3] = NODATA
    return soil


def test_soil_nodata_is_an_error_by_default(tmp_path):
    path = write_case(tmp_path, soil=soil_with_holes())
    refused(path, "soil.depth", "soil.tif", "NODATA at 2 node(s) where the DEM has data",
            f"first node {node_of(5, 2)}", 'nodata = "zero"')


@pytest.mark.parametrize("rule", ["zero", "wall"])
def test_soil_nodata_as_zero_or_wall(tmp_path, rule):
    path = write_case(tmp_path, soil=soil_with_holes(),
                      soil_value=f'{{ path = "soil.tif", nodata = "{rule}" }}')
    case = load_case(path)
    holes = [node_of(5, 2), node_of(5, 3)]
    assert np.all(case.grid.at_node["soil__depth"][holes] == 0.0)
    assert np.all(case.grid.status_at_node[holes] == (4 if rule == "wall" else 0))
    assert case.grid.status_at_node[node_of(5, 4)] == 0


def test_dem_nodata_error(tmp_path):
    dem = plane()
    dem[4, 3] = NODATA
    path = write_case(tmp_path, dem=dem, dem_keys='nodata = "error"')
    refused(path, "dem.path", "dem.tif", "NODATA at 1 node(s)", f"first node {node_of(4, 3)}")


def test_bad_nodata_rule_and_kind(tmp_path):
    path = write_case(tmp_path, release_value='{ path = "release.tif", nodata = "fill" }')
    refused(path, "release.thickness.nodata", "'zero', 'error', 'wall'")
    path = write_case(tmp_path, release_value='{ path = "release.tif", kind = "dod" }')
    refused(path, "release.thickness.kind", "negative_change")
    path = write_case(tmp_path, release_value='{ nodata = "zero" }')
    refused(path, "release.thickness.path", "required")


def test_failure_depth_from_a_dem_of_difference(tmp_path):
    """St. Helens' form: a negative elevation change, NODATA outside the slide."""
    change = np.full(SHAPE, NODATA)
    change[2:4, 2:4] = [[-1.5, -0.5], [-1.0, 0.3]]  # 0.3: a rise inside the scar
    write_tif(tmp_path / "dod.tif", change)
    path = write_case(tmp_path, release_value='{ path = "dod.tif", kind = "negative_change" }')
    case = load_case(path)
    release = case.grid.at_node["debris_flow__release_thickness"]
    expected = {node_of(2, 2): 1.5, node_of(2, 3): 0.5, node_of(3, 2): 1.0}
    for node, depth in expected.items():
        assert release[node] == depth
    assert np.count_nonzero(release) == 3  # NODATA read as 0 (the release default), rise as 0
    assert case.released == pytest.approx(3.0 * DX * DX)


# -- CRS ---------------------------------------------------------------------------
def test_a_crs_in_feet_is_refused(tmp_path):
    path = write_case(tmp_path, crs="EPSG:2927")  # Washington South, US survey feet
    refused(path, "dem.path", "dem.tif", "US survey foot", "not metres")


def test_a_geographic_crs_is_refused(tmp_path):
    path = write_case(tmp_path, dem_keys='crs = "EPSG:4326"', crs=None)
    refused(path, "dem.crs", "degree", "not metres")


def test_crs_key_and_warning_without_one(tmp_path):
    path = write_case(tmp_path, crs=None)
    with pytest.warns(UserWarning, match="dem.tif has no CRS"):
        case = load_case(path)
    assert case.dem.crs is None
    status, out, err = run_cli("run", str(path))
    assert status == 0, err
    assert "Warning: dem.tif has no CRS" in out  # a line in the run's output

    path.write_text(path.read_text().replace('path = "dem.tif"',
                                             'path = "dem.tif"\ncrs = "EPSG:32610"'))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no warning now
        case = load_case(path)
    run_case(case)
    with rasterio.open(tmp_path / "out" / "max_flow_depth.tif") as src:
        assert src.crs.to_epsg() == 32610
    with xr.open_dataset(tmp_path / "out" / "run.nc") as ds:
        assert CRS.from_wkt(ds["spatial_ref"].attrs["spatial_ref"]).to_epsg() == 32610


def test_crs_key_that_contradicts_the_dem(tmp_path):
    path = write_case(tmp_path, dem_keys='crs = "EPSG:32611"')
    refused(path, "dem.crs", "EPSG:32611 differs from the CRS of dem.tif", "UTM zone 10N")


def test_prj_beside_a_tiff(tmp_path):
    write_case(tmp_path, crs=None)
    (tmp_path / "dem.prj").write_text(CRS.from_epsg(32610).to_wkt("WKT1_ESRI"))
    assert read_raster(tmp_path / "dem.tif").crs.to_epsg() == 32610


# -- rain schedules ----------------------------------------------------------------
def rain_case(folder, rain, run="duration = 130.0\ninterval = 20.0"):
    # rain flows on the grid's sheet (or, as particles, from 0.2 mm on a cell)
    path = write_case(folder, release_value="0.0", run=run,
                      flow=FAST + "rain_particle_depth = 0.0002\n",
                      extra="rasters = false\nnetcdf = false\n" + rain)
    return load_case(path)


def water_added_by(case, duration):
    summary = run_case(case)
    assert summary["simulated_time"] == pytest.approx(duration)
    assert case.flow.budget.water.relative_error < 1e-9
    return case.flow.budget.water.added


def core_area(case):
    return len(case.grid.core_nodes) * case.grid.dx * case.grid.dy


def test_hyetograph_adds_its_integral(tmp_path):
    """Rows of (min, mm/hr): each holds to the next; the last to the end of the run."""
    case = rain_case(tmp_path, '[rain]\nhyetograph = [[0, 20.0], [0.5, 80.0], [1.25, 0.0], '
                               '[1.75, 40.0]]\ntime_unit = "min"\nrunoff_coefficient = 0.5\n')
    assert [t for t, _ in case.rain_schedule] == [0.0, 30.0, 75.0, 105.0]
    # 30 s at 20, 45 s at 80, 30 s at 0, then 25 s at 40 mm/hr (to 130 s)
    integral = (30.0 * 20.0 + 45.0 * 80.0 + 30.0 * 0.0 + 25.0 * 40.0) * MM_PER_HR
    added = water_added_by(case, 130.0)
    assert added == pytest.approx(0.5 * integral * core_area(case), rel=1e-12)
    water = case.flow.budget.water
    assert water.moving + water.runoff + water.outflow > 0.1 * added  # it flows, not waits
    assert water.outflow > 0.0


def test_rain_for_a_duration(tmp_path):
    case = rain_case(tmp_path, "[rain]\nintensity = 60.0\nduration = 47.0\n")
    added = water_added_by(case, 130.0)
    assert added == pytest.approx(60.0 * 47.0 * MM_PER_HR * core_area(case), rel=1e-12)


def test_hyetograph_from_a_csv_file_starting_late(tmp_path):
    (tmp_path / "storm.csv").write_text("time_s,mm_per_hr\n12.5,30\n40,90\n100,0\n")
    case = rain_case(tmp_path, '[rain]\nhyetograph = "storm.csv"\n')
    assert case.rain_schedule[0] == (0.0, 0.0)  # dry until the first row
    integral = (27.5 * 30.0 + 60.0 * 90.0) * MM_PER_HR
    assert water_added_by(case, 130.0) == pytest.approx(integral * core_area(case), rel=1e-12)


@pytest.mark.parametrize("rain, key", [
    ("hyetograph = [[0, 10.0], [0, 20.0]]", "rain.hyetograph"),
    ("hyetograph = [[0, -10.0]]", "rain.hyetograph[0]"),
    ("hyetograph = [[0, 10.0, 3.0]]", "rain.hyetograph"),
    ("hyetograph = [[0, 10.0]]\nintensity = 5.0", "rain.intensity"),
    ("time_unit = \"min\"", "rain.time_unit"),
    ("hyetograph = \"none.csv\"", "rain.hyetograph"),
])
def test_bad_rain_schedules(tmp_path, rain, key):
    path = write_case(tmp_path, extra=f"[rain]\n{rain}\n")
    refused(path, key)


def test_until_rest_with_a_hyetograph_stops_at_rest(tmp_path):
    """The schedule's calls do not break until_rest: a dry run stops at once."""
    case = rain_case(tmp_path, "[rain]\nhyetograph = [[50, 10.0]]\n",
                     run="until_rest = true\nmax_time = 130.0\ninterval = 20.0")
    summary = run_case(case)
    assert summary["simulated_time"] == pytest.approx(20.0)
    assert case.flow.budget.water.added == 0.0
    assert math.isfinite(json.loads((case.output / "summary.json").read_text())[
        "simulated_time"])


def test_ensemble_refuses_a_rain_schedule_before_writing(tmp_path):
    path = write_case(tmp_path, extra='[rain]\nhyetograph = [[0, 10.0]]\n[ensemble]\nmembers = 2\n'
                                      '[ensemble.parameters]\ncritical_slope = { distribution = '
                                      '"uniform", low = 0.2, high = 0.4 }\n')
    status, out, err = run_cli("ensemble", str(path))
    assert status == 2 and out == ""
    assert err.startswith(f"landlab-debris: error: {path}: rain.hyetograph: ")
    assert not (tmp_path / "out").exists()


def test_the_new_keys_are_documented():
    from landlab_debris.workflows.case import SCHEMA

    ROOT = Path(__file__).resolve().parent.parent
    guide = (ROOT / "docs" / "case_file.md").read_text()
    for key in ("dem.nodata", "dem.crs", "rain.duration", "rain.hyetograph", "rain.time_unit",
                "<raster>.nodata", "<raster>.kind"):
        table, _, name = key.partition(".")
        assert table == "<raster>" or name in SCHEMA[table], key
        assert f"| `{key}` |" in guide, key
    assert "docs/case_file.md" in (ROOT / "README.md").read_text()
    example = (ROOT / "examples" / "valley" / "case.toml").read_text()
    assert "negative_change" in example and "hyetograph" in example


def test_a_raster_in_another_crs_is_refused(tmp_path):
    path = write_case(tmp_path)
    write_tif(tmp_path / "soil.tif", np.full(SHAPE, 2.0), crs="EPSG:32611")
    refused(path, "soil.depth", "soil.tif: its CRS differs from the DEM's")


def test_recorder_refuses_a_bad_schedule_before_running():
    from landlab_debris.io import Recorder
    from landlab_debris.workflows.synthetic import valley

    flow = DebrisFlowParticles(valley((10, 6), 5.0))
    with pytest.raises(ValueError, match=r"rain\[1\]: must be >= 0"):
        Recorder(flow).run(10.0, rain=[(0.0, 5.0), (4.0, -1.0)])
    assert flow.time == 0.0


def test_a_parameter_raster_takes_a_table_and_names_itself(tmp_path):
    manning = np.full(SHAPE, 0.08)
    manning[6, 1] = NODATA
    write_tif(tmp_path / "manning.tif", manning)
    path = write_case(tmp_path, flow=FAST + 'manning_n = "manning.tif"\n')
    refused(path, "flow.manning_n", "manning.tif: NODATA at 1 node(s)",
            f"first node {node_of(6, 1)}")
    path = write_case(tmp_path, flow=FAST + 'manning_n = { path = "manning.tif", '
                                            'nodata = "wall" }\n')
    case = load_case(path)
    assert case.grid.status_at_node[node_of(6, 1)] == 4
    assert case.flow.manning_n[node_of(5, 1)] == pytest.approx(0.08)
    manning[6, 1] = -0.5
    write_tif(tmp_path / "manning.tif", manning)
    path = write_case(tmp_path, flow=FAST + 'manning_n = "manning.tif"\n')
    refused(path, "flow.manning_n", "manning.tif: every value must be >= 0",
            f"node {node_of(6, 1)}: -0.5", "1 node(s) in all")
    path = write_case(tmp_path, flow=FAST + 'pressure_model = "magic"\n')
    line = refused(path, "flow.pressure_model", "'magic'")
    assert "magic:" not in line  # a choice, not a raster
