"""Figures of chapters 7–10 (§4, §5): the recipe and the three examples.

* :func:`fig_algo` — Fig. algo, the flowchart of the recipe, drawn with
  matplotlib patches (optionally highlighting the branches that
  :func:`clarinet_core.predict_envelope` takes for given parameters);
* :func:`fig_recipe` — the predicted envelope of an interrupted ramp, by
  phase (explicit iterations, growing phase, static phase);
* :func:`fig_interrupted` — Figs. sim06 / sim09: simulation at high
  precision, actual envelope and prediction; :func:`fig_sim06` and
  :func:`fig_sim09` hold the article's two parameter sets;
* :func:`fig_sim_noise` — Fig. sim-noise: noise on γ_n, √B as prediction.

Helpers :func:`interrupted_case` (all the numbers behind Figs. sim06/sim09)
and :func:`attack_audio` (the transient as sound) are shared by the
notebooks and the explorers.
"""
from __future__ import annotations

import math
from functools import lru_cache

import matplotlib.patches as mpatches
import numpy as np

import clarinet_core as cc
from clarinet_core.audio import audio_player
from clarinet_core.noise import log_B_gamma_noise
from ._style import COLORS, new_figure

__all__ = ["fig_algo", "fig_recipe", "fig_interrupted", "fig_sim06",
           "fig_sim09", "fig_sim_noise", "interrupted_case",
           "series_reference_mp", "accurate_reference", "attack_audio", "noisy_runs",
           "BENCHMARK_CASES"]

LN10 = math.log(10.0)
#: log10 amplitude above which the (linear) prediction is not drawn
PRED_CLIP = 0.0


# --------------------------------------------------------------------------
# data
# --------------------------------------------------------------------------
def series_reference_mp(zeta, eps, gamma_nodes, gamma_M, M, digits, order=8):
    """The article's reference at ``digits`` digits: the ``order``-term series
    φ_ε(γ_n) for n <= M, x*(γ_M) after (:func:`clarinet_core.reference_curve`).

    Parameters
    ----------
    gamma_nodes : sequence
        The simulated γ_n (from :func:`clarinet_core.simulate`); only its
        first value and length are used.
    """
    return cc.reference_curve(zeta, eps, float(gamma_nodes[0]), len(gamma_nodes) - 1,
                              gamma_M=gamma_M, method="series", order=order,
                              digits=int(digits))


def accurate_reference(zeta, eps, gamma0, N, gamma_M, M, digits, order=8):
    """Invariant orbit to working precision for n <= M, x*(γ_M) after
    (:func:`clarinet_core.reference_curve` with ``method="accurate"``)."""
    return cc.reference_curve(zeta, eps, gamma0, N, gamma_M=gamma_M,
                              method="accurate", order=order, digits=digits)


@lru_cache(maxsize=16)
def _case(zeta, eps, gamma0, x0, gamma_M, digits, order, n_after, refs):
    M = cc.interruption_index(eps, gamma0, gamma_M)
    N = M + n_after
    g, x = cc.simulate(zeta, eps, gamma0, x0, N, gamma_M=gamma_M, digits=digits)
    pred = cc.predict_envelope(zeta, eps, gamma0, x0, gamma_M, n_iter=N,
                               digits=digits, order=order)
    out = dict(M=M, N=N, n=np.arange(N + 1), gamma=np.asarray(g, float),
               x=np.asarray(x, float) if digits else x, pred=pred)
    if "series" in refs:
        # float64 rounding of the series (~1e-18) only matters when the
        # envelope gets near it: evaluate at working precision only then
        tiny = float(np.min(pred.log10_w[pred.N_lin:M + 1])) < -13
        ref = cc.reference_curve(zeta, eps, gamma0, N, gamma_M=gamma_M, method="series",
                                 order=order, digits=digits if (digits and tiny) else None)
        out["w_series"] = cc.actual_envelope(x, ref)
        out["ref_series"] = np.asarray(ref, float)
    if "accurate" in refs:
        ref = accurate_reference(zeta, eps, gamma0, N, gamma_M, M, digits, order)
        out["w_accurate"] = cc.actual_envelope(x, ref)
        out["ref_accurate"] = np.asarray(ref, float)
    return out


