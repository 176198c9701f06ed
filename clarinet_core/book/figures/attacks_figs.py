"""Figures of the chapter "Realistic attacks" (beyond the article).

Data functions read the simulations of :mod:`clarinet_core.experiments.cases`
(``attack_comparison``, ``threshold_vs_tau``, ``closing_numbers``,
``noisy_attack``: computed once, stored on disk); ``plot_*(data, ax=None)``
draw them and return ``(fig, ax)``; ``fig_*`` wrap both for the explorers
(:func:`clarinet_core.book.explorer.explorer` wants a function returning a
Figure).

* :func:`attack_comparison` / :func:`plot_attack_comparison`: an exponential
  attack and the linear ramp with the same final pressure: profiles,
  envelopes (simulated and predicted), onsets and dynamic thresholds;
* :func:`threshold_vs_tau` / :func:`plot_threshold_vs_tau`: onset against τ,
  theory against simulation at 200 and at 12 digits;
* :func:`fig_attack_explorer`: the explorer's figure (τ, γ_M, ζ, σ).
"""
from __future__ import annotations

import math

import numpy as np

import clarinet_core as cc
from clarinet_core.theory import attacks as at
from clarinet_core.experiments import cases as X
# the measured errors of a comparison are computed with the case (the ledger
# reads them there too, without the plotting library); the chapter calls them
# by this module's name
from clarinet_core.experiments.cases.attacks import prediction_errors  # noqa: F401
from clarinet_core.book.figures._style import COLORS, axes_for, make_figure, new_figure

__all__ = ["profiles_data", "plot_profiles", "attack_comparison", "plot_attack_comparison",
           "lossy_attack", "plot_lossy_attack", "threshold_vs_tau",
           "plot_threshold_vs_tau", "attack_explorer_data", "plot_attack_explorer", "fig_attack_explorer",
           "N_REACH_FACTOR", "CLOSING_CASE", "closing_numbers", "BENCHMARK_CASES"]

LN10 = math.log(10.0)
#: the comparison ramp reaches γ_M at n = N_REACH_FACTOR τ (95 % of the rise of
#: the exponential: 1 - e^{-3} = 0.950)
N_REACH_FACTOR = X.N_REACH_FACTOR
#: the chapter's closing case (``experiments.CASES["closing_numbers"]`` without
#: the precisions)
CLOSING_CASE = {k: v for k, v in X.CASES["closing_numbers"].items() if k != "digits"}


def profiles_data(gamma_M=0.8, tau=300.0, n_iter=1500):
    """The profiles of :mod:`clarinet_core.theory.attacks`, all reaching γ_M.

    Returns
    -------
    dict {label: γ_0..γ_N}
    """
    n_reach = int(round(N_REACH_FACTOR * tau))
    user = np.clip(at.exponential_attack(gamma_M, tau, n_iter)
                   * (1 + 0.02 * np.sin(np.arange(n_iter + 1) / 40.0)), 0, 1)
    return {"linear ramp": at.linear_ramp(gamma_M / n_iter, 0.0, n_iter),
            f"interrupted ramp ($\\gamma_M$ at n = {n_reach})": at.equivalent_ramp(gamma_M, n_reach, n_iter),
            f"exponential, τ = {tau:g}": at.exponential_attack(gamma_M, tau, n_iter),
            f"raised cosine, rise {n_reach}": at.raised_cosine_attack(gamma_M, n_reach, n_iter),
            "user array (exponential × wobble)": at.user_profile(np.maximum.accumulate(user))}


def plot_profiles(data, ax=None):
    """The profiles of :func:`profiles_data`.

    Returns
    -------
    (fig, ax)
    """
    if ax is None:
        fig, ax = new_figure(width=6.8, height=3.4)
    else:
        fig = ax.figure
    for label, g in data.items():
        ax.plot(np.arange(g.size), g, label=label)
    ax.axhline(cc.GAMMA_ST, color=COLORS["static"], lw=0.8)
    ax.set_xlabel("n (round trips)")
    ax.set_ylabel("$\\gamma_n$")
    ax.legend(fontsize=8)
    return fig, ax


