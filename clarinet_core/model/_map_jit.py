"""Compiled float64 map G of the Raman model (:mod:`clarinet_core.model.raman`)
and the continuation sweep of the static diagram.

Why: a sweep of γ with continuation (each γ starts from the last state of the
previous one) is sequential, so it cannot be vectorised over γ; run through
the Python scalar map it costs one interpreted call of ``raman._G_scalar``
per step (the losses chapter's sweep, 120 γ × 604 steps, is some 72 000
calls).  Here the same steps run as one compiled loop.

What: :func:`_G` is the float64 path of ``raman._G_scalar`` ported operation
for operation (the same helpers, the same order of the floating-point
operations, the same comparisons, the same Newton loops and their limits), so
that it returns the same x_n bit for bit: numba compiles without fast-math,
with IEEE semantics for NaN comparisons, ``math.sqrt`` is the correctly
rounded square root, and the cube root is the C library's ``cbrt``, the one
Python's ``math.cbrt`` calls.  λ = 1 given to the Python map as ``None`` is
NaN here (and then goes through the same operations: ``_incoming`` returns
``-x``, ``_e_lossy`` returns ``e`` unchanged).  :func:`_continuation` is the
loop of ``static_bifurcation(..., continuation=True)``.  Compiled with numba
(``cache=True``: the machine code is kept next to this file, or in numba's
user cache directory when that is read-only), single-threaded.  The Python
``_G_scalar`` stays the map of mpmath and gmpy2 numbers.
"""
from __future__ import annotations

import math

import numba
import numpy as np
from numba import types

from clarinet_core.model.raman import _SPLIT, _TINY_E, _bits, _half_tol

# an implementation module of clarinet_core.theory.fixed_point: no public names
__all__: list[str] = []

#: the C library's cube root, the function behind Python's ``math.cbrt``
#: (numba's own ``np.cbrt`` is a power 1/3, which may round differently)
_cbrt = types.ExternalFunction("cbrt", types.float64(types.float64))

#: working precision of float64 (``raman._bits`` of a float)
_BITS = _bits(0.0)
#: relative Newton step after which the solvers stop (``raman._half_tol``)
_HT = _half_tol(_BITS)
#: iteration limit of the solvers (``4 * _bits(e) + 50`` in raman)
_MAX_STEPS = 4 * _BITS + 50


@numba.njit(cache=True, nogil=True)
def _lossless(lam):
    """λ = 1 as the Python map sees it: ``lam is None or lam == 1``.

    Parameters
    ----------
    lam : float
        λ, or NaN for the Python ``None``.

    Returns
    -------
    bool
    """
    return lam != lam or lam == 1.0


@numba.njit(cache=True, nogil=True)
def _incoming(x, lam):
    """``raman._incoming``: y_n = -λ x_{n-1}.

    Parameters
    ----------
    x : float
        Previous outgoing wave.
    lam : float
        λ, NaN for λ = 1 given as ``None``.

    Returns
    -------
    float
    """
    return -x if _lossless(lam) else -lam * x


@numba.njit(cache=True, nogil=True)
def _prod_err(a, b):
    """``raman._prod_err``: the rounding error of the product a·b (Dekker).

    Parameters
    ----------
    a, b : float

    Returns
    -------
    float
        ``a·b - fl(a·b)``.
    """
    p = a * b
    ca, cb = _SPLIT * a, _SPLIT * b
    ah, bh = ca - (ca - a), cb - (cb - b)
    al, bl = a - ah, b - bh
    return ((ah * bh - p) + ah * bl + al * bh) + al * bl


@numba.njit(cache=True, nogil=True)
def _e_lossy(x, gamma, c, lam):
    """``raman._e_lossy``: e = γ - c, recomputed with the exact product λx
    where it is tiny (only when λ was given, i.e. not NaN).

    Parameters
    ----------
    x, gamma, c : float
        Previous outgoing wave, γ, c = 2 y_n.
    lam : float
        λ, NaN for ``None``.

    Returns
    -------
    float
    """
    e = gamma - c
    if lam != lam or not abs(e) <= _TINY_E * abs(c) or not abs(x) < 1e290:
        return e
    return e - 2 * _prod_err(-lam, x)


@numba.njit(cache=True, nogil=True)
def _one_minus_e(c, gamma):
    """``raman._one_minus_e``: 1 - e = c - (γ - 1), exact when small.

    Parameters
    ----------
    c, gamma : float

    Returns
    -------
    float
    """
    return c - (gamma - 1) if gamma >= 0.5 else (c + 1) - gamma


@numba.njit(cache=True, nogil=True)
def _newton_done(step, X, half_tol):
    """``raman._newton_done``.

    Parameters
    ----------
    step, X, half_tol : float

    Returns
    -------
    bool
    """
    return abs(step) <= half_tol * abs(X)


@numba.njit(cache=True, nogil=True)
def _solve_open(e, zeta):
    """``raman._solve_open`` (no start given): root X in [0, 1] of
    X² + ζX(1 - X²) = e.

    Parameters
    ----------
    e, zeta : float

    Returns
    -------
    float
    """
    one = 1 + 0 * e
    if e <= 0:
        return 0 * e
    if e >= 1:
        return one
    lo, hi = 0 * e, one
    X = 2 * e / (zeta + math.sqrt(zeta * zeta + 4 * e))
    ht = _HT
    for _ in range(_MAX_STEPS):
        X2 = X * X
        f = X2 + zeta * X * (1 - X2) - e
        if f == 0:
            return X
        if f < 0:
            lo = X
        else:
            hi = X
        df = 2 * X + zeta * (1 - 3 * X2)
        Xn = X - f / df
        newton = lo < Xn < hi
        if not newton:
            Xn = (lo + hi) / 2
        if (newton and _newton_done(Xn - X, Xn, ht)) or not lo < Xn < hi \
                or hi - lo <= 4 * ht * ht * hi:
            return Xn
        X = Xn
    return X


