"""Case files: a run described in TOML, checked whole before anything is written.

A case file names a DEM and the inputs of a run, the component's parameters,
how long to run and what to write::

    [dem]
    path = "dem.asc"            # ESRI ASCII or GeoTIFF; NODATA pixels become closed nodes
    edges = "open"              # the DEM's outer edge: "open" (outlets) or "closed" (walls)

    [soil]
    depth = 2.0                 # m: a number, or a raster of the DEM's pixels

    [release]
    thickness = "release.tif"   # m of soil that fails at t = 0 (<= soil depth); default 0

    [water]
    depth = 0.0                 # m of surface water at t = 0; default 0

    [rain]
    intensity = 97.0            # mm/hr through the run (number or raster); default 0
    runoff_coefficient = 1.0    # fraction that runs off (number or raster); default 1
    cumulative = 0.0            # mm fallen at once at t = 0 (number or raster); default 0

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

Rain (``[rain]``) is the component's ``rainfall_intensity`` and
``runoff_coefficient``, and ``cumulative`` is a cumulative-rainfall start
(:meth:`~landlab_debris.DebrisFlowParticles.add_rainfall`); the depth rain
gathers before it becomes particles is ``flow.rain_particle_depth``.
"""

import inspect
import json
import math
import time
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["CaseError", "Case", "load_case", "run_case", "SCHEMA", "RASTER_NAMES"]


class CaseError(ValueError):
    """A problem with a case file; ``str(error)`` is one line that names the key."""

    def __init__(self, key, message):
        self.key = key
        super().__init__(f"{key}: {message}")


# -- the schema ------------------------------------------------------------------
# Each table maps its keys to (kind, default); kind is one of "path", "raster"
# (a number or a raster path), "number", "positive", "bool", "choice:a|b",
# "time" (ISO 8601), "text". A new table is one more entry here and one more
# step in load_case.
_REQUIRED = object()

SCHEMA = {
    "dem": {"path": ("path", _REQUIRED), "edges": ("choice:open|closed", "open")},
    "soil": {"depth": ("raster", _REQUIRED)},
    "release": {"thickness": ("raster", 0.0)},
    "water": {"depth": ("raster", 0.0)},
    "rain": {
        "intensity": ("raster", 0.0),
        "runoff_coefficient": ("raster", 1.0),
        "cumulative": ("raster", 0.0),
    },
    "flow": None,  # the component's keywords, read from its signature
    "run": {
        "duration": ("positive", None),
        "until_rest": ("bool", False),
        "max_time": ("positive", None),
        "rest_speed": ("nonnegative", None),
        "interval": ("positive", None),
        "reference_time": ("time", None),
    },
    "output": {
        "folder": ("text", None),
        "netcdf": ("bool", True),
        "rasters": ("bool", True),
        "maps": ("bool", True),
        "animation": ("bool", False),
        "runout_depth": ("positive", 0.1),
    },
    # landlab-debris ensemble (landlab_debris.ensemble.casefile checks the subtables)
    "ensemble": {
        "members": ("count", 100),
        "seed": ("count0", 0),
        "sampling": ("choice:random|latin", "random"),
        "parameters": ("table", None),
        "table": ("path", None),
        "depth_thresholds": ("numbers", [0.1, 0.5, 1.0, 2.0]),
        "speed_thresholds": ("numbers", [0.5, 1.0, 2.0, 5.0]),
        "quantiles": ("numbers", [0.05, 0.5, 0.95]),
        "path": ("points", None),
        "path_width": ("positive", None),
    },
    # landlab-debris calibrate
    "calibration": {
        "observed": ("path", None),
        "parameters": ("table", None),
        "threshold": ("positive", 0.1),
        "tolerance": ("nonnegative", 0.05),
        "weights": ("table", None),
    },
}

#: Time between snapshots (s) when ``run.interval`` is not given.
DEFAULT_INTERVAL = 5.0

#: Tables kept for later versions: refused with a message saying so.
RESERVED = {}

