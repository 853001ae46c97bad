"""Ensembles and calibration of a case file: ``landlab-debris ensemble`` and ``calibrate``.

A case file (:mod:`landlab_debris.workflows.case`) describes the base run; two more
tables describe the members::

    [ensemble]
    members = 100                 # how many (--members wins)
    seed = 1                      # fixes the members (--seed wins)
    sampling = "random"           # or "latin" (a Latin hypercube)
    depth_thresholds = [0.1, 0.5, 1.0, 2.0]   # m: P(largest depth > each) is mapped
    speed_thresholds = [0.5, 1.0, 2.0, 5.0]   # m/s
    quantiles = [0.05, 0.5, 0.95]             # of the deposit thickness
    path = [[500.0, 2000.0], [520.0, 900.0]]  # optional: the path of the runout along it,
                                  # or a file of x, y lines ("path.csv"); by default each
                                  # member's own flow path
    path_width = 200.0                        # m, optional: its band

    [ensemble.parameters]         # or: table = "members.csv" (one column per name)
    critical_slope = { distribution = "uniform", low = 0.1, high = 0.3 }
    manning_n = { distribution = "loguniform", low = 0.05, high = 0.2 }
    release_factor = { distribution = "normal", mean = 1.0, sd = 0.2, low = 0.5, high = 1.5 }
    rain_factor = 1.0             # a number: the same for every member

    [calibration]
    observed = "dod.tif"          # the observed DEM of difference (--observed wins)
    threshold = 0.1               # m: smallest change that counts
    tolerance = 0.05              # of the best score: the good candidates

    [calibration.parameters]      # every combination is run
    critical_slope = { low = 0.1, high = 0.3, steps = 5 }
    manning_n = { values = [0.05, 0.1, 0.2] }

    [calibration.weights]         # optional, of the parts of the score
    f1 = 1.0
    deposited = 1.0
    eroded = 1.0
    runout = 1.0

:func:`check_ensemble_tables` checks them when the case is loaded;
:func:`ensemble_case` and :func:`calibrate_case` run them and write the
outputs.
"""

import json
import math
import shutil
from pathlib import Path

import numpy as np

from .schema import CaseError, json_safe, resolve_path
from ..ensemble.calibrate import checked_weights
from ..ensemble.members import LogUniform, Normal, Uniform, grid_members, varied_names

__all__ = ["check_ensemble_tables", "ensemble_case", "calibrate_case", "raster_names"]

_DISTRIBUTIONS = {"uniform": (Uniform, ("low", "high")),
                  "loguniform": (LogUniform, ("low", "high")),
                  "normal": (Normal, ("mean", "sd", "low", "high"))}


def _distribution(key, spec):
    if isinstance(spec, bool) or not isinstance(spec, (int, float, dict)):
        raise CaseError(key, "expected a number or a table with a distribution")
    if not isinstance(spec, dict):
        return float(spec)
    spec = dict(spec)
    name = spec.pop("distribution", None)
    if name not in _DISTRIBUTIONS:
        raise CaseError(f"{key}.distribution", f"must be one of "
                                               f"{', '.join(map(repr, _DISTRIBUTIONS))}, "
                                               f"got {name!r}")
    cls, allowed = _DISTRIBUTIONS[name]
    for extra in spec:
        if extra not in allowed:
            raise CaseError(f"{key}.{extra}", f"unknown key (expected one of "
                                              f"{', '.join(allowed)})")
    try:
        return cls(**spec)
    except TypeError as error:
        message = str(error)
        if "required" in message or "missing" in message:
            missing = [a for a in allowed[:2] if a not in spec]
            raise CaseError(f"{key}.{missing[0] if missing else 'distribution'}",
                            "required") from None
        field, _, rest = message.partition(": ")
        raise CaseError(f"{key}.{field}", rest or message) from None
    except ValueError as error:
        field, _, rest = str(error).partition(": ")
        raise CaseError(f"{key}.{field}", rest) from None