def interrupted_case(zeta=0.5, eps=0.01, gamma0=1e-4, x0=0.5, gamma_M=0.6,
                     digits=60, order=8, n_after=80, reference="both"):
    """Simulation, actual envelope(s) and prediction of an interrupted ramp.

    Parameters
    ----------
    zeta, eps, gamma0, x0, gamma_M : float
        The ramp of Eq. (Gamma_prof).
    digits : int or None
        Working precision of the simulation (None: float64).
    order : int
        Terms of the invariant-curve series.
    n_after : int
        Iterations simulated after n = M.
    reference : {"series", "accurate", "both"}
        Reference(s) of the actual envelope: the ``order``-term series (the
        article's choice) and/or the invariant orbit to working precision.

    Returns
    -------
    dict with keys M, N, n, gamma, x (float64), pred (:class:`clarinet_core.Prediction`),
    and ``w_series``/``ref_series``, ``w_accurate``/``ref_accurate`` (float64).
    The result is cached: do not modify the arrays.
    """
    if reference not in ("series", "accurate", "both"):
        raise ValueError(f"reference = {reference!r} must be 'series', 'accurate' or 'both'")
    refs = ("series", "accurate") if reference == "both" else (reference,)
    digits = None if digits is None else int(digits)
    return _case(float(zeta), float(eps), float(gamma0), float(x0),
                 float(gamma_M), digits, int(order), int(n_after), refs)


def attack_audio(zeta=0.5, eps=0.01, gamma0=1e-4, x0=0.5, gamma_M=0.6,
                 sigma=0.0, digits=60, n_plateau=450, seed=1, **_ignored):
    """The simulated attack as an embedded WAV player (:func:`clarinet_core.audio.audio_player`).

    The ramp of Eq. (Gamma_prof) followed by ``n_plateau`` iterations at γ_M
    (each iteration lasts τ = 3.38 ms: l = 0.58 m, c = 343 m/s).  Extra
    keyword arguments (from an explorer) are ignored.
    """
    M = cc.interruption_index(eps, gamma0, gamma_M)
    _, x = cc.simulate(zeta, eps, gamma0, x0, M + int(n_plateau), gamma_M=gamma_M,
                       sigma=sigma, digits=digits, seed=seed)
    return audio_player(x)


# --------------------------------------------------------------------------
# Fig. algo
# --------------------------------------------------------------------------
def _box(ax, xy, text, w=0.42, h=0.08, kind="process", on=False):
    x, y = xy
    fc = {"process": "#eef3fb", "decision": "#fff4e0", "end": "#e9f5e9"}[kind]
    ec = COLORS["prediction"] if on else "0.3"
    style = "round4,pad=0.012" if kind == "decision" else "round,pad=0.012"
    patch = mpatches.FancyBboxPatch((x - w / 2, y - h / 2), w, h, boxstyle=style,
                                    fc=fc, ec=ec, lw=2.2 if on else 1.0)
    ax.add_patch(patch)
    ax.text(x, y, text, ha="center", va="center", fontsize=8.2)
    return patch


def _arrow(ax, p, q, text=None, on=False, rad=0.0, tx=None):
    color = COLORS["prediction"] if on else "0.25"
    ax.annotate("", xy=q, xytext=p,
                arrowprops=dict(arrowstyle="-|>", color=color, lw=2.0 if on else 1.0,
                                connectionstyle=f"arc3,rad={rad}", shrinkA=0, shrinkB=0))
    if text:
        mx, my = ((p[0] + q[0]) / 2, (p[1] + q[1]) / 2) if tx is None else tx
        ax.text(mx, my, text, fontsize=7.8, color=color, ha="center", va="center",
                bbox=dict(fc="white", ec="none", pad=0.5))


