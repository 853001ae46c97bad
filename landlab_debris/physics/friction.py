r"""Bottom shear stress, Eq. (3) of the paper, and the critical slope i_cr(c).

.. math::

    \tau_b = \left(\tau_{cr} |v|^m + \rho g \frac{n^2}{R_h^{1/3}} |v|^2\right)
    \frac{\mathbf{v}}{|\mathbf{v}|}, \qquad \tau_{cr} = \rho g R_h i_{cr}(c)

As an acceleration :math:`\tau_b/(\rho h)` the density cancels. The yield term
is applied as a static clamp (a particle that the driving acceleration cannot
move within the step stops, with no jitter at rest) and the Manning term
implicitly (docs/model.md Section 4).

The critical slope of deposition (docs/model.md Section 7) is a monotone function
with :math:`i_{cr}(0) = 0` and :math:`i_{cr}(c_{max}) = i_{cr,max}`:

- ``LINEAR``: :math:`i_{cr} = i_{cr,max}\, c / c_{max}`;
- ``TAKAHASHI``: Takahashi's equilibrium slope
  :math:`\Delta c \tan\phi/(1 + \Delta c)`, :math:`\Delta = \rho_s/\rho_w - 1`,
  normalised to reach :math:`i_{cr,max}` at :math:`c_{max}`.
"""

import math

from numba import njit

from .lanes import cube_root

LINEAR = 0
TAKAHASHI = 1


@njit(cache=True, inline="always")
def critical_slope_of(c, icr_max, c_max, relation, delta):
    """Critical deposition slope i_cr(c) (a gradient, dimensionless).

    Parameters
    ----------
    c : float
        Soil volume concentration.
    icr_max : float
        i_cr at ``c_max`` (the repose gradient of the loose deposit).
    c_max : float
        Concentration of the loose deposit.
    relation : int
        ``LINEAR`` or ``TAKAHASHI``.
    delta : float
        rho_s / rho_w - 1 (Takahashi's relation only).

    Examples
    --------
    >>> critical_slope_of(0.3, 0.7, 0.6, LINEAR, 1.65)
    0.35
    >>> round(critical_slope_of(0.3, 0.7, 0.6, TAKAHASHI, 1.65), 3)
    0.466
    """
    if c <= 0.0:
        return 0.0
    if relation == LINEAR:
        return icr_max * c / c_max
    return icr_max * (delta * c / (1.0 + delta * c)) / (delta * c_max / (1.0 + delta * c_max))


@njit(cache=True)
def concentration_of(slope, icr_max, c_max, relation, delta):
    """Inverse of :func:`critical_slope_of`: c such that i_cr(c) = slope.

    Examples
    --------
    >>> concentration_of(0.35, 0.7, 0.6, LINEAR, 1.65)
    0.3
    """
    if slope <= 0.0:
        return 0.0
    if slope >= icr_max:
        return c_max
    if relation == LINEAR:
        return c_max * slope / icr_max
    f = slope / icr_max * (delta * c_max / (1.0 + delta * c_max))
    return f / (delta * (1.0 - f))


@njit(cache=True, inline="always")
def basal_update(vx, vy, dt, yield_accel, manning_n, grav_accel, depth, hydraulic_radius, m):
    """Apply the yield clamp and the implicit Manning term to a trial velocity.

    Parameters
    ----------
    vx, vy : float
        Trial velocity after the driving accelerations (m/s).
    dt : float
        Time step (s).
    yield_accel : float
        Magnitude of the yield deceleration at 1 m/s, ``g (R_h/h) i_cr`` times
        the slope projection (m/s2).
    manning_n : float
        Manning coefficient (s m^-1/3).
    grav_accel, depth, hydraulic_radius : float
        g (m/s2), flow depth h (m) and R_h (m).
    m : float
        Yield exponent of Eq. (3) (0.01).

    Returns
    -------
    vx, vy : float
        The new velocity.
    stopped : bool
        True where the yield term held the particle at rest.

    Examples
    --------
    The Manning term is implicit in the speed at the end of the step, so a
    film driven at ``a`` settles at its Manning speed whatever ``dt``:

    >>> g, n, h, a = 9.81, 0.1, 0.005, 2.8
    >>> exact = (a * h ** (4.0 / 3.0) / (g * n * n)) ** 0.5
    >>> for dt in (0.01, 0.1):
    ...     u = 0.0
    ...     for _ in range(5000):
    ...         u, _, _ = basal_update(u + dt * a, 0.0, dt, 0.0, n, g, h, h, 0.01)
    ...     print(round(u / exact, 9))
    1.0
    1.0
    """
    speed = math.sqrt(vx * vx + vy * vy)
    if yield_accel > 0.0:
        brake = dt * yield_accel * speed**m
        if speed <= brake:
            return 0.0, 0.0, True
        scale = 1.0 - brake / speed
        vx *= scale
        vy *= scale
        speed *= scale
    if manning_n > 0.0 and speed > 0.0:
        resistance = cube_root(hydraulic_radius) * depth
        if resistance <= 0.0:
            # a film so thin that R_h**(1/3) h underflows: Manning holds it
            return 0.0, 0.0, False
        # Backward Euler of dv/dt = -k |v| v with the speed s at the end of
        # the step, s (1 + dt k s) = s0: the root of that quadratic. Taking
        # |v| at the start instead (factor 1 + dt k s0) held a flow at
        # s (s + dt a) = s_true**2 under a driving a, below its Manning speed
        # by a fraction that grows with dt k: 35 % for a 5 mm film at dt 0.05 s,
        # 9 % at 5 cm; this root gives s_true at every step.
        stiffness = 4.0 * dt * grav_accel * manning_n**2 * speed / resistance
        factor = 0.5 * (1.0 + math.sqrt(1.0 + stiffness))
        vx /= factor
        vy /= factor
    return vx, vy, False
