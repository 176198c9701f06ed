"""The invariant curve φ_ε(γ) (§2.2, App. B), for any reflection coefficient λ.

The invariant curve is the orbit that stays near the fixed points while γ
ramps: ``φ_ε(γ) = G(φ_ε(γ-ε), γ)`` (Eqs. (5) and (29) of the article).  The
resonator returns the outgoing wave with a reflection coefficient λ in
(0, 1], ``y_n = -λ x_{n-1}``; λ = 1 (the default everywhere) is the
article's lossless model.

Perturbation series to any order
--------------------------------
Writing the orbit in the variables of the reed, ``p_n = φ(γ) - λφ(γ-ε)``
and ``u_n = φ(γ) + λφ(γ-ε)`` must satisfy ``u = F(p) = f(γ - p)`` with
``f(Δ) = ζ(1-Δ)sqrt(Δ)`` (App. B.1: the F form gives simpler expressions
than G).  Inserting ``φ = Σ ε^i φ_i`` (Eq. (30) of the article) and
collecting powers of ε gives an explicit triangular recursion.  Order 0 is
the fixed point: ``Δ_0 = S_0²`` with ``h(S_0) = S_0² + κ S_0(1 - S_0²) = γ``,
``κ = βζ``, ``β = (1-λ)/(1+λ)``, and ``φ_0 = x* = ζ S_0(1 - S_0²)/(1+λ)``
(λ = 1: S_0 = √γ, Eq. (43) of the article).  Order i >= 1 is linear in φ_i:

    φ_i = ((1 - f'(Δ_0)) Q_i - W_i) / ((1+λ) + (1-λ) f'(Δ_0))       (Eq. :eq:`eq-losses-phii`)

where ``Q_i = λ P_i``, ``P_i`` (the order-i part of ``p`` without φ_i) only
involves ``φ_0 … φ_{i-1}`` and their γ-derivatives, and ``W_i`` collects
the lower orders of ``√Δ`` and ``Δ`` (chapter "losses" derives it).  At
λ = 1 the denominator is 2 and the recursion is ``φ_i = (R_i + P_i)/2``,
``R_i`` the order-i part of ``f(γ - p)``.  Everything is carried as truncated
Taylor series in ``h = γ' - γ`` (Taylor-mode automatic differentiation), and
``Δ^{1/2}`` of a series is obtained from ``S² = Δ`` order by order, so the
cost is O(K²) series products for K terms — no symbolic algebra, any K.
φ_0, φ_1, φ_2 reproduce Eqs. (43)–(45) of the article at λ = 1.

Invariant curve to working precision
------------------------------------
The series is asymptotic: the article's 8 terms are not accurate enough for
the "actual envelope" of Fig. 8 of the article.  The invariant orbit is
computed by sweeping *forward* with ``G`` where the curve attracts (γ < γ_st:
errors shrink by :math:`|G'|` < 1 per step) and *backward* with ``G^{-1}`` where it
repels (γ > γ_st: errors shrink by 1/:math:`|G'|`), one implementation
(``_sweep_orbit``) for the ramp (:func:`invariant_curve_grid`, started
from the optimally truncated series) and for any profile
(:func:`clarinet_core.theory.attacks.invariant_orbit`, started from the series with
the local rate).

Numbers and precision
---------------------
float64 arrays; mpmath numbers (computed on gmpy2 numbers at mpmath's
current precision, read and never changed, returned as mpmath numbers);
gmpy2 numbers (at the current gmpy2 context precision, returned as gmpy2
numbers).  The functions that take ``digits`` work in a local, thread-local
``gmpy2.context``: no global precision is changed.
"""
from __future__ import annotations

import contextlib
import math

import gmpy2
import mpmath
import numpy as np

from clarinet_core.numerics.arith import (MAX_DIGITS, MAX_ORDER, reads_numbers, check_work, hp_bytes, MAX_N_ITER, MPFR, check_int, check_digits,
                                          check_lam, check_order, check_positive,
                                          check_range, check_zeta, digits_to_bits,
                                          is_mp, log_precision, param_mpf, param_mpfr,
                                          to_mpf)
from clarinet_core.theory import _series_jit
from clarinet_core.theory.fixed_point import dG_fixed, gamma_ss, gamma_st
from clarinet_core.model.raman import FLOAT64_MAX_INPUT, G, G_inverse, _G_inverse_step, _G_step

__all__ = ["perturbation_terms", "perturbation_taylor", "invariant_curve",
           "invariant_curve_grid", "series_error_estimate", "optimal_truncation",
           "series_residual"]


# --------------------------------------------------------------------------
# the recursion on truncated Taylor series (jets), vectorised
# --------------------------------------------------------------------------
# All jets are stored in arrays of shape (K+1, N, K+1): ε-order i, point n,
# Taylor coefficient m in the scaled variable t = h/γ (h = γ' - γ), so that
# coefficients stay O(1) in m (S_0 = sqrt(γ) Σ binom(1/2, m) t^m).  Sums of
# products Σ_a X_a Y_{i-a} are done for all a at once (one numpy call per
# Taylor shift), so the number of numpy calls grows like K² and the
# arithmetic like K⁴/24 multiply-adds per point (K = 65: ~1.1e6).  This
# vectorised form serves gmpy2 numbers; float64 goes through the same
# recursion compiled point block by point block (:mod:`._series_jit`).

def _conv_sum(X, Y, n, out, sign=1):
    """out[:, :n] += sign Σ_a (X_a * Y_a) truncated to n coefficients.

    X, Y: (A, N, >=n) stacks of jets (A may be 0)."""
    if X.shape[0] == 0:
        return out
    for k in range(n):
        m = n - k
        out[:, k:n] += sign * np.einsum("an,anm->nm", X[:, :, k], Y[:, :, :m])
    return out


