"""Runoff on the grid (``runoff_model="grid"``, issue 21): the sheet of water on the nodes.

The sheet is the local inertial scheme of Landlab's ``OverlandFlow`` with
implicit friction and no Froude cap (:mod:`landlab_debris.physics.runoff`),
advanced at the rain's times, handed over to particles where they are needed
(:mod:`landlab_debris.grid.runoff`). These tests hold it to the kinematic
wave's analytic hydrograph on planes, to exact volume and momentum at the
hand-over, to rest in a pit, and to the same answer whatever the calls.
"""

from pathlib import Path

import numpy as np
import pytest
from landlab import RasterModelGrid

from cases import (RAIN_INTENSITY, RAIN_LENGTH, RAIN_MANNING, RAIN_SLOPE, RAIN_WIDTH,
                   raining_plane_flow)
from landlab_debris import DebrisFlowParticles
from landlab_debris.physics.runoff import STEP_FACTOR
from landlab_debris.grid.rain import MM_PER_HR

#: Manning's n and the rain (mm/hr) of the planes below.
MANNING, INTENSITY = 0.05, 91.0


def plane_grid(slope, dx, length=200.0, width=50.0):
    """A plane of ``slope`` falling towards its open right edge (x max), walls elsewhere."""
    grid = RasterModelGrid((int(width / dx) + 2, int(length / dx) + 2), xy_spacing=dx)
    grid.add_field("topographic__elevation", slope * (grid.x_of_node.max() - grid.x_of_node),
                   at="node")
    grid.add_zeros("soil__depth", at="node")
    grid.set_closed_boundaries_at_grid_edges(False, True, True, True)
    return grid


def kinematic_volume_out(t, slope, length, width):
    """Volume (m3) out of the foot of a raining plane by time ``t`` (s), kinematic wave.

    Until the equilibrium time ``t_e = (L / (a i^(m-1)))^(1/m)`` the foot
    discharges ``q = a (i t)^m`` per unit width (a = sqrt(S)/n, m = 5/3),
    then the rain on the whole plane, ``i L``.
    """
    i = INTENSITY * MM_PER_HR
    a, m = np.sqrt(slope) / MANNING, 5.0 / 3.0
    te = (length / (a * i ** (m - 1.0))) ** (1.0 / m)
    rising = width * a * i ** m * np.minimum(t, te) ** (m + 1.0) / (m + 1.0)
    return rising + np.where(t > te, width * i * length * (t - te), 0.0), te


def run_plane(slope, dx, times, step_factor=STEP_FACTOR, call=None):
    """Volumes out (m3) of a raining plane at ``times`` (s), in calls of ``call`` s."""
    grid = plane_grid(slope, dx)
    flow = DebrisFlowParticles(grid, manning_n=MANNING, rainfall_intensity=INTENSITY,
                               diffusion_coefficient=0.0, runoff_model="grid")
    flow._rain.sheet.step_factor = step_factor
    out, t = [], 0.0
    for stop in times:
        while t < stop - 1e-9:
            step = stop - t if call is None else min(call, stop - t)
            flow.run_one_step(step)
            t += step
        out.append(flow.budget.water.outflow)
    return np.array(out), flow


