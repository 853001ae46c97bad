"""A 10,000-call coupled loop ends finite with closed budgets (issue 9)."""

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_debris import DebrisFlowParticles


def diffuse(grid, diffusivity, dt):
    """One explicit step of linear hillslope diffusion, moving soil (another component).

    (Landlab's LinearDiffuser costs 20 ms a call on this grid, 200 s a loop.)
    """
    z = grid.at_node["topographic__elevation"]
    soil = grid.at_node["soil__depth"]
    flux = -diffusivity * grid.calc_grad_at_link(z)
    flux[grid.status_at_link != grid.BC_LINK_IS_ACTIVE] = 0.0
    change = -grid.calc_flux_div_at_node(flux) * dt
    core = grid.core_nodes
    change[core] = np.maximum(change[core], -soil[core])
    z[core] += change[core]
    soil[core] += change[core]


def test_ten_thousand_coupled_calls_stay_finite_and_closed():
    grid = RasterModelGrid((8, 7), xy_spacing=2.0)
    z = grid.add_field("topographic__elevation", 0.4 * grid.y_of_node, at="node")
    z += 0.3 * np.sin(grid.x_of_node)  # curvature for the diffusion to work on
    soil = grid.add_ones("soil__depth", at="node")
    z += soil
    release = grid.add_zeros("debris_flow__release_thickness", at="node")
    grid.set_closed_boundaries_at_grid_edges(True, True, True, False)
    flow = DebrisFlowParticles(grid, critical_slope=0.3, particle_height=0.1,
                               relaxation_steps=10)
    rng = np.random.default_rng(1)
    for call in range(10_000):
        if call % 2_000 == 0:
            nodes = rng.choice(grid.core_nodes, 3, replace=False)
            release[nodes] = 0.5 * soil[nodes]
        if call % 500 == 250:
            soil[grid.core_nodes] += 0.001  # weathering: another component's soil
            z[grid.core_nodes] += 0.001
        flow.run_one_step(0.2)
        diffuse(grid, 0.01, 0.2)
    for name in DebrisFlowParticles.output_var_names:
        values = grid.at_node[name]
        assert np.all(np.isfinite(values[~np.isnan(grid.at_node["debris_flow__arrival_time"])]
                                  if name == "debris_flow__arrival_time" else values)), name
    assert np.all(np.isfinite(z)) and np.all(soil >= 0.0)
    budget = flow.budget
    # the diffusion carries soil out through the open edge: an external loss
    assert budget.soil.released > 0.0 and budget.soil.external < 0.0
    assert budget.relative_error < 1e-9, budget
    assert flow.time == pytest.approx(2_000.0, rel=1e-12)
