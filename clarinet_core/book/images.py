"""Pictures and sounds as the book stores them: PNG, WAV and Ogg Vorbis encoding.

The book shows :data:`PX_PER_INCH` CSS pixels per figure inch.  Static
figures, explorer frames and live explorer pictures are encoded here: a
matplotlib figure to PNG (:func:`figure_png`, :func:`fast_png`, :func:`rgba_png`),
a palette PNG (:func:`compact_png`; :func:`frame_png` draws a precomputed
picture straight into one), a resampled WAV (:func:`compact_wav`) and the
sound of an explorer frame as Ogg Vorbis (:func:`compact_ogg`), a format every current
browser plays, about ten times smaller than the WAV.
"""
from __future__ import annotations

import io
import math
import wave

import numpy as np

__all__ = ["PX_PER_INCH", "FRAME_SCALE", "DPI", "COLORS", "AUDIO_RATE", "LIVE_DPI",
           "AUDIO_QUALITY", "css_width", "compact_png", "compact_wav", "compact_ogg",
           "fast_png", "rgba_png", "figure_png", "frame_png",
           "render_png"]

#: CSS pixels per figure inch in the book — the inline backend and the
#: explorers draw at this scale (hi-dpi outputs carry twice as many device
#: pixels, shown at this size).
PX_PER_INCH = 100
#: device pixels per CSS pixel of the precomputed pictures — drawn at 1.25 times
#: the size they are shown at (sharper on hi-dpi screens, never enlarged;
#: 1.25 rather than 2 keeps the frame files, fetched one by one, small)
FRAME_SCALE = 1.25


#: resolution of the precomputed pictures (the book's 100 CSS px per inch,
#: :data:`clarinet_core.book.figures._style.PX_PER_INCH`, times :data:`FRAME_SCALE`)
DPI = 125


#: palette size of the precomputed pictures
COLORS = 32


#: sample rate of the precomputed audio (Hz)
AUDIO_RATE = 11025

#: Vorbis quality of the precomputed audio, from 0 (smallest) to 1 (best), the
#: complement of libsndfile's ``compression_level``
AUDIO_QUALITY = 0.4


