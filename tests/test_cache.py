"""The one physics cache, clarinet_core.experiments.cache.cached: keys, storage, invalidation."""
import os
import shutil
import subprocess
import sys
import textwrap
import warnings
from pathlib import Path

import numpy as np
import pytest

from clarinet_core.experiments import cache as C
from clarinet_core.experiments import cases as X

PACKAGE = Path(C.__file__).parent.parent      # clarinet_core/


# --------------------------------------------------------------------------
# the code hash: physics in, book support out
# --------------------------------------------------------------------------
@pytest.fixture
def package_copy(tmp_path):
    """A copy of the package's sources, to edit without touching the real one."""
    dst = tmp_path / "clarinet_core"
    shutil.copytree(PACKAGE, dst, ignore=shutil.ignore_patterns("__pycache__"))
    return dst


def test_physics_files_hold_the_physics_and_not_the_book_support():
    files = C.physics_files()
    for physics in ("model/simulation.py", "theory/recipe.py", "theory/invariant.py",
                    "theory/attacks.py", "experiments/cases/article.py",
                    "experiments/cases/attacks.py", "experiments/openwind.py",
                    "model/raman.py"):
        assert physics in files
    for support in ("book/figures/attacks_figs.py", "book/figures/_style.py", "book/ledger.py",
                    "book/live.py", "book/explorer.py", "book/frames.py", "book/article.py",
                    "book/fmt.py", "book/audio.py", "book/claims/attacks.py",
                    "book/claims/examples.py"):
        assert (PACKAGE / support).exists()           # the exclusion is not vacuous
        assert support not in files


@pytest.mark.parametrize("physics", ["model/simulation.py", "theory/recipe.py",
                                     "theory/attacks.py"])
def test_code_hash_changes_when_a_physics_module_changes(package_copy, physics):
    before = C.code_hash(package_copy)
    with open(package_copy / physics, "a", encoding="utf-8") as fh:
        fh.write("\n# an edit\n")
    assert C.code_hash(package_copy) != before


def test_code_hash_changes_when_a_physics_module_is_added(package_copy):
    before = C.code_hash(package_copy)
    (package_copy / "theory" / "new_theory.py").write_text("X = 1\n", encoding="utf-8")
    assert C.code_hash(package_copy) != before


@pytest.mark.parametrize("support", ["book/figures/attacks_figs.py", "book/ledger.py",
                                     "book/live.py", "book/claims/attacks.py",
                                     "book/claims/examples.py", "book/article.py"])
def test_code_hash_ignores_book_support_modules(package_copy, support):
    before = C.code_hash(package_copy)
    with open(package_copy / support, "a", encoding="utf-8") as fh:
        fh.write("\n# a caption changed\n")
    assert C.code_hash(package_copy) == before


def test_code_hash_of_the_package_is_that_of_its_directory():
    assert C.code_hash() == C.code_hash(PACKAGE)


# --------------------------------------------------------------------------
# keys
# --------------------------------------------------------------------------
def test_key_follows_the_code_hash(monkeypatch):
    before = X.ramp_simulation.key(0.5, 1e-2, 0.0, 0.0, 20)
    monkeypatch.setattr(C, "_package_code_hash", lambda: "another physics")
    assert X.ramp_simulation.key(0.5, 1e-2, 0.0, 0.0, 20) != before


def test_key_names_the_function_and_binds_defaults():
    k = X.ramp_simulation.key
    assert k(0.5, 1e-2, 0.0, 0.0, 60) == k(zeta=0.5, eps=1e-2)        # defaults filled in
    assert k(0.5, 1e-2, 0.0, 0.0, 20) != k(0.5, 1e-2, 0.0, 0.0, 21)
    assert k(0.5, 1e-2) != X.interrupted_ramp.key(0.5, 1e-2)           # another function


def test_key_of_depends_is_the_source_of_the_given_code(monkeypatch):
    from clarinet_core.experiments import openwind as td
    P = td.RunParams(eps=0.02, gamma_end=0.3, l_ele=0.1, order=4)
    before = td.openwind_raw.key(P)
    monkeypatch.setattr(C, "_package_code_hash", lambda: "another physics")
    assert td.openwind_raw.key(P) == before           # the rest of the physics: no effect
    monkeypatch.setattr(td.openwind_raw, "_code", "another openwind call")
    assert td.openwind_raw.key(P) != before
    assert td.openwind_raw.key(P, openwind_version="0.0") != td.openwind_raw.key(P)


# --------------------------------------------------------------------------
# memory: shared, read-only, cleared
# --------------------------------------------------------------------------
_CALLS = []


