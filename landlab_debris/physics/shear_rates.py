r"""The pointwise rates of the shear erosion law (docs/model.md Section 6b).

The flow's basal shear stress, the bed's critical shear stress, the erosion
and deposition rates, and the equilibrium concentration and capacity that
bound them; :mod:`.erosion` applies them to the columns of flow over the
nodes (the law itself is described there). Everything is in kinematic units
(stresses over the water density, m2/s2).
"""

import math

from numba import njit

from .friction import concentration_of
from .lanes import cube_root

@njit(cache=True)
def basal_shear_stress(concentration, icr, manning_n, speed_along, hydraulic_radius, cos_phi,
                       density_ratio, grav_accel, yield_exponent):
    r"""Basal shear stress of the flow over the water density, :math:`\tau_b/\rho_w` (m2/s2).

    .. math::

        \frac{\tau_b}{\rho_w} = (1 + \Delta c)\, g \left(R_h \cos\phi\, i_{cr}
        |v_s|^m + \frac{n^2 |v_s|^2}{R_h^{1/3}}\right)

    Parameters
    ----------
    concentration : float
        Soil concentration c of the flow.
    icr : float
        Its critical slope i_cr(c).
    manning_n : float
        Manning coefficient (s m^-1/3).
    speed_along : float
        Speed along the bed (m/s).
    hydraulic_radius : float
        R_h (m): the bed-normal depth, or d0.
    cos_phi : float
        Cosine of the bed's slope (1 in the small-slope form).
    density_ratio : float
        Delta = rho_s / rho_w - 1.
    grav_accel : float
        g (m/s2).
    yield_exponent : float
        m of Eq. (3).

    Examples
    --------
    Clear water 1 m deep at 2 m/s with n = 0.1 on flat ground: 392 Pa.

    >>> round(1000.0 * basal_shear_stress(0.0, 0.0, 0.1, 2.0, 1.0, 1.0, 1.65, 9.81, 0.01), 6)
    392.4
    """
    coulomb, turbulent = basal_shear_parts(concentration, icr, manning_n, speed_along,
                                           hydraulic_radius, cos_phi, density_ratio, grav_accel,
                                           yield_exponent)
    return coulomb + turbulent


@njit(cache=True)
def basal_shear_parts(concentration, icr, manning_n, speed_along, hydraulic_radius, cos_phi,
                      density_ratio, grav_accel, yield_exponent):
    """The Coulomb (yield) and turbulent (Manning) parts of :func:`basal_shear_stress`.

    Same parameters; two stresses over the water density (m2/s2).

    Examples
    --------
    >>> [round(p, 6) for p in basal_shear_parts(0.6, 0.7, 0.0, 1.0, 1.0, 1.0, 1.65, 9.81, 0.0)]
    [13.66533, 0.0]
    """
    if hydraulic_radius <= 0.0:
        return 0.0, 0.0
    weight = (1.0 + density_ratio * concentration) * grav_accel
    coulomb = weight * hydraulic_radius * cos_phi * icr * speed_along ** yield_exponent
    turbulent = weight * manning_n * manning_n * speed_along * speed_along / cube_root(
        hydraulic_radius)
    return coulomb, turbulent


