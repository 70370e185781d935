"""Compiled inner loops of the lattice (numba): the master-curve lookup, site
pressures, the right-hand side of eqs. 7-9, a numeric L Delta L^T factorisation of
the symmetrised Jacobian and its triangular solves, chord Newton, the TR-BDF2 /
backward-Euler time loop and a variable-order BDF time loop.

Why compiled: a 20 x 20 replicate takes about 10^3 Newton iterations on 400
unknowns; in numpy each iteration is some twenty array calls whose overhead
dominates, here it is one right-hand side and one pair of triangular solves.
SuperLU runs once per lattice, for the ordering and the pattern of L
(network.symbolic_analysis); the numbers are factorised here, by supernodes,
which is faster than SuperLU's own numeric LU (docs/dev/performance-notes.md).

Arguments come grouped as tuples (integrate.py and network.py build them):
``site`` = (v_c / r^3, 1 / (r p_c) per site, v_d, s0, h, coef, k_hi),
``net`` = K as CSC (indptr, indices, data) and as padded rows (columns,
weights), ``feed`` = (alpha, k, vc_over_vs, J_s, elastic,
osmotic, chi0, chi1, P_c), ``lu`` = (K's rows and columns, its entries in the
lower triangle and their places in L, K's largest column sum, L's pattern and
values, the pivots, the row scaling, the ordering, w = A^-1 1, a work vector,
the supernodes of L (:func:`ldl_refactor`), memory) with memory =
[factorised c (0: none), Newton's last eta, 1 if w = A^-1 1 is solved for, MINRES
iterations so far]. Without L (an empty pattern) the solves are iterative
(:func:`krylov_solve`): Lx then holds MINRES's vectors and K's rows hold the stencil's
side. Every function is a plain
function of its arguments (no global state) and writes into arrays it is
given; ``cache=True`` keeps the compiled code on disk, so only the first run
on a machine compiles (the ensemble runner warms it before its workers start,
integrate.warm_up).
"""
import numpy as np
from numba import njit


# fdlibm's log and exp (e_log.c, e_exp.c: under 1 ulp), written branch-free on bit
# patterns so that a loop over sites vectorises; libm's, called once per site, cannot
# (llvmlite has no vector math library here). 1.5 2^52 added to a small integer k gives
# a double whose low bits are k: int <-> float without a conversion AVX2 lacks.
LN2_HI, LN2_LO = 6.93147180369123816490e-01, 1.90821492927058770002e-10
INV_LN2 = 1.44269504088896338700e+00
LOG_C = (6.666666666666735130e-01, 3.999999999940941908e-01, 2.857142874366239149e-01,
         2.222219843214978396e-01, 1.818357216161805012e-01, 1.531383769920937332e-01,
         1.479819860511658591e-01)
EXP_C = (1.66666666666666019037e-01, -2.77777777770155933842e-03, 6.61375632143793436117e-05,
         -1.65339022054652515390e-06, 4.13813679705723846039e-08)
_SQRT_HALF_BITS = np.int64(0x3fe6a09e00000000)       # mantissas reduced to [sqrt(1/2), sqrt(2))
_ROUND = 6755399441055744.0                          # 1.5 2^52
_ROUND_BITS = np.int64(0x4338000000000000)
EXP_FLOOR = -708.0                                   # exp(x) = 0 below: 2^k stays a normal number
EXP_CEILING = 709.0                                  # exp(x) = inf above (a true overflow only past 709.78)


# error_model="numpy": no zero-division check, which would keep the divisions scalar
@njit(cache=True, error_model="numpy")
def vector_log(x, out, scratch):
    """out = log(x) for positive normal x (``out`` may be ``x``; ``scratch``: n floats)."""
    xb, ob, kb = x.view(np.int64), out.view(np.int64), scratch.view(np.int64)
    L1, L2, L3, L4, L5, L6, L7 = LOG_C
    for i in range(x.size):                              # x = 2^k m, m in [sqrt(1/2), sqrt(2))
        b = xb[i]
        k = (b - _SQRT_HALF_BITS) >> 52
        kb[i] = k + _ROUND_BITS
        ob[i] = b - (k << 52)
    for i in range(x.size):
        f = out[i] - 1.0
        dk = scratch[i] - _ROUND
        hfsq = 0.5 * f * f
        s = f / (2.0 + f)
        z = s * s
        w = z * z
        R = z * (L1 + w * (L3 + w * (L5 + w * L7))) + w * (L2 + w * (L4 + w * L6))
        out[i] = s * (hfsq + R) + dk * LN2_LO - hfsq + f + dk * LN2_HI


