"""Tests of clarinet_core.figures.example_figs (chapters 7–10)."""
import math

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.patches as mpatches
import numpy as np
import pytest

import clarinet_core as cc
from clarinet_core.figures import example_figs as ef

SIM06 = dict(zeta=0.5, eps=0.01, gamma0=1e-4, x0=0.5, gamma_M=0.6)
SIM09 = dict(zeta=0.5, eps=0.005, gamma0=1e-4, x0=0.5, gamma_M=0.9)
RED = matplotlib.colors.to_rgba(ef.COLORS["prediction"])


def _boxes(fig):
    return [p for p in fig.axes[0].patches if isinstance(p, mpatches.FancyBboxPatch)]


def test_fig_algo_has_all_boxes_of_the_flowchart():
    # start, Eq. 10, N_lin test, noise test, WfunctionPl, rec-noise, n = M test,
    # Eq. 14, Eq. 141, Eq. 1: ten boxes (Fig. algo, §4)
    fig = ef.fig_algo(highlight=False)
    assert len(_boxes(fig)) == 10
    texts = " ".join(t.get_text() for t in fig.axes[0].texts)
    for eq in ("Eq. 10", "WfunctionPl", "rec-noise", "Eq. 14", "Eq. 141", "Eq. 1)"):
        assert eq in texts
    plt.close(fig)


def test_fig_algo_highlights_eq141_for_sim06():
    # for Fig. sim06's parameters predict_envelope chooses Eq. 141 (article §5.1)
    fig = ef.fig_algo(**SIM06)
    red = [b for b in _boxes(fig) if np.allclose(b.get_edgecolor(), RED)]
    texts = [fig.axes[0].texts[i].get_text() for i in range(len(fig.axes[0].texts))]
    assert any("Eq. 141" in t for t in texts)
    # 8 boxes on the path: all but rec-noise and Eq. 14
    assert len(red) == 8
    plt.close(fig)


def test_fig_algo_without_highlight_has_no_red_box():
    fig = ef.fig_algo(highlight=False)
    assert not any(np.allclose(b.get_edgecolor(), RED) for b in _boxes(fig))
    plt.close(fig)


def test_fig_recipe_plots_predict_envelope():
    fig = ef.fig_recipe(**SIM06)
    p = cc.predict_envelope(**SIM06, digits=60)
    grow = fig.axes[0].get_lines()[1]            # w̃⁻ on N_lin..M
    assert np.allclose(grow.get_xdata(), p.n[p.N_lin:p.M + 1])
    assert np.allclose(grow.get_ydata(), p.log10_w[p.N_lin:p.M + 1])
    plt.close(fig)


def test_fig_sim06_panels_and_prediction_line():
    fig = ef.fig_sim06()
    a, b = fig.axes
    c = ef.interrupted_case(**SIM06, digits=60, order=8, reference="series")
    pred = [l for l in b.get_lines() if l.get_label().startswith("prediction")][0]
    n = pred.get_xdata().astype(int)
    assert np.allclose(pred.get_ydata(), c["pred"].log10_w[n])
    assert n.max() > c["M"]                      # static phase drawn after the jump
    dots = b.get_lines()[0]
    assert np.allclose(dots.get_ydata(), np.maximum(np.log10(c["w_series"]), -62))
    assert a.get_ylabel() == "$x_n$"
    plt.close(fig)


def test_sim06_takes_eq141_and_jumps_at_M():
    # §5.1: w̃⁻(γ_M) ≪ |φ - x*| ⇒ Eq. 141, and the actual envelope jumps at n = M
    c = ef.interrupted_case(**SIM06, digits=60, reference="series")
    assert c["pred"].static_branch == "eq141"
    w, M = c["w_series"], c["M"]
    assert math.log10(w[M + 1]) - math.log10(w[M]) > 4


def test_series_reference_mp_equals_float_series():
    # same 8-term series (Eq. invcurve_series) at 60 digits vs float64
    g, x = cc.simulate(0.5, 0.01, 1e-4, 0.5, 70, gamma_M=0.6, digits=30)
    ref = ef.series_reference_mp(0.5, 0.01, g, 0.6, 59, 30, 8)
    flt = cc.reference_curve(0.5, 0.01, 1e-4, 70, gamma_M=0.6, method="series")
    assert np.allclose(np.asarray(ref, float), flt, rtol=1e-12, atol=1e-15)


def test_actual_envelope_resolved_below_float64():
    # Eq. 4: the sim09 ramp reaches ~1e-26 (far below float64 rounding of x ~0.09)
    c = ef.interrupted_case(**SIM09, digits=60, reference="accurate")
    assert np.min(c["w_accurate"][20:150]) < 1e-22


def test_sim09_disagreement_disappears_with_accurate_reference():
    # article §5.2: the 10 < n < 130 disagreement is due to the 8-term reference
    c = ef.interrupted_case(**SIM09, digits=60, reference="both")
    n, lp = c["n"], c["pred"].log10_w
    win = (n > 10) & (n < 130)
    r_s = np.abs(np.log10(c["w_series"][win]) - lp[win]).max()
    r_a = np.abs(np.log10(c["w_accurate"][win]) - lp[win]).max()
    assert r_s > 3 and r_a < 1
    assert c["pred"].static_branch == "eq14"      # §5.2: w⁺_M from w̃⁻(γ_M)


def test_fig_sim09_both_references_drawn():
    fig = ef.fig_sim09()
    labels = [l.get_label() for l in fig.axes[1].get_lines()]
    assert sum("|x_n" in s for s in labels) == 2
    plt.close(fig)


def test_interrupted_case_rejects_bad_reference():
    with pytest.raises(ValueError, match="reference"):
        ef.interrupted_case(reference="exact")


def test_fig_sim_noise_plots_sqrtB_simplified():
    fig = ef.fig_sim_noise(n_runs=10)
    b = fig.axes[1]
    line = [l for l in b.get_lines() if "bngstwn1" in l.get_label()][0]
    n = line.get_xdata()
    y = line.get_ydata()
    g = 0.1 + 0.01 * n
    ok = np.isfinite(y)
    expected = np.asarray(cc.log_B_simplified(g[ok], 0.5, 0.01, 1e-4)) / 2 / math.log(10)
    assert np.allclose(y[ok], expected)
    assert np.all(g[ok] > cc.GAMMA_ST)             # drawn only where valid
    assert len(b.collections) >= 1                 # the ensemble band
    plt.close(fig)


def test_noisy_runs_seeded():
    a = ef.noisy_runs(n_runs=5, seed=3)[1]
    _, x = cc.simulate(0.5, 0.01, 0.1, 0.5, a.size - 1, sigma=1e-4, seed=3)
    assert np.array_equal(a, x)


def test_attack_audio_duration():
    # (M + n_plateau) iterations of τ = 2 l / c each (audio.py)
    au = ef.attack_audio(**SIM06, digits=30, n_plateau=100)
    M = cc.interruption_index(0.01, 1e-4, 0.6)
    from clarinet_core.audio import render_pressure, round_trip_time
    tau = round_trip_time()
    _, x = cc.simulate(0.5, 0.01, 1e-4, 0.5, M + 100, gamma_M=0.6, digits=30)
    n_samples = len(render_pressure(x))
    assert n_samples == int((M + 100) * tau * 22050)
    assert au.data[:4] == b"RIFF"                  # an embedded WAV


def test_benchmark_cases_declared():
    names = " ".join(c[0] for c in ef.BENCHMARK_CASES)
    for fig in ("algo", "sim06", "sim09", "sim-noise"):
        assert fig in names
    assert all(c[3] == "simulation" for c in ef.BENCHMARK_CASES)
