"""Section startup: the time from the command to the first replicate, after a fresh
install and warm."""
import statistics
import sys
import time
from pathlib import Path

from harness import ROOT


def _timed_command(blister, config, out, env):
    """(seconds to the first replicate started, seconds for the whole run) of one
    `blister ensemble` into a fresh folder; the start is the earliest part's started_at."""
    import subprocess
    t0 = time.time()
    subprocess.run([blister, "-q", "ensemble", config, "--out", str(out)], check=True, env=env,
                   cwd=out.parent)
    total = time.time() - t0
    from blistercli.store.ensemble import part_start_times
    return min(part_start_times(out)) - t0, total


def bench_startup(lines):
    """From the command to the first replicate, and a whole default run: in a fresh venv
    after `pip install .` (its first run compiles the kernels) and warm."""
    import os
    import shutil
    import subprocess
    import tempfile
    rows = []
    with tempfile.TemporaryDirectory() as d:
        d = Path(d)
        subprocess.run([sys.executable, "-m", "venv", str(d / "venv")], check=True)
        pip = [str(d / "venv/bin/python"), "-m", "pip", "install", "--quiet"]
        subprocess.run(pip + ["--upgrade", "pip"], check=True, capture_output=True)
        t = time.perf_counter()
        subprocess.run(pip + [str(ROOT)], check=True, capture_output=True)
        t_install = time.perf_counter() - t
        shutil.rmtree(ROOT / "build", ignore_errors=True)
        env = dict(os.environ, BLISTERCLI_CACHE_DIR=str(d / "cache"))
        for var in ("BLISTERCLI_NUMBA_CACHE_DIR", "NUMBA_CACHE_DIR"):     # a cold compile, really
            env.pop(var, None)
        blister = str(d / "venv/bin/blister")
        for i, label in enumerate(["first run after the install", "second run", "third run", "fourth run"]):
            first, total = _timed_command(blister, "default", d / f"run{i}", env)
            rows.append((label, first, total))
    warm = rows[1:]
    lines += ["## Start-up", "",
              "`blister ensemble default` (configs/default.yaml: 5 alpha cases x 8 replicates, 20 x 20, "
              "2 workers), each run into a fresh folder, in a fresh venv after `pip install .` "
              f"({t_install:.0f} s; not counted): the first run compiles the lattice kernels once (numba) "
              "before any replicate starts, and fills the user cache (master curve, lattice analysis). "
              "To the first replicate: from the command to the start of the earliest replicate (its part "
              "records when it started).", "",
              "| run | to the first replicate [s] | whole run [s] |", "|---|---:|---:|"]
    for label, first, total in rows:
        lines.append(f"| {label} | {first:.2f} | {total:.2f} |")
    med_first = statistics.median(r[1] for r in warm)
    med_total = statistics.median(r[2] for r in warm)
    lines += ["", f"Warm (median of the last three): {med_first:.2f} s to the first replicate, {med_total:.2f} s "
              f"for the run; the first run after the install took {rows[0][2] / med_total:.1f}x a warm one.", ""]
    # where a warm first replicate's time goes, in this process
    code = ("import time; t=time.perf_counter(); import blistercli.commands.main; a=time.perf_counter(); "
            "import blistercli.workflows.ensemble.cases; b=time.perf_counter(); import numba; c=time.perf_counter(); "
            "from blistercli import lattice; lattice.warm_up(('bdf',)); e=time.perf_counter(); "
            "print(a-t, b-a, c-b, e-c)")
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout.split()
    cli, setup, numba_import, kernel = map(float, out)
    lines += [f"In one warm process: importing the command line {1e3 * cli:.0f} ms, what a run needs before its "
              f"first replicate (configs, physics, lattice set-up) {1e3 * setup:.0f} ms more; then, inside "
              f"the first replicate of each worker, importing numba {1e3 * numba_import:.0f} ms and loading "
              f"the compiled kernels from its cache (with a 2 x 2 warm-up run) {1e3 * kernel:.0f} ms.", ""]


def bench_compile(lines, top=12):
    """Where the cold compile of a default run goes, per kernel (benchmarks/compile_profile.py)."""
    import json
    import subprocess
    proc = subprocess.run([sys.executable, str(Path(__file__).with_name("compile_profile.py"))],
                          check=True, capture_output=True, text=True)
    prof = json.loads(proc.stdout.strip().splitlines()[-1])
    kernels = sorted(prof["kernels"].items(), key=lambda kv: -kv[1])
    total = sum(t for _, t in kernels)
    lines += ["## Where a cold compile goes", "",
              f"`blister ensemble default` in one process with fresh caches: {prof['run_s']:.1f} s, of "
              f"which {total:.1f} s compiling ({len(kernels)} functions; numba's compile events, each "
              "kernel's own time with its callees' taken off; `impl`, `take_impl`, ... are numba's "
              "implementations of the numpy functions the kernels call).", "",
              "| function | compile [s] | share |", "|---|---:|---:|"]
    for name, t in kernels[:top]:
        lines.append(f"| `{name}` | {t:.2f} | {100 * t / total:.0f} % |")
    rest = sum(t for _, t in kernels[top:])
    lines += [f"| the other {len(kernels) - top} | {rest:.2f} | {100 * rest / total:.0f} % |", ""]
