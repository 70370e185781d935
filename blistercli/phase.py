"""Single-blister equilibrium, beta(rho, T) and the inflation boundary (eqs. 5-6, Figs. 5-6).

A blister over one defect is fed by a gel volume V_g. Its water comes from the
gel, so at blister volume V the gel has lost V* = V / V_g of its swollen
volume, J = J_s (1 - V*), and pushes with the forcing pressure
P_g(J_s (1 - V*)) (eq. 1). The skin resists with P(V) from the master curve
with delamination. The critical point (V_c, P_c) is the peak of the resisting
curve; beta = P_g(V_c / V_g) / P_c (Sec. 3.2): beta > 1 and the blister goes
through its instability and inflates. Everything here is vectorised over
(rho, T), with one master curve for the whole grid: no ODE solve per point.
"""
from dataclasses import dataclass, replace

import numpy as np
from scipy.interpolate import PchipInterpolator
from scipy.optimize import brentq
from scipy.stats import norm

from . import gel
from .constants import CALIBRATED, GAS_CONSTANT, RHO0, SKIN_THICKNESS


@dataclass(frozen=True)
class PhaseParams:
    """Parameters of the single-blister problem (SI units).

    skin_modulus_factor m: the skin's Young's modulus is E = m 3 rho R T (the
    paper's E = 3 rho k_B T has m = 1; the skin is a collapsed, denser layer).
    gel_volume_m3: V_g, the gel that feeds one defect (NOTES note 8).
    """

    chi_model: str = CALIBRATED["chi_model"]
    elastic_prefactor: str = CALIBRATED["elastic_prefactor"]
    T_ref_K: float = CALIBRATED["T_ref_K"]
    R0_m: float = CALIBRATED["R0_m"]
    H_m: float = SKIN_THICKNESS
    G0_J_per_m2: float = CALIBRATED["G0_J_per_m2"]
    skin_modulus_factor: float = CALIBRATED["skin_modulus_factor"]
    gel_volume_m3: float = CALIBRATED["gel_volume_m3"]
    reference_swelling: str = CALIBRATED["reference_swelling"]   # J_s of each rho, or "rho0": one J_s for all

    @property
    def model(self):
        return gel.chi_model(self.chi_model)

    @property
    def prefactor(self):
        return gel.ELASTIC_PREFACTORS[self.elastic_prefactor]


def swelling_reference(params, rho):
    """J_s [-] at the preparation temperature, per crosslink density (vectorised)."""
    rho = np.atleast_1d(np.asarray(rho, float))
    if params.reference_swelling == "rho0":
        rho = np.full_like(rho, RHO0)
    uniq, inv = np.unique(rho, return_inverse=True)
    js = np.array([gel.swelling_equilibrium(params.T_ref_K, r, params.model, params.prefactor)
                   for r in uniq])
    return js[inv].reshape(rho.shape)


class OnsetInverse:
    """v_d(g0) for many g0 at once: the inverse of the monotone g(v) of the master curve."""

    def __init__(self, curve):
        self.curve = curve
        self._inv = PchipInterpolator(np.log(curve.g), np.log(curve.v))
        self.g_max = float(curve.g[-1])

    def __call__(self, g0):
        g0 = np.asarray(g0, float)
        lg = np.log(np.clip(g0, self.curve.g[0], self.g_max))
        v = np.exp(self._inv(lg))
        v = np.where(g0 < self.curve.g[0], self.curve.v[0] * (np.maximum(g0, 0) / self.curve.g[0]) ** 0.25, v)
        return np.where(g0 >= self.g_max, np.inf, v)


def critical_point(params, curve, rho, T, onset=None):
    """(V_c [m^3], P_c [Pa], v_d [-], mu [Pa]) of the resisting curve, vectorised over rho, T."""
    onset = onset or OnsetInverse(curve)
    mu = params.skin_modulus_factor * rho * GAS_CONSTANT * T     # E/3
    g0 = params.G0_J_per_m2 / (mu * params.H_m)
    v_d = onset(g0)
    early = v_d < curve.v_at_max
    v_c = np.where(early, v_d, curve.v_at_max)
    p_c = np.where(early, curve.pressure(np.where(early, v_d, 1.0)), curve.p_max)
    return v_c * params.R0_m**3, p_c * mu * params.H_m / params.R0_m, v_d, mu


def resisting_pressure(params, curve, V, rho, T, onset=None):
    """P(V) [Pa] along monotone inflation, with delamination (vectorised)."""
    _, _, v_d, mu = critical_point(params, curve, rho, T, onset)
    v0 = np.maximum(V, 0.0) / params.R0_m**3
    n = np.maximum(1.0, np.cbrt(v0 / v_d))
    return curve.pressure(v0 / n**3) / n * mu * params.H_m / params.R0_m


