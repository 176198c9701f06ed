"""One recipe for any λ: bit-identity with the former code at λ = 1, the
lossy recipe against a direct high-precision iteration of the lossy map
written here (mpmath, not clarinet_core's G), continuity at λ → 1.

The expected fingerprints were recorded on main ea99bff, before the recipe was
unified, with the calls written beside them: sha256 of the float64 bytes of
the array (first 16 hex digits), so any change of a single bit fails.  The
λ < 1 rows were recorded from the former ``clarinet_core.losses`` functions
(``losses.predict_envelope`` etc.) at the same commit.
"""
import hashlib
import inspect
import math
import warnings

import mpmath
import numpy as np
import pytest

import clarinet_core as cc
from clarinet_core.theory.envelope import _curvature
from clarinet_core.theory import attacks as at
from clarinet_core.theory import recipe as R
from clarinet_core.model.profiles import interruption_index


def fingerprint(a):
    a = np.ascontiguousarray(np.asarray([float(v) for v in np.ravel(a)], float))
    return hashlib.sha256(a.tobytes()).hexdigest()[:16]


M06 = interruption_index(0.01, 1e-4, 0.6)
M09 = interruption_index(0.005, 1e-4, 0.9)
E80 = (0.5 - 1e-4) / 80

# name: (kwargs of predict_envelope, log_w fingerprint, N_lin, M, static, growing, w_plus_M)
# recorded on main ea99bff; the fingerprints of sim06, sim09 and transient80
# recorded again when the float64 series became compiled code: ln w̃ moved by
# at most 8.2e-16 relative (4 ulp; its sums run in another order), the values
# at M and at the end below are unchanged
PREDICTIONS = {
    # Fig. 7 of the article (experiments.interrupted_ramp, CASES["sim06"])
    "sim06": (dict(zeta=0.5, eps=0.01, gamma0=1e-4, x0=0.5, gamma_M=0.6, n_iter=M06 + 80,
                   digits=60, order=8), "499d8b40cad09649", 5, 60, "eq141", "WfunctionPl",
              0.0008186707555757622),
    # Fig. 8 of the article (CASES["sim09"])
    "sim09": (dict(zeta=0.5, eps=0.005, gamma0=1e-4, x0=0.5, gamma_M=0.9, n_iter=M09 + 80,
                   digits=60, order=8), "abb3ae0489ab1d7b", 10, 180, "eq14", "WfunctionPl",
              10.439313483861774),
    # Fig. sim-noise-like noisy predictions, noise on γ (the default) and on x
    "noise_gamma": (dict(zeta=0.5, eps=0.01, gamma0=0.1, x0=0.5, gamma_M=0.9, sigma=1e-4),
                    "23982b7e41c0ba7b", 4, 80, "eq14", "rec-noise", 875584208.0882479),
    "noise_x": (dict(zeta=0.5, eps=0.01, gamma0=0.1, x0=0.5, gamma_M=0.9, sigma=1e-4,
                     noise_on="x"), "c364ff7315a28a73", 4, 80, "eq14", "rec-noise",
                11186253142.641962),
    "noise_gamma_d30": (dict(zeta=0.5, eps=0.01, gamma0=0.1, x0=0.5, gamma_M=0.7, sigma=1e-8,
                             digits=30), "d23e18d03e235eee", 4, 60, "eq14", "WfunctionPl",
                        29.88425164122193),
    # experiments.transient_vs_eps, M = 80
    "transient80": (dict(zeta=0.5, eps=E80, gamma0=1e-4, x0=0.5, gamma_M=0.5, digits=40,
                         n_after=120), "4252b8f2780d29aa", 8, 80, "eq141", "WfunctionPl",
                    0.0003268595846366573),
    # experiments.n_lin_grid, one point
    "nlin": (dict(zeta=0.5, eps=0.02, gamma0=0.2, x0=-0.5, gamma_M=0.6), "532ee6e9520cf2ab",
             1, 20, "eq14", "WfunctionPl", 0.23608157954171033),
    # experiments.openwind_map_reference
    "openwind": (dict(zeta=0.5, eps=0.01, gamma0=0.1, x0=0.0, gamma_M=0.75),
                 "10d2c65b3c8b9590", 1, 65, "eq14", "WfunctionPl", 125.69830438394034),
    # λ < 1: cc.predict_envelope(lam=0.97) (openwind_lossy_map_reference), then
    # losses.predict_envelope (experiments.lossy_interrupted_ramp; noise on x)
    "lossy_cc97": (dict(zeta=0.5, eps=0.01, gamma0=0.1, x0=0.0, gamma_M=0.75, lam=0.97),
                   "b5a133918194a5c1", 1, 65, "eq14", "WfunctionPl", 10.425448106730899),
    "lossy_sim06": (dict(zeta=0.5, eps=0.01, gamma0=1e-4, x0=0.5, gamma_M=0.6, lam=0.95,
                         digits=60, n_after=80, noise_on="x"), "5036aaec200cbde5", 5, 60,
                    "eq141", "WfunctionPl", 0.0008171377858614964),
    "lossy_sim09": (dict(zeta=0.5, eps=0.005, gamma0=1e-4, x0=0.5, gamma_M=0.9, lam=0.95,
                         digits=60, n_after=80, noise_on="x"), "c7d194ae7d97ed60", 10, 180,
                    "eq14", "WfunctionPl", 0.0017188752784197013),
    "lossy_sigx": (dict(zeta=0.5, eps=0.01, gamma0=0.1, x0=0.5, gamma_M=0.8, lam=0.98,
                        sigma=1e-6, noise_on="x"), "8bef46818ba18ab2", 4, 70, "eq14",
                   "WfunctionPl", 13407.89886385719),
}


