"""Tests of clarinet_core.recipe (§4, Fig. algo)."""
import math

import numpy as np
import pytest

import clarinet_core as cc


@pytest.fixture(scope="module")
def sim06():
    return cc.predict_envelope(0.5, 0.01, 1e-4, 0.5, 0.6, digits=40)


def test_sim06_uses_eq141(sim06):
    # §5.1: w̃⁻(γ_M) ≪ |x* - φ|, so w⁺_M from Eq. 141
    assert sim06.static_branch == "eq141"
    assert sim06.w_plus_M == pytest.approx(abs(sim06.gap_M))


def test_sim06_explicit_iterations_few(sim06):
    # §4.1: "usually less than 5" explicit iterations; article's §5.1 uses 6
    assert 3 <= sim06.N_lin <= 6
    assert sim06.gamma[sim06.N_lin] > cc.gamma_ss(0.5)


def test_static_phase_is_geometric(sim06):
    # Eq. 1: log w̃⁺ grows by ln|G'(x*(γ_M))| per iteration
    d = np.diff(sim06.log_w[sim06.M + 1:])
    np.testing.assert_allclose(d, math.log(abs(cc.dG_fixed(0.6, 0.5))), rtol=1e-12)


def test_growing_phase_is_eq_WfunctionPl(sim06):
    p = sim06
    n = np.arange(p.N_lin, p.M + 1)
    ref = (p.log_w[p.N_lin] + (cc.I_tilde(p.gamma[n] + 0.01, 0.5) - cc.I_tilde(p.gamma[p.N_lin] + 0.01, 0.5)) / 0.01)
    np.testing.assert_allclose(p.log_w[n], ref, atol=1e-9)


def test_sim09_uses_eq14():
    # §5.2: w̃⁻(γ_M) larger than |φ - x*|, Eq. 14
    p = cc.predict_envelope(0.5, 0.005, 1e-4, 0.5, 0.9, digits=40)
    assert p.static_branch == "eq14"


def test_noise_branch_when_sigma_dominates():
    p = cc.predict_envelope(0.5, 0.01, 0.1, 0.5, 0.6, sigma=1e-4)
    assert p.growing_branch == "rec-noise"


def test_prediction_follows_simulation_sim06():
    # the predicted envelope tracks the actual one for N_lin < n < M; it runs
    # ahead of it ("slightly in advance", §5.1) by ~1 decade at most (measured 1.05)
    p = cc.predict_envelope(0.5, 0.01, 1e-4, 0.5, 0.6, digits=40)
    g, x = cc.simulate(0.5, 0.01, 1e-4, 0.5, p.n[-1], gamma_M=0.6, digits=40)
    ref = cc.reference_curve(0.5, 0.01, 1e-4, p.n[-1], gamma_M=0.6)
    w = cc.actual_envelope(x, ref)
    sl = slice(p.N_lin + 2, p.M)
    d = p.log10_w[sl] - np.log10(w[sl])
    assert d.max() < 1.5 and np.median(d) > 0


def test_threshold_iteration():
    assert cc.threshold_iteration([0, 0.05, 0.2, 0.01], 0.1) == 2
    assert cc.threshold_iteration([0, 0.05], 0.1) is None


def test_actual_envelope_keeps_the_precision_of_its_inputs():
    # 60-digit numbers differing by 1e-40: the difference must survive even
    # though mpmath's current precision is 15 digits
    import mpmath
    with mpmath.workdps(60):
        a = [mpmath.mpf("0.1") + mpmath.mpf("1e-40")]
        b = [mpmath.mpf("0.1")]
    assert cc.actual_envelope(a, b)[0] == pytest.approx(1e-40, rel=1e-10)


def test_series_reference_at_working_precision():
    # with digits, the 8-term reference is computed in mpmath, so amplitudes far
    # below 1e-16 are resolved (needed by Fig. sim09, w_min ~ 1e-26)
    import mpmath
    ref = cc.reference_curve(0.5, 0.005, 1e-4, 200, gamma_M=0.9, digits=40)
    assert isinstance(ref[100], mpmath.mpf) and isinstance(ref[-1], mpmath.mpf)
    f64 = cc.reference_curve(0.5, 0.005, 1e-4, 200, gamma_M=0.9)
    assert abs(float(ref[100]) - f64[100]) < 1e-15


def test_observed_threshold_first_macroscopic_iterate_after_gamma_st():
    # definition: first n with γ_n >= γ_st and |x_n - x*(γ_n)| > level
    g, x = cc.simulate(0.5, 1e-2, 0.1, 0.5, 80)
    n, g_n = cc.observed_threshold(g, x, 0.5, 0.1)
    w = np.abs(x - cc.fixed_point(g, 0.5))
    assert g[n] >= 1 / 3 and w[n] > 0.1 and g_n == pytest.approx(g[n])
    assert not np.any(w[(g >= 1 / 3) & (np.arange(g.size) < n)] > 0.1)


def test_observed_threshold_none_when_never_macroscopic():
    g, x = cc.simulate(0.5, 1e-3, 0.0, 0.0, 200)     # ends at γ = 0.2 < γ_st
    assert cc.observed_threshold(g, x, 0.5) == (None, None)
