"""One model, one vocabulary: every command describes the same skin with the same words;
the package works from any folder."""
import numpy as np
import pytest
import yaml

from blistercli.config import ensemble as config
from blistercli.config import phase, resources, sections
from blistercli.config import pvtable as pvtable_config
from blistercli.config.schema import validate
from blistercli.constants import RHO0
from blistercli.store import cache
from blistercli.store import ensemble as ensemble_store
from blistercli.store import pvtable
from helpers import invoke, run


@pytest.mark.parametrize("law", ["constant", "collapse"])
def test_the_three_commands_give_one_case_the_same_critical_pressure(tmp_path, law):
    """(rho0, 320 K) under each modulus law, on the default skin: pv-table's P_c, the phase
    diagram's and the ensemble's are one number, to round-off."""
    from blistercli.store import curves
    invoke("pv-table", "--rho-rel", "1", "--T-K", "320", "--modulus-law", law, "--out", tmp_path / "t.h5",
           cwd=tmp_path, check=True)
    table = pvtable.read(tmp_path / "t.h5").cases[0].P_c_Pa
    model = phase.resolve({"skin": {"modulus_law": law}}).model
    curve = curves.master_curve(model.skin.curve_inputs())
    diagram = float(model.skin.critical(curve, RHO0, 320.0)[1])
    cfg = tmp_path / "e.yaml"
    cfg.write_text(yaml.safe_dump({"replicates": 1, "lattice": {"sites": 3}, "skin": {"modulus_law": law},
                                   "cases": [{"rho_rel": 1.0, "T_K": 320.0}]}))
    invoke("ensemble", cfg, "--out", tmp_path / "e", "-q", cwd=tmp_path, check=True)
    ensemble = ensemble_store.read_results(tmp_path / "e").case("rho1.00_T320K").P_c_Pa
    assert table == pytest.approx(diagram, rel=1e-14) and ensemble == pytest.approx(diagram, rel=1e-14)
    # and the shared skin is the law's null factor's, under the law (P_c ~ E)
    paper_skin = float(model.with_values({"skin.modulus_factor": 1.0, "skin.modulus_law": "constant"})
                       .skin.critical(curve, RHO0, 320.0)[1])
    factor = model.skin.modulus_factor * (1.0 if law == "constant" else _phi_ratio(320.0) ** 2.25)
    assert table / paper_skin == pytest.approx(factor, rel=1e-12)


def _phi_ratio(T, rho=RHO0):
    """phi_eq(T) / phi_eq(310 K) of the default gel, from eq. 1's roots directly."""
    from blistercli.physics import gel
    J = [gel.swelling_equilibrium(t, rho, gel.CHI_MODELS["paper"], 3.0) for t in (T, 310.0)]
    return J[1] / J[0]


def test_a_case_carries_its_own_skin_keys_and_a_grid_names_every_pair(default_curve):
    """A case's skin: {...} is the run's skin with those keys replaced, for that case only;
    the resolved config records only the keys given. grid: is the cartesian product."""
    from blistercli.workflows.ensemble.cases import case_setups
    spec = config.resolve({"cases": [{"rho_rel": 1.0, "T_K": 320.0, "skin": {"modulus_factor": 300.0}},
                                     {"rho_rel": 1.0, "T_K": 320.0}],
                           "grid": {"rho_rel": [0.5, 2.0], "T_K": [310.0, 330.0]}})
    own, shared = case_setups(spec, default_curve)[:2]
    alone = case_setups(config.resolve({"cases": [{"rho_rel": 1.0, "T_K": 320.0}], "skin": {"modulus_factor": 300.0}}),
                        default_curve)[0]
    assert own.P_c_Pa == alone.P_c_Pa and shared.P_c_Pa < own.P_c_Pa
    assert spec.resolved["cases"][0]["skin"] == {"modulus_factor": 300.0} and "skin" not in spec.resolved["cases"][1]
    assert [(c.rho_rel, c.T_K) for c in spec.cases[2:]] == [(0.5, 310.0), (0.5, 330.0), (2.0, 310.0), (2.0, 330.0)]
    assert "grid" not in spec.resolved and config.resolve(spec.resolved).hash == spec.hash


