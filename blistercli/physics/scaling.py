"""The paper's scaling prediction of the blister density (eqs. 10-11).

Eq. 10 takes the gel's pressure at the order of P_gc and a site's at the order of
P_c, so that eq. 8's competition parameter becomes alpha = (beta - 1) l/l_c; with
the lattice's n = S alpha (Fig. 8d) and eq. 5 for beta,

    n = S (l/l_c) [beta0 - 1 + (beta1 + beta2 T)/rho]                  (eq. 11)

This is a scaling argument, not the lattice's output: computed from a model's own
beta fit and S it can disagree with the same model's lattice, and that
disagreement is a result (docs/paper-comparison.md).
"""
import numpy as np


def eq11_density(S, l_over_lc, beta_coef, rho, T, max_density=np.inf):
    """n [1/mm^2] of eq. 11 at ``rho`` [mol/m^3] and ``T`` [K]; ``beta_coef`` = (beta0,
    beta1 [mol/m^3], beta2 [mol/(m^3 K)]) of eq. 5, ``S`` [1/mm^2]. Negative values are
    no blisters (0); above ``max_density`` (every site inflated) it is capped."""
    beta0, beta1, beta2 = beta_coef
    n = S * l_over_lc * (beta0 - 1.0 + (beta1 + beta2 * np.asarray(T, float)) / np.asarray(rho, float))
    return np.clip(n, 0.0, max_density)


def boundary_T0(beta_coef):
    """T0 [K] of eq. 6's boundary rho_c(T) = (beta1 + beta2 T)/(1 - beta0), which grows as
    (T - T0): T0 = -beta1/beta2. It depends on the gel alone (beta1/beta2 = pi1/pi0 of
    Sec. 3.3), not on the skin; for the paper's chi it is near the temperature where
    chi = 1/2."""
    return -beta_coef[1] / beta_coef[2]
