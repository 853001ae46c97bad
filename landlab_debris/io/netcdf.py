"""Recording a run as a time series: node fields and budgets in an xarray Dataset.

:class:`Recorder` takes snapshots of a :class:`~landlab_debris.DebrisFlowParticles`
run: the node fields as arrays of dimensions ``(time, y, x)``, with the units
and descriptions of the component's ``_info`` as attributes, and, at each
time, the number of moving particles and the soil and water budgets
(:attr:`DebrisFlowParticles.budget`). :func:`run_and_record` runs a component
for a given duration and records it every ``interval`` seconds;
:func:`write_netcdf` stores the result.

The dataset follows the CF conventions 1.8 (``Conventions = "CF-1.8"``):
units in UDUNITS spelling (``"1"`` for dimensionless values), a
``standard_name`` where CF has one (``surface_altitude`` for
``topographic__elevation``; ``projection_x_coordinate`` and
``projection_y_coordinate`` for x and y, in metres), closed nodes as
missing values (NaN, the ``_FillValue``) rather than the DEM's NODATA
elevations, no ``_FillValue`` on the coordinates, no 64-bit integers,
``status_at_node`` as a flag variable and, when the grid's CRS is
given, a grid-mapping variable ``spatial_ref`` (CF attributes and the WKT that
GDAL reads) named by every map's ``grid_mapping``. Time is in ``seconds since``
a ``reference_time`` given to the :class:`Recorder` or, without one, since the
nominal date :data:`NOMINAL_REFERENCE_TIME` (the component's creation; open
the file with ``decode_times=False`` to read plain seconds);
``debris_flow__arrival_time`` is in seconds since the event began. The files
pass the IOOS compliance checker (``compliance-checker --test cf:1.8``) with
no high- or medium-priority failure; the tests check it. The CF attributes
themselves are made in :mod:`.cf` (the ensembles' datasets share them).

Budget variables are named ``<material>_<term>``, e.g. ``soil_moving``,
``soil_bed``, ``soil_outflow``, ``water_relative_error``; the terms are those
of :class:`~landlab_debris.solver.budget.VolumeBudget`. Next to the outflow,
``water_discharged`` and ``soil_discharged`` are the volumes (m3) discharged
through the outlet section since the start
(:attr:`DebrisFlowParticles.outlet_discharged_volume`): they rise smoothly
where the outflow jumps by a particle at a time, and
:func:`~landlab_debris.io.summary.outlet_hydrograph` draws the hydrograph from
them.
"""

import dataclasses
import math
import numbers
import sys

import numpy as np
import xarray as xr
from landlab import Component, NodeStatus
from tqdm import tqdm

from ..solver.budget import VolumeBudget
from ..component.debris_flow_particles import DebrisFlowParticles
from ..grid.validate import node_parameter
from .cf import (GRID_MAPPING, NOMINAL_REFERENCE_TIME, STANDARD_NAMES,  # noqa: F401
                 attribute_value, cf_crs, field_attributes, global_attributes, map_coordinates,
                 map_variables, reference_time_text, time_attributes)

__all__ = ["Recorder", "run_and_record", "write_netcdf", "DEFAULT_FIELDS", "GRID_MAPPING",
           "cf_crs", "map_coordinates", "map_variables", "global_attributes"]

#: The node fields recorded by default (those present on the grid).
DEFAULT_FIELDS = (
    "topographic__elevation",
    "soil__depth",
    *(name for name in DebrisFlowParticles._info if name.startswith("debris_flow__")),
)

_BUDGET_TERMS = tuple(f.name for f in dataclasses.fields(VolumeBudget)) + (
    "imbalance",
    "relative_error",
)

_BUDGET_DOC = {
    "moving": "volume in moving particles",
    "bed": "volume in the bed",
    "outflow": "volume that left through open boundaries since the start",
    "initial_bed": "volume in the bed when the component was created",
    "added": "volume that entered from outside (surface water, rain, water saturating "
             "released soil)",
    "pending": "rain held back on the cells, not yet turned into particles",
    "runoff": "volume flowing on the grid as the sheet of runoff",
    "removed": "volume other components took off the sheet of runoff (surface_water__depth)",
    "external": "net change of the bed made by other components",
    "released": "cumulative volume released from the bed",
    "entrained": "cumulative volume entrained from the bed",
    "deposited": "cumulative volume deposited on the bed",
    "imbalance": "moving + bed + outflow + pending + runoff - (initial_bed + added + "
                 "external - removed)",
    "relative_error": "|imbalance| relative to everything that entered the stores",
}

