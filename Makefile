# Every target makes its own virtual environment in .venv from pyproject.toml.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp
# one BLAS thread per process: tests and benchmarks run two processes on two cores
PIN    := OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1

.PHONY: venv run test test-quick test-workflows test-all bench sensitivity combinations paper figures check-install clean distclean

$(STAMP): pyproject.toml
	@echo "making $(VENV): blistercli with its test, plot and dask extras (about a minute)"
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet --progress-bar off -e ".[test,plot,dask]"
	@echo "compiling the lattice kernels once (about half a minute; later runs load them)"
	$(BIN)/python -c "from blistercli.lattice import warm_up; warm_up()"
	touch $(STAMP)

venv: $(STAMP)

## run: the main job on the default config
run: $(STAMP)
	$(BIN)/blister ensemble configs/default.yaml

## test: the test suite but the end-to-end workflows (-m "not workflow"), on two processes
test: $(STAMP)
	$(PIN) $(BIN)/python -m pytest -q -n 2 -m "not workflow"

## test-workflows: the end-to-end workflows (paper --quick, the tutorial, the recoveries, dask)
test-workflows: $(STAMP)
	$(PIN) $(BIN)/python -m pytest -q -n 2 -m workflow

## test-all: both lanes, as CI runs them
test-all: test test-workflows

## test-quick: the inner loop: neither workflows nor tests that start processes
test-quick: $(STAMP)
	$(PIN) $(BIN)/python -m pytest -q -n 2 -m "not slow and not workflow"

BENCH_STAMP := $(VENV)/.bench-stamp
$(BENCH_STAMP): $(STAMP)
	$(BIN)/python -m pip install --quiet -e ".[bench]"
	touch $(BENCH_STAMP)

## bench: measured benchmarks (against SUNDIALS CVODE too), written to docs/benchmarks.md
## (one section again, in place: .venv/bin/python benchmarks/run.py --update calibrate)
bench: $(BENCH_STAMP)
	$(PIN) $(BIN)/python benchmarks/run.py

## sensitivity: n(rho) against the defect spread and l/l_c, written to docs/sensitivity.md
sensitivity: $(STAMP)
	$(PIN) $(BIN)/python benchmarks/sensitivity.py

## combinations: print the table of skins within physical bounds (docs/paper-comparison.md has it)
combinations: $(STAMP)
	$(PIN) $(BIN)/python benchmarks/combinations.py

## paper: every figure of the paper into runs/paper/figures, and docs/paper-comparison.md
paper: $(STAMP)
	$(BIN)/blister paper --out runs/paper
	cp runs/paper/paper-comparison.md docs/paper-comparison.md

## figures: docs/figures.md, one small image of every figure kind with how to read it
figures: $(STAMP)
	$(PIN) $(BIN)/python benchmarks/gallery.py

## check-install: `pip install .` into a fresh venv, then every command from an empty folder
check-install:
	sh benchmarks/check_install.sh

clean:
	rm -rf runs/* .pytest_cache
	touch runs/.gitkeep

# also the compiled kernels of every earlier source (numba's cache folder is keyed by the
# kernels' sources, so edits leave old folders behind); the next make venv warms it again
distclean: clean
	-[ -x $(BIN)/python ] && $(BIN)/python -c "import shutil; from blistercli.lattice.kernels import cache_folder; \
	  [shutil.rmtree(p) for p in cache_folder().parent.glob('kernels-*')]"
	rm -rf $(VENV) *.egg-info
