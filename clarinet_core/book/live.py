"""Explorers in the static HTML book: sliders over precomputed pictures.

An explorer (:func:`clarinet_core.book.explorer.explorer`) runs in one of two modes,
chosen by :func:`static_mode`:

* **live** (JupyterLab, nbval, ``make notebooks``): continuous sliders, each
  move recomputes the figure in the kernel;
* **static** (the HTML book: ``make html`` exports
  ``CLARINET_STATIC_EXPLORERS=1``): the figure is computed at build time over
  a grid of slider values (:func:`clarinet_core.book.grids.slider_grid`), and the page links the
  sliders to the pictures in the browser, with no kernel and no network.

The static mechanism uses only widgets that the offline
``@jupyter-widgets/html-manager`` renders: each slider becomes a
``SelectionSlider`` over the grid values whose ``index`` is ``jslink``-ed to
the ``selected_index`` of a ``Stack`` of pictures; a second slider indexes
one ``Stack`` per value of the first (nested stacks, every inner stack linked
to the second slider).  Each picture is an ``Image`` with the CSS classes
``cc-frame`` and :func:`clarinet_core.book.grids.frame_class` (naming its parameter values), so that a
test can check the visible picture is the right one.  Audio players and
numbers shown below a picture (the explorer's ``extra``) are precomputed with
each picture and follow the sliders too.

Pictures and sounds are files of the book (``Image`` and ``Audio`` of format
``"url"``, read from ``_static/explorer-files/`` of the built book, see
:func:`files_url`), not bytes in the page: the ``Stack`` renders only its
selected child, so a browser fetches the frame the sliders show and no other,
and the page (whose widget state sits in its head) stays small and paints at
once.

The frames are computed by :mod:`clarinet_core.book.frames` (worker processes, a
cache between builds) and encoded by :mod:`clarinet_core.book.images`.  Nothing of
this is written into the committed notebooks: the static mode runs only in
the book build.  Which sliders are precomputed is
:data:`clarinet_core.book.grids.STATIC_GRIDS` (by figure function name), or the
``vary`` argument of the explorer; the other sliders are frozen at their
value, and shown as text.

The live mode's picture is :class:`LiveFigure`: the data computed apart from
the drawing and kept per parameter set, redrawn into the kept figure.
"""
from __future__ import annotations

import html
import itertools
import math
import os
import threading
import time

import numpy as np

from clarinet_core.book.audio import player_html
from clarinet_core.book.frames import WORKERS, compute_frames, store_file
from clarinet_core.book.grids import (_css_token, frame_class, grid_spec, slider_grid,
                                      value_label)
from clarinet_core.book.images import DPI, LIVE_DPI, _cache_texts, css_width, fast_png

__all__ = ["ENV_VAR", "FILES_URL_DIR", "REGISTRY", "static_mode", "caption_widget",
           "mode_line", "promise_line", "files_url", "static_explorer", "LiveFigure",
           "neighbours", "SYMBOLS", "background_plan", "draw_with_background", "BACKGROUNDS"]

#: environment variable that selects the static mode (set by ``make html``)
ENV_VAR = "CLARINET_STATIC_EXPLORERS"


def static_mode(environ=None) -> bool:
    """True when the explorers must be precomputed (the HTML book build).

    ``CLARINET_STATIC_EXPLORERS`` set to anything but ``""``, ``"0"``,
    ``"false"`` or ``"no"`` (case-insensitive) selects the static mode.
    """
    env = os.environ if environ is None else environ
    return env.get(ENV_VAR, "").strip().lower() not in ("", "0", "false", "no")


#: folder of the built book's ``_static/`` holding the explorers' pictures and
#: sounds (``book/_ext/explorer_frames.py`` copies them there)
FILES_URL_DIR = "explorer-files"

#: files that mark the root folder of the book (beside ``_static/`` once built)
_BOOK_ROOT_FILES = ("_config.yml", "_toc.yml")


def files_url(name, start=None):
    """URL of the frame file ``name`` (:func:`clarinet_core.book.frames.store_file`)
    as read by the page of the notebook run in the folder ``start`` (default: the
    current one, where Jupyter Book and nbval run a notebook).

    A page's URL is relative, so that the book also works from a folder or
    under any address: a chapter ``book/08_example_below.ipynb`` becomes
    ``book/08_example_below.html``, one folder below ``_static/``, hence
    ``../_static/explorer-files/<name>`` -- one ``../`` for each folder between
    the book's root (the folder of ``_config.yml`` and ``_toc.yml``) and the
    notebook; ``_static/explorer-files/<name>`` when no book root is found.
    The book build checks every such URL against its page.
    """
    here = os.path.abspath(start or os.getcwd())
    depth, d = 0, here
    while not all(os.path.isfile(os.path.join(d, f)) for f in _BOOK_ROOT_FILES):
        parent = os.path.dirname(d)
        if parent == d:
            depth = 0
            break
        d, depth = parent, depth + 1
    return "../" * depth + f"_static/{FILES_URL_DIR}/{name}"


