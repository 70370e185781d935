"""The dimensionless master P-V curve of the fixed-neck skin.

Nothing in eqs. 2-4 carries a length, so p = P R/(mu H) is one function of
v = V/R^3: one curve serves every defect radius R, shear modulus mu and
thickness H. This module builds it once (by continuation with
:mod:`blistercli.physics.fixed_neck`), locates its pressure maximum by a solve,
and evaluates it anywhere, also past the table:

* below ``v[0]``: the small-deflection (Hencky) law p ~ v^3, matched at v[0];
* above ``v[-1]``: the power law p ~ v^k with the local slope k at v[-1]. For the
  neo-Hookean skin k -> -1/3, a bubble whose pressure falls like a sphere's,
  1/radius. A Gent skin's table runs past its pressure minimum up the rising branch
  until k >= :data:`WALL_SLOPE`, close to the lock, so the extension is a stiff wall
  standing for it (the lock itself, p ~ (v_lock - v)^-1, has no finite continuation
  for a Newton iterate to overshoot into).

A Gent skin below J* ~ 70.7 has no pressure maximum (p rises monotonically): its
characteristic point (``v_at_max``, ``p_max``, with ``has_maximum`` False) is then
its knee, where d ln p/d ln v is least: where the maximum and the minimum are born
as J_m rises through J* (the least slope is 0 there).

:func:`blistercli.store.curves.master_curve` keeps the curve in memory and in the
user's cache folder, so every command and every folder share one solve.
"""
import logging
from dataclasses import dataclass, field

import numpy as np

from blistercli.errors import ConvergenceError
from blistercli.physics import fixed_neck

log = logging.getLogger("blistercli")

V_MIN, V_KNEE, V_MAX = 1e-3, 8.0, 1000.0
# A Gent table ends where d ln p / d ln v reaches this (near the lock); no further than
# GENT_V_CAP, and with log-steps no longer than GENT_STEP / k there, so that each step of
# the table raises ln p by at most GENT_STEP.
WALL_SLOPE, GENT_V_CAP, GENT_STEP = 25.0, 1e6, 0.05


class Hermite:
    """The cubic Hermite interpolant through (x, y) with slopes dydx, as scipy's
    CubicHermiteSpline builds and evaluates it (a local polynomial per interval in
    Horner form), in numpy: the curve is needed by every command, and scipy.interpolate
    costs a third of a second to import."""

    def __init__(self, x, y, dydx):
        x, y, m = (np.asarray(a, float) for a in (x, y, dydx))
        h = np.diff(x)
        slope = np.diff(y) / h
        self.x = x
        self.c = np.array([(m[:-1] + m[1:] - 2 * slope) / h**2, (3 * slope - 2 * m[:-1] - m[1:]) / h,
                           m[:-1], y[:-1]])

    def __call__(self, xnew, nu=0):
        xnew = np.asarray(xnew, float)
        i = np.clip(np.searchsorted(self.x, xnew, side="right") - 1, 0, self.x.size - 2)
        dx = xnew - self.x[i]
        c0, c1, c2, c3 = self.c[:, i]
        if nu == 0:
            return ((c0 * dx + c1) * dx + c2) * dx + c3
        return (3 * c0 * dx + 2 * c1) * dx + c2
# Points per decade below and above V_KNEE: chosen so that a cubic spline
# through (v, p) is within 1e-6 relative of the exact curve on [0.05, 8]
# (tests/physics/test_master.py measures it).
POINTS_PER_DECADE = (90, 30)


def default_volumes(v_min=V_MIN, v_knee=V_KNEE, v_max=V_MAX, per_decade=POINTS_PER_DECADE):
    """Log-spaced volumes, denser below ``v_knee`` where the table must be exact."""
    n1 = int(np.ceil(per_decade[0] * np.log10(v_knee / v_min))) + 1
    lo = np.geomspace(v_min, v_knee, n1)
    if v_max <= v_knee:
        return lo[lo <= v_max]
    n2 = int(np.ceil(per_decade[1] * np.log10(v_max / v_knee))) + 1
    return np.concatenate([lo, np.geomspace(v_knee, v_max, n2)[1:]])


