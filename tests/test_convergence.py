"""The flow converges as particles shrink: thin fronts read their true depth.

Ritter's frictionless dam break at three particle sizes, the depth of sparse
and isolated particles, and a landslide's runout on a 30-degree plane
(docs/model.md Sections 1, 3 and 10).
"""

import math

import numpy as np
import pytest

from cases import HALF_COURANT, dam_break, flat_grid, release, ritter_errors
from landlab_debris import DebrisFlowParticles
from landlab_debris.solver.particles import AX, AY, DEPTH, VOLUME, ParticleSet
from landlab_debris.physics.kernel import wendland
from landlab_debris.grid.raster import flow_at_nodes

H_RES = 2.0
T = 6.0
DAM = 4.0 / 9.0


def ritter_case(d0, cells=1.0):
    """The dam break GeoClaw was measured on, with the component's defaults.

    Water 2 m deep behind a dam 80 m down a closed 200 x 14 m channel, read at
    t = 6 s; grid spacing ``cells * d0``. Returns the contour error of the
    current and of the maximum flow depth, the depth at the dam over h0 and
    the mean depth error over h0 (:func:`cases.ritter_errors`).
    """
    xi, profiles, flow = dam_break(d0, None, (T,), reservoir=80, length=200, width=14,
                                   h_res=H_RES, dx=cells * d0, diffusion_coefficient=0.0)
    contour, dam, mean = ritter_errors(xi, profiles[-1], T, H_RES)
    grid = flow.grid
    peak = grid.at_node["debris_flow__max_flow_depth"].reshape(grid.shape)[1:-1, 1:-1]
    peak_contour = ritter_errors(xi, peak.mean(axis=0), T, H_RES)[0]
    assert flow.budget.relative_error < 1e-9
    return contour, peak_contour, dam, mean


_results = {}


def result(d0, cells=1.0):
    if (d0, cells) not in _results:
        _results[d0, cells] = ritter_case(d0, cells)
    return _results[d0, cells]


@pytest.mark.parametrize(
    "d0", [2.0, 1.0, pytest.param(0.5, marks=pytest.mark.slow)], ids=["d0=2", "d0=1", "d0=0.5"]
)
def test_dam_break_converges(d0):
    """Contour within 5 % at d0 <= 1 m, dam depth within 5 %, mean error falling.

    Tolerances are the issue's targets. Measured (variable smoothing length,
    defaults): contour of the flow depth +4.5 / -0.7 / +0.4 % and of the
    maximum depth +4.5 / +1.9 / +1.0 % at d0 = 2 / 1 / 0.5 m; dam depth
    0.449 / 0.439 / 0.436 h0 (5 % of 4/9 h0 is 0.022 h0); mean error
    0.025 / 0.018 / 0.011 h0. With the fixed kernel the maximum-depth contour
    was +3 / +17 / +32 % and the dam depth 0.40-0.43 h0. At d0 = 2 m (7
    particles across the channel) the contour is only required within 10 %
    (docs/model.md Section 10.4).
    """
    contour, peak_contour, dam, mean = result(d0)
    limit = 0.05 if d0 <= 1.0 else 0.10
    assert abs(contour) < limit
    # the hazard field: its 0.1 h0 contour must not run ahead of the flow's
    assert abs(peak_contour) < limit
    assert dam == pytest.approx(DAM, rel=0.05)
    if d0 <= 1.0:
        coarser = result(2.0 * d0)[3]
        assert mean < coarser
    if d0 == 0.5:
        assert mean < 0.02


@pytest.mark.slow
@pytest.mark.parametrize("d0", [1.0, 0.5], ids=["d0=1", "d0=0.5"])
def test_dam_break_with_particles_half_the_node_spacing(d0):
    """The same with d0 half the grid spacing: the node output is as good.

    Measured: contour +1.3 / -0.5 %, maximum-depth contour +4.0 / +6.3 %,
    dam depth 0.434 / 0.436 h0, mean error 0.016 / 0.011 h0 at d0 = 1 / 0.5 m
    (2 m cells). Same tolerances as on cells of d0, except the maximum-depth
    contour (10 %): the maxima are raised from the particles in each node's
    cell at every sub-step, and with 16-64 particles per 2 m cell the largest
    of them runs ahead of the cell's mean. It depends on how far the seeded
    reservoir was relaxed: +2.2 % at d0 = 0.5 m with a relaxation to 1e-5 g,
    which leaves a lake at 3 particles per cell sloshing at 5e-3 m/s.
    """
    contour, peak_contour, dam, mean = result(d0, cells=2.0)
    assert abs(contour) < 0.05
    assert abs(peak_contour) < 0.10
    assert dam == pytest.approx(DAM, rel=0.05)
    assert mean < 0.02


