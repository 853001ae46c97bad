"""Kernels over the particles' (quantity, particle) array as a whole: reordering, finite check.

The particles are reordered by cell every few sub-steps
(:func:`permute_columns`, with the order of a cell list,
:func:`.neighbours.fill_cell_list`), and checked for non-finite values after
every one (:func:`first_non_finite`).
"""

import numpy as np
from numba import njit, prange


@njit(cache=True)
def permute_columns(data, state, n, order, scratch):
    """Apply the permutation ``order`` to the first ``n`` columns, row by row.

    ``state`` (one code per column) is permuted with them; ``scratch`` is a
    work vector of at least ``n`` floats.

    Examples
    --------
    >>> import numpy as np
    >>> data, state = np.array([[1.0, 2.0, 3.0]]), np.array([0, 1, 2], dtype=np.int8)
    >>> permute_columns(data, state, 3, np.array([2, 0, 1]), np.empty(3))
    >>> data.tolist(), state.tolist()
    ([[3.0, 1.0, 2.0]], [2, 0, 1])
    """
    for q in range(data.shape[0]):
        for k in range(n):
            scratch[k] = data[q, order[k]]
        for k in range(n):
            data[q, k] = scratch[k]
    for k in range(n):
        scratch[k] = state[order[k]]
    for k in range(n):
        state[k] = np.int8(scratch[k])


@njit(parallel=True, cache=True)
def first_non_finite(data, n):
    """First column of the first ``n`` of ``data`` holding a NaN or an infinity, or -1.

    Examples
    --------
    >>> import numpy as np
    >>> int(first_non_finite(np.array([[1.0, 2.0, np.nan, np.inf]]), 4))
    2
    >>> int(first_non_finite(np.array([[1.0, 2.0, np.nan]]), 2))
    -1
    """
    first = n
    for k in prange(n):
        bad = False
        for q in range(data.shape[0]):
            bad |= not np.isfinite(data[q, k])
        if bad:
            first = min(first, k)
    return first if first < n else -1
