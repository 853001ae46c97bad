"""The shear erosion law (docs/model.md Section 6b): the USGS flume in kind, films, real terrain.

The flume runs of this module (:func:`flume.usgs_flume`: 95 m at 31 degrees,
2 m wide, a 2-degree pad; 6 m3 of saturated debris behind a gate; a 12 cm bed
over 47 m) take a few seconds each. The material: ``critical_slope`` 0.35
(the flume's debris moves on 31 degrees, about tan 19 degrees: liquefied,
Iverson et al. 2011) and ``manning_n`` 0.02 (fronts at 7-8 m/s, as in the
flume); everything else at the defaults.
"""

from pathlib import Path

import numpy as np
import pytest
from landlab import RasterModelGrid
from scipy.ndimage import binary_dilation

from cases import COURANT, HALF_COURANT, hillside_with_film
from flume import USGS, channel_uptake, usgs_flume
from landlab_debris import DebrisFlowParticles

FLUME_FLOW = dict(critical_slope=0.35, manning_n=0.02, particle_height=0.125)
#: Saturation of the bed in each case: saturated, and "dry" (water well below
#: saturation, as in the flume's drier beds); "rigid" has no bed.
BEDS = {"wet": 1.0, "dry": 0.1, "rigid": 0.0}
DURATION = 30.0
RECORD = 0.2


def run_flume(kind, dx=0.5, particle_spacing=None, courant_number=COURANT):
    """Run the USGS flume with a ``kind`` of bed; return the figures of the flume table.

    ``scour_rate``: the median over the bed's nodes that lost at least half
    of their bed of the rate (m/s, normal to the flume) at which the bed fell
    from 10 % to 90 % of its final erosion; ``front_speed``: 40 m over the
    time the front (``arrival_depth`` 0.1 m) took from 20 to 60 m below the
    gate; ``reach``: how far (m) past the slope break the flow was at least
    2 cm deep or left at least 1 cm of deposit.
    """
    grid, slope_break = usgs_flume(dx=dx, bed=kind != "rigid")
    flow = DebrisFlowParticles(grid, bed_saturation=BEDS[kind], particle_spacing=particle_spacing,
                               courant_number=courant_number, **FLUME_FLOW)
    bed = grid.at_node["soil__depth"].copy()
    bed_nodes = np.flatnonzero((bed > 0.0) & (bed < 0.5))  # the 12 cm bed, not the release
    times, eroded = [0.0], [np.zeros(bed_nodes.size)]
    while times[-1] < DURATION - 1e-9 and (flow.number_of_particles or times[-1] == 0.0):
        flow.run_one_step(RECORD)
        times.append(times[-1] + RECORD)
        eroded.append(grid.at_node["debris_flow__erosion_depth"][bed_nodes].copy())
    times, eroded = np.array(times), np.array(eroded)
    cos_flume = np.cos(np.radians(USGS["angle"]))
    rates = []
    for k in range(bed_nodes.size):
        final = eroded[-1, k]
        if final < 0.5 * bed[bed_nodes[k]]:
            continue
        t10, t90 = np.interp([0.1 * final, 0.9 * final], eroded[:, k], times)
        if t90 > t10:
            rates.append(0.8 * final * cos_flume / (t90 - t10))
    x = grid.x_of_node
    top = x[grid.core_nodes].max()
    arrival = grid.at_node["debris_flow__arrival_time"]

    def first_arrival(below_gate):
        at = (np.abs(x - (top - below_gate * cos_flume)) < 0.5 * dx) & np.isfinite(arrival)
        return arrival[at].min()

    reached = ((grid.at_node["debris_flow__max_flow_depth"] >= 0.02)
               | (grid.at_node["debris_flow__deposit_thickness"] >= 0.01)) & (x <= slope_break)
    budget = flow.budget
    return {
        "uptake": budget.soil.entrained,
        "uptake_water": budget.water.entrained,
        "bed_soil": float(np.sum(bed[bed_nodes]) * dx * dx * 0.6),
        "scour_rate": float(np.median(rates)) if rates else 0.0,
        "scoured_nodes": len(rates) / max(bed_nodes.size, 1),
        "front_speed": 40.0 / (first_arrival(60.0) - first_arrival(20.0)),
        "reach": float(slope_break - x[reached].min()) if reached.any() else 0.0,
        "relative_error": budget.relative_error,
    }


