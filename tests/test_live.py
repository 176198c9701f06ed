"""Tests of clarinet_core.book.live (explorers of the static HTML book)."""
import io
import json
import math
import re
import wave
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
import pytest

from clarinet_core.book import explorer as ex
from clarinet_core.book import frames
from clarinet_core.book import grids
from clarinet_core.book import images
from clarinet_core.book import live

BOOK = Path(__file__).resolve().parents[1] / "book"


@pytest.fixture(autouse=True)
def _no_frame_cache(monkeypatch, tmp_path):
    """No frames from (or into) the build's cache, unless a test asks for one;
    the frame files go to a folder of the test."""
    monkeypatch.setattr(frames, "cache_dir", lambda: None)
    monkeypatch.setattr(frames, "files_dir", lambda: str(tmp_path / "explorer-files"))


def _file(widget):
    """The bytes of the frame file an ``Image`` or ``Audio`` of format "url" names."""
    assert widget.format == "url"
    url = bytes(widget.value).decode()
    assert url.startswith("_static/explorer-files/"), url      # no book root above the test
    return Path(frames.files_dir(), url.rsplit("/", 1)[1]).read_bytes()


# ------------------------------------------------------------------ mode --
@pytest.mark.parametrize("value, expected", [
    (None, False), ("", False), ("0", False), ("false", False), ("No", False),
    ("1", True), ("yes", True)])
def test_static_mode_only_when_the_variable_is_set(value, expected):
    env = {} if value is None else {live.ENV_VAR: value}
    assert live.static_mode(env) is expected


def test_explorer_is_live_without_the_variable(monkeypatch):
    monkeypatch.delenv(live.ENV_VAR, raising=False)
    box = ex.explorer(_toy, {"a": ex.gamma_slider(0.42, hi=0.8, desc="a")})
    assert "cc-static-explorer" not in box._dom_classes


def test_explorer_is_static_with_the_variable(monkeypatch):
    monkeypatch.setenv(live.ENV_VAR, "1")
    box = ex.explorer(_toy, {"a": ex.gamma_slider(0.42, hi=0.8, desc="a")}, vary={"a": 3})
    assert "cc-static-explorer" in box._dom_classes


# ----------------------------------------------------------------- grids --
def test_linear_grid_spans_the_slider_and_holds_its_value():
    s = ex.zeta_slider(0.37)                     # range [0.05, 0.95], step 0.01
    values, labels = grids.slider_grid(s, 9)
    assert len(values) == 9 and values == sorted(values)
    assert values[0] == s.min and values[-1] == s.max
    assert 0.37 in values
    assert labels == [grids.value_label(v) for v in values]


def test_linear_grid_is_on_the_slider_step():
    values, _ = grids.slider_grid(ex.gamma_M_slider(0.6), 9)     # step 0.01
    assert all(abs(v * 100 - round(v * 100)) < 1e-9 for v in values)


def test_log_grid_spans_the_exponent_range_and_holds_its_value():
    s = ex.eps_slider(1e-2, lo_exp=-3.3, hi_exp=-1.0)
    values, _ = grids.slider_grid(s, 7)
    assert len(values) == 7 and 1e-2 in values
    # end points inside the range, within 2 significant digits of 10^min, 10^max
    assert 10 ** -3.3 <= values[0] <= 10 ** -3.3 * 1.02
    assert values[-1] == pytest.approx(0.1)
    # about evenly spaced in log10 on each side of the value (here: 3 steps of
    # (3.3 - 2)/3 below, 3 of 1/3 above)
    steps = np.diff(np.log10(values))
    assert steps.max() / steps.min() < 1.5


def test_int_grid_of_digits():
    values, labels = grids.slider_grid(ex.digits_slider(45, lo=5, hi=250, step=5), 7)
    assert values[0] == 5 and values[-1] == 250 and 45 in values
    assert all(isinstance(v, int) and v % 5 == 0 for v in values)
    assert labels[values.index(45)] == "45"


