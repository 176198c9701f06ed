# Executable edition of "Analytical determination of the attack transient in a
# clarinet with time-varying blowing pressure" -- build and test entry points.
#
#   make book       set-up (if needed) + HTML book in _build/html/
#   make format-check  notebook code formatted by ruff (part of unit-tests)
#   make import-contract  the package's layers and no import cycle (import-linter;
#                   part of unit-tests)
#   make test       chromium check (installs Debian's chromium if it can) +
#                   set-up (if needed) + unit tests + notebooks (nbval) + book
#                   + browser tests of the book and of JupyterLab (tests/browser)
#   make chromium   only the chromium step of `make test` (see below)
#   make notebooks  re-execute the chapter notebooks in place (refresh outputs)
#   make benchmark  speed table (benchmarks/run.py)
#   make readme-figure  redraw docs/readme_figure.png
#   make clean      remove build outputs and caches (keeps .venv and node_modules)
#   make distclean  also remove .venv and node_modules
#
# The set-up is idempotent: stamp files in .venv/ and node_modules/ record
# what was installed, so it is quick when nothing changed.

SHELL := /bin/bash
.SHELLFLAGS := -euo pipefail -c
.DEFAULT_GOAL := book
.DELETE_ON_ERROR:

PYTHON ?= python3
NPM ?= npm
VENV := .venv
VPY := $(VENV)/bin/python
VBIN := $(VENV)/bin
# -W -n --keep-going: any warning (or failing cell) fails the build after
# reporting all of them; --all: fresh Sphinx environment, so warnings of
# unchanged pages are reported again on every build.
JB_FLAGS := -W -n --keep-going --all

# pytest-xdist workers of the unit and browser tests (the machine's cores)
TEST_WORKERS ?= 2

STAMP_REQ := $(VENV)/.stamp-requirements
STAMP_PKG := $(VENV)/.stamp-package
STAMP_KERNEL := $(VENV)/.stamp-kernel
STAMP_NPM := node_modules/.stamp-npm-ci
STAMP_ASSETS := node_modules/.stamp-assets

ASSETS := book/_assets
HTML_MANAGER := node_modules/@jupyter-widgets/html-manager

