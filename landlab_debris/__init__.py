"""landlab-debris: debris-flow runout with depth-integrated particles, as a Landlab component."""

import os

# numba's OpenMP thread pool with libgomp's default wait policy costs about
# 8 ms per parallel loop on small machines (measured: 8 ms against 5 us with
# "passive"), which would dominate every time step. libgomp reads the policy
# when numba first loads it, so it must be set before any kernel runs; a
# user's own setting wins. (Re-measured 15 Dec 2026 on AvaFrame's hockey stick,
# 10,000 particles, before the light loops below ran on one thread: threads
# that spin between loops ran it in 2.4 s against 4.8 s passive on an idle
# machine (GOMP_SPINCOUNT=300000), but in 9.4 s against 3.7 s beside one other
# busy process (even at 30000). Passive it stays; the solver instead runs its
# light loops on one thread below 50,000 particles, which took the passive
# run to 3.6-3.7 s: ParticleSolver.kernel_threads.)
#
# Opt-out: a user's own OMP_WAIT_POLICY is never replaced, and with
# LANDLAB_DEBRIS_KEEP_OMP=1 in the environment the import leaves os.environ
# as it found it (docs/development.md, "The environment").
if os.environ.get("LANDLAB_DEBRIS_KEEP_OMP", "") != "1":
    os.environ.setdefault("OMP_WAIT_POLICY", "passive")

from . import _moved  # noqa: E402
from .component import DebrisFlowParticles  # noqa: E402

# the modules' names of 0.1 (landlab_debris.synthetic, ...) still import
_moved.install()

from ._version import __version__  # noqa: E402

__all__ = ["DebrisFlowParticles", "__version__"]
