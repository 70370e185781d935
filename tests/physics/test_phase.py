"""Single-blister equilibrium, beta, the calibrated defaults and the boundary (eqs. 5-6)."""
import h5py
import numpy as np
import pytest

from blistercli.config import observations, phase
from blistercli.constants import RHO0
from blistercli.calibration import quasistatic
from blistercli.physics import criteria, gel, lattice_criterion
from blistercli.physics import single_blister as sb
from helpers import assert_one_line_error, invoke

# the paper's model: its neo-Hookean skin under the constant modulus law, with that law's
# calibration (most of this module); the physical default skin is tested in test_gent.py
_DEFAULTS = phase.resolve({"skin": {"material": "neo-hookean", "modulus_law": "constant"}})
DEFAULT = _DEFAULTS.model
LATTICE = _DEFAULTS.lattice
COLLAPSE = phase.resolve({"skin": {"material": "neo-hookean", "modulus_law": "collapse"}}).model


STATEMENTS = observations.statements()          # the experiments' yes/no statements (Sec. 2.1)
BOUNDS = {"skin.modulus_factor": observations.fit_bounds()["skin.modulus_factor"]}
# No skin meets both (the boundary grows as T - T0, T0 fixed by the gel; tested below):
# none at 2.23 rho0 and 330 K, blisters at 1.58 rho0 and 310 K.
INCOMPATIBLE = {(2.23, 330.0), (1.58, 310.0)}


@pytest.mark.parametrize("rho_rel, T, inflated", [s for s in STATEMENTS if s[:2] not in INCOMPATIBLE
                                                  and s[:2] not in {(2.23, 320.0), (1.0, 310.0)}])
def test_calibrated_defaults_meet_the_statements_clear_of_the_boundary(curve, rho_rel, T, inflated):
    """Both the single blister and the lattice's largest defect agree with each statement
    that is not next to the boundary ((2.23 rho0, 320 K) and (rho0, 310 K) sit within a
    few per cent of it)."""
    _, got = sb.reached_equilibrium(DEFAULT, curve, np.array([rho_rel * RHO0]), np.array([T]))
    assert bool(got[0]) is inflated
    assert quasistatic.margins(DEFAULT, curve, LATTICE, [(rho_rel, T, inflated)], criterion="lattice")[0] > 0.1


def test_the_collapse_laws_defaults_meet_every_statement(curve):
    """The skin that stiffens as its gel collapses can meet all twelve statements, those the
    paper's law cannot meet together included, by the lattice criterion (the best factor
    by it; the default is the ensembles' fit, within its 5 % band): its boundary stays
    between 1.58 and 2.23 rho0 from 310 to 330 K, where the paper's climbs past 2.23."""
    best, margins, _ = quasistatic.best_compromise(COLLAPSE, curve, LATTICE, STATEMENTS, BOUNDS)
    assert np.all(margins > 0), margins
    defaults = quasistatic.margins(COLLAPSE, curve, LATTICE, STATEMENTS, criterion="lattice")
    assert np.all(defaults > -0.05), defaults
    rho_c = criteria.boundary(COLLAPSE, curve, np.array([310.0, 320.0, 330.0]), criterion="lattice",
                              lattice=LATTICE) / RHO0
    assert np.all((rho_c > 1.58) & (rho_c < 2.23)), rho_c
    paper = criteria.boundary(DEFAULT, curve, np.array([310.0, 330.0]), criterion="lattice", lattice=LATTICE) / RHO0
    assert paper[1] / paper[0] > 2.23 / 1.58


def test_no_skin_modulus_meets_both_incompatible_statements(curve):
    """The structural limit, not today's calibration: over the whole fit range of the
    modulus factor (a stiffer skin moves the boundary to lower rho at every T alike), one of
    the two statements is always missed, with either chi model, and the best compromise
    over all twelve still misses by a clear margin."""
    pair = [s for s in STATEMENTS if s[:2] in INCOMPATIBLE]
    assert len(pair) == 2
    factors = np.geomspace(*BOUNDS["skin.modulus_factor"], 25)
    for chi in ("paper", "cai-suo"):
        model = DEFAULT.with_values({"gel.chi": gel.CHI_MODELS[chi]})
        worst = [quasistatic.margins(model.with_values({"skin.modulus_factor": m}), curve, LATTICE, pair).min()
                 for m in factors]
        assert max(worst) < 0, chi
        best, margins, _ = quasistatic.best_compromise(model, curve, LATTICE, STATEMENTS, BOUNDS)
        assert margins.min() < -0.1, chi


