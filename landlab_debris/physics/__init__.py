"""Numba kernels of the model: pure functions over arrays, grouped by topic.

- :mod:`.neighbours`: cell lists;
- :mod:`.kernel`: the Wendland C2 smoothing kernel;
- :mod:`.sph`: kernel depth and pressure, the pass over the neighbours; its
  parts: :mod:`.smoothing` (the smoothing lengths and each cell's reach),
  :mod:`.pair_sums` (the packed points, one target's pair sums),
  :mod:`.free_surface` (the well-balanced pressure) and :mod:`.paper_force`;
- :mod:`.particle_arrays`: the particle array's columns reordered and checked;
- :mod:`.friction`: Eq. (3), the critical slope i_cr(c);
- :mod:`.integrate`: the time step;
- :mod:`.entrainment`: the paper's uptake of bed soil across the flow depth;
- :mod:`.erosion`: the shear law's erosion and deposition;
- :mod:`.columns`: soil and water taken off the bed columns;
- :mod:`.bodies`: bodies of flow, whose particles settle together;
- :mod:`.deposition`: particles joining the bed, a deposit met by the flow;
- :mod:`.records`: the event's maxima and arrival at the nodes;
- :mod:`.lanes`: scalar functions with a vector form (maximum, cube root);
- :mod:`.kernel_cache`: numba's cache of the kernels, stale after an edit to any of them.

The small functions that the pair loop calls for every candidate (the
kernel, the paper's force, the exchange coefficient, the cell tests), and
those that the smoothing lengths and the move call for every particle (its
node, its critical slope, the bed gradient, the walls, the friction, the
cube root), are ``inline="always"``: numba then inlines them into its own
IR of the loop. Left to LLVM, they are inlined only when compiled in the
same process as the loop; one that an earlier process compiled alone and
cached (a doctest that calls it, say) is linked as object code, an opaque
call in the loop, which then no longer runs in vector lanes: the whole
sub-step was 25 % slower (``benchmarks/compare_versions.py`` against the
same revision compiled afresh, 15 Dec 2026), and which cache one had
decided it. The move, which does not run in vector lanes, was still 12 %
faster with its callees inlined.
"""

import os as _os

from .kernel_cache import stamp_caches_by_package as _stamp_caches_by_package

# Before any kernel is defined: an edit to any kernel's module recompiles
# every kernel, so that none runs a stale copy of a function it calls
# (numba alone watches only a kernel's own file; :mod:`.kernel_cache`).
_stamp_caches_by_package(_os.path.dirname(__file__))
