"""Save a running :class:`.DebrisFlowParticles` to NetCDF and resume it exactly.

The file holds everything the next :meth:`run_one_step` reads: the particles
(every quantity of the live columns and their state codes), the time and the
event's start, the random generator's state (as JSON text, never a pickle),
the bed columns, the rain's pending depth and intensity, every budget
counter, the constructor parameters (scalars as attributes, per-node ones as
variables), the node status and the component's grid fields. Loading into a
fresh grid of the same shape rebuilds an equal component, and continuing
gives bitwise the same fields as a run that was never interrupted.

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

from .particles import N_QUANTITIES, ParticleSet

#: Version of the layout below; a file of another version is rejected.
FORMAT_VERSION = 1
FORMAT_NAME = "landlab-debris state"

#: Scalar constructor parameters, read from the component by these getters.
_SCALAR_PARAMETERS = {
    "bed_saturation": lambda f: f.bed_saturation,
    "bed_layer_thickness": lambda f: f.bed_layer_thickness,
    "rain_particle_depth": lambda f: f.rain_particle_depth,
    "diffusion_coefficient": lambda f: f.diffusion_coefficient,
    "max_concentration": lambda f: f.max_concentration,
    "critical_slope_relation": lambda f: f.critical_slope_relation,
    "particle_spacing": lambda f: f.particle_spacing,
    "particle_height": lambda f: f.particle_height,
    "water_density": lambda f: f.water_density,
    "sediment_density": lambda f: f.sediment_density,
    "grav_accel": lambda f: f.grav_accel,
    "courant_number": lambda f: f.courant_number,
    "pressure_model": lambda f: f.pressure_model,
    "hydraulic_radius": lambda f: f.hydraulic_radius,
    "gravity_model": lambda f: f.gravity_model,
    "kernel_support": lambda f: f._physics.kernel_support,
    "smoothing_length": lambda f: f.smoothing_length,
    "yield_exponent": lambda f: f._physics.yield_exponent,
    "settle_time": lambda f: f._physics.settle_time,
    "relaxation_steps": lambda f: f._relaxation_steps,
    "seed_jitter": lambda f: f._jitter,
    "arrival_depth": lambda f: f.arrival_depth,
}
#: Per-node constructor parameters (variables ``parameter__<name>``).
_NODE_PARAMETERS = {
    "manning_n": lambda f: f._manning_n,
    "critical_slope": lambda f: f._critical_slope,
    "bed_critical_slope": lambda f: f._bed_critical_slope,
    "runoff_coefficient": lambda f: f._rain._runoff,
    "rainfall_intensity": lambda f: f._rain._intensity,
}
#: Float counters of the component (attributes ``component__<name>``).
_COMPONENT_COUNTERS = ("_time", "_event_start", "_initial_bed_soil", "_initial_bed_water",
                       "_added_water", "_external_soil", "_external_water", "_released_soil",
                       "_released_water")
#: Counters of the solver (attributes ``solver__<name>``): integers, then floats.
_SOLVER_INTEGERS = ("substeps", "particle_steps", "mixing_substeps")
_SOLVER_FLOATS = ("outflow_soil", "outflow_water", "deposited_soil", "deposited_water",
                  "entrained_soil", "entrained_water")
#: Bed columns (variables ``bed__<name>``).
_BED_ARRAYS = ("soil", "water", "loose", "loose_soil", "loose_water", "last_thickness")
#: Bit generators a file may name (no other name is looked up).
_BIT_GENERATORS = {"PCG64": np.random.PCG64, "PCG64DXSM": np.random.PCG64DXSM,
                   "Philox": np.random.Philox, "SFC64": np.random.SFC64,
                   "MT19937": np.random.MT19937}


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
        the run exactly (see :mod:`landlab_debris.state`).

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
            For a file of another format version, grid shape, spacing or origin.

        Examples
        --------
        >>> import os, tempfile
        >>> from landlab_debris import DebrisFlowParticles
        >>> from landlab_debris.synthetic import landslide, valley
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


def state_dataset(flow):
    """The state of ``flow`` as an :class:`xarray.Dataset` (what :func:`save` writes).

    Parameters
    ----------
    flow : DebrisFlowParticles

    Returns
    -------
    xarray.Dataset
    """
    grid = flow.grid
    solver = flow._solver
    p = solver.particles
    n = p.n
    data_vars = {
        "particle__data": (("quantity", "particle"), p.data[:, :n].copy()),
        "particle__state": (("particle",), p.state[:n].copy()),
        "node__status": (("node",), np.asarray(grid.status_at_node, dtype=np.int8)),
        "rain__pending": (("node",), flow._rain._pending.copy()),
        "clock": (("one",), flow._clock.copy()),
    }
    for name in _BED_ARRAYS:
        data_vars[f"bed__{name}"] = (("node",), getattr(flow._bed, name).copy())
    for name, get in _NODE_PARAMETERS.items():
        data_vars[f"parameter__{name}"] = (("node",), np.asarray(get(flow), dtype=float).copy())
    for name in _grid_fields(flow):
        data_vars[f"field__{name}"] = (("node",), np.asarray(grid.at_node[name]).copy())
    attrs = {
        "format": FORMAT_NAME,
        "format_version": FORMAT_VERSION,
        "grid__nrows": int(grid.shape[0]),
        "grid__ncols": int(grid.shape[1]),
        "grid__spacing": float(grid.dx),
        "grid__x_of_lower_left": float(grid.x_of_node[0]),
        "grid__y_of_lower_left": float(grid.y_of_node[0]),
        "rng__state": json.dumps(flow._rng.bit_generator.state),
        "fields": json.dumps(_grid_fields(flow)),
        # a cumulative rainfall given since the last call, seeded at the next
        "rain__poured": int(flow._rain._poured),
    }
    for name, get in _SCALAR_PARAMETERS.items():
        value = get(flow)
        attrs[f"parameter__{name}"] = value if isinstance(value, str) else (
            int(value) if name == "relaxation_steps" else float(value))
    for name in _COMPONENT_COUNTERS:
        attrs[f"component_{name}"] = float(getattr(flow, name))
    for name in _SOLVER_INTEGERS:
        attrs[f"solver__{name}"] = np.int64(getattr(solver, name))
    for name in _SOLVER_FLOATS:
        attrs[f"solver__{name}"] = float(getattr(solver, name))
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


def _rng_from(text, path):
    """A numpy Generator from the JSON text of its bit generator's state."""
    try:
        state = json.loads(text)
        bit_generator = _BIT_GENERATORS[state["bit_generator"]]()
        bit_generator.state = state
    except (TypeError, KeyError, ValueError) as error:
        raise ValueError(f"{path}: rng__state is not a numpy bit generator state "
                         f"({error!r})") from None
    return np.random.Generator(bit_generator)


