"""Runout free of the numerical knobs (issue 22): deposition by the physics, no
dependence on the calls, a default resolution that has converged.

The St. Helens runs are ``slow`` (about half a minute each at the default
resolution, a few minutes in all).
"""

from pathlib import Path

import numpy as np
import pytest
from landlab import RasterModelGrid  # noqa: F401  (the doctest of contour_runout uses it)

from cases import plane_onto_flat, release
from landlab_debris import DebrisFlowParticles



def _front(grid, threshold=0.05):
    """Lowest x (m) of the deposit thicker than ``threshold``."""
    change = grid.at_node["debris_flow__net_bed_change"]
    return float(grid.x_of_node[change > threshold].min())


def test_a_deposit_hit_by_a_second_block_is_set_moving_again():
    """Block A stops on the fan and joins the bed; block B, from upslope, meets it.

    B is a dense slide (at max_concentration: the erosion law cannot load it
    further), so before issue 22 it met A's deposit as a wall: B piled up on
    it and A's deposit stayed where it was. Now A's deposit is taken back
    into the flow where B runs into it, and B pushes it on: part of A's
    deposit is taken up, and the deposit's front moves beyond where A had
    stopped.
    """
    grid = plane_onto_flat(length=120.0, width=16.0)
    x, y = grid.x_of_node, grid.y_of_node
    core = grid.status_at_node == 0
    block_a = core & (x >= 48) & (x <= 56) & (np.abs(y - 7) <= 4)
    release(grid, block_a, 1.0)
    flow = DebrisFlowParticles(grid, critical_slope=0.3, manning_n=0.02,
                               particle_height=0.25, diffusion_coefficient=0.0)
    elapsed, at_rest = flow.run_until_rest(120.0)
    assert at_rest and flow.number_of_particles == 0
    front_a = _front(grid)
    assert front_a < 40.0  # A stopped on the fan
    soil_a = float(flow.budget.soil.bed)
    taken_a = flow._solver.taken_back_soil

    block_b = core & (x >= 90) & (x <= 100) & (np.abs(y - 7) <= 4)
    release(grid, block_b, 1.5)
    elapsed, at_rest = flow.run_until_rest(240.0)
    assert at_rest
    front_b = _front(grid)
    taken = flow._solver.taken_back_soil - taken_a
    print(f"A's front {front_a:.1f} m; after B {front_b:.1f} m; "
          f"A's deposit taken back {taken:.2f} m3 of soil (A: {soil_a:.2f} m3)")
    assert taken > 0.1 * soil_a
    assert front_b < front_a - 2.0  # at least two cells beyond where A had stopped
    assert abs(flow.budget.relative_error) < 1e-12


def _rain_and_slide(call, total=60.0):
    """A slide down a plane onto a flat under rain, for ``total`` s in calls of ``call`` s."""
    grid = plane_onto_flat(dx=2.0, length=80.0, width=16.0, foot=30.0)
    x, y = grid.x_of_node, grid.y_of_node
    release(grid, (grid.status_at_node == 0) & (x >= 44) & (x <= 52) & (np.abs(y - 7) <= 4),
            1.0)
    flow = DebrisFlowParticles(grid, critical_slope=0.3, rainfall_intensity=97.0,
                               particle_height=0.25, rain_particle_depth=0.002)
    done = 0.0
    while done < total - 1e-9:
        step = min(call, total - done)
        flow.run_one_step(step)
        done += step
    return grid, flow


