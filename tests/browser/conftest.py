"""Fixtures of the browser tests (marker ``browser``).

* ``book_server``: a threaded ``http.server`` on 127.0.0.1 (free port)
  serving ``_build/html``; the tests SKIP with a clear reason when
  ``_build/html/index.html`` is missing (the book is not built), unless
  ``BROWSER_TESTS_REQUIRED=1`` (set by ``make test``), where they FAIL.
  ``compressing_book_server``: the same, with text (HTML, JavaScript, CSS,
  SVG) sent gzip-compressed to a browser that accepts it, as web hosts serve
  a static site.
* ``browser``: Playwright for Python driving Debian's chromium, found as
  ``make chromium`` finds it: ``$CHROMIUM`` if set (exactly that file), else
  ``chromium`` on ``$PATH`` (``make browser-tests`` exports ``$CHROMIUM``).
  Playwright never downloads a browser here.
* ``toc_pages()``: the pages of the table of contents, read from ``_toc.yml``.
* ``visit(page, width, script)``: one visit of each page at each reader width
  (``WIDTHS``), shared by every module: each module registers the scripts it
  needs with ``page_script(name, js, arg)``, and the first test that asks for
  a page loads it once and evaluates every registered script on it (the
  scripts registered with ``dark=True`` once more after the colour scheme
  turns dark, at the desktop width); ``visit(page, width, "problems")`` is
  what the page's events reported (``watch_problems``), and
  ``visit(page, LIGHT_WIDTH, "network")`` what the page fetched before a slider
  moves (``watch_network``, ``settled_before_a_slider_moves``).  The pages
  come from ``compressing_book_server``.
* ``once_per_run(key, compute)`` (``tests/conftest.py``): ``compute()`` run once
  per test run, also when the tests are spread over pytest-xdist workers: the
  first worker that asks computes and stores the result (JSON) in a directory
  every worker of the run shares, under a file lock; the others read it.  ``visit`` stores
  each page visit this way, so a page is loaded once per width in the whole
  run, whichever worker its tests land on.

Run: ``.venv/bin/python -m pytest tests/browser -m browser`` after
``make html`` (``make test`` does this after the book build).
"""
from __future__ import annotations

import functools
import http.server
import os
import shutil
import socket
import threading
import zlib
from pathlib import Path

import pytest


ROOT = Path(__file__).resolve().parents[2]
HTML_DIR = ROOT / "_build" / "html"
TOC_FILE = ROOT / "_toc.yml"

CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-dev-shm-usage",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "browser: real-client tests (Playwright + chromium on the built "
        "book, and a JupyterLab session); run after the book build")


#: tests that each take tens of seconds (a JupyterLab Run All of one chapter)
HEAVY_MODULES = ("test_jupyterlab.py",)


def pytest_collection_modifyitems(config, items):
    """Spread the heavy tests evenly through the run.

    In file order the 17 JupyterLab Run All tests (30-50 s each) stand together,
    and pytest-xdist handed them all to one worker while the other was idle for
    minutes.  Spread over the whole list, each worker's share (``--dist
    worksteal`` splits the list in halves, and an idle worker takes half of the
    other's queue) holds about half of them.  Their fixtures are session-scoped,
    so moving them between other modules' tests starts nothing again.
    """
    heavy = [it for it in items if it.path.name in HEAVY_MODULES]
    if not heavy or len(heavy) == len(items):
        return
    light = [it for it in items if it.path.name not in HEAVY_MODULES]
    step = len(light) / len(heavy)
    # heavy test k goes after round((k + 1/2) * step) light tests
    cuts = [round((k + 0.5) * step) for k in range(len(heavy))]
    out, start = [], 0
    for cut, it in zip(cuts, heavy):
        out.extend(light[start:cut])
        out.append(it)
        start = cut
    out.extend(light[start:])
    items[:] = out


def required() -> bool:
    """True when skipping is not allowed (``make test`` sets it)."""
    return os.environ.get("BROWSER_TESTS_REQUIRED", "") not in ("", "0")