# --------------------------------------------------------------------------
# the static explorer
# --------------------------------------------------------------------------
def _fmt_fixed(v):
    return f"{v:.4g}" if isinstance(v, float) else str(v)


#: how a reader reads the keywords of the figure functions (fixed parameters;
#: a slider is named by its description)
SYMBOLS = {"zeta": "ζ", "zetas": "ζ", "eps": "ε", "gamma": "γ", "gamma_M": "γ<sub>M</sub>",
           "gamma0": "γ₀", "x0": "x₀", "sigma": "σ", "lam": "λ", "digits": "digits",
           "tau": "τ", "n_runs": "runs", "order": "terms", "n_lam": "points in λ"}


def _symbol(key, slider=None):
    desc = getattr(slider, "description", "") if slider is not None else ""
    if desc:
        desc = html.escape(desc)
        return desc.replace("γ_M", "γ<sub>M</sub>")
    return SYMBOLS.get(key, html.escape(key))


def _label(v):
    if isinstance(v, bool):
        return "on" if v else "off"
    if isinstance(v, int | float | str):
        return html.escape(value_label(v) if not isinstance(v, str) else v)
    return html.escape(repr(v))


def _slider_values(slider):
    """What a live slider can take: ``("range", lo, hi)`` or ``("options", [...])``."""
    import ipywidgets as widgets
    if isinstance(slider, widgets.Checkbox):
        return ("options", [False, True])
    if hasattr(slider, "options"):
        return ("options", [o[1] if isinstance(o, tuple) else o for o in slider.options])
    if isinstance(slider, widgets.FloatLogSlider):
        lo, hi = slider.base ** slider.min, slider.base ** slider.max
        return ("range", float(f"{lo:.3g}"), float(f"{hi:.3g}"))
    return ("range", slider.min, slider.max)


def promise_line(sliders, grids=None, fixed=None):
    """The explorer's line saying what moves and over which values, and what is
    fixed (HTML), e.g. ``Moves: ε over 8 values (5e-4, 0.001, …, 0.1); fixed:
    ζ = 0.5, σ = 1e-40``.

    ``grids``: ``{keyword: values}`` of the precomputed sliders (the static
    book; the other sliders are fixed at their value); ``None``: every slider
    moves over its range (live mode).  ``fixed``: the explorer's fixed keyword
    arguments.
    """
    moving, frozen = [], []
    for k, s in sliders.items():
        sym = _symbol(k, s)
        if grids is not None and k not in grids:
            frozen.append(f"{sym} = {_label(s.value)}")
            continue
        if grids is not None:
            vals = list(grids[k])
            moving.append(f"{sym} over {len(vals)} values ("
                          + ", ".join(_label(v) for v in vals) + ")")
            continue
        kind, *rest = _slider_values(s)
        if kind == "options":
            moving.append(f"{sym} over " + ", ".join(_label(v) for v in rest[0]))
        else:
            moving.append(f"{sym} from {_label(rest[0])} to {_label(rest[1])}")
    for k, v in (fixed or {}).items():
        frozen.append(f"{SYMBOLS.get(k, html.escape(k))} = {_label(v)}")
    text = "Moves: " + "; ".join(moving) if moving else "Nothing moves"
    if frozen:
        text += ". Fixed: " + ", ".join(frozen)
    return text + "."


def caption_widget(caption, promise=None):
    """The explorer's caption (what it shows, what to try), class ``explorer-caption``,
    followed by its :func:`promise_line` (class ``cc-moves``) when given."""
    import ipywidgets as widgets
    text = str(caption)
    if promise:
        text += f"<br><small class='cc-moves'>{promise}</small>"
    head = widgets.HTML(value=text)
    head.add_class("explorer-caption")
    return head


def mode_line(descriptions, counts, frozen=()):
    """The explorer's mode line, e.g. ``precomputed: 9 values of ε; run this page in
    JupyterLab for continuous sliders`` (``frozen``: ``(description, value)`` pairs)."""
    grid = " × ".join(f"{n} values of {d}" for d, n in zip(descriptions, counts))
    text = f"precomputed: {grid}"
    if frozen:
        text += "; fixed here: " + ", ".join(f"{d} = {_fmt_fixed(v)}" for d, v in frozen)
    return text + "; run this page in JupyterLab for continuous sliders"


#: the static explorers built in this process (figure name, caption, promise
#: line, grids, frozen sliders, fixed arguments), in order
REGISTRY = []


