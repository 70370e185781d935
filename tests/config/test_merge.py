"""A merge that says what it does: base chains, empty sections and --set never change a
parameter without a word (issue 34)."""
import pytest
import yaml

from helpers import assert_one_line_error, invoke

BASE = {"name": "b", "replicates": 1, "lattice": {"sites": 3}, "cases": [{"rho_rel": 1.0, "T_K": 320.0}],
        "skin": {"modulus_factor": 2.0, "R0_m": 5e-4}, "grid": {"rho_rel": [1.5], "T_K": [320.0, 330.0]}}


def _files(tmp_path, child_text, base=BASE):
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(base))
    (tmp_path / "child.yaml").write_text("base: base.yaml\n" + child_text)
    return tmp_path / "child.yaml"


def _refused(tmp_path, *args, words):
    proc = invoke("ensemble", *args, "--out", tmp_path / "out", cwd=tmp_path)
    assert_one_line_error(proc, *words)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("child_text, section", [("skin:\n", "skin"), ("skin: {}\n", "skin"),
                                                 ("grid: {}\n", "grid")])
def test_an_empty_section_over_a_bases_is_refused_naming_both_files(tmp_path, child_text, section):
    _refused(tmp_path, _files(tmp_path, child_text), words=[section, "child.yaml", "base.yaml", "remove"])


def test_a_child_that_changes_one_key_keeps_the_bases_others(tmp_path):
    from blistercli.config import ensemble as config
    spec = config.load(_files(tmp_path, "skin: {modulus_factor: 3.0}\n"))
    assert spec.model.skin.modulus_factor == 3.0 and spec.model.skin.R0_m == 5e-4


@pytest.mark.parametrize("setting, words", [
    ("skin={modulus_factor: 150}", ["skin is a section", "skin.R0_m"]),
    ("seed=", ["seed= gives no value", "seed=null"]),
    ("base=other.yaml", ["base is named in a config file"]),
])
def test_set_refuses_what_would_change_more_than_it_names(tmp_path, setting, words):
    _refused(tmp_path, _files(tmp_path, ""), "--set", setting, words=["--set", *words])


def test_a_key_set_twice_is_refused(tmp_path):
    _refused(tmp_path, _files(tmp_path, ""), "--set", "lattice.sites=4", "--set", "lattice.sites=5",
             words=["lattice.sites is set twice"])


def test_null_still_asks_for_a_keys_default(tmp_path):
    from blistercli.config import ensemble as config
    spec = config.load(_files(tmp_path, ""), changes=config.parse_set(["skin.modulus_factor=null"]))
    assert spec.model.skin.modulus_factor == 1.0          # the default skin's null: the paper's E


def test_a_bad_key_inside_a_base_names_the_base(tmp_path):
    _refused(tmp_path, _files(tmp_path, "", base=dict(BASE, lattice={"sites": 1})),
             words=["base (base.yaml): lattice.sites", "[2, 400]"])


def test_a_base_that_is_a_folder_is_called_one(tmp_path):
    (tmp_path / "base.yaml").mkdir()
    (tmp_path / "child.yaml").write_text("base: base.yaml\n")
    _refused(tmp_path, tmp_path / "child.yaml", words=["base", "is a folder"])


def test_a_chain_of_bases_too_deep_is_one_line_not_a_traceback(tmp_path):
    (tmp_path / "c0.yaml").write_text(yaml.safe_dump(BASE))
    for i in range(1, 200):
        (tmp_path / f"c{i}.yaml").write_text(f"base: c{i - 1}.yaml\n")
    _refused(tmp_path, tmp_path / "c199.yaml", words=["base", "chain of more than", "merge"])


@pytest.mark.parametrize("extra, words", [
    ({"cases": [{"rho_rel": 1.0, "T_K": 320.0}, {"rho_rel": 1.0, "T_K": 320.0}]}, ["cases[0] and cases[1]"]),
    ({"cases": [{"rho_rel": 1.0, "T_K": 320.0}], "grid": {"rho_rel": [1.0], "T_K": [320.0]}}, ["cases[0] and grid:"]),
    ({"alpha": [0.5, 0.5]}, ["alpha 0.5 is given twice"]),
])
def test_a_condition_given_twice_is_refused(tmp_path, extra, words):
    (tmp_path / "c.yaml").write_text(yaml.safe_dump({"replicates": 1, "lattice": {"sites": 3}, **extra}))
    _refused(tmp_path, tmp_path / "c.yaml", words=["given twice", *words])


def test_a_million_cases_are_refused_before_any_is_made(tmp_path):
    (tmp_path / "c.yaml").write_text(yaml.safe_dump({"grid": {"rho_rel": [0.5 + i * 1e-3 for i in range(1000)],
                                                              "T_K": [310.0 + i * 1e-2 for i in range(1000)]}}))
    _refused(tmp_path, tmp_path / "c.yaml", words=["grid", "1000000 cases", "split"])


@pytest.mark.parametrize("raw, where", [
    ({"skin": {"E_Pa": 1e6, "modulus_factor": 3.0}}, "skin"),
    ({"cases": [{"rho_rel": 1.0, "T_K": 320.0, "skin": {"E_Pa": 1e6, "modulus_factor": 3.0}}]}, "cases[0].skin"),
])
def test_e_beside_a_modulus_factor_is_refused_not_silently_preferred(tmp_path, raw, where):
    (tmp_path / "c.yaml").write_text(yaml.safe_dump({"replicates": 1, "lattice": {"sites": 3},
                                                    "cases": [{"rho_rel": 1.0, "T_K": 320.0}], **raw}))
    _refused(tmp_path, tmp_path / "c.yaml", words=[where, "both E_Pa and modulus_factor", "give one"])


def test_a_case_that_changes_the_runs_material_is_told_where_the_key_lives(tmp_path):
    (tmp_path / "c.yaml").write_text("replicates: 1\nlattice: {sites: 3}\n"
                                     "cases: [{rho_rel: 1, T_K: 320, skin: {material: neo-hookean}}]\n")
    _refused(tmp_path, tmp_path / "c.yaml", words=["cases[0].skin.material", "the run's skin.material"])


def test_an_extensibility_the_neo_hookean_skin_ignores_is_said(caplog):
    from blistercli.config import phase
    with caplog.at_level("WARNING", logger="blistercli"):
        phase.resolve({"skin": {"material": "neo-hookean", "extensibility": 10.0}})
    assert "skin.extensibility = 10.0 is not used" in caplog.text
