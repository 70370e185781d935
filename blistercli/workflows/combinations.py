"""Every skin material x modulus law x chi model with E bounded to a polymer skin's range
(physics/ranges.py), and the shipped default: the experiments' statements met, whether
the count settles, the magnitudes, the boundary's shape. ``blister paper`` puts the table
in paper-comparison.md; rendering is :func:`table_lines`'s, apart from the computing."""
import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from blistercli.calibration.quasistatic import margins
from blistercli.config import ensemble as config
from blistercli.config import sections
from blistercli.config.observations import statements
from blistercli.constants import RHO0
from blistercli.physics import criteria, ranges
from blistercli.store import curves
from blistercli.workflows.ensemble.runner import run_ensemble

GRID = {"rho_rel": [0.54, 1.0, 1.58, 2.23], "T_K": [310.0, 320.0, 330.0]}
BOUNDARY_T_K = np.array([306.0, 310.0, 315.0, 320.0, 325.0, 330.0])
SEED = 4242
REPLICATES = 4
# the paper's own l/l_c (Sec. 4): the scan fits the modulus factor alone
PAPER_L_OVER_LC = 0.79


@dataclass(frozen=True)
class Combination:
    """One skin's answer at the twelve conditions."""

    material: str
    modulus_law: str
    chi_model: str
    modulus_factor: float         # the one used
    factor_top: float             # the largest that keeps E <= the range's top at every condition
    chosen: str                   # "default" (the shipped one) or "best in range"
    met_criterion: int            # statements met by the lattice criterion
    met_ensembles: int            # ... by the ensembles (a condition blisters when most replicates do)
    E_Pa: tuple                   # (least, largest) over the conditions
    P_c_Pa: tuple
    gel_pressure_Pa: tuple
    settled_fraction: float       # the worst condition's
    largest_pole_stretch: float
    stretch_limit: float
    dome_coverage: float          # the largest
    rises_with_T: bool            # at 0.54-1.58 rho0
    falls_with_rho: bool
    density_per_mm2: tuple        # (least, largest)
    boundary_rho_rel: tuple       # the lattice criterion's rho_c/rho0 at BOUNDARY_T_K (nan: none)


def factor_top(spec, obs):
    """The largest modulus factor that keeps E within the physical range at every condition."""
    rho = np.array([o[0] for o in obs]) * RHO0
    T = np.array([o[1] for o in obs])
    return ranges.SKIN_MODULUS.high * spec.model.skin.modulus_factor / float(np.max(spec.model.skin.modulus(rho, T)))


def best_factor(spec, curve, obs, factors=41):
    """The modulus factor (a log grid up to :func:`factor_top`) meeting the most statements
    by the lattice criterion, then with the largest worst margin: (factor, statements met,
    the grid's top)."""
    top = factor_top(spec, obs)
    best = None
    for m in np.geomspace(top * 1e-4, top, factors):
        mg = margins(spec.model.with_values({"skin.modulus_factor": float(m)}), curve, spec.lattice, obs)
        key = (int(np.sum(mg > 0)), float(np.min(mg)))
        if best is None or key > best[0]:
            best = (key, float(m))
    return best[1], best[0][0], top


def _evaluate(raw, chi, chosen, top, folder, obs, n_jobs):
    spec = config.resolve(raw)
    curve = curves.master_curve(spec.model.skin.curve_inputs())
    met = int(np.sum(margins(spec.model, curve, spec.lattice, obs) > 0))
    rows = run_ensemble(spec, folder, n_jobs=n_jobs, force=True, curve=curve)
    by = {(r["rho_rel"], r["T_K"]): r for r in rows}
    n = np.array([[by[r, t]["density_mean_per_mm2"] for t in GRID["T_K"]] for r in GRID["rho_rel"]])
    rho_c = criteria.boundary(spec.model, curve, BOUNDARY_T_K, criterion="lattice", lattice=spec.lattice) / RHO0
    skin = spec.model.skin

    def span(key):
        return (min(r[key] for r in rows), max(r[key] for r in rows))
    return Combination(skin.material, skin.modulus_law, chi, skin.modulus_factor, top, chosen,
                       met, sum((by[o[0], o[1]]["blistering_fraction"] > 0.5) == o[2] for o in obs),
                       span("E_Pa"), span("P_c_Pa"), span("gel_pressure_Pa"),
                       min(r["settled_fraction"] for r in rows), max(r["largest_pole_stretch"] for r in rows),
                       rows[0]["stretch_limit"], max(r["dome_coverage"] for r in rows),
                       bool(np.all(np.diff(n[:3], axis=1) > 0)), bool(np.all(np.diff(n[:3], axis=0) < 0)),
                       (float(n.min()), float(n.max())), tuple(float(x) for x in rho_c))


