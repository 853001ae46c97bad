"""Source fields into particles: taken off the grid and the bed, seeded, relaxed.

At the start of each :meth:`.DebrisFlowParticles.run_one_step`,
``debris_flow__release_thickness`` is taken out of the bed and, with
``runoff_model="particles"``, ``surface_water__depth`` is taken as water
(:func:`take_source`; with the grid's sheet that field is the sheet); rain joins
once a cell has gathered enough (:meth:`.rain.Rain.ready`). Each layer
becomes a batch of particles on a lattice (:mod:`.seeding`), relaxed inside
the cells it came from and added to the flow (:func:`seed_layer`). The
component owns the parts these functions work on and keeps the budget
counters; nothing here keeps state.
"""

from typing import NamedTuple

import numpy as np

from .fields import RELEASE
from ..physics.sph import PAPER
from .seeding import layer_particles
from ..physics.terrain import INTERIOR, WALL

#: Largest pressure imbalance (in g) left in a relaxed batch of water.
WATER_RELAXATION = 3e-6


class SourceLayer(NamedTuple):
    """A source field's layer, taken off the grid, to be seeded."""

    nodes: np.ndarray  # the core nodes that held it
    layer: np.ndarray  # its thickness there (m)
    soil: np.ndarray  # the soil it carries at each of them (m3)
    tolerance: float  # the pressure imbalance (g) its relaxation stops at
    released_soil: float  # bed soil set moving (m3)
    released_water: float  # water set moving with it, that of its pores included (m3)
    added_water: float  # water from outside the model (m3)


def take_source(grid, name, bed, critical_slope):
    """Empty the source field ``name`` at the core nodes, into a layer to seed.

    The release is taken out of the bed (``soil__depth`` and
    ``debris_flow__erosion_depth`` change), surface water is taken as it
    is; the field is then zero at the core nodes.

    Returns
    -------
    SourceLayer or None
        None where the field holds nothing.
    """
    values = grid.at_node[name]
    core = grid.core_nodes
    nodes = core[values[core] > 0.0]
    if nodes.size == 0:
        return None
    layer = values[nodes].copy()
    thickness = grid.at_node["soil__depth"]
    released_soil = released_water = 0.0
    if name == RELEASE:
        soil_taken, water_taken = bed.take(nodes, layer, thickness,
                                           grid.at_node["topographic__elevation"])
        grid.at_node["debris_flow__erosion_depth"][nodes] += layer
        # the failed layer moves saturated: the water its pores lacked
        # enters from outside (it is part of what was released)
        saturating = float((layer * bed.cell_area - soil_taken - water_taken).sum())
        released_soil = float(soil_taken.sum())
        released_water = float(water_taken.sum()) + saturating
        added_water = saturating
    else:
        soil_taken = np.zeros(nodes.size)
        added_water = float(layer.sum() * bed.cell_area)
    values[nodes] = 0.0
    weakest = 0.0
    if name == RELEASE:
        weakest = float(critical_slope[nodes].min()) * float(
            (soil_taken / (layer * bed.cell_area)).min()) / bed.max_concentration
    # Water has no yield, so any imbalance left would slosh: relax it to
    # WATER_RELAXATION g (3e-6 keeps a lake below 1e-3 m/s at 2-3
    # particles per cell; a looser 1e-5 does not). Soil is held by its
    # yield: an imbalance of 1 % of the weakest yield in the batch is held
    # where the slope lets it rest.
    return SourceLayer(nodes, layer, soil_taken, max(WATER_RELAXATION, 0.01 * weakest),
                       released_soil, released_water, added_water)


def seed_layer(grid, solver, nodes, layer, soil, tolerance, *, node_code, relaxation_steps,
               manning_n, critical_slope, jitter, rng):
    """Particles for a layer (m) at ``nodes`` carrying ``soil`` (m3), into the flow.

    The batch is relaxed to ``tolerance`` g first (at most
    ``relaxation_steps`` steps, inside the cells it was seeded in), unless it
    is None. ``jitter`` and ``rng`` displace the sites of the square
    lattice; the paper's pair force gets its hexagonal one.
    """
    ph = solver.physics
    if ph.pressure_model == PAPER:
        lattice = {"hexagonal": True, "particle_spacing": ph.particle_spacing}
    else:
        lattice = {"particle_volume": ph.particle_volume, "jitter": jitter, "rng": rng}
    batch = layer_particles(nodes, layer, soil, grid.x_of_node[nodes],
                            grid.y_of_node[nodes], grid.dx, **lattice)
    if tolerance is not None:
        relax_code = np.full_like(node_code, WALL)
        relax_code[nodes] = INTERIOR
        seeded = np.zeros(grid.number_of_nodes)
        seeded[nodes] = layer
        solver.relax(batch, relax_code, relaxation_steps,
                     grid.at_node["topographic__elevation"], manning_n,
                     critical_slope, seeded, tolerance=tolerance)
    solver.add_particles(batch)