@pytest.mark.parametrize("dx", [10.0, 5.0])
def test_the_sheet_follows_the_kinematic_wave_on_a_steep_plane(dx):
    """A 200 m plane at 0.3 under 91 mm/hr: the volume out against the kinematic wave.

    Froude 1.6 at the foot: the supercritical sheet flow of steep hillslopes.
    Measured (volume out / kinematic wave at 0.5, 1, 1.5 and 2 t_e,
    t_e = 394 s): 1.073, 0.979, 0.980, 0.982 with 10 m cells; 1.030, 0.981,
    0.991, 0.990 with 5 m. Early on the sheet's front arrives a little ahead
    of the kinematic wave, which has no pressure gradient to spread it. (``OverlandFlow`` with ``steep_slopes``, which
    caps the flow at Froude 1, gives 0.40, 0.39, 0.46, 0.60, 0.87: on steep
    slopes it is not a reference; docs/model.md Section 8. Without the cap, its steps at
    most 1 s, it follows the kinematic wave: tests/test_grid_runoff_terrain.py.)
    """
    _, te = kinematic_volume_out(0.0, 0.3, 200.0, 50.0)
    times = np.array([0.5, 1.0, 1.5, 2.0, 4.0]) * te
    out, flow = run_plane(0.3, dx, times)
    expected, _ = kinematic_volume_out(times, 0.3, 200.0, 50.0)
    ratio = out / expected
    print(f"dx {dx:g} m: volume out / kinematic wave at 0.5-4 t_e: {np.round(ratio, 3)}")
    assert ratio[0] == pytest.approx(1.0, abs=0.10)
    np.testing.assert_allclose(ratio[1:], 1.0, atol=0.03)
    assert flow.budget.relative_error < 1e-12
    assert flow.number_of_particles == 0  # water over bare rock: it stays on the grid


def test_the_sheet_does_not_depend_on_its_step():
    """Half the step moves the steep plane's outflow by < 5 % on its rising limb (measured
    3.5 % at half the equilibrium time with 10 m cells, 0.5 % with 5 m) and by < 1.5 % from
    the equilibrium time on (measured 0.9 %, 0.2 %)."""
    _, te = kinematic_volume_out(0.0, 0.3, 200.0, 50.0)
    times = np.array([0.5, 1.0, 2.0]) * te
    coarse, _ = run_plane(0.3, 10.0, times)
    fine, _ = run_plane(0.3, 10.0, times, step_factor=STEP_FACTOR / 2)
    assert fine[0] == pytest.approx(coarse[0], rel=0.05)
    np.testing.assert_allclose(fine[1:], coarse[1:], rtol=0.015)


def test_the_hydrograph_rises_without_pulses():
    """The raining plane of tests/test_outlet_section.py on the grid: once the outflow is
    above 10 % of the rain on the plane, no 5-s step in it exceeds 5 % of that rate.

    With the rain's particles the largest step is 0.38 of the final rate
    (the sheet of particles surges); on the grid it is below 1 %.
    """
    flow = raining_plane_flow(10.0, runoff_model="grid")
    rain = RAIN_INTENSITY * MM_PER_HR * RAIN_LENGTH * RAIN_WIDTH
    rates = []
    for _ in range(240):
        flow.run_one_step(5.0)
        rates.append(flow.outlet_discharge["water"])
    rates = np.array(rates) / rain
    risen = np.flatnonzero(rates > 0.1)[0]
    steps = np.abs(np.diff(rates[risen:]))
    print(f"largest 5-s step {steps.max():.4f} of the rain; final rate {rates[-1]:.4f}")
    assert rates[-1] == pytest.approx(1.0, abs=0.01)
    assert steps.max() < 0.05
    assert flow.budget.water.pending == 0.0  # nothing is held back: it is runoff
    assert flow.budget.water.runoff == pytest.approx(
        flow.budget.water.added - flow.budget.water.outflow, rel=1e-12)


def test_the_plane_holds_the_kinematic_waves_water_at_equilibrium():
    """The water on the plane at equilibrium is the kinematic wave's storage.

    ``h(x) = (i x n / sqrt(S))^(3/5)``, so the plane holds
    ``W (i n / sqrt(S))^(3/5) L^(8/5) / (8/5)``: 86.4 m3 here; the sheet holds
    87.8 (the rain's particles: 0.92-0.96 of it, tests/test_rain_runoff.py).
    """
    flow = raining_plane_flow(10.0, runoff_model="grid")
    flow.run_one_step(1800.0)
    i = RAIN_INTENSITY * MM_PER_HR
    # the cell-centred plane: rain falls on the core nodes, x = dx .. L from the top
    storage = RAIN_WIDTH * (i * RAIN_MANNING / np.sqrt(RAIN_SLOPE)) ** 0.6 * RAIN_LENGTH ** 1.6 / 1.6
    assert flow.budget.water.runoff == pytest.approx(storage, rel=0.03)


