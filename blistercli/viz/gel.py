"""Fig. 2b: the gel's pressure against its reduced volume (eq. 1)."""
import numpy as np

from blistercli.constants import RHO0
from blistercli.viz import common


def gel_figure(path, chi_model="paper", prefactor="paper", T_ref=293.0, rho=RHO0,
               temperatures=(300.0, 305.0, 310.0, 320.0)):
    from blistercli.physics import gel
    plt = common.plt()
    model = gel.CHI_MODELS[chi_model]
    c = gel.ELASTIC_PREFACTORS[prefactor]
    J_s = gel.swelling_equilibrium(T_ref, rho, model, c)
    # chi(T) beside the pressures, not over them: an inset hid where the curves part
    fig, (ax, side) = plt.subplots(1, 2, figsize=(8, 4), width_ratios=[3, 1.2], layout="constrained")
    vs = np.linspace(0.0, 1 - 1.02 / J_s, 600)
    for T in temperatures:
        ax.plot(vs, gel.gel_pressure(J_s * (1 - vs), T, rho, model, c) / 1e3, label=f"{T:g} K")
    ax.axhline(0, color="k", lw=0.5)
    top = max(float(np.max(gel.gel_pressure(J_s * (1 - vs), T, rho, model, c))) for T in temperatures)
    ax.set_yscale("symlog", linthresh=10.0)
    ax.set_ylim(-1e3, 2 * top / 1e3)
    ax.set_xlabel(r"reduced volume $V^* = 1 - J/J_s$ [-]")
    ax.set_ylabel(r"gel pressure $P_g$ [kPa]")
    ax.set_title(rf"Fig. 2b: gel pressure ({chi_model} $\chi$, $\rho$ = {rho / RHO0:.2g} $\rho_0$)", fontsize=10)
    ax.legend(title="T", loc="lower left", fontsize=8)
    T = np.linspace(290, 335, 50)
    side.plot(T, model.chi(T, 0.0), "k")
    side.set_xlabel(r"temperature $T$ [K]")
    side.set_ylabel(r"$\chi(\phi \to 0)$ [-]")
    side.set_title(r"its $\chi$", fontsize=10)
    return common.save(fig, path)
