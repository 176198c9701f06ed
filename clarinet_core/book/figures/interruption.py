"""Figures of chapters 8, 9 and 11: interrupted ramps (§5.1–5.2) and the
transient after an interruption against the ramp rate (§4.2, §6).

========================================  ======================================  =====================
figure function                           what it shows                           in the article
========================================  ======================================  =====================
:func:`fig_interrupted_ramp`              x_n, actual envelope(s) and prediction  Figs. sim06, sim09
:func:`fig_interruption_below`            the case of §5.1 (γ_M below γ_dt)       Fig. sim06
:func:`fig_interruption_near`             the case of §5.2 (γ_M near γ_dt)        Fig. sim09
:func:`fig_transient_after_interruption`  transient time against ε                (§4.2, §6, no figure)
========================================  ======================================  =====================

The numbers come from :func:`clarinet_core.experiments.cases.interrupted_ramp`
and :func:`clarinet_core.experiments.cases.transient_vs_eps` (computed once).
"""
from __future__ import annotations

import os

import matplotlib.pyplot as plt
import numpy as np

from clarinet_core.experiments import cases as X
from clarinet_core.book.figures._style import COLORS, axes_for, make_figure

__all__ = ["interrupted_ramp_data", "plot_interrupted_ramp", "fig_interrupted_ramp",
           "interruption_below_data", "fig_interruption_below",
           "interruption_near_data", "fig_interruption_near",
           "transient_after_interruption_data", "plot_transient_after_interruption",
           "fig_transient_after_interruption", "save_readme_figure", "PRED_CLIP",
           "BENCHMARK_CASES"]

#: log10 amplitude above which the (linear) prediction is not drawn
PRED_CLIP = 0.0

_REFS = {"series": ("series",), "accurate": ("accurate",), "both": ("series", "accurate")}


def interrupted_ramp_data(zeta=0.5, eps=0.01, gamma0=1e-4, x0=0.5, gamma_M=0.6, digits=60,
                          order=8, reference="series", n_after=80):
    """Interrupted ramp (§5.1–5.2): simulation, actual envelope(s), prediction.

    Parameters
    ----------
    zeta, eps, gamma0, x0, gamma_M : float
        Ramp of Eq. (22) of the article.
    digits : int
        Working precision of the simulation ("unlimited precision").
    order : int
        Terms of the invariant-curve series.
    reference : {"series", "accurate", "both"}
        Reference(s) of the actual envelope: the ``order``-term series (the
        article's choice) and/or the invariant orbit to working precision.
    n_after : int
        Iterations shown after n = M.

    Returns
    -------
    dict: the :func:`clarinet_core.experiments.cases.interrupted_ramp` result
    (``case``) and ``reference``.
    """
    if reference not in _REFS:
        raise ValueError(f"reference = {reference!r} must be 'series', 'accurate' or 'both'")
    refs = ("series", "accurate") if reference == "both" else _REFS[reference]
    c = X.interrupted_ramp(zeta=zeta, eps=eps, gamma0=gamma0, x0=x0, gamma_M=gamma_M,
                           digits=digits, order=order, n_after=n_after, references=refs)
    return dict(case=c, reference=reference)


def plot_interrupted_ramp(data, ax=None):
    """Draw :func:`interrupted_ramp_data`.

    (a) x_n (dots), reference (φ_ε then x*), reference ± w̃; (b) log10 :math:`|w_n|`
    (one dot series per reference, series first) and log10 w̃_n (red line,
    drawn up to log10 w̃ = 0).

    Returns
    -------
    (fig, (a, b))
    """
    c, reference = data["case"], data["reference"]
    P = c["params"]
    p, n, M = c["pred"], c["n"], c["M"]
    digits, order = P["digits"], P["order"]
    lw = p.log10_w
    show = lw <= PRED_CLIP
    show[:p.N_lin] = False
    ref = c["ref_accurate"] if reference == "accurate" else c["ref_series"]
    fig, (a, b) = axes_for(ax, 2, 1, width=6.8, height=6.6, sharex=True,
                           margins=dict(left=0.11, right=0.97, bottom=0.08, top=0.95, hspace=0.15))
    a.plot(n, c["x"], ".", color=COLORS["sim"], ms=3, label="$x_n$ (simulation)")
    a.plot(n, ref, "--", color=COLORS["invariant"], lw=0.8,
           label=r"$\varphi_\varepsilon(\gamma_n)$, then $x^*(\gamma_M)$")
    amp = np.where(show, 10.0 ** lw, np.nan)
    a.plot(n, ref + amp, color=COLORS["prediction"], lw=1.2, label=r"reference $\pm\tilde w_n$")
    a.plot(n, ref - amp, color=COLORS["prediction"], lw=1.2)
    a.axvline(M, color="0.6", ls="--", lw=0.8)
    a.set_ylim(-0.6, 0.6)
    a.set_ylabel("$x_n$")
    a.legend(fontsize=8, loc="upper left")
    a.set_title(fr"(a)  $\zeta$={P['zeta']:g}, $\varepsilon$={P['eps']:g}, $\gamma_M$={P['gamma_M']:g}, "
                fr"$\gamma_0$={P['gamma0']:g}, $x_0$={P['x0']:g}, {digits} digits", fontsize=10)
    floor = -(digits if digits else 17) - 2
    with np.errstate(divide="ignore"):
        if reference in ("series", "both"):
            b.plot(n, np.maximum(np.log10(c["w_series"]), floor), ".", ms=3.5,
                   color="0.55" if reference == "both" else COLORS["sim"],
                   label=fr"$|x_n-\varphi_\varepsilon|$, {order}-term series")
        if reference in ("accurate", "both"):
            b.plot(n, np.maximum(np.log10(c["w_accurate"]), floor), "o", ms=2.8, mfc="none",
                   color=COLORS["sim"],
                   label=r"$|x_n-\varphi_\varepsilon|$, $\varphi_\varepsilon$ to working precision")
    b.plot(n[show], lw[show], color=COLORS["prediction"], lw=1.6, label=r"prediction $\tilde w_n$")
    b.axvline(M, color="0.6", ls="--", lw=0.8)
    b.text(M, 0.5, " $M$", fontsize=9)
    b.set_ylim(max(np.min(lw[p.N_lin:M + 1]) - 4, floor), 1.5)
    b.set_xlabel("iteration $n$")
    b.set_ylabel(r"$\log_{10}$ amplitude")
    b.set_title("(b)", fontsize=10, loc="left")
    b.legend(fontsize=8, loc="lower right")
    b.set_xlim(0, n[-1])
    return fig, (a, b)


