"""Standard figures (matplotlib, the optional extra ``plot``): the paper's figures
from the library's outputs and functions."""
from pathlib import Path

import numpy as np

from blistercli.constants import RHO0


def _plt():
    try:
        import matplotlib
    except ImportError:
        from blistercli.errors import InputError
        raise InputError("--plot", "matplotlib is not installed",
                         "pip install 'blistercli[plot]'") from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def phase_figures(h5_path):
    """Fig. 5a (forcing and resisting pressure), Fig. 6a (beta map), Figs. 6b-c (V_eq) of a
    phase-diagram file, beside it."""
    import h5py

    from blistercli.config import sections as parameters
    from blistercli.workflows import phasediagram
    from blistercli.physics import master
    from blistercli.physics import single_blister as sb
    plt = _plt()
    h5_path = Path(h5_path)
    model = parameters.blister_model(phasediagram.read_config(h5_path))
    curve = master.load_or_build()
    stem = h5_path.with_suffix("")
    with h5py.File(h5_path) as f:
        rho_rel, T_K = f["grid/rho_rel"][()], f["grid/T_K"][()]
        b, V_eq, gamma = f["grid/beta"][()], f["grid/V_eq_star"][()], f["grid/gamma"][()]
        bT = f["boundary/T_K"][()]
        b_lattice = f["boundary/rho_rel_lattice"][()] if "rho_rel_lattice" in f["boundary"] else None

    def save(fig, name):
        _save(plt, fig, Path(f"{stem}-{name}.png"))

    fig, ax = plt.subplots(figsize=(6, 4))
    vs = np.linspace(1e-4, 0.999, 2000)
    J_s = float(sb.swelling_reference(model, RHO0)[0])
    vs = vs[vs < 1 - 1 / J_s]
    for T, c in ((310.0, "tab:blue"), (320.0, "tab:red")):
        ax.plot(vs, sb.forcing_pressure(model, vs, RHO0, T, J_s) / 1e3, c, label=f"forcing P_g, {T:g} K")
        ax.plot(vs, sb.resisting_pressure(model, curve, vs * model.gel_volume_m3, RHO0, T) / 1e3,
                c, ls="--", label=f"resisting P, {T:g} K")
        for v, stable in sb.equilibria(model, curve, RHO0, T):
            ax.plot(v, sb.forcing_pressure(model, v, RHO0, T, J_s) / 1e3, "o" if stable else "x", color=c)
    top = 3 * float(np.nanmax(sb.critical_point(model, curve, RHO0, 320.0)[1])) / 1e3
    ax.set_ylim(-0.2 * top, top)
    ax.set_xlabel("reduced volume V* = V/V_g [-]")
    ax.set_ylabel("pressure [kPa]")
    ax.set_title("Fig. 5a: forcing and resisting pressure (rho = rho0; o stable, x unstable)")
    ax.legend(fontsize=7)
    save(fig, "fig5a")

    fig, ax = plt.subplots(figsize=(6, 4))
    from matplotlib.lines import Line2D
    m = ax.pcolormesh(T_K, rho_rel, np.clip(b, 0, 3), shading="auto", cmap="RdBu_r", vmin=0, vmax=2)
    ax.contour(T_K, rho_rel, b, levels=[1.0], colors="k")
    with np.errstate(invalid="ignore"):
        ax.contour(T_K, rho_rel, np.where(np.isfinite(gamma), gamma, 0.0), levels=[1.0], colors="k",
                   linestyles="--")
    handles = [Line2D([], [], color="k", label="beta = 1 (the paper's criterion)"),
               Line2D([], [], color="k", ls="--", label="gamma = 1 (one blister inflates)")]
    if b_lattice is not None:
        handles += ax.plot(bT, b_lattice, "ks", label="lattice: first blister appears")
    fig.colorbar(m, ax=ax, label="beta = P_gc / P_c (clipped to [0, 2])")
    ax.set_xlabel("T [K]")
    ax.set_ylabel("rho / rho0 [-]")
    ax.set_title("Fig. 6a: phase diagram (blisters below and right of each line)")
    ax.legend(handles=handles, fontsize=7, loc="upper left")
    save(fig, "fig6a")

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    for T in (310.0, 320.0, 330.0):
        j = int(np.argmin(np.abs(T_K - T)))
        a1.plot(rho_rel, V_eq[:, j], label=f"T = {T_K[j]:.0f} K")
    for r in (0.54, 1.0, 2.23):
        i = int(np.argmin(np.abs(rho_rel - r)))
        a2.plot(T_K, V_eq[i, :], label=f"rho = {rho_rel[i]:.2f} rho0")
    a1.set_xlabel("rho / rho0 [-]")
    a2.set_xlabel("T [K]")
    for a in (a1, a2):
        a.set_ylabel("equilibrium V* [-]")
        a.legend()
    a1.set_title("Fig. 6b: blister volume against crosslink density")
    a2.set_title("Fig. 6c: blister volume against temperature")
    fig.tight_layout()
    save(fig, "fig6bc")


