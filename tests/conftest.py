import numpy as np
import pytest


@pytest.fixture(autouse=True)
def _print_options():
    # Landlab's doctest convention: stable array printing across numpy versions
    np.set_printoptions(legacy="1.25")