# Every chapter notebook of book/ (the article's 01-13 and the chapters beyond it).
CHAPTERS := $(sort $(wildcard book/*.ipynb))

export MPLBACKEND := Agg
# clarinet_core's on-disk caches (sweep results, openwind runs, explorer
# frames; clarinet_core/cache.py) stay in this clone, under _build/, so that
# `make clean` removes them; outside make they go to the user cache directory.
export CLARINET_CACHE_DIR ?= $(CURDIR)/_build/.cache
# Use the kernelspec of .venv even if the user has one of the same name.
export JUPYTER_PREFER_ENV_PATH := 1
export PIP_DISABLE_PIP_VERSION_CHECK := 1
export PYDEVD_DISABLE_FILE_VALIDATION := 1

.PHONY: book test notebooks setup venv assets chromium unit-tests format-check import-contract nbval nbval-for-book html browser-tests benchmark readme-figure clean distclean

# ---------------------------------------------------------------- set-up --

setup: venv assets

venv: $(STAMP_REQ) $(STAMP_PKG) $(STAMP_KERNEL)

$(VPY):
	$(PYTHON) -m venv $(VENV)

# The pinned requirements are installed by uv (itself pinned, installed by the
# venv's pip): the same versions from the same index as `pip install -r`, in
# seconds where pip takes a minute and a half.  --compile-bytecode, as pip
# does: where PYTHONDONTWRITEBYTECODE is set, Python would otherwise compile
# every module again at every import (an import of the package took 7.4 s
# instead of 2.5 s).
UV_VERSION := 0.13.15
UV := $(VBIN)/uv

$(STAMP_REQ): requirements.txt | $(VPY)
	$(VPY) -m pip install -q uv==$(UV_VERSION)
	$(UV) pip install --compile-bytecode --python $(VPY) -r requirements.txt
	touch $@

# Editable install: later edits of clarinet_core/ need no reinstall.
$(STAMP_PKG): pyproject.toml $(STAMP_REQ)
	$(UV) pip install --python $(VPY) -e .
	touch $@

# Kernelspec "python3" inside .venv (used by nbconvert, nbval, jupyter-book).
$(STAMP_KERNEL): $(STAMP_REQ)
	$(VPY) -m ipykernel install --sys-prefix --name python3 --display-name "Python 3 (ipykernel)"
	touch $@

$(STAMP_NPM): package.json package-lock.json
	$(NPM) ci --ignore-scripts --no-audit --no-fund
	touch $@

# Offline JavaScript for the HTML book, served from _build/html/_static/
# (book/_assets/ is listed in html_static_path in _config.yml).
assets: $(STAMP_ASSETS)

# (Makefile: a change of the files copied renews them)
$(STAMP_ASSETS): $(STAMP_NPM) Makefile
	rm -rf $(ASSETS)
	mkdir -p $(ASSETS)/mathjax $(ASSETS)/html-manager/dist
	cp -R node_modules/mathjax/es5 $(ASSETS)/mathjax/es5
	# only tex-mml-chtml.js is loaded (mathjax_path in _config.yml); the other
	# combined builds (14 MB) are never requested, and the book has a size budget
	cd $(ASSETS)/mathjax/es5 && rm -f tex-svg-full.js tex-mml-svg.js tex-svg.js \
	  tex-chtml-full-speech.js mml-svg.js tex-chtml-full.js tex-chtml.js mml-chtml.js node-main.js
	cp node_modules/mathjax/LICENSE $(ASSETS)/mathjax/
	cp $(HTML_MANAGER)/dist/embed.js $(HTML_MANAGER)/dist/embed.js.LICENSE.txt $(ASSETS)/html-manager/dist/
	cp $(HTML_MANAGER)/dist/*.woff $(HTML_MANAGER)/dist/*.woff2 $(HTML_MANAGER)/dist/*.ttf \
	   $(HTML_MANAGER)/dist/*.eot $(HTML_MANAGER)/dist/*.svg $(ASSETS)/html-manager/dist/
	touch $@

# Chromium for the browser tests (not needed by `make book`).
#   CHROMIUM=/path   use exactly this executable; if it is not an executable
#                    file, stop at once (nothing is installed);
#   CHROMIUM unset   use `chromium` on PATH; if there is none, install
#                    Debian's chromium with apt-get when this user can (root,
#                    or passwordless sudo), else stop at once with the command
#                    to run;
#   CHROMIUM_INSTALL=never  never install (stop instead); default `auto`.
# `make test` runs this first, before the set-up and any test; the browser
# tests get the same path through $CHROMIUM (exported by browser-tests).
CHROMIUM_INSTALL ?= auto

chromium:
	@die() { printf 'make chromium: %s\n' "$$@" >&2; exit 1; }; \
	case "$(CHROMIUM_INSTALL)" in auto|never) ;; \
	  *) die "CHROMIUM_INSTALL=$(CHROMIUM_INSTALL): expected auto or never";; esac; \
	if [ -n "$${CHROMIUM:-}" ]; then \
	  { [ -f "$$CHROMIUM" ] && [ -x "$$CHROMIUM" ]; } || die \
	    "CHROMIUM=$$CHROMIUM is not an executable file (chromium is needed by the browser tests)." \
	    "Fix the path, or run 'unset CHROMIUM' to use chromium on PATH (installed if possible)."; \
	  exe=$$CHROMIUM; \
	elif exe=$$(command -v chromium); then :; \
	else \
	  as=; \
	  if [ "$(CHROMIUM_INSTALL)" = never ]; then why="CHROMIUM_INSTALL=never"; \
	  elif ! command -v apt-get >/dev/null; then why="no apt-get"; \
	  elif [ "$$(id -u)" -eq 0 ]; then as=env; \
	  elif command -v sudo >/dev/null && sudo -n true 2>/dev/null; then as="sudo env"; \
	  else why="not root, and no passwordless sudo"; fi; \
	  [ -n "$$as" ] || die \
	    "chromium (needed by the browser tests) is not on PATH, and make cannot install it ($$why)." \
	    "Run:    sudo apt-get install -y chromium" \
	    "(or set CHROMIUM=/path/to/chromium), then make test again."; \
	  echo "make chromium: no chromium on PATH; installing Debian's chromium (apt-get)"; \
	  $$as DEBIAN_FRONTEND=noninteractive apt-get update; \
	  $$as DEBIAN_FRONTEND=noninteractive apt-get install -y -o DPkg::Lock::Timeout=300 chromium; \
	  exe=$$(command -v chromium) || die "apt-get installed chromium, but there is no chromium on PATH"; \
	fi; \
	echo "make chromium: $$exe ($$("$$exe" --version 2>/dev/null || echo 'version unknown'))"

# ------------------------------------------------------------------ book --

book: setup html
	@echo "The book is at $(CURDIR)/_build/html/index.html"
	@echo "(or serve it: $(VPY) -m http.server -d _build/html)"

# _build/html is removed first: Sphinx 7.4 does not overwrite static files
# that already exist in the output (stale offline assets otherwise).
# CLARINET_STATIC_EXPLORERS=1: the explorers precompute their pictures over
# slider grids (clarinet_core/book/live.py), so that the sliders of the HTML
# book work with no kernel (`make nbval` and JupyterLab stay live).
# The chapters' executed copies live in the jupyter-cache $(NB_CACHE)
# (`execute_notebooks: cache`).  A plain `make html` empties it first, so that
# every chapter is executed against the package as it is now; `make test`
# fills it with nbval's run just before (nbval-for-book) and passes
# REUSE_EXECUTED=1, so that each chapter is executed once per `make test`.
NB_CACHE := _build/.jupyter_cache


html: setup
	rm -rf _build/html $(if $(REUSE_EXECUTED),,$(NB_CACHE))
	CLARINET_STATIC_EXPLORERS=1 $(VBIN)/jupyter-book build . $(JB_FLAGS)

# ------------------------------------------------------------------ test --

# 0. chromium (first, so that a missing browser stops `make test` within
#    seconds, before the set-up and the long steps), then the set-up,
# 1. unit tests (pytest exit code 5 = "no tests collected" is not a failure
#    while tests/ is still empty), 2. every notebook executed by nbval,
#    3. the book built with warnings as errors, 4. the browser tests of the
#    built book and of a JupyterLab session (need step 3).
# The set-up is a step of the recipe, not a prerequisite, so that it never
# runs beside (or before) the chromium check, even with `make -j`.
test: chromium
	$(MAKE) --no-print-directory setup
	$(MAKE) --no-print-directory unit-tests
	$(MAKE) --no-print-directory nbval-for-book
	$(MAKE) --no-print-directory html REUSE_EXECUTED=1
	$(MAKE) --no-print-directory browser-tests
	@echo "make test: all steps passed"

# The chapters' code is formatted by ruff (line length 88, pyproject.toml);
# `$(VBIN)/ruff format book/` fixes what this reports.
format-check: setup
	$(VBIN)/ruff format --check --diff book/

# The layers of clarinet_core (book support > experiments > theory > model >
# numerics) and no import cycle between sibling modules: import-linter,
# configured in pyproject.toml.
import-contract: setup
	$(VBIN)/lint-imports

# --dist worksteal: each worker starts on its half of the tests and an idle
# one takes the tail of the other's queue (tests/conftest.py puts the wheel's
# module first); --hypothesis-profile=ci: the same examples in every run.
unit-tests: setup format-check import-contract
	@if [ -d tests ]; then \
	  rc=0; $(VPY) -m pytest tests/ --ignore=tests/browser -n $(TEST_WORKERS) --dist worksteal --hypothesis-profile=ci --durations=10 || rc=$$?; \
	  if [ $$rc -eq 5 ]; then echo "pytest: no unit tests collected in tests/ (exit 5), continuing"; \
	  elif [ $$rc -ne 0 ]; then exit $$rc; fi; \
	else echo "no tests/ directory, skipping unit tests"; fi

# Real clients (tests/browser/, marker `browser`): Playwright + Debian
# chromium on the built book served from 127.0.0.1, and a JupyterLab session
# (run all, move a slider), on $(TEST_WORKERS) workers that share each page visit
# (conftest.once_per_run), with --dist worksteal and the JupyterLab Run All
# tests spread through the list (tests/browser/conftest.py), so that both
# workers get about half of them. Needs _build/html (`make html`); with
# BROWSER_TESTS_REQUIRED=1 a missing book or chromium is a failure, not a skip.
# Chromium: the one `make chromium` checked ($CHROMIUM, else `chromium` on
# PATH), exported as $CHROMIUM (read by tests/browser/conftest.py).
browser-tests: chromium setup
	@t0=$$(date +%s); rc=0; \
	CHROMIUM="$${CHROMIUM:-$$(command -v chromium)}"; export CHROMIUM; \
	BROWSER_TESTS_REQUIRED=1 $(VPY) -m pytest tests/browser -m browser -rs --durations=10 \
	  -n $(TEST_WORKERS) --dist worksteal || rc=$$?; \
	echo "browser tests: exit $$rc in $$(( $$(date +%s) - t0 )) s"; exit $$rc

NBVAL_OPTS := --nbval-lax --nbval-current-env --nbval-cell-timeout=600 book/

nbval: setup
	$(VPY) -m pytest $(NBVAL_OPTS)

# nbval in the book's static-explorer mode, keeping each executed chapter
# (outputs and widget state) in $(NB_CACHE) for `make html REUSE_EXECUTED=1`
# (tests/plugins/nbval_cache.py).  Two chapters at once, a whole chapter per
# worker (--dist loadfile), chapter 15's openwind runs first and the ledger of
# chapter 18 last (the plugin orders them): 460 s against 616 s one after the
# other in the same conditions, where chapter 15's runs kept one core idle for
# four minutes.
nbval-for-book: setup
	rm -rf $(NB_CACHE)
	CLARINET_STATIC_EXPLORERS=1 CLARINET_NBVAL_CACHE=$(NB_CACHE) \
	  PYTHONPATH=tests/plugins $(VPY) -m pytest -p nbval_cache -n $(TEST_WORKERS) \
	  --dist loadfile --durations=15 $(NBVAL_OPTS)

# ------------------------------------------------------------- notebooks --

notebooks: setup
	$(VBIN)/jupyter nbconvert --to notebook --execute --inplace \
	  --ExecutePreprocessor.kernel_name=python3 \
	  --ExecutePreprocessor.timeout=600 \
	  $(CHAPTERS)

# ------------------------------------------------------ benchmark, figure --

# Speed figures (a table against in-process baselines; not a test).
benchmark: setup
	$(VPY) benchmarks/run.py

# The README's figure, drawn by clarinet_core (Fig. sim09).
readme-figure: setup
	$(VPY) -c "from clarinet_core.book.figures.interruption import save_readme_figure; print(save_readme_figure('docs/readme_figure.png'))"

# ----------------------------------------------------------------- clean --

clean:
	rm -rf _build build dist $(ASSETS) $(STAMP_ASSETS) .pytest_cache .hypothesis .jupyter_cache
	find . -path ./.venv -prune -o -path ./node_modules -prune -o \
	  \( -name __pycache__ -o -name .ipynb_checkpoints \) -type d -print0 | xargs -0 rm -rf

distclean: clean
	rm -rf $(VENV) node_modules *.egg-info
