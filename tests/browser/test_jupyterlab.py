"""A real JupyterLab session driven by chromium, as a person would use it.

One JupyterLab server per test worker on 127.0.0.1 (free port, token set here, temporary
config/settings/workspaces/runtime/data directories, a copy of ``book/`` as
root so nothing in the repository is written) serves the tests, and one
chromium page per worker holds JupyterLab from chapter to chapter (loaded
once; loaded anew after a failure).  For each chosen chapter: open the
notebook in it (the document manager's open command, as the file browser
does), wait until the status bar shows the kernel idle, Run > Run All Cells, wait until every code cell has run and the
kernel is idle again, then focus a slider handle of an explorer (noUiSlider)
and press the arrow key; assert the slider value changed, the explorer's
image changed (different PNG bytes), no error appeared and the explorer's
status line (class ``cc-status``) reports the update; then close the notebook
and shut its kernel down.  Every chapter that has an explorer is tested (read
from the notebook sources).  The server is
shut down through its REST API at the end (terminated/killed if that fails,
also when a test failed) and must exit cleanly.

Every wait is on a condition with a timeout (no sleeps).
"""
from __future__ import annotations

import base64
import json
import os
import re
import secrets
import shutil
import signal
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

from conftest import ROOT, closed_port, skip_or_fail

# One JupyterLab server per pytest-xdist worker (the ``lab`` fixture is
# session-scoped): the chapters are spread over the workers, and a server starts
# in a few seconds, far less than one chapter's Run All.
pytestmark = pytest.mark.browser

# Every chapter with an explorer (issue 10 §2), from the notebook sources:
# chapter -> index (0-based, in page order) of the explorer whose first
# slider is moved (the first one).
_EXPLORER_CALL = re.compile(r"^(?:\w+\s*=\s*)?explorer\(", re.M)


def _chapters_with_explorers():
    out = {}
    for nb in sorted((ROOT / "book").glob("[0-9][0-9]_*.ipynb")):
        cells = json.loads(nb.read_text(encoding="utf-8"))["cells"]
        if any(_EXPLORER_CALL.search("".join(c["source"])) for c in cells
               if c["cell_type"] == "code"):
            out[nb.name] = 0
    return out


CHAPTERS = _chapters_with_explorers()

SERVER_START_S = 90
OPEN_MS = 60_000          # notebook opened and kernel idle
RUN_ALL_MS = 240_000      # Run All Cells finished (the other worker shares the cores)
UPDATE_MS = 60_000        # explorer image updated after a key press
SHUTDOWN_S = 30

# JupyterLab user settings (JUPYTERLAB_SETTINGS_DIR) of the session.
LAB_SETTINGS = {
    # no "Would you like to receive official Jupyter news?" toast, no update check
    "@jupyterlab/apputils-extension/notification": {"fetchNews": "false",
                                                    "checkForUpdates": False},
    # every cell in the DOM (no virtual scrolling of the notebook)
    "@jupyterlab/notebook-extension/tracker": {"windowingMode": "none"},
    # never write the executed notebook back
    "@jupyterlab/docmanager-extension/plugin": {"autosave": False},
    # the extension manager would query PyPI
    "@jupyterlab/extensionmanager-extension/plugin": {"enabled": False},
}


# ---------------------------------------------------------------------------
# server
# ---------------------------------------------------------------------------
class LabServer:
    def __init__(self, proc, base, token, log_path, root):
        self.proc, self.base, self.token = proc, base, token
        self.log_path, self.root = log_path, root

    def api(self, path, method="GET", timeout=10):
        req = urllib.request.Request(f"{self.base}{path}", method=method,
                                     headers={"Authorization": f"token {self.token}"})
        with urllib.request.urlopen(req, timeout=timeout) as r:
            body = r.read()
            return json.loads(body) if body else None

    def log_tail(self, n=4000):
        try:
            return self.log_path.read_text(errors="replace")[-n:]
        except OSError:
            return ""

    def shutdown(self) -> list[str]:
        """Tidy shut-down (REST API); returns the problems met."""
        problems = []
        if self.proc.poll() is None:
            try:
                self.api("/api/shutdown", method="POST")
            except (urllib.error.URLError, OSError) as exc:
                problems.append(f"POST /api/shutdown failed: {exc}")
            try:
                self.proc.wait(timeout=SHUTDOWN_S)
            except subprocess.TimeoutExpired:
                problems.append(f"server still running {SHUTDOWN_S} s after /api/shutdown; "
                                "terminated")
                self._kill_group(signal.SIGTERM)
                try:
                    self.proc.wait(timeout=SHUTDOWN_S)
                except subprocess.TimeoutExpired:
                    self._kill_group(signal.SIGKILL)
                    self.proc.wait(timeout=SHUTDOWN_S)
        if self.proc.returncode != 0 and not problems:
            problems.append(f"server exit code {self.proc.returncode}")
        # kernels are children of the server, in its process group
        try:
            os.killpg(self.proc.pid, 0)
        except ProcessLookupError:
            pass
        else:
            problems.append("processes of the server's group (kernels) left running; killed")
            self._kill_group(signal.SIGKILL)
        return problems

    def _kill_group(self, sig):
        try:
            os.killpg(self.proc.pid, sig)
        except ProcessLookupError:
            pass


