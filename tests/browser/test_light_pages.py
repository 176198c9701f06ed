"""Pages are light: what a reader's browser fetches before a slider moves, and how
soon a page paints on a slow connection.

Every page of the table of contents is visited once in chromium (offline, see
conftest), from a server that compresses text as web hosts do
(``compressing_book_server``), and left to settle as a reader who has not
touched a slider sees it: loaded, widgets rendered, the network idle.  The
bytes on the wire (CDP ``Network.loadingFinished``: the page, its stylesheets,
scripts and fonts, the picture each explorer shows first) are at most
:data:`PAGE_LOAD_MB`.

The :data:`N_HEAVIEST` pages that fetch the most are then loaded again over a
:data:`MBIT_S` Mbit/s connection with :data:`LATENCY_MS` ms of latency
(chromium's throttling, CDP ``Network.emulateNetworkConditions``, no cache):
their first contentful paint (``performance.getEntriesByType('paint')``) is
within :data:`FIRST_PAINT_S` s.  The time until the first explorer's picture
has arrived is printed beside it.
"""
from __future__ import annotations

import os

import pytest

from conftest import toc_pages

pytestmark = pytest.mark.browser

PAGES = toc_pages()
PAGE_LOAD_MB = 2.0
N_HEAVIEST = 5
MBIT_S = 5
LATENCY_MS = 40
FIRST_PAINT_S = 3.0
WAIT_MS = 60_000

JS_WIDGETS_RENDERED = """() => [...document.querySelectorAll(
    'script[type="application/vnd.jupyter.widget-view+json"]')]
    .every(s => s.parentElement.querySelector('.jupyter-widgets'))"""

# the picture that the first explorer shows, once it has arrived: {t: when its
# response ended, ms since the navigation started; null for a picture that is
# not a file of its own}, else null
JS_FIRST_FRAME = """() => {
  const img = document.querySelector('.cc-static-explorer img.cc-frame');
  if (!img || !img.complete || !img.naturalWidth) return null;
  const e = performance.getEntriesByName(img.src)[0];
  return {t: e ? e.responseEnd : null};
}"""


def _visit(browser, url, throttle=False):
    """Load ``url`` in a new context; returns the bytes on the wire and decoded,
    per URL, and the page's paint entries (ms)."""
    context = browser.new_context(viewport={"width": 1280, "height": 900},
                                  service_workers="block")
    try:
        page = context.new_page()
        cdp = context.new_cdp_session(page)
        cdp.send("Network.enable")
        cdp.send("Network.setCacheDisabled", {"cacheDisabled": True})
        if throttle:
            rate = MBIT_S * 1e6 / 8                     # bytes per second
            cdp.send("Network.emulateNetworkConditions", {
                "offline": False, "latency": LATENCY_MS,
                "downloadThroughput": rate, "uploadThroughput": rate})
        urls, wire, decoded = {}, {}, {}
        cdp.on("Network.requestWillBeSent",
               lambda e: urls.__setitem__(e["requestId"], e["request"]["url"]))
        cdp.on("Network.dataReceived", lambda e: decoded.__setitem__(
            e["requestId"], decoded.get(e["requestId"], 0) + e["dataLength"]))
        cdp.on("Network.loadingFinished",
               lambda e: wire.__setitem__(e["requestId"], e["encodedDataLength"]))
        page.goto(url, wait_until="load", timeout=WAIT_MS)
        page.wait_for_function("""() => performance.getEntriesByType('paint')
            .some(e => e.name === 'first-contentful-paint')""", timeout=WAIT_MS)
        paint = {e["name"]: e["startTime"] for e in page.evaluate(
            "() => performance.getEntriesByType('paint').map(e => e.toJSON())")}
        page.wait_for_function(JS_WIDGETS_RENDERED, timeout=WAIT_MS)
        first_frame = None
        n_explorers = page.locator(".cc-static-explorer").count()
        if n_explorers:
            page.wait_for_function(JS_FIRST_FRAME, timeout=WAIT_MS)
            first_frame = page.evaluate(JS_FIRST_FRAME)["t"]
        page.wait_for_load_state("networkidle", timeout=WAIT_MS)
        by_url = {}
        for rid, n in wire.items():
            u = urls.get(rid, rid)
            w, d = by_url.get(u, (0, 0))
            by_url[u] = (w + n, d + decoded.get(rid, 0))
        return dict(by_url=by_url, wire=sum(w for w, _ in by_url.values()),
                    decoded=sum(d for _, d in by_url.values()), paint=paint,
                    first_frame=first_frame, n_explorers=n_explorers)
    finally:
        context.close()


