"""The CF-1.8 attributes of what landlab_debris writes: units, names, grid mapping, time.

The pieces every dataset of the package shares (the recorded runs of
:mod:`.netcdf`, the reduced ensembles of :mod:`landlab_debris.ensemble`):
the attributes of a node field (units in UDUNITS spelling, ``"1"`` for
dimensionless values; the component's long name; a ``standard_name`` where CF
has one), the ``y`` and ``x`` projection coordinates, ``status_at_node`` as a
flag variable, the grid-mapping variable :data:`GRID_MAPPING` of a CRS (CF
attributes and the WKT that GDAL reads), the time coordinate in ``seconds
since`` a reference time (or the nominal :data:`NOMINAL_REFERENCE_TIME`) and
the global attributes (``Conventions = "CF-1.8"``, history, references).
"""

import datetime

import numpy as np

from ..component.debris_flow_particles import DebrisFlowParticles

__all__ = ["GRID_MAPPING", "NOMINAL_REFERENCE_TIME", "STANDARD_NAMES", "field_attributes",
           "cf_crs", "reference_time_text", "time_attributes", "attribute_value",
           "map_coordinates", "map_variables", "global_attributes"]

#: Name of the CF grid-mapping variable written when a CRS is known.
GRID_MAPPING = "spatial_ref"

#: The date of time zero written when a run has no ``reference_time`` (CF
#: time units need one): read the times as seconds since the start.
NOMINAL_REFERENCE_TIME = "1970-01-01 00:00:00"

#: CF standard names of the node fields that have one.
STANDARD_NAMES = {"topographic__elevation": "surface_altitude"}

#: Landlab-style units that CF (UDUNITS) spells otherwise.
_CF_UNITS = {"-": "1", "": "1"}


def field_attributes(grid, name):
    """Units and long name of a node field: from the component's _info, else the grid."""
    if name in DebrisFlowParticles._info:
        units = DebrisFlowParticles.var_units(name)
        attrs = {
            "units": _CF_UNITS.get(units, units),
            "long_name": DebrisFlowParticles.var_definition(name),
        }
    else:
        attrs = {}
        units = grid.at_node.units.get(name) if hasattr(grid.at_node, "units") else None
        if units and units != "?":
            attrs["units"] = _CF_UNITS.get(str(units), str(units))
        attrs["long_name"] = name.replace("__", " ").replace("_", " ")
    if name in STANDARD_NAMES:
        attrs["standard_name"] = STANDARD_NAMES[name]
    if name == "debris_flow__arrival_time":
        attrs["comment"] = ("seconds since the event began (the creation of the component "
                            "or its last start_event); NaN where the flow never arrived")
    return attrs


def reference_time_text(value):
    """An ISO 8601 string of a reference time, from a string or a datetime."""
    if isinstance(value, str):
        value = datetime.datetime.fromisoformat(value)
    if not isinstance(value, datetime.datetime):
        raise TypeError(f"reference_time: expected an ISO 8601 string or a datetime, got "
                        f"{type(value).__name__}")
    return value.isoformat(sep=" ")


def attribute_value(value):
    """A parameter as a NetCDF-safe attribute, or None to leave it out."""
    if isinstance(value, (bool, np.bool_)):
        return int(value)
    if isinstance(value, str):
        return value
    if isinstance(value, (int, float, np.integer, np.floating)):
        return value
    array = np.asarray(value)
    if array.size and np.issubdtype(array.dtype, np.number) and np.all(array == array.flat[0]):
        return array.flat[0].item()
    return None


def cf_crs(crs):
    """A CRS (anything pyproj reads, or None) as the pair that :func:`map_variables` takes.

    Returns
    -------
    tuple or None
        The pyproj CRS and its CF grid-mapping attributes; None without a CRS.
    """
    if crs is None:
        return None
    from pyproj import CRS

    if hasattr(crs, "to_wkt") and not isinstance(crs, CRS):
        crs = crs.to_wkt()
    crs = CRS.from_user_input(crs)
    attrs = {key: value for key, value in crs.to_cf().items()
             if isinstance(value, (str, int, float))}
    attrs["spatial_ref"] = crs.to_wkt()  # what GDAL reads
    return crs, attrs


