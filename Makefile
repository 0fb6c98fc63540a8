# qcsep: two commands do everything on a fresh machine: `make lab` and `make test`.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
PORT ?= 8888

.PHONY: lab test test-fast bench figures app clean help

help:
	@echo "make lab      create .venv, install, open JupyterLab at notebooks/00_index.ipynb"
	@echo "make test     create .venv if needed, install, run every test (unit, doctest, notebooks, browser)"
	@echo "make bench    run the benchmarks in bench/ (ratios against a baseline measured in the same run)"
	@echo "make figures  write every figure of the paper to figures/"
	@echo "make app      serve the explorer dashboard with Voila"

$(PY):
	$(PYTHON) -m venv $(VENV)

# Reinstall when the project metadata changes.
$(STAMP): pyproject.toml | $(PY)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test,lab,app]'
	touch $(STAMP)

install: $(STAMP)

# JupyterLab refuses to run as root without --allow-root (containers, CI machines).
ROOT_FLAG := $(if $(filter 0,$(shell id -u)),--allow-root,)

lab: $(STAMP)
	$(VENV)/bin/jupyter lab $(ROOT_FLAG) --ServerApp.root_dir=notebooks --ServerApp.port=$(PORT) \
		--LabApp.default_url=/lab/tree/00_index.ipynb

test: $(STAMP)
	$(PY) -m pytest

test-fast: $(STAMP)
	$(PY) -m pytest -m "not browser and not slow"

bench: $(STAMP)
	@for script in bench/bench_*.py; do echo "== $$script"; $(PY) $$script || exit 1; done

figures: $(STAMP)
	$(PY) -m qcsep figures --out figures

app: $(STAMP)
	$(VENV)/bin/voila notebooks/09_explorer.ipynb --port=$(PORT) --TagRemovePreprocessor.remove_cell_tags=qcsep-check

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis figures test-artifacts
