"""Replicates whose answer is known before integrating: a rho-T replicate in which
no defect can pass its peak is n = 0 (:func:`can_inflate`, a maximum principle of
eqs. 7 and 9), and it comes to rest where every site is at the gel's pressure
(:func:`resting_state`). Both need only the rising branch of the master curve
and eq. 1; docs/model.md states the argument. ``setup`` is the case's
:class:`blistercli.ensemble.cases.CaseSetup`.
"""
import functools

import numpy as np

from blistercli.constants import RHO0
from blistercli.errors import ConvergenceError
from blistercli.physics.lattice_criterion import rising_branch


@functools.lru_cache(maxsize=64)
def gel_pressure_profile(setup, samples=4001):
    """(V*, p_G) from the swollen to the dry state; p_G in units of the case's P_c. Kept
    per case (its replicates share it); the arrays are read, never written."""
    J = np.linspace(setup.J_s, 1.0 + 1e-9 * setup.J_s, samples)[:-1]
    P = setup.gel.pressure(J, setup.T_K, setup.rho_rel * RHO0)
    return 1.0 - J / setup.J_s, P / setup.P_c_Pa


def can_inflate(setup, curve, radii, levels=128):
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
    v_star, p_g = gel_pressure_profile(setup)
    highest_so_far = np.maximum.accumulate(p_g)                  # max of p_G over [0, V*]
    branch = rising_branch(curve, setup.v_c)
    r = np.sort(radii)                    # sorted: np.interp's searches then predict well (3x)
    m = np.linspace(0.0, 1.0 / r[-1], levels + 1)[1:-1, None]    # the levels, one per row
    held = branch.held(m, r, setup.v_c, setup.p_c)               # v_I(m) [V_c]
    V_eq = np.sum(held, axis=1) * setup.vc_over_vs * (1 + 1e-3)  # margin for the interpolation
    # first profile sample at or past V*_eq: the bound covers [0, V*_eq]
    i = np.minimum(np.searchsorted(v_star, V_eq), v_star.size - 1)
    return not np.any(highest_so_far[i] * (1 + 1e-6) < m[:, 0])


def resting_state(setup, curve, radii, levels=128):
    """Volumes [V_c] at which a replicate that cannot inflate comes to rest.

    Flow stops when every site is at the gel's pressure: one pressure p with
    each site I on its rising branch, v_I(p), and p = p_G(V*(p)), V*(p) =
    sum_I v_I(p) V_c/V_s. Filling from empty, the common pressure rises until
    the first such p, which is taken (bracketed on a grid of ``levels``
    pressures below the largest defect's peak 1/r_max, then Brent). This is
    the state the integration approaches as the gel stalls; used for the
    replicates that :func:`can_inflate` answers without integrating.
    """
    from blistercli.physics.roots import brentq
    branch = rising_branch(curve, setup.v_c)
    r = np.sort(radii)                    # sorted for the sums: np.interp's searches predict well

    def excess(p):                                               # p_G(V*(p)) - p, p scalar or (k,)
        p = np.asarray(p, float)
        V_star = np.sum(branch.held(p[..., None], r, setup.v_c, setup.p_c), axis=-1) * setup.vc_over_vs
        J = np.maximum(setup.J_s * (1.0 - V_star), 1.0 + 1e-9)
        return setup.gel.pressure(J, setup.T_K, setup.rho_rel * RHO0) / setup.P_c_Pa - p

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
    p = brentq(lambda p: float(excess(p)), grid[i - 1], grid[i], xtol=1e-14, rtol=1e-12)
    return branch.held(p, radii, setup.v_c, setup.p_c)
