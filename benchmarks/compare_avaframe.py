"""Side-by-side performance benchmark: ``DebrisFlowParticles`` vs AvaFrame com1DFA.

Both models are run once, in one invocation, on the *same* terrain
(a parabolic slope with a flat foreland built by AvaFrame's own
``avaframe.in3Utils.generateTopo``, ``demType = PF``), with the *same*
release volume, approximately the same number of particles and the same
simulated time. The script prints, for each model, the particle count, the
number of time steps, the simulated time, the wall time, the throughput in
particle-steps per second and the runout length, followed by the ratio
ours / theirs.

Installation
------------
AvaFrame is needed only for this benchmark and is never installed for the
test suite. It comes with the optional ``bench`` extra, which needs the pip
requirement ``avaframe>=2.1`` (it brings numpy, scipy, rasterio, pyshp,
shapely, pandas, matplotlib, ... with it)::

    pip install .[bench]
    # or, without the extra:
    pip install . "avaframe>=2.1"

AvaFrame pins ``numpy<2``; use a separate virtual environment for the
benchmark if the development environment runs numpy 2.

Usage
-----
::

    python benchmarks/compare_avaframe.py                   # 1e5 particles, 15 s
    python benchmarks/compare_avaframe.py --particles 20000 --end-time 60
    python benchmarks/compare_avaframe.py --numba-threads 1 # single core each
    python benchmarks/compare_avaframe.py --skip-ours       # AvaFrame only
    python benchmarks/compare_avaframe.py --help

``landlab_debris`` must be importable (``pip install .[bench]`` or
``pip install -e .``); if it is not, only the AvaFrame half runs. The
default run takes about 3.5 minutes on a 2-core machine. At 15 s the flow
is still moving (it stops after about 50 s on the default terrain), so the
runout lengths are front positions at the end time; ``--end-time 60`` gives
the final runout. All AvaFrame
input/output files are written to a temporary directory that is removed at
the end (use ``--work-dir`` to keep them).

Set-up of the comparison
------------------------
Terrain
    ``generateTopo`` parabola ``PF`` without channel: fall height ``--drop``
    (default 400 m) reached over ``fLen = drop / tan(--mean-alpha)``, flat
    foreland beyond, cell size ``--dx`` (default 5 m). The DEM AvaFrame wrote
    is read back and put on a Landlab ``RasterModelGrid`` for our model.
Release
    A rectangle near the top of the slope, ``--release-length`` (along x,
    horizontal projection) by ``--release-width`` (across), slope-normal
    thickness ``--release-thickness`` in AvaFrame (shapefile attribute). Our
    ``debris_flow__release_thickness`` is uniform on the same rectangle and
    scaled so that our release volume equals the volume AvaFrame reports
    (initial particle mass / rho).
Friction
    AvaFrame uses the Voellmy model with ``mu = critical_slope`` (our yield
    term is a Coulomb-like ``rho g h i_cr``) and ``xsi = h0**(1/3) / n**2``,
    which equals our Manning term ``g n**2 u**2 / h**(1/3)`` at the release
    thickness ``h0``. The two models remain different (our yield slope
    depends on concentration, AvaFrame's SPH pressure differs from ours, ...):
    the runout lengths are printed as a sanity check, not as a validation.
Particle count
    AvaFrame: ``massPerParticleDeterminationMethod = MPPDIR`` with
    ``massPerPart = rho * V / --particles``; particles are placed randomly in
    the release cells (at least one per cell), no entrainment, so no
    splitting. Ours: ``particle_height`` is the release thickness and
    ``particle_spacing = sqrt(V / (N * particle_height))``, so that
    ``N ~ V / (particle_height * particle_spacing**2)`` matches AvaFrame's
    actual count.
Time
    Both are run for ``--end-time`` seconds of simulated time. AvaFrame uses
    its fixed time step ``dt`` (``--avaframe-dt``, default 0.1 s, AvaFrame's
    default) and its kinetic-energy stop criterion is disabled
    (``stopCrit = 0``) so that it does not stop earlier. Ours sub-steps
    internally.
Timing
    Wall times are measured with ``time.perf_counter`` around
    ``com1DFA.com1DFAMain`` (all of AvaFrame: reading inputs, particle
    initialisation, time loop, writing peak files; plots and reports are
    switched off as far as AvaFrame allows) and around
    ``DebrisFlowParticles(...)`` + ``run_one_step``. AvaFrame's own
    time-loop timer (``timeLoop``) is printed as well, and the throughput is
    given for both the total and the loop-only wall time. Numba compilation
    is excluded from our timing by a small warm-up run first (its duration is
    printed; ``--no-warmup`` to include it). AvaFrame runs on one core (its
    kernels are serial Cython); the number of numba threads for ours is
    printed (``--numba-threads 1`` for a single-core comparison).
Runout
    Horizontal distance in x from the upper (uphill) edge of the release
    rectangle to the farthest cell/node where the peak flow thickness
    (AvaFrame ``pft``; ours ``debris_flow__max_flow_depth``) exceeds
    ``--runout-threshold`` (default 0.1 m).
"""

