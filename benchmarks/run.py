"""`make bench`: measured run time against error, written to docs/benchmarks.md.

Every number in the report is measured by this script on the machine that
runs it; ratios are between runs made in the same invocation (median of
repeats). Sections can be chosen: ``python benchmarks/run.py master``.
"""
import platform
import statistics
import sys
import time
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
IMG = DOCS / "img"

import baselines  # noqa: E402

from blistercli.physics import fixed_neck, master  # noqa: E402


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


def bench_master(lines):
    warnings.filterwarnings("ignore", category=RuntimeWarning)
    vol = np.geomspace(0.05, 8.0, 60)
    ref_grid = fixed_neck.Grid.build(72)
    exact = np.array([s.p for s in fixed_neck.continuation(vol, ref_grid, 1e-13)])

    ours = []
    for n in (8, 10, 12, 16, 24, 40):
        t, st = timed(lambda: fixed_neck.continuation(vol, fixed_neck.Grid.build(n)))
        err = np.max(np.abs(np.array([s.p for s in st]) / exact - 1))
        ours.append((t, err, f"collocation N={n}"))
    bvp = []
    for tol in (1e-3, 1e-4, 1e-6):
        t, (p, failed) = timed(lambda: baselines.bvp_curve(vol, tol), repeats=1)
        err = np.max(np.abs(p / exact - 1))
        bvp.append((t, err, f"solve_bvp tol={tol:g}" + (f" ({failed} failed)" if failed else "")))
    lams = np.array([s.pole_stretch for s in fixed_neck.continuation(vol, ref_grid, 1e-13)])
    shoot = []
    for rtol in (1e-5, 1e-7, 1e-9):
        t, (v, p) = timed(lambda: baselines.shooting_curve(lams, rtol), repeats=1)
        ex = np.array([s.p for s in fixed_neck.continuation(v, ref_grid, 1e-13)])
        shoot.append((t, np.max(np.abs(p / ex - 1)), f"solve_ivp+brentq rtol={rtol:g}"))

    t_full, curve = timed(lambda: master.build_master_curve(), repeats=3)
    from blistercli.physics.skin import Skin
    sk = Skin(1e-3, 20e-6, 8.2e5, 0.05)
    V = np.geomspace(1e-12, 1e-6, 400)
    t_case, _ = timed(lambda: (sk.loading_curve(curve, V), sk.critical(curve)), repeats=50)

    lines += ["## Skin P-V master curve", "",
              "60 volumes in v = V/R^3 in [0.05, 8]; error = max relative error in p against "
              "collocation with 72 nodes at tolerance 1e-13.", "",
              "| method | time [s] | max rel. error in p |", "|---|---:|---:|"]
    for t, e, label in ours + bvp + shoot:
        lines.append(f"| {label} | {t:.4f} | {e:.2e} |")
    lines += ["", "Speed-up at matched error (baseline time / time of our cheapest run that is at "
              "least as accurate):", "", "| baseline | its error | its time [s] | ours [s] | ratio |",
              "|---|---:|---:|---:|---:|"]
    for label, e, t_o, t_u, r in matched_ratios(ours, bvp + shoot):
        lines.append(f"| {label} | {e:.1e} | {t_o:.3f} | {t_u:.4f} | {r:.0f}x |")
    lines += ["", f"- Full default master curve ({curve.v.size} volumes from {curve.v[0]:g} to "
              f"{curve.v[-1]:g}, 40 nodes, maximum located by a solve): **{t_full:.3f} s** (median of 3).",
              f"- One dimensional case (400-point P(V) with delamination, and its critical point) "
              f"from the cached curve: **{t_case * 1e3:.3f} ms**.", ""]
    _plot_wp("wp-master.png", "Skin P-V curve: work-precision",
             {"collocation (blistercli)": ours, "solve_bvp + continuation": bvp,
              "solve_ivp shooting + brentq": shoot}, "max relative error in p")
    lines += ["![work-precision, master curve](img/wp-master.png)", ""]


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


def _lattice_setup(n_side, seed=0):
    from blistercli import lattice
    curve = curves.master_curve()
    r = lattice.draw_radii(np.random.default_rng(seed), n_side**2, 0.1)
    # the calibrated defaults have no delamination: a plain ODE system, fair to solve_ivp
    model = lattice.SiteModel(curve, curve.v_at_max, curve.p_max, np.inf, r)
    return model, lattice.neighbour_matrix(n_side)


