"""Claim-by-claim reproduction of the article's quantitative statements (chapter 13).

Every function ``claim_*`` recomputes one statement of the article with
:mod:`clarinet_core` and returns a :class:`Claim`.  The only values typed in
here are the article's own printed values (``article_value``, strings, as
printed) and the article's printed formulas that are being checked
(Eqs. phi0–phi2, ExpPhi2, 16); every ``computed`` value and every
``verdict`` is computed.  :func:`all_claims` returns them all.

The heavier computations (simulations at high precision, noisy ensembles)
are cached with :func:`functools.lru_cache` and shared with the figures of
:mod:`clarinet_core.figures.appendix_figs` and with chapters 11–13.

Verdicts: ``"reproduced"``, ``"differs"``, ``"cannot be checked"``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import mpmath
import numpy as np
from scipy import optimize

from .envelope import (I_integral, I_tilde,
                       I_tilde_second_derivative, dynamic_threshold,
                       log_B_erf, log_B_integral, log_B_simplified, log_w_min,
                       n_perturbation_terms)
from .fixed_point import GAMMA_ST, d2G_fixed, dG_fixed, fixed_point, gamma_ss
from .invariant import perturbation_taylor, perturbation_terms
from .model import G
from .recipe import (actual_envelope, predict_envelope, reference_curve,
                     threshold_iteration, observed_threshold)
from .simulation import simulate, simulate_ensemble

__all__ = ["Claim", "REPRODUCED", "DIFFERS", "NOT_CHECKABLE", "all_claims",
           "summary_counts", "claims_markdown", "CLAIM_FUNCTIONS",
           "phi_closed_forms_max_difference", "phi2_printed_vs_series",
           "eq16_vs_eq18", "dyn_bif_thresholds", "sim09_envelopes",
           "transient_vs_eps", "noise_ensemble", "ensemble_threshold_stats",
           "series_term_magnitudes", "n_lin_grid", "claims_html"]

REPRODUCED = "reproduced"
DIFFERS = "differs"
NOT_CHECKABLE = "cannot be checked"
VERDICTS = (REPRODUCED, DIFFERS, NOT_CHECKABLE)

#: level |w_n| above which an oscillation is called macroscopic (as in
#: :func:`clarinet_core.dynamic_threshold`)
W_MACRO = 0.1


@dataclass
class Claim:
    """One quantitative statement of the article and its reproduction.

    Attributes
    ----------
    id : str
        Short identifier (``"C01"`` ...), used by the tests.
    section : str
        Where the article states it (section / appendix / equation).
    statement : str
        The statement, in the book's words.
    article_value : str
        The value *as printed* in the article ("" if none is printed).
    computed : float or str
        What clarinet_core computes (a number, or a short string when the
        claim has several numbers).
    verdict : str
        One of :data:`VERDICTS`, decided from ``computed`` and ``tolerance``.
    tolerance : float or None
        Accepted deviation of ``computed`` from the reference quantity
        (absolute unless said otherwise in ``note``).
    note : str
        The reason in numbers (especially when the verdict is "differs").
    details : dict
        Supporting numbers (used by the tests and the chapter).
    """
    id: str
    section: str
    statement: str
    article_value: str
    computed: object
    verdict: str
    tolerance: object
    note: str = ""
    details: dict = field(default_factory=dict, repr=False)

    def __post_init__(self):
        if self.verdict not in VERDICTS:
            raise ValueError(f"verdict = {self.verdict!r} must be one of {VERDICTS}")


def _verdict(ok):
    return REPRODUCED if ok else DIFFERS


# ==========================================================================
# shared computations (cached)
# ==========================================================================
def phi_closed_forms(gamma, zeta):
    """The article's printed Eqs. (phi0), (phi1), (phi2) (the claim under test)."""
    g = np.asarray(gamma, float)
    z = float(zeta)
    s = np.sqrt(g)
    p0 = z / 2 * (1 - g) * s
    p1 = (1 - 3 * g) * z * ((3 * g - 1) * z + 2 * s) / (16 * g)
    p2 = -(9 * g ** 2 - 1) * z ** 2 * (5 * z * (3 * g - 1) + 8 * s) / (256 * g ** 2.5)
    return p0, p1, p2


def phi_closed_forms_max_difference(zeta=0.5, gamma_lo=0.05, gamma_hi=0.99, n=400):
    """max_γ |φ_i^{series}(γ) - φ_i^{Eq.}(γ)| for i = 0, 1, 2 (App. B.3).

    ``φ_i^{series}`` is :func:`clarinet_core.perturbation_terms` (automatic
    recursion); ``φ_i^{Eq.}`` are the printed Eqs. (phi0)–(phi2).

    Returns
    -------
    list of 3 floats
    """
    g = np.linspace(gamma_lo, gamma_hi, n)
    auto = perturbation_terms(g, zeta, 2)
    printed = phi_closed_forms(g, zeta)
    return [float(np.max(np.abs(np.asarray(a) - b))) for a, b in zip(auto, printed)]


def phi2_printed_vs_series(zeta=0.5, gamma=(0.15, 0.3, 0.5, 0.7, 0.9)):
    """φ_2 from the generic Eq. (ExpPhi2) as printed, as re-derived, and from the series.

    Eq. (ExpPhi2) as printed is
    ``[G'(2φ1φ0' - φ1² - φ0'²) + G''(2φ1 - φ0'')] / (2(G'-1))``.  Collecting
    the ε² terms of ``φ(γ) = G(φ(γ-ε), γ)`` gives instead
    ``[G'(2φ1' - φ0'') - G''(φ1 - φ0')²] / (2(G'-1))`` (G' and G'' swapped
    and a prime missing on φ1 in the printed form).

    Returns
    -------
    dict with arrays ``gamma``, ``series``, ``printed``, ``rederived``.
    """
    g = np.asarray(gamma, float)
    T = perturbation_taylor(g, zeta, 3)
    p0d, p0dd = T[0][:, 1], 2 * T[0][:, 2]
    p1, p1d = T[1][:, 0], T[1][:, 1]
    G1 = np.asarray(dG_fixed(g, zeta))
    G2 = np.asarray(d2G_fixed(g, zeta))
    printed = (G1 * (2 * p1 * p0d - p1 ** 2 - p0d ** 2) + G2 * (2 * p1 - p0dd)) / (2 * (G1 - 1))
    rederived = (G1 * (2 * p1d - p0dd) - G2 * (p1 - p0d) ** 2) / (2 * (G1 - 1))
    phi1_generic = G1 * p0d / (G1 - 1)                      # Eq. ExpPhi1
    return dict(gamma=g, series=T[2][:, 0], printed=printed, rederived=rederived,
                phi1_series=p1, phi1_generic=phi1_generic)


