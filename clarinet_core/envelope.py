"""Envelope theory: I(γ), Ĩ(γ), w̃, w_min, A, B and thresholds (§3, App. C–D).

All exponentials of ``Ĩ/ε`` are astronomically large or small for the
article's ε, so the functions here return *natural logarithms* (``log_...``)
where a plain float would overflow; the plain versions raise a clear error
instead of returning ``inf``.
"""
from __future__ import annotations

import math

import mpmath
import numpy as np
from scipy import optimize, special

from ._numeric import (check_positive, check_range, check_sigma, check_zeta,
                       is_mp)
from .fixed_point import GAMMA_ST, gamma_ss
from .invariant import invariant_curve
from .model import dG

__all__ = ["I_tilde", "I_tilde_quadratic", "I_tilde_second_derivative",
           "I_integral", "log_w_tilde", "w_tilde", "log_w_min", "w_min",
           "n_perturbation_terms", "log_A", "log_B_integral",
           "log_B_simplified", "log_B_erf", "log_K_constant",
           "dynamic_threshold", "gauss_legendre_cumulative"]

SQRT3 = math.sqrt(3.0)


def _as_result(a):
    return a[()] if isinstance(a, np.ndarray) and a.ndim == 0 else a


# --------------------------------------------------------------------------
# Ĩ(γ), Eq. (approx_in), in closed form
# --------------------------------------------------------------------------
def _I_tilde_H(s, zeta, lib):
    """Antiderivative in s = sqrt(γ) of 2 s ln|G'(x*(s²))| (see I_tilde)."""
    r = lib.sqrt(1 + 3 * zeta * zeta)
    a1, a2 = (r - 1) / (3 * zeta), (-1 - r) / (3 * zeta)
    b1, b2 = (1 + r) / (3 * zeta), (1 - r) / (3 * zeta)
    total = 4 * s / (3 * zeta)
    for c, sign in ((a1, 1), (a2, 1), (b1, -1), (b2, -1)):
        d = s - c
        if lib is np:
            with np.errstate(divide="ignore", invalid="ignore"):
                term = np.where(d == 0, 0.0, (s * s - c * c) * np.log(np.abs(d)))
        else:
            term = 0 if d == 0 else (s * s - c * c) * mpmath.log(abs(d))
        total = total + sign * term
    return total


def I_tilde(gamma, zeta):
    """Ĩ(γ) = ∫_{γ_st}^{γ} ln|G'(x*(γ'), γ')| dγ'  (Eq. approx_in), closed form.

    With ``s = sqrt(γ)``, Eq. (eqRec:GppF) is a ratio of two quadratics in
    ``s`` with roots ``a_{1,2} = (±sqrt(1+3ζ²) - 1)/(3ζ)`` and
    ``b_{1,2} = (1 ± sqrt(1+3ζ²))/(3ζ)``, so
    ``ln|G'| = Σ ln|s-a_k| - Σ ln|s-b_k|`` and, using
    ``∫ 2s ln|s-c| ds = (s²-c²) ln|s-c| - s²/2 - cs``,
    ``Ĩ = H(sqrt(γ)) - H(1/sqrt(3))`` with
    ``H(s) = Σ_a (s²-a²)ln|s-a| - Σ_b (s²-b²)ln|s-b| + 4s/(3ζ)``.
    (``a_1 = sqrt(γ_ss)``: the logarithmic singularity of the integrand at the
    superstable point is integrable.)  Checked against quadrature in the
    tests.

    Parameters
    ----------
    gamma : float, array_like or mpmath.mpf
        Mouth pressure in [0, 1].
    zeta : float or mpmath.mpf
        Embouchure parameter in (0, 1).

    Returns
    -------
    float, ndarray or mpmath.mpf
        Ĩ(γ) >= 0, with Ĩ(γ_st) = 0.
    """
    check_zeta(zeta)
    check_range("gamma", gamma, 0.0, 1.0)
    if is_mp(gamma, zeta):
        z = mpmath.mpf(zeta)
        s = mpmath.sqrt(mpmath.mpf(gamma))
        return _I_tilde_H(s, z, mpmath) - _I_tilde_H(1 / mpmath.sqrt(3), z, mpmath)
    z = float(zeta)
    s = np.sqrt(np.asarray(gamma, float))
    return _as_result(_I_tilde_H(s, z, np) - _I_tilde_H(1 / SQRT3, z, np))


