"""Save a running :class:`.DebrisFlowParticles` to NetCDF and resume it exactly.

The file holds everything the next :meth:`run_one_step` reads: the particles
(every quantity of the live columns and their state codes), the time and the
event's start, the random generator's state (as JSON text, never a pickle),
the bed columns, the rain's pending depth and intensity, every budget
counter, the constructor parameters (scalars as attributes, per-node ones as
variables), the node status and the component's grid fields. Loading into a
fresh grid of the same shape rebuilds an equal component, and continuing
gives bitwise the same fields as a run that was never interrupted.

The state itself is the parts' own: :meth:`.DebrisFlowParticles.save_state`
gathers those of the solver, the bed and the rain, and
:meth:`~.DebrisFlowParticles.restore_state` gives each its part back, each
checking its entries before it writes any. This module only lays that state
out in the file (arrays as variables, numbers and text as attributes) and
reads it back; it touches no private attribute. Loading rebuilds the
component on a copy of the grid first, so a file that fails any check leaves
the grid as it was.

The file is written to a temporary file in the same folder and renamed over
the target (:func:`os.replace`), so a crash mid-write leaves the previous
file intact. Loading reads numbers and text only: it never executes code
from the file.
"""

import json
import math
import os
import tempfile

import numpy as np
import xarray as xr
from landlab import RasterModelGrid

from ..solver.particles import N_QUANTITIES

#: Version of the layout below; a file of another version is rejected.
FORMAT_VERSION = 1
FORMAT_NAME = "landlab-debris state"

# The file's layout of the component's state (DebrisFlowParticles.save_state):
# arrays become variables and numbers attributes, named "<part>__<key>", but
# for the names below (kept from the first files). Each part checks its own
# entries when it is restored.
_PARTS = ("solver", "bed", "rain")
_NAMES = {("solver", "particle_data"): "particle__data",
          ("solver", "particle_state"): "particle__state"}
_DIMS = {"particle__data": ("quantity", "particle"), "particle__state": ("particle",),
         "clock": ("one",), "rain__sheet_flux_x": ("x_face",),
         "rain__sheet_flux_y": ("y_face",)}


class SaveAndLoadMixIn:
    """:meth:`save` and :meth:`load` of :class:`.DebrisFlowParticles`.

    The component takes them from here, as Landlab's grids take parts of
    theirs from mix-ins; they call this module's :func:`save` and
    :func:`load`.
    """

    def save(self, path):
        """Write the whole state to the NetCDF file ``path``, atomically.

        A temporary file in the same folder is renamed over ``path``, so a
        failure part-way leaves a previous file intact. :meth:`load` resumes
        the run exactly (see :mod:`landlab_debris.component.state`).

        Parameters
        ----------
        path : str or os.PathLike
        """
        save(self, path)

    @classmethod
    def load(cls, grid, path):
        """Resume a run saved with :meth:`save`, on ``grid`` (same shape, spacing, origin).

        The grid's node status and the component's fields are set from the
        file; continuing gives bitwise the fields of the uninterrupted run.
        No code is executed from the file.

        Parameters
        ----------
        grid : RasterModelGrid
        path : str or os.PathLike

        Returns
        -------
        DebrisFlowParticles

        Raises
        ------
        ValueError
            For a file of another format version, grid shape, spacing or
            origin, or one holding a bad value; the grid is then unchanged
            (everything is checked on a copy of it first).

        Examples
        --------
        >>> import os, tempfile
        >>> from landlab_debris import DebrisFlowParticles
        >>> from landlab_debris.workflows.synthetic import landslide, valley
        >>> grid = valley((20, 8), 5.0)
        >>> _ = landslide(grid, (20.0, 70.0), 8.0, 1.0)
        >>> flow = DebrisFlowParticles(grid, critical_slope=0.3)
        >>> flow.run_one_step(1.0)
        >>> path = os.path.join(tempfile.mkdtemp(), "flow.nc")
        >>> flow.save(path)
        >>> again = DebrisFlowParticles.load(valley((20, 8), 5.0), path)
        >>> again.time, again.number_of_particles == flow.number_of_particles
        (1.0, True)
        """
        return load(cls, grid, path)


def _grid_fields(flow):
    """Names of the component's node fields present on its grid."""
    return [name for name in flow._info if name in flow.grid.at_node]


def _put(name, value, data_vars, attrs):
    """An entry of the state: an array as a variable, a number or text as an attribute."""
    if isinstance(value, np.ndarray):
        data_vars[name] = (_DIMS.get(name, ("node",)), value)
    elif isinstance(value, (bool, np.bool_)):
        attrs[name] = int(value)
    elif isinstance(value, (int, np.integer)):
        attrs[name] = np.int64(value)
    else:
        attrs[name] = value if isinstance(value, str) else float(value)


