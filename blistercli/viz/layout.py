"""What a reviewer looks for in a figure, measured from matplotlib's own extents.

``layout_defects(fig)`` lists, in words, what a journal would send back: text or a legend
off the canvas that will be saved, two texts on top of each other, a legend or an inset
over plotted data, an axis without a label or without its unit. The suite runs it on every
figure the tool saves (tests/conftest.py); it is plain matplotlib, so a user's own
figure can be checked the same way.
"""
import re

import numpy as np

# a line (a curve, not markers) may pass under a legend for this share of its vertices
LINE_SHARE = 0.05
# texts and boxes may touch by this much (display pixels) before they count as overlapping
TOUCH_PX = 1.0
# "[kPa]", "[-]", "[mm$^{-2}$]": a unit in square brackets, as every axis here gives it
UNIT = re.compile(r"\[[^\]]+\]")


def layout_defects(fig, canvas=None):
    """Defects of ``fig`` in words (an empty list: none). ``canvas``: the saved area as a
    matplotlib Bbox in display pixels (default the figure; viz.common.saved_canvas gives the
    tight box save writes when something runs past the figure). The figure is drawn again here: a
    constrained layout settles over two draws, and savefig's is the second."""
    fig.draw_without_rendering()          # positions and extents; no pixels needed
    renderer = fig.canvas.get_renderer()
    canvas = canvas or fig.bbox
    defects = []
    texts = _texts(fig, renderer)
    for name, box in texts + _boxes(fig, renderer):
        if _outside(box, canvas):
            defects.append(f"{name} runs off the canvas")
    defects += _overlaps(texts)
    defects += _legends_over_texts(fig, renderer, texts)
    figure_legends = [(f"the figure's legend {_first_entry(leg)!r}", leg.get_window_extent(renderer))
                      for leg in fig.legends if leg.get_visible()]
    for ax in _data_axes(fig):
        defects += _covered(ax, renderer, figure_legends)
        defects += _unlabelled(ax)
    return list(dict.fromkeys(defects))        # a twin's panel finds the same defects again


def _label(artist):
    text = artist.get_text().replace("\n", " ")
    return f"text {text[:40]!r}"


def _texts(fig, renderer):
    """(name, display box) of every drawn, non-empty text outside legends: titles, axis
    labels, annotations and the tick labels of the ticks within each axis' view."""
    from matplotlib.text import Text
    in_legends = {id(t) for leg in _legends(fig) for t in [*leg.get_texts(), leg.get_title()]}
    all_ticks, drawn = set(), []
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            for tick in [*axis.get_major_ticks(), *axis.get_minor_ticks()]:
                all_ticks.update((id(tick.label1), id(tick.label2)))
            if ax.get_visible() and ax.axison and axis.get_visible():
                # the ticks matplotlib draws: those within the view (a private helper,
                # the one Axis.draw itself uses)
                for tick in axis._update_ticks():
                    drawn += [t for t in (tick.label1, tick.label2) if t.get_visible()]
    others = [t for t in fig.findobj(Text) if id(t) not in all_ticks and id(t) not in in_legends
              and t.get_visible() and (t.axes is None or t.axes.get_visible())]
    found = []
    for t in [*others, *drawn]:
        if not t.get_text().strip():
            continue
        box = t.get_window_extent(renderer)
        if box.width > 0 and box.height > 0:
            found.append((_label(t), box))
    return found


def _legends(fig):
    from matplotlib.legend import Legend
    return [leg for leg in fig.findobj(Legend) if leg.get_visible()]


def _boxes(fig, renderer):
    """(name, display box) of every legend and colour bar."""
    found = [(f"legend {_first_entry(leg)!r}", leg.get_window_extent(renderer)) for leg in _legends(fig)]
    for ax in fig.axes:
        if is_colorbar(ax):
            found.append(("colour bar", ax.get_tightbbox(renderer)))
    return found


def _first_entry(legend):
    texts = legend.get_texts()
    return texts[0].get_text()[:30] if texts else ""


def is_colorbar(ax):
    """Whether ``ax`` is a colour bar's axes (not a panel of data)."""
    return hasattr(ax, "_colorbar") or ax.get_label() == "<colorbar>"


def _outside(box, canvas, slack=TOUCH_PX):
    return (box.x0 < canvas.x0 - slack or box.y0 < canvas.y0 - slack
            or box.x1 > canvas.x1 + slack or box.y1 > canvas.y1 + slack)


def _overlap(a, b):
    """Whether two display boxes overlap by more than a touch."""
    return (min(a.x1, b.x1) - max(a.x0, b.x0) > TOUCH_PX) and (min(a.y1, b.y1) - max(a.y0, b.y0) > TOUCH_PX)


def _overlaps(texts):
    return [f"{a} overlaps {b}" for i, (a, box_a) in enumerate(texts) for b, box_b in texts[i + 1:]
            if _overlap(box_a, box_b)]


