"""The two-step method end to end on a small synthetic catchment (docs/model.md Section 8).

Step 1 lets the soil of the slopes steeper than 0.75 run down and settle as the
valley's loose deposit; step 2 rains 97 mm/hr on it for half an hour, with
mixing on. The in-situ soil nearly holds (the workflow's ``bed_critical_slope``
3.0: with 1.0 the rain films still take up the hillsides), so what soil the
rain water carries past the valley mouth it took up from the loose deposit.
"""

import numpy as np
import pytest

from cases import HALF_COURANT
from landlab_debris.workflows.synthetic import BRANCH, CHANNEL, FAN, HILLSLOPE, ZONE, catchment
from landlab_debris.workflows.two_step import format_two_step, two_step_event

#: The small catchment of these tests: 864 nodes at 10 m, two branches.
SHAPE = (36, 24)
RAIN = 97.0      # mm/hr, Zhouqu's hour (docs/model.md Section 11)
DURATION = 1800.0


def _run(interval=300.0, **keywords):
    grid = catchment(SHAPE, 10.0, branches=2)
    result = two_step_event(grid, RAIN, DURATION, interval=interval, steeper_than=0.75,
                            particle_height=0.25, **keywords)
    return grid, result


@pytest.fixture(scope="module")
def event():
    return _run()


def test_the_flow_grew_by_entrainment(event):
    """The soil past the mouth was taken up from the loose deposit, and the flow is debris.

    Nothing moves when the rain begins (step 1 has settled), so every m3 of
    soil that gets past the mouth was taken from the bed during step 2:
    entrained soil (gross: 7,637 m3, deposits taken up again included)
    bounds the 715 m3 delivered. It came out of step 1's loose deposit: the
    in-situ soil beneath holds (``bed_critical_slope`` 3.0), and of step 2's
    net erosion (2,938 m3) 7 m3 (0.24 %) cut below the soil of the start, at
    most 0.018 m at a node; 1 % is the bound. Across the mouth the flow
    carried, at its peak, 0.28 (more than a third of the concentration at
    which the loose deposit holds on the 0.09 lower channel, c_eq = 0.6 x
    0.09 / 0.15 = 0.36, linear i_cr): a debris flow that took up its bed, not
    a muddy flood. (This test compared the delivered soil with the soil
    moving at the start, which is 0 by construction.)
    """
    grid, r = event
    assert r["step1"]["at_rest"]
    assert r["soil_moving_at_start"] == 0.0
    assert 0.0 < r["delivered_soil"] <= r["entrained_soil"]
    in_situ = catchment(SHAPE, 10.0, branches=2).at_node["soil__depth"]
    area = grid.dx * grid.dy
    step2 = grid.at_node["soil__depth"] - (in_situ + r["step1_bed_change"])
    net_erosion = -np.sum(np.minimum(step2, 0.0)) * area
    below_in_situ = -np.sum(np.minimum(grid.at_node["soil__depth"] - in_situ, 0.0)[
        r["step1_bed_change"] >= 0.0]) * area
    assert net_erosion > r["delivered_soil"]
    assert below_in_situ < 0.01 * net_erosion
    assert r["mouth_concentration"].max() > 0.12
    assert r["runout_beyond_mouth"] > 0.0


def test_the_event_does_not_depend_on_the_length_of_the_calls(event):
    """Calls of 100 s instead of 300 s give the same event, bit for bit.

    The rain falls in event time (every 5 s of simulated time, whatever the
    calls: :mod:`landlab_debris.grid.rain`), and the flow's sub-steps do not see
    where a call ends that falls on one of those times. (When the rain of a
    call fell at its start, calls of 30 s and 60 s moved the soil the demo
    delivers by 4 %.)
    """
    grid, r = event
    grid_short, short = _run(interval=100.0)
    assert short["delivered_soil"] == r["delivered_soil"]
    assert short["entrained_soil"] == r["entrained_soil"]
    for name in ("debris_flow__net_bed_change", "debris_flow__max_flow_depth", "soil__depth"):
        np.testing.assert_array_equal(grid_short.at_node[name], grid.at_node[name], err_msg=name)


def _delivered_over_seeds(**keywords):
    """Mean soil past the mouth (m3) over two seeds of the seeding jitter."""
    return np.mean([_run(seed=seed, **keywords)[1]["delivered_soil"] for seed in (0, 1)])


@pytest.fixture(scope="module")
def delivered_at_defaults(event):
    # seed 0 is the module's event
    return np.mean([event[1]["delivered_soil"], _run(seed=1)[1]["delivered_soil"]])