# ln w̃ at n = M and at the last n, main ea99bff (repr of the float)
LOG_W_M_AND_LAST = {
    "sim06": (-18.426911465682913, 35.160600474536515),
    "sim09": (2.3456567195479607, 79.49468612773217),
    "noise_gamma": (20.59040188792028, 97.73950919360905),
    "noise_x": (23.137951463399382, 100.28705876908987),
    "noise_gamma_d30": (3.3973684336095746, 58.01436881484359),
    "transient80": (-41.35563653216326, 34.850844711147005),
    "nlin": (-1.4366102510239265, 40.82485117965402),
    "openwind": (4.8338944582209065, 65.29081506223591),
    "lossy_cc97": (2.3443691341543396, 60.17363722896086),
    "lossy_sim06": (-21.556406195506383, 30.53799344463376),
    "lossy_sim09": (-5.972076859475941, 66.54612595980122),
    "lossy_sigx": (9.503599382507685, 73.92128923978059),
}


@pytest.mark.parametrize("name", list(PREDICTIONS))
def test_predict_envelope_is_bit_identical_to_the_former_recipes(name):
    kw, fp, n_lin, M, static, growing, wp = PREDICTIONS[name]
    p = cc.predict_envelope(**kw)
    assert (p.N_lin, p.M, p.static_branch, p.growing_branch) == (n_lin, M, static, growing)
    lw_M, lw_last = LOG_W_M_AND_LAST[name]
    if kw.get("lam", 1.0) == 1.0:
        # λ = 1: every bit
        assert fingerprint(p.log_w) == fp
        assert (p.w_plus_M, p.log_w[p.M], p.log_w[-1]) == (wp, lw_M, lw_last)
    else:
        # λ < 1: the lossy series and orbit of the core may differ from the
        # former losses module in the last bits (1e-15 relative measured)
        assert (p.w_plus_M, p.log_w[p.M], p.log_w[-1]) == \
            pytest.approx((wp, lw_M, lw_last), rel=1e-12)


