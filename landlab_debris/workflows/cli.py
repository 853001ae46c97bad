"""The ``landlab-debris`` command.

::

    landlab-debris run CASE.toml [--output DIR] [--quiet]
    landlab-debris ensemble CASE.toml [--members N] [--seed S] [--scheduler ADDRESS]
                            [--workers N] [--output DIR] [--fresh] [--quiet]
    landlab-debris calibrate CASE.toml [--observed DOD] [--scheduler ADDRESS]
                             [--workers N] [--output DIR] [--fresh] [--quiet]
    landlab-debris demo [--output DIR] [--duration S] [--interval S] [--rain MM]
                        [--landslide] [--particle-height H] [--quiet]
    landlab-debris --version
    python -m landlab_debris ...

``run`` runs a case file (:mod:`landlab_debris.workflows.case`): a DEM of one's own,
soil, release and water as rasters or constants, the component's
parameters, and the outputs to write. A case file that does not check out
(unknown key, missing raster, wrong shape, bad value) makes the command exit
with status 2 and one line on stderr that names the key, before anything is
written.

``ensemble`` runs members of a case file whose parameters, release volume
and rain vary (its ``[ensemble]`` table) on a Dask cluster (a LocalCluster,
or the scheduler at ``--scheduler``) and writes the probability maps as
NetCDF and as rasters in the DEM's format; ``calibrate`` searches the
parameters (``[calibration]``) whose run best matches an observed DEM of
difference (:mod:`landlab_debris.workflows.case_ensemble`, docs/ensemble.md).

``demo`` runs the paper's two-step method on a synthetic catchment
(:func:`landlab_debris.workflows.synthetic.catchment`,
:func:`landlab_debris.workflows.two_step.two_step_event`): step 1 builds the valley's
loose deposit from the soil of the steepest slopes, step 2 rains on it (an
hour of 97 mm/hr by default) until a debris flow leaves the valley; it writes
the maps and the soil past the valley mouth against time (``two_step.png``)
and the figures (``two_step.json``) into the output folder, and prints them
beside the Zhouqu figures of docs/model.md Section 11. ``demo --landslide``
instead releases a landslide in a synthetic valley
(:func:`landlab_debris.workflows.synthetic.valley`) and writes a map of the runout
(``runout.png``) and the recorded time series (``runout.nc``).
"""

import argparse
import contextlib
import math
import sys
import time
from pathlib import Path

from ..io.summary import RUNOUT_DEPTH, runout_length

__all__ = ["main", "demo", "rain_demo", "runout_length"]

#: Parameters of the demonstration (terrain, landslide and flow).
DEMO = {
    "shape": (120, 60),
    "spacing": 5.0,
    "landslide_centre": (147.5, 500.0),
    "landslide_radius": (50.0, 60.0),
    "landslide_depth": 5.0,
    "flow": {"manning_n": 0.1, "critical_slope": 0.15, "particle_height": 0.25},
}

