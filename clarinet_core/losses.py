"""Frequency-independent losses: the lossy Raman model (issue 11, beyond the article).

The resonator returns the outgoing wave with a reflection coefficient λ in
(0, 1] per round trip, ``y_n = -λ x_{n-1}`` (Dalmont et al. 2005, ref.
``dalmont:3294`` of the article; :func:`clarinet_core.model.incoming_wave`).
λ = 1 is the article's lossless model.  This module derives, for any λ, the
theory that the article gives for λ = 1: fixed point, stability, static and
superstable thresholds, the static bifurcation diagram with beating and
extinction, the perturbation series of the invariant curve to any order, the
envelope integral Ĩ, w̃, w_min, the noise terms A and B and the dynamic
threshold.  Every result reduces to the lossless one at λ = 1 (checked in
``tests/test_losses.py``).

Notation
--------
``β = (1-λ)/(1+λ)`` (the inverse of the peak input impedance of the lossy
resonator, ``Z_M = (1+λ)/(1-λ)``); ``Δ = γ - p`` the pressure difference
across the reed; ``s = √Δ`` on the open-reed branch ``0 <= Δ <= 1``;
``f(Δ) = ζ(1-Δ)√Δ`` so that ``u = F(p) = f(γ - p)``; ``κ = βζ``.

Fixed point (Eq. L1 of the chapter)
    ``x = G(x)`` means ``x_n = x_{n-1} = x*``, so ``p* = (1-λ)x*`` and
    ``u* = (1+λ)x*``: ``p* = β F(p*)``.  With ``p = γ - s²`` this is
    ``h(s) := s² + κ s(1 - s²) = γ`` (a cubic, increasing on [0, 1] because
    κ < 1), and ``x* = ζ s(1-s²)/(1+λ)``.  λ = 1: ``s = √γ``, Eq. (phi0).
Slope (Eq. L2)
    ``dp/dx_{n-1} = -2λ/(1 - F')`` and ``x_n = (p + F)/2`` give
    ``G' = -λ (1 + F')/(1 - F') = -λ (1 - q)/(1 + q)`` with
    ``q = -F' = ζ(1 - 3s²)/(2s)`` (Eq. 17 with the factor λ).
    ``G'' = 4λ² F''/(1 - F')³``, ``F'' = -ζ(1 + 3s²)/(4s³)`` (Eq. 18 at λ = 1).
Static threshold (Eq. L3)
    ``G' = -1`` ⇔ ``q = -β`` ⇔ ``F'(p*) = β`` ⇔ ``3ζs² - 2βs - ζ = 0``:
    ``s_st = (β + √(β² + 3ζ²))/(3ζ)`` and ``γ_st = h(s_st)``.  λ = 1:
    ``s_st = 1/√3``, ``γ_st = 1/3``.  The threshold lies on the open-reed
    branch (``s_st <= 1``) iff ``β <= ζ``; otherwise the fixed point is
    stable up to γ = 1 and there is no oscillation.
Superstable point
    ``G' = 0`` ⇔ ``q = 1``: the same ``s_ss`` as without losses
    (:func:`clarinet_core.model.sqrt_gamma_ss`), at ``γ_ss = h(s_ss)``.

Numbers and precision
---------------------
float64, mpmath numbers (computed at mpmath's current precision, read and
never changed) and gmpy2 numbers (at the current gmpy2 context precision).
The functions that take ``digits`` compute on gmpy2 numbers in a local,
thread-local ``gmpy2.context`` of that precision and return mpmath numbers
converted exactly, as the lossless core does
(:mod:`clarinet_core._numeric`, "Precision is local"): no global precision
is changed, and concurrent calls at different digits are independent.
"""
from __future__ import annotations

import contextlib
import math

import gmpy2
import mpmath
import numpy as np
from scipy import optimize, special

from ._numeric import (MPFR, as_result, check_digits, check_lam, check_order,
                       check_positive, check_range, check_sigma, check_zeta,
                       digits_to_bits, is_mp, log_effective_sigma, log_precision,
                       param_mpf, param_mpfr, to_mpf)
from .conventions import W_MACRO
from . import model as _model
from .envelope import _I_tilde_H, n_perturbation_terms
from .quadrature import gauss_legendre_cumulative

__all__ = ["beta", "lam_min", "check_loss", "fixed_point_s", "fixed_point",
           "fixed_point_p", "dG_fixed", "d2G_fixed", "ln_abs_dG_fixed",
           "sqrt_gamma_st", "gamma_st", "gamma_st_small_loss", "gamma_ss",
           "gamma_extinction", "gamma_beating", "static_bifurcation",
           "perturbation_taylor", "perturbation_terms", "invariant_curve",
           "optimal_truncation", "invariant_curve_grid", "series_residual",
           "I_tilde", "I_tilde_second_derivative", "I_tilde_quadratic",
           "log_w_tilde", "log_w_min", "n_perturbation_terms", "log_A",
           "log_B_integral", "log_B_erf", "dynamic_threshold", "ramp_profile_mp",
           "simulate_ramp", "simulated_onset", "I_integral",
           "predict_envelope", "actual_envelope", "attack_signal"]


# --------------------------------------------------------------------------
# parameters
# --------------------------------------------------------------------------
def _is_mpfr(*values):
    """True if any value is a gmpy2 number (or an object array / list of them)."""
    for v in values:
        if isinstance(v, MPFR):
            return True
        if isinstance(v, np.ndarray) and v.dtype == object and v.size:
            if isinstance(v.flat[0], MPFR):
                return True
        if isinstance(v, (list, tuple)) and v and isinstance(v[0], MPFR):
            return True
    return False


def _is_hp(*values):
    return is_mp(*values) or _is_mpfr(*values)


def _param(*values):
    """The reader of parameters for the high-precision numbers among ``values``.

    gmpy2 numbers (the inner computations of this module, in a local
    ``gmpy2.context``): :func:`clarinet_core._numeric.param_mpfr`, at the
    context's precision; otherwise :func:`clarinet_core._numeric.param_mpf`,
    at mpmath's current precision (read, never changed).
    """
    return param_mpfr if _is_mpfr(*values) and not is_mp(*values) else param_mpf


def _sqrt_of(x):
    """sqrt for the number type of x (gmpy2, mpmath or float)."""
    if isinstance(x, MPFR):
        return gmpy2.sqrt
    if isinstance(x, mpmath.mpf):
        return mpmath.sqrt
    return math.sqrt


def _local_bits(digits):
    """gmpy2 context of ``digits`` decimal digits (the binary precision that
    ``mpmath.workdps(digits)`` would set), local to the thread and the block:
    the high-precision parts of this module run inside it on gmpy2 numbers and
    convert their results to mpmath exactly (:func:`to_mpf`); no global
    precision is changed."""
    return gmpy2.context(gmpy2.get_context(), precision=digits_to_bits(digits))


def beta(lam):
    """β = (1-λ)/(1+λ): the inverse peak impedance of the lossy resonator.

    At the fixed point ``p* = (1-λ)x*`` and ``u* = (1+λ)x*``, so
    ``p* = β u* = β F(p*)`` (Eq. L1).  β = 0 without losses.
    """
    check_lam(lam)
    if _is_hp(lam):
        lam = _param(lam)(lam)
    return (1 - lam) / (1 + lam)


def lam_min(zeta):
    """Smallest λ with an oscillation threshold below γ = 1: λ_min = (1-ζ)/(1+ζ).

    The threshold ``F'(p*) = β`` lies on the open-reed branch iff β < ζ
    (Eq. L3); β = ζ gives γ_st = 1 exactly.
    """
    check_zeta(zeta)
    return (1 - zeta) / (1 + zeta)


