# Each target creates or refreshes .venv itself, so `make demo` and `make test` work first on a fresh machine.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# the compiled core: a change to it rebuilds the extension (cargo rebuilds only what changed, in rust/target)
RUST_SOURCES := rust/Cargo.toml rust/Cargo.lock $(wildcard rust/src/*.rs)

# benchmarks write into a fresh folder; `make bench BENCH_DIR=...` picks another
BENCH_DIR := benchmark-results/$(shell date +%Y%m%d-%H%M%S)

.PHONY: demo test test-slow bench docs-benchmarks docs-figures clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

$(STAMP): $(BIN)/python pyproject.toml $(RUST_SOURCES)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/pathpacer demo --out-dir pathpacer-demo

test: $(STAMP)
	$(BIN)/python -m pytest -q

test-slow: $(STAMP)
	$(BIN)/python -m pytest -q -m slow

bench: $(STAMP)
	$(BIN)/python benchmarks/plan_speed.py --out-dir $(BENCH_DIR)
	$(BIN)/python benchmarks/smooth_speed.py --out-dir $(BENCH_DIR)
	@echo "results in $(BENCH_DIR)/benchmarks.md (make docs-benchmarks rewrites docs/benchmarks.md)"

# the two targets below rewrite tracked files under docs/, and only they do
docs-benchmarks: $(STAMP)
	$(BIN)/python benchmarks/plan_speed.py --out docs/benchmarks.md
	$(BIN)/python benchmarks/smooth_speed.py --out docs/benchmarks.md

docs-figures: $(STAMP)
	$(BIN)/pathpacer plan --robot racer3 --waypoints examples/waypoints.csv --method bspline --max-jerk 50% \
		--plot docs/figures/jerk-example.png --quiet
	$(BIN)/pathpacer plan --robot racer3 --path C --grid 200 --max-tool-speed 0.25 --max-tool-acceleration 2 \
		--plot docs/figures/tool-speed-meander.png --quiet
	$(BIN)/pathpacer bench paper --out-dir docs --quiet
	$(BIN)/python benchmarks/smooth_ends.py --figure docs/figures/smooth-start.png
	$(BIN)/python benchmarks/draw_paths.py --out docs/paths.md

clean:
	rm -rf $(VENV) pathpacer-demo benchmark-results pathpacer-bench-* rust/target src/pathpacer/_core*.so
