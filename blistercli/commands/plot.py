"""``blister plot``: the standard figures of any output, read through the store."""
import logging
from pathlib import Path

import click

from blistercli.commands.options import figure_format, verbosity

log = logging.getLogger("blistercli")


def _what_folder(path):
    """Why a folder that holds no results.h5 cannot be plotted, in words."""
    if (path / "evaluations").is_dir():
        return (f"{path} is an unfinished calibration (no calibration.h5)",
                "run the same blister calibrate command again to finish it")
    if (path / "parts").is_dir() or (path / "config.yaml").exists():
        return (f"{path} is an unfinished ensemble run (no results.h5)",
                "run the same blister ensemble command again to finish it")
    return f"{path} is not an ensemble folder (no results.h5)", "give an ensemble folder or an .h5 output"


def _read(path, reader, what):
    """``reader(path)``; a damaged or incomplete file as a one-line InputError naming it."""
    from blistercli.errors import InputError
    try:
        return reader(path)
    except KeyError as exc:
        raise InputError("RUN", f"{path} is a damaged {what}: {exc.args[0]!s} is missing",
                         "make it again with the command that wrote it") from None
    except (ValueError, OSError) as exc:
        raise InputError("RUN", f"{path} is a damaged {what}: {exc}",
                         "make it again with the command that wrote it") from None


def plot_output(path, out_stem=None, style=None, observations_path=None):
    """Read the output at ``path`` (an ensemble folder or an .h5 file of any command)
    through its store and draw its standard figures (``style``: a viz.common.FigureStyle;
    ``observations_path``: an observations file drawn over an ensemble's densities);
    returns the paths written."""
    from blistercli.errors import InputError
    from blistercli.store import curves
    from blistercli.store import ensemble as ensemble_store
    from blistercli.store import phase, pvtable
    from blistercli.store.atomic import check_writable
    from blistercli.store.hdf5 import kind_of
    from blistercli.viz import common, ensemble, phase as phase_viz, skin
    path = Path(path)
    if path.is_dir() and (path / "calibration.h5").exists():
        path = path / "calibration.h5"
    if path.is_dir():
        if not (path / "results.h5").exists():
            raise InputError("RUN", *_what_folder(path))
        folder, kind = path, "ensemble"
    else:
        folder, kind = path.parent, kind_of(path)
    stem = Path(out_stem) if out_stem else None
    common.plt()                             # a missing matplotlib is said before any reading
    if kind == "ensemble":
        stem = stem or folder / "figures" / "ensemble"
        check_writable(stem, "--out")
        results = _read(folder, ensemble_store.read_results, "ensemble results.h5")
        from blistercli.config.ensemble import resolve
        from blistercli.workflows.ensemble.summary import describe_run
        observations = list(results.observations)          # a prediction's calibration
        if observations_path:
            from blistercli.config.observations import measurements
            observations = measurements(observations_path)
        try:
            spec = resolve(results.config)
            description, specimen = describe_run(spec), spec.specimen_m
        except InputError:                    # a run of an earlier layout: its figures, undescribed
            log.warning("%s was made by an earlier version; its figures do not describe the run", folder)
            description, specimen = "", None
        return ensemble.ensemble_figures(results, stem, observations=observations, description=description,
                                         specimen_m=specimen, style=style)
    if observations_path:
        raise InputError("--observations", f"draws measurements over an ensemble's densities; {path.name} is a {kind}",
                         "give an ensemble folder, or mark a phase diagram's conditions in its config's conditions:"
                         if kind == "phase-diagram" else "give an ensemble folder")
    stem = stem or path.with_suffix("")
    check_writable(stem, "--out")
    if kind == "pv-table":
        return skin.pv_table_figures(_read(path, pvtable.read, "P-V table"), stem, style=style)
    if kind == "phase-diagram":
        d = _read(path, phase.read, "phase diagram")
        from blistercli.config.phase import resolve as resolve_phase
        spec = resolve_phase(d.config)
        from blistercli.workflows.phasediagram import warn_conditions_outside
        warn_conditions_outside(spec)
        return phase_viz.phase_figures(d, spec.model, curves.master_curve(spec.model.skin.curve_inputs()), stem, spec.conditions, style=style)
    if kind == "calibration":
        from blistercli.store.calibration import read_comparison, read_profiles
        from blistercli.viz.calibration import observations_figure, profile_figure
        profiles, fitted = _read(folder, read_profiles, "calibration")
        observed, conditions, density, replicates = _read(folder, read_comparison, "calibration")
        drawn = [observations_figure(observed, conditions, density, folder / "observations.png",
                                     title=folder.name, style=style, replicates=replicates)]
        if not profiles:
            log.warning("%s holds no profiles (a calibration without intervals): only the observations "
                        "figure is drawn", path)
            return drawn
        from blistercli.commands.describe import key_rows
        units = {key: f.unit for key, f in key_rows()}
        return [profile_figure(profiles, fitted, folder / "profiles.png", title=folder.name, style=style,
                               units=units)] + drawn
    raise InputError("RUN", f"{path} is a {kind} file, which has no standard figures",
                     "give an ensemble folder, a pv-table or a phase-diagram file")


@click.command("plot")
@click.argument("run_path", metavar="RUN")
@click.option("--out", help="Stem of the figure files (default beside the input).")
@figure_format
@click.option("--observations", "observations_path", type=click.Path(),
              help="An observations file (as for blister calibrate) to draw over an ensemble's densities.")
@click.option("--force", is_flag=True, help="Replace files at the --out stem that blistercli did not write.")
@verbosity
def command(run_path, out, fmt, dpi, observations_path, force):
    """Standard figures of an output: an ensemble folder, a phase diagram, a P-V table or
    a calibration."""
    from blistercli.errors import InputError
    from blistercli.viz.common import FigureStyle
    if not Path(run_path).exists():
        raise InputError("RUN", f"{run_path} does not exist", "give an ensemble folder or an .h5 output")
    # a stem the user chose may hold their own files; the default one is the output's
    style = FigureStyle(fmt, dpi, keep_foreign=bool(out) and not force)
    for p in plot_output(run_path, out, style, observations_path):
        click.echo(str(p))
