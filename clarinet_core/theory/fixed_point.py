"""Fixed point, local stability, static thresholds and the static bifurcation
diagram of the Raman model, for any reflection coefficient λ (§2.2–2.3, App. B.2).

At constant γ the fixed point ``x* = G(x*)`` (Eq. 5 of the article).  With the
wave relation ``y_n = -λ x_{n-1}`` (λ = 1: the article's lossless resonator)
``x_n = x_{n-1} = x*`` gives ``p* = (1-λ)x*`` and ``u* = (1+λ)x*``, hence
``p* = β F(p*)`` with ``β = (1-λ)/(1+λ)``.  With ``Δ = γ - p = s²`` on the
open-reed branch this is

    h(s) := s² + κ s(1 - s²) = γ,   κ = βζ,   x* = ζ s(1 - s²)/(1 + λ),

a cubic increasing on [0, 1].  λ = 1: ``s = √γ`` and ``x* = ζ(1-γ)√γ/2``
(Eq. 31 of the article, φ_0).  The slope is

    G'(x*) = -λ (1 + F')/(1 - F') = λ (ζ(1-3s²) - 2s)/(ζ(1-3s²) + 2s)

(Eq. 29 of the article at λ = 1).  ``G'(x*) = -1`` at the static threshold
``γ_st = h(s_st)``, ``s_st = (β + √(β² + 3ζ²))/(3ζ)`` (1/3 without losses),
and ``G'(x*) = 0`` at the superstable point ``γ_ss = h(s_ss)`` with the
lossless ``s_ss = ζ/(1 + √(1+3ζ²))`` (the fold of G, :mod:`clarinet_core.model.raman`).

Every function takes ``lam`` keyword-only (default 1).  At λ = 1 the closed
forms of the article are used as written (exact specialisations: γ_st = 1/3,
s = √γ); λ < 1 uses the general formulas.  Numbers: float64 (arrays
broadcast over γ and ζ), mpmath numbers (at mpmath's current precision, read
and never changed) and gmpy2 numbers (at the current context precision).
"""
from __future__ import annotations

import math

import gmpy2
import mpmath
import numpy as np
from scipy import optimize

from clarinet_core.numerics.arith import (reads_numbers, MPFR, as_result as _as_result, check_array,
                                          check_lam, check_n_iter, check_positive,
                                          check_range, check_zeta, is_hp, is_lossless,
                                          is_mp, log_abs, param_mpf, param_mpfr,
                                          param_reader, sqrt_of)
from clarinet_core.model import _map_jit
from clarinet_core.model.raman import (F, G, _G_array, _solve_open, _solve_open_float64,
                                      sqrt_gamma_ss)

__all__ = ["GAMMA_ST", "beta", "lam_min", "check_loss", "gamma_st", "sqrt_gamma_st",
           "gamma_st_small_loss", "gamma_ss", "gamma_extinction", "gamma_beating",
           "fixed_point", "fixed_point_s", "fixed_point_p", "dG_fixed", "d2G_fixed",
           "ln_abs_dG_fixed", "static_growth_iterations", "static_transient_envelope",
           "two_state_amplitude", "two_state_x", "static_bifurcation"]

#: Static oscillation threshold of the lossless model, γ_st = 1/3 (§2.2).
GAMMA_ST = 1.0 / 3.0


def _gamma_arr(gamma, lo=0.0, hi=1.0):
    check_range("gamma", gamma, lo, hi)
    return np.asarray(gamma, dtype=float)


# --------------------------------------------------------------------------
# the resonator: β, the smallest λ with a threshold
# --------------------------------------------------------------------------
@reads_numbers
def beta(lam):
    """β = (1-λ)/(1+λ): the inverse peak input impedance of the lossy resonator.

    At the fixed point ``p* = (1-λ)x*`` and ``u* = (1+λ)x*``, so
    ``p* = β u* = β F(p*)``.  β = 0 without losses.

    Parameters
    ----------
    lam : float, mpmath.mpf or gmpy2.mpfr
        Reflection coefficient λ in (0, 1].

    Returns
    -------
    float or the high-precision type of ``lam``
    """
    check_lam(lam)
    if is_hp(lam):
        lam = param_reader(lam)(lam)
    return (1 - lam) / (1 + lam)