def static_explorer(fig_func, sliders, fixed=None, extra=None, vary=None, dpi=DPI,
                    workers=WORKERS, cache=None, caption=None, files=None):
    """The explorer of the static HTML book (see the module docstring).

    Every frame must be valid: a frame that cannot be drawn raises
    :class:`clarinet_core.book.frames.FrameError` naming its parameters (the
    grid left the figure's domain), so that the book build fails.  The caption
    is followed by :func:`promise_line` of the grids; each explorer built is
    recorded in :data:`REGISTRY`.

    Parameters
    ----------
    fig_func, sliders, fixed, extra
        As for :func:`clarinet_core.book.explorer.explorer`.
    vary : dict or sequence, optional
        Sliders to precompute (:func:`grid_spec`).
    caption : str, optional
        Shown first, as in the live explorer (class ``explorer-caption``).
    files : str, optional
        Folder the pictures and sounds are written to, by default
        :func:`clarinet_core.book.frames.files_dir` (where the book build finds them).

    Returns
    -------
    ipywidgets.VBox
        Classes ``cc-explorer cc-static-explorer``; its sliders are
        ``SelectionSlider`` s (classes ``cc-static-slider`` and ``cc-slider-<keyword>``);
        pictures are ``Image`` s of format ``"url"`` (:func:`files_url`) and of
        classes ``cc-frame`` and :func:`frame_class`; sounds are Ogg Vorbis files
        too, played by an ``Audio`` of format ``"url"`` or, for a
        :class:`clarinet_core.book.audio.LabelledAudio`, by its labelled player
        (:func:`clarinet_core.book.audio.player_html`).
    """
    import ipywidgets as widgets

    fixed = dict(fixed or {})
    spec = grid_spec(fig_func, sliders, vary)
    names = list(spec)
    grids = [slider_grid(sliders[k], spec[k]) for k in names]
    frozen = {k: s.value for k, s in sliders.items() if k not in spec}
    combos = list(itertools.product(*[range(len(g[0])) for g in grids]))
    points = [{**frozen, **{k: grids[j][0][i] for j, (k, i) in enumerate(zip(names, c))}}
              for c in combos]
    frames = compute_frames(fig_func, points, fixed=fixed, extra=extra, dpi=dpi,
                            workers=workers, cache=cache, errors="raise")
    promise = promise_line(sliders, {k: g[0] for k, g in zip(names, grids)}, fixed)
    REGISTRY.append(dict(figure=getattr(fig_func, "__name__", repr(fig_func)),
                         caption=caption, promise=promise,
                         grids={k: list(g[0]) for k, g in zip(names, grids)},
                         frozen=dict(frozen), fixed=dict(fixed)))

    def url(data, suffix):
        return files_url(store_file(data, suffix, files)).encode()

    def frame_widget(c, f):
        png, below, err = f
        img = widgets.Image(value=url(png, ".png"), format="url",
                            width=str(css_width(png, dpi)))
        img.add_class("cc-frame")
        img.add_class(frame_class(names, [grids[j][1][i] for j, i in enumerate(c)]))
        if err:
            img.add_class("cc-frame-error")
        parts = [img]
        if below is not None:
            kind, payload = below
            if kind == "audio":
                ogg, label = payload
                src = url(ogg, ".ogg")
                if label is None:
                    parts.append(widgets.Audio(value=src, format="url", autoplay=False,
                                               loop=False, controls=True))
                else:                   # a labelled player (caption, aria-label)
                    parts.append(widgets.HTML(value=player_html(label, src.decode())))
            else:
                parts.append(widgets.HTML(value=payload))
        return img if len(parts) == 1 else widgets.VBox(parts)

    by_combo = dict(zip(combos, frames))
    new_sliders = []
    for k, (vals, labels) in zip(names, grids):
        s = sliders[k]
        ns = widgets.SelectionSlider(options=labels, value=labels[vals.index(s.value)],
                                     description=s.description, continuous_update=True,
                                     style={"description_width": "initial"})
        ns.add_class("cc-static-slider")
        ns.add_class(f"cc-slider-{_css_token(k)}")
        new_sliders.append(ns)

    def stack(prefix):
        j = len(prefix)
        if j == len(names) - 1:
            children = [frame_widget(prefix + (i,), by_combo[prefix + (i,)])
                        for i in range(len(grids[j][0]))]
        else:
            children = [stack(prefix + (i,)) for i in range(len(grids[j][0]))]
        st = widgets.Stack(children=children, selected_index=new_sliders[j].index)
        links.append(widgets.jslink((new_sliders[j], "index"), (st, "selected_index")))
        return st

    links = []
    pictures = stack(())
    descs = [sliders[k].description for k in names]
    line = mode_line(descs, [len(g[0]) for g in grids],
                     [(sliders[k].description, v) for k, v in frozen.items()])
    mode = widgets.HTML(value=f"<small class='cc-mode'>{html.escape(line)}</small>")
    parts = [widgets.HBox(new_sliders), mode, pictures]
    if caption:
        parts.insert(0, caption_widget(caption, promise))
    box = widgets.VBox(parts)
    box.add_class("cc-explorer")
    box.add_class("cc-static-explorer")
    box.links = links                    # the browser-side links (kept for tests)
    for s in sliders.values():          # the live sliders are not shown: no stray state
        s.close()
    return box


# --------------------------------------------------------------------------
# the live mode: a kept figure, cached data, a fast PNG (so that a slider
# in JupyterLab answers within the benchmark's budget)
# --------------------------------------------------------------------------


