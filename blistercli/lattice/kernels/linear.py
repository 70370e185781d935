"""The Newton matrix I - c J, factorised (direct: ldl) or kept for MINRES (iterative:
krylov), and its solves with the gel's rank-one coupling (Sherman-Morrison).

``lu`` = (K's rows and columns, its entries in the lower triangle and their places in
L, K's largest column sum, L's pattern and values, the pivots, the row scaling, the
ordering, w = A^-1 1, a work vector, the supernodes of L, memory) with memory =
[factorised c (0: none), Newton's last eta, 1 if w = A^-1 1 is solved for, MINRES
iterations so far]. Without L (an empty pattern) the solves are iterative: Lx then
holds MINRES's vectors and K's rows hold the stencil's side.
"""
from numba import njit

from blistercli.lattice.kernels.krylov import krylov_setup, krylov_solve
from blistercli.lattice.kernels.ldl import ldl_refactor, ldl_solve

# A slope below this, over c times the largest column sum of |K|, is taken as that in the
# factorised matrix (its sign kept): the row scaling by diag(p') must not vanish, and
# the iteration matrix then differs from I - c J by at most this
SLOPE_FLOOR = 1e-12


@njit(cache=True)
def factor(c, dp, dq, net, lu):
    """Factorise I - c (K diag(dp) + diag(dq)) into ``lu`` (see :func:`solve`); False if singular.

    K is symmetric (network.symbolic_analysis checks it), so with D = diag(dp)
    D (I - c K D - c diag(dq)) = D - c D K D - c D diag(dq)
    is symmetric too: it is factorised as L Delta L^T (:func:`ldl_refactor`), and a
    solve scales its right-hand side by D. Without pivoting the pivots are the
    LU's of I - c J times the slopes, so the stability is the LU's; a slope of
    exactly zero (an empty lattice) would zero a row, hence SLOPE_FLOOR.
    """
    Kx = net[2]
    Krow, Kcol, Klow, Kpos, kmax, Lp, Li, Lx, pivots, scale, perm, w, work, sn, memory = lu
    floor = SLOPE_FLOOR / (c * kmax)
    for i in range(dp.size):
        a = dp[i]
        if abs(a) < floor:
            a = floor if a >= 0.0 else -floor
        scale[i] = a
    if Lp.size == 0:                                         # iterative: keep the matrix, not factors
        ok = krylov_setup(c, dq, net, scale, pivots, work)
    else:
        Lx[:] = 0.0
        for q in range(Klow.size):                           # D - c D K D - c D diag(dq), lower
            t = Klow[q]
            Lx[Kpos[q]] -= c * Kx[t] * scale[Krow[t]] * scale[Kcol[t]]
        for i in range(dq.size):
            Lx[Lp[perm[i]]] += scale[i] * (1.0 - c * dq[i])
        start, Rp, Ri, Wpos, Woff, acc = sn
        ok = ldl_refactor(Lp, Lx, pivots, start, Rp, Wpos, Woff, acc)
    if not ok:
        memory[0] = 0.0
        return False
    memory[0] = c
    memory[2] = 0.0                                          # w = A^-1 1 not yet solved for
    return True


@njit(cache=True)
def solve(lu, s, r, out, net):
    """out = (I - c J)^-1 r with J's rank-one gel coupling s 1 1^T (Sherman-Morrison).
    False if the iterative solve did not converge (a direct one always does)."""
    Krow, Kcol, Klow, Kpos, kmax, Lp, Li, Lx, pivots, scale, perm, w, work, sn, memory = lu
    start, Rp, Ri, Wpos, Woff, acc = sn
    iterative = Lp.size == 0
    if iterative:
        if not krylov_solve(memory[0], net, scale, pivots, work, r, out, Lx, memory, Krow[0]):
            return False
    else:
        ldl_solve(Lp, Lx, pivots, perm, scale, start, Rp, Ri, r, out, work, acc)
    if s != 0.0:
        if memory[2] == 0.0:                                 # once per factorisation, and only
            for i in range(w.size):                          # with a gel coupling (Darcy feed)
                w[i] = 1.0
            if iterative:
                if not krylov_solve(memory[0], net, scale, pivots, work, w, w, Lx, memory, Krow[0]):
                    return False
            else:
                ldl_solve(Lp, Lx, pivots, perm, scale, start, Rp, Ri, w, w, work, acc)
            memory[2] = 1.0
        a = -memory[0] * s                                    # u = a w solves A u = -c s 1
        sx = 0.0
        sw = 0.0
        for i in range(out.size):
            sx += out[i]
            sw += w[i]
        coef = a * sx / (1.0 + a * sw)
        for i in range(out.size):
            out[i] -= coef * w[i]
    return True
