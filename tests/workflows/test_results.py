"""What the ensembles must show, with seeded statistics (issue: ensemble results)."""
import numpy as np
import pytest

from blistercli.config import ensemble as config
from blistercli.workflows import ensemble
from blistercli.constants import RHO0
from helpers import neo_hookean, run_case


# The neo-Hookean model's results, on the fixture's neo-Hookean curve; the default Gent
# skin's are in tests/physics/test_gent.py.
def _resolve(raw):
    return config.resolve(neo_hookean(raw))


def _densities(cfg_raw, curve, reps):
    cfg = _resolve(dict(cfg_raw, replicates=reps))
    out = []
    for c, setup in enumerate(ensemble.case_setups(cfg, curve)):
        parts = [run_case(cfg, setup, curve, ensemble.seed_for(cfg.seed, c, r))
                 for r in range(reps)]
        out.append(ensemble.summarise(cfg.lattice, setup, parts))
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
    fit = ensemble.alpha_fit(alpha_rows)
    assert fit.cases >= 3 and fit.R2 > 0.85 and fit.S_per_mm2 > 0
    assert fit.alpha_max < ALPHAS[-1] and 0.3 < fit.exponent < 1.3 and fit.exponent_se > 0
    assert alpha_rows[-1]["inflated_fraction"] == 1.0          # every site at large alpha


def test_mean_inflated_volume_falls_roughly_as_one_over_alpha(alpha_rows):
    a = np.array(ALPHAS[:4])
    vol = np.array([r["mean_volume_mm3"] for r in alpha_rows[:4]])
    slope = np.polyfit(np.log(a), np.log(vol), 1)[0]
    assert -1.2 < slope < -0.4, slope


@pytest.mark.slow
def test_20x20_and_40x40_agree_within_the_seed_spread(curve):
    """At one spacing (and so one gel per site), a lattice four times the area gives the same
    density: 20 x 20 is converged (Sec. 4)."""
    spacing = _resolve({"alpha": [1.0]}).lattice.spacing_m
    small = _densities({"lattice": {"sites": 20}, "alpha": [1.0]}, curve, reps=4)[0]
    large = _densities({"lattice": {"sites": 40, "spacing_m": spacing}, "alpha": [1.0]}, curve, reps=2)[0]
    spread = max(small["density_std_per_mm2"], large["density_std_per_mm2"], 0.01)
    assert abs(small["density_mean_per_mm2"] - large["density_mean_per_mm2"]) < 3 * spread


@pytest.mark.slow
def test_at_a_fixed_spacing_the_density_of_a_rho_T_case_does_not_depend_on_the_patch_size(curve):
    """The spacing is the surface's; N only sets how large a patch of it the lattice is.
    1.58 rho0 at 320 K (below the cap, where blisters compete): N = 20 against N = 40,
    within two standard errors of the difference."""
    case = {"cases": [{"rho_rel": 1.58, "T_K": 320.0}]}
    small = _densities(dict(case, lattice={"sites": 20}), curve, reps=6)[0]
    large = _densities(dict(case, lattice={"sites": 40}), curve, reps=3)[0]
    cap = 1.0 / (_resolve(case).lattice.spacing_m * 1e3) ** 2
    assert 0.1 * cap < small["density_mean_per_mm2"] < 0.9 * cap        # set by the competition
    se = np.hypot(small["density_std_per_mm2"] / np.sqrt(6), large["density_std_per_mm2"] / np.sqrt(3))
    assert abs(small["density_mean_per_mm2"] - large["density_mean_per_mm2"]) < 2 * max(se, 1e-3)


def test_tenfold_tighter_tolerance_changes_nothing_beyond_the_seed_spread(curve):
    base = {"lattice": {"sites": 12}, "alpha": [0.5, 2.0]}
    rtol = _resolve(base).integrator.rtol
    loose = _densities(base, curve, reps=4)
    tight = _densities(dict(base, integrator={"rtol": rtol / 10}), curve, reps=4)
    for a, b in zip(loose, tight):
        spread = max(a["density_std_per_mm2"], b["density_std_per_mm2"], 0.02)
        assert abs(a["density_mean_per_mm2"] - b["density_mean_per_mm2"]) < 2 * spread


