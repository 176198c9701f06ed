"""Parameter sweeps on any :class:`!concurrent.futures.Executor` (local or Dask).

:func:`sweep` evaluates ``func(**point, **fixed, seed=...)`` at every point
of a Cartesian grid of parameters and returns a :class:`SweepResult`.

* **Grid.**  ``axes`` maps each parameter name to a *sequence of values*;
  the grid is the Cartesian product of the axes.  A value may itself be a
  sequence or an array: ``{"gammas": [[.1, .2], [.3, .4]]}`` is a grid of
  two points, ``gammas=[.1, .2]`` and ``gammas=[.3, .4]``; a 2-D array axis
  gives one point per row.  A bare scalar or string is not an axis (write
  ``[0.5]``, or pass it in ``fixed``).
* **Executors.**  By default a local :class:`!concurrent.futures.ProcessPoolExecutor`
  (one machine needs nothing else).  Any ``concurrent.futures.Executor`` may
  be passed, including the executor of a ``dask.distributed.Client`` (a
  ``Client`` itself is accepted and converted with ``client.get_executor``),
  which runs the grid on a cluster of any size.  ``executor="serial"`` runs
  in the calling process (reference and debugging).
* **Seeds.**  The seed of a grid point is derived with
  :class:`!numpy.random.SeedSequence` from the sweep's ``seed`` and a hash of
  the point's *parameter values* (not of its position in the submission
  queue), so results do not depend on the executor, the worker count or the
  completion order, and a point keeps its seed when the grid is extended.
* **Store.**  With ``store=path`` every computed point is written at once to
  an SQLite database (standard library, write-ahead-log mode), one row per
  point in its own transaction, by the calling process only.  A process
  killed while writing loses at most the point it was writing; a reader (a
  later or a concurrent sweep, :func:`load_store`) never sees a torn row.
  A later call with the same ``store`` reads the points already there and
  does not recompute them (resume).  A row is keyed by the function's
  module and qualified name, a SHA-256 of its source
  (:func:`!inspect.getsource`) and the canonical encoding of every argument
  of the call (swept, fixed and seed), so a changed function, a different
  fixed value or another seed never reads a stale value.  This is why
  ``func`` must be a module-level function: lambdas, closures, nested
  functions, :func:`!functools.partial` objects, bound methods and callable
  instances are refused (their behaviour is not determined by a name and a
  source).  A file written by the earlier appended-pickle format is refused
  with a message (its keys lack the source hash, so its values cannot be
  attributed safely): move it aside and the sweep recomputes.
* **Failures.**  An exception raised by ``func`` at a point -- including
  ``SystemExit`` and a ``KeyboardInterrupt`` raised by the task itself -- and
  a result that cannot be pickled are recorded in ``result.errors``; the
  other points are computed and stored.  With ``raise_errors=True`` a
  :class:`SweepError` is raised at the end, *after* storing, and carries the
  full partial result as ``error.result``.  A worker process that dies is
  the executor's business: Dask reschedules the task on another worker; a
  local pool raises ``BrokenProcessPool`` for the points still pending,
  which are reported in ``result.errors`` (a resume computes them).
* **Interruption.**  A ``SIGINT`` received by the calling process (Ctrl-C)
  while the sweep runs stops it: pending tasks are cancelled and the partial
  result is returned with ``result.interrupted`` True (nothing is raised).
"""
from __future__ import annotations

import dataclasses
import enum
import functools
import hashlib
import inspect
import itertools
import json
import math
import os
import pickle
import signal
import sqlite3
import sys
import threading
import time
import types
import warnings
from collections.abc import Mapping, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from decimal import Decimal
from fractions import Fraction
from pathlib import Path

import numpy as np

# paths reads only os and the package's version (clarinet_core/_version.py): the
# worker processes, which import this module, load nothing more with it
from clarinet_core.experiments.paths import cache_root

__all__ = ["grid_points", "point_seed", "sweep", "SweepResult", "SweepError",
           "load_store", "as_executor", "cache_dir"]

#: identifies the layout of a store file (the ``meta`` table) and enters every key
STORE_FORMAT = "clarinet_core.experiments.sweep/sqlite-1"
_SQLITE_MAGIC = b"SQLite format 3\x00"


# --------------------------------------------------------------------------
# canonical encoding of parameter values
# --------------------------------------------------------------------------
def _plain(v):
    """numpy scalars -> Python scalars where exact (stable repr, picklable)."""
    if isinstance(v, np.generic):
        item = v.item()
        if type(item) in (bool, int, float, complex, str, bytes):
            return item
    return v


