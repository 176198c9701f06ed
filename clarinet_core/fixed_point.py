"""Fixed point, local stability and static bifurcation diagram (§2.2–2.3, App. B.2).

At constant γ the fixed point ``x* = G(x*)`` (Eq. fixed_point_G_def) sits at
``p = 0``, so ``x* = F(0)/2 = ζ(1-γ)sqrt(γ)/2`` (Eq. phi0).  Its stability is
set by ``G'(x*)`` (Eq. eqRec:GppF): ``|G'| < 1`` below the static threshold
``γ_st = 1/3`` and ``G' < -1`` above it.  ``G'(x*) = 0`` at the superstable
point ``γ_ss(ζ)`` (defined with ``G`` in :mod:`clarinet_core.model`, where it
is also the fold of the map; re-exported here).
"""
from __future__ import annotations

import math

import gmpy2
import mpmath
import numpy as np

from ._numeric import (MPFR, as_result as _as_result, check_array, check_n_iter,
                       check_positive, check_range, check_zeta, is_mp, log_abs,
                       param_mpf, param_mpfr, lossy_reed)
from .model import F, G, gamma_ss   # gamma_ss(zeta, *, lam=1.0), re-exported

__all__ = ["GAMMA_ST", "gamma_st", "gamma_ss", "fixed_point", "dG_fixed",
           "d2G_fixed", "static_growth_iterations", "static_transient_envelope", "two_state_amplitude", "two_state_x",
           "static_bifurcation"]

#: Static oscillation threshold of the lossless model, γ_st = 1/3 (§2.2).
GAMMA_ST = 1.0 / 3.0


def _gamma_arr(gamma, lo=0.0, hi=1.0):
    check_range("gamma", gamma, lo, hi)
    return np.asarray(gamma, dtype=float)


def gamma_st(zeta=0.5, *, lam=1.0):
    """Static oscillation threshold γ_st; 1/3 without losses, independent of ζ (§2.2).

    It is the root of ``G'(x*(γ)) = -1`` in Eq. (eqRec:GppF):
    ``-2sqrt(γ) + (1-3γ)ζ = -(2sqrt(γ) + (1-3γ)ζ)``  ⇔  ``γ = 1/3``.
    Computations of the package call this function rather than using the
    constant, so that a lossy model (λ < 1) changes it in one place.

    Parameters
    ----------
    zeta : float or mpmath.mpf
        Embouchure parameter in (0, 1).
    lam : float, keyword-only
        Reflection coefficient λ ∈ (0, 1] per round trip, ``y_n = -λ x_{n-1}``
        (1, the default: the article's lossless resonator).  λ ≠ 1 delegates to
        :func:`clarinet_core.losses.gamma_st` (the closed form of Eq. L3); see chapter "losses".

    Returns
    -------
    float or mpmath.mpf

    Raises
    ------
    ValueError
        Naming ``lam`` for λ outside (0, 1], or when γ_st(ζ, λ) >= 1 (the
        threshold outside the supported range γ < 1).
    """
    check_zeta(zeta)
    reed = lossy_reed(zeta, lam, "gamma_st")
    if reed is not None:
        return reed.losses.gamma_st(zeta, lam=lam)
    if is_mp(zeta):
        return mpmath.mpf(1) / 3
    return GAMMA_ST


def fixed_point(gamma, zeta, *, lam=1.0):
    """Fixed point ``x*(γ) = ζ(1-γ)sqrt(γ)/2`` (Eqs. fixed_point_G_def, phi0).

    Parameters
    ----------
    gamma : float, array_like or mpmath.mpf
        Mouth pressure, in [0, 1] (above 1 the reed is closed at rest).
    zeta : float, array_like or mpmath.mpf
        Embouchure parameter in (0, 1).
    lam : float, keyword-only
        Reflection coefficient λ ∈ (0, 1] per round trip, ``y_n = -λ x_{n-1}``
        (1, the default: the article's lossless resonator).  λ ≠ 1 delegates to
        :func:`clarinet_core.losses.fixed_point` (Eq. L1: with losses the fixed point leaves p = 0); see chapter "losses".

    Returns
    -------
    float, ndarray or mpmath.mpf
        With mpmath numbers, floats are read as decimals (package convention).
    """
    check_zeta(zeta)
    reed = lossy_reed(zeta, lam, "fixed_point")
    if reed is not None:
        return reed.losses.fixed_point(gamma, zeta, lam=lam)
    check_range("gamma", gamma, 0.0, 1.0)
    if is_mp(gamma, zeta):
        g, z = param_mpf(gamma), param_mpf(zeta)
        return z * (1 - g) * mpmath.sqrt(g) / 2
    if isinstance(gamma, MPFR) or isinstance(zeta, MPFR):   # gmpy2: the context's precision
        g, z = param_mpfr(gamma), param_mpfr(zeta)
        return z * (1 - g) * gmpy2.sqrt(g) / 2
    g = np.asarray(gamma, float)
    return _as_result(np.asarray(zeta, float) * (1 - g) * np.sqrt(g) / 2)


def dG_fixed(gamma, zeta, *, lam=1.0):
    """``G'(x*(γ))`` (Eq. eqRec:GppF): ``(-2√γ + (1-3γ)ζ) / (2√γ + (1-3γ)ζ)``.

    Parameters
    ----------
    gamma : float, array_like or mpmath.mpf
        Mouth pressure in [0, 1].
    zeta : float, array_like or mpmath.mpf
        Embouchure parameter in (0, 1).
    lam : float, keyword-only
        Reflection coefficient λ ∈ (0, 1] per round trip, ``y_n = -λ x_{n-1}``
        (1, the default: the article's lossless resonator).  λ ≠ 1 delegates to
        :func:`clarinet_core.losses.dG_fixed` (Eq. L2); see chapter "losses".

    Returns
    -------
    float, ndarray or mpmath.mpf
    """
    check_zeta(zeta)
    reed = lossy_reed(zeta, lam, "dG_fixed")
    if reed is not None:
        return reed.losses.dG_fixed(gamma, zeta, lam=lam)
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


