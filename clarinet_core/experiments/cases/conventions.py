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

from clarinet_core.theory.envelope import W_MACRO
from clarinet_core.theory.recipe import observed_threshold

__all__ = ["precision_sigma", "run_thresholds"]


def precision_sigma(digits):
    """The noise level σ = a = 10**-digits that a precision of ``digits`` acts as (§3.3)."""
    return 10.0 ** (-int(digits))


def run_thresholds(gamma, X, zeta, level=W_MACRO):
    """Observed threshold iteration of each run of an ensemble (NaN if never reached).

    The criterion of :func:`clarinet_core.observed_threshold`: first n with
    γ_n >= γ_st and ``|x_n - x*(γ_n)| > level`` (γ_n: the nominal ramp).
    """
    X = np.atleast_2d(np.asarray(X, float))
    out = np.empty(X.shape[0])
    for k, x in enumerate(X):
        n, _ = observed_threshold(gamma, x, zeta, level)
        out[k] = np.nan if n is None else n
    return out


def _floats(v):
    return np.array([float(u) for u in v])