def _canon(v, where):
    """A JSON-able structure that identifies ``v`` exactly.

    Plain JSON scalars stand for themselves (floats by their shortest exact
    repr); everything else becomes a one-key dict whose key names its kind,
    so values of different kinds never encode alike (a list is not a tuple,
    1 is not 1.0 nor True).
    """
    v = _plain(v)
    t = type(v)
    if v is None or t in (bool, int, str):
        return v
    if t is float:
        if math.isfinite(v):
            return v
        return {"float": repr(v)}
    if t is complex:
        return {"complex": [_canon(v.real, where), _canon(v.imag, where)]}
    if t is bytes:
        return {"bytes": v.hex()}
    if t is list or t is tuple:
        return {t.__name__: [_canon(x, f"{where}[{i}]") for i, x in enumerate(v)]}
    if t is range:
        return {"range": [v.start, v.stop, v.step]}
    if isinstance(v, np.ndarray):
        if v.dtype.hasobject:
            return {"ndarray": ["object", list(v.shape),
                                [_canon(x, f"{where}[...]") for x in v.ravel()]]}
        data = np.ascontiguousarray(v).tobytes()
        return {"ndarray": [v.dtype.str, list(v.shape), hashlib.sha256(data).hexdigest()]}
    if isinstance(v, np.generic):          # long double and other inexact items
        return {"numpy": [v.dtype.str, v.tobytes().hex()]}
    if isinstance(v, Mapping):
        items = [[_canon(k, f"{where} key"), _canon(x, f"{where}[{k!r}]")]
                 for k, x in v.items()]
        items.sort(key=lambda kv: json.dumps(kv[0], sort_keys=True))
        return {"dict": items}
    if t is Decimal:
        return {"Decimal": str(v)}
    if t is Fraction:
        return {"Fraction": [v.numerator, v.denominator]}
    if isinstance(v, enum.Enum):
        return {"enum": [f"{t.__module__}.{t.__qualname__}", v.name]}
    if dataclasses.is_dataclass(v) and not isinstance(v, type):
        return {"dataclass": [f"{t.__module__}.{t.__qualname__}",
                              {f.name: _canon(getattr(v, f.name), f"{where}.{f.name}")
                               for f in dataclasses.fields(v)}]}
    mod = t.__module__.split(".")[0]
    if mod == "mpmath" and hasattr(v, "_mpf_"):
        return {"mpf": list(v._mpf_)}
    if mod == "mpmath" and hasattr(v, "_mpc_"):
        return {"mpc": [list(v._mpc_[0]), list(v._mpc_[1])]}
    if mod == "gmpy2":
        name = t.__name__
        if name == "mpz":
            return int(v)
        if name == "mpq":
            return {"Fraction": [int(v.numerator), int(v.denominator)]}
        if name == "mpfr":
            import gmpy2
            if gmpy2.is_finite(v):
                n, d = v.as_integer_ratio()
                return {"mpfr": [v.precision, int(n), int(d)]}
            return {"mpfr": [v.precision, str(v)]}
    raise TypeError(f"{where} = {_short(v)} (type {t.__name__}) has no exact, stable "
                    "encoding for the sweep's key: use numbers (int, float, numpy, "
                    "Decimal, Fraction, mpmath, gmpy2), str, bytes, None, lists, "
                    "tuples, dicts, numpy arrays or dataclasses of these")


def _short(v, n=60):
    r = repr(v)
    return r if len(r) <= n else r[:n - 3] + "..."


def _canonical_text(params, where):
    """Canonical JSON text of a dict of keyword arguments."""
    if not isinstance(params, Mapping):
        raise TypeError(f"{where} must be a dict of parameter values, "
                        f"got {type(params).__name__}")
    enc = {str(k): _canon(v, f"{where}[{k!r}]") for k, v in params.items()}
    return json.dumps(enc, sort_keys=True, separators=(",", ":"), allow_nan=True)


def _seed_text(params):
    """Text hashed into a point's seed.

    Python scalars by ``repr`` (the encoding seeds have always used, so the
    seed of a scalar grid point is unchanged); any other value by its
    canonical encoding.
    """
    out = {}
    for k, v in sorted(params.items()):
        v = _plain(v)
        if v is None or type(v) in (bool, int, float, complex, str):
            out[k] = repr(v)
        else:
            out[k] = json.dumps(_canon(v, f"params[{k!r}]"), sort_keys=True,
                                separators=(",", ":"), allow_nan=True)
    return json.dumps(out, sort_keys=True)


