r"""The smoothing kernel: 2-D Wendland C2, normalised over the plane.

.. math::

    W(q) = \frac{7}{4 \pi H^2} \left(1 - \frac{q}{2}\right)^4 (2q + 1),
    \qquad q = r / H \le 2
"""

import math

from numba import njit


@njit(cache=True)
def wendland(r, smoothing_length):
    """2-D Wendland C2 kernel ``W(r; H)`` with support ``2H`` (1/m2).

    Examples
    --------
    >>> round(wendland(0.0, 1.0) * math.pi * 4 / 7, 12)
    1.0
    >>> wendland(2.0, 1.0)
    0.0
    """
    q = r / smoothing_length
    if q >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * q
    return 7.0 / (4.0 * math.pi * smoothing_length**2) * a**4 * (2.0 * q + 1.0)


@njit(cache=True)
def wendland_slope(r, smoothing_length):
    """Minus the radial derivative of the kernel, ``-dW/dr`` (1/m3), >= 0."""
    q = r / smoothing_length
    if q >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * q
    return 35.0 / (4.0 * math.pi * smoothing_length**3) * q * a**3
