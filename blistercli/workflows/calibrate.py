"""``blister calibrate``: fit config parameters to observations, on the lattice ensembles.

The observations file's format is config.observations'; the evaluations and the
trace on disk are store.calibration's.

Every evaluation of the objective runs the base config's replicates at every
observed condition, with the *same* seeds for every parameter value (common random
numbers: the radii are the same draws, so the objective changes with the
parameters, not with the noise). Densities enter by weighted least squares,
((n - n_obs)/sigma)^2 with sigma^2 = std_obs^2 + (the model's seed spread)^2/R;
a yes/no statement by a margin and a count: (max(0, delta - s m)/delta)^2 + (the
fraction of replicates that disagree), with m the median over the replicates of
log gamma_L (the quasi-static criterion with each replicate's own radii: smooth in
the parameters), s = +1 for "blisters", -1 for none, and delta = 0.05, the margin
beyond which gamma_L and the integrated lattice agree (tests); a trend by a penalty
on each step that is not at least 2 % of the density with every site inflated. The
total is read as a chi^2: exactly so for densities (Gaussian, the observation's and the
seeds' spread together), by convention for a statement (a term of 1 at the criterion's
boundary) and a trend.

The search is on a log scale within the bounds (calibration.search: a seeded Sobol
design with the start point, then local refinement, saying whether it converged); the
uncertainty is each key's profile likelihood (calibration.uncertainty: 68 % and 95 %
intervals at Delta chi^2 = 1 and 3.84, a key whose profile stays flat to a bound
reported as not constrained, correlations from the likelihood-weighted evaluations).
The profile is conditional on the fit's seeds: with common random numbers a step of the
objective (a condition's replicates starting to blister) sits where these seeds put it;
so each interval is widened in quadrature by how far the optimum moves over resamples of
the replicates (calibration.uncertainty.resampled_optima; docs/model.md).
Evaluations are kept in ``DIR/evaluations/`` as they finish, so an interrupted fit
resumes where it stopped.
"""

import logging
import math
import time
from pathlib import Path

import numpy as np

from blistercli import __version__
from blistercli.calibration.search import minimise
from blistercli.calibration.uncertainty import (draw_sets, most_evaluations, profile, resampled_optima,
                                                weighted_correlation, widened)
from blistercli.config.ensemble import as_written, check_n_jobs
from blistercli.config.observations import (conditions_of, load_observations, run_at, trend_pairs,
                                            value_at)
from blistercli.constants import RHO0
from blistercli.store import calibration as calibration_store
from blistercli.store.calibration import TraceEntry
from blistercli.store.atomic import check_writable, folder_lock, write_text_atomic
from blistercli.store.stamps import config_hash
from blistercli.workflows.ensemble import replicate
from blistercli.workflows.ensemble.cases import case_setups

log = logging.getLogger("blistercli")

# parameter sets drawn from the intervals for predictions: each runs every condition as a
# sub-run, so a prediction costs (1 + this) ensembles
PARAMETER_SETS = 8
MARGIN = 0.05             # log gamma_L beyond which the criterion and the lattice agree
# a point this much better (chi^2) than the search's, met on a profile, restarts the profiles
REPROFILE_GAIN = 0.5


# ---------------------------------------------------------------------------- one evaluation

def _condition_task(setup, lattice, integrator, read, curve, model, seed, c, replicates, margins=True):
    """Replicates of one condition: counts per mm^2 at both read points, and each
    replicate's log gamma_L with its own radii (NaN unless ``margins``: only a yes/no
    statement reads it)."""
    from blistercli.physics.lattice_criterion import lattice_inflation_ratio
    dens, late, margin = [], [], []
    for r in range(replicates):
        out = replicate.run_replicate(setup, lattice, integrator, read, curve, replicate.seed_for(seed, c, r))
        dens.append(out.inflated.sum() / lattice.area_mm2)
        late.append(out.inflated_late.sum() / lattice.area_mm2)
        if not margins:
            margin.append(math.nan)
            continue
        with np.errstate(divide="ignore", invalid="ignore"):
            g = float(lattice_inflation_ratio(model, curve, setup.rho_rel * RHO0, setup.T_K, out.radii))
        margin.append(math.log(g) if g > 0 else -5.0)
    return c, np.array(dens), np.array(late), np.array(margin)


