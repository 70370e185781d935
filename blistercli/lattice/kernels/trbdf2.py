"""The TR-BDF2 and backward-Euler time loop (adaptive, or at a fixed step)."""
import numpy as np
from numba import njit

from blistercli.lattice.kernels.linear import solve
from blistercli.lattice.kernels.newton import after_step, newton
from blistercli.lattice.kernels.site import rhs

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
    records = np.int64(1)             # not a literal: see bdf.py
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
        records, peak_flow, stalled = after_step(v, neck, crit, t, steps, record_every, darcy,
                                                  vc_over_vs, q_total, stall_fraction, peak_flow, hist,
                                                  read, records)
        if stalled:
            break
        if not fixed:
            dt *= factor_
    if not stalled and steps >= max_steps:
        return TOO_MANY_STEPS, t, steps, rejected, given, records
    return FINISHED, t, steps, rejected, given, records