def test_the_boundary_grows_as_T_minus_T0_with_T0_set_by_the_gel_alone(curve):
    """Eq. 6: rho_c = (beta1 + beta2 T)/(1 - beta0) ~ (T - T0), T0 = -beta1/beta2. T0 is the
    gel's (its state at the critical volume): the skin's modulus does not move it, the defect
    size (through V_c/V_g) by a fraction of a kelvin. For the paper's chi it sits near
    chi = 1/2 (298.4 K), so rho_c(330 K)/rho_c(310 K) is far above the 2.23/1.58 needed."""
    from blistercli.physics import scaling
    R, TT = np.meshgrid(np.linspace(0.5, 2.3, 10) * RHO0, np.linspace(310.0, 335.0, 10), indexing="ij")
    T0 = []
    for values in ({}, {"skin.modulus_factor": 40.0}, {"skin.modulus_factor": 400.0, "skin.R0_m": 1.2e-3}):
        model = DEFAULT.with_values(values)
        T0.append(scaling.boundary_T0(sb.fit_eq5(R, TT, sb.beta(model, curve, R, TT)[0])[0]))
    assert T0[1] == pytest.approx(T0[0], rel=1e-9) and abs(T0[2] - T0[0]) < 1.0
    theta = (0.5 - gel.CHI_MODELS["paper"].a0) / gel.CHI_MODELS["paper"].b0
    assert theta - 1.0 < T0[0] < theta + 3.0
    assert (330.0 - T0[0]) / (310.0 - T0[0]) > 2 * 2.23 / 1.58


def test_largest_defect_quantiles_match_sampled_maxima():
    """The order statistic behind the lattice criterion, against 4000 sampled lattices."""
    rng = np.random.default_rng(3)
    maxima = np.max(1.0 + 0.1 * rng.standard_normal((4000, 400)), axis=1)
    assert np.median(maxima) == pytest.approx(lattice_criterion.largest_defect(0.5, 400, 0.1), abs=0.003)
    assert np.mean(maxima < lattice_criterion.largest_defect(0.999, 400, 0.1)) > 0.995


def test_lattice_criterion_of_identical_defects_is_the_single_blister_gamma(curve):
    """With every radius R0 the equal-pressure lattice is the single blister."""
    rho, T = np.array([0.8, 1.3, 2.0]) * RHO0, np.array([315.0, 325.0, 330.0])
    g1 = sb.inflation_ratio(DEFAULT, curve, rho, T, samples=4000)
    gl = lattice_criterion.lattice_inflation_ratio(DEFAULT, curve, rho, T, np.ones(5), samples=4000)
    np.testing.assert_allclose(gl, g1, rtol=2e-3)


def test_fig5a_statements(curve):
    """310 K: small V*, flat; 320 K: inflated to near the gel's hot equilibrium."""
    v310, i310 = sb.reached_equilibrium(DEFAULT, curve, np.array([RHO0]), np.array([310.0]))
    v320, i320 = sb.reached_equilibrium(DEFAULT, curve, np.array([RHO0]), np.array([320.0]))
    assert not i310[0] and v310[0] < 0.3
    hot = DEFAULT.gel.equilibrium_reduced_volume(320.0, RHO0)
    assert i320[0] and v320[0] == pytest.approx(hot, abs=0.06)


def test_equilibria_alternate_stable_unstable_and_reached_is_first(curve):
    eqs = sb.equilibria(DEFAULT, curve, RHO0, 310.0)
    assert len(eqs) == 3 and [s for _, s in eqs] == [True, False, True]
    v, _ = sb.reached_equilibrium(DEFAULT, curve, np.array([RHO0]), np.array([310.0]))
    assert v[0] == pytest.approx(eqs[0][0], rel=1e-6)
    # at each equilibrium forcing equals resisting pressure
    J_s = float(sb.swelling_reference(DEFAULT, RHO0)[0])
    for vs, _ in eqs:
        Pg = sb.forcing_pressure(DEFAULT, vs, RHO0, 310.0, J_s)
        P = sb.resisting_pressure(DEFAULT, curve, vs * DEFAULT.gel_volume_m3, RHO0, 310.0)
        assert Pg == pytest.approx(P, rel=1e-8)


