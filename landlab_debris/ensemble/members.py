"""The members of an ensemble: parameter distributions, explicit tables, grids of values.

A member is one run of :class:`~landlab_debris.DebrisFlowParticles` on the
ensemble's base (:class:`~landlab_debris.ensemble.Base`) with some of its
keywords changed. The members are a :class:`pandas.DataFrame`, one row per
member, indexed by the member number (``member``), one column per varied
name:

- any numeric keyword of the component (``manning_n``, ``critical_slope``,
  ``bed_critical_slope``, ``diffusion_coefficient``, ``rainfall_intensity``,
  ``seed``, ...), which replaces the base's value;
- ``release_factor``: the release thickness is multiplied by it (a deeper or
  shallower failure; where the release becomes thicker than the soil, the
  soil is deepened to it and the surface stays where it is);
- ``rain_factor``: the rain intensity and the cumulative rain at t = 0 are
  multiplied by it (rain uncertainty).

:func:`sample_members` draws a table from distributions (:class:`Uniform`,
:class:`LogUniform`, :class:`Normal`) with a seed; :func:`grid_members` makes
every combination of given values (a parameter search);
:func:`table_members` checks a table given explicitly.
"""

import math
import numbers
from dataclasses import dataclass
from statistics import NormalDist

import numpy as np

__all__ = ["Uniform", "LogUniform", "Normal", "FACTORS", "sample_members", "grid_members",
           "table_members", "varied_names"]

#: Names that scale an input of the base rather than set a keyword.
FACTORS = ("release_factor", "rain_factor")


def _number(name, value):
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name}: expected a number, got {type(value).__name__}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name}: must be finite, got {value}")
    return value


@dataclass(frozen=True)
class Uniform:
    """Uniform between ``low`` and ``high``.

    Examples
    --------
    >>> Uniform(0.1, 0.3).ppf([0.0, 0.5, 1.0]).tolist()
    [0.1, 0.2, 0.3]
    """

    low: float
    high: float

    def __post_init__(self):
        low, high = _number("low", self.low), _number("high", self.high)
        if not high > low:
            raise ValueError(f"high: must be > low ({low:g}), got {high:g}")

    def ppf(self, u):
        """The value at each cumulative probability ``u`` (the inverse CDF)."""
        return self.low + np.asarray(u, dtype=float) * (self.high - self.low)


@dataclass(frozen=True)
class LogUniform:
    """Uniform in the logarithm between ``low`` > 0 and ``high``.

    Examples
    --------
    >>> np.round(LogUniform(0.01, 1.0).ppf([0.0, 0.5, 1.0]), 6).tolist()
    [0.01, 0.1, 1.0]
    """

    low: float
    high: float

    def __post_init__(self):
        low, high = _number("low", self.low), _number("high", self.high)
        if not low > 0.0:
            raise ValueError(f"low: must be > 0, got {low:g}")
        if not high > low:
            raise ValueError(f"high: must be > low ({low:g}), got {high:g}")

    def ppf(self, u):
        """The value at each cumulative probability ``u`` (the inverse CDF)."""
        a, b = math.log(self.low), math.log(self.high)
        return np.exp(a + np.asarray(u, dtype=float) * (b - a))


@dataclass(frozen=True)
class Normal:
    """Normal of ``mean`` and standard deviation ``sd``, truncated to [``low``, ``high``].

    Examples
    --------
    >>> Normal(1.0, 0.2).ppf([0.5]).tolist()
    [1.0]
    >>> d = Normal(1.0, 0.2, low=0.9)
    >>> bool(d.ppf([0.0])[0] >= 0.9)
    True
    """

    mean: float
    sd: float
    low: float = -math.inf
    high: float = math.inf

    def __post_init__(self):
        _number("mean", self.mean)
        if not _number("sd", self.sd) > 0.0:
            raise ValueError(f"sd: must be > 0, got {self.sd:g}")
        for name in ("low", "high"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, numbers.Real) or math.isnan(
                    value):
                raise TypeError(f"{name}: expected a number, got {value!r}")
        if not self.high > self.low:
            raise ValueError(f"high: must be > low ({self.low:g}), got {self.high:g}")

    def ppf(self, u):
        """The value at each cumulative probability ``u`` (the inverse CDF)."""
        dist = NormalDist(self.mean, self.sd)
        lo, hi = dist.cdf(self.low), dist.cdf(self.high)
        if not hi > lo:
            raise ValueError(f"Normal({self.mean:g}, {self.sd:g}) has no mass in "
                             f"[{self.low:g}, {self.high:g}]")
        u = lo + np.asarray(u, dtype=float) * (hi - lo)
        # the end points exactly: inv_cdf refuses 0 and 1
        eps = 1e-15
        values = [dist.inv_cdf(min(max(p, eps), 1.0 - eps)) for p in np.ravel(u)]
        return np.clip(np.reshape(values, np.shape(u)), self.low, self.high)


