"""`blister describe` and `blister validate` (issue 35): from the schema itself, through the console."""
import pytest
import yaml

from helpers import assert_one_line_error, invoke, run


def test_describe_lists_every_key_from_the_schema_and_one_through_the_console():
    from blistercli.commands.describe import key_rows
    out = invoke("describe", check=True).stdout
    for name, f in key_rows():
        assert f"{name}" in out, name
    proc = run("describe", "skin.extensibility", check=True)
    assert proc.stdout.splitlines()[0].startswith("skin.extensibility: Gent's J_m")
    assert "default 97.2; a number in [0.01, 100000]" in proc.stdout
    assert_one_line_error(invoke("describe", "skn.R0"), "KEY", "did you mean 'skin.R0_m'")


def test_validate_prints_the_resolved_config_and_counts_before_running(tmp_path):
    (tmp_path / "b.yaml").write_text("replicates: 3\nlattice: {sites: 3}\n")
    (tmp_path / "c.yaml").write_text("base: b.yaml\ngrid: {rho_rel: [1, 1.5], T_K: [320, 330]}\n")
    proc = run("validate", "c.yaml", "--set", "seed=9", "--time-one", cwd=tmp_path, check=True)
    body, *notes = proc.stdout.split("\n# ")
    resolved = yaml.safe_load(body)
    assert resolved["seed"] == 9 and resolved["replicates"] == 3 and len(resolved["cases"]) == 4
    assert notes[0].startswith("valid: 4 case(s) x 3 replicate(s) = 12 replicate(s)")
    assert "one replicate of" in notes[1]
    assert not (tmp_path / "runs").exists()                             # nothing ran into a folder
    (tmp_path / "bad.yaml").write_text("base: b.yaml\nlattice:\n")
    assert_one_line_error(invoke("validate", "bad.yaml", cwd=tmp_path), "lattice", "is empty")


def test_info_and_export_describe_a_run_through_the_console(tmp_path):
    import csv
    import io
    (tmp_path / "c.yaml").write_text("replicates: 2\nlattice: {sites: 3}\ncases: [{rho_rel: 1, T_K: 320}]\n")
    invoke("ensemble", "c.yaml", "--out", "r", "-q", cwd=tmp_path, check=True)
    from blistercli.store.ensemble import read_summary
    (row,) = read_summary(tmp_path / "r")
    out = run("info", "r", cwd=tmp_path, check=True).stdout
    assert "an ensemble run" in out and "gent skin (J_m = 97.2)" in out
    assert f"rho1.00_T320K: n = {row['density_mean_per_mm2']:.4g}" in out
    rows = list(csv.DictReader(io.StringIO(run("export", "r", "--csv", cwd=tmp_path, check=True).stdout)))
    assert len(rows) == 2 and all(r["case"] == "rho1.00_T320K" for r in rows)
    import numpy as np
    assert np.mean([float(r["density_per_mm2"]) for r in rows]) == pytest.approx(row["density_mean_per_mm2"])
    invoke("pv-table", "--rho-rel", "1", "--T-K", "320", "--out", "t.h5", cwd=tmp_path, check=True)
    assert "P_c = " in invoke("info", "t.h5", cwd=tmp_path, check=True).stdout
    assert_one_line_error(invoke("export", "t.h5", "--csv", cwd=tmp_path), "RUN", "not an ensemble folder")
