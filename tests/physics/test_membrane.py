"""Constitutive law: one strain energy gives every tension; the spherical balloon."""
import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from balloon import sphere_pressure

from blistercli.physics import membrane


@pytest.mark.parametrize("ls, lp", [(1.0, 1.0), (1.3, 0.9), (2.5, 1.7), (4.0, 1.0)])
def test_tensions_are_derivatives_of_the_strain_energy(ls, lp):
    h = 1e-6
    t_s, t_phi = membrane.nominal_tensions(ls, lp)
    dW_s = (membrane.strain_energy(ls + h, lp) - membrane.strain_energy(ls - h, lp)) / (2 * h)
    dW_p = (membrane.strain_energy(ls, lp + h) - membrane.strain_energy(ls, lp - h)) / (2 * h)
    assert t_s == pytest.approx(dW_s, rel=1e-8, abs=1e-10)
    assert t_phi == pytest.approx(dW_p, rel=1e-8, abs=1e-10)


def test_spherical_balloon_pressure_is_dE_dV():
    """P = dE/dV for a sphere of reference radius 1: E = 4 pi W(l, l), V = 4/3 pi l^3."""
    lam = np.linspace(1.05, 4.0, 50)
    h = 1e-6
    dE = 4 * np.pi * (membrane.strain_energy(lam + h, lam + h) - membrane.strain_energy(lam - h, lam - h))
    dV = 4 / 3 * np.pi * ((lam + h) ** 3 - (lam - h) ** 3)
    np.testing.assert_allclose(dE / dV, sphere_pressure(lam), rtol=1e-7)


def test_spherical_balloon_maximum_at_seventh_root():
    res = minimize_scalar(lambda l: -sphere_pressure(l), bounds=(1.0, 3.0),
                          method="bounded", options={"xatol": 1e-12})
    assert res.x == pytest.approx(7 ** (1 / 6), rel=1e-6)


def test_energy_release_rate_small_strain_and_sign():
    # g ~ 4 e (1 - cos theta) + 2 e^2 for small strain e
    e, theta = 1e-4, 0.3
    g = membrane.energy_release_rate(1 + e, theta)
    assert g == pytest.approx(4 * e * (1 - np.cos(theta)) + 2 * e**2, rel=1e-3)
    # an overhanging neck peels harder than a flat one
    assert membrane.energy_release_rate(1.2, 2.0) > membrane.energy_release_rate(1.2, 0.5)
