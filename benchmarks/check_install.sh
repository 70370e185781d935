#!/bin/sh
# `pip install .` (not editable) into a fresh venv, then all five commands from an empty
# folder, timing the first (cold: numba compiles) and second (warm) default run.
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
python3 -m venv "$WORK/venv"
"$WORK/venv/bin/python" -m pip install --quiet --upgrade pip
"$WORK/venv/bin/python" -m pip install --quiet "$ROOT[plot]"
mkdir "$WORK/empty" && cd "$WORK/empty"
export BLISTERCLI_CACHE_DIR="$WORK/cache"
B="$WORK/venv/bin/blister"
t0=$(date +%s.%N); "$B" -q ensemble default --n-jobs 2 >/dev/null; t1=$(date +%s.%N)
rm -rf runs/default
"$B" -q ensemble default --n-jobs 2 >/dev/null; t2=$(date +%s.%N)
"$B" -q pv-table --rho-rel 1 --T-K 320
"$B" -q phase-diagram --rho-points 20 --T-points 16
"$B" -q plot runs/default | head -1
"$B" -q paper --quick | tail -1
python3 -c "print(f'first default run (fresh install) {$t1 - $t0:.1f} s; second {$t2 - $t1:.1f} s')"
