"""``blister calibrate``: fit config parameters to observations on the lattice ensembles."""
import logging
from pathlib import Path

import click

from blistercli.commands.options import quiet, verbosity

log = logging.getLogger("blistercli")


@click.command("calibrate")
@click.argument("observations_path", metavar="OBSERVATIONS.yaml")
@click.option("--config", "config_path", type=click.Path(), help="Base ensemble config (overrides base:).")
@click.option("--out", type=click.Path(), help="Output folder (default runs/calibrate-<file name>/).")
@click.option("--n-jobs", type=int, help="Parallel workers (overrides n_jobs of the base config).")
@click.option("--force", is_flag=True, help="Replace another calibration (or files blistercli did not write) in --out.")
@click.option("--backend", type=click.Choice(["joblib", "dask"]), default="joblib", show_default=True,
              help="Local processes (joblib) or a Dask cluster for the replicates of each evaluation.")
@click.option("--scheduler", help="Dask scheduler address (default: start a local cluster).")
@click.option("--max-evaluations", type=click.IntRange(4, 100000),
              help="The search's budget (overrides budget.max_evaluations; default 30 for one key, "
                   "40 per key for more); the intervals' profiles are evaluated on top of it.")
@click.option("--parameter-sets", type=click.IntRange(2, 1000),
              help="Parameter sets drawn from the intervals for predictions, each a sub-run of a "
                   "--calibration run (overrides budget.parameter_sets, whose default is 8).")
@verbosity
@click.pass_context
def command(ctx, observations_path, config_path, out, n_jobs, force, backend, scheduler, max_evaluations,
            parameter_sets):
    """Fit the keys under fit: to the observations; write calibrated.yaml, report.md and
    calibration.h5.

    OBSERVATIONS.yaml is a path, or a shipped file: observations/paper-experiment.yaml.
    An interrupted fit resumes: the same command reuses the evaluations already made.
    """
    from blistercli.workflows.calibrate import calibrate
    from blistercli.errors import InputError
    from blistercli.config.resources import shipped
    path = Path(observations_path)
    if not path.exists():
        try:
            path = shipped(observations_path if observations_path.startswith("observations/")
                           else f"observations/{path.name}")
        except InputError:
            raise InputError("OBSERVATIONS.yaml", f"{observations_path} does not exist",
                             "give a file, or observations/paper-experiment.yaml") from None
    folder = Path(out) if out else Path("runs") / f"calibrate-{path.stem}"
    try:
        mapper = None
        if backend == "dask":
            from blistercli.workflows.ensemble.runner import dask_map
            mapper = dask_map(scheduler, n_jobs)
        try:
            result = calibrate(path, folder, base_override=config_path, n_jobs=n_jobs, progress=not quiet(ctx),
                               force=force, mapper=mapper, max_evaluations=max_evaluations,
                               parameter_sets=parameter_sets)
        finally:
            if mapper is not None:
                mapper.close()
    except KeyboardInterrupt:
        click.echo(f"interrupted: the evaluations made are kept in {folder}/evaluations; "
                   "run the same command again to resume", err=True)
        raise SystemExit(130)
    for key, value in result.fit.items():
        log.info("%s = %.6g", key, value)
    log.info("objective %.4g after %d evaluations (%.1f s)", result.objective, result.evaluations, result.seconds)
    click.echo(str(folder / "report.md"))
    if result.trace:
        try:
            from blistercli.commands.plot import plot_output
            for p in plot_output(folder / "calibration.h5"):
                click.echo(str(p))
        except InputError as exc:            # no matplotlib: the report and the trace are written
            log.warning("no profile figure: %s", exc)