def test_dropdown_grid_is_every_option():
    d = widgets.Dropdown(options=["gamma", "x"], value="gamma")
    assert grids.slider_grid(d) == (["gamma", "x"], ["gamma", "x"])


def test_value_outside_the_slider_range_is_an_error():
    s = ex.zeta_slider(0.5)
    s.value = 0.5
    with pytest.raises(ValueError, match="outside its range"):
        grids._even_through(0.05, 0.95, 2.0, 9)


def test_grid_spec_defaults_to_the_first_slider_over_nine_values():
    spec = grids.grid_spec(_toy, {"a": ex.gamma_slider(desc="a"), "b": ex.zeta_slider()})
    assert spec == {"a": grids.N_1D} and grids.N_1D >= 9


def test_grid_spec_rejects_an_unknown_slider():
    with pytest.raises(ValueError, match="not sliders"):
        grids.grid_spec(_toy, {"a": ex.gamma_slider(desc="a")}, vary=["zeta"])


def _notebook_explorers():
    """(chapter, figure name) of every explorer call of the book."""
    out = []
    for nb in sorted(BOOK.glob("[0-9][0-9]_*.ipynb")):
        for c in json.loads(nb.read_text(encoding="utf-8"))["cells"]:
            if c["cell_type"] == "code":
                src = "".join(c["source"])
                out += [(nb.stem, m) for m in re.findall(r"explorer\(\s*(fig_\w+)", src)]
    return out


def test_committed_notebooks_store_no_precomputed_frames():
    # the static mode runs only in the book build (make html): no frame in git
    stored = [nb.name for nb in BOOK.glob("*.ipynb")
              if "cc-frame" in nb.read_text(encoding="utf-8")]
    assert not stored


def test_every_explorer_of_the_book_has_a_static_grid():
    found = _notebook_explorers()
    assert found, "no explorer found in book/*.ipynb"
    missing = [f for _, f in found if f not in grids.STATIC_GRIDS]
    assert not missing


# two-parameter grids of at least 7 x 6 in these chapters
INTERPLAY = {"02_model": {"zetas", "gamma"}, "05_precision": {"digits", "eps"},
             "06_noise": {"eps", "sigma"}, "07_interrupted": {"eps", "gamma_M"},
             "08_example_below": {"eps", "gamma_M"}, "09_example_near": {"eps", "gamma_M"},
             "10_example_noise": {"eps", "sigma"}}


@pytest.mark.parametrize("chapter, names", INTERPLAY.items())
def test_interplay_chapters_precompute_two_sliders_of_seven_values(chapter, names):
    figs = [f for c, f in _notebook_explorers() if c == chapter]
    assert figs
    for f in figs:
        spec = grids.STATIC_GRIDS[f]
        sizes = [n if isinstance(n, int) else len(n) for n in spec.values()]
        assert set(spec) == names and all(n >= 6 for n in sizes) and max(sizes) >= 7


# ---------------------------------------------------------------- naming --
def test_frame_class_names_the_values():
    assert (grids.frame_class(["eps", "sigma"], ["0.01", "1e-04"])
            == "cc-frame-eps-0.01-sigma-1e-04")


def test_labels_are_unique_even_for_close_values():
    labels = grids._labels([0.1, 0.1001, 0.1002])
    assert len(set(labels)) == 3


def test_mode_line_names_the_grid_and_the_frozen_values():
    line = live.mode_line(["ε", "σ"], [7, 7], [("ζ", 0.5)])
    assert line == ("precomputed: 7 values of ε × 7 values of σ; fixed here: ζ = 0.5; "
                    "run this page in JupyterLab for continuous sliders")


# ----------------------------------------------------------------- sizes --
def _png_of_a_figure():
    from clarinet_core.book.figures.series import fig_perturbation_term_curves
    return images.render_png(fig_perturbation_term_curves, dpi=images.DPI, zeta=0.5)


