"""Figures of the chapter on frequency-independent losses (beyond the article).

Each figure is a *data* function (all numbers computed by the λ-general
theory of :mod:`clarinet_core`, with ``lam``; the data functions are the named cases
``lossy_*`` of :mod:`clarinet_core.experiments.cases`, computed once) and a ``plot_*(data, ax=None)`` that
draws it and returns ``(fig, ax)``; ``fig_*(**params)`` chains the two and
returns the Figure, for the static cell and for the explorers
(:func:`clarinet_core.book.explorer.explorer`), whose live pictures keep the
data per parameter set and redraw into a kept figure (``fig_*.data``,
``fig_*.plot``), so that the live picture is the static one.
"""
from __future__ import annotations

import math

import numpy as np

from clarinet_core.experiments import cases as X
from clarinet_core.book.audio import attack_signal, audio_player
from clarinet_core.book.fmt import number
from clarinet_core.theory.envelope import I_tilde
from clarinet_core.theory.fixed_point import gamma_st
from clarinet_core.numerics.conventions import W_MACRO
from clarinet_core.book.figures._style import COLORS, make_figure, new_figure

__all__ = ["gamma_st_data", "plot_gamma_st", "fig_gamma_st",
           "I_tilde_data", "plot_I_tilde", "fig_I_tilde",
           "dyn_bif_data", "plot_dyn_bif", "fig_dyn_bif",
           "interrupted_data", "plot_interrupted", "fig_sim06_lossy", "fig_sim09_lossy",
           "gamma_dt_data", "plot_gamma_dt", "fig_gamma_dt", "lossy_attack_audio",
           "static_diagram_data", "plot_static_diagram", "fig_static_diagram", "lam_slider",
           "BENCHMARK_CASES"]

LAM_STYLE = {1.0: "k", 0.98: "tab:blue", 0.95: "tab:orange", 0.9: "tab:red"}


def _ax(ax, **kw):
    if ax is None:
        return new_figure(**kw)
    return ax.figure, ax


# --------------------------------------------------------------------------
# γ_st against λ
# --------------------------------------------------------------------------
gamma_st_data = X.lossy_gamma_st


def plot_gamma_st(data, ax=None, lam=None, zeta=None):
    """γ_st against λ for several ζ (solid), first-order expansion (dotted)."""
    fig, ax = _ax(ax, width=6.8, height=4.0)
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple"]
    for c, (z, d) in zip(colors, data.items()):
        ax.plot(d["lam"], d["gamma_st"], color=c, label=f"ζ = {z:g}")
        ax.plot(d["lam"], d["small_loss"], ":", color=c)
    if lam is not None and zeta is not None:
        try:
            ax.plot([lam], [gamma_st(zeta, lam=lam)], "o", color="k",
                    label=f"ζ = {zeta:.2f}, λ = {lam:.3f}")
        except ValueError:
            pass
    ax.axhline(1 / 3, color=COLORS["static"], lw=0.8)
    ax.set_xlabel("λ (reflection per round trip)")
    ax.set_ylabel("$\\gamma_{st}$")
    ax.set_ylim(0.3, 1.0)
    ax.set_xlim(min(d["lam_min"] for d in data.values()), 1.0)
    ax.legend(fontsize=8)
    ax.set_title("static threshold with losses (dotted: first order in β)", fontsize=9)
    return fig, ax


def _gamma_st_marked_data(zetas=(0.2, 0.35, 0.5, 0.8), lam=None, zeta=None, eps=None,
                          sigma=None):
    return dict(curves=gamma_st_data(tuple(zetas)), lam=lam, zeta=zeta)


def _plot_gamma_st_marked(data, ax=None):
    return plot_gamma_st(data["curves"], ax=ax, lam=data["lam"], zeta=data["zeta"])


fig_gamma_st = make_figure(_gamma_st_marked_data, _plot_gamma_st_marked, name="fig_gamma_st",
                           doc="Figure: γ_st vs λ; ``lam``/``zeta`` mark one point (explorer).")


