"""Phase-diagram files: the one owner of what ``blister phase-diagram`` writes.

HDF5: ``/grid`` (rho_rel, T_K, beta, gamma, V_eq_star, inflated), ``/boundary``
(T_K and rho_c/rho0 of each criterion), ``/lattice_boundary`` (the lattice criterion's
across the map's temperatures), the eq. 5 coefficients as root attributes,
the stamp and the resolved config; beside it a CSV of the boundary.
"""
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from blistercli.store import hdf5
from blistercli.store.atomic import write_text_atomic

KIND = "phase-diagram"
GRID = {"rho_rel": ("1", "rho / rho0, rho0 = 103.02 mol/m^3"),
        "T_K": ("K", "bath temperature"),
        "beta": ("1", "P_gc / P_c, shape [rho_rel, T_K] (Sec. 3.2)"),
        "V_eq_star": ("1", "reached equilibrium V* = V/V_g of one blister"),
        "gamma": ("1", "min of P_g/P up to the critical volume (> 1: inflates)"),
        "inflated": ("1", "1 where quasi-static inflation passes V_c")}
BOUNDARY = {"T_K": ("K", "temperatures of the boundary points"),
            "rho_rel_gamma": ("1", "rho_c/rho0 where gamma = 1 (one blister inflates; nan: no crossing)"),
            "rho_rel_beta": ("1", "rho_c/rho0 where beta = 1 (the paper's criterion)"),
            "rho_rel_lattice": ("1", "rho_c/rho0 where the lattice's median largest defect reaches its peak"),
            "rho_rel_eq6": ("1", "rho_c/rho0 from the eq. 5 fit (eq. 6)")}
# the boundary's gamma column is stored as /boundary/rho_rel (the criterion that decides)
_STORED = {"rho_rel_gamma": "rho_rel"}


@dataclass(frozen=True, kw_only=True)
class PhaseDiagram:
    """A phase diagram: the grid's arrays [rho_rel x T_K], the boundary per temperature,
    the eq. 5 fit beta = beta0 + beta1/rho + beta2 T/rho, and the config it came from."""

    rho_rel: np.ndarray
    T_K: np.ndarray
    beta: np.ndarray
    V_eq_star: np.ndarray
    gamma: np.ndarray
    inflated: np.ndarray
    boundary_T_K: np.ndarray
    rho_rel_gamma: np.ndarray
    rho_rel_beta: np.ndarray
    rho_rel_lattice: np.ndarray
    rho_rel_eq6: np.ndarray
    coef: tuple             # beta0 [-], beta1 [mol/m^3], beta2 [mol/(m^3 K)]
    rms: float
    worst: float
    config: dict = None
    # the lattice boundary across the map's temperatures, Fig. 6a's line (None: a file of 0.12
    # or before, which has it at boundary_T_K only)
    curve_T_K: np.ndarray = None
    rho_rel_lattice_curve: np.ndarray = None


def write(path, resolved, d):
    """``d`` (a :class:`PhaseDiagram`) to ``path`` and its boundary CSV, atomically."""
    path = Path(path)
    with hdf5.atomic_h5(path, resolved, KIND) as f:
        g = f.create_group("grid")
        for key, (units, what) in GRID.items():
            hdf5.add_dataset(g, key, np.asarray(getattr(d, key), float), units, what)
        bg = f.create_group("boundary")
        for key, (units, what) in BOUNDARY.items():
            value = d.boundary_T_K if key == "T_K" else getattr(d, key)
            hdf5.add_dataset(bg, _STORED.get(key, key), value, units, what)
        if d.curve_T_K is not None:
            cg = f.create_group("lattice_boundary")
            hdf5.add_dataset(cg, "T_K", np.asarray(d.curve_T_K, float), "K",
                             "temperatures across the map where the lattice boundary is solved for (Fig. 6a)")
            hdf5.add_dataset(cg, "rho_rel", np.asarray(d.rho_rel_lattice_curve, float), "1",
                             "rho_c/rho0 where the lattice's median largest defect reaches its peak (nan: none)")
        f.attrs["beta0"], f.attrs["beta1"], f.attrs["beta2"] = d.coef
        f.attrs["beta0_units"], f.attrs["beta1_units"], f.attrs["beta2_units"] = "1", "mol/m^3", "mol/(m^3 K)"
        f.attrs["eq5_fit_rms"], f.attrs["eq5_fit_max_abs"] = d.rms, d.worst
    lines = [CSV_HEADER] + [
        f"{t:g},{a:.8g},{b:.8g},{e:.8g},{c:.8g}" for t, a, b, e, c in zip(
            d.boundary_T_K, d.rho_rel_gamma, d.rho_rel_beta, d.rho_rel_eq6, d.rho_rel_lattice)]
    write_text_atomic(boundary_csv(path), "\n".join(lines) + "\n")


CSV_HEADER = "T_K,rho_rel_boundary,rho_rel_beta_1,rho_rel_eq6,rho_rel_lattice"


def boundary_csv(path):
    return Path(path).with_suffix(".boundary.csv")


def check_csv_replaceable(path, force=False):
    """Refuse to replace a boundary CSV that is not one this tool wrote (its header)."""
    from blistercli.errors import InputError
    path = Path(path)
    if force or not path.exists():
        return
    try:
        ours = path.read_text(errors="replace").startswith(CSV_HEADER)
    except OSError:
        ours = False
    if not ours:
        raise InputError("--out", f"{path} exists and is not a boundary table blistercli wrote",
                         "choose another --out, or pass --force to replace it")


def read(path):
    """The :class:`PhaseDiagram` at ``path`` (KeyError names what is missing)."""
    import h5py
    with h5py.File(path, "r") as f:
        grid = {k: f[f"grid/{k}"][()] for k in GRID}
        bnd = {k: f[f"boundary/{_STORED.get(k, k)}"][()] for k in BOUNDARY}
        curve = ({"curve_T_K": f["lattice_boundary/T_K"][()], "rho_rel_lattice_curve": f["lattice_boundary/rho_rel"][()]}
                 if "lattice_boundary" in f else {})
        return PhaseDiagram(**grid, boundary_T_K=bnd.pop("T_K"), **bnd, **curve,
                            coef=tuple(float(f.attrs[k]) for k in ("beta0", "beta1", "beta2")),
                            rms=float(f.attrs["eq5_fit_rms"]), worst=float(f.attrs["eq5_fit_max_abs"]),
                            config=json.loads(f.attrs["inputs"]))


def describe_damage(path, grid):
    """None if the diagram at ``path`` reads whole on ``grid`` (a config.phase.Grid) and its
    boundary CSV is there; else what is wrong."""
    try:
        d = read(path)
    except (KeyError, ValueError, OSError) as exc:
        return f"is damaged ({exc})"
    shape = (grid.rho_points, grid.T_points)
    for name in ("beta", "V_eq_star", "gamma", "inflated"):
        if getattr(d, name).shape != shape:
            return f"has grid/{name} of shape {getattr(d, name).shape}, not {shape}"
    if not boundary_csv(path).exists():
        return "has no boundary CSV beside it"
    return None
