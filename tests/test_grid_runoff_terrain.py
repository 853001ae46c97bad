"""The grid's sheet on real terrain at two resolutions, against a reference valid on steep slopes.

hugo_site (10 m cells, its watershed outlet) and the same DEM in 2 x 2 block
means (20 m cells, the same outlet and closed perimeter:
:func:`overland_reference.coarsened_dem_grid`) are two terrains: the block
means smooth the DEM's 1 m terraces, and the coarse watershed sends twice as
much of a weak storm out by its end. So the sheet is held to the reference
on each grid, and its change between them to the reference's change.

The reference differs with the storm. In a weak storm Landlab's
``OverlandFlow`` with ``steep_slopes`` (its Froude cap) is the standard.
In an intense one the cap binds (tests/test_grid_runoff.py: on a plane at
0.3 it holds back 2.5 times the analytic kinematic wave's water), so the
reference is ``OverlandFlow`` without it, at a small step
(:data:`UNCAPPED`): on that plane it follows the kinematic wave from 1.5
equilibrium times on, and on the DEMs it converges as its step shrinks.
``KinwaveImplicitOverlandFlow`` is not one: it follows the plane as well,
but routes over the bed, so the DEMs' flats and pits keep the water (0.3 % of
hugo_site's intense storm out at twice its length, against 20 %;
docs/validation.md).
"""

import functools
from pathlib import Path

import numpy as np
import pytest

from overland_reference import (Storm, coarsened_dem_grid, dem_grid, run_overland_flow,
                                run_particles)

HUGO = Path(__file__).resolve().parent.parent / "examples" / "hugo_site" / "hugo_site.asc"
#: The weak and the intense storm: 10 mm/hr for 40 minutes, 60 mm/hr for 10, watched for twice.
WEAK, INTENSE = Storm(10.0, 2400.0, 4800.0), Storm(60.0, 600.0, 1200.0)
#: ``OverlandFlow`` without its Froude cap: alpha 0.05 (a step a seventh of the capped
#: reference's) and records every 10 s (the harness cuts its steps there). At alpha 0.35 it
#: blows up on steep slopes; with 60-s records at 0.05 its depths on hugo_site reach -24 mm
#: at dry fronts (1 % of the rain as negative water) and its outflow moves by half; at 10-s
#: records the most negative depth is -0.8 mm, and alpha 0.025 moves hugo_site's outflow by
#: 1.4 % (10 m) and 6 % (20 m) at the storm's end, 0.1 % at twice its length.
UNCAPPED = {"alpha": 0.05, "steep_slopes": False, "interval": 10.0}
#: Manning n of the runs.
MANNING = 0.05


@functools.lru_cache(maxsize=None)
def hugo_run(factor, storm, model):
    """The record of ``model`` on hugo_site at ``10 * factor`` m cells (cached: both tests
    and both resolutions read it)."""
    grid = dem_grid(HUGO)[0] if factor == 1 else coarsened_dem_grid(HUGO, factor)[0]
    if model == "ours":
        return run_particles(grid, storm, manning_n=MANNING, interval=60.0)
    if model == "OverlandFlow":
        return run_overland_flow(grid, storm, mannings_n=MANNING, interval=60.0)
    return run_overland_flow(grid, storm, mannings_n=MANNING, **UNCAPPED)


def measures(record):
    """Outflow / rain at the storm's end and at twice its length; peak 60-s outflow (m3/s)."""
    d = record.storm.duration
    return np.array([record.outflow_fraction_at(d), record.outflow_fraction_at(2.0 * d),
                     record.peak_discharge_over(60.0)])


def compare(storm, reference):
    """Ours and the reference at 10 and 20 m: (ours, theirs) measures, each 2 x 3."""
    ours = np.array([measures(hugo_run(f, storm, "ours")) for f in (1, 2)])
    theirs = np.array([measures(hugo_run(f, storm, reference)) for f in (1, 2)])
    for f, label in ((0, "10 m"), (1, "20 m")):
        print(f"{storm.intensity:g} mm/hr, {label}: ours {np.round(ours[f], 4)}, {reference} "
              f"{np.round(theirs[f], 4)}, ratio {np.round(ours[f] / theirs[f], 3)}")
    change = (ours[1] / ours[0]) / (theirs[1] / theirs[0])
    print(f"  20 m / 10 m: ours {np.round(ours[1] / ours[0], 3)}, {reference} "
          f"{np.round(theirs[1] / theirs[0], 3)}; ours' change over theirs {np.round(change, 3)}")
    return ours, theirs, change


