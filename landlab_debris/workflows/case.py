"""Case files: a run described in TOML, checked whole before anything is written.

A case file names a DEM and the inputs of a run, the component's parameters,
how long to run and what to write::

    [dem]
    path = "dem.asc"            # ESRI ASCII or GeoTIFF
    edges = "open"              # the DEM's outer edge: "open" (outlets) or "closed" (walls)
    nodata = "wall"             # NODATA pixels: "wall" (closed nodes) or "error"
    crs = "EPSG:32610"          # optional: when the files carry none (metres only)

    [soil]
    depth = 2.0                 # m: a number, or a raster of the DEM's pixels

    [release]
    thickness = "release.tif"   # m of soil that fails at t = 0 (<= soil depth); default 0
    # or a table: { path = "dod.tif", kind = "negative_change", nodata = "zero" }

    [water]
    depth = 0.0                 # m of surface water at t = 0; default 0

    [rain]
    intensity = 97.0            # mm/hr through the run (number or raster); default 0
    duration = 1800.0           # optional: s of rain at that intensity, then none
    runoff_coefficient = 1.0    # fraction that runs off (number or raster); default 1
    cumulative = 0.0            # mm fallen at once at t = 0 (number or raster); default 0
    # or, instead of intensity: hyetograph = [[0, 10.0], [10, 45.0], [25, 0.0]]
    # (rows of time, mm/hr; or a CSV file) with time_unit = "min" (default "s")

    [flow]                      # keywords of DebrisFlowParticles (docs/parameters.md)
    manning_n = 0.1             # number, or a raster for the per-node parameters
    critical_slope = 0.15

    [run]
    duration = 300.0            # s; or until_rest = true with max_time
    interval = 5.0              # s between snapshots of the NetCDF time series (default 5)
    reference_time = "2021-12-01T06:00:00"   # optional: time zero, for CF dates

    [output]
    folder = "out"              # relative to the case file; default: <case>_output

Paths are relative to the case file. Every table but ``[dem]`` and
``[soil]`` is optional, and so is every key but ``dem.path`` and
``soil.depth``. :func:`load_case` checks the whole file, reads every raster
and builds the grid and the component; any problem raises :class:`CaseError`,
whose message is one line that starts with the key (``flow.manning_n: ...``).
Nothing is written until :func:`run_case`.

A raster key takes a path, or a table ``{ path, nodata, kind }``: ``nodata``
says what its NODATA pixels mean where the DEM has data (``"zero"``,
``"error"`` or ``"wall"``; :data:`NODATA_DEFAULTS`), ``kind`` whether it
holds the value or is a DEM of difference whose lowering is the value
(:data:`RASTER_KINDS`). The grid goes to the component as the rasters make
it: what :class:`~landlab_debris.DebrisFlowParticles` refuses (a release on
the DEM's edge or in its NODATA, a NaN in the DEM not declared NODATA, a
release thicker than the soil) the case refuses, naming the key, the raster,
the first node and the node count. The CRS is the DEM's (GeoTIFF tags or a
``.prj``) or ``dem.crs``, in metres or refused; a warning says when there is
none. docs/case_file.md has the rules.

Rain (``[rain]``) is the component's ``rainfall_intensity`` and
``runoff_coefficient``, and ``cumulative`` is a cumulative-rainfall start
(:meth:`~landlab_debris.DebrisFlowParticles.add_rainfall`); the depth rain
gathers before it becomes particles is ``flow.rain_particle_depth``.
``rain.duration`` or ``rain.hyetograph`` make it a schedule, applied by
setting ``rainfall_intensity`` between calls of ``run_one_step`` at its times.
"""

import json
import time
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .schema import (  # noqa: F401  (CaseError, NoCRSWarning, SCHEMA and RASTER_NAMES: the API)
    DEFAULT_INTERVAL,
    RASTER_NAMES,
    SCHEMA,
    CaseError,
    NoCRSWarning,
    check_document,
    is_raster_keyword,
    json_safe,
    resolve_path,
)
from ..component.debris_flow_particles import keyword_defaults
from .case_inputs import case_crs, component_error, node_values, rain_schedule
from .case_ensemble import check_ensemble_tables

__all__ = ["CaseError", "NoCRSWarning", "Case", "load_case", "run_case", "SCHEMA",
           "RASTER_NAMES"]


