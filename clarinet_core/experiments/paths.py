"""Where clarinet_core keeps its files on disk.

Every on-disk cache of the package lives under one directory,
:func:`cache_root`:

- ``$CLARINET_CACHE_DIR`` when it is set (used as given: make it an absolute
  path, since notebooks run with their own folder as the current directory);
- otherwise the platform's user cache directory for this version of the
  package (:func:`!platformdirs.user_cache_dir`; on Linux
  ``clarinet_core/<version>`` in the ``.cache`` folder of the home directory), so that an installed package never
  writes into ``site-packages`` and a new version does not read the results
  of an older one.

The repository's ``Makefile`` sets ``CLARINET_CACHE_DIR`` to a folder of its
build directory: the book build and the tests then keep their caches inside
the clone, and ``make clean`` removes them.

Below the root: the stored experiments of
:mod:`clarinet_core.experiments.cache` (``<root>/experiments/<module.function>/``,
with the atlas's partial sweep store beside its result), the raw openwind
runs of :mod:`clarinet_core.experiments.openwind` (``<root>/openwind/``, or
``$CLARINET_OPENWIND_CACHE``; the same cache) and the explorer frames of
the HTML book build, :mod:`clarinet_core.book.frames` (``<root>/frames/``, and
the pictures and sounds as the book's files in ``<root>/explorer-files/``).
"""
from __future__ import annotations

import os

from clarinet_core._version import __version__

__all__ = ["CACHE_ENV", "cache_root"]

#: Environment variable that overrides the cache directory.
CACHE_ENV = "CLARINET_CACHE_DIR"


def cache_root():
    """The directory of clarinet_core's on-disk caches, as a ``str`` (not created).

    ``$CLARINET_CACHE_DIR`` if set and not empty, else
    ``platformdirs.user_cache_dir("clarinet_core", version=<package version>)``.
    """
    env = os.environ.get(CACHE_ENV)
    if env:
        return os.path.expanduser(env)
    # imported on use: a cache directory given by the environment needs no
    # platformdirs (a third-party module, not one of this package)
    import platformdirs

    return platformdirs.user_cache_dir("clarinet_core", appauthor=False,
                                       version=__version__)
