"""Benchmarks of clarinet_core: prints a table, each figure against a baseline
run in the same process (a script, not a timed test).

Usage::

    .venv/bin/python benchmarks/run.py            # everything
    .venv/bin/python benchmarks/run.py --quick    # skip the slow baselines
    .venv/bin/python benchmarks/run.py --only sliders --case losses   # some explorers

Rows
----
* 1000 iterations at 200 digits: ``simulate(digits=200)`` (closed-form map on
  gmpy2 numbers) against a naive map that calls ``mpmath.findroot`` at every
  step (warm-started at the previous pressure).  Target: >= 10x faster.
* float64 ensemble, 1000 runs x 1000 iterations, vectorised over runs,
  against 1000 separate scalar runs.  Target: <= 0.5 s.
* perturbation series φ_0..φ_K at K = 8, 20, 65 on 200 values of γ (float64)
  and at one γ with mpmath (40 digits), against the previous recursion; and
  the kernel general in λ at K = 8, 20, 40 on 200 values of γ, at λ = 1 and
  λ = 0.95, against the lossless kernel it replaced (kept here verbatim), run
  in turn so that both see the same load (``--only series_lam``).  Targets:
  λ = 1 as fast, λ = 0.95 within 1.5x.
* explorer updates as in JupyterLab: every figure module's ``BENCHMARK_CASES``
  (``clarinet_core.book.figures.MODULES``) drawn by ``clarinet_core.book.live.LiveFigure``
  (the explorer's update: data cached per parameter set, redrawn into the
  kept figure over its kept background, PNG at ``LIVE_DPI``): a new explorer's
  initial picture, its first update and the warm update (split into data,
  drawing and PNG), against the former update (new figure + savefig,
  ``timed_update``); the step after the neighbour's prefetch; the step to a
  value never seen before; the image pipeline against the previous one
  (``previous_png``).  Targets (issues 10 and 24): warm, step and new value
  <= 100 ms (analytic), <= 200 ms (simulation); first <= 2 x warm; image
  <= 20 ms.  A closing table puts these columns side by side, each as
  wall-clock ms (CPU ms); targets are judged on CPU time.
"""
from __future__ import annotations

import argparse
import importlib
import io
import os
import time

import matplotlib

matplotlib.use("Agg")

import math

import gmpy2
import matplotlib.pyplot as plt
import mpmath
import numpy as np

import clarinet_core as cc
from clarinet_core.book.explorer import timed_update
from clarinet_core.book.images import LIVE_DPI
from clarinet_core.book.live import LiveFigure

ROWS = []


# --------------------------------------------------------------------------
# engine baselines: the previous implementations, kept here verbatim so that
# every engine row is timed against its baseline in the same run
# --------------------------------------------------------------------------
def _old_trig_root(a, b, d, k):
    p = b - a * a / 3
    q = 2 * a * a * a / 27 - a * b / 3 + d
    r = gmpy2.sqrt(-p / 3)
    arg = 3 * q / (2 * p) / r
    arg = -1 if arg < -1 else (1 if arg > 1 else arg)
    return 2 * r * gmpy2.cos(gmpy2.acos(arg) / 3 - 2 * gmpy2.const_pi() * k / 3) - a / 3


def _old_G(x, gamma, zeta):
    """Previous G: trigonometric/Cardano closed form + one Newton polish."""
    one = gmpy2.mpfr(1)
    c = -2 * x
    if c < gamma - 1:
        return c / 2
    if c <= gamma:
        e = gamma - c
        X = _old_trig_root(-1 / zeta, -one, e / zeta, 1)
        f = ((zeta * X - 1) * X - zeta) * X + e
        X = X - f / ((3 * zeta * X - 2) * X - zeta)
        p = gamma - X * X
        return (p + zeta * (1 - X * X) * X) / 2
    e = c - gamma
    a, b, d = 1 / zeta, one, -e / zeta
    pp = b - a * a / 3
    qq = 2 * a * a * a / 27 - a * b / 3 + d
    disc = qq * qq / 4 + pp * pp * pp / 27
    if disc >= 0:
        s = gmpy2.sqrt(disc)
        X = gmpy2.cbrt(-qq / 2 + s) + gmpy2.cbrt(-qq / 2 - s) - a / 3
    else:
        X = _old_trig_root(a, b, d, 0)
    f = ((zeta * X + 1) * X + zeta) * X - e
    X = X - f / ((3 * zeta * X + 2) * X + zeta)
    p = gamma + X * X
    return (p - zeta * (1 + X * X) * X) / 2


