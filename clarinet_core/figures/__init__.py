"""One plotting function per figure of the article.

Each function takes the article's parameters as keyword defaults and returns
a :class:`matplotlib.figure.Figure`; the static cell of a chapter and its
explorer both call it.  Submodules by chapter group:

* :mod:`.model_figs` — Figs. rep_FRe/rep_GRe, ExTrasCI1ArtRec1;
* :mod:`.envelope_figs` — Figs. zoom1, wn05, dyn_bif_digramArtRecNo, noise (A, B);
* :mod:`.example_figs` — Figs. algo (flowchart), sim06, sim09, sim-noise;
* :mod:`.appendix_figs` — Fig. icterms.
"""
from ._style import new_figure, COLORS  # noqa: F401
