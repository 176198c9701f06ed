"""Tests of clarinet_core.noise and clarinet_core.figures.noise_figs (chapter 6)."""
import math

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pytest

import clarinet_core as cc
from clarinet_core.noise import dG_dgamma, log_B_gamma_noise
from clarinet_core.figures import noise_figs
from clarinet_core.figures.noise_figs import fig_noise_AB, noise_ensemble_rms

Z, E, G0, X0, S = 0.5, 0.01, 0.1, 0.5, 1e-4


def test_dG_dgamma_vanishes_at_gamma_st():
    # x*(γ) = G(x*, γ) ⇒ dx*/dγ (1 - G') = ∂G/∂γ; at γ_st, G' = -1 (Eq. eqRec:GppF)
    # and dx*/dγ = 0 (x* = ζ(1-γ)√γ/2 is maximal at γ = 1/3), so ∂G/∂γ = 0.
    g = cc.GAMMA_ST
    assert abs(dG_dgamma(cc.fixed_point(g, Z), g, Z)) < 1e-8


def test_dG_dgamma_equals_2_dxstar_dgamma_elsewhere():
    # same identity away from γ_st: ∂G/∂γ = (1 - G'(x*)) dx*/dγ, with
    # dx*/dγ = ζ(1 - 3γ)/(4√γ) from Eq. phi0 and G' from Eq. eqRec:GppF.
    g = np.array([0.2, 0.45, 0.7])
    dxs = Z * (1 - 3 * g) / (4 * np.sqrt(g))
    expected = (1 - cc.dG_fixed(g, Z)) * dxs
    assert np.allclose(dG_dgamma(cc.fixed_point(g, Z), g, Z), expected, rtol=1e-6)


def test_dG_dgamma_rejects_gamma_out_of_range():
    with pytest.raises(ValueError, match="gamma"):
        dG_dgamma(0.1, 1.2, Z)


def test_B_gamma_below_B_by_weight():
    # B_γ is Eq. (bn) with the weight (∂G/∂γ)² <= max over the peak ≪ 1 inside:
    # past γ_st the ratio sqrt(B_γ/B) must be far below 1 and roughly constant.
    g = np.array([0.5, 0.6])
    r = np.exp((log_B_gamma_noise(g, Z, E, G0, S) - cc.log_B_integral(g, Z, E, G0, S)) / 2)
    assert np.all(r < 0.2) and abs(r[0] / r[1] - 1) < 0.05


def test_B_gamma_scales_as_sigma_squared():
    # B_γ ∝ σ² (definition)
    a = log_B_gamma_noise(0.5, Z, E, G0, 1e-4)
    b = log_B_gamma_noise(0.5, Z, E, G0, 1e-6)
    assert a - b == pytest.approx(2 * math.log(100.0), rel=1e-9)


def test_B_gamma_matches_gamma_noise_ensemble():
    # independent check: a seeded ensemble with noise on γ (the article's §5.3
    # simulation); its RMS distance agrees with sqrt(B_γ) within 30 %.
    N = 45
    g, rms = noise_ensemble_rms(Z, E, G0, X0, N, 400, S, 3, "gamma")
    k = int(np.argmin(abs(g - 0.45)))
    pred = math.exp(float(log_B_gamma_noise(g[k], Z, E, G0, S)) / 2)
    assert rms[k] / pred == pytest.approx(1.0, abs=0.3)


def test_B_matches_x_noise_ensemble_not_gamma_noise():
    # Eq. (bn) models noise on x: the x-noise ensemble is within 30 % of sqrt(B),
    # the γ-noise ensemble is more than 5x below it.
    N = 45
    k = 35  # γ = 0.45
    _, rx = noise_ensemble_rms(Z, E, G0, X0, N, 400, S, 3, "x")
    _, rg = noise_ensemble_rms(Z, E, G0, X0, N, 400, S, 3, "gamma")
    sB = math.exp(float(cc.log_B_integral(G0 + k * E, Z, E, G0, S)) / 2)
    assert rx[k] / sB == pytest.approx(1.0, abs=0.3)
    assert rg[k] / sB < 0.2


def _lines(fig):
    return fig.axes[0].get_lines()


def test_fig_noise_AB_number_of_curves_and_log_scale():
    fig = fig_noise_AB(n_runs=20)
    # √A, √B integral, erf, simplified, √B_γ, RMS x, RMS γ, plus the γ_st line
    assert len(_lines(fig)) == 8
    assert fig.axes[0].get_ylabel().startswith(r"$\log_{10}")
    plt.close(fig)


def test_fig_noise_AB_plots_log_B_integral():
    fig = fig_noise_AB(n_runs=20)
    line = _lines(fig)[1]                        # √B, full integral (Eq. bn)
    g = line.get_xdata()
    expected = np.asarray(cc.log_B_integral(g, Z, E, G0, S)) / 2 / math.log(10)
    assert np.allclose(line.get_ydata(), expected)
    plt.close(fig)


def test_fig_noise_AB_plots_ensemble_rms():
    fig = fig_noise_AB(n_runs=20, seed=5)
    line = _lines(fig)[6]                        # RMS, noise on γ
    N = len(line.get_xdata()) - 1
    _, rms = noise_ensemble_rms(Z, E, G0, X0, N, 20, S, 5, "gamma")
    assert np.allclose(line.get_ydata(), np.log10(rms))
    plt.close(fig)


def test_fig_noise_AB_rejects_bad_sigma():
    with pytest.raises(ValueError, match="sigma"):
        fig_noise_AB(sigma=0.0)


def test_benchmark_cases_declared():
    names = [c[0] for c in noise_figs.BENCHMARK_CASES]
    assert any("noise" in n for n in names)
    assert all(c[3] in ("analytic", "simulation") for c in noise_figs.BENCHMARK_CASES)