def evaluate(spec, curve, mapper, margins=None):
    """Per condition of ``spec`` (its cases): (densities, late densities, log gamma_L
    margins), one entry per replicate; ``margins`` (a flag per condition, default all)
    says where the margins are wanted, NaN elsewhere."""
    setups = case_setups(spec, curve)
    margins = [True] * len(setups) if margins is None else list(margins)
    args = [(s, spec.lattice, spec.integrator, spec.read, curve, spec.model, spec.seed, c, spec.replicates,
             margins[c]) for c, s in enumerate(setups)]
    out = {}
    for c, dens, late, margin in mapper(_condition_task, args):
        out[c] = (dens, late, margin)
    return [out[c] for c in range(len(setups))]


TREND_STEP = 0.02         # a trend wants each step to be at least this fraction of every site inflated


def objective(values, observations, conditions, trends=(), full=1.0):
    """(total, per-observation and per-trend terms, worst yes/no margin) from
    :func:`evaluate`'s values. ``full``: the density with every site inflated [1/mm^2],
    the scale of a trend's term: ((TREND_STEP full - step)/(TREND_STEP full))^2 for each
    step of a trend smaller than TREND_STEP full (a fall that ends at zero counts).

    The replicates are the last axis of each array; leading axes (a batch of resamples of
    them, calibration.uncertainty.resampled_optima) carry through to the total and the
    worst margin, and the terms get one more axis in front."""
    # each condition's statistics once, however many observations share it
    dens = np.stack([v[0] for v in values], axis=-2)                  # [..., condition, replicate]
    R = dens.shape[-1]
    mean = dens.mean(axis=-1)
    at = {c: i for i, c in enumerate(conditions)}
    where = np.array([at[o["rho_rel"], o["T_K"]] for o in observations], int)
    is_density = np.array([o["density_per_mm2"] is not None for o in observations], bool)
    obs_terms = np.zeros((len(observations),) + mean.shape[:-1])
    worst = np.inf
    if is_density.any():
        i = where[is_density]
        d = np.array([o["density_per_mm2"] for o in observations if o["density_per_mm2"] is not None])
        s2 = np.array([o["std_per_mm2"] for o in observations if o["density_per_mm2"] is not None]) ** 2
        sigma2 = s2 + dens.var(axis=-1, ddof=1)[..., i] / R if R > 1 else s2
        obs_terms[is_density] = np.moveaxis((mean[..., i] - d) ** 2 / sigma2, -1, 0)
    if not is_density.all():
        i = where[~is_density]
        blisters = np.array([bool(o["blisters"]) for o in observations if o["density_per_mm2"] is None])
        sign = np.where(blisters, 1.0, -1.0)
        m = np.median(np.stack([v[2] for v in values], axis=-2), axis=-1)[..., i]
        positive = np.mean(dens > 0, axis=-1)[..., i]
        agree = np.where(blisters, positive, 1.0 - positive)
        obs_terms[~is_density] = np.moveaxis((np.maximum(0.0, MARGIN - sign * m) / MARGIN) ** 2 + (1.0 - agree), -1, 0)
        worst = np.min(sign * m, axis=-1)
    trend_terms = []
    n = {c: mean[..., k] for c, k in at.items()}
    for t in trends:
        term = 0.0
        for low, high in trend_pairs(t, conditions):
            short = np.maximum(0.0, (TREND_STEP * full - (n[high] - n[low])) / (TREND_STEP * full)) ** 2
            if t["density"] == "falls_with_rho":                      # both at zero: no step wanted
                short = np.where((n[high] == 0.0) & (n[low] == 0.0), 0.0, short)
            term = term + short
        trend_terms.append(np.broadcast_to(term, mean.shape[:-1]))
    terms = np.concatenate([obs_terms, np.array(trend_terms, float).reshape((len(trend_terms),) + mean.shape[:-1])])
    # a small reward for the worst margin picks the middle of a range where every term is 0
    reward = np.where(np.isfinite(worst), 1e-3 * np.clip(worst, -5.0, 5.0), 0.0)
    total = terms.sum(axis=0) - reward
    if np.ndim(total) == 0:
        return float(total), terms, float(worst)
    return total, terms, worst