def sheet_component(size, smoothing_length="variable"):
    """A flat closed box of 1 m cells, d0 = 1 m and particle_height 0.5 m, empty."""
    grid = flat_grid((size + 2, size + 2))
    flow = DebrisFlowParticles(grid, manning_n=0.0, particle_spacing=1.0, particle_height=0.5,
                               diffusion_coefficient=0.0, smoothing_length=smoothing_length)
    return grid, flow


def read_depth(flow, x, y, volume, passes=12):
    """Place particles and let the depth settle (H follows the previous depth)."""
    solver = flow._solver
    p = ParticleSet()
    p.append(x, y, np.full(x.size, volume), np.zeros(x.size))
    solver.particles = p
    for _ in range(passes):
        solver.compute_forces(p, flow._node_code)
    grid = flow.grid
    depth = grid.at_node["debris_flow__flow_depth"]
    flow_at_nodes(solver, flow._node_code, depth, grid.at_node["debris_flow__speed"],
                  grid.at_node["debris_flow__soil_concentration"])
    return p.data[DEPTH, : p.n].copy(), depth


@pytest.mark.parametrize("spacing", [1.5, 2.0, 3.0])
def test_sparse_sheet_reads_its_true_depth(spacing):
    """A uniform sheet of particles ``spacing`` d0 apart reads V/spacing**2 within 10 %.

    A jittered square lattice (10 % of the spacing) fills a closed 36 m box
    (mirror walls), one particle of V = 0.5 m3 per spacing**2: true depth
    0.22, 0.125, 0.056 m, all below particle_height, down to a tenth of the
    fixed kernel's floor V W(0; d0) = 0.28 m. Particles and nodes alike must
    read it within 10 % (the kernel's own bias on disordered packings at
    2 sqrt(2) spacings of support is about 1 %; the jitter adds a few %).
    The fixed kernel is shown to fail on the sparsest sheet. Measured: mean
    particle depth 1.011 / 1.011 / 1.013 of the truth (fixed kernel: 1.35 /
    2.23 / 5.01), worst particle within 12 %, node mean 1.000.
    """
    size = 36
    n_side = int(size / spacing)
    step = size / n_side
    i, j = np.meshgrid(np.arange(n_side), np.arange(n_side))
    rng = np.random.default_rng(1)
    x = 0.5 + (i.ravel() + 0.5) * step + 0.1 * step * rng.uniform(-1, 1, i.size)
    y = 0.5 + (j.ravel() + 0.5) * step + 0.1 * step * rng.uniform(-1, 1, i.size)
    volume = 0.5
    true = volume / step**2
    grid, flow = sheet_component(size)
    depth, nodes = read_depth(flow, x, y, volume)
    assert np.mean(depth) == pytest.approx(true, rel=0.10)
    assert np.all(np.abs(depth / true - 1.0) < 0.25)  # no particle far off
    core = grid.core_nodes
    assert np.mean(nodes[core]) == pytest.approx(true, rel=0.10)
    # conservative: the node depths hold the particles' volume
    assert nodes[core].sum() * grid.dx**2 == pytest.approx(volume * x.size, rel=0.01)
    if spacing == 3.0:
        grid, fixed = sheet_component(size, "fixed")
        depth, _ = read_depth(fixed, x, y, volume)
        assert np.mean(depth) > 2.0 * true  # the floor of a fixed kernel


def test_isolated_particle_depth_floor_and_volume():
    """An isolated particle spreads its volume over the largest kernel, H = 4 d0.

    A lone particle has no depth of its own beyond its kernel: it reads
    V W(0; 4 d0) = 0.035 particle_height (within 10 %), a sixteenth of the
    fixed kernel's floor, and the node depths around it hold its volume
    within 1 % (quadrature of a kernel 4 node spacings wide).
    """
    grid, flow = sheet_component(30)
    volume = 0.5
    depth, nodes = read_depth(flow, np.array([15.3]), np.array([15.6]), volume)
    floor = volume * wendland(0.0, 4.0)
    assert depth[0] == pytest.approx(floor, rel=0.10)
    assert depth[0] < 0.1 * volume * wendland(0.0, 1.0)
    assert nodes.sum() * grid.dx**2 == pytest.approx(volume, rel=0.01)


#: Thinnest deposit the landslide tests map (m): above the thickest that one
#: particle lays on its own at d0 = dx, V0 W(0; d0) / dx**2 = 0.557
#: particle_height = 0.139 m (a lone lump of V0 = 0.25 d0**2 with
#: critical_slope 0.3 keeps H = d0). A rim thinner than that is one particle
#: wide at d0 = dx and cannot be drawn (docs/parameters.md, particle_height).
DEPOSIT_THRESHOLD = 0.15


