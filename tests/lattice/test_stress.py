"""Numerical stability at the edges of the documented input ranges."""
import numpy as np
import pytest

from blistercli import lattice
from blistercli.config import ensemble as config
from blistercli.workflows import ensemble
from blistercli.errors import ConvergenceError, InputError
from blistercli.physics import delamination


def _replicate(curve, raw, seed=1, setup_too=False):
    cfg = config.resolve(dict(raw, replicates=1))
    (setup,) = ensemble.case_setups(cfg, curve)
    out = ensemble.run_replicate(setup, cfg.lattice, cfg.integrator, cfg.read, curve, np.random.SeedSequence(seed))
    return (out, setup) if setup_too else out


def _sane(out):
    assert np.all(np.isfinite(out.v)) and np.all(out.v >= 0)
    assert np.all(np.isfinite(out.history.as_array()))


@pytest.mark.parametrize("rho_rel", [0.3, 3.0])
@pytest.mark.parametrize("T", [295.0, 340.0])
def test_extreme_rho_and_T(default_curve, rho_rel, T):
    out = _replicate(default_curve, {"lattice": {"sites": 4}, "cases": [{"rho_rel": rho_rel, "T_K": T}]})
    _sane(out)
    if not out.skipped:
        assert out.v_late.sum() == pytest.approx(out.given, rel=1e-9, abs=1e-12)
        # the gel cannot give more than its water: V* stays at or below the dry
        # state, up to the step tolerance (with a flat cap on eq. 1 it ran off to 1e7)
        cfg = config.resolve({"cases": [{"rho_rel": rho_rel, "T_K": T}]})
        (setup,) = ensemble.case_setups(cfg, default_curve)
        J_s = setup.J_s
        assert np.max(out.history.V_star) < 1.0 - 1.0 / J_s + cfg.integrator.rtol


@pytest.mark.parametrize("alpha", [1e-3, 1e3])
@pytest.mark.parametrize("spread", [0.0, 0.3])
def test_extreme_alpha_and_spread(default_curve, alpha, spread):
    out, setup = _replicate(default_curve, {"lattice": {"sites": 4, "defect_spread": spread}, "alpha": [alpha]},
                            setup_too=True)
    _sane(out)
    assert out.v.sum() == pytest.approx(16 * setup.injected_per_site, rel=1e-10)   # the gel's water


def test_two_by_two_lattice(default_curve):
    out = _replicate(default_curve, {"lattice": {"sites": 2}, "alpha": [1.0]})
    _sane(out)


def test_identical_defects_stay_identical_until_the_instability(default_curve):
    # spread 0: all sites equal; the network has nothing to redistribute before the peak
    out, setup = _replicate(default_curve, {"lattice": {"sites": 3, "defect_spread": 0.0}, "alpha": [1.0],
                                    "read": {"water_fraction": 0.003}}, setup_too=True)
    assert setup.injected_per_site < 1.0                    # below the critical volume
    np.testing.assert_allclose(out.v, setup.injected_per_site, rtol=1e-9)


def test_delamination_kink_converges_and_count_is_step_independent(curve):
    """The P-V curve has a kink at delamination onset (G0 = 0.05 Pa m)."""
    g0 = 0.0091
    v_d = delamination.onset_volume(curve, g0)
    v_c, p_c = delamination.critical_point(curve, g0)
    r = lattice.draw_radii(np.random.default_rng(9), 100, 0.1)
    model = lattice.SiteModel(curve, v_c, p_c, v_d, r)
    K = lattice.neighbour_matrix(10)
    counts = []
    for method in lattice.METHODS:
        for rtol in (1e-2, 1e-3, 1e-4):
            res = lattice.integrate(model, K, lattice.Feed(alpha=1.0), t_end=20.0, rtol=rtol, method=method)
            assert np.all(np.isfinite(res.v)) and res.v.sum() == pytest.approx(2000.0, rel=1e-10)
            assert np.all(res.neck >= 1.0)
            counts.append(int(np.sum(res.v > model.critical_volume())))
    assert max(counts) - min(counts) <= 3, counts


def test_controller_recovers_from_rejected_steps(curve):
    # a first step far too long: Newton or the error test rejects it, the run still ends right
    r = lattice.draw_radii(np.random.default_rng(2), 36, 0.1)
    model = lattice.SiteModel(curve, curve.v_at_max, curve.p_max, np.inf, r)
    res = lattice.integrate(model, lattice.neighbour_matrix(6), lattice.Feed(alpha=1.0),
                            t_end=10.0, dt0=50.0, method="tr-bdf2", rtol=1e-3)
    assert res.rejected > 0 and res.t == pytest.approx(10.0)
    assert res.v.sum() == pytest.approx(360.0, rel=1e-10)


def test_out_of_range_inputs_are_clear_errors():
    with pytest.raises(InputError, match="lattice.sites"):
        config.resolve({"lattice": {"sites": 401}, "alpha": [1.0]})
    with pytest.raises(InputError, match="defect_spread"):
        config.resolve({"lattice": {"defect_spread": 0.5}, "alpha": [1.0]})
    with pytest.raises(InputError, match="T_K"):
        config.resolve({"cases": [{"rho_rel": 1.0, "T_K": 400.0}]})


def test_exhausted_step_budget_is_reported_not_hung(curve):
    r = np.ones(4)
    model = lattice.SiteModel(curve, curve.v_at_max, curve.p_max, np.inf, r)
    with pytest.raises(ConvergenceError):
        lattice.integrate(model, lattice.neighbour_matrix(2), lattice.Feed(alpha=1.0), t_end=10.0,
                          max_steps=3, method="tr-bdf2", rtol=1e-3)