# ---------------------------------------------------------------------------- the search

def calibrate(obs_path, out, base_override=None, n_jobs=None, progress=False, curve=None, mapper=None,
              max_evaluations=None, force=False, intervals=True, start=None, parameter_sets=PARAMETER_SETS):
    """Fit, write DIR/calibrated.yaml, DIR/report.md and DIR/calibration.h5; returns a dict
    with the fitted values, the objective and the trace."""
    from blistercli.store import curves
    from blistercli.workflows.ensemble.runner import joblib_map, serial_map
    base, fit, observations, trends = load_observations(obs_path, base_override)
    out = Path(out)
    check_writable(out / "calibrated.yaml", "--out")
    keys = list(fit)
    conditions = conditions_of(observations, trends)
    inputs = {"base": base, "fit": fit, "observations": observations, "trends": trends}
    inputs_hash = config_hash(inputs)
    at_base = run_at(base, [], [], conditions)
    curve = at_base.model.skin.check_curve(curve or curves.master_curve(at_base.model.skin.curve_inputs()))
    n_jobs = at_base.n_jobs if n_jobs is None else check_n_jobs(n_jobs, "--n-jobs")
    mapper = mapper or (serial_map if n_jobs == 1 else joblib_map(n_jobs))
    lo = np.log([fit[k][0] for k in keys])
    hi = np.log([fit[k][1] for k in keys])
    u0 = np.log(start if start is not None else _start(base, keys, conditions, curve, lo, hi))
    bounds_x = np.array([fit[k] for k in keys], float)
    # the margins (a quasi-static criterion per replicate) are read by yes/no statements only
    stated = [any(o["density_per_mm2"] is None and (o["rho_rel"], o["T_K"]) == c for o in observations)
              for c in conditions]

    def to_x(u):
        """Search coordinates to values, inside the bounds as given: exp(log(b)) can round
        past b, and a bound at a key's own limit would then be refused."""
        return np.clip(np.exp(np.clip(u, lo, hi)), bounds_x[:, 0], bounds_x[:, 1])

    budget = max_evaluations or (30 if len(keys) == 1 else 40 * len(keys))
    trace = []
    bar = None
    with folder_lock(out, "blister calibrate"):
        calibration_store.prepare(out, inputs_hash, force)
        cache = calibration_store.Evaluations(out, inputs_hash)
        if progress:
            from tqdm import tqdm
            bar = tqdm(total=budget, unit="evaluation", desc="calibrate: search", leave=False)
        started = time.perf_counter()
        reused, made_here = [0], set()    # evaluations read back from an earlier run; this run's

        def f(u):
            x = to_x(u)
            spec = run_at(base, keys, x, conditions)
            values = cache.get(x)
            if values is None:
                values = evaluate(spec, curve, mapper, stated)
                cache.put(x, values)
                made_here.add(tuple(x))
            elif tuple(x) not in made_here:
                reused[0] += 1
            total, terms, worst = objective(values, observations, conditions, trends, spec.full_density_per_mm2)
            trace.append(TraceEntry(x, total, terms, worst, values))
            if bar:
                bar.update()
            return total
        try:
            found = minimise(f, lo, hi, start=np.clip(u0, lo, hi), budget=budget)
            best_u, best_value, profiles, checked = found.u, found.value, [], None
            # a profile walks the ridge and may find a clearly better point than the search:
            # then the profiles start again from it (twice at most), so that the intervals
            # are those of the best point; profiles that find none check the optimum
            for _ in range(3 if intervals else 0):
                if bar:                                # the profiles' share, at most
                    bar.set_description("calibrate: profiles")
                    bar.total = bar.n + len(keys) * most_evaluations(len(keys))
                    bar.refresh()
                profiles = [profile(f, best_u, lo, hi, j) for j in range(len(keys))]
                seen_u, seen = min(((np.log(t.x), t.objective) for t in trace), key=lambda p: p[1])
                checked = bool(seen >= best_value - REPROFILE_GAIN)
                if checked:
                    break
                best_u, best_value = seen_u, seen
        finally:
            if bar:
                bar.total = bar.n
                bar.close()
        if not found.converged and not checked:
            log.warning("calibrate: the search %s%s; raise the budget with --max-evaluations", found.message,
                        "" if checked is False else ", and no profile checked the optimum")
        if checked is False:
            log.warning("calibrate: the profiles kept finding better points (three restarts); the optimum "
                        "and its intervals are not settled: widen the bounds or raise the budget")
        x_best = to_x(best_u)
        spec = run_at(base, keys, x_best, conditions)
        values = cache.get(x_best) or evaluate(spec, curve, mapper, stated)
        total, terms, worst = objective(values, observations, conditions, trends, spec.full_density_per_mm2)
        elapsed = time.perf_counter() - started
        points = [(np.log(t.x), t.objective) for t in trace]
        chi2 = lambda v: objective(v, observations, conditions, trends, spec.full_density_per_mm2)[0]  # noqa: E731
        optima = (resampled_optima([(np.log(t.x), t.values) for t in trace], chi2) if profiles else None)
        uncertainty = _uncertainty(keys, profiles, points, to_x, best_u, lo, hi, optima, parameter_sets)
        cfg = as_written(dict(spec.resolved, name="calibrated"), base, fit)
        met = [_met(o, values[conditions.index((o["rho_rel"], o["T_K"]))][0]) for o in observations]
        result = {"fit": dict(zip(keys, map(float, x_best))), "objective": total, "terms": terms, "met": met,
                  "worst_margin": worst, "values": values, "config": cfg, "spec": spec, "trace": trace,
                  "evaluations": len(trace), "reused": reused[0], "seconds": elapsed, "bounds": fit,
                  "observations": observations, "trends": trends, "conditions": conditions,
                  "converged": found.converged, "search": found.message, "optimum_checked": checked,
                  **uncertainty}
        import yaml
        write_text_atomic(out / "calibrated.yaml",
                          f"# Written by blister calibrate from {Path(obs_path).name}: the base config with the\n"
                          f"# fitted values; its cases are the observed conditions.\n"
                          + yaml.safe_dump(cfg, sort_keys=False))
        write_text_atomic(out / "report.md", report(result, Path(obs_path).name))
        calibration_store.write_trace(out / "calibration.h5", inputs, result)
    return result


