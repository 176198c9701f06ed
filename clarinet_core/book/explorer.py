"""Interactive explorers: ipywidgets sliders over the figure functions.

Every chapter shows a static figure (a plain matplotlib PNG in the HTML) and,
below it, an explorer that calls *the same* figure function with the values
of sliders.  Slider ranges stay inside the valid domain of each parameter.

One call serves two modes (:mod:`clarinet_core.book.live`): in the HTML book
build (``CLARINET_STATIC_EXPLORERS=1``, set by ``make html``) the pictures
are precomputed over slider grids and linked to the sliders in the browser;
otherwise (JupyterLab, nbval) the explorer is live.  Its update path is
:class:`clarinet_core.book.live.LiveFigure`: the data computed apart from the
drawing and kept per parameter set, redrawn into the kept figure, rasterised
to PNG and shown in an ``Image`` widget, so that the picture visibly changes
when a slider moves; the status line (class ``cc-status``) gives the time.
A figure function of :mod:`clarinet_core.book.figures` carries its two parts,
``fig_func.data`` and ``fig_func.plot``; :func:`timed_parts` times them
separately (an explorer can recompute the data and redraw apart).
"""
from __future__ import annotations

import math
import time

from clarinet_core.book import images

from clarinet_core.book import live
from clarinet_core.theory.fixed_point import gamma_st
from clarinet_core.book.images import figure_png, render_png
from clarinet_core.book.live import caption_widget

__all__ = ["explorer", "zeta_slider", "eps_slider",
           "gamma_M_slider", "sigma_slider", "gamma0_slider", "x0_slider",
           "digits_slider", "gamma_slider", "timed_update", "timed_parts"]


def timed_parts(fig_func, dpi=80, **kwargs):
    """Seconds for the data, the drawing and the PNG of one update.

    ``fig_func`` must carry ``.data`` and ``.plot`` (the figure functions of
    :mod:`clarinet_core.book.figures` do).

    Returns
    -------
    dict: ``data``, ``plot``, ``png``, ``total`` (seconds)
    """
    t0 = time.perf_counter()
    d = fig_func.data(**kwargs)
    t1 = time.perf_counter()
    fig, _ = fig_func.plot(d)
    t2 = time.perf_counter()
    figure_png(fig, dpi=dpi)
    t3 = time.perf_counter()
    return dict(data=t1 - t0, plot=t2 - t1, png=t3 - t2, total=t3 - t0)


def timed_update(fig_func, **kwargs):
    """Seconds taken by one explorer update (figure + PNG), for benchmarks."""
    t0 = time.perf_counter()
    render_png(fig_func, **kwargs)
    return time.perf_counter() - t0