@pytest.fixture(scope="session")
def lab(tmp_path_factory):
    try:
        import jupyterlab  # noqa: F401
    except ImportError:
        skip_or_fail("jupyterlab is not installed (pip install -r requirements.txt)")
    tmp = tmp_path_factory.mktemp("jupyterlab")
    root = tmp / "root"
    shutil.copytree(ROOT / "book", root / "book",
                    ignore=shutil.ignore_patterns(".ipynb_checkpoints", "_build", "_assets"))
    settings = tmp / "settings"
    for plugin, values in LAB_SETTINGS.items():
        f = settings / f"{plugin}.jupyterlab-settings"
        f.parent.mkdir(parents=True, exist_ok=True)
        f.write_text(json.dumps(values), encoding="utf-8")
    env = dict(os.environ)
    env.update({
        "JUPYTER_CONFIG_DIR": str(tmp / "config"),
        "JUPYTER_DATA_DIR": str(tmp / "data"),
        "JUPYTER_RUNTIME_DIR": str(tmp / "runtime"),
        "JUPYTERLAB_SETTINGS_DIR": str(settings),
        "JUPYTERLAB_WORKSPACES_DIR": str(tmp / "workspaces"),
        "IPYTHONDIR": str(tmp / "ipython"),
        # kernelspec "python3" of this environment (.venv) first
        "JUPYTER_PREFER_ENV_PATH": "1",
        "PYDEVD_DISABLE_FILE_VALIDATION": "1",
    })
    token = secrets.token_hex(24)
    port = closed_port()
    cmd = [sys.executable, "-m", "jupyterlab", "--no-browser",
           "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}",
           "--ServerApp.port_retries=0", f"--IdentityProvider.token={token}",
           f"--ServerApp.root_dir={root}", "--ServerApp.terminals_enabled=False",
           # window.jupyterapp: the tests open and close notebooks in one page
           "--LabApp.expose_app_in_browser=True"]
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        cmd.append("--allow-root")          # JupyterLab refuses root otherwise
    log_path = tmp / "jupyterlab.log"
    with open(log_path, "wb") as log:
        proc = subprocess.Popen(cmd, env=env, cwd=root, stdout=log,
                                stderr=subprocess.STDOUT, start_new_session=True)
    server = LabServer(proc, f"http://127.0.0.1:{port}", token, log_path, root)
    try:
        deadline = time.monotonic() + SERVER_START_S
        while True:                       # condition: /api/status answers
            if proc.poll() is not None:
                pytest.fail(f"JupyterLab exited ({proc.returncode}) at start:\n"
                            f"{server.log_tail()}", pytrace=False)
            try:
                server.api("/api/status", timeout=2)
                break
            except (urllib.error.URLError, OSError):
                if time.monotonic() > deadline:
                    pytest.fail(f"JupyterLab not answering after {SERVER_START_S} s:\n"
                                f"{server.log_tail()}", pytrace=False)
                try:                      # wait for an exit, 0.2 s at most
                    proc.wait(timeout=0.2)
                except subprocess.TimeoutExpired:
                    pass
        yield server
    finally:
        problems = server.shutdown()
        if problems:
            pytest.fail("JupyterLab shut-down: " + "; ".join(problems)
                        + f"\n{server.log_tail()}", pytrace=False)


