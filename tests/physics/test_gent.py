"""The Gent skin: its strain energy, its P-V curve against a second method, where the
clamped membrane's maximum disappears (J*), and what the lattice does with it."""
import numpy as np
import pytest

import energymin                      # the second method: energy minimisation at fixed volume
from blistercli.config import ensemble as config
from blistercli.errors import InputError
from blistercli.physics import membrane
from blistercli.physics.master import build_master_curve
from blistercli.physics.roots import brentq
from blistercli.physics.skin import CLAMPED_CRITICAL_EXTENSIBILITY
from blistercli.workflows.ensemble import cases, replicate
from blistercli.lattice.integrate import draw_radii


@pytest.fixture(scope="module")
def gent100():
    return build_master_curve(extensibility=100.0)


def test_gent_tensions_are_the_derivatives_of_its_energy_and_reduce_to_neo_hookean():
    ls, lp, h, jm = 1.7, 1.3, 1e-6, 40.0
    t_s, t_p = membrane.nominal_tensions(ls, lp, jm)
    assert t_s == pytest.approx((membrane.strain_energy(ls + h, lp, jm) - membrane.strain_energy(ls - h, lp, jm)) / (2 * h), rel=1e-8)
    assert t_p == pytest.approx((membrane.strain_energy(ls, lp + h, jm) - membrane.strain_energy(ls, lp - h, jm)) / (2 * h), rel=1e-8)
    jac = membrane.tension_jacobian(ls, lp, jm)
    num = [(membrane.nominal_tensions(ls + h, lp, jm)[0] - membrane.nominal_tensions(ls - h, lp, jm)[0]) / (2 * h),
           (membrane.nominal_tensions(ls, lp + h, jm)[0] - membrane.nominal_tensions(ls, lp - h, jm)[0]) / (2 * h)]
    assert jac[0] == pytest.approx(num[0], rel=1e-6) and jac[1] == pytest.approx(num[1], rel=1e-6)
    assert membrane.nominal_tensions(ls, lp, 1e12)[0] == pytest.approx(membrane.nominal_tensions(ls, lp)[0], rel=1e-9)
    assert membrane.strain_energy(3.0, 3.0, 10.0) == np.inf          # past the lock
    assert 2 * membrane.locking_stretch(97.2) ** 2 + membrane.locking_stretch(97.2) ** -4 - 3 == pytest.approx(97.2)


def test_the_gent_curve_agrees_with_energy_minimisation(gent100):
    """A second method at fixed volume: P = dEnergy/dV of a ring discretisation (second
    order in 1/M), below and past the maximum (v_max = 3.46)."""
    for v in (1.0, 3.0, 5.0):
        p = float(gent100.pressure(v))
        p32, p64 = (energymin.minimise_at_volume(v, m, jm=100.0)[0] for m in (32, 64))
        extrapolated = p64 + (p64 - p32) / 3.0                        # Richardson, order 2
        assert extrapolated == pytest.approx(p, rel=2e-3), v


def test_large_extensibility_is_neo_hookean_and_the_pressure_falls_then_rises(curve, gent100):
    big = build_master_curve(extensibility=2e4)
    assert big.p_max == pytest.approx(curve.p_max, rel=5e-4)          # a shift of order 1/J_m
    assert gent100.has_maximum and gent100.v_at_max < gent100.v_at_min < gent100.v[-1]
    assert gent100.p_min < gent100.p_max < gent100.p[-1]              # the rising branch past the minimum
    assert gent100.p_max == pytest.approx(1.969, abs=1e-3) and gent100.p_min == pytest.approx(1.878, abs=1e-3)


def test_the_clamped_membrane_loses_its_maximum_at_j_star():
    """Bisected on the master curve: far above a free balloon's 18.2, because the pole is
    already stretched 2.19-fold at the neo-Hookean peak."""
    j_star = brentq(lambda jm: 0.5 - build_master_curve(extensibility=jm).has_maximum, 60.0, 80.0, xtol=0.05)
    assert j_star == pytest.approx(CLAMPED_CRITICAL_EXTENSIBILITY, abs=0.2)
    below = build_master_curve(extensibility=40.0)
    assert not below.has_maximum and np.all(below.dp_dv > 0)          # monotone: no instability


@pytest.mark.parametrize("value", [0.0, -5.0, float("nan")])
def test_bad_extensibility_is_refused_naming_the_key(value):
    with pytest.raises(InputError) as exc:
        config.resolve({"skin": {"material": "gent", "extensibility": value}, "alpha": [1.0]})
    assert exc.value.field == "skin.extensibility"
    with pytest.raises(InputError) as exc:
        config.resolve({"skin": {"material": "rubber"}, "alpha": [1.0]})
    assert exc.value.field == "skin.material"


