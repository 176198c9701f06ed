"""The explorers of the built HTML book answer their sliders with no kernel.

chromium (offline, see conftest) visits every page of ``_toc.yml``.  Every
explorer of a chapter must be a static one (class ``cc-static-explorer``,
built by ``clarinet_core.book.live`` because ``make html`` sets
``CLARINET_STATIC_EXPLORERS=1``) and say so in its mode line.  For each
static explorer and each of its sliders, as a reader would: focus the slider
handle, press the arrow key; then

* the slider's readout changed;
* the visible picture changed (another ``src``), has loaded, and is the
  precomputed frame of the values the sliders now show: its CSS class
  ``cc-frame-<keyword>-<value>-...`` (``clarinet_core.book.grids.frame_class``)
  is built from the readouts of all the explorer's sliders;
* the picture shown before the key press was the frame of the readouts
  before it (the initial position);
* a sound or numbers under the picture are part of the frame shown.

Also: each page's HTML file <= 2 MB (the pictures and sounds are files of
their own, fetched when a slider reaches them; what a page fetches before a
slider moves is ``test_light_pages.py``); the whole ``_build/html`` <= 60 MB
(48 MB when this budget was set), holding the frame files that the pages
name and no other.

Waits are on conditions with timeouts (no sleeps).
"""
from __future__ import annotations

import json
import re

import pytest

from conftest import ROOT, toc_pages

pytestmark = pytest.mark.browser

PAGES = toc_pages()
WAIT_MS = 30_000
_EXPLORER_CALL = re.compile(r"^(?:\w+\s*=\s*)?explorer\(", re.M)


def _explorers_in_source(page: str) -> int:
    nb = ROOT / f"{page}.ipynb"
    if not nb.is_file():
        return 0
    cells = json.loads(nb.read_text(encoding="utf-8"))["cells"]
    return sum(len(_EXPLORER_CALL.findall("".join(c["source"])))
               for c in cells if c["cell_type"] == "code")


JS_WIDGETS_RENDERED = """() => [...document.querySelectorAll(
    'script[type="application/vnd.jupyter.widget-view+json"]')]
    .every(s => s.parentElement.querySelector('.jupyter-widgets'))"""

# state of explorer k: its sliders (keyword from the class cc-slider-<kw>,
# readout) and the visible frame (its cc-frame-... class, src, loaded)
JS_STATE = r"""(k) => {
  const ex = document.querySelectorAll('.cc-static-explorer')[k];
  const sliders = [...ex.querySelectorAll('.cc-static-slider')].map(s => ({
      name: [...s.classList].find(c => c.startsWith('cc-slider-')).slice('cc-slider-'.length),
      readout: (s.querySelector('.widget-readout') || {}).textContent}));
  const imgs = [...ex.querySelectorAll('img.cc-frame')].filter(i => i.offsetParent !== null);
  const mode = ex.querySelector('.cc-mode');
  // what is shown under the picture (audio player, numbers): in the frame's box
  const box = imgs.length ? imgs[0].parentElement.closest('.widget-vbox') : null;
  const below = box && box !== ex ? [...box.querySelectorAll('audio, .widget-html')].map(
      e => e.tagName === 'AUDIO' ? 'audio' : e.textContent.slice(0, 200)) : [];
  return {sliders, mode: mode ? mode.textContent : null, n_visible: imgs.length, below,
          frame: imgs.length ? [...imgs[0].classList].filter(
              c => c.startsWith('cc-frame-') && c !== 'cc-frame-error') : [],
          src: imgs.length ? imgs[0].src : null,
          loaded: imgs.length ? imgs[0].complete && imgs[0].naturalWidth > 0 : false};
}"""


def _expected(state) -> str:
    return "cc-frame-" + "-".join(f"{s['name']}-{s['readout']}" for s in state["sliders"])


