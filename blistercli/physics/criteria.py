"""The rho-T boundary of a criterion (Sec. 3.3, eq. 6, Fig. 6): where it crosses 1.

Three criteria, one registry (:data:`CRITERIA`): "gamma", min P_g/P up to the critical
volume of one blister (the one that decides); "beta", the paper's P_gc/P_c; "lattice",
gamma_L of the lattice's median largest defect (physics.lattice_criterion). Kept apart
from both so that neither imports the other.
"""
import numpy as np

from blistercli.constants import RHO0, RHO_REL_RANGE
from blistercli.physics import lattice_criterion, single_blister
from blistercli.physics.roots import brentq

CRITERIA = ("gamma", "beta", "lattice")


def boundary(model, curve, T_values, rho_range=(RHO_REL_RANGE[0] * RHO0, RHO_REL_RANGE[1] * RHO0), criterion="gamma",
             lattice=None):
    """rho_c(T) [mol/m^3] where the criterion = 1; nan where it does not cross.

    ``criterion``: "gamma" (one blister), "beta" (the paper's) or "lattice"
    (gamma_L of the median largest defect of ``lattice``, a
    :class:`blistercli.lattice.Lattice`; lattice_criterion.py).
    """
    if criterion == "lattice":
        radii = lattice_criterion.representative_radii(lattice_criterion.QUANTILE_INFLATES,
                                                       lattice.n_sites, lattice.defect_spread)
    out = []
    for T in np.atleast_1d(T_values):
        if criterion == "beta":
            f = lambda lr: float(np.ravel(single_blister.beta(model, curve, np.exp(lr), T)[0])[0]) - 1.0
        elif criterion == "lattice":
            f = lambda lr: float(lattice_criterion.lattice_inflation_ratio(
                model, curve, np.exp(lr), T, radii)) - 1.0
        else:
            f = lambda lr: float(np.ravel(single_blister.inflation_ratio(model, curve, np.exp(lr), T))[0]) - 1.0
        a, b = np.log(rho_range[0]), np.log(rho_range[1])
        fa, fb = f(a), f(b)
        out.append(np.exp(brentq(f, a, b, xtol=1e-12)) if np.sign(fa) != np.sign(fb) else np.nan)
    return np.array(out)
