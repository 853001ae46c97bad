"""Side by side: ``DebrisFlowParticles`` and Landlab's ``MassWastingRunout``.

What it measures
----------------
Both models run the December 2021 St. Helens landslide (Landlab's
``landslide_runout_animation`` tutorial) on the same 10 m DEM with the same
failure depth, each to a finished runout, and the script prints for each the
wall time of the run, the runout length, the deposited volume and the area
affected.

Inputs (``--data``, default ``../shared/data`` beside the repository):
``sthelens_2021_pre_runout_DEM.asc`` and ``sthelens_2021_landslide_depth.asc``
(negative numbers: the DEM of difference over the failure), read with
``landlab.io.esri_ascii``. NODATA nodes are closed and, as in the tutorial,
``set_watershed_boundary_condition`` opens the lowest edge node as the outlet.

MassWastingRunout
    Set up as the tutorial does: ``soil__thickness`` 1.2 m everywhere and the
    failure depth on the landslide, ``mass__wasting_id`` = 1 on it,
    ``particle__diameter`` 0.316 m (tracked), ``FlowDirectorMFD(diagonals=True,
    partition_method="slope")`` run once, then ``MassWastingRunout`` with the
    tutorial's calibrated ``critical_slope=[0.156]``, ``threshold_flux=0.766``,
    ``erosion_coefficient=0.0337443``,
    ``typical_flow_thickness_of_erosion_zone=2``,
    ``typical_slope_of_erosion_zone=0.25``,
    ``max_flow_depth_observed_in_field=5`` and ``save=True``. One
    ``run_one_step()`` is the whole runout (it iterates until the material
    stops); that call is timed.
DebrisFlowParticles
    ``soil__depth`` 1.2 m everywhere (``--soil``) and the failure depth on the
    landslide (the DEM is the top of the soil), ``debris_flow__release_thickness``
    = failure depth; ``particle_spacing`` ``--spacing`` (default 5 m, half the
    cell), ``particle_height`` ``--height`` (1 m), ``manning_n`` 0.1,
    ``critical_slope`` ``--critical-slope`` (0.3). ``run_one_step(--chunk)`` is
    called until no particle moves or ``--max-time`` simulated seconds (600)
    have passed; all those calls (seeding included) are timed. The kernels are
    compiled beforehand on a small throw-away grid, untimed.

Metrics (the same definitions for both)
    *affected* nodes: net elevation change larger than ``--tolerance``
    (0.01 m), or flow over them (MWR: a node that received flux in any
    iteration; ours: ``debris_flow__max_flow_depth`` > ``--tolerance``), or
    the release itself; *area* = their number x cell area; *runout length* =
    the largest horizontal distance from an affected node to the nearest
    release node (and, second figure, to the highest release node);
    *deposited volume* = the sum of the positive net elevation changes x cell
    area (and the eroded volume, the negative ones).

Run it
------
::

    .venv/bin/python benchmarks/compare_mwr.py
    .venv/bin/python benchmarks/compare_mwr.py --spacing 10 --critical-slope 0.3
    .venv/bin/python benchmarks/compare_mwr.py --data /path/to/shared/data

The default run takes well under a minute on a 2-core machine.
"""

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_scaling  # noqa: E402  (the machine header shared by the benchmarks)

DEM = "sthelens_2021_pre_runout_DEM.asc"
DEPTH = "sthelens_2021_landslide_depth.asc"
NODATA = -9999.0


def default_data():
    # benchmarks/ -> repository root -> its parent, which holds shared/data
    return Path(__file__).resolve().parent.parent.parent / "shared" / "data"


def load_site(data, soil_elsewhere):
    """Grid with the DEM, boundaries set; returns (grid, release depth, source mask)."""
    from landlab.io import esri_ascii

    with open(data / DEM) as fp:
        grid = esri_ascii.load(fp, name="topographic__elevation", at="node")
    with open(data / DEPTH) as fp:
        esri_ascii.load(fp, name="ls_depth", at="node", out=grid)
    z = grid.at_node["topographic__elevation"]
    raw = grid.at_node.pop("ls_depth")
    source = raw != NODATA
    depth = np.where(source, -raw, 0.0)  # the file holds the (negative) DoD
    grid.set_nodata_nodes_to_closed(z, NODATA)
    grid.set_watershed_boundary_condition(z, nodata_value=NODATA)
    soil = np.where(grid.status_at_node == grid.BC_NODE_IS_CLOSED, 0.0, soil_elsewhere)
    soil[source] = depth[source]
    return grid, depth, source, soil