#: Names of the peak rasters written, with the node field each holds.
RASTER_NAMES = {
    "max_flow_depth": "debris_flow__max_flow_depth",
    "max_speed": "debris_flow__max_speed",
    "max_momentum_flux": "debris_flow__max_momentum_flux",
    "arrival_time": "debris_flow__arrival_time",
    "deposit_thickness": "debris_flow__deposit_thickness",
    "erosion_depth": "debris_flow__erosion_depth",
    "net_bed_change": "debris_flow__net_bed_change",
}

_FIELD_KEYS = {
    "topographic__elevation": "dem.path",
    "soil__depth": "soil.depth",
    "debris_flow__release_thickness": "release.thickness",
    "surface_water__depth": "water.depth",
}


def _flow_keywords():
    from .component import DebrisFlowParticles

    parameters = inspect.signature(DebrisFlowParticles.__init__).parameters
    return {name: p.default for name, p in parameters.items()
            if p.kind is inspect.Parameter.KEYWORD_ONLY}


def _type_name(value):
    return {str: "a string", bool: "a boolean", int: "an integer", float: "a number",
            list: "an array", dict: "a table"}.get(type(value), type(value).__name__)


def _check_value(key, kind, value):
    """One value of the schema, checked; returned as used."""
    if kind in ("number", "positive", "nonnegative"):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise CaseError(key, f"expected a number, got {_type_name(value)}")
        value = float(value)
        if not math.isfinite(value):
            raise CaseError(key, f"must be finite, got {value}")
        if kind == "positive" and not value > 0.0:
            raise CaseError(key, f"must be > 0, got {value:g}")
        if kind == "nonnegative" and value < 0.0:
            raise CaseError(key, f"must be >= 0, got {value:g}")
        return value
    if kind == "bool":
        if not isinstance(value, bool):
            raise CaseError(key, f"expected true or false, got {_type_name(value)}")
        return value
    if kind in ("path", "text"):
        if not isinstance(value, str) or not value:
            raise CaseError(key, f"expected a non-empty string, got {_type_name(value)}")
        return value
    if kind == "time":
        import datetime

        if isinstance(value, datetime.datetime):
            return value.isoformat(sep=" ")
        if isinstance(value, str):
            try:
                return datetime.datetime.fromisoformat(value).isoformat(sep=" ")
            except ValueError:
                pass
        raise CaseError(key, f"expected an ISO 8601 date and time, got {value!r}")
    if kind.startswith("choice:"):
        choices = kind.split(":", 1)[1].split("|")
        if value not in choices:
            raise CaseError(key, f"must be one of {', '.join(map(repr, choices))}, "
                                 f"got {value!r}")
        return value
    if kind == "raster":
        if isinstance(value, str) and value:
            return value
        return _check_value(key, "number", value)
    if kind in ("count", "count0"):
        if isinstance(value, bool) or not isinstance(value, int):
            raise CaseError(key, f"expected an integer, got {_type_name(value)}")
        if value < (1 if kind == "count" else 0):
            raise CaseError(key, f"must be >= {1 if kind == 'count' else 0}, got {value}")
        return value
    if kind == "numbers":
        if not isinstance(value, list) or not value:
            raise CaseError(key, f"expected a non-empty array of numbers, got "
                                 f"{_type_name(value)}")
        return [_check_value(f"{key}[{k}]", "nonnegative", v) for k, v in enumerate(value)]
    if kind == "points":
        if isinstance(value, str) and value:  # a file of points, read where it is used
            return value
        if (not isinstance(value, list) or len(value) < 2
                or not all(isinstance(p, list) and len(p) == 2 for p in value)):
            raise CaseError(key, "expected an array of at least two [x, y] points, or the "
                                 "path of a file of them")
        return [[_check_value(f"{key}[{k}]", "number", c) for c in p]
                for k, p in enumerate(value)]
    if kind == "table":
        if not isinstance(value, dict):
            raise CaseError(key, f"expected a table, got {_type_name(value)}")
        return value
    raise AssertionError(kind)  # pragma: no cover