# name: (call, fingerprint), main ea99bff
ARRAYS = {
    "reference series, Fig. 7": (lambda: cc.reference_curve(
        0.5, 0.01, 1e-4, M06 + 80, gamma_M=0.6, method="series", order=8, digits=60),
        "a79c8ba74fab2f5d"),
    "reference accurate, Fig. 7": (lambda: cc.reference_curve(
        0.5, 0.01, 1e-4, M06 + 80, gamma_M=0.6, method="accurate", order=8, digits=60),
        "c748bccca3605e6b"),
    "reference float64, Fig. sim-noise": (lambda: cc.reference_curve(0.5, 0.01, 0.1, 88),
                                          "8e59f778eee9c085"),
    "actual envelope, Fig. 7": (lambda: R.ramp_actual_envelope(
        0.5, 0.01, 1e-4, 0.5, 0.6, M06 + 80, digits=60)["w"], "1817d991c83073d8"),
    # losses.simulate_ramp(0.5, 0.01, 1e-4, 0.5, 70, lam=0.95, gamma_M=0.6, digits=30)
    "lossy ramp x": (lambda: cc.simulate(0.5, 0.01, 1e-4, 0.5, 70, gamma_M=0.6, digits=30,
                                         lam=0.95)[1], "96fa900500a22001"),
    "lossy ramp γ": (lambda: cc.ramp_profile(0.01, 1e-4, 70, 0.6, digits=30),
                     "d0b52f2362c508ac"),
    "ramp_profile": (lambda: cc.ramp_profile(0.01, 1e-4, 100, 0.6), "09eb7d0903485083"),
    "attacks.linear_ramp": (lambda: at.linear_ramp(0.001, 0.0, 900), "0f6d74aa313fc2d6"),
    "raised cosine": (lambda: cc.raised_cosine_profile(0.8, 100, 300),
                      "66f695f24e6d71ea"),
    "raised cosine, 60 digits": (lambda: cc.raised_cosine_profile(
        0.8, 100, 300, digits=60), "f307a5cd78d8eede"),
    "exponential, 60 digits": (lambda: cc.exponential_profile(
        0.8, 100.0, 600, digits=60), "92aa95b452f74df5"),
}


@pytest.mark.parametrize("name", list(ARRAYS))
def test_arrays_are_bit_identical_to_main(name):
    call, fp = ARRAYS[name]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        assert fingerprint(call()) == fp


def _exp60():
    return cc.exponential_profile(0.8, 100.0, 600, digits=60)


def _expf():
    return cc.exponential_profile(0.8, 100.0, 600)


# at.predict_profile on main ea99bff: (kwargs, log_w, log_A, log_B, N_lin, n_onset, n_dt)
PROFILES = {
    "exp 60 digits": (lambda: _exp60(), dict(digits=60), "a21b8f4ff73a9144",
                      "86dec74d45636473", "f93f7473b5a797fc", 6, 153, 165),
    "exp 60 digits from γ_st": (lambda: _exp60(), dict(digits=60, start="gamma_st"),
                                "7c23876ced74e5bd", "acbbde3fb19767fa", "271a615c613cbb79",
                                55, 160, 165),
    # σ on x was the default on main: noise_on="x" written out
    "exp float, σ on x": (_expf, dict(sigma=1e-6, noise_on="x"), "ddd50713379339b1",
                          "30ad4f92e1af9316", "62dea1863f74d537", 6, 92, 165),
    "exp float, σ on γ": (_expf, dict(sigma=1e-6, noise_on="gamma"), "93d9dc2e65b7805b",
                          "30ad4f92e1af9316", "5b2d8e05c70c31b3", 6, 101, 165),
    "exp float, sum form": (_expf, dict(form="sum"), "7c47d30ffa3f067d", "6c0ecc3fb58152d0",
                            "fc5880cd0681e66c", 6, 143, 165),
    "linear ramp 30 digits": (lambda: at.linear_ramp(1e-3, 0.0, 900), dict(digits=30),
                              "9de86d617ae88120", "e20eb69c7e1f104a", "13fe6b41af3d77b3",
                              47, 572, 900),
}