@numba.njit(cache=True, nogil=True)
def _solve_open_top(ep, zeta):
    """``raman._solve_open_top`` (no start given): root δ = 1 - X of the
    open-reed equation written from the reed-closing end.

    Parameters
    ----------
    ep, zeta : float
        1 - e, ζ.

    Returns
    -------
    float
    """
    if ep <= 0:
        return 0 * ep
    lo, hi = 0 * ep, 1 + 0 * ep
    # Python's min(a, b): b only if b < a (a when either is NaN)
    a, b = ep / (2 * (1 - zeta)), 0.5 + 0 * ep
    d = b if b < a else a
    ht = _HT
    for _ in range(_MAX_STEPS):
        f = ((-zeta * d - (1 - 3 * zeta)) * d + 2 * (1 - zeta)) * d - ep
        if f == 0:
            return d
        if f < 0:
            lo = d
        else:
            hi = d
        df = (-3 * zeta * d - 2 * (1 - 3 * zeta)) * d + 2 * (1 - zeta)
        dn = d - f / df if df != 0 else (lo + hi) / 2
        newton = lo < dn < hi
        if not newton:
            dn = (lo + hi) / 2
        if (newton and _newton_done(dn - d, dn, ht)) or not lo < dn < hi \
                or hi - lo <= 4 * ht * ht * hi:
            return dn
        d = dn
    return d


@numba.njit(cache=True, nogil=True)
def _solve_reverse(e, zeta):
    """``raman._solve_reverse`` (no start given): root X >= 0 of
    X² + ζX(1 + X²) = e.

    Parameters
    ----------
    e, zeta : float

    Returns
    -------
    float
    """
    if e <= 0:
        return 0 * e
    # Python's min(a, b, c): left to right, a later value only if it is smaller
    X = math.sqrt(e)
    b = _cbrt(e / zeta)
    if b < X:
        X = b
    b = e / zeta
    if b < X:
        X = b
    ht = _HT
    for _ in range(_MAX_STEPS):
        X2 = X * X
        f = X2 + zeta * X * (1 + X2) - e
        df = 2 * X + zeta * (1 + 3 * X2)
        Xn = X - f / df
        if Xn <= 0:
            Xn = X / 2
        if _newton_done(Xn - X, Xn, ht) or Xn == X:
            return Xn
        X = Xn
    return X


@numba.njit(cache=True, nogil=True)
def _G(x, gamma, zeta, lam):
    """x_n = G(x_{n-1}, γ): ``raman._G_scalar(x, gamma, zeta, None, lam)[0]``
    for floats, bit for bit.

    Parameters
    ----------
    x : float
        Previous outgoing wave x_{n-1}.
    gamma : float
        Mouth pressure γ.
    zeta : float
        Embouchure parameter ζ.
    lam : float
        λ; NaN for the Python ``lam=None`` (λ = 1).

    Returns
    -------
    float
        x_n.
    """
    y = _incoming(x, lam)
    c = 2 * y
    if c < gamma - 1:               # reed closed: F = 0, p = c
        return y
    e0 = _e_lossy(x, gamma, c, lam)
    if e0 >= 0:                     # open reed
        e = e0
        if e > 0.5:                 # near the closing end: solve for δ = 1 - X
            ep = _one_minus_e(c, gamma)
            d = _solve_open_top(ep, zeta)
            om = d * (2 - d)        # 1 - X²
            X = 1 - d
            return zeta * om * X + y
        X = _solve_open(e, zeta)
        X2 = X * X
        u = zeta * (1 - X2) * X
        return u + y
    e = -e0                         # reverse flow
    X = _solve_reverse(e, zeta)
    X2 = X * X
    u = -zeta * (1 + X2) * X
    return u + y


@numba.njit(cache=True, nogil=True)
def _continuation(g, zeta, lam, x_start, n_transient, n_keep):
    """The sweep of ``static_bifurcation(..., continuation=True)``.

    For each γ in order: ``x + 1e-3``, then ``n_transient`` steps of G
    discarded and ``n_keep`` kept; the next γ starts from the last state.

    Parameters
    ----------
    g : ndarray, 1-D float64
        γ values, in sweep order.
    zeta : float
        Embouchure parameter ζ.
    lam : float
        λ; NaN for λ = 1 (the Python ``lam=None``).
    x_start : float
        State before the first γ (before its perturbation by 1e-3).
    n_transient, n_keep : int
        Steps discarded, steps kept per γ.

    Returns
    -------
    ndarray, shape (len(g), n_keep)
    """
    out = np.empty((g.size, n_keep))
    x = x_start
    for i in range(g.size):
        gi = g[i]
        x = x + 1e-3
        for _ in range(n_transient):
            x = _G(x, gi, zeta, lam)
        for k in range(n_keep):
            x = _G(x, gi, zeta, lam)
            out[i, k] = x
    return out