import argparse
import contextlib
import io
import logging
import math
import pathlib
import shutil
import sys
import tempfile
import time

import numpy as np

RHO = 2000.0  # kg/m3; only converts volume <-> mass for AvaFrame


def parse_args(argv=None):
    parser = argparse.ArgumentParser(
        description="Benchmark DebrisFlowParticles against AvaFrame com1DFA."
    )
    parser.add_argument(
        "--particles", type=int, default=100_000, help="target number of particles"
    )
    parser.add_argument(
        "--end-time", type=float, default=15.0, help="simulated time [s]"
    )
    parser.add_argument("--dx", type=float, default=5.0, help="cell size [m]")
    parser.add_argument(
        "--drop", type=float, default=400.0, help="fall height of the parabola [m]"
    )
    parser.add_argument(
        "--mean-alpha",
        type=float,
        default=30.0,
        help="mean slope of the parabola down to the flat foreland [deg]",
    )
    parser.add_argument(
        "--length", type=float, default=1000.0, help="domain length in x [m]"
    )
    parser.add_argument(
        "--width", type=float, default=600.0, help="domain width in y [m]"
    )
    parser.add_argument(
        "--release-start",
        type=float,
        default=50.0,
        help="x of the uphill edge of the release [m from the top]",
    )
    parser.add_argument(
        "--release-length",
        type=float,
        default=200.0,
        help="horizontal length of the release in x [m]",
    )
    parser.add_argument(
        "--release-width", type=float, default=300.0, help="release width in y [m]"
    )
    parser.add_argument(
        "--release-thickness",
        type=float,
        default=1.0,
        help="release thickness [m] (slope normal in AvaFrame)",
    )
    parser.add_argument("--manning-n", type=float, default=0.05)
    parser.add_argument("--diffusion", type=float, default=0.004,
                        help="our diffusion_coefficient D [m2/s]: mixing on (default 0.004)")
    parser.add_argument("--critical-slope", type=float, default=0.36)
    parser.add_argument(
        "--avaframe-dt", type=float, default=0.1, help="AvaFrame time step [s]"
    )
    parser.add_argument(
        "--runout-threshold",
        type=float,
        default=0.1,
        help="peak flow thickness that counts as reached [m]",
    )
    parser.add_argument(
        "--work-dir",
        type=pathlib.Path,
        default=None,
        help="keep AvaFrame's avalanche directory here (default: temporary)",
    )
    parser.add_argument("--skip-ours", action="store_true")
    parser.add_argument("--skip-avaframe", action="store_true")
    parser.add_argument(
        "--no-warmup",
        action="store_true",
        help="do not exclude numba compilation from our wall time",
    )
    parser.add_argument(
        "--numba-threads",
        type=int,
        default=None,
        help="numba threads for our model (default: all; 1 for a single-core comparison)",
    )
    parser.add_argument(
        "--verbose", action="store_true", help="show AvaFrame's log and progress"
    )
    return parser.parse_args(argv)


# --------------------------------------------------------------------------
# AvaFrame side
# --------------------------------------------------------------------------


