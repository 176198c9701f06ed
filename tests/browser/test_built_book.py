"""The built HTML book as a person sees it: chromium visits every TOC page.

The book is served by a local ``http.server`` (127.0.0.1); chromium has no
network (everything but the loopback goes to a closed port, see conftest)
and every request leaving 127.0.0.1 is reported: the book must work with
no network at all.  On each page of ``_toc.yml``:

* no console error, no uncaught exception, no failed request or HTTP error,
  no request leaving 127.0.0.1;
* every image has loaded (``naturalWidth > 0``); a chapter shows its static
  figure(s) and the image of each explorer (counts from the notebook source);
* the math is typeset: each ``.math`` element holds MathJax output, no
  MathJax error, no raw ``$$`` / ``\\begin`` / ``\\(`` left in the text;
* no error output / traceback from an executed cell;
* audio players load a sound with a duration > 0;
* internal links resolve (target file served, ``#fragment`` present).

Each page is the run's shared visit of it at the desktop width
(``conftest.visit``, one load for every module), and the page's events are
collected from before its load (``conftest.watch_problems``).  Waits are on
conditions (load, MathJax startup promise, widget views rendered, images
complete, audio metadata, network idle), each with a timeout.
"""
from __future__ import annotations

import json
import re
import urllib.error
import urllib.parse
import urllib.request
from html.parser import HTMLParser

import pytest

from conftest import ROOT, page_script, toc_pages, watch_problems

pytestmark = pytest.mark.browser

PAGES = toc_pages()
WAIT_MS = 30_000

# ---------------------------------------------------------------------------
# what each page should show, from its source (notebook or Markdown)
# ---------------------------------------------------------------------------
# a figure cell: a top-level statement `fig = fig_xxx(...)` / `fig_xxx(...);`
_FIG_CALL = re.compile(r"^(?:\w+\s*=\s*)?fig_\w+\(", re.M)
_EXPLORER_CALL = re.compile(r"^(?:\w+\s*=\s*)?explorer\(", re.M)
_MATH_SRC = re.compile(r"\$|\{math\}|\\begin\{|```\{math\}")


def _source_expectations(page: str) -> dict:
    """Static figures, explorers and whether math is expected, from the source."""
    nb = ROOT / f"{page}.ipynb"
    md = ROOT / f"{page}.md"
    if nb.is_file():
        cells = json.loads(nb.read_text(encoding="utf-8"))["cells"]
        code = ["".join(c["source"]) for c in cells if c["cell_type"] == "code"]
        text = "".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
        return {
            "chapter": True,
            "figures": sum(1 for s in code if _FIG_CALL.search(s)),
            "explorers": sum(len(_EXPLORER_CALL.findall(s)) for s in code),
            "math": bool(_MATH_SRC.search(text)),
        }
    text = md.read_text(encoding="utf-8") if md.is_file() else ""
    return {"chapter": False, "figures": 0, "explorers": 0,
            "math": bool(_MATH_SRC.search(text))}


# ---------------------------------------------------------------------------
# internal links: ids of the target pages (static HTML, else live DOM)
# ---------------------------------------------------------------------------
class _Ids(HTMLParser):
    def __init__(self):
        super().__init__()
        self.ids: set[str] = set()

    def handle_starttag(self, tag, attrs):
        for k, v in attrs:
            if k == "id" or (k == "name" and tag == "a"):
                self.ids.add(v or "")


_fetch_cache: dict[str, tuple[int, set[str] | None]] = {}


def _fetch(url: str) -> tuple[int, set[str] | None]:
    """HTTP status of ``url`` (no fragment) and, for HTML, its element ids."""
    if url not in _fetch_cache:
        try:
            with urllib.request.urlopen(url, timeout=30) as r:
                body = r.read()
                status = r.status
                ctype = r.headers.get("Content-Type", "")
        except urllib.error.HTTPError as exc:
            _fetch_cache[url] = (exc.code, None)
        else:
            ids = None
            if "html" in ctype:
                p = _Ids()
                p.feed(body.decode("utf-8", "replace"))
                ids = p.ids
            _fetch_cache[url] = (status, ids)
    return _fetch_cache[url]


# ---------------------------------------------------------------------------
# JavaScript run in the page
# ---------------------------------------------------------------------------
JS_MATHJAX_DONE = """async () => {
  if (!document.querySelector('.math') && !window.MathJax) return 'no math';
  const t0 = Date.now();
  // MathJax 3 replaces its configuration object once loaded (defer script)
  while (!(window.MathJax && window.MathJax.startup && window.MathJax.startup.promise)) {
    if (Date.now() - t0 > 20000) return 'MathJax 3 did not load';
    await new Promise(r => setTimeout(r, 50));
  }
  await window.MathJax.startup.promise;
  if (window.MathJax.typesetPromise) await window.MathJax.typesetPromise();
  return 'ok';
}"""


