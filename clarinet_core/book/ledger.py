"""Rendering of the claim ledger (chapter 13): tables and the summary text.

The claims themselves are in :mod:`clarinet_core.book.claims`; this module only
turns a list of :class:`~clarinet_core.book.claims.Claim` into Markdown, HTML and
sentences, so that the text of the reproduction report follows the verdicts.
"""
from __future__ import annotations

import html

import numpy as np

from clarinet_core.book.article import BRANCHES, branch_name, relabel
from clarinet_core.book.claims import (CONSISTENCY, DIFFERS, FROM_DATA, KIND_MEASURED,
                                       MEASURED, NOT_CHECKABLE, REPRODUCED,
                                       REPRODUCTION, TOLERANCES, kind_counts,
                                       summary_counts)

__all__ = ["fmt", "claims_markdown", "claims_html", "tolerance_html", "computed_text",
           "tolerance_text", "verdict_text", "VERDICT_ORDER", "MAIN_MESSAGE", "main_message_sentence",
           "differing_list", "summary_sentence", "kind_summary"]

#: the article's main results and the ledger rows that test them
MAIN_MESSAGE = {
    "the envelope recipe": ("C19", "C21"),
    "the dynamic thresholds at the three precisions": ("C11", "C12", "C13", "C14"),
    "the effect of noise on the threshold": ("C22", "C24"),
    "the choice between Eqs. (28) and (27) at the interruption": ("C17", "C18"),
}


def _text(v):
    """A ledger cell as a reader reads it: the article's figure and equation
    numbers instead of its LaTeX labels, recipe branches in words."""
    if isinstance(v, str) and v in BRANCHES:
        return branch_name(v)
    return relabel(fmt(v), of_article=False) if isinstance(v, str) else fmt(v)


def fmt(v):
    """A ledger number as text (strings unchanged, 4 significant digits)."""
    if isinstance(v, str):
        return v
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    v = float(v)
    if v == 0:
        return "0"
    if abs(v) < 1e-3 or abs(v) >= 1e4:
        return f"{v:.3e}"
    return f"{v:.4g}"


_ICON = {REPRODUCED: "✅ reproduced", DIFFERS: "❌ differs", NOT_CHECKABLE: "➖ cannot be checked",
         MEASURED: "📏 measured"}
_COLOUR = {REPRODUCED: "#1a7f37", DIFFERS: "#b00020", NOT_CHECKABLE: "#555", MEASURED: "#1f4e9c"}
_HEAD = ("verdict", "id", "statement", "article", "computed", "numbers")
#: the order of the groups of the tables — what needs a reader's attention first
VERDICT_ORDER = (DIFFERS, NOT_CHECKABLE, REPRODUCED, MEASURED)
#: a row's kind as the tables name it
KIND_NAME = {REPRODUCTION: "against an independent reference",
             CONSISTENCY: "consistency check (the code against itself)",
             KIND_MEASURED: "measured (no claim)"}
_GROUP = {DIFFERS: "Differs (or, for a consistency check, fails)",
          NOT_CHECKABLE: "Cannot be checked",
          REPRODUCED: "Reproduced (or, for a consistency check, holds)",
          MEASURED: "Measured"}


def verdict_text(c):
    """The verdict as the tables show it: a consistency check *holds* or *fails*."""
    if c.kind == CONSISTENCY and c.verdict in (REPRODUCED, DIFFERS):
        return "holds" if c.verdict == REPRODUCED else "fails"
    return c.verdict

# Narrow screens (a phone is about 390 CSS px wide): each row becomes a block and
# each cell a line labelled by its column, so nothing is cut or scrolled.
_STYLE = """<style>
table.claims-table {border-collapse: collapse; width: 100%; font-size: 0.85em;}
table.claims-table th, table.claims-table td {vertical-align: top; padding: 0.25em 0.4em;
  overflow-wrap: anywhere; border-bottom: 1px solid #ddd; text-align: left;}
table.claims-table tr.group th {background: #f3f3f3; font-size: 1.05em;}
@media (max-width: 640px) {
  table.claims-table thead {display: none;}
  table.claims-table tr, table.claims-table td, table.claims-table th {display: block; width: auto;}
  table.claims-table td {border: none; padding: 0.1em 0.2em;}
  table.claims-table tr {border-bottom: 1px solid #bbb; padding: 0.3em 0;}
  table.claims-table td[data-label]:before {content: attr(data-label) ": "; font-weight: bold;}
}
</style>"""


