"""Rain on a plane runs off as the kinematic wave says, whatever the rain's particle size.

Steady rain ``r`` on a plane of length L, gradient S and Manning n reaches an
equilibrium in which every cross-section carries the rain that fell above it,
``q(x) = r x``; with the Manning speed ``v = h**(2/3) S**(1/2) / n`` the depth
is ``h(x) = (r x n / S**(1/2))**(3/5)`` and the water on the plane (per unit
width) ``(r n / S**(1/2))**(3/5) L**(8/5) / (8/5)``: 99 m3 on the 200 x 50 m
plane here, reached after the time of concentration (about 9 minutes). Rain
joins the sheet as it falls (cells the sheet covers take it at once; dry
cells hold back up to ``rain_particle_depth``), so the water on the plane no
longer swings in pulses; it wanders by about 3 % as the ridge's cells dry
and start new films, on a period of some 15 minutes, so the mean and the
outflow rate are taken over 30 minutes. Checked at 5 and 2.5 mm, on 5 m and
2.5 m cells, at the default step and half of it. (Measured on 19 Dec 2026:
0.96 of the equilibrium water at 5 mm on 5 m cells; the outflow rate over
30 minutes within 1 % of the rain.)
"""

import math

import numpy as np
import pytest

from cases import (
    COURANT,
    HALF_COURANT,
    RAIN_INTENSITY,
    RAIN_LENGTH,
    RAIN_MANNING,
    RAIN_SLOPE,
    RAIN_WIDTH,
    raining_plane_flow,
)

SLOPE, MANNING, INTENSITY = RAIN_SLOPE, RAIN_MANNING, RAIN_INTENSITY
LENGTH, WIDTH = RAIN_LENGTH, RAIN_WIDTH
#: The mean is taken from well after the time of concentration (about 550 s
#: after the first films start at 200 s), over 30 minutes.
WINDOW = (1000.0, 2800.0)


def raining_plane(dx, depth, courant):
    """Rain on the plane: the water on it (m3) every 5 s of the window, the outflow (m3)
    at its start and every 5 s after, and the component."""
    flow = raining_plane_flow(dx, depth, courant, runoff_model="particles")
    flow.run_one_step(WINDOW[0])
    on_plane, outflow = [], [flow.budget.water.outflow]
    while flow.time < WINDOW[1] - 1e-9:
        flow.run_one_step(5.0)
        on_plane.append(flow.budget.water.moving)
        outflow.append(flow.budget.water.outflow)
    return np.array(on_plane), np.array(outflow), flow


def equilibrium_water(grid):
    """Water (m3) on the core of ``grid``'s plane at the kinematic-wave equilibrium."""
    rain = INTENSITY * 1e-3 / 3600.0
    width = (grid.shape[0] - 2) * grid.dx
    length = (grid.shape[1] - 2) * grid.dx
    return width * (rain * MANNING / math.sqrt(SLOPE)) ** 0.6 * length ** 1.6 / 1.6


@pytest.mark.parametrize("dx, depth, courant", [
    (5.0, 0.005, COURANT), (5.0, 0.0025, COURANT), (2.5, 0.005, COURANT),
    (5.0, 0.005, HALF_COURANT)])
def test_rain_on_a_plane_reaches_the_kinematic_wave_equilibrium(dx, depth, courant):
    on_plane, outflow, flow = raining_plane(dx, depth, courant)
    grid = flow.grid
    # 5 %: a sheet running at 0.72 of its Manning speed (as before 15 Dec
    # 2026) would hold 0.72**-0.6 = 1.22 times the water
    assert on_plane.mean() == pytest.approx(equilibrium_water(grid), rel=0.05)
    # what falls leaves: the outflow rate is the rain on the plane, to 1 %
    rain_in = INTENSITY * 1e-3 / 3600.0 * grid.dx ** 2 * grid.number_of_core_nodes
    rate = (outflow[-1] - outflow[0]) / (WINDOW[1] - WINDOW[0])
    assert rate == pytest.approx(rain_in, rel=0.01)
    assert flow.budget.relative_error < 1e-12
