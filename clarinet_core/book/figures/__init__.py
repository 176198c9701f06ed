"""The book's figures: for each, a function that computes its data and one that draws it.

Every figure ``name`` has

* ``name_data(**params)`` — the numbers drawn, with the article's parameters
  as defaults; simulations come from :mod:`clarinet_core.experiments.cases`
  (computed once), analytic curves from the core;
* ``plot_name(data, ax=None)`` — draws them on the given axes (or on a new
  figure) and returns ``(fig, ax)``, in the style of libfmp;
* ``fig_name(**params)`` — ``plot_name(name_data(**params))[0]``, the one
  call of the chapter's static cell and of its explorer
  (:func:`clarinet_core.book.explorer.explorer`); it keeps the two parts as
  ``fig_name.data`` and ``fig_name.plot``.

Modules, by what they show (and the article's figures they redraw):

* :mod:`.static` — the reed and the map (Figs. rep_FRe/rep_GRe), static
  transients (Fig. ExTrasCI1ArtRec1), static bifurcation diagram;
* :mod:`.envelopes` — invariant-curve zoom (Fig. zoom1), base curve
  (Fig. wn05), dynamic bifurcation (Fig. dyn_bif_digramArtRecNo);
* :mod:`.noise` — noisy envelopes √A/√B, noisy ramp (Fig. sim-noise),
  ensemble spread;
* :mod:`.prediction` — the recipe's flowchart (Fig. algo) and envelope;
* :mod:`.interruption` — interrupted ramps (Figs. sim06, sim09) and the README's
  figure (:func:`~.interruption.save_readme_figure`), transient
  after an interruption vs ε;
* :mod:`.series` — perturbation terms (Fig. icterms), term sizes.
"""
from clarinet_core.book.figures._style import (COLORS, axes_for, book_png, make_figure,
                                               new_figure, use_book_figures)

MODULES = ("static", "envelopes", "noise", "prediction", "interruption", "series")
#: modules of the chapters beyond the article that have explorers (benchmarked too)
BEYOND_MODULES = ("losses_figs", "attacks_figs", "timedomain_figs")

