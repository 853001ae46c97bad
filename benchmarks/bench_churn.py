"""Where the gross bed exchange of rain on hugo_site goes (issue 23: the churn).

The run of ``tests/test_erosion_law.py::test_rain_on_a_real_dem_leaves_its_hillslopes``
(50 mm/hr for 30 min and 30 min of drainage on ``examples/hugo_site`` with 1 m
of soil, the defaults), then, per node over the event, from the records
``debris_flow__erosion_depth`` and ``debris_flow__deposit_thickness`` (volumes
of bed, m3):

- **local churn**: ``min(eroded, deposited)``, laid again on the node it came from;
- **transport**: the rest of the deposits, laid on another node of the domain;
- **outflow**: the soil that left through the outlet (the budget);

the share of the erosion in the channels (drainage area >= 5,000 m2, D8),
and within one node of them (a channel's flow spans two or three nodes, D8
gives its area to one); the erosion by slope and by the flow's peak depth. The
erosion of the event's own deposits is told apart from that of in-situ soil by
watching the loose layer across each call of the shear exchange (a wrapper of
``BedExchange._exchange_by_shear``: the one place this script reaches inside).

``--smooth-dem`` runs the same on the DEM smoothed by a 3 x 3 mean (over its
core nodes), without its whole-metre terraces: how much of the churn is theirs.

Run: ``.venv/bin/python benchmarks/bench_churn.py [--smooth-dem]`` (under a
minute on one core). Measured 20 Dec 2026 (docs/model.md Section 6b): 88.2
m3 of soil entrained for a net bed loss of 71.6 m3 (1.23x), 9.1 of the 147
m3 of bed eroded laid back on its node; smoothed, 127.8 for 121.3 (1.05x).
Before issue 23's fix (c_eq from the node-to-node descent, muddy water
laying its soil at once): 221.8 for 48.9 (4.5x), 169 of 370 m3 laid back;
smoothed, 175.8 for 94.5 (1.86x).
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from scipy.ndimage import binary_dilation

ROOT = Path(__file__).resolve().parent.parent
# this checkout's package, not that of an editable install elsewhere (a
# script's folder, not the working directory, heads sys.path)
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]
from landlab.components import FlowAccumulator  # noqa: E402

from landlab_debris import DebrisFlowParticles  # noqa: E402
from landlab_debris.solver.bed_exchange import BedExchange  # noqa: E402
from overland_reference import dem_grid  # noqa: E402

CHANNEL_AREA = 5000.0  # m2


def watch_loose_erosion(eroded_loose):
    """Add to ``eroded_loose`` (per node, m) the loose deposit each shear exchange takes up."""
    exchange = BedExchange._exchange_by_shear

    def watched(self, particles, dt, arrays, bed):
        loose, deposit = bed.loose.copy(), arrays.deposit.copy()
        exchange(self, particles, dt, arrays, bed)
        eroded_loose[:] += np.maximum(loose - bed.loose - (arrays.deposit - deposit), 0.0)

    BedExchange._exchange_by_shear = watched


def smooth_core(grid):
    """Replace the elevation of the core nodes by its 3 x 3 mean over core nodes."""
    from scipy.ndimage import uniform_filter

    z = grid.at_node["topographic__elevation"]
    core = np.zeros(grid.number_of_nodes, dtype=bool)
    core[grid.core_nodes] = True
    inside = core.reshape(grid.shape).astype(float)
    total = uniform_filter(np.where(core, z, 0.0).reshape(grid.shape), 3, mode="constant")
    mean = (total / np.maximum(uniform_filter(inside, 3, mode="constant"), 1e-12)).ravel()
    z[core] = mean[core]


def rain_on_hugo_site(runoff_model="grid", smooth=False):
    """The test's run; returns the grid, the component and the D8 drainage area and slope."""
    grid, _ = dem_grid(ROOT / "examples" / "hugo_site" / "hugo_site.asc")
    if smooth:
        smooth_core(grid)
    FlowAccumulator(grid, flow_director="D8",
                    depression_finder="DepressionFinderAndRouter").run_one_step()
    area = grid.at_node["drainage_area"].copy()
    slope = grid.at_node["topographic__steepest_slope"].copy()
    soil = grid.add_zeros("soil__depth", at="node")
    soil[grid.core_nodes] = 1.0
    grid.at_node["topographic__elevation"][grid.core_nodes] += 1.0
    flow = DebrisFlowParticles(grid, rainfall_intensity=50.0, runoff_model=runoff_model)
    for minute in range(60):
        if minute == 30:
            flow.rainfall_intensity = 0.0
        flow.run_one_step(60.0)
    return grid, flow, area, slope


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runoff-model", choices=("particles", "grid"), default="grid",
                        help="where the runoff flows (DebrisFlowParticles runoff_model)")
    parser.add_argument("--smooth-dem", action="store_true",
                        help="smooth the DEM by a 3 x 3 mean first (no terraces)")
    args = parser.parse_args(argv)
    start = time.process_time()
    shape = dem_grid(ROOT / "examples" / "hugo_site" / "hugo_site.asc")[0].shape
    eroded_loose = np.zeros(shape[0] * shape[1])
    watch_loose_erosion(eroded_loose)
    grid, flow, area, slope = rain_on_hugo_site(args.runoff_model, args.smooth_dem)
    cpu = time.process_time() - start
    budget = flow.budget
    cell = grid.dx ** 2
    eroded = grid.at_node["debris_flow__erosion_depth"] * cell
    deposited = grid.at_node["debris_flow__deposit_thickness"] * cell
    peak = grid.at_node["debris_flow__max_flow_depth"]
    net = budget.soil.initial_bed - budget.soil.bed
    local = np.minimum(eroded, deposited)
    print(f"hugo_site{' smoothed 3 x 3' if args.smooth_dem else ''}, 1 m of soil, 50 mm/hr "
          f"30 min + 30 min, runoff_model {args.runoff_model!r} ({cpu:.0f} s CPU)")
    print(f"soil: entrained {budget.soil.entrained:.1f} m3, net bed loss {net:.2f} m3, "
          f"gross / net {budget.soil.entrained / net:.2f}; out {budget.soil.outflow:.2f}, "
          f"still moving {budget.soil.moving:.2f}")
    print(f"bed eroded {eroded.sum():.1f} m3: local churn {local.sum():.1f}, transport "
          f"{deposited.sum() - local.sum():.1f}, the rest net ({eroded.sum() - deposited.sum():.1f}"
          f" m3, as soil at the bed's concentration the outflow and what still moves)")
    loose = eroded_loose * cell
    print(f"of the erosion: the event's deposits {loose.sum():.1f} m3, in-situ soil "
          f"{eroded.sum() - loose.sum():.1f}")
    channel = area >= CHANNEL_AREA
    hillslope = np.zeros(grid.number_of_nodes, dtype=bool)
    hillslope[grid.core_nodes] = True
    hillslope &= ~channel
    lost = -np.minimum(grid.at_node["soil__depth"][hillslope] - 1.0, 0.0)
    print(f"hillslopes (area < {CHANNEL_AREA:.0f} m2, {hillslope.sum()} core nodes): "
          f"{1.0 - lost.sum() / hillslope.sum():.4f} of their soil kept")
    near = binary_dilation(channel.reshape(shape), np.ones((3, 3))).ravel()
    print(f"in the channels (area >= {CHANNEL_AREA:.0f} m2, {channel.sum()} nodes): "
          f"{eroded[channel].sum() / eroded.sum():.2f} of the erosion; within one node of them "
          f"({near.sum()} nodes): {eroded[near].sum() / eroded.sum():.2f}")
    for low, high in ((0.0, 0.05), (0.05, 0.2), (0.2, 0.4), (0.4, np.inf)):
        at = (slope >= low) & (slope < high)
        print(f"  slope {low:.2f}-{high:.2f} ({at.sum()} nodes): eroded {eroded[at].sum():.1f}, "
              f"deposited {deposited[at].sum():.1f}, local {local[at].sum():.1f}")
    for low, high in ((0.0, 0.1), (0.1, 0.5), (0.5, np.inf)):
        at = (peak >= low) & (peak < high)
        print(f"  peak depth {low:.1f}-{high:.1f} m ({at.sum()} nodes): in-situ eroded "
              f"{(eroded - loose)[at].sum():.1f}, deposits eroded {loose[at].sum():.1f}")


if __name__ == "__main__":
    main()