@njit(cache=True)
def critical_shear_stress(strength, concentration, normal_depth, cos_phi, bed_friction,
                          pore_pressure_ratio, layer_thickness, c_max, density_ratio,
                          grav_accel):
    r"""Critical shear stress of the bed over the water density, :math:`\tau_c/\rho_w` (m2/s2).

    .. math::

        \frac{\tau_c}{\rho_w} = \frac{\tau_0}{\rho_w}
        + \left((1 - \lambda)\, c\, h_n + c_{max} \delta\right)
        \Delta\, g \cos\phi\; i_{bed}

    ``strength`` is :math:`\tau_0/\rho_w`, ``normal_depth`` the bed-normal
    flow depth :math:`h_n = h\cos\phi`, ``bed_friction`` :math:`i_{bed}`,
    ``pore_pressure_ratio`` :math:`\lambda` (0: dry bed, 1: saturated) and
    ``layer_thickness`` :math:`\delta` the bed's top layer of grains, whose
    own submerged weight holds it whatever the flow above.

    Examples
    --------
    A dry bed of friction 0.7 under 1 m of flow at c = 0.6 on flat ground,
    with no cohesion and a top layer of 1 cm: 6.9 kPa; the same bed
    saturated: the top layer's 68 Pa.

    >>> args = (1.0, 1.0, 0.7)
    >>> round(1000.0 * critical_shear_stress(0.0, 0.6, *args, 0.0, 0.01, 0.6, 1.65, 9.81), 1)
    6866.3
    >>> round(1000.0 * critical_shear_stress(0.0, 0.6, *args, 1.0, 0.01, 0.6, 1.65, 9.81), 1)
    68.0
    """
    load = (1.0 - pore_pressure_ratio) * concentration * normal_depth + c_max * layer_thickness
    return strength + load * density_ratio * grav_accel * cos_phi * bed_friction


@njit(cache=True)
def erosion_rate(shear, critical, density, coefficient):
    r"""Rate (m/s) at which the bed is lowered: :math:`\varepsilon u_* (1 - \tau_c/\tau_b)`.

    ``shear`` and ``critical`` are :math:`\tau_b/\rho_w` and
    :math:`\tau_c/\rho_w` (m2/s2), ``density`` :math:`\rho/\rho_w` of the
    flow, ``coefficient`` :math:`\varepsilon`. Zero at or below the threshold.

    Examples
    --------
    >>> round(erosion_rate(4.0, 1.0, 1.0, 0.05), 12)   # u* = 2 m/s
    0.075
    >>> erosion_rate(1.0, 1.0, 1.0, 0.05)
    0.0
    """
    if shear <= critical or shear <= 0.0:
        return 0.0
    return coefficient * math.sqrt(shear / density) * (1.0 - critical / shear)


@njit(cache=True)
def deposition_rate(critical, density, coefficient, concentration, equilibrium, c_max):
    r"""Rate (m/s) at which a flow richer than :math:`c_{eq}` raises its bed.

    :math:`w\, (c - c_{eq}) / c_{max}`, with the settling speed
    :math:`w = \varepsilon \sqrt{\tau_c/\rho}` and ``critical``
    :math:`\tau_c/\rho_w` of the deposit it lays (the shear velocity at
    which its grains would move again): a flux of soil :math:`w (c - c_{eq})`
    laid as a deposit at :math:`c_{max}`, so that a flow sheds its surplus
    over a time :math:`h / w` whatever its concentration (muddy water as a
    slurry: issue 23's churn came from muddy water dropping all its surplus
    at once); zero at or below :math:`c_{eq}`.

    Examples
    --------
    >>> round(deposition_rate(4.0, 1.0, 0.05, 0.6, 0.3, 0.6), 12)
    0.05
    >>> round(deposition_rate(4.0, 1.0, 0.05, 0.03, 0.0, 0.6), 12)   # muddy water
    0.005
    """
    if concentration <= equilibrium or critical <= 0.0:
        return 0.0
    return (coefficient * math.sqrt(critical / density) * (concentration - equilibrium)
            / c_max)


