"""One lattice size and linear solver, measured in a process of its own (so its peak
memory is its own): `python size_probe.py N direct|iterative` prints a JSON line. Used
by `make bench` (run.py, bench_size)."""
import json
import resource
import sys
import time

import numpy as np


def nbytes(x):
    if isinstance(x, np.ndarray):
        return x.nbytes
    return sum(nbytes(y) for y in x) if isinstance(x, tuple) else 0


def status_kib(key):
    """VmRSS or VmHWM (the peak since the last reset_peak) of this process [KiB]."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1])
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss


def reset_peak():
    """Start VmHWM afresh (Linux >= 4.0), so that the peak is this lattice's own."""
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
    except OSError:
        pass


def main(n_side, solver):
    from blistercli import lattice
    from blistercli.lattice import kernels as kernel
    from blistercli.store import curves
    curve = curves.master_curve()
    lattice.warm_up(("bdf",))
    reset_peak()
    base = status_kib("VmRSS")
    n = n_side**2
    r = lattice.draw_radii(np.random.default_rng(0), n, 0.1)
    model = lattice.SiteModel(curve, curve.v_at_max, curve.p_max, np.inf, r)
    t = time.perf_counter()
    K = lattice.neighbour_matrix(n_side)
    analysis = (lattice.symbolic_analysis(K) if solver == "direct"
                else lattice.iterative_analysis(K, n_side if n_side >= 3 else 0))
    t_analysis = time.perf_counter() - t
    t = time.perf_counter()
    res = lattice.integrate(model, K, lattice.Feed(alpha=1.0), t_end=20.0, rtol=1e-4, method="bdf",
                            analysis=analysis)
    t_run = time.perf_counter() - t
    peak = status_kib("VmHWM")
    # one factorisation and one solve at this size, with the slopes of the final state and
    # a step from the end of the run
    net, lu = lattice.factor_workspace(K, analysis)
    p, dp, _ = model.pressure(res.v, res.neck)
    c = float(np.median(np.diff(res.history["t"])[-20:]))
    dq = np.zeros(n)
    reps = 3 if n_side >= 200 else 20
    t = time.perf_counter()
    for _ in range(reps):
        kernel.factor(c, dp, dq, net, lu)
    t_factor = (time.perf_counter() - t) / reps
    b, out = np.random.default_rng(1).standard_normal(n), np.empty(n)
    t = time.perf_counter()
    for _ in range(reps * 5):
        kernel.solve(lu, 0.0, b, out, net)
    t_solve = (time.perf_counter() - t) / (reps * 5)
    print(json.dumps({"N": n_side, "solver": solver, "run_s": t_run, "analysis_s": t_analysis,
                      "steps": res.steps, "analysis_bytes": nbytes(analysis.arrays()),
                      "workspace_bytes": nbytes(lu) - (nbytes(analysis.arrays()) - nbytes(analysis.net)),
                      "newton": res.newton_iterations, "factorisations": res.factorisations,
                      "linear_iterations": res.linear_iterations,
                      "factor_s": t_factor, "solve_s": t_solve, "nnz_L": int(analysis.Li.size),
                      "rss_kib": peak, "base_kib": base}))


if __name__ == "__main__":
    main(int(sys.argv[1]), sys.argv[2] if len(sys.argv) > 2 else "direct")
