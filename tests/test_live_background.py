"""The kept background of live explorer pictures (clarinet_core.book.live:
background_plan, draw_with_background, LiveFigure) and the PNG writer of
clarinet_core.book.images.rgba_png: a picture after any sequence of slider moves
is pixel for pixel the picture drawn from scratch for the same parameters."""
import importlib
import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pytest
from PIL import Image

import clarinet_core.book.figures as figs
from clarinet_core.book import images, live
from clarinet_core.book.figures import axes_for, make_figure


def _pixels(png):
    return np.asarray(Image.open(io.BytesIO(png)))


def _fresh(func, kw):
    """The picture of ``func`` for ``kw`` drawn from scratch (a new figure)."""
    if hasattr(func, "data"):
        fig, _ = func.plot(func.data(**kw))
    else:
        fig = func(**kw)
    try:
        return images.fast_png(fig, images.LIVE_DPI)
    finally:
        plt.close(fig)


def _assert_frames_fresh(func, moves):
    """Every frame of one LiveFigure moved through ``moves`` equals a fresh draw;
    returns whether each frame reused the kept background."""
    lf = live.LiveFigure(func)
    reused = []
    for kw in moves:
        got = _pixels(lf.png(**kw))
        want = _pixels(_fresh(func, kw))
        assert got.shape == want.shape, kw
        diff = np.argwhere(np.any(got != want, axis=-1))
        assert diff.size == 0, f"{kw}: {len(diff)} pixels differ, first at {diff[:3].tolist()}"
        reused.append(lf.timings["reused"])
    return reused


# ----------------------------------------------------------------- a toy --
def _toy_data(a=0.5, top=1.0, label="y", scale="linear", grid=False, mark=None, invert=False,
              fmt=None):
    return dict(a=a, top=top, label=label, scale=scale, grid=grid, mark=mark, invert=invert,
                fmt=fmt)


def _toy_plot(d, ax=None):
    fig, ax = axes_for(ax, 1, 1, width=3, height=2)
    x = np.linspace(0.1, 1, 50)
    ax.plot(x, d["a"] * x, label=f"a = {d['a']:g}")
    if d["mark"] is not None:                   # a line below the axes' ticks and grid
        ax.axvline(d["mark"], color="0.8", lw=3, zorder=0)
    ax.axhline(0.25, color="0.85", lw=0.8, zorder=0)
    ax.set_yscale(d["scale"])
    ax.set_ylim(0.05, d["top"])
    ax.set_ylabel(d["label"])
    if d["fmt"]:
        ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter(d["fmt"]))
    if d["grid"]:
        ax.grid(alpha=0.5)
    if d["invert"]:
        ax.invert_xaxis()
    ax.set_title(f"a = {d['a']:.2f}")
    ax.legend(loc="upper left")
    return fig, ax


TOY = make_figure(_toy_data, _toy_plot, "toy")


def test_a_move_that_keeps_the_axes_reuses_the_background_and_matches_a_fresh_draw():
    reused = _assert_frames_fresh(TOY, [{"a": 0.5}, {"a": 0.6}, {"a": 0.7}, {"a": 0.5}])
    assert reused == [False, True, True, True]


def test_a_move_that_changes_the_axis_limits_redraws_the_background():
    # the ticks and tick labels change with the limits: a stale background
    # would show the old ones under the new curve
    # (the background of top = 1 is kept beside that of top = 2: reused on return)
    moves = [{"top": 1.0}, {"top": 1.0, "a": 0.6}, {"top": 2.0, "a": 0.6}, {"top": 2.0},
             {"top": 1.0}, {"top": 0.5}]
    assert _assert_frames_fresh(TOY, moves) == [False, True, False, True, True, False]


def test_the_oldest_background_is_forgotten():
    tops = [1.0 + 0.5 * k for k in range(live.BACKGROUNDS + 1)]
    moves = [{"top": t} for t in tops] + [{"top": tops[-1]}, {"top": tops[0]}]
    assert _assert_frames_fresh(TOY, moves) == [False] * len(tops) + [True, False]


@pytest.mark.parametrize("change", [
    {"label": "another label"},                 # the axis label
    {"scale": "log"},                           # the scale (ticks, minor ticks)
    {"grid": True},                             # the grid (tick parameters)
    {"fmt": "%.3f"},                            # the tick labels' formatter
    {"mark": 0.3},                              # a line drawn below the axes
    {"invert": True},                           # the direction of an axis
])
def test_a_change_of_what_the_background_holds_is_seen(change):
    base = {"a": 0.5}
    moved = {**base, **change}
    reused = _assert_frames_fresh(TOY, [base, moved, moved, base, base])
    # back at the start, its background may be found again or drawn anew (the
    # grid's style stays in the tick parameters: another key, the same pixels)
    assert reused[:3] == [False, False, True] and reused[4]


def test_a_moving_line_below_the_axes_is_redrawn():
    moves = [{"mark": 0.3}, {"mark": 0.4}, {"mark": 0.4, "a": 0.7}, {"mark": 0.3}]
    assert _assert_frames_fresh(TOY, moves) == [False, False, True, True]


def test_invert_xaxis_in_kept_axes_does_not_undo_itself():
    # the figure inverts x at every drawing; the kept axes are reset in between
    _assert_frames_fresh(TOY, [{"invert": True}, {"invert": True, "a": 0.6},
                               {"invert": True, "a": 0.7}])


