"""Entrainment set by the physics, not the particle size: the two tables of issue 7.

What it measures
----------------
1. The convergence table: 4 m3/s of water poured for 30 s into a walled
   0.25 channel over 2 m of loose in-situ soil (``critical_slope`` 0.7, so
   c_eq = 0.214), run for 45 s; for each particle spacing d0 (grid spacing dx),
   the bed soil taken up per m3 of water, the gross entrained over the net
   loss (1 means no churn), the wall time and the particle-steps.
2. The film table: films of 2, 5 and 20 mm over 1 m of soil on slopes of
   0.3 and 0.6 with ``critical_slope`` 0.15 (c_eq = c_max = 0.6): the soil
   lost over the film's water (the carrying capacity is 1.5) and the deepest
   erosion in film depths.

The set-ups are the test suite's (``tests/flume.py`` and
``tests/test_entrainment.py``), so the figures are those the tests check.

Run it
------
::

    .venv/bin/python benchmarks/bench_entrainment.py

It takes about a minute on a 2-core machine.
"""

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from flume import loose_channel, pour  # noqa: E402
from test_entrainment import hillside_with_film  # noqa: E402

from landlab_debris import DebrisFlowParticles  # noqa: E402


def convergence_table():
    print("Loose channel, 4 m3/s of water for 30 s, 45 s run")
    print(f"{'dx m':>5} {'d0 m':>5} {'courant':>7} {'soil/water':>10} {'gross/net':>9} "
          f"{'wall s':>7} {'p-steps':>9}")
    for dx, d0, courant in [(4.0, 4.0, 0.15), (2.0, 2.0, 0.15), (1.0, 1.0, 0.15),
                            (2.0, 1.0, 0.15), (2.0, 2.0, 0.075)]:
        start = time.perf_counter()
        grid = loose_channel(dx)
        flow = DebrisFlowParticles(grid, particle_spacing=d0, courant_number=courant)
        per_water = pour(grid, flow, 4.0, 30, 45)
        wall = time.perf_counter() - start
        budget = flow.budget
        net = budget.soil.initial_bed - budget.soil.bed
        print(f"{dx:5.1f} {d0:5.1f} {courant:7.3f} {per_water:10.4f} "
              f"{budget.soil.entrained / net:9.3f} {wall:7.1f} {flow.particle_steps:9.2e}")


def film_table():
    print("\nWater films over 1 m of soil, critical_slope 0.15 (capacity 1.5 m3 soil/m3 water)")
    print(f"{'slope':>5} {'film mm':>7} {'soil/water':>10} {'max erosion / film':>18}")
    for gradient in (0.3, 0.6):
        for film in (0.002, 0.005, 0.02):
            grid, flow = hillside_with_film(film, gradient)
            soil_before = flow.budget.soil.bed
            for _ in range(30):
                flow.run_one_step(2.0)
            lost = soil_before - flow.budget.soil.bed
            water = film * grid.core_nodes.size
            deepest = grid.at_node["debris_flow__erosion_depth"].max() / film
            print(f"{gradient:5.2f} {1000 * film:7.0f} {lost / water:10.3f} {deepest:18.2f}")


if __name__ == "__main__":
    convergence_table()
    film_table()
