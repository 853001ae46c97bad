"""Recording a run as a time series: node fields and budgets in an xarray Dataset.

:class:`Recorder` takes snapshots of a :class:`~landlab_debris.DebrisFlowParticles`
run: the node fields as arrays of dimensions ``(time, y, x)``, with the units
and descriptions of the component's ``_info`` as attributes, and, at each
time, the number of moving particles and the soil and water budgets
(:attr:`DebrisFlowParticles.budget`). :func:`run_and_record` runs a component
for a given duration and records it every ``interval`` seconds;
:func:`write_netcdf` stores the result.

Budget variables are named ``<material>_<term>``, e.g. ``soil_moving``,
``soil_bed``, ``soil_outflow``, ``water_relative_error``; the terms are those
of :class:`~landlab_debris.budget.VolumeBudget`.
"""

import dataclasses
import math
import numbers
import sys
import time as _time

import numpy as np
import xarray as xr
from landlab import Component

from .budget import VolumeBudget
from .component import DebrisFlowParticles

__all__ = ["Recorder", "run_and_record", "write_netcdf", "ProgressBar", "DEFAULT_FIELDS"]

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
    "added": "volume that entered the flow from outside (surface water)",
    "external": "net change of the bed made by other components",
    "released": "cumulative volume released from the bed",
    "entrained": "cumulative volume entrained from the bed",
    "deposited": "cumulative volume deposited on the bed",
    "imbalance": "moving + bed + outflow - (initial_bed + added + external)",
    "relative_error": "|imbalance| relative to everything that entered the stores",
}


class ProgressBar:
    """A one-line text progress bar, redrawn in place on a stream (stderr by default).

    Parameters
    ----------
    total : float
        The value at 100 %.
    width : int, optional
        Number of characters of the bar.
    stream : file-like, optional
        Where to write; ``sys.stderr`` by default.

    Examples
    --------
    >>> import io
    >>> out = io.StringIO()
    >>> bar = ProgressBar(10.0, width=10, stream=out)
    >>> bar.update(5.0, "n = 3")
    >>> bar.close()
    >>> out.getvalue().splitlines()[-1].startswith("[#####     ]  50%")
    True
    """

    def __init__(self, total, width=30, stream=None):
        self.total = float(total)
        self.width = int(width)
        self.stream = sys.stderr if stream is None else stream
        self._start = _time.perf_counter()
        self._last_length = 0

    def update(self, value, message=""):
        """Redraw the bar at ``value`` (of ``total``), with an optional message."""
        fraction = 1.0 if self.total <= 0.0 else min(max(value / self.total, 0.0), 1.0)
        filled = int(round(fraction * self.width))
        elapsed = _time.perf_counter() - self._start
        line = (f"[{'#' * filled}{' ' * (self.width - filled)}] {100 * fraction:3.0f}%"
                f"  {elapsed:6.1f} s")
        if message:
            line += f"  {message}"
        pad = max(self._last_length - len(line), 0)
        self.stream.write("\r" + line + " " * pad)
        self.stream.flush()
        self._last_length = len(line)

    def close(self):
        """End the line."""
        self.stream.write("\n")
        self.stream.flush()


def _field_attrs(grid, name):
    """Units and long name of a node field: from the component's _info, else the grid."""
    if name in DebrisFlowParticles._info:
        return {
            "units": DebrisFlowParticles.var_units(name),
            "long_name": DebrisFlowParticles.var_definition(name),
        }
    attrs = {}
    units = grid.at_node.units.get(name) if hasattr(grid.at_node, "units") else None
    if units and units != "?":
        attrs["units"] = str(units)
    attrs["long_name"] = name.replace("__", " ").replace("_", " ")
    return attrs


