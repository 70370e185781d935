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
        fig, ax = plt.subplots(figsize=(6.4, 4.4))
        a = np.array([c.alpha for c in alpha])
        n, lo, hi = np.array([_band(c) for c in alpha]).T
        ax.errorbar(a, n, yerr=[n - lo, hi - n], fmt="o-", capsize=3, label="blister density n (bars: 16-84 %)")
        _ceiling(ax, cap)
        ax.set_xlabel("alpha = q_G l / (kappa P_c) [-]")
        ax.set_ylabel("n [1/mm^2]")
        ax.set_ylim(bottom=0)
        ax2 = ax.twinx()
        ax2.plot(a, [c.summary["mean_volume_mm3"] or np.nan for c in alpha], "s--", color="tab:orange",
                 label="mean inflated volume")
        ax2.set_ylabel("mean inflated volume [mm^3]")
        ax2.set_yscale("log")
        ax.set_title(titles.get("alpha", "Blister density and mean volume against alpha") + sub, fontsize=9)
        fig.legend(loc="lower right", fontsize=7)
        fig.tight_layout()
        paths.append(common.save(fig, f"{out_stem}-{names['alpha']}", style))
        fig, ax = plt.subplots(figsize=(6.4, 4.4))
        for c in alpha[:: max(1, len(alpha) // 4)]:
            h = c.replicates[0].history
            ax.plot(h.V_star, h.n_inflated / area, label=f"alpha = {c.alpha:g}")
        _ceiling(ax, cap)
        ax.set_xlabel("V* (the fraction of the gel's water injected) [-]")
        ax.set_ylabel("n [1/mm^2]")
        ax.set_title(titles.get("history", "Blister density during inflation (first replicate)") + sub, fontsize=9)
        ax.legend(fontsize=7)
        fig.tight_layout()
        paths.append(common.save(fig, f"{out_stem}-{names['history']}", style))
    rhot = [c for c in cases if c.kind == "rho-T"]
    if rhot:
        paths.append(_density_figure(plt, rhot, cap, predictions, observations,
                                     titles.get("rho-T", "Blister density against crosslink density") + sub,
                                     f"{out_stem}-{names['rho-T']}", style))
        chosen = surface_cases or [c.label for c in rhot]
        paths.append(surface_figure([c for c in rhot if c.label in chosen], results.sites, results.spacing_m,
                                    f"{out_stem}-{names['surface']}", order=chosen,
                                    title=titles.get("surface", "Simulated surfaces") + sub,
                                    specimen_m=specimen_m, style=style))
    return paths


def _ceiling(ax, cap):
    ax.axhline(cap, color="0.4", ls=":", lw=1, label=f"every defect inflated (1/l^2 = {cap:.3g} /mm^2)")


def _density_figure(plt, rhot, cap, predictions, observations, title, path, style):
    fig, ax = plt.subplots(figsize=(7.0, 5.6))
    temps = sorted({c.T_K for c in rhot} | {o["T_K"] for o in observations})
    colours = {T: f"C{i}" for i, T in enumerate(temps)}
    # statements at one rho but several T would hide one another at n = 0: spread them
    span = max(c.rho_rel for c in rhot) - min(c.rho_rel for c in rhot) or 1.0
    shift = {T: 0.012 * span * (i - (len(temps) - 1) / 2) for i, T in enumerate(temps)}
    for T in sorted({c.T_K for c in rhot}):
        cs = sorted((c for c in rhot if c.T_K == T), key=lambda c: c.rho_rel)
        rho = [c.rho_rel for c in cs]
        n, lo, hi = np.array([_band(c) for c in cs]).T
        col = colours[T]
        ax.errorbar(rho, n, yerr=[n - lo, hi - n], fmt="o-", capsize=3, color=col, label=f"T = {T:g} K, model")
        ax.fill_between(rho, n, [c.summary["density_late_mean_per_mm2"] for c in cs], color=col, alpha=0.15, lw=0)
        if predictions and T in predictions:
            ax.plot(*predictions[T], "--", color=col, lw=1, label=f"T = {T:g} K, eq. 11 (scaling estimate)")
    _ceiling(ax, cap)
    said = set()
    for o in observations:
        col = colours[o["T_K"]]
        if o.get("density_per_mm2") is not None:
            ax.errorbar(o["rho_rel"], o["density_per_mm2"], yerr=o.get("std_per_mm2") or 0.0, fmt="D",
                        color=col, mec="k", capsize=3, ms=6, zorder=5,
                        label=None if "density" in said else "measured density")
            said.add("density")
        else:
            kind = "blisters" if o["blisters"] else "none"
            ax.plot(o["rho_rel"] + shift[o["T_K"]], 0.0, "^" if o["blisters"] else "x", color=col, ms=8, mew=2,
                    clip_on=False, zorder=5, label=None if kind in said else f"experiment: {kind} (at n = 0)")
            said.add(kind)
    ax.set_xlabel("crosslink density rho / rho0 [-]")
    ax.set_ylabel("n [1/mm^2]")
    ax.set_ylim(bottom=-0.02 * cap, top=1.08 * cap)
    ax.set_title(title + "\n(bars: 16-84 % of the replicates; shaded: to the later read point)", fontsize=9)
    ax.legend(fontsize=6.5, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3, frameon=False)
    fig.tight_layout()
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
    share = patch_mm**2 / (width * L)
    ax.set_title(f"the specimen, {d:g} x {L:g} mm, unrolled; blue: one\n{patch_mm:.3g} mm patch"
                 + (f", {share:.2g} x this surface (drawn clipped)" if patch_mm > min(width, L) else ""), fontsize=7)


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
    cols = min(4, max(len(cases), 1))
    panels = len(cases) + (1 if specimen_m and specimen_m[0] else 0)
    rows = int(np.ceil(panels / cols)) or 1
    fig, axes = plt.subplots(rows, cols, figsize=(3.3 * cols + 0.8, 3.4 * rows), squeeze=False)
    heading = (f"{title}\n(first replicate of each case, seen from above: each blister a dome over its "
               "neck, to scale; grey: every defect)")
    # room above the panels for the heading's lines and the panels' three-line titles [in],
    # made before the colour bar takes its share
    room = 0.17 * (heading.count("\n") + 1) + 0.55
    fig.subplots_adjust(top=1.0 - room / fig.get_size_inches()[1], hspace=0.6)
    for ax in axes.flat[len(cases):]:
        ax.set_axis_off()
    if panels > len(cases):
        _specimen_panel(axes.flat[len(cases)], specimen_m, n_side * l_mm)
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
        ax.set_title(f"{c.rho_rel:g} rho0, {c.T_K:g} K\nthis replicate: n = {shown:.3g} /mm^2\n"
                     f"case {which}: {n:.3g} /mm^2", fontsize=7)
    for ax in axes.flat[:len(cases)]:
        ax.set_xlabel("mm", fontsize=7)
    sm = plt.cm.ScalarMappable(norm=norm, cmap="viridis")
    fig.colorbar(sm, ax=axes.ravel().tolist(), label="blister height [mm]", shrink=0.8)
    fig.suptitle(heading, fontsize=9)
    return common.save(fig, path, style)
