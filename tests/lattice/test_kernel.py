"""The compiled kernels against the numpy/scipy code they replace."""
import numpy as np
import pytest
import scipy.sparse as sp

from blistercli import lattice
from blistercli.lattice import kernels as kernel
from blistercli.physics import gel
from blistercli.constants import GAS_CONSTANT, RHO0, WATER_MOLAR_VOLUME


def test_compiled_master_lookup_is_the_numpy_lookup(curve):
    """Same table, same formulas: inside, below and above the table."""
    rng = np.random.default_rng(0)
    x = np.concatenate([np.exp(rng.uniform(np.log(1e-5), np.log(5e3), 2000)), [curve.v[0], curve.v[-1]]])
    p, dp = np.empty_like(x), np.empty_like(x)
    s0, h, coef, k_hi = curve.lookup_table
    for i, xi in enumerate(x):                      # the compiled lookup site_pressures uses
        logp, dlog = kernel.master_log_eval(np.log(xi), s0, h, 1.0 / h, coef, k_hi)
        p[i] = np.exp(logp)
        dp[i] = p[i] / xi * dlog
    p_ref, dp_ref = curve.pressure_and_slope(x)
    np.testing.assert_allclose(p, p_ref, rtol=1e-13)
    np.testing.assert_allclose(dp, dp_ref, rtol=1e-12)


def test_vector_log_and_exp_are_within_an_ulp_of_libm():
    """kernel.vector_log / vector_exp (fdlibm's kernels, branch-free so that they
    vectorise) against numpy's, over the ranges site_pressures uses, in place."""
    rng = np.random.default_rng(0)
    x = np.concatenate([np.exp(rng.uniform(-690.0, 700.0, 20000)), rng.uniform(0.5, 2.0, 20000),
                        [1e-300, 0.5, 1.0, 2.0, np.sqrt(0.5), np.sqrt(2.0), 1.7976931348623157e308]])
    out = x.copy()
    kernel.vector_log(out, out, np.empty_like(x))
    ref = np.log(x)
    assert np.max(np.abs(out - ref) / np.spacing(np.maximum(np.abs(ref), 1e-300))) <= 1.0
    assert out[-5] == 0.0                                    # log 1
    y = np.concatenate([rng.uniform(kernel.EXP_FLOOR, kernel.EXP_CEILING, 20000),
                        rng.uniform(-1.0, 1.0, 20000), [0.0, -0.0, 1e-20, kernel.EXP_FLOOR]])
    out = y.copy()
    kernel.vector_exp(out, out, np.empty_like(y))
    ref = np.exp(y)
    assert np.max(np.abs(out - ref) / np.spacing(ref)) <= 1.0
    assert out[-4] == 1.0 and out[-3] == 1.0
    below = np.array([kernel.EXP_FLOOR - 1e-9, -745.0, -2000.0])
    kernel.vector_exp(below, below, np.empty(3))
    assert np.all(below == 0.0)                              # no power of two from a zero
    above = np.array([kernel.EXP_CEILING + 1e-9, 800.0, 1e300])
    kernel.vector_exp(above, above, np.empty(3))
    assert np.all(above == np.inf)                           # not a wrapped exponent


def test_compiled_site_pressures_are_the_master_curve_scaled(curve):
    """SiteModel.pressure (kernel.site_pressures: its own log, exp and coefficient table)
    against the numpy lookup, scaled per site, including empty and tiny sites."""
    rng = np.random.default_rng(2)
    n = 400
    radii = rng.uniform(0.7, 1.3, n)
    model = lattice.SiteModel(curve, curve.v_at_max, curve.p_max, np.inf, radii)
    v = np.exp(rng.uniform(np.log(1e-6), np.log(500.0), n))
    v[:3] = 0.0, 1e-200, 1e-120
    p, dp, grown = model.pressure(v, np.ones(n))
    v0 = v * curve.v_at_max / radii**3
    P, dP = curve.pressure_and_slope(v0)
    np.testing.assert_allclose(p, P / (radii * curve.p_max), rtol=1e-13, atol=1e-300)
    np.testing.assert_allclose(dp, dP * curve.v_at_max / radii**3 / (radii * curve.p_max), rtol=1e-12,
                               atol=1e-300)
    assert p[0] == 0.0 and dp[0] == 0.0 and np.all(grown == 1.0)
    v[3:5] = np.nan, np.inf                                  # a diverged Newton iterate
    p, dp, _ = model.pressure(v, np.ones(n))
    assert np.all(np.isnan(p[3:5])) and np.all(np.isfinite(p[5:]))


