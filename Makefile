# Two commands on a fresh machine:
#   make demo   create .venv, install, run the main job on built-in data
#   make test   create .venv, install, lint + type-check + run the whole test suite (CI)
#   make test-fast  lint + the tests without the slow and dds markers (the inner loop)
# and for maintainers:
#   make calibrated-config   the full demo (cached runs reused), then its calibrated file
#                            becomes config/ita_tram.yaml, the shipped default
SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: venv demo test test-fast lint typecheck pytest bench clean browser-deps calibrated-config

venv: $(STAMP)

$(STAMP): setup.py pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -e '.[pypi-ros,sim,report,dev,dashboard,fleet]' 2>&1 \
	  | { grep -v '^WARNING: Location' || true; }
	$(PY) -c "import rclpy, numpy, mcap, filterpy, rosbags, numba, matplotlib, selenium, foxglove, distributed"
	touch $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/wr-force-monitor demo

# After a change of the reference model, the vehicle or the base file (ita_tram_paper.yaml):
# the coefficients of the shipped file must be those calibrated for the vehicle it describes.
calibrated-config: $(STAMP)
	$(VENV)/bin/wr-force-monitor demo --out out/demo
	cp out/demo/calibrated.yaml config/ita_tram.yaml
	@echo "config/ita_tram.yaml: calibrated on out/demo's grid runs (commit it with the change)"

LINTED := $(wildcard wr_force_monitor test scripts benchmarks launch)

lint: $(STAMP)
	$(VENV)/bin/ruff check $(LINTED)
	$(VENV)/bin/ruff format --check $(LINTED)

typecheck: $(STAMP)
	$(VENV)/bin/mypy

# The dashboard's tests drive Debian's headless Chromium through chromium-driver (Selenium):
# installed here when missing (CI runs as root on a fresh machine), never skipped.
browser-deps:
	@if ! command -v chromium >/dev/null || ! command -v chromedriver >/dev/null; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "installing chromium and chromium-driver (apt-get) for the dashboard's browser tests"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver >/dev/null; \
	  else \
	    echo "the dashboard's browser tests need Debian's chromium and chromium-driver: sudo apt-get install -y chromium chromium-driver" >&2; \
	    exit 1; \
	  fi; \
	fi

# pytest-xdist: one worker per core (PYTEST_WORKERS=1 for a plain serial run); each module
# (and each folder sharing a session fixture, test/conftest.py) stays on one worker.
PYTEST_WORKERS ?= auto
pytest: $(STAMP) browser-deps
	$(PY) -m pytest -q -n $(PYTEST_WORKERS) --dist loadgroup

test: lint typecheck pytest

# The inner loop while editing: lint, and every test but the slow and DDS ones.
test-fast: $(STAMP)
	$(VENV)/bin/ruff check $(LINTED)
	$(PY) -m pytest -q -m "not slow and not dds" -n $(PYTEST_WORKERS) --dist loadgroup

bench: $(STAMP)
	$(PY) benchmarks/run_all.py

clean:
	rm -rf $(VENV) out build install log *.egg-info
