"""The iterative solve: MINRES on the symmetrised Newton matrix, preconditioned by
its rows' absolute sums, with K applied as the periodic lattice stencil."""
import numpy as np
from numba import njit

# The iterative solve (a workspace without L: network.iterative_analysis): MINRES on the
# same symmetric D (I - c J), preconditioned by its rows' absolute sums. The Newton
# matrices are well conditioned (c times the largest column sum of |K| times the largest
# |p'| stayed below ~20 in the alpha and Darcy runs measured: the step follows the
# fastest site), so about ten iterations reach this relative residual whatever N, and a
# solve then costs O(n) with no factorisation.
KRYLOV_VECTORS = 8                   # MINRES's work vectors (in lu's Lx)
KRYLOV_RTOL = 1e-6                  # relative preconditioned residual: below Newton's tolerances
KRYLOV_MAX_ITER = 500


@njit(cache=True)
def krylov_setup(c, dq, net, d, diag_part, minv):
    """The iterative solve's matrix S = D (I - c K D - c diag(dq)), D = diag(d), kept as
    ``diag_part`` = d (1 - c dq) (S x = diag_part x - c d (K (d x))), and its
    preconditioner: ``minv`` = 1 / (sum_j |S_ij|). False if a row is zero or not finite."""
    cols, weights = net[3], net[4]
    n, width = cols.shape
    for i in range(n):
        kd = 0.0                                             # K_ii (stored at column i)
        off = 0.0                                            # sum_j!=i |K_ij d_j|
        for k in range(width):
            j = cols[i, k]
            if j == i:
                kd += weights[i, k]
            else:
                off += abs(weights[i, k] * d[j])
        diag_part[i] = d[i] * (1.0 - c * dq[i])
        m = abs(diag_part[i] - c * d[i] * d[i] * kd) + c * abs(d[i]) * off
        if not (m > 0.0 and np.isfinite(m)):
            return False
        minv[i] = 1.0 / m
    return True


@njit(cache=True)
def krylov_solve(c, net, d, diag_part, minv, r, out, work, memory, side):
    """out = x with D (I - c K D - c diag(dq)) x = D r (krylov_setup), by preconditioned
    MINRES (Paige & Saunders 1975, as scipy.sparse.linalg.minres; symmetric, indefinite
    where p' < 0), from x = 0, until the preconditioned residual is KRYLOV_RTOL of the
    right-hand side's. ``r`` is read before ``out`` is written (they may be one array);
    ``work`` holds KRYLOV_VECTORS vectors. Adds its iterations to memory[3]; False if it
    did not converge in KRYLOV_MAX_ITER. ``side`` > 0: K is the periodic side x side
    lattice's (network.neighbour_matrix, side >= 3), and K u is taken as its stencil,
    reading only u (nearly three times faster than the rows' gathers at N = 400)."""
    cols, weights = net[3], net[4]
    n, width = cols.shape
    w_side, w_diag, w_self = 0.0, 0.0, 0.0
    if side > 0:                                             # the stencil's weights, from row 0
        for k in range(width):
            j = cols[0, k]
            if j == 0:
                w_self += weights[0, k]
            elif j == 1:
                w_side += weights[0, k]
            elif j == side + 1:
                w_diag += weights[0, k]
    Z = work[:KRYLOV_VECTORS * n].reshape(KRYLOV_VECTORS, n)
    x, v, u = Z[0], Z[1], Z[2]
    ia, ib, ic = 3, 4, 5                                     # r1, r2, y: three rotating buffers
    wa, wb = 6, 7                                            # the last two w's: latest, older
    beta1 = 0.0
    for i in range(n):
        b = d[i] * r[i]
        Z[ia, i] = b
        Z[ib, i] = b
        y = minv[i] * b
        Z[ic, i] = y
        beta1 += b * y
        x[i] = 0.0
        Z[wa, i] = 0.0
        Z[wb, i] = 0.0
    if beta1 == 0.0:
        out[:] = 0.0
        return True
    beta1 = np.sqrt(beta1)
    oldb, beta, dbar, epsln, phibar = 0.0, beta1, 0.0, 0.0, beta1
    cs, sn = -1.0, 0.0
    eps = 2.220446049250313e-16
    converged = False
    for itn in range(1, KRYLOV_MAX_ITER + 1):
        s = 1.0 / beta
        y = Z[ic]
        for i in range(n):
            v[i] = s * y[i]
            u[i] = d[i] * v[i]
        r1, r2 = Z[ia], Z[ib]
        back = beta / oldb if itn >= 2 else 0.0
        alfa = 0.0                                           # y = S v - (beta/oldb) r1
        if side > 0:                                         # K u as the lattice's stencil
            for a in range(side):
                up = (a - 1 + side) % side * side
                down = (a + 1) % side * side
                here = a * side
                for b in range(side):
                    left = b - 1 if b > 0 else side - 1
                    right = b + 1 if b < side - 1 else 0
                    i = here + b
                    acc = (w_side * (u[up + b] + u[down + b] + u[here + left] + u[here + right])
                           + w_diag * (u[up + left] + u[up + right] + u[down + left] + u[down + right])
                           + w_self * u[i])
                    yi = diag_part[i] * v[i] - c * d[i] * acc - back * r1[i]
                    y[i] = yi
                    alfa += v[i] * yi
        else:
            for i in range(n):
                acc = 0.0
                for k in range(width):
                    acc += weights[i, k] * u[cols[i, k]]
                yi = diag_part[i] * v[i] - c * d[i] * acc - back * r1[i]
                y[i] = yi
                alfa += v[i] * yi
        # new r2 = y - (alfa/beta) r2 (in y's buffer); new y = M^-1 r2 (in r1's buffer)
        a_b = alfa / beta
        bb = 0.0
        for i in range(n):
            t = y[i] - a_b * r2[i]
            y[i] = t
            z = minv[i] * t
            r1[i] = z
            bb += t * z
        ia, ib, ic = ib, ic, ia                              # r1 <- r2, r2 <- y, y <- (new)
        oldb = beta
        if bb < 0.0:
            return False                                     # not symmetric positive: cannot happen
        beta = np.sqrt(bb)
        oldeps = epsln
        delta = cs * dbar + sn * alfa
        gbar = sn * dbar - cs * alfa
        epsln = sn * beta
        dbar = -cs * beta
        gamma = max(np.sqrt(gbar * gbar + beta * beta), eps)
        cs = gbar / gamma
        sn = beta / gamma
        phi = cs * phibar
        phibar = sn * phibar
        inv = 1.0 / gamma
        w, w_older = Z[wa], Z[wb]
        for i in range(n):                                   # the new w over the older one
            t = (v[i] - oldeps * w_older[i] - delta * w[i]) * inv
            w_older[i] = t
            x[i] += phi * t
        wa, wb = wb, wa
        if phibar <= KRYLOV_RTOL * beta1:
            converged = True
            memory[3] += itn
            break
    if not converged:
        memory[3] += KRYLOV_MAX_ITER
        return False
    out[:] = x
    return True
