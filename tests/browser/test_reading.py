"""The built book as a reader holds it: layout and naming checks (issue 13).

Every page of ``_toc.yml`` is opened in chromium at two widths, a 1300 px
desktop and a 390 px phone (touch, mobile viewport), and each check below is
its own test, parametrized by page and width, so that a failure names the
page, the width and the elements:

* ``test_no_overflow``: no element sticks out of the content column
  (``article.bd-article``, content box, 2 px tolerance) unless it is inside a
  scroll container (``overflow-x: auto|scroll``) that lies in the column;
  and no element is cut by an ``overflow-x: hidden|clip`` box;
* ``test_scrollbars_visible``: every scroll container whose content is wider
  than it shows a scrollbar that takes room on the page (not an overlay
  scrollbar that appears only while scrolling; ``scrollbar-width`` not
  ``none``).  Playwright hides scrollbars in headless chromium by default
  (``--hide-scrollbars``), so these tests launch their own chromium without
  that flag;
* ``test_headings_not_double_numbered``: no heading reads "3.2. 3.2 ...":
  the text after the theme's section number does not start with a number;
* ``test_no_article_label_in_prose`` / ``test_no_article_label_in_code``: no
  visible text uses one of the article's LaTeX labels (``ARTICLE_LABELS``,
  the ``\\label{...}`` of the article source, in order) as a name, except
  inside the mapping table, the element with id or class
  ``article-label-map`` (``MAPPING_TABLE``; e.g. a MyST target
  ``(article-label-map)=`` before its heading, or ``:name: article-label-map``
  on a table directive).  A label matches with its prefix ("eq:sol_stat") or
  without it ("sol_stat") when the bare name cannot be an ordinary word
  (it has a digit, "_", "-", ":" or an inner capital);
* ``test_display_math_fits``: no display equation (MathJax
  ``mjx-container[display="true"]``) is wider than its room, the column less
  its equation number, so that none scrolls sideways (``WIDE_MATH_ALLOWED``
  lists the exceptions, each with its reason);
* ``test_punctuation_stays_with_math``: no "." "," ";" ":" ")" after an
  inline formula starts a new line (book/_js/math-punctuation.js);
* ``test_no_raw_myst_markup``: no MyST source left in the prose (a
  directive fence "```{name}" or ":::{name}", an option line ":class: note",
  a role "{glue:text}`key`"): a fence that did not parse shows as text;
* ``test_no_nbval_text``: no visible "NBVAL" (nbval reads cell tags);
* ``test_figures_have_captions``: every figure (an image of a cell output
  outside a widget) and every explorer (a widget view of a cell output) has
  a caption: a ``<figure>`` around it with a non-empty ``<figcaption>``, or,
  for an explorer, a non-empty element of class ``explorer-caption`` inside
  the widget;
* ``test_audio_players_labelled``: every ``<audio>`` has a name a reader or a
  screen reader gets: ``aria-label``, ``aria-labelledby``, ``title``, an
  enclosing ``<label>``, or a ``<figure>`` with a non-empty ``<figcaption>``.

Book-wide checks (one page each): the reference list is labelled by author
and year and each citation reads as its entry's label; the footer credits
the article (authors, 2015) and this edition separately; one search field on
the desktop; in dark mode widget areas follow the theme and figures are not
dimmed.

Text in a collapsed ``<details>`` (hidden code cells) counts as visible: a
click shows it.  Run after ``make html``:
``.venv/bin/python -m pytest tests/browser/test_reading.py -m browser``.
"""
from __future__ import annotations

import re

import pytest

from conftest import JS_MATHJAX_DONE, JS_WIDGETS_RENDERED, WAIT_MS, WIDTHS, page_script, toc_pages

# each page is visited once per width in the whole run, for every check that reads it (conftest.visit)
pytestmark = pytest.mark.browser

PAGES = toc_pages()
TOLERANCE_PX = 2

#: pages of the API reference (book/api/): code there is the package's own names
API_PAGES = "book/api/"

#: id / class of the one element allowed to show the article's LaTeX labels.
MAPPING_TABLE = "article-label-map"

