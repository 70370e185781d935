"""`blister calibrate`: recovers known parameters, resumes, refuses bad files in one line."""
import dataclasses

import h5py
import numpy as np
import pytest
import yaml

from blistercli.calibration.objective import objective
from blistercli.calibration.synthetic import observed_densities
from blistercli.calibration.uncertainty import REPROFILE_GAIN, Interval
from blistercli.config import observations
from blistercli.config.ensemble import resolve_dict
from blistercli.config.resources import shipped
from blistercli.reports.calibration import report
from blistercli.workflows import calibrate as cal
from blistercli.workflows.ensemble.runner import serial_map
from helpers import assert_one_line_error, invoke, neo_hookean

# the recoveries run on the session's neo-Hookean curve, so on its skin, read at the stall;
# the end state a neo-Hookean count never reaches is not integrated for (the fit reads the stall)
QUICK_END = {"settle_max_tau": 1e-3}
BASE = neo_hookean({"seed": 5, "replicates": 3, "n_jobs": 1, "lattice": {"sites": 8}, "read": QUICK_END})
CONDITIONS = [(0.54, 320.0), (1.0, 330.0), (1.0, 320.0)]
TRUTH = 0.2


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory, curve):
    """Densities the tool itself makes at site.l_over_lc = TRUTH, written as observations."""
    d = tmp_path_factory.mktemp("cal")
    (d / "base.yaml").write_text(yaml.safe_dump(BASE))
    cfg = observations.run_at(dict(BASE, cases=[], alpha=[]), ["site.l_over_lc"], [TRUTH], CONDITIONS)
    values = cal.evaluate(cfg, curve, serial_map)
    obs = [{"rho_rel": r, "T_K": T, "density_per_mm2": float(v[0].mean()),
            "std_per_mm2": max(0.05 * float(v[0].mean()), 1e-4)} for (r, T), v in zip(CONDITIONS, values)]
    obs.append({"rho_rel": 2.23, "T_K": 310.0, "blisters": False})
    doc = {"base": "base.yaml", "fit": {"site.l_over_lc": [0.02, 2.0]}, "observations": obs,
           "trends": [{"density": "falls_with_rho", "T_K": [320.0]}]}
    (d / "obs.yaml").write_text(yaml.safe_dump(doc))
    result = cal.calibrate(d / "obs.yaml", d / "out", mapper=serial_map, curve=curve)
    return d, result


def test_it_recovers_a_parameter_from_densities_it_made(synthetic):
    _, result = synthetic
    assert result.fit["site.l_over_lc"] == pytest.approx(TRUTH, rel=0.05)
    assert all(result.met)
    from blistercli.calibration.uncertainty import most_evaluations
    assert result.evaluations <= 30 + most_evaluations(1)      # the search's budget and the profile's
    iv = result.intervals["site.l_over_lc"]["95"]
    a, b, open_lo, open_hi = iv.low, iv.high, iv.open_low, iv.open_high
    assert a <= TRUTH <= b and not (open_lo and open_hi)


def test_it_writes_a_config_ensemble_runs_a_report_and_a_trace(synthetic, tmp_path):
    d, result = synthetic
    calibrated = yaml.safe_load((d / "out/calibrated.yaml").read_text())
    assert calibrated["site"]["l_over_lc"] == pytest.approx(result.fit["site.l_over_lc"])
    # the observed conditions, and those the trend compares (2.23 rho0 at 320 K)
    assert [(c["rho_rel"], c["T_K"]) for c in calibrated["cases"]] == CONDITIONS + [(2.23, 310.0), (2.23, 320.0)]
    # complete and resolved, but for V_g, left to the specimen and spacing that derive it
    assert calibrated["site"]["gel_volume_m3"] is None
    again = resolve_dict(calibrated)
    assert again["site"]["gel_volume_m3"] == pytest.approx(result.spec.resolved["site"]["gel_volume_m3"])
    assert again == dict(calibrated, site=again["site"]) and dict(again["site"], gel_volume_m3=None) == calibrated["site"]
    invoke("ensemble", d / "out/calibrated.yaml", "--out", tmp_path / "e", "-q", cwd=tmp_path, check=True)
    report = (d / "out/report.md").read_text()
    assert "site.l_over_lc" in report and report.count("| 1 | 320 |") == 1 and "## Not met" in report
    with h5py.File(d / "out/calibration.h5") as f:
        assert f["x"].shape == (result.evaluations, 1) and f["terms"].shape[1] == 5   # 4 obs + 1 trend
        assert f["objective"].attrs["units"] and f.attrs["input_hash"]
        # the fit is the point the profiles are centred on: no evaluation beats it by REPROFILE_GAIN
        assert result.objective - REPROFILE_GAIN <= np.min(f["objective"][()]) <= result.objective
        assert f.attrs["optimum_checked"] == result.optimum_checked is True
    assert "found no point better by more than" in report


