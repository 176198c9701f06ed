"""Sounds of the book's pages as Ogg Vorbis files, not WAV inside the page.

A chapter's sound player (``clarinet_core.book.audio.LabelledAudio``, an
``<audio>`` with a ``<source src="data:audio/wav;base64,...">``) carries its
WAV inside the page, which is what JupyterLab needs; in the HTML book that
makes the page heavy and slow to paint.  When a page is written, each such
WAV becomes an Ogg Vorbis file of ``_static/page-sounds/`` (named by the hash of
its bytes; :func:`clarinet_core.book.images.compact_ogg`, at the explorers'
rate, which keeps what the sounds' 3 kHz low-pass leaves), the ``<source>``
points to it, and the player reads only the sound's
duration until the reader plays it (``preload="metadata"``).
"""
from __future__ import annotations

import base64
import re
from pathlib import Path

from clarinet_core.book.frames import store_file
from clarinet_core.book.images import compact_ogg

#: folder of the built book's ``_static/`` holding the pages' sounds
SOUNDS_DIR = "page-sounds"

_WAV_SOURCE = re.compile(
    r'(?P<audio><audio\b(?P<attrs>[^>]*)>\s*)'
    r'<source src="data:audio/(?:wav|x-wav);base64,(?P<data>[A-Za-z0-9+/=\s]+)" '
    r'type="audio/(?:wav|x-wav)"\s*/?>')


def ogg_sources(body, write, url):
    """``body`` (HTML) with every embedded WAV ``<source>`` replaced by an Ogg
    Vorbis one: ``write(ogg_bytes)`` stores a file and returns its name,
    ``url(name)`` its URL from the page."""
    def sub(m):
        ogg = compact_ogg(base64.b64decode(m.group("data")))
        attrs = m.group("attrs")
        if "preload=" not in attrs:
            attrs += ' preload="metadata"'
        return (f'<audio{attrs}>\n<source src="{url(write(ogg))}" type="audio/ogg" />')
    return _WAV_SOURCE.sub(sub, body)


def convert_page_sounds(app, pagename, templatename, context, doctree):
    if app.builder is None or app.builder.format != "html" or "body" not in context:
        return
    if "data:audio/" not in context["body"]:
        return
    dest = Path(app.builder.outdir) / "_static" / SOUNDS_DIR
    pathto = context["pathto"]
    context["body"] = ogg_sources(
        context["body"], lambda ogg: store_file(ogg, ".ogg", str(dest)),
        lambda name: pathto(f"_static/{SOUNDS_DIR}/{name}", 1))


def setup(app):
    app.connect("html-page-context", convert_page_sounds)
    return {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}
