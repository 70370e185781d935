"""Section calibrate: the cost of one evaluation and of a fit."""
import statistics
import time
from pathlib import Path

from blistercli.store import curves
from harness import _busy


def bench_calibrate(lines):
    """`blister calibrate` on the shipped experiment statements: one evaluation of the
    objective (12 conditions x 6 replicates, 20 x 20, 2 workers) and a one-parameter fit."""
    import tempfile

    import yaml

    from blistercli.config import observations as obs
    from blistercli.config.resources import shipped
    from blistercli.workflows import calibrate as cal
    from blistercli.workflows.ensemble.runner import joblib_map
    obs_path = shipped("observations/paper-experiment.yaml")
    read = obs.load_observations(obs_path)
    base, observations, trends = read.base, read.observations, read.trends
    conditions = obs.conditions_of(observations, trends)
    spec = obs.run_at(base, [], [], conditions)
    curve = curves.master_curve(spec.model.skin.curve_inputs())       # calibration.yaml's skin
    mapper = joblib_map(2)
    list(mapper(_busy, [(10,), (10,)]))                     # start the workers first
    times = []
    for _ in range(3):
        t = time.perf_counter()
        cal.evaluate(spec, curve, mapper)
        times.append(time.perf_counter() - t)
    with tempfile.TemporaryDirectory() as d:
        one = dict(yaml.safe_load(obs_path.read_text()), base=str(obs_path.parent / "../calibration.yaml"),
                   fit={"skin.modulus_factor": [10, 2000]})
        path = Path(d) / "one.yaml"
        path.write_text(yaml.safe_dump(one))
        t = time.perf_counter()
        result = cal.calibrate(path, Path(d) / "out", curve=curve, mapper=mapper)
        fit_time = time.perf_counter() - t
    lines += ["## Calibration", "",
              f"`blister calibrate` on the shipped experiment statements: {len(conditions)} conditions x "
              f"{spec.replicates} seeded replicates on a {spec.lattice.sites} x "
              f"{spec.lattice.sites} lattice per evaluation of the objective, 2 joblib workers.", "",
              "| what | time [s] |", "|---|---:|",
              f"| one evaluation of the objective (median of 3) | {statistics.median(times):.2f} |",
              f"| a one-parameter fit (skin.modulus_factor, {result.evaluations} evaluations) | {fit_time:.1f} |",
              ""]
    two, predict = _with_intervals(obs_path, conditions, curve, mapper)
    lines += ["`blister calibrate` on the shipped file as it is (skin.modulus_factor and site.l_over_lc) "
              "with both profiles, then `blister ensemble --calibration` at the same twelve conditions "
              "(20 replicates each) carrying the fit's uncertainty: the central run and one sub-run per "
              "parameter set.", "",
              "| what | evaluations or runs | time [s] |", "|---|---:|---:|",
              f"| a two-parameter fit with 68/95 % intervals | {two.evaluations} | {two.seconds:.1f} |",
              f"| a prediction with propagated uncertainty, 12 conditions | {predict['runs']} runs | "
              f"{predict['seconds']:.1f} |", "",
              "The fit: " + "; ".join(f"`{k}` = {v:.4g} (95 %: {a:.4g} - {b:.4g}, constrained: {two.constrained[k]})"
                                       for k, v in two.fit.items()
                                       for a, b in [(two.intervals[k]["95"].low, two.intervals[k]["95"].high)]) + ".", ""]


def _with_intervals(obs_path, conditions, curve, mapper):
    """A two-parameter calibration with intervals, then a prediction that carries it."""
    import tempfile

    import yaml

    from blistercli.config import ensemble as config
    from blistercli.store.calibration import read_fit, read_samples
    from blistercli.workflows import calibrate as cal
    from blistercli.workflows.ensemble.predict import run_prediction
    with tempfile.TemporaryDirectory() as d:
        d = Path(d)
        t = time.perf_counter()
        two = cal.calibrate(obs_path, d / "fit", curve=curve, mapper=mapper)
        two.seconds = time.perf_counter() - t
        cfg = d / "predict.yaml"
        cfg.write_text(yaml.safe_dump({"name": "predict", "replicates": 20, "n_jobs": 2,
                                       "cases": [{"rho_rel": r, "T_K": T} for r, T in conditions]}))
        samples = read_samples(d / "fit")
        t = time.perf_counter()
        run_prediction(lambda changes: config.load(cfg, changes=changes), read_fit(d / "fit"), samples,
                       d / "predict", curve=curve)
        predict = {"seconds": time.perf_counter() - t, "runs": len(samples) + 1}
    return two, predict