JS_INSPECT = r"""() => {
  const main = document.querySelector('main') || document.body;
  const inWidget = e => !!e.closest('.jupyter-widgets');
  const imgs = [...document.images].map(i => ({
      src: (i.getAttribute('src') || '').slice(0, 120), complete: i.complete,
      width: i.naturalWidth, cell: !!i.closest('.cell_output'), widget: inWidget(i)}));
  // raw TeX in visible text (outside code, MathJax output and scripts)
  const raw = [];
  const walker = document.createTreeWalker(main, NodeFilter.SHOW_TEXT, {
    acceptNode: n => n.parentElement.closest(
        'pre, code, script, style, textarea, mjx-container, .highlight')
        ? NodeFilter.FILTER_REJECT : NodeFilter.FILTER_ACCEPT});
  const rawTeX = /\$\$|\\begin\{|\\end\{|\\\(|\\\)|\\\[|\\\]|\$\\[A-Za-z]/;
  for (let n = walker.nextNode(); n; n = walker.nextNode()) {
    if (rawTeX.test(n.nodeValue)) raw.push(n.nodeValue.trim().slice(0, 120));
  }
  const outputs = [...main.querySelectorAll('.cell_output')];
  const errorOutputs = [...main.querySelectorAll(
      '.cell_output .output.error, .cell_output .output.traceback, .cell_output .output.stderr')]
      .map(e => e.innerText.slice(0, 300));
  const tracebackRe = /Traceback \(most recent call last\)|\b[A-Z]\w*(Error|Exception|Warning): /;
  for (const o of outputs) {
    const t = o.innerText;
    if (tracebackRe.test(t) && !errorOutputs.includes(t.slice(0, 300))) {
      errorOutputs.push(t.slice(0, 300));
    }
  }
  const widgetErrors = [...main.querySelectorAll('.jupyter-widgets [style*="#b00"]')]
      .map(e => e.innerText.slice(0, 200));
  const links = [...document.querySelectorAll('a[href]')].map(a => ({
      href: a.href, raw: a.getAttribute('href'), text: a.innerText.trim().slice(0, 60)}))
      .filter(l => !l.raw.startsWith('javascript:'));
  return {
    imgs, raw, errorOutputs, widgetErrors, links,
    mathElems: main.querySelectorAll('.math').length,
    mathUntypeset: [...main.querySelectorAll('.math')]
        .filter(e => !e.querySelector('mjx-container')).map(e => e.textContent.slice(0, 80)),
    mjx: document.querySelectorAll('mjx-container').length,
    merror: [...document.querySelectorAll('mjx-merror')].map(e => e.textContent.slice(0, 80)),
    audio: [...document.querySelectorAll('audio')].map(a => ({
        readyState: a.readyState, duration: a.duration,
        error: a.error ? a.error.code
             : (a.networkState === HTMLMediaElement.NETWORK_NO_SOURCE ? 'no usable source' : null)})),
  };
}"""

#: reader width of the inspection (one of ``conftest.WIDTHS``)
INSPECT_WIDTH = "desktop1300"
page_script("inspect", JS_INSPECT)
page_script("ids", "() => [...document.querySelectorAll('[id]')].map(e => e.id)")


# ---------------------------------------------------------------------------
# page visit (one chromium context per page)
# ---------------------------------------------------------------------------
def _visit(browser, base: str, path: str):
    """Open ``base/path`` offline; return (page, context, problems list)."""
    context = browser.new_context(viewport={"width": 1280, "height": 900},
                                  service_workers="block")
    page = context.new_page()
    problems = watch_problems(page, base)
    page.goto(f"{base}/{path}", wait_until="load", timeout=WAIT_MS)
    return page, context, problems


def _check_links(info: dict, base: str, problems: list[str], live_ids) -> None:
    for link in info["links"]:
        url = urllib.parse.urlsplit(link["href"])
        if f"{url.scheme}://{url.netloc}" != base:
            continue                                  # external / mailto: not visited
        target = urllib.parse.urlunsplit((url.scheme, url.netloc, url.path, url.query, ""))
        status, ids = _fetch(target)
        if status != 200:
            problems.append(f"broken internal link {link['raw']!r} ({link['text']!r}): "
                            f"HTTP {status} for {url.path}")
            continue
        frag = urllib.parse.unquote(url.fragment)
        if frag and ids is not None and frag not in ids and frag not in live_ids(target):
            problems.append(f"internal link {link['raw']!r} ({link['text']!r}): "
                            f"no element id={frag!r} in {url.path}")


