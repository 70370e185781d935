"""Compiled inner loops of the lattice (numba): the master-curve lookup, site
pressures, the right-hand side of eqs. 7-9, sparse triangular solves and the
chord-Newton iteration of one implicit stage.

Why compiled: a 20 x 20 replicate takes about 10^3 Newton iterations on 400
unknowns. In numpy each iteration is some twenty array calls, and their call
overhead (~250 us an iteration) was most of the run time; here an iteration
costs a few microseconds plus one pair of triangular solves. The
factorisation itself stays with SuperLU (:mod:`blistercli.lattice`).

Every function is a plain function of its arguments (no global state) and
writes into arrays it is given; ``cache=True`` keeps the compiled code on disk,
so only the first run on a machine pays for compilation.
"""
import numpy as np
from numba import njit

# chord() outcomes
CONVERGED, NEED_FACTOR, FAILED = 0, 1, 2


@njit(cache=True)
def master_eval(x, s0, h, y, m, k_hi):
    """(p, dp/dv) of the master curve at v = x (cubic Hermite in log v, power laws outside)."""
    n = y.size
    vv = max(x, 1e-300)
    s = np.log(vv)
    top = s0 + h * (n - 1)
    if s < s0:
        logp, dlog = y[0] + 3.0 * (s - s0), 3.0             # small-deflection law p ~ v^3
    elif s > top:
        logp, dlog = y[n - 1] + k_hi * (s - top), k_hi      # large-inflation power law
    else:
        u = min((s - s0) / h, n - 1 - 1e-9)
        i = int(u)
        t = u - i
        y0, y1, m0, m1 = y[i], y[i + 1], m[i] * h, m[i + 1] * h
        a = 2 * y0 - 2 * y1 + m0 + m1
        b = -3 * y0 + 3 * y1 - 2 * m0 - m1
        logp = y0 + t * (m0 + t * (b + t * a))
        dlog = (m0 + t * (2 * b + 3 * t * a)) / h
    p = np.exp(logp)
    return p, p / vv * dlog


@njit(cache=True)
def master_eval_array(x, s0, h, y, m, k_hi, p, dp):
    for i in range(x.size):
        p[i], dp[i] = master_eval(x[i], s0, h, y, m, k_hi)


@njit(cache=True)
def site_pressures(v, neck, radii, v_c, p_c, v_d, s0, h, y, m, k_hi, p, dp, grown):
    """Pressure, slope and grown neck of every site (lattice.SiteModel documents the scaling)."""
    peels = np.isfinite(v_d)
    for i in range(v.size):
        vi = max(v[i], 0.0)
        r = radii[i]
        r3 = r * r * r
        v0 = vi * v_c / r3                                   # V / R_I^3
        if not peels:
            pm, dpm = master_eval(v0, s0, h, y, m, k_hi)
            p[i] = pm / (r * p_c)
            dp[i] = dpm / (r * p_c) * v_c / r3
            grown[i] = neck[i]
            continue
        g = np.cbrt(v0 / v_d)
        nn = max(neck[i], g)
        n3 = nn * nn * nn
        scale = 1.0 / (r * nn * p_c)
        pm, dpm = master_eval(v0 / n3, s0, h, y, m, k_hi)
        p[i] = pm * scale
        if g > neck[i]:                                      # frozen shape: p ~ v^(-1/3)
            dp[i] = -p[i] / (3.0 * max(vi, 1e-300))
        else:
            dp[i] = dpm * scale * v_c / (r3 * n3)
        grown[i] = nn


@njit(cache=True)
def gel_pressure(V_star, J_s, elastic, osmotic, chi0, chi1, P_c):
    """(p_G, dp_G/dV*) in units of P_c at J = J_s (1 - V*) (gel.py, eq. 1 with chi0 + chi1 phi)."""
    J = max(J_s * (1.0 - V_star), 1.0 + 1e-6)               # Newton iterates may overshoot the dry state
    phi = 1.0 / J
    chi = chi0 + chi1 * phi
    P = (elastic * (J ** (-1.0 / 3.0) - phi)
         + osmotic * (np.log1p(-phi) + phi + chi * phi * phi - chi1 * (1.0 - phi) * phi * phi))
    dbracket = (-1.0 / (1.0 - phi) + 1.0 + chi1 * phi * phi + 2.0 * chi * phi
                - chi1 * (2.0 * phi - 3.0 * phi * phi))
    dP_dJ = elastic * (-J ** (-4.0 / 3.0) / 3.0 + phi * phi) - osmotic * dbracket * phi * phi
    return P / P_c, -dP_dJ * J_s / P_c


@njit(cache=True)
def rhs(v, neck, radii, v_c, p_c, v_d, s0, h, y, m, k_hi,
        Kp, Ki, Kx, alpha, k, vc_over_vs, J_s, elastic, osmotic, chi0, chi1, P_c,
        f, p, dp, dq, grown):
    """f = K p + q (eqs. 7-9) into ``f``; returns s, the rank-one gel coefficient dq_I/dv_J.

    ``alpha`` >= 0: prescribed influx; ``alpha`` < 0: Darcy influx from the gel.
    """
    site_pressures(v, neck, radii, v_c, p_c, v_d, s0, h, y, m, k_hi, p, dp, grown)
    n = v.size
    for i in range(n):
        f[i] = 0.0
    for j in range(n):                                       # K is CSC
        pj = p[j]
        for t in range(Kp[j], Kp[j + 1]):
            f[Ki[t]] += Kx[t] * pj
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