def _slider_steps(slider):
    """The values one step below and above a slider's value, within its range
    (the nearer options of a selection; ``± step`` of a linear slider; ``×/÷
    base^step`` of a logarithmic one)."""
    v = slider.value
    if hasattr(slider, "_options_values"):            # SelectionSlider, Dropdown
        opts, i = list(slider._options_values), slider.index
        return [opts[j] for j in (i - 1, i + 1) if i is not None and 0 <= j < len(opts)]
    step = getattr(slider, "step", None)
    if not step or isinstance(v, bool):
        return []
    # the browser's slider moves on the grid min + k·step (of the exponent for
    # a logarithmic slider), whatever the starting value
    log = type(slider).__name__ == "FloatLogSlider"
    x = math.log(v, slider.base) if log else v
    k = round((x - slider.min) / step)
    out = []
    for j in (k - 1, k + 1):
        y = slider.min + j * step
        if slider.min - 1e-9 * step <= y <= slider.max + 1e-9 * step:
            out.append(slider.base ** y if log else y)
    if isinstance(v, int):
        return [int(round(y)) for y in out]
    return [float(f"{y:.12g}") for y in out]


def _slider_coordinate(slider, value):
    """Where ``value`` sits on ``slider``, in slider steps (the index of an
    option; the exponent over the step of a logarithmic slider)."""
    if hasattr(slider, "_options_values"):
        opts = list(slider._options_values)
        return float(opts.index(value)) if value in opts else math.inf
    step = getattr(slider, "step", None) or 1
    if type(slider).__name__ == "FloatLogSlider":
        return math.log(value, slider.base) / step if value > 0 else math.inf
    return value / step


def neighbours(sliders, values, moved=None):
    """Parameter sets one slider step away from ``values`` (``{keyword: value}``,
    the explorer's current values with its fixed ones), for
    :meth:`LiveFigure.prefetch`; the slider ``moved`` last comes first, its
    value further in the same direction first.

    Parameters
    ----------
    sliders : dict
        ``{keyword: ipywidgets slider}`` of the explorer.
    values : dict
        The full keyword arguments of the shown picture.
    moved : tuple, optional
        ``(keyword, old value)`` of the last move.

    Returns
    -------
    list of dict
    """
    order = list(sliders)
    if moved is not None and moved[0] in sliders:
        order.remove(moved[0])
        order.insert(0, moved[0])
    out = []
    for k in order:
        steps = _slider_steps(sliders[k])
        if moved is not None and k == moved[0] and len(steps) == 2:
            try:
                if moved[1] < values[k]:              # moving up: the upper one first
                    steps = steps[::-1]
            except TypeError:                         # options that do not compare
                pass
        out.extend({**values, k: v} for v in steps)
    return out


def _clear_axes(ax):
    """Empty ``ax`` for a redraw, keeping its Axis objects (``cla`` rebuilds every
    tick; this is about a third faster): the plotted artists, legend, titles and
    labels are removed, the data limits, autoscaling, linear scales, the
    axes' direction (an ``invert_xaxis`` would otherwise undo itself at every
    other update), the colour cycle (a curve of default colour would take
    the next colour at each update) and the grid reset.  Other tick
    parameters (``tick_params``) are kept: a figure that sets them must set
    them at every drawing."""
    import matplotlib
    from matplotlib.transforms import Bbox

    for art in (list(ax.lines) + list(ax.collections) + list(ax.patches) + list(ax.texts)
                + list(ax.images) + list(ax.artists) + list(ax.tables)):
        art.remove()
    if ax.legend_ is not None:
        ax.legend_.remove()
    for t in (ax.title, ax._left_title, ax._right_title):
        t.set_text("")
    ax.dataLim.set_points(Bbox.null().get_points())
    ax.ignore_existing_data_limits = True
    ax.set_autoscale_on(True)
    ax.set_xscale("linear")
    ax.set_yscale("linear")
    ax.xaxis.set_inverted(False)
    ax.yaxis.set_inverted(False)
    ax.set_prop_cycle(None)
    if not matplotlib.rcParams["axes.grid"]:
        ax.grid(False)
    ax.xaxis.set_label_text("")
    ax.yaxis.set_label_text("")


# --------------------------------------------------------------------------
# the kept background of a live picture: what a slider step leaves unchanged
# (axes frames, ticks, tick labels, axis labels, grids) rendered once
# --------------------------------------------------------------------------
#: the transforms a line of the background may be drawn in, by name: a line
#: in any other transform is redrawn each frame (a transform made anew has no
#: lasting identity to compare)
def _known_transforms(ax):
    return {"data": ax.transData, "axes": ax.transAxes,
            "xaxis": ax.get_xaxis_transform(which="grid"),
            "yaxis": ax.get_yaxis_transform(which="grid")}


def _simple_vars(obj):
    """The plain attributes of ``obj`` (the parameters of a scale's transform:
    base, linthresh, ...), without matplotlib's cache-invalidation state."""
    return tuple(sorted((k, v) for k, v in vars(obj).items()
                        if type(v) in (bool, int, float, str) and not k.startswith("_invalid")))


