"""The single-blister phase diagram: what ``blister phase-diagram`` computes and writes.

Config: a ``grid`` section (the rho-T ranges, the boundary temperatures) and the
shared ``skin``, ``gel`` and ``lattice`` sections (docs/glossary.md; the lattice
sets the largest-defect criterion). Outputs: HDF5 (``/grid``, ``/boundary``, the
eq. 5 coefficients as root attributes), a CSV of the boundary and, with
``plot``, PNG analogues of Figs. 5a and 6a-c.
"""
import logging
from pathlib import Path

import numpy as np

from blistercli.config import sections as parameters
from blistercli.constants import RHO0, T_RANGE_K
from blistercli.errors import InputError
from blistercli.store import hdf5
from blistercli.store.atomic import check_writable, write_text_atomic
from blistercli.config.schema import Field, validate

log = logging.getLogger("blistercli")

KIND = "phase-diagram"
GRID = {
    "rho_rel_min": Field(float, default=0.5, low=0.05, high=20.0, unit="1"),
    "rho_rel_max": Field(float, default=2.3, low=0.05, high=20.0, unit="1"),
    "rho_points": Field(int, default=60, low=2, high=2000),
    "T_min_K": Field(float, default=305.0, low=T_RANGE_K[0], high=T_RANGE_K[1], unit="K"),
    "T_max_K": Field(float, default=335.0, low=T_RANGE_K[0], high=T_RANGE_K[1], unit="K"),
    "T_points": Field(int, default=61, low=2, high=2000),
    "boundary_T_K": Field(list, default=[310.0, 320.0, 330.0],
                          items=Field(float, low=T_RANGE_K[0], high=T_RANGE_K[1], unit="K")),
}
SCHEMA = {"grid": Field(dict, items=GRID), "skin": parameters.section_fields("skin"),
          "gel": parameters.section_fields("gel"), "lattice": parameters.section_fields("lattice"),
          "specimen": parameters.section_fields("specimen")}
MOVED = dict({k: f"grid.{k}" for k in GRID},
             **{k: f"gel.{k}" for k in ("chi_model", "elastic_prefactor", "T_ref_K", "reference_swelling")},
             **{k: f"skin.{k}" for k in ("R0_m", "H_m", "G0_J_per_m2")},
             skin_modulus_factor="skin.modulus_factor", gel_volume_m3="gel.volume_per_site_m3")


def resolve(raw):
    cfg = parameters.resolve_geometry(validate(raw, SCHEMA, moved=MOVED))
    g = cfg["grid"]
    for lo, hi in (("rho_rel_min", "rho_rel_max"), ("T_min_K", "T_max_K")):
        if g[lo] >= g[hi]:
            raise InputError(f"grid.{lo}", f"must be below grid.{hi} ({g[lo]:g} >= {g[hi]:g})",
                             "swap or widen the range")
    return cfg


def compute(model, lattice, grid, curve):
    """The phase diagram of ``model`` (a :class:`BlisterModel`) on ``grid`` (a resolved
    grid section): a dict of arrays and the eq. 5 fit."""
    from blistercli.physics import single_blister as sb
    rho_rel = np.linspace(grid["rho_rel_min"], grid["rho_rel_max"], grid["rho_points"])
    T_K = np.linspace(grid["T_min_K"], grid["T_max_K"], grid["T_points"])
    b, V_eq, inflated, gamma = sb.phase_grid(model, curve, rho_rel, T_K)
    R, TT = np.meshgrid(rho_rel * RHO0, T_K, indexing="ij")
    coef, rms, worst = sb.fit_eq5(R, TT, b)
    bT = np.array(grid["boundary_T_K"])
    return {"rho_rel": rho_rel, "T_K": T_K, "beta": b, "V_eq_star": V_eq, "inflated": inflated,
            "gamma": gamma, "coef": coef, "rms": rms, "worst": worst, "boundary_T_K": bT,
            "rho_rel_gamma": sb.boundary(model, curve, bT) / RHO0,
            "rho_rel_beta": sb.boundary(model, curve, bT, criterion="beta") / RHO0,
            "rho_rel_lattice": sb.boundary(model, curve, bT, criterion="lattice", lattice=lattice) / RHO0,
            "rho_rel_eq6": (coef[1] + coef[2] * bT) / (1.0 - coef[0]) / RHO0}


