"""The discharge through the outlet section: the hydrograph a hydrologist reads.

A particle that leaves the grid is a jump in the budget's ``outflow``, so a
hydrograph drawn from it is the noise of the particle count. The outlet
section (:mod:`landlab_debris.physics.outlet`) is a line a kernel support 2H
inside the open boundaries, and its discharge the SPH flux of the particles
across it: each particle is counted as it crosses, whatever its speed.

Measured on 20 Dec 2026 on the raining plane of ``tests/test_rain_runoff.py``
(91 mm/hr for 2,800 s, 200 x 50 m, gradient 0.1, n 0.05, 5 m cells, H = 5 m),
the largest step of the hydrograph once above 10 % of its final value:

====================  ===========================  ============================
snapshots every       from the outflow (before)    through the section (after)
====================  ===========================  ============================
5 s                   3.79 of the final rate       0.38
10 s                  1.87                         0.54
30 s                  0.74                         0.42
60 s                  0.31                         0.32
====================  ===========================  ============================

What is left is the flow's own: the sheet reaches the foot in surges (the
same 0.3 in both measures over a minute; the water within 4H of the foot
swings between 10 and 17 m3, against 0.32 m3 of rain on the plane every
5 s), which a measure of the discharge must show. The issue's bound of 5 % is kept as a strict
expected failure for the rain's particles (``runoff_model="particles"``, which these tests
run); the grid's sheet of runoff, the default since 20 Dec 2026, meets it
(tests/test_grid_runoff.py::test_the_hydrograph_rises_without_pulses).
"""

import copy
import math

import numpy as np
import pytest

from cases import RAIN_INTENSITY, RAIN_LENGTH, RAIN_WIDTH, raining_plane_flow
from landlab_debris.io import run_and_record
from landlab_debris.io.summary import outlet_hydrograph
from landlab_debris.physics.bundles import N_QUANTITIES, SOIL, VOLUME, VX, VY, X, Y, Raster
from landlab_debris.physics.outlet import section_candidates, section_discharge, uncrossed_share
from landlab_debris.physics.terrain import OUTLET, WALL

INTENSITY, LENGTH, WIDTH, DX = RAIN_INTENSITY, RAIN_LENGTH, RAIN_WIDTH, 5.0
END = 2800.0
#: The steady window of tests/test_rain_runoff.py: from well after the time
#: of concentration, 30 minutes.
WINDOW = (1000.0, 2800.0)


def _crossing(speed, angle, dt, volume=2.0, soil=0.5, smoothing=1.0, offset=6.0):
    """Volume (m3) counted as one particle runs at ``speed`` (m/s), ``angle`` (rad)
    from the normal, across the section of an open east edge, in steps of ``dt``,
    from ``offset`` smoothing lengths before the outlet's face."""
    nrows, ncols, dx = 12, 16, 1.0
    code = np.zeros(nrows * ncols, dtype=np.int8)
    code[ncols - 1::ncols] = OUTLET
    code[:ncols] = code[-ncols:] = WALL
    start, items = section_candidates(code, nrows, ncols, dx, 4.0 * smoothing)
    raster = Raster(0.0, 0.0, dx, nrows, ncols)
    face = (ncols - 1.5) * dx
    data = np.zeros((N_QUANTITIES, 1))
    data[VOLUME, 0], data[SOIL, 0] = volume, soil
    data[VX, 0], data[VY, 0] = speed * math.cos(angle), speed * math.sin(angle)
    data[X, 0], data[Y, 0] = face - offset * smoothing, 3.0 if angle >= 0.0 else 9.0
    counted = np.zeros(2)
    while data[X, 0] < face:  # it leaves once in the outlet's cell
        data[X, 0] += data[VX, 0] * dt
        data[Y, 0] += data[VY, 0] * dt
        if data[X, 0] < face:
            counted += np.array(section_discharge(data, 1, start, items, smoothing,
                                                  raster)) * dt
    return counted


@pytest.mark.parametrize("speed, angle, dt", [(0.5, 0.0, 0.2), (3.0, 0.0, 0.02),
                                              (1.0, 0.6, 0.1), (0.1, -0.8, 1.0)])
def test_a_particle_crossing_the_section_counts_its_volume_once(speed, angle, dt):
    # steps of 0.1 H to 0.2 H across a kernel of support 4H: the sum of
    # the smooth kernel over them is its integral to 1e-4
    soil, water = _crossing(speed, angle, dt)
    assert soil == pytest.approx(0.5, rel=1e-4)
    assert water == pytest.approx(1.5, rel=1e-4)


@pytest.mark.parametrize("offset", [0.5, 1.0, 2.0, 3.0, 3.9])
def test_water_entering_inside_the_band_is_counted_whole_with_its_credit(offset):
    """Rain that enters the flow inside the band crosses only part of the kernel on
    its way out; the credit it gets as it falls (uncrossed_share) is the rest."""
    volume = 2.0
    counted = _crossing(1.0, 0.0, 0.001, volume=volume, soil=0.0, offset=offset)
    assert counted[1] + volume * uncrossed_share(offset, 1.0) == pytest.approx(volume, abs=5e-3)


