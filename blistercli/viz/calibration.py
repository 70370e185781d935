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


def observations_figure(observations, conditions, model_density, path, title="calibration", style=None):
    """Each observation (a density with its std, or a yes/no statement) beside the model's
    density at its condition, at the fitted values."""
    plt = common.plt()
    fig, ax = plt.subplots(figsize=(max(5.0, 0.55 * len(observations) + 2.0), 4.0))
    x = np.arange(len(observations))
    model = [model_density[conditions.index((o["rho_rel"], o["T_K"]))] for o in observations]
    ax.plot(x, model, "o", color="tab:blue", label="model, fitted values (seed mean)")
    said = set()
    for i, o in enumerate(observations):
        if o.get("density_per_mm2") is not None:
            ax.errorbar(i, o["density_per_mm2"], yerr=o.get("std_per_mm2") or 0.0, fmt="D", color="k",
                        capsize=3, label=None if "d" in said else "measured density (+- std)")
            said.add("d")
        else:
            kind = "blisters" if o["blisters"] else "none"
            ax.plot(i, 0.0, "^" if o["blisters"] else "x", color="k", ms=9, mew=2, clip_on=False,
                    label=None if kind in said else f"statement: {kind}")
            said.add(kind)
    ax.set_xticks(x, [f"{o['rho_rel']:g} rho0\n{o['T_K']:g} K" for o in observations], fontsize=7)
    ax.set_ylabel("n [1/mm^2]")
    ax.set_ylim(bottom=0)
    ax.set_title(f"{title}: each observation beside the model", fontsize=10)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return common.save(fig, path, style)
