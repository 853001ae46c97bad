"""The case file's schema: its tables, keys, kinds and defaults, and the checks of each value.

:func:`.case.load_case` reads a case file through :func:`check_document`; any
problem is a :class:`CaseError` whose message starts with the key.
"""

import math
from pathlib import Path

from ..component.debris_flow_particles import keyword_defaults

__all__ = ["CaseError", "NoCRSWarning", "SCHEMA", "RASTER_NAMES"]


class NoCRSWarning(UserWarning):
    """A case whose DEM has no known CRS: its outputs carry none."""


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
    "dem": {"path": ("path", _REQUIRED), "edges": ("choice:open|closed", "open"),
            "nodata": ("choice:wall|error", "wall"), "crs": ("text", None)},
    "soil": {"depth": ("raster", _REQUIRED)},
    "release": {"thickness": ("raster", 0.0)},
    "water": {"depth": ("raster", 0.0)},
    "rain": {
        "intensity": ("raster", 0.0),
        "runoff_coefficient": ("raster", 1.0),
        "cumulative": ("raster", 0.0),
        "duration": ("positive", None),
        "hyetograph": ("hyetograph", None),
        "time_unit": ("choice:s|min", "s"),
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
    # landlab-debris ensemble (landlab_debris.workflows.case_ensemble checks the subtables)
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

FIELD_KEYS = {
    "topographic__elevation": "dem.path",
    "soil__depth": "soil.depth",
    "debris_flow__release_thickness": "release.thickness",
    "surface_water__depth": "water.depth",
    "rainfall_intensity": "rain.intensity",
    "runoff_coefficient": "rain.runoff_coefficient",
}

#: What a raster's NODATA pixels mean where the DEM has data, unless its
#: table says (``{ path = "...", nodata = "zero" | "error" | "wall" }``): no
#: release and no water there; a missing soil depth or parameter is an error
#: (0 m of soil would silently be bedrock). Other keys: "error".
NODATA_DEFAULTS = {"release.thickness": "zero", "water.depth": "zero"}

#: Raster kinds: ``"value"`` (the raster holds the value itself) and
#: ``"negative_change"`` (a DEM of difference whose lowering is the value:
#: ``max(0, -change)``, e.g. a landslide's failure depth).
RASTER_KINDS = ("value", "negative_change")

#: Keys whose raster holds a source the component takes only on core nodes:
#: a number fills the core nodes, a raster is taken as it is (and refused by
#: the component where it puts material on the DEM's edge or NODATA).
CORE_SOURCES = ("release.thickness", "water.depth")


def is_raster_keyword(name, keywords):
    """Whether a string given for the keyword is a raster path (its default is no string)."""
    return not isinstance(keywords[name], str)


def _type_name(value):
    return {str: "a string", bool: "a boolean", int: "an integer", float: "a number",
            list: "an array", dict: "a table"}.get(type(value), type(value).__name__)


def _check_number(key, kind, value):
    """A number: ``number`` (finite), ``positive`` (> 0) or ``nonnegative`` (>= 0)."""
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


def _check_bool(key, kind, value):
    if not isinstance(value, bool):
        raise CaseError(key, f"expected true or false, got {_type_name(value)}")
    return value


def _check_text(key, kind, value):
    """A ``path`` or a ``text``: a non-empty string."""
    if not isinstance(value, str) or not value:
        raise CaseError(key, f"expected a non-empty string, got {_type_name(value)}")
    return value


def _check_time(key, kind, value):
    """A date and time (TOML's, or an ISO 8601 string), as an ISO 8601 string."""
    import datetime

    if isinstance(value, datetime.datetime):
        return value.isoformat(sep=" ")
    if isinstance(value, str):
        try:
            return datetime.datetime.fromisoformat(value).isoformat(sep=" ")
        except ValueError:
            pass
    raise CaseError(key, f"expected an ISO 8601 date and time, got {value!r}")


def _check_choice(key, kind, value):
    """One of the choices of ``choice:a|b|c``."""
    choices = kind.split(":", 1)[1].split("|")
    if value not in choices:
        raise CaseError(key, f"must be one of {', '.join(map(repr, choices))}, "
                             f"got {value!r}")
    return value


def _check_raster(key, kind, value):
    """A raster: its path, a table ``{path, nodata, kind}``, or a number for every node."""
    if isinstance(value, str) and value:
        return value
    if isinstance(value, dict):
        unknown = set(value) - {"path", "nodata", "kind"}
        if unknown:
            raise CaseError(f"{key}.{sorted(unknown)[0]}",
                            "unknown key (expected path, nodata or kind)")
        if "path" not in value:
            raise CaseError(f"{key}.path", "required in a raster's table")
        return {"path": _check_value(f"{key}.path", "path", value["path"]),
                "nodata": _check_value(f"{key}.nodata", "choice:zero|error|wall",
                                       value.get("nodata", NODATA_DEFAULTS.get(key,
                                                                               "error"))),
                "kind": _check_value(f"{key}.kind", "choice:" + "|".join(RASTER_KINDS),
                                     value.get("kind", "value"))}
    return _check_value(key, "number", value)


def _check_hyetograph(key, kind, value):
    """Rows of [time, mm/hr], or a CSV file (read by load_case)."""
    if isinstance(value, str) and value:
        return value
    if not isinstance(value, list) or not value or not all(
            isinstance(row, list) and len(row) == 2 for row in value):
        raise CaseError(key, "expected an array of [time, mm/hr] rows, or a CSV file")
    return [[_check_value(f"{key}[{k}]", "nonnegative", v) for v in row]
            for k, row in enumerate(value)]


def _check_count(key, kind, value):
    """An integer: ``count`` (>= 1) or ``count0`` (>= 0)."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise CaseError(key, f"expected an integer, got {_type_name(value)}")
    if value < (1 if kind == "count" else 0):
        raise CaseError(key, f"must be >= {1 if kind == 'count' else 0}, got {value}")
    return value


def _check_numbers(key, kind, value):
    """A non-empty array of numbers >= 0."""
    if not isinstance(value, list) or not value:
        raise CaseError(key, f"expected a non-empty array of numbers, got "
                             f"{_type_name(value)}")
    return [_check_value(f"{key}[{k}]", "nonnegative", v) for k, v in enumerate(value)]


def _check_points(key, kind, value):
    """At least two [x, y] points, or a file of them (read where it is used)."""
    if isinstance(value, str) and value:
        return value
    if (not isinstance(value, list) or len(value) < 2
            or not all(isinstance(p, list) and len(p) == 2 for p in value)):
        raise CaseError(key, "expected an array of at least two [x, y] points, or the "
                             "path of a file of them")
    return [[_check_value(f"{key}[{k}]", "number", c) for c in p]
            for k, p in enumerate(value)]


def _check_table(key, kind, value):
    if not isinstance(value, dict):
        raise CaseError(key, f"expected a table, got {_type_name(value)}")
    return value


#: The check of each kind of value of the schema (``choice:...`` apart).
_CHECKS = {
    "number": _check_number, "positive": _check_number, "nonnegative": _check_number,
    "bool": _check_bool, "path": _check_text, "text": _check_text, "time": _check_time,
    "raster": _check_raster, "hyetograph": _check_hyetograph, "count": _check_count,
    "count0": _check_count, "numbers": _check_numbers, "points": _check_points,
    "table": _check_table,
}


def _check_value(key, kind, value):
    """One value of the schema, checked; returned as used."""
    if kind.startswith("choice:"):
        return _check_choice(key, kind, value)
    if kind not in _CHECKS:
        raise AssertionError(kind)  # pragma: no cover
    return _CHECKS[kind](key, kind, value)


def check_document(document):
    """Every table and key known, every value of the right kind; defaults filled in."""
    flow_keys = keyword_defaults()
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
                if isinstance(value, dict) and is_raster_keyword(key, flow_keys):
                    given = dict(given, **{key: _check_value(f"{table}.{key}", "raster",
                                                             value)})
                elif isinstance(value, (dict, list)):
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
    rain = document.get("rain", {})
    if "hyetograph" in rain:
        for other in ("intensity", "duration"):
            if other in rain:
                raise CaseError(f"rain.{other}", "give either rain.hyetograph or "
                                                 "rain.intensity (and rain.duration)")
    elif "time_unit" in rain:
        raise CaseError("rain.time_unit", "only with rain.hyetograph")
    return tables


def resolve_path(base, value):
    path = Path(value).expanduser()
    return path if path.is_absolute() else base / path


def json_safe(value):
    """NaN and infinities as null, so that the JSON is standard."""
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, list):
        return [json_safe(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
