"""Entrainment and deposition: docs/model.md Sections 5-7 and 6a, checks 6, 7, 9-11."""

import numpy as np
import pytest
from landlab import RasterModelGrid

from cases import COURANT, HALF_COURANT, hillside_with_film, release
from flume import channel_uptake, flume, run_inflow
from landlab_debris import DebrisFlowParticles

FLUME = dict(length=60, width=3, bed_from=3, bed_to=45, soil=5.0)
FLOW = dict(diffusion_coefficient=0.1, critical_slope=0.7, max_concentration=0.6,
            particle_height=0.25, manning_n=0.05, relaxation_steps=20)
INFLOW = dict(inflow_depth=0.2, inflow_at=(48, 52))


def moving_equilibrium(flow, gradient, relation, reach=(3.0, 15.0)):
    """The moving flow's concentration over ``reach`` and its c_eq there, footprint-weighted.

    c_eq = i_cr^-1(S - n^2 u^2 / h^(4/3)): Takahashi's i_cr^-1(S) less the
    slope the flow's own turbulent drag (Manning, n = 0.05) spends
    (:func:`landlab_debris.physics.shear_rates.equilibrium_concentration`).
    """
    from landlab_debris.physics.friction import LINEAR, TAKAHASHI, concentration_of

    p = flow.particles
    at = p["moving"] & (p["x"] >= reach[0]) & (p["x"] <= reach[1]) & (p["depth"] > 0.0)
    footprint = p["volume"][at] / p["depth"][at]
    drag = FLOW["manning_n"] ** 2 * (p["vx"][at] ** 2 + p["vy"][at] ** 2) / p["depth"][at] ** (
        4.0 / 3.0)
    drag = np.average(drag, weights=footprint)
    code = {"linear": LINEAR, "takahashi": TAKAHASHI}[relation]
    c_eq = concentration_of(gradient - drag, 0.7, 0.6, code, 1.65)
    return np.average(p["c"][at], weights=footprint), c_eq, concentration_of(gradient, 0.7, 0.6,
                                                                             code, 1.65)


@pytest.mark.parametrize("gradient", [0.2, 0.35])
def test_outflow_tends_to_the_equilibrium_concentration(gradient):
    """Water over a loose bed carries c_eq = i_cr^-1(S - its drag slope) off the reach (15 %).

    A check of the closure, not an emergent result: the uptake law tends to
    c_eq by construction (docs/model.md Section 6b): the soil a flow can
    carry and keep moving, Takahashi's i_cr^-1(S) less the slope its own
    turbulent drag spends. What it tests is that the flow gets there within
    the reach, and that nothing else (deposition, mixing, the slope the flow
    reads) moves it off; the tests below can fail. Measured over the last 12
    m of the bed after 32 s (20 Dec 2026): c 0.132 against c_eq 0.137 at S =
    0.2 (Takahashi's static 0.171), 0.256 against 0.278 at 0.35 (0.300).
    """
    grid = flume(gradient, **FLUME)
    base = grid.at_node["topographic__elevation"] - grid.at_node["soil__depth"]
    flow, out = run_inflow(grid, 32.0, **INFLOW, **FLOW)
    # the grid keeps topographic__elevation = base + soil__depth
    np.testing.assert_allclose(
        grid.at_node["topographic__elevation"] - grid.at_node["soil__depth"], base,
        rtol=0, atol=1e-12)
    soil, water = out.sum(axis=0)
    assert soil + water > 10.0  # a real outflow, not a trickle
    carried, c_eq, static = moving_equilibrium(flow, gradient, "linear")
    assert static == pytest.approx(0.6 * gradient / 0.7)
    assert carried == pytest.approx(c_eq, rel=0.15)
    assert soil / (soil + water) < static  # a flow at i_cr^-1(S) would stop: it leaves richer
    # the flow grew by eating its bed
    budget = flow.budget
    assert budget.soil.initial_bed - budget.soil.bed > 5.0
    assert np.any(grid.at_node["debris_flow__erosion_depth"] > 0.0)
    assert budget.relative_error < 1e-9