#: The ``\label{...}`` of the article's LaTeX source, in order of appearance.
ARTICLE_LABELS = (
    "sec:introductionRe sec:clari-theo sec:elementary-modelRe nonlin_carac_2eq_ad "
    "carNL_beatreed eq:3 rep_FRe rep_GRe DiffEq_G_InflGamm sec:stat-regime-with "
    "fixed_point_G_def eqdiff_1ArtRec sec:stab-non-osc sol_stat "
    "figEDA:ExTrasCI1ArtRec1 sec:envel-after-dynam dynsys_ppAR dynsys_ppAR_a "
    "sec:ideal-case- zoom1 eq:6 exact_solution_w3Rec in prodint_w3Rec approx_in "
    "fig:wn05 eq:Wfunction sec:infl-prec-or eq:4 dyn_bif_digramArtRecNo "
    "eq:CondNumPeTer sec:traj-syst-affect eq:2 eq:bn eq:wngst eq:bngstwn1 "
    "eq:bngstwn2 eq:bngstwn3 sec:interr-ramps-contr Gamma_prof fig:algo eq:10 "
    "eq:WfunctionPl eq:rec-noise secAR:wplus eq:1 eq:14 eq:141 sec:examples "
    "sec:small-gamma_m fig:sim06 sec:large-gamma_m fig:sim09 sec:EffectNoise "
    "fig:sim-noise sec:concl sec:notation-table sec:perturb sec:pert-invcurve "
    "invcurve_1A invcurve_series eq:g_phi_series eq:phi-0 eq:phi_terms "
    "eqAR:ExpPhi1 eqAR:ExpPhi2 sec:pert-deriv fig:icterms eq:G-par eq:17 eq:15 "
    "eq:16 eqRec:GppF eq:18 sec:pert-terms eq:phi0 eq:phi1 eq:phi2 secan:Itilde "
    "eqRec:IDL2 eqRec:Ipp sec:detailBn eq:bngst_0An eq:bngstAn eq:bngst2An "
    "eq:SquareBraSimpAn eq:bngstwn1An"
).split()


def _label_names() -> list[str]:
    """Names to look for: each full label, and its bare name (after the
    ``eq:``/``fig:``/``sec:``... prefix) when that cannot be an ordinary word."""
    names: set[str] = set()
    for label in ARTICLE_LABELS:
        if ":" in label:
            names.add(label)
        bare = label.split(":", 1)[-1]
        distinctive = (re.search(r"[A-Za-z]", bare)
                       and (re.search(r"[0-9_:\-]", bare) or re.search(r".[A-Z]", bare)))
        if distinctive and len(bare) >= 3:
            names.add(bare.rstrip("-"))
    # longest first, so that "eq:bngstwn1An" wins over "bngstwn1"
    return sorted(names, key=len, reverse=True)


LABEL_NAMES = _label_names()

