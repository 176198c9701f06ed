"""Compiled float64 kernel of the perturbation series (the recursion of
:mod:`clarinet_core.theory.invariant`), general in λ.

The recursion is the one of ``invariant._taylor_kernel``, written point by
point: each point γ carries its own (K+1) × (K+1) tables of jets, which stay
in the processor's cache, and every Cauchy product is a loop whose inner
index runs over contiguous Taylor coefficients.  Compiled with numba
(``cache=True``: the machine code is kept next to this file, or in numba's
user cache directory when that is read-only), single-threaded, so that the
forked worker processes of the book build stay safe.  Sums are accumulated in
another order than in the vectorised kernel, so the two agree to rounding,
not bit for bit; the vectorised kernel stays for gmpy2 numbers.
"""
from __future__ import annotations

import concurrent.futures
import math
import os

import numba
import numpy as np

# an implementation module of clarinet_core.theory.invariant: no public names
__all__: list[str] = []

#: threads of a large call (at most the processors this process may use)
THREADS = max(1, min(2, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
                     else (os.cpu_count() or 1)))
#: work (blocks × (K+1)⁴) above which a call is split between threads
PARALLEL_WORK = 2e7


#: points computed together: every operation runs over B points at once
#: (one SIMD-friendly inner loop of fixed length), B = 8 fits the registers
B = 8


@numba.njit(cache=True, nogil=True)
def _cauchy_add(x, y, n, out, scale):
    """out[m] += scale Σ_{k<=m} x[k] y[m-k] for m < n (truncated product),
    on jets of B points, arrays (>= n, B)."""
    acc = np.empty(B)
    for m in range(n):
        for b in range(B):
            acc[b] = 0.0
        for k in range(m + 1):
            for b in range(B):
                acc[b] += x[k, b] * y[m - k, b]
        for b in range(B):
            out[m, b] += scale * acc[b]


@numba.njit(cache=True, nogil=True)
def _recip(a, L, out):
    """Jets of 1/a (a[0] != 0), truncated to L coefficients, B points."""
    s = np.empty(B)
    for b in range(B):
        out[0, b] = 1.0 / a[0, b]
    for k in range(1, L):
        for b in range(B):
            s[b] = 0.0
        for j in range(1, k + 1):
            for b in range(B):
                s[b] += a[j, b] * out[k - j, b]
        for b in range(B):
            out[k, b] = -s[b] * out[0, b]