def _text_signature(t):
    return (t.get_text(), t.get_visible(), repr(t.get_color()), hash(t.get_fontproperties()),
            t.get_rotation(), t.get_horizontalalignment(), t.get_verticalalignment(),
            t.get_alpha())


def _axis_signature(axis):
    """Everything an Axis draws depends on, as a comparable value: scale, view
    interval, tick locations and their labels (from its locators and
    formatters, as its draw computes them), axis label, tick parameters."""
    if not axis.get_visible():
        return ("hidden",)
    major = axis.get_majorticklocs()
    # the minor ticks are those of the minor locator not on a major one: none
    # when the locator gives none (get_minorticklocs would run the major again)
    minor = np.asarray(axis.get_minor_locator()())
    if minor.size:
        minor = axis.get_minorticklocs()
    fmt = axis.get_major_formatter()
    labels = tuple(fmt.format_ticks(major))
    offset = fmt.get_offset()
    minor_labels = tuple(axis.get_minor_formatter().format_ticks(minor))
    return (type(axis).__name__, axis.get_scale(), _simple_vars(axis.get_transform()),
            tuple(axis.get_view_interval()), np.asarray(major, float).tobytes(), labels,
            offset, np.asarray(minor, float).tobytes(), minor_labels,
            _text_signature(axis.label), axis.get_label_position(), axis.labelpad,
            _text_signature(axis.offsetText)[1:], axis.zorder,
            repr(sorted(axis._major_tick_kw.items())), repr(sorted(axis._minor_tick_kw.items())))


def _line_signature(line, transforms):
    """A plain line's drawing as a comparable value, or None when it is not one
    the background may hold (another class, a transform of its own, effects)."""
    from matplotlib.lines import Line2D

    if type(line) is not Line2D or line.get_path_effects() or line.get_clip_path() is not None:
        return None
    names = [k for k, t in transforms.items() if line.get_transform() is t]
    if not names:
        return None
    return (names[0], np.asarray(line.get_xydata(), float).tobytes(), repr(line.get_color()),
            line.get_linewidth(), line.get_linestyle(), line.get_drawstyle(),
            repr(line.get_marker()), line.get_markersize(), repr(line.get_markeredgecolor()),
            repr(line.get_markerfacecolor()), line.get_markeredgewidth(), line.get_alpha(),
            line.get_zorder(), line.get_visible(), line.get_clip_on(), line.get_antialiased(),
            repr(line._dash_pattern), line.get_solid_capstyle(), line.get_dash_capstyle(),
            line.get_solid_joinstyle(), line.get_dash_joinstyle(), line.get_snap(),
            line.get_sketch_params(), repr(line.get_markevery()), line.get_fillstyle())


def _draw_order(ax):
    """The artists of ``ax`` in the order its draw paints them (matplotlib's
    ``Axes.draw``: children by zorder, the patch first when the frame is on)."""
    from operator import attrgetter

    artists = ax.get_children()
    artists.remove(ax.patch)
    if not (ax.axison and ax._frameon):
        for spine in ax.spines.values():
            artists.remove(spine)
    if not ax.axison:
        for axis in ax._axis_map.values():
            artists.remove(axis)
    return sorted((a for a in artists if not a.get_animated()), key=attrgetter("zorder"))


def background_plan(fig):
    """What of ``fig`` a kept background can hold, and the key it is valid for.

    For each Axes, the background holds the start of its drawing order up to its
    last Axis (x and y axes: ticks, tick labels, grid, axis label), with the
    Axes patch and any plain line drawn before them (zorder below the axes';
    e.g. a grey line at zero): the artists before the first one that is not
    such an artist.  Redrawing only the rest onto that background paints the
    same pixels as a full draw when the Axes do not overlap (each Axes' later
    artists do not cover another's background).  The key is what those
    artists' pixels depend on: figure size and resolution, each Axes' place
    and frame, each Axis' ``_axis_signature``, each line's data and style.

    Returns
    -------
    (key, held) or None
        ``held``: the artists painted into the background (the patches included);
        None when the figure has a layout engine, Axes that overlap, child or
        inset Axes, a fixed aspect, rasterised layers, or figure-level artists
        below the Axes, so that it is drawn in full every time.
    """
    from matplotlib.axis import Axis
    from matplotlib.figure import SubFigure

    if fig.get_layout_engine() is not None or not fig.get_visible():
        return None
    axes = fig.axes
    for i, ax in enumerate(axes):
        if (ax.child_axes or ax.get_axes_locator() is not None or ax.get_aspect() != "auto"
                or ax._rasterization_zorder is not None or not ax.get_visible()):
            return None
        if any(ax.bbox.overlaps(other.bbox) for other in axes[i + 1:]):
            return None
    lowest = min((ax.zorder for ax in axes), default=0)
    if any(a.zorder <= lowest or isinstance(a, SubFigure) for a in fig.get_children()
           if a is not fig.patch and a not in axes):
        return None
    key = [tuple(fig.bbox.bounds), fig.dpi, repr(fig.patch.get_facecolor()),
           fig.patch.get_visible()]
    held = [fig.patch]
    for ax in axes:
        frame = ax.axison and ax._frameon
        key.append(("axes", tuple(ax.bbox.bounds), frame, ax.patch.get_visible(),
                    repr(ax.patch.get_facecolor()), repr(ax.patch.get_edgecolor()),
                    ax.patch.get_linewidth()))
        run, sigs, last_axis = [ax.patch] if frame else [], [], 0
        transforms = _known_transforms(ax)
        order = _draw_order(ax)
        # nothing after the last Axis is held: no signature of the curves drawn
        # above it (their data can be large)
        n = max((i + 1 for i, a in enumerate(order) if isinstance(a, Axis)), default=0)
        for a in order[:n]:
            sig = _axis_signature(a) if isinstance(a, Axis) else _line_signature(a, transforms)
            if sig is None:
                break
            run.append(a)
            sigs.append(sig)
            if isinstance(a, Axis):
                last_axis = len(sigs)
        n_patch = len(run) - len(sigs)
        held.extend(run[:n_patch + last_axis])
        key.append(tuple(sigs[:last_axis]))
    return tuple(key), held