# ---------------------------------------------------------------------------
# JavaScript run in the page: everything the checks need, in one pass
# ---------------------------------------------------------------------------
JS_COLLECT = r"""([tol, mapId]) => {
  const art = document.querySelector('article.bd-article') || document.querySelector('main');
  const acs = getComputedStyle(art), ar = art.getBoundingClientRect();
  const colL = ar.left + parseFloat(acs.paddingLeft), colR = ar.right - parseFloat(acs.paddingRight);
  const rounded = x => Math.round(x);
  const describe = e => {
    let s = e.tagName.toLowerCase();
    if (e.id) s += '#' + e.id;
    const cls = [...e.classList].filter(c => !/^(docutils|notranslate|nohighlight|lm-Widget|jupyter-widgets-disconnected)$/.test(c)).slice(0, 3);
    if (cls.length) s += '.' + cls.join('.');
    const sec = e.closest('section[id]');
    const t = (e.innerText || e.textContent || '').replace(/\s+/g, ' ').trim().slice(0, 70);
    return `${s}${sec ? ' in section #' + sec.id : ''}${t ? ' "' + t + '"' : ''}`;
  };
  const rendered = e => e.getClientRects().length > 0 && getComputedStyle(e).visibility !== 'hidden';
  // ---- overflow and scroll containers
  const overflow = [], clipped = [], scrollers = [];
  const all = [...art.querySelectorAll('*')];
  const clipBox = new Map();   // element -> nearest ancestor with overflow-x != visible
  // width of what a box really draws: its descendants' boxes (MathJax's
  // assistive MathML is an invisible, clipped copy: not counted)
  const extent = e => {
    const r = e.getBoundingClientRect();
    let left = r.left, right = r.right;
    for (const d of e.querySelectorAll('*')) {
      if (d.closest('mjx-assistive-mml')) continue;
      const dr = d.getBoundingClientRect();
      if (dr.width === 0 && dr.height === 0) continue;
      left = Math.min(left, dr.left); right = Math.max(right, dr.right);
    }
    return [left, right];
  };
  for (const e of all) {
    if (!rendered(e) || e.closest('mjx-assistive-mml')) continue;
    const s = getComputedStyle(e);
    const ox = s.overflowX;
    if (ox === 'visible' || e.scrollWidth <= e.clientWidth + 1) continue;
    const r = e.getBoundingClientRect();
    const [l, rr] = extent(e);
    const wider = Math.round((rr - l) - (r.width - parseFloat(s.borderLeftWidth) - parseFloat(s.borderRightWidth)));
    if (ox === 'auto' || ox === 'scroll') {
      if (wider <= 1) continue;
      const bar = e.offsetHeight - e.clientHeight - parseFloat(s.borderTopWidth) - parseFloat(s.borderBottomWidth);
      scrollers.push({what: describe(e), bar: bar, hidden: s.scrollbarWidth === 'none',
                      scroll: e.scrollWidth, client: e.clientWidth});
    } else if (wider > tol + 2 * (ox === 'clip' ? parseFloat(s.overflowClipMargin) || 0 : 0)
               && !e.closest('.widget-readout, .widget-slider, .noUi-target')) {
      clipped.push(`${describe(e)}: content ${Math.round(rr - l)} px cut to ${Math.round(r.width)} px`);
    }
  }
  for (const e of all) {
    if (!rendered(e) || e.closest('mjx-assistive-mml')) continue;
    const r = e.getBoundingClientRect();
    if (r.width === 0 || (r.right <= colR + tol && r.left >= colL - tol)) continue;
    // inside a box that scrolls or clips, lying in the column?  Then it is
    // that box's business (checked by the scroll / clip lists).
    let boxed = false;
    for (let a = e.parentElement; a && a !== art; a = a.parentElement) {
      const ox = getComputedStyle(a).overflowX;
      if (ox !== 'visible') { boxed = true; break; }
    }
    if (boxed) continue;
    // report the outermost element only
    const p = e.parentElement;
    if (p && p !== art) {
      const pr = p.getBoundingClientRect();
      if (pr.right > colR + tol || pr.left < colL - tol) continue;
    }
    overflow.push(`${describe(e)}: ${rounded(r.left)}..${rounded(r.right)} px, column ${rounded(colL)}..${rounded(colR)} px`);
  }
  // ---- headings
  const headings = [...art.querySelectorAll('h1, h2, h3, h4, h5, h6')].map(h => {
    const num = h.querySelector('.section-number');
    const clone = h.cloneNode(true);
    clone.querySelectorAll('.headerlink, .section-number').forEach(x => x.remove());
    return {num: num ? num.textContent.trim() : '', rest: clone.textContent.replace(/\s+/g, ' ').trim()};
  });
  // ---- visible text (prose and code), outside the mapping table
  const texts = [];
  const walker = document.createTreeWalker(art, NodeFilter.SHOW_TEXT, {acceptNode: n => {
    const p = n.parentElement;
    if (p.closest('script, style, mjx-assistive-mml, .headerlink, #' + mapId + ', .' + mapId))
      return NodeFilter.FILTER_REJECT;
    return NodeFilter.FILTER_ACCEPT; }});
  for (let n = walker.nextNode(); n; n = walker.nextNode()) {
    const p = n.parentElement;
    const inClosedDetails = p.closest('details:not([open])');
    if (!rendered(p) && !inClosedDetails) continue;
    const t = n.nodeValue;
    if (!t.trim()) continue;
    const code = !!p.closest('pre, code, .highlight, .cell_input, dt.sig, table.autosummary td:first-child');
    const where = p.closest('section[id]');
    texts.push({t: t, code: code, where: where ? where.id : ''});
  }
  // ---- figures, explorers, audio
  const capOf = e => {
    const f = e.closest('figure');
    const fc = f && f.querySelector('figcaption');
    return fc ? fc.innerText.trim() : '';
  };
  const figures = [...art.querySelectorAll('.cell_output img')]
      .filter(i => !i.closest('.jupyter-widgets'))
      .map(i => ({what: describe(i), src: (i.getAttribute('src') || '').slice(-20),
                  caption: capOf(i)}));
  const explorers = [...art.querySelectorAll('script[type="application/vnd.jupyter.widget-view+json"]')]
      .map(s => s.parentElement.querySelector(':scope > .jupyter-widgets, .jupyter-widgets'))
      .filter(Boolean)
      .map(w => {
        const inner = [...w.querySelectorAll('.explorer-caption')].map(c => c.innerText.trim()).filter(Boolean);
        const sec = w.closest('section[id]');
        return {what: `explorer${sec ? ' in section #' + sec.id : ''}`, caption: capOf(w) || inner.join(' ')};
      });
  const audio = [...art.querySelectorAll('audio')].map(a => {
    let name = a.getAttribute('aria-label') || a.getAttribute('title') || '';
    const lb = a.getAttribute('aria-labelledby');
    if (!name && lb) name = lb.split(/\s+/).map(id => (document.getElementById(id) || {}).textContent || '').join(' ');
    if (!name) { const l = a.closest('label'); if (l) name = l.innerText; }
    if (!name) name = capOf(a);
    const sec = a.closest('section[id]');
    return {what: `audio player${sec ? ' in section #' + sec.id : ''}`, name: (name || '').trim()};
  });
  // ---- punctuation alone at the start of a line after inline math
  const strayPunct = [];
  for (const m of art.querySelectorAll('span.math')) {
    let t = m.nextSibling;
    if (!t || t.nodeType !== 3 || !/^[.,;:)]/.test(t.nodeValue) || !rendered(m)) continue;
    const range = document.createRange(); range.setStart(t, 0); range.setEnd(t, 1);
    const pr = range.getBoundingClientRect(), mr = m.getBoundingClientRect();
    if (pr.height > 0 && pr.top >= mr.bottom - 2)
      strayPunct.push(`${describe(m.closest('p, li, figcaption, dd, td') || m)}: "${t.nodeValue.slice(0, 12)}" starts a line after ${m.textContent.slice(0, 40)}`);
  }
  // ---- display equations wider than the room they have (they scroll)
  const wideMath = [];
  const mathItems = (window.MathJax && MathJax.startup && MathJax.startup.document
                     && MathJax.startup.document.getMathItemsWithin)
      ? MathJax.startup.document.getMathItemsWithin(art) : [];
  for (const c of art.querySelectorAll('mjx-container[display="true"]')) {
    if (!rendered(c)) continue;
    const m = c.querySelector(':scope > mjx-math') || c;
    const [l, r] = extent(m);
    const cs = getComputedStyle(c), cr = c.getBoundingClientRect();
    const room = c.clientWidth - parseFloat(cs.paddingLeft) - parseFloat(cs.paddingRight);
    const outside = cr.right > colR + tol || cr.left < colL - tol;
    if (r - l <= room + tol && !outside) continue;
    const div = c.closest('div.math');
    const eqno = div && div.querySelector('.eqno');
    const item = mathItems.find(i => i.typesetRoot === c);
    const sec = c.closest('section[id]');
    wideMath.push({id: div && div.id ? div.id : '', eqno: eqno ? eqno.textContent.replace(/#/g, '').trim() : '',
                   width: rounded(r - l), room: rounded(room), outside: outside,
                   where: sec ? sec.id : '',
                   tex: item ? item.math.replace(/\s+/g, ' ').trim() : ''});
  }
  return {overflow, clipped, scrollers, headings, texts, figures, explorers, audio, strayPunct,
          wideMath, column: [rounded(colL), rounded(colR)]};
}"""