#: The outlet-section volumes recorded next to the budget, with their long names.
_SECTION_DOC = {
    f"{material}_discharged": f"{material} volume discharged through the outlet section "
                              "(the line a kernel support inside the open boundaries) since "
                              "the start: the SPH flux across it, integrated over every sub-step"
    for material in ("soil", "water")
}


class Recorder:
    """Snapshots of a run of :class:`~landlab_debris.DebrisFlowParticles`.

    Parameters
    ----------
    flow : DebrisFlowParticles
        The component to record.
    fields : sequence of str, optional
        Node fields to record. By default, those of :data:`DEFAULT_FIELDS`
        that are on the grid (every ``debris_flow__*`` field of the
        component, ``topographic__elevation`` and ``soil__depth``).
    interval : float, optional
        Time between snapshots (s) for :meth:`run`.
    crs : optional
        Coordinate reference system of the grid's x and y (a pyproj or
        rasterio CRS, an EPSG code, a WKT or PROJ string): written as the
        CF grid-mapping variable ``spatial_ref``.
    reference_time : str or datetime, optional
        Date and time of the component's time zero; the time coordinate is
        then in ``seconds since`` it (CF), else in plain seconds since the
        component was created.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_debris import DebrisFlowParticles
    >>> from landlab_debris.workflows.synthetic import landslide, valley
    >>> grid = valley((30, 12), 5.0)
    >>> _ = landslide(grid, (25.0, 110.0), 12.0, 2.0)
    >>> flow = DebrisFlowParticles(grid, critical_slope=0.15)
    >>> recorder = Recorder(flow, interval=2.0)
    >>> recorder.run(4.0, progress=False)
    4.0
    >>> ds = recorder.to_dataset()
    >>> ds["debris_flow__flow_depth"].dims
    ('time', 'y', 'x')
    >>> ds["time"].values.tolist()
    [0.0, 2.0, 4.0]
    >>> ds["debris_flow__speed"].attrs["units"]
    'm/s'
    >>> bool(ds["soil_relative_error"].max() < 1e-12)
    True
    """

    def __init__(self, flow, fields=None, interval=None, crs=None, reference_time=None):
        if not isinstance(flow, Component):
            raise TypeError(f"flow: expected a Landlab component, got {type(flow).__name__}")
        self._flow = flow
        grid = flow.grid
        if fields is None:
            fields = [name for name in DEFAULT_FIELDS if name in grid.at_node]
        else:
            fields = list(fields)
            missing = [name for name in fields if name not in grid.at_node]
            if missing:
                raise ValueError(f"fields: not node fields of the grid: {', '.join(missing)}")
        self._fields = tuple(fields)
        if interval is not None:
            _require_positive("interval", interval)
        self._interval = interval
        self._crs = cf_crs(crs)
        self._reference_time = None if reference_time is None else reference_time_text(
            reference_time)
        self._times = []
        self._snapshots = {name: [] for name in self._fields}
        self._particles = []
        self._budget = {f"{m}_{t}": [] for m in ("soil", "water") for t in _BUDGET_TERMS}
        self._section = {name: [] for name in _SECTION_DOC}

    @property
    def fields(self):
        """Names of the node fields recorded."""
        return self._fields

    @property
    def interval(self):
        """Time between snapshots (s) in :meth:`run`, or None."""
        return self._interval

    @property
    def times(self):
        """Times of the snapshots taken so far (s)."""
        return tuple(self._times)

    def record(self):
        """Take a snapshot now (at ``flow.time``)."""
        flow = self._flow
        grid = flow.grid
        self._times.append(float(flow.time))
        for name in self._fields:
            self._snapshots[name].append(np.array(grid.at_node[name], dtype=float,
                                                  copy=True).reshape(grid.shape))
        self._particles.append(int(flow.number_of_particles))
        budget = flow.budget
        for material in ("soil", "water"):
            part = getattr(budget, material)
            for term in _BUDGET_TERMS:
                self._budget[f"{material}_{term}"].append(float(getattr(part, term)))
        for material, volume in flow.outlet_discharged_volume.items():
            self._section[f"{material}_discharged"].append(float(volume))

    def run(self, duration, interval=None, progress=None, until_rest=False, speed=None,
            rain=None):
        """Run the component for ``duration`` seconds, recording every ``interval``.

        A snapshot is taken first unless one exists at the current time, then
        one after every call to ``flow.run_one_step``. The last step is
        shortened if ``duration`` is not a multiple of ``interval``.

        Parameters
        ----------
        duration : float
            Time to run (s), > 0; with ``until_rest``, the longest time.
        interval : float, optional
            Time between snapshots (s); defaults to the recorder's interval,
            else to ``duration``.
        progress : bool, optional
            Show a progress bar (simulated time, particles, moving volume) on
            stderr; by default, when stderr is a terminal.
        until_rest : bool, optional
            Stop after the first snapshot at which the flow is at rest
            (``flow.at_rest(speed)``).
        speed : float, optional
            With ``until_rest``: the speed (m/s) below which the flow counts
            as at rest; see :meth:`DebrisFlowParticles.at_rest`.
        rain : sequence of (float, float or array_like), optional
            A rain schedule: ``(time, intensity)`` pairs, the time (s) since
            the start of this run at which ``flow.rainfall_intensity`` (mm/hr)
            becomes the intensity, in increasing order. A call of
            ``run_one_step`` ends at each such time, so that the rain of a
            hyetograph falls when it does (the water added is its integral).

        Returns
        -------
        float
            The time run (s).
        """
        _require_positive("duration", duration)
        if interval is None:
            interval = self._interval if self._interval is not None else duration
        _require_positive("interval", interval)
        flow = self._flow
        if not self._times or self._times[-1] != float(flow.time):
            self.record()
        if progress is None:
            progress = _is_tty(sys.stderr)
        bar = tqdm(total=float(duration), unit="s", disable=not progress, file=sys.stderr,
                   dynamic_ncols=True, leave=True,
                   bar_format="{l_bar}{bar}| {n:.4g}/{total:.4g} s [{elapsed}<{remaining}"
                              "{postfix}]")
        steps = max(1, math.ceil(duration / interval - 1e-9))
        changes = [] if rain is None else [(float(t), value) for t, value in rain]
        if any(b[0] <= a[0] for a, b in zip(changes, changes[1:])):
            raise ValueError("rain: the times of the schedule must increase")
        for k, (_, value) in enumerate(changes):  # bad values refused before the run
            node_parameter(f"rain[{k}]", value, flow.grid, 0.0)
        done = 0.0
        try:
            for k in range(1, steps + 1):
                target = duration if k == steps else k * interval
                while changes and changes[0][0] < target * (1.0 + 1e-12):
                    at, value = changes.pop(0)
                    if at > done:  # run to the change, then change the rain
                        flow.run_one_step(at - done)
                        bar.update(at - done)
                        done = at
                    flow.rainfall_intensity = value
                if target > done:
                    flow.run_one_step(target - done)
                    bar.update(target - done)
                done = target
                self.record()
                bar.set_postfix_str(f"{flow.number_of_particles} particles, "
                                    f"{_moving_volume(flow):.4g} m3 moving")
                if until_rest and _at_rest(flow, speed):
                    break
        finally:
            bar.close()
        return done

    def to_dataset(self):
        """The snapshots as an :class:`xarray.Dataset`.

        Returns
        -------
        xarray.Dataset
            Node fields with dimensions ``(time, y, x)``; ``number_of_particles``
            and the budget terms with dimension ``time``; ``status_at_node``
            with ``(y, x)``; coordinates ``time`` (s), ``y`` and ``x`` (m, the
            node coordinates).
        """
        flow = self._flow
        grid = flow.grid
        shape = grid.shape
        coords = {"time": ("time", np.array(self._times, dtype=float),
                           time_attributes(self._reference_time)),
                  **map_coordinates(grid)}
        n = len(self._times)
        closed = (np.asarray(grid.status_at_node) == NodeStatus.CLOSED).reshape(shape)
        data = {}
        for name in self._fields:
            values = (np.stack(self._snapshots[name]) if n
                      else np.empty((0,) + tuple(shape)))
            if values.dtype.kind == "f":
                values = np.where(closed, np.nan, values)  # missing, not -9999 elevations
            attrs = field_attributes(grid, name)
            if self._crs is not None:
                attrs["grid_mapping"] = GRID_MAPPING
            data[name] = (("time", "y", "x"), values, attrs)
        data["number_of_particles"] = (
            "time", np.array(self._particles, dtype=np.int32),
            {"units": "1", "long_name": "number of moving particles"},
        )
        for key, values in self._budget.items():
            material, term = key.split("_", 1)
            units = "1" if term == "relative_error" else "m3"
            data[key] = ("time", np.array(values, dtype=float),
                         {"units": units, "long_name": f"{material} {_BUDGET_DOC[term]}"})
        for key, values in self._section.items():
            data[key] = ("time", np.array(values, dtype=float),
                         {"units": "m3", "long_name": _SECTION_DOC[key]})
        data.update(map_variables(grid, self._crs))
        attrs = global_attributes("Debris-flow run recorded by landlab_debris", "recorded")
        attrs["component"] = type(flow).__name__
        attrs["node_spacing"] = float(grid.dx)
        for name in ("manning_n", "critical_slope", "diffusion_coefficient",
                     "max_concentration", "particle_spacing", "particle_height",
                     "grav_accel", "courant_number", "water_density", "sediment_density",
                     "pressure_model", "hydraulic_radius", "gravity_model",
                     "critical_slope_relation", "arrival_depth"):
            if hasattr(flow, name):
                value = attribute_value(getattr(flow, name))
                if value is not None:
                    attrs[name] = value
        return xr.Dataset(data, coords=coords, attrs=attrs)


