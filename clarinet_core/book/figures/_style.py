"""Shared look of the book's figures, and the one way to make one.

* :func:`new_figure` creates every figure (fixed margins: constrained layout
  cost about 40 % of an explorer update);
* :func:`axes_for` lets a ``plot_*(data, ax=None)`` function draw on given
  axes or on a new figure, returning ``(fig, ax)`` (libfmp's convention);
* :func:`illegible_texts` lists what a reader could not read: the book
  draws at :data:`PX_PER_INCH` CSS pixels per inch into a text column of
  :data:`COLUMN_PX` pixels, so a figure at most :data:`MAX_WIDTH_IN` wide is
  shown at its own size, and text of :data:`MIN_TEXT_PT` points or more is
  at least :data:`MIN_TEXT_PX` pixels tall as displayed (a label a reader
  can read on the page without zooming);
* :func:`make_figure` joins a ``*_data`` function and its ``plot_*``
  function into the figure function that the chapter's static cell and its
  explorer both call; the result keeps them as ``.data`` and ``.plot``.
"""
import functools
import inspect

import matplotlib

matplotlib.use(matplotlib.get_backend())  # keep inline backend in notebooks
import matplotlib.pyplot as plt
import numpy as np

from clarinet_core.book.article import relabel
from clarinet_core.book.images import PX_PER_INCH, compact_png

__all__ = ["COLORS", "new_figure", "axes_for", "make_figure", "illegible_texts",
           "displayed_width_in", "book_png", "use_book_figures",
           "MAX_WIDTH_IN", "MIN_TEXT_PT", "PX_PER_INCH"]

#: width of the text column of the HTML book on a 1300 px desktop (the
#: narrowest of its pages, those with an in-page table of contents)
COLUMN_PX = 688
#: widest figure that is shown at its own size (not shrunk) in that column
MAX_WIDTH_IN = 6.8
#: smallest text a reader is asked to read, in CSS pixels as displayed
MIN_TEXT_PX = 10
#: smallest font size of a figure, in points — 7.5 pt at 100 px per inch is
#: 10.4 px as displayed (1 pt = 1/72 in)
MIN_TEXT_PT = 7.5
assert MIN_TEXT_PT * PX_PER_INCH / 72 >= MIN_TEXT_PX
assert MAX_WIDTH_IN * PX_PER_INCH <= COLUMN_PX

#: colour of each kind of curve, the same in every figure (simulation,
#: invariant curve, fixed point, prediction, static solution, noise)
COLORS = {"sim": "k", "invariant": "k", "fixed": "tab:blue",
          "prediction": "tab:red", "static": "0.6", "noise": "tab:green"}

_MARGINS = dict(left=0.1, right=0.97, bottom=0.12, top=0.91, wspace=0.25, hspace=0.3)


def new_figure(nrows=1, ncols=1, width=MAX_WIDTH_IN, height=4.0, margins=None, **kw):
    """A figure of the book's default look, with fixed margins.

    Parameters
    ----------
    nrows, ncols : int
        Grid of axes.
    width, height : float
        Size in inches; ``width`` at most :data:`MAX_WIDTH_IN` (the text
        column), so that the figure is not shrunk on the page.
    margins : dict, optional
        ``left``, ``right``, ``bottom``, ``top``, ``wspace``, ``hspace`` of
        :meth:`!matplotlib.figure.Figure.subplots_adjust`.
    **kw
        Passed to :func:`!matplotlib.pyplot.subplots` (``sharex``,
        ``gridspec_kw``, ...).

    Returns
    -------
    (fig, ax)

    Raises
    ------
    ValueError
        If ``width`` is not in (0, MAX_WIDTH_IN] or ``height`` is not positive.
    """
    if not 0 < width <= MAX_WIDTH_IN:
        raise ValueError(f"width must lie in (0, {MAX_WIDTH_IN}] inches (the book's text "
                         f"column), got {width!r}")
    if not height > 0:
        raise ValueError(f"height must be positive (inches), got {height!r}")
    fig, ax = plt.subplots(nrows, ncols, figsize=(width, height), **kw)
    fig.subplots_adjust(**{**_MARGINS, **(margins or {})})
    return fig, ax


def axes_for(ax, nrows=1, ncols=1, **figure_kw):
    """``(fig, axes)`` to draw on: the given ``ax`` (one axis or a sequence of
    ``nrows * ncols``), or a new figure from :func:`new_figure`.
    """
    if ax is None:
        return new_figure(nrows, ncols, **figure_kw)
    n = nrows * ncols
    if n == 1:
        a = ax[0] if isinstance(ax, (list, tuple, np.ndarray)) else ax
        return a.figure, a
    axes = np.asarray(ax, dtype=object).ravel()
    if axes.size != n:
        raise ValueError(f"ax must hold {n} axes, got {axes.size}")
    return axes[0].figure, axes.reshape((nrows, ncols)) if nrows > 1 and ncols > 1 else axes


#: padding around the tight bounding box of the inline backend's PNG (inches)
PAD_IN = 0.1


def displayed_width_in(fig):
    """Width of ``fig`` as the book shows it, in inches: the inline backend
    saves the tight bounding box of what is drawn (text sticking out of the
    figure included) plus :data:`PAD_IN` on each side."""
    fig.canvas.draw()
    return fig.get_tightbbox(fig.canvas.get_renderer()).width + 2 * PAD_IN


