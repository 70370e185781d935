"""The iterative linear solver (kernel.krylov_solve, MINRES) against the direct one."""
import numpy as np
import pytest

from blistercli import lattice
from blistercli.lattice import kernels as kernel
from blistercli.lattice.network import ITERATIVE_MIN_SITES, linear_solver_for


def _matrix(K, c, dp, dq, s):
    n = K.shape[0]
    return np.eye(n) - c * (K.toarray() @ np.diag(dp) + np.diag(dq) + s * np.ones((n, n)))


@pytest.mark.parametrize("n_side, w, side", [(3, 1.0, 3), (5, 1.0, 5), (5, 1.0, 0), (20, 2 ** -0.5, 20),
                                             (20, 2 ** -0.5, 0), (2, 1.0, 0)])
def test_minres_solves_the_newton_matrix_to_its_tolerance(n_side, w, side):
    """Indefinite slopes, the gel term and its rank-one coupling, with and without the
    stencil: the residual is within a few KRYLOV_RTOL of the right-hand side's."""
    rng = np.random.default_rng(n_side)
    K = lattice.neighbour_matrix(n_side, w)
    n = K.shape[0]
    net, lu = lattice.factor_workspace(K, lattice.iterative_analysis(K, side))
    for c, s in ((0.3, 0.0), (2.0, 0.7), (0.05, -1.5)):
        dp, dq = rng.uniform(-1.0, 1.0, n), rng.uniform(-1.0, 0.0, n)
        assert kernel.factor(c, dp, dq, net, lu)
        b, out = rng.standard_normal(n), np.empty(n)
        assert kernel.solve(lu, s, b, out, net)
        A = _matrix(K, c, dp, dq, s)
        exact = np.linalg.solve(A, b)
        assert np.linalg.norm(A @ out - b) <= 50 * kernel.KRYLOV_RTOL * np.linalg.norm(b)
        assert np.linalg.norm(out - exact) <= 50 * kernel.KRYLOV_RTOL * np.linalg.cond(A) * np.linalg.norm(exact)


def test_the_stencil_is_the_neighbour_matrix():
    """K's stencil and its rows give the same solve: the same iterations, and solutions
    apart by round-off grown over those iterations (well inside the solve's tolerance)."""
    rng = np.random.default_rng(3)
    K = lattice.neighbour_matrix(7, 2 ** -0.5)
    n = K.shape[0]
    dp, dq, b = rng.uniform(-1.0, 1.0, n), rng.uniform(-1.0, 0.0, n), rng.standard_normal(n)
    outs, iterations = [], []
    for side in (7, 0):
        net, lu = lattice.factor_workspace(K, lattice.iterative_analysis(K, side))
        assert kernel.factor(0.4, dp, dq, net, lu)
        out = np.empty(n)
        assert kernel.solve(lu, 0.0, b, out, net)
        outs.append(out)
        iterations.append(lu.memory[3])
    assert iterations[0] == iterations[1]
    np.testing.assert_allclose(outs[0], outs[1], rtol=1e-3 * kernel.KRYLOV_RTOL * iterations[0])


def test_a_solve_that_does_not_converge_says_so():
    """Half the sites past their peak with c |p'| near 1/8, where I - c J's diagonal
    vanishes: MINRES stops at KRYLOV_MAX_ITER and reports it."""
    K = lattice.neighbour_matrix(40)
    n = K.shape[0]
    net, lu = lattice.factor_workspace(K, lattice.iterative_analysis(K, 40))
    dp = np.random.default_rng(0).uniform(-1.0, 1.0, n)
    assert kernel.factor(1.0, dp, np.zeros(n), net, lu)
    before = lu.memory[3]
    assert not kernel.solve(lu, 0.0, np.random.default_rng(1).standard_normal(n), np.empty(n), net)
    assert lu.memory[3] - before == kernel.KRYLOV_MAX_ITER


def test_a_stencil_must_fit_the_lattice():
    with pytest.raises(ValueError, match="side"):
        lattice.iterative_analysis(lattice.neighbour_matrix(4), 5)


@pytest.mark.parametrize("feed", ["alpha", "darcy"])
def test_both_solvers_integrate_a_lattice_alike(feed, curve):
    """Same steps, Newton iterations and count; volumes within 1e-6 of the largest."""
    n_side = 12
    r = lattice.draw_radii(np.random.default_rng(5), n_side**2, 0.1)
    model = lattice.SiteModel(curve, curve.v_at_max, curve.p_max, np.inf, r)
    K = lattice.neighbour_matrix(n_side)
    if feed == "alpha":
        f, t_end = lattice.Feed(alpha=1.0), 20.0
    else:
        gel_terms = (10.0, 1e6, 1.4e8, 0.5, 0.0, 1e6)
        f, t_end = lattice.Feed(l_over_lc=0.5, vc_over_vs=0.002, gel=gel_terms), 50.0
    runs = {ls: lattice.integrate(model, K, f, t_end=t_end, rtol=1e-4, method="bdf", linear_solver=ls, stall_fraction=1e-3)
            for ls in ("direct", "iterative")}
    d, it = runs["direct"], runs["iterative"]
    assert it.linear_iterations > 0 and d.linear_iterations == 0
    assert (it.steps, it.newton_iterations) == (d.steps, d.newton_iterations)
    crit = model.critical_volume()
    assert np.array_equal(it.v > crit, d.v > crit)
    assert np.abs(it.v - d.v).max() <= 1e-6 * d.v.max()


def test_auto_picks_by_size_and_the_config_records_it():
    from blistercli.config import ensemble as config
    assert linear_solver_for(ITERATIVE_MIN_SITES - 1) == "direct"
    assert linear_solver_for(ITERATIVE_MIN_SITES) == "iterative"
    assert linear_solver_for(4, "iterative") == "iterative"
    with pytest.raises(ValueError):
        linear_solver_for(4, "lu")
    cfg = config.resolve({"alpha": [1.0], "lattice": {"sites": 100}})
    assert cfg.integrator.linear_solver == "iterative"
    cfg = config.resolve({"alpha": [1.0], "integrator": {"linear_solver": "iterative"}})
    assert cfg.integrator.linear_solver == "iterative"
    assert config.resolve({"alpha": [1.0]}).integrator.linear_solver == "direct"
