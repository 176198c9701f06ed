"""Conventions that every named case follows, stated once.

* precision as noise: a simulation at ``digits`` significant digits is
  compared with the noisy prediction of σ = a = 10**-digits
  (:func:`precision_sigma`, §3.3 of the article);
* one observed threshold: the first n with γ_n >= γ_st at which
  ``|x_n - x*(γ_n)| > W_MACRO`` (:func:`clarinet_core.observed_threshold`),
  for single runs and for every run of an ensemble (:func:`run_thresholds`).
"""
from __future__ import annotations

import numpy as np

from clarinet_core.numerics.arith import check_array, check_positive, check_zeta
from clarinet_core.theory.envelope import W_MACRO
from clarinet_core.theory.recipe import _onset_reference

__all__ = ["precision_sigma", "run_thresholds"]


def precision_sigma(digits):
    """The noise level σ = a = 10**-digits that a precision of ``digits`` acts as (§3.3)."""
    return 10.0 ** (-int(digits))


def run_thresholds(gamma, X, zeta, level=W_MACRO):
    """Observed threshold iteration of each run of an ensemble (NaN if never reached).

    The criterion of :func:`clarinet_core.observed_threshold`: first n with
    γ_n >= γ_st and ``|x_n - x*(γ_n)| > level`` (γ_n: the nominal ramp),
    applied to every run at once: x* and the start at γ_st are those of
    :func:`clarinet_core.theory.recipe.observed_onset` (read from the same
    place), and the same comparison on each run gives the same n.

    Parameters
    ----------
    gamma : array_like
        The nominal ramp γ_n, length N + 1.
    X : array_like
        Iterates, one run per row (n_runs × (N + 1)), or one run.
    zeta : float
        Embouchure parameter, in (0, 1).
    level : float
        Macroscopic level > 0 (default ``W_MACRO`` = 0.1).

    Returns
    -------
    numpy.ndarray of float: the threshold n of each run, NaN where the level
    is never exceeded.
    """
    check_zeta(zeta)
    check_positive("level", level)
    check_array("gamma", gamma, ndim=1)
    g = np.array([float(v) for v in gamma])
    X = np.atleast_2d(np.asarray(X, float))
    if X.ndim != 2 or X.shape[1] != g.size:
        raise ValueError(f"X must hold runs of the length of gamma ({g.size}), "
                         f"got shape {X.shape}")
    check_array("X", X.ravel())
    x_star, start = _onset_reference(g, zeta, 1.0)
    above = np.abs(X - x_star)[:, start:] > level
    reached = above.any(axis=1)
    return np.where(reached, above.argmax(axis=1) + start, np.nan)


def _floats(v):
    return np.array([float(u) for u in v])
