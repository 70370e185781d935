"""`make sensitivity`: how n(rho) at one temperature depends on the two lattice
parameters the paper leaves loosest, written to docs/sensitivity.md.

The defect-radius spread and the gel-to-site conductance l/l_c (eq. 9) are varied
around the defaults; everything else is the default config. Every number is measured
by this script (seeded replicates through ensemble.run_replicate), at the default read
point and when the gel stalled.
"""
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
T_K = 320.0
RHOS = (0.5, 1.0, 1.5, 1.8, 2.0, 2.2)
SPREADS = (0.05, 0.1, 0.2)
L_FACTORS = (0.2, 0.5, 1.0, 2.0)         # l/l_c as multiples of the default's
REPLICATES = 10


def densities(spec, curve):
    """(mean, std, mean when the gel stalled) blister density [1/mm^2] per case of ``spec``."""
    from blistercli.workflows import ensemble
    lat = spec.lattice
    out = []
    for ci, setup in enumerate(ensemble.case_setups(spec, curve)):
        parts = [ensemble.run_replicate(setup, lat, spec.integrator, spec.read, curve,
                                        ensemble.seed_for(spec.seed, ci, r))
                 for r in range(spec.replicates)]
        n = np.array([p.inflated.sum() for p in parts]) / lat.area_mm2
        stall = np.array([p.stall_count for p in parts]) / lat.area_mm2
        out.append((n.mean(), n.std(ddof=1), stall.mean()))
    return out


def main():
    from blistercli.config import ensemble as config
    from blistercli.config import sections
    from blistercli.store import curves
    t0 = time.perf_counter()
    base = config.resolve({"alpha": [1.0]})
    curve = curves.master_curve(base.model.skin.curve_inputs())
    full = base.full_density_per_mm2
    default_lc = sections.calibration_of({})["l_over_lc"]
    lines = ["# Sensitivity of n(rho) to the defect spread and to l/l_c", "",
             f"Written by `make sensitivity` (benchmarks/sensitivity.py). T = {T_K:g} K, the default "
             f"lattice ({base.lattice.sites} x {base.lattice.sites} patch at l = "
             f"{base.lattice.spacing_m * 1e3:.3g} mm), {REPLICATES} seeded replicates per cell, every other "
             f"setting the default ({base.model.skin.describe()}). Blister density n [1/mm^2] at the "
             f"default read point ({base.read.at}; mean, with the seed standard deviation) and, in "
             f"brackets, when the gel stalled; every site inflated is {full:.3f} /mm^2. The default is "
             f"l/l_c = {default_lc:g}, spread {base.lattice.defect_spread:g}.", "",
             "| defect spread | l/l_c | " + " | ".join(f"rho = {r:g} rho0" for r in RHOS) + " |",
             "|---:|---:|" + "---:|" * len(RHOS)]
    for lc in (round(f * default_lc, 4) for f in L_FACTORS):
        for spread in SPREADS:
            cfg = config.resolve({
                "seed": 7, "replicates": REPLICATES, "lattice": {"defect_spread": spread},
                "site": {"l_over_lc": lc}, "cases": [{"rho_rel": r, "T_K": T_K} for r in RHOS]})
            row = densities(cfg, curve)
            lines.append(f"| {spread:g} | {lc:g} | "
                         + " | ".join(f"{m:.3f} ± {s:.3f} ({stall:.3f})" for m, s, stall in row) + " |")
            print(lines[-1], file=sys.stderr)
    lines += ["", f"Measured in {time.perf_counter() - t0:.0f} s on this machine "
              f"({time.strftime('%Y-%m-%d %H:%M:%S %Z')}).", ""]
    (ROOT / "docs" / "sensitivity.md").write_text("\n".join(lines))


if __name__ == "__main__":
    main()
