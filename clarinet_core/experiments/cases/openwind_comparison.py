"""The map against openwind (chapter "The map and a real simulator", ``openwind_*``).

The map's side of each comparison measured like openwind
(:func:`openwind_map_reference`, :func:`openwind_lossy_map_reference`) and
the studies that assemble openwind's runs: :func:`openwind_convergence` (the
mesh refined step by step), :func:`openwind_stiff_reed`,
:func:`openwind_reed`, :func:`openwind_bore` (one effect at a time, with
:func:`openwind_bore_params`) and :func:`openwind_bore_lossy` (the lossy map
and theory at each bore's effective λ).  Each openwind run is also its raw
output stored on disk by :func:`clarinet_core.experiments.openwind.openwind_raw`;
the figures (:mod:`clarinet_core.book.figures.timedomain_figs`) and the ledger
(:mod:`clarinet_core.book.claims.timedomain`) read them from here.
"""
from __future__ import annotations

import math

import numpy as np

from clarinet_core.experiments import openwind as _td
from clarinet_core.experiments import time_signals as _ts
from clarinet_core.experiments.cache import cached
from clarinet_core.model.simulation import simulate
from clarinet_core.theory.envelope import W_MACRO
from clarinet_core.theory.fixed_point import GAMMA_ST, gamma_st
from clarinet_core.theory.onset import crossing_gamma
from clarinet_core.theory.recipe import predict_envelope
from clarinet_core.theory.threshold import dynamic_threshold

__all__ = ["openwind_mesh", "openwind_map_reference", "openwind_convergence",
           "openwind_start",
           "openwind_stiff_reed", "openwind_reed", "openwind_bore_params", "openwind_bore",
           "openwind_lossy_map_reference", "openwind_bore_lossy", "openwind_run"]


@cached
def openwind_run(params):
    """One openwind run (:func:`clarinet_core.experiments.openwind.run`), kept in memory.

    Parameters
    ----------
    params : clarinet_core.experiments.openwind.RunParams

    Returns
    -------
    clarinet_core.experiments.openwind.Run
    """
    return _td.run(params)


def openwind_mesh(name):
    """``dict(l_ele=..., order=...)`` of a mesh of :data:`clarinet_core.experiments.openwind.MESHES`."""
    return dict(zip(("l_ele", "order"), _td.MESHES[name]))


@cached
def openwind_map_reference(zeta, eps, gamma0, gamma_end, length=0.5, temperature=25.0,
                           rise=0.0):
    """The map's side of every comparison with openwind, measured like openwind.

    The map signal starts like the openwind runs it is compared with: the mouth
    pressure rises from 0 to γ_0 in ``rise`` round trips
    (:func:`clarinet_core.experiments.time_signals.ramp_gamma`; 0, a step at t = 0).

    Returns
    -------
    dict with
        ``signal``: (t, γ, x, p) of :func:`clarinet_core.experiments.time_signals.map_signal`;
        ``env``: its round-trip envelope of ``|x - φ_ε|``;
        ``onset_signal``: onset γ of that signal (criterion of
        :func:`clarinet_core.experiments.time_signals.onset`);
        ``onset_map``: the same criterion on the article's map from x_0 = 0
        (:func:`clarinet_core.simulate`, one sample per round trip);
        ``gamma_dt``: the article's dynamic threshold (no noise);
        ``pred``: (γ_n, :math:`|w̃_n|`) of :func:`clarinet_core.predict_envelope` up to
        the end of the ramp, and ``onset_pred``: where it reaches W_MACRO.
    """
    tau = _td.round_trip_time(length, temperature)
    duration = (gamma_end - gamma0) / eps * tau
    t, g, x, p = _ts.map_signal(zeta, eps, gamma0, duration, tau, rise=rise)
    # |w| from the invariant curve at the linear ramp's γ, as for openwind's runs
    ramp = _ts.ramp_gamma(t, gamma0, eps, tau)
    env = _ts.round_trip_envelope(t, _ts.deviation(x, ramp, zeta, eps), tau, ramp)
    onset_signal = _ts.onset(t, p, g, tau)[1]
    n = int(round((gamma_end - gamma0) / eps))
    gm, xm = simulate(zeta, eps, gamma0, 0.0, n)
    pm = np.concatenate([[0.0], np.diff(xm)])
    onset_map = _ts.onset(np.arange(n + 1) * tau, pm, gm, tau)[1]
    gamma_M = min(gamma_end, 1.0 - eps)
    pred = predict_envelope(zeta, eps, gamma0, 0.0, gamma_M)
    keep = pred.n <= pred.M
    pg, pw = pred.gamma[keep], np.exp(pred.log_w[keep])
    k = np.nonzero((pw > W_MACRO) & (pg > GAMMA_ST))[0]
    if k.size and k[0] > 0:
        i = k[0]
        lw = np.log(pw[i - 1:i + 1])
        f = (math.log(W_MACRO) - lw[0]) / (lw[1] - lw[0])
        onset_pred = float(pg[i - 1] + f * (pg[i] - pg[i - 1]))
    else:
        onset_pred = math.nan
    return {"signal": (t, g, x, p), "env": env, "onset_signal": onset_signal,
            "onset_map": onset_map, "gamma_dt": dynamic_threshold(zeta, eps, gamma0),
            "pred": (pg, pw), "onset_pred": onset_pred, "tau": tau, "rise": rise}


