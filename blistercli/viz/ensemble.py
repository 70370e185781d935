"""Ensemble figures, from a run's results (store.ensemble.EnsembleResults): the density
against alpha (Fig. 8c-d), against rho and T (Fig. 9a) and the simulated surfaces
(Fig. 9b).

Every figure says what run it shows (``description``: the lattice, the replicates, the
skin law), draws the ceiling (every defect inflated, 1/l^2), and shows the spread of
the replicates as their 16-84 % quantiles, which respect n >= 0 (a prediction with the
calibration's uncertainty: its own 16-84 % band). ``observations`` (measured densities
and yes/no statements) are drawn over the model."""
import numpy as np

from blistercli.viz import common


def _wrap_at_commas(text, width):
    """``text`` on lines of at most ``width`` characters, broken only after its commas."""
    lines = [""]
    for part in text.split(", "):
        candidate = f"{lines[-1]}, {part}" if lines[-1] else part
        if len(candidate) > width and lines[-1]:
            lines[-1] += ","
            lines.append(part)
        else:
            lines[-1] = candidate
    return "\n".join(lines)


def _band(c):
    """(n, lower, upper) of a case: the prediction's median and 16-84 % band when it has
    one, else the seed mean and the replicates' 16-84 % quantiles."""
    s = c.summary
    if s.get("prediction_q50_per_mm2") is not None:
        return s["prediction_q50_per_mm2"], s["prediction_q16_per_mm2"], s["prediction_q84_per_mm2"]
    lo, hi = s.get("density_q16_per_mm2"), s.get("density_q84_per_mm2")
    n = c.density
    return n, (n if lo is None else min(lo, n)), (n if hi is None else max(hi, n))


