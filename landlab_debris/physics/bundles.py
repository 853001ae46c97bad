"""The named bundles the kernels take, instead of dozens of positional arrays.

numba passes a namedtuple of arrays and numbers to a jitted function as one
argument (typing it costs about 11 us a call, in Python: docs/performance.md),
and a kernel reads ``raster.dx`` or ``bed.loose`` from it at no cost, so
that a kernel's signature says what it touches: the particles'
arrays (``data``, ``state``, ``n``: one row of ``data`` per quantity below),
the raster (:class:`Raster`), the bed columns (:class:`BedColumns`), the
per-node parameters (:class:`NodeParameters`), the cell list
(:class:`CellList`) and the model's constants (:class:`Constants`). Kernels
unpack what they use at their top, so that the loops are the ones they were.

A parallel kernel takes each array it writes out of its bundle on a line of
its own (``depth = out.depth``) and writes through that name: numba 0.68
loses, without a word, the writes of a ``prange`` loop into an array
written as ``bundle.a[i]`` or unpacked with others in one statement
(``a, b = bundle``), as seen with numba 0.68.1 (a move that moved nothing;
tests/test_sph.py holds the pair pass to writing every output). Reading
either way is safe.

The solver builds the bundles (:mod:`landlab_debris.solver.arrays`); a
bundle of arrays holds views, so a kernel that writes ``bed.thickness``
writes the solver's own array.
"""

from collections import namedtuple

#: Rows of the particles' (quantity, particle) array: position (m), velocity
#: (m/s), volume of mixture and of soil (m3), kernel depth (m), pressure
#: acceleration (m/s2), time held at rest (s) and soil gain rate (m3/s).
X, Y, VX, VY, VOLUME, SOIL, DEPTH, AX, AY, REST_TIME, SOIL_GAIN = range(11)
N_QUANTITIES = 11

#: The raster: the x and y of node 0 (m), the node spacing (m), the rows and
#: the columns of nodes.
Raster = namedtuple("Raster", "x0 y0 dx nrows ncols")

#: A cell list (:func:`.neighbours.fill_cell_list`): the origin (m), the cells
#: across and up, the cell size (m), the start of each cell's items in
#: ``items`` (ncx * ncy + 1) and the items, point indices sorted by cell.
CellList = namedtuple("CellList", "origin_x origin_y ncx ncy cell_size start items")

#: The bed columns, one value per node, updated in place: the thickness of
#: soil above bedrock and the surface elevation (m); the in-situ bed's soil
#: and water (m3); the loose deposit's thickness (m), soil and water (m3);
#: this event's erosion depth and deposit thickness (m); and the cell area (m2).
BedColumns = namedtuple("BedColumns", "thickness surface soil water loose loose_soil "
                                      "loose_water erosion deposit cell_area")

#: The event's records, one value per node, raised in place
#: (:func:`.records.raise_event_records`): the largest flow depth (m), speed
#: (m/s) and momentum flux depth * speed**2 (m3/s2) seen at the node, and the
#: event time (s) at which the flow first reached it (NaN until then).
EventRecords = namedtuple("EventRecords", "max_depth max_speed max_flux arrival")

#: Per-node parameters: the node codes (:mod:`.terrain`: interior, outlet,
#: wall), Manning's n (s/m^(1/3)), the critical slope at c_max of the flow
#: and the loose deposit, and of the in-situ bed, and the in-situ bed's
#: critical shear stress over the water density (m2/s2; the shear law).
NodeParameters = namedtuple("NodeParameters", "node_code manning icr_max icr_bed strength")

#: The model's constants (the solver's ``Physics``, as numbers): gravity
#: (m/s2), the particle spacing d0 and height h0 (m), a particle's volume
#: (m3), the fixed smoothing length H (m), c_max, the submerged density
#: ratio rho_s / rho_w - 1, the yield relation's code and exponent, whether
#: the hydraulic radius is the depth, whether forces are projected on the
#: slope, the pressure model's code, whether the well-balanced pressure is
#: on, the mixing diffusion D (m2/s), the bed's top layer (m), the erosion
#: law's code, its coefficient and the bed's pore-pressure ratio, and the
#: Froude number below which a yielding particle is at rest.
Constants = namedtuple(
    "Constants",
    "grav_accel particle_spacing particle_height particle_volume smoothing_length "
    "c_max density_ratio relation yield_exponent hydraulic_radius_is_depth project_on_slope "
    "pressure_model surface_pressure diffusion bed_layer_thickness erosion_law "
    "erosion_coefficient bed_saturation rest_froude",
)

# -- The pair pass's bundles (:mod:`.sph`) --------------------------------------

#: The smoothing lengths of a pass over the neighbours: H (m) of every point
#: (particles, then their wall images), and the largest H in each cell of
#: the cell list and within reach of each cell (:func:`.smoothing.cell_reach`).
Supports = namedtuple("Supports", "smoothing cell_max reach_of_cell")

#: What the pair pass writes for each target (:func:`.sph.depth_and_pressure`):
#: the kernel depth (m), the pressure acceleration (m/s2), the soil gain rate
#: (m3/s) and exchange rate (1/s) of the mixing, the signal speed (m/s), the
#: depth rate (m/s) and the depth's second derivative (m/s2).
PairOutputs = namedtuple("PairOutputs", "depth ax ay gain rate signal depth_rate depth_accel")

#: The work arrays of the pair pass (:func:`.sph.pair_work`): the packed copy
#: of the points (:mod:`.pair_sums`), a list of candidates per numba thread,
#: and the free surface of the targets (the well-balanced pass).
PairWork = namedtuple("PairWork", "packed candidates eta")

#: The bed under the well-balanced pressure (:mod:`.free_surface`): the bed
#: elevation (m) and code of each node, the particle each wall image mirrors
#: and the :class:`Raster` of the nodes.
FreeSurfaceBed = namedtuple("FreeSurfaceBed", "surface node_code ghost_source raster")


def constants_of(**values):
    """A :class:`Constants` of ``values``, every other field 0 of its type (examples, tests).

    The integer codes and the flags are ``0`` and ``False``, the other fields
    ``0.0``: a kernel's arguments then have the types the solver gives it.
    """
    fields = dict.fromkeys(Constants._fields, 0.0)
    fields.update(relation=0, pressure_model=0, erosion_law=0, hydraulic_radius_is_depth=False,
                  project_on_slope=False, surface_pressure=False)
    fields.update(values)
    return Constants(**fields)


__all__ = ["Raster", "CellList", "BedColumns", "NodeParameters", "Constants", "EventRecords",
           "Supports", "PairOutputs", "PairWork", "FreeSurfaceBed", "constants_of",
           "N_QUANTITIES", "X", "Y", "VX", "VY", "VOLUME", "SOIL", "DEPTH", "AX", "AY",
           "REST_TIME", "SOIL_GAIN"]