def _uncertainty(keys, profiles, points, to_x, best_u, lo, hi, optima=None, samples=PARAMETER_SETS):
    """Intervals [config units] per key and level (the profile's, widened by the resampled
    optima's spread), the profile's own, whether the data constrain each key, the
    correlations, the profiles, and parameter sets drawn for predictions."""
    out = {"intervals": {}, "profile_intervals": {}, "constrained": {}, "profiles": {}, "correlation": None,
           "samples": None}
    for key, prof in zip(keys, profiles):
        j = keys.index(key)

        def value(u):
            full = np.zeros(len(keys))
            full[j] = u
            return float(to_x(full)[j])

        def shown(intervals):
            return {level: (value(a), value(b), open_lo, open_hi) for level, (a, b, open_lo, open_hi) in intervals.items()}
        out["profile_intervals"][key] = shown(prof.intervals)
        if optima is not None:
            prof.intervals = widened(prof.intervals, best_u[j], optima[:, j], lo[j], hi[j])
        out["intervals"][key] = shown(prof.intervals)
        out["constrained"][key] = prof.constrained("95")
        out["profiles"][key] = prof
    out["correlation"] = weighted_correlation(points)
    if profiles:
        out["samples"] = np.array([to_x(u) for u in draw_sets(best_u, profiles, out["correlation"], lo, hi,
                                                             samples)])
    return out


def _start(base, keys, conditions, curve, lo, hi):
    """Where the search starts (evaluated first): each fitted key's value in the base
    config, but for l_over_lc its geometric value (eq. 9's l_c = V_c^(1/3): spacing /
    V_c^(1/3)), and the middle of its bounds where the base leaves a key null."""
    spec = run_at(base, [], [], conditions)
    out = []
    for j, key in enumerate(keys):
        value = value_at(spec, key)
        if key == "site.l_over_lc":
            V_c = case_setups(spec, curve)[0].V_c_m3
            value = spec.lattice.spacing_m / V_c ** (1.0 / 3.0)
        out.append(value if value is not None else math.exp(0.5 * (lo[j] + hi[j])))
    return np.clip(out, np.exp(lo), np.exp(hi))


