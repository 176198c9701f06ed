"""Tests of clarinet_core.experiments.cases: the article's named cases, computed once."""
import ast
import inspect
import math
from pathlib import Path

import numpy as np
import pytest

import clarinet_core as cc
from clarinet_core.experiments import cases as X


def test_cases_are_immutable_and_case_copies():
    with pytest.raises(TypeError):
        X.CASES["sim06"]["eps"] = 0.02
    p = X.case("sim06")
    p["eps"] = 0.02
    assert X.CASES["sim06"]["eps"] == 0.01


def test_case_rejects_unknown_name():
    with pytest.raises(ValueError, match="case"):
        X.case("sim07")


def test_named_cases_hold_the_article_parameters():
    # §5.1, §5.2, §5.3 and Fig. dyn_bif of the article (x0 of dyn_bif: the book's choice, 0)
    assert {k: X.CASES["sim06"][k] for k in ("zeta", "eps", "gamma0", "x0", "gamma_M")} == \
        dict(zeta=0.5, eps=0.01, gamma0=1e-4, x0=0.5, gamma_M=0.6)
    assert X.CASES["sim09"]["eps"] == 0.005 and X.CASES["sim09"]["gamma_M"] == 0.9
    assert X.CASES["dyn_bif"]["digits"] == (12, 45, 200) and X.CASES["dyn_bif"]["x0"] == 0.0
    assert X.CASES["sim_noise"]["sigma"] == 1e-4 and X.CASES["sim_noise"]["n_runs"] == 1000


def test_cache_returns_the_same_result_for_equal_arguments():
    a = X.ramp_simulation(0.5, 1e-2, 0.0, 0.0, 20)
    b = X.ramp_simulation(zeta=0.5, eps=0.01, gamma0=0.0, x0=0.0, digits=20)
    assert a is b
    assert not a[1].flags.writeable               # shared results are read-only


def test_clear_cache_recomputes():
    a = X.ramp_simulation(0.5, 1e-2, 0.0, 0.0, 20)
    X.clear_cache()
    b = X.ramp_simulation(0.5, 1e-2, 0.0, 0.0, 20)
    assert a is not b and np.array_equal(a[1], b[1])


def test_precision_sigma_is_ten_to_minus_digits():
    # §3.3: a precision of d digits acts as a noise σ = a = 10^-d
    assert X.precision_sigma(12) == 1e-12 and X.precision_sigma(45) == 1e-45


def test_run_thresholds_is_observed_threshold_per_run():
    g, Xs = cc.simulate_ensemble(0.5, 0.01, 0.1, 0.5, 80, 4, sigma=1e-4, seed=1)
    th = X.run_thresholds(g, Xs, 0.5)
    for t, x in zip(th, Xs):
        n, _ = cc.observed_threshold(g, x, 0.5)
        assert t == n
    # the criterion: |x_n - x*(γ_n)| > 0.1 first at n, not before (from γ_st on)
    w = np.abs(Xs[0] - cc.fixed_point(g, 0.5))
    n0, n_st = int(th[0]), int(np.searchsorted(g, cc.gamma_st(0.5)))
    assert w[n0] > 0.1 and np.all(w[n_st:n0] <= 0.1)


def test_run_thresholds_is_nan_for_a_run_that_never_reaches_the_level():
    # a run held at the fixed point never leaves it: |x_n - x*(γ_n)| = 0 <= 0.1
    g = np.linspace(0.1, 0.6, 51)
    still = np.asarray(cc.fixed_point(g, 0.5), float)
    away = still + np.where(g > 0.5, 0.2, 0.0)      # leaves by 0.2 from γ > 0.5 on
    th = X.run_thresholds(g, np.stack([still, away]), 0.5)
    assert np.isnan(th[0]) and th[1] == int(np.argmax(g > 0.5))


def test_run_thresholds_names_a_run_of_the_wrong_length():
    g = np.linspace(0.1, 0.6, 51)
    with pytest.raises(ValueError, match="X must hold runs of the length of gamma"):
        X.run_thresholds(g, np.zeros((3, 50)), 0.5)
    with pytest.raises(ValueError, match="zeta"):
        X.run_thresholds(g, np.zeros((3, 51)), 1.5)


def test_dynamic_thresholds_predictions_use_sigma_equal_precision():
    r = X.dynamic_thresholds(eps=1e-2, digits=(12,))
    assert r["predicted_sigma_a"][0] == cc.dynamic_threshold(0.5, 1e-2, 0.0, sigma=1e-12, noise_on="x")
    g, x = X.ramp_simulation(0.5, 1e-2, 0.0, 0.0, 12)
    assert r["n_observed"][0] == cc.observed_threshold(g, x, 0.5)[0]


