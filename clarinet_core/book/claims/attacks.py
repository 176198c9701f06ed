"""Ledger entries of the chapters "Realistic attacks" and "Threshold atlas".

Each ``claim_*`` recomputes one statement of these chapters (the book's own
statements, not the article's: ``article_value`` is empty) and returns a
:class:`clarinet_core.book.claims.Claim`.  Kinds and tolerances come from
:data:`clarinet_core.book.claims.TOLERANCES`: A01 and A02 check the profile code
against the ramp code (consistency); A04, A05 and A07 compare the theory with
simulations of the same map (a fair test of the approximations, not of the
map); A03 and A06 only measure.
"""
from __future__ import annotations

import numpy as np

import clarinet_core as cc
from clarinet_core.theory import attacks as at
from clarinet_core.experiments import cases as X
from clarinet_core.book.claims._registry import (DIFFERS, KIND_MEASURED, MEASURED, REPRODUCED, Claim,
                                            whole_claim)
from clarinet_core.book.claims.tolerances import tolerance

__all__ = ["claim_integral_form_linear", "claim_noise_sum_linear",
           "claim_closing_200", "claim_growth_from_gamma_st",
           "claim_closing_12", "claim_exponential_sounds_earlier",
           "claim_atlas_small_eps", "ATTACK_CLAIMS", "attack_claims"]

S_ATT = "Realistic attacks"
S_ATL = "Threshold atlas"


def _v(ok):
    return REPRODUCED if ok else DIFFERS


@whole_claim("A01", S_ATT)
def claim_integral_form_linear():
    """The rate-weighted integral form is Eq. (13) of the article on a linear ramp."""
    worst = 0.0
    for e, g0 in ((1e-3, 0.0), (5e-3, 0.1), (2e-2, 0.2)):
        g = at.linear_ramp(e, g0, int((0.9 - g0) / e))
        d = at.log_w_integral(g, 0.5, 0, 0.3) - np.asarray(cc.log_w_tilde(g, 0.5, e, g0, 0.3))
        worst = max(worst, float(np.max(np.abs(d))))
    return Claim("A01", S_ATT, "For a linear ramp the envelope along any profile (integral form) "
                 "is Eq. (Wfunction)", "", worst, _v(worst < 1e-8), 1e-8,
                 f"max |ln w̃ (integral form) − ln w̃ (Eq. Wfunction)| = {worst:.1e} "
                 "for (ε, γ_0) = (1e-3, 0), (5e-3, 0.1), (2e-2, 0.2), ζ = 0.5")


@whole_claim("A02", S_ATT)
def claim_noise_sum_linear():
    """The discrete noise term is Eq. (17) of the article on a linear ramp."""
    e, g0, s = 1e-3, 0.1, 1e-6
    g = at.linear_ramp(e, g0, 600)
    n = np.array([300, 400, 500])
    r = np.exp((at.log_B_profile(g, 0.5, s)[n]
                - np.asarray(cc.log_B_integral(g[n], 0.5, e, g0, s))) / 2)
    d = float(np.max(np.abs(r - 1)))
    return Claim("A02", S_ATT, "For a linear ramp the discrete noise term B_n is Eq. (bn)", "",
                 d, _v(d < 1e-5), 1e-5,
                 f"max |√B_n / √B(Eq. bn) − 1| = {d:.1e} at γ = 0.4, 0.5, 0.6 (ε = 1e-3, σ = 1e-6)")


def _closing():
    return X.closing_numbers(**X.case("closing_numbers"))


