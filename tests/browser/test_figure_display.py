"""Figures are shown at the size they were drawn for, and sharp (issue 13, point 8).

The book draws every figure at 100 CSS px per inch, at most 6.88 in wide
(the 688 px text column of a 1300 px desktop), with no text under 7.5 pt:
``tests/test_figures_legible.py`` checks the drawing side. This file checks
the page side, in chromium, on every page of ``_toc.yml``:

* ``test_static_figures_not_resized`` (1300 px): each figure of a cell
  output (outside widgets) is shown at its CSS size, the ``width`` the inline
  backend gives it (``style="width: ...px"``, within 2 %): not shrunk, so its 7.5 pt text is 10.4 px;
* ``test_static_figures_hidpi`` (1300 px and 390 px): each has at least
  1.9 device pixels per CSS pixel shown (``clarinet_core.book.figures.book_png``: 2);
* ``test_explorer_frames_not_enlarged`` (1300 px): each visible explorer
  picture is shown at its CSS size (within 2 %) and has at least 1.2 image
  pixels per CSS pixel (precomputed frames: 1.25, ``clarinet_core.book.images.FRAME_SCALE``);
* at 390 px pictures may shrink to the column, keeping their aspect ratio
  (``test_pictures_keep_aspect``).

Run after ``make html``: ``.venv/bin/python -m pytest
tests/browser/test_figure_display.py -m browser``.
"""
from __future__ import annotations

import pytest

# the pages, the two widths and the widget wait of the reading tests
from conftest import WIDTHS, page_script
from test_reading import PAGES

# each page is visited once per width in the whole run, for every check that reads it (conftest.visit)
pytestmark = pytest.mark.browser

JS_IMAGES = r"""() => {
  const art = document.querySelector('article.bd-article') || document.querySelector('main');
  const out = [];
  for (const i of art.querySelectorAll('img')) {
    const r = i.getBoundingClientRect();
    if (r.width === 0 || !i.naturalWidth) continue;          // a hidden frame of a Stack
    const widget = !!i.closest('.jupyter-widgets');
    if (!widget && !i.closest('.cell_output')) continue;     // logos, icons
    const sec = i.closest('section[id]');
    out.push({kind: widget ? 'explorer' : 'figure', where: sec ? sec.id : '',
              attr: parseFloat(i.style.width) || parseFloat(i.getAttribute('width')) || null,
              shown: r.width, shownH: r.height,
              natural: i.naturalWidth, naturalH: i.naturalHeight});
  }
  return out;
}"""


page_script("images", JS_IMAGES)


@pytest.fixture(scope="module")
def images(visit):
    """``images(page, width)``: the pictures of JS_IMAGES (one visit, conftest)."""
    return lambda page_name, width: visit(page_name, width, "images")


def _describe(i: dict) -> str:
    return (f"{i['kind']} in #{i['where']}: {i['natural']}x{i['naturalH']} px image, "
            f"width attribute {i['attr']}, shown {i['shown']:.0f}x{i['shownH']:.0f}")


def _fail(page, width, what, bad):
    if bad:
        pytest.fail(f"{page}.html at {width}: {len(bad)} {what}:\n  " + "\n  ".join(bad),
                    pytrace=False)


@pytest.mark.parametrize("page_name", PAGES)
def test_static_figures_not_resized(images, page_name):
    figs = [i for i in images(page_name, "desktop1300") if i["kind"] == "figure"]
    bad = [_describe(i) for i in figs
           if i["attr"] is None or abs(i["shown"] / i["attr"] - 1) > 0.02]
    _fail(page_name, "desktop1300", "figures not shown at their CSS size", bad)


@pytest.mark.parametrize("width", WIDTHS)
@pytest.mark.parametrize("page_name", PAGES)
def test_static_figures_hidpi(images, page_name, width):
    figs = [i for i in images(page_name, width) if i["kind"] == "figure"]
    bad = [_describe(i) for i in figs if i["natural"] / i["shown"] < 1.9]
    _fail(page_name, width, "figures with fewer than 1.9 px per CSS px", bad)


@pytest.mark.parametrize("page_name", PAGES)
def test_explorer_frames_not_enlarged(images, page_name):
    pics = [i for i in images(page_name, "desktop1300") if i["kind"] == "explorer"]
    bad = [_describe(i) for i in pics
           if i["attr"] is None or abs(i["shown"] / i["attr"] - 1) > 0.02
           or i["natural"] / i["shown"] < 1.2]
    _fail(page_name, "desktop1300", "explorer pictures resized or under 1.2 px per CSS px", bad)


@pytest.mark.parametrize("width", WIDTHS)
@pytest.mark.parametrize("page_name", PAGES)
def test_pictures_keep_aspect(images, page_name, width):
    bad = [_describe(i) for i in images(page_name, width)
           if abs((i["shown"] / i["shownH"]) / (i["natural"] / i["naturalH"]) - 1) > 0.02]
    _fail(page_name, width, "pictures with a distorted aspect ratio", bad)


def test_checks_see_pictures(images):
    # must be able to fail: the chapter of Fig. 7 of the article has a figure
    # and an explorer picture
    kinds = {i["kind"] for i in images("book/08_example_below", "desktop1300")}
    assert kinds == {"figure", "explorer"}
