"""The package as a user installs it.

A wheel is built from this tree (``pip wheel --no-deps``), installed into a
fresh virtual environment (no system site-packages) with only the core
dependencies, and used there from a directory outside the clone: the import,
``__version__``, no matplotlib, and a first computation: the Python example of
the README's "Use the package" section (γ_st and γ_dt for a reader's own ζ, ε,
γ₀), run as it is printed there; then every module of the package is imported,
and only the figure and explorer modules may need matplotlib. The dependencies come from
the same package indexes as ``make setup`` (pip's configuration), at the
versions pinned in ``requirements.txt`` (used as constraints).

Time: printed by ``-s`` (the wheel is built while the core dependencies are
installed; both fetch from the package indexes each time).
"""
from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import pytest
from packaging.requirements import Requirement

import clarinet_core as cc

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())
#: the core dependencies, by distribution name (what the fresh environment may hold)
CORE = {"numpy", "scipy", "mpmath", "gmpy2", "numba", "platformdirs"}
#: installed with them: numba's compiler back end
CORE_INDIRECT = {"llvmlite"}
#: the README's example
ZETA, EPS, GAMMA0 = 0.45, 2e-3, 0.1
TIMEOUT_S = 300


def readme_example():
    """The first ``python`` code block of the README's section "Use the package"."""
    text = (ROOT / "README.md").read_text()
    section = text.split("\n## Use the package\n", 1)[1].split("\n## ", 1)[0]
    return section.split("```python\n", 1)[1].split("```", 1)[0]

PROBE = f"""
import contextlib, importlib.metadata, io, json, math, os, sys, sysconfig
example = io.StringIO()
with contextlib.redirect_stdout(example):
    exec(sys.argv[1], {{"__name__": "__main__"}})
import clarinet_core as cc
loaded = sorted(m for m in ("matplotlib", "tqdm", "IPython", "ipywidgets", "PIL")
                if m in sys.modules)
try:
    import matplotlib  # noqa: F401
    importable = True
except ImportError:
    importable = False
from clarinet_core.experiments import paths as cache
from clarinet_core.experiments import sweep
# every module of the installed package, imported; the ones that fail, by
# module name -> the missing module
pkg = os.path.dirname(cc.__file__)
missing = dict()
for dirpath, dirnames, filenames in sorted(os.walk(pkg)):
    for f in sorted(filenames):
        if f.endswith(".py"):
            rel = os.path.relpath(os.path.join(dirpath, f), pkg)[:-3].split(os.sep)
            if rel[-1] == "__init__":
                rel = rel[:-1]
            name = ".".join(["clarinet_core"] + rel)
            try:
                importlib.import_module(name)
            except ModuleNotFoundError as e:
                missing[name] = e.name
print(json.dumps(dict(
    missing=missing,
    version=cc.__version__,
    file=os.path.realpath(cc.__file__),
    purelib=os.path.realpath(sysconfig.get_paths()["purelib"]),
    prefix=os.path.realpath(sys.prefix),
    loaded=loaded,
    matplotlib_importable=importable,
    gamma_st=cc.gamma_st({ZETA}),
    gamma_dt=cc.dynamic_threshold({ZETA}, {EPS}, {GAMMA0}),
    types=[type(cc.gamma_st({ZETA})).__name__,
           type(cc.dynamic_threshold({ZETA}, {EPS}, {GAMMA0})).__name__],
    cache_root=os.path.realpath(cache.cache_root()),
    sweep_cache=os.path.realpath(sweep.cache_dir()),
    distributions=sorted(d.metadata["Name"].lower()
                         for d in importlib.metadata.distributions()),
    readme_output=example.getvalue().split(),
)))
"""


def _fail_unless_ok(cmd, proc, out, err):
    if proc.returncode != 0:
        pytest.fail(f"{' '.join(map(str, cmd))} exited {proc.returncode}:\n"
                    f"{out[-4000:]}\n{err[-4000:]}")


def _run(cmd, **kw):
    """Run ``cmd``; on failure, fail the test with its output."""
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=TIMEOUT_S, **kw)
    _fail_unless_ok(cmd, proc, proc.stdout, proc.stderr)
    return proc


def _clean_env():
    """This environment without what would let the source tree or the build's
    cache directory leak into the user's environment."""
    drop = {"PYTHONPATH", "PYTHONHOME", "PYTHONSTARTUP", "VIRTUAL_ENV",
            "CLARINET_CACHE_DIR", "CLARINET_OPENWIND_CACHE"}
    return {k: v for k, v in os.environ.items() if k not in drop}


@pytest.fixture(scope="module")
def user_env(tmp_path_factory, once_per_run):
    """The probe's output (a dict) in a fresh install of the wheel, made once per
    test run: the workers of pytest-xdist read the first one's (two builds at once
    would also share the build directory of setuptools)."""
    return once_per_run("wheel-user-env", lambda: _user_env(tmp_path_factory))