def _check_tables(document):
    """Every table and key known, every value of the right kind; defaults filled in."""
    flow_keys = _flow_keywords()
    tables = {}
    for table in document:
        if table in RESERVED:
            raise CaseError(table, RESERVED[table])
        if table not in SCHEMA:
            raise CaseError(table, f"unknown table (expected one of "
                                   f"{', '.join(SCHEMA)})")
        if not isinstance(document[table], dict):
            raise CaseError(table, f"expected a table, got {_type_name(document[table])}")
    for table, keys in SCHEMA.items():
        given = document.get(table, {})
        if keys is None:  # [flow]
            for key, value in given.items():
                if key not in flow_keys:
                    raise CaseError(f"{table}.{key}", "unknown key (not a parameter of "
                                                      "DebrisFlowParticles)")
                if isinstance(value, (dict, list)):
                    raise CaseError(f"{table}.{key}", f"expected a number, a string or a "
                                                      f"boolean, got {_type_name(value)}")
            tables[table] = dict(given)
            continue
        for key in given:
            if key not in keys:
                raise CaseError(f"{table}.{key}", f"unknown key (expected one of "
                                                  f"{', '.join(keys)})")
        checked = {}
        for key, (kind, default) in keys.items():
            if key in given:
                checked[key] = _check_value(f"{table}.{key}", kind, given[key])
            elif default is _REQUIRED:
                raise CaseError(f"{table}.{key}", "required")
            else:
                checked[key] = default
        tables[table] = checked
    run = tables["run"]
    if run["until_rest"]:
        if run["duration"] is not None:
            raise CaseError("run.duration", "give either duration or until_rest, not both")
        if run["max_time"] is None:
            raise CaseError("run.max_time", "required with until_rest = true")
    else:
        if run["duration"] is None:
            raise CaseError("run.duration", "required (or until_rest = true and max_time)")
        for key in ("max_time", "rest_speed"):
            if run[key] is not None:
                raise CaseError(f"run.{key}", "only with until_rest = true")
    from .ensemble.casefile import check_tables

    check_tables(tables, document)
    return tables


