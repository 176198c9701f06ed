"""Pages are light: what a reader's browser fetches before a slider moves, and how
soon a page paints on a slow connection.

Every page of the table of contents is visited once in chromium (offline, see
conftest), from a server that compresses text as web hosts do
(``compressing_book_server``), with the browser's cache off, and left to
settle as a reader who has not touched a slider sees it: painted, widgets
rendered, the first explorer's picture arrived, the network idle.  That is the
run's shared visit of the page at the desktop width (``conftest.visit``), which
keeps this record before it goes on to load the lazy pictures and the sounds.
The bytes on the wire (CDP ``Network.loadingFinished``: the page, its
stylesheets, scripts and fonts, the picture each explorer shows first) are at
most :data:`PAGE_LOAD_MB`.

The :data:`N_HEAVIEST` pages that fetch the most are then loaded again over a
:data:`MBIT_S` Mbit/s connection with :data:`LATENCY_MS` ms of latency
(chromium's throttling, CDP ``Network.emulateNetworkConditions``, no cache):
their first contentful paint (``performance.getEntriesByType('paint')``) is
within :data:`FIRST_PAINT_S` s.  They are loaded one after the other while
no JupyterLab Run All runs on another worker (``machine_use``).  The time until the first explorer's picture
has arrived is printed beside it.
"""
from __future__ import annotations

import pytest

from conftest import (LIGHT_WIDTH, settled_before_a_slider_moves, toc_pages,
                      watch_network)

pytestmark = pytest.mark.browser

PAGES = toc_pages()
PAGE_LOAD_MB = 2.0
N_HEAVIEST = 5
MBIT_S = 5
LATENCY_MS = 40
FIRST_PAINT_S = 3.0
WAIT_MS = 60_000


def _visit(browser, url, throttle=False):
    """Load ``url`` in a new context over a throttled connection, until the first
    explorer's picture has arrived (``conftest.settled_before_a_slider_moves``
    without waiting for the network to be idle: what the pages fetch is
    measured unthrottled, by ``loads``)."""
    context = browser.new_context(viewport={"width": 1280, "height": 900},
                                  service_workers="block")
    try:
        page = context.new_page()
        cdp, so_far = watch_network(context, page)
        if throttle:
            rate = MBIT_S * 1e6 / 8                     # bytes per second
            cdp.send("Network.emulateNetworkConditions", {
                "offline": False, "latency": LATENCY_MS,
                "downloadThroughput": rate, "uploadThroughput": rate})
        page.goto(url, wait_until="load", timeout=WAIT_MS)
        return settled_before_a_slider_moves(page, so_far, WAIT_MS, idle=False)
    finally:
        context.close()


@pytest.fixture(scope="session")
def loads(visit):
    """``{page: what it fetched}`` for every page of the table of contents (no
    throttling): the network record of the run's shared visit at the desktop
    width, taken before that visit loads the lazy pictures and the sounds."""
    return {p: visit(p, LIGHT_WIDTH, "network") for p in PAGES}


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


@pytest.fixture(scope="session")
def throttled(browser, compressing_book_server, loads, machine_use, once_per_run):
    """``[(page, visit)]`` of the :data:`N_HEAVIEST` pages that fetch the most, each
    loaded over the throttled connection, heaviest first.

    The five are timed one after the other under one hold of the machine (no
    JupyterLab Run All loads the other worker meanwhile), once in the run: a
    worker that waits for the machine waits once, not before each page."""
    heaviest = sorted(loads, key=lambda p: -loads[p]["wire"])[:N_HEAVIEST]

    def measure():
        with machine_use(exclusive=True):
            return [[p, _visit(browser, f"{compressing_book_server}/{p}.html", throttle=True)]
                    for p in heaviest]
    return once_per_run("light-throttled-" + ",".join(heaviest), measure)


@pytest.mark.parametrize("rank", range(N_HEAVIEST))
def test_the_heaviest_pages_paint_within_3_s_at_5_mbit(throttled, loads, rank):
    page_name, v = throttled[rank]
    fcp = v["paint"].get("first-contentful-paint")
    frame = v["first_frame"]
    print(f"{page_name} at {MBIT_S} Mbit/s: first contentful paint "
          f"{fcp / 1e3 if fcp is not None else float('nan'):.2f} s, first explorer picture "
          + (f"{frame / 1e3:.2f} s" if frame else "none")
          + f"; {_mb(loads[page_name]['wire'])} on the wire before a slider moves")
    assert fcp is not None, f"{page_name}: no first-contentful-paint entry"
    assert fcp <= FIRST_PAINT_S * 1e3, (
        f"{page_name}: first contentful paint after {fcp / 1e3:.2f} s at {MBIT_S} Mbit/s "
        f"(budget {FIRST_PAINT_S} s)")