def _solve_ivp_lattice(model, K, alpha, t_end, method, rtol):
    import scipy.sparse as sp
    from scipy.integrate import solve_ivp
    neck = np.ones(K.shape[0])

    def f(t, v):
        return K @ model.pressure(v, neck)[0] + alpha

    def jac(t, v):
        return (K @ sp.diags(model.pressure(v, neck)[1])).tocsc()
    sol = solve_ivp(f, (0.0, t_end), np.zeros(K.shape[0]), method=method, jac=jac,
                    rtol=rtol, atol=rtol * 0.1)
    return sol.y[:, -1], sol.nfev


def bench_lattice(lines):
    from blistercli import lattice
    alpha, t_end = 1.0, 20.0
    model, K = _lattice_setup(20)
    # the ordering and the pattern of L: computed once per lattice and process, shared
    # by every replicate (lattice.lattice_operator); timed on their own
    t_an, analysis = timed(lambda: lattice.symbolic_analysis(K), repeats=5)
    crit = model.critical_volume()
    errors, ref = _errors_against_reference(model, K, analysis, alpha, t_end)
    n_ref = int(np.sum(ref.v > crit))
    rtols = (3e-2, 1e-2, 3e-3, 1e-3, 1e-4)
    fns = {}
    for method in lattice.METHODS:
        # bdf only where configs allow it (ensemble.BDF_MAX_RTOL), and one step tighter
        for rtol in (1e-4, 3e-5, 1e-5, 1e-6) if method == "bdf" else rtols:
            fns[method, rtol] = (lambda m=method, r=rtol: lattice.integrate(
                model, K, lattice.Feed(alpha=alpha), t_end=t_end, rtol=r, method=m, analysis=analysis))
    for method in ("BDF", "Radau"):  # scipy solve_ivp
        for rtol in rtols:
            fns[method, rtol] = lambda m=method, r=rtol: _solve_ivp_lattice(model, K, alpha, t_end, m, r)
    pressures = _cvode_pressures(model)
    for method in CVODES:  # SUNDIALS CVODE, a numpy right-hand side (a) or our compiled kernel's (b)
        for rtol in CVODE_RTOLS:
            fns[method, rtol] = lambda m=method, r=rtol: baselines.cvode_lattice(pressures[m], K, alpha, t_end, r)
    rows = {}
    for (method, rtol), (t, res) in timed_interleaved(fns, repeats=5).items():
        if method in lattice.METHODS:
            v, label, steps = res.v, f"{method} rtol={rtol:g}", res.steps
        elif method in CVODES:
            (v, steps), label = res, f"{method} rtol={rtol:g}"
        else:
            (v, steps), label = res, f"solve_ivp {method} rtol={rtol:g}"
        err, q99 = errors(v)
        rows.setdefault(method, []).append((t, err, label, steps, int(np.sum(v > crit)), q99))
    lines += ["## One lattice replicate", "",
              f"20 x 20 sites, alpha = {alpha:g}, calibrated skin (no delamination), 20 V_c injected per "
              "site. Error: max relative error of the final volumes (sites above 0.1 V_c) against "
              f"TR-BDF2 at rtol = 1e-8; reference inflated count {n_ref}. Times are medians of 5 rounds "
              "in which every setting, ours and scipy's, runs once (round-robin: this machine's speed "
              "drifts by up to ~1.6x over seconds); ours exclude the symbolic analysis of the lattice "
              "(ordering, L's pattern and supernodes), which "
              f"every replicate of a run shares: {1e3 * t_an:.1f} ms, once per lattice and process.", "",
              "| method | time [s] | steps (or f-evals) | max rel. error in V | 99 % of sites within | "
              "inflated |", "|---|---:|---:|---:|---:|---:|"]
    for pts in rows.values():
        for t, e, label, steps, n, q99 in pts:
            lines.append(f"| {label} | {t:.3f} | {steps} | {e:.2e} | {q99:.2e} | {n} |")
    lines += ["", "The max is set by one or two marginal sites that end just past their peak, whose "
              "final volumes are ill-conditioned (the competition between neighbours amplifies any "
              "error), so it does not fall steadily with rtol for any method; the 99 % quantile "
              "shows how the rest of the lattice converges."]
    def ratio_table(title, error_at, baselines):
        ours = [(p[0], p[error_at], p[2]) for p in rows["tr-bdf2"] + rows["backward-euler"] + rows["bdf"]]
        others = [(p[0], p[error_at], p[2]) for b in baselines for p in rows[b]]
        lines.extend(["", title, "", "| baseline | its error | its time [s] | ours [s] | ratio |",
                      "|---|---:|---:|---:|---:|"])
        for label, e, t_o, t_u, r in matched_ratios(ours, others):
            lines.append(f"| {label} | {e:.1e} | {t_o:.3f} | {t_u:.3f} | {r:.1f}x |")

    ratio_table("Speed-up at matched error (baseline time / our cheapest run at least as accurate, "
                "in the max error; this is the comparison the targets use):", 1,
                CVODES + ("BDF", "Radau", "backward-euler"))
    ratio_table("The same, matched in the 99 % quantile of the error:", 5, CVODES + ("BDF", "Radau"))
    _other_lattices(lines, alpha, t_end, rtols)
    names = {"tr-bdf2": "TR-BDF2 (blistercli)", "backward-euler": "backward Euler (blistercli)",
             "bdf": "BDF orders 1-5 (blistercli)",
             "BDF": "solve_ivp BDF, sparse J", "Radau": "solve_ivp Radau, sparse J",
             CVODES[0]: "CVODE (a): numpy f, sparse J", CVODES[1]: "CVODE (b): our kernel's f, sparse J"}
    _plot_wp("wp-lattice.png", "One 20 x 20 replicate: work-precision",
             {names[k]: [p[:3] for p in v] for k, v in rows.items()}, "max relative error in final volumes")
    lines += ["", "![work-precision, lattice](img/wp-lattice.png)", ""]


