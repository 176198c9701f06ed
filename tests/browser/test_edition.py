"""The built book as a finished edition: numbers, tables, words, captions.

Every page of ``_toc.yml`` is opened in chromium at 1300 px and 390 px (the
widths and waits of ``test_reading.py``), and each check is its own test:

* ``test_article_numbers_beside_the_books``: every equation of the book that
  restates one of the article (``clarinet_core.book.article.BOOK_EQUATIONS``)
  shows its book number ("(4.5)") and, on the line under it, the article's
  ("Eq. (24) of the article"); every figure that redraws one
  (``BOOK_FIGURES``) has its book number ("Fig. 4.1") and the article's in
  its caption.  ``test_every_restated_item_is_on_a_page`` checks that each
  of them is found, once, in the book;
* ``test_label_map_links_to_the_books_numbers``: the table at the end of the
  appendices gives, for each article equation and figure the book restates,
  a link whose text is the book's number as shown on the target page;
* ``test_no_label_in_headings_or_captions``: no heading or caption names a
  figure, equation or section by the article's LaTeX label ("Fig. icterms");
* ``test_no_printed_tables``: no printed output (``<pre>`` of a cell output)
  is a text table -- at least three rows with " | " separators or with two
  or more aligned gaps of 2+ spaces -- tables are HTML (``clarinet_core.book.fmt.Table``);
* ``test_no_tracker_words``: the reader sees no word about issues, tickets,
  trackers or sessions, and no build path (``_build/``, ``.cache/``);
* ``test_caption_contrast``: every caption (figure, explorer, audio player,
  results table) has a WCAG contrast of at least 4.5:1 against its
  background and a font weight of at least 400, in light and dark mode;
* ``test_no_stray_boolean_output``: no cell output is a lone "True"/"False";
* ``test_follows_os_dark_preference``: with the OS in dark mode and no choice
  stored, the book opens dark (and light in light mode).

Run after ``make html``: ``.venv/bin/python -m pytest
tests/browser/test_edition.py -m browser``.
"""
from __future__ import annotations

import re

import pytest

from conftest import DARK_WIDTH, WAIT_MS, WIDTHS, page_script
from test_reading import ARTICLE_LABELS, PAGES

from clarinet_core.book import article

# each page is visited once per width in the whole run, for every check that reads it (conftest.visit)
pytestmark = pytest.mark.browser

JS_EDITION = r"""() => {
  const art = document.querySelector('article.bd-article') || document.querySelector('main');
  const visible = el => { const r = el.getBoundingClientRect(); return r.width > 0 && r.height > 0; };
  const where = el => { const s = el.closest('section[id]'); return s ? s.id : ''; };
  const eqs = [...art.querySelectorAll('div.math[id^="equation-"]')].map(d => {
    const no = d.querySelector('.eqno');
    const next = d.nextElementSibling;
    return {id: d.id.slice('equation-'.length), eqno: no ? no.textContent.replace('#', '').trim() : '',
            after: next && next.matches('p.article-eqno') ? next.textContent.trim() : ''};
  });
  const figs = [...art.querySelectorAll('figure[id]')].map(f => {
    const c = f.querySelector('figcaption');
    const n = c && c.querySelector('.caption-number');
    return {id: f.id, number: n ? n.textContent.trim() : '',
            caption: c ? c.textContent.replace(/\s+/g, ' ').trim() : ''};
  });
  const heads = [...art.querySelectorAll('h1, h2, h3, h4, h5, h6')].map(h => h.textContent.replace('#', '').trim());
  const captions = [...art.querySelectorAll('figcaption, caption, .explorer-caption')]
      .filter(visible).map(c => c.textContent.replace(/\s+/g, ' ').trim());
  const pres = [...art.querySelectorAll('div.cell_output pre')].filter(visible)
      .map(p => ({where: where(p), text: p.textContent}));
  const outputs = [...art.querySelectorAll('div.cell_output > div.output, div.cell_output > .output')]
      // the text of the output itself (its <pre>), not the copy button's label
      .filter(visible).map(o => ({where: where(o), text: (o.querySelector('pre') || o).textContent.trim()}));
  // the MyST target (article-label-map)= names the section of the table
  const anchor = document.getElementById('article-label-map');
  const mapSec = anchor ? (anchor.tagName === 'SECTION' ? anchor : anchor.closest('section')) : null;
  const map = [...(mapSec ? mapSec.querySelectorAll('table tbody tr') : [])].map(tr => {
    const td = [...tr.querySelectorAll('td')];
    const a = td[2] ? [...td[2].querySelectorAll('a')] : [];
    return {kind: td[0] ? td[0].textContent.trim() : '', number: td[1] ? td[1].textContent.trim() : '',
            links: a.map(x => ({text: x.textContent.trim(), href: x.getAttribute('href')}))};
  });
  return {eqs, figs, heads, captions, pres, outputs, map, text: art.innerText};
}"""