@pytest.mark.parametrize("call", [1.0, 5.0, 30.0, 0.7])
def test_the_same_time_in_calls_of_any_length_gives_the_same_flow(call):
    """Rain (every 5 s), deposition, rest, maxima and the budget keep their own clocks.

    The flow takes the same sub-steps whatever the calls: the last sub-step
    of a call may end after it (by less than one sub-step) and the next call
    goes on from there, and rain joins the flow at its own times. So the same
    60 s in calls of 1, 5, 30 or 0.7 s give the same fields to round-off (one
    call of 60 s is the reference).
    """
    reference_grid, reference = _rain_and_slide(60.0)
    grid, flow = _rain_and_slide(call)
    assert flow.number_of_substeps == reference.number_of_substeps
    for name in ("debris_flow__max_flow_depth", "debris_flow__max_speed",
                 "debris_flow__deposit_thickness", "debris_flow__erosion_depth",
                 "debris_flow__flow_depth", "topographic__elevation",
                 "debris_flow__arrival_time"):
        np.testing.assert_allclose(grid.at_node[name], reference_grid.at_node[name],
                                   rtol=1e-9, atol=1e-12, err_msg=name)
    a, b = flow.budget, reference.budget
    for part in ("soil", "water"):
        for key in ("moving", "bed", "outflow", "added", "deposited", "pending"):
            assert getattr(getattr(a, part), key) == pytest.approx(
                getattr(getattr(b, part), key), rel=1e-9, abs=1e-12), (part, key)
    assert b.water.added > 0.0 and b.soil.deposited > 0.0  # it rained, and soil came to rest


# -- St. Helens (examples/sthelens) at each knob ------------------------------------

STHELENS = Path(__file__).resolve().parent.parent / "examples" / "sthelens" / "case.toml"
SEEDS = (0, 1, 2)
#: |net bed change| (m) that counts as changed, for the runout and the footprint
CHANGED = 0.25


def contour_runout(grid, source, change, threshold=CHANGED):
    """Farthest point (m) of the ``threshold`` contour of ``change`` from the source's centroid.

    The contour is found between nodes by linear interpolation, so the runout
    is measured to a fraction of a cell, not in whole cells.

    Examples
    --------
    >>> grid = RasterModelGrid((3, 5), xy_spacing=10.0)
    >>> source = np.zeros(15, dtype=bool)
    >>> source[5] = True                      # (0, 10)
    >>> change = np.zeros(15)
    >>> change[5:10] = [1.0, 1.0, 0.5, 0.35, 0.05]
    >>> round(contour_runout(grid, source, change), 6)   # 0.25 between x = 30 and 40
    33.333333
    """
    x, y = grid.x_of_node, grid.y_of_node
    cx, cy = x[source].mean(), y[source].mean()
    c = change.reshape(grid.shape)
    xs, ys = x.reshape(grid.shape), y.reshape(grid.shape)
    above = c > threshold
    best = float(np.hypot(xs[above] - cx, ys[above] - cy).max()) if above.any() else 0.0
    for axis in (0, 1):
        a, xa, ya = (np.moveaxis(v, axis, 0) for v in (c, xs, ys))
        lo, hi = a[:-1], a[1:]
        cross = (lo > threshold) != (hi > threshold)
        if cross.any():
            f = (threshold - lo[cross]) / (hi[cross] - lo[cross])
            px = xa[:-1][cross] + f * (xa[1:][cross] - xa[:-1][cross])
            py = ya[:-1][cross] + f * (ya[1:][cross] - ya[:-1][cross])
            best = max(best, float(np.hypot(px - cx, py - cy).max()))
    return best


def sthelens(call=1.0, max_time=600.0, **flow):
    """The example run to rest (at most ``max_time`` s) in calls of ``call`` s, with ``flow``
    keywords.

    Returns the runout (m), the changed footprint (m2) and the time to rest
    (s, None if it was still moving at ``max_time``).
    """
    import warnings

    from landlab_debris.workflows.case import load_case

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the DEM carries no CRS
        case = load_case(STHELENS)
    grid = case.grid
    keywords = {k: v for k, v in case.keywords.items() if k not in flow}
    for name in list(grid.at_node):
        if name.startswith("debris_flow__") and name != "debris_flow__release_thickness":
            grid.at_node.pop(name)
    component = DebrisFlowParticles(grid, **keywords, **flow)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        elapsed, at_rest = component.run_until_rest(max_time, dt=call)
    change = grid.at_node["debris_flow__net_bed_change"]
    footprint = float(np.count_nonzero(np.abs(change) > CHANGED) * grid.dx * grid.dy)
    return contour_runout(grid, case.source, change), footprint, elapsed if at_rest else None


