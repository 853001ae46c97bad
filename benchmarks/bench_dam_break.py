"""Time to accuracy on Ritter's frictionless dam break, beside GeoClaw.

What it measures
----------------
The case GeoClaw was measured on: water 2 m deep behind a dam 80 m down a
closed, flat, frictionless channel of 200 x 14 m, dry bed downstream, read at
t = 6 s. For each particle spacing d0 (the grid spacing is d0, or ``--cells``
times d0) it runs ``DebrisFlowParticles`` with its defaults (``manning_n`` = 0,
no mixing) and prints

- the wall time of the run (seeding and relaxation included, numba
  compilation excluded: one small warm-up run comes first),
- the error of the 0.1 h0 contour of ``debris_flow__flow_depth`` (averaged
  across the channel) against Ritter's ``1.051 sqrt(g h0) t`` past the dam,
- the same contour read from ``debris_flow__max_flow_depth`` (the field hazard
  maps threshold; past the dam Ritter's depth only grows with time, so its
  maximum is the depth at t),
- the depth at the dam site over h0 (Ritter: 4/9 = 0.444),
- the mean absolute depth error over the wave, over h0,

beside GeoClaw's figures on the same case: +0.9 %, 0.0083 h0, 0.2 s with 1 m
cells; +0.4 %, 0.0026 h0, 6-9 s with 0.25 m cells.

Run it
------
::

    .venv/bin/python benchmarks/bench_dam_break.py                    # d0 = 2, 1, 0.5 m
    .venv/bin/python benchmarks/bench_dam_break.py --spacings 1 0.5 --cells 2
    .venv/bin/python benchmarks/bench_dam_break.py --smoothing-length fixed

Options left out use the component's defaults. The d0 = 0.5 m case takes
about 10-20 s on a 2-core machine.
"""

import argparse
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
# the checkout this script lives in, and its test cases
sys.path[:0] = [os.path.join(HERE, ".."), os.path.join(HERE, "..", "tests")]

from cases import dam_break, ritter_errors  # noqa: E402

H0 = 2.0
T = 6.0
GEOCLAW = (
    ("GeoClaw, 1 m cells", "+0.9 %", "", "0.0083", "0.2"),
    ("GeoClaw, 0.25 m cells", "+0.4 %", "", "0.0026", "6-9"),
)


def run(d0, cells, height, extra):
    start = time.perf_counter()
    xi, profiles, flow = dam_break(d0, height, (T,), reservoir=80, length=200, width=14,
                                   h_res=H0, dx=cells * d0, diffusion_coefficient=0.0,
                                   **extra)
    wall = time.perf_counter() - start
    contour, dam, mean = ritter_errors(xi, profiles[-1], T, H0)
    grid = flow.grid
    peak = grid.at_node["debris_flow__max_flow_depth"].reshape(grid.shape)[1:-1, 1:-1]
    # Ritter's depth past the dam only grows with time: its maximum is the last depth
    peak_contour = ritter_errors(xi, peak.mean(axis=0), T, H0)[0]
    return wall, contour, peak_contour, dam, mean, flow.number_of_particles, flow.number_of_substeps


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--spacings", type=float, nargs="+", default=[2.0, 1.0, 0.5],
                        help="particle spacings d0 (m)")
    parser.add_argument("--cells", type=float, default=1.0,
                        help="grid spacing in units of d0 (default 1)")
    parser.add_argument("--particle-height", type=float, default=None,
                        help="particle_height (m); default: the component's")
    parser.add_argument("--smoothing-length", default=None,
                        help="smoothing_length keyword; default: the component's")
    args = parser.parse_args(argv)
    extra = {}
    if args.smoothing_length is not None:
        extra["smoothing_length"] = args.smoothing_length
    run(4.0, args.cells, args.particle_height, extra)  # compile
    print(f"Ritter dam break, h0 = {H0} m, 200 x 14 m, dam at 80 m, t = {T} s; "
          f"grid spacing = {args.cells} d0; options {extra or 'default'}, "
          f"particle_height {args.particle_height or 'default'}")
    print(f"{'case':<24} {'contour':>9} {'max':>7} {'dam/h0':>7} {'mean/h0':>8} {'wall s':>7} "
          f"{'particles':>9} {'steps':>6}")
    for d0 in args.spacings:
        wall, contour, peak, dam, mean, n, steps = run(d0, args.cells, args.particle_height,
                                                       extra)
        print(f"{'d0 = ' + format(d0, 'g') + ' m':<24} {100 * contour:>+8.1f}% "
              f"{100 * peak:>+6.1f}% {dam:>7.3f} "
              f"{mean:>8.4f} {wall:>7.1f} {n:>9d} {steps:>6d}")
    for row in GEOCLAW:
        print(f"{row[0]:<24} {row[1]:>9} {'':>7} {'':>7} {row[3]:>8} {row[4]:>7}")
    print("Ritter: contour 0 %, dam depth 0.444 h0")


if __name__ == "__main__":
    main()
