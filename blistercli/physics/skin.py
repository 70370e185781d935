"""The dimensional skin over a defect: modulus, critical point and P-V curve [SI].

:class:`SkinParams` is the ``skin`` section of every config, resolved: its
modulus follows the case by a law of :data:`MODULUS_LAWS` (:func:`collapse_factor`)
or is given. At a
crosslink density and temperature it becomes a :class:`Skin` (R0, H, E, G0),
whose pressure is the master curve scaled by mu H / R0 (mu = E/3) with the neck
growing after delamination onset. Both wrap the plain functions of
:mod:`blistercli.physics.delamination`; every command computes a skin's critical
point through :func:`critical_point`, so the same case gives the same P_c.
"""
from dataclasses import dataclass

import numpy as np

from blistercli.constants import GAS_CONSTANT, T_COLLAPSE_REFERENCE
from blistercli.physics import delamination

# E = modulus_factor x 3 rho R T x law: "constant" is the paper's (Sec. 3.1, law = 1);
# "collapse" stiffens the skin as the gel it is made of collapses (docs/model.md)
MODULUS_LAWS = ("constant", "collapse")
SEMIDILUTE_EXPONENT = 9.0 / 4.0     # G ~ phi^(9/4), de Gennes' semidilute scaling
# the skin's strain energy (physics.membrane): the paper's neo-Hookean, or Gent's with a
# finite extensibility J_m (skin.extensibility)
MATERIALS = ("neo-hookean", "gent")
# Gent's own fit to rubber (Gent 1996, Rubber Chem. Technol. 69, 59): J_m = 97.2; the
# collapsed skin is read as a dense rubbery network (docs/model.md, "The Gent skin")
RUBBER_EXTENSIBILITY = 97.2
# The defaults: the physical skin (docs/model.md, "The Gent skin"): Gent's at rubber's J_m,
# the paper's own E = 3 rho R T and l/l_c, nothing fitted; moduli in a polymer's range,
# stretches below the lock, a count that settles. It meets no fewer of the statements than
# any skin within physical bounds (docs/paper-comparison.md). The paper's neo-Hookean skin,
# with its calibrations out of that range, is `skin.material: neo-hookean`. The config's
# defaults are these (config.sections).
DEFAULT_MODULUS_LAW = "constant"
DEFAULT_MATERIAL = "gent"
# the least J_m at which the clamped membrane keeps a pressure maximum (bisected on the
# master curve; tests/physics/test_gent.py), far above a free balloon's 18.2
CLAMPED_CRITICAL_EXTENSIBILITY = 70.7


def skin_modulus(rho, T):
    """Young's modulus E = 3 rho R T [Pa] for crosslinks ``rho`` [mol/m^3] at ``T`` [K]."""
    return 3.0 * rho * GAS_CONSTANT * T


def collapse_factor(gel, rho, T, exponent=SEMIDILUTE_EXPONENT, T_reference=T_COLLAPSE_REFERENCE):
    """(phi_eq(rho, T) / phi_eq(rho, T_reference))^exponent [-] (vectorised): how much
    stiffer than at ``T_reference`` [K] a skin of the gel ``gel`` (a physics.gel.Gel) is
    at ``T`` [K] and ``rho`` [mol/m^3], phi_eq being the gel's free-swelling polymer
    fraction (eq. 1 with P_g = 0)."""
    return (gel.polymer_fraction(T, rho) / gel.polymer_fraction(T_reference, rho)) ** exponent


def critical_point(curve, R0, H, mu, G0):
    """(V_c [m^3], P_c [Pa], v_d [-]) of skins with shear moduli ``mu`` [Pa] (vectorised).

    v_d = V_d/R0^3 is the delamination onset (inf: never); V_c, P_c the peak of the
    loading curve: the onset when it comes before the fixed-neck maximum.
    """
    v_d = delamination.onset_volume(curve, G0 / (np.asarray(mu, float) * H))
    v_c, p_c = delamination.peak(curve, v_d)
    return v_c * R0**3, p_c * mu * H / R0, v_d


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
                raise ValueError(f"skin {name} must be a positive finite number [SI], got {value}")
        if not (self.G0 >= 0):
            raise ValueError(f"adhesion energy G0 must be >= 0 [J/m^2], got {self.G0}")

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
        V_c, P_c, _ = critical_point(curve, self.R0, self.H, self.mu, self.G0)
        return float(V_c), float(P_c)

    def loading_curve(self, curve, V):
        """(P [Pa], neck radius [m]) along monotone inflation to volumes ``V`` [m^3]."""
        p0, n = delamination.loading_curve(curve, np.asarray(V, float) / self.R0**3, self.g0)
        return p0 * self.pressure_scale, n * self.R0


