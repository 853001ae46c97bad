"""The members' maps reduced to probabilities: an :class:`xarray.Dataset` in CF conventions.

:func:`reduce_members` turns the results of the members
(:func:`~landlab_debris.ensemble.run.run_members`) into maps over the
members that ran to the end:

- ``probability_of_depth_exceedance`` (``depth_threshold``, y, x): the
  fraction of members whose largest flow depth exceeded (>) each threshold;
- ``probability_of_speed_exceedance`` (``speed_threshold``, y, x): likewise
  for the largest speed;
- ``probability_reached`` (y, x): the fraction whose largest depth reached
  the base's ``runout_depth`` (>=), the definition of the runout length;
- ``deposit_thickness_mean`` and ``deposit_thickness_quantile``
  (``quantile``, y, x), and ``erosion_depth_mean``;

and a table along ``member``: each member's parameters, its figures
(runout length, runout along the path, released, entrained, deposited,
eroded, outflow and delivered volumes, growth factor, largest depth and
speed, travel angle, ...), ``failed`` and ``error``. Closed nodes are NaN.
:func:`write_netcdf <landlab_debris.io.write_netcdf>` writes it.
"""

import numbers

import numpy as np
import xarray as xr

__all__ = ["reduce_members", "DEPTH_THRESHOLDS", "SPEED_THRESHOLDS", "QUANTILES"]

#: Default thresholds of the largest flow depth (m).
DEPTH_THRESHOLDS = (0.1, 0.5, 1.0, 2.0)
#: Default thresholds of the largest speed (m/s).
SPEED_THRESHOLDS = (0.5, 1.0, 2.0, 5.0)
#: Default quantiles of the deposit thickness.
QUANTILES = (0.05, 0.5, 0.95)

#: Figures of each member in the table: name to (units, long name).
TABLE = {
    "runout_length": ("m", "runout length: top of the release to the farthest node reached"),
    "path_runout_length": ("m", "runout along the path: along the given path (AIMEC-style), "
                                "else along the member's own flow path over its footprint"),
    "released_volume": ("m3", "released volume"),
    "entrained_volume": ("m3", "entrained volume (soil and water taken from the bed)"),
    "deposited_volume": ("m3", "deposited volume"),
    "eroded_volume": ("m3", "eroded volume"),
    "outflow_volume": ("m3", "volume that left through open boundaries"),
    "delivered_volume": ("m3", "delivered volume: deposited + outflow + still moving"),
    "growth_factor": ("1", "growth factor: delivered / released volume"),
    "max_flow_depth": ("m", "largest flow depth"),
    "max_speed": ("m/s", "largest speed"),
    "drop_height": ("m", "drop from the top of the release to the farthest node reached"),
    "travel_angle": ("degree", "travel angle"),
    "simulated_time": ("s", "simulated time"),
    "soil_relative_error": ("1", "soil budget relative error"),
    "wall_time": ("s", "wall time of the member's run"),
}


def _thresholds(name, values, high=None):
    if isinstance(values, numbers.Real):
        values = [values]
    try:
        array = np.asarray(values, dtype=float).ravel()
    except (TypeError, ValueError):
        raise TypeError(f"{name}: expected a sequence of numbers") from None
    if array.size == 0:
        raise ValueError(f"{name}: give at least one value")
    if not np.all(np.isfinite(array)) or np.any(array < 0.0) or (
            high is not None and np.any(array > high)):
        bound = f"in [0, {high:g}]" if high is not None else ">= 0"
        raise ValueError(f"{name}: values must be finite and {bound}")
    return np.unique(array)