def build_avalanche_dir(args, ava_dir):
    """Create the AvaFrame input folder: DEM (generateTopo) and release shapefile.

    Returns
    -------
    dem_file : pathlib.Path
    release_rect : tuple of float
        (x0, x1, y0, y1) of the release polygon in world coordinates.
    """
    from avaframe.in3Utils import cfgUtils, generateTopo
    from avaframe.in3Utils import initializeProject as init_proj
    import shapefile  # pyshp, an AvaFrame dependency

    init_proj.initializeFolderStruct(str(ava_dir), removeExisting=True)

    cfg_topo = cfgUtils.getModuleConfig(generateTopo, onlyDefault=True, toPrint=False)
    cfg_topo["TOPO"]["demType"] = "PF"
    cfg_topo["TOPO"]["dx"] = str(args.dx)
    cfg_topo["TOPO"]["xEnd"] = str(args.length)
    cfg_topo["TOPO"]["yEnd"] = str(args.width)
    cfg_topo["TOPO"]["C"] = str(args.drop)
    cfg_topo["TOPO"]["meanAlpha"] = str(args.mean_alpha)
    cfg_topo["TOPO"]["channel"] = "False"
    cfg_topo["TOPO"]["dam"] = "False"
    cfg_topo["TOPO"]["drop"] = "False"
    cfg_topo["DEMDATA"]["xl"] = "0.0"
    cfg_topo["DEMDATA"]["yl"] = "0.0"
    cfg_topo["DEMDATA"]["zEdit"] = ""
    generateTopo.generateTopo(cfg_topo, ava_dir)
    dem_file = next((ava_dir / "Inputs").glob("*.asc"))

    # release rectangle, centred across the slope
    y_mid = 0.5 * args.width
    x0 = args.release_start
    x1 = args.release_start + args.release_length
    y0 = y_mid - 0.5 * args.release_width
    y1 = y_mid + 0.5 * args.release_width
    writer = shapefile.Writer(str(ava_dir / "Inputs" / "REL" / "release1PF"))
    writer.field("ID", "C", 40)
    writer.field("Name", "C", 40)
    writer.field("thickness", "N", decimal=4)
    writer.poly([[[x0, y0], [x0, y1], [x1, y1], [x1, y0], [x0, y0]]])
    writer.record("1", "rel1", args.release_thickness)
    writer.close()
    return dem_file, (x0, x1, y0, y1)


def release_volume_estimate(args, dem_file, rect):
    """Slope-normal thickness times surface area of the release cells (m3)."""
    z, x, y, dx = read_dem(dem_file)
    grad_y, grad_x = np.gradient(z, dx)
    inside = _in_rect(x, y, rect)
    area = dx * dx * np.sqrt(1.0 + grad_x**2 + grad_y**2)
    return float(np.sum(area[inside]) * args.release_thickness)


def run_avaframe(args, ava_dir, rect, volume_guess):
    from avaframe.com1DFA import com1DFA
    from avaframe.in2Trans import rasterUtils
    from avaframe.in3Utils import cfgUtils

    cfg_main = cfgUtils.getGeneralConfig()
    cfg_main["MAIN"]["avalancheDir"] = str(ava_dir)
    cfg_main["MAIN"]["nCPU"] = "1"
    cfg_main["FLAGS"]["showPlot"] = "False"
    cfg_main["FLAGS"]["savePlot"] = "False"
    cfg_main["FLAGS"]["createReport"] = "False"
    cfg_main["FLAGS"]["ReportDir"] = "False"

    cfg = cfgUtils.getModuleConfig(com1DFA, onlyDefault=True, toPrint=False)
    gen = cfg["GENERAL"]
    gen["simTypeList"] = "null"
    gen["secRelArea"] = "False"
    gen["resType"] = "pft|pfv"
    gen["tSteps"] = ""
    gen["tEnd"] = str(args.end_time)
    gen["dt"] = str(args.avaframe_dt)
    gen["sphKernelRadiusTimeStepping"] = "False"
    gen["stopCrit"] = "0.0"
    gen["rho"] = str(RHO)
    gen["meshCellSize"] = str(args.dx)
    gen["massPerParticleDeterminationMethod"] = "MPPDIR"
    gen["massPerPart"] = str(RHO * volume_guess / args.particles)
    gen["frictModel"] = "Voellmy"
    gen["muvoellmy"] = str(args.critical_slope)
    gen["xsivoellmy"] = str(args.release_thickness ** (1.0 / 3.0) / args.manning_n**2)
    gen["dam"] = "False"
    cfg["EXPORTS"]["exportData"] = "True"

    sink = io.StringIO()
    redirect = (
        contextlib.nullcontext() if args.verbose else contextlib.redirect_stdout(sink)
    )
    t0 = time.perf_counter()
    with redirect:
        _, _, report_list, sim_df = com1DFA.com1DFAMain(cfg_main, cfgInfo=cfg)
    wall = time.perf_counter() - t0

    row = sim_df.iloc[0]
    n_iter = int(float(row["nIter"]))  # AvaFrame counts one past the last step
    n_steps = n_iter - 1
    n_part = int(float(row["nPart"]))
    loop_time = float(row["timeLoop"])
    sim_par = report_list[0]["Simulation Parameters"]
    volume = float(sim_par["Initial mass [kg]"]) / RHO

    peak_dir = ava_dir / "Outputs" / "com1DFA" / "peakFiles"
    pft_file = sorted(peak_dir.glob("*_pft.*"))[0]
    pft = rasterUtils.readRaster(pft_file)
    header = pft["header"]
    ny, nx = pft["rasterData"].shape
    x = header["xllcenter"] + header["cellsize"] * np.arange(nx)
    reached = np.nan_to_num(pft["rasterData"]) > args.runout_threshold
    cols = np.nonzero(reached.any(axis=0))[0]
    runout = float(x[cols.max()] - rect[0]) if cols.size else 0.0

    return {
        "model": "AvaFrame com1DFA",
        "particles": n_part,
        "steps": n_steps,
        "sim_time": n_steps * args.avaframe_dt,
        "wall": wall,
        "loop_wall": loop_time,
        "particle_steps": n_part * n_steps,
        "runout": runout,
        "volume": volume,
    }


