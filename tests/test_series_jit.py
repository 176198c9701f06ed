"""Tests of clarinet_core.theory._series_jit, the compiled float64 kernel of
the perturbation series.

The reference is the vectorised recursion run on gmpy2 numbers at 200 bits
(``invariant._taylor_kernel`` with mpfr inputs): another implementation of
the same recursion, in another arithmetic, rounded to float64 only at the end.
"""
import gmpy2
import numpy as np
import pytest

from clarinet_core.theory import _series_jit as sj
from clarinet_core.theory import invariant as inv

G = np.array([0.05, 0.2, 0.33, 1 / 3, 0.42, 0.6, 0.8, 0.95, 0.99])


def _reference(g, zeta, K, lam):
    with gmpy2.context(gmpy2.get_context(), precision=200):
        gr = np.array([gmpy2.mpfr(float(x)) for x in g], dtype=object)
        Phi = inv._taylor_kernel(gr, gmpy2.mpfr(zeta), K, gmpy2.mpfr(1),
                                 None if lam == 1 else gmpy2.mpfr(lam))
    return np.vectorize(float)(Phi)


@pytest.mark.parametrize("lam", [1.0, 0.95, 0.6])
@pytest.mark.parametrize("K", [0, 1, 2, 7, 15])
def test_kernel_matches_the_high_precision_recursion(K, lam):
    # rounding only: relative to the largest coefficient of each order φ_i
    # over the points, <= 1e-12 (the float64 cancellations of the recursion;
    # 200-bit reference)
    ref = _reference(G, 0.5, K, lam)
    got = inv._taylor_float(G, 0.5, K, lam)
    scale = np.max(np.abs(ref), axis=(1, 2), keepdims=True)
    assert np.max(np.abs(got - ref) / scale) < 1e-12


def test_every_point_is_independent_of_its_block():
    # the same γ alone, or as the 3rd of 11 (blocks of B padded), gives the
    # same coefficients bit for bit
    g = np.linspace(0.1, 0.9, 11)
    whole = sj._compute(g, 0.5, 6, None)
    alone = sj._compute(g[2:3], 0.5, 6, None)
    np.testing.assert_array_equal(whole[:, 2:3, :], alone)


def test_threads_give_the_same_numbers(monkeypatch):
    # the split between threads only distributes whole blocks
    g = np.linspace(0.1, 0.9, 40)
    monkeypatch.setattr(sj, "THREADS", 1)
    one = sj._compute(g, 0.5, 12, 0.9, inv._fixed_point_root(g, 0.1 / 1.9 * 0.5, 1.0))
    monkeypatch.setattr(sj, "THREADS", 2)
    monkeypatch.setattr(sj, "PARALLEL_WORK", 0)
    two = sj._compute(g, 0.5, 12, 0.9, inv._fixed_point_root(g, 0.1 / 1.9 * 0.5, 1.0))
    np.testing.assert_array_equal(one, two)


def test_no_points_gives_an_empty_table():
    assert sj._compute(np.array([]), 0.5, 3, None).shape == (4, 0, 4)