def test_takahashi_relation_sets_its_own_equilibrium():
    """With critical_slope_relation="takahashi" the flow tends to its inverse (15 %).

    Measured: c 0.184 against c_eq 0.187 (Takahashi's static 0.201).
    """
    gradient = 0.35
    grid = flume(gradient, **FLUME)
    flow, out = run_inflow(grid, 32.0, **INFLOW, **FLOW, critical_slope_relation="takahashi")
    carried, c_eq, static = moving_equilibrium(flow, gradient, "takahashi")
    assert abs(static - 0.6 * gradient / 0.7) > 0.05  # distinct from the linear relation
    assert carried == pytest.approx(c_eq, rel=0.15)
    assert flow.budget.relative_error < 1e-9


def test_eroded_volume_does_not_depend_on_the_time_step():
    """Halving the internal step changes the eroded volume by less than 5 %."""
    eroded = []
    for courant in (COURANT, HALF_COURANT):
        grid = flume(0.35, **FLUME)
        flow, _ = run_inflow(grid, 28.0, **INFLOW, **FLOW, courant_number=courant)
        budget = flow.budget
        eroded.append(budget.soil.initial_bed - budget.soil.bed)
        assert budget.relative_error < 1e-9
    assert eroded[0] > 5.0
    assert eroded[1] == pytest.approx(eroded[0], rel=0.05)


def test_no_erosion_of_bedrock():
    grid = flume(0.35, **dict(FLUME, soil=0.0))
    before = grid.at_node["topographic__elevation"].copy()
    flow, out = run_inflow(grid, 20.0, **INFLOW, **FLOW)
    np.testing.assert_array_equal(grid.at_node["topographic__elevation"], before)
    assert np.all(grid.at_node["soil__depth"] == 0.0)
    assert np.all(grid.at_node["debris_flow__erosion_depth"] == 0.0)
    assert out[:, 0].sum() == 0.0  # only water left
    assert out[:, 1].sum() > 0.0
    assert flow.budget.relative_error < 1e-9


def test_untouched_bed_is_stable_with_mixing_on():
    """1 m of soil on a 45-degree slope, no release, no water, D > 0: exactly unchanged."""
    grid = RasterModelGrid((10, 10))
    grid.add_field("topographic__elevation", grid.x_of_node + 1.0, at="node")
    grid.add_ones("soil__depth", at="node")
    before = {k: grid.at_node[k].copy() for k in ("topographic__elevation", "soil__depth")}
    flow = DebrisFlowParticles(grid, diffusion_coefficient=0.1, critical_slope=0.2)
    for _ in range(60):
        flow.run_one_step(1.0)
    for name, values in before.items():
        np.testing.assert_array_equal(grid.at_node[name], values)