@cached
def openwind_convergence(eps_values=(0.01, 0.005),
                         meshes=("coarse", "default", "medium", "fine", "finer", "converged"),
                         zeta=0.5, gamma0=0.1, gamma_end=0.75, rise=_ts.RISE_ROUND_TRIPS):
    """Lossless, perfectly open bore, quasi-static reed; mesh refined step by step
    (ledger rows T01–T03).

    The mouth pressure rises from 0 to γ_0 in ``rise`` round trips, in openwind and
    in the map signal (:data:`~clarinet_core.experiments.time_signals.RISE_ROUND_TRIPS`:
    after a step the onset at ε = 0.005 does not converge with the mesh,
    :func:`openwind_start`).

    Returns
    -------
    dict: ``runs[(eps, mesh)]`` (:class:`~clarinet_core.experiments.openwind.Run`),
    ``maps[eps]`` (:func:`openwind_map_reference`), ``rows``: one dict per run
    with ε, mesh, l_ele, order, degrees of freedom, dt, onset γ, onset minus
    the map signal's, seconds.
    """
    cases = [(eps, m) for eps in eps_values for m in meshes]
    done = dict(zip(cases, _td.run_many([
        _td.RunParams(zeta=zeta, eps=eps, gamma0=gamma0, gamma_end=gamma_end, rise=rise,
                      **openwind_mesh(m)) for eps, m in cases])))
    runs, maps, rows = {}, {}, []
    for eps in eps_values:
        maps[eps] = ref = openwind_map_reference(zeta, eps, gamma0, gamma_end, rise=rise)
        for m in meshes:
            runs[(eps, m)] = r = done[(eps, m)]
            rows.append({"eps": eps, "mesh": m, "l_ele": r.params.l_ele,
                         "order": r.params.order, "n_dof": r.n_dof, "dt": r.dt,
                         "onset": r.onset_gamma,
                         "diff": r.onset_gamma - ref["onset_signal"],
                         "seconds": r.seconds})
    return {"runs": runs, "maps": maps, "rows": rows, "eps": eps_values,
            "meshes": meshes, "rise": rise}