def forcing_pressure(params, V_star, rho, T, J_s):
    """P_g [Pa] at reduced volume V* = V/V_g (eq. 1 at J = J_s (1 - V*))."""
    J = np.maximum(J_s * (1.0 - V_star), 1.0 + 1e-12)
    return gel.gel_pressure(J, T, rho, params.model, params.prefactor)


def beta(params, curve, rho, T, J_s=None, onset=None):
    """beta = P_g(V_c/V_g) / P_c (Sec. 3.2), with V_c, P_c; vectorised."""
    J_s = swelling_reference(params, rho) if J_s is None else J_s
    V_c, P_c, _, _ = critical_point(params, curve, rho, T, onset)
    V_star_c = V_c / params.gel_volume_m3
    P_gc = np.where(V_star_c < 1.0 - 1.0 / J_s, forcing_pressure(params, V_star_c, rho, T, J_s), -np.inf)
    return P_gc / P_c, V_c, P_c


def _volume_samples(vs_max, n):
    """Sample points in (0, vs_max], dense near 0 where P ~ V^3 rises fast."""
    u = np.concatenate([np.geomspace(1e-6, 1e-2, n // 4, endpoint=False), np.linspace(1e-2, 1.0, n - n // 4)])
    return u[:, None] * np.ravel(vs_max)[None, :]


def _difference(params, curve, vs, rho, T, J_s, onset):
    return (forcing_pressure(params, vs, rho, T, J_s)
            - resisting_pressure(params, curve, vs * params.gel_volume_m3, rho, T, onset))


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


def reached_equilibrium(params, curve, rho, T, J_s=None, onset=None, samples=400, iterations=50):
    """V* where a blister inflated quasi-statically from zero comes to rest (vectorised).

    The first zero of D = P_g - P from V* = 0 (sampled, then bisection, all
    grid points at once). Returns (V*_eq, inflated) with inflated = V*_eq past
    the critical volume V*_c: the blister went through its instability.
    """
    rho, T = np.broadcast_arrays(np.asarray(rho, float), np.asarray(T, float))
    shape = rho.shape
    rho, T = rho.ravel(), T.ravel()
    J_s = (swelling_reference(params, rho) if J_s is None else np.broadcast_to(J_s, shape)).ravel()
    onset = onset or OnsetInverse(curve)
    vs_max = (1.0 - 1.0 / J_s) * (1 - 1e-9)
    V_c = critical_point(params, curve, rho, T, onset)[0]
    grid = _volume_samples(vs_max, samples)                       # [samples, points]
    v_eq = _first_zero(grid, _difference(params, curve, grid, rho, T, J_s, onset),
                       lambda vs: _difference(params, curve, vs, rho, T, J_s, onset), iterations)
    return v_eq.reshape(shape), (v_eq > V_c / params.gel_volume_m3).reshape(shape)


def inflation_ratio(params, curve, rho, T, J_s=None, onset=None, samples=400):
    """gamma = min over V* <= V*_c of P_g / P: > 1 iff quasi-static inflation passes V*_c.

    Equal to the paper's beta when P_g falls and P rises with V* (then the
    minimum sits at V*_c); it differs where the gel's pressure rises as it
    shrinks (inside the spinodal of the Cai-Suo model).
    """
    rho, T = np.broadcast_arrays(np.asarray(rho, float), np.asarray(T, float))
    shape = rho.shape
    rho, T = rho.ravel(), T.ravel()
    J_s = (swelling_reference(params, rho) if J_s is None else np.broadcast_to(J_s, shape)).ravel()
    onset = onset or OnsetInverse(curve)
    V_c = critical_point(params, curve, rho, T, onset)[0]
    vs_c = V_c / params.gel_volume_m3
    feasible = vs_c < 1.0 - 1.0 / J_s
    grid = _volume_samples(np.minimum(vs_c, (1.0 - 1.0 / J_s) * (1 - 1e-9)), samples)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = forcing_pressure(params, grid, rho, T, J_s) / resisting_pressure(
            params, curve, grid * params.gel_volume_m3, rho, T, onset)
    gamma = np.where(feasible, np.min(ratio, axis=0), -np.inf)
    return gamma.reshape(shape)


def equilibria(params, curve, rho, T, samples=4000):
    """Every equilibrium of one blister: list of (V*, stable) (Fig. 5a).

    Stable where d(P_g - P)/dV* < 0: a small extra volume is pushed back.
    """
    J_s = float(swelling_reference(params, rho)[0]) if np.ndim(rho) == 0 else None
    vs_max = 1.0 - 1.0 / J_s
    grid = np.concatenate([np.geomspace(1e-8, 1e-2, samples // 4) * vs_max,
                           np.linspace(1e-2, 1 - 1e-9, samples) * vs_max])
    grid = np.unique(grid)

    def D(vs):
        return (forcing_pressure(params, vs, rho, T, J_s)
                - resisting_pressure(params, curve, vs * params.gel_volume_m3, rho, T))
    d = D(grid)
    out = []
    for i in np.nonzero(np.sign(d[:-1]) != np.sign(d[1:]))[0]:
        root = brentq(lambda x: float(D(x)), grid[i], grid[i + 1], xtol=1e-14)
        out.append((root, bool(d[i] > d[i + 1])))
    return out


def fit_eq5(rho, T, b):
    """Least-squares beta0, beta1 [mol/m^3], beta2 [mol/(m^3 K)] of eq. 5 and the RMS residual."""
    rho, T, b = (np.ravel(x) for x in np.broadcast_arrays(rho, T, b))
    ok = np.isfinite(b)
    A = np.column_stack([np.ones(ok.sum()), 1.0 / rho[ok], T[ok] / rho[ok]])
    coef, *_ = np.linalg.lstsq(A, b[ok], rcond=None)
    resid = b[ok] - A @ coef
    return coef, float(np.sqrt(np.mean(resid**2))), float(np.max(np.abs(resid)))


def boundary(params, curve, T_values, rho_range=(0.05 * RHO0, 20 * RHO0), onset=None,
             criterion="gamma"):
    """rho_c(T) [mol/m^3] where the criterion = 1; nan where it does not cross.

    ``criterion``: "gamma" (one blister), "beta" (the paper's) or "lattice"
    (gamma_L of the median largest defect of the default lattice).
    """
    onset = onset or OnsetInverse(curve)
    out = []
    for T in np.atleast_1d(T_values):
        if criterion == "beta":
            f = lambda lr: float(np.ravel(beta(params, curve, np.exp(lr), T, onset=onset)[0])[0]) - 1.0
        elif criterion == "lattice":
            radii = representative_radii(QUANTILE_INFLATES)
            f = lambda lr: float(lattice_inflation_ratio(params, curve, np.exp(lr), T, radii, onset)) - 1.0
        else:
            f = lambda lr: float(np.ravel(inflation_ratio(params, curve, np.exp(lr), T, onset=onset))[0]) - 1.0
        a, b = np.log(rho_range[0]), np.log(rho_range[1])
        fa, fb = f(a), f(b)
        out.append(np.exp(brentq(f, a, b, xtol=1e-12)) if np.sign(fa) != np.sign(fb) else np.nan)
    return np.array(out)


def _sampled_pressures(params, curve, rho_rel, T_K, rho, T, J_s, onset, samples):
    """P_g and P on V* samples, shape [samples, points].

    Without delamination the resisting curve is mu(rho, T) times one curve of
    V*, and P_g = X(rho, J) T + Y(J) T^2: one evaluation per rho and per V*
    sample serves every temperature (the 200 x 200 grid in well under 1 s).
    Otherwise every point is evaluated on its own samples.
    """
    vs_max = (1.0 - 1.0 / J_s) * (1 - 1e-9)
    mu = params.skin_modulus_factor * rho * GAS_CONSTANT * T
    no_peel = not np.any(np.isfinite(onset(params.G0_J_per_m2 / (mu * params.H_m))))
    if not no_peel:
        grid = _volume_samples(vs_max, samples)
        return grid, forcing_pressure(params, grid, rho, T, J_s), resisting_pressure(
            params, curve, grid * params.gel_volume_m3, rho, T, onset)
    n_r, n_t = len(rho_rel), len(T_K)
    vs = _volume_samples(np.array([vs_max.max()]), samples)[:, 0]            # [S]
    js = J_s.reshape(n_r, n_t)[:, 0]                                          # [n_r]
    J = np.maximum(js[:, None] * (1.0 - vs[None, :]), 1.0 + 1e-12)           # [n_r, S]
    X, Y = gel.pressure_coefficients(J, np.asarray(rho_rel, float)[:, None] * RHO0,
                                     params.model, params.prefactor)
    t = np.asarray(T_K, float)
    Pg = X[:, None, :] * t[None, :, None] + Y[:, None, :] * t[None, :, None] ** 2   # [n_r, n_t, S]
    shape_p = curve.pressure_and_slope(vs * params.gel_volume_m3 / params.R0_m**3)[0]
    P = (mu.reshape(n_r, n_t)[:, :, None] * (params.H_m / params.R0_m)) * shape_p[None, None, :]
    beyond = vs[None, None, :] >= vs_max.reshape(n_r, n_t)[:, :, None]
    Pg = np.where(beyond, -np.inf, Pg)                                        # past the dry state
    grid = np.broadcast_to(vs[:, None], (samples, rho.size))
    return grid, Pg.reshape(-1, samples).T, P.reshape(-1, samples).T


def phase_grid(params, curve, rho_rel, T_K, samples=160, iterations=36):
    """beta, reached V*, inflated and gamma on the grid [len(rho_rel), len(T_K)].

    One sampling of P_g and P in V* serves both the first zero of P_g - P
    (then bisection inside its bracket) and gamma = min P_g/P up to V*_c.
    """
    R, TT = np.meshgrid(np.asarray(rho_rel, float) * RHO0, np.asarray(T_K, float), indexing="ij")
    shape = R.shape
    rho, T = R.ravel(), TT.ravel()
    J_s = swelling_reference(params, rho)
    onset = OnsetInverse(curve)
    b, V_c, _ = beta(params, curve, rho, T, J_s, onset)
    vs_max = (1.0 - 1.0 / J_s) * (1 - 1e-9)
    vs_c = V_c / params.gel_volume_m3
    grid, Pg, P = _sampled_pressures(params, curve, rho_rel, T_K, rho, T, J_s, onset, samples)
    v_eq = _first_zero(grid, Pg - P, lambda vs: _difference(params, curve, vs, rho, T, J_s, onset),
                       iterations)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where((grid <= vs_c) & (grid < vs_max), Pg / P, np.inf)
    at_c = forcing_pressure(params, np.minimum(vs_c, vs_max), rho, T, J_s) / resisting_pressure(
        params, curve, np.minimum(vs_c, vs_max) * params.gel_volume_m3, rho, T, onset)
    gamma = np.where(vs_c < vs_max, np.minimum(np.min(ratio, axis=0), at_c), -np.inf)
    return (b.reshape(shape), v_eq.reshape(shape), (v_eq > vs_c).reshape(shape), gamma.reshape(shape))


# ------------------------------------------------------------------ the lattice's first blister
#
# In the lattice (eqs. 7, 9) all sites share one gel, so the single-blister
# V* = V/V_g does not bound a site's water: what decides whether any blister
# appears is the first site to pass its peak, the largest defect. In the
# quasi-static limit every site sits at the gel's pressure P; site I (radius
# r_I R0) holds V_I(P) on its rising branch, the gel has lost
# V* = mean(V_I)/V_g, and the largest defect peaks at P_c / r_max. So
#
#     gamma_L = min over P <= P_c / r_max of P_g(V*(P)) / P
#
# is > 1 iff quasi-static filling takes the largest defect through its peak
# (tests/test_results.py checks it against the integrated lattice).

LATTICE_SITES = 400          # the default 20 x 20 lattice (ensemble.LATTICE_SCHEMA)
LATTICE_SPREAD = 0.1         # std of R/R0 (Sec. 4)
# Largest of 400 radii: its median decides "blisters appear" (some replicate
# will have one at least that large), its 99.9 % quantile "no blister" (no
# replicate should have a larger one).
QUANTILE_INFLATES, QUANTILE_NONE = 0.5, 0.999


def largest_defect(quantile, n_sites=LATTICE_SITES, spread=LATTICE_SPREAD):
    """r_max [-] with P(max of n_sites radii Normal(1, spread) < r_max) = quantile."""
    return 1.0 + spread * norm.ppf(quantile ** (1.0 / n_sites))


def representative_radii(quantile, n_sites=LATTICE_SITES, spread=LATTICE_SPREAD, points=64):
    """Mid-quantile radii of Normal(1, spread) plus the largest at ``quantile`` [-]."""
    r = 1.0 + spread * norm.ppf((np.arange(points) + 0.5) / points)
    return np.append(r, largest_defect(quantile, n_sites, spread))


def lattice_inflation_ratio(params, curve, rho, T, radii, onset=None, samples=200):
    """gamma_L of the comment above, for sites of radii ``radii`` R0 (vectorised over rho, T)."""
    rho, T = np.broadcast_arrays(np.asarray(rho, float), np.asarray(T, float))
    shape = rho.shape
    rho, T = rho.ravel(), T.ravel()
    J_s = swelling_reference(params, rho)
    onset = onset or OnsetInverse(curve)
    V_c, P_c, _, mu = critical_point(params, curve, rho, T, onset)
    x_c = V_c / params.R0_m**3                        # the rising branch ends here (V/R^3)
    p_hat_c = P_c * params.R0_m / (mu * params.H_m)
    xs = np.geomspace(curve.v[0] * 1e-3, curve.v_at_max, 2000)
    log_x, log_p = np.log(xs), np.log(curve.pressure(xs))
    r = np.asarray(radii, float)
    u = np.linspace(0.0, 1.0, samples + 1)[1:]
    out = np.empty(rho.size)
    for j in range(rho.size):
        p_hat = u * p_hat_c[j] / r.max()                                      # common P R0/(mu H)
        x = np.minimum(np.exp(np.interp(np.log(p_hat[:, None] * r), log_p, log_x)), x_c[j])
        v_star = np.mean(r**3 * x, axis=1) * params.R0_m**3 / params.gel_volume_m3
        if v_star[-1] >= 1.0 - 1.0 / J_s[j]:
            out[j] = -np.inf                          # the gel dries before the first peak
            continue
        P_g = forcing_pressure(params, v_star, rho[j], T[j], J_s[j])
        out[j] = np.min(P_g / (p_hat * mu[j] * params.H_m / params.R0_m))
    return out.reshape(shape)


# Observations from the paper's experiments and Fig. 5a (rho_rel, T, blisters appear)
PAPER_OBSERVATIONS = tuple([(2.23, T, False) for T in (310.0, 320.0, 330.0)]
                           + [(r, T, True) for r in (0.54, 1.0) for T in (320.0, 330.0)]
                           + [(1.58, 330.0, True), (1.0, 310.0, False)])
# Read from the experiments too, but no parameter set of this model meets it
# together with the others under the lattice criterion (docs/model.md)
UNMET_OBSERVATIONS = ((1.58, 320.0, True),)
CRITERIA = ("lattice", "gamma")


def margins(params, curve, observations=PAPER_OBSERVATIONS, criterion="lattice"):
    """Signed log-margins: > 0 where the model agrees with an observation.

    ``criterion``: "lattice" (gamma_L of the lattice's largest defect, at the
    quantiles above) or "gamma" (one blister of radius R0 fed by V_g).
    """
    rho = np.array([o[0] for o in observations]) * RHO0
    T = np.array([o[1] for o in observations])
    want = np.array([o[2] for o in observations])
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        if criterion == "lattice":
            onset = OnsetInverse(curve)
            b = np.array([lattice_inflation_ratio(params, curve, r, t, representative_radii(
                QUANTILE_INFLATES if w else QUANTILE_NONE), onset)[()] for r, t, w in zip(rho, T, want)])
        else:
            b = inflation_ratio(params, curve, rho, T)
        lb = np.clip(np.log(np.where(b > 0, b, 1e-300)), -5.0, 5.0)   # beyond e^5 is just "sure"
    return np.where(want, lb, -lb)


# Physically sensible search box for calibration (log-uniform)
# (R0 >= 5 H keeps the skin thin against the defect: a membrane)
CALIBRATION_BOUNDS = {"gel_volume_m3": (1e-13, 1e-5), "skin_modulus_factor": (0.1, 1e3),
                      "R0_m": (1e-4, 5e-3)}


def calibrate(params, curve, observations=PAPER_OBSERVATIONS, fit=("skin_modulus_factor",),
              criterion="lattice"):
    """Fit the named parameters (log-scale) to maximise the worst margin.

    A coarse grid search then Nelder-Mead on -min(margins). Returns the new
    params and the margins; all margins > 0 means every observation is met.
    """
    from scipy.optimize import minimize
    def make(x):
        return replace(params, **{k: float(np.exp(v)) for k, v in zip(fit, x)})

    lo = np.log([CALIBRATION_BOUNDS[k][0] for k in fit])
    hi = np.log([CALIBRATION_BOUNDS[k][1] for k in fit])

    def cost(x):
        if np.any(x < lo) or np.any(x > hi):
            return 1e3
        m = margins(make(x), curve, observations, criterion)
        return -np.min(m) if np.all(np.isfinite(m)) else 1e3

    spans = [np.linspace(a, b, {1: 60, 2: 25}.get(len(fit), 13)) for a, b in zip(lo, hi)]
    grid = np.array(np.meshgrid(*spans, indexing="ij")).reshape(len(fit), -1).T
    best = min(grid, key=cost)
    res = minimize(cost, best, method="Nelder-Mead", options={"xatol": 1e-6, "fatol": 1e-9})
    out = make(res.x)
    return out, margins(out, curve, observations, criterion)