def css_width(png, dpi):
    """Width in CSS pixels at which a PNG drawn at ``dpi`` is shown: the book
    draws 100 CSS px per figure inch (``_style.PX_PER_INCH``)."""
    if png[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("png must be PNG bytes")
    width_px = int.from_bytes(png[16:20], "big")          # IHDR width
    return round(width_px * PX_PER_INCH / dpi)


def _palette_png(im, colors):
    from PIL import Image

    q = im.convert("RGB").quantize(colors=colors, method=Image.Quantize.MEDIANCUT,
                                   dither=Image.Dither.NONE)
    out = io.BytesIO()
    q.save(out, format="PNG", optimize=True)
    return out.getvalue()


def compact_png(png, colors=COLORS):
    """A PNG re-encoded with a palette of ``colors`` colours (no dithering), optimised."""
    from PIL import Image

    out = _palette_png(Image.open(io.BytesIO(png)), colors)
    return out if len(out) < len(png) else png


#: Agg renderers kept in this process, by (width, height, dpi), for :func:`frame_png`
_RENDERERS: dict = {}


def frame_png(fig, dpi=DPI, colors=COLORS):
    """The palette PNG of a precomputed picture: the bytes of
    ``compact_png(figure_png(fig, dpi), colors)`` for a figure whose palette PNG
    is the smaller, without encoding and decoding the full-colour PNG between.

    The figure (closed after) is drawn into an Agg renderer this process keeps
    for its size, with the glyphs of its texts kept (as the live explorers keep
    them, :class:`clarinet_core.book.live.LiveFigure`): the
    frames of an explorer share their size, tick labels and axis labels, which
    matplotlib then lays out and rasterises once (its text and mathtext caches
    hold per renderer).  A renderer is cleared before each drawing.
    """
    import matplotlib.pyplot as plt
    from matplotlib.backends.backend_agg import FigureCanvasAgg, RendererAgg
    from PIL import Image

    try:
        fig.set_dpi(dpi)
        canvas = FigureCanvasAgg(fig)
        w, h = canvas.get_width_height(physical=True)
        key = (w, h, fig.dpi)
        renderer = _RENDERERS.get(key)
        if renderer is None:
            if len(_RENDERERS) >= 8:
                _RENDERERS.pop(next(iter(_RENDERERS)))
            renderer = _RENDERERS[key] = RendererAgg(w, h, fig.dpi)
            _cache_texts(renderer)
        # the canvas draws into the kept renderer (FigureCanvasAgg.get_renderer
        # reuses the renderer it holds for its key; with another key it makes
        # one of its own, and the picture is the same)
        canvas.renderer, canvas._lastKey = renderer, key
        canvas.draw()
        im = Image.frombuffer("RGBA", canvas.get_width_height(physical=True),
                              canvas.buffer_rgba(), "raw", "RGBA", 0, 1)
        return _palette_png(im, colors)
    finally:
        plt.close(fig)


def compact_wav(wav, rate=AUDIO_RATE):
    """A 16-bit mono WAV resampled to ``rate`` Hz when its rate is an integer multiple
    of it (the mean of each block of samples: a box low-pass before decimation)."""
    with wave.open(io.BytesIO(wav)) as w:
        ch, width, fr, n = w.getnchannels(), w.getsampwidth(), w.getframerate(), w.getnframes()
        data = w.readframes(n)
    if ch != 1 or width != 2 or fr <= rate or fr % rate:
        return wav
    k = fr // rate
    s = np.frombuffer(data, dtype="<i2").astype(np.float64)
    s = s[:len(s) // k * k].reshape(-1, k).mean(axis=1)
    out = io.BytesIO()
    with wave.open(out, "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes(np.round(s).astype("<i2").tobytes())
    return out.getvalue()


def compact_ogg(wav, rate=AUDIO_RATE, quality=AUDIO_QUALITY):
    """A WAV as mono Ogg Vorbis bytes at ``rate`` Hz (resampled as by
    :func:`compact_wav`) and Vorbis quality ``quality`` (0 to 1)."""
    import soundfile

    if not 0 <= quality <= 1:
        raise ValueError(f"quality = {quality!r} must be between 0 and 1")
    data, fr = soundfile.read(io.BytesIO(compact_wav(wav, rate)), dtype="float32",
                              always_2d=True)
    out = io.BytesIO()
    soundfile.write(out, data.mean(axis=1), fr, format="OGG", subtype="VORBIS",
                    compression_level=1.0 - quality)
    return out.getvalue()


#: resolution of the live explorers' pictures — 1 device pixel per CSS pixel
#: (the book's 100 px per inch), shown at their own size
LIVE_DPI = 100


def rgba_png(rgba, compress_level=1):
    """PNG bytes of an RGBA image (``(height, width, 4)`` uint8 array, or a buffer
    of that shape such as an Agg canvas's ``buffer_rgba()``), 8-bit RGBA, every
    row of filter type 0 (none), one zlib stream at level ``compress_level``.

    Pillow chooses a filter for each row, which costs about twice the
    compression itself at level 1 for a figure (large flat areas, where
    filtering gains nothing): written here, the PNG of a 680 × 350 figure takes
    about 3 ms instead of 8, and is no larger.
    """
    import struct
    import zlib

    a = np.asarray(rgba)
    if a.ndim != 3 or a.shape[2] != 4 or a.dtype != np.uint8:
        raise ValueError(f"rgba must be a (height, width, 4) uint8 array, got {a.shape} {a.dtype}")
    h, w = a.shape[:2]
    rows = np.zeros((h, 1 + 4 * w), dtype=np.uint8)         # a 0 (filter type) per row
    rows[:, 1:] = a.reshape(h, 4 * w)

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    ihdr = struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)       # 8 bits, RGBA, no interlace
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr)
            + chunk(b"IDAT", zlib.compress(rows.tobytes(), compress_level)) + chunk(b"IEND", b""))