@cached
def openwind_start(eps_values=(0.01, 0.005), meshes=("fine", "finer", "converged"),
                   zeta=0.5, gamma0=0.1, gamma_end=0.75, rise=_ts.RISE_ROUND_TRIPS, at=0.4):
    """The convergence study's runs again with a step at t = 0 instead of the rise
    of ``rise`` round trips: what the start does to the onset, and the ripple it
    leaves in the bore.

    For each ε and mesh: the onset with the step (``rise = 0``) and with the
    rise (the runs of :func:`openwind_convergence`), and the high-frequency ripple
    of ``w = x - φ_ε`` at ``γ = at``
    (:func:`clarinet_core.experiments.time_signals.high_frequency_ripple`) in both;
    for the map, the onset of the map signal and the smallest envelope of
    :math:`|w|` after both starts.

    Returns
    -------
    dict with ``rows`` (one dict per ε and mesh: ``eps``, ``mesh``, ``l_ele``,
    ``order``, ``n_dof``, ``onset_step``, ``onset_rise``, ``ripple_step``,
    ``ripple_rise``, ``freq_step`` (Hz), ``freq_rise``, ``seconds_step``),
    ``maps[eps]``: ``onset_step``, ``onset_rise``, ``min_env_step``,
    ``min_env_rise``, ``summary[eps]`` (along the meshes, coarse to fine:
    ``onsets_step``, ``last_step`` the change of the step's onset at the last
    refinement (None for one mesh), ``step_minus_map`` the finest mesh's step onset minus the map's,
    ``rise_spread`` the range of the rise's onsets, ``step_minus_rise`` the
    largest ``|onset_step - onset_rise|``, ``ripple_step`` and ``freq_step`` the
    (smallest, largest) ripple and its frequency after the step, ``ripple_rise``
    the largest ripple after the rise and ``ripple_step_squared`` the square of
    the finest mesh's ripple after the step), and ``runs[(eps, mesh)]`` (the runs
    with the step).
    """
    cases = [(eps, m) for eps in eps_values for m in meshes]
    done = dict(zip(cases, _td.run_many([
        _td.RunParams(zeta=zeta, eps=eps, gamma0=gamma0, gamma_end=gamma_end, rise=0.0,
                      **openwind_mesh(m)) for eps, m in cases])))
    conv = openwind_convergence(eps_values=eps_values, meshes=meshes, zeta=zeta,
                                gamma0=gamma0, gamma_end=gamma_end, rise=rise)
    rows, runs, maps = [], {}, {}
    for eps in eps_values:
        step_ref = openwind_map_reference(zeta, eps, gamma0, gamma_end, rise=0.0)
        rise_ref = conv["maps"][eps]
        maps[eps] = {"onset_step": step_ref["onset_signal"],
                     "onset_rise": rise_ref["onset_signal"],
                     "min_env_step": float(np.min(step_ref["env"][1])),
                     "min_env_rise": float(np.min(rise_ref["env"][1]))}
        for m in meshes:
            runs[(eps, m)] = r = done[(eps, m)]
            smooth = conv["runs"][(eps, m)]
            rip = [_run_ripple(x, at) for x in (r, smooth)]
            rows.append({"eps": eps, "mesh": m, "l_ele": r.params.l_ele,
                         "order": r.params.order, "n_dof": r.n_dof,
                         "onset_step": r.onset_gamma, "onset_rise": smooth.onset_gamma,
                         "ripple_step": rip[0]["amplitude"], "ripple_rise": rip[1]["amplitude"],
                         "freq_step": rip[0]["frequency"], "freq_rise": rip[1]["frequency"],
                         "seconds_step": r.seconds})
    summary = {eps: _start_summary([r for r in rows if r["eps"] == eps], maps[eps])
               for eps in eps_values}
    return {"rows": rows, "maps": maps, "summary": summary, "runs": runs,
            "eps": eps_values, "meshes": meshes, "rise": rise, "at": at}


def _range(values):
    values = list(values)
    return min(values), max(values)


def _start_summary(rows, map_row):
    """What the rows of one ε say along the meshes (``rows`` coarse to fine)."""
    step = [r["onset_step"] for r in rows]
    rise = [r["onset_rise"] for r in rows]
    return {"onsets_step": step,
            "last_step": step[-1] - step[-2] if len(step) > 1 else None,
            "step_minus_map": step[-1] - map_row["onset_step"],
            "rise_spread": max(rise) - min(rise),
            "step_minus_rise": max(abs(a - b) for a, b in zip(step, rise)),
            "ripple_step": _range(r["ripple_step"] for r in rows),
            "freq_step": _range(r["freq_step"] for r in rows),
            "ripple_rise": max(r["ripple_rise"] for r in rows),
            "ripple_step_squared": rows[-1]["ripple_step"] ** 2}


def _run_ripple(r, at):
    """High-frequency ripple of ``w = x - φ_ε`` of a run at γ = ``at``, on
    openwind's own time steps (the raw run, not the resampled signal)."""
    raw, _ = _td.openwind_raw.call(r.params)
    P = r.params
    ramp = _ts.ramp_gamma(raw["ts"], P.gamma0, P.eps, P.tau)
    x, _ = _ts.waves_from_pressure_flow(raw["p"], raw["u"])
    w = _ts.deviation(x, ramp, P.zeta, P.eps)
    return _ts.high_frequency_ripple(raw["ts"], w, P.tau, ramp, at)