# --------------------------------------------------------------------------
# Our side
# --------------------------------------------------------------------------


def read_dem(dem_file):
    """DEM as (z, x, y, dx), rows from south to north (Landlab node order)."""
    with open(dem_file) as f:
        header = {}
        for _ in range(6):
            key, value = f.readline().split()
            header[key.lower()] = float(value)
    z = np.loadtxt(dem_file, skiprows=6)[::-1]
    dx = header["cellsize"]
    nrows, ncols = z.shape
    if "xllcenter" in header:
        x0, y0 = header["xllcenter"], header["yllcenter"]
    else:
        x0, y0 = header["xllcorner"] + 0.5 * dx, header["yllcorner"] + 0.5 * dx
    x, y = np.meshgrid(x0 + dx * np.arange(ncols), y0 + dx * np.arange(nrows))
    return z, x, y, dx


def _in_rect(x, y, rect):
    x0, x1, y0, y1 = rect
    return (x >= x0) & (x <= x1) & (y >= y0) & (y <= y1)


def _make_grid(z, x, y, dx, rect, volume):
    from landlab import RasterModelGrid

    nrows, ncols = z.shape
    grid = RasterModelGrid(
        (nrows, ncols), xy_spacing=dx, xy_of_lower_left=(x[0, 0], y[0, 0])
    )
    inside = _in_rect(x, y, rect).ravel()
    thickness = volume / (inside.sum() * dx * dx)
    release = np.where(inside, thickness, 0.0)
    grid.add_field("topographic__elevation", z.ravel().copy(), at="node")
    grid.add_field("soil__depth", release.copy(), at="node")
    grid.add_field("debris_flow__release_thickness", release, at="node")
    return grid, thickness


#: Simulated time (s) of our first step, which seeds and relaxes the release.
SEED_STEP = 0.01


def run_ours(args, dem_file, rect, volume, n_target):
    import numba
    from landlab_debris import DebrisFlowParticles

    if args.numba_threads:
        numba.set_num_threads(args.numba_threads)
    z, x, y, dx = read_dem(dem_file)

    def make(zz, xx, yy, vol, n):
        grid, h0 = _make_grid(zz, xx, yy, dx, rect, vol)
        spacing = math.sqrt(vol / (n * h0))
        flow = DebrisFlowParticles(
            grid,
            manning_n=args.manning_n,
            critical_slope=args.critical_slope,
            particle_spacing=spacing,
            particle_height=h0,
            diffusion_coefficient=args.diffusion,
        )
        return grid, flow

    compile_time = 0.0
    if not args.no_warmup:
        # small run on a crop of the same terrain, to trigger numba compilation
        x1 = rect[1] + 20 * dx
        cols = x[0] <= x1
        t0 = time.perf_counter()
        _, warm = make(z[:, cols], x[:, cols], y[:, cols], volume, 2000)
        warm.run_one_step(1.0)
        compile_time = time.perf_counter() - t0

    t0 = time.perf_counter()
    grid, flow = make(z, x, y, volume, n_target)
    # the first short step seeds and relaxes the release; the stepping rate is
    # measured on the rest, as AvaFrame's time-loop rate is
    flow.run_one_step(SEED_STEP)
    t1 = time.perf_counter()
    p0 = flow.particle_steps
    flow.run_one_step(args.end_time - SEED_STEP)
    t2 = time.perf_counter()
    wall = t2 - t0

    n_part = int(flow.number_of_particles)
    steps = int(flow.number_of_substeps)
    depth = grid.at_node["debris_flow__max_flow_depth"]
    reached = depth > args.runout_threshold
    runout = float(grid.x_of_node[reached].max() - rect[0]) if reached.any() else 0.0
    threads = numba.get_num_threads()
    return {
        "model": "DebrisFlowParticles",
        "particles": n_part,
        "steps": steps,
        "sim_time": args.end_time,
        "wall": wall,
        "loop_wall": t2 - t1,
        "loop_particle_steps": int(flow.particle_steps - p0),
        "particle_steps": int(flow.particle_steps),
        "runout": runout,
        "volume": volume,
        "compile": compile_time,
        "threads": threads,
    }