def landslide(d0, dx=1.0, threshold=DEPOSIT_THRESHOLD, **kwargs):
    """A block of loose soil released on a 30-degree plane that ends in a flat.

    The plane falls along x for 30 m to its foot into a flat 40 m long, 40 m
    wide (closed far edges: the deposit spreads sideways freely); the block
    is 40 m3 of soil on 5 x 8 m (thickness set so that the volume is 40 m3 on
    any grid) near the top, ``critical_slope`` 0.3 (below tan 30 degrees =
    0.58: it slides, and stops on the flat), ``manning_n`` 0.01, no mixing,
    ``particle_height`` 0.25 (the default, a quarter of the layer). Run until
    every particle has joined the bed (or 60 s). Returns the runout past the
    foot (the distance along x behind which 99 % of the deposited volume
    lies) and the deposit area (m2 thicker than ``threshold``, between nodes
    by bilinear interpolation, so that the area is not counted in whole
    cells).
    """
    nx, ny = int(70 / dx), int(40 / dx)
    grid = flat_grid((ny + 2, nx + 2), dx=dx)
    x, y = grid.x_of_node, grid.y_of_node
    foot = 30.0
    z = grid.at_node["topographic__elevation"]
    z[:] = np.tan(np.radians(30.0)) * np.maximum(foot - x, 0.0)
    block = (x > 3.0) & (x < 9.0) & (np.abs(y - 0.5 * (ny + 1) * dx) < 4.0)
    thickness = 40.0 / (block.sum() * dx * dx)
    release(grid, block, thickness)
    flow = DebrisFlowParticles(grid, critical_slope=0.3, manning_n=0.01, particle_height=0.25,
                               diffusion_coefficient=0.0, particle_spacing=d0, **kwargs)
    for _ in range(60):
        flow.run_one_step(1.0)
        if flow.number_of_particles == 0:
            break
    assert flow.number_of_particles == 0
    assert flow.budget.relative_error < 1e-9
    deposit = grid.at_node["debris_flow__deposit_thickness"].reshape(grid.shape)
    assert deposit.sum() * dx * dx == pytest.approx(40.0, rel=1e-9)
    # runout: the volume behind each cell's downstream edge, interpolated
    behind = np.cumsum(deposit.sum(axis=0)) / deposit.sum()
    runout = np.interp(0.99, behind, grid.x_of_node[: grid.shape[1]] + 0.5 * dx) - foot
    return float(runout), interpolated_area(deposit, dx, threshold)


def interpolated_area(field, dx, threshold, samples=8):
    """Area (m2) where the bilinear interpolant of a node field exceeds ``threshold``."""
    ny, nx = field.shape
    s = (np.arange((nx - 1) * samples) + 0.5) / samples
    t = (np.arange((ny - 1) * samples) + 0.5) / samples
    i, j = s.astype(int), t.astype(int)
    fx, fy = (s - i)[None, :], (t - j)[:, None]
    below = field[np.ix_(j, i)] * (1 - fx) + field[np.ix_(j, i + 1)] * fx
    above = field[np.ix_(j + 1, i)] * (1 - fx) + field[np.ix_(j + 1, i + 1)] * fx
    inside = below * (1 - fy) + above * fy > threshold
    return float(inside.sum() * (dx / samples) ** 2)


@pytest.fixture(scope="module")
def landslides():
    return {"d0=dx": landslide(1.0), "d0=dx/2": landslide(0.5),
            "half step": landslide(1.0, courant_number=HALF_COURANT),
            "2 m cells": landslide(1.0, dx=2.0), "2 m cells, d0=dx": landslide(2.0, dx=2.0)}


@pytest.mark.parametrize("case", ["d0=dx/2", "half step", "2 m cells"])
def test_landslide_runout_and_deposit_area_converge(landslides, case):
    """Runout and deposit area within 5 % at half the particle size, half the step, twice the cells.

    Against d0 = dx = 1 m: d0 = 0.5 m, half the step, and the same particles
    (d0 = 1 m) on 2 m cells. Measured (runout, area above 0.15 m): 14.2 m,
    106 m2 at d0 = dx = 1 m; 14.2 m, 106 m2 at d0 = 0.5 m; 14.2 m, 106 m2 at
    half the step; 14.7 m, 107 m2 on 2 m cells. Coarser still, d0 = dx = 2 m
    (the block is then 3 particles across) gives 14.8 m and 101 m2, 0.5 %
    and 6 % from d0 = 1 m on the same 2 m cells (3.9 % on the area before
    the Manning term was made implicit in the end-of-step speed, which had
    slowed the coarse particles' longer steps the most), 4.3 % and 4.9 %
    from d0 = dx on 1 m cells (the next test). The area above 5 cm does not
    converge between d0 = dx and dx/2 (147 against 165 m2; 170 at dx/4):
    that rim is thinner than one particle can lay at d0 = dx
    (:data:`DEPOSIT_THRESHOLD`).
    """
    runout, area = landslides[case]
    reference = landslides["d0=dx"]
    assert reference[0] > 10.0  # it did run out onto the flat
    assert runout == pytest.approx(reference[0], rel=0.05)
    assert area == pytest.approx(reference[1], rel=0.05)


