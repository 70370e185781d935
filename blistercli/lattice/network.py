"""The network of eq. 7: an N x N periodic lattice of defects, 8 neighbours each.

:class:`Lattice` is the ``lattice`` config section, resolved; :func:`neighbour_matrix`
its weighted Laplacian K, and :func:`symbolic_analysis` everything about K's
Jacobians that does not change during a run (the ordering, the pattern of L and
its supernodes), shared, read-only, by every replicate. :func:`cached_analysis`
keeps it in memory and in the user's cache folder, so a run needs neither
scipy.sparse (a quarter of a second to import) nor SuperLU once a lattice of that
size has been analysed on the machine.
"""
import functools
from dataclasses import dataclass

import numpy as np

SQRT2 = np.sqrt(2.0)
DIAGONALS = {"paper": 1.0, "geometric": 1.0 / SQRT2}


@dataclass(frozen=True)
class Lattice:
    """The ``lattice`` config section, resolved.

    Parameters
    ----------
    sites : int           N, for an N x N lattice [-]
    spacing_m : float     defect spacing l [m]
    diagonal : str        "paper" (all 8 neighbours at l) or "geometric" (diagonals at sqrt(2) l)
    defect_spread : float standard deviation of R/R0 [-]
    """

    sites: int
    spacing_m: float
    diagonal: str = "paper"
    defect_spread: float = 0.1

    @property
    def n_sites(self):
        return self.sites * self.sites

    @property
    def diagonal_weight(self):
        return DIAGONALS[self.diagonal]

    @property
    def area_mm2(self):
        """The lattice's area, sites x spacing squared [mm^2]."""
        return (self.sites * self.spacing_m * 1e3) ** 2

    @property
    def area_per_site_m2(self):
        return self.spacing_m**2

    def analysis(self, linear_solver="direct"):
        """What the kernels need to solve with K: symbolic_analysis(K) from memory, the
        cache folder, or SuperLU (cached_analysis); iterative_analysis(K) for
        ``linear_solver`` "iterative" (or "auto" on a large lattice: linear_solver_for)."""
        if linear_solver_for(self.n_sites, linear_solver) == "iterative":
            return cached_iterative_analysis(self.sites, self.diagonal_weight)
        return cached_analysis(self.sites, self.diagonal_weight)


@dataclass(frozen=True, kw_only=True)
class LatticeAnalysis:
    """What the kernels need to solve with K, computed once per lattice and shared,
    read-only, by every replicate: K for the kernels (``net``: kernels.records.Net's
    arrays), K's rows, columns and lower-triangle entries with their places in L, K's
    largest column sum, L's pattern (empty for the iterative solve), the ordering, and
    L's supernodes (start, Rp, Ri, Wpos, Woff: :func:`supernode_analysis`)."""

    net: tuple
    Krow: np.ndarray
    Kcol: np.ndarray
    Klow: np.ndarray
    Kpos: np.ndarray
    kmax: float
    Lp: np.ndarray
    Li: np.ndarray
    perm: np.ndarray
    supernodes: tuple

    @property
    def n_sites(self):
        return self.net[0].size - 1

    @property
    def iterative(self):
        """No L: the MINRES solve of iterative_analysis."""
        return self.Lp.size == 0

    def arrays(self):
        """Every array it holds, in a fixed order."""
        return (*self.net, self.Krow, self.Kcol, self.Klow, self.Kpos, self.Lp, self.Li, self.perm, *self.supernodes)

    def frozen(self):
        """Itself, with every array made read-only (shared between replicates)."""
        for a in self.arrays():
            a.flags.writeable = False
        return self


def neighbour_matrix(n_side, diagonal_weight=1.0):
    """Sparse symmetric weighted Laplacian K, (K p)_I = sum_J w_IJ (p_J - p_I).

    Periodic N x N lattice, 8 neighbours. Rows sum to zero, so the network
    conserves water exactly. For N = 2 a neighbour appears twice across the
    periodic boundary; the weights then add up, as the two paths do.
    """
    import scipy.sparse as sp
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
    import scipy.sparse as sp
    return sp.csc_matrix(np.array([[-weight, weight], [weight, -weight]]))


