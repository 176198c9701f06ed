"""Figures of the chapter "The map and a real simulator" (openwind).

Data functions (the named cases ``openwind_*`` of
:mod:`clarinet_core.experiments.cases`, computed once; every openwind run is also
cached on disk by :func:`clarinet_core.experiments.openwind.run`):

* :func:`convergence_data` — lossless, quasi-static case, mesh refined step
  by step, against the map and the article's prediction;
* :func:`reed_data` — the onset against the reed's resonance and Q;
* :func:`bore_data` — a clarinet-like bore, one effect switched on at a time
  (losses, radiation, reed dynamics) and all together, for several ε;
* :func:`bore_lossy_data` — the runs with losses against the lossy map and
  the lossy theory at the effective λ.

Plot functions ``plot_*(data, ..., ax=None)`` return ``(fig, ax)``;
:func:`fig_explorer` returns a Figure for :func:`clarinet_core.book.explorer.explorer`.
"""
from __future__ import annotations

import math

import numpy as np
from matplotlib.ticker import NullFormatter

import clarinet_core as cc
from clarinet_core.experiments import cases as X
from clarinet_core.experiments import openwind as td
from clarinet_core.book.figures._style import COLORS, make_figure, new_figure

__all__ = ["ZETA", "GAMMA0", "CONVERGENCE_EPS", "CONVERGENCE_MESHES",
           "CONVERGENCE_GAMMA_END", "WORK_MESH", "REED_MESH", "REED_FREQS", "REED_QS",
           "BORE_EPS", "BORE_EFFECTS", "BORE_GAMMA_END", "map_reference",
           "convergence_data", "stiff_reed_data", "reed_data", "bore_data", "bore_params",
           "bore_lossy_data", "plot_bore_lossy",
           "plot_convergence_envelopes", "plot_onset_vs_mesh", "plot_reed",
           "plot_bore_thresholds", "plot_bore_envelopes", "plot_attack",
           "fig_explorer", "BENCHMARK_CASES"]

# the parameters of the studies: the named cases of clarinet_core.experiments.cases
_CONV, _REED, _BORE = (X.CASES[k] for k in ("openwind_convergence", "openwind_reed",
                                            "openwind_bore"))
#: ζ of the studies against openwind
ZETA = _CONV["zeta"]
#: γ at the start of their ramps
GAMMA0 = _CONV["gamma0"]
#: ramp rates of the convergence study
CONVERGENCE_EPS = _CONV["eps_values"]
#: meshes of the convergence study, from coarse to fine (names of td.MESHES)
CONVERGENCE_MESHES = _CONV["meshes"]
#: γ at the end of the ramps of the convergence study
CONVERGENCE_GAMMA_END = _CONV["gamma_end"]
#: mesh of the bore study — at ε = 0.01 its lossless onset is close to the finest
#: mesh's (convergence table, glued in the chapter), at a tenth of the cost
WORK_MESH = _BORE["mesh"]
#: mesh of the reed study — openwind's time step follows the bore's mesh (CFL),
#: and the medium mesh's (1.9e-5 s) does not resolve a 20 kHz reed
#: (ω_r dt = 2.4); the fine mesh's (3.8e-6 s) does (ω_r dt = 0.48)
REED_MESH = _REED["mesh"]
#: reed resonance frequencies (Hz) and quality factors of the reed study
REED_FREQS = _REED["freqs"]
#: quality factors of the reed study, one per resonance frequency
REED_QS = _REED["qs"]
#: ramp rates and effects of the clarinet-like bore
BORE_EPS = _BORE["eps_values"]
#: the effects of the bore study, added one at a time
BORE_EFFECTS = _BORE["effects"]
#: γ at the end of the ramps of the bore study
BORE_GAMMA_END = _BORE["gamma_end"]
_EFFECT_LABELS = {"lossless": "lossless, open, quasi-static reed",
                  "losses": "+ visco-thermal losses (diffrepr)",
                  "radiation": "+ unflanged radiating end",
                  "reed": "+ openwind's clarinet reed",
                  "all": "all three"}
_EFFECT_COLORS = {"lossless": "k", "losses": "tab:blue", "radiation": "tab:orange",
                  "reed": "tab:green", "all": "tab:purple"}


_mesh = X.openwind_mesh

