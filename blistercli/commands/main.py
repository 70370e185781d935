"""The ``blister`` group and its entry point: one-line errors, exit codes.

Exit codes: 0 done; 2 bad input (one line naming the field and the fix); 3 a
solver did not converge; 1 a file could not be written; 130 interrupted.
"""
import sys

import click

from blistercli import __version__
from blistercli.errors import BlisterError, ConvergenceError, InputError
from blistercli.commands import calibrate, describe, ensemble, info, paper, phase_diagram, plot, pv_table, validate
from blistercli.commands.options import configure_logging, verbosity


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="blister")
@verbosity
def cli():
    """Blistering of thermo-sensitive hydrogels: P-V tables, the phase diagram, lattice
    ensembles and their calibration, the paper's figures."""


for command in (pv_table.command, phase_diagram.command, ensemble.command, calibrate.command,
                plot.command, paper.command, describe.command, validate.command, info.info, info.export):
    cli.add_command(command)


def main(argv=None):
    """Run the command line in this process; returns the exit code (used by the tests)."""
    configure_logging()
    try:
        cli.main(args=argv, prog_name="blister", standalone_mode=False)
    except click.exceptions.Exit as exc:
        return exc.exit_code
    except click.exceptions.Abort:
        click.echo("interrupted", err=True)
        return 130
    except click.UsageError as exc:
        click.echo(f"error: {exc.format_message()} (see 'blister --help')", err=True)
        return 2
    except InputError as exc:
        click.echo(f"error: {exc}", err=True)
        return 2
    except ConvergenceError as exc:
        click.echo(f"error: numerical failure: {exc}", err=True)
        return 3
    except BlisterError as exc:
        click.echo(f"error: {exc}", err=True)
        return 2
    except OSError as exc:     # disk full, permission denied... while writing
        where = f" {exc.filename}" if getattr(exc, "filename", None) else ""
        click.echo(f"error: could not write{where}: {exc.strerror or exc}; earlier results "
                   "are left as they were (outputs are replaced only when complete)", err=True)
        return 1
    except KeyboardInterrupt:
        click.echo("interrupted", err=True)
        return 130
    except SystemExit as exc:
        return exc.code
    return 0


def entry():
    sys.exit(main())
