"""The pictures and sounds of the static explorers, copied into the book.

In the HTML book an explorer's frames are files, fetched by the browser when
a slider reaches them (``clarinet_core.book.live``): each ``Image`` or
``Audio`` widget of format ``"url"``, and each labelled sound player (an
``HTML`` widget with an ``<audio src=...>``), names a file of
``_static/explorer-files/``, relative to its page.  The kernel that ran the
chapter wrote these files into ``clarinet_core.book.frames.files_dir()``
(``CLARINET_CACHE_DIR``, shared by every build of a clone), which also holds
the frames of older builds.  Once the pages are written, this extension reads
the widget state of every page (the JSON a browser reads), and copies into
``_static/explorer-files/`` exactly the files the pages name.

The build fails when a page names a file that is not there, or names it by a
URL that does not resolve to ``_static/explorer-files/`` from that page: a
book with a missing frame would show a broken picture, offline or not.
"""
from __future__ import annotations

import base64
import html
import json
import posixpath
import re
import shutil
from pathlib import Path

from sphinx.errors import ExtensionError
from sphinx.util import logging

from clarinet_core.book.frames import files_dir
from clarinet_core.book.live import FILES_URL_DIR

logger = logging.getLogger(__name__)

# the widget state of a page, as myst-nb writes it into the page's head (a
# "</script>" inside the JSON is written "<\/script>")
_STATE = re.compile(r'<script[^>]*type="application/vnd\.jupyter\.widget-state\+json"[^>]*>'
                    r"(.*?)</script>", re.DOTALL)
_MEDIA = {"ImageModel", "AudioModel"}
# a URL of an explorer file inside the HTML of a widget (an <audio src="...">)
_IN_HTML = re.compile(r"""[^\s"'<>=]*""" + re.escape(FILES_URL_DIR) + r"""/[^\s"'<>]+""")


def _urls(state):
    """The URLs of explorer files in a widget state (``{"state": {model_id:
    {"model_name", "state", "buffers"}}}``): the value of each ``Image`` and
    ``Audio`` of format ``"url"``, and those inside the value of other widgets
    (an ``HTML`` widget's ``<audio src=...>``)."""
    for model in state.get("state", {}).values():
        st = model.get("state", {})
        value = st.get("value")
        if model.get("model_name") in _MEDIA:
            if st.get("format") != "url":
                continue
            for buf in model.get("buffers", ()):
                if buf.get("path") == ["value"]:
                    data = buf["data"]
                    value = base64.b64decode(data) if buf.get("encoding") == "base64" else data
            if isinstance(value, bytes | bytearray):
                value = bytes(value).decode("utf-8")
            if isinstance(value, str) and value:
                yield value
        elif isinstance(value, str):
            yield from (html.unescape(u) for u in _IN_HTML.findall(value))


def page_files(page: str, text: str):
    """Names of the explorer files that the page ``page`` (its path in the built
    book, ``book/08_example_below.html``) of HTML ``text`` names; raises
    :class:`~sphinx.errors.ExtensionError` for a URL that does not resolve to
    ``_static/explorer-files/`` from that page."""
    names = set()
    for m in _STATE.finditer(text):
        state = json.loads(m.group(1))
        for url in _urls(state):
            if f"{FILES_URL_DIR}/" not in url:
                continue
            target = posixpath.normpath(posixpath.join(posixpath.dirname(page), url))
            name = posixpath.basename(target)
            if target != f"_static/{FILES_URL_DIR}/{name}":
                raise ExtensionError(
                    f"{page}: an explorer frame at {url!r} resolves to {target!r}, not to "
                    f"_static/{FILES_URL_DIR}/ (clarinet_core.book.live.files_url)")
            names.add(name)
    return names


def copy_explorer_files(app, exception):
    if exception is not None or app.builder is None or app.builder.format != "html":
        return
    out = Path(app.builder.outdir)
    names = set()
    for page in sorted(out.rglob("*.html")):
        rel = page.relative_to(out).as_posix()
        if rel.startswith("_static/"):
            continue
        names |= page_files(rel, page.read_text(encoding="utf-8"))
    source = Path(files_dir())
    missing = sorted(n for n in names if not (source / n).is_file())
    if missing:
        raise ExtensionError(
            f"{len(missing)} explorer frame file(s) named by the pages are not in {source} "
            f"(the folder the chapters' kernels write them to), e.g. {missing[0]}")
    dest = out / "_static" / FILES_URL_DIR
    dest.mkdir(parents=True, exist_ok=True)
    for n in sorted(names):
        shutil.copyfile(source / n, dest / n)
    logger.info(f"explorer frames: {len(names)} files copied to _static/{FILES_URL_DIR}/")


def setup(app):
    app.connect("build-finished", copy_explorer_files)
    return {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}
