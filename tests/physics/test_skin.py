"""The skin at fixed neck: spectral convergence, a second method, the small-deflection limit."""
import numpy as np
import pytest

from blistercli.physics import fixed_neck
from blistercli.errors import ConvergenceError
import energymin                      # the second method: energy minimisation at fixed volume
from foppl import hencky_constant


def _p(v, nodes, tol=1e-12):
    grid = fixed_neck.Grid.build(nodes)
    return fixed_neck.continuation(np.geomspace(1e-3, v, 40), grid, tol)[-1]


def test_chebyshev_nodes_differentiate_and_integrate_polynomials():
    x, D = fixed_neck.chebyshev_nodes(12)
    np.testing.assert_allclose(D @ x**5, 5 * x**4, atol=1e-11)
    w = fixed_neck.clenshaw_curtis_weights(12)
    assert w @ x**6 == pytest.approx(1 / 7, rel=1e-13)


@pytest.mark.parametrize("v", [0.3, 2.0, 50.0])
def test_spectral_convergence_in_nodes(v):
    """Error falls geometrically with N: log(error) against N has a negative slope."""
    ref = _p(v, 80).p
    nodes = [10, 14, 18, 22]
    err = np.array([abs(_p(v, n).p / ref - 1) for n in nodes])
    slope = np.polyfit(nodes, np.log(err), 1)[0]
    assert slope < -0.5            # at least a factor e every 2 nodes
    assert err[-1] < 1e-6


@pytest.mark.parametrize("v", [0.3, 1.0, 4.0])
def test_energy_minimisation_agrees_at_second_order(v):
    """Energy minimisation at fixed volume (P = dE/dV) converges to the collocation solution."""
    exact = _p(v, 40).p
    elements = [16, 32, 64]
    err = np.array([abs(energymin.minimise_at_volume(v, m)[0] / exact - 1) for m in elements])
    order = np.polyfit(np.log(elements), np.log(err), 1)[0]
    assert -2.3 < order < -1.7       # second-order method, observed
    assert err[-1] < 5e-4
    # Richardson extrapolation of the two finest meshes closes most of the gap
    p32, p64 = (energymin.minimise_at_volume(v, m)[0] for m in (32, 64))
    assert abs((4 * p64 - p32) / 3 / exact - 1) < err[-1] / 20


def test_foppl_reference_reproduces_hencky():
    # Hencky's constant for nu = 0.3 (0.653 after the classical correction; 0.662 in
    # Timoshenko's approximate treatment): the reference solver is right to ~1.5 %.
    assert hencky_constant(0.3) == pytest.approx(0.658, rel=0.015)


def test_small_deflection_limit_is_hencky():
    """w0/R -> K(1/2) (P R/(E H))^(1/3), with a correction that falls like v^2."""
    K = hencky_constant(0.5)
    grid = fixed_neck.Grid.build(40)
    vs = np.array([1e-3, 1e-2, 3e-2])
    dev = []
    for s in fixed_neck.continuation(vs, grid):
        _, z = s.profile()
        dev.append(z[0] / (s.p / 3.0) ** (1 / 3) / K - 1)   # E = 3 mu
    dev = np.abs(dev)
    assert dev[0] < 1e-6
    assert np.polyfit(np.log(vs), np.log(dev), 1)[0] == pytest.approx(2.0, abs=0.1)


def test_volume_constraint_and_boundary_conditions_hold():
    s = _p(5.0, 40)
    assert fixed_neck.volume(s.grid, s.a, s.b, s.psi) == pytest.approx(5.0, rel=1e-12)
    assert s.b[-1] == pytest.approx(1.0, abs=1e-12)
    assert s.psi[0] == pytest.approx(0.0, abs=1e-12)
    r, z = s.profile()
    assert r[-1] == pytest.approx(1.0) and z[-1] == pytest.approx(0.0, abs=1e-12)


def test_non_convergence_is_reported():
    with pytest.raises(ConvergenceError, match="did not converge"):
        fixed_neck.solve_at_volume(50.0, fixed_neck.Grid.build(20), max_iter=2)


def test_the_collapse_law_stiffens_the_skin_as_its_gel_collapses():
    """E = m 3 rho R T (phi_eq(T)/phi_eq(310 K))^nu: the constant law at 310 K and at nu = 0,
    stiffer above 310 K (the gel keeps collapsing), and a given E_Pa overrides any law."""
    from blistercli.config.ensemble import resolve
    from blistercli.constants import RHO0
    law = {"cases": [{"rho_rel": 1.0, "T_K": 320.0}]}

    def skin(**keys):
        return resolve(dict(law, skin={"modulus_factor": 100.0, **keys})).model.skin
    constant, collapse = skin(modulus_law="constant"), skin(modulus_law="collapse")
    flat = skin(modulus_law="collapse", collapse_exponent=0.0)
    fixed = skin(modulus_law="collapse", E_Pa=1e6, modulus_factor=None)
    T = np.array([310.0, 315.0, 320.0, 330.0])
    ratio = collapse.modulus(RHO0, T) / constant.modulus(RHO0, T)
    assert ratio[0] == pytest.approx(1.0, rel=1e-12) and np.all(np.diff(ratio) > 0) and ratio[-1] > 1.5
    np.testing.assert_allclose(flat.modulus(RHO0, T), constant.modulus(RHO0, T), rtol=1e-14)
    assert np.all(fixed.modulus(RHO0, T) == 1e6)
