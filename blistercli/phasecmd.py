"""`blister phase-diagram`: config, run, write (HDF5 + CSV + optional PNGs)."""
import logging
from dataclasses import asdict, fields
from pathlib import Path

import numpy as np

from . import io, phase, pvtable
from .config import Field, validate
from .constants import RHO0, T_RANGE_K

log = logging.getLogger("blistercli")

_P = phase.PhaseParams()
SCHEMA = {
    "rho_rel_min": Field(float, default=0.5, low=0.05, high=20.0),
    "rho_rel_max": Field(float, default=2.3, low=0.05, high=20.0),
    "rho_points": Field(int, default=60, low=2, high=2000),
    "T_min_K": Field(float, default=305.0, low=T_RANGE_K[0], high=T_RANGE_K[1]),
    "T_max_K": Field(float, default=335.0, low=T_RANGE_K[0], high=T_RANGE_K[1]),
    "T_points": Field(int, default=61, low=2, high=2000),
    "chi_model": Field(str, default=_P.chi_model, choices=("paper", "cai-suo")),
    "elastic_prefactor": Field(str, default=_P.elastic_prefactor, choices=("flory", "paper")),
    "T_ref_K": Field(float, default=_P.T_ref_K, low=T_RANGE_K[0], high=T_RANGE_K[1]),
    "R0_m": Field(float, default=_P.R0_m, low=1e-7, high=0.1),
    "H_m": Field(float, default=_P.H_m, low=1e-9, high=0.01),
    "G0_J_per_m2": Field(float, default=_P.G0_J_per_m2, low=0.0, high=float("inf")),
    "skin_modulus_factor": Field(float, default=_P.skin_modulus_factor, low=1e-3, high=1e6),
    "gel_volume_m3": Field(float, default=_P.gel_volume_m3, low=1e-20, high=1.0),
    "reference_swelling": Field(str, default=_P.reference_swelling, choices=("per-rho", "rho0")),
    "boundary_T_K": Field(list, default=[310.0, 320.0, 330.0],
                          items=Field(float, low=T_RANGE_K[0], high=T_RANGE_K[1])),
}
PARAM_NAMES = [f.name for f in fields(phase.PhaseParams)]


def resolve(raw):
    from .errors import InputError
    cfg = validate(raw, SCHEMA)
    for lo, hi in (("rho_rel_min", "rho_rel_max"), ("T_min_K", "T_max_K")):
        if cfg[lo] >= cfg[hi]:
            raise InputError(lo, f"must be below {hi} ({cfg[lo]:g} >= {cfg[hi]:g})", "swap or widen the range")
    return cfg


def params_of(cfg):
    return phase.PhaseParams(**{k: cfg[k] for k in PARAM_NAMES})


def run(cfg, out, calibrate=False, plot=False, force=False):
    """Compute and write the phase diagram; returns (path, params, summary)."""
    out = Path(out)
    io.check_writable(out)
    curve = pvtable.load_or_build_master()
    params = params_of(cfg)
    if calibrate:
        # the lattice criterion decides whether blisters appear; R0 and V_g stay as given
        fit = ("skin_modulus_factor",)
        params, m = phase.calibrate(params, curve, fit=fit, criterion="lattice")
        log.info("calibrated: skin_modulus_factor = %.6g (worst margin %.3f%s)",
                 params.skin_modulus_factor, m.min(),
                 "" if m.min() > 0 else ": not every observation is met")
        cfg = dict(cfg, **{k: getattr(params, k) for k in fit})
    if not force and io.stamp_matches(out, cfg, "phase-diagram"):
        log.info("%s is up to date; use --force to recompute", out)
        return out, params, None
    rho_rel = np.linspace(cfg["rho_rel_min"], cfg["rho_rel_max"], cfg["rho_points"])
    T_K = np.linspace(cfg["T_min_K"], cfg["T_max_K"], cfg["T_points"])
    b, V_eq, inflated, gamma = phase.phase_grid(params, curve, rho_rel, T_K)
    R, TT = np.meshgrid(rho_rel * RHO0, T_K, indexing="ij")
    coef, rms, worst = phase.fit_eq5(R, TT, b)
    bT = np.array(cfg["boundary_T_K"])
    b_rho = phase.boundary(params, curve, bT) / RHO0
    b_rho_beta = phase.boundary(params, curve, bT, criterion="beta") / RHO0
    b_rho_lattice = phase.boundary(params, curve, bT, criterion="lattice") / RHO0
    eq6 = (coef[1] + coef[2] * bT) / (1.0 - coef[0]) / RHO0
    with io.atomic_h5(out, cfg, "phase-diagram") as f:
        g = f.create_group("grid")
        io.add_dataset(g, "rho_rel", rho_rel, "1", "rho / rho0, rho0 = 103.02 mol/m^3")
        io.add_dataset(g, "T_K", T_K, "K", "bath temperature")
        io.add_dataset(g, "beta", b, "1", "P_gc / P_c, shape [rho_rel, T_K] (Sec. 3.2)")
        io.add_dataset(g, "V_eq_star", V_eq, "1", "reached equilibrium V* = V/V_g of one blister")
        io.add_dataset(g, "gamma", gamma, "1", "min of P_g/P up to the critical volume (> 1: inflates)")
        io.add_dataset(g, "inflated", inflated.astype(float), "1", "1 where quasi-static inflation passes V_c")
        bg = f.create_group("boundary")
        io.add_dataset(bg, "T_K", bT, "K", "temperatures of the boundary points")
        io.add_dataset(bg, "rho_rel", b_rho, "1", "rho_c/rho0 where gamma = 1 (inflation boundary; nan: none)")
        io.add_dataset(bg, "rho_rel_beta", b_rho_beta, "1", "rho_c/rho0 where beta = 1 (the paper's criterion)")
        io.add_dataset(bg, "rho_rel_lattice", b_rho_lattice, "1",
                       "rho_c/rho0 where the 20 x 20 lattice's median largest defect reaches its peak")
        io.add_dataset(bg, "rho_rel_eq6", eq6, "1", "rho_c/rho0 from the eq. 5 fit (eq. 6)")
        f.attrs["beta0"], f.attrs["beta1"], f.attrs["beta2"] = coef
        f.attrs["beta0_units"], f.attrs["beta1_units"], f.attrs["beta2_units"] = "1", "mol/m^3", "mol/(m^3 K)"
        f.attrs["eq5_fit_rms"], f.attrs["eq5_fit_max_abs"] = rms, worst
        f.attrs["params"] = io.canonical_json(asdict(params))
    lines = ["T_K,rho_rel_boundary,rho_rel_beta_1,rho_rel_eq6,rho_rel_lattice"] + [
        f"{t:g},{r:.8g},{rb:.8g},{e:.8g},{rl:.8g}"
        for t, r, rb, e, rl in zip(bT, b_rho, b_rho_beta, eq6, b_rho_lattice)]
    io.write_text_atomic(out.with_suffix(".boundary.csv"), "\n".join(lines) + "\n")
    if plot:
        from . import plots
        plots.phase_figures(out, params, curve)
    summary = {"beta": coef, "rms": rms, "boundary": dict(zip(bT, b_rho)),
               "lattice_boundary": dict(zip(bT, b_rho_lattice))}
    return out, params, summary