def test_gamma_equals_beta_where_forcing_falls_and_resisting_rises(curve):
    # large V_g: V*_c small, P_g nearly constant and falling on [0, V*_c]
    p = DEFAULT.with_values({"site.gel_volume_m3": DEFAULT.gel_volume_m3 * 1e4, "skin.modulus_factor": 1.0})
    rho, T = np.array([RHO0, 2 * RHO0]), np.array([320.0, 330.0])
    b = sb.beta(p, curve, rho, T)[0]
    g = sb.inflation_ratio(p, curve, rho, T, samples=2000)
    np.testing.assert_allclose(g, b, rtol=1e-6)


def test_beta_falls_with_rho_and_rises_with_T(curve):
    rho_rel = np.linspace(0.5, 2.3, 25)
    T = np.linspace(310.0, 335.0, 26)
    b, _, _, gamma = sb.phase_grid(DEFAULT, curve, rho_rel, T)
    assert np.all(np.diff(b, axis=0) < 0) and np.all(np.diff(b, axis=1) > 0)


def test_paper_model_beta_is_exactly_linear_in_1_over_rho_and_T_over_rho(curve):
    """With J_c and f fixed (one J_s, no delamination), eq. 5 holds to round-off."""
    p = DEFAULT.with_values({"gel.chi": gel.CHI_MODELS["paper"], "gel.reference_swelling": "rho0",
                             "skin.G0_J_per_m2": np.inf})
    rho_rel, T = np.linspace(0.5, 2.3, 15), np.linspace(305.0, 335.0, 13)
    R, TT = np.meshgrid(rho_rel * RHO0, T, indexing="ij")
    b = sb.beta(p, curve, R, TT)[0]
    coef, rms, worst = sb.fit_eq5(R, TT, b)
    assert worst < 1e-9 * np.max(np.abs(b))
    # boundary beta = 1 against eq. 6
    Ts = np.array([312.0, 320.0, 330.0])
    rho_c = criteria.boundary(p, curve, Ts, criterion="beta")
    eq6 = (coef[1] + coef[2] * Ts) / (1.0 - coef[0])
    ok = np.isfinite(rho_c)
    assert ok.any()
    np.testing.assert_allclose(rho_c[ok], eq6[ok], rtol=1e-8)


@pytest.mark.parametrize("chi_model", ["paper", "cai-suo"])
def test_linearity_needs_one_swelling_reference(curve, chi_model):
    """chi linear in T keeps eq. 5 exact at fixed J_c (both models); a J_s that
    depends on rho (the default, each gel swells to its own J_s) breaks it."""
    R, TT = np.meshgrid(np.linspace(0.5, 2.3, 10) * RHO0, np.linspace(310.0, 335.0, 10), indexing="ij")
    fixed = DEFAULT.with_values({"gel.chi": gel.CHI_MODELS[chi_model], "gel.reference_swelling": "rho0"})
    b = sb.beta(fixed, curve, R, TT)[0]
    assert sb.fit_eq5(R, TT, b)[2] < 1e-9 * np.max(np.abs(b))
    b = sb.beta(fixed.with_values({"gel.reference_swelling": "per-rho"}), curve, R, TT)[0]
    assert sb.fit_eq5(R, TT, b)[1] > 1e-3 * np.max(np.abs(b))


def test_the_best_compromise_is_found_from_any_start(curve):
    fits = [quasistatic.best_compromise(DEFAULT.with_values({"skin.modulus_factor": m}), curve, LATTICE,
                                        STATEMENTS, BOUNDS) for m in (30.0, 600.0)]
    (a, ma, sa), (b, mb, sb_) = fits
    assert sa.converged and sb_.converged
    assert a.skin.modulus_factor == pytest.approx(b.skin.modulus_factor, rel=1e-3)
    assert ma.min() == pytest.approx(mb.min(), abs=1e-6)
    # and the defaults (calibrated on the ensembles) sit within a few per cent of it
    assert DEFAULT.skin.modulus_factor == pytest.approx(a.skin.modulus_factor, rel=0.1)