def old_simulation(zeta, eps, gamma0, x0, n_iter, digits):
    """Baseline: the previous closed-form loop (trig/Cardano per step)."""
    bits = mpmath.libmp.dps_to_prec(digits)
    with gmpy2.context(gmpy2.get_context(), precision=bits + 16):
        z, e, g0 = (gmpy2.mpfr(str(v)) for v in (zeta, eps, gamma0))
        xn = gmpy2.mpfr(str(x0))
        out = [xn]
        for n in range(1, n_iter + 1):
            xn = gmpy2.mpfr(_old_G(xn, g0 + n * e, z), bits)
            out.append(xn)
    return out


def _mul(a, b, L):
    """Cauchy product of two batches of series, truncated to length L."""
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
    out = a[:, r:r + n] * comb[r][:n]
    return out


def _binomial_series(alpha, L, one):
    """Coefficients of (1 + t)^alpha, t-power series of length L."""
    c = [one]
    for m in range(1, L):
        c.append(c[-1] * (alpha - (m - 1)) / m)
    return c


def old_perturbation_taylor(gamma, zeta, order):
    """Taylor coefficients of the perturbation terms φ_i around each γ.

    Parameters
    ----------
    gamma : float, array_like, or mpmath.mpf (or object array of them)
        Points γ in (0, 1).
    zeta : float or mpmath.mpf
        Embouchure parameter ζ in (0, 1).
    order : int
        Highest order K >= 0.

    Returns
    -------
    list of ndarray
        ``phi[i][:, m] = φ_i^{(m)}(γ)/m!`` for ``m = 0 … K-i``.
    """
    K = int(order)
    mp = isinstance(gamma, mpmath.mpf) or isinstance(zeta, mpmath.mpf)
    if mp:
        g = np.atleast_1d(np.array(gamma, dtype=object)).ravel()
        g = np.array([mpmath.mpf(v) for v in g], dtype=object)
        one = mpmath.mpf(1)
        zeta = mpmath.mpf(zeta)
        sqrt = np.vectorize(mpmath.sqrt, otypes=[object])
    else:
        g = np.atleast_1d(np.asarray(gamma, dtype=float)).ravel()
        one = 1.0
        zeta = float(zeta)
        sqrt = np.sqrt
    N, L = g.size, K + 1
    dtype = object if mp else float
    comb = [np.array([one * math.comb(s + r, r) for s in range(L)], dtype=dtype)
            for r in range(L)]
    # Δ_0 = γ + h ; S_0 = sqrt(γ + h) ; inv2S0 = 1 / (2 S_0)
    sg = sqrt(g)
    bh = _binomial_series(one / 2, L, one)
    bm = _binomial_series(-one / 2, L, one)
    ginv = one / g
    powg = np.empty((N, L), dtype=dtype)
    powg[:, 0] = one
    for m in range(1, L):
        powg[:, m] = powg[:, m - 1] * ginv
    S0 = (sg[:, None] * powg) * np.array(bh, dtype=dtype)
    inv2S0 = ((one / (2 * sg))[:, None] * powg) * np.array(bm, dtype=dtype)
    D0 = np.zeros((N, L), dtype=dtype)
    D0[:] = 0 * one
    D0[:, 0] = g
    if L > 1:
        D0[:, 1] = one
    Phi, Delta, S = [], [D0], [S0]
    R0 = zeta * (S0 - _mul(D0, S0, L))
    Phi.append(R0 / 2)
    for i in range(1, K + 1):
        Li = L - i
        # P_i = - Σ_{j<i} (-1)^{i-j} D_{i-j} Φ_j
        P = np.zeros((N, Li), dtype=dtype)
        P[:] = 0 * one
        for j in range(i):
            r = i - j
            P -= (-1) ** r * _deriv(Phi[j], r, Li, comb)
        Delta.append(-P)
        # S_i = (Δ_i - Σ_{a=1}^{i-1} S_a S_{i-a}) / (2 S_0)
        acc = Delta[i].copy()
        for a in range(1, i):
            acc -= _mul(S[a], S[i - a], Li)
        S.append(_mul(acc, inv2S0, Li))
        # R_i = ζ (S_i - Σ_{a=0}^{i} Δ_a S_{i-a})
        DS = np.zeros((N, Li), dtype=dtype)
        DS[:] = 0 * one
        for a in range(0, i + 1):
            DS += _mul(Delta[a], S[i - a], Li)
        R = zeta * (S[i][:, :Li] - DS)
        Phi.append((R + P) / 2)
    return Phi