# ---------------------------------------------------------------------------
# one visit per page and width, shared by the checks
# ---------------------------------------------------------------------------
page_script("reading", JS_COLLECT, [TOLERANCE_PX, MAPPING_TABLE])


@pytest.fixture(scope="module")
def collected(visit):
    """``collected(page, width)``: the data of JS_COLLECT (one visit, conftest)."""
    return lambda page_name, width: visit(page_name, width, "reading")


CASES = [pytest.param(p, w, id=f"{p}-{w}") for p in PAGES for w in WIDTHS]


def _fail(page_name: str, width: str, what: str, items: list[str]) -> None:
    if items:
        pytest.fail(f"{page_name}.html at {width}: {len(items)} {what}:\n  "
                    + "\n  ".join(items), pytrace=False)


# ---------------------------------------------------------------------------
# tests
# ---------------------------------------------------------------------------
def test_label_names_are_distinctive():
    """The label list catches the names the issue found, and no plain word."""
    for seen in ("dyn_bif_digramArtRecNo", "figEDA:ExTrasCI1ArtRec1", "rep_FRe",
                 "CondNumPeTer", "bngstwn1", "sol_stat", "approx_in", "WfunctionPl", "phi0"):
        assert seen in LABEL_NAMES, seen
    for word in ("in", "examples", "concl", "perturb", "bn", "1", "algo"):
        assert word not in LABEL_NAMES, word


