"""Figures of chapter 6 (§3.3, App. D): the noisy envelope √A, √B.

:func:`fig_noise_AB` compares the deterministic envelope √A (Eq. 2), the
stochastic envelope √B in its three forms (full integral Eq. bn, erf form
Eq. bngst2An, simplified Eq. bngstwn1) and :func:`clarinet_core.noise.log_B_gamma_noise`
with the RMS distance to the invariant curve of seeded ensembles of noisy
runs, with the noise added to γ_n (the article's §5.3) or to x_n (the model
behind Eq. bn).
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

import clarinet_core as cc
from clarinet_core.noise import log_B_gamma_noise
from ._style import COLORS, new_figure

__all__ = ["fig_noise_AB", "noise_ensemble_rms", "BENCHMARK_CASES"]

LN10 = math.log(10.0)


@lru_cache(maxsize=32)
def _ensemble_rms(zeta, eps, gamma0, x0, n_iter, n_runs, sigma, seed, noise_on):
    g, X = cc.simulate_ensemble(zeta, eps, gamma0, x0, n_iter, n_runs,
                                sigma=sigma, seed=seed, noise_on=noise_on)
    phi = np.asarray(cc.invariant_curve(g, zeta, eps, 8), float)
    rms = np.sqrt(np.mean((X - phi[None, :]) ** 2, axis=0))
    rms.setflags(write=False)
    return rms


def noise_ensemble_rms(zeta, eps, gamma0, x0, n_iter, n_runs, sigma, seed,
                       noise_on):
    """RMS over the runs of ``|x_n - φ_ε(γ_n)|`` (φ_ε: 8-term series), cached.

    Returns
    -------
    gamma : ndarray (n_iter+1,)  nominal profile
    rms : ndarray (n_iter+1,)    sqrt(<w_n²>) estimated from ``n_runs`` runs
    """
    g = cc.ramp_profile(eps, gamma0, n_iter)
    rms = _ensemble_rms(float(zeta), float(eps), float(gamma0), float(x0),
                        int(n_iter), int(n_runs), float(sigma), seed, noise_on)
    return g, rms


def _n_iter(eps, gamma0, gamma_end):
    return int(math.floor((gamma_end - gamma0) / eps))


def fig_noise_AB(zeta=0.5, eps=0.01, gamma0=0.1, x0=0.5, sigma=1e-4,
                 n_runs=200, seed=1, gamma_end=0.75, show_gamma_noise=True):
    """√A, √B (full integral, erf form, simplified) vs noisy ensembles (Eqs. 2, bn,
    bngstwn1, bngst2An).

    Parameters
    ----------
    zeta, eps, gamma0, x0 : float
        The ramp (§5.3 setting: ζ=1/2, ε=0.01, γ₀=0.1, x₀=0.5).
    sigma : float
        Noise level σ > 0.
    n_runs : int
        Runs of each ensemble (seeded).
    seed : int
        Seed of the ensembles.
    gamma_end : float
        Last γ shown.
    show_gamma_noise : bool
        Also draw √B_γ (:func:`clarinet_core.noise.log_B_gamma_noise`).

    Returns
    -------
    matplotlib.figure.Figure
        One axis, log10 of the amplitude vs γ_n.  Lines, in order:
        √A, √B integral, √B erf, √B simplified, [√B_γ], RMS(noise on x),
        RMS(noise on γ).
    """
    if not (0 < sigma):
        raise ValueError(f"sigma = {sigma!r} must be > 0")
    e = float(eps)
    top = min(float(gamma_end), 1.0 - 2 * e)
    N = _n_iter(e, gamma0, top)
    if N < 2:
        raise ValueError(f"gamma_end = {gamma_end} leaves fewer than 2 iterations "
                         f"after gamma0 = {gamma0} with eps = {eps}")
    g = cc.ramp_profile(e, gamma0, N)
    w0 = abs(float(x0) - float(cc.invariant_curve(float(gamma0), zeta, e, 8)))
    lA = np.asarray(cc.log_A(g, zeta, e, gamma0, w0)) / 2
    lBi = np.asarray(cc.log_B_integral(g, zeta, e, gamma0, sigma)) / 2
    lBe = np.asarray(cc.log_B_erf(g, zeta, e, gamma0, sigma)) / 2
    lBs = np.asarray(cc.log_B_simplified(g, zeta, e, sigma)) / 2
    _, rms_x = noise_ensemble_rms(zeta, e, gamma0, x0, N, n_runs, sigma, seed, "x")
    _, rms_g = noise_ensemble_rms(zeta, e, gamma0, x0, N, n_runs, sigma, seed, "gamma")

    fig, ax = new_figure(width=7.0, height=4.4)
    ax.plot(g, lA / LN10, color="0.5", lw=1.2, ls="-.", label=r"$\sqrt{A}$ (Eq. 2, no noise)")
    ax.plot(g, lBi / LN10, color=COLORS["prediction"], lw=2.0,
            label=r"$\sqrt{B}$, full integral (Eq. bn)")
    ax.plot(g, lBe / LN10, color="tab:orange", lw=1.2, ls="--",
            label=r"$\sqrt{B}$, erf form (App. D)")
    ax.plot(g, lBs / LN10, color="tab:purple", lw=1.2, ls=":",
            label=r"$\sqrt{B}$, simplified (Eq. bngstwn1)")
    if show_gamma_noise:
        lBg = np.asarray(log_B_gamma_noise(g, zeta, e, gamma0, sigma)) / 2
        ax.plot(g, lBg / LN10, color=COLORS["noise"], lw=1.5, ls="--",
                label=r"$\sqrt{B_\gamma}$: noise on $\gamma$ weighted by $(\partial G/\partial\gamma)^2$")
    with np.errstate(divide="ignore"):
        ax.plot(g, np.log10(rms_x), "o", ms=3.5, mfc="none", color="k",
                label=fr"RMS of $|w_n|$, noise on $x$ ({n_runs} runs)")
        ax.plot(g, np.log10(rms_g), "s", ms=3.0, color=COLORS["noise"],
                label=fr"RMS of $|w_n|$, noise on $\gamma$ ({n_runs} runs)")
    ax.axvline(cc.GAMMA_ST, color="0.7", lw=0.8)
    ax.text(cc.GAMMA_ST, 0.6, r" $\gamma_{st}$", color="0.4", va="top")
    lo = math.log10(sigma) - 4
    ax.set_ylim(max(lo, -20), 1.0)
    ax.set_xlim(g[0], g[-1])
    ax.set_xlabel(r"$\gamma_n$")
    ax.set_ylabel(r"$\log_{10}$ amplitude")
    ax.set_title(fr"$\zeta$={zeta:g}, $\varepsilon$={e:g}, $\gamma_0$={gamma0:g}, "
                 fr"$x_0$={x0:g}, $\sigma$={sigma:.1e}", fontsize=10)
    ax.legend(fontsize=7.5, loc="lower right")
    return fig


BENCHMARK_CASES = [
    ("Fig. noise A/B (explorer default)", fig_noise_AB,
     dict(zeta=0.5, eps=0.01, sigma=1e-4, n_runs=50), "simulation"),
]