@njit(cache=True, error_model="numpy")
def vector_exp(x, out, scratch):
    """out = exp(x) for x <= EXP_CEILING, 0 below EXP_FLOOR and inf above the ceiling
    (``out`` may be ``x``)."""
    ob, kb = out.view(np.int64), scratch.view(np.int64)
    P1, P2, P3, P4, P5 = EXP_C
    for i in range(x.size):                              # x = k ln2 + r, |r| <= ln2 / 2
        xv = x[i]
        xi = min(max(xv, EXP_FLOOR), EXP_CEILING)
        tk = xi * INV_LN2 + _ROUND                       # rounds k to the nearest integer
        kf = tk - _ROUND
        hi = xi - kf * LN2_HI
        lo = kf * LN2_LO
        r = hi - lo
        t = r * r
        c = r - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))))
        y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi)
        keep = xv >= EXP_FLOOR
        big = xv > EXP_CEILING
        out[i] = (np.inf if big else y) if keep else 0.0
        scratch[i] = tk if keep and not big else _ROUND  # k = 0 for the zeros and infs
    for i in range(x.size):
        ob[i] += (kb[i] - _ROUND_BITS) << 52             # times 2^k


@njit(cache=True)
def master_log_eval(s, s0, h, inv_h, coef, k_hi):
    """(log p, d log p / d log v) of the master curve at log v = s: cubic Hermite in
    log v on the table, power laws outside it. Written with selects, not branches
    (as master.MasterCurve.pressure_and_slope, with the same roundings), so that it
    costs the same at every site; ``inv_h`` = 1/h comes in so that the loop does not
    divide. ``coef`` row i = (y_i, h m_i, b_i, a_i): the cubic on interval i in Horner
    form (master.MasterCurve.lookup_table); its last row starts with the last node's y."""
    n = coef.shape[0]
    top = s0 + h * (n - 1)
    u = min(max((s - s0) * inv_h, 0.0), n - 1 - 1e-9)
    i = int(u)
    t = u - i
    c0, c1, c2, c3 = coef[i, 0], coef[i, 1], coef[i, 2], coef[i, 3]
    logp = c0 + t * (c1 + t * (c2 + t * c3))
    dlog = (c1 + t * (2 * c2 + 3 * t * c3)) * inv_h
    lo, hi = s < s0, s > top
    logp = coef[0, 0] + 3.0 * (s - s0) if lo else logp      # small-deflection law p ~ v^3
    dlog = 3.0 if lo else dlog
    logp = coef[n - 1, 0] + k_hi * (s - top) if hi else logp  # large-inflation power law
    dlog = k_hi if hi else dlog
    return logp, dlog


@njit(cache=True)
def master_eval(x, s0, h, coef, k_hi):
    """(p, dp/dv) of the master curve at v = x."""
    vv = max(x, 1e-300)
    logp, dlog = master_log_eval(np.log(vv), s0, h, 1.0 / h, coef, k_hi)
    p = np.exp(logp)
    return p, p / vv * dlog


@njit(cache=True)
def master_eval_array(x, s0, h, coef, k_hi, p, dp):
    for i in range(x.size):
        p[i], dp[i] = master_eval(x[i], s0, h, coef, k_hi)


@njit(cache=True, error_model="numpy")
def site_pressures(v, neck, v_scale, p_scale, v_d, s0, h, coef, k_hi, p, dp, grown, scratch):
    """Pressure, slope and grown neck of every site (integrate.SiteModel documents the scaling).

    ``v_scale`` = v_c / r_I^3 and ``p_scale`` = 1 / (r_I p_c) per site, computed once per
    lattice; ``scratch``: n floats. In passes, with ``p`` and ``dp`` as scratch: V/R^3,
    its log (:func:`vector_log`), the table lookup, the exp (:func:`vector_exp`) and
    the scaling. The log and exp passes vectorise, where libm's log and exp called
    per site do not.
    """
    peels = np.isfinite(v_d)
    n = v.size
    for i in range(n):
        v0 = max(v[i], 0.0) * v_scale[i]                     # V / R_I^3
        if peels:
            nn = neck[i]
            n3 = nn * nn * nn
            if v0 > v_d * n3:                                # growing: the one cbrt needed
                nn = np.cbrt(v0 / v_d)
                n3 = nn * nn * nn
            grown[i] = nn
            v0 /= n3
        else:
            grown[i] = neck[i]
        p[i] = max(v0, 1e-300)
    vector_log(p, p, scratch)
    inv_h = 1.0 / h
    for i in range(n):
        p[i], dp[i] = master_log_eval(p[i], s0, h, inv_h, coef, k_hi)
    vector_exp(p, p, scratch)
    for i in range(n):
        vi = max(v[i], 1e-300)
        # + (v - v): NaN where a volume is not finite (vector_log does not propagate it)
        q = p[i] * p_scale[i] + (v[i] - v[i])
        if peels:
            q /= grown[i]
        p[i] = q
        if peels and grown[i] > neck[i]:                     # frozen shape: p ~ v^(-1/3)
            dp[i] = -q / (3.0 * vi)
        else:
            dp[i] = q * dp[i] / vi


