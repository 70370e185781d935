"""``blister plot``: the standard figures of any output."""
from pathlib import Path

import click

from blistercli.commands.options import verbosity


@click.command("plot")
@click.argument("run_path", metavar="RUN")
@click.option("--out", help="Stem of the PNG files (default beside the input).")
@verbosity
def command(run_path, out):
    """Standard figures of an output: an ensemble folder, a phase diagram or a P-V table."""
    from blistercli.errors import InputError
    from blistercli.viz.figures import plot_run
    if not Path(run_path).exists():
        raise InputError("RUN", f"{run_path} does not exist", "give an ensemble folder or an .h5 output")
    for p in plot_run(run_path, out):
        click.echo(str(p))
