"""An hour of heavy rain on a 5.5 km2 catchment: wall time per simulated 10 minutes.

What it measures
----------------
Issue 21's storm: 97 mm/hr on ``synthetic.catchment(shape=(288, 192))``
(10 m cells, 5.5 km2), water and soil on the grid but no erosion
(``diffusion_coefficient`` 0, ``bed_critical_slope`` None), ``particle_height``
0.25, for ``--duration`` s (an hour by default). After an untimed warm-up
call of 1 s (numba compilation or cache loading), it runs calls of
``--interval`` s (10 minutes) and prints for each: the wall and CPU time of
the call, the substeps, the particles at its end, the cost per particle-step,
the water on the grid and the fraction of the rain that has left.

The aim of issue 21 is the hour in under 2 minutes on 2 cores, at a cost per
simulated minute that does not grow as the storm goes on.

Measured (main at 0715881, 19 Dec 2026, 2 cores shared with other work, run
at ``nice`` 15, so the CPU column is the steadier one; stopped after 30 of
the 60 minutes by ``--max-wall 420``):

=======  ======  ======  ========  =========  =========  ========
t (min)  wall s  CPU s   substeps  particles  ns/p-step  out/rain
=======  ======  ======  ========  =========  =========  ========
10       17.2    17.2    256       58,946     1,186      0.008
20       114.3   110.1   1,043     74,063     1,645      0.030
30       311.0   178.7   1,209     90,518     3,111      0.080
=======  ======  ======  ========  =========  =========  ========

The cost per simulated minute grows 6-10x after the first 10 minutes: the
sub-step shrinks fourfold (0.58 s from 20 minutes on: the CFL limit of the
deepening channel flow) while the particles grow by half, and the cost per
particle-step by 40 % (CPU). The hour is not in reach of 2 minutes with one
global time step; most particles are thin films on the hillslopes, which do
not need the channels' step (issue 21's "design that can be fast").

Run it
------
::

    .venv/bin/python benchmarks/bench_catchment_storm.py
    .venv/bin/python benchmarks/bench_catchment_storm.py --duration 1200 --max-wall 600
"""

import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_scaling  # noqa: E402  (the machine header shared by the benchmarks)

from landlab_debris import DebrisFlowParticles, synthetic  # noqa: E402


def build(shape, intensity, particle_height):
    """The catchment and a component raining on it, no erosion."""
    grid = synthetic.catchment(shape=shape)
    flow = DebrisFlowParticles(grid, rainfall_intensity=intensity,
                               particle_height=particle_height,
                               diffusion_coefficient=0.0, bed_critical_slope=None)
    return grid, flow


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rows", type=int, default=288)
    parser.add_argument("--cols", type=int, default=192)
    parser.add_argument("--intensity", type=float, default=97.0, help="mm/hr")
    parser.add_argument("--particle-height", type=float, default=0.25)
    parser.add_argument("--duration", type=float, default=3600.0, help="s of rain")
    parser.add_argument("--interval", type=float, default=600.0, help="s per call")
    parser.add_argument("--max-wall", type=float, default=None,
                        help="stop after the call that passes this many seconds")
    args = parser.parse_args(argv)

    bench_scaling.machine_header()
    grid, flow = build((args.rows, args.cols), args.intensity, args.particle_height)
    area = grid.number_of_core_nodes * grid.dx * grid.dy
    print(f"catchment {args.rows} x {args.cols} nodes, {area / 1e6:.2f} km2 of core cells, "
          f"{args.intensity} mm/hr for {args.duration:.0f} s")
    flow.run_one_step(1.0)  # warm-up: compile or load the kernels

    print(f"{'t (min)':>8} {'wall s':>8} {'cpu s':>8} {'substeps':>9} {'particles':>10} "
          f"{'ns/p-step':>10} {'sheet steps':>11} {'ns/node-step':>12} {'moving m3':>10} "
          f"{'sheet m3':>9} {'out/rain':>9}")
    total_wall = 0.0
    while flow.time < args.duration - 1e-9:
        dt = min(args.interval, args.duration - flow.time)
        steps0, psteps0, sheet0 = flow.number_of_substeps, flow.particle_steps, flow.runoff_steps
        wall0, cpu0 = time.perf_counter(), time.process_time()
        flow.run_one_step(dt)
        wall = time.perf_counter() - wall0
        cpu = time.process_time() - cpu0
        total_wall += wall
        psteps = flow.particle_steps - psteps0
        sheet_steps = flow.runoff_steps - sheet0
        water = flow.budget.water
        per_pstep = f"{1e9 * wall / psteps:10.0f}" if psteps else f"{'-':>10}"
        per_node = (f"{1e9 * wall / (sheet_steps * grid.number_of_nodes):12.1f}" if sheet_steps
                    else f"{'-':>12}")
        print(f"{flow.time / 60:8.1f} {wall:8.1f} {cpu:8.1f} "
              f"{flow.number_of_substeps - steps0:9d} {flow.number_of_particles:10d} "
              f"{per_pstep} {sheet_steps:11d} {per_node} {water.moving:10.0f} "
              f"{water.runoff:9.0f} {water.outflow / max(water.added, 1e-30):9.3f}", flush=True)
        if args.max_wall is not None and total_wall > args.max_wall:
            print(f"stopped: {total_wall:.0f} s of wall time passed --max-wall")
            break
    print(f"total wall time {total_wall:.1f} s for {flow.time / 60:.1f} simulated minutes; "
          f"budget relative error {flow.budget.relative_error:.1e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