def _values(key, spec):
    if isinstance(spec, list):
        spec = {"values": spec}
    if not isinstance(spec, dict):
        raise CaseError(key, "expected {low, high, steps}, {values = [...]} or an array")
    if "values" in spec:
        if set(spec) != {"values"} or not isinstance(spec["values"], list) or not spec["values"]:
            raise CaseError(key, "give values = [...] alone, a non-empty array of numbers")
        out = spec["values"]
    else:
        for extra in spec:
            if extra not in ("low", "high", "steps"):
                raise CaseError(f"{key}.{extra}", "unknown key (expected low, high, steps or "
                                                  "values)")
        for name in ("low", "high", "steps"):
            if name not in spec:
                raise CaseError(f"{key}.{name}", "required")
        steps = spec["steps"]
        if isinstance(steps, bool) or not isinstance(steps, int) or steps < 1:
            raise CaseError(f"{key}.steps", f"must be an integer >= 1, got {steps!r}")
        out = np.linspace(spec["low"], spec["high"], steps).tolist() if steps > 1 else [
            spec["low"]]
    for k, v in enumerate(out):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise CaseError(f"{key}[{k}]", f"expected a finite number, got {v!r}")
    return [float(v) for v in out]


def _check_names(prefix, parameters):
    names = varied_names()
    for name in parameters:
        if name not in names:
            raise CaseError(f"{prefix}.{name}", "not a parameter a member can vary (a numeric "
                                                "keyword of DebrisFlowParticles, "
                                                "release_factor or rain_factor)")


def check_ensemble_tables(tables, document):
    """Check the ``[ensemble]`` and ``[calibration]`` tables; parse their subtables in place.

    ``ensemble.parameters`` becomes a dict of distributions (or numbers),
    ``calibration.parameters`` a dict of value lists, ``calibration.weights``
    the weights of every part.

    Raises
    ------
    CaseError
        Naming the key.
    """
    ensemble = tables["ensemble"]
    if ensemble["parameters"] is not None and ensemble["table"] is not None:
        raise CaseError("ensemble.table", "give either parameters or table, not both")
    if ensemble["parameters"] is not None:
        if not ensemble["parameters"]:
            raise CaseError("ensemble.parameters", "empty")
        _check_names("ensemble.parameters", ensemble["parameters"])
        ensemble["parameters"] = {name: _distribution(f"ensemble.parameters.{name}", spec)
                                  for name, spec in ensemble["parameters"].items()}
    if any(q > 1.0 for q in ensemble["quantiles"]):
        raise CaseError("ensemble.quantiles", "must be in [0, 1]")
    calibration = tables["calibration"]
    if calibration["parameters"] is not None:
        if not calibration["parameters"]:
            raise CaseError("calibration.parameters", "empty")
        _check_names("calibration.parameters", calibration["parameters"])
        calibration["parameters"] = {
            name: _values(f"calibration.parameters.{name}", spec)
            for name, spec in calibration["parameters"].items()}
    try:
        calibration["weights"] = checked_weights(calibration["weights"])
    except (TypeError, ValueError) as error:
        raise CaseError("calibration.weights", str(error).partition(": ")[2]) from None


def raster_names(dataset, suffix):
    """The rasters written of an ensemble's maps: file name to (variable, index or None).

    Examples
    --------
    >>> import xarray as xr
    >>> ds = xr.Dataset(coords={"depth_threshold": [0.5, 1.0], "speed_threshold": [2.0],
    ...                         "quantile": [0.5]})
    >>> list(raster_names(ds, ".tif"))[:3]
    ['probability_depth_above_0.5m.tif', 'probability_depth_above_1m.tif', 'probability_speed_above_2ms.tif']
    """
    names = {}
    for k, value in enumerate(dataset["depth_threshold"].values):
        names[f"probability_depth_above_{value:g}m{suffix}"] = (
            "probability_of_depth_exceedance", k)
    for k, value in enumerate(dataset["speed_threshold"].values):
        names[f"probability_speed_above_{value:g}ms{suffix}"] = (
            "probability_of_speed_exceedance", k)
    names[f"probability_reached{suffix}"] = ("probability_reached", None)
    names[f"deposit_mean{suffix}"] = ("deposit_thickness_mean", None)
    for k, value in enumerate(dataset["quantile"].values):
        names[f"deposit_q{value:g}{suffix}"] = ("deposit_thickness_quantile", k)
    return names


def _members_of(case, members, seed):
    """The member table of a case: from its distributions or its CSV table."""
    import pandas as pd

    from ..ensemble.members import sample_members, table_members

    table = case.tables["ensemble"]
    if table["table"] is not None:
        path = resolve_path(case.path.parent, table["table"])
        try:
            frame = pd.read_csv(path)
            frame = table_members(frame)
        except FileNotFoundError:
            raise CaseError("ensemble.table", f"no such file: {path}") from None
        except (TypeError, ValueError) as error:
            raise CaseError("ensemble.table", str(error)) from None
        return frame if members is None else frame.iloc[:members]
    if table["parameters"] is None:
        raise CaseError("ensemble.parameters", "required: the distributions of the members "
                                               "(or ensemble.table)")
    return sample_members(table["parameters"], table["members"] if members is None else members,
                          seed=table["seed"] if seed is None else seed,
                          sampling=table["sampling"])


