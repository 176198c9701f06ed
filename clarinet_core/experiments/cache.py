"""The one cache of physics results: :func:`cached`.

A function decorated with :func:`cached` is computed once per set of
arguments and kept in memory while the Python process runs; with ``persist=True`` its
result is also written to disk and read back by later processes.  Every
simulation that a figure, a ledger row or a chapter needs is computed
behind this decorator (in :mod:`clarinet_core.experiments.cases`, and the raw
openwind runs of :mod:`clarinet_core.experiments.openwind`); nothing else caches
physics.

Key
---
A result is stored under the SHA-256 of

* the function's module and qualified name;
* the canonical encoding of its bound arguments, defaults filled in (the
  exact encoding of :mod:`clarinet_core.experiments.sweep`: floats by their exact
  value, 1 is not 1.0 nor True; lists, tuples and arrays by their items, so
  that ``digits=[12]``, ``(12,)`` and ``np.array([12])`` are one call);
* a hash of the code the result depends on: by default every physics
  module of the package (:func:`code_hash`, all ``*.py`` files of
  ``clarinet_core`` except the book-support modules in
  :data:`BOOK_SUPPORT`), or, with ``depends=``, the source of the given
  functions and modules only.

Any edit of the physics therefore invalidates every stored result, and no
key is ever bumped by hand; an edit of a figure, a ledger row, a caption or
the explorer invalidates nothing.

Storage
-------
Persistent results are pickles under ``experiments/<module.qualname>/`` of
:func:`clarinet_core.experiments.paths.cache_root`, one file per key, written to a
temporary file in the same directory and moved into place with
:func:`!os.replace` (a reader never sees a partial file).  A result missing
from the disk is computed under an exclusive lock of its key (``fcntl.flock``
on ``<key>.lock`` beside the file, where the system has it): a second
process or thread that asks for the same key meanwhile waits, then reads the
stored result instead of computing it again.  A computation only asks for
results it depends on, so two holders never wait for each other.  A file
that cannot be read is recomputed with a :class:`CacheWarning` and
overwritten.  Old files
of a changed code are not read again; ``clear_cache(disk=True)`` removes
them.

Results are shared: every NumPy array in a result (inside dicts, lists,
tuples and dataclasses) is made read-only.
"""
from __future__ import annotations

import contextlib
import dataclasses
import functools
import hashlib
import inspect
import json
import os
import pickle
import importlib
import shutil
import threading
import types
import warnings
from pathlib import Path

import numpy as np

try:
    import fcntl
except ImportError:                                # pragma: no cover - Windows
    fcntl = None

from clarinet_core.experiments.paths import cache_root
from clarinet_core.experiments.sweep import _canon

__all__ = ["cached", "clear_cache", "code_hash", "physics_files", "BOOK_SUPPORT",
           "CacheWarning", "cache_dir"]

#: Modules and subpackages of ``clarinet_core`` that only present results
#: (figures, ledger, explorers, numbering, formatting, audio): their source
#: does not enter the code hash.  Shell-style patterns on the path relative
#: to the package directory.
BOOK_SUPPORT = ("book/*",)

#: identifies the layout of a stored file; enters every key
_FORMAT = "clarinet_core.experiments.cache/pickle-1"

_PACKAGE_DIR = Path(__file__).resolve().parent.parent      # clarinet_core/


class CacheWarning(UserWarning):
    """A stored result could not be read (it is recomputed)."""


# --------------------------------------------------------------------------
# the code hash
# --------------------------------------------------------------------------
def _is_book_support(rel):
    from fnmatch import fnmatch
    return any(fnmatch(rel, pat) for pat in BOOK_SUPPORT)


