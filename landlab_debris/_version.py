"""The package's version, in one place (the package, its metadata and its outputs read it)."""

__version__ = "0.1.0"