def demo(output="debris_flow_demo", duration=300.0, interval=5.0, particle_height=None,
         progress=None, stream=None):
    """Run the demonstration and write ``runout.png`` and ``runout.nc`` into ``output``.

    Parameters
    ----------
    output : str or path-like, optional
        Folder for the files (made if missing).
    duration : float, optional
        Simulated time (s).
    interval : float, optional
        Time between recorded snapshots (s).
    particle_height : float, optional
        Nominal particle height h0 (m) of the component; smaller means more
        particles (about ``released volume / (h0 * 25 m2)``). Defaults to
        ``DEMO["flow"]["particle_height"]``.
    progress : bool, optional
        Show a progress bar on stderr (default: when stderr is a terminal).
    stream : file-like, optional
        Where to print the summary; nothing is printed when None.

    Returns
    -------
    dict
        The summary: paths written and the figures printed.
    """
    from ..component.debris_flow_particles import DebrisFlowParticles
    from ..io.netcdf import run_and_record, write_netcdf
    from ..io.plot import plot_runout
    from .synthetic import landslide, valley

    def say(text=""):
        if stream is not None:
            print(text, file=stream, flush=True)

    start = time.perf_counter()
    output = Path(output)
    output.mkdir(parents=True, exist_ok=True)

    grid = valley(DEMO["shape"], DEMO["spacing"])
    release = landslide(grid, DEMO["landslide_centre"], DEMO["landslide_radius"],
                        DEMO["landslide_depth"])
    cell_area = grid.dx * grid.dy
    source = release > 0.0
    released = float(release.sum() * cell_area)
    say(f"Synthetic valley {grid.shape[0]} x {grid.shape[1]} nodes at {grid.dx:g} m; "
        f"landslide of {released:,.0f} m3 on {int(source.sum())} nodes.")
    parameters = dict(DEMO["flow"])
    if particle_height is not None:
        parameters["particle_height"] = particle_height
    flow = DebrisFlowParticles(grid, **parameters)
    say(f"Running {duration:g} s of debris flow (numba compiles its kernels on first use)...")
    dataset = run_and_record(flow, duration, interval, progress=progress)
    run_time = time.perf_counter() - start

    png = output / "runout.png"
    nc = output / "runout.nc"
    fig = plot_runout(grid, png)
    del fig
    write_netcdf(dataset, nc)

    budget = flow.budget
    summary = {
        "png": png,
        "netcdf": nc,
        "released_volume": released,
        "runout_length": runout_length(grid, source),
        "max_flow_depth": float(grid.at_node["debris_flow__max_flow_depth"].max()),
        "max_speed": float(grid.at_node["debris_flow__max_speed"].max()),
        "deposited_volume": float(grid.at_node["debris_flow__deposit_thickness"].sum()
                                  * cell_area),
        "outflow_volume": budget.soil.outflow + budget.water.outflow,
        "particles": int(dataset["number_of_particles"].max()),
        "moving_particles": flow.number_of_particles,
        "soil_relative_error": budget.soil.relative_error,
        "water_relative_error": budget.water.relative_error,
        "wall_time": time.perf_counter() - start,
        "run_time": run_time,
    }
    say(f"Wrote {png}")
    say(f"Wrote {nc}")
    say("Summary")
    say(f"  released volume        {summary['released_volume']:10,.0f} m3")
    say(f"  runout length          {summary['runout_length']:10,.0f} m  "
        f"(from the top of the landslide to the furthest node with max depth "
        f">= {RUNOUT_DEPTH:g} m)")
    say(f"  particles              {summary['particles']:10d} (peak over the snapshots)")
    say(f"  max flow depth         {summary['max_flow_depth']:10.2f} m")
    say(f"  max speed              {summary['max_speed']:10.2f} m/s")
    say(f"  deposited volume       {summary['deposited_volume']:10,.0f} m3")
    say(f"  outflow volume         {summary['outflow_volume']:10,.0f} m3")
    say(f"  still moving           {summary['moving_particles']:10d} particles "
        f"after {duration:g} s")
    say(f"  soil budget rel. error {summary['soil_relative_error']:10.1e}")
    say(f"  wall time              {summary['wall_time']:10.1f} s")
    return summary


#: Parameters of the two-step demonstration (catchment and rain).
RAIN_DEMO = {"shape": (60, 40), "spacing": 10.0, "rain": 97.0, "duration": 3600.0,
             "interval": 60.0}


def rain_demo(output="debris_flow_demo", duration=RAIN_DEMO["duration"],
              interval=RAIN_DEMO["interval"], rain=RAIN_DEMO["rain"], particle_height=None,
              stream=None):
    """Run the two-step demonstration; write ``two_step.png`` and ``two_step.json``.

    Parameters
    ----------
    output : str or path-like, optional
        Folder for the files (made if missing).
    duration : float, optional
        Length of the rain, step 2 (s).
    interval : float, optional
        Time between the records of step 2 (s).
    rain : float, optional
        Rainfall intensity (mm/hr).
    particle_height : float, optional
        ``particle_height`` of both steps (m); by default the component's.
    stream : file-like, optional
        Where to print progress and the figures; nothing is printed when None.

    Returns
    -------
    dict
        What :func:`~landlab_debris.workflows.two_step.two_step_event` returned, with
        the paths written (``png``, ``json``).
    """
    import json

    from ..io.plot import plot_two_step
    from .synthetic import catchment
    from .two_step import format_two_step, two_step_event

    def say(text=""):
        if stream is not None:
            print(text, file=stream, flush=True)

    output = Path(output)
    output.mkdir(parents=True, exist_ok=True)
    grid = catchment(RAIN_DEMO["shape"], RAIN_DEMO["spacing"])
    say(f"Synthetic catchment {grid.shape[0]} x {grid.shape[1]} nodes at {grid.dx:g} m: "
        "three 0.27 branches, a 0.09 lower channel, a 0.05 fan.")
    say(f"Step 1 (loose deposit), then {duration / 60.0:g} min of {rain:g} mm/hr rain "
        "(numba compiles its kernels on first use)...")

    def progress(t, flow):
        if stream is not None and (t % 600.0 < interval or t >= duration):
            say(f"  {t / 60.0:5.0f} min: {flow.number_of_particles:6d} particles, "
                f"{flow.moving_volume:9,.0f} m3 moving")

    extra = {} if particle_height is None else {"particle_height": particle_height}
    result = two_step_event(grid, rain, duration, interval=interval, progress=progress, **extra)
    png = output / "two_step.png"
    fig = plot_two_step(result, png)
    del fig
    def plain(value):
        if isinstance(value, dict):
            return {k: plain(v) for k, v in value.items() if plain(v) is not None}
        if isinstance(value, float) and not math.isfinite(value):
            return str(value)  # "inf", "nan": JSON has no such numbers
        if isinstance(value, (bool, int, float, str)):
            return value
        return None

    figures = {key: plain(value) for key, value in result.items()
               if plain(value) is not None}
    figures.update({key: result[key].tolist() for key in
                    ("times", "soil_past_mouth", "moving_volume", "particles",
                     "mouth_concentration")})
    path = output / "two_step.json"
    path.write_text(json.dumps(figures, indent=1))
    say(f"Wrote {png}")
    say(f"Wrote {path}")
    say("Summary")
    say(format_two_step(result))
    result["png"] = png
    result["json"] = path
    return result


