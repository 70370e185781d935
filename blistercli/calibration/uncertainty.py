"""How sure a fit is: profile likelihoods, intervals and correlations.

The objective is a chi^2 (-2 log L up to a constant). The profile of key j is the
objective minimised over the other keys at each value of key j; its 68 % and 95 %
intervals are where it stays within 1 and 3.84 of its minimum (Wilks, one degree of
freedom). A profile that stays within the level up to a bound leaves the key not
constrained on that side; one that stays within it over the whole range, unconstrained
(reported as such, with the equally good range, never as a point value).
Correlations come from the evaluated points weighted by exp(-(chi^2 - min)/2), a
likelihood-weighted sample of the ridge the profiles walk along. Parameter sets for
predictions are drawn from the intervals and the correlation (:func:`draw_sets`).
"""
from dataclasses import dataclass

import numpy as np

LEVELS = {"68": 1.0, "95": 3.84}
# a point this much better (chi^2) than the search's, met on a profile, restarts the profiles
REPROFILE_GAIN = 0.5


@dataclass(frozen=True)
class Interval:
    """Where a key's profile stays within a level of its minimum: [low, high], each end
    open where it reached the bound before the level (the data do not bound that side)."""

    low: float
    high: float
    open_low: bool = False
    open_high: bool = False

    @property
    def constrained(self):
        """"yes", "one side" or "no": whether the data bound the key at this level."""
        return "no" if self.open_low and self.open_high else "one side" if self.open_low or self.open_high else "yes"

    def mapped(self, to_value):
        """The same interval with its ends through ``to_value`` (search coordinates to config units)."""
        return Interval(float(to_value(self.low)), float(to_value(self.high)), self.open_low, self.open_high)


@dataclass
class Profile:
    """One key's profile: grid [search coordinates], the profile values, the other keys'
    conditional best at each grid value, and the :class:`Interval` per level."""

    grid: np.ndarray
    values: np.ndarray
    others: np.ndarray
    intervals: dict

    def constrained(self, level="95"):
        """"yes", "one side" or "no": whether the data bound the key at ``level``."""
        return self.intervals[level].constrained


# the profile walks out from the optimum by these multiples of its first step, each side
OFFSETS = (1, 2, 3, 5, 8, 13, 21, 34)
STOP = LEVELS["95"] + 2.0          # past this (twice running) the walk on that side ends
BISECTIONS = 2                     # of a 95 % crossing bracketed by more than one step