def test_interrupted_ramp_series_reference_at_working_precision():
    # issue 9 §4.4: with the 8-term series evaluated at 60 digits the actual
    # envelope of sim09 goes far below float64's 1e-17
    c = X.sim09()
    assert np.min(c["w_series"]) < 1e-18       # the float64 series bottoms out near 1e-17
    assert c["M"] == c["pred"].M and c["N"] == c["M"] + 80


def test_interrupted_ramp_rejects_unknown_reference():
    with pytest.raises(ValueError, match="references"):
        X.interrupted_ramp(references=("exact",))


def test_noise_ensemble_quiet_run_and_thresholds():
    ens = X.noise_ensemble(**{**X.CASES["sim_noise"], "n_runs": 10})
    _, xq = cc.simulate(0.5, 0.01, 0.1, 0.5, ens["gamma"].size - 1)
    assert np.array_equal(ens["quiet"], xq)
    assert ens["n_quiet"] == cc.observed_threshold(ens["gamma"], xq, 0.5)[0]
    assert ens["thresholds"].shape == (10,)
    assert ens["gamma"][ens["n_st"]] >= cc.gamma_st(0.5) > ens["gamma"][ens["n_st"] - 1]


def test_noise_ensemble_rejects_bad_sigma():
    with pytest.raises(ValueError, match="sigma"):
        X.noise_ensemble(sigma=0.0, n_runs=2)


def test_ensemble_threshold_stats_needs_a_finite_threshold():
    with pytest.raises(ValueError, match="thresholds"):
        X.ensemble_threshold_stats([np.nan, np.nan])


def test_first_term_below_counts_actual_terms():
    # independent check at γ = 0.9: |ε^i φ_i| from the recursion, first i below w_min
    r = X.first_term_below(gammas=(0.9,), max_order=70)
    T = cc.perturbation_terms(0.9, 0.5, 70)
    lw = cc.log_w_min(0.5, 1e-3, 0.0, 1.0)
    sizes = [math.log(abs(float(t))) + i * math.log(1e-3) for i, t in enumerate(T)]
    assert r["first"] == (next(i for i, s in enumerate(sizes) if s < lw),)


def test_transient_vs_eps_ramps_end_on_gamma_M():
    r = X.transient_vs_eps(**X.CASES["transient_vs_eps"])
    # ε = (γ_M - γ_0)/M: the ramp ends exactly on γ_M = 0.5
    np.testing.assert_allclose(1e-4 + r["M"] * r["eps"], 0.5, rtol=1e-12)


def test_cache_key_treats_arrays_lists_and_tuples_alike():
    a = X.dynamic_thresholds(eps=1e-2, digits=(12,))
    assert X.dynamic_thresholds(eps=1e-2, digits=[12]) is a
    assert X.dynamic_thresholds(eps=1e-2, digits=np.array([12])) is a


def test_display_names_of_the_examples_are_the_same_cases():
    """interruption_below / interruption_near are Figs. 7 and 8 (sim06, sim09)."""
    from clarinet_core.experiments import cases as X
    assert X.case("interruption_below") == X.case("sim06")
    assert X.case("interruption_near") == X.case("sim09")
    assert X.interruption_below is X.sim06 and X.interruption_near is X.sim09


# --------------------------------------------------------------------------
# one cache: nothing but experiments.cache.cached memoises physics
# --------------------------------------------------------------------------
_PACKAGE = Path(X.__file__).parents[2]      # clarinet_core/, every module of the package
_MEMO = {"lru_cache", "cache"}


def _memo_uses(source):
    """Lines where a source uses functools.lru_cache / functools.cache (import or attribute)."""
    hits = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ImportFrom) and node.module == "functools":
            hits += [node.lineno for a in node.names if a.name in _MEMO]
        elif (isinstance(node, ast.Attribute) and node.attr in _MEMO
              and isinstance(node.value, ast.Name) and node.value.id == "functools"):
            hits.append(node.lineno)
    return hits


def test_memo_scanner_finds_every_spelling():
    # the scanner of the next test, on the three spellings (and not on functools.wraps)
    assert _memo_uses("from functools import lru_cache\n") == [1]
    assert _memo_uses("import functools\n@functools.cache\ndef f(): pass\n") == [2]
    assert _memo_uses("import functools as ft\nfrom functools import cache as c\n") == [2]
    assert _memo_uses("import functools\n@functools.wraps(g)\ndef f(): pass\n") == []


def test_no_module_but_experiments_uses_functools_caches():
    offenders = {}
    for path in sorted(_PACKAGE.rglob("*.py")):
        if path == _PACKAGE / "experiments.py":
            continue
        lines = _memo_uses(path.read_text(encoding="utf-8"))
        if lines:
            offenders[str(path.relative_to(_PACKAGE))] = lines
    assert offenders == {}, ("physics is cached only by clarinet_core.experiments.cache.cached; "
                             f"functools caches in {offenders}")


