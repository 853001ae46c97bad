"""Water-only runoff from a storm on real DEMs: ours against Landlab's ``OverlandFlow``.

What it measures
----------------
For each DEM (by default ``examples/hugo_site/hugo_site.asc`` and the St.
Helens DEM at ``examples/sthelens/dem.asc``; skipped
with a note if absent), the grid is read with NODATA closed and the watershed
outlet open (``tests/overland_reference.py``, :func:`dem_grid`), and one storm
(``--intensity`` mm/hr for ``--duration`` s, watched until ``--total`` s) runs
on it, water only, in Landlab's ``OverlandFlow`` (de Almeida et al. 2012,
``steep_slopes=True``) and in ``DebrisFlowParticles`` (``soil__depth`` 0, the
same Manning n, ``--particle-height``). Side by side it prints:

- the fraction of the rain that has left through the outlet at the storm's
  end and at twice its length;
- the peak of the outflow hydrograph (mean over each ``--interval``) and its time;
- the fraction of the rain on the grid faster than 0.05 m/s at ``--total``;
- our rain still pending (not yet particles) at the storm's end;
- ``OverlandFlow`` twice: the reference (``theta`` 1, ``alpha`` 0.35, whose
  results do not depend on its step; see ``tests/overland_reference.py``) and
  Landlab's defaults (0.8, 0.7), whose results do;
- the wall time of each run: ``OverlandFlow`` as the harness drives it (one
  internal step per call, the outflow summed at every step) and bare (two
  ``run_one_step`` calls: the storm, then the drainage), and ours (after an
  untimed warm-up that compiles or loads the numba kernels).

The defaults are issue 21's storm: 50 mm/hr for 10 minutes, 30 minutes in
all, n 0.05, ``particle_height`` 0.05.

Measured ("before": main at a9dbcbe, 19 Dec 2026, 2 shared cores, load 4-6)
--------------------------------------------------------------------------
Default storm, watershed boundaries; OverlandFlow (theta 1, alpha 0.35) / at
Landlab's defaults (0.8, 0.7) / ours:

=============================  =========================  =========================
                               hugo_site                  St. Helens DEM
=============================  =========================  =========================
out / rain at 600 s            0.0135 / 0.0116 / 0.0020   0.0042 / 0.0037 / 0.0023
out / rain at 1200 s           0.129 / 0.125 / 0.046      0.037 / 0.029 / 0.0056
out / rain at 1800 s           0.316 / 0.292 / 0.066      0.140 / 0.122 / 0.012
peak (m3/s)                    0.786 / 0.733 / 0.254      1.558 / 1.406 / 0.203
time of the peak (s)           1485 / 1545 / 945          1245 / 1275 / 1785
faster than 0.05 m/s, 1800 s   0.311 / 0.326 / 0.495      0.393 / 0.414 / 0.577
wall time (s)                  0.75 bare / - / 13.9       1.8 bare / - / 341
=============================  =========================  =========================

The wall times vary 2-10x from run to run on this shared machine; the step
counts do not: OverlandFlow 1309 (hugo_site) and 1876 (St. Helens) steps, ours
2325 and 3853 substeps. Ours has 39 % of the rain still pending at the storm's
end on both DEMs. With the watershed boundaries the St. Helens DEM's closed
edges hold depressions of 1.2e5 m3 (16 times the storm; 6.5e3 m3 with its
edges open, ``--boundaries open``).

Measured ("after": main at 6703356, rain joins the flow, 19 Dec 2026, 2 shared cores, load 3-5)
------------------------------------------------------------------------------------------------
The same columns (OverlandFlow theta 1, alpha 0.35 / at Landlab's defaults /
ours). Default storm; hugo_site with its watershed outlet as before, the
St. Helens DEM (``examples/sthelens/dem.asc``) with its edges open
(``--boundaries open``; not the watershed boundaries of the "before" table):

=============================  =========================  =========================
                               hugo_site                  St. Helens DEM, open
=============================  =========================  =========================
out / rain at 600 s            0.0135 / 0.0116 / 0.0046   0.060 / 0.058 / 0.055
out / rain at 1200 s           0.129 / 0.125 / 0.104      0.174 / 0.167 / 0.178
out / rain at 1800 s           0.316 / 0.292 / 0.239      0.262 / 0.245 / 0.242
peak (m3/s)                    0.786 / 0.733 / 0.734      1.767 / 1.757 / 2.659
time of the peak (s)           1485 / 1545 / 1635         615 / 615 / 645
faster than 0.05 m/s, 1800 s   0.311 / 0.326 / 0.712      0.366 / 0.388 / 0.742
ours: substeps, CPU (s)        2474, 17.3                 4194, 193
ours: pending at storm end     0.002 of the rain          0.003 of the rain
=============================  =========================  =========================

``--tilted-v --interval 60`` (10.8 mm/hr for 90 min, 3 h in all) and a long
weak storm on hugo_site (``--intensity 10 --duration 3600 --total 7200
--interval 60``):

=============================  =========================  =========================
                               tilted V-catchment         hugo_site, 10 mm/hr 1 h
=============================  =========================  =========================
out / rain at storm end        0.599 / 0.604 / 0.613      0.240 / 0.225 / 0.164
out / rain at twice its length 0.963 / 0.970 / 0.948      0.644 / 0.638 / 0.572
peak (m3/s)                    4.86 / 5.35 / 6.74         0.579 / 0.576 / 0.581
time of the peak (s)           5370 / 3330 / 3630         3630 / 3630 / 3570
faster than 0.05 m/s at end    0.033 / 0.028 / 0.050      0.041 / 0.042 / 0.397
ours: substeps, CPU (s)        4938, 43.5                 9676, 67.5
ours: pending at storm end     0.026 of the rain          0.040 of the rain
=============================  =========================  =========================

OverlandFlow's steps: 1309 (hugo_site), 1852 (St. Helens, open), 2221
(V-catchment), 5674 (hugo_site, weak storm). CPU times on this machine are
no steadier than wall times while other work runs: ``OverlandFlow``'s bare
run of hugo_site took 2.1-3.8 s of CPU alone and 21-35 s beside two other
runs, so compare only our CPU times with each other, and prefer the substeps.
Our V-catchment's peak (1.39x OverlandFlow's, above the equilibrium of
4.86 m3/s) is a surge: every 20 m cell fills its 5 mm hold-back at once
(after 28 minutes of 10.8 mm/hr) and the planes' films start together; the
outflow then runs at 5.8-6.7 m3/s from 3100 to 4000 s. With
``rain_particle_depth`` 1 mm the surge is gone (peak 5.75 m3/s, the 60 s
windows scattering by 8 % about 4.83 m3/s; out / rain 0.610 and 0.949,
5615 substeps). St. Helens' peak (1.5x) was not looked into. hugo_site's DEM has whole-metre elevations (terraces of flat
cells and 1 m steps); on it our films stall on the flats and water still
moves where OverlandFlow's is still: smoothed (3 x 3 mean, twice) the same
storm gives out / rain 0.057 / 0.040 at 600 s, 0.609 / 0.685 at 1200 s,
0.825 / 0.857 at 1800 s (OverlandFlow / ours), 0.16 / 0.13 faster than
0.05 m/s; the St. Helens DEM (millimetre elevations) agrees within 8 %.

Issue 21's loop on hugo_site (one component, water only; each storm 10 min
of 50 mm/hr and 20 min of drainage; CPU s / substeps / fraction of its rain
out / water left on the grid, m3): 17.7 / 2474 / 0.24 / 1360, 26.5 / 3427 /
0.94 / 1471, 24.0 / 3414 / 0.95 / 1556, 24.1 / 3401 / 0.95 / 1640, 22.8 /
3405 / 0.98 / 1679; 1932, 1697, 1631, 1576 and 1586 particles after each.

References where the Froude cap binds (20 Dec 2026, ``--references --interval 60``)
-------------------------------------------------------------------------------------
Ours / ``OverlandFlow`` with its cap / ``KinwaveImplicitOverlandFlow``, as ratios to
``OverlandFlow`` without the cap (``steep_slopes=False``, alpha 0.1, steps of at most 1 s:
``UNCAPPED`` in ``tests/overland_reference.py``), out at the storm's end, at twice its
length, and the peak of the 60-s means; 10 minutes of rain unless said:

=============================  ============================  ============================
                               hugo_site                     St. Helens DEM
=============================  ============================  ============================
50 mm/hr, ours                 1.031 / 1.001 / 0.997         1.010 / 1.002 / 0.998
50 mm/hr, capped               0.723 / 0.946 / 0.947         0.768 / 0.494 / 0.836
60 mm/hr, ours                 1.026 / 1.005 / 0.998         1.012 / 1.000 / 0.999
60 mm/hr, capped               0.696 / 0.790 / 0.627         0.777 / 0.632 / 0.947
60 mm/hr, Kinwave (10-s steps) 0.07 / 0.013 / 0.007          0.92 / 0.11 / 0.079
60 mm/hr at 20 m, ours         1.044 / 1.003 / 0.992         1.010 / 1.003 / 1.000
10 mm/hr for 40 min, ours      0.999 / 0.997 / 0.995         0.997 / 0.998 / 1.006
10 mm/hr for 40 min, capped    0.970 / 0.995 / 0.994         0.704 / 0.928 / 0.918
=============================  ============================  ============================

Kinwave routes over the bed, so the DEMs' flats and pits keep its water (8.3 m deep in
St. Helens' pits); it follows the analytic plane of tests/test_grid_runoff.py, as the
uncapped ``OverlandFlow`` does. Run with ``OMP_NUM_THREADS`` 1 (the script sets it unless
given): Landlab's OpenMP kernels beside other work made the same runs 10x slower.

Run it
------
::

    .venv/bin/python benchmarks/bench_runoff.py
    .venv/bin/python benchmarks/bench_runoff.py --dem path/to/dem.asc --intensity 60 \\
        --duration 600 --total 1800
    .venv/bin/python benchmarks/bench_runoff.py --max-wall 120   # stop ours after 2 minutes
    .venv/bin/python benchmarks/bench_runoff.py --tilted-v --interval 60
    .venv/bin/python benchmarks/bench_runoff.py --references --intensity 60 --duration 600 \\
        --total 1200 --interval 60 [--coarsen 2] [--kinwave]
"""