@pytest.mark.parametrize("name", list(PROFILES))
def test_predict_profile_is_bit_identical_to_main(name):
    g, kw, fw, fa, fb, n_lin, n_on, n_dt = PROFILES[name]
    p = at.predict_profile(0.5, g(), 0.0, **kw)
    assert (fingerprint(p.log_w), fingerprint(p.log_A), fingerprint(p.log_B)) == (fw, fa, fb)
    assert (p.N_lin, p.n_onset, p.n_dt) == (n_lin, n_on, n_dt)
    assert p.onset.n == n_on


def test_attack_theory_arrays_are_bit_identical_in_both_argument_orders():
    g = _expf()
    old = {}                                   # main ea99bff, (gammas, zeta) order
    expected = {"log_gain": "0dc8da43daaf5f9f", "log_w_sum": "eb424d99e91d213f",
                "log_w_integral": "26aa7475b3a6cdfd", "log_B_profile x": "32039ad57e09ad11",
                "log_B_profile γ": "ee7848f481ca438f"}
    with pytest.warns(DeprecationWarning):
        old["log_gain"] = at.log_gain(g, 0.5)
    with pytest.warns(DeprecationWarning):
        old["log_B_profile x"] = at.log_B_profile(g, 0.5, 1e-6)        # former default: x
    new = {"log_gain": at.log_gain(0.5, g), "log_w_sum": at.log_w_sum(0.5, g, 5, 0.3),
           "log_w_integral": at.log_w_integral(0.5, g, 5, 0.3),
           "log_B_profile x": at.log_B_profile(0.5, g, 1e-6, noise_on="x"),
           "log_B_profile γ": at.log_B_profile(0.5, g, 1e-6, m=3, noise_on="gamma")}
    for k, fp in expected.items():
        assert fingerprint(new[k]) == fp, k
    for k, v in old.items():
        assert fingerprint(v) == expected[k], k
    lin = at.linear_ramp(1e-3, 0.0, 900)
    assert fingerprint(np.nan_to_num(at.log_B_laplace(0.5, lin, 1e-6))) == "6f04a3e8ee184148"


def test_observed_and_simulated_onsets_are_those_of_main():
    g, x = cc.simulate(0.5, 1e-3, 0.0, 0.0, 990, digits=12)
    assert cc.observed_threshold(g, x, 0.5) == (491, 0.49099999999998545)
    # losses.simulated_onset(0.5, 1e-3, 0.0, lam=λ, digits=d) on main ea99bff
    assert R.simulated_onset(0.5, 1e-3, 0.0, lam=0.95, digits=45).as_tuple() == (684, 0.684)
    assert R.simulated_onset(0.5, 1e-3, 0.0, lam=1.0, digits=12).as_tuple() == (482, 0.482)


def test_ensemble_threshold_noise_on_x_is_that_of_main():
    r = at.ensemble_threshold(0.01, 1e-6, seed=3, n_runs=20, noise_on="x")
    assert r == {"escaped": 1.0, "pred": 0.6211362753897612, "sim_mean": 0.6265000000000001,
                 "sim_median": 0.625, "sim_std": 0.007262919523166982}


# the lossy map, written in the tests (mpmath, not clarinet_core's G)
from mp_lossy_map import mp_G, mp_fixed_point, mp_log_slope  # noqa: E402


@pytest.mark.parametrize("lam", [0.95, 0.9])
def test_lossy_static_slope_against_a_direct_iteration_of_the_lossy_map(lam):
    # Eq. (26) of the article with losses: per step, ln w grows by ln|G'(x*(γ_M))| of the lossy map
    with mpmath.workdps(30):
        ref = float(mp_log_slope(mpmath.mpf("0.6"), mpmath.mpf("0.5"), mpmath.mpf(lam)))
    p = cc.predict_envelope(0.5, 0.01, 1e-4, 0.5, 0.6, lam=lam, digits=40)
    np.testing.assert_allclose(np.diff(p.log_w[p.M + 1:]), ref, rtol=1e-9)


