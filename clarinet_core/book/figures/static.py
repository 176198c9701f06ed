"""Figures of chapters 2–3: the model (§2.1) and static stability (§2.2–2.4).

==============================  =========================================  ============================
figure function                 what it shows                              in the article
==============================  =========================================  ============================
:func:`fig_reed_and_map`        ``u = F(p)`` and ``x_n = G(x_{n-1})``      Figs. rep_FRe, rep_GRe
:func:`fig_static_transients`   x_n at constant γ, Eq. (6) of the article  Fig. figEDA:ExTrasCI1ArtRec1
:func:`fig_static_bifurcation`  attractor of G at constant γ vs γ          (§2.3, no figure)
==============================  =========================================  ============================

Each figure is a ``*_data(...)`` function (the article's parameters as
defaults) and a ``plot_*(data, ax=None)`` function returning ``(fig, ax)``;
``fig_*`` joins them (:func:`~clarinet_core.book.figures._style.make_figure`).
"""
from __future__ import annotations

import numpy as np

import clarinet_core as cc
from clarinet_core.experiments import cases as X
from clarinet_core.numerics.arith import check_range, check_zeta
from clarinet_core.book.figures._style import COLORS, axes_for, make_figure

__all__ = ["reed_and_map_data", "plot_reed_and_map", "fig_reed_and_map",
           "static_transients_data", "plot_static_transients", "fig_static_transients",
           "static_bifurcation_data", "plot_static_bifurcation", "draw_static_diagram",
           "fig_static_bifurcation", "BENCHMARK_CASES"]

#: colours of the three parameter values of Figs. rep_FRe / rep_GRe
_THREE = ("tab:orange", "tab:green", "tab:purple")
#: grey levels of Fig. ExTrasCI1ArtRec1 (black!20, black!45, black!90)
_GREYS = ("0.80", "0.55", "0.10")


def _as_tuple(values, name):
    vals = tuple(float(v) for v in np.atleast_1d(values))
    if not vals:
        raise ValueError(f"{name} must contain at least one value")
    return vals


# --------------------------------------------------------------------------
# Figs. rep_FRe and rep_GRe
# --------------------------------------------------------------------------
def reed_and_map_data(zetas=(0.2, 0.5, 0.8), gamma=0.42, n_points=400, show_rotation=True):
    """Figs. rep_FRe / rep_GRe: ``u = F(p)`` and ``x_n = G(x_{n-1})`` for several ζ.

    The article does not list its three parameter values; the book uses
    ζ ∈ {0.2, 0.5, 0.8} at γ = 0.42 (the γ of Fig. ExTrasCI1ArtRec1).  With
    ``show_rotation`` the points of the F curve are also mapped by the
    mirror ``p → -p`` and a 45° rotation (scaled by 1/√2):
    ``(x_{n-1}, x_n) = ((F(p) - p)/2, (F(p) + p)/2)`` (App. B.2, Eq. (36) of the article),
    which fall on the graph of G.

    Parameters
    ----------
    zetas : float or sequence of float
        Embouchure parameters, each in (0, 1).
    gamma : float
        Mouth pressure in [0, 1].
    n_points : int
        Points per curve.
    show_rotation : bool
        Also compute the mirrored/rotated F points.

    Returns
    -------
    dict: ``zetas``, ``gamma``, ``p``, ``u`` (one row per ζ), ``x_prev``,
    ``G`` (one row per ζ), ``rotated`` (list of (x_prev, x) or None).
    """
    zetas = _as_tuple(zetas, "zetas")
    for z in zetas:
        check_zeta(z)
    check_range("gamma", gamma, 0.0, 1.0)
    p = np.linspace(gamma - 1.6, gamma + 0.9, n_points)
    xprev = np.linspace(-0.9, 0.9, n_points)
    u = np.array([cc.F(p, gamma, z) for z in zetas])
    Gx = np.array([cc.G(xprev, gamma, z) for z in zetas])
    rot = None
    if show_rotation:
        pm, um = p[::12], u[:, ::12]
        rot = [((uk - pm) / 2, (uk + pm) / 2) for uk in um]
    return dict(zetas=zetas, gamma=float(gamma), p=p, u=u, x_prev=xprev, G=Gx, rotated=rot)


