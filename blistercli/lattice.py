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

The time loop, Newton and the linear algebra run compiled (:mod:`blistercli.kernel`);
this module sets them up. Nothing here touches global state: the radii come in,
the random generator stays with the caller; the one cache,
:func:`lattice_operator`, holds read-only arrays that depend only on N.
"""
import functools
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
        # the kernels' per-site scales, once per model: pressure() is called per f-eval
        self._scales = (float(self.v_c) / self.r3, 1.0 / (self.radii * float(self.p_c)))

    @property
    def kernel_args(self):
        """(v_c / r^3, 1 / (r p_c), v_d, s0, h, coef, k_hi): the site model as the kernels
        take it."""
        return self._scales + (float(self.v_d),) + self.curve.lookup_table

    def pressure(self, v, neck):
        """(p, dp/dv, grown neck) at volumes v [V_c] with previous necks ``neck``.

        While a neck grows, V/R^3 = v_d is frozen and p ~ v^(-1/3).
        """
        v = np.ascontiguousarray(v, float)
        p, dp, grown = np.empty_like(v), np.empty_like(v), np.empty_like(v)
        _kernel().site_pressures(v, np.ascontiguousarray(neck, float), *self.kernel_args, p, dp, grown,
                                 np.empty_like(v))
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


def factor_workspace(K, analysis=None):
    """Everything kernel.factor and kernel.solve need for I - c (K diag(dp) + diag(dq)):
    (net, lu) with fresh numeric arrays; ``analysis`` = :func:`symbolic_analysis` (K).
    """
    net, sym = analysis or symbolic_analysis(K)
    Krow, Kcol, Klow, Kpos, kmax, Lp, Li, perm, supernodes = sym
    n = perm.size
    lu = (Krow, Kcol, Klow, Kpos, kmax, Lp, Li, np.zeros(Li.size), np.zeros(n), np.zeros(n), perm,
          np.zeros(n), np.zeros(n),      # w = A^-1 1 (kernel.solve), the solves' work vector
          supernodes + (np.zeros(n),),   # + the block updates' accumulator
          np.array([0.0, 1.0, 0.0]))     # [factorised c (0: none), Newton's last eta, w solved]
    return net, lu


@functools.lru_cache(maxsize=8)
def lattice_operator(n_side, diagonal_weight=1.0):
    """(K, symbolic_analysis(K)) of one lattice, computed once per process: every
    replicate of a case shares them (both are read-only)."""
    K = neighbour_matrix(n_side, diagonal_weight)
    return K, symbolic_analysis(K)


def symbolic_analysis(K):
    """K as kernel arrays, and the ordering and the pattern of L for its Jacobians (read-only).

    The pattern never changes, so SuperLU runs once, on a diagonally dominant
    matrix of that pattern, for the ordering (MMD on A + A^T) and the pattern
    of L; every factorisation after that is a compiled numeric L Delta L^T of
    the symmetrised Jacobian on that pattern (kernel.factor), with the diagonal
    pivots that SuperLU's ``diag_pivot_thresh=0`` takes. K must be symmetric.
    """
    K = K.tocsc()
    K.sort_indices()
    n = K.shape[0]
    if K.nnz and abs(K - K.T).max() > 0.0:
        raise ValueError("the neighbour matrix K must be symmetric (kernel.factor relies on it)")
    col = np.repeat(np.arange(n), np.diff(K.indptr))             # column of each entry
    diag = np.nonzero(K.indices == col)[0]                        # positions of K_ii
    assert diag.size == n, "K must store its diagonal"
    def factor_probe(seed):
        # scipy's factors leave out exact zeros, which would hide fill from the
        # pattern: random weights (K's equal ones cancel some fill exactly) and a
        # diagonal that only just dominates (fill decays like off/diag per level
        # of elimination, and must not underflow on large lattices)
        w = np.random.default_rng(seed).uniform(0.5, 1.0, n)
        probe = K.data * w[col]
        probe[diag] = 0.0
        probe[diag] = -1.05 * np.bincount(col, weights=np.abs(probe), minlength=n) - 1e-3
        lu = splu(sp.csc_matrix((probe, K.indices, K.indptr), shape=(n, n)),
                  permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
        if not np.array_equal(lu.perm_r, lu.perm_c):
            raise RuntimeError("SuperLU did not pivot on the diagonal")
        L, U = lu.L.tocsc(), lu.U.tocsc()
        L.sort_indices()
        U.sort_indices()
        return lu.perm_c, L, U

    perm, L, U = factor_probe(1)
    perm2, L2, U2 = factor_probe(2)     # a second probe must give the same patterns
    if not (np.array_equal(perm, perm2) and np.array_equal(L.indptr, L2.indptr)
            and np.array_equal(L.indices, L2.indices) and np.array_equal(U.indices, U2.indices)):
        raise RuntimeError("the LU pattern of the lattice Jacobian is not structural")
    # the compiled kernels rely on this layout: the diagonal first in each column of L
    assert np.array_equal(L.indices[L.indptr[:-1]], np.arange(n))
    pattern = lambda F: sp.csc_matrix((np.ones(F.indices.size), F.indices, F.indptr), shape=(n, n))
    if (abs(pattern(L) - pattern(U).T) > 0).nnz:                   # L Delta L^T relies on it
        raise RuntimeError("the LU patterns are not symmetric")
    i64 = np.int64                       # one index type: one compiled specialisation
    perm = perm.astype(i64)
    Lp, Li = L.indptr.astype(i64), L.indices.astype(i64)
    positions = _positions_in(Lp, Li)
    # the entries of K that land in the lower triangle of P A P^T, and where in L
    rows, cols = perm[K.indices], perm[col]
    lower = np.nonzero(rows >= cols)[0]
    net = (K.indptr.astype(i64), K.indices.astype(i64), np.ascontiguousarray(K.data, float),
           *_padded_rows(K))
    # the largest column sum of |K|: kernel.factor's floor on the slopes is relative to it
    kmax = float(max(np.bincount(col, weights=np.abs(K.data), minlength=n).max(initial=0.0), 1e-300))
    sym = (K.indices.astype(i64), col.astype(i64), lower.astype(i64),
           positions(rows[lower], cols[lower]), kmax, Lp, Li, perm,
           supernode_analysis(Lp, Li, positions))
    for a in net + sym[:4] + sym[5:-1] + sym[-1]:
        a.flags.writeable = False        # shared between replicates
    return net, sym


def _positions_in(Lp, Li):
    """positions(rows, cols): where entries (rows, cols) of L sit in its values (all must exist)."""
    n = Lp.size - 1
    keys = np.repeat(np.arange(n, dtype=np.int64), np.diff(Lp)) * n + Li   # ascending: CSC, sorted

    def positions(rows, cols):
        wanted = np.asarray(cols, np.int64) * n + rows
        at = np.searchsorted(keys, wanted)
        if wanted.size and not np.array_equal(keys[np.minimum(at, keys.size - 1)], wanted):
            raise RuntimeError("an entry is missing from the pattern of L")
        return at.astype(np.int64)
    return positions


def _padded_rows(K):
    """K by rows as (columns, weights), each (n, widest row), for kernel.rhs's product:
    row i's entries in ascending column order, padded with weight 0 on column i."""
    R = K.tocsr()
    R.sort_indices()
    n = R.shape[0]
    counts = np.diff(R.indptr)
    width = int(counts.max()) if n else 0
    cols = np.repeat(np.arange(n, dtype=np.int64)[:, None], width, axis=1)
    weights = np.zeros((n, width))
    slot = np.arange(R.indices.size) - np.repeat(R.indptr[:-1], counts)
    row = np.repeat(np.arange(n), counts)
    cols[row, slot] = R.indices
    weights[row, slot] = R.data
    return cols, weights


