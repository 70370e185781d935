"""Sections replicates and default: one replicate as `blister ensemble` runs it, and the
choice of the default integrator on the shipped sweeps against tight references."""
import time
from pathlib import Path

import numpy as np

from blistercli.store import curves


def bench_replicates(lines):
    """One replicate as `blister ensemble` runs it (ensemble.run_replicate), per shipped config."""
    from blistercli import lattice
    from blistercli.config import ensemble as config
    from blistercli.config.resources import shipped
    from blistercli.workflows import ensemble
    lattice.warm_up()
    lines += ["## One replicate as the ensemble runs it", "",
              "ensemble.run_replicate on the shipped configs (radii drawn, skip rule, integration at "
              "the config's tolerance; the lattice's symbolic analysis is computed before timing, as "
              "in a run). The first 30 (case, replicate) pairs that are integrated, in config order "
              "cycling over cases; replicates that the skip rule answers are timed apart. Each config "
              "on the default skin, whose rho-T replicates integrate on until the count settles, and "
              "on the paper's neo-Hookean skin read at the stall without that integration "
              "(`read.settle_max_tau` 1e-3: the stall read alone, what a config with `read.at: stall` costs).", "",
              "| config | skin, read | integrated | median [ms] | min [ms] | max [ms] | skipped | median skip [ms] |",
              "|---|---|---:|---:|---:|---:|---:|---:|"]
    variants = (("default (gent, settled)", {}),
                ("neo-hookean collapse, stall only", {"skin.material": "neo-hookean", "skin.modulus_law": "collapse",
                                                     "read.at": "stall", "read.settle_max_tau": 1e-3}))
    for path, (label, changes) in ((p, v) for p in ("configs/alpha-sweep.yaml", "configs/rho-T.yaml") for v in variants):
        spec = config.load(shipped(Path(path).name), changes=changes)
        curve = curves.master_curve(spec.model.skin.curve_inputs())
        setups = ensemble.case_setups(spec, curve)
        lat = spec.lattice
        lat.analysis(spec.integrator.linear_solver)
        run, skip = [], []
        for rep in range(spec.replicates):
            for ci, setup in enumerate(setups):
                if len(run) >= 30:
                    break
                seed = ensemble.seed_for(spec.seed, ci, rep)
                t = time.perf_counter()
                out = ensemble.run_replicate(setup, lat, spec.integrator, spec.read, curve, seed)
                (skip if out.skipped else run).append(time.perf_counter() - t)
        ms = 1e3 * np.array(run)
        sk = f"{1e3 * np.median(skip):.2f}" if skip else "-"
        lines.append(f"| {path} | {label} | {len(run)} | {np.median(ms):.1f} | {ms.min():.1f} | {ms.max():.1f} | "
                     f"{len(skip)} | {sk} |")
    lines.append("")


def _sweep_replicate(spec, setup, curve, seed):
    from blistercli.workflows import ensemble
    t = time.process_time()
    out = ensemble.run_replicate(setup, spec.lattice, spec.integrator, spec.read, curve, seed)
    return time.process_time() - t, int(out.inflated.sum()), out.v, out.skipped


def bench_default(lines):
    """The default integrator: the shipped sweeps at each candidate against tight references."""
    from dataclasses import replace

    from joblib import Parallel, delayed

    from blistercli import lattice
    from blistercli.config import ensemble as config
    from blistercli.config.resources import shipped
    from blistercli.lattice.integrate import Integrator
    from blistercli.workflows import ensemble
    # load the compiled kernels in the (reused) worker processes before anything is timed
    Parallel(n_jobs=2)(delayed(lattice.warm_up)() for _ in range(4))
    specs = [("tr-bdf2", 1e-3), ("bdf", 1e-4), ("tr-bdf2", 1e-4)]
    replicates = 10                      # of each case: the first 10 seeds of the shipped run
    refs = [("tr-bdf2", 1e-5), ("bdf", 1e-6)]
    summary = {}
    lines += ["## Choosing the default integrator", "",
              f"The first {replicates} replicates of every case of the shipped sweeps at each "
              "setting (2 joblib processes, one replicate of each setting after another); CPU time "
              "summed over the integrated replicates. "
              "Against each of two tight references: the replicates whose inflated count "
              "differs, the total |difference| in count, and the median and 90 % quantile over "
              "the integrated replicates of the max relative error in final volume (sites above "
              "0.1 of the replicate's median volume).", "",
              "| config | method | rtol | CPU [s] | reference | counts differ | sum abs(dn) "
              "| volume error median | q90 |", "|---|---|---:|---:|---|---:|---:|---:|---:|"]
    for path in ("configs/alpha-sweep.yaml", "configs/rho-T.yaml"):
        base = config.load(shipped(Path(path).name))
        curve = curves.master_curve(base.model.skin.curve_inputs())
        jobs = []
        for method, rtol in specs + refs:
            spec = replace(base, integrator=Integrator(method, rtol, base.integrator.linear_solver))
            jobs.append([((method, rtol), spec, setup, ensemble.seed_for(spec.seed, c, r))
                         for c, setup in enumerate(ensemble.case_setups(spec, curve))
                         for r in range(replicates)])
        # one replicate of every setting after another (zip), so that a slow stretch of the
        # machine falls on all of them alike, as in the lattice comparison's rounds
        order = [job for same_replicate in zip(*jobs) for job in same_replicate]
        outs = Parallel(n_jobs=2)(delayed(_sweep_replicate)(cfg, setup, curve, seed)
                                  for _, cfg, setup, seed in order)
        results = {spec: [] for spec in specs + refs}
        for (spec, *_), out in zip(order, outs):
            results[spec].append(out)
        n_total = sum(r[1] for r in results[refs[0]])
        summary[path] = {}
        for spec in specs:
            run = results[spec]
            cpu = sum(r[0] for r in run if not r[3])
            for ref in refs:
                dn = np.array([a[1] - b[1] for a, b in zip(run, results[ref])])
                errs = []
                for a, b in zip(run, results[ref]):
                    if not b[3] and b[2].max() > 0:
                        mask = b[2] > 0.1 * np.median(b[2][b[2] > 0])
                        errs.append(np.max(np.abs(a[2][mask] / b[2][mask] - 1)))
                errs = np.array(errs)
                if ref == refs[0]:
                    summary[path][spec] = (cpu, np.median(errs), int(np.sum(dn != 0)))
                lines.append(f"| {path} | {spec[0]} | {spec[1]:g} | {cpu:.1f} | {ref[0]} {ref[1]:g} | "
                             f"{int(np.sum(dn != 0))} of {dn.size} | {int(np.abs(dn).sum())} of {n_total} | "
                             f"{np.median(errs):.1e} | {np.quantile(errs, 0.9):.1e} |")
    lines += ["", "bdf at 1e-4 (the default, `integrator.method: auto`) against tr-bdf2 at 1e-3, "
              f"against {refs[0][0]} {refs[0][1]:g}:"]
    for path, rows in summary.items():
        (c_t, e_t, n_t), (c_b, e_b, n_b) = rows[specs[0]], rows[specs[1]]
        lines.append(f"- {path}: {c_b / c_t:.2f}x the CPU time, {e_t / e_b:.1f}x smaller median "
                     f"volume error, counts differ in {n_b} replicates against {n_t}.")
    lines.append("")
