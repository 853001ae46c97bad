"""Calibration: the parameters whose run best matches an observed DEM of difference.

:func:`calibrate` runs candidate members (a grid of values,
:func:`~landlab_debris.ensemble.members.grid_members`, or any table) on the
ensemble machinery and scores each against an observed DEM of difference
(DoD: surface after minus before, m; positive where material was laid down,
negative where it was taken away) with :func:`score_member`:

- ``f1``: the F1 score of the changed footprint (nodes where the DoD's
  magnitude is at least ``threshold``), observed against modelled
  (``deposit_thickness - erosion_depth``);
- ``deposited_error`` and ``eroded_error``: the relative errors of the
  deposited and eroded volumes (the positive and negative parts of the DoD
  over the changed nodes);
- ``runout_error``: the relative error of the runout of the changed
  footprint (from the top of the release to the farthest changed node);

and ``score``, their weighted mean with each error taken as ``1 - min(1,
error)``: 1 for a perfect match. It returns every candidate sorted by score,
the best, and the spread (min, max, mean, standard deviation) of the
parameters of the good ones, those within ``tolerance`` of the best score.

It also says what the data can tell. :func:`observed_warnings` warns (a
``UserWarning``, and in ``warnings``) when the observed DoD has no deposition
(only a scar: the deposited volume and the runout of the footprint cannot
be matched) or no erosion. :func:`constraints` reports, per parameter,
whether the data constrain it: the profile of the score over the
parameter's values (the best score at each value, whatever the others), and
how many of its values are among the good candidates. A parameter whose
profile varies by less than ``tolerance``, or all of whose values are good,
is not constrained by these data.
"""

import math
import numbers
import warnings
from dataclasses import dataclass, field

import numpy as np

__all__ = ["calibrate", "score_member", "observed_warnings", "constraints",
           "CalibrationResult", "WEIGHTS", "checked_weights"]

#: Parameters with more distinct values than this are profiled over as many bins.
PROFILE_BINS = 5

#: Default weights of the parts of the score.
WEIGHTS = {"f1": 1.0, "deposited": 1.0, "eroded": 1.0, "runout": 1.0}


def _relative_error(modelled, observed):
    if observed > 0.0:
        return abs(modelled - observed) / observed
    return 0.0 if modelled == 0.0 else math.inf


def _footprint(base, dod, threshold):
    changed = (np.abs(np.nan_to_num(dod)) >= threshold) & ~base.closed
    area = base.spacing ** 2
    deposited = float(np.sum(np.where(changed & (dod > 0.0), dod, 0.0)) * area)
    eroded = float(-np.sum(np.where(changed & (dod < 0.0), dod, 0.0)) * area)
    source = base.source
    runout = 0.0
    if np.any(changed) and np.any(source):
        nrows, ncols = base.shape
        x = base.spacing * np.tile(np.arange(ncols), nrows)
        y = base.spacing * np.repeat(np.arange(nrows), ncols)
        nodes = np.flatnonzero(source)
        top = nodes[np.argmax(base.fields["topographic__elevation"][nodes])]
        runout = float(np.hypot(x[changed] - x[top], y[changed] - y[top]).max())
    return changed, deposited, eroded, runout


def observed_warnings(observed, threshold=0.1, closed=None):
    """Sentences on what an observed DoD lacks for a calibration (an empty list if nothing).

    Parameters
    ----------
    observed : ndarray
        The observed DoD (m); NaN where there is no data.
    threshold : float, optional
        Smallest magnitude (m) of change that counts.
    closed : ndarray of bool, optional
        Nodes left out (closed).

    Returns
    -------
    list of str

    Examples
    --------
    >>> import numpy as np
    >>> scar_only = np.array([0.0, -2.0, -1.5, 0.0])
    >>> observed_warnings(scar_only)[0][:46]
    'observed: no deposition (no node rises >= 0.1 '
    >>> observed_warnings(np.array([0.5, -1.0]))
    []
    """
    dod = np.nan_to_num(np.asarray(observed, dtype=float))
    if closed is not None:
        dod = np.where(closed, 0.0, dod)
    out = []
    if not np.any(dod >= threshold):
        out.append(f"observed: no deposition (no node rises >= {threshold:g} m): the DoD "
                   f"holds only a scar, so the deposited volume and the runout of the "
                   f"footprint cannot be matched and say nothing about the parameters; "
                   f"use a DoD that includes the deposit")
    if not np.any(dod <= -threshold):
        out.append(f"observed: no erosion (no node falls by >= {threshold:g} m): the "
                   f"release's scar and the entrainment cannot be matched; check the sign "
                   f"(after minus before) and that the DoD covers the source")
    return out