def I_tilde_quadratic(gamma, zeta):
    """Quadratic approximation Ĩ(γ) ≈ 3√3 ζ/2 (γ - γ_st)²  (Eq. wngst, App. C)."""
    check_zeta(zeta)
    check_range("gamma", gamma, 0.0, 1.0)
    g = np.asarray(gamma, float)
    return _as_result(3 * SQRT3 * float(zeta) / 2 * (g - GAMMA_ST) ** 2)


def I_tilde_second_derivative(zeta, h=1e-4):
    """Ĩ''(γ_st) by a central difference of d/dγ ln|G'(x*)| (App. C gives 3√3ζ).

    Computed with mpmath at 30 digits from :func:`clarinet_core.dG_fixed`, so
    it is independent of the closed-form value quoted by the article.
    """
    check_zeta(zeta)
    from .fixed_point import dG_fixed
    with mpmath.workdps(30):
        f = lambda g: mpmath.log(abs(dG_fixed(g, mpmath.mpf(zeta))))
        return float(mpmath.diff(f, mpmath.mpf(1) / 3))


# --------------------------------------------------------------------------
# quadrature helper
# --------------------------------------------------------------------------
_GL_X, _GL_W = np.polynomial.legendre.leggauss(16)


def gauss_legendre_cumulative(func, a, targets, breakpoints=(), max_width=0.01,
                              refine=()):
    """∫_a^t func for every t in ``targets`` (Gauss–Legendre panels, vectorised).

    ``func`` takes a float64 array.  Panels are cut at ``a``, every target,
    every breakpoint, at most ``max_width`` wide, and refined geometrically
    towards every point of ``refine`` (integrable singularities).
    """
    targets = np.atleast_1d(np.asarray(targets, float))
    lo, hi = min(a, targets.min()), max(a, targets.max())
    cuts = [a, lo, hi, *targets, *[b for b in breakpoints if lo < b < hi]]
    for c in refine:
        if lo < c < hi:
            cuts.extend(c + np.sign(d) * abs(d) * 0.5 ** np.arange(1, 40)
                        for d in (lo - c, hi - c))
            cuts.append(c)
    cuts = np.unique(np.concatenate([np.atleast_1d(np.asarray(c, float)).ravel()
                                     for c in cuts]))
    cuts = cuts[(cuts >= lo) & (cuts <= hi)]
    fine = [cuts[0]]
    for c0, c1 in zip(cuts[:-1], cuts[1:]):
        k = max(1, int(math.ceil((c1 - c0) / max_width)))
        fine.extend(np.linspace(c0, c1, k + 1)[1:])
    edges = np.array(fine)
    mid = (edges[:-1] + edges[1:]) / 2
    half = (edges[1:] - edges[:-1]) / 2
    nodes = mid[:, None] + half[:, None] * _GL_X[None, :]
    vals = func(nodes.ravel()).reshape(nodes.shape)
    panel = (vals * _GL_W[None, :]).sum(axis=1) * half
    cum = np.concatenate([[0.0], np.cumsum(panel)])
    ia = int(np.argmin(np.abs(edges - a)))
    idx = np.searchsorted(edges, targets)
    idx = np.clip(idx, 0, edges.size - 1)
    return cum[idx] - cum[ia]