def explorer(fig_func, sliders, fixed=None, dpi=None, extra=None, vary=None, caption=None):
    """Build an explorer: sliders above an image of ``fig_func(**values)``.

    Parameters
    ----------
    fig_func : callable
        A figure function of :mod:`clarinet_core.book.figures` returning a
        matplotlib Figure.
    sliders : dict
        ``{keyword: ipywidgets slider}``.
    fixed : dict, optional
        Keyword arguments passed unchanged.
    dpi : int, optional
        Resolution of the image (default :data:`clarinet_core.book.images.LIVE_DPI`).
    extra : callable, optional
        ``extra(**values)`` returning a widget or HTML string shown below
        the image (e.g. an audio player or computed numbers).
    vary : dict or sequence, optional
        In the static HTML book, the sliders precomputed
        (:func:`clarinet_core.book.grids.grid_spec`).
    caption : str, optional
        What the explorer shows and what to try (HTML allowed), shown first,
        in an element of class ``explorer-caption``, followed by the line of
        what moves over which values and what is fixed
        (:func:`clarinet_core.book.live.promise_line`: the precomputed grids in
        the static book, the sliders' ranges in live mode).  It should name
        only parameters that move in the static book, or state their value.

    Returns
    -------
    ipywidgets.VBox
    """
    import ipywidgets as widgets

    if live.static_mode():        # the HTML book build: pictures precomputed
        return live.static_explorer(fig_func, sliders, fixed=fixed, extra=extra, vary=vary,
                                    caption=caption)

    fixed = dict(fixed or {})
    image = widgets.Image(format="png")
    image.add_class("cc-live-image")
    status = widgets.HTML()
    status.add_class("cc-status")
    status.add_class("explorer-status")     # hidden in the static book (edition.css)
    below = widgets.Output()
    # live mode: data apart from drawing, cached per parameter set, redrawn
    # into the kept figure (clarinet_core.book.live.LiveFigure)
    figure = live.LiveFigure(fig_func, dpi=images.LIVE_DPI if dpi is None else dpi)
    extras = {}
    shown = {"kw": None}                  # the parameters of the picture shown

    keyword_of = {id(s): k for k, s in sliders.items()}

    def coordinate(k, v):
        return live._slider_coordinate(sliders[k], v) if k in sliders else v

    def show(png, t0):
        # the status first: a picture that has arrived is never described by
        # the line of the picture before it
        t = figure.timings
        status.value = (f"<small class='cc-mode'>live: updated in "
                        f"{1000 * (time.perf_counter() - t0):.0f} ms (data "
                        f"{1000 * t['data']:.0f} ms, drawing {1000 * t['plot']:.0f} ms, "
                        f"PNG {1000 * t['png']:.0f} ms)</small>")
        image.value = png
        image.width = str(images.css_width(png, figure.dpi))

    def failed(exc):
        import html
        status.value = (f"<b style='color:#b00'>{html.escape(type(exc).__name__)}: "
                        f"{html.escape(str(exc))}</b>")

    def update(change=None):
        values = {k: s.value for k, s in sliders.items()}
        kw = {**fixed, **values}
        # once the reader moves a slider, the next step of every slider: its
        # data computed while the reader looks (not while the notebook runs)
        moved = None if change is None else (keyword_of.get(id(change["owner"])),
                                             change["old"])
        try:
            t0 = time.perf_counter()
            if moved is not None and hasattr(fig_func, "data") and not figure.cached(**kw):
                # a value never computed: the nearest picture computed so far at
                # once, the exact one from a background thread when its physics
                # is done (the kernel stays free, and a further move supersedes
                # this one)
                near = figure.nearest(kw, coordinate)
                if near is not None and near != shown["kw"]:
                    show(figure.png(**near), t0)
                    shown["kw"] = near
                status.value = ("<small class='cc-mode'>live: computing the picture for "
                                + ", ".join(f"{live._symbol(k, sliders[k])} = {live._label(v)}"
                                            for k, v in values.items())
                                + "; the nearest one computed is shown</small>")

                def done(png, exc, kw=kw):
                    if exc is not None:
                        failed(exc)
                        return
                    show(png, t0)
                    shown["kw"] = kw
                    figure.prefetch(live.neighbours(sliders, kw, moved))

                figure.refine(kw, done)
            else:
                figure.cancel()            # a refinement under way is not shown now
                png = figure.png(**kw)
                if moved is not None:
                    figure.prefetch(live.neighbours(sliders, kw, moved))
                show(png, t0)
                shown["kw"] = kw
        except Exception as exc:           # out-of-domain combination, or any failure
            failed(exc)
        if extra is not None:
            below.clear_output(wait=True)
            with below:
                from IPython.display import display
                try:
                    key = live.LiveFigure._key({**fixed, **values})
                    if key not in extras:           # e.g. a simulated sound: once per values
                        if len(extras) >= 16:
                            extras.pop(next(iter(extras)))
                        extras[key] = extra(**fixed, **values)
                    display(extras[key])
                except Exception as exc:
                    print(f"{type(exc).__name__}: {exc}")

    for s in sliders.values():
        s.observe(update, names="value")
    update()
    parts = [widgets.HBox(list(sliders.values())[:3]),
             widgets.HBox(list(sliders.values())[3:]), image, status, below]
    if caption:
        parts.insert(0, caption_widget(caption, live.promise_line(sliders, None, fixed)))
    box = widgets.VBox(parts)
    box.add_class("cc-explorer")
    box.add_class("cc-live-explorer")
    return box


