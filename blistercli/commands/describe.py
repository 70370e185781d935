"""``blister describe [KEY]``: every config key with its unit, range, default and meaning,
read from the schema itself (so it cannot disagree with what is checked)."""
import click

from blistercli.commands.options import verbosity


def _rows(schema, prefix=""):
    for key, f in schema.items():
        name = f"{prefix}{key}"
        if f.kind is dict and isinstance(f.items, dict):
            yield from _rows(f.items, f"{name}.")
        else:
            yield name, f


def key_rows():
    """[(dotted key, Field)] of an ensemble config: the shared sections and the run's own keys."""
    from blistercli.config import ensemble
    return list(_rows(ensemble.SCHEMA))


def describe_field(name, f):
    default = "null" if f.default is None else f.default
    unit = f" [{f.unit}]" if f.unit and f.unit != "1" else ""
    return f"{name}{unit}: {f.help or '-'}\n    default {default}; {f.describe_range()}"


@click.command("describe")
@click.argument("key", required=False)
@verbosity
def command(key):
    """Every config key (or those under KEY, e.g. skin or skin.R0_m) with its unit, range,
    default and meaning."""
    import difflib

    from blistercli.errors import InputError
    rows = key_rows()
    chosen = [(n, f) for n, f in rows if key is None or n == key or n.startswith(f"{key}.")]
    if not chosen:
        near = difflib.get_close_matches(key, [n for n, _ in rows], n=1, cutoff=0.5)
        raise InputError("KEY", f"{key!r} is not a config key",
                         f"did you mean {near[0]!r}?" if near else "run blister describe for the list")
    for name, f in chosen:
        click.echo(describe_field(name, f))