CVODES = ("CVODE (a)", "CVODE (b)")
CVODE_RTOLS = (1e-2, 3e-3, 1e-3, 1e-4, 1e-5)


def _cvode_pressures(model):
    """The site pressures CVODE (a) and (b) call: numpy as a user would write them, or the
    project's compiled kernel."""
    neck = np.ones(model.radii.size)
    return {CVODES[0]: baselines.numpy_site_pressures(model.curve, model.v_c, model.p_c, model.radii),
            CVODES[1]: lambda v: model.pressure(v, neck)[:2]}


def _errors_against_reference(model, K, analysis, alpha, t_end):
    """(errors, ref): errors(v) = (max, 99 % quantile) of the relative error of the final
    volumes of sites above 0.1 V_c, against TR-BDF2 at rtol 1e-8 (ref)."""
    from blistercli import lattice
    ref = lattice.integrate(model, K, lattice.Feed(alpha=alpha), t_end=t_end, rtol=1e-8,
                            newton_tol=1e-12, analysis=analysis, method="tr-bdf2")
    mask = ref.v > 0.1

    def errors(v):
        rel = np.abs(v[mask] / ref.v[mask] - 1)
        return np.max(rel), np.quantile(rel, 0.99)
    return errors, ref


def _other_lattices(lines, alpha, t_end, rtols, seeds=(1, 2, 3, 4)):
    """The TR-BDF2 / BDF comparison on other draws of the radii: one lattice's max error is
    set by its one or two marginal sites, so its matched ratios move with the draw."""
    from blistercli import lattice
    baseline_names = ("BDF",) + CVODES
    tables = {b: [] for b in baseline_names}
    by_metric = {(b, at): [] for b in baseline_names for at in (1, 2)}
    for seed in seeds:
        model, K = _lattice_setup(20, seed)
        analysis = lattice.symbolic_analysis(K)
        errors, _ = _errors_against_reference(model, K, analysis, alpha, t_end)
        runs = [("tr-bdf2", r) for r in rtols + (1e-5,)] + [("bdf", r) for r in (1e-4, 3e-5, 1e-5, 3e-6, 1e-6)]
        fns = {(m, r): (lambda m=m, r=r: lattice.integrate(model, K, lattice.Feed(alpha=alpha),
                                                            t_end=t_end, rtol=r, method=m,
                                                            analysis=analysis).v)
               for m, r in runs}
        fns.update({("BDF", r): (lambda r=r: _solve_ivp_lattice(model, K, alpha, t_end, "BDF", r)[0])
                    for r in rtols})
        pressures = _cvode_pressures(model)
        fns.update({(m, r): (lambda m=m, r=r: baselines.cvode_lattice(pressures[m], K, alpha, t_end, r)[0])
                    for m in CVODES for r in CVODE_RTOLS})
        timings = timed_interleaved(fns, repeats=3)
        ours = [(t, *errors(v), k[1]) for k, (t, v) in timings.items() if k[0] in lattice.METHODS]
        for baseline in baseline_names:
            theirs = [(t, *errors(v), k[1]) for k, (t, v) in timings.items() if k[0] == baseline]
            cells = []
            for t_b, e_max, e_q, rtol in theirs:
                pair = []
                for at, e_b in ((1, e_max), (2, e_q)):
                    matched = matched_ratios([(p[0], p[at], "") for p in ours], [(t_b, e_b, "")])
                    r = matched[0][4] if matched else np.nan
                    by_metric[baseline, at].append(r)
                    pair.append(f"{r:.1f}x" if matched else "-")
                cells.append(" / ".join(pair))
            tables[baseline].append(f"| {seed} | " + " | ".join(cells) + " |")
    for baseline in baseline_names:
        its_rtols = rtols if baseline == "BDF" else CVODE_RTOLS
        label = "solve_ivp BDF" if baseline == "BDF" else baseline
        summary = {at: np.array(by_metric[baseline, at])[np.isfinite(by_metric[baseline, at])] for at in (1, 2)}
        lines += ["", f"Speed-up against {label} at matched error on {len(seeds)} other lattices (other draws "
                  "of the radii; ours: the cheapest of TR-BDF2 at rtol 3e-2 to 1e-5 and BDF at 1e-4 to 1e-6, "
                  "medians of 3 round-robin rounds with the baselines' runs), max error / 99 % quantile, per "
                  "baseline rtol:", "",
                  "| seed | " + " | ".join(f"rtol={r:g}" for r in its_rtols) + " |",
                  "|---:|" + "---:|" * len(its_rtols)] + tables[baseline]
        if summary[1].size:
            lines += ["", f"Over these {len(seeds)} x {len(its_rtols)} points: max error "
                      f"{summary[1].min():.1f}x to {summary[1].max():.1f}x (median {np.median(summary[1]):.1f}x); "
                      f"99 % quantile {summary[2].min():.1f}x to {summary[2].max():.1f}x "
                      f"(median {np.median(summary[2]):.1f}x)."]


