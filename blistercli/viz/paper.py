"""The paper's figures (``blister paper``) from what workflows.paper computed; each is
redrawn only when its inputs, or the code that draws it, changed (store.figures)."""
import hashlib
from pathlib import Path

from blistercli.constants import RHO0
from blistercli.physics.gel import CHI_MODELS
from blistercli.store import ensemble as ensemble_store
from blistercli.store import phase as phase_file
from blistercli.store.figures import FigureStamps, file_key
from blistercli.viz import ensemble, gel, phase, skin


TITLES = {"alpha": "Fig. 8d: blister density and mean volume against alpha",
          "history": "Fig. 8c: blister density during inflation (first replicate)",
          "rho-T": "Fig. 9a: blister density against crosslink density, the experiments' statements marked",
          "surface": "Fig. 9b: simulated surfaces"}
NAMES = {"alpha": "fig8d", "history": "fig8c", "rho-T": "fig9a", "surface": "fig9b"}


def _drawing_code_key():
    """A hash of the figure modules' sources: an edit to how a figure is drawn redraws it."""
    digest = hashlib.sha256()
    for path in sorted(Path(__file__).parent.glob("*.py")):
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def _move(figure, target):
    """A figure and the CSV of its numbers, moved together."""
    figure.replace(target)
    data = figure.with_suffix(".csv")
    if data.exists():
        data.replace(target.with_suffix(".csv"))


def paper_figures(paper):
    """Every figure of ``paper`` (a workflows.paper.PaperRuns) into ``paper.out/figures``;
    returns their paths."""
    figs = FigureStamps(paper.out / "figures")
    paths = []

    drawn_by = _drawing_code_key()

    def draw(names, inputs, fn):
        inputs = dict(inputs, drawn_by=drawn_by)
        targets = [figs.folder / n for n in names]
        if not figs.current(names, inputs):
            fn()
            figs.record(names, inputs)
        paths.extend(targets)

    curve, cfgs = paper.curve, paper.figure_configs
    c2 = cfgs["fig2b"]
    for chi in CHI_MODELS:
        draw([f"fig2b-{chi}.png"], dict(c2, chi=chi), lambda chi=chi: gel.gel_figure(
            figs.folder / f"fig2b-{chi}.png", chi_model=chi, prefactor="paper", T_ref=c2["T_ref_K"],
            rho=c2["rho_rel"] * RHO0, temperatures=c2["temperatures_K"]))
    draw(["fig3d.png"], cfgs["fig3d"], lambda: skin.pv_neck_figure(
        figs.folder / "fig3d.png", curve, cfgs["fig3d"]["neck_ratios"]))
    draw(["fig4.png"], cfgs["fig4"], lambda: skin.delamination_figure(
        figs.folder / "fig4.png", curve, cfgs["fig4"]["g0"]))
    model7, panels = paper.two_blisters
    draw(["fig7.png"], cfgs["fig7"], lambda: skin.two_blister_figure(figs.folder / "fig7.png", model7, panels))

    def draw_phase():
        for p in phase.phase_figures(phase_file.read(paper.phase_path), paper.phase_spec.model, curve,
                                     paper.out / "phase-diagram"):
            _move(p, figs.folder / p.name.replace("phase-diagram-", ""))
    draw(["fig5a.png", "fig6a.png", "fig6bc.png"],
         {"config": paper.phase_spec.resolved, "h5": file_key(paper.phase_path)}, draw_phase)

    def draw_ensemble(key, **kw):
        spec, folder = paper.runs[key]
        for p in ensemble.ensemble_figures(ensemble_store.read_results(folder), figs.folder / "ensemble",
                                           titles=TITLES, names=NAMES, description=paper.descriptions[key],
                                           specimen_m=spec.specimen_m, **kw):
            _move(p, figs.folder / p.name.replace("ensemble-", ""))
    f8 = paper.runs["fig8"][1]
    draw(["fig8c.png", "fig8d.png"], {"h5": file_key(f8 / "results.h5")},
         lambda: draw_ensemble("fig8"))
    f9 = paper.runs["fig9"][1]
    pred = paper.eq11
    predictions = {T: (pred.rho_rel, pred.n[T]) for T in pred.n}
    draw(["fig9a.png", "fig9b.png"], {"h5": file_key(f9 / "results.h5"), "pred": pred.key},
         lambda: draw_ensemble("fig9", surface_cases=paper.surface_labels, predictions=predictions,
                               observations=list(paper.statements)))
    return paths