@reads_numbers
def lam_min(zeta):
    """Smallest λ with an oscillation threshold below γ = 1: λ_min = (1-ζ)/(1+ζ).

    The threshold ``F'(p*) = β`` lies on the open-reed branch iff β < ζ; β = ζ
    gives γ_st = 1 exactly.

    Parameters
    ----------
    zeta : float
        ζ in (0, 1).

    Returns
    -------
    float
    """
    check_zeta(zeta)
    return (1 - zeta) / (1 + zeta)


@reads_numbers
def check_loss(zeta, lam):
    """Validate (ζ, λ) for results that need the static threshold.

    Returns
    -------
    lam, unchanged

    Raises
    ------
    ValueError
        Naming ``lam``, if λ is outside (0, 1] or if β = (1-λ)/(1+λ) >= ζ:
        then γ_st >= 1, outside the supported range γ in [0, 1) (the fixed
        point is stable for every γ < 1 and the reed never oscillates).
    TypeError
        For an array λ.
    """
    check_zeta(zeta)
    if is_lossless(lam):
        return lam
    zmin = float(np.min(zeta)) if np.ndim(zeta) else float(zeta)
    if float(beta(lam)) >= zmin:
        raise ValueError(
            f"lam = {float(lam)!r} is outside the supported range for zeta = "
            f"{zmin!r}: the static threshold γ_st(ζ, λ) would be >= 1 "
            f"(no oscillation below γ = 1); need lam > (1-ζ)/(1+ζ) = "
            f"{lam_min(zmin):.6g}")
    return lam


def _kappa(zeta, lam):
    return beta(lam) * zeta


def _hp_params(*values):
    """(reader, high-precision?) for the numbers among ``values``."""
    hp = is_hp(*values)
    return (param_reader(*values) if hp else None), hp


# --------------------------------------------------------------------------
# the fixed point
# --------------------------------------------------------------------------
def _solve_h(gamma, kappa):
    """Root s in [0, 1] of h(s) = s² + κ s(1 - s²) = γ, γ in [0, 1] (scalar)."""
    sqrt = sqrt_of(gamma)
    if kappa == 0:
        return sqrt(gamma)
    return _solve_open(gamma, kappa, sqrt)


#: 1 - s² below which it is taken from 1 - γ (where 1 - s*s cancels)
_OM_CANCEL = 1 / 16


