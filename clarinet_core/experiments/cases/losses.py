"""The cases of the chapter on frequency-independent losses (``lossy_*``).

The article's cases with a loss factor λ (the chapter's choice, λ = 0.95
unless said; ``CASES["lossy_*"]``): :func:`lossy_gamma_st`,
:func:`lossy_I_tilde`, :func:`lossy_dyn_bif`, :func:`lossy_interrupted_ramp`
with :func:`lossy_sim06` / :func:`lossy_sim09`, :func:`lossy_attack` (the
sound), :func:`lossy_gamma_dt`, :func:`lossy_static_diagram`,
:func:`lossy_onset_table` and :func:`lossy_onset` (one simulated onset of the
ledger), read by :mod:`clarinet_core.book.figures.losses_figs` and
:mod:`clarinet_core.book.claims.losses`.
"""
from __future__ import annotations

import math

import numpy as np

from clarinet_core.experiments.cache import cached
from clarinet_core.experiments.cases.conventions import _floats
from clarinet_core.experiments.cases.named import CASES
from clarinet_core.model.profiles import interruption_index
from clarinet_core.model.simulation import simulate
from clarinet_core.theory.envelope import I_integral, I_tilde, I_tilde_quadratic
from clarinet_core.theory.fixed_point import (
    fixed_point,
    gamma_beating,
    gamma_extinction,
    gamma_ss,
    gamma_st,
    gamma_st_small_loss,
    lam_min,
    static_bifurcation,
)
from clarinet_core.theory.onset import pressure_jump
from clarinet_core.theory.recipe import predict_envelope, ramp_actual_envelope, simulated_onset
from clarinet_core.theory.threshold import dynamic_threshold

__all__ = ["lossy_gamma_st", "lossy_I_tilde", "lossy_dyn_bif", "lossy_interrupted_ramp",
           "lossy_sim06", "lossy_sim09", "lossy_gamma_dt", "lossy_static_diagram",
           "lossy_onset_table", "lossy_attack",
           "lossy_onset"]


@cached
def lossy_gamma_st(zetas=(0.2, 0.35, 0.5, 0.8), n=120):
    """γ_st(ζ, λ) (Eq. :eq:`eq-losses-st`), its small-loss expansion and γ_ss, on λ grids.

    Returns
    -------
    dict: ``zeta -> dict(lam, gamma_st, small_loss, gamma_ss, lam_min)``
    """
    out = {}
    for z in zetas:
        lmin = lam_min(z)
        lam = np.linspace(lmin + (1 - lmin) * 1e-3, 1.0, n)
        out[z] = dict(lam=lam,
                      gamma_st=np.array([gamma_st(z, lam=v) for v in lam]),
                      small_loss=np.array([gamma_st_small_loss(z, v) for v in lam]),
                      gamma_ss=np.array([gamma_ss(z, lam=v) for v in lam]),
                      lam_min=lmin)
    return out


@cached
def lossy_I_tilde(zeta=0.5, lams=(1.0, 0.95, 0.9), eps=0.05, order=4, n=160):
    """Ĩ(γ; ζ, λ) (Eq. :eq:`eq-losses-Itilde`), I(γ) along the lossy series (Eq. (10) of the article) and the
    quadratic approximation, for each λ (the lossy counterpart of Fig. wn05).

    Returns
    -------
    dict: ``curves`` {λ: dict(gamma, I_tilde, I, quad, gamma_st)}, ``zeta``,
    ``eps``, ``order``.
    """
    out = {}
    for la in lams:
        g = np.linspace(max(0.1, eps + 0.011), 1.0, n)
        out[la] = dict(gamma=g, I_tilde=np.asarray(I_tilde(g, zeta, lam=la)),
                       I=np.asarray(I_integral(g, zeta, eps, order=order, lam=la)),
                       quad=np.asarray(I_tilde_quadratic(g, zeta, lam=la)),
                       gamma_st=gamma_st(zeta, lam=la))
    return dict(curves=out, zeta=zeta, eps=eps, order=order)


