"""Cases whose answer is known before integrating: a rho-T replicate in which no
defect can pass its peak is n = 0 (:func:`can_inflate`, a maximum principle of
eqs. 7 and 9), and it comes to rest where every site is at the gel's pressure
(:func:`resting_state`). Both need only the rising branch of the master curve
and eq. 1; docs/model.md states the argument.
"""
import numpy as np

from . import gel
from .constants import RHO0
from .errors import ConvergenceError


def gel_pressure_profile(cfg, setup, samples=4001):
    """(V*, p_G) from the swollen to the dry state; p_G in units of the case's P_c."""
    g = cfg["gel"]
    J = np.linspace(setup.J_s, 1.0 + 1e-9 * setup.J_s, samples)[:-1]
    P = gel.gel_pressure(J, setup.T_K, setup.rho_rel * RHO0, gel.chi_model(g["chi_model"]),
                         gel.ELASTIC_PREFACTORS[g["elastic_prefactor"]])
    return 1.0 - J / setup.J_s, P / setup.P_c_Pa


def can_inflate(cfg, setup, curve, radii, levels=128):
    """False if no defect can pass its peak, so the answer is n = 0 without integrating.

    A maximum principle of eqs. 7 and 9. Let M(t) be the largest site
    pressure. While every site is below its peak (site I peaks at p = 1/r_I),
    site I at pressure <= M holds at most v_I(M), its rising-branch volume,
    so the gel has given at most V*_eq(M) = sum_I v_I(M) V_c/V_s. Where
    M is reached, the neighbours pull the site down and the gel pushes it
    up only if p_G > M. So if some level m < 1/r_max has p_G(V*) < m for
    every V* <= V*_eq(m), M never reaches m and no site reaches its peak.
    Exact for any flow rates (k, weights); it needs the rising branch only.
    """
    if setup.kind == "alpha":
        return True
    v_star, p_g = gel_pressure_profile(cfg, setup)
    highest_so_far = np.maximum.accumulate(p_g)                  # max of p_G over [0, V*]
    x = np.geomspace(1e-9 * setup.v_c, setup.v_c, 2000)          # rising branch, V/R^3
    p_branch = curve.pressure(x) / setup.p_c                     # p of a site of radius R0
    r = np.sort(radii)                    # sorted: np.interp's searches then predict well (3x)
    m = np.linspace(0.0, 1.0 / r[-1], levels + 1)[1:-1, None]    # the levels, one per row
    held = np.interp(m * r, p_branch, x) * r**3 / setup.v_c      # v_I(m) [V_c]
    V_eq = np.sum(held, axis=1) * setup.vc_over_vs * (1 + 1e-3)  # margin for the interpolation
    # first profile sample at or past V*_eq: the bound covers [0, V*_eq]
    i = np.minimum(np.searchsorted(v_star, V_eq), v_star.size - 1)
    return not np.any(highest_so_far[i] * (1 + 1e-6) < m[:, 0])


def resting_state(cfg, setup, curve, radii, levels=128):
    """Volumes [V_c] at which a replicate that cannot inflate comes to rest.

    Flow stops when every site is at the gel's pressure: one pressure p with
    each site I on its rising branch, v_I(p), and p = p_G(V*(p)), V*(p) =
    sum_I v_I(p) V_c/V_s. Filling from empty, the common pressure rises until
    the first such p, which is taken (bracketed on a grid of ``levels``
    pressures below the largest defect's peak 1/r_max, then Brent). This is
    the state the integration approaches as the gel stalls; used for the
    replicates that :func:`can_inflate` answers without integrating.
    """
    from scipy.optimize import brentq
    g = cfg["gel"]
    x = np.geomspace(1e-9 * setup.v_c, setup.v_c, 4000)          # rising branch, V/R^3
    log_x, log_p = np.log(x), np.log(curve.pressure(x) / setup.p_c)   # log-log: p ~ x^3 at small x
    r = np.sort(radii)                    # sorted for the sums: np.interp's searches predict well

    def held(p, r):                                              # v_I(p) [V_c], p scalar or (k, 1)
        return np.exp(np.interp(np.log(p * r), log_p, log_x)) * r**3 / setup.v_c

    def excess(p):                                               # p_G(V*(p)) - p, p scalar or (k,)
        p = np.asarray(p, float)
        V_star = np.sum(held(p[..., None], r), axis=-1) * setup.vc_over_vs
        J = np.maximum(setup.J_s * (1.0 - V_star), 1.0 + 1e-9)
        P = gel.gel_pressure(J, setup.T_K, setup.rho_rel * RHO0, gel.chi_model(g["chi_model"]),
                             gel.ELASTIC_PREFACTORS[g["elastic_prefactor"]])
        return P / setup.P_c_Pa - p

    grid = np.linspace(0.0, 1.0 / r[-1], levels + 1)
    grid[0] = 1e-12 * grid[1]                                    # (log of the pressure)
    values = excess(grid)
    if values[0] <= 0.0:                                         # the gel pushes no water out
        return np.zeros_like(radii)
    below = np.nonzero(values < 0.0)[0]
    if below.size == 0:
        raise ConvergenceError("no resting state below the largest defect's peak: the case can "
                               "inflate and must be integrated")
    i = below[0]
    return held(brentq(lambda p: float(excess(p)), grid[i - 1], grid[i], xtol=1e-14, rtol=1e-12), radii)