_DISTRIBUTIONS = (Uniform, LogUniform, Normal)


def varied_names():
    """Names a member may set: the component's numeric keywords and :data:`FACTORS`.

    Examples
    --------
    >>> names = varied_names()
    >>> "critical_slope" in names and "release_factor" in names
    True
    >>> "pressure_model" in names
    False
    """
    from ..component.debris_flow_particles import keyword_defaults

    numeric = [name for name, default in keyword_defaults().items()
               if default is None or (isinstance(default, numbers.Real)
                                      and not isinstance(default, bool))]
    return tuple(numeric) + FACTORS


def _check_name(name, names):
    if not isinstance(name, str):
        raise TypeError(f"parameter names must be strings, got {name!r}")
    if name not in names:
        raise ValueError(f"{name}: not a parameter a member can vary (expected a numeric "
                         f"keyword of DebrisFlowParticles or one of {', '.join(FACTORS)})")


def _frame(columns, n):
    import pandas as pd

    frame = pd.DataFrame(columns, index=pd.RangeIndex(n, name="member"))
    return frame


def sample_members(distributions, members, *, seed=0, sampling="random"):
    """Draw a table of members from distributions.

    Parameters
    ----------
    distributions : dict
        Name (see :func:`varied_names`) to a distribution (:class:`Uniform`,
        :class:`LogUniform`, :class:`Normal`) or a number (the same for every
        member).
    members : int
        How many members, >= 1.
    seed : int, optional
        Fixes the draw: the same seed, distributions (in the same order) and
        ``sampling`` give the same table.
    sampling : {"random", "latin"}, optional
        Independent random draws, or a Latin hypercube (each distribution
        cut into ``members`` strata of equal probability, one draw in each,
        in random order). With ``"random"``, member k is the same whatever
        the number of members, so an ensemble can be extended.

    Returns
    -------
    pandas.DataFrame
        Indexed by ``member`` (0, 1, ...), one column per name.

    Examples
    --------
    >>> table = sample_members({"critical_slope": Uniform(0.1, 0.3),
    ...                         "release_factor": Normal(1.0, 0.2, low=0.5, high=1.5),
    ...                         "manning_n": 0.1}, 4, seed=1)
    >>> table.index.name, list(table.columns)
    ('member', ['critical_slope', 'release_factor', 'manning_n'])
    >>> bool(table["critical_slope"].between(0.1, 0.3).all())
    True
    >>> table.equals(sample_members({"critical_slope": Uniform(0.1, 0.3),
    ...     "release_factor": Normal(1.0, 0.2, low=0.5, high=1.5), "manning_n": 0.1}, 4, seed=1))
    True
    """
    if not isinstance(distributions, dict) or not distributions:
        raise TypeError("distributions: expected a non-empty dict of name to distribution")
    if isinstance(members, bool) or not isinstance(members, numbers.Integral):
        raise TypeError(f"members: expected an integer, got {type(members).__name__}")
    if members < 1:
        raise ValueError(f"members: must be >= 1, got {members}")
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise TypeError(f"seed: expected an integer >= 0, got {seed!r}")
    if sampling not in ("random", "latin"):
        raise ValueError(f"sampling: must be 'random' or 'latin', got {sampling!r}")
    names = varied_names()
    for name, dist in distributions.items():
        _check_name(name, names)
        if not isinstance(dist, _DISTRIBUTIONS):
            _number(name, dist)
    members = int(members)
    rng = np.random.default_rng(int(seed))
    u = rng.random((members, len(distributions)))  # row k: the same for any number of members
    if sampling == "latin":
        strata = np.stack([rng.permutation(members) for _ in distributions], axis=1)
        u = (strata + u) / members
    columns = {}
    for k, (name, dist) in enumerate(distributions.items()):
        if isinstance(dist, _DISTRIBUTIONS):
            columns[name] = np.asarray(dist.ppf(u[:, k]), dtype=float)
        else:
            columns[name] = np.full(members, float(dist))
    return _frame(columns, members)