@C.cached
def _memo(n, scale=1.0):
    _CALLS.append(n)
    return dict(a=np.arange(n) * scale, rows=[np.ones(2)], t=(np.zeros(1),))


def test_memory_cache_computes_once_and_shares_read_only_arrays():
    _memo.clear()
    _CALLS.clear()
    a = _memo(3)
    assert _memo(3, scale=1.0) is a and _CALLS == [3]
    for arr in (a["a"], a["rows"][0], a["t"][0]):
        assert not arr.flags.writeable
        with pytest.raises(ValueError):
            arr[0] = 1.0


def test_clear_cache_empties_every_memory_store():
    _memo.clear()
    _CALLS.clear()
    a = _memo(4)
    C.clear_cache()
    b = _memo(4)
    assert _CALLS == [4, 4] and a is not b and np.array_equal(a["a"], b["a"])


# --------------------------------------------------------------------------
# disk: read back in a fresh process, corrupt files, clear_cache(disk=True)
# --------------------------------------------------------------------------
_MODULE = '''
import os
import numpy as np
from clarinet_core.experiments.cache import cached

@cached(persist=True)
def stored(n):
    with open(os.environ["CALLS_FILE"], "a") as fh:
        fh.write("call\\n")
    return dict(x=np.arange(n, dtype=float))


@cached(persist=True)
def slow(n):
    import time
    with open(os.environ["CALLS_FILE"], "a") as fh:
        fh.write("call\\n")
    time.sleep(1.0)
    return dict(x=np.arange(n, dtype=float))
'''


def _fresh_process(tmp_path, code):
    env = dict(os.environ, CLARINET_CACHE_DIR=str(tmp_path / "cache"),
               CALLS_FILE=str(tmp_path / "calls.txt"),
               PYTHONPATH=os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")]))
    r = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], env=env,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return r.stdout.strip()


def _calls(tmp_path):
    p = tmp_path / "calls.txt"
    return len(p.read_text().splitlines()) if p.exists() else 0


@pytest.fixture
def stored_module(tmp_path):
    (tmp_path / "stored_mod.py").write_text(_MODULE, encoding="utf-8")
    return tmp_path


def test_a_persistent_result_is_read_back_in_a_fresh_process(stored_module):
    tmp = stored_module
    code = """
        from stored_mod import stored
        v, source = stored.call(5)
        print(source, v["x"].sum(), v["x"].flags.writeable)
    """
    assert _fresh_process(tmp, code) == "computed 10.0 False"
    assert _fresh_process(tmp, code) == "disk 10.0 False"
    assert _calls(tmp) == 1
    files = list((tmp / "cache" / "experiments" / "stored_mod.stored").glob("*.pkl"))
    assert len(files) == 1 and not list(files[0].parent.glob("*.tmp*"))


def test_two_processes_asking_at_once_compute_a_result_once(stored_module):
    # the second waits on the key's lock while the first computes (1 s), then
    # reads the stored result: one call, one "computed" and one "disk"
    tmp = stored_module
    code = textwrap.dedent("""
        from stored_mod import slow
        v, source = slow.call(4)
        print(source, v["x"].sum())
    """)
    env = dict(os.environ, CLARINET_CACHE_DIR=str(tmp / "cache"),
               CALLS_FILE=str(tmp / "calls.txt"),
               PYTHONPATH=os.pathsep.join([str(tmp), os.environ.get("PYTHONPATH", "")]))
    procs = [subprocess.Popen([sys.executable, "-c", code], env=env, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) for _ in range(2)]
    outs = [p.communicate(timeout=120) for p in procs]
    assert [p.returncode for p in procs] == [0, 0], [e for _, e in outs]
    assert sorted(o.strip() for o, _ in outs) == ["computed 6.0", "disk 6.0"]
    assert _calls(tmp) == 1


def test_two_threads_asking_at_once_compute_a_result_once(stored_module, monkeypatch):
    # the explorer's background thread and the kernel's share the lock too
    import threading

    tmp = stored_module
    monkeypatch.setenv("CLARINET_CACHE_DIR", str(tmp / "cache"))
    monkeypatch.setenv("CALLS_FILE", str(tmp / "calls.txt"))
    monkeypatch.syspath_prepend(str(tmp))
    import stored_mod

    sources = []
    threads = [threading.Thread(target=lambda: sources.append(stored_mod.slow.call(3)[1]))
               for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=60)
    stored_mod.slow.clear()
    assert sorted(sources) == ["computed", "disk"]
    assert _calls(tmp) == 1