def _positive(text):
    value = float(text)
    if not value > 0.0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
    return value


def _count(text):
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {text}")
    return value


def _count0(text):
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text}")
    return value


@contextlib.contextmanager
def _warnings_as_lines():
    """A user's warnings (UserWarning) on stderr as one line each, without the code's line."""
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", UserWarning)
        try:
            yield
        finally:
            for warning in caught:
                if issubclass(warning.category, UserWarning):
                    print(f"landlab-debris: warning: {warning.message}", file=sys.stderr)
                else:
                    warnings.warn_explicit(warning.message, warning.category,
                                           warning.filename, warning.lineno)


def _ensemble_command(args):
    """``ensemble`` and ``calibrate``: the exit status."""
    from .case import CaseError, load_case
    from .case_ensemble import calibrate_case, ensemble_case

    stream = None if args.quiet else sys.stdout
    if args.scheduler is not None and args.workers is not None:
        print("landlab-debris: error: --workers: only without --scheduler", file=sys.stderr)
        return 2
    try:
        case = _load_quietly(load_case, args, stream)
        if args.command == "ensemble":
            ensemble_case(case, members=args.members, seed=args.seed,
                          scheduler=args.scheduler, workers=args.workers, fresh=args.fresh,
                          stream=stream)
        else:
            calibrate_case(case, observed=args.observed, scheduler=args.scheduler,
                           workers=args.workers, fresh=args.fresh, stream=stream)
    except CaseError as error:
        print(f"landlab-debris: error: {args.case}: {error}", file=sys.stderr)
        return 2
    except (OSError, TimeoutError) as error:
        if args.scheduler is None:
            raise
        print(f"landlab-debris: error: --scheduler {args.scheduler}: {error}",
              file=sys.stderr)
        return 2
    return 0


def _load_quietly(load_case, args, stream):
    """``load_case``; its warning that no CRS is known as one line on ``stream`` (if any)."""
    import warnings

    from .case import NoCRSWarning

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", NoCRSWarning)
        case = load_case(args.case, output=args.output)
    for warning in caught:
        if issubclass(warning.category, NoCRSWarning):
            if stream is not None:
                print(f"Warning: {warning.message}", file=stream, flush=True)
        else:  # not ours to word: as Python would have shown it
            warnings.warn_explicit(warning.message, warning.category, warning.filename,
                                   warning.lineno)
    return case


