"""The supernodal L Delta L^T of the symmetrised Newton matrix: numeric
refactorisation on the pattern network.symbolic_analysis found, and the solves."""
import numpy as np
from numba import njit


@njit(cache=True, error_model="numpy")
def ldl_refactor(Lp, Lx, pivots, start, Rp, Wpos, Woff, acc_work):
    """Numeric L Delta L^T of the permuted symmetric matrix held in ``Lx`` (its lower
    triangle on L's pattern, network.symbolic_analysis), in place: right-looking by
    supernodes, no pivoting.

    Per supernode S (columns start[S]:start[S+1], rows R_S = ``Ri[Rp[S]:Rp[S+1]]``
    below its diagonal block): a dense right-looking L Delta L^T of its columns, each a
    contiguous column of Lx; then its update L[R_S, S] Delta_S L[R_S, S]^T of the
    columns R_S, column by column as contiguous axpys into ``acc_work`` and one
    scattered subtraction per entry, at the positions ``Wpos[Woff[S]:Woff[S+1]]``
    (column R_S[c], rows R_S[c:], c = 0, 1, ...) found once per lattice. Only the
    lower triangle is computed, and no work vector is gathered per column.
    L's unit diagonal is written to Lx, Delta to ``pivots``. Returns False on a
    zero or non-finite pivot.
    """
    for S in range(start.size - 1):
        s0, s1 = start[S], start[S + 1]
        nr = Rp[S + 1] - Rp[S]
        for k in range(s0, s1):
            ck = Lp[k]
            dk = Lx[ck]
            if dk == 0.0 or not np.isfinite(dk):
                return False
            pivots[k] = dk
            inv = 1.0 / dk
            for j in range(k + 1, s1):                       # the supernode's later columns:
                f = Lx[ck + j - k] * inv                     # column j's rows are column k's
                cj = Lp[j]                                   # from row j on
                dst = Lx[cj:Lp[j + 1]]
                src = Lx[ck + j - k:ck + j - k + dst.size]
                for i in range(dst.size):
                    dst[i] -= f * src[i]
            Lx[ck] = 1.0
            col = Lx[ck + 1:Lp[k + 1]]
            for i in range(col.size):
                col[i] *= inv
        at = Woff[S]
        for c in range(nr):                                  # column R_S[c], rows R_S[c:]
            m = nr - c
            acc = acc_work[:m]
            acc[:] = 0.0
            for k in range(s0, s1):
                off = Lp[k] + s1 - k + c                     # L[R_S[c], k], then the rows below
                uk = Lx[off] * pivots[k]
                ls = Lx[off:off + m]
                for r in range(m):
                    acc[r] += ls[r] * uk
            for r in range(m):
                Lx[Wpos[at + r]] -= acc[r]
            at += m
    return True


@njit(cache=True, error_model="numpy")
def ldl_solve(Lp, Lx, pivots, perm, scale, start, Rp, Ri, b, out, work, acc_work):
    """out = x with (L Delta L^T) P x = P (scale b) for the factors of :func:`ldl_refactor`
    (P = ``perm`` as SuperLU's perm_c), by supernodes: forward, L[R_S, S] as contiguous
    axpys with one scatter per row of R_S; backward, L^T as dots over the same
    contiguous columns with R_S gathered once. ``b`` is read before ``out`` is
    written, so they may be one array."""
    n = b.size
    nsn = start.size - 1
    for i in range(n):
        work[perm[i]] = b[i] * scale[i]
    for S in range(nsn):                                     # L z = P (scale b)
        s0, s1 = start[S], start[S + 1]
        for k in range(s0, s1 - 1):                          # the block's own triangle
            zk = work[k]
            zs = work[k + 1:s1]
            ls = Lx[Lp[k] + 1:Lp[k] + s1 - k]
            for i in range(zs.size):
                zs[i] -= ls[i] * zk
        r0 = Rp[S]
        nr = Rp[S + 1] - r0
        if s1 - s0 == 1:                                     # a single column: scatter directly
            zk = work[s0]
            if zk != 0.0:
                base = Lp[s0] + 1
                for r in range(nr):
                    work[Ri[r0 + r]] -= Lx[base + r] * zk
            continue
        acc = acc_work[:nr]
        acc[:] = 0.0
        for k in range(s0, s1):                              # L[R_S, k] is contiguous in Lx
            zk = work[k]
            ls = Lx[Lp[k] + s1 - k:Lp[k + 1]]
            for r in range(nr):
                acc[r] += ls[r] * zk
        for r in range(nr):
            work[Ri[r0 + r]] -= acc[r]
    for i in range(n):
        work[i] /= pivots[i]
    for S in range(nsn - 1, -1, -1):                         # L^T w = Delta^-1 z
        s0, s1 = start[S], start[S + 1]
        r0 = Rp[S]
        nr = Rp[S + 1] - r0
        g = acc_work[:nr]
        for r in range(nr):
            g[r] = work[Ri[r0 + r]]
        for j in range(s1 - 1, s0 - 1, -1):
            row = Lx[Lp[j] + s1 - j:Lp[j + 1]]              # L[R_S, j] . w[R_S], in four sums
            a0 = 0.0
            a1 = 0.0
            a2 = 0.0
            a3 = 0.0
            r = 0
            while r + 3 < nr:
                a0 += row[r] * g[r]
                a1 += row[r + 1] * g[r + 1]
                a2 += row[r + 2] * g[r + 2]
                a3 += row[r + 3] * g[r + 3]
                r += 4
            while r < nr:
                a0 += row[r] * g[r]
                r += 1
            tri = Lx[Lp[j] + 1:Lp[j] + s1 - j]              # the block's own triangle
            ws = work[j + 1:s1]
            b0 = 0.0
            for i in range(tri.size):
                b0 += tri[i] * ws[i]
            work[j] -= (a0 + a1) + (a2 + a3) + b0
    for i in range(n):
        out[i] = work[perm[i]]
