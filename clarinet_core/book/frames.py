"""Frames of the static explorers: each picture (and its sound or numbers)
computed in worker processes, and kept between builds.

Frames are computed in :data:`WORKERS` forked processes (so that functions
defined in a notebook work), drawn at :data:`clarinet_core.book.images.DPI` and
stored as palette PNGs (:func:`clarinet_core.book.images.frame_png`); audio as 11 025 Hz Ogg Vorbis.  They are kept in
``frames/`` of the package's cache directory (:func:`cache_dir`;
the build directory of a clone when the book is built with its Makefile), keyed by the parameters and the
source of ``clarinet_core`` (:func:`frame_key`), so that a rebuild with unchanged code
reuses them.

The HTML book fetches each picture and sound as a file of its own, when its
slider reaches it, rather than reading all of them from the page:
:func:`store_file` writes a frame's bytes under a name made of their hash into
:func:`files_dir`, from where the book build copies the files its pages name
(``book/_ext/explorer_frames.py``).
"""
from __future__ import annotations

import concurrent.futures
import html
import multiprocessing
import os

from clarinet_core.book.audio import LabelledAudio
from clarinet_core.experiments.paths import cache_root
from clarinet_core.book.figures._style import new_figure
from clarinet_core.book.images import (AUDIO_QUALITY, AUDIO_RATE, COLORS, DPI, compact_ogg,
                                       compact_png, figure_png, frame_png)

__all__ = ["WORKERS", "FrameError", "compute_frames", "cache_dir", "frame_key", "files_dir",
           "store_file"]

#: worker processes computing the frames
WORKERS = 2


class FrameError(ValueError):
    """A frame of a static explorer could not be computed: the explorer's grid
    leaves the valid domain of the figure (the message names the frame's
    parameters and the original error)."""


def _describe(fig_func, values, fixed):
    name = getattr(fig_func, "__name__", repr(fig_func))
    kw = ", ".join(f"{k} = {v!r}" for k, v in values.items())
    text = f"the frame {kw} of {name}"
    if fixed:
        text += " (fixed: " + ", ".join(f"{k} = {v!r}" for k, v in fixed.items()) + ")"
    return text


def _below(obj):
    """What ``extra`` returned, as ``("audio", (ogg, label))`` (``label`` None for an
    unlabelled ``IPython.display.Audio``), ``("html", text)`` or None."""
    if obj is None:
        return None
    data = getattr(obj, "data", None)
    if isinstance(obj, LabelledAudio):
        return ("audio", (compact_ogg(bytes(obj.data)), obj.label))
    if type(obj).__name__ == "Audio" and isinstance(data, bytes | bytearray):
        return ("audio", (compact_ogg(bytes(data)), None))
    if isinstance(obj, str):
        return ("html", f"<code>{html.escape(obj)}</code>")
    if hasattr(obj, "_repr_html_"):
        return ("html", obj._repr_html_())
    return ("html", f"<code>{html.escape(repr(obj))}</code>")


def _error_png(exc, dpi):
    fig, ax = new_figure(width=6.0, height=1.2)
    ax.axis("off")
    ax.text(0.5, 0.5, f"{type(exc).__name__}: {exc}"[:160], ha="center", va="center",
            color="#b00", wrap=True, fontsize=9)
    return figure_png(fig, dpi=dpi)


_JOB = None     # (fig_func, fixed, extra, dpi): set before the workers fork


def _frame(values):
    """One frame: ``(png, below, error)`` for the keyword values ``values``."""
    fig_func, fixed, extra, dpi = _JOB
    kw = {**fixed, **values}
    try:
        png, err = frame_png(fig_func(**kw), dpi=dpi), None
    except Exception as exc:           # an out-of-domain combination: say so in the frame
        png, err = compact_png(_error_png(exc, dpi)), f"{type(exc).__name__}: {exc}"
    below = None
    if extra is not None and err is None:
        try:
            below = _below(extra(**kw))
        except Exception as exc:
            err = f"{type(exc).__name__} below the picture: {exc}"
            below = ("html", f"<code>{html.escape(type(exc).__name__)}: "
                             f"{html.escape(str(exc))}</code>")
    return png, below, err