def _parser():
    from .._version import __version__

    parser = argparse.ArgumentParser(
        prog="landlab-debris",
        description="Debris-flow runout with depth-integrated particles (Landlab component).",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")
    case = commands.add_parser(
        "run",
        help="run a case file (TOML): your DEM, inputs, parameters and outputs",
        description="Run the case described by a TOML file and write a NetCDF time series, "
                    "peak rasters in the DEM's format, maps and a summary. See "
                    "docs/parameters.md and examples/ for the keys.",
    )
    case.add_argument("case", metavar="CASE.toml", help="the case file")
    case.add_argument("--output", "-o", default=None, metavar="DIR",
                      help="output folder (default: output.folder of the case, else "
                           "<case>_output beside it)")
    case.add_argument("--quiet", "-q", action="store_true",
                      help="print nothing and show no progress bar")
    for name, text in (
            ("ensemble", "run an ensemble of a case file ([ensemble]) on a Dask cluster; "
                         "write probability maps"),
            ("calibrate", "search the parameters ([calibration]) that match an observed "
                          "DEM of difference")):
        sub = commands.add_parser(name, help=text, description=f"{text[0].upper()}"
                                  f"{text[1:]}. See docs/ensemble.md.")
        sub.add_argument("case", metavar="CASE.toml", help="the case file")
        if name == "ensemble":
            sub.add_argument("--members", "-n", type=_count, default=None, metavar="N",
                             help="number of members (default: ensemble.members)")
            sub.add_argument("--seed", type=_count0, default=None, metavar="S",
                             help="seed of the members (default: ensemble.seed)")
        else:
            sub.add_argument("--observed", default=None, metavar="DOD",
                             help="the observed DEM of difference, a raster on the DEM's "
                                  "pixels (default: calibration.observed)")
        sub.add_argument("--scheduler", default=None, metavar="ADDRESS",
                         help="address of a running Dask scheduler (default: a LocalCluster "
                              "on this machine)")
        sub.add_argument("--workers", type=_count, default=None, metavar="N",
                         help="workers of the LocalCluster (default: one per core)")
        sub.add_argument("--output", "-o", default=None, metavar="DIR",
                         help="output folder (default: that of the case)")
        sub.add_argument("--fresh", action="store_true",
                         help="run every member again instead of resuming from the files "
                              "of an earlier call")
        sub.add_argument("--quiet", "-q", action="store_true", help="print nothing")
    run = commands.add_parser(
        "demo",
        help="rain on a synthetic catchment (the two-step method); write two_step.png",
        description="The two-step method on a synthetic catchment: the loose deposit of "
                    "the valley, then rain that turns into a debris flow; writes "
                    "two_step.png and two_step.json and prints the figures beside the "
                    "Zhouqu event's. With --landslide: release a landslide in a synthetic "
                    "valley and write runout.png and runout.nc.",
    )
    run.add_argument("--output", "-o", default="debris_flow_demo", metavar="DIR",
                     help="output folder (default: %(default)s)")
    run.add_argument("--landslide", action="store_true",
                     help="the landslide demonstration instead (no rain, no mixing)")
    run.add_argument("--duration", type=_positive, default=None, metavar="S",
                     help="simulated time in seconds: of the rain (default: "
                          f"{RAIN_DEMO['duration']:g}), or with --landslide of the run "
                          "(default: 300)")
    run.add_argument("--interval", type=_positive, default=None, metavar="S",
                     help="time between records in seconds (default: "
                          f"{RAIN_DEMO['interval']:g}; 5 with --landslide)")
    run.add_argument("--rain", type=_positive, default=RAIN_DEMO["rain"], metavar="MM",
                     help="rainfall intensity in mm/hr (default: %(default)g)")
    run.add_argument("--particle-height", type=_positive, default=None, metavar="H",
                     help="nominal particle height in m; smaller means more particles "
                          f"(default: {DEMO['flow']['particle_height']:g} with --landslide, "
                          "else the component's)")
    run.add_argument("--quiet", "-q", action="store_true",
                     help="print nothing and show no progress bar")
    return parser


def main(argv=None):
    """Entry point of the ``landlab-debris`` command; returns the exit status."""
    parser = _parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help(sys.stderr)
        return 2
    if args.command == "run":
        from .case import CaseError, load_case, run_case

        try:  # run_case prints the warnings (no CRS) in the run's output
            case = _load_quietly(load_case, args, None)
        except CaseError as error:
            print(f"landlab-debris: error: {args.case}: {error}", file=sys.stderr)
            return 2
        with _warnings_as_lines():
            run_case(case, progress=False if args.quiet else None,
                     stream=None if args.quiet else sys.stdout)
        return 0
    if args.command in ("ensemble", "calibrate"):
        with _warnings_as_lines():
            return _ensemble_command(args)
    if args.command == "demo" and args.landslide:
        duration = 300.0 if args.duration is None else args.duration
        interval = 5.0 if args.interval is None else args.interval
        demo(args.output, duration=duration, interval=min(interval, duration),
             particle_height=args.particle_height,
             progress=False if args.quiet else None,
             stream=None if args.quiet else sys.stdout)
    elif args.command == "demo":
        duration = RAIN_DEMO["duration"] if args.duration is None else args.duration
        interval = RAIN_DEMO["interval"] if args.interval is None else args.interval
        rain_demo(args.output, duration=duration, interval=min(interval, duration),
                  rain=args.rain, particle_height=args.particle_height,
                  stream=None if args.quiet else sys.stdout)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