@pytest.mark.parametrize("model_name", ["paper", "cai-suo"])
def test_compiled_gel_pressure_is_eq1_with_its_exact_slope(model_name):
    model, c, rho, T, J_s, P_c = gel.CHI_MODELS[model_name], 3.0, 1.3 * RHO0, 318.0, 9.0, 2.0e5
    terms = (J_s, c * rho * GAS_CONSTANT * T, GAS_CONSTANT * T / WATER_MOLAR_VOLUME,
             model.a0 + model.b0 * T, model.a1 + model.b1 * T, P_c)
    for V_star in (0.0, 0.2, 0.5, 0.8):
        pg, dpg = kernel.gel_pressure(V_star, *terms)
        J = J_s * (1 - V_star)
        assert pg == pytest.approx(float(gel.gel_pressure(J, T, rho, model, c)) / P_c, rel=1e-12)
        h = 1e-6
        fd = (gel.gel_pressure(J_s * (1 - V_star - h), T, rho, model, c)
              - gel.gel_pressure(J_s * (1 - V_star + h), T, rho, model, c)) / (2 * h * P_c)
        assert dpg == pytest.approx(float(fd), rel=1e-6)


def test_gel_pressure_past_the_dry_state_is_its_tangent():
    """Beyond the cap near J = 1 the pressure continues along its tangent, with that
    slope: a flat cap let Newton accept states past dryness (V* ran off to 1e7)."""
    model, rho, T, J_s, P_c = gel.CHI_MODELS["paper"], 0.3 * RHO0, 340.0, 11.8, 2.0e5
    terms = (J_s, 3.0 * rho * GAS_CONSTANT * T, GAS_CONSTANT * T / WATER_MOLAR_VOLUME,
             model.a0 + model.b0 * T, model.a1 + model.b1 * T, P_c)
    V_cap = 1.0 - (1.0 + 1e-6) / J_s
    p_cap, slope = kernel.gel_pressure(V_cap - 1e-12, *terms)   # just inside eq. 1
    for dV in (1e-9, 1e-3, 0.1):
        p, s = kernel.gel_pressure(V_cap + dV, *terms)
        assert s == pytest.approx(slope, rel=1e-4)           # (eq. 1's slope varies as 1/(J - 1))
        assert p == pytest.approx(p_cap + slope * dV, rel=1e-4)
    assert slope < 0                                         # drying further sucks water back


