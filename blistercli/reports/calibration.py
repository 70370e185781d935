"""report.md of a calibration, from its :class:`~blistercli.calibration.result.FitResult`."""
import numpy as np

from blistercli import __version__
from blistercli.calibration.objective import MET_RULE
from blistercli.calibration.uncertainty import REPROFILE_GAIN


def interval_text(iv, digits=4):
    """An interval as 'a - b', '<' or '>' marking an end at the bound."""
    return (f"{'<' if iv.open_low else ''}{iv.low:.{digits}g} - {iv.high:.{digits}g}"
            f"{'>' if iv.open_high else ''}")


def observed_text(o):
    """What an observation says, in words."""
    if o["density_per_mm2"] is not None:
        return f"{o['density_per_mm2']:g} +- {o['std_per_mm2']:g} /mm^2"
    return "blisters" if o["blisters"] else "none"


def checked_text(checked):
    """What the profiles say of the search's optimum."""
    if checked is None:
        return ""
    if checked:
        return (f" The profiles, walking out from the optimum along each key, found no point "
                f"better by more than {REPROFILE_GAIN:g} in chi^2: it is the best point within that.")
    return (f" **The profiles kept finding points better by more than {REPROFILE_GAIN:g} in chi^2** "
            "(three restarts): the optimum and its intervals are not settled; widen the bounds "
            "or raise the budget (`budget.max_evaluations`).")


def group_text(check):
    """A trend's model densities, group by group."""
    return "; ".join(f"{fixed:g}: " + " / ".join(f"{x:.3g}" for x in dens) for fixed, dens in check.groups)


def report(result, source):
    """report.md's text for ``result``, fitted to the observations file named ``source``."""
    spec = result.spec
    lines = [f"# Calibration report: {source}", "",
             f"Written by `blister calibrate` (blistercli {__version__}). {result.evaluations} evaluations "
             f"of the objective in {result.seconds:.1f} s"
             + (f" ({result.reused} of them read back from an earlier run: the time is this run's)"
                if result.reused else "") + f"; each runs {spec.replicates} "
             f"seeded replicates (the same seeds every time) at each of the {len(result.conditions)} "
             f"observed conditions on a {spec.lattice.sites} x {spec.lattice.sites} lattice. Densities "
             f"are per mm^2, read when the gel's influx falls below {spec.read.stall_fraction:g} of its "
             f"peak (later: {spec.read.late_stall_fraction:g}).", "",
             "## Fitted values", "",
             f"Search: {result.search}.{checked_text(result.optimum_checked)} Intervals: where each key's "
             "profile likelihood stays within "
             "Delta chi^2 = 1 (68 %) and 3.84 (95 %) of its minimum (the observations' spread, at the "
             "fit's seeds), widened in quadrature by how far the optimum moves when each condition's "
             "replicates are resampled (the seeds' spread: 16-84 % and 2.5-97.5 % of 200 bootstrap "
             "optima); '>' or '<' marks an end that reaches the bound (the data do not bound the key "
             "on that side).", "",
             "| key | best | 68 % interval | 95 % interval | 95 %, profile only | constrained by the data | bounds |",
             "|---|---:|---|---|---|---|---|"]
    unconstrained = []
    for key, value in result.fit.items():
        lo, hi = result.bounds[key]
        ivs = result.intervals.get(key)
        said = {"yes": "yes", "one side": "on one side only", "no": "**no**"}.get(result.constrained.get(key),
                                                                                 "not computed")
        if said == "**no**":
            unconstrained.append(f"`{key}`: anything in {ivs['68'].low:.4g} - {ivs['68'].high:.4g} is equally "
                                 "good (Delta chi^2 < 1)")
        own = result.profile_intervals.get(key)
        lines.append(f"| `{key}` | {value:.4g} | {interval_text(ivs['68']) if ivs else '-'} | "
                     f"{interval_text(ivs['95']) if ivs else '-'} | {interval_text(own['95']) if own else '-'} "
                     f"| {said} | [{lo:g}, {hi:g}] |")
    if result.correlation is not None:
        keys, corr = list(result.fit), result.correlation
        pairs = [f"`{keys[i]}` ~ `{keys[j]}`: {corr[i, j]:+.2f}" for i in range(len(keys)) for j in range(i + 1, len(keys))]
        lines += ["", "Correlation (of the log values, likelihood-weighted over the evaluations): "
                  + "; ".join(pairs) + "."]
    full = spec.full_density_per_mm2
    measured = [o["density_per_mm2"] for o in result.observations if o["density_per_mm2"] is not None]
    if measured and min(measured) >= 0.95 * full:
        lines += ["", f"**Every measured density is at the cap** (every defect inflated, {full:.3g} /mm^2): "
                  "they say only that all defects blister, so they bound the keys from one side at most, "
                  "and the intervals are not to be trusted beyond that."]
    if unconstrained:
        lines += ["", "Not constrained: " + "; ".join(unconstrained) + ". The best value of such a key "
                  "is one of many equally good ones: predictions carry the whole range (`blister ensemble "
                  "--calibration`)."]
    lines += ["", f"Objective (chi^2) {result.objective:.4g}; worst yes/no margin (log gamma_L, > 0: the "
              f"statement holds by the criterion) {result.worst_margin:.3f}.", "",
              "## Each observation beside the model", "",
              "The model's density is the best fit's mean over its seeded replicates (mean +- their "
              "standard deviation); a prediction with `--calibration` reports the median of the "
              "calibration's parameter sets instead.", "",
              "| rho/rho0 | T [K] | observed | model: density [1/mm^2] | later read | replicates with blisters | "
              "margin log gamma_L | term | met |", "|---:|---:|---|---:|---:|---:|---:|---:|---|"]
    unmet = []
    for o, term, met in zip(result.observations, result.terms[:len(result.observations)], result.met):
        dens, late, margin = result.values[result.conditions.index((o["rho_rel"], o["T_K"]))]
        seen = observed_text(o)
        if not met:
            unmet.append(f"{o['rho_rel']:g} rho0, {o['T_K']:g} K ({seen})")
        sd = dens.std(ddof=1) if len(dens) > 1 else 0.0
        lines.append(f"| {o['rho_rel']:g} | {o['T_K']:g} | {seen} | {dens.mean():.4g} +- {sd:.2g} | "
                     f"{late.mean():.4g} | {int(np.sum(dens > 0))} of {len(dens)} | "
                     f"{'-' if np.all(np.isnan(margin)) else format(np.median(margin), '.3f')} | "
                     f"{term:.3g} | {'yes' if met else '**no**'} |")
    lines += ["", MET_RULE, ""]
    checks = result.trend_checks()
    if checks:
        lines += ["## Trends", "", "| trend | met | term | model densities |", "|---|---|---:|---|"]
        for check, term in zip(checks, result.terms[len(result.observations):]):
            lines.append(f"| {check.statement} | {'yes' if check.met else '**no**'} | {term:.3g} | {group_text(check)} |")
            if not check.met:
                unmet.append(check.statement)
        lines.append("")
    lines += ["## Not met", ""] + ([f"- {u}" for u in unmet] if unmet else ["- none"]) + [""]
    return "\n".join(lines)