def eq16_vs_eq18(gamma=0.42, zeta=0.5, digits=40):
    """G''(x*) three ways: finite differences of G, Eq. (18), Eq. (16) at p = 0.

    The finite difference is ``mpmath.diff`` of :func:`clarinet_core.G` at the
    fixed point, at ``digits`` digits.  The printed second form of Eq. (16),
    ``-8ζ(-3γ+3p-1)/(2√(γ-p) + ζ(3(p-γ)+1))³``, is evaluated at p = 0.

    Returns
    -------
    dict: ``finite_difference``, ``eq18``, ``eq16_p0`` (floats).
    """
    with mpmath.workdps(digits):
        z = mpmath.mpf(zeta)
        g = mpmath.mpf(gamma)
        xs = fixed_point(g, z)
        fd = mpmath.diff(lambda x: G(x, g, z), xs, 2)
        eq18 = d2G_fixed(g, z)
        p = 0
        eq16 = -8 * z * (-3 * g + 3 * p - 1) / (2 * mpmath.sqrt(g - p) + z * (3 * (p - g) + 1)) ** 3
        return dict(finite_difference=float(fd), eq18=float(eq18), eq16_p0=float(eq16))


@lru_cache(maxsize=8)
def dyn_bif_thresholds(zeta=0.5, eps=1e-3, gamma0=0.0, x0=0.5, digits=(12, 45, 200),
                       n_iter=990):
    """Fig. dyn_bif_digramArtRecNo: observed and predicted dynamic thresholds.

    For each precision a = 10**-d the map is simulated at ``d`` digits; the
    observed threshold is the first γ_n (after γ_st) with
    ``|x_n - x*(γ_n)| > 0.1``; the predictions are
    :func:`clarinet_core.dynamic_threshold` with σ = a and with σ = 0.

    Returns
    -------
    dict: ``digits``, ``observed`` (γ), ``n_observed``, ``predicted_sigma_a``,
    ``predicted_ideal``.
    """
    obs, nobs, pred = [], [], []
    for d in digits:
        g, x = simulate(zeta, eps, gamma0, x0, n_iter, digits=d)
        n, g_obs = observed_threshold(g, x, zeta, W_MACRO)
        nobs.append(n)
        obs.append(g_obs if n is not None else math.nan)
        pred.append(dynamic_threshold(zeta, eps, gamma0, sigma=10.0 ** -d))
    ideal = dynamic_threshold(zeta, eps, gamma0, sigma=0.0)
    return dict(digits=tuple(digits), observed=tuple(obs), n_observed=tuple(nobs),
                predicted_sigma_a=tuple(pred), predicted_ideal=ideal)


@lru_cache(maxsize=4)
def sim09_envelopes(zeta=0.5, eps=0.005, gamma0=1e-4, x0=0.5, gamma_M=0.9, digits=60,
                    order=8):
    """Fig. sim09: actual envelopes with the 8-term series and with the accurate curve.

    Returns
    -------
    dict with ``n``, ``prediction`` (log10), ``actual_series`` and
    ``actual_accurate`` (|w_n|, float64), the :class:`Prediction`.
    """
    p = predict_envelope(zeta, eps, gamma0, x0, gamma_M, digits=digits, order=order)
    N = int(p.n[-1])
    _, x = simulate(zeta, eps, gamma0, x0, N, gamma_M=gamma_M, digits=digits)
    rs = reference_curve(zeta, eps, gamma0, N, gamma_M=gamma_M, order=order)
    ra = reference_curve(zeta, eps, gamma0, N, gamma_M=gamma_M, method="accurate",
                         digits=digits, order=order)
    # the subtraction must be done at the simulation's precision
    with mpmath.workdps(digits):
        ws = actual_envelope(x, rs)
        wa = actual_envelope(x, ra)
    return dict(n=p.n, prediction=p.log10_w, actual_series=ws, actual_accurate=wa,
                pred=p)


def _log10_gap(w, log10_pred):
    with np.errstate(divide="ignore"):
        return np.log10(np.maximum(w, 1e-300)) - log10_pred


def transient_vs_eps(zeta=0.5, gamma_M=0.5, gamma0=1e-4, x0=0.5, digits=40,
                     M_values=(250, 170, 120, 80, 50, 35, 25), n_after=120):
    """Transient time after an interruption below γ_dt, for several ramp rates.

    The ramp rates are ``ε = (γ_M - γ_0)/M`` so that the ramp ends exactly on
    γ_M (no partial last step).  Observed: first n > M with
    ``|x_n - x*(γ_M)| > 0.1`` in a simulation at ``digits`` digits;
    predicted: the same crossing of the envelope of
    :func:`clarinet_core.predict_envelope`.

    Returns
    -------
    dict of arrays: ``eps``, ``M``, ``observed``, ``predicted`` (iterations
    after M), ``w_plus_M``, ``branch``; and ``per_decade``: the slope
    ``-ln 10 / ln|G'(x*(γ_M))|`` (iterations per decade of ε) expected when
    ``w⁺_M ∝ ε``.
    """
    eps_l, Ms, obs, pred, wp, br, gdt = [], [], [], [], [], [], []
    for M in M_values:
        e = (gamma_M - gamma0) / M
        p = predict_envelope(zeta, e, gamma0, x0, gamma_M, digits=digits, n_after=n_after)
        N = int(p.n[-1])
        _, x = simulate(zeta, e, gamma0, x0, N, gamma_M=gamma_M, digits=digits)
        w = np.abs(np.array([float(v) for v in x]) - float(fixed_point(gamma_M, zeta)))
        n_o = threshold_iteration(w, W_MACRO, start=p.M + 1)
        n_p = threshold_iteration(np.exp(p.log_w), W_MACRO, start=p.M + 1)
        eps_l.append(e)
        Ms.append(p.M)
        obs.append(np.nan if n_o is None else n_o - p.M)
        pred.append(np.nan if n_p is None else n_p - p.M)
        wp.append(p.w_plus_M)
        br.append(p.static_branch)
        gdt.append(dynamic_threshold(zeta, e, gamma0, sigma=10.0 ** -digits))
    lg = math.log(abs(float(dG_fixed(gamma_M, zeta))))
    return dict(eps=np.array(eps_l), M=np.array(Ms), observed=np.array(obs, float),
                predicted=np.array(pred, float), w_plus_M=np.array(wp),
                branch=tuple(br), gamma_dt=np.array(gdt),
                per_decade=-math.log(10) / lg)


_transient_cached = lru_cache(maxsize=8)(transient_vs_eps)