@pytest.fixture(scope="session")
def live_ids(browser, visit, book_server):
    """Ids of a page after its scripts ran (MathJax equation anchors...): a page
    of the book as its shared visit saw it, any other page loaded here."""
    cache: dict[str, set[str]] = {}

    def ids(url: str) -> set[str]:
        split = urllib.parse.urlsplit(url)
        name = split.path.lstrip("/").removesuffix(".html")
        if url.startswith(book_server + "/") and not split.query and name in PAGES:
            return set(visit(name, INSPECT_WIDTH, "ids"))
        if url not in cache:
            ctx = browser.new_context(service_workers="block")
            try:
                page = ctx.new_page()
                page.goto(url, wait_until="load", timeout=WAIT_MS)
                page.evaluate(JS_MATHJAX_DONE)
                cache[url] = set(page.evaluate(
                    "() => [...document.querySelectorAll('[id]')].map(e => e.id)"))
            finally:
                ctx.close()
        return cache[url]

    return ids


# ---------------------------------------------------------------------------
# tests
# ---------------------------------------------------------------------------
def test_toc_pages_are_built(built_book):
    missing = [p for p in PAGES if not (built_book / f"{p}.html").is_file()]
    assert PAGES and not missing, f"TOC pages without HTML: {missing}"


def test_landing_redirects_to_root_page(browser, book_server):
    page, context, problems = _visit(browser, book_server, "index.html")
    try:
        page.wait_for_url(f"{book_server}/{PAGES[0]}.html", timeout=WAIT_MS)
        # the navigation lists every TOC page
        hrefs = set(page.eval_on_selector_all(
            "nav.bd-links a[href], .bd-sidebar a.reference.internal[href]",
            "els => els.map(a => new URL(a.href).pathname)"))
        missing = [p for p in PAGES if f"/{p}.html" not in hrefs]
        assert not missing, f"navigation of the landing page lacks {missing}"
        page.wait_for_load_state("networkidle", timeout=WAIT_MS)
        assert not problems, "\n".join(problems)
    finally:
        context.close()


@pytest.mark.parametrize("page_name", PAGES)
def test_page(visit, book_server, live_ids, page_name):
    # the page as the shared visit of the run left it (settled: MathJax, widget
    # views, every image, the audio players' sound, network idle), with what
    # its events reported on the way
    expect = _source_expectations(page_name)
    problems = list(visit(page_name, INSPECT_WIDTH, "problems"))
    info = visit(page_name, INSPECT_WIDTH, "inspect")

    # images
    for img in info["imgs"]:
        if not (img["complete"] and img["width"] > 0):
            problems.append(f"image not loaded (naturalWidth {img['width']}): {img['src']}")
    figures = [i for i in info["imgs"] if i["cell"] and not i["widget"] and i["width"] > 0]
    explorer_imgs = [i for i in info["imgs"] if i["widget"] and i["width"] > 0]
    if len(figures) < expect["figures"]:
        problems.append(f"{len(figures)} static figure(s) shown, the notebook draws "
                        f"{expect['figures']}")
    if len(explorer_imgs) < expect["explorers"]:
        problems.append(f"{len(explorer_imgs)} explorer image(s) shown, the notebook has "
                        f"{expect['explorers']} explorer(s)")
    # math
    if expect["math"] and info["mjx"] == 0:
        problems.append("the source has math but the page has no MathJax output")
    problems += [f"math not typeset: {t!r}" for t in info["mathUntypeset"]]
    problems += [f"MathJax error: {t!r}" for t in info["merror"]]
    problems += [f"raw TeX in the page text: {t!r}" for t in info["raw"]]
    # cell errors
    problems += [f"error output of a cell: {t!r}" for t in info["errorOutputs"]]
    problems += [f"error shown by an explorer: {t!r}" for t in info["widgetErrors"]]
    # audio
    for k, a in enumerate(info["audio"]):
        d = a["duration"]
        if a["error"] is not None or d is None or not (d > 0) or d == float("inf"):
            problems.append(f"audio player {k}: no sound loaded (readyState "
                            f"{a['readyState']}, duration {d}, error {a['error']})")
    # links
    _check_links(info, book_server, problems, live_ids)

    assert not problems, f"{page_name}.html:\n  " + "\n  ".join(problems)
