"""Ledger rows of the chapter on frequency-independent losses (beyond the article): L01–L13.

Each ``claim_*`` recomputes one result of the chapter with
:mod:`clarinet_core.theory` and checks it against a derivation apart from the
formula under test (root finding on the map, iteration of the map, simulation
at 200 digits) — or, for the rows of kind "consistency" (L02, L03, L08, L09,
L10), against another route through the same code.  Kinds and tolerances come
from :data:`clarinet_core.book.claims.TOLERANCES`.  The article prints none of these
values (``article_value`` says what the article states, if anything).
"""
from __future__ import annotations

import math

import gmpy2
import numpy as np
from scipy import optimize

from clarinet_core.experiments import cases as X
from clarinet_core.book.article import branch_name
from clarinet_core.numerics.arith import digits_to_bits
from clarinet_core.book.claims._registry import DIFFERS, REPRODUCED, Claim, whole_claim
from clarinet_core.book.claims.tolerances import tolerance
from clarinet_core.model.raman import G, dG
from clarinet_core.theory.envelope import (I_tilde, I_tilde_quadratic, log_B_erf,
                                           log_B_integral, log_w_min)
from clarinet_core.theory.fixed_point import (beta, dG_fixed, fixed_point,
                                              gamma_beating, gamma_extinction, gamma_ss,
                                              gamma_st, gamma_st_small_loss, lam_min)
from clarinet_core.theory.invariant import series_residual
from clarinet_core.theory.threshold import dynamic_threshold

__all__ = ["LOSS_CLAIM_FUNCTIONS", "all_loss_claims", "onset_table"] + [
    "claim_gamma_st_closed_form", "claim_lossless_limit", "claim_small_loss",
    "claim_threshold_existence", "claim_gamma_ss", "claim_extinction",
    "claim_beating", "claim_series_order", "claim_quadratic_I_tilde",
    "claim_erf_B", "claim_onset_200_digits", "claim_onset_finite_precision",
    "claim_recipe"]

SECTION = "Chapter 'Losses'"
NOT_IN_ARTICLE = "(beyond the article)"


def _v(ok):
    return REPRODUCED if ok else DIFFERS


def _g(v, nd):
    """A threshold as text: "none below 1" when there is none."""
    return "none below 1" if v is None or not math.isfinite(v) else f"{v:.{nd}f}"


def _fixed_point_by_root(g, z, la):
    """x* from Brent's method on x - G(x) (independent of Eq. :eq:`eq-losses-fp`)."""
    return optimize.brentq(lambda x: x - float(G(x, g, z, lam=la)), -0.5, 0.5, xtol=1e-16)


def _dG_numeric(g, z, la):
    """G'(x*) from G alone: x* by root finding, slope by model.dG (Eq. (38) of the article at any x)."""
    return float(dG(_fixed_point_by_root(g, z, la), g, z, lam=la))


@whole_claim("L01", SECTION)
def claim_gamma_st_closed_form():
    """Eq. :eq:`eq-losses-st`: γ_st(ζ, λ) in closed form equals the root of G'(x*) + 1 found numerically."""
    diffs = {}
    for z in (0.2, 0.5, 0.8):
        for la in (0.98, 0.95, 0.9):
            if la <= lam_min(z):
                continue
            root = optimize.brentq(lambda g: _dG_numeric(g, z, la) + 1, 0.3, 0.999, xtol=1e-15)
            diffs[(z, la)] = abs(root - gamma_st(z, lam=la))
    worst = max(diffs.values())
    return Claim("L01", SECTION + ", Eq. L3",
                 "Static threshold with losses in closed form: s_st = (β+√(β²+3ζ²))/(3ζ), "
                 "γ_st = s_st² + βζ s_st(1-s_st²), β = (1-λ)/(1+λ)",
                 NOT_IN_ARTICLE, gamma_st(0.5, lam=0.95), _v(worst < 1e-12), 1e-12,
                 f"largest |closed form - root of G'(x*)+1| over ζ ∈ {{0.2, 0.5, 0.8}}, "
                 f"λ ∈ {{0.98, 0.95, 0.9}}: {worst:.1e}", dict(diffs=diffs))