@lru_cache(maxsize=8)
def noise_ensemble(zeta=0.5, eps=0.01, gamma0=0.1, x0=0.5, sigma=1e-4, n_runs=1000,
                   n_iter=85, seed=2015, noise_on="gamma", progress=False):
    """Ensemble of noisy float64 runs of Fig. sim-noise (§5.3), cached.

    Returns
    -------
    dict: ``gamma``, ``w`` (n_runs × N+1 array of |x_n - φ_ε(γ_n)|, 8-term
    series), ``thresholds`` (first n >= 10 with |w_n| > 0.1), ``rms``.
    """
    g, X = simulate_ensemble(zeta, eps, gamma0, x0, n_iter, n_runs, sigma=sigma,
                             seed=seed, noise_on=noise_on, progress=progress)
    ref = reference_curve(zeta, eps, gamma0, n_iter)
    W = np.abs(X - ref)
    th = np.array([threshold_iteration(w, W_MACRO, start=10) for w in W], dtype=float)
    rms = np.sqrt(np.mean(W ** 2, axis=0))
    return dict(gamma=g, w=W, thresholds=th, rms=rms)


def ensemble_threshold_stats(thresholds):
    """Mean, std, min, max and 5/25/50/75/95 percentiles of threshold iterations."""
    t = np.asarray(thresholds, float)
    t = t[np.isfinite(t)]
    pc = np.percentile(t, [5, 25, 50, 75, 95])
    return dict(n=int(t.size), mean=float(t.mean()), std=float(t.std()),
                min=float(t.min()), max=float(t.max()),
                p5=float(pc[0]), p25=float(pc[1]), p50=float(pc[2]),
                p75=float(pc[3]), p95=float(pc[4]))


def _rms_over_sqrtB(ens, zeta, eps, sigma, gamma_lo=0.4, gamma_hi=0.55):
    g = ens["gamma"]
    sel = np.nonzero((g >= gamma_lo) & (g <= gamma_hi))[0]
    lb = np.asarray(log_B_simplified(g[sel], zeta, eps, sigma))
    ratio = ens["rms"][sel] / np.exp(lb / 2)
    return float(np.exp(np.mean(np.log(ratio)))), float(ratio.min()), float(ratio.max())


def series_term_magnitudes(gamma=0.5, zeta=0.5, order=65,
                           eps_values=(0.1, 0.05, 0.01, 0.001)):
    """|ε^i φ_i(γ)|, i = 0..K, for several ε (App. B: the series is asymptotic).

    Returns
    -------
    dict: ``i``, ``phi`` (|φ_i|), ``terms`` {ε: array}, ``argmin`` {ε: i of the
    smallest term}.
    """
    T = np.abs(np.array([float(v) for v in _terms_cached(float(gamma), float(zeta), int(order))]))
    i = np.arange(order + 1)
    terms = {e: T * float(e) ** i for e in eps_values}
    return dict(i=i, phi=T, terms=terms,
                argmin={e: int(np.argmin(v)) for e, v in terms.items()})


@lru_cache(maxsize=16)
def _terms_cached(gamma, zeta, order):
    return tuple(float(v) for v in perturbation_terms(gamma, zeta, order))


@lru_cache(maxsize=2)
def n_lin_grid(zeta=0.5, gamma_M=0.6, gamma0s=(1e-4, 0.02, 0.05, 0.1, 0.2),
               eps_values=(0.002, 0.005, 0.01, 0.02), x0s=(-0.5, 0.0, 0.5)):
    """N_lin of :func:`clarinet_core.predict_envelope` over a grid of (γ_0, ε, x_0).

    Returns
    -------
    dict: ``N_lin`` array of shape (len(gamma0s), len(eps_values), len(x0s)),
    and the axes.
    """
    out = np.empty((len(gamma0s), len(eps_values), len(x0s)), int)
    for a, g0 in enumerate(gamma0s):
        for b, e in enumerate(eps_values):
            for c, x0 in enumerate(x0s):
                out[a, b, c] = predict_envelope(zeta, e, g0, x0, gamma_M).N_lin
    return dict(N_lin=out, gamma0s=gamma0s, eps_values=eps_values, x0s=x0s)


def _ensemble_threshold_single(zeta, eps, gamma0, x0, n_iter, sigma, noise_on, n_runs, seed):
    g, X = simulate_ensemble(zeta, eps, gamma0, x0, n_iter, n_runs, sigma=sigma,
                             seed=seed, noise_on=noise_on)
    xs = np.asarray(fixed_point(g, zeta))
    n_st = int(math.ceil((GAMMA_ST - gamma0) / eps))
    th = [threshold_iteration(np.abs(x - xs), W_MACRO, start=n_st) for x in X]
    th = np.array([np.nan if t is None else g[t] for t in th], float)
    return float(np.nanmean(th)), float(np.nanstd(th))


@lru_cache(maxsize=2)
def precision_vs_noise(zeta=0.5, eps=1e-3, gamma0=0.0, x0=0.5, levels=(5, 12),
                       n_iter=990, n_runs=100, seed=7):
    """Observed dynamic threshold (γ) with precision a = 10**-d vs noise σ = a.

    For each d: a simulation at d digits (no noise) and float64 ensembles
    with uniform noise of σ = 10**-d on γ and on x.

    Returns
    -------
    dict: {d: (γ_precision, (mean, std) noise on γ, (mean, std) noise on x)}
    """
    res = {}
    for d in levels:
        g, x = simulate(zeta, eps, gamma0, x0, n_iter, digits=d)
        n, g_obs = observed_threshold(g, x, zeta, W_MACRO)
        s = 10.0 ** -d
        ng = _ensemble_threshold_single(zeta, eps, gamma0, x0, n_iter, s, "gamma", n_runs, seed)
        nx = _ensemble_threshold_single(zeta, eps, gamma0, x0, n_iter, s, "x", n_runs, seed + 1)
        res[d] = (g_obs if n is not None else math.nan, ng, nx)
    return res


# ==========================================================================
# the claims
# ==========================================================================
def claim_gamma_st():
    """§2.2: the static oscillation threshold is γ_st = 1/3 (any ζ)."""
    roots = [optimize.brentq(lambda g: float(dG_fixed(g, z)) + 1, 0.1, 0.9, xtol=1e-15)
             for z in (0.2, 0.5, 0.8)]
    ok = max(abs(r - 1 / 3) for r in roots) < 1e-12
    return Claim("C01", "§2.2", "Static oscillation threshold: G'(x*(γ)) = -1 at γ_st = 1/3, for any ζ",
                 "γ_st = 1/3", roots[1], _verdict(ok), 1e-12,
                 "root of G'(x*)+1 for ζ = 0.2, 0.5, 0.8: " + ", ".join(f"{r:.15f}" for r in roots),
                 dict(roots=roots))