def time_attributes(reference_time=None):
    """The CF attributes of a time coordinate in seconds since ``reference_time``.

    Parameters
    ----------
    reference_time : str, optional
        From :func:`reference_time_text`; without one, the seconds count from
        the nominal date :data:`NOMINAL_REFERENCE_TIME` (CF wants a date: a
        nominal one, said so, rather than plain "s").
    """
    if reference_time is None:
        return {"units": f"seconds since {NOMINAL_REFERENCE_TIME}",
                "standard_name": "time", "calendar": "standard",
                "long_name": "time since the component was created", "axis": "T",
                "comment": f"no reference_time was given: the component's time "
                           f"zero is the nominal date {NOMINAL_REFERENCE_TIME}"}
    return {"units": f"seconds since {reference_time}",
            "standard_name": "time", "calendar": "standard",
            "long_name": "time", "axis": "T"}


def map_coordinates(grid):
    """The ``y`` and ``x`` coordinates (m, the node coordinates) of maps of a raster grid.

    Projection coordinates in metres, whatever the CRS (:func:`map_variables`
    writes the grid mapping).

    Parameters
    ----------
    grid : RasterModelGrid

    Returns
    -------
    dict
        ``{"y": (dims, values, attrs), "x": ...}`` for :class:`xarray.Dataset`.
    """
    shape = grid.shape
    # projected coordinates in metres whether or not a CRS is known (a
    # geographic or non-metric CRS is refused where it is read:
    # georaster.metric_crs); without the standard names, CF checkers take
    # the Y axis for latitude
    x_attrs = {"units": "m", "long_name": "x of node", "axis": "X",
               "standard_name": "projection_x_coordinate"}
    y_attrs = {"units": "m", "long_name": "y of node", "axis": "Y",
               "standard_name": "projection_y_coordinate"}
    return {"y": ("y", grid.y_of_node.reshape(shape)[:, 0].copy(), y_attrs),
            "x": ("x", grid.x_of_node.reshape(shape)[0, :].copy(), x_attrs)}


def map_variables(grid, crs=None):
    """``status_at_node`` as a CF flag variable and, with a CRS, the grid-mapping variable.

    Parameters
    ----------
    grid : RasterModelGrid
    crs : tuple, optional
        From :func:`cf_crs`.

    Returns
    -------
    dict
        Variables for :class:`xarray.Dataset`.
    """
    status_attrs = {
        "long_name": "Landlab node status",
        "flag_values": np.array([0, 1, 2, 3, 4], dtype=np.int8),
        "flag_meanings": "core fixed_value fixed_gradient looped closed",
    }
    if crs is not None:
        status_attrs["grid_mapping"] = GRID_MAPPING
    data = {"status_at_node": (("y", "x"), np.asarray(grid.status_at_node, dtype=np.int8)
                               .reshape(grid.shape), status_attrs)}
    if crs is not None:
        data[GRID_MAPPING] = ((), np.int32(0), crs[1])
    return data


def global_attributes(title, verb):
    """The CF global attributes of a dataset written by landlab_debris.

    Parameters
    ----------
    title : str
    verb : str
        What was done, for ``history`` (``"recorded"``, ``"reduced"``).

    Returns
    -------
    dict
    """
    return {
        "Conventions": "CF-1.8",
        "title": title,
        "history": f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%dT%H:%M:%SZ} "
                   f"{verb} by landlab_debris {_version()}",
        "references": "Zhang and Matsushima (2016), Simulation of rainfall-induced debris "
                      "flow considering material entrainment, Engineering Geology 214, "
                      "107-115, doi:10.1016/j.enggeo.2016.10.005; the model: "
                      "docs/model.md of landlab-debris",
        "source": f"landlab_debris {_version()}",
    }


def _version():
    from .._version import __version__

    return __version__