@njit(cache=True)
def grow_necks(v, neck, site, grown):
    """The necks after volumes v (the ``grown`` of :func:`site_pressures`, without pressures)."""
    v_scale, v_d = site[0], site[2]
    if not np.isfinite(v_d):
        grown[:] = neck
        return
    for i in range(v.size):
        nn = neck[i]
        x = max(v[i], 0.0) * v_scale[i] / v_d
        grown[i] = np.cbrt(x) if x > nn * nn * nn else nn  # cbrt only where a neck grows


@njit(cache=True)
def gel_pressure(V_star, J_s, elastic, osmotic, chi0, chi1, P_c):
    """(p_G, dp_G/dV*) in units of P_c at J = J_s (1 - V*) (gel.py, eq. 1 with chi0 + chi1 phi).

    Newton iterates may overshoot the dry state J = 1, where eq. 1 diverges:
    below J = 1 + 1e-6 it is continued by its tangent there, so the
    pressure and its slope stay consistent (a flat cap would let Newton
    accept a state beyond dryness).
    """
    J_true = J_s * (1.0 - V_star)
    J = max(J_true, 1.0 + 1e-6)
    phi = 1.0 / J
    chi = chi0 + chi1 * phi
    P = (elastic * (J ** (-1.0 / 3.0) - phi)
         + osmotic * (np.log1p(-phi) + phi + chi * phi * phi - chi1 * (1.0 - phi) * phi * phi))
    dbracket = (-1.0 / (1.0 - phi) + 1.0 + chi1 * phi * phi + 2.0 * chi * phi
                - chi1 * (2.0 * phi - 3.0 * phi * phi))
    dP_dJ = elastic * (-J ** (-4.0 / 3.0) / 3.0 + phi * phi) - osmotic * dbracket * phi * phi
    P += dP_dJ * (J_true - J)                                # zero unless beyond the cap
    return P / P_c, -dP_dJ * J_s / P_c


@njit(cache=True)
def rhs(v, neck, site, net, feed, f, p, dp, dq, grown):
    """f = K p + q (eqs. 7-9) into ``f``; returns s, the rank-one gel coefficient dq_I/dv_J.

    site = (v_scale, p_scale, v_d, s0, h, coef, k_hi); net = K as CSC
    (indptr, indices, data) and by rows, padded (network._padded_rows);
    feed = (alpha, k, vc_over_vs, J_s, elastic, osmotic, chi0, chi1, P_c):
    alpha >= 0 prescribed influx, alpha < 0 Darcy.
    """
    v_scale, p_scale, v_d, s0, h, coef, k_hi = site
    rows, weights = net[3], net[4]
    alpha, k, vc_over_vs, J_s, elastic, osmotic, chi0, chi1, P_c = feed
    site_pressures(v, neck, v_scale, p_scale, v_d, s0, h, coef, k_hi, p, dp, grown, f)  # f: scratch
    n = v.size
    width = rows.shape[1]
    for i in range(n):              # K p by rows, one gather per entry: half the time of a
        acc = 0.0                   # scatter by columns, and the same sums in the same order
        for t in range(width):
            acc += weights[i, t] * p[rows[i, t]]
        f[i] = acc
    if alpha >= 0.0:
        for i in range(n):
            f[i] += alpha
            dq[i] = 0.0
        return 0.0
    total = 0.0
    for i in range(n):
        total += v[i]
    pg, dpg = gel_pressure(total * vc_over_vs, J_s, elastic, osmotic, chi0, chi1, P_c)
    for i in range(n):
        f[i] += k * (pg - p[i])
        dq[i] = -k * dp[i]
    return k * dpg * vc_over_vs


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