def plot_reed_and_map(data, ax=None):
    """Draw :func:`reed_and_map_data`: (a) F, with the travelling-wave axes; (b) G.

    Parameters
    ----------
    data : dict
        From :func:`reed_and_map_data`.
    ax : sequence of 2 axes, optional

    Returns
    -------
    (fig, (axF, axG))
    """
    fig, (axF, axG) = axes_for(ax, 1, 2, width=6.8, height=3.5,
                               margins=dict(left=0.11, right=0.98, wspace=0.32))
    p, xprev, gamma = data["p"], data["x_prev"], data["gamma"]
    for k, (z, c) in enumerate(zip(data["zetas"], _THREE * 10)):
        axF.plot(p, data["u"][k], color=c, lw=1.8, label=f"ζ = {z:g}")
        axG.plot(xprev, data["G"][k], color=c, lw=1.8, label=f"G, ζ = {z:g}")
        if data["rotated"] is not None:
            xr, yr = data["rotated"][k]
            axG.plot(xr, yr, ls="none", marker="o", ms=3.5, mfc="none", color=c)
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
    if data["rotated"] is not None:
        axG.plot([], [], ls="none", marker="o", mfc="none", color="0.3",
                 label="F mirrored + rotated 45°")
    axG.set(xlabel="xₙ₋₁", ylabel="xₙ = G(xₙ₋₁)", xlim=(xprev[0], xprev[-1]), ylim=(-0.9, 0.9),
            title="(b) iterated map G")
    axG.legend(loc="upper left", fontsize=8)
    return fig, (axF, axG)


fig_reed_and_map = make_figure(reed_and_map_data, plot_reed_and_map, "Figs. rep_FRe / rep_GRe")


# --------------------------------------------------------------------------
# Fig. figEDA:ExTrasCI1ArtRec1
# --------------------------------------------------------------------------
def static_transients_data(gamma=0.42, zeta=0.5, w0s=(1e-2, 1e-5, 1e-10), n_iter=160,
                           envelope_max=0.3):
    """Fig. figEDA:ExTrasCI1ArtRec1: ``x_n`` at constant γ for ``x_0 = x* + w_0``.

    Iterates of :func:`clarinet_core.experiments.cases.article.static_transients` and the envelope
    ``x* ± w_0 |G'(x*)|^n`` of Eq. (6) of the article, kept while it stays below
    ``envelope_max`` (beyond, the linearisation is meaningless).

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
        Largest envelope half-width kept.

    Returns
    -------
    dict: ``n``, ``x`` (n_iter+1 × len(w0s)), ``x_star``, ``slope`` (G'(x*)),
    ``envelopes`` (list of (n, lower, upper)), ``w0s``, ``gamma``, ``zeta``.
    """
    check_zeta(zeta)
    check_range("gamma", gamma, 0.0, 1.0)
    w0s = _as_tuple(w0s, "w0s")
    for w in w0s:
        if w == 0:
            raise ValueError("w0s: each w_0 must be non-zero")
    xs, x = X.static_transients(float(gamma), float(zeta), w0s, int(n_iter))
    n = np.arange(x.shape[0])
    env = []
    for w in w0s:
        lo, up = cc.static_transient_envelope(w, gamma, zeta, n)
        keep = (up - xs) <= envelope_max
        env.append((n[keep], lo[keep], up[keep]))
    return dict(n=n, x=x, x_star=xs, slope=float(cc.dG_fixed(gamma, zeta)), envelopes=env,
                w0s=w0s, gamma=float(gamma), zeta=float(zeta))


def plot_static_transients(data, ax=None):
    """Draw :func:`static_transients_data`: grey iterates, dashed blue envelopes.

    Returns
    -------
    (fig, ax)
    """
    fig, ax = axes_for(ax, width=6.8, height=3.8, margins=dict(left=0.115, right=0.98))
    n, x, w0s = data["n"], data["x"], data["w0s"]
    greys = _GREYS if len(w0s) == 3 else [str(v) for v in np.linspace(0.8, 0.1, len(w0s))]
    for k, (w, c) in enumerate(zip(w0s, greys)):
        ax.plot(n, x[:, k], color=c, lw=1.2, label=f"w₀ = {w:.0e}")
        ne, lo, up = data["envelopes"][k]
        ax.plot(ne, lo, ls="--", color="tab:blue", lw=1.1)
        ax.plot(ne, up, ls="--", color="tab:blue", lw=1.1,
                label="envelope, Eq. (6)" if k == 0 else None)
    ax.axhline(data["x_star"], color=COLORS["fixed"], lw=0.6, alpha=0.5)
    ax.set(xlabel="iteration n", ylabel="xₙ", xlim=(0, n[-1]),
           title=f"static transients, γ = {data['gamma']:g}, ζ = {data['zeta']:g}, "
                 f"G'(x*) = {data['slope']:.4f}")
    ax.legend(loc="lower left", fontsize=8)
    return fig, ax


fig_static_transients = make_figure(static_transients_data, plot_static_transients,
                                    "Fig. figEDA:ExTrasCI1ArtRec1")