@pytest.fixture(scope="module")
def flume_runs():
    return {kind: run_flume(kind) for kind in BEDS}


def test_a_saturated_bed_is_scoured_at_the_measured_rate(flume_runs):
    """Progressive scour at 5-10 cm/s within a factor 2 (Reid et al. 2011), all along the bed.

    Measured 4.0 cm/s (median of the 240 bed nodes, each scoured through).
    """
    wet = flume_runs["wet"]
    assert wet["scoured_nodes"] > 0.9
    assert 0.025 <= wet["scour_rate"] <= 0.20
    assert wet["relative_error"] < 1e-9


def test_a_saturated_bed_grows_the_flow_and_its_runout(flume_runs):
    """The flow takes up most of the bed, more than doubles, and runs farther on the pad.

    Measured: 5.04 m3 of soil, the bed's, with 3.4 m3 of pore water, on top of the 6 m3
    released (2.4 times the volume); 13.5 m on the pad against 8.0 m over the
    rigid flume (18.0 m before c_eq became what a moving flow can carry:
    on the 2-degree pad the flow now lays down more of what it carries; 14.0
    m before the pad's c_eq was that of its slope over the flow's reach,
    issue 23).
    """
    wet, rigid = flume_runs["wet"], flume_runs["rigid"]
    assert wet["uptake"] > 0.5 * wet["bed_soil"]
    grown = (USGS["release"] + wet["uptake"] + wet["uptake_water"]) / USGS["release"]
    assert grown > 1.8
    assert wet["reach"] > rigid["reach"] + 2.0  # four nodes of 0.5 m farther
    assert rigid["uptake"] < 0.02 * wet["uptake"]  # its own deposit, at the gate


def test_a_dry_bed_is_hardly_touched_and_the_flow_goes_no_farther(flume_runs):
    """A bed at 10 % saturation loses a small fraction of what the saturated one does.

    It holds with its friction, and the flow (at c_max) cannot carry its
    soil with the air of its pores (measured 0.002 m3, 0.04 % of the wet
    bed's uptake; 0.005 m3 before issue 23's fix); it reaches no farther
    than over the rigid flume (8.0 m both).
    """
    dry, wet, rigid = flume_runs["dry"], flume_runs["wet"], flume_runs["rigid"]
    assert dry["uptake"] < 0.05 * wet["uptake"]
    assert dry["reach"] <= rigid["reach"] + 0.5  # within a node
    assert dry["front_speed"] == pytest.approx(rigid["front_speed"], rel=0.1)
    assert dry["relative_error"] < 1e-9


@pytest.mark.slow
@pytest.mark.parametrize("dx, d0, courant", [(0.5, 0.25, COURANT), (0.5, 0.5, HALF_COURANT)],
                         ids=["d0=dx/2", "half-step"])
def test_flume_uptake_does_not_depend_on_the_particle_size(flume_runs, dx, d0, courant):
    """The saturated flume takes up the same bed within 10 % at half the particle size and step.

    Measured 5.052 m3 at d0 = dx = 0.5 m; +0.6 % at d0 = dx/2, +0.03 % at
    half the step.
    """
    run = run_flume("wet", dx=dx, particle_spacing=d0, courant_number=courant)
    assert run["uptake"] == pytest.approx(flume_runs["wet"]["uptake"], rel=0.10)


@pytest.fixture(scope="module")
def channel_reference():
    """The loose channel's uptake at d0 = dx = 2 m and the default step."""
    return channel_uptake(2.0, 2.0, COURANT, "shear")


@pytest.mark.parametrize("dx, d0, courant", [(2.0, 1.0, COURANT), (2.0, 2.0, HALF_COURANT),
                                              (2.0, 1.0, HALF_COURANT), (1.0, 1.0, COURANT)],
                         ids=["d0=dx/2", "half-step", "d0=dx/2,half-step", "d0=dx=1"])