def constraints(table, names, tolerance=0.05):
    """Which parameters the scores of the candidates constrain.

    For each parameter, the candidates are grouped by its value (or, with
    more than :data:`PROFILE_BINS` distinct values, by as many bins of
    equal count), and each group keeps its best score: the profile of the
    score over the parameter. The data constrain the parameter when that
    profile varies by more than ``tolerance`` and some of its values are
    not among the good candidates (within ``tolerance`` of the best score).

    Parameters
    ----------
    table : pandas.DataFrame
        The scored candidates (a ``score`` column and one per parameter).
    names : sequence of str
        The parameters.
    tolerance : float, optional
        As in :func:`calibrate`.

    Returns
    -------
    pandas.DataFrame
        One row per parameter: ``values`` (groups), ``profile_range`` (the
        largest less the smallest best score over them), ``good_values``
        (groups with a good candidate) and ``constrained`` (bool).

    Examples
    --------
    >>> import pandas as pd
    >>> table = pd.DataFrame({"a": [1, 1, 2, 2], "b": [5, 6, 5, 6],
    ...                       "score": [0.9, 0.9, 0.4, 0.4]})
    >>> constraints(table, ["a", "b"])["constrained"].to_dict()
    {'a': True, 'b': False}
    """
    import pandas as pd

    scored = table[table["score"].notna()]
    best = scored["score"].max()
    rows = {}
    for name in names:
        values = scored[name]
        if values.nunique() > PROFILE_BINS:
            groups = pd.qcut(values.rank(method="first"), PROFILE_BINS, labels=False)
        else:
            groups = values
        profile = scored["score"].groupby(groups).max()
        spread = float(profile.max() - profile.min()) if len(profile) else 0.0
        good = int(np.sum(profile >= best - tolerance))
        rows[name] = {"values": int(len(profile)), "profile_range": spread,
                      "good_values": good,
                      "constrained": bool(len(profile) > 1 and spread > tolerance
                                          and good < len(profile))}
    return pd.DataFrame.from_dict(rows, orient="index")