class _FixedJet:
    """Multiplication by fixed jets c_1 … c_B (per point), truncated to n terms.

    float64 with few coefficients (L <= 16): the lower-triangular Toeplitz
    matrices of the c_b, one batched matrix product for all b (the call
    overhead dominates there); otherwise one numpy operation per Taylor
    shift for all b at once (the triangular Cauchy sum of :func:`_conv_sum`),
    on float64 and on object arrays (gmpy2 numbers) alike.
    """

    def __init__(self, *cs):
        self.C = np.stack(cs, axis=0)                 # (B, N, L)
        B, N, L = self.C.shape
        self.T = None
        if self.C.dtype != object and L <= 16:
            m, k = np.tril_indices(L)
            T = np.zeros((N, B, L, L))
            T[:, :, m, k] = self.C.transpose(1, 0, 2)[:, :, m - k]
            # T[n, b, m, k] = c_b[n, m - k]; a contiguous (N, B·n, n) block
            # per truncation n, made when first used
            self.T4 = T
            self.T = [None] * L + [T.reshape(N, B * L, L)]

    def mul(self, x, n):
        """The jets x·c_b truncated to n coefficients, b = 1 … B (x: (N, >=n));
        one array (N, n) per fixed jet."""
        C = self.C
        if self.T is not None:
            if self.T[n] is None:
                self.T[n] = np.ascontiguousarray(self.T4[:, :, :n, :n]).reshape(
                    C.shape[1], C.shape[0] * n, n)
            out = np.matmul(self.T[n], x[:, :n, None]).reshape(C.shape[1], C.shape[0], n)
            return [out[:, b] for b in range(C.shape[0])]
        out = np.empty((C.shape[0], C.shape[1], n), dtype=C.dtype)
        out[...] = 0 * C[0, 0, 0]
        for k in range(n):
            out[:, :, k:n] += x[None, :, k, None] * C[:, :, :n - k]
        return list(out)


def _dot_rows(X, Y):
    """Row-wise dot products Σ_j X[n, j] Y[n, j] (float or object arrays)."""
    if X.shape[1] == 0:
        return 0 * X[:, :1].sum(axis=1) if X.dtype == object else np.zeros(X.shape[0])
    return np.einsum("nj,nj->n", X, Y)


def _recip_jet(a):
    """Jet of 1/a for jets a (N, L) with a[:, 0] != 0 (series division)."""
    L = a.shape[1]
    out = np.empty_like(a)
    out[:, 0] = 1 / a[:, 0]
    for k in range(1, L):
        out[:, k] = -_dot_rows(a[:, 1:k + 1], out[:, k - 1::-1]) * out[:, 0]
    return out


def _fixed_point_root(g, kappa, one):
    """s in (0, 1) with h(s) = s² + κ s(1 - s²) = γ, at every γ of ``g``.

    h is increasing on [0, 1] (h' = 2s + κ(1 - 3s²) > 0 for 0 <= κ < 1, a
    concave quadratic positive at both ends), h(0) = 0 and h(√γ) >= γ, so
    the root lies in [0, √γ]: Newton's method from √γ, kept inside that
    bracket (bisection when a step leaves it).  Float arrays are solved all
    at once; gmpy2 numbers one by one at the context precision, from the
    float64 root (quadratic convergence: a few steps).
    """
    if not isinstance(one, float):
        bits = gmpy2.get_context().precision
        tol = gmpy2.mpfr(2) ** (4 - bits)
        out = np.empty(g.size, dtype=object)
        for n, gv in enumerate(g):
            lo, hi = 0 * one, _sqrt(gv)
            s0 = float(_fixed_point_root(np.array([float(gv)]), float(kappa), 1.0)[0])
            s = gmpy2.mpfr(s0) if 0 < s0 < hi else hi
            for _ in range(4 * bits + 50):
                f = s * s + kappa * s * (1 - s * s) - gv
                if f > 0:
                    hi = s
                elif f < 0:
                    lo = s
                else:
                    break
                sn = s - f / (2 * s + kappa * (1 - 3 * s * s))
                if not lo <= sn <= hi:
                    sn = (lo + hi) / 2
                done = abs(sn - s) <= tol * abs(sn)
                s = sn
                if done:
                    break
            out[n] = s
        return out
    s = np.sqrt(g)
    for _ in range(4):                  # plain Newton: converges from √γ for small κ
        s = s - (s * s + kappa * s * (1 - s * s) - g) / (2 * s + kappa * (1 - 3 * s * s))
    f = s * s + kappa * s * (1 - s * s) - g
    if np.all(np.abs(f) <= 4e-16 * g) and np.all((s >= 0) & (s * s <= g)):
        return s
    hi = np.sqrt(g)                     # safeguarded: Newton kept in the bracket
    lo = np.zeros_like(g)
    s = hi.copy()
    for _ in range(100):
        f = s * s + kappa * s * (1 - s * s) - g
        hi = np.where(f > 0, s, hi)
        lo = np.where(f < 0, s, lo)
        sn = s - f / (2 * s + kappa * (1 - 3 * s * s))
        sn = np.where((sn < lo) | (sn > hi), (lo + hi) / 2, sn)
        done = np.all(np.abs(sn - s) <= 1e-14 * sn)
        s = sn
        if done:
            break
    return s