# --------------------------------------------------------------------------
# grid and seeds
# --------------------------------------------------------------------------
def _check_axes(axes):
    if not isinstance(axes, Mapping) or not axes:
        raise TypeError("axes must be a non-empty dict {name: sequence of values}, "
                        f"got {_short(axes)}")
    out = {}
    for name, values in axes.items():
        if not isinstance(name, str) or not name.isidentifier():
            raise TypeError(f"axes: axis name {name!r} must be a valid keyword name")
        if isinstance(values, np.ndarray):
            if values.ndim == 0:
                raise TypeError(f"axes[{name!r}] is a 0-d array: an axis is a sequence "
                                f"of values (write [{_short(values.item())}], or pass "
                                "the value in fixed)")
            vals = [np.array(row) if isinstance(row, np.ndarray) else _plain(row)
                    for row in values]
        elif isinstance(values, (str, bytes)) or not isinstance(values, Sequence):
            raise TypeError(f"axes[{name!r}] = {_short(values)}: an axis is a sequence "
                            "(list, tuple, range or array) of values; for a single "
                            f"value write [{_short(values)}], or pass it in fixed")
        else:
            vals = [_plain(v) for v in values]
        if not vals:
            raise ValueError(f"axes[{name!r}] must have at least one value")
        for j, v in enumerate(vals):                # the seed and the key encode them
            if not (v is None or type(v) in (bool, int, float, complex, str)):
                _canon(v, f"axes[{name!r}][{j}]")
        out[name] = vals
    return out


def grid_points(axes):
    """All points of the Cartesian grid, in C order (last axis fastest).

    Parameters
    ----------
    axes : dict
        ``{name: sequence of values}``.  Each axis is a sequence whose
        *items* are the values of the parameter; an item may itself be a
        sequence or an array (``{"g": [[.1, .2], [.3, .4]]}`` has two
        points), and a 2-D array axis has one value per row.

    Returns
    -------
    list of dict

    Raises
    ------
    TypeError
        If ``axes`` is not a non-empty dict of sequences with keyword names.
    ValueError
        If an axis is empty.
    """
    axes = _check_axes(axes)
    names = list(axes)
    return [dict(zip(names, combo)) for combo in itertools.product(*axes.values())]


def _check_seed(seed):
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed = {_short(seed)} must be a non-negative integer")
    return int(seed)


def point_seed(seed, params):
    """Seed of one grid point: SeedSequence(seed, spawn_key=hash(params)).

    Parameters
    ----------
    seed : int
        Seed of the sweep (non-negative).
    params : dict
        The point's parameter values (only the swept ones matter).  Python
        scalars enter by ``repr`` (numpy scalars as the equal Python
        scalar); sequences, arrays and other values by their canonical
        encoding, so a list and an array of the same numbers get different
        seeds.

    Returns
    -------
    int
        A 63-bit integer, usable as ``numpy.random.default_rng(seed)``.

    Raises
    ------
    ValueError
        If ``seed`` is not a non-negative integer.
    TypeError
        If ``params`` is not a dict, or holds a value without a stable encoding.
    """
    seed = _check_seed(seed)
    if not isinstance(params, Mapping):
        raise TypeError(f"params must be a dict of parameter values, "
                        f"got {type(params).__name__}")
    digest = hashlib.sha256(_seed_text(params).encode()).digest()
    words = tuple(int.from_bytes(digest[i:i + 4], "little") for i in range(0, 16, 4))
    ss = np.random.SeedSequence(seed, spawn_key=words)
    return int(ss.generate_state(1, np.uint64)[0] >> np.uint64(1))


# --------------------------------------------------------------------------
# identity of the swept function
# --------------------------------------------------------------------------
_FUNC_HINT = ("pass a function defined with `def` at the top level of a module "
              "(or of a notebook), and give the arguments it needs in fixed=")


