"""Does a lattice of defects sharing one gel grow a blister? The quasi-static criterion.

In the lattice (eqs. 7, 9) all sites share one gel, so a single blister's
V* = V/V_g does not bound a site's water: what decides whether any blister
appears is the first site to pass its peak, the largest defect. In the
quasi-static limit every site sits at the gel's pressure P; site I (radius
r_I R0) holds V_I(P) on its rising branch, the gel has lost
V* = mean(V_I)/V_g, and the largest defect peaks at P_c / r_max. So

    gamma_L = min over P <= P_c / r_max of P_g(V*(P)) / P

is > 1 iff quasi-static filling takes the largest defect through its peak
(tests check it against the integrated lattice). :class:`RisingBranch` is the
inversion V_I(P) that this criterion and the lattice's skip rule share.
"""
import functools

import numpy as np

# Largest of N^2 radii: its median decides "blisters appear" (some replicate
# will have one at least that large), its 99.9 % quantile "no blister" (no
# replicate should have a larger one).
QUANTILE_INFLATES, QUANTILE_NONE = 0.5, 0.999


class RisingBranch:
    """x(p): volume V/R^3 on the master curve's rising branch at pressure p = P R/(mu H).

    Tabulated on ``points`` log-spaced volumes up to ``x_end`` (the critical volume
    v_c in master units: the fixed-neck maximum, or the delamination onset) and
    inverted by interpolation in (log p, log x), where the curve is nearly a power
    law (p ~ x^3 at small x). Pressures above the branch's end give x_end.
    """

    def __init__(self, curve, x_end, points=4000):
        x = np.geomspace(1e-9 * x_end, x_end, points)
        self.x_end = float(x_end)
        self.log_x = np.log(x)
        self.log_p = np.log(curve.pressure(x))

    def volume(self, p):
        with np.errstate(divide="ignore"):
            return np.exp(np.interp(np.log(p), self.log_p, self.log_x))

    def held(self, p, radii, v_c, p_c):
        """V_I(p) [V_c] of sites of radii ``radii`` [R0] at a common pressure ``p`` [P_c]
        (p a number or a column, shape (k, 1), against the radii)."""
        return self.volume(p * radii * p_c) * radii**3 / v_c


@functools.lru_cache(maxsize=64)
def rising_branch(curve, x_end):
    """``RisingBranch(curve, x_end)``, built once per curve and end: every replicate of a
    case shares its branch, and building one (4000 points of the curve) costs more than
    a small lattice's integration."""
    return RisingBranch(curve, x_end)


def largest_defect(quantile, n_sites, spread):
    """r_max [-] with P(max of n_sites radii Normal(1, spread) < r_max) = quantile."""
    from scipy.stats import norm
    return 1.0 + spread * norm.ppf(quantile ** (1.0 / n_sites))


@functools.lru_cache(maxsize=256)
def representative_radii(quantile, n_sites, spread, points=64):
    """Mid-quantile radii of Normal(1, spread) plus the largest of ``n_sites`` at ``quantile``
    [-]; read-only and kept (a fit asks for the same few sets at every evaluation, and
    scipy's ppf costs more than the criterion they feed)."""
    from scipy.stats import norm
    r = 1.0 + spread * norm.ppf((np.arange(points) + 0.5) / points)
    out = np.append(r, largest_defect(quantile, n_sites, spread))
    out.flags.writeable = False
    return out


def lattice_inflation_ratio(model, curve, rho, T, radii, samples=200):
    """gamma_L of the module docstring, for sites of radii ``radii`` [R0] (vectorised over
    rho [mol/m^3] and T [K]); ``model`` is a :class:`BlisterModel`."""
    from blistercli.physics.single_blister import critical_point, forcing_pressure, swelling_reference
    rho, T = np.broadcast_arrays(np.asarray(rho, float), np.asarray(T, float))
    shape = rho.shape
    rho, T = rho.ravel(), T.ravel()
    J_s = swelling_reference(model, rho)
    V_c, P_c, _, mu = critical_point(model, curve, rho, T)
    R0, H = model.skin.R0_m, model.skin.H_m
    x_c = V_c / R0**3                                 # the rising branch ends here (V/R^3)
    p_hat_c = P_c * R0 / (mu * H)                     # and its pressure (P R0/(mu H))
    r = np.sort(np.asarray(radii, float))     # sorted: np.interp's searches then predict well
    u = np.linspace(0.0, 1.0, samples + 1)[1:]
    out = np.empty(rho.size)
    for j in range(rho.size):
        branch = rising_branch(curve, x_c[j])
        p = u[:, None] / r.max()                                              # common P, in P_c
        held = branch.held(p, r, x_c[j], p_hat_c[j])                          # V_I in V_c
        v_star = np.mean(held, axis=1) * V_c[j] / model.gel_volume_m3
        if v_star[-1] >= 1.0 - 1.0 / J_s[j]:
            out[j] = -np.inf                          # the gel dries before the first peak
            continue
        P_g = forcing_pressure(model, v_star, rho[j], T[j], J_s[j])
        out[j] = np.min(P_g / (u / r.max() * P_c[j]))
    return out.reshape(shape)