def test_phase_diagram_command(tmp_path):
    out = tmp_path / "pd.h5"
    invoke("phase-diagram", "--out", out, "--rho-points", "20", "--T-points", "16", "--plot",
           "--modulus-law", "constant", "--material", "neo-hookean", cwd=tmp_path, check=True)
    from blistercli.store import phase as phase_file
    d = phase_file.read(out)
    assert d.beta.shape == (20, 16) and d.V_eq_star.shape == (20, 16)
    assert d.rho_rel[0] == pytest.approx(0.5) and d.T_K[-1] == pytest.approx(335.0)
    assert np.all(np.isfinite(d.coef))
    assert list(d.boundary_T_K) == [310.0, 320.0, 330.0]
    # the paper's law: inflation is favoured by T, hindered by rho: the boundary rises with T
    for rho_c in (d.rho_rel_gamma, d.rho_rel_lattice):
        assert np.all(np.diff(rho_c) > 0) and np.all(np.isfinite(rho_c))
    # Fig. 6a's lattice line runs across the map, through the table's points (issue 36)
    from blistercli.workflows.phasediagram import LATTICE_CURVE_POINTS
    assert d.curve_T_K[0] == 305.0 and d.curve_T_K[-1] == 335.0 and d.curve_T_K.size == LATTICE_CURVE_POINTS
    finite = np.isfinite(d.rho_rel_lattice_curve)
    assert finite.sum() >= 5
    np.testing.assert_allclose(np.interp(d.boundary_T_K, d.curve_T_K[finite], d.rho_rel_lattice_curve[finite]),
                               d.rho_rel_lattice, rtol=2e-3)
    with h5py.File(out) as f:                           # the layout: units beside the coefficients
        assert all(f.attrs[f"beta{k}_units"] for k in range(3))
    assert (tmp_path / "pd.boundary.csv").read_text().startswith("T_K,")
    for fig in ("fig5a", "fig6a", "fig6bc"):
        assert (tmp_path / f"pd-{fig}.png").stat().st_size > 10000
    # the numbers of the map, beside its figure: one row per cell, the criterion clipped as drawn
    import csv
    rows = list(csv.DictReader(line for line in (tmp_path / "pd-fig6a.csv").open() if not line.startswith("#")))
    cells = [r for r in rows if r["series"].startswith("map")]
    assert len(cells) == 20 * 16 and all(-1.0 <= float(r["value"]) <= 1.0 for r in cells if r["value"])
    # vector output on request (issue 36: --plot wrote PNG only)
    out = invoke("phase-diagram", "--out", out, "--rho-points", "20", "--T-points", "16", "--plot", "--format", "svg",
                 "--modulus-law", "constant", "--material", "neo-hookean", cwd=tmp_path, check=True).stdout
    assert sum(line.endswith(".svg") for line in out.splitlines()) == 3


@pytest.mark.parametrize("yaml_text, words", [
    ("grid: {rho_rel_min: 3, rho_rel_max: 2}\n", ["grid.rho_rel_min", "grid.rho_rel_max"]),
    ("grid: {T_min_K: 200}\n", ["grid.T_min_K", "273.15"]),
    ("gel: {chi_model: paperr}\n", ["gel.chi_model", "paper"]),
    ("site: {gel_volume_m3: -1}\n", ["site.gel_volume_m3"]),
    ("gel: {volume_per_site_m3: 1e-9}\n", ["gel.volume_per_site_m3", "site.gel_volume_m3"]),   # before 0.7
    ("gel_volume_m3: 1e-9\n", ["gel_volume_m3", "site.gel_volume_m3"]),   # the layout before 0.4
])
def test_phase_diagram_bad_input(tmp_path, yaml_text, words):
    cfg = tmp_path / "p.yaml"
    cfg.write_text(yaml_text)
    out = tmp_path / "pd.h5"
    assert_one_line_error(invoke("phase-diagram", "--config", cfg, "--out", out, cwd=tmp_path), *words)
    assert not out.exists()


