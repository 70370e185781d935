"""A calibration's figures: each fitted key's profile likelihood with its intervals, and
each observation beside the model at the fitted values."""
import numpy as np

from blistercli.viz import common


def profile_figure(profiles, fitted, path, title="calibration", style=None):
    """One panel per key: Delta chi^2 of its profile against its value (log axis), the
    68 % and 95 % levels, the intervals shaded and the best value marked."""
    plt = common.plt()
    keys = list(profiles)
    fig, axes = plt.subplots(1, len(keys), figsize=(4.6 * len(keys), 3.8), squeeze=False)
    for ax, key in zip(axes[0], keys):
        x, d_chi2, intervals, constrained = profiles[key]
        order = np.argsort(x)
        ax.plot(*_interpolant(x[order], d_chi2[order]), "-", color="k", lw=1)
        ax.plot(x[order], d_chi2[order], "o", color="k", ms=3)
        for level, value, shade in (("68", 1.0, 0.25), ("95", 3.84, 0.12)):
            ax.axhline(value, color="tab:blue", lw=0.8, ls="--")
            lo, hi = intervals[level]
            ax.axvspan(lo, hi, color="tab:blue", alpha=shade, lw=0, label=f"{level} % interval")
        ax.axvline(fitted[key], color="tab:red", lw=1, label=f"best {fitted[key]:.4g}")
        if x.max() > 10 * x.min():                 # a log axis only across decades (its labels
            ax.set_xscale("log")                   # crowd over a narrow range)
        ax.set_ylim(0, max(8.0, 1.1 * min(float(np.max(d_chi2)), 30.0)))
        ax.set_xlabel(key)
        ax.set_ylabel("Delta chi^2 (profile)")
        ax.set_title(f"{key}: constrained {constrained}", fontsize=9)
        ax.legend(fontsize=7)
    fig.suptitle(f"{title}: profile likelihoods (levels 1 and 3.84: 68 % and 95 %)", fontsize=10)
    fig.tight_layout()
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


def observations_figure(observations, conditions, model_density, path, title="calibration", style=None):
    """The observations at each condition (densities with their std, yes/no statements)
    beside the model's density there, at the fitted values. Observations are grouped by
    condition, so the figure's size and cost follow the conditions, not the observations."""
    plt = common.plt()
    where = {}
    for o in observations:
        where.setdefault((o["rho_rel"], o["T_K"]), []).append(o)
    shown = list(where)
    fig, ax = plt.subplots(figsize=(min(14.0, max(5.0, 0.55 * len(shown) + 2.0)), 4.0))
    x = np.arange(len(shown))
    ax.plot(x, [model_density[conditions.index(c)] for c in shown], "o", color="tab:blue", zorder=3,
            label="model, fitted values (seed mean)")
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
        at = sorted({i for i, c in enumerate(shown) for o in where[c] if o.get("blisters") is blisters})
        if at:
            ax.plot(at, np.zeros(len(at)), marker, color="k", ms=9, mew=2, clip_on=False,
                    label=f"statement: {'blisters' if blisters else 'none'}")
    ax.set_xticks(x, [f"{r:g} rho0\n{t:g} K" for r, t in shown], fontsize=7)
    ax.set_xlim(-0.6, len(shown) - 0.4)
    ax.set_ylabel("n [1/mm^2]")
    ax.set_ylim(bottom=0)
    ax.set_title(f"{title}: observations beside the model", fontsize=10)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return common.save(fig, path, style)