def skip_or_fail(reason: str):
    if required():
        pytest.fail(f"{reason} (BROWSER_TESTS_REQUIRED is set, so this is a failure)",
                    pytrace=False)
    pytest.skip(reason)


def chromium_path() -> str | None:
    """``$CHROMIUM`` if set (None if it is not an executable file), else
    ``chromium`` on ``$PATH`` -- the rule of ``make chromium``."""
    cand = os.environ.get("CHROMIUM") or shutil.which("chromium")
    if cand and os.path.isfile(cand) and os.access(cand, os.X_OK):
        return cand
    return None


def closed_port() -> int:
    """A local TCP port with nothing listening (bound then released)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# ------------------------------------------------------------ TOC pages --

def toc_pages() -> list[str]:
    """Document names (``book/03_stability``...) of ``_toc.yml``, in order."""
    import yaml

    toc = yaml.safe_load(TOC_FILE.read_text(encoding="utf-8"))
    pages: list[str] = []

    def walk(entries):
        for e in entries or ():
            if "file" in e:
                f = Path(e["file"])
                pages.append(f.with_suffix("").as_posix() if f.suffix in (".md", ".ipynb")
                             else f.as_posix())
            walk(e.get("sections"))
            walk(e.get("chapters"))

    pages.append(toc["root"])
    walk(toc.get("chapters"))
    for part in toc.get("parts") or ():
        walk(part.get("chapters"))
    walk(toc.get("sections"))
    return pages


# ----------------------------------------------------------- HTTP server --

class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format, *args):  # noqa: A002 (signature of the base class)
        pass


@pytest.fixture(scope="session")
def built_book() -> Path:
    if not (HTML_DIR / "index.html").is_file():
        skip_or_fail(f"the book is not built: {HTML_DIR / 'index.html'} is missing "
                     "(run `make html` first; `make test` runs these tests after the build)")
    return HTML_DIR


#: media types that web hosts compress (pictures and sounds are compressed already)
COMPRESSED_TYPES = ("text/", "application/javascript", "text/javascript", "application/json",
                    "image/svg+xml")


class _CompressingHandler(_QuietHandler):
    """Text files gzip-compressed (level 6, the usual default of web servers) when
    the request accepts gzip; every other file as :class:`_QuietHandler` sends it."""

    _cache: dict = {}

    def send_head(self):
        path = self.translate_path(self.path)
        if os.path.isdir(path):
            path = os.path.join(path, "index.html")
        ctype = self.guess_type(path)
        accepts = "gzip" in self.headers.get("Accept-Encoding", "")
        if not (accepts and os.path.isfile(path) and ctype.startswith(COMPRESSED_TYPES)):
            return super().send_head()
        import gzip
        import io

        key = (path, os.stat(path).st_mtime_ns)
        if key not in self._cache:
            with open(path, "rb") as f:
                self._cache[key] = gzip.compress(f.read(), compresslevel=6, mtime=0)
        body = self._cache[key]
        self.send_response(200)
        self.send_header("Content-Type", ctype)
        self.send_header("Content-Encoding", "gzip")
        self.send_header("Vary", "Accept-Encoding")
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        return io.BytesIO(body)


def _serve(directory, handler_class):
    handler = functools.partial(handler_class, directory=str(directory))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    httpd.daemon_threads = True
    thread = threading.Thread(target=httpd.serve_forever, name="book-server", daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{httpd.server_address[1]}"
    finally:
        httpd.shutdown()
        httpd.server_close()
        thread.join(timeout=10)


@pytest.fixture(scope="session")
def compressing_book_server(built_book):
    """Base URL of a server of ``_build/html`` that compresses text as web hosts do."""
    yield from _serve(built_book, _CompressingHandler)


@pytest.fixture(scope="session")
def book_server(built_book):
    """Base URL (``http://127.0.0.1:PORT``) of a server of ``_build/html``."""
    yield from _serve(built_book, _QuietHandler)


# --------------------------------------------------------------- browser --

@pytest.fixture(scope="session")
def playwright_instance():
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:  # pragma: no cover - requirements.txt pins playwright
        skip_or_fail("playwright for Python is not installed (pip install -r requirements.txt)")
    with sync_playwright() as p:
        yield p


def _launched(playwright_instance, exe, **options):
    """Chromium at ``exe``, headless, offline (see :func:`browser`), closed after use."""
    b = playwright_instance.chromium.launch(
        executable_path=exe, headless=True, args=CHROMIUM_ARGS,
        proxy={"server": f"http://127.0.0.1:{closed_port()}",
               "bypass": "127.0.0.1,localhost"}, **options)
    try:
        yield b
    finally:
        b.close()


@pytest.fixture(scope="session")
def browser(playwright_instance):
    exe = chromium_path()
    if exe is None:
        skip_or_fail("no chromium executable ($CHROMIUM is not one, or it is unset and no "
                     "chromium is on $PATH): run `make chromium`")
    # No network: everything but the loopback goes to a closed local port
    # (a discard "proxy"), so a request leaving 127.0.0.1 fails; the tests
    # also report any such request.
    yield from _launched(playwright_instance, exe)


# ------------------------------------------------ one visit per page, width --

WAIT_MS = 30_000

#: the two widths of a reader: a desktop window and a phone
WIDTHS = {
    "desktop1300": dict(viewport={"width": 1300, "height": 900}),
    "phone390": dict(viewport={"width": 390, "height": 844}, is_mobile=True,
                     has_touch=True, device_scale_factor=2),
}

JS_MATHJAX_DONE = """async () => {
  if (!document.querySelector('.math')) return 'no math';
  const t0 = Date.now();
  while (!(window.MathJax && window.MathJax.startup && window.MathJax.startup.promise)) {
    if (Date.now() - t0 > 20000) return 'MathJax 3 did not load';
    await new Promise(r => setTimeout(r, 50));
  }
  await window.MathJax.startup.promise;
  return 'ok';
}"""

JS_WIDGETS_RENDERED = """() => [...document.querySelectorAll(
    'script[type="application/vnd.jupyter.widget-view+json"]')]
    .every(s => s.parentElement.querySelector('.jupyter-widgets'))"""

#: name -> (JS function, its argument or None), evaluated on every visit
PAGE_SCRIPTS: dict[str, tuple[str, object]] = {}
#: the same for the page in dark mode (desktop width only): evaluated after the
#: reader's operating system turns to a dark colour scheme
DARK_SCRIPTS: dict[str, tuple[str, object]] = {}
#: width at which the dark scripts run
DARK_WIDTH = "desktop1300"

# readyState >= HAVE_METADATA, or failed (media error / no usable <source>)
JS_AUDIO_READY = """() => [...document.querySelectorAll('audio')].every(
    a => a.readyState >= 1 || a.error || a.networkState === HTMLMediaElement.NETWORK_NO_SOURCE)"""

# the theme follows the colour scheme, and no CSS transition is still running
JS_DARK_SETTLED = """() => document.documentElement.dataset.theme === 'dark'
    && document.getAnimations().length === 0"""


def page_script(name: str, js: str, arg=None, dark: bool = False) -> str:
    """Register ``js`` to be evaluated on every visit of :func:`visit`
    (``dark=True``: on the page in dark mode, at :data:`DARK_WIDTH`; its result
    is read as ``"dark:" + name``)."""
    (DARK_SCRIPTS if dark else PAGE_SCRIPTS)[name] = (js, arg)
    return "dark:" + name if dark else name


def watch_problems(page, base: str) -> list[str]:
    """What a reader would not see but a page must not do, collected from the
    page's events: a request leaving the local server, a console error, an
    uncaught exception, a failed request, an HTTP error."""
    problems: list[str] = []
    local = (base + "/", "blob:", "data:")
    page.on("request", lambda r: r.url.startswith(local) or problems.append(
        f"request leaving the local server: {r.url[:150]}"))
    page.on("console", lambda m: m.type == "error" and problems.append(
        f"console error: {m.text[:300]} (at {m.location.get('url', '')})"))
    page.on("pageerror", lambda e: problems.append(f"uncaught exception: {e}"))
    # a sound's request that chromium aborts itself (a media element stops
    # fetching once it has what it needs, or starts again on load()) is no
    # failure of the book: a missing file answers 404 (below), and a sound that
    # never loads fails the audio checks
    page.on("requestfailed", lambda r: (r.resource_type == "media"
                                        and r.failure == "net::ERR_ABORTED")
            or problems.append(f"failed request: {r.url[:150]} ({r.failure})"))
    page.on("response", lambda r: r.status >= 400 and problems.append(
        f"HTTP {r.status}: {r.url[:150]}"))
    return problems


@pytest.fixture(scope="session")
def visible_scrollbar_browser(playwright_instance):
    """Chromium as a reader runs it: scrollbars drawn (no --hide-scrollbars)."""
    exe = chromium_path()
    if exe is None:
        skip_or_fail("no chromium executable (set $CHROMIUM, or apt-get install chromium)")
    yield from _launched(playwright_instance, exe, ignore_default_args=["--hide-scrollbars"])


#: what the first explorer of a page shows, once it has arrived: {t: when its
#: response ended, ms since the navigation started; null for a picture that is
#: not a file of its own}, else null
JS_FIRST_FRAME = """() => {
  const img = document.querySelector('.cc-static-explorer img.cc-frame');
  if (!img || !img.complete || !img.naturalWidth) return null;
  const e = performance.getEntriesByName(img.src)[0];
  return {t: e ? e.responseEnd : null};
}"""

JS_FIRST_PAINT = """() => performance.getEntriesByType('paint')
    .some(e => e.name === 'first-contentful-paint')"""


def watch_network(context, page):
    """Record what ``page`` fetches (CDP, from before its load, the browser's cache
    off): call the returned function for ``{by_url: {url: [on the wire, decoded]},
    wire, decoded}`` (bytes) of what has arrived so far."""
    cdp = context.new_cdp_session(page)
    cdp.send("Network.enable")
    cdp.send("Network.setCacheDisabled", {"cacheDisabled": True})
    urls, wire, decoded = {}, {}, {}
    cdp.on("Network.requestWillBeSent",
           lambda e: urls.__setitem__(e["requestId"], e["request"]["url"]))
    cdp.on("Network.dataReceived", lambda e: decoded.__setitem__(
        e["requestId"], decoded.get(e["requestId"], 0) + e["dataLength"]))
    cdp.on("Network.loadingFinished",
           lambda e: wire.__setitem__(e["requestId"], e["encodedDataLength"]))

    def so_far():
        by_url = {}
        for rid, n in list(wire.items()):
            u = urls.get(rid, rid)
            w, d = by_url.get(u, (0, 0))
            by_url[u] = [w + n, d + decoded.get(rid, 0)]
        return dict(by_url=by_url, wire=sum(w for w, _ in by_url.values()),
                    decoded=sum(d for _, d in by_url.values()))
    return cdp, so_far


def settled_before_a_slider_moves(page, so_far, timeout, idle=True):
    """What a reader's browser has fetched once the page has settled untouched:
    painted, widgets rendered, the first explorer's picture arrived, the
    network idle (:func:`watch_network`'s record, with the paint entries (ms),
    ``first_frame`` and ``n_explorers``; ``idle=False``: without waiting for
    the network to be idle, the record of what has arrived by then)."""
    page.wait_for_function(JS_FIRST_PAINT, timeout=timeout)
    paint = {e["name"]: e["startTime"] for e in page.evaluate(
        "() => performance.getEntriesByType('paint').map(e => e.toJSON())")}
    page.wait_for_function(JS_WIDGETS_RENDERED, timeout=timeout)
    first_frame = None
    n_explorers = page.locator(".cc-static-explorer").count()
    if n_explorers:
        page.wait_for_function(JS_FIRST_FRAME, timeout=timeout)
        first_frame = page.evaluate(JS_FIRST_FRAME)["t"]
    if idle:
        page.wait_for_load_state("networkidle", timeout=timeout)
    return dict(so_far(), paint=paint, first_frame=first_frame, n_explorers=n_explorers)


#: width of the visit whose network record is kept (``visit(page, LIGHT_WIDTH,
#: "network")``: :func:`settled_before_a_slider_moves`)
LIGHT_WIDTH = "desktop1300"


@pytest.fixture(scope="session")
def visit(visible_scrollbar_browser, compressing_book_server, once_per_run):
    """``visit(page, width, script)``: what ``script`` returned on the page.

    Each page is loaded once per width in the whole run (``once_per_run``), from
    the compressing server, as a reader sees it once it has settled (MathJax
    typeset, widgets rendered, every image loaded, even the lazy ones), and
    every script registered with :func:`page_script` runs on that one load.  At
    :data:`LIGHT_WIDTH` the browser's cache is off and what the page fetched is
    recorded first, before the lazy pictures and the sounds are loaded
    (``"network"``).  Every module registers its scripts at import, so each
    worker knows them all before its first visit.
    """
    from playwright.sync_api import TimeoutError as PWTimeout

    cache: dict[tuple[str, str], dict] = {}

    book_server = compressing_book_server

    def load(page_name: str, width: str) -> dict:
        ctx = visible_scrollbar_browser.new_context(service_workers="block", **WIDTHS[width])
        try:
            page = ctx.new_page()
            problems = watch_problems(page, book_server)
            if width == LIGHT_WIDTH:
                _cdp, so_far = watch_network(ctx, page)
            page.goto(f"{book_server}/{page_name}.html", wait_until="load", timeout=WAIT_MS)
            network = (settled_before_a_slider_moves(page, so_far, 2 * WAIT_MS)
                       if width == LIGHT_WIDTH else None)
            state = page.evaluate(JS_MATHJAX_DONE)
            assert state in ("ok", "no math"), state
            page.wait_for_function(JS_WIDGETS_RENDERED, timeout=WAIT_MS)
            page.evaluate("() => [...document.images].forEach(i => { i.loading = 'eager'; })")
            page.evaluate("() => document.querySelectorAll('audio').forEach("
                          "a => { if (a.readyState < 1) a.load(); })")
            try:
                page.wait_for_function(JS_AUDIO_READY, timeout=WAIT_MS)
            except PWTimeout:
                problems.append(f"timed out after {WAIT_MS // 1000} s waiting for the "
                                "audio players to load their sound")
            try:
                page.wait_for_load_state("networkidle", timeout=WAIT_MS)
            except PWTimeout:
                problems.append("timed out waiting for network idle")
            page.wait_for_function("() => [...document.images].every(i => i.complete)",
                                   timeout=WAIT_MS)
            seen = {name: page.evaluate(js) if arg is None else page.evaluate(js, arg)
                    for name, (js, arg) in sorted(PAGE_SCRIPTS.items())}
            seen["problems"] = list(problems)          # of the page's load
            seen["network"] = network
            if DARK_SCRIPTS and width == DARK_WIDTH:
                # as a reader whose system turns dark while the page is open
                # (the theme's "auto" mode follows the media query)
                page.emulate_media(color_scheme="dark")
                page.wait_for_function(JS_DARK_SETTLED, timeout=WAIT_MS)
                seen.update({"dark:" + name: page.evaluate(js) if arg is None
                             else page.evaluate(js, arg)
                             for name, (js, arg) in sorted(DARK_SCRIPTS.items())})
            return seen
        finally:
            ctx.close()

    def get(page_name: str, width: str, script: str):
        key = (page_name, width)
        if key not in cache:
            # the scripts' names in the key: a run whose workers registered other
            # scripts (they collect the same modules, so they do not) shares nothing
            scripts = zlib.crc32(",".join(sorted(PAGE_SCRIPTS) + ["dark:" + n for n in
                                                  sorted(DARK_SCRIPTS)]).encode())
            cache[key] = once_per_run(f"visit-{page_name}-{width}-{scripts:08x}",
                                      lambda: load(page_name, width))
        return cache[key][script]

    return get