@cached
def openwind_stiff_reed(eps=0.01, freq=60e3, zeta=0.5, gamma0=0.1, mesh="converged",
                        gamma_end=0.75, rise=_ts.RISE_ROUND_TRIPS):
    """The converged lossless case with a stiffer reed (``freq`` Hz instead of
    20 kHz): how much of the residual difference to the map is the reed's (the
    start of :func:`openwind_convergence`).

    Returns
    -------
    dict with ``run``, ``diff`` (onset minus the map signal's onset) and ``freq``.
    """
    r = _td.run(zeta=zeta, eps=eps, gamma0=gamma0, gamma_end=gamma_end, rise=rise,
                pulsation=2 * math.pi * freq, **openwind_mesh(mesh))
    ref = openwind_map_reference(zeta, eps, gamma0, gamma_end, rise=rise)
    return {"run": r, "diff": r.onset_gamma - ref["onset_signal"], "freq": freq}


@cached
def openwind_reed(freqs=(20e3, 8e3, 4e3, 2e3), qs=(0.5, 2.0, 6.0), eps=0.01, zeta=0.5,
                  gamma0=0.1, kappa=_td.QUASI_STATIC_REED["kappa"], mesh="fine",
                  gamma_end=0.75):
    """Onset γ against the reed's resonance frequency and Q (lossless bore).

    Returns
    -------
    dict with ``freqs``, ``qs``, ``onset`` (array len(qs) × len(freqs)), ``eps``,
    ``kappa``, ``mesh``, ``runs`` and ``map`` (:func:`openwind_map_reference`).
    """
    on = np.full((len(qs), len(freqs)), np.nan)
    cases = [(i, j) for i in range(len(qs)) for j in range(len(freqs))]
    done = _td.run_many([_td.RunParams(zeta=zeta, eps=eps, gamma0=gamma0,
                                       gamma_end=gamma_end, kappa=kappa,
                                       pulsation=2 * math.pi * freqs[j], qfactor=qs[i],
                                       **openwind_mesh(mesh)) for i, j in cases])
    runs = {}
    for (i, j), r in zip(cases, done):
        on[i, j] = r.onset_gamma
        runs[(qs[i], freqs[j])] = r
    return {"freqs": freqs, "qs": qs, "onset": on, "eps": eps, "kappa": kappa,
            "mesh": mesh, "runs": runs,
            "map": openwind_map_reference(zeta, eps, gamma0, gamma_end)}


def openwind_bore_params(effect, eps, zeta=0.5, gamma0=0.1, mesh="medium", gamma_end=0.8):
    """:class:`~clarinet_core.experiments.openwind.RunParams` of one effect of the
    clarinet-like bore (``effect`` in ``CASES["openwind_bore"]["effects"]``)."""
    kw = {"lossless": {}, "losses": {"losses": "diffrepr"},
          "radiation": {"radiation": "unflanged"}, "reed": dict(_td.CLARINET_REED),
          "all": {"losses": "diffrepr", "radiation": "unflanged", **_td.CLARINET_REED}}
    if effect not in kw:
        raise ValueError(f"effect = {effect!r} must be one of {tuple(kw)}")
    return _td.RunParams(zeta=zeta, eps=eps, gamma0=gamma0, gamma_end=gamma_end,
                         **openwind_mesh(mesh), **kw[effect])