def attack_comparison(zeta=0.5, gamma_M=0.8, tau=300.0, x0=0.0, digits=200,
                      sigma=0.0, seed=1, noise_on="gamma", n_iter=None):
    """An exponential attack and the linear ramp with the same final pressure.

    The ramp rises at ``ε = (γ_M - γ_0)/(3τ)`` and stays at γ_M after
    ``n = 3τ`` (where the exponential has done 95 % of its rise): the
    experiment :func:`clarinet_core.experiments.cases.attack_comparison`.

    Returns
    -------
    dict with keys ``"exponential"``, ``"ramp"`` (each: gamma, x, w,
    log10_pred, onset_sim, onset_pred, n_dt, gamma_dt, ...) and the parameters.
    """
    return X.attack_comparison(zeta=zeta, gamma_M=gamma_M, tau=tau, x0=x0, digits=digits,
                               sigma=sigma, seed=seed, noise_on=noise_on, n_iter=n_iter)


def lossy_attack(zeta=0.5, lams=(1.0, 0.97), gamma_M=0.8, tau=300.0, x0=0.0, digits=200,
                 n_iter=None):
    """The exponential attack on resonators with losses (λ < 1): the experiment
    :func:`clarinet_core.experiments.cases.lossy_attack_comparison`.

    Returns
    -------
    dict with ``params`` and ``cases`` (``{λ: case}``; each case as in
    :func:`attack_comparison`, with ``gamma_st``)
    """
    return X.lossy_attack_comparison(zeta=zeta, lams=tuple(lams), gamma_M=gamma_M, tau=tau,
                                     x0=x0, digits=digits, n_iter=n_iter)


#: colour of each λ in :func:`plot_lossy_attack`
LAM_COLOURS = ("k", "tab:orange", "tab:red", "tab:purple")


def plot_lossy_attack(data, ax=None):
    """Simulated and predicted log10 envelopes of :func:`lossy_attack`, one line per λ.

    Parameters
    ----------
    data : dict from :func:`lossy_attack`
    ax : Axes, optional

    Returns
    -------
    (fig, ax)
    """
    fig, ax = axes_for(ax, 1, 1, width=6.8, height=3.6)
    for (la, d), c in zip(data["cases"].items(), LAM_COLOURS):
        n = np.arange(d["gamma"].size)
        with np.errstate(divide="ignore", invalid="ignore"):
            lw = np.log10(d["w"])
            lw = np.where(lw > d["log10_ref_error"] + 1, lw, np.nan)
        ax.plot(n, lw, color=c, lw=1.2, alpha=0.7, label=f"λ = {la:g}: simulated |x − φ|")
        ax.plot(n, d["log10_pred"], color=c, ls="--", lw=1.5,
                label=f"λ = {la:g}: prediction √(A+B)")
        if d["onset_sim"] is not None:
            ax.plot(d["onset_sim"], math.log10(0.005), "o", color=c, ms=6)
    # the linear theory holds below the macroscopic level: show the attack up to
    # a little after the last onset, and the envelopes up to |w| = 10
    onsets = [d["onset_sim"] for d in data["cases"].values() if d["onset_sim"] is not None]
    if onsets:
        ax.set_xlim(0, 1.3 * max(onsets))
    lows = [np.nanmin(np.where(np.isfinite(d["log10_pred"]), d["log10_pred"], np.nan))
            for d in data["cases"].values()]
    ax.set_ylim(min(lows) - 10, 1)
    p = data["params"]
    ax.set_xlabel("n (round trips)")
    ax.set_ylabel("$\\log_{10}$ |w|")
    ax.set_title(f"$\\gamma_n = {p['gamma_M']}(1 - e^{{-n/{p['tau']:g}}})$, ζ = {p['zeta']}, "
                 f"{p['digits']} digits (dots: simulated onset)", fontsize=9)
    ax.legend(loc="lower left", fontsize=8)
    return fig, ax