# --------------------------------------------------------------------------
# static bifurcation diagram
# --------------------------------------------------------------------------
def static_bifurcation_data(zeta=0.5, gamma_max=1.0, points=True):
    """Static bifurcation diagram (§2.3): attractor of G at constant γ against γ.

    The iterated attractor (:func:`clarinet_core.experiments.cases.static_bifurcation_grid`:
    600 transient iterations from x* + 1e-3, then 8 kept, on 241 values of
    γ), the closed-form two-state values ``cc.two_state_x`` and the fixed
    point, with γ_st and the superstable point γ_ss(ζ).

    Returns
    -------
    dict: ``zeta``, ``gamma`` (fine grid), ``x_star``, ``x_minus``, ``x_plus``,
    ``gamma_st``, ``gamma_ss``, ``points`` ((γ grid, attractor) or None).
    """
    check_zeta(zeta)
    g = np.linspace(0.0, gamma_max, 400)
    xm, xp = cc.two_state_x(g, zeta)
    pts = None
    if points:
        ga, att = X.static_bifurcation_grid(float(zeta))
        keep = ga <= gamma_max
        pts = (ga[keep], att[keep])
    return dict(zeta=float(zeta), gamma=g, x_star=np.asarray(cc.fixed_point(g, zeta)),
                x_minus=np.asarray(xm), x_plus=np.asarray(xp), gamma_st=float(cc.gamma_st(zeta)),
                gamma_ss=float(cc.gamma_ss(zeta)), points=pts)


def draw_static_diagram(ax, data, label=True, point_color="k"):
    """The static diagram of :func:`static_bifurcation_data` on ``ax`` (no decoration).

    Also used under the dynamic diagram of Fig. dyn_bif_digramArtRecNo.
    """
    g, xs = data["gamma"], data["x_star"]
    st = g >= data["gamma_st"]
    ax.plot(g[~st], xs[~st], color=COLORS["fixed"], lw=1.5, label="x* (stable)" if label else None)
    ax.plot(g[st], xs[st], color=COLORS["fixed"], lw=1.2, ls=":",
            label="x* (unstable)" if label else None)
    ax.plot(g[st], data["x_plus"][st], color=COLORS["static"], lw=2.5, alpha=0.8,
            label="two-state x± (closed form)" if label else None)
    ax.plot(g[st], data["x_minus"][st], color=COLORS["static"], lw=2.5, alpha=0.8)
    if data["points"] is not None:
        ga, att = data["points"]
        ax.plot(np.repeat(ga, att.shape[1]), att.ravel(), ls="none", marker=".", ms=2.0,
                color=point_color,
                label="iterated attractor (after the transient)" if label else None)


def plot_static_bifurcation(data, ax=None):
    """Draw :func:`static_bifurcation_data` with γ_st and γ_ss marked.

    Returns
    -------
    (fig, ax)
    """
    fig, ax = axes_for(ax, width=6.8, height=4.0, margins=dict(left=0.115, right=0.98))
    draw_static_diagram(ax, data)
    gst, gss = data["gamma_st"], data["gamma_ss"]
    ax.axvline(gst, color="tab:red", lw=0.8, ls="--")
    ax.text(gst + 0.01, 0.47, r"$\gamma_{st}$", color="tab:red")
    ax.axvline(gss, color="tab:green", lw=0.8, ls="--")
    ax.text(gss + 0.01, 0.42, r"$\gamma_{ss}$", color="tab:green")
    ax.set(xlabel="γ", ylabel="x", xlim=(0, 1), ylim=(-0.55, 0.55),
           title=f"static bifurcation diagram, ζ = {data['zeta']:g}")
    ax.legend(loc="lower left", fontsize=8)
    return fig, ax


fig_static_bifurcation = make_figure(static_bifurcation_data, plot_static_bifurcation,
                                     "static bifurcation diagram (§2.3)")


#: the explorers of this module at their start, timed by ``make benchmark``:
#: (name, figure function, keyword arguments, ``"analytic"`` or ``"simulation"``)
BENCHMARK_CASES = [
    ("Figs. rep_FRe/rep_GRe (explorer default)", fig_reed_and_map,
     {"zetas": 0.5, "gamma": 0.42}, "analytic"),
    ("Fig. ExTrasCI1ArtRec1 (explorer default)", fig_static_transients,
     {"gamma": 0.42, "zeta": 0.5, "w0s": (1e-2, 1e-5, 1e-10)}, "simulation"),
    ("Static bifurcation diagram (explorer default)", fig_static_bifurcation,
     {"zeta": 0.5}, "simulation"),
]