def _read_path(case, value):
    """``ensemble.path``: the points given, or those of a file (x, y a line; CSV or blanks).

    A first line that is not two numbers (a header such as ``x,y``) is skipped.
    """
    if not isinstance(value, str):
        return value
    path = resolve_path(case.path.parent, value)
    try:
        lines = [line.replace(",", " ").split() for line in path.read_text().splitlines()
                 if line.strip() and not line.lstrip().startswith("#")]
    except FileNotFoundError:
        raise CaseError("ensemble.path", f"no such file: {path}") from None
    if lines:
        try:
            [float(v) for v in lines[0]]
        except ValueError:
            lines = lines[1:]  # a header
    try:
        points = [[float(v) for v in line] for line in lines]
    except ValueError as error:
        raise CaseError("ensemble.path", f"{path.name}: {error}") from None
    if len(points) < 2 or any(len(p) != 2 for p in points):
        raise CaseError("ensemble.path", f"{path.name}: expected at least two lines of "
                                         f"x, y")
    if not np.all(np.isfinite(points)):
        raise CaseError("ensemble.path", f"{path.name}: the points must be finite")
    return points


def _base_of(case):
    from ..ensemble.base import Base

    table = case.tables["ensemble"]
    try:
        return Base.from_case(case, path=_read_path(case, table["path"]),
                              path_width=table["path_width"])
    except ValueError as error:
        if case.rain_schedule is None:
            raise
        # the ensemble refuses a rain schedule: said as the case file's error, on its key
        key, _, message = str(error).partition(": ")
        raise CaseError(key, message) from None


def _member_folder(folder, fresh):
    if fresh and folder.exists():
        shutil.rmtree(folder)
    return folder


def _say(stream, text=""):
    if stream is not None:
        print(text, file=stream, flush=True)


def ensemble_case(case, *, members=None, seed=None, scheduler=None, workers=None,
                  fresh=False, stream=None):
    """Run the ensemble of a case and write its outputs.

    Writes into ``case.output``: ``ensemble.nc`` (the maps and the member
    table, CF-1.8, :func:`~landlab_debris.ensemble.reduce_members`),
    ``members.csv`` (the member table), the probability maps as rasters in
    the DEM's format (:func:`raster_names`), ``probability.png``, and one
    file per member in ``members/`` (read back on a later call: the ensemble
    resumes).

    Parameters
    ----------
    case : landlab_debris.workflows.case.Case
    members, seed : int, optional
        Instead of ``ensemble.members`` and ``ensemble.seed``.
    scheduler, workers : optional
        See :func:`~landlab_debris.ensemble.run_members`.
    fresh : bool, optional
        Delete the member files of an earlier call first.
    stream : file-like, optional
        Where to print progress and the summary.

    Returns
    -------
    xarray.Dataset
    """
    from ..io.rasters import write_raster
    from ..io.netcdf import write_netcdf
    from ..io.plot import plot_probability
    from ..ensemble.reduce import reduce_members
    from ..ensemble.run import run_members

    table = case.tables["ensemble"]
    members = _members_of(case, members, seed)
    base = _base_of(case)
    folder = case.output
    folder.mkdir(parents=True, exist_ok=True)
    _say(stream, f"{case.path.name}: {len(members)} members varying "
                 f"{', '.join(members.columns)}; {base.released:,.0f} m3 released by the base.")
    results = run_members(base, members, scheduler=scheduler, workers=workers,
                          folder=_member_folder(folder / "members", fresh), stream=stream)
    maps = reduce_members(base, results, depth_thresholds=table["depth_thresholds"],
                          speed_thresholds=table["speed_thresholds"],
                          quantiles=table["quantiles"])
    maps.attrs["case"] = case.path.name
    files = [write_netcdf(maps, folder / "ensemble.nc")]
    columns = [name for name in maps.data_vars if maps[name].dims == ("member",)]
    maps[columns].to_dataframe().to_csv(folder / "members.csv")
    files.append(folder / "members.csv")
    closed = base.closed
    for name, (variable, index) in raster_names(maps, case.dem.suffix).items():
        values = maps[variable].values if index is None else maps[variable].values[index]
        files.append(write_raster(folder / name, values.ravel(), case.dem, closed=closed))
    plot_probability(maps, folder / "probability.png")
    files.append(folder / "probability.png")
    for path in files:
        _say(stream, f"Wrote {path}")
    _say(stream, "Summary")
    _say(stream, format_ensemble(maps))
    return maps


