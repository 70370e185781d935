"""The figure review (blistercli.viz.layout) finds each defect it names, and passes a
clean figure; tests/conftest.py runs it on every figure the suite makes the tool save."""
import numpy as np
import pytest

from blistercli.viz import common, layout


@pytest.fixture
def plt():
    return common.plt()


def _clean(plt):
    fig, ax = plt.subplots(figsize=(5, 3.5), layout="constrained")
    x = np.linspace(0, 1, 50)
    ax.plot(x, x**2, label="curve")
    ax.set_xlabel("volume V [mm$^3$]")
    ax.set_ylabel("pressure P [kPa]")
    ax.set_title("a clean figure")
    ax.legend(loc="upper left")
    return fig, ax


def test_a_clean_figure_passes(plt):
    fig, _ = _clean(plt)
    assert layout.layout_defects(fig) == []


def test_a_title_past_the_canvas_is_found(plt):
    fig, ax = _clean(plt)
    ax.set_title("a title far too long for a figure five inches wide, which runs off both of its sides")
    assert any("runs off the canvas" in d for d in layout.layout_defects(fig))


def test_the_canvas_save_writes_holds_what_runs_past_the_figure(plt, tmp_path):
    fig, ax = _clean(plt)
    ax.set_title("a title far too long for a figure five inches wide, which runs off both of its sides")
    assert layout.layout_defects(fig, common.saved_canvas(fig)) == []
    assert layout.border_ink(common.save(fig, tmp_path / "f.png")) == []


def test_overlapping_texts_are_found(plt):
    fig, ax = _clean(plt)
    ax.text(0.5, 0.5, "one note", transform=ax.transAxes)
    ax.text(0.52, 0.5, "another note", transform=ax.transAxes)
    assert any("overlaps" in d for d in layout.layout_defects(fig))


def test_a_legend_over_points_or_over_a_curve_is_found(plt):
    fig, ax = _clean(plt)
    ax.plot([0.05], [0.9], "o", label="a point under the legend")
    ax.legend(loc="upper left")
    assert any("covers" in d and "points of" in d for d in layout.layout_defects(fig))
    fig, ax = _clean(plt)
    ax.plot(np.linspace(0, 0.3, 40), np.full(40, 0.95), label="a curve under the legend")
    ax.legend(loc="upper left")
    assert any("covers" in d for d in layout.layout_defects(fig))


def test_a_figure_legend_over_an_axis_label_is_found(plt):
    fig, ax = _clean(plt)
    ax.get_legend().remove()
    fig.legend(loc="lower center")
    assert any("covers text" in d for d in layout.layout_defects(fig))


def test_an_inset_over_a_curve_is_found(plt):
    fig, ax = _clean(plt)
    common.inset(ax, [0.55, 0.5, 0.4, 0.45], [0, 1], [0, 1], "T [K]", "chi [-]")
    assert any("an inset" in d for d in layout.layout_defects(fig))


def test_an_axis_without_a_label_or_unit_is_found(plt):
    fig, ax = _clean(plt)
    ax.set_xlabel("volume")
    ax.set_ylabel("")
    defects = layout.layout_defects(fig)
    assert any("x axis" in d and "no unit" in d for d in defects)
    assert any("y axis" in d and "no label" in d for d in defects)


def test_ink_on_the_border_of_a_png_is_found(plt, tmp_path):
    fig, ax = _clean(plt)
    fig.patches.append(plt.Rectangle((0, 0), 1, 1, transform=fig.transFigure, fill=False, lw=2))
    path = tmp_path / "boxed.png"
    fig.savefig(path)
    assert layout.border_ink(path)


def test_the_csv_beside_a_figure_holds_the_numbers_it_draws(plt, tmp_path):
    """Lines, error bars with their ends, reference lines in data units; a user's CSV at
    the figure's path is refused when the figure keeps foreign files."""
    import csv
    fig, ax = _clean(plt)
    ax.errorbar([0.2, 0.6], [0.3, 0.5], yerr=[[0.1, 0.1], [0.2, 0.05]], fmt="o", label="measured")
    ax.axhline(0.75, label="ceiling")
    common.save(fig, tmp_path / "f.png")
    text = (tmp_path / "f.csv").read_text()
    assert text.startswith("# the numbers drawn in f.png, by blistercli ")
    rows = list(csv.DictReader(text.splitlines()[1:]))
    curve = [r for r in rows if r["series"] == "curve"]
    assert len(curve) == 50 and float(curve[-1]["y"]) == 1.0 and curve[0]["y_label"] == "pressure P [kPa]"
    bars = [r for r in rows if r["series"] == "measured"]
    assert [(float(r["y_low"]), float(r["y_high"])) for r in bars] == [(0.2, 0.5), (0.4, 0.55)]
    ceiling = [r for r in rows if r["series"] == "ceiling"]
    assert [float(r["y"]) for r in ceiling] == [0.75, 0.75]
    (tmp_path / "mine.csv").write_text("my own numbers\n")
    fig, _ = _clean(plt)
    from blistercli.errors import InputError
    with pytest.raises(InputError, match="mine.csv"):
        common.save(fig, tmp_path / "mine.png", common.FigureStyle(keep_foreign=True))
    assert (tmp_path / "mine.csv").read_text() == "my own numbers\n"
