"""Flory-Rehner gel: eq. 1 by hand, equilibria to machine precision, both chi models."""
import numpy as np
import pytest

from blistercli.physics import gel
from blistercli.constants import GAS_CONSTANT, RHO0, WATER_MOLAR_VOLUME

PAPER, CAI_SUO = gel.CHI_MODELS["paper"], gel.CHI_MODELS["cai-suo"]


@pytest.mark.parametrize("J, T", [(2.0, 300.0), (10.0, 310.0), (1.3, 330.0)])
def test_eq1_by_hand(J, T):
    chi = -12.917 + 0.044959 * T
    rho = RHO0
    by_hand = (3 * rho * GAS_CONSTANT * T * (J ** (-1 / 3) - 1 / J)
               + GAS_CONSTANT * T / WATER_MOLAR_VOLUME * (np.log(1 - 1 / J) + 1 / J + chi / J**2))
    assert gel.gel_pressure(J, T, rho, PAPER, prefactor=3.0) == pytest.approx(by_hand, rel=1e-13)


@pytest.mark.parametrize("model", [PAPER, CAI_SUO])
def test_pressure_is_derivative_of_free_energy(model):
    J = np.array([1.2, 2.0, 7.0, 30.0])
    h = 1e-6 * J
    fd = (gel.free_energy(J + h, 310, RHO0, model) - gel.free_energy(J - h, 310, RHO0, model)) / (2 * h)
    np.testing.assert_allclose(gel.gel_pressure(J, 310, RHO0, model), fd, rtol=1e-6)


@pytest.mark.parametrize("model", [PAPER, CAI_SUO])
@pytest.mark.parametrize("T", [293.0, 305.0, 320.0])
def test_equilibria_satisfy_P_g_zero_to_machine_precision(model, T):
    scale = GAS_CONSTANT * T / WATER_MOLAR_VOLUME
    for J in gel.swelling_roots(T, RHO0, model):
        assert abs(gel.gel_pressure(J, T, RHO0, model)) < 1e-12 * scale


def test_cai_suo_has_three_roots_near_305K_and_picks_by_free_energy():
    roots = gel.swelling_roots(305.0, RHO0, CAI_SUO)
    assert roots.size == 3
    J = gel.swelling_equilibrium(305.0, RHO0, CAI_SUO)
    f = gel.free_energy(roots, 305.0, RHO0, CAI_SUO)
    assert J == roots[np.argmin(f)]
    assert J in (roots[0], roots[2])        # never the middle (unstable) root


def test_reduced_volume_transition():
    vs = gel.equilibrium_reduced_volume([300.0, 310.0, 320.0], RHO0, CAI_SUO)
    assert vs[0] < 0.5 < 0.97 < vs[1] < vs[2] < 0.99      # near 0.98 above the transition
    # volume falls more than ten-fold from 300 K to 310 K
    Js = [gel.swelling_equilibrium(T, RHO0, CAI_SUO) for T in (300.0, 310.0)]
    assert Js[0] / Js[1] > 10
    # the paper's first-order model: monotone V*(T), V* ~ 0.93 at 310 K
    vp = gel.equilibrium_reduced_volume([300.0, 310.0, 320.0], RHO0, PAPER)
    assert np.all(np.diff(vp) > 0) and vp[1] == pytest.approx(0.93, abs=0.01)


def test_chi_values_quoted_against_model():
    # the text quotes 0.51 and 0.92; chi0 + chi1 T gives these (docs/model.md, Sec. 1)
    assert PAPER.chi(300.0) == pytest.approx(0.5707, abs=1e-4)
    assert PAPER.chi(310.0) == pytest.approx(1.0203, abs=1e-4)
