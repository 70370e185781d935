"""Incompressible neo-Hookean membrane: strain energy, tensions, peel energy release rate.

Everything here is dimensionless: stretches are pure numbers, the strain energy
``W`` is per unit *reference* volume in units of the shear modulus ``mu`` [Pa],
nominal tensions ``t`` are per unit reference length in units of ``mu * H``
[N/m], and the energy release rate ``g`` is in units of ``mu * H`` [J/m^2].
All tensions derive from the one strain energy, so the energy release rate of
eq. 4 is consistent with the equilibrium equations (docs/model.md: the paper's
eq. 3 prefactor E h/6 and the bracket of its Delta Psi are read as typos).
"""
import numpy as np


def strain_energy(l_s, l_phi):
    """Neo-Hookean strain energy W / mu of an incompressible sheet.

    W = (mu/2) (l_s^2 + l_phi^2 + 1/(l_s l_phi)^2 - 3), with mu = E/3 the
    shear modulus, so E/6 is the paper's prefactor.
    """
    return 0.5 * (l_s**2 + l_phi**2 + 1.0 / (l_s * l_phi) ** 2 - 3.0)


def nominal_tensions(l_s, l_phi):
    """Nominal (per reference length) tensions t_s, t_phi in units of mu*H.

    t_s = H dW/dl_s and t_phi = H dW/dl_phi. True tensions (per current
    length) are t_s / l_phi and t_phi / l_s.
    """
    inv = 1.0 / (l_s * l_phi) ** 2
    return l_s - inv / l_s, l_phi - inv / l_phi


def tension_jacobian(l_s, l_phi):
    """Partial derivatives (dts/dls, dts/dlphi, dtphi/dls, dtphi/dlphi)."""
    inv = 1.0 / (l_s * l_phi) ** 2
    cross = 2.0 * inv / (l_s * l_phi)
    return 1.0 + 3.0 * inv / l_s**2, cross, cross, 1.0 + 3.0 * inv / l_phi**2


def energy_release_rate(l_s_neck, neck_angle):
    """Energy release rate g = G/(mu H) of peeling at the neck (eq. 4).

    Kendall's peel balance for a stretchable film, per unit reference area
    g = t_s (l_s - cos theta) - W(l_s, 1). The adhered skin
    is unstretched, so the hoop stretch at the neck is 1. ``neck_angle`` is
    the meridian angle theta [rad] between the free film and the substrate
    (0 for a flat blister, pi/2 for a hemisphere, above for overhangs).
    """
    t_s, _ = nominal_tensions(l_s_neck, 1.0)
    return t_s * (l_s_neck - np.cos(neck_angle)) - strain_energy(l_s_neck, 1.0)