@dataclass
class Case:
    """A checked case: its tables, the grid and the component, ready to run.

    Attributes
    ----------
    path : pathlib.Path
        The case file.
    tables : dict
        Every table with its defaults filled in.
    dem : landlab_debris.io.rasters.GeoRaster
        The DEM (the template of the rasters written).
    grid : RasterModelGrid
        With ``topographic__elevation``, ``soil__depth``,
        ``debris_flow__release_thickness`` and ``surface_water__depth``.
    flow : DebrisFlowParticles
        The component, built with the ``[flow]`` parameters.
    source : ndarray of bool
        The released nodes.
    released : float
        The released volume (m3).
    output : pathlib.Path
        The folder the outputs go to (not yet made).
    keywords : dict
        The keywords the component was built with (rain included).
    cumulative_rain : ndarray or None
        ``rain.cumulative`` per node (mm), where any is given.
    rain_schedule : list or None
        ``[(time s, intensity), ...]``: the rain's changes from
        ``rain.duration`` or ``rain.hyetograph``, set between the calls of
        ``run_one_step``; None for a steady rain.
    crs_warning : str or None
        Why the outputs carry no CRS, when none is known.
    started : float
        ``time.perf_counter()`` when :func:`load_case` began, so that the
        wall time of the summary counts reading the case too.
    """

    path: Path
    tables: dict
    dem: object
    grid: object
    flow: object
    source: np.ndarray
    released: float
    output: Path
    keywords: dict = field(default_factory=dict)
    cumulative_rain: object = None
    written: list = field(default_factory=list)
    rain_schedule: object = None
    crs_warning: object = None
    started: float = field(default_factory=time.perf_counter)


def load_case(path, output=None):
    """Read and check a case file; build its grid and component.

    Parameters
    ----------
    path : str or path-like
        The TOML case file.
    output : str or path-like, optional
        Output folder, instead of the file's ``output.folder``.

    Returns
    -------
    Case

    Raises
    ------
    CaseError
        On the first problem found: a TOML syntax error, an unknown table or
        key, a missing key, a missing or unreadable raster, a raster whose
        shape or pixels differ from the DEM's, NODATA a raster's ``nodata``
        rule refuses, a CRS not in metres, a bad value, and whatever the
        component (:class:`~landlab_debris.DebrisFlowParticles`) refuses: a
        release or water on the DEM's edge or in its NODATA, a NaN in the DEM
        that is not declared NODATA, a release thicker than the soil. Nothing
        has been written.

    Warns
    -----
    NoCRSWarning
        A UserWarning, when no CRS is known (no GeoTIFF tags, no ``.prj``, no ``dem.crs``).
    """
    started = time.perf_counter()
    path = Path(path)
    base = path.parent
    tables = _read_tables(path)
    dem, grid, crs_warning = _read_dem(tables, base)
    values = _read_node_values(tables, dem, base, grid)
    grid.add_field("soil__depth", values["soil.depth"], at="node")
    grid.add_field("debris_flow__release_thickness", values["release.thickness"], at="node")
    grid.add_field("surface_water__depth", values["water.depth"], at="node")
    flow, keywords, schedule, cumulative = _build_component(tables, base, grid, values)
    output = _output_folder(tables, path, output)
    release = grid.at_node["debris_flow__release_thickness"]
    source = release > 0.0
    released = float(release.sum() * grid.dx * grid.dy)
    return Case(path=path, tables=tables, dem=dem, grid=grid, flow=flow, source=source,
                released=released, output=output, keywords=keywords,
                cumulative_rain=cumulative, rain_schedule=schedule, crs_warning=crs_warning,
                started=started)


def _read_tables(path):
    """The case file's tables, checked, with their defaults filled in."""
    try:
        with open(path, "rb") as stream:
            document = tomllib.load(stream)
    except FileNotFoundError:
        raise CaseError("case", f"no such file: {path}") from None
    except tomllib.TOMLDecodeError as error:
        raise CaseError("case", f"not valid TOML: {error}") from None
    tables = check_document(document)
    check_ensemble_tables(tables, document)
    return tables


def _read_dem(tables, base):
    """The DEM (with the case's CRS), its grid, and the warning when no CRS is known."""
    import dataclasses
    import warnings

    from ..io.rasters import grid_from_dem, read_raster

    try:
        dem = read_raster(resolve_path(base, tables["dem"]["path"]))
        grid = grid_from_dem(dem, edges=tables["dem"]["edges"])
    except (FileNotFoundError, ValueError) as error:
        raise CaseError("dem.path", str(error)) from None
    holes = dem.missing.ravel()
    if tables["dem"]["nodata"] == "error" and np.any(holes):
        raise CaseError("dem.path", f"{dem.path.name}: NODATA at {int(holes.sum())} node(s) "
                                    f"(first node {int(np.flatnonzero(holes)[0])}) and "
                                    f"dem.nodata = \"error\"")
    crs = case_crs(tables, dem)
    dem = dataclasses.replace(dem, crs=crs)
    crs_warning = None
    if crs is None:
        crs_warning = (f"{dem.path.name} has no CRS (no GeoTIFF tags, no .prj beside it, no "
                       f"dem.crs in the case): the outputs carry none")
        # stacklevel 3: the warning points at the caller of load_case
        warnings.warn(crs_warning, NoCRSWarning, stacklevel=3)
    return dem, grid, crs_warning