def test_deposition_on_a_slope_break():
    """Material whose i_cr lies between the two gradients stops on the gentle reach."""
    steep, gentle, icr = 0.6, 0.1, 0.3
    grid = RasterModelGrid((8, 90), xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    x = grid.x_of_node
    break_at = 50.0
    z = np.where(x > break_at, gentle * break_at + steep * (x - break_at), gentle * x)
    grid.add_field("topographic__elevation", z, at="node")
    grid.add_zeros("soil__depth", at="node")
    source = (x >= 75) & (x <= 85) & (grid.status_at_node == 0)
    release(grid, source, 1.0)
    flow = DebrisFlowParticles(grid, critical_slope=icr, particle_height=0.25, manning_n=0.05)
    released = 0.6 * source.sum() * 1.0
    for _ in range(120):
        flow.run_one_step(1.0)
        if flow.number_of_particles == 0:
            break
    assert flow.number_of_particles == 0
    deposit = grid.at_node["debris_flow__deposit_thickness"]
    # it ran past the break and stopped on the gentle reach
    on_gentle = deposit[x <= break_at + 1].sum() * 1.0
    assert on_gentle > 0.9 * deposit.sum()
    budget = flow.budget
    assert budget.soil.released == pytest.approx(released, rel=1e-12)
    # all of it lies on the bed: what it laid down and took up again (its
    # own fresh deposit, as weak as itself, under the shear law: measured
    # 0.04 %) counts both ways
    net = budget.soil.deposited - budget.soil.entrained
    assert abs(net - budget.soil.released) <= 1e-9 * released
    assert budget.soil.entrained <= 0.01 * released
    assert budget.relative_error < 1e-9


def test_coupling_with_depth_dependent_diffuser():
    """Another component's change of soil__depth is the next step's bed, and budgeted."""
    from landlab.components import DepthDependentDiffuser

    grid = RasterModelGrid((12, 12), xy_spacing=1.0)
    z = grid.add_field("topographic__elevation", 0.5 * grid.x_of_node, at="node")
    soil = grid.add_ones("soil__depth", at="node")
    grid.add_field("bedrock__elevation", z - soil, at="node")
    grid.add_zeros("soil_production__rate", at="node")
    z += 0.0
    release = grid.add_zeros("debris_flow__release_thickness", at="node")
    release[(grid.x_of_node >= 7) & (grid.x_of_node <= 9) & (grid.status_at_node == 0)] = 0.5
    flow = DebrisFlowParticles(grid, diffusion_coefficient=0.01, critical_slope=0.3,
                               particle_height=0.25, bed_saturation=0.5)
    # shorter than settle_time (1 s): nothing has joined the bed yet, so every
    # node the diffuser changes holds in-situ soil, whatever the step
    flow.run_one_step(0.5)
    diffuser = DepthDependentDiffuser(grid, linear_diffusivity=5.0, soil_transport_decay_depth=0.5)
    before = soil.copy()
    diffuser.run_one_step(5.0)
    changed = soil - before
    assert np.any(changed != 0.0)
    external = float(changed.sum()) * 1.0
    bed_before = flow.budget.soil.bed
    flow.run_one_step(0.5)
    budget = flow.budget
    # the change is reported as an outside change, not as a loss: in-situ
    # soil at c_max = 0.6 whose pores are half full of free water
    assert budget.soil.external == pytest.approx(0.6 * external, abs=1e-9)
    assert budget.water.external == pytest.approx(0.5 * 0.4 * external, abs=1e-9)
    assert budget.relative_error < 1e-9
    # the next call started from the changed bed: nodes the flow did not touch
    # keep the diffuser's values
    untouched = (grid.at_node["debris_flow__deposit_thickness"] == 0) & (
        grid.at_node["debris_flow__erosion_depth"] == 0)
    np.testing.assert_array_equal(soil[untouched], (before + changed)[untouched])
    assert bed_before != budget.soil.bed


@pytest.mark.parametrize("law", ["mixing", "shear"])
def test_loose_flow_does_not_entrain_an_equally_loose_bed(law):
    """A c_max landslide over dry c_max soil, even steeper than i_cr, takes none of it.

    With the paper's mixing it takes up nothing at all; with the shear law
    the dry in-situ soil, denser with its air than the flow's c_max, is
    beyond what the flow can carry (docs/model.md Section 6b), and what it
    takes up is its own fresh deposit (measured 1.5 m3 of the 25 m3
    released).
    """
    grid = RasterModelGrid((8, 40), xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, False, True)
    grid.add_field("topographic__elevation", 0.5 * grid.x_of_node, at="node")
    soil = grid.add_ones("soil__depth", at="node")
    release = grid.add_zeros("debris_flow__release_thickness", at="node")
    source = (grid.x_of_node >= 30) & (grid.x_of_node <= 36) & (grid.status_at_node == 0)
    release[source] = 1.0
    flow = DebrisFlowParticles(grid, diffusion_coefficient=0.5, critical_slope=0.3,
                               particle_height=0.25, erosion_law=law)
    for _ in range(10):
        flow.run_one_step(1.0)
    budget = flow.budget
    # it ran downhill over the loose bed (released at x = 30-36 m)...
    travelled = np.concatenate([flow.particles["x"], grid.x_of_node[
        grid.at_node["debris_flow__deposit_thickness"] > 0]])
    assert travelled.min() < 20.0
    # ... and took none of it
    if law == "mixing":
        assert budget.soil.entrained == 0.0
    else:
        assert budget.soil.entrained <= 0.1 * budget.soil.released
    assert np.all(soil[~source] >= 1.0 - 1e-12)  # the bed outside the source only gained deposits
    assert budget.relative_error < 1e-9


@pytest.fixture(scope="module")
def reference_uptake():
    return channel_uptake(2.0, 2.0, COURANT, "mixing")


@pytest.mark.parametrize("dx, d0, courant", [(4.0, 4.0, COURANT), (1.0, 1.0, COURANT),
                                              (2.0, 1.0, COURANT), (2.0, 2.0, HALF_COURANT)],
                         ids=["d0=dx=4", "d0=dx=1", "d0=dx/2", "half-step"])
def test_uptake_does_not_depend_on_the_particle_size(dx, d0, courant, reference_uptake):
    """The same inflow over the same loose channel takes up the same bed soil (6 %).

    The paper's mixing law (``erosion_law="mixing"``); the shear law's
    convergence is in tests/test_erosion_law.py.

    4 m3/s of water for 30 s on a 0.25 channel of 2 m loose soil
    (critical_slope 0.7, so c_eq = 0.214 and at most 0.27 m3 of soil per m3
    of water). The reference is d0 = dx = 2 m at the default courant (measured
    0.1892 m3/m3 on 20 Dec 2026; +3.8 %, -2.7 %, -0.6 % and -0.7 % in the four
    cases here, and the same to 0.6 % at seeds 0-2 of the seeding jitter, so
    the differences are the particle size's, not noise; 0.1884 and +3.8 %,
    -2.3 %, -0.05 %, -0.2 % on 15 Dec). The model asks for 15 %
    (docs/model.md Section 10, check 11); 6 % keeps 1.6x the largest measured
    difference. The first build took up 4x more per halving of d0.
    """
    assert 0.1 < reference_uptake <= 0.214 / (1.0 - 0.214)  # a real uptake, within capacity
    assert channel_uptake(dx, d0, courant, "mixing") == pytest.approx(reference_uptake, rel=0.06)




@pytest.mark.parametrize("film", [0.002, 0.005, 0.02])
@pytest.mark.parametrize("gradient", [0.3, 0.6])
def test_a_film_takes_up_no_more_soil_than_its_water_carries(film, gradient):
    """Films of 2-20 mm over 1 m of soil: soil lost <= W c_eq / (1 - c_eq).

    The paper's mixing law, which has no threshold (under the shear law such
    films leave the soil alone: tests/test_erosion_law.py).

    critical_slope 0.15 on slopes of 0.3-0.6: c_eq = c_max = 0.6, so the
    film's water W can carry 1.5 W of (dry, in-situ) soil; the first build
    stripped such a slope to bedrock. The bound is the uptake law's
    capacity, exact up to round-off (1e-9 relative); each node loses at most
    a few film depths (2.5 film depths, the capacity over c_max, plus the
    water that runs on to the nodes below: measured 2.5-3.1, at most 4).
    """
    grid, flow = hillside_with_film(film, gradient, erosion_law="mixing")
    water = film * grid.core_nodes.size
    soil_before = flow.budget.soil.bed
    for _ in range(30):
        flow.run_one_step(2.0)
    budget = flow.budget
    lost = soil_before - budget.soil.bed
    assert lost > 0.5 * water  # it did take up soil...
    assert lost <= water * 0.6 / 0.4 * (1.0 + 1e-9)  # ...no more than its water carries
    assert grid.at_node["debris_flow__erosion_depth"].max() <= 4.0 * film
    assert budget.relative_error < 1e-9


def test_bed_strength_apart_from_runout_friction():
    """A long-runout landslide and a stable wetted hillside at once (the mixing law).

    critical_slope 0.15 lets a landslide on a 0.4 slope run out onto the 0.1
    fan below; bed_critical_slope 0.7 keeps the soil beside its path, under
    a 1 cm film, within 1 % of its volume (the film can dilute it only below
    c = 0.6 x 0.4 / 0.7 = 0.34: 5.2 mm of soil out of 600 mm). With the bed
    as weak as the deposit (the default, the paper's model), the same film
    takes up to its c_eq = 0.6: 2.5 % of that soil.
    """
    def run(bed_critical_slope):
        grid = RasterModelGrid((32, 90), xy_spacing=1.0)
        grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
        x = grid.x_of_node
        y = grid.y_of_node
        z = np.where(x > 40, 0.1 * 40 + 0.4 * (x - 40), 0.1 * x)
        grid.add_field("topographic__elevation", z + 1.0, at="node")
        soil = grid.add_ones("soil__depth", at="node")
        core = grid.status_at_node == 0
        release = grid.add_zeros("debris_flow__release_thickness", at="node")
        slide = core & (np.abs(y - 15.5) <= 3.5) & (x >= 70) & (x <= 80)
        release[slide] = 1.0
        water = grid.add_zeros("surface_water__depth", at="node")
        beside = core & (np.abs(y - 15.5) >= 8) & (x > 42)
        water[beside] = 0.01
        flow = DebrisFlowParticles(grid, critical_slope=0.15, runoff_model="particles",
                                   bed_critical_slope=bed_critical_slope, erosion_law="mixing")
        for _ in range(60):
            flow.run_one_step(1.0)
        deposit = grid.at_node["debris_flow__deposit_thickness"]
        untouched = beside & (deposit == 0.0)
        assert untouched.sum() > 0.8 * beside.sum()
        assert flow.budget.relative_error < 1e-9
        # deposit, and material that has stopped but is still part of the flow
        # (it joins the bed once the flow around it is still: issue 22)
        p = flow.particles
        on_fan = deposit[x < 40].sum() + p["volume"][p["x"] < 39.5].sum() / grid.dx**2
        return soil[untouched].mean(), on_fan / slide.sum()

    kept, runout = run(0.7)
    assert kept >= 0.99
    # about half the landslide (1 m x its area) lies on the fan after 60 s,
    # the rest still on its way: 0.50 / 0.51 / 0.49 / 0.49 at courant_number
    # 0.1 / 0.2 / 0.3 / 0.4
    assert runout > 0.45
    kept_weak, runout_weak = run(None)
    assert kept_weak < 0.99
    assert kept_weak == pytest.approx(1.0 - 0.01 * 1.5 / 0.6, abs=0.005)
    # 10 % until issue 22; since then material at rest stays in the flow until
    # its body of debris is still, and the weak bed's run (which takes up soil
    # and is wetter) has less of it on the fan after 60 s: measured 0.66 and
    # 0.56
    print(f"on the fan after 60 s: {runout:.3f} (bed_critical_slope 0.7), "
          f"{runout_weak:.3f} (weak bed)")
    assert runout_weak == pytest.approx(runout, rel=0.2)


@pytest.mark.parametrize("gradient", [0.2, 0.35])
def test_a_steady_flow_does_not_churn_its_bed(gradient):
    """Gross entrained soil <= 1.5 x the net soil the bed lost, over a minute of inflow."""
    grid = flume(gradient, **FLUME)
    flow, out = run_inflow(grid, 60.0, **INFLOW, **FLOW)
    budget = flow.budget
    net = budget.soil.initial_bed - budget.soil.bed
    assert net > 10.0
    assert budget.soil.entrained <= 1.5 * net
    assert budget.relative_error < 1e-9