def fast_png(fig, dpi=None, compress_level=1, drawn=False):
    """PNG bytes of ``fig`` (kept open): one Agg draw, then :func:`rgba_png` at zlib
    level ``compress_level`` (level 1 encodes several times faster than
    matplotlib's default 6, for a PNG a little larger: the picture goes to the
    browser on the same machine).

    ``drawn=True``: the figure's Agg canvas already holds the picture (drawn by
    :func:`clarinet_core.book.live.draw_with_background`); only encode it.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if dpi is not None and fig.dpi != dpi:
        fig.set_dpi(dpi)
    canvas = fig.canvas if isinstance(fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)
    if not drawn:
        canvas.draw()
    return rgba_png(canvas.buffer_rgba(), compress_level)


def figure_png(fig, dpi=80):
    """PNG bytes of a matplotlib figure (the figure is closed)."""
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    plt.close(fig)
    return buf.getvalue()


def render_png(fig_func, dpi=80, **kwargs):
    """Draw ``fig_func(**kwargs)`` and return the PNG bytes (figure closed)."""
    return figure_png(fig_func(**kwargs), dpi=dpi)


#: rcParams that change how a text's glyphs are laid out and rasterised
_TEXT_RC = ("text.hinting", "text.hinting_factor", "text.kerning_factor", "text.antialiased",
            "mathtext.fontset", "mathtext.default", "mathtext.fallback")


def _cache_texts(renderer, size=4096):
    """Keep the glyph bitmaps of the texts ``renderer`` (an Agg renderer) draws,
    by text, font, angle, resolution and exact position: a text drawn again at
    the same place (a legend entry, a title, an axis label after a slider
    step) is composited from them without laying it out and rasterising its
    glyphs again.  The colour is applied at each drawing.  The bitmaps are
    those matplotlib's ``RendererAgg.draw_text`` makes (its glyph loop, as of
    matplotlib 3.11), so the pixels are the same; with another renderer
    nothing is cached.  Installed once per renderer; returns whether it is."""
    import collections

    import matplotlib
    from matplotlib.backends import backend_agg

    if "draw_text" in vars(renderer):
        return True
    if not hasattr(renderer, "_draw_text_glyphs_and_boxes"):
        return False
    store = collections.OrderedDict()
    draw_text = renderer.draw_text
    rc = matplotlib.rcParams

    def glyphs_of(gc, x, y, s, prop, angle, ismath, mtext):
        """[(bitmap, left, bottom)] of the text's glyphs and its boxes (mathtext rules)."""
        flags = backend_agg.get_hinting_flag()
        if ismath:
            parse = renderer.mathtext_parser.parse(s, renderer.dpi, prop,
                                                   antialiased=gc.get_antialiased())
            glyphs = [(font, size, glyph_index, 0, 1, dx, dy)
                      for font, size, _char, glyph_index, dx, dy in parse.glyphs]
            boxes = list(parse.rects)
        else:
            font = renderer._prepare_font(prop)
            items = font._layout(
                s, flags=flags,
                features=mtext.get_fontfeatures() if mtext is not None else None,
                language=mtext.get_language() if mtext is not None else None)
            size = prop.get_size_in_points()
            glyphs = [(item.ft_object, size, item.glyph_index, 0, 1, item.x, item.y)
                      for item in items]
            boxes = []
        cos, sin = math.cos(math.radians(angle)), math.sin(math.radians(angle))
        mode = (backend_agg.RenderMode.NORMAL if gc.get_antialiased()
                else backend_agg.RenderMode.MONO)
        out = []
        for font, size, glyph_index, slant, extend, dx, dy in glyphs:   # as matplotlib
            font.set_size(size, renderer.dpi)
            font._set_transform(
                (0x10000 * np.array([[cos, -sin], [sin, cos]])
                 @ [[extend, extend * slant], [0, 1]]).round().astype(int),
                [round(0x40 * (x + dx * cos - dy * sin)),
                 round(0x40 * (renderer.height - y + dx * sin + dy * cos))])
            bitmap = font._render_glyph(glyph_index, flags, mode)
            buffer = np.array(bitmap.buffer, copy=True)
            if not gc.get_antialiased():
                buffer *= 0xff
            out.append((buffer, bitmap.left, int(renderer.height) - bitmap.top + buffer.shape[0]))
        return out, boxes

    def cached_draw_text(gc, x, y, s, prop, angle, ismath=False, mtext=None):
        if ismath == "TeX":
            return draw_text(gc, x, y, s, prop, angle, ismath=ismath, mtext=mtext)
        key = (s, hash(prop), angle, bool(ismath), gc.get_antialiased(), renderer.dpi,
               renderer.height, x, y, tuple(repr(rc[k]) for k in _TEXT_RC),
               repr(mtext.get_fontfeatures()) if mtext is not None else None,
               repr(mtext.get_language()) if mtext is not None else None)
        hit = store.get(key)
        if hit is None:
            hit = store[key] = glyphs_of(gc, x, y, s, prop, angle, ismath, mtext)
            if len(store) > size:
                store.popitem(last=False)
        else:
            store.move_to_end(key)
        bitmaps, boxes = hit
        for buffer, left, bottom in bitmaps:
            renderer._renderer.draw_text_image(buffer, left, bottom, 0, gc)
        if boxes:
            renderer._draw_text_glyphs_and_boxes(gc, x, y, angle, (), boxes)

    renderer.draw_text = cached_draw_text
    return True
