"""N x N periodic lattice of interacting blisters (eqs. 7-11, Figs. 7-9).

Units (so that eq. 8's alpha is the only rate parameter): volumes in the mean
defect's critical volume V_c = v_c R0^3, pressures in its critical pressure
P_c (the peak of the curve actually used, NOTES note 11), time in
tau = l V_c / (kappa P_c). Then eq. 7 reads

    dv_I/dt = sum_J w_IJ (p_J - p_I) + q_I

with w_IJ = 1 for the 4 edge neighbours and w_diag for the 4 diagonal ones
(1 as in the paper, or 1/sqrt(2) for the geometric distance sqrt(2) l), and
q_I = alpha (prescribed influx, eq. 8) or q_I = (l/l_c)(p_G(V*) - p_I) (Darcy
influx from the gel, eq. 9). Site I has radius r_I R0 and its own neck ratio
n_I (irreversible, NOTES note 9); its pressure is the master curve scaled by
its radius: p_I = p_master(v_I v_c / (r_I n_I)^3) / (r_I n_I p_c).

The kernels touch no global state: the radii come in, the random generator
stays with the caller.
"""
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from .errors import ConvergenceError

SQRT2 = np.sqrt(2.0)


def neighbour_matrix(n_side, diagonal_weight=1.0):
    """Sparse symmetric weighted Laplacian K, (K p)_I = sum_J w_IJ (p_J - p_I).

    Periodic N x N lattice, 8 neighbours. Rows sum to zero, so the network
    conserves water exactly. For N = 2 a neighbour appears twice across the
    periodic boundary; the weights then add up, as the two paths do.
    """
    idx = np.arange(n_side * n_side).reshape(n_side, n_side)
    rows, cols, vals = [], [], []
    for di, dj, w in ((0, 1, 1.0), (1, 0, 1.0), (0, -1, 1.0), (-1, 0, 1.0),
                      (1, 1, diagonal_weight), (1, -1, diagonal_weight),
                      (-1, 1, diagonal_weight), (-1, -1, diagonal_weight)):
        rows.append(idx.ravel())
        cols.append(np.roll(np.roll(idx, -di, 0), -dj, 1).ravel())
        vals.append(np.full(idx.size, w))
    rows, cols, vals = map(np.concatenate, (rows, cols, vals))
    K = sp.csr_matrix((vals, (rows, cols)), shape=(idx.size, idx.size))
    K = K - sp.diags(np.asarray(K.sum(axis=1)).ravel())
    return K.tocsc()


def pair_matrix(weight=1.0):
    """Two neighbouring blisters (Fig. 7): the same network, two sites, one segment."""
    return sp.csc_matrix(np.array([[-weight, weight], [weight, -weight]]))


def draw_radii(rng, n_sites, spread):
    """Defect radii r = R/R0 ~ Normal(1, spread), truncated to stay positive.

    Truncation by redrawing: values below 0.05 are drawn again, so the
    distribution is the normal conditioned on r > 0.05.
    """
    r = 1.0 + spread * rng.standard_normal(n_sites)
    bad = r < 0.05
    while np.any(bad):
        r[bad] = 1.0 + spread * rng.standard_normal(int(bad.sum()))
        bad = r < 0.05
    return r


def _kernel():
    """The compiled kernels, imported on first use: numba's import (~0.4 s) is
    then paid only by commands that integrate a lattice."""
    from . import kernel
    return kernel


@dataclass
class SiteModel:
    """Per-site pressure from the master curve (vectorised over sites)."""

    curve: object          # MasterCurve
    v_c: float             # critical V/R0^3 of the mean defect
    p_c: float             # critical P R0/(mu H) of the mean defect
    v_d: float             # delamination onset V/R^3 (inf: none)
    radii: np.ndarray      # r_I = R_I / R0

    def __post_init__(self):
        self.radii = np.ascontiguousarray(self.radii, float)
        self.r3 = self.radii**3

    @property
    def kernel_args(self):
        """(radii, v_c, p_c, v_d, s0, h, y, m, k_hi): the site model as the kernels take it."""
        return (self.radii, float(self.v_c), float(self.p_c), float(self.v_d)) + self.curve.lookup_table

    def pressure(self, v, neck):
        """(p, dp/dv, grown neck) at volumes v [V_c] with previous necks ``neck``.

        While a neck grows, V/R^3 = v_d is frozen and p ~ v^(-1/3).
        """
        v = np.ascontiguousarray(v, float)
        p, dp, grown = np.empty_like(v), np.empty_like(v), np.empty_like(v)
        _kernel().site_pressures(v, np.ascontiguousarray(neck, float), *self.kernel_args, p, dp, grown)
        return p, dp, grown

    def critical_volume(self):
        """Each site's own critical volume [V_c]: v_c r_I^3."""
        return self.r3


