"""The skin over a defect: Fig. 3d (P-V at fixed necks), Fig. 4 (delamination), the
dimensional cases of a P-V table, and Fig. 7 (two interacting blisters)."""
import numpy as np

from blistercli.viz import common


def pv_neck_figure(path, curve, neck_ratios=(0.8, 1.0, 1.25, 1.5), style=None):
    """Fig. 3d: P-V at several fixed neck radii (dimensionless in R0), critical points marked."""
    plt = common.plt()
    fig, ax = plt.subplots(figsize=(6, 4.2), layout="constrained")
    v0 = np.geomspace(1e-2, 60, 600)
    for n in neck_ratios:
        p = curve.pressure(v0 / n**3) / n
        ax.plot(v0, p, label=f"R = {n:g} R0")
        ax.plot(curve.v_at_max * n**3, curve.p_max / n, "ko", ms=4)
    ax.set_xscale("log")
    ax.set_xlabel(r"volume $V/R_0^3$ [-]")
    ax.set_ylabel(r"pressure $P R_0/(\mu H)$ [-]")
    title = r"Fig. 3d: P-V at fixed neck radius (o: pressure maximum $P_c$)"
    if np.isfinite(curve.extensibility):         # a Gent skin's lock: the wall past 2 P_c is cut
        top = 2.0 * curve.p_max / min(neck_ratios)
        ax.set_ylim(0.0, top)
        title += f"\nGent skin, J_m = {curve.extensibility:g}: axis cut at {top:.3g}, where the lock rises"
    ax.set_title(title, fontsize=10)
    ax.legend(loc="lower right", fontsize=8)
    n = np.linspace(0.6, 2.0, 50)
    common.inset(ax, [0.1, 0.55, 0.3, 0.3], n, curve.p_max / n, r"$R/R_0$ [-]", r"$P_c R_0/(\mu H)$ [-]")
    return common.save(fig, path, style)


def delamination_figure(path, curve, g0_values=(0.003, 0.0091, 0.05, 0.3), style=None, source=""):
    """Fig. 4a-b: neck radius and pressure along inflation for several g0, with the
    profiles at onset (``source``: where the g0 values come from, for the title)."""
    from blistercli.physics import delamination, fixed_neck
    plt = common.plt()
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(13, 4.2), layout="constrained")
    v0 = np.geomspace(1e-2, 200, 800)
    grid = fixed_neck.Grid.build(40)
    for g0 in g0_values:
        p, n = delamination.loading_curve(curve, v0, g0)
        line, = a1.plot(v0, n, label=f"$g_0$ = {g0:.3g}")
        a2.plot(v0, p, color=line.get_color())
        v_d = delamination.onset_volume(curve, g0)
        if np.isfinite(v_d):
            state = fixed_neck.continuation(np.geomspace(1e-3, v_d, 40), grid)[-1]
            r, z = state.profile()
            a3.plot(np.concatenate([-r[::-1], r]), np.concatenate([z[::-1], z]), color=line.get_color())
    for a in (a1, a2):
        a.set_xscale("log")
        a.set_xlabel(r"volume $V/R_0^3$ [-]")
    a1.legend(fontsize=7, loc="upper left")
    a1.set_ylabel(r"neck radius $R/R_0$ [-]")
    a2.set_ylabel(r"pressure $P R_0/(\mu H)$ [-]")
    a3.set_aspect("equal")
    a3.set_xlabel(r"radius $r/R$ [-]")
    a3.set_ylabel(r"height $z/R$ [-]")
    a1.set_title("Fig. 4a: neck radius" + (f"\n{source}" if source else ""), fontsize=10)
    a2.set_title("Fig. 4b: pressure with delamination\n" + r"($g_0 = G_0/(\mu H)$, colours as in a)",
                 fontsize=10)
    a3.set_title("profiles at onset (the shape then frozen),\ncolours as in a", fontsize=10)
    return common.save(fig, path, style)


