"""Figures of chapters 11–13: Fig. icterms (App. B), the asymptotic series,
the transient after an interruption vs ε (§6) and the noise ensemble (§5.3).

Every function takes the article's parameters as keyword defaults and
returns a matplotlib Figure; the computations come from
:mod:`clarinet_core` and :mod:`clarinet_core.claims` (cached).
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from .. import claims as _claims
from ..envelope import log_B_simplified
from ..invariant import perturbation_terms
import matplotlib
from matplotlib.ticker import FixedFormatter, FixedLocator, FormatStrFormatter, NullLocator

from ._style import COLORS, new_figure

__all__ = ["fig_icterms", "fig_series_terms", "fig_transient_vs_eps",
           "fig_noise_ensemble", "BENCHMARK_CASES", "ICTERMS_ZETAS"]

#: the four values of ζ shown in Fig. icterms (the article does not print them)
ICTERMS_ZETAS = (0.2, 0.4, 0.6, 0.8)


@lru_cache(maxsize=32)
def _icterms_data(zeta, gamma_min, gamma_max, n_points, order):
    g = np.geomspace(gamma_min, gamma_max, n_points)
    T = perturbation_terms(g, float(zeta), order)
    return g, tuple(np.asarray(t, float) for t in T)


#: linear part of the symmetric-log y axis of Fig. icterms
LINTHRESH = 1e-2


def _symlog(v):
    """Symmetric log coordinate: sign(v)·log10(1 + |v|/LINTHRESH) (linear near 0)."""
    v = np.asarray(v, float)
    return np.sign(v) * np.log10(1 + np.abs(v) / LINTHRESH)


_SUP = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
_SUB = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")


def _symlog_label(v):
    # plain Unicode (no mathtext): mathtext layout dominated the update time
    if v == 0:
        return "0"
    k = int(round(np.log10(abs(v))))
    return ("−" if v < 0 else "") + "10" + str(k).translate(_SUP)


def fig_icterms(zeta=None, zetas=ICTERMS_ZETAS, gamma_min=0.05, gamma_max=0.99,
                n_points=300, n_terms=4):
    """Fig. icterms: the perturbation terms φ_1 … φ_4 against γ for four ζ.

    One panel per term (symmetric-log y axis, linear within |φ| < 0.01), one curve
    per ζ of ``zetas``; if ``zeta`` is given (explorer), it is drawn as a
    thick black curve on top.

    Parameters
    ----------
    zeta : float, optional
        An extra ζ in (0, 1), highlighted.
    zetas : tuple of float
        Values of ζ (default 0.2, 0.4, 0.6, 0.8).
    gamma_min, gamma_max : float
        Range of γ, inside (0, 1).
    n_points : int
        Points per curve (log-spaced in γ).
    n_terms : int
        Number of terms shown (φ_1 … φ_{n_terms}).
    """
    if not 0 < gamma_min < gamma_max < 1:
        raise ValueError(f"need 0 < gamma_min < gamma_max < 1, got {gamma_min}, {gamma_max}")
    if zeta is not None and not 0 < zeta < 1:
        raise ValueError(f"zeta = {zeta} must lie in (0, 1)")
    ncols = 2
    nrows = int(np.ceil(n_terms / ncols))
    # explicit margins instead of constrained layout: faster explorer updates
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(nrows, ncols, figsize=(8.0, 3.0 * nrows), sharex=True)
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.09, top=0.94, wspace=0.18, hspace=0.25)
    axes = np.atleast_1d(axes).ravel()
    cmap = matplotlib.colormaps["viridis"]
    all_z = list(zetas) + ([zeta] if zeta is not None else [])
    for k, z in enumerate(all_z):
        g, T = _icterms_data(float(z), gamma_min, gamma_max, n_points, n_terms)
        hl = zeta is not None and k == len(all_z) - 1
        for i in range(1, n_terms + 1):
            ax = axes[i - 1]
            ax.plot(g, _symlog(T[i]), color="k" if hl else cmap(k / max(1, len(zetas) - 1)),
                    lw=2.4 if hl else 1.3,
                    label=f"ζ = {z:.2f}" + (" (slider)" if hl else ""))
    for i, ax in enumerate(axes[:n_terms], start=1):
        ax.set_xscale("log")
        # explicit ticks (matplotlib's automatic log/symlog ticks are slow)
        ax.xaxis.set_major_locator(FixedLocator([0.05, 0.1, 0.2, 0.5, 1.0]))
        ax.xaxis.set_major_formatter(FormatStrFormatter("%g"))
        ax.xaxis.set_minor_locator(NullLocator())
        lo, hi = ax.get_ylim()
        vals = [0.0]
        k0 = -2 if max(abs(lo), abs(hi)) < _symlog(1.0) else -1
        for k in range(k0, 8):
            for sgn in (1, -1):
                v = sgn * 10.0 ** k
                if lo <= _symlog(v) <= hi:
                    vals.append(v)
        vals = sorted(vals)
        if len(vals) > 9:
            vals = [v for v in vals if v == 0 or round(np.log10(abs(v))) % 2 == 0]
        ax.yaxis.set_major_locator(FixedLocator([float(_symlog(v)) for v in vals]))
        ax.yaxis.set_major_formatter(FixedFormatter([_symlog_label(v) for v in vals]))
        ax.yaxis.set_minor_locator(NullLocator())
        ax.axvline(1 / 3, color=COLORS["static"], lw=0.8, ls=":")
        ax.axvline(0.1, color=COLORS["static"], lw=0.8, ls="--")
        ax.set_title(f"φ{str(i).translate(_SUB)}(γ)")
        ax.grid(alpha=0.3)
    for ax in axes[-ncols:]:
        ax.set_xlabel("γ")
    axes[0].legend(fontsize=8, loc="upper right")
    return fig


def fig_series_terms(gamma=0.5, zeta=0.5, order=65, eps_values=(0.1, 0.05, 0.01, 0.001)):
    """|ε^i φ_i(γ)| against i: the perturbation series is asymptotic (App. B).

    Marks the smallest term of each ε (optimal truncation) and the orders
    K = 8 (the article's curves) and K = 20.
    """
    if not 0 < gamma < 1:
        raise ValueError(f"gamma = {gamma} must lie in (0, 1)")
    r = _claims.series_term_magnitudes(gamma, zeta, order, tuple(eps_values))
    fig, ax = new_figure(width=7.0, height=4.0)
    for k, e in enumerate(eps_values):
        t = r["terms"][e]
        line, = ax.semilogy(r["i"], t, marker="o", ms=2.5, lw=1, label=f"ε = {e:g}")
        j = r["argmin"][e]
        if j < order:
            ax.plot([j], [t[j]], marker="*", ms=11, color=line.get_color(), ls="none")
    for K in (8, 20):
        ax.axvline(K, color=COLORS["static"], ls=":", lw=1)
        ax.text(K + 0.5, ax.get_ylim()[1] if False else 1e-2, f"K = {K}", fontsize=8, color="0.4")
    ax.set_xlabel("order i")
    ax.set_ylabel(r"$|\varepsilon^i\,\varphi_i(\gamma)|$")
    ax.set_title(f"γ = {gamma:g}, ζ = {zeta:g} (★ smallest term)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def fig_transient_vs_eps(gamma_M=0.5, zeta=0.5, gamma0=1e-4, x0=0.5, digits=40):
    """Transient time after an interruption at γ_M < γ_dt, against the ramp rate ε.

    Simulations at ``digits`` digits (points) and the recipe of
    :func:`clarinet_core.predict_envelope` (line): iterations from the
    interruption n = M to |x_n - x*(γ_M)| > 0.1; for contrast, the length M of
    the ramp itself (grey).  Data: :func:`clarinet_core.claims.transient_vs_eps`.
    """
    r = _claims._transient_cached(zeta=zeta, gamma_M=gamma_M, gamma0=gamma0, x0=x0,
                                  digits=digits)
    fig, ax = new_figure(width=6.5, height=3.8)
    ax.semilogx(r["eps"], r["observed"], "o", color=COLORS["sim"], label="simulation (transient)")
    ax.semilogx(r["eps"], r["predicted"], "-", color=COLORS["prediction"],
                label="prediction (recipe, Eq. 141)")
    ax.semilogx(r["eps"], r["M"], "s--", color=COLORS["static"], ms=4,
                label="ramp length M (for contrast)")
    ax.set_yscale("log")
    ax.set_xlabel("ramp rate ε")
    ax.set_ylabel("iterations")
    ax.set_title(f"interruption at γ_M = {gamma_M:g} (ζ = {zeta:g}, {digits} digits)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    return fig


def fig_noise_ensemble(sigma=1e-4, zeta=0.5, eps=0.01, gamma0=0.1, x0=0.5, n_runs=1000,
                       noise_on="gamma", seed=2015):
    """Ensemble of noisy runs of Fig. sim-noise: RMS envelope vs √B, and thresholds.

    Left: 5–95 % band and RMS of |w_n| = |x_n - φ_ε(γ_n)| over ``n_runs`` runs,
    against √B of Eq. (bngstwn1) (valid above γ_st).  Right: histogram of the
    threshold iteration (first n with |w_n| > 0.1).
    """
    if noise_on not in ("gamma", "x"):
        raise ValueError(f"noise_on = {noise_on!r} must be 'gamma' or 'x'")
    ens = _claims.noise_ensemble(zeta=zeta, eps=eps, gamma0=gamma0, x0=x0, sigma=sigma,
                                 n_runs=n_runs, seed=seed, noise_on=noise_on)
    g, W = ens["gamma"], ens["w"]
    n = np.arange(g.size)
    fig, (ax, bx) = new_figure(1, 2, width=9.0, height=3.8,
                               gridspec_kw={"width_ratios": [2.2, 1]})
    lo, hi = np.percentile(W, [5, 95], axis=0)
    ax.fill_between(n, np.maximum(lo, 1e-30), hi, color=COLORS["noise"], alpha=0.25,
                    label="5–95 % of runs")
    ax.semilogy(n, ens["rms"], color=COLORS["sim"], lw=1.5, label=f"RMS over {n_runs} runs")
    sel = (g > 1 / 3) & (g <= 1 - 2 * eps)
    lb = np.asarray(log_B_simplified(g[sel], zeta, eps, sigma))
    ax.semilogy(n[sel], np.exp(lb / 2), color=COLORS["prediction"], ls="--",
                label="√B (Eq. bngstwn1)")
    ax.set_ylim(max(1e-12, np.nanmin(ens["rms"][1:]) / 10), 10)
    ax.set_xlabel("n")
    ax.set_ylabel("|w_n|")
    ax.set_title(f"σ = {sigma:.0e} on {'γ' if noise_on == 'gamma' else 'x'}")
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(alpha=0.3)
    th = ens["thresholds"]
    th = th[np.isfinite(th)]
    if th.size:
        bins = np.arange(th.min() - 0.5, th.max() + 1.5)
        bx.hist(th, bins=bins, color=COLORS["noise"], edgecolor="k", lw=0.5)
        bx.axvline(np.mean(th), color=COLORS["prediction"], lw=1.2, label=f"mean {np.mean(th):.1f}")
        bx.legend(fontsize=8)
    bx.set_xlabel("threshold iteration")
    bx.set_ylabel("runs")
    return fig


BENCHMARK_CASES = [
    ("Fig. icterms (explorer default)", fig_icterms, {"zeta": 0.5}, "analytic"),
    ("Transient vs ε (explorer default)", fig_transient_vs_eps, {"gamma_M": 0.5}, "simulation"),
    ("Noise ensemble (explorer default)", fig_noise_ensemble, {"sigma": 1e-4}, "simulation"),
]
