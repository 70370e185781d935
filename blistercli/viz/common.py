"""What every figure shares: matplotlib on demand, the output format, atomic saving, insets."""
from dataclasses import dataclass
from pathlib import Path

FORMATS = ("png", "pdf", "svg")


@dataclass(frozen=True)
class FigureStyle:
    """How figures are written: ``format`` one of FORMATS, ``dpi`` for raster output."""

    format: str = "png"
    dpi: int = 150


def plt():
    """matplotlib.pyplot on the Agg backend; a one-line error when matplotlib is missing."""
    try:
        import matplotlib
    except ImportError:
        from blistercli.errors import InputError
        raise InputError("figures", "matplotlib is not installed",
                         "pip install 'blistercli[plot]'") from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as pyplot
    return pyplot


def save(fig, path, style=None):
    """Write ``fig`` to ``path`` atomically (its suffix replaced by the style's format) and
    close it; returns the path written."""
    from blistercli.store.atomic import atomic_path
    style = style or FigureStyle()
    pyplot = plt()
    path = Path(path).with_suffix(f".{style.format}")
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=style.dpi, format=style.format)
    pyplot.close(fig)
    return path


def inset(ax, box, x, y, xlabel, ylabel):
    ins = ax.inset_axes(box)
    ins.plot(x, y, "k")
    ins.set_xlabel(xlabel, fontsize=7)
    ins.set_ylabel(ylabel, fontsize=7)
    ins.tick_params(labelsize=6)
    return ins