# --------------------------------------------------------------------------
# sliders with valid ranges
# --------------------------------------------------------------------------
_STYLE = {"description_width": "initial"}


def _float(desc, value, lo, hi, step, fmt=".3f", continuous=False):
    import ipywidgets as widgets
    return widgets.FloatSlider(value=value, min=lo, max=hi, step=step,
                               description=desc, readout_format=fmt,
                               continuous_update=continuous, style=_STYLE)


def _log(desc, value, lo_exp, hi_exp, step=0.05, fmt=".1e"):
    import ipywidgets as widgets
    return widgets.FloatLogSlider(value=value, base=10, min=lo_exp, max=hi_exp,
                                  step=step, description=desc,
                                  readout_format=fmt, continuous_update=False,
                                  style=_STYLE)


def zeta_slider(value=0.5):
    """ζ in [0.05, 0.95] (valid domain (0, 1))."""
    return _float("ζ", value, 0.05, 0.95, 0.01, ".2f")


#: 10-base exponent of the smallest ε of the sliders (ε = 5e-4)
EPS_LO_EXP = math.log10(5e-4)


def eps_slider(value=1e-2, lo_exp=EPS_LO_EXP, hi_exp=-1.0, lo=None, hi=None):
    """ε on a log scale, default range [5e-4, 0.1]; ``lo``/``hi`` give the ends as
    values of ε instead of exponents (``hi=0.02``)."""
    lo_exp = math.log10(lo) if lo is not None else lo_exp
    hi_exp = math.log10(hi) if hi is not None else hi_exp
    return _log("ε", value, lo_exp, hi_exp)


def _above_st(zeta, margin=0.005):
    return math.ceil((float(gamma_st(zeta)) + margin) * 100) / 100


def gamma_M_slider(value=0.6, lo=None, hi=0.95, zeta=0.5):
    """γ_M in [lo, 0.95]; by default lo is the first 0.01 step above γ_st(ζ)
    (0.34 for the lossless model), as the plateau must lie above γ_st."""
    lo = _above_st(zeta) if lo is None else lo
    return _float("γ_M", value, lo, hi, 0.01, ".2f")


def sigma_slider(value=1e-4, lo_exp=-12, hi_exp=-2):
    """σ on a log scale in [1e-12, 1e-2]."""
    return _log("σ", value, lo_exp, hi_exp, step=0.25)


def gamma0_slider(value=0.1, lo=1e-4, hi=None, zeta=0.5):
    """γ_0 in [lo, hi], below the static threshold: by default hi is
    γ_st(ζ) − 0.03 rounded down to 0.01 (0.3 for the lossless model)."""
    if hi is None:
            hi = math.floor((float(gamma_st(zeta)) - 0.03) * 100) / 100
    return _float("γ₀", value, lo, hi, 0.0001 if lo < 0.01 else 0.01, ".4f")


def x0_slider(value=0.5, lo=-0.5, hi=0.5):
    """x_0 in [-0.5, 0.5]."""
    return _float("x₀", value, lo, hi, 0.01, ".2f")


def gamma_slider(value=0.42, lo=0.01, hi=0.99, desc="γ"):
    """A constant γ in [0.01, 0.99]."""
    return _float(desc, value, lo, hi, 0.01, ".2f")


def digits_slider(value=60, lo=5, hi=250, step=1):
    """Working precision in decimal digits, in [5, 250] (every integer: the
    article's 12, 45 and 200 digits included)."""
    import ipywidgets as widgets
    return widgets.IntSlider(value=value, min=lo, max=hi, step=step,
                             description="digits", continuous_update=False,
                             style=_STYLE)
