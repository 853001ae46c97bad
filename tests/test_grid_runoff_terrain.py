"""The grid's sheet on real terrain at two resolutions, against a reference valid on steep slopes.

hugo_site (10 m cells, its watershed outlet) and the same DEM in 2 x 2 block
means (20 m cells, the same outlet and closed perimeter:
:func:`overland_reference.coarsened_dem_grid`) are two terrains: the block
means smooth the DEM's 1 m terraces, and the coarse watershed sends twice as
much of a weak storm out by its end. So the sheet is held to the reference
on each grid, and its change between them to the reference's change.

The reference differs with the storm. In a weak storm Landlab's
``OverlandFlow`` with ``steep_slopes`` (its Froude cap) is the standard.
In an intense one the cap binds (60 mm/hr on hugo_site: 0.79 of the outflow
at twice the storm's length, 0.63 of the peak, of the run without it), so
the reference is ``OverlandFlow`` without it, its step at most 1 s
(``overland_reference.UNCAPPED``, whose notes say why): on the plane at 0.3
of tests/test_grid_runoff.py it follows the analytic kinematic wave to 2.6 %
from the equilibrium time on, and on hugo_site neither its alpha (0.35 to
0.025) nor a quarter of its longest step moves it by more than 0.4 %
(docs/validation.md).
``KinwaveImplicitOverlandFlow`` follows the plane as well, but it routes over
the bed, so the DEMs' flats and pits keep the water (0.3 % of hugo_site's
intense storm out at twice its length, against 20 %).
"""

import functools
from pathlib import Path

import numpy as np
import pytest

from overland_reference import (UNCAPPED, Storm, coarsened_dem_grid, dem_grid,
                                run_overland_flow, run_particles)

HUGO = Path(__file__).resolve().parent.parent / "examples" / "hugo_site" / "hugo_site.asc"
#: The weak and the intense storm: 10 mm/hr for 40 minutes, 60 mm/hr for 10, watched for twice.
WEAK, INTENSE = Storm(10.0, 2400.0, 4800.0), Storm(60.0, 600.0, 1200.0)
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
    return run_overland_flow(grid, storm, mannings_n=MANNING, interval=60.0, **UNCAPPED)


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
    ``steep_slopes``, its steps at most 1 s: out at the storm's end within 10 %, at twice
    its length and the peak within 3 %, on each grid; and each changes from 10 to 20 m by
    the reference's change to within 5 %.

    Measured: 10 m 0.0283 / 0.2033 / 1.334 m3/s against 0.0276 / 0.2024 / 1.336; 20 m 0.0679
    / 0.2921 / 0.983 against 0.0650 / 0.2913 / 0.990 (within 4.5 %, 0.7 %). From 10 to 20 m
    the outflow at the storm's end grows 2.40 times (the reference 2.36), at twice its length
    1.437 (1.439), the peak 0.737 (0.741). The storm's end is the first 3-7 % of the rain, the
    fronts' arrival, where the sheet runs ahead of the kinematic wave on the steep plane
    (1.07 at half its equilibrium time): hence 10 % there. With the cap, ``OverlandFlow``
    gives 0.0192 / 0.160 / 0.84 at 10 m: 0.70 / 0.79 / 0.63 of the reference.
    """
    ours, theirs, change = compare(INTENSE, "uncapped")
    np.testing.assert_allclose(ours[:, 0], theirs[:, 0], rtol=0.10)
    np.testing.assert_allclose(ours[:, 1:], theirs[:, 1:], rtol=0.03)
    np.testing.assert_allclose(change, 1.0, atol=0.05)
    capped = measures(hugo_run(1, INTENSE, "OverlandFlow"))
    assert np.all(capped < 0.85 * theirs[0])  # the cap binds: the reference is not the standard
    for factor in (1, 2):
        reference = hugo_run(factor, INTENSE, "uncapped")
        assert reference.extra["min_depth"] > 0.0  # no negative water
        assert abs(reference.imbalance) < 1e-9 * reference.rain_volume


def test_overland_flow_without_its_froude_cap_follows_the_kinematic_wave_on_a_steep_plane():
    """The reference of the intense storms on the analytic case where the cap binds: the
    200 m plane at 0.3 under 91 mm/hr (10 m cells), volume out against the kinematic wave at
    1, 1.5, 2 and 4 equilibrium times within 3 % (measured 0.984 / 0.974 / 0.984 / 0.993),
    at 0.5 within 10 % (1.058; the sheet 1.073). With the cap and Landlab's step it gives
    0.40 / 0.38 / 0.45 / 0.59 / 0.87; with the cap and steps of 1 s, 0.76 / 0.66 / 0.74 /
    0.83 / 0.93: the cap holds the water back, and a long step on a dry grid twice as much."""
    from test_grid_runoff import INTENSITY, kinematic_volume_out, plane_grid

    _, te = kinematic_volume_out(0.0, 0.3, 200.0, 50.0)
    times = np.array([0.5, 1.0, 1.5, 2.0, 4.0]) * te
    record = run_overland_flow(plane_grid(0.3, 10.0), Storm(INTENSITY, 1600.0, 1600.0),
                               mannings_n=MANNING, interval=60.0, **UNCAPPED)
    out = np.array([record.outflow_fraction_at(t) for t in times]) * record.rain_volume
    ratio = out / kinematic_volume_out(times, 0.3, 200.0, 50.0)[0]
    print(f"uncapped OverlandFlow / kinematic wave at 0.5-4 t_e: {np.round(ratio, 3)}")
    assert ratio[0] == pytest.approx(1.0, abs=0.10)
    np.testing.assert_allclose(ratio[1:], 1.0, atol=0.03)
    assert record.extra["min_depth"] > 0.0


STHELENS = HUGO.parent.parent / "sthelens" / "dem.asc"


@pytest.mark.slow
@pytest.mark.parametrize("storm", [WEAK, INTENSE], ids=["weak", "intense"])
def test_storms_on_the_sthelens_dem_drain_as_overland_flow_without_its_froude_cap(storm):
    """Both storms on the St. Helens DEM (10 m, its edges open), against the uncapped
    reference: out at the storm's end within 10 %, at twice its length and the peak within
    3 % (the bounds of the intense storm on hugo_site, and why, above).

    Measured (ours / reference): weak 0.997 / 0.998 / 1.006, intense 1.012 / 1.000 /
    0.999. The DEM is steep enough that the Froude cap binds even in the weak storm:
    capped ``OverlandFlow`` gives 0.70 / 0.93 / 0.92 of the reference there, so the
    capped one is not the standard on this DEM in either storm.
    """
    grid = dem_grid(STHELENS, boundaries="open")[0]
    ours = measures(run_particles(grid, storm, manning_n=MANNING, interval=60.0))
    grid = dem_grid(STHELENS, boundaries="open")[0]
    reference = run_overland_flow(grid, storm, mannings_n=MANNING, interval=60.0, **UNCAPPED)
    theirs = measures(reference)
    print(f"St. Helens, {storm.intensity:g} mm/hr: ours {np.round(ours, 4)}, uncapped "
          f"{np.round(theirs, 4)}, ratio {np.round(ours / theirs, 3)}")
    assert ours[0] == pytest.approx(theirs[0], rel=0.10)
    np.testing.assert_allclose(ours[1:], theirs[1:], rtol=0.03)
    assert reference.extra["min_depth"] > -1e-3  # at most -0.4 mm measured