def _require_positive(name, value):
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name}: expected a number, got {type(value).__name__}")
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"{name}: must be finite and > 0, got {value!r}")


def _moving_volume(flow):
    volume = getattr(flow, "moving_volume", None)
    return float(volume) if volume is not None else float("nan")


def _at_rest(flow, speed):
    if hasattr(flow, "at_rest"):
        return bool(flow.at_rest(speed))
    return False


def _is_tty(stream):
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


def run_and_record(flow, duration, interval, fields=None, progress=None, *, until_rest=False,
                   speed=None, crs=None, reference_time=None, rain=None):
    """Run ``flow`` for ``duration`` seconds and return snapshots every ``interval``.

    Parameters
    ----------
    flow : DebrisFlowParticles
        The component, ready to run.
    duration : float
        Time to run (s).
    interval : float
        Time between snapshots (s); ``flow.run_one_step(interval)`` is called
        ``ceil(duration / interval)`` times (the last step shortened to end
        at ``duration``).
    fields : sequence of str, optional
        Node fields to record; see :class:`Recorder`.
    progress : bool, optional
        Show a progress bar on stderr; by default, when stderr is a terminal.
    until_rest, speed : optional
        Stop at the first snapshot at which the flow is at rest; see
        :meth:`Recorder.run`.
    crs, reference_time : optional
        See :class:`Recorder`.
    rain : optional
        A rain schedule, ``(time, intensity)`` pairs; see :meth:`Recorder.run`.

    Returns
    -------
    xarray.Dataset
        See :meth:`Recorder.to_dataset`. The first snapshot is the state
        before the run.

    Examples
    --------
    >>> from landlab_debris import DebrisFlowParticles
    >>> from landlab_debris.workflows.synthetic import landslide, valley
    >>> grid = valley((30, 12), 5.0)
    >>> _ = landslide(grid, (25.0, 110.0), 12.0, 2.0)
    >>> flow = DebrisFlowParticles(grid, critical_slope=0.15)
    >>> ds = run_and_record(flow, 5.0, 2.0, progress=False)
    >>> ds["time"].values.tolist()
    [0.0, 2.0, 4.0, 5.0]
    >>> int(ds["number_of_particles"][0]), bool(ds["number_of_particles"][1] > 0)
    (0, True)
    """
    recorder = Recorder(flow, fields=fields, interval=interval, crs=crs,
                        reference_time=reference_time)
    recorder.run(duration, interval=interval, progress=progress, until_rest=until_rest,
                 speed=speed, rain=rain)
    return recorder.to_dataset()