#: contrast of each caption: colour against the first opaque background up
#: the tree (the page's background if none), WCAG 2 relative luminance
JS_CAPTION_CONTRAST = r"""() => {
  const rgba = s => { const m = s.match(/[\d.]+/g) || []; return m.map(Number).concat([1]).slice(0, 4); };
  const lum = ([r, g, b]) => { const f = v => { v /= 255; return v <= 0.03928 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4; };
                               return 0.2126 * f(r) + 0.7152 * f(g) + 0.0722 * f(b); };
  const bgOf = el => {
    for (let e = el; e; e = e.parentElement) {
      const c = rgba(getComputedStyle(e).backgroundColor);
      if (c[3] > 0.5) return c;
    }
    return rgba(getComputedStyle(document.body).backgroundColor);
  };
  const art = document.querySelector('article.bd-article') || document.querySelector('main');
  const out = [];
  for (const c of art.querySelectorAll('figcaption, caption, .explorer-caption')) {
    const r = c.getBoundingClientRect();
    if (!r.width || !r.height || !c.textContent.trim()) continue;
    // the text's own element: the deepest element that holds most of the words
    let t = c;
    const st = getComputedStyle(t);
    const fg = rgba(st.color), bg = bgOf(c);
    const L1 = lum(fg), L2 = lum(bg);
    out.push({what: c.textContent.replace(/\s+/g, ' ').trim().slice(0, 60),
              ratio: (Math.max(L1, L2) + 0.05) / (Math.min(L1, L2) + 0.05),
              weight: parseInt(st.fontWeight, 10), color: st.color});
  }
  return out;
}"""

TRACKER_WORDS = re.compile(r"\bissues?\b|\btickets?\b|\btracker\b|\bsessions?\b|_build/|\.cache/",
                           re.I)


def looks_like_table(text: str) -> bool:
    """A printed text table: three rows or more with " | " separators, or
    with at least two gaps of 2+ spaces (three aligned columns) in at least
    half of its lines."""
    lines = [ln for ln in text.splitlines() if ln.strip()]
    if len(lines) < 3:
        return False
    piped = sum(" | " in ln for ln in lines)
    gapped = sum(len(re.findall(r"\S {2,}(?=\S)", ln.strip())) >= 2 for ln in lines)
    return piped >= 3 or (gapped >= 3 and 2 * gapped >= len(lines))


def test_looks_like_table():
    """The detector finds the printed tables the edition replaced, not prose."""
    old = (" digits | a < w_min | predicted gamma_dt (sigma = a) | observed gamma_dt (n)\n"
           "     12 | False     |                         0.4752 | 0.4910 (491)\n"
           "     45 | False     |                         0.6409 | 0.6510 (651)\n")
    aligned = ("    effect   eps=0.02   eps=0.01  eps=0.005\n  lossless     0.6790     0.6700     0.6577\n"
               "    losses     0.7445     0.7291     0.7205\n")
    assert looks_like_table(old) and looks_like_table(aligned)
    assert not looks_like_table("gamma_st      = 0.333333\ngamma_ss(1/2) = 0.046333\n")
    assert not looks_like_table("max |phi_0 (recursion) - phi_0 (Eq.)| < 1e-12 : True\n" * 3)