def score_member(base, observed, maps, *, threshold=0.1, weights=None):
    """Scores of one member's maps against an observed DoD.

    Parameters
    ----------
    base : Base
    observed : ndarray
        The observed DoD (m), one value per node (NaN: no data, not changed).
    maps : dict
        A member's maps (``deposit_thickness``, ``erosion_depth``).
    threshold : float, optional
        Smallest magnitude (m) of change that counts.
    weights : dict, optional
        Weights of ``f1``, ``deposited``, ``eroded`` and ``runout`` in the
        score (default: :data:`WEIGHTS`).

    Returns
    -------
    dict
        ``f1``, ``deposited_error``, ``eroded_error``, ``runout_error``,
        ``score``, and the modelled ``deposited_volume``, ``eroded_volume``
        (m3) and ``footprint_runout`` (m).

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_debris.ensemble import Base
    >>> from landlab_debris.workflows.synthetic import landslide, valley
    >>> grid = valley((30, 12), 5.0)
    >>> _ = landslide(grid, (27.5, 110.0), 12.0, 2.0)
    >>> base = Base.from_grid(grid, duration=2.0)
    >>> dod = np.zeros(grid.number_of_nodes)
    >>> dod[100:110], dod[300:305] = 0.5, -1.0
    >>> maps = {"deposit_thickness": np.maximum(dod, 0), "erosion_depth": np.maximum(-dod, 0)}
    >>> score_member(base, dod, maps)["score"]
    1.0
    """
    weights = checked_weights(weights)
    observed_changed, obs_dep, obs_ero, obs_runout = _footprint(base, observed, threshold)
    modelled = np.asarray(maps["deposit_thickness"]) - np.asarray(maps["erosion_depth"])
    changed, dep, ero, runout = _footprint(base, modelled, threshold)
    tp = int(np.sum(changed & observed_changed))
    wrong = int(np.sum(changed != observed_changed))
    f1 = 2.0 * tp / (2.0 * tp + wrong) if tp or wrong else 1.0
    scores = {"f1": f1, "deposited_error": _relative_error(dep, obs_dep),
              "eroded_error": _relative_error(ero, obs_ero),
              "runout_error": _relative_error(runout, obs_runout)}
    parts = {"f1": f1, **{key: 1.0 - min(1.0, scores[f"{key}_error"])
                          for key in ("deposited", "eroded", "runout")}}
    total = sum(weights.values())
    scores["score"] = sum(weights[k] * parts[k] for k in weights) / total
    scores.update(deposited_volume=dep, eroded_volume=ero, footprint_runout=runout)
    return scores


def checked_weights(weights):
    """The weights of the score's parts, checked: every part of :data:`WEIGHTS`, 0 if not given.

    None gives :data:`WEIGHTS`; an unknown part, a weight not a number >= 0,
    or weights that are all 0 raise (TypeError or ValueError naming the part).

    Examples
    --------
    >>> checked_weights({"runout": 2.0})
    {'f1': 0.0, 'deposited': 0.0, 'eroded': 0.0, 'runout': 2.0}
    >>> checked_weights({"volume": 1.0})
    Traceback (most recent call last):
    ...
    ValueError: weights: unknown part 'volume' (expected one of f1, deposited, eroded, runout)
    """
    if weights is None:
        return dict(WEIGHTS)
    if not isinstance(weights, dict):
        raise TypeError(f"weights: expected a dict, got {type(weights).__name__}")
    out = dict.fromkeys(WEIGHTS, 0.0)
    for key, value in weights.items():
        if key not in WEIGHTS:
            raise ValueError(f"weights: unknown part {key!r} (expected one of "
                             f"{', '.join(WEIGHTS)})")
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or not (
                math.isfinite(value) and value >= 0.0):
            raise ValueError(f"weights.{key}: must be a number >= 0, got {value!r}")
        out[key] = float(value)
    if not sum(out.values()) > 0.0:
        raise ValueError("weights: at least one must be > 0")
    return out


@dataclass
class CalibrationResult:
    """What :func:`calibrate` found.

    Attributes
    ----------
    table : pandas.DataFrame
        Every candidate: its parameters, scores and ``error`` (failed
        candidates have no score), best first.
    best : dict
        The parameters of the best candidate.
    good : pandas.DataFrame
        The candidates whose score is within ``tolerance`` of the best.
    spread : pandas.DataFrame
        Per parameter (rows): ``min``, ``max``, ``mean`` and ``std`` over
        ``good``.
    parameters : list of str
        The names searched.
    constraints : pandas.DataFrame
        Per parameter, whether the data constrain it (:func:`constraints`).
    warnings : list of str
        What the observed DoD lacks (:func:`observed_warnings`).
    """

    table: object
    best: dict
    good: object
    spread: object
    parameters: list
    constraints: object = None
    warnings: list = field(default_factory=list)


