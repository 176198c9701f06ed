"""Tests of clarinet_core.figures.appendix_figs (Figs. icterms, series, transient, noise ensemble)."""
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pytest

import clarinet_core as cc
from clarinet_core import claims as C
from clarinet_core.figures import appendix_figs as A


def teardown_function(_):
    plt.close("all")


def test_icterms_four_panels_four_zetas():
    fig = A.fig_icterms()
    axes = fig.axes
    assert len(axes) == 4
    assert all(len(ax.get_lines()) == 4 + 2 for ax in axes)   # 4 ζ + 2 marker lines


def test_icterms_curve_is_symlog_of_perturbation_term():
    fig = A.fig_icterms()
    line = fig.axes[1].get_lines()[1]                          # φ_2, ζ = 0.4
    g = line.get_xdata()
    phi2 = cc.perturbation_terms(g, 0.4, 2)[2]                 # App. B recursion
    expected = np.sign(phi2) * np.log10(1 + np.abs(phi2) / A.LINTHRESH)
    assert np.allclose(line.get_ydata(), expected)
    assert fig.axes[0].get_xscale() == "log"


def test_icterms_explorer_adds_highlighted_curve():
    fig = A.fig_icterms(zeta=0.5)
    assert len(fig.axes[0].get_lines()) == 5 + 2


def test_icterms_bad_zeta():
    with pytest.raises(ValueError, match="zeta"):
        A.fig_icterms(zeta=1.5)


def test_series_terms_data():
    fig = A.fig_series_terms(order=30, eps_values=(0.1, 0.01))
    ax = fig.axes[0]
    line = ax.get_lines()[0]
    t = cc.perturbation_terms(0.5, 0.5, 30)
    assert np.allclose(line.get_ydata(), np.abs(np.array(t, float)) * 0.1 ** np.arange(31))
    assert ax.get_yscale() == "log"


def test_transient_figure_points_equal_claims_data():
    fig = A.fig_transient_vs_eps()
    r = C._transient_cached()
    lines = fig.axes[0].get_lines()
    assert len(lines) == 3
    assert np.array_equal(lines[0].get_ydata(), r["observed"])
    assert np.array_equal(lines[2].get_ydata(), r["M"])


def test_noise_ensemble_rms_line():
    fig = A.fig_noise_ensemble()
    ax = fig.axes[0]
    ens = C.noise_ensemble()
    rms = ax.get_lines()[0].get_ydata()
    assert np.allclose(rms, ens["rms"])
    # √B line = exp(log_B_simplified/2) above γ_st (Eq. bngstwn1)
    b = ax.get_lines()[1]
    g = ens["gamma"][np.asarray(b.get_xdata(), int)]
    assert np.allclose(b.get_ydata(), np.exp(np.asarray(cc.log_B_simplified(g, 0.5, 0.01, 1e-4)) / 2))
    assert ax.get_yscale() == "log"


def test_noise_ensemble_bad_noise_on():
    with pytest.raises(ValueError, match="noise_on"):
        A.fig_noise_ensemble(noise_on="y")


def test_benchmark_cases_render():
    for name, f, kw, kind in A.BENCHMARK_CASES:
        assert kind in ("analytic", "simulation")
        assert f(**kw).axes