@dataclass(frozen=True)
class SkinParams:
    """The ``skin`` config section, resolved (docs/glossary.md).

    Parameters
    ----------
    R0_m : float              mean defect radius [m]
    H_m : float               skin thickness [m]
    G0_J_per_m2 : float       adhesion energy [J/m^2]; inf: never delaminates
    modulus_factor : float    E = modulus_factor x 3 rho R T x law of the case [-]
    E_Pa : float or None      a fixed Young's modulus [Pa]; overrides modulus_factor and the law
    modulus_law : str         one of MODULUS_LAWS
    collapse_exponent : float nu of the collapse law [-]
    material : str            one of MATERIALS: the strain energy
    extensibility : float     Gent's J_m [-] (read for the gent material only)
    gel : Gel or None         the gel the skin is made of (the collapse law reads its phi_eq);
                              a BlisterModel sets it to its own gel
    """

    R0_m: float
    H_m: float
    G0_J_per_m2: float
    modulus_factor: float
    E_Pa: float = None
    modulus_law: str = DEFAULT_MODULUS_LAW
    collapse_exponent: float = SEMIDILUTE_EXPONENT
    material: str = DEFAULT_MATERIAL
    extensibility: float = RUBBER_EXTENSIBILITY
    gel: object = None

    def __post_init__(self):
        if self.material not in MATERIALS:
            raise ValueError(f"material must be one of {MATERIALS}, got {self.material!r}")
        if self.material == "gent" and not (self.extensibility > 0 and np.isfinite(self.extensibility)):
            raise ValueError(f"the Gent extensibility J_m must be a positive finite number, got {self.extensibility}")
        if self.modulus_law not in MODULUS_LAWS:
            raise ValueError(f"modulus_law must be one of {MODULUS_LAWS}, got {self.modulus_law!r}")
        if self.modulus_law == "collapse" and self.E_Pa is None and self.gel is None:
            raise ValueError("the collapse law needs the gel the skin is made of (SkinParams.gel)")

    @property
    def jm(self):
        """Gent's J_m of this skin [-]; inf for the neo-Hookean material."""
        return float(self.extensibility) if self.material == "gent" else np.inf

    def describe(self):
        """The skin in words, as every figure titles it."""
        law = ("given E" if self.E_Pa is not None
               else f"{self.modulus_law} skin law, modulus factor {self.modulus_factor:g}")
        return (f"gent skin (J_m = {self.extensibility:g}), {law}" if self.material == "gent"
                else f"neo-Hookean skin, {law}")

    def curve_inputs(self):
        """The master curve's inputs (physics.master.master_inputs) for this skin's material."""
        from blistercli.physics.master import master_inputs
        return master_inputs(extensibility=self.jm)

    def check_curve(self, curve):
        """Refuse (ValueError: a caller's mistake, not the user's) a master curve of another
        strain energy than this skin's, so an injected curve never runs the wrong skin."""
        if not (curve.extensibility == self.jm or (np.isinf(curve.extensibility) and np.isinf(self.jm))):
            raise ValueError(f"the master curve given is for J_m = {curve.extensibility:g}, this skin's "
                             f"({self.material}) is {self.jm:g}: build it from skin.curve_inputs()")
        return curve

    def modulus(self, rho, T):
        """E [Pa] at crosslink density ``rho`` [mol/m^3] and ``T`` [K] (vectorised)."""
        if self.E_Pa is not None:
            return np.broadcast_to(float(self.E_Pa), np.broadcast(rho, T).shape) * 1.0
        rho, T = np.asarray(rho, float), np.asarray(T, float)
        E = self.modulus_factor * skin_modulus(rho, T)
        if self.modulus_law == "collapse":
            E = E * collapse_factor(self.gel, rho, T, self.collapse_exponent)
        return E

    def shear_modulus(self, rho, T):
        return self.modulus(rho, T) / 3.0

    def at(self, rho, T):
        """The :class:`Skin` of one case."""
        return Skin(self.R0_m, self.H_m, float(self.modulus(rho, T)), self.G0_J_per_m2)

    def critical(self, curve, rho, T):
        """(V_c [m^3], P_c [Pa], v_d [-], mu [Pa]) at ``rho``, ``T`` (vectorised)."""
        mu = self.shear_modulus(rho, T)
        V_c, P_c, v_d = critical_point(curve, self.R0_m, self.H_m, mu, self.G0_J_per_m2)
        return V_c, P_c, v_d, mu

    def resisting_pressure(self, curve, V, rho, T, v_d=None):
        """P(V) [Pa] along monotone inflation, with delamination (vectorised).

        ``v_d``: the onsets of :meth:`critical`, when already at hand (they depend on
        rho and T only; the phase diagram evaluates P many times per point).
        """
        mu = self.shear_modulus(rho, T)
        if v_d is None:
            v_d = delamination.onset_volume(curve, self.G0_J_per_m2 / (mu * self.H_m))
        v0 = np.maximum(V, 0.0) / self.R0_m**3
        with np.errstate(divide="ignore", invalid="ignore"):
            n = np.maximum(1.0, np.where(np.isfinite(v_d), np.cbrt(v0 / v_d), 1.0))
        return curve.pressure(v0 / n**3) / n * mu * self.H_m / self.R0_m