def claim_gamma_ss():
    """§4.1: a superstable point γ_ss with G'(x*(γ_ss)) = 0 exists below γ_st."""
    g = float(gamma_ss(0.5))
    d = float(dG_fixed(g, 0.5))
    ok = abs(d) < 1e-12 and 0 < g < GAMMA_ST
    return Claim("C02", "§4.1", "Superstable point γ_ss, defined by G'(x*(γ_ss)) = 0, lies below γ_st (ζ = 1/2)",
                 "(defined, no value printed)", g, _verdict(ok), 1e-12,
                 f"γ_ss(1/2) = {g:.6f}; G'(x*(γ_ss)) = {d:.1e}; the article prints no value",
                 dict(dG=d))


def claim_I_second_derivative():
    """App. C: Ĩ''(γ_st) = 3√3 ζ."""
    zs = (0.2, 0.5, 0.8)
    vals = [I_tilde_second_derivative(z) for z in zs]
    rel = max(abs(v / (3 * math.sqrt(3) * z) - 1) for v, z in zip(vals, zs))
    return Claim("C03", "App. C, Eq. wngst", "Curvature of Ĩ at the static threshold: Ĩ''(γ_st) = 3√3ζ",
                 "3√3ζ (= 2.598 at ζ = 1/2)", vals[1], _verdict(rel < 1e-8), 1e-8,
                 f"numerical d/dγ ln|G'(x*)| at γ_st; max relative deviation from 3√3ζ over ζ = 0.2, 0.5, 0.8: {rel:.1e}",
                 dict(values=vals, rel=rel))


def claim_I_tilde_zero_slope():
    """App. C: Ĩ(γ_st) = 0 and Ĩ'(γ_st) = 0."""
    i0 = float(I_tilde(GAMMA_ST, 0.5))
    i1 = float(np.log(abs(dG_fixed(GAMMA_ST, 0.5))))
    v = max(abs(i0), abs(i1))
    return Claim("C04", "App. C", "Ĩ(γ_st) = 0 and Ĩ'(γ_st) = ln|G'(x*(γ_st))| = 0",
                 "0 and 0", v, _verdict(v < 1e-12), 1e-12,
                 f"Ĩ(γ_st) = {i0:.1e}, Ĩ'(γ_st) = {i1:.1e}")


def claim_I_drop():
    """§3.2: Ĩ drops by 0.3 from γ = 0 to γ_st (ζ = 1/2)."""
    d = float(I_tilde(0.0, 0.5) - I_tilde(GAMMA_ST, 0.5))
    return Claim("C05", "§3.2, Fig. wn05", "Drop of Ĩ between γ ≈ 0 and its minimum at γ_st (ζ = 1/2)",
                 "0.3", d, _verdict(abs(d - 0.3) <= 0.05), 0.05,
                 f"Ĩ(0) - Ĩ(γ_st) = {d:.4f} (printed with one digit)")


def claim_exp30():
    """§3.2: ε = 1/100 gives a minimum amplitude exp(-30) ≈ 1e-13."""
    lw = log_w_min(0.5, 0.01, 0.0, 1.0)
    v = math.exp(lw)
    ok = abs(math.log10(math.exp(-30)) + 13) < 0.5 and abs(lw / math.log(10) + 13) < 0.5
    return Claim("C06", "§3.2, Eq. 4", "Minimum amplitude for ε = 1/100, γ_0 = 0, |w_0| = 1: exp(-30) ≈ 1e-13",
                 "exp(−30) ≃ 1e-13", v, _verdict(ok), 0.5,
                 f"exp(−30) = {math.exp(-30):.2e}; with the exact drop (Eq. 4) w_min = exp({lw:.2f}) = {v:.2e}; "
                 "tolerance: 0.5 in log10", dict(log_w_min=lw))


def claim_exp300():
    """§3.2: ε = 1/1000 gives exp(-300) ≈ 5e-131."""
    lw = log_w_min(0.5, 0.001, 0.0, 1.0)
    l10 = lw / math.log(10)
    e300 = -300 / math.log(10)
    ok = abs(10 ** (e300 - math.floor(e300)) - 5) < 0.5
    return Claim("C07", "§3.2, Eq. 4", "Minimum amplitude for ε = 1/1000: exp(-300) ≈ 5e-131",
                 "exp(−300) ≃ 5×10⁻¹³¹", f"exp(−300) = {mpmath.nstr(mpmath.exp(-300), 3)}; w_min = 10^{l10:.2f}",
                 _verdict(ok), 0.5,
                 f"the arithmetic exp(−300) = {mpmath.nstr(mpmath.exp(-300), 3)} is right; with the exact drop "
                 f"{-lw * 0.001:.4f} (not 0.3) Eq. 4 gives w_min = {mpmath.nstr(mpmath.exp(lw), 3)}",
                 dict(log10_w_min=l10, mantissa=10 ** (e300 - math.floor(e300))))


def claim_n_terms_100():
    """§3.2, Eq. CondNumPeTer: 7 terms for ε = 1/100."""
    lw = log_w_min(0.5, 0.01, 0.0, 1.0)
    n = n_perturbation_terms(0.01, math.exp(lw))
    return Claim("C08", "§3.2, Eq. CondNumPeTer", "Perturbation terms needed for ε = 1/100 (a_IC = w_min)",
                 "n = 7", n, _verdict(math.ceil(n) == 7), 0.5,
                 f"log10(w_min)/log10(ε) = {n:.2f}, rounded up: {math.ceil(n)}")


def claim_n_terms_1000():
    """§3.2, Eq. CondNumPeTer: 65 terms for ε = 1/1000."""
    lw = log_w_min(0.5, 0.001, 0.0, 1.0)
    n_wmin = n_perturbation_terms(0.001, math.exp(lw))
    n_200 = n_perturbation_terms(0.001, 1e-200)
    ok = abs(n_wmin - 65) <= 1
    return Claim("C09", "§3.2, Eq. CondNumPeTer", "Perturbation terms needed for ε = 1/1000",
                 "n = 65", n_wmin, _verdict(ok), 1.0,
                 f"with a_IC = w_min = 10^{lw / math.log(10):.1f} (the article's own rule) n = {n_wmin:.1f}; "
                 f"65 is not obtained: a_IC = 1e-200 (the finest precision of Fig. dyn_bif) gives {n_200:.1f}, "
                 f"n = 65 corresponds to a_IC = 1e-195",
                 dict(n_wmin=n_wmin, n_1e200=n_200))