def test_channel_uptake_does_not_depend_on_the_particle_size(channel_reference, dx, d0,
                                                             courant):
    """4 m3/s of water over 2 m of loose soil on a 0.25 channel: the same uptake within 10 %.

    The issue's bound, at two particle sizes and two steps. Measured 20 Dec
    2026 (issue 23's fix: c_eq from the slope over the flow's reach 2H,
    muddy water laying its soil at the settling rate): 0.1595 m3 of soil per
    m3 of water at d0 = dx = 2 m; -2.2 % at d0 = dx/2, +2.7 % at half the
    step, +2.5 % at both, +1.8 % at d0 = dx = 1 m (before it: 0.1599; -2.5,
    +0.6, +2.3, -4.3 %, with seeds 0-2 of the seeding jitter within 1.7 % of
    one another in each case), so 10 % is 3.7 times the largest difference
    (2.3 times before). It was +22 % at
    d0 = dx/2 (+1 % to +32 % over three seeds) while c_eq was Takahashi's
    i_cr^-1(S), the load of a flow at rest: a flow loaded to it stalled under
    its yield, settled where it took the soil up and was taken up again, a
    churn whose outcome the particle size and the seed decided; c_eq as the
    load a moving flow keeps (less its drag slope) made it converge. At
    d0 = dx = 4 m (four nodes across the channel) it is -17 %: particles
    that come to rest lay half the soil taken up back on the bed (16.6 of
    32.5 m3, against 0.5 of 19.7 m3 at 2 m), the rest rule's share at that
    resolution, not the exchange's.
    """
    assert 0.05 < channel_reference <= 0.214 / (1.0 - 0.214)  # a real uptake, within capacity
    assert channel_uptake(dx, d0, courant, "shear") == pytest.approx(channel_reference, rel=0.10)


@pytest.mark.parametrize("film", [0.005, 0.02])
@pytest.mark.parametrize("gradient", [0.3, 0.6])
def test_a_film_leaves_a_vegetated_hillslope_alone(film, gradient):
    """Films of 5 and 20 mm over 1 m of soil on slopes of 0.3-0.6: under 1 % of the soil lost.

    The same films took up 1.5 times their water in soil under the mixing
    law (tests/test_entrainment.py): a film's shear, ``rho g h S`` of 15-120
    Pa, does not pass the default 100 Pa and the top layer's weight.
    """
    grid, flow = hillside_with_film(film, gradient)
    soil_before = flow.budget.soil.bed
    for _ in range(30):
        flow.run_one_step(2.0)
    budget = flow.budget
    assert soil_before - budget.soil.bed <= 0.01 * soil_before
    assert budget.relative_error < 1e-9


#: A sheet of flow in steady uniform motion over an erodible plane: gradient,
#: depth (m), speed (m/s) and Manning n; its bed saturated and with no
#: strength under no load, so only the top layer's weight holds it.
SHEET = dict(gradient=0.15, depth=0.5, speed=2.0, manning_n=0.05)


def exchange_under_a_sheet(concentration, dt=0.1):
    """Soil (m3) the sheet at ``concentration`` takes up and lays down over ``dt``.

    One particle of 1 m2 footprint over each of the 5 x 5 inner nodes of a
    plane, moving downhill at the sheet's speed; one exchange
    (:func:`landlab_debris.physics.erosion.exchange`), in the small-slope
    form of the resistance terms, in which the sheet is uniform when
    ``S = i_cr(c) + n^2 u^2 / h^(4/3)``.
    """
    from landlab_debris.solver.particles import DEPTH

    grid = RasterModelGrid((9, 9), xy_spacing=1.0)
    grid.add_field("topographic__elevation", SHEET["gradient"] * grid.x_of_node + 1.0, at="node")
    grid.add_ones("soil__depth", at="node")
    flow = DebrisFlowParticles(grid, manning_n=SHEET["manning_n"], gravity_model="small_slope",
                               bed_saturation=1.0, bed_critical_shear_stress=0.0)
    inner = (np.abs(grid.x_of_node - 4.0) <= 2.0) & (np.abs(grid.y_of_node - 4.0) <= 2.0)
    k = int(inner.sum())
    h = SHEET["depth"]
    solver = flow._solver
    solver.particles.append(grid.x_of_node[inner], grid.y_of_node[inner], np.full(k, h),
                            np.full(k, concentration * h), vx=np.full(k, -SHEET["speed"]),
                            vy=np.zeros(k))
    solver.particles.data[DEPTH, :k] = h
    solver.exchange_with_bed(solver.particles, dt, flow._grid_arrays(), flow._bed)
    return solver.entrained_soil, solver.deposited_soil


