"""Realistic attacks: an exponential rise of the mouth pressure.

:func:`attack_comparison` (an exponential attack against the ramp of the same
γ_M), :func:`lossy_attack_comparison` (the same attack with losses),
:func:`threshold_vs_tau` (onset against τ), :func:`closing_numbers` (the
chapter's closing case), :func:`closing_onset_with_sigma` (its 12-digit
prediction with another noise level) and :func:`noisy_attack` (the
explorer's), with the envelope measured against the invariant orbit
(:func:`attack_envelope`).  The first four are stored on disk (each takes
minutes).  Read by :mod:`clarinet_core.book.figures.attacks_figs` and
:mod:`clarinet_core.book.claims.attacks`.
"""
from __future__ import annotations

import math

import gmpy2
import numpy as np

from clarinet_core.experiments.cache import cached
from clarinet_core.model.simulation import simulate_profile
from clarinet_core.numerics.arith import digits_to_bits, to_mpf
from clarinet_core.theory import attacks as _at
from clarinet_core.theory.fixed_point import fixed_point, gamma_st

__all__ = ["N_REACH_FACTOR", "attack_envelope", "attack_comparison", "lossy_attack_comparison",
           "threshold_vs_tau", "closing_numbers", "closing_onset_with_sigma",
           "noisy_attack", "prediction_errors"]

#: the comparison ramp reaches γ_M at n = N_REACH_FACTOR τ (95 % of the rise of
#: the exponential: 1 - e^{-3} = 0.950)
N_REACH_FACTOR = 3


def attack_envelope(zeta, g, x, digits, *, lam=1.0):
    """:math:`|x_n - φ_n|` against the invariant orbit (of the map with reflection
    coefficient ``lam``) at the simulation's precision.

    Returns
    -------
    (w, log10_error)
        The envelope (float array) and the log10 error of the orbit.
    """
    kw = {} if lam == 1 else {"lam": lam}
    phi, info = _at.invariant_orbit(zeta, g, digits, **kw)
    if digits is None:
        w = np.abs(np.asarray(x, float) - phi)
    else:
        # each difference at digits + 10 digits, no global precision changed
        w = _at._abs_differences(x, phi, digits + 10)
    return w, info["log10_error"]


def _attack_case(zeta, g, x0, digits, sigma, seed, noise_on, lam=1.0):
    """One profile simulated, measured and predicted (both starts), for the map
    with reflection coefficient ``lam``."""
    kw = {} if lam == 1 else {"lam": lam}
    x = simulate_profile(zeta, g, x0=x0, digits=digits, sigma=sigma,
                         seed=seed, noise_on=noise_on, **kw)
    gf = np.array([float(v) for v in g])
    w, log10_err = attack_envelope(zeta, g, x, digits, **kw)
    pred_noise = "x" if sigma == 0 else noise_on
    p = _at.predict_profile(zeta, g, x0, sigma=sigma, digits=digits, noise_on=pred_noise,
                            **kw)
    p_st = _at.predict_profile(zeta, g, x0, sigma=sigma, digits=digits, noise_on=pred_noise,
                               start="gamma_st", **kw)
    return dict(gamma=gf, x=np.array([float(v) for v in x]), w=w, log10_ref_error=log10_err,
                log10_pred=p.log10_w, log10_pred_st=p_st.log10_w,
                N_lin=p.N_lin, n_st=p.n_st,
                onset_sim=_at.onset_index(x), onset_pred=p.n_onset,
                onset_pred_st=p_st.n_onset, n_dt=p.n_dt, gamma_dt=p.gamma_dt,
                branch=p.branch)


@cached(persist=True)
def attack_comparison(zeta=0.5, gamma_M=0.8, tau=300.0, x0=0.0, digits=200,
                      sigma=0.0, seed=1, noise_on="gamma", n_iter=None):
    """An exponential attack and the linear ramp with the same final pressure.

    The ramp rises at ``ε = (γ_M - γ_0)/(3τ)`` and stays at γ_M after
    ``n = 3τ`` (where the exponential has done 95 % of its rise).  Both are
    simulated at ``digits`` (the profiles computed at that precision), their
    envelopes measured against the invariant orbit and predicted by
    :func:`clarinet_core.theory.attacks.predict_profile` (from N_lin and from γ_st).

    Returns
    -------
    dict
        ``"exponential"``, ``"ramp"`` (each: gamma, x, w, log10_ref_error,
        log10_pred, log10_pred_st, N_lin, n_st, onset_sim, onset_pred,
        onset_pred_st, n_dt, gamma_dt, branch), ``n_reach`` and ``params``.
    """
    tau = float(tau)
    N = int(n_iter or 6 * tau)
    n_reach = int(round(N_REACH_FACTOR * tau))
    params = dict(zeta=zeta, gamma_M=gamma_M, tau=tau, x0=x0, digits=digits,
                  sigma=sigma, seed=seed, noise_on=noise_on, N=N)
    g_exp = _at.exponential_attack(gamma_M, tau, N, digits=digits)
    if digits is None:
        g_lin = _at.equivalent_ramp(gamma_M, n_reach, N)
    else:
        # at digits + 10 digits in a local gmpy2 context, converted to
        # mpmath exactly (no global precision changed)
        with gmpy2.context(gmpy2.get_context(), precision=digits_to_bits(digits + 10)):
            gm = gmpy2.mpfr(repr(float(gamma_M)))
            g_lin = np.array([to_mpf(gm * min(n, n_reach) / n_reach) for n in range(N + 1)],
                             dtype=object)
    return dict(params=params, n_reach=n_reach,
                exponential=_attack_case(zeta, g_exp, x0, digits, sigma, seed, noise_on),
                ramp=_attack_case(zeta, g_lin, x0, digits, sigma, seed, noise_on))


