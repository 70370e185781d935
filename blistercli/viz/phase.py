"""The single-blister phase diagram: Fig. 5a (forcing against resisting pressure),
Fig. 6a (the map and its boundaries), Figs. 6b-c (the reached volume)."""
from pathlib import Path

import numpy as np

from blistercli.constants import RHO0
from blistercli.viz import common


def phase_figures(diagram, model, curve, stem, conditions=(), style=None):
    """Fig. 5a (forcing and resisting pressure), Fig. 6a (the map), Figs. 6b-c (V_eq) of a
    phase diagram (store.phase.PhaseDiagram) and its ``model`` (a BlisterModel), as
    ``{stem}-fig5a.png`` etc.; returns the paths. The temperatures of Figs. 5a and 6b are
    the diagram's boundary temperatures; ``conditions`` (with rho_rel, T_K) are marked."""
    from blistercli.physics import single_blister as sb
    plt = common.plt()
    rho_rel, T_K = diagram.rho_rel, diagram.T_K
    b, V_eq, gamma = diagram.beta, diagram.V_eq_star, diagram.gamma
    bT, b_lattice = diagram.boundary_T_K, diagram.rho_rel_lattice
    paths = []

    def save(fig, name):
        paths.append(common.save(fig, Path(f"{stem}-{name}.png"), style))
    temps = [float(T) for T in bT]

    fig, ax = plt.subplots(figsize=(6.4, 4.6), layout="constrained")
    from matplotlib.lines import Line2D
    vs = np.linspace(1e-4, 0.999, 2000)
    J_s = float(sb.swelling_reference(model, RHO0)[0])
    vs = vs[vs < 1 - 1 / J_s]
    p_c = float(np.nanmax(sb.critical_point(model, curve, RHO0, max(temps[:3]))[1])) / 1e3
    marks, tops = set(), []
    for T, c in zip(temps[:3], ("tab:blue", "tab:red", "tab:green")):
        forcing = sb.forcing_pressure(model, vs, RHO0, T, J_s) / 1e3
        resisting = sb.resisting_pressure(model, curve, vs * model.gel_volume_m3, RHO0, T) / 1e3
        tops.append(float(np.nanmax(forcing)))
        ax.plot(vs, forcing, c, label=f"forcing $P_g$, {T:g} K")
        ax.plot(vs, resisting, c, ls="--", label=f"resisting $P$, {T:g} K")
        for v, stable in sb.equilibria(model, curve, RHO0, T):
            ax.plot(v, sb.forcing_pressure(model, v, RHO0, T, J_s) / 1e3, "o" if stable else "x", color=c, ms=6,
                    mew=1.5)
            marks.add(stable)
    # the gel's drive and the skin's resistance can lie decades apart (a physical skin's
    # P_c is kPa, the drive MPa): a symmetric log axis shows both, and the collapse below 0
    ax.set_yscale("symlog", linthresh=p_c, linscale=2.0)     # room for the ticks by 0
    ax.set_ylim(-p_c, 1.5 * max(tops + [p_c]))
    ax.set_xlabel(r"reduced volume $V^* = V/V_g$ [-]")
    ax.set_ylabel("pressure [kPa]")
    ax.set_title(f"Fig. 5a: forcing and resisting pressure ($\\rho = \\rho_0$)\n{model.skin.describe()};\n"
                 f"linear within $\\pm P_c$ = {p_c:.3g} kPa; at right the gel collapses", fontsize=9)
    handles = ax.get_legend_handles_labels()[0]
    handles += [Line2D([], [], ls="", marker=m, color="k", label=words) for stable, m, words in
                ((True, "o", "equilibrium, stable"), (False, "x", "equilibrium, unstable")) if stable in marks]
    ax.legend(handles=handles, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=3, frameon=False)
    save(fig, "fig5a")

    fig, ax = plt.subplots(figsize=(6.6, 5.6), layout="constrained")
    # coloured by the criterion that decides whether one blister inflates: gamma (beta, the
    # paper's, is drawn as a line; docs/model.md, Sec. 6)
    with np.errstate(divide="ignore", invalid="ignore"):
        log_gamma = np.log(np.where(np.isfinite(gamma) & (gamma > 0), gamma, np.nan))
    m = ax.pcolormesh(T_K, rho_rel, np.clip(log_gamma, -1, 1), shading="auto", cmap="RdBu_r", vmin=-1, vmax=1)
    ax.contour(T_K, rho_rel, b, levels=[1.0], colors="k")
    with np.errstate(invalid="ignore"):
        ax.contour(T_K, rho_rel, np.where(np.isfinite(gamma), gamma, 0.0), levels=[1.0], colors="k",
                   linestyles="--")
    # a line is named only where the map crosses it (a skin that inflates everywhere has none)
    def crosses(values):
        with np.errstate(invalid="ignore"):
            return bool(np.nanmin(values) < 1.0 < np.nanmax(values))
    handles = []
    if crosses(b):
        handles.append(Line2D([], [], color="k", label="beta = 1 (the paper's criterion)"))
    if crosses(np.where(np.isfinite(gamma), gamma, np.nan)):
        handles.append(Line2D([], [], color="k", ls="--", label="gamma = 1 (one blister inflates)"))
    if not handles:
        side = "inflates" if np.nanmin(np.where(np.isfinite(gamma), gamma, np.inf)) > 1.0 else "stays flat"
        handles.append(Line2D([], [], ls="", label=f"no beta = 1 or gamma = 1 line: one blister {side} "
                                                   "everywhere on the map"))
    # the lattice boundary across the map where the file has it (0.13 on), else at the
    # boundary temperatures, as markers when they are few
    line_T, line_rho = ((diagram.curve_T_K, diagram.rho_rel_lattice_curve) if diagram.curve_T_K is not None
                        else (np.asarray(bT), b_lattice))
    inside = (line_rho >= rho_rel[0]) & (line_rho <= rho_rel[-1])
    if np.any(inside):
        dense = np.sum(inside) >= 5
        handles += ax.plot(np.where(inside, line_T, np.nan), np.where(inside, line_rho, np.nan),
                           "-" if dense else "s", color="tab:green", ms=5, lw=2.0,
                           label="lattice: the first blister appears below" + ("" if dense else
                                                                               f" (at {int(np.sum(inside))} T)"))
    outside = np.asarray(line_T)[~inside]
    if outside.size:
        span = (f"{outside.min():g}-{outside.max():g} K" if outside.size > 3
                else ", ".join(f"{T:g} K" for T in outside))
        handles.append(Line2D([], [], ls="", label=f"lattice boundary beyond the map's rho range at {span}"))
    if conditions:
        handles += ax.plot([c.T_K for c in conditions], [c.rho_rel for c in conditions], "o", mfc="none",
                           mec="k", ms=7, mew=1.2, label="your conditions")
    ax.set_xlim(T_K[0], T_K[-1])
    ax.set_ylim(rho_rel[0], rho_rel[-1])
    fig.colorbar(m, ax=ax, label=r"$\log\gamma$, one blister [-] (> 0: it inflates; clipped to $\pm$1)")
    ax.set_xlabel(common.T_AXIS)
    ax.set_ylabel(common.RHO_AXIS)
    ax.set_title("Fig. 6a: phase diagram (blisters below each line), coloured by\nthe "
                 f"single-blister criterion $\\gamma$; {model.skin.describe()}", fontsize=9)
    wide = max(len(h.get_label()) for h in handles) > 45       # long entries: one column
    ax.legend(handles=handles, fontsize=6.5, loc="upper center", bbox_to_anchor=(0.5, -0.12),
              ncol=1 if wide else 2, frameon=False)
    save(fig, "fig6a")

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.4), layout="constrained")
    # lines that may coincide are told apart by their dashes and markers
    looks = [dict(ls="-", marker="o"), dict(ls="--", marker="s"), dict(ls=":", marker="^"), dict(ls="-.", marker="D")]
    for T, look in zip(temps, looks * 3):
        j = int(np.argmin(np.abs(T_K - T)))
        a1.plot(rho_rel, V_eq[:, j], label=f"T = {T_K[j]:.0f} K", markevery=max(1, len(rho_rel) // 8), ms=4, **look)
    for r, look in zip((0.54, 1.0, 2.23), looks):
        i = int(np.argmin(np.abs(rho_rel - r)))
        a2.plot(T_K, V_eq[i, :], label=rf"$\rho$ = {rho_rel[i]:.2f} $\rho_0$", markevery=max(1, len(T_K) // 8),
                ms=4, **look)
    a1.set_xlabel(common.RHO_AXIS)
    a2.set_xlabel(common.T_AXIS)
    for a in (a1, a2):
        a.set_ylabel(r"equilibrium volume $V^*$ [-]")
        a.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3, frameon=False)
    a1.set_title("Fig. 6b: blister volume against crosslink density", fontsize=10)
    a2.set_title("Fig. 6c: blister volume against temperature", fontsize=10)
    save(fig, "fig6bc")
    return paths
