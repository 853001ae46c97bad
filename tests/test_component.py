"""The Landlab contract and bad input (issue: the DebrisFlowParticles core)."""

import numpy as np
import pytest
from landlab import HexModelGrid, RasterModelGrid

from landlab_debris import DebrisFlowParticles

_KEYS = {"dtype", "intent", "optional", "units", "mapping", "doc"}
_LOCATIONS = {"node", "link", "patch", "corner", "face", "cell", "grid"}


def zero_grid():
    grid = RasterModelGrid((10, 10))
    for name in DebrisFlowParticles.input_var_names:
        grid.add_zeros(name, at="node")
    return grid


def test_unit_agnostic_is_declared():
    assert DebrisFlowParticles._unit_agnostic in (True, False)


def test_info_entries_are_well_formed():
    for name, info in DebrisFlowParticles._info.items():
        assert set(info) == _KEYS, name
        np.dtype(info["dtype"])
        assert info["mapping"] in _LOCATIONS
        assert info["intent"] in ("in", "out", "inout")


def test_instantiates_and_runs_on_zeros():
    grid = zero_grid()
    flow = DebrisFlowParticles(grid)
    for name in DebrisFlowParticles.output_var_names:
        assert name in grid.at_node
        field = grid.at_node[name]
        assert field.dtype == np.dtype(DebrisFlowParticles.var_type(name))
    flow.run_one_step(1.0)
    assert flow.time == 1.0
    assert flow.number_of_particles == 0


def test_field_docs_match_landlab():
    """A field shared with Landlab's components carries their exact doc."""
    from landlab.components import COMPONENTS

    ours = DebrisFlowParticles._info
    for component in COMPONENTS:
        for name, info in component._info.items():
            if name in ours:
                assert ours[name]["doc"] == info["doc"], (name, component.__name__)


def test_unknown_keyword_raises():
    with pytest.raises(TypeError):
        DebrisFlowParticles(zero_grid(), manning=0.1)


def test_parameters_are_exposed():
    grid = zero_grid()
    n = np.linspace(0.05, 0.15, grid.number_of_nodes)
    flow = DebrisFlowParticles(grid, manning_n=n, critical_slope=0.6, particle_height=0.3)
    np.testing.assert_array_equal(flow.manning_n, n)
    np.testing.assert_array_equal(flow.critical_slope, 0.6)
    assert flow.particle_height == 0.3
    assert flow.particle_spacing == grid.dx
    assert flow.pressure_model == "sph"
    assert flow.hydraulic_radius == "depth"
    assert flow.gravity_model == "projected"
    with pytest.raises(AttributeError):
        flow.manning_n = 0.2
    with pytest.raises(ValueError):
        flow.manning_n[0] = 0.2  # read-only: parameters are validated once


def snapshot(grid):
    return {name: grid.at_node[name].copy() for name in grid.at_node}


def assert_unchanged(grid, before):
    assert set(grid.at_node) == set(before)
    for name, values in before.items():
        np.testing.assert_array_equal(grid.at_node[name], values, err_msg=name)


def test_non_raster_grid_raises():
    grid = HexModelGrid((5, 5))
    grid.add_zeros("topographic__elevation", at="node")
    grid.add_zeros("soil__depth", at="node")
    with pytest.raises(TypeError, match="RasterModelGrid"):
        DebrisFlowParticles(grid)


@pytest.mark.parametrize("missing", ["topographic__elevation", "soil__depth"])
def test_missing_field_raises(missing):
    grid = RasterModelGrid((5, 5))
    for name in ("topographic__elevation", "soil__depth"):
        if name != missing:
            grid.add_zeros(name, at="node")
    before = snapshot(grid)
    with pytest.raises(ValueError, match=missing):
        DebrisFlowParticles(grid)
    assert_unchanged(grid, before)


@pytest.mark.parametrize(
    "field, value, message",
    [
        ("soil__depth", np.nan, "soil__depth"),
        ("soil__depth", -1.0, "soil__depth"),
        ("topographic__elevation", np.nan, "topographic__elevation"),
        ("debris_flow__release_thickness", 2.0, "exceeds soil__depth"),
        ("debris_flow__release_thickness", -0.5, "debris_flow__release_thickness"),
        ("surface_water__depth", -0.1, "surface_water__depth"),
        ("surface_water__depth", np.nan, "surface_water__depth"),
    ],
)
def test_bad_field_raises_at_init_and_at_run(field, value, message):
    grid = zero_grid()
    grid.at_node["soil__depth"][:] = 1.0
    grid.add_zeros("debris_flow__release_thickness", at="node")
    grid.add_zeros("surface_water__depth", at="node")
    grid.at_node["debris_flow__release_thickness"][44] = 0.5
    grid.at_node["surface_water__depth"][45] = 0.2
    flow = DebrisFlowParticles(grid)
    grid.at_node[field][grid.core_nodes[3]] = value
    before = snapshot(grid)
    with pytest.raises(ValueError, match=message):
        flow.run_one_step(1.0)
    assert_unchanged(grid, before)
    with pytest.raises(ValueError, match=message):
        DebrisFlowParticles(grid)
    assert_unchanged(grid, before)


@pytest.mark.parametrize(
    "keyword, value, error",
    [
        ("manning_n", -0.1, ValueError),
        ("manning_n", np.nan, ValueError),
        ("manning_n", "rough", ValueError),
        ("manning_n", np.ones(3), ValueError),
        ("critical_slope", 0.0, ValueError),
        ("diffusion_coefficient", -1.0, ValueError),
        ("max_concentration", 1.0, ValueError),
        ("particle_spacing", 0.0, ValueError),
        ("particle_height", -1.0, ValueError),
        ("sediment_density", 900.0, ValueError),
        ("grav_accel", 0.0, ValueError),
        ("courant_number", 0.9, ValueError),
        ("pressure_model", "lagrange", ValueError),
        ("hydraulic_radius", "wet", ValueError),
        ("gravity_model", "flat", ValueError),
        ("critical_slope_relation", "cubic", ValueError),
        ("kernel_support", 1.5, ValueError),
        ("relaxation_steps", -1, ValueError),
        ("relaxation_steps", 1.5, TypeError),
        ("seed_jitter", 0.6, ValueError),
        ("particle_height", "tall", TypeError),
    ],
)
def test_bad_parameter_raises_naming_it(keyword, value, error):
    grid = zero_grid()
    before = snapshot(grid)
    with pytest.raises(error, match=keyword):
        DebrisFlowParticles(grid, **{keyword: value})
    assert_unchanged(grid, before)


def test_bad_time_step_raises():
    flow = DebrisFlowParticles(zero_grid())
    for dt in (0.0, -1.0, np.nan):
        with pytest.raises(ValueError, match="dt"):
            flow.run_one_step(dt)


def test_looped_boundaries_are_refused():
    grid = zero_grid()
    grid.set_status_at_node_on_edges(right=3, left=3)
    with pytest.raises(ValueError, match="looped"):
        DebrisFlowParticles(grid)


def test_particles_are_read_only_views():
    grid = zero_grid()
    grid.at_node["soil__depth"][:] = 1.0
    grid.add_zeros("debris_flow__release_thickness", at="node")[grid.core_nodes] = 0.5
    flow = DebrisFlowParticles(grid)
    flow.run_one_step(0.1)
    p = flow.particles
    assert set(p) >= {"x", "y", "vx", "vy", "c", "moving"}
    assert p["x"].size == flow.number_of_particles
    with pytest.raises(ValueError):
        p["x"][0] = 1.0