def test_every_command_reads_the_shared_sections_with_the_same_defaults():
    """The same defaults, and the same geometry derived from them (the spacing, V_g)."""
    ensemble = config.resolve({"alpha": [1.0]})
    diagram = phase.resolve({})
    derived = {("site", "gel_volume_m3"), ("skin", "modulus_factor"), ("site", "l_over_lc")}
    for name in sections.SECTIONS:
        assert ensemble.resolved[name] == diagram.resolved[name], name
        for key, value in validate({}, sections.SECTIONS[name]).items():
            if (name, key) not in derived:
                assert ensemble.resolved[name][key] == value, (name, key)
    assert ensemble.model == diagram.model and ensemble.lattice == diagram.lattice
    own = sections.calibration_of(ensemble.resolved["skin"])     # the null keys are the skin's calibration
    assert ensemble.model.skin.modulus_factor == own["modulus_factor"]
    assert ensemble.l_over_lc == own["l_over_lc"]
    assert ensemble.lattice.spacing_m > 2 * ensemble.model.skin.R0_m      # separate blisters


def test_the_spacing_is_the_surfaces_and_the_gel_per_site_the_specimens():
    """The defect spacing is a material property: neither the patch size nor the specimen
    moves it (the default is 400 defects over the paper's specimen, 10 mm x 50 mm with its
    ends, to 3 figures). Each site draws on the specimen's volume per surface under it."""
    import math
    cfg = config.resolve({"alpha": [1.0]})
    V, A = math.pi * 0.005**2 * 0.05, 2 * math.pi * 0.005 * 0.05 + 2 * math.pi * 0.005**2
    assert cfg.lattice.spacing_m == pytest.approx(math.sqrt(A) / 20, rel=2e-3)
    assert cfg.model.gel_volume_m3 == pytest.approx(V / A * cfg.lattice.spacing_m ** 2, rel=1e-12)
    other = config.resolve({"alpha": [1.0], "lattice": {"sites": 40}, "specimen": {"diameter_m": 0.008, "length_m": 0.04}})
    assert other.lattice.spacing_m == cfg.lattice.spacing_m
    V8, A8 = math.pi * 0.004**2 * 0.04, 2 * math.pi * 0.004 * 0.04 + 2 * math.pi * 0.004**2
    assert other.model.gel_volume_m3 == pytest.approx(V8 / A8 * cfg.lattice.spacing_m ** 2, rel=1e-12)
    given = config.resolve({"alpha": [1.0], "lattice": {"spacing_m": 3e-3},
                            "specimen": {"diameter_m": 0.02}, "site": {"gel_volume_m3": 1e-8}})
    assert given.lattice.spacing_m == 3e-3 and given.model.gel_volume_m3 == 1e-8
    again = config.resolve(given.resolved)                            # resolving is idempotent
    assert again.resolved == given.resolved and again == given and again.hash == given.hash


def test_resolved_configs_share_no_mutable_defaults():
    a, b = config.resolve_dict({"alpha": [1.0]}), config.resolve_dict({"alpha": [1.0]})
    a["cases"].append({"rho_rel": 1.0, "T_K": 320.0})
    a["lattice"]["sites"] = 7
    assert b["cases"] == [] and b["lattice"]["sites"] == 20
    assert config.resolve({"alpha": [1.0]}).resolved["cases"] == []


