"""Section master: the master P-V curve's cost against its error, beside scipy's solve_bvp."""
import warnings
import numpy as np

import baselines
from harness import _plot_wp, matched_ratios, timed

from blistercli.physics import fixed_neck, master


def bench_master(lines):
    warnings.filterwarnings("ignore", category=RuntimeWarning)
    vol = np.geomspace(0.05, 8.0, 60)
    ref_grid = fixed_neck.Grid.build(72)
    exact = np.array([s.p for s in fixed_neck.continuation(vol, ref_grid, 1e-13)])

    ours = []
    for n in (8, 10, 12, 16, 24, 40):
        t, st = timed(lambda: fixed_neck.continuation(vol, fixed_neck.Grid.build(n)))
        err = np.max(np.abs(np.array([s.p for s in st]) / exact - 1))
        ours.append((t, err, f"collocation N={n}"))
    bvp = []
    for tol in (1e-3, 1e-4, 1e-6):
        t, (p, failed) = timed(lambda: baselines.bvp_curve(vol, tol), repeats=1)
        err = np.max(np.abs(p / exact - 1))
        bvp.append((t, err, f"solve_bvp tol={tol:g}" + (f" ({failed} failed)" if failed else "")))
    lams = np.array([s.pole_stretch for s in fixed_neck.continuation(vol, ref_grid, 1e-13)])
    shoot = []
    for rtol in (1e-5, 1e-7, 1e-9):
        t, (v, p) = timed(lambda: baselines.shooting_curve(lams, rtol), repeats=1)
        ex = np.array([s.p for s in fixed_neck.continuation(v, ref_grid, 1e-13)])
        shoot.append((t, np.max(np.abs(p / ex - 1)), f"solve_ivp+brentq rtol={rtol:g}"))

    t_full, curve = timed(lambda: master.build_master_curve(), repeats=3)
    from blistercli.physics.skin import Skin
    sk = Skin(1e-3, 20e-6, 8.2e5, 0.05)
    V = np.geomspace(1e-12, 1e-6, 400)
    t_case, _ = timed(lambda: (sk.loading_curve(curve, V), sk.critical(curve)), repeats=50)

    lines += ["## Skin P-V master curve", "",
              "60 volumes in v = V/R^3 in [0.05, 8]; error = max relative error in p against "
              "collocation with 72 nodes at tolerance 1e-13.", "",
              "| method | time [s] | max rel. error in p |", "|---|---:|---:|"]
    for t, e, label in ours + bvp + shoot:
        lines.append(f"| {label} | {t:.4f} | {e:.2e} |")
    lines += ["", "Speed-up at matched error (baseline time / time of our cheapest run that is at "
              "least as accurate):", "", "| baseline | its error | its time [s] | ours [s] | ratio |",
              "|---|---:|---:|---:|---:|"]
    for label, e, t_o, t_u, r in matched_ratios(ours, bvp + shoot):
        lines.append(f"| {label} | {e:.1e} | {t_o:.3f} | {t_u:.4f} | {r:.0f}x |")
    lines += ["", f"- Full default master curve ({curve.v.size} volumes from {curve.v[0]:g} to "
              f"{curve.v[-1]:g}, 40 nodes, maximum located by a solve): **{t_full:.3f} s** (median of 3).",
              f"- One dimensional case (400-point P(V) with delamination, and its critical point) "
              f"from the cached curve: **{t_case * 1e3:.3f} ms**.", ""]
    _plot_wp("wp-master.png", "Skin P-V curve: work-precision",
             {"collocation (blistercli)": ours, "solve_bvp + continuation": bvp,
              "solve_ivp shooting + brentq": shoot}, "max relative error in p")
    lines += ["![work-precision, master curve](img/wp-master.png)", ""]
