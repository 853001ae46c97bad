"""The St. Helens 2021 example (examples/sthelens): its data, its release, its case file."""

import importlib.util
import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from landlab_debris.workflows.case import load_case
from landlab_debris.workflows.cli import main
from landlab_debris.io.rasters import read_raster

ROOT = Path(__file__).resolve().parent.parent
FOLDER = ROOT / "examples" / "sthelens"


def _copy(tmp_path, run=None, critical_slope=None):
    """The example case in tmp_path, with its [run] table or critical_slope replaced."""
    for name in ("dem.asc", "release.asc", "case.toml"):
        shutil.copy(FOLDER / name, tmp_path / name)
    text = (tmp_path / "case.toml").read_text()
    if run is not None:
        start = text.index("[run]")
        end = text.index("[output]")
        text = text[:start] + f"[run]\n{run}\n\n" + text[end:]
    if critical_slope is not None:
        text = text.replace("critical_slope = 0.156", f"critical_slope = {critical_slope}")
    (tmp_path / "case.toml").write_text(text)
    return tmp_path / "case.toml"


def test_files_are_small_and_licensed():
    sizes = {path.name: path.stat().st_size for path in FOLDER.iterdir() if path.is_file()}
    assert sum(sizes.values()) < 400_000
    assert "MIT" in (FOLDER / "LICENSE-landlab-data.md").read_text()
    assert "Landlab" in (FOLDER / "README.md").read_text()


def test_release_is_the_failure_depth_made_positive(tmp_path):
    spec = importlib.util.spec_from_file_location("make_release", FOLDER / "make_release.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    change = read_raster(FOLDER / "landslide_depth.asc").values  # NODATA as NaN
    release = read_raster(FOLDER / "release.asc").values
    failed = np.isfinite(change)
    assert failed.sum() == 30
    np.testing.assert_allclose(release[failed], -change[failed], rtol=1e-4)
    assert np.all(release[~failed] == 0.0)
    # the script writes the shipped raster again
    header, nodata, values = module.read_ascii(FOLDER / "landslide_depth.asc")
    again = module.release_from_change(values, nodata)
    shipped = module.read_ascii(FOLDER / "release.asc")[2]
    np.testing.assert_allclose(again, shipped, rtol=1e-4)


def test_case_runs_from_the_command_line(tmp_path, capsys):
    case = _copy(tmp_path, run="duration = 20.0\ninterval = 10.0")
    assert main(["run", str(case), "--quiet"]) == 0
    record = json.loads((tmp_path / "output" / "summary.json").read_text())
    assert record["event_kind"] == "slide"
    assert record["released_volume"] == pytest.approx(22_481.0, abs=1.0)
    assert record["simulated_time"] == pytest.approx(20.0)
    assert record["runout_length"] > 70.0  # it has left its scar after 20 s
    assert record["short_runout_warning"] is None


def test_a_slide_that_stops_on_its_scar_is_warned_about(tmp_path, capsys):
    """The component's default critical_slope (0.7) holds St. Helens on its release."""
    case = _copy(tmp_path, critical_slope=0.7)
    assert main(["run", str(case), "--quiet"]) == 0
    err = capsys.readouterr().err
    assert "warning:" in err and "beyond its release" in err and "critical_slope 0.7" in err
    record = json.loads((tmp_path / "output" / "summary.json").read_text())
    assert record["runout_length"] < 100.0  # the mapped event: 763 m
    assert "warning:" in (tmp_path / "output" / "summary.txt").read_text()


def test_the_shipped_case_file_is_the_documented_one():
    """examples/sthelens/case.toml as shipped: until rest (at most 600 s), n 0.1, 0.156."""
    case = load_case(FOLDER / "case.toml")
    run = case.tables["run"]
    assert run["until_rest"] is True and run["max_time"] == 600.0
    assert case.tables["flow"] == {"manning_n": 0.1, "critical_slope": 0.156}
    assert int(case.source.sum()) == 30
    # the release is inside the DEM's data: no released node on a boundary
    assert not np.any(case.source[case.grid.boundary_nodes])
    assert case.released == pytest.approx(22_481.0, abs=1.0)