@pytest.mark.parametrize("call", [5.0, 37.0, 300.0])
def test_the_same_time_in_calls_of_any_length_gives_the_same_sheet(call):
    """The sheet moves at the rain's times, not the calls': the same to the bit in calls
    that end on rain times (every 5 s), to round-off in others (the rain of a 5-s
    interval split by a call's end is summed in two parts)."""
    reference, flow = run_plane(0.1, 10.0, [600.0], call=600.0)
    out, other = run_plane(0.1, 10.0, [600.0], call=call)
    if call % 5.0 == 0.0:
        assert out[0] == reference[0]
        np.testing.assert_array_equal(other.runoff_depth, flow.runoff_depth)
    else:
        assert out[0] == pytest.approx(reference[0], rel=1e-12)
        np.testing.assert_allclose(other.runoff_depth, flow.runoff_depth, rtol=1e-12,
                                   atol=1e-15)


def loose_patch_flow(**keywords):
    """The 0.1 plane under rain, with 0.5 m of loose deposit on a patch near its foot."""
    grid = plane_grid(0.1, 10.0, length=200.0, width=50.0)
    patch = (grid.x_of_node > 150.0) & (grid.x_of_node < 190.0) & (grid.status_at_node == 0)
    grid.at_node["soil__depth"][patch] = 0.5
    grid.add_field("debris_flow__loose_deposit_thickness", np.where(patch, 0.5, 0.0),
                   at="node")
    grid.at_node["topographic__elevation"][patch] += 0.5
    flow = DebrisFlowParticles(grid, manning_n=MANNING, rainfall_intensity=INTENSITY,
                               runoff_model="grid", particle_height=0.1, **keywords)
    return grid, flow, patch


def test_runoff_becomes_particles_on_loose_deposit_and_stays_on_the_grid_elsewhere():
    """The sheet is handed over on the loose patch only; the bare plane keeps its soil-free
    sheet; the budgets close, the sheet's outflow counted."""
    grid, flow, patch = loose_patch_flow()
    for _ in range(10):
        flow.run_one_step(60.0)
    p = flow.particles
    assert flow.number_of_particles > 0
    # every particle was seeded on the patch, and none has climbed back up the plane
    assert np.all(p["x"] > 145.0)
    upslope = grid.x_of_node < 140.0
    assert np.all(flow.runoff_depth[upslope & (grid.status_at_node == 0)] > 0.0)
    assert flow.budget.relative_error < 1e-12
    assert flow.budget.water.outflow > 0.0


def test_a_hand_over_passes_volume_and_momentum_exactly():
    """A node's sheet becomes particles with its volume and the momentum of its discharge;
    sheet water on a node the particles wet joins them with its momentum."""
    grid, flow, patch = loose_patch_flow()
    sheet = flow._rain.sheet
    node = int(np.flatnonzero(patch)[3])
    sheet.depth[node] = 0.02
    ncols = grid.shape[1]
    row, col = divmod(node, ncols)
    sheet.flux_x[row * (ncols - 1) + col - 1] = 0.01   # the faces west and east of it
    sheet.flux_x[row * (ncols - 1) + col] = 0.03       # qx at the node: 0.02 m2/s
    flow._added_water += 0.02 * grid.dx ** 2            # (the budget sees it as rain)
    flow._hand_over_sheet(flow.time)
    p = flow.particles
    volume = 0.02 * grid.dx ** 2
    assert p["volume"].sum() == pytest.approx(volume, rel=1e-12)
    assert np.sum(p["volume"] * p["vx"]) == pytest.approx(0.02 * grid.dx ** 2, rel=1e-12)
    assert np.sum(p["volume"] * p["vy"]) == 0.0
    assert sheet.depth[node] == 0.0
    # now sheet water beside them, on a node they wet, joins them with its momentum
    east = node + 1
    sheet.depth[east] = 0.01
    qx_east = 0.5 * (sheet.flux_x[row * (ncols - 1) + col] + sheet.flux_x[row * (ncols - 1) + col + 1])
    momentum = np.sum(p["volume"] * p["vx"]) + qx_east * grid.dx ** 2
    flow._added_water += 0.01 * grid.dx ** 2
    flow._hand_over_sheet(flow.time)
    p = flow.particles
    assert p["volume"].sum() == pytest.approx(volume + 0.01 * grid.dx ** 2, rel=1e-12)
    assert np.sum(p["volume"] * p["vx"]) == pytest.approx(momentum, rel=1e-12)
    assert flow.budget.relative_error < 1e-12


