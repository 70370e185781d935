"""`make bench`: measured run time against error, written to docs/benchmarks.md.

Every number in the report is measured by this script on the machine that
runs it; ratios are between runs made in the same invocation (median of
repeats). Sections can be chosen: ``python benchmarks/run.py master``.
"""
import platform
import statistics
import sys
import time
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
IMG = DOCS / "img"

import baselines  # noqa: E402

from blistercli import master, skin  # noqa: E402


def timed(fn, repeats=3):
    """(median seconds, last result) over ``repeats`` calls."""
    times, out = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def matched_ratios(ours, other):
    """For each (time, error) of ``other``: its time over our cheapest run at least as accurate."""
    rows = []
    for t_o, e_o, label in other:
        ok = [t for t, e, _ in ours if e <= e_o]
        if ok:
            rows.append((label, e_o, t_o, min(ok), t_o / min(ok)))
    return rows


def bench_master(lines):
    warnings.filterwarnings("ignore", category=RuntimeWarning)
    vol = np.geomspace(0.05, 8.0, 60)
    ref_grid = skin.Grid.build(72)
    exact = np.array([s.p for s in skin.continuation(vol, ref_grid, 1e-13)])

    ours = []
    for n in (8, 10, 12, 16, 24, 40):
        t, st = timed(lambda: skin.continuation(vol, skin.Grid.build(n)))
        err = np.max(np.abs(np.array([s.p for s in st]) / exact - 1))
        ours.append((t, err, f"collocation N={n}"))
    bvp = []
    for tol in (1e-3, 1e-4, 1e-6):
        t, (p, failed) = timed(lambda: baselines.bvp_curve(vol, tol), repeats=1)
        err = np.max(np.abs(p / exact - 1))
        bvp.append((t, err, f"solve_bvp tol={tol:g}" + (f" ({failed} failed)" if failed else "")))
    lams = np.array([s.pole_stretch for s in skin.continuation(vol, ref_grid, 1e-13)])
    shoot = []
    for rtol in (1e-5, 1e-7, 1e-9):
        t, (v, p) = timed(lambda: baselines.shooting_curve(lams, rtol), repeats=1)
        ex = np.array([s.p for s in skin.continuation(v, ref_grid, 1e-13)])
        shoot.append((t, np.max(np.abs(p / ex - 1)), f"solve_ivp+brentq rtol={rtol:g}"))

    t_full, curve = timed(lambda: master.build_master_curve(), repeats=3)
    from blistercli.skinmodel import Skin
    sk = Skin(1e-3, 20e-6, 8.2e5, 0.05)
    V = np.geomspace(1e-12, 1e-6, 400)
    t_case, _ = timed(lambda: (sk.loading_curve(curve, V), sk.critical(curve)), repeats=50)

    lines += ["## Skin P-V master curve", "",
              f"60 volumes in v = V/R^3 in [0.05, 8]; error = max relative error in p against "
              f"collocation with 72 nodes at tolerance 1e-13.", "",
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


def _plot_wp(name, title, series, xlabel):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    IMG.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(6, 4))
    for label, pts in series.items():
        e = [p[1] for p in pts]
        t = [p[0] for p in pts]
        ax.loglog(e, t, "o-", label=label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("run time [s]")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(IMG / name, dpi=110)
    plt.close(fig)


def machine_lines():
    import h5py
    import scipy
    return ["## Machine", "", f"- {platform.platform()}, {platform.processor() or platform.machine()}",
            f"- Python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, "
            f"h5py {h5py.__version__}", f"- cores: {__import__('os').cpu_count()}",
            f"- run: {time.strftime('%Y-%m-%d %H:%M:%S %Z')}", ""]


def bench_lattice(lines):
    from blistercli import delamination, lattice, pvtable
    curve = pvtable.load_or_build_master()
    g0 = 0.0091
    v_d = delamination.onset_volume(curve, g0)
    v_c, p_c = delamination.critical_point(curve, g0)

    def replicate(n_side, alpha, rtol, seed=0):
        r = lattice.draw_radii(np.random.default_rng(seed), n_side**2, 0.1)
        model = lattice.SiteModel(curve, v_c, p_c, v_d, r)
        K = lattice.neighbour_matrix(n_side)
        res = lattice.integrate(model, K, lattice.Feed(alpha=alpha), t_end=20.0 / alpha, rtol=rtol)
        return res, int(np.sum(res.v > model.critical_volume()))

    lines += ["## One lattice replicate (backward Euler, chord Newton, sparse LU)", "",
              "20 x 20 sites, alpha = 1, stop at 20 V_c injected per site. Error: final volumes "
              "(max relative, over sites holding more than 0.1 V_c) and inflated count against "
              "the same integrator at rtol = 1e-6.", "",
              "| rtol | time [s] | steps | factorisations | max rel. error in V | inflated | ref. inflated |",
              "|---:|---:|---:|---:|---:|---:|---:|"]
    ref, n_ref = replicate(20, 1.0, 1e-6)
    mask = ref.v > 0.1
    for rtol in (1e-2, 3e-3, 1e-3, 1e-4):
        t, (res, n) = timed(lambda: replicate(20, 1.0, rtol), repeats=3)
        err = np.max(np.abs(res.v[mask] / ref.v[mask] - 1))
        lines.append(f"| {rtol:g} | {t:.3f} | {res.steps} | {res.factorisations} | {err:.2e} | {n} | {n_ref} |")
    lines += ["", "Cost against lattice size (rtol = 1e-3, alpha = 1):", "",
              "| N | sites | time [s] |", "|---:|---:|---:|"]
    sizes, times = (10, 20, 40, 80), []
    for n_side in sizes:
        t, _ = timed(lambda: replicate(n_side, 1.0, 1e-3), repeats=1 if n_side > 40 else 3)
        times.append(t)
        lines.append(f"| {n_side} | {n_side**2} | {t:.3f} |")
    slope = np.polyfit(np.log(np.array(sizes) ** 2), np.log(times), 1)[0]
    lines += ["", f"Fitted exponent: time ~ sites^{slope:.2f} (N = 10 to 80; N = 200 not run here).", ""]


SECTIONS = {"master": bench_master, "lattice": bench_lattice}


def main(argv):
    chosen = argv or list(SECTIONS)
    lines = ["# Benchmarks", "",
             "Written by `make bench` (benchmarks/run.py); every number below was measured in "
             "that one run on the machine listed at the end.", ""]
    for name in chosen:
        print(f"benchmark: {name}", file=sys.stderr)
        SECTIONS[name](lines)
    lines += machine_lines()
    DOCS.mkdir(exist_ok=True)
    (DOCS / "benchmarks.md").write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main(sys.argv[1:])
