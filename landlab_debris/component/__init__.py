"""The Landlab component and its state: what a user of ``DebrisFlowParticles`` touches.

:mod:`.debris_flow_particles` is the class (its ``_info``, parameters and
``run_one_step``), built of parts that each do one job: :mod:`.config`
checks and normalises the parameters, :mod:`.parameters` shows them,
:mod:`.inputs` reads the source fields and other components' changes,
:mod:`.rainfall` the rain, :mod:`.stepping` runs the flow's own clock,
:mod:`.outputs` writes the node fields, :mod:`.events` starts events and runs
them to rest, and :mod:`.snapshot` and :mod:`.state` save and resume a run.
"""

from .debris_flow_particles import DebrisFlowParticles, keyword_defaults, random_generator

__all__ = ["DebrisFlowParticles", "keyword_defaults", "random_generator"]