def format_ensemble(maps):
    """Lines of figures of an ensemble: members, runout and growth factor over them."""
    lines = [f"  members              {maps.attrs['members']:12d}  "
             f"({maps.attrs['members_completed']} completed, {maps.attrs['members_failed']} "
             f"failed)"]
    for name, label, unit in (("runout_length", "runout length", "m"),
                              ("path_runout_length", "runout along path", "m"),
                              ("deposited_volume", "deposited volume", "m3"),
                              ("growth_factor", "growth factor", "")):
        values = maps[name].values
        values = values[np.isfinite(values)]
        if values.size:
            low, mid, high = np.quantile(values, [0.05, 0.5, 0.95])
            lines.append(f"  {label:<20s} {mid:12,.2f} {unit:<3s} (5-95%: {low:,.2f} to "
                         f"{high:,.2f})")
    for member, error in zip(maps["member"].values, maps["error"].values):
        if error:
            lines.append(f"  member {member} failed: {error}")
    return "\n".join(lines)


def calibrate_case(case, *, observed=None, scheduler=None, workers=None, fresh=False,
                   stream=None):
    """Calibrate the parameters of a case against an observed DoD; write the results.

    Writes into ``case.output``: ``calibration.csv`` (every candidate with
    its scores, best first), ``calibration.json`` (the best parameters, the
    good candidates and the spread of their parameters) and one file per
    candidate in ``calibration_members/``.

    Parameters
    ----------
    case : landlab_debris.workflows.case.Case
    observed : str or path-like, optional
        The observed DoD raster, instead of ``calibration.observed``; on the
        DEM's pixels.
    scheduler, workers, fresh, stream : optional
        See :func:`ensemble_case`.

    Returns
    -------
    CalibrationResult
    """
    from ..io.rasters import read_raster, values_at_nodes
    from ..ensemble.calibrate import calibrate

    table = case.tables["calibration"]
    if table["parameters"] is None:
        raise CaseError("calibration.parameters", "required: the values to search")
    if observed is None:
        if table["observed"] is None:
            raise CaseError("calibration.observed", "required (or --observed)")
        observed = resolve_path(case.path.parent, table["observed"])
    try:
        dod = values_at_nodes(read_raster(observed), case.dem)
    except (FileNotFoundError, ValueError) as error:
        raise CaseError("calibration.observed", str(error)) from None
    candidates = grid_members(table["parameters"])
    base = _base_of(case)
    folder = case.output
    folder.mkdir(parents=True, exist_ok=True)
    _say(stream, f"{case.path.name}: {len(candidates)} candidates of "
                 f"{', '.join(candidates.columns)} against {Path(observed).name}.")
    found = calibrate(base, dod, candidates, threshold=table["threshold"],
                      weights=table["weights"], tolerance=table["tolerance"],
                      scheduler=scheduler, workers=workers, stream=stream,
                      folder=_member_folder(folder / "calibration_members", fresh))
    found.table.to_csv(folder / "calibration.csv")
    record = {"case": case.path.name, "observed": str(Path(observed).name),
              "best": found.best,
              "best_scores": {k: float(found.table[k].iloc[0]) for k in
                              ("score", "f1", "deposited_error", "eroded_error",
                               "runout_error")},
              "good": int(len(found.good)), "tolerance": table["tolerance"],
              "spread": {name: found.spread.loc[name].to_dict() for name in found.parameters},
              "constrained": {name: bool(found.constraints.loc[name, "constrained"])
                              for name in found.parameters},
              "warnings": found.warnings}
    (folder / "calibration.json").write_text(json.dumps(json_safe(record), indent=2) + "\n")
    for name in ("calibration.csv", "calibration.json"):
        _say(stream, f"Wrote {folder / name}")
    _say(stream, "Best candidates")
    _say(stream, found.table[found.parameters + ["score", "f1"]].head(5).to_string())
    _say(stream, f"Spread of the {len(found.good)} within {table['tolerance']:g} of the best")
    _say(stream, found.spread.to_string())
    _say(stream, "What the data constrain (the best score at each value of a parameter)")
    _say(stream, found.constraints.to_string())
    for sentence in found.warnings:
        _say(stream, f"warning: {sentence}")
    return found