# ---------------------------------------------------------------------------
# page helpers
# ---------------------------------------------------------------------------
KERNEL_STATUS = '.jp-StatusBar-TextItem[title^="Change kernel"]'

JS_KERNEL_IDLE = """(sel) => {
  const e = document.querySelector(sel);
  return !!e && /\\|\\s*Idle\\s*$/.test(e.textContent);
}"""

JS_ALL_RUN = """() => {
  const prompts = [...document.querySelectorAll(
      '.jp-NotebookPanel:not(.lm-mod-hidden) .jp-CodeCell .jp-InputPrompt')];
  return prompts.length > 0 && prompts.every(p => /\\[\\d+\\]/.test(p.textContent));
}"""

JS_ERRORS = """() => {
  const nb = document.querySelector('.jp-NotebookPanel:not(.lm-mod-hidden)');
  const out = [];
  nb.querySelectorAll('.jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"]')
    .forEach(e => out.push('stderr/error output: ' + e.innerText.slice(0, 400)));
  nb.querySelectorAll('.jupyter-widgets [style*="#b00"]')
    .forEach(e => out.push('explorer error: ' + e.innerText.slice(0, 300)));
  document.querySelectorAll('.jp-Dialog')
    .forEach(e => out.push('dialog: ' + e.innerText.slice(0, 300)));
  return out;
}"""

# the explorers: widget boxes holding slider(s) and an image
JS_EXPLORER_COUNT = """() => document.querySelectorAll(
  '.jp-NotebookPanel:not(.lm-mod-hidden) .jp-OutputArea-output '
  + '.widget-vbox:is(:has(.widget-slider), :has(.widget-dropdown)):has(img.widget-image)'
  + ':not(.widget-vbox .widget-vbox)').length"""

EXPLORER_SEL = (".jp-NotebookPanel:not(.lm-mod-hidden) .jp-OutputArea-output "
                ".widget-vbox:is(:has(.widget-slider), :has(.widget-dropdown))"
                ":has(img.widget-image)"
                ":not(.widget-vbox .widget-vbox)")

JS_IMAGE_BYTES = """async (img) => {
  const buf = await (await fetch(img.src)).arrayBuffer();
  let s = ''; const b = new Uint8Array(buf);
  for (let i = 0; i < b.length; i += 0x8000) s += String.fromCharCode(...b.subarray(i, i + 0x8000));
  return {src: img.src, width: img.naturalWidth, b64: btoa(s)};
}"""


def _kernel_text(page):
    loc = page.locator(KERNEL_STATUS)
    return loc.first.text_content(timeout=2000) if loc.count() else "(no kernel status)"


def _wait(page, what, js, arg=None, timeout=OPEN_MS):
    from playwright.sync_api import TimeoutError as PWTimeout
    try:
        page.wait_for_function(js, arg=arg, timeout=timeout)
    except PWTimeout:
        raise AssertionError(f"timed out after {timeout // 1000} s waiting for {what} "
                             f"(kernel status: {_kernel_text(page)!r}; "
                             f"errors: {page.evaluate(JS_ERRORS)})") from None


JS_ALL_CLEARED = r"""() => {
  const prompts = [...document.querySelectorAll(
      '.jp-NotebookPanel:not(.lm-mod-hidden) .jp-CodeCell .jp-InputPrompt')];
  return prompts.length > 0 && prompts.every(p => !/\[(\*|\d+)\]/.test(p.textContent));
}"""


def _menu(page, menu, item):
    page.locator(".lm-MenuBar-item", has_text=re.compile(rf"^{menu}$")).click()
    page.locator(".lm-Menu-item:visible", has_text=item).first.click()