@pytest.mark.parametrize("page_name", PAGES)
def test_static_explorers_answer_their_sliders(browser, book_server, page_name):
    from playwright.sync_api import TimeoutError as PWTimeout

    n_source = _explorers_in_source(page_name)
    context = browser.new_context(viewport={"width": 1280, "height": 900},
                                  service_workers="block")
    errors: list[str] = []
    page = context.new_page()
    page.on("pageerror", lambda e: errors.append(f"uncaught exception: {e}"))
    page.on("console", lambda m: m.type == "error" and errors.append(
        f"console error: {m.text[:300]}"))
    try:
        page.goto(f"{book_server}/{page_name}.html", wait_until="load", timeout=WAIT_MS)
        page.wait_for_function(JS_WIDGETS_RENDERED, timeout=WAIT_MS)
        n = page.locator(".cc-static-explorer").count()
        assert n == n_source, (f"{page_name}: {n} static explorer(s) in the page, "
                               f"{n_source} explorer call(s) in the notebook")
        moves = []
        for k in range(n):
            explorer = page.locator(".cc-static-explorer").nth(k)
            explorer.scroll_into_view_if_needed(timeout=WAIT_MS)
            page.wait_for_function(f"() => ({JS_STATE})({k}).loaded", timeout=WAIT_MS)
            state = page.evaluate(JS_STATE, k)
            assert state["mode"] and state["mode"].startswith("precomputed: ") \
                and "JupyterLab" in state["mode"], f"explorer {k}: mode line {state['mode']!r}"
            assert state["sliders"], f"explorer {k}: no slider"
            assert state["n_visible"] == 1, f"explorer {k}: {state['n_visible']} pictures shown"
            assert state["frame"] == [_expected(state)], (
                f"explorer {k}: initial picture {state['frame']} for sliders {state['sliders']}")
            for j in range(len(state["sliders"])):
                before = page.evaluate(JS_STATE, k)
                slider = explorer.locator(".cc-static-slider").nth(j)
                handle = slider.locator(".noUi-handle").first
                handle.focus()
                # ArrowRight, or ArrowLeft at the right end of the grid
                at_end = handle.get_attribute("aria-valuenow") == handle.get_attribute(
                    "aria-valuemax")
                page.keyboard.press("ArrowLeft" if at_end else "ArrowRight")
                try:
                    page.wait_for_function(
                        """([k, j, r]) => { const s = document.querySelectorAll(
                            '.cc-static-explorer')[k].querySelectorAll('.cc-static-slider')[j];
                            return s.querySelector('.widget-readout').textContent !== r; }""",
                        arg=[k, j, before["sliders"][j]["readout"]], timeout=10_000)
                    page.wait_for_function(
                        """([k, src]) => { const st = (%s)(k);
                            return st.loaded && st.src !== src; }""" % JS_STATE,
                        arg=[k, before["src"]], timeout=10_000)
                except PWTimeout:
                    raise AssertionError(
                        f"{page_name} explorer {k}, slider {before['sliders'][j]['name']}: "
                        f"no change after the key press (state {page.evaluate(JS_STATE, k)})"
                    ) from None
                after = page.evaluate(JS_STATE, k)
                assert after["n_visible"] == 1
                assert after["frame"] == [_expected(after)], (
                    f"{page_name} explorer {k}: sliders {after['sliders']} show the frame "
                    f"{after['frame']}")
                assert after["frame"] != before["frame"]
                # a sound or numbers under the picture follow it (same kind, in its frame)
                assert [b == "audio" for b in after["below"]] == \
                    [b == "audio" for b in before["below"]], (
                    f"{page_name} explorer {k}: under the picture {before['below']} -> "
                    f"{after['below']}")
                moves.append(f"{before['sliders'][j]['name']}: "
                             f"{before['sliders'][j]['readout']} -> {after['sliders'][j]['readout']}")
        assert not errors, f"{page_name}: " + "; ".join(errors)
        print(f"{page_name}: {n} static explorer(s); " + ", ".join(moves))
    finally:
        context.close()


PAGE_MB = 2
BOOK_MB = 60


def test_page_sizes_within_budget(built_book):
    sizes = {p.relative_to(built_book).as_posix(): p.stat().st_size
             for p in built_book.rglob("*.html")}
    big = {p: f"{n / 1e6:.1f} MB" for p, n in sizes.items() if n > PAGE_MB * 1e6}
    assert not big, f"pages over {PAGE_MB} MB: {big}"
    total = sum(p.stat().st_size for p in built_book.rglob("*") if p.is_file())
    assert total <= BOOK_MB * 1e6, f"_build/html is {total / 1e6:.1f} MB (budget {BOOK_MB} MB)"
    largest = max(sizes, key=sizes.get)
    print(f"largest page {largest}: {sizes[largest] / 1e6:.1f} MB; _build/html {total / 1e6:.1f} MB")


def test_the_book_holds_the_frame_files_its_pages_name_and_no_other(built_book):
    # book/_ext/explorer_frames.py copies them; frames of earlier builds, kept in
    # the cache beside them, must not swell the book
    import sys
    sys.path.insert(0, str(ROOT / "book" / "_ext"))
    from explorer_frames import page_files

    named = set()
    for p in built_book.rglob("*.html"):
        rel = p.relative_to(built_book).as_posix()
        if not rel.startswith("_static/"):
            named |= page_files(rel, p.read_text(encoding="utf-8"))
    held = {p.name for p in (built_book / "_static" / "explorer-files").iterdir()}
    assert named, "no page names an explorer frame file"
    assert held == named, (f"{len(held - named)} file(s) no page names, "
                           f"{len(named - held)} named but missing")