def d2G_fixed(gamma, zeta, *, lam=1.0):
    """``G''(x*(γ)) = -8ζ(3γ+1) / (2√γ + (1-3γ)ζ)³`` (Eq. 18).

    Note: evaluating the printed Eq. (16) at ``p = 0`` gives the opposite
    sign; Eq. (18) is the correct one (checked against finite differences of
    :func:`clarinet_core.G` in the tests).

    Parameters
    ----------
    gamma : float, array_like or mpmath.mpf
        Mouth pressure in (0, 1].
    zeta : float, array_like or mpmath.mpf
        Embouchure parameter in (0, 1).
    lam : float, keyword-only
        Reflection coefficient λ ∈ (0, 1] per round trip, ``y_n = -λ x_{n-1}``
        (1, the default: the article's lossless resonator).  λ ≠ 1 delegates to
        :func:`clarinet_core.losses.d2G_fixed` (Eq. L2b); see chapter "losses".
    """
    check_zeta(zeta)
    reed = lossy_reed(zeta, lam, "d2G_fixed")
    if reed is not None:
        return reed.losses.d2G_fixed(gamma, zeta, lam=lam)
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


def static_growth_iterations(w0, level, gamma, zeta):
    """Iterations for |x_n - x*| to grow from ``w0`` to ``level`` at constant γ.

    Eq. (sol_stat), ``|w_n| = |w_0| |G'(x*)|^n``, solved for n:
    ``n = ln(level/|w_0|) / ln|G'(x*(γ))|`` (γ > γ_st, so that |G'| > 1).

    Parameters
    ----------
    w0, level : float
        Initial and final distances to the fixed point, 0 < |w0| < level.
    gamma : float
        Constant mouth pressure in (γ_st, 1].
    zeta : float
        Embouchure parameter in (0, 1).

    Returns
    -------
    float
    """
    check_zeta(zeta)
    check_range("gamma", gamma, gamma_st(zeta), 1.0, lo_open=True)
    check_positive("level", level)
    lw = log_abs("w0", w0)
    if lw >= math.log(float(level)):
        raise ValueError(f"|w0| = {math.exp(lw):g} is outside the valid range "
                         f"(0, level = {float(level):g})")
    return (math.log(float(level)) - lw) / math.log(abs(float(dG_fixed(gamma, zeta))))


def static_transient_envelope(w0, gamma, zeta, n):
    """Exponential envelope ``x* ± |w_0| |G'(x*)|^n`` at constant γ (Eq. sol_stat).

    Parameters
    ----------
    w0 : float
        Initial distance to the fixed point.
    gamma, zeta : float
        Constant mouth pressure in [0, 1], embouchure parameter in (0, 1).
    n : array_like
        Iteration numbers.

    Returns
    -------
    (lower, upper) : ndarrays over ``n``
    """
    xs = float(fixed_point(gamma, zeta))
    lw = log_abs("w0", w0)
    check_array("n", n)
    amp = np.exp(lw + np.asarray(n, float) * math.log(abs(float(dG_fixed(gamma, zeta)))))
    return xs - amp, xs + amp


def two_state_amplitude(gamma, zeta=0.5):
    """Closed-form two-state oscillation of the lossless model (static regime).

    The square-wave regime alternates ``p = ±P`` with the same flow
    ``u = F(P) = F(-P)``; solving gives ``P² = (1-γ)(3γ-1)`` for
    ``1/3 <= γ <= 1/2`` and ``P = γ`` (reed beating) for ``1/2 <= γ <= 1``.
    In the ``x`` variable the two states are ``x± = (u ± P)/2``: this
    function returns the half peak-to-peak amplitude ``P/2`` of ``x``
    (0 below γ_st).  It does not depend on ζ.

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


def two_state_x(gamma, zeta):
    """The two values ``x± = (u ± P)/2`` of the static two-state regime.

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


def static_bifurcation(gamma, zeta, n_transient=2000, n_keep=16, x0=None):
    """Attractor of the map at constant γ, computed by iterating ``G`` itself.

    For each γ the map is iterated ``n_transient`` times from ``x0`` (default:
    the fixed point plus 1e-3, so that an unstable fixed point is left), and
    the next ``n_keep`` iterates are returned: one distinct value below
    γ_st, two in the two-state regime, more if the regime period-doubles.

    Parameters
    ----------
    gamma : array_like
        Values of γ in [0, 1].
    zeta : float
        Embouchure parameter in (0, 1).
    n_transient, n_keep : int
        Iterations discarded, iterations kept.
    x0 : float, optional
        Starting point.

    Returns
    -------
    ndarray, shape (len(gamma), n_keep)
    """
    check_zeta(zeta)
    check_n_iter(n_transient, "n_transient")
    check_n_iter(n_keep, "n_keep")
    if x0 is not None:
        check_range("x0", x0, -10.0, 10.0)
    g = np.atleast_1d(_gamma_arr(gamma))
    x = (np.asarray(fixed_point(g, zeta)) + 1e-3) if x0 is None else np.full_like(g, x0)
    for _ in range(n_transient):
        x = G(x, g, zeta)
    out = np.empty((g.size, n_keep))
    for k in range(n_keep):
        x = G(x, g, zeta)
        out[:, k] = x
    return out