@pytest.mark.slow
@pytest.mark.parametrize("keywords", [{"rain_particle_depth": 0.0025},
                                      {"courant_number": HALF_COURANT}],
                         ids=["half rain_particle_depth", "half step"])
def test_the_delivered_soil_is_set_by_the_physics(delivered_at_defaults, keywords):
    """The same soil past the mouth with half the rain's particle size, and at half the step.

    Means over two seeds. 7 %: the seeds scatter by 1-3 %, and the rain a
    cell holds until it gathers ``rain_particle_depth`` enters on average
    half a threshold late (90 s of this 30-minute event at 5 mm: measured
    5 mm / 2.5 mm 678 / 714 m3, default / half step 678 / 708 m3). Until 15 Dec
    2026 a particle that came to rest joined the bed with all its water: the
    film particles that stopped between two pulses of rain took a third of
    the rain into the bed, and this event delivered 274 m3 (seed 0), 297 at
    2.5 mm and 368 at half the step.
    """
    delivered = _delivered_over_seeds(**keywords)
    assert delivered == pytest.approx(delivered_at_defaults, rel=0.07)


def test_the_deposit_is_on_the_fan_and_the_lower_channel(event):
    """Step 2 deposits on the fan and along the lower channel, not up in the branches.

    Deposit: nodes whose bed rose by at least 0.1 m during step 2. At least
    80 % of its volume lies on the fan and the lower channel's floor (the
    rest on the foot of the slopes beside them), and at most 5 % above the
    junction, on the upper branches and their slopes (where step 1's deposit
    is only passed through or eroded).
    """
    grid, r = event
    rise = grid.at_node["debris_flow__net_bed_change"]
    zone = grid.at_node[ZONE]
    deposit = rise >= r["deposit_threshold"]
    volume = rise[deposit].sum()
    assert volume > 0.0
    assert volume * grid.dx * grid.dy == pytest.approx(r["deposit_volume"], rel=1e-12)
    low = deposit & np.isin(zone, (FAN, CHANNEL))
    assert rise[low].sum() >= 0.8 * volume
    junction = grid.y_of_node[zone == CHANNEL].max()
    upper = deposit & (grid.y_of_node > junction) & np.isin(zone, (BRANCH, HILLSLOPE))
    assert rise[upper].sum() <= 0.05 * volume
    assert np.any(deposit & (zone == FAN))


def test_budgets_close(event):
    """Soil and water, pending rain included, balance to round-off in both steps."""
    _, r = event
    assert r["relative_error"] < 1e-9
    budget = r["component"].budget
    assert budget.relative_error < 1e-9
    assert budget.water.added > 0.0   # the rain came in
    assert r["rain_water"] == pytest.approx(budget.water.added)


def test_records_and_report(event):
    _, r = event
    np.testing.assert_allclose(r["times"], np.arange(0.0, DURATION + 1.0, 300.0))
    for key in ("soil_past_mouth", "moving_volume", "particles", "mouth_concentration"):
        assert r[key].shape == r["times"].shape
    assert r["soil_past_mouth"][-1] == r["delivered_soil"]
    assert r["growth_factor"] == pytest.approx(r["delivered_soil"] / r["released_soil"])
    text = format_two_step(r)
    for label in ("soil delivered past the mouth", "growth", "runout beyond the mouth",
                  "deposit", "Zhouqu", "per simulated minute"):
        assert label in text


def test_bad_arguments():
    grid = catchment(SHAPE, 10.0, branches=2)
    with pytest.raises(ValueError, match="duration"):
        two_step_event(grid, RAIN, 0.0)
    with pytest.raises(ValueError, match="fan"):
        two_step_event(grid, RAIN, 60.0, fan=np.zeros(3, dtype=bool))
    grid.at_node.pop(ZONE)
    with pytest.raises(ValueError, match="fan"):
        two_step_event(grid, RAIN, 60.0)


def test_mixing_keyword_goes_to_step_two_only():
    # step 1 has no water to mix with; a diffusion_coefficient is for the rain
    grid = catchment((24, 16), 10.0, branches=2)
    result = two_step_event(grid, RAIN, 30.0, interval=30.0, settle_max_time=30.0,
                            diffusion_coefficient=0.01, particle_height=0.5)
    assert result["component"].diffusion_coefficient == 0.01
    assert result["relative_error"] < 1e-9


def test_report_never_prints_nan(event):
    """A front that never passed the apex, a step 1 that released nothing: n/a, with why."""
    _, r = event
    text = format_two_step(dict(r, front_mean_speed=float("nan"), growth_factor=float("nan")))
    assert "nan" not in text.lower()
    assert "n/a (step 1 released no soil)" in text and "n/a (the front reached" in text