# --------------------------------------------------------------------------
# Ĩ (lossy counterpart of Fig. wn05)
# --------------------------------------------------------------------------
I_tilde_data = X.lossy_I_tilde


def plot_I_tilde(data, ax=None, gamma0=None):
    """Ĩ (solid), I (dashed) and the quadratic Ĩ (dotted) for each λ."""
    fig, ax = _ax(ax, width=6.8, height=4.0)
    for la, d in data["curves"].items():
        c = LAM_STYLE.get(la, None)
        ax.plot(d["gamma"], d["I_tilde"], color=c, label=f"Ĩ, λ = {la:g}")
        ax.plot(d["gamma"], d["I"], "--", color=c, lw=1)
        ax.plot(d["gamma"], d["quad"], ":", color=c, lw=1)
        ax.axvline(d["gamma_st"], color=c, lw=0.6)
        if gamma0 is not None:
            i0 = float(I_tilde(gamma0 + data["eps"], data["zeta"], lam=la))
            ax.axhline(i0, color=c, lw=0.6, ls="-.")
    ax.set_ylim(-0.05, 0.5)
    ax.set_xlabel("γ")
    ax.set_ylabel("Ĩ(γ), I(γ)")
    ax.legend(fontsize=8)
    ax.set_title(f"ζ = {data['zeta']:g}; dashed: I along $\\varphi_\\varepsilon$ (ε = {data['eps']:g}, "
                 f"{data['order']} terms); dotted: quadratic Ĩ", fontsize=9)
    return fig, ax


def _I_tilde_explorer_data(zeta=0.5, lam=0.95, eps=0.05, sigma=None, gamma0=None):
    lams = (1.0,) if lam == 1 else (1.0, float(lam))
    return dict(curves=I_tilde_data(zeta, lams, eps), gamma0=gamma0)


def _plot_I_tilde_explorer(data, ax=None):
    return plot_I_tilde(data["curves"], ax=ax, gamma0=data["gamma0"])


fig_I_tilde = make_figure(_I_tilde_explorer_data, _plot_I_tilde_explorer, name="fig_I_tilde",
                          doc="Figure for the explorer: Ĩ at λ = 1 and at the chosen λ.")


# --------------------------------------------------------------------------
# dynamic bifurcation diagram at three precisions (lossy dyn_bif)
# --------------------------------------------------------------------------
dyn_bif_data = X.lossy_dyn_bif


def plot_dyn_bif(data, ax=None):
    """x_n against γ_n at each precision over the static diagram."""
    runs = data["runs"]
    if ax is None:
        fig, axes = new_figure(len(runs), 1, width=6.8, height=1.2 + 1.8 * len(runs),
                               sharex=True, margins=dict(left=0.1, right=0.72, bottom=0.08,
                                                         top=0.93, hspace=0.25))
    else:
        axes = np.atleast_1d(ax)
        fig = axes[0].figure
    gs, st = data["static"]
    for a, r in zip(np.atleast_1d(axes), runs):
        a.plot(np.repeat(gs, st.shape[1]), st.ravel(), ".", ms=1.5, color=COLORS["static"])
        a.plot(r["gamma"], r["x"], ".", ms=1.0, color=COLORS["sim"])
        a.axvline(data["gamma_st"], color=COLORS["fixed"], lw=0.8, label="$\\gamma_{st}$")
        if math.isfinite(r["predicted"]):
            a.axvline(r["predicted"], color=COLORS["prediction"], lw=1, ls="--",
                      label=f"$\\gamma_{{dt}}$ theory {r['predicted']:.3f}")
        if math.isfinite(r["gamma_onset"]):
            a.axvline(r["gamma_onset"], color="tab:green", lw=1, ls=":",
                      label=f"onset {r['gamma_onset']:.3f}")
        a.set_title(f"a = 1e-{r['digits']}", fontsize=9, loc="left")
        a.set_ylabel("$x_n$")
        a.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5))
    np.atleast_1d(axes)[-1].set_xlabel("γ")
    fig.suptitle(f"ζ = {data['zeta']:g}, λ = {data['lam']:g}, ε = {data['eps']:g}"
                 + (f", σ = {data['sigma']:.1e} on x" if data["sigma"] else ""), fontsize=9)
    return fig, axes


