# make demo / make test do all the set-up on a fresh machine.
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: setup demo lint test bench clean

setup: $(STAMP)

# torch first and pinned: a plain `pip install torch` can pull a multi-GB CUDA build.
$(STAMP): pyproject.toml constraints.txt
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -c constraints.txt torch==2.13.0
	$(BIN)/python -m pip install --quiet -c constraints.txt -e '.[test,ray]'
	# Compile the planner's numba kernels once into their on-disk cache (about 25 s; else the first plan pays it).
	$(BIN)/python -c "from foldenv.graph.state_checks import warm_up; print(f'compiled the planner kernels in {warm_up():.0f} s')"
	touch $(STAMP)

demo: setup
	$(BIN)/foldenv plan

lint: setup
	$(BIN)/ruff check .
	$(BIN)/lint-imports

test: setup
	$(BIN)/python -m pytest -q

bench: setup
	$(BIN)/python benchmarks/reachability.py
	$(BIN)/python benchmarks/plan.py
	$(BIN)/python benchmarks/penetration.py
	$(BIN)/python benchmarks/env.py
	$(BIN)/python benchmarks/perception.py

clean:
	rm -rf $(VENV) runs
