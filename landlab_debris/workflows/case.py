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
import math
import time
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .schema import (  # noqa: F401  (CaseError, NoCRSWarning, SCHEMA and RASTER_NAMES: the API)
    CORE_SOURCES,
    DEFAULT_INTERVAL,
    FIELD_KEYS,
    NODATA_DEFAULTS,
    RASTER_NAMES,
    SCHEMA,
    CaseError,
    NoCRSWarning,
    check_document,
    is_raster_keyword,
    json_safe,
    resolve_path,
)
from ..component import keyword_defaults
from .casefile import check_ensemble_tables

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


def _raster_spec(key, value):
    """A raster key's value as ``{"path", "nodata", "kind"}``, or a number as it is."""
    if isinstance(value, str):
        return {"path": value, "nodata": NODATA_DEFAULTS.get(key, "error"), "kind": "value"}
    return value


def _node_values(key, value, dem, base, grid):
    """A number or a raster as one value per node, and the nodes its NODATA makes walls.

    A number fills every node (the core nodes only for a release or water).
    A raster's NODATA pixels where the DEM has data follow its ``nodata``
    rule: ``"zero"``, ``"wall"`` (closed nodes) or ``"error"``. A NaN the
    raster does not declare NODATA stays NaN, for the component to refuse.
    Values at the DEM's own NODATA nodes are 0 except for a release or water,
    kept so that the component refuses material put there.
    """
    from landlab import NodeStatus

    from ..io.rasters import read_raster, values_at_nodes

    closed = grid.status_at_node == NodeStatus.CLOSED
    walls = np.zeros(grid.number_of_nodes, dtype=bool)
    spec = _raster_spec(key, value)
    if not isinstance(spec, dict):
        values = np.zeros(grid.number_of_nodes)
        values[grid.core_nodes if key in CORE_SOURCES else ~closed] = float(spec)
        return values, walls
    path = resolve_path(base, spec["path"])
    try:
        raster = read_raster(path)
        values = values_at_nodes(raster, dem)
    except (FileNotFoundError, ValueError) as error:
        raise CaseError(key, str(error)) from None
    missing = raster.missing.ravel()
    if spec["kind"] == "negative_change":  # the lowering; a rise is no thickness
        values = np.clip(-values, 0.0, None) + 0.0  # (NaN stays NaN; + 0.0: no -0.0)
    if raster.crs is not None and dem.crs is not None and not _same_crs(raster.crs, dem.crs):
        raise CaseError(key, f"{path.name}: its CRS differs from the DEM's")
    inside = missing & ~closed
    if np.any(inside):
        if spec["nodata"] == "error":
            first = int(np.flatnonzero(inside)[0])
            raise CaseError(key, f"{path.name}: NODATA at {int(inside.sum())} node(s) where "
                                 f"the DEM has data (first node {first}); say what it means "
                                 f"with {key} = {{ path = ..., nodata = \"zero\" or "
                                 f"\"wall\" }}")
        walls = inside if spec["nodata"] == "wall" else walls
    values[missing] = 0.0
    if key not in CORE_SOURCES:
        values[closed] = 0.0  # never read there
    return values, walls


def _same_crs(a, b):
    from pyproj import CRS

    return CRS.from_wkt(a.to_wkt()).equals(CRS.from_wkt(b.to_wkt()), ignore_axis_order=True)


def _is_number(text):
    try:
        float(text)
    except ValueError:
        return False
    return True


def _raster_name(tables, key):
    """The file name of a key's raster, or None for a number."""
    table, _, name = key.partition(".")
    value = tables.get(table, {}).get(name)
    if key == "dem.path":
        return Path(value).name
    if table == "flow" and not is_raster_keyword(name, keyword_defaults()):
        return None  # a choice such as pressure_model = "sph", not a raster
    spec = _raster_spec(key, value)
    return Path(spec["path"]).name if isinstance(spec, dict) else None


def _component_error(error, tables, defaults):
    """What the component refused, as a CaseError on the key (and raster) that set it."""
    from ..grid.validate import BadNodes

    message = str(error).splitlines()[0] if str(error) else type(error).__name__
    name, _, rest = message.partition(": ")
    key = FIELD_KEYS.get(name, f"flow.{name}" if name in defaults else "flow")
    if not rest or key == "flow":
        return CaseError(key, message)
    raster = _raster_name(tables, key)
    if raster is not None:
        rest = f"{raster}: {rest}"
    if isinstance(error, BadNodes) and "node(s)" not in rest:
        rest = f"{rest}; {error.nodes.size} node(s) in all"
    if name == "topographic__elevation":
        rest += "; declare them NODATA to make them walls"
    return CaseError(key, rest)


