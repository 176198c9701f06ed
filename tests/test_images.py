"""Pictures as the book stores them (clarinet_core.book.images): the palette PNG of
a precomputed explorer picture, drawn into a kept renderer, is byte for byte the
palette PNG of the figure saved by matplotlib and re-encoded."""
import importlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pytest

import clarinet_core.book.figures as figs
from clarinet_core.book import images
from clarinet_core.book.figures import axes_for, make_figure


def _plot(d, ax=None):
    fig, ax = axes_for(ax, 1, 1, width=3, height=2)
    x = np.linspace(0.1, 1, 50)
    ax.semilogy(x, d["a"] * x ** 3, label=f"a = {d['a']:g}")       # mathtext tick labels
    ax.set_title(r"$\frac{\gamma_{st}}{2} = %.2f$" % d["a"])
    ax.text(0.5, 0.5, f"rotated {d['a']:g}", rotation=30, transform=ax.transAxes)
    ax.set_xlabel(r"$\gamma$")
    ax.legend(loc="upper left")
    return fig, ax


def _data(a=0.5):
    return dict(a=a)


TOY = make_figure(_data, _plot)


def _saved(func, kw, dpi=images.DPI):
    """What the book stored before: the figure saved by matplotlib, then re-encoded."""
    return images.compact_png(images.figure_png(func(**kw), dpi=dpi))


def test_frame_png_is_the_compact_png_of_the_saved_figure_frame_after_frame():
    # the second and third frames are drawn into the renderer the first one left,
    # with its texts kept: still the bytes of a figure saved anew
    for a in (0.5, 0.7, 0.5):
        assert images.frame_png(TOY(a=a)) == _saved(TOY, {"a": a})


def test_frame_png_closes_the_figure():
    fig = TOY(a=0.5)
    images.frame_png(fig)
    assert not plt.fignum_exists(fig.number)


def test_frame_png_of_another_size_gets_a_renderer_of_its_own():
    # drawn at two resolutions in turn: each frame is its own figure's picture
    for dpi in (images.DPI, 80, images.DPI):
        assert images.frame_png(TOY(a=0.6), dpi=dpi) == _saved(TOY, {"a": 0.6}, dpi=dpi)


def _explorer_cases(names):
    out = []
    for modname in figs.MODULES + figs.BEYOND_MODULES:
        mod = importlib.import_module(f"clarinet_core.book.figures.{modname}")
        out += [pytest.param(func, kw, id=name) for name, func, kw, _ in
                getattr(mod, "BENCHMARK_CASES", []) if any(n in name for n in names)]
    return out


# an explorer of the book: two panels, a log axis, a legend
@pytest.mark.parametrize("func, kw", _explorer_cases(("Noise envelopes",)))
def test_frame_png_of_a_book_explorer_is_its_saved_picture(func, kw):
    step = {k: (v * 1.1 if k in ("eps", "sigma") else round(v + 0.02, 6))
            if isinstance(v, float) else v for k, v in kw.items()}
    for p in (kw, step):
        assert images.frame_png(func(**p)) == _saved(func, p)


def test_frame_png_of_a_figure_of_a_fractional_pixel_size_is_its_picture():
    # 2 x 1.5 in at 125 dpi: 250 x 187.5 pixels, drawn on 187 rows as matplotlib does
    def fig(a):
        f, ax = plt.subplots(figsize=(2, 1.5))
        ax.plot([0, 1], [a, 1 - a])
        return f
    pngs = [images.frame_png(fig(a)) for a in (0.1, 0.4)]
    assert pngs == [images.compact_png(images.figure_png(fig(a), dpi=images.DPI))
                    for a in (0.1, 0.4)]
    assert pngs[0] != pngs[1]
