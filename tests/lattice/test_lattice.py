"""Lattice kernel: network symmetry, conservation, stability of backward Euler."""
import numpy as np
import pytest

from blistercli import lattice
from blistercli.physics import delamination


@pytest.fixture(scope="module")
def site_setup(curve):
    g0 = 0.0091
    v_d = delamination.onset_volume(curve, g0)
    v_c, p_c = delamination.critical_point(curve, g0)
    return curve, v_c, p_c, v_d


def _model(site_setup, n_side, spread=0.1, seed=0):
    curve, v_c, p_c, v_d = site_setup
    r = lattice.draw_radii(np.random.default_rng(seed), n_side**2, spread)
    return lattice.SiteModel(curve, v_c, p_c, v_d, r)


@pytest.mark.parametrize("n_side, w", [(2, 1.0), (5, 1.0), (6, 1 / np.sqrt(2))])
def test_network_is_symmetric_and_conservative(n_side, w):
    K = lattice.neighbour_matrix(n_side, w)
    assert abs(K - K.T).max() == 0
    np.testing.assert_allclose(np.asarray(K.sum(axis=0)).ravel(), 0, atol=1e-14)
    assert K.diagonal() == pytest.approx(np.full(n_side**2, -(4 + 4 * w)))


def test_radii_are_positive_with_the_requested_spread():
    r = lattice.draw_radii(np.random.default_rng(3), 20000, 0.1)
    assert r.min() > 0 and r.mean() == pytest.approx(1.0, abs=0.005)
    assert r.std() == pytest.approx(0.1, rel=0.03)
    assert np.all(lattice.draw_radii(np.random.default_rng(3), 50, 0.0) == 1.0)


def test_unit_critical_point_of_the_mean_defect(site_setup):
    model = _model(site_setup, 1, spread=0.0)
    p, dp, _ = model.pressure(np.array([1.0]), np.ones(1))
    assert p[0] == pytest.approx(1.0, rel=1e-9)


@pytest.mark.parametrize("method", lattice.METHODS)
@pytest.mark.parametrize("alpha", [0.3, 3.0])
def test_water_is_conserved_to_round_off(site_setup, alpha, method):
    model = _model(site_setup, 8)
    K = lattice.neighbour_matrix(8)
    res = lattice.integrate(model, K, lattice.Feed(alpha=alpha), t_end=10 / alpha, method=method, rtol=1e-3)
    total = 64 * 10.0
    assert res.v.sum() == pytest.approx(total, rel=1e-12)
    assert res.given == pytest.approx(total, rel=1e-12)
    assert np.all(res.v >= 0) and np.all(np.diff(res.history["injected"]) > 0)


@pytest.mark.parametrize("dt", [1e-3, 0.1, 10.0])
def test_backward_euler_far_beyond_explicit_limit(site_setup, dt):
    """Fixed steps up to ~1000x the explicit limit: no blow-up, no negative volume."""
    model = _model(site_setup, 6)
    K = lattice.neighbour_matrix(6)
    t_end = 2.0
    res = lattice.integrate(model, K, lattice.Feed(alpha=1.0), t_end=t_end, fixed_dt=dt,
                            method="backward-euler", rtol=1e-3)
    assert np.all(np.isfinite(res.v)) and np.all(res.v >= 0)
    assert res.v.sum() == pytest.approx(36 * t_end, rel=1e-10)


@pytest.mark.parametrize("method", lattice.METHODS)
def test_inflated_count_does_not_depend_on_the_tolerance(site_setup, method):
    """Over each method's range: bdf's low orders at rtol 1e-2 let the count drift (66
    against 62 here; 68 against 65 on another draw), so configs allow it rtol <= 1e-4."""
    model = _model(site_setup, 10, seed=5)
    K = lattice.neighbour_matrix(10)
    counts = []
    for rtol in (1e-4, 1e-5, 1e-6) if method == "bdf" else (1e-2, 1e-3, 1e-4):
        res = lattice.integrate(model, K, lattice.Feed(alpha=1.0), t_end=20.0, rtol=rtol, method=method)
        counts.append(int(np.sum(res.v > model.critical_volume())))
    assert max(counts) - min(counts) <= 2, counts


def _self_convergence(site_setup, method, rtols):
    model = _model(site_setup, 8, seed=4)
    K = lattice.neighbour_matrix(8)
    ref = lattice.integrate(model, K, lattice.Feed(alpha=1.0), t_end=10.0, rtol=1e-8,
                            method="tr-bdf2", newton_tol=1e-12)
    mask = ref.v > 0.1
    out = []
    for rtol in rtols:
        res = lattice.integrate(model, K, lattice.Feed(alpha=1.0), t_end=10.0, rtol=rtol, method=method)
        out.append((res.steps, np.max(np.abs(res.v[mask] / ref.v[mask] - 1))))
    return np.array(out)