def _user_env(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("wheel")
    times = {}
    had_build_dir = (ROOT / "build").exists()
    pip = [sys.executable, "-m", "pip"]

    # setuptools copies the sources into _build/setuptools/lib and never removes
    # what it copied before: a module that was moved or deleted would otherwise
    # still be in the wheel
    shutil.rmtree(ROOT / "_build" / "setuptools", ignore_errors=True)
    t0 = time.monotonic()
    # the wheel builds (in its own process) while the core dependencies are
    # installed: both wait mostly on the package indexes
    build_cmd = pip + ["wheel", "--no-deps", "-q", "-w", str(tmp / "dist"), str(ROOT)]
    build = subprocess.Popen(build_cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True, env=_clean_env())
    try:
        venv = tmp / "venv"
        # no pip inside: the pip of this environment installs into it (--python),
        # which saves the bootstrap of a second pip
        _run([sys.executable, "-m", "venv", "--without-pip", str(venv)])
        py = venv / "bin" / "python"
        into_venv = pip + ["--python", str(py), "install", "-q", "--no-compile",
                           "-c", str(ROOT / "requirements.txt")]
        _run(into_venv + PYPROJECT["project"]["dependencies"], env=_clean_env())
        times["dependencies"] = time.monotonic() - t0
        out, err = build.communicate(timeout=TIMEOUT_S)
    finally:
        if build.poll() is None:
            build.kill()
            build.communicate()
    _fail_unless_ok(build_cmd, build, out, err)
    times["wheel"] = time.monotonic() - t0
    wheels = sorted((tmp / "dist").glob("clarinet_core-*.whl"))
    assert len(wheels) == 1, wheels

    # the wheel's own requirements: anything beyond the core would be installed
    # here (and then seen by test_only_the_core_dependencies_are_installed)
    t0 = time.monotonic()
    _run(into_venv + [str(wheels[0])], env=_clean_env())
    times["install"] = time.monotonic() - t0

    t0 = time.monotonic()
    work = tmp / "work"            # outside the clone: no clarinet_core/ beside it
    work.mkdir()
    # the README's example runs first in the fresh interpreter, so that the
    # modules it loads are the ones the probe then finds in sys.modules
    out = _run([str(py), "-I", "-c", PROBE, readme_example()], cwd=work,
               env=_clean_env()).stdout
    times["use"] = time.monotonic() - t0
    print(f"\ntest_wheel: {', '.join(f'{k} {v:.1f} s' for k, v in times.items())}")
    return dict(json.loads(out.strip().splitlines()[-1]), venv=str(venv.resolve()),
                build_dir_left=(not had_build_dir) and (ROOT / "build").exists())


def test_the_wheel_is_imported_from_the_fresh_environment(user_env):
    assert user_env["file"].startswith(user_env["purelib"] + os.sep)
    assert user_env["prefix"] == user_env["venv"]


def test_only_the_core_dependencies_are_installed(user_env):
    assert set(user_env["distributions"]) == CORE | CORE_INDIRECT | {"clarinet-core"}
    assert {Requirement(d).name for d in PYPROJECT["project"]["dependencies"]} == CORE


def test_version_is_the_project_version(user_env):
    assert user_env["version"] == PYPROJECT["project"]["version"] == cc.__version__


def test_matplotlib_is_neither_imported_nor_installed(user_env):
    assert user_env["loaded"] == []
    assert user_env["matplotlib_importable"] is False


def test_first_computation_gives_the_thresholds_of_the_source_tree(user_env):
    """The README's example: γ_st = 1/3 for every ζ (lossless Raman model), and the
    installed package's γ_dt equals the one of the source tree."""
    assert user_env["types"] == ["float", "float"]
    gst, gdt = user_env["gamma_st"], user_env["gamma_dt"]
    assert math.isfinite(gst) and math.isfinite(gdt)
    assert gst == pytest.approx(1 / 3, rel=1e-15)
    assert gdt == pytest.approx(cc.dynamic_threshold(ZETA, EPS, GAMMA0), rel=1e-12)
    assert gst < gdt < 1.0


def test_caches_stay_out_of_the_installed_package(user_env):
    for key in ("cache_root", "sweep_cache"):
        assert not user_env[key].startswith(user_env["venv"] + os.sep), user_env[key]
    assert user_env["cache_root"].endswith(os.path.join("clarinet_core",
                                                        user_env["version"]))


def test_the_build_leaves_no_build_directory(user_env):
    assert not user_env["build_dir_left"]


def test_the_readme_example_prints_the_two_thresholds(user_env):
    src = readme_example()
    assert "cc.gamma_st(zeta)" in src and "cc.dynamic_threshold(zeta, eps, gamma0)" in src
    assert [float(v) for v in user_env["readme_output"]] == pytest.approx(
        [user_env["gamma_st"], user_env["gamma_dt"]], rel=1e-12)


def test_only_the_figure_modules_need_the_book_extra(user_env):
    """Physics, experiments, ledger, sweeps and the openwind bridge import with the
    core alone; figures and explorers (their frames and live pictures) need
    matplotlib (the [book] extra)."""
    missing = user_env["missing"]
    assert set(missing.values()) <= {"matplotlib"}, missing
    needs_book = {m for m in missing
                  if {"figures", "explorer", "live", "frames"} & set(m.split("."))}
    assert needs_book == set(missing), missing
    assert "clarinet_core.book.figures" in missing and "clarinet_core.book.explorer" in missing