def grid_members(values):
    """Every combination of the values given for each name: a parameter search.

    Parameters
    ----------
    values : dict
        Name (see :func:`varied_names`) to a sequence of values.

    Returns
    -------
    pandas.DataFrame
        ``prod(len(v))`` members, the last name varying fastest.

    Examples
    --------
    >>> table = grid_members({"critical_slope": [0.1, 0.2], "manning_n": [0.05, 0.1, 0.2]})
    >>> len(table), table.iloc[1].tolist()
    (6, [0.1, 0.1])
    """
    if not isinstance(values, dict) or not values:
        raise TypeError("values: expected a non-empty dict of name to a sequence of values")
    names = varied_names()
    axes = []
    for name, column in values.items():
        _check_name(name, names)
        column = [_number(name, v) for v in np.atleast_1d(np.asarray(column, dtype=object))]
        if not column:
            raise ValueError(f"{name}: no values")
        axes.append(np.asarray(column, dtype=float))
    mesh = np.meshgrid(*axes, indexing="ij")
    columns = {name: m.ravel() for name, m in zip(values, mesh)}
    return _frame(columns, mesh[0].size)


def table_members(table):
    """Check an explicit table of members.

    Parameters
    ----------
    table : pandas.DataFrame, dict of sequences, or sequence of dicts
        One column per name (see :func:`varied_names`), one row per member;
        a ``member`` column or index, if any, numbers the members (distinct
        integers >= 0), else they are 0, 1, ...

    Returns
    -------
    pandas.DataFrame
        Indexed by ``member``; ``seed`` and ``relaxation_steps`` as integers,
        the rest as floats.

    Examples
    --------
    >>> table_members([{"critical_slope": 0.2}, {"critical_slope": 0.3}])["critical_slope"].tolist()
    [0.2, 0.3]
    >>> table_members({"friction": [0.2]})
    Traceback (most recent call last):
    ...
    ValueError: friction: not a parameter a member can vary (...)
    """
    import pandas as pd

    if isinstance(table, pd.DataFrame):
        frame = table.copy()
    elif isinstance(table, (dict, list, tuple)):
        frame = pd.DataFrame(table)
    else:
        raise TypeError(f"table: expected a DataFrame, a dict of columns or a list of rows, "
                        f"got {type(table).__name__}")
    if "member" in frame.columns:
        frame = frame.set_index("member")
    elif frame.index.name != "member":
        frame = frame.reset_index(drop=True)
    if frame.empty or not len(frame.columns):
        raise ValueError("table: no members or no columns")
    index = frame.index.to_numpy()
    if (not np.issubdtype(index.dtype, np.integer) or np.any(index < 0)
            or len(set(index.tolist())) != index.size):
        raise ValueError("member: member numbers must be distinct integers >= 0")
    names = varied_names()
    columns = {}
    for name in frame.columns:
        _check_name(name, names)
        values = [_number(name, v) for v in frame[name].tolist()]
        if name in ("seed", "relaxation_steps"):
            if any(v != int(v) for v in values):
                raise TypeError(f"{name}: expected integers")
            columns[name] = np.asarray(values, dtype=np.int64)
        else:
            columns[name] = np.asarray(values, dtype=float)
    return pd.DataFrame(columns, index=pd.Index(index.astype(np.int64), name="member"))