class _Flags:
    """Set ``animated`` (skipped by matplotlib's draw, as for blitting) or
    ``visible`` on artists for the duration of a ``with`` block."""

    def __init__(self, animated=(), hidden=()):
        self.animated, self.hidden = list(animated), list(hidden)

    def __enter__(self):
        self._saved = ([(a, a.get_animated()) for a in self.animated],
                       [(a, a.get_visible()) for a in self.hidden])
        for a in self.animated:
            a._animated = True
        for a in self.hidden:
            a._visible = False
        return self

    def __exit__(self, *exc):
        anim, vis = self._saved
        for a, v in anim:
            a._animated = v
        for a, v in vis:
            a._visible = v
        return False


def _all_artists(fig):
    out = [a for a in fig.get_children() if a is not fig.patch and a not in fig.axes]
    for ax in fig.axes:
        out.extend(a for a in ax.get_children() if a is not ax.patch)
    return out


class _KeptTightbbox:
    """The Axis of the background answer ``get_tightbbox`` from the first answer
    since the background was drawn: the title placement of ``Axes.draw`` asks
    the y axis for it at every drawing (to place its offset text, unchanged
    while the axis is in the background), which would lay out every tick
    again."""

    def __init__(self, axes_list):
        self.axes_list, self.answers = list(axes_list), {}

    def __enter__(self):
        for axis in self.axes_list:
            real = axis.get_tightbbox

            def kept(renderer=None, *, for_layout_only=False, _axis=axis, _real=real):
                key = (id(_axis), for_layout_only)
                if key not in self.answers:
                    self.answers[key] = _real(renderer, for_layout_only=for_layout_only)
                return self.answers[key]

            axis.get_tightbbox = kept
        return self

    def __exit__(self, *exc):
        for axis in self.axes_list:
            axis.__dict__.pop("get_tightbbox", None)
        return False


#: backgrounds kept per figure (a slider moved back and forth between values
#: whose axes differ finds each of them); one is a copy of the canvas
BACKGROUNDS = 8


def draw_with_background(fig, kept=None):
    """Draw ``fig`` on its Agg canvas reusing a kept background when it is valid.

    ``kept`` is what the previous call returned for this figure (or None): the
    last :data:`BACKGROUNDS` backgrounds drawn, by :func:`background_plan` key.
    When the figure's key is one of them, that background is copied into the
    canvas and only the other artists are drawn over it, in matplotlib's
    order; otherwise the background is drawn first (and kept), then the rest.
    The canvas then holds the same pixels as ``fig.canvas.draw()``.

    Returns
    -------
    (kept, reused)
        The backgrounds to pass next time (None when the figure cannot keep
        one), and whether a kept one was used.
    """
    import collections

    from matplotlib.axis import Axis
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = fig.canvas if isinstance(fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)
    plan = background_plan(fig)
    if plan is None:
        canvas.draw()
        return None, False
    key, held = plan
    held_ids = {id(a) for a in held}
    rest = [a for a in _all_artists(fig) if id(a) not in held_ids]
    patches = [a for a in held if a is fig.patch or any(a is ax.patch for ax in fig.axes)]
    axes_held = [a for a in held if a not in patches]
    kept = collections.OrderedDict() if kept is None else kept
    reused = key in kept
    renderer = canvas.get_renderer()
    _cache_texts(renderer)
    if not reused:
        # the background alone: the held artists in their order (the title
        # placement runs in both passes: one tight bbox of each axis for both)
        renderer.clear()
        tight = _KeptTightbbox(a for a in axes_held if isinstance(a, Axis))
        with _Flags(animated=rest), tight:
            fig.draw(renderer)
        kept[key] = (canvas.copy_from_bbox(fig.bbox), tight)
        while len(kept) > BACKGROUNDS:
            kept.popitem(last=False)
    else:
        kept.move_to_end(key)
        canvas.restore_region(kept[key][0])
    with _Flags(animated=axes_held, hidden=patches), kept[key][1]:
        fig.draw(renderer)
    return kept, reused