def _over_seeds(**knob):
    runs = [sthelens(seed=seed, **knob) for seed in SEEDS]
    runout = np.array([r[0] for r in runs])
    footprint = np.array([r[1] for r in runs])
    return runout, footprint, [r[2] for r in runs]


@pytest.fixture(scope="module")
def sthelens_at_defaults():
    return _over_seeds()


@pytest.mark.slow
def test_sthelens_comes_to_rest_at_the_defaults(sthelens_at_defaults):
    runout, footprint, rest = sthelens_at_defaults
    print(f"St. Helens at the defaults, seeds {SEEDS}: runout {np.round(runout, 1)} m, "
          f"footprint {footprint} m2, at rest after {rest} s (mapped runout 763 m)")
    assert all(t is not None and t <= 600.0 for t in rest)
    # the seeds agree within 8 % (particles amplify round-off; docs/parameters.md):
    # 799.4 / 795.8 / 797.1 m (0.5 %, 20 Dec 2026, the shear law's c_eq over the
    # flow's reach); 752.7 / 797.8 / 790.8 m (5.8 %) with its node-to-node descent
    assert np.ptp(runout) < 0.08 * runout.mean()


#: How long a run at another knob may take to come to rest (s). The issue's 600 s is
#: for the defaults (above); the others are compared as deposits, so they run to rest:
#: at half the particle height seeds 1 and 2 stop after 637 and 791 s (20 Dec 2026),
#: their last particles held in clusters of near-coincident pairs that stir each
#: other for minutes (docs/parameters.md, Resolution), and stopped at 600 s their
#: footprint left out what was still moving (13,400 and 12,600 m2 against 17,800
#: and 16,700 at rest).
KNOB_MAX_TIME = 1200.0

KNOBS = {
    "half the default particle height": {"particle_height": 22_481.0 / 100 / 100 / 2},
    "half the Courant number": {"courant_number": 0.2},
    "a quarter of settle_time": {"settle_time": 0.025},
    "four times settle_time": {"settle_time": 0.4},
    "calls of 30 s": {"call": 30.0},
}


@pytest.mark.slow
@pytest.mark.parametrize("knob", list(KNOBS), ids=list(KNOBS))
def test_sthelens_does_not_depend_on_the_knobs(sthelens_at_defaults, knob):
    """Runout within 5 %, changed footprint within 10 %, of the defaults' (means over 3 seeds).

    The means over three seeds, because a thin tongue of the deposit runs
    about 40-50 m further in some runs and not in others (seeds 0-2 at half
    the Courant number: 791, 751, 750 m): one run can differ from another by
    6 % whatever its knobs. Figures: docs/parameters.md, Resolution.
    """
    runout, footprint, _ = sthelens_at_defaults
    other_runout, other_footprint, rest = _over_seeds(max_time=KNOB_MAX_TIME, **KNOBS[knob])
    print(f"{knob}: runout {np.round(other_runout, 1)} m (defaults {np.round(runout, 1)}), "
          f"footprint {other_footprint} m2 (defaults {footprint}), rest {rest} s")
    assert all(t is not None for t in rest)  # deposits compared, not a flow in progress
    assert other_runout.mean() == pytest.approx(runout.mean(), rel=0.05)
    assert other_footprint.mean() == pytest.approx(footprint.mean(), rel=0.10)


# -- the two-step demo ----------------------------------------------------------------

def two_step(call=300.0, **keywords):
    """Soil delivered past the mouth (m3) by the two-step event of tests/test_two_step.py.

    The small catchment of that module (36 x 24 nodes at 10 m, 30 minutes of
    97 mm/hr; the demo's is 60 x 40 for an hour, 30 times the cost), with
    ``run_one_step`` called every ``call`` s.
    """
    from landlab_debris.workflows.synthetic import catchment
    from landlab_debris.workflows.two_step import two_step_event

    grid = catchment((36, 24), 10.0, branches=2)
    result = two_step_event(grid, 97.0, 1800.0, interval=call, steeper_than=0.75,
                            particle_height=0.25, **keywords)
    return result["delivered_soil"]


