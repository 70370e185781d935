"""Options that every command shares, defined once."""
import logging
import sys

import click

from blistercli.constants import FIGURE_FORMATS

log = logging.getLogger("blistercli")


def configure_logging(verbose=False, quiet=False):
    """The package logger's one handler: stderr, bare messages; -q warnings only."""
    level = logging.WARNING if quiet else (logging.DEBUG if verbose else logging.INFO)
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("%(message)s"))
    log.handlers[:] = [handler]
    log.setLevel(level)
    log.propagate = False


def _set(ctx, param, value):
    state = ctx.find_root().ensure_object(dict)
    if value:
        state[param.name] = True
    configure_logging(state.get("verbose", False), state.get("quiet", False))
    return value


def verbosity(fn):
    """-v/--verbose and -q/--quiet, accepted before or after the command name."""
    fn = click.option("-q", "--quiet", is_flag=True, expose_value=False, callback=_set,
                      help="Only warnings and errors; no progress bar.")(fn)
    return click.option("-v", "--verbose", is_flag=True, expose_value=False, callback=_set,
                        help="More log output.")(fn)


def quiet(ctx):
    return ctx.find_root().ensure_object(dict).get("quiet", False)


def figure_format(fn):
    """--format and --dpi of every command that draws figures (imports no matplotlib)."""
    fn = click.option("--dpi", type=click.IntRange(30, 1200), default=150, show_default=True,
                      help="Resolution of png output.")(fn)
    return click.option("--format", "fmt", type=click.Choice(FIGURE_FORMATS), default="png",
                        show_default=True, help="File format: png, or pdf/svg (vector) for publication.")(fn)