def pv_table_figures(table, out_stem, style=None):
    """Standard figures of a P-V table (store.pvtable.PVTable): Fig. 3d, Fig. 4 at the
    cases' own g0 when the table has cases, and the cases' dimensional P-V."""
    curve = table.master
    g0s = sorted({round(float(c.g0), 6) for c in table.cases if np.isfinite(c.g0) and c.g0 > 0})
    fig4 = {"g0_values": g0s[:6], "source": "at the table's cases' g0"} if g0s else {}
    paths = [pv_neck_figure(f"{out_stem}-fig3d.png", curve, style=style),
             delamination_figure(f"{out_stem}-fig4.png", curve, style=style, **fig4)]
    if table.cases:
        paths.append(_cases_figure(table.cases, f"{out_stem}-cases.png", style))
    return paths


def _cases_figure(cases, path, style):
    """Each case's P-V in SI with prefixes (no offsets), its critical point marked, and
    its modulus and g0 in the legend."""
    plt = common.plt()
    top = max(float(np.nanmax(c.P_Pa)) for c in cases)
    scale, unit = (1e6, "MPa") if top >= 1e6 else (1e3, "kPa") if top >= 1e3 else (1.0, "Pa")
    fig, ax = plt.subplots(figsize=(7, 4.6), layout="constrained")
    for case in cases:
        line, = ax.plot(case.V_m3 * 1e9, case.P_Pa / scale,
                        label=(f"{case.inputs['rho_rel']:g} {common.RHO0}, {case.inputs['T_K']:g} K: "
                               f"E = {case.E_Pa / 1e6:.3g} MPa, $g_0$ = {case.g0:.3g}, "
                               f"$P_c$ = {case.P_c_Pa / scale:.3g} {unit}"))
        ax.plot(case.V_c_m3 * 1e9, case.P_c_Pa / scale, "o", color=line.get_color())
    ax.set_xscale("log")
    ax.set_xlabel(r"blister volume $V$ [mm$^3$]")
    ax.set_ylabel(f"pressure $P$ [{unit}]")
    title = r"P-V of the table's cases (o: critical point $P_c$; $g_0 = G_0/(\mu H)$)"
    ceiling = 3.0 * max(float(c.P_c_Pa) for c in cases) / scale
    if np.isfinite(ceiling) and top / scale > ceiling:        # a Gent skin's lock: its wall is cut
        ax.set_ylim(top=ceiling)
        title += f"\naxis cut at 3 $P_c$ = {ceiling:.3g} {unit}, where the skin's lock rises"
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=1, frameon=False)
    return common.save(fig, path, style)


# ---------------------------------------------------------------------------- two blisters (Fig. 7)

def two_blister_figure(path, model, panels):
    """Fig. 7: P-V paths of two neighbouring blisters, strong and weak interaction.

    ``model`` the two sites (lattice.SiteModel); ``panels`` [(alpha, path), ...] with each
    path the volumes [V_c] along the integration (workflows.paper.two_blister_paths)."""
    plt = common.plt()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), layout="constrained")
    r = model.radii
    v = np.linspace(0, 4.0, 400)
    for ax, (alpha, path_v), tag, label in zip(axes, panels, "ab", ("strong interaction", "weak interaction")):
        for i, c in enumerate(("tab:red", "tab:blue")):
            vec = np.zeros((v.size, 2))
            vec[:, i] = v
            ax.plot(v, [model.pressure(x, np.ones(2))[0][i] for x in vec], c, lw=0.8, alpha=0.5)
        P = np.array([model.pressure(x, np.ones(2))[0] for x in path_v])
        for i, c in enumerate(("tab:red", "tab:blue")):
            ax.plot(path_v[:, i], P[:, i], c, lw=2.5, label=f"blister {i + 1} (R = {r[i]:g} R0)")
            ax.plot(path_v[-1, i], P[-1, i], "o", color=c)
        ax.legend(fontsize=7)
        ax.set_title(f"Fig. 7{tag}: {label} (alpha = {alpha:g})")
        ax.set_xlabel(r"volume $V/V_c$ [-]")
        ax.set_ylabel(r"pressure $P/P_c$ [-]")
        ax.set_ylim(0, 1.2 / r.min())
    return common.save(fig, path)
