"""Dimensional skin: P(V) [Pa, m^3] for a defect of radius R0 under a skin H, mu.

A thin class that only wraps the plain functions of :mod:`blistercli.delamination`
and :mod:`blistercli.master`; it holds no state beyond its inputs.
"""
from dataclasses import dataclass

import numpy as np

from . import delamination
from .constants import GAS_CONSTANT
from .errors import InputError


def skin_modulus(rho, T):
    """Young's modulus E = 3 rho R T [Pa] for crosslinks ``rho`` [mol/m^3] at ``T`` [K]."""
    return 3.0 * rho * GAS_CONSTANT * T


@dataclass(frozen=True)
class Skin:
    """Skin over one defect.

    Parameters
    ----------
    R0 : float   defect (initial neck) radius [m]
    H : float    skin reference thickness [m]
    E : float    skin Young's modulus [Pa]; shear modulus mu = E/3
    G0 : float   critical energy release rate [J/m^2]; inf: no delamination
    """

    R0: float
    H: float
    E: float
    G0: float

    def __post_init__(self):
        for name, value in (("R0", self.R0), ("H", self.H), ("E", self.E)):
            if not (np.isfinite(value) and value > 0):
                raise InputError(name, f"must be a positive finite number, got {value}",
                                 "give a value > 0 in SI units")
        if not (self.G0 >= 0):
            raise InputError("G0", f"must be >= 0, got {self.G0}", "give a non-negative adhesion energy")

    @property
    def mu(self):
        return self.E / 3.0

    @property
    def pressure_scale(self):
        """mu H / R0 [Pa]: p0 = 1."""
        return self.mu * self.H / self.R0

    @property
    def g0(self):
        return self.G0 / (self.mu * self.H)

    def onset(self, curve):
        """Delamination onset (V_d [m^3], P_d [Pa]); (inf, nan) if it never starts."""
        v_d = delamination.onset_volume(curve, self.g0)
        if not np.isfinite(v_d):
            return np.inf, np.nan
        return v_d * self.R0**3, float(curve.pressure(v_d)) * self.pressure_scale

    def critical(self, curve):
        """Peak of the loading curve (V_c [m^3], P_c [Pa])."""
        v_c, p_c = delamination.critical_point(curve, self.g0)
        return v_c * self.R0**3, p_c * self.pressure_scale

    def loading_curve(self, curve, V):
        """(P [Pa], neck radius [m]) along monotone inflation to volumes ``V`` [m^3]."""
        p0, n = delamination.loading_curve(curve, np.asarray(V, float) / self.R0**3, self.g0)
        return p0 * self.pressure_scale, n * self.R0