def _no_noise(sigma):
    """σ as the simulations take it: 0 for None or at most 1e-200 (the slider's end)."""
    return 0.0 if sigma is None or sigma <= 1e-200 else float(sigma)


def _dyn_bif_explorer_data(zeta=0.5, lam=0.95, eps=1e-3, sigma=0.0, gamma0=0.0, x0=0.0):
    return dyn_bif_data(zeta, lam, eps, gamma0, x0, sigma=_no_noise(sigma))


fig_dyn_bif = make_figure(
    _dyn_bif_explorer_data, plot_dyn_bif, name="fig_dyn_bif",
    doc="Figure: the lossy dynamic bifurcation diagram at a = 1e-12, 1e-45, 1e-200.")


# --------------------------------------------------------------------------
# interrupted ramps (lossy sim06 / sim09)
# --------------------------------------------------------------------------
interrupted_data = X.lossy_interrupted_ramp


def plot_interrupted(data, ax=None):
    """(a) x_n with the reference; (b) log10 :math:`|w_n|` actual and predicted."""
    if ax is None:
        fig, axes = new_figure(2, 1, width=6.8, height=5.5, sharex=True)
    else:
        axes = ax
        fig = axes[0].figure
    P, A = data["pred"], data["act"]
    n = P.n
    k0 = P.N_lin
    axes[0].plot(n, A["x"], ".", ms=2, color=COLORS["sim"], label="$x_n$")
    axes[0].plot(n[k0:], A["phi"][k0:], color=COLORS["fixed"], lw=1,
                 label="$\\varphi_\\varepsilon$ (invariant orbit), then x*($\\gamma_M$)")
    axes[0].set_ylim(-0.7, 0.7)
    axes[0].axvline(P.M, color="0.5", lw=0.6)
    axes[0].set_ylabel("$x_n$")
    axes[0].legend(fontsize=8)
    with np.errstate(divide="ignore"):
        axes[1].plot(n[P.N_lin:], np.log10(A["w"][P.N_lin:]), ".", ms=2, color=COLORS["sim"],
                     label="actual |$x_n$ - reference|")
    lw = np.where(P.log10_w < 0.5, P.log10_w, np.nan)
    axes[1].plot(n[P.N_lin:], lw[P.N_lin:], color=COLORS["prediction"], label="recipe (Fig. algo)")
    axes[1].axvline(P.M, color="0.5", lw=0.6)
    axes[1].set_ylim(min(-20, np.nanmin(lw[P.N_lin:]) - 2), 1)
    axes[1].set_xlabel("n")
    axes[1].set_ylabel("log10 $|w_n|$")
    axes[1].legend(fontsize=8)
    fig.suptitle(f"ζ = {data['zeta']:g}, λ = {data['lam']:g} ($\\gamma_{{st}}$ = {data['gamma_st']:.4f}), "
                 f"ε = {data['eps']:g}, $\\gamma_M$ = {data['gamma_M']:g}, {data['digits']} digits",
                 fontsize=9)
    return fig, axes


def _sim06_lossy_data(zeta=0.5, lam=0.95, eps=0.01, sigma=0.0, gamma0=1e-4, x0=0.5,
                     gamma_M=0.6, digits=60):
    return interrupted_data(zeta, lam, eps, gamma0, x0, gamma_M, digits, _no_noise(sigma))


def _sim09_lossy_data(zeta=0.5, lam=0.95, eps=0.005, sigma=0.0, gamma0=1e-4, x0=0.5,
                     gamma_M=0.9, digits=60):
    return interrupted_data(zeta, lam, eps, gamma0, x0, gamma_M, digits, _no_noise(sigma))


