"""The nbval plugin that keeps each executed chapter for the book build
(tests/plugins/nbval_cache.py): what it writes is what the build would have
computed, and a chapter that fails is not kept."""

import os
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]

CELLS = [
    "x = 6 * 7\nprint('x =', x)",
    "import ipywidgets as widgets\nwidgets.IntSlider(value=x, max=100, description='n')",
    "x",
    "y = x + 1\ny;",
]


def _run(tmp_path, cells):
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    nb.cells = [nbformat.v4.new_code_cell(c) for c in cells]
    path = tmp_path / "chapter.ipynb"
    nbformat.write(nb, path)
    cache = tmp_path / "cache"
    env = dict(os.environ, CLARINET_NBVAL_CACHE=str(cache),
               PYTHONPATH=str(ROOT / "tests" / "plugins"))
    proc = subprocess.run(
        [sys.executable, "-m", "pytest", "-p", "nbval_cache", "--nbval-lax",
         "--nbval-current-env", "-q", "-p", "no:cacheprovider", str(path)],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    return nb, cache, proc


@pytest.fixture(scope="module")
def kept(tmp_path_factory):
    jupyter_cache = pytest.importorskip("jupyter_cache")
    nb, cache, proc = _run(tmp_path_factory.mktemp("ok"), CELLS)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    _, merged = jupyter_cache.get_cache(str(cache)).merge_match_into_notebook(nb)
    return merged


def test_outputs_are_those_of_the_run(kept):
    code = [c for c in kept.cells if c.cell_type == "code"]
    assert [c.execution_count for c in code] == [1, 2, 3, 4]
    assert code[0].outputs[0].text == "x = 42\n"  # printed by the first cell
    assert code[2].outputs[0].data["text/plain"] == "42"  # 6 * 7
    # a cell ending in ';' shows no result (IPython's rule; nbval alone shows it)
    assert code[3].outputs == []


def test_widget_state_is_kept(kept):
    # the static HTML renders widgets from this metadata (as nbclient writes it)
    state = kept.metadata["widgets"]["application/vnd.jupyter.widget-state+json"]["state"]
    sliders = [s for s in state.values() if s["model_name"] == "IntSliderModel"]
    assert len(sliders) == 1 and sliders[0]["state"]["value"] == 42
    view = kept.cells[1].outputs[0].data["application/vnd.jupyter.widget-view+json"]
    assert view["model_id"] in state


def test_a_chapter_that_clears_its_output_is_not_kept(tmp_path):
    # nbval drops clear_output messages: its outputs would not be the build's
    jupyter_cache = pytest.importorskip("jupyter_cache")
    nb, cache, proc = _run(tmp_path, ["from IPython.display import clear_output\n"
                                      "print(1)\nclear_output()\nprint(2)"])
    assert proc.returncode == 0, proc.stdout + proc.stderr
    with pytest.raises(KeyError):
        jupyter_cache.get_cache(str(cache)).match_cache_notebook(nb)


def test_a_failing_chapter_is_not_kept(tmp_path):
    jupyter_cache = pytest.importorskip("jupyter_cache")
    nb, cache, proc = _run(tmp_path, ["1 / 0"])
    assert proc.returncode != 0
    with pytest.raises(KeyError):
        jupyter_cache.get_cache(str(cache)).match_cache_notebook(nb)


def test_chapters_run_on_two_workers_are_all_kept(tmp_path):
    # `make nbval-for-book` runs the chapters on pytest-xdist workers: each worker
    # writes the chapters it ran into the one cache
    jupyter_cache = pytest.importorskip("jupyter_cache")
    pytest.importorskip("xdist")
    nbs = []
    for k in range(3):
        nb = nbformat.v4.new_notebook()
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                     "language": "python"}
        nb.cells = [nbformat.v4.new_code_cell(f"print({k} * 7)")]
        nbformat.write(nb, tmp_path / f"chapter{k}.ipynb")
        nbs.append(nb)
    cache = tmp_path / "cache"
    env = dict(os.environ, CLARINET_NBVAL_CACHE=str(cache),
               PYTHONPATH=str(ROOT / "tests" / "plugins"))
    proc = subprocess.run(
        [sys.executable, "-m", "pytest", "-p", "nbval_cache", "--nbval-lax",
         "--nbval-current-env", "-q", "-p", "no:cacheprovider", "-n", "2",
         "--dist", "loadfile", *[f"chapter{k}.ipynb" for k in range(3)]],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "nbval-cache: 3 executed notebook(s) kept" in proc.stdout, proc.stdout
    c = jupyter_cache.get_cache(str(cache))
    for k, nb in enumerate(nbs):
        _, merged = c.merge_match_into_notebook(nb)
        assert merged.cells[0].outputs[0].text == f"{k * 7}\n"