def physics_files(root=None):
    """The physics modules whose source enters :func:`code_hash`.

    Parameters
    ----------
    root : path-like, optional
        Directory of the package (default: the installed ``clarinet_core``).

    Returns
    -------
    list of str
        Paths relative to ``root`` (``/``-separated), sorted: every ``*.py``
        file below ``root`` that does not match :data:`BOOK_SUPPORT`.
    """
    root = Path(root) if root is not None else _PACKAGE_DIR
    out = []
    for p in root.rglob("*.py"):
        rel = p.relative_to(root).as_posix()
        if "__pycache__" in rel.split("/") or _is_book_support(rel):
            continue
        out.append(rel)
    return sorted(out)


def code_hash(root=None):
    """SHA-256 (hex) of the source of the physics modules.

    Parameters
    ----------
    root : path-like, optional
        Directory of the package (default: the installed ``clarinet_core``).

    Returns
    -------
    str
        Hash of the relative path and the bytes of each file of
        :func:`physics_files`, in order.
    """
    root = Path(root) if root is not None else _PACKAGE_DIR
    h = hashlib.sha256()
    for rel in physics_files(root):
        data = (root / rel).read_bytes()
        h.update(rel.encode() + b"\0" + str(len(data)).encode() + b"\0" + data)
    return h.hexdigest()


_PACKAGE_HASH = []


def _package_code_hash():
    # read once per process: the modules a session has imported do not
    # change under it, whatever happens to their files
    if not _PACKAGE_HASH:
        _PACKAGE_HASH.append(code_hash())
    return _PACKAGE_HASH[0]


def _source_hash(objs):
    """SHA-256 of the source of the given functions, classes and modules."""
    h = hashlib.sha256()
    for obj in objs:
        name = f"{getattr(obj, '__module__', '')}.{getattr(obj, '__qualname__', getattr(obj, '__name__', ''))}"
        src = inspect.getsource(obj)
        h.update(name.encode() + b"\0" + src.encode("utf-8", "surrogatepass") + b"\0")
    return h.hexdigest()


# --------------------------------------------------------------------------
# storage
# --------------------------------------------------------------------------
def cache_dir():
    """``experiments/`` under :func:`clarinet_core.experiments.paths.cache_root` (not created)."""
    return os.path.join(cache_root(), "experiments")


def _readonly(obj):
    """Make every array of ``obj`` read-only (in place) and return ``obj``."""
    if isinstance(obj, np.ndarray):
        obj.setflags(write=False)
        if obj.dtype.hasobject:
            for v in obj.flat:
                _readonly(v)
    elif isinstance(obj, dict):
        for v in obj.values():
            _readonly(v)
    elif isinstance(obj, (list, tuple)):
        for v in obj:
            _readonly(v)
    elif dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        for f in dataclasses.fields(obj):
            _readonly(getattr(obj, f.name))
    return obj


def _normalise(v):
    """Sequences by their items: a list, a tuple and an array of equal
    items are one argument (callers pass either); NumPy scalars as Python's."""
    if isinstance(v, np.ndarray):
        v = v.tolist()
    if isinstance(v, (list, tuple)):
        return tuple(_normalise(u) for u in v)
    if isinstance(v, dict):
        return {k: _normalise(x) for k, x in v.items()}
    if isinstance(v, np.generic):
        item = v.item()
        if type(item) in (bool, int, float, complex, str, bytes):
            return item
    return v


def _fallback_key(v):
    """A hashable stand-in for an argument without a canonical encoding
    (memory-only caches: the key lives as long as the process)."""
    if isinstance(v, np.ndarray):
        v = v.tolist()
    if isinstance(v, (list, tuple)):
        return (type(v).__name__, tuple(_fallback_key(u) for u in v))
    if isinstance(v, dict):
        return ("dict", tuple(sorted((repr(k), _fallback_key(x)) for k, x in v.items())))
    if isinstance(v, np.generic):
        return v.item()
    return v


_REGISTRY = []
_LOCK = threading.Lock()


