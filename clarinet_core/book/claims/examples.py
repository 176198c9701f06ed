"""Ledger rows C15–C21 and C25: the recipe and the interrupted ramps (§4, §5.1–5.2, §6; Figs. sim06, sim09)."""
from __future__ import annotations

import math

import numpy as np

from clarinet_core.experiments import cases as X
from clarinet_core.theory.envelope import W_MACRO
from clarinet_core.theory.fixed_point import dG_fixed, gamma_ss
from clarinet_core.theory.onset import envelope_level
from clarinet_core.theory.recipe import observed_onset
from clarinet_core.book.claims._registry import _row, _verdict, claim

__all__ = ["claim_n_lin_sim06", "claim_n_lin_usually_lt5", "claim_branch_sim06", "claim_branch_sim09", "claim_sim09_valid_range", "claim_sim09_actual_envelope", "claim_sim06_advance", "claim_transient_independent"]


def _log10_gap(w, log10_pred):
    with np.errstate(divide="ignore"):
        return np.log10(np.maximum(w, 1e-300)) - log10_pred


@claim("C15", "§5.1, Fig. sim06")
def claim_n_lin_sim06():
    """§5.1: 6 explicit iterations (N_lin) for Fig. sim06."""
    p = X.sim06()["pred"]
    w = np.exp(p.log_w[:8])
    return _row("Explicit iterations before the linear approximation (N_lin) in Fig. sim06",
                "N_lin = 6", p.N_lin, _verdict(p.N_lin == 6), 0,
                f"criterion of §4.1 (|w_n| < ε and γ_n > γ_ss = {float(gamma_ss(0.5)):.4f}) is met first at "
                f"n = {p.N_lin}: |w_4| = {w[4]:.1e}, |w_5| = {w[5]:.1e} (γ_5 = {p.gamma[5]:.4f}); the article's 6 "
                "is one more (a stricter, unstated criterion)",
                dict(w=w.tolist()))


@claim("C16", "§4.1")
def claim_n_lin_usually_lt5():
    """§4.1: 'a few explicit iterations (usually less than 5)'."""
    r = X.n_lin_grid(**X.CASES["n_lin_grid"])
    N = r["N_lin"]
    frac = float(np.mean(N < 5))
    low = N[0]                                  # γ_0 = 1e-4 (the article's examples)
    return _row("Explicit iterations are 'usually less than 5'",
                "usually < 5", frac, _verdict(frac > 0.5), 0.5,
                f"fraction of (γ_0, ε, x_0) grid with N_lin < 5: {frac:.2f} ({N.size} cases, γ_0 ∈ [1e-4, 0.2], "
                f"ε ∈ [0.002, 0.02]); median {np.median(N):.0f}, max {N.max()} (γ_0 = 1e-4: the superstable "
                f"point forces N_lin = {low.min()}–{low.max()})",
                dict(N_lin=N))


@claim("C17", "§5.1, Eq. 141")
def claim_branch_sim06():
    """§5.1: w_M^+ from Eq. (28) of the article (w̃⁻(γ_M) ≪ :math:`|φ - x*|`)."""
    p = X.sim06()["pred"]
    ratio = math.exp(p.log_w_minus_M) / abs(p.gap_M)
    return _row("Fig. sim06 starts the plateau from Eq. 141 (w̃⁻(γ_M) ≪ |φ_ε − x*|)",
                "Eq. 141", p.static_branch, _verdict(p.static_branch == "eq141"), None,
                f"w̃⁻(γ_M)/|φ_ε(γ_M) − x*(γ_M)| = {ratio:.1e}", dict(ratio=ratio))