# ---------------------------------------------------------------------------- helpers

def _save(plt, fig, path):
    from blistercli.store.atomic import atomic_path
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
    return path


def _inset(ax, box, x, y, xlabel, ylabel):
    inset = ax.inset_axes(box)
    inset.plot(x, y, "k")
    inset.set_xlabel(xlabel, fontsize=7)
    inset.set_ylabel(ylabel, fontsize=7)
    inset.tick_params(labelsize=6)
    return inset


# ---------------------------------------------------------------------------- gel (Fig. 2b)

def gel_figure(path, chi_model="paper", prefactor="paper", T_ref=293.0, rho=RHO0,
               temperatures=(300.0, 305.0, 310.0, 320.0)):
    from blistercli.physics import gel
    plt = _plt()
    model = gel.chi_model(chi_model)
    c = gel.ELASTIC_PREFACTORS[prefactor]
    J_s = gel.swelling_equilibrium(T_ref, rho, model, c)
    fig, ax = plt.subplots(figsize=(6, 4))
    vs = np.linspace(0.0, 1 - 1.02 / J_s, 600)
    for T in temperatures:
        ax.plot(vs, gel.gel_pressure(J_s * (1 - vs), T, rho, model, c) / 1e3, label=f"{T:g} K")
    ax.axhline(0, color="k", lw=0.5)
    top = max(float(np.max(gel.gel_pressure(J_s * (1 - vs), T, rho, model, c))) for T in temperatures)
    ax.set_yscale("symlog", linthresh=10.0)
    ax.set_ylim(-1e3, 2 * top / 1e3)
    ax.set_xlabel("reduced volume V* = 1 - J/J_s [-]")
    ax.set_ylabel("gel pressure P_g [kPa]")
    ax.set_title(f"Fig. 2b: gel pressure ({chi_model} chi, rho = {rho / RHO0:.2g} rho0)")
    ax.legend(title="T")
    T = np.linspace(290, 335, 50)
    _inset(ax, [0.62, 0.62, 0.33, 0.3], T, model.chi(T, 0.0), "T [K]", "chi (phi -> 0)")
    return _save(plt, fig, path)


# ---------------------------------------------------------------------------- skin (Figs. 3d, 4)