def reduce_members(base, results, *, depth_thresholds=DEPTH_THRESHOLDS,
                   speed_thresholds=SPEED_THRESHOLDS, quantiles=QUANTILES):
    """Probability maps, deposit statistics and the member table of an ensemble.

    Parameters
    ----------
    base : Base
        The ensemble's base.
    results : sequence of MemberResult
        From :func:`~landlab_debris.ensemble.run.run_members`.
    depth_thresholds : sequence of float, optional
        Largest flow depths (m) whose exceedance is mapped.
    speed_thresholds : sequence of float, optional
        Largest speeds (m/s) whose exceedance is mapped.
    quantiles : sequence of float, optional
        Quantiles (in [0, 1]) of the deposit thickness mapped.

    Returns
    -------
    xarray.Dataset
        See the module's description; attributes ``members`` (how many),
        ``members_completed`` and ``members_failed``.

    Examples
    --------
    >>> from landlab_debris.ensemble import Base, run_members, table_members
    >>> from landlab_debris.workflows.synthetic import landslide, valley
    >>> grid = valley((30, 12), 5.0)
    >>> _ = landslide(grid, (27.5, 110.0), 12.0, 2.0)
    >>> base = Base.from_grid(grid, duration=2.0, particle_height=1.0, relaxation_steps=30)
    >>> table = table_members({"critical_slope": [0.2, 0.3, -1.0]})
    >>> ds = reduce_members(base, run_members(base, table, scheduler="synchronous"),
    ...                     depth_thresholds=[0.5, 1.0])
    >>> ds["probability_of_depth_exceedance"].dims
    ('depth_threshold', 'y', 'x')
    >>> ds.attrs["members_completed"], ds["failed"].values.tolist()
    (2, [0, 0, 1])
    >>> str(ds["error"].values[2]).startswith("ValueError: critical_slope")
    True
    """
    from ..io.cf import cf_crs, global_attributes, map_coordinates, map_variables

    depth_thresholds = _thresholds("depth_thresholds", depth_thresholds)
    speed_thresholds = _thresholds("speed_thresholds", speed_thresholds)
    quantiles = _thresholds("quantiles", quantiles, high=1.0)
    results = list(results)
    if not results:
        raise ValueError("results: no members")
    grid = base.grid()
    good = [r for r in results if r.ok]
    counts = _count_maps(base, good, depth_thresholds, speed_thresholds)
    completed = len(good)
    crs = cf_crs(base.crs)
    data = _probability_maps(base, grid, counts, completed, quantiles, crs)
    data.update(map_variables(grid, crs))
    data.update(_table(results))
    coords = {
        "depth_threshold": ("depth_threshold", depth_thresholds,
                            {"units": "m", "long_name": "largest flow depth threshold"}),
        "speed_threshold": ("speed_threshold", speed_thresholds,
                            {"units": "m/s", "long_name": "largest speed threshold"}),
        "quantile": ("quantile", quantiles, {"units": "1", "long_name": "quantile"}),
        "member": ("member", np.array([r.member for r in results], dtype=np.int64),
                   {"long_name": "member number"}),
        **map_coordinates(grid),
    }
    attrs = global_attributes("Debris-flow ensemble reduced by landlab_debris", "reduced")
    attrs.update(members=len(results), members_completed=completed,
                 members_failed=len(results) - completed, runout_depth=base.runout_depth,
                 node_spacing=base.spacing, base_fingerprint=base.fingerprint)
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _count_maps(base, good, depth_thresholds, speed_thresholds):
    """Per node, over the completed members: exceedance counts, reached, erosion, deposits."""
    n = base.status.size
    depth_count = np.zeros((depth_thresholds.size, n))
    speed_count = np.zeros((speed_thresholds.size, n))
    reached = np.zeros(n)
    erosion = np.zeros(n)
    deposits = np.empty((len(good), n))
    for k, result in enumerate(good):  # counts as they come: one member's maps at a time
        maps = result.maps
        depth_count += maps["max_flow_depth"][None, :] > depth_thresholds[:, None]
        speed_count += maps["max_speed"][None, :] > speed_thresholds[:, None]
        reached += maps["max_flow_depth"] >= base.runout_depth
        erosion += maps["erosion_depth"]
        deposits[k] = maps["deposit_thickness"]
    return {"depth": depth_count, "speed": speed_count, "reached": reached,
            "erosion": erosion, "deposits": deposits}


def _probability_maps(base, grid, counts, completed, quantiles, crs):
    """The maps of the dataset: probabilities, deposit statistics, mean erosion, terrain."""
    shape = grid.shape
    n = grid.number_of_nodes
    closed = base.closed

    def as_map(values):
        values = np.where(closed, np.nan, values)
        return values.reshape(values.shape[:-1] + shape)

    def share(count):
        return as_map(count / completed if completed else np.full(count.shape, np.nan))

    if completed:
        deposit_quantiles = np.quantile(counts["deposits"], quantiles, axis=0)
        deposit_mean = counts["deposits"].mean(axis=0)
    else:
        deposit_quantiles = np.full((quantiles.size, n), np.nan)
        deposit_mean = np.full(n, np.nan)
    mapping = {"grid_mapping": "spatial_ref"} if crs is not None else {}
    yx = ("y", "x")
    return {
        "probability_of_depth_exceedance": (("depth_threshold",) + yx, share(counts["depth"]), {
            "units": "1", "long_name": "probability that the largest flow depth exceeds the "
                                       "threshold", **mapping}),
        "probability_of_speed_exceedance": (("speed_threshold",) + yx, share(counts["speed"]), {
            "units": "1", "long_name": "probability that the largest speed exceeds the "
                                       "threshold", **mapping}),
        "probability_reached": (yx, share(counts["reached"]), {
            "units": "1", "long_name": f"probability that the largest flow depth reaches "
                                       f"{base.runout_depth:g} m", **mapping}),
        "deposit_thickness_mean": (yx, as_map(deposit_mean), {
            "units": "m", "long_name": "mean deposit thickness over the members", **mapping}),
        "deposit_thickness_quantile": (("quantile",) + yx, as_map(deposit_quantiles),
                                       {"units": "m", "long_name": "quantile of the deposit "
                                                                   "thickness", **mapping}),
        "erosion_depth_mean": (yx, share(counts["erosion"]), {
            "units": "m", "long_name": "mean erosion depth over the members", **mapping}),
        "topographic__elevation": (yx, as_map(base.fields["topographic__elevation"]), {
            "units": "m", "standard_name": "surface_altitude",
            "long_name": "land surface elevation of the base", **mapping}),
    }


def _table(results):
    """The member table: parameters, figures, failures, along ``member``."""
    from .members import FACTORS

    names = []
    for result in results:
        names.extend(k for k in result.parameters if k not in names)
    data = {}
    for name in names:
        values = [r.parameters.get(name, np.nan) for r in results]
        kind = "scaling of the base's input" if name in FACTORS else "keyword of the component"
        data[name] = ("member", np.asarray(values, dtype=float),
                      {"long_name": f"member parameter: {name} ({kind})"})
    for name, (units, long_name) in TABLE.items():
        values = [r.summary.get(name, np.nan) if r.ok else np.nan for r in results]
        data[name] = ("member", np.asarray(values, dtype=float),
                      {"units": units, "long_name": long_name})
    data["attempts"] = ("member", np.array([r.attempts for r in results], dtype=np.int32),
                        {"long_name": "times the member was run (0: read from its file)"})
    data["failed"] = ("member", np.array([0 if r.ok else 1 for r in results], dtype=np.int8),
                      {"long_name": "whether the member failed",
                       "flag_values": np.array([0, 1], dtype=np.int8),
                       "flag_meanings": "completed failed"})
    data["error"] = ("member", np.array([r.error or "" for r in results], dtype=object),
                     {"long_name": "why the member failed (empty if it did not)"})
    return data