def check_loss(zeta, lam):
    """Validate (ζ, λ) for results that need the static threshold.

    Raises
    ------
    ValueError
        Naming ``lam``, if λ is outside (0, 1] or if β = (1-λ)/(1+λ) >= ζ:
        then γ_st >= 1, outside the supported range γ in [0, 1) (the fixed
        point is stable for every γ < 1 and the reed never oscillates).
    """
    check_zeta(zeta)
    check_lam(lam)
    if float(beta(lam)) >= float(zeta):
        raise ValueError(
            f"lam = {float(lam)!r} is outside the supported range for zeta = "
            f"{float(zeta)!r}: the static threshold γ_st(ζ, λ) would be >= 1 "
            f"(no oscillation below γ = 1); need lam > (1-ζ)/(1+ζ) = "
            f"{lam_min(float(zeta)):.6g}")
    return lam


def _kappa(zeta, lam):
    return beta(lam) * zeta


def _lib(*values):
    if _is_hp(*values) and _param(*values) is param_mpfr:
        return gmpy2.sqrt, gmpy2.log, gmpy2.atanh, gmpy2.log1p
    if _is_hp(*values):
        return mpmath.sqrt, mpmath.log, mpmath.atanh, mpmath.log1p
    return np.sqrt, np.log, np.arctanh, np.log1p


# --------------------------------------------------------------------------
# fixed point (Eq. L1)
# --------------------------------------------------------------------------
def _solve_h(gamma, kappa):
    """Root s in [0, 1] of h(s) = s² + κ s (1 - s²) = γ, γ in [0, 1]."""
    sqrt = _sqrt_of(gamma)
    if kappa == 0:
        return sqrt(gamma)
    return _model._solve_open(gamma, kappa, sqrt)


def fixed_point_s(gamma, zeta, *, lam=1.0):
    """s* = √(γ - p*) at the fixed point: the root in [0, 1] of
    ``h(s) = s² + βζ s(1 - s²) = γ`` (Eq. L1).

    Parameters
    ----------
    gamma : float, array_like or mpmath.mpf
        Mouth pressure in [0, 1].
    zeta : float or mpmath.mpf
        ζ in (0, 1).
    lam : float or mpmath.mpf
        λ in (0, 1].

    Returns
    -------
    float, ndarray or mpmath.mpf (√γ for λ = 1)
    """
    check_zeta(zeta)
    check_lam(lam)
    check_range("gamma", gamma, 0.0, 1.0)
    if _is_hp(gamma, zeta, lam):
        P = _param(gamma, zeta, lam)
        g, z = P(gamma), P(zeta)
        return _solve_h(g, _kappa(z, P(lam)))
    g = np.asarray(gamma, float)
    k = float(_kappa(float(zeta), float(lam)))
    if k == 0:
        return as_result(np.sqrt(g))
    out = np.vectorize(lambda v: _solve_h(float(v), k), otypes=[float])(g)
    return as_result(out)


def fixed_point(gamma, zeta, *, lam=1.0):
    """Fixed point x*(γ; ζ, λ) = ζ s(1 - s²)/(1 + λ), s = :func:`fixed_point_s` (Eq. L1).

    λ = 1 gives Eq. (phi0), ζ(1-γ)√γ/2.
    """
    s = fixed_point_s(gamma, zeta, lam=lam)
    if _is_hp(gamma, zeta, lam):
        P = _param(gamma, zeta, lam)
        z, la = P(zeta), P(lam)
    else:
        z, la = float(zeta), float(lam)
    return as_result(z * s * (1 - s * s) / (1 + la))


def fixed_point_p(gamma, zeta, *, lam=1.0):
    """Mouthpiece pressure at the fixed point, p* = γ - s² = βζ s(1-s²) >= 0
    (0 without losses)."""
    s = fixed_point_s(gamma, zeta, lam=lam)
    if _is_hp(gamma, zeta, lam):
        P = _param(gamma, zeta, lam)
        k = _kappa(P(zeta), P(lam))
    else:
        k = float(_kappa(float(zeta), float(lam)))
    return as_result(k * s * (1 - s * s))


def _q(s, zeta):
    """q = -F'(p*) = ζ(1 - 3s²)/(2s)."""
    return zeta * (1 - 3 * s * s) / (2 * s)


def dG_fixed(gamma, zeta, *, lam=1.0):
    """G'(x*) = λ(ζ(1-3s²) - 2s)/(ζ(1-3s²) + 2s) = -λ(1+F')/(1-F') (Eq. L2).

    λ = 1: Eq. (eqRec:GppF) with s = √γ.
    """
    s = fixed_point_s(gamma, zeta, lam=lam)
    hp = _is_hp(gamma, zeta, lam)
    P = _param(gamma, zeta, lam)
    z, la = (P(zeta), P(lam)) if hp else (float(zeta), float(lam))
    a = z * (1 - 3 * s * s)
    return as_result(la * (a - 2 * s) / (a + 2 * s))


def d2G_fixed(gamma, zeta, *, lam=1.0):
    """G''(x*) = 4λ² F''/(1-F')³ = -8λ²ζ(1 + 3s²)/(2s + ζ(1-3s²))³ (Eq. L2b).

    λ = 1: Eq. (18).
    """
    check_range("gamma", gamma, 0.0, 1.0, lo_open=True)
    s = fixed_point_s(gamma, zeta, lam=lam)
    hp = _is_hp(gamma, zeta, lam)
    P = _param(gamma, zeta, lam)
    z, la = (P(zeta), P(lam)) if hp else (float(zeta), float(lam))
    return as_result(-8 * la * la * z * (1 + 3 * s * s) / (2 * s + z * (1 - 3 * s * s)) ** 3)