def test_it_resumes_from_the_evaluations_kept(synthetic, curve):
    d, result = synthetic
    files = sorted((d / "out/evaluations").glob("*.npz"))
    assert len(files) == len({tuple(f"{v:.12g}" for v in t.x) for t in result.trace})   # one per x
    for f in files[::3]:
        f.unlink()
    calls = []

    def counting(fn, args):
        calls.append(1)
        return serial_map(fn, args)
    again = cal.calibrate(d / "obs.yaml", d / "out", mapper=counting, curve=curve)
    assert again.fit == result.fit and len(calls) == len(files[::3])
    # the report says its time is this run's, with how many evaluations it read back
    assert result.reused == 0 and again.reused == len(files) - len(files[::3])
    assert f"({again.reused} of them read back from an earlier run" in (d / "out/report.md").read_text()


def test_the_shipped_observation_files_hold_what_they_say():
    read = observations.load_observations(shipped("observations/paper-experiment.yaml"))
    fit, obs, trends = read.fit, read.observations, read.trends
    assert len(obs) == 12 and all(o["note"] and "Sec. 2.1" in o["note"] for o in obs)
    assert {(o["rho_rel"], o["T_K"]) for o in obs if o["blisters"] is False} == {(2.23, T) for T in (310., 320., 330.)}
    assert set(fit) == {"skin.modulus_factor", "site.l_over_lc"} and len(trends) == 2
    model_claims = observations.load_observations(shipped("observations/paper-model-fig5a.yaml")).observations
    assert all("Fig. 5a" in o["note"] for o in model_claims)


@pytest.mark.parametrize("doc, words", [
    ({"fit": {"skin.modulus_facter": [10, 100]}}, ["fit.skin.modulus_facter", "skin.modulus_factor"]),
    ({"fit": {"skin.modulus_factor": [100, 10]}}, ["fit.skin.modulus_factor", "low below high"]),
    ({"fit": {"skin.modulus_factor": [10]}}, ["fit.skin.modulus_factor", "[low, high]"]),
    ({"observations": [{"rho_rel": 500, "T_K": 320, "blisters": True}]}, ["observations[0].rho_rel", "100"]),
    ({"observations": [{"rho_rel": 1, "T_K": 200, "blisters": True}]}, ["observations[0].T_K", "273.15"]),
    ({"observations": [{"rho_rel": 1, "T_K": 320, "density_per_mm2": 0.1}]}, ["observations[0].std_per_mm2"]),
    ({"observations": [{"rho_rel": 1, "T_K": 320}]}, ["observations[0]", "exactly one"]),
    ({"observations": []}, ["observations", "empty"]),
    ({"base": "missing.yaml"}, ["base", "missing.yaml"]),
    ({"base": "bad-base.yaml"}, ["base (bad-base.yaml): lattice.sites", "[2, 400]"]),
    ({"trends": [{"density": "rises_with_rho"}]}, ["trends[0].density", "rises_with_T"]),
])
def test_bad_observation_files_are_one_line_exit_2(tmp_path, doc, words):
    (tmp_path / "bad-base.yaml").write_text("lattice: {sites: 1}\n")
    full = {"fit": {"skin.modulus_factor": [10, 1000]},
            "observations": [{"rho_rel": 2.23, "T_K": 330, "blisters": False}]}
    full.update(doc)
    path = tmp_path / "obs.yaml"
    path.write_text(yaml.safe_dump(full))
    proc = invoke("calibrate", path, "--out", tmp_path / "out", cwd=tmp_path)
    assert_one_line_error(proc, *words)
    assert not (tmp_path / "out" / "calibrated.yaml").exists()


