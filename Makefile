# qcsep: two commands do everything on a fresh machine: `make lab` and `make test`.
# Another interpreter: make lab PYTHON=/path/to/python3.12 (any Python >= 3.11).
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
# What is installed: `lab` only what JupyterLab needs, `app` adds Voila, `test` the whole test toolchain.
LAB_STAMP := $(VENV)/.installed-lab
APP_STAMP := $(VENV)/.installed-app
STAMP := $(VENV)/.installed-test
DOCS_STAMP := $(VENV)/.installed-docs
LINT_STAMP := $(VENV)/.installed-lint
PORT ?= 8888
# The lock: exact versions of everything the tests, Lab, the app and Binder install (`make lock` refreshes it).
LOCK := constraints.txt
PIP_INSTALL = $(PY) -m pip install --quiet --constraint $(LOCK)

.PHONY: install lab test test-fast bench figures app student binder-link docs lint lock clean help

help:
	@echo "make lab      create .venv, install, open JupyterLab at notebooks/00_index.ipynb"
	@echo "make test     create .venv if needed, install, run every test (unit, doctest, notebooks, browser)"
	@echo "make test-fast  unit, property and doctests only (no notebooks, no browser): the inner loop"
	@echo "make bench    run the benchmarks in bench/ (ratios against a baseline measured in the same run)"
	@echo "make figures  write every figure the notebooks show to figures/ (PNG, SVG, PDF)"
	@echo "make app      serve the explorer dashboard with Voila"
	@echo "make student  write the student edition (no solutions, no outputs) to student/"
	@echo "make docs     build the documentation site into docs/_build/html (notebooks executed, warnings are errors, links checked)"
	@echo "make lint     ruff check, ruff format --check and mypy on the model modules"
	@echo "make binder-link  print the Binder links of this repository (from git remote origin)"
	@echo "make lock     re-resolve pyproject's bounds in a clean venv and write the pins to $(LOCK)"
	@echo "PYTHON=...    the interpreter that creates .venv (default python3, needs >= 3.11)"

$(PY):
	$(PYTHON) -m venv $(VENV)

# Reinstall when the project metadata or the lock changes, always at the locked versions (a new upstream
# release changes nothing until `make lock` is run on purpose); then compile the numba kernels once
# (tools/compile_kernels.py). A first `make lab` takes minutes: each step says what it does and how long it
# takes, and pip (not quiet here) lists what it installs.
$(LAB_STAMP): pyproject.toml $(LOCK) | $(PY)
	@echo "[make lab 1/3] updating pip"
	$(PIP_INSTALL) pip
	@echo "[make lab 2/3] installing qcsep with JupyterLab (.[lab], about 1.1 GB; several minutes on a first run)"
	$(PY) -m pip install --constraint $(LOCK) --progress-bar on -e '.[lab]'
	@echo "[make lab 3/3] compiling the switching model once (numba, about 2 minutes of CPU; cached for later sessions)"
	$(PY) tools/compile_kernels.py
	touch $@

$(APP_STAMP): pyproject.toml $(LOCK) | $(PY)
	$(PIP_INSTALL) pip
	$(PIP_INSTALL) -e '.[lab,app]'
	$(PY) tools/compile_kernels.py
	touch $@

# The test environment is the whole toolchain: every extra, so CI's lint, docs and tests share one install.
$(STAMP): pyproject.toml $(LOCK) | $(PY)
	$(PIP_INSTALL) pip
	$(PIP_INSTALL) -e '.[test,lab,app,docs,lint]'
	$(PY) tools/compile_kernels.py
	touch $@ $(LAB_STAMP) $(APP_STAMP) $(DOCS_STAMP) $(LINT_STAMP)

# The lock is made from pyproject's lower bounds in a throw-away venv (plain pip: resolve, install, freeze),
# so it holds exactly what a fresh install resolves to today, for every extra the Makefile and Binder install.
# Run it on purpose (a new upstream release, a changed bound), then `make test`, and commit both.
LOCK_VENV := .lock-venv
lock:
	rm -rf $(LOCK_VENV)
	$(PYTHON) -m venv $(LOCK_VENV)
	$(LOCK_VENV)/bin/python -m pip install --quiet --upgrade pip
	$(LOCK_VENV)/bin/python -m pip install --quiet -e '.[test,lab,app,docs,lint]'
	$(LOCK_VENV)/bin/python tools/write_lock.py $(LOCK)
	rm -rf $(LOCK_VENV)