@pytest.mark.slow
def test_a_thin_deposit_converges_once_one_particle_is_thinner_than_it():
    """The area above 5 cm: within 6 % between d0 = dx/2 and dx/4 (1 m cells).

    One particle lays 0.035 m at d0 = dx/2 and 0.009 m at dx/4, both below
    the threshold (at d0 = dx it lays 0.14 m, and the 5 cm rim is not drawn:
    147 m2 against 165). Measured: 165 and 170 m2 (3 %); 162.6 and 171.2 m2
    (5.3 %) since issue 22, where a body of debris joins the bed at once
    when it is all still (5 % before).
    """
    half = landslide(0.5, threshold=0.05)[1]
    quarter = landslide(0.25, threshold=0.05)[1]
    assert quarter == pytest.approx(half, rel=0.06)


def test_landslide_deposit_is_the_same_on_both_grids(landslides):
    """d0 = dx on 1 m and 2 m cells: runout within 6 %, area above 0.15 m within 5 %.

    Measured: 14.2 and 14.8 m (4.3 %), 106 and 101 m2 (4.9 %; 2.3 % before
    the Manning term was made implicit in the end-of-step speed). The runout's
    tolerance is wider than between particle sizes: on 2 m cells the 99 %
    point is read from cells of 2 m, each 14 % of the runout.
    """
    fine, coarse = landslides["d0=dx"], landslides["2 m cells, d0=dx"]
    assert coarse[0] == pytest.approx(fine[0], rel=0.06)
    assert coarse[1] == pytest.approx(fine[1], rel=0.05)


def test_variable_pair_forces_conserve_momentum():
    """With H_ij = (H_i + H_j)/2 the pressure pair terms are antisymmetric.

    A random cloud of unequal particles, dense in the middle and sparse at
    its edge (H from d0 to the cap), far from any wall: sum_i V_i a_i is zero
    to round-off (1e-12 of sum_i V_i |a_i|), while the depth is not uniform.
    """
    grid, flow = sheet_component(40)
    rng = np.random.default_rng(3)
    radius = np.concatenate([6.0 * rng.uniform(0.0, 1.0, 150) ** 1.5,
                             rng.uniform(8.0, 10.0, 6)])
    angle = rng.uniform(0.0, 2.0 * math.pi, radius.size)
    x = 20.0 + radius * np.cos(angle)
    y = 20.0 + radius * np.sin(angle)
    solver = flow._solver
    p = ParticleSet()
    p.append(x, y, rng.uniform(0.2, 0.8, x.size), np.zeros(x.size))
    solver.particles = p
    for _ in range(6):
        solver.compute_forces(p, flow._node_code)
    h = solver.smoothing_lengths(p)
    assert h.min() < 1.2 and h.max() > 3.0  # the smoothing lengths do vary
    data = p.data
    volume = data[VOLUME, : p.n]
    ax, ay = data[AX, : p.n], data[AY, : p.n]
    scale = np.sum(volume * np.hypot(ax, ay))
    assert abs(np.sum(volume * ax)) < 1e-12 * scale
    assert abs(np.sum(volume * ay)) < 1e-12 * scale


def test_keywords_and_the_default_particle_height():
    """particle_height=None is a quarter of the thickest layer, or makes 100 particles of the
    whole volume if that is less; the fixed kernel is a keyword."""
    grid = flat_grid((6, 6))
    flow = DebrisFlowParticles(grid)
    assert flow.particle_height == 0.5  # no layer yet: DEFAULT_PARTICLE_HEIGHT
    assert flow.smoothing_length == "variable"
    water = grid.at_node["surface_water__depth"]  # the grid's sheet added it, empty
    water[grid.core_nodes[:3]] = [0.4, 1.2, 0.8]
    assert DebrisFlowParticles(grid).particle_height == pytest.approx(2.4 / 100)  # < 1.2 / 4
    wide = flat_grid((8, 8))  # 36 core nodes under 1.2 m: 43.2 m3, 144 particles at 0.3 m
    wide.add_zeros("surface_water__depth", at="node")[wide.core_nodes] = 1.2
    assert DebrisFlowParticles(wide).particle_height == pytest.approx(0.3)
    assert DebrisFlowParticles(grid, particle_height=0.1).particle_height == 0.1
    paper = DebrisFlowParticles(grid, pressure_model="paper")
    assert paper.smoothing_length == "fixed"
    with pytest.raises(ValueError):
        DebrisFlowParticles(grid, pressure_model="paper", smoothing_length="variable")
    with pytest.raises(ValueError):
        DebrisFlowParticles(grid, smoothing_length="adaptive")
