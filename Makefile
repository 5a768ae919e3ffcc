# rotalign build: `make test` and `make demo` work on a fresh clone (they make .venv first).
SHELL := bash
.SHELLFLAGS := -euo pipefail -c
.DEFAULT_GOAL := test

PYTHON ?= python3
VENV := .venv
BIN := $(CURDIR)/$(VENV)/bin
export VIRTUAL_ENV := $(CURDIR)/$(VENV)
RUST_SRCS := $(shell find crates -name '*.rs' -o -name Cargo.toml) Cargo.toml Cargo.lock
PY_DIRS := python tests bench tools
# Dependencies are read from pyproject.toml (project + dev), so they are listed once. Python
# 3.10 has no tomllib: tomli (the same parser) is installed into the venv first there.
DEPS_CMD := import importlib, sys; \
	tomllib = importlib.import_module('tomllib' if sys.version_info >= (3, 11) else 'tomli'); \
	p = tomllib.load(open('pyproject.toml', 'rb'))['project']; \
	print('\n'.join(p['dependencies'] + p['optional-dependencies']['dev']))

.PHONY: test lint bench demo browser venv wheel requirements clean

# Virtual environment with every Python dependency from PyPI.
$(VENV)/.deps: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -c "import sys; sys.exit(sys.version_info < (3, 11))" || $(BIN)/pip install -q "tomli>=2"
	$(BIN)/python -c "$(DEPS_CMD)" > $(VENV)/requirements.txt
	$(BIN)/pip install -q -r $(VENV)/requirements.txt
	touch $@

# The extension, rebuilt only when Rust sources, manifests or pyproject change.
$(VENV)/.ext: $(VENV)/.deps $(RUST_SRCS) pyproject.toml
	$(BIN)/maturin develop --release -q
	touch $@

venv: $(VENV)/.ext

test: $(VENV)/.ext
	# The core's tests (the bindings hold none; clippy below checks them, maturin builds them).
	cargo test --release -p rotalign-core
	cargo clippy --all-targets -- -D warnings
	cargo fmt --all --check
	RUSTDOCFLAGS="-D warnings" cargo doc -p rotalign-core --no-deps -q
	$(BIN)/ruff check $(PY_DIRS)
	$(BIN)/ruff format --check $(PY_DIRS)
	$(BIN)/mypy
	$(BIN)/pytest -q -n auto --dist loadfile

lint: $(VENV)/.deps
	cargo clippy --all-targets -- -D warnings
	cargo fmt --all --check
	RUSTDOCFLAGS="-D warnings" cargo doc -p rotalign-core --no-deps -q
	$(BIN)/ruff check $(PY_DIRS)
	$(BIN)/ruff format --check $(PY_DIRS)
	$(BIN)/mypy

bench: $(VENV)/.ext
	cargo bench -p rotalign-core --benches
	for f in bench/*.py; do $(BIN)/python "$$f"; done

# A release wheel for users without a Rust toolchain: abi3 (one wheel for CPython >= 3.10),
# tagged manylinux when the toolchain allows (maturin checks the symbols it links), in dist/.
DIST ?= dist
wheel: $(VENV)/.deps
	rm -f $(DIST)/rotalign-*.whl
	$(BIN)/maturin build --release --strip --out $(DIST) -q
	@ls $(DIST)/rotalign-*.whl

# The dependency list as `make venv` reads it, with any interpreter (tests/test_wheel.py runs
# it under Python 3.10, which has no tomllib).
requirements:
	@$(PYTHON) -c "$(DEPS_CMD)"

# The end-to-end demo on defaults: a scheme analysis, a log, and the paper reproduced as a
# report in out/paper/ (index.html, summary.json, figures/).
demo: $(VENV)/.ext
	mkdir -p out
	$(BIN)/rotalign analyze --scheme improved --json out/analyze.json && $(BIN)/rotalign simulate --scheme improved --sensor paper --seed 1 --out out/demo.csv && $(BIN)/rotalign paper --out out/paper

# Debian's chromium for the report's headless-browser test (installed only when missing;
# apt-get needs root, which the project's machines and CI have).
browser:
	@command -v chromium >/dev/null 2>&1 || { \
	  export DEBIAN_FRONTEND=noninteractive; \
	  apt-get install -y -q chromium >/dev/null 2>&1 || { apt-get update -q >/dev/null && apt-get install -y -q chromium >/dev/null; }; }
	@command -v chromium

clean:
	rm -rf $(VENV) out target dist