def I_integral(gamma, zeta, eps, order=4):
    """I(γ) = ∫_{γ_st}^{γ} ln|G'(φ_ε(γ'-ε), γ')| dγ'  (Eq. in).

    The invariant curve is the perturbation series of ``order`` terms
    (:func:`clarinet_core.invariant_curve`).  Since it needs φ at γ'-ε,
    γ must exceed ε + 0.01 (the series diverges at γ → 0).

    Parameters
    ----------
    gamma : float or array_like
        Values in (ε + 0.01, 1].
    zeta : float
    eps : float
    order : int

    Returns
    -------
    float or ndarray
    """
    check_zeta(zeta)
    check_positive("eps", eps)
    check_range("gamma", gamma, float(eps) + 0.01 - 1e-12, 1.0)
    z, e = float(zeta), float(eps)

    def integrand(gp):
        phi = invariant_curve(gp - e, z, e, order)
        return np.log(np.abs(dG(phi, gp, z)))
    g = np.asarray(gamma, float)
    lo = min(g.min(), GAMMA_ST)
    # the integrand is singular where G' = 0 along φ: locate it
    grid = np.linspace(max(lo, e + 0.01), 1.0, 2001)
    d = dG(invariant_curve(grid - e, z, e, order), grid, z)
    sing = []
    for k in np.nonzero(np.sign(d[:-1]) != np.sign(d[1:]))[0]:
        f = lambda t: float(dG(invariant_curve(t - e, z, e, order), t, z))
        sing.append(optimize.brentq(f, grid[k], grid[k + 1], xtol=1e-15))
    out = gauss_legendre_cumulative(integrand, GAMMA_ST, g.ravel(),
                                    breakpoints=sing, refine=sing)
    return _as_result(out.reshape(g.shape))


# --------------------------------------------------------------------------
# envelopes
# --------------------------------------------------------------------------
def _check_env(zeta, eps, gamma0):
    check_zeta(zeta)
    check_positive("eps", eps)
    check_range("gamma0", gamma0, 0.0, 1.0 - float(eps))


def log_w_tilde(gamma, zeta, eps, gamma0, w0):
    """ln w̃(γ) = ln|w_0| + (Ĩ(γ+ε) - Ĩ(γ_0+ε))/ε   (Eq. Wfunction; Eq. WfunctionPl
    with γ_0 → γ_{N_lin}).

    Parameters
    ----------
    gamma : float or array_like, in [0, 1-ε]
    zeta, eps : float
    gamma0 : float
        Starting mouth pressure (γ_0, or γ_{N_lin} for Eq. WfunctionPl).
    w0 : float
        Starting distance to the invariant curve, |w_0| > 0.

    Returns
    -------
    float or ndarray
    """
    _check_env(zeta, eps, gamma0)
    check_range("gamma", gamma, 0.0, 1.0 - float(eps))
    check_positive("|w0|", abs(float(w0)))
    e = float(eps)
    g = np.asarray(gamma, float)
    out = math.log(abs(float(w0))) + (np.asarray(I_tilde(g + e, zeta)) -
                                      float(I_tilde(gamma0 + e, zeta))) / e
    return _as_result(out)


def _exp_checked(logv, name):
    logv = np.asarray(logv, float)
    if np.any(logv > 709.0):
        raise ValueError(f"{name} overflows float64 (log = {logv.max():.4g}); "
                         f"use log_{name}")
    return _as_result(np.exp(logv))


def w_tilde(gamma, zeta, eps, gamma0, w0):
    """w̃(γ) of Eq. (Wfunction); see :func:`log_w_tilde`."""
    return _exp_checked(log_w_tilde(gamma, zeta, eps, gamma0, w0), "w_tilde")


def log_w_min(zeta, eps, gamma0, w0):
    """ln w_min = ln|w_0| + (Ĩ(γ_st) - Ĩ(γ_0))/ε   (Eq. 4)."""
    check_zeta(zeta)
    check_positive("eps", eps)
    check_range("gamma0", gamma0, 0.0, 1.0)
    check_positive("|w0|", abs(float(w0)))
    return math.log(abs(float(w0))) + (0.0 - float(I_tilde(gamma0, zeta))) / float(eps)


def w_min(zeta, eps, gamma0, w0):
    """Minimum amplitude w_min of Eq. (4)."""
    return float(_exp_checked(log_w_min(zeta, eps, gamma0, w0), "w_min"))


