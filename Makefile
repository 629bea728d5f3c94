# Two entry points for a fresh machine; each makes its own virtual environment.
#   make run   - set up and run the main job (for now: the plant validation report)
#   make test  - set up and run every test (what .ci/run runs)
VENV ?= .venv
PYTHON ?= python3
PY := $(VENV)/bin/python

.PHONY: run test lint bench clean

$(VENV)/.run-installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[sim]'
	touch $@

$(VENV)/.dev-installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[dev]'
	touch $@ $(VENV)/.run-installed

run: $(VENV)/.run-installed
	$(PY) -m plant_sim validate

test: $(VENV)/.dev-installed
	$(PY) -m ruff check .
	$(PY) -m pytest -q

bench: $(VENV)/.run-installed
	$(PY) -m plant_sim bench
	$(PY) -m sil bench

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache
