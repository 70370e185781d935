# Every target makes its own virtual environment in .venv from pyproject.toml.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp
# one BLAS thread per process: tests and benchmarks run two processes on two cores
PIN    := OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1

.PHONY: venv run test bench sensitivity paper check-install clean distclean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test,plot,dask]"
	$(BIN)/python -c "from blistercli.lattice import warm_up; warm_up()"
	touch $(STAMP)

venv: $(STAMP)

## run: the main job on the default config
run: $(STAMP)
	$(BIN)/blister ensemble configs/default.yaml

## test: the whole test suite (what CI runs), on two processes
test: $(STAMP)
	$(PIN) $(BIN)/python -m pytest -q -n 2

BENCH_STAMP := $(VENV)/.bench-stamp
$(BENCH_STAMP): $(STAMP)
	$(BIN)/python -m pip install --quiet -e ".[bench]"
	touch $(BENCH_STAMP)

## bench: measured benchmarks (against SUNDIALS CVODE too), written to docs/benchmarks.md
bench: $(BENCH_STAMP)
	$(PIN) $(BIN)/python benchmarks/run.py

## sensitivity: n(rho) against the defect spread and l/l_c, written to docs/sensitivity.md
sensitivity: $(STAMP)
	$(PIN) $(BIN)/python benchmarks/sensitivity.py

## paper: every figure of the paper into runs/paper/figures, and docs/paper-comparison.md
paper: $(STAMP)
	$(BIN)/blister paper --out runs/paper
	cp runs/paper/paper-comparison.md docs/paper-comparison.md

## check-install: `pip install .` into a fresh venv, then every command from an empty folder
check-install:
	sh benchmarks/check_install.sh

clean:
	rm -rf runs/* .pytest_cache
	touch runs/.gitkeep

# also numba's on-disk cache, which keeps one file per kernel per source line it was
# compiled at (it grows as kernel.py is edited); the next make venv warms it again
distclean: clean
	rm -rf $(VENV) *.egg-info
	find blistercli -name '*.nbi' -delete -o -name '*.nbc' -delete
