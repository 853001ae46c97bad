"""What every member of an ensemble shares, and one member's run on it.

:class:`Base` holds the grid's input fields and node status, the
component's keywords, how long to run and what counts as reached: everything
a member needs but its own parameters. It is small to pickle (arrays, numbers
and a WKT string), so that it is sent to each worker once.
:func:`run_member` builds a fresh grid and component from it with a
member's parameters, runs the event and returns the event maps and the
summary, nothing of the particles' history.
"""

import hashlib
import json
import math
import numbers
import time
from dataclasses import dataclass, field

import numpy as np
from landlab import NodeStatus

from .paths import along_and_across, steepest_descent_path  # noqa: F401

__all__ = ["Base", "run_member", "MAPS"]

#: The event maps a member returns: name in the results to node field.
MAPS = {
    "max_flow_depth": "debris_flow__max_flow_depth",
    "max_speed": "debris_flow__max_speed",
    "deposit_thickness": "debris_flow__deposit_thickness",
    "erosion_depth": "debris_flow__erosion_depth",
}

_RELEASE = "debris_flow__release_thickness"
_RAIN = "rainfall__flux"


def _input_fields():
    from ..component.debris_flow_particles import DebrisFlowParticles

    return tuple(name for name, info in DebrisFlowParticles._info.items()
                 if "in" in info["intent"])


def _positive(name, value, *, allow_none=False):
    if value is None and allow_none:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name}: expected a number, got {type(value).__name__}")
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"{name}: must be finite and > 0, got {value!r}")
    return float(value)