def factor_workspace(K, analysis=None):
    """Everything kernels.linear.factor and .solve need for I - c (K diag(dp) + diag(dq)):
    (net, lu) with fresh numeric arrays; ``analysis``: the :class:`LatticeAnalysis` of K
    (default: :func:`symbolic_analysis` (K)).
    """
    a = analysis or symbolic_analysis(K)
    n = a.perm.size
    if not a.iterative:
        values = np.zeros(a.Li.size)     # L's
    else:                                # iterative (iterative_analysis): MINRES's vectors
        from blistercli.lattice.kernels.krylov import KRYLOV_VECTORS
        values = np.zeros(KRYLOV_VECTORS * n)
    from blistercli.lattice.kernels.records import Net, Supernodes, Workspace
    lu = Workspace(a.Krow, a.Kcol, a.Klow, a.Kpos, a.kmax, a.Lp, a.Li, values, pivots=np.zeros(n), scale=np.zeros(n),
                   perm=a.perm, w=np.zeros(n), work=np.zeros(n), sn=Supernodes(*a.supernodes, acc=np.zeros(n)),
                   memory=np.array([0.0, 1.0, 0.0, 0.0]))
    return Net(*a.net), lu


def iterative_analysis(K, side=0):
    """What kernels.linear.factor and .solve need to solve by MINRES instead of L Delta L^T
    (kernels.krylov.krylov_solve): K as kernel arrays, and no L (an empty pattern marks the
    mode). No SuperLU, and memory O(n): for large lattices (linear_solver_for).
    ``side`` (>= 3): K is neighbour_matrix(side, ...), whose products the solve takes as
    a stencil."""
    K, col, net, kmax = _kernel_form(K)
    n = K.shape[0]
    i64 = np.int64
    none = np.zeros(0, i64)
    if side and (side < 3 or side * side != n):
        raise ValueError(f"a stencil needs a side of 3 or more with side^2 = {n} sites")
    # Krow: [the stencil's side, 0 for none] (the direct solver's K rows are not needed);
    # read-only as symbolic_analysis's are: the same array types, so the kernels compiled
    # for the direct solver serve this one too (no second specialisation to load)
    return LatticeAnalysis(net=net, Krow=np.array([side], i64), Kcol=none, Klow=none, Kpos=none, kmax=kmax,
                           Lp=none, Li=none, perm=np.arange(n, dtype=i64),
                           supernodes=(none, none, none, np.zeros(0, np.int32), none)).frozen()


# From this many sites up, linear_solver "auto" solves iteratively: from about here it is
# at least as fast, faster the larger the lattice, and needs a fraction of the memory
# (docs/benchmarks.md, "Cost against lattice size"); below, the direct solve (exact, the
# tests' reference) costs no more
ITERATIVE_MIN_SITES = 10000
LINEAR_SOLVERS = ("auto", "direct", "iterative")


def linear_solver_for(n_sites, linear_solver="auto"):
    """"direct" or "iterative" for a lattice of ``n_sites``; "auto" picks by size."""
    if linear_solver not in LINEAR_SOLVERS:
        raise ValueError(f"unknown linear solver {linear_solver!r}")
    if linear_solver == "auto":
        return "iterative" if n_sites >= ITERATIVE_MIN_SITES else "direct"
    return linear_solver


def symbolic_analysis(K):
    """The :class:`LatticeAnalysis` of K: K as kernel arrays, and the ordering and the
    pattern of L for its Jacobians (read-only).

    The pattern never changes, so SuperLU runs once, on a diagonally dominant
    matrix of that pattern, for the ordering (MMD on A + A^T) and the pattern
    of L; every factorisation after that is a compiled numeric L Delta L^T of
    the symmetrised Jacobian on that pattern (kernels.linear.factor), with the diagonal
    pivots that SuperLU's ``diag_pivot_thresh=0`` takes. K must be symmetric.
    """
    import scipy.sparse as sp
    from scipy.sparse.linalg import splu
    K, col, net, kmax = _kernel_form(K)
    n = K.shape[0]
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
    return LatticeAnalysis(net=net, Krow=K.indices.astype(i64), Kcol=col.astype(i64), Klow=lower.astype(i64),
                           Kpos=positions(rows[lower], cols[lower]), kmax=kmax, Lp=Lp, Li=Li, perm=perm,
                           supernodes=supernode_analysis(Lp, Li, positions)).frozen()