@cached
def lossy_dyn_bif(zeta=0.5, lam=0.95, eps=1e-3, gamma0=0.0, x0=0.0,
                  digits=(12, 45, 200), sigma=0.0, n_static=120):
    """Ramps at three precisions with losses, the static diagram and thresholds
    (the lossy counterpart of Fig. dyn_bif_digramArtRecNo).

    Returns
    -------
    dict with ``runs`` (per precision: gamma, x, onset n/γ, predicted γ_dt
    with σ_eff = max(σ, a)), ``static`` (γ grid and attractor values),
    ``gamma_st``, ``gamma_dt_ideal`` (NaN if none below 1).
    """
    n_iter = int(math.floor((1.0 - gamma0) / eps)) - 1
    runs = []
    for d in digits:
        g, x = simulate(zeta, eps, gamma0, x0, n_iter, lam=lam, digits=d,
                        sigma=sigma, seed=1, noise_on="x")
        g, xf = _floats(g), _floats(x)
        n_on = pressure_jump(xf).as_tuple()[0]
        try:
            pred = dynamic_threshold(zeta, eps, gamma0, lam=lam, sigma=sigma, digits=d, noise_on="x")
        except ValueError:
            pred = math.nan
        runs.append(dict(digits=d, gamma=g, x=xf, n_onset=n_on,
                         gamma_onset=g[n_on] if n_on is not None else math.nan,
                         predicted=pred))
    try:
        ideal = dynamic_threshold(zeta, eps, gamma0, lam=lam)
    except ValueError:
        ideal = math.nan
    gs = np.linspace(0.02, 1.0, n_static)
    st = static_bifurcation(gs, zeta, n_transient=600, n_keep=4, lam=lam, continuation=True)
    return dict(runs=runs, static=(gs, st), gamma_st=gamma_st(zeta, lam=lam),
                gamma_dt_ideal=ideal, zeta=zeta, lam=lam, eps=eps, sigma=sigma)


@cached
def lossy_interrupted_ramp(zeta=0.5, lam=0.95, eps=0.01, gamma0=1e-4, x0=0.5, gamma_M=0.6,
                           digits=60, sigma=0.0, n_after=80):
    """Interrupted ramp with losses: simulation, actual envelope and the lossy
    recipe's prediction (the lossy counterparts of Figs. sim06, sim09).

    Returns
    -------
    dict: ``pred`` (:func:`clarinet_core.predict_envelope`), ``act``
    (:func:`clarinet_core.actual_envelope`), the parameters and ``gamma_st``.
    """
    P = predict_envelope(zeta, eps, gamma0, x0, gamma_M, lam=lam, digits=digits,
                         sigma=sigma, noise_on="x", n_after=n_after)
    A = ramp_actual_envelope(zeta, eps, gamma0, x0, gamma_M, int(P.n[-1]), lam=lam,
                             digits=digits)
    return dict(pred=P, act=A, zeta=zeta, lam=lam, eps=eps, gamma_M=gamma_M,
                digits=digits, gamma_st=gamma_st(zeta, lam=lam))


def lossy_sim06(**overrides):
    """Fig. sim06 with losses: :func:`lossy_interrupted_ramp` with ``CASES["lossy_sim06"]``."""
    return lossy_interrupted_ramp(**{**CASES["lossy_sim06"], **overrides})


def lossy_sim09(**overrides):
    """Fig. sim09 with losses (ledger row L13): :func:`lossy_interrupted_ramp`
    with ``CASES["lossy_sim09"]``."""
    return lossy_interrupted_ramp(**{**CASES["lossy_sim09"], **overrides})


@cached
def lossy_attack(zeta=0.5, lam=0.95, eps=0.002, gamma0=0.0, x0=0.0, gamma_M=0.7,
                 n_plateau=300, sigma=1e-8, seed=1):
    """An interrupted ramp with losses to be heard (float64, noise σ on γ).

    Returns
    -------
    ndarray
        x_n of the ramp to γ_M followed by ``n_plateau`` iterations at γ_M
        (its sound: :func:`clarinet_core.book.audio.attack_signal`).
    """
    M = interruption_index(eps, gamma0, gamma_M)
    g, x = simulate(zeta, eps, gamma0, x0, M + n_plateau, gamma_M=gamma_M, sigma=sigma,
                    seed=seed, lam=lam)
    return x


