"""The threshold atlas: ensembles of noisy ramps over a log-spaced (ε, σ) grid.

:func:`threshold_atlas` (the atlas of the book's build, stored on disk, a
killed computation resumes from its sweep store), :func:`atlas_axes` (its
grid) and :func:`atlas_interpolated` (the atlas's ε <= 1e-2 rows with the
thresholds interpolated to the crossing, ledger row A07), read by
:mod:`clarinet_core.book.figures.atlas_figs` and the ledger.
"""
from __future__ import annotations

import math
import os

import numpy as np

from clarinet_core.experiments.cache import cached
from clarinet_core.experiments.sweep import sweep
from clarinet_core.model.simulation import simulate_ensemble
from clarinet_core.theory import attacks as _at
from clarinet_core.theory.fixed_point import GAMMA_ST, dG_fixed, fixed_point
from clarinet_core.theory.onset import ensemble_crossing_gamma
from clarinet_core.theory.threshold import dynamic_threshold

__all__ = ["atlas_interpolated", "atlas_axes", "threshold_atlas"]


@cached
def atlas_interpolated(eps_values=(1e-3, 2.154e-3, 4.642e-3, 1e-2),
                       sigma_values=(1e-15, 7.197e-14, 5.179e-12, 3.728e-10, 2.683e-8,
                                     1.931e-6, 1.389e-4),
                       n_runs=100, seed=2026, zeta=0.5, gamma0=0.1, x0=0.5, gamma_end=0.95):
    """Noisy ramps (σ on x, float64) at the atlas's grid values, the threshold of each
    run interpolated to the crossing of :math:`|x_n - x*(γ_n)|` = W_MACRO
    (:func:`clarinet_core.theory.onset.ensemble_crossing_gamma`), against
    :func:`clarinet_core.dynamic_threshold`.

    Returns
    -------
    dict with ``eps``, ``sigma``, and arrays (len(eps) × len(sigma)): ``sim_mean``,
    ``sim_std``, ``sem`` (standard error of the mean), ``pred``, ``escaped``,
    ``late`` — the expected delay of a single run's crossing after √B = W_MACRO,
    ε (γ_E + ln 2) / (2 L), L = ln|G'(x*(γ))| at the prediction: each run is about
    :math:`|Z| \\sqrt{B}` with Z a standard Gaussian factor, and E[-ln|Z|] = (γ_E + ln 2)/2.
    """
    shape = (len(eps_values), len(sigma_values))
    out = {k: np.full(shape, np.nan) for k in ("sim_mean", "sim_std", "sem", "pred",
                                                "escaped", "late")}
    half_log = (np.euler_gamma + math.log(2)) / 2
    for i, e in enumerate(eps_values):
        n_iter = int(math.floor((gamma_end - gamma0) / e))
        for j, s in enumerate(sigma_values):
            g, Xs = simulate_ensemble(zeta, e, gamma0, x0, n_iter, int(n_runs), sigma=s,
                                      seed=seed + 1000 * i + j, noise_on="x")
            w = np.abs(Xs - np.asarray(fixed_point(g, zeta))[None, :])
            th = ensemble_crossing_gamma(g, w, int(np.searchsorted(g, GAMMA_ST)))
            ok = np.isfinite(th)
            out["escaped"][i, j] = ok.mean()
            if ok.any():
                out["sim_mean"][i, j] = th[ok].mean()
                out["sim_std"][i, j] = th[ok].std()
                out["sem"][i, j] = th[ok].std(ddof=1) / math.sqrt(ok.sum()) if ok.sum() > 1 \
                    else math.nan
            try:
                p = float(dynamic_threshold(zeta, e, gamma0, sigma=s, noise_on="x"))
            except ValueError:
                p = math.nan
            out["pred"][i, j] = p
            if math.isfinite(p):
                rate = math.log(abs(float(dG_fixed(p, zeta))))
                out["late"][i, j] = e * half_log / rate
    return {"eps": tuple(eps_values), "sigma": tuple(sigma_values), "n_runs": int(n_runs),
            **out}


def atlas_axes(n_eps, n_sigma, eps_range=(1e-3, 1e-1), sigma_range=(1e-15, 1e-2)):
    """Log-spaced ε and σ of the atlas (rounded to 4 significant digits)."""
    def r(a):
        return [float(f"{v:.4g}") for v in a]
    return (r(np.geomspace(*eps_range, int(n_eps))),
            r(np.geomspace(*sigma_range, int(n_sigma))))


@cached(persist=True, ignore=("executor", "max_workers", "progress"))
def threshold_atlas(n_eps=7, n_sigma=8, n_runs=50, seed=2026, zeta=0.5, gamma0=0.1,
                    x0=0.5, noise_on="x", executor=None, max_workers=None, progress=True,
                    lam=1.0):
    """The atlas: an ensemble at every (ε, σ) of a log-spaced grid.

    Every grid point is :func:`clarinet_core.theory.attacks.ensemble_threshold`
    (``n_runs`` float64 runs), evaluated by :func:`clarinet_core.experiments.sweep.sweep`;
    the finished points are kept in a store of the same key (a killed
    computation resumes).

    Parameters
    ----------
    n_eps, n_sigma : int
        Grid size (:func:`atlas_axes`: ε from 1e-3 to 1e-1, σ from 1e-15 to 1e-2).
    n_runs : int
        Runs per grid point.
    seed : int
        Seed of the sweep (each point's seed derives from it and its (ε, σ)).
    zeta, gamma0, x0, noise_on
        The ramps' fixed parameters.
    lam : float
        Reflection coefficient λ of the resonator (1: the article's lossless one);
        the ensembles and the predictions are those of the lossy map.
    executor, max_workers, progress
        Passed to :func:`clarinet_core.experiments.sweep.sweep` (not in the key: they do
        not change the result).

    Returns
    -------
    dict
        ``eps``, ``sigma`` (lists), ``sim_mean``, ``sim_std``, ``pred``,
        ``escaped`` (arrays n_eps × n_sigma), ``elapsed`` (s),
        ``n_runs``, ``fixed`` (zeta, gamma0, x0, noise_on, n_runs), ``seed``.
    """
    fx = dict(zeta=zeta, gamma0=gamma0, x0=x0, noise_on=noise_on, n_runs=int(n_runs))
    if lam != 1:
        fx["lam"] = float(lam)
    eps, sig = atlas_axes(n_eps, n_sigma)
    store = threshold_atlas.path(n_eps, n_sigma, n_runs, seed, zeta, gamma0, x0,
                                 noise_on, lam=lam, suffix=".sqlite")
    os.makedirs(os.path.dirname(store), exist_ok=True)
    res = sweep(_at.ensemble_threshold, {"eps": eps, "sigma": sig}, fixed=fx,
                executor=executor, seed=seed, progress=progress,
                max_workers=max_workers, desc="atlas", store=store)
    out = {k: res.array(k) for k in ("sim_mean", "sim_std", "pred", "escaped")}
    return dict(eps=eps, sigma=sig, elapsed=res.elapsed, n_runs=int(n_runs),
                fixed=fx, seed=seed, **out)
