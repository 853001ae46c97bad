"""Thread scaling and thread-count reproducibility of ``DebrisFlowParticles``.

What it measures
----------------
The 1e5-particle valley case of ``bench_scaling.py`` (same terrain, same
parameters, same seed) run once with ``NUMBA_NUM_THREADS=1`` and once with
``NUMBA_NUM_THREADS=2`` (by default; see ``--threads``), each in its own
subprocess with the variable set before numba is imported. For each it
prints the particle-steps per second of one timed ``run_one_step`` (after an
untimed warm-up that compiles, seeds and relaxes, as in
``bench_scaling.py``) and the speed-up over the first thread count.

It then checks that the run does not depend on the thread count: every
subprocess runs the same fixed *simulated* duration (warm-up included, not
a wall-clock budget), saves ``debris_flow__max_flow_depth``,
``soil__depth`` and the particle positions and velocities to a temporary
``.npz``, and the script prints the largest relative difference of each
array against the first thread count (0 means bitwise equal).

Run it
------
::

    .venv/bin/python benchmarks/bench_threads.py
    .venv/bin/python benchmarks/bench_threads.py --particles 3e4 --threads 1 2 4
    .venv/bin/python benchmarks/bench_threads.py --duration 2.0

The default run (3 repeats of each) takes about 1.5 minutes on a 2-core machine.
The machine should be otherwise idle: the load average is printed first.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import bench_scaling  # noqa: E402  (numba is not imported by it at import time)

ARRAYS = ("debris_flow__max_flow_depth", "soil__depth", "x", "y", "vx", "vy")


def worker(args):
    """One thread count, in this process (NUMBA_NUM_THREADS already set)."""
    import numba

    grid, _ = bench_scaling.build_case(args.particles, args.slope_deg, args.soil)
    flow = bench_scaling.make_flow(grid, args.diffusion, args.relaxation_steps, seed=args.seed)
    flow.run_one_step(args.warmup_dt)
    s0, p0 = flow.number_of_substeps, flow.particle_steps
    t0 = time.perf_counter()
    flow.run_one_step(args.duration)
    wall = time.perf_counter() - t0
    p = flow.particles
    np.savez(args.save,
             debris_flow__max_flow_depth=grid.at_node["debris_flow__max_flow_depth"],
             soil__depth=grid.at_node["soil__depth"],
             x=p["x"], y=p["y"], vx=p["vx"], vy=p["vy"])
    print(json.dumps({
        "threads": numba.get_num_threads(),
        "config_threads": numba.config.NUMBA_NUM_THREADS,
        "particles": flow.number_of_particles,
        "substeps": flow.number_of_substeps - s0,
        "particle_steps": flow.particle_steps - p0,
        "wall_s": wall,
    }), flush=True)


def max_rel_diff(a, b):
    if a.shape != b.shape:
        return f"shape {a.shape} vs {b.shape}"
    if a.size == 0:
        return 0.0
    scale = max(float(np.abs(a).max()), float(np.abs(b).max()), 1e-300)
    return float(np.abs(a - b).max()) / scale


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--particles", type=float, default=1e5,
                        help="target particle count (default: 1e5)")
    parser.add_argument("--threads", nargs="+", type=int, default=[1, 2],
                        help="NUMBA_NUM_THREADS values (default: 1 2)")
    parser.add_argument("--duration", type=float, default=3.0,
                        help="simulated time of the timed step (s) (default: 3, "
                             "about 130 substeps at 1e5)")
    bench_scaling.add_case_arguments(parser)
    parser.add_argument("--seed", type=int, default=0, help="seed of the component")
    parser.add_argument("--repeat", type=int, default=3,
                        help="runs per thread count, in fresh processes; the best is "
                             "reported (default: 3)")
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--save", default=None, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.worker:
        worker(args)
        return

    bench_scaling.machine_header()
    print(f"case    : bench_scaling valley, ~{args.particles:.0f} particles, seed {args.seed}, "
          f"D = {args.diffusion:g} m2/s, warm-up {args.warmup_dt:g} s + timed "
          f"{args.duration:g} s simulated")
    rows = {k: None for k in args.threads}
    walls = {k: [] for k in args.threads}
    with tempfile.TemporaryDirectory() as tmp:
        for rep in range(args.repeat):
            # Alternate the order, so that a burst of load elsewhere on the
            # machine does not always hit the same thread count.
            order = args.threads if rep % 2 == 0 else args.threads[::-1]
            for k in order:
                save = os.path.join(tmp, f"threads{k}_{rep}.npz")
                env = dict(os.environ, NUMBA_NUM_THREADS=str(k))
                cmd = [sys.executable, os.path.abspath(__file__), "--worker", "--save", save,
                       "--particles", repr(args.particles), "--duration", repr(args.duration),
                       "--diffusion", repr(args.diffusion),
                       "--relaxation-steps", str(args.relaxation_steps),
                       "--warmup-dt", repr(args.warmup_dt), "--slope-deg", repr(args.slope_deg),
                       "--seed", str(args.seed), "--soil", repr(args.soil)]
                done = subprocess.run(cmd, capture_output=True, text=True, env=env)
                if done.returncode != 0:
                    sys.stderr.write(done.stderr)
                    raise SystemExit(f"threads={k}: worker failed with status {done.returncode}")
                r = json.loads(done.stdout.strip().splitlines()[-1])
                walls[k].append(r["wall_s"])
                if rows[k] is None:
                    with np.load(save) as data:
                        r["arrays"] = {name: data[name].copy() for name in ARRAYS}
                    rows[k] = r
                print(f"  ... NUMBA_NUM_THREADS={k} run {rep + 1}/{args.repeat}: "
                      f"{r['wall_s']:.2f} s", flush=True)
    for k, r in rows.items():
        r["wall_s"] = min(walls[k])
        r["wall_median"] = float(np.median(walls[k]))
    rows = [rows[k] for k in args.threads]

    base = rows[0]
    rate0 = base["particle_steps"] / base["wall_s"]
    print()
    print(f"{'threads':>7} {'particles':>9} {'substeps':>8} {'best s':>7} {'median s':>8} "
          f"{'p-steps/s':>10} {'speed-up':>8}")
    for r in rows:
        rate = r["particle_steps"] / r["wall_s"]
        print(f"{r['threads']:>7d} {r['particles']:>9d} {r['substeps']:>8d} {r['wall_s']:>7.2f} "
              f"{r['wall_median']:>8.2f} {rate:>10.3g} {rate / rate0:>8.2f}")
    print(f"(best of {args.repeat} run(s) per thread count; p-steps/s and speed-up from the best)")
    print()
    print(f"max relative difference against NUMBA_NUM_THREADS={base['threads']} "
          "(max |a-b| / max |a|; 0 = bitwise equal):")
    for r in rows[1:]:
        diffs = {name: max_rel_diff(base["arrays"][name], r["arrays"][name]) for name in ARRAYS}
        text = ", ".join(f"{k} {v:.3g}" if isinstance(v, float) else f"{k} {v}"
                         for k, v in diffs.items())
        same = all(v == 0.0 for v in diffs.values())
        print(f"  threads={r['threads']}: {text}  -> {'identical' if same else 'DIFFERENT'}")


if __name__ == "__main__":
    main()