@pytest.mark.slow
def test_a_weak_storm_drains_as_overland_flow_does_at_two_resolutions():
    """10 mm/hr for 40 minutes on hugo_site at 10 and 20 m, against ``OverlandFlow``
    (theta 1, alpha 0.35, ``steep_slopes``): out at the storm's end and at twice its length,
    and the peak, within 10 % on each grid; and each changes from 10 to 20 m by
    ``OverlandFlow``'s own change to within 5 %.

    Measured: 10 m 0.1002 / 0.4121 / 0.306 m3/s against 0.0972 / 0.4113 / 0.305; 20 m
    0.2157 / 0.3832 / 0.231 against 0.2117 / 0.3826 / 0.232 (within 3 %). From 10 to 20 m
    the outflow at the storm's end grows 2.15 times (``OverlandFlow`` 2.18), at twice its
    length 0.930 (0.930), the peak 0.755 (0.760): ours' change is theirs to 1.2 %. The
    bound, 5 %, is the agreement on each grid (3 %) twice over, not a resolution error.
    """
    ours, theirs, change = compare(WEAK, "OverlandFlow")
    np.testing.assert_allclose(ours, theirs, rtol=0.10)
    np.testing.assert_allclose(change, 1.0, atol=0.05)
    for factor in (1, 2):
        run = hugo_run(factor, WEAK, "ours")
        assert run.extra["particles"].max() == 0  # bare rock: all of it on the grid
        assert abs(run.imbalance) < 1e-9 * run.rain_volume


@pytest.mark.slow
def test_an_intense_storm_drains_as_overland_flow_without_its_froude_cap_at_two_resolutions():
    """60 mm/hr for 10 minutes on hugo_site at 10 and 20 m, against ``OverlandFlow`` without
    ``steep_slopes`` (:data:`UNCAPPED`): out at the storm's end within 10 % (the reference's
    own change with half its step, 6 %, and a little), at twice its length and the peak within
    3 %, on each grid; each changes from 10 to 20 m by the reference's change to within 10 %.

    Measured: 10 m 0.0283 / 0.2033 / 1.33 m3/s against 0.0282 / 0.2026 / 1.34; 20 m 0.0679
    / 0.2921 / 0.98 against 0.0712 / 0.2920 / 0.96. With the cap, ``OverlandFlow`` gives
    0.0192 / 0.160 / 0.84 at 10 m (0.68 / 0.79 / 0.63 of the reference): it is the one that
    lags. The reference's water stays on the grid: its negative depths hold < 1e-4 of the rain.
    """
    ours, theirs, change = compare(INTENSE, "uncapped")
    np.testing.assert_allclose(ours[:, 0], theirs[:, 0], rtol=0.10)
    np.testing.assert_allclose(ours[:, 1:], theirs[:, 1:], rtol=0.03)
    np.testing.assert_allclose(change, 1.0, atol=0.10)
    for factor in (1, 2):
        reference = hugo_run(factor, INTENSE, "uncapped")
        assert reference.extra["min_depth"] > -0.005
        assert abs(reference.imbalance) < 1e-9 * reference.rain_volume


def test_overland_flow_without_its_froude_cap_follows_the_kinematic_wave_on_a_steep_plane():
    """The reference of the intense storms on the analytic case where the cap binds: the
    200 m plane at 0.3 under 91 mm/hr (10 m cells), volume out against the kinematic wave at
    1.5, 2 and 4 equilibrium times within 3 % (measured 0.977 / 0.984 / 0.993); on the rising
    limb it runs ahead, 1.21 and 1.12 at 0.5 and 1 t_e (the sheet: 1.07, 0.98; with the cap
    0.41, 0.39)."""
    from test_grid_runoff import INTENSITY, kinematic_volume_out, plane_grid

    _, te = kinematic_volume_out(0.0, 0.3, 200.0, 50.0)
    times = np.array([0.5, 1.0, 1.5, 2.0, 4.0]) * te
    record = run_overland_flow(plane_grid(0.3, 10.0), Storm(INTENSITY, 1600.0, 1600.0),
                               mannings_n=MANNING, **UNCAPPED)
    out = np.array([record.outflow_fraction_at(t) for t in times]) * record.rain_volume
    ratio = out / kinematic_volume_out(times, 0.3, 200.0, 50.0)[0]
    print(f"uncapped OverlandFlow / kinematic wave at 0.5-4 t_e: {np.round(ratio, 3)}")
    np.testing.assert_allclose(ratio[2:], 1.0, atol=0.03)
    assert np.all(ratio[:2] < 1.3)  # ahead on the rising limb, but bounded