def test_compact_png_is_a_palette_png_smaller_than_the_original():
    from PIL import Image

    png = _png_of_a_figure()
    small = images.compact_png(png)
    im = Image.open(io.BytesIO(small))
    assert im.format == "PNG" and im.mode == "P"
    assert im.size == Image.open(io.BytesIO(png)).size
    assert len(small) < 0.5 * len(png)


def test_a_frame_is_a_small_file():
    # a frame is fetched when a slider reaches it: 0.2 s at 5 Mbit/s
    assert len(images.compact_png(_png_of_a_figure())) < 125_000


def _wav(rate, n):
    buf = io.BytesIO()
    with wave.open(buf, "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes((np.arange(n) % 100 * 100).astype("<i2").tobytes())
    return buf.getvalue()


def test_compact_wav_halves_22050_hz_to_11025_hz():
    with wave.open(io.BytesIO(images.compact_wav(_wav(22050, 22050)))) as w:
        assert w.getframerate() == 11025 and w.getnframes() == 11025


def test_compact_wav_keeps_a_rate_it_cannot_divide():
    wav = _wav(16000, 100)
    assert images.compact_wav(wav) == wav


def test_compact_ogg_is_vorbis_at_the_audio_rate_and_smaller_than_the_wav():
    import soundfile

    wav = _wav(22050, 4 * 22050)
    ogg = images.compact_ogg(wav)
    info = soundfile.info(io.BytesIO(ogg))
    assert ogg[:4] == b"OggS" and info.format == "OGG" and info.subtype == "VORBIS"
    assert info.samplerate == images.AUDIO_RATE and info.channels == 1
    assert abs(info.duration - 4.0) < 0.05
    assert len(ogg) < len(images.compact_wav(wav)) / 4


def test_compact_ogg_keeps_the_sound():
    import soundfile

    t = np.arange(2 * 22050) / 22050
    buf = io.BytesIO()
    with wave.open(buf, "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(22050)
        w.writeframes(np.round(2e4 * np.sin(2 * np.pi * 148 * t)).astype("<i2").tobytes())
    back, rate = soundfile.read(io.BytesIO(images.compact_ogg(buf.getvalue())))
    ref = 2e4 / 32768 * np.sin(2 * np.pi * 148 * np.arange(len(back)) / rate)
    assert np.sqrt(np.mean((back[2000:-2000] - ref[2000:-2000]) ** 2)) < 0.05


def test_compact_ogg_rejects_a_quality_outside_0_1():
    with pytest.raises(ValueError, match="quality"):
        images.compact_ogg(_wav(22050, 100), quality=1.5)


# ------------------------------------------------------- static explorer --
def _toy(a=0.42, b=0.5):
    if a > 0.9:
        raise ValueError(f"a = {a} must be <= 0.9")
    fig, ax = plt.subplots(figsize=(2, 1.5))
    ax.plot([0, 1], [a, b])
    return fig


def _visible(box):
    """The picture the browser shows: the selected child of each nested Stack."""
    node = box.children[2]
    while isinstance(node, widgets.Stack):
        node = node.children[node.selected_index]
    return node


def _image(node):
    return node if isinstance(node, widgets.Image) else node.children[0]


@pytest.mark.parametrize("workers", [1, 2])
def test_static_explorer_two_sliders_nested_stacks(workers):
    box = live.static_explorer(_toy, {"a": ex.gamma_slider(0.42, hi=0.8, desc="a"),
                                      "b": ex.zeta_slider(0.5)},
                               vary={"a": 3, "b": 4}, workers=workers)
    s1, s2 = box.children[0].children
    assert isinstance(s1, widgets.SelectionSlider) and len(s1.options) == 3
    assert len(s2.options) == 4
    outer = box.children[2]
    assert len(outer.children) == 3 and all(len(c.children) == 4 for c in outer.children)
    img = _image(_visible(box))
    assert f"cc-frame-a-{s1.value}-b-{s2.value}" in img._dom_classes
    assert s1.value == "0.42" and s2.value == "0.5"          # the initial values


def test_static_explorer_frames_differ_and_are_png_files():
    box = live.static_explorer(_toy, {"a": ex.gamma_slider(0.42, hi=0.8, desc="a")}, vary={"a": 3},
                               workers=1)
    imgs = box.children[2].children
    pngs = [_file(c) for c in imgs]
    assert all(p[:4] == b"\x89PNG" for p in pngs) and len(set(pngs)) == 3
    # the width of the picture as drawn (100 CSS px per inch), not of the URL
    assert [c.width for c in imgs] == [str(images.css_width(p, images.DPI)) for p in pngs]


def test_static_explorer_puts_no_picture_in_the_widget_state():
    box = live.static_explorer(_toy, {"a": ex.gamma_slider(0.42, hi=0.8, desc="a")}, vary={"a": 3},
                               workers=1)
    import base64

    from ipywidgets.embed import dependency_state

    # the state of the explorer and of every widget in it, as a page embeds it
    state = widgets.Widget.get_manager_state(widgets=[], drop_defaults=True)
    state["state"] = dependency_state(box, drop_defaults=True)
    assert len(json.dumps(state)) < 40_000
    buffers = [base64.b64decode(b["data"]) for m in state["state"].values()
               for b in m.get("buffers", ())]
    assert len(buffers) == 3 and not any(b.startswith(b"\x89PNG") for b in buffers)
    assert all(b.startswith(b"_static/explorer-files/") for b in buffers)


def test_frame_urls_are_relative_to_the_chapter_page(tmp_path):
    (tmp_path / "_config.yml").write_text("")
    (tmp_path / "_toc.yml").write_text("")
    (tmp_path / "book" / "part").mkdir(parents=True)
    assert live.files_url("f.png", tmp_path) == "_static/explorer-files/f.png"
    assert live.files_url("f.png", tmp_path / "book") == "../_static/explorer-files/f.png"
    assert live.files_url("f.png", tmp_path / "book" / "part") == \
        "../../_static/explorer-files/f.png"


def test_store_file_names_a_file_by_its_bytes(tmp_path):
    a = frames.store_file(b"one", ".png", str(tmp_path))
    assert a == frames.store_file(b"one", ".png", str(tmp_path))
    assert a != frames.store_file(b"two", ".png", str(tmp_path))
    assert (tmp_path / a).read_bytes() == b"one" and a.endswith(".png")
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        [a, frames.store_file(b"two", ".png", str(tmp_path))])          # no temporary left
    with pytest.raises(ValueError, match="suffix"):
        frames.store_file(b"x", "/../x", str(tmp_path))


def test_static_explorer_frozen_slider_is_text():
    box = live.static_explorer(_toy, {"a": ex.gamma_slider(0.42, hi=0.8, desc="a"),
                                      "b": ex.zeta_slider(0.5)}, vary={"a": 3}, workers=1)
    assert len(box.children[0].children) == 1
    assert "fixed here: ζ = 0.5" in box.children[1].value
    assert "precomputed: 3 values of a" in box.children[1].value


def test_static_explorer_extra_follows_the_slider():
    box = live.static_explorer(_toy, {"a": ex.gamma_slider(0.42, hi=0.8, desc="a")},
                               vary={"a": 3}, extra=lambda a, **_: f"a times 2 = {2 * a:.2f}",
                               workers=1)
    texts = [c.children[1].value for c in box.children[2].children]
    assert texts == ["<code>a times 2 = 0.02</code>", "<code>a times 2 = 0.84</code>",
                     "<code>a times 2 = 1.60</code>"]


def test_static_explorer_extra_audio_is_an_ogg_vorbis_file():
    from IPython.display import Audio

    def sound(a, **_):
        return Audio(np.sin(np.arange(2205) * a), rate=22050)

    box = live.static_explorer(_toy, {"a": ex.gamma_slider(0.42, hi=0.8, desc="a")},
                               vary={"a": 2}, extra=sound, workers=1)
    audios = [c.children[1] for c in box.children[2].children]
    assert all(isinstance(a, widgets.Audio) and not a.autoplay for a in audios)
    oggs = [_file(a) for a in audios]
    import soundfile
    assert all(soundfile.info(io.BytesIO(o)).samplerate == images.AUDIO_RATE for o in oggs)
    assert all(o[:4] == b"OggS" for o in oggs) and len(set(oggs)) == 2
    assert [bytes(a.value).decode().endswith(".ogg") for a in audios] == [True, True]


def test_static_explorer_labelled_sound_is_a_labelled_player_of_an_ogg_file():
    from clarinet_core.book.audio import audio_player

    def sound(a, **_):
        return audio_player(np.sin(np.arange(300) * a), label=f"Sound at a = {a}")

    box = live.static_explorer(_toy, {"a": ex.gamma_slider(0.42, hi=0.8, desc="a")},
                               vary={"a": 2}, extra=sound, workers=1)
    players = [c.children[1] for c in box.children[2].children]
    assert all(isinstance(p, widgets.HTML) for p in players)
    values = box.children[0].children[0].options
    for p, a in zip(players, values, strict=True):
        assert f"<figcaption>Sound at a = {a};" in p.value and "base64" not in p.value
        assert f'aria-label="Sound at a = {a};' in p.value
        src = re.search(r'<audio [^>]*src="([^"]+)"', p.value).group(1)
        assert src.startswith("_static/explorer-files/") and src.endswith(".ogg")
        assert Path(frames.files_dir(), src.rsplit("/", 1)[1]).read_bytes()[:4] == b"OggS"


def test_static_explorer_out_of_domain_frame_fails_the_build_naming_the_frame():
    # gamma_slider range [0.01, 0.99]: the toy raises above 0.9; in the static book
    # a frame that cannot be drawn is an error naming its parameters, not a picture
    with pytest.raises(frames.FrameError, match=r"a = 0\.99 of _toy.*must be <= 0\.9"):
        live.static_explorer(_toy, {"a": ex.gamma_slider(0.42, desc="a"),
                                    "b": ex.zeta_slider(0.5)}, vary={"a": 3},
                             workers=1, cache=False)


def test_static_explorer_failing_frame_in_a_worker_process_is_named():
    with pytest.raises(frames.FrameError, match=r"a = 0\.99, b = 0\.05 of _toy"):
        live.static_explorer(_toy, {"a": ex.gamma_slider(0.42, desc="a"),
                                    "b": ex.zeta_slider(0.5)}, vary={"a": 3, "b": 2},
                             workers=2, cache=False)


def test_compute_frames_can_still_draw_the_error_as_a_picture():
    out = frames.compute_frames(_toy, [{"a": 0.5}, {"a": 0.95}], workers=1, cache=False,
                                errors="picture")
    assert out[0][2] is None and "must be <= 0.9" in out[1][2]
    assert out[1][0][:4] == b"\x89PNG"


def test_failing_extra_fails_the_frame_too():
    def bad_extra(**kw):
        raise RuntimeError("no sound for this setting")

    with pytest.raises(frames.FrameError, match="a = 0.5 of _toy.*no sound"):
        frames.compute_frames(_toy, [{"a": 0.5}], extra=bad_extra, workers=1, cache=False)


def test_static_explorer_links_sliders_to_stacks_in_the_browser():
    box = live.static_explorer(_toy, {"a": ex.gamma_slider(0.42, hi=0.8, desc="a"),
                                      "b": ex.zeta_slider(0.5)},
                               vary={"a": 2, "b": 2}, workers=1)
    s1, s2 = box.children[0].children
    pairs = {(l.source[0].model_id, l.source[1], l.target[0].model_id, l.target[1])
             for l in box.links}
    outer = box.children[2]
    assert (s1.model_id, "index", outer.model_id, "selected_index") in pairs
    for inner in outer.children:
        assert (s2.model_id, "index", inner.model_id, "selected_index") in pairs


# ----------------------------------------------------------------- cache --
_CALLS = []


def counted(a=0.42):
    _CALLS.append(a)
    return _toy(a)


def test_frame_cache_reuses_frames_of_the_same_parameters(tmp_path):
    calls = _CALLS
    calls.clear()
    pts = [{"a": 0.1}, {"a": 0.2}]
    first = frames.compute_frames(counted, pts, workers=1, cache=str(tmp_path))
    again = frames.compute_frames(counted, pts, workers=1, cache=str(tmp_path))
    assert calls == [0.1, 0.2] and again == first


def test_frame_key_changes_with_the_parameters_and_the_extra():
    k = frames.frame_key(_toy, {"a": 0.1})
    assert k != frames.frame_key(_toy, {"a": 0.2})
    assert k != frames.frame_key(_toy, {"a": 0.1}, extra=lambda **kw: "x")
    assert k == frames.frame_key(_toy, {"a": 0.1})


# ------------------------------------------------------------ live mode --
def _pixels(png):
    from PIL import Image
    return np.asarray(Image.open(io.BytesIO(png)))


def _figure(module, name):
    import importlib
    return getattr(importlib.import_module(f"clarinet_core.book.figures.{module}"), name)


@pytest.mark.parametrize("module, name, first, then", [
    ("static", "fig_static_bifurcation", {"zeta": 0.3}, {"zeta": 0.5}),
    ("static", "fig_reed_and_map", {"zetas": 0.3, "gamma": 0.2}, {"zetas": 0.5, "gamma": 0.42}),
    ("series", "fig_perturbation_term_curves", {"zeta": 0.3}, {"zeta": 0.5}),   # symlog axes
    ("envelopes", "fig_base_curve", {"eps": 0.02}, {"eps": 0.05})])
def test_live_figure_redraws_into_the_kept_figure_as_a_new_one_would(module, name, first, then):
    f = _figure(module, name)
    lf = live.LiveFigure(f)
    lf.png(**first)
    kept = lf.fig
    again = lf.png(**then)
    assert lf.fig is kept
    fresh = live.LiveFigure(f).png(**then)
    assert np.array_equal(_pixels(again), _pixels(fresh))


def test_live_figure_is_not_left_in_pyplot():
    from clarinet_core.book.figures.static import fig_static_bifurcation as f

    before = plt.get_fignums()
    live.LiveFigure(f).png(zeta=0.5)
    assert plt.get_fignums() == before


_DATA_CALLS = []


def _count_data(a=0.5, n=1):
    _DATA_CALLS.append(a)
    return {"a": a, "n": n}


def _plot_n(data, ax=None):
    from clarinet_core.book.figures import axes_for
    fig, axes = axes_for(ax, data["n"], 1, width=2, height=2)
    for x in np.atleast_1d(axes):
        x.plot([0, 1], [0, data["a"]])
    return fig, axes


def test_live_figure_computes_the_data_of_a_parameter_set_once():
    from clarinet_core.book.figures import make_figure

    _DATA_CALLS.clear()
    lf = live.LiveFigure(make_figure(_count_data, _plot_n, "toy"))
    for a in (0.1, 0.2, 0.1, 0.2):
        lf.png(a=a)
    assert _DATA_CALLS == [0.1, 0.2]


def test_live_figure_draws_a_new_figure_when_the_layout_changes():
    from clarinet_core.book.figures import make_figure

    lf = live.LiveFigure(make_figure(_count_data, _plot_n, "toy"))
    lf.png(n=1)
    one = lf.fig
    lf.png(n=2)
    assert lf.fig is not one and len(lf.fig.axes) == 2


def test_live_figure_of_a_plain_function():
    png = live.LiveFigure(_toy).png(a=0.3)
    assert png[:4] == b"\x89PNG"


def test_fast_png_has_the_figure_size_at_the_dpi():
    fig = _toy()
    w, h = fig.get_size_inches()
    assert _pixels(images.fast_png(fig, dpi=50)).shape[:2] == (round(h * 50), round(w * 50))
    plt.close(fig)


def test_css_width_is_100_px_per_inch():
    # a 6.8-in figure drawn at DPI = 125 (1.25 device px per CSS px) is shown
    # 680 CSS px wide (issue 13: pictures at their display size, not enlarged)
    from clarinet_core.book.figures import new_figure
    fig, _ = new_figure(width=6.8, height=2.0)
    png = images.figure_png(fig, dpi=images.DPI)
    assert int.from_bytes(png[16:20], "big") == 850
    assert images.css_width(png, images.DPI) == 680


def test_css_width_rejects_non_png():
    with pytest.raises(ValueError, match="png"):
        images.css_width(b"GIF89a" + bytes(20), images.DPI)


# ---------------------------------------------------------------- prefetch --
def test_neighbours_of_a_log_slider_are_on_its_exponent_grid():
    # the browser moves a FloatLogSlider on min + k·step of the exponent: from
    # ε = 0.01 on the grid -3 + 0.5 k, the steps are 10^-2.5 and 10^-1.5
    s = widgets.FloatLogSlider(value=0.01, base=10, min=-3, max=-1, step=0.5)
    got = [kw["eps"] for kw in live.neighbours({"eps": s}, {"eps": 0.01})]
    assert got == pytest.approx([10 ** -2.5, 10 ** -1.5], rel=1e-11)


def test_neighbours_of_a_linear_slider_stop_at_its_ends():
    s = widgets.FloatSlider(value=0.9, min=0.34, max=0.9, step=0.01)
    assert [kw["g"] for kw in live.neighbours({"g": s}, {"g": 0.9})] == [0.89]


def test_neighbours_of_a_selection_are_the_next_options():
    s = widgets.SelectionSlider(options=[("a", 1), ("b", 2), ("c", 3)], value=1)
    assert live.neighbours({"k": s}, {"k": 1, "fixed": 0}) == [{"k": 2, "fixed": 0}]


def test_the_slider_moved_last_comes_first_in_its_direction():
    a = widgets.IntSlider(value=5, min=0, max=10, step=1)
    b = widgets.IntSlider(value=5, min=0, max=10, step=1)
    got = live.neighbours({"a": a, "b": b}, {"a": 5, "b": 5}, moved=("b", 4))
    assert got[:2] == [{"a": 5, "b": 6}, {"a": 5, "b": 4}]


def test_a_prefetched_step_only_redraws():
    from clarinet_core.book.figures import make_figure

    _DATA_CALLS.clear()
    lf = live.LiveFigure(make_figure(_count_data, _plot_n, "toy"))
    lf.png(a=0.1)
    lf.prefetch([{"a": 0.2}, {"a": 0.1}]).join()
    assert _DATA_CALLS == [0.1, 0.2]            # 0.1 was kept: not recomputed
    lf.png(a=0.2)
    assert _DATA_CALLS == [0.1, 0.2]            # the step found its data


def _fails_above(a=0.5, n=1):
    if a > 0.5:
        raise ValueError("a = 0.6 is outside the valid range (0, 0.5]")
    return {"a": a, "n": n}


def test_a_neighbour_outside_the_domain_is_skipped_and_raises_when_reached():
    from clarinet_core.book.figures import make_figure

    lf = live.LiveFigure(make_figure(_fails_above, _plot_n, "toy"))
    lf.prefetch([{"a": 0.6}, {"a": 0.4}]).join()
    assert lf.cached(a=0.4) and not lf.cached(a=0.6)
    with pytest.raises(ValueError, match="valid range"):
        lf.png(a=0.6)


def test_a_float_from_the_browser_finds_the_value_computed_here():
    # 12 significant digits in the key: 10**-1.5 computed in another order
    from clarinet_core.book.figures import make_figure

    lf = live.LiveFigure(make_figure(_count_data, _plot_n, "toy"))
    lf.prefetch([{"a": float(f"{10 ** -1.5:.12g}")}]).join()
    assert lf.cached(a=math.pow(10, -1.5))


def test_the_nearest_kept_set_is_the_closest_in_log_distance():
    # kept a = 0.1, 0.2, 0.4; 0.25 is nearest to 0.2 (|ln 0.25/0.2| = 0.22
    # against |ln 0.4/0.25| = 0.47); another n is not comparable at all
    from clarinet_core.book.figures import make_figure

    lf = live.LiveFigure(make_figure(_count_data, _plot_n, "toy"))
    for a in (0.1, 0.2, 0.4):
        lf.data(a=a)
    assert lf.nearest({"a": 0.25, "n": 1}) is None       # keywords differ from those kept
    assert lf.nearest({"a": 0.25}) == {"a": 0.2}
    # a coordinate in slider steps: on a linear slider 0.25 is nearest to 0.2 too,
    # and 0.33 to 0.4 (0.07 against 0.13)
    assert lf.nearest({"a": 0.33}, lambda k, v: v / 0.01) == {"a": 0.4}


def test_a_refinement_passes_on_its_picture_unless_superseded():
    import threading
    from clarinet_core.book.figures import make_figure

    lf = live.LiveFigure(make_figure(_count_data, _plot_n, "toy"))
    lf.png(a=0.1)
    got = []
    lf.refine({"a": 0.3}, lambda png, exc: got.append((png, exc))).join()
    assert got and got[0][1] is None and got[0][0][:8] == b"\x89PNG\r\n\x1a\n"
    assert lf.cached(a=0.3)
    # superseded: computed and kept, not passed on
    gate = threading.Event()

    def slow(a=0.5, n=1):
        gate.wait(10)
        return {"a": a, "n": n}

    lf2 = live.LiveFigure(make_figure(slow, _plot_n, "toy"))
    late = []
    t = lf2.refine({"a": 0.2}, lambda png, exc: late.append(png))
    lf2.cancel()
    gate.set()
    t.join()
    assert late == [] and lf2.cached(a=0.2)


def test_a_kept_set_is_read_while_another_is_computed():
    import threading
    from clarinet_core.book.figures import make_figure

    gate = threading.Event()

    def slow_above(a=0.5, n=1):
        if a > 0.5:
            gate.wait(10)
        return {"a": a, "n": n}

    lf = live.LiveFigure(make_figure(slow_above, _plot_n, "toy"))
    lf.png(a=0.1)
    t = lf.refine({"a": 0.9}, lambda png, exc: None)
    try:
        # the computation of a = 0.9 holds the computing lock; the kept
        # a = 0.1 is drawn all the same (before, this waited for it)
        assert lf.png(a=0.1)[:4] == b"\x89PNG"
        assert t.is_alive()
    finally:
        gate.set()
        t.join()


def test_a_refined_picture_reports_the_time_of_its_data():
    # the data is computed before the drawing: its seconds are the picture's
    # "data" timing (png() alone would find it kept and report about 0)
    import time as _time
    from clarinet_core.book.figures import make_figure

    def slow(a=0.5, n=1):
        _time.sleep(0.05)
        return {"a": a, "n": n}

    lf = live.LiveFigure(make_figure(slow, _plot_n, "toy"))
    lf.refine({"a": 0.3}, lambda png, exc: None).join()
    assert lf.timings["data"] >= 0.05
