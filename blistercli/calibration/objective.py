"""A calibration's objective, and what "met" means: one definition for every report.

Densities enter by weighted least squares, ((n - n_obs)/sigma)^2 with sigma^2 =
std_obs^2 + (the model's seed spread)^2/R; a yes/no statement by a margin and a count:
(max(0, delta - s m)/delta)^2 + (the fraction of replicates that disagree), with m the
median over the replicates of log gamma_L (the quasi-static criterion with each
replicate's own radii: smooth in the parameters), s = +1 for "blisters", -1 for none,
and delta = MARGIN, beyond which gamma_L and the integrated lattice agree (tests); a
trend by a penalty on each step that is not at least TREND_STEP of the density with
every site inflated. The total is read as a chi^2: exactly so for densities (Gaussian,
the observation's and the seeds' spread together), by convention for a statement (a
term of 1 at the criterion's boundary) and a trend.

Observations and trends are the observations file's entries (config.observations);
densities are per replicate, per condition.
"""
import math
from dataclasses import dataclass

import numpy as np

MARGIN = 0.05             # log gamma_L beyond which the criterion and the lattice agree
TREND_STEP = 0.02         # a trend wants each step to be at least this fraction of every site inflated


# ---------------------------------------------------------------------------- trends

def trend_groups(trend, conditions):
    """[(the value held fixed, [conditions in ascending order of the one that varies])]:
    for rises_with_T each rho's temperatures, for falls_with_rho each T's crosslink
    densities. Lists the trend does not give are every value in ``conditions``."""
    rhos = sorted(trend["rho_rel"] or {r for r, _ in conditions})
    Ts = sorted(trend["T_K"] or {T for _, T in conditions})
    if trend["density"] == "rises_with_T":
        return [(r, [(r, T) for T in Ts]) for r in rhos]
    return [(T, [(r, T) for r in rhos]) for T in Ts]


def trend_pairs(trend, conditions):
    """The (lower, higher) condition pairs a trend orders by density: consecutive
    conditions of each group (higher rho first for falls_with_rho)."""
    rising = trend["density"] == "rises_with_T"
    return [(a, b) if rising else (b, a)
            for _, group in trend_groups(trend, conditions) for a, b in zip(group, group[1:])]


def step_met(trend, low, high):
    """Whether one step of a trend holds: the density rises strictly, or, for a fall with
    rho, both ends are zero (a fall may end at zero)."""
    return high > low or (trend["density"] == "falls_with_rho" and high == low == 0.0)


@dataclass(frozen=True)
class TrendCheck:
    """A trend beside the model: its statement, whether every step holds, and the model's
    densities [1/mm^2] per group ((the value held fixed, (density, ...)), ...)."""

    statement: str
    met: bool
    groups: tuple


def check_trend(trend, means):
    """:class:`TrendCheck` of ``trend`` against ``means`` ({condition: mean density})."""
    groups = tuple((fixed, tuple(means[c] for c in group if c in means))
                   for fixed, group in trend_groups(trend, list(means)))
    met = all(step_met(trend, means[low], means[high]) for low, high in trend_pairs(trend, list(means))
              if low in means and high in means)
    label = "density rises with T" if trend["density"] == "rises_with_T" else "density falls with rho"
    return TrendCheck(label, met, groups)


# ---------------------------------------------------------------------------- met

def statement_met(blisters, blistering_fraction):
    """A yes/no statement is met when every replicate agrees with it."""
    return blistering_fraction == (1.0 if blisters else 0.0)


def observation_met(o, densities):
    """Whether the model's replicates (``densities`` [1/mm^2], one per replicate) meet an
    observation: a density within two standard deviations (the observation's and the
    seed mean's, combined); a statement by :func:`statement_met`."""
    densities = np.asarray(densities, float)
    if o["density_per_mm2"] is not None:
        R = len(densities)
        sd = math.hypot(o["std_per_mm2"], densities.std(ddof=1) / math.sqrt(R) if R > 1 else 0.0)
        return bool(abs(densities.mean() - o["density_per_mm2"]) <= 2 * sd)
    return statement_met(bool(o["blisters"]), float(np.mean(densities > 0)))


