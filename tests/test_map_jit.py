"""Tests of clarinet_core.model._map_jit, the compiled float64 map G and the
continuation sweep of ``static_bifurcation(..., continuation=True)``.

The reference is the Python scalar map ``raman._G_scalar`` on floats (the map
the compiled one is a port of) and, for the sweep, the Python loop that
``static_bifurcation`` ran before it called the compiled one (copied below).
Every comparison is bit for bit: ``==`` and the float64 bit patterns.
"""
import math

import numba
import numpy as np
import pytest

from clarinet_core.model import _map_jit as mj
from clarinet_core.model.raman import _TINY_E, _G_scalar, _e_lossy
from clarinet_core.theory.fixed_point import fixed_point, static_bifurcation

GAMMAS = [0.0, 1e-300, 1e-12, 0.01, 0.02, 0.1, 1 / 3, 0.42,
          np.nextafter(0.5, 0.0), 0.5, np.nextafter(0.5, 1.0), 0.77,
          np.nextafter(1.0, 0.0), 1.0, np.nextafter(1.0, 2.0), 1.3, 2.5, 4.0,
          9.999, 10.0]
ZETAS = [1e-6, 1e-3, 0.05, 0.2, 0.5, 0.8, 0.99]
#: λ of the Python map: None (λ = 1, NaN in the compiled one), 1.0 given as
#: a number (then _e_lossy may recompute e), and lossy values
LAMS = [None, 1.0, 0.999, 0.95, 0.9, 0.5, 0.1]


def _as_nan(lam):
    return math.nan if lam is None else lam


def _near(v, lo=-4, hi=4):
    """v and its float64 neighbours, lo..hi units in the last place away."""
    out = [v]
    up = dn = v
    for _ in range(hi):
        up = float(np.nextafter(up, math.inf))
        out.append(up)
    for _ in range(-lo):
        dn = float(np.nextafter(dn, -math.inf))
        out.append(dn)
    return out


def _xs(gamma, lam, rng):
    """x values for one (γ, λ): around the boundaries of the branches (c = -2λx
    equal to γ - 1: reed closing; γ - 0.5: the open-reed solver switching to
    δ = 1 - X; γ: zero flow, where e is tiny and _e_lossy recomputes it),
    relative offsets from them, a spread over [-5, 5] and huge values."""
    la = 1.0 if lam is None else lam
    xs = []
    for e in (1.0, 0.5, 0.0):
        b = (e - gamma) / (2 * la)          # c = γ - e
        xs += _near(b)
        for r in (1e-15, 1e-12, 1e-9, 1e-6, 1e-3, 0.1):
            xs += [b + r * (abs(b) + 1e-3), b - r * (abs(b) + 1e-3)]
    xs += [0.0, -0.0, 1e-300, -1e-300, 1e3, -1e3, 1e10, -1e10, 1e100, -1e100,
           1e289, -1e289, 1e300, -1e300]
    xs += list(rng.uniform(-5.0, 5.0, 20))
    return [float(v) for v in xs]


def _inputs():
    rng = np.random.default_rng(20240501)
    rows = []
    for g in GAMMAS:
        for lam in LAMS:
            xs = _xs(float(g), lam, rng)
            for z in ZETAS:
                rows += [(x, float(g), z, lam) for x in xs]
    # and random triples over the whole domain
    for lam in LAMS:
        for x, g, z in zip(rng.uniform(-3, 3, 2000), rng.uniform(0, 10, 2000),
                           rng.uniform(1e-6, 0.99, 2000)):
            rows.append((float(x), float(g), float(z), lam))
    return rows


INPUTS = _inputs()


def _branch(x, g, z, lam):
    """Which code path of _G_scalar a float input takes."""
    y = -x if lam is None or lam == 1 else -lam * x
    c = 2 * y
    if c < g - 1:
        return "closed"
    tiny = lam is not None and abs(g - c) <= _TINY_E * abs(c) and abs(x) < 1e290
    e0 = _e_lossy(x, g, c, lam)
    if tiny and e0 != g - c:
        return "recomputed e"
    if e0 < 0:
        return "reverse"
    return "open top" if e0 > 0.5 else "open"


def _bits(values):
    return np.asarray(values, dtype=np.float64).view(np.uint64)


def test_the_inputs_reach_every_branch():
    # the set of the next test takes every path of the float64 map (counted
    # with the branch conditions of raman._G_scalar)
    seen = {}
    for row in INPUTS:
        b = _branch(*row)
        seen[b] = seen.get(b, 0) + 1
    assert set(seen) == {"closed", "open", "open top", "reverse", "recomputed e"}
    assert min(seen.values()) >= 50, seen