# ---------------------------------------------------------------------------- outputs

def _met(o, dens):
    if o["density_per_mm2"] is not None:
        sd = math.hypot(o["std_per_mm2"], dens.std(ddof=1) / math.sqrt(len(dens)) if len(dens) > 1 else 0.0)
        return abs(dens.mean() - o["density_per_mm2"]) <= 2 * sd
    return bool(np.all((dens > 0) == o["blisters"]))


def trend_checks(result):
    """(statement, met, detail) for each trend, from the densities at the read point."""
    conds, values = result["conditions"], result["values"]
    n = {c: float(v[0].mean()) for c, v in zip(conds, values)}
    out = []
    for t in result["trends"]:
        rhos = t["rho_rel"] or sorted({r for r, _ in conds})
        Ts = t["T_K"] or sorted({T for _, T in conds})
        if t["density"] == "rises_with_T":
            groups = [[n.get((r, T)) for T in sorted(Ts)] for r in rhos]
            label, across = "density rises with T", rhos
        else:
            groups = [[n.get((r, T)) for r in sorted(rhos)] for T in Ts]
            label, across = "density falls with rho", Ts
        ok, detail = True, []
        for key, g in zip(across, groups):
            g = [x for x in g if x is not None]
            mono = all(b > a for a, b in zip(g, g[1:])) if t["density"] == "rises_with_T" else \
                all(b < a or b == a == 0.0 for a, b in zip(g, g[1:]))
            ok &= mono
            detail.append(f"{key:g}: " + " / ".join(f"{x:.3g}" for x in g))
        out.append((label, ok, "; ".join(detail)))
    return out


def _checked(checked):
    """What the profiles say of the search's optimum."""
    if checked is None:
        return ""
    if checked:
        return (f" The profiles, walking out from the optimum along each key, found no point "
                f"better by more than {REPROFILE_GAIN:g} in chi^2: it is the best point within that.")
    return (f" **The profiles kept finding points better by more than {REPROFILE_GAIN:g} in chi^2** "
            "(three restarts): the optimum and its intervals are not settled; widen the bounds "
            "or raise the budget (`--max-evaluations`).")