# --------------------------------------------------------------------------
# data: the named cases of clarinet_core.experiments.cases (computed once)
# --------------------------------------------------------------------------
#: the map and the article's prediction, measured like openwind
map_reference = X.openwind_map_reference
#: convergence study (lossless, quasi-static reed, mesh refined)
convergence_data = X.openwind_convergence
#: the converged case with a stiffer reed
stiff_reed_data = X.openwind_stiff_reed
#: onset against the reed's resonance and Q
reed_data = X.openwind_reed
#: RunParams of one effect of the clarinet-like bore
bore_params = X.openwind_bore_params
#: clarinet-like bore, one effect at a time
bore_data = X.openwind_bore
#: the runs with losses against the lossy map and theory at the effective λ
bore_lossy_data = X.openwind_bore_lossy


# --------------------------------------------------------------------------
# plots
# --------------------------------------------------------------------------
def _ax(ax, width=6.8, height=4.0):
    if ax is None:
        return new_figure(width=width, height=height)
    return ax.figure, ax


def plot_convergence_envelopes(data, eps=0.01, ax=None):
    """Envelope :math:`|x - φ_ε|` per round trip against γ: every mesh, the map, the
    prediction (Eq. (24) of the article via :func:`clarinet_core.predict_envelope`)."""
    fig, ax = _ax(ax)
    ref = data["maps"][eps]
    cmap = __import__("matplotlib").colormaps["viridis"]
    meshes = data["meshes"]
    for i, m in enumerate(meshes):
        r = data["runs"][(eps, m)]
        l, o = td.MESHES[m]
        lab = f"openwind {m}" + ("" if l is None else f" (elements {l:g} m, order {o})")
        ax.semilogy(r.env_gamma, r.env_w, color=cmap(i / max(len(meshes) - 1, 1)),
                    lw=1.2, label=lab)
    g, w = ref["env"]
    ax.semilogy(g, w, color=COLORS["sim"], lw=2.5, label="map (every phase)")
    pg, pw = ref["pred"]
    ax.semilogy(pg, pw, color=COLORS["prediction"], ls="--", lw=1.5,
                label="prediction (recipe of chapter 7)")
    ax.axvline(cc.GAMMA_ST, color=COLORS["static"], lw=0.8)
    ax.set_ylim(max(1e-12, 0.3 * float(np.min(w))), 3)
    ax.set_xlabel("γ")
    ax.set_ylabel("max over a round trip of |x − $\\varphi_\\varepsilon$(γ)|")
    ax.set_title(f"Lossless, perfectly open, quasi-static reed, ε = {eps:g}")
    ax.legend(fontsize=8, loc="lower left")
    return fig, ax


def _mesh_label(l_ele, order):
    return "auto" if l_ele is None else f"{l_ele:g} m, {order}"


def plot_onset_vs_mesh(data, ax=None):
    """Onset γ against the bore's degrees of freedom, per ε, with the map: the
    refinement sequence (:data:`clarinet_core.experiments.cases.MESH_SEQUENCE`) as a
    line, openwind's automatic mesh as a lone marker; each point is labelled by
    its element length and order."""
    fig, ax = _ax(ax)
    seq = [m for m in X.MESH_SEQUENCE if m in data["meshes"]]
    for eps, color in zip(data["eps"], ("tab:blue", "tab:red", "tab:green")):
        rows = {r["mesh"]: r for r in data["rows"] if r["eps"] == eps}
        line = [rows[m] for m in seq]
        ax.semilogx([r["n_dof"] for r in line], [r["onset"] for r in line], "o-",
                    color=color, label=f"openwind, ε = {eps:g}")
        if "default" in rows:
            r = rows["default"]
            ax.semilogx([r["n_dof"]], [r["onset"]], "s", color=color, mfc="none")
            ax.annotate("auto", (r["n_dof"], r["onset"]), fontsize=8, xytext=(4, 2),
                        textcoords="offset points", color=color)
        for k, r in enumerate(line):  # the finest mesh's label to the left: it stays in the axes
            last = k == len(line) - 1 and len(line) > 1
            ax.annotate(_mesh_label(r["l_ele"], r["order"]), (r["n_dof"], r["onset"]),
                        fontsize=8, xytext=(-3 if last else 3, -9),
                        textcoords="offset points", ha="right" if last else "left",
                        color=color)
        ref = data["maps"][eps]
        ax.axhline(ref["onset_signal"], color=color, ls="--", lw=1,
                   label=f"map, ε = {eps:g}")
        ax.axhline(ref["gamma_dt"], color=color, ls=":", lw=1,
                   label=f"article's $\\gamma_{{dt}}$, ε = {eps:g}")
    ax.axhline(cc.GAMMA_ST, color=COLORS["static"], lw=0.8)
    ax.set_xlabel("degrees of freedom of the bore")
    ax.set_ylabel("onset γ (|p| > 0.2)")
    ax.legend(fontsize=8)
    return fig, ax