def test_compiled_map_equals_the_python_map_bit_for_bit():
    # expected: raman._G_scalar(x, γ, ζ, None, λ)[0], the Python float64 map
    ref = np.array([_G_scalar(x, g, z, None, lam)[0] for x, g, z, lam in INPUTS])
    got = np.array([mj._G(x, g, z, _as_nan(lam)) for x, g, z, lam in INPUTS])
    assert np.array_equal(_bits(got), _bits(ref))
    finite = np.isfinite(ref)
    assert finite.mean() > 0.99
    assert np.all(got[finite] == ref[finite])


def test_lambda_one_as_nan_is_the_python_none():
    # expected: _G_scalar with lam=None (the continuation passes λ = 1 so)
    for x, g, z in [(0.1, 0.42, 0.5), (-0.21, 0.42, 0.5), (0.4, 0.3, 1e-6),
                    (-3.0, 2.5, 0.99), (0.6, 0.1, 0.2)]:
        ref = _G_scalar(x, g, z, None, None)[0]
        got = mj._G(x, g, z, math.nan)
        assert np.float64(got).tobytes() == np.float64(ref).tobytes()


@numba.njit
def _cbrt_all(v):
    out = np.empty_like(v)
    for i in range(v.size):
        out[i] = mj._cbrt(v[i])
    return out


def test_compiled_cube_root_is_math_cbrt():
    # expected: math.cbrt (the C library's cbrt), bit for bit, over 300
    # decades and around 1 (the starts of the reverse-flow solver use it)
    rng = np.random.default_rng(7)
    v = np.concatenate([np.exp(rng.uniform(-690, 690, 200_000)), rng.random(100_000),
                        1 + rng.uniform(-1e-6, 1e-6, 10_000), [0.0, 1.0, 8.0, 27.0]])
    ref = np.array([math.cbrt(a) for a in v])
    assert np.array_equal(_bits(_cbrt_all(v)), _bits(ref))


def _python_loop(gamma, zeta, n_transient, n_keep, lam=1.0, x0=None):
    """static_bifurcation(..., continuation=True) before the compiled loop
    (its loop verbatim, with the Python scalar map)."""
    g = np.atleast_1d(np.asarray(gamma, float))
    z, la = float(zeta), float(lam)
    lam_arg = None if la == 1 else la
    out = np.empty((g.size, n_keep))
    x = (float(fixed_point(min(g[0], 1.0), z, lam=la)) + 1e-3 if x0 is None
         else float(x0))
    for i, gi in enumerate(g):
        x = x + 1e-3
        for _ in range(n_transient):
            x = _G_scalar(x, float(gi), z, None, lam_arg)[0]
        for k in range(n_keep):
            x = _G_scalar(x, float(gi), z, None, lam_arg)[0]
            out[i, k] = x
    return out


@pytest.mark.parametrize("lam", [0.95, 1.0])
@pytest.mark.parametrize("zeta", [0.5, 0.2])
def test_continuation_equals_the_python_loop_on_the_losses_grid(zeta, lam):
    # expected: the previous Python loop (_python_loop), on the grid of
    # experiments.cases.losses.lossy_dyn_bif (120 γ in [0.02, 1], 600 + 4 steps)
    gs = np.linspace(0.02, 1.0, 120)
    ref = _python_loop(gs, zeta, 600, 4, lam=lam)
    got = static_bifurcation(gs, zeta, n_transient=600, n_keep=4, lam=lam,
                             continuation=True)
    assert got.shape == ref.shape == (120, 4)
    assert np.array_equal(_bits(got), _bits(ref))


def test_continuation_equals_the_python_loop_on_the_static_diagram_grid():
    # expected: _python_loop on the grid of experiments.cases.losses.
    # lossy_static_diagram (250 γ in [0.01, 2.5], λ = 0.9, 800 + 4 steps),
    # which crosses the beating and the extinction of the oscillation
    g = np.linspace(0.01, 2.5, 250)
    ref = _python_loop(g, 0.5, 800, 4, lam=0.9)
    got = static_bifurcation(g, 0.5, n_transient=800, n_keep=4, lam=0.9,
                             continuation=True)
    assert np.array_equal(_bits(got), _bits(ref))


def test_continuation_from_a_given_start():
    # expected: _python_loop with the same x0 (the start is perturbed by 1e-3
    # before the first γ as before every other), a falling sweep, small ζ
    g = np.linspace(3.0, 0.0, 40)
    ref = _python_loop(g, 1e-3, 50, 3, lam=0.5, x0=-2.0)
    got = static_bifurcation(g, 1e-3, n_transient=50, n_keep=3, lam=0.5, x0=-2.0,
                             continuation=True)
    assert np.array_equal(_bits(got), _bits(ref))
