"""Section recovery: two-parameter calibration from a far start, on synthetic data the
tool made with other seeds, at two truths (the default collapse law).

Each truth: 8 replicates at the truth (seed 99) at eight conditions, observed with a 10 %
measurement error and their own seed standard error in quadrature (at least 2 % of the
cap; calibration.synthetic); fitted with 4 replicates (seed 11) on a
6 x 6 patch from (15, 2.5), 40 search evaluations plus the profiles. A key is recovered
when its best value is within 10 % of the truth and the truth lies inside its 95 %
interval (the profile's, widened by the resampled optima's spread); a key the fit calls
constrained on one side only, when the truth lies inside its interval, which reaches the
bound. tests/workflows/test_calibrate.py asserts the first two truths.
"""
import tempfile
import time
from pathlib import Path

import numpy as np

TRUTHS = ((100.0, 0.2), (200.0, 0.4), (60.0, 0.1))
KEYS = ("skin.modulus_factor", "site.l_over_lc")
CONDITIONS = [(0.54, 310.0), (1.0, 310.0), (0.54, 320.0), (1.0, 320.0), (1.58, 320.0), (1.0, 330.0),
              (1.58, 330.0), (2.23, 330.0)]
# the model whose parameters these recover: the neo-Hookean skin (its factor and l/l_c move
# the density), read at the stall; the default skin's density hardly moves with either
NEO_HOOKEAN = {"skin": {"material": "neo-hookean", "modulus_law": "collapse"}, "read": {"at": "stall"}}


def bench_recovery(lines):
    import yaml

    from blistercli.calibration.synthetic import observed_densities
    from blistercli.config import observations
    from blistercli.store import curves
    from blistercli.workflows import calibrate as cal
    from blistercli.workflows.ensemble.runner import serial_map
    curve = curves.master_curve()
    base = {"seed": 11, "replicates": 4, "n_jobs": 1, "lattice": {"sites": 6, "spacing_m": 2e-3}, **NEO_HOOKEAN}
    rows = []
    for truth in TRUTHS:
        spec = observations.run_at(dict(base, seed=99, replicates=8, cases=[], alpha=[]), list(KEYS), truth,
                                   CONDITIONS)
        values = cal.evaluate(spec, curve, serial_map)
        obs = observed_densities(CONDITIONS, values, spec.full_density_per_mm2)
        with tempfile.TemporaryDirectory() as tmp:
            tmp = Path(tmp)
            (tmp / "base.yaml").write_text(yaml.safe_dump(base))
            (tmp / "obs.yaml").write_text(yaml.safe_dump({
                "base": "base.yaml", "observations": obs,
                "fit": {KEYS[0]: [10.0, 1000.0], KEYS[1]: [0.01, 3.0]}}))
            started = time.perf_counter()
            fit = cal.calibrate(tmp / "obs.yaml", tmp / "out", mapper=serial_map, curve=curve,
                                start=np.array([15.0, 2.5]), max_evaluations=40)
            seconds = time.perf_counter() - started
        for key, value in zip(KEYS, truth):
            iv, own = fit.intervals[key]["95"], fit.profile_intervals[key]["95"]
            a, b, open_lo, open_hi = iv.low, iv.high, iv.open_low, iv.open_high
            pa, pb = own.low, own.high
            best = fit.fit[key]
            said = fit.constrained[key]
            inside = a <= value <= b
            recovered = inside and (abs(best / value - 1) <= 0.1 if said == "yes" else said == "one side")
            rows.append(f"| {truth[0]:g}, {truth[1]:g} | `{key}` | {value:g} | {best:.4g} | {100 * (best / value - 1):+.1f} % | "
                        f"{'<' if open_lo else ''}{a:.4g} - {b:.4g}{'>' if open_hi else ''} | {pa:.4g} - {pb:.4g} | "
                        f"{said} | {'yes' if recovered else '**no**'} | "
                        f"{fit.evaluations} | {seconds:.0f} |")
    lines += ["## Recovering known parameters", "",
              "Two-parameter fits from a far start (15, 2.5) on densities the tool made at each truth "
              "with other seeds (benchmarks/bench_recovery.py; 6 x 6 patch, 4 fit replicates, 8 "
              "conditions). Recovered: inside the 95 % interval, and, for a key the fit calls "
              "constrained, within 10 %; a key constrained on one side only has no best value to "
              "compare (its interval reaches the bound). The profile-only "
              "interval (at the fit's own seeds) is shown beside the reported one, which adds the "
              "spread of the optimum over resampled replicates.", "",
              "| truth | key | true | fitted | off by | 95 % interval | 95 %, profile only | constrained | recovered | evaluations | time [s] |",
              "|---|---|---:|---:|---:|---|---|---|---|---:|---:|"] + rows + [""]