def _kernel_form(K):
    """(K as sorted CSC, the column of each entry, ``net`` for the kernels, kmax): what
    both solvers' analyses need. K must be symmetric."""
    K = K.tocsc()
    K.sort_indices()
    n = K.shape[0]
    if K.nnz and abs(K - K.T).max() > 0.0:
        raise ValueError("the neighbour matrix K must be symmetric (kernel.factor relies on it)")
    col = np.repeat(np.arange(n), np.diff(K.indptr))             # column of each entry
    i64 = np.int64                       # one index type: one compiled specialisation
    net = (K.indptr.astype(i64), K.indices.astype(i64), np.ascontiguousarray(K.data, float),
           *_padded_rows(K))
    # the largest column sum of |K|: kernel.factor's floor on the slopes is relative to it
    kmax = float(max(np.bincount(col, weights=np.abs(K.data), minlength=n).max(initial=0.0), 1e-300))
    return K, col, net, kmax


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




_ANALYSES = {}
# beyond this size the analysis is recomputed per run rather than kept on disk (N = 200:
# 57 MB; N = 400: 250 MB, mostly the supernodes' update positions)
CACHE_MAX_BYTES = 64 * 2**20
_NET = ("indptr", "indices", "data", "row_cols", "row_weights")
_SYM = ("Krow", "Kcol", "Klow", "Kpos", "kmax", "Lp", "Li", "perm")
_SN = ("start", "Rp", "Ri", "Wpos", "Woff")


def _check_analysis(n_sites):
    def check(arrays):
        from blistercli.store.cache import require
        require(arrays, [f"net_{k}" for k in _NET] + [f"sym_{k}" for k in _SYM] + [f"sn_{k}" for k in _SN])
        for name in ("net_indptr", "sym_Lp"):
            if arrays[name].shape != (n_sites + 1,):
                raise ValueError(f"{name} is not of a lattice of {n_sites} sites")
        if not np.array_equal(np.sort(arrays["sym_perm"]), np.arange(n_sites)):
            raise ValueError(f"sym_perm is not a permutation of {n_sites} sites")
    return check


def cached_analysis(n_side, diagonal_weight=1.0, cache_dir=None):
    """symbolic_analysis(neighbour_matrix(n_side, diagonal_weight)): from memory, from
    the user's cache folder (a .npz stamped with the lattice it analyses and checked
    against it when read), or computed (and kept there when under CACHE_MAX_BYTES)."""
    from pathlib import Path

    from blistercli.store import cache
    key = (int(n_side), float(diagonal_weight))
    if key in _ANALYSES:
        return _ANALYSES[key]
    inputs = {"n_side": key[0], "diagonal_weight": key[1]}
    path = Path(cache_dir or cache.cache_dir()) / f"lattice-{n_side}-{diagonal_weight:.17g}.npz"
    z = cache.read_arrays(path, "lattice-analysis", inputs, _check_analysis(key[0] ** 2))
    if z is not None:
        fields = {k: float(z["sym_kmax"]) if k == "kmax" else z[f"sym_{k}"] for k in _SYM}
        analysis = LatticeAnalysis(net=tuple(z[f"net_{k}"] for k in _NET), supernodes=tuple(z[f"sn_{k}"] for k in _SN),
                                   **fields).frozen()
    else:
        analysis = symbolic_analysis(neighbour_matrix(n_side, diagonal_weight))
        arrays = {f"net_{k}": a for k, a in zip(_NET, analysis.net)}
        arrays.update({f"sym_{k}": getattr(analysis, k) for k in _SYM})
        arrays.update({f"sn_{k}": a for k, a in zip(_SN, analysis.supernodes)})
        if sum(np.asarray(a).nbytes for a in arrays.values()) <= CACHE_MAX_BYTES:
            try:
                cache.write_arrays(path, "lattice-analysis", inputs, arrays)
            except OSError:
                pass                       # a read-only cache only costs the analysis again
    _ANALYSES[key] = analysis
    return analysis


@functools.lru_cache(maxsize=8)
def cached_iterative_analysis(n_side, diagonal_weight=1.0):
    """iterative_analysis(neighbour_matrix(n_side, diagonal_weight)), once per process
    (cheap: not kept on disk)."""
    return iterative_analysis(neighbour_matrix(n_side, diagonal_weight), n_side if n_side >= 3 else 0)