@pytest.mark.parametrize("page_name,width", CASES)
def test_no_overflow(collected, page_name, width):
    info = collected(page_name, width)
    _fail(page_name, width, "element(s) wider than the content column, outside any "
          "scroll container", info["overflow"])
    _fail(page_name, width, "element(s) cut by an overflow: hidden|clip box", info["clipped"])


@pytest.mark.parametrize("page_name,width", CASES)
def test_scrollbars_visible(collected, page_name, width):
    info = collected(page_name, width)
    bad = [f"{s['what']}: scrolls {s['scroll']} px in {s['client']} px with "
           + ("scrollbar-width: none" if s["hidden"] else f"a {s['bar']} px scrollbar")
           for s in info["scrollers"] if s["hidden"] or s["bar"] < 3]
    _fail(page_name, width, "scroll container(s) without a visible scrollbar", bad)


#: Display equations allowed to be wider than the column (they scroll in their
#: box, with the visible scrollbar of ``test_scrollbars_visible``):
#: ``(page, id of the div.math or the start of its TeX, width)`` -> the reason
#: it cannot be broken.  Keep it short: break long equations into rows instead.
WIDE_MATH_ALLOWED: dict[tuple[str, str, str], str] = {}


def _allowed(page_name: str, width: str, eq: dict) -> bool:
    return any(p == page_name and w == width and (key == eq["id"] or eq["tex"].startswith(key))
               for (p, key, w) in WIDE_MATH_ALLOWED)


@pytest.mark.parametrize("page_name,width", CASES)
def test_display_math_fits(collected, page_name, width):
    """No display equation is wider than the room it has in the column (the
    column less its equation number): a reader sees all of it, with no
    sideways scrolling.  Long equations are broken into aligned rows."""
    info = collected(page_name, width)
    bad = [f"{e['eqno'] or 'unnumbered'} ({e['id'] or 'no id'}, section #{e['where']}): "
           f"{e['width']} px in {e['room']} px{' (outside the column)' if e['outside'] else ''}: "
           f"{e['tex'][:120]}"
           for e in info["wideMath"] if not _allowed(page_name, width, e)]
    _fail(page_name, width, "display equation(s) wider than the column", bad)


@pytest.mark.parametrize("page_name,width", CASES)
def test_punctuation_stays_with_math(collected, page_name, width):
    info = collected(page_name, width)
    _fail(page_name, width, "punctuation mark(s) alone at the start of a line after "
          "inline math", info["strayPunct"])


@pytest.mark.parametrize("page_name,width", CASES)
def test_headings_not_double_numbered(collected, page_name, width):
    info = collected(page_name, width)
    bad = [f"{h['num']} {h['rest']!r}" for h in info["headings"]
           if re.match(r"(§\s*)?\d+(\.\d+)*\.?(\s|$)", h["rest"])]
    _fail(page_name, width, "heading(s) numbered twice (theme number, then a typed one)", bad)


_LABEL_RE = re.compile(r"(?<![A-Za-z0-9_:])(" + "|".join(re.escape(n) for n in LABEL_NAMES)
                       + r")(?![A-Za-z0-9_])")


def _label_hits(texts: list[dict], code: bool) -> list[str]:
    hits = []
    for t in texts:
        if t["code"] != code:
            continue
        for m in _LABEL_RE.finditer(t["t"]):
            a, b = max(0, m.start() - 30), m.end() + 30
            ctx = t["t"][a:b].replace("\n", " ")
            hits.append(f"{m.group(1)!r} in section #{t['where']}: ...{ctx}...")
    return hits


