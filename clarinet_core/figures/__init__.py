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


def save_readme_figure(path="docs/readme_figure.png", dpi=90):
    """Draw the README's figure (Fig. sim09 of the article, with the invariant
    curve to working precision) and save it to ``path``.

    Regenerate with ``make readme-figure``.
    """
    import os

    import matplotlib.pyplot as plt

    from .example_figs import fig_sim09

    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    fig = fig_sim09()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path