@cached(persist=True)
def lossy_attack_comparison(zeta=0.5, lams=(1.0, 0.97), gamma_M=0.8, tau=300.0, x0=0.0,
                            digits=200, n_iter=None):
    """The exponential attack ``γ_n = γ_M(1 - e^{-n/τ})`` on resonators with
    different reflection coefficients λ: simulated at ``digits``, its envelope
    measured against the invariant orbit of the lossy map and predicted by
    :func:`clarinet_core.theory.attacks.predict_profile` with ``lam``.

    Returns
    -------
    dict
        ``params`` and ``cases``: ``{λ: case}``, each case as in
        :func:`attack_comparison` (gamma, x, w, log10_ref_error, log10_pred,
        log10_pred_st, N_lin, n_st, onset_sim, onset_pred, onset_pred_st, n_dt,
        gamma_dt, branch) plus ``gamma_st`` (the static threshold at that λ).
    """
    tau = float(tau)
    N = int(n_iter or 6 * tau)
    g = _at.exponential_attack(gamma_M, tau, N, digits=digits)
    cases = {}
    for la in lams:
        la = float(la)
        case = _attack_case(zeta, g, x0, digits, 0.0, 1, "gamma", lam=la)
        case["gamma_st"] = float(gamma_st(zeta, lam=la))
        cases[la] = case
    return dict(params=dict(zeta=zeta, lams=tuple(float(v) for v in lams), gamma_M=gamma_M,
                            tau=tau, x0=x0, digits=digits, N=N), cases=cases)


def _tau_point(tau, zeta, gamma_M, x0, digits):
    """Simulated and predicted onset of one exponential attack (N = 6τ)."""
    N = int(6 * tau)
    g = _at.exponential_attack(gamma_M, tau, N, digits=digits)
    x = simulate_profile(zeta, list(g[1:]), x0, digits=digits)
    gf = np.array([float(v) for v in g])
    on = _at.onset_index(x)
    p = _at.predict_profile(zeta, g, x0, digits=digits)
    p_st = _at.predict_profile(zeta, g, x0, digits=digits, start="gamma_st")

    def f(n):
        return None if n is None else float(gf[n])
    return dict(tau=tau, digits=digits, onset_sim=on, gamma_onset_sim=f(on),
                onset_pred=p.n_onset, gamma_onset_pred=f(p.n_onset),
                onset_pred_st=p_st.n_onset, gamma_onset_pred_st=f(p_st.n_onset),
                n_dt=p.n_dt, gamma_dt=p.gamma_dt, branch=p.branch)


@cached(persist=True)
def threshold_vs_tau(taus=(30, 50, 80, 120, 200, 300, 500, 800), zeta=0.5,
                     gamma_M=0.8, x0=0.0, digits=(200, 12)):
    """Onset and dynamic threshold of exponential attacks against τ.

    For each τ and precision: the simulated onset
    (:func:`clarinet_core.theory.attacks.onset_index`), the predicted onset (article's
    start and start at γ_st) and the predicted dynamic threshold γ_dt.

    Returns
    -------
    dict
        ``params``, ``taus``, ``digits`` and ``rows`` (one dict per
        (digits, τ), precisions outermost).
    """
    params = dict(taus=tuple(float(t) for t in taus), zeta=zeta, gamma_M=gamma_M,
                  x0=x0, digits=tuple(digits))
    rows = [_tau_point(float(t), zeta, gamma_M, x0, d) for d in digits for t in taus]
    return dict(params=params, taus=list(params["taus"]), digits=list(digits), rows=rows)