class _Cached:
    """The wrapper :func:`cached` returns (see there)."""

    def __init__(self, func, persist, memory, depends, ignore, directory):
        functools.update_wrapper(self, func)
        self.func = func
        self.persist = persist
        self.memory = memory
        self.depends = tuple(depends) if depends is not None else None
        self.ignore = frozenset(ignore)
        self.name = f"{func.__module__}.{func.__qualname__}"
        self.signature = inspect.signature(func)
        unknown = self.ignore - set(self.signature.parameters)
        if unknown:
            raise TypeError(f"ignore = {sorted(unknown)}: not parameters of {self.name}")
        self.directory = directory
        self.cache = {}
        self._code = None
        _REGISTRY.append(self)

    # -- keys ---------------------------------------------------------------
    def code(self):
        """Hash of the code this function's results depend on."""
        if self.depends is None:
            return _package_code_hash()
        if self._code is None:
            self._code = _source_hash(self.depends)
        return self._code

    def _bind(self, args, kwargs):
        b = self.signature.bind(*args, **kwargs)
        b.apply_defaults()
        return b

    def key(self, *args, **kwargs):
        """The key of a call: SHA-256 (hex) of name, arguments and code hash.

        Raises
        ------
        TypeError
            If an argument has no exact, stable encoding.
        """
        return self._key(self._bind(args, kwargs))

    def _key(self, b):
        named = {k: v for k, v in b.arguments.items() if k not in self.ignore}
        enc = {k: _canon(_normalise(v), f"{self.name}({k}=...)") for k, v in named.items()}
        blob = json.dumps(dict(format=_FORMAT, func=self.name, code=self.code(), args=enc),
                          sort_keys=True, separators=(",", ":"), allow_nan=True)
        return hashlib.sha256(blob.encode()).hexdigest()

    def path(self, *args, suffix=".pkl", **kwargs):
        """File of a call's persistent result (``suffix``: another file of
        the same key, e.g. ``".sqlite"`` for a sweep's partial store)."""
        return self._path(self.key(*args, **kwargs), suffix)

    def _path(self, key, suffix=".pkl"):
        return os.path.join(self._dir(), key[:32] + suffix)

    def _dir(self):
        if self.directory is not None:
            return os.fspath(self.directory())
        return os.path.join(cache_dir(), self.name)

    # -- calls --------------------------------------------------------------
    def __call__(self, *args, **kwargs):
        return self.call(*args, **kwargs)[0]

    def __reduce__(self):
        # pickled by name, like the function it wraps (never with its results)
        return (_lookup, (self.__module__, self.__qualname__))

    def call(self, *args, refresh=False, **kwargs):
        """The result and where it came from.

        Parameters
        ----------
        *args, **kwargs
            The function's arguments.
        refresh : bool
            Compute anew and overwrite the stored copies.

        Returns
        -------
        (value, source)
            ``source`` is ``"memory"``, ``"disk"`` or ``"computed"``.
        """
        b = self._bind(args, kwargs)
        try:
            key = self._key(b)
        except TypeError:
            if self.persist:
                raise
            key = ("fallback", tuple((n, _fallback_key(v)) for n, v in b.arguments.items()
                                     if n not in self.ignore))
        if not refresh and self.memory and key in self.cache:
            return self.cache[key], "memory"
        if not self.persist:
            value = _readonly(self.func(*b.args, **b.kwargs))
            if self.memory:
                self.cache[key] = value
            return value, "computed"
        if not refresh:
            value, ok = self._load(key)
            if ok:
                return self._kept(key, value), "disk"
        with self._computing(key):
            if not refresh:
                # another process or thread may have stored it while this one
                # waited (a file that cannot be read was reported above)
                value, ok = self._load(key, warn=False)
                if ok:
                    return self._kept(key, value), "disk"
            value = _readonly(self.func(*b.args, **b.kwargs))
            self._store(key, value)
        if self.memory:
            self.cache[key] = value
        return value, "computed"

    def _kept(self, key, value):
        value = _readonly(value)
        if self.memory:
            self.cache[key] = value
        return value

    @contextlib.contextmanager
    def _computing(self, key):
        """Hold the exclusive lock of ``key`` (``<key>.lock`` beside its file)."""
        if fcntl is None:                          # no flock: compute, as before
            yield
            return
        path = self._path(key, ".lock")
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "a+b") as fh:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX)
            try:
                yield
            finally:
                fcntl.flock(fh.fileno(), fcntl.LOCK_UN)

    def _load(self, key, warn=True):
        path = self._path(key)
        try:
            with open(path, "rb") as fh:
                return pickle.load(fh), True
        except FileNotFoundError:
            return None, False
        except Exception as exc:                  # a torn, foreign or stale file
            if warn:
                warnings.warn(f"{self.name}: the stored result {path} cannot be read "
                              f"({type(exc).__name__}: {exc}); computing it again",
                              CacheWarning, stacklevel=4)
            return None, False

    def _store(self, key, value):
        path = self._path(key)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        tmp = f"{path}.tmp{os.getpid()}.{threading.get_ident()}"
        try:
            with open(tmp, "wb") as fh:
                pickle.dump(value, fh, protocol=pickle.HIGHEST_PROTOCOL)
            os.replace(tmp, path)
        finally:
            if os.path.exists(tmp):
                os.remove(tmp)

    def clear(self, disk=False):
        """Forget this function's results (in memory; with ``disk``, its files too)."""
        self.cache.clear()
        if disk:
            if self.directory is None:
                shutil.rmtree(self._dir(), ignore_errors=True)
            else:                                  # a shared directory: this function's files only
                for pattern in ("*.pkl", "*.lock"):
                    for p in Path(self._dir()).glob(pattern):
                        p.unlink(missing_ok=True)


