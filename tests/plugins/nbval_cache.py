"""pytest plugin: keep nbval's execution of each chapter for the book build.

``make test`` executes every chapter once.  nbval runs it (in the static
explorer mode of the HTML book, ``CLARINET_STATIC_EXPLORERS=1``), and this
plugin writes each notebook that ran without error, with its outputs and its
widget state, into the jupyter-cache that the book build reads
(``execute_notebooks: cache`` in ``_config.yml``).  The build then finds
every chapter in the cache and executes none.

Enabled by the environment variable ``CLARINET_NBVAL_CACHE`` (the cache
directory); without it the plugin does nothing.  The widget state is rebuilt
from the kernel's comm messages the way nbclient (which the book build would
otherwise use) rebuilds it: the last state of every widget model, with its
binary buffers base64-encoded, under the notebook metadata key ``widgets``.

Two differences between nbval's run and the build's own are undone here:

* nbval executes cells with ``store_history=False``, so IPython's rule that a
  cell ending in ``;`` shows no result reads a stale history; the rule is
  applied here to the cell's own source (its result is dropped).
* nbval ignores ``clear_output`` and ``update_display_data`` messages; a
  notebook that sends one is not kept (the build then executes it itself).
"""
from __future__ import annotations

import base64
import copy
import os
import time
from pathlib import Path

import pytest

ENV_VAR = "CLARINET_NBVAL_CACHE"

#: chapters run first and last when the chapters are spread over pytest-xdist
#: workers (``--dist loadfile``): chapter 15 runs every openwind simulation (about
#: 4 minutes, the longest chapter by far), so that it starts at once on one worker
#: while the other goes through the rest; chapter 18's ledger reads those
#: simulations from the disk cache, so it comes last (run before they are stored,
#: it computes them a second time)
FIRST = ("15_real_simulator.ipynb",)
LAST = ("18_reproduction.ipynb",)


def pytest_collection_modifyitems(config, items):
    def rank(item):
        name = item.path.name
        return 0 if name in FIRST else 2 if name in LAST else 1

    items.sort(key=rank)   # stable: the cells of a notebook keep their order


def pytest_configure(config):
    path = os.environ.get(ENV_VAR, "").strip()
    if not path:
        return
    if not hasattr(config, "workerinput"):
        # the process that starts pytest-xdist's workers (or the only one) makes
        # the cache, so that two workers never both create its database
        from jupyter_cache import get_cache

        get_cache(path).list_cache_records()
    config.pluginmanager.register(_Recorder(Path(path)), "clarinet-nbval-cache")


class _Notebook:
    """What one notebook's run produced: cell outputs, widget state, failures."""

    def __init__(self, nb_file):
        self.nb_file = nb_file
        self.outputs = {}  # code cell number -> outputs
        self.state = {}  # comm id -> widget state
        self.buffers = {}  # comm id -> {path tuple: encoded buffer}
        self.failed = False
        self.unfaithful = False  # nbval's outputs would differ from nbclient's
        original = nb_file.get_kernel_message

        def get_kernel_message(*args, **kwargs):
            msg = original(*args, **kwargs)
            self._record(msg)
            return msg

        nb_file.get_kernel_message = get_kernel_message

    def _record(self, msg):
        if msg.get("msg_type") in ("clear_output", "update_display_data"):
            self.unfaithful = True
            return
        if msg.get("msg_type") not in ("comm_open", "comm_msg"):
            return
        content = msg.get("content", {})
        data = content.get("data", {})
        if "state" not in data:  # custom messages carry no state
            return
        cid = content["comm_id"]
        self.state.setdefault(cid, {}).update(data["state"])
        paths = data.get("buffer_paths") or []
        for path, buf in zip(paths, msg.get("buffers") or []):
            self.buffers.setdefault(cid, {})[tuple(path)] = {
                "data": base64.b64encode(bytes(buf)).decode("ascii"),
                "encoding": "base64",
                "path": path,
            }

    def executed(self):
        """The notebook as nbclient would have written it."""
        import nbformat
        from IPython.core.displayhook import DisplayHook

        nb = copy.deepcopy(self.nb_file.nb)
        count = 0
        code = [c for c in nb.cells if c.cell_type == "code"]
        for i, cell in enumerate(code):
            count += 1
            cell.execution_count = count
            quiet = DisplayHook.semicolon_at_end_of_expression(cell.source)
            outs = []
            for o in self.outputs.get(i, []):
                o = copy.deepcopy(o)
                if o.output_type == "execute_result":
                    if quiet:
                        continue
                    o.execution_count = count
                outs.append(nbformat.from_dict(o))
            cell.outputs = outs
        state = {
            cid: {
                "model_name": s.get("_model_name"),
                "model_module": s.get("_model_module"),
                "model_module_version": s.get("_model_module_version"),
                "state": s,
                **({"buffers": list(self.buffers[cid].values())} if cid in self.buffers else {}),
            }
            for cid, s in self.state.items()
            if "_model_name" in s
        }
        if state:
            nb.metadata["widgets"] = {
                "application/vnd.jupyter.widget-state+json": {
                    "state": state, "version_major": 2, "version_minor": 0,
                }
            }
        return nb


class _Recorder:
    def __init__(self, cache_path: Path):
        self.cache_path = cache_path
        self.notebooks = {}
        self.cached = []

    def _notebook(self, item):
        nb_file = item.parent
        key = str(nb_file.fspath)
        if key not in self.notebooks:
            self.notebooks[key] = _Notebook(nb_file)
        return self.notebooks[key]

    @pytest.hookimpl(hookwrapper=True)
    def pytest_runtest_protocol(self, item, nextitem):
        if not hasattr(item, "cell_num") or not hasattr(item.parent, "get_kernel_message"):
            yield
            return
        rec = self._notebook(item)
        yield
        if item.test_outputs is not None:
            rec.outputs[item.cell_num] = list(item.test_outputs)
        if nextitem is None or nextitem.parent is not item.parent:
            self._store(rec)

    @pytest.hookimpl(hookwrapper=True)
    def pytest_runtest_makereport(self, item, call):
        outcome = yield
        report = outcome.get_result()
        if hasattr(item, "cell_num") and report.failed:
            self._notebook(item).failed = True

    def _store(self, rec):
        if rec.failed or rec.unfaithful:
            return
        from jupyter_cache import get_cache
        from jupyter_cache.base import CacheBundleIn

        from sqlalchemy.exc import OperationalError

        path = Path(str(rec.nb_file.fspath))
        bundle = CacheBundleIn(rec.executed(), str(path), data={"executed_by": "nbval"})
        # pytest-xdist workers share the cache: a write can meet the other's lock
        for attempt in range(20):
            try:
                get_cache(str(self.cache_path)).cache_notebook_bundle(
                    bundle, check_validity=False, overwrite=True)
                break
            except OperationalError:
                if attempt == 19:
                    raise
                time.sleep(0.5)
        self.cached.append(path.name)

    def pytest_terminal_summary(self, terminalreporter):
        # read from the cache: under pytest-xdist the notebooks ran in the workers
        from jupyter_cache import get_cache

        n = len(get_cache(str(self.cache_path)).list_cache_records())
        terminalreporter.write_line(
            f"nbval-cache: {n} executed notebook(s) kept in {self.cache_path}")