@whole_claim("L02", SECTION)
def claim_lossless_limit():
    """The λ-general formulas tend to the article's closed forms as λ → 1: the
    general branch at λ = 1 - 10⁻¹⁵ (β = 5·10⁻¹⁶) against the λ = 1
    specialisation (γ_st = 1/3, x* = ζ(1-γ)√γ/2, Eq. (29) of the article, Ĩ, γ_dt)."""
    g = np.linspace(0.01, 0.99, 99)
    la = 1 - 1e-15
    d = dict(gamma_st=abs(gamma_st(0.5, lam=la) - 1 / 3),
             fixed_point=float(np.max(np.abs(fixed_point(g, 0.5, lam=la) - fixed_point(g, 0.5)))),
             dG=float(np.max(np.abs(dG_fixed(g, 0.5, lam=la) - dG_fixed(g, 0.5)))),
             I_tilde=float(np.max(np.abs(I_tilde(g, 0.5, lam=la) - I_tilde(g, 0.5)))),
             gamma_dt=abs(dynamic_threshold(0.5, 1e-3, 0.0, lam=la)
                          - dynamic_threshold(0.5, 1e-3, 0.0)))
    worst = max(d.values())
    return Claim("L02", SECTION, "The general formulas at λ = 1 - 1e-15 give the lossless results "
                 "(γ_st = 1/3, x*, G', Ĩ, γ_dt)",
                 "γ_st = 1/3 (§2.2)", d["gamma_st"], _v(worst <= 1e-14), 1e-14,
                 "largest differences: " + ", ".join(f"{k} {v:.1e}" for k, v in d.items()), d)


@whole_claim("L03", SECTION)
def claim_small_loss():
    """Eq. :eq:`eq-losses-st1`: γ_st ≈ 1/3 + 2β(ζ + 1/ζ)/(3√3); the error is O(β²)."""
    rows = []
    for la in (0.98, 0.95, 0.9):
        b = float(beta(la))
        err = gamma_st(0.5, lam=la) - gamma_st_small_loss(0.5, la)
        rows.append((la, b, err, err / b ** 2))
    small = [abs(gamma_st(0.5, lam=(1 - b) / (1 + b)) - gamma_st_small_loss(0.5, (1 - b) / (1 + b)))
             for b in (0.004, 0.002)]
    ratio = small[0] / small[1]
    return Claim("L03", SECTION + ", Eq. L3b",
                 "First order in β: γ_st ≈ 1/3 + 2β(ζ+1/ζ)/(3√3), error O(β²)",
                 "Dalmont et al. 2005 (ref. dalmont:3294) not consulted here", rows[1][2],
                 _v(abs(ratio - 4) < 0.1), 0.1,
                 "ζ = 0.5: error " + ", ".join(f"{e:.2e} at λ = {la:g} (β = {b:.4f})" for la, b, e, _ in rows)
                 + f"; halving β from 0.004 divides it by {ratio:.3f} (4 for O(β²))",
                 dict(rows=rows, ratio=ratio))


@whole_claim("L04", SECTION)
def claim_threshold_existence():
    """An oscillation threshold below γ = 1 exists iff λ > (1-ζ)/(1+ζ) (β < ζ)."""
    z = 0.5
    lmin = lam_min(z)
    la = lmin * 0.98
    # G'(x*) decreases with γ, so its infimum over γ < 1 is the limit γ -> 1:
    # sample densely, ending within 1e-9 of 1, and report the smallest value
    g = np.concatenate([np.linspace(0.01, 0.99, 99), 1 - np.geomspace(1e-2, 1e-9, 30)])
    dg = np.array([_dG_numeric(v, z, la) for v in g])
    inf_dg, g_inf = float(dg.min()), float(g[dg.argmin()])
    above = gamma_st(z, lam=lmin * 1.02 + 0.0)
    ok = inf_dg > -1 and above < 1
    return Claim("L04", SECTION + ", Eq. L3",
                 "A static threshold below γ = 1 exists iff λ > (1-ζ)/(1+ζ); below that the fixed "
                 "point stays stable (G' > -1) for every γ < 1",
                 NOT_IN_ARTICLE, lmin, _v(ok), tolerance("L04"),
                 f"ζ = 0.5: λ_min = {lmin:.6f}; at λ = 0.98 λ_min the infimum of G'(x*) over γ < 1 "
                 f"is {inf_dg:.4f} > -1 (reached as γ -> 1; {g.size} values of γ up to "
                 f"{g_inf:.9f}); at 1.02 λ_min γ_st = {above:.4f}",
                 dict(min_dG=inf_dg, gamma_at_min=g_inf))


