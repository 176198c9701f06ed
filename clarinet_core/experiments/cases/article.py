"""The article's named simulations: static transients, ramps, interrupted
ramps, the noise ensemble and the smaller experiments of §2–§6 and App. B.

``static_transients`` (Fig. figEDA:ExTrasCI1ArtRec1, iterates at constant γ),
``ramp_simulation`` and ``dynamic_thresholds`` (Figs. zoom1 and
dyn_bif_digramArtRecNo; x_0 = 0 = x*(0) for these ramps from γ_0 = 0, which
the article leaves unstated), ``static_bifurcation_grid`` (§2.3),
``interrupted_ramp`` with ``sim06`` / ``sim09`` (Figs. sim06, sim09, shown as
``interruption_below`` / ``interruption_near``; x_0 = 0.5 as printed),
``noise_ensemble`` (Fig. sim-noise: 1000 runs, seed 2015, float64, to
γ = 0.98, the noise on γ as in the article or on x as in the model of
Eq. (17) of the article), ``transient_vs_eps`` (§4.2, §6), ``n_lin_grid``
(§4.1), ``precision_vs_noise`` (§5.3), ``series_terms``,
``perturbation_terms_grid`` and ``first_term_below`` (App. B), and
``attack_run``, the attack that the book plays (:mod:`clarinet_core.book.audio`).
Their parameters are the entries of :data:`~clarinet_core.experiments.cases.named.CASES`.
"""
from __future__ import annotations

import math

import numpy as np

from clarinet_core.experiments.cache import cached
from clarinet_core.experiments.cases.conventions import _floats, precision_sigma, run_thresholds
from clarinet_core.experiments.cases.named import CASES
from clarinet_core.model.profiles import interruption_index
from clarinet_core.model.simulation import iterate_constant, simulate, simulate_ensemble
from clarinet_core.theory.envelope import W_MACRO, log_w_min
from clarinet_core.theory.fixed_point import dG_fixed, fixed_point, gamma_st, static_bifurcation
from clarinet_core.theory.invariant import invariant_curve_grid, perturbation_terms
from clarinet_core.theory.onset import envelope_level
from clarinet_core.theory.recipe import (
    actual_envelope,
    observed_onset,
    predict_envelope,
    reference_curve,
)
from clarinet_core.theory.threshold import dynamic_threshold

__all__ = ["static_transients", "ramp_simulation", "static_bifurcation_grid", "dynamic_thresholds",
           "interrupted_ramp", "sim06", "sim09", "interruption_below", "interruption_near",
           "noise_ensemble", "ensemble_threshold_stats", "transient_vs_eps", "n_lin_grid",
           "precision_vs_noise", "series_terms", "perturbation_terms_grid",
           "accurate_reference_start", "first_term_below", "attack_run"]


# --------------------------------------------------------------------------
# static transients, ramps and the static diagram
# --------------------------------------------------------------------------
def _n_ramp(eps, gamma0):
    """Number of ramp steps keeping γ_n = γ_0 + nε below 1."""
    return int(math.floor((1.0 - gamma0) / eps * (1 - 1e-12))) - 1


@cached
def static_transients(gamma=0.42, zeta=0.5, w0s=(1e-2, 1e-5, 1e-10), n_iter=160):
    """Iterates at constant γ from ``x_0 = x*(γ) + w_0`` (§2.2, Fig.
    figEDA:ExTrasCI1ArtRec1): :func:`clarinet_core.iterate_constant`, float64.

    Returns
    -------
    (x_star, x) : float, ndarray (n_iter + 1, len(w0s))
        The fixed point and the iterates (one column per w_0).
    """
    xs = float(fixed_point(gamma, zeta))
    return xs, iterate_constant(xs + np.array(w0s, float), gamma, zeta, int(n_iter))


@cached
def ramp_simulation(zeta=0.5, eps=1e-3, gamma0=0.0, x0=0.0, digits=60):
    """The linear ramp up to γ < 1 simulated at ``digits`` digits (Figs. zoom1, dyn_bif).

    Returns
    -------
    (gamma, x) : float64 ndarrays (computed at ``digits`` digits).
    """
    n = _n_ramp(eps, gamma0)
    if n < 2:
        raise ValueError(f"eps = {eps} is too large for a ramp from gamma0 = {gamma0} to 1")
    g, x = simulate(zeta, eps, gamma0, x0, n, digits=digits)
    return _floats(g), _floats(x)


