"""Ensembles of debris-flow runs: probability maps and calibration, from a laptop to a cluster.

Describe the members (:mod:`~landlab_debris.ensemble.members`): distributions
of the component's parameters, a release-volume factor and a rain factor, or
an explicit table; give what they share (:class:`Base`, from a grid or a case
file); run them (:func:`run_members`) on a Dask ``distributed`` cluster, a
:class:`distributed.LocalCluster` by default; reduce their maps into
probabilities (:func:`reduce_members`). :func:`run_ensemble` does both;
:func:`calibrate` searches the parameters that best match an observed DEM of
difference. See docs/ensemble.md.

Examples
--------
>>> from landlab_debris.ensemble import Base, Uniform, run_ensemble, sample_members
>>> from landlab_debris.synthetic import landslide, valley
>>> grid = valley((30, 12), 5.0)
>>> _ = landslide(grid, (27.5, 110.0), 12.0, 2.0)
>>> base = Base.from_grid(grid, duration=2.0, particle_height=1.0, relaxation_steps=30)
>>> members = sample_members({"critical_slope": Uniform(0.15, 0.3),
...                           "release_factor": Uniform(0.8, 1.2)}, 3, seed=1)
>>> maps = run_ensemble(base, members, scheduler="synchronous", depth_thresholds=[0.5, 1.0])
>>> float(maps["probability_of_depth_exceedance"].max()) <= 1.0
True
"""

from .base import MAPS, Base, run_member, steepest_descent_path
from .calibrate import CalibrationResult, calibrate, score_member
from .members import (FACTORS, LogUniform, Normal, Uniform, grid_members, sample_members,
                      table_members, varied_names)
from .reduce import DEPTH_THRESHOLDS, QUANTILES, SPEED_THRESHOLDS, reduce_members
from .run import MemberResult, run_members

__all__ = ["Base", "run_member", "steepest_descent_path", "MAPS", "Uniform", "LogUniform",
           "Normal", "FACTORS", "sample_members", "grid_members", "table_members",
           "varied_names", "MemberResult", "run_members", "reduce_members", "run_ensemble",
           "DEPTH_THRESHOLDS", "SPEED_THRESHOLDS", "QUANTILES", "calibrate", "score_member",
           "CalibrationResult"]


def run_ensemble(base, members, *, scheduler=None, workers=None, folder=None, retries=1,
                 stream=None, depth_thresholds=DEPTH_THRESHOLDS,
                 speed_thresholds=SPEED_THRESHOLDS, quantiles=QUANTILES):
    """Run the members (:func:`run_members`) and reduce them (:func:`reduce_members`).

    The thresholds and quantiles are checked before anything runs; the other
    parameters are those of :func:`run_members`.

    Returns
    -------
    xarray.Dataset
    """
    from .reduce import _thresholds

    _thresholds("depth_thresholds", depth_thresholds)
    _thresholds("speed_thresholds", speed_thresholds)
    _thresholds("quantiles", quantiles, high=1.0)
    results = run_members(base, members, scheduler=scheduler, workers=workers, folder=folder,
                          retries=retries, stream=stream)
    return reduce_members(base, results, depth_thresholds=depth_thresholds,
                          speed_thresholds=speed_thresholds, quantiles=quantiles)
