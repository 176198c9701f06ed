"""Simulation of the map with time-varying γ (Eqs. dynsys_ppAR, Gamma_prof).

``x_n = G(x_{n-1}, γ_n)`` for n = 1..N, at float64 or at any number of
decimal digits (the article's precisions a = 1e-12, 1e-45, 1e-200), and
vectorised float64 ensembles of noisy runs.
"""
from __future__ import annotations

import gmpy2
import mpmath
import numpy as np

from ._numeric import (MATH_OPS, check_digits, check_n_iter, check_positive,
                       check_range, check_sigma, check_zeta, digits_to_bits,
                       gmpy2_ops, param_mpfr, to_mpf)
from .model import _G_array, _G_scalar
from .profiles import ramp_profile, uniform_noise

__all__ = ["simulate", "simulate_ensemble", "iterate_constant"]

#: extra binary digits carried inside the high-precision loop
GUARD_BITS = 16


def _check_common(zeta, eps, gamma0, x0, n_iter, gamma_M, sigma):
    check_zeta(zeta)
    check_positive("eps", eps)
    check_range("gamma0", gamma0, 0.0, 1.0)
    check_range("x0", x0, -10.0, 10.0)
    check_n_iter(n_iter)
    check_sigma(sigma)
    if gamma_M is not None:
        check_range("gamma_M", gamma_M, float(gamma0), 1.0)


def simulate(zeta, eps, gamma0, x0, n_iter, gamma_M=None, sigma=0.0,
             digits=None, seed=None, noise_on="gamma"):
    """Iterate ``x_n = G(x_{n-1}, γ_n)`` along a (possibly interrupted) ramp.

    Parameters
    ----------
    zeta : float
        Embouchure parameter ζ in (0, 1).
    eps : float
        Ramp rate ε > 0.
    gamma0 : float
        Initial mouth pressure γ_0 in [0, 1].
    x0 : float or mpmath.mpf
        Initial outgoing wave x_0.
    n_iter : int
        Number of iterations N >= 1.
    gamma_M : float, optional
        Plateau of the interrupted ramp (Eq. Gamma_prof).
    sigma : float
        Standard deviation of the uniform noise added to every γ_n (§5.3);
        with ``noise_on="x"`` it is added to every x_n instead (the model of
        limited precision of Bergeot et al. 2013b).
    digits : int, optional
        Decimal digits of the computation (>= 5).  ``None`` means float64.
        The article's precision ``a = 10**-digits``.
    seed : int, optional
        Seed of the noise.
    noise_on : {"gamma", "x"}

    Returns
    -------
    gamma : ndarray (N+1,)
        Nominal profile γ_n (without noise), float64.  With ``digits`` the
        values are mpmath numbers (object array) at that precision.
    x : ndarray (N+1,)
        Iterates x_0..x_N: float64, or an object array of ``mpmath.mpf``
        when ``digits`` is given.
    """
    _check_common(zeta, eps, gamma0, x0, n_iter, gamma_M, sigma)
    digits = check_digits(digits)
    if noise_on not in ("gamma", "x"):
        raise ValueError(f"noise_on = {noise_on!r} must be 'gamma' or 'x'")
    g_nom = ramp_profile(eps, gamma0, n_iter, gamma_M)
    xi = uniform_noise(sigma, n_iter + 1, seed) if sigma > 0 else None
    if digits is None:
        ops = MATH_OPS
        z = float(zeta)
        x = np.empty(n_iter + 1)
        x[0] = xn = float(x0)
        for n in range(1, n_iter + 1):
            gn = float(g_nom[n])
            if xi is not None and noise_on == "gamma":
                gn += float(xi[n])
            xn = _G_scalar(xn, gn, z, ops)[0]
            if xi is not None and noise_on == "x":
                xn += float(xi[n])
            x[n] = xn
        return g_nom, x
    bits = digits_to_bits(digits)
    with gmpy2.context(gmpy2.get_context(), precision=bits + GUARD_BITS):
        ops = gmpy2_ops()
        z, g0, e = param_mpfr(zeta), param_mpfr(gamma0), param_mpfr(eps)
        gM = None
        if gamma_M is not None:
            gM = param_mpfr(gamma_M)
        xn = param_mpfr(x0)
        xs = [xn]
        gs = [g0]
        for n in range(1, n_iter + 1):
            gn = g0 + n * e
            if gM is not None and gn > gM:
                gn = gM
            gs.append(gn)
            ga = gn
            if xi is not None and noise_on == "gamma":
                ga = gn + float(xi[n])
            xn = _G_scalar(xn, ga, z, ops)[0]
            if xi is not None and noise_on == "x":
                xn = xn + float(xi[n])
            # round to the working precision: the article's precision a
            xn = gmpy2.mpfr(xn, bits)
            xs.append(xn)
    with mpmath.workdps(digits):
        x_mp = np.array([to_mpf(v) for v in xs], dtype=object)
        g_mp = np.array([to_mpf(v) for v in gs], dtype=object)
    return g_mp, x_mp


def simulate_ensemble(zeta, eps, gamma0, x0, n_iter, n_runs, gamma_M=None,
                      sigma=0.0, seed=None, noise_on="gamma", progress=False):
    """Many noisy float64 runs at once, vectorised over the runs.

    Parameters
    ----------
    zeta, eps, gamma0, x0, n_iter, gamma_M, sigma, noise_on :
        As in :func:`simulate`.
    n_runs : int
        Number of independent runs (noise samples).
    seed : int, optional
        Seed of the whole ensemble.
    progress : bool
        Show a tqdm progress bar over the iterations.

    Returns
    -------
    gamma : ndarray (N+1,)
        Nominal profile.
    x : ndarray (n_runs, N+1)
        Iterates of every run.
    """
    _check_common(zeta, eps, gamma0, x0, n_iter, gamma_M, sigma)
    check_n_iter(n_runs)
    g_nom = ramp_profile(eps, gamma0, n_iter, gamma_M)
    rng = np.random.default_rng(seed)
    half = np.sqrt(3.0) * float(sigma)
    x = np.empty((n_runs, n_iter + 1))
    x[:, 0] = x0
    xn = np.full(n_runs, float(x0))
    steps = range(1, n_iter + 1)
    if progress:
        from tqdm.auto import tqdm
        steps = tqdm(steps, desc="ensemble", leave=False)
    for n in steps:
        xi = rng.uniform(-half, half, n_runs) if sigma > 0 else 0.0
        if noise_on == "gamma":
            xn = _G_array(xn, g_nom[n] + xi, zeta)[0]
        else:
            xn = _G_array(xn, g_nom[n], zeta)[0] + xi
        x[:, n] = xn
    return g_nom, x


def iterate_constant(x0, gamma, zeta, n_iter):
    """Iterates of the map at constant γ (static regime, Fig. ExTrasCI1ArtRec1).

    Parameters
    ----------
    x0 : float or array_like
        Initial value(s); arrays are iterated in parallel.
    gamma : float
        Constant mouth pressure.
    zeta : float
        Embouchure parameter.
    n_iter : int
        Number of iterations.

    Returns
    -------
    ndarray, shape (n_iter + 1,) + shape(x0)
    """
    check_zeta(zeta)
    check_n_iter(n_iter)
    check_range("gamma", gamma, 0.0, 1.0)
    x = np.asarray(x0, float)
    out = np.empty((n_iter + 1,) + x.shape)
    out[0] = x
    for n in range(1, n_iter + 1):
        x = _G_array(x, gamma, zeta)[0]
        out[n] = x
    return out
