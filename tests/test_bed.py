"""The bed columns and the uptake law of entrainment (docs/model.md Section 6a)."""

import numpy as np
import pytest

from landlab_debris.physics.entrainment import uptake
from landlab_debris.solver.bed import Bed


def _grow(volume, soil, c_lim, water_per_soil, rate, dt):
    """One application of :func:`uptake` to a particle; returns its new volume and soil."""
    taken = uptake(c_lim * volume - soil, c_lim * (1.0 + water_per_soil) - 1.0, rate, dt)
    return volume + (1.0 + water_per_soil) * taken, soil + taken


@pytest.mark.parametrize("water_per_soil", [0.0, 0.4 / 0.6, 1.5])
def test_uptake_is_the_exact_solution_of_its_rate_law(water_per_soil):
    """One step equals many small ones, and a fine explicit integration."""
    c_lim, rate, dt = 0.5, 0.3, 2.0
    one = _grow(1.0, 0.1, c_lim, water_per_soil, rate, dt)
    many = (1.0, 0.1)
    for _ in range(8):
        many = _grow(*many, c_lim, water_per_soil, rate, dt / 8)
    assert many == pytest.approx(one, rel=1e-12)
    volume, soil = 1.0, 0.1
    steps = 20000
    for _ in range(steps):  # ds/dt = rate (c_lim V - s), V grows by (1 + p) ds
        ds = rate * (c_lim * volume - soil) * dt / steps
        soil += ds
        volume += (1.0 + water_per_soil) * ds
    assert one[1] == pytest.approx(soil, rel=1e-3)


def test_uptake_never_passes_the_carrying_capacity():
    """Dry soil taken up by water: at most c/(1 - c) of the water, however long."""
    c_lim = 0.6
    for rate_dt in (1e-3, 1.0, 1e3, 1e12):
        taken = uptake(c_lim * 1.0, c_lim - 1.0, rate_dt, 1.0)
        assert taken <= c_lim / (1.0 - c_lim) * (1.0 + 1e-12)
    assert uptake(c_lim, c_lim - 1.0, 1e12, 1.0) == pytest.approx(1.5, rel=1e-12)


def test_release_takes_loose_deposit_before_in_situ_soil():
    thickness = np.array([1.0])
    elevation = np.array([5.0])
    bed = Bed(thickness, 1.0, 0.6, 0.5)
    # 0.2 m of saturated deposit at c = 0.3 on top
    bed.loose[:] = 0.2
    bed.loose_soil[:] = 0.06
    bed.loose_water[:] = 0.14
    bed.soil += 0.06
    bed.water += 0.14
    thickness += 0.2
    soil, water = bed.take(np.array([0]), np.array([0.5]), thickness, elevation)
    # 0.2 m of deposit, then 0.3 m of in-situ soil at c = 0.6, half-saturated
    assert soil[0] == pytest.approx(0.06 + 0.18, rel=1e-12)
    assert water[0] == pytest.approx(0.14 + 0.3 * 0.5 * 0.4, rel=1e-12)
    assert bed.loose[0] == 0.0
    assert thickness[0] == pytest.approx(0.7) and elevation[0] == pytest.approx(4.5)
    assert bed.soil_volume() == pytest.approx(0.6 * 0.7, rel=1e-12)


def _settle_one(volume, soil, c_max):
    """One wet particle at rest on the middle node of a 3 x 3 raster, through settle_and_remove.

    Returns what the kernel returns and the bed's soil and water columns.
    """
    from landlab_debris.physics.bundles import BedColumns, Raster
    from landlab_debris.physics.deposition import settle_and_remove
    from landlab_debris.solver.particles import N_QUANTITIES, REST_TIME, SOIL, VOLUME, X, Y
    from landlab_debris.physics.integrate import HALTED

    data = np.zeros((N_QUANTITIES, 1))
    data[X, 0], data[Y, 0] = 1.0, 1.0
    data[VOLUME, 0], data[SOIL, 0], data[REST_TIME, 0] = volume, soil, 5.0
    state = np.array([HALTED], dtype=np.int8)
    nodes = np.zeros(9)
    bed_soil, bed_water = np.zeros(9), np.zeros(9)
    code = np.full(9, 2, dtype=np.int8)
    code[4] = 0  # the middle node is the only interior one
    bed = BedColumns(nodes.copy(), nodes.copy(), bed_soil, bed_water, nodes.copy(),
                     nodes.copy(), nodes.copy(), nodes.copy(), nodes.copy(), 1.0)
    kept, *volumes = settle_and_remove(data, state, 1, 1.0, bed, code, Raster(0.0, 0.0, 1.0, 3, 3),
                                       1.0, c_max)
    return kept, volumes, data[:, :kept], state[:kept], bed_soil, bed_water


def test_a_wet_particle_at_rest_lays_saturated_soil_and_its_other_water_runs_on():
    """A deposit is soil at c_max with its pore water, not a puddle (docs/model.md Section 6).

    Until 15 Dec 2026 a particle joined the bed whole, water and all: under
    rain, water-rich film particles that stopped between two pulses took a
    third of a storm's rain into the bed, and the soil the storm delivered
    depended on ``rain_particle_depth`` (11 % between 5 and 2.5 mm).
    """
    from landlab_debris.solver.particles import SOIL, VOLUME
    from landlab_debris.physics.integrate import MOVING

    kept, (out_s, out_w, dep_s, dep_w), left, state, bed_soil, bed_water = _settle_one(
        1.0, 0.3, 0.6)
    assert (out_s, out_w) == (0.0, 0.0)
    assert dep_s == pytest.approx(0.3) and bed_soil.sum() == pytest.approx(0.3)
    pores = 0.3 * (1.0 - 0.6) / 0.6
    assert dep_w == pytest.approx(pores) and bed_water.sum() == pytest.approx(pores)
    # the rest of the water is a water particle, moving again, where it was
    assert kept == 1 and state[0] == MOVING
    assert left[VOLUME, 0] == pytest.approx(1.0 - 0.3 / 0.6) and left[SOIL, 0] == 0.0
    # soil and water are each conserved exactly
    assert bed_soil.sum() + left[SOIL, 0] == pytest.approx(0.3, rel=1e-15)
    assert bed_water.sum() + left[VOLUME, 0] == pytest.approx(0.7, rel=1e-15)


def test_a_saturated_particle_and_the_end_of_a_run_lay_particles_whole():
    kept, (_, _, dep_s, dep_w), _, _, bed_soil, bed_water = _settle_one(1.0, 0.6, 0.6)
    assert kept == 0 and dep_s == pytest.approx(0.6) and dep_w == pytest.approx(0.4)
    kept, (_, _, dep_s, dep_w), _, _, bed_soil, bed_water = _settle_one(1.0, 0.3, 0.0)
    assert kept == 0 and (dep_s, dep_w) == (pytest.approx(0.3), pytest.approx(0.7))
    assert bed_water.sum() == pytest.approx(0.7)
