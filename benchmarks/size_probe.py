"""One lattice size, measured in a process of its own (so its peak memory is its own):
`python size_probe.py N` prints a JSON line. Used by `make bench` (run.py, bench_size)."""
import json
import resource
import sys
import time

import numpy as np


def main(n_side):
    from blistercli import lattice
    from blistercli.lattice import kernel
    from blistercli.physics import master
    curve = master.load_or_build()
    lattice.warm_up(("bdf",))
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    r = lattice.draw_radii(np.random.default_rng(0), n_side**2, 0.1)
    model = lattice.SiteModel(curve, curve.v_at_max, curve.p_max, np.inf, r)
    t = time.perf_counter()
    K = lattice.neighbour_matrix(n_side)
    analysis = lattice.symbolic_analysis(K)
    t_analysis = time.perf_counter() - t
    t = time.perf_counter()
    res = lattice.integrate(model, K, lattice.Feed(alpha=1.0), t_end=20.0, rtol=1e-4, method="bdf",
                            analysis=analysis)
    t_run = time.perf_counter() - t
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    # one factorisation and one solve at this size, with the slopes of the final state
    net, lu = lattice.factor_workspace(K, analysis)
    p, dp, _ = model.pressure(res.v, res.neck)
    dq = np.zeros(n_side**2)
    reps = 3 if n_side >= 200 else 20
    t = time.perf_counter()
    for _ in range(reps):
        kernel.factor(0.05, np.abs(dp) + 1e-3, dq, net, lu)
    t_factor = (time.perf_counter() - t) / reps
    b, out = np.ones(n_side**2), np.empty(n_side**2)
    t = time.perf_counter()
    for _ in range(reps * 5):
        kernel.solve(lu, 0.0, b, out)
    t_solve = (time.perf_counter() - t) / (reps * 5)
    def nbytes(x):
        return x.nbytes if isinstance(x, np.ndarray) else sum(nbytes(y) for y in x) if isinstance(x, tuple) else 0
    print(json.dumps({"N": n_side, "run_s": t_run, "analysis_s": t_analysis, "steps": res.steps,
                      "analysis_bytes": nbytes(analysis), "workspace_bytes": nbytes(lu) - nbytes(analysis[1]),
                      "newton": res.newton_iterations, "factorisations": res.factorisations,
                      "factor_s": t_factor, "solve_s": t_solve, "nnz_L": int(analysis[1][6].size),
                      "rss_kib": peak, "base_kib": base}))


if __name__ == "__main__":
    main(int(sys.argv[1]))