@cached
def static_bifurcation_grid(zeta=0.5, n_gamma=241, n_transient=600, n_keep=8):
    """``static_bifurcation`` on ``linspace(0, 1, n_gamma)`` (static diagram, §2.3).

    Returns
    -------
    (gamma, attractor) : ndarray (n_gamma,), ndarray (n_gamma, n_keep)
    """
    g = np.linspace(0.0, 1.0, n_gamma)
    return g, np.asarray(static_bifurcation(g, zeta, n_transient=n_transient,
                                            n_keep=n_keep))


@cached
def dynamic_thresholds(zeta=0.5, eps=1e-3, gamma0=0.0, x0=0.0, digits=(12, 45, 200)):
    """Fig. dyn_bif_digramArtRecNo: observed and predicted dynamic thresholds.

    For each precision a = 10**-d: the ramp simulated at d digits
    (:func:`ramp_simulation`), its observed threshold (:func:`run_thresholds`
    criterion), and :func:`clarinet_core.dynamic_threshold` with σ = a
    (:func:`precision_sigma`) and with σ = 0.

    Returns
    -------
    dict: ``digits``, ``observed`` (γ, NaN if never), ``n_observed``
    (None if never), ``predicted_sigma_a``, ``predicted_ideal``.
    """
    digits = tuple(int(d) for d in np.atleast_1d(digits))
    obs, nobs, pred = [], [], []
    for d in digits:
        g, x = ramp_simulation(zeta, eps, gamma0, x0, d)
        n, g_obs = observed_onset(g, x, zeta).as_tuple()
        nobs.append(n)
        obs.append(math.nan if n is None else g_obs)
        pred.append(float(dynamic_threshold(zeta, eps, gamma0, sigma=precision_sigma(d), noise_on="x")))
    return dict(digits=digits, observed=tuple(obs), n_observed=tuple(nobs),
                predicted_sigma_a=tuple(pred),
                predicted_ideal=float(dynamic_threshold(zeta, eps, gamma0, sigma=0.0, noise_on="x")))


# --------------------------------------------------------------------------
# interrupted ramps (Figs. sim06, sim09)
# --------------------------------------------------------------------------
@cached
def interrupted_ramp(zeta=0.5, eps=0.01, gamma0=1e-4, x0=0.5, gamma_M=0.6,
                     digits=60, order=8, n_after=80, references=("series", "accurate")):
    """Simulation, actual envelopes and prediction of an interrupted ramp (§5.1–5.2).

    The actual envelope ``|x_n - reference_n|`` is computed with two
    references, both evaluated at the working precision ``digits``: the
    ``order``-term series (the article's choice) and the invariant orbit
    (``reference_curve(method="accurate")``).

    Returns
    -------
    dict with ``M``, ``N``, ``n``, ``gamma``, ``x`` (float64), ``pred``
    (:class:`clarinet_core.Prediction`), ``w_series``, ``ref_series``,
    ``w_accurate``, ``ref_accurate`` (float64; only the ``references``
    asked for), ``n_accurate`` (first n where the accurate reference is the
    swept orbit) and the parameters.
    """
    refs = tuple(np.atleast_1d(references))
    for r in refs:
        if r not in ("series", "accurate"):
            raise ValueError(f"references = {references!r}: each must be 'series' or 'accurate'")
    M = interruption_index(eps, gamma0, gamma_M)
    N = M + int(n_after)
    g, x = simulate(zeta, eps, gamma0, x0, N, gamma_M=gamma_M, digits=digits)
    pred = predict_envelope(zeta, eps, gamma0, x0, gamma_M, n_iter=N, digits=digits,
                            order=order)
    out = dict(M=pred.M, N=N, n=np.arange(N + 1), gamma=_floats(g), x=_floats(x), pred=pred,
               params=dict(zeta=zeta, eps=eps, gamma0=gamma0, x0=x0, gamma_M=gamma_M,
                           digits=digits, order=order))
    for r in refs:
        ref = reference_curve(zeta, eps, gamma0, N, gamma_M=gamma_M, method=r, order=order,
                              digits=digits)
        # exact difference of the two binary numbers, rounded once to float64
        # (no global precision is read or changed)
        w = actual_envelope(x, ref)
        out[f"w_{r}"] = np.asarray(w, float)
        out[f"ref_{r}"] = _floats(ref)
    if "accurate" in refs:
        out["n_accurate"] = accurate_reference_start(zeta, eps, gamma0, M, digits, order)
    return out


