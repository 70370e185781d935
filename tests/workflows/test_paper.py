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
        assert (figs / f"{name}.png").stat().st_size > 10000, name
    doc = (tmp_path / "paper" / "paper-comparison.md").read_text()
    for quoted in ("0.51", "0.92", "0.06", "0.93", "0.98", "305.15", "0.13 /mm^2", "0.79"):
        assert quoted in doc
    assert doc.count("\n|") > 20
    # nothing changed: the second run redraws nothing (figure stamps) and is fast
    mtimes = {p: p.stat().st_mtime_ns for p in figs.glob("*.png")}
    invoke("-q", "paper", "--quick", "--out", tmp_path / "paper", cwd=tmp_path, check=True)
    assert all(p.stat().st_mtime_ns == m for p, m in mtimes.items())
    # blister plot on each kind of output
    for target in (tmp_path / "paper" / "paper-fig8", tmp_path / "paper" / "phase-diagram.h5"):
        out = invoke("plot", target, cwd=tmp_path, check=True).stdout.split()
        assert out and all(p.endswith(".png") for p in out)


def test_plot_of_a_pv_table_and_bad_targets(tmp_path):
    table = tmp_path / "t.h5"
    invoke("pv-table", "--out", table, "--R0-m", "1e-3", cwd=tmp_path, check=True)
    out = invoke("plot", table, cwd=tmp_path, check=True).stdout.split()
    assert len(out) == 3
    assert_one_line_error(invoke("plot", tmp_path / "missing", cwd=tmp_path), "RUN")