@claim("C18", "§5.2, Eq. 14")
def claim_branch_sim09():
    """§5.2: w_M^+ = w̃⁻(γ_M) (Eq. (27) of the article, amplitude above the gap)."""
    p = X.sim09()["pred"]
    ratio = math.exp(p.log_w_minus_M) / abs(p.gap_M)
    return _row("Fig. sim09: the amplitude at M exceeds the gap, w⁺_M from Eq. 14",
                "Eq. 14", p.static_branch, _verdict(p.static_branch == "eq14"), None,
                f"w̃⁻(γ_M)/|φ_ε(γ_M) − x*(γ_M)| = {ratio:.1e}", dict(ratio=ratio))


def _valid_interval(gap, tol):
    ok = np.abs(gap) <= tol
    n = np.arange(gap.size)
    # longest run of consecutive valid iterations
    best, start = (0, -1), None
    for k in range(gap.size + 1):
        if k < gap.size and ok[k]:
            start = k if start is None else start
        elif start is not None:
            if k - start > best[1] - best[0] + 1:
                best = (start, k - 1)
            start = None
    return int(n[best[0]]), int(n[best[1]])


@claim("C19", "§5.2, Fig. sim09")
def claim_sim09_valid_range():
    """§5.2: the prediction is valid between n = 4 and n = 160."""
    r = X.sim09()
    gap = _log10_gap(r["w_accurate"], r["pred"].log10_w)
    n_a = r["n_accurate"]
    n = np.arange(gap.size)
    checked = ((n >= 4) & (n <= 10)) | ((n >= n_a) & (n <= 160))
    worst = float(np.max(np.abs(gap[checked])))
    lo, hi = _valid_interval(np.where(n < n_a, 0.0, gap)[:gap.size], 1.0)
    ok = worst <= 1.0
    return _row("Prediction valid between n = 4 and n = 160 (within a factor 10)",
                "4 < n < 160", worst, _verdict(ok), 1.0,
                f"max |log10(|w_n|/w̃_n)| = {worst:.2f} on n = 4…10 and n = {n_a}…160, where the reference "
                f"is accurate: the 8-term series for n ≤ 10, the invariant orbit at 60 digits "
                f"(cc.reference_curve(method='accurate')) for n ≥ {n_a}"
                + (f"; in between that reference falls back on the 8-term series, so 10 < n < {n_a} "
                   f"cannot be assessed" if n_a > 11 else "") + ". The prediction stays within a "
                f"factor 10 up to n = {hi} (M = {r['pred'].M})", dict(worst=worst, n_accurate=n_a, hi=hi))


@claim("C20", "§5.2, Fig. sim09")
def claim_sim09_actual_envelope():
    """§5.2: the 'actual envelope' is wrong for 10 < n < 130 (8-term invariant curve).

    Both actual envelopes are evaluated at the simulation's working precision
    (60 digits), as in the figure.
    """
    r = X.sim09()
    lp = r["pred"].log10_w
    gs = _log10_gap(r["w_series"], lp)
    ga = _log10_gap(r["w_accurate"], lp)
    n_a = r["n_accurate"]
    sl = slice(10, 131)
    sa = slice(n_a, 131)
    ms, ms_a, ma = (float(np.max(np.abs(gs[sl]))), float(np.max(np.abs(gs[sa]))),
                    float(np.max(np.abs(ga[sa]))))
    # median offset of the accurate envelope over 10 < n < 130 (chapter 9)
    win = np.arange(gs.size)
    win = (win > 10) & (win < 130)
    bad = np.nonzero(np.abs(gs[:161]) > 1)[0]
    bad = bad[bad >= 4]
    ok = ms_a > 3 and ma < 1
    digits = r["params"]["digits"]
    return _row("Disagreement for 10 < n < 130 is due to the 8-term invariant curve, not to the prediction",
                "10 < n < 130", f"{bad.min()}–{bad.max()}" if bad.size else "none", _verdict(ok), 1.0,
                f"with the 8-term series (evaluated at {digits} digits) the actual envelope is off the "
                f"prediction by more than a factor 10 for n = {bad.min()}…{bad.max()} (up to {ms:.1f} decades "
                f"on 10…130). With the invariant orbit at {digits} digits, available from n = {n_a}: "
                f"{ma:.2f} decades on {n_a}…130 (series: {ms_a:.1f}): the disagreement goes away where the "
                "accurate curve exists",
                dict(max_series=ms, max_series_from_na=ms_a, max_accurate=ma, n_accurate=n_a,
                     bad=(int(bad.min()), int(bad.max())) if bad.size else None,
                     max_series_window=float(np.max(np.abs(gs[win]))),
                     max_accurate_window=float(np.max(np.abs(ga[win]))),
                     median_accurate_window=float(np.median(ga[win]))))


