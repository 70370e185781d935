"""Minimise an objective over a box: a space-filling start, then local refinement.

The objective of a calibration on seeded ensembles is a staircase (each replicate
blisters everywhere or not at all as a parameter crosses its threshold), so a local
method alone stalls on a step, and a coarse grid misses narrow valleys. The search
evaluates a scrambled Sobol design (seeded: the same fit every time) over the box, plus
the user's starting point, then refines from the best few distinct points by
Nelder-Mead within the bounds (Brent's method for one key), and says whether it
converged: the simplex (or bracket) shrank below ``xatol`` with the objective changing
by less than ``fatol``, or the budget ran out first.
"""
from dataclasses import dataclass, field

import numpy as np


@dataclass
class SearchResult:
    """The best point found [search coordinates], its objective, and how the search ended."""

    u: np.ndarray
    value: float
    evaluations: int
    converged: bool
    message: str
    points: list = field(default_factory=list)      # every (u, value) evaluated, in order


def sobol_design(lo, hi, n, seed=0):
    """``n`` points (rounded up to a power of two) of a scrambled Sobol sequence on the box."""
    from scipy.stats import qmc
    m = int(np.ceil(np.log2(max(n, 2))))
    unit = qmc.Sobol(d=lo.size, scramble=True, seed=seed).random_base2(m)
    return qmc.scale(unit, lo, hi) if lo.size else unit


def minimise(f, lo, hi, start=None, budget=60, design=None, refine_from=2, xatol=1e-2, fatol=1e-3, seed=0):
    """Minimise ``f(u)`` over the box [lo, hi] (arrays); ``start`` (inside the box) is
    evaluated first. ``design`` points of the Sobol start (default: about a third of the
    budget); the rest of ``budget`` refines from the ``refine_from`` best distinct points."""
    from scipy.optimize import minimize, minimize_scalar
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    points = []

    def g(u):
        u = np.clip(np.asarray(u, float), lo, hi)
        value = float(f(u))
        points.append((u.copy(), value))
        return value

    if start is not None:
        g(start)
    # about a third of the budget, 8 at least where the budget allows (a small budget,
    # a smoke test's, is kept to within a refinement's few evaluations)
    n_design = design or max(2, min(8, budget // 2), budget // 3)
    for u in sobol_design(lo, hi, n_design, seed):
        g(u)
    ranked = sorted(points, key=lambda p: p[1])
    starts = []
    for u, _ in ranked:                       # distinct: at least a tenth of the box apart
        if all(np.max(np.abs(u - s) / (hi - lo)) > 0.1 for s in starts):
            starts.append(u)
        if len(starts) == refine_from:
            break
    left = max(budget - len(points), 2 * len(starts))
    converged, messages = [], []
    for s in starts:
        per = max(left // len(starts), 2)
        if lo.size == 1:
            width = 0.1 * (hi[0] - lo[0])
            a, b = max(lo[0], s[0] - width), min(hi[0], s[0] + width)
            res = minimize_scalar(lambda x: g([x]), bounds=(a, b), method="bounded",
                                  options={"xatol": xatol, "maxiter": per})
            converged.append(bool(res.success))
            messages.append(str(res.message))
        else:
            step = 0.1 * (hi - lo)
            simplex = np.vstack([s] + [np.clip(s + np.eye(lo.size)[j] * step[j], lo, hi) if s[j] + step[j] <= hi[j]
                                       else s - np.eye(lo.size)[j] * step[j] for j in range(lo.size)])
            res = minimize(g, s, method="Nelder-Mead", bounds=list(zip(lo, hi)),
                           options={"maxfev": per, "xatol": xatol, "fatol": fatol, "initial_simplex": simplex})
            converged.append(bool(res.success))
            messages.append(str(res.message))
    best_u, best = min(points, key=lambda p: p[1])
    ok = bool(converged) and converged[0]
    if ok:
        message = (f"converged: the local search shrank below {xatol:g} (log units) with the objective "
                   f"changing by less than {fatol:g}")
    else:
        over = (f"; it made {len(points)}: the design takes at least 2 and each refinement "
                "its first steps" if len(points) > budget else "")
        message = (f"stopped at the budget of {budget} evaluations before converging "
                   f"({messages[0].rstrip('.') if messages else ''}{over})")
    return SearchResult(best_u, best, len(points), ok, message, points)