def claim_I_vs_I_tilde():
    """§3.1: |I - Ĩ| is much smaller than ε (Fig. wn05, ζ = 1/2, ε = 1/20)."""
    e = 0.05
    g = np.linspace(0.1, 0.95, 171)
    d = np.abs(np.asarray(I_integral(g, 0.5, e)) - np.asarray(I_tilde(g, 0.5)))
    up = g >= GAMMA_ST
    mx, mx_up = float(d.max()), float(d[up].max())
    return Claim("C10", "§3.1, Fig. wn05", "Error of Ĩ (Eq. approx_in) against I (Eq. in): smaller than ε, ε = 1/20",
                 "much smaller than ε = 0.05", mx, _verdict(mx < e), e,
                 f"max |I − Ĩ| over γ ∈ [0.1, 0.95] = {mx:.4f} = {mx / e:.2f} ε (at γ = {g[d.argmax()]:.2f}); "
                 f"over [γ_st, 0.95]: {mx_up:.4f} = {mx_up / e:.2f} ε. Smaller than ε, but only ~4–8 times "
                 "smaller. I uses the invariant curve with 4 terms.",
                 dict(max_all=mx, max_above_st=mx_up))


def _dyn_claim(k, cid):
    r = dyn_bif_thresholds()
    d = r["digits"][k]
    o, p = r["observed"][k], r["predicted_sigma_a"][k]
    tol = 0.03
    return Claim(cid, "§3.2, Fig. dyn_bif_digramArtRecNo",
                 f"Dynamic threshold with precision a = 1e-{d} (ζ = 0.5, ε = 1e-3, γ_0 = 0)",
                 "(figure only; thresholds not printed)", o,
                 _verdict(abs(o - p) <= tol), tol,
                 f"simulation at {d} digits: |x_n − x*| > 0.1 at γ = {o:.3f} (n = {r['n_observed'][k]}); "
                 f"predicted γ_dt(σ = a) = {p:.3f}; ideal (σ = 0) γ_dt = {r['predicted_ideal']:.3f}",
                 dict(predicted=p, ideal=r["predicted_ideal"]))


def claim_dyn_12():
    return _dyn_claim(0, "C11")


def claim_dyn_45():
    return _dyn_claim(1, "C12")


def claim_dyn_200():
    return _dyn_claim(2, "C13")


def claim_precision_below_wmin():
    """§3.2: with a < w_min the simulation reaches the ideal threshold."""
    r = dyn_bif_thresholds()
    lw = log_w_min(0.5, 1e-3, 0.0, 1.0) / math.log(10)
    o200 = r["observed"][2]
    ok = abs(o200 - r["predicted_ideal"]) < 0.01 and abs(r["observed"][0] - r["predicted_ideal"]) > 0.1
    return Claim("C14", "§3.2", "Precision finer than w_min reproduces the ideal system; coarser precision lowers γ_dt",
                 "a < w_min required", o200 - r["predicted_ideal"], _verdict(ok), 0.01,
                 f"w_min = 10^{lw:.1f}; a = 1e-200 < w_min: observed − ideal = {o200 - r['predicted_ideal']:+.4f}; "
                 f"a = 1e-12: {r['observed'][0] - r['predicted_ideal']:+.3f}, a = 1e-45: "
                 f"{r['observed'][1] - r['predicted_ideal']:+.3f}")


def _sim06_prediction(digits=None):
    return predict_envelope(0.5, 0.01, 1e-4, 0.5, 0.6, digits=digits)


def claim_n_lin_sim06():
    """§5.1: 6 explicit iterations (N_lin) for Fig. sim06."""
    p = _sim06_prediction()
    w = np.exp(p.log_w[:8])
    return Claim("C15", "§5.1, Fig. sim06", "Explicit iterations before the linear approximation (N_lin) in Fig. sim06",
                 "N_lin = 6", p.N_lin, _verdict(p.N_lin == 6), 0,
                 f"criterion of §4.1 (|w_n| < ε and γ_n > γ_ss = {float(gamma_ss(0.5)):.4f}) is met first at "
                 f"n = {p.N_lin}: |w_4| = {w[4]:.1e}, |w_5| = {w[5]:.1e} (γ_5 = {p.gamma[5]:.4f}); the article's 6 "
                 "is one more (a stricter, unstated criterion)",
                 dict(w=w.tolist()))


def claim_n_lin_usually_lt5():
    """§4.1: 'a few explicit iterations (usually less than 5)'."""
    r = n_lin_grid()
    N = r["N_lin"]
    frac = float(np.mean(N < 5))
    low = N[0]                                  # γ_0 = 1e-4 (the article's examples)
    return Claim("C16", "§4.1", "Explicit iterations are 'usually less than 5'",
                 "usually < 5", frac, _verdict(frac > 0.5), 0.5,
                 f"fraction of (γ_0, ε, x_0) grid with N_lin < 5: {frac:.2f} (60 cases, γ_0 ∈ [1e-4, 0.2], "
                 f"ε ∈ [0.002, 0.02]); median {np.median(N):.0f}, max {N.max()} (γ_0 = 1e-4: the superstable "
                 f"point forces N_lin = {low.min()}–{low.max()})",
                 dict(N_lin=N))


def claim_branch_sim06():
    """§5.1: w_M^+ from Eq. 141 (w̃⁻(γ_M) ≪ |φ - x*|)."""
    p = _sim06_prediction(digits=40)
    ratio = math.exp(p.log_w_minus_M) / abs(p.gap_M)
    return Claim("C17", "§5.1, Eq. 141", "Fig. sim06 starts the plateau from Eq. 141 (w̃⁻(γ_M) ≪ |φ_ε − x*|)",
                 "Eq. 141", p.static_branch, _verdict(p.static_branch == "eq141"), None,
                 f"w̃⁻(γ_M)/|φ_ε(γ_M) − x*(γ_M)| = {ratio:.1e}", dict(ratio=ratio))


