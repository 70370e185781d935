"""Sections scaling and pipelines: ensemble wall time against workers, and whole
commands cold and warm."""
import sys
import time
from pathlib import Path

import numpy as np

from blistercli.config import ensemble as config
from harness import ROOT


def bench_scaling(lines):
    """Ensemble wall time against replicates and workers (same seeds: same numbers)."""
    import tempfile

    from blistercli.workflows import ensemble
    from blistercli.workflows.ensemble.runner import joblib_map
    lines += ["## Ensemble wall time against replicates and workers", "",
              "alpha = 1, 20 x 20 sites, one case, in this (warm) process: 1 worker; 2 joblib workers "
              "for every replicate; and `n_jobs: 2` as the runner runs it (replicates in its own process "
              "while the rest would take less than starting the workers). joblib keeps its workers "
              "between calls, so they are started (and load the kernels) once before the table: a fresh "
              "command pays that start-up on top (see Start-up).", "",
              "| replicates | 1 worker [s] | 2 workers [s] | speed-up | n_jobs 2, as run [s] |",
              "|---:|---:|---:|---:|---:|"]
    reps, t1s = (2, 4, 8, 16, 64), []
    warm = config.resolve({"replicates": 4, "alpha": [1.0], "lattice": {"sites": 20}})
    with tempfile.TemporaryDirectory() as d:
        ensemble.run_ensemble(warm, Path(d) / "run", n_jobs=2, mapper=joblib_map(2))
        ensemble.run_ensemble(warm, Path(d) / "here", n_jobs=1)        # and this process's kernels
    for r in reps:
        cfg = config.resolve({"replicates": r, "alpha": [1.0], "lattice": {"sites": 20}})
        row = []
        for jobs, mapper in ((1, None), (2, joblib_map(2)), (2, None)):
            with tempfile.TemporaryDirectory() as d:
                t = time.perf_counter()
                ensemble.run_ensemble(cfg, Path(d) / "run", n_jobs=jobs, mapper=mapper)
                row.append(time.perf_counter() - t)
        t1s.append(row[0])
        lines.append(f"| {r} | {row[0]:.2f} | {row[1]:.2f} | {row[0] / row[1]:.2f}x | {row[2]:.2f} |")
    k1 = np.polyfit(np.log(reps), np.log(t1s), 1)[0]
    lines += ["", f"Fitted exponent against replicates (1 worker): time ~ replicates^{k1:.2f}.", ""]


def bench_pipelines(lines, cold_runs=2):
    """Each shipped sweep through the CLI: ``cold_runs`` runs into fresh folders (the
    machine's load moves one run by up to 1.5x: the fastest and slowest are given), then
    a warm re-run of the last folder (every replicate stored: outputs only)."""
    import shutil
    import subprocess
    import tempfile
    blister = str(Path(sys.executable).with_name("blister"))
    lines += ["## Whole pipelines (2 workers)", "",
              f"Cold: {cold_runs} runs into fresh folders, fastest / slowest. Warm: the same command "
              "again on the last folder.", "",
              "| config | cold [s] | warm [s] |", "|---|---:|---:|"]
    for cfg in ("configs/alpha-sweep.yaml", "configs/rho-T.yaml"):
        with tempfile.TemporaryDirectory() as d:
            cold = []
            for i in range(cold_runs + 1):
                out = Path(d) / f"run{min(i, cold_runs - 1)}"
                t = time.perf_counter()
                subprocess.run([blister, "ensemble", str(ROOT / cfg), "--out", str(out), "--n-jobs", "2",
                                "-q"], check=True, cwd=ROOT)
                cold.append(time.perf_counter() - t)
            warm = cold.pop()
            shutil.rmtree(d, ignore_errors=True)
        lines.append(f"| {cfg} | {min(cold):.1f} / {max(cold):.1f} | {warm:.2f} |")
    lines.append("")
