# Set-up is automatic: every target creates .venv and installs the project when needed.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# What `make test-fast` leaves out: see docs/testing.md.
FAST := not slow and not xvfb
# The tests run in one process per core, at most four (pytest-xdist); PARALLEL= runs one.
PARALLEL ?= -n auto --maxprocesses 4

.PHONY: run test test-fast typecheck lint bench clean assets hero docs

# A missing or too old Python, or one without venv/ensurepip (Debian/Ubuntu ship those in a
# separate package), stops here with one line saying what to install.
$(STAMP): pyproject.toml
	@test -d $(VENV) || $(PYTHON) -c 'import sys; sys.exit(sys.version_info < (3, 11))' \
	    2>/dev/null || { echo "make: '$(PYTHON)' is not Python 3.11 or newer, or is not" \
	    "installed: install Python 3.11+ or run make PYTHON=/path/to/python3.11" >&2; exit 1; }
	@test -d $(VENV) || $(PYTHON) -c 'import venv, ensurepip' 2>/dev/null || { \
	    v=$$($(PYTHON) -c 'import sys; print("%d.%d" % sys.version_info[:2])'); \
	    echo "make: '$(PYTHON)' ($$v) has no venv/ensurepip module, so it cannot make $(VENV):" \
	    "install it (Debian/Ubuntu: sudo apt-get install python$$v-venv)" >&2; exit 1; }
	test -d $(VENV) || $(PYTHON) -m venv $(VENV) || { rm -rf $(VENV); exit 1; }
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

run: $(STAMP)
	$(BIN)/swingball play

test: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy
	$(BIN)/python -m pytest $(PARALLEL)

test-fast: $(STAMP)
	$(BIN)/python -m pytest $(PARALLEL) -m "$(FAST)"

typecheck: $(STAMP)
	$(BIN)/mypy

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

bench: $(STAMP)
	$(BIN)/swingball bench physics
	$(BIN)/swingball bench lights
	$(BIN)/swingball bench overhead
	$(BIN)/swingball bench shadows
	$(BIN)/swingball bench antialias
	$(BIN)/swingball bench app
	$(BIN)/swingball bench scale

# Pages generated from the code: docs/scene-format.md from the schema, the README's key table.
docs: $(STAMP)
	$(BIN)/python tools/scene_docs.py
	$(BIN)/python tools/keys_table.py

# The README's animated picture: two runs of the default scene, follow camera, headless.
hero: $(STAMP)
	$(BIN)/swingball render --video docs/hero.webp --seconds 6.4 --fps 15 --size 960x540

assets: $(STAMP)
	$(BIN)/python tools/make_assets.py

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache .mypy_cache
