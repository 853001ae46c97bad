"""The modules' names before the package had a folder per layer (0.1), kept for old scripts.

``import landlab_debris.synthetic`` (and the other documented modules of 0.1)
still works: the old name is an alias of the module's new place, and says so
once with a ``DeprecationWarning``. CHANGELOG.md lists the moves.
"""

import importlib
import importlib.abc
import importlib.util
import sys
import warnings

#: Old module name -> the module it now is.
MOVED = {
    "landlab_debris.synthetic": "landlab_debris.workflows.synthetic",
    "landlab_debris.case": "landlab_debris.workflows.case",
    "landlab_debris.cli": "landlab_debris.workflows.cli",
    "landlab_debris.workflow": "landlab_debris.workflows.two_step",
    "landlab_debris.loose_deposit": "landlab_debris.workflows.loose_deposit",
    "landlab_debris.summary": "landlab_debris.io.summary",
    "landlab_debris.plot": "landlab_debris.io.plot",
    "landlab_debris.georaster": "landlab_debris.io.rasters",
    "landlab_debris.ensemble.casefile": "landlab_debris.workflows.case_ensemble",
}


class _AliasLoader(importlib.abc.Loader):
    """Makes a module whose every attribute is looked up in the module it moved to."""

    def __init__(self, target):
        self.target = target

    def create_module(self, spec):
        return None  # the default module, filled in below

    def exec_module(self, module):
        real = importlib.import_module(self.target)
        module.__getattr__ = lambda name: getattr(real, name)
        module.__all__ = list(getattr(real, "__all__", [n for n in vars(real)
                                                        if not n.startswith("_")]))
        module.__doc__ = real.__doc__


class _MovedFinder(importlib.abc.MetaPathFinder):
    """Finds the old names of :data:`MOVED`, and nothing else."""

    def find_spec(self, fullname, path=None, target=None):
        new = MOVED.get(fullname)
        if new is None:
            return None
        warnings.warn(f"{fullname} is now {new}; the old name will go in a later release",
                      DeprecationWarning, stacklevel=3)
        return importlib.util.spec_from_loader(fullname, _AliasLoader(new))


def install():
    """Put the finder of the old names on ``sys.meta_path`` (once)."""
    if not any(isinstance(finder, _MovedFinder) for finder in sys.meta_path):
        sys.meta_path.append(_MovedFinder())
