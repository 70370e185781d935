"""The variable-order BDF time loop (orders 1-5, scipy's NDF), compiled."""
import numpy as np
from numba import njit

from blistercli.lattice.kernels.linear import factor
from blistercli.lattice.kernels.newton import after_step, newton
from blistercli.lattice.kernels.site import rhs
from blistercli.lattice.kernels.trbdf2 import FINISHED, STEP_UNDERFLOW, TOO_MANY_STEPS  # noqa: F401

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
    # np.int64, not a literal 1: a literal argument compiles a second copy of each callee
    order, n_equal = np.int64(1), 0
    t, steps, rejected, given = 0.0, 0, 0, 0.0
    peak_flow = 0.0
    hist[0][0], hist[1][0], hist[2][0], hist[3][0], hist[4][0] = 0.0, 0.0, 0, 0.0, np.sum(f)
    records = np.int64(1)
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
        records, peak_flow, stalled = after_step(v, neck, crit, t, steps, record_every, darcy,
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
