"""One replicate: radii drawn from its own seed, the skip rule, the integration.

A plain function of its inputs (no global state): the seed sequence, the case
setup, the master curve and the integrator settings come in; the result goes out.
"""
import numpy as np

from ..lattice import skiprule
from ..lattice.integrate import draw_radii, integrate


def seed_for(seed, case_index, replicate):
    """Independent stream for (case, replicate), whatever the worker layout."""
    return np.random.SeedSequence(seed, spawn_key=(case_index, replicate))


def run_replicate(setup, lattice, integrator, curve, seed_seq, allow_skip=True):
    """One replicate of ``setup`` on ``lattice`` (a :class:`Lattice`), integrated with the
    resolved ``integrator`` section.

    ``allow_skip=False`` integrates even where :func:`skiprule.can_inflate` knows n = 0
    (for the test that checks the skip rule against the integration).
    """
    rng = np.random.default_rng(seed_seq)
    n_sites = lattice.n_sites
    radii = draw_radii(rng, n_sites, lattice.defect_spread)
    base = {"radii": radii}
    if allow_skip and not skiprule.can_inflate(setup, curve, radii):
        v = skiprule.resting_state(setup, curve, radii)   # not integrated: no history
        return dict(base, v=v, neck=np.ones(n_sites), inflated=np.zeros(n_sites, bool),
                    skipped=True, t=0.0, steps=0, given=float(np.sum(v)),
                    history=np.zeros((1, 3)))
    K, analysis = lattice.operator()
    model = setup.site_model(curve, radii)
    res = integrate(model, K, setup.feed(), t_end=setup.t_end, rtol=integrator["rtol"],
                    stall_fraction=integrator["stall_fraction"], method=integrator["method"],
                    analysis=analysis)
    h = res.history
    if setup.kind == "alpha":
        v_star = h["injected"] / (n_sites * integrator["stop_injected_per_site_Vc"])
    else:
        v_star = h["V_star"]
    return dict(base, v=res.v, neck=res.neck, inflated=res.v > model.critical_volume(),
                skipped=False, t=res.t, steps=res.steps, given=res.given,
                history=np.column_stack([h["t"], v_star, h["n_inflated"]]))