@dataclass
class Feed:
    """How the gel feeds the sites.

    ``alpha`` set: q_I = alpha. Otherwise Darcy (eq. 9): q_I = k (p_G(V*) - p_I),
    k = l/l_c, V* = sum(v) * vc_over_vs, with the gel's pressure (eq. 1) from
    ``gel`` = (J_s, c rho R T, R T / v_w, chi0, chi1, P_c) in SI units: chi =
    chi0 + chi1 phi at the case's T, p_G in units of P_c (kernel.gel_pressure).
    """

    alpha: float = None
    k: float = 1.0
    vc_over_vs: float = 0.0
    gel: tuple = None

    @property
    def kernel_args(self):
        """(alpha, k, vc_over_vs, J_s, elastic, osmotic, chi0, chi1, P_c); alpha < 0: Darcy."""
        if self.alpha is not None:
            return (float(self.alpha), 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 1.0)
        return (-1.0, float(self.k), float(self.vc_over_vs)) + tuple(float(x) for x in self.gel)

    def gel_pressure(self, V_star):
        """(p_G, dp_G/dV*) [P_c] at reduced volume V*."""
        return _kernel().gel_pressure(float(V_star), *self.kernel_args[3:])

    def reduced_volume(self, v):
        return v.sum() * self.vc_over_vs


@dataclass
class Result:
    v: np.ndarray                 # final volumes [V_c]
    neck: np.ndarray              # final neck ratios R/R0
    t: float                      # final time [tau]
    steps: int
    rejected: int
    newton_iterations: int
    factorisations: int
    given: float                  # total water the gel gave [V_c]
    history: dict = field(default_factory=dict)   # t, V_star, n_inflated, injected
    rejections: dict = field(default_factory=dict)  # newton / negative volume / error test