def test_lossy_growth_rate_against_the_integral_of_the_direct_slope():
    # growing phase (Eq. (24) of the article with the lossy Ĩ): ln w̃ increases from N_lin to M
    # by ∫ ln|G'(x*(γ))| dγ / ε over [γ_N_lin + ε, γ_M + ε]; the integrand from
    # the mpmath map above, the integral by mpmath.quad
    lam, z, e = 0.95, 0.5, 0.005
    p = cc.predict_envelope(z, e, 1e-4, 0.5, 0.9, lam=lam, digits=40)
    a, b = float(p.gamma[p.N_lin]) + e, float(p.gamma[p.M - 1]) + e
    with mpmath.workdps(20):
        f = lambda g: mp_log_slope(g, mpmath.mpf(z), mpmath.mpf(lam))
        gst = cc.gamma_st(z, lam=lam)
        gss = cc.gamma_ss(z, lam=lam)
        pts = sorted(v for v in (a, gss, gst, b) if a <= v <= b)
        ref = float(mpmath.quad(f, pts)) / e
    pred = p.log_w[p.M - 1] - p.log_w[p.N_lin]
    assert pred == pytest.approx(ref, rel=1e-6)


def test_lossy_prediction_follows_a_direct_mpmath_simulation_after_M():
    # the actual envelope |x_n - x*(γ_M)| of the lossy map iterated here at 40
    # digits, against the prediction of Eqs. (26)/(28) after the interruption
    lam, z, e, g0, gM = 0.95, 0.5, 0.01, 1e-4, 0.6
    p = cc.predict_envelope(z, e, g0, 0.5, gM, lam=lam, digits=40)
    with mpmath.workdps(40):
        x = mpmath.mpf("0.5")
        Z, L, G0, E, GM = (mpmath.mpf(v) for v in ("0.5", str(lam), "1e-4", "0.01", "0.6"))
        xs = [x]
        for n in range(1, p.M + 8):
            x = mp_G(x, min(G0 + n * E, GM), Z, L)
            xs.append(x)
        xstar = mp_fixed_point(GM, Z, L)
        w = [float(abs(v - xstar)) for v in xs]
    for n in range(p.M + 2, p.M + 7):
        assert math.exp(p.log_w[n]) / w[n] == pytest.approx(1.0, abs=0.1), n


def test_curvature_of_I_tilde_at_gamma_st_against_the_direct_slope():
    # Ĩ''(γ_st) = d ln|G'(x*(γ))|/dγ at γ_st (the constant of Eq. (25))
    for lam in (1.0, 0.97, 0.9):
        with mpmath.workdps(30):
            gst = mpmath.mpf(cc.gamma_st(0.5, lam=lam))
            ref = mpmath.diff(lambda g: mp_log_slope(g, mpmath.mpf("0.5"), mpmath.mpf(lam)),
                              gst)
        assert _curvature(0.5, lam) == pytest.approx(float(ref), rel=1e-6)


@pytest.mark.parametrize("name", ["sim06", "sim09", "noise_x", "openwind"])
def test_recipe_is_continuous_at_lam_one(name):
    kw = dict(PREDICTIONS[name][0])
    kw.setdefault("noise_on", "x")
    p1 = cc.predict_envelope(**kw)
    p2 = cc.predict_envelope(**{**kw, "lam": 1 - 1e-9})
    assert (p1.N_lin, p1.M, p1.static_branch) == (p2.N_lin, p2.M, p2.static_branch)
    fin = np.isfinite(p1.log_w)
    np.testing.assert_allclose(p2.log_w[fin], p1.log_w[fin], rtol=1e-6, atol=1e-6)


def test_plain_ramp_prediction_and_its_onset():
    # no γ_M: steps 1-2 of the recipe to the end of the run; the onset is where
    # the predicted envelope reaches W_MACRO, with noise σ = a of 12 digits (§3.3)
    p = cc.predict_envelope(0.5, 1e-3, 0.0 + 1e-4, 0.0, digits=12)
    assert p.M is None and p.static_branch == "none" and math.isnan(p.w_plus_M)
    assert p.gamma[-1] <= 1 - 1e-3
    on = p.onset
    assert on.reached and math.log(cc.W_MACRO) < p.log_w[on.n]
    assert p.log_w[on.n - 1] <= math.log(cc.W_MACRO) and p.gamma[on.n] > 1 / 3
    # the predicted onset of a 12-digit run against its simulation (Fig. 5 of
    # the article: 0.482 observed; the article's theory gives about 0.475)
    assert on.gamma == pytest.approx(0.48, abs=0.02)


