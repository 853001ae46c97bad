"""Soil-water mixing (docs/model.md Sections 6 and 10.8)."""

import math

import numpy as np
import pytest

from landlab_debris.physics.mixing import (
    MIXING_STABILITY,
    mix_particles,
)
from landlab_debris.physics.bundles import (
    DEPTH,
    N_QUANTITIES,
    SOIL,
    VOLUME,
    X,
    Y,
    CellList,
    PairOutputs,
    Supports,
    constants_of,
)
from landlab_debris.physics.neighbours import build_cell_list
from landlab_debris.physics.sph import SPH, depth_and_pressure

G = 9.81


def erfinv(value):
    """Inverse error function by Newton's method (no SciPy needed)."""
    z = 0.0
    for _ in range(50):
        z -= (math.erf(z) - value) / (2.0 / math.sqrt(math.pi) * math.exp(-z * z))
    return z


def strip_with_images(nx, ny, spacing, soil, volume):
    """A square lattice, periodic across y: images of the rows near the edges."""
    i, j = np.meshgrid(np.arange(nx), np.arange(ny))
    x = (i.ravel() + 0.5) * spacing
    y = (j.ravel() + 0.5) * spacing
    ly = ny * spacing
    reach = 2.0
    lower = y < reach
    upper = y > ly - reach
    source = np.concatenate([np.arange(x.size), np.flatnonzero(lower), np.flatnonzero(upper)])
    ex = x[source]
    ey = np.concatenate([y, y[lower] + ly, y[upper] - ly])
    return ex, ey, source, x.size


def test_step_in_concentration_spreads_like_the_diffusion_equation():
    """A step of c relaxes to the error function of dc/dt = D lap(c), width within 5 %."""
    c_max = 0.6
    nx, ny, spacing = 80, 12, 1.0
    ex, ey, source, n = strip_with_images(nx, ny, spacing, None, None)
    volume = np.full(ex.size, 1.0)
    x0 = 0.5 * nx * spacing
    soil_real = np.where(ex[:n] < x0, c_max, 0.0)
    ox, oy, ncx, ncy, start, items = build_cell_list(ex, ey, ex.size, 2.0)
    cells = CellList(ox, oy, ncx, ncy, 2.0, start, items)
    data = np.zeros((N_QUANTITIES, ex.size))  # at rest
    data[X], data[Y] = ex, ey
    data[VOLUME] = data[SOIL] = data[DEPTH] = volume
    out = PairOutputs(*(np.empty(n) for _ in PairOutputs._fields))
    const = constants_of(grav_accel=G, pressure_model=SPH, particle_spacing=1.0,
                         particle_volume=1.0, smoothing_length=1.0)
    depth_and_pressure(data, n, cells, Supports(np.full(ex.size, 1.0), np.full(ncx * ncy, 1.0),
                                                np.full(ncx * ncy, 1.0)), const, out)
    full_depth = out.depth[source]
    data[DEPTH] = full_depth
    diffusion = 0.5
    const = const._replace(diffusion=diffusion)
    total_time = 12.0  # 6 d0**2 / D
    soil_total = soil_real.sum()
    water_total = (volume[:n] - soil_real).sum()
    out = np.empty(n)
    # the explicit bound, measured on the lattice
    data[SOIL] = soil_real[source]
    rate = mix_particles(data, n, ex.size, cells, const, 0.0, out)
    dt = MIXING_STABILITY / rate
    steps = int(math.ceil(total_time / dt))
    dt = total_time / steps
    for _ in range(steps):
        data[SOIL] = soil_real[source]
        mix_particles(data, n, ex.size, cells, const, dt, out)
        soil_real = out.copy()
    c = soil_real / volume[:n]
    assert c.min() >= 0.0 and c.max() <= c_max
    assert abs(soil_real.sum() - soil_total) <= 1e-12 * soil_total
    assert abs((volume[:n] - soil_real).sum() - water_total) <= 1e-12 * water_total
    profile = c.reshape(ny, nx).mean(axis=0)
    xs = (np.arange(nx) + 0.5) * spacing
    # width between the 75 % and 25 % levels, against the error function's
    falling = profile[::-1]
    x75 = np.interp(0.75 * c_max, falling, xs[::-1])
    x25 = np.interp(0.25 * c_max, falling, xs[::-1])
    expected = 2.0 * 2.0 * math.sqrt(diffusion * total_time) * erfinv(0.5)
    assert (x25 - x75) == pytest.approx(expected, rel=0.05)
    # the profile is centred on the step
    assert 0.5 * (x25 + x75) == pytest.approx(x0, abs=0.25 * spacing)