def ensemble_figures(results, out_stem, surface_cases=None, predictions=None, observations=(),
                     description="", titles=None, names=None, specimen_m=None, style=None):
    """Standard figures of an ensemble run: n against alpha, n(V*), n against rho and T
    and the surfaces, as ``{out_stem}-alpha.png``, ``-history``, ``-rho-T``, ``-surface``
    (``titles`` and ``names``: {figure: title or file name} to use instead, as ``blister
    paper`` gives the paper's figure numbers).

    ``predictions`` ({T: (rho_rel, n)}, e.g. eq. 11) are drawn dashed; ``observations``
    are dicts with rho_rel, T_K and either density_per_mm2 (with std_per_mm2) or
    blisters (bool); ``specimen_m`` (diameter, length) [m] draws the patch on the
    specimen's unrolled surface, to scale."""
    plt = common.plt()
    titles = titles or {}
    names = dict({k: k for k in ("alpha", "history", "rho-T", "surface")}, **(names or {}))
    cases, area = results.cases, results.area_mm2
    cap = 1.0 / (results.spacing_m * 1e3) ** 2
    # a description wider than a 6-7 in figure at 9 pt goes on two lines, not off the canvas
    sub = "\n" + _wrap_at_commas(description, 90) if description else ""
    paths = []

    alpha = sorted((c for c in cases if c.kind == "alpha"), key=lambda c: c.alpha)
    if alpha:
        fig, ax = plt.subplots(figsize=(6.4, 4.8), layout="constrained")
        a = np.array([c.alpha for c in alpha])
        n, lo, hi = np.array([_band(c) for c in alpha]).T
        ax.errorbar(a, n, yerr=[n - lo, hi - n], fmt="o-", capsize=3, label="blister density n (bars: 16-84 %)")
        _ceiling(ax, cap)
        ax.set_xlabel(r"$\alpha = q_G l/(\kappa P_c)$ [-]")
        ax.set_ylabel(common.DENSITY_AXIS)
        ax.set_ylim(bottom=0)
        ax2 = ax.twinx()
        ax2.plot(a, [c.summary["mean_volume_mm3"] or np.nan for c in alpha], "s--", color="tab:orange",
                 label="mean inflated volume (right axis)")
        ax2.set_ylabel(r"mean inflated volume [mm$^3$]")
        ax2.set_yscale("log")
        ax.set_title(titles.get("alpha", "Blister density and mean volume against alpha") + sub, fontsize=9)
        fig.legend(loc="outside lower center", fontsize=7, ncol=2, frameon=False)
        paths.append(common.save(fig, f"{out_stem}-{names['alpha']}", style))
        fig, ax = plt.subplots(figsize=(6.4, 4.8), layout="constrained")
        for c in alpha[:: max(1, len(alpha) // 4)]:
            h = c.replicates[0].history
            ax.plot(h.V_star, h.n_inflated / area, label=rf"$\alpha$ = {c.alpha:g}")
        _ceiling(ax, cap)
        ax.set_xlabel(r"$V^*$, the fraction of the gel's water injected [-]")
        ax.set_ylabel(common.DENSITY_AXIS)
        ax.set_title(titles.get("history", "Blister density during inflation (first replicate)") + sub, fontsize=9)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=3, frameon=False)
        paths.append(common.save(fig, f"{out_stem}-{names['history']}", style))
    rhot = [c for c in cases if c.kind == "rho-T"]
    if rhot:
        paths.append(_density_figure(plt, rhot, cap, predictions, observations,
                                     titles.get("rho-T", "Blister density against crosslink density") + sub,
                                     f"{out_stem}-{names['rho-T']}", style,
                                     read_at=(results.config.get("read") or {}).get("at", "end")))
        chosen = surface_cases or [c.label for c in rhot]
        paths.append(surface_figure([c for c in rhot if c.label in chosen], results.sites, results.spacing_m,
                                    f"{out_stem}-{names['surface']}", order=chosen,
                                    title=titles.get("surface", "Simulated surfaces") + sub,
                                    specimen_m=specimen_m, style=style))
    return paths


def _ceiling(ax, cap):
    ax.axhline(cap, color="0.4", ls=":", lw=1, label=f"every defect inflated ($1/l^2$ = {cap:.3g} {common.PER_MM2})")


# a series is joined by lines only between neighbouring cases at most this many times the
# series' smallest rho step apart, and only with this many cases: a wider gap (across the
# transition) has nothing computed in it
DENSE_STEP, DENSE_CASES = 2.0, 4


def _dense_segments(rho):
    """Index pairs (i, i + 1) of a sorted series close enough to be joined by a line."""
    rho = np.asarray(rho, float)
    if len(rho) < DENSE_CASES:
        return []
    steps = np.diff(rho)
    return [(i, i + 1) for i, d in enumerate(steps) if d <= DENSE_STEP * steps.min()]


def _density_figure(plt, rhot, cap, predictions, observations, title, path, style, read_at="end"):
    """n against rho at each T: the count at ``read_at`` with its replicates' 16-84 %
    band, the count at the other read point as an open mark, eq. 11 dashed, the
    observations on the curves' colour scale of temperature."""
    from matplotlib.colors import Normalize
    fig, ax = plt.subplots(figsize=(7.0, 5.8), layout="constrained")
    curve_temps = sorted({c.T_K for c in rhot})
    temps = sorted(set(curve_temps) | {o["T_K"] for o in observations})
    # one colour scale of temperature for curves and observations: a measurement at 318 K
    # sits in colour between the 315 and 325 K curves
    scale = Normalize(min(temps), max(temps)) if len(temps) > 1 else Normalize(temps[0] - 1, temps[0] + 1)
    # plasma from its dark blue to its orange: no pale middle that vanishes on white
    colour = {T: plt.cm.plasma(0.85 * scale(T)) for T in temps}
    span = max(c.rho_rel for c in rhot) - min(c.rho_rel for c in rhot) or 1.0
    shift = {T: 0.012 * span * (i - (len(temps) - 1) / 2) for i, T in enumerate(temps)}
    other = "stall" if read_at == "end" else "late"
    other_words = "at the stall" if read_at == "end" else "at the end state"
    for T in curve_temps:
        cs = sorted((c for c in rhot if c.T_K == T), key=lambda c: c.rho_rel)
        rho = np.array([c.rho_rel for c in cs])
        n, lo, hi = np.array([_band(c) for c in cs]).T
        col = colour[T]
        ax.errorbar(rho, n, yerr=[n - lo, hi - n], fmt="o", capsize=3, color=col, label=f"T = {T:g} K, model")
        for i, j in _dense_segments(rho):
            ax.plot(rho[[i, j]], n[[i, j]], "-", color=col, lw=1)
        later = np.array([c.summary.get(f"density_{other}_mean_per_mm2") for c in cs], dtype=float)
        if np.any(np.isfinite(later) & (np.abs(later - n) > 1e-12)):
            ax.plot(rho, later, "o", mfc="none", mec=col, ms=7, mew=1,
                    label=f"T = {T:g} K, the count read {other_words}")
        if predictions and T in predictions:
            ax.plot(*predictions[T], "--", color=col, lw=1, label=f"T = {T:g} K, eq. 11 (scaling estimate)")
    _ceiling(ax, cap)
    said = set()
    for o in observations:
        T = o["T_K"]
        col = colour[T]
        own = "" if T in curve_temps else f" at {T:g} K"        # no curve of its temperature
        if o.get("density_per_mm2") is not None:
            label = f"measured density{own}"
            ax.errorbar(o["rho_rel"], o["density_per_mm2"], yerr=o.get("std_per_mm2") or 0.0, fmt="D",
                        color=col, mec="k", capsize=3, ms=6, zorder=5, label=None if label in said else label)
        else:
            label = f"experiment: {'blisters' if o['blisters'] else 'none'} (at n = 0){own}"
            ax.plot(o["rho_rel"] + shift[T], 0.0, "^" if o["blisters"] else "x", color=col, ms=8, mew=2,
                    clip_on=False, zorder=5, label=None if label in said else label)
        said.add(label)
    ax.set_xlabel(common.RHO_AXIS)
    ax.set_ylabel(common.DENSITY_AXIS)
    ax.set_ylim(bottom=-0.02 * cap, top=1.08 * cap)
    joined = "lines join neighbouring cases only where they are dense"
    ax.set_title(title + f"\n(bars: 16-84 % of the replicates; {joined})", fontsize=9)
    ax.legend(fontsize=6.5, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2, frameon=False)
    return common.save(fig, path, style)


def cap_height(volume, a):
    """Height h [m] of a spherical cap of volume ``volume`` [m^3] over a circle of radius
    ``a`` [m]: the real root of pi h (3 a^2 + h^2)/6 = V (vectorised)."""
    V, a = np.maximum(np.asarray(volume, float), 0.0), np.asarray(a, float)
    q = 3.0 * V / np.pi
    d = np.sqrt(q * q + a**6)                       # Cardano: h^3 + 3 a^2 h - 6 V/pi = 0
    return np.cbrt(q + d) + np.cbrt(q - d)


def _specimen_panel(ax, specimen_m, patch_mm):
    """The specimen's side surface unrolled (circumference x length), to scale, with one
    patch drawn on it: where the simulated surfaces sit."""
    from matplotlib.patches import Rectangle
    d, L = (x * 1e3 for x in specimen_m)
    width = np.pi * d
    ax.set_axis_on()
    ax.add_patch(Rectangle((0, 0), width, L, fc="0.93", ec="k", lw=0.8))
    ax.add_patch(Rectangle((0, 0), min(patch_mm, width), min(patch_mm, L), fc="tab:blue", alpha=0.5, ec="tab:blue"))
    ax.set_xlim(-0.05 * width, 1.05 * width)
    ax.set_ylim(-0.05 * L, 1.05 * L)
    ax.set_aspect("equal")
    ax.tick_params(labelsize=6)
    ax.set_xlabel("around [mm]", fontsize=7)
    ax.set_ylabel("along [mm]", fontsize=7)
    ax.set_title(f"the specimen, {d:g} x {L:g} mm,\nunrolled; blue: one {patch_mm:.3g} mm patch"
                 + (" (clipped)" if patch_mm > min(width, L) else ""), fontsize=7)


def _patch_beyond_specimen(patch_mm, specimen_m):
    """A sentence when the simulated patch is larger than the specimen's side surface."""
    if not (specimen_m and specimen_m[0]):
        return ""
    surface = np.pi * specimen_m[0] * 1e3 * specimen_m[1] * 1e3
    share = patch_mm**2 / surface
    if share <= 1.0 and patch_mm <= min(np.pi * specimen_m[0] * 1e3, specimen_m[1] * 1e3):
        return ""
    return (f"the {patch_mm:.3g} x {patch_mm:.3g} mm patch is {share:.2g} x the specimen's side surface: "
            "a periodic sample of its statistics, not its picture")


def surface_figure(cases, n_side, spacing_m, path, order=None, title="Simulated surfaces", specimen_m=None,
                   style=None):
    """One replicate's surface per case, seen from above: the periodic patch of N x N
    defects at the true spacing [mm], each blister a dome over its neck (its real radius),
    coloured by its height, every defect outlined; one colour bar for all panels."""
    plt = common.plt()
    from matplotlib.collections import EllipseCollection
    from matplotlib.colors import Normalize
    if order:
        by_label = {c.label: c for c in cases}
        cases = [by_label[k] for k in order if k in by_label]
    l_mm = spacing_m * 1e3
    ij = np.indices((n_side, n_side)).reshape(2, -1).T
    centres = (ij + 0.5) * l_mm
    first = [c.replicates[0] for c in cases]
    heights = []
    for r in first:
        neck = r.neck_radius_m if r.neck_radius_m is not None else r.defect_radius_m
        heights.append(np.where(r.inflated > 0, cap_height(r.volume_m3, neck), 0.0) * 1e3)
    norm = Normalize(0.0, max([float(np.max(h)) for h in heights] + [1e-6]))
    panels = len(cases) + (1 if specimen_m and specimen_m[0] else 0)
    rows = int(np.ceil(panels / 4)) or 1
    cols = int(np.ceil(panels / rows)) or 1
    # constrained layout keeps the colour bar beside the panels and the titles inside
    fig, axes = plt.subplots(rows, cols, figsize=(2.9 * cols + 1.0, 3.2 * rows + 0.7), squeeze=False,
                             layout="constrained")
    patch_mm = n_side * l_mm
    larger = _patch_beyond_specimen(patch_mm, specimen_m)
    heading = (f"{title}\n(first replicate of each case, seen from above: each blister a dome over its "
               "neck, to scale; grey: every defect)" + (f"\n{larger}" if larger else ""))
    for ax in axes.flat[panels:]:
        fig.delaxes(ax)
    if panels > len(cases):
        _specimen_panel(axes.flat[len(cases)], specimen_m, patch_mm)
    for ax, c, r, h in zip(axes.flat, cases, first, heights):
        neck = (r.neck_radius_m if r.neck_radius_m is not None else r.defect_radius_m) * 1e3
        ax.add_collection(EllipseCollection(2 * r.defect_radius_m * 1e3, 2 * r.defect_radius_m * 1e3, 0.0,
                                            units="xy", offsets=centres, offset_transform=ax.transData,
                                            facecolors="none", edgecolors="0.75", linewidths=0.4))
        up = r.inflated > 0
        if np.any(up):
            ax.add_collection(EllipseCollection(2 * neck[up], 2 * neck[up], 0.0, units="xy", offsets=centres[up],
                                                offset_transform=ax.transData, array=h[up], cmap="viridis",
                                                norm=norm, edgecolors="k", linewidths=0.3))
        ax.set_xlim(0, n_side * l_mm)
        ax.set_ylim(0, n_side * l_mm)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=6)
        # the replicate drawn, beside the case's number as the density figure gives it
        shown = float(np.sum(r.inflated > 0)) / (n_side * l_mm) ** 2
        n, _, _ = _band(c)
        which = "prediction median" if c.summary.get("prediction_q50_per_mm2") is not None else "mean"
        ax.set_title(f"{c.rho_rel:g} {common.RHO0}, {c.T_K:g} K\nthis replicate: n = {shown:.3g} {common.PER_MM2}\n"
                     f"case {which}: {n:.3g} {common.PER_MM2}", fontsize=7)
        ax.set_xlabel("x [mm]", fontsize=7, labelpad=1)
        ax.set_ylabel("y [mm]", fontsize=7, labelpad=1)
    sm = plt.cm.ScalarMappable(norm=norm, cmap="viridis")
    fig.colorbar(sm, ax=[ax for ax in axes.flat[:len(cases)]], label="blister height [mm]", shrink=0.9)
    fig.suptitle(heading, fontsize=9)
    return common.save(fig, path, style)
