"""Kernel depth and pressure: docs/model.md Section 10, checks 1 and 3.

Small longitudinal waves in a periodic box, integrated with the package's
own kernels: a standing wave u = A sin(k.x) oscillates as A cos(omega t), so
the first zero crossing of its amplitude gives the wave speed omega / |k|.
"""

import math

import numpy as np
import pytest

from landlab_debris.physics.bundles import (
    DEPTH,
    N_QUANTITIES,
    SOIL,
    VOLUME,
    X,
    Y,
    CellList,
    FreeSurfaceBed,
    PairOutputs,
    Raster,
    Supports,
    constants_of,
)
from landlab_debris.physics.friction import LINEAR, TAKAHASHI
from landlab_debris.physics.neighbours import build_cell_list
from landlab_debris.physics.sph import (
    PAPER,
    PILE_SLOPE,
    SPH,
    cell_reach,
    depth_and_pressure,
    paper_pair_force,
    variable_smoothing_lengths,
    wendland,
)

G = 9.81


def square_lattice(n_side, spacing):
    i, j = np.meshgrid(np.arange(n_side), np.arange(n_side))
    return (i.ravel() + 0.5) * spacing, (j.ravel() + 0.5) * spacing, n_side * spacing, n_side * spacing


def hexagonal_lattice(n_cols, n_rows, a):
    i, j = np.meshgrid(np.arange(n_cols), np.arange(n_rows))
    x = (i + 0.5 * (j % 2) + 0.25) * a
    y = (j + 0.5) * a * math.sqrt(3.0) / 2.0
    return x.ravel(), y.ravel(), n_cols * a, n_rows * a * math.sqrt(3.0) / 2.0


def periodic_forces(x, y, volume, box, reach, smoothing, model, h0, d0, v0):
    """Depth and pressure in a periodic box: images within reach of the edges.

    The paper's force has the stiffness ``PAPER_STIFFNESS g h0 / d0``.
    """
    lx, ly = box
    xs, ys = [x], [y]
    for sx in (-1, 0, 1):
        for sy in (-1, 0, 1):
            if sx == 0 and sy == 0:
                continue
            px = x + sx * lx
            py = y + sy * ly
            near = (px > -reach) & (px < lx + reach) & (py > -reach) & (py < ly + reach)
            xs.append(px[near])
            ys.append(py[near])
    ex = np.concatenate(xs)
    ey = np.concatenate(ys)
    ev = np.full(ex.size, volume)
    n = x.size
    ox, oy, ncx, ncy, start, items = build_cell_list(ex, ey, ex.size, reach)
    cells = CellList(ox, oy, ncx, ncy, reach, start, items)
    data = np.zeros((N_QUANTITIES, ex.size))  # at rest, no last acceleration
    data[X], data[Y] = ex, ey
    data[VOLUME] = data[SOIL] = data[DEPTH] = ev
    supports = Supports(np.full(ex.size, smoothing), np.full(ncx * ncy, smoothing),
                        np.full(ncx * ncy, smoothing))
    const = constants_of(grav_accel=G, pressure_model=model, particle_spacing=d0,
                         particle_height=h0, particle_volume=v0)
    out = PairOutputs(*(np.empty(n) for _ in PairOutputs._fields))
    depth_and_pressure(data, n, cells, supports, const, out)
    return out.depth, out.ax, out.ay


def periodic_step(x, y, vx, vy, dt, volume, box, reach, smoothing, model, d0, h0):
    """One symplectic Euler step of a periodic lattice, in place."""
    lx, ly = box
    _, ax, ay = periodic_forces(x % lx, y % ly, volume, box, reach, smoothing, model, h0, d0,
                                h0 * d0 * d0)
    vx += dt * ax
    vy += dt * ay
    x += dt * vx
    y += dt * vy


def wave_speed(x0, y0, box, volume, direction, model=SPH, d0=1.0, h0=1.0, support=2.0):
    """Measured speed of a small standing wave along ``direction``."""
    lx, ly = box
    # the wave vector must be periodic in the box: whole waves across it
    k = 2.0 * math.pi * np.array([direction[0] / lx, direction[1] / ly])
    e = k / np.linalg.norm(k)
    kk = np.linalg.norm(k)
    amp = 0.02 * d0
    phase = k[0] * x0 + k[1] * y0
    x = x0 + amp * np.sin(phase) * e[0]
    y = y0 + amp * np.sin(phase) * e[1]
    vx = np.zeros_like(x)
    vy = np.zeros_like(y)
    smoothing = 0.5 * support * d0
    reach = max(2.0 * smoothing, 1.5 * d0)
    h_mean = volume * x.size / (lx * ly)
    dt = 0.02 * d0 / math.sqrt(G * h_mean)
    t = 0.0
    previous = amp
    for _ in range(200000):
        periodic_step(x, y, vx, vy, dt, volume, box, reach, smoothing, model, d0, h0)
        t += dt
        u = (x - x0) * e[0] + (y - y0) * e[1]
        a = 2.0 * np.mean(u * np.sin(phase))
        if a <= 0.0:
            t_cross = t - dt * a / (a - previous)
            omega = 0.5 * math.pi / t_cross
            return omega / kk / math.sqrt(G * h_mean)
        previous = a
    raise AssertionError("the wave never crossed zero")