@whole_claim("L05", SECTION)
def claim_gamma_ss():
    """γ_ss(ζ, λ) = h(s_ss): G'(x*) = 0 there (the same Δ = γ - p as without losses)."""
    vals = {la: (gamma_ss(0.5, lam=la), _dG_numeric(gamma_ss(0.5, lam=la), 0.5, la))
            for la in (1.0, 0.95, 0.9)}
    worst = max(abs(v[1]) for v in vals.values())
    return Claim("L05", SECTION, "Superstable point with losses: G'(x*(γ_ss)) = 0 at γ_ss = h(s_ss)",
                 NOT_IN_ARTICLE, vals[0.95][0], _v(worst < 1e-12), 1e-12,
                 "ζ = 0.5: " + ", ".join(f"γ_ss = {g:.6f} (λ = {la:g}, G' = {d:.1e})"
                                        for la, (g, d) in vals.items()), dict(values=vals))


def _secant(f, x0, maxsteps=30):
    """Root of f near x0 by the secant method from x0 and x0 + 1/4 (the
    iteration of ``mpmath.findroot``'s default solver), on gmpy2 numbers at
    the current gmpy2 context precision; stops when a step is below
    2^10 ulp."""
    tol = gmpy2.mpfr(2) ** (10 - gmpy2.get_context().precision)
    x1 = x0 + gmpy2.mpfr("0.25")
    f0 = f(x0)
    for _ in range(maxsteps):
        f1 = f(x1)
        step = x1 - x0
        if not step:
            break
        slope = (f1 - f0) / step
        if not slope:
            break
        x0, x1, f0 = x1, x1 - f1 / slope, f1
        if abs(step) < tol * max(1, abs(x1)):
            break
    if abs(f(x1)) > tol:
        raise ValueError(f"no root of f near {x0}: |f| = {float(abs(f(x1))):.1e}")
    return x1


def _two_state(x, g, la, z=0.5, n=4000):
    for _ in range(n):
        x = float(G(x, g, z, lam=la))
    return abs(x - float(G(x, g, z, lam=la)))


@whole_claim("L06", SECTION)
def claim_extinction():
    """Eq. :eq:`eq-losses-ext`: the beating two-state regime disappears at γ_ext (saddle-node)."""
    z, la = 0.5, 0.9
    ge = gamma_extinction(z, lam=la)
    c = (1 - la ** 2) / (1 + la ** 2)
    s_m = (c + math.sqrt(c * c + 3 * z * z)) / (3 * z)
    start = (ge - s_m ** 2) / (1 + la ** 2)
    amp_below = _two_state(start, ge * 0.99, la)
    amp_above = _two_state(start, ge * 1.01, la)
    ok = amp_below > 0.1 and amp_above < 1e-6
    return Claim("L06", SECTION + ", Eq. L10",
                 "Extinction threshold: the beating two-state regime exists up to "
                 "γ_ext = s_m² + ζ s_m(1-s_m²)/c, c = (1-λ²)/(1+λ²); the fixed point is stable beyond γ = 1",
                 NOT_IN_ARTICLE, ge, _v(ok), 0.01,
                 f"ζ = 0.5, λ = 0.9: γ_ext = {ge:.5f}; iterating G: |x_n - x_(n+1)| = {amp_below:.3f} at "
                 f"0.99 γ_ext, {amp_above:.1e} at 1.01 γ_ext", dict(below=amp_below, above=amp_above))