def _replicate(material, seed=3):
    spec = config.resolve({"lattice": {"sites": 8}, "cases": [{"rho_rel": 1.0, "T_K": 320}], "alpha": [],
                           "skin": {"material": material, "extensibility": 100.0}})
    from blistercli.store import curves
    curve = curves.master_curve(spec.model.skin.curve_inputs())
    setup = cases.case_setups(spec, curve)[0]
    return spec, setup, curve, replicate.run_replicate(setup, spec.lattice, spec.integrator, spec.read, curve,
                                                        replicate.seed_for(seed, 0, 0))


def test_a_gent_lattice_settles_and_a_later_read_holds_its_count():
    """Past J*, big blisters on the rising branch stop draining their neighbours: the end
    state is one, and integrating it 100x longer changes its count by at most one."""
    spec, setup, curve, out = _replicate("gent")
    assert out.settled and out.inflated_late.sum() > 0
    assert out.inflated_late.sum() < out.stall_count                  # coarsening before it settled
    from blistercli.lattice.integrate import integrate
    model = setup.site_model(curve, out.radii)
    more = integrate(model, None, setup.feed(), method=spec.integrator.method, rtol=spec.integrator.rtol,
                     t_end=100 * out.late_t, stall_fraction=0.0, analysis=spec.lattice.analysis("direct"),
                     v0=out.v_late, neck0=np.ones_like(out.v_late))
    assert abs(int(np.sum(more.v > model.critical_volume())) - int(out.inflated_late.sum())) <= 1


@pytest.mark.parametrize("jm, both_inflated", [(np.inf, False), (97.2, True)])
def test_on_the_rising_branch_a_blister_stops_draining_its_neighbour(jm, both_inflated):
    """Fig. 7's pair (radii 1 and 1.04 R0, strong interaction, alpha = 0.02), filled with
    8 V_c a site and then left 1e4 tau: the neo-Hookean larger blister drains the smaller
    below its critical volume; the Gent pair, past the curve's minimum, keeps both."""
    from blistercli import lattice
    from blistercli.physics import master
    from blistercli.store import curves
    curve = curves.master_curve(master.master_inputs(extensibility=jm))
    model = lattice.SiteModel(curve, curve.v_at_max, curve.p_max, np.inf, np.array([1.0, 1.04]))
    K = lattice.pair_matrix()
    filled = lattice.integrate(model, K, lattice.Feed(alpha=0.02), method="tr-bdf2", rtol=1e-6,
                               t_end=8.0 / 0.02, v0=np.zeros(2)).v
    rest = lattice.integrate(model, K, lattice.Feed(alpha=0.0), method="tr-bdf2", rtol=1e-6,
                             t_end=1e4, v0=filled).v
    assert rest.sum() == pytest.approx(16.0, rel=1e-6)                   # no water lost
    inflated = rest > model.critical_volume()
    assert bool(inflated.all()) is both_inflated and inflated[1]
    if both_inflated:                                                     # and they stay
        assert np.abs(rest - filled).max() < 0.2


def test_a_neo_hookean_lattice_drains_and_says_it_has_not_settled():
    _, _, _, out = _replicate("neo-hookean")
    assert out.inflated_late.sum() <= 2 < out.stall_count


def test_every_case_reports_its_magnitudes_and_a_run_warns_outside_their_ranges(tmp_path):
    """E, P_c, the gel's drive, the largest pole stretch, blister radius and dome coverage per
    case; the default skin's lie in range and draw no warning, the neo-Hookean calibration's E
    (tens of MPa) and stretches do."""
    import logging

    from blistercli.store import ensemble as ensemble_store
    from blistercli.workflows.ensemble.runner import run_ensemble, serial_map
    from blistercli.config.ensemble import resolve
    def run(out, skin):
        spec = resolve({"name": "m", "replicates": 2, "lattice": {"sites": 6}, "alpha": [], "skin": skin,
                        "cases": [{"rho_rel": 1.0, "T_K": 320}]})
        records = []
        handler = logging.Handler()
        handler.emit = records.append
        logging.getLogger("blistercli").addHandler(handler)
        try:
            run_ensemble(spec, out, mapper=serial_map)
        finally:
            logging.getLogger("blistercli").removeHandler(handler)
        (row,) = ensemble_store.read_summary(out)
        return row, [r.getMessage() for r in records if r.levelno == logging.WARNING]

    row, said = run(tmp_path / "default", {})
    for key in ("E_Pa", "P_c_Pa", "gel_pressure_Pa", "largest_pole_stretch", "largest_blister_radius_m",
                "dome_coverage", "density_stall_mean_per_mm2", "settled_fraction"):
        assert row[key] is not None and np.isfinite(row[key]), key
    assert 1e3 < row["E_Pa"] < 1e7 and row["largest_pole_stretch"] < row["stretch_limit"]
    assert not any("outside its physical range" in m or "pole stretch passes" in m for m in said), said
    row, said = run(tmp_path / "nh", {"material": "neo-hookean", "modulus_law": "collapse"})
    assert row["E_Pa"] > 1e7 and row["largest_pole_stretch"] > row["stretch_limit"]
    assert any("Young's modulus E outside its physical range" in m and "rho1.00_T320K" in m for m in said)
    assert any("pole stretch passes" in m for m in said)