def test_a_uniform_flow_at_capacity_neither_erodes_nor_deposits():
    """A sheet in steady uniform motion carries what it can: it takes up and lays down nothing.

    Uniform, the sheet spends its slope on its yield and its drag, ``S =
    i_cr(c) + n^2 u^2 / h^(4/3)``: that c is what it can carry and keep
    moving (the law's c_eq). Before issue 23's fix c_eq was i_cr^-1(S), the
    concentration of a flow at rest, and this sheet (c = 0.107 against
    0.129) took up 0.059 m3 of soil in 0.1 s (the same sheet at half its
    soil 0.042), on its way to c_eq, where its yield holds it and it lays
    everything down. Bound: c and c_eq differ by round-off, so what it takes
    or lays is round-off of its 1.34 m3 of soil (measured 2e-15 m3; 1e-9
    of it allowed); the same sheet at half its soil takes up its bed.
    """
    from landlab_debris.physics.friction import LINEAR, concentration_of

    drag = SHEET["manning_n"] ** 2 * SHEET["speed"] ** 2 / SHEET["depth"] ** (4.0 / 3.0)
    c = concentration_of(SHEET["gradient"] - drag, 0.7, 0.6, LINEAR, 1.65)
    static = concentration_of(SHEET["gradient"], 0.7, 0.6, LINEAR, 1.65)
    assert c < static - 0.02  # the drag matters
    entrained, deposited = exchange_under_a_sheet(c)
    carried = 25 * c * SHEET["depth"]
    assert entrained <= 1e-9 * carried
    assert deposited <= 1e-9 * carried
    under, _ = exchange_under_a_sheet(0.5 * c)
    assert under > 1e-3 * carried  # an erodible bed: a sheet under capacity takes it up


def test_muddy_water_at_rest_lays_its_soil_at_the_law_s_rate():
    """A still pool of muddy water lays its soil over h / w, not in one settle time.

    7 x 7 particles 0.3 m deep at c = 0.03 at rest on a flat walled bed: the
    yield of their soil holds them (the flow of a pool's edge, or of water
    pausing on a flat). The law lays soil at a bed rise of ``w (c - c_eq) /
    c_max`` (``c_eq`` 0 on the flat), with the settling speed ``w = eps
    sqrt(tau_c / rho)`` of the deposit (1.27 cm/s), so the soil left in the
    water falls as ``exp(-t w / h)``: measured 8.5 / 35.0 / 99.6 % laid
    after 2 / 10 / 120 s against 8.1 / 34.5 / 99.4 % (the water shrinks by
    5 % as it gives the deposit its pore water). Until issue 23's fix the
    pool laid all of it after the settle time (0.1 s), as it still does with
    ``erosion_coefficient`` 0 (the law's exchange off), and on hugo_site
    water pausing on the flats laid 112 m3 of soil that the next surge took
    up again.
    """
    from landlab_debris.solver.particles import DEPTH

    h, c = 0.3, 0.03

    def pool(**keywords):
        grid = RasterModelGrid((9, 9), xy_spacing=1.0)
        grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
        grid.add_zeros("topographic__elevation", at="node")
        grid.add_ones("soil__depth", at="node")
        flow = DebrisFlowParticles(grid, **keywords)
        core = grid.core_nodes
        flow._solver.particles.append(grid.x_of_node[core], grid.y_of_node[core],
                                      np.full(core.size, h), np.full(core.size, c * h))
        flow._solver.particles.data[DEPTH, :core.size] = h
        return flow, core.size

    flow, particles = pool()
    carried, bed = flow.budget.soil.moving, flow.budget.soil.bed
    # the deposit's critical shear stress: its top layer's weight (no strength, saturated)
    hold = 0.6 * flow.bed_layer_thickness * 1.65 * 9.81 * 0.7
    settling = flow.erosion_coefficient * np.sqrt(hold / (1.0 + 1.65 * c))
    assert settling == pytest.approx(0.0127, abs=1e-4)
    elapsed = 0.0
    for dt, tolerance in ((2.0, 0.15), (8.0, 0.1), (110.0, 0.01)):
        flow.run_one_step(dt)
        elapsed += dt
        soil = flow.budget.soil
        laid = 1.0 - soil.moving / carried
        assert laid == pytest.approx(1.0 - np.exp(-elapsed * settling / h), rel=tolerance)
        assert soil.bed - bed == pytest.approx(carried - soil.moving, rel=1e-9)
    assert flow.number_of_particles == particles  # its water stays
    # with the shear law's exchange off, a particle at rest joins the bed as before
    off, _ = pool(erosion_coefficient=0.0)
    off.run_one_step(1.0)
    assert off.budget.soil.moving == 0.0