def _case_crs(tables, dem):
    """The CRS of the case (the DEM's, or dem.crs), checked to be in metres; or None."""
    from pyproj import CRS as ProjCRS

    from ..io.rasters import metric_crs

    try:
        own = metric_crs(dem.crs, dem.path.name)
    except ValueError as error:
        raise CaseError("dem.path", str(error)) from None
    given = tables["dem"]["crs"]
    if given is None:
        return own
    try:
        crs = metric_crs(given, f"dem.crs = {given!r}")
    except ValueError as error:
        raise CaseError("dem.crs", str(error).partition(": ")[2]) from None
    if own is not None and not _same_crs(own, crs):
        raise CaseError("dem.crs", f"{given} differs from the CRS of {dem.path.name} "
                                   f"({ProjCRS.from_wkt(own.to_wkt()).name})")
    return crs


def _rain_schedule(tables, base, intensity):
    """The rain's changes as ``[(time s, intensity), ...]``, or None for a steady rain.

    ``rain.duration``: the intensity (a number or a raster) until then, then
    none. ``rain.hyetograph``: each row's intensity (mm/hr, the same on every
    node) from its time to the next row's; none before the first row; the last
    row's holds to the end of the run (end with a 0 to stop it).
    """
    rain = tables["rain"]
    if rain["duration"] is not None:
        return [(0.0, intensity), (rain["duration"], 0.0)]
    rows = rain["hyetograph"]
    if rows is None:
        return None
    if isinstance(rows, str):
        path = resolve_path(base, rows)
        try:
            with open(path) as stream:
                lines = [line.strip() for line in stream if line.strip()]
            if lines and not _is_number(lines[0].replace(",", " ").split()[0]):
                lines = lines[1:]  # a header
            rows = [[float(v) for v in line.replace(",", " ").split()] for line in lines]
        except FileNotFoundError:
            raise CaseError("rain.hyetograph", f"no such file: {path}") from None
        except ValueError as error:
            raise CaseError("rain.hyetograph", f"{path.name}: not rows of two numbers "
                                               f"({error})") from None
        if not rows or any(len(row) != 2 or not all(map(math.isfinite, row)) or min(row) < 0
                           for row in rows):
            raise CaseError("rain.hyetograph", f"{path.name}: expected rows of time, mm/hr "
                                               f"(two finite numbers >= 0)")
    scale = 60.0 if rain["time_unit"] == "min" else 1.0
    times = [row[0] * scale for row in rows]
    if any(b <= a for a, b in zip(times, times[1:])):
        raise CaseError("rain.hyetograph", "the times must increase from row to row")
    return [(0.0, 0.0)] * (times[0] > 0.0) + [(t, row[1]) for t, row in zip(times, rows)]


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
    import dataclasses
    import warnings

    from landlab import NodeStatus

    from ..component import DebrisFlowParticles
    from ..io.rasters import grid_from_dem, read_raster

    started = time.perf_counter()
    path = Path(path)
    try:
        with open(path, "rb") as stream:
            document = tomllib.load(stream)
    except FileNotFoundError:
        raise CaseError("case", f"no such file: {path}") from None
    except tomllib.TOMLDecodeError as error:
        raise CaseError("case", f"not valid TOML: {error}") from None
    tables = check_document(document)
    check_ensemble_tables(tables, document)
    base = path.parent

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
    crs = _case_crs(tables, dem)
    dem = dataclasses.replace(dem, crs=crs)
    crs_warning = None
    if crs is None:
        crs_warning = (f"{dem.path.name} has no CRS (no GeoTIFF tags, no .prj beside it, no "
                       f"dem.crs in the case): the outputs carry none")
        warnings.warn(crs_warning, NoCRSWarning, stacklevel=2)

    keys = {"soil.depth": tables["soil"]["depth"],
            "release.thickness": tables["release"]["thickness"],
            "water.depth": tables["water"]["depth"],
            **{f"rain.{key}": tables["rain"][key]
               for key in ("intensity", "runoff_coefficient", "cumulative")}}
    defaults = keyword_defaults()
    for key in ("rainfall_intensity", "runoff_coefficient"):
        if key in tables["flow"]:
            raise CaseError(f"flow.{key}", f"set it in [rain], not in [flow]")
    for key, value in tables["flow"].items():
        if isinstance(value, (str, dict)) and is_raster_keyword(key, defaults):
            keys[f"flow.{key}"] = value
    values, walls = {}, np.zeros(grid.number_of_nodes, dtype=bool)
    for key, value in keys.items():
        values[key], wall = _node_values(key, value, dem, base, grid)
        walls |= wall
    if np.any(walls):  # a raster's NODATA read as walls: closed, and nothing on them
        grid.status_at_node[walls] = NodeStatus.CLOSED
        for key in values:
            values[key][walls] = 0.0

    grid.add_field("soil__depth", values["soil.depth"], at="node")
    grid.add_field("debris_flow__release_thickness", values["release.thickness"], at="node")
    grid.add_field("surface_water__depth", values["water.depth"], at="node")
    schedule = _rain_schedule(tables, base, values["rain.intensity"])
    keywords = {"rainfall_intensity": (values["rain.intensity"] if schedule is None
                                       else schedule[0][1]),
                "runoff_coefficient": values["rain.runoff_coefficient"]}
    for key, value in tables["flow"].items():
        keywords[key] = values.get(f"flow.{key}", value)
    try:  # the component's own checks: the case refuses what the API refuses
        flow = DebrisFlowParticles(grid, **keywords)
    except (TypeError, ValueError) as error:
        raise _component_error(error, tables, defaults) from None
    cumulative = values["rain.cumulative"]
    cumulative = cumulative if np.any(cumulative > 0.0) else None
    if cumulative is not None:
        try:
            flow.add_rainfall(cumulative)
        except ValueError as error:
            raise CaseError("rain.cumulative", str(error).partition(": ")[2]) from None

    if output is None:
        folder = tables["output"]["folder"]
        output = resolve_path(base, folder) if folder else base / f"{path.stem}_output"
    output = Path(output)
    if output.exists() and not output.is_dir():
        raise CaseError("output.folder", f"exists and is not a folder: {output}")
    release = grid.at_node["debris_flow__release_thickness"]
    source = release > 0.0
    released = float(release.sum() * grid.dx * grid.dy)
    return Case(path=path, tables=tables, dem=dem, grid=grid, flow=flow, source=source,
                released=released, output=output, keywords=keywords,
                cumulative_rain=cumulative, rain_schedule=schedule, crs_warning=crs_warning,
                started=started)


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
    from ..io.rasters import write_raster
    from ..io.netcdf import run_and_record, write_netcdf
    from ..io.summary import event_summary, format_summary, front_distance

    def say(text=""):
        if stream is not None:
            print(text, file=stream, flush=True)

    start = time.perf_counter()
    run = case.tables["run"]
    out = case.tables["output"]
    grid, flow = case.grid, case.flow
    duration = run["max_time"] if run["until_rest"] else run["duration"]
    interval = min(run["interval"] or DEFAULT_INTERVAL, duration)
    say(f"{case.path.name}: {grid.shape[0]} x {grid.shape[1]} nodes at {grid.dx:g} m; "
        f"{case.released:,.0f} m3 released on {int(case.source.sum())} nodes.")
    if case.crs_warning is not None:
        say(f"Warning: {case.crs_warning}")
    dataset = run_and_record(flow, duration, interval, progress=progress,
                             until_rest=run["until_rest"], speed=run["rest_speed"],
                             crs=case.dem.crs, reference_time=run["reference_time"],
                             rain=case.rain_schedule)
    simulation_wall = time.perf_counter() - start
    scheduled = any(np.any(np.asarray(value) > 0.0) for _, value in case.rain_schedule or [])
    rained = bool(np.any(np.asarray(flow.rainfall_intensity) > 0.0) or scheduled
                  or case.cumulative_rain is not None)
    summary = event_summary(flow, case.source, case.released, out["runout_depth"],
                            dataset=dataset, rain=rained)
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
            import warnings

            warnings.warn(f"{case.path.name}: {summary[key]}", UserWarning, stacklevel=2)

    folder = case.output
    folder.mkdir(parents=True, exist_ok=True)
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
    # the whole command but the two summary files: reading, running, writing
    summary["wall_time"] = time.perf_counter() - case.started
    text = format_summary(summary)
    (folder / "summary.txt").write_text(f"{case.path.name}\n{text}\n")
    files.append(folder / "summary.txt")
    record = dict(summary, case=str(case.path.name), files=[f.name for f in files]
                  + ["summary.json"])
    (folder / "summary.json").write_text(json.dumps(json_safe(record), indent=2) + "\n")
    files.append(folder / "summary.json")
    for path in files:
        say(f"Wrote {path}")
    say("Summary")
    say(text)
    summary["files"] = files
    return summary