def test_a_calibration_is_applied_to_other_conditions_with_its_uncertainty(synthetic, tmp_path):
    """blister ensemble CONFIG --calibration DIR: any conditions with the fitted values, and
    every parameter set the calibration drew run as a sub-run; the prediction columns pool
    their replicates (parameter and seed uncertainty together)."""
    from blistercli.store.ensemble import read_results, read_summary
    d, result = synthetic
    cfg = tmp_path / "predict.yaml"
    cfg.write_text(yaml.safe_dump(dict(BASE, name="predict", cases=[{"rho_rel": 0.8, "T_K": 325.0}])))
    invoke("ensemble", cfg, "--calibration", d / "out", "--out", tmp_path / "p", "-q", cwd=tmp_path, check=True)
    used = yaml.safe_load((tmp_path / "p" / "config.yaml").read_text())
    assert used["site"]["l_over_lc"] == pytest.approx(result.fit["site.l_over_lc"], rel=1e-12)
    (row,) = read_summary(tmp_path / "p")
    sets = sorted((tmp_path / "p" / "parameter-samples").iterdir())
    assert row["prediction_parameter_sets"] == len(sets) == len(result.samples)
    pooled = np.concatenate([[r.inflated.sum() / read_results(s).area_mm2 for r in read_results(s).case("rho0.80_T325K").replicates]
                             for s in sets])
    assert row["prediction_q50_per_mm2"] == pytest.approx(np.median(pooled))
    assert row["prediction_q16_per_mm2"] <= row["prediction_q50_per_mm2"] <= row["prediction_q84_per_mm2"]
    # the prediction records which calibration it applied, and what it was fitted to
    import h5py
    with h5py.File(d / "out" / "calibration.h5") as f:
        assert read_results(tmp_path / "p").calibration == {"path": str((d / "out" / "calibration.h5").resolve()),
                                                             "input_hash": f.attrs["input_hash"]}
    assert [(o["rho_rel"], o["T_K"]) for o in read_results(tmp_path / "p").observations] == \
        [(o["rho_rel"], o["T_K"]) for o in result.observations]
    again = invoke("ensemble", cfg, "--calibration", d / "out", "--out", tmp_path / "p", cwd=tmp_path, check=True)
    assert again.stderr.count("up to date") == len(sets) + 1
    assert_one_line_error(invoke("ensemble", cfg, "--calibration", tmp_path, cwd=tmp_path), "--calibration")


def _copy_of(synthetic, tmp_path):
    import shutil
    d, _ = synthetic
    shutil.copytree(d / "out", tmp_path / "cal", ignore=shutil.ignore_patterns("evaluations", ".lock"))
    cfg = tmp_path / "predict.yaml"
    cfg.write_text(yaml.safe_dump(dict(BASE, name="predict", cases=[{"rho_rel": 0.8, "T_K": 325.0}])))
    return tmp_path / "cal", cfg


@pytest.mark.parametrize("change, words", [
    ({"skin": {"material": "neo-hookean", "modulus_law": "constant"}}, ["skin.modulus_law = 'collapse'", "'constant'"]),
    ({"gel": {"chi_model": "cai-suo"}}, ["gel.chi_model = 'paper'", "'cai-suo'"]),
    ({"skin": {"material": "neo-hookean", "modulus_law": "collapse", "E_Pa": 1e6}}, ["skin.E_Pa = None", "1000000.0"]),
    ({"specimen": {"diameter_m": 0.02}}, ["site.gel_volume_m3", "calibrate under"]),
    ({"read": {"at": "end"}}, ["read.at = 'stall'", "'end'"]),
])
def test_a_calibration_is_refused_where_its_fit_meant_something_else(synthetic, tmp_path, change, words):
    """Another modulus law, chi model, a fixed E, another specimen or read: one line naming both
    values, before anything runs (issue 34)."""
    cal, cfg = _copy_of(synthetic, tmp_path)
    raw = yaml.safe_load(cfg.read_text())
    for section, keys in change.items():
        raw[section] = dict(raw.get(section) or {}, **keys)
    cfg.write_text(yaml.safe_dump(raw))
    proc = invoke("ensemble", cfg, "--calibration", cal, "--out", tmp_path / "p", cwd=tmp_path)
    assert_one_line_error(proc, "--calibration", "the fit ran with", *words)
    assert not (tmp_path / "p").exists()