def fig_algo(zeta=0.5, eps=0.01, gamma0=1e-4, x0=0.5, gamma_M=0.6, sigma=0.0,
             digits=60, highlight=True):
    """Fig. algo: the recipe for the envelope of an interrupted ramp (§4).

    With ``highlight`` the path taken by :func:`clarinet_core.predict_envelope`
    for the given parameters is drawn in red and the computed N_lin and M are
    written in the boxes.

    Returns
    -------
    matplotlib.figure.Figure
    """
    p = None
    if highlight:
        p = cc.predict_envelope(zeta, eps, gamma0, x0, gamma_M, sigma=sigma,
                                digits=digits)
    noise = p is not None and p.growing_branch == "rec-noise"
    e141 = p is not None and p.static_branch == "eq141"
    on = p is not None
    fig, ax = new_figure(width=7.0, height=8.2)
    fig.set_layout_engine("none")
    ax.set_position([0.01, 0.01, 0.98, 0.95])
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.axis("off")
    X, L, R = 0.5, 0.24, 0.76
    y = [0.95, 0.83, 0.70, 0.57, 0.44, 0.31, 0.18, 0.06]
    nl = f" = {p.N_lin}" if on else ""
    mm = f" = {p.M}" if on else ""
    _box(ax, (X, y[0]), r"start: $\gamma_0$, $x_0$, $\varepsilon$, $\gamma_M$, noise $\sigma$ / precision $a$",
         w=0.62, kind="end", on=on)
    _box(ax, (X, y[1]), r"explicit iteration $x_n = G(x_{n-1},\gamma_n)$, $w_n = x_n-\varphi_\varepsilon(\gamma_n)$"
         "\n(Eq. 10)", w=0.62, on=on)
    _box(ax, (X, y[2]), r"$|w_n| < \varepsilon$ and $\gamma_n > \gamma_{ss}$ ?", w=0.5,
         kind="decision", on=on)
    _box(ax, (X, y[3]), r"noise / limited precision dominates at $\gamma_M$ ?", w=0.56,
         kind="decision", on=on)
    _box(ax, (L, y[4]), "$\\tilde w^-(\\gamma)$ from $w_{N_{lin}}$\n(Eq. WfunctionPl)",
         w=0.36, h=0.08, on=on and not noise)
    _box(ax, (R, y[4]), "$\\tilde w^-(\\gamma)$ from $\\sigma$\n(Eq. rec-noise)",
         w=0.36, h=0.08, on=on and noise)
    _box(ax, (X, y[5]), r"at $n = M$" + mm + r": $\tilde w^-(\gamma_M) \ll |\varphi_\varepsilon(\gamma_M) - x^*(\gamma_M)|$ ?",
         w=0.66, kind="decision", on=on)
    _box(ax, (L, y[6]), "$w^+_M = \\tilde w^-(\\gamma_M) + \\varphi_\\varepsilon - x^*$\n(Eq. 14)",
         w=0.40, h=0.08, on=on and not e141)
    _box(ax, (R, y[6]), "$w^+_M = \\varphi_\\varepsilon(\\gamma_M) - x^*(\\gamma_M)$\n(Eq. 141)",
         w=0.40, h=0.08, on=on and e141)
    _box(ax, (X, y[7]), r"static phase: $\tilde w^+_n = |w^+_M\,G'(x^*(\gamma_M))^{n-M}|$ (Eq. 1)",
         w=0.7, kind="end", on=on)
    h2 = 0.04
    _arrow(ax, (X, y[0] - h2), (X, y[1] + h2), on=on)
    _arrow(ax, (X, y[1] - 0.04), (X, y[2] + h2), on=on)
    # loop back: no
    _arrow(ax, (X + 0.25, y[2]), (X + 0.31, y[1] - 0.01), "no: $n+1$", on=on, rad=0.5,
           tx=(0.9, (y[1] + y[2]) / 2))
    _arrow(ax, (X, y[2] - h2), (X, y[3] + h2), "yes: $N_{lin}$" + nl, on=on, tx=(X + 0.12, (y[2] + y[3]) / 2))
    _arrow(ax, (X - 0.2, y[3] - h2), (L, y[4] + 0.04), "no", on=on and not noise)
    _arrow(ax, (X + 0.2, y[3] - h2), (R, y[4] + 0.04), "yes", on=on and noise)
    _arrow(ax, (L, y[4] - 0.04), (X - 0.2, y[5] + h2), on=on and not noise)
    _arrow(ax, (R, y[4] - 0.04), (X + 0.2, y[5] + h2), on=on and noise)
    _arrow(ax, (X - 0.2, y[5] - h2), (L, y[6] + 0.04), "no", on=on and not e141)
    _arrow(ax, (X + 0.2, y[5] - h2), (R, y[6] + 0.04), "yes", on=on and e141)
    _arrow(ax, (L, y[6] - 0.04), (X - 0.2, y[7] + h2), on=on and not e141)
    _arrow(ax, (R, y[6] - 0.04), (X + 0.2, y[7] + h2), on=on and e141)
    if on:
        ax.set_title(fr"path for $\zeta$={zeta:g}, $\varepsilon$={eps:g}, $\gamma_0$={gamma0:g}, "
                     fr"$x_0$={x0:g}, $\gamma_M$={gamma_M:g}, $\sigma$={sigma:.0e}", fontsize=9,
                     color=COLORS["prediction"])
    return fig


