"""The package's version, read from its installed metadata.

A module of its own, imported by the package's ``__init__`` and by
:mod:`clarinet_core.experiments.paths` (the cache directory is per version):
reading the version from the package's ``__init__`` would make that low module
import the whole core it re-exports.
"""
from importlib import metadata as _metadata

try:
    __version__ = _metadata.version("clarinet-core")
except _metadata.PackageNotFoundError:     # a source tree that is not installed
    __version__ = "0+unknown"
