import os

# Landlab's compiled kernels (OverlandFlow's among them) run OpenMP teams on arrays of a few
# thousand links; beside other work on the machine (xdist's workers, numba's threads) their
# spinning threads made tests/test_grid_runoff_terrain.py take 343 s instead of 39 s. One
# OpenMP thread unless the caller says otherwise (numba keeps NUMBA_NUM_THREADS). Set before
# anything loads Landlab.
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np
import pytest


@pytest.fixture(autouse=True)
def _print_options():
    # Landlab's doctest convention: stable array printing across numpy versions
    np.set_printoptions(legacy="1.25")
