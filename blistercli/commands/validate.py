"""``blister validate CONFIG``: the resolved config, and what the run would cost, before it runs."""
import time

import click

from blistercli.commands.options import verbosity


@click.command("validate")
@click.argument("config_path", metavar="CONFIG.yaml")
@click.option("--set", "settings", multiple=True, metavar="KEY=VALUE", help="As for blister ensemble.")
@click.option("--calibration", "calibration_dir", type=click.Path(), help="As for blister ensemble.")
@click.option("--time-one", is_flag=True, help="Also run one replicate of the first case to estimate the cost.")
@verbosity
def command(config_path, settings, calibration_dir, time_one):
    """Check an ensemble config (its base chain, --set and --calibration as ensemble reads
    them), print the resolved config and the number of replicates it would run."""
    import yaml

    from blistercli.config import ensemble as config
    from blistercli.config.resources import resolve_config_path
    path = resolve_config_path(config_path, "CONFIG.yaml")
    settings = config.parse_set(settings)
    if calibration_dir:
        from blistercli.store.calibration import read_calibration
        from blistercli.workflows.calibration_applied import applied
        spec = applied(read_calibration(calibration_dir), path, settings)
    else:
        spec = config.load(path, changes=settings)
    click.echo(yaml.safe_dump(spec.resolved, sort_keys=False).rstrip())
    n_cases = len(spec.cases) + len(spec.alphas)
    total = n_cases * spec.replicates
    click.echo(f"# valid: {n_cases} case(s) x {spec.replicates} replicate(s) = {total} replicate(s) "
               f"on {spec.lattice.sites} x {spec.lattice.sites} sites, {spec.n_jobs} worker(s)")
    if time_one:
        from blistercli.store import curves
        from blistercli.workflows.ensemble import cases, replicate
        curve = curves.master_curve(spec.model.skin.curve_inputs())
        setup = cases.case_setups(spec, curve)[0]
        start = time.perf_counter()
        replicate.run_replicate(setup, spec.lattice, spec.integrator, spec.read, curve,
                                replicate.seed_for(spec.seed, 0, 0))
        seconds = time.perf_counter() - start
        click.echo(f"# one replicate of {setup.label} took {seconds:.2g} s here: the run, about "
                   f"{seconds * total / max(1, spec.n_jobs):.2g} s if its cases cost alike")