class _Jacobian:
    """I - dt (K diag(dp) + diag(dq)) in K's sparsity pattern, and its LU factors.

    The pattern never changes, so SuperLU runs once, on a diagonally dominant
    matrix of that pattern, for the ordering (MMD on A + A^T) and the
    patterns of L and U; every factorisation after that is a compiled numeric
    refactorisation on those patterns (kernel.refactor), diagonal pivots as
    SuperLU's ``diag_pivot_thresh=0`` would take them.
    """

    def __init__(self, K):
        self.K = K.tocsc()
        self.K.sort_indices()
        n = K.shape[0]
        counts = np.diff(self.K.indptr)
        self.col = np.repeat(np.arange(n), counts)                 # column of each entry
        self.diag = np.nonzero(self.K.indices == self.col)[0]      # positions of K_ii
        assert self.diag.size == n, "K must store its diagonal"
        probe = -1e-3 * self.K.data
        probe[self.diag] += 1.0
        lu = splu(sp.csc_matrix((probe, self.K.indices, self.K.indptr), shape=(n, n)),
                  permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
        if not np.array_equal(lu.perm_r, lu.perm_c):
            raise RuntimeError("SuperLU did not pivot on the diagonal")
        L, U = lu.L.tocsc(), lu.U.tocsc()
        L.sort_indices()
        U.sort_indices()
        # the compiled solves rely on this layout: the diagonal first in L's columns, last in U's
        assert np.array_equal(L.indices[L.indptr[:-1]], np.arange(n))
        assert np.array_equal(U.indices[U.indptr[1:] - 1], np.arange(n))
        i64 = np.int64                   # one index type: one compiled specialisation
        perm = lu.perm_c.astype(i64)
        # where each stored entry of K lands in Pr A Pc: row perm[row], column perm[col]
        rows, cols = perm[self.K.indices], perm[self.col]
        order = np.lexsort((rows, cols))
        self.A_pattern = (np.searchsorted(cols[order], np.arange(n + 1)).astype(i64),
                          rows[order].astype(i64), order.astype(i64))
        self.factors = (L.indptr.astype(i64), L.indices.astype(i64), np.zeros(L.nnz),
                        U.indptr.astype(i64), U.indices.astype(i64), np.zeros(U.nnz), perm, perm)
        self.work = np.zeros(n)
        self.w = np.zeros(n)
        self.dt = 0.0            # 0: no valid factorisation

    def factor(self, dt, dp, dq):
        """Factorise I - dt (K diag(dp) + diag(dq)); RuntimeError if a pivot vanishes."""
        data = -dt * self.K.data * dp[self.col]
        data[self.diag] += 1.0 - dt * dq
        Lp, Li, Lx, Up, Ui, Ux, _, _ = self.factors
        k = _kernel()
        if not k.refactor(*self.A_pattern, data, Lp, Li, Lx, Up, Ui, Ux, self.work):
            self.dt = 0.0
            raise RuntimeError("singular factor")
        self.dt = dt
        k.lu_solve(*self.factors, np.ones(self.w.size), self.w, self.work)
        self.work[:] = 0.0


class _StageSolver:
    """Chord Newton for one implicit stage, v - c f(v) = rhs, with a kept factorisation.

    The iteration runs compiled (kernel.chord); it comes back here only to
    have I - c (K diag(p') + diag(q')) refactorised: when Newton contracts
    slowly (rate > 0.3), when c has changed by more than 30 %, and at
    iteration 8.
    """

    def __init__(self, K, model, feed, newton_tol, max_iter=30):
        self.jac = _Jacobian(K)
        self.K_arrays = (self.jac.K.indptr.astype(np.int64), self.jac.K.indices.astype(np.int64),
                         self.jac.K.data)
        self.site_args = model.kernel_args
        self.feed_args = feed.kernel_args
        self.tol, self.max_iter = newton_tol, max_iter
        self.n = K.shape[0]
        self.iterations = self.factorisations = 0
        n = self.n
        self.f, self.p, self.dp, self.dq, self.grown = (np.empty(n) for _ in range(5))
        self.F, self.dv, self.work = np.empty(n), np.empty(n), np.empty(n)

    def forget(self):
        """Drop the factorisation (after a rejected step)."""
        self.jac.dt = 0.0

    def state(self, v, neck):
        """(f, p, dp, dq, s, grown) at v: copies, safe to keep."""
        s = _kernel().rhs(np.ascontiguousarray(v, float), neck, *self.site_args,
                          *self.K_arrays, *self.feed_args,
                          self.f, self.p, self.dp, self.dq, self.grown)
        return self.f.copy(), self.p.copy(), self.dp.copy(), self.dq.copy(), s, self.grown.copy()

    def solve_linear(self, r, s):
        """(I - c J)^-1 r with the kept factorisation and the rank-one gel coupling."""
        out = np.empty(self.n)
        _kernel().solve_with_gel(*self.jac.factors, self.jac.w, self.jac.dt, s,
                                 np.ascontiguousarray(r, float), out, self.work)
        return out

    def __call__(self, c, base, guess, neck):
        """Solve v - c f(v) = base; returns (v, state at v), or None if Newton fails."""
        k = _kernel()
        v = np.array(guess, float)
        it, prev, refresh, fresh = 0, np.inf, False, False
        while True:
            status, it, prev, refresh, s, done = k.chord(
                v, c, base, neck, self.tol, it, self.max_iter, prev, refresh, fresh,
                self.jac.dt, *self.jac.factors, self.jac.w,
                *self.site_args, *self.K_arrays, *self.feed_args,
                self.f, self.p, self.dp, self.dq, self.grown, self.F, self.dv, self.work)
            self.iterations += done
            if status == k.NEED_FACTOR:
                try:
                    self.jac.factor(c, self.dp, self.dq)
                except RuntimeError:       # singular: the step is too long
                    return None
                self.factorisations += 1
                fresh, refresh = True, False
                continue
            if status == k.CONVERGED:
                return v, (self.f.copy(), self.p.copy(), self.dp.copy(), self.dq.copy(), s,
                           self.grown.copy())
            return None


TRBDF2_GAMMA = 2.0 - np.sqrt(2.0)
METHODS = ("tr-bdf2", "backward-euler")


def integrate(model, K, feed, t_end=np.inf, rtol=1e-3, atol=None, dt0=None,
              stall_fraction=1e-3, max_steps=200000, newton_tol=None,
              fixed_dt=None, v0=None, record_every=1, method="tr-bdf2"):
    """Integrate the lattice from ``v0`` (default empty) with an implicit method.

    ``method``:
      * ``"backward-euler"`` (the paper's scheme, first order): local error
        estimated as dt/2 |f(v_new) - f(v_old)|;
      * ``"tr-bdf2"`` (second order, L-stable; Hosea & Shampine 1996): a
        trapezoidal stage to t + gamma dt and a BDF2 stage to t + dt, both with
        the matrix I - (gamma/2) dt J; the error estimate from the second
        divided difference of f is filtered through that matrix, so stiff
        components are not over-estimated.
    Both keep the error below rtol |v| + atol per step (``fixed_dt`` turns
    adaptivity off, for the stability tests). A step whose Newton iteration
    fails, or that makes a volume negative, is cut and retried, never accepted.

    Stops at ``t_end``, or (Darcy feed) when the gel's total influx has fallen
    below ``stall_fraction`` of its peak: the gel no longer drives flow.
    """
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}")
    atol = 0.1 * rtol if atol is None else atol              # volumes are O(1) in V_c
    newton_tol = 0.01 * rtol if newton_tol is None else newton_tol
    n = K.shape[0]
    v = np.zeros(n) if v0 is None else np.array(v0, float)
    neck = np.ones(n)
    crit = model.critical_volume()

    solver = _StageSolver(K, model, feed, newton_tol)
    rhs = solver.state
    g = TRBDF2_GAMMA
    d = g / 2.0
    order = 1 if method == "backward-euler" else 2
    err_const = abs(-3 * g**2 + 4 * g - 2) / (6 * (2 - g))   # 2|C|, C the TR-BDF2 error constant

    f_old, *_ = rhs(v, neck)
    scale_q = max(np.max(np.abs(f_old)), 1e-12)
    dt = fixed_dt or dt0 or min(0.1 / scale_q, t_end)
    t, steps, rejected, given = 0.0, 0, 0, 0.0
    why = {"newton": 0, "negative": 0, "error": 0}     # why steps were rejected
    err_prev, just_rejected = 1.0, False
    peak_flow = 0.0
    hist = {"t": [0.0], "V_star": [0.0], "n_inflated": [0], "injected": [0.0]}

    while t < t_end * (1 - 1e-12) and steps < max_steps:
        dt = min(dt, t_end - t)
        out = None
        if method == "backward-euler":
            out = solver(dt, v, np.maximum(v + dt * f_old, 0.0), neck)
        else:
            z = solver(d * dt, v + d * dt * f_old, np.maximum(v + g * dt * f_old, 0.0), neck)
            if z is not None:
                vz, fz = z[0], z[1][0]
                base = (vz - (1 - g) ** 2 * v) / (g * (2 - g))
                out = solver(d * dt, base, np.maximum(vz + (1 - g) * dt * fz, 0.0), neck)
        if out is None:
            why["newton"] += 1
        elif np.min(out[0]) < -1e-9 * (1.0 + np.max(out[0])):
            out = None                    # a negative volume: the step is too long
            why["negative"] += 1
        if out is None:
            if fixed_dt:
                raise ConvergenceError(f"{method}: Newton failed at t={t:.4g} with the "
                                       f"fixed step {fixed_dt:g}; use an adaptive step")
            rejected += 1
            dt *= 0.25
            solver.forget()
            if dt < 1e-14 * max(t, 1.0):
                raise ConvergenceError(f"{method}: step size underflow at t={t:.6g}")
            continue
        v_new, state = out
        f_new, s = state[0], state[4]
        # water the gel gave in this step, by the method's own quadrature of
        # sum(f) (= the gel's total influx, since K conserves water)
        if method == "backward-euler":
            gave = dt * f_new.sum()
        else:
            w = 1.0 / (2.0 * (2.0 - g))
            gave = dt * (w * (f_old.sum() + fz.sum()) + d * f_new.sum())
        if not fixed_dt:
            if method == "backward-euler":
                est = 0.5 * dt * (f_new - f_old)
            else:
                # second divided difference of f on (t, t + gamma dt, t + dt), times dt
                dd = (f_new - fz) / (1 - g) - (fz - f_old) / g
                est = solver.solve_linear(err_const * dt * dd, s)
            err = np.max(np.abs(est) / (rtol * np.abs(v_new) + atol))
            if err > 1.0:
                why["error"] += 1
                rejected += 1
                just_rejected = True
                dt *= max(0.2, 0.9 * err ** (-1.0 / (order + 1)))
                continue
            # PI controller (Gustafsson): damps the oscillating step sizes that
            # a plain controller produces around the instabilities
            e = max(err, 1e-10)
            factor = 0.9 * e ** (-0.7 / (order + 1)) * err_prev ** (0.4 / (order + 1))
            factor = min(1.0 if just_rejected else 5.0, max(0.2, factor))
            err_prev, just_rejected = e, False
        clipped = np.maximum(v_new, 0.0)
        if np.any(clipped != v_new):          # round-off negatives: evaluate the clipped state
            v_new = clipped
            state = rhs(v_new, neck)
        f_new, p, dp, dq, s, grown = state
        q_total = float(np.sum(f_new - K @ p))  # what the gel gives now
        given += gave
        t += dt
        steps += 1
        v, f_old = v_new, f_new
        neck = grown
        if steps % record_every == 0:
            hist["t"].append(t)
            hist["V_star"].append(feed.reduced_volume(v) if feed.alpha is None else np.nan)
            hist["n_inflated"].append(int(np.sum(v > crit)))
            hist["injected"].append(float(v.sum()))
        if feed.alpha is None:
            peak_flow = max(peak_flow, abs(q_total))
            if abs(q_total) < stall_fraction * peak_flow:
                break
        if not fixed_dt:
            dt *= factor
    else:
        if steps >= max_steps:
            raise ConvergenceError(f"lattice integration did not finish in {max_steps} steps "
                                   f"(t={t:.4g} of {t_end:.4g})")
    return Result(v, neck, t, steps, rejected, solver.iterations, solver.factorisations, given,
                  {k: np.asarray(x) for k, x in hist.items()}, why)
