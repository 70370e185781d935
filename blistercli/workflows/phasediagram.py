"""``blister phase-diagram``: one blister over a rho-T grid, the boundary of each
criterion and the eq. 5 fit (the file is store.phase's)."""
import logging
from pathlib import Path

import numpy as np

from blistercli.constants import RHO0
from blistercli.errors import InputError
from blistercli.physics import criteria
from blistercli.physics import single_blister as sb
from blistercli.store import curves, hdf5
from blistercli.store import phase as phase_file
from blistercli.store.atomic import check_writable

log = logging.getLogger("blistercli")
LATTICE_CURVE_POINTS = 31       # Fig. 6a's lattice line: temperatures across the map


def compute(spec, curve):
    """The :class:`~blistercli.store.phase.PhaseDiagram` of ``spec`` (a PhaseSpec)."""
    grid, model = spec.grid, spec.model
    rho_rel = np.linspace(grid.rho_rel_min, grid.rho_rel_max, grid.rho_points)
    T_K = np.linspace(grid.T_min_K, grid.T_max_K, grid.T_points)
    b, V_eq, inflated, gamma = sb.phase_grid(model, curve, rho_rel, T_K)
    R, TT = np.meshgrid(rho_rel * RHO0, T_K, indexing="ij")
    coef, rms, worst = sb.fit_eq5(R, TT, b)
    bT = np.array(grid.boundary_T_K)
    # Fig. 6a's lattice line: across the map (cheap: a root per temperature), apart from the
    # few temperatures of the table and of Figs. 5a and 6b
    curve_T = np.linspace(grid.T_min_K, grid.T_max_K, LATTICE_CURVE_POINTS)
    return phase_file.PhaseDiagram(
        rho_rel=rho_rel, T_K=T_K, beta=b, V_eq_star=V_eq, gamma=gamma, inflated=inflated.astype(float), boundary_T_K=bT,
        rho_rel_gamma=criteria.boundary(model, curve, bT) / RHO0,
        rho_rel_beta=criteria.boundary(model, curve, bT, criterion="beta") / RHO0,
        rho_rel_lattice=criteria.boundary(model, curve, bT, criterion="lattice", lattice=spec.lattice) / RHO0,
        rho_rel_eq6=(coef[1] + coef[2] * bT) / (1.0 - coef[0]) / RHO0,
        coef=tuple(float(c) for c in coef), rms=rms, worst=worst, config=spec.resolved,
        curve_T_K=curve_T, rho_rel_lattice_curve=criteria.boundary(model, curve, curve_T, criterion="lattice",
                                                                   lattice=spec.lattice) / RHO0)


def run(spec, out, force=False, curve=None, replace_other=False):
    """Compute and write the phase diagram; returns (path, diagram or None if up to date).
    A diagram of other inputs at ``out`` is refused unless ``force`` (recompute whatever is
    there) or ``replace_other`` (a folder that is the caller's own, as ``blister paper``'s)."""
    out = Path(out)
    check_writable(out)
    hdf5.check_replaceable(out, phase_file.KIND, force)
    phase_file.check_csv_replaceable(phase_file.boundary_csv(out), force)
    why = hdf5.describe_stamp(out, spec.resolved, phase_file.KIND) or phase_file.describe_damage(out, spec.grid)
    if not force and why is None:
        log.info("%s is up to date; use --force to recompute", out)
        return out, None
    if out.exists() and not force:
        if why.startswith("was made from other inputs") and not replace_other:
            # another diagram, with figures of its own beside it: replaced only when asked
            raise InputError("--out", f"{out} {why}", "choose another --out, or pass --force to replace it")
        log.warning("%s exists but %s; it is recomputed", out, why)
    d = compute(spec, curve or curves.master_curve(spec.model.skin.curve_inputs()))
    phase_file.write(out, spec.resolved, d)
    return out, d


def warn_conditions_outside(spec):
    """One warning line naming the spec's conditions that its grid leaves off Fig. 6a."""
    from blistercli.config.phase import conditions_outside
    outside = conditions_outside(spec)
    if outside:
        log.warning("%d of the conditions lie outside the grid and are not on Fig. 6a: %s; widen grid: to "
                    "draw them", len(outside), ", ".join(f"{r:g} rho0 {t:g} K" for r, t in outside))