def bowl_grid(dx=5.0, size=40):
    """A closed box with a paraboloid bowl, ``z = 0.002 r^2``, in its middle."""
    grid = RasterModelGrid((size, size), xy_spacing=dx)
    centre = 0.5 * (size - 1) * dx
    r2 = (grid.x_of_node - centre) ** 2 + (grid.y_of_node - centre) ** 2
    grid.add_field("topographic__elevation", 0.002 * r2, at="node")
    grid.add_zeros("soil__depth", at="node")
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    return grid


@pytest.mark.parametrize("level", [0.5, 2.0])
def test_a_lake_over_a_bowl_stays_at_rest(level):
    """A lake with a flat surface over a curved bed, its shoreline inside the domain, for
    10 minutes: no face carries any water (the scheme is well balanced: the surface's
    gradient is zero, and a dry face carries nothing)."""
    from landlab_debris.grid.runoff import Sheet
    from landlab_debris.physics.bundles import Raster
    from landlab_debris.physics.terrain import node_codes

    grid = bowl_grid()
    bed = grid.at_node["topographic__elevation"]
    depth = np.maximum(level - bed, 0.0)
    depth[grid.status_at_node != 0] = 0.0
    volume = depth.sum()
    sheet = Sheet(depth, grid.shape)
    sheet.route(600.0, bed, np.full(grid.number_of_nodes, MANNING),
                node_codes(grid.status_at_node), Raster(0.0, 0.0, grid.dx, *grid.shape), 9.81)
    assert 0.0 < np.count_nonzero(depth) < grid.number_of_core_nodes  # a shoreline
    assert np.all(sheet.flux_x == 0.0) and np.all(sheet.flux_y == 0.0)
    assert depth.sum() == volume


def test_ponded_water_in_a_pit_comes_to_rest_and_the_run_says_so():
    """Rain on a closed bowl drains into a pond whose surface is flat and still.

    10 minutes of 60 mm/hr, then :meth:`run_until_rest` (the sheet is still
    once less than 5 % of the rain runs faster than 5 cm/s): it reports rest
    within the hour; 39 minutes after the rain, the pond (deeper than 1 mm) is
    level to 0.3 mm and its deep part (> 0.1 m) moves at 1.2e-3 m/s at most,
    fed by the films that still drain off the bowl's sides; every m3 of the
    rain is on the grid.
    """
    grid = bowl_grid()
    flow = DebrisFlowParticles(grid, manning_n=MANNING, rainfall_intensity=60.0,
                               diffusion_coefficient=0.0, runoff_model="grid")
    flow.run_one_step(600.0)
    assert flow.is_moving
    flow.rainfall_intensity = 0.0
    elapsed, at_rest = flow.run_until_rest(3600.0, dt=60.0)
    assert at_rest and elapsed < 3600.0
    if flow.time < 600.0 + 39 * 60.0:
        flow.run_one_step(600.0 + 39 * 60.0 - flow.time)
    depth = flow.runoff_depth
    pond = depth > 1e-3
    surface = grid.at_node["topographic__elevation"] + depth
    assert np.ptp(surface[pond]) < 1e-3
    assert flow.runoff_speed[depth > 0.1].max() < 2e-3
    assert not flow.is_moving
    assert depth.sum() * grid.dx ** 2 == pytest.approx(flow.budget.water.added, rel=1e-12)