@whole_claim("A03", S_ATT)
def claim_closing_200():
    """At 200 digits: the gap between the onset and the noiseless γ_dt (two criteria)."""
    # no verdict: the onset waits for an envelope of 0.005, γ_dt for the amplitude to be
    # back to |w_0|; nothing says the two should coincide
    r = _closing()[200]
    d = r["gamma_onset_sim"] - r["gamma_dt"]
    return Claim("A03", S_ATT, "γ_n = 0.8(1 − e^{−n/300}), ζ = 0.5, x_0 = 0, 200 digits: the onset "
                 "(|x_n − x_{n−1}| > 0.01, envelope ≈ 0.005) against the dynamic threshold of "
                 "Eq. (ra-dt) (amplitude back to |w_0|): two criteria, their gap measured",
                 "", round(d, 4), MEASURED, None,
                 f"simulated onset n = {r['onset_sim']} (γ = {r['gamma_onset_sim']:.4f}); "
                 f"γ_dt = {r['gamma_dt']:.4f} (n = {r['n_dt']}); onset − γ_dt = {d:+.4f}, "
                 f"{r['onset_sim'] - r['n_dt']} iterations. Different criteria: no claim that "
                 "they agree", dict(r), kind=KIND_MEASURED)


@whole_claim("A04", S_ATT)
def claim_growth_from_gamma_st():
    """Seeded with the simulated :math:`|w|` at γ_st, the integral form predicts the growth."""
    r = _closing()[200]
    e = X.prediction_errors(X.attack_comparison(**X.case("attack_comparison")))["exponential"]
    d = r["onset_pred_st"] - r["onset_sim"]
    tol = tolerance("A04")
    return Claim("A04", S_ATT, "Seeded with the simulated |w| at γ_st (measured against the "
                 "invariant orbit), the integral form predicts the growth up to the 200-digit "
                 "onset of the exponential attack; it does not predict the amplitude at γ_st", "",
                 d, _v(abs(d) <= tol), tol,
                 f"from γ_st: predicted n = {r['onset_pred_st']}, simulated n = {r['onset_sim']} "
                 f"(largest error of the envelope {e['max_log10_error_st']:.2f} decades). "
                 f"The full prediction, started at N_lin as the article's recipe: "
                 f"n = {r['onset_pred']} ({r['onset_pred'] - r['onset_sim']:+d} iterations), "
                 f"the envelope off by up to {e['max_log10_error']:.1f} decades",
                 dict(full_error=r["onset_pred"] - r["onset_sim"],
                      full_log10_error=e["max_log10_error"]))


def _onset_12_with_sigma(factor):
    """Predicted onset γ of the 12-digit closing case with σ_eff = factor · a."""
    c = X.case("closing_numbers")
    return X.closing_onset_with_sigma(factor, zeta=c["zeta"], gamma_M=c["gamma_M"],
                                      tau=c["tau"], x0=c["x0"])


@whole_claim("A05", S_ATT)
def claim_closing_12():
    """At 12 digits the onset is noise-driven, earlier than γ_dt, and B predicts it."""
    r = _closing()[12]
    d = r["gamma_onset_pred"] - r["gamma_onset_sim"]
    # the tolerance: how far the prediction moves for a factor 10 in σ_eff either way
    # (σ = a models rounding only to an order of magnitude)
    lo, hi = _onset_12_with_sigma(0.1), _onset_12_with_sigma(10.0)
    tol = max(abs(lo - r["gamma_onset_pred"]), abs(hi - r["gamma_onset_pred"]))
    ok = abs(d) <= tol and r["gamma_onset_sim"] < r["gamma_dt"] - 0.05
    n_early = r["onset_sim"] - r["onset_pred"]
    return Claim("A05", S_ATT, "At 12 digits the exponential attack starts well before γ_dt, "
                 "as the precision term B predicts (σ = a = 1e-12)", "",
                 round(d, 4), _v(ok), tol,
                 f"simulated onset n = {r['onset_sim']} (γ = {r['gamma_onset_sim']:.4f}); predicted "
                 f"n = {r['onset_pred']} (γ = {r['gamma_onset_pred']:.4f}, {n_early} iterations "
                 f"early, branch {r['branch']}); γ_dt = {r['gamma_dt']:.4f}. With σ_eff = a/10 and "
                 f"10a the predicted onset is γ = {lo:.4f} and {hi:.4f}: the tolerance "
                 f"{tol:.4f} is the larger shift", dict(sigma_range=(lo, hi)))


