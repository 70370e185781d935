"""Flory-Rehner gel: free energy, pressure P_g (eq. 1) and swelling equilibria.

Free energy per unit *dry* volume [J/m^3], swelling ratio J = V/V_dry >= 1,
polymer fraction phi = 1/J:

    f(J) = f_el(J) + f_mix(J)
    f_el  = c rho R T [ (3/2)(J^(2/3) - 1) - ln J ]         (neo-Hookean network)
    f_mix = (R T / v) [ (J - 1) ln(1 - 1/J) + chi(T, phi) (1 - 1/J) ]

and the gel pressure is P_g = df/dJ (positive: the gel wants to expel water).
With a constant chi this is the paper's eq. 1; with a chi that depends on phi
(Cai & Suo 2011) the derivative carries the extra term chi'(phi)
(docs/model.md). The elastic prefactor c is explicit: c = 1 is standard
Flory-Rehner (rho R T), c = 3 is the paper's E = 3 rho R T.

Plain functions of (J, T, rho, chi model, c); :class:`Gel` only bundles a
resolved choice of those and the swollen reference state.
"""
import functools
from dataclasses import dataclass

import numpy as np

from blistercli.constants import GAS_CONSTANT, RHO0, T_PREPARATION, WATER_MOLAR_VOLUME
from blistercli.errors import ConvergenceError


@dataclass(frozen=True)
class ChiModel:
    """chi(T, phi) = (a0 + b0 T) + (a1 + b1 T) phi, the Flory-Huggins parameter [-]."""

    name: str
    a0: float
    b0: float       # [1/K]
    a1: float = 0.0
    b1: float = 0.0  # [1/K]

    def chi(self, T, phi=0.0):
        return (self.a0 + self.b0 * T) + (self.a1 + self.b1 * T) * phi

    def chi_slope(self, T):
        """d chi / d phi [-]."""
        return self.a1 + self.b1 * T


CHI_MODELS = {
    # Sec. 2.1: first-order chi = chi0 + chi1 T
    "paper": ChiModel("paper", -12.917, 0.044959),
    # Cai & Suo (2011): chi also depends on the polymer fraction
    "cai-suo": ChiModel("cai-suo", -12.947, 0.04496, 17.92, -0.0569),
}
ELASTIC_PREFACTORS = {"paper": 3.0, "flory": 1.0}
# the swollen reference J_s: one as-prepared gel (rho0's) for every rho, or each rho's own
REFERENCE_SWELLINGS = ("rho0", "per-rho")


def elastic_pressure(J, T, rho, prefactor=1.0):
    """P_e = c rho R T (J^(-1/3) - 1/J) [Pa]; ``rho`` [mol/m^3], ``T`` [K]."""
    J = np.asarray(J, float)
    return prefactor * rho * GAS_CONSTANT * T * (J ** (-1.0 / 3.0) - 1.0 / J)


def osmotic_pressure(J, T, model):
    """pi = d f_mix / dJ [Pa] (eq. 1 for constant chi; with chi(phi) the derivative's extra term).

    (R T / v) [ ln(1 - phi) + phi + chi phi^2 - chi'(phi) (1 - phi) phi^2 ].
    """
    J = np.asarray(J, float)
    phi = 1.0 / J
    chi = model.chi(T, phi)
    bracket = np.log1p(-phi) + phi + chi * phi**2 - model.chi_slope(T) * (1.0 - phi) * phi**2
    return GAS_CONSTANT * T / WATER_MOLAR_VOLUME * bracket


def gel_pressure(J, T, rho, model, prefactor=1.0):
    """P_g = P_e + pi [Pa] at swelling ratio ``J`` [-] (eq. 1)."""
    return elastic_pressure(J, T, rho, prefactor) + osmotic_pressure(J, T, model)


def pressure_coefficients(J, rho, model, prefactor=1.0):
    """(X, Y) with P_g = X T + Y T^2 [Pa/K, Pa/K^2] at fixed J.

    chi is linear in T for both models, so at fixed J the gel pressure is a
    quadratic in T with no constant term; grids over T reuse one evaluation.
    """
    J = np.asarray(J, float)
    phi = 1.0 / J
    A = (np.log1p(-phi) + phi + (model.a0 + model.a1 * phi) * phi**2 - model.a1 * (1.0 - phi) * phi**2)
    B = (model.b0 + model.b1 * phi) * phi**2 - model.b1 * (1.0 - phi) * phi**2
    X = GAS_CONSTANT * (prefactor * rho * (J ** (-1.0 / 3.0) - phi) + A / WATER_MOLAR_VOLUME)
    return X, GAS_CONSTANT * B / WATER_MOLAR_VOLUME


def free_energy(J, T, rho, model, prefactor=1.0):
    """f = f_el + f_mix per unit dry volume [J/m^3]; its J-derivative is P_g."""
    J = np.asarray(J, float)
    phi = 1.0 / J
    f_el = prefactor * rho * GAS_CONSTANT * T * (1.5 * (J ** (2.0 / 3.0) - 1.0) - np.log(J))
    f_mix = GAS_CONSTANT * T / WATER_MOLAR_VOLUME * (
        (J - 1.0) * np.log1p(-phi) + model.chi(T, phi) * (1.0 - phi))
    return f_el + f_mix