def test_set_of_a_fitted_key_with_its_calibration_is_refused(synthetic, tmp_path):
    """Setting a fitted key would replace it in every parameter set while the run claimed
    the calibration's uncertainty."""
    cal, cfg = _copy_of(synthetic, tmp_path)
    proc = invoke("ensemble", cfg, "--calibration", cal, "--set", "site.l_over_lc=0.5", "--out", tmp_path / "p",
                  cwd=tmp_path)
    assert_one_line_error(proc, "--set", "site.l_over_lc is fitted by the calibration", "drop --set")
    assert not (tmp_path / "p").exists()


def test_the_phase_diagram_and_pv_table_of_a_fitted_model_are_one_flag_away(synthetic, tmp_path):
    """Issue 35: --calibration on phase-diagram and pv-table takes the fit's model and values;
    a key typed that changes that model is refused."""
    from blistercli.store import phase as phase_file
    from blistercli.store import pvtable
    d, result = synthetic
    invoke("phase-diagram", "--calibration", d / "out", "--rho-points", "4", "--T-points", "3",
           "--out", tmp_path / "pd.h5", cwd=tmp_path, check=True)
    used = phase_file.read(tmp_path / "pd.h5").config
    assert used["site"]["l_over_lc"] == pytest.approx(result.fit["site.l_over_lc"], rel=1e-12)
    assert used["skin"]["material"] == "neo-hookean" and used["skin"]["modulus_law"] == "collapse"
    assert used["lattice"]["sites"] == BASE["lattice"]["sites"]
    assert_one_line_error(invoke("phase-diagram", "--calibration", d / "out", "--modulus-law", "constant",
                                 "--out", tmp_path / "pd2.h5", cwd=tmp_path), "--calibration", "skin.modulus_law")
    invoke("pv-table", "--calibration", d / "out", "--rho-rel", "1", "--T-K", "320", "--out", tmp_path / "t.h5",
           cwd=tmp_path, check=True)
    (case,) = pvtable.read(tmp_path / "t.h5").cases
    from blistercli.config import phase
    from blistercli.constants import RHO0
    from blistercli.store import curves
    model = phase.resolve({"skin": used["skin"], "gel": used["gel"]}).model
    curve = curves.master_curve(model.skin.curve_inputs())
    assert case.P_c_Pa == pytest.approx(float(model.skin.critical(curve, RHO0, 320.0)[1]), rel=1e-12)


def test_a_hand_edit_of_calibrated_yaml_is_said_not_ignored(synthetic, tmp_path):
    cal, cfg = _copy_of(synthetic, tmp_path)
    text = yaml.safe_load((cal / "calibrated.yaml").read_text())
    text["site"]["l_over_lc"] = 0.6
    (cal / "calibrated.yaml").write_text(yaml.safe_dump(text))
    proc = invoke("ensemble", cfg, "--calibration", cal, "--out", tmp_path / "p", cwd=tmp_path)
    assert_one_line_error(proc, "calibrated.yaml says site.l_over_lc = 0.6", "calibration.h5's")


def _damage(path, how):
    import h5py
    with h5py.File(path, "a") as f:
        if how == "no samples":
            del f["samples"]
        elif how == "no fit_keys":
            del f.attrs["fit_keys"]
        elif how == "no x":
            del f["x"]
        elif how == "no inputs":
            del f.attrs["inputs"]
        elif how in ("1-D samples", "NaN samples"):
            s = f["samples"][()]
            del f["samples"]
            f["samples"] = s[:, 0] if how == "1-D samples" else np.full_like(s, np.nan)


@pytest.mark.parametrize("how, words", [("no samples", ["no parameter samples"]), ("no fit_keys", ["fit_keys"]),
                                        ("no x", ["dataset x"]), ("no inputs", ["attribute inputs"]),
                                        ("1-D samples", ["samples have shape"]), ("NaN samples", ["not finite"])])