@dataclass(frozen=True, eq=False)
class Base:
    """The inputs every member shares.

    Build it with :meth:`from_grid` or :meth:`from_case` rather than
    directly.

    Attributes
    ----------
    shape, spacing, xy_of_lower_left :
        The raster grid.
    status : ndarray of int8
        ``status_at_node``.
    fields : dict
        The component's input node fields (``topographic__elevation``,
        ``soil__depth``, ``debris_flow__release_thickness``, ...).
    keywords : dict
        Keywords of :class:`~landlab_debris.DebrisFlowParticles` (numbers,
        strings or one value per node).
    cumulative_rain : ndarray or None
        Rain fallen at once at t = 0 (mm per node), for ``add_rainfall``.
    duration, until_rest, max_time, rest_speed, interval :
        How each member runs: ``duration`` seconds, or until at rest
        (at most ``max_time``), in calls of ``interval`` seconds.
    runout_depth : float
        Largest flow depth (m) from which a node counts as reached.
    path : ndarray of shape (n, 2)
        The path (x, y) along which the AIMEC-style runout is measured; empty
        (shape (0, 2)) for each member's own flow path.
    path_width : float
        Nodes farther than half of it from the path are left out of the
        runout along the path.
    crs : str or None
        The CRS as WKT.
    """

    shape: tuple
    spacing: float
    xy_of_lower_left: tuple
    status: np.ndarray
    fields: dict
    keywords: dict
    cumulative_rain: object
    duration: object
    until_rest: bool
    max_time: object
    rest_speed: object
    interval: float
    runout_depth: float
    path: np.ndarray
    path_width: float
    crs: object
    _cache: dict = field(default_factory=dict, repr=False)

    @classmethod
    def from_grid(cls, grid, *, duration=None, until_rest=False, max_time=None,
                  rest_speed=None, interval=None, runout_depth=0.1, path=None,
                  path_width=None, crs=None, cumulative_rain=None, **keywords):
        """The base of an ensemble from a grid ready for the component.

        Parameters
        ----------
        grid : RasterModelGrid
            With ``topographic__elevation``, ``soil__depth`` and the other
            input fields of the component that the members share (copied).
        duration : float, optional
            Each member runs this long (s); or give ``until_rest``.
        until_rest : bool, optional
            Run until nothing moves, for at most ``max_time`` seconds.
        max_time, rest_speed : float, optional
            See :meth:`~landlab_debris.DebrisFlowParticles.at_rest`.
        interval : float, optional
            Length of each call of ``run_one_step`` (s); by default 5 (as in
            ``landlab-debris run``) or the duration if shorter.
        runout_depth : float, optional
            Depth (m) from which a node counts as reached.
        path : array_like of shape (n, 2), optional
            A polyline (x, y) from the source down the valley, along which
            every member's runout is measured; by default each member's own
            flow path (:func:`landlab_debris.io.summary.flow_path`), which
            follows the flow where it went rather than a steepest-descent
            line that stops in the first pit.
        path_width : float, optional
            Width (m) of the band around the path that counts for the runout
            along it; by default the whole grid.
        crs : optional
            The grid's CRS (anything pyproj reads), for the NetCDF.
        cumulative_rain : float or array_like, optional
            Rain fallen at once at t = 0 (mm).
        **keywords
            Keywords of :class:`~landlab_debris.DebrisFlowParticles`.

        Returns
        -------
        Base

        Examples
        --------
        >>> from landlab_debris.workflows.synthetic import landslide, valley
        >>> grid = valley((30, 12), 5.0)
        >>> _ = landslide(grid, (27.5, 110.0), 12.0, 2.0)
        >>> base = Base.from_grid(grid, duration=10.0, critical_slope=0.2)
        >>> base.interval, round(base.released, 1)
        (5.0, 452.8)
        >>> Base.from_grid(grid, duration=10.0, friction=0.2)
        Traceback (most recent call last):
        ...
        ValueError: friction: not a keyword of DebrisFlowParticles
        """
        from landlab import RasterModelGrid

        from ..component.debris_flow_particles import keyword_defaults

        if not isinstance(grid, RasterModelGrid):
            raise TypeError(f"grid: expected a RasterModelGrid, got {type(grid).__name__}")
        for name in ("topographic__elevation", "soil__depth"):
            if name not in grid.at_node:
                raise ValueError(f"{name}: required node field is missing from the grid")
        allowed = keyword_defaults()
        for name in keywords:
            if name not in allowed:
                raise ValueError(f"{name}: not a keyword of DebrisFlowParticles")
        if not isinstance(until_rest, bool):
            raise TypeError("until_rest: expected True or False")
        if until_rest:
            if duration is not None:
                raise ValueError("duration: give either duration or until_rest, not both")
            max_time = _positive("max_time", max_time)
            span = max_time
        else:
            duration = _positive("duration", duration)
            for name, value in (("max_time", max_time), ("rest_speed", rest_speed)):
                if value is not None:
                    raise ValueError(f"{name}: only with until_rest=True")
            span = duration
        if rest_speed is not None:
            if isinstance(rest_speed, bool) or not isinstance(rest_speed, numbers.Real) or (
                    not rest_speed >= 0.0):
                raise ValueError(f"rest_speed: must be a number >= 0, got {rest_speed!r}")
            rest_speed = float(rest_speed)
        interval = min(_positive("interval", interval, allow_none=True) or 5.0, span)
        runout_depth = _positive("runout_depth", runout_depth)
        n = grid.number_of_nodes
        fields = {name: np.array(grid.at_node[name], dtype=float)
                  for name in _input_fields() if name in grid.at_node}
        if cumulative_rain is not None:
            cumulative_rain = np.broadcast_to(np.asarray(cumulative_rain, dtype=float),
                                              (n,)).copy()
            if np.any(~np.isfinite(cumulative_rain)) or np.any(cumulative_rain < 0.0):
                raise ValueError("cumulative_rain: must be finite and >= 0")
        keywords = {name: (np.array(value, dtype=float) if np.ndim(value) else value)
                    for name, value in keywords.items()}
        if path is None:  # each member's own flow path (summary.flow_path)
            path = np.empty((0, 2))
        path = np.asarray(path, dtype=float)
        if path.size and (path.ndim != 2 or path.shape[1] != 2 or len(path) < 2
                          or not np.all(np.isfinite(path))):
            raise ValueError("path: expected at least two finite (x, y) points")
        path_width = _positive("path_width", path_width, allow_none=True)
        if path_width is None:
            path_width = math.inf
        if crs is not None and not isinstance(crs, str):
            crs = crs.to_wkt()
        return cls(shape=tuple(int(s) for s in grid.shape), spacing=float(grid.dx),
                   xy_of_lower_left=(float(grid.x_of_node[0]), float(grid.y_of_node[0])),
                   status=np.asarray(grid.status_at_node, dtype=np.int8).copy(),
                   fields=fields, keywords=keywords, cumulative_rain=cumulative_rain,
                   duration=duration, until_rest=until_rest, max_time=max_time,
                   rest_speed=rest_speed, interval=float(interval),
                   runout_depth=runout_depth, path=path, path_width=float(path_width),
                   crs=crs)

    @classmethod
    def from_case(cls, case, **overrides):
        """The base of an ensemble from a loaded case file (:func:`landlab_debris.workflows.case.load_case`).

        Parameters
        ----------
        case : landlab_debris.workflows.case.Case
        **overrides
            Keywords of :meth:`from_grid` that the case does not set
            (``path``, ``path_width``).

        Returns
        -------
        Base
        """
        if getattr(case, "rain_schedule", None) is not None:
            key = "rain.duration" if case.tables["rain"]["duration"] else "rain.hyetograph"
            raise ValueError(f"{key}: a rain schedule is taken by landlab-debris run only, "
                             "not yet by ensemble and calibrate (give a steady "
                             "rain.intensity)")
        run = case.tables["run"]
        timing = ({"until_rest": True, "max_time": run["max_time"],
                   "rest_speed": run["rest_speed"]} if run["until_rest"]
                  else {"duration": run["duration"]})
        return cls.from_grid(case.grid, interval=run["interval"],
                             runout_depth=case.tables["output"]["runout_depth"],
                             crs=case.dem.crs, cumulative_rain=case.cumulative_rain,
                             **timing, **overrides, **case.keywords)

    @property
    def closed(self):
        """Whether each node is closed (no data, no flow)."""
        return self.status == NodeStatus.CLOSED

    @property
    def source(self):
        """The released nodes (bool per node)."""
        return self.fields.get(_RELEASE, np.zeros(self.status.size)) > 0.0

    @property
    def released(self):
        """The volume released by the base (m3), before any ``release_factor``."""
        return float(self.fields.get(_RELEASE, np.zeros(1)).sum() * self.spacing ** 2)

    def grid(self):
        """A new grid with the base's fields and node status."""
        from landlab import RasterModelGrid

        grid = RasterModelGrid(self.shape, xy_spacing=self.spacing,
                               xy_of_lower_left=self.xy_of_lower_left)
        grid.status_at_node[:] = self.status
        for name, values in self.fields.items():
            grid.add_field(name, values.copy(), at="node")
        return grid

    def path_coordinates(self):
        """Distance along the path and from it of every node (m); NaN without a path."""
        if "path" not in self._cache:
            n = self.status.size
            if len(self.path) < 2:
                self._cache["path"] = (np.full(n, np.nan), np.full(n, np.nan))
            else:
                nrows, ncols = self.shape
                x = self.xy_of_lower_left[0] + self.spacing * np.tile(np.arange(ncols), nrows)
                y = self.xy_of_lower_left[1] + self.spacing * np.repeat(np.arange(nrows), ncols)
                self._cache["path"] = along_and_across(x, y, self.path)
        return self._cache["path"]

    @property
    def fingerprint(self):
        """A hash of everything that decides a member's result (hex string)."""
        if "fingerprint" not in self._cache:
            digest = hashlib.sha256()
            scalars = {"shape": self.shape, "spacing": self.spacing,
                       "xy_of_lower_left": self.xy_of_lower_left, "duration": self.duration,
                       "until_rest": self.until_rest, "max_time": self.max_time,
                       "rest_speed": self.rest_speed, "interval": self.interval,
                       "runout_depth": self.runout_depth, "path_width": repr(self.path_width),
                       "keywords": {k: v for k, v in self.keywords.items()
                                    if not isinstance(v, np.ndarray)}}
            digest.update(json.dumps(scalars, sort_keys=True, default=repr).encode())
            arrays = {"status": self.status, "path": self.path, **self.fields,
                      **{f"keyword:{k}": v for k, v in self.keywords.items()
                         if isinstance(v, np.ndarray)}}
            if self.cumulative_rain is not None:
                arrays["cumulative_rain"] = self.cumulative_rain
            for name in sorted(arrays):
                digest.update(name.encode())
                digest.update(np.ascontiguousarray(arrays[name]).tobytes())
            self._cache["fingerprint"] = digest.hexdigest()
        return self._cache["fingerprint"]

    def __getstate__(self):
        state = self.__dict__.copy()
        state["_cache"] = {}
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)


