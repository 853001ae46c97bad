"""Numba kernels of the model: pure functions over arrays, grouped by topic.

- :mod:`.neighbours`: cell lists;
- :mod:`.kernel`: the Wendland C2 smoothing kernel;
- :mod:`.sph`: kernel depth and pressure (SPH and the paper's pair force);
- :mod:`.friction`: Eq. (3), the critical slope i_cr(c);
- :mod:`.integrate`: the time step.
"""
