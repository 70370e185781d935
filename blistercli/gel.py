"""Flory-Rehner gel: free energy, pressure P_g (eq. 1) and swelling equilibria.

Free energy per unit *dry* volume [J/m^3], swelling ratio J = V/V_dry >= 1,
polymer fraction phi = 1/J:

    f(J) = f_el(J) + f_mix(J)
    f_el  = c rho R T [ (3/2)(J^(2/3) - 1) - ln J ]         (neo-Hookean network)
    f_mix = (R T / v) [ (J - 1) ln(1 - 1/J) + chi(T, phi) (1 - 1/J) ]

and the gel pressure is P_g = df/dJ (positive: the gel wants to expel water).
With a constant chi this is the paper's eq. 1; with a chi that depends on phi
(Cai & Suo) the derivative carries the extra term chi'(phi), NOTES note 5.
The elastic prefactor c is explicit: c = 1 is standard Flory-Rehner
(rho R T), c = 3 is the paper's E = 3 rho R T.
"""
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .constants import GAS_CONSTANT, T_PREPARATION, WATER_MOLAR_VOLUME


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
    # Cai & Suo (2011), NOTES note 5
    "cai-suo": ChiModel("cai-suo", -12.947, 0.04496, 17.92, -0.0569),
}
ELASTIC_PREFACTORS = {"flory": 1.0, "paper": 3.0}


def chi_model(name):
    try:
        return CHI_MODELS[name]
    except KeyError:
        from .errors import InputError
        raise InputError("chi_model", f"unknown model {name!r}",
                         f"use one of {', '.join(CHI_MODELS)}") from None


def elastic_pressure(J, T, rho, prefactor=1.0):
    """P_e = c rho R T (J^(-1/3) - 1/J) [Pa]; ``rho`` [mol/m^3], ``T`` [K]."""
    J = np.asarray(J, float)
    return prefactor * rho * GAS_CONSTANT * T * (J ** (-1.0 / 3.0) - 1.0 / J)


def osmotic_pressure(J, T, model):
    """pi = d f_mix / dJ [Pa] (eq. 1 for constant chi; NOTES note 5 otherwise).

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
        from .errors import ConvergenceError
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
