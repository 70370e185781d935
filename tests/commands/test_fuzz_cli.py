"""Fuzzing every command's options through the real entry point (in process, for speed).

Every case ends with exit code 0 and an output, or exit code 2 and one line on
stderr; never a traceback, never a partial output file.
"""

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from blistercli.commands.main import main

numbers = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**6, 10**6),
                    st.sampled_from(["abc", "", "1e-3", "-0", "nan", "inf", "1,2"]))
SETTINGS = settings(max_examples=80, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])


def _check(capsys, tmp_path, argv, out):
    code = main(argv)
    err = capsys.readouterr().err.strip().splitlines()
    assert code in (0, 2), (argv, err)
    assert "Traceback" not in "\n".join(err)
    if code == 2:
        assert len([l for l in err if l.startswith("error:")]) == 1, err
        assert not out.exists()
    assert not list(tmp_path.glob("**/.*.tmp"))
    return code


@SETTINGS
@given(opt=st.sampled_from(["--R0-m", "--H-m", "--E-Pa", "--rho-rel", "--T-K", "--G0", "--nodes", "--v-max"]),
       value=numbers)
def test_fuzz_pv_table_options(capsys, tmp_path_factory, opt, value):
    d = tmp_path_factory.mktemp("pv")
    out = d / "t.h5"
    if opt in ("--nodes",) and isinstance(value, int) and 8 <= value <= 200 and value != 40:
        value = 200 + abs(value)      # keep the suite fast: other node counts re-solve the curve
    _check(capsys, d, ["-q", "pv-table", "--out", str(out), opt, str(value)], out)


@SETTINGS
@given(opt=st.sampled_from(["--rho-points", "--T-points", "--chi-model"]), value=numbers)
def test_fuzz_phase_diagram_options(capsys, tmp_path_factory, opt, value):
    d = tmp_path_factory.mktemp("pd")
    out = d / "p.h5"
    if opt != "--chi-model" and isinstance(value, int) and value > 60:
        value = -value                # a big grid is correct but slow; its range check is tested
    _check(capsys, d, ["-q", "phase-diagram", "--out", str(out), opt, str(value),
                       "--rho-points", "6", "--T-points", "5"] if opt == "--chi-model" else
           ["-q", "phase-diagram", "--out", str(out), opt, str(value)], out)


def _check_ensemble(capsys, d, base, n_jobs):
    """One ensemble case: exit 0 with both outputs, or exit 2 with one error line and no
    results.h5. Returns the exit code (None: the config is not YAML)."""
    import yaml
    cfg = d / "c.yaml"
    try:
        cfg.write_text(yaml.safe_dump(base))
    except yaml.YAMLError:
        return None
    out = d / "o"
    code = main(["-q", "ensemble", str(cfg), "--out", str(out), "--n-jobs", n_jobs])
    err = capsys.readouterr().err.strip().splitlines()
    assert code in (0, 2), (base, err)
    assert "Traceback" not in "\n".join(err)
    if code == 2:
        assert len([l for l in err if l.startswith("error:")]) == 1, err
        assert not (out / "results.h5").exists()
    else:
        assert (out / "results.h5").exists() and (out / "summary.csv").exists()
    return code


BASE = {"replicates": 1, "lattice": {"sites": 3}, "alpha": [1.0], "read": {"water_fraction": 0.05}}


@SETTINGS
@given(key=st.sampled_from(["seed", "replicates", "n_jobs", "lattice", "alpha", "cases", "skin",
                            "gel", "integrator", "name", "bogus"]),
       value=st.one_of(numbers, st.lists(numbers, max_size=2),
                       st.dictionaries(st.sampled_from(["sites", "rtol", "R0_m", "rho_rel", "T_K", "x"]),
                                       numbers, max_size=2)),
       n_jobs=st.sampled_from(["1", "0", "-3", "x", "2"]))
def test_fuzz_ensemble_configs_and_options(capsys, tmp_path_factory, key, value, n_jobs):
    _check_ensemble(capsys, tmp_path_factory.mktemp("en"), dict(BASE, **{key: value}), n_jobs)


def test_the_ensemble_check_sees_both_outcomes(capsys, tmp_path):
    """The fuzzing's checks are reached on both branches: a valid config runs (exit 0, both
    outputs there), a bad value is refused (exit 2, one line, no results.h5)."""
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    assert _check_ensemble(capsys, tmp_path / "a", BASE, "1") == 0
    assert _check_ensemble(capsys, tmp_path / "b", dict(BASE, replicates=-1), "1") == 2
