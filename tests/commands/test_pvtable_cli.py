"""`blister pv-table` through the command line."""
import h5py
import numpy as np
import pytest

from helpers import assert_one_line_error, invoke


@pytest.fixture(scope="module")
def table(tmp_path_factory):
    d = tmp_path_factory.mktemp("pv")
    out = d / "pv.h5"
    proc = invoke("pv-table", "--out", out, "--R0-m", "1e-3", "--rho-rel", "1", "--T-K", "310",
               "--T-K", "320", cwd=d, check=True)
    return out, proc


def test_layout_units_and_stamp(table):
    out, _ = table
    with h5py.File(out) as f:
        assert f.attrs["package"] == "blistercli" and f.attrs["package_version"]
        assert len(f.attrs["input_hash"]) == 16 and "cases" in f.attrs["inputs"]
        import json
        made = json.loads(f.attrs["provenance"])                      # for the reader: how it was made
        assert made["versions"]["numpy"] == np.__version__ and made["versions"]["h5py"] == h5py.__version__
        assert made["python"] and made["platform"] and made["made_utc"].endswith("Z") and made["command"]
        m = f["master"]
        for name in ("v", "p", "g", "pole_stretch"):
            assert m[name].dtype == np.float64 and m[name].ndim == 1
        for ds in m.values():
            assert ds.attrs["units"] is not None and ds.attrs["description"]
        v = m["v"][()]
        assert np.all(np.diff(v) > 0) and v[0] < 0.01 and v[-1] >= 8
        # the default skin, Gent's at J_m = 97.2 (gent-skin measurements: 1.9725 at 3.498)
        assert m.attrs["p_max"] == pytest.approx(1.97250536, rel=1e-8)
        assert m.attrs["v_at_max"] == pytest.approx(3.49788611, rel=1e-8)
        assert m.attrs["p_min"] == pytest.approx(1.89184266, rel=1e-8)
        cases = f["cases"]
        assert len(cases) == 2
        for c in cases.values():
            for name in ("V_m3", "P_Pa", "neck_radius_m"):
                assert c[name].attrs["units"]
            assert c.attrs["P_c_Pa"] > 0 and c.attrs["V_d_m3"] > 0
            assert np.all(np.diff(c["neck_radius_m"][()]) >= 0)


def test_the_papers_neo_hookean_skin_is_one_option_away(tmp_path):
    out = tmp_path / "nh.h5"
    invoke("pv-table", "--out", out, "--material", "neo-hookean", cwd=tmp_path, check=True)
    with h5py.File(out) as f:
        assert f["master"].attrs["p_max"] == pytest.approx(1.87917347, rel=1e-8)
        assert f["master"].attrs["v_at_max"] == pytest.approx(2.79667235, rel=1e-8)


def test_rerun_with_same_inputs_is_cached(table):
    out, _ = table
    mtime = out.stat().st_mtime_ns
    proc = invoke("pv-table", "--out", out, "--R0-m", "1e-3", "--rho-rel", "1", "--T-K", "310",
               "--T-K", "320", cwd=out.parent, check=True)
    assert "cached" in proc.stdout and out.stat().st_mtime_ns == mtime
    proc = invoke("pv-table", "--out", out, "--R0-m", "1e-3", "--rho-rel", "1", "--T-K", "310",
               "--T-K", "320", "--force", cwd=out.parent, check=True)
    assert "cached" not in proc.stdout and out.stat().st_mtime_ns != mtime


def test_yaml_config(tmp_path):
    cfg = tmp_path / "t.yaml"
    cfg.write_text("cases:\n  - {skin: {R0_m: 2.0e-3, H_m: 2.0e-5, E_Pa: 1.0e6, G0_J_per_m2: .inf}}\n")
    out = tmp_path / "t.h5"
    invoke("pv-table", "--config", cfg, "--out", out, cwd=tmp_path, check=True)
    from blistercli.store import pvtable
    table = pvtable.read(out)
    (c,) = table.cases
    assert np.isinf(c.V_d_m3)                           # never delaminates
    # without delamination the peak is the fixed-neck maximum, P_c = p_max mu H / R0
    assert c.P_c_Pa == pytest.approx(table.master.p_max * 1e6 / 3 * 2e-5 / 2e-3)


@pytest.mark.parametrize("args, words", [
    (["--H-m", "0"], ["--H-m", "out of range"]),           # the option typed, not cases[0]'s key
    (["--R0-m", "-1e-3"], ["--R0-m"]),
    (["--E-Pa", "-5"], ["--E-Pa"]),
    (["--rho-rel", "0"], ["--rho-rel"]),
    (["--T-K", "500"], ["--T-K", "273.15"]),
    (["--G0", "-0.1"], ["G0"]),
    (["--T-K", "abc"], ["abc"]),
])
def test_bad_input_is_one_line_exit_2_no_file(tmp_path, args, words):
    out = tmp_path / "bad.h5"
    proc = invoke("pv-table", "--out", out, *args, cwd=tmp_path)
    assert_one_line_error(proc, *words)
    assert not out.exists() and not list(tmp_path.glob(".bad.h5*"))


def test_unwritable_output(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        proc = invoke("pv-table", "--out", ro / "x.h5", cwd=tmp_path)
        if proc.returncode == 0:      # root ignores permission bits
            pytest.skip("running as a user who can write anywhere")
        assert_one_line_error(proc, "--out")
    finally:
        ro.chmod(0o700)
    proc = invoke("pv-table", "--out", tmp_path, cwd=tmp_path)
    assert_one_line_error(proc, "--out", "directory")


def test_yaml_errors(tmp_path):
    cfg = tmp_path / "bad.yaml"
    cfg.write_text("cases:\n  - {R0_m: 1e-3\n")
    assert_one_line_error(invoke("pv-table", "--config", cfg, "--out", tmp_path / "o.h5", cwd=tmp_path),
                          "line")
    cfg.write_text("nodez: 30\n")
    assert_one_line_error(invoke("pv-table", "--config", cfg, "--out", tmp_path / "o.h5", cwd=tmp_path),
                          "nodez", "nodes")


def test_a_case_in_the_old_flat_layout_says_where_its_keys_went(tmp_path):
    cfg = tmp_path / "old.yaml"
    cfg.write_text("cases:\n  - {R0_m: 2.0e-3, E_Pa: 1.0e6}\n")
    assert_one_line_error(invoke("pv-table", "--config", cfg, "--out", tmp_path / "o.h5", cwd=tmp_path),
                          "cases[0].R0_m", "cases[0].skin.R0_m")


@pytest.mark.parametrize("args, option", [(["--T-K", "40"], "--T-K"), (["--R0-m", "-1"], "--R0-m")])
def test_a_bad_option_is_named_as_typed(tmp_path, args, option):
    """The error names the option typed, not cases[0].T_K, a key the user never wrote."""
    assert_one_line_error(invoke("pv-table", *args, "--out", tmp_path / "t.h5", cwd=tmp_path), option, "out of range")
