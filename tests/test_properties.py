"""Property-based tests over random small grids (issue 9).

Random terrain with NODATA holes (closed nodes holding NaN), cliffs, pits
and spikes, random soil, release and water and parameters within range:
the component raises only its documented validation errors, and a run
leaves no NaN or infinity in any output, closed budgets and no negative
``soil__depth``.
"""

import re

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from landlab import RasterModelGrid

from landlab_debris import DebrisFlowParticles

settings.register_profile(
    "landlab-debris",
    max_examples=80,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow],
)
PROFILE = settings.get_profile("landlab-debris")

#: What the documented validation errors say (docs/fields.md, the component docstring).
DOCUMENTED = re.compile(
    r"^(soil__depth: must not be negative \(node \d+: "
    r"|debris_flow__release_thickness: exceeds soil__depth at \d+ node\(s\) \(node \d+: "
    r"|debris_flow__release_thickness: must be zero on boundary nodes"
    r"|surface_water__depth: must be zero on boundary nodes"
    r"|surface_water__depth: must not be negative \(node \d+: )"
)

parameters = st.fixed_dictionaries({
    "critical_slope": st.floats(0.05, 1.0),
    "manning_n": st.floats(0.02, 0.2),
    "diffusion_coefficient": st.sampled_from([0.0, 0.004, 0.02]),
    "bed_saturation": st.floats(0.0, 1.0),
    "max_concentration": st.floats(0.3, 0.7),
    "critical_slope_relation": st.sampled_from(["linear", "takahashi"]),
    "hydraulic_radius": st.sampled_from(["depth", "spacing"]),
    "gravity_model": st.sampled_from(["projected", "small_slope"]),
    "smoothing_length": st.sampled_from(["variable", "fixed"]),
    "rainfall_intensity": st.sampled_from([0.0, 100.0, 3000.0]),
    "relaxation_steps": st.integers(0, 30),
    "seed": st.integers(0, 2**16),
})

terrain = st.fixed_dictionaries({
    "shape": st.tuples(st.integers(6, 12), st.integers(6, 12)),
    "spacing": st.sampled_from([1.0, 2.0, 5.0]),
    "slope": st.floats(0.0, 1.2),
    "roughness": st.floats(0.0, 0.5),
    "holes": st.floats(0.0, 0.15),
    "cliff": st.floats(0.0, 15.0),  # gradient of a one-cell drop
    "pits": st.integers(0, 3),
    "spikes": st.integers(0, 3),
    "soil": st.floats(0.0, 3.0),
    "release": st.floats(0.0, 1.0),  # fraction of the core nodes
    "water": st.floats(0.0, 0.3),
    "seed": st.integers(0, 2**16),
    "bad": st.sampled_from([None] * 15 + ["negative_soil", "release_over_soil",
                                         "release_on_edge", "water_on_edge",
                                         "negative_water"]),
})


def build(t):
    """A grid from the drawn terrain ``t``; the bad input, if any, is written last."""
    rng = np.random.default_rng(t["seed"])
    grid = RasterModelGrid(t["shape"], xy_spacing=t["spacing"])
    n = grid.number_of_nodes
    dx = t["spacing"]
    z = t["slope"] * grid.y_of_node + t["roughness"] * dx * rng.standard_normal(n)
    row = rng.integers(2, t["shape"][0] - 2)
    z[grid.y_of_node < row * dx] -= t["cliff"] * dx
    for node in rng.choice(grid.core_nodes, t["pits"]):
        z[node] -= 10.0 * dx
    for node in rng.choice(grid.core_nodes, t["spikes"]):
        z[node] += 20.0 * dx
    soil = t["soil"] * rng.random(n)
    holes = grid.core_nodes[rng.random(grid.core_nodes.size) < t["holes"]]
    grid.status_at_node[holes] = grid.BC_NODE_IS_CLOSED
    z[holes] = np.nan  # NODATA
    soil[holes] = np.nan
    grid.add_field("topographic__elevation", z + np.nan_to_num(soil), at="node")
    grid.add_field("soil__depth", soil, at="node")
    release = np.zeros(n)
    water = np.zeros(n)
    core = grid.core_nodes
    chosen = core[rng.random(core.size) < t["release"]]
    release[chosen] = soil[chosen] * rng.random(chosen.size)
    water[core] = t["water"] * (rng.random(core.size) < 0.3)
    grid.add_field("debris_flow__release_thickness", release, at="node")
    grid.add_field("surface_water__depth", water, at="node")
    bad, node = t["bad"], core[rng.integers(core.size)]
    edge = grid.nodes_at_bottom_edge[1]
    if bad == "negative_soil":
        grid.at_node["soil__depth"][node] = -0.1
    elif bad == "release_over_soil":
        grid.at_node["debris_flow__release_thickness"][node] = soil[node] + 0.5
    elif bad == "release_on_edge":
        grid.at_node["debris_flow__release_thickness"][edge] = 0.1
    elif bad == "water_on_edge":
        grid.at_node["surface_water__depth"][edge] = 0.1
    elif bad == "negative_water":
        grid.at_node["surface_water__depth"][node] = -0.1
    return grid


def check_outputs(flow):
    grid = flow.grid
    active = grid.status_at_node != grid.BC_NODE_IS_CLOSED
    for name in DebrisFlowParticles.output_var_names:
        values = grid.at_node[name][active]
        if name == "debris_flow__arrival_time":
            values = values[~np.isnan(values)]
        assert np.all(np.isfinite(values)), name
    for key, values in flow.particles.items():
        assert np.all(np.isfinite(values)), key
    assert np.all(grid.at_node["soil__depth"][active] >= 0.0)
    assert flow.budget.relative_error < 1e-9, flow.budget


@pytest.mark.slow
@settings(PROFILE)
@given(t=terrain, p=parameters)
def test_random_grids_raise_only_documented_errors_and_stay_finite(t, p):
    grid = build(t)
    if t["bad"] is not None:
        before = {name: grid.at_node[name].tobytes() for name in grid.at_node}
        with pytest.raises(ValueError) as error:
            DebrisFlowParticles(grid, **p)
        assert DOCUMENTED.match(str(error.value)), str(error.value)
        assert {name: grid.at_node[name].tobytes() for name in grid.at_node} == before
        return
    flow = DebrisFlowParticles(grid, **p)
    for _ in range(3):
        flow.run_one_step(2.0)
        check_outputs(flow)
    event("moving" if flow.number_of_particles else "at rest")
    # a bad input between calls raises the same way and changes nothing
    before = {name: grid.at_node[name].tobytes() for name in grid.at_node}
    grid.at_node["surface_water__depth"][grid.nodes_at_top_edge[1]] = 0.2
    with pytest.raises(ValueError, match=DOCUMENTED):
        flow.run_one_step(1.0)
    grid.at_node["surface_water__depth"][grid.nodes_at_top_edge[1]] = 0.0
    assert {name: grid.at_node[name].tobytes() for name in grid.at_node} == before