@cached
def accurate_reference_start(zeta, eps, gamma0, M, digits, order=8):
    """First n where the 'accurate' reference is the swept invariant orbit
    (below it, ``reference_curve(method="accurate")`` uses the series)."""
    if not digits:
        return 0
    _, info = invariant_curve_grid(zeta, eps, gamma0, M, digits=digits, order=order,
                                   return_info=True)
    return int(info["n_forward_start"] or 0)


def sim06(**overrides):
    """Fig. sim06 (§5.1): :func:`interrupted_ramp` with ``CASES["sim06"]``."""
    return interrupted_ramp(**{**CASES["sim06"], **overrides})


def sim09(**overrides):
    """Fig. sim09 (§5.2): :func:`interrupted_ramp` with ``CASES["sim09"]``."""
    return interrupted_ramp(**{**CASES["sim09"], **overrides})


#: Fig. 7 of the article (§5.1, γ_M below the dynamic threshold) — :func:`sim06`.
interruption_below = sim06
#: Fig. 8 of the article (§5.2, γ_M near the dynamic threshold) — :func:`sim09`.
interruption_near = sim09


# --------------------------------------------------------------------------
# the noise ensemble (§5.3, Fig. sim-noise)
# --------------------------------------------------------------------------
@cached
def noise_ensemble(zeta=0.5, eps=0.01, gamma0=0.1, x0=0.5, sigma=1e-4, gamma_end=0.98,
                   n_runs=1000, seed=2015, noise_on="gamma"):
    """Ensemble of noisy float64 runs of Fig. sim-noise (§5.3).

    Returns
    -------
    dict: ``gamma`` (nominal γ_n), ``X`` (n_runs × N+1 iterates), ``phi``
    (8-term φ_ε(γ_n)), ``w`` (``|X - φ_ε|``), ``rms`` (over the runs),
    ``thresholds`` (:func:`run_thresholds`), ``quiet`` (the same ramp without
    noise), ``n_quiet`` (its threshold), ``n_st`` (first n with γ_n >= γ_st).
    """
    if not sigma > 0:
        raise ValueError(f"sigma = {sigma!r} must be > 0")
    N = int(math.floor((min(gamma_end, 1.0) - gamma0) / eps))
    if N < 2:
        raise ValueError(f"gamma_end = {gamma_end} leaves fewer than 2 iterations "
                         f"after gamma0 = {gamma0} with eps = {eps}")
    g, X = simulate_ensemble(zeta, eps, gamma0, x0, N, n_runs, sigma=sigma, seed=seed,
                             noise_on=noise_on)
    g = np.asarray(g, float)
    phi = np.asarray(reference_curve(zeta, eps, gamma0, N), float)
    W = np.abs(X - phi[None, :])
    _, xq = simulate(zeta, eps, gamma0, x0, N)
    xq = np.asarray(xq, float)
    nq, _ = observed_onset(g, xq, zeta).as_tuple()
    return dict(gamma=g, X=np.asarray(X, float), phi=phi, w=W,
                rms=np.sqrt(np.mean(W ** 2, axis=0)),
                thresholds=run_thresholds(g, X, zeta), quiet=xq, n_quiet=nq,
                n_st=int(np.searchsorted(g, gamma_st(zeta))))


def ensemble_threshold_stats(thresholds):
    """Mean, std, min, max and 5/10/25/50/75/90/95 percentiles of threshold iterations."""
    t = np.asarray(thresholds, float)
    t = t[np.isfinite(t)]
    if t.size == 0:
        raise ValueError("thresholds: no run reached the level")
    pc = np.percentile(t, [5, 10, 25, 50, 75, 90, 95])
    return dict(n=int(t.size), mean=float(t.mean()), std=float(t.std()),
                sem=float(t.std() / math.sqrt(t.size)),
                min=float(t.min()), max=float(t.max()),
                p5=float(pc[0]), p10=float(pc[1]), p25=float(pc[2]), p50=float(pc[3]),
                p75=float(pc[4]), p90=float(pc[5]), p95=float(pc[6]))


