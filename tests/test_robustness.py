"""Hard terrain and layers stay finite; a state that cannot go on stops cleanly (issue 9)."""

import re

import numpy as np
import pytest

from cases import plane, release
from landlab_debris import DebrisFlowParticles
from landlab_debris.solver.particles import VX


def _plane():
    """An open 12 x 10 plane of 2 m cells rising at 0.3 along y, with no soil."""
    return plane((12, 10), 0.3, dx=2.0, closed=False, along="y")


def _assert_finite(flow):
    for name in DebrisFlowParticles.output_var_names:
        values = flow.grid.at_node[name]
        if name == "debris_flow__arrival_time":
            values = values[~np.isnan(values)]
        assert np.all(np.isfinite(values)), name
    for key, values in flow.particles.items():
        assert np.all(np.isfinite(values)), key
    assert np.all(flow.grid.at_node["soil__depth"] >= 0.0)
    assert flow.budget.relative_error < 1e-9


def _core_block(grid, rows, cols):
    r, c = np.meshgrid(np.arange(*rows), np.arange(*cols), indexing="ij")
    return (r * grid.shape[1] + c).ravel()


def _cliff(grid):
    z = grid.at_node["topographic__elevation"]
    z[grid.y_of_node < 10.0] -= 30.0  # a 30 m drop over one 2 m cell: gradient 15
    release(grid, _core_block(grid, (7, 10), (3, 7)), 1.0)


def _pit(grid):
    z = grid.at_node["topographic__elevation"]
    z[_core_block(grid, (3, 5), (4, 6))] -= 8.0
    release(grid, _core_block(grid, (7, 10), (3, 7)), 1.0)


def _spike(grid):
    z = grid.at_node["topographic__elevation"]
    z[5 * grid.shape[1] + 5] += 40.0  # one node 40 m up: gradient 20
    z[4 * grid.shape[1] + 4] -= 40.0
    release(grid, _core_block(grid, (7, 10), (3, 7)), 1.0)


def _closed_edge(grid):
    grid.status_at_node[grid.nodes_at_left_edge] = grid.BC_NODE_IS_CLOSED
    release(grid, _core_block(grid, (5, 9), (1, 3)), 1.0)


def _thin(grid):
    release(grid, _core_block(grid, (6, 10), (2, 8)), 0.001)


def _thick(grid):
    release(grid, _core_block(grid, (6, 10), (2, 8)), 20.0)


@pytest.mark.parametrize("make", [_cliff, _pit, _spike, _closed_edge, _thin, _thick],
                         ids=["cliff", "pit", "spike", "closed_edge", "thin_1mm", "thick_20m"])
def test_hard_cases_stay_finite(make):
    grid = _plane()
    make(grid)
    water = grid.add_zeros("surface_water__depth", at="node")
    water[grid.core_nodes[:8]] = 0.02
    flow = DebrisFlowParticles(grid, critical_slope=0.2, relaxation_steps=20,
                               runoff_model="particles")
    assert flow.number_of_particles == 0
    for _ in range(3):
        flow.run_one_step(1.0)
        _assert_finite(flow)
    assert flow.budget.soil.released > 0.0


def test_a_non_finite_state_stops_naming_time_and_place(monkeypatch):
    grid = _plane()
    release(grid, _core_block(grid, (6, 9), (3, 7)), 1.0)
    flow = DebrisFlowParticles(grid, critical_slope=0.2, relaxation_steps=20)
    flow.run_one_step(1.0)
    release(grid, _core_block(grid, (2, 3), (4, 6)), 0.5)
    before = {name: grid.at_node[name].tobytes() for name in grid.at_node}
    solver = flow._solver
    step = type(solver).step
    calls = []

    def poisoned(self, dt_max, arrays, bed):
        taken = step(self, dt_max, arrays, bed)
        calls.append(taken)
        if len(calls) == 3:
            self.particles.data[VX, 2] = np.nan
        return taken

    monkeypatch.setattr(type(solver), "step", poisoned)
    # the flow keeps its own clock: the first call's last sub-step ended at or after 1 s
    start = flow._clock[0]
    assert 1.0 <= start < 1.1
    with pytest.raises(FloatingPointError) as error:
        flow.run_one_step(1.0)
    message = str(error.value)
    # the clock is a running sum of the steps, so it matches ours to round-off
    stated = re.search(r"at t = (\S+) s", message)
    assert stated is not None and float(stated.group(1)) == pytest.approx(start + sum(calls),
                                                                          rel=1e-12)
    assert "particle 2 at x = " in message and "(node " in message
    assert {name: grid.at_node[name].tobytes() for name in grid.at_node} == before
    monkeypatch.undo()
    with pytest.raises(FloatingPointError, match="cannot go on"):
        flow.run_one_step(1.0)
    assert {name: grid.at_node[name].tobytes() for name in grid.at_node} == before
