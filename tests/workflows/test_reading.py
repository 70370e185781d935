"""When a count is read: the read point (the gel stalls), the later one, the alpha stop,
and the geometry every shipped config describes."""
import numpy as np
import pytest

from blistercli.config import ensemble as config
from blistercli.workflows import ensemble
from blistercli.store import ensemble as ensemble_store
from blistercli.config.resources import shipped, shipped_configs
from blistercli.config.schema import load_yaml
from blistercli.physics import scaling
from helpers import invoke, neo_hookean, run_case



@pytest.fixture(scope="module")
def rho_T(curve):
    cfg = config.resolve(neo_hookean({"lattice": {"sites": 10}, "replicates": 1,
                                       "cases": [{"rho_rel": 1.0, "T_K": 320.0}]}))
    (setup,) = ensemble.case_setups(cfg, curve)
    return cfg, setup, run_case(cfg, setup, curve, ensemble.seed_for(cfg.seed, 0, 0))


def test_the_read_point_comes_first_and_the_run_stops_at_the_end_state(rho_T):
    cfg, setup, out = rho_T
    h = out.history
    assert not out.skipped and 0 < out.read_t < out.late_t == out.t == pytest.approx(h.t[-1])
    assert out.read_t == out.stall_t                       # read.at: stall, as 0.9 read
    assert config.resolve({"alpha": [1.0]}).read.at == "end"   # the default: the settled state
    # the count at the read point is the history's count at that time
    i = int(np.searchsorted(h.t, out.read_t))
    assert out.inflated.sum() == h.n_inflated[i] == out.stall_count and out.inflated_late.sum() == h.n_inflated[-1]
    # read where the gel's influx is below stall_fraction of its peak, two steps running
    q, peak = np.abs(h.influx), np.max(np.abs(h.influx[: i + 1]))
    assert q[i] < cfg.read.stall_fraction * peak and q[i - 1] < cfg.read.stall_fraction * peak
    # the neo-Hookean skin drains for ever: its end state is where settling stops, unsettled
    assert q[-1] < cfg.read.late_stall_fraction * np.max(q)
    assert not out.settled and out.late_t == pytest.approx(cfg.read.settle_max_tau)
    assert out.read_V_star == pytest.approx(h.V_star[i]) and out.late_V_star == pytest.approx(h.V_star[-1])


def test_every_summary_row_says_when_it_was_read(tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text("replicates: 2\nlattice: {sites: 6}\ncases: [{rho_rel: 0.54, T_K: 330}]\nalpha: [1.0]\n"
                   "read: {water_fraction: 0.2}\n")
    invoke("ensemble", cfg, "--out", tmp_path / "o", "-q", cwd=tmp_path, check=True)
    rho_T, alpha = ensemble_store.read_summary(tmp_path / "o")
    assert {"density_late_mean_per_mm2", "density_late_std_per_mm2", "read_V_star", "late_V_star"} <= set(rho_T)
    assert rho_T["density_late_mean_per_mm2"] is not None and 0 < rho_T["read_V_star"] <= rho_T["late_V_star"] + 1e-3
    assert alpha["density_late_mean_per_mm2"] is None and alpha["read_V_star"] == pytest.approx(1.0)


def test_a_later_read_point_is_refused_above_the_read_point():
    from blistercli.errors import InputError
    with pytest.raises(InputError, match="read.late_stall_fraction"):
        config.resolve({"alpha": [1.0], "read": {"stall_fraction": 1e-3, "late_stall_fraction": 1e-2}})
    with pytest.raises(InputError, match="read.stall_fraction"):                # the layout before 0.4
        config.resolve({"alpha": [1.0], "integrator": {"stall_fraction": 1e-3}})


def test_alpha_cases_inject_the_water_the_gel_holds(default_curve):
    cfg = config.resolve({"alpha": [0.5], "read": {"water_fraction": 0.5}})
    (setup,) = ensemble.case_setups(cfg, default_curve)
    water = cfg.model.gel_volume_m3 * (1 - 1 / setup.J_s) / setup.V_c_m3
    assert setup.injected_per_site == pytest.approx(0.5 * water, rel=1e-12)
    assert setup.t_end * setup.alpha == pytest.approx(setup.injected_per_site, rel=1e-12)


@pytest.mark.parametrize("name", ["default", "alpha-sweep", "rho-T", "calibration", "paper/fig8", "paper/fig9"])
def test_no_shipped_config_has_overlapping_defects(name):
    path = shipped_configs()[name] if "/" not in name else shipped(f"{name}.yaml")
    raw = load_yaml(path)
    raw.setdefault("alpha", [1.0])
    assert not ensemble.warn_if_defects_overlap(config.resolve(raw))


def test_eq11_is_the_scaling_law_cut_at_zero_and_at_every_site():
    coef = (0.2, -1000.0, 4.0)                     # T0 = 250 K
    n = scaling.eq11_density(0.1, 0.5, coef, np.array([100.0, 100.0, 1000.0]), np.array([300.0, 1000.0, 240.0]),
                             max_density=0.5)
    # 0.05 (0.2 - 1 + (-1000 + 4 T)/rho): 0.06 at 300 K; 1.46, capped, at 1000 K; negative: 0
    np.testing.assert_allclose(n, [0.05 * (-0.8 + 200.0 / 100.0), 0.5, 0.0])
    assert scaling.boundary_T0(coef) == pytest.approx(250.0)
