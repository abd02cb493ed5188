# Two entry points: `make demo` (the main job) and `make test` (lint + tests).
# Both build .venv on first use, so a fresh machine needs nothing else.
PYTHON ?= $(shell command -v python3.11 || command -v python3.10 || command -v python3)
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# pytest-xdist workers: most tests wait on processes and sockets, so two share two cores
TEST_JOBS ?= 2

.PHONY: demo test lint venv clean

$(STAMP): pyproject.toml constraints.txt
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet -c constraints.txt -e ".[all,dev]"
	$(BIN)/python -m branchguard.data.meshpeople \
		|| echo "anny's model did not build: synth-6 and its tests will say why"
	touch $(STAMP)

venv: $(STAMP)

demo: $(STAMP)
	$(BIN)/branchguard demo

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks

# --dist loadfile: each test file runs on one worker, so a file's fixtures (a Ray cluster,
# the exported C edge) are built once; --dist loadgroup would group by marks, but with
# pytest 9.2 it silently does not (pytest-dev/pytest-xdist#1386); the files' order: tests/conftest.py
test: lint
	$(BIN)/python -m pytest -q -n $(TEST_JOBS) --dist loadfile --no-loadscope-reorder --durations=25

clean:
	rm -rf $(VENV) build *.egg-info src/*.egg-info .pytest_cache .ruff_cache