@pytest.mark.parametrize("n_side, w", [(2, 1.0), (3, 1.0), (5, 1.0), (20, 1.0), (20, 2 ** -0.5)])
def test_refactorisation_and_solves_match_a_direct_solve(n_side, w):
    """Indefinite slopes (sites past their peak) and the rank-one gel term included."""
    rng = np.random.default_rng(n_side)
    K = lattice.neighbour_matrix(n_side, w)
    n = K.shape[0]
    net, lu = lattice.factor_workspace(K)
    for c, s in ((0.3, 0.0), (2.0, 0.7), (0.05, -1.5)):
        dp, dq = rng.uniform(-1.0, 1.0, n), rng.uniform(-1.0, 0.0, n)
        assert kernel.factor(c, dp, dq, net, lu)
        b, out = rng.standard_normal(n), np.empty(n)
        kernel.solve(lu, s, b, out, net)
        A = np.eye(n) - c * (K.toarray() @ np.diag(dp) + np.diag(dq) + s * np.ones((n, n)))
        np.testing.assert_allclose(out, np.linalg.solve(A, b), rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("n_side", [2, 5, 20])
def test_supernodes_are_runs_of_one_pattern_and_their_updates_land_on_their_entries(n_side):
    """network.supernode_analysis against the definitions, column by column."""
    analysis = lattice.symbolic_analysis(lattice.neighbour_matrix(n_side))
    Lp, Li = analysis.Lp, analysis.Li
    start, Rp, Ri, Wpos, Woff = analysis.supernodes
    n = Lp.size - 1
    assert start[0] == 0 and start[-1] == n and np.all(np.diff(start) > 0)
    row_of = Li                                  # row and column of each stored entry of L
    col_of = np.repeat(np.arange(n), np.diff(Lp))
    for S in range(start.size - 1):
        s0, s1 = start[S], start[S + 1]
        rows = Li[Lp[s1 - 1] + 1:Lp[s1]]
        np.testing.assert_array_equal(Ri[Rp[S]:Rp[S + 1]], rows)
        for k in range(s0, s1):                  # one pattern below the block's diagonal
            np.testing.assert_array_equal(Li[Lp[k]:Lp[k + 1]], np.r_[np.arange(k, s1), rows])
        at = Wpos[Woff[S]:Woff[S + 1]]           # (rows[r], rows[c]) for c, then r >= c
        c, r = np.nonzero(np.triu(np.ones((rows.size, rows.size), bool)))
        np.testing.assert_array_equal(row_of[at], rows[r])
        np.testing.assert_array_equal(col_of[at], rows[c])


def test_the_row_scaling_by_the_slopes_costs_no_accuracy():
    """kernel.factor factorises D (I - c K D); with slopes over 13 decades and both signs
    (big blisters: ~0; small sites: stiff; past the peak: negative) the solves still agree
    with LAPACK's pivoted LU to round-off times the condition number (up to ~1e8 here)."""
    K = lattice.neighbour_matrix(20)
    n = K.shape[0]
    net, lu = lattice.factor_workspace(K)
    rng = np.random.default_rng(1)
    for _ in range(8):
        dp = 10 ** rng.uniform(-9, 4, n) * np.where(rng.random(n) < 0.2, -1.0, 1.0)
        c = 10 ** rng.uniform(-3, 1.5)
        assert kernel.factor(c, dp, np.zeros(n), net, lu)
        b, out = rng.standard_normal(n), np.empty(n)
        kernel.solve(lu, 0.0, b, out, net)
        A = np.eye(n) - c * K.toarray() @ np.diag(dp)
        exact = np.linalg.solve(A, b)
        assert np.linalg.norm(out - exact) <= 1e-15 * np.linalg.cond(A) * np.linalg.norm(exact) * 100


def test_an_unsymmetric_neighbour_matrix_is_refused():
    K = sp.csc_matrix(np.array([[-1.0, 1.0], [0.5, -0.5]]))
    with pytest.raises(ValueError, match="symmetric"):
        lattice.symbolic_analysis(K)


def test_a_zero_slope_is_floored_so_the_symmetrised_matrix_keeps_its_rows():
    """kernel.factor scales rows by the slopes; exact zeros (an empty lattice) and
    denormal ones are floored at SLOPE_FLOOR / (c max |K| column sum), a change of at
    most that in I - c J: the solve stays within it of the exact one."""
    K = lattice.neighbour_matrix(5)
    n = K.shape[0]
    net, lu = lattice.factor_workspace(K)
    rng = np.random.default_rng(4)
    dp = rng.uniform(-1.0, 1.0, n)
    dp[::3] = 0.0
    dp[1::7] = 1e-310
    dq = rng.uniform(-1.0, 0.0, n)
    for c in (1e-6, 0.3, 50.0):
        assert kernel.factor(c, dp, dq, net, lu)
        b, out = rng.standard_normal(n), np.empty(n)
        kernel.solve(lu, 0.0, b, out, net)
        A = np.eye(n) - c * (K.toarray() @ np.diag(dp) + np.diag(dq))
        np.testing.assert_allclose(out, np.linalg.solve(A, b), rtol=1e-9, atol=1e-11)


def test_large_lattice_factorisation_matches_a_sparse_direct_solve():
    """N = 80 (240k nonzeros in L, supernodes up to a few hundred columns), with
    the exactly-zero slopes of an empty lattice too."""
    from scipy.sparse.linalg import spsolve
    K = lattice.neighbour_matrix(80)
    n = K.shape[0]
    net, lu = lattice.factor_workspace(K)
    rng = np.random.default_rng(8)
    for dp in (rng.uniform(-1.0, 1.0, n), np.zeros(n)):
        dq = rng.uniform(-1.0, 0.0, n)
        assert kernel.factor(0.4, dp, dq, net, lu)
        b, out = rng.standard_normal(n), np.empty(n)
        kernel.solve(lu, 0.0, b, out, net)
        A = (sp.identity(n) - 0.4 * (K @ sp.diags(dp) + sp.diags(dq))).tocsc()
        np.testing.assert_allclose(out, spsolve(A, b), rtol=1e-9, atol=1e-12)


def test_a_vanishing_pivot_is_reported_not_divided_by():
    K = sp.csc_matrix(np.array([[-1.0, 1.0], [1.0, -1.0]]))
    net, lu = lattice.factor_workspace(K)
    # I - c K diag(dp) with c dp = -1/2 on both sites: [[1/2, 1/2], [1/2, 1/2]], singular
    assert not kernel.factor(1.0, np.array([-0.5, -0.5]), np.zeros(2), net, lu)
    assert lu.memory[0] == 0.0            # no factorisation is kept


def test_lu_patterns_hold_every_jacobian_of_a_large_lattice():
    """The analysis must find all the fill. scipy's factors leave out entries that
    are exactly zero; a probe with small off-diagonals (1e-3) let fill underflow
    to zero at N = 200 and lost 106 entries of L."""
    from scipy.sparse.linalg import splu
    N = 200
    K = lattice.neighbour_matrix(N)
    n = K.shape[0]
    net, lu = lattice.factor_workspace(K)
    Lp, Li = lu.Lp, lu.Li
    rng = np.random.default_rng(5)
    A = (sp.identity(n) - 0.7 * (K @ sp.diags(rng.uniform(0.05, 1.0, n)))).tocsc()
    L = splu(A, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True}).L.tocsc()
    L.sort_indices()
    ours = np.repeat(np.arange(n), np.diff(Lp)) * n + Li
    theirs = np.repeat(np.arange(n), np.diff(L.indptr)) * n + L.indices
    assert theirs.size == ours.size and np.array_equal(np.sort(theirs), ours)