import argparse
import os
import sys
import time
from pathlib import Path

# one OpenMP thread for Landlab's kernels (tests/conftest.py says why), before Landlab loads
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_scaling  # noqa: E402  (the machine header shared by the benchmarks)
from overland_reference import (  # noqa: E402
    ALPHA,
    THETA,
    MM_PER_HR,
    TILTED_V_STORM,
    UNCAPPED,
    Storm,
    coarsened_dem_grid,
    dem_grid,
    run_kinwave,
    run_overland_flow,
    run_particles,
    tilted_v_grid,
)

DEMS = [ROOT / "examples" / "hugo_site" / "hugo_site.asc",
        ROOT / "examples" / "sthelens" / "dem.asc"]


def warm_up(particle_height):
    """Compile or load the numba kernels on a small raining plane (untimed)."""
    from landlab import RasterModelGrid

    grid = RasterModelGrid((6, 8), xy_spacing=10.0)
    grid.add_field("topographic__elevation", 0.1 * grid.x_of_node, at="node")
    grid.set_closed_boundaries_at_grid_edges(True, True, True, False)
    run_particles(grid, Storm(200.0, 60.0, 120.0), manning_n=0.05,
                  particle_height=particle_height, rain_particle_depth=0.001)


def bare_overland_flow(grid, storm, n):
    """Wall and CPU time (s) of ``OverlandFlow`` as a user runs it: the storm, then the drainage."""
    from landlab.components import OverlandFlow

    grid.add_zeros("surface_water__depth", at="node")
    n_node = np.broadcast_to(np.asarray(n, dtype=float), (grid.number_of_nodes,))
    n_link = grid.map_mean_of_link_nodes_to_link(np.array(n_node))
    of = OverlandFlow(grid, mannings_n=n_link, steep_slopes=True, alpha=ALPHA, theta=THETA,
                      rainfall_intensity=storm.intensity * MM_PER_HR)
    start, cpu = time.perf_counter(), time.process_time()
    of.run_one_step(storm.duration)
    of.rainfall_intensity = 0.0
    of.run_one_step(storm.total - storm.duration)
    return time.perf_counter() - start, time.process_time() - cpu


