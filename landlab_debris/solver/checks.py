"""Checks of plain values (numbers, choices, saved states), with no grid.

Each raises ``TypeError`` or ``ValueError`` naming the parameter or the saved
entry, before anything is written; :mod:`landlab_debris.grid.validate` adds the checks
of grids and fields on top of these.
"""

import math
import numbers

import numpy as np


def require_number(name, value, low=None, high=None, low_open=False, high_open=False):
    """A finite real number within [low, high] (or the open ends); returned as float."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name}: expected a number, got {type(value).__name__}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name}: must be finite, got {value}")
    if low is not None and (value < low or (low_open and value == low)):
        bound = ">" if low_open else ">="
        raise ValueError(f"{name}: must be {bound} {low}, got {value}")
    if high is not None and (value > high or (high_open and value == high)):
        bound = "<" if high_open else "<="
        raise ValueError(f"{name}: must be {bound} {high}, got {value}")
    return value


def require_choice(name, value, choices):
    """One of a fixed set of strings."""
    if value not in choices:
        raise ValueError(f"{name}: must be one of {sorted(choices)}, got {value!r}")
    return value


def require_state(state, owner, arrays=(), numbers=()):
    """Checked copies of the entries of a saved ``state`` (a mapping), before any is used.

    ``arrays`` maps a key to the shape its array must have (None in a place
    for any length) and ``numbers`` a key to its type (``int``, ``float`` or
    ``bool``). Every value must be present and finite; the error names the
    ``owner`` and the key. Returns a dict of copies: the caller writes them
    only once every check has passed.

    Examples
    --------
    >>> require_state({"a": [1.0, 2.0], "n": 3}, "bed", {"a": (2,)}, {"n": int})
    {'a': array([1., 2.]), 'n': 3}
    >>> require_state({"a": [1.0, float("nan")]}, "bed", {"a": (2,)})
    Traceback (most recent call last):
    ...
    ValueError: bed state: a is not finite
    """
    if not hasattr(state, "keys"):
        raise TypeError(f"{owner} state: expected a mapping, got {type(state).__name__}")
    checked = {}
    for key, shape in dict(arrays).items():
        if key not in state:
            raise ValueError(f"{owner} state: {key} is missing")
        values = np.array(state[key])
        if values.ndim != len(shape) or any(
                want is not None and got != want for got, want in zip(values.shape, shape)):
            raise ValueError(f"{owner} state: {key} has shape {values.shape}, expected "
                             f"{tuple('any' if want is None else want for want in shape)}")
        if not np.issubdtype(values.dtype, np.number) or not np.all(np.isfinite(values)):
            raise ValueError(f"{owner} state: {key} is not finite")
        checked[key] = values
    for key, kind in dict(numbers).items():
        if key not in state:
            raise ValueError(f"{owner} state: {key} is missing")
        value = state[key]
        if isinstance(value, str) or np.ndim(value) != 0 or not np.isfinite(value):
            raise ValueError(f"{owner} state: {key} is not a finite number ({value!r})")
        checked[key] = kind(value)
    return checked
