"""The bed columns and the uptake law of entrainment (docs/model.md Section 6a)."""

import numpy as np
import pytest

from landlab_debris.bed import Bed, uptake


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