def fraction_at(record, t):
    """Outflow fraction at ``t``, or NaN where the record stops earlier."""
    if record.times.size == 0 or t > record.times[-1] * (1.0 + 1e-12):
        return float("nan")
    return record.outflow_fraction_at(t)


def table(name, make_grid, storm, manning_n, args):
    """Run both models on fresh grids from ``make_grid()`` (grid, outlet) and print the table.

    Returns the records of the reference, of ``OverlandFlow`` at Landlab's
    defaults, and of ours.
    """
    grid, outlet = make_grid()
    reference = run_overland_flow(grid, storm, mannings_n=manning_n, interval=args.interval)
    defaults = run_overland_flow(make_grid()[0], storm, mannings_n=manning_n,
                                 interval=args.interval, alpha=0.7, theta=0.8)
    bare = bare_overland_flow(make_grid()[0], storm, manning_n)

    def progress(t, wall, n):
        if args.verbose:
            print(f"    ours: t = {t:6.0f} s, wall {wall:7.1f} s, {n} particles", flush=True)

    ours = run_particles(make_grid()[0], storm, manning_n=manning_n, interval=args.interval,
                         particle_height=args.particle_height, progress=progress,
                         runoff_model=args.runoff_model,
                         max_wall=args.max_wall)
    d = storm.duration
    records = (reference, defaults, ours)
    rows = [
        (f"outflow / rain at {d:.0f} s (storm end)",
         [fraction_at(r, d) for r in records], "{:.4f}"),
        (f"outflow / rain at {2 * d:.0f} s", [fraction_at(r, 2 * d) for r in records], "{:.4f}"),
    ]
    if not np.isclose(storm.total, 2 * d):
        rows.append((f"outflow / rain at {storm.total:.0f} s",
                     [fraction_at(r, storm.total) for r in records], "{:.4f}"))
    rows += [
        ("peak outflow (m3/s)", [r.peak_discharge for r in records], "{:.4f}"),
        ("time of the peak (s)", [r.peak_time for r in records], "{:.0f}"),
        (f"rain faster than 0.05 m/s at {ours.times[-1]:.0f} s",
         [r.final_moving_fraction for r in records], "{:.4f}"),
        ("wall time (s)", [r.wall_time for r in records], "{:.2f}"),
        ("CPU time (s, all threads)", [r.cpu_time for r in records], "{:.2f}"),
    ]
    core = grid.number_of_core_nodes
    print(f"\n{name}: {grid.shape[0]} x {grid.shape[1]} nodes, {core} core, "
          f"dx {grid.dx:g} m, outlet node {outlet}; rain {reference.rain_volume:.1f} m3")
    print(f"  {'':44s} {'OverlandFlow':>13s} {'OF defaults':>13s} {'ours':>13s} "
          f"{'ours / OF':>10s}")
    for name, values, fmt in rows:
        a, _, b = values
        ratio = b / a if a else float("nan")
        print(f"  {name:44s} " + " ".join(f"{fmt.format(v):>13s}" for v in values)
              + f" {ratio:10.3f}")
    pending_end = ours.extra["pending"][np.searchsorted(ours.times, d)] \
        if ours.times[-1] >= d else float("nan")
    print(f"  OverlandFlow bare (2 calls): wall {bare[0]:.2f} s, CPU {bare[1]:.2f} s; "
          f"harness steps "
          f"{reference.extra['steps']}, median dt {reference.extra['median_dt']:.2f} s, "
          f"smallest {reference.extra['min_dt']:.3f} s (cut to a record), deepest water "
          f"{reference.extra['max_depth']:.2f} m; its own volume adjustment "
          f"{reference.adjustment:.3g} m3, imbalance {reference.imbalance:.2g} m3")
    print(f"  ours: pending rain at the storm's end {pending_end:.1f} m3 "
          f"({pending_end / ours.rain_volume:.3f} of the rain); particles at the end "
          f"{ours.extra['particles'][-1]}; substeps {ours.extra['substeps']}; "
          f"imbalance {ours.imbalance:.2g} m3")
    if not ours.extra["complete"]:
        print(f"  ours STOPPED at --max-wall: simulated {ours.extra['simulated']:.0f} s in "
              f"{ours.wall_time:.1f} s, {60.0 * ours.wall_time / ours.extra['simulated']:.2f} "
              "s of wall time per simulated minute")
    else:
        print(f"  ours: {60.0 * ours.wall_time / storm.total:.2f} s of wall time per "
              "simulated minute")
    return reference, defaults, ours