install: $(STAMP)

$(DOCS_STAMP): pyproject.toml $(LOCK) | $(PY)
	$(PIP_INSTALL) pip
	$(PIP_INSTALL) -e '.[docs]'
	$(PY) tools/compile_kernels.py
	touch $@

$(LINT_STAMP): pyproject.toml $(LOCK) | $(PY)
	$(PIP_INSTALL) -e '.[lint]'
	touch $@

# JupyterLab refuses to run as root without --allow-root (containers, CI machines).
ROOT_FLAG := $(if $(filter 0,$(shell id -u)),--allow-root,)

# Lab's root is the repository (README.md, figures/, notebooks/ in its file browser); it opens the index.
lab: $(LAB_STAMP)
	@echo "[make lab] starting JupyterLab at notebooks/00_index.ipynb (Ctrl-C twice to stop)"
	$(VENV)/bin/jupyter lab $(ROOT_FLAG) --ServerApp.root_dir=. --ServerApp.port=$(PORT) \
		--LabApp.default_url=/lab/tree/notebooks/00_index.ipynb

# pytest-xdist runs the suite on every core; --dist loadfile keeps a file (a notebook's cells, a module's
# fixtures and servers) on one worker.
TEST_WORKERS ?= auto
PYTEST = $(PY) -m pytest -n $(TEST_WORKERS) --dist loadfile

test: $(STAMP)
	$(PYTEST)

# The inner loop: unit, property and doctests (qcsep/ and tests/ name no notebook, so nbval runs nothing).
test-fast: $(STAMP)
	$(PYTEST) -m "not browser and not slow" qcsep tests

bench: $(STAMP)
	@for script in bench/bench_*.py; do echo "== $$script"; $(PY) $$script || exit 1; done

figures: $(LAB_STAMP)
	$(PY) -m qcsep figures --out figures --format png,svg,pdf

# A projector dashboard, not Lab: its own port (Voila's 8866, so Lab on 8888 can run beside it), a random token in
# the URL it prints (any local user could otherwise run code in its kernels), loopback only unless asked:
# make app APP_IP=0.0.0.0 serves the class network (the token still guards it), APP_PORT=... another port.
APP_PORT ?= 8866
APP_IP ?= 127.0.0.1
app: $(APP_STAMP)
	$(VENV)/bin/voila notebooks/09_explorer.ipynb --token --Voila.ip=$(APP_IP) --port=$(APP_PORT)

student: $(LAB_STAMP)
	$(PY) -m qcsep student --out student

# The site: Sphinx executes every notebook (two at a time) and fails on any warning; then every internal link
# and anchor of the built pages is checked. Incremental: a second run re-reads (and re-executes) only what changed.
docs: $(DOCS_STAMP)
	$(PY) -m sphinx -b html -W --keep-going -j 2 docs docs/_build/html
	$(PY) tools/check_docs_links.py docs/_build/html

lint: $(LINT_STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .
	$(VENV)/bin/mypy

# Binder builds any public GitHub repository: the links follow from `git remote get-url origin`.
binder-link:
	@url=$$(git remote get-url origin 2>/dev/null | sed -E 's#^git@github.com:#https://github.com/#; s#\.git$$##'); \
	case "$$url" in https://github.com/*/*) slug=$${url#https://github.com/}; \
		echo "Lab:      https://mybinder.org/v2/gh/$$slug/HEAD?urlpath=lab/tree/notebooks/00_index.ipynb"; \
		echo "explorer: https://mybinder.org/v2/gh/$$slug/HEAD?urlpath=voila/render/notebooks/09_explorer.ipynb";; \
		*) echo "no GitHub remote 'origin' (git remote add origin https://github.com/OWNER/qcsep.git, push, then run this again)";; esac

clean:
	rm -rf $(VENV) $(LOCK_VENV) .pytest_cache .hypothesis .mypy_cache .ruff_cache figures student test-artifacts docs/_build docs/notebooks docs/api/generated