@whole_claim("L07", SECTION)
def claim_beating():
    """The two-state regime starts beating at γ_b(ζ, λ) (λ = 1: 1/2)."""
    z, la = 0.5, 0.9
    gb = gamma_beating(z, lam=la)

    def max_delta(g):
        # 30 digits in a local gmpy2 context (no global precision is changed)
        with gmpy2.context(gmpy2.get_context(), precision=digits_to_bits(30)):
            gg, zz, ll = gmpy2.mpfr(g), gmpy2.mpfr(z), gmpy2.mpfr(la)     # the floats, exactly
            a = _secant(lambda x: G(G(x, gg, zz, lam=ll), gg, zz, lam=ll) - x, gmpy2.mpfr("0.27"))
            b = G(a, gg, zz, lam=ll)
            return float(max(gg - (a - ll * b), gg - (b - ll * a)))
    lo, hi = max_delta(gb - 0.002), max_delta(gb + 0.002)
    return Claim("L07", SECTION + ", Eq. L11",
                 "Beating threshold of the two-state regime with losses (λ = 1: γ = 1/2); "
                 "for small losses the attractor period-doubles near it",
                 "γ = 1/2 for λ = 1 (static diagram)", gb, _v(lo < 1 < hi), 0.002,
                 f"ζ = 0.5, λ = 0.9: γ_b = {gb:.5f}; on the period-2 orbit of G the closed state's Δ is "
                 f"{lo:.4f} at γ_b - 0.002 and {hi:.4f} at γ_b + 0.002", dict(lo=lo, hi=hi))


@whole_claim("L08", SECTION)
def claim_series_order():
    """The K-term lossy series solves φ(γ) = G(φ(γ-ε), γ) to O(ε^{K+1})."""
    ratios = {K: abs(series_residual(0.5, 0.5, 0.01, K, lam=0.9)
                     / series_residual(0.5, 0.5, 0.005, K, lam=0.9)) for K in (2, 4, 6)}
    worst = max(abs(r / 2 ** (K + 1) - 1) for K, r in ratios.items())
    return Claim("L08", SECTION + ", Eq. L7",
                 "Perturbation series of the lossy invariant curve to any order: residual O(ε^(K+1))",
                 "'may be hard to achieve analytically' (Discussion)", ratios[4], _v(worst < 0.1), 0.1,
                 "ζ = 0.5, λ = 0.9, γ = 0.5: residual(ε=0.01)/residual(ε=0.005) = "
                 + ", ".join(f"{r:.2f} for K = {K} (2^{K + 1} = {2 ** (K + 1)})" for K, r in ratios.items()),
                 dict(ratios=ratios))


@whole_claim("L09", SECTION)
def claim_quadratic_I_tilde():
    """Where the quadratic Ĩ (App. C) still holds with losses: its relative error is
    first order in γ - γ_st (the neglected cubic term)."""
    deltas = (0.01, 0.02, 0.05, 0.1, 0.2)
    rows = {}
    for la in (1.0, 0.95, 0.9):
        gst = gamma_st(0.5, lam=la)
        rows[la] = {d: float(I_tilde_quadratic(gst + d, 0.5, lam=la)
                             / I_tilde(gst + d, 0.5, lam=la) - 1) for d in deltas}
    # first order: doubling γ - γ_st from 0.01 to 0.02 doubles the relative error
    order = {la: r[0.02] / r[0.01] / 2 - 1 for la, r in rows.items()}
    worst = max(order.values(), key=abs)
    dt = {}
    for la in (1.0, 0.95):
        for g0 in (0.0, 0.25):
            exact = dynamic_threshold(0.5, 1e-3, g0, lam=la)
            quad = 2 * gamma_st(0.5, lam=la) - g0 - 2e-3
            dt[(la, g0)] = (exact, quad)
    tol = tolerance("L09")
    return Claim("L09", SECTION + ", App. C with losses",
                 "The quadratic Ĩ ≈ Ĩ''(γ_st)(γ-γ_st)²/2 holds near γ_st with losses too: its relative "
                 "error is first order in γ - γ_st",
                 "Ĩ ≈ 3√3ζ(γ-γ_st)²/2 (λ = 1)", round(worst, 4), _v(abs(worst) <= tol), tol,
                 "relative error at γ_st + " + "/".join(f"{d:g}" for d in deltas) + ": "
                 + "; ".join(f"λ = {la:g}: " + ", ".join(f"{v:+.3f}" for v in r.values())
                             for la, r in rows.items())
                 + "; error(0.02)/error(0.01)/2 - 1 = "
                 + ", ".join(f"{v:+.4f} (λ = {la:g})" for la, v in order.items())
                 + ". Far from γ_st the quadratic form fails: γ_dt (ε = 1e-3) exact vs the symmetric "
                 "2γ_st - γ_0 - 2ε it implies: "
                 + "; ".join(f"λ = {la:g}, γ_0 = {g0:g}: {e:.4f} vs {q:.4f}" for (la, g0), (e, q) in dt.items()),
                 dict(rows=rows, order=order, gamma_dt=dt))