def _func_identity(func):
    """``(module.qualname, sha256 of the source)`` of a module-level function.

    Raises TypeError, naming ``func``, for anything whose results are not
    determined by that name and source.
    """
    if isinstance(func, functools.partial):
        raise TypeError(f"func = {_short(func)} is a functools.partial: its key would "
                        "depend on bound objects, not on a name and a source; "
                        f"{_FUNC_HINT} (the partial's arguments)")
    if isinstance(func, types.MethodType):
        raise TypeError(f"func = {_short(func)} is a bound method (its result depends "
                        f"on the instance); {_FUNC_HINT}")
    if not isinstance(func, types.FunctionType):
        what = "not callable" if not callable(func) else (
            f"a {type(func).__name__}, not a Python function")
        raise TypeError(f"func = {_short(func)} is {what}; {_FUNC_HINT}")
    if func.__name__ == "<lambda>":
        raise TypeError(f"func = {_short(func)} is a lambda: two lambdas cannot be told "
                        f"apart by name; {_FUNC_HINT}")
    qual = func.__qualname__
    if "<locals>" in qual.split("."):
        raise TypeError(f"func = {qual} is a nested function or closure (its result "
                        f"may depend on captured variables); {_FUNC_HINT}")
    mod = sys.modules.get(func.__module__)
    obj = mod
    for part in qual.split("."):
        obj = getattr(obj, part, None)
    if obj is not func:
        raise TypeError(f"func = {func.__module__}.{qual} is not the object found "
                        "under that name in its module (redefined, renamed or created "
                        f"dynamically); {_FUNC_HINT}")
    try:
        source = inspect.getsource(func)
    except (OSError, TypeError) as exc:
        raise TypeError(f"func = {func.__module__}.{qual} has no retrievable source "
                        f"({exc}); {_FUNC_HINT}") from None
    return (f"{func.__module__}.{qual}",
            hashlib.sha256(source.encode("utf-8", "surrogatepass")).hexdigest())


def _check_signature(func, name, kwargs):
    try:
        sig = inspect.signature(func)
    except (TypeError, ValueError):                 # no signature to check
        return
    try:
        sig.bind(**kwargs)
    except TypeError as exc:
        raise TypeError(f"func = {name} cannot be called with the keyword arguments "
                        f"{sorted(kwargs)} (axes, fixed and, with pass_seed, seed): "
                        f"{exc}") from None