@cached(persist=True)
def closing_numbers(zeta=0.5, gamma_M=0.8, tau=300.0, x0=0.0, digits=(200, 12)):
    """The attack γ_n = γ_M(1 - e^{-n/τ}) at each precision (``CASES["closing_numbers"]``).

    Returns
    -------
    dict
        ``{digits: row}``, the rows of :func:`threshold_vs_tau`.
    """
    return {d: _tau_point(tau, zeta, gamma_M, x0, d) for d in digits}


@cached
def noisy_attack(tau=300.0, gamma_M=0.8, zeta=0.5, sigma=1e-6, x0=0.0, seed=1,
                 noise_on="gamma"):
    """A float64 exponential attack with noise σ, and its prediction (the explorer's).

    Returns
    -------
    dict
        ``n``, ``gamma``, ``x``, ``x_star`` (x*(γ_n)), ``w`` (:math:`|x - φ|`),
        ``log10_pred`` (√(A+B), B for the noise and the float64 precision),
        ``n_dt``, ``gamma_dt``, ``onset``.
    """
    N = int(min(6 * tau, 6000))
    g = _at.exponential_attack(gamma_M, tau, N)
    x = simulate_profile(zeta, g[1:], x0, sigma=sigma, seed=seed, noise_on=noise_on)
    w, _ = attack_envelope(zeta, g, x, None)
    p = _at.predict_profile(zeta, g, x0, sigma=sigma, noise_on=noise_on)
    return {"n": np.arange(N + 1), "gamma": g, "x": x, "x_star": fixed_point(g, zeta),
            "w": w, "log10_pred": p.log10_w, "n_dt": p.n_dt, "gamma_dt": p.gamma_dt,
            "onset": _at.onset_index(x)}


@cached
def closing_onset_with_sigma(factor, zeta=0.5, gamma_M=0.8, tau=300.0, x0=0.0):
    """Predicted onset γ of the 12-digit closing case (``CASES["closing_numbers"]``)
    with the noise level σ_eff = ``factor`` · a, a = 1e-12 (ledger row A05: how far
    the prediction moves when σ = a models the rounding only to an order of
    magnitude).

    Parameters
    ----------
    factor : float
        σ_eff / a: >= 1 adds a noise σ on x with hypot(σ, a) = factor · a;
        below 1, the prediction at 13 digits (the model of one more digit, a / 10).

    Returns
    -------
    float or None
        The predicted onset γ (``gamma_onset`` of
        :func:`clarinet_core.theory.attacks.predict_profile`; None if never).
    """
    N = int(6 * tau)
    if factor >= 1:
        g = _at.exponential_attack(gamma_M, tau, N, digits=12)
        s = math.sqrt(max(factor ** 2 - 1, 0.0)) * 1e-12      # hypot(s, a) = factor · a
        p = _at.predict_profile(zeta, g, x0, sigma=s, digits=12, noise_on="x")
    else:
        g = _at.exponential_attack(gamma_M, tau, N, digits=13)
        p = _at.predict_profile(zeta, g, x0, digits=13)
    return p.gamma_onset


def prediction_errors(data):
    """Measured errors of the prediction in one :func:`attack_comparison` result.

    Returns
    -------
    dict per profile: onset error (predicted - simulated, iterations, for the
    article's N_lin start and for the start at γ_st), and the largest
    :math:`|log10 w_pred - log10 w_sim|` between N_lin (or γ_st) and 3 iterations
    before the simulated onset (the range where the article says the linear
    theory holds).
    """
    out = {}
    for key in ("exponential", "ramp"):
        d = data[key]
        on = d["onset_sim"]
        rng = slice(d["N_lin"], (on - 3) if on else d["w"].size)
        with np.errstate(divide="ignore", invalid="ignore"):
            lw = np.log10(d["w"][rng])
            err = np.abs(d["log10_pred"][rng] - lw)
            rng_st = slice(d["n_st"] + 1, (on - 3) if on else d["w"].size)
            err_st = np.abs(d["log10_pred_st"][rng_st] - np.log10(d["w"][rng_st]))
        err = err[np.isfinite(err)]
        err_st = err_st[np.isfinite(err_st)]
        out[key] = dict(onset_sim=on, onset_pred=d["onset_pred"],
                        onset_pred_st=d["onset_pred_st"],
                        onset_error=None if on is None or d["onset_pred"] is None
                        else d["onset_pred"] - on,
                        onset_error_st=None if on is None or d["onset_pred_st"] is None
                        else d["onset_pred_st"] - on,
                        max_log10_error=float(err.max()) if err.size else math.nan,
                        median_log10_error=float(np.median(err)) if err.size else math.nan,
                        max_log10_error_st=float(err_st.max()) if err_st.size else math.nan)
    return out