@whole_claim("L10", SECTION)
def claim_erf_B():
    """The erf form of B (App. D) against the full integral, with losses."""
    out = {}
    for la in (1.0, 0.95):
        gst = gamma_st(0.5, lam=la)
        g = np.linspace(gst + 0.005, gst + 0.15, 30)
        a = np.asarray(log_B_integral(g, 0.5, 1e-3, 0.0, 1.0, lam=la))
        b = np.asarray(log_B_erf(g, 0.5, 1e-3, 0.0, 1.0, lam=la))
        out[la] = float(np.max(np.abs(a - b)))
    worst = max(out.values())
    tol = tolerance("L10")
    return Claim("L10", SECTION + ", App. D with losses",
                 "The erf form of B (quadratic Ĩ integrated in closed form, Ĩ''(γ_st) for 3√3ζ) "
                 "approximates the full integral of Eq. (bn) with losses as without",
                 "Eq. bngst2An (λ = 1)", worst, _v(worst <= tol), tol,
                 "ζ = 0.5, ε = 1e-3, γ_0 = 0, γ_st + 0.005 <= γ <= γ_st + 0.15: max |ln B_erf - ln B| = "
                 + ", ".join(f"{v:.2e} (λ = {la:g})" for la, v in out.items())
                 + " (largest at the first point; half of it in ln √B)", dict(max_abs_log=out))


#: γ_st, γ_dt and the 200-digit onset for each λ (ledger row L11) — the named
#: case :func:`clarinet_core.experiments.cases.lossy_onset_table`, computed once
onset_table = X.lossy_onset_table


@whole_claim("L11", SECTION)
def claim_onset_200_digits():
    """γ_dt (noiseless theory) against the onset of 200-digit simulations."""
    rows = onset_table()
    diffs = [abs(r["gamma_dt"] - r["gamma_onset"]) for r in rows if math.isfinite(r["gamma_dt"])]
    none_ok = all(math.isfinite(r["gamma_dt"]) == math.isfinite(r["gamma_onset"]) for r in rows)
    tol = tolerance("L11")
    ok = max(diffs) <= tol and none_ok
    # "no onset" holds only while the precision floor 10^-d stays below the amplitude
    # minimum of the noiseless envelope: the case without a threshold, at fewer digits
    caveat = ""
    for r in rows:
        if math.isfinite(r["gamma_dt"]):
            continue
        lw = log_w_min(0.5, 1e-3, 0.0, 1.0, lam=r["lam"]) / math.log(10)
        _, g100 = X.lossy_onset(0.5, 1e-3, 0.0, lam=r["lam"], digits=100)
        caveat += (f". λ = {r['lam']:g}: the noiseless envelope falls to 10^{lw:.1f} of its start, "
                   "so 'no onset' needs a precision floor below that: it holds at 200 digits; at "
                   "100 digits the run starts at γ = "
                   + ("none below 1" if g100 is None else f"{g100:.3f}"))
    return Claim("L11", SECTION,
                 "Losses delay the dynamic threshold: the noiseless γ_dt(λ) predicts the onset of 200-digit "
                 "simulations (ζ = 0.5, ε = 1e-3, γ_0 = 0, x_0 = 0); at 200 digits, no onset below γ = 1 "
                 "when Ĩ(1) < Ĩ(ε)",
                 NOT_IN_ARTICLE, max(diffs), _v(ok), tol,
                 "theory against simulations of the same map; "
                 + "; ".join(f"λ = {r['lam']:g}: γ_st {r['gamma_st']:.4f}, γ_dt {_g(r['gamma_dt'], 4)}, "
                           f"onset {_g(r['gamma_onset'], 3)}" for r in rows) + caveat,
                 dict(rows=rows))