# --------------------------------------------------------------------------
# transient after an interruption vs ε (§4.2, §6)
# --------------------------------------------------------------------------
@cached
def transient_vs_eps(zeta=0.5, gamma_M=0.5, gamma0=1e-4, x0=0.5, digits=40,
                     M_values=(250, 170, 120, 80, 50, 35, 25), n_after=120):
    """Transient time after an interruption below γ_dt, for several ramp rates.

    ``ε = (γ_M - γ_0)/M`` so that the ramp ends on γ_M.  Observed: the
    threshold of the simulation at ``digits`` digits (:func:`run_thresholds`
    criterion), counted from M; predicted: the first n > M where the envelope
    of :func:`clarinet_core.predict_envelope` exceeds ``W_MACRO``.

    Returns
    -------
    dict of arrays ``eps``, ``M``, ``observed``, ``predicted`` (iterations
    after M), ``w_plus_M``, ``branch``, ``gamma_dt``; ``per_decade``:
    ``-ln 10 / ln|G'(x*(γ_M))|``, the slope expected when ``w⁺_M ∝ ε``.
    """
    eps_l, Ms, obs, pred, wp, br, gdt = [], [], [], [], [], [], []
    for M_req in M_values:
        e = (gamma_M - gamma0) / M_req
        p = predict_envelope(zeta, e, gamma0, x0, gamma_M, digits=digits, n_after=n_after)
        N = int(p.n[-1])
        g, x = simulate(zeta, e, gamma0, x0, N, gamma_M=gamma_M, digits=digits)
        n_o, _ = observed_onset(g, x, zeta).as_tuple()
        n_p = envelope_level(np.exp(p.log_w), W_MACRO, start=p.M + 1).as_tuple()[0]
        eps_l.append(e)
        Ms.append(p.M)
        obs.append(np.nan if n_o is None else n_o - p.M)
        pred.append(np.nan if n_p is None else n_p - p.M)
        wp.append(p.w_plus_M)
        br.append(p.static_branch)
        gdt.append(float(dynamic_threshold(zeta, e, gamma0, sigma=precision_sigma(digits), noise_on="x")))
    lg = math.log(abs(float(dG_fixed(gamma_M, zeta))))
    return dict(eps=np.array(eps_l), M=np.array(Ms), observed=np.array(obs, float),
                predicted=np.array(pred, float), w_plus_M=np.array(wp, float),
                branch=tuple(br), gamma_dt=np.array(gdt), per_decade=-math.log(10) / lg)


# --------------------------------------------------------------------------
# smaller experiments
# --------------------------------------------------------------------------
@cached
def n_lin_grid(zeta=0.5, gamma_M=0.6, gamma0s=(1e-4, 0.02, 0.05, 0.1, 0.2),
               eps_values=(0.002, 0.005, 0.01, 0.02), x0s=(-0.5, 0.0, 0.5)):
    """N_lin of :func:`clarinet_core.predict_envelope` over a grid of (γ_0, ε, x_0) (§4.1).

    Returns
    -------
    dict: ``N_lin`` of shape (len(gamma0s), len(eps_values), len(x0s)) and the axes.
    """
    out = np.empty((len(gamma0s), len(eps_values), len(x0s)), int)
    for a, g0 in enumerate(gamma0s):
        for b, e in enumerate(eps_values):
            for c, x0 in enumerate(x0s):
                out[a, b, c] = predict_envelope(zeta, e, g0, x0, gamma_M).N_lin
    return dict(N_lin=out, gamma0s=tuple(gamma0s), eps_values=tuple(eps_values),
                x0s=tuple(x0s))


@cached
def precision_vs_noise(zeta=0.5, eps=1e-3, gamma0=0.0, x0=0.0, levels=(5, 12),
                       n_iter=990, n_runs=100, seed=7):
    """Observed dynamic threshold (γ) with precision a = 10**-d vs noise σ = a (§5.3).

    For each d: a simulation at d digits without noise, and float64
    ensembles with uniform noise σ = a on γ and on x; one criterion
    (:func:`run_thresholds`) for all.

    Returns
    -------
    dict: {d: (γ_precision, (mean, std) noise on γ, (mean, std) noise on x)}
    """
    res = {}
    for d in levels:
        g, x = simulate(zeta, eps, gamma0, x0, n_iter, digits=d)
        n, g_obs = observed_onset(g, x, zeta).as_tuple()
        s = precision_sigma(d)
        pair = []
        for noise_on, sd in (("gamma", seed), ("x", seed + 1)):
            gg, X = simulate_ensemble(zeta, eps, gamma0, x0, n_iter, n_runs, sigma=s,
                                      seed=sd, noise_on=noise_on)
            gg = np.asarray(gg, float)
            th = run_thresholds(gg, X, zeta)
            gth = np.array([np.nan if not np.isfinite(t) else gg[int(t)] for t in th])
            pair.append((float(np.nanmean(gth)), float(np.nanstd(gth))))
        res[d] = (math.nan if n is None else g_obs, pair[0], pair[1])
    return res


