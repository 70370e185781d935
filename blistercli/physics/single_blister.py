"""One blister over one defect, fed by its share of the gel (Sec. 3.2-3.3, eqs. 5-6,
Figs. 5-6): forcing and resisting pressure, equilibria, beta and the boundary.

The gel that feeds one defect has swollen volume V_g. At blister volume V it has
lost V* = V / V_g of it, J = J_s (1 - V*), and pushes with the forcing pressure
P_g(J) of eq. 1; the skin resists with P(V), the master curve with delamination.
The critical point (V_c, P_c) is the peak of the resisting curve and
beta = P_g(V_c / V_g) / P_c (Sec. 3.2). Everything is vectorised over (rho, T)
with one master curve: no shape solve per point.
"""
from dataclasses import dataclass, replace

import numpy as np

from blistercli.constants import RHO0
from blistercli.physics.gel import Gel
from blistercli.physics.skin import SkinParams


@dataclass(frozen=True)
class BlisterModel:
    """Every parameter of one blister: the gel, the skin, and the gel volume per defect.

    Parameters
    ----------
    gel : Gel
    skin : SkinParams
    gel_volume_m3 : float
        V_g, the swollen gel that feeds one defect (one lattice site) [m^3].
    """

    gel: Gel
    skin: SkinParams
    gel_volume_m3: float

    def __post_init__(self):
        # the skin is made of this gel: a collapse law reads its phi_eq
        if self.skin.gel is not self.gel:
            object.__setattr__(self, "skin", replace(self.skin, gel=self.gel))

    def with_values(self, values):
        """A copy with dotted parameters replaced: {"skin.modulus_factor": 300.0,
        "gel.chi": ChiModel(...), "site.gel_volume_m3": 1e-9}."""
        split = [key.partition(".") for key in values]
        for (section, _, name), key in zip(split, values):
            if section not in ("gel", "skin", "site") or (section == "site" and name != "gel_volume_m3"):
                raise ValueError(f"a BlisterModel has no parameter {key!r}")
        gel, skin, site = ({name: values[f"{s}.{name}"] for s, _, name in split if s == section}
                           for section in ("gel", "skin", "site"))
        return replace(self, gel=replace(self.gel, **gel), skin=replace(self.skin, **skin), **site)

    def value(self, key):
        """The value of a dotted parameter, as :meth:`with_values` names it."""
        section, _, name = key.partition(".")
        return getattr(self if section == "site" else getattr(self, section), name)


def swelling_reference(model, rho):
    """J_s [-] per crosslink density ``rho`` [mol/m^3] (vectorised)."""
    return model.gel.swollen_ratio(rho)


def critical_point(model, curve, rho, T):
    """(V_c [m^3], P_c [Pa], v_d [-], mu [Pa]) of the resisting curve (vectorised)."""
    return model.skin.critical(curve, rho, T)


def resisting_pressure(model, curve, V, rho, T, v_d=None):
    """P(V) [Pa] along monotone inflation, with delamination (vectorised)."""
    return model.skin.resisting_pressure(curve, V, rho, T, v_d)


def forcing_pressure(model, V_star, rho, T, J_s):
    """P_g [Pa] at reduced volume V* = V/V_g (eq. 1 at J = J_s (1 - V*))."""
    return model.gel.forcing_pressure(V_star, rho, T, J_s)


def beta(model, curve, rho, T, J_s=None):
    """(beta, V_c, P_c): beta = P_g(V_c/V_g) / P_c (Sec. 3.2), vectorised."""
    J_s = swelling_reference(model, rho) if J_s is None else J_s
    V_c, P_c, _, _ = critical_point(model, curve, rho, T)
    V_star_c = V_c / model.gel_volume_m3
    P_gc = np.where(V_star_c < 1.0 - 1.0 / J_s, forcing_pressure(model, V_star_c, rho, T, J_s), -np.inf)
    return P_gc / P_c, V_c, P_c