# A slope below this, over c times the largest column sum of |K|, is taken as that in the
# factorised matrix (its sign kept): the row scaling by diag(p') must not vanish, and
# the iteration matrix then differs from I - c J by at most this
SLOPE_FLOOR = 1e-12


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


NEWTON_SITE_CAP = 30.0               # x newton_tol (|v_i| + atol/rtol): 0.3 of site i's error tolerance at 0.01 rtol


@njit(cache=True)
def newton(v, c, base, neck, tol, floor, max_iter, reuse, site, net, feed, lu, state, counters):
    """Chord Newton for v - c f(v) = base, updating ``v`` in place; (converged, s).

    Stops when the error left after an update, estimated as eta |dv_i| with
    eta = theta/(1 - theta) from the observed contraction rate theta, is
    below tol min(1 + max |v|, NEWTON_SITE_CAP (|v_i| + floor)) at every site
    (Hairer & Wanner's test, II.8; the first update uses the last eta of the
    previous call). With floor = atol/rtol and tol = 0.01 rtol (integrate.NEWTON_TOL;
    bdf's 0.03 rtol makes it 0.9), the cap is 0.3 of the error test's tolerance
    rtol |v_i| + atol. It matters beside big blisters: a stage's f comes from its
    stage equation, so a small site's Newton error, over c, enters the error
    estimate; with the global term alone (1 + max |v|, large beside a big
    blister) it held the step of runs in which nothing moved. The
    factorisation in ``lu`` is kept while Newton contracts fast (theta < 0.3)
    and c is within a factor ``reuse`` of the factorised one; refreshed
    otherwise and at iteration 8. On success
    ``state`` = (f, p, dp, dq, grown, F, dv) holds f = (v - base)/c and the
    necks at the returned v (p, dp, dq are those of the last iterate).
    counters[0] += iterations, [1] += factorisations.
    """
    f, p, dp, dq, grown, F, dv = state
    memory = lu[-1]                                          # [factorised c (0: none), last eta]
    prev = np.inf
    refresh = False
    eta = max(memory[1], 1e-16) ** 0.8
    s = 0.0
    for it in range(max_iter):
        s = rhs(v, neck, site, net, feed, f, p, dp, dq, grown)
        if refresh or memory[0] <= 0.0 or c > reuse * memory[0] or reuse * c < memory[0] or it == 8:
            if not factor(c, dp, dq, net, lu):               # singular: the step is too long
                return False, s
            counters[1] += 1
        for i in range(v.size):
            F[i] = v[i] - c * f[i] - base[i]
        if not solve(lu, s, F, dv, net):                      # the iterative solve did not converge
            return False, s
        vmax = 0.0
        for i in range(v.size):
            vmax = max(vmax, abs(v[i]))
        big = 1.0 + vmax
        size = 0.0                                           # max |dv_i| / site i's weight
        step = 0.0                                           # max |dv_i|
        for i in range(v.size):
            v[i] -= dv[i]
            a = abs(dv[i])
            size = max(size, a / min(big, NEWTON_SITE_CAP * (abs(v[i]) + floor)))
            step = max(step, a)
        counters[0] += 1
        if not np.isfinite(size):
            return False, s
        if it > 0:
            theta = size / prev
            if theta < 0.99:
                eta = theta / (1.0 - theta)
            else:
                eta = 1e300                                  # not contracting: no early stop
            refresh = theta > 0.3                            # slow contraction: fresh Jacobian next
        if eta * size <= tol or step <= 1e-15 * (1.0 + vmax):   # or at round-off
            memory[1] = eta
            # f at the solution from the stage equation itself, not a fresh
            # evaluation: saves one right-hand side per stage, its error is
            # the Newton error (not the Newton error times |J|), and the
            # stages then conserve water to round-off at any Newton tolerance
            for i in range(v.size):
                f[i] = (v[i] - base[i]) / c
            grow_necks(v, neck, site, grown)
            return True, s
        prev = size
    return False, s