class LiveFigure:
    """The picture of a live explorer: data computed apart from drawing, kept.

    ``fig_func`` is a figure function of :mod:`clarinet_core.book.figures` (with
    ``.data`` and ``.plot``).  :meth:`png` computes ``fig_func.data(**kw)``
    (kept for the last ``cache_size`` parameter sets: a slider moved back is
    not recomputed) and draws it with ``fig_func.plot(data, ax=axes)`` into
    the axes of the figure kept from the previous update (emptied first by
    ``_clear_axes``; the result is pixel for pixel a new figure's),
    instead of building a new figure.  The figure is rasterised by
    :func:`draw_with_background`: what the update left unchanged (frames,
    ticks, tick labels, axis labels, as :func:`background_plan` compares
    them) is copied from the previous picture and only the rest drawn again,
    the same pixels as a full draw, and texts drawn again at the same place
    reuse their glyph bitmaps (``_cache_texts``); the PNG is :func:`fast_png`
    of the drawn canvas.  When the figure cannot be reused (another number of axes), a new
    one is drawn.  A plain figure function (no ``.data``/``.plot``) is drawn
    anew each time.

    For slow physics, :meth:`nearest` finds the kept parameter set closest to
    a new one (its picture can be shown at once) and :meth:`refine` computes
    the new picture in a background thread; the drawings are made one at a
    time, and a kept data set is read even while another is being computed.

    ``timings`` (seconds of the last :meth:`png`): ``data``, ``plot`` (the
    figure function's drawing calls), ``png`` = ``render`` (Agg) + ``encode``
    (PNG), wall-clock, each also as CPU seconds of the calling thread
    (``data_cpu``, ..., not counting a prefetch running beside it), and
    ``reused`` (whether the kept background was valid).
    """

    def __init__(self, fig_func, dpi=LIVE_DPI, cache_size=32):
        from collections import OrderedDict

        self.fig_func, self.dpi, self.cache_size = fig_func, dpi, int(cache_size)
        self.fig = self.axes = None
        self._background = None
        self._data = OrderedDict()
        self.timings = {}
        # one computation at a time (the reader's or the prefetch's): the
        # physics and its caches are never run concurrently by an explorer
        self._computing = threading.Lock()
        self._kept = threading.Lock()     # the kept data sets themselves
        self._passing = threading.Lock()  # a refined picture passed on, or superseded
        # one drawing at a time (the reader's nearest picture, a refinement)
        self._drawing = threading.RLock()
        self._generation = 0
        self._wanted = 0
        self.prefetched = {}
        self._kws = {}                    # the parameters of each kept data set

    @staticmethod
    def _key(kw):
        # floats to 12 significant digits: a value sent back by the browser's
        # slider (computed there as min + k·step, or base**exponent) finds the
        # neighbour computed here in advance
        return tuple(sorted((k, repr(float(f"{v:.12g}")) if type(v) is float else repr(v))
                            for k, v in kw.items()))

    def cached(self, **kw):
        """Whether the data for ``kw`` is kept (a slider move there only redraws)."""
        with self._kept:
            return self._key(kw) in self._data

    def data(self, **kw):
        """``fig_func.data(**kw)``, from the cache when these parameters were seen."""
        key = self._key(kw)
        # a kept set is read at once, even while another one is being computed
        with self._kept:
            if key in self._data:
                self._data.move_to_end(key)
                return self._data[key]
        with self._computing:
            with self._kept:              # computed meanwhile by another thread
                if key in self._data:
                    return self._data[key]
            d = self.fig_func.data(**kw)
            with self._kept:
                self._data[key] = d
                self._kws[key] = dict(kw)
                while len(self._data) > self.cache_size:
                    self._kws.pop(self._data.popitem(last=False)[0], None)
            return d

    def nearest(self, kw, coordinate=None):
        """The kept parameter set nearest to ``kw``: the same keywords, the same
        non-numeric values, the least sum of distances over the numeric ones
        (``coordinate(keyword, value)``: the value's position on its slider, in
        steps; by default the logarithm of a positive value, else the value).
        None when nothing comparable is kept."""
        if coordinate is None:
            def coordinate(_, v):
                return math.log(v) if v > 0 else v

        def distance(other):
            if other.keys() != kw.keys():
                return math.inf
            d = 0.0
            for k, v in kw.items():
                w = other[k]
                if w == v:
                    continue
                if isinstance(v, bool) or not isinstance(v, int | float) \
                        or isinstance(w, bool) or not isinstance(w, int | float):
                    return math.inf
                d += abs(coordinate(k, v) - coordinate(k, w))
            return d

        with self._kept:
            kept = list(self._kws.values())
        best = min(kept, key=distance, default=None)
        return None if best is None or distance(best) == math.inf else dict(best)

    def refine(self, kw, done):
        """Compute the picture for ``kw`` in a background thread, then call
        ``done(png, None)`` (or ``done(None, exception)``) from that thread;
        the reader's picture meanwhile stays the nearest one computed.  A later
        call supersedes this one: its picture is computed (and kept) but not
        passed on.  Returns the thread."""
        with self._passing:
            self._wanted += 1
            wanted = self._wanted
        self._generation += 1            # a running prefetch stops before its next set

        def pass_on(png, exc):
            # under the lock of cancel(): a picture superseded meanwhile is
            # never passed on after the one that superseded it
            with self._passing:
                if self._wanted == wanted:
                    done(png, exc)

        def run():
            try:
                t0, c0 = time.perf_counter(), time.thread_time()
                self.data(**kw)
                took = time.perf_counter() - t0, time.thread_time() - c0
                if self._wanted != wanted:
                    return
                with self._drawing:
                    png = self.png(**kw)
                    # the picture's data was computed just before, not by png()
                    self.timings.update(data=took[0], data_cpu=took[1])
            except Exception as exc:     # out of the domain: shown on the status line
                pass_on(None, exc)
                return
            pass_on(png, None)

        thread = threading.Thread(target=run, name="explorer-refine", daemon=True)
        thread.start()
        return thread

    def cancel(self):
        """Supersede the refinement under way (:meth:`refine`): its picture is
        not passed on (the reader has moved on to another value); a picture
        being passed on is passed on before this returns."""
        with self._passing:
            self._wanted += 1

    def prefetch(self, kws):
        """Compute in a background thread the data of the parameter sets ``kws``
        (in order; the neighbours of the shown values on the sliders,
        :func:`neighbours`), so that a slider step to one of them only redraws.

        A later call supersedes this one (the thread stops before its next set).
        Parameter sets outside the figure's domain are skipped: the error shows
        when the slider reaches them.  Returns the thread (None if nothing to do);
        ``prefetched`` maps each computed key to its seconds.
        """
        self._generation += 1
        gen = self._generation
        todo = [kw for kw in kws if not self.cached(**kw)]
        if not todo or not hasattr(self.fig_func, "data"):
            return None

        def run():
            for kw in todo:
                if self._generation != gen:
                    return
                t0 = time.perf_counter()
                try:
                    with np.errstate(all="ignore"):     # a neighbour's warnings: not the reader's
                        self.data(**kw)
                except Exception:        # outside the domain: shown when reached
                    continue
                self.prefetched[self._key(kw)] = time.perf_counter() - t0

        thread = threading.Thread(target=run, name="explorer-prefetch", daemon=True)
        thread.start()
        return thread

    def _draw(self, d):
        plot = self.fig_func.plot
        if self.fig is not None:
            try:
                for a in self.fig.axes:
                    _clear_axes(a)
                for leg in list(self.fig.legends):
                    leg.remove()
                for t in list(self.fig.texts):
                    t.remove()
                fig, axes = plot(d, ax=self.axes)
                if fig is self.fig:
                    return
            except (ValueError, TypeError, IndexError):
                pass                      # another layout: a new figure
            self.close()
        import matplotlib.pyplot as plt
        self.fig, self.axes = plot(d)
        self._background = None
        # out of pyplot: the inline backend would show it again and close it at
        # the end of the cell; the Figure still draws on its Agg canvas
        plt.close(self.fig)

    def png(self, **kw):
        """PNG bytes of the figure for the keyword arguments ``kw``."""
        with self._drawing:
            return self._png(kw)

    def _png(self, kw):
        clock = (time.perf_counter, time.thread_time)      # wall; CPU of this thread
        t0 = [c() for c in clock]
        if not (hasattr(self.fig_func, "data") and hasattr(self.fig_func, "plot")):
            import matplotlib.pyplot as plt
            fig = self.fig_func(**kw)
            t1 = [c() for c in clock]
            try:
                return fast_png(fig, self.dpi)
            finally:
                plt.close(fig)
                t4 = [c() for c in clock]
                self._timings(t0, t1, t1, t4, t4, reused=False)
        d = self.data(**kw)
        t1 = [c() for c in clock]
        self._draw(d)
        t2 = [c() for c in clock]
        if self.fig.dpi != self.dpi:
            self.fig.set_dpi(self.dpi)
        self._background, reused = draw_with_background(self.fig, self._background)
        t3 = [c() for c in clock]
        png = fast_png(self.fig, drawn=True)
        self._timings(t0, t1, t2, t3, [c() for c in clock], reused)
        return png

    def _timings(self, t0, t1, t2, t3, t4, reused):
        parts = dict(data=(t0, t1), plot=(t1, t2), png=(t2, t4), render=(t2, t3),
                     encode=(t3, t4))
        self.timings = {k: b[0] - a[0] for k, (a, b) in parts.items()}
        self.timings.update({k + "_cpu": b[1] - a[1] for k, (a, b) in parts.items()})
        self.timings["reused"] = reused

    def close(self):
        self.fig = self.axes = None
        self._background = None