@njit(cache=True)
def refactor(Ap, Ai, Asrc, data, Lp, Li, Lx, Up, Ui, Ux, x):
    """Numeric LU of the permuted matrix on a known pattern (left-looking, no pivoting).

    Column j of Pr A Pc has rows ``Ai[Ap[j]:Ap[j+1]]`` with values
    ``data[Asrc[...]]``; the patterns of L and U are SuperLU's for this
    pattern and ordering (lattice._Jacobian). ``x`` is a zeroed work vector
    and is left zeroed. Returns False on a zero or non-finite pivot.
    """
    n = Lp.size - 1
    for j in range(n):
        for t in range(Ap[j], Ap[j + 1]):
            x[Ai[t]] += data[Asrc[t]]
        last = Up[j + 1] - 1
        for t in range(Up[j], last):                         # rows k < j, ascending
            k = Ui[t]
            xk = x[k]
            Ux[t] = xk
            x[k] = 0.0
            if xk != 0.0:
                for q in range(Lp[k] + 1, Lp[k + 1]):
                    x[Li[q]] -= Lx[q] * xk
        d = x[j]
        x[j] = 0.0
        Ux[last] = d
        if d == 0.0 or not np.isfinite(d):
            for q in range(Lp[j] + 1, Lp[j + 1]):
                x[Li[q]] = 0.0
            return False
        Lx[Lp[j]] = 1.0
        for q in range(Lp[j] + 1, Lp[j + 1]):
            Lx[q] = x[Li[q]] / d
            x[Li[q]] = 0.0
    return True


@njit(cache=True)
def lu_solve(Lp, Li, Lx, Up, Ui, Ux, perm_r, perm_c, b, out, work):
    """out = A^-1 b for Pr A Pc = L U (SuperLU's factors, CSC with sorted rows:
    each column of L starts with its unit diagonal, each column of U ends with
    its diagonal)."""
    n = b.size
    for i in range(n):
        work[perm_r[i]] = b[i]
    for j in range(n):                                       # L z = Pr b
        zj = work[j]
        if zj != 0.0:
            for t in range(Lp[j] + 1, Lp[j + 1]):
                work[Li[t]] -= Lx[t] * zj
    for j in range(n - 1, -1, -1):                           # U w = z
        last = Up[j + 1] - 1
        wj = work[j] / Ux[last]
        work[j] = wj
        if wj != 0.0:
            for t in range(Up[j], last):
                work[Ui[t]] -= Ux[t] * wj
    for i in range(n):
        out[i] = work[perm_c[i]]


@njit(cache=True)
def solve_with_gel(Lp, Li, Lx, Up, Ui, Ux, perm_r, perm_c, w, c_fact, s, r, out, work):
    """(I - c J)^-1 r with J's rank-one gel coupling s 1 1^T (Sherman-Morrison; w = A^-1 1)."""
    lu_solve(Lp, Li, Lx, Up, Ui, Ux, perm_r, perm_c, r, out, work)
    if s != 0.0:
        a = -c_fact * s                                       # u = a w solves A u = -c s 1
        sx = 0.0
        sw = 0.0
        for i in range(out.size):
            sx += out[i]
            sw += w[i]
        coef = a * sx / (1.0 + a * sw)
        for i in range(out.size):
            out[i] -= coef * w[i]


@njit(cache=True)
def chord(v, c, base, neck, tol, it, max_iter, prev, refresh, fresh, c_fact,
          Lp, Li, Lx, Up, Ui, Ux, perm_r, perm_c, w,
          radii, v_c, p_c, v_d, s0, h, y, m, k_hi,
          Kp, Ki, Kx, alpha, k, vc_over_vs, J_s, elastic, osmotic, chi0, chi1, P_c,
          f, p, dp, dq, grown, F, dv, work):
    """Chord Newton for v - c f(v) = base, updating ``v`` in place.

    Returns (status, it, prev, refresh, s, iterations). NEED_FACTOR: the
    caller refactors I - c (K diag(dp) + diag(dq)) at the current state (left
    in ``dp``, ``dq``) and calls again with fresh=True. The factorisation is
    kept while Newton contracts fast (rate < 0.3) and c is within 30 % of the
    factorised one; refreshed otherwise and at iteration 8. On CONVERGED the
    state arrays hold f(v) at the returned v.
    """
    s = 0.0
    done = 0
    while it < max_iter:
        s = rhs(v, neck, radii, v_c, p_c, v_d, s0, h, y, m, k_hi, Kp, Ki, Kx, alpha, k, vc_over_vs,
                J_s, elastic, osmotic, chi0, chi1, P_c, f, p, dp, dq, grown)
        if not fresh and (refresh or c_fact <= 0.0 or abs(c / c_fact - 1.0) > 0.3 or it == 8):
            return NEED_FACTOR, it, prev, refresh, s, done
        fresh = False
        for i in range(v.size):
            F[i] = v[i] - c * f[i] - base[i]
        solve_with_gel(Lp, Li, Lx, Up, Ui, Ux, perm_r, perm_c, w, c_fact, s, F, dv, work)
        size = 0.0
        vmax = 0.0
        for i in range(v.size):
            v[i] -= dv[i]
            size = max(size, abs(dv[i]))
            vmax = max(vmax, abs(v[i]))
        it += 1
        done += 1
        if not np.isfinite(size):
            return FAILED, it, prev, refresh, s, done
        if size <= tol * (1.0 + vmax):
            s = rhs(v, neck, radii, v_c, p_c, v_d, s0, h, y, m, k_hi, Kp, Ki, Kx, alpha, k, vc_over_vs,
                    J_s, elastic, osmotic, chi0, chi1, P_c, f, p, dp, dq, grown)
            return CONVERGED, it, prev, refresh, s, done
        refresh = size > 0.3 * prev                          # slow contraction: fresh Jacobian next
        prev = size
    return FAILED, it, prev, refresh, s, done