def test_a_damaged_calibration_is_refused_naming_what_is_missing(synthetic, tmp_path, how, words):
    cal, cfg = _copy_of(synthetic, tmp_path)
    _damage(cal / "calibration.h5", how)
    proc = invoke("ensemble", cfg, "--calibration", cal, "--out", tmp_path / "p", cwd=tmp_path)
    assert_one_line_error(proc, "--calibration", "is damaged", *words)
    assert not (tmp_path / "p").exists()


def test_an_unknown_fitted_key_is_the_calibrations_fault_not_the_configs(synthetic, tmp_path):
    import h5py
    import json
    cal, cfg = _copy_of(synthetic, tmp_path)
    with h5py.File(cal / "calibration.h5", "a") as f:
        f.attrs["fit_keys"] = json.dumps(["skin.bogus"])
        f.attrs["fitted"] = json.dumps({"skin.bogus": 1.0})
        del f["samples"], f["profiles"]
    proc = invoke("ensemble", cfg, "--calibration", cal, "--out", tmp_path / "p", cwd=tmp_path)
    assert_one_line_error(proc, "--calibration (calibration.h5): skin.bogus", "run blister calibrate again")


def test_the_calibration_file_itself_is_accepted_and_a_prediction_checks_its_folder_first(synthetic, tmp_path):
    from blistercli.store.calibration import read_calibration
    cal, cfg = _copy_of(synthetic, tmp_path)
    assert read_calibration(cal / "calibration.h5").fitted == read_calibration(cal).fitted
    (tmp_path / "p").mkdir()
    (tmp_path / "p" / "notes.txt").write_text("mine")
    proc = invoke("ensemble", cfg, "--calibration", cal / "calibration.h5", "--out", tmp_path / "p", cwd=tmp_path)
    assert_one_line_error(proc, "--out", "did not write")
    assert sorted(p.name for p in (tmp_path / "p").iterdir()) == ["notes.txt"]      # nothing ran into it


CONDITIONS_2D = [(0.54, 310.0), (1.0, 310.0), (0.54, 320.0), (1.0, 320.0), (1.58, 320.0), (1.0, 330.0),
                 (1.58, 330.0), (2.23, 330.0)]


@pytest.mark.workflow
@pytest.mark.parametrize("truth", [(100.0, 0.2), (200.0, 0.4)])
def test_two_parameters_are_recovered_from_a_far_start(tmp_path, curve, truth):
    """Densities the tool made at a truth (the default collapse law; another seed, twice
    the replicates; their std holds their seed standard error), fitted from (15, 2.5): the truth inside each key's 95 % interval; a key
    the tool calls constrained within 10 % of its truth, its best inside its 68 %; a key
    constrained on one side only open up to its bound. At (200, 0.4) only two of the eight
    conditions blister, one in half of its replicates: the modulus factor is pinned, and
    l/l_c is bounded from below only (docs/benchmarks.md, "Recovering known parameters",
    has more truths)."""
    truth_keys = ("skin.modulus_factor", "site.l_over_lc")
    base = neo_hookean({"seed": 11, "replicates": 4, "n_jobs": 1, "lattice": {"sites": 6, "spacing_m": 2e-3},
                        "read": QUICK_END})
    spec = observations.run_at(dict(base, seed=99, replicates=8, cases=[], alpha=[]),
                               list(truth_keys), truth, CONDITIONS_2D)
    obs = observed_densities(CONDITIONS_2D, cal.evaluate(spec, curve, serial_map), spec.full_density_per_mm2)
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(base))
    (tmp_path / "obs.yaml").write_text(yaml.safe_dump({
        "base": "base.yaml", "observations": obs,
        "fit": {"skin.modulus_factor": [10.0, 1000.0], "site.l_over_lc": [0.01, 3.0]}}))
    result = cal.calibrate(tmp_path / "obs.yaml", tmp_path / "out", mapper=serial_map, curve=curve,
                           start=np.array([15.0, 2.5]), max_evaluations=40)
    said = {}
    for key, value in zip(truth_keys, truth):
        iv = result.intervals[key]["95"]
        a, b, open_hi = iv.low, iv.high, iv.open_high
        assert a <= value <= b, key
        said[key] = result.constrained[key]
        if said[key] == "yes":
            assert result.fit[key] == pytest.approx(value, rel=0.1), key
            a, b = result.intervals[key]["68"].low, result.intervals[key]["68"].high
            assert a <= result.fit[key] <= b, key                   # the best inside its own
        else:
            assert said[key] == "one side", key
            assert (b if open_hi else a) == pytest.approx(result.bounds[key][1 if open_hi else 0]), key
        own = result.profile_intervals[key]["95"]                   # the resampling only widens
        assert own.low >= result.intervals[key]["95"].low and own.high <= result.intervals[key]["95"].high
    assert said == ({"skin.modulus_factor": "yes", "site.l_over_lc": "yes"} if truth == (100.0, 0.2) else
                    {"skin.modulus_factor": "yes", "site.l_over_lc": "one side"})
    report = (tmp_path / "out" / "report.md").read_text()
    assert "68 % interval" in report and "Correlation" in report and "profile only" in report