# --------------------------------------------------------------------------


def print_table(results):
    head = (
        f"{'model':<22}{'particles':>10}{'steps':>8}{'t_sim [s]':>10}"
        f"{'wall [s]':>10}{'p-steps/s':>12}{'runout [m]':>12}{'volume [m3]':>13}"
    )
    print(head)
    print("-" * len(head))
    for r in results:
        print(
            f"{r['model']:<22}{r['particles']:>10d}{r['steps']:>8d}"
            f"{r['sim_time']:>10.1f}{r['wall']:>10.2f}"
            f"{r['particle_steps'] / r['wall']:>12.3g}{r['runout']:>12.1f}"
            f"{r['volume']:>13.0f}"
        )


def main(argv=None):
    args = parse_args(argv)
    if not args.verbose:
        logging.disable(logging.WARNING)

    try:
        import avaframe  # noqa: F401
    except ImportError:
        sys.exit(
            "avaframe is not installed: pip install .[bench]  (or pip install avaframe)"
        )

    tmp = None
    if args.work_dir is None:
        tmp = tempfile.mkdtemp(prefix="compare_avaframe_")
        ava_dir = pathlib.Path(tmp) / "avaBench"
    else:
        ava_dir = args.work_dir.resolve()

    results = []
    try:
        dem_file, rect = build_avalanche_dir(args, ava_dir)
        volume = release_volume_estimate(args, dem_file, rect)
        n_target = args.particles

        if not args.skip_avaframe:
            theirs = run_avaframe(args, ava_dir, rect, volume)
            results.append(theirs)
            volume, n_target = theirs["volume"], theirs["particles"]
            print(
                f"AvaFrame: time loop alone {theirs['loop_wall']:.2f} s, "
                f"{theirs['particle_steps'] / theirs['loop_wall']:.3g} particle-steps/s; "
                f"dt = {args.avaframe_dt} s, Voellmy mu = {args.critical_slope}, "
                f"xsi = {args.release_thickness ** (1 / 3) / args.manning_n**2:.0f} m/s2"
            )

        if not args.skip_ours:
            try:
                import landlab_debris  # noqa: F401
            except ImportError as err:
                print(f"landlab_debris not importable ({err}); skipping our model")
            else:
                ours = run_ours(args, dem_file, rect, volume, n_target)
                results.append(ours)
                print(
                    f"DebrisFlowParticles: numba warm-up {ours['compile']:.1f} s "
                    f"(excluded), {ours['threads']} numba thread(s)"
                )
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)

    print()
    print(f"terrain: generateTopo PF, {args.length:.0f} m x {args.width:.0f} m, "
          f"dx = {args.dx} m, drop {args.drop} m; end time {args.end_time} s")
    print_table(results)
    if len(results) == 2:
        theirs, ours = results
        ps_t = theirs["particle_steps"] / theirs["wall"]
        ps_o = ours["particle_steps"] / ours["wall"]
        loop_t = theirs["particle_steps"] / theirs["loop_wall"]
        loop_o = ours["loop_particle_steps"] / ours["loop_wall"]
        runout_ratio = ours["runout"] / theirs["runout"] if theirs["runout"] else math.nan
        print()
        print(f"time loops alone (seeding and set-up excluded): AvaFrame {loop_t:.3g}, "
              f"ours {loop_o:.3g} particle-steps/s")
        print(
            f"ratio ours/theirs: particle-steps/s {loop_o / loop_t:.3g} (time loops), "
            f"{ps_o / ps_t:.3g} (whole runs); wall time {ours['wall'] / theirs['wall']:.3g}; "
            f"runout {runout_ratio:.3g}"
        )
    return results


if __name__ == "__main__":
    main()