def fig_recipe(zeta=0.5, eps=0.01, gamma0=1e-4, x0=0.5, gamma_M=0.6, sigma=0.0,
               digits=60):
    """Predicted envelope log10 w̃_n of an interrupted ramp, by phase (§4).

    Returns
    -------
    matplotlib.figure.Figure
        Lines: explicit |w_n| (n < N_lin), w̃⁻ (N_lin <= n <= M), w̃⁺ (n > M).
    """
    p = cc.predict_envelope(zeta, eps, gamma0, x0, gamma_M, sigma=sigma, digits=digits)
    lw = p.log10_w
    fig, ax = new_figure(width=7.0, height=3.8)
    a, b = p.N_lin, p.M
    ax.plot(p.n[:a + 1], lw[:a + 1], "k.-", lw=0.8, label="explicit iterations (Eq. 10)")
    ax.plot(p.n[a:b + 1], lw[a:b + 1], color=COLORS["prediction"], lw=2,
            label=fr"$\tilde w^-$ ({p.growing_branch})")
    tail = np.arange(b + 1, len(lw))
    keep = tail[lw[tail] <= 0.5]
    ax.plot(np.r_[b, keep], np.r_[lw[b], lw[keep]], color="tab:blue", lw=2,
            label=fr"$\tilde w^+$ (Eq. 1), $w^+_M$ from {p.static_branch.replace('eq', 'Eq. ')}")
    ax.axvline(a, color="0.6", ls=":", lw=1)
    ax.axvline(b, color="0.6", ls="--", lw=1)
    ax.set_ylim(max(np.min(lw[a:b + 1]) - 2, -80), 1)
    ax.text(a, 0.9, r" $N_{lin}$", va="top", fontsize=9)
    ax.text(b, 0.9, r" $M$", va="top", fontsize=9)
    ax.set_xlim(0, keep[-1] + 5 if keep.size else b + 5)
    ax.set_xlabel("iteration $n$")
    ax.set_ylabel(r"$\log_{10}\tilde w_n$")
    ax.set_title(fr"$N_{{lin}}$={p.N_lin}, M={p.M}, $\sigma_{{eff}}$={p.sigma_eff:.1e}", fontsize=10)
    ax.legend(fontsize=8, loc="lower right")
    return fig


