"""One site's physics, compiled: the master-curve lookup, the site pressures with
their growing necks, the gel's pressure (eq. 1) and the right-hand side of eqs. 7-9.

``site`` = (v_c / r^3, 1 / (r p_c) per site, v_d, s0, h, coef, k_hi); ``net`` = K as
CSC (indptr, indices, data) and as padded rows (columns, weights); ``feed`` = (alpha,
l/l_c, vc_over_vs, J_s, elastic, osmotic, chi0, chi1, P_c), alpha < 0: Darcy.
"""
import numpy as np
from numba import njit

from blistercli.lattice.kernels.vecmath import vector_exp, vector_log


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