@njit(cache=True)
def _after_step(v, neck, crit, t, steps, record_every, darcy, vc_over_vs, q_total, stall_fraction,
                peak_flow, hist, read, records):
    """Both time loops, after an accepted step: record the history every ``record_every``
    steps; (Darcy) has the gel's total influx been below stall_fraction of its peak for two
    steps running? (Two: after the blisters' cascade the influx swings through zero as they
    settle with the gel, and one step can land on a crossing.) ``read`` = (read_fraction,
    v, neck, info): each time a stall below read_fraction of the peak begins (the second
    step below it after a step above), the state is copied there and info[:5] = [1, t,
    steps, V*, number inflated], so that at the end it holds the start of the *last*
    stall: a stall before the blisters' cascade (the plateau of stage ii) is overwritten
    when the gel shrinks again. info[5:7] count the steps below each fraction. Returns
    (records, peak_flow, stalled)."""
    hist_t, hist_V, hist_n, hist_inj, hist_q = hist
    total = np.sum(v)
    if steps % record_every == 0:
        hist_t[records] = t
        hist_V[records] = total * vc_over_vs if darcy else np.nan
        hist_n[records] = np.sum(v > crit)
        hist_inj[records] = total
        hist_q[records] = q_total
        records += 1
    stalled = False
    if darcy:
        peak_flow = max(peak_flow, abs(q_total))
        read_fraction, read_v, read_neck, info = read
        info[5] = info[5] + 1.0 if abs(q_total) < read_fraction * peak_flow else 0.0
        info[6] = info[6] + 1.0 if abs(q_total) < stall_fraction * peak_flow else 0.0
        stalled = info[6] >= 2.0
        if info[5] == 2.0:
            read_v[:] = v
            read_neck[:] = neck
            info[0], info[1], info[2] = 1.0, t, steps
            info[3], info[4] = total * vc_over_vs, np.sum(v > crit)
    return records, peak_flow, stalled


# integrate_loop() outcomes
FINISHED, FIXED_STEP_FAILED, STEP_UNDERFLOW, TOO_MANY_STEPS = 0, 1, 2, 3
TRBDF2_GAMMA = 2.0 - np.sqrt(2.0)
# Keep a factorisation while c = (gamma/2) dt stays within this factor of its own c.
# Nearly every refactorisation is for a change of step, not for slow Newton (which
# refreshes on its own), so TR-BDF2 takes a wide window: fewer factorisations for a
# few more Newton iterations, with errors in the same range. Backward Euler and BDF,
# whose error tests do not filter through the matrix, lose accuracy with it: the
# Newton error, left closer to its tolerance by the slower contraction, adds up.
TRBDF2_REUSE = 2.0
BE_REUSE = 1.3


