"""``blister paper``: the paper's figures and the table of its quoted numbers."""
import click

from blistercli.commands.options import verbosity


@click.command("paper")
@click.option("--out", default="runs/paper", show_default=True, help="Output folder.")
@click.option("--quick", is_flag=True, help="Small lattices and few seeds (a smoke test).")
@verbosity
def command(out, quick):
    """Reproduce the paper's figures and the side-by-side table of quoted numbers."""
    from blistercli.viz import common
    from blistercli.viz.paper import paper_figures
    from blistercli.workflows.paper import make_paper
    common.plt()                    # a missing matplotlib is said before the work
    paper = make_paper(out, quick=quick)
    for p in paper_figures(paper) + [paper.comparison_path]:
        click.echo(str(p))