# --------------------------------------------------------------------------
# the cases of the chapters beyond the article: defaults, computed once
# --------------------------------------------------------------------------
def _defaults(func):
    return {k: p.default for k, p in inspect.signature(func).parameters.items()
            if p.default is not inspect.Parameter.empty}


@pytest.mark.parametrize("name", ["lossy_dyn_bif", "lossy_onset_table", "lossy_static_diagram",
                                  "openwind_convergence", "openwind_start",
                                  "openwind_stiff_reed",
                                  "openwind_reed", "openwind_bore", "attack_comparison",
                                  "threshold_vs_tau", "closing_numbers", "threshold_atlas"])
def test_beyond_article_cases_are_the_defaults_of_their_functions(name):
    d = _defaults(getattr(X, name))
    assert {k: d[k] for k in X.CASES[name]} == dict(X.CASES[name])


def test_lossy_sim06_sim09_cases():
    # the chapter's λ = 0.95 versions of §5.1 and §5.2 (the article's ζ, ε, γ_0, x_0, γ_M)
    d = _defaults(X.lossy_interrupted_ramp)
    assert {k: d[k] for k in X.CASES["lossy_sim06"]} == dict(X.CASES["lossy_sim06"])
    for k in ("zeta", "eps", "gamma0", "x0", "gamma_M", "digits"):
        assert X.CASES["lossy_sim06"][k] == X.CASES["sim06"][k]
        assert X.CASES["lossy_sim09"][k] == X.CASES["sim09"][k]


def test_timedomain_figure_constants_are_the_cases():
    from clarinet_core.book.figures import timedomain_figs as F
    assert F.CONVERGENCE_EPS == X.CASES["openwind_convergence"]["eps_values"]
    assert F.CONVERGENCE_MESHES == X.CASES["openwind_convergence"]["meshes"]
    assert F.REED_FREQS == X.CASES["openwind_reed"]["freqs"]
    assert F.BORE_EPS == X.CASES["openwind_bore"]["eps_values"]
    assert (F.WORK_MESH, F.REED_MESH) == ("medium", "fine")


_SMALL_LOSSY = [
    ("lossy_gamma_st", ((0.5,), 10), dict(zetas=[0.5], n=10)),
    ("lossy_I_tilde", (0.5, (1.0, 0.95), 0.05, 2, 20),
     dict(zeta=0.5, lams=[1.0, 0.95], eps=0.05, order=2, n=20)),
    ("lossy_dyn_bif", (0.5, 0.95, 0.02, 0.0, 0.0, (12,)), dict(eps=0.02, digits=[12])),
    ("lossy_interrupted_ramp", (0.5, 0.95, 0.05, 1e-4, 0.5, 0.6, 20, 0.0, 5),
     dict(eps=0.05, digits=20, n_after=5)),
    ("lossy_gamma_dt", (0.5, 0.02, 0.0, (1.0, 0.95), (12,)),
     dict(eps=0.02, lams=np.array([1.0, 0.95]), digits=(12,))),
    ("lossy_static_diagram", (0.5, 0.9, 2.5, 20), dict(n=20)),
    ("lossy_onset_table", (0.5, 0.02, 0.0, (1.0, 0.95), 20),
     dict(eps=0.02, lams=(1.0, 0.95), digits=20)),
    ("openwind_map_reference", (0.5, 0.02, 0.1, 0.4), dict(zeta=0.5, eps=0.02, gamma0=0.1,
                                                           gamma_end=0.4)),
]


@pytest.mark.parametrize("name, args, kwargs", _SMALL_LOSSY, ids=[c[0] for c in _SMALL_LOSSY])
def test_beyond_article_case_is_computed_once(name, args, kwargs):
    f = getattr(X, name)
    a = f(*args)
    assert f(**kwargs) is a            # same case, spelled differently: the same object


_SMALL_OPENWIND = [
    ("openwind_convergence", dict(eps_values=(0.02,), meshes=("coarse",), gamma_end=0.4)),
    ("openwind_start", dict(eps_values=(0.02,), meshes=("coarse",), gamma_end=0.4, at=0.3)),
    ("openwind_stiff_reed", dict(eps=0.02, mesh="coarse", gamma_end=0.4)),
    ("openwind_reed", dict(freqs=(20e3,), qs=(0.5,), eps=0.02, mesh="coarse", gamma_end=0.4)),
    ("openwind_bore", dict(eps_values=(0.02,), effects=("lossless",), mesh="coarse",
                           gamma_end=0.4)),
]


