"""The package's public surface and metadata: ``__all__``, ``__version__``, the
declared licence, dependencies and extras, the citation file, and the one cache
directory (``clarinet_core.experiments.paths``).

The installed wheel itself is tested in ``tests/test_wheel.py``.
"""
from __future__ import annotations

import ast
import importlib.metadata
import os
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
import yaml
from packaging.requirements import Requirement

import clarinet_core as cc
from clarinet_core.experiments import paths as cache
from clarinet_core.experiments import cache as experiment_cache
from clarinet_core.book import frames
from clarinet_core.experiments import sweep
from clarinet_core.experiments import openwind as timedomain

ROOT = Path(__file__).resolve().parents[1]
INIT = Path(cc.__file__)
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())


def public_imports(source):
    """Names that the module-level imports of ``source`` bind, without the private ones."""
    names = set()
    for node in ast.parse(source).body:
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            for alias in node.names:
                name = (alias.asname or alias.name).split(".")[0]
                if not name.startswith("_"):
                    names.add(name)
    return names


def test_public_imports_reads_names_and_skips_private_aliases():
    src = ("from .a import x, y as z\nfrom importlib import metadata as _m\n"
           "import os\nif True:\n    from .b import hidden\n")
    assert public_imports(src) == {"x", "z", "os"}


# ------------------------------------------------------------------ __all__ --
def test_every_name_of_all_exists():
    missing = [n for n in cc.__all__ if not hasattr(cc, n)]
    assert missing == []


def test_all_has_no_duplicates():
    assert len(cc.__all__) == len(set(cc.__all__))


def test_every_public_name_imported_by_the_package_is_in_all():
    assert public_imports(INIT.read_text()) == set(cc.__all__)


def test_star_import_gives_exactly_all():
    ns = {}
    exec("from clarinet_core import *", ns)
    assert set(ns) - {"__builtins__"} == set(cc.__all__)


# -------------------------------------------------------------- __version__ --
def test_version_is_the_installed_metadata_and_the_project_version():
    assert cc.__version__ == importlib.metadata.version("clarinet-core")
    assert cc.__version__ == PYPROJECT["project"]["version"]


def test_version_falls_back_when_the_package_is_not_installed(monkeypatch):
    """A source tree that was never installed still imports, with a marked version."""
    def not_found(name):
        raise importlib.metadata.PackageNotFoundError(name)
    monkeypatch.setattr(importlib.metadata, "version", not_found)
    version_py = INIT.parent / "_version.py"      # the version's one source
    ns = {"__name__": "clarinet_core_version_copy", "__package__": "clarinet_core",
          "__file__": str(version_py)}
    exec(compile(version_py.read_text(), str(version_py), "exec"), ns)
    assert ns["__version__"] == "0+unknown"


def test_the_package_and_the_cache_directory_read_one_version():
    from clarinet_core import _version
    from clarinet_core.experiments import paths
    assert cc.__version__ is _version.__version__
    assert paths.__version__ is _version.__version__


