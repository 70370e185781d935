"""``blister paper``: the paper's figures and the table of its quoted numbers."""
import click

from blistercli.commands.options import verbosity


@click.command("paper")
@click.option("--out", default="runs/paper", show_default=True, help="Output folder.")
@click.option("--quick", is_flag=True, help="Small lattices and few seeds (a smoke test).")
@verbosity
def command(out, quick):
    """Reproduce the paper's figures and the side-by-side table of quoted numbers."""
    from blistercli.workflows.paper import make_paper
    for p in make_paper(out, quick=quick):
        click.echo(str(p))
