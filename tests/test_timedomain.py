"""Tests of clarinet_core.experiments.openwind, the bridge to openwind.

The openwind runs here are short (a 0.5 m bore, coarse or medium meshes,
well under two seconds each) and bypass the on-disk cache, except in the
cache test which uses a temporary directory.
"""
import dataclasses
import math

import numpy as np
import pytest

import clarinet_core as cc
from clarinet_core.experiments import openwind as td
from clarinet_core.experiments import time_signals as ts

pytest.importorskip("openwind")


@pytest.fixture(autouse=True)
def _tmp_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("CLARINET_OPENWIND_CACHE", str(tmp_path / "cache"))


# --------------------------------------------------------------------------
# the correspondence formulas
# --------------------------------------------------------------------------
def test_round_trip_matches_first_resonance():
    # independent derivation: a lossless cylinder closed at the reed and open
    # at the far end resonates first at f1 = c/(4L), so 2L/c = 1/(2 f1);
    # f1 from openwind's frequency-domain solver (finite elements)
    f1 = td.effective_lambda(length=0.5, losses=False, radiation="perfectly_open")["f1"]
    assert td.round_trip_time(0.5) == pytest.approx(1 / (2 * f1), rel=2e-4)


def test_eps_per_round_trip_is_rate_times_2L_over_c():
    # ε = (dγ/dt)·2L/c; with c = 347.13 m/s (openwind, 25 °C, humidity 0.5,
    # close to 331.3·sqrt(1 + 25/273.15) = 346.1 m/s for dry air)
    c = td.sound_speed(25.0)
    assert c == pytest.approx(331.3 * math.sqrt(1 + 25 / 273.15), rel=5e-3)
    assert td.eps_from_rate(2.0, 0.5) == pytest.approx(2.0 * 2 * 0.5 / c, rel=1e-12)
    assert td.rate_from_eps(td.eps_from_rate(2.0, 0.5), 0.5) == pytest.approx(2.0)


def test_waves_are_eq3():
    # p = x + y, u = x - y (Eq. 3)
    x, y = ts.waves_from_pressure_flow([0.3, -0.1], [0.1, 0.5])
    np.testing.assert_allclose(x + y, [0.3, -0.1])
    np.testing.assert_allclose(x - y, [0.1, 0.5])


def test_bore_static_threshold_is_the_flip_condition():
    # independent derivation: linearising p - F(p) = -2λ x_{n-1},
    # x_n = (p + F(p))/2 about a static state with p* = 0 (no loss at zero
    # frequency, as in a real bore) gives δx_n = -λ(1+F')/(1-F') δx_{n-1};
    # the flip is where this factor is -1.  F'(0) by finite differences of cc.F.
    zeta, lam = 0.5, 0.9
    g = td.bore_static_threshold(zeta, lam)
    h = 1e-7
    dF = (cc.F(h, g, zeta) - cc.F(-h, g, zeta)) / (2 * h)
    assert lam * (1 + dF) / (1 - dF) == pytest.approx(1.0, abs=1e-7)
    assert td.bore_static_threshold(zeta, 1.0) == pytest.approx(1 / 3, abs=1e-14)


def test_map_signal_phase_is_the_articles_map():
    # phase s of the round trip follows simulate() with x0 = 0 and
    # γ0 -> γ0 - ε + ε s/τ (docstring of map_signal)
    zeta, eps, g0, tau, n_phase = 0.5, 0.01, 0.1, 1.0, 8
    t, g, x, p = ts.map_signal(zeta, eps, g0, 20.0, tau, n_phase=n_phase)
    i, n = 3, 15
    _, xs = cc.simulate(zeta, eps, g0 - eps + eps * i / n_phase, 0.0, n + 1)
    assert x[n * n_phase + i] == pytest.approx(xs[n + 1], abs=1e-13)
    assert p[n * n_phase + i] == pytest.approx(xs[n + 1] - xs[n], abs=1e-13)