@cached
def openwind_bore(eps_values=(0.02, 0.01, 0.005),
                  effects=("lossless", "losses", "radiation", "reed", "all"),
                  zeta=0.5, gamma0=0.1, mesh="medium", gamma_end=0.8):
    """Clarinet-like bore (0.5 m cylinder, radius 7 mm), one effect at a time
    (ledger rows T04–T07).

    Returns
    -------
    dict with ``runs[(effect, eps)]``, ``onset[effect]`` (array over ε),
    ``gamma_dt`` (the article's lossless prediction, array over ε),
    ``onset_map`` (the map signal's onset, array over ε), ``lam``
    (:func:`clarinet_core.experiments.openwind.effective_lambda` for losses, radiation
    and both), ``gamma_st_lossy`` (static threshold with that λ).
    """
    runs = {}
    onset = {e: np.full(len(eps_values), np.nan) for e in effects}
    cases = [(j, e) for j in range(len(eps_values)) for e in effects]
    done = _td.run_many([openwind_bore_params(e, eps_values[j], zeta, gamma0, mesh, gamma_end)
                         for j, e in cases])
    for (j, e), r in zip(cases, done):
        runs[(e, eps_values[j])] = r
        onset[e][j] = r.onset_gamma
    refs = [openwind_map_reference(zeta, eps, gamma0, gamma_end) for eps in eps_values]
    lam = {"losses": _td.effective_lambda(losses="diffrepr", radiation="perfectly_open"),
           "radiation": _td.effective_lambda(losses=False, radiation="unflanged"),
           "all": _td.effective_lambda(losses="diffrepr", radiation="unflanged")}
    g_st = {k: _td.bore_static_threshold(zeta, v["lambda"]) for k, v in lam.items()}
    return {"eps": eps_values, "effects": effects, "runs": runs, "onset": onset,
            "gamma_dt": np.array([r["gamma_dt"] for r in refs]),
            "onset_map": np.array([r["onset_signal"] for r in refs]),
            "refs": refs, "lam": lam, "gamma_st_lossy": g_st}


def _envelope_onset(pg, pw, g_st):
    """γ where the predicted envelope ``pw(pg)`` first exceeds W_MACRO above the
    static threshold ``g_st``, interpolated in log|w|; NaN if never
    (:func:`clarinet_core.theory.onset.crossing_gamma`)."""
    return crossing_gamma(pg, pw, W_MACRO, gamma_min=g_st)


@cached
def openwind_lossy_map_reference(zeta, eps, gamma0, gamma_end, lam, length=0.5,
                                 temperature=25.0, rise=0.0):
    """:func:`openwind_map_reference` for the lossy map ``y_n = -λ x_{n-1}``.

    The same signals, the same start (``rise``) and the same onset criterion (:func:`clarinet_core.experiments.time_signals.onset`,
    ``|p| > P_ONSET`` after the start-up), with the round trip's reflection λ:
    the map signal of :func:`clarinet_core.experiments.time_signals.map_signal` with
    ``lam=λ`` (``p(t) = x(t) - λ x(t-τ)``), the lossy map from ``x_0 = 0``
    with one sample per round trip (:func:`clarinet_core.simulate` with
    ``lam=λ``, ``p_n = x_n - λ x_{n-1}``), and the lossy theory of the chapter
    "Losses": the noiseless dynamic threshold
    ``dynamic_threshold(ζ, ε, γ_0, lam=λ)`` (as the lossless ``gamma_dt``)
    and the γ where ``predict_envelope(..., lam=λ)`` reaches W_MACRO above
    ``gamma_st(ζ, lam=λ)``.  λ = 1 gives the onsets and predictions of
    :func:`openwind_map_reference`.

    Returns
    -------
    dict with ``signal`` (t, γ, x, p), ``onset_signal``, ``onset_map``,
    ``gamma_dt``, ``pred`` (γ_n, :math:`|w̃_n|`), ``onset_pred``, ``gamma_st`` (the
    lossy map's static threshold), ``lam`` and ``tau``.
    """
    tau = _td.round_trip_time(length, temperature)
    duration = (gamma_end - gamma0) / eps * tau
    t, g, x, p = _ts.map_signal(zeta, eps, gamma0, duration, tau, lam=lam, rise=rise)
    onset_signal = _ts.onset(t, p, g, tau)[1]
    n = int(round((gamma_end - gamma0) / eps))
    gm, xm = simulate(zeta, eps, gamma0, 0.0, n, lam=lam)
    pm = xm - lam * np.concatenate([[0.0], xm[:-1]])
    onset_map = _ts.onset(np.arange(n + 1) * tau, pm, gm, tau)[1]
    gamma_M = min(gamma_end, 1.0 - eps)
    pred = predict_envelope(zeta, eps, gamma0, 0.0, gamma_M, lam=lam)
    keep = pred.n <= pred.M
    pg, pw = pred.gamma[keep], np.exp(pred.log_w[keep])
    g_st = float(gamma_st(zeta, lam=lam))
    return {"signal": (t, g, x, p), "onset_signal": onset_signal, "onset_map": onset_map,
            "gamma_dt": float(dynamic_threshold(zeta, eps, gamma0, lam=lam)),
            "pred": (pg, pw), "onset_pred": _envelope_onset(pg, pw, g_st),
            "gamma_st": g_st, "lam": float(lam), "tau": tau}


