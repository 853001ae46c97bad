"""numba's on-disk cache of the kernels, made stale by a change to any of their sources.

numba keys a cached kernel on the source of its own file only: a kernel
that calls one of another module (``erosion.exchange_at_nodes`` calls
``shear_rates.equilibrium_concentration``) keeps running the machine code
of the callee it was compiled with after that module is edited, until its
own file changes. Measured on the loose channel of tests/test_erosion_law.py
(20 Dec 2026): with the drag taken out of ``equilibrium_concentration`` the
uptake stayed 0.1599 m3/m3 (the old code, from the cache) until a blank line
was added to erosion.py, then became 0.1665, the edit's true figure. The
same inputs gave two answers, by the history of the cache alone (issue 23:
the hugo_site churn read 11.9 in one run and 11.1 in the next).

:func:`stamp_caches_by_package` gives every kernel of a package one stamp,
the hash of all its sources (:func:`package_stamp`): an edit anywhere in it
recompiles all its kernels on their next use. ``physics/__init__.py`` calls
it for this package before any kernel is defined (the stamp is read when a
kernel is decorated).
"""

import hashlib
import os

from numba.core import caching

#: numba's table of cache locators (named with a leading underscore before 0.61).
_CACHE_IMPL = getattr(caching, "CacheImpl", None) or caching._CacheImpl


def _numba_locator(name):
    return getattr(caching, name, None) or getattr(caching, "_" + name)


#: The source-file locators that package stamps replace, in numba's order:
#: ``NUMBA_CACHE_DIR``, the ``__pycache__`` beside the source, the user's cache.
_FILE_LOCATORS = tuple(_numba_locator(name) for name in (
    "UserProvidedCacheLocator", "InTreeCacheLocator", "UserWideCacheLocator"))

#: Package folders (real paths) whose kernels carry a package stamp -> that stamp.
_PACKAGES = {}


def package_stamp(folder):
    """The hash of the names and contents of every ``.py`` file under ``folder``.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (folder / "a.py").write_text("x = 1\\n")
    >>> before = package_stamp(folder)
    >>> _ = (folder / "a.py").write_text("x = 2\\n")
    >>> package_stamp(folder) == before
    False
    """
    digest = hashlib.sha256()
    folder = os.path.realpath(folder)
    for root, dirs, files in os.walk(folder):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        for name in sorted(f for f in files if f.endswith(".py")):
            path = os.path.join(root, name)
            digest.update(os.path.relpath(path, folder).encode())
            with open(path, "rb") as source:
                digest.update(hashlib.sha256(source.read()).digest())
    return digest.hexdigest()


def _package_of(py_file):
    path = os.path.realpath(py_file)
    for folder in _PACKAGES:
        if path.startswith(folder + os.sep):
            return folder
    return None


class _PackageStamped:
    """A numba file locator whose source stamp is that of the file's whole package."""

    @classmethod
    def from_function(cls, py_func, py_file):
        if _package_of(py_file) is None:
            return None  # not ours: numba's own locators take it
        return super().from_function(py_func, py_file)

    def get_source_stamp(self):
        return "package", _PACKAGES[_package_of(self._py_file)]


_STAMPED_LOCATORS = tuple(type("PackageStamped" + base.__name__.lstrip("_"),
                               (_PackageStamped, base), {}) for base in _FILE_LOCATORS)


def stamp_caches_by_package(folder):
    """Let every kernel defined under ``folder`` from now on be cached under one package stamp.

    A kernel's cache is then used only while no ``.py`` file under
    ``folder`` has changed since it was written. Kernels decorated before
    the call keep numba's per-file stamp. Calling it again is harmless.
    """
    _PACKAGES[os.path.realpath(folder)] = package_stamp(folder)
    locators = _CACHE_IMPL._locator_classes
    if locators[:len(_STAMPED_LOCATORS)] != list(_STAMPED_LOCATORS):
        locators[:0] = _STAMPED_LOCATORS
