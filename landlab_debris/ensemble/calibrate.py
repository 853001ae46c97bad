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
"""

import math
import numbers
from dataclasses import dataclass

import numpy as np

__all__ = ["calibrate", "score_member", "CalibrationResult", "WEIGHTS"]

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
    >>> from landlab_debris.synthetic import landslide, valley
    >>> grid = valley((30, 12), 5.0)
    >>> _ = landslide(grid, (27.5, 110.0), 12.0, 2.0)
    >>> base = Base.from_grid(grid, duration=2.0)
    >>> dod = np.zeros(grid.number_of_nodes)
    >>> dod[100:110], dod[300:305] = 0.5, -1.0
    >>> maps = {"deposit_thickness": np.maximum(dod, 0), "erosion_depth": np.maximum(-dod, 0)}
    >>> score_member(base, dod, maps)["score"]
    1.0
    """
    weights = _weights(weights)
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


def _weights(weights):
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
    """

    table: object
    best: dict
    good: object
    spread: object
    parameters: list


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
    >>> from landlab_debris.synthetic import landslide, valley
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
    weights = _weights(weights)
    if isinstance(tolerance, bool) or not isinstance(tolerance, numbers.Real) or not (
            tolerance >= 0.0):
        raise ValueError(f"tolerance: must be a number >= 0, got {tolerance!r}")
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
                             parameters=names)


def _plain(value):
    value = value.item() if hasattr(value, "item") else value
    return value