def claim_branch_sim09():
    """§5.2: w_M^+ = w̃⁻(γ_M) (Eq. 14, amplitude above the gap)."""
    p = sim09_envelopes()["pred"]
    ratio = math.exp(p.log_w_minus_M) / abs(p.gap_M)
    return Claim("C18", "§5.2, Eq. 14", "Fig. sim09: the amplitude at M exceeds the gap, w⁺_M from Eq. 14",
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


def _sim09_accurate_from():
    """First n where the 'accurate' reference is the swept orbit (below: the 8-term series)."""
    from .invariant import invariant_curve_grid
    _, info = invariant_curve_grid(0.5, 0.005, 1e-4, 179, digits=60, return_info=True)
    return info["n_forward_start"] or 0


def claim_sim09_valid_range():
    """§5.2: the prediction is valid between n = 4 and n = 160."""
    r = sim09_envelopes()
    gap = _log10_gap(r["actual_accurate"], r["prediction"])
    n_a = _sim09_accurate_from()
    n = np.arange(gap.size)
    checked = ((n >= 4) & (n <= 10)) | ((n >= n_a) & (n <= 160))
    worst = float(np.max(np.abs(gap[checked])))
    lo, hi = _valid_interval(np.where(n < n_a, 0.0, gap)[:gap.size], 1.0)
    ok = worst <= 1.0
    return Claim("C19", "§5.2, Fig. sim09", "Prediction valid between n = 4 and n = 160 (within a factor 10)",
                 "4 < n < 160", worst, _verdict(ok), 1.0,
                 f"max |log10(|w_n|/w̃_n)| = {worst:.2f} on n = 4…10 and n = {n_a}…160, where the reference "
                 f"is accurate: the 8-term series for n ≤ 10, the invariant orbit at 60 digits "
                 f"(cc.reference_curve(method='accurate')) for n ≥ {n_a}"
                 + (f"; in between that reference falls back on the 8-term series, so 10 < n < {n_a} "
                    f"cannot be assessed" if n_a > 11 else "") + ". The prediction stays within a "
                 f"factor 10 up to n = {hi} (M = {r['pred'].M})", dict(worst=worst, n_accurate=n_a, hi=hi))


def claim_sim09_actual_envelope():
    """§5.2: the 'actual envelope' is wrong for 10 < n < 130 (8-term invariant curve)."""
    r = sim09_envelopes()
    gs = _log10_gap(r["actual_series"], r["prediction"])
    ga = _log10_gap(r["actual_accurate"], r["prediction"])
    n_a = _sim09_accurate_from()
    sl = slice(10, 131)
    sa = slice(n_a, 131)
    ms, ms_a, ma = (float(np.max(np.abs(gs[sl]))), float(np.max(np.abs(gs[sa]))),
                    float(np.max(np.abs(ga[sa]))))
    bad = np.nonzero(np.abs(gs[:161]) > 1)[0]
    bad = bad[bad >= 4]
    ok = ms_a > 3 and ma < 1
    return Claim("C20", "§5.2, Fig. sim09",
                 "Disagreement for 10 < n < 130 is due to the 8-term invariant curve, not to the prediction",
                 "10 < n < 130", f"{bad.min()}–{bad.max()}" if bad.size else "none", _verdict(ok), 1.0,
                 f"with the 8-term series the actual envelope is off the prediction by more than a factor 10 "
                 f"for n = {bad.min()}…{bad.max()} (up to {ms:.1f} decades on 10…130). With the invariant orbit "
                 f"at 60 digits, available from n = {n_a}: {ma:.2f} decades on {n_a}…130 (series: {ms_a:.1f}): "
                 f"the disagreement goes away where the accurate curve exists",
                 dict(max_series=ms, max_series_from_na=ms_a, max_accurate=ma, n_accurate=n_a,
                      bad=(int(bad.min()), int(bad.max())) if bad.size else None))


def claim_sim06_advance():
    """§5.1: the prediction is slightly in advance of the actual envelope."""
    p = _sim06_prediction(digits=40)
    N = int(p.n[-1])
    _, x = simulate(0.5, 0.01, 1e-4, 0.5, N, gamma_M=0.6, digits=40)
    ref = reference_curve(0.5, 0.01, 1e-4, N, gamma_M=0.6, method="accurate", digits=40)
    with mpmath.workdps(40):
        w = actual_envelope(x, ref)
    n_o = threshold_iteration(w, W_MACRO, start=p.M + 1)
    n_p = threshold_iteration(np.exp(p.log_w), W_MACRO, start=p.M + 1)
    return Claim("C21", "§5.1, Fig. sim06", "The prediction is slightly in advance of the actual envelope",
                 "slightly in advance", n_o - n_p, _verdict(0 < n_o - n_p <= 5), 5,
                 f"|w_n| reaches 0.1 at n = {n_o} in the simulation and at n = {n_p} in the prediction "
                 f"(advance of {n_o - n_p} iterations)", dict(n_obs=n_o, n_pred=n_p))


def claim_noise_shift():
    """§5.3: the actual envelope shifts by about 4 iterations across noise samples."""
    ens = noise_ensemble()
    s = ensemble_threshold_stats(ens["thresholds"])
    half90 = (s["p95"] - s["p5"]) / 2
    ok = 2 <= half90 <= 6
    return Claim("C22", "§5.3, Fig. sim-noise", "Across noise samples the envelope shifts left/right by about 4 iterations",
                 "about 4 iterations", half90, _verdict(ok), 2.0,
                 f"{s['n']} runs (σ = 1e-4 on γ): threshold iteration mean {s['mean']:.1f}, std {s['std']:.2f}, "
                 f"min {s['min']:.0f}, max {s['max']:.0f}, 5–95 % {s['p5']:.0f}–{s['p95']:.0f} "
                 f"(half-width {half90:.1f}); tolerance: 4 ± 2", dict(stats=s))


def claim_noise_rms_vs_B():
    """§5.3: the average envelope is √B (Eq. bngstwn1) with σ = 1e-4 added to γ."""
    from .noise import dG_dgamma, log_B_gamma_noise
    z, e, s = 0.5, 0.01, 1e-4
    ens_g = noise_ensemble()
    ens_x = noise_ensemble(noise_on="x")
    rg, rg_lo, rg_hi = _rms_over_sqrtB(ens_g, z, e, s)
    rx, rx_lo, rx_hi = _rms_over_sqrtB(ens_x, z, e, s)
    g = ens_g["gamma"]
    sel = np.nonzero((g >= 0.4) & (g <= 0.55))[0]
    lbg = np.asarray(log_B_gamma_noise(g[sel], z, e, 0.1, s))
    rgg = float(np.exp(np.mean(np.log(ens_g["rms"][sel]) - lbg / 2)))
    k = float(abs(dG_dgamma(float(fixed_point(0.25, z)), 0.25, z)))
    ok = 1 / 3 <= rg <= 3
    return Claim("C23", "§5.3, Eq. bngstwn1", "RMS envelope of the noisy runs follows √B with σ = 1e-4 (noise on γ)",
                 "√B(γ_n), σ = 1e-4", rg, _verdict(ok), "factor 3",
                 f"geometric mean of RMS/√B for γ ∈ [0.4, 0.55] (exponential phase, 1000 runs): {rg:.3f} "
                 f"(range {rg_lo:.3f}–{rg_hi:.3f}) with noise on γ as the article states, i.e. √B is "
                 f"{1 / rg:.0f} times too high; {rx:.2f} with the same σ added to x. Eq. bngstwn1 is the theory "
                 f"of noise added to x; noise on γ reaches x multiplied by ∂G/∂γ (e.g. {k:.3f} at γ = 0.25, 0 at "
                 f"γ_st). With that factor in Eq. bn (clarinet_core.noise.log_B_gamma_noise): RMS/√B_γ = {rgg:.2f}",
                 dict(ratio_gamma=rg, ratio_x=rx, ratio_gamma_theory=rgg))


def claim_noise_earlier():
    """§5.3: with noise the departure occurs earlier than without."""
    ens = noise_ensemble()
    s = ensemble_threshold_stats(ens["thresholds"])
    g, x = simulate(0.5, 0.01, 0.1, 0.5, 85)
    w = np.abs(x - reference_curve(0.5, 0.01, 0.1, 85))
    n0 = threshold_iteration(w, W_MACRO, start=10)
    ens_x = noise_ensemble(noise_on="x")
    sx = ensemble_threshold_stats(ens_x["thresholds"])
    adv = n0 - s["mean"]
    return Claim("C24", "§5.3, Fig. sim-noise", "With noise (σ = 1e-4 on γ) the oscillation departs earlier than without",
                 "earlier", adv, _verdict(adv > 0), 0.0,
                 f"noiseless (float64) threshold n = {n0}; mean with noise on γ {s['mean']:.1f} "
                 f"(earlier by only {adv:.1f} iterations); with σ on x {sx['mean']:.1f} "
                 f"(earlier by {n0 - sx['mean']:.1f})", dict(n0=n0, mean=s["mean"], mean_x=sx["mean"]))


def claim_transient_independent():
    """§4.2 / §6 / conclusion: transient after an interruption below γ_dt independent of ε."""
    r = _transient_cached()
    o = r["observed"]
    spread = float(np.nanmax(o) - np.nanmin(o))
    ok = spread <= 2
    fit = np.polyfit(np.log10(r["eps"]), o, 1)[0]
    return Claim("C25", "§4.2, §6, conclusion",
                 "After an interruption below γ_dt the transient time does not depend on the ramp slope ε",
                 "independent of ε", spread, _verdict(ok), 2,
                 f"γ_M = 0.5, 40 digits, ε = {r['eps'].min():.4f}…{r['eps'].max():.4f} (ramp of "
                 f"{r['M'].max()}…{r['M'].min()} iterations): transient {np.nanmax(o):.0f}…{np.nanmin(o):.0f} "
                 f"iterations (fit {fit:+.1f} per decade of ε; predicted {np.nanmax(r['predicted']):.0f}…"
                 f"{np.nanmin(r['predicted']):.0f}, theory {r['per_decade']:+.1f} per decade). The starting "
                 "amplitude of Eq. 141, φ_ε(γ_M) − x*(γ_M) ≈ εφ_1(γ_M), is proportional to ε, so the transient "
                 "shortens logarithmically with ε: roughly, not exactly, independent",
                 dict(result=r, slope=fit))


def claim_noise_vs_precision():
    """§5.3: σ = 1e-4 noise is roughly equivalent to precision a = 1e-4."""
    r = precision_vs_noise()
    parts = []
    devs = []
    for d, (gp, (mg, sg), (mx, sx)) in r.items():
        parts.append(f"a = σ = 1e-{d}: precision γ = {gp:.3f}; noise on γ {mg:.3f} ± {sg:.3f}; noise on x "
                     f"{mx:.3f} ± {sx:.3f}")
        devs.append((abs(gp - mg), abs(gp - mx)))
    return Claim("C26", "§5.3", "Noise σ = 1e-4 on γ is roughly equivalent to 4 significant digits (a = 1e-4)",
                 "σ = 1e-4 ≈ a = 1e-4", NOT_CHECKABLE, NOT_CHECKABLE, None,
                 "not checkable as stated: the finest significand clarinet_core simulates is 5 digits, and "
                 "the statement names no observable. At the nearest checkable levels (ζ = 0.5, ε = 1e-3, γ_0 = 0, "
                 "observed dynamic threshold): " + "; ".join(parts)
                 + ". Noise of σ on x matches precision a = σ; the same σ on γ gives a later threshold",
                 dict(result=r))


def claim_eq16_eq18():
    """App. B.2: Eq. (16) at p = 0 should give Eq. (18)."""
    r = eq16_vs_eq18()
    ok18 = abs(r["finite_difference"] - r["eq18"]) < 1e-10
    same = abs(r["eq16_p0"] - r["eq18"]) < 1e-10
    return Claim("C27", "App. B.2, Eqs. 16, 18", "Second form of Eq. (16) at p = 0 equals Eq. (18)",
                 "(Eq. 18 follows from Eq. 16)", r["finite_difference"], _verdict(same and ok18), 1e-10,
                 f"G''(x*) at γ = 0.42, ζ = 0.5: finite differences of G {r['finite_difference']:.10f}, Eq. 18 "
                 f"{r['eq18']:.10f}, printed Eq. 16 at p = 0 {r['eq16_p0']:+.10f}: Eq. 16 has the wrong sign, "
                 "Eq. 18 is right", dict(r))


def claim_phi_closed_forms():
    """App. B.3: Eqs. phi0–phi2."""
    d = phi_closed_forms_max_difference()
    mx = max(d)
    return Claim("C28", "App. B.3, Eqs. phi0–phi2", "Closed forms of φ_0, φ_1, φ_2",
                 "Eqs. phi0, phi1, phi2", mx, _verdict(mx < 1e-10), 1e-10,
                 "max |automatic recursion − printed formula| over γ ∈ [0.05, 0.99], ζ = 1/2: "
                 + ", ".join(f"φ_{i}: {v:.1e}" for i, v in enumerate(d)), dict(diffs=d))


def claim_phi2_generic():
    """App. B.1: generic Eqs. ExpPhi1 and ExpPhi2."""
    r = phi2_printed_vs_series()
    e1 = float(np.max(np.abs(r["phi1_generic"] - r["phi1_series"])))
    e2p = float(np.max(np.abs(r["printed"] - r["series"])))
    e2r = float(np.max(np.abs(r["rederived"] - r["series"])))
    return Claim("C29", "App. B.1, Eqs. ExpPhi1, ExpPhi2", "Generic recursion: φ_1 (ExpPhi1) and φ_2 (ExpPhi2) in terms of G', G''",
                 "Eq. ExpPhi2", e2p, _verdict(e2p < 1e-8), 1e-8,
                 f"ExpPhi1 agrees (max error {e1:.1e}); ExpPhi2 as printed differs from φ_2 by up to {e2p:.2f} "
                 f"(φ_2 itself is of order {np.max(np.abs(r['series'])):.2f}); with G' and G'' swapped and "
                 f"φ_1 → φ_1', [G'(2φ_1' − φ_0'') − G''(φ_1 − φ_0')²]/(2(G'−1)), the error is {e2r:.1e}. "
                 "Eq. phi2 itself is right (C28)", dict(e1=e1, e2_printed=e2p, e2_rederived=e2r))


def claim_terms_same_magnitude():
    """§3.2 / Fig. icterms: perturbation terms have the same magnitude for γ > 1/10."""
    out = {}
    for lo in (0.1, GAMMA_ST):
        g = np.linspace(lo, 0.95, 300)
        rows = []
        for z in (0.2, 0.4, 0.6, 0.8):
            T = perturbation_terms(g, z, 4)
            rows.append([float(np.max(np.abs(T[i]))) for i in range(1, 5)])
        out[lo] = np.array(rows)
    span = float(np.max(np.log10(out[0.1].max(axis=1) / out[0.1].min(axis=1))))
    span_st = float(np.max(np.log10(out[GAMMA_ST].max(axis=1) / out[GAMMA_ST].min(axis=1))))
    ok = span <= 1
    return Claim("C30", "§3.2, Fig. icterms", "The terms φ_1…φ_4 have the same magnitude for γ > 1/10",
                 "same magnitude for γ > 1/10", span, _verdict(ok), 1.0,
                 f"decades between the largest and smallest max_γ|φ_i|, i = 1..4, ζ ∈ {{0.2, 0.4, 0.6, 0.8}}: "
                 f"up to {span:.1f} for γ ∈ [0.1, 0.95] (max |φ_4| = {out[0.1][:, 3].max():.0f} at ζ = 0.8, "
                 f"growth near γ = 0.1); {span_st:.1f} for γ ∈ [γ_st, 0.95], where the claim holds within "
                 "a factor 10 (tolerance: 1 decade)", dict(span=span, span_st=span_st))


def claim_B_simplified():
    """§3.3 / App. D: B from the full integral, the erf form and the simplified form."""
    z, e, g0, s, g = 0.5, 0.01, 0.1, 1e-4, 0.5
    li = float(log_B_integral(g, z, e, g0, s))
    le = float(log_B_erf(g, z, e, g0, s))
    ls = float(log_B_simplified(g, z, e, s))
    r_se = math.exp((ls - li) / 2)
    r_ee = math.exp((le - li) / 2)
    ok = abs(r_se - 1) < 0.1
    return Claim("C31", "§3.3, App. D, Eqs. bngst2An, bngstwn1", "Simplified √B (Eq. bngstwn1) against the full integral (Eq. bn)",
                 "erf bracket ≈ 2", r_se, _verdict(ok), 0.1,
                 f"ζ = 0.5, ε = 0.01, γ_0 = 0.1, σ = 1e-4, γ = 0.5: √B_simplified/√B_integral = {r_se:.4f}, "
                 f"√B_erf/√B_integral = {r_ee:.4f} (the quadratic Ĩ of App. C inside the integral)",
                 dict(ratio_simplified=r_se, ratio_erf=r_ee))


def claim_B_independent_gamma0():
    """§3.3: B does not depend on γ_0 (nor on w_0)."""
    z, e, s = 0.5, 0.01, 1e-4
    g = np.array([0.45, 0.5, 0.6])
    a = np.asarray(log_B_integral(g, z, e, 0.0, s))
    b = np.asarray(log_B_integral(g, z, e, 0.2, s))
    d = float(np.max(np.abs(np.exp((a - b) / 2) - 1)))
    return Claim("C32", "§3.3", "B(γ) is independent of the starting value γ_0 (for γ > γ_st)",
                 "independent of γ_0", d, _verdict(d < 0.01), 0.01,
                 f"max relative change of √B (full integral) at γ = 0.45, 0.5, 0.6 between γ_0 = 0 and γ_0 = 0.2: {d:.1e}")


CLAIM_FUNCTIONS = [
    claim_gamma_st, claim_gamma_ss, claim_I_second_derivative, claim_I_tilde_zero_slope,
    claim_I_drop, claim_exp30, claim_exp300, claim_n_terms_100, claim_n_terms_1000,
    claim_I_vs_I_tilde, claim_dyn_12, claim_dyn_45, claim_dyn_200,
    claim_precision_below_wmin, claim_n_lin_sim06, claim_n_lin_usually_lt5,
    claim_branch_sim06, claim_branch_sim09, claim_sim09_valid_range,
    claim_sim09_actual_envelope, claim_sim06_advance, claim_noise_shift,
    claim_noise_rms_vs_B, claim_noise_earlier, claim_transient_independent,
    claim_noise_vs_precision, claim_eq16_eq18, claim_phi_closed_forms,
    claim_phi2_generic, claim_terms_same_magnitude, claim_B_simplified,
    claim_B_independent_gamma0,
]


def all_claims(progress=False):
    """Every claim, in the order of the article.

    Parameters
    ----------
    progress : bool
        Show a tqdm progress bar.

    Returns
    -------
    list of Claim
    """
    funcs = CLAIM_FUNCTIONS
    if progress:
        from tqdm.auto import tqdm
        funcs = tqdm(funcs, desc="claims", leave=False)
    return [f() for f in funcs]


def summary_counts(claims):
    """{verdict: count} for the three verdicts."""
    return {v: sum(c.verdict == v for c in claims) for v in VERDICTS}


def _fmt(v):
    if isinstance(v, str):
        return v
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    v = float(v)
    if v == 0:
        return "0"
    if abs(v) < 1e-3 or abs(v) >= 1e4:
        return f"{v:.3e}"
    return f"{v:.4g}"


def claims_markdown(claims):
    """A markdown table of the claims (id, section, statement, article, computed, verdict, note)."""
    icon = {REPRODUCED: "✅ reproduced", DIFFERS: "❌ differs", NOT_CHECKABLE: "➖ cannot be checked"}
    esc = lambda s: str(s).replace("|", "\\|").replace("\n", " ")
    lines = ["| id | where | statement | article | computed | verdict | numbers |",
             "|---|---|---|---|---|---|---|"]
    for c in claims:
        lines.append("| " + " | ".join(esc(x) for x in (
            c.id, c.section, c.statement, c.article_value, _fmt(c.computed),
            icon[c.verdict], c.note)) + " |")
    return "\n".join(lines)


def claims_html(claims):
    """The claims as an HTML table (renders in the HTML book and in JupyterLab)."""
    import html
    colour = {REPRODUCED: "#1a7f37", DIFFERS: "#b00020", NOT_CHECKABLE: "#666"}
    head = ("id", "where", "statement", "article", "computed", "verdict", "numbers")
    rows = ["<table class='claims-table' style='font-size:0.85em'>",
            "<thead><tr>" + "".join(f"<th>{h}</th>" for h in head) + "</tr></thead><tbody>"]
    for c in claims:
        cells = (c.id, c.section, c.statement, c.article_value, _fmt(c.computed))
        rows.append("<tr>" + "".join(f"<td>{html.escape(str(x))}</td>" for x in cells)
                    + f"<td style='color:{colour[c.verdict]};font-weight:bold'>{c.verdict}</td>"
                    + f"<td>{html.escape(c.note)}</td></tr>")
    rows.append("</tbody></table>")
    return "\n".join(rows)
