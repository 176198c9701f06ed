"""The Raman model of the clarinet (article §2.1, App. B.2): F, G, G⁻¹, G′, γ_ss.

Non-dimensional variables: mouthpiece pressure ``p``, flow ``u``, mouth
pressure ``γ`` (``gamma``) and embouchure parameter ``ζ`` (``zeta``).  The
reed is a nonlinear valve ``u = F(p)`` (Eq. (1) of the article), and the
resonator turns the outgoing wave ``x`` into the incoming wave
``y_n = -λ x_{n-1}`` one round trip later (λ = 1: the article's lossless
resonator; :func:`incoming_wave` is the one place where this relation is
written).  With ``p = x + y`` and ``u = x - y`` (Eq. (2) of the article) the instrument is the
iterated map ``x_n = G(x_{n-1}, γ)`` (Eq. (3) of the article).

Solving ``p - F(p) = 2 y_n`` for ``p`` is a cubic in ``X = sqrt|γ - p|`` on
each branch of ``F``, monotone on the interval where its root lies
(``F' <= ζ < 1``, so ``p - F(p)`` is strictly increasing and ``G`` is defined
everywhere).  The root is found by a safeguarded Newton iteration started
from a bound that holds for every ζ, so there is no cancellation for small ζ
and no overflow for huge but finite inputs; the outgoing wave is then
``x_n = F(p_n) + y_n`` (no subtraction of nearly equal pressures).

Numbers
-------
float64 scalars and arrays (vectorised, broadcasting), mpmath numbers (then
computed at mpmath's current precision, which is read, never changed) and
gmpy2 ``mpfr`` numbers (at the current gmpy2 context precision, thread-local).
Floats mixed with mpmath numbers are read as the decimal their repr shows
(``0.4`` means 4/10), the convention of the whole high-precision API
(:func:`clarinet_core.numerics.arith.read_decimal`).
"""
from __future__ import annotations

import math

import gmpy2
import mpmath
import numpy as np

from clarinet_core.numerics.arith import (reads_numbers, MPFR, as_result, check_lam, check_range,
                                          check_zeta, is_mp, param_mpf)
from clarinet_core.numerics.arith import param_mpfr

__all__ = ["F", "G", "G_inverse", "dG", "pressure_from_x", "incoming_wave",
           "sqrt_gamma_ss"]

#: largest :math:`|x|`, :math:`|γ|`, :math:`|p|` accepted in float64 (the cubic's terms stay finite)
FLOAT64_MAX_INPUT = 1e300


# --------------------------------------------------------------------------
# number kinds
# --------------------------------------------------------------------------
def _kind(*values):
    """'mp' (mpmath), 'mpfr' (gmpy2) or 'float'."""
    if is_mp(*values):
        return "mp"
    if any(isinstance(v, MPFR) for v in values):
        return "mpfr"
    return "float"


def _to_mp(*values):
    """Values as mpmath numbers at mpmath's current precision (floats read as
    their decimal repr; mpmath numbers unchanged)."""
    return tuple(v if isinstance(v, mpmath.mpf) else param_mpf(v) for v in values)


def _to_mpfr(*values):
    return tuple(v if isinstance(v, MPFR) else param_mpfr(v) for v in values)


def _bits(X):
    """Working precision (bits) of a scalar."""
    if isinstance(X, MPFR):
        return gmpy2.get_context().precision
    if isinstance(X, mpmath.mpf):
        return mpmath.mp.prec
    return 53


def _check_inputs(x, gamma, zeta, lam, xname="x"):
    check_zeta(zeta)
    check_lam(lam)
    mp = _kind(x, gamma, zeta, lam) != "float"
    bound = math.inf if mp else FLOAT64_MAX_INPUT
    check_range("gamma", gamma, -bound, bound)
    check_range(xname, x, -bound, bound)


# --------------------------------------------------------------------------
# the wave relation: the one place where the resonator enters
# --------------------------------------------------------------------------
@reads_numbers
def incoming_wave(x, lam=1.0):
    """Incoming wave ``y_n = -λ x_{n-1}`` one round trip after ``x_{n-1}``.

    The lossless resonator of the article has λ = 1 (§2.1); a lossy one has
    0 < λ < 1.
    """
    check_lam(lam)
    check_range("x", x)
    return _incoming(x, lam)


def _incoming(x, lam):
    """The relation of :func:`incoming_wave` without validation (inner loops)."""
    return -x if lam is None or lam == 1 else -lam * x


def _outgoing_before(y, lam):
    """Inverse of :func:`incoming_wave`: ``x_{n-1} = -y_n/λ``."""
    return -y if lam is None or lam == 1 else -y / lam


# --------------------------------------------------------------------------
# γ_ss: the Δp where F'(p) = -1 (G' = 0)
# --------------------------------------------------------------------------
def _sqrt_gamma_ss(zeta, sqrt):
    """s_ss = sqrt(γ_ss) = (sqrt(1+3ζ²) - 1)/(3ζ) = ζ/(1 + sqrt(1+3ζ²)),
    the second form free of cancellation for small ζ."""
    return zeta / (1 + sqrt(1 + 3 * zeta * zeta))