@pytest.fixture(scope="module")
def delivered_over_seeds():
    return np.array([two_step(seed=seed) for seed in SEEDS])


@pytest.mark.slow
def test_the_demo_spread_over_seeds_is_small(delivered_over_seeds):
    """The soil past the mouth over three seeds: spread (max - min) / mean below 5 %.

    Issue 22's bound. Measured on 20 Dec 2026: 774.7, 753.0, 765.3 m3 (2.8 %).
    It was 8.9 % (821.5, 752.0, 767.7) while the relaxation of step 1's release
    stopped after 600 steps without progress (a standard deviation of 4.0 %
    over seeds 0-5 then, 1.7 % with 1,500 steps): the release's seeding
    noise, left in its packing, grew into a different deposit for each seed.
    The paths stay chaotic (docs/parameters.md, Round-off).
    """
    delivered = delivered_over_seeds
    spread = np.ptp(delivered) / delivered.mean()
    print(f"two-step demo, soil past the mouth over seeds {SEEDS}: {np.round(delivered, 1)} m3, "
          f"mean {delivered.mean():.1f}, spread (max - min) / mean {spread:.1%}")
    assert spread < 0.05


@pytest.mark.slow
@pytest.mark.parametrize("call", [10.0, 60.0])
def test_the_demo_does_not_depend_on_the_calls(delivered_over_seeds, call):
    """Calls of 10 and 60 s against 300 s: within 3 % (measured: the same to the bit)."""
    delivered = two_step(call=call)
    print(f"calls of {call:g} s: {delivered:.1f} m3 (300 s: {delivered_over_seeds[0]:.1f})")
    assert delivered == pytest.approx(delivered_over_seeds[0], rel=0.03)


@pytest.mark.slow
def test_the_demo_does_not_depend_on_the_step(delivered_over_seeds):
    """courant_number 0.2 against the default 0.4: means over three seeds within 3 %.

    Issue 22's bound. Measured on 20 Dec 2026: 797.9, 749.3, 767.0 m3, mean
    771.4 against 764.3 (+0.9 %); +3.4 % before the relaxation's patience
    (above).
    """
    delivered = np.array([two_step(seed=seed, courant_number=0.2) for seed in SEEDS])
    print(f"courant_number 0.2: {np.round(delivered, 1)} m3, mean {delivered.mean():.1f} "
          f"(0.4: mean {delivered_over_seeds.mean():.1f})")
    assert delivered.mean() == pytest.approx(delivered_over_seeds.mean(), rel=0.03)


def test_seed_spread_reports_the_spread_over_seeds_in_one_call():
    from landlab_debris.ensemble import Base, seed_spread
    from landlab_debris.workflows.synthetic import landslide, valley

    grid = valley((30, 12), 5.0)
    landslide(grid, (27.5, 110.0), 12.0, 2.0)
    base = Base.from_grid(grid, duration=6.0, particle_height=1.0, relaxation_steps=30)
    result = seed_spread(base, [0, 1, 2], "max_speed", scheduler="synchronous",
                         critical_slope=0.2)
    print(result)
    values = np.array(result.values)
    assert result.seeds == (0, 1, 2) and values.size == 3 and np.all(values > 0.0)
    assert result.mean == pytest.approx(values.mean())
    assert result.spread == pytest.approx(np.ptp(values) / values.mean())
    assert np.ptp(values) > 0.0  # the jitter of the seeding moves the flow
    assert "spread (max - min) / mean" in str(result)
    with pytest.raises(ValueError, match="figure"):
        seed_spread(base, 1, "no_such_figure", scheduler="synchronous")
    with pytest.raises(ValueError, match="seeds"):
        seed_spread(base, 0, scheduler="synchronous")