def computed_text(c):
    """The computed value of a row with its unit (``"+0.0053 in γ"``)."""
    v = _text(c.computed)
    if isinstance(c.computed, (int, float, np.integer, np.floating)) and c.unit:
        return f"{v} {c.unit}"
    return v


def tolerance_text(c_or_t):
    """A row's (or a table entry's) tolerance with its unit."""
    if hasattr(c_or_t, "tolerance"):
        v, unit = c_or_t.tolerance, TOLERANCES[c_or_t.id].unit
    else:
        v, unit = c_or_t.value, c_or_t.unit
    if v is None:
        return "none (exact rule)" if getattr(c_or_t, "kind", "") != KIND_MEASURED else "—"
    if isinstance(v, str):
        return v
    return f"{fmt(v)} {unit}".strip()


def _grouped(claims):
    return [(v, [c for c in claims if c.verdict == v]) for v in VERDICT_ORDER]


def claims_markdown(claims):
    """A Markdown table of the claims, grouped by verdict (verdict, id, statement,
    article, computed, note)."""
    esc = lambda s: str(s).replace("|", "\\|").replace("\n", " ")
    lines = ["| " + " | ".join(_HEAD) + " |", "|" + "---|" * len(_HEAD)]
    for v, rows in _grouped(claims):
        for c in rows:
            lines.append("| " + " | ".join(esc(x) for x in (
                _ICON[c.verdict] if c.kind != CONSISTENCY else verdict_text(c), c.id, _text(c.statement), _text(c.article_value),
                computed_text(c), _text(c.note))) + " |")
    return "\n".join(lines)


def _cell(label, text, style=""):
    st = f" style='{style}'" if style else ""
    return f"<td data-label='{label}'{st}>{html.escape(str(text))}</td>"


def claims_html(claims, article=True):
    """The claims as an HTML table, verdict first and grouped by verdict (renders in
    the HTML book and in JupyterLab, and reflows on a narrow screen).

    ``article=False`` drops the column of the article's printed value (rows beyond
    the article have none) and names each row's kind instead.
    """
    head = list(_HEAD) if article else ["verdict", "id", "statement", "kind", "computed",
                                          "numbers"]
    rows = [_STYLE, "<table class='claims-table'>",
            "<thead><tr>" + "".join(f"<th>{h}</th>" for h in head) + "</tr></thead><tbody>"]
    for v, group in _grouped(claims):
        if not group:
            continue
        rows.append(f"<tr class='group'><th colspan='{len(head)}'>{_GROUP[v]} "
                    f"({len(group)})</th></tr>")
        for c in group:
            third = (_cell("article", _text(c.article_value)) if article
                     else _cell("kind", KIND_NAME[c.kind]))
            rows.append("<tr>"
                        + _cell("verdict", verdict_text(c),
                                f"color:{_COLOUR[c.verdict]};font-weight:bold")
                        + _cell("id", f"{c.id} ({_text(c.section)})")
                        + _cell("statement", _text(c.statement)) + third
                        + _cell("computed", computed_text(c))
                        + _cell("numbers", _text(c.note)) + "</tr>")
    rows.append("</tbody></table>")
    return "\n".join(rows)


