"""``blister plot``: the standard figures of any output, read through the store."""
from pathlib import Path

import click

from blistercli.commands.options import verbosity


def plot_output(path, out_stem=None):
    """Read the output at ``path`` (an ensemble folder or an .h5 file of any command)
    through its store and draw its standard figures; returns the paths written."""
    from blistercli.config.spec import blister_model
    from blistercli.errors import InputError
    from blistercli.store import curves
    from blistercli.store import ensemble as ensemble_store
    from blistercli.store import phase, pvtable
    from blistercli.store.hdf5 import kind_of
    from blistercli.viz import ensemble, phase as phase_viz, skin
    path = Path(path)
    folder = path if path.is_dir() else path.parent
    kind = "ensemble" if path.is_dir() else kind_of(path)
    stem = Path(out_stem) if out_stem else None
    if kind == "ensemble":
        return ensemble.ensemble_figures(ensemble_store.read_results(folder),
                                         stem or folder / "figures" / "ensemble")
    if kind == "pv-table":
        return skin.pv_table_figures(pvtable.read(path), stem or path.with_suffix(""))
    if kind == "phase-diagram":
        d = phase.read(path)
        return phase_viz.phase_figures(d, blister_model(d.config), curves.master_curve(),
                                       stem or path.with_suffix(""))
    raise InputError("RUN", f"{path} is a {kind} file, which has no standard figures",
                     "give an ensemble folder, a pv-table or a phase-diagram file")


@click.command("plot")
@click.argument("run_path", metavar="RUN")
@click.option("--out", help="Stem of the PNG files (default beside the input).")
@verbosity
def command(run_path, out):
    """Standard figures of an output: an ensemble folder, a phase diagram or a P-V table."""
    from blistercli.errors import InputError
    if not Path(run_path).exists():
        raise InputError("RUN", f"{run_path} does not exist", "give an ensemble folder or an .h5 output")
    for p in plot_output(run_path, out):
        click.echo(str(p))