@pytest.mark.slow
def test_n_falls_with_rho_and_rises_with_T(curve):
    cases = [{"rho_rel": r, "T_K": T} for T in (310.0, 320.0, 330.0) for r in (0.54, 1.0, 1.58, 2.23)]
    rows = _densities({"lattice": {"sites": 20}, "cases": cases}, curve, reps=3)
    n = np.array([r["density_mean_per_mm2"] for r in rows]).reshape(3, 4)
    se = np.array([r["density_std_per_mm2"] for r in rows]).reshape(3, 4) / np.sqrt(3)
    slack = 2 * np.hypot(se[:, 1:], se[:, :-1]) + 1e-12        # two standard errors of a difference
    assert np.all(np.diff(n, axis=1) <= slack)                   # falls (or stays) with rho
    assert np.all(np.diff(n, axis=0) >= -np.hypot(se[1:], se[:-1]) * 2 - 1e-12)   # rises with T
    # the experiments' statements, all of them (the default collapse law): blisters below
    # 2.23 rho0 at every T, in every replicate, and none at 2.23 rho0
    assert np.all(n[:, :3] > 0) and np.all(n[:, 3] == 0)
    assert np.all(np.array([r["blistering_fraction"] for r in rows]).reshape(3, 4)[:, :3] == 1.0)
    assert n[2, 1] > n[1, 1] > n[0, 1]                           # at rho0, clearly rising with T


@pytest.mark.slow
def test_no_blister_at_2p23_rho0_at_310_and_320_K_and_the_miss_at_330_K(curve):
    """The experiments' 'fully hindered' case on the default 20 x 20 lattice: at 310 K the
    skip rule proves n = 0 for 20 seeds, and integrating 2 of them anyway agrees; at 320 K
    (next to the boundary) no seed of 20 has a blister when the count is read; at 330 K the
    paper's law, calibrated, grows blisters: the statement it misses (docs/model.md, Sec. 9)."""
    cfg = _resolve({"lattice": {"sites": 20}, "skin": {"modulus_law": "constant"},
                                   "cases": [{"rho_rel": 2.23, "T_K": T} for T in (310.0, 320.0, 330.0)]})
    cold, warm, hot = ensemble.case_setups(cfg, curve)
    assert all(run_case(cfg, cold, curve, ensemble.seed_for(cfg.seed, 0, r)).skipped for r in range(20))
    for r in range(2):
        part = run_case(cfg, cold, curve, ensemble.seed_for(cfg.seed, 0, r), allow_skip=False)
        assert part.steps > 0 and part.inflated_late.sum() == 0
    assert all(run_case(cfg, warm, curve, ensemble.seed_for(cfg.seed, 1, r)).inflated.sum() == 0
               for r in range(20))
    assert run_case(cfg, hot, curve, ensemble.seed_for(cfg.seed, 2, 0)).inflated.sum() > 0


# cases on both sides of each modulus law's boundary (lattice criterion, 310-330 K)
NEAR_BOUNDARY = {"constant": [(1.05, 310.0), (1.15, 310.0), (1.3, 310.0), (2.15, 320.0), (2.4, 320.0)],
                 "collapse": [(1.85, 310.0), (1.95, 310.0), (1.75, 320.0), (1.85, 320.0), (2.1, 330.0)]}


@pytest.mark.parametrize("law", ["constant", "collapse"])
def test_skip_rule_is_never_wrong_near_the_boundary(curve, law):
    """Wherever the maximum-principle bound answers n = 0, the integrated lattice agrees;
    and the bound is sharp enough to answer most replicates that do end with n = 0."""
    cases = NEAR_BOUNDARY[law]
    cfg = _resolve({"lattice": {"sites": 20}, "skin": {"modulus_law": law},
                                   "cases": [{"rho_rel": r, "T_K": T} for r, T in cases]})
    skipped = zero = 0
    for c, setup in enumerate(ensemble.case_setups(cfg, curve)):
        for rep in range(3):
            full = run_case(cfg, setup, curve, ensemble.seed_for(cfg.seed, c, rep), allow_skip=False)
            quick = run_case(cfg, setup, curve, ensemble.seed_for(cfg.seed, c, rep))
            zero += full.inflated.sum() == 0
            if quick.skipped:
                skipped += 1
                assert full.inflated.sum() == 0, (cases[c], rep)
            else:
                np.testing.assert_array_equal(quick.v, full.v)
    assert zero >= 9 and skipped >= 0.8 * zero