def _legends_over_texts(fig, renderer, texts):
    """A legend over a title, a label or a tick label."""
    boxes = [(leg, leg.get_window_extent(renderer)) for leg in _legends(fig)]
    return [f"the legend {_first_entry(leg)!r} covers {name}" for leg, box in boxes for name, other in texts
            if _overlap(box, other)]


def _data_axes(fig):
    return [ax for ax in fig.axes if ax.get_visible() and ax.axison and not is_colorbar(ax)]


def _covered(ax, renderer, figure_legends=()):
    """A legend (its own or the figure's) or an inset of ``ax`` over its plotted points,
    or over more than LINE_SHARE of a curve's vertices within the axes."""
    covers = list(figure_legends)
    legend = ax.get_legend()
    if legend is not None and legend.get_visible():
        covers.append((f"the legend of {_axes_name(ax)}", legend.get_window_extent(renderer)))
    for child in ax.child_axes:
        if child.get_visible():
            covers.append((f"an inset of {_axes_name(ax)}", child.get_tightbbox(renderer)))
    if not covers:
        return []
    view = ax.bbox
    defects = []
    for name, box in covers:
        for line in [line for a in _with_twins(ax) for line in a.get_lines()]:
            xy = _display_vertices(line)
            if xy is None:
                continue
            shown = _inside(xy, view)
            if not shown.any():
                continue
            under = _inside(xy, box) & shown
            marked = line.get_marker() not in (None, "", " ", "None", "none")
            curve = line.get_linestyle() not in ("", " ", "None", "none")
            share = under.sum() / shown.sum()
            # a straight reference line (a ceiling, an axis at zero) may pass under a legend;
            # a data point may not, nor a dense curve's LINE_SHARE
            if (marked and under.any()) or (curve and len(xy) >= 5 and share > LINE_SHARE):
                defects.append(f"{name} covers {under.sum()} of {shown.sum()} points of "
                               f"{_line_name(line)}")
        for coll in ax.collections:
            offsets = _display_offsets(coll)
            if offsets is None:
                continue
            under = _inside(offsets, box) & _inside(offsets, view)
            if under.any():
                defects.append(f"{name} covers {under.sum()} plotted point(s)")
    return defects


def _with_twins(ax):
    """``ax`` and the axes drawn over it (twinx/twiny): a legend over either's lines covers data."""
    return [ax, *(a for a in ax.figure.axes if a is not ax and a.bbox.bounds == ax.bbox.bounds
                  and not is_colorbar(a))]


def _axes_name(ax):
    title = ax.get_title() or ax.get_title(loc="left")
    return f"panel {title[:40]!r}" if title else "a panel"


def _line_name(line):
    label = line.get_label()
    return f"line {label[:30]!r}" if label and not label.startswith("_") else "a line"


def _display_vertices(line):
    xy = np.asarray(line.get_xydata(), float)
    if xy.ndim != 2 or len(xy) == 0:
        return None
    xy = xy[np.isfinite(xy).all(axis=1)]
    if len(xy) == 0:
        return None
    return line.get_transform().transform(xy)


def _display_offsets(coll):
    from matplotlib.collections import PathCollection
    if not isinstance(coll, PathCollection):
        return None                  # meshes and fills are areas; a legend over them is fine
    offsets = np.asarray(coll.get_offsets(), float)
    if offsets.ndim != 2 or len(offsets) == 0:
        return None
    offsets = offsets[np.isfinite(offsets).all(axis=1)]
    return coll.get_offset_transform().transform(offsets) if len(offsets) else None


def _inside(xy, box):
    return (xy[:, 0] > box.x0) & (xy[:, 0] < box.x1) & (xy[:, 1] > box.y0) & (xy[:, 1] < box.y1)


def _unlabelled(ax):
    """An axis whose tick labels show must say what it is and in what unit."""
    defects = []
    for which, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
        if not axis.get_visible() or not any(t.get_visible() and t.get_text() for t in axis.get_ticklabels()):
            continue                 # a shared axis: the labelled neighbour names it
        label = axis.get_label().get_text()
        if not label.strip():
            defects.append(f"the {which} axis of {_axes_name(ax)} has no label")
        elif not UNIT.search(label):
            defects.append(f"the {which} axis of {_axes_name(ax)} ({label!r}) gives no unit in [ ]")
    return defects


def border_ink(png_path, margin_px=2):
    """Defects of a written PNG: ink (anything not the background's colour) on its outer
    ``margin_px`` pixels, where a cut title or label shows."""
    import matplotlib.image
    img = np.asarray(matplotlib.image.imread(png_path), float)[..., :3]
    background = img[0, 0] if np.allclose(img[0, 0], img[-1, -1]) else np.ones(3)
    edge = np.ones(img.shape[:2], bool)
    edge[margin_px:-margin_px, margin_px:-margin_px] = False
    inked = np.abs(img[edge] - background).max(axis=1) > 0.05
    return [f"ink on the outer {margin_px} px ({inked.sum()} pixels)"] if inked.any() else []