@pytest.fixture(scope="session")
def loads(browser, compressing_book_server, once_per_run):
    """``{page: visit}`` of every page of the table of contents (no throttling).

    Each page is visited once in the whole run (``once_per_run``), whichever
    worker asks.  Workers go through the pages in opposite orders, so that two of
    them share the visits instead of waiting for each other's."""
    worker = os.environ.get("PYTEST_XDIST_WORKER", "gw0")
    order = PAGES if int(worker.removeprefix("gw") or 0) % 2 == 0 else PAGES[::-1]
    out = {p: once_per_run(f"light-{p}",
                           lambda p=p: _visit(browser, f"{compressing_book_server}/{p}.html"))
           for p in order}
    return {p: out[p] for p in PAGES}


def _mb(n):
    return f"{n / 1e6:.2f} MB"


def test_every_page_fetches_at_most_2_mb_before_a_slider_moves(loads):
    heavy = {p: f"{_mb(v['wire'])} on the wire ({_mb(v['decoded'])} decoded)"
             for p, v in loads.items() if v["wire"] > PAGE_LOAD_MB * 1e6}
    for p, v in sorted(loads.items(), key=lambda kv: -kv[1]["wire"])[:N_HEAVIEST]:
        top = sorted(v["by_url"].items(), key=lambda kv: -kv[1][0])[:3]
        print(f"{p}: {_mb(v['wire'])} on the wire, {_mb(v['decoded'])} decoded, "
              f"{len(v['by_url'])} requests; largest: "
              + ", ".join(f"{u.rsplit('/', 1)[-1]} {_mb(w)}" for u, (w, _) in top))
    assert not heavy, f"pages over {PAGE_LOAD_MB} MB before a slider moves: {heavy}"


def test_a_page_fetches_only_the_frames_its_explorers_show(loads):
    # one picture, and at most one sound, per explorer: the frames the sliders
    # do not show are fetched when a slider reaches them
    many = {}
    for p, v in loads.items():
        files = [u for u in v["by_url"] if "/_static/explorer-files/" in u]
        if len(files) > 2 * v["n_explorers"]:
            many[p] = f"{len(files)} frame files for {v['n_explorers']} explorer(s)"
    assert not many, f"frames fetched at load: {many}"
    assert any(v["n_explorers"] for v in loads.values())


@pytest.mark.parametrize("rank", range(N_HEAVIEST))
def test_the_heaviest_pages_paint_within_3_s_at_5_mbit(browser, compressing_book_server,
                                                        loads, rank, machine_use):
    page_name = sorted(loads, key=lambda p: -loads[p]["wire"])[rank]
    # a time: measured while no JupyterLab Run All loads the other worker
    with machine_use(exclusive=True):
        v = _visit(browser, f"{compressing_book_server}/{page_name}.html", throttle=True)
    fcp = v["paint"].get("first-contentful-paint")
    frame = v["first_frame"]
    print(f"{page_name} at {MBIT_S} Mbit/s: first contentful paint "
          f"{fcp / 1e3 if fcp is not None else float('nan'):.2f} s, first explorer picture "
          + (f"{frame / 1e3:.2f} s" if frame else "none")
          + f"; {_mb(v['wire'])} on the wire before a slider moves")
    assert fcp is not None, f"{page_name}: no first-contentful-paint entry"
    assert fcp <= FIRST_PAINT_S * 1e3, (
        f"{page_name}: first contentful paint after {fcp / 1e3:.2f} s at {MBIT_S} Mbit/s "
        f"(budget {FIRST_PAINT_S} s)")