def scan(folder, n_jobs=None, sites=20, replicates=REPLICATES, factors=41):
    """The shipped default, then every material x law x chi at its best factor in range (of
    ``factors`` on a log grid); the ensembles (``sites`` x ``sites``, ``replicates`` seeds)
    run into ``folder``/<combination>. Returns [Combination]."""
    obs = statements()
    folder = Path(folder)
    base = {"seed": SEED, "replicates": replicates, "grid": GRID, "alpha": [], "read": {"at": "end"},
            "lattice": {"sites": sites}}
    top = factor_top(config.resolve(dict(base, name="default")), obs)
    out = [_evaluate(dict(base, name="default"), sections.GEL["chi_model"].default, "default", top,
                     folder / "default", obs, n_jobs)]
    for material, law, chi in itertools.product(("neo-hookean", "gent"), ("constant", "collapse"),
                                                ("paper", "cai-suo")):
        skin = {"material": material, "modulus_law": law, "modulus_factor": 1.0}
        raw = dict(base, name=f"{material}-{law}-{chi}", gel={"chi_model": chi}, skin=skin,
                   site={"l_over_lc": PAPER_L_OVER_LC})
        spec = config.resolve(raw)
        m, _, top = best_factor(spec, curves.master_curve(spec.model.skin.curve_inputs()), obs, factors)
        skin["modulus_factor"] = m
        out.append(_evaluate(raw, chi, "best in range", top, folder / raw["name"], obs, n_jobs))
    return out


def boundary_shape(rho_c, T=BOUNDARY_T_K):
    """In words: how the lattice boundary rho_c(T) runs over ``T``."""
    rho_c = np.asarray(rho_c, float)
    if not np.any(np.isfinite(rho_c)):
        return "none: blisters at every rho"
    if not np.all(np.isfinite(rho_c)):
        return "crosses only at " + ", ".join(f"{t:g}" for t, r in zip(T, rho_c) if np.isfinite(r)) + " K"
    d = np.diff(rho_c)
    if np.all(d > 0):
        return "rises with T"
    if np.all(d < 0):
        return "falls with T"
    i = int(np.argmin(rho_c))
    return f"U-shaped, least {rho_c[i]:.2f} rho0 at {T[i]:g} K" if 0 < i < len(T) - 1 else "not monotone"


def table_lines(rows, sites=20, replicates=REPLICATES):
    """The combinations as a markdown section of paper-comparison.md."""
    n_stat = len(statements())
    top_E = ranges.SKIN_MODULUS.high
    lines = ["## A physical skin: every combination within bounds, and the default", "",
             f"Each skin material x modulus law x chi model, its modulus factor chosen on a log grid up to "
             f"E = {top_E:g} Pa at every condition (the top of a polymer skin's range, docs/glossary.md) to "
             f"meet the most of the {n_stat} statements by the lattice criterion, l/l_c = {PAPER_L_OVER_LC:g} "
             f"(the paper's, Sec. 4); and the shipped default (`default`: Gent at J_m = 97.2, the paper's "
             f"E = 3 rho R T and l/l_c, nothing fitted). Each ran as a {sites} x {sites} ensemble at the {n_stat} "
             f"conditions, {replicates} replicates (seed {SEED}), read at the settled end state: statements met by "
             "the ensembles (a condition blisters when most replicates do), the settled fraction (worst "
             "condition), the largest pole stretch against the network's limit, the largest dome coverage, "
             "whether n rises with T and falls with rho at 0.54-1.58 rho0, and the lattice boundary "
             f"over {BOUNDARY_T_K[0]:g}-{BOUNDARY_T_K[-1]:g} K.", "",
             "| skin | factor (top in range) | met, criterion | met, ensembles | E [MPa] | P_c [MPa] | "
             "settled | largest pole stretch (limit) | coverage | rises with T | falls with rho | "
             "n [1/mm^2] | boundary |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        name = "default: " if r.chosen == "default" else ""
        lines.append(
            f"| {name}{r.material}, {r.modulus_law}, {r.chi_model} chi | {r.modulus_factor:.3g} ({r.factor_top:.3g}) | "
            f"{r.met_criterion} of {n_stat} | {r.met_ensembles} of {n_stat} | {r.E_Pa[0] / 1e6:.2g}-{r.E_Pa[1] / 1e6:.2g} | "
            f"{r.P_c_Pa[0] / 1e6:.2g}-{r.P_c_Pa[1] / 1e6:.2g} | {r.settled_fraction:.2f} | "
            f"{r.largest_pole_stretch:.3g} ({r.stretch_limit:.3g}) | {r.dome_coverage:.2f} | "
            f"{'yes' if r.rises_with_T else 'no'} | {'yes' if r.falls_with_rho else 'no'} | "
            f"{r.density_per_mm2[0]:.3f}-{r.density_per_mm2[1]:.3f} | {boundary_shape(r.boundary_rho_rel)} |")
    best = max(r.met_ensembles for r in rows)
    physical = [r for r in rows if r.largest_pole_stretch < r.stretch_limit and r.settled_fraction == 1.0]
    pc = max(r.P_c_Pa[1] for r in rows)
    drive = (min(r.gel_pressure_Pa[0] for r in rows), max(r.gel_pressure_Pa[1] for r in rows))
    verdict = ("No combination within the physical range meets all the statements" if best < n_stat
               else "A combination within the physical range meets every statement")
    lines += ["", f"{verdict}: the most any meets is {best} of {n_stat}; "
              f"{len(physical)} of {len(rows)} also keep every stretch below the limit and settle. "
              f"The largest critical pressure any of them reaches is {pc / 1e6:.2g} MPa, while the gel's drive "
              f"(eq. 1 at the swollen state) is {drive[0] / 1e6:.2g}-{drive[1] / 1e6:.2g} MPa: within bounds, "
              "every skin blisters at the twelve conditions, 2.23 rho0 included."]
    return lines