@whole_claim("L12", SECTION)
def claim_onset_finite_precision():
    """γ_dt at precision a (σ_eff = a) against the onsets at 12 and 45 digits."""
    res = {}
    for la in (1.0, 0.95):
        for d in (12, 45):
            th = dynamic_threshold(0.5, 1e-3, 0.0, lam=la, digits=d)
            n, g = X.lossy_onset(0.5, 1e-3, 0.0, lam=la, digits=d)
            res[(la, d)] = (th, g)
    worst = max(abs(t - g) for t, g in res.values())
    tol = tolerance("L12")
    return Claim("L12", SECTION,
                 "With losses, finite precision a = 10^-d still acts as noise of level a: γ_dt from √B = 0.1 "
                 "predicts the onsets of d-digit runs",
                 "§3.2 (λ = 1)", worst, _v(worst <= tol), tol,
                 "theory against simulations of the same map; " + "; ".join(f"λ = {la:g}, a = 1e-{d}: theory {t:.4f}, onset {g:.3f}"
                           for (la, d), (t, g) in res.items()), dict(results=res))


@whole_claim("L13", SECTION)
def claim_recipe():
    """The recipe of Fig. algo with losses against the simulated interrupted ramp (the setting of Fig. sim09)."""
    d = X.lossy_sim09()          # ζ = 0.5, λ = 0.95, ε = 0.005, γ_M = 0.9, 60 digits
    P, A = d["pred"], d["act"]
    n_obs = next((int(n) for n in range(P.N_lin, len(A["w"])) if A["w"][n] > 0.1), None)
    n_pred = next((int(n) for n in range(P.N_lin, len(P.log_w)) if P.log_w[n] > math.log(0.1)), None)
    tol = tolerance("L13")
    ok = n_obs is not None and n_pred is not None and abs(n_obs - n_pred) <= tol
    return Claim("L13", SECTION + ", Fig. algo with losses",
                 "The four-step recipe with the lossy Ĩ, φ_ε, x* and G' predicts when an interrupted ramp "
                 "becomes macroscopic (ζ = 0.5, λ = 0.95, ε = 0.005, γ_M = 0.9, 60 digits)",
                 NOT_IN_ARTICLE, f"n = {n_pred} predicted, {n_obs} simulated", _v(ok), tol,
                 f"first n with |w_n| > 0.1: predicted {n_pred}, actual {n_obs} (M = {P.M}); "
                 f"growing phase: {branch_name(P.growing_branch, of_article=True)}; static phase: {branch_name(P.static_branch, of_article=True)}",
                 dict(n_pred=n_pred, n_obs=n_obs, M=P.M))


#: the claim functions of the chapter on losses, in the order of their ids
LOSS_CLAIM_FUNCTIONS = [claim_gamma_st_closed_form, claim_lossless_limit, claim_small_loss,
                        claim_threshold_existence, claim_gamma_ss, claim_extinction,
                        claim_beating, claim_series_order, claim_quadratic_I_tilde,
                        claim_erf_B, claim_onset_200_digits, claim_onset_finite_precision,
                        claim_recipe]


def all_loss_claims():
    """All ledger rows L01–L13, in order."""
    return [f() for f in LOSS_CLAIM_FUNCTIONS]
