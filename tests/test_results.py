"""What the ensembles must show, with seeded statistics (issue: ensemble results)."""
import numpy as np
import pytest

from blistercli import ensemble


def _densities(cfg_raw, curve, reps):
    cfg = ensemble.resolve_config(dict(cfg_raw, replicates=reps))
    out = []
    for c, setup in enumerate(ensemble.case_setups(cfg, curve)):
        parts = [ensemble.run_replicate(cfg, setup, curve, ensemble.seed_for(cfg, c, r))
                 for r in range(reps)]
        out.append(ensemble.summarise(cfg, setup, parts))
    return out


ALPHAS = [0.1, 0.25, 0.5, 1.0, 3.0, 20.0]


@pytest.fixture(scope="module")
def alpha_rows(curve):
    return _densities({"lattice": {"sites": 12}, "alpha": ALPHAS}, curve, reps=4)


def test_n_rises_with_alpha_nearly_linearly_then_saturates(alpha_rows):
    n = np.array([r["density_mean_per_mm2"] for r in alpha_rows])
    sd = np.array([r["density_std_per_mm2"] for r in alpha_rows])
    assert np.all(np.diff(n) > -2 * sd[1:])                   # monotone within the seed spread
    assert n[-1] > n[0] * 3
    S, R2, used = ensemble.alpha_fit(alpha_rows)
    assert used >= 3 and R2 > 0.85 and S > 0
    assert alpha_rows[-1]["inflated_fraction"] == 1.0          # every site at large alpha


def test_mean_inflated_volume_falls_roughly_as_one_over_alpha(alpha_rows):
    a = np.array(ALPHAS[:4])
    vol = np.array([r["mean_volume_mm3"] for r in alpha_rows[:4]])
    slope = np.polyfit(np.log(a), np.log(vol), 1)[0]
    assert -1.2 < slope < -0.4, slope


@pytest.mark.slow
def test_20x20_and_40x40_agree_within_the_seed_spread(curve):
    small = _densities({"lattice": {"sites": 20}, "alpha": [1.0]}, curve, reps=4)[0]
    large = _densities({"lattice": {"sites": 40}, "alpha": [1.0]}, curve, reps=2)[0]
    spread = max(small["density_std_per_mm2"], large["density_std_per_mm2"], 0.01)
    assert abs(small["density_mean_per_mm2"] - large["density_mean_per_mm2"]) < 3 * spread


def test_tenfold_tighter_tolerance_changes_nothing_beyond_the_seed_spread(curve):
    base = {"lattice": {"sites": 12}, "alpha": [0.5, 2.0]}
    loose = _densities(base, curve, reps=4)
    tight = _densities(dict(base, integrator={"rtol": 1e-4}), curve, reps=4)
    for a, b in zip(loose, tight):
        spread = max(a["density_std_per_mm2"], b["density_std_per_mm2"], 0.02)
        assert abs(a["density_mean_per_mm2"] - b["density_mean_per_mm2"]) < 2 * spread


@pytest.mark.slow
def test_n_falls_with_rho_and_rises_with_T(curve):
    cases = [{"rho_rel": r, "T_K": T} for T in (320.0, 330.0) for r in (0.54, 1.58, 2.23)]
    rows = _densities({"lattice": {"sites": 20}, "cases": cases}, curve, reps=3)
    n = np.array([r["density_mean_per_mm2"] for r in rows]).reshape(2, 3)
    se = np.array([r["density_std_per_mm2"] for r in rows]).reshape(2, 3) / np.sqrt(3)

    def se_diff(a, b):                     # standard error of a difference of two means
        return np.hypot(a, b)
    assert np.all(np.diff(n, axis=1) < 2 * se_diff(se[:, 1:], se[:, :-1]))   # falls with rho
    assert np.all(n[:, 0] - n[:, -1] > 3 * se_diff(se[:, 0], se[:, -1]))     # clearly so end to end
    # rises with T: pooled over rho (one pair alone is within the seed noise at 3 seeds)
    dT = n[1] - n[0]
    assert dT.mean() > 2 * np.sqrt(np.sum(se_diff(se[1], se[0]) ** 2)) / dT.size
    cold = _densities({"lattice": {"sites": 10}, "cases": [{"rho_rel": 1.0, "T_K": 310.0}]},
                      curve, reps=2)[0]
    assert cold["density_mean_per_mm2"] == 0.0


def test_identical_defects_reproduce_the_single_blister_criterion(curve):
    """With no spread in radii every site is the calibrated single blister: all inflate
    at rho0 (320 K) and none at 2.23 rho0. The n > 0 that the default spread of 0.1
    gives at 2.23 rho0 comes from the network letting larger defects take their
    neighbours' water, not from the integrator."""
    rows = _densities({"lattice": {"sites": 6, "defect_spread": 0.0},
                       "cases": [{"rho_rel": 1.0, "T_K": 320.0}, {"rho_rel": 2.23, "T_K": 320.0}]},
                      curve, reps=1)
    assert rows[0]["inflated_fraction"] == 1.0
    assert rows[1]["density_mean_per_mm2"] == 0.0