def run(cfg, out, plot=False, force=False):
    """Compute and write the phase diagram; returns (path, result or None if up to date)."""
    from blistercli.physics import master
    out = Path(out)
    check_writable(out)
    curve = master.load_or_build()
    if not force and hdf5.stamp_matches(out, cfg, KIND):
        log.info("%s is up to date; use --force to recompute", out)
        return out, None
    r = compute(parameters.blister_model(cfg), parameters.lattice(cfg["lattice"]), cfg["grid"], curve)
    write(out, cfg, r)
    if plot:
        from blistercli.viz import figures as plots
        plots.phase_figures(out)
    return out, r


def write(out, cfg, r):
    with hdf5.atomic_h5(out, cfg, KIND) as f:
        g = f.create_group("grid")
        hdf5.add_dataset(g, "rho_rel", r["rho_rel"], "1", "rho / rho0, rho0 = 103.02 mol/m^3")
        hdf5.add_dataset(g, "T_K", r["T_K"], "K", "bath temperature")
        hdf5.add_dataset(g, "beta", r["beta"], "1", "P_gc / P_c, shape [rho_rel, T_K] (Sec. 3.2)")
        hdf5.add_dataset(g, "V_eq_star", r["V_eq_star"], "1", "reached equilibrium V* = V/V_g of one blister")
        hdf5.add_dataset(g, "gamma", r["gamma"], "1", "min of P_g/P up to the critical volume (> 1: inflates)")
        hdf5.add_dataset(g, "inflated", r["inflated"].astype(float), "1",
                         "1 where quasi-static inflation passes V_c")
        bg = f.create_group("boundary")
        hdf5.add_dataset(bg, "T_K", r["boundary_T_K"], "K", "temperatures of the boundary points")
        hdf5.add_dataset(bg, "rho_rel", r["rho_rel_gamma"], "1",
                         "rho_c/rho0 where gamma = 1 (one blister inflates; nan: no crossing)")
        hdf5.add_dataset(bg, "rho_rel_beta", r["rho_rel_beta"], "1", "rho_c/rho0 where beta = 1 (the paper's criterion)")
        hdf5.add_dataset(bg, "rho_rel_lattice", r["rho_rel_lattice"], "1",
                         "rho_c/rho0 where the lattice's median largest defect reaches its peak")
        hdf5.add_dataset(bg, "rho_rel_eq6", r["rho_rel_eq6"], "1", "rho_c/rho0 from the eq. 5 fit (eq. 6)")
        f.attrs["beta0"], f.attrs["beta1"], f.attrs["beta2"] = r["coef"]
        f.attrs["beta0_units"], f.attrs["beta1_units"], f.attrs["beta2_units"] = "1", "mol/m^3", "mol/(m^3 K)"
        f.attrs["eq5_fit_rms"], f.attrs["eq5_fit_max_abs"] = r["rms"], r["worst"]
    lines = ["T_K,rho_rel_boundary,rho_rel_beta_1,rho_rel_eq6,rho_rel_lattice"] + [
        f"{t:g},{a:.8g},{b:.8g},{e:.8g},{c:.8g}" for t, a, b, e, c in zip(
            r["boundary_T_K"], r["rho_rel_gamma"], r["rho_rel_beta"], r["rho_rel_eq6"], r["rho_rel_lattice"])]
    write_text_atomic(out.with_suffix(".boundary.csv"), "\n".join(lines) + "\n")


def read_config(path):
    """The resolved config a phase-diagram file was made from."""
    import json

    import h5py
    with h5py.File(path) as f:
        return json.loads(f.attrs["inputs"])