def _attr_value(value):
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

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_debris import DebrisFlowParticles
    >>> from landlab_debris.synthetic import landslide, valley
    >>> grid = valley((30, 12), 5.0)
    >>> _ = landslide(grid, (25.0, 110.0), 12.0, 2.0)
    >>> flow = DebrisFlowParticles(grid, critical_slope=0.15)
    >>> recorder = Recorder(flow, interval=2.0)
    >>> recorder.run(4.0, progress=False)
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

    def __init__(self, flow, fields=None, interval=None):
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
        self._times = []
        self._snapshots = {name: [] for name in self._fields}
        self._particles = []
        self._budget = {f"{m}_{t}": [] for m in ("soil", "water") for t in _BUDGET_TERMS}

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

    def run(self, duration, interval=None, progress=None):
        """Run the component for ``duration`` seconds, recording every ``interval``.

        A snapshot is taken first unless one exists at the current time, then
        one after every call to ``flow.run_one_step``. The last step is
        shortened if ``duration`` is not a multiple of ``interval``.

        Parameters
        ----------
        duration : float
            Time to run (s), > 0.
        interval : float, optional
            Time between snapshots (s); defaults to the recorder's interval,
            else to ``duration``.
        progress : bool, optional
            Show a text progress bar on stderr; by default, when stderr is a
            terminal.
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
        bar = ProgressBar(duration) if progress else None
        if bar is not None:
            bar.update(0.0, f"t = 0 s  {flow.number_of_particles} particles")
        steps = max(1, math.ceil(duration / interval - 1e-9))
        done = 0.0
        for k in range(1, steps + 1):
            target = duration if k == steps else k * interval
            flow.run_one_step(target - done)
            done = target
            self.record()
            if bar is not None:
                bar.update(done, f"t = {done:g} s  {flow.number_of_particles} particles")
        if bar is not None:
            bar.close()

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
        x = grid.x_of_node.reshape(shape)[0, :].copy()
        y = grid.y_of_node.reshape(shape)[:, 0].copy()
        coords = {
            "time": ("time", np.array(self._times, dtype=float),
                     {"units": "s", "long_name": "time since the component was created"}),
            "y": ("y", y, {"units": "m", "long_name": "y of node"}),
            "x": ("x", x, {"units": "m", "long_name": "x of node"}),
        }
        n = len(self._times)
        data = {}
        for name in self._fields:
            values = (np.stack(self._snapshots[name]) if n
                      else np.empty((0,) + tuple(shape)))
            data[name] = (("time", "y", "x"), values, _field_attrs(grid, name))
        data["number_of_particles"] = (
            "time", np.array(self._particles, dtype=np.int32),
            {"units": "1", "long_name": "number of moving particles"},
        )
        for key, values in self._budget.items():
            material, term = key.split("_", 1)
            units = "1" if term == "relative_error" else "m3"
            data[key] = ("time", np.array(values, dtype=float),
                         {"units": units, "long_name": f"{material} {_BUDGET_DOC[term]}"})
        data["status_at_node"] = (
            ("y", "x"), np.asarray(grid.status_at_node, dtype=np.int8).reshape(shape),
            {"long_name": "Landlab node status (0 core, 1 fixed value, 2 fixed gradient, "
                          "3 looped, 4 closed)"},
        )
        attrs = {
            "title": "Debris-flow run recorded by landlab_debris",
            "component": type(flow).__name__,
            "node_spacing": float(grid.dx),
            "source": f"landlab_debris {_version()}",
        }
        for name in ("manning_n", "critical_slope", "diffusion_coefficient",
                     "max_concentration", "particle_spacing", "particle_height",
                     "grav_accel", "courant_number", "water_density", "sediment_density",
                     "pressure_model", "hydraulic_radius", "gravity_model",
                     "critical_slope_relation"):
            if hasattr(flow, name):
                value = _attr_value(getattr(flow, name))
                if value is not None:
                    attrs[name] = value
        return xr.Dataset(data, coords=coords, attrs=attrs)


def _require_positive(name, value):
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name}: expected a number, got {type(value).__name__}")
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"{name}: must be finite and > 0, got {value!r}")


def _version():
    from . import __version__

    return __version__


def _is_tty(stream):
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


def run_and_record(flow, duration, interval, fields=None, progress=None):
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
        Show a text progress bar on stderr; by default, when stderr is a
        terminal.

    Returns
    -------
    xarray.Dataset
        See :meth:`Recorder.to_dataset`. The first snapshot is the state
        before the run.

    Examples
    --------
    >>> from landlab_debris import DebrisFlowParticles
    >>> from landlab_debris.synthetic import landslide, valley
    >>> grid = valley((30, 12), 5.0)
    >>> _ = landslide(grid, (25.0, 110.0), 12.0, 2.0)
    >>> flow = DebrisFlowParticles(grid, critical_slope=0.15)
    >>> ds = run_and_record(flow, 5.0, 2.0, progress=False)
    >>> ds["time"].values.tolist()
    [0.0, 2.0, 4.0, 5.0]
    >>> int(ds["number_of_particles"][0]), bool(ds["number_of_particles"][1] > 0)
    (0, True)
    """
    recorder = Recorder(flow, fields=fields, interval=interval)
    recorder.run(duration, interval=interval, progress=progress)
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
    encoding = None
    if engine in ("netcdf4", "h5netcdf"):
        encoding = {name: {"zlib": True, "complevel": 4}
                    for name, var in dataset.data_vars.items() if var.ndim >= 2}
    dataset.to_netcdf(path, engine=engine, encoding=encoding)
    return path