def test_newton_leaves_no_site_above_a_third_of_its_error_tolerance(curve):
    """Beside a big blister, a test on the largest volume alone would accept the
    small sites with Newton errors 8.7x their own error tolerance, here with a stale
    factorisation; their stage f (from the stage equation, error over c) then polluted
    TR-BDF2's error estimate. The cap per site (kernel.newton) keeps them below 0.3 of it."""
    n_side, rtol = 5, 1e-3
    atol = 0.1 * rtol
    n = n_side**2
    K = lattice.neighbour_matrix(n_side)
    radii = np.random.default_rng(3).uniform(0.9, 1.1, n)
    model = lattice.SiteModel(curve, curve.v_at_max, curve.p_max, np.inf, radii)
    v0 = np.full(n, 0.3)
    v0[12] = 120.0                                           # one blister of 120 V_c
    site, feed = model.kernel_args, lattice.Feed(alpha=0.1).kernel_args
    c = 0.5                                                  # a backward-Euler stage of 0.5 tau
    solutions = []
    for tol in (0.01 * rtol, 1e-15):                         # the default, and converged
        net, lu = lattice.factor_workspace(K)
        state = tuple(np.zeros(n) for _ in range(7))
        v = v0.copy()
        kernel.rhs(v, np.ones(n), site, net, feed, *state[:5])
        kernel.factor(0.35 * c, state[2], state[3], net, lu)   # factorised at another step
        lu.memory[1] = 1e-3                                     # and the last call converged fast
        ok, _ = kernel.newton(v, c, v0, np.ones(n), tol, atol / rtol, 30, 2.0, site, net, feed,
                              lu, state, np.zeros(5, np.int64))
        assert ok
        solutions.append(v)
    v, converged = solutions
    scaled = np.abs(v - converged) / (rtol * np.abs(converged) + atol)
    assert scaled.max() <= 0.3


_CHAIN = sp.csc_matrix(np.array([[-1.0, 1, 0, 0], [1, -3, 2, 0], [0, 2, -2.5, 0.5], [0, 0, 0.5, -0.5]]))


@pytest.mark.parametrize("K", [lattice.neighbour_matrix(2), lattice.neighbour_matrix(5, 2**-0.5),
                               lattice.pair_matrix(0.7), _CHAIN], ids=["2x2", "5x5-geometric", "pair",
                                                                       "chain"])
def test_right_hand_side_is_K_p_plus_the_influx(curve, K):
    """kernel.rhs multiplies by K from its padded rows (network._padded_rows); the chain's
    rows differ in length, so its shorter ones are padded."""
    n = K.shape[0]
    rng = np.random.default_rng(1)
    model = lattice.SiteModel(curve, curve.v_at_max, curve.p_max, np.inf, rng.uniform(0.8, 1.2, n))
    v, neck = rng.uniform(0.1, 5.0, n), np.ones(n)
    net, _ = lattice.factor_workspace(K)
    f, p, dp, dq, grown = (np.zeros(n) for _ in range(5))
    kernel.rhs(v, neck, model.kernel_args, net, lattice.Feed(alpha=0.4).kernel_args, f, p, dp, dq, grown)
    np.testing.assert_allclose(f, K @ model.pressure(v, neck)[0] + 0.4, rtol=1e-13, atol=1e-15)