fig_sim06_lossy = make_figure(
    _sim06_lossy_data, plot_interrupted, name="fig_sim06_lossy",
    doc="Lossy counterpart of Fig. sim06 (interruption below the dynamic threshold).")
fig_sim09_lossy = make_figure(
    _sim09_lossy_data, plot_interrupted, name="fig_sim09_lossy",
    doc="Lossy counterpart of Fig. sim09 (interruption near the dynamic threshold).")


# --------------------------------------------------------------------------
# γ_dt against λ: theory and simulated onsets
# --------------------------------------------------------------------------
gamma_dt_data = X.lossy_gamma_dt


def plot_gamma_dt(data, ax=None):
    """γ_dt against λ: lines = theory, markers = simulated onsets."""
    fig, ax = _ax(ax, width=6.8, height=4.2)
    lam = data["lam"]
    ax.plot(lam, data["gamma_st"], color=COLORS["fixed"], label="$\\gamma_{st}$ (static)")
    ax.plot(lam, data["ideal"], color="k", lw=2, label="$\\gamma_{dt}$, no noise")
    colors = ["tab:green", "tab:orange", "tab:red"]
    marks = ["s", "^", "o"]
    for c, m, (d, th) in zip(colors, marks, data["theory"].items()):
        ax.plot(lam, th, "--", color=c, label=f"$\\gamma_{{dt}}$ theory, a = 1e-{d}")
        ax.plot(lam, data["sim"][d], m, color=c, mfc="none", label=f"simulated, {d} digits")
    ax.axhline(1.0, color="0.6", lw=0.6)
    ax.set_xlabel("λ")
    ax.set_ylabel("γ")
    ax.set_ylim(0.3, 1.02)
    ax.xaxis.set_inverted(True)          # idempotent: the explorer redraws into kept axes
    ax.legend(fontsize=8, ncol=2)
    ax.set_title(f"ζ = {data['zeta']:g}, ε = {data['eps']:g}, $\\gamma_0$ = {data['gamma0']:g}, $x_0$ = 0"
                 + (f", σ = {data['sigma']:.1e}" if data["sigma"] else ""), fontsize=9)
    return fig, ax


def _gamma_dt_marked_data(zeta=0.5, eps=1e-3, gamma0=0.0, sigma=0.0, lam=None, n_lam=9):
    return dict(curves=gamma_dt_data(zeta, eps, gamma0, sigma=_no_noise(sigma), n_lam=n_lam),
                lam=lam)


def _plot_gamma_dt_marked(data, ax=None):
    fig, ax = plot_gamma_dt(data["curves"], ax=ax)
    if data["lam"] is not None:
        ax.axvline(data["lam"], color="0.3", lw=0.8, ls=":")
    return fig, ax


fig_gamma_dt = make_figure(_gamma_dt_marked_data, _plot_gamma_dt_marked, name="fig_gamma_dt",
                           doc="Figure: γ_dt against λ (the explorer marks ``lam``).")


# --------------------------------------------------------------------------
# audio
# --------------------------------------------------------------------------
def lossy_attack_audio(zeta=0.5, lam=0.95, eps=0.002, gamma0=0.0, x0=0.0, gamma_M=0.7,
                       n_plateau=300, sigma=1e-8, seed=1, sigma_=None, **_):
    """The attack of an interrupted ramp with losses, as an audio player.

    The pressure ``p_n = x_n - λx_{n-1}`` (:func:`clarinet_core.book.audio.attack_signal`)
    is played by :func:`clarinet_core.book.audio.audio_player`.  Float64 with a
    small noise σ on γ_n (a real player is never noiseless).
    """
    x = X.lossy_attack(zeta=zeta, lam=lam, eps=eps, gamma0=gamma0, x0=x0, gamma_M=gamma_M,
                       n_plateau=n_plateau, sigma=sigma, seed=seed)
    label = (f"Sound of the attack with losses, λ = {number(lam)}: ramp at ε = {number(eps)} "
             f"from γ₀ = {number(gamma0)} to γ_M = {number(gamma_M)}, then {int(n_plateau)} "
             f"round trips at γ_M (ζ = {number(zeta)}, noise σ = {number(sigma)} on γ)")
    return audio_player(attack_signal(x, lam), label=label)


