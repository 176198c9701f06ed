"""The book's experiments: each named case defined once, computed once.

Every simulation the book shows or checks lives in this subpackage, with its
parameters (:data:`CASES`, the article's values as defaults) and its result,
computed on first use and kept while the Python process runs (:func:`cached`,
the one physics cache of :mod:`clarinet_core.experiments.cache`;
``@cached(persist=True)`` results are also stored on disk, keyed by the
function's module and name, the arguments and a hash of the physics source).
Figures (:mod:`clarinet_core.book.figures`), the claim ledger
(:mod:`clarinet_core.book.claims`), the chapters and the benchmark all read
from here; nothing else caches physics.  :func:`clear_cache` empties every
cache.

This module re-exports every public name of its modules, one per concept, so
that ``from clarinet_core.experiments import cases; cases.sim06()`` reads any
case:

* :mod:`.named` — the table :data:`CASES` and :func:`case`;
* :mod:`.conventions` — the conventions every case follows (precision as
  noise, one observed threshold);
* :mod:`.article` — the article's named simulations (``sim06``, ``sim09``,
  ``dyn_bif``, ``zoom1``, ``sim_noise``, ``transient_vs_eps``, ``n_lin_grid``,
  ``precision_vs_noise``, ``series_terms``) and the attack the book plays;
* :mod:`.losses` — the chapter on losses (``lossy_*``);
* :mod:`.attacks` — realistic attacks (an exponential rise of the pressure);
* :mod:`.atlas` — the threshold atlas;
* :mod:`.openwind_comparison` — the map against openwind (``openwind_*``);
* :mod:`.mesh` — the mesh-convergence rule of the openwind rows.
"""
from __future__ import annotations

from clarinet_core.experiments.cache import cached, clear_cache
from clarinet_core.experiments.cases.article import *  # noqa: F401,F403
from clarinet_core.experiments.cases.atlas import *  # noqa: F401,F403
from clarinet_core.experiments.cases.attacks import *  # noqa: F401,F403
from clarinet_core.experiments.cases.conventions import *  # noqa: F401,F403
from clarinet_core.experiments.cases.losses import *  # noqa: F401,F403
from clarinet_core.experiments.cases.mesh import *  # noqa: F401,F403
from clarinet_core.experiments.cases.named import *  # noqa: F401,F403
from clarinet_core.experiments.cases.openwind_comparison import *  # noqa: F401,F403
from clarinet_core.theory.envelope import W_MACRO

__all__ = ["CASES", "case", "cached", "clear_cache", "precision_sigma",
           "run_thresholds", "ramp_simulation", "static_bifurcation_grid",
           "dynamic_thresholds", "interrupted_ramp", "sim06", "sim09",
           "interruption_below", "interruption_near",
           "noise_ensemble", "ensemble_threshold_stats", "transient_vs_eps",
           "n_lin_grid", "precision_vs_noise", "series_terms",
           "perturbation_terms_grid", "accurate_reference_start", "first_term_below",
           "lossy_gamma_st", "lossy_I_tilde", "lossy_dyn_bif", "lossy_interrupted_ramp",
           "lossy_sim06", "lossy_sim09", "lossy_gamma_dt", "lossy_static_diagram",
           "lossy_onset_table", "openwind_mesh", "openwind_map_reference",
           "openwind_convergence", "openwind_start", "openwind_stiff_reed", "openwind_reed",
           "openwind_bore_params", "openwind_bore", "openwind_lossy_map_reference",
           "openwind_bore_lossy", "openwind_converged",
           "atlas_interpolated", "MESH_SEQUENCE", "W_MACRO",
           "N_REACH_FACTOR", "attack_envelope", "attack_comparison", "lossy_attack_comparison",
           "threshold_vs_tau",
           "closing_numbers", "noisy_attack", "atlas_axes", "threshold_atlas",
           "openwind_run", "lossy_attack",
           "static_transients", "attack_run", "lossy_onset", "closing_onset_with_sigma",
           "prediction_errors"]