fig_interrupted_ramp = make_figure(interrupted_ramp_data, plot_interrupted_ramp,
                                   "Figs. sim06 / sim09")

_SIM06 = X.CASES["sim06"]
_SIM09 = X.CASES["sim09"]


def interruption_below_data(zeta=_SIM06["zeta"], eps=_SIM06["eps"], gamma0=_SIM06["gamma0"],
                            x0=_SIM06["x0"], gamma_M=_SIM06["gamma_M"], digits=_SIM06["digits"],
                            order=_SIM06["order"], reference="series"):
    """Fig. sim06 (§5.1): interruption below the dynamic threshold (``CASES["sim06"]``)."""
    return interrupted_ramp_data(zeta, eps, gamma0, x0, gamma_M, digits, order, reference)


def interruption_near_data(zeta=_SIM09["zeta"], eps=_SIM09["eps"], gamma0=_SIM09["gamma0"],
                           x0=_SIM09["x0"], gamma_M=_SIM09["gamma_M"], digits=_SIM09["digits"],
                           order=_SIM09["order"], reference="both"):
    """Fig. sim09 (§5.2): interruption near the dynamic threshold (``CASES["sim09"]``)."""
    return interrupted_ramp_data(zeta, eps, gamma0, x0, gamma_M, digits, order, reference)


fig_interruption_below = make_figure(interruption_below_data, plot_interrupted_ramp, "Fig. sim06",
                                     name="fig_interruption_below")
fig_interruption_near = make_figure(interruption_near_data, plot_interrupted_ramp, "Fig. sim09",
                                    name="fig_interruption_near")


# --------------------------------------------------------------------------
# transient after an interruption vs ε
# --------------------------------------------------------------------------
def transient_after_interruption_data(gamma_M=0.5, zeta=0.5, gamma0=1e-4, x0=0.5, digits=40):
    """Transient time after an interruption at γ_M < γ_dt against the ramp rate ε (§4.2, §6).

    :func:`clarinet_core.experiments.cases.transient_vs_eps` (the numbers of
    ledger row C25): simulations at ``digits`` digits and the recipe of
    :func:`clarinet_core.predict_envelope`, counted from n = M.
    """
    P = {**X.CASES["transient_vs_eps"], "gamma_M": gamma_M, "zeta": zeta, "gamma0": gamma0,
         "x0": x0, "digits": digits}
    return dict(result=X.transient_vs_eps(**P), params=P)


def plot_transient_after_interruption(data, ax=None):
    """Draw :func:`transient_after_interruption_data`: simulation (points),
    prediction (line), ramp length M (grey, for contrast).

    Returns
    -------
    (fig, ax)
    """
    r, P = data["result"], data["params"]
    fig, ax = axes_for(ax, width=6.5, height=3.8, margins=dict(left=0.12, bottom=0.14))
    ax.semilogx(r["eps"], r["observed"], "o", color=COLORS["sim"], label="simulation (transient)")
    ax.semilogx(r["eps"], r["predicted"], "-", color=COLORS["prediction"],
                label="prediction (recipe, Eq. (28))")
    ax.semilogx(r["eps"], r["M"], "s--", color=COLORS["static"], ms=4,
                label="ramp length M (for contrast)")
    ax.set_yscale("log")
    ax.set_xlabel("ramp rate ε")
    ax.set_ylabel("iterations")
    ax.set_title(fr"interruption at $\gamma_M$ = {P['gamma_M']:g} ($\zeta$ = {P['zeta']:g}, {P['digits']} digits)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    return fig, ax


fig_transient_after_interruption = make_figure(
    transient_after_interruption_data, plot_transient_after_interruption,
    "transient after an interruption vs ε (§4.2, §6)")


#: the explorers of this module at their start, timed by ``make benchmark``:
#: (name, figure function, keyword arguments, ``"analytic"`` or ``"simulation"``)
BENCHMARK_CASES = [
    ("Fig. sim06 (explorer default)", fig_interruption_below,
     dict(gamma_M=0.6, eps=0.01), "simulation"),
    ("Fig. sim09 (explorer default)", fig_interruption_near,
     dict(gamma_M=0.9, eps=0.005, reference="accurate"), "simulation"),
    ("Transient vs ε (explorer default)", fig_transient_after_interruption,
     {"gamma_M": 0.5}, "simulation"),
]


def save_readme_figure(path="docs/readme_figure.png", dpi=90):
    """Draw the README's figure (Fig. sim09 of the article, with the invariant
    curve to working precision) and save it to ``path``.

    Regenerate with ``make readme-figure``.
    """
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    fig = fig_interruption_near()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path