# --------------------------------------------------------------------------
# onset and envelope
# --------------------------------------------------------------------------
def test_smooth_step_is_symmetric_and_flat_at_its_ends():
    # definition f(u)/(f(u)+f(1-u)), f(u) = exp(-1/u): S(u) + S(1-u) = 1, S(1/2) = 1/2,
    # and S(1e-2) = exp(-100)/(exp(-100)+exp(-1/0.99)) ~ 1e-43 (every derivative is 0 at u = 0)
    u = np.array([0.1, 0.3, 0.45])
    np.testing.assert_allclose(ts.smooth_step(u) + ts.smooth_step(1 - u), 1.0, rtol=0, atol=1e-15)
    assert ts.smooth_step(0.5) == pytest.approx(0.5, abs=1e-15)
    assert ts.smooth_step(1e-2) == pytest.approx(math.exp(-100) / (math.exp(-100) + math.exp(-1 / 0.99)))
    assert ts.smooth_step(-1.0) == 0.0 and ts.smooth_step(2.0) == 1.0


def test_ramp_gamma_is_the_linear_ramp_after_the_rise():
    # γ(t) = γ0 S(t/(rise τ)) + ε t/τ: 0 at t = 0, γ0 + ε t/τ once t >= rise τ
    tau, g0, eps = 2e-3, 0.1, 0.01
    t = np.array([0.1, 0.5, 3.0]) * tau
    np.testing.assert_allclose(ts.ramp_gamma(t, g0, eps, tau, rise=0.1), g0 + eps * t / tau,
                               rtol=0, atol=1e-15)
    assert ts.ramp_gamma(0.0, g0, eps, tau, rise=0.1) == 0.0
    assert ts.ramp_gamma(0.0, g0, eps, tau, rise=0.0) == g0


def test_openwinds_mouth_pressure_is_ramp_gamma_bit_for_bit():
    # the callback openwind calls at every step checks the rise once, then does
    # ramp_gamma's operations: the same γ(t), bit for bit, at every step of a run
    tau, g0, eps = 2.3e-3, 0.1, 0.005
    t = np.linspace(0.0, 40 * tau, 20_001)
    for rise in (0.0, 0.1):
        gamma = td._ramp(g0, eps, tau, rise)
        got = np.array([gamma(float(v)) for v in t])
        assert np.array_equal(got.view(np.uint64),
                              ts.ramp_gamma(t, g0, eps, tau, rise).view(np.uint64))
    with pytest.raises(ValueError, match="rise"):
        td._ramp(g0, eps, tau, -0.1)


def test_map_signal_rise_changes_only_the_first_phases_of_the_first_round_trip():
    # after the rise γ(t) is the step's: the phases s >= rise τ are the same map
    # iterations, the phases s < rise τ start from a lower γ
    n_phase, rise = 20, 0.1
    a = ts.map_signal(0.5, 0.01, 0.1, 30.0, 1.0, n_phase=n_phase)
    b = ts.map_signal(0.5, 0.01, 0.1, 30.0, 1.0, n_phase=n_phase, rise=rise)
    xa, xb = a[2].reshape(-1, n_phase), b[2].reshape(-1, n_phase)
    late = np.arange(n_phase) / n_phase >= rise
    np.testing.assert_array_equal(xa[:, late], xb[:, late])
    assert np.all(xa[0, ~late] != xb[0, ~late])


def test_high_frequency_ripple_finds_a_sine_on_a_slow_wave():
    # a period-doubled square wave (sign flip every round trip) on a slow drift, plus
    # 1e-6 at 50 kHz: the ripple is the sine, 50 kHz and 1e-6 within 10 % (the moving
    # average over W = τ/40 = 73 µs leaves A |1 - sinc(f W)|, 1.08e-6 here)
    tau, dt = 2.9e-3, 1e-6
    t = np.arange(0, 20 * tau, dt)
    k = np.floor(t / tau)
    slow = 0.01 * t / tau + 1e-3 * (-1.0) ** k
    v = slow + 1e-6 * np.sin(2 * np.pi * 50e3 * t)
    r = ts.high_frequency_ripple(t, v, tau, 0.1 + 0.01 * t / tau, at=0.15)
    assert r["amplitude"] == pytest.approx(1e-6, rel=0.1)
    assert r["frequency"] == pytest.approx(50e3, rel=0.01)
    assert ts.high_frequency_ripple(t, slow, tau, 0.1 + 0.01 * t / tau, at=0.15)["amplitude"] \
        < 1e-9


def test_onset_interpolates_the_crossing():
    t = np.arange(0, 10.0, 1.0)
    p = np.where(t < 5, 0.0, 1.0)            # jumps from 0 to 1 between t=4 and t=5
    t_on, g_on = ts.onset(t, p, 2 * t, tau=1.0, level=0.25, skip=0)
    assert t_on == pytest.approx(4.25)        # linear interpolation of |p|
    assert g_on == pytest.approx(8.5)