def test_importing_the_core_imports_no_plotting_or_notebook_library():
    code = ("import sys, clarinet_core; print(sorted(m for m in ('matplotlib', 'tqdm', "
            "'IPython', 'ipywidgets', 'PIL', 'openwind', 'dask') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd=ROOT).stdout
    assert out.strip() == "[]"


# ------------------------------------------------------------------ metadata --
def test_licence_is_declared_and_its_files_exist():
    project = PYPROJECT["project"]
    assert project["license"] == "BSD-3-Clause"
    assert project["license-files"] == ["LICENSE"]
    assert "BSD 3-Clause" in (ROOT / "LICENSE").read_text()
    assert "CC BY 4.0" in (ROOT / "LICENSE-book").read_text()


def test_core_dependencies_and_extras():
    project = PYPROJECT["project"]
    core = {Requirement(d).name for d in project["dependencies"]}
    assert core == {"numpy", "scipy", "mpmath", "gmpy2", "numba", "platformdirs"}
    extras = project["optional-dependencies"]
    assert {"book", "dask", "openwind", "test"} <= set(extras)
    book = {Requirement(d).name for d in extras["book"]}
    assert {"matplotlib", "ipywidgets", "jupyter-book"} <= book


def test_every_core_dependency_is_pinned_in_requirements():
    pinned = {Requirement(line.split("#")[0].strip()).name
              for line in (ROOT / "requirements.txt").read_text().splitlines()
              if line.split("#")[0].strip()}
    core = {Requirement(d).name for d in PYPROJECT["project"]["dependencies"]}
    assert core <= pinned


def test_citation_file_names_this_version_and_the_article():
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert cff["cff-version"] == "1.2.0"
    assert cff["version"] == PYPROJECT["project"]["version"]
    assert cff["license"] == PYPROJECT["project"]["license"]
    art = cff["preferred-citation"]
    assert [a["family-names"] for a in art["authors"]] == [
        "Almeida", "Bergeot", "Vergez", "Gazengel"]
    assert (art["journal"], art["volume"], art["start"], art["end"], art["year"]) == (
        "Acta Acustica united with Acustica", 101, 1026, 1038, 2015)
    assert "doi" not in art


def test_changelog_has_a_section_for_this_version():
    text = (ROOT / "CHANGELOG.md").read_text()
    assert "## [Unreleased]" in text
    assert f"## [{PYPROJECT['project']['version']}]" in text


# --------------------------------------------------------------------- cache --
def test_cache_root_is_the_variable_when_set(monkeypatch, tmp_path):
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path))
    assert cache.cache_root() == str(tmp_path)


def test_cache_root_is_the_user_cache_directory_otherwise(monkeypatch, tmp_path):
    monkeypatch.delenv(cache.CACHE_ENV, raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert cache.cache_root() == str(tmp_path / "clarinet_core" / cc.__version__)
    assert not Path(cache.cache_root()).is_relative_to(INIT.parent)


def test_an_empty_variable_means_the_default(monkeypatch, tmp_path):
    monkeypatch.setenv(cache.CACHE_ENV, "")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert cache.cache_root().startswith(str(tmp_path))


def test_every_disk_cache_is_under_the_cache_root(monkeypatch, tmp_path):
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path / "root"))
    monkeypatch.delenv("CLARINET_OPENWIND_CACHE", raising=False)
    assert sweep.cache_dir() == str(tmp_path / "root")
    assert experiment_cache.cache_dir() == str(tmp_path / "root" / "experiments")
    assert timedomain.cache_dir() == tmp_path / "root" / "openwind"
    assert frames.cache_dir() == str(tmp_path / "root" / "frames")


def test_without_the_variable_every_disk_cache_is_in_the_user_cache(monkeypatch, tmp_path):
    monkeypatch.delenv(cache.CACHE_ENV, raising=False)
    monkeypatch.delenv("CLARINET_OPENWIND_CACHE", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    user = tmp_path / "clarinet_core" / cc.__version__
    assert sweep.cache_dir() == str(user)
    assert timedomain.cache_dir() == user / "openwind"
    assert experiment_cache.cache_dir() == str(user / "experiments")
    assert frames.cache_dir() == str(user / "frames")


def test_openwind_runs_keep_their_own_override(monkeypatch, tmp_path):
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path / "root"))
    monkeypatch.setenv("CLARINET_OPENWIND_CACHE", str(tmp_path / "ow"))
    assert timedomain.cache_dir() == tmp_path / "ow"


@pytest.mark.skipif(shutil.which("make") is None, reason="no `make` on PATH")
def test_make_keeps_the_caches_in_the_clone():
    """The Makefile's recipes see CLARINET_CACHE_DIR = <clone>/_build/.cache."""
    env = {k: v for k, v in os.environ.items()
           if k not in {cache.CACHE_ENV, "MAKEFLAGS", "MFLAGS", "MAKELEVEL"}}
    out = subprocess.run(
        ["make", "--no-print-directory", "-s", "-C", str(ROOT),
         "--eval", "print-cache-dir: ; @echo $$CLARINET_CACHE_DIR", "print-cache-dir"],
        capture_output=True, text=True, check=True, env=env).stdout
    assert Path(out.strip()) == ROOT / "_build" / ".cache"
