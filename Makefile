# The two commands of the README: `make train` and `make test`. Both run `make setup` first, which
# only installs (idempotent: it does nothing when pyproject.toml and constraints.txt are unchanged).
# `make test-fast`: the tests not marked slow (under 3 minutes), while editing; `make lint`: ruff and the
# one-way imports (import-linter, contracts in .importlinter); CI (.ci/run) runs lint, then make test.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.setup-stamp
export MUJOCO_GL ?= osmesa
export PYOPENGL_PLATFORM ?= osmesa

.PHONY: setup train test test-fast lint bench system-deps clean

setup: $(STAMP)

$(STAMP): pyproject.toml constraints.txt
	@$(MAKE) --no-print-directory system-deps
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip wheel setuptools
	$(PY) -m pip install --quiet -c constraints.txt -e ".[control,text,test]"
	@touch $(STAMP)

# libosmesa6: offscreen MuJoCo rendering (MUJOCO_GL=osmesa). Installed only when missing.
system-deps:
	@if ! ldconfig -p 2>/dev/null | grep -q libOSMesa; then \
	  if command -v apt-get >/dev/null && [ "$$(id -u)" = 0 ]; then \
	    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libosmesa6 >/dev/null) \
	      || echo "warning: could not install libosmesa6; offscreen rendering will be unavailable"; \
	  else echo "warning: libosmesa6 missing (install it with your package manager for offscreen rendering)"; fi; \
	fi

train: setup
	$(PY) train.py experiment=homeostatic_ddqn

test: setup
	$(PY) -m pytest -q -x --timeout=900

test-fast: setup
	$(PY) -m pytest -q -m "not slow"

lint: setup
	$(VENV)/bin/ruff check .
	$(VENV)/bin/lint-imports

bench: setup
	$(PY) benchmarks/homeostatic_env.py

clean:
	rm -rf runs outputs multirun .pytest_cache
