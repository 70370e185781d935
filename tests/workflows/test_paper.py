"""`blister paper --quick` and `blister plot`: every figure is written and readable."""
import pytest

from helpers import assert_one_line_error, invoke

FIGURES = ["fig2b-paper", "fig2b-cai-suo", "fig3d", "fig4", "fig5a", "fig6a", "fig6bc", "fig7",
           "fig8c", "fig8d", "fig9a", "fig9b"]


@pytest.mark.workflow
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
    # the physical skins' table: the default's row, its statements counted from its own run
    default = [line for line in doc.splitlines() if line.startswith("| default: gent, constant, paper chi |")]
    assert len(default) == 1
    runs = {(r["rho_rel"], r["T_K"]): r for r in read_summary(tmp_path / "paper" / "combinations" / "default")}
    from blistercli.calibration.objective import statement_met
    from blistercli.config.observations import statements
    met = sum(statement_met(b, runs[r, t]["blistering_fraction"]) for r, t, b in statements())
    assert default[0].split("|")[4].strip() == f"{met} of 12"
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


def test_a_users_run_is_plotted_for_publication(tmp_path, monkeypatch):
    """A user's run: vector output, a title that describes the run (not the paper's figure
    number), the ceiling, bars that stay at n >= 0, the observations overlaid, and the
    surfaces as domes at the true spacing with a colour bar."""
    import matplotlib
    import yaml
    monkeypatch.setitem(matplotlib.rcParams, "svg.fonttype", "none")       # text stays text
    (tmp_path / "run.yaml").write_text(yaml.safe_dump({
        "name": "mine", "replicates": 2, "lattice": {"sites": 6},
        "grid": {"rho_rel": [0.6, 1.2], "T_K": [315.0, 325.0]}}))
    (tmp_path / "obs.yaml").write_text(yaml.safe_dump({
        "base": "run.yaml", "fit": {"skin.modulus_factor": [10, 500]},
        "observations": [{"rho_rel": 0.6, "T_K": 325.0, "density_per_mm2": 0.1, "std_per_mm2": 0.02},
                         {"rho_rel": 2.2, "T_K": 315.0, "blisters": False}]}))
    invoke("ensemble", "run.yaml", "--out", "mine", "-q", cwd=tmp_path, check=True)
    out = invoke("plot", "mine", "--format", "svg", "--observations", "obs.yaml", cwd=tmp_path, check=True)
    paths = out.stdout.split()
    assert [p.split("ensemble-")[-1] for p in paths] == ["rho-T.svg", "surface.svg"]
    density = (tmp_path / paths[0]).read_text()
    for words in ("6 x 6 patch at l = 2.08 mm", "2 replicates per case",
                  "gent skin (J_m = 97.2)", "constant skin law",
                  "every defect inflated", "measured density", "experiment: none", "16-84 %"):
        assert words in density, words
    assert "Fig. 9a" not in density
    surface = (tmp_path / paths[1]).read_text()
    assert "blister height [mm]" in surface and ", 325 K" in surface
    png = invoke("plot", "mine", "--dpi", "80", cwd=tmp_path, check=True).stdout.split()
    import matplotlib.image
    low = matplotlib.image.imread(tmp_path / png[0])
    assert low.shape[1] == round(7.0 * 80)                               # the figure's width in inches x dpi


def test_a_run_of_an_earlier_layout_is_still_plotted(tmp_path):
    """A results.h5 whose config names a key that has moved (0.7's lattice.domain) is
    drawn, with a warning that its figures do not describe the run."""
    import json

    import h5py
    import yaml
    (tmp_path / "run.yaml").write_text(yaml.safe_dump({"replicates": 1, "lattice": {"sites": 4},
                                                       "cases": [{"rho_rel": 1.0, "T_K": 320.0}]}))
    invoke("ensemble", "run.yaml", "--out", "old", "-q", cwd=tmp_path, check=True)
    with h5py.File(tmp_path / "old/results.h5", "r+") as f:
        cfg = json.loads(f.attrs["inputs"])
        cfg["lattice"]["domain"] = "specimen"
        f.attrs["inputs"] = json.dumps(cfg)
    out = invoke("plot", "old", cwd=tmp_path, check=True)
    assert len(out.stdout.split()) == 2 and "earlier version" in out.stderr


def test_a_domes_height_gives_back_its_volume():
    """viz.ensemble.cap_height solves pi h (3 a^2 + h^2)/6 = V: shallow, hemispherical
    and tall caps come back to their volumes, and no volume gives no height."""
    import numpy as np
    from blistercli.viz.ensemble import cap_height
    a = np.array([1.0, 1.0, 1.0, 2.0])
    h = np.array([0.05, 1.0, 4.0, 0.0])
    V = np.pi * h * (3 * a**2 + h**2) / 6
    np.testing.assert_allclose(cap_height(V, a), h, rtol=1e-9, atol=1e-12)


def test_plot_out_never_replaces_a_file_it_did_not_write(tmp_path):
    """A user's file at the --out stem is refused, one line, untouched; blistercli's own
    figures there are redrawn in every format; --force replaces (issue 34)."""
    (tmp_path / "c.yaml").write_text("replicates: 1\nlattice: {sites: 3}\ncases: [{rho_rel: 1, T_K: 320}]\n")
    invoke("ensemble", "c.yaml", "--out", "r", "-q", cwd=tmp_path, check=True)
    (tmp_path / "fig-rho-T.png").write_text("mine")
    assert_one_line_error(invoke("plot", "r", "--out", "fig", cwd=tmp_path), "--out", "fig-rho-T.png",
                          "did not write", "--force")
    assert (tmp_path / "fig-rho-T.png").read_text() == "mine"
    for fmt in ("png", "pdf", "svg", "png"):
        invoke("plot", "r", "--out", "own", "--format", fmt, cwd=tmp_path, check=True)
    invoke("plot", "r", "--out", "fig", "--force", cwd=tmp_path, check=True)
    assert (tmp_path / "fig-rho-T.png").read_bytes()[:4] == b"\x89PNG"


def test_plot_observations_takes_a_file_of_measurements_alone(tmp_path):
    """No fit: and a base: that is not there: the figure needs the measurements only."""
    (tmp_path / "c.yaml").write_text("replicates: 1\nlattice: {sites: 3}\ncases: [{rho_rel: 1, T_K: 320}]\n")
    invoke("ensemble", "c.yaml", "--out", "r", "-q", cwd=tmp_path, check=True)
    (tmp_path / "m.yaml").write_text("base: gone.yaml\nobservations:\n"
                                     "  - {rho_rel: 1, T_K: 320, density_per_mm2: 0.05, std_per_mm2: 0.01}\n")
    out = invoke("plot", "r", "--observations", "m.yaml", cwd=tmp_path, check=True).stdout.split()
    assert out and all(p.endswith(".png") for p in out)
    (tmp_path / "bad.yaml").write_text("observations: [{rho_rel: 1, T_K: 320}]\n")
    assert_one_line_error(invoke("plot", "r", "--observations", "bad.yaml", cwd=tmp_path),
                          "observations[0]", "exactly one")