MET_RULE = ("Met: a density within two standard deviations (the observation's and the seed "
            "mean's, combined); a yes/no statement in every replicate. A trend: strictly "
            "monotone (a fall may end at zero).")


# ---------------------------------------------------------------------------- the objective

def objective(values, observations, conditions, trends=(), full=1.0):
    """(total, per-observation and per-trend terms, worst yes/no margin) from the values
    per condition (densities, late densities, log gamma_L margins: one per replicate).
    ``full``: the density with every site inflated [1/mm^2], the scale of a trend's term:
    ((TREND_STEP full - step)/(TREND_STEP full))^2 for each step of a trend smaller than
    TREND_STEP full (a fall that ends at zero counts).

    The replicates are the last axis of each array; leading axes (a batch of resamples of
    them, calibration.uncertainty.resampled_optima) carry through to the total and the
    worst margin, and the terms get one more axis in front."""
    # each condition's statistics once, however many observations share it
    dens = np.stack([v[0] for v in values], axis=-2)                  # [..., condition, replicate]
    R = dens.shape[-1]
    mean = dens.mean(axis=-1)
    at = {c: i for i, c in enumerate(conditions)}
    where = np.array([at[o["rho_rel"], o["T_K"]] for o in observations], int)
    is_density = np.array([o["density_per_mm2"] is not None for o in observations], bool)
    obs_terms = np.zeros((len(observations),) + mean.shape[:-1])
    worst = np.inf
    if is_density.any():
        i = where[is_density]
        d = np.array([o["density_per_mm2"] for o in observations if o["density_per_mm2"] is not None])
        s2 = np.array([o["std_per_mm2"] for o in observations if o["density_per_mm2"] is not None]) ** 2
        sigma2 = s2 + dens.var(axis=-1, ddof=1)[..., i] / R if R > 1 else s2
        obs_terms[is_density] = np.moveaxis((mean[..., i] - d) ** 2 / sigma2, -1, 0)
    if not is_density.all():
        i = where[~is_density]
        blisters = np.array([bool(o["blisters"]) for o in observations if o["density_per_mm2"] is None])
        sign = np.where(blisters, 1.0, -1.0)
        m = np.median(np.stack([v[2] for v in values], axis=-2), axis=-1)[..., i]
        positive = np.mean(dens > 0, axis=-1)[..., i]
        agree = np.where(blisters, positive, 1.0 - positive)
        obs_terms[~is_density] = np.moveaxis((np.maximum(0.0, MARGIN - sign * m) / MARGIN) ** 2 + (1.0 - agree), -1, 0)
        worst = np.min(sign * m, axis=-1)
    trend_terms = []
    n = {c: mean[..., k] for c, k in at.items()}
    for t in trends:
        term = 0.0
        for low, high in trend_pairs(t, conditions):
            short = np.maximum(0.0, (TREND_STEP * full - (n[high] - n[low])) / (TREND_STEP * full)) ** 2
            if t["density"] == "falls_with_rho":                      # both at zero: no step wanted
                short = np.where((n[high] == 0.0) & (n[low] == 0.0), 0.0, short)
            term = term + short
        trend_terms.append(np.broadcast_to(term, mean.shape[:-1]))
    terms = np.concatenate([obs_terms, np.array(trend_terms, float).reshape((len(trend_terms),) + mean.shape[:-1])])
    # a small reward for the worst margin picks the middle of a range where every term is 0
    reward = np.where(np.isfinite(worst), 1e-3 * np.clip(worst, -5.0, 5.0), 0.0)
    total = terms.sum(axis=0) - reward
    if np.ndim(total) == 0:
        return float(total), terms, float(worst)
    return total, terms, worst
