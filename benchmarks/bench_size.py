"""Section size: cost and memory against lattice size with both linear solvers."""
import sys
from pathlib import Path

import numpy as np


def bench_size(lines, sizes=(10, 20, 40, 80, 100, 160, 200, 400)):
    """Cost against N at the default tolerance (bdf, rtol 1e-4) with each linear solver,
    each size and solver in a process of its own (size_probe.py) for its peak memory."""
    import json
    import subprocess

    from blistercli.lattice.network import ITERATIVE_MIN_SITES
    rows = {}
    for n_side in sizes:
        for solver in ("direct", "iterative"):
            out = subprocess.run([sys.executable, str(Path(__file__).parent / "size_probe.py"), str(n_side),
                                  solver], check=True, capture_output=True, text=True).stdout
            rows[n_side, solver] = json.loads(out.strip().splitlines()[-1])
    lines += ["## Cost against lattice size", "",
              "One replicate, alpha = 1, 20 V_c per site, at the default tolerance (bdf, rtol 1e-4), with "
              "each linear solver (`integrator.linear_solver`), each size and solver in a process of its "
              "own, the two solvers one after the other at each size. Direct: the symbolic analysis "
              "(ordering, pattern of L, supernodes; timed apart, as runs keep it in the user cache), then "
              "L Delta L^T factorisations and triangular solves. Iterative: MINRES on the same matrix, "
              "no analysis, no factors (a \"factorisation\" only stores the matrix and its "
              "preconditioner). Memory per site: the arrays a run holds (analysis and workspace), and "
              "the process's peak resident set during the set-up and the run above what it held before the lattice was built. One "
              "factorisation and one solve are timed apart, with the final state's slopes and a late "
              "step (called from Python: ~0.1 ms of call overhead at small N).", "",
              "| N | sites | solver | run [s] | steps | Newton iterations | factorisations | "
              "one factorisation [ms] | one solve [ms] | MINRES iterations per Newton iteration | analysis [s] | "
              "arrays per site [KiB] | peak per site [KiB] |",
              "|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for (n_side, solver), r in rows.items():
        n = n_side**2
        held = (r["analysis_bytes"] + r["workspace_bytes"]) / 1024 / n
        per_solve = (f"{r['linear_iterations'] / max(r['newton'], 1):.1f}" if solver == "iterative" else "")
        lines.append(f"| {n_side} | {n} | {solver} | {r['run_s']:.3f} | {r['steps']} | {r['newton']} | "
                     f"{r['factorisations']} | {1e3 * r['factor_s']:.2f} | {1e3 * r['solve_s']:.3f} | "
                     f"{per_solve} | {r['analysis_s']:.2f} | {held:.2f} | "
                     f"{(r['rss_kib'] - r['base_kib']) / n:.2f} |")
    sites = np.array([n**2 for n in sizes], float)
    fit = lambda y, keep: np.polyfit(np.log(sites[keep]), np.log(y[keep]), 1)[0]
    big, top = sites >= 400, sites >= 6400
    time_of = {s: np.array([rows[n, s]["run_s"] for n in sizes]) for s in ("direct", "iterative")}
    auto = np.array([rows[n, "iterative" if n * n >= ITERATIVE_MIN_SITES else "direct"]["run_s"] for n in sizes])
    newton = np.array([rows[n, "iterative"]["newton"] for n in sizes], float)
    last = sizes[-1]
    d, it = rows[last, "direct"], rows[last, "iterative"]
    faster = [n for n in sizes if time_of["iterative"][sizes.index(n)] < time_of["direct"][sizes.index(n)]]
    lines += ["", "Fitted exponents, time ~ sites^k, N = 20 to {0} (N = 80 to {0}): direct k = {1:.2f} ({2:.2f}), "
              "iterative {3:.2f} ({4:.2f}), the default (`auto`: iterative from {5} sites) {6:.2f} ({7:.2f}); "
              "the iterative solver's time per Newton iteration {8:.2f} ({9:.2f}): the rest of the growth is "
              "more steps (a larger lattice has more sites that end near their peak).".format(
                  last, fit(time_of["direct"], big), fit(time_of["direct"], top), fit(time_of["iterative"], big),
                  fit(time_of["iterative"], top), ITERATIVE_MIN_SITES, fit(auto, big), fit(auto, top),
                  fit(time_of["iterative"] / newton, big), fit(time_of["iterative"] / newton, top)),
              "",
              f"The iterative solver was the faster at N = {', '.join(map(str, faster)) or 'none'}. At N = {last} "
              f"the direct solver's factorisations took {d['factorisations'] * d['factor_s'] / d['run_s'] * 100:.0f} % "
              f"of its run and its solves about {d['newton'] * d['solve_s'] / d['run_s'] * 100:.0f} %; the iterative "
              f"run took {it['run_s'] / d['run_s']:.2f}x the direct one's time and "
              f"{(it['rss_kib'] - it['base_kib']) / max(d['rss_kib'] - d['base_kib'], 1):.2f}x its peak memory, "
              f"with {it['linear_iterations'] / max(it['newton'], 1):.1f} MINRES iterations per Newton iteration.", ""]