def _ln_abs_dG_s(s, zeta, lam):
    """ln|G'(x*)| as a function of s (float arrays): ln λ - 2 atanh(q) (q <= 1)
    or ln λ - 2 atanh(1/q) (q > 1), no cancellation near G' = -1."""
    s = np.asarray(s, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        q = _q(s, zeta)
        out = np.where(q > 1, -2 * np.arctanh(1 / q), -2 * np.arctanh(q))
    return out + math.log(lam)


def ln_abs_dG_fixed(gamma, zeta, *, lam=1.0):
    """ln|G'(x*(γ))| (float64), the integrand of Ĩ (Eq. L5)."""
    s = fixed_point_s(gamma, zeta, lam=lam)
    return as_result(_ln_abs_dG_s(s, float(zeta), float(lam)))


# --------------------------------------------------------------------------
# thresholds (Eq. L3, L4)
# --------------------------------------------------------------------------
def _h(s, kappa):
    return s * s + kappa * s * (1 - s * s)


def _h_prime(s, kappa):
    return 2 * s + kappa * (1 - 3 * s * s)


def sqrt_gamma_st(zeta, *, lam=1.0):
    """s_st = (β + √(β² + 3ζ²))/(3ζ): the s where F'(p*) = β, i.e. G' = -1 (Eq. L3)."""
    check_loss(zeta, lam)
    if _is_hp(zeta, lam):
        P = _param(zeta, lam)
        z, b = P(zeta), beta(P(lam))
        return (b + _sqrt_of(z)(b * b + 3 * z * z)) / (3 * z)
    z, b = float(zeta), float(beta(float(lam)))
    return (b + math.sqrt(b * b + 3 * z * z)) / (3 * z)


def gamma_st(zeta, *, lam=1.0):
    """Static oscillation threshold with losses, γ_st(ζ, λ), in closed form (Eq. L3).

    ``G'(x*) = -1`` ⇔ ``F'(p*) = β = (1-λ)/(1+λ)`` ⇔ ``3ζs² - 2βs - ζ = 0``,
    so ``s_st = (β + √(β² + 3ζ²))/(3ζ)`` and, by the fixed-point condition,
    ``γ_st = s_st² + βζ s_st(1 - s_st²)``.  λ = 1: γ_st = 1/3.

    Parameters
    ----------
    zeta : float or mpmath.mpf
        ζ in (0, 1).
    lam : float or mpmath.mpf
        λ in ((1-ζ)/(1+ζ), 1].

    Raises
    ------
    ValueError
        Naming ``lam`` if λ is outside (0, 1] or γ_st would be >= 1.
    """
    s = sqrt_gamma_st(zeta, lam=lam)
    if _is_hp(zeta, lam):
        P = _param(zeta, lam)
        return _h(s, _kappa(P(zeta), P(lam)))
    return _h(s, float(_kappa(float(zeta), float(lam))))


def gamma_st_small_loss(zeta, lam):
    """First-order small-loss expansion: γ_st ≈ 1/3 + 2β(ζ + 1/ζ)/(3√3) (Eq. L3b).

    From Eq. L3 with s_st = 1/√3 + β/(3ζ) + O(β²)."""
    check_zeta(zeta)
    check_lam(lam)
    b = float(beta(float(lam)))
    return 1 / 3 + 2 * b * (zeta + 1 / zeta) / (3 * math.sqrt(3))


def gamma_ss(zeta, *, lam=1.0):
    """Superstable point γ_ss(ζ, λ) = h(s_ss), where G'(x*) = 0 (q = 1).

    ``s_ss = ζ/(1 + √(1+3ζ²))`` is the lossless value of √Δ at the fold
    (:func:`clarinet_core.model.sqrt_gamma_ss`); with losses the same Δ is
    reached at ``γ = s_ss² + βζ s_ss(1 - s_ss²)``.
    """
    check_zeta(zeta)
    check_lam(lam)
    P = _param(zeta, lam)
    s = _model.sqrt_gamma_ss(P(zeta) if _is_hp(zeta, lam) else float(zeta))
    if _is_hp(zeta, lam):
        return _h(s, _kappa(P(zeta), P(lam)))
    return float(_h(s, float(_kappa(float(zeta), float(lam)))))


# --------------------------------------------------------------------------
# static bifurcation diagram: beating and extinction (Eqs. L9-L11)
# --------------------------------------------------------------------------
def _c2(lam):
    """c = (1-λ²)/(1+λ²): u/p of the open state of the beating two-state cycle."""
    return (1 - lam * lam) / (1 + lam * lam)


def gamma_extinction(zeta, *, lam):
    """Extinction threshold γ_ext(ζ, λ) of the beating two-state regime (Eq. L10).

    In the beating regime the cycle alternates an open state A and a closed
    state B (u_B = 0).  ``u_B = x_B + λx_A = 0`` gives ``p_A = (1+λ²)x_A``,
    ``u_A = (1-λ²)x_A``, hence ``f(Δ_A) = c(γ - Δ_A)``,
    ``c = (1-λ²)/(1+λ²)``: ``γ = g(Δ) = Δ + f(Δ)/c``.  The cycle exists up to
    the maximum of g (a saddle-node), where ``f'(Δ) = -c``:
    ``s_m = (c + √(c² + 3ζ²))/(3ζ)``, ``γ_ext = s_m² + ζ s_m(1 - s_m²)/c``.
    Exists (γ_ext > 1) iff c < ζ; infinite for λ = 1.

    Returns
    -------
    float (math.inf for λ = 1)
    """
    check_zeta(zeta)
    check_lam(lam)
    c = _c2(float(lam))
    if c == 0:
        return math.inf
    z = float(zeta)
    if c >= z:
        raise ValueError(f"lam = {lam!r}: no beating two-state regime for "
                         f"zeta = {z} (needs (1-λ²)/(1+λ²) < ζ)")
    s = (c + math.sqrt(c * c + 3 * z * z)) / (3 * z)
    return s * s + z * s * (1 - s * s) / c


def gamma_beating(zeta, *, lam):
    """γ at which the two-state regime starts to beat (closed reed in one state).

    At the onset of beating the closed state has Δ_B = 1 and u_B = 0, so the
    beating-cycle relation of :func:`gamma_extinction` holds together with
    ``γ + 2λx_A = 1``, ``x_A = (γ - Δ_A)/(1+λ²)``; solved by Brent's method.
    λ = 1 gives 1/2 (the article's static diagram).
    """
    check_loss(zeta, lam)
    z, la = float(zeta), float(lam)
    if la == 1:
        return 0.5
    c = _c2(la)
    f = lambda d: z * (1 - d) * math.sqrt(max(d, 0.0))

    def eq(g):
        d = g - (1 - g) * (1 + la * la) / (2 * la)
        return c * (g - d) - f(d)
    lo = (1 + la * la) / (1 + la) ** 2          # Δ_A = 0: eq > 0
    grid = lo + (1 - lo) * np.linspace(0, 1, 2001)[1:-1]
    vals = np.array([eq(v) for v in grid])
    k = int(np.nonzero(vals < 0)[0][0])          # first sign change
    a = lo if k == 0 else grid[k - 1]
    return optimize.brentq(eq, a, grid[k], xtol=1e-15)


def static_bifurcation(gamma, zeta, *, lam=1.0, n_transient=1500, n_keep=8):
    """Attractor of the lossy map at constant γ, by iterating G itself.

    The γ values are swept in the given order and each run starts from the
    last state of the previous one, perturbed by 1e-3 (continuation): a
    rising sweep follows the two-state branch into the bistable region above
    γ = 1 up to its extinction.

    Returns
    -------
    ndarray (len(gamma), n_keep) of x values
    """
    check_zeta(zeta)
    check_lam(lam)
    g = np.atleast_1d(np.asarray(gamma, float))
    check_range("gamma", g, 0.0, 10.0)
    z, la = float(zeta), float(lam)
    lam_arg = None if la == 1 else la
    out = np.empty((g.size, n_keep))
    x = float(fixed_point(min(g[0], 1.0), z, lam=la)) + 1e-3
    for i, gi in enumerate(g):
        x = x + 1e-3
        for _ in range(n_transient):
            x = _model._G_scalar(x, float(gi), z, None, lam_arg)[0]
        for k in range(n_keep):
            x = _model._G_scalar(x, float(gi), z, None, lam_arg)[0]
            out[i, k] = x
    return out


# --------------------------------------------------------------------------
# perturbation series of the invariant curve (Eqs. L6-L7)
# --------------------------------------------------------------------------
def _mul(a, b, L):
    """Cauchy product of two batches of truncated Taylor series (rows), length L."""
    out = np.zeros((a.shape[0], L), dtype=a.dtype)
    if a.dtype == object:
        out[:] = 0 * a[0, 0]
    La, Lb = a.shape[1], b.shape[1]
    for k in range(min(L, La)):
        n = min(L - k, Lb)
        if n > 0:
            out[:, k:k + n] += a[:, k:k + 1] * b[:, :n]
    return out


def _deriv(a, r, L, comb):
    """Taylor series of φ^{(r)}/r! from that of φ: c[s] = C(s+r, r) a[s+r]."""
    n = min(L, a.shape[1] - r)
    return a[:, r:r + n] * comb[r][:n]


def _recip(a, L):
    """Taylor series of 1/a (rows of a), truncated to length L."""
    out = np.empty((a.shape[0], L), dtype=a.dtype)
    out[:, 0] = 1 / a[:, 0]
    for k in range(1, L):
        acc = a[:, 1] * out[:, k - 1]
        for j in range(2, min(k, a.shape[1] - 1) + 1):
            acc = acc + a[:, j] * out[:, k - j]
        out[:, k] = -acc * out[:, 0]
    return out


def perturbation_taylor(gamma, zeta, order, *, lam=1.0):
    """Taylor coefficients of the terms φ_i of the lossy invariant curve.

    With ``p_n = φ(γ) - λφ(γ-ε)`` and ``u_n = φ(γ) + λφ(γ-ε)`` the invariant
    curve must satisfy ``u = f(γ - p)`` (the F form of App. B.1, kept with
    losses).  Writing ``φ = Σ ε^i φ_i`` and ``√Δ = Σ ε^i S_i``, order 0 is
    the fixed point (Eq. L1) and order ``i >= 1`` is *linear* in φ_i:

        φ_i = ((1 - f'(Δ_0)) Q_i - W_i) / ((1+λ) + (1-λ) f'(Δ_0))     (Eq. L7)

    with ``Q_i = -λ Σ_{j<i} (-1)^{i-j} φ_j^{(i-j)}/(i-j)!`` and
    ``W_i = ζ[(1-Δ_0) T_i/(2S_0) + V_i]``, ``T_i = Σ_{0<a<i} S_a S_{i-a}``,
    ``V_i = Σ_{0<a<i} Δ_a S_{i-a}``, all from lower orders.  Everything is a
    truncated Taylor series in ``h = γ' - γ`` (the same series helpers as
    :func:`clarinet_core.invariant.perturbation_taylor`, which this
    reproduces at λ = 1, where the denominator is 2 and Q_i = P_i).

    Parameters
    ----------
    gamma : float, array_like or mpmath.mpf
        Points γ in (0, 1).
    zeta : float or mpmath.mpf
    order : int
        K >= 0.
    lam : float or mpmath.mpf
        λ in (0, 1].

    Returns
    -------
    list of K+1 arrays, ``phi[i][:, m] = φ_i^{(m)}(γ)/m!``, m = 0..K-i
    """
    check_zeta(zeta)
    check_lam(lam)
    K = check_order(order)
    check_range("gamma", gamma, 0.0, 1.0, lo_open=True, hi_open=True)
    mp = _is_hp(gamma, zeta, lam)
    if mp:
        # mpmath numbers at mpmath's current precision, or gmpy2 numbers at
        # the current gmpy2 context precision (the sweeps of this module)
        P = _param(gamma, zeta, lam)
        g = np.atleast_1d(np.array(gamma, dtype=object)).ravel()
        g = np.array([P(v) for v in g], dtype=object)
        one = P(1)
        z, la = P(zeta), P(lam)
        dtype = object
    else:
        g = np.atleast_1d(np.asarray(gamma, dtype=float)).ravel()
        one = 1.0
        z, la = float(zeta), float(lam)
        dtype = float
    kap = beta(la) * z
    N, L = g.size, K + 1
    comb = [np.array([one * math.comb(s + r, r) for s in range(L)], dtype=dtype)
            for r in range(L)]
    # S_0(γ + t): h(S_0) = γ + t, order by order (Eq. L1 as a series)
    S0 = np.zeros((N, L), dtype=dtype)
    S0[:] = 0 * one
    S0[:, 0] = [_solve_h(v, kap) for v in g]
    hp0 = 2 * S0[:, 0] + kap * (1 - 3 * S0[:, 0] ** 2)
    for k in range(1, L):
        S2 = _mul(S0, S0, k + 1)
        S3 = _mul(S2, S0, k + 1)
        rest = S2[:, k] + kap * (S0[:, k] - S3[:, k])
        S0[:, k] = ((one if k == 1 else 0 * one) - rest) / hp0
    D0 = _mul(S0, S0, L)
    U0 = z * (S0 - _mul(D0, S0, L))
    Phi = [U0 / (1 + la)]
    inv2S0 = _recip(2 * S0, L)
    oneD = -D0
    oneD[:, 0] = oneD[:, 0] + one                    # 1 - Δ_0
    three = -3 * D0
    three[:, 0] = three[:, 0] + one                  # 1 - 3Δ_0
    fp = z * _mul(three, inv2S0, L)                  # f'(Δ_0)
    den = (1 - la) * fp
    den[:, 0] = den[:, 0] + (1 + la)
    invden = _recip(den, L)
    one_m_fp = -fp
    one_m_fp[:, 0] = one_m_fp[:, 0] + one
    a_coef = _mul(oneD, inv2S0, L)                   # (1 - Δ_0)/(2 S_0)
    Delta, S = [D0], [S0]
    for i in range(1, K + 1):
        Li = L - i
        Q = np.zeros((N, Li), dtype=dtype)
        Q[:] = 0 * one
        for j in range(i):
            r = i - j
            Q = Q - la * (-1) ** r * _deriv(Phi[j], r, Li, comb)
        T = np.zeros((N, Li), dtype=dtype)
        T[:] = 0 * one
        V = T.copy()
        for a in range(1, i):
            T = T + _mul(S[a], S[i - a], Li)
            V = V + _mul(Delta[a], S[i - a], Li)
        W = z * (_mul(a_coef, T, Li) + V)
        phi_i = _mul(_mul(one_m_fp, Q, Li) - W, invden, Li)
        Phi.append(phi_i)
        Di = -((1 - la) * phi_i + Q)                 # Δ_i = -p_i
        Delta.append(Di)
        S.append(_mul(Di - T, inv2S0, Li))
    return Phi


def _shape_like(values, gamma):
    if isinstance(gamma, (mpmath.mpf, MPFR)):
        return values[0]
    out = values.reshape(np.shape(gamma))
    return out[()] if out.ndim == 0 else out


def perturbation_terms(gamma, zeta, order, *, lam=1.0):
    """Terms φ_0(γ) … φ_K(γ) of the lossy invariant curve (Eq. L7); φ_0 = x*."""
    T = perturbation_taylor(gamma, zeta, order, lam=lam)
    return [_shape_like(P[:, 0], gamma) for P in T]


def invariant_curve(gamma, zeta, eps, order=8, *, lam=1.0):
    """φ_ε(γ) = Σ_{i<=K} ε^i φ_i(γ) for the lossy map (Eq. L6)."""
    check_positive("eps", eps)
    terms = perturbation_terms(gamma, zeta, order, lam=lam)
    if _is_hp(gamma, zeta, lam) and not isinstance(eps, (mpmath.mpf, MPFR)):
        eps = _param(gamma, zeta, lam)(eps)
    total = terms[-1]
    for t in reversed(terms[:-1]):
        total = total * eps + t
    return total


def series_residual(gamma, zeta, eps, order, *, lam=1.0, digits=50):
    """Residual φ_ε(γ) - G(φ_ε(γ-ε), γ) of the K-term series, at ``digits`` digits.

    The series solves the invariance equation up to O(ε^{K+1}): halving ε
    divides the residual by about 2^{K+1} (checked in the tests).
    """
    check_positive("eps", eps)
    with _local_bits(digits):
        g, e = param_mpfr(gamma), param_mpfr(eps)
        z, la = param_mpfr(zeta), param_mpfr(lam)
        a = invariant_curve(g, z, e, order, lam=la)
        b = invariant_curve(g - e, z, e, order, lam=la)
        return float(a - _model.G(b, g, z, lam=la))


def optimal_truncation(gamma, zeta, eps, *, lam=1.0, max_order=30):
    """For each γ: (k, |ε^k φ_k|), k >= 1 the index of the smallest term.

    Summing the terms below k is the optimal truncation of the asymptotic
    series; the smallest term estimates its error.
    """
    terms = np.abs(np.array(perturbation_terms(np.atleast_1d(gamma), zeta,
                                               max_order, lam=lam), dtype=float))
    mags = terms * float(eps) ** np.arange(max_order + 1)[:, None]
    k = 1 + np.argmin(mags[1:], axis=0)
    return k, mags[k, np.arange(mags.shape[1])]


def invariant_curve_grid(zeta, eps, gamma0, n_last, *, lam=1.0, digits=None,
                         order=8, gamma_cap=0.99, max_order=30, max_low_order=14):
    """The lossy invariant orbit on γ_n = γ_0 + nε, n = 0..n_last, to working precision.

    As for the lossless :func:`clarinet_core.invariant_curve_grid`, but with
    the lossy map: a *backward* sweep with ``G⁻¹`` (:func:`clarinet_core.G_inverse`
    with ``lam``) from the optimally truncated series at the first γ_n where
    ``Π|G'|`` from γ_st has grown past 1/a (or at ``gamma_cap``), down to
    γ_st, where errors shrink by 1/|G'| per step; a *forward* sweep with
    ``G`` from the optimally truncated series just above the superstable
    point up to γ_st (errors shrink by |G'| < 1); the ``order``-term series
    below (optimally truncated at each γ_n, from order 1 up to ``max_order``;
    ``order`` where γ_n <= 1e-3).  Returns float64, or mpmath numbers at
    ``digits`` digits.

    Returns
    -------
    phi : ndarray (n_last + 1,)
    info : dict (junction index, gap between the two sweeps there)
    """
    check_loss(zeta, lam)
    check_positive("eps", eps)
    check_range("gamma0", gamma0, 0.0, 1.0, hi_open=True)
    digits = check_digits(digits)
    z, e, g0, la = float(zeta), float(eps), float(gamma0), float(lam)
    n_top = int(math.floor((gamma_cap - g0) / e))
    gam = g0 + e * np.arange(max(n_top, n_last) + 1)
    if gam[n_last] >= 1.0:
        raise ValueError(f"n_last = {n_last} reaches γ >= 1")
    n_top = min(gam.size - 1, int(np.searchsorted(gam, 1.0)) - 1)
    gst = gamma_st(z, lam=la)
    n_st = int(np.searchsorted(gam, gst))
    logd = np.asarray(ln_abs_dG_fixed(np.clip(gam[:n_top + 1], 0, 1), z, lam=la))
    need = -log_precision(digits) + 10
    acc = np.cumsum(logd[n_st:n_top + 1])
    n_b = n_top
    if acc.size and acc[-1] > need:
        n_b = min(n_top, max(n_last, n_st + int(np.searchsorted(acc, need)) + 1))
    k_b = int(optimal_truncation(gam[n_b], z, e, lam=la, max_order=max_order)[0][0]) - 1
    # forward start: smallest (series error x damping Π|G'| up to γ_st)
    cand = np.nonzero((gam[:n_st] > 1e-3))[0]
    if cand.size:
        ks, errs = optimal_truncation(gam[cand], z, e, lam=la, max_order=max_order)
        csum = np.concatenate([[0.0], np.cumsum(logd[:n_st])])
        damp = csum[n_st] - csum[cand + 1]           # Σ_{m=n+1}^{n_st-1} ln|G'_m|
        best = int(np.argmin(np.log(errs + 1e-300) + damp))
        n_f, k_f = int(cand[best]), int(ks[best]) - 1
        k_low = {int(n): int(k) - 1 for n, k in zip(cand, ks)}
    else:
        n_f, k_f, k_low = max(n_st - 1, 0), order, {}
    hp = digits is not None
    # high precision: gmpy2 numbers at digits + 10 digits in a local context
    # (no global precision changes), converted to mpmath exactly at the end
    ctx = _local_bits(digits + 10) if hp else contextlib.nullcontext()
    with ctx:
        if hp:
            zz, ll, ee, g0 = (param_mpfr(v) for v in (zeta, lam, eps, gamma0))
        else:
            zz, ll, ee = z, la, e

        def gamma_n(n):
            return g0 + n * ee if hp else gam[n]

        def series(n, k):
            if hp:
                return invariant_curve(gamma_n(n), zz, ee, k, lam=ll)
            return float(invariant_curve(gam[n], z, e, k, lam=la))

        vals = [None] * (n_b + 1)
        # below n_f: the series truncated at each γ_n's smallest term (at most
        # max_low_order terms), all points in one batch
        low = [n for n in range(0, n_f) if gam[n] > 0]
        if low:
            kmax = min(max([k_low.get(n, order) for n in low]), max_low_order)
            if hp:
                gl = np.array([gamma_n(n) for n in low], dtype=object)
                T = perturbation_terms(gl, zz, kmax, lam=ll)
            else:
                T = perturbation_terms(gam[low], z, kmax, lam=la)
            for j, n in enumerate(low):
                k = min(k_low.get(n, order), kmax)
                acc = T[k][j]
                for i in range(k - 1, -1, -1):
                    acc = acc * ee + T[i][j]
                vals[n] = acc
        for n in range(0, n_f):
            if vals[n] is None:
                vals[n] = 0 * zz                       # undefined at γ = 0
        vals[n_f] = series(n_f, k_f)
        for n in range(n_f + 1, n_st):
            vals[n] = _model.G(vals[n - 1], gamma_n(n), zz, lam=ll)
        vals[n_b] = series(n_b, k_b)
        fwd_end = vals[n_st - 1] if n_st >= 1 else None
        for n in range(n_b, n_st, -1):
            vals[n - 1] = _model.G_inverse(vals[n], gamma_n(n), zz, lam=ll)
        gap = 0.0
        if fwd_end is not None:
            gap = float(abs(_model.G(fwd_end, gamma_n(n_st), zz, lam=ll) - vals[n_st]))
            vals[n_st - 1] = fwd_end
    if hp:
        out = np.array([to_mpf(v) for v in vals[:n_last + 1]], dtype=object)
    else:
        out = np.array(vals[:n_last + 1], dtype=float)
    info = dict(n_forward_start=n_f, n_st=n_st, n_backward_start=n_b,
                order_forward_start=k_f, order_backward_start=k_b,
                junction_gap=gap)
    return out, info


# --------------------------------------------------------------------------
# Ĩ(γ; ζ, λ) in closed form (Eq. L8)
# --------------------------------------------------------------------------
def _E_small(s, r):
    """∫(1-3s²)[ln|s-r| - ln(s+r)] ds for the root r = s_ss (s may equal r)."""
    s = np.asarray(s, float)
    d = s - r
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = np.where(d == 0, 0.0, d * (1 - s * s - s * r - r * r) * np.log(np.abs(d)))
    return t1 - (s + r) * (1 - s * s + s * r - r * r) * np.log(s + r) + r * s * s


def _E_large(s, r):
    """The same antiderivative for the root r = 1/(3 s_ss) >= 1 > s (up to a
    constant): s(1-s²) ln((r-s)/(r+s)) - r(1-r²) ln(1 - s²/r²) + r s²."""
    s = np.asarray(s, float)
    u = s / r
    return (s * (1 - s * s) * (-2 * np.arctanh(u)) - r * (1 - r * r) * np.log1p(-u * u)
            + r * s * s)


def _H_lossy(s, zeta, lam):
    """Antiderivative in s of ln|G'(x*)| h'(s), h'(s) = 2s + κ(1 - 3s²)."""
    kap = float(beta(lam)) * zeta
    a = float(_model.sqrt_gamma_ss(zeta))
    b = 1 / (3 * a)
    out = _I_tilde_H(np.asarray(s, float), zeta, np)
    if kap != 0:
        out = out + kap * (_E_small(s, a) - _E_large(s, b))
    if lam != 1:
        out = out + math.log(lam) * _h(np.asarray(s, float), kap)
    return out


_NEAR_ST = 0.1
_GL32 = np.polynomial.legendre.leggauss(32)


def I_tilde(gamma, zeta, *, lam=1.0):
    """Ĩ(γ; ζ, λ) = ∫_{γ_st}^{γ} ln|G'(x*(γ'))| dγ' with losses (Eq. L8), closed form.

    With γ = h(s) (Eq. L1), ``dγ = h'(s) ds`` and
    ``ln|G'| = ln λ + ln|(s-a)/(s+a)| - ln|(s-b)/(s+b)|`` (a = s_ss,
    b = 1/(3a), the roots of Eq. eqRec:GppF in s), a polynomial times
    logarithms: ``Ĩ = H(s) - H(s_st)`` with ``H`` = the lossless antiderivative
    of 2s ln|G'| (:func:`clarinet_core.I_tilde`) + ``κ(E_a - E_b)`` +
    ``ln λ · h(s)``.  Within 0.1 of γ_st (where the two H values would cancel)
    Ĩ is the 32-point Gauss–Legendre integral in s, exact to rounding.

    Parameters
    ----------
    gamma : float or array_like, in [0, 1]
    zeta : float
    lam : float, λ with γ_st(ζ, λ) < 1

    Returns
    -------
    float or ndarray, Ĩ >= 0 with Ĩ(γ_st) = 0
    """
    check_loss(zeta, lam)
    check_range("gamma", gamma, 0.0, 1.0)
    z, la = float(zeta), float(lam)
    g = np.asarray(gamma, float)
    flat = g.ravel()
    s = np.atleast_1d(np.asarray(fixed_point_s(flat, z, lam=la), float))
    s_st = float(sqrt_gamma_st(z, lam=la))
    g_st = float(gamma_st(z, lam=la))
    out = np.asarray(_H_lossy(s, z, la) - _H_lossy(s_st, z, la), float)
    near = np.abs(flat - g_st) < _NEAR_ST
    if near.any():
        x, w = _GL32
        kap = float(beta(la)) * z
        half = (s[near] - s_st) / 2
        nodes = s_st + half[:, None] * (1 + x[None, :])
        integ = _ln_abs_dG_s(nodes, z, la) * _h_prime(nodes, kap)
        out = out.copy()
        out[near] = half * (integ * w[None, :]).sum(axis=1)
    return as_result(out.reshape(g.shape))


def I_tilde_second_derivative(zeta, *, lam=1.0):
    """Ĩ''(γ_st) = d ln|G'|/dγ at γ_st = ζ(1+3s²)/(s²(1-β²) h'(s)) at s = s_st.

    From ``d ln|G'|/ds = -2q'/(1-q²)``, ``q' = -ζ(1+3s²)/(2s²)``, q = -β at
    the threshold.  λ = 1: 3√3 ζ (App. C).
    """
    check_loss(zeta, lam)
    z, la = float(zeta), float(lam)
    b = float(beta(la))
    s = float(sqrt_gamma_st(z, lam=la))
    return z * (1 + 3 * s * s) / (s * s * (1 - b * b) * _h_prime(s, b * z))


def I_tilde_quadratic(gamma, zeta, *, lam=1.0):
    """Quadratic approximation Ĩ ≈ Ĩ''(γ_st)(γ - γ_st)²/2 (Eq. wngst with losses)."""
    c = I_tilde_second_derivative(zeta, lam=lam)
    check_range("gamma", gamma, 0.0, 1.0)
    g = np.asarray(gamma, float)
    return as_result(c / 2 * (g - gamma_st(zeta, lam=lam)) ** 2)


# --------------------------------------------------------------------------
# envelopes, noise and the dynamic threshold (Eqs. L12-L14)
# --------------------------------------------------------------------------
def log_w_tilde(gamma, zeta, eps, gamma0, w0, *, lam=1.0):
    """ln w̃(γ) = ln|w_0| + (Ĩ(γ+ε) - Ĩ(γ_0+ε))/ε (Eq. Wfunction with losses)."""
    check_positive("eps", eps)
    check_positive("|w0|", abs(float(w0)))
    e = float(eps)
    check_range("gamma", gamma, 0.0, 1.0 - e)
    check_range("gamma0", gamma0, 0.0, 1.0 - e)
    g = np.asarray(gamma, float)
    return as_result(math.log(abs(float(w0))) + (np.asarray(I_tilde(g + e, zeta, lam=lam))
                     - float(I_tilde(gamma0 + e, zeta, lam=lam))) / e)


def log_w_min(zeta, eps, gamma0, w0, *, lam=1.0):
    """ln w_min = ln|w_0| - Ĩ(γ_0)/ε (Eq. 4 with losses)."""
    check_positive("eps", eps)
    check_positive("|w0|", abs(float(w0)))
    return math.log(abs(float(w0))) - float(I_tilde(gamma0, zeta, lam=lam)) / float(eps)


def log_A(gamma, zeta, eps, gamma0, w0, *, lam=1.0):
    """ln A = 2 ln w̃ (deterministic part of ⟨w²⟩, Eq. 2)."""
    return 2 * np.asarray(log_w_tilde(gamma, zeta, eps, gamma0, w0, lam=lam))


def _gauss_width(zeta, eps, lam):
    c = I_tilde_second_derivative(zeta, lam=lam)
    return min(0.01, 0.2 * math.sqrt(float(eps) / (2 * c)))


def log_B_integral(gamma, zeta, eps, gamma0, sigma, *, lam=1.0):
    """ln B(γ), B = σ²/ε ∫_{γ_0+ε}^{γ+ε} exp(2(Ĩ(γ+ε) - Ĩ(γ'+ε))/ε) dγ' (Eqs. 2, bn).

    The same quadrature as :func:`clarinet_core.log_B_integral`, with the
    lossy Ĩ; nothing overflows.
    """
    check_positive("eps", eps)
    check_positive("sigma", sigma)
    e, z, la = float(eps), float(zeta), float(lam)
    check_range("gamma0", gamma0, 0.0, 1.0 - 2 * e)
    check_range("gamma", gamma, float(gamma0), 1.0 - 2 * e)
    g = np.atleast_1d(np.asarray(gamma, float))
    integrand = lambda gp: np.exp(-2 * np.asarray(I_tilde(gp + e, z, lam=la)) / e)
    C = gauss_legendre_cumulative(integrand, gamma0 + e, g.ravel() + e,
                                  breakpoints=[gamma_st(z, lam=la) - e],
                                  max_width=_gauss_width(z, e, la),
                                  refine=[gamma_ss(z, lam=la) - e])
    with np.errstate(divide="ignore"):
        out = (2 * math.log(sigma) - math.log(e)
               + 2 * np.asarray(I_tilde(g.ravel() + e, z, lam=la)) / e + np.log(C))
    out = np.where(C > 0, out, -np.inf)
    return as_result(out.reshape(np.shape(gamma)))


def log_B_erf(gamma, zeta, eps, gamma0, sigma, *, lam=1.0):
    """ln B with the quadratic Ĩ integrated in closed form (erf, Eq. bngst2An with losses).

    ``B ≈ σ²/ε exp(2Ĩ(γ+ε)/ε) (1/2)√(πε/c) [erf(k(γ+2ε-γ_st)) - erf(k(γ_0+2ε-γ_st))]``,
    ``c = Ĩ''(γ_st)``, ``k = √(c/ε)``; λ = 1: c = 3√3ζ.
    """
    check_positive("eps", eps)
    check_positive("sigma", sigma)
    e, z, la = float(eps), float(zeta), float(lam)
    check_range("gamma", gamma, float(gamma0), 1.0 - e)
    c = I_tilde_second_derivative(z, lam=la)
    gst = gamma_st(z, lam=la)
    k = math.sqrt(c / e)
    g = np.asarray(gamma, float)
    br = special.erf(k * (g + 2 * e - gst)) - special.erf(k * (gamma0 + 2 * e - gst))
    with np.errstate(divide="ignore"):
        out = (2 * math.log(sigma) - math.log(e)
               + 2 * np.asarray(I_tilde(g + e, z, lam=la)) / e
               + math.log(0.5 * math.sqrt(math.pi * e / c)) + np.log(br))
    return as_result(out)


def dynamic_threshold(zeta, eps, gamma0, *, lam=1.0, sigma=0.0, digits=None,
                      w_macro=W_MACRO):
    """Dynamic oscillation threshold γ_dt(ζ, ε, γ_0; λ) with and without noise.

    * σ = 0 and ``digits`` None: the root γ > γ_st - ε of
      ``Ĩ(γ+ε) = Ĩ(γ_0+ε)`` (the lossy Ĩ, Eq. L8);
    * otherwise, with σ_eff = max(σ, 10^-digits) (finite precision acts as
      noise, :func:`clarinet_core.conventions.log_effective_sigma`): the first γ
      where √B (Eq. bn) reaches ``w_macro``, or the noiseless threshold if it
      comes first.

    ``digits=None`` with σ = 0 is the ideal (infinitely precise) system;
    float64 runs are modelled by ``sigma=2**-52``.

    Raises
    ------
    ValueError
        Naming ``lam`` if γ_st(ζ, λ) >= 1; if no threshold exists below 1 - ε.
    """
    check_loss(zeta, lam)
    check_positive("eps", eps)
    check_sigma(sigma)
    digits = check_digits(digits)
    z, e, la = float(zeta), float(eps), float(lam)
    gst = gamma_st(z, lam=la)
    check_range("gamma0", gamma0, 0.0, gst, hi_open=True)
    target = float(I_tilde(gamma0 + e, z, lam=la))
    top = 1.0 - e
    f = lambda g: float(I_tilde(g + e, z, lam=la)) - target
    lo = max(gst - e, gamma0)
    g_det = math.inf if f(top) < 0 else optimize.brentq(f, lo, top, xtol=1e-14)
    if sigma == 0 and digits is None:
        if not math.isfinite(g_det):
            raise ValueError(
                f"lam = {la!r}: no dynamic threshold below γ = {top:g} for "
                f"zeta={z}, eps={e}, gamma0={gamma0}: Ĩ(1) = {f(top) + target:.6g} "
                f"< Ĩ(γ_0+ε) = {target:.6g}, the amplitude never regains its "
                "initial value before the reed closes at rest (γ = 1)")
        return g_det
    log_sig = log_effective_sigma(sigma, digits)
    top2 = 1.0 - 2 * e
    lo2 = max(gst - e, gamma0)
    grid = np.linspace(lo2, top2, 400)
    lb = lambda gg: (np.asarray(log_B_integral(gg, z, e, gamma0, 1.0, lam=la)) / 2
                     + log_sig - math.log(w_macro))
    vals = lb(grid)
    k = np.nonzero(vals > 0)[0]
    if k.size == 0:
        g_noise = math.inf
    elif k[0] == 0:
        g_noise = grid[0]
    else:
        g_noise = optimize.brentq(lambda v: float(lb(v)), grid[k[0] - 1], grid[k[0]],
                                  xtol=1e-12)
    g = min(g_det, g_noise)
    if not math.isfinite(g):
        raise ValueError(f"lam = {la!r}: no dynamic threshold below γ = {top2:g} "
                         f"for zeta={z}, eps={e}, gamma0={gamma0}")
    return g


# --------------------------------------------------------------------------
# simulation along a ramp with losses
# --------------------------------------------------------------------------
def ramp_profile_mp(eps, gamma0, n_iter, gamma_M=None, digits=None):
    """γ_1..γ_N of the (interrupted) ramp: exact decimals at ``digits`` digits
    (mpmath numbers, the decimal reading of ε and γ_0), or float64."""
    from .profiles import ramp_profile
    if digits is None:
        return ramp_profile(eps, gamma0, n_iter, gamma_M)[1:]
    with _local_bits(int(digits) + 10):
        g0, e = param_mpfr(gamma0), param_mpfr(eps)
        gM = None if gamma_M is None else param_mpfr(gamma_M)
        out = []
        for n in range(1, n_iter + 1):
            v = g0 + n * e
            out.append(to_mpf(v if gM is None or v <= gM else gM))
    return out


def simulate_ramp(zeta, eps, gamma0, x0, n_iter, *, lam=1.0, gamma_M=None,
                  digits=None, sigma=0.0, seed=None, noise_on="gamma"):
    """(γ_n, x_n), n = 0..N, of the lossy map along a (interrupted) ramp.

    :func:`clarinet_core.simulation.simulate_profile` with ``lam`` on the
    profile of Eq. (Gamma_prof).  γ is returned as float64.
    """
    from .simulation import simulate_profile
    check_lam(lam)
    gs = ramp_profile_mp(eps, gamma0, n_iter, gamma_M, digits)
    x = simulate_profile(zeta, gs, x0, digits=digits, sigma=sigma, seed=seed,
                         noise_on=noise_on, lam=lam)
    g = np.concatenate([[float(gamma0)], [float(v) for v in gs]])
    return g, x


def simulated_onset(zeta, eps, gamma0=0.0, *, lam=1.0, digits=200, x0=0.0,
                    level=0.01, n_min=10):
    """Observed onset of a simulated ramp: first n > ``n_min`` with
    |x_n - x_{n-1}| > ``level`` (the criterion of issue 11), and γ_n there.

    Returns
    -------
    (n, gamma_n) or (None, None)
    """
    n_iter = int(math.floor((1.0 - float(gamma0)) / float(eps))) - 1
    g, x = simulate_ramp(zeta, eps, gamma0, x0, n_iter, lam=lam, digits=digits)
    xf = np.array([float(v) for v in x])
    d = np.abs(np.diff(xf))                   # d[n-1] = |x_n - x_{n-1}|
    idx = np.nonzero(d[n_min:] > level)[0]
    if not idx.size:
        return None, None
    n = int(idx[0]) + n_min + 1
    return n, float(g[n])


# --------------------------------------------------------------------------
# I(γ) along the invariant curve (Eq. in with losses)
# --------------------------------------------------------------------------
def I_integral(gamma, zeta, eps, *, lam=1.0, order=4):
    """I(γ) = ∫_{γ_st}^{γ} ln|G'(φ_ε(γ'-ε), γ')| dγ' with the lossy series φ_ε (Eq. in).

    γ must exceed ε + 0.01 (the series diverges at γ → 0).  The integrand's
    logarithmic singularity (G' = 0 along φ_ε) is located by Brent's method
    and the Gauss–Legendre panels are refined towards it.
    """
    check_loss(zeta, lam)
    check_positive("eps", eps)
    check_range("gamma", gamma, float(eps) + 0.01 - 1e-12, 1.0)
    z, e, la = float(zeta), float(eps), float(lam)

    def dg(gp):
        phi = invariant_curve(np.asarray(gp) - e, z, e, order, lam=la)
        return _model.dG(phi, gp, z, lam=la)
    integrand = lambda gp: np.log(np.abs(dg(gp)))
    g = np.asarray(gamma, float)
    gst = gamma_st(z, lam=la)
    grid = np.linspace(e + 0.01, 1.0, 2001)
    d = np.asarray(dg(grid))
    sing = [optimize.brentq(lambda t: float(dg(t)), grid[k], grid[k + 1], xtol=1e-15)
            for k in np.nonzero(np.sign(d[:-1]) != np.sign(d[1:]))[0]]
    out = gauss_legendre_cumulative(integrand, gst, g.ravel(), breakpoints=sing,
                                    refine=sing)
    return as_result(out.reshape(g.shape))


# --------------------------------------------------------------------------
# the recipe of Fig. algo with losses
# --------------------------------------------------------------------------
def predict_envelope(zeta, eps, gamma0, x0, gamma_M, *, lam=1.0, sigma=0.0,
                     n_iter=None, digits=None, order=8, n_after=80):
    """Predicted envelope of an interrupted ramp with losses (the recipe of §4, Fig. algo).

    The four steps of :func:`clarinet_core.predict_envelope`, each with its
    lossy counterpart: explicit iterations of the lossy map until
    ``|x_n - φ_ε(γ_n)| < ε`` beyond γ_ss(ζ, λ); growing phase
    ``√(A + B)`` with the lossy Ĩ (Eqs. WfunctionPl, rec-noise with
    Ĩ''(γ_st) in place of 3√3ζ); change of reference at M (Eq. 14 / 141 with
    the lossy φ_ε and x*); static phase ``|G'(x*(γ_M))|^{n-M}`` (Eq. 1 with
    the lossy slope).  σ is a noise on x (Eq. rec-noise, σ_eff = max(σ, a)).
    The result is a :class:`clarinet_core.recipe.Prediction`.
    """
    from .profiles import interruption_index, ramp_profile
    from .recipe import EQ141_RATIO, Prediction
    check_loss(zeta, lam)
    check_positive("eps", eps)
    check_sigma(sigma)
    digits = check_digits(digits)
    e, z, la = float(eps), float(zeta), float(lam)
    gst = gamma_st(z, lam=la)
    check_range("gamma_M", gamma_M, gst, 1.0 - e, lo_open=True)
    check_range("gamma0", gamma0, 0.0, float(gamma_M), lo_open=True)
    M = interruption_index(e, gamma0, gamma_M)
    N = M + n_after if n_iter is None else int(n_iter)
    if N <= M:
        raise ValueError(f"n_iter = {N} must exceed M = {M}")
    gam = ramp_profile(e, gamma0, N, gamma_M)
    _, x = simulate_ramp(z, e, gamma0, x0, M, lam=la, gamma_M=gamma_M, digits=digits)
    x = np.array([float(v) for v in x])
    phi = np.asarray(invariant_curve(gam[:M + 1], z, e, order, lam=la), float)
    w_exp = np.abs(x - phi)
    ok = np.nonzero((w_exp < e) & (gam[:M + 1] > gamma_ss(z, lam=la)))[0]
    N_lin = int(ok[0]) if ok.size else M
    log_w = np.empty(N + 1)
    explicit = np.zeros(N + 1, bool)
    explicit[:N_lin] = True
    with np.errstate(divide="ignore"):
        log_w[:N_lin] = np.log(w_exp[:N_lin])
    log_sig = log_effective_sigma(sigma, digits)
    c = I_tilde_second_derivative(z, lam=la)
    nn = np.arange(N_lin, M + 1)
    It = np.asarray(I_tilde(np.minimum(gam[nn] + e, 1.0), z, lam=la))
    I_lin = float(I_tilde(min(gam[N_lin] + e, 1.0), z, lam=la))
    log_det = math.log(max(w_exp[N_lin], 1e-300)) + (It - I_lin) / e
    log_noise = log_sig + 0.25 * math.log(math.pi / (c * e)) + It / e   # Eq. rec-noise
    log_noise = np.where(gam[nn] >= gst, log_noise, log_sig)
    log_w[N_lin:M + 1] = 0.5 * np.logaddexp(2 * log_det, 2 * log_noise)
    growing = "WfunctionPl" if log_det[-1] >= log_noise[-1] else "rec-noise"
    lwm = float(log_w[M])
    gap = float(invariant_curve(float(gamma_M), z, e, order, lam=la)
                - fixed_point(float(gamma_M), z, lam=la))
    if lwm < math.log(EQ141_RATIO * abs(gap)):
        branch, wp = "eq141", abs(gap)
    else:
        branch, wp = "eq14", abs(math.exp(lwm) + gap)
    lg = math.log(abs(float(dG_fixed(float(gamma_M), z, lam=la))))
    k = np.arange(1, N - M + 1)
    log_w[M + 1:] = math.log(wp) + k * lg
    return Prediction(n=np.arange(N + 1), gamma=gam, log_w=log_w, N_lin=N_lin,
                      M=M, growing_branch=growing, static_branch=branch,
                      log_w_minus_M=lwm, gap_M=gap, w_plus_M=wp,
                      sigma_eff=math.exp(log_sig), explicit=explicit)


def actual_envelope(zeta, eps, gamma0, x0, gamma_M, n_iter, *, lam=1.0,
                    digits=60, order=8):
    """Simulated interrupted ramp and its "actual envelope" with losses (§5).

    |x_n - φ_n| with φ_n the lossy invariant orbit to working precision
    (:func:`invariant_curve_grid`) for n < M, at n = M the orbit continued by
    the map to γ_M when γ_M is off the grid γ_0 + nε
    (:func:`clarinet_core.interruption_index`: M is the first n with
    γ_n = γ_M), and x*(γ_M) after.

    Returns
    -------
    dict: gamma, x (float64), w (float64), M, phi (float64 reference)
    """
    from .profiles import interruption_index
    from .recipe import actual_envelope as _abs_diff
    check_loss(zeta, lam)
    M = interruption_index(eps, gamma0, gamma_M)
    g, x = simulate_ramp(zeta, eps, gamma0, x0, n_iter, lam=lam, gamma_M=gamma_M,
                         digits=digits)
    phi, _ = invariant_curve_grid(zeta, eps, gamma0, min(M, n_iter), lam=lam,
                                  digits=digits, order=order)
    ref = np.empty(n_iter + 1, dtype=object if digits else float)
    ref[:min(M, n_iter) + 1] = phi
    if 0 < M <= n_iter and float(gamma0) + M * float(eps) > float(gamma_M) + 1e-12:
        # γ_M is reached at n = M off the grid γ_0 + nε: the orbit on the
        # invariant curve at M-1 meets γ_M (as clarinet_core.reference_curve)
        if digits:
            with _local_bits(digits + 10):
                ref[M] = to_mpf(_model.G(param_mpfr(ref[M - 1]), param_mpfr(gamma_M),
                                         param_mpfr(zeta), lam=param_mpfr(lam)))
        else:
            ref[M] = float(_model.G(float(ref[M - 1]), float(gamma_M), float(zeta), lam=float(lam)))
    if M < n_iter:
        if digits:
            with _local_bits(digits + 10):
                xs = to_mpf(fixed_point(param_mpfr(gamma_M), param_mpfr(zeta),
                                        lam=param_mpfr(lam)))
        else:
            xs = float(fixed_point(gamma_M, zeta, lam=lam))
        ref[M + 1:] = xs
    w = _abs_diff(x, ref)
    return dict(gamma=g, x=np.array([float(v) for v in x]), w=w, M=M,
                phi=np.array([float(v) for v in ref]))


def attack_signal(x, lam=1.0):
    """A sequence whose first differences are the lossy mouthpiece pressure
    ``p_n = x_n - λ x_{n-1}``, for :func:`clarinet_core.audio.audio_player`
    (which plays the differences of its input, ``x_n - x_{n-1}``)."""
    check_lam(lam)
    xf = np.array([float(v) for v in x])
    p = xf[1:] - float(lam) * xf[:-1]
    return np.concatenate([[0.0], np.cumsum(p)])
