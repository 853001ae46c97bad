"""Throughput of this checkout against an earlier revision, in one process.

What it measures
----------------
The valley case of ``bench_scaling.py`` (same terrain, parameters and
seed) run by two versions of the package side by side: this checkout and
``--revision`` (any git revision of this repository), exported with
``git archive`` into a temporary folder under the name
``landlab_debris_<revision>``. Both flows are built, warmed up (numba
compilation, seeding and relaxation untimed), and then advanced by
``--reps`` calls of ``run_one_step(--call)`` each, alternating which of the
two goes first. It prints, for each version, the particle-steps per second
over its timed calls, its sub-steps and the simulated time, and the ratio
of the two throughputs.

Why in one process: this VM's speed drifts by tens of percent within
minutes, while the load average stays near 1, so that two benchmark runs
a few minutes apart differ by more than most code changes do. Alternating
short calls within one process gives both versions the same machine.

Why calls of 2 s: each ``run_one_step`` ends with work that does not
depend on its length (the node fields and the checks of the call, about
28 ms at 1e5 particles, of which the node fields take 15),
and a version with a longer sub-step takes fewer sub-steps per call, so
short calls charge it more of that work per particle-step. With calls of
0.5 s this checkout (7 sub-steps a call) measured 0.92-0.93 of 61b35ff (29
a call); with calls of 1 s, 0.95; of 2 s, 1.00-1.01, over the same 8 s of
flow (15 Dec 2026). The default is 2 s, four calls each: the 8 s of flow
that the earlier default of 16 calls of 0.5 s covered.

Keyword arguments that the earlier revision's component does not take
(``smoothing_length`` before 15 Dec 2026) are left out for it.

Run it
------
::

    .venv/bin/python benchmarks/compare_versions.py --revision 61b35ff --soil 0 \\
        --smoothing-length fixed
    .venv/bin/python benchmarks/compare_versions.py --revision HEAD~3 --particles 1e4
"""

import argparse
import importlib
import inspect
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT))

import bench_scaling  # noqa: E402


def export_revision(revision, folder):
    """Write the package of ``revision`` into ``folder`` as ``landlab_debris_<revision>``."""
    name = "landlab_debris_" + "".join(c if c.isalnum() else "_" for c in revision)
    archive = Path(folder) / "package.tar"
    subprocess.run(["git", "-C", str(ROOT), "archive", "-o", str(archive), revision,
                    "landlab_debris"], check=True)
    with tarfile.open(archive) as tar:
        tar.extractall(folder, filter="data")
    (Path(folder) / "landlab_debris").rename(Path(folder) / name)
    sys.path.insert(0, str(folder))
    return name, importlib.import_module(name)


def build_flow(package, args):
    """The valley of ``bench_scaling`` and a flow of ``package`` on it, warmed up."""
    grid, _ = bench_scaling.build_case(int(args.particles), args.slope_deg, args.soil)
    accepted = inspect.signature(package.DebrisFlowParticles).parameters
    smoothing = args.smoothing_length if "smoothing_length" in accepted else None
    flow = bench_scaling.make_flow(grid, args.diffusion, args.relaxation_steps,
                                   smoothing_length=smoothing,
                                   component=package.DebrisFlowParticles)
    flow.run_one_step(args.warmup_dt)
    flow.run_one_step(1.0)
    return flow


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--revision", required=True, help="git revision to compare with")
    parser.add_argument("--particles", type=float, default=1e5)
    parser.add_argument("--reps", type=int, default=4,
                        help="timed calls of each version (default 4)")
    parser.add_argument("--call", type=float, default=2.0,
                        help="simulated seconds of each timed call (default 2)")
    bench_scaling.add_case_arguments(parser)
    args = parser.parse_args(argv)

    bench_scaling.machine_header()
    import landlab_debris

    with tempfile.TemporaryDirectory() as folder:
        name, earlier = export_revision(args.revision, folder)
        flows = {"this checkout": build_flow(landlab_debris, args),
                 args.revision: build_flow(earlier, args)}
        seconds = dict.fromkeys(flows, 0.0)
        steps = dict.fromkeys(flows, 0)
        substeps = {label: flow.number_of_substeps for label, flow in flows.items()}
        order = list(flows)
        for rep in range(args.reps):
            for label in order if rep % 2 == 0 else order[::-1]:
                flow = flows[label]
                before = flow.particle_steps
                t0 = time.perf_counter()
                flow.run_one_step(args.call)
                seconds[label] += time.perf_counter() - t0
                steps[label] += flow.particle_steps - before
        print(f"case: valley, {int(args.particles)} particles, soil {args.soil} m, "
              f"smoothing_length {args.smoothing_length or 'default'}, D = {args.diffusion:g}; "
              f"{args.reps} calls of {args.call:g} s each, alternated")
        for label, flow in flows.items():
            print(f"{label:>16}: {steps[label] / seconds[label]:.3g} particle-steps/s, "
                  f"{flow.number_of_substeps - substeps[label]} sub-steps in "
                  f"{seconds[label]:.2f} s of wall time")
        ratio = (steps[order[0]] / seconds[order[0]]) / (steps[order[1]] / seconds[order[1]])
        print(f"throughput, this checkout / {args.revision}: {ratio:.3f}; wall time for the "
              f"same simulated time, {args.revision} / this checkout: "
              f"{seconds[order[1]] / seconds[order[0]]:.2f}")


if __name__ == "__main__":
    main()