@pytest.mark.parametrize("name, kwargs", _SMALL_OPENWIND, ids=[c[0] for c in _SMALL_OPENWIND])
def test_openwind_case_is_computed_once(name, kwargs, tmp_path, monkeypatch):
    pytest.importorskip("openwind")
    monkeypatch.setenv("CLARINET_OPENWIND_CACHE", str(tmp_path / "cache"))
    f = getattr(X, name)
    a = f(**kwargs)
    assert f(*[kwargs.get(k, v) for k, v in _defaults(f).items()]) is a


def test_figure_and_ledger_names_are_the_cases():
    """The names the chapters call are the cases of experiments.py (one computation)."""
    from clarinet_core.book.claims import losses as claims_losses
    from clarinet_core.book.figures import losses_figs as LF, timedomain_figs as F
    assert LF.interrupted_data is X.lossy_interrupted_ramp
    assert LF.dyn_bif_data is X.lossy_dyn_bif and LF.gamma_dt_data is X.lossy_gamma_dt
    assert claims_losses.onset_table is X.lossy_onset_table
    assert F.convergence_data is X.openwind_convergence and F.bore_data is X.openwind_bore


def test_lossy_sim09_is_the_figure_and_ledger_L13_computation():
    from clarinet_core.book.figures import losses_figs as LF
    # Fig. sim09 with losses (the chapter's call) and ledger row L13 (positional call before)
    d = LF.interrupted_data(0.5, 0.95, 0.005, 1e-4, 0.5, 0.9, 60, 0.0)
    assert X.lossy_sim09() is d
    assert not d["act"]["w"].flags.writeable


# --------------------------------------------------------------------------
# the subpackage: one module per concept, every name re-exported
# --------------------------------------------------------------------------
_MODULES = ("named", "conventions", "article", "losses", "attacks", "atlas",
            "openwind_comparison", "mesh")


def test_cases_reexports_every_name_of_its_modules():
    import importlib
    names = set()
    for m in _MODULES:
        mod = importlib.import_module(f"clarinet_core.experiments.cases.{m}")
        for n in mod.__all__:
            assert getattr(X, n) is getattr(mod, n), f"{m}.{n}"
        names |= set(mod.__all__)
    # and the cache's two names with W_MACRO, re-exported as before the split
    assert set(X.__all__) == names | {"cached", "clear_cache", "W_MACRO"}


def test_each_name_is_defined_in_one_module():
    import importlib
    seen = {}
    for m in _MODULES:
        for n in importlib.import_module(f"clarinet_core.experiments.cases.{m}").__all__:
            assert n not in seen, f"{n} in {seen.get(n)} and {m}"
            seen[n] = m


# --------------------------------------------------------------------------
# the computations that the book support reads instead of simulating
# --------------------------------------------------------------------------
def test_static_transients_iterate_from_the_fixed_point_plus_w0():
    # Fig. figEDA:ExTrasCI1ArtRec1: x_0 = x*(γ) + w_0, then x_n = G(x_{n-1}) at constant γ
    xs, x = X.static_transients(0.42, 0.5, (1e-2, 1e-5), 20)
    assert xs == float(cc.fixed_point(0.42, 0.5))
    np.testing.assert_array_equal(x, cc.iterate_constant(xs + np.array([1e-2, 1e-5]), 0.42,
                                                         0.5, 20))


def test_attack_run_is_the_ramp_then_the_plateau():
    # Eq. (22) of the article to γ_M at M = interruption_index, then n_plateau iterations
    x = X.attack_run(eps=0.01, gamma_M=0.6, digits=None, n_plateau=30)
    M = cc.interruption_index(0.01, 1e-4, 0.6)
    _, ref = cc.simulate(0.5, 0.01, 1e-4, 0.5, M + 30, gamma_M=0.6)
    np.testing.assert_array_equal(np.asarray(x, float), np.asarray(ref, float))


def test_lossy_onset_is_the_simulated_onset():
    # ledger row L12's call: simulated_onset at 12 digits, λ = 0.95
    assert X.lossy_onset(0.5, 1e-3, 0.0, lam=0.95, digits=12) == \
        cc.simulated_onset(0.5, 1e-3, 0.0, lam=0.95, digits=12).as_tuple()


def test_closing_onset_at_sigma_a_is_the_prediction_at_12_digits():
    # factor 1: σ_eff = a = 1e-12 (hypot(0, a) = a), the 12-digit prediction itself
    from clarinet_core.theory import attacks as at
    c = X.case("closing_numbers")
    g = at.exponential_attack(c["gamma_M"], c["tau"], int(6 * c["tau"]), digits=12)
    p = at.predict_profile(c["zeta"], g, c["x0"], sigma=0.0, digits=12, noise_on="x")
    assert X.closing_onset_with_sigma(1.0) == p.gamma_onset


def test_attack_figures_read_the_prediction_errors_of_the_cases():
    from clarinet_core.book.figures import attacks_figs as af
    assert af.prediction_errors is X.prediction_errors