def _one_minus_s2(s, gamma, kappa, P=None):
    """1 - s² at the fixed point, without the cancellation of 1 - s*s near
    γ = 1: 1 - γ = 1 - h(s) = (1 - s²)(1 - κs), so 1 - s² = (1 - γ)/(1 - κs),
    with 1 - γ exact (Sterbenz).  Used only where 1 - s*s < 1/16 (below, the
    direct form keeps its digits and its values are unchanged).  ``P`` reads
    γ for the high-precision numbers (None: float64)."""
    om = 1 - s * s
    if P is not None:
        return (1 - P(gamma)) / (1 - kappa * s) if om < _OM_CANCEL else om
    g = np.asarray(gamma, float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(om < _OM_CANCEL, (1 - g) / (1 - kappa * s), om)


def _h(s, kappa):
    return s * s + kappa * s * (1 - s * s)


def _h_prime(s, kappa):
    return 2 * s + kappa * (1 - 3 * s * s)


@reads_numbers
def fixed_point_s(gamma, zeta, *, lam=1.0):
    """s* = √(γ - p*) at the fixed point: the root in [0, 1] of
    ``h(s) = s² + βζ s(1 - s²) = γ``.

    Parameters
    ----------
    gamma : float, array_like, mpmath.mpf or gmpy2.mpfr
        Mouth pressure in [0, 1].
    zeta : float, array_like or high-precision number
        ζ in (0, 1).
    lam : float or high-precision number, keyword-only
        λ in (0, 1] (1: √γ).

    Returns
    -------
    float, ndarray or high-precision number
    """
    check_zeta(zeta)
    check_lam(lam)
    check_range("gamma", gamma, 0.0, 1.0)
    P, hp = _hp_params(gamma, zeta, lam)
    if hp:
        g, z = P(gamma), P(zeta)
        return _solve_h(g, _kappa(z, P(lam)))
    g = np.asarray(gamma, float)
    k = np.asarray(_kappa(np.asarray(zeta, float), float(lam)), float)
    if not k.any():
        return _as_result(np.sqrt(g))
    out = np.where(k == 0, np.sqrt(g), _solve_open_float64(g, k))
    return _as_result(out)


@reads_numbers
def fixed_point(gamma, zeta, *, lam=1.0):
    """Fixed point ``x*(γ; ζ, λ) = ζ s(1 - s²)/(1 + λ)``, s = :func:`fixed_point_s`.

    λ = 1: ``x* = ζ(1-γ)√γ/2`` (Eqs. 5 and 31 of the article, φ_0).

    Parameters
    ----------
    gamma : float, array_like, mpmath.mpf or gmpy2.mpfr
        Mouth pressure, in [0, 1] (above 1 the reed is closed at rest).
    zeta : float, array_like or high-precision number
        Embouchure parameter in (0, 1).
    lam : float or high-precision number, keyword-only
        Reflection coefficient λ ∈ (0, 1] per round trip, ``y_n = -λ x_{n-1}``
        (1, the default: the article's lossless resonator).

    Returns
    -------
    float, ndarray or high-precision number
        With high-precision numbers, floats are read as decimals (package
        convention).
    """
    check_zeta(zeta)
    if not is_lossless(lam):
        s = fixed_point_s(gamma, zeta, lam=lam)
        P, hp = _hp_params(gamma, zeta, lam)
        z, la = (P(zeta), P(lam)) if hp else (np.asarray(zeta, float), float(lam))
        om = _one_minus_s2(s, gamma, _kappa(z, la), P if hp else None)
        return _as_result(z * s * om / (1 + la))
    check_range("gamma", gamma, 0.0, 1.0)
    if is_mp(gamma, zeta):
        g, z = param_mpf(gamma), param_mpf(zeta)
        return z * (1 - g) * mpmath.sqrt(g) / 2
    if isinstance(gamma, MPFR) or isinstance(zeta, MPFR):   # gmpy2: the context's precision
        g, z = param_mpfr(gamma), param_mpfr(zeta)
        return z * (1 - g) * gmpy2.sqrt(g) / 2
    g = np.asarray(gamma, float)
    return _as_result(np.asarray(zeta, float) * (1 - g) * np.sqrt(g) / 2)


@reads_numbers
def fixed_point_p(gamma, zeta, *, lam=1.0):
    """Mouthpiece pressure at the fixed point, ``p* = γ - s² = βζ s(1-s²) >= 0``
    (0 without losses: the fixed point sits at p = 0, App. B.2).

    Parameters
    ----------
    gamma, zeta, lam
        As for :func:`fixed_point`.

    Returns
    -------
    float, ndarray or high-precision number
    """
    s = fixed_point_s(gamma, zeta, lam=lam)
    P, hp = _hp_params(gamma, zeta, lam)
    k = _kappa(P(zeta), P(lam)) if hp else _kappa(np.asarray(zeta, float), float(lam))
    return _as_result(k * s * _one_minus_s2(s, gamma, k, P if hp else None))


@reads_numbers
def dG_fixed(gamma, zeta, *, lam=1.0):
    """``G'(x*(γ))``: ``λ(ζ(1-3s²) - 2s)/(ζ(1-3s²) + 2s) = -λ(1+F')/(1-F')``.

    λ = 1: ``(-2√γ + (1-3γ)ζ) / (2√γ + (1-3γ)ζ)`` (Eq. 29 of the article).

    Parameters
    ----------
    gamma : float, array_like or high-precision number
        Mouth pressure in [0, 1].
    zeta : float, array_like or high-precision number
        Embouchure parameter in (0, 1).
    lam : float or high-precision number, keyword-only
        Reflection coefficient λ ∈ (0, 1].

    Returns
    -------
    float, ndarray or high-precision number
    """
    check_zeta(zeta)
    if not is_lossless(lam):
        s = fixed_point_s(gamma, zeta, lam=lam)
        P, hp = _hp_params(gamma, zeta, lam)
        z, la = (P(zeta), P(lam)) if hp else (np.asarray(zeta, float), float(lam))
        a = z * (1 - 3 * s * s)
        return _as_result(la * (a - 2 * s) / (a + 2 * s))
    check_range("gamma", gamma, 0.0, 1.0)
    if is_mp(gamma, zeta):
        g, z = param_mpf(gamma), param_mpf(zeta)
        s = mpmath.sqrt(g)
        a = (1 - 3 * g) * z
        return (-2 * s + a) / (2 * s + a)
    g = np.asarray(gamma, float)
    s = np.sqrt(g)
    a = (1 - 3 * g) * np.asarray(zeta, float)
    return _as_result((-2 * s + a) / (2 * s + a))


@reads_numbers
def d2G_fixed(gamma, zeta, *, lam=1.0):
    """``G''(x*(γ)) = 4λ²F''/(1-F')³ = -8λ²ζ(1 + 3s²)/(2s + ζ(1-3s²))³``.

    λ = 1: ``-8ζ(3γ+1) / (2√γ + (1-3γ)ζ)³`` (Eq. 30 of the article).  Note:
    evaluating the printed Eq. (28) at ``p = 0`` gives the opposite sign;
    Eq. (30) is the correct one (checked against finite differences of
    :func:`clarinet_core.G` in the tests).

    Parameters
    ----------
    gamma : float, array_like or high-precision number
        Mouth pressure in (0, 1].
    zeta : float, array_like or high-precision number
        Embouchure parameter in (0, 1).
    lam : float or high-precision number, keyword-only
        Reflection coefficient λ ∈ (0, 1].

    Returns
    -------
    float, ndarray or high-precision number
    """
    check_zeta(zeta)
    if not is_lossless(lam):
        check_range("gamma", gamma, 0.0, 1.0, lo_open=True)
        s = fixed_point_s(gamma, zeta, lam=lam)
        P, hp = _hp_params(gamma, zeta, lam)
        z, la = (P(zeta), P(lam)) if hp else (np.asarray(zeta, float), float(lam))
        return _as_result(-8 * la * la * z * (1 + 3 * s * s)
                          / (2 * s + z * (1 - 3 * s * s)) ** 3)
    check_range("gamma", gamma, 0.0, 1.0, lo_open=True)
    if is_mp(gamma, zeta):
        g, z = param_mpf(gamma), param_mpf(zeta)
        return -8 * z * (3 * g + 1) / (2 * mpmath.sqrt(g) + (1 - 3 * g) * z) ** 3
    if isinstance(gamma, MPFR) or isinstance(zeta, MPFR):   # gmpy2: the context's precision
        g, z = param_mpfr(gamma), param_mpfr(zeta)
        return -8 * z * (3 * g + 1) / (2 * gmpy2.sqrt(g) + (1 - 3 * g) * z) ** 3
    g = np.asarray(gamma, float)
    z = np.asarray(zeta, float)
    return _as_result(-8 * z * (3 * g + 1) / (2 * np.sqrt(g) + (1 - 3 * g) * z) ** 3)


def _ln_abs_dG_s(s, zeta, lam):
    """ln|G'(x*)| as a function of s (float arrays): ln λ - 2 atanh(q) (q <= 1)
    or ln λ - 2 atanh(1/q) (q > 1), ``q = ζ(1 - 3s²)/(2s) = -F'(p*)``: no
    cancellation near G' = -1."""
    s = np.asarray(s, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        q = zeta * (1 - 3 * s * s) / (2 * s)
        out = np.where(q > 1, -2 * np.arctanh(1 / q), -2 * np.arctanh(q))
    return out + math.log(lam)


@reads_numbers
def ln_abs_dG_fixed(gamma, zeta, *, lam=1.0):
    """ln|G'(x*(γ))| (float64), the integrand of Ĩ (Eq. 12 of the article).

    Parameters
    ----------
    gamma : float or array_like
        Mouth pressure in [0, 1].
    zeta : float
        ζ in (0, 1).
    lam : float, keyword-only
        λ in (0, 1].

    Returns
    -------
    float or ndarray
        -inf at the superstable point.
    """
    s = fixed_point_s(gamma, zeta, lam=lam)
    return _as_result(_ln_abs_dG_s(s, np.asarray(zeta, float), float(lam)))


# --------------------------------------------------------------------------
# thresholds
# --------------------------------------------------------------------------
@reads_numbers
def sqrt_gamma_st(zeta, *, lam=1.0):
    """s_st = (β + √(β² + 3ζ²))/(3ζ): the s where ``F'(p*) = β``, i.e. G'(x*) = -1.

    λ = 1: 1/√3.

    Parameters
    ----------
    zeta : float or high-precision number
        ζ in (0, 1).
    lam : float or high-precision number, keyword-only
        λ in ((1-ζ)/(1+ζ), 1].

    Returns
    -------
    float or high-precision number
    """
    check_loss(zeta, lam)
    P, hp = _hp_params(zeta, lam)
    if hp:
        z, b = P(zeta), beta(P(lam))
        return (b + sqrt_of(z)(b * b + 3 * z * z)) / (3 * z)
    z, b = float(zeta), float(beta(float(lam)))
    return (b + math.sqrt(b * b + 3 * z * z)) / (3 * z)


@reads_numbers
def gamma_st(zeta=0.5, *, lam=1.0):
    """Static oscillation threshold γ_st(ζ, λ), where ``G'(x*) = -1`` (§2.2).

    λ = 1: the root of ``-2√γ + (1-3γ)ζ = -(2√γ + (1-3γ)ζ)`` in Eq. (29) of
    the article, ``γ_st = 1/3`` for every ζ.  λ < 1: ``F'(p*) = β`` ⇔
    ``3ζs² - 2βs - ζ = 0``, so ``s_st = (β + √(β² + 3ζ²))/(3ζ)`` and
    ``γ_st = s_st² + βζ s_st(1 - s_st²)``.  Computations of the package call
    this function rather than using the constant 1/3.

    Parameters
    ----------
    zeta : float or high-precision number
        Embouchure parameter in (0, 1).
    lam : float or high-precision number, keyword-only
        Reflection coefficient λ ∈ ((1-ζ)/(1+ζ), 1] per round trip,
        ``y_n = -λ x_{n-1}`` (1, the default: the article's lossless resonator).

    Returns
    -------
    float or high-precision number (mpmath for mpmath input)

    Raises
    ------
    ValueError
        Naming ``lam`` for λ outside (0, 1], or when γ_st(ζ, λ) >= 1 (the
        threshold outside the supported range γ < 1).
    """
    check_zeta(zeta)
    if not is_lossless(lam):
        s = sqrt_gamma_st(zeta, lam=lam)
        P, hp = _hp_params(zeta, lam)
        if hp:
            return _h(s, _kappa(P(zeta), P(lam)))
        return _h(s, float(_kappa(float(zeta), float(lam))))
    if is_mp(zeta):
        return mpmath.mpf(1) / 3
    return GAMMA_ST


@reads_numbers
def gamma_st_small_loss(zeta, lam):
    """First-order small-loss expansion γ_st ≈ 1/3 + 2β(ζ + 1/ζ)/(3√3).

    From ``s_st = 1/√3 + β/(3ζ) + O(β²)`` in :func:`gamma_st`.

    Parameters
    ----------
    zeta : float
        ζ in (0, 1).
    lam : float
        λ in (0, 1].

    Returns
    -------
    float
    """
    check_zeta(zeta)
    check_lam(lam)
    b = float(beta(float(lam)))
    return 1 / 3 + 2 * b * (zeta + 1 / zeta) / (3 * math.sqrt(3))


@reads_numbers
def gamma_ss(zeta, *, lam=1.0):
    """Superstable point γ_ss(ζ, λ), where ``G'(x*(γ_ss)) = 0`` (§4.1).

    From Eq. (29) of the article, ``2√γ = (1-3γ)ζ``, whose positive root in
    ``s = √γ`` is ``s_ss = ζ/(1 + √(1+3ζ²))``
    (:func:`clarinet_core.model.raman.sqrt_gamma_ss`, the fold of G for every λ).
    With losses the fixed point reaches that Δ at ``γ_ss = h(s_ss)``.

    Parameters
    ----------
    zeta : float, array_like or high-precision number
        Embouchure parameter in (0, 1).
    lam : float or high-precision number, keyword-only
        Reflection coefficient λ ∈ (0, 1].

    Returns
    -------
    float, ndarray or high-precision number
    """
    check_zeta(zeta)
    if is_lossless(lam):
        s = sqrt_gamma_ss(zeta)
        return s * s
    P, hp = _hp_params(zeta, lam)
    if hp:
        s = sqrt_gamma_ss(P(zeta))
        return _h(s, _kappa(P(zeta), P(lam)))
    if np.ndim(zeta) == 0:
        z = float(zeta)
        return float(_h(float(sqrt_gamma_ss(z)), float(_kappa(z, float(lam)))))
    z = np.asarray(zeta, float)
    return _h(np.asarray(sqrt_gamma_ss(z), float), _kappa(z, float(lam)))


def _c2(lam):
    """c = (1-λ²)/(1+λ²): u/p of the open state of the beating two-state cycle."""
    return (1 - lam * lam) / (1 + lam * lam)


@reads_numbers
def gamma_extinction(zeta, *, lam):
    """Extinction threshold γ_ext(ζ, λ) of the beating two-state regime.

    In the beating regime the cycle alternates an open state A and a closed
    state B (u_B = 0).  ``u_B = x_B + λx_A = 0`` gives ``p_A = (1+λ²)x_A``,
    ``u_A = (1-λ²)x_A``, hence ``f(Δ_A) = c(γ - Δ_A)``,
    ``c = (1-λ²)/(1+λ²)``: ``γ = g(Δ) = Δ + f(Δ)/c``.  The cycle exists up to
    the maximum of g (a saddle-node), where ``f'(Δ) = -c``:
    ``s_m = (c + √(c² + 3ζ²))/(3ζ)``, ``γ_ext = s_m² + ζ s_m(1 - s_m²)/c``.
    Exists (γ_ext > 1) iff c < ζ; infinite for λ = 1.

    Parameters
    ----------
    zeta : float
        ζ in (0, 1).
    lam : float, keyword-only
        λ in (0, 1].

    Returns
    -------
    float (math.inf for λ = 1)

    Raises
    ------
    ValueError
        Naming ``lam`` when there is no beating regime (c >= ζ).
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


@reads_numbers
def gamma_beating(zeta, *, lam):
    """γ at which the two-state regime starts to beat (closed reed in one state).

    At the onset of beating the closed state has Δ_B = 1 and u_B = 0, so the
    beating-cycle relation of :func:`gamma_extinction` holds together with
    ``γ + 2λx_A = 1``, ``x_A = (γ - Δ_A)/(1+λ²)``; solved by Brent's method.
    λ = 1 gives 1/2 (the article's static diagram).

    Parameters
    ----------
    zeta : float
        ζ in (0, 1).
    lam : float, keyword-only
        λ in ((1-ζ)/(1+ζ), 1].

    Returns
    -------
    float
    """
    check_loss(zeta, lam)
    z, la = float(zeta), float(lam)
    if la == 1:
        return 0.5
    c = _c2(la)

    def f(d):
        return z * (1 - d) * math.sqrt(max(d, 0.0))

    def eq(g):
        d = g - (1 - g) * (1 + la * la) / (2 * la)
        return c * (g - d) - f(d)
    lo = (1 + la * la) / (1 + la) ** 2          # Δ_A = 0: eq > 0
    grid = lo + (1 - lo) * np.linspace(0, 1, 2001)[1:-1]
    vals = np.array([eq(v) for v in grid])
    k = int(np.nonzero(vals < 0)[0][0])          # first sign change
    a = lo if k == 0 else grid[k - 1]
    return optimize.brentq(eq, a, grid[k], xtol=1e-15)


@reads_numbers
def static_growth_iterations(w0, level, gamma, zeta, *, lam=1.0):
    """Iterations for :math:`|x_n - x*|` to grow from ``w0`` to ``level`` at constant γ.

    Eq. (7) of the article, ``|w_n| = |w_0| |G'(x*)|^n``, solved for n:
    ``n = ln(level/|w_0|) / ln|G'(x*(γ))|`` (γ > γ_st, so that :math:`|G'|` > 1).

    Parameters
    ----------
    w0, level : float
        Initial and final distances to the fixed point, 0 < :math:`|w0|` < level.
    gamma : float
        Constant mouth pressure in (γ_st, 1].
    zeta : float
        Embouchure parameter in (0, 1).
    lam : float, keyword-only
        Reflection coefficient λ in (0, 1].

    Returns
    -------
    float
    """
    check_zeta(zeta)
    check_loss(zeta, lam)
    check_range("gamma", gamma, gamma_st(zeta, lam=lam), 1.0, lo_open=True)
    check_positive("level", level)
    lw = log_abs("w0", w0)
    if lw >= math.log(float(level)):
        raise ValueError(f"|w0| = {math.exp(lw):g} is outside the valid range "
                         f"(0, level = {float(level):g})")
    lg = math.log(abs(float(dG_fixed(gamma, zeta, lam=lam))))
    if lg == 0:
        raise ValueError(f"gamma = {gamma!r} is too close to the threshold γ_st for "
                         "float64: |G'(x*)| rounds to 1 (no growth can be counted)")
    return (math.log(float(level)) - lw) / lg


@reads_numbers
def static_transient_envelope(w0, gamma, zeta, n, *, lam=1.0):
    """Exponential envelope ``x* ± |w_0| |G'(x*)|^n`` at constant γ (Eq. 7 of the article).

    Parameters
    ----------
    w0 : float
        Initial distance to the fixed point.
    gamma, zeta : float
        Constant mouth pressure in [0, 1], embouchure parameter in (0, 1).
    n : array_like
        Iteration numbers.
    lam : float, keyword-only
        Reflection coefficient λ in (0, 1].

    Returns
    -------
    (lower, upper) : ndarrays over ``n``
    """
    xs = float(fixed_point(gamma, zeta, lam=lam))
    lw = log_abs("w0", w0)
    check_array("n", n)
    amp = np.exp(lw + np.asarray(n, float) * math.log(abs(float(dG_fixed(gamma, zeta, lam=lam)))))
    return xs - amp, xs + amp


@reads_numbers
def two_state_amplitude(gamma, zeta=0.5):
    """Closed-form two-state oscillation of the lossless model (static regime).

    The square-wave regime alternates ``p = ±P`` with the same flow
    ``u = F(P) = F(-P)``; solving gives ``P² = (1-γ)(3γ-1)`` for
    ``1/3 <= γ <= 1/2`` and ``P = γ`` (reed beating) for ``1/2 <= γ <= 1``.
    In the ``x`` variable the two states are ``x± = (u ± P)/2``: this
    function returns the half peak-to-peak amplitude ``P/2`` of ``x``
    (0 below γ_st).  It does not depend on ζ.  With losses the two-state
    regime has no such closed form: :func:`static_bifurcation` with ``lam``
    computes it.

    Parameters
    ----------
    gamma : float or array_like, in [0, 1]
    zeta : float, in (0, 1)

    Returns
    -------
    float or ndarray
    """
    check_zeta(zeta)
    g = _gamma_arr(gamma)
    P = np.where(g <= gamma_st(zeta), 0.0,
                 np.where(g <= 0.5, np.sqrt(np.clip((1 - g) * (3 * g - 1), 0, None)), g))
    return _as_result(P / 2)


@reads_numbers
def two_state_x(gamma, zeta):
    """The two values ``x± = (u ± P)/2`` of the static two-state regime (lossless).

    Returns
    -------
    (x_minus, x_plus) : tuple of float or ndarray
        Equal to ``x*`` below γ_st.
    """
    check_zeta(zeta)
    g = _gamma_arr(gamma)
    half = np.asarray(two_state_amplitude(g, zeta))
    u = np.asarray(F(2 * half, g, zeta))
    return _as_result(u / 2 - half), _as_result(u / 2 + half)


@reads_numbers
def static_bifurcation(gamma, zeta, n_transient=2000, n_keep=16, x0=None, *,
                       lam=1.0, continuation=False):
    """Attractor of the map at constant γ, computed by iterating ``G`` itself.

    For each γ the map is iterated ``n_transient`` times and the next
    ``n_keep`` iterates are returned: one distinct value below γ_st, two in
    the two-state regime, more if the regime period-doubles.

    Parameters
    ----------
    gamma : array_like
        Values of γ in [0, 1] (in [0, 10] with ``continuation``).
    zeta : float
        Embouchure parameter in (0, 1).
    n_transient, n_keep : int
        Iterations discarded, iterations kept.
    x0 : float, optional
        Starting point (default: the fixed point plus 1e-3, so that an
        unstable fixed point is left).
    lam : float, keyword-only
        Reflection coefficient λ in (0, 1].
    continuation : bool, keyword-only
        False: every γ starts afresh from ``x0`` (vectorised).  True: the γ
        values are swept in the given order and each run starts from the last
        state of the previous one, perturbed by 1e-3, so that a rising sweep
        follows the two-state branch into the bistable region above γ = 1 up
        to its extinction (the lossy diagram).

    Returns
    -------
    ndarray, shape (len(gamma), n_keep)
    """
    check_zeta(zeta)
    check_lam(lam)
    check_n_iter(n_transient, "n_transient")
    check_n_iter(n_keep, "n_keep")
    if x0 is not None:
        check_range("x0", x0, -10.0, 10.0)
    if continuation:
        g = np.atleast_1d(np.asarray(gamma, float))
        check_range("gamma", g, 0.0, 10.0)
        z, la = float(zeta), float(lam)
        x = (float(fixed_point(min(g[0], 1.0), z, lam=la)) + 1e-3 if x0 is None
             else float(x0))
        # the sweep is sequential (each γ starts where the previous one ended):
        # the float64 map compiled, the same numbers bit for bit as the Python
        # scalar map with λ = 1 given as None (NaN there)
        return _map_jit._continuation(g.ravel(), z, math.nan if la == 1 else la, x,
                                      int(n_transient), int(n_keep))
    g = np.atleast_1d(_gamma_arr(gamma))
    x = ((np.asarray(fixed_point(g, zeta, lam=lam)) + 1e-3) if x0 is None
         else np.full_like(g, x0))
    # the inputs are checked once above: the steps call G's float64 kernel
    # itself (the public G would check them again at every step)
    x, g = np.broadcast_arrays(np.asarray(x, float), np.asarray(g, float))
    z, la = float(zeta), (None if is_lossless(lam) else float(lam))
    for _ in range(n_transient):
        x = _G_array(x, g, z, la)[0]
    out = np.empty((g.size, n_keep))
    for k in range(n_keep):
        x = _G_array(x, g, z, la)[0]
        out[:, k] = x
    return out