def plot_reed(data, ax=None):
    """Onset γ against the reed's resonance frequency, one line per Q."""
    fig, ax = _ax(ax)
    for i, q in enumerate(data["qs"]):
        ax.semilogx(np.array(data["freqs"]) / 1e3, data["onset"][i], "o-",
                    label=f"Q = {q:g}")
    ax.axhline(data["map"]["onset_signal"], color="k", ls="--", lw=1,
               label="map (quasi-static limit)")
    ax.axhline(cc.GAMMA_ST, color=COLORS["static"], lw=0.8)
    ax.set_xlabel("reed resonance $\\omega_r$/2π (kHz)")
    ax.set_ylabel("onset γ")
    ax.set_title(f"Lossless open bore, κ = {data['kappa']:g}, ε = {data['eps']:g}")
    ax.legend(fontsize=8)
    return fig, ax


def plot_bore_thresholds(data, ax=None):
    """Dynamic threshold (onset γ) against ε for each effect, with the
    article's lossless prediction and the map."""
    fig, ax = _ax(ax)
    eps = np.array(data["eps"])
    for e in data["effects"]:
        ax.semilogx(eps, data["onset"][e], "o-", color=_EFFECT_COLORS[e],
                    label=_EFFECT_LABELS[e])
    ax.semilogx(eps, data["onset_map"], "k--", lw=1, label="map (same criterion)")
    ax.semilogx(eps, data["gamma_dt"], "k:", lw=1, label="article's $\\gamma_{dt}$ (no noise)")
    ax.axhline(cc.GAMMA_ST, color=COLORS["static"], lw=0.8)
    ax.set_xlabel("ε (per round trip)")
    ax.set_ylabel("onset γ (|p| > 0.2)")
    ax.legend(fontsize=8)
    return fig, ax


def plot_bore_lossy(data, effect="losses", ax=None):
    """Onset γ against ε: openwind with ``effect`` (losses) and without, the
    lossless and the lossy map (same criterion), and the lossless and lossy
    theories (γ_dt, noiseless) at the effective λ of :func:`bore_lossy_data`."""
    fig, ax = _ax(ax)
    eps = np.array(data["eps"])
    c = _EFFECT_COLORS[effect]
    lam = data["lam"][effect]
    ax.semilogx(eps, data["openwind_lossless"], "o-", color="k",
                label=_EFFECT_LABELS["lossless"])
    ax.semilogx(eps, data["lossless"]["map"], "k--", lw=1, label="map, λ = 1")
    ax.semilogx(eps, data["lossless"]["gamma_dt"], "k:", lw=1.2,
                label="theory $\\gamma_{dt}$, λ = 1")
    ax.semilogx(eps, data["openwind"][effect], "o-", color=c, label=_EFFECT_LABELS[effect])
    ax.semilogx(eps, data["lossy"][effect]["map"], "s--", color=c, lw=1, mfc="none",
                label=f"lossy map, λ = {lam:.4f}")
    ax.semilogx(eps, data["lossy"][effect]["gamma_dt"], "^:", color=c, lw=1.2, mfc="none",
                label=f"lossy theory $\\gamma_{{dt}}$, λ = {lam:.4f}")
    ax.set_xlabel("ε (per round trip)")
    ax.set_xticks(eps)
    ax.set_xticklabels([f"{e:g}" for e in eps])
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_ylabel("onset γ (|p| > 0.2) or $\\gamma_{dt}$")
    ax.legend(fontsize=8, ncol=2, loc="lower center")
    lo = np.nanmin([np.nanmin(data["lossless"]["gamma_dt"]),
                    np.nanmin(data["lossy"][effect]["gamma_dt"])])
    hi = np.nanmax([np.nanmax(data["openwind"][effect]),
                    np.nanmax(data["lossy"][effect]["map"])])
    if math.isfinite(lo) and math.isfinite(hi):
        ax.set_ylim(lo - 0.6 * (hi - lo), hi + 0.1 * (hi - lo))
    return fig, ax