def swelling_roots(T, rho, model, prefactor=1.0, J_max=1e4, samples=4000):
    """All swelling ratios with P_g = 0, ascending [-].

    Brackets sign changes on a log grid in J, then refines each with Brent's
    method to machine precision. The Cai-Suo model has three roots near 305 K.
    """
    from blistercli.physics.roots import brentq
    J = np.geomspace(1.0 + 1e-9, J_max, samples)
    P = gel_pressure(J, T, rho, model, prefactor)
    idx = np.nonzero(np.sign(P[:-1]) != np.sign(P[1:]))[0]
    f = lambda j: float(gel_pressure(j, T, rho, model, prefactor))
    return np.array([brentq(f, J[i], J[i + 1], xtol=1e-15, rtol=4 * np.finfo(float).eps)
                     for i in idx])


def swelling_equilibrium(T, rho, model, prefactor=1.0):
    """Stable swelling ratio J_eq [-]: the root of P_g with the lowest free energy."""
    roots = swelling_roots(T, rho, model, prefactor)
    if roots.size == 0:
        raise ConvergenceError(f"no swelling equilibrium found at T={T} K, rho={rho} mol/m^3")
    return float(roots[np.argmin(free_energy(roots, T, rho, model, prefactor))])


def reduced_volume(J, J_s):
    """V* = 1 - J / J_s: the fraction of the swollen volume lost as water [-]."""
    return 1.0 - np.asarray(J, float) / J_s


def equilibrium_reduced_volume(T, rho, model, prefactor=1.0, T_ref=T_PREPARATION):
    """V*(T) of a free gel, relative to its swelling at ``T_ref`` [-] (Fig. 2)."""
    J_s = swelling_equilibrium(T_ref, rho, model, prefactor)
    T = np.atleast_1d(np.asarray(T, float))
    out = np.array([reduced_volume(swelling_equilibrium(t, rho, model, prefactor), J_s) for t in T])
    return out if out.size > 1 else float(out[0])


@dataclass(frozen=True)
class Gel:
    """A resolved gel model: the chi model, the elastic prefactor and the swollen state.

    Parameters
    ----------
    chi : ChiModel
    elastic_prefactor : float
        c in P_e = c rho R T (J^(-1/3) - 1/J) [-].
    T_ref_K : float
        Temperature of the swollen reference state [K]: J_s is the equilibrium there.
    reference_swelling : str
        ``"rho0"``: one as-prepared J_s (rho0's) for every crosslink density;
        ``"per-rho"``: each gel's own equilibrium at T_ref.
    """

    chi: ChiModel
    elastic_prefactor: float
    T_ref_K: float = T_PREPARATION
    reference_swelling: str = "rho0"

    def pressure(self, J, T, rho):
        """P_g [Pa] at swelling ratio ``J`` [-], ``T`` [K], ``rho`` [mol/m^3] (eq. 1)."""
        return gel_pressure(J, T, rho, self.chi, self.elastic_prefactor)

    def swollen_ratio(self, rho):
        """J_s [-] for crosslink densities ``rho`` [mol/m^3] (vectorised)."""
        rho = np.atleast_1d(np.asarray(rho, float))
        if self.reference_swelling == "rho0":
            rho = np.full_like(rho, RHO0)
        uniq, inv = np.unique(rho, return_inverse=True)
        js = np.array([self._swollen(float(r)) for r in uniq])
        return js[inv].reshape(rho.shape)

    @functools.lru_cache(maxsize=64)
    def _swollen(self, rho):
        return swelling_equilibrium(self.T_ref_K, rho, self.chi, self.elastic_prefactor)

    def polymer_fraction(self, T, rho):
        """phi_eq = 1/J_eq of a free gel at ``T`` [K] and ``rho`` [mol/m^3] (vectorised) [-]."""
        T, rho = np.broadcast_arrays(np.asarray(T, float), np.asarray(rho, float))
        pairs, inv = np.unique(np.stack([T.ravel(), rho.ravel()], axis=1), axis=0, return_inverse=True)
        phi = np.array([self._polymer_fraction(float(t), float(r)) for t, r in pairs])
        return phi[np.ravel(inv)].reshape(T.shape)

    @functools.lru_cache(maxsize=4096)
    def _polymer_fraction(self, T, rho):
        return 1.0 / swelling_equilibrium(T, rho, self.chi, self.elastic_prefactor)

    def forcing_pressure(self, V_star, rho, T, J_s):
        """P_g [Pa] at reduced volume V* (J = J_s (1 - V*), floored just above dry)."""
        J = np.maximum(J_s * (1.0 - np.asarray(V_star, float)), 1.0 + 1e-12)
        return self.pressure(J, T, rho)

    def equilibrium_reduced_volume(self, T, rho):
        """V* of a free gel at ``T`` against its swollen state (Fig. 2) [-]."""
        return equilibrium_reduced_volume(T, rho, self.chi, self.elastic_prefactor, self.T_ref_K)

    def kernel_terms(self, rho, T, J_s, P_c):
        """(J_s, c rho R T, R T / v_w, chi0, chi1, P_c): eq. 1 at ``T`` with chi = chi0 + chi1 phi,
        as the compiled lattice takes it (lattice.kernel.gel_pressure), SI units."""
        return (float(J_s), self.elastic_prefactor * rho * GAS_CONSTANT * T,
                GAS_CONSTANT * T / WATER_MOLAR_VOLUME, self.chi.a0 + self.chi.b0 * T,
                self.chi.a1 + self.chi.b1 * T, float(P_c))