def calibrate(base, observed, members, *, threshold=0.1, weights=None, tolerance=0.05,
              scheduler=None, workers=None, folder=None, retries=1, stream=None):
    """Search the parameters that best match an observed DoD.

    Parameters
    ----------
    base : Base
        What the candidates share: the DEM before the event, the release.
    observed : array_like
        The observed DoD (m): one value per node, or an array of the grid's
        shape (rows bottom-up); NaN where there is no data.
    members : pandas.DataFrame or table
        The candidates, e.g. ``grid_members({"critical_slope": [...],
        "manning_n": [...]})``.
    threshold : float, optional
        Smallest magnitude of change (m) that counts as changed.
    weights : dict, optional
        See :func:`score_member`.
    tolerance : float, optional
        Candidates within this of the best score are the good ones.
    scheduler, workers, folder, retries, stream : optional
        See :func:`~landlab_debris.ensemble.run.run_members`.

    Returns
    -------
    CalibrationResult

    Examples
    --------
    >>> from landlab_debris.ensemble import Base, grid_members, run_member
    >>> from landlab_debris.workflows.synthetic import landslide, valley
    >>> grid = valley((30, 12), 5.0)
    >>> _ = landslide(grid, (27.5, 110.0), 12.0, 2.0)
    >>> base = Base.from_grid(grid, duration=6.0, particle_height=1.0, relaxation_steps=30)
    >>> maps = run_member(base, {"critical_slope": 0.3})["maps"]
    >>> observed = maps["deposit_thickness"] - maps["erosion_depth"]
    >>> found = calibrate(base, observed, grid_members({"critical_slope": [0.15, 0.3, 0.6]}),
    ...                   scheduler="synchronous")
    >>> found.best, float(found.table["score"].iloc[0])
    ({'critical_slope': 0.3}, 1.0)
    """
    import pandas as pd

    from .members import table_members
    from .run import run_members

    members = table_members(members)
    n = base.status.size
    observed = np.asarray(observed, dtype=float)
    if observed.shape == tuple(base.shape):
        observed = observed.ravel()
    if observed.shape != (n,):
        raise ValueError(f"observed: expected one value per node ({n}) or the grid's shape "
                         f"{base.shape}, got shape {observed.shape}")
    if isinstance(threshold, bool) or not isinstance(threshold, numbers.Real) or not (
            math.isfinite(threshold) and threshold > 0.0):
        raise ValueError(f"threshold: must be a number > 0, got {threshold!r}")
    weights = checked_weights(weights)
    if isinstance(tolerance, bool) or not isinstance(tolerance, numbers.Real) or not (
            tolerance >= 0.0):
        raise ValueError(f"tolerance: must be a number >= 0, got {tolerance!r}")
    lacking = observed_warnings(observed, threshold, closed=base.closed)
    for sentence in lacking:  # before the runs, so that a user may stop them
        warnings.warn(sentence, UserWarning, stacklevel=2)
    results = run_members(base, members, scheduler=scheduler, workers=workers, folder=folder,
                          retries=retries, stream=stream)
    rows = []
    for result in results:
        row = {"member": result.member, **result.parameters}
        if result.ok:
            row.update(score_member(base, observed, result.maps, threshold=threshold,
                                    weights=weights))
            row["error"] = ""
        else:
            row.update(score=np.nan, error=result.error)
        rows.append(row)
    table = pd.DataFrame(rows).set_index("member")
    table = table.sort_values("score", ascending=False, na_position="last", kind="stable")
    names = list(members.columns)
    scored = table[table["score"].notna()]
    if scored.empty:
        raise RuntimeError(f"calibrate: every candidate failed; the first: "
                           f"{table['error'].iloc[0]}")
    best = {name: _plain(scored[name].iloc[0]) for name in names}
    good = scored[scored["score"] >= scored["score"].iloc[0] - tolerance]
    spread = pd.DataFrame({"min": good[names].min(), "max": good[names].max(),
                           "mean": good[names].mean(),
                           "std": good[names].std(ddof=0)})
    return CalibrationResult(table=table, best=best, good=good, spread=spread,
                             parameters=names,
                             constraints=constraints(scored, names, tolerance),
                             warnings=lacking)


def _plain(value):
    value = value.item() if hasattr(value, "item") else value
    return value
