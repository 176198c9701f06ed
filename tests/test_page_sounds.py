"""Tests of book/_ext/page_sounds.py (the chapters' sound players as Ogg Vorbis
files) and book/_ext/lazy_images.py (figures loaded near the reader)."""
import io
import sys
from pathlib import Path

import numpy as np
from docutils import nodes

from clarinet_core.book.audio import audio_player

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "book" / "_ext"))
import lazy_images  # book/_ext is not a package: imported from its folder
import page_sounds


def test_an_embedded_wav_becomes_an_ogg_file_and_keeps_its_label():
    import soundfile

    player = audio_player(np.sin(np.arange(400) * 0.3), label="the attack")._repr_html_()
    assert "data:audio/wav;base64," in player
    files = {}

    def write(ogg):
        files[f"{len(files)}.ogg"] = ogg
        return f"{len(files) - 1}.ogg"

    out = page_sounds.ogg_sources(f"<p>before</p>{player}<p>after</p>", write,
                                  lambda n: f"../_static/page-sounds/{n}")
    assert "base64" not in out and out.startswith("<p>before</p>") and out.endswith("</p>")
    assert '<source src="../_static/page-sounds/0.ogg" type="audio/ogg" />' in out
    assert 'aria-label="the attack; ' in out and "<figcaption>the attack; " in out
    assert 'preload="metadata"' in out
    info = soundfile.info(io.BytesIO(files["0.ogg"]))
    assert info.format == "OGG" and info.subtype == "VORBIS"
    assert len(files["0.ogg"]) < len(player) / 4


def test_a_page_without_embedded_sound_is_unchanged():
    body = '<audio controls src="x.ogg"></audio><img src="a.png">'
    assert page_sounds.ogg_sources(body, None, None) == body


def test_images_are_lazy_unless_told_otherwise():
    doc = nodes.document(None, None)
    a, b = nodes.image(uri="a.png"), nodes.image(uri="b.png", loading="embed")
    doc += [a, b]
    lazy_images.lazy_images(None, doc, "page")
    assert a["loading"] == "lazy" and b["loading"] == "embed"
