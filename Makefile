# pinarm: every target creates and uses the virtual environment at .venv.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test lint venv clean bench notebook figure

# The install compiles pinarm._stepper (CMakeLists.txt): a C++ compiler and Python's headers first.
$(STAMP): pyproject.toml CMakeLists.txt src/cpp/stepper.cpp
	@command -v c++ >/dev/null 2>&1 || command -v g++ >/dev/null 2>&1 || { echo "pinarm: no C++ compiler found; install one (Debian/Ubuntu: apt-get install g++), then run make again"; exit 1; }
	@$(PYTHON) -c "import os, sys, sysconfig; sys.exit(not os.path.isfile(os.path.join(sysconfig.get_paths()['include'], 'Python.h')))" || { echo "pinarm: the Python headers (Python.h) of $(PYTHON) are missing; install them (Debian/Ubuntu: apt-get install python3-dev), then run make again"; exit 1; }
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

venv: $(STAMP)

## make demo: the main job: the paper's PID vs SMC study, report in out/compare/.
demo: $(STAMP)
	$(BIN)/pinarm info
	$(BIN)/pinarm compare --out out/compare

## make lint: ruff, mypy and the import contract (tests/test_layers.py: imports only go down).
lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks examples
	$(BIN)/ruff format --check src tests benchmarks examples
	$(BIN)/mypy
	$(BIN)/python -m pytest -q tests/test_layers.py

## make test: lint, then the whole test suite and the docstrings' examples (doctests).
test: lint
	$(BIN)/python -m pytest

## make bench: closed-loop simulation speed against the same loop in bare Pinocchio.
bench: $(STAMP)
	$(BIN)/python benchmarks/bench_simulate.py

## make figure: regenerate the README's picture from the study.
figure: $(STAMP)
	$(BIN)/pinarm compare --out out/compare
	cp out/compare/fig3_5_error_joint1.png docs/pid_vs_smc.png

## make notebook: JupyterLab on notebooks/ in the project's environment.
notebook: $(STAMP)
	$(BIN)/python -m pip install --quiet -e '.[test,notebook]'
	$(BIN)/jupyter lab notebooks/

clean:
	rm -rf $(VENV) out build dist