def write_netcdf(dataset, path, engine=None):
    """Write a dataset to a NetCDF file.

    Parameters
    ----------
    dataset : xarray.Dataset
        For example the result of :func:`run_and_record`.
    path : str or path-like
        The file to write.
    engine : {"netcdf4", "scipy"}, optional
        The xarray backend. By default ``netcdf4`` (NetCDF-4, compressed)
        when the ``netCDF4`` package is installed, else ``scipy``
        (NetCDF-3, uncompressed).

    Returns
    -------
    path
        The ``path`` given.
    """
    if engine is None:
        try:
            import netCDF4  # noqa: F401

            engine = "netcdf4"
        except ImportError:
            engine = "scipy"
    encoding = {}
    if engine in ("netcdf4", "h5netcdf"):
        encoding = {name: {"zlib": True, "complevel": 4}
                    for name, var in dataset.data_vars.items() if var.ndim >= 2}
    # CF 2.5.1: a coordinate variable has no missing values, hence no _FillValue
    for name in dataset.coords:
        if name in dataset.dims:
            encoding.setdefault(name, {})["_FillValue"] = None
    # CF 1.8 (2.2) knows no 64-bit integers: counts and member numbers as int32
    limit = np.iinfo(np.int32)
    for name, var in dataset.variables.items():
        if var.dtype.kind in "iu" and var.dtype.itemsize > 4:
            if var.size and (int(var.min()) < limit.min or int(var.max()) > limit.max):
                raise ValueError(f"{name}: integers beyond 32 bits cannot be written in "
                                 f"CF-1.8 NetCDF")
            encoding.setdefault(name, {})["dtype"] = "int32"
    dataset.to_netcdf(path, engine=engine, encoding=encoding)
    return path