def sqrt_gamma_ss(zeta):
    """sqrt(γ_ss(ζ)) = ζ/(1 + sqrt(1+3ζ²)): the positive root of ``3ζs² + 2s - ζ``."""
    check_zeta(zeta)
    if is_mp(zeta):
        return _sqrt_gamma_ss(zeta, mpmath.sqrt)
    if isinstance(zeta, MPFR):
        return _sqrt_gamma_ss(zeta, gmpy2.sqrt)
    return as_result(_sqrt_gamma_ss(np.asarray(zeta, float), np.sqrt))


# --------------------------------------------------------------------------
# F(p): the reed characteristic, Eq. (nonlin_carac_2eq_ad)
# --------------------------------------------------------------------------
@reads_numbers
def F(p, gamma, zeta):
    """Nonlinear characteristic ``u = F(p)`` of the reed (Eq. (1) of the article).

    Parameters
    ----------
    p : float or array_like
        Non-dimensional mouthpiece pressure.
    gamma : float or array_like
        Mouth pressure γ (any finite value).
    zeta : float or array_like
        Embouchure parameter ζ, in (0, 1).

    Returns
    -------
    u : float or ndarray
        ``ζ(Δp-1)sqrt(-Δp)`` if ``Δp < 0`` (reverse flow), ``ζ(1-Δp)sqrt(Δp)``
        if ``0 <= Δp <= 1``, and 0 if ``Δp > 1`` (beating reed, channel
        closed), where ``Δp = γ - p``.

    Raises
    ------
    ValueError
        In float64 if ``|F|`` would overflow (``|γ - p|`` beyond about 1e205).
    """
    check_zeta(zeta)
    kind = _kind(p, gamma, zeta)
    bound = math.inf if kind != "float" else FLOAT64_MAX_INPUT
    check_range("gamma", gamma, -bound, bound)
    check_range("p", p, -bound, bound)
    if kind != "float":
        if kind == "mp":
            p, gamma, zeta = _to_mp(p, gamma, zeta)
            sqrt = mpmath.sqrt
        else:
            p, gamma, zeta = _to_mpfr(p, gamma, zeta)
            sqrt = gmpy2.sqrt
        d = gamma - p
        if d < 0:
            return zeta * (d - 1) * sqrt(-d)
        if d <= 1:
            return zeta * (1 - d) * sqrt(d)
        return 0 * d
    d = np.asarray(gamma, dtype=float) - np.asarray(p, dtype=float)
    zeta = np.asarray(zeta, dtype=float)
    with np.errstate(over="ignore", invalid="ignore"):
        out = np.where(d < 0, -zeta * np.sqrt(np.abs(d)) * (1 - d),
                       np.where(d <= 1, zeta * (1 - d) * np.sqrt(np.abs(d)), 0.0))
    if not np.all(np.isfinite(out)):
        raise ValueError("p: |F(p)| = ζ|1-Δp|sqrt|Δp| overflows float64 "
                         "(|gamma - p| above about 1e205); use mpmath numbers")
    return as_result(out)


# --------------------------------------------------------------------------
# the two branch equations in X = sqrt|Δp|, solved by safeguarded Newton
# --------------------------------------------------------------------------
#   open reed (0 <= Δp <= 1):   h(X) = X² + ζX(1 - X²) = e,   e = γ - c in [0, 1]
#       h increasing on [0, 1] (h' = 2X + ζ(1 - 3X²) > 0 for ζ < 1)
#   reverse flow (Δp < 0):      h(X) = X² + ζX(1 + X²) = e,   e = c - γ > 0
#       h increasing and convex on [0, ∞)
# with c = p - F(p) = 2 y_n.  Both start from bounds valid for every ζ.

def _newton_done(step, X, half_tol):
    return abs(step) <= half_tol * abs(X)


