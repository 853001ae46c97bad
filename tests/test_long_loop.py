"""A 10,000-call coupled loop ends finite with closed budgets (issue 9)."""

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_debris import DebrisFlowParticles


def diffuse(grid, diffusivity, dt):
    """One explicit step of linear hillslope diffusion, moving soil (another component).

    Plain numpy on the raster: Landlab's gradient and divergence functions
    (and LinearDiffuser) take about 11 ms a call here once numba's thread pool
    is up, which would make the loop take minutes. Closed edges pass no flux,
    the open bottom edge takes what reaches it.
    """
    z = grid.at_node["topographic__elevation"].reshape(grid.shape)
    soil = grid.at_node["soil__depth"].reshape(grid.shape)
    open_ = (grid.status_at_node != grid.BC_NODE_IS_CLOSED).reshape(grid.shape)
    qy = -diffusivity * np.diff(z, axis=0) / grid.dy  # between rows
    qy[~(open_[1:] & open_[:-1])] = 0.0
    qx = -diffusivity * np.diff(z, axis=1) / grid.dx  # between columns
    qx[~(open_[:, 1:] & open_[:, :-1])] = 0.0
    gain = np.zeros(grid.shape)  # what each node gains: - div q
    gain[:-1] -= qy / grid.dy
    gain[1:] += qy / grid.dy
    gain[:, :-1] -= qx / grid.dx
    gain[:, 1:] += qx / grid.dx
    change = (gain * dt).ravel()
    core = grid.core_nodes
    change = np.maximum(change[core], -soil.ravel()[core])
    grid.at_node["topographic__elevation"][core] += change
    grid.at_node["soil__depth"][core] += change


@pytest.mark.slow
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