def test_paper_force_is_continuous_with_corrected_sign():
    r = np.linspace(0.0, 2.0, 2001)
    f = np.array([paper_pair_force(v) for v in r])
    assert paper_pair_force(1.0) == 0.0
    assert paper_pair_force(1.5) == 0.0
    assert np.max(np.abs(np.diff(f))) < 2e-3  # no jump anywhere
    assert f.min() == pytest.approx(-0.0625, abs=1e-9)
    assert r[np.argmin(f)] == pytest.approx(1.25, abs=1e-3)
    # slopes match at r = 1: -1/2 on both branches
    eps = 1e-6
    left = (paper_pair_force(1.0 - eps) - paper_pair_force(1.0 - 2 * eps)) / eps
    right = (paper_pair_force(1.0 + 2 * eps) - paper_pair_force(1.0 + eps)) / eps
    assert left == pytest.approx(-0.5, rel=1e-3)
    assert right == pytest.approx(-0.5, rel=1e-3)


def test_kernel_integrates_to_one():
    r = np.linspace(0.0, 2.0, 20001)
    w = np.array([wendland(v, 1.0) for v in r])
    integral = np.trapezoid(2.0 * math.pi * r * w, r)
    assert integral == pytest.approx(1.0, rel=1e-6)


@pytest.mark.parametrize("per_d0", [1, 4])
@pytest.mark.parametrize("packing", ["square", "hexagonal"])
def test_kernel_depth_of_uniform_layer(per_d0, packing):
    """The kernel depth of a uniform layer is within 5 % of the truth."""
    d0 = 1.0
    h_true = 1.0
    spacing = d0 / math.sqrt(per_d0)
    if packing == "square":
        x, y, lx, ly = square_lattice(int(20 * math.sqrt(per_d0)), spacing)
    else:
        a = spacing * math.sqrt(2.0 / math.sqrt(3.0))
        x, y, lx, ly = hexagonal_lattice(int(20 / a), 2 * int(10 / (a * 0.866)), a)
    volume = h_true * lx * ly / x.size
    depth, ax, ay = periodic_forces(x % lx, y % ly, volume, (lx, ly), 2.0, 1.0, SPH, volume, d0,
                                    volume)
    assert abs(depth.mean() / h_true - 1.0) < 0.05
    # a perfect lattice is an equilibrium of the SPH force
    assert np.max(np.hypot(ax, ay)) < 1e-9


@pytest.mark.parametrize("per_d0", [1, 4])
@pytest.mark.parametrize("direction", [(1, 0), (1, 1)], ids=["axis", "diagonal"])
def test_sph_wave_speed(per_d0, direction):
    """Small waves travel at 0.92-1.05 sqrt(g h) (docs/model.md Section 10.3)."""
    spacing = 1.0 / math.sqrt(per_d0)
    x, y, lx, ly = square_lattice(int(24 * math.sqrt(per_d0)), spacing)
    h0 = 1.0
    volume = h0 * spacing**2
    c = wave_speed(x, y, (lx, ly), volume, direction, SPH, d0=1.0, h0=h0)
    assert 0.92 <= c <= 1.05


def test_paper_force_wave_speed_on_hexagonal_lattice():
    """The paper's force with K = 2.134 g h0/d0 carries waves at sqrt(g h0) (5 %)."""
    a = math.sqrt(2.0 / math.sqrt(3.0))  # one particle per d0**2
    x, y, lx, ly = hexagonal_lattice(24, 28, a)
    c = wave_speed(x, y, (lx, ly), 1.0, (1, 0), PAPER, d0=1.0, h0=1.0)
    assert c == pytest.approx(1.0, abs=0.05)


