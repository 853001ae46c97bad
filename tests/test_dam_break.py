"""Frictionless water dam break against Ritter's solution (docs/model.md Section 10.4).

Judged on the 0.1 h0 contour (at 1.051 sqrt(g h0) t past the dam), the depth at
the dam site (4/9 h0) and the mean depth error over the wave, all read from the
flow depth the component writes to the grid, averaged across the channel.

Measured at t = 2, 4 and 6 s (seeds 0, 1 and 2 of the seeding jitter): the
contour 0.3-6.6 % ahead (or up to 2.5 % behind, d0 = h0/2), the dam depth
0.431-0.468 h0 (-3.0 % to +5.3 % of 4/9), the mean error 0.022-0.028 h0 at
d0 = h0 and 0.007-0.020 h0 at d0 = h0/2. The model's requirements are 10 %,
15 % and 0.1 h0; the contour keeps its 10 % (1.5x the largest), the dam depth
is held to 8 % and the mean error to 0.04 h0 (1.5x and 1.4x the largest
measured: the seeds move them by up to 0.3 % and 0.003 h0, so what the margin
covers is another platform's round-off in a chaotic particle flow, not the
seeds). Smoothing lengths of sqrt(V/h) instead of sqrt(2 V/h) pass the old
15 % and fail 8 % (dam depth 0.406 and 0.384 h0 at 4 and 6 s, d0 = h0).
"""

import pytest

from cases import dam_break, ritter_errors

TIMES = (2.0, 4.0, 6.0)

CONTOUR = 0.10
DAM_DEPTH = 0.08
MEAN_ERROR = 0.04


@pytest.mark.parametrize(
    "particle_spacing, particle_height",
    [(1.0, 0.25), (0.5, 0.5)],
    ids=["d0=h0", "d0=h0/2"],
)
def test_dam_break_follows_ritter(particle_spacing, particle_height):
    h_res = 1.0
    xi, profiles, flow = dam_break(particle_spacing, particle_height, TIMES, h_res=h_res)
    for t, depth in zip(TIMES, profiles):
        contour_error, dam_depth, mean_error = ritter_errors(xi, depth, t, h_res)
        assert abs(contour_error) < CONTOUR, t
        assert dam_depth == pytest.approx(4.0 / 9.0, rel=DAM_DEPTH), t
        assert mean_error < MEAN_ERROR, t
    assert flow.budget.relative_error < 1e-9
    assert flow.budget.water.outflow == 0.0


@pytest.mark.slow
def test_the_front_at_the_defaults_converges_over_a_factor_4_in_particle_spacing():
    """Issue 22: the 0.1 h0 contour within 5 % at three resolutions, a factor 4 apart.

    At the component's defaults (particle height included), h0 = 1 m behind a
    dam 15 m from the upstream wall of a 45 x 2 m channel, t = 4 s (the
    rarefaction reaches that wall at 4.8 s): the front has run 1.051 c0 t =
    13.2 m, which is 26, 53 and 105 particle spacings at d0 = h0/2, h0/4 and
    h0/8. Measured (20 Dec 2026): +0.5 %, +0.4 %, -0.7 %, the dam depth
    0.437-0.440 h0, the mean error 0.018, 0.013, 0.008 h0 (it falls with d0:
    that is what could fail); in a 3 m wide channel +2.7 %, +0.5 %, -0.5 %.
    The contour's error is set by the front's run in particle spacings, d0 /
    (c0 t): at d0 = h0 and t = 4 s, or d0 = h0/2 and t = 2 s (13 spacings),
    it is +7.7 %, and benchmarks/bench_dam_break.py's d0 = h0 case (14
    spacings) +5.6 %: a front needs some 25 particle spacings of run before
    the kernel's smoothing of it is within 5 %.
    """
    t = 4.0
    errors = []
    for d0 in (0.5, 0.25, 0.125):
        xi, (depth,), flow = dam_break(d0, None, (t,), reservoir=15, length=45, width=2,
                                       h_res=1.0, dx=d0, diffusion_coefficient=0.0)
        contour_error, dam_depth, mean_error = ritter_errors(xi, depth, t, 1.0)
        errors.append(mean_error)
        assert abs(contour_error) < 0.05, d0
        assert dam_depth == pytest.approx(4.0 / 9.0, rel=DAM_DEPTH), d0
        assert flow.budget.relative_error < 1e-9
    assert errors[0] > errors[1] > errors[2]
