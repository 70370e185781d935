"""Ensembles through the command line: reproducible, resumable, careful with folders."""
import csv

import h5py
import numpy as np
import pytest
import yaml

from blistercli.config import ensemble as config
from blistercli.workflows import ensemble
from blistercli.errors import InputError
from helpers import assert_one_line_error, invoke, neo_hookean, run_case


def _nh(raw):
    """A spec on the neo-Hookean skin, to run on the session's neo-Hookean ``curve``."""
    return config.resolve(neo_hookean(raw))


# a sparse patch (each site on the gel of a 6 x 6 lattice over the specimen): quick runs with blisters
SMALL = {"name": "t", "seed": 7, "replicates": 3, "lattice": {"sites": 6, "spacing_m": 6.93e-3},
         "alpha": [0.5, 4.0], "read": {"water_fraction": 0.25}}


def _write(tmp_path, cfg, name="c.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(cfg))
    return p


def _summary(folder):
    with open(folder / "summary.csv") as fh:
        return list(csv.DictReader(fh))


@pytest.mark.slow
def test_same_numbers_with_one_or_two_workers(tmp_path, monkeypatch):
    from blistercli.workflows.ensemble import runner
    monkeypatch.setattr(runner, "POOL_START_S", 0.0)    # the workers take all but the first
    cfg = _write(tmp_path, SMALL)
    invoke("ensemble", cfg, "--out", tmp_path / "a", "--n-jobs", "1", "-q", cwd=tmp_path, check=True)
    invoke("ensemble", cfg, "--out", tmp_path / "b", "--n-jobs", "2", "-q", cwd=tmp_path, check=True)
    assert _summary(tmp_path / "a") == _summary(tmp_path / "b")
    with h5py.File(tmp_path / "a/results.h5") as fa, h5py.File(tmp_path / "b/results.h5") as fb:
        for case in fa["cases"]:
            for name in ("volume", "neck_radius", "history"):
                a = fa[f"cases/{case}/{name}"][()]
                assert a.shape[0] >= 2 and np.array_equal(a, fb[f"cases/{case}/{name}"][()], equal_nan=True)
        assert fa.attrs["config_hash"] and fa.attrs["seed"] == 7 and fa.attrs["package_version"]
    rows = _summary(tmp_path / "a")
    assert {"case", "rho_rel", "T_K", "alpha", "replicates", "density_mean_per_mm2",
            "density_std_per_mm2", "mean_volume_mm3"} <= set(rows[0])
    lo, hi = (float(r["density_mean_per_mm2"]) for r in rows)
    assert hi > lo
    assert float(rows[1]["mean_volume_mm3"]) < float(rows[0]["mean_volume_mm3"])


def _case_arrays(path):
    """Every dataset of results.h5's cases, checked for the layout: one row per replicate."""
    arrays = {}
    with h5py.File(path) as f:
        for label, g in f["cases"].items():
            reps = int(g.attrs["summary_replicates"])
            for name in ("volume", "defect_radius", "neck_radius", "inflated", "skipped", "steps",
                         "seed_spawn_key"):
                assert g[name].shape[0] == reps and g[name].attrs["units"]
            offsets = g["history_offsets"][()]
            assert offsets.shape == (reps + 1,) and offsets[0] == 0 and offsets[-1] == len(g["history"])
            assert np.all(np.diff(offsets) >= 1)
            arrays.update({(label, name): ds[()] for name, ds in g.items()})
    return arrays


def test_resume_recomputes_only_what_is_missing(tmp_path):
    cfg = _write(tmp_path, SMALL)
    out = tmp_path / "r"
    invoke("ensemble", cfg, "--out", out, "-q", cwd=tmp_path, check=True)
    before = _summary(out)
    written = _case_arrays(out / "results.h5")               # every replicate from memory
    parts = sorted((out / "parts").glob("*.npz"))
    kept = {p: p.stat().st_mtime_ns for p in parts[::2]}
    for p in parts[1::2]:
        p.unlink()
    proc = invoke("ensemble", cfg, "--out", out, cwd=tmp_path, check=True)
    assert f"{len(parts) - len(kept)} of {len(parts)} replicates to run" in proc.stderr
    assert all(p.stat().st_mtime_ns == m for p, m in kept.items())
    assert _summary(out) == before
    resumed = _case_arrays(out / "results.h5")               # half from memory, half from parts
    assert resumed.keys() == written.keys()
    assert all(np.array_equal(resumed[k], written[k], equal_nan=True) for k in written)


def test_a_finished_run_is_left_as_it_is_and_reported_from_its_outputs(tmp_path):
    """Run again with nothing missing: no replicate runs, results.h5 is not rewritten, and the
    densities logged (read back from results.h5) are those of summary.csv."""
    cfg = _write(tmp_path, SMALL)
    out = tmp_path / "r"
    invoke("ensemble", cfg, "--out", out, "-q", cwd=tmp_path, check=True)
    stamp = (out / "results.h5").stat().st_mtime_ns
    proc = invoke("ensemble", cfg, "--out", out, cwd=tmp_path, check=True)
    assert "0 of 6 replicates to run" in proc.stderr and "is up to date" in proc.stderr
    assert (out / "results.h5").stat().st_mtime_ns == stamp
    for row in _summary(out):
        assert f"{row['case']}: n = {float(row['density_mean_per_mm2']):.4g} +-" in proc.stderr


def test_a_folder_with_another_config_is_refused(tmp_path):
    out = tmp_path / "o"
    invoke("ensemble", _write(tmp_path, SMALL), "--out", out, "-q", cwd=tmp_path, check=True)
    other = dict(SMALL, seed=8)
    proc = invoke("ensemble", _write(tmp_path, other, "d.yaml"), "--out", out, cwd=tmp_path)
    assert_one_line_error(proc, "--out", "--force")
    invoke("ensemble", _write(tmp_path, other, "d.yaml"), "--out", out, "--force", "-q",
        cwd=tmp_path, check=True)


@pytest.mark.parametrize("text, words", [
    ("seed: 1\nalpha: [1]\nreplicate: 3\n", ["replicate", "replicates"]),
    ("alpha: [1]\nlattice: {sites: 1}\n", ["lattice.sites", "[2, 400]"]),
    ("alpha: [1]\nlattice: {sites: 2.5}\n", ["lattice.sites", "whole number"]),
    ("alpha: [0]\n", ["alpha[0]"]),
    ("alpha: [1\n", ["line"]),
    ("cases: [{rho_rel: 1.0}]\n", ["cases[0].T_K", "required"]),
    ("cases: [{rho_rel: 1.0, T_K: 320, skin: {modulus_factor: -1}}]\n", ["cases[0].skin.modulus_factor"]),
    ("cases: [{rho_rel: 1.0, T_K: 320, skin: {modulus_law: soft}}]\n", ["cases[0].skin.modulus_law", "collapse"]),
    ("grid: {rho_rel: [1.0]}\n", ["grid.T_K", "both"]),
    ("lattice: {domain: paper}\nalpha: [1]\n", ["lattice.domain", "lattice.spacing_m"]),
    ("seed: 1\n", ["cases"]),
    ("alpha: [1]\nn_jobs: 0\n", ["n_jobs", "-1"]),
])
def test_bad_config_is_one_line_exit_2(tmp_path, text, words):
    cfg = tmp_path / "bad.yaml"
    cfg.write_text(text)
    proc = invoke("ensemble", cfg, "--out", tmp_path / "o", cwd=tmp_path)
    assert_one_line_error(proc, *words)
    assert not (tmp_path / "o" / "results.h5").exists()


def test_case_that_cannot_inflate_is_answered_without_integrating(curve):
    cfg = _nh({"cases": [{"rho_rel": 1.0, "T_K": 320.0}], "replicates": 1,
                                   "lattice": {"sites": 4},
                                   "skin": {"E_Pa": 1e11, "G0_J_per_m2": float("inf")}})  # stiff, never peels
    (setup,) = ensemble.case_setups(cfg, curve)
    out = run_case(cfg, setup, curve, np.random.SeedSequence(1))
    assert out.skipped and out.inflated.sum() == 0 and out.steps == 0


@pytest.mark.parametrize("stall_fraction, tol", [(1e-3, 1e-3), (1e-5, 3e-5)])
def test_skipped_replicates_store_the_state_the_integration_comes_to_rest_in(curve, stall_fraction, tol):
    """The integration stops at read.late_stall_fraction: its final state ("v_late")."""
    """The equal-pressure resting state of a case that cannot inflate, against the
    integration run anyway: it approaches that state as the stall criterion tightens."""
    for rho_rel, T in ((1.0, 310.0), (2.0, 320.0)):
        # the paper's law on a sparse lattice (each site on much gel): the skip rule proves n = 0
        cfg = _nh({"cases": [{"rho_rel": rho_rel, "T_K": T}], "skin": {"modulus_law": "constant"},
                              "lattice": {"sites": 10, "spacing_m": 4.1568e-3},
                              "read": {"late_stall_fraction": stall_fraction}})
        (setup,) = ensemble.case_setups(cfg, curve)
        seed = ensemble.seed_for(cfg.seed, 0, 0)
        rest = run_case(cfg, setup, curve, seed)
        run = run_case(cfg, setup, curve, seed, allow_skip=False)
        assert rest.skipped and not run.skipped and run.inflated_late.sum() == 0
        assert np.all(rest.v > 0)
        np.testing.assert_allclose(run.v_late, rest.v, rtol=tol)
        assert rest.given == pytest.approx(rest.v.sum())


def test_rho_T_case_stops_when_the_gel_stalls_and_conserves_water(curve):
    cfg = _nh({"cases": [{"rho_rel": 1.0, "T_K": 320.0}], "replicates": 1,
                                   "lattice": {"sites": 5}, "skin": {"modulus_factor": 1.0}})
    (setup,) = ensemble.case_setups(cfg, curve)
    out = run_case(cfg, setup, curve, np.random.SeedSequence(2))
    assert not out.skipped
    assert out.v_late.sum() == pytest.approx(out.given, rel=1e-9)
    # the gel is close to its hot equilibrium when it stops driving flow
    from blistercli.constants import RHO0
    from blistercli.physics import gel
    J_eq = gel.swelling_equilibrium(320.0, RHO0, gel.CHI_MODELS["paper"], 3.0)
    assert out.history.V_star[-1] == pytest.approx(1 - J_eq / setup.J_s, abs=0.01)


@pytest.mark.slow
def test_dask_local_cluster_gives_the_same_numbers(tmp_path):
    pytest.importorskip("dask.distributed")
    cfg = _write(tmp_path, SMALL)
    invoke("ensemble", cfg, "--out", tmp_path / "j", "--n-jobs", "1", "-q", cwd=tmp_path, check=True)
    invoke("ensemble", cfg, "--out", tmp_path / "d", "--backend", "dask", "--n-jobs", "2", "-q",
        cwd=tmp_path, check=True)
    assert _summary(tmp_path / "j") == _summary(tmp_path / "d")


def test_unreachable_scheduler_is_a_clear_error(tmp_path):
    pytest.importorskip("dask.distributed")
    proc = invoke("ensemble", _write(tmp_path, SMALL), "--out", tmp_path / "x", "--backend", "dask",
               "--scheduler", "tcp://127.0.0.1:9", cwd=tmp_path)
    assert_one_line_error(proc, "--scheduler")


def test_reference_swelling_choice_reaches_the_cases(curve):
    """rho0: one as-prepared J_s for every case (the default); per-rho: each gel's own."""
    cases = [{"rho_rel": 0.54, "T_K": 320.0}, {"rho_rel": 2.23, "T_K": 320.0}]
    one = ensemble.case_setups(_nh({"cases": cases}), curve)
    own = ensemble.case_setups(_nh({"cases": cases,
                                                        "gel": {"reference_swelling": "per-rho"}}), curve)
    assert one[0].J_s == one[1].J_s
    assert own[0].J_s > one[0].J_s > own[1].J_s        # looser networks swell more


def test_overlap_is_flagged_only_when_neighbouring_defects_overlap(tmp_path):
    packed = dict(SMALL, lattice={"sites": 6, "spacing_m": 5e-4})     # the paper's 500 um, R0 = 1 mm
    assert ensemble.warn_if_defects_overlap(config.resolve(packed))
    assert not ensemble.warn_if_defects_overlap(config.resolve(dict(SMALL)))   # the default
    proc = invoke("ensemble", _write(tmp_path, dict(packed, replicates=1, alpha=[1.0])), "--out",
                  tmp_path / "o", cwd=tmp_path, check=True)
    assert "defects overlap (2 R0 = 4 l)" in proc.stderr
    assert "set lattice.spacing_m to at least 0.002 or skin.R0_m to at most 0.00025" in proc.stderr


def test_example_config_lists_every_key_with_its_default():
    """configs/example.yaml says it holds every key with its default: check both."""
    from blistercli.config.resources import shipped
    from blistercli.config.schema import validate
    raw = yaml.safe_load(shipped("example.yaml").read_text())
    for section in ("lattice", "alpha_reference", "skin", "gel", "site", "specimen", "integrator", "read"):
        defaults = validate({}, config.SCHEMA[section].items, section)
        assert set(raw[section]) == set(defaults), section
        for key, value in defaults.items():
            shown = raw[section][key]
            assert shown == (pytest.approx(value, rel=1e-9) if isinstance(value, float) else value), \
                f"{section}.{key}: example {shown!r}, default {value!r}"
    for key in ("seed", "replicates", "n_jobs"):
        assert raw[key] == config.SCHEMA[key].default, key
    config.resolve(raw)                     # and it is a valid config


def test_auto_method_resolves_to_bdf_at_tight_and_tr_bdf2_at_loose_tolerances():
    def resolved(integrator):
        it = config.resolve(dict(SMALL, integrator=integrator)).resolved["integrator"]
        return it["method"], it["rtol"]
    assert resolved({}) == ("bdf", 1e-4)                          # the default
    assert resolved({"rtol": 1e-3}) == ("tr-bdf2", 1e-3)          # an rtol-only config keeps its method
    assert resolved({"rtol": 1e-5}) == ("bdf", 1e-5)
    assert resolved({"method": "tr-bdf2"}) == ("tr-bdf2", 1e-3)   # a named method keeps its rtol
    assert resolved({"method": "backward-euler"}) == ("backward-euler", 1e-3)


def test_bdf_is_refused_at_loose_tolerances():
    cfg = dict(SMALL, integrator={"method": "bdf", "rtol": 1e-3})
    with pytest.raises(InputError, match="integrator.rtol"):
        config.resolve(cfg)
    config.resolve(dict(SMALL, integrator={"method": "bdf", "rtol": 1e-4}))


def test_a_small_run_stays_in_this_process_and_a_large_one_hands_over(monkeypatch):
    """adaptive_map: the rest goes to the workers once it would take longer here than
    starting them; every result comes back once."""
    from blistercli.workflows.ensemble import runner
    handed = []

    def fake_pool(n_jobs):
        def mapper(fn, args):
            handed.extend(args)
            return (fn(*a) for a in args)
        return mapper
    monkeypatch.setattr(runner, "joblib_map", fake_pool)
    quick = lambda k: k
    assert sorted(runner.adaptive_map(2)(quick, [(k,) for k in range(50)])) == list(range(50))
    assert handed == []
    monkeypatch.setattr(runner, "POOL_START_S", 1e-9)
    assert sorted(runner.adaptive_map(2)(quick, [(k,) for k in range(50)])) == list(range(50))
    assert len(handed) == 49                 # the first replicate's time alone decided


def test_a_config_can_name_a_base_and_the_command_line_can_set_keys(tmp_path):
    """base: merges section by section (the file wins); --set wins over both; a loop of
    bases and a malformed --set are one-line errors."""
    base = dict(SMALL, skin={"modulus_factor": 50.0, "R0_m": 1e-3}, lattice={"sites": 6, "defect_spread": 0.05})
    _write(tmp_path, base, "base.yaml")
    _write(tmp_path, {"base": "base.yaml", "name": "child", "skin": {"modulus_factor": 80.0}}, "child.yaml")
    from blistercli.config import ensemble as config
    spec = config.load(tmp_path / "child.yaml")
    assert spec.name == "child" and spec.model.skin.modulus_factor == 80.0 and spec.model.skin.R0_m == 1e-3
    assert spec.lattice.defect_spread == 0.05
    spec = config.load(tmp_path / "child.yaml", config.parse_set(["skin.modulus_factor=120", "replicates=2"]))
    assert spec.model.skin.modulus_factor == 120.0 and spec.replicates == 2
    proc = invoke("ensemble", tmp_path / "child.yaml", "--set", "skin.modulus_factor=1e-9", cwd=tmp_path)
    assert_one_line_error(proc, "skin.modulus_factor", "out of range")
    assert_one_line_error(invoke("ensemble", tmp_path / "child.yaml", "--set", "nokey", cwd=tmp_path), "--set")
    _write(tmp_path, {"base": "loop.yaml", "alpha": [1.0]}, "loop.yaml")
    assert_one_line_error(invoke("ensemble", tmp_path / "loop.yaml", cwd=tmp_path), "base", "own base")


def test_summary_rows_show_how_many_replicates_blister_and_the_seed_quantiles(tmp_path):
    cfg = _write(tmp_path, dict(SMALL, replicates=5))
    invoke("ensemble", cfg, "--out", tmp_path / "o", "-q", cwd=tmp_path, check=True)
    from blistercli.store.ensemble import read_results
    for case in read_results(tmp_path / "o").cases:
        counts = np.array([r.inflated.sum() for r in case.replicates])
        dens = counts / read_results(tmp_path / "o").area_mm2
        row = case.summary
        assert row["blistering_fraction"] == pytest.approx(np.mean(counts > 0))
        assert row["density_q16_per_mm2"] <= row["density_q50_per_mm2"] <= row["density_q84_per_mm2"]
        assert row["density_q50_per_mm2"] == pytest.approx(np.median(dens))


def test_cases_are_named_by_what_they_are():
    spec = config.resolve({"cases": [{"rho_rel": 0.8, "T_K": 312.0}, {"rho_rel": 1.575, "T_K": 312.5},
                                     {"rho_rel": 0.8, "T_K": 312.0, "skin": {"modulus_factor": 50.0}}],
                           "alpha": [1.0, 0.025]})
    from blistercli.workflows.ensemble.cases import case_labels
    assert case_labels(spec) == ["rho0.80_T312K", "rho1.575_T312.5K", "rho0.80_T312K_2", "alpha1.00", "alpha0.025"]