def supernode_analysis(Lp, Li, positions=None):
    """Supernodes of L for kernel.ldl_refactor and kernel.ldl_solve: (start, Rp, Ri, Wpos, Woff).

    A supernode is a run of columns whose patterns below the run's diagonal
    block are one row set R_S (fundamental supernodes: column j joins j - 1
    when j - 1's pattern is {j} plus j's). ``start`` bounds the runs and
    ``Ri[Rp[S]:Rp[S+1]]`` = R_S. Supernode S's update of the later columns
    lands on the entries (R_S[r], R_S[c]), r >= c, of L; ``Wpos[Woff[S]:Woff[S+1]]``
    are their positions in L's values, c by c and r ascending (int32: 4.4 M of
    them at N = 200).
    """
    positions = positions or _positions_in(Lp, Li)
    n = Lp.size - 1
    count = np.diff(Lp)
    joins = np.zeros(n, bool)            # column j continues the supernode of j - 1
    for j in np.nonzero((count[:-1] == count[1:] + 1) & (count[:-1] > 1))[0]:
        # j + 1 joins j when j's pattern below its diagonal is j + 1's (which starts at j + 1)
        if np.array_equal(Li[Lp[j] + 1:Lp[j + 1]], Li[Lp[j + 1]:Lp[j + 2]]):
            joins[j + 1] = True
    start = np.append(np.nonzero(~joins)[0], n)
    last = start[1:] - 1
    nr = count[last] - 1
    Rp = np.append(0, np.cumsum(nr))
    Ri = np.concatenate([Li[Lp[k] + 1:Lp[k + 1]] for k in last]) if n else np.zeros(0, Li.dtype)
    # every (c, r >= c) of every R_S, flattened in the kernel's order
    first = np.repeat(Rp[:-1], nr)                               # R_S's offset, per (S, c)
    c_at = np.arange(Rp[-1]) - first                             # c, per (S, c)
    lengths = np.repeat(nr, nr) - c_at                           # rows r = c .. nr - 1
    at = np.repeat(np.arange(lengths.size), lengths)             # the (S, c) of each entry
    r_at = c_at[at] + np.arange(at.size) - np.repeat(np.cumsum(lengths) - lengths, lengths)
    Wpos = positions(Ri[first[at] + r_at], Ri[first[at] + c_at[at]]).astype(np.int32)
    Woff = np.append(0, np.cumsum(nr * (nr + 1) // 2))
    i64 = np.int64
    return tuple(np.ascontiguousarray(a, i64) for a in (start, Rp, Ri)) + (Wpos, Woff.astype(i64))


METHODS = ("tr-bdf2", "backward-euler", "bdf")
NEWTON_TOL = 0.01                    # Newton's default tolerance, x rtol
# bdf's, at rtol <= 1e-4 (where configs allow bdf). Its f comes from the accepted iterate,
# not from a stage equation, so Newton's error does not enter its error estimate over c
# as it enters TR-BDF2's (which keeps 0.01: at 0.1 rtol its errors grew 4.5x). On five
# 20 x 20 lattices x five first steps at alpha 0.1-3, 0.03 took 8-15 % fewer iterations
# than 0.01 at rtol 1e-4 (11-14 % at 1e-5 and 3e-5) for the same volume errors within
# their spread; 0.1 took 23 % fewer at alpha = 1 but gave 2.5x larger errors at alpha =
# 0.3. At rtol 1e-2, 0.03 moved the count of the delamination test lattice
# (tests/test_stress.py) from 62 to 68 (reference 63). docs/model.md has the rest.
BDF_NEWTON_TOL = 0.03
BDF_NEWTON_TOL_MAX_RTOL = 1e-4


def integrate(model, K, feed, t_end=np.inf, rtol=1e-3, atol=None, dt0=None,
              stall_fraction=1e-3, max_steps=200000, newton_tol=None,
              fixed_dt=None, v0=None, record_every=1, method="tr-bdf2", analysis=None):
    """Integrate the lattice from ``v0`` (default empty) with an implicit method.

    ``analysis``: :func:`symbolic_analysis` of K, if already at hand
    (:func:`lattice_operator` keeps one per lattice). The defaults here (tr-bdf2,
    rtol 1e-3) are the tests' and benchmarks' reference settings; ``blister
    ensemble`` defaults to bdf at rtol 1e-4 (ensemble.DEFAULT_RTOL, docs/model.md).

    ``method``:
      * ``"backward-euler"`` (the paper's scheme, first order): local error
        estimated as dt/2 |f(v_new) - f(v_old)|;
      * ``"tr-bdf2"`` (second order, L-stable; Hosea & Shampine 1996): a
        trapezoidal stage to t + gamma dt and a BDF2 stage to t + dt, both with
        the matrix I - (gamma/2) dt J; the error estimate from the second
        divided difference of f is filtered through that matrix, so stiff
        components are not over-estimated;
      * ``"bdf"`` (variable order 1-5, quasi-constant step: the NDF scheme of
        scipy's solve_ivp BDF, compiled; kernel.integrate_bdf): fewer steps
        than TR-BDF2 at tight tolerances (rtol <= 1e-4; at 1e-4, 2.2x faster
        with 10-18x smaller errors, docs/benchmarks.md). Not A-stable above order
        2; while the sites are on their rising branches (p' > 0), where the
        stiffness lies, K diag(p') is similar to a symmetric matrix and its
        eigenvalues are real, inside every order's stability sector. No
        ``fixed_dt``.
    All solve their stages by chord Newton on the sparse Jacobian
    I - c (K diag(p') + diag(q')) with the Darcy term's dependence on V* as a
    rank-one update (Sherman-Morrison), and keep the error below
    rtol |v| + atol per step, with a PI step controller (bdf: scipy's order
    and step rule; ``fixed_dt`` turns adaptivity off, for the stability
    tests). A step whose Newton iteration fails, or that makes a volume
    negative, is cut by 4 and retried, never accepted. Newton stops when its
    estimated error is below ``newton_tol`` (1 + max |v|) at every site, and
    below 30 ``newton_tol`` (|v_i| + atol/rtol) at site i (kernel.NEWTON_SITE_CAP;
    with the default ``NEWTON_TOL`` rtol, 0.3 of the error test's tolerance; bdf at
    rtol <= 1e-4: ``BDF_NEWTON_TOL`` rtol, 0.9 of it). The loops run compiled
    (kernel.integrate_loop, kernel.integrate_bdf).

    Stops at ``t_end``, or (Darcy feed) when the gel's total influx has fallen
    below ``stall_fraction`` of its peak: the gel no longer drives flow.
    """
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}")
    if method == "bdf" and fixed_dt:
        raise ValueError("bdf chooses its own steps and orders: use tr-bdf2 or backward-euler "
                         "for fixed_dt")
    kernel = _kernel()
    atol = 0.1 * rtol if atol is None else atol              # volumes are O(1) in V_c
    if newton_tol is None:
        loose = method == "bdf" and rtol <= BDF_NEWTON_TOL_MAX_RTOL
        newton_tol = (BDF_NEWTON_TOL if loose else NEWTON_TOL) * rtol
    n = K.shape[0]
    v = np.zeros(n) if v0 is None else np.array(v0, float)
    neck = np.ones(n)
    net, work = factor_workspace(K, analysis)
    records = max_steps // max(record_every, 1) + 2
    hist = np.empty(records), np.empty(records), np.empty(records, np.int64), np.empty(records)
    counters = np.zeros(5, np.int64)
    crit = np.ascontiguousarray(model.critical_volume(), float)
    if method == "bdf":
        outcome, t, steps, rejected, given, kept = kernel.integrate_bdf(
            v, neck, crit, float(t_end), float(rtol), float(atol), float(newton_tol),
            float(dt0 or 0.0), float(stall_fraction), int(max_steps), int(record_every),
            model.kernel_args, net, feed.kernel_args, work, *hist, counters)
    else:
        outcome, t, steps, rejected, given, kept = kernel.integrate_loop(
            v, neck, crit, float(t_end), float(rtol), float(atol), float(newton_tol),
            float(fixed_dt or dt0 or 0.0), bool(fixed_dt), float(stall_fraction), int(max_steps),
            int(record_every), 1 if method == "backward-euler" else 2,
            model.kernel_args, net, feed.kernel_args, work, *hist, counters)
    if outcome == kernel.FIXED_STEP_FAILED:
        raise ConvergenceError(f"{method}: Newton failed at t={t:.4g} with the fixed step "
                               f"{fixed_dt:g}; use an adaptive step")
    if outcome == kernel.STEP_UNDERFLOW:
        raise ConvergenceError(f"{method}: step size underflow at t={t:.6g}")
    if outcome == kernel.TOO_MANY_STEPS:
        raise ConvergenceError(f"lattice integration did not finish in {max_steps} steps "
                               f"(t={t:.4g} of {t_end:.4g})")
    history = {k: x[:kept].copy() for k, x in zip(("t", "V_star", "n_inflated", "injected"), hist)}
    why = {"newton": int(counters[2]), "negative": int(counters[3]), "error": int(counters[4])}
    return Result(v, neck, t, steps, rejected, int(counters[0]), int(counters[1]), given, history, why)


def warm_up():
    """Compile (or load from numba's on-disk cache) every kernel specialisation the
    integrator uses: both feeds and both methods on a 2 x 2 lattice. `make venv`
    runs it once, so the first real run does not pay the ~8 s of compilation."""
    from .master import build_master_curve
    curve = build_master_curve(np.geomspace(1e-3, 8.0, 40))
    model = SiteModel(curve, curve.v_at_max, curve.p_max, np.inf, np.array([0.9, 1.0, 1.1, 1.2]))
    K = neighbour_matrix(2)
    gel_terms = (10.0, 1e6, 1.4e8, 0.5, 0.0, 1e6)
    for feed in (Feed(alpha=1.0), Feed(k=0.5, vc_over_vs=0.01, gel=gel_terms)):
        for method in METHODS:
            integrate(model, K, feed, t_end=1.0, method=method)