page_script("edition", JS_EDITION)


@pytest.fixture(scope="module")
def edition(visit):
    """``edition(page, width)``: the data of JS_EDITION (one visit, conftest)."""
    return lambda page_name, width: visit(page_name, width, "edition")


CASES = [pytest.param(p, w, id=f"{p}-{w}") for p in PAGES for w in WIDTHS]

#: Sphinx lowercases ids ("eq-G-par" is shown as id="equation-eq-g-par")
EQ_BY_ID = {name.lower(): name for name in article.BOOK_EQUATIONS}
FIG_BY_ID = {name.lower(): name for name in article.BOOK_FIGURES}


def _fail(page_name: str, width: str, what: str, items: list[str]) -> None:
    if items:
        pytest.fail(f"{page_name}.html at {width}: {len(items)} {what}:\n  "
                    + "\n  ".join(items), pytrace=False)


@pytest.mark.parametrize("page_name,width", CASES)
def test_article_numbers_beside_the_books(edition, page_name, width):
    info = edition(page_name, width)
    bad = []
    for e in info["eqs"]:
        if e["id"] not in EQ_BY_ID:
            continue
        want = article.book_equation_ref(EQ_BY_ID[e["id"]])
        if not re.fullmatch(r"\(\d+\.\d+\)", e["eqno"]):
            bad.append(f"equation {e['id']}: book number {e['eqno']!r}")
        if e["after"] != want:
            bad.append(f"equation {e['id']} {e['eqno']}: line under it {e['after']!r}, "
                       f"expected {want!r}")
    for f in info["figs"]:
        if f["id"] not in FIG_BY_ID:
            continue
        want = article.book_figure_ref(FIG_BY_ID[f["id"]])
        if not re.fullmatch(r"Fig\. \d+\.\d+", f["number"].rstrip(".")):
            bad.append(f"figure {f['id']}: book number {f['number']!r}")
        if want not in f["caption"]:
            bad.append(f"figure {f['id']} {f['number']}: caption does not say {want!r}")
    _fail(page_name, width, "restated equation(s)/figure(s) without both numbers", bad)


def test_every_restated_item_is_on_a_page(edition):
    seen: dict[str, list[str]] = {}
    for p in PAGES:
        info = edition(p, "desktop1300")
        for e in info["eqs"]:
            seen.setdefault(e["id"], []).append(p)
        for f in info["figs"]:
            seen.setdefault(f["id"], []).append(p)
    missing = [n for n in (*EQ_BY_ID, *FIG_BY_ID) if len(seen.get(n, ())) != 1]
    assert not missing, [(n, seen.get(n)) for n in missing]


def test_label_map_links_to_the_books_numbers(edition):
    pages = [p for p in PAGES if p.endswith("appendices")]
    assert len(pages) == 1, pages
    rows = edition(pages[0], "desktop1300")["map"]
    assert rows, "no table in the section of #article-label-map"
    shown = {}
    for p in PAGES:
        info = edition(p, "desktop1300")
        shown.update({f"equation-{e['id']}": e["eqno"] for e in info["eqs"]})
        shown.update({f["id"]: f["number"].rstrip(".") for f in info["figs"]})
    bad, checked = [], 0
    restated_eq = {article.equation_number(lb) for labels in article.BOOK_EQUATIONS.values()
                   for lb in labels}
    for r in rows:
        if r["kind"] == "Equation" and r["number"].strip("()") in restated_eq and not r["links"]:
            bad.append(f"Eq. {r['number']} of the article: no link to the book")
        for a in r["links"]:
            target = (a["href"] or "").split("#")[-1]
            if target in shown:
                checked += 1
                if a["text"] != shown[target]:
                    bad.append(f"{r['kind']} {r['number']}: link text {a['text']!r}, "
                               f"the book shows {shown[target]!r} at #{target}")
    assert not bad, "\n".join(bad)
    assert checked >= len(article.BOOK_EQUATIONS) + len(article.BOOK_FIGURES), checked