# --------------------------------------------------------------------------
# static bifurcation diagram with beating and extinction
# --------------------------------------------------------------------------
static_diagram_data = X.lossy_static_diagram


def plot_static_diagram(data, ax=None):
    """x values of the attractor against γ; vertical lines at γ_st, γ_b, γ_ext."""
    fig, ax = _ax(ax, width=6.8, height=4.0)
    g, a = data["gamma"], data["attractor"]
    ax.plot(np.repeat(g, a.shape[1]), a.ravel(), ".", ms=1.5, color=COLORS["sim"], label="attractor")
    ax.plot(g, data["fixed"], color=COLORS["fixed"], lw=0.8, label="x* (fixed point)")
    for key, lab, ls in (("gamma_st", "$\\gamma_{st}$", "-"), ("gamma_beating", "$\\gamma_b$ (beating)", "--"),
                         ("gamma_ext", "$\\gamma_{ext}$ (extinction)", ":")):
        v = data[key]
        if math.isfinite(v) and v <= g[-1]:
            ax.axvline(v, color=COLORS["prediction"], ls=ls, lw=1, label=f"{lab} = {v:.4f}")
    ax.axvline(1.0, color="0.6", lw=0.6)
    ax.set_xlabel("γ (constant)")
    ax.set_ylabel("x")
    ax.legend(fontsize=8, loc="lower left")
    ax.set_title(f"static bifurcation diagram, ζ = {data['zeta']:g}, λ = {data['lam']:g} "
                 "(rising sweep)", fontsize=9)
    return fig, ax


def _static_diagram_explorer_data(zeta=0.5, lam=0.9, gamma_max=2.5, eps=None, sigma=None):
    return static_diagram_data(zeta, lam, gamma_max)


fig_static_diagram = make_figure(_static_diagram_explorer_data, plot_static_diagram,
                                 name="fig_static_diagram",
                                 doc="Figure: the static bifurcation diagram with losses.")


def lam_slider(value=0.95, lo=0.8, hi=1.0):
    """λ in [0.8, 1] (valid domain (0, 1]; a threshold below γ = 1 needs λ > (1-ζ)/(1+ζ))."""
    import ipywidgets as widgets
    return widgets.FloatSlider(value=value, min=lo, max=hi, step=0.005, description="λ",
                               readout_format=".3f", continuous_update=False,
                               style={"description_width": "initial"})


#: explorer updates of the chapter, timed by ``make benchmark`` (their sliders'
#: start values)
BENCHMARK_CASES = [
    ("Losses: γ_st against λ (explorer default)", fig_gamma_st,
     {"lam": 0.95, "zeta": 0.5, "eps": 1e-3, "sigma": 1e-12}, "analytic"),
    ("Losses: Ĩ with losses (explorer default)", fig_I_tilde,
     {"lam": 0.95, "zeta": 0.5, "eps": 0.05, "sigma": 1e-12}, "analytic"),
    ("Losses: dynamic bifurcation (explorer default)", fig_dyn_bif,
     {"lam": 0.95, "zeta": 0.5, "eps": 1e-3, "sigma": 1e-200}, "simulation"),
    ("Losses: γ_dt against λ (explorer default)", fig_gamma_dt,
     {"lam": 0.95, "zeta": 0.5, "eps": 1e-3, "sigma": 1e-200, "n_lam": 5}, "simulation"),
    ("Losses: interrupted ramp (explorer default)", fig_sim06_lossy,
     {"lam": 0.95, "zeta": 0.5, "eps": 0.01, "sigma": 1e-200, "digits": 30}, "simulation"),
]
