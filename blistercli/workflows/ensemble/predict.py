"""Predictions that carry a calibration's uncertainty.

The central run uses the calibration's fitted values (its summary rows are the seeds'
statistics, as any run's). Each parameter set the calibration drew from its intervals
and correlation (calibration.uncertainty.draw_sets) then runs the same conditions as its own resumable sub-run
(``parameter-samples/set_NN/``, with its own seeds: seed + NN + 1), and every replicate of
every set together gives the prediction columns: quantiles and the fraction of
replicates that blister, parameter and seed uncertainty in one.
"""
import logging
from pathlib import Path

from blistercli.store import ensemble as ensemble_store
from blistercli.workflows.ensemble import summary
from blistercli.workflows.ensemble.runner import run_ensemble

log = logging.getLogger("blistercli")


def run_prediction(load, fitted, samples, folder, observations=None, calibration=None, **run_kw):
    """``load(changes)`` gives the RunSpec of the user's config with dotted ``changes``;
    ``fitted`` the calibration's values, ``samples`` its parameter sets, ``observations``
    what it was fitted to (recorded for the figures). Returns the central run's summary
    rows, with the prediction columns."""
    folder = Path(folder)
    central = load(fitted)
    # the folder is checked before any parameter set runs into it
    ensemble_store.EnsembleFolder(folder).check_can_hold(central.resolved, run_kw.get("force", False))
    bar = None
    if run_kw.pop("progress", False):
        # one bar over every replicate of every run: the sets', then the central run's
        from tqdm import tqdm
        per_run = (len(central.cases) + len(central.alphas)) * central.replicates
        bar = tqdm(total=per_run * (len(samples) + 1), unit="replicate", leave=False,
                   desc=f"{central.name}: prediction")
    per_case = {}
    try:
        for k, values in enumerate(samples):
            spec = load(dict(values, seed=central.seed + k + 1))
            sub = folder / "parameter-samples" / f"set_{k:02d}"
            log.info("parameter set %d of %d: %s", k + 1, len(samples),
                     ", ".join(f"{key} = {v:.4g}" for key, v in values.items()))
            if bar is not None:
                bar.set_description_str(f"{central.name}: parameter set {k + 1} of {len(samples)}")
            run_ensemble(spec, sub, progress=bar if bar is not None else False, **run_kw)
            results = ensemble_store.read_results(sub)
            for case in results.cases:
                per_case.setdefault(case.label, []).append(
                    [r.inflated.sum() / results.area_mm2 for r in case.replicates])
        extra = {label: summary.pooled(sets) for label, sets in per_case.items()}
        if bar is not None:
            bar.set_description_str(f"{central.name}: the fitted values")
        return run_ensemble(central, folder, extra=extra, observations=observations, calibration=calibration,
                            progress=bar if bar is not None else False, **run_kw)
    finally:
        if bar is not None:
            bar.close()