def tolerance_html(claims):
    """The tolerance table: for each row its kind, tolerance (with unit) and basis, in the
    order of the ids.  The entries come from :data:`clarinet_core.book.claims.TOLERANCES`,
    fixed before the comparisons; ``claims`` gives the rows to show (and the
    tolerances computed from the data, :data:`~clarinet_core.book.claims.FROM_DATA`)."""
    head = ("id", "kind", "tolerance", "basis")
    rows = [_STYLE, "<table class='claims-table'>",
            "<thead><tr>" + "".join(f"<th>{h}</th>" for h in head) + "</tr></thead><tbody>"]
    for c in sorted(claims, key=lambda c: c.id):
        t = TOLERANCES[c.id]
        tol = tolerance_text(t)
        if t.value == FROM_DATA:
            tol = f"{fmt(c.tolerance)} {t.unit} (from the data)".replace("  ", " ")
        rows.append("<tr>" + _cell("id", c.id) + _cell("kind", KIND_NAME[t.kind])
                    + _cell("tolerance", _text(tol)) + _cell("basis", _text(t.basis))
                    + "</tr>")
    rows.append("</tbody></table>")
    return "\n".join(rows)


def _join(items):
    items = list(items)
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


def main_message_sentence(claims, topics=None):
    """Whether the article's main results are reproduced, from the verdicts of their rows.

    Parameters
    ----------
    claims : list of Claim
    topics : dict, optional
        {result: ids}; default :data:`MAIN_MESSAGE`.
    """
    topics = MAIN_MESSAGE if topics is None else topics
    by_id = {c.id: c for c in claims}
    ok, bad = [], []
    for name, ids in topics.items():
        off = [i for i in ids if by_id[i].verdict != REPRODUCED]
        (bad if off else ok).append((name, off))
    if not bad:
        return ("None of the differences affects the article's main message: "
                + _join(n for n, _ in ok) + " are all reproduced.")
    parts = [f"{n} ({', '.join(off)})" for n, off in bad]
    text = ("Some differences touch the article's main results: "
            + _join(parts) + (" do not fully reproduce" if len(bad) > 1 else " does not fully reproduce"))
    if ok:
        text += "; " + _join(n for n, _ in ok) + (" are reproduced" if len(ok) > 1 else " is reproduced")
    return text + "."


def differing_list(claims):
    """Markdown bullet list of the rows whose verdict is "differs" (id: statement)."""
    rows = [f"- {c.id} ({_text(c.section)}): {_text(c.statement)}"
            for c in claims if c.verdict == DIFFERS]
    return "\n".join(rows) if rows else "- none"


def summary_sentence(claims):
    """'Of the N claims checked, a are reproduced, b differ and c cannot be checked.'

    For rows against an independent reference; :func:`kind_summary` counts every kind.
    """
    k = summary_counts(claims)
    return (f"Of the {len(claims)} claims checked, **{k[REPRODUCED]} are reproduced**, "
            f"**{k[DIFFERS]} differ** and **{k[NOT_CHECKABLE]} cannot be checked**.")


def _n(n, one, many):
    return f"{n} {one if n == 1 else many}"


def kind_summary(claims):
    """The counts of each kind of row, each with its verdicts, as one Markdown sentence.

    Reproductions (against a reference apart from the code), consistency checks and
    measured rows are counted separately: only the first can confirm a result.
    """
    k = kind_counts(claims)
    parts = []
    r = k[REPRODUCTION]
    n = sum(r.values())
    if n:
        parts.append(f"**{_n(n, 'row', 'rows')} against an independent reference**: "
                     f"{r[REPRODUCED]} reproduced, {r[DIFFERS]} "
                     f"{'differs' if r[DIFFERS] == 1 else 'differ'}, "
                     f"{r[NOT_CHECKABLE]} cannot be checked")
    c = k[CONSISTENCY]
    n = sum(c.values())
    if n:
        bad = c[DIFFERS] + c[NOT_CHECKABLE]
        parts.append(f"**{_n(n, 'consistency check', 'consistency checks')}** of the code "
                     f"against itself: {c[REPRODUCED]} "
                     f"{'holds' if c[REPRODUCED] == 1 else 'hold'}, {bad} "
                     f"{'fails' if bad == 1 else 'fail'}")
    m = sum(k[KIND_MEASURED].values())
    if m:
        parts.append(f"**{_n(m, 'measured number', 'measured numbers')}** with no claim to check")
    return _join(parts) + "."