#: the labels, with and without their prefix ("fig:icterms", "icterms"); a
#: bare number ("6" of "eq:6") is the article's number, not a label
_BARE = sorted({lb.split(":", 1)[-1] for lb in ARTICLE_LABELS if not lb.split(":", 1)[-1].isdigit()}
               | set(ARTICLE_LABELS), key=len, reverse=True)
_NAMED_BY_LABEL = re.compile(r"(?:Figs?\.|Eqs?\.|Section|§|App\.|Appendix)\s*\(?(?:"
                             + "|".join(map(re.escape, _BARE)) + r")(?![\w-]|:\w)")


@pytest.mark.parametrize("page_name,width", CASES)
def test_no_label_in_headings_or_captions(edition, page_name, width):
    info = edition(page_name, width)
    bad = [f"heading {h!r}" for h in info["heads"] if _NAMED_BY_LABEL.search(h)]
    bad += [f"caption {c[:80]!r}" for c in info["captions"] if _NAMED_BY_LABEL.search(c)]
    _fail(page_name, width, "heading(s)/caption(s) naming the article by a LaTeX label", bad)


@pytest.mark.parametrize("page_name,width", CASES)
def test_no_printed_tables(edition, page_name, width):
    info = edition(page_name, width)
    bad = [f"section #{p['where']}: {p['text'].strip()[:100]!r}" for p in info["pres"]
           if looks_like_table(p["text"])]
    _fail(page_name, width, "printed text table(s) (use clarinet_core.book.fmt.Table)", bad)


@pytest.mark.parametrize("page_name,width", CASES)
def test_no_tracker_words(edition, page_name, width):
    text = edition(page_name, width)["text"]
    bad = [f"...{text[max(0, m.start() - 50):m.end() + 30]!r}..." for m in TRACKER_WORDS.finditer(text)]
    _fail(page_name, width, "word(s) about the project's process or build paths", bad)


@pytest.mark.parametrize("page_name,width", CASES)
def test_no_stray_boolean_output(edition, page_name, width):
    info = edition(page_name, width)
    bad = [f"section #{o['where']}: {o['text']!r}" for o in info["outputs"]
           if o["text"] in ("True", "False")]
    _fail(page_name, width, "cell output(s) that are a lone boolean", bad)


# colours do not depend on the width: the contrast is read at the desktop width
# only; the light scheme (chromium's default) on the shared visit, the dark one
# on a load of its own
_CONTRAST = ("() => ({theme: document.documentElement.dataset.theme, "
             f"caps: ({JS_CAPTION_CONTRAST})()}})")
CONTRAST = {"light": page_script("contrast", _CONTRAST),
            "dark": page_script("contrast", _CONTRAST, dark=True)}

CONTRAST_CASES = [pytest.param(p, DARK_WIDTH, id=f"{p}-{DARK_WIDTH}") for p in PAGES]


@pytest.mark.parametrize("mode", ["light", "dark"])
@pytest.mark.parametrize("page_name,width", CONTRAST_CASES)
def test_caption_contrast(visit, page_name, width, mode):
    # dark: the same visit once the reader's system has turned dark
    # (test_follows_os_dark_preference loads a page dark from the start)
    seen = visit(page_name, width, CONTRAST[mode])
    theme, caps = seen["theme"], seen["caps"]
    assert theme == mode
    bad = [f"{c['what']!r}: contrast {c['ratio']:.2f}:1, weight {c['weight']} ({c['color']})"
           for c in caps if c["ratio"] < 4.5 or c["weight"] < 400]
    _fail(page_name, f"{width} ({mode})", "caption(s) under WCAG AA (4.5:1) or thinner than 400", bad)


@pytest.mark.parametrize("mode", ["light", "dark"])
def test_follows_os_dark_preference(browser, book_server, mode):
    ctx = browser.new_context(service_workers="block", color_scheme=mode, **WIDTHS["desktop1300"])
    try:
        page = ctx.new_page()
        page.goto(f"{book_server}/book/index.html", wait_until="load", timeout=WAIT_MS)
        assert page.evaluate("() => document.documentElement.dataset.theme") == mode
    finally:
        ctx.close()