def test_onset_skips_the_start_up():
    t = np.arange(0, 10.0, 0.5)
    p = np.zeros_like(t)
    p[1] = 1.0                                # start-up spike in the first round trip
    assert math.isnan(ts.onset(t, p, t, tau=1.0, level=0.5, skip=2)[0])


def test_round_trip_envelope_takes_the_max_per_round_trip():
    t = np.arange(0, 3.0, 0.25)
    v = np.sin(7 * t)
    g, env = ts.round_trip_envelope(t, v, 1.0, t)
    np.testing.assert_allclose(env, [np.abs(v[k * 4:(k + 1) * 4]).max() for k in range(3)])
    np.testing.assert_allclose(g, [0.5, 1.5, 2.5])


# --------------------------------------------------------------------------
# openwind against the map
# --------------------------------------------------------------------------
def test_the_chapters_imports_do_not_import_openwind():
    # what a chapter's first cell imports (the named cases, the ledger) leaves
    # openwind unloaded: it costs about 2 s and only a simulation needs it
    import subprocess
    import sys
    code = ("import sys, clarinet_core, clarinet_core.experiments.cases, "
            "clarinet_core.book.claims; print('openwind' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["False"]


def test_version_and_reed_are_openwinds_own():
    # the metadata's version is the package's, and the reed is openwind's
    # WOODWIND_REED_SCALED (κ 0.35, 2700 Hz, Q 6: its source, Chabassier & Auvray)
    import openwind
    from openwind.technical import default_excitator_parameters as D
    assert td.OPENWIND_VERSION == openwind.__version__
    reed = {k: float(D.WOODWIND_REED_SCALED[k]) for k in ("kappa", "pulsation", "qfactor")}
    assert {**td.CLARINET_REED} == dict(td.CLARINET_REED) == reed
    assert td.CLARINET_REED["pulsation"] == pytest.approx(2 * math.pi * 2700)


def test_openwind_flow_sign_gives_the_lossless_reflection():
    # lossless, perfectly open bore: the incoming wave is the outgoing wave of
    # one round trip earlier with the opposite sign, y(t) = -x(t - τ)
    r = td.run(eps=0.01, gamma_end=0.45, l_ele=0.05, order=4, use_cache=False)
    tau = r.tau
    sel = r.t > 3 * tau
    back = np.interp(r.t[sel] - tau, r.t, r.x)
    assert np.median(np.abs(r.y[sel] + back)) < 1e-3


def test_quasi_static_reed_follows_F():
    # stiff, light, damped reed: u(t) = F(p(t), γ(t)) (Eq. nonlin_carac_2eq_ad)
    r = td.run(eps=0.01, gamma_end=0.45, l_ele=0.05, order=4, use_cache=False)
    sel = r.t > 3 * r.tau
    err = r.u[sel] - cc.F(r.p[sel], r.gamma[sel], 0.5)
    assert np.median(np.abs(err)) < 2e-3


def test_converged_lossless_onset_matches_the_map():
    # the ledger's tolerance, 0.005 in γ; at ε = 0.01 l_ele = 0.05, order = 4 is within
    # 1e-3 of the finest mesh (the chapter's table), at 0.2 s of computing
    eps, g0, g_end = 0.01, 0.1, 0.72
    r = td.run(eps=eps, gamma0=g0, gamma_end=g_end, l_ele=0.05, order=4, use_cache=False)
    t, g, x, p = ts.map_signal(0.5, eps, g0, r.params.duration, r.tau)
    g_map = ts.onset(t, p, g, r.tau)[1]
    assert abs(r.onset_gamma - g_map) < 0.005


def test_refining_the_mesh_reduces_the_difference():
    eps, g0, g_end = 0.01, 0.1, 0.72
    r_coarse = td.run(eps=eps, gamma0=g0, gamma_end=g_end, l_ele=0.1, order=4, use_cache=False)
    r_fine = td.run(eps=eps, gamma0=g0, gamma_end=g_end, l_ele=0.05, order=4, use_cache=False)
    t, g, x, p = ts.map_signal(0.5, eps, g0, r_fine.params.duration, r_fine.tau)
    g_map = ts.onset(t, p, g, r_fine.tau)[1]
    assert abs(r_fine.onset_gamma - g_map) < abs(r_coarse.onset_gamma - g_map)


def test_a_smooth_rise_leaves_less_ripple_than_a_step():
    # medium mesh, ε = 0.02: measured 3.4e-4 after a step, 3.1e-5 after the rise of
    # RISE_ROUND_TRIPS (the step's high frequencies stay in the bore)
    from clarinet_core.experiments.cases.openwind_comparison import _run_ripple
    kw = dict(eps=0.02, gamma_end=0.5, l_ele=0.05, order=4)
    step, rise = (td.run(rise=r, **kw) for r in (0.0, ts.RISE_ROUND_TRIPS))
    assert _run_ripple(rise, 0.3)["amplitude"] < 0.3 * _run_ripple(step, 0.3)["amplitude"]


def test_start_study_compares_a_step_with_the_convergence_runs():
    # openwind_start: its "rise" onsets are the convergence study's runs, its "step"
    # onsets runs with rise = 0 of the same mesh (coarse mesh, ε = 0.02: measured
    # 0.3967 after the rise, 0.3937 after the step, both finite)
    from clarinet_core.experiments import cases as X
    kw = dict(eps_values=(0.02,), meshes=("coarse",), gamma_end=0.4)
    st = X.openwind_start(at=0.3, **kw)
    conv = X.openwind_convergence(**kw)
    step = td.run(eps=0.02, gamma_end=0.4, rise=0.0, l_ele=0.1, order=4)
    [row] = st["rows"]
    assert math.isfinite(row["onset_rise"]) and math.isfinite(row["onset_step"])
    assert row["onset_rise"] == conv["rows"][0]["onset"]
    assert row["onset_step"] == step.onset_gamma
    assert conv["runs"][(0.02, "coarse")].params.rise == ts.RISE_ROUND_TRIPS
    # one mesh: no refinement step, and the ranges are that mesh's values
    summary = st["summary"][0.02]
    assert summary["last_step"] is None
    assert summary["ripple_step"] == (row["ripple_step"], row["ripple_step"])


def test_start_summary_reads_the_meshes_coarse_to_fine():
    # synthetic rows of three meshes; expected values by hand from the rows
    from clarinet_core.experiments.cases import openwind_comparison as OC
    rows = [{"onset_step": a, "onset_rise": b, "ripple_step": r, "freq_step": f,
             "ripple_rise": q}
            for a, b, r, f, q in [(0.6377, 0.6611, 2e-5, 41e3, 1e-9),
                                  (0.6450, 0.6613, 1e-5, 82e3, 5e-9),
                                  (0.6557, 0.6612, 8e-6, 84e3, 2e-9)]]
    s = OC._start_summary(rows, {"onset_step": 0.6597})
    assert s["onsets_step"] == [0.6377, 0.6450, 0.6557]
    assert s["last_step"] == pytest.approx(0.0107)          # 0.6557 - 0.6450
    assert s["step_minus_map"] == pytest.approx(-0.0040)    # 0.6557 - 0.6597
    assert s["rise_spread"] == pytest.approx(2e-4)          # 0.6613 - 0.6611
    assert s["step_minus_rise"] == pytest.approx(0.0234)    # |0.6377 - 0.6611|
    assert s["ripple_step"] == (8e-6, 2e-5)
    assert s["freq_step"] == (41e3, 84e3)
    assert s["ripple_rise"] == 5e-9
    assert s["ripple_step_squared"] == pytest.approx(6.4e-11)  # (8e-6)**2


# --------------------------------------------------------------------------
# cache and validation
# --------------------------------------------------------------------------
def test_cache_returns_the_same_run():
    kw = dict(eps=0.02, gamma_end=0.3, l_ele=0.1, order=4)
    a = td.run(**kw)
    b = td.run(**kw)
    assert not a.from_cache and b.from_cache
    np.testing.assert_array_equal(a.p, b.p)
    assert a.onset_gamma == b.onset_gamma or (math.isnan(a.onset_gamma)
                                              and math.isnan(b.onset_gamma))


def test_run_many_is_run_of_each_with_the_missing_runs_in_workers():
    # two short runs computed side by side in two worker processes, then read from
    # the store: the same signals, bit for bit, as run() in this process
    ps = [td.RunParams(eps=0.02, gamma_end=0.3, l_ele=0.1, order=4),
          td.RunParams(eps=0.02, gamma_end=0.3, l_ele=0.1, order=4, zeta=0.4)]
    many = td.run_many(ps + ps[:1], workers=2)
    assert all(m.from_cache for m in many)            # openwind ran in the workers
    for m, p in zip(many, ps + ps[:1]):
        r = td.run(p, use_cache=False)
        assert r.params == m.params
        np.testing.assert_array_equal(r.p, m.p)
        np.testing.assert_array_equal(r.env_w, m.env_w)


def _run_many_in(queue, ps):
    runs = td.run_many(ps, workers=2)
    queue.put([r.from_cache for r in runs])


def test_run_many_in_a_daemonic_process_runs_openwind_itself():
    # a worker of a multiprocessing pool (or of a Dask cluster) may not start
    # processes: the runs are computed in it, one after the other
    import multiprocessing

    ctx = multiprocessing.get_context("fork")
    queue = ctx.Queue()
    ps = [td.RunParams(eps=0.02, gamma_end=0.25, l_ele=0.1, order=4, zeta=z)
          for z in (0.4, 0.5)]
    proc = ctx.Process(target=_run_many_in, args=(queue, ps), daemon=True)
    proc.start()
    proc.join(timeout=120)
    assert proc.exitcode == 0
    assert queue.get(timeout=10) == [False, False]            # openwind ran in it


def test_run_many_names_a_bad_worker_count():
    with pytest.raises(ValueError, match="workers"):
        td.run_many([td.RunParams(l_ele=0.1, order=4)], workers=0)


def test_cache_key_depends_on_every_parameter():
    # the stored raw run is keyed by every field of RunParams and the openwind version
    key = td.openwind_raw.key
    base = td.RunParams()
    changed = dict(zeta=0.4, eps=0.02, gamma0=0.2, gamma_end=0.7, length=0.6, radius=0.008,
                   kappa=0.5, pulsation=1e4, qfactor=2.0, l_ele=0.1, order=6,
                   losses="diffrepr", radiation="unflanged", temperature=20.0, rise=0.1)
    assert set(changed) == {f.name for f in dataclasses.fields(base)}
    keys = {key(base)} | {key(dataclasses.replace(base, **{k: v})) for k, v in changed.items()}
    assert len(keys) == 1 + len(changed)
    assert key(base, openwind_version="0.0") != key(base)


@pytest.mark.parametrize("kw, name", [
    ({"zeta": 1.2}, "zeta"), ({"eps": 0.0}, "eps"), ({"gamma_end": 0.05}, "gamma_end"),
    ({"order": 0}, "order"), ({"losses": True}, "losses"), ({"radiation": "open"}, "radiation"),
    ({"l_ele": 5.0}, "l_ele"), ({"qfactor": -1.0}, "qfactor"), ({"rise": -0.1}, "rise"),
    ({"rise": 0.6}, "rise")])
def test_bad_parameters_are_named(kw, name):
    with pytest.raises(ValueError, match=name):
        td.RunParams(**kw).validate()


# --------------------------------------------------------------------------
# figures of the chapter (small data sets)
# --------------------------------------------------------------------------
def test_convergence_plots_return_fig_and_ax():
    import matplotlib.pyplot as plt
    from clarinet_core.book.figures import timedomain_figs as F
    data = F.convergence_data(eps_values=(0.02,), meshes=("coarse",), gamma_end=0.4)
    for plot in (lambda: F.plot_convergence_envelopes(data, 0.02), lambda: F.plot_onset_vs_mesh(data)):
        fig, ax = plot()
        assert ax.figure is fig and ax.has_data()
        plt.close(fig)
    _, ax = plt.subplots()
    fig, ax2 = F.plot_attack(data["runs"][(0.02, "coarse")], data["maps"][0.02], ax=ax)
    assert ax2 is ax
    plt.close(fig)


def test_bore_params_names_a_bad_effect():
    from clarinet_core.book.figures import timedomain_figs as F
    with pytest.raises(ValueError, match="effect"):
        F.bore_params("reverb", 0.01)
    assert F.bore_params("all", 0.01).losses == "diffrepr"


# --------------------------------------------------------------------------
# the lossy map and theory at the effective λ (ledger row T08)
# --------------------------------------------------------------------------
def test_lossy_map_signal_at_lambda_one_is_the_lossless_one():
    # λ = 1: y = -x(t-τ), the article's map (same arrays, bit for bit)
    a = ts.map_signal(0.5, 0.01, 0.1, 20.0, 1.0, n_phase=8)
    b = ts.map_signal(0.5, 0.01, 0.1, 20.0, 1.0, n_phase=8, lam=1.0)
    for u, v in zip(a, b):
        np.testing.assert_array_equal(u, v)


def test_lossy_map_signal_phase_is_the_lossy_map():
    # phase s follows simulate(lam=λ) from x0 = 0 with γ0 -> γ0 - ε + ε s/τ, and
    # p = x + y with y_n = -λ x_{n-1} (chapter "Losses", Eq. eq-rs-lossy-p)
    zeta, eps, g0, tau, n_phase, lam = 0.5, 0.01, 0.1, 1.0, 8, 0.9
    t, g, x, p = ts.map_signal(zeta, eps, g0, 20.0, tau, n_phase=n_phase, lam=lam)
    i, n = 3, 15
    _, xs = cc.simulate(zeta, eps, g0 - eps + eps * i / n_phase, 0.0, n + 1, lam=lam)
    assert x[n * n_phase + i] == pytest.approx(xs[n + 1], abs=1e-13)
    assert p[n * n_phase + i] == pytest.approx(xs[n + 1] - lam * xs[n], abs=1e-13)


def test_map_signal_names_a_bad_lambda():
    with pytest.raises(ValueError, match="lam"):
        ts.map_signal(0.5, 0.01, 0.1, 20.0, 1.0, lam=1.2)


def test_lossy_reference_at_lambda_one_is_the_lossless_reference():
    from clarinet_core.experiments import cases as X
    a = X.openwind_map_reference(0.5, 0.02, 0.1, 0.8)
    b = X.openwind_lossy_map_reference(0.5, 0.02, 0.1, 0.8, 1.0)
    for k in ("onset_signal", "onset_map", "gamma_dt", "onset_pred"):
        assert b[k] == a[k], k
    assert b["gamma_st"] == pytest.approx(1 / 3, abs=1e-14)


def _first_crossing(gm, pm, level, n_skip):
    # independent of ts.onset: loop over the iterations, linear interpolation in |p|
    for n in range(max(n_skip, 1), len(pm)):
        if abs(pm[n]) > level:
            f = (level - abs(pm[n - 1])) / (abs(pm[n]) - abs(pm[n - 1]))
            return gm[n - 1] + f * (gm[n] - gm[n - 1])
    return math.nan


def test_lossy_reference_is_a_direct_lossy_simulation_at_the_effective_lambda():
    from clarinet_core.experiments import cases as X
    zeta, eps, g0, g_end = 0.5, 0.02, 0.1, 0.8
    lam = td.effective_lambda(losses="diffrepr")["lambda"]      # Eq. eq-rs-lambda
    ref = X.openwind_lossy_map_reference(zeta, eps, g0, g_end, lam)
    n = int(round((g_end - g0) / eps))
    gm, xm = cc.simulate(zeta, eps, g0, 0.0, n, lam=lam)
    pm = [xm[0]] + [xm[k] - lam * xm[k - 1] for k in range(1, n + 1)]
    expected = _first_crossing(gm, pm, ts.P_ONSET, int(math.ceil(ts.T_SKIP_ROUND_TRIPS)))
    assert math.isfinite(expected)
    assert ref["onset_map"] == pytest.approx(expected, abs=1e-12)
    assert ref["gamma_dt"] == float(cc.dynamic_threshold(zeta, eps, g0, lam=lam))
    assert ref["gamma_st"] == pytest.approx(float(cc.gamma_st(zeta, lam=lam)), abs=1e-15)


def test_losses_delay_the_lossy_map_onset():
    # λ < 1 raises the static threshold (chapter "Losses", Eq. L3), and the onset with it
    from clarinet_core.experiments import cases as X
    a = X.openwind_lossy_map_reference(0.5, 0.02, 0.1, 0.8, 1.0)
    b = X.openwind_lossy_map_reference(0.5, 0.02, 0.1, 0.8, 0.95)
    assert b["onset_signal"] > a["onset_signal"] + 0.02
    assert b["gamma_dt"] > a["gamma_dt"] + 0.02


def test_bore_lossy_errors_are_onset_differences():
    from clarinet_core.experiments import cases as X
    kw = dict(eps_values=(0.02,), mesh="coarse")
    d = X.openwind_bore_lossy(effects=("losses",), **kw)
    bore = X.openwind_bore(**kw)
    lam = bore["lam"]["losses"]["lambda"]
    ref = X.openwind_lossy_map_reference(0.5, 0.02, 0.1, 0.8, lam)
    ow = bore["onset"]["losses"][0]
    assert d["lam"]["losses"] == lam
    assert d["error"]["losses"]["lossy_map"][0] == ow - ref["onset_signal"]
    assert d["error"]["losses"]["lossy_theory"][0] == ow - ref["gamma_dt"]
    assert d["error"]["losses"]["lossless_map"][0] == ow - bore["onset_map"][0]
    assert d["shift"]["losses"]["openwind"][0] == ow - bore["onset"]["lossless"][0]


def test_bore_lossy_names_a_bad_effect():
    from clarinet_core.experiments import cases as X
    with pytest.raises(ValueError, match="effects"):
        X.openwind_bore_lossy(effects=("reed",))


def test_bore_lossy_plot_returns_fig_and_ax():
    import matplotlib.pyplot as plt
    from clarinet_core.book.figures import timedomain_figs as F
    data = F.bore_lossy_data(eps_values=(0.02,), effects=("losses",), mesh="coarse")
    fig, ax = F.plot_bore_lossy(data)
    assert ax.figure is fig and len(ax.get_lines()) == 6
    plt.close(fig)


# --------------------------------------------------------------------------
# ledger row T08: its verdict is computed
# --------------------------------------------------------------------------
@pytest.mark.parametrize("errors, worst, verdict", [
    ([0.001, -0.004, 0.002], -0.004, "reproduced"),
    ([0.001, -0.006, 0.002], -0.006, "differs"),
    ([0.001, math.nan], math.nan, "not checkable"),
])
def test_worst_error_verdict(errors, worst, verdict):
    from clarinet_core.book.claims import timedomain as CT
    from clarinet_core.book.claims._registry import DIFFERS, NOT_CHECKABLE, REPRODUCED
    w, v = CT.worst_error(errors)
    assert v == {"reproduced": REPRODUCED, "differs": DIFFERS,
                 "not checkable": NOT_CHECKABLE}[verdict]
    assert (math.isnan(w) and math.isnan(worst)) or w == worst


def _synthetic_lossy(err):
    a = np.array([0.7, 0.7, 0.7])
    return {"eps": (0.02, 0.01, 0.005), "lam": {"losses": 0.95},
            "error": {"losses": {k: np.array(err) for k in (
                "lossy_map", "lossless_map", "lossy_theory", "lossless_theory",
                "lossy_pred", "lossless_pred")}},
            "shift": {"losses": {"openwind": a, "map": a, "theory": a}}}


@pytest.mark.parametrize("err, ok", [([0.001, -0.002, 0.003], True),
                                     ([0.001, -0.02, 0.003], False)])
def test_T08_verdict_follows_the_lossy_map_error(monkeypatch, err, ok):
    from clarinet_core.book.claims import timedomain as CT
    from clarinet_core.experiments import cases as X
    from clarinet_core.book.claims._registry import DIFFERS, REPRODUCED
    monkeypatch.setattr(X, "openwind_bore_lossy", lambda **kw: _synthetic_lossy(err))
    # the verdict reads the lossy errors only; the study of the start (openwind runs on
    # three meshes, minutes when not cached) only adds a caution to the note
    monkeypatch.setattr(X, "openwind_start", lambda **kw: {"eps": (), "rows": [], "meshes": ()})
    c = CT.claim_T08()
    assert c.verdict == (REPRODUCED if ok else DIFFERS)
    assert c.computed == max(err, key=abs)


def _synthetic_start(onsets_step, eps=0.005):
    meshes = ("fine", "finer", "converged")
    rows = [{"eps": eps, "mesh": m, "l_ele": 0.01, "order": 6, "n_dof": 100 * (k + 1),
             "onset_step": v} for k, (m, v) in enumerate(zip(meshes, onsets_step))]
    return {"eps": (eps,), "rows": rows, "meshes": meshes}


@pytest.mark.parametrize("onsets_step, caution", [
    ((0.6377, 0.6450, 0.6557), True),      # last step +0.0107 > 5e-4
    ((0.6610, 0.6612, 0.6612), False),     # last step 0
])
def test_T08_cautions_when_the_step_start_is_not_converged(monkeypatch, onsets_step, caution):
    from clarinet_core.book.claims import timedomain as CT
    from clarinet_core.experiments import cases as X
    monkeypatch.setattr(X, "openwind_bore_lossy",
                        lambda **kw: _synthetic_lossy([0.001, -0.002, 0.003]))
    monkeypatch.setattr(X, "openwind_start", lambda **kw: _synthetic_start(onsets_step))
    note = CT.claim_T08().note
    assert ("Caution" in note) is caution
    if caution:
        assert "ε = 0.005 (last refinement +0.0107)" in note


def test_bore_lossy_case_uses_the_bore_study_runs():
    # the comparison reads openwind_bore's runs: same ε, ζ, γ0, mesh and ramp end
    import inspect
    from clarinet_core.experiments import cases as X
    case, bore = X.CASES["openwind_bore_lossy"], X.CASES["openwind_bore"]
    defaults = {k: p.default for k, p in
                inspect.signature(X.openwind_bore_lossy).parameters.items()}
    assert {k: defaults[k] for k in case} == dict(case)
    for k in ("eps_values", "zeta", "gamma0", "mesh", "gamma_end"):
        assert case[k] == bore[k], k
    assert set(case["effects"]) <= set(bore["effects"])


def test_benchmark_cases_render(tmp_path, monkeypatch):
    # make benchmark times the explorer's start; drawn here on the coarse mesh
    # (same code path, a cheap openwind run)
    import matplotlib
    import matplotlib.pyplot as plt
    from clarinet_core.book.figures import timedomain_figs as F
    monkeypatch.setenv("CLARINET_CACHE_DIR", str(tmp_path))
    [(name, func, kwargs, kind)] = F.BENCHMARK_CASES
    assert kind == "simulation" and kwargs["mesh"] in ("coarse", "default", "medium", "fine")
    fig = func(**{**kwargs, "mesh": "coarse", "eps": 0.02})
    assert isinstance(fig, matplotlib.figure.Figure)
    plt.close(fig)


# --------------------------------------------------------------------------
# convergence rule of the openwind rows (synthetic studies)
# --------------------------------------------------------------------------
def _synthetic_convergence(onsets, eps=0.005, map_onset=0.66):
    from clarinet_core.experiments import cases as X
    rows = [{"eps": eps, "mesh": m, "l_ele": 0.1, "order": 4, "n_dof": 10 * (k + 1),
             "onset": v} for k, (m, v) in enumerate(zip(X.MESH_SEQUENCE, onsets))]
    return {"rows": rows, "maps": {eps: {"onset_signal": map_onset, "gamma_dt": 0.63,
                                         "rise": 0.1}},
            "eps": (eps,), "meshes": X.MESH_SEQUENCE, "runs": {}}


@pytest.mark.parametrize("onsets, converged", [
    ((0.40, 0.65, 0.655, 0.6590, 0.6594), True),      # last step 4e-4 < 5e-4
    ((0.40, 0.65, 0.638, 0.645, 0.6557), False),      # last step 0.0107
    ((0.40, 0.65, 0.655, 0.6590, 0.6596), False),     # last step 6e-4
])
def test_openwind_converged_rule(onsets, converged):
    from clarinet_core.experiments import cases as X
    cv = X.openwind_converged(_synthetic_convergence(onsets), 0.005, 0.005)
    assert cv["converged"] is converged
    assert cv["last_step"] == pytest.approx(onsets[-1] - onsets[-2])


@pytest.mark.parametrize("onsets, map_onset, verdict", [
    ((0.40, 0.65, 0.655, 0.6590, 0.6594), 0.6600, "reproduced"),
    ((0.40, 0.65, 0.655, 0.6590, 0.6594), 0.6700, "differs"),
    ((0.40, 0.65, 0.638, 0.645, 0.6557), 0.6597, "cannot be checked"),
])
def test_T02_verdict_needs_a_converged_mesh(monkeypatch, onsets, map_onset, verdict):
    from clarinet_core.book.claims import timedomain as CT
    from clarinet_core.experiments import cases as X
    monkeypatch.setattr(X, "openwind_convergence",
                        lambda **kw: _synthetic_convergence(onsets, map_onset=map_onset))
    c = CT.claim_T02()
    assert c.verdict == verdict
    assert c.computed == pytest.approx(onsets[-1] - map_onset, abs=1e-4)


def test_openwind_converged_rejects_missing_meshes():
    from clarinet_core.experiments import cases as X
    with pytest.raises(ValueError, match="sequence"):
        X.openwind_converged(_synthetic_convergence((0.4, 0.5, 0.6, 0.65, 0.66)), 0.005,
                             0.005, sequence=("coarse", "nonexistent"))
