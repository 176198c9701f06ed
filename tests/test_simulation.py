"""Tests of clarinet_core.simulation."""
import mpmath
import numpy as np
import pytest

import clarinet_core as cc


def test_simulate_returns_n_plus_one_values():
    g, x = cc.simulate(0.5, 1e-2, 0.1, 0.5, 50)
    assert g.shape == x.shape == (51,)
    assert x[0] == 0.5


def test_simulate_is_the_map():
    g, x = cc.simulate(0.5, 1e-2, 0.1, 0.2, 30, gamma_M=0.3)
    np.testing.assert_allclose(x[1:], cc.G(x[:-1], g[1:], 0.5), atol=1e-15)


@pytest.mark.parametrize("digits", [12, 45, 200])
def test_simulate_at_article_precisions(digits):
    g, x = cc.simulate(0.5, 1e-3, 0.0, 0.0, 200, digits=digits)
    assert isinstance(x[-1], mpmath.mpf)
    # the mpmath run agrees with a 300-digit reference to ~10^-digits
    _, ref = cc.simulate(0.5, 1e-3, 0.0, 0.0, 200, digits=300)
    err = max(abs(a - b) for a, b in zip(x, ref))
    assert err < 10.0 ** (-digits + 3)


def test_precision_changes_the_dynamic_threshold():
    # §3.2: lower precision, earlier departure (Fig. dyn_bif_digramArtRecNo)
    n = {}
    for d in (12, 45):
        g, x = cc.simulate(0.5, 1e-3, 0.0, 0.0, 900, digits=d)
        w = np.array([abs(float(a) - float(cc.fixed_point(float(b), 0.5))) for a, b in zip(x, g)])
        n[d] = cc.threshold_iteration(w, 0.1)
    assert n[12] < n[45]


def test_noise_on_gamma_is_reproducible_and_changes_the_run():
    _, a = cc.simulate(0.5, 1e-2, 0.1, 0.5, 40, sigma=1e-4, seed=2)
    _, b = cc.simulate(0.5, 1e-2, 0.1, 0.5, 40, sigma=1e-4, seed=2)
    _, c = cc.simulate(0.5, 1e-2, 0.1, 0.5, 40)
    np.testing.assert_array_equal(a, b)
    assert np.abs(a - c).max() > 0


def test_ensemble_matches_single_runs_without_noise():
    g, X = cc.simulate_ensemble(0.5, 1e-2, 0.1, 0.5, 60, 4)
    _, x = cc.simulate(0.5, 1e-2, 0.1, 0.5, 60)
    np.testing.assert_allclose(X, np.tile(x, (4, 1)), atol=1e-13)


def test_iterate_constant_follows_eq_sol_stat():
    # Eq. sol_stat: x_n - x* ≈ w0 G'(x*)^n while small
    g, z, w0 = 0.42, 0.5, 1e-10
    xs = cc.fixed_point(g, z)
    x = cc.iterate_constant(xs + w0, g, z, 20)
    pred = w0 * cc.dG_fixed(g, z) ** np.arange(21)
    np.testing.assert_allclose(x - xs, pred, rtol=1e-4, atol=1e-15)
