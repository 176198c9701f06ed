"""Tests of book/_ext/explorer_frames.py: the explorers' pictures and sounds that
the built pages name are copied into ``_static/explorer-files/``, and a frame a
page names but the build cannot find fails the build."""
import json
import sys
from pathlib import Path
from types import SimpleNamespace

import matplotlib

matplotlib.use("Agg")
import ipywidgets as widgets
import matplotlib.pyplot as plt
import pytest
from ipywidgets.embed import dependency_state
from sphinx.errors import ExtensionError

from clarinet_core.book import explorer as ex
from clarinet_core.book import frames, live

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "book" / "_ext"))
import explorer_frames  # book/_ext is not a package: imported from its folder


def _toy(a=0.42):
    fig, ax = plt.subplots(figsize=(2, 1.5))
    ax.plot([0, 1], [a, 1 - a])
    return fig


@pytest.fixture
def book(tmp_path, monkeypatch):
    """A book root (``_config.yml``, ``_toc.yml``) whose chapter folder ``book/`` is
    the current folder, as when Jupyter Book runs a chapter; frames go to
    ``store/``, the built book to ``html/``."""
    for f in ("_config.yml", "_toc.yml"):
        (tmp_path / f).write_text("")
    (tmp_path / "book").mkdir()
    monkeypatch.chdir(tmp_path / "book")
    monkeypatch.setattr(frames, "cache_dir", lambda: None)
    monkeypatch.setattr(frames, "files_dir", lambda: str(tmp_path / "store"))
    monkeypatch.setattr(explorer_frames, "files_dir", lambda: str(tmp_path / "store"))
    return tmp_path


def _page(box, path):
    """Write an HTML page holding the widget state of ``box`` as myst-nb does."""
    state = widgets.Widget.get_manager_state(widgets=[], drop_defaults=True)
    state["state"] = dependency_state(box, drop_defaults=True)
    body = json.dumps(state).replace("</script>", r"<\/script>")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f'<html><head><script type="application/vnd.jupyter.widget-state+json">'
                    f"{body}</script></head><body></body></html>", encoding="utf-8")


def _app(out):
    return SimpleNamespace(builder=SimpleNamespace(format="html", outdir=str(out)))


def _explorer():
    return live.static_explorer(_toy, {"a": ex.gamma_slider(0.42, hi=0.8, desc="a")},
                                vary={"a": 3}, workers=1)


def test_the_frames_a_page_names_are_copied_and_no_other(book):
    _page(_explorer(), book / "html" / "book" / "ch.html")
    frames.store_file(b"a frame of an older build", ".png")
    explorer_frames.copy_explorer_files(_app(book / "html"), None)
    copied = sorted(p.name for p in (book / "html" / "_static" / "explorer-files").iterdir())
    assert len(copied) == 3 and all(n.endswith(".png") for n in copied)
    assert len(list((book / "store").iterdir())) == 4
    for n in copied:
        assert (book / "html" / "_static" / "explorer-files" / n).read_bytes()[:4] == \
            b"\x89PNG"


def test_the_sounds_of_labelled_players_are_copied(book):
    import numpy as np

    from clarinet_core.book.audio import audio_player

    box = live.static_explorer(_toy, {"a": ex.gamma_slider(0.42, hi=0.8, desc="a")},
                               vary={"a": 2}, workers=1,
                               extra=lambda a, **_: audio_player(np.sin(np.arange(300) * a),
                                                                 label=f"a = {a}"))
    _page(box, book / "html" / "book" / "ch.html")
    explorer_frames.copy_explorer_files(_app(book / "html"), None)
    copied = sorted(p.suffix for p in (book / "html" / "_static" / "explorer-files").iterdir())
    assert copied == [".ogg", ".ogg", ".png", ".png"]


def test_a_missing_frame_file_fails_the_build(book):
    _page(_explorer(), book / "html" / "book" / "ch.html")
    victim = min((book / "store").iterdir())
    victim.unlink()
    with pytest.raises(ExtensionError, match="not in .*store"):
        explorer_frames.copy_explorer_files(_app(book / "html"), None)


def test_a_url_that_misses_static_from_its_page_fails_the_build(book):
    # the chapter's page one folder deeper than the notebook was run: its
    # ../_static/ is not the book's
    _page(_explorer(), book / "html" / "book" / "deeper" / "ch.html")
    with pytest.raises(ExtensionError, match="resolves to 'book/_static/explorer-files/"):
        explorer_frames.copy_explorer_files(_app(book / "html"), None)


def test_nothing_is_copied_after_a_failed_build(book):
    _page(_explorer(), book / "html" / "book" / "ch.html")
    explorer_frames.copy_explorer_files(_app(book / "html"), RuntimeError("a failed build"))
    assert not (book / "html" / "_static").exists()
