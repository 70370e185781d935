"""``blister ensemble``: seeded lattice ensembles, in parallel, resumable."""
import logging
from pathlib import Path

import click

from blistercli.commands.options import quiet, verbosity

log = logging.getLogger("blistercli")


@click.command("ensemble")
@click.argument("config_path", metavar="CONFIG.yaml")
@click.option("--out", type=click.Path(), help="Output folder (default runs/<name>/).")
@click.option("--n-jobs", type=int, help="Parallel workers (overrides n_jobs in the config).")
@click.option("--force", is_flag=True, help="Replace results of a different config in the folder.")
@click.option("--backend", type=click.Choice(["joblib", "dask"]), default="joblib", show_default=True,
              help="Local processes (joblib) or a Dask cluster.")
@click.option("--scheduler", help="Dask scheduler address (default: start a local cluster).")
@click.option("--set", "settings", multiple=True, metavar="KEY=VALUE",
              help="Set a config key (dotted, e.g. skin.modulus_factor=150); repeatable.")
@click.option("--calibration", "calibration_dir", type=click.Path(),
              help="A blister calibrate folder: run with its fitted values.")
@verbosity
@click.pass_context
def command(ctx, config_path, out, n_jobs, force, backend, scheduler, settings, calibration_dir):
    """Run seeded lattice ensembles; write summary.csv and results.h5.

    CONFIG.yaml is a path, or the name of a shipped config (default, alpha-sweep,
    rho-T). Every key, with its default and unit: the shipped example.yaml. A config
    may name another as its base: (its keys replace the base's); --calibration DIR runs
    with a calibration's fitted values, --set KEY=VALUE with any key changed.
    """
    from blistercli.config import ensemble as config
    from blistercli.config.resources import resolve_config_path
    from blistercli.workflows.ensemble.runner import run_ensemble
    path = resolve_config_path(config_path, "CONFIG.yaml")
    settings = config.parse_set(settings)
    cal = None
    if calibration_dir:
        from blistercli.workflows.calibration_applied import applied
        from blistercli.store.calibration import read_calibration
        cal = read_calibration(calibration_dir)
        spec = applied(cal, path, settings)               # --set wins over the calibration
    else:
        spec = config.load(path, changes=settings)
    if n_jobs is not None:
        config.check_n_jobs(n_jobs, "--n-jobs")
    folder = Path(out) if out else Path("runs") / spec.name
    run_kw = dict(n_jobs=n_jobs, force=force, progress=not quiet(ctx), backend=backend, scheduler=scheduler)
    try:
        if cal is not None and cal.samples:
            from blistercli.workflows.ensemble.predict import run_prediction
            rows = run_prediction(lambda changes: config.load(path, changes=dict(changes, **settings)), cal.fitted,
                                  [dict(s) for s in cal.samples],
                                  folder, observations=cal.inputs["observations"], calibration=cal.reference(),
                                  **run_kw)
        else:
            if cal is not None:
                log.warning("%s computed no intervals: the run carries the seeds' spread only, not the "
                            "parameters' uncertainty", cal.path)
            rows = run_ensemble(spec, folder, calibration=cal.reference() if cal else None, **run_kw)
    except KeyboardInterrupt:
        click.echo(f"interrupted: finished replicates are kept in {folder}/parts; "
                   f"run the same command again to resume", err=True)
        raise SystemExit(130)
    for row in rows:
        if row.get("prediction_q50_per_mm2") is not None:
            log.info("%s: n = %.4g (16-84 %%: %.4g - %.4g) /mm^2 with the calibration's uncertainty; "
                     "%.0f %% of replicates blister", row["case"], row["prediction_q50_per_mm2"],
                     row["prediction_q16_per_mm2"], row["prediction_q84_per_mm2"],
                     100 * row["prediction_blistering_fraction"])
        else:
            log.info("%s: n = %.4g +- %.2g /mm^2", row["case"], row["density_mean_per_mm2"],
                     row["density_std_per_mm2"])
    from blistercli.workflows.ensemble.summary import alpha_fit, describe_alpha_fit
    fit = alpha_fit(rows)
    if fit:
        log.info("%s", describe_alpha_fit(fit))
    click.echo(str(folder / "summary.csv"))
