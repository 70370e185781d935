"""Standard figures (matplotlib, optional extra `plot`)."""
from pathlib import Path

import numpy as np

from . import phase
from .constants import RHO0


def _plt():
    try:
        import matplotlib
    except ImportError:
        from .errors import InputError
        raise InputError("--plot", "matplotlib is not installed",
                         "pip install 'blistercli[plot]'") from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def phase_figures(h5_path, params, curve):
    """Fig. 5a (forcing and resisting pressure), Fig. 6a (beta map), Figs. 6b-c (V_eq)."""
    import h5py

    from . import io
    plt = _plt()
    h5_path = Path(h5_path)
    stem = h5_path.with_suffix("")
    with h5py.File(h5_path) as f:
        rho_rel, T_K = f["grid/rho_rel"][()], f["grid/T_K"][()]
        b, V_eq = f["grid/beta"][()], f["grid/V_eq_star"][()]
        bT, brho = f["boundary/T_K"][()], f["boundary/rho_rel"][()]

    def save(fig, name):
        with io.atomic_path(Path(f"{stem}-{name}.png")) as tmp:
            fig.savefig(tmp, dpi=110, format="png")
        plt.close(fig)

    fig, ax = plt.subplots(figsize=(6, 4))
    vs = np.linspace(1e-4, 0.999, 2000)
    J_s = float(phase.swelling_reference(params, RHO0)[0])
    vs = vs[vs < 1 - 1 / J_s]
    for T, c in ((310.0, "tab:blue"), (320.0, "tab:red")):
        ax.plot(vs, phase.forcing_pressure(params, vs, RHO0, T, J_s) / 1e3, c, label=f"forcing P_g, {T:g} K")
        ax.plot(vs, phase.resisting_pressure(params, curve, vs * params.gel_volume_m3, RHO0, T) / 1e3,
                c, ls="--", label=f"resisting P, {T:g} K")
        for v, stable in phase.equilibria(params, curve, RHO0, T):
            ax.plot(v, phase.forcing_pressure(params, v, RHO0, T, J_s) / 1e3, "o" if stable else "x", color=c)
    top = 3 * float(np.nanmax(phase.critical_point(params, curve, RHO0, 320.0)[1])) / 1e3
    ax.set_ylim(-0.2 * top, top)
    ax.set_xlabel("reduced volume V* = V/V_g [-]")
    ax.set_ylabel("pressure [kPa]")
    ax.set_title("Fig. 5a: forcing and resisting pressure (rho = rho0; o stable, x unstable)")
    ax.legend(fontsize=7)
    save(fig, "fig5a")

    fig, ax = plt.subplots(figsize=(6, 4))
    m = ax.pcolormesh(T_K, rho_rel, np.clip(b, 0, 3), shading="auto", cmap="RdBu_r", vmin=0, vmax=2)
    ax.contour(T_K, rho_rel, b, levels=[1.0], colors="k")
    ax.plot(bT, brho, "ks", label="beta = 1")
    fig.colorbar(m, ax=ax, label="beta = P_gc / P_c (clipped to [0, 2])")
    ax.set_xlabel("T [K]")
    ax.set_ylabel("rho / rho0 [-]")
    ax.set_title("Fig. 6a: inflation phase diagram (beta > 1 inflates)")
    ax.legend()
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