def plot_bore_envelopes(data, eps=0.01, ax=None):
    """Envelope :math:`|x - φ_ε|` per round trip for each effect, against the
    lossless prediction."""
    fig, ax = _ax(ax)
    for e in data["effects"]:
        r = data["runs"][(e, eps)]
        ax.semilogy(r.env_gamma, r.env_w, color=_EFFECT_COLORS[e], lw=1.2,
                    label=_EFFECT_LABELS[e])
    ref = data["refs"][list(data["eps"]).index(eps)]
    pg, pw = ref["pred"]
    ax.semilogy(pg, pw, color=COLORS["prediction"], ls="--", lw=1.5,
                label="lossless prediction")
    ax.axvline(cc.GAMMA_ST, color=COLORS["static"], lw=0.8)
    ax.set_ylim(1e-7, 3)
    ax.set_xlabel("γ")
    ax.set_ylabel("max over a round trip of |x − $\\varphi_\\varepsilon$(γ)|")
    ax.set_title(f"Clarinet-like bore, ε = {eps:g}")
    ax.legend(fontsize=8, loc="lower left")
    return fig, ax


def plot_attack(run, ref=None, ax=None, window=6.0):
    """Mouthpiece pressure around the onset: openwind and the map signal.

    ``window`` is the half-width of the plotted interval, in round trips.
    """
    fig, ax = _ax(ax, height=3.2)
    tau = run.tau
    t_on = run.onset_t if math.isfinite(run.onset_t) else run.t[-1] / 2
    sel = np.abs(run.t - t_on) < window * tau
    ax.plot(run.t[sel] * 1e3, run.p[sel], color="tab:blue", lw=1, label="openwind")
    if ref is not None:
        t, g, x, p = ref["signal"]
        s2 = np.abs(t - t_on) < window * tau
        ax.plot(t[s2] * 1e3, p[s2], color="k", lw=1, ls="--", label="map")
    ax.set_xlabel("t (ms)")
    ax.set_ylabel("p / $P_{closed}$")
    ax.legend(fontsize=8)
    return fig, ax


def _explorer_data(eps=0.01, zeta=ZETA, mesh="fine", losses=False, radiation=False,
                   reed=False):
    if mesh not in td.MESHES:
        raise ValueError(f"mesh = {mesh!r} must be one of {tuple(td.MESHES)}")
    kw = {}
    if losses:
        kw["losses"] = "diffrepr"
    if radiation:
        kw["radiation"] = "unflanged"
    if reed:
        kw.update(td.CLARINET_REED)
    zeta = round(float(zeta), 2)
    r = X.openwind_run(td.RunParams(zeta=zeta, eps=eps, gamma0=GAMMA0,
                                    gamma_end=BORE_GAMMA_END, **_mesh(mesh), **kw))
    return dict(run=r, ref=map_reference(zeta, eps, GAMMA0, BORE_GAMMA_END))


def _plot_explorer(data, ax=None):
    r, ref = data["run"], data["ref"]
    if ax is None:
        fig, (a1, a2) = new_figure(2, 1, height=6.0)
    else:
        a1, a2 = ax
        fig = a1.figure
    a1.semilogy(r.env_gamma, r.env_w, color="tab:blue", label="openwind")
    g, w = ref["env"]
    a1.semilogy(g, w, "k", lw=2, label="map")
    pg, pw = ref["pred"]
    a1.semilogy(pg, pw, color=COLORS["prediction"], ls="--", label="prediction")
    a1.axvline(r.onset_gamma, color="tab:blue", lw=0.8)
    a1.axvline(ref["onset_signal"], color="k", lw=0.8)
    a1.set_ylim(max(1e-12, 0.3 * float(np.min(w))), 3)
    a1.set_xlabel("γ")
    a1.set_ylabel("|x − $\\varphi_\\varepsilon$| per round trip")
    a1.set_title(f"onset: openwind γ = {r.onset_gamma:.3f}, map γ = "
                 f"{ref['onset_signal']:.3f}", fontsize=9)
    a1.legend(fontsize=8, loc="lower left")
    plot_attack(r, ref, ax=a2)
    return fig, (a1, a2)


# the explorer's two parts (clarinet_core.book.live.LiveFigure): the runs kept
# per parameter set, the drawing redone into the kept figure
fig_explorer = make_figure(
    _explorer_data, _plot_explorer, name="fig_explorer",
    doc="""Explorer figure: openwind's envelope and pressure for one configuration,
    with the map's (same ε, ζ).  Returns a Figure.""")


#: the chapter's explorer at its start (``make benchmark``; the openwind runs
#: come from their disk cache once computed, the map reference from experiments)
BENCHMARK_CASES = [
    ("openwind: explorer default (ε = 0.01, medium mesh)", fig_explorer,
     {"eps": 0.01, "zeta": 0.5, "mesh": "medium", "losses": False, "radiation": False,
      "reed": False}, "simulation"),
]