def pv_neck_figure(path, curve, neck_ratios=(0.8, 1.0, 1.25, 1.5)):
    """Fig. 3d: P-V at several fixed neck radii (dimensionless in R0), critical points marked."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4))
    v0 = np.geomspace(1e-2, 60, 600)
    for n in neck_ratios:
        p = curve.pressure(v0 / n**3) / n
        ax.plot(v0, p, label=f"R = {n:g} R0")
        ax.plot(curve.v_at_max * n**3, curve.p_max / n, "ko", ms=4)
    ax.set_xscale("log")
    ax.set_xlabel("volume V / R0^3 [-]")
    ax.set_ylabel("pressure P R0 / (mu H) [-]")
    ax.set_title("Fig. 3d: P-V at fixed neck radius (o: pressure maximum P_c)")
    ax.legend()
    n = np.linspace(0.6, 2.0, 50)
    _inset(ax, [0.08, 0.55, 0.3, 0.35], n, curve.p_max / n, "R / R0", "P_c")
    return _save(plt, fig, path)


def delamination_figure(path, curve, g0_values=(0.003, 0.0091, 0.05, 0.3)):
    """Fig. 4a-b: neck radius and pressure along inflation for several g0, with profiles."""
    from blistercli.physics import delamination, fixed_neck
    plt = _plt()
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(14, 4))
    v0 = np.geomspace(1e-2, 200, 800)
    grid = fixed_neck.Grid.build(40)
    for g0 in g0_values:
        p, n = delamination.loading_curve(curve, v0, g0)
        a1.plot(v0, n, label=f"g0 = {g0:g}")
        a2.plot(v0, p, label=f"g0 = {g0:g}")
        v_d = delamination.onset_volume(curve, g0)
        if np.isfinite(v_d):
            state = fixed_neck.continuation(np.geomspace(1e-3, v_d, 40), grid)[-1]
            r, z = state.profile()
            a3.plot(np.concatenate([-r[::-1], r]), np.concatenate([z[::-1], z]), label=f"g0 = {g0:g}")
    for a in (a1, a2):
        a.set_xscale("log")
        a.set_xlabel("volume V / R0^3 [-]")
        a.legend(fontsize=7)
    a1.set_ylabel("neck radius R / R0 [-]")
    a2.set_ylabel("pressure P R0 / (mu H) [-]")
    a3.set_aspect("equal")
    a3.set_xlabel("r / R (frozen shape after onset)")
    a3.set_ylabel("z / R")
    a3.legend(fontsize=7)
    a1.set_title("Fig. 4a: neck radius")
    a2.set_title("Fig. 4b: pressure with delamination (g0 = G0/(mu H))")
    a3.set_title("Fig. 4a: blister profiles at onset")
    fig.tight_layout()
    return _save(plt, fig, path)


def pv_table_figures(h5_path, out_stem):
    """Standard figures of a `blister pv-table` file."""
    import h5py

    from blistercli.physics.master import read_group
    with h5py.File(h5_path) as f:
        curve = read_group(f["master"])
        cases = [(name, g["V_m3"][()], g["P_Pa"][()], dict(g.attrs)) for name, g in f["cases"].items()]
    paths = [pv_neck_figure(f"{out_stem}-fig3d.png", curve), delamination_figure(f"{out_stem}-fig4.png", curve)]
    if cases:
        plt = _plt()
        fig, ax = plt.subplots(figsize=(6, 4))
        for name, V, P, attrs in cases:
            line, = ax.plot(V * 1e9, P, label=name)
            ax.plot(attrs["V_c_m3"] * 1e9, attrs["P_c_Pa"], "o", color=line.get_color())
        ax.set_xscale("log")
        ax.set_xlabel("volume [mm^3]")
        ax.set_ylabel("pressure [Pa]")
        ax.set_title("P-V of the dimensional cases (o: critical point)")
        ax.legend(fontsize=7)
        paths.append(_save(plt, fig, f"{out_stem}-cases.png"))
    return paths


# ---------------------------------------------------------------------------- two blisters (Fig. 7)

def two_blister_figure(path, curve, radii=(1.0, 1.04), alphas=(0.02, 20.0)):
    """Fig. 7: P-V paths of two neighbouring blisters, strong and weak interaction.

    The lattice code with two sites (lattice.pair_matrix); alpha small: the
    network equilibrates pressures at once (strong); alpha large: weak.
    """
    from blistercli import lattice
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    r = np.array(radii)
    model = lattice.SiteModel(curve, curve.v_at_max, curve.p_max, np.inf, r)
    v = np.linspace(0, 4.0, 400)
    for ax, alpha, tag, label in zip(axes, alphas, "ab", ("strong interaction", "weak interaction")):
        for i, c in enumerate(("tab:red", "tab:blue")):
            vec = np.zeros((v.size, 2))
            vec[:, i] = v
            ax.plot(v, [model.pressure(x, np.ones(2))[0][i] for x in vec], c, lw=0.8, alpha=0.5)
        _two_blister_paths(ax, model, lattice, alpha)
        ax.set_title(f"Fig. 7{tag}: {label} (alpha = {alpha:g})")
        ax.set_xlabel("volume V / V_c [-]")
        ax.set_ylabel("pressure P / P_c [-]")
        ax.set_ylim(0, 1.2 / r.min())
    fig.tight_layout()
    return _save(plt, fig, path)


def _two_blister_paths(ax, model, lattice, alpha):
    """Integrate in short legs to draw each blister's (V, P) path with arrows."""
    K = lattice.pair_matrix()
    v = np.zeros(2)
    t_end = 3.0 / alpha
    legs = 60
    path = [v.copy()]
    for k in range(legs):
        res = lattice.integrate(model, K, lattice.Feed(alpha=alpha), t_end=t_end / legs, v0=v, rtol=1e-6)
        v = res.v
        path.append(v.copy())
    path = np.array(path)
    P = np.array([model.pressure(x, np.ones(2))[0] for x in path])
    for i, c in enumerate(("tab:red", "tab:blue")):
        ax.plot(path[:, i], P[:, i], c, lw=2.5, label=f"blister {i + 1} (R = {model.radii[i]:g} R0)")
        ax.plot(path[-1, i], P[-1, i], "o", color=c)
    ax.legend(fontsize=7)


