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
>>> from landlab_debris.workflows.synthetic import landslide, valley
>>> grid = valley((30, 12), 5.0)
>>> _ = landslide(grid, (27.5, 110.0), 12.0, 2.0)
>>> base = Base.from_grid(grid, duration=2.0, particle_height=1.0, relaxation_steps=30)
>>> members = sample_members({"critical_slope": Uniform(0.15, 0.3),
...                           "release_factor": Uniform(0.8, 1.2)}, 3, seed=1)
>>> maps = run_ensemble(base, members, scheduler="synchronous", depth_thresholds=[0.5, 1.0])
>>> float(maps["probability_of_depth_exceedance"].max()) <= 1.0
True
"""

from .base import MAPS, Base, run_member
from .calibrate import CalibrationResult, calibrate, score_member
from .members import (FACTORS, LogUniform, Normal, Uniform, grid_members, sample_members,
                      table_members, varied_names)
from .paths import steepest_descent_path
from .reduce import DEPTH_THRESHOLDS, QUANTILES, SPEED_THRESHOLDS, reduce_members
from .run import MemberResult, run_members

__all__ = ["Base", "run_member", "steepest_descent_path", "MAPS", "Uniform", "LogUniform",
           "Normal", "FACTORS", "sample_members", "grid_members", "table_members",
           "varied_names", "MemberResult", "run_members", "reduce_members", "run_ensemble",
           "DEPTH_THRESHOLDS", "SPEED_THRESHOLDS", "QUANTILES", "calibrate", "score_member",
           "CalibrationResult", "seed_spread", "SeedSpread"]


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


class SeedSpread(tuple):
    """What :func:`seed_spread` measured: a figure of the same run over several seeds."""

    __slots__ = ()

    def __new__(cls, figure, seeds, values):
        return tuple.__new__(cls, (figure, tuple(seeds), tuple(float(v) for v in values)))

    figure = property(lambda self: self[0], doc="The member figure (a column of the table).")
    seeds = property(lambda self: self[1], doc="The seeds run.")
    values = property(lambda self: self[2], doc="The figure of each seed.")

    @property
    def mean(self):
        """Mean of the figure over the seeds."""
        import numpy as np

        return float(np.mean(self.values))

    @property
    def spread(self):
        """(max - min) / mean over the seeds; 0 where the mean is 0."""
        mean = self.mean
        return (max(self.values) - min(self.values)) / mean if mean else 0.0

    def __str__(self):
        values = ", ".join(f"{v:.6g}" for v in self.values)
        return (f"{self.figure} over seeds {list(self.seeds)}: {values}; mean {self.mean:.6g}, "
                f"spread (max - min) / mean {self.spread:.2%}")


def seed_spread(base, seeds=3, figure="runout_length", *, scheduler=None, workers=None,
                stream=None, **parameters):
    """The spread of one figure of a run over the seeds of its seeding jitter, in one call.

    The particles amplify round-off and the jitter of their seeding along
    chaotic paths (docs/parameters.md, Round-off): this runs the ``base`` (with
    ``parameters``, the same for each) once per seed and reports how much the
    ``figure`` (a member figure: ``runout_length``, ``delivered_volume``,
    ``deposited_volume``, ...) moves. ``seeds`` is a count (0, 1, ...) or the
    seeds themselves; ``scheduler``, ``workers`` and ``stream`` are those of
    :func:`run_members`.

    Returns
    -------
    SeedSpread
        ``figure``, ``seeds``, ``values``, ``mean`` and ``spread``
        ((max - min) / mean); ``print`` it for one line.

    Examples
    --------
    >>> from landlab_debris.workflows.synthetic import landslide, valley
    >>> grid = valley((30, 12), 5.0)
    >>> _ = landslide(grid, (27.5, 110.0), 12.0, 2.0)
    >>> base = Base.from_grid(grid, duration=4.0, particle_height=1.0, relaxation_steps=30)
    >>> result = seed_spread(base, 2, scheduler="synchronous", critical_slope=0.2)
    >>> result.seeds, len(result.values), 0.0 <= result.spread < 1.0
    ((0, 1), 2, True)
    """
    import numbers

    if isinstance(seeds, numbers.Integral) and not isinstance(seeds, bool):
        if seeds < 1:
            raise ValueError(f"seeds: must be >= 1, got {seeds}")
        seeds = list(range(int(seeds)))
    else:
        seeds = [int(s) for s in seeds]
        if not seeds:
            raise ValueError("seeds: expected at least one seed")
    if "seed" in parameters:
        raise ValueError("seed: give the seeds as `seeds`, not as a parameter")
    columns = {"seed": seeds}
    columns.update({name: [value] * len(seeds) for name, value in parameters.items()})
    results = run_members(base, table_members(columns), scheduler=scheduler, workers=workers,
                          stream=stream)
    failed = [r for r in results if not r.ok]
    if failed:
        raise RuntimeError(f"seed_spread: {len(failed)} of {len(seeds)} runs failed "
                           f"(first: {failed[0].error})")
    if figure not in results[0].summary:
        raise ValueError(f"figure: {figure!r} is not a member figure (one of "
                         f"{', '.join(sorted(results[0].summary))})")
    return SeedSpread(figure, seeds, [r.summary[figure] for r in results])