def test_bad_erosion_parameters():
    grid = RasterModelGrid((5, 5))
    grid.add_zeros("topographic__elevation", at="node")
    grid.add_zeros("soil__depth", at="node")
    with pytest.raises(ValueError, match="erosion_law"):
        DebrisFlowParticles(grid, erosion_law="takahashi")
    with pytest.raises(ValueError, match="erosion_coefficient"):
        DebrisFlowParticles(grid, erosion_coefficient=-0.1)
    with pytest.raises(ValueError, match="bed_critical_shear_stress"):
        DebrisFlowParticles(grid, bed_critical_shear_stress=np.full(25, -1.0))
    flow = DebrisFlowParticles(grid, erosion_law="mixing", bed_critical_shear_stress=50.0)
    assert flow.erosion_law == "mixing"
    assert float(flow.bed_critical_shear_stress[0]) == 50.0


def rain_on_hugo_site(law):
    """50 mm/hr for 30 min and 30 min of drainage on hugo_site with 1 m of soil."""
    from landlab.components import FlowAccumulator
    from overland_reference import dem_grid

    grid, _ = dem_grid(Path(__file__).resolve().parent.parent / "examples" / "hugo_site"
                       / "hugo_site.asc")
    accumulator = FlowAccumulator(grid, flow_director="D8",
                                  depression_finder="DepressionFinderAndRouter")
    accumulator.run_one_step()
    area = grid.at_node["drainage_area"].copy()
    soil = grid.add_zeros("soil__depth", at="node")
    core = grid.core_nodes
    soil[core] = 1.0
    grid.at_node["topographic__elevation"][core] += 1.0
    flow = DebrisFlowParticles(grid, rainfall_intensity=50.0, erosion_law=law)
    for minute in range(60):
        if minute == 30:
            flow.rainfall_intensity = 0.0
        flow.run_one_step(60.0)
    return grid, flow, area


@pytest.mark.slow
def test_rain_on_a_real_dem_leaves_its_hillslopes():
    """hugo_site: the hillslopes (drainage area under 5,000 m2) keep 99 % of their soil.

    And the erosion lies in the channels: within one node of a node of
    drainage area 5,000 m2 or more (a channel's flow is two or three nodes
    wide; D8 gives its area to one of them), a good part of it on those
    nodes; gross entrained soil <= 1.5 times the net bed loss (the issue's
    bound), and little laid back where it was taken. Measured 20 Dec 2026
    (benchmarks/bench_churn.py, the runoff on the grid, the default): 88.2
    m3 of soil entrained for a net bed loss of 71.6 m3 (1.23 times; 67.2 m3
    left through the outlet, 4.5 m3 still in the water), 100 % of the
    erosion within one node of the channels, 47 % on the channel nodes, 9.1
    of the 147 m3 of bed eroded laid again on the node it came from (6 %).
    Before issue 23's fix (c_eq from the node-to-node descent; muddy water
    laying its soil at once where it paused): 221.8 m3 for 48.9 (4.5
    times), 58 % on the channel nodes, 169 of 370 m3 laid back: the churn
    of the flats of the DEM's whole-metre terraces, which also inflated the
    channel nodes' share. The bounds leave a margin of 1.2 times on the
    ratio (the issue's 1.5), 0.85 of the channel share (0.4) and 2.4 times
    on what is laid back (15 %).
    """
    grid, flow, area = rain_on_hugo_site("shear")
    budget = flow.budget
    core = np.zeros(grid.number_of_nodes, dtype=bool)
    core[grid.core_nodes] = True
    hillslope = core & (area < 5000.0)
    lost = -np.minimum(grid.at_node["soil__depth"] - 1.0, 0.0)
    assert lost[hillslope].sum() <= 0.01 * hillslope.sum()
    net = budget.soil.initial_bed - budget.soil.bed
    assert net > 0.0
    assert budget.soil.entrained <= 1.5 * net
    eroded = grid.at_node["debris_flow__erosion_depth"]
    channel = area >= 5000.0
    near = binary_dilation(channel.reshape(grid.shape), np.ones((3, 3))).ravel()
    assert eroded[near].sum() > 0.95 * eroded.sum()
    assert eroded[channel].sum() > 0.4 * eroded.sum()
    laid_back = np.minimum(eroded, grid.at_node["debris_flow__deposit_thickness"])
    assert laid_back.sum() <= 0.15 * eroded.sum()
    assert budget.relative_error < 1e-9