def metrics(grid, z0, affected, source):
    area = grid.dx * grid.dy
    dz = grid.at_node["topographic__elevation"] - z0
    dz[grid.status_at_node == grid.BC_NODE_IS_CLOSED] = 0.0
    affected = affected | source
    xs, ys = grid.x_of_node[source], grid.y_of_node[source]
    xa, ya = grid.x_of_node[affected], grid.y_of_node[affected]
    d = np.sqrt((xa[:, None] - xs[None, :]) ** 2 + (ya[:, None] - ys[None, :]) ** 2)
    top = np.argmax(z0[source])
    return {
        "runout_nearest": float(d.min(axis=1).max()),
        "runout_top": float(d[:, top].max()),
        "deposit": float(dz[dz > 0].sum() * area),
        "erosion": float(-dz[dz < 0].sum() * area),
        "area": float(affected.sum() * area),
        "nodes": int(affected.sum()),
    }


def run_mwr(args):
    from landlab.components import FlowDirectorMFD
    from landlab.components.mass_wasting_runout import MassWastingRunout

    grid, depth, source, soil = load_site(args.data, args.soil)
    grid.add_field("soil__thickness", soil, at="node")
    grid.add_field("mass__wasting_id", source.astype(int), at="node")
    grid.add_field("particle__diameter", np.full(grid.number_of_nodes, 0.316), at="node")
    z0 = grid.at_node["topographic__elevation"].copy()
    release_volume = float(depth.sum() * grid.dx * grid.dy)

    t0 = time.perf_counter()
    fd = FlowDirectorMFD(grid, diagonals=True, partition_method="slope")
    fd.run_one_step()
    mwr = MassWastingRunout(
        grid,
        critical_slope=[0.156],
        threshold_flux=0.766,
        erosion_coefficient=0.0337443,
        tracked_attributes=["particle__diameter"],
        save=True,
        typical_flow_thickness_of_erosion_zone=2,
        typical_slope_of_erosion_zone=0.25,
        max_flow_depth_observed_in_field=5,
    )
    setup = time.perf_counter() - t0
    t0 = time.perf_counter()
    mwr.run_one_step()
    wall = time.perf_counter() - t0

    flowed = np.zeros(grid.number_of_nodes, dtype=bool)
    # Receiver nodes of every iteration (an array, or a list of arrays).
    for per_iteration in mwr.saver.arn_r[mwr.mw_ids[0]]:
        parts = per_iteration if isinstance(per_iteration, list) else [per_iteration]
        for part in parts:
            nodes = np.ravel(np.asarray(part, dtype=float))
            nodes = nodes[np.isfinite(nodes)].astype(int)
            flowed[nodes[nodes >= 0]] = True
    dz = np.abs(grid.at_node["topographic__elevation"] - z0)
    affected = flowed | (dz > args.tolerance)
    out = metrics(grid, z0, affected, source)
    out.update(wall=wall, setup=setup, steps=f"{mwr.c} iterations",
               release=release_volume, outflow=float("nan"), end="stopped"
               if mwr.c < mwr.itL else f"hit itL={mwr.itL}")
    return out


