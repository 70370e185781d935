"""The numbers a figure draws, read back from its artists, as the CSV written beside it.

Reading them from the drawn figure (not from what each figure function meant to draw)
makes the file the figure's own data: a user can redraw it in their style, and the two
cannot disagree. One row per drawn point, in long form:

    panel, series, x, y, y_low, y_high, value, x_label, y_label

``y_low``/``y_high`` are an error bar's ends, ``value`` the colour a map, a marked dome or
a coloured point carries; the axis labels give the units.
"""
import csv
import io

import numpy as np

from blistercli.viz.layout import is_colorbar

COLUMNS = ("panel", "series", "x", "y", "y_low", "y_high", "value", "x_label", "y_label")
# the first line of every such CSV: how the tool knows a file at a figure's path is its own
HEADER = "# the numbers drawn in {name}, by blistercli {version}; one row per drawn point"


def drawn_rows(fig):
    """[dict of COLUMNS] of every point drawn on ``fig``'s data axes."""
    from matplotlib.collections import LineCollection, PathCollection, QuadMesh
    from matplotlib.container import ErrorbarContainer
    rows = []
    for k, ax in enumerate(a for a in fig.axes if a.get_visible() and not is_colorbar(a)):
        title = (ax.get_title() or ax.get_title(loc="left") or f"panel {k + 1}").split("\n")[0]
        labels = {"x_label": ax.get_xlabel(), "y_label": ax.get_ylabel()}

        def add(series, x, y, low=None, high=None, value=None):
            for i in range(len(x)):
                rows.append({"panel": title, "series": series, "x": x[i], "y": y[i],
                             "y_low": None if low is None else low[i], "y_high": None if high is None else high[i],
                             "value": None if value is None else value[i], **labels})
        done = set()
        for c in ax.containers:
            if isinstance(c, ErrorbarContainer) and c.lines[0] is not None:
                line, caps, bars = c.lines
                x, y = (np.asarray(v, float) for v in line.get_data())
                low = high = None
                if bars and len(bars[0].get_segments()) == len(x):
                    seg = bars[0].get_segments()
                    low = [float(min(s[:, 1])) for s in seg]
                    high = [float(max(s[:, 1])) for s in seg]
                add(_series(c.get_label(), len(done)), x, y, low, high)
                done.update(id(a) for a in (line, *caps, *bars))
        for i, line in enumerate(ax.get_lines()):
            if id(line) in done or not line.get_visible():
                continue
            x, y = (np.asarray(v, float) for v in line.get_data())
            if line.get_transform() != ax.transData:       # a reference line in axes units
                x, y = _reference_line(line, ax)
            add(_series(line.get_label(), i), np.atleast_1d(x), np.atleast_1d(y))
        for i, coll in enumerate(ax.collections):
            if id(coll) in done or not coll.get_visible():
                continue
            if isinstance(coll, QuadMesh):
                value = np.asarray(coll.get_array(), float).ravel()
                centres = np.array([p.vertices[:4].mean(axis=0) for p in coll.get_paths()])
                add(_series(coll.get_label(), i, "map"), centres[:, 0], centres[:, 1], value=value)
            elif isinstance(coll, LineCollection):
                continue                         # error bars are read with their points
            elif coll.get_offset_transform() == ax.transData and len(coll.get_offsets()):
                xy = np.asarray(coll.get_offsets(), float)
                array = coll.get_array()
                value = None if array is None or len(array) != len(xy) else np.asarray(array, float)
                kind = "points" if isinstance(coll, PathCollection) else "marks"
                add(_series(coll.get_label(), i, kind), xy[:, 0], xy[:, 1], value=value)
            elif hasattr(coll, "allsegs"):           # a contour line: its vertices
                for level, segs in zip(coll.levels, coll.allsegs):
                    for seg in segs:
                        add(f"contour at {level:g}", seg[:, 0], seg[:, 1])
    return rows


def _series(label, i, kind="line"):
    return label if label and not str(label).startswith("_") else f"{kind} {i + 1}"


def _reference_line(line, ax):
    """An axhline/axvline's ends in data units."""
    xy = line.get_transform().transform(np.column_stack(line.get_data()))
    data = ax.transData.inverted().transform(xy)
    return data[:, 0], data[:, 1]


def csv_text(fig, name, version):
    """The CSV of ``fig``'s drawn numbers (``name``: the figure's file name)."""
    out = io.StringIO()
    out.write(HEADER.format(name=name, version=version) + "\n")
    writer = csv.DictWriter(out, COLUMNS, lineterminator="\n")
    writer.writeheader()
    for row in drawn_rows(fig):
        writer.writerow({k: _cell(v) for k, v in row.items()})
    return out.getvalue()


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, (float, np.floating)):
        return "" if not np.isfinite(v) else f"{float(v):.6g}"
    return str(v).replace("\n", " ")


def written_here(path):
    """Whether the CSV at ``path`` is one this module wrote."""
    try:
        with open(path, encoding="utf-8") as fh:
            return fh.readline().startswith("# the numbers drawn in ")
    except (OSError, UnicodeDecodeError):
        return False