def test_tr_bdf2_converges_at_second_order_and_beats_backward_euler(site_setup):
    """Error against steps: slope ~ -2 for TR-BDF2, ~ -1 for backward Euler (observed)."""
    tr = _self_convergence(site_setup, "tr-bdf2", [1e-3, 1e-4, 1e-5])
    be = _self_convergence(site_setup, "backward-euler", [1e-3, 1e-4, 1e-5])
    k_tr = np.polyfit(np.log(tr[:, 0]), np.log(tr[:, 1]), 1)[0]
    k_be = np.polyfit(np.log(be[:, 0]), np.log(be[:, 1]), 1)[0]
    assert k_tr < -1.5 and -1.5 < k_be < -0.5, (k_tr, k_be)
    assert tr[-1, 1] < be[-1, 1] / 10


def test_more_alpha_more_blisters(site_setup):
    model = _model(site_setup, 10, seed=2)
    K = lattice.neighbour_matrix(10)
    n = [int(np.sum(lattice.integrate(model, K, lattice.Feed(alpha=a), t_end=20 / a, method="tr-bdf2", rtol=1e-3).v
                    > model.critical_volume())) for a in (0.2, 1.0, 5.0)]
    assert n[0] < n[1] < n[2] and n[2] >= 95


def test_no_delamination_fast_path_matches_the_general_path(curve):
    r = lattice.draw_radii(np.random.default_rng(7), 36, 0.1)
    K = lattice.neighbour_matrix(6)
    fast = lattice.SiteModel(curve, curve.v_at_max, curve.p_max, np.inf, r)
    general = lattice.SiteModel(curve, curve.v_at_max, curve.p_max, 1e300, r)   # onset never reached
    a = lattice.integrate(fast, K, lattice.Feed(alpha=1.0), t_end=10.0, method="tr-bdf2", rtol=1e-3)
    b = lattice.integrate(general, K, lattice.Feed(alpha=1.0), t_end=10.0, method="tr-bdf2", rtol=1e-3)
    np.testing.assert_allclose(a.v, b.v, rtol=1e-9, atol=1e-11)


def _smooth_lattice(curve, seed, n_side):
    """(model, K, reference volumes, mask of sites above 0.1 V_c): no delamination, alpha =
    1 to t = 10, the reference by TR-BDF2 at rtol 1e-9."""
    r = lattice.draw_radii(np.random.default_rng(seed), n_side**2, 0.1)
    model = lattice.SiteModel(curve, curve.v_at_max, curve.p_max, np.inf, r)
    K = lattice.neighbour_matrix(n_side)
    ref = lattice.integrate(model, K, lattice.Feed(alpha=1.0), t_end=10.0, rtol=1e-9,
                            method="tr-bdf2", newton_tol=1e-13).v
    return model, K, ref, ref > 0.1


def test_bdf_beats_tr_bdf2_at_tight_tolerances_on_a_smooth_lattice(curve):
    """No delamination kink: the higher orders pay. Counted in Newton iterations (each a
    right-hand side and a pair of solves), not timed; measured ~7e-6 in 409 iterations
    against ~9e-5 in 1202 for TR-BDF2 at rtol 1e-5."""
    model, K, ref, mask = _smooth_lattice(curve, 4, 8)

    def run(method, rtol):
        res = lattice.integrate(model, K, lattice.Feed(alpha=1.0), t_end=10.0, rtol=rtol, method=method)
        return res.newton_iterations, np.max(np.abs(res.v[mask] / ref[mask] - 1))
    (it_bdf, e_bdf), (it_tr, e_tr) = run("bdf", 1e-5), run("tr-bdf2", 1e-5)
    assert e_bdf < e_tr and it_bdf < it_tr / 2
    assert run("bdf", 1e-6)[1] < run("bdf", 1e-4)[1] / 10       # it converges


def test_bdf_newton_tolerance_saves_iterations_not_accuracy(curve):
    """bdf's default Newton tolerance (lattice.BDF_NEWTON_TOL, 0.03 rtol) against the
    0.01 rtol of the other methods. One run's error moves by several times with a 1 % change
    of the first step (its marginal sites are ill-conditioned), so each side is the median
    over five first steps. Measured: 10 and 14 % fewer iterations, errors 0.95x and 1.4x."""
    model, K, ref, mask = _smooth_lattice(curve, 1, 10)

    def over_starts(rtol, newton_tol):
        its, errors = 0, []
        for f in (0.97, 0.99, 1.0, 1.01, 1.03):
            res = lattice.integrate(model, K, lattice.Feed(alpha=1.0), t_end=10.0, rtol=rtol,
                                    method="bdf", newton_tol=newton_tol, dt0=0.1 * f)
            its += res.newton_iterations
            errors.append(np.quantile(np.abs(res.v[mask] / ref[mask] - 1), 0.99))
        return its, np.median(errors)
    for rtol in (1e-4, 1e-5):
        (it_new, e_new), (it_old, e_old) = over_starts(rtol, None), over_starts(rtol, 0.01 * rtol)
        assert it_new < 0.93 * it_old
        assert e_new < 2.0 * e_old