@pytest.mark.parametrize("page_name,width", CASES)
def test_no_article_label_in_prose(collected, page_name, width):
    info = collected(page_name, width)
    _fail(page_name, width, f"article LaTeX label(s) in the text, outside #{MAPPING_TABLE}",
          _label_hits(info["texts"], code=False))


@pytest.mark.parametrize("page_name,width", CASES)
def test_no_article_label_in_code(collected, page_name, width):
    if page_name.startswith(API_PAGES):
        pytest.skip("the API reference shows the package's names and keys, which may "
                    "hold a label (cases.sim06, CASES['zoom1']); its prose is checked")
    info = collected(page_name, width)
    _fail(page_name, width, "article LaTeX label(s) in code cells and outputs",
          _label_hits(info["texts"], code=True))


_RAW_MYST = re.compile(r"```\s*\{\w|:::\s*\{\w|^\s*:(class|name|label|align|width):\s"
                       r"|\{(glue|cite|ref|eq|doc|numref|math)(:\w+)?\}`", re.M)


@pytest.mark.parametrize("page_name,width", CASES)
def test_no_raw_myst_markup(collected, page_name, width):
    info = collected(page_name, width)
    bad = [f"section #{t['where']}: {t['t'].strip()[:90]!r}" for t in info["texts"]
           if not t["code"] and _RAW_MYST.search(t["t"])]
    _fail(page_name, width, "text(s) showing MyST source (a directive or role that "
          "did not parse)", bad)


@pytest.mark.parametrize("page_name,width", CASES)
def test_no_nbval_text(collected, page_name, width):
    info = collected(page_name, width)
    bad = [f"section #{t['where']}: {t['t'].strip()[:80]!r}" for t in info["texts"]
           if "NBVAL" in t["t"]]
    _fail(page_name, width, "visible NBVAL text(s)", bad)


@pytest.mark.parametrize("page_name,width", CASES)
def test_figures_have_captions(collected, page_name, width):
    info = collected(page_name, width)
    bad = [f"figure ({f['what']}, image ...{f['src']})" for f in info["figures"]
           if not f["caption"]]
    bad += [e["what"] for e in info["explorers"] if not e["caption"]]
    _fail(page_name, width, "figure(s)/explorer(s) without a caption", bad)


@pytest.mark.parametrize("page_name,width", CASES)
def test_audio_players_labelled(collected, page_name, width):
    info = collected(page_name, width)
    _fail(page_name, width, "audio player(s) without a label",
          [a["what"] for a in info["audio"] if not a["name"]])


# ---------------------------------------------------------------------------
# book-wide settings (one page each): bibliography, footer, search, dark mode
# ---------------------------------------------------------------------------
def _open(browser, base: str, path: str, width: str = "desktop1300", dark: bool = False):
    ctx = browser.new_context(service_workers="block", **WIDTHS[width])
    if dark:  # pydata-sphinx-theme reads the mode from localStorage
        ctx.add_init_script("localStorage.setItem('mode', 'dark'); "
                            "localStorage.setItem('theme', 'dark');")
    page = ctx.new_page()
    page.goto(f"{base}/{path}", wait_until="load", timeout=WAIT_MS)
    page.evaluate(JS_MATHJAX_DONE)
    page.wait_for_function(JS_WIDGETS_RENDERED, timeout=WAIT_MS)
    return ctx, page


_AUTHOR_YEAR = re.compile(r"^[A-Z][^\d,]*(?: et al\.| and [^\d,]+)?, (\d{4}|n\.d\.)[a-z]?$")


def test_bibliography_is_author_year(visible_scrollbar_browser, book_server):
    """The reference list is labelled by author and year, not [1], [2]...,
    and each label is unique."""
    ctx, page = _open(visible_scrollbar_browser, book_server, "book/bibliography.html")
    try:
        labels = page.eval_on_selector_all(
            "div.citation-list .citation .label, dl.citation > dt",
            "els => els.map(e => e.textContent.replace(/[\\[\\]]/g, '').trim())")
    finally:
        ctx.close()
    assert len(labels) >= 20, labels          # 23 entries in references.bib
    bad = [lb for lb in labels if not _AUTHOR_YEAR.match(lb)]
    assert not bad, f"labels that are not 'Author, year': {bad}"
    assert len(set(labels)) == len(labels), f"duplicate labels: {labels}"