# --------------------------------------------------------------------------
# the store
# --------------------------------------------------------------------------
def _check_store_file(path):
    """Refuse a file that is not an SQLite database (the old appended format)."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(len(_SQLITE_MAGIC))
    except FileNotFoundError:
        return
    if head == b"" or head == _SQLITE_MAGIC:
        return
    if head[:1] == b"\x80":
        raise ValueError(
            f"store = {str(path)!r} is a sweep store of the earlier format (pickled "
            "records appended to a file).  It is not migrated: its keys do not include "
            "the function's source, so its values cannot be attributed to a function "
            "safely.  Move it aside or delete it (the sweep then recomputes), or give "
            "another store path")
    raise ValueError(f"store = {str(path)!r} exists and is not an SQLite sweep store; "
                     "give another path")


class _Store:
    """One SQLite database in WAL mode; one row per computed point."""

    def __init__(self, path, readonly=False):
        self.path = os.fspath(path)
        _check_store_file(self.path)
        if readonly:
            uri = Path(self.path).absolute().as_uri() + "?mode=ro"
            self.conn = sqlite3.connect(uri, uri=True, timeout=60.0,
                                        isolation_level=None)
        else:
            os.makedirs(os.path.dirname(os.path.abspath(self.path)), exist_ok=True)
            self.conn = sqlite3.connect(self.path, timeout=60.0, isolation_level=None)
        try:
            self._open(readonly)
        except BaseException:
            self.conn.close()
            raise

    def _open(self, readonly):
        c = self.conn
        try:
            if not readonly:
                mode = c.execute("PRAGMA journal_mode=WAL").fetchone()[0]
                if str(mode).lower() != "wal":
                    raise ValueError(f"store = {self.path!r}: SQLite refused WAL "
                                     f"mode (journal_mode = {mode}); use a local disk")
                # every commit reaches the disk before the next point is reported
                c.execute("PRAGMA synchronous=FULL")
                c.execute("BEGIN IMMEDIATE")
                tables = {r[0] for r in c.execute(
                    "SELECT name FROM sqlite_master WHERE type='table'")}
                if tables and "meta" not in tables:    # someone else's database
                    c.execute("ROLLBACK")
                    raise ValueError(f"store = {self.path!r} is an SQLite database "
                                     "but not a sweep store (it has tables "
                                     f"{sorted(tables)}); give another path")
                c.execute("CREATE TABLE IF NOT EXISTS meta "
                          "(name TEXT PRIMARY KEY, value TEXT NOT NULL)")
                c.execute("INSERT OR IGNORE INTO meta VALUES ('format', ?)",
                          (STORE_FORMAT,))
                c.execute("CREATE TABLE IF NOT EXISTS points ("
                          "key TEXT PRIMARY KEY, func TEXT NOT NULL, "
                          "source_sha256 TEXT NOT NULL, params TEXT NOT NULL, "
                          "value BLOB NOT NULL, stored_at REAL NOT NULL)")
                c.execute("COMMIT")
            row = c.execute("SELECT value FROM meta WHERE name='format'").fetchone()
        except sqlite3.DatabaseError as exc:
            if c.in_transaction:
                c.execute("ROLLBACK")
            raise ValueError(f"store = {self.path!r} cannot be used as a sweep store "
                             f"({exc})") from None
        if row is None or row[0] != STORE_FORMAT:
            raise ValueError(f"store = {self.path!r} is an SQLite database but not a "
                             f"sweep store of format {STORE_FORMAT!r} "
                             f"(found {row and row[0]!r}); give another path")

    def get(self, keys):
        """``{key: pickled value}`` of the given keys that are stored."""
        out = {}
        keys = list(keys)
        for i in range(0, len(keys), 500):
            chunk = keys[i:i + 500]
            q = ("SELECT key, value FROM points WHERE key IN "
                 f"({','.join('?' * len(chunk))})")
            out.update(self.conn.execute(q, chunk).fetchall())
        return out

    def all(self):
        return self.conn.execute("SELECT key, value FROM points").fetchall()

    def put(self, key, func, source_sha, params, blob):
        """Write one point in one transaction (rolled back if interrupted)."""
        c = self.conn
        c.execute("BEGIN IMMEDIATE")
        try:
            c.execute("INSERT OR REPLACE INTO points VALUES (?, ?, ?, ?, ?, ?)",
                      (key, func, source_sha, params, blob, time.time()))
            c.execute("COMMIT")
        except BaseException:
            if c.in_transaction:
                c.execute("ROLLBACK")
            raise

    def close(self):
        self.conn.close()


def load_store(path):
    """Values stored by :func:`sweep` in the store ``path``.

    Parameters
    ----------
    path : str or path-like
        A store file written by :func:`sweep` (``store=``).  It may be read
        while a sweep is writing it: only whole points are seen.

    Returns
    -------
    dict
        ``{key: value}`` of every stored point (empty if there is no file).
        A value that cannot be unpickled any more (its class was removed)
        is left out, with a warning.

    Raises
    ------
    TypeError
        If ``path`` is not a path.
    ValueError
        If the file exists and is not a sweep store (the earlier appended
        format included).
    """
    path = _check_store_path(path)
    if not os.path.exists(path):
        return {}
    st = _Store(path, readonly=True)
    try:
        rows = st.all()
    finally:
        st.close()
    out = {}
    for key, blob in rows:
        try:
            out[key] = pickle.loads(blob)
        except Exception as exc:                   # noqa: BLE001 (reported)
            warnings.warn(f"load_store: stored point {key[:12]} cannot be unpickled "
                          f"({type(exc).__name__}: {exc})", RuntimeWarning, stacklevel=2)
    return out


def _check_store_path(store):
    if isinstance(store, bool) or not isinstance(store, (str, os.PathLike)):
        raise TypeError(f"store = {_short(store)} must be a file path (str or "
                        "os.PathLike) or None")
    store = os.fspath(store)
    if not isinstance(store, str) or not store:
        raise ValueError(f"store = {store!r} must be a non-empty path")
    if os.path.isdir(store):
        raise ValueError(f"store = {store!r} is a directory; give a file path")
    return store


# --------------------------------------------------------------------------
# result and errors
# --------------------------------------------------------------------------
@dataclass
class SweepResult:
    """Values of a sweep over a grid.

    Attributes
    ----------
    axes : dict
        ``{name: list of values}`` of the grid.
    points : list of dict
        The grid points in C order.
    seeds : list of int
        Seed passed to ``func`` at each point.
    values : list
        ``func``'s return value at each point (None where missing).
    done : ndarray of bool
        Which points have a value (computed now or read from the store).
    errors : dict
        ``{index: exception text}`` of the points that failed.
    interrupted : bool
        True if the sweep was stopped by an interrupt (SIGINT) of the
        calling process.
    elapsed : float
        Wall time in seconds.
    keys : list of str or None
        Store key of each point (None without a store).
    computed : ndarray of bool
        Which points were computed by this call (the others were read from
        the store or are missing).
    """
    axes: dict
    points: list
    seeds: list
    values: list
    done: np.ndarray
    errors: dict = field(default_factory=dict)
    interrupted: bool = False
    elapsed: float = 0.0
    keys: list | None = None
    computed: np.ndarray | None = None

    @property
    def shape(self):
        return tuple(len(v) for v in self.axes.values())

    @property
    def complete(self):
        return bool(self.done.all())

    def array(self, key=None, fill=math.nan):
        """Values as a float array of the grid's shape.

        Parameters
        ----------
        key : str or int, optional
            If the values are dicts/sequences, the item to take.
        fill : float
            Value of the missing points.

        Returns
        -------
        ndarray of float, shape ``self.shape``

        Raises
        ------
        TypeError
            If a value (or its item ``key``) is not a real number.
        """
        out = np.full(len(self.points), fill, dtype=float)
        for i, v in enumerate(self.values):
            if self.done[i]:
                try:
                    out[i] = float(v if key is None else v[key])
                except (TypeError, ValueError, KeyError, IndexError) as exc:
                    raise TypeError(f"array(key={key!r}): the value at point "
                                    f"{self.points[i]} gives no real number "
                                    f"({type(exc).__name__}: {exc})") from None
        return out.reshape(self.shape)


class SweepError(RuntimeError):
    """Some points of a sweep failed; raised after every other point was stored.

    Attributes
    ----------
    result : SweepResult
        The whole partial result: every computed value, ``done`` and
        ``errors``.
    """

    def __init__(self, message, result):
        super().__init__(message)
        self.result = result

    def __reduce__(self):                 # travels with its result (e.g. to a client)
        return (type(self), (self.args[0], self.result))


def _describe(exc):
    text = f"{type(exc).__name__}: {exc}"
    if isinstance(exc, KeyboardInterrupt):
        text += " (raised inside the task, not an interrupt of the sweep)"
    return text


class _UserInterrupt:
    """Tell a SIGINT of this process (Ctrl-C) from a KeyboardInterrupt a task raises.

    While active (main thread only), SIGINT sets ``self.seen`` and then
    does what the previous handler did (by default: raise KeyboardInterrupt).
    """

    def __init__(self):
        self.seen = False
        self._prev = None

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            prev = signal.getsignal(signal.SIGINT)
            if callable(prev):
                self._prev = prev
                signal.signal(signal.SIGINT, self._handler)
        return self

    def _handler(self, signum, frame):
        self.seen = True
        self._prev(signum, frame)

    def __exit__(self, *exc):
        if self._prev is not None:
            signal.signal(signal.SIGINT, self._prev)
        return False


# --------------------------------------------------------------------------
# executors
# --------------------------------------------------------------------------
def as_executor(executor, max_workers=None):
    """``(executor, owned)`` from ``None`` / ``"serial"`` / an Executor / a dask Client.

    Parameters
    ----------
    executor : None, "serial", concurrent.futures.Executor or dask Client
    max_workers : int, optional
        Size of the local pool made for ``executor=None``.

    Returns
    -------
    (Executor or None, bool)
        None for serial; ``owned`` is True if the caller must shut it down.
    """
    if executor is None:
        return ProcessPoolExecutor(max_workers=max_workers), True
    if isinstance(executor, str):
        if executor == "serial":
            return None, False
        raise ValueError(f"executor = {executor!r}: use None, 'serial', a "
                         "concurrent.futures.Executor or a dask.distributed.Client")
    if isinstance(executor, Executor):
        return executor, False
    if hasattr(executor, "get_executor"):          # dask.distributed.Client
        return executor.get_executor(pure=False), False
    raise TypeError(f"executor of type {type(executor).__name__} is not a "
                    "concurrent.futures.Executor nor a dask.distributed.Client")


def _call(func, kwargs):
    return func(**kwargs)


def _check_flag(name, value):
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} = {_short(value)} must be True or False")
    return bool(value)


# --------------------------------------------------------------------------
# sweep
# --------------------------------------------------------------------------
def sweep(func, axes, fixed=None, executor=None, seed=0, pass_seed=True,
          progress=True, store=None, max_workers=None, raise_errors=True,
          desc="sweep"):
    """Evaluate ``func(**point, **fixed, seed=s)`` over a grid of parameters.

    Parameters
    ----------
    func : function
        A function defined at the top level of a module (or notebook),
        returning a picklable value.  Its module, qualified name and source
        key the stored points; lambdas, closures, nested functions,
        ``functools.partial`` objects, bound methods and other callables are
        refused (pass their bound arguments in ``fixed`` instead).
    axes : dict
        ``{name: sequence of values}``; the grid is the Cartesian product
        (C order, last axis fastest).  Each *item* of an axis is one value
        of the parameter and may itself be a sequence or array:
        ``{"gammas": [[.1, .2], [.3, .4]]}`` has two points.  A 2-D array
        axis has one value per row.  A scalar or string is not an axis.
    fixed : dict, optional
        Keyword arguments common to every point.  With a store they enter
        the key, so they must be numbers, strings, None, sequences, dicts,
        arrays or dataclasses of these.
    executor : None, "serial", concurrent.futures.Executor or dask Client
        None: a local ProcessPoolExecutor (``max_workers``), shut down at the
        end.  A given executor is not shut down.
    seed : int
        Seed of the sweep; each point gets :func:`point_seed` ``(seed, point)``.
    pass_seed : bool
        Pass ``seed=`` to ``func`` (set False for deterministic functions).
    progress : bool
        Show a tqdm bar of completed points.
    store : str or path-like, optional
        SQLite file (created if absent) to which each computed point is
        written at once, in its own transaction; points already in it (same
        function and source, same arguments) are read, not recomputed.
    max_workers : int, optional
        Size of the default local pool.
    raise_errors : bool
        If True, raise :class:`SweepError` at the end when some point
        failed -- after every other point was computed and stored -- with
        the partial result as ``error.result``.  If False, return the
        result; failures are listed in ``result.errors`` either way.
    desc : str
        Label of the progress bar.

    Returns
    -------
    SweepResult
        Every value computed or read; ``errors`` of the failed points;
        ``interrupted`` if a SIGINT stopped the sweep (then nothing is
        raised, even with failures).

    Raises
    ------
    TypeError, ValueError
        Before anything runs, for a bad argument (the message names it).
    SweepError
        With ``raise_errors=True``, after the sweep, if a point failed.
        An error of the store itself (disk full, ...) also raises it, at
        once, with the values computed so far.
    """
    fname, source_sha = _func_identity(func)
    axes = _check_axes(axes)
    if fixed is None:
        fixed = {}
    if not isinstance(fixed, Mapping):
        raise TypeError(f"fixed = {_short(fixed)} must be a dict of keyword arguments "
                        "or None")
    fixed = dict(fixed)
    for k in fixed:
        if not isinstance(k, str) or not k.isidentifier():
            raise TypeError(f"fixed: name {k!r} must be a valid keyword name")
    clash = set(fixed) & set(axes)
    if clash:
        raise ValueError(f"parameters {sorted(clash)} are both swept and fixed")
    seed = _check_seed(seed)
    pass_seed = _check_flag("pass_seed", pass_seed)
    progress = _check_flag("progress", progress)
    raise_errors = _check_flag("raise_errors", raise_errors)
    if pass_seed and "seed" in set(fixed) | set(axes):
        where = "axes" if "seed" in axes else "fixed"
        raise ValueError(f"{where} holds 'seed', which pass_seed=True also passes: "
                         "set pass_seed=False to give the seed yourself")
    if not isinstance(desc, str):
        raise TypeError(f"desc = {_short(desc)} must be a str")
    if max_workers is not None and (isinstance(max_workers, bool)
                                    or not isinstance(max_workers, (int, np.integer))
                                    or max_workers < 1):
        raise ValueError(f"max_workers = {_short(max_workers)} must be a positive "
                         "integer or None")
    if store is not None:
        store = _check_store_path(store)
    if not (executor is None or (isinstance(executor, str) and executor == "serial")
            or isinstance(executor, Executor) or hasattr(executor, "get_executor")):
        as_executor(executor)                       # raises, naming executor

    points = grid_points(axes)
    seeds = [point_seed(seed, p) for p in points]
    calls = []
    for p, s in zip(points, seeds):
        kw = {**fixed, **p}
        if pass_seed:
            kw["seed"] = s
        calls.append(kw)
    _check_signature(func, fname, calls[0])
    n = len(points)
    values = [None] * n
    done = np.zeros(n, bool)
    computed = np.zeros(n, bool)
    res = SweepResult(axes=axes, points=points, seeds=seeds, values=values, done=done,
                      computed=computed)
    t0 = time.perf_counter()

    st = None
    params_text = None
    if store is not None:
        _canonical_text(fixed, "fixed")            # refuses, naming the value
        params_text = [_canonical_text(kw, "arguments") for kw in calls]
        res.keys = [hashlib.sha256(json.dumps([STORE_FORMAT, fname, source_sha, t])
                                   .encode()).hexdigest() for t in params_text]
        st = _Store(store)
        try:
            old = st.get(res.keys)
        except BaseException:
            st.close()
            raise
        for i, k in enumerate(res.keys):
            if k in old:
                try:
                    values[i] = pickle.loads(old[k])
                except Exception as exc:           # noqa: BLE001 (recomputed)
                    warnings.warn(f"sweep: the stored value at {points[i]} cannot be "
                                  f"unpickled ({type(exc).__name__}: {exc}); "
                                  "recomputing it", RuntimeWarning, stacklevel=2)
                else:
                    done[i] = True
    todo = [i for i in range(n) if not done[i]]

    bar = None
    if progress:
        from tqdm.auto import tqdm
        bar = tqdm(total=n, initial=n - len(todo), desc=desc, leave=False)

    def record(i, value):
        # a result that cannot be pickled could not be stored nor shipped by
        # a process pool: it is an error on every executor, never "done"
        try:
            blob = pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL)
        except Exception as exc:                   # noqa: BLE001 (recorded)
            res.errors[i] = f"unpicklable result: {type(exc).__name__}: {exc}"
            return
        values[i], done[i], computed[i] = value, True, True
        if st is not None:
            st.put(res.keys[i], fname, source_sha, params_text[i], blob)
        if bar is not None:
            bar.update(1)

    ex, owned = (None, False) if not todo else as_executor(executor, max_workers)
    futures = {}
    store_error = None
    with _UserInterrupt() as user:
        try:
            if ex is None:
                for i in todo:
                    try:
                        value = func(**calls[i])
                    except BaseException as exc:   # noqa: BLE001 (recorded)
                        if isinstance(exc, KeyboardInterrupt) and user.seen:
                            raise
                        res.errors[i] = _describe(exc)
                        continue
                    record(i, value)
            else:
                for i in todo:
                    try:
                        futures[ex.submit(_call, func, calls[i])] = i
                    except Exception as exc:       # noqa: BLE001 (recorded)
                        res.errors[i] = f"not submitted: {_describe(exc)}"
                for fut in as_completed(futures):
                    i = futures[fut]
                    try:
                        value = fut.result()
                    except BaseException as exc:   # noqa: BLE001 (recorded)
                        if isinstance(exc, KeyboardInterrupt) and user.seen:
                            raise
                        res.errors[i] = _describe(exc)
                        continue
                    record(i, value)
        except KeyboardInterrupt:
            if not user.seen:
                raise
            res.interrupted = True
        except sqlite3.Error as exc:
            store_error = exc
        finally:
            stop = res.interrupted or store_error is not None
            for fut in futures:
                if not fut.done():
                    fut.cancel()
            if st is not None:
                st.close()
            if bar is not None:
                bar.close()
            if owned:
                ex.shutdown(wait=not stop, cancel_futures=True)
    res.elapsed = time.perf_counter() - t0
    if store_error is not None:
        raise SweepError(f"sweep: writing to store = {store!r} failed "
                         f"({type(store_error).__name__}: {store_error}); the "
                         f"{int(done.sum())} values so far are in this exception's "
                         ".result", res) from store_error
    if res.errors and raise_errors and not res.interrupted:
        i = min(res.errors)
        raise SweepError(f"sweep: {len(res.errors)} of {n} point(s) failed; first at "
                         f"{points[i]}: {res.errors[i]} (the {int(done.sum())} values "
                         "are in this exception's .result"
                         + (" and in the store)" if st is not None else ")"), res)
    return res


# --------------------------------------------------------------------------
# where stores go by default
# --------------------------------------------------------------------------
def cache_dir():
    """:func:`clarinet_core.experiments.paths.cache_root`: ``$CLARINET_CACHE_DIR``, else the user cache directory."""
    return cache_root()
