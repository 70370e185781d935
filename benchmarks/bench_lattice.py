"""Section lattice: one replicate at matched error beside scipy's solve_ivp (BDF, Radau)
and SUNDIALS CVODE, on the benchmark lattice and four other draws of the radii."""

import numpy as np

import baselines
from harness import _plot_wp, matched_ratios, timed, timed_interleaved

from blistercli.store import curves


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
    # by every replicate (Lattice.analysis); timed on their own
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