@njit(cache=True)
def integrate_loop(v, neck, crit, t_end, rtol, atol, newton_tol, dt, fixed, stall_fraction,
                   max_steps, record_every, order, site, net, feed, lu,
                   hist, read, counters):
    """The time loop of integrate.integrate (documented there); v, neck updated in place.

    order 1: backward Euler; order 2: TR-BDF2. Returns (outcome, t, steps,
    rejected, given, records). counters: [Newton iterations, factorisations,
    rejections by Newton failure, by a negative volume, by the error test].
    """
    n = v.size
    f, p, dp, dq, grown = np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    state = (f, p, dp, dq, grown, np.empty(n), np.empty(n))
    f_old, fz, vz, v_new = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    base, est, dd = np.empty(n), np.empty(n), np.empty(n)
    darcy = feed[0] < 0.0
    vc_over_vs = feed[2]
    g = TRBDF2_GAMMA
    d = g / 2.0
    reuse = TRBDF2_REUSE if order == 2 else BE_REUSE
    floor = atol / rtol                                      # Newton's weights: the error test's
    w_q = 1.0 / (2.0 * (2.0 - g))                            # TR-BDF2 quadrature weights
    err_const = abs(-3 * g * g + 4 * g - 2) / (6 * (2 - g))  # 2|C|, C the TR-BDF2 error constant

    rhs(v, neck, site, net, feed, f, p, dp, dq, grown)
    f_old[:] = f
    if dt <= 0.0:
        dt = min(0.1 / max(np.max(np.abs(f_old)), 1e-12), t_end)
    t, steps, rejected, given = 0.0, 0, 0, 0.0
    err_prev, just_rejected, peak_flow, factor_ = 1.0, False, 0.0, 1.0
    hist[0][0], hist[1][0], hist[2][0], hist[3][0], hist[4][0] = 0.0, 0.0, 0, 0.0, np.sum(f)
    records = 1
    stalled = False
    while t < t_end * (1 - 1e-12) and steps < max_steps:
        dt = min(dt, t_end - t)
        if order == 1:
            for i in range(n):
                v_new[i] = max(v[i] + dt * f_old[i], 0.0)
            ok, s = newton(v_new, dt, v, neck, newton_tol, floor, 30, reuse, site, net, feed, lu, state,
                           counters)
        else:
            for i in range(n):
                base[i] = v[i] + d * dt * f_old[i]
                vz[i] = max(v[i] + g * dt * f_old[i], 0.0)
            ok, s = newton(vz, d * dt, base, neck, newton_tol, floor, 30, reuse, site, net, feed, lu,
                           state, counters)
            if ok:
                fz[:] = f
                for i in range(n):
                    base[i] = (vz[i] - (1 - g) ** 2 * v[i]) / (g * (2 - g))
                    # quadratic through v, f_old (at t) and fz (at t + gamma dt), at t + dt
                    v_new[i] = max(v[i] + dt * f_old[i] + dt * (fz[i] - f_old[i]) / (2.0 * g), 0.0)
                ok, s = newton(v_new, d * dt, base, neck, newton_tol, floor, 30, reuse, site, net, feed,
                               lu, state, counters)
        if not ok:
            counters[2] += 1
        elif np.min(v_new) < -1e-9 * (1.0 + np.max(v_new)):
            ok = False                                       # a negative volume: the step is too long
            counters[3] += 1
        if not ok:
            if fixed:
                return FIXED_STEP_FAILED, t, steps, rejected, given, records
            rejected += 1
            dt *= 0.25
            lu[-1][0] = 0.0                                  # refactorise after a cut
            if dt < 1e-14 * max(t, 1.0):
                return STEP_UNDERFLOW, t, steps, rejected, given, records
            continue
        # water the gel gave in this step, by the method's own quadrature of
        # sum(f) (= the gel's total influx, since K conserves water)
        if order == 1:
            gave = dt * np.sum(f)
        else:
            gave = dt * (w_q * (np.sum(f_old) + np.sum(fz)) + d * np.sum(f))
        if not fixed:
            if order == 1:
                for i in range(n):
                    est[i] = 0.5 * dt * (f[i] - f_old[i])
            else:
                # second divided difference of f on (t, t + gamma dt, t + dt), times dt,
                # filtered through (I - (gamma/2) dt J) so stiff modes are not over-estimated
                for i in range(n):
                    dd[i] = err_const * dt * ((f[i] - fz[i]) / (1 - g) - (fz[i] - f_old[i]) / g)
                if not solve(lu, s, dd, est, net):           # unfiltered: an over-estimate
                    est[:] = dd
            err = 0.0
            for i in range(n):
                err = max(err, abs(est[i]) / (rtol * abs(v_new[i]) + atol))
            if err > 1.0:
                counters[4] += 1
                rejected += 1
                just_rejected = True
                dt *= max(0.2, 0.9 * err ** (-1.0 / (order + 1)))
                continue
            # PI controller (Gustafsson): damps the oscillating step sizes that
            # a plain controller produces around the instabilities
            e = max(err, 1e-10)
            factor_ = 0.9 * e ** (-0.7 / (order + 1)) * err_prev ** (0.4 / (order + 1))
            factor_ = min(1.0 if just_rejected else 5.0, max(0.2, factor_))
            err_prev, just_rejected = e, False
        if np.min(v_new) < 0.0:                              # round-off negatives: use the clipped state
            for i in range(n):
                v_new[i] = max(v_new[i], 0.0)
            rhs(v_new, neck, site, net, feed, f, p, dp, dq, grown)
        q_total = np.sum(f)                                  # what the gel gives now (K's columns sum to 0)
        given += gave
        t += dt
        steps += 1
        v[:] = v_new
        f_old[:] = f
        neck[:] = grown
        records, peak_flow, stalled = _after_step(v, neck, crit, t, steps, record_every, darcy,
                                                  vc_over_vs, q_total, stall_fraction, peak_flow, hist,
                                                  read, records)
        if stalled:
            break
        if not fixed:
            dt *= factor_
    if not stalled and steps >= max_steps:
        return TOO_MANY_STEPS, t, steps, rejected, given, records
    return FINISHED, t, steps, rejected, given, records