@cached
def openwind_bore_lossy(eps_values=(0.02, 0.01, 0.005), effects=("losses", "all"),
                        zeta=0.5, gamma0=0.1, mesh="medium", gamma_end=0.8):
    """openwind's onsets with losses against the lossy map and the lossy theory
    at the effective λ of :func:`openwind_bore` (ledger row T08).

    For each effect with an effective λ (``effects`` among "losses",
    "radiation", "all") and each ε: openwind's onset (the runs of
    :func:`openwind_bore`), the lossy map's and the lossy theory's
    (:func:`openwind_lossy_map_reference` at that λ), and the lossless ones
    (:func:`openwind_map_reference`).

    Returns
    -------
    dict with ``eps``, ``effects``, ``lam[effect]`` (float), ``refs[(effect, eps)]``,
    arrays over ε: ``openwind[effect]``, ``openwind_lossless`` (openwind's
    lossless bore), ``lossless`` (dict ``map``, ``map_x0``, ``gamma_dt``,
    ``onset_pred``: the lossless map and theory), ``lossy[effect]`` (the same
    keys at λ), ``error[effect]``: openwind's onset minus each approximation
    (``lossless_map``, ``lossy_map``, ``lossless_theory`` = γ_dt(1),
    ``lossy_theory`` = γ_dt(λ), ``lossless_pred``, ``lossy_pred``: the predicted
    envelopes reaching W_MACRO), and ``shift[effect]``: the shift that λ
    gives, ``openwind`` (onset minus openwind's lossless onset), ``map``
    (lossy minus lossless map) and ``theory`` (γ_dt(λ) - γ_dt(1)), and
    ``explained[effect]``: the part of the lossless map's error that the lossy
    map removes, ``1 - |error lossy_map| / |error lossless_map|``.
    """
    with_lambda = ("losses", "radiation", "all")      # the keys of openwind_bore's "lam"
    for e in effects:
        if e not in with_lambda:
            raise ValueError(f"effects: {e!r} must be one of {with_lambda} "
                             "(the effects with an effective λ)")
    bore = openwind_bore(eps_values=eps_values, zeta=zeta, gamma0=gamma0, mesh=mesh,
                         gamma_end=gamma_end)
    def _arrays(refs):
        return {"map": np.array([r["onset_signal"] for r in refs]),
                "map_x0": np.array([r["onset_map"] for r in refs]),
                "gamma_dt": np.array([r["gamma_dt"] for r in refs]),
                "onset_pred": np.array([r["onset_pred"] for r in refs])}

    lossless = _arrays(bore["refs"])
    lam, refs, lossy, ow, error, shift, explained = {}, {}, {}, {}, {}, {}, {}
    for e in effects:
        lam[e] = float(bore["lam"][e]["lambda"])
        rs = []
        for eps in eps_values:
            refs[(e, eps)] = r = openwind_lossy_map_reference(zeta, eps, gamma0, gamma_end,
                                                              lam[e])
            rs.append(r)
        lossy[e] = _arrays(rs)
        ow[e] = np.array(bore["onset"][e], float)
        error[e] = {"lossless_map": ow[e] - lossless["map"],
                    "lossy_map": ow[e] - lossy[e]["map"],
                    "lossless_theory": ow[e] - lossless["gamma_dt"],
                    "lossy_theory": ow[e] - lossy[e]["gamma_dt"],
                    "lossless_pred": ow[e] - lossless["onset_pred"],
                    "lossy_pred": ow[e] - lossy[e]["onset_pred"]}
        shift[e] = {"openwind": ow[e] - np.array(bore["onset"]["lossless"], float),
                    "map": lossy[e]["map"] - lossless["map"],
                    "theory": lossy[e]["gamma_dt"] - lossless["gamma_dt"]}
        explained[e] = 1.0 - np.abs(error[e]["lossy_map"]) / np.abs(error[e]["lossless_map"])
    return {"eps": eps_values, "effects": effects, "lam": lam, "refs": refs,
            "openwind": ow, "openwind_lossless": np.array(bore["onset"]["lossless"], float),
            "lossless": lossless, "lossy": lossy, "error": error, "shift": shift,
            "explained": explained}