def profile(f, best_u, lo, hi, j, step=0.01, inner_budget=4):
    """The profile of key ``j`` of ``f`` on [lo[j], hi[j]]: from the optimum outward, both
    ways, at OFFSETS x ``step`` x the range (fine near the optimum, coarse far out). Each
    point minimises over the other key from where the ridge is heading (the last two
    conditional optima, extrapolated) with ``inner_budget`` evaluations: the guess, a step
    either side and their parabola's vertex (Nelder-Mead for more than one other key). A
    side ends at the bound, or when the profile has been above the 95 % level by more
    than 2 twice running; a 95 % crossing bracketed by more than one step is then
    bisected BISECTIONS times, so that the interval's ends are not those of the walk's
    coarse grid."""
    from scipy.optimize import minimize
    best_u = np.asarray(best_u, float)
    rest = [k for k in range(best_u.size) if k != j]
    span = hi - lo

    def at(x, v):
        u = best_u.copy()
        u[j] = x
        u[rest] = np.clip(v, lo[rest], hi[rest])
        return float(f(u))

    def conditional(x, guess, spread=0.0):
        guess = np.clip(np.asarray(guess, float), lo[rest], hi[rest])
        here = at(x, guess)
        if not rest:
            return here, guess
        if len(rest) > 1:
            res = minimize(lambda v: at(x, v), guess, method="Nelder-Mead", bounds=list(zip(lo[rest], hi[rest])),
                           options={"maxfev": inner_budget * len(rest), "xatol": step, "fatol": 1e-3})
            return (float(res.fun), np.asarray(res.x)) if res.fun < here else (here, guess)
        # one other key: the guess and a step either side, then the vertex of their parabola
        # (exact where chi^2 is quadratic), or, where they are not convex (a staircase's
        # flat or step), two steps onward from the better side
        k, g = rest[0], guess[0]
        d = max(2 * step * span[k], abs(spread))
        tried = {g: here}
        ends = [float(np.clip(g + s * d, lo[k], hi[k])) for s in (-1.0, 1.0)]
        for w in ends:
            if w not in tried:
                tried[w] = at(x, [w])
        e_lo, e_hi = tried[ends[0]], tried[ends[1]]
        curvature = e_lo - 2 * here + e_hi
        w = g - d * (e_hi - e_lo) / (2 * curvature) if curvature > 0 else g + (2 * d if e_hi < e_lo else -2 * d)
        w = float(np.clip(w, max(lo[k], g - 8 * d), min(hi[k], g + 8 * d)))
        if w not in tried and inner_budget > 3:
            tried[w] = at(x, [w])
        v = min(tried, key=tried.get)
        return tried[v], np.array([v])

    centre = at(best_u[j], best_u[rest])
    points = {best_u[j]: (centre, best_u[rest].copy())}
    level = centre + LEVELS["95"]
    for sign in (-1.0, 1.0):
        trail = [(best_u[j], best_u[rest].copy())]
        above = 0
        end = lo[j] if sign < 0 else hi[j]
        for k in OFFSETS + (np.inf,):                # the last step goes to the bound
            x = float(np.clip(best_u[j] + sign * k * step * span[j], lo[j], hi[j])) if np.isfinite(k) else end
            if len(trail) > 1:                       # where the ridge is heading
                (x0, v0), (x1, v1) = trail[-2], trail[-1]
                guess = v1 + (v1 - v0) * (x - x1) / (x1 - x0) if x1 != x0 else v1
            else:
                guess = trail[-1][1]
            value, v = conditional(x, guess, float(np.max(np.abs(guess - trail[-1][1]))) if rest else 0.0)
            points[x] = (value, v.copy())
            trail.append((x, v.copy()))
            above = above + 1 if value > centre + STOP else 0
            if above == 2 or x in (lo[j], hi[j]):
                break
        # bisect the first bracket of the 95 % level on this side
        side = sorted((x for x in points if sign * (x - best_u[j]) >= 0), key=lambda x: sign * (x - best_u[j]))
        for a, b in zip(side, side[1:]):
            if points[a][0] <= level < points[b][0]:
                for _ in range(BISECTIONS):
                    if abs(b - a) <= 1.01 * step * span[j]:
                        break
                    m = 0.5 * (a + b)
                    value, v = conditional(m, 0.5 * (points[a][1] + points[b][1]))
                    points[m] = (value, v.copy())
                    a, b = (m, b) if value <= level else (a, m)
                break
    grid = np.array(sorted(points))
    values = np.array([points[x][0] for x in grid])
    others = np.array([points[x][1] for x in grid])
    return Profile(grid, values, others, {name: interval(grid, values, level) for name, level in LEVELS.items()})


def most_evaluations(n_keys, inner_budget=4):
    """The most evaluations :func:`profile` makes for one of ``n_keys`` keys: the centre,
    and on each side the walk (OFFSETS and the bound) and the bisections, each point
    minimising over the other keys (for more than one: the guess, then Nelder-Mead's
    budget, which it may pass by a simplex's size)."""
    if n_keys <= 2:
        per_point = 1 if n_keys == 1 else inner_budget
    else:
        per_point = 1 + (inner_budget + 1) * (n_keys - 1)
    return 1 + 2 * (len(OFFSETS) + 1 + BISECTIONS) * per_point


def interval(grid, values, level):
    """The :class:`Interval` where ``values`` stay within ``level`` of their minimum;
    open: no crossing before the grid's end. A crossing is interpolated linearly in
    sqrt(values - minimum), which is linear in the key where chi^2 is quadratic (so
    exact for a Gaussian likelihood, and monotone between any two points)."""
    i = int(np.argmin(values))
    root = np.sqrt(np.maximum(values - values[i], 0.0))
    edge = np.sqrt(level)

    def crossing(k_in, k_out):
        a, b = root[k_in], root[k_out]
        return grid[k_in] + (grid[k_out] - grid[k_in]) * (edge - a) / (b - a)
    lo_x, open_lo = grid[0], True
    for k in range(i, 0, -1):
        if root[k - 1] > edge:
            lo_x, open_lo = crossing(k, k - 1), False
            break
    hi_x, open_hi = grid[-1], True
    for k in range(i, grid.size - 1):
        if root[k + 1] > edge:
            hi_x, open_hi = crossing(k, k + 1), False
            break
    return Interval(float(lo_x), float(hi_x), open_lo, open_hi)


