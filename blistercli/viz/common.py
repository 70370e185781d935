"""What every figure shares: matplotlib on demand, the output format, atomic saving, insets."""
from dataclasses import dataclass
from pathlib import Path

from blistercli.constants import FIGURE_FORMATS as FORMATS
from blistercli.viz import figure_data

# the symbols every figure writes the same way (mathtext)
RHO0 = r"$\rho_0$"
PER_MM2 = r"mm$^{-2}$"
RHO_AXIS = r"crosslink density $\rho/\rho_0$ [-]"
T_AXIS = r"temperature $T$ [K]"
DENSITY_AXIS = r"blister density $n$ [mm$^{-2}$]"


# every figure names its maker in its metadata, so a file at a figure's path that does not
# is known to be someone else's
CREATOR = "blistercli"


@dataclass(frozen=True)
class FigureStyle:
    """How figures are written: ``format`` one of FORMATS, ``dpi`` for raster output;
    ``keep_foreign``: refuse to replace a file at a figure's path that blistercli did not
    write (a user-chosen ``--out`` stem)."""

    format: str = "png"
    dpi: int = 150
    keep_foreign: bool = False


def written_here(path):
    """Whether the figure file at ``path`` names blistercli as its maker."""
    try:
        return CREATOR.encode() in Path(path).read_bytes()
    except OSError:
        return False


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
    data_path = path.with_suffix(".csv")
    for target, ours in ((path, written_here), (data_path, figure_data.written_here)):
        if style.keep_foreign and target.exists() and not ours(target):
            from blistercli.errors import InputError
            pyplot.close(fig)
            raise InputError("--out", f"{target} exists and blistercli did not write it",
                             "choose another --out stem, or pass --force to replace it")
    path.parent.mkdir(parents=True, exist_ok=True)
    key = "Creator" if style.format in ("pdf", "svg") else "Software"
    canvas = saved_canvas(fig)
    # ink past the figure (a long title, a tick label, a legend outside the axes) would be
    # cut: the canvas then grows to hold it, and only then (a journal's width is kept otherwise)
    extra = {} if canvas is fig.bbox else {"bbox_inches": "tight", "pad_inches": PAD_INCHES}
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=style.dpi, format=style.format, metadata={key: CREATOR}, **extra)
    # the numbers drawn, beside the figure, so a user can redraw it in their own style
    from blistercli import __version__
    with atomic_path(data_path) as tmp:
        Path(tmp).write_text(figure_data.csv_text(fig, path.name, __version__), encoding="utf-8")
    pyplot.close(fig)
    return path


PAD_INCHES = 0.04


def saved_canvas(fig):
    """The area ``save`` writes, in display pixels: the figure, or, when something drawn
    lies outside it, the tight box around all ink plus PAD_INCHES."""
    from matplotlib.transforms import Bbox
    fig.draw_without_rendering()        # the layout and the extents, no pixels
    ink = fig.get_tightbbox(fig.canvas.get_renderer())
    w, h = fig.get_size_inches()
    if ink.x0 >= 0 and ink.y0 >= 0 and ink.x1 <= w and ink.y1 <= h:
        return fig.bbox
    return Bbox(ink.padded(PAD_INCHES).get_points() * fig.dpi)


def inset(ax, box, x, y, xlabel, ylabel):
    ins = ax.inset_axes(box)
    ins.plot(x, y, "k")
    ins.set_xlabel(xlabel, fontsize=7)
    ins.set_ylabel(ylabel, fontsize=7)
    ins.tick_params(labelsize=6)
    return ins
