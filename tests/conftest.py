"""Shared set-up of the tests.

The package's on-disk caches go to ``$CLARINET_CACHE_DIR`` when it is set
(``make`` sets it to ``_build/.cache`` of the clone), else to the user cache
directory. A direct ``pytest tests/...`` gets the same directory as ``make``,
so that tests never write outside the clone and ``make clean`` removes what
they wrote.

``once_per_run(key, compute)`` runs ``compute()`` once per test run, also when
the tests are spread over pytest-xdist workers (:mod:`shared_results`): the
wheel of ``test_wheel.py`` is built once, and the browser tests visit each
page once.
"""
import functools
import os
from pathlib import Path

import pytest
from hypothesis import settings

from shared_results import file_lock, run_once

# `make unit-tests` runs with --hypothesis-profile=ci: the same examples in every
# run, so that a failure found by one run is found again by the next and by the
# person who reproduces it; a direct pytest run draws new examples each time.
settings.register_profile("ci", derandomize=True, database=None)

os.environ.setdefault("CLARINET_CACHE_DIR",
                      str(Path(__file__).resolve().parents[1] / "_build" / ".cache"))

#: modules run first: one worker builds and installs the wheel (half a minute,
#: mostly waiting on pip) while the other runs the rest.  With ``--dist
#: worksteal`` each worker starts at the head of its half of the list, and a
#: worker that is idle takes the tail of the other's queue, so these stay on one.
FIRST_MODULES = ("test_wheel.py",)


def pytest_collection_modifyitems(config, items):
    items.sort(key=lambda it: it.path.name not in FIRST_MODULES)


# ------------------------------------------- results shared by workers --

@pytest.fixture(scope="session")
def shared_dir(tmp_path_factory) -> Path:
    """A directory of this test run shared by all its pytest-xdist workers.

    A worker's base temporary directory is ``<run's>/popen-gwN``; its parent is
    the run's own, made new for every run, so nothing is read from an earlier run.
    Without xdist it is the run's base temporary directory itself."""
    base = tmp_path_factory.getbasetemp()
    d = (base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base) / "shared-results"
    d.mkdir(exist_ok=True)
    return d


@pytest.fixture(scope="session")
def once_per_run(shared_dir):
    """``once_per_run(key, compute)``: ``compute()``'s JSON result, computed once in
    the whole run (:func:`shared_results.run_once`)."""
    return functools.partial(run_once, shared_dir)


@pytest.fixture(scope="session")
def machine_use(shared_dir):
    """``machine_use(exclusive)``: a lock over the workers of the run.  Tests that
    load the machine (a JupyterLab Run All) hold it shared; a test that measures
    a time the load would change (a page's paint) holds it alone, so that it never
    runs beside one of them on the other worker."""
    return lambda exclusive=False: file_lock(shared_dir / "machine-use.lock",
                                             shared=not exclusive)
