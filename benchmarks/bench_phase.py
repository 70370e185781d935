"""Section phase: the phase-diagram grid's cost."""
import numpy as np
from harness import timed

from blistercli.config import phase
from blistercli.store import curves


def bench_phase(lines):
    from blistercli.physics import single_blister
    p = phase.resolve({}).model
    curve = curves.master_curve(p.skin.curve_inputs())
    lines += ["## Phase diagram", "", "| grid | time [s] |", "|---|---:|"]
    for n in (50, 200):
        t, _ = timed(lambda: single_blister.phase_grid(p, curve, np.linspace(0.5, 2.3, n),
                                                       np.linspace(305, 335, n)),
                     repeats=3 if n < 200 else 1)
        lines.append(f"| {n} x {n} | {t:.3f} |")
    lines.append("")
