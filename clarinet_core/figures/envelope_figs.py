"""Figures of chapters 4–5: envelopes with unlimited precision (§3.1) and
the effect of the numerical precision (§3.2).

* :func:`fig_zoom1` — Fig. zoom1 (iterates follow the invariant curve, not x*);
* :func:`fig_wn05` — Fig. wn05 (I(γ) vs Ĩ(γ), quadratic approximation, γ_dt);
* :func:`fig_dyn_bifurcation` — Fig. dyn_bif_digramArtRecNo (static and
  dynamic bifurcation diagrams at three precisions).

High-precision simulations are cached (:func:`ramp_simulation`), so that an
explorer update only redraws.  Every number drawn comes from
:mod:`clarinet_core`.
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from matplotlib.patches import Rectangle

import clarinet_core as cc
from clarinet_core._numeric import check_digits, check_positive, check_range, check_zeta
from ._style import COLORS
from .model_figs import _draw_static, fast_figure

__all__ = ["ramp_simulation", "threshold_comparison", "I_difference",
           "fig_zoom1", "fig_wn05", "fig_dyn_bifurcation", "BENCHMARK_CASES"]


# --------------------------------------------------------------------------
# cached simulations and derived numbers
# --------------------------------------------------------------------------
def _n_ramp(eps, gamma0):
    """Number of ramp steps keeping γ_n = γ_0 + nε below 1."""
    return int(math.floor((1.0 - gamma0) / eps * (1 - 1e-12))) - 1


@lru_cache(maxsize=64)
def ramp_simulation(zeta=0.5, eps=1e-3, gamma0=0.0, x0=0.0, digits=60):
    """``cc.simulate`` of the linear ramp up to γ < 1, at ``digits`` digits (cached).

    Returns
    -------
    (gamma, x) : float64 ndarrays (the iterates are computed at ``digits``
        digits and converted for plotting).
    """
    check_zeta(zeta)
    check_positive("eps", eps)
    check_range("gamma0", gamma0, 0.0, cc.GAMMA_ST, hi_open=True)
    digits = check_digits(digits)
    n = _n_ramp(eps, gamma0)
    if n < 2:
        raise ValueError(f"eps = {eps} is too large for a ramp from gamma0 = {gamma0} to 1")
    g, x = cc.simulate(zeta, eps, gamma0, x0, n, digits=digits)
    return (np.array([float(v) for v in g]), np.array([float(v) for v in x]))


@lru_cache(maxsize=64)
def threshold_comparison(zeta=0.5, eps=1e-3, gamma0=0.0, x0=0.0, digits=60, level=0.1):
    """Predicted and observed dynamic thresholds of a ramp simulated at ``digits`` digits.

    * predicted: ``cc.dynamic_threshold(zeta, eps, gamma0, sigma=a)`` with the
      book's convention that the precision ``a = 10**-digits`` acts as a noise
      of standard deviation σ = a (§3.3); also the noiseless value (σ = 0);
    * observed: γ_n at the first n after γ_st where ``|x_n - x*(γ_n)| > level``
      (``cc.threshold_iteration``).

    Returns
    -------
    dict with keys ``a``, ``gamma_pred``, ``gamma_pred_noiseless``,
    ``n_obs``, ``gamma_obs`` (None if never reached).
    """
    a = 10.0 ** (-int(digits))
    g, x = ramp_simulation(zeta, eps, gamma0, x0, digits)
    n_obs, g_obs = cc.observed_threshold(g, x, zeta, level)
    return dict(a=a,
                gamma_pred=float(cc.dynamic_threshold(zeta, eps, gamma0, sigma=a)),
                gamma_pred_noiseless=float(cc.dynamic_threshold(zeta, eps, gamma0)),
                n_obs=n_obs, gamma_obs=g_obs)


def I_difference(zeta=0.5, eps=0.05, gamma_lo=0.1, order=4, n=200):
    """γ grid, I(γ) (Eq. in), Ĩ(γ) (Eq. approx_in) and I - Ĩ on [gamma_lo, 1].

    Returns
    -------
    (gamma, I, I_tilde, diff) : ndarrays
    """
    check_zeta(zeta)
    check_positive("eps", eps)
    lo = max(float(gamma_lo), float(eps) + 0.0101)
    if lo >= 1.0:
        raise ValueError(f"eps = {eps} too large: I(γ) needs γ > eps + 0.01")
    g = np.linspace(lo, 1.0, n)
    I = np.asarray(cc.I_integral(g, zeta, eps, order=order))
    It = np.asarray(cc.I_tilde(g, zeta))
    return g, I, It, I - It


# --------------------------------------------------------------------------
# Fig. zoom1
# --------------------------------------------------------------------------
def fig_zoom1(zeta=0.5, eps=1e-3, gamma0=0.0, x0=0.0, digits=60, order=8,
              gamma_zoom=0.5, n_zoom=12):
    """Fig. zoom1: iterates of the ramp, invariant curve and curve of fixed points.

    (a) whole ramp; (b) zoom on ``n_zoom`` iterations around ``gamma_zoom``,
    where the iterates (black points, ``cc.simulate`` at ``digits`` digits)
    lie on the invariant curve φ_ε (dashed black, ``cc.invariant_curve``
    with ``order`` perturbation terms) and not on x*(γ) (blue).  The article
    gives ζ = 0.5, ε = 1e-3, γ_0 = 0; it does not give x_0: the book uses
    x_0 = 0 (= x*(0)).

    Parameters
    ----------
    zeta, eps, gamma0, x0, digits : simulation parameters (γ_0 in [0, 1/3)).
    order : int
        Order of the perturbation series of φ_ε.
    gamma_zoom : float
        Centre of the zoom, in (γ_0, 1).
    n_zoom : int
        Number of iterations in the zoom window.

    Returns
    -------
    matplotlib.figure.Figure
    """
    g, x = ramp_simulation(zeta, eps, gamma0, x0, digits)
    check_range("gamma_zoom", gamma_zoom, g[0] + n_zoom * eps, g[-1] - n_zoom * eps)
    fig, (ax, az) = fast_figure(1, 2, width=10.0, height=4.3, left=0.07, right=0.98,
                                wspace=0.3)
    g_lo = max(0.05, gamma0 + eps)
    gc = np.linspace(g_lo, g[-1], 500)
    phi = cc.invariant_curve(gc, zeta, eps, order)
    xs = cc.fixed_point(gc, zeta)
    for a in (ax, az):
        a.plot(g, x, ls="none", marker=".", ms=2.5 if a is ax else 7, color=COLORS["sim"],
               label="iterates xₙ", zorder=3)
        a.plot(gc, xs, color=COLORS["fixed"], lw=1.5, label="fixed points x*(γ)")
    ax.plot(gc, phi, color=COLORS["invariant"], ls="--", lw=1.0,
            label=f"invariant curve φ_ε (order {order})")
    # zoom window
    half = n_zoom * eps / 2
    w_lo, w_hi = gamma_zoom - half, gamma_zoom + half
    gz = np.linspace(w_lo, w_hi, 200)
    phz = cc.invariant_curve(gz, zeta, eps, order)
    xsz = cc.fixed_point(gz, zeta)
    az.plot(gz, phz, color=COLORS["invariant"], ls="--", lw=1.3,
            label=f"invariant curve φ_ε (order {order})")
    az.lines[1].set_data(gz, xsz)           # x* drawn on the fine zoom grid
    inwin = (g >= w_lo) & (g <= w_hi)
    ys = np.concatenate([phz, xsz, x[inwin]])
    pad = 0.15 * (ys.max() - ys.min()) + 1e-12
    y_lo, y_hi = ys.min() - pad, ys.max() + pad
    az.set(xlim=(w_lo, w_hi), ylim=(y_lo, y_hi), xlabel="γₙ", ylabel="xₙ",
           title=f"(b) zoom, {n_zoom} iterations around γ = {gamma_zoom:g}")
    az.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3), useOffset=True)
    ax.add_patch(Rectangle((w_lo, y_lo), w_hi - w_lo, y_hi - y_lo, fill=False,
                           ec="tab:red", lw=1.5))
    ax.plot([gamma_zoom], [(y_lo + y_hi) / 2], ls="none", marker="o", ms=12, mfc="none",
            mec="tab:red", mew=1.5)
    ax.annotate("zoom (b)", (w_hi, y_hi), xytext=(w_hi + 0.05, y_hi + 0.12),
                color="tab:red", arrowprops=dict(arrowstyle="->", color="tab:red"))
    ax.set(xlim=(0, 1), ylim=(-0.55, 0.55), xlabel="γₙ", ylabel="xₙ",
           title=f"(a) ζ = {zeta:g}, ε = {eps:g}, γ₀ = {gamma0:g}, x₀ = {x0:g}, "
                 f"{digits} digits")
    ax.legend(loc="lower left", fontsize=8)
    az.legend(loc="best", fontsize=8)
    return fig


# --------------------------------------------------------------------------
# Fig. wn05
# --------------------------------------------------------------------------
def fig_wn05(zeta=0.5, eps=0.05, gamma0=0.1, order=4, gamma_lo=0.1,
             show_quadratic=True):
    """Fig. wn05: I(γ) (Eq. in, dashed) and Ĩ(γ) (Eq. approx_in, solid).

    (a) ``cc.I_integral`` (invariant curve of ``order`` terms, drawn for
    γ >= ``gamma_lo`` where the series is usable), ``cc.I_tilde`` (closed
    form), the quadratic approximation of Eq. (wngst)
    (``cc.I_tilde_quadratic``, dotted) and the construction of the
    noiseless dynamic threshold ``cc.dynamic_threshold``:
    Ĩ(γ_dt + ε) = Ĩ(γ_0 + ε).  (b) (I - Ĩ)/ε, to compare the difference with ε.
    The article gives ζ = 1/2, ε = 1/20; γ_0 (used only for γ_dt) is the
    book's choice, 0.1.

    Returns
    -------
    matplotlib.figure.Figure
    """
    check_zeta(zeta)
    check_positive("eps", eps)
    check_range("gamma0", gamma0, 0.0, cc.GAMMA_ST, hi_open=True)
    fig, (ax, ad) = fast_figure(2, 1, width=7.0, height=5.6, left=0.11, bottom=0.09,
                                top=0.95, hspace=0.5,
                                gridspec_kw={"height_ratios": [2.2, 1]})
    gt = np.linspace(0.0, 1.0, 400)
    It = np.asarray(cc.I_tilde(gt, zeta))
    g, I, _, diff = I_difference(zeta, eps, gamma_lo, order)
    ax.plot(gt, It, color="k", lw=1.8, label="Ĩ(γ), Eq. (approx_in)")
    ax.plot(g, I, color="tab:red", ls="--", lw=1.6,
            label=f"I(γ), Eq. (in), ε = {eps:g}, φ_ε of order {order}")
    if show_quadratic:
        ax.plot(gt, cc.I_tilde_quadratic(gt, zeta), color="tab:blue", ls=":", lw=1.5,
                label="3√3ζ/2 (γ−γ_st)², Eq. (wngst)")
    # dynamic threshold construction
    try:
        gdt = float(cc.dynamic_threshold(zeta, eps, gamma0))
    except ValueError:
        gdt = None
    level = float(cc.I_tilde(gamma0 + eps, zeta))
    ax.plot([gamma0 + eps], [level], "o", color="tab:green", ms=6)
    if gdt is not None:
        ax.plot([gamma0 + eps, gdt + eps], [level, level], color="tab:green", lw=1.2,
                label="Ĩ(γ_dt+ε) = Ĩ(γ₀+ε)")
        ax.plot([gdt + eps], [level], "o", color="tab:green", ms=6)
        ax.axvline(gdt, color="tab:green", ls="-.", lw=1.0)
        ax.text(gdt - 0.01, level + 0.03, f"γ_dt = {gdt:.3f}", color="tab:green",
                ha="right")
    ax.text(gamma0 + eps - 0.015, level - 0.03, "γ₀+ε", color="tab:green", ha="right")
    ax.axvline(cc.GAMMA_ST, color="0.6", lw=0.8)
    ax.set(xlim=(0, 1), ylim=(-0.02, max(It.max(), level) * 1.15), xlabel="γ",
           ylabel="I(γ), Ĩ(γ)", title=f"(a) ζ = {zeta:g}, ε = {eps:g}, γ₀ = {gamma0:g}")
    ax.legend(loc="upper center", fontsize=8)
    ratio = diff / eps
    ad.plot(g, ratio, color="tab:red", lw=1.4, label="(I − Ĩ)/ε")
    ad.axhline(1.0, color="k", ls="--", lw=1.0, label="±1 (difference = ε)")
    ad.axhline(-1.0, color="k", ls="--", lw=1.0)
    ad.axhline(0.0, color="0.8", lw=0.8)
    ad.axvline(cc.GAMMA_ST, color="0.6", lw=0.8)
    ad.set(xlim=(0, 1), ylim=(-1.2, 1.2), xlabel="γ", ylabel="(I − Ĩ)/ε",
           title=f"(b) difference in units of ε (max |I − Ĩ|/ε = {np.abs(ratio).max():.3f})")
    ad.legend(loc="lower right", fontsize=8)
    return fig


# --------------------------------------------------------------------------
# Fig. dyn_bif_digramArtRecNo
# --------------------------------------------------------------------------
def fig_dyn_bifurcation(zeta=0.5, eps=1e-3, gamma0=0.0, x0=0.0, digits=(12, 45, 200)):
    """Fig. dyn_bif_digramArtRecNo: static and dynamic bifurcation diagrams.

    One panel per precision ``a = 10**-digits`` (the article: a = 1e-12,
    1e-45, 1e-200): the static diagram (``cc.static_bifurcation`` dots,
    ``cc.two_state_x`` and x* lines, grey/blue) and the iterates x_n vs γ_n
    of the ramp (black), with the predicted dynamic threshold
    ``cc.dynamic_threshold(..., sigma=a)`` (dashed red; dotted red: σ = 0)
    and the observed one (solid green, first n after γ_st with
    |x_n - x*(γ_n)| > 0.1).  x_0 is not given by the article: the book uses
    x_0 = 0.

    Parameters
    ----------
    zeta, eps, gamma0, x0 : ramp parameters (γ_0 in [0, 1/3)).
    digits : int or sequence of int
        Working precision(s) in decimal digits.

    Returns
    -------
    matplotlib.figure.Figure
    """
    digs = tuple(int(d) for d in np.atleast_1d(digits))
    if not digs:
        raise ValueError("digits must contain at least one precision")
    for d in digs:
        check_digits(d)
    k = len(digs)
    H = 1.6 + 2.2 * k
    fig, axes = fast_figure(k, 1, width=7.5, height=H, left=0.1, bottom=1.15 / H,
                            top=1 - 0.65 / H, hspace=0.4, sharex=True)
    axes = np.atleast_1d(axes)
    for ax, d in zip(axes, digs):
        g, x = ramp_simulation(zeta, eps, gamma0, x0, d)
        th = threshold_comparison(zeta, eps, gamma0, x0, d)
        _draw_static(ax, zeta, label=(ax is axes[0]))
        for ln in ax.lines:
            if ln.get_marker() == ".":
                ln.set_color("0.75")
        ax.plot(g, x, ls="none", marker=".", ms=1.8, color="k",
                label="dynamic: iterates xₙ" if ax is axes[0] else None)
        ax.axvline(th["gamma_pred"], color="tab:red", ls="--", lw=1.3,
                   label="predicted γ_dt (σ = a)" if ax is axes[0] else None)
        if abs(th["gamma_pred"] - th["gamma_pred_noiseless"]) > 1e-6:
            ax.axvline(th["gamma_pred_noiseless"], color="tab:red", ls=":", lw=1.0,
                       label="predicted γ_dt (σ = 0)" if ax is axes[0] else None)
        obs = th["gamma_obs"]
        if obs is not None:
            ax.axvline(obs, color="tab:green", lw=1.3,
                       label="observed γ_dt" if ax is axes[0] else None)
        obs_txt = "never" if obs is None else f"{obs:.3f}"
        ax.set(ylim=(-0.55, 0.55), ylabel="x",
               title=f"a = 1e-{d}: predicted γ_dt = {th['gamma_pred']:.3f}, "
                     f"observed {obs_txt}")
    axes[-1].set(xlim=(0, 1), xlabel="γ")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", fontsize=7.5, ncol=3, frameon=False)
    fig.suptitle(f"ζ = {zeta:g}, ε = {eps:g}, γ₀ = {gamma0:g}, x₀ = {x0:g}", fontsize=10,
                 y=1 - 0.12 / H)
    return fig


BENCHMARK_CASES = [
    ("Fig. zoom1 (explorer default)", fig_zoom1,
     {"zeta": 0.5, "eps": 1e-3, "gamma0": 0.0}, "simulation"),
    ("Fig. wn05 (explorer default)", fig_wn05,
     {"zeta": 0.5, "eps": 0.05, "gamma0": 0.1}, "analytic"),
    ("Fig. dyn_bif_digramArtRecNo (explorer default)", fig_dyn_bifurcation,
     {"digits": 45, "eps": 1e-3}, "simulation"),
]
