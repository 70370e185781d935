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
    common.inset(ax, [0.62, 0.62, 0.33, 0.3], T, model.chi(T, 0.0), "T [K]", "chi (phi -> 0)")
    return common.save(fig, path)
