"""docs/figures.md and docs/figures/: one small PNG of every figure kind the tool draws,
each with how to read it (make figures). The images are made here from small seeded runs
through the command line, never edited by hand; a second run leaves them unchanged."""
import os
import shutil
import sys
import tempfile
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
WIDTH_PX = 560            # the gallery's images: small enough to keep in the repository

RUN = {"name": "gallery", "replicates": 3, "lattice": {"sites": 8},
       "grid": {"rho_rel": [0.6, 0.8, 1.0, 1.2], "T_K": [315.0, 325.0]}}
OBSERVATIONS = {"base": "run.yaml", "fit": {"skin.modulus_factor": [0.3, 3.0]},
                "observations": [{"rho_rel": 0.8, "T_K": 320.0, "density_per_mm2": 0.05, "std_per_mm2": 0.02},
                                 {"rho_rel": 2.2, "T_K": 315.0, "blisters": False}]}

# (file in the gallery, where the run leaves it, how to read it)
FIGURES = [
    ("pv-table-fig3d.png", "pv/table-fig3d.png",
     "`blister plot TABLE.h5`: the skin's pressure against volume at fixed neck radii "
     "(dimensionless); the dots are the pressure maxima P_c, the inset how P_c falls with the neck."),
    ("pv-table-fig4.png", "pv/table-fig4.png",
     "Delamination: the neck grows once the energy release reaches G0 (a), the pressure then falls (b); "
     "the profiles at onset to scale (c). Drawn at the table's cases' g0 when it has cases."),
    ("pv-table-cases.png", "pv/table-cases.png",
     "Each case of a P-V table in SI units with its modulus, g0 and P_c; a Gent skin's lock is cut "
     "at 3 P_c and said so."),
    ("phase-fig5a.png", "phase/phase-fig5a.png",
     "`blister phase-diagram --plot`: the gel's forcing pressure (solid) against the skin's resisting "
     "pressure (dashed) at rho0; where they cross, one blister is in equilibrium (o stable, x unstable)."),
    ("phase-fig6a.png", "phase-nh/phase-fig6a.png",
     "The rho-T map coloured by the single-blister criterion gamma: blisters below each line "
     "(beta = 1 the paper's criterion, gamma = 1 one blister inflating, green the lattice's: where its "
     "first blister appears, solved across the map). With the default skin one blister inflates "
     "everywhere on the map and the figure says so in its legend; this one is the paper's neo-Hookean "
     "skin (`--material neo-hookean`), which has lines."),
    ("phase-fig6bc.png", "phase/phase-fig6bc.png",
     "The equilibrium blister volume V* against rho at the boundary temperatures (b) and against T (c)."),
    ("ensemble-rho-T.png", "run/figures/ensemble-rho-T.png",
     "`blister plot RUN`: the blister density against rho at each T, read at the end state (filled, bars "
     "16-84 % of the replicates) and at the stall (open); measurements on the same colour scale of T; "
     "the dotted line is every defect inflated."),
    ("ensemble-surface.png", "run/figures/ensemble-surface.png",
     "One replicate's surface per case, seen from above to scale: each blister a dome over its neck, "
     "coloured by height; the last panel places the simulated patch on the specimen's unrolled surface."),
    ("calibration-profiles.png", "fit/profiles.png",
     "`blister calibrate`: each fitted key's profile likelihood, the points computed and the "
     "interpolation its 68 % and 95 % intervals read; the title says whether the data bound it."),
    ("calibration-observations.png", "fit/observations.png",
     "Each observation beside the model at the fitted values: its seed mean with the replicates' "
     "16-84 %, and how many replicates blister."),
]
PAPER = [("fig2b-paper.png", "Fig. 2b: the gel's pressure against its reduced volume (eq. 1), with chi(T)."),
         ("fig7.png", "Fig. 7: two neighbouring blisters' P-V paths, strong and weak interaction."),
         ("fig8c.png", "Fig. 8c: the density during inflation, against the fraction of water injected."),
         ("fig8d.png", "Fig. 8d: the density and the mean blister volume against alpha."),
         ("fig9a.png", "Fig. 9a: the paper's model's density against rho and T, the experiments' "
                       "statements marked at n = 0, eq. 11 dashed."),
         ("fig9b.png", "Fig. 9b: the paper's model's simulated surfaces.")]


def _blister(*args, cwd):
    from blistercli.commands.main import main
    old = os.getcwd()
    os.chdir(cwd)
    try:
        code = main(["-q", *map(str, args)])
    finally:
        os.chdir(old)
    if code != 0:
        raise SystemExit(f"blister {' '.join(map(str, args))} failed ({code})")


def _small_copy(source, target):
    from PIL import Image
    with Image.open(source) as img:
        img = img.convert("RGB")
        img.thumbnail((WIDTH_PX, WIDTH_PX * 2), Image.Resampling.LANCZOS)
        # 256 colours: a line figure loses nothing a reader sees, and the file a third
        img.quantize(colors=256, method=Image.Quantize.MEDIANCUT).save(target, optimize=True)


def main():
    out = DOCS / "figures"
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        (tmp / "run.yaml").write_text(yaml.safe_dump(RUN))
        (tmp / "observations.yaml").write_text(yaml.safe_dump(OBSERVATIONS))
        _blister("pv-table", "--out", "pv/table.h5", "--rho-rel", "1.0", "--T-K", "320", cwd=tmp)
        _blister("plot", "pv/table.h5", cwd=tmp)
        _blister("phase-diagram", "--out", "phase/phase.h5", "--plot", cwd=tmp)
        _blister("phase-diagram", "--out", "phase-nh/phase.h5", "--plot", "--material", "neo-hookean", cwd=tmp)
        _blister("ensemble", "run.yaml", "--out", "run", cwd=tmp)
        _blister("calibrate", "observations.yaml", "--out", "fit", "--max-evaluations", "16", cwd=tmp)
        _blister("plot", "run", "--observations", "observations.yaml", cwd=tmp)
        _blister("paper", "--quick", "--out", "paper", cwd=tmp)
        lines = ["# Figures", "",
                 "Every kind of figure the tool draws, small, from seeded runs that `make figures` makes "
                 "(benchmarks/gallery.py); regenerated, never edited by hand. Beside each figure the "
                 "tool writes a CSV of the numbers it draws (`NAME.csv`), to redraw it in another style.",
                 "", "## Your runs", ""]
        for name, source, words in FIGURES:
            _small_copy(tmp / source, out / name)
            lines += [f"![{name}](figures/{name})", "", words, ""]
        lines += ["## The paper's figures (`blister paper --quick`)", ""]
        for name, words in PAPER:
            _small_copy(tmp / "paper" / "figures" / name, out / f"paper-{name}")
            lines += [f"![{name}](figures/paper-{name})", "", words, ""]
    (DOCS / "figures.md").write_text("\n".join(lines).rstrip() + "\n")
    print(f"wrote {DOCS / 'figures.md'} and {len(FIGURES) + len(PAPER)} images in {out}")


if __name__ == "__main__":
    sys.exit(main())
