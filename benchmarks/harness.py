"""The benchmark harness: timing helpers, the machine description and the report.

Every number in the report is measured on the machine that runs it; ratios are
between runs made in the same invocation (median of repeats). One module per section
(``bench_*.py``), each a function ``section(lines)`` that appends its Markdown.
"""
import platform
import statistics
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
IMG = DOCS / "img"


def timed(fn, repeats=3):
    """(median seconds, last result) over ``repeats`` calls."""
    times, out = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def timed_interleaved(fns, repeats=3):
    """{key: (median seconds, last result)} for ``fns`` = {key: fn}, run round-robin
    (every fn once per round): this machine's speed drifts by up to ~1.6x over seconds,
    so runs compared with each other are spread over the same stretch of time."""
    times = {k: [] for k in fns}
    out = {}
    for _ in range(repeats):
        for k, fn in fns.items():
            t = time.perf_counter()
            out[k] = fn()
            times[k].append(time.perf_counter() - t)
    return {k: (statistics.median(times[k]), out[k]) for k in fns}


def matched_ratios(ours, other):
    """For each (time, error) of ``other``: its time over our cheapest run at least as accurate."""
    rows = []
    for t_o, e_o, label in other:
        ok = [t for t, e, _ in ours if e <= e_o]
        if ok:
            rows.append((label, e_o, t_o, min(ok), t_o / min(ok)))
    return rows


def _plot_wp(name, title, series, xlabel):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    IMG.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(6, 4))
    for label, pts in series.items():
        e = [p[1] for p in pts]
        t = [p[0] for p in pts]
        ax.loglog(e, t, "o-", label=label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("run time [s]")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(IMG / name, dpi=110)
    plt.close(fig)


def machine_lines():
    import h5py
    import scipy
    return ["## Machine", "", f"- {platform.platform()}, {platform.processor() or platform.machine()}",
            f"- Python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, "
            f"h5py {h5py.__version__}", f"- cores: {__import__('os').cpu_count()}",
            f"- run: {time.strftime('%Y-%m-%d %H:%M:%S %Z')}",
            f"- speed of this machine, to compare reports from different machines: "
            f"pure Python `sum(range(10**6))` {1e3 * _python_reference():.1f} ms (best of 5)",
            f"- what its cores give in parallel: the same pure-Python work, 8 pieces, ran "
            f"{_parallel_reference():.2f}x faster in 2 joblib processes than in 1 (2.0 would be "
            f"two full cores; the ensemble speed-ups above cannot beat it)", ""]


def _python_reference():
    best = np.inf
    for _ in range(5):
        t = time.perf_counter()
        sum(range(10**6))
        best = min(best, time.perf_counter() - t)
    return best


def _busy(n):
    return sum(range(n))


def _parallel_reference(pieces=8, n=2 * 10**7):
    from joblib import Parallel, delayed
    t = time.perf_counter()
    for _ in range(pieces):
        _busy(n)
    serial = time.perf_counter() - t
    with Parallel(n_jobs=2) as par:
        par(delayed(_busy)(10) for _ in range(2))            # start the workers first
        t = time.perf_counter()
        par(delayed(_busy)(n) for _ in range(pieces))
        parallel = time.perf_counter() - t
    return serial / parallel