@claim("C21", "§5.1, Fig. sim06")
def claim_sim06_advance():
    """§5.1: the prediction is slightly in advance of the actual envelope.

    The article attributes the advance to the approximation
    φ_ε(γ − ε) ≈ x*(γ) inside Ĩ (Eq. (12) of the article), i.e. to the growing phase.
    It is measured there, at n = M, in iterations of the local growth:
    Δn = ln(w̃⁻_M / :math:`|w_M|`) / ln|G′(x*(γ_M))| (:math:`|w|` against the invariant orbit
    at working precision).  The static phase restarts from Eq. (28) of the article, so the
    crossing of W_MACRO is compared too.
    """
    r = X.sim06()
    p = r["pred"]
    M = p.M
    n_o, _ = observed_onset(r["gamma"], r["x"], 0.5).as_tuple()
    n_p = envelope_level(np.exp(p.log_w), W_MACRO, start=M + 1).as_tuple()[0]
    rate = math.log(abs(float(dG_fixed(r["params"]["gamma_M"], r["params"]["zeta"]))))
    log_ratio = float(p.log_w[M] - math.log(r["w_accurate"][M]))
    advance = log_ratio / rate
    return _row("The prediction is slightly in advance of the actual envelope",
                "slightly in advance", round(advance, 2), _verdict(0 < advance <= 5), 5,
                f"at n = M = {M} the predicted growing-phase envelope is {math.exp(log_ratio):.1f} "
                f"times the actual one, an advance of {advance:.1f} iterations of the growth "
                f"at γ_M; the static phase restarts from Eq. 141, so both reach 0.1 at "
                f"n = {n_o} (simulation) and n = {n_p} (prediction)",
                dict(n_obs=n_o, n_pred=n_p, advance=advance, ratio=math.exp(log_ratio)))


@claim("C25", "§4.2, §6, conclusion")
def claim_transient_independent():
    """§4.2 / §6 / conclusion: transient after an interruption below γ_dt independent of ε."""
    r = X.transient_vs_eps(**X.CASES["transient_vs_eps"])
    o = r["observed"]
    spread = float(np.nanmax(o) - np.nanmin(o))
    ok = spread <= 2
    fit = float(np.polyfit(np.log10(r["eps"]), o, 1)[0])
    return _row("After an interruption below γ_dt the transient time does not depend on the ramp slope ε",
                "independent of ε", spread, _verdict(ok), 2,
                f"γ_M = 0.5, 40 digits, ε = {r['eps'].min():.4f}…{r['eps'].max():.4f} (ramp of "
                f"{r['M'].max()}…{r['M'].min()} iterations): transient {np.nanmax(o):.0f}…{np.nanmin(o):.0f} "
                f"iterations (fit {fit:+.1f} per decade of ε; predicted {np.nanmax(r['predicted']):.0f}…"
                f"{np.nanmin(r['predicted']):.0f}, theory {r['per_decade']:+.1f} per decade). The starting "
                "amplitude of Eq. 141, φ_ε(γ_M) − x*(γ_M) ≈ εφ_1(γ_M), is proportional to ε, so the transient "
                "shortens logarithmically with ε: roughly, not exactly, independent",
                dict(result=r, slope=fit, t_max=float(np.nanmax(o)), t_min=float(np.nanmin(o)),
                     M_max=int(r["M"].max()), M_min=int(r["M"].min())))