def report(result, source):
    spec = result["spec"]
    lines = [f"# Calibration report: {source}", "",
             f"Written by `blister calibrate` (blistercli {__version__}). {result['evaluations']} evaluations "
             f"of the objective in {result['seconds']:.1f} s"
             + (f" ({result['reused']} of them read back from an earlier run: the time is this run's)"
                if result.get("reused") else "") + f"; each runs {spec.replicates} "
             f"seeded replicates (the same seeds every time) at each of the {len(result['conditions'])} "
             f"observed conditions on a {spec.lattice.sites} x {spec.lattice.sites} lattice. Densities "
             f"are per mm^2, read when the gel's influx falls below {spec.read.stall_fraction:g} of its "
             f"peak (later: {spec.read.late_stall_fraction:g}).", "",
             "## Fitted values", "",
             f"Search: {result['search']}.{_checked(result.get('optimum_checked'))} Intervals: where each key's profile likelihood stays within "
             "Delta chi^2 = 1 (68 %) and 3.84 (95 %) of its minimum (the observations' spread, at the "
             "fit's seeds), widened in quadrature by how far the optimum moves when each condition's "
             "replicates are resampled (the seeds' spread: 16-84 % and 2.5-97.5 % of 200 bootstrap "
             "optima); '>' or '<' marks an end that reaches the bound (the data do not bound the key "
             "on that side).", "",
             "| key | best | 68 % interval | 95 % interval | 95 %, profile only | constrained by the data | bounds |",
             "|---|---:|---|---|---|---|---|"]

    def shown(iv):
        a, b, open_lo, open_hi = iv
        return f"{'<' if open_lo else ''}{a:.4g} - {b:.4g}{'>' if open_hi else ''}"
    unconstrained = []
    for key, value in result["fit"].items():
        lo, hi = result["bounds"][key]
        ivs = result.get("intervals", {}).get(key)
        said = {"yes": "yes", "one side": "on one side only", "no": "**no**"}.get(result.get("constrained", {}).get(key), "not computed")
        if said == "**no**":
            a, b = ivs["68"][:2]
            unconstrained.append(f"`{key}`: anything in {a:.4g} - {b:.4g} is equally good (Delta chi^2 < 1)")
        own = result.get("profile_intervals", {}).get(key)
        lines.append(f"| `{key}` | {value:.4g} | {shown(ivs['68']) if ivs else '-'} | {shown(ivs['95']) if ivs else '-'} "
                     f"| {shown(own['95']) if own else '-'} | {said} | [{lo:g}, {hi:g}] |")
    corr = result.get("correlation")
    if corr is not None:
        keys = list(result["fit"])
        pairs = [f"`{keys[i]}` ~ `{keys[j]}`: {corr[i, j]:+.2f}" for i in range(len(keys)) for j in range(i + 1, len(keys))]
        lines += ["", "Correlation (of the log values, likelihood-weighted over the evaluations): "
                  + "; ".join(pairs) + "."]
    full = spec.full_density_per_mm2
    measured = [o["density_per_mm2"] for o in result["observations"] if o["density_per_mm2"] is not None]
    if measured and min(measured) >= 0.95 * full:
        lines += ["", f"**Every measured density is at the cap** (every defect inflated, {full:.3g} /mm^2): "
                  "they say only that all defects blister, so they bound the keys from one side at most, "
                  "and the intervals are not to be trusted beyond that."]
    if unconstrained:
        lines += ["", "Not constrained: " + "; ".join(unconstrained) + ". The best value of such a key "
                  "is one of many equally good ones: predictions carry the whole range (`blister ensemble "
                  "--calibration`)."]
    lines += ["", f"Objective (chi^2) {result['objective']:.4g}; worst yes/no margin (log gamma_L, > 0: the "
              f"statement holds by the criterion) {result['worst_margin']:.3f}.", "",
              "## Each observation beside the model", "",
              "| rho/rho0 | T [K] | observed | model: density [1/mm^2] | later read | replicates with blisters | "
              "margin log gamma_L | term | met |", "|---:|---:|---|---:|---:|---:|---:|---:|---|"]
    unmet = []
    for o, term in zip(result["observations"], result["terms"][:len(result["observations"])]):
        dens, late, margin = result["values"][result["conditions"].index((o["rho_rel"], o["T_K"]))]
        seen = (f"{o['density_per_mm2']:g} +- {o['std_per_mm2']:g} /mm^2" if o["density_per_mm2"] is not None
                else "blisters" if o["blisters"] else "none")
        met = _met(o, dens)
        if not met:
            unmet.append(f"{o['rho_rel']:g} rho0, {o['T_K']:g} K ({seen})")
        sd = dens.std(ddof=1) if len(dens) > 1 else 0.0
        lines.append(f"| {o['rho_rel']:g} | {o['T_K']:g} | {seen} | {dens.mean():.4g} +- {sd:.2g} | "
                     f"{late.mean():.4g} | {int(np.sum(dens > 0))} of {len(dens)} | "
                     f"{'-' if np.all(np.isnan(margin)) else format(np.median(margin), '.3f')} | "
                     f"{term:.3g} | {'yes' if met else '**no**'} |")
    lines += ["", "Met: a density within two standard deviations (the observation's and the seed "
              "mean's, combined); a yes/no statement in every replicate. A trend: strictly "
              "monotone (a fall may end at zero).", ""]
    checks = trend_checks(result)
    if checks:
        lines += ["## Trends", "", "| trend | met | term | model densities |", "|---|---|---:|---|"]
        for (label, ok, detail), term in zip(checks, result["terms"][len(result["observations"]):]):
            lines.append(f"| {label} | {'yes' if ok else '**no**'} | {term:.3g} | {detail} |")
            if not ok:
                unmet.append(label)
        lines.append("")
    lines += ["## Not met", ""] + ([f"- {u}" for u in unmet] if unmet else ["- none"]) + [""]
    return "\n".join(lines)