@whole_claim("A06", S_ATT)
def claim_exponential_sounds_earlier():
    """The exponential attack sounds earlier than the ramp with the same γ_M."""
    d = X.attack_comparison(**X.case("attack_comparison"))
    ne, nr = d["exponential"]["onset_sim"], d["ramp"]["onset_sim"]
    return Claim("A06", S_ATT, "At 200 digits an exponential attack (τ = 300, γ_M = 0.8) starts to "
                 "sound earlier than the linear ramp reaching γ_M at n = 3τ: by how much", "",
                 nr - ne, MEASURED, None,
                 f"onsets: exponential n = {ne}, ramp n = {nr} (ramp threshold on the plateau; its "
                 f"noiseless γ_dt would be {cc.dynamic_threshold(0.5, 0.8 / d['n_reach'], 0.0):.3f} > γ_M)",
                 kind=KIND_MEASURED)


@whole_claim("A07", S_ATL)
def claim_atlas_small_eps():
    """Atlas: for ε <= 1e-2 and σ <= 1e-4 the theory is within the tolerance of the
    ensembles, with each run's threshold interpolated to the crossing."""
    a = X.atlas_interpolated(**X.case("atlas_interpolated"))
    eps, sig = np.array(a["eps"]), np.array(a["sigma"])
    tol = tolerance("A07")
    diff = a["sim_mean"] - a["pred"]
    inside = (eps[:, None] <= 1.0001e-2) & (sig[None, :] <= 1.0001e-4)
    worst = float(np.nanmax(np.abs(diff[inside])))
    ij = np.unravel_index(np.nanargmax(np.where(inside, np.abs(diff), -1)), diff.shape)
    s_in = sig[sig <= 1.0001e-4]
    beyond = sig[sig > 1.0001e-4]
    text_beyond = ""
    if beyond.size:
        j = int(np.nonzero(sig == beyond[0])[0][0])
        k = int(np.nanargmax(np.abs(diff[:, j])))
        text_beyond = (f"; at the next grid value σ = {beyond[0]:.3g} the difference reaches "
                       f"{diff[k, j]:+.4f} (ε = {eps[k]:g})")
    late = a["late"][inside]
    return Claim("A07", S_ATL, "The predicted γ_dt (√B of Eq. bn = 0.1) is within "
                 f"{tol:g} of the ensemble mean for ε <= 1e-2 and the grid's σ <= 1e-4 "
                 f"(σ = {s_in[0]:.3g} … {s_in[-1]:.3g})", "",
                 round(worst, 4), _v(worst <= tol), tol,
                 f"max |simulated − predicted| = {worst:.4f} at ε = {eps[ij[0]]:g}, "
                 f"σ = {sig[ij[1]]:.3g}, over {int(inside.sum())} grid points of {a['n_runs']} runs "
                 f"each, thresholds interpolated to the crossing; standard error of the means "
                 f"≤ {float(np.nanmax(a['sem'][inside])):.4f}. Expected lateness of a single "
                 f"run's crossing, (γ_E + ln 2)ε/(2L): {float(np.nanmin(late)):.4f} to "
                 f"{float(np.nanmax(late)):.4f}" + text_beyond,
                 dict(worst=worst, diff=diff, data=a))


#: the claim functions of the chapter on realistic attacks, in the order of their ids
ATTACK_CLAIMS = [claim_integral_form_linear, claim_noise_sum_linear, claim_closing_200,
                 claim_growth_from_gamma_st, claim_closing_12,
                 claim_exponential_sounds_earlier, claim_atlas_small_eps]


def attack_claims():
    """All claims of the two chapters."""
    return [f() for f in ATTACK_CLAIMS]
