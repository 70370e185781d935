"""``blister calibrate``: fit config parameters to observations, on the lattice ensembles.

The observations file's format is config.observations'; the objective and what "met"
means are calibration.objective's; the evaluations and the trace on disk are
store.calibration's; report.md is reports.calibration's, from the
:class:`~blistercli.calibration.result.FitResult` this returns.

Every evaluation of the objective runs the base config's replicates at every
observed condition, with the *same* seeds for every parameter value (common random
numbers: the radii are the same draws, so the objective changes with the
parameters, not with the noise).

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

from blistercli.calibration.objective import objective
from blistercli.calibration.result import FitResult, TraceEntry
from blistercli.calibration.search import minimise
from blistercli.calibration.uncertainty import (REPROFILE_GAIN, draw_sets, most_evaluations, profile,
                                                resampled_optima, weighted_correlation, widened)
from blistercli.config.ensemble import as_written, check_n_jobs
from blistercli.config.observations import conditions_of, load_observations, run_at, value_at
from blistercli.constants import RHO0
from blistercli.reports.calibration import report
from blistercli.store import calibration as calibration_store
from blistercli.store.atomic import check_writable, folder_lock, write_text_atomic
from blistercli.store.stamps import config_hash
from blistercli.workflows.ensemble import replicate
from blistercli.workflows.ensemble.cases import case_setups

log = logging.getLogger("blistercli")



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


# ---------------------------------------------------------------------------- the search

def calibrate(obs_path, out, base_override=None, n_jobs=None, progress=False, curve=None, mapper=None,
              max_evaluations=None, force=False, intervals=True, start=None, parameter_sets=None):
    """Fit, write DIR/calibrated.yaml, DIR/report.md and DIR/calibration.h5; returns the
    :class:`FitResult`. ``max_evaluations`` and ``parameter_sets`` override the file's
    budget: section."""
    from blistercli.store import curves
    from blistercli.workflows.ensemble.runner import joblib_map, serial_map
    read = load_observations(obs_path, base_override)
    base, fit, observations, trends = read.base, read.fit, read.observations, read.trends
    max_evaluations = max_evaluations or read.max_evaluations
    parameter_sets = parameter_sets or read.parameter_sets
    out = Path(out)
    check_writable(out / "calibrated.yaml", "--out")
    keys = list(fit)
    conditions = conditions_of(observations, trends)
    inputs = read.inputs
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
        bar = _StagedBar(budget, len(keys) * most_evaluations(len(keys)) if intervals else 0) if progress else None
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
            trace.append(TraceEntry(x=x, objective=total, terms=terms, worst_margin=worst, values=values))
            if bar is not None:
                bar.step()
            return total
        try:
            found = minimise(f, lo, hi, start=np.clip(u0, lo, hi), budget=budget)
            best_u, best_value, profiles, checked = found.u, found.value, [], None
            # a profile walks the ridge and may find a clearly better point than the search:
            # then the profiles start again from it (twice at most), so that the intervals
            # are those of the best point; profiles that find none check the optimum
            for _ in range(3 if intervals else 0):
                if bar is not None:
                    bar.profiles()
                profiles = [profile(f, best_u, lo, hi, j) for j in range(len(keys))]
                seen_u, seen = min(((np.log(t.x), t.objective) for t in trace), key=lambda p: p[1])
                checked = bool(seen >= best_value - REPROFILE_GAIN)
                if checked:
                    break
                best_u, best_value = seen_u, seen
        finally:
            if bar is not None:
                bar.close()
        if not found.converged:
            log.warning("calibrate: the search %s%s; raise budget.max_evaluations in the observations file "
                        "(or --max-evaluations)", found.message,
                        ", but the profiles found no better point" if checked else
                        "" if checked is False else ", and no profile checked the optimum")
        if checked is False:
            log.warning("calibrate: the profiles kept finding better points (three restarts); the optimum "
                        "and its intervals are not settled: widen the bounds or raise budget.max_evaluations")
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
        result = FitResult(fit=dict(zip(keys, map(float, x_best))), bounds=fit, objective=total, terms=terms,
                           worst_margin=worst, values=values, observations=observations, trends=trends,
                           conditions=conditions, spec=spec, config=cfg, trace=tuple(trace), reused=reused[0],
                           seconds=elapsed, converged=found.converged, search=found.message,
                           optimum_checked=checked, **uncertainty)
        import yaml
        write_text_atomic(out / "calibrated.yaml",
                          f"# Written by blister calibrate from {Path(obs_path).name}: the base config with the\n"
                          f"# fitted values; its cases are the observed conditions.\n"
                          + yaml.safe_dump(cfg, sort_keys=False))
        write_text_atomic(out / "report.md", report(result, Path(obs_path).name))
        calibration_store.write_trace(out / "calibration.h5", inputs, result)
    return result


class _StagedBar:
    """One progress bar over the search and the profiles, in per mille of the whole: the
    search's budget takes its share, each round of profiles its part of what is left. An
    evaluation moves it on within its stage, never past it (the search can pass its
    budget by a simplex, a profile need less than its most), so it never falls back when a
    stage ends early or late; it ends full."""

    TOTAL = 1000

    def __init__(self, budget, profile_evaluations):
        from tqdm import tqdm
        self.bar = tqdm(total=self.TOTAL, desc="calibrate: search", leave=False,
                        bar_format="{desc}: {percentage:3.0f}%|{bar}| {elapsed}{postfix}")
        search = self.TOTAL * budget / (budget + profile_evaluations) if profile_evaluations else self.TOTAL
        self.start, self.width, self.expected = 0.0, search, budget
        self.profile_evaluations, self.done, self.evaluations = profile_evaluations, 0, 0

    def _show(self, at):
        at = int(min(self.TOTAL, at))
        if at > self.bar.n:
            self.bar.update(at - self.bar.n)

    def step(self):
        self.done += 1
        self.evaluations += 1
        self.bar.set_postfix_str(f"{self.evaluations} evaluation{'' if self.evaluations == 1 else 's'}",
                                 refresh=False)
        # within the stage: up to 95 % of its width, the rest when the stage ends
        self._show(self.start + self.width * min(0.95, self.done / max(self.expected, 1)))

    def profiles(self):
        """A round of profiles begins: the stage before is complete; this one takes 80 %
        of what is left (a restart, should one follow, the rest's)."""
        self._show(self.start + self.width)
        self.start = float(self.bar.n)
        self.width = 0.8 * (self.TOTAL - self.start)
        self.expected, self.done = self.profile_evaluations, 0
        self.bar.set_description_str("calibrate: profiles", refresh=True)

    def close(self):
        self._show(self.TOTAL)
        self.bar.close()


def _uncertainty(keys, profiles, points, to_x, best_u, lo, hi, optima, samples):
    """FitResult's uncertainty fields: the intervals [config units] per key and level (the
    profile's, widened by the resampled optima's spread), the profile's own, whether the
    data constrain each key, the profiles, the correlation, and the parameter sets drawn
    for predictions."""
    out = {"intervals": {}, "profile_intervals": {}, "constrained": {}, "profiles": {}}
    for j, (key, prof) in enumerate(zip(keys, profiles)):

        def value(u, j=j):
            full = np.zeros(len(keys))
            full[j] = u
            return float(to_x(full)[j])
        out["profile_intervals"][key] = {level: iv.mapped(value) for level, iv in prof.intervals.items()}
        if optima is not None:
            prof.intervals = widened(prof.intervals, best_u[j], optima[:, j], lo[j], hi[j])
        out["intervals"][key] = {level: iv.mapped(value) for level, iv in prof.intervals.items()}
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