# --------------------------------------------------------------------------
# the lossless series kernel as it was before it became general in λ
# (clarinet_core.theory.invariant._taylor_kernel at λ = 1 only), verbatim: the
# baseline of the series rows at λ = 1 and λ < 1
# --------------------------------------------------------------------------
def _lossless_conv_sum(X, Y, n, out, sign=1):
    """out[:, :n] += sign Σ_a (X_a * Y_a) truncated to n coefficients.

    X, Y: (A, N, >=n) stacks of jets (A may be 0)."""
    if X.shape[0] == 0:
        return out
    for k in range(n):
        m = n - k
        out[:, k:n] += sign * np.einsum("an,anm->nm", X[:, :, k], Y[:, :, :m])
    return out


def lossless_taylor_kernel(g, zeta, K, one):
    """Jets φ_i(γ + γt), i = 0..K, at every point of the 1-D array ``g``.

    ``one`` is 1 in the number type (float or gmpy2.mpfr); object arrays of
    mpfr numbers work unchanged (gmpy2's thread-local precision applies).
    Returns Phi (K+1, N, K+1) with Phi[i, :, m] the t-coefficient m of φ_i.
    """
    N, L = g.size, K + 1
    obj = not isinstance(one, float)
    dtype = object if obj else float
    zero = 0 * one

    def zeros(*shape):
        z = np.empty(shape, dtype=dtype)
        z[...] = zero
        return z

    def binom(alpha):
        c = [one]
        for m in range(1, L):
            c.append(c[-1] * (alpha - (m - 1)) / m)
        return np.array(c, dtype=dtype)

    sqrt = np.vectorize(lambda v: v.__class__(1) * gmpy2.sqrt(v), otypes=[object]) \
        if obj else np.sqrt
    sg = sqrt(g)
    ginv = one / g
    S = zeros(L, N, L)
    D = zeros(L, N, L)
    Phi = zeros(L, N, L)
    S[0] = sg[:, None] * binom(one / 2)[None, :]
    inv2S0 = (one / (2 * sg))[:, None] * binom(-one / 2)[None, :]
    D[0, :, 0] = g
    if L > 1:
        D[0, :, 1] = g                         # Δ_0 = γ + h = γ(1 + t)
    # Φ_0 = R_0/2, R_0 = ζ (S_0 - Δ_0 S_0)
    DS0 = g[:, None] * S[0]
    DS0[:, 1:] += g[:, None] * S[0][:, :-1]
    Phi[0] = zeta * (S[0] - DS0) / 2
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
        Delta_i = -P
        D[i, :, :Li] = Delta_i
        # S_i = (Δ_i - Σ_{a=1}^{i-1} S_a S_{i-a}) / (2 S_0), using symmetry
        acc = Delta_i.copy()
        h = (i - 1) // 2
        if h:
            _lossless_conv_sum(S[1:h + 1], S[i - 1:i - 1 - h:-1], Li, acc, -2)
        if i % 2 == 0:
            _lossless_conv_sum(S[i // 2:i // 2 + 1], S[i // 2:i // 2 + 1], Li, acc, -1)
        Si = zeros(N, Li)
        _lossless_conv_sum(acc[None], inv2S0[None], Li, Si)
        S[i, :, :Li] = Si
        # R_i = ζ (S_i - Σ_{a=0}^{i} Δ_a S_{i-a}); the a = 0 term is cheap
        DS = g[:, None] * Si
        DS[:, 1:] += g[:, None] * Si[:, :-1]
        _lossless_conv_sum(D[1:i + 1], S[i - 1::-1], Li, DS)
        Phi[i, :, :Li] = (zeta * (Si - DS) + P) / 2
    return Phi


def lossless_perturbation_terms(gamma, zeta, order):
    """φ_0(γ) … φ_K(γ) of float64 γ as the former public ``perturbation_terms``
    computed them (its validation, the lossless kernel above, the overflow
    check), so that the rows compare like with like."""
    from clarinet_core.numerics.arith import check_order, check_range, check_zeta, is_mp
    check_zeta(zeta)
    K = check_order(order)
    check_range("gamma", gamma, 0.0, 1.0, lo_open=True, hi_open=True)
    is_mp(gamma, zeta)
    g = np.atleast_1d(np.asarray(gamma, dtype=float)).ravel()
    with np.errstate(over="ignore", invalid="ignore"):
        Phi = lossless_taylor_kernel(g, float(zeta), K, 1.0)
    if not np.all(np.isfinite(Phi)):
        raise ValueError("the perturbation terms overflow float64")
    return [Phi[i, :, 0].copy() for i in range(K + 1)]



def row(name, seconds, baseline_name, baseline_seconds, target=""):
    ratio = baseline_seconds / seconds if seconds > 0 else float("inf")
    ROWS.append((name, seconds, baseline_name, baseline_seconds, ratio, target))
    print(f"  {name:<48s} {seconds * 1e3:10.1f} ms   vs {baseline_name:<34s}"
          f"{baseline_seconds * 1e3:10.1f} ms   x{ratio:7.2f}   {target}", flush=True)


def best_of(f, repeat=3):
    t = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        t.append(time.perf_counter() - t0)
    return min(t)


def naive_simulation(zeta, eps, gamma0, x0, n_iter, digits):
    """Baseline: each step solves p - F(p) = -2x with mpmath.findroot (bracketed)."""
    with mpmath.workdps(digits):
        z, e, g0 = (mpmath.mpf(str(v)) for v in (zeta, eps, gamma0))
        x = mpmath.mpf(str(x0))
        p = mpmath.mpf(0)
        out = [x]
        for n in range(1, n_iter + 1):
            g = g0 + n * e
            f = lambda q: q - cc.F(q, g, z) + 2 * x
            # p - F(p) is increasing: a bracket around the previous p always holds
            p = mpmath.findroot(f, (p - 1, p + 1), solver="anderson", verify=False)
            x = (p + cc.F(p, g, z)) / 2
            out.append(x)
    return out


def bench_precision(quick):
    print("1000 iterations at 200 digits (zeta=0.5, eps=1e-3, gamma0=0.1, x0=0.1)")
    ours = best_of(lambda: cc.simulate(0.5, 1e-3, 0.1, 0.1, 1000, digits=200), 5)
    prev = best_of(lambda: old_simulation(0.5, 1e-3, 0.1, 0.1, 1000, 200), 5)
    row("simulate(digits=200), 1000 steps", ours, "previous closed form per step", prev,
        f"target <= 25 ms: {'OK' if ours <= 0.025 else 'SLOW'}")
    _, x = cc.simulate(0.5, 1e-3, 0.1, 0.1, 1000, digits=200)
    _, x250 = cc.simulate(0.5, 1e-3, 0.1, 0.1, 1000, digits=250)
    old = old_simulation(0.5, 1e-3, 0.1, 0.1, 1000, 200)
    with mpmath.workdps(300):
        dold = max(abs(a - mpmath.mpf(int(b.as_mantissa_exp()[0])) *
                       mpmath.mpf(2) ** int(b.as_mantissa_exp()[1])) for a, b in zip(x, old))
        d250 = [abs(a - b) for a, b in zip(x, x250)]
    print(f"    max |ours - previous closed form| {mpmath.nstr(dold, 3)}; max |200 - 250 digits| "
          f"{mpmath.nstr(max(d250), 3)} over 1000 steps, {mpmath.nstr(max(d250[:400]), 3)} "
          "for n < 400 (below γ_st + 0.3: the dynamics amplifies rounding beyond)")
    n_base = 200 if quick else 1000
    base = best_of(lambda: naive_simulation(0.5, 1e-3, 0.1, 0.1, n_base, 200), 1)
    base *= 1000 / n_base
    _, x = cc.simulate(0.5, 1e-3, 0.1, 0.1, 200, digits=200)
    ref = naive_simulation(0.5, 1e-3, 0.1, 0.1, 200, 200)
    err = max(abs(a - b) for a, b in zip(x, ref))
    row("simulate(digits=200), 1000 steps", ours, "findroot per step" +
        (" (x5 of 200)" if quick else ""), base, "target x>=10")
    print(f"    max |closed form - findroot| over 200 steps: {mpmath.nstr(err, 3)}")


def bench_ensemble():
    print("float64 ensemble, 1000 runs x 1000 iterations (sigma=1e-4 on gamma)")
    ours = best_of(lambda: cc.simulate_ensemble(0.5, 1e-3, 0.0, 0.0, 1000, 1000,
                                                sigma=1e-4, seed=1))
    base = best_of(lambda: [cc.simulate(0.5, 1e-3, 0.0, 0.0, 1000, sigma=1e-4, seed=k)
                            for k in range(1000)], 1)
    row("simulate_ensemble 1000 x 1000", ours, "1000 scalar simulate() runs", base,
        "target <= 500 ms")


def bench_series():
    print("perturbation series (zeta=0.5), against the previous recursion")
    g = np.linspace(0.1, 0.95, 200)
    targets = {65: 0.100}
    for K in (8, 20, 65):
        t = best_of(lambda: cc.perturbation_terms(g, 0.5, K), 3)
        base = best_of(lambda: old_perturbation_taylor(g, 0.5, K), 1 if K == 65 else 3)
        tg = targets.get(K)
        row(f"K={K}, 200 gammas, float64", t, "previous recursion", base,
            "" if tg is None else f"target <= {tg * 1e3:.0f} ms: {'OK' if t <= tg else 'SLOW'}")
    with mpmath.workdps(40):
        gm, zm = mpmath.mpf("0.5"), mpmath.mpf("0.5")
        for K in (8, 20, 65):
            t = best_of(lambda: cc.perturbation_terms(gm, zm, K), 3 if K < 65 else 2)
            base = best_of(lambda: old_perturbation_taylor(gm, zm, K), 1)
            tg = 0.300 if K == 65 else None
            row(f"K={K}, one gamma, 40 digits", t, "previous recursion (mpmath)", base,
                "" if tg is None else f"target <= {tg * 1e3:.0f} ms: {'OK' if t <= tg else 'SLOW'}")
    # cost growth: K³ would give (65/20)³ = 34 from K = 20 to 65
    bench_series_lam()


def _interleaved(fs, repeat):
    """Best time of each function, the functions run in turn ``repeat`` times
    (so that a change of the machine's load affects all of them alike)."""
    best = [math.inf] * len(fs)
    for _ in range(repeat):
        for k, f in enumerate(fs):
            t0 = time.perf_counter()
            f()
            best[k] = min(best[k], time.perf_counter() - t0)
    return best


def bench_series_lam():
    """The series kernel general in λ against the lossless kernel it replaced
    (kept above, verbatim): λ = 1 must be as fast, λ = 0.95 within 1.5x."""
    print("perturbation series general in λ (zeta=0.5, 200 gammas, float64), against the "
          "lossless kernel it replaced; targets: λ = 1 x>=1, λ = 0.95 x>=0.67")
    print(f"    (load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores at the start)")
    g = np.linspace(0.1, 0.95, 200)
    try:
        from clarinet_core import losses as _losses
    except ImportError:                     # the older λ-general kernel, while it exists
        _losses = None
    for K in (8, 20, 40):
        rep = 15 if K < 40 else 9
        fs = [lambda: lossless_perturbation_terms(g, 0.5, K),
              lambda: cc.perturbation_terms(g, 0.5, K),
              lambda: cc.perturbation_terms(g, 0.5, K, lam=0.95)]
        base, t1, t95 = _interleaved(fs, rep)
        row(f"K={K}, 200 gammas, lam=1", t1, "lossless kernel (before)", base,
            f"target x>=1: {'OK' if t1 <= base * 1.05 else 'SLOW'} (5 % noise allowed)")
        row(f"K={K}, 200 gammas, lam=0.95", t95, "lossless kernel (before)", base,
            f"target x>=0.67: {'OK' if t95 <= 1.5 * base else 'SLOW'}")
        if _losses is not None:
            old = best_of(lambda: _losses.perturbation_taylor(g, 0.5, K, lam=0.95),
                          3 if K < 40 else 1)
            row(f"K={K}, 200 gammas, lam=0.95", t95, "losses.perturbation_taylor (before)", old)
    print(f"    (load average {os.getloadavg()[0]:.1f} at the end)")


#: targets of an explorer's update and of its image pipeline (issues 10 and 24)
SLIDER_TARGETS = {"analytic": 0.100, "simulation": 0.200}
IMAGE_TARGET = 0.020


def previous_png(fig, compress_level=1):
    """The image pipeline before the kept background: a full Agg draw of the
    figure and Pillow's PNG encoder (verbatim ``images.fast_png`` of then), the
    baseline of the image column, run on the same figure in the same run."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    canvas = fig.canvas if isinstance(fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)
    # without the glyph bitmaps the live figure's renderer keeps (an instance
    # attribute over RendererAgg.draw_text): the previous pipeline had none
    renderer = canvas.get_renderer()
    kept_texts = vars(renderer).pop("draw_text", None)
    try:
        canvas.draw()
    finally:
        if kept_texts is not None:
            renderer.draw_text = kept_texts
    im = Image.frombuffer("RGBA", canvas.get_width_height(), canvas.buffer_rgba(),
                          "raw", "RGBA", 0, 1)
    out = io.BytesIO()
    im.save(out, format="PNG", compress_level=compress_level)
    return out.getvalue()


def _clocks():
    return time.perf_counter(), time.process_time()


def _since(t):
    w, c = _clocks()
    return w - t[0], c - t[1]


def _ms(wc):
    """``wall ms (CPU ms)``."""
    return f"{wc[0] * 1e3:.0f} ({wc[1] * 1e3:.0f})"


def _ok(wc, target):
    """A figure meets its target when its CPU time does (wall-clock time on a
    shared machine measures the other processes too; both are printed)."""
    return "OK" if wc[1] <= target else "SLOW"


def _new_value_step(lf, kwargs):
    """(wall, CPU) seconds of a slider step to a value never seen before, and
    (wall, CPU) of its image pipeline (rendering and encoding): the
    parameters one step away, their data neither in the LiveFigure nor on disk
    (a fresh, empty cache directory for the call, so that an earlier run's
    results are not read); None when there is no numeric slider or the step
    leaves the domain.  CPU is the process's (no prefetch runs meanwhile;
    worker processes, if any, are not counted)."""
    import tempfile

    from clarinet_core.experiments.paths import CACHE_ENV

    step = _one_step(kwargs, 2)             # two steps: not the neighbour computed below
    if step is None or lf.cached(**step):
        return None
    old = os.environ.get(CACHE_ENV)
    # what the explorer shows at once when the data is slow: the nearest
    # picture computed so far, drawn anew here (in the explorer it is often the
    # one shown already, and then not drawn at all)
    near = lf.nearest(step)
    at_once = None
    if near is not None:
        t = _clocks()
        lf.png(**near)
        at_once = _since(t)
    with tempfile.TemporaryDirectory(prefix="bench-new-value-") as tmp:
        os.environ[CACHE_ENV] = tmp
        try:
            t = _clocks()
            lf.png(**step)
            took = _since(t)
            parts = lf.timings
            return took, (parts["png"], parts.get("png_cpu", math.nan)), at_once
        except (ValueError, TypeError):
            return None
        finally:
            if old is None:
                os.environ.pop(CACHE_ENV, None)
            else:
                os.environ[CACHE_ENV] = old


def bench_sliders(only=None):
    """Explorer updates as JupyterLab runs them (``clarinet_core.book.live.LiveFigure``:
    data apart from drawing and cached per parameter set, redrawn into the kept
    figure, rasterised over the kept background, PNG at ``LIVE_DPI``), against
    the former update (a new figure and ``savefig`` at 80 dpi, ``timed_update``).

    * initial picture: a new explorer's picture, drawn right after the chapter's
      static figure (as in the chapter: the static cell ran first, drawn inline
      at 100 dpi, and the experiments layer keeps its data), for information;
    * first: the first update after it (the first slider move, same data);
    * warm: a later update (best of 5);
    * step: one slider step away after its data was computed in the background
      (the explorer prefetches the neighbours on the slider);
    * new value: a step to a value never seen before (data computed while the
      reader waits, no cache in memory or on disk); target as warm;
    * image: the image pipeline of the warm update (Agg rendering over the kept
      background + PNG encoding), target <= 20 ms, against the previous pipeline
      (full Agg draw + Pillow's encoder) run on the same figure in turn.

    Every time is printed as ``wall ms (CPU ms)``; targets are judged on CPU
    time (the wall-clock time of a shared machine counts the other processes).
    """
    print("explorer updates in JupyterLab (LiveFigure: kept figure, kept background, cached "
          f"data, PNG at {LIVE_DPI} dpi); targets: warm, step and new value <= 100 ms "
          "(analytic), <= 200 ms (simulation), first <= 2 x warm, image <= 20 ms")
    print(f"    (load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores at the start; "
          "times are wall-clock (CPU), targets judged on CPU)")
    import clarinet_core.book.figures as figs
    table = []
    for modname in figs.MODULES + figs.BEYOND_MODULES:
        mod = importlib.import_module(f"clarinet_core.book.figures.{modname}")
        for case in getattr(mod, "BENCHMARK_CASES", []):
            name, func, kwargs, kind = case
            if only and not any(o.lower() in name.lower() for o in only):
                continue
            target = SLIDER_TARGETS[kind]
            old = min(timed_update(func, **kwargs) for _ in range(2))
            fig = func(**kwargs)                   # the chapter's static figure, inline
            fig.savefig(io.BytesIO(), format="png", dpi=100, bbox_inches="tight")
            plt.close(fig)
            lf = LiveFigure(func)
            initial = _timed_png(lf, kwargs)      # the explorer appears
            first = _timed_png(lf, kwargs)        # the first slider move
            warms, befores = [], []
            for _ in range(5):                    # in turn: both see the same load
                warms.append(_timed_png(lf, kwargs))
                if lf.fig is not None:
                    t = _clocks()
                    previous_png(lf.fig)
                    befores.append(_since(t))
            warm = min(warms, key=lambda t: t[1])
            parts = warm[2]
            image = (parts["png"], parts.get("png_cpu", math.nan))
            before = min(befores, key=lambda t: t[1]) if befores else (math.nan, math.nan)
            ok = warm[1] <= target and first[1] <= 2 * warm[1]
            row(f"{name} [{kind}]", warm[0], "new figure + savefig (before)", old,
                f"first {first[0] * 1e3:.0f} ms; target warm <= {target * 1e3:.0f} ms, "
                f"first <= 2x warm: {'OK' if ok else 'SLOW'}")
            new = _new_value_step(lf, kwargs)
            new, new_image, at_once = new if new else (None, None, None)
            step = None
            back = _one_step(kwargs, -1)
            if back is not None:
                # as the explorer does: the neighbour's data computed in the
                # background while the reader looks at the picture, then the step
                try:
                    lf.png(**kwargs)
                    t0 = time.perf_counter()
                    thread = lf.prefetch([back])
                    if thread is not None:
                        thread.join()
                    pre = time.perf_counter() - t0
                    t = _clocks()
                    lf.png(**back)
                    step = _since(t)
                    print(f"  {name + ' [' + kind + '] step':<50s}{step[0] * 1e3:9.1f} ms   "
                          f"after the neighbour's data in the background ({pre * 1e3:.0f} ms); "
                          f"CPU {step[1] * 1e3:.0f} ms, target <= {target * 1e3:.0f} ms: "
                          f"{_ok(step, target)}", flush=True)
                except (ValueError, TypeError):
                    step = None
            print(f"    warm: data {parts['data'] * 1e3:.1f} ms, drawing {parts['plot'] * 1e3:.1f} ms, "
                  f"png {parts['png'] * 1e3:.1f} ms (render {parts.get('render', 0) * 1e3:.1f}, "
                  f"encode {parts.get('encode', 0) * 1e3:.1f}; CPU {warm[1] * 1e3:.0f} ms); "
                  f"initial picture {initial[0] * 1e3:.0f} ms"
                  + (f"; new value {_ms(new)} ms, target <= {target * 1e3:.0f} ms: "
                     f"{_ok(new, target)}" if new else "")
                  + f"; image {_ms(image)} ms, target <= {IMAGE_TARGET * 1e3:.0f} ms: "
                  f"{_ok(image, IMAGE_TARGET)} (before: {_ms(before)} ms)", flush=True)
            table.append((name, kind, warm[:2], step, new, at_once, image, new_image, before))
    _slider_table(table)
    print(f"    (load average {os.getloadavg()[0]:.1f} at the end)")


def _slider_table(table):
    """The explorer columns side by side: warm (cached), step after the prefetch,
    step to a new value, image pipeline, each ``wall (CPU)`` ms with its target."""
    print()
    print(f"  {'explorer':<52s}{'warm':>11s}{'step':>11s}{'new value':>11s}{'at once':>11s}"
          f"  {'target':<9s}{'image':>9s}  {'target':<9s}{'image new':>11s}{'image before':>14s}")
    for name, kind, warm, step, new, at_once, image, new_image, before in table:
        target = SLIDER_TARGETS[kind]
        cells = [_ms(v) if v else "-" for v in (warm, step, new, at_once)]
        # a step to a new value answers at once with the nearest picture when
        # the explorer refines it in the background: that time is the one judged
        answer = at_once if at_once is not None else new
        verdict = ("OK" if all(v is None or v[1] <= target for v in (warm, step, answer))
                   else "SLOW")
        print(f"  {name[:51] + ' ' + kind[0]:<52s}{cells[0]:>11s}{cells[1]:>11s}{cells[2]:>11s}"
              f"{cells[3]:>11s}  "
              f"{'<=' + str(round(target * 1e3)):<5s}{verdict:<4s}{_ms(image):>9s}  "
              f"{'<=20':<5s}{_ok(image, IMAGE_TARGET):<4s}"
              f"{_ms(new_image) if new_image else '-':>11s}{_ms(before):>14s}", flush=True)
    print("  (new value: the exact picture of a value never computed, from the background\n"
          "   thread; at once: the nearest picture computed so far, which the explorer shows\n"
          "   meanwhile (drawn anew here; in the explorer it is most often the picture shown\n"
          "   already); the verdict judges warm, step and at once)\n"
          "  (ms, wall-clock (CPU); a = analytic, s = simulation; targets judged on CPU; image:\n"
          "   the warm update's rendering + PNG; image new: that of the new value's step (its\n"
          "   axes may have moved: background drawn anew); image before: full Agg draw + Pillow\n"
          "   on the same figure)")


def _timed_png(lf, kwargs):
    """(wall seconds, CPU seconds, parts) of one ``LiveFigure.png`` call."""
    t0, c0 = time.perf_counter(), time.process_time()
    lf.png(**kwargs)
    return time.perf_counter() - t0, time.process_time() - c0, dict(lf.timings)


def _one_step(kwargs, direction=1):
    """The parameters with the first numeric one moved by about ``direction``
    slider steps (1 up, -1 down, 2 two steps up)."""
    for k, v in kwargs.items():
        if isinstance(v, bool):
            continue
        if isinstance(v, int):
            return {**kwargs, k: v + 5 * direction}
        if isinstance(v, float):
            return {**kwargs, k: v * 1.05 ** direction if k in ("eps", "sigma")
                    else round(v + 0.01 * direction, 6)}
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="shorter baselines")
    ap.add_argument("--only", choices=["precision", "ensemble", "series", "series_lam",
                                       "sliders"])
    ap.add_argument("--case", action="append", metavar="TEXT",
                    help="only the explorers whose name contains TEXT (repeatable)")
    args = ap.parse_args()
    print(f"{'case':<50s}{'ours':>12s}      {'baseline':<34s}{'':>10s}     ratio")
    jobs = {"precision": lambda: bench_precision(args.quick), "ensemble": bench_ensemble,
            "series": bench_series, "series_lam": bench_series_lam,
            "sliders": lambda: bench_sliders(args.case)}
    for k, f in jobs.items():
        if args.only in (None, k):
            f()


if __name__ == "__main__":
    main()