def test_the_section_sees_nothing_beyond_a_kernel_support_or_without_outlets():
    code = np.zeros(10 * 10, dtype=np.int8)
    code[9::10] = OUTLET
    start, items = section_candidates(code, 10, 10, 1.0, 4.0)
    data = np.zeros((N_QUANTITIES, 2))
    data[VOLUME], data[VX] = 1.0, 1.0
    data[X], data[Y] = (8.5 - 4.0 - 1e-9, 4.5 - 4.0 - 1e-9), 5.0  # 4H from the face, and more
    assert section_discharge(data, 2, start, items, 1.0, Raster(0.0, 0.0, 1.0, 10, 10)) == (
        0.0, 0.0)
    start, items = section_candidates(np.zeros(100, dtype=np.int8), 10, 10, 1.0, 4.0)
    assert items.size == 0 and start[-1] == 0
    data[X] = 6.5
    assert section_discharge(data, 2, start, items, 1.0, Raster(0.0, 0.0, 1.0, 10, 10)) == (
        0.0, 0.0)


@pytest.fixture(scope="module")
def plane():
    """The raining plane recorded every 5 s, its hydrographs and the component."""
    flow = raining_plane_flow(DX, runoff_model="particles")
    ds = run_and_record(flow, END, 5.0, fields=["topographic__elevation"], progress=False)
    by_count = outlet_hydrograph(ds.drop_vars(["water_discharged", "soil_discharged"]))
    return ds, outlet_hydrograph(ds), by_count, flow


def rain_on_plane():
    """Rain (m3/s) on the plane's core."""
    return INTENSITY * 1e-3 / 3600.0 * LENGTH * WIDTH


def largest_step(q, final):
    """Largest change between two intervals of a hydrograph, over ``final``, once
    the discharge is above 10 % of ``final``."""
    water = q["water_discharge"]
    first = int(np.flatnonzero(water > 0.1 * final)[0])
    return float(np.max(np.abs(np.diff(water[first:])))) / final


def test_the_recorder_keeps_the_section_volumes_with_their_units(plane):
    ds, _, _, flow = plane
    for material in ("water", "soil"):
        variable = ds[f"{material}_discharged"]
        assert variable.attrs["units"] == "m3" and "outlet section" in variable.attrs["long_name"]
        assert float(variable[-1]) == flow.outlet_discharged_volume[material]
    assert np.all(np.diff(ds["water_discharged"].values) > -1e-9 * rain_on_plane())
    assert flow.outlet_discharge["water"] > 0.0 and flow.outlet_discharge["soil"] == 0.0


def test_the_hydrograph_of_a_raining_plane_does_not_step_by_particles(plane):
    _, q, by_count, _ = plane
    final = rain_on_plane()
    before, after = largest_step(by_count, final), largest_step(q, final)
    assert before > 1.0  # a particle leaving in a 5 s interval is a step of more than Q
    assert after < 0.5 and after < before / 5.0


@pytest.mark.xfail(strict=True, reason="issue 21: the sheet reaches the outlet in surges "
                                       "(the largest step is 0.38 of the final rate)")
def test_the_hydrograph_of_a_raining_plane_rises_without_pulses(plane):
    _, q, _, _ = plane
    assert largest_step(q, rain_on_plane()) <= 0.05


def test_the_steady_discharge_is_the_rain(plane):
    """Rain falls on the whole plane; what falls above the section crosses it,
    what falls inside its band (2H = 10 m at the foot of the 200 m plane, 5 %
    of it) is counted as it falls, for the share of the kernel it will not
    cross (physics.outlet.uncrossed_share), so the steady discharge is all the
    rain. The water below the section swings between 4 and 11 m3 as the surges
    pass (1000 to 2800 s), up to 6 % of the 108 m3 that cross in 30 minutes,
    but over a window this long the swings at its two ends nearly cancel (as
    for the outflow of tests/test_rain_runoff.py, within 1 %): measured 0.992
    of the rain (0.942 without the band's rain), so 3 %, which tells the two
    apart."""
    _, q, _, _ = plane
    keep = (q["time"] > WINDOW[0]) & (q["time"] <= WINDOW[1])
    mean = float(np.mean(q["water_discharge"][keep]))
    assert mean == pytest.approx(rain_on_plane(), rel=0.03)


def test_the_discharged_volume_is_what_left(plane):
    """The time integral of the measured discharge against the budget's outflow
    since the start, to the water held below the section at the end (4 to 11 m3
    of the 623 m3 out, under 2 %; measured 1.0085 of the outflow, 0.952 without
    the band's rain)."""
    ds, _, _, flow = plane
    out = float(ds["water_outflow"][-1])
    assert float(ds["water_discharged"][-1]) == pytest.approx(out, rel=0.02)
    assert flow.budget.relative_error < 1e-12


def test_a_saved_state_keeps_the_discharged_volumes_and_an_older_one_takes_the_outflow(plane):
    _, _, _, flow = plane
    state = flow.save_state()
    assert state["solver"]["discharged_water"] == flow.outlet_discharged_volume["water"] > 0.0
    before = dict(flow.outlet_discharged_volume)
    older = copy.deepcopy(state)  # as saved before the section was measured
    for material in ("soil", "water"):
        del older["solver"][f"discharged_{material}"]
    flow.restore_state(older)
    assert flow.outlet_discharged_volume == {"water": flow.budget.water.outflow,
                                             "soil": flow.budget.soil.outflow}
    del older["solver"]["outflow_water"]
    with pytest.raises(ValueError, match="outflow_water is missing"):
        flow.restore_state(older)
    flow.restore_state(state)
    assert flow.outlet_discharged_volume == before