# Variable-order BDF: the NDF of Shampine & Reichelt (1997), as scipy's solve_ivp BDF
# implements it (backward differences D, rescaled when the step changes), compiled
BDF_MAX_ORDER = 5
_KAPPA = np.array([0.0, -0.1850, -1.0 / 9.0, -0.0823, -0.0415, 0.0])
BDF_GAMMA = np.concatenate((np.zeros(1), np.cumsum(1.0 / np.arange(1, BDF_MAX_ORDER + 1))))
BDF_ALPHA = (1.0 - _KAPPA) * BDF_GAMMA
BDF_ERROR_CONST = _KAPPA * BDF_GAMMA + 1.0 / np.arange(1, BDF_MAX_ORDER + 2)
# new step = BDF_SAFETY x the step the error estimate allows; scipy's ~0.8 rejects about a
# sixth of the steps of a 20 x 20 run at rtol 1e-4, 0.7 a quarter as many, at the same
# cost and with smaller errors
BDF_SAFETY = 0.7
BDF_REUSE = 1.3                      # as BE_REUSE: a wider window cost BDF accuracy
# A step growth that would leave that window by up to this factor is cut to the window's
# edge, keeping the factorisation (one costs several Newton iterations): about half of
# a bdf run's factorisations followed growths, and cutting them saves more than the
# extra steps cost.
BDF_GROWTH_BAND = 3.0


@njit(cache=True)
def _bdf_R(order, factor, R):
    """R = cumprod over rows of M, M[0] = 1, M[i, j] = (i - 1 - factor j)/i (scipy's compute_R)."""
    for j in range(order + 1):
        R[0, j] = 1.0
    for i in range(1, order + 1):
        R[i, 0] = 0.0
        for j in range(1, order + 1):
            R[i, j] = R[i - 1, j] * (i - 1 - factor * j) / i


@njit(cache=True)
def bdf_change_D(D, order, factor, work):
    """Rescale the backward differences D[:order+1] to a step ``factor`` times the old."""
    R, U, RU, Dn = work
    _bdf_R(order, factor, R)
    _bdf_R(order, 1.0, U)
    for i in range(order + 1):
        for j in range(order + 1):
            acc = 0.0
            for k in range(order + 1):
                acc += R[i, k] * U[k, j]
            RU[i, j] = acc
    n = D.shape[1]
    for j in range(order + 1):                                # D_new[j] = sum_k RU[k, j] D[k]
        for m in range(n):
            Dn[j, m] = 0.0
        for k in range(order + 1):
            a = RU[k, j]
            for m in range(n):
                Dn[j, m] += a * D[k, m]
    for j in range(order + 1):
        for m in range(n):
            D[j, m] = Dn[j, m]


@njit(cache=True)
def _scaled_max(coef, x, y, rtol, atol):
    """max over sites of |coef x_i| / (rtol |y_i| + atol): the error test's norm."""
    out = 0.0
    for i in range(x.size):
        out = max(out, abs(coef * x[i]) / (rtol * abs(y[i]) + atol))
    return out