def perturbation_growth(x0, y0, box, volume, model, steps, eps=1e-6, d0=1.0, h0=1.0,
                        support=2.0, seed=0):
    """Growth of a random 1e-6 d0 displacement of a lattice at rest after ``steps`` steps.

    The largest displacement from the lattice at the end over the largest at
    the start, integrated as :func:`wave_speed` does (the same step and forces).
    """
    lx, ly = box
    rng = np.random.default_rng(seed)
    x = x0 + eps * d0 * rng.standard_normal(x0.size)
    y = y0 + eps * d0 * rng.standard_normal(y0.size)
    start = np.hypot(x - x0, y - y0).max()
    vx = np.zeros_like(x)
    vy = np.zeros_like(y)
    smoothing = 0.5 * support * d0
    reach = max(2.0 * smoothing, 1.5 * d0)
    dt = 0.02 * d0 / math.sqrt(G * volume * x.size / (lx * ly))
    for _ in range(steps):
        periodic_step(x, y, vx, vy, dt, volume, box, reach, smoothing, model, d0, h0)
    return np.hypot(x - x0, y - y0).max() / start


@pytest.mark.parametrize("lattice, model, unstable", [
    ("square", PAPER, True), ("hexagonal", PAPER, False), ("square", SPH, False)],
    ids=["paper-square", "paper-hexagonal", "sph-square"])
def test_paper_force_is_unstable_on_a_square_lattice(lattice, model, unstable):
    """Documented limit: under the paper's force a square lattice is unstable.

    A 1e-6 d0 random displacement of a square lattice at rest grows
    exponentially (e-fold in about 33 steps: 900x after 300 steps, measured),
    while on the hexagonal lattice of one particle per d0**2, and under the
    SPH pressure on the square one, it stays within its starting size
    (0.53x and 0.65x measured). (Until issue 25 this test passed on any
    AssertionError: the square lattice's wave is slow, 0.65 sqrt(g h0), and
    it never asserted the growth.)
    """
    if lattice == "square":
        x, y, lx, ly = square_lattice(16, 1.0)
    else:
        x, y, lx, ly = hexagonal_lattice(16, 18, math.sqrt(2.0 / math.sqrt(3.0)))
    growth = perturbation_growth(x, y, (lx, ly), 1.0, model, 300)
    if unstable:
        assert growth > 100.0
    else:
        assert growth < 2.0


@pytest.mark.parametrize("window", [0, 1, 3, 8])
def test_the_reach_of_each_cell_is_the_largest_smoothing_length_within_its_window(window):
    """cell_reach's running maximum equals the direct maximum over the clipped window."""
    rng = np.random.default_rng(window)
    ncx, ncy, cell_size = 23, 17, 1.0
    n = 300
    x = rng.uniform(0.0, ncx * cell_size, n)
    y = rng.uniform(0.0, ncy * cell_size, n)
    h_max = 0.5 * window * cell_size
    smoothing = rng.uniform(0.0, h_max, n)
    smoothing[0] = h_max  # the largest sets the window: ceil(2 h_max / cell_size)
    ox, oy, cx_count, cy_count, start, items = build_cell_list(x, y, n, cell_size)
    cell_max = np.empty(cx_count * cy_count)
    out = np.empty(cx_count * cy_count)
    cells = CellList(ox, oy, cx_count, cy_count, cell_size, start, items)
    largest = cell_reach(smoothing, cells, cell_max, out)
    assert largest == h_max
    grid = cell_max.reshape(cy_count, cx_count)
    expected = np.empty_like(grid)
    for cy in range(cy_count):
        for cx in range(cx_count):
            expected[cy, cx] = grid[max(cy - window, 0):cy + window + 1,
                                    max(cx - window, 0):cx + window + 1].max()
    assert np.array_equal(out.reshape(cy_count, cx_count), expected)