def _member_inputs(base, parameters):
    """The grid and the component's keywords of one member."""
    grid = base.grid()
    keywords = dict(base.keywords)
    rain = None if base.cumulative_rain is None else base.cumulative_rain.copy()
    for name, value in parameters.items():
        if name == "release_factor":
            if not value >= 0.0:
                raise ValueError(f"release_factor: must be >= 0, got {value!r}")
            if _RELEASE in grid.at_node:
                release = grid.at_node[_RELEASE]
                release *= value
                soil = grid.at_node["soil__depth"]
                np.maximum(soil, release, out=soil)  # a deeper failure: the bedrock gives
        elif name == "rain_factor":
            if not value >= 0.0:
                raise ValueError(f"rain_factor: must be >= 0, got {value!r}")
            intensity = keywords.get("rainfall_intensity", 0.0)
            keywords["rainfall_intensity"] = np.multiply(intensity, value)
            if _RAIN in grid.at_node:
                grid.at_node[_RAIN] *= value
            if rain is not None:
                rain *= value
        else:
            keywords[name] = value
    return grid, keywords, rain


def run_member(base, parameters):
    """Run one member: a fresh grid and component from ``base`` with ``parameters``.

    Parameters
    ----------
    base : Base
    parameters : dict
        Name to value (see :func:`~landlab_debris.ensemble.members.varied_names`).

    Returns
    -------
    dict
        ``maps``: the event maps of :data:`MAPS` (one value per node);
        ``summary``: the figures of :func:`landlab_debris.io.summary.event_summary`
        with ``released_volume`` of this member and ``path_runout_length``
        (m): along the base's ``path`` where it has one (AIMEC-style: the
        farthest reached node within the path's band, projected on the path,
        from the path's start), else along the member's own flow path
        (:func:`landlab_debris.io.summary.flow_path`: the shortest line over its
        footprint from the top of the release to the node reached farthest
        along it; left out when nothing was released), and ``wall_time`` (s).

    Examples
    --------
    >>> from landlab_debris.workflows.synthetic import landslide, valley
    >>> grid = valley((30, 12), 5.0)
    >>> _ = landslide(grid, (27.5, 110.0), 12.0, 2.0)
    >>> base = Base.from_grid(grid, duration=4.0, interval=2.0, particle_height=1.0,
    ...                       relaxation_steps=30)
    >>> out = run_member(base, {"critical_slope": 0.2, "release_factor": 1.5})
    >>> round(out["summary"]["released_volume"] / base.released, 6)
    1.5
    >>> bool(out["maps"]["max_flow_depth"].max() > 0.0)
    True
    """
    from ..component.debris_flow_particles import DebrisFlowParticles
    from ..io.netcdf import Recorder
    from ..io.summary import event_summary, flow_path

    start = time.perf_counter()
    grid, keywords, rain = _member_inputs(base, parameters)
    source = grid.at_node[_RELEASE] > 0.0 if _RELEASE in grid.at_node else np.zeros(
        grid.number_of_nodes, dtype=bool)
    released = float(grid.at_node[_RELEASE].sum() * grid.dx * grid.dy) if np.any(
        source) else 0.0
    flow = DebrisFlowParticles(grid, **keywords)
    if rain is not None and np.any(rain > 0.0):
        flow.add_rainfall(rain)
    # the same calls as `landlab-debris run`, so that a member of the case's own
    # parameters gives the maps of that run; no field is recorded
    recorder = Recorder(flow, fields=[])
    recorder.run(base.max_time if base.until_rest else base.duration, interval=base.interval,
                 progress=False, until_rest=base.until_rest, speed=base.rest_speed)
    summary = event_summary(flow, source, released, base.runout_depth)
    # the member table holds numbers: the kind of event, zones and sentences stay out
    summary = {key: value for key, value in summary.items()
               if isinstance(value, numbers.Real) and not isinstance(value, bool)}
    if len(base.path) >= 2:  # the user's path, AIMEC-style
        along, across = base.path_coordinates()
        reached = ((grid.at_node["debris_flow__max_flow_depth"] >= base.runout_depth)
                   & (across <= 0.5 * base.path_width))
        summary["path_runout_length"] = float(along[reached].max()) if np.any(reached) else 0.0
    elif np.any(source):  # the member's own path over its footprint
        summary["path_runout_length"] = flow_path(grid, source, base.runout_depth)[0]
    summary["wall_time"] = time.perf_counter() - start
    maps = {key: np.array(grid.at_node[name], dtype=float) for key, name in MAPS.items()}
    return {"maps": maps, "summary": summary}