def bench_replicates(lines):
    """One replicate as `blister ensemble` runs it (ensemble.run_replicate), per shipped config."""
    from blistercli import lattice
    from blistercli.workflows import ensemble
    from blistercli.config import sections as parameters
    from blistercli.config.resources import shipped
    curve = curves.master_curve()
    lattice.warm_up()
    lines += ["## One replicate as the ensemble runs it", "",
              "ensemble.run_replicate on the shipped configs (radii drawn, skip rule, integration at "
              "the config's tolerance; the lattice's symbolic analysis is computed before timing, as "
              "in a run). The first 30 (case, replicate) pairs that are integrated, in config order "
              "cycling over cases; replicates that the skip rule answers are timed apart.", "",
              "| config | integrated | median [ms] | min [ms] | max [ms] | skipped | median skip [ms] |",
              "|---|---:|---:|---:|---:|---:|---:|"]
    for path in ("configs/alpha-sweep.yaml", "configs/rho-T.yaml"):
        cfg = ensemble.load_config(shipped(Path(path).name))
        setups = ensemble.setups_of(cfg, curve)
        lat = parameters.lattice(cfg["lattice"])
        lat.operator()
        run, skip = [], []
        for rep in range(cfg["replicates"]):
            for ci, setup in enumerate(setups):
                if len(run) >= 30:
                    break
                seed = ensemble.seed_for(cfg["seed"], ci, rep)
                t = time.perf_counter()
                out = ensemble.run_replicate(setup, lat, cfg["integrator"], curve, seed)
                (skip if out["skipped"] else run).append(time.perf_counter() - t)
        ms = 1e3 * np.array(run)
        sk = f"{1e3 * np.median(skip):.2f}" if skip else "-"
        lines.append(f"| {path} | {len(run)} | {np.median(ms):.1f} | {ms.min():.1f} | {ms.max():.1f} | "
                     f"{len(skip)} | {sk} |")
    lines.append("")


def _sweep_replicate(cfg, setup, curve, seed):
    from blistercli.workflows import ensemble
    from blistercli.config import sections as parameters
    t = time.process_time()
    out = ensemble.run_replicate(setup, parameters.lattice(cfg["lattice"]), cfg["integrator"], curve, seed)
    return time.process_time() - t, int(out["inflated"].sum()), out["v"], out["skipped"]


