"""Figures of the chapter "The map and a real simulator" (openwind).

Data functions (cached with :func:`functools.lru_cache`, and every openwind
run cached on disk by :func:`clarinet_core.timedomain.run`):

* :func:`convergence_data` — lossless, quasi-static case, mesh refined step
  by step, against the map and the article's prediction;
* :func:`reed_data` — the onset against the reed's resonance and Q;
* :func:`bore_data` — a clarinet-like bore, one effect switched on at a time
  (losses, radiation, reed dynamics) and all together, for several ε.

Plot functions ``plot_*(data, ..., ax=None)`` return ``(fig, ax)``;
:func:`fig_explorer` returns a Figure for :func:`clarinet_core.explorer.explorer`.
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

import clarinet_core as cc
from clarinet_core import timedomain as td
from ._style import COLORS, new_figure

__all__ = ["ZETA", "GAMMA0", "CONVERGENCE_EPS", "CONVERGENCE_MESHES",
           "CONVERGENCE_GAMMA_END", "WORK_MESH", "REED_MESH", "REED_FREQS", "REED_QS",
           "BORE_EPS", "BORE_EFFECTS", "BORE_GAMMA_END", "map_reference",
           "convergence_data", "stiff_reed_data", "reed_data", "bore_data", "bore_params",
           "plot_convergence_envelopes", "plot_onset_vs_mesh", "plot_reed",
           "plot_bore_thresholds", "plot_bore_envelopes", "plot_attack",
           "fig_explorer"]

ZETA = 0.5
GAMMA0 = 0.1
#: ramp rates of the convergence study
CONVERGENCE_EPS = (0.01, 0.005)
#: meshes of the convergence study, from coarse to fine (names of td.MESHES)
CONVERGENCE_MESHES = ("coarse", "default", "medium", "fine", "converged")
CONVERGENCE_GAMMA_END = 0.75
#: mesh of the reed and bore studies: its onset is within 1e-3 of the
#: converged mesh at ε = 0.01 (convergence table), at a tenth of the cost
WORK_MESH = "medium"
#: mesh of the reed study: openwind's time step follows the bore's mesh (CFL),
#: and the medium mesh's (1.9e-5 s) does not resolve a 20 kHz reed
#: (ω_r dt = 2.4); the fine mesh's (3.8e-6 s) does (ω_r dt = 0.48)
REED_MESH = "fine"
#: reed resonance frequencies (Hz) and quality factors of the reed study
REED_FREQS = (20e3, 8e3, 4e3, 2e3)
REED_QS = (0.5, 2.0, 6.0)
#: ramp rates and effects of the clarinet-like bore
BORE_EPS = (0.02, 0.01, 0.005)
BORE_EFFECTS = ("lossless", "losses", "radiation", "reed", "all")
BORE_GAMMA_END = 0.8
_EFFECT_LABELS = {"lossless": "lossless, open, quasi-static reed",
                  "losses": "+ visco-thermal losses (diffrepr)",
                  "radiation": "+ unflanged radiating end",
                  "reed": "+ openwind's clarinet reed",
                  "all": "all three"}
_EFFECT_COLORS = {"lossless": "k", "losses": "tab:blue", "radiation": "tab:orange",
                  "reed": "tab:green", "all": "tab:purple"}


def _mesh(name):
    return dict(zip(("l_ele", "order"), td.MESHES[name]))


# --------------------------------------------------------------------------
# the map and the article's prediction, measured like openwind
# --------------------------------------------------------------------------
@lru_cache(maxsize=32)
def map_reference(zeta, eps, gamma0, gamma_end, length=0.5, temperature=25.0):
    """The map's side of every comparison, measured like openwind.

    Returns
    -------
    dict with
        ``signal``: (t, γ, x, p) of :func:`clarinet_core.timedomain.map_signal`;
        ``env``: its round-trip envelope of ``|x - φ_ε|``;
        ``onset_signal``: onset γ of that signal (criterion of
        :func:`clarinet_core.timedomain.onset`);
        ``onset_map``: the same criterion on the article's map from x_0 = 0
        (:func:`clarinet_core.simulate`, one sample per round trip);
        ``gamma_dt``: the article's dynamic threshold (no noise);
        ``pred``: (γ_n, |w̃_n|) of :func:`clarinet_core.predict_envelope` up to
        the end of the ramp, and ``onset_pred``: where it reaches W_MACRO.
    """
    tau = td.round_trip_time(length, temperature)
    duration = (gamma_end - gamma0) / eps * tau
    t, g, x, p = td.map_signal(zeta, eps, gamma0, duration, tau)
    env = td.round_trip_envelope(t, td.deviation(x, g, zeta, eps), tau, g)
    onset_signal = td.onset(t, p, g, tau)[1]
    n = int(round((gamma_end - gamma0) / eps))
    gm, xm = cc.simulate(zeta, eps, gamma0, 0.0, n)
    pm = np.concatenate([[0.0], np.diff(xm)])
    onset_map = td.onset(np.arange(n + 1) * tau, pm, gm, tau)[1]
    gamma_M = min(gamma_end, 1.0 - eps)
    pred = cc.predict_envelope(zeta, eps, gamma0, 0.0, gamma_M)
    keep = pred.n <= pred.M
    pg, pw = pred.gamma[keep], np.exp(pred.log_w[keep])
    k = np.nonzero((pw > cc.envelope.W_MACRO) & (pg > cc.GAMMA_ST))[0]
    if k.size and k[0] > 0:
        i = k[0]
        lw = np.log(pw[i - 1:i + 1])
        f = (math.log(cc.envelope.W_MACRO) - lw[0]) / (lw[1] - lw[0])
        onset_pred = float(pg[i - 1] + f * (pg[i] - pg[i - 1]))
    else:
        onset_pred = math.nan
    return {"signal": (t, g, x, p), "env": env, "onset_signal": onset_signal,
            "onset_map": onset_map, "gamma_dt": cc.dynamic_threshold(zeta, eps, gamma0),
            "pred": (pg, pw), "onset_pred": onset_pred, "tau": tau}


# --------------------------------------------------------------------------
# data: convergence, reed, bore
# --------------------------------------------------------------------------
@lru_cache(maxsize=4)
def convergence_data(eps_values=CONVERGENCE_EPS, meshes=CONVERGENCE_MESHES,
                     zeta=ZETA, gamma0=GAMMA0, gamma_end=CONVERGENCE_GAMMA_END):
    """Lossless, perfectly open, quasi-static reed; mesh refined step by step.

    Returns
    -------
    dict: ``runs[(eps, mesh)]`` (:class:`~clarinet_core.timedomain.Run`),
    ``maps[eps]`` (:func:`map_reference`), ``rows``: one dict per run with
    ε, mesh, l_ele, order, degrees of freedom, dt, onset γ, onset minus the
    map signal's, seconds.
    """
    runs, maps, rows = {}, {}, []
    for eps in eps_values:
        maps[eps] = ref = map_reference(zeta, eps, gamma0, gamma_end)
        for m in meshes:
            r = td.run(zeta=zeta, eps=eps, gamma0=gamma0, gamma_end=gamma_end, **_mesh(m))
            runs[(eps, m)] = r
            rows.append({"eps": eps, "mesh": m, "l_ele": r.params.l_ele,
                         "order": r.params.order, "n_dof": r.n_dof, "dt": r.dt,
                         "onset": r.onset_gamma,
                         "diff": r.onset_gamma - ref["onset_signal"],
                         "seconds": r.seconds})
    return {"runs": runs, "maps": maps, "rows": rows, "eps": eps_values,
            "meshes": meshes}


@lru_cache(maxsize=4)
def stiff_reed_data(eps=0.01, freq=60e3, zeta=ZETA, gamma0=GAMMA0, mesh="converged",
                    gamma_end=CONVERGENCE_GAMMA_END):
    """The converged lossless case with a stiffer reed (``freq`` Hz instead of
    20 kHz): how much of the residual difference to the map is the reed's.

    Returns
    -------
    dict with ``run`` and ``diff`` (onset minus the map signal's onset).
    """
    r = td.run(zeta=zeta, eps=eps, gamma0=gamma0, gamma_end=gamma_end,
               pulsation=2 * math.pi * freq, **_mesh(mesh))
    ref = map_reference(zeta, eps, gamma0, gamma_end)
    return {"run": r, "diff": r.onset_gamma - ref["onset_signal"], "freq": freq}


@lru_cache(maxsize=4)
def reed_data(freqs=REED_FREQS, qs=REED_QS, eps=0.01, zeta=ZETA, gamma0=GAMMA0,
              kappa=td.QUASI_STATIC_REED["kappa"], mesh=REED_MESH,
              gamma_end=CONVERGENCE_GAMMA_END):
    """Onset γ against the reed's resonance frequency and Q (lossless bore).

    Returns
    -------
    dict with ``freqs``, ``qs``, ``onset`` (array len(qs) × len(freqs)) and
    ``map`` (:func:`map_reference`).
    """
    on = np.full((len(qs), len(freqs)), np.nan)
    runs = {}
    for i, q in enumerate(qs):
        for j, f in enumerate(freqs):
            r = td.run(zeta=zeta, eps=eps, gamma0=gamma0, gamma_end=gamma_end,
                       kappa=kappa, pulsation=2 * math.pi * f, qfactor=q, **_mesh(mesh))
            on[i, j] = r.onset_gamma
            runs[(q, f)] = r
    return {"freqs": freqs, "qs": qs, "onset": on, "eps": eps, "kappa": kappa,
            "mesh": mesh, "runs": runs,
            "map": map_reference(zeta, eps, gamma0, gamma_end)}


def bore_params(effect, eps, zeta=ZETA, gamma0=GAMMA0, mesh=WORK_MESH,
                gamma_end=BORE_GAMMA_END):
    """:class:`~clarinet_core.timedomain.RunParams` of one bore effect."""
    kw = {"lossless": {}, "losses": {"losses": "diffrepr"},
          "radiation": {"radiation": "unflanged"}, "reed": dict(td.CLARINET_REED),
          "all": {"losses": "diffrepr", "radiation": "unflanged", **td.CLARINET_REED}}
    if effect not in kw:
        raise ValueError(f"effect = {effect!r} must be one of {tuple(kw)}")
    return td.RunParams(zeta=zeta, eps=eps, gamma0=gamma0, gamma_end=gamma_end,
                        **_mesh(mesh), **kw[effect])


@lru_cache(maxsize=4)
def bore_data(eps_values=BORE_EPS, effects=BORE_EFFECTS, zeta=ZETA, gamma0=GAMMA0):
    """Clarinet-like bore (0.5 m cylinder, radius 7 mm), one effect at a time.

    Returns
    -------
    dict with ``runs[(effect, eps)]``, ``onset[effect]`` (array over ε),
    ``gamma_dt`` (the article's lossless prediction, array over ε),
    ``onset_map`` (the map signal's onset, array over ε), ``lam``
    (:func:`clarinet_core.timedomain.effective_lambda` for losses, radiation
    and both), ``gamma_st_lossy`` (static threshold with that λ).
    """
    runs = {}
    onset = {e: np.full(len(eps_values), np.nan) for e in effects}
    for j, eps in enumerate(eps_values):
        for e in effects:
            r = td.run(bore_params(e, eps, zeta, gamma0))
            runs[(e, eps)] = r
            onset[e][j] = r.onset_gamma
    refs = [map_reference(zeta, eps, gamma0, BORE_GAMMA_END) for eps in eps_values]
    lam = {"losses": td.effective_lambda(losses="diffrepr", radiation="perfectly_open"),
           "radiation": td.effective_lambda(losses=False, radiation="unflanged"),
           "all": td.effective_lambda(losses="diffrepr", radiation="unflanged")}
    g_st = {k: td.lossy_static_threshold(zeta, v["lambda"]) for k, v in lam.items()}
    return {"eps": eps_values, "effects": effects, "runs": runs, "onset": onset,
            "gamma_dt": np.array([r["gamma_dt"] for r in refs]),
            "onset_map": np.array([r["onset_signal"] for r in refs]),
            "refs": refs, "lam": lam, "gamma_st_lossy": g_st}


# --------------------------------------------------------------------------
# plots
# --------------------------------------------------------------------------
def _ax(ax, width=6.8, height=4.0):
    if ax is None:
        return new_figure(width=width, height=height)
    return ax.figure, ax


def plot_convergence_envelopes(data, eps=0.01, ax=None):
    """Envelope |x - φ_ε| per round trip against γ: every mesh, the map, the
    prediction (Eq. WfunctionPl via :func:`clarinet_core.predict_envelope`)."""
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


def plot_onset_vs_mesh(data, ax=None):
    """Onset γ against the bore's degrees of freedom, per ε, with the map."""
    fig, ax = _ax(ax)
    for eps, color in zip(data["eps"], ("tab:blue", "tab:red", "tab:green")):
        rows = [r for r in data["rows"] if r["eps"] == eps]
        n = [r["n_dof"] for r in rows]
        order = np.argsort(n)
        ax.semilogx(np.array(n)[order], np.array([r["onset"] for r in rows])[order],
                    "o-", color=color, label=f"openwind, ε = {eps:g}")
        for k in order:
            ax.annotate(rows[k]["mesh"], (n[k], rows[k]["onset"]), fontsize=8,
                        xytext=(3, -9), textcoords="offset points", color=color)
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


def plot_bore_envelopes(data, eps=0.01, ax=None):
    """Envelope |x - φ_ε| per round trip for each effect, against the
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


def fig_explorer(eps=0.01, zeta=ZETA, mesh="fine", losses=False,
                 radiation=False, reed=False):
    """Explorer figure: openwind's envelope and pressure for one configuration,
    with the map's (same ε, ζ).  Returns a Figure."""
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
    r = td.run(zeta=zeta, eps=eps, gamma0=GAMMA0, gamma_end=BORE_GAMMA_END,
               **_mesh(mesh), **kw)
    ref = map_reference(zeta, eps, GAMMA0, BORE_GAMMA_END)
    fig, (a1, a2) = new_figure(2, 1, height=6.0)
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
    return fig
