"""The ``landlab-debris`` command: short demos write maps, a NetCDF time series, figures."""

import contextlib
import io
import json
import runpy
import sys

import numpy as np
import pytest
import xarray as xr

from landlab_debris.workflows.cli import main

from cf_check import cf_failures

# A short, coarse variant of the landslide demo: about 1000 particles for 4 s.
FAST = ["--landslide", "--duration", "4", "--interval", "2", "--particle-height", "1.0"]


@pytest.fixture(scope="module")
def demo_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo")
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        status = main(["demo", "--output", str(out), *FAST])
    return status, out, printed.getvalue()


def test_demo_writes_png_and_netcdf(demo_run):
    status, out, _ = demo_run
    assert status == 0
    png = out / "runout.png"
    nc = out / "runout.nc"
    assert png.stat().st_size > 10_000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert nc.stat().st_size > 0
    with xr.open_dataset(nc, decode_times=False) as ds:
        np.testing.assert_allclose(ds["time"], [0.0, 2.0, 4.0])
        assert ds["debris_flow__max_flow_depth"].dims == ("time", "y", "x")
        assert float(ds["debris_flow__max_flow_depth"][-1].max()) > 0.0
        assert int(ds["number_of_particles"][-1]) > 0
        assert float(ds["soil_relative_error"].max()) < 1e-9
    assert cf_failures(nc) == []  # the IOOS checker, cf:1.8: no high or medium failure


def test_demo_prints_where_and_summary(demo_run):
    _, out, text = demo_run
    assert f"Wrote {out / 'runout.png'}" in text
    assert f"Wrote {out / 'runout.nc'}" in text
    for label in ("released volume", "runout length", "max flow depth", "max speed",
                  "deposited volume", "soil budget rel. error"):
        assert label in text
    released = float(text.split("released volume")[1].split()[0].replace(",", ""))
    assert released > 1000.0


def test_quiet_demo_prints_nothing(tmp_path, capsys):
    assert main(["demo", "--landslide", "-o", str(tmp_path / "quiet"), "--duration", "1",
                 "--particle-height", "2.0", "--quiet"]) == 0
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err == ""
    assert (tmp_path / "quiet" / "runout.nc").stat().st_size > 0
    assert (tmp_path / "quiet" / "runout.png").stat().st_size > 0


def test_rain_demo_writes_maps_and_figures(tmp_path):
    # the two-step demo, cut to one minute of rain (step 1 runs in full)
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        status = main(["demo", "-o", str(tmp_path), "--duration", "60", "--interval", "30"])
    assert status == 0
    text = printed.getvalue()
    png = tmp_path / "two_step.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    figures = json.loads((tmp_path / "two_step.json").read_text())
    assert figures["times"] == [0.0, 30.0, 60.0]
    assert figures["step1"]["released_volume"] > 0.0
    assert figures["relative_error"] < 1e-9
    for label in ("Step 1", "soil delivered past the mouth", "Zhouqu", f"Wrote {png}"):
        assert label in text


def test_no_command_prints_help(capsys):
    assert main([]) == 2
    assert "demo" in capsys.readouterr().err


def test_bad_duration_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as error:
        main(["demo", "--duration", "-3"])
    assert error.value.code == 2
    assert "must be > 0" in capsys.readouterr().err


def test_python_dash_m(monkeypatch, capsys):
    monkeypatch.setattr(sys, "argv", ["landlab_debris", "demo", "--help"])
    with pytest.raises(SystemExit) as error:
        runpy.run_module("landlab_debris", run_name="__main__")
    assert error.value.code == 0
    out = capsys.readouterr().out
    assert "--output" in out and "--duration" in out
