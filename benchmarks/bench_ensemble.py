"""Members per minute of an ensemble on 1 and 2 Dask workers (issue 11).

What it measures
----------------
An ensemble of landslides in the package's synthetic valley
(``landlab_debris.workflows.synthetic.valley`` and ``landslide``), the members varying
``critical_slope``, ``manning_n`` and ``release_factor`` (seed 0), run with
:func:`landlab_debris.ensemble.run_members` on a ``LocalCluster`` of 1 worker,
then of 2 workers (by default; see ``--workers``), each worker one process of
one thread with numba on one thread. For each cluster it first runs one
untimed member per worker (the workers import the package and load numba's
cache), then times the whole ensemble (the base scattered once, the members
run, their maps gathered) and prints members per minute and the speed-up over
the first worker count. "Workers busy" is the time the members took on their
workers over the workers' time: what Dask leaves idle (its start, transfers, the
last members' tail); a member that takes longer on more workers means the cores
were not free (another load on the machine). It then checks that the maps are the same on every
worker count (0 means bitwise equal).

Run it
------
::

    .venv/bin/python benchmarks/bench_ensemble.py
    .venv/bin/python benchmarks/bench_ensemble.py --members 24 --workers 1 2 4

The default (12 members of about 2 s each) takes about a minute on a 2-core
machine. The machine should be otherwise idle: the load average is printed
first; a busy machine lowers the speed-up.
"""

import argparse
import os
import time

import numpy as np


def build(args):
    from landlab_debris.ensemble import Base, LogUniform, Uniform, sample_members
    from landlab_debris.workflows.synthetic import landslide, valley

    grid = valley((args.rows, args.columns), 5.0)
    landslide(grid, (0.5 * 5.0 * (args.columns - 1), 0.8 * 5.0 * (args.rows - 1)),
              (50.0, 60.0), 5.0)
    base = Base.from_grid(grid, duration=args.duration, interval=5.0,
                          particle_height=args.particle_height, relaxation_steps=200)
    members = sample_members({"critical_slope": Uniform(0.1, 0.3),
                              "manning_n": LogUniform(0.05, 0.2),
                              "release_factor": Uniform(0.8, 1.2)}, args.members, seed=0)
    return base, members


def time_workers(base, members, workers):
    from distributed import Client, LocalCluster

    from landlab_debris.ensemble import run_members

    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        run_members(base, members.iloc[:workers], scheduler=client)  # warm-up, untimed
        start = time.perf_counter()
        results = run_members(base, members, scheduler=client)
        elapsed = time.perf_counter() - start
    assert all(r.ok for r in results), [r.error for r in results if not r.ok]
    return elapsed, results


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--members", type=int, default=12)
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--rows", type=int, default=120)
    parser.add_argument("--columns", type=int, default=60)
    parser.add_argument("--duration", type=float, default=30.0, help="simulated s per member")
    parser.add_argument("--particle-height", type=float, default=0.5)
    args = parser.parse_args(argv)

    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    base, members = build(args)
    print(f"{args.members} members on a {args.rows} x {args.columns} valley, "
          f"{args.duration:g} s each, {base.released:,.0f} m3 released by the base")
    first = None
    reference = None
    for workers in args.workers:
        elapsed, results = time_workers(base, members, workers)
        rate = 60.0 * args.members / elapsed
        first = first or rate
        busy = sum(r.summary["wall_time"] for r in results)
        print(f"  {workers} worker(s): {elapsed:7.1f} s, {rate:6.1f} members/min, "
              f"speed-up {rate / first:4.2f}; a member {busy / len(results):.2f} s on its "
              f"worker, workers busy {100.0 * busy / (workers * elapsed):3.0f} % of the time")
        maps = np.stack([np.concatenate(list(r.maps.values())) for r in results])
        if reference is None:
            reference = maps
        else:
            difference = np.max(np.abs(maps - reference))
            print(f"    largest difference of the maps from {args.workers[0]} worker(s): "
                  f"{difference:.1e}")


if __name__ == "__main__":
    main()
