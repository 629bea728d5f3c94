# Two entry points for a fresh machine; each makes its own virtual environment.
#   make run   - set up and run the main job: the thesis' incline-with-sinusoid scenario (Section
#                6.3.1) in SIL, with and without VBS, report in out/sil/report.md
#   make test  - set up and run every test (what .ci/run runs)
VENV ?= .venv
PYTHON ?= python3
PY := $(VENV)/bin/python
# make test: the tests in this many pytest-xdist workers, a test file per worker at a time (module
# fixtures run once); many tests wait on processes and real time, so two halve the wall time on 2 cores
TEST_WORKERS ?= 2

.PHONY: run test validate bench native describe-dbc clean

# the native build (configs/native.py): the loop's modules compiled by mypyc into $(VENV)/auv-native,
# used by every process while their sources are unchanged since the build. Rebuilt when a source of
# those packages changes; where it cannot be built (no C compiler) everything runs the Python sources
NATIVE_SRC := $(wildcard plant_sim/*.py autopilot/*.py autopilot/control/*.py configs/*.py configs/wire/*.py)

$(VENV)/.run-installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[sim]'
	touch $@

# the dev install extends the run install (make test after make run adds the test tools, and neither
# reinstalls the environment nor rebuilds the native modules, which follow .run-installed)
$(VENV)/.dev-installed: $(VENV)/.run-installed pyproject.toml
	$(PY) -m pip install -q -e '.[dev]'
	# the ground station of the tests; --no-deps: its GUI dependencies (wx, opencv, vtk) are not needed headless
	$(PY) -m pip install -q --no-deps MAVProxy==1.8.75
	touch $@

$(VENV)/.native-built: $(VENV)/.run-installed scripts/build_native.py $(NATIVE_SRC)
	$(PY) scripts/build_native.py || echo "make native: not built (above); the Python sources run instead"
	touch $@

native: $(VENV)/.native-built

# after an edit of configs/can/auv.dbc: its description, which the nodes start from (scripts/describe_dbc.py)
describe-dbc: $(VENV)/.run-installed
	$(PY) scripts/describe_dbc.py

run: $(VENV)/.run-installed $(VENV)/.native-built
	$(PY) -m sil run configs/scenarios/s6.3.1_novbs.yaml configs/scenarios/s6.3.1_vbs.yaml --out out/sil

validate: $(VENV)/.run-installed
	$(PY) -m plant_sim validate

# the tests run the Python sources (AUV_PURE_PYTHON: what a target without a compiler runs);
# tests/sil/test_native.py flies the native build beside them and compares the two bit for bit
test: $(VENV)/.dev-installed $(VENV)/.native-built
	$(PY) -m ruff check .
	$(PY) -m mypy
	AUV_PURE_PYTHON=1 $(PY) -m pytest -q -n $(TEST_WORKERS) --dist loadfile

bench: $(VENV)/.run-installed $(VENV)/.native-built
	$(PY) -m plant_sim bench
	$(PY) -m sil bench

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache
