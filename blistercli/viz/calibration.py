"""A calibration's figures: each fitted key's profile likelihood with its intervals, and
each observation beside the model at the fitted values."""
import numpy as np

from blistercli.viz import common


CONSTRAINED = {"yes": "the data bound it on both sides", "one side": "the data bound it on one side only",
               "no": "the data do not bound it"}


def profile_figure(profiles, fitted, path, title="calibration", style=None, units=None):
    """One panel per key: Delta chi^2 of its profile against its value (log axis), the
    68 % and 95 % levels, the intervals shaded and the best value marked. The profile's
    points are drawn as computed, joined by the interpolation the intervals read
    (``units``: {key: unit} for the axis labels)."""
    plt = common.plt()
    keys = list(profiles)
    units = units or {}
    fig, axes = plt.subplots(1, len(keys), figsize=(4.8 * len(keys), 4.0), squeeze=False, layout="constrained")
    for ax, key in zip(axes[0], keys):
        prof = profiles[key]                       # a store.calibration.ProfileCurve
        x, d_chi2, intervals, constrained = prof.values, prof.d_chi2, prof.intervals, prof.constrained
        order = np.argsort(x)
        ax.plot(*_interpolant(x[order], d_chi2[order]), "-", color="0.5", lw=0.8,
                label="as the intervals interpolate")
        ax.plot(x[order], d_chi2[order], "o", color="k", ms=3.5, label="profile points computed")
        for level, value, shade in (("68", 1.0, 0.25), ("95", 3.84, 0.12)):
            ax.axhline(value, color="tab:blue", lw=0.8, ls="--")
            lo, hi = intervals[level]
            ax.axvspan(lo, hi, color="tab:blue", alpha=shade, lw=0, label=f"{level} % interval")
        ax.axvline(fitted[key], color="tab:red", lw=1, label=f"best {fitted[key]:.4g}")
        if x.max() > 10 * x.min():                 # a log axis only across decades (its labels
            ax.set_xscale("log")                   # crowd over a narrow range)
        ax.set_ylim(0, max(8.0, 1.1 * min(float(np.max(d_chi2)), 30.0)))
        unit = units.get(key) or "-"
        ax.set_xlabel(f"{key} [{'-' if unit == '1' else unit}]")
        ax.set_ylabel(r"$\Delta\chi^2$ of the profile [-]")
        ax.set_title(f"{key}: {CONSTRAINED.get(constrained, 'not computed')}", fontsize=9)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.18), ncol=2, frameon=False)
    fig.suptitle(f"{title}: profile likelihoods (levels 1 and 3.84: 68 % and 95 %)", fontsize=10)
    return common.save(fig, path, style)


def _interpolant(x, d_chi2, per_segment=24):
    """The profile between its points as the intervals read it (calibration.uncertainty.
    interval): linear in sqrt(Delta chi^2) against log x."""
    root = np.sqrt(np.maximum(d_chi2, 0.0))
    t = np.linspace(0.0, 1.0, per_segment)[:-1]
    log_x = np.log(x)
    xs = np.concatenate([np.exp(a + t * (b - a)) for a, b in zip(log_x, log_x[1:])] + [x[-1:]])
    ys = np.concatenate([(a + t * (b - a)) ** 2 for a, b in zip(root, root[1:])] + [d_chi2[-1:]])
    return xs, ys


MANY = 8                # measurements at one condition beyond which the figure draws their spread


def observations_figure(observations, conditions, model_density, path, title="calibration", style=None,
                        replicates=None):
    """The observations at each condition (densities with their std, yes/no statements)
    beside the model's density there, at the fitted values: its seed mean and, with
    ``replicates`` ([conditions, replicates] densities), their 16-84 % and how many of
    them blister. Observations are grouped by condition, so the figure's size and cost
    follow the conditions, not the observations."""
    plt = common.plt()
    where = {}
    for o in observations:
        where.setdefault((o["rho_rel"], o["T_K"]), []).append(o)
    shown = list(where)
    fig, ax = plt.subplots(figsize=(min(14.0, max(5.5, 0.55 * len(shown) + 2.5)), 4.6), layout="constrained")
    x = np.arange(len(shown))
    at = [conditions.index(c) for c in shown]
    mean = np.array([model_density[i] for i in at], float)
    if replicates is not None:
        reps = np.asarray(replicates, float)[at]
        lo, hi = np.quantile(reps, 0.16, axis=1), np.quantile(reps, 0.84, axis=1)
        ax.errorbar(x, mean, yerr=[np.maximum(mean - lo, 0), np.maximum(hi - mean, 0)], fmt="o", color="tab:blue",
                    capsize=3, zorder=3, label="model at the fitted values: seed mean, 16-84 % of replicates")
        for i, r in enumerate(reps):
            ax.annotate(f"{int(np.sum(r > 0))}/{len(r)}", (i - 0.12, hi[i]), xytext=(0, 3),
                        textcoords="offset points", ha="center", fontsize=6, color="tab:blue")
    else:
        ax.plot(x, mean, "o", color="tab:blue", zorder=3, label="model, fitted values (seed mean)")
    few, many = [], []                      # many measurements at one condition: their spread
    for i, c in enumerate(shown):
        d = [o for o in where[c] if o.get("density_per_mm2") is not None]
        (few if len(d) <= MANY else many).append((i, d))
    points = [(i + 0.15 + (0.25 * ((k + 0.5) / len(d) - 0.5) if len(d) > 1 else 0.0), o)
              for i, d in few for k, o in enumerate(d)]
    if points:
        ax.errorbar([x_ for x_, _ in points], [o["density_per_mm2"] for _, o in points],
                    yerr=[o.get("std_per_mm2") or 0.0 for _, o in points], fmt="D", color="k", capsize=3,
                    label="measured density (+- std)")
    if many:
        q = np.array([np.quantile([o["density_per_mm2"] for o in d], [0.16, 0.5, 0.84]) for _, d in many])
        ax.errorbar([i + 0.15 for i, _ in many], q[:, 1], yerr=[q[:, 1] - q[:, 0], q[:, 2] - q[:, 1]], fmt="s",
                    color="0.3", capsize=4, label=f"more than {MANY} measured: median, 16-84 %")
        for (i, d), top in zip(many, q[:, 2]):
            ax.annotate(f"{len(d)}", (i + 0.15, top), xytext=(0, 3), textcoords="offset points", ha="center",
                        fontsize=7)
    for blisters, marker in ((True, "^"), (False, "x")):
        at_ = sorted({i for i, c in enumerate(shown) for o in where[c] if o.get("blisters") is blisters})
        if at_:
            ax.plot(np.array(at_) + 0.15, np.zeros(len(at_)), marker, color="k", ms=9, mew=2, clip_on=False,
                    zorder=4, label=f"statement: {'blisters' if blisters else 'none'} (at n = 0)")
    ax.set_xticks(x, [f"{r:g} {common.RHO0}\n{t:g} K" for r, t in shown], fontsize=7)
    ax.set_xlim(-0.6, len(shown) - 0.4)
    ax.set_xlabel(r"condition: crosslink density $\rho/\rho_0$ [-] and temperature $T$ [K]", fontsize=8)
    ax.set_ylabel(common.DENSITY_AXIS)
    top = max([float(np.nanmax(mean))] + [o["density_per_mm2"] + (o.get("std_per_mm2") or 0.0)
                                          for o in observations if o.get("density_per_mm2") is not None]
              + ([float(np.nanmax(hi))] if replicates is not None else []))
    # room below zero, so the statements' markers at n = 0 are whole
    ax.set_ylim(-0.06 * (top or 1.0), 1.15 * (top or 1.0))
    counts = "; blue n/m: replicates that blister" if replicates is not None else ""
    ax.set_title(f"{title}: observations beside the model{counts}", fontsize=10)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, frameon=False)
    return common.save(fig, path, style)