def _volume_samples(vs_max, n):
    """Sample points in (0, vs_max], dense near 0 where P ~ V^3 rises fast."""
    u = np.concatenate([np.geomspace(1e-6, 1e-2, n // 4, endpoint=False), np.linspace(1e-2, 1.0, n - n // 4)])
    return u[:, None] * np.ravel(vs_max)[None, :]


def _difference(model, curve, vs, rho, T, J_s, v_d):
    return (forcing_pressure(model, vs, rho, T, J_s)
            - resisting_pressure(model, curve, vs * model.gel_volume_m3, rho, T, v_d))


def _first_zero(grid, d, difference, iterations):
    """First zero of D along the samples (axis 0), refined by bisection in its bracket.

    ``d`` holds D on ``grid`` [samples, points]; ``difference(vs)`` evaluates D
    at one V* per point. Where D never falls to zero, the last sample is used.
    """
    samples = grid.shape[0]
    cols = np.arange(grid.shape[1])
    first = np.argmax(d <= 0, axis=0)
    first = np.where(np.any(d <= 0, axis=0), first, samples - 1)
    hi = grid[first, cols]
    lo = np.where(first > 0, grid[np.maximum(first - 1, 0), cols], 0.0)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        pos = difference(mid) > 0
        lo, hi = np.where(pos, mid, lo), np.where(pos, hi, mid)
    return 0.5 * (lo + hi)


def _flat(model, rho, T, J_s):
    rho, T = np.broadcast_arrays(np.asarray(rho, float), np.asarray(T, float))
    shape = rho.shape
    J_s = (swelling_reference(model, rho) if J_s is None else np.broadcast_to(J_s, shape))
    return shape, rho.ravel(), T.ravel(), np.ravel(J_s)


def reached_equilibrium(model, curve, rho, T, J_s=None, samples=400, iterations=50):
    """V* where a blister inflated quasi-statically from zero comes to rest (vectorised).

    The first zero of D = P_g - P from V* = 0 (sampled, then bisection, all
    points at once). Returns (V*_eq, inflated) with inflated = V*_eq past the
    critical volume V*_c: the blister went through its instability.
    """
    shape, rho, T, J_s = _flat(model, rho, T, J_s)
    vs_max = (1.0 - 1.0 / J_s) * (1 - 1e-9)
    V_c, _, v_d, _ = critical_point(model, curve, rho, T)
    grid = _volume_samples(vs_max, samples)                       # [samples, points]
    v_eq = _first_zero(grid, _difference(model, curve, grid, rho, T, J_s, v_d),
                       lambda vs: _difference(model, curve, vs, rho, T, J_s, v_d), iterations)
    return v_eq.reshape(shape), (v_eq > V_c / model.gel_volume_m3).reshape(shape)


def inflation_ratio(model, curve, rho, T, J_s=None, samples=400):
    """gamma = min over V* <= V*_c of P_g / P: > 1 iff quasi-static inflation passes V*_c.

    Equal to the paper's beta when P_g falls and P rises with V* (then the
    minimum sits at V*_c); it differs where the gel's pressure rises as it
    shrinks (inside the spinodal of the Cai-Suo model, or past the volume
    transition of the paper's chi).
    """
    shape, rho, T, J_s = _flat(model, rho, T, J_s)
    V_c, _, v_d, _ = critical_point(model, curve, rho, T)
    vs_c = V_c / model.gel_volume_m3
    feasible = vs_c < 1.0 - 1.0 / J_s
    grid = _volume_samples(np.minimum(vs_c, (1.0 - 1.0 / J_s) * (1 - 1e-9)), samples)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = forcing_pressure(model, grid, rho, T, J_s) / resisting_pressure(
            model, curve, grid * model.gel_volume_m3, rho, T, v_d)
    gamma = np.where(feasible, np.min(ratio, axis=0), -np.inf)
    return gamma.reshape(shape)


def equilibria(model, curve, rho, T, samples=4000):
    """Every equilibrium of one blister at scalar ``rho``, ``T``: list of (V*, stable) (Fig. 5a).

    Stable where d(P_g - P)/dV* < 0: a small extra volume is pushed back.
    """
    from blistercli.physics.roots import brentq
    J_s = float(swelling_reference(model, rho)[0])
    vs_max = 1.0 - 1.0 / J_s
    grid = np.concatenate([np.geomspace(1e-8, 1e-2, samples // 4) * vs_max,
                           np.linspace(1e-2, 1 - 1e-9, samples) * vs_max])
    grid = np.unique(grid)
    v_d = critical_point(model, curve, rho, T)[2]

    def D(vs):
        return (forcing_pressure(model, vs, rho, T, J_s)
                - resisting_pressure(model, curve, vs * model.gel_volume_m3, rho, T, v_d))
    d = D(grid)
    out = []
    for i in np.nonzero(np.sign(d[:-1]) != np.sign(d[1:]))[0]:
        root = brentq(lambda x: float(D(x)), grid[i], grid[i + 1], xtol=1e-14)
        out.append((root, bool(d[i] > d[i + 1])))
    return out


def fit_eq5(rho, T, b):
    """Least-squares beta0, beta1 [mol/m^3], beta2 [mol/(m^3 K)] of eq. 5 and the RMS and
    max residual."""
    rho, T, b = (np.ravel(x) for x in np.broadcast_arrays(rho, T, b))
    ok = np.isfinite(b)
    A = np.column_stack([np.ones(ok.sum()), 1.0 / rho[ok], T[ok] / rho[ok]])
    coef, *_ = np.linalg.lstsq(A, b[ok], rcond=None)
    resid = b[ok] - A @ coef
    return coef, float(np.sqrt(np.mean(resid**2))), float(np.max(np.abs(resid)))


def _sampled_pressures(model, curve, rho_rel, T_K, rho, T, J_s, v_d, samples):
    """P_g and P on V* samples, shape [samples, points].

    Without delamination the resisting curve is mu(rho, T) times one curve of
    V*, and P_g = X(rho, J) T + Y(J) T^2: one evaluation per rho and per V*
    sample serves every temperature (a 200 x 200 grid in well under a second).
    Otherwise every point is evaluated on its own samples.
    """
    from blistercli.physics.gel import pressure_coefficients
    vs_max = (1.0 - 1.0 / J_s) * (1 - 1e-9)
    if np.any(np.isfinite(v_d)):
        grid = _volume_samples(vs_max, samples)
        return grid, forcing_pressure(model, grid, rho, T, J_s), resisting_pressure(
            model, curve, grid * model.gel_volume_m3, rho, T, v_d)
    mu = model.skin.shear_modulus(rho, T)
    n_r, n_t = len(rho_rel), len(T_K)
    vs = _volume_samples(np.array([vs_max.max()]), samples)[:, 0]            # [S]
    js = J_s.reshape(n_r, n_t)[:, 0]                                          # [n_r]
    J = np.maximum(js[:, None] * (1.0 - vs[None, :]), 1.0 + 1e-12)           # [n_r, S]
    X, Y = pressure_coefficients(J, np.asarray(rho_rel, float)[:, None] * RHO0,
                                 model.gel.chi, model.gel.elastic_prefactor)
    t = np.asarray(T_K, float)
    Pg = X[:, None, :] * t[None, :, None] + Y[:, None, :] * t[None, :, None] ** 2   # [n_r, n_t, S]
    shape_p = curve.pressure_and_slope(vs * model.gel_volume_m3 / model.skin.R0_m**3)[0]
    P = (mu.reshape(n_r, n_t)[:, :, None] * (model.skin.H_m / model.skin.R0_m)) * shape_p[None, None, :]
    beyond = vs[None, None, :] >= vs_max.reshape(n_r, n_t)[:, :, None]
    Pg = np.where(beyond, -np.inf, Pg)                                        # past the dry state
    grid = np.broadcast_to(vs[:, None], (samples, rho.size))
    return grid, Pg.reshape(-1, samples).T, P.reshape(-1, samples).T


def phase_grid(model, curve, rho_rel, T_K, samples=160, iterations=36):
    """beta, reached V*, inflated and gamma on the grid [len(rho_rel), len(T_K)].

    One sampling of P_g and P in V* serves both the first zero of P_g - P
    (then bisection inside its bracket) and gamma = min P_g/P up to V*_c.
    """
    R, TT = np.meshgrid(np.asarray(rho_rel, float) * RHO0, np.asarray(T_K, float), indexing="ij")
    shape = R.shape
    rho, T = R.ravel(), TT.ravel()
    J_s = swelling_reference(model, rho)
    b, V_c, _ = beta(model, curve, rho, T, J_s)
    v_d = critical_point(model, curve, rho, T)[2]
    vs_max = (1.0 - 1.0 / J_s) * (1 - 1e-9)
    vs_c = V_c / model.gel_volume_m3
    grid, Pg, P = _sampled_pressures(model, curve, rho_rel, T_K, rho, T, J_s, v_d, samples)
    v_eq = _first_zero(grid, Pg - P, lambda vs: _difference(model, curve, vs, rho, T, J_s, v_d),
                       iterations)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where((grid <= vs_c) & (grid < vs_max), Pg / P, np.inf)
    at_c = forcing_pressure(model, np.minimum(vs_c, vs_max), rho, T, J_s) / resisting_pressure(
        model, curve, np.minimum(vs_c, vs_max) * model.gel_volume_m3, rho, T, v_d)
    gamma = np.where(vs_c < vs_max, np.minimum(np.min(ratio, axis=0), at_c), -np.inf)
    return (b.reshape(shape), v_eq.reshape(shape), (v_eq > vs_c).reshape(shape), gamma.reshape(shape))