@numba.njit(cache=True, nogil=True)
def _block(g, zeta, K, lossy, lam, s0, comb, Phi):
    """Jets φ_i(γ + γt), i = 0..K, at B points γ = g[b], into Phi (K+1, K+1, B).

    ``lossy``: λ < 1 with ``s0`` the roots of h(S_0) = γ (fixed points);
    λ = 1 uses the closed forms S_0 = √γ (1+t)^{1/2}, Δ_0 = γ(1+t)."""
    L = K + 1
    S = np.zeros((L, L, B))
    D = np.zeros((L, L, B))
    inv2S0 = np.zeros((L, B))
    P = np.zeros((L, B))
    acc = np.zeros((L, B))
    Si = np.zeros((L, B))
    DS = np.zeros((L, B))
    invden = np.zeros((L, B))
    fu2 = np.zeros((L, B))
    phi = np.zeros((L, B))
    corr = np.zeros((L, B))
    powinv = np.empty((L, B))
    lam1 = 1.0 + lam
    lamm = 1.0 - lam
    for b in range(B):
        gb = g[b]
        if not lossy:
            sg = math.sqrt(gb)
            inv = 1.0 / (2.0 * sg)
            cs = 1.0
            ci = 1.0
            for m in range(L):
                S[0, m, b] = sg * cs
                inv2S0[m, b] = inv * ci
                cs = cs * (0.5 - m) / (m + 1)
                ci = ci * (-0.5 - m) / (m + 1)
            D[0, 0, b] = gb
            if L > 1:
                D[0, 1, b] = gb
            for m in range(L):
                ds = gb * S[0, m, b]
                if m > 0:
                    ds += gb * S[0, m - 1, b]
                Phi[0, m, b] = zeta * (S[0, m, b] - ds) / 2.0
        else:
            kappa = lamm / lam1 * zeta
            sb = s0[b]
            S[0, 0, b] = sb
            D[0, 0, b] = sb * sb
            hp = 2.0 * sb + kappa * (1.0 - 3.0 * sb * sb)
            for k in range(1, L):
                T = 0.0
                U = 0.0
                for j in range(1, k):
                    T += S[0, j, b] * S[0, k - j, b]
                    U += D[0, j, b] * S[0, k - j, b]
                rhs = (gb if k == 1 else 0.0) - T * (1.0 - kappa * sb) + kappa * U
                S[0, k, b] = rhs / hp
                D[0, k, b] = 2.0 * sb * S[0, k, b] + T
        powinv[0, b] = 1.0
        for r in range(1, L):
            powinv[r, b] = powinv[r - 1, b] / gb
    if lossy:
        two = 2.0 * S[0]
        _recip(two, L, inv2S0)
        d0s0 = np.zeros((L, B))
        d0inv = np.zeros((L, B))
        _cauchy_add(D[0], S[0], L, d0s0, 1.0)
        _cauchy_add(D[0], inv2S0, L, d0inv, 1.0)
        den = np.empty((L, B))
        for m in range(L):
            for b in range(B):
                Phi[0, m, b] = zeta * (S[0, m, b] - d0s0[m, b]) / lam1
                den[m, b] = lamm * zeta * (inv2S0[m, b] - 3.0 * d0inv[m, b])
        for b in range(B):
            den[0, b] += lam1
        _recip(den, L, invden)
        _cauchy_add(invden, inv2S0, L, fu2, lamm)
    for i in range(1, L):
        Li = L - i
        # P_i = -Σ_{j<i} (-1)^{i-j} φ_j^{(i-j)}/(i-j)!, in t-coefficients
        for m in range(Li):
            for b in range(B):
                P[m, b] = 0.0
        for j in range(i):
            r = i - j
            sgn = 1.0 if r % 2 else -1.0
            for m in range(Li):
                c = sgn * comb[r, m]
                for b in range(B):
                    P[m, b] += c * Phi[j, r + m, b] * powinv[r, b]
        if lossy:
            for m in range(Li):
                for b in range(B):
                    P[m, b] *= lam                  # Q_i
        for m in range(Li):
            for b in range(B):
                D[i, m, b] = -P[m, b]
                acc[m, b] = -P[m, b]
                Si[m, b] = 0.0
                DS[m, b] = 0.0
        # S_i = (Δ_i - Σ_{a=1}^{i-1} S_a S_{i-a}) / (2 S_0), by symmetry
        for a in range(1, (i - 1) // 2 + 1):
            _cauchy_add(S[a], S[i - a], Li, acc, -2.0)
        if i % 2 == 0:
            _cauchy_add(S[i // 2], S[i // 2], Li, acc, -1.0)
        _cauchy_add(acc, inv2S0, Li, Si, 1.0)
        for m in range(Li):
            for b in range(B):
                S[i, m, b] = Si[m, b]
        if not lossy:
            # R_i = ζ (S_i - Σ_{a=0}^{i} Δ_a S_{i-a}); Δ_0 = γ(1+t)
            for m in range(Li):
                for b in range(B):
                    DS[m, b] = g[b] * Si[m, b]
                    if m > 0:
                        DS[m, b] += g[b] * Si[m - 1, b]
            for a in range(1, i + 1):
                _cauchy_add(D[a], S[i - a], Li, DS, 1.0)
            for m in range(Li):
                for b in range(B):
                    Phi[i, m, b] = (zeta * (Si[m, b] - DS[m, b]) + P[m, b]) / 2.0
        else:
            # φ_i = 0 provisionally, then the linear correction in φ_i
            for a in range(0, i + 1):
                _cauchy_add(D[a], S[i - a], Li, DS, 1.0)
            for m in range(Li):
                for b in range(B):
                    acc[m, b] = zeta * (Si[m, b] - DS[m, b]) + P[m, b]   # R_i' + Q_i
                    phi[m, b] = 0.0
                    corr[m, b] = 0.0
            _cauchy_add(acc, invden, Li, phi, 1.0)
            _cauchy_add(acc, fu2, Li, corr, 1.0)
            for m in range(Li):
                for b in range(B):
                    Phi[i, m, b] = phi[m, b]
                    D[i, m, b] -= lamm * phi[m, b]
                    S[i, m, b] -= corr[m, b]


@numba.njit(cache=True, nogil=True)
def _blocks(g, zeta, K, lossy, lam, s0, comb, out, first, last):
    """Blocks first … last-1 of B points (g, s0 padded to a multiple of B);
    out (K+1, N_padded, K+1)."""
    L = K + 1
    Phi = np.zeros((L, L, B))
    for blk in range(first, last):
        lo = blk * B
        _block(g[lo:lo + B], zeta, K, lossy, lam, s0[lo:lo + B], comb, Phi)
        for i in range(L):
            for m in range(L):
                for b in range(B):
                    out[i, lo + b, m] = Phi[i, m, b]


_COMB = {}


def _comb(L):
    """Binomial table C(s + r, r) as float64 (exact integers rounded once)."""
    c = _COMB.get(L)
    if c is None:
        c = np.array([[float(math.comb(s + r, r)) for s in range(L)] for r in range(L)])
        _COMB[L] = c
    return c


def _compute(g, zeta, K, lam, s0=None):
    """Phi (K+1, N, K+1): Phi[i, n, m] the t-coefficient m of φ_i at g[n].

    Parameters
    ----------
    g : ndarray of float64, 1-D
        Points γ in (0, 1).
    zeta : float
    K : int
    lam : float or None
        λ (None or 1: the lossless closed forms).
    s0 : ndarray or None
        The fixed-point roots S_0 at every point (needed for λ < 1).

    Large calls are split between :data:`THREADS` threads (the kernel
    releases the GIL; threads, not numba's own parallel layer, so that
    forked worker processes and concurrent callers stay safe).
    """
    g = np.asarray(g, dtype=np.float64)
    N, L = g.size, K + 1
    lossy = lam is not None and lam != 1
    if s0 is None:
        s0 = np.zeros(N)
    nb = -(-N // B)
    pad = nb * B - N
    gp = np.concatenate([g, np.full(pad, g[-1] if N else 0.5)])
    sp = np.concatenate([np.asarray(s0, dtype=np.float64), np.full(pad, s0[-1] if N else 0.0)])
    out = np.empty((L, nb * B, L))
    args = (gp, float(zeta), int(K), lossy, float(lam) if lossy else 1.0, sp, _comb(L), out)
    threads = min(THREADS, nb) if nb * L ** 4 >= PARALLEL_WORK else 1
    if threads <= 1:
        _blocks(*args, 0, nb)
    else:
        cuts = [round(k * nb / threads) for k in range(threads + 1)]
        with concurrent.futures.ThreadPoolExecutor(threads) as pool:
            for f in [pool.submit(_blocks, *args, cuts[k], cuts[k + 1])
                      for k in range(threads)]:
                f.result()
    return out[:, :N, :]
