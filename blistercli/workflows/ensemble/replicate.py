"""One replicate: radii drawn from its own seed, the skip rule, the integration.

A plain function of its inputs (no global state): the seed sequence, the case
setup, the lattice, the integrator, the read points and the master curve come in; a
:class:`~blistercli.store.ensemble.ReplicateResult` goes out. A rho-T replicate is
read twice: when the gel stalls (its influx below ``read.stall_fraction`` of its
peak, as the experiments photographed) and at its end state, where it stops: after the
gel's drive is over (``read.late_stall_fraction``) it is integrated on, the time doubled
each round, until the count no longer changes and the volumes have stopped moving
(:func:`settle`). ``read.at`` says which of the two the density columns give. An alpha
replicate is read once, when its water is in.
"""
from dataclasses import dataclass

import numpy as np

from blistercli.lattice import skiprule
from blistercli.lattice.integrate import EarlierRead, draw_radii, integrate
from blistercli.store.ensemble import History, ReplicateResult


@dataclass(frozen=True, kw_only=True)
class Settled:
    """Where :func:`settle` stopped: the state, its time [tau], the steps and the water
    [V_c] it added, whether the state settled (or the settling reached its cap), and its
    history rows (t, V*, n inflated, influx), timed to continue the run's."""

    v: np.ndarray
    neck: np.ndarray
    t: float
    steps: int
    given: float
    settled: bool
    rows: list


def settle(model, feed, integrator, lattice, res, read):
    """Integrate on from the end of ``res`` (a lattice.integrate.Result), doubling the time
    each round, until a round leaves the count of sites past their own critical volume
    unchanged, moves the volumes by less than ``read.settle_tolerance`` of the water, and
    ends with no site on a falling branch of its P-V curve (dp/dv < 0: a state with one is
    an unstable equilibrium or a drain, however still it looks: a near-uniform lattice
    past its peaks sits still for a while before it coarsens); or until
    ``read.settle_max_tau``.

    Returns the :class:`Settled` state."""
    crit = model.critical_volume()
    v, neck, t = res.v, res.neck, res.t
    t_stop = max(read.settle_max_tau, t)
    count, steps, given, rows = int(np.sum(v > crit)), 0, 0.0, []
    analysis = lattice.analysis(integrator.linear_solver)
    while t < t_stop * (1 - 1e-12):
        span = min(t, t_stop - t)
        more = integrate(model, None, feed, method=integrator.method, rtol=integrator.rtol, t_end=span,
                         stall_fraction=0.0, analysis=analysis, v0=v, neck0=neck)
        h = more.history
        rows.append(np.column_stack([h["t"] + t, h["V_star"], h["n_inflated"], h["influx"]]))
        moved = float(np.sum(np.abs(more.v - v)) / max(np.sum(v), 1e-300))
        new = int(np.sum(more.v > crit))
        steps, given = steps + more.steps, given + more.given
        v, neck, t = more.v, more.neck, t + span
        falling = np.any(model.pressure(v, neck)[1] < 0.0)
        if new == count and moved < read.settle_tolerance and not falling:
            return Settled(v=v, neck=neck, t=t, steps=steps, given=given, settled=True, rows=rows)
        count = new
    return Settled(v=v, neck=neck, t=t, steps=steps, given=given, settled=False, rows=rows)


def seed_for(seed, case_index, replicate):
    """Independent stream for (case, replicate), whatever the worker layout."""
    return np.random.SeedSequence(seed, spawn_key=(case_index, replicate))


def run_replicate(setup, lattice, integrator, read, curve, seed_seq, allow_skip=True):
    """One replicate of ``setup`` on ``lattice`` (a :class:`Lattice`), integrated as
    ``integrator`` (an :class:`Integrator`) says and read at ``read`` (a
    :class:`ReadPoints`); returns a :class:`ReplicateResult`.

    ``allow_skip=False`` integrates even where :func:`skiprule.can_inflate` knows n = 0
    (for the test that checks the skip rule against the integration).
    """
    rng = np.random.default_rng(seed_seq)
    n_sites = lattice.n_sites
    radii = draw_radii(rng, n_sites, lattice.defect_spread)
    if allow_skip and not skiprule.can_inflate(setup, curve, radii):
        v = skiprule.resting_state(setup, curve, radii)   # not integrated: no history
        none = np.zeros(n_sites, bool)
        V_star = float(np.sum(v) * setup.vc_over_vs)
        return ReplicateResult(radii=radii, v=v, neck=np.ones(n_sites), inflated=none, v_late=v, inflated_late=none,
                               skipped=True, t=0.0, steps=0, given=float(np.sum(v)), read_t=np.nan, read_V_star=V_star,
                               late_t=np.nan, late_V_star=V_star, history=History.from_array(np.zeros((1, 4))),
                               stall_V_star=V_star)
    model = setup.site_model(curve, radii)
    alpha = setup.kind == "alpha"
    res = integrate(model, None, setup.feed(), method=integrator.method, rtol=integrator.rtol,
                    t_end=setup.t_end, stall_fraction=None if alpha else read.late_stall_fraction,
                    analysis=lattice.analysis(integrator.linear_solver),
                    read_fraction=None if alpha else read.stall_fraction)
    h = res.history
    crit = model.critical_volume()
    if alpha:
        V_star = h["injected"] / (n_sites * setup.injected_per_site)
        return ReplicateResult(
            radii=radii, v=res.v, neck=res.neck, inflated=res.v > crit, v_late=res.v, inflated_late=res.v > crit,
            skipped=False, t=res.t, steps=res.steps, given=res.given, read_t=res.t, read_V_star=float(V_star[-1]),
            late_t=np.nan, late_V_star=np.nan, history=History(h["t"], V_star, h["n_inflated"], h["influx"]),
            stall_count=int(np.sum(res.v > crit)))
    stall = res.read or EarlierRead(res.t, res.steps, float(h["V_star"][-1]), int(np.sum(res.v > crit)), res.v, res.neck)
    end = settle(model, setup.feed(), integrator, lattice, res, read)
    history = History.from_array(np.vstack([np.column_stack([h["t"], h["V_star"], h["n_inflated"], h["influx"]])]
                                           + end.rows))
    V_end = float(np.sum(end.v) * setup.vc_over_vs)
    at_end = read.at == "end"
    shown_v, shown_neck = (end.v, end.neck) if at_end else (stall.v, stall.neck)
    return ReplicateResult(
        radii=radii, v=shown_v, neck=shown_neck, inflated=shown_v > crit, v_late=end.v, inflated_late=end.v > crit,
        skipped=False, t=end.t, steps=res.steps + end.steps, given=res.given + end.given,
        read_t=end.t if at_end else stall.t, read_V_star=V_end if at_end else stall.V_star, late_t=end.t,
        late_V_star=V_end, history=history, stall_count=int(np.sum(stall.v > crit)), stall_t=stall.t,
        stall_V_star=stall.V_star, settled=end.settled)