def load(cls, grid, path):
    """Rebuild the component saved in ``path`` on ``grid`` (a grid of the same shape).

    The grid's node status and the component's fields are set from the file
    (fields are added where missing), then the component is built with the
    saved parameters and its internal state restored.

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
        If the file is not a state file of this format version, or was saved
        from a grid of another shape, spacing or origin; the grid is then
        unchanged.
    """
    from .validate import require_raster

    require_raster(grid)
    ds = _read(path)
    _check_file(ds, grid, path)
    rng = _rng_from(_attr(ds, "rng__state", path), path)
    fields = json.loads(_attr(ds, "fields", path))
    unknown = [name for name in fields if name not in cls._info]
    if unknown:
        raise ValueError(f"{path}: fields {unknown} are not fields of {cls.__name__}")
    parameters = {}
    for name in _SCALAR_PARAMETERS:
        value = _attr(ds, f"parameter__{name}", path)
        parameters[name] = value if isinstance(value, str) else (
            int(value) if name == "relaxation_steps" else float(value))
    for name in _NODE_PARAMETERS:
        parameters[name] = np.asarray(ds[f"parameter__{name}"].values, dtype=float)

    # Every check has passed: from here on the grid changes.
    grid.status_at_node[:] = ds["node__status"].values
    for name in fields:
        values = np.asarray(ds[f"field__{name}"].values)
        if name in grid.at_node:
            grid.at_node[name][:] = values
        else:
            grid.add_field(name, values.astype(cls._info[name]["dtype"]), at="node")
    flow = cls(grid, **parameters)

    data = np.asarray(ds["particle__data"].values, dtype=float)
    particles = ParticleSet(capacity=data.shape[1])
    particles.data[:, : data.shape[1]] = data
    particles.state[: data.shape[1]] = ds["particle__state"].values.astype(np.int8)
    particles.n = data.shape[1]
    solver = flow._solver
    solver.particles = particles
    for name in _SOLVER_INTEGERS:
        setattr(solver, name, int(_attr(ds, f"solver__{name}", path)))
    for name in _SOLVER_FLOATS:
        setattr(solver, name, float(_attr(ds, f"solver__{name}", path)))
    for name in _BED_ARRAYS:
        getattr(flow._bed, name)[:] = ds[f"bed__{name}"].values
    flow._rain.restore_pending(ds["rain__pending"].values)
    flow._rain._poured = bool(ds.attrs.get("rain__poured", 0))  # absent before Dec 2026
    for name in _COMPONENT_COUNTERS:
        setattr(flow, name, float(_attr(ds, f"component_{name}", path)))
    flow._clock[:] = ds["clock"].values
    flow._rng = rng
    return flow