def weighted_correlation(points):
    """The correlation matrix of the evaluated points ((u, chi^2) pairs) weighted by
    exp(-(chi^2 - min)/2); None for one key or too little weight off the best point."""
    u = np.array([p[0] for p in points], float)
    chi2 = np.array([p[1] for p in points], float)
    if u.ndim != 2 or u.shape[1] < 2:
        return None
    w = np.exp(-(chi2 - chi2.min()) / 2.0)
    if np.sum(w > 1e-3) < u.shape[1] + 2:
        return None
    mean = np.average(u, axis=0, weights=w)
    cov = np.cov((u - mean).T, aweights=w)
    sd = np.sqrt(np.diag(cov))
    if np.any(sd == 0):
        return None
    return cov / np.outer(sd, sd)


def draw_sets(best_u, profiles, correlation, lo, hi, n, seed=0):
    """``n`` parameter sets [search coordinates] that carry the fit's uncertainty: each
    key's value from a split normal whose halves match its 68 % profile interval (an open
    side reaches to the bound), the keys tied by ``correlation`` (a Gaussian copula),
    clipped to the bounds. Resampling the evaluated points instead collapses onto the best
    one wherever chi^2 is steep."""
    best_u = np.asarray(best_u, float)
    k = best_u.size
    rng = np.random.default_rng(seed)
    corr = np.eye(k) if correlation is None else np.asarray(correlation, float)
    try:
        chol = np.linalg.cholesky(corr + 1e-9 * np.eye(k))
    except np.linalg.LinAlgError:
        chol = np.eye(k)
    z = rng.standard_normal((n, k)) @ chol.T
    out = np.empty((n, k))
    for j, prof in enumerate(profiles):
        iv = prof.intervals["68"]
        left = best_u[j] - (lo[j] if iv.open_low else iv.low)
        right = (hi[j] if iv.open_high else iv.high) - best_u[j]
        floor = 1e-3 * (hi[j] - lo[j])                 # a point interval still spreads a little
        out[:, j] = best_u[j] + np.where(z[:, j] < 0, max(left, floor), max(right, floor)) * z[:, j]
    return np.clip(out, lo, hi)


# the percentiles of the resampled optima that stand for each level's interval
PERCENTILES = {"68": (16.0, 84.0), "95": (2.5, 97.5)}


def resampled_optima(points, chi2, n=200, seed=0, window=50.0):
    """Where the optimum moves when the replicates are resampled: the seeds' part of the
    uncertainty, which the profile (at the fit's own seeds) leaves out.

    ``points`` are (u, values) pairs: the evaluated points [search coordinates] and, per
    condition, a tuple of per-replicate arrays (the same seeds at every point: common
    random numbers, so replicate r is one draw of the defects everywhere). Each of ``n``
    bootstrap draws resamples every condition's replicates with replacement, the same
    draw at every point, and takes the point minimising ``chi2(values)``; ``chi2`` gets
    the ``n`` draws at once (arrays of shape (n, replicates)) and returns their ``n``
    values. Points more than ``window`` above the best are left out (no resample brings
    them back). Returns the (n, k) optima, or None without replicates to resample."""
    scores = [float(chi2(v)) for _, v in points]
    near = [(np.asarray(u, float), v) for (u, v), c in zip(points, scores) if c <= min(scores) + window]
    R = [len(arrays[0]) for arrays in near[0][1]]
    if max(R) < 2:
        return None
    rng = np.random.default_rng(seed)
    draws = [rng.integers(0, r, (n, r)) for r in R]           # per condition: (draw, replicate)
    us = np.array([u for u, _ in near])
    resampled = np.empty((len(near), n))
    for p, (_, v) in enumerate(near):
        resampled[p] = chi2([tuple(np.asarray(a)[i] for a in arrays) for arrays, i in zip(v, draws)])
    return us[np.argmin(resampled, axis=0)]


def widened(intervals, best_u, optima, lo, hi):
    """``intervals`` ({level: Interval} of one key, search coordinates)
    with the resampled optima's spread (a 1-d array) added in quadrature on each side: the
    observations' part and the seeds' part are independent. An end that reaches the bound
    is open."""
    out = {}
    for level, iv in intervals.items():
        p_lo, p_hi = np.percentile(optima, PERCENTILES[level])
        left = np.hypot(best_u - iv.low, max(0.0, best_u - p_lo))
        right = np.hypot(iv.high - best_u, max(0.0, p_hi - best_u))
        a, b = max(lo, best_u - left), min(hi, best_u + right)
        out[level] = Interval(float(a), float(b), bool(iv.open_low or a <= lo), bool(iv.open_high or b >= hi))
    return out
