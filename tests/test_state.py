"""Save and resume (issue 9): the file restores the model exactly, atomically."""

import numpy as np
import pytest
import xarray as xr
from landlab import RasterModelGrid

from landlab_debris import DebrisFlowParticles
from landlab_debris.workflows.synthetic import landslide, valley

SHAPE, SPACING = (16, 8), 5.0


def _grid():
    """A small valley with a slide, rain, a closed hole and a per-node Manning n."""
    grid = valley(SHAPE, SPACING)
    landslide(grid, (20.0, 55.0), 8.0, 1.0)
    water = grid.add_zeros("surface_water__depth", at="node")
    water[grid.core_nodes[::7]] = 0.05
    grid.status_at_node[grid.core_nodes[-3]] = grid.BC_NODE_IS_CLOSED
    return grid


def _flow(grid):
    manning = np.linspace(0.05, 0.1, grid.number_of_nodes)
    return DebrisFlowParticles(grid, critical_slope=0.3, manning_n=manning,
                               rainfall_intensity=4000.0, rain_particle_depth=0.002,
                               relaxation_steps=50, seed=3)


def _assert_same(a, b):
    for name in a.grid.at_node:
        if name in DebrisFlowParticles._info:
            np.testing.assert_array_equal(a.grid.at_node[name], b.grid.at_node[name],
                                          err_msg=name)
    pa, pb = a.particles, b.particles
    for key in pa:
        np.testing.assert_array_equal(pa[key], pb[key], err_msg=key)
    assert a.budget == b.budget
    assert a.time == b.time and a.event_time == b.event_time
    assert a.number_of_substeps == b.number_of_substeps


def test_save_load_continue_is_bitwise_the_uninterrupted_run(tmp_path):
    path = tmp_path / "state.nc"
    reference = _flow(_grid())
    for _ in range(4):
        reference.run_one_step(1.0)

    first = _flow(_grid())
    for _ in range(2):
        first.run_one_step(1.0)
    first.save(path)
    resumed = DebrisFlowParticles.load(valley(SHAPE, SPACING), path)
    assert resumed.number_of_particles == first.number_of_particles > 0
    np.testing.assert_array_equal(resumed.manning_n, first.manning_n)
    assert resumed.rainfall_intensity[5] == 4000.0
    for _ in range(2):
        resumed.run_one_step(1.0)
    _assert_same(reference, resumed)
    assert resumed.budget.relative_error < 1e-12


def test_a_failed_write_leaves_the_previous_file(tmp_path, monkeypatch):
    path = tmp_path / "state.nc"
    flow = _flow(_grid())
    flow.run_one_step(1.0)
    flow.save(path)
    before = path.read_bytes()
    flow.run_one_step(1.0)

    def broken(self, target, *args, **kwargs):
        with open(target, "wb") as f:
            f.write(b"half a file")
        raise OSError("disk full")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", broken)
    with pytest.raises(OSError, match="disk full"):
        flow.save(path)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["state.nc"]
    monkeypatch.undo()
    assert DebrisFlowParticles.load(valley(SHAPE, SPACING), path).time == 1.0


@pytest.mark.parametrize("grid, what", [
    (RasterModelGrid((16, 9), xy_spacing=5.0), "shape"),
    (RasterModelGrid(SHAPE, xy_spacing=4.0), "spacing"),
    (RasterModelGrid(SHAPE, xy_spacing=5.0, xy_of_lower_left=(1.0, 0.0)), "lower-left"),
])
def test_load_rejects_another_grid_and_leaves_it_alone(tmp_path, grid, what):
    path = tmp_path / "state.nc"
    _flow(_grid()).save(path)
    status = grid.status_at_node.copy()
    with pytest.raises(ValueError, match=what):
        DebrisFlowParticles.load(grid, path)
    assert len(grid.at_node) == 0
    np.testing.assert_array_equal(grid.status_at_node, status)


def test_load_rejects_another_version_and_a_foreign_file(tmp_path):
    path = tmp_path / "state.nc"
    _flow(_grid()).save(path)
    with xr.open_dataset(path, engine="netcdf4", decode_cf=False) as ds:
        ds = ds.load()
    ds.attrs["format_version"] = 99
    ds.to_netcdf(tmp_path / "future.nc", engine="netcdf4")
    with pytest.raises(ValueError, match="format version 99"):
        DebrisFlowParticles.load(valley(SHAPE, SPACING), tmp_path / "future.nc")
    xr.Dataset({"a": ("x", [1.0])}).to_netcdf(tmp_path / "other.nc", engine="netcdf4")
    with pytest.raises(ValueError, match="not a landlab-debris state file"):
        DebrisFlowParticles.load(valley(SHAPE, SPACING), tmp_path / "other.nc")
    (tmp_path / "junk.nc").write_bytes(b"import os; os.remove('x')")
    with pytest.raises(ValueError, match="not a readable"):
        DebrisFlowParticles.load(valley(SHAPE, SPACING), tmp_path / "junk.nc")


def test_the_random_state_is_json_text(tmp_path):
    path = tmp_path / "state.nc"
    flow = _flow(_grid())
    flow.run_one_step(1.0)
    flow.save(path)
    with xr.open_dataset(path, engine="netcdf4", decode_cf=False) as ds:
        text = ds.attrs["rng__state"]
    assert '"bit_generator": "PCG64"' in text
    resumed = DebrisFlowParticles.load(valley(SHAPE, SPACING), path)
    assert resumed._rng.random() == flow._rng.random()