# ---------------------------------------------------------------------------
# the test
# ---------------------------------------------------------------------------
class LabPage:
    """One chromium page holding JupyterLab, kept from chapter to chapter on a
    worker: JupyterLab is loaded once, and each chapter is opened in it as a
    reader opens a notebook from the file browser, then closed (its kernel shut
    down) before the next one.  After a failure the page is loaded anew."""

    def __init__(self, browser, lab):
        self.browser, self.lab = browser, lab
        self.context = self.page = None
        self.errors: list[str] = []

    def ready(self):
        if self.page is None:
            self.context = self.browser.new_context(viewport={"width": 1400, "height": 1000})
            self.page = self.context.new_page()
            self.page.on("pageerror", lambda e: self.errors.append(str(e)))
            self.page.goto(f"{self.lab.base}/lab/workspaces/cc-tests?reset&token={self.lab.token}",
                           wait_until="domcontentloaded", timeout=OPEN_MS)
            self.page.wait_for_function(JS_APP_READY, timeout=OPEN_MS)
        return self.page

    def open(self, path):
        self.page.evaluate(JS_OPEN, path)

    def close_notebook(self):
        """Close the open notebooks without the "save your changes?" dialog
        (the run left them modified; nothing is written back)."""
        self.page.evaluate(JS_CLOSE_ALL)

    def reset(self):
        if self.context is not None:
            try:
                self.context.close()
            except Exception:  # noqa: BLE001 - the page is dropped anyway
                pass
        self.context = self.page = None


JS_APP_READY = """() => !!(window.jupyterapp && window.jupyterapp.shell
    && document.querySelector('.jp-LabShell') && window.jupyterapp.serviceManager.isReady)"""

JS_OPEN = """async (path) => {
  await window.jupyterapp.commands.execute('docmanager:open', {path, factory: 'Notebook'});
}"""

JS_CLOSE_ALL = """() => {
  const app = window.jupyterapp;
  for (const w of [...app.shell.widgets('main')]) {
    if (w.context && w.context.model) w.context.model.dirty = false;
    w.dispose();
  }
}"""


@pytest.fixture(scope="session")
def lab_page(browser, lab):
    holder = LabPage(browser, lab)
    yield holder
    holder.reset()


@pytest.mark.parametrize("notebook", list(CHAPTERS))
def test_run_all_and_move_a_slider(lab_page, lab, notebook, tmp_path, machine_use):
    # the Run All loads the machine: the paint timings of test_light_pages wait
    with machine_use():
        _run_all_and_move_a_slider(lab_page, lab, notebook, tmp_path)


