"""What every figure shares: matplotlib on demand, atomic saving, insets."""
from pathlib import Path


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


def save(fig, path):
    """Write ``fig`` to ``path`` (PNG) atomically and close it; returns the path."""
    from blistercli.store.atomic import atomic_path
    pyplot = plt()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    pyplot.close(fig)
    return path


def inset(ax, box, x, y, xlabel, ylabel):
    ins = ax.inset_axes(box)
    ins.plot(x, y, "k")
    ins.set_xlabel(xlabel, fontsize=7)
    ins.set_ylabel(ylabel, fontsize=7)
    ins.tick_params(labelsize=6)
    return ins