def test_the_sheet_is_saved_and_restored(tmp_path):
    """A run saved mid-storm, restored or loaded from its file, goes on as the run that was
    not stopped, to the bit."""
    grid, flow, _ = loose_patch_flow()
    flow.run_one_step(300.0)
    state = flow.save_state()
    flow.save(tmp_path / "state.nc")
    flow.run_one_step(120.0)
    expected = flow.runoff_depth.copy(), flow.budget.water.outflow
    _, other, _ = loose_patch_flow()
    other.run_one_step(300.0)
    other.restore_state(state)
    other.run_one_step(120.0)
    np.testing.assert_array_equal(other.runoff_depth, expected[0])
    assert other.budget.water.outflow == expected[1]
    loaded = DebrisFlowParticles.load(loose_patch_flow()[0], tmp_path / "state.nc")
    assert loaded.runoff_model == "grid"
    loaded.run_one_step(120.0)
    np.testing.assert_array_equal(loaded.runoff_depth, expected[0])
    assert loaded.budget.water.outflow == expected[1]


@pytest.mark.parametrize("keywords, match", [
    ({"runoff_model": "kinematic"}, "runoff_model"),
    ({"runoff_model": "grid", "runoff_handover_depth": -1.0}, "runoff_handover_depth"),
    ({"runoff_model": "grid", "runoff_handover_depth": float("nan")}, "runoff_handover_depth"),
])
def test_bad_runoff_keywords_are_refused(keywords, match):
    grid = plane_grid(0.1, 10.0)
    with pytest.raises(ValueError, match=match):
        DebrisFlowParticles(grid, **keywords)


HUGO = Path(__file__).resolve().parent.parent / "examples" / "hugo_site" / "hugo_site.asc"


# hugo_site against OverlandFlow, weak and intense storms, at 10 and 20 m cells:
# tests/test_grid_runoff_terrain.py


@pytest.mark.slow
def test_an_intense_storm_on_a_real_dem_does_not_depend_on_the_sheets_step():
    """hugo_site, 60 mm/hr for 10 minutes, watched for 20: half the sheet's step moves the
    volume out at 10 and 20 minutes and the peak by < 2 % (measured 0.4, 0.1 and 0.0 %)."""
    from overland_reference import dem_grid

    def run(step_factor):
        grid = dem_grid(HUGO)[0]
        grid.add_zeros("soil__depth", at="node")
        flow = DebrisFlowParticles(grid, manning_n=0.05, rainfall_intensity=60.0,
                                   diffusion_coefficient=0.0)
        flow._rain.sheet.step_factor = step_factor
        out = []
        for minute in range(20):
            flow.rainfall_intensity = 60.0 if minute < 10 else 0.0
            flow.run_one_step(60.0)
            out.append(flow.budget.water.outflow)
        out = np.array(out)
        return np.array([out[9], out[19], np.diff(out, prepend=0.0).max()])

    coarse, fine = run(STEP_FACTOR), run(STEP_FACTOR / 2)
    print(f"hugo_site, 60 mm/hr: out at 10, 20 min and peak minute {coarse} / half step {fine}")
    np.testing.assert_allclose(fine, coarse, rtol=0.02)