def run_ours(args):
    from landlab import RasterModelGrid

    from landlab_debris import DebrisFlowParticles

    def make(grid):
        return DebrisFlowParticles(
            grid,
            particle_spacing=args.spacing,
            particle_height=args.height,
            manning_n=0.1,
            critical_slope=args.critical_slope,
            diffusion_coefficient=args.diffusion,
            seed=0,
        )

    # Compile the kernels (untimed) on a small slope.
    warm = RasterModelGrid((12, 8), xy_spacing=args.spacing)
    zw = warm.add_field("topographic__elevation", 0.5 * warm.y_of_node, at="node")
    sw = warm.add_zeros("soil__depth", at="node")
    rw = warm.add_zeros("debris_flow__release_thickness", at="node")
    sw[warm.core_nodes[-6:]] = 1.0
    rw[warm.core_nodes[-6:]] = 1.0
    zw += sw
    make(warm).run_one_step(1.0)

    grid, depth, source, soil = load_site(args.data, args.soil)
    grid.add_field("soil__depth", soil, at="node")
    grid.add_field("debris_flow__release_thickness", depth.copy(), at="node")
    z0 = grid.at_node["topographic__elevation"].copy()
    release_volume = float(depth.sum() * grid.dx * grid.dy)

    t0 = time.perf_counter()
    flow = make(grid)
    setup = time.perf_counter() - t0
    t0 = time.perf_counter()
    flow.run_one_step(1e-3)  # seeds (and relaxes) the release: part of the run
    n0 = flow.number_of_particles
    while flow.number_of_particles > 0 and flow.time < args.max_time - 1e-9:
        flow.run_one_step(min(args.chunk, args.max_time - flow.time))
    wall = time.perf_counter() - t0

    affected = ((grid.at_node["debris_flow__max_flow_depth"] > args.tolerance)
                | (np.abs(grid.at_node["topographic__elevation"] - z0) > args.tolerance))
    out = metrics(grid, z0, affected, source)
    b = flow.budget
    out.update(wall=wall, setup=setup,
               steps=f"{flow.number_of_substeps} substeps, {n0} particles",
               release=release_volume, outflow=b.soil.outflow + b.water.outflow,
               end=(f"stopped at t = {flow.time:.0f} s" if flow.number_of_particles == 0
                    else f"{flow.number_of_particles} still moving at t = {flow.time:.0f} s"))
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--data", type=Path, default=default_data(),
                        help="folder with the St. Helens .asc files (default: ../shared/data "
                             "beside the repository)")
    parser.add_argument("--spacing", type=float, default=5.0,
                        help="particle_spacing (m) (default: 5, half the 10 m cell)")
    parser.add_argument("--height", type=float, default=1.0,
                        help="particle_height (m) (default: 1)")
    parser.add_argument("--critical-slope", type=float, default=0.3,
                        help="critical_slope of ours (default: 0.3)")
    parser.add_argument("--diffusion", type=float, default=0.0,
                        help="diffusion_coefficient of ours (m2/s) (default: 0)")
    parser.add_argument("--soil", type=float, default=1.2,
                        help="soil thickness outside the landslide (m) (default: 1.2, as in "
                             "the tutorial)")
    parser.add_argument("--chunk", type=float, default=5.0,
                        help="run_one_step length for ours (s) (default: 5)")
    parser.add_argument("--max-time", type=float, default=600.0,
                        help="simulated-time cap for ours (s) (default: 600)")
    parser.add_argument("--tolerance", type=float, default=0.01,
                        help="elevation change / flow depth counted as affected (m) "
                             "(default: 0.01)")
    parser.add_argument("--skip-mwr", action="store_true", help="run ours only")
    parser.add_argument("--skip-ours", action="store_true", help="run MassWastingRunout only")
    args = parser.parse_args(argv)
    for name in (DEM, DEPTH):
        if not (args.data / name).is_file():
            raise SystemExit(f"{name} not found in {args.data} (use --data)")

    bench_scaling.machine_header()
    print(f"site    : St. Helens 2021, {DEM} + {DEPTH}")
    print(f"ours    : particle_spacing {args.spacing:g} m, particle_height {args.height:g} m, "
          f"manning_n 0.1, critical_slope {args.critical_slope:g}, D {args.diffusion:g}, "
          f"soil {args.soil:g} m, chunks of {args.chunk:g} s up to {args.max_time:g} s")
    print("MWR     : tutorial set-up (S_c 0.156, q_c 0.766, k 0.0337, save=True)")
    results = {}
    if not args.skip_mwr:
        results["MassWastingRunout"] = run_mwr(args)
    if not args.skip_ours:
        results["DebrisFlowParticles"] = run_ours(args)

    print()
    print(f"{'model':<20} {'wall s':>7} {'setup s':>7} {'runout m':>8} {'(from top)':>10} "
          f"{'deposit m3':>10} {'eroded m3':>9} {'area m2':>8} {'outflow m3':>10}  run")
    for name, r in results.items():
        print(f"{name:<20} {r['wall']:>7.2f} {r['setup']:>7.2f} {r['runout_nearest']:>8.0f} "
              f"{r['runout_top']:>10.0f} {r['deposit']:>10.0f} {r['erosion']:>9.0f} "
              f"{r['area']:>8.0f} {r['outflow']:>10.0f}  {r['steps']}, {r['end']}")
    r = next(iter(results.values()))
    print(f"\nrelease volume {r['release']:.0f} m3")
    if len(results) == 2:
        a, b = results["DebrisFlowParticles"], results["MassWastingRunout"]
        print(f"wall time ours / MWR: {a['wall'] / b['wall']:.2f}")


if __name__ == "__main__":
    main()