def compute_frames(fig_func, points, fixed=None, extra=None, dpi=DPI, workers=WORKERS,
                   cache=None, errors="raise"):
    """Frames ``[(png, below, error)]`` of ``fig_func(**fixed, **p)`` for each ``p`` of
    ``points``, in order; with ``workers > 1``, in forked worker processes.

    ``cache``: a directory of frames computed by earlier builds (:func:`frame_key`),
    by default :func:`cache_dir`; ``False`` for none.

    ``errors``: ``"raise"`` (the default, the book build): a frame whose picture
    (or ``extra``) raises is a :class:`FrameError` naming its parameters, after
    every frame was tried (the valid ones are kept in the cache); ``"picture"``:
    such a frame is a picture of the error message, and its ``error`` the message.
    """
    if errors not in ("raise", "picture"):
        raise ValueError(f"errors = {errors!r}: 'raise' or 'picture'")
    global _JOB
    cache = cache_dir() if cache is None else cache
    keys = [frame_key(fig_func, {**(fixed or {}), **p}, extra, dpi) for p in points] \
        if cache else [None] * len(points)
    frames = [_cache_get(cache, k) if cache else None for k in keys]
    todo = [i for i, f in enumerate(frames) if f is None]
    _JOB = (fig_func, dict(fixed or {}), extra, dpi)
    try:
        if workers <= 1 or len(todo) < 2 or "fork" not in multiprocessing.get_all_start_methods():
            for i in todo:
                frames[i] = _frame(points[i])
        else:
            ctx = multiprocessing.get_context("fork")
            with concurrent.futures.ProcessPoolExecutor(max_workers=workers,
                                                        mp_context=ctx) as ex:
                # the costliest first (smallest ε, largest γ_M: the longest ramps)
                order = sorted(todo, key=lambda i: _cost_key(points[i]))
                futures = {i: ex.submit(_frame, points[i]) for i in order}
                for i in todo:
                    frames[i] = futures[i].result()
    finally:
        _JOB = None
    if cache:
        for i in todo:
            if frames[i][2] is None:
                _cache_put(cache, keys[i], frames[i])
    failed = [i for i, f in enumerate(frames) if f[2] is not None]
    if failed and errors == "raise":
        i = failed[0]
        more = f" ({len(failed) - 1} more frames failed)" if len(failed) > 1 else ""
        raise FrameError(f"{_describe(fig_func, points[i], dict(fixed or {}))} cannot be "
                         f"drawn: {frames[i][2]}{more}")
    return frames


def cache_dir():
    """``frames/`` under :func:`clarinet_core.experiments.paths.cache_root` (in the
    build directory of a clone when the book is built with its Makefile, which
    ``make clean`` empties): frames of an earlier build,
    keyed by :func:`frame_key`."""
    return os.path.join(cache_root(), "frames")


def files_dir():
    """``explorer-files/`` under :func:`clarinet_core.experiments.paths.cache_root`:
    the pictures and sounds of the static explorers as files (:func:`store_file`),
    which the book build copies into the book."""
    return os.path.join(cache_root(), "explorer-files")


def store_file(data, suffix, directory=None):
    """Write ``data`` (bytes) as a file named by its SHA-256 and ``suffix``
    (``".png"``, ``".ogg"``) into ``directory`` (default :func:`files_dir`) and
    return the name.  Equal frames share one file, and a name never stands for
    other bytes, so that a browser may keep a fetched frame for good."""
    import hashlib
    import re

    if not re.fullmatch(r"\.[a-z0-9]{1,5}", suffix):
        raise ValueError(f"suffix = {suffix!r}: a dot and up to 5 letters or digits")
    directory = files_dir() if directory is None else directory
    name = hashlib.sha256(data).hexdigest()[:32] + suffix
    path = os.path.join(directory, name)
    if not os.path.isfile(path):
        os.makedirs(directory, exist_ok=True)
        tmp = f"{path}.{os.getpid()}.tmp"
        with open(tmp, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    return name


_SOURCE_HASH = None


def _source_hash():
    """SHA-256 of every source file of clarinet_core (any change: new frames)."""
    global _SOURCE_HASH
    if _SOURCE_HASH is None:
        import hashlib
        h = hashlib.sha256()
        pkg = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))   # clarinet_core/
        for dirpath, dirnames, filenames in sorted(os.walk(pkg)):
            dirnames.sort()
            for f in sorted(filenames):
                if f.endswith(".py"):
                    with open(os.path.join(dirpath, f), "rb") as fh:
                        h.update(f.encode() + b"\0" + fh.read())
        _SOURCE_HASH = h.hexdigest()
    return _SOURCE_HASH


def _code_id(f):
    """What defines a function: its name, code, constants and closure values."""
    if f is None:
        return None
    code = getattr(f, "__code__", None)
    if code is None:
        return repr(f)
    cells = tuple(repr(c.cell_contents) for c in (f.__closure__ or ()))
    return (getattr(f, "__module__", None), getattr(f, "__qualname__", None),
            code.co_code, repr(code.co_consts), code.co_names, cells)


def frame_key(fig_func, kwargs, extra=None, dpi=DPI):
    """Cache key of one frame: figure function, parameters, ``extra``, the look
    (dpi, palette, audio rate and quality) and the source of clarinet_core."""
    import hashlib
    ident = (getattr(fig_func, "__name__", None), _code_id(getattr(fig_func, "data", None)),
             _code_id(getattr(fig_func, "plot", fig_func)),
             sorted((k, repr(v)) for k, v in kwargs.items()), _code_id(extra), dpi, COLORS,
             AUDIO_RATE, AUDIO_QUALITY, _source_hash())
    return hashlib.sha256(repr(ident).encode()).hexdigest()


def _cache_get(cache, key):
    import pickle
    try:
        with open(os.path.join(cache, key[:2], key + ".pkl"), "rb") as f:
            return pickle.load(f)
    except (OSError, EOFError, pickle.UnpicklingError):
        return None


def _cache_put(cache, key, frame):
    import pickle
    d = os.path.join(cache, key[:2])
    os.makedirs(d, exist_ok=True)
    tmp = os.path.join(d, f"{key}.{os.getpid()}.tmp")
    with open(tmp, "wb") as f:
        pickle.dump(frame, f)
    os.replace(tmp, os.path.join(d, key + ".pkl"))


def _cost_key(p):
    eps = p.get("eps")
    g = p.get("gamma_M", 0.5)
    return -(float(g) / float(eps)) if isinstance(eps, int | float) and eps > 0 else 0.0
