r"""Step 1 of the two-step method: the valley's loose deposit (docs/model.md Section 8).

Before rain turns into a debris flow, the paper builds the loose deposit of
the valley bottom: the soil of mapped failures (or, on request, all the soil
on slopes steeper than a given critical slope) runs down as loose debris,
without water to mix with, and settles. What settles stays in ``soil__depth``
and is marked as loose deposit in ``debris_flow__loose_deposit_thickness``,
which a :class:`~landlab_debris.DebrisFlowParticles` made afterwards on the
same grid reads: that deposit is as weak as ``critical_slope``, while the
soil left in place keeps ``bed_critical_slope``.

The source is never chosen automatically: a bed is stable where it lies
(Section 5), and step 1 moves only what the user names.
"""

import warnings

import numpy as np

from ..component.debris_flow_particles import DebrisFlowParticles
from ..grid.fields import RELEASE
from ..physics.terrain import descent_at_nodes, node_codes



def settle_loose_deposit(grid, sources=None, steeper_than=None, max_time=600.0, dt=5.0,
                         **keywords):
    """Let source soil run down and settle as loose deposit (step 1).

    Parameters
    ----------
    grid : RasterModelGrid
        With ``topographic__elevation`` and ``soil__depth``; both are updated.
    sources : array_like or str, optional
        Depth of soil (m) to release at each node, or the name of a node field
        holding it; at most ``soil__depth``. Only core nodes release.
    steeper_than : float, optional
        Instead of ``sources``: release all the soil of the core nodes whose
        steepest descent is steeper than this gradient.
    max_time : float, optional
        Longest time to run (s). Whatever still moves then joins the bed where
        it is.
    dt : float, optional
        Length of each call of ``run_one_step`` (s).
    **keywords
        Parameters of :class:`~landlab_debris.DebrisFlowParticles`;
        ``diffusion_coefficient`` is 0 (no water to mix with).

    Returns
    -------
    dict
        ``released_volume`` and ``settled_volume`` (m3 of mixture, equal to
        round-off unless some left through an outlet: ``outflow_volume``),
        ``time`` (s run), ``at_rest`` (whether it settled by itself before
        ``max_time``), ``source`` (the released depth per node) and
        ``component`` (the component that ran).

    Examples
    --------
    >>> from landlab_debris.workflows.synthetic import valley
    >>> grid = valley((30, 12), 5.0)
    >>> result = settle_loose_deposit(grid, steeper_than=0.6, critical_slope=0.3,
    ...                               max_time=120.0)
    >>> bool(result["released_volume"] > 0.0)
    True
    >>> abs(result["settled_volume"] + result["outflow_volume"]
    ...     - result["released_volume"]) < 1e-9 * result["released_volume"]
    True
    """
    if (sources is None) == (steeper_than is None):
        raise ValueError("settle_loose_deposit: give exactly one of sources and steeper_than")
    if "diffusion_coefficient" in keywords:
        raise ValueError("diffusion_coefficient: step 1 runs without mixing")
    soil = grid.at_node["soil__depth"]
    core = grid.core_nodes
    depth = np.zeros(grid.number_of_nodes)
    if sources is not None:
        if isinstance(sources, str):
            if sources not in grid.at_node:
                raise ValueError(f"sources: no node field named {sources!r}")
            sources = grid.at_node[sources]
        values = np.asarray(sources, dtype=float)
        if values.shape != (grid.number_of_nodes,):
            raise ValueError(f"sources: expected one value per node ({grid.number_of_nodes}), "
                             f"got shape {values.shape}")
        if not np.all(np.isfinite(values[core])) or np.any(values[core] < 0.0):
            raise ValueError("sources: must be finite and >= 0 at core nodes")
        if np.any(values[core] > soil[core]):
            raise ValueError("sources: exceeds soil__depth at "
                             f"{int(np.sum(values[core] > soil[core]))} node(s)")
        depth[core] = values[core]
    else:
        if not np.isfinite(steeper_than) or steeper_than < 0.0:
            raise ValueError(f"steeper_than: must be a finite gradient >= 0, got {steeper_than}")
        steep = core[steepest_descent(grid)[core] > steeper_than]
        depth[steep] = soil[steep]
    # the component first: if it refuses a keyword, the grid is untouched
    flow = DebrisFlowParticles(grid, diffusion_coefficient=0.0, **keywords)
    if RELEASE not in grid.at_node:
        grid.add_zeros(RELEASE, at="node")
    grid.at_node[RELEASE][:] = depth
    released = float(depth.sum() * grid.dx * grid.dy)
    elapsed, at_rest = 0.0, True
    if released > 0.0:
        with warnings.catch_warnings():
            # what still moves at max_time is laid down below, and said in
            # "at_rest": not a run the caller has to lengthen
            warnings.filterwarnings("ignore", message="run_until_rest", category=RuntimeWarning)
            elapsed, at_rest = flow.run_until_rest(max_time, dt=dt)
    if not at_rest:
        flow.deposit_moving()
    budget = flow.budget
    return {
        "released_volume": released,
        "settled_volume": budget.soil.deposited + budget.water.deposited,
        "outflow_volume": budget.soil.outflow + budget.water.outflow,
        "time": elapsed,
        "at_rest": at_rest,
        "source": depth,
        "component": flow,
    }


def steepest_descent(grid):
    """Steepest descent gradient (D8, closed nodes skipped) from every node."""
    out = np.zeros(grid.number_of_nodes)
    descent_at_nodes(grid.at_node["topographic__elevation"], node_codes(grid.status_at_node),
                     grid.dx, grid.shape[0], grid.shape[1], out)
    return out