@pytest.mark.parametrize("law, cases", [
    ("constant", [(0.54, 310.0), (1.0, 310.0), (1.0, 320.0), (1.58, 320.0), (1.58, 330.0), (2.0, 330.0)]),
    ("collapse", [(1.5, 310.0), (2.0, 310.0), (1.5, 320.0), (2.0, 320.0), (1.7, 330.0), (2.3, 330.0)])])
def test_lattice_criterion_predicts_the_integrated_lattice(curve, law, cases):
    """gamma_L with a replicate's own radii says whether that replicate grows a blister.

    The criterion is the quasi-static, equal-pressure limit; the lattice is
    integrated at finite flow rates, so only cases clear of gamma_L = 1 by
    5 % are asserted (all of these are).
    """
    from blistercli.physics import lattice_criterion
    cfg = _resolve({"lattice": {"sites": 20}, "skin": {"modulus_law": law},
                                   "cases": [{"rho_rel": r, "T_K": T} for r, T in cases]})
    model = cfg.model
    checked = 0
    for c, setup in enumerate(ensemble.case_setups(cfg, curve)):
        for rep in range(2):
            part = run_case(cfg, setup, curve, ensemble.seed_for(cfg.seed, c, rep))
            g = lattice_criterion.lattice_inflation_ratio(model, curve, setup.rho_rel * RHO0, setup.T_K,
                                              part.radii)
            if abs(np.log(g)) > 0.05:
                assert bool(part.inflated.any()) is bool(g > 1), (cases[c], rep, g)
                checked += 1
    assert checked >= 10


def test_identical_defects_reproduce_the_single_blister_criterion(curve):
    """With no spread in radii every site is the calibrated single blister: all pass their
    peak together at rho0 (320 K) (after which round-off lets some drain the others), and
    none does at 2.23 rho0."""
    cfg = _resolve({"lattice": {"sites": 6, "defect_spread": 0.0},
                                   "cases": [{"rho_rel": 1.0, "T_K": 320.0}, {"rho_rel": 2.23, "T_K": 320.0}]})
    hot, stiff = (run_case(cfg, s, curve, ensemble.seed_for(cfg.seed, c, 0))
                  for c, s in enumerate(ensemble.case_setups(cfg, curve)))
    assert hot.history.n_inflated.max() == 36 and hot.inflated.sum() > 0
    assert stiff.inflated_late.sum() == 0 and stiff.history.n_inflated.max() == 0


def test_the_alpha_fit_states_its_range_and_tells_a_line_from_a_power_law():
    a = np.array([0.05, 0.1, 0.2, 0.3, 0.5, 1.0, 3.0])
    rows = lambda n: [{"alpha": x, "density_mean_per_mm2": y, "density_std_per_mm2": 0.01 * y, "replicates": 4,
                       "inflated_fraction": 1.0 if x > 2 else 0.5} for x, y in zip(a, n)]
    line = ensemble.alpha_fit(rows(0.1 * a))
    assert line.S_per_mm2 == pytest.approx(0.1) and line.exponent == pytest.approx(1.0)
    assert (line.alpha_min, line.alpha_max, line.cases) == (0.05, 1.0, 6) and line.line_chi2_per_dof < 1e-20
    power = ensemble.alpha_fit(rows(0.1 * a ** 0.79))
    assert power.exponent == pytest.approx(0.79, abs=1e-9) and power.power_chi2_per_dof < 1e-12
    assert power.line_chi2_per_dof > 100                                    # a line does not fit it
    low = ensemble.alpha_fit(rows(0.1 * a ** 0.79), alpha_max=0.3)
    assert low.alpha_max == 0.3 and low.S_per_mm2 > power.S_per_mm2         # S depends on the range
