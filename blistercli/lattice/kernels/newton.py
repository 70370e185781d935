"""Chord Newton on a stage equation, and what both time loops do after a step."""
import numpy as np
from numba import njit

from blistercli.lattice.kernels.linear import factor, solve
from blistercli.lattice.kernels.site import grow_necks, rhs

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
def after_step(v, neck, crit, t, steps, record_every, darcy, vc_over_vs, q_total, stall_fraction,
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