def reference_table(name, make_grid, storm, manning_n, args):
    """Ours against three references on fresh grids from ``make_grid()``; print the table.

    ``OverlandFlow`` with its Froude cap (``steep_slopes``, theta 1, alpha
    0.35), without it (``overland_reference.UNCAPPED``: alpha 0.1, steps of
    at most 1 s) and, with ``--kinwave``, ``KinwaveImplicitOverlandFlow``
    (steps of ``--kinwave-step``; pure Python, minutes on the St. Helens DEM).
    The peak is the largest mean over ``--interval``.
    """
    runs = {"ours": lambda g: run_particles(g, storm, manning_n=manning_n,
                                            interval=args.interval,
                                            particle_height=args.particle_height),
            "OF capped": lambda g: run_overland_flow(g, storm, mannings_n=manning_n,
                                                     interval=args.interval),
            "OF uncapped": lambda g: run_overland_flow(g, storm, mannings_n=manning_n,
                                                       interval=args.interval, **UNCAPPED)}
    if args.kinwave:
        runs["Kinwave"] = lambda g: run_kinwave(g, storm, mannings_n=manning_n,
                                                dt=args.kinwave_step, interval=args.interval)
    d = storm.duration
    records = {label: run(make_grid()[0]) for label, run in runs.items()}
    grid = make_grid()[0]
    print(f"\n{name}: {grid.number_of_core_nodes} core nodes, dx {grid.dx:g} m; "
          f"{storm.intensity:g} mm/hr for {d:g} s; ratios to OF uncapped")
    print(f"  {'':12s} {'out at end':>11s} {'out at 2x':>10s} {'peak m3/s':>10s} "
          f"{'ratios':>20s} {'min h (m)':>10s} {'wall (s)':>9s}")
    base = records["OF uncapped"]
    for label, record in records.items():
        values = [fraction_at(record, d), fraction_at(record, 2 * d),
                  record.peak_discharge_over(args.interval)]
        ratios = [values[0] / fraction_at(base, d), values[1] / fraction_at(base, 2 * d),
                  values[2] / base.peak_discharge_over(args.interval)]
        low = record.extra.get("min_depth", float("nan"))
        print(f"  {label:12s} {values[0]:11.4f} {values[1]:10.4f} {values[2]:10.3f} "
              + " ".join(f"{r:6.3f}" for r in ratios) + f" {low:10.2g} {record.wall_time:9.1f}")
    return records


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--dem", type=Path, action="append",
                        help="DEM (ESRI ASCII or GeoTIFF); repeat for several "
                             "(default: hugo_site and the St. Helens DEM in examples/)")
    parser.add_argument("--intensity", type=float, default=50.0, help="rain (mm/hr)")
    parser.add_argument("--duration", type=float, default=600.0, help="storm length (s)")
    parser.add_argument("--total", type=float, default=1800.0, help="time simulated (s)")
    parser.add_argument("--manning-n", type=float, default=0.05)
    parser.add_argument("--particle-height", type=float, default=0.05)
    parser.add_argument("--runoff-model", choices=("particles", "grid"), default="grid",
                        help="where our runoff flows (DebrisFlowParticles runoff_model)")
    parser.add_argument("--interval", type=float, default=30.0,
                        help="recording interval of the hydrograph (s)")
    parser.add_argument("--boundaries", choices=("watershed", "open"), default="watershed")
    parser.add_argument("--max-wall", type=float, default=None,
                        help="stop our run after this many seconds of wall time")
    parser.add_argument("--tilted-v", action="store_true",
                        help="the tilted V-catchment (20 m cells) with its own storm, "
                             "10.8 mm/hr for 90 min, 3 hours in all, n 0.015 / 0.15, "
                             "instead of the default DEMs (beside those of --dem)")
    parser.add_argument("--references", action="store_true",
                        help="ours against OverlandFlow with and without its Froude cap "
                             "(and --kinwave) instead of the side-by-side table; the peak "
                             "over --interval")
    parser.add_argument("--kinwave", action="store_true",
                        help="with --references: KinwaveImplicitOverlandFlow too (slow)")
    parser.add_argument("--kinwave-step", type=float, default=10.0,
                        help="KinwaveImplicitOverlandFlow's step (s); must divide --interval")
    parser.add_argument("--coarsen", type=int, default=1,
                        help="2x2 (or NxN) block means of each DEM, the same outlet "
                             "(watershed boundaries only)")
    parser.add_argument("--verbose", action="store_true", help="print our progress")
    args = parser.parse_args(argv)
    storm = Storm(args.intensity, args.duration, args.total)

    bench_scaling.machine_header()
    dems = args.dem or ([] if args.tilted_v else DEMS)
    print(f"particle_height {args.particle_height:g} m; hydrograph over {args.interval:g} s")
    if dems:
        print(f"storm on the DEMs: {storm.intensity:g} mm/hr for {storm.duration:g} s, "
              f"{storm.total:g} s in all; n {args.manning_n:g}; boundaries {args.boundaries}")
    warm_up(args.particle_height)
    for path in dems:
        if not path.is_file():
            print(f"\n{path}: not found, skipped")
            continue
        if args.coarsen > 1:
            make = lambda: coarsened_dem_grid(path, args.coarsen)  # noqa: E731
        else:
            make = lambda: dem_grid(path, boundaries=args.boundaries)  # noqa: E731
        (reference_table if args.references else table)(path.name, make, storm,
                                                        args.manning_n, args)
    if args.tilted_v:
        print(f"\ntilted V-catchment: {TILTED_V_STORM.intensity:g} mm/hr for "
              f"{TILTED_V_STORM.duration:g} s, {TILTED_V_STORM.total:g} s in all")
        manning = tilted_v_grid()[2]
        table("tilted V-catchment", lambda: tilted_v_grid()[:2], TILTED_V_STORM, manning,
              args)


if __name__ == "__main__":
    main()
