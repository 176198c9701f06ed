"""Figures of chapters 2–3: the model (§2.1) and static stability (§2.2–2.4).

* :func:`fig_F_G` — Figs. rep_FRe and rep_GRe (``u = F(p)`` and ``x_n = G(x_{n-1})``);
* :func:`fig_static_transients` — Fig. figEDA:ExTrasCI1ArtRec1 (static transients);
* :func:`fig_static_bifurcation` — static bifurcation diagram (§2.3).

Every function takes the article's parameters as keyword defaults (where the
article gives them) and returns a :class:`matplotlib.figure.Figure`.  All the
numbers drawn come from :mod:`clarinet_core`.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

import clarinet_core as cc
from clarinet_core._numeric import check_range, check_zeta
from ._style import COLORS, new_figure

__all__ = ["fig_F_G", "fig_static_transients", "fig_static_bifurcation",
           "transient_envelope", "static_bifurcation_cached", "fast_figure",
           "BENCHMARK_CASES"]

#: colours of the three parameter values of Figs. rep_FRe / rep_GRe
_THREE = ("tab:orange", "tab:green", "tab:purple")
#: grey levels of Fig. ExTrasCI1ArtRec1 (black!20, black!45, black!90)
_GREYS = ("0.80", "0.55", "0.10")


def fast_figure(nrows=1, ncols=1, width=7.0, height=4.0, left=0.09, right=0.98,
                bottom=0.12, top=0.91, wspace=0.25, hspace=0.3, **kw):
    """:func:`new_figure` with fixed margins instead of constrained layout.

    Constrained layout costs about 40 % of an explorer update; the book's
    figures have simple layouts, so fixed margins keep the slider latency
    within its budget.
    """
    fig, ax = new_figure(nrows, ncols, width=width, height=height, **kw)
    fig.set_layout_engine(None)
    fig.subplots_adjust(left=left, right=right, bottom=bottom, top=top,
                        wspace=wspace, hspace=hspace)
    return fig, ax


def _as_tuple(values, name):
    vals = tuple(float(v) for v in np.atleast_1d(values))
    if not vals:
        raise ValueError(f"{name} must contain at least one value")
    return vals


# --------------------------------------------------------------------------
# Figs. rep_FRe and rep_GRe
# --------------------------------------------------------------------------
def fig_F_G(zetas=(0.2, 0.5, 0.8), gamma=0.42, n_points=400, show_rotation=True):
    """Figs. rep_FRe / rep_GRe: ``u = F(p)`` (a) and ``x_n = G(x_{n-1})`` (b).

    The article does not list its three parameter values; the book uses
    ζ ∈ {0.2, 0.5, 0.8} at γ = 0.42 (the γ of Fig. ExTrasCI1ArtRec1).

    Panel (a) draws ``cc.F`` on its three branches, with the axes of the
    travelling waves (``y = 0`` is the line ``u = p`` and ``x = 0`` the line
    ``u = -p``, Eq. 3).  Panel (b) draws ``cc.G`` (closed form) and, with
    ``show_rotation``, the same points of the ``F`` curve mapped by the
    mirror ``p → -p`` followed by a 45° rotation (and a 1/√2 scaling):
    ``(x_{n-1}, x_n) = ((F(p) - p)/2, (F(p) + p)/2)`` (App. B.2, Eq. G-par),
    which falls on the graph of ``G``.

    Parameters
    ----------
    zetas : sequence of float
        Embouchure parameters, each in (0, 1).
    gamma : float
        Mouth pressure (any value in [0, 1]).
    n_points : int
        Points per curve.
    show_rotation : bool
        Overlay the mirrored/rotated F curve on panel (b).

    Returns
    -------
    matplotlib.figure.Figure
    """
    zetas = _as_tuple(zetas, "zetas")
    for z in zetas:
        check_zeta(z)
    check_range("gamma", gamma, 0.0, 1.0)
    fig, (axF, axG) = fast_figure(1, 2, width=9.0, height=4.2, left=0.08, wspace=0.28)
    p = np.linspace(gamma - 1.6, gamma + 0.9, n_points)
    xprev = np.linspace(-0.9, 0.9, n_points)
    for z, c in zip(zetas, _THREE):
        u = cc.F(p, gamma, z)
        axF.plot(p, u, color=c, lw=1.8, label=f"ζ = {z:g}")
        axG.plot(xprev, cc.G(xprev, gamma, z), color=c, lw=1.8,
                 label=f"G, ζ = {z:g}")
        if show_rotation:
            # mirror p -> -p, then rotate by -45° (scale 1/√2): (−y, x) of Eq. 3
            pm = p[::12]
            um = u[::12]
            axG.plot((um - pm) / 2, (um + pm) / 2, ls="none", marker="o",
                     ms=3.5, mfc="none", color=c)
    # travelling-wave axes in the (p, u) plane
    lim = 1.0
    axF.plot([-lim, lim], [-lim, lim], ls=":", color="0.5", lw=1)
    axF.plot([-lim, lim], [lim, -lim], ls=":", color="0.5", lw=1)
    axF.text(0.62, 0.68, "y = 0", color="0.4", fontsize=8)
    axF.text(-0.95, 0.72, "x = 0", color="0.4", fontsize=8)
    axF.axvline(gamma, color="0.7", lw=0.8)
    axF.text(gamma + 0.02, -0.95, "p = γ", color="0.4", fontsize=8)
    axF.axhline(0, color="0.85", lw=0.8, zorder=0)
    axF.axvline(0, color="0.85", lw=0.8, zorder=0)
    axF.set(xlabel="p", ylabel="u = F(p)", xlim=(p[0], p[-1]), ylim=(-1.0, 1.0),
            title=f"(a) reed characteristic F, γ = {gamma:g}")
    axF.legend(loc="lower left", fontsize=8)
    axG.plot(xprev, xprev, ls="--", color="0.5", lw=1, label="xₙ = xₙ₋₁")
    axG.axhline(0, color="0.85", lw=0.8, zorder=0)
    axG.axvline(0, color="0.85", lw=0.8, zorder=0)
    if show_rotation:
        axG.plot([], [], ls="none", marker="o", mfc="none", color="0.3",
                 label="F mirrored + rotated 45°")
    axG.set(xlabel="xₙ₋₁", ylabel="xₙ = G(xₙ₋₁)",
            xlim=(xprev[0], xprev[-1]), ylim=(-0.9, 0.9),
            title="(b) iterated map G")
    axG.legend(loc="upper left", fontsize=7)
    return fig


# --------------------------------------------------------------------------
# Fig. figEDA:ExTrasCI1ArtRec1
# --------------------------------------------------------------------------
#: Eq. (sol_stat) envelope, from the core (kept under its former name)
transient_envelope = cc.static_transient_envelope


def fig_static_transients(gamma=0.42, zeta=0.5, w0s=(1e-2, 1e-5, 1e-10),
                          n_iter=160, envelope_max=0.3):
    """Fig. figEDA:ExTrasCI1ArtRec1: ``x_n`` at constant γ for ``x_0 = x* + w_0``.

    Iterates of ``cc.iterate_constant`` (three grey levels, light to dark for
    w_0 = 1e-2, 1e-5, 1e-10 as in the caption) and the exponential envelope
    ``x* ± w_0 |G'(x*)|^n`` of Eq. (sol_stat) (dashed blue), drawn while it
    stays below ``envelope_max`` (beyond, the linearisation is meaningless).

    Parameters
    ----------
    gamma : float
        Constant mouth pressure in [0, 1].
    zeta : float
        Embouchure parameter in (0, 1).
    w0s : sequence of float
        Initial distances to the fixed point (non-zero).
    n_iter : int
        Number of iterations.
    envelope_max : float
        Largest envelope half-width drawn.

    Returns
    -------
    matplotlib.figure.Figure
    """
    check_zeta(zeta)
    check_range("gamma", gamma, 0.0, 1.0)
    w0s = _as_tuple(w0s, "w0s")
    for w in w0s:
        if w == 0:
            raise ValueError("w0s: each w_0 must be non-zero")
    xs = float(cc.fixed_point(gamma, zeta))
    x = cc.iterate_constant(xs + np.array(w0s), gamma, zeta, int(n_iter))
    n = np.arange(x.shape[0])
    fig, ax = fast_figure(width=7.5, height=4.0)
    greys = _GREYS if len(w0s) == 3 else [str(v) for v in np.linspace(0.8, 0.1, len(w0s))]
    for k, (w, c) in enumerate(zip(w0s, greys)):
        ax.plot(n, x[:, k], color=c, lw=1.2, label=f"w₀ = {w:.0e}")
        lo, up = transient_envelope(w, gamma, zeta, n)
        keep = (up - xs) <= envelope_max
        ax.plot(n[keep], lo[keep], ls="--", color="tab:blue", lw=1.1)
        ax.plot(n[keep], up[keep], ls="--", color="tab:blue", lw=1.1,
                label="envelope, Eq. (sol_stat)" if k == 0 else None)
    ax.axhline(xs, color=COLORS["fixed"], lw=0.6, alpha=0.5)
    ax.set(xlabel="iteration n", ylabel="xₙ", xlim=(0, n[-1]),
           title=f"static transients, γ = {gamma:g}, ζ = {zeta:g}, "
                 f"G'(x*) = {float(cc.dG_fixed(gamma, zeta)):.4f}")
    ax.legend(loc="lower left", fontsize=8)
    return fig


# --------------------------------------------------------------------------
# static bifurcation diagram
# --------------------------------------------------------------------------
@lru_cache(maxsize=32)
def static_bifurcation_cached(zeta, n_gamma=241, n_transient=600, n_keep=8):
    """Cached ``cc.static_bifurcation`` on ``linspace(0, 1, n_gamma)``.

    Returns
    -------
    (gamma, attractor) : ndarray (n_gamma,), ndarray (n_gamma, n_keep)
    """
    g = np.linspace(0.0, 1.0, n_gamma)
    return g, cc.static_bifurcation(g, zeta, n_transient=n_transient, n_keep=n_keep)


def _draw_static(ax, zeta, gamma_max=1.0, points=True, label=True):
    """Static diagram on ``ax``: iterated attractor, closed-form x±, x*."""
    g_fine = np.linspace(0.0, gamma_max, 400)
    xm, xp = cc.two_state_x(g_fine, zeta)
    xs = cc.fixed_point(g_fine, zeta)
    st = g_fine >= cc.GAMMA_ST
    ax.plot(g_fine[~st], xs[~st], color=COLORS["fixed"], lw=1.5,
            label="x* (stable)" if label else None)
    ax.plot(g_fine[st], xs[st], color=COLORS["fixed"], lw=1.2, ls=":",
            label="x* (unstable)" if label else None)
    ax.plot(g_fine[st], xp[st], color=COLORS["static"], lw=2.5, alpha=0.8,
            label="two-state x± (closed form)" if label else None)
    ax.plot(g_fine[st], xm[st], color=COLORS["static"], lw=2.5, alpha=0.8)
    if points:
        g, att = static_bifurcation_cached(float(zeta))
        keep = g <= gamma_max
        ax.plot(np.repeat(g[keep], att.shape[1]), att[keep].ravel(), ls="none",
                marker=".", ms=2.0, color="k",
                label="iterated attractor (static_bifurcation)" if label else None)


def fig_static_bifurcation(zeta=0.5):
    """Static bifurcation diagram: attractor of ``G`` at constant γ vs γ.

    Black dots: the iterates kept by ``cc.static_bifurcation`` (600 transient
    iterations from x* + 1e-3, then 8 kept) on 241 values of γ; grey: the
    closed-form two-state values ``cc.two_state_x``; blue: the fixed point
    (solid where stable, dotted above γ_st).  Vertical lines mark γ_st and
    the superstable point γ_ss(ζ).

    Parameters
    ----------
    zeta : float
        Embouchure parameter in (0, 1).

    Returns
    -------
    matplotlib.figure.Figure
    """
    check_zeta(zeta)
    fig, ax = fast_figure(width=7.0, height=4.0)
    _draw_static(ax, zeta)
    ax.axvline(cc.GAMMA_ST, color="tab:red", lw=0.8, ls="--")
    ax.text(cc.GAMMA_ST + 0.01, 0.47, "γ_st", color="tab:red")
    gss = float(cc.gamma_ss(zeta))
    ax.axvline(gss, color="tab:green", lw=0.8, ls="--")
    ax.text(gss + 0.01, 0.42, "γ_ss", color="tab:green")
    ax.set(xlabel="γ", ylabel="x", xlim=(0, 1), ylim=(-0.55, 0.55),
           title=f"static bifurcation diagram, ζ = {zeta:g}")
    ax.legend(loc="lower left", fontsize=8)
    return fig


BENCHMARK_CASES = [
    ("Figs. rep_FRe/rep_GRe (explorer default)", fig_F_G,
     {"zetas": 0.5, "gamma": 0.42}, "analytic"),
    ("Fig. ExTrasCI1ArtRec1 (explorer default)", fig_static_transients,
     {"gamma": 0.42, "zeta": 0.5, "w0s": (1e-2, 1e-5, 1e-10)}, "simulation"),
    ("Static bifurcation diagram (explorer default)", fig_static_bifurcation,
     {"zeta": 0.5}, "simulation"),
]
