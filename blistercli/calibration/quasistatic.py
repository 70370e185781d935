"""The quasi-static evaluator: the criteria against yes/no statements, margins and a fast fit.

The signed log-margin of a criterion (gamma_L of the lattice's largest defect, or
the single blister's gamma) is > 0 where the model agrees with a statement
"blisters appear / do not appear at (rho, T)", a (rho_rel, T_K, blisters) tuple
(config.observations.statements reads them from a file). :func:`best_compromise` maximises
the worst margin over named parameters (dotted config keys): fast and smooth, it
says whether *any* parameter value meets a set of statements and by how much the
best one misses. ``blister calibrate`` (workflows/calibrate.py) fits on the lattice
ensembles themselves, with the same search (:mod:`.search`).
"""
import logging

import numpy as np

from blistercli.calibration.search import minimise
from blistercli.constants import RHO0
from blistercli.physics import lattice_criterion, single_blister

log = logging.getLogger("blistercli")

CRITERIA = ("lattice", "gamma")


def margins(model, curve, lattice, observations, criterion="lattice"):
    """Signed log-margins, > 0 where the model agrees with an observation.

    ``criterion``: "lattice" (gamma_L of the largest defect of ``lattice``, at the
    quantiles of lattice_criterion) or "gamma" (one blister of radius R0 fed by V_g).
    """
    rho = np.array([o[0] for o in observations]) * RHO0
    T = np.array([o[1] for o in observations])
    want = np.array([o[2] for o in observations])
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        if criterion == "lattice":
            b = np.array([lattice_criterion.lattice_inflation_ratio(
                model, curve, r, t, lattice_criterion.representative_radii(
                    lattice_criterion.QUANTILE_INFLATES if w else lattice_criterion.QUANTILE_NONE,
                    lattice.n_sites, lattice.defect_spread))[()]
                for r, t, w in zip(rho, T, want)])
        else:
            b = single_blister.inflation_ratio(model, curve, rho, T)
        lb = np.clip(np.log(np.where(b > 0, b, 1e-300)), -5.0, 5.0)   # beyond e^5 is just "sure"
    return np.where(want, lb, -lb)


def best_compromise(model, curve, lattice, observations, bounds, criterion="lattice", budget=None):
    """Fit the parameters of ``bounds`` ({dotted key: (low, high)}, log-scale) to maximise
    the worst margin.

    The objective is -min(margins), minimised by :func:`.search.minimise` (the search
    ``blister calibrate`` uses: a seeded Sobol design, then local refinement) to a
    tolerance far below the margins' meaning. Returns the new model, the margins (all
    > 0: every observation is met) and the search's result (convergence, evaluations).
    """
    fit = tuple(bounds)
    lo = np.log([bounds[k][0] for k in fit])
    hi = np.log([bounds[k][1] for k in fit])

    def make(u):
        return model.with_values({k: float(np.exp(v)) for k, v in zip(fit, u)})

    def cost(u):
        m = margins(make(u), curve, lattice, observations, criterion)
        return -np.min(m) if np.all(np.isfinite(m)) else 1e3

    start = np.clip(np.log([model.value(k) for k in fit]), lo, hi)      # the model's own values, first
    found = minimise(cost, lo, hi, start=start, budget=budget or 400 * len(fit), design=16 * len(fit),
                     xatol=1e-5, fatol=1e-7)
    if not found.converged:
        log.warning("best_compromise: %s", found.message)
    out = make(found.u)
    return out, margins(out, curve, lattice, observations, criterion), found