def n_perturbation_terms(eps, a_ic):
    """Number of perturbation terms n ≈ log10(a_IC)/log10(ε)  (Eq. CondNumPeTer).

    Parameters
    ----------
    eps : float
        ε in (0, 1).
    a_ic : float
        Required precision of the invariant curve, in (0, 1).

    Returns
    -------
    float
        The (unrounded) ratio; round up for a count of terms.
    """
    check_range("eps", eps, 0.0, 1.0, lo_open=True, hi_open=True)
    check_range("a_ic", a_ic, 0.0, 1.0, lo_open=True, hi_open=True)
    return math.log10(a_ic) / math.log10(eps)


def log_A(gamma, zeta, eps, gamma0, w0):
    """ln A(γ) = 2 ln w̃(γ): deterministic part of ⟨w²⟩ (Eq. 2)."""
    return 2 * np.asarray(log_w_tilde(gamma, zeta, eps, gamma0, w0))


def log_B_integral(gamma, zeta, eps, gamma0, sigma):
    """ln B(γ), B = σ²/ε ∫_{γ0+ε}^{γ+ε} (w̃(γ)/w̃(γ'))² dγ'  (Eqs. 2, bn).

    With Eq. (Wfunction), ``(w̃(γ)/w̃(γ'))² = exp(2(Ĩ(γ+ε) - Ĩ(γ'+ε))/ε)``
    (the ratio of Eq. bngst_0An); the integral of ``exp(-2Ĩ(γ'+ε)/ε) <= 1``
    is computed by Gauss–Legendre quadrature, so nothing overflows.

    Parameters
    ----------
    gamma : float or array_like
        Values in [γ_0, 1-2ε].
    zeta, eps, gamma0 : float
    sigma : float
        Noise level σ > 0.

    Returns
    -------
    float or ndarray
    """
    _check_env(zeta, eps, gamma0)
    check_sigma(sigma)
    check_positive("sigma", sigma)
    e, z = float(eps), float(zeta)
    check_range("gamma", gamma, float(gamma0), 1.0 - 2 * e)
    g = np.asarray(gamma, float)
    integrand = lambda gp: np.exp(-2 * np.asarray(I_tilde(gp + e, z)) / e)
    width = min(0.01, 0.2 * math.sqrt(e / (6 * SQRT3 * z)))
    C = gauss_legendre_cumulative(integrand, gamma0 + e, g.ravel() + e,
                                  breakpoints=[GAMMA_ST - e], max_width=width,
                                  refine=[gamma_ss(z) - e])
    with np.errstate(divide="ignore"):
        out = (2 * math.log(sigma) - math.log(e) +
               2 * np.asarray(I_tilde(g.ravel() + e, z)) / e + np.log(C))
    out = np.where(C > 0, out, -np.inf)
    return _as_result(out.reshape(g.shape))


def log_B_simplified(gamma, zeta, eps, sigma):
    """ln B(γ) of Eq. (bngstwn1): B = σ² sqrt(π/(3√3ζε)) exp(2Ĩ(γ+ε)/ε).

    Independent of γ_0 and w_0; valid for γ > γ_st.
    """
    check_zeta(zeta)
    check_positive("eps", eps)
    check_positive("sigma", sigma)
    e, z = float(eps), float(zeta)
    check_range("gamma", gamma, 0.0, 1.0 - e)
    g = np.asarray(gamma, float)
    return _as_result(2 * math.log(sigma) + 0.5 * math.log(math.pi / (3 * SQRT3 * z * e))
                      + 2 * np.asarray(I_tilde(g + e, z)) / e)


def log_B_erf(gamma, zeta, eps, gamma0, sigma):
    """ln B(γ) of Eq. (bngst2An): the quadratic Ĩ integrated with erf (App. D)."""
    _check_env(zeta, eps, gamma0)
    check_positive("sigma", sigma)
    e, z = float(eps), float(zeta)
    check_range("gamma", gamma, float(gamma0), 1.0 - e)
    g = np.asarray(gamma, float)
    k = math.sqrt(3 * SQRT3 * z / e)
    br = special.erf(k * (g + 2 * e - GAMMA_ST)) - special.erf(k * (gamma0 + 2 * e - GAMMA_ST))
    with np.errstate(divide="ignore"):
        out = (2 * math.log(sigma) - math.log(e) + 2 * np.asarray(I_tilde(g + e, z)) / e
               + math.log(0.5 * math.sqrt(math.pi * e / (3 * SQRT3 * z))) + np.log(br))
    return _as_result(out)