def _lossy_seed(g, zeta, lam, L, one, dtype):
    """Order-0 jets with losses (Eq. :eq:`eq-losses-fp` of the chapter on losses as a series).

    ``S_0(γ')`` solves ``h(S_0) = S_0² + κ S_0(1 - S_0²) = γ'``, κ = βζ,
    β = (1-λ)/(1+λ); in t = (γ' - γ)/γ the coefficient k >= 1 of h(S_0) is
    ``h'(s_0) S_k + T_k (1 - κ s_0) - κ U_k`` with ``T_k = Σ_{0<a<k} S_a
    S_{k-a}`` and ``U_k = Σ_{0<a<k} (S_0²)_a S_{k-a}``, which must equal γ
    (k = 1) or 0.  Returns (S_0, Δ_0 = S_0²).
    """
    N = g.size
    kappa = (1 - lam) / (1 + lam) * zeta
    SD = np.empty((2, N, L), dtype=dtype)
    SD[...] = 0 * one
    S, D = SD
    s0 = _fixed_point_root(g, kappa, one)
    S[:, 0] = s0
    D[:, 0] = s0 * s0
    hp = 2 * s0 + kappa * (1 - 3 * s0 * s0)
    for k in range(1, L):
        if k > 1:
            T, U = np.einsum("bnj,nj->bn", SD[:, :, 1:k], S[:, k - 1:0:-1])
        else:
            T = U = 0 * s0
        rhs = (g if k == 1 else 0 * g) - T * (1 - kappa * s0) + kappa * U
        S[:, k] = rhs / hp
        D[:, k] = 2 * s0 * S[:, k] + T
    return S, D


