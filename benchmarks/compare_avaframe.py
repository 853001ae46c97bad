"""Time to solution beside AvaFrame com1DFA: one run of each, on the same case.

Both models are run once, in one invocation, on the *same* terrain built by
AvaFrame's own ``avaframe.in3Utils.generateTopo``: by default its hockey
stick (``demType = HS``: an inclined plane, a circular transition and a flat
foreland), or its parabola (``--dem PF``). Both get the same release, the
same kernel length and, by default, are run to a finished runout. The script
prints, for each model, the particle count, the number of time steps, the
simulated time, the wall time, the throughput in particle-steps per second,
the runout length and the deposit footprint, followed by the ratio ours /
theirs.

Installation
------------
AvaFrame is needed only for this benchmark and is never installed for the
test suite. It comes with the optional ``bench`` extra (``pip install
.[bench]``, or ``pip install . "avaframe>=2.1"``). AvaFrame 2.1 pins
``numpy<2`` and its compiled kernels do not import under numpy 2: use a
separate virtual environment for the benchmark, with ``numpy<2``, and
``landlab_debris`` importable there (``pip install -e .`` or ``PYTHONPATH``).

Usage
-----
::

    python benchmarks/compare_avaframe.py                    # hockey stick, finished runouts
    python benchmarks/compare_avaframe.py --kernel count --particles 100000 --end-time 15
    python benchmarks/compare_avaframe.py --numba-threads 1  # single core each
    python benchmarks/compare_avaframe.py --skip-avaframe    # ours only
    python benchmarks/compare_avaframe.py --help

The default run takes about two minutes on a 2-core machine, most of it
AvaFrame's. All AvaFrame input/output files are written to a temporary
directory that is removed at the end (use ``--work-dir`` to keep them).

Set-up of the comparison
------------------------
Terrain
    ``generateTopo`` without channel. ``HS`` (default): a plane of
    ``--mean-alpha`` (34 degrees, AvaFrame's default) falling ``--drop``
    metres to a flat foreland, joined by a circle of radius ``--r-circ``.
    ``PF``: a parabola of fall height ``--drop`` reached over ``drop /
    tan(mean-alpha)``. Cell size ``--dx`` (5 m, AvaFrame's default). The DEM
    AvaFrame wrote is read back and put on a Landlab ``RasterModelGrid``.
Release
    A rectangle near the top of the slope, ``--release-length`` (along x,
    horizontal projection) by ``--release-width`` (across), slope-normal
    thickness ``--release-thickness`` in AvaFrame (shapefile attribute). Our
    ``debris_flow__release_thickness`` is uniform on the same rectangle and
    scaled so that our release volume equals the volume AvaFrame reports
    (initial particle mass / rho).
Kernel length (``--kernel``)
    ``length`` (default): the same kernel length. com1DFA's SPH kernel
    radius is one cell (``sphKernelRadius = meshCellSize``), ours is the
    support ``2 d0`` (``kernel_support`` 2), so ``d0 = dx / 2`` and
    ``particle_height`` is the release thickness: 4 particles per release
    cell. com1DFA gets the same count with its default
    ``massPerParticleDeterminationMethod = MPPDH`` and ``deltaTh`` a quarter
    of the release thickness. ``count``: the same number of particles,
    ``--particles`` (com1DFA ``MPPDIR``, our ``d0 = sqrt(V / (N h0))``).
Friction
    AvaFrame uses the Voellmy model with ``mu = critical_slope`` (our yield
    term is a Coulomb-like ``rho g h i_cr``) and ``xsi = h0**(1/3) / n**2``,
    which equals our Manning term ``g n**2 u**2 / h**(1/3)`` at the release
    thickness ``h0``. The two models remain different (our yield slope
    depends on concentration, AvaFrame's SPH pressure differs from ours, ...):
    the runouts are compared as a check that both solved the same problem,
    not as a validation.
Time (``--end-time``)
    0 (default): a finished runout. com1DFA stops with its own default
    criterion, kinetic energy below 1 % of its peak (``stopCrit = 0.01``,
    ``tEnd = 400``); ours is run in calls of ``--check-interval`` seconds
    until the same criterion holds or nothing moves (every particle joined
    the bed or left). A positive ``--end-time`` runs both for that time
    instead, com1DFA's stop criterion off. AvaFrame uses its fixed time step
    ``dt`` (``--avaframe-dt``, default 0.1 s, AvaFrame's default); ours
    sub-steps internally.
Timing
    Wall times are measured with ``time.perf_counter`` around
    ``com1DFA.com1DFAMain`` (all of AvaFrame: reading inputs, particle
    initialisation, time loop, writing peak files; plots and reports are
    switched off as far as AvaFrame allows) and around
    ``DebrisFlowParticles(...)`` + the runs. AvaFrame's own time-loop timer
    (``timeLoop``) is printed as well, and the throughput is given for both
    the total and the loop-only wall time. Numba compilation is excluded
    from our timing by a small warm-up run first (its duration is printed;
    ``--no-warmup`` to include it). AvaFrame runs on one core (its kernels
    are serial Cython); the number of numba threads for ours is printed
    (``--numba-threads 1`` for a single-core comparison).
Runout and footprint
    Runout: horizontal distance in x from the upper (uphill) edge of the
    release rectangle to the farthest cell/node where the peak flow
    thickness (AvaFrame ``pft``; ours ``debris_flow__max_flow_depth``)
    exceeds ``--runout-threshold`` (default 0.1 m). Footprint: the plan area
    (m2) and the x range of the cells where the material lies thicker than
    the same threshold at the end: AvaFrame's final flow thickness ``FT``;
    ours ``debris_flow__deposit_thickness`` after ``deposit_moving`` has
    laid down what still moves (material left in the release area counts,
    as it does in ``FT``).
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
#: Particles per release cell at the same kernel length (d0 = dx / 2).
PER_CELL = 4


def parse_args(argv=None):
    parser = argparse.ArgumentParser(
        description="Time to solution of DebrisFlowParticles beside AvaFrame com1DFA."
    )
    parser.add_argument("--dem", choices=["HS", "PF"], default="HS",
                        help="generateTopo terrain: HS hockey stick (default), PF parabola")
    parser.add_argument("--kernel", choices=["length", "count"], default="length",
                        help="same kernel length (d0 = dx/2, default) or same particle count")
    parser.add_argument("--particles", type=int, default=100_000,
                        help="target number of particles (--kernel count only)")
    parser.add_argument("--end-time", type=float, default=0.0,
                        help="simulated time [s]; 0 (default): to a finished runout")
    parser.add_argument("--max-time", type=float, default=400.0,
                        help="longest simulated time of a finished runout [s] (AvaFrame tEnd)")
    parser.add_argument("--stop-fraction", type=float, default=0.01,
                        help="finished once the kinetic energy is below this fraction of "
                             "its peak (AvaFrame stopCrit, default 0.01)")
    parser.add_argument("--check-interval", type=float, default=1.0,
                        help="our simulated time between two checks of the stop [s]")
    parser.add_argument("--dx", type=float, default=5.0, help="cell size [m]")
    parser.add_argument("--drop", type=float, default=400.0,
                        help="fall height of the slope [m] (HS: z0; PF: C)")
    parser.add_argument("--mean-alpha", type=float, default=34.0,
                        help="slope (HS) or mean slope down to the foreland (PF) [deg]")
    parser.add_argument("--r-circ", type=float, default=200.0,
                        help="radius of the transition circle (HS) [m]")
    parser.add_argument("--length", type=float, default=1500.0, help="domain length in x [m]")
    parser.add_argument("--width", type=float, default=600.0, help="domain width in y [m]")
    parser.add_argument("--release-start", type=float, default=50.0,
                        help="x of the uphill edge of the release [m from the top]")
    parser.add_argument("--release-length", type=float, default=200.0,
                        help="horizontal length of the release in x [m]")
    parser.add_argument("--release-width", type=float, default=300.0,
                        help="release width in y [m]")
    parser.add_argument("--release-thickness", type=float, default=1.0,
                        help="release thickness [m] (slope normal in AvaFrame)")
    parser.add_argument("--manning-n", type=float, default=0.05)
    parser.add_argument("--diffusion", type=float, default=0.004,
                        help="our diffusion_coefficient D [m2/s]: mixing on (default 0.004)")
    parser.add_argument("--critical-slope", type=float, default=0.36)
    parser.add_argument("--avaframe-dt", type=float, default=0.1,
                        help="AvaFrame time step [s]")
    parser.add_argument("--runout-threshold", type=float, default=0.1,
                        help="peak (runout) and final (footprint) thickness that counts [m]")
    parser.add_argument("--work-dir", type=pathlib.Path, default=None,
                        help="keep AvaFrame's avalanche directory here (default: temporary)")
    parser.add_argument("--skip-ours", action="store_true")
    parser.add_argument("--skip-avaframe", action="store_true")
    parser.add_argument("--no-warmup", action="store_true",
                        help="do not exclude numba compilation from our wall time")
    parser.add_argument("--numba-threads", type=int, default=None,
                        help="numba threads for our model (default: all; 1 for one core)")
    parser.add_argument("--courant-number", type=float, default=None,
                        help="our courant_number (default: the component's)")
    parser.add_argument("--verbose", action="store_true",
                        help="show AvaFrame's log and progress")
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
    cfg_topo["TOPO"]["demType"] = args.dem
    cfg_topo["TOPO"]["dx"] = str(args.dx)
    cfg_topo["TOPO"]["xEnd"] = str(args.length)
    cfg_topo["TOPO"]["yEnd"] = str(args.width)
    cfg_topo["TOPO"]["C"] = str(args.drop)
    cfg_topo["TOPO"]["z0"] = str(args.drop)
    cfg_topo["TOPO"]["rCirc"] = str(args.r_circ)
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
    writer = shapefile.Writer(str(ava_dir / "Inputs" / "REL" / f"release1{args.dem}"))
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
    gen["resType"] = "pft|pfv|FT"
    gen["tSteps"] = ""
    finished = args.end_time <= 0.0
    gen["tEnd"] = str(args.max_time if finished else args.end_time)
    gen["dt"] = str(args.avaframe_dt)
    gen["sphKernelRadiusTimeStepping"] = "False"
    gen["stopCritType"] = "kinEnergy"
    gen["stopCrit"] = str(args.stop_fraction) if finished else "0.0"
    gen["rho"] = str(RHO)
    gen["meshCellSize"] = str(args.dx)
    gen["sphKernelRadius"] = "meshCellSize"
    if args.kernel == "length":
        # AvaFrame's default: a particle per deltaTh of release thickness and
        # cell, 4 per cell as ours at d0 = dx/2
        gen["massPerParticleDeterminationMethod"] = "MPPDH"
        gen["deltaTh"] = str(args.release_thickness / PER_CELL)
    else:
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

    out = ava_dir / "Outputs" / "com1DFA" / "peakFiles"
    pft, x, y = _read_result(sorted(out.glob("*_pft.*"))[0])
    finals = sorted((out / "timeSteps").glob("*_FT_t*"), key=_time_of_file)
    ft, _, _ = _read_result(finals[-1])
    return {
        "model": "AvaFrame com1DFA",
        "particles": n_part,
        "steps": n_steps,
        "sim_time": _time_of_file(finals[-1]),
        "wall": wall,
        "loop_wall": loop_time,
        "particle_steps": n_part * n_steps,
        "volume": volume,
        **extent(pft, ft, x, y, args.dx, rect, args.runout_threshold),
    }


def _time_of_file(path):
    """The time of an exported AvaFrame field, from its name (``..._t12.30.asc``)."""
    return float(path.stem.rsplit("_t", 1)[1])


def _read_result(path):
    """An AvaFrame result raster as (values, x of columns, y of rows), rows south first."""
    from avaframe.in2Trans import rasterUtils

    raster = rasterUtils.readRaster(path)
    header = raster["header"]
    values = np.nan_to_num(np.asarray(raster["rasterData"], dtype=float))
    ny, nx = values.shape
    x = header["xllcenter"] + header["cellsize"] * np.arange(nx)
    y = header["yllcenter"] + header["cellsize"] * np.arange(ny)
    return values, x, y


def extent(peak, final, x, y, dx, rect, threshold):
    """Runout (from the peak thickness) and deposit footprint (from the final one).

    ``peak`` and ``final`` are (rows, cols) rasters on columns ``x``; only
    the x of a cell is used, so the row order does not matter.
    """
    xx = np.broadcast_to(x, peak.shape)
    reached = peak > threshold
    lying = final > threshold
    return {
        "runout": float(xx[reached].max() - rect[0]) if reached.any() else 0.0,
        "footprint": float(lying.sum() * dx * dx),
        "deposit_x": (float(xx[lying].min()), float(xx[lying].max())) if lying.any()
        else (math.nan, math.nan),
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
    extra = {} if args.courant_number is None else {"courant_number": args.courant_number}

    def make(zz, xx, yy, vol, n):
        grid, h0 = _make_grid(zz, xx, yy, dx, rect, vol)
        if args.kernel == "length":
            spacing = dx / math.sqrt(PER_CELL)  # support 2 d0 = one cell
        else:
            spacing = math.sqrt(vol / (n * h0))
        flow = DebrisFlowParticles(
            grid,
            manning_n=args.manning_n,
            critical_slope=args.critical_slope,
            particle_spacing=spacing,
            particle_height=h0,
            diffusion_coefficient=args.diffusion,
            **extra,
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
    n_part = int(flow.number_of_particles)
    if args.end_time > 0.0:
        flow.run_one_step(args.end_time - SEED_STEP)
    else:
        # AvaFrame's criterion: kinetic energy below a fraction of its peak
        peak = kinetic_energy(flow)
        while flow.time < args.max_time and flow.is_moving:
            flow.run_one_step(min(args.check_interval, args.max_time - flow.time))
            energy = kinetic_energy(flow)
            peak = max(peak, energy)
            if energy < args.stop_fraction * peak:
                break
    t2 = time.perf_counter()
    sim_time = flow.time
    flow.deposit_moving()
    wall = time.perf_counter() - t0

    steps = int(flow.number_of_substeps)
    shape = grid.shape
    nodes_x = grid.x_of_node.reshape(shape)[0]
    nodes_y = grid.y_of_node.reshape(shape)[:, 0]
    threads = numba.get_num_threads()
    return {
        "model": "DebrisFlowParticles",
        "particles": n_part,
        "steps": steps,
        "sim_time": sim_time,
        "wall": wall,
        "loop_wall": t2 - t1,
        "loop_particle_steps": int(flow.particle_steps - p0),
        "particle_steps": int(flow.particle_steps),
        "volume": volume,
        "compile": compile_time,
        "threads": threads,
        "spacing": flow.particle_spacing,
        **extent(grid.at_node["debris_flow__max_flow_depth"].reshape(shape),
                 grid.at_node["debris_flow__deposit_thickness"].reshape(shape),
                 nodes_x, nodes_y, dx, rect, args.runout_threshold),
    }


def kinetic_energy(flow):
    """Kinetic energy of the particles over the density, sum V |v|**2 / 2 (m5/s2)."""
    p = flow.particles
    return float(0.5 * np.sum(p["volume"] * (p["vx"] ** 2 + p["vy"] ** 2)))


# --------------------------------------------------------------------------


def print_table(results):
    head = (
        f"{'model':<22}{'particles':>10}{'steps':>8}{'t_sim [s]':>10}"
        f"{'wall [s]':>10}{'p-steps/s':>12}{'runout [m]':>12}{'footprint [m2]':>16}"
        f"{'deposit x [m]':>16}{'volume [m3]':>13}"
    )
    print(head)
    print("-" * len(head))
    for r in results:
        lo, hi = r["deposit_x"]
        print(
            f"{r['model']:<22}{r['particles']:>10d}{r['steps']:>8d}"
            f"{r['sim_time']:>10.1f}{r['wall']:>10.2f}"
            f"{r['particle_steps'] / r['wall']:>12.3g}{r['runout']:>12.1f}"
            f"{r['footprint']:>16.0f}{f'{lo:.0f}-{hi:.0f}':>16}{r['volume']:>13.0f}"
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
    import platform
    import os

    load = ", ".join(f"{v:.2f}" for v in os.getloadavg()) if hasattr(os, "getloadavg") else "?"
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, load average {load}")
    when = ("to a finished runout (kinetic energy below "
            f"{args.stop_fraction:g} of its peak, at most {args.max_time:g} s)"
            if args.end_time <= 0.0 else f"for {args.end_time:g} s")
    kernel = ("same kernel length: com1DFA kernel radius dx, our support 2 d0"
              if args.kernel == "length" else "same particle count")
    print(f"terrain: generateTopo {args.dem}, {args.length:.0f} m x {args.width:.0f} m, "
          f"dx = {args.dx:g} m, drop {args.drop:g} m, slope {args.mean_alpha:g} deg; "
          f"release {args.release_length:g} x {args.release_width:g} m x "
          f"{args.release_thickness:g} m; {kernel}; run {when}")
    if not args.skip_ours and results and results[-1]["model"] == "DebrisFlowParticles":
        print(f"ours: d0 = {results[-1]['spacing']:.3g} m, {results[-1]['threads']} thread(s)")
    print_table(results)
    if len(results) == 2:
        theirs, ours = results
        ps_t = theirs["particle_steps"] / theirs["wall"]
        ps_o = ours["particle_steps"] / ours["wall"]
        loop_t = theirs["particle_steps"] / theirs["loop_wall"]
        loop_o = ours["loop_particle_steps"] / ours["loop_wall"]
        runout_ratio = ours["runout"] / theirs["runout"] if theirs["runout"] else math.nan
        footprint_ratio = (ours["footprint"] / theirs["footprint"] if theirs["footprint"]
                           else math.nan)
        print()
        print(f"time loops alone (seeding and set-up excluded): AvaFrame {loop_t:.3g}, "
              f"ours {loop_o:.3g} particle-steps/s")
        print(
            f"time to solution: AvaFrame {theirs['wall']:.2f} s, ours {ours['wall']:.2f} s: "
            f"{theirs['wall'] / ours['wall']:.3g}x shorter; runout ours/theirs "
            f"{runout_ratio:.4f} ({100 * (runout_ratio - 1):+.1f} %), deposit footprint "
            f"{footprint_ratio:.3g}"
        )
        print(f"ratio ours/theirs: particle-steps/s {loop_o / loop_t:.3g} (time loops), "
              f"{ps_o / ps_t:.3g} (whole runs); steps {ours['steps'] / theirs['steps']:.3g}")
    return results


if __name__ == "__main__":
    main()
