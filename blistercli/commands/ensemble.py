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
@verbosity
@click.pass_context
def command(ctx, config_path, out, n_jobs, force, backend, scheduler):
    """Run seeded lattice ensembles; write summary.csv and results.h5.

    CONFIG.yaml is a path, or the name of a shipped config (default, alpha-sweep,
    rho-T). Every key, with its default and unit: the shipped example.yaml.
    """
    from blistercli.config import ensemble as config
    from blistercli.config.resources import resolve_config_path
    from blistercli.workflows.ensemble.runner import run_ensemble
    spec = config.load(resolve_config_path(config_path, "CONFIG.yaml"))
    if n_jobs is not None:
        config.check_n_jobs(n_jobs, "--n-jobs")
    folder = Path(out) if out else Path("runs") / spec.name
    try:
        rows = run_ensemble(spec, folder, n_jobs=n_jobs, force=force, progress=not quiet(ctx),
                            backend=backend, scheduler=scheduler)
    except KeyboardInterrupt:
        click.echo(f"interrupted: finished replicates are kept in {folder}/parts; "
                   f"run the same command again to resume", err=True)
        raise SystemExit(130)
    for row in rows:
        log.info("%s: n = %.4g +- %.2g /mm^2", row["case"], row["density_mean_per_mm2"],
                 row["density_std_per_mm2"])
    click.echo(str(folder / "summary.csv"))