def _read_node_values(tables, dem, base, grid):
    """Every number or raster of the case as one value per node, keyed ``table.key``.

    The nodes that a raster's NODATA makes walls are closed on the grid, and
    every value there is 0.
    """
    from landlab import NodeStatus

    keys = {"soil.depth": tables["soil"]["depth"],
            "release.thickness": tables["release"]["thickness"],
            "water.depth": tables["water"]["depth"],
            **{f"rain.{key}": tables["rain"][key]
               for key in ("intensity", "runoff_coefficient", "cumulative")}}
    defaults = keyword_defaults()
    for key in ("rainfall_intensity", "runoff_coefficient"):
        if key in tables["flow"]:
            raise CaseError(f"flow.{key}", "set it in [rain], not in [flow]")
    for key, value in tables["flow"].items():
        if isinstance(value, (str, dict)) and is_raster_keyword(key, defaults):
            keys[f"flow.{key}"] = value
    values, walls = {}, np.zeros(grid.number_of_nodes, dtype=bool)
    for key, value in keys.items():
        values[key], wall = node_values(key, value, dem, base, grid)
        walls |= wall
    if np.any(walls):  # a raster's NODATA read as walls: closed, and nothing on them
        grid.status_at_node[walls] = NodeStatus.CLOSED
        for key in values:
            values[key][walls] = 0.0
    return values


def _build_component(tables, base, grid, values):
    """The component of the case, its keywords, the rain schedule and the cumulative rain."""
    from ..component.debris_flow_particles import DebrisFlowParticles

    schedule = rain_schedule(tables, base, values["rain.intensity"])
    keywords = {"rainfall_intensity": (values["rain.intensity"] if schedule is None
                                       else schedule[0][1]),
                "runoff_coefficient": values["rain.runoff_coefficient"]}
    for key, value in tables["flow"].items():
        keywords[key] = values.get(f"flow.{key}", value)
    try:  # the component's own checks: the case refuses what the API refuses
        flow = DebrisFlowParticles(grid, **keywords)
    except (TypeError, ValueError) as error:
        raise component_error(error, tables, keyword_defaults()) from None
    cumulative = values["rain.cumulative"]
    cumulative = cumulative if np.any(cumulative > 0.0) else None
    if cumulative is not None:
        try:
            flow.add_rainfall(cumulative)
        except ValueError as error:
            raise CaseError("rain.cumulative", str(error).partition(": ")[2]) from None
    return flow, keywords, schedule, cumulative


def _output_folder(tables, path, output):
    """The folder the outputs go to: ``output``, else ``output.folder``, else ``<case>_output``."""
    if output is None:
        folder = tables["output"]["folder"]
        output = resolve_path(path.parent, folder) if folder else (
            path.parent / f"{path.stem}_output")
    output = Path(output)
    if output.exists() and not output.is_dir():
        raise CaseError("output.folder", f"exists and is not a folder: {output}")
    return output


def run_case(case, progress=None, stream=None):
    """Run a checked case and write its outputs.

    Writes into ``case.output`` (made if missing): ``run.nc`` (the NetCDF
    time series, CF-1.8, with the DEM's CRS), the peak rasters of
    :data:`RASTER_NAMES` in the DEM's format, CRS and transform,
    ``runout.png`` and ``hazard.png`` (maps), ``timeseries.png`` (volumes and
    front against time), ``animation.gif`` if asked, and ``summary.txt`` and
    ``summary.json``.

    Parameters
    ----------
    case : Case
        From :func:`load_case`.
    progress : bool, optional
        Show a progress bar (default: when stderr is a terminal).
    stream : file-like, optional
        Where to print what is written and the summary.

    Returns
    -------
    dict
        The summary (:func:`landlab_debris.io.summary.event_summary`) with the
        paths written under ``"files"``.
    """
    from ..io.summary import format_summary

    def say(text=""):
        if stream is not None:
            print(text, file=stream, flush=True)

    grid = case.grid
    say(f"{case.path.name}: {grid.shape[0]} x {grid.shape[1]} nodes at {grid.dx:g} m; "
        f"{case.released:,.0f} m3 released on {int(case.source.sum())} nodes.")
    if case.crs_warning is not None:
        say(f"Warning: {case.crs_warning}")
    dataset, summary, rained = _run_and_summarize(case, progress)
    case.output.mkdir(parents=True, exist_ok=True)
    files = _write_maps_and_series(case, dataset, summary, rained)
    # the whole command but the two summary files: reading, running, writing
    summary["wall_time"] = time.perf_counter() - case.started
    text = format_summary(summary)
    files += _write_summary_files(case, summary, text, files)
    for path in files:
        say(f"Wrote {path}")
    say("Summary")
    say(text)
    summary["files"] = files
    return summary