def log_K_constant(zeta, eps, gamma0, w0, sigma):
    """ln K of Eq. (bngstwn3): √B ≈ K w̃(γ), from Eq. (bngstwn2).

    ``K = σ (π/(3√3ζε))^{1/4} exp(Ĩ(γ_0+ε)/ε) / |w_0|``.
    """
    _check_env(zeta, eps, gamma0)
    check_positive("sigma", sigma)
    check_positive("|w0|", abs(float(w0)))
    e, z = float(eps), float(zeta)
    return (math.log(sigma) + 0.25 * math.log(math.pi / (3 * SQRT3 * z * e))
            + float(I_tilde(gamma0 + e, z)) / e - math.log(abs(float(w0))))


# --------------------------------------------------------------------------
# dynamic oscillation threshold
# --------------------------------------------------------------------------
#: amplitude at which the noisy envelope √B is called macroscopic
W_MACRO = 0.1


def dynamic_threshold(zeta, eps, gamma0, sigma=0.0, w_macro=W_MACRO):
    """Dynamic oscillation threshold γ_dt (§3.1, §3.3).

    * without noise (σ = 0): the root γ_dt > γ_st of
      ``Ĩ(γ_dt + ε) = Ĩ(γ_0 + ε)`` (definition below Eq. Wfunction,
      Bergeot et al. 2013a): the amplitude is back to its starting value;
    * with noise (σ > 0): the first γ where the noise-driven envelope
      ``√B(γ)`` (Eq. bn, full integral) reaches the macroscopic level
      ``w_macro`` (default 0.1, about a third of the two-state amplitude just
      above γ_st: beyond it the linearisation fails within 2–3 iterations),
      or the noiseless threshold if that comes first.

    Parameters
    ----------
    zeta : float
        ζ in (0, 1).
    eps : float
        ε > 0.
    gamma0 : float
        γ_0 in [0, γ_st).
    sigma : float
        Noise level σ >= 0.
    w_macro : float
        Macroscopic level for σ > 0.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        If no threshold exists below γ = 1 - ε.
    """
    check_zeta(zeta)
    check_positive("eps", eps)
    check_range("gamma0", gamma0, 0.0, GAMMA_ST, hi_open=True)
    check_sigma(sigma)
    z, e = float(zeta), float(eps)
    target = float(I_tilde(gamma0 + e, z))
    top = 1.0 - e
    f = lambda g: float(I_tilde(g + e, z)) - target
    lo = max(GAMMA_ST - e, gamma0)
    if f(top) < 0:
        g_det = math.inf
    else:
        g_det = optimize.brentq(f, lo, top, xtol=1e-14)
    if sigma == 0:
        if not math.isfinite(g_det):
            raise ValueError(f"no dynamic threshold below γ = {top:g} for "
                             f"zeta={z}, eps={e}, gamma0={gamma0}")
        return g_det
    top2 = 1.0 - 2 * e
    grid = np.linspace(max(GAMMA_ST - e, gamma0), top2, 400)
    lb = np.asarray(log_B_integral(grid, z, e, gamma0, sigma)) / 2 - math.log(w_macro)
    k = np.nonzero(lb > 0)[0]
    if k.size == 0:
        g_noise = math.inf
    else:
        k = k[0]
        if k == 0:
            g_noise = grid[0]
        else:
            h = lambda g: float(log_B_integral(g, z, e, gamma0, sigma)) / 2 - math.log(w_macro)
            g_noise = optimize.brentq(h, grid[k - 1], grid[k], xtol=1e-12)
    g = min(g_det, g_noise)
    if not math.isfinite(g):
        raise ValueError(f"no dynamic threshold below γ = {top2:g}")
    return g