@njit(cache=True)
def integrate_bdf(v, neck, crit, t_end, rtol, atol, newton_tol, dt, stall_fraction,
                  max_steps, record_every, site, net, feed, lu,
                  hist, read, counters):
    """Variable-order (1-5), quasi-constant-step BDF in the NDF form of scipy's
    solve_ivp BDF (Shampine & Reichelt 1997), on this module's chord Newton,
    factorisation and right-hand side; arguments and outcome as
    :func:`integrate_loop`. The step and order change only on a rejection or
    after order + 1 equal steps, so the factorisation is reused in between.
    Error: max over sites of |C_k (y - y_pred)| / (rtol |y| + atol) (scipy uses
    an RMS norm, which lets one site through with a larger error).
    """
    n = v.size
    f, p, dp, dq, grown = np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    state = (f, p, dp, dq, grown, np.empty(n), np.empty(n))
    D = np.zeros((BDF_MAX_ORDER + 3, n))
    mo = BDF_MAX_ORDER + 1
    work = (np.empty((mo, mo)), np.empty((mo, mo)), np.empty((mo, mo)), np.empty((mo, n)))
    y_pred, base, y_new, d = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    darcy = feed[0] < 0.0
    vc_over_vs = feed[2]
    floor = atol / rtol
    rhs(v, neck, site, net, feed, f, p, dp, dq, grown)
    if dt <= 0.0:
        dt = min(0.1 / max(np.max(np.abs(f)), 1e-12), t_end)
    D[0, :] = v
    for i in range(n):
        D[1, i] = f[i] * dt
    order, n_equal = 1, 0
    t, steps, rejected, given = 0.0, 0, 0, 0.0
    peak_flow = 0.0
    hist[0][0], hist[1][0], hist[2][0], hist[3][0], hist[4][0] = 0.0, 0.0, 0, 0.0, np.sum(f)
    records = 1
    stalled = False
    while t < t_end * (1 - 1e-12) and steps < max_steps:
        if t + dt > t_end:
            bdf_change_D(D, order, (t_end - t) / dt, work)
            dt = t_end - t
            n_equal = 0
        alpha_k = BDF_ALPHA[order]
        c = dt / alpha_k
        # row by row (contiguous, vectorised), each sum in the order k = 0, 1, ...; d as scratch
        for i in range(n):
            y_pred[i] = 0.0 + D[0, i]
            d[i] = 0.0
        for k in range(1, order + 1):
            g = BDF_GAMMA[k]
            for i in range(n):
                y_pred[i] += D[k, i]
                d[i] += g * D[k, i]
        for i in range(n):
            yp = y_pred[i]
            base[i] = yp - d[i] / alpha_k
            y_new[i] = max(yp, 0.0)
        ok, s = newton(y_new, c, base, neck, newton_tol, floor, 30, BDF_REUSE, site, net, feed, lu, state,
                       counters)
        if not ok:
            counters[2] += 1
        elif np.min(y_new) < -1e-9 * (1.0 + np.max(y_new)):
            ok = False
            counters[3] += 1
        if not ok:
            rejected += 1
            bdf_change_D(D, order, 0.25, work)
            dt *= 0.25
            n_equal = 0
            lu[-1][0] = 0.0
            if dt < 1e-14 * max(t, 1.0):
                return STEP_UNDERFLOW, t, steps, rejected, given, records
            continue
        for i in range(n):
            d[i] = y_new[i] - y_pred[i]                      # = D^{k+1} y_n
        err = _scaled_max(BDF_ERROR_CONST[order], d, y_new, rtol, atol)
        if err > 1.0:
            counters[4] += 1
            rejected += 1
            factor = max(0.2, BDF_SAFETY * err ** (-1.0 / (order + 1)))
            bdf_change_D(D, order, factor, work)
            dt *= factor
            n_equal = 0
            continue
        gave = 0.0                                           # the method's own quadrature of
        for i in range(n):                                   # sum(f): what the sites took in
            gave += y_new[i] - v[i]
        # differences: D^{j+1} y_n = D^j y_n - D^j y_{n-1}
        for i in range(n):
            D[order + 2, i] = d[i] - D[order + 1, i]
            D[order + 1, i] = d[i]
        for k in range(order, -1, -1):
            for i in range(n):
                D[k, i] += D[k + 1, i]
        if np.min(y_new) < 0.0:
            for i in range(n):
                y_new[i] = max(y_new[i], 0.0)
                D[0, i] = y_new[i]
            rhs(y_new, neck, site, net, feed, f, p, dp, dq, grown)
        q_total = np.sum(f)
        given += gave
        t += dt
        steps += 1
        v[:] = y_new
        neck[:] = grown
        n_equal += 1
        records, peak_flow, stalled = _after_step(v, neck, crit, t, steps, record_every, darcy,
                                                  vc_over_vs, q_total, stall_fraction, peak_flow, hist,
                                                  read, records)
        if stalled:
            break
        if n_equal >= order + 1:                              # order and step: scipy's rule
            e_m, e_p = np.inf, np.inf                         # error estimates one order down, up
            if order > 1:
                e_m = _scaled_max(BDF_ERROR_CONST[order - 1], D[order], v, rtol, atol)
            if order < BDF_MAX_ORDER:
                e_p = _scaled_max(BDF_ERROR_CONST[order + 1], D[order + 2], v, rtol, atol)
            f_m = max(e_m, 1e-10) ** (-1.0 / order)
            f_0 = max(err, 1e-10) ** (-1.0 / (order + 1))
            f_p = max(e_p, 1e-10) ** (-1.0 / (order + 2))
            best = max(f_m, f_0, f_p)
            if best == f_m and order > 1:
                order -= 1
            elif best == f_p and order < BDF_MAX_ORDER and f_p > f_0:
                order += 1
            factor = min(10.0, BDF_SAFETY * best)
            c_fact = lu[-1][0]
            if c_fact > 0.0 and factor > 1.0:                 # growth that would refactorise:
                keep = BDF_REUSE * c_fact * BDF_ALPHA[order] / dt * (1.0 - 1e-12)
                if keep < factor <= BDF_GROWTH_BAND * keep:   # take the most that keeps the factors
                    factor = max(keep, 1.0)
            bdf_change_D(D, order, factor, work)
            dt *= factor
            n_equal = 0
    if not stalled and steps >= max_steps:
        return TOO_MANY_STEPS, t, steps, rejected, given, records
    return FINISHED, t, steps, rejected, given, records