@dataclass(eq=False)
class MasterCurve:
    """Fixed-neck P-V curve in dimensionless form (R = neck radius). Compared and hashed
    by identity (its arrays have no truth value), so per-curve results can be cached.

    Attributes are arrays over the samples: ``v`` = V/R^3, ``p`` = P R/(mu H),
    ``dp_dv`` (exact, from the branch tangent), ``g`` = G/(mu H),
    ``pole_stretch``, ``neck_stretch``, ``neck_angle`` [rad]; ``p_max`` and
    ``v_at_max`` locate the pressure maximum (by a solve, not from samples), or the
    inflection where there is none; ``p_min``, ``v_at_min`` the minimum past it (nan:
    none, as for the neo-Hookean skin whose pressure falls for ever).
    """

    v: np.ndarray
    p: np.ndarray
    dp_dv: np.ndarray
    g: np.ndarray
    pole_stretch: np.ndarray
    neck_stretch: np.ndarray
    neck_angle: np.ndarray
    p_max: float
    v_at_max: float
    nodes: int
    extensibility: float = np.inf       # Gent's J_m [-]; inf: neo-Hookean
    p_min: float = np.nan               # the pressure minimum past the maximum (Gent above J*)
    v_at_min: float = np.nan
    has_maximum: bool = True            # False: p_max/v_at_max are the inflection (Gent below J*)
    _spline: Hermite = field(init=False, repr=False, default=None)
    _g_spline: Hermite = field(init=False, repr=False, default=None)
    _fast: tuple = field(init=False, repr=False, default=None)
    _table: tuple = field(init=False, repr=False, default=None)

    def __post_init__(self):
        lv = np.log(self.v)
        # Hermite in (log v, log p) with exact slopes: the curve is smooth there
        # (power laws at both ends), so few samples give high accuracy.
        self._spline = Hermite(lv, np.log(self.p), self.dp_dv * self.v / self.p)
        self._k_hi = float(self.dp_dv[-1] * self.v[-1] / self.p[-1])
        gl = np.gradient(self.g, self.v)
        self._g_spline = Hermite(self.v, self.g, gl)

    def pressure(self, v):
        """p = P R / (mu H) at v = V / R^3 (vectorised; extended past the table)."""
        return self.pressure_and_slope(v)[0]

    def pressure_slope(self, v):
        """dp/dv [-] at v."""
        return self.pressure_and_slope(v)[1]

    def pressure_and_slope(self, v):
        """(p, dp/dv) at once: the one evaluation path of the curve.

        Cubic Hermite on 4096 uniform nodes of log v, sampled from the Hermite
        spline through the solved samples (the two agree to ~2e-11), with the
        power laws of the module docstring past the table. Uniform nodes make
        the lookup an index computation: about ten array operations a call.
        """
        if self._fast is None:
            self._build_fast()
        s0, h, y, m, n = self._fast
        v = np.asarray(v, float)
        vv = np.maximum(v, 1e-300)
        s = np.log(vv)
        inv_h = 1.0 / h                          # as kernels.site.master_log_eval: the same roundings
        u = np.clip((s - s0) * inv_h, 0.0, n - 1 - 1e-9)
        i = u.astype(np.intp)
        t = u - i
        y0, y1, m0, m1 = y[i], y[i + 1], m[i] * h, m[i + 1] * h
        a = 2 * y0 - 2 * y1 + m0 + m1            # cubic in Horner form: y0 + t(m0 + t(b + t a))
        b = -3 * y0 + 3 * y1 - 2 * m0 - m1
        logp = y0 + t * (m0 + t * (b + t * a))
        dlog = (m0 + t * (2 * b + 3 * t * a)) * inv_h
        lo, hi = s < s0, s > s0 + h * (n - 1)
        if lo.any():
            logp = np.where(lo, y[0] + 3.0 * (s - s0), logp)
            dlog = np.where(lo, 3.0, dlog)
        if hi.any():
            logp = np.where(hi, y[-1] + self._k_hi * (s - s0 - h * (n - 1)), logp)
            dlog = np.where(hi, self._k_hi, dlog)
        p = np.exp(logp)
        return p, p / vv * dlog

    @property
    def lookup_table(self):
        """(s0, h, coef, k_hi): the uniform table of :meth:`pressure_and_slope` for the
        compiled lookup (kernels.site.master_log_eval, the same formulas, tested to agree).
        ``coef`` row i = (y_i, h m_i, b_i, a_i), the cubic on interval i in Horner form,
        computed as :meth:`pressure_and_slope` computes it (so the two round alike); the
        last row is (y_last, 0, 0, 0)."""
        if self._fast is None:
            self._build_fast()
        return self._table

    def _build_fast(self, n=4096):
        s = np.linspace(np.log(self.v[0]), np.log(self.v[-1]), n)
        self._fast = (s[0], s[1] - s[0], self._spline(s), self._spline(s, 1), n)
        h, y, m = s[1] - s[0], self._fast[2], self._fast[3]
        y0, y1, m0, m1 = y[:-1], y[1:], m[:-1] * h, m[1:] * h
        coef = np.zeros((n, 4))
        coef[:-1] = np.column_stack((y0, m0, -3 * y0 + 3 * y1 - 2 * m0 - m1, 2 * y0 - 2 * y1 + m0 + m1))
        coef[-1, 0] = y[-1]
        self._table = (float(s[0]), float(h), coef, float(self._k_hi))

    def energy_release_rate(self, v):
        """g = G / (mu H) at v (interpolated; zero-clamped below the table)."""
        v = np.asarray(v, float)
        return np.where(v < self.v[0], self.g[0] * (np.maximum(v, 0) / self.v[0]) ** 4,
                        self._g_spline(np.clip(v, self.v[0], self.v[-1])))