def test_the_phase_example_config_lists_every_key_with_its_default():
    """configs/phase-example.yaml says it holds every key with its default: check both."""
    import yaml
    from blistercli.config.resources import shipped
    from blistercli.config.schema import validate
    raw = yaml.safe_load(shipped("phase-example.yaml").read_text())
    assert set(raw) == set(phase.SCHEMA)
    for section, f in phase.SCHEMA.items():
        if f.kind is not dict:
            assert raw[section] == f.default, section
            continue
        defaults = validate({}, f.items, section)
        assert set(raw[section]) == set(defaults), section
        for key, value in defaults.items():
            shown = raw[section][key]
            assert shown == (pytest.approx(value, rel=1e-9) if isinstance(value, float) else value), \
                f"{section}.{key}: example {shown!r}, default {value!r}"
    assert phase.resolve(raw).hash == phase.resolve({}).hash


def test_phase_diagram_marks_the_users_conditions(tmp_path):
    cfg = tmp_path / "p.yaml"
    cfg.write_text("grid: {rho_points: 12, T_points: 10, boundary_T_K: [312, 318]}\n"
                   "conditions: [{rho_rel: 1.2, T_K: 315}, {rho_rel: 0.8, T_K: 325}]\n")
    proc = invoke("phase-diagram", "--config", cfg, "--out", tmp_path / "pd.h5", "--plot", cwd=tmp_path, check=True)
    printed = proc.stdout.split()
    assert printed[0].endswith("pd.h5") and {p.rsplit("-", 1)[-1] for p in printed[1:]} == {"fig5a.png", "fig6a.png", "fig6bc.png"}
    from blistercli.store import phase as phase_file
    assert phase_file.read(tmp_path / "pd.h5").config["conditions"] == [{"rho_rel": 1.2, "T_K": 315.0},
                                                                         {"rho_rel": 0.8, "T_K": 325.0}]


def test_conditions_off_the_grid_are_said_and_observations_are_refused_for_a_diagram(tmp_path):
    """Issue 34: a condition outside the grid is named, not dropped without a word; plot
    --observations on a phase diagram says where its conditions go instead."""
    cfg = tmp_path / "p.yaml"
    cfg.write_text("grid: {rho_points: 6, T_points: 5, boundary_T_K: [312]}\n"
                   "conditions: [{rho_rel: 1.2, T_K: 315}, {rho_rel: 3.0, T_K: 315}]\n")
    proc = invoke("phase-diagram", "--config", cfg, "--out", tmp_path / "pd.h5", cwd=tmp_path, check=True)
    assert "1 of the conditions lie outside the grid" in proc.stderr and "3 rho0 315 K" in proc.stderr
    (tmp_path / "obs.yaml").write_text("observations: [{rho_rel: 1, T_K: 320, blisters: true}]\n")
    assert_one_line_error(invoke("plot", tmp_path / "pd.h5", "--observations", "obs.yaml", cwd=tmp_path),
                          "--observations", "phase-diagram", "conditions:")


def test_a_diagram_of_other_inputs_is_not_replaced_without_force(tmp_path):
    """A diagram of other inputs, whose figures lie beside it, is replaced only when asked."""
    out = tmp_path / "pd.h5"
    invoke("phase-diagram", "--rho-points", "4", "--T-points", "3", "--out", out, cwd=tmp_path, check=True)
    before = out.stat().st_mtime_ns
    assert_one_line_error(invoke("phase-diagram", "--rho-points", "5", "--T-points", "3", "--out", out, cwd=tmp_path),
                          "--out", "other inputs", "--force")
    assert out.stat().st_mtime_ns == before
    invoke("phase-diagram", "--rho-points", "5", "--T-points", "3", "--out", out, "--force", cwd=tmp_path, check=True)
    t = tmp_path / "t.h5"
    invoke("pv-table", "--rho-rel", "1", "--out", t, cwd=tmp_path, check=True)
    assert_one_line_error(invoke("pv-table", "--rho-rel", "2", "--out", t, cwd=tmp_path), "--out", "other inputs")