@dataclass
class Case:
    """A checked case: its tables, the grid and the component, ready to run.

    Attributes
    ----------
    path : pathlib.Path
        The case file.
    tables : dict
        Every table with its defaults filled in.
    dem : landlab_debris.georaster.GeoRaster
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
    started: float = field(default_factory=time.perf_counter)


def _resolve(base, value):
    path = Path(value).expanduser()
    return path if path.is_absolute() else base / path


def _node_values(key, value, dem, base, grid):
    """A number or a raster path as one value per node (0 at closed nodes)."""
    from landlab import NodeStatus

    from .georaster import read_raster, values_at_nodes

    if isinstance(value, str):
        try:
            values = values_at_nodes(read_raster(_resolve(base, value)), dem)
        except (FileNotFoundError, ValueError) as error:
            raise CaseError(key, str(error)) from None
    else:
        values = np.full(grid.number_of_nodes, float(value))
    active = grid.status_at_node != NodeStatus.CLOSED
    missing = active & ~np.isfinite(values)
    if np.any(missing):
        raise CaseError(key, f"NODATA at {int(missing.sum())} node(s) where the DEM has data")
    values[~active] = 0.0
    return values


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
        shape or pixels differ from the DEM's, a bad value (including those
        the component refuses). Nothing has been written.
    """
    from .component import DebrisFlowParticles
    from .georaster import grid_from_dem, read_raster

    started = time.perf_counter()
    path = Path(path)
    try:
        with open(path, "rb") as stream:
            document = tomllib.load(stream)
    except FileNotFoundError:
        raise CaseError("case", f"no such file: {path}") from None
    except tomllib.TOMLDecodeError as error:
        raise CaseError("case", f"not valid TOML: {error}") from None
    tables = _check_tables(document)
    base = path.parent

    try:
        dem = read_raster(_resolve(base, tables["dem"]["path"]))
        grid = grid_from_dem(dem, edges=tables["dem"]["edges"])
    except (FileNotFoundError, ValueError) as error:
        raise CaseError("dem.path", str(error)) from None
    grid.add_field("soil__depth",
                   _node_values("soil.depth", tables["soil"]["depth"], dem, base, grid),
                   at="node")
    release = _node_values("release.thickness", tables["release"]["thickness"], dem, base, grid)
    water = _node_values("water.depth", tables["water"]["depth"], dem, base, grid)
    for key, values in (("soil.depth", grid.at_node["soil__depth"]),
                        ("release.thickness", release), ("water.depth", water)):
        if np.any(values < 0.0):
            raise CaseError(key, f"must be >= 0 (min {values.min():g})")
    excess = release > grid.at_node["soil__depth"]
    if np.any(excess):
        raise CaseError("release.thickness", f"exceeds soil.depth at {int(excess.sum())} "
                                             f"node(s)")
    release[grid.boundary_nodes] = 0.0  # only core nodes release
    water[grid.boundary_nodes] = 0.0
    grid.add_field("debris_flow__release_thickness", release, at="node")
    grid.add_field("surface_water__depth", water, at="node")

    rain = {key: _node_values(f"rain.{key}", tables["rain"][key], dem, base, grid)
            for key in ("intensity", "runoff_coefficient", "cumulative")}
    for key, values in rain.items():
        if np.any(values < 0.0):
            raise CaseError(f"rain.{key}", f"must be >= 0 (min {values.min():g})")
    if np.any(rain["runoff_coefficient"] > 1.0):
        raise CaseError("rain.runoff_coefficient", "must be <= 1")
    keywords = {"rainfall_intensity": rain["intensity"],
                "runoff_coefficient": rain["runoff_coefficient"]}
    defaults = _flow_keywords()
    for key in keywords:
        if key in tables["flow"]:
            raise CaseError(f"flow.{key}", f"set it in [rain], not in [flow]")
    for key, value in tables["flow"].items():
        if isinstance(value, str) and not isinstance(defaults[key], str):
            value = _node_values(f"flow.{key}", value, dem, base, grid)
        keywords[key] = value
    try:
        flow = DebrisFlowParticles(grid, **keywords)
    except (TypeError, ValueError) as error:
        message = str(error).splitlines()[0] if str(error) else type(error).__name__
        name, _, rest = message.partition(": ")
        key = _FIELD_KEYS.get(name, f"flow.{name}" if name in defaults else "flow")
        raise CaseError(key, rest if rest and key != "flow" else message) from None
    cumulative = rain["cumulative"] if np.any(rain["cumulative"] > 0.0) else None
    if cumulative is not None:
        flow.add_rainfall(cumulative)

    if output is None:
        folder = tables["output"]["folder"]
        output = _resolve(base, folder) if folder else base / f"{path.stem}_output"
    output = Path(output)
    if output.exists() and not output.is_dir():
        raise CaseError("output.folder", f"exists and is not a folder: {output}")
    source = release > 0.0
    released = float(release.sum() * grid.dx * grid.dy)
    return Case(path=path, tables=tables, dem=dem, grid=grid, flow=flow, source=source,
                released=released, output=output, keywords=keywords,
                cumulative_rain=cumulative, started=started)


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
        The summary (:func:`landlab_debris.summary.event_summary`) with the
        paths written under ``"files"``.
    """
    from .georaster import write_raster
    from .io import run_and_record, write_netcdf
    from .summary import event_summary, format_summary, front_distance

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
    dataset = run_and_record(flow, duration, interval, progress=progress,
                             until_rest=run["until_rest"], speed=run["rest_speed"],
                             crs=case.dem.crs, reference_time=run["reference_time"])
    simulation_wall = time.perf_counter() - start
    rained = bool(np.any(np.asarray(flow.rainfall_intensity) > 0.0)
                  or case.cumulative_rain is not None)
    summary = event_summary(flow, case.source, case.released, out["runout_depth"],
                            dataset=dataset, rain=rained)
    summary["simulation_wall_time"] = simulation_wall
    if summary.get("short_runout_warning"):
        import warnings

        warnings.warn(f"{case.path.name}: {summary['short_runout_warning']}", UserWarning,
                      stacklevel=2)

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
        from .plot import animate, plot_maps, plot_runout, plot_time_series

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
    (folder / "summary.json").write_text(json.dumps(_json_safe(record), indent=2) + "\n")
    files.append(folder / "summary.json")
    for path in files:
        say(f"Wrote {path}")
    say("Summary")
    say(text)
    summary["files"] = files
    return summary


def _json_safe(value):
    """NaN and infinities as null, so that the JSON is standard."""
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_json_safe(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
