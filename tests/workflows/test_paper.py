"""`blister paper --quick` and `blister plot`: every figure is written and readable."""
import pytest

from helpers import assert_one_line_error, invoke

FIGURES = ["fig2b-paper", "fig2b-cai-suo", "fig3d", "fig4", "fig5a", "fig6a", "fig6bc", "fig7",
           "fig8c", "fig8d", "fig9a", "fig9b"]


@pytest.mark.slow
def test_paper_quick_writes_every_figure_and_the_table(tmp_path):
    invoke("-q", "paper", "--quick", "--out", tmp_path / "paper", cwd=tmp_path, check=True)
    figs = tmp_path / "paper" / "figures"
    for name in FIGURES:
        _assert_drawn(figs / f"{name}.png")
    doc = (tmp_path / "paper" / "paper-comparison.md").read_text()
    rows = _table_rows(doc)
    # the tool's columns are computed, not quoted: chi0 + chi1 T for the paper's chi ...
    chi300 = rows["chi at 300 K"]
    assert chi300[3] == f"{-12.917 + 0.044959 * 300.0:.3f}" and chi300[3] != chi300[2]
    # ... and the density table holds the fig9 run's own summary, read back independently
    from blistercli.store.ensemble import read_summary
    summary = {(r["rho_rel"], r["T_K"]): r for r in read_summary(tmp_path / "paper" / "paper-fig9")}
    dens = [line.split("|")[1:-1] for line in doc.splitlines() if line.startswith("| 1 | 320 |")]
    assert len(dens) == 1
    assert dens[0][3].strip().startswith(f"{summary[1.0, 320.0]['density_mean_per_mm2']:.3f} +- ")
    # nothing changed: the second run redraws nothing (figure stamps) and is fast
    mtimes = {p: p.stat().st_mtime_ns for p in figs.glob("*.png")}
    invoke("-q", "paper", "--quick", "--out", tmp_path / "paper", cwd=tmp_path, check=True)
    assert all(p.stat().st_mtime_ns == m for p, m in mtimes.items())
    # blister plot on each kind of output
    for target in (tmp_path / "paper" / "paper-fig8", tmp_path / "paper" / "phase-diagram.h5"):
        out = invoke("plot", target, cwd=tmp_path, check=True).stdout.split()
        assert out and all(p.endswith(".png") for p in out)


def _assert_drawn(path):
    """A PNG that decodes to a picture of sensible size with something drawn on it."""
    import matplotlib.image
    import numpy as np
    img = matplotlib.image.imread(path)
    assert img.ndim == 3 and min(img.shape[:2]) >= 300, (path.name, img.shape)
    assert np.std(img[..., :3]) > 0.02, path.name            # not a blank canvas


def _table_rows(doc):
    """{quantity: cells} of the comparison's "| paper | quantity | quoted | tool ... |" rows."""
    rows = {}
    for line in doc.splitlines():
        cells = [c.strip() for c in line.split("|")[1:-1]]
        if len(cells) >= 4:
            rows.setdefault(cells[1], cells)
    return rows


def test_plot_of_a_pv_table_and_bad_targets(tmp_path):
    table = tmp_path / "t.h5"
    invoke("pv-table", "--out", table, "--R0-m", "1e-3", cwd=tmp_path, check=True)
    out = invoke("plot", table, cwd=tmp_path, check=True).stdout.split()
    assert len(out) == 3
    assert_one_line_error(invoke("plot", tmp_path / "missing", cwd=tmp_path), "RUN")