@pytest.mark.workflow
def test_a_calibration_on_dask_gives_joblibs_numbers(tmp_path):
    pytest.importorskip("dask.distributed")
    (tmp_path / "base.yaml").write_text(yaml.safe_dump({"seed": 3, "replicates": 2, "n_jobs": 2,
                                                       "lattice": {"sites": 4, "spacing_m": 2e-3}}))
    (tmp_path / "obs.yaml").write_text(yaml.safe_dump({
        "base": "base.yaml", "fit": {"site.l_over_lc": [0.05, 2.0]},
        "observations": [{"rho_rel": 0.54, "T_K": 330.0, "density_per_mm2": 0.02, "std_per_mm2": 0.01}]}))
    reports = []
    for backend in ("joblib", "dask"):
        invoke("calibrate", tmp_path / "obs.yaml", "--out", tmp_path / backend, "--backend", backend, "-q",
               cwd=tmp_path, check=True)
        with h5py.File(tmp_path / backend / "calibration.h5") as f:
            reports.append((f.attrs["fitted"], f["objective"][()].tolist()))
    assert reports[0] == reports[1]


def test_resampling_the_replicates_widens_an_interval_the_seeds_pin():
    """A staircase objective: at the fit's own seeds chi^2 jumps where one replicate starts
    to blister, so the profile's interval is one step wide. Resampling the replicates moves
    that step; the reported interval takes the spread in, the profile's is kept beside it."""
    from blistercli.calibration.uncertainty import resampled_optima, widened
    u = np.linspace(0.0, 1.0, 41)
    thresholds = np.array([0.3, 0.45, 0.5, 0.7])                  # where each replicate blisters
    points = [(np.array([x]), [(np.array((x > thresholds).astype(float)),)]) for x in u]
    target = 0.5                                                  # the data: half the replicates
    chi2 = lambda v: (v[0][0].mean(axis=-1) - target) ** 2 / 0.01  # noqa: E731  (batched resamples)
    optima = resampled_optima(points, chi2, n=300, seed=1)
    assert optima.shape == (300, 1) and np.ptp(optima) > 0.1
    narrow = {"68": Interval(0.47, 0.5), "95": Interval(0.46, 0.5)}
    wide = widened(narrow, 0.48, optima[:, 0], 0.0, 1.0)
    for level in ("68", "95"):
        assert wide[level].low <= narrow[level].low and wide[level].high >= narrow[level].high
    assert wide["95"].high - wide["95"].low > 2 * (narrow["95"].high - narrow["95"].low)
    assert wide["95"].low <= wide["68"].low and wide["95"].high >= wide["68"].high


def test_a_report_says_when_every_measured_density_is_at_the_cap(synthetic):
    d, result = synthetic
    full = result.spec.full_density_per_mm2
    at_cap = dataclasses.replace(result, observations=[dict(o, density_per_mm2=full) if o["density_per_mm2"] is not None
                                                      else o for o in result.observations])
    assert "Every measured density is at the cap" in report(at_cap, "x.yaml")
    assert "Every measured density is at the cap" not in report(result, "x.yaml")