def test_a_corrupt_file_is_recomputed_with_a_warning(stored_module):
    tmp = stored_module
    code = """
        import warnings
        warnings.simplefilter("always")
        from stored_mod import stored
        with warnings.catch_warnings(record=True) as w:
            v, source = stored.call(5)
        print(source, v["x"].sum(), sum(w_.category.__name__ == "CacheWarning" for w_ in w))
    """
    assert _fresh_process(tmp, code) == "computed 10.0 0"
    (path,) = (tmp / "cache" / "experiments" / "stored_mod.stored").glob("*.pkl")
    path.write_bytes(path.read_bytes()[:20])                  # a torn file
    assert _fresh_process(tmp, code) == "computed 10.0 1"
    assert _fresh_process(tmp, code) == "disk 10.0 0"         # rewritten whole
    assert _calls(tmp) == 2


def test_clear_cache_with_disk_removes_the_stored_files(stored_module):
    tmp = stored_module
    code = """
        from stored_mod import stored
        from clarinet_core.experiments.cache import clear_cache
        print(stored.call(3)[1])
        clear_cache(disk=True)
        print(stored.call(3)[1])
    """
    assert _fresh_process(tmp, code).split() == ["computed", "computed"]
    assert _calls(tmp) == 2


def test_a_persistent_experiment_writes_under_its_name(tmp_path, monkeypatch):
    monkeypatch.setenv("CLARINET_CACHE_DIR", str(tmp_path))
    X.clear_cache()
    v, source = X.closing_numbers.call(digits=(12,), tau=30.0)
    assert source == "computed" and os.path.exists(X.closing_numbers.path(digits=(12,), tau=30.0))
    X.clear_cache()                                            # memory only
    w, source = X.closing_numbers.call(digits=[12], tau=30.0)
    assert source == "disk" and w == v


def test_ignored_parameters_stay_out_of_the_key():
    k = X.threshold_atlas.key
    assert k(executor="serial", progress=False) == k(executor=None, progress=True)
    assert k(n_runs=5) != k(n_runs=6)
    with pytest.raises(TypeError, match="ignore"):
        C.cached(ignore=("nope",))(lambda_free_function)


def lambda_free_function(a):
    return a


def test_arguments_without_an_exact_encoding_are_refused_for_the_disk():
    with pytest.raises(TypeError, match="encoding"):
        X.closing_numbers.key(digits=(object(),))


def test_a_warning_names_an_unreadable_file(tmp_path, monkeypatch):
    monkeypatch.setenv("CLARINET_CACHE_DIR", str(tmp_path))
    X.clear_cache()
    path = X.closing_numbers.path(digits=(12,), tau=30.0)
    os.makedirs(os.path.dirname(path))
    Path(path).write_bytes(b"not a pickle")
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        _, source = X.closing_numbers.call(digits=(12,), tau=30.0)
    assert source == "computed"
    assert any(issubclass(x.category, C.CacheWarning) and path in str(x.message) for x in w)


# --------------------------------------------------------------------------
# the book support reads experiments; it runs no simulation of its own
# --------------------------------------------------------------------------
#: the functions that simulate the map (or run openwind): called in the
#: experiments layer only, behind the cache
_SIMULATIONS = {"simulate", "simulate_profile", "simulate_ensemble", "simulate_ensemble_profile",
                "simulate_ramp", "sweep", "ensemble_threshold", "predict_profile", "run",
                "iterate_constant", "openwind_raw", "map_signal", "simulated_onset"}


def _simulation_calls(source):
    """(line, name) of every call whose function name or attribute is a simulation."""
    import ast
    out = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Call):
            f = node.func
            name = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", None)
            if name in _SIMULATIONS:
                out.append((node.lineno, name))
    return out


def test_simulation_call_scanner_finds_both_spellings():
    assert _simulation_calls("cc.simulate_profile(1)\nsweep(f, {})\nX.sim06()\n") == \
        [(1, "simulate_profile"), (2, "sweep")]


def test_book_support_runs_no_simulation():
    # figures, ledger, explorers and audio read the named cases of
    # clarinet_core.experiments.cases (one computation, cached)
    modules = sorted((PACKAGE / "book").rglob("*.py"))
    assert PACKAGE / "book" / "figures" / "static.py" in modules     # the scan is not vacuous
    offenders = {}
    for path in modules:
        calls = _simulation_calls(path.read_text(encoding="utf-8"))
        if calls:
            offenders[path.relative_to(PACKAGE).as_posix()] = calls
    assert offenders == {}, f"simulations belong in clarinet_core.experiments.cases: {offenders}"