def state_dataset(flow):
    """The state of ``flow`` as an :class:`xarray.Dataset` (what :func:`save` writes).

    The state is :meth:`.DebrisFlowParticles.save_state`, with the grid's
    node status and the component's fields.

    Parameters
    ----------
    flow : DebrisFlowParticles

    Returns
    -------
    xarray.Dataset
    """
    grid = flow.grid
    state = flow.save_state()
    data_vars = {"node__status": (("node",), np.asarray(grid.status_at_node, dtype=np.int8)),
                 "clock": (("one",), state["clock"])}
    attrs = {
        "format": FORMAT_NAME,
        "format_version": FORMAT_VERSION,
        "grid__nrows": int(grid.shape[0]),
        "grid__ncols": int(grid.shape[1]),
        "grid__spacing": float(grid.dx),
        "grid__x_of_lower_left": float(grid.x_of_node[0]),
        "grid__y_of_lower_left": float(grid.y_of_node[0]),
        "rng__state": json.dumps(state["rng"]),
        "fields": json.dumps(_grid_fields(flow)),
    }
    for part in _PARTS:
        for key, value in state[part].items():
            _put(_NAMES.get((part, key), f"{part}__{key}"), value, data_vars, attrs)
    for key, value in state["parameters"].items():
        if value is not None:  # (a keyword left at None is None again on load)
            _put(f"parameter__{key}", value, data_vars, attrs)
    for key, value in state["counters"].items():
        attrs[f"component__{key}"] = float(value)
    for name in _grid_fields(flow):
        data_vars[f"field__{name}"] = (("node",), np.asarray(grid.at_node[name]).copy())
    return xr.Dataset(data_vars, attrs=attrs)


def save(flow, path):
    """Write the state of ``flow`` to the NetCDF file ``path``, atomically.

    The file is first written next to ``path`` under a temporary name, then
    renamed over it: a failure part-way leaves any previous file at ``path``
    as it was.

    Parameters
    ----------
    flow : DebrisFlowParticles
    path : str or os.PathLike
    """
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    dataset = state_dataset(flow)
    encoding = {name: {"_FillValue": None} for name in dataset.data_vars}
    handle, tmp = tempfile.mkstemp(prefix=os.path.basename(path) + ".", suffix=".tmp",
                                   dir=folder)
    os.close(handle)
    try:
        dataset.to_netcdf(tmp, engine="netcdf4", format="NETCDF4", encoding=encoding)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def _read(path):
    try:
        with xr.open_dataset(os.fspath(path), engine="netcdf4", decode_cf=False) as ds:
            return ds.load()
    except (OSError, ValueError) as error:
        raise ValueError(f"{path}: not a readable landlab-debris state file ({error})") from None


def _attr(ds, name, path):
    if name not in ds.attrs:
        raise ValueError(f"{path}: not a landlab-debris state file (no attribute {name!r})")
    return ds.attrs[name]


def _check_file(ds, grid, path):
    """Reject a file of another format, version, grid shape, spacing or origin."""
    if ds.attrs.get("format") != FORMAT_NAME:
        raise ValueError(f"{path}: not a landlab-debris state file "
                         f"(format {ds.attrs.get('format')!r})")
    version = int(_attr(ds, "format_version", path))
    if version != FORMAT_VERSION:
        raise ValueError(f"{path}: format version {version}, this landlab-debris reads "
                         f"version {FORMAT_VERSION}")
    shape = (int(_attr(ds, "grid__nrows", path)), int(_attr(ds, "grid__ncols", path)))
    if shape != tuple(grid.shape):
        raise ValueError(f"{path}: grid shape {shape} in the file, {tuple(grid.shape)} given")
    spacing = float(_attr(ds, "grid__spacing", path))
    if not math.isclose(spacing, float(grid.dx), rel_tol=1e-12) or grid.dx != grid.dy:
        raise ValueError(f"{path}: grid spacing {spacing} in the file, "
                         f"{(grid.dx, grid.dy)} given")
    origin = (float(_attr(ds, "grid__x_of_lower_left", path)),
              float(_attr(ds, "grid__y_of_lower_left", path)))
    if origin != (float(grid.x_of_node[0]), float(grid.y_of_node[0])):
        raise ValueError(f"{path}: grid lower-left node {origin} in the file, "
                         f"{(float(grid.x_of_node[0]), float(grid.y_of_node[0]))} given")
    nodes = grid.number_of_nodes
    for name, var in ds.data_vars.items():
        if "node" in var.dims and var.shape != (nodes,):
            raise ValueError(f"{path}: {name} has {var.shape} values, the grid {nodes} nodes")
    if ds["particle__data"].shape[0] != N_QUANTITIES:
        raise ValueError(f"{path}: particle__data has {ds['particle__data'].shape[0]} "
                         f"quantities, expected {N_QUANTITIES}")


