"""Pictures of a run: maps, particles, time series and animation, on the Agg backend."""

import numpy as np
import pytest
from PIL import Image

from landlab_debris import DebrisFlowParticles
from landlab_debris.io import run_and_record
from landlab_debris.io.plot import animate, plot_maps, plot_particles, plot_runout, plot_time_series
from landlab_debris.io.summary import event_summary, front_distance, runout_length
from landlab_debris.workflows.synthetic import landslide, valley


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
    # no water: deposited + out + moving = released + what the slide took up,
    # here only of its own fresh deposit (docs/model.md Section 6b), a few %
    assert summary["growth_factor"] == pytest.approx(
        1.0 + summary["entrained_volume"] / summary["released_volume"], rel=1e-9)
    assert summary["entrained_volume"] <= 0.1 * summary["released_volume"]
    assert summary["runout_length"] == pytest.approx(runout_length(grid, source))
    assert 0.0 < summary["travel_angle"] < 90.0
    assert summary["max_momentum_flux"] == pytest.approx(
        float(grid.at_node["debris_flow__max_momentum_flux"].max()))


def _overlapping_ticks(fig):
    """Pairs of tick labels that overlap on the drawn figure (same axis, x or y)."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    clashes = []
    for axis in fig.axes:
        if not axis.get_visible():
            continue
        for ticks in (axis.get_xticklabels(), axis.get_yticklabels()):
            boxes = [label.get_window_extent(renderer) for label in ticks
                     if label.get_visible() and label.get_text()]
            clashes += [(axis.get_title(), a, b) for k, a in enumerate(boxes)
                        for b in boxes[k + 1:] if a.overlaps(b)]
    return clashes


@pytest.fixture(scope="module")
def projected():
    """A run on a grid in projected coordinates (six-digit x, as UTM or St. Helens)."""
    grid = valley((30, 12), 5.0)
    release = landslide(grid, (27.5, 110.0), 12.0, 2.0)
    from landlab import RasterModelGrid

    moved = RasterModelGrid(grid.shape, xy_spacing=5.0, xy_of_lower_left=(361015.6, 70223.4))
    moved.status_at_node[:] = grid.status_at_node
    for name in ("topographic__elevation", "soil__depth", "debris_flow__release_thickness"):
        moved.add_field(name, grid.at_node[name].copy(), at="node")
    flow = DebrisFlowParticles(moved, critical_slope=0.15, relaxation_steps=30)
    flow.run_one_step(6.0)
    return moved, release > 0.0


def _projected_maps(shape, lower_left):
    """Random event maps on a grid in projected coordinates (six- or seven-digit x, y)."""
    from landlab import RasterModelGrid

    grid = RasterModelGrid(shape, xy_spacing=10.0, xy_of_lower_left=lower_left)
    values = np.random.default_rng(1).random((6, grid.number_of_nodes))
    for k, name in enumerate(("topographic__elevation", "debris_flow__max_speed",
                              "debris_flow__max_momentum_flux", "debris_flow__arrival_time",
                              "debris_flow__net_bed_change", "debris_flow__max_flow_depth")):
        grid.add_field(name, values[k], at="node")
    return grid


# St. Helens' shape and origin, a wide and a tall catchment in UTM: the shapes on which
# the labels of hazard.png and probability.png ran into each other
SHAPES = [((122, 80), (361015.6, 70223.4)), ((55, 76), (500000.0, 4100000.0)),
          ((200, 40), (361015.6, 70223.4))]


@pytest.mark.parametrize("shape, lower_left", SHAPES)
def test_map_ticks_do_not_overlap_on_projected_coordinates(shape, lower_left, tmp_path):
    grid = _projected_maps(shape, lower_left)
    names = ["debris_flow__max_speed", "debris_flow__max_momentum_flux",
             "debris_flow__arrival_time", "debris_flow__net_bed_change"]
    for columns in (2, 3):
        fig = plot_maps(grid, names, columns=columns)
        assert _overlapping_ticks(fig) == []
        bottom = fig.axes[len(names) - 1]
        shown = [t for t in bottom.get_xticklabels() if t.get_visible() and t.get_text()]
        assert len(shown) >= 2  # still coordinates to read
    grid.add_zeros("debris_flow__deposit_thickness", at="node")
    fig = plot_runout(grid)
    assert _overlapping_ticks(fig) == []
    import matplotlib.pyplot as plt

    plt.close("all")


def test_probability_ticks_do_not_overlap(tmp_path):
    import xarray as xr

    from landlab_debris.io.plot import plot_probability

    grid = _projected_maps(*SHAPES[0])
    shape = grid.shape
    depth = 3.0 * grid.at_node["debris_flow__max_flow_depth"].reshape(shape)
    p = np.stack([(depth > t).astype(float) for t in (0.1, 0.5, 1.0, 2.0)])
    ds = xr.Dataset({
        "probability_of_depth_exceedance": (("depth_threshold", "y", "x"), p),
        "probability_reached": (("y", "x"), p[0]),
        "topographic__elevation": (("y", "x"), grid.at_node["topographic__elevation"]
                                   .reshape(shape)),
        "status_at_node": (("y", "x"), grid.status_at_node.reshape(shape))},
        coords={"depth_threshold": [0.1, 0.5, 1.0, 2.0],
                "y": grid.y_of_node.reshape(shape)[:, 0], "x": grid.x_of_node[:shape[1]]})
    fig = plot_probability(ds, tmp_path / "probability.png")
    assert _overlapping_ticks(fig) == []


def test_erosion_outline_has_a_legend(projected):
    grid, _ = projected
    assert np.any(grid.at_node["debris_flow__erosion_depth"] > 0.0)
    fig = plot_runout(grid)
    for axis in fig.axes[:2]:
        legend = axis.get_legend()
        assert legend is not None
        assert [t.get_text() for t in legend.get_texts()] == ["released or eroded ground"]
        assert legend.get_lines()[0].get_color() == "tab:red"
    import matplotlib.pyplot as plt

    plt.close(fig)


def test_time_series_of_rain_has_the_hydrograph(run, tmp_path):
    _, _, ds, _, _ = run
    fig = plot_time_series(ds, tmp_path / "series.png", hydrograph=True)
    assert len(fig.axes) == 2
    assert fig.axes[1].get_legend() is not None
    labels = [t.get_text() for t in fig.axes[1].get_legend().get_texts()]
    assert labels[:2] == ["water", "soil"]
    assert not_blank(tmp_path / "series.png")
