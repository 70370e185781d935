"""One replicate: radii drawn from its own seed, the skip rule, the integration.

A plain function of its inputs (no global state): the seed sequence, the case
setup, the lattice, the integrator, the read points and the master curve come in; a
:class:`~blistercli.store.ensemble.ReplicateResult` goes out. A rho-T replicate is
read twice in one integration: at the read point (the gel's influx below
``read.stall_fraction`` of its peak) and at the later one where it stops
(``read.late_stall_fraction``); an alpha replicate once, when its water is in.
"""
import numpy as np

from blistercli.lattice import skiprule
from blistercli.lattice.integrate import draw_radii, integrate
from blistercli.store.ensemble import History, ReplicateResult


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
        return ReplicateResult(radii, v, np.ones(n_sites), none, v, none, True, 0.0, 0, float(np.sum(v)),
                               np.nan, V_star, np.nan, V_star, History.from_array(np.zeros((1, 4))))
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
        first = {"v": res.v, "neck": res.neck, "t": res.t, "V_star": float(V_star[-1])}
    else:
        V_star = h["V_star"]
        first = res.read
    return ReplicateResult(
        radii, first["v"], first["neck"], first["v"] > crit, res.v, res.v > crit, False, res.t, res.steps,
        res.given, first["t"], first["V_star"], np.nan if alpha else res.t,
        np.nan if alpha else float(V_star[-1]), History(h["t"], V_star, h["n_inflated"], h["influx"]))
