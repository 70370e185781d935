"""One replicate: radii drawn from its own seed, the skip rule, the integration.

A plain function of its inputs (no global state): the seed sequence, the case
setup, the master curve and the integrator and read settings come in; the result
goes out. A rho-T replicate is read twice in one integration: at the read point
(the gel's influx below ``read.stall_fraction`` of its peak) and at the later one
where it stops (``read.late_stall_fraction``); an alpha replicate once, when its
water is in.
"""
import numpy as np

from blistercli.lattice import skiprule
from blistercli.lattice.integrate import draw_radii, integrate

# the history's columns, as results.h5 stores them
HISTORY_COLUMNS = ("t", "V_star", "n_inflated", "influx")


def seed_for(seed, case_index, replicate):
    """Independent stream for (case, replicate), whatever the worker layout."""
    return np.random.SeedSequence(seed, spawn_key=(case_index, replicate))


def run_replicate(setup, lattice, integrator, curve, seed_seq, allow_skip=True, read=None):
    """One replicate of ``setup`` on ``lattice`` (a :class:`Lattice`), integrated with the
    resolved ``integrator`` section and read as the ``read`` section says (default: the
    shipped read points).

    Returns arrays: ``v``, ``neck``, ``inflated`` at the read point, ``v_late``,
    ``inflated_late`` at the later one (alpha: the same point), the read points' time
    and V* (``read_t``, ``read_V_star``, ``late_t``, ``late_V_star``), and the history.
    ``allow_skip=False`` integrates even where :func:`skiprule.can_inflate` knows n = 0
    (for the test that checks the skip rule against the integration).
    """
    from blistercli.config.ensemble import LATE_STALL_FRACTION, STALL_FRACTION
    read = read or {"stall_fraction": STALL_FRACTION, "late_stall_fraction": LATE_STALL_FRACTION}
    rng = np.random.default_rng(seed_seq)
    n_sites = lattice.n_sites
    radii = draw_radii(rng, n_sites, lattice.defect_spread)
    base = {"radii": radii}
    if allow_skip and not skiprule.can_inflate(setup, curve, radii):
        v = skiprule.resting_state(setup, curve, radii)   # not integrated: no history
        none = np.zeros(n_sites, bool)
        V_star = float(np.sum(v) * setup.vc_over_vs)
        return dict(base, v=v, neck=np.ones(n_sites), inflated=none, v_late=v, inflated_late=none,
                    skipped=True, t=0.0, steps=0, given=float(np.sum(v)), read_t=np.nan,
                    read_V_star=V_star, late_t=np.nan, late_V_star=V_star,
                    history=np.zeros((1, len(HISTORY_COLUMNS))))
    analysis = lattice.analysis(integrator.get("linear_solver", "auto"))
    model = setup.site_model(curve, radii)
    alpha = setup.kind == "alpha"
    res = integrate(model, None, setup.feed(), t_end=setup.t_end, rtol=integrator["rtol"],
                    stall_fraction=read["late_stall_fraction"], method=integrator["method"],
                    analysis=analysis, read_fraction=None if alpha else read["stall_fraction"])
    h = res.history
    crit = model.critical_volume()
    if alpha:
        V_star = h["injected"] / (n_sites * setup.injected_per_site)
        first = {"v": res.v, "neck": res.neck, "t": res.t, "V_star": float(V_star[-1])}
    else:
        V_star = h["V_star"]
        first = res.read
    return dict(base, v=first["v"], neck=first["neck"], inflated=first["v"] > crit,
                v_late=res.v, inflated_late=res.v > crit, skipped=False, t=res.t, steps=res.steps,
                given=res.given, read_t=first["t"], read_V_star=first["V_star"],
                late_t=np.nan if alpha else res.t, late_V_star=np.nan if alpha else float(V_star[-1]),
                history=np.column_stack([h["t"], V_star, h["n_inflated"], h["influx"]]))