@cached
def lossy_gamma_dt(zeta=0.5, eps=1e-3, gamma0=0.0, lams=None, digits=(12, 45, 200),
                   sigma=0.0, n_lam=9):
    """γ_dt(λ): noiseless theory, theory at a = 10^-d (σ_eff = max(σ, a)) and
    the simulated onsets (first n > 10 with :math:`|x_n - x_{n-1}|` > 0.01, x_0 = 0)
    at d digits.  NaN where there is none below γ = 1.

    ``lams`` default: ``n_lam`` values from 1 down to 0.93.
    """
    if lams is None:
        lams = tuple(np.round(np.linspace(1.0, 0.93, n_lam), 4))
    lams = np.array(lams, float)
    ideal = np.full(lams.size, np.nan)
    theory = {d: np.full(lams.size, np.nan) for d in digits}
    sim = {d: np.full(lams.size, np.nan) for d in digits}
    gst = np.array([gamma_st(zeta, lam=v) for v in lams])
    for i, la in enumerate(lams):
        try:
            ideal[i] = dynamic_threshold(zeta, eps, gamma0, lam=la, sigma=sigma, noise_on="x")
        except ValueError:
            pass
        for d in digits:
            try:
                theory[d][i] = dynamic_threshold(zeta, eps, gamma0, lam=la,
                                                         sigma=sigma, digits=d, noise_on="x")
            except ValueError:
                pass
            n, g = simulated_onset(zeta, eps, gamma0, lam=la, digits=d).as_tuple()
            if n is not None:
                sim[d][i] = g
    return dict(lam=lams, gamma_st=gst, ideal=ideal, theory=theory, sim=sim,
                zeta=zeta, eps=eps, gamma0=gamma0, sigma=sigma)


@cached
def lossy_static_diagram(zeta=0.5, lam=0.9, gamma_max=2.5, n=250):
    """Attractor of the lossy map on a rising γ sweep (continuation), with
    γ_st, γ_b (beating), γ_ext (extinction) and the fixed point."""
    g = np.linspace(0.01, gamma_max, n)
    att = static_bifurcation(g, zeta, n_transient=800, n_keep=4, lam=lam, continuation=True)
    gb = gamma_beating(zeta, lam=lam)
    try:
        ge = gamma_extinction(zeta, lam=lam)
    except ValueError:
        ge = math.nan
    fixed = np.asarray(fixed_point(np.minimum(g, 1.0), zeta, lam=lam))
    return dict(gamma=g, attractor=att, zeta=zeta, lam=lam,
                fixed=np.where(g <= 1, fixed, 0.0),
                gamma_st=gamma_st(zeta, lam=lam), gamma_beating=gb, gamma_ext=ge)


@cached
def lossy_onset_table(zeta=0.5, eps=1e-3, gamma0=0.0, lams=(1.0, 0.98, 0.95, 0.9),
                      digits=200):
    """γ_st, predicted γ_dt (noiseless) and the onset simulated at ``digits``
    digits (first n > 10 with :math:`|x_n - x_{n-1}|` > 0.01, x_0 = 0) for each λ
    (ledger row L11).

    Returns
    -------
    tuple of dict(lam, gamma_st, gamma_dt, n_onset, gamma_onset); NaN / None
    where there is none below γ = 1.
    """
    rows = []
    for la in lams:
        try:
            gdt = dynamic_threshold(zeta, eps, gamma0, lam=la)
        except ValueError:
            gdt = math.nan
        n, g = simulated_onset(zeta, eps, gamma0, lam=la, digits=digits).as_tuple()
        rows.append(dict(lam=la, gamma_st=gamma_st(zeta, lam=la), gamma_dt=gdt,
                         n_onset=n, gamma_onset=math.nan if g is None else g))
    return tuple(rows)


@cached
def lossy_onset(zeta=0.5, eps=1e-3, gamma0=0.0, lam=0.95, digits=45):
    """The onset of one simulated ramp with losses (ledger rows L11 and L12):
    :func:`clarinet_core.simulated_onset` (first n > 10 with
    :math:`|x_n - x_{n-1}|` > 0.01, x_0 = 0) at ``digits`` digits.

    Returns
    -------
    (n, gamma) : (int, float) or (None, None)
        The onset iteration and γ_n, None where there is none below γ = 1.
    """
    return simulated_onset(zeta, eps, gamma0, lam=lam, digits=digits).as_tuple()