def _value(value):
    """A number or text read back from the file, as the constructor takes it."""
    if isinstance(value, np.ndarray):
        return value.copy() if value.ndim else value.item()
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    return value


def _entries(ds, prefix):
    """The variables and attributes of ``ds`` named ``prefix`` + key, by key."""
    found = {name[len(prefix):]: _value(var.values) for name, var in ds.data_vars.items()
             if name.startswith(prefix)}
    found.update({name[len(prefix):]: _value(value) for name, value in ds.attrs.items()
                  if name.startswith(prefix)})
    return found


def state_from_dataset(ds, path="state"):
    """The component's state (as :meth:`.DebrisFlowParticles.save_state` gives it) in ``ds``.

    Reads numbers and text only; what the entries hold is checked when they
    are restored.
    """
    state = {part: _entries(ds, f"{part}__") for part in _PARTS}
    for (part, key), name in _NAMES.items():
        if name in ds.data_vars:
            state[part][key] = ds[name].values.copy()
    state["parameters"] = _entries(ds, "parameter__")
    state["counters"] = _entries(ds, "component__")
    if "clock" in ds.data_vars:
        state["clock"] = ds["clock"].values.copy()
    try:
        state["rng"] = json.loads(_attr(ds, "rng__state", path))
    except (TypeError, json.JSONDecodeError) as error:
        raise ValueError(f"{path}: rng__state is not JSON text ({error})") from None
    return state


def _apply(grid, status, fields, info):
    """Set the node status and the fields (added where missing) of ``grid``."""
    grid.status_at_node[:] = status
    for name, values in fields.items():
        if name in grid.at_node:
            grid.at_node[name][:] = values
        else:
            grid.add_field(name, values.astype(info[name]["dtype"]), at="node")


def _copy_of(grid):
    """A new raster like ``grid``: its shape, spacing, origin, status and node fields."""
    copy = RasterModelGrid(grid.shape, xy_spacing=(grid.dx, grid.dy),
                           xy_of_lower_left=(float(grid.x_of_node[0]),
                                             float(grid.y_of_node[0])))
    copy.status_at_node[:] = grid.status_at_node
    for name in grid.at_node:
        copy.add_field(name, np.array(grid.at_node[name]), at="node")
    return copy


def load(cls, grid, path):
    """Rebuild the component saved in ``path`` on ``grid`` (a grid of the same shape).

    The component is first rebuilt on a copy of ``grid``: every check (the
    file's format and grid, its fields, the parameters, the state of each
    part) runs there. Only then are the grid's node status and the
    component's fields set from the file (fields are added where missing),
    and the component built on ``grid`` with the saved parameters and its
    state restored (:meth:`.DebrisFlowParticles.restore_state`).

    Parameters
    ----------
    cls : type
        :class:`.DebrisFlowParticles` (or a subclass).
    grid : RasterModelGrid
        A grid of the saved shape, spacing and lower-left corner.
    path : str or os.PathLike

    Returns
    -------
    DebrisFlowParticles

    Raises
    ------
    ValueError
        If the file is not a state file of this format version, was saved
        from a grid of another shape, spacing or origin, or holds a bad
        value; the grid is then unchanged.
    """
    from ..grid.validate import require_raster

    require_raster(grid)
    ds = _read(path)
    _check_file(ds, grid, path)
    names = json.loads(_attr(ds, "fields", path))
    unknown = [name for name in names if name not in cls._info]
    if unknown:
        raise ValueError(f"{path}: fields {unknown} are not fields of {cls.__name__}")
    missing = [name for name in names if f"field__{name}" not in ds.data_vars]
    if missing:
        raise ValueError(f"{path}: fields {missing} are named but not saved")
    fields = {name: np.asarray(ds[f"field__{name}"].values) for name in names}
    status = ds["node__status"].values
    state = state_from_dataset(ds, path)
    keywords = _keywords(cls)
    parameters = state["parameters"]
    foreign = sorted(set(parameters) - keywords)
    if foreign:
        raise ValueError(f"{path}: parameters {foreign} are not keywords of {cls.__name__}")

    # Everything is checked on a copy of the grid first ...
    trial = _copy_of(grid)
    try:
        _apply(trial, status, fields, cls._info)
        cls(trial, **parameters).restore_state(state)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{path}: {error}") from None
    # ... and only then does the grid change.
    _apply(grid, status, fields, cls._info)
    flow = cls(grid, **parameters)
    flow.restore_state(state)
    return flow


def _keywords(cls):
    """The keyword-only arguments of ``cls``'s constructor."""
    import inspect

    return {name for name, parameter in inspect.signature(cls.__init__).parameters.items()
            if parameter.kind is inspect.Parameter.KEYWORD_ONLY}