@pytest.mark.parametrize("relation", [LINEAR, TAKAHASHI])
def test_variable_smoothing_lengths_follow_the_spacing_and_the_pile_bound(relation):
    """The branch-free kernel against its formula, particle by particle.

    ``H = clip(f sqrt(V/h), H_min, H_max)`` (``H_max`` without a depth), cut
    to ``max((0.5874 V / i_cr)**(1/3), H_min)`` where a particle with soil on
    the raster has an ``i_cr`` that the spacing's H would flatten it below;
    water, and particles off the raster, keep the spacing's H. Every case
    is drawn: no depth, thin and thick, water, dilute and loose soil, inside
    and outside a 6 x 5 raster of 2 m cells.
    """
    rng = np.random.default_rng(relation)
    n = 4000
    nrows, ncols, dx, x0, y0 = 5, 6, 2.0, 1.0, -3.0
    volume = rng.uniform(0.2, 3.0, n)
    soil = volume * rng.choice([0.0, 0.05, 0.3, 0.6], n)
    x = rng.uniform(x0 - 3 * dx, x0 + (ncols + 2) * dx, n)
    y = rng.uniform(y0 - 3 * dx, y0 + (nrows + 2) * dx, n)
    depth = rng.choice([0.0, 0.01, 0.3, 1.0, 4.0], n) * rng.uniform(0.5, 1.5, n)
    icr_max_at_node = rng.uniform(0.05, 1.0, nrows * ncols)
    factor, h_min, h_max, c_max, delta = math.sqrt(2.0), 1.0, 4.0, 0.6, 1.65
    out = np.empty(n)
    data = np.zeros((N_QUANTITIES, n))
    data[VOLUME], data[SOIL], data[X], data[Y], data[DEPTH] = volume, soil, x, y, depth
    const = constants_of(smoothing_length=h_min, c_max=c_max, relation=relation,
                         density_ratio=delta)
    variable_smoothing_lengths(data, n, factor, h_max, icr_max_at_node, const,
                               Raster(x0, y0, dx, nrows, ncols), out)

    with np.errstate(divide="ignore"):
        spacing = np.clip(factor * np.sqrt(volume / depth), h_min, h_max)
    wanted = np.where(depth > 0.0, spacing, h_max)
    col = np.floor((x - x0) / dx + 0.5).astype(int)
    row = np.floor((y - y0) / dx + 0.5).astype(int)
    on_raster = (col >= 0) & (col < ncols) & (row >= 0) & (row < nrows)
    icr_max = icr_max_at_node[np.where(on_raster, row * ncols + col, 0)]
    c = soil / volume
    if relation == LINEAR:
        icr = icr_max * c / c_max
    else:
        icr = icr_max * (delta * c / (1 + delta * c)) / (delta * c_max / (1 + delta * c_max))
    binds = on_raster & (c > 0) & (icr * wanted**3 > PILE_SLOPE * volume)
    with np.errstate(divide="ignore"):
        pile = np.maximum(np.cbrt(PILE_SLOPE * volume / icr), h_min)
    expected = np.where(binds, pile, wanted)
    assert 0.1 < binds.mean() < 0.5  # both branches are exercised
    np.testing.assert_allclose(out, expected, rtol=4e-16, atol=0.0)


def test_the_pair_pass_writes_every_output_of_every_target():
    """Each of the eight outputs is written for every target, in both passes.

    The outputs start as NaN: an output the parallel loop did not write (as
    when numba drops the writes to an array unpacked from a bundle) stays
    NaN. With mixing on, the soil gain and exchange rate are written too;
    the well-balanced pass rewrites the pressure over a tilted bed.
    """
    x, y, lx, ly = square_lattice(12, 1.0)
    n = x.size
    ox, oy, ncx, ncy, start, items = build_cell_list(x, y, n, 2.0)
    cells = CellList(ox, oy, ncx, ncy, 2.0, start, items)
    data = np.zeros((N_QUANTITIES, n))
    data[X], data[Y] = x, y
    data[VOLUME], data[DEPTH] = 1.0, 1.0
    data[SOIL] = np.where(x < 6.0, 0.6, 0.0)
    supports = Supports(np.full(n, 1.0), np.full(ncx * ncy, 1.0), np.full(ncx * ncy, 1.0))
    const = constants_of(grav_accel=G, pressure_model=SPH, particle_spacing=1.0,
                         particle_height=1.0, particle_volume=1.0, diffusion=0.5)
    out = PairOutputs(*(np.full(n, np.nan) for _ in PairOutputs._fields))
    depth_and_pressure(data, n, cells, supports, const, out)
    for name, values in zip(PairOutputs._fields, out):
        assert np.all(np.isfinite(values)), name
    assert out.gain[(x > 5.0) & (x < 7.0)].min() != 0.0  # soil crosses the step
    flat = out.ax.copy()
    surface = 0.2 * np.tile(np.arange(13.0), 13)  # a 13 x 13 raster of 1 m tilted along x
    bed = FreeSurfaceBed(surface, np.zeros(169, dtype=np.int8), np.zeros(1, dtype=np.int64),
                         Raster(0.0, 0.0, 1.0, 13, 13))
    out.ax[:] = np.nan
    out.ay[:] = np.nan
    depth_and_pressure(data, n, cells, supports, const, out, bed=bed)
    assert np.all(np.isfinite(out.ax)) and np.all(np.isfinite(out.ay))
    assert not np.array_equal(out.ax, flat)