def plot_attack_comparison(data, ax=None):
    """Profiles (top) and log10 envelopes (bottom) of :func:`attack_comparison`.

    Parameters
    ----------
    data : dict from :func:`attack_comparison`
    ax : array of 2 Axes, optional

    Returns
    -------
    (fig, ax)
    """
    if ax is None:
        fig, ax = new_figure(2, 1, width=6.8, height=5.6, sharex=True)
    else:
        fig = ax[0].figure
    colours = {"exponential": "tab:red", "ramp": "tab:blue"}
    labels = {"exponential": "exponential attack", "ramp": "linear ramp (same $\\gamma_M$)"}
    for key in ("exponential", "ramp"):
        d = data[key]
        n = np.arange(d["gamma"].size)
        c = colours[key]
        ax[0].plot(n, d["gamma"], color=c, label=labels[key])
        with np.errstate(divide="ignore", invalid="ignore"):
            lw = np.log10(d["w"])
            # only where the reference orbit is known well enough (10x)
            lw = np.where(lw > d["log10_ref_error"] + 1, lw, np.nan)
            ax[1].plot(n, lw, color=c, lw=1.2, alpha=0.7,
                       label=f"{labels[key]}: simulated |x − φ|")
        ax[1].plot(n, d["log10_pred"], color=c, ls="--", lw=1.5,
                   label="prediction √(A+B) from $N_{lin}$")
        st = np.where(n > d["n_st"], d["log10_pred_st"], np.nan)
        ax[1].plot(n, st, color=c, ls=":", lw=2.0, label="prediction from $\\gamma_{st}$")
        if d["n_dt"] is not None:
            ax[0].axvline(d["n_dt"], color=c, ls=":", lw=1)
            ax[1].axvline(d["n_dt"], color=c, ls=":", lw=1)
        if d["onset_sim"] is not None:
            ax[1].plot(d["onset_sim"], math.log10(0.005), "o", color=c, ms=6)
    ax[0].axhline(cc.GAMMA_ST, color=COLORS["static"], lw=0.8)
    ax[0].text(2, cc.GAMMA_ST + 0.01, "$\\gamma_{st}$", color="0.4")
    ax[0].set_ylabel("$\\gamma_n$")
    ax[0].legend(loc="lower right", fontsize=8)
    p = data["params"]
    ax[0].set_title(f"ζ = {p['zeta']}, $\\gamma_M$ = {p['gamma_M']}, τ = {p['tau']:g}, "
                    f"{p['digits'] or 'float64'} digits (dotted: predicted $\\gamma_{{dt}}$; "
                    "dots: simulated onset)", fontsize=9)
    ax[1].set_ylim(max(-2.2 - (p["digits"] or 16), -240), 1)
    ax[1].set_xlabel("n (round trips)")
    ax[1].set_ylabel("log10 $|w_n|$")
    ax[1].legend(loc="lower left", fontsize=8, ncol=2)
    return fig, ax


def threshold_vs_tau(taus=(30, 50, 80, 120, 200, 300, 500, 800), zeta=0.5,
                     gamma_M=0.8, x0=0.0, digits=(200, 12)):
    """Onset and dynamic threshold of exponential attacks against τ.

    For each τ and precision: the simulated onset (first n > 10 with
    :math:`|x_n - x_{n-1}|` > 0.01), the predicted onset (envelope 0.005, article's
    start and start at γ_st) and the predicted dynamic threshold γ_dt
    (:func:`clarinet_core.experiments.cases.threshold_vs_tau`).

    Returns
    -------
    dict: ``taus``, ``digits``, ``rows`` (list of dicts, one per (digits, τ)).
    """
    return X.threshold_vs_tau(taus=tuple(taus), zeta=zeta, gamma_M=gamma_M, x0=x0,
                              digits=tuple(digits))


def plot_threshold_vs_tau(data, ax=None):
    """γ at the onset against τ: simulation (markers) and theory (lines).

    Returns
    -------
    (fig, ax)
    """
    if ax is None:
        fig, ax = new_figure(width=6.8, height=4.2)
    else:
        fig = ax.figure
    colours = {200: "k", 12: "tab:orange"}
    taus = np.array(data["taus"])
    for d in data["digits"]:
        rows = [r for r in data["rows"] if r["digits"] == d]
        c = colours.get(d, None)
        val = lambda k: np.array([np.nan if r[k] is None else r[k] for r in rows], float)
        ax.plot(taus, val("gamma_onset_sim"), "o", color=c, label=f"simulated onset, {d} digits")
        ax.plot(taus, val("gamma_onset_pred"), "-", color=c,
                label=f"predicted onset, {d} digits (start at $N_{{lin}}$)")
        ax.plot(taus, val("gamma_onset_pred_st"), ":", color=c,
                label=f"predicted onset, {d} digits (start at $\\gamma_{{st}}$)")
    rows = [r for r in data["rows"] if r["digits"] == data["digits"][0]]
    ax.plot(taus, [np.nan if r["gamma_dt"] is None else r["gamma_dt"] for r in rows],
            "--", color="tab:red", label="dynamic threshold $\\gamma_{dt}$ (noiseless theory)")
    ax.axhline(cc.GAMMA_ST, color=COLORS["static"], lw=0.8)
    ax.set_xscale("log")
    from matplotlib.ticker import NullFormatter
    ax.set_xticks(taus, [f"{t:g}" for t in taus])
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("τ (round trips)")
    ax.set_ylabel("γ at the onset")
    ax.legend(fontsize=8, loc="best")
    return fig, ax


