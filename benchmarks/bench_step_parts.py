"""Where a sub-step's time goes: wall time per stage of ``ParticleSolver.step``.

What it measures
----------------
The valley case of ``bench_scaling.py`` (same terrain, parameters and seed)
at ``--particles`` (default 1e5), after the same untimed warm-up. Each stage
of a sub-step is wrapped in a timer (the wrappers cost about a microsecond a
call, nothing against a sub-step of 1e5 particles), and one
``run_one_step`` of about ``--steps`` sub-steps is timed. It prints the
seconds and the share of the wall time of each stage:

- ``sort``: the periodic reordering of the particles by cell (serial);
- ``smoothing``: the variable smoothing lengths (parallel);
- ``ghosts``: the wall images (count and fill, parallel; their offsets, serial) and
  their H;
- ``cells``: the cell list of particles and images (serial counting sort);
- ``reach``: the largest H per cell and within reach (parallel; variable H only);
- ``forces``: the pair pass, depth, pressure and mixing, with the copy of the
  points in cell order that it reads (parallel);
- ``time step``: the CFL bound (parallel reduction);
- ``mixing``: the soil-water exchange applied over the step;
- ``move``: :func:`.physics.integrate.advance` (parallel);
- ``bed``: the exchange with the bed (:func:`.physics.entrainment.erode` or
  :func:`.physics.erosion.exchange`, serial scatter to the nodes);
- ``take back``: a deposit met by a dense flow (:func:`.physics.deposition.deposit_met_by_flow`);
- ``settle``: bodies of flow, node maxima, tallies and deposition
  (:mod:`.physics.bodies`, :mod:`.physics.records`, :mod:`.physics.deposition`, serial);
- ``checks``: the non-finite scan after every sub-step;
- ``other``: what is left of the wall time: the Python of each sub-step and
  of ``run_one_step`` (node fields at the end of the call, ...).

Run it
------
::

    .venv/bin/python benchmarks/bench_step_parts.py
    .venv/bin/python benchmarks/bench_step_parts.py --particles 1e4 --steps 400
    .venv/bin/python benchmarks/bench_step_parts.py --smoothing-length fixed
    NUMBA_NUM_THREADS=1 .venv/bin/python benchmarks/bench_step_parts.py
"""

import argparse
import sys
import time
from collections import defaultdict
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import bench_scaling  # noqa: E402

TIMES = defaultdict(float)
CALLS = defaultdict(int)


def timed(name, function):
    """``function`` with its wall time added to ``TIMES[name]``."""

    def wrapper(*args, **kwargs):
        t0 = time.perf_counter()
        try:
            return function(*args, **kwargs)
        finally:
            TIMES[name] += time.perf_counter() - t0
            CALLS[name] += 1

    return wrapper


def instrument():
    """Wrap the stages of a sub-step in timers (module globals and methods)."""
    from landlab_debris.solver import particles, solver

    solver_globals = {
        "variable_smoothing_lengths": "smoothing",
        "fill_cell_list": "cells",
        "cell_reach": "reach",
        "depth_and_pressure": "forces",
        "stable_time_step": "time step",
        "mix_particles": "mixing",
        "count_ghosts": "ghosts",
        "fill_ghosts": "ghosts",
        "image_offsets": "ghosts",
        "_first_non_finite": "checks",
    }
    for attribute, name in solver_globals.items():
        if hasattr(solver, attribute):
            setattr(solver, attribute, timed(name, getattr(solver, attribute)))
    # the stages that the solver's methods are (their kernels are called elsewhere)
    for method, name in {"move": "move", "exchange_with_bed": "bed", "take_back": "take back",
                         "settle": "settle"}.items():
        setattr(solver.ParticleSolver, method, timed(name, getattr(solver.ParticleSolver, method)))
    particles.ParticleSet.sort_by_cell = timed("sort", particles.ParticleSet.sort_by_cell)
    solver.ParticleSolver.smoothing_with_ghosts = timed(
        "ghosts", solver.ParticleSolver.smoothing_with_ghosts)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--particles", type=float, default=1e5)
    parser.add_argument("--steps", type=int, default=200,
                        help="target number of timed sub-steps (default 200)")
    bench_scaling.add_case_arguments(parser)
    args = parser.parse_args(argv)

    bench_scaling.machine_header()
    instrument()
    grid, _ = bench_scaling.build_case(int(args.particles), args.slope_deg, args.soil)
    flow = bench_scaling.make_flow(grid, args.diffusion, args.relaxation_steps,
                                   smoothing_length=args.smoothing_length)
    flow.run_one_step(args.warmup_dt)
    calib = max(5, args.steps // 10)
    c0 = flow.number_of_substeps
    t_calib = calib * bench_scaling.cfl_step(flow)
    flow.run_one_step(t_calib)
    dt_mean = t_calib / max(flow.number_of_substeps - c0, 1)
    duration = args.steps * min(dt_mean, bench_scaling.cfl_step(flow))
    TIMES.clear()
    CALLS.clear()
    s0, p0 = flow.number_of_substeps, flow.particle_steps
    t0 = time.perf_counter()
    flow.run_one_step(duration)
    wall = time.perf_counter() - t0
    substeps = flow.number_of_substeps - s0
    steps = flow.particle_steps - p0
    print(f"case    : valley, {flow.number_of_particles} particles, "
          f"smoothing_length = {flow.smoothing_length}, D = {args.diffusion:g} m2/s")
    print(f"{substeps} sub-steps in {wall:.2f} s: {steps / wall:.3g} particle-steps/s, "
          f"{1e3 * wall / substeps:.2f} ms a sub-step")
    print(f"\n{'stage':<10} {'s':>7} {'share':>6} {'ms/sub-step':>11}")
    for name, seconds in sorted(TIMES.items(), key=lambda item: -item[1]):
        print(f"{name:<10} {seconds:>7.3f} {seconds / wall:>6.1%} "
              f"{1e3 * seconds / substeps:>11.3f}")
    other = wall - sum(TIMES.values())
    print(f"{'other':<10} {other:>7.3f} {other / wall:>6.1%} {1e3 * other / substeps:>11.3f}")


if __name__ == "__main__":
    main()
