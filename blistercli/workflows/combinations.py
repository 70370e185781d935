"""Every skin material x modulus law x chi model with E bounded to a polymer skin's range
(physics/ranges.py), and the shipped default: the experiments' statements met, whether
the count settles, the magnitudes, the boundary's shape. ``blister paper`` puts the table
in paper-comparison.md, rendered by reports.paper.skins_section from the :class:`SkinScan`."""
import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from blistercli.calibration.objective import statement_met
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


@dataclass(frozen=True, kw_only=True)
class Combination:
    """One skin's answer at the twelve conditions."""

    material: str
    modulus_law: str
    chi_model: str
    modulus_factor: float         # the one used
    factor_top: float             # the largest that keeps E <= the range's top at every condition
    chosen: str                   # "default" (the shipped one) or "best in range"
    met_criterion: int            # statements met by the lattice criterion
    met_ensembles: int            # ... by the ensembles (calibration.objective.statement_met)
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
    return Combination(
        material=skin.material, modulus_law=skin.modulus_law, chi_model=chi, modulus_factor=skin.modulus_factor,
        factor_top=top, chosen=chosen, met_criterion=met,
        met_ensembles=sum(statement_met(o[2], by[o[0], o[1]]["blistering_fraction"]) for o in obs),
        E_Pa=span("E_Pa"), P_c_Pa=span("P_c_Pa"), gel_pressure_Pa=span("gel_pressure_Pa"),
        settled_fraction=min(r["settled_fraction"] for r in rows),
        largest_pole_stretch=max(r["largest_pole_stretch"] for r in rows), stretch_limit=rows[0]["stretch_limit"],
        dome_coverage=max(r["dome_coverage"] for r in rows), rises_with_T=bool(np.all(np.diff(n[:3], axis=1) > 0)),
        falls_with_rho=bool(np.all(np.diff(n[:3], axis=0) < 0)), density_per_mm2=(float(n.min()), float(n.max())),
        boundary_rho_rel=tuple(float(x) for x in rho_c))


@dataclass(frozen=True, kw_only=True)
class SkinScan:
    """:func:`scan`'s answer: each combination, and how the scan ran (reports.paper renders it)."""

    rows: tuple                   # Combination, the default first
    sites: int
    replicates: int
    seed: int
    n_statements: int
    l_over_lc: float              # the paper's, for every combination but the default
    boundary_T_K: tuple


def scan(folder, n_jobs=None, sites=20, replicates=REPLICATES, factors=41):
    """The shipped default, then every material x law x chi at its best factor in range (of
    ``factors`` on a log grid); the ensembles (``sites`` x ``sites``, ``replicates`` seeds)
    run into ``folder``/<combination>. Returns the :class:`SkinScan`."""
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
    return SkinScan(rows=tuple(out), sites=sites, replicates=replicates, seed=SEED, n_statements=len(obs),
                    l_over_lc=PAPER_L_OVER_LC, boundary_T_K=tuple(float(t) for t in BOUNDARY_T_K))