def locate_turn(states, grid, kind="max", xtol=1e-13, jm=np.inf):
    """(v, p) where dp/dv changes sign (``kind`` "max": + to -, "min": - to +), by Brent's
    method on the solver, bracketed by samples; None where the samples show no such turn."""
    slopes = np.array([s.dp_dv for s in states])
    turns = (slopes[:-1] > 0) & (slopes[1:] <= 0) if kind == "max" else (slopes[:-1] < 0) & (slopes[1:] >= 0)
    idx = np.nonzero(turns)[0]
    if idx.size == 0:
        return None
    from blistercli.physics.roots import brentq
    lo = states[idx[0]]
    cache = {}

    def slope(v):
        guess = np.concatenate([lo.a, lo.b, lo.psi, [lo.p]]) + lo.dU_dv * (v - lo.v)
        cache[v] = fixed_neck.solve_at_volume(v, grid, guess, tol=1e-13, jm=jm)
        return cache[v].dp_dv

    v_star = brentq(slope, states[idx[0]].v, states[idx[0] + 1].v, xtol=xtol, rtol=1e-14)
    s = cache.get(v_star) or fixed_neck.solve_at_volume(v_star, grid, tol=1e-13, jm=jm)
    return s.v, s.p


def locate_maximum(states, grid, xtol=1e-13, jm=np.inf):
    """(v, p) at the pressure maximum (:func:`locate_turn`); ConvergenceError without one."""
    found = locate_turn(states, grid, "max", xtol, jm)
    if found is None:
        raise ConvergenceError("the P-V curve has no pressure maximum inside the table; "
                               "raise v_max")
    return found


def _inflection(volumes, p, dp_dv):
    """(v, p) where d ln p/d ln v is least, on the Hermite spline of the samples in
    log-log: the knee of a curve with no maximum (3 at small v, rising to the lock),
    where its maximum and minimum are born (the least slope is 0 at J*)."""
    spline = Hermite(np.log(volumes), np.log(p), dp_dv * volumes / p)
    s = np.linspace(np.log(volumes[0]), np.log(volumes[-1]), 20001)
    k = spline(s, 1)
    i = int(np.argmin(np.where(s > np.log(10 * volumes[0]), k, np.inf)))
    return float(np.exp(s[i])), float(np.exp(spline(s[i])))


def trace_gent(jm, nodes=fixed_neck.DEFAULT_NODES, tol=1e-11, v_min=V_MIN, per_decade=POINTS_PER_DECADE):
    """States of a Gent skin (J_m = ``jm``) from ``v_min`` through its maximum and minimum
    (where it has them) up the rising branch until d ln p/d ln v >= :data:`WALL_SLOPE`.

    The volumes are the neo-Hookean table's below V_KNEE, then log-steps shortened to
    GENT_STEP / k as the branch steepens; a step whose Newton fails, or whose predictor
    passes the lock, is halved."""
    grid = fixed_neck.Grid.build(nodes)
    volumes = default_volumes(v_min, V_KNEE, V_KNEE, per_decade)
    states = fixed_neck.continuation(volumes, grid, tol, jm=jm)
    coarse = np.log(10.0) / per_decade[1]
    while True:
        prev = states[-1]
        k = prev.dp_dv * prev.v / prev.p
        if k >= WALL_SLOPE and prev.v > V_KNEE:
            return states, grid
        if prev.v >= GENT_V_CAP:
            raise ConvergenceError(f"the Gent skin (J_m = {jm:g}) did not reach its lock by "
                                   f"V/R^3 = {GENT_V_CAP:g}; use a smaller skin.extensibility")
        step = min(coarse, GENT_STEP / max(k, 1e-12))
        for _ in range(40):
            v = prev.v * np.exp(step)
            guess = np.concatenate([prev.a, prev.b, prev.psi, [prev.p]]) + prev.dU_dv * (v - prev.v)
            try:
                if fixed_neck.outside(guess, grid.n, jm):
                    raise ConvergenceError("the predictor passes the lock")
                states.append(fixed_neck.solve_at_volume(v, grid, guess, tol, jm=jm))
                break
            except ConvergenceError:
                step *= 0.5
        else:
            raise ConvergenceError(f"the Gent skin (J_m = {jm:g}) could not be continued past "
                                   f"V/R^3 = {prev.v:.6g}")