def _taylor_kernel(g, zeta, K, one, lam=None):
    """Jets φ_i(γ + γt), i = 0..K, at every point of the 1-D array ``g``.

    ``one`` is 1 in the number type (float or gmpy2.mpfr); object arrays of
    mpfr numbers work unchanged (gmpy2's thread-local precision applies).
    ``lam`` is the reflection coefficient λ in the number type (None: λ = 1).
    Returns Phi (K+1, N, K+1) with Phi[i, :, m] the t-coefficient m of φ_i.

    Order i >= 1 (Eq. :eq:`eq-losses-phii` of the chapter on losses): with ``Q_i = λ P_i`` (the
    part of ``p_i = (1-λ)φ_i + Q_i`` known from lower orders), the jets
    ``S_i'``, ``R_i'`` are first computed with the provisional
    ``Δ_i' = -Q_i`` (φ_i = 0); R is affine in Δ_i with slope f'(Δ_0), so
    ``u_i = (1+λ)φ_i - Q_i = R_i' - (1-λ) f'(Δ_0) φ_i`` gives
    ``φ_i = (R_i' + Q_i) / ((1+λ) + (1-λ) f'(Δ_0))``, and then
    ``Δ_i = Δ_i' - (1-λ)φ_i``, ``S_i = S_i' - (1-λ)φ_i / (2S_0)``.  λ = 1
    keeps the exact lossless specialisations: ``S_0 = √γ (1+t)^{1/2}``,
    ``Δ_0 = γ(1+t)`` and ``φ_i = (R_i + P_i)/2``.
    """
    N, L = g.size, K + 1
    obj = not isinstance(one, float)
    dtype = object if obj else float
    zero = 0 * one
    lossless = lam is None or lam == 1

    def zeros(*shape):
        z = np.empty(shape, dtype=dtype)
        z[...] = zero
        return z

    def binom(alpha):
        c = [one]
        for m in range(1, L):
            c.append(c[-1] * (alpha - (m - 1)) / m)
        return np.array(c, dtype=dtype)

    sqrt = np.vectorize(lambda v: v.__class__(1) * _sqrt(v), otypes=[object]) \
        if obj else np.sqrt
    ginv = one / g
    S = zeros(L, N, L)
    D = zeros(L, N, L)
    Phi = zeros(L, N, L)
    if lossless:
        sg = sqrt(g)
        S[0] = sg[:, None] * binom(one / 2)[None, :]
        inv2S0 = (one / (2 * sg))[:, None] * binom(-one / 2)[None, :]
        D[0, :, 0] = g
        if L > 1:
            D[0, :, 1] = g                         # Δ_0 = γ + h = γ(1 + t)
        # Φ_0 = R_0/2, R_0 = ζ (S_0 - Δ_0 S_0)
        DS0 = g[:, None] * S[0]
        DS0[:, 1:] += g[:, None] * S[0][:, :-1]
        Phi[0] = zeta * (S[0] - DS0) / 2
    else:
        lam1, lamm = 1 + lam, 1 - lam
        S[0], D[0] = _lossy_seed(g, zeta, lam, L, one, dtype)
        inv2S0 = _recip_jet(2 * S[0])
        by = _FixedJet(S[0], inv2S0)
        D0S0, D0inv2S0 = by.mul(D[0], L)
        # Φ_0 = x* = u_0/(1+λ), u_0 = f(Δ_0) = ζ (S_0 - Δ_0 S_0)
        Phi[0] = zeta * (S[0] - D0S0) / lam1
        # f'(Δ_0) = ζ(1 - 3Δ_0)/(2S_0) and the inverse of the denominator
        den = lamm * zeta * (inv2S0 - 3 * D0inv2S0)
        den[:, 0] += lam1
        invden = _recip_jet(den)
        # u ↦ (φ_i, (1-λ)φ_i/(2S_0)): one product for both
        from_u = _FixedJet(invden, lamm * by.mul(invden, L)[1])
    # derivative coefficients: (φ^{(r)}/r!)_t[s] = C(s+r, r) φ_t[s+r] / γ^r
    comb = np.array([[math.comb(s_ + r, r) for s_ in range(L)] for r in range(L)],
                    dtype=object if obj else float)
    if obj:
        comb = comb * one
    powinv = [np.ones(N, dtype=dtype) * one]
    for r in range(1, L):
        powinv.append(powinv[-1] * ginv)
    for i in range(1, L):
        Li = L - i
        # P_i = -Σ_{j<i} (-1)^{i-j} (φ_j^{(i-j)}/(i-j)!)
        P = zeros(N, Li)
        for j in range(i):
            r = i - j
            term = Phi[j, :, r:r + Li] * comb[r, :Li][None, :] * powinv[r][:, None]
            if r % 2:
                P += term
            else:
                P -= term
        if not lossless:
            P = lam * P                        # Q_i
        Delta_i = -P
        D[i, :, :Li] = Delta_i
        # S_i = (Δ_i - Σ_{a=1}^{i-1} S_a S_{i-a}) / (2 S_0), using symmetry
        acc = Delta_i.copy()
        h = (i - 1) // 2
        if h:
            _conv_sum(S[1:h + 1], S[i - 1:i - 1 - h:-1], Li, acc, -2)
        if i % 2 == 0:
            _conv_sum(S[i // 2:i // 2 + 1], S[i // 2:i // 2 + 1], Li, acc, -1)
        if lossless:
            Si = zeros(N, Li)
            _conv_sum(acc[None], inv2S0[None], Li, Si)
            S[i, :, :Li] = Si
            # R_i = ζ (S_i - Σ_{a=0}^{i} Δ_a S_{i-a}); the a = 0 term is cheap
            DS = g[:, None] * Si
            DS[:, 1:] += g[:, None] * Si[:, :-1]
            _conv_sum(D[1:i + 1], S[i - 1::-1], Li, DS)
            Phi[i, :, :Li] = (zeta * (Si - DS) + P) / 2
        else:
            Si = zeros(N, Li)                      # S_i' (φ_i = 0)
            _conv_sum(acc[None], inv2S0[None], Li, Si)
            S[i, :, :Li] = Si
            # R_i' = ζ (S_i' - Σ_{a=0}^{i} Δ_a S_{i-a}), Δ_0 a full jet here
            DS = zeros(N, Li)
            _conv_sum(D[0:i + 1], S[i::-1], Li, DS)
            u = zeta * (Si - DS) + P               # R_i' + Q_i
            phi_i, corr = from_u.mul(u, Li)
            Phi[i, :, :Li] = phi_i
            D[i, :, :Li] -= lamm * phi_i
            S[i, :, :Li] -= corr
    return Phi


def _sqrt(v):
    return gmpy2.sqrt(v)


def _kind(*values):
    """'mp' (an mpmath number among the values), 'mpfr' (a gmpy2 number,
    no mpmath one) or 'float'."""
    if is_mp(*values):
        return "mp"
    for v in values:
        if isinstance(v, MPFR):
            return "mpfr"
        if isinstance(v, np.ndarray) and v.dtype == object and v.size \
                and isinstance(v.flat[0], MPFR):
            return "mpfr"
        if isinstance(v, (list, tuple)) and v and isinstance(v[0], MPFR):
            return "mpfr"
    return "float"


def _series_points(gamma, zeta, order, lam=1.0, budget=None):
    """Validated inputs: (g 1-D, zeta, K, kind) with kind 'float', 'mp' or 'mpfr'."""
    check_zeta(zeta)
    check_lam(lam)
    if np.ndim(zeta) != 0:
        raise TypeError("zeta must be a scalar (the series takes one ζ at a time)")
    K = check_order(order)
    check_range("gamma", gamma, 0.0, 1.0, lo_open=True, hi_open=True)
    kind = _kind(gamma, zeta, lam)
    _check_series_work(np.size(gamma), K, kind, budget)
    if kind != "float":
        g = np.atleast_1d(np.array(gamma, dtype=object)).ravel()
    else:
        g = np.atleast_1d(np.asarray(gamma, dtype=float)).ravel()
    return g, zeta, K, kind


def _check_series_work(n_points, K, kind, budget=None):
    """The budget of the recursion: it holds (K+1)² Taylor coefficients per
    point (the memory), and each counts as one step at the working precision
    in the work (order² × points × digits, float64 counting 16 digits)."""
    digits = None
    if kind == "mp":
        digits = mpmath.mp.dps
    elif kind == "mpfr":
        digits = int(gmpy2.get_context().precision * math.log10(2))
    item = 8 if digits is None else hp_bytes(digits) + 8
    check_work("perturbation series", {"order": K, "gamma": f"<{n_points} points>"},
               work=float(n_points) * (K + 1) ** 2 * (16 if digits is None else digits),
               memory=2.0 * n_points * (K + 1) ** 2 * item, budget=budget)


def _lam_arg(lam, param):
    """λ for the kernel: None for λ = 1 (the lossless specialisation)."""
    return None if lam == 1 else param(lam)


def _taylor_float(g, zeta, K, lam=1.0):
    lam = _lam_arg(lam, float)
    s0 = None
    if lam is not None:
        s0 = _fixed_point_root(g, (1 - lam) / (1 + lam) * float(zeta), 1.0)
    Phi = _series_jit._compute(g, float(zeta), K, lam, s0)
    if not np.all(np.isfinite(Phi)):
        bad = g[~np.all(np.isfinite(Phi), axis=(0, 2))]
        raise ValueError(f"order = {K}: the perturbation terms overflow float64 "
                         f"at gamma = {float(bad[0])!r} (they grow like γ^(1/2-2i) and "
                         "factorially in i); use a lower order, a larger gamma, "
                         "or mpmath numbers")
    return Phi


def _taylor_mpfr(g, zeta, K, prec, lam=1.0):
    """The kernel on gmpy2 numbers at ``prec`` bits, in a local context
    (``prec`` None: at the current gmpy2 context precision)."""
    ctx = gmpy2.context(gmpy2.get_context(), precision=prec) if prec is not None \
        else contextlib.nullcontext()
    with ctx:
        gr = np.array([param_mpfr(v) for v in g], dtype=object)
        return _taylor_kernel(gr, param_mpfr(zeta), K, gmpy2.mpfr(1),
                              _lam_arg(lam, param_mpfr))


@reads_numbers
def perturbation_taylor(gamma, zeta, order, *, lam=1.0):
    """Taylor coefficients of the perturbation terms φ_i around each γ.

    The terms of the series φ_ε = Σ ε^i φ_i (Eq. (30) of the article) are
    computed as truncated Taylor series by the recursion of the module
    docstring; λ = 1 gives φ_0, φ_1, φ_2 of Eqs. (43)–(45) of the article.

    Parameters
    ----------
    gamma : float, array_like, mpmath.mpf or gmpy2.mpfr (or object array of them)
        Points γ in (0, 1).
    zeta : float, mpmath.mpf or gmpy2.mpfr
        Embouchure parameter ζ in (0, 1), a scalar.
    order : int
        Highest order K in [0, 150].
    lam : float, mpmath.mpf or gmpy2.mpfr, keyword-only
        Reflection coefficient λ ∈ (0, 1] per round trip, ``y_n = -λ x_{n-1}``
        (1, the default: the article's lossless resonator; Eq. :eq:`eq-losses-phii` of the
        chapter "losses" otherwise).

    Returns
    -------
    list of ndarray
        ``phi[i][:, m] = φ_i^{(m)}(γ)/m!`` for ``m = 0 … K-i``.  With mpmath
        inputs the values are mpmath numbers at mpmath's current precision
        (computed on gmpy2 numbers; no global precision is changed); with
        gmpy2 inputs (and no mpmath one) gmpy2 numbers at the current gmpy2
        context precision; float64 otherwise.
    """
    g, zeta, K, kind = _series_points(gamma, zeta, order, lam)
    L = K + 1
    if kind == "mp":
        prec = mpmath.mp.prec
        Phi = _taylor_mpfr(g, zeta, K, prec, lam)
        gm = np.array([param_mpf(v) for v in g], dtype=object)
        out = []
        for i in range(L):
            rows = np.empty((g.size, L - i), dtype=object)
            for n in range(g.size):
                scale = mpmath.mpf(1)
                for m in range(L - i):
                    rows[n, m] = to_mpf(Phi[i, n, m], prec) * scale
                    scale = scale / gm[n]
            out.append(rows)
        return out
    if kind == "mpfr":
        Phi = _taylor_mpfr(g, zeta, K, None, lam)
        gr = [param_mpfr(v) for v in g]
        out = []
        for i in range(L):
            rows = np.empty((g.size, L - i), dtype=object)
            for n in range(g.size):
                scale = gmpy2.mpfr(1)
                for m in range(L - i):
                    rows[n, m] = Phi[i, n, m] * scale
                    scale = scale / gr[n]
            out.append(rows)
        return out
    Phi = _taylor_float(g, zeta, K, lam)
    powg = g[:, None] ** -np.arange(L, dtype=float)[None, :]
    return [Phi[i, :, :L - i] * powg[:, :L - i] for i in range(L)]


def _shape_like(values, gamma):
    if isinstance(gamma, (mpmath.mpf, MPFR)):
        return values[0]
    shape = np.shape(gamma)
    out = values.reshape(shape)
    return out[()] if out.ndim == 0 else out


@reads_numbers
def perturbation_terms(gamma, zeta, order, *, lam=1.0, budget=None):
    """Perturbation terms φ_0(γ) … φ_K(γ) of the invariant curve (App. B).

    Computed automatically to any order K by the recursion described in the
    module docstring.  φ_0 = x*(γ; ζ, λ), the fixed point (Eq. (43) of the
    article at λ = 1); φ_1, φ_2 equal Eqs. (44), (45) of the article at λ = 1.

    Parameters
    ----------
    gamma : float, array_like, mpmath.mpf or gmpy2.mpfr
        Mouth pressure(s), in (0, 1).
    zeta : float, mpmath.mpf or gmpy2.mpfr
        Embouchure parameter in (0, 1), a scalar.
    order : int
        K >= 0.
    lam : float, mpmath.mpf or gmpy2.mpfr, keyword-only
        Reflection coefficient λ ∈ (0, 1] per round trip, ``y_n = -λ x_{n-1}``
        (1, the default: the article's lossless resonator).

    budget : float, keyword-only
        Factor of the work budget (steps × digits, float64 counting 16 digits:
        :data:`clarinet_core.numerics.arith.WORK_BUDGET`) and of the memory
        budget (:data:`~clarinet_core.numerics.arith.MEMORY_BUDGET`); default:
        the environment variable ``CLARINET_WORK_BUDGET``, else 1.  A call
        beyond them raises ``ValueError`` before it starts.

    Returns
    -------
    list of K+1 arrays (or numbers), shaped like ``gamma``, of the number
    type of :func:`perturbation_taylor`.
    """
    g, zeta, K, kind = _series_points(gamma, zeta, order, lam, budget)
    if kind == "mp":
        prec = mpmath.mp.prec
        Phi = _taylor_mpfr(g, zeta, K, prec, lam)
        vals = [np.array([to_mpf(v, prec) for v in Phi[i, :, 0]], dtype=object)
                for i in range(K + 1)]
    elif kind == "mpfr":
        Phi = _taylor_mpfr(g, zeta, K, None, lam)
        vals = [np.array(list(Phi[i, :, 0]), dtype=object) for i in range(K + 1)]
    else:
        Phi = _taylor_float(g, zeta, K, lam)
        vals = [Phi[i, :, 0].copy() for i in range(K + 1)]
    return [_shape_like(v, gamma) for v in vals]


def _series_mpfr(gammas, zeta, eps, order, lam=None):
    """Σ_{i<=K} ε^i φ_i(γ) on gmpy2 numbers at the current gmpy2 precision
    (inputs already mpfr; ``lam`` mpfr or None for λ = 1); used inside the
    high-precision sweeps."""
    Phi = _taylor_kernel(np.array(gammas, dtype=object), zeta, order, gmpy2.mpfr(1), lam)
    out = []
    for n in range(len(gammas)):
        total = Phi[order, n, 0]
        for i in range(order - 1, -1, -1):
            total = total * eps + Phi[i, n, 0]
        out.append(total)
    return out


@reads_numbers
def invariant_curve(gamma, zeta, eps, order=8, *, lam=1.0):
    """Invariant curve from the series ``φ_ε = Σ_{i<=K} ε^i φ_i(γ)`` (Eq. (30) of the article).

    Parameters
    ----------
    gamma : float, array_like, mpmath.mpf or gmpy2.mpfr
        Mouth pressure(s), in (0, 1).
    zeta : float, mpmath.mpf or gmpy2.mpfr
        Embouchure parameter ζ in (0, 1).
    eps : float, mpmath.mpf or gmpy2.mpfr
        Ramp rate ε > 0 (a float is read as its decimal repr with mpmath or
        gmpy2 numbers, the package convention).
    order : int
        Number K of correction terms (the article uses 8).
    lam : float, mpmath.mpf or gmpy2.mpfr, keyword-only
        Reflection coefficient λ ∈ (0, 1] per round trip, ``y_n = -λ x_{n-1}``
        (1, the default: the article's lossless resonator).

    Returns
    -------
    float, ndarray, mpmath.mpf or gmpy2.mpfr
    """
    check_positive("eps", eps)
    terms = perturbation_terms(gamma, zeta, order, lam=lam)
    kind = _kind(gamma, zeta, lam, eps)
    if kind == "mp":
        eps = param_mpf(eps)      # floats read as decimals (package convention)
    elif kind == "mpfr":
        eps = param_mpfr(eps)
    total = terms[-1]
    for t in reversed(terms[:-1]):
        total = total * eps + t
    return total


@reads_numbers
def series_error_estimate(gamma, zeta, eps, order=8, *, lam=1.0):
    """:math:`|ε^K φ_K(γ)|`: size of the last retained term, a proxy of the series error.

    Parameters
    ----------
    gamma, zeta, eps, order
        As in :func:`invariant_curve`.
    lam : float, keyword-only
        Reflection coefficient λ ∈ (0, 1] (1: lossless).

    Returns
    -------
    ndarray of float64, shaped like ``gamma``
    """
    terms = perturbation_terms(gamma, zeta, order, lam=lam)
    return np.abs(np.asarray(terms[-1], dtype=float)) * float(eps) ** order


@reads_numbers
def optimal_truncation(gamma, zeta, eps, *, lam=1.0, max_order=30):
    """Optimal truncation of the asymptotic series, at each γ.

    The terms ``|ε^k φ_k(γ)|`` of Eq. (30) of the article first decrease,
    then grow factorially; summing the terms below the smallest one is the
    optimal truncation, and the smallest term estimates its error.

    Parameters
    ----------
    gamma : float or array_like
        Points γ in (0, 1).
    zeta : float
        ζ in (0, 1).
    eps : float
        ε > 0.
    lam : float, keyword-only
        Reflection coefficient λ ∈ (0, 1] (1: lossless).
    max_order : int, keyword-only
        Highest order considered.

    Returns
    -------
    k : ndarray of int
        Index (1 … max_order) of the smallest term at each γ.
    err : ndarray of float
        Its size ``|ε^k φ_k(γ)|``.
    """
    check_positive("eps", eps)
    max_order = check_int("max_order", max_order, 1, MAX_ORDER)
    terms = np.abs(np.array(perturbation_terms(np.atleast_1d(gamma), zeta,
                                               max_order, lam=lam), dtype=float))
    mags = terms * float(eps) ** np.arange(max_order + 1)[:, None]
    k = 1 + np.argmin(mags[1:], axis=0)
    return k, mags[k, np.arange(mags.shape[1])]


def _optimal_truncation(gamma, zeta, eps, max_order, lam=1.0):
    return optimal_truncation(gamma, zeta, eps, lam=lam, max_order=max_order)


@reads_numbers
def series_residual(gamma, zeta, eps, order, *, lam=1.0, digits=50):
    """Residual ``φ_ε(γ) - G(φ_ε(γ-ε), γ)`` of the K-term series, at ``digits`` digits.

    The series solves the invariance equation (Eq. (29) of the article) up
    to O(ε^{K+1}): halving ε divides the residual by about 2^{K+1}.

    Parameters
    ----------
    gamma : float
        γ in (ε, 1).
    zeta : float
        ζ in (0, 1).
    eps : float
        ε > 0.
    order : int
        K.
    lam : float, keyword-only
        Reflection coefficient λ ∈ (0, 1] (1: lossless).
    digits : int, keyword-only
        Working precision (a local gmpy2 context; floats read as decimals).

    Returns
    -------
    float
    """
    check_zeta(zeta)
    check_range("gamma", gamma, 0.0, 1.0, lo_open=True, hi_open=True)
    check_positive("eps", eps)
    check_lam(lam)
    digits = check_digits(digits)
    if digits is None:
        raise TypeError(f"digits = None is outside the valid range: an integer in "
                        f"[5, {MAX_DIGITS}] (the residual is computed at high precision)")
    with gmpy2.context(gmpy2.get_context(), precision=digits_to_bits(digits)):
        g, e = param_mpfr(gamma), param_mpfr(eps)
        z, la = param_mpfr(zeta), param_mpfr(lam)
        a = invariant_curve(g, z, e, order, lam=la)
        b = invariant_curve(g - e, z, e, order, lam=la)
        return float(a - G(b, g, z, lam=la))


# --------------------------------------------------------------------------
# the invariant orbit to working precision: one sweep, any profile, any λ
# --------------------------------------------------------------------------
def _sweep_orbit(gam, zeta, lam, series_at, n_f, start_f, n_j, n_b, start_b):
    """The invariant orbit on the points ``gam[0..n_b]`` by two sweeps of the map.

    * below ``n_f``: ``series_at(n)`` (the series of Eq. (30) of the article);
    * forward: ``φ_{n_f} = start_f`` and ``φ_n = G(φ_{n-1}, γ_n)`` for
      ``n_f < n < n_j``, where the curve attracts (an error is multiplied by
      :math:`|G'|` < 1 per step);
    * backward: ``φ_{n_b} = start_b`` and ``φ_{n-1} = G^{-1}(φ_n, γ_n)`` for
      ``n_b >= n > n_j``, where it repels (an error is multiplied by 1/:math:`|G'|`);
      should it leave the branch of G^{-1} through the fixed point at some
      n, the forward sweep goes on from ``n_j`` up to n - 1 instead.

    The numbers are those of the inputs: floats, or gmpy2 numbers at the
    current context precision; ``lam`` is λ in that type (1: lossless).
    ``n_f < 0`` means no forward part (then ``n_j`` must be 0).

    Returns
    -------
    vals : list (n_b + 1,)
    gap : number
        ``|φ_{n_j} - G(φ_{n_j - 1}, γ_{n_j})|``, the mismatch of the two
        sweeps at the junction (0 if ``n_j`` = 0).
    n_j : int
        The junction actually used.
    """
    # the inputs were checked by the caller: the maps without their checks
    # (which cost five times the step itself), except that a value leaving
    # the range of the numbers still stops the backward sweep
    bound = math.inf if isinstance(zeta, MPFR) else FLOAT64_MAX_INPUT

    def fwd(x, n):
        v = _G_step(x, gam[n], zeta, lam)
        return float(v) if isinstance(v, (float, np.floating)) else v

    def back(x, n):
        if not abs(x) <= bound:
            raise ValueError(f"x = {x} is outside the valid range [-{bound}, {bound}]")
        v = _G_inverse_step(x, gam[n], zeta, lam)
        return float(v) if isinstance(v, (float, np.floating)) else v

    vals = [None] * (n_b + 1)
    for n in range(0, max(n_f, 0)):
        vals[n] = series_at(n)
    if n_f >= 0:
        vals[n_f] = start_f
        for n in range(n_f + 1, n_j):
            vals[n] = fwd(vals[n - 1], n)
    vals[n_b] = start_b
    stop = n_j
    for n in range(n_b, n_j, -1):
        try:
            vals[n - 1] = back(vals[n], n)
        except ValueError:                  # left the branch of G⁻¹
            stop = n
            break
    for n in range(n_j, stop):              # (only if the branch was left)
        vals[n] = fwd(vals[n - 1], n) if n > 0 else series_at(n)
    gap = abs(vals[stop] - fwd(vals[stop - 1], stop)) if stop > 0 else 0 * vals[0]
    return vals, gap, stop


@reads_numbers
def invariant_curve_grid(zeta, eps, gamma0, n_last, *, lam=1.0, digits=None, order=8,
                         gamma_cap=0.99, return_info=False, max_order=30):
    """Invariant curve on the grid γ_n = γ_0 + nε, n = 0..n_last, to working precision.

    The invariant curve is the grid orbit ``φ_n = G(φ_{n-1}, γ_n)`` (Eq. (29)
    of the article) that stays on the repelling slow curve beyond γ_st.  It is
    computed by the two sweeps of the invariant orbit along any profile
    (:func:`clarinet_core.theory.attacks.invariant_orbit` uses the same sweeps), with
    starts chosen for the constant rate ε, where the series of Eq. (30) of the
    article is asymptotic and its optimal truncation is meaningful:

    1. a *backward* sweep with :func:`clarinet_core.G_inverse`, started from
       the optimally truncated series far beyond the grid (the ramp is
       extended up to ``gamma_cap``, until ``Π 1/|G'|`` has damped the
       series error below the working precision ``a``).  Going down, the
       error stays ``~a`` in the repelling region and grows like
       ``a Π 1/|G'|`` below γ_st;
    2. a *forward* sweep with ``G`` from the grid point where the optimally
       truncated series error times the damping ``Π|G'|`` up to just past
       the superstable point γ_ss is smallest;
    3. the two orbits are joined at the index where their error estimates
       cross; below the forward start the ``order``-term series is used.

    γ_st, γ_ss and G' are those of the reed with losses λ (λ = 1: γ_st = 1/3).
    ``info`` (``return_info=True``) reports the start indices, the junction,
    the gap between the two orbits there and an error estimate per point.

    Parameters
    ----------
    zeta : float
        ζ in (0, 1).
    eps : float
        ε > 0.
    gamma0 : float
        γ_0 in [0, 1).
    n_last : int
        Last grid index needed.
    lam : float, keyword-only
        Reflection coefficient λ ∈ (0, 1] per round trip, ``y_n = -λ x_{n-1}``
        (1, the default: the article's lossless resonator); γ_st(ζ, λ) must
        be below 1.
    digits : int, optional, keyword-only
        Working precision in decimal digits (None: float64).  ζ, ε, γ_0 and
        λ are then read as decimals.
    order : int, keyword-only
        Order of the series used below the forward start point.
    gamma_cap : float, keyword-only
        Largest γ used when extending the ramp for the backward sweep.
    return_info : bool, keyword-only
        Also return a dict describing the construction.
    max_order : int, keyword-only
        Highest order tried for the optimally truncated series at the starts.

    Returns
    -------
    phi : ndarray (n_last + 1,)
        float64, or object array of mpmath.mpf when ``digits`` is given.
    info : dict, only if ``return_info``
    """
    check_zeta(zeta)
    check_positive("eps", eps)
    check_range("gamma0", gamma0, 0.0, 1.0, hi_open=True)
    check_lam(lam)
    digits = check_digits(digits)
    check_order(order)
    check_int("max_order", max_order, 1, MAX_ORDER)
    check_range("gamma_cap", gamma_cap, float(gamma0), 1.0, hi_open=True)
    n_last = check_int("n_last", n_last, 1, MAX_N_ITER)
    z, e, g0 = float(zeta), float(eps), float(gamma0)
    la = float(lam)
    n_cap = int(math.floor((gamma_cap - g0) / e))
    n_top = max(n_last, n_cap)
    gam = g0 + e * np.arange(n_top + 1)
    gam = gam[gam < 1.0]
    n_top = gam.size - 1
    if n_last > n_top:
        raise ValueError(f"n_last = {n_last} with eps = {eps!r} from gamma0 = {gamma0!r} "
                         "reaches γ >= 1 (outside the valid range of the grid)")
    g_st = float(gamma_st(z, lam=la))
    g_ss = float(gamma_ss(z, lam=la))
    n_st = int(np.searchsorted(gam, g_st))          # first γ_n >= γ_st
    if n_st >= gam.size:
        raise ValueError(f"gamma_cap = {gamma_cap!r} (and n_last = {n_last}) is outside "
                         f"the valid range: the grid must pass γ_st = {g_st:.6g}")
    logdG = np.log(np.abs(np.asarray(dG_fixed(np.clip(gam, 0, 1), z, lam=la), float))
                   + 1e-300)
    log_a = log_precision(digits)                        # working precision
    # ---- 1. backward start
    acc = np.cumsum(logdG[n_st:])            # log expansion from n_st upward
    n_b = n_top
    need = -log_a + 10
    if acc.size and acc[-1] > need:
        n_b = min(n_top, max(n_last, n_st + int(np.searchsorted(acc, need)) + 1))
    k_b = int(_optimal_truncation(gam[n_b], z, e, max_order, la)[0][0]) - 1
    # error estimate of the backward orbit, going down below γ_st
    log_eb = np.full(n_top + 1, log_a)
    for n in range(n_st - 1, -1, -1):
        log_eb[n] = log_eb[n + 1] - logdG[n + 1]
    # ---- 2. forward start: smallest error just past the superstable point
    n_ss = min(int(np.searchsorted(gam, g_ss)) + 1, n_st)
    valid = np.nonzero((gam[:n_ss] > 1e-3))[0]
    if not valid.size:
        valid = np.nonzero((gam[:n_st] > 1e-3))[0][:1]
    n_a, k_a = None, order
    log_ef = np.full(n_top + 1, np.inf)
    if valid.size:
        ks, errs = _optimal_truncation(gam[valid], z, e, max_order, la)
        err = np.log(errs + 1e-300)
        damp = np.array([logdG[k + 1:n_ss + 1].sum() for k in valid])
        best = int(np.argmin(err + damp))
        n_a, k_a = int(valid[best]), int(ks[best]) - 1
        log_ef[n_a] = err[best]
        for n in range(n_a + 1, n_st):
            log_ef[n] = max(log_ef[n - 1] + logdG[n], log_a)
    # ---- 3. junction: lowest n < n_st from which the backward orbit is better
    n_j = n_st
    while n_j - 1 >= 0 and (n_a is None or n_j - 1 > n_a) and \
            log_eb[n_j - 1] < log_ef[n_j - 1] and gam[n_j - 1] > g_ss:
        n_j -= 1
    # the forward part starts at n_a, or (no forward start) is the series
    # up to n_j - 1
    n_f = n_a if n_a is not None else n_j - 1
    k_f = k_a if n_a is not None else order

    def _run(series, gamma_w, zeta_w, lam_w):
        def series_at(n, k=order):
            if gam[n] <= 0:
                raise ValueError("the invariant curve is undefined at γ = 0; "
                                 "use gamma0 > 0")
            return series(n, k)
        start_f = series_at(n_f, k_f) if n_f >= 0 else None
        return _sweep_orbit(gamma_w, zeta_w, lam_w, series_at, n_f, start_f, n_j,
                            n_b, series_at(n_b, k_b))

    if digits is None:
        def series(n, k):
            return float(invariant_curve(gam[n], z, e, k, lam=la))
        vals, gap, n_j = _run(series, [float(v) for v in gam], z, la)
        out = np.array(vals[:n_last + 1], dtype=float)
        gap = float(gap)
    else:
        bits = digits_to_bits(digits)
        with gmpy2.context(gmpy2.get_context(), precision=bits + 16):
            zr, g0r, er = param_mpfr(zeta), param_mpfr(gamma0), param_mpfr(eps)
            lr = None if lam == 1 else param_mpfr(lam)
            gr = [g0r + n * er for n in range(n_top + 1)]

            def series(n, k):
                # floats are read as their decimal repr, as in simulate()
                return _series_mpfr([gr[n]], zr, er, k, lr)[0]
            vals, gap, n_j = _run(series, gr, zr, 1 if lr is None else lr)
            gap = float(gap)
        out = np.array([to_mpf(v, bits) for v in vals[:n_last + 1]], dtype=object)
    if return_info:
        log_err = np.where(np.arange(n_top + 1) >= n_j, log_eb, log_ef)
        if n_a is not None:
            log_err[:n_a] = np.nan
        info = dict(n_forward_start=n_a, n_st=n_st, n_junction=n_j,
                    n_backward_start=n_b,
                    gamma_forward_start=None if n_a is None else float(gam[n_a]),
                    gamma_junction=float(gam[n_j]),
                    gamma_backward_start=float(gam[n_b]),
                    order_forward_start=k_a, order_backward_start=k_b,
                    junction_gap=gap,
                    log10_error_estimate=(log_err / math.log(10))[:n_last + 1])
        return out, info
    return out
