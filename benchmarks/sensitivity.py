"""`make sensitivity`: how n(rho) at one temperature depends on the two lattice
parameters the paper leaves loosest, written to docs/sensitivity.md.

The defect-radius spread and the gel-to-site conductance l/l_c (eq. 9) are varied
around the calibrated defaults; everything else is the default config. Every number
is measured by this script (seeded replicates through ensemble.run_replicate).
"""
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
T_K = 320.0
RHOS = (0.5, 0.75, 1.0, 1.1, 1.2, 1.3)
SPREADS = (0.05, 0.1, 0.2)
L_OVER_LC = (None, 0.79, 3.0)          # None: l / V_c^(1/3), the default
REPLICATES = 10


def densities(cfg, curve):
    """(mean, std) blister density [1/mm^2] per case of ``cfg``."""
    from blistercli import ensemble, parameters
    lat = parameters.lattice(cfg["lattice"])
    out = []
    setups = ensemble.setups_of(cfg, curve)
    for ci, setup in enumerate(setups):
        n = [ensemble.run_replicate(setup, lat, cfg["integrator"], curve,
                                    ensemble.seed_for(cfg["seed"], ci, r))["inflated"].sum()
             for r in range(cfg["replicates"])]
        out.append((np.mean(n) / lat.area_mm2, np.std(n, ddof=1) / lat.area_mm2))
    return out, setups[0].k


def main():
    from blistercli import ensemble
    from blistercli.physics import master
    curve = master.load_or_build()
    t0 = time.perf_counter()
    lines = ["# Sensitivity of n(rho) to the defect spread and to l/l_c", "",
             f"Written by `make sensitivity` (benchmarks/sensitivity.py). T = {T_K:g} K, 20 x 20 "
             f"sites, {REPLICATES} seeded replicates per cell, all other settings the calibrated "
             "defaults. Blister density n [1/mm^2] (mean, with the seed standard deviation); the "
             "lattice holds at most 4 /mm^2.", "",
             "| defect spread | l/l_c | " + " | ".join(f"rho = {r:g} rho0" for r in RHOS) + " |",
             "|---:|---:|" + "---:|" * len(RHOS)]
    for lc in L_OVER_LC:
        for spread in SPREADS:
            cfg = ensemble.resolve_config({
                "seed": 7, "replicates": REPLICATES, "lattice": {"defect_spread": spread},
                "gel": {"l_over_lc": lc}, "cases": [{"rho_rel": r, "T_K": T_K} for r in RHOS]})
            row, k = densities(cfg, curve)
            label = f"{k:.2f}" + ("" if lc is not None else " (default)")
            lines.append(f"| {spread:g} | {label} | "
                         + " | ".join(f"{m:.2f} ± {s:.2f}" for m, s in row) + " |")
            print(lines[-1], file=sys.stderr)
    lines += ["", f"Measured in {time.perf_counter() - t0:.0f} s on this machine "
              f"({time.strftime('%Y-%m-%d %H:%M:%S %Z')}).", ""]
    (ROOT / "docs" / "sensitivity.md").write_text("\n".join(lines))


if __name__ == "__main__":
    main()