def illegible_texts(fig, min_pt=MIN_TEXT_PT, max_width_in=COLUMN_PX / PX_PER_INCH):
    """The texts of ``fig`` that would be too small as displayed in the book.

    The figure is drawn first (tick labels exist only once drawn). A figure
    shown wider than ``max_width_in`` (:func:`displayed_width_in`) is shrunk
    to the column, so its texts count at that scale.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    min_pt : float
        Smallest legible size, in points at the figure's own size.
    max_width_in : float
        Width of the column, in inches (688 px at 100 px per inch).

    Returns
    -------
    list of (str, float)
        ``(text, displayed size in points)`` of each visible, non-empty text
        below ``min_pt``; empty when every text is legible.
    """
    from matplotlib.text import Text

    scale = min(1.0, max_width_in / displayed_width_in(fig))
    small = []
    for t in fig.findobj(Text):
        if not t.get_visible() or not t.get_text().strip():
            continue
        size = t.get_fontsize() * scale
        if size < min_pt - 1e-9:
            small.append((t.get_text(), round(size, 2)))
    return small


#: device pixels per CSS pixel of the book's static figures (hi-dpi)
HIDPI = 2
#: palette of the static figures' PNG (no dithering — lines and text stay
#: sharp; about a third of the bytes of a full-colour PNG)
PNG_COLORS = 256


def book_png(fig, scale=HIDPI, colors=PNG_COLORS):
    """A figure as the book shows it: PNG of its tight bounding box (padding
    :data:`PAD_IN`) at ``scale`` device pixels per CSS pixel, reduced to a
    palette of ``colors`` colours, with the CSS size in the metadata.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    scale : int
        Device pixels per CSS pixel (2: sharp on hi-dpi screens).
    colors : int
        Palette size, in [2, 256].

    Returns
    -------
    (bytes, dict)
        The PNG and ``{"width": ..., "height": ...}`` in CSS pixels (what an
        IPython PNG formatter returns; myst-nb writes it on the ``<img>``).
    """
    import io

    if not (isinstance(scale, int) and scale >= 1):
        raise ValueError(f"scale must be an integer >= 1, got {scale!r}")
    if not (isinstance(colors, int) and 2 <= colors <= 256):
        raise ValueError(f"colors must be an integer in [2, 256], got {colors!r}")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=PX_PER_INCH * scale, bbox_inches="tight",
                pad_inches=PAD_IN)
    raw = buf.getvalue()
    w, h = (int.from_bytes(raw[i:i + 4], "big") for i in (16, 20))      # IHDR size
    return compact_png(raw, colors), {"width": w / scale, "height": h / scale}


def use_book_figures(shell=None):
    """Show matplotlib figures in this IPython shell as the book does
    (:func:`book_png`): each chapter's first cell calls it after
    ``%matplotlib inline``. Outside IPython it does nothing.

    It returns None on purpose: it is the last line of each chapter's import
    cell, and any other value would be printed under that cell in the book
    (a stray "True").
    """
    from matplotlib.figure import Figure

    if shell is None:
        try:
            from IPython import get_ipython
        except ImportError:          # pragma: no cover - IPython is a requirement
            return None
        shell = get_ipython()
    if shell is None:
        return None
    shell.display_formatter.formatters["image/png"].for_type(Figure, book_png)
    return None


def make_figure(data, plot, label=None, *, name=None, doc=None):
    """The figure function ``fig(**params) = plot(data(**params))[0]``.

    Parameters
    ----------
    data : callable
        ``*_data(**params)`` returning the numbers drawn (a dict).
    plot : callable
        ``plot_*(data, ax=None)`` returning ``(fig, ax)``.
    label : str, optional
        The article's figure, by LaTeX label (e.g. ``"Fig. sim06"``); kept
        as the reader knows it (``"Fig. 7 of the article"``,
        :func:`clarinet_core.book.article.relabel`).  None for a figure beyond
        the article.
    name : str, optional
        The function's name, by default ``fig_`` and the name of ``plot``
        without ``plot_``.  The explorers' slider grids and stored frames are
        keyed by it.
    doc : str, optional
        The docstring, by default one that names ``label``, ``plot`` and
        ``data``, followed by ``data``'s own.

    Returns
    -------
    callable
        Takes the keyword arguments of ``data`` and returns a
        :class:`!matplotlib.figure.Figure`; ``.data``, ``.plot`` and
        ``.label`` hold the parts (an explorer can call them separately).
    """
    label = None if label is None else relabel(label)

    @functools.wraps(data)
    def figure(**params):
        fig, _ = plot(data(**params))
        return fig

    figure.__name__ = name or "fig_" + plot.__name__.removeprefix("plot_")
    figure.__qualname__ = figure.__name__
    if doc is None:
        doc = (("" if label is None else f"{label}: ")
               + f"``{plot.__name__}({data.__name__}(**params))``, as a Figure.\n\n"
               + inspect.cleandoc(data.__doc__ or ""))
    figure.__doc__ = inspect.cleandoc(doc)
    figure.data, figure.plot, figure.label = data, plot, label
    return figure