def _run_and_summarize(case, progress):
    """Run the case, recording it; its summary (warnings said), and whether rain fell."""
    import warnings

    from ..io.netcdf import run_and_record
    from ..io.summary import event_summary

    start = time.perf_counter()
    run = case.tables["run"]
    flow = case.flow
    duration = run["max_time"] if run["until_rest"] else run["duration"]
    interval = min(run["interval"] or DEFAULT_INTERVAL, duration)
    dataset = run_and_record(flow, duration, interval, progress=progress,
                             until_rest=run["until_rest"], speed=run["rest_speed"],
                             crs=case.dem.crs, reference_time=run["reference_time"],
                             rain=case.rain_schedule)
    simulation_wall = time.perf_counter() - start
    scheduled = any(np.any(np.asarray(value) > 0.0) for _, value in case.rain_schedule or [])
    rained = bool(np.any(np.asarray(flow.rainfall_intensity) > 0.0) or scheduled
                  or case.cumulative_rain is not None)
    summary = event_summary(flow, case.source, case.released,
                            case.tables["output"]["runout_depth"], dataset=dataset, rain=rained)
    summary["simulation_wall_time"] = simulation_wall
    if run["until_rest"]:
        summary["at_rest"] = bool(flow.at_rest(run["rest_speed"]))
        if not summary["at_rest"]:
            summary["rest_warning"] = (
                f"the flow was still moving at max_time = {duration:g} s "
                f"({flow.moving_volume:,.0f} m3 in {flow.number_of_particles} particles): "
                "raise run.max_time, or give run.rest_speed")
    for key in ("short_runout_warning", "rest_warning"):
        if summary.get(key):
            # stacklevel 3: the warning points at the caller of run_case
            warnings.warn(f"{case.path.name}: {summary[key]}", UserWarning, stacklevel=3)
    return dataset, summary, rained


def _write_maps_and_series(case, dataset, summary, rained):
    """Write the NetCDF, the peak rasters, the maps and the animation that ``[output]`` asks."""
    from ..io.netcdf import write_netcdf
    from ..io.rasters import write_raster
    from ..io.summary import front_distance

    out = case.tables["output"]
    grid, folder = case.grid, case.output
    files = []
    if out["netcdf"]:
        files.append(write_netcdf(dataset, folder / "run.nc"))
    if out["rasters"]:
        closed = grid.status_at_node == 4
        for stem, name in RASTER_NAMES.items():
            files.append(write_raster(folder / f"{stem}{case.dem.suffix}", grid.at_node[name],
                                      case.dem, closed=closed))
    if out["maps"] or out["animation"]:
        from ..io.plot import animate, plot_maps, plot_runout, plot_time_series

    if out["maps"]:
        plot_runout(grid, folder / "runout.png")
        files.append(folder / "runout.png")
        plot_maps(grid, ["debris_flow__max_speed", "debris_flow__max_momentum_flux",
                         "debris_flow__arrival_time", "debris_flow__net_bed_change"],
                  folder / "hazard.png")
        files.append(folder / "hazard.png")
        slide = "runout_length" in summary
        front = (front_distance(dataset, grid, case.source, out["runout_depth"])
                 if slide else None)
        plot_time_series(dataset, folder / "timeseries.png", front=front,
                         hydrograph=rained)
        files.append(folder / "timeseries.png")
    if out["animation"]:
        files.append(animate(dataset, folder / "animation.gif"))
    return files


def _write_summary_files(case, summary, text, files):
    """Write ``summary.txt`` and ``summary.json`` (which lists every file written)."""
    folder = case.output
    (folder / "summary.txt").write_text(f"{case.path.name}\n{text}\n")
    record = dict(summary, case=str(case.path.name), files=[f.name for f in files]
                  + ["summary.txt", "summary.json"])
    (folder / "summary.json").write_text(json.dumps(json_safe(record), indent=2) + "\n")
    return [folder / "summary.txt", folder / "summary.json"]