@cached
def _term_sizes(gamma, zeta, order):
    return np.abs(np.array([float(v) for v in perturbation_terms(gamma, zeta, order)]))


def series_terms(gamma=0.5, zeta=0.5, order=65, eps_values=(0.1, 0.05, 0.01, 0.001)):
    """:math:`|ε^i φ_i(γ)|`, i = 0..K, for several ε (App. B: the series is asymptotic).

    Returns
    -------
    dict: ``i``, ``phi`` (:math:`|φ_i|`), ``terms`` {ε: array}, ``argmin`` {ε: i of
    the smallest term}.
    """
    T = _term_sizes(float(gamma), float(zeta), int(order))
    i = np.arange(int(order) + 1)
    terms = {e: T * float(e) ** i for e in eps_values}
    return dict(i=i, phi=T, terms=terms,
                argmin={e: int(np.argmin(v)) for e, v in terms.items()})


@cached
def perturbation_terms_grid(zeta, gamma_min=0.05, gamma_max=0.99, n_points=300, order=4):
    """φ_0 … φ_order on a log-spaced γ grid (Fig. icterms).

    Returns
    -------
    (gamma, terms) : ndarray, tuple of ndarrays
    """
    g = np.geomspace(gamma_min, gamma_max, n_points)
    T = perturbation_terms(g, float(zeta), order)
    return g, tuple(np.asarray(t, float) for t in T)


@cached
def first_term_below(gammas=(0.9, 0.7, 0.5, 0.34), zeta=0.5, eps=1e-3, log_level=None,
                     max_order=100):
    """First order i with :math:`|ε^i φ_i(γ)|` below a level, counted on the actual terms (App. B, Eq. (15) of the article).

    ``log_level`` is the natural log of the level; default ln w_min of Eq. (4)
    for γ_0 = 0, :math:`|w_0|` = 1 (the article's a_IC = w_min).

    Returns
    -------
    dict: ``gamma``, ``first`` (order i per γ, None if not reached by
    ``max_order``), ``log_level``.
    """
    if log_level is None:
        log_level = float(log_w_min(zeta, eps, 0.0, 1.0))
    g = np.asarray(gammas, float)
    T = perturbation_terms(g, zeta, int(max_order))
    first = []
    for k in range(g.size):
        t = np.abs(np.array([float(np.atleast_1d(T[i])[k]) for i in range(int(max_order) + 1)]))
        with np.errstate(divide="ignore"):
            size = np.log(t) + np.arange(t.size) * math.log(eps)
        idx = np.nonzero(size < log_level)[0]
        first.append(int(idx[0]) if idx.size else None)
    return dict(gamma=tuple(g.tolist()), first=tuple(first), log_level=log_level)


# --------------------------------------------------------------------------
# the attack that the book plays
# --------------------------------------------------------------------------
@cached
def attack_run(zeta=0.5, eps=0.01, gamma0=1e-4, x0=0.5, gamma_M=0.6, sigma=0.0, digits=60,
               n_plateau=450, seed=1):
    """The attack that the book plays (:func:`clarinet_core.book.audio.attack_audio`):
    the ramp of Eq. (22) of the article to γ_M, then ``n_plateau`` iterations at γ_M.

    Returns
    -------
    ndarray
        x_n, n = 0 … M + n_plateau (:func:`clarinet_core.simulate` at ``digits``
        digits, None: float64; noise σ on γ with ``seed``).
    """
    M = interruption_index(eps, gamma0, gamma_M)
    _, x = simulate(zeta, eps, gamma0, x0, M + int(n_plateau), gamma_M=gamma_M, sigma=sigma,
                    digits=digits, seed=seed)
    return x
