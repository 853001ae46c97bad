"""landlab-debris: debris-flow runout with depth-integrated particles, as a Landlab component."""

import os

# numba's OpenMP thread pool with libgomp's default wait policy costs about
# 8 ms per parallel loop on small machines (measured: 8 ms against 5 us with
# "passive"), which would dominate every time step. libgomp reads the policy
# when numba first loads it, so it must be set before any kernel runs; a
# user's own setting wins.
os.environ.setdefault("OMP_WAIT_POLICY", "passive")

from .component import DebrisFlowParticles  # noqa: E402

__version__ = "0.1.0"

__all__ = ["DebrisFlowParticles", "__version__"]