def test_prediction_onset_not_reached_says_so():
    from clarinet_core.theory.onset import OnsetNotReached
    p = cc.predict_envelope(0.5, 0.01, 1e-4, 0.5, 0.6, digits=60, n_after=5)
    assert not p.onset.reached
    with pytest.raises(OnsetNotReached, match="not met within the run"):
        p.n_onset
    assert "not reached up to n = 65" in repr(p.onset)


def test_one_noise_on_default_for_simulation_and_prediction():
    fns = [cc.simulate, cc.simulate_profile, cc.simulate_ensemble,
           cc.simulate_ensemble_profile, cc.predict_envelope, at.predict_profile,
           at.ensemble_threshold, R.ramp_actual_envelope, cc.dynamic_threshold]
    assert {inspect.signature(f).parameters["noise_on"].default for f in fns} == {"gamma"}


def test_keyword_only_options_share_their_names():
    for f in (cc.predict_envelope, at.predict_profile, cc.simulate_profile):
        ps = inspect.signature(f).parameters
        for name in ("lam", "digits", "sigma", "noise_on"):
            assert ps[name].kind is inspect.Parameter.KEYWORD_ONLY, (f.__name__, name)


_GRID_HAS_LAM = "lam" in inspect.signature(cc.invariant_curve_grid).parameters
_ORBIT_HAS_LAM = "lam" in inspect.signature(at.invariant_orbit).parameters


@pytest.mark.skipif(not _GRID_HAS_LAM, reason="invariant_curve_grid(lam=) comes with the "
                    "lossy invariant orbit (other branch)")
def test_lossy_actual_envelope_matches_the_former_losses_function():
    # losses.actual_envelope(0.5, 0.01, 1e-4, 0.5, 0.6, 140, lam=0.95, digits=60),
    # main ea99bff: w fingerprint ee1994ab69886500; the reference now comes from
    # the one reference_curve (values equal to working precision)
    A = R.ramp_actual_envelope(0.5, 0.01, 1e-4, 0.5, 0.6, M06 + 80, lam=0.95, digits=60)
    assert A["M"] == 60
    assert fingerprint(A["x"]) == "cad2c011b2fbf946"
    assert fingerprint(A["gamma"]) == "dc4c29dde285b0d3"


@pytest.mark.skipif(not _ORBIT_HAS_LAM, reason="invariant_orbit(lam=) is being written "
                    "on another branch")
def test_lossy_attack_prediction_follows_its_simulation():
    g = cc.exponential_profile(0.8, 100.0, 600, digits=60)
    p = at.predict_profile(0.5, g, 0.0, digits=60, lam=0.97)
    x = cc.simulate_profile(0.5, g, x0=0.0, digits=60, lam=0.97)
    from clarinet_core.theory.onset import pressure_jump
    assert abs(p.onset.n - pressure_jump(x).n) <= 10


def test_lossy_noise_on_gamma_matches_the_ensemble_rms():
    # as the lossless test of test_recipe.py: at n = M the noise term dominates
    z, e, g0, x0, gM, s, la = 0.5, 0.01, 1e-4, 0.5, 0.6, 1e-6, 0.97
    p = cc.predict_envelope(z, e, g0, x0, gM, sigma=s, lam=la)
    N = p.n[-1]
    _, X = cc.simulate_ensemble(z, e, g0, x0, N, 200, gamma_M=gM, sigma=s, seed=1, lam=la)
    ref = cc.reference_curve(z, e, g0, N, gamma_M=gM, lam=la)
    rms = np.sqrt(np.mean((X - ref) ** 2, axis=0))
    assert np.exp(p.log_w[p.M]) / rms[p.M] == pytest.approx(1.0, abs=0.5)
