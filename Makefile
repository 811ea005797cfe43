# Two commands do all the set-up on a fresh clone (see README.md):
#   make run    the main job: the PUMA on the XR4000 polishing the canopy,
#               live in Meshcat (the URL is printed), outputs in runs/
#   make test   the test suite (and ruff), under 10 minutes on 2 cores
#   (make test-slow: the long reproductions marked slow, which CI runs too)
# Each creates the virtual environment .venv and installs opspace into it
# (editable, with the dev extra) when it is missing or pyproject.toml changed.

PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin

.PHONY: run test test-slow lint format clean-venv

# constraints.txt pins every package to the versions the figures in the docs
# and the reports the tests compare against were made with (a newer numpy
# turns an SVD's signs; `pip freeze` of a working venv regenerates it).
$(VENV)/.installed: pyproject.toml constraints.txt
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -c constraints.txt -e '.[dev]'
	@$(BIN)/python -c "from opspace.analysis.osf_compiled import compile_all; \
	print(f'compiled the control law (numba) in {compile_all():.0f} s')"
	@touch $@

run: $(VENV)/.installed
	$(BIN)/opspace run canopy_polishing --meshcat --realtime

test: $(VENV)/.installed
	$(BIN)/ruff check .
	$(BIN)/python -m pytest -n 2 --durations=15

# The tests marked slow (whole reproductions of a minute or more, the wheel,
# the notebook): pytest's -m here overrides the default "not slow".
test-slow: $(VENV)/.installed
	$(BIN)/python -m pytest -n 2 --durations=15 -m slow

lint: $(VENV)/.installed
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

format: $(VENV)/.installed
	$(BIN)/ruff check --fix .
	$(BIN)/ruff format .

clean-venv:
	rm -rf $(VENV)