def test_a_base_with_a_grid_is_evaluated_at_the_observed_conditions_only():
    spec = observations.run_at({"grid": {"rho_rel": [0.6, 1.0], "T_K": [312.0, 322.0]}}, [], [], [(1.0, 320.0)])
    assert [(c.rho_rel, c.T_K) for c in spec.cases] == [(1.0, 320.0)]


def test_the_objective_of_a_batch_of_resamples_is_that_of_each(synthetic):
    """resampled_optima scores every bootstrap draw at once: the batched objective must be
    the objective of each draw (observations, a statement and a trend)."""
    _, result = synthetic
    rng = np.random.default_rng(0)
    args = (result.observations, result.conditions, result.trends, result.spec.full_density_per_mm2)
    draws = [rng.integers(0, len(v[0]), (7, len(v[0]))) for v in result.values]
    batch = [tuple(a[i] for a in v) for v, i in zip(result.values, draws)]
    total, terms, worst = objective(batch, *args)
    for b in range(7):
        one = objective([tuple(a[b] for a in v) for v in batch], *args)
        assert total[b] == pytest.approx(one[0], abs=1e-12) and worst[b] == one[2]
        assert terms[:, b] == pytest.approx(one[1], abs=1e-12)


def test_many_observations_at_one_condition_cost_what_their_conditions_do(tmp_path):
    """Issue 34: 20000 measurements at one condition. The objective is each condition's
    statistics once (the terms equal the one-observation term, repeated), and the figure
    is as wide as its conditions, not its observations."""
    rng = np.random.default_rng(0)
    values = [(rng.poisson(5.0, (3, 6)) * 0.01, None, rng.normal(0, 0.1, (3, 6))), (np.zeros((3, 6)), None,
                                                                                     np.full((3, 6), -0.3))]
    conditions = [(1.0, 320.0), (2.23, 310.0)]
    one = [{"rho_rel": 1.0, "T_K": 320.0, "density_per_mm2": 0.05, "std_per_mm2": 0.01, "blisters": None},
           {"rho_rel": 2.23, "T_K": 310.0, "density_per_mm2": None, "std_per_mm2": None, "blisters": False}]
    total1, terms1, worst1 = objective(values, one, conditions)
    many = [one[0]] * 20000 + [one[1]]
    total, terms, worst = objective(values, many, conditions)
    np.testing.assert_allclose(terms[:20000], np.broadcast_to(terms1[0], (20000, 3)), rtol=1e-14)
    np.testing.assert_allclose(terms[-1], terms1[1], rtol=1e-14)
    np.testing.assert_allclose(worst, worst1)
    np.testing.assert_allclose(total, terms.sum(axis=0) - 1e-3 * np.clip(worst, -5.0, 5.0))
    from blistercli.viz.calibration import observations_figure
    import matplotlib.image
    path = observations_figure(many, conditions, [0.05, 0.0], tmp_path / "obs.png")
    assert matplotlib.image.imread(path).shape[1] <= 5.5 * 150 + 1          # the narrowest figure


def test_a_prediction_shows_one_bar_over_all_its_runs_that_ends_full(synthetic, tmp_path, monkeypatch):
    """Issue 35: one bar, whose total is every replicate of every parameter set and of the
    central run, moving only forward, ending at 100 %; none per set."""
    import tqdm
    bars = []

    class Recording(tqdm.tqdm):
        def __init__(self, *a, **k):
            super().__init__(*a, **k)
            bars.append(self)
            self.seen = [0]

        def update(self, n=1):
            super().update(n)
            self.seen.append(self.n)
    monkeypatch.setattr(tqdm, "tqdm", Recording)
    cal_dir, cfg = _copy_of(synthetic, tmp_path)
    invoke("ensemble", cfg, "--calibration", cal_dir, "--out", tmp_path / "p", cwd=tmp_path, check=True)
    sets = len(synthetic[1].samples)
    assert len(bars) == 1 and bars[0].total == (sets + 1) * 1 * BASE["replicates"]
    assert bars[0].seen[-1] == bars[0].total and bars[0].seen == sorted(bars[0].seen)