def attack_explorer_data(tau=300.0, gamma_M=0.8, zeta=0.5, sigma=1e-6, x0=0.0,
                         seed=1, noise_on="gamma"):
    """Data of the explorer: a float64 exponential attack with noise σ on γ.

    Returns
    -------
    dict with ``n``, ``gamma``, ``x``, ``x_star`` (x*(γ_n)), ``w`` (simulated
    :math:`|x - φ|`), ``log10_pred`` (the prediction √(A+B), with B for noise on γ,
    σ and the float64 precision), ``n_dt``, ``gamma_dt``, ``onset`` and
    ``params``.
    """
    if not gamma_M > cc.GAMMA_ST + 0.02:
        raise ValueError(f"gamma_M = {gamma_M} must exceed gamma_st + 0.02 = {cc.GAMMA_ST + 0.02:.3f}")
    d = X.noisy_attack(tau=tau, gamma_M=gamma_M, zeta=zeta, sigma=sigma, x0=x0, seed=seed,
                       noise_on=noise_on)
    return {**d, "params": dict(tau=tau, gamma_M=gamma_M, zeta=zeta, sigma=sigma)}


def plot_attack_explorer(data, ax=None):
    """Draw :func:`attack_explorer_data`: (top) γ_n and x_n, (bottom) the
    simulated :math:`|x - φ|` and the prediction √(A+B).

    Returns
    -------
    (fig, ax)
    """
    fig, ax = axes_for(ax, 2, 1, width=6.8, height=5.0, sharex=True)
    n, P = data["n"], data["params"]
    ax[0].plot(n, data["x"], ",", color=COLORS["sim"])
    ax[0].plot(n, data["gamma"], color="tab:red", label="$\\gamma_n$")
    ax[0].plot(n, data["x_star"], color=COLORS["fixed"], lw=0.8, label="x*($\\gamma_n$)")
    ax[0].set_ylabel("$x_n$, $\\gamma_n$")
    ax[0].legend(fontsize=8, loc="lower right")
    with np.errstate(divide="ignore"):
        ax[1].plot(n, np.log10(data["w"]), color=COLORS["sim"], lw=0.7, label="simulated |x − φ|")
    ax[1].plot(n, data["log10_pred"], color=COLORS["prediction"], ls="--", label="predicted √(A+B)")
    if data["n_dt"] is not None:
        ax[1].axvline(data["n_dt"], color="tab:red", ls=":", lw=1,
                      label=f"$\\gamma_{{dt}}$ = {data['gamma_dt']:.3f}")
    if data["onset"] is not None:
        ax[1].axvline(data["onset"], color="k", ls=":", lw=1,
                      label=f"simulated onset n = {data['onset']}")
    ax[1].set_ylim(-20, 1)
    ax[1].set_xlabel("n")
    ax[1].set_ylabel("log10 $|w_n|$")
    ax[1].legend(fontsize=8, loc="lower right")
    ax[0].set_title(f"τ = {P['tau']:g}, $\\gamma_M$ = {P['gamma_M']:.2f}, ζ = {P['zeta']:.2f}, "
                    f"σ = {P['sigma']:.1e} (on γ), float64", fontsize=9)
    return fig, ax


#: the explorer's figure — data apart from drawing, so that a live explorer
#: keeps the data of the last parameter sets (``clarinet_core.book.live.LiveFigure``)
fig_attack_explorer = make_figure(attack_explorer_data, plot_attack_explorer,
                                  "Realistic attacks: exponential attack with noise")


def closing_numbers(digits=(200, 12)):
    """The chapter's closing case: γ_n = 0.8(1 - e^{-n/300}), ζ = 0.5, x_0 = 0.

    Returns
    -------
    dict: per precision the simulated onset (n, γ_n), the predicted onsets
    (both starts) and the predicted dynamic threshold γ_dt.
    """
    return X.closing_numbers(**CLOSING_CASE, digits=tuple(digits))


#: the chapter's explorer at its start (``make benchmark``)
BENCHMARK_CASES = [
    ("Realistic attacks: explorer default (τ = 300)", fig_attack_explorer,
     {"tau": 300.0, "gamma_M": 0.8, "zeta": 0.5, "sigma": 1e-6}, "simulation"),
]
