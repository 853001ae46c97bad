"""A case file's inputs, read: rasters as node values, the CRS, the rain schedule.

The steps of :func:`landlab_debris.workflows.case.load_case` that read what a
case's keys name: :func:`node_values` turns a number or a raster (with its
``nodata`` rule and ``kind``, :data:`~.schema.NODATA_DEFAULTS` and
:data:`~.schema.RASTER_KINDS`) into one value per node, :func:`case_crs` finds
the case's CRS (in metres or refused), :func:`rain_schedule` reads
``rain.duration`` or ``rain.hyetograph``, and :func:`component_error` names the
key (and raster) of what the component refused. Each problem is a
:class:`~.schema.CaseError` on its key.
"""

import math
from pathlib import Path

import numpy as np

from ..component.debris_flow_particles import keyword_defaults
from .schema import (CORE_SOURCES, FIELD_KEYS, NODATA_DEFAULTS, CaseError, is_raster_keyword,
                     resolve_path)

__all__ = ["raster_spec", "node_values", "same_crs", "raster_name", "component_error",
           "case_crs", "rain_schedule"]


def raster_spec(key, value):
    """A raster key's value as ``{"path", "nodata", "kind"}``, or a number as it is."""
    if isinstance(value, str):
        return {"path": value, "nodata": NODATA_DEFAULTS.get(key, "error"), "kind": "value"}
    return value


def node_values(key, value, dem, base, grid):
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
    spec = raster_spec(key, value)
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
    if raster.crs is not None and dem.crs is not None and not same_crs(raster.crs, dem.crs):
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


def same_crs(a, b):
    """Whether two rasters' CRSs are the same (axis order aside)."""
    from pyproj import CRS

    return CRS.from_wkt(a.to_wkt()).equals(CRS.from_wkt(b.to_wkt()), ignore_axis_order=True)


def _is_number(text):
    try:
        float(text)
    except ValueError:
        return False
    return True


def raster_name(tables, key):
    """The file name of a key's raster, or None for a number."""
    table, _, name = key.partition(".")
    value = tables.get(table, {}).get(name)
    if key == "dem.path":
        return Path(value).name
    if table == "flow" and not is_raster_keyword(name, keyword_defaults()):
        return None  # a choice such as pressure_model = "sph", not a raster
    spec = raster_spec(key, value)
    return Path(spec["path"]).name if isinstance(spec, dict) else None


def component_error(error, tables, defaults):
    """What the component refused, as a CaseError on the key (and raster) that set it."""
    from ..grid.validate import BadNodes

    message = str(error).splitlines()[0] if str(error) else type(error).__name__
    name, _, rest = message.partition(": ")
    key = FIELD_KEYS.get(name, f"flow.{name}" if name in defaults else "flow")
    if not rest or key == "flow":
        return CaseError(key, message)
    raster = raster_name(tables, key)
    if raster is not None:
        rest = f"{raster}: {rest}"
    if isinstance(error, BadNodes) and "node(s)" not in rest:
        rest = f"{rest}; {error.nodes.size} node(s) in all"
    if name == "topographic__elevation":
        rest += "; declare them NODATA to make them walls"
    return CaseError(key, rest)


def case_crs(tables, dem):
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
    if own is not None and not same_crs(own, crs):
        raise CaseError("dem.crs", f"{given} differs from the CRS of {dem.path.name} "
                                   f"({ProjCRS.from_wkt(own.to_wkt()).name})")
    return crs


def rain_schedule(tables, base, intensity):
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