def _half_tol(bits):
    # after a Newton step of relative size <= 2^-(bits/2 + 8) the error is
    # O(step²): below 2^-bits
    return 2.0 ** (-(bits // 2) - 8)


def _solve_open(e, zeta, sqrt, X0=None):
    """Root X in [0, 1] of X² + ζX(1 - X²) = e (scalar, any number type)."""
    one = 1 + 0 * e
    if e <= 0:
        return 0 * e
    if e >= 1:
        return one
    lo, hi = 0 * e, one
    if X0 is None:
        # X² + ζX = e drops -ζX³ <= 0: its root is a lower bound
        X = 2 * e / (zeta + sqrt(zeta * zeta + 4 * e))
    else:
        X = X0
    ht = _half_tol(_bits(e))
    for _ in range(4 * _bits(e) + 50):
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


def _solve_open_float64(e, zeta):
    """:func:`_solve_open` on float64 arrays (no start given): each element goes
    through the same operations as the scalar solver, so the roots are the same,
    bit for bit, in one pass of array arithmetic instead of a Python loop."""
    e, zeta = np.broadcast_arrays(np.asarray(e, float), np.asarray(zeta, float))
    shape = e.shape
    e, zeta = e.ravel(), zeta.ravel()
    with np.errstate(invalid="ignore"):
        out = np.where(e <= 0, 0 * e, 1 + 0 * e)
    todo = np.flatnonzero((e > 0) & (e < 1))
    e, zeta = e[todo], zeta[todo]
    lo, hi = np.zeros_like(e), np.ones_like(e)
    X = 2 * e / (zeta + np.sqrt(zeta * zeta + 4 * e))
    ht = _half_tol(53)
    for _ in range(4 * 53 + 50):
        if not todo.size:
            break
        X2 = X * X
        f = X2 + zeta * X * (1 - X2) - e
        root = f == 0
        lo = np.where(f < 0, X, lo)
        hi = np.where(f > 0, X, hi)
        df = 2 * X + zeta * (1 - 3 * X2)
        with np.errstate(divide="ignore", invalid="ignore"):
            Xn = X - f / df
        newton = (lo < Xn) & (Xn < hi)
        Xn = np.where(newton, Xn, (lo + hi) / 2)
        done = (newton & (np.abs(Xn - X) <= ht * np.abs(Xn))) | ~((lo < Xn) & (Xn < hi)) \
            | (hi - lo <= 4 * ht * ht * hi)
        out[todo[root]] = X[root]
        finished = done & ~root
        out[todo[finished]] = Xn[finished]
        keep = ~(root | done)
        todo, e, zeta, lo, hi, X = todo[keep], e[keep], zeta[keep], lo[keep], hi[keep], Xn[keep]
    out[todo] = X                   # the scalar solver returns X after its last step
    return out.reshape(shape)


def _solve_open_top(ep, zeta, d0=None):
    """Root δ = 1 - X in [0, 1/2] of the open-reed equation written from the
    reed-closing end: 1 - h(1-δ) = 2(1-ζ)δ - (1-3ζ)δ² - ζδ³ = ep (ep = 1 - e
    given without cancellation), for e >= 1/2 (scalar, any number type)."""
    if ep <= 0:
        return 0 * ep
    lo, hi = 0 * ep, 1 + 0 * ep
    d = d0 if d0 is not None else min(ep / (2 * (1 - zeta)), 0.5 + 0 * ep)
    ht = _half_tol(_bits(ep))
    for _ in range(4 * _bits(ep) + 50):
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


def _solve_open_top_array(ep, zeta):
    """Vectorised :func:`_solve_open_top` (float64 arrays)."""
    ep = np.asarray(ep, float)
    zeta = np.broadcast_to(np.asarray(zeta, float), ep.shape)
    a1, a2 = 2 * (1 - zeta), -(1 - 3 * zeta)

    def fdf(d, i):
        return (((-zeta[i] * d + a2[i]) * d + a1[i]) * d - ep[i],
                (-3 * zeta[i] * d + 2 * a2[i]) * d + a1[i])
    d0 = np.minimum(ep / a1, 0.5)
    d = _newton_array(fdf, d0, np.zeros_like(ep), np.ones_like(ep))
    return np.where(ep <= 0, 0.0, d)


def _one_minus_e(c, gamma):
    """1 - e = c - (γ - 1), e = γ - c, evaluated so that it is exact when
    small (Sterbenz: γ - 1 exact for γ >= 1/2, c + 1 exact for c near -1)."""
    return c - (gamma - 1) if gamma >= 0.5 else (c + 1) - gamma


def _solve_reverse(e, zeta, sqrt, cbrt, X0=None):
    """Root X >= 0 of X² + ζX(1 + X²) = e, e > 0 (scalar, any number type).

    Newton from an upper bound converges monotonically (h convex increasing)."""
    if e <= 0:
        return 0 * e
    if X0 is None or X0 <= 0:
        # each term alone is <= e: sqrt(e), e/ζ and cbrt(e/ζ) bound the root
        X = min(sqrt(e), cbrt(e / zeta), e / zeta)
    else:
        X = X0
    ht = _half_tol(_bits(e))
    for _ in range(4 * _bits(e) + 50):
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


def _newton_steps(bits):
    """Newton steps from a float64 start (~50 correct bits) to ``bits``."""
    k, good = 0, 48
    while good < bits + 8:
        good *= 2
        k += 1
    return k


def _polish_open(X, e, zeta, k):
    """k Newton steps on X² + ζX(1 - X²) = e from an accurate start."""
    for _ in range(k):
        X2 = X * X
        X = X - (X2 + zeta * X * (1 - X2) - e) / (2 * X + zeta * (1 - 3 * X2))
    return X


def _polish_top(d, ep, zeta, k):
    """k Newton steps on 2(1-ζ)δ - (1-3ζ)δ² - ζδ³ = ep."""
    a1, a2 = 2 * (1 - zeta), -(1 - 3 * zeta)
    for _ in range(k):
        d = d - (((-zeta * d + a2) * d + a1) * d - ep) / ((-3 * zeta * d + 2 * a2) * d + a1)
    return d


def _polish_reverse(X, e, zeta, k):
    """k Newton steps on X² + ζX(1 + X²) = e."""
    for _ in range(k):
        X2 = X * X
        X = X - (X2 + zeta * X * (1 + X2) - e) / (2 * X + zeta * (1 + 3 * X2))
    return X


def _cbrt_mp(x):
    return -mpmath.cbrt(-x) if x < 0 else mpmath.cbrt(x)


def _fns(x):
    """(sqrt, cbrt) for the number type of x."""
    if isinstance(x, MPFR):
        return gmpy2.sqrt, gmpy2.cbrt
    if isinstance(x, mpmath.mpf):
        return mpmath.sqrt, _cbrt_mp
    return math.sqrt, math.cbrt


def _float_start(X_solver, e, zeta):
    """float64 root as a warm start for a high-precision solve (None if the
    float64 solve is not representative: out of range or at a bound)."""
    fe = float(e)
    if not 1e-290 < abs(fe) < 1e290:
        return None
    Xf = X_solver(fe, float(zeta))
    if not Xf > 0 or not math.isfinite(Xf):
        return None
    return Xf


# --------------------------------------------------------------------------
# the map G
# --------------------------------------------------------------------------
_SPLIT = 134217729.0                # 2^27 + 1, Dekker's splitting constant
#: |γ - c| below this fraction of |c| is recomputed with the exact product λx
_TINY_E = 2.0 ** -40


def _prod_err(a, b):
    """The rounding error of the float64 product a·b (Dekker's TwoProduct,
    exact for |a|, |b| below ~1e290): a·b = fl(a·b) + err exactly."""
    p = a * b
    ca, cb = _SPLIT * a, _SPLIT * b
    ah, bh = ca - (ca - a), cb - (cb - b)
    al, bl = a - ah, b - bh
    return ((ah * bh - p) + ah * bl + al * bh) + al * bl


def _e_lossy(x, gamma, c, lam):
    """e = γ - c with c = -2λx exact: with losses the product λx rounds by up
    to half an ulp of γ, which is all of Δp = γ - p when the reed is near
    zero flow (and then, for small ζ, decides whether G' is +λ or near -λ).
    Only recomputed where e is that small, so every other value is unchanged."""
    e = gamma - c
    if lam is None or not abs(e) <= _TINY_E * abs(c) or not abs(x) < 1e290:
        return e
    return e - 2 * _prod_err(-lam, x)     # c = 2(fl(-λx) + err)


def _G_scalar(x, gamma, zeta, ops=None, lam=None):
    """Scalar G for float, mpmath or gmpy2 numbers.

    ``lam`` is the loss factor λ of the wave relation (None: λ = 1).  ``ops``
    is accepted for compatibility and ignored (the number type decides).
    Returns (x_n, p_n, branch, X) with branch 0 = reverse flow (Δp < 0),
    1 = open reed (0 <= Δp <= 1), 2 = beating reed (Δp > 1), X = sqrt|Δp|.
    """
    y = _incoming(x, lam)
    c = 2 * y                       # p - F(p) = 2 y_n
    sqrt, cbrt = _fns(c)
    hp = not isinstance(c, float)
    if c < gamma - 1:               # reed closed: F = 0, p = c
        return y, c, 2, None
    e0 = gamma - c if hp else _e_lossy(x, gamma, c, lam)
    if e0 >= 0:                     # open reed
        e = e0
        if e > 0.5:                 # near the closing end: solve for δ = 1 - X
            ep = _one_minus_e(c, gamma)
            d = None
            if hp:
                d0 = _float_start(lambda a, b: _solve_open_top(a, b), ep, zeta)
                if d0 is not None:   # warm start: a few Newton steps suffice
                    d = _polish_top(d0 + 0 * ep, ep, zeta, _newton_steps(_bits(ep)))
            if d is None:
                d = _solve_open_top(ep, zeta)
            om = d * (2 - d)        # 1 - X²
            X = 1 - d
            return zeta * om * X + y, (gamma - 1) + om, 1, X
        X = None
        if hp:
            X0 = _float_start(lambda a, b: _solve_open(a, b, math.sqrt), e, zeta)
            if X0 is not None:
                X = _polish_open(X0 + 0 * e, e, zeta, _newton_steps(_bits(e)))
        if X is None:
            X = _solve_open(e, zeta, sqrt)
        X2 = X * X
        u = zeta * (1 - X2) * X
        return u + y, gamma - X2, 1, X
    e = -e0                         # reverse flow
    X = None
    if hp:
        X0 = _float_start(lambda a, b: _solve_reverse(a, b, math.sqrt, math.cbrt),
                          e, zeta)
        if X0 is not None:
            X = _polish_reverse(X0 + 0 * e, e, zeta, _newton_steps(_bits(e)))
    if X is None:
        X = _solve_reverse(e, zeta, sqrt, cbrt)
    X2 = X * X
    u = -zeta * (1 + X2) * X
    return u + y, gamma + X2, 0, X


def _newton_array(fdf, x, lo, hi):
    """Safeguarded Newton on float64 arrays, iterating only on the lanes not
    yet converged.  ``fdf(x, idx)`` returns (f, f') on the lanes ``idx`` for an
    increasing f; [lo, hi] brackets each root."""
    x, lo, hi = x.copy(), lo.copy(), hi.copy()
    idx = np.arange(x.size)
    for _ in range(200):
        if not idx.size:
            break
        xi = x[idx]
        f, df = fdf(xi, idx)
        neg = f < 0
        lo[idx] = np.where(neg, xi, lo[idx])
        hi[idx] = np.where(neg, hi[idx], xi)
        with np.errstate(divide="ignore", invalid="ignore"):
            xn = xi - f / df
        l, h = lo[idx], hi[idx]
        ok = (xn > l) & (xn < h)
        xn = np.where(ok, xn, (l + h) / 2)
        xn = np.where(f == 0, xi, xn)
        # quadratic convergence with |f''/(2f')|·x <= 1/2 on these branches:
        # after a step of relative size <= 2^-27 the error is below 2^-55
        done = (ok & (np.abs(xn - xi) <= 2.0 ** -27 * np.abs(xn))) | (f == 0) \
            | (h - l <= 4e-16 * np.abs(h))
        x[idx] = xn
        idx = idx[~done]
    return x


def _G_array_robust(x, gamma, zeta, lam=None):
    """Vectorised G on float64 arrays: (x_n, p_n, X, branch), the bracketed
    Newton solvers of every branch (valid on the whole domain)."""
    x, gamma, zeta = np.broadcast_arrays(np.asarray(x, float),
                                         np.asarray(gamma, float),
                                         np.asarray(zeta, float))
    shape = x.shape
    x, gamma, zeta = x.ravel(), gamma.ravel(), zeta.ravel()
    y = _incoming(x, lam)
    c = 2 * y
    closed = c < gamma - 1
    e_all = gamma - c
    if lam is not None:             # c = -2λx exact where e is tiny (see _e_lossy)
        tiny = (np.abs(e_all) <= _TINY_E * np.abs(c)) & (np.abs(x) < 1e290)
        if tiny.any():
            e_all = e_all.copy()
            e_all[tiny] -= 2 * _prod_err(-lam, x[tiny])
    rev = e_all < 0
    low = ~closed & ~rev & (e_all <= 0.5)          # open reed, X <= ~0.7
    top = ~closed & ~rev & (e_all > 0.5)           # open reed near closure
    X = np.zeros(x.shape)
    om = np.ones(x.shape)                           # 1 - X²
    if low.any():
        e, z = e_all[low], zeta[low]
        # h(X) = X² + ζX(1 - X²) - e, increasing on [0, 1]; the root of
        # X² + ζX = e is a lower bound
        x0 = 2 * e / (z + np.sqrt(z * z + 4 * e))
        # one refinement: the quadratic with the cubic term frozen at x0
        # (X² + ζ(1 - x0²)X = e), still inside [0, 1]
        zq = z * (1 - x0 * x0)
        x0 = np.clip(2 * e / (zq + np.sqrt(zq * zq + 4 * e)), 0.0, 1.0)
        # for ζ not small the trigonometric closed form of the cubic
        # ζX³ - X² - ζX + e = 0 (Taillard et al. 2010) is a start accurate to
        # rounding (it cancels like 1/ζ and for small e, hence only for
        # ζ >= 0.05 and e >= 1e-3)
        big = (z >= 0.05) & (e >= 1e-3)
        if big.any():
            zb, eb = z[big], e[big]
            a, b, d = -1 / zb, -1.0, eb / zb
            pp = b - a * a / 3
            qq = 2 * a ** 3 / 27 - a * b / 3 + d
            r = np.sqrt(-pp / 3)
            arg = np.clip(3 * qq / (2 * pp) / r, -1.0, 1.0)
            xt = 2 * r * np.cos(np.arccos(arg) / 3 - 2 * np.pi / 3) - a / 3
            x0[big] = np.clip(xt, 0.0, 1.0)

        def fdf(X, i):
            X2 = X * X
            return X2 + z[i] * X * (1 - X2) - e[i], 2 * X + z[i] * (1 - 3 * X2)
        Xl = _newton_array(fdf, x0, np.zeros_like(e), np.ones_like(e))
        Xl = np.where(e <= 0, 0.0, Xl)
        X[low] = Xl
        om[low] = 1 - Xl * Xl
    if top.any():
        gt, ct, zt = gamma[top], c[top], zeta[top]
        ep = np.where(gt >= 0.5, ct - (gt - 1), (ct + 1) - gt)
        d = _solve_open_top_array(ep, zt)
        X[top] = 1 - d
        om[top] = d * (2 - d)
    if rev.any():
        er, z = -e_all[rev], zeta[rev]
        with np.errstate(over="ignore", invalid="ignore"):
            ub = np.minimum(np.minimum(np.sqrt(er), np.cbrt(er / z)), er / z)
            # refinement: X² + ζ(1 + ub²)X = e gives a lower bound close to
            # the root (the first Newton step then lands just above it)
            zq = z * (1 + ub * ub)
            x1 = 2 * er / (zq + np.sqrt(zq * zq + 4 * er))
            x0 = np.where(np.isfinite(x1) & (x1 > 0), x1, ub)

        def fdf(X, i):
            X2 = X * X
            with np.errstate(over="ignore", invalid="ignore"):
                return X2 + z[i] * X * (1 + X2) - er[i], 2 * X + z[i] * (1 + 3 * X2)
        X[rev] = _newton_array(fdf, x0, np.zeros_like(er), ub * (1 + 1e-12))
    X2 = X * X
    u = np.where(closed, 0.0, np.where(rev, -zeta * (1 + X2) * X, zeta * om * X))
    p = np.where(closed, c, np.where(rev, gamma + X2,
                                     np.where(top, (gamma - 1) + om, gamma - X2)))
    branch = np.where(closed, 2, np.where(rev, 0, 1))
    return ((u + y).reshape(shape), p.reshape(shape), X.reshape(shape),
            branch.reshape(shape))


def _G_array(x, gamma, zeta, lam=None):
    """Vectorised G on float64 arrays: (x_n, p_n, X, branch).

    Fast path: the closed-form roots of the branch cubics (trigonometric /
    Cardano, Taillard et al. 2010) and one Newton polish, accepted on the
    lanes where the polish step is below 2^-27 relative (then the error is
    below 2^-54), ζ >= 0.05, the reed not near closing (1 - e >= 0.05, so that
    1 - X² keeps its digits) and moderate sizes.  Every other lane goes
    through :func:`_G_array_robust`.
    """
    x, gamma, zeta = np.broadcast_arrays(np.asarray(x, float),
                                         np.asarray(gamma, float),
                                         np.asarray(zeta, float))
    shape = x.shape
    x, gamma, zeta = x.ravel(), gamma.ravel(), zeta.ravel()
    y = _incoming(x, lam)
    c = 2 * y
    closed = c < gamma - 1
    rev = c > gamma
    z = zeta
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        # open reed: ζX³ - X² - ζX + e = 0, middle root
        e = gamma - c
        a = -1 / z
        pp = -1 - a * a / 3
        qq = a * (2 * a * a / 27 + 1 / 3) + e / z
        rr = np.sqrt(-pp / 3)
        X = 2 * rr * np.cos(np.arccos(np.clip(3 * qq / (2 * pp) / rr, -1.0, 1.0)) / 3
                            - 2 * np.pi / 3) - a / 3
        X2 = X * X
        step = ((X2 + z * X * (1 - X2)) - e) / (2 * X + z * (1 - 3 * X2))
        X = X - step
        ok = ~closed & ~rev & (e > 0) & (1 - e >= 0.05)
        # reverse flow: ζX³ + X² + ζX - (c-γ) = 0, the positive root
        if rev.any():
            er = np.where(rev, c - gamma, 1.0)
            ar, dr = 1 / z, -er / z
            pr = 1 - ar * ar / 3
            qr = ar * (2 * ar * ar / 27 - 1 / 3) + dr
            disc = qr * qr / 4 + pr * pr * pr / 27
            sq = np.sqrt(np.maximum(disc, 0.0))
            Xc = np.cbrt(-qr / 2 + sq) + np.cbrt(-qr / 2 - sq) - ar / 3
            rt = np.sqrt(np.maximum(-pr / 3, 0.0))
            Xg = 2 * rt * np.cos(np.arccos(np.clip(3 * qr / (2 * pr) / rt, -1.0, 1.0)) / 3) \
                - ar / 3
            Xr = np.where(disc >= 0, Xc, Xg)
            Xr2 = Xr * Xr
            sr = ((Xr2 + z * Xr * (1 + Xr2)) - er) / (2 * Xr + z * (1 + 3 * Xr2))
            Xr = Xr - sr
            X = np.where(rev, Xr, X)
            step = np.where(rev, sr, step)
            ok |= rev & (er > 0) & (er <= 1e6)
        ok &= (z >= 0.05) & (X > 0) & np.isfinite(X) & \
            (np.abs(step) <= 2.0 ** -27 * np.abs(X))
        X = np.where(ok, X, 0.0)
        X2 = X * X
        u = np.where(closed, 0.0, np.where(rev, -z * (1 + X2) * X, z * (1 - X2) * X))
        p = np.where(closed, c, np.where(rev, gamma + X2, gamma - X2))
    xn = u + y
    branch = np.where(closed, 2, np.where(rev, 0, 1))
    slow = ~ok & ~closed
    if slow.any():
        i = np.nonzero(slow)[0]
        if i.size <= 16:            # a few lanes: the scalar solver is cheaper
            la = None if lam is None or lam == 1 else float(lam)
            for k in i:
                r_ = _G_scalar(float(x[k]), float(gamma[k]), float(zeta[k]), None, la)
                xn[k], p[k], branch[k] = r_[0], r_[1], r_[2]
                X[k] = 0.0 if r_[3] is None else r_[3]
        else:
            xs, ps, Xs, bs = _G_array_robust(x[i], gamma[i], zeta[i], lam)
            xn[i], p[i], X[i], branch[i] = xs, ps, Xs, bs
    X = np.where(closed, 0.0, X)
    return xn.reshape(shape), p.reshape(shape), X.reshape(shape), branch.reshape(shape)


def _lam_arg(lam):
    return None if lam == 1 else lam


@reads_numbers
def G(x, gamma, zeta, *, lam=1.0):
    """The iterated map ``x_n = G(x_{n-1}, γ)`` (Eq. (3) of the article).

    ``y_n = -λ x_{n-1}`` (:func:`incoming_wave`); ``p_n`` solves
    ``p - F(p) = 2 y_n`` and ``x_n = (p_n + F(p_n))/2 = F(p_n) + y_n``.

    Parameters
    ----------
    x : float, array_like or mpmath.mpf
        Previous outgoing wave ``x_{n-1}``.
    gamma : float, array_like or mpmath.mpf
        Mouth pressure γ_n.
    zeta : float, array_like or mpmath.mpf
        Embouchure parameter ζ in (0, 1).
    lam : float, keyword-only
        Reflection coefficient λ ∈ (0, 1] per round trip, ``y_n = -λ x_{n-1}``
        (1, the default: the article's lossless resonator); see chapter "losses".

    Returns
    -------
    x_n : float, ndarray (broadcast of the inputs) or mpmath.mpf
        mpmath numbers in give an mpmath number out, computed at the current
        ``mpmath.mp.dps`` (floats mixed in are read as decimals).

    Raises
    ------
    ValueError
        For ζ outside (0, 1), λ outside (0, 1], non-finite inputs, or float64
        inputs beyond ±1e300.
    """
    _check_inputs(x, gamma, zeta, lam)
    return _G_step(x, gamma, zeta, lam)


def _G_step(x, gamma, zeta, lam=1.0):
    """:func:`G` without its checks, for the inner loops of a caller that checked
    its inputs (the same operations, so the same numbers)."""
    kind = _kind(x, gamma, zeta, lam)     # a high-precision λ is a high-precision call
    if kind == "mp":
        return _G_mp(x, gamma, zeta, lam)[0]
    if kind == "mpfr":
        x, gamma, zeta = _to_mpfr(x, gamma, zeta)
        return _G_scalar(x, gamma, zeta, None, _lam_arg(lam))[0]
    return as_result(_G_array(x, gamma, zeta, _lam_arg(lam))[0])


def _G_mp(x, gamma, zeta, lam=1.0):
    x, gamma, zeta = _to_mp(x, gamma, zeta)
    la = None if lam == 1 else _to_mp(lam)[0]
    return _G_scalar(x, gamma, zeta, None, la)


@reads_numbers
def pressure_from_x(x, gamma, zeta, *, lam=1.0):
    """Mouthpiece pressure ``p_n`` reached from ``x_{n-1} = x`` (float64)."""
    _check_inputs(x, gamma, zeta, lam)
    return as_result(_G_array(x, gamma, zeta, _lam_arg(float(lam)))[1])


# --------------------------------------------------------------------------
# derivative of G at any point, Eq. (17)
# --------------------------------------------------------------------------
def _dG_from_X(X, branch, zeta):
    """G' = (F'+1)/(F'-1) (Eq. (38) of the article, λ = 1) from X = sqrt|Δp| on its branch.

    With ``F' = -ζ(1 - 3Δp)/(2X)``: ``G' = (ζ(1-3Δp) - 2X)/(ζ(1-3Δp) + 2X)``,
    no division by X, so ``Δp = 0`` gives G' = 1 without a special case."""
    if branch == 2:
        return -1 + 0 * zeta
    a = zeta * (1 - 3 * X * X) if branch == 1 else zeta * (1 + 3 * X * X)
    return (a - 2 * X) / (a + 2 * X)


@reads_numbers
def dG(x, gamma, zeta, *, lam=1.0):
    """Derivative ``∂G/∂x`` at any ``x`` (Eq. (38) of the article, ``G' = λ(F'+1)/(F'-1)``).

    On the reverse-flow branch ``Δp < 0`` the same expression holds with
    ``F'(p) = -ζ(1 - 3Δp)/(2 sqrt(-Δp))``; on the beating-reed branch
    ``F' = 0`` and ``G' = -λ``.  At ``Δp = 0`` exactly, ``F'`` is infinite
    and ``G' = λ``.  (With losses ``dp/dx_{n-1} = -2λ/(1-F')``, hence the
    factor λ.)

    Parameters
    ----------
    x, gamma, zeta : float, array_like or mpmath.mpf
        As in :func:`G`.
    lam : float, keyword-only
        Reflection coefficient λ ∈ (0, 1] per round trip, ``y_n = -λ x_{n-1}``
        (1, the default: the article's lossless resonator); see chapter "losses".

    Returns
    -------
    float, ndarray or mpmath.mpf
    """
    _check_inputs(x, gamma, zeta, lam)
    kind = _kind(x, gamma, zeta, lam)
    if kind != "float":
        if kind == "mp":
            _, _, br, X = _G_mp(x, gamma, zeta, lam)
            z = _to_mp(zeta)[0]
            la = _to_mp(lam)[0] if lam != 1 else None
        else:
            x, gamma, z = _to_mpfr(x, gamma, zeta)
            la = _to_mpfr(lam)[0] if lam != 1 else None
            _, _, br, X = _G_scalar(x, gamma, z, None, la)
        d = _dG_from_X(X, br, z)
        return d if la is None else la * d
    _, _, X, br = _G_array(x, gamma, zeta, _lam_arg(lam))
    z = np.broadcast_to(np.asarray(zeta, float), X.shape)
    a = np.where(br == 1, z * (1 - 3 * X * X), z * (1 + 3 * X * X))
    out = np.where(br == 2, -1.0, (a - 2 * X) / (a + 2 * X))
    if lam != 1:
        out = float(lam) * out
    return as_result(out)


# --------------------------------------------------------------------------
# inverse map on the branch through the fixed point
# --------------------------------------------------------------------------
def _solve_past_fold(tau, zeta, s_ss, sqrt, cbrt):
    """Root s >= 0 of s²(A + ζs) = τ, A = 1 + 3ζ s_ss (the open-reed cubic
    written about the fold X = s_ss, where its slope vanishes)."""
    A = 1 + 3 * zeta * s_ss
    return _solve_cubic_plain(tau, A, zeta, sqrt, cbrt)


def _solve_cubic_plain(tau, A, zeta, sqrt, cbrt):
    if tau <= 0:
        return 0 * tau
    s = min(sqrt(tau / A), cbrt(tau / zeta))       # upper bound
    ht = _half_tol(_bits(tau))
    for _ in range(4 * _bits(tau) + 50):
        f = s * s * (A + zeta * s) - tau
        df = s * (2 * A + 3 * zeta * s)
        sn = s - f / df
        if sn <= 0:
            sn = s / 2
        if _newton_done(sn - s, sn, ht) or sn == s:
            return sn
        s = sn
    return s


def _Ginv_scalar(x, gamma, zeta, ops=None, lam=None):
    """Scalar G⁻¹ on the branch Δp > γ_ss(ζ) (see :func:`G_inverse`)."""
    c = 2 * x                       # p + F(p) = 2 x_n
    sqrt, cbrt = _fns(c)
    if c < gamma - 1:               # reed closed: p = c, y = x_n - F = x_n
        return _outgoing_before(x, lam)
    # open reed, X = sqrt(Δp) in [s_ss, 1]: k(X) = X² - ζX(1 - X²) = γ - c
    s_ss = _sqrt_gamma_ss(zeta, sqrt)
    k_min = s_ss * s_ss - zeta * s_ss * (1 - s_ss * s_ss)
    tau = (gamma - c) - k_min       # = s²(A + ζs), s = X - s_ss
    if tau < 0 and -tau <= 2.0 ** (8 - _bits(c)) * (abs(gamma) + abs(c) + 1):
        tau = 0 * tau               # at the fold, up to rounding
    if tau < 0:
        cmax = gamma - k_min
        raise ValueError(f"x = {x} has no preimage on the branch of G through "
                         f"the fixed point (2x must be <= {cmax})")
    ep = _one_minus_e(c, gamma)     # 1 - (γ - c), exact when small
    if ep < _INV_TOP:
        # near reed closure 1 - X² would cancel: solve for δ = 1 - X
        d = _solve_inv_top(ep, zeta)
        u = zeta * (d * (2 - d)) * (1 - d)
        return _outgoing_before(x - u, lam)
    X = s_ss + _solve_past_fold(tau, zeta, s_ss, sqrt, cbrt)
    if X > 1:                       # rounding at the reed-closing end
        X = 1 + 0 * X
    u = zeta * (1 - X * X) * X
    return _outgoing_before(x - u, lam)   # y_n = (p - u)/2 = x_n - u


#: 1 - (γ - 2x) below which G⁻¹ solves for δ = 1 - X (1 - X² < ~1/30 there)
_INV_TOP = 1 / 16


def _solve_inv_top(ep, zeta):
    """Root δ of 1 - k(1 - δ) = (2+2ζ)δ - (1+3ζ)δ² + ζδ³ = ep (k(X) = X² -
    ζX(1 - X²), the branch of G⁻¹ written from the reed-closing end), for
    0 <= ep < 1/16: the left side is increasing and concave there, so Newton
    from the lower bound ep/(2+2ζ) climbs to the root monotonically."""
    if ep <= 0:
        return 0 * ep
    a1, a2 = 2 + 2 * zeta, -(1 + 3 * zeta)
    d = ep / a1
    ht = _half_tol(_bits(ep))
    for _ in range(4 * _bits(ep) + 50):
        f = ((zeta * d + a2) * d + a1) * d - ep
        df = (3 * zeta * d + 2 * a2) * d + a1
        dn = d - f / df
        if _newton_done(dn - d, dn, ht) or dn == d:
            return dn
        d = dn
    return d


@reads_numbers
def G_inverse(x, gamma, zeta, *, lam=1.0):
    """Inverse map ``x_{n-1} = G^{-1}(x_n, γ)`` on the branch of the fixed point.

    ``G`` is not monotone: ``G' = 0`` where ``Δp = γ - p`` equals the
    superstable value ``γ_ss(ζ)`` (the fold).  The inverse returned is the
    branch ``Δp >= γ_ss(ζ)``, which contains the fixed point (``p = 0``)
    whenever ``γ > γ_ss`` and the invariant curve beyond the superstable
    point; it is the branch used to sweep the repelling invariant curve
    backwards.  The branch cubic is solved about the fold, so the inverse is
    exact up to rounding even at the fold itself.

    Parameters
    ----------
    x, gamma, zeta : float, array_like or mpmath.mpf
        As in :func:`G`.
    lam : float, keyword-only
        Reflection coefficient λ ∈ (0, 1] per round trip, ``y_n = -λ x_{n-1}``
        (1, the default: the article's lossless resonator); see chapter "losses".
        The inverse uses ``x_{n-1} = -y_n/λ``.

    Returns
    -------
    x_prev : float, ndarray or mpmath.mpf

    Raises
    ------
    ValueError
        If ``x`` is outside the image of that branch.
    """
    _check_inputs(x, gamma, zeta, lam)
    return _G_inverse_step(x, gamma, zeta, lam)


def _G_inverse_step(x, gamma, zeta, lam=1.0):
    """:func:`G_inverse` without its checks (inner loops; the same numbers)."""
    kind = _kind(x, gamma, zeta, lam)
    if kind == "mp":
        x, gamma, zeta = _to_mp(x, gamma, zeta)
        la = None if lam == 1 else _to_mp(lam)[0]
        return _Ginv_scalar(x, gamma, zeta, None, la)
    if kind == "mpfr":
        x, gamma, zeta = _to_mpfr(x, gamma, zeta)
        la = None if lam == 1 else _to_mpfr(lam)[0]
        return _Ginv_scalar(x, gamma, zeta, None, la)
    la = None if lam == 1 else float(lam)
    if isinstance(x, float) and isinstance(gamma, float) and isinstance(zeta, float):
        # one number (a sweep's step): the scalar solver without the arrays
        return np.float64(_Ginv_scalar(float(x), float(gamma), float(zeta), None, la))
    xb, gb, zb = np.broadcast_arrays(np.asarray(x, float),
                                     np.asarray(gamma, float),
                                     np.asarray(zeta, float))
    out = np.array([_Ginv_scalar(float(a), float(b), float(c), None, la)
                    for a, b, c in zip(xb.ravel(), gb.ravel(), zb.ravel())])
    return as_result(out.reshape(xb.shape))