@pytest.mark.slow
def test_runoff_on_a_real_dem_comes_to_rest_and_the_run_says_so():
    """hugo_site, 50 mm/hr for 10 minutes, then :meth:`run_until_rest`: it reports rest once
    less than 5 % of the rain runs faster than 5 cm/s (issue 21's measure of still
    runoff), 65 minutes after the rain (measured; ``OverlandFlow`` has 31 % of the rain
    faster than that 20 minutes after it, we 29 %); what is left lies in the DEM's pits and
    films, every m3 of the rain accounted for."""
    from overland_reference import STILL_SPEED, dem_grid

    grid = dem_grid(HUGO)[0]
    grid.add_zeros("soil__depth", at="node")
    flow = DebrisFlowParticles(grid, manning_n=0.05, rainfall_intensity=50.0,
                               diffusion_coefficient=0.0)
    flow.run_one_step(600.0)
    flow.rainfall_intensity = 0.0
    elapsed, at_rest = flow.run_until_rest(7200.0, dt=60.0)
    water = flow.budget.water
    fast = flow.runoff_depth[flow.runoff_speed > STILL_SPEED].sum() * grid.dx ** 2
    print(f"hugo_site at rest after {elapsed:.0f} s: {fast / water.added:.3f} of the rain "
          f"faster than {STILL_SPEED} m/s, {water.outflow / water.added:.3f} out")
    assert at_rest and 1800.0 < elapsed < 7200.0
    assert fast < 0.05 * water.added
    assert water.runoff > 0.0 and flow.number_of_particles == 0
    assert flow.budget.relative_error < 1e-12


@pytest.mark.slow
def test_the_tilted_v_catchment_drains_as_overland_flow_does():
    """The tilted V-catchment of the overland-flow benchmarks (two 800 x 1000 m planes at
    0.05 into a 20 m channel at 0.02, n 0.015 and 0.15, 10.8 mm/hr for 90 minutes,
    watched for 3 hours): volume out at the storm's end and at twice its length within
    15 % of ``OverlandFlow``'s and its peak within 1 % of the equilibrium discharge, the
    rain on the whole catchment (4.86 m3/s).

    Measured: 0.661 / 0.968 of the rain against 0.599 / 0.963 (1.10 / 1.005), peak
    4.8598 against 4.8595 m3/s.
    """
    from overland_reference import TILTED_V_STORM, run_overland_flow, run_particles, tilted_v_grid

    grid, _, manning = tilted_v_grid()
    ours = run_particles(grid, TILTED_V_STORM, manning_n=manning, interval=60.0)
    reference = run_overland_flow(tilted_v_grid()[0], TILTED_V_STORM, mannings_n=manning,
                                  interval=60.0)
    storm = TILTED_V_STORM
    for t in (storm.duration, 2.0 * storm.duration):
        assert ours.outflow_fraction_at(t) == pytest.approx(reference.outflow_fraction_at(t),
                                                            rel=0.15), t
    equilibrium = storm.intensity * MM_PER_HR * grid.number_of_core_nodes * grid.dx ** 2
    assert ours.peak_discharge == pytest.approx(equilibrium, rel=0.01)
    assert abs(ours.imbalance) < 1e-9 * ours.rain_volume


def test_a_dry_spell_does_not_carry_the_next_rain_ahead():
    """A cumulative rainfall after a day without water flows as it would at the start.

    The sheet is routed from the last rain time on; while it holds no water nothing is
    routed, so water that lands on it after a dry spell starts from then (the same, to
    the bit, as on a new component), not a day ahead.
    """
    first = DebrisFlowParticles(plane_grid(0.1, 10.0), manning_n=MANNING)
    first.add_rainfall(10.0)
    first.run_one_step(600.0)
    later = DebrisFlowParticles(plane_grid(0.1, 10.0), manning_n=MANNING)
    later.run_one_step(86400.0)
    later.add_rainfall(10.0)
    later.run_one_step(600.0)
    assert later.runoff_steps == first.runoff_steps > 0
    np.testing.assert_array_equal(later.runoff_depth, first.runoff_depth)
    assert later.budget.water.outflow == first.budget.water.outflow