def test_the_cache_folder_is_the_users_not_the_working_directorys(monkeypatch, tmp_path):
    monkeypatch.delenv(cache.ENV, raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache.cache_dir() == tmp_path / "xdg" / "blistercli"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert cache.cache_dir() == tmp_path / "home" / ".cache" / "blistercli"
    monkeypatch.setenv(cache.ENV, str(tmp_path / "mine"))
    assert cache.cache_dir() == tmp_path / "mine"


def test_shipped_configs_are_found_from_an_empty_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    shipped = resources.shipped_configs()
    assert {"default", "alpha-sweep", "rho-T", "example"} <= set(shipped)
    for name in ("default", "default.yaml", "configs/default.yaml"):
        assert resources.resolve_config_path(name) == shipped["default"]
    assert resources.shipped("paper/fig9.yaml").is_file()
    proc = invoke("ensemble", "no-such-config", cwd=tmp_path)
    assert proc.returncode == 2 and "default" in proc.stderr and "alpha-sweep" in proc.stderr
    assert "phase-example" not in proc.stderr               # offered only where an ensemble config is wanted


def test_quiet_is_one_option_before_or_after_the_command(tmp_path):
    for args in (("-q", "pv-table"), ("pv-table", "-q")):
        proc = invoke(*args, "--out", tmp_path / "t.h5", "--force", cwd=tmp_path, check=True)
        assert proc.stderr == "" and proc.stdout.strip().endswith("t.h5")
    assert "wrote" in invoke("pv-table", "--out", tmp_path / "t.h5", "--force", cwd=tmp_path).stderr


@pytest.mark.slow
def test_the_console_script_runs_a_shipped_config(tmp_path):
    """The installed entry point itself, from an empty folder, on a shipped config made small."""
    cfg = yaml.safe_load(resources.resolve_config_path("default").read_text())
    cfg.update(replicates=2, alpha=[1.0], lattice=dict(cfg.get("lattice", {}), sites=5))
    (tmp_path / "small.yaml").write_text(yaml.safe_dump(cfg))
    proc = run("ensemble", "small.yaml", "--n-jobs", "2", "-q", cwd=tmp_path, check=True)
    assert proc.stdout.strip() == "runs/default/summary.csv"
    rows = ensemble_store.read_summary(tmp_path / "runs/default")
    assert rows[0]["replicates"] == 2 and np.isfinite(rows[0]["density_mean_per_mm2"])


def test_the_glossary_lists_every_shared_key_with_its_unit_and_default():
    from pathlib import Path
    text = (Path(__file__).parents[2] / "docs" / "glossary.md").read_text()
    rows = {line.split("|")[1].strip().strip("`"): [c.strip() for c in line.split("|")[2:5]]
            for line in text.splitlines() if line.startswith("| `")}
    for section, fields in sections.SECTIONS.items():
        for key, f in fields.items():
            unit, default, _ = rows[f"{section}.{key}"]
            assert unit == (f.unit or "-"), key
            shown = "null" if f.default is None else f"{f.default:g}" if isinstance(f.default, float) else str(f.default)
            assert default == shown, (key, default, shown)


@pytest.mark.parametrize("old, new", [("gel.volume_per_site_m3", "site.gel_volume_m3"),
                                      ("gel.l_over_lc", "site.l_over_lc"),
                                      ("lattice.domain", "lattice.spacing_m")])
def test_a_key_that_moved_section_is_answered_with_where_it_went(old, new):
    from blistercli.errors import InputError
    section, key = old.split(".")
    with pytest.raises(InputError, match=new.replace(".", r"\.")) as exc:
        config.resolve({"alpha": [1.0], section: {key: "paper" if key == "domain" else 0.5}})
    assert exc.value.field == old


def test_the_papers_constant_law_is_one_key_away_with_its_own_calibration():
    """skin.modulus_law alone switches the model: a null modulus_factor and l_over_lc are the
    chosen law's calibration, for the run and for a case that names the other law; a
    factor given stays as given."""
    other = {"constant": "collapse", "collapse": "constant"}[sections.DEFAULT_MODULUS_LAW]
    case = {"rho_rel": 1.0, "T_K": 320.0}
    skin = {"material": "neo-hookean"}                 # the laws' calibrations differ for this skin
    own = sections.calibration_of(dict(skin, modulus_law=other))
    switched = config.resolve({"cases": [case], "skin": dict(skin, modulus_law=other)})
    assert switched.model.skin.modulus_factor == own["modulus_factor"]
    assert switched.l_over_lc == own["l_over_lc"]
    mixed = config.resolve({"cases": [case, dict(case, skin={"modulus_law": other})], "skin": skin})
    assert mixed.resolved["cases"][1]["skin"] == {"modulus_law": other, "modulus_factor": own["modulus_factor"]}
    given = config.resolve({"cases": [dict(case, skin={"modulus_law": other})],
                            "skin": dict(skin, modulus_factor=50.0)})
    assert given.resolved["cases"][0]["skin"] == {"modulus_law": other}
    assert pvtable_config.resolve({"skin": dict(skin, modulus_law=other), "cases": [case]}).cases[0].skin \
        .modulus_factor == own["modulus_factor"]


def test_the_physics_records_defaults_are_the_configs():
    """One default per parameter: SkinParams' field defaults are the skin section's."""
    import dataclasses

    from blistercli.physics.skin import SkinParams
    from blistercli.config import sections
    own = {f.name: f.default for f in dataclasses.fields(SkinParams) if f.default is not dataclasses.MISSING}
    shared = {k: v for k, v in own.items() if k in sections.SKIN and v is not None}
    assert set(shared) >= {"modulus_law", "material", "extensibility", "collapse_exponent"}
    assert shared == {k: sections.SKIN[k].default for k in shared}
