"""Pictures of a run: maps, particles, time series and animation, on the Agg backend."""

import numpy as np
import pytest
from PIL import Image

from landlab_debris import DebrisFlowParticles
from landlab_debris.io import run_and_record
from landlab_debris.plot import animate, plot_maps, plot_particles, plot_runout, plot_time_series
from landlab_debris.summary import event_summary, front_distance, runout_length
from landlab_debris.synthetic import landslide, valley


@pytest.fixture(scope="module")
def run():
    grid = valley((30, 12), 5.0)
    release = landslide(grid, (27.5, 110.0), 12.0, 2.0)
    source = release > 0.0
    released = float(release.sum() * grid.dx**2)
    flow = DebrisFlowParticles(grid, critical_slope=0.15, relaxation_steps=30)
    ds = run_and_record(flow, 9.0, 3.0, progress=False)
    return grid, flow, ds, source, released


def not_blank(path, min_std=5.0):
    with Image.open(path) as image:
        pixels = np.asarray(image.convert("L"), dtype=float)
    return pixels.std() > min_std


def test_runout_map_is_not_blank(run, tmp_path):
    grid, _, _, _, _ = run
    plot_runout(grid, tmp_path / "runout.png")
    assert not_blank(tmp_path / "runout.png")


def test_maps_are_not_blank(run, tmp_path):
    grid, _, _, _, _ = run
    names = ["debris_flow__max_speed", "debris_flow__max_momentum_flux",
             "debris_flow__arrival_time", "debris_flow__net_bed_change"]
    fig = plot_maps(grid, names, tmp_path / "maps.png")
    assert len([axis for axis in fig.axes if axis.get_visible()]) == 8  # 4 maps + 4 bars
    assert not_blank(tmp_path / "maps.png")
    titles = [axis.get_title() for axis in fig.axes[:4]]
    assert "Arrival time" in titles


def test_map_of_an_unknown_field_is_refused(run):
    grid, _, _, _, _ = run
    with pytest.raises(ValueError, match="no_such_field"):
        plot_maps(grid, ["no_such_field"])


def test_particles_coloured_by_concentration(run, tmp_path):
    _, flow, _, _, _ = run
    assert flow.number_of_particles > 0
    fig = plot_particles(flow, tmp_path / "particles.png")
    points = fig.axes[0].collections[0]
    assert len(points.get_offsets()) == flow.number_of_particles
    np.testing.assert_allclose(points.get_array(), flow.particles["c"])
    assert not_blank(tmp_path / "particles.png")


def test_time_series_with_front(run, tmp_path):
    grid, _, ds, source, _ = run
    front = front_distance(ds, grid, source)
    assert front[0] == 0.0 and np.all(np.diff(front) >= 0.0) and front[-1] > 0.0
    assert front[-1] == pytest.approx(runout_length(grid, source))
    fig = plot_time_series(ds, tmp_path / "series.png", front=front)
    assert len(fig.axes) == 2
    assert not_blank(tmp_path / "series.png")


def test_gif_animation_has_a_frame_per_snapshot(run, tmp_path):
    _, _, ds, _, _ = run
    path = animate(ds, tmp_path / "run.gif")
    with Image.open(path) as gif:
        assert gif.n_frames == ds["time"].size > 1
        gif.seek(gif.n_frames - 1)
        assert np.asarray(gif.convert("L"), dtype=float).std() > 5.0


def test_mp4_falls_back_to_gif_without_ffmpeg(run, tmp_path, monkeypatch):
    from matplotlib import animation

    _, _, ds, _, _ = run
    monkeypatch.setattr(animation.writers, "is_available", lambda name: False)
    path = animate(ds, tmp_path / "run.mp4")
    assert path.suffix == ".gif" and path.stat().st_size > 0


def test_event_summary_closes_the_volumes(run):
    grid, flow, _, source, released = run
    summary = event_summary(flow, source, released)
    assert summary["delivered_volume"] == pytest.approx(
        summary["deposited_volume"] + summary["outflow_volume"] + summary["moving_volume"])
    # no water and no entrainment: released = deposited + out + moving
    assert summary["growth_factor"] == pytest.approx(1.0, rel=1e-9)
    assert summary["runout_length"] == pytest.approx(runout_length(grid, source))
    assert 0.0 < summary["travel_angle"] < 90.0
    assert summary["max_momentum_flux"] == pytest.approx(
        float(grid.at_node["debris_flow__max_momentum_flux"].max()))