def build_master_curve(volumes=None, nodes=fixed_neck.DEFAULT_NODES, tol=1e-11, extensibility=np.inf):
    """Solve the fixed-neck skin along ``volumes`` and return a :class:`MasterCurve`.

    ``extensibility`` = Gent's J_m [-] (inf: neo-Hookean). A Gent skin chooses its own
    volumes (:func:`trace_gent`), up to its lock; ``volumes`` are then not used.
    """
    jm = float(extensibility)
    if np.isfinite(jm):
        states, grid = trace_gent(jm, nodes, tol)
        volumes = np.array([s.v for s in states])
    else:
        volumes = default_volumes() if volumes is None else np.asarray(volumes, float)
        grid = fixed_neck.Grid.build(nodes)
        states = fixed_neck.continuation(volumes, grid, tol)
    p = np.array([s.p for s in states])
    dp_dv = np.array([s.dp_dv for s in states])
    top = locate_turn(states, grid, "max", jm=jm)
    if top is None and not np.isfinite(jm):
        raise ConvergenceError("the P-V curve has no pressure maximum inside the table; raise v_max")
    bottom = locate_turn(states, grid, "min", jm=jm) if top is not None else None
    v_max, p_max = top if top is not None else _inflection(volumes, p, dp_dv)
    v_min, p_min = bottom if bottom is not None else (np.nan, np.nan)
    return MasterCurve(
        v=volumes, p=p, dp_dv=dp_dv,
        g=np.array([s.g for s in states]),
        pole_stretch=np.array([s.pole_stretch for s in states]),
        neck_stretch=np.array([s.neck_stretch for s in states]),
        neck_angle=np.array([s.neck_angle for s in states]),
        p_max=p_max, v_at_max=v_max, nodes=nodes, extensibility=jm,
        p_min=p_min, v_at_min=v_min, has_maximum=top is not None)


# ---------------------------------------------------------------------------- inputs and cache

EXTENSION = ("below v[0]: p = p[0] (v/v[0])^3 (small deflection); above v[-1]: "
             "p = p[-1] (v/v[-1])^k with k = dlog p/dlog v at v[-1] (neo-Hookean: -> -1/3; "
             f"Gent: >= {WALL_SLOPE:g}, a stiff wall at the lock)")


def master_inputs(nodes=fixed_neck.DEFAULT_NODES, v_min=V_MIN, v_max=V_MAX,
                  points_per_decade=POINTS_PER_DECADE[0], extensibility=np.inf):
    """The inputs that fix a master curve (the cache key). ``extensibility``: Gent's J_m
    (inf, neo-Hookean, leaves it out of the key, and a Gent table ends at its lock, not
    at ``v_max``)."""
    inputs = {"nodes": int(nodes), "v_min": float(v_min), "v_max": float(v_max),
              "points_per_decade": int(points_per_decade)}
    if np.isfinite(extensibility):
        inputs.update(material="gent", extensibility=float(extensibility), wall_slope=WALL_SLOPE,
                      gent_step=GENT_STEP)
    return inputs


def volumes_of(inputs):
    """The table's volumes V/R^3 that :func:`master_inputs` fix (None for a Gent skin,
    whose table follows its own curve to the lock)."""
    if "extensibility" in inputs:
        return None
    per_decade = (inputs["points_per_decade"], max(5, inputs["points_per_decade"] // 3))
    return default_volumes(inputs["v_min"], V_KNEE, inputs["v_max"], per_decade)


def build_from_inputs(inputs):
    return build_master_curve(volumes_of(inputs), nodes=inputs["nodes"],
                              extensibility=inputs.get("extensibility", np.inf))


# the arrays that make a curve (what a stored curve must hold)
ARRAYS = ("v", "p", "dp_dv", "g", "pole_stretch", "neck_stretch", "neck_angle")
# and the scalars (p_max, v_at_max, nodes are required of every curve; the rest default
# to the neo-Hookean skin's)
SCALARS = ("p_max", "v_at_max", "nodes", "extensibility", "p_min", "v_at_min", "has_maximum")