def _run_all_and_move_a_slider(lab_page, lab, notebook, tmp_path):
    explorer_index = CHAPTERS[notebook]
    workspace = re.sub(r"\W", "-", notebook)
    page = lab_page.ready()
    errors_before = len(lab_page.errors)
    ok = False
    try:
        t0 = time.monotonic()
        lab_page.open(f"book/{notebook}")
        page.wait_for_selector(".jp-NotebookPanel:not(.lm-mod-hidden) .jp-Cell",
                               timeout=OPEN_MS)
        # reliably ready: the status bar shows the kernel idle
        _wait(page, "the kernel to be idle after opening", JS_KERNEL_IDLE, KERNEL_STATUS)
        t_open = time.monotonic() - t0

        # The saved notebook has its execution counts already: clear all
        # outputs first, so that "every cell numbered" means "run now".
        _menu(page, "Edit", "Clear Outputs of All Cells")
        _wait(page, "the outputs to be cleared", JS_ALL_CLEARED, timeout=10_000)
        _menu(page, "Run", "Run All Cells")
        # Run All started (a cell queued/running or numbered) ...
        _wait(page, "Run All Cells to start", """() => [...document.querySelectorAll(
            '.jp-NotebookPanel:not(.lm-mod-hidden) .jp-CodeCell .jp-InputPrompt')]
            .some(p => /\\[(\\*|\\d+)\\]/.test(p.textContent))""", timeout=30_000)
        # ... and finished: every code cell numbered, kernel idle
        _wait(page, "every code cell to run", JS_ALL_RUN, timeout=RUN_ALL_MS)
        _wait(page, "the kernel to be idle after Run All", JS_KERNEL_IDLE, KERNEL_STATUS,
              timeout=RUN_ALL_MS)
        t_run = time.monotonic() - t0 - t_open
        errors = page.evaluate(JS_ERRORS)
        assert not errors, f"{notebook}: errors after Run All:\n" + "\n".join(errors)

        n = page.evaluate(JS_EXPLORER_COUNT)
        assert n > explorer_index, f"{notebook}: {n} explorer(s) rendered after Run All"
        explorer = page.locator(EXPLORER_SEL).nth(explorer_index)
        explorer.scroll_into_view_if_needed(timeout=10_000)
        img = explorer.locator("img.widget-image").first
        _wait(page, "the explorer image", "(e) => e.complete && e.naturalWidth > 0",
              img.element_handle(), timeout=UPDATE_MS)
        before = img.evaluate(JS_IMAGE_BYTES)
        if explorer.locator(".widget-slider").count():
            slider = explorer.locator(".widget-slider").first
            readout = slider.locator(".widget-readout")
            value_before = readout.text_content()
            # as a person: focus the slider handle, press the right arrow key
            handle = slider.locator(".noUi-handle").first
            handle.focus()
            # one step up, or down when the explorer starts at the slider's top
            at_top = handle.evaluate(
                "(h) => h.getAttribute('aria-valuenow') === h.getAttribute('aria-valuemax')")
            page.keyboard.press("ArrowLeft" if at_top else "ArrowRight")
        else:
            # an explorer of discrete choices: pick the next option of its
            # first drop-down list, as a person would
            select = explorer.locator(".widget-dropdown select").first
            readout = select
            value_before = select.evaluate("(e) => e.value")
            options = select.evaluate("(e) => [...e.options].map(o => o.value)")
            nxt = options[(options.index(value_before) + 1) % len(options)]
            select.select_option(nxt)
        _wait(page, "the control value to change",
              "([e, v]) => (e.tagName === 'SELECT' ? e.value : e.textContent) !== v",
              [readout.element_handle(), value_before], timeout=10_000)
        value_after = readout.evaluate(
            "(e) => e.tagName === 'SELECT' ? e.value : e.textContent")
        _wait(page, "the explorer image to change",
              "([e, src]) => e.src !== src && e.complete && e.naturalWidth > 0",
              [img.element_handle(), before["src"]], timeout=UPDATE_MS)
        _wait(page, "the kernel to be idle after the update", JS_KERNEL_IDLE, KERNEL_STATUS,
              timeout=UPDATE_MS)
        # a value never computed: the exact picture comes from a background
        # thread, after the nearest one; its status line ends the update
        status_el = explorer.locator(".cc-status").first.element_handle()
        _wait(page, "the status line to report the update",
              "(e) => /updated in \\d+ ms|Error/.test(e.textContent)", status_el,
              timeout=UPDATE_MS)
        after = img.evaluate(JS_IMAGE_BYTES)
        t_update = time.monotonic() - t0 - t_open - t_run

        assert after["width"] > 0
        assert base64.b64decode(after["b64"]) != base64.b64decode(before["b64"]), (
            f"{notebook}: slider moved {value_before} -> {value_after} but the image is "
            "byte-identical")
        errors = page.evaluate(JS_ERRORS)
        assert not errors, f"{notebook}: errors after moving the slider:\n" + "\n".join(errors)
        # the explorer's status line reports the update, and no error
        status = explorer.locator(".cc-status").first.text_content(timeout=10_000)
        assert re.search(r"updated in \d+ ms", status) and "Error" not in status, (
            f"{notebook}: status line after the update: {status!r}")
        page_errors = lab_page.errors[errors_before:]
        assert not page_errors, f"{notebook}: uncaught exceptions in JupyterLab: {page_errors}"
        if os.environ.get("BROWSER_TESTS_SCREENSHOTS"):
            page.screenshot(path=str(Path(os.environ["BROWSER_TESTS_SCREENSHOTS"])
                                     / f"{workspace}.png"))
        print(f"{notebook}: open {t_open:.1f} s, run all {t_run:.1f} s, "
              f"slider {value_before} -> {value_after}, update {t_update:.1f} s")
        ok = True
    except BaseException:
        shot = tmp_path / f"{workspace}.png"
        try:
            page.screenshot(path=str(shot), full_page=True)
            print(f"screenshot of the failure: {shot}")
        except Exception:  # noqa: BLE001 - best effort only
            pass
        raise
    finally:
        try:
            if ok:
                lab_page.close_notebook()
        except Exception:  # noqa: BLE001 - a page that cannot close is loaded anew
            ok = False
        if not ok:                      # the next chapter starts from a fresh page
            lab_page.reset()
        # stop this notebook's kernel (the server shuts down at the end anyway)
        try:
            for s in lab.api("/api/sessions"):
                if s.get("path", "").endswith(notebook):
                    lab.api(f"/api/sessions/{s['id']}", method="DELETE")
        except (urllib.error.URLError, OSError):
            pass
