# rotalign build: `make test` and `make demo` work on a fresh clone (they make .venv first).
SHELL := bash
.SHELLFLAGS := -euo pipefail -c
.DEFAULT_GOAL := test

PYTHON ?= python3
VENV := .venv
BIN := $(CURDIR)/$(VENV)/bin
export VIRTUAL_ENV := $(CURDIR)/$(VENV)
RUST_SRCS := $(shell find crates -name '*.rs' -o -name Cargo.toml) Cargo.toml Cargo.lock
PY_DIRS := python tests bench
# Dependencies are read from pyproject.toml (project + dev), so they are listed once.
DEPS_CMD := import tomllib; p = tomllib.load(open('pyproject.toml', 'rb'))['project']; \
	print('\n'.join(p['dependencies'] + p['optional-dependencies']['dev']))

.PHONY: test lint bench demo venv clean

# Virtual environment with every Python dependency from PyPI.
$(VENV)/.deps: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -c "$(DEPS_CMD)" > $(VENV)/requirements.txt
	$(BIN)/pip install -q -r $(VENV)/requirements.txt
	touch $@

# The extension, rebuilt only when Rust sources, manifests or pyproject change.
$(VENV)/.ext: $(VENV)/.deps $(RUST_SRCS) pyproject.toml
	$(BIN)/maturin develop --release -q
	touch $@

venv: $(VENV)/.ext

test: $(VENV)/.ext
	cargo test --release --workspace
	cargo clippy --all-targets -- -D warnings
	cargo fmt --all --check
	$(BIN)/ruff check $(PY_DIRS)
	$(BIN)/ruff format --check $(PY_DIRS)
	$(BIN)/pytest -q

lint: $(VENV)/.deps
	cargo clippy --all-targets -- -D warnings
	cargo fmt --all --check
	$(BIN)/ruff check $(PY_DIRS)
	$(BIN)/ruff format --check $(PY_DIRS)

bench: $(VENV)/.ext
	cargo bench -p rotalign-core --benches
	for f in bench/*.py; do $(BIN)/python "$$f"; done

# The end-to-end demo on defaults (the one line to point elsewhere later).
demo: $(VENV)/.ext
	$(BIN)/rotalign analyze --scheme improved --json out/analyze.json && $(BIN)/rotalign simulate --scheme improved --sensor paper --seed 1 --out out/demo.csv

clean:
	rm -rf $(VENV) out target