def test_citations_match_bibliography_labels(visible_scrollbar_browser, book_server):
    """A citation in the text reads exactly as the label of its entry:
    "(Bergeot et al., 2013a)" points to the entry labelled so."""
    ctx, page = _open(visible_scrollbar_browser, book_server, "book/01_introduction.html")
    try:
        cites = page.eval_on_selector_all(
            "span.bibtex-citation a.reference.internal, a.reference.internal[href*='bibliography.html#']",
            "els => els.map(a => [a.textContent.trim(), a.getAttribute('href')])")
        ctx2, bib = _open(visible_scrollbar_browser, book_server, "book/bibliography.html")
        try:
            label_of = dict(bib.eval_on_selector_all(
                "div.citation-list .citation",
                "els => els.map(c => [c.id, c.querySelector('.label').textContent"
                ".replace(/[\\[\\]]/g, '').trim()])"))
        finally:
            ctx2.close()
    finally:
        ctx.close()
    assert cites, "no citation on the page"
    bad = [(text, href) for text, href in cites
           if label_of.get(href.split("#", 1)[-1]) != text]
    assert not bad, f"citations whose text is not the label of their entry: {bad}"


def test_footer_credits_article_and_edition(visible_scrollbar_browser, book_server):
    ctx, page = _open(visible_scrollbar_browser, book_server, "book/01_introduction.html")
    try:
        footer = page.inner_text("footer.bd-footer-content")
    finally:
        ctx.close()
    text = " ".join(footer.split())
    assert "Almeida" in text and "Gazengel" in text and "2015" in text, text
    assert re.search(r"[Ee]xecutable edition[^.]*\w", text), text
    assert "Copyright 2015" not in text, text
    assert not re.search(r"executable edition\s*$", text, re.I), text


def test_one_search_field_on_desktop(visible_scrollbar_browser, book_server):
    ctx, page = _open(visible_scrollbar_browser, book_server, "book/02_model.html")
    try:
        n = page.evaluate("""() => [...document.querySelectorAll(
            '.search-button-field, .search-button__button, form.bd-search')]
            .filter(e => e.getClientRects().length && getComputedStyle(e).visibility !== 'hidden'
                    && !e.closest('.search-button__wrapper')).length""")
    finally:
        ctx.close()
    assert n == 1, f"{n} visible search fields/buttons at 1300 px"


def test_dark_mode_widgets_and_figures(visible_scrollbar_browser, book_server):
    """Dark mode: widget areas take the page colours (no light box), labels are
    light, and figures are not dimmed (no CSS filter), on a white card."""
    ctx, page = _open(visible_scrollbar_browser, book_server, "book/03_stability.html",
                      dark=True)
    try:
        page.wait_for_function("() => document.documentElement.dataset.theme === 'dark'",
                               timeout=WAIT_MS)
        info = page.evaluate("""() => {
          const lum = c => { const m = c.match(/[\\d.]+/g).map(Number);
            if (m.length > 3 && m[3] === 0) return null;            // transparent
            return (0.2126 * m[0] + 0.7152 * m[1] + 0.0722 * m[2]) / 255; };
          const sub = [...document.querySelectorAll('.cell_output .widget-subarea')];
          const labels = [...document.querySelectorAll('.jupyter-widgets .widget-label, .jupyter-widgets .widget-readout')];
          const imgs = [...document.querySelectorAll('.cell_output img')];
          return {
            subarea: sub.map(e => lum(getComputedStyle(e).backgroundColor)),
            labels: labels.map(e => lum(getComputedStyle(e).color)),
            filters: imgs.map(e => getComputedStyle(e).filter),
            cards: imgs.map(e => lum(getComputedStyle(e).backgroundColor)),
          };
        }""")
    finally:
        ctx.close()
    assert info["subarea"] and info["labels"] and info["filters"], info
    assert all(v is None or v < 0.3 for v in info["subarea"]), \
        f"light widget areas in dark mode (luminance): {info['subarea']}"
    assert all(v is not None and v > 0.6 for v in info["labels"]), \
        f"dark widget text in dark mode (luminance): {info['labels']}"
    assert all(f == "none" for f in info["filters"]), f"dimmed figures: {info['filters']}"
    assert all(v is not None and v > 0.95 for v in info["cards"]), \
        f"figures without a white card: {info['cards']}"
