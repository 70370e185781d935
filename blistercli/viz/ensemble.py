"""Ensemble figures: Fig. 8c-d (alpha sweeps), Fig. 9a (density against rho and T) and
Fig. 9b (simulated surfaces), from a run's results (store.ensemble.EnsembleResults)."""
import numpy as np

from blistercli.viz import common


def ensemble_figures(results, out_stem, surface_cases=None, predictions=None):
    """Standard figures of an ensemble run (store.ensemble.EnsembleResults): n against
    alpha / rho / T, n(V*), surfaces, as ``{out_stem}-fig8d.png`` etc.

    Fig. 9a draws the density at the read point (markers, bars: seed std), shades the
    band to the later read point, and ``predictions`` ({T: (rho_rel, n)}, e.g. eq. 11)
    as dashed lines."""
    plt = common.plt()
    cases, area = results.cases, results.area_mm2
    paths = []
    alpha = sorted((c for c in cases if c.kind == "alpha"), key=lambda c: c.alpha)
    if alpha:
        fig, ax = plt.subplots(figsize=(6, 4))
        a = np.array([c.alpha for c in alpha])
        ax.errorbar(a, [c.density for c in alpha], yerr=[c.density_std for c in alpha], fmt="o-", capsize=3,
                    label="blister density n")
        ax.set_xlabel("alpha = q_G l / (kappa P_c) [-]")
        ax.set_ylabel("n [1/mm^2] (bars: seed std)")
        ax2 = ax.twinx()
        ax2.plot(a, [c.summary["mean_volume_mm3"] or np.nan for c in alpha], "s--", color="tab:orange", label="mean inflated volume")
        ax2.set_ylabel("mean inflated volume [mm^3]")
        ax2.set_yscale("log")
        ax.set_title("Fig. 8d: density and mean volume against alpha")
        fig.legend(loc="lower right", fontsize=8)
        paths.append(common.save(fig, f"{out_stem}-fig8d.png"))
        fig, ax = plt.subplots(figsize=(6, 4))
        for c in alpha[:: max(1, len(alpha) // 4)]:
            h = c.replicates[0].history
            ax.plot(h.V_star, h.n_inflated / area, label=f"alpha = {c.alpha:g}")
        ax.set_xlabel("V* (the fraction of the gel's water injected) [-]")
        ax.set_ylabel("n [1/mm^2]")
        ax.set_title("Fig. 8c: blister density during inflation (seed 0)")
        ax.legend(fontsize=8)
        paths.append(common.save(fig, f"{out_stem}-fig8c.png"))
    rhot = [c for c in cases if c.kind == "rho-T"]
    if rhot:
        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        for T in sorted({c.T_K for c in rhot}):
            cs = sorted((c for c in rhot if c.T_K == T), key=lambda c: c.rho_rel)
            rho = [c.rho_rel for c in cs]
            bar = ax.errorbar(rho, [c.density for c in cs], yerr=[c.density_std for c in cs], fmt="o-",
                              capsize=3, label=f"T = {T:g} K, lattice")
            ax.fill_between(rho, [c.density for c in cs], [c.summary["density_late_mean_per_mm2"] for c in cs],
                            color=bar[0].get_color(),
                            alpha=0.2, lw=0)
            if predictions and T in predictions:
                ax.plot(*predictions[T], "--", color=bar[0].get_color(), lw=1, label=f"T = {T:g} K, eq. 11")
        ax.set_xlabel("crosslink density rho / rho0 [-]")
        ax.set_ylabel("n [1/mm^2] (bars: seed std)")
        ax.set_title("Fig. 9a: blister density (shaded: to the later read point)", fontsize=10)
        ax.legend(fontsize=7)
        paths.append(common.save(fig, f"{out_stem}-fig9a.png"))
        chosen = surface_cases or [c.label for c in rhot][:6]
        paths.append(surface_figure([c for c in rhot if c.label in chosen], results.sites, f"{out_stem}-fig9b.png",
                                    order=chosen))
    return paths


def _height_map(volumes, inflated, n_side, scale, upsample=8):
    """A smooth surface: one Gaussian bump per inflated site, height and width ~ V^(1/3).

    ``scale`` is common to all panels, so an uninflated surface stays flat.
    """
    size = np.where(inflated > 0, np.cbrt(np.maximum(volumes, 0.0)), 0.0).reshape(n_side, n_side) / scale
    m = n_side * upsample
    x = (np.arange(m) + 0.5) / upsample
    h = np.zeros((m, m))
    for (i, j), s in np.ndenumerate(size):
        if s <= 0:
            continue
        w = 0.12 + 0.3 * s
        dx = (x[:, None] - (i + 0.5) + n_side / 2) % n_side - n_side / 2
        dy = (x[None, :] - (j + 0.5) + n_side / 2) % n_side - n_side / 2
        h = np.maximum(h, s * np.exp(-(dx**2 + dy**2) / (2 * w**2)))
    return h


def surface_figure(cases, n_side, path, order=None):
    """Fig. 9b: one replicate's surface per case, wrapped on a cylinder (2 x 3 panels)."""
    plt = common.plt()
    if order:
        by_label = {c.label: c for c in cases}
        cases = [by_label[k] for k in order if k in by_label]
    first = [c.replicates[0] for c in cases]
    scale = max([np.cbrt(np.max(np.where(r.inflated > 0, r.volume_m3, 0.0))) for r in first] + [1e-30])
    cols = min(3, max(len(cases), 1))
    rows = int(np.ceil(len(cases) / cols)) or 1
    fig = plt.figure(figsize=(4.0 * cols, 4.0 * rows))
    for idx, c in enumerate(cases):
        ax = fig.add_subplot(rows, cols, idx + 1, projection="3d")
        h = _height_map(c.replicates[0].volume_m3, c.replicates[0].inflated, n_side, scale)
        theta = np.linspace(0, 2 * np.pi, h.shape[0])
        z = np.linspace(0, 2.5, h.shape[1])
        TH, Z = np.meshgrid(theta, z, indexing="ij")
        r = 1.0 + 0.3 * h
        stride = max(1, h.shape[0] // 128)         # at most ~128 x 128 facets a panel: 3D rendering is slow
        ax.plot_surface(r * np.cos(TH), r * np.sin(TH), Z, facecolors=plt.cm.viridis(np.clip(h, 0, 1)),
                        rstride=stride, cstride=stride, linewidth=0, antialiased=False, shade=False)
        ax.set_box_aspect((1, 1, 1.2))
        ax.set_axis_off()
        ax.set_title(f"{chr(65 + idx)}: rho = {c.rho_rel:.2f} rho0, {c.T_K:.0f} K, "
                     f"n = {c.density:.2f}/mm^2", fontsize=9)
    fig.suptitle("Fig. 9b: simulated surfaces (one replicate each; bumps: inflated blisters), "
                 "wrapped on a cylinder")
    fig.tight_layout()
    return common.save(fig, path)