@njit(cache=True)
def soil_laid(soil, volume, equilibrium, critical, coefficient, dt, footprint, c_max,
              density_ratio):
    """Soil (m3) a column richer than c_eq lays down over ``dt``, saturated, at most to c_eq.

    The column holds ``soil`` in ``volume`` (m3) over ``footprint`` (m2);
    it raises its bed at :func:`deposition_rate` with the ``critical``
    shear stress of the deposit it lays, as soil at ``c_max`` with its pore
    water, and keeps at least ``equilibrium`` concentration (none where that is
    ``c_max``: on a slope steeper than its critical slope a flow can carry
    anything).

    Examples
    --------
    >>> round(soil_laid(0.6, 1.0, 0.3, 4.0, 0.05, 1.0, 1.0, 0.6, 0.0), 12)   # at its rate
    0.03
    >>> round(soil_laid(0.31, 1.0, 0.3, 4.0, 0.05, 100.0, 1.0, 0.6, 0.0), 12)  # down to c_eq
    0.02
    >>> soil_laid(0.03, 1.0, 0.6, 4.0, 0.05, 1.0, 1.0, 0.6, 0.0)   # c_eq = c_max: nothing
    0.0
    """
    c = soil / volume
    if c <= equilibrium or equilibrium >= c_max:
        return 0.0
    rate = deposition_rate(critical, 1.0 + density_ratio * c, coefficient, c, equilibrium,
                           c_max)
    most = (soil - equilibrium * volume) / (1.0 - equilibrium / c_max)
    return min(rate * dt * footprint * c_max, most, soil)


@njit(cache=True)
def capacity(soil, volume, equilibrium, water_per_soil):
    """Most soil (m3) a flow can take up, with ``water_per_soil``, before it passes c_eq.

    ``inf`` where the material is no richer than ``equilibrium`` (it cannot
    raise the flow above it); otherwise the soil that brings the flow's
    concentration to ``equilibrium`` (zero if it is there already).

    Examples
    --------
    >>> round(capacity(0.0, 1.0, 0.3, 0.0), 12)   # water takes up dry soil to c = 0.3
    0.428571428571
    >>> capacity(0.6, 1.0, 0.6, 2.0 / 3.0)   # saturated c_max material: no limit
    inf
    """
    excess = 1.0 - equilibrium * (1.0 + water_per_soil)
    if excess <= 1e-12:
        return math.inf
    return max(equilibrium * volume - soil, 0.0) / excess


@njit(cache=True)
def equilibrium_concentration(slope, turbulent, normal_depth, density, grav_accel, icr_max,
                              c_max, relation, density_ratio):
    r"""The concentration a flow carries in steady uniform motion on ``slope``: its c_eq.

    Along a uniform flow the bed's slope is spent on the yield and on the
    turbulent resistance, Eq. (3): :math:`S = i_{cr}(c) + \tau_t / (\rho g h_n)`,
    so the soil a flow can hold and keep moving is

    .. math::

        c_{eq} = i_{cr}^{-1}\!\left(S - \frac{\tau_t}{\rho g h_n}\right),

    Takahashi's :math:`i_{cr}^{-1}(S)` less what the flow's own turbulent
    drag takes of its slope. With the drag left out, a flow loaded to
    :math:`i_{cr}^{-1}(S)` is held by its yield and lays all of it down where
    it took it up (issue 23: the churn). ``turbulent`` is :math:`\tau_t/\rho_w`
    (m2/s2, :func:`basal_shear_parts`), ``density`` :math:`\rho/\rho_w`; the
    others as :func:`.friction.concentration_of`.

    Examples
    --------
    Slow flow (no drag): Takahashi's c_eq; a 0.5 m flow at 2 m/s with
    n = 0.05 spends 0.025 of a 0.35 slope on its drag:

    >>> round(equilibrium_concentration(0.35, 0.0, 0.5, 1.0, 9.81, 0.7, 0.6, 0, 1.65), 12)
    0.3
    >>> drag = basal_shear_parts(0.0, 0.0, 0.05, 2.0, 0.5, 1.0, 1.65, 9.81, 0.01)[1]
    >>> round(equilibrium_concentration(0.35, drag, 0.5, 1.0, 9.81, 0.7, 0.6, 0, 1.65), 4)
    0.2784
    """
    drag_slope = turbulent / (density * grav_accel * normal_depth)
    return concentration_of(slope - drag_slope, icr_max, c_max, relation, density_ratio)