def _twin_plot(d, ax=None):
    if ax is None:
        fig, ax = axes_for(None, 1, 1, width=3, height=2)
        ax.twinx()
    fig = ax.figure
    ax.plot([0, 1], [0, d["a"]])
    fig.axes[1].plot([0, 1], [d["a"], 0], color="r")
    return fig, ax


def test_overlapping_axes_are_drawn_in_full():
    twin = make_figure(_toy_data, _twin_plot, "twin")
    fig, _ = twin.plot(twin.data())
    assert live.background_plan(fig) is None
    plt.close(fig)
    assert _assert_frames_fresh(twin, [{"a": 0.5}, {"a": 0.6}]) == [False, False]


def test_the_plan_holds_patches_and_axes_but_not_the_changing_artists():
    fig, ax = TOY.plot(TOY.data(mark=0.3))
    key, held = live.background_plan(fig)
    assert fig.patch in held and ax.patch in held
    assert ax.xaxis in held and ax.yaxis in held
    assert ax.lines[1] in held and ax.lines[2] in held          # axvline, axhline: zorder 0
    assert ax.lines[0] not in held and ax.title not in held and ax.legend_ not in held
    assert all(s not in held for s in ax.spines.values())       # drawn above the curves
    plt.close(fig)


# ------------------------------------------------------- the book's figures --
def _cases():
    out = []
    for modname in figs.MODULES + figs.BEYOND_MODULES:
        mod = importlib.import_module(f"clarinet_core.book.figures.{modname}")
        out += [pytest.param(func, kw, id=name) for name, func, kw, _ in
                getattr(mod, "BENCHMARK_CASES", [])]
    return out


def _step(kw):
    """One slider step of the first float parameter (as ``make benchmark`` moves it)."""
    for k, v in kw.items():
        if isinstance(v, float):
            return {**kw, k: v * 1.1 if k in ("eps", "sigma") else round(v + 0.02, 6)}
    return kw


@pytest.mark.parametrize("func, kw", _cases())
def test_every_explorer_picture_after_moves_is_a_fresh_picture(func, kw):
    # start, one step (new data; the axes may move), back, and again (the kept
    # background of the start reused): each frame as a new figure draws it
    reused = _assert_frames_fresh(func, [kw, _step(kw), kw, kw])
    fig, _ = func.plot(func.data(**kw))
    if live.background_plan(fig) is not None:       # every explorer of the book today
        assert reused[0] is False and reused[3] is True     # the same picture twice: kept
    plt.close(fig)


# ------------------------------------------------------------- rgba_png --
def test_rgba_png_round_trips_the_pixels():
    rng = np.random.default_rng(1)
    a = rng.integers(0, 256, size=(7, 5, 4), dtype=np.uint8)
    png = images.rgba_png(a)
    im = Image.open(io.BytesIO(png))
    assert im.mode == "RGBA" and im.size == (5, 7)
    assert np.array_equal(np.asarray(im), a)
    assert images.css_width(png, images.LIVE_DPI) == 5


def test_rgba_png_rejects_other_arrays():
    with pytest.raises(ValueError, match="uint8"):
        images.rgba_png(np.zeros((4, 4, 3), dtype=np.uint8))
    with pytest.raises(ValueError, match="uint8"):
        images.rgba_png(np.zeros((4, 4, 4), dtype=float))


def test_fast_png_is_the_canvas_pixels():
    fig, _ = TOY.plot(TOY.data())
    png = images.fast_png(fig, images.LIVE_DPI)
    assert np.array_equal(_pixels(png), np.asarray(fig.canvas.buffer_rgba()))
    plt.close(fig)


# ------------------------------------------------------------ kept texts --
def _texts_plot(d, ax=None):
    fig, ax = axes_for(ax, 1, 1, width=3, height=2)
    ax.plot([0, 1], [0, d["a"]])
    ax.set_title(r"$\frac{\gamma_{st}}{2} = %.2f$" % d["a"])             # mathtext with a rule
    ax.text(0.1, 0.8, "sharp text", antialiased=False, transform=ax.transAxes)
    ax.text(0.5, 0.5, f"rotated {d['a']:g}", rotation=30)
    ax.set_xlabel(r"$\gamma$ (mathtext label)")
    return fig, ax


def test_kept_glyphs_of_mathtext_rotated_and_aliased_texts_draw_the_same_pixels():
    texts = make_figure(_toy_data, _texts_plot, "texts")
    _assert_frames_fresh(texts, [{"a": 0.5}, {"a": 0.6}, {"a": 0.5}, {"a": 0.5}])


def test_a_text_drawn_again_at_its_place_is_not_rasterised_again(monkeypatch):
    from matplotlib.ft2font import FT2Font

    lf = live.LiveFigure(TOY)
    lf.png(a=0.5)
    calls = []
    layout = FT2Font._layout

    def counted(self, *args, **kwargs):
        calls.append(args[0] if args else kwargs.get("text"))
        return layout(self, *args, **kwargs)

    monkeypatch.setattr(FT2Font, "_layout", counted)
    lf.png(a=0.5)
    assert calls == []                     # legend, title, labels: all kept
    lf.png(a=0.6)
    assert calls and set(calls) <= {"a = 0.6", "a = 0.60"}      # only the new texts