# --------------------------------------------------------------------------
# Figs. sim06 / sim09
# --------------------------------------------------------------------------
def fig_interrupted(zeta=0.5, eps=0.01, gamma0=1e-4, x0=0.5, gamma_M=0.6,
                    digits=60, order=8, reference="series", n_after=80):
    """Interrupted ramp: (a) x_n and the envelope ±, (b) log10 amplitudes (§5.1–5.2).

    Parameters
    ----------
    zeta, eps, gamma0, x0, gamma_M : float
        Ramp of Eq. (Gamma_prof).
    digits : int
        Working precision of the simulation ("unlimited precision").
    order : int
        Terms of the invariant-curve series.
    reference : {"series", "accurate", "both"}
        Reference(s) of the actual envelope (see :func:`interrupted_case`).
    n_after : int
        Iterations shown after n = M.

    Returns
    -------
    matplotlib.figure.Figure
        ``axes[0]``: x_n (dots), reference (φ_ε then x*), reference ± w̃;
        ``axes[1]``: log10 |w_n| (one dot series per reference, series first),
        log10 w̃_n (red line, drawn up to log10 w̃ = 0).
    """
    c = interrupted_case(zeta, eps, gamma0, x0, gamma_M, digits, order, n_after,
                         reference)
    p, n, M = c["pred"], c["n"], c["M"]
    lw = p.log10_w
    show = lw <= PRED_CLIP
    show[:p.N_lin] = False
    ref = c["ref_accurate"] if reference == "accurate" else c["ref_series"]
    fig, (a, b) = new_figure(2, 1, width=7.0, height=6.6, sharex=True)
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
    a.set_title(fr"(a)  $\zeta$={zeta:g}, $\varepsilon$={eps:g}, $\gamma_M$={gamma_M:g}, "
                fr"$\gamma_0$={gamma0:g}, $x_0$={x0:g}, {digits} digits", fontsize=10)
    floor = -(digits if digits else 17) - 2
    with np.errstate(divide="ignore"):
        if "w_series" in c and reference in ("series", "both"):
            ws = np.log10(c["w_series"])
            b.plot(n, np.maximum(ws, floor), ".", ms=3.5,
                   color="0.55" if reference == "both" else COLORS["sim"],
                   label=fr"$|x_n-\varphi_\varepsilon|$, {order}-term series")
        if "w_accurate" in c and reference in ("accurate", "both"):
            wa = np.log10(c["w_accurate"])
            b.plot(n, np.maximum(wa, floor), "o", ms=2.8, mfc="none", color=COLORS["sim"],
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
    return fig


def fig_sim06(zeta=0.5, eps=0.01, gamma0=1e-4, x0=0.5, gamma_M=0.6, digits=60,
              order=8, reference="series"):
    """Fig. sim06: interruption below the dynamic threshold (§5.1)."""
    return fig_interrupted(zeta, eps, gamma0, x0, gamma_M, digits, order, reference)


def fig_sim09(zeta=0.5, eps=0.005, gamma0=1e-4, x0=0.5, gamma_M=0.9, digits=60,
              order=8, reference="both"):
    """Fig. sim09: interruption near the dynamic threshold (§5.2)."""
    return fig_interrupted(zeta, eps, gamma0, x0, gamma_M, digits, order, reference)


# --------------------------------------------------------------------------
# Fig. sim-noise
# --------------------------------------------------------------------------
@lru_cache(maxsize=16)
def _noisy(zeta, eps, gamma0, x0, n_iter, sigma, seed, n_runs):
    g, x1 = cc.simulate(zeta, eps, gamma0, x0, n_iter, sigma=sigma, seed=seed,
                        noise_on="gamma")
    _, X = cc.simulate_ensemble(zeta, eps, gamma0, x0, n_iter, n_runs, sigma=sigma,
                                seed=seed + 1, noise_on="gamma")
    phi = np.asarray(cc.invariant_curve(g, zeta, eps, 8), float)
    return g, x1, X, phi


def noisy_runs(zeta=0.5, eps=0.01, gamma0=0.1, x0=0.5, sigma=1e-4, seed=1,
               n_runs=20, gamma_end=0.98):
    """One seeded noisy run (seed) and an ensemble (seed+1), noise on γ_n (§5.3).

    Returns
    -------
    gamma, x_one, X_ensemble, phi : ndarrays (cached: do not modify)
        Nominal γ_n, the run, the ensemble (n_runs, N+1), 8-term φ_ε(γ_n).
    """
    if not sigma > 0:
        raise ValueError(f"sigma = {sigma!r} must be > 0")
    N = int(math.floor((min(gamma_end, 1.0) - gamma0) / eps))
    if N < 2:
        raise ValueError(f"gamma_end = {gamma_end} leaves fewer than 2 iterations")
    return _noisy(float(zeta), float(eps), float(gamma0), float(x0), N,
                  float(sigma), int(seed), int(n_runs))


def fig_sim_noise(zeta=0.5, eps=0.01, gamma0=0.1, x0=0.5, sigma=1e-4, seed=1,
                  n_runs=20, gamma_end=0.98, show_gamma_noise=True):
    """Fig. sim-noise: linear ramp with noise on γ_n, √B (Eq. bngstwn1) as prediction.

    Returns
    -------
    matplotlib.figure.Figure
        ``axes[0]``: x_n of one run, φ_ε, φ_ε ± √B;
        ``axes[1]``: log10 |w_n| of the run (dots), the ensemble's 10–90 %
        band (fill), log10 √B (Eq. bngstwn1, red) and, optionally, √B_γ.
    """
    g, x1, X, phi = noisy_runs(zeta, eps, gamma0, x0, sigma, seed, n_runs, gamma_end)
    n = np.arange(g.size)
    e = float(eps)
    ok = (g > cc.GAMMA_ST) & (g <= 1 - e)
    lBs = np.full(g.size, np.nan)
    lBs[ok] = np.asarray(cc.log_B_simplified(g[ok], zeta, e, sigma)) / 2 / LN10
    lBs[lBs > PRED_CLIP] = np.nan
    fig, (a, b) = new_figure(2, 1, width=7.0, height=6.6, sharex=True)
    a.plot(n, x1, ".", color=COLORS["sim"], ms=3, label=f"$x_n$ (one run, seed {seed})")
    a.plot(n, phi, "--", color=COLORS["invariant"], lw=0.8, label=r"$\varphi_\varepsilon(\gamma_n)$")
    a.plot(n, phi + 10 ** lBs, color=COLORS["prediction"], lw=1.2, label=r"$\varphi_\varepsilon\pm\sqrt{B}$")
    a.plot(n, phi - 10 ** lBs, color=COLORS["prediction"], lw=1.2)
    a.set_ylim(-0.6, 0.6)
    a.set_ylabel("$x_n$")
    a.legend(fontsize=8, loc="upper left")
    a.set_title(fr"(a)  $\zeta$={zeta:g}, $\varepsilon$={e:g}, $\gamma_0$={gamma0:g}, "
                fr"$x_0$={x0:g}, $\sigma$={sigma:.1e} on $\gamma_n$", fontsize=10)
    with np.errstate(divide="ignore"):
        lw1 = np.log10(np.abs(x1 - phi))
        LW = np.log10(np.abs(X - phi[None, :]))
    lo, hi = np.percentile(LW, [10, 90], axis=0)
    b.fill_between(n, lo, hi, color=COLORS["noise"], alpha=0.3, lw=0,
                   label=f"10–90 % of {n_runs} runs")
    b.plot(n, lw1, ".", color=COLORS["sim"], ms=3.5, label=f"$|x_n-\\varphi_\\varepsilon|$, seed {seed}")
    b.plot(n, lBs, color=COLORS["prediction"], lw=1.8, label=r"$\sqrt{B}$ (Eq. bngstwn1)")
    if show_gamma_noise:
        okg = ok & (g <= 1 - 2 * e)
        lBg = np.full(g.size, np.nan)
        lBg[okg] = np.asarray(log_B_gamma_noise(g[okg], zeta, e, gamma0, sigma)) / 2 / LN10
        lBg[lBg > PRED_CLIP] = np.nan
        b.plot(n, lBg, "--", color=COLORS["noise"], lw=1.5,
               label=r"$\sqrt{B_\gamma}$ (noise on $\gamma$, ch. 6)")
    n_st = int(np.searchsorted(g, cc.GAMMA_ST))
    b.axvline(n_st, color="0.7", lw=0.8)
    b.text(n_st, 0.6, r" $\gamma_{st}$", fontsize=9, color="0.4")
    b.set_ylim(max(math.log10(sigma) - 4, -20), 1.0)
    b.set_xlim(0, n[-1])
    b.set_xlabel("iteration $n$")
    b.set_ylabel(r"$\log_{10}$ amplitude")
    b.set_title("(b)", fontsize=10, loc="left")
    b.legend(fontsize=8, loc="lower right")
    return fig


BENCHMARK_CASES = [
    ("Fig. algo (static, highlighted path)", fig_algo, {}, "simulation"),
    ("Recipe prediction (explorer default)", fig_recipe,
     dict(gamma_M=0.6, eps=0.01, sigma=1e-40), "simulation"),
    ("Fig. sim06 (explorer default)", fig_sim06, dict(gamma_M=0.6, eps=0.01), "simulation"),
    ("Fig. sim09 (explorer default)", fig_sim09,
     dict(gamma_M=0.9, eps=0.005, reference="accurate"), "simulation"),
    ("Fig. sim-noise (explorer default)", fig_sim_noise,
     dict(sigma=1e-4, eps=0.01, n_runs=20), "simulation"),
]