def _lookup(module, qualname):
    obj = importlib.import_module(module)
    for part in qualname.split("."):
        obj = getattr(obj, part)
    return obj


def cached(func=None, *, persist=False, memory=True, depends=None, ignore=(),
           directory=None):
    """Compute ``func`` once per set of arguments.

    Use as ``@cached`` or ``@cached(persist=True, ...)``.

    Parameters
    ----------
    func : function
        A module-level function (its module and qualified name enter the key).
    persist : bool
        Also store each result on disk (:func:`cache_dir`) and read it back
        in later processes.
    memory : bool
        Keep results in memory while the process runs (switch off for large raw
        data that only a persistent cache needs).
    depends : sequence of functions, classes or modules, optional
        The code the results depend on.  By default the whole physics of the
        package (:func:`code_hash`); give a few functions instead when the
        result depends on them only (an external simulator's raw output),
        so that an unrelated change does not discard it.
    ignore : sequence of str
        Parameters that do not change the result (an executor, a progress
        bar): they are left out of the key.
    directory : callable, optional
        Returns the directory of the stored files (default:
        ``<cache_dir()>/<module.qualname>``); for a store with a directory
        of its own (the openwind runs).

    Returns
    -------
    callable
        Called like ``func``.  Attributes: ``call(*args, refresh=False,
        **kwargs)`` returns ``(value, source)``; ``key(...)``, ``path(...)``;
        ``clear(disk=False)``; ``cache`` (the memory store); ``__wrapped__``
        (the undecorated function).  Arrays of every result are read-only.
    """
    def wrap(f):
        if not isinstance(f, types.FunctionType):
            raise TypeError(f"cached: {f!r} is not a Python function")
        if "<locals>" in f.__qualname__.split(".") or f.__name__ == "<lambda>":
            if persist:
                raise TypeError(f"cached(persist=True): {f.__qualname__} is a lambda or a "
                                "nested function, whose name does not identify it")
        return _Cached(f, persist, memory, depends, ignore, directory)
    return wrap if func is None else wrap(func)


def clear_cache(disk=False):
    """Forget every cached result.

    Parameters
    ----------
    disk : bool
        Also remove every stored file (:func:`cache_dir`).
    """
    with _LOCK:
        for c in _REGISTRY:
            c.cache.clear()
        if disk:
            shutil.rmtree(cache_dir(), ignore_errors=True)
            for c in _REGISTRY:
                if c.directory is not None:
                    c.clear(disk=True)