def _snapshot(grid):
    return grid.status_at_node.copy(), {name: grid.at_node[name].copy() for name in grid.at_node}


def _assert_unchanged(grid, snapshot):
    status, fields = snapshot
    np.testing.assert_array_equal(grid.status_at_node, status)
    assert sorted(grid.at_node) == sorted(fields)
    for name, values in fields.items():
        np.testing.assert_array_equal(grid.at_node[name], values, err_msg=name)


def _corrupt(ds, what):
    """The saved dataset ``ds`` with one plausible corruption or incompatibility."""
    if what == "nan particle":
        data = ds["particle__data"].values.copy()
        data[0, 3] = np.nan
        ds["particle__data"] = (ds["particle__data"].dims, data)
    elif what == "negative manning_n":
        ds["parameter__manning_n"] = ("node", -ds["parameter__manning_n"].values)
    elif what == "unknown parameter":
        ds.attrs["parameter__friction_angle"] = 30.0
    elif what == "nan bed":
        soil = ds["bed__soil"].values.copy()
        soil[10] = np.nan
        ds["bed__soil"] = ("node", soil)
    elif what == "missing counter":
        del ds.attrs["solver__substeps"]
    elif what == "particle codes":
        ds["particle__state"] = ("codes", ds["particle__state"].values[:-1])
    elif what == "negative pending rain":
        ds["rain__pending"] = ("node", ds["rain__pending"].values - 1.0)
    elif what == "foreign bit generator":
        ds.attrs["rng__state"] = '{"bit_generator": "os.system", "state": {}}'
    return ds


@pytest.mark.parametrize("what, message", [
    ("nan particle", "particle_data is not finite"),
    ("negative manning_n", "manning_n"),
    ("unknown parameter", "friction_angle"),
    ("nan bed", "bed state: soil is not finite"),
    ("missing counter", "substeps is missing"),
    ("particle codes", "particle_state"),
    ("negative pending rain", "pending is negative"),
    ("foreign bit generator", "bit generator"),
])
def test_a_failed_load_leaves_the_grid_as_it_was(tmp_path, what, message):
    """The corruption is found before the grid changes: every field and the status stay."""
    flow = _flow(_grid())
    flow.run_one_step(1.0)
    assert flow.number_of_particles > 4
    flow.save(tmp_path / "state.nc")
    with xr.open_dataset(tmp_path / "state.nc", engine="netcdf4", decode_cf=False) as ds:
        ds = _corrupt(ds.load(), what)
    ds.to_netcdf(tmp_path / "bad.nc", engine="netcdf4")

    grid = valley(SHAPE, SPACING)  # fields of its own, unlike the saved ones
    grid.add_ones("debris_flow__max_speed", at="node")
    grid.status_at_node[grid.core_nodes[5]] = grid.BC_NODE_IS_CLOSED
    before = _snapshot(grid)
    with pytest.raises(ValueError, match=message):
        DebrisFlowParticles.load(grid, tmp_path / "bad.nc")
    _assert_unchanged(grid, before)
    # the same file, uncorrupted, does change that grid
    DebrisFlowParticles.load(grid, tmp_path / "state.nc")
    assert not np.array_equal(grid.status_at_node, before[0])


def test_a_failed_restore_leaves_the_component_as_it_was():
    """The bed takes its state, the rain refuses its own: the bed is put back."""
    flow = _flow(_grid())
    flow.run_one_step(1.0)
    other = _flow(_grid())
    for _ in range(3):
        other.run_one_step(1.0)
    state = other.save_state()
    state["rain"]["pending"] = state["rain"]["pending"][:-1]
    before = flow.save_state()
    with pytest.raises(ValueError, match="rain state: pending has shape"):
        flow.restore_state(state)
    after = flow.save_state()
    for part in ("solver", "bed", "rain"):
        for key, value in before[part].items():
            np.testing.assert_array_equal(after[part][key], value, err_msg=f"{part} {key}")
    assert after["counters"] == before["counters"]
    assert after["rng"] == before["rng"]


def test_the_state_holds_every_keyword_and_rebuilds_the_component():
    """A keyword added to the component is saved (or this fails), and the rebuilt
    component has the same parameters and state."""
    import inspect

    flow = _flow(_grid())
    flow.run_one_step(1.0)
    state = flow.save_state()
    keywords = {name for name, p in inspect.signature(DebrisFlowParticles.__init__)
                .parameters.items() if p.kind is inspect.Parameter.KEYWORD_ONLY}
    assert set(state["parameters"]) == keywords - {"seed"}
    again = DebrisFlowParticles(_grid(), **state["parameters"])
    again.restore_state(state)
    resaved = again.save_state()
    for key, value in state["parameters"].items():
        np.testing.assert_array_equal(resaved["parameters"][key], value, err_msg=key)
    for part in ("solver", "bed", "rain"):
        for key, value in state[part].items():
            np.testing.assert_array_equal(resaved[part][key], value, err_msg=f"{part} {key}")
    assert resaved["counters"] == state["counters"] and resaved["rng"] == state["rng"]