# ---------------------------------------------------------------------------- ensembles (Figs. 8, 9)

def ensemble_figures(folder, out_stem=None, surface_cases=None, predictions=None):
    """Standard figures of an ensemble run: n against alpha / rho / T, n(V*), surfaces.

    Fig. 9a draws the density at the read point (markers, bars: seed std), shades the
    band to the later read point, and ``predictions`` ({T: (rho_rel, n)}, e.g. eq. 11)
    as dashed lines."""
    plt = _plt()
    folder = Path(folder)
    out_stem = Path(out_stem) if out_stem else folder / "figures" / "ensemble"
    from blistercli.config import sections as parameters
    from blistercli.store.results import read_cases
    cases, cfg = read_cases(folder)
    lat = cfg["lattice"]
    area = parameters.lattice(lat).area_mm2
    paths = []
    alpha = sorted((c for c in cases if c["kind"] == "alpha"), key=lambda c: c["alpha"])
    if alpha:
        fig, ax = plt.subplots(figsize=(6, 4))
        a = np.array([c["alpha"] for c in alpha])
        ax.errorbar(a, [c["n"] for c in alpha], yerr=[c["n_sd"] for c in alpha], fmt="o-", capsize=3,
                    label="blister density n")
        ax.set_xlabel("alpha = q_G l / (kappa P_c) [-]")
        ax.set_ylabel("n [1/mm^2] (bars: seed std)")
        ax2 = ax.twinx()
        ax2.plot(a, [c["vol"] for c in alpha], "s--", color="tab:orange", label="mean inflated volume")
        ax2.set_ylabel("mean inflated volume [mm^3]")
        ax2.set_yscale("log")
        ax.set_title("Fig. 8d: density and mean volume against alpha")
        fig.legend(loc="lower right", fontsize=8)
        paths.append(_save(plt, fig, f"{out_stem}-fig8d.png"))
        fig, ax = plt.subplots(figsize=(6, 4))
        for c in alpha[:: max(1, len(alpha) // 4)]:
            h = c["reps"][0][2]
            ax.plot(h[:, 1], h[:, 2] / area, label=f"alpha = {c['alpha']:g}")
        ax.set_xlabel("V* (the fraction of the gel's water injected) [-]")
        ax.set_ylabel("n [1/mm^2]")
        ax.set_title("Fig. 8c: blister density during inflation (seed 0)")
        ax.legend(fontsize=8)
        paths.append(_save(plt, fig, f"{out_stem}-fig8c.png"))
    rhot = [c for c in cases if c["kind"] == "rho-T"]
    if rhot:
        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        for T in sorted({c["T_K"] for c in rhot}):
            cs = sorted((c for c in rhot if c["T_K"] == T), key=lambda c: c["rho_rel"])
            rho = [c["rho_rel"] for c in cs]
            bar = ax.errorbar(rho, [c["n"] for c in cs], yerr=[c["n_sd"] for c in cs], fmt="o-", capsize=3,
                              label=f"T = {T:g} K, lattice")
            ax.fill_between(rho, [c["n"] for c in cs], [c["n_late"] for c in cs], color=bar[0].get_color(),
                            alpha=0.2, lw=0)
            if predictions and T in predictions:
                ax.plot(*predictions[T], "--", color=bar[0].get_color(), lw=1, label=f"T = {T:g} K, eq. 11")
        ax.set_xlabel("crosslink density rho / rho0 [-]")
        ax.set_ylabel("n [1/mm^2] (bars: seed std)")
        ax.set_title("Fig. 9a: blister density (shaded: to the later read point)", fontsize=10)
        ax.legend(fontsize=7)
        paths.append(_save(plt, fig, f"{out_stem}-fig9a.png"))
        chosen = surface_cases or [c["label"] for c in rhot][:6]
        paths.append(surface_figure([c for c in rhot if c["label"] in chosen], lat, f"{out_stem}-fig9b.png",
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


def surface_figure(cases, lat, path, order=None):
    """Fig. 9b: one replicate's surface per case, wrapped on a cylinder (2 x 3 panels)."""
    plt = _plt()
    if order:
        by_label = {c["label"]: c for c in cases}
        cases = [by_label[k] for k in order if k in by_label]
    n_side = lat["sites"]
    scale = max([np.cbrt(np.max(np.where(c["reps"][0][1] > 0, c["reps"][0][0], 0.0))) for c in cases] + [1e-30])
    cols = min(3, max(len(cases), 1))
    rows = int(np.ceil(len(cases) / cols)) or 1
    fig = plt.figure(figsize=(4.0 * cols, 4.0 * rows))
    for idx, c in enumerate(cases):
        ax = fig.add_subplot(rows, cols, idx + 1, projection="3d")
        h = _height_map(c["reps"][0][0], c["reps"][0][1], n_side, scale)
        theta = np.linspace(0, 2 * np.pi, h.shape[0])
        z = np.linspace(0, 2.5, h.shape[1])
        TH, Z = np.meshgrid(theta, z, indexing="ij")
        r = 1.0 + 0.3 * h
        stride = max(1, h.shape[0] // 128)         # at most ~128 x 128 facets a panel: 3D rendering is slow
        ax.plot_surface(r * np.cos(TH), r * np.sin(TH), Z, facecolors=plt.cm.viridis(np.clip(h, 0, 1)),
                        rstride=stride, cstride=stride, linewidth=0, antialiased=False, shade=False)
        ax.set_box_aspect((1, 1, 1.2))
        ax.set_axis_off()
        ax.set_title(f"{chr(65 + idx)}: rho = {c['rho_rel']:.2f} rho0, {c['T_K']:.0f} K, "
                     f"n = {c['n']:.2f}/mm^2", fontsize=9)
    fig.suptitle("Fig. 9b: simulated surfaces (one replicate each; bumps: inflated blisters), "
                 "wrapped on a cylinder")
    fig.tight_layout()
    return _save(plt, fig, path)


def plot_run(path, out_stem=None):
    """Render the standard figures of any output of the three commands."""
    import h5py
    path = Path(path)
    if path.is_dir():
        return ensemble_figures(path, out_stem)
    with h5py.File(path) as f:
        kind = f.attrs.get("kind")
    stem = out_stem or path.with_suffix("")
    if kind == "pv-table":
        return pv_table_figures(path, stem)
    if kind == "phase-diagram":
        phase_figures(path)
        return sorted(Path(path).parent.glob(f"{path.stem}-fig*.png"))
    if kind == "ensemble":
        return ensemble_figures(path.parent, out_stem)
    from blistercli.errors import InputError
    raise InputError("RUN", f"{path} is not a blistercli output", "give a results folder or an .h5 file")