def bench_default(lines):
    """The default integrator: the shipped sweeps at each candidate against tight references."""
    import copy

    from joblib import Parallel, delayed

    from blistercli import lattice
    from blistercli.workflows import ensemble
    from blistercli.config.resources import shipped
    curve = curves.master_curve()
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
        base = ensemble.load_config(shipped(Path(path).name))
        jobs = []
        for method, rtol in specs + refs:
            cfg = copy.deepcopy(base)
            cfg["integrator"].update(method=method, rtol=rtol)
            jobs.append([((method, rtol), cfg, setup, ensemble.seed_for(cfg["seed"], c, r))
                         for c, setup in enumerate(ensemble.setups_of(cfg, curve))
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


def bench_phase(lines):
    from blistercli.config import sections as parameters
    from blistercli.workflows import phasediagram
    from blistercli.physics import single_blister
    curve = curves.master_curve()
    p = parameters.blister_model(phasediagram.resolve({}))
    lines += ["## Phase diagram", "", "| grid | time [s] |", "|---|---:|"]
    for n in (50, 200):
        t, _ = timed(lambda: single_blister.phase_grid(p, curve, np.linspace(0.5, 2.3, n),
                                                       np.linspace(305, 335, n)),
                     repeats=3 if n < 200 else 1)
        lines.append(f"| {n} x {n} | {t:.3f} |")
    lines.append("")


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
    warm = ensemble.resolve_config({"replicates": 4, "alpha": [1.0], "lattice": {"sites": 20}})
    with tempfile.TemporaryDirectory() as d:
        ensemble.run_ensemble(warm, Path(d) / "run", n_jobs=2, mapper=joblib_map(2))
        ensemble.run_ensemble(warm, Path(d) / "here", n_jobs=1)        # and this process's kernels
    for r in reps:
        cfg = ensemble.resolve_config({"replicates": r, "alpha": [1.0], "lattice": {"sites": 20}})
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


def bench_calibrate(lines):
    """`blister calibrate` on the shipped experiment statements: one evaluation of the
    objective (12 conditions x 6 replicates, 20 x 20, 2 workers) and a one-parameter fit."""
    import tempfile

    import yaml

    from blistercli.workflows import calibrate as cal
    from blistercli.workflows.ensemble.runner import joblib_map
    from blistercli.config.resources import shipped
    curve = curves.master_curve()
    obs_path = shipped("observations/paper-experiment.yaml")
    base, fit, observations, trends = cal.load_observations(obs_path)
    conditions = cal.conditions_of(observations, trends)
    cfg = cal.config_at(base, [], [], conditions)
    mapper = joblib_map(2)
    list(mapper(_busy, [(10,), (10,)]))                     # start the workers first
    times = []
    for _ in range(3):
        t = time.perf_counter()
        cal.evaluate(cfg, curve, mapper)
        times.append(time.perf_counter() - t)
    with tempfile.TemporaryDirectory() as d:
        one = dict(yaml.safe_load(obs_path.read_text()), base=str(obs_path.parent / "../calibration.yaml"),
                   fit={"skin.modulus_factor": [10, 2000]})
        path = Path(d) / "one.yaml"
        path.write_text(yaml.safe_dump(one))
        t = time.perf_counter()
        result = cal.calibrate(path, Path(d) / "out", curve=curve, mapper=mapper)
        fit_time = time.perf_counter() - t
    lines += ["## Calibration", "",
              f"`blister calibrate` on the shipped experiment statements: {len(conditions)} conditions x "
              f"{cfg['replicates']} seeded replicates on a {cfg['lattice']['sites']} x "
              f"{cfg['lattice']['sites']} lattice per evaluation of the objective, 2 joblib workers.", "",
              "| what | time [s] |", "|---|---:|",
              f"| one evaluation of the objective (median of 3) | {statistics.median(times):.2f} |",
              f"| a one-parameter fit (skin.modulus_factor, {result['evaluations']} evaluations) | {fit_time:.1f} |",
              ""]


def _timed_command(blister, config, out, env):
    """(seconds to the first replicate started, seconds for the whole run) of one
    `blister ensemble` into a fresh folder; the start is the earliest part's started_at."""
    import subprocess
    t0 = time.time()
    subprocess.run([blister, "-q", "ensemble", config, "--out", str(out)], check=True, env=env,
                   cwd=out.parent)
    total = time.time() - t0
    starts = []
    for part in (out / "parts").glob("*.npz"):
        with np.load(part) as z:
            starts.append(float(z["started_at"]))
    return min(starts) - t0, total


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


SECTIONS = {"master": bench_master, "lattice": bench_lattice, "size": bench_size,
            "replicates": bench_replicates, "default": bench_default, "phase": bench_phase,
            "scaling": bench_scaling, "pipelines": bench_pipelines, "startup": bench_startup,
            "calibrate": bench_calibrate}


def main(argv):
    chosen = argv or list(SECTIONS)
    lines = ["# Benchmarks", "",
             "Written by `make bench` (benchmarks/run.py); every number below was measured in "
             "that one run on the machine listed at the end.", ""]
    for name in chosen:
        print(f"benchmark: {name}", file=sys.stderr)
        SECTIONS[name](lines)
    lines += machine_lines()
    DOCS.mkdir(exist_ok=True)
    (DOCS / "benchmarks.md").write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main(sys.argv[1:])
