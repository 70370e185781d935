"""Section coverage: do the calibration's prediction intervals cover held-out data at
their nominal rate?

Synthetic truth: skin.modulus_factor = 100, site.l_over_lc = 0.2 (the default collapse
law) on a 6 x 6 lattice, where the held-out conditions sit below the cap (at the cap or at
zero every interval is a point, and coverage says nothing).
Each draw makes its own data (8 replicates at the truth, its own seeds; observed with their
seed standard error and a 10 % error, calibration.synthetic) at six fitted and two
held-out conditions, fits the six from a far start (its own fit seeds), draws 40
parameter sets from the fit's intervals and correlation (calibration.uncertainty.draw_sets),
and predicts each held-out
condition's 8-replicate mean under each set (own seeds): the 95 % prediction interval is
the 2.5-97.5 % range of those 40 means, parameter and seed uncertainty together. The
held-out observation is covered when it falls inside.
"""
import time
from pathlib import Path

import numpy as np

from blistercli.store import curves

TRUTH = (100.0, 0.2)
KEYS = ("skin.modulus_factor", "site.l_over_lc")
FIT = [(0.54, 310.0), (1.0, 310.0), (0.54, 320.0), (1.58, 320.0), (1.0, 330.0), (2.23, 330.0)]
HELD_OUT = [(1.0, 320.0), (1.58, 330.0)]
SETS, REPLICATES = 40, 8
LEVELS = {"68": (16.0, 84.0), "95": (2.5, 97.5)}     # nominal level: its quantiles [%]
# the model whose parameters these recover: the neo-Hookean skin (its factor and l/l_c move
# the density), read at the stall; the default skin's density hardly moves with either
NEO_HOOKEAN = {"skin": {"material": "neo-hookean", "modulus_law": "collapse"}, "read": {"at": "stall"}}


def _means(spec, curve, mapper):
    """The replicates' mean density at each condition (case) of ``spec``."""
    from blistercli.workflows import calibrate as cal
    return [float(v[0].mean()) for v in cal.evaluate(spec, curve, mapper)]


def bench_coverage(lines, draws=20):
    import tempfile

    import yaml

    from blistercli.calibration.synthetic import observed_densities
    from blistercli.calibration.uncertainty import draw_sets
    from blistercli.config import observations as obs
    from blistercli.workflows import calibrate as cal
    from blistercli.workflows.ensemble.runner import serial_map
    curve = curves.master_curve()
    lattice = {"sites": 6, "spacing_m": 2e-3}
    covered, widths, started = {k: [] for k in LEVELS}, {k: [] for k in LEVELS}, time.perf_counter()
    for d in range(draws):
        def at(x, seed, conditions):
            base = {"seed": seed, "replicates": REPLICATES, "n_jobs": 1, "lattice": lattice,
                    "cases": [], "alpha": [], **NEO_HOOKEAN}
            return obs.run_at(base, list(KEYS), x, conditions)
        truth = at(TRUTH, 500 + d, FIT + HELD_OUT)
        values = cal.evaluate(truth, curve, serial_map)
        data = {c: float(v[0].mean()) for c, v in zip(FIT + HELD_OUT, values)}
        full = truth.full_density_per_mm2
        with tempfile.TemporaryDirectory() as tmp:
            tmp = Path(tmp)
            (tmp / "base.yaml").write_text(yaml.safe_dump({"seed": 11 + 100 * d, "replicates": 4, "n_jobs": 1,
                                                           "lattice": lattice}))
            (tmp / "obs.yaml").write_text(yaml.safe_dump({
                "base": "base.yaml", "fit": {KEYS[0]: [10.0, 1000.0], KEYS[1]: [0.01, 3.0]},
                "observations": observed_densities(FIT, values[:len(FIT)], truth.full_density_per_mm2)}))
            fit = cal.calibrate(tmp / "obs.yaml", tmp / "out", mapper=serial_map, curve=curve,
                                start=np.array([15.0, 2.5]), max_evaluations=40)
        lo, hi = np.log([10.0, 0.01]), np.log([1000.0, 3.0])
        best = np.log([fit.fit[k] for k in KEYS])
        sets = np.exp(draw_sets(best, [fit.profiles[k] for k in KEYS], fit.correlation, lo, hi, SETS, seed=d))
        predicted = np.array([_means(at(x, 9000 + 50 * d + k, HELD_OUT), curve, serial_map)
                              for k, x in enumerate(sets)])          # [set, held-out condition]
        for j, cond in enumerate(HELD_OUT):
            for level, (a, b) in LEVELS.items():
                lo, hi = np.quantile(predicted[:, j], [a / 100, b / 100])
                covered[level].append(lo <= data[cond] <= hi)
                widths[level].append(hi - lo)
    seconds = time.perf_counter() - started
    lines += ["## Coverage of the prediction intervals", "",
              f"{draws} draws of synthetic data at skin.modulus_factor = {TRUTH[0]:g}, site.l_over_lc = "
              f"{TRUTH[1]:g} (6 x 6 sites, {REPLICATES} replicates per observation, each draw its own data "
              f"and fit seeds); fitted on {len(FIT)} conditions from a far start, predicted at "
              f"{len(HELD_OUT)} held-out ones from {SETS} parameter sets drawn from the fit, each "
              "predicting an 8-replicate mean with its own seeds (benchmarks/bench_coverage.py). "
              "Both levels come from the same predictions; the cap (every defect inflated) is "
              f"{full:.3g} /mm^2.", "",
              "| nominal | held-out cases | covered | coverage | mean width [1/mm^2] | time [s] |",
              "|---:|---:|---:|---:|---:|---:|"]
    for level, (a, b) in LEVELS.items():
        n, rate = len(covered[level]), float(np.mean(covered[level]))
        nominal = (b - a) / 100
        se = float(np.sqrt(nominal * (1 - nominal) / n))        # the binomial spread at the nominal rate
        lines.append(f"| {level} % | {n} | {int(np.sum(covered[level]))} | {rate:.2f} (nominal +- {se:.2f}) | "
                     f"{np.mean(widths[level]):.4f} | {seconds:.0f} |")
    lines += [""]

