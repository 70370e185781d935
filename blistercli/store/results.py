"""The one owner of an ensemble's results: ``results.h5`` and ``summary.csv``, written
and read here (the runner writes, plots and the paper read).

Every count is read at two points of one run (docs/model.md, "Reading the count"):
the read point (rho-T: the gel's influx below ``read.stall_fraction`` of its peak,
when the shrinking of the gel stalls; alpha: the gel's water injected) and, for
rho-T cases, a later one (``read.late_stall_fraction``): the ``*_late`` columns say
how much coarsening after the stall moves the count.

results.h5: per case ``cases/<label>/``, one row per replicate (``volume``,
``inflated``, ``neck_radius`` at the read point, ``volume_late``, ``inflated_late``
at the later one, ``read_V_star``, ``late_V_star``, ``read_t``, ``late_t``,
``defect_radius``, ``skipped``, ``steps``, ``seed_spawn_key``), the histories of all
replicates one after another (``history`` with ``history_offsets``), the case's
statistics as attributes ``summary_<column>``; at the root the resolved config, its
hash, the seed and the package version. Every dataset has ``units`` and
``description`` attributes.
"""
import csv
import json
import logging
from pathlib import Path

import numpy as np

from blistercli.config import sections as parameters
from blistercli.store.atomic import write_text_atomic
from blistercli.store.hdf5 import add_dataset, atomic_h5

log = logging.getLogger("blistercli")

SUMMARY_COLUMNS = ["case", "rho_rel", "T_K", "alpha", "replicates", "density_mean_per_mm2",
                   "density_std_per_mm2", "density_late_mean_per_mm2", "density_late_std_per_mm2",
                   "read_V_star", "late_V_star", "mean_volume_mm3", "inflated_fraction",
                   "skipped_replicates"]


def summarise(lattice, setup, parts):
    """A summary row of one case from its replicates' results (densities per mm^2 of the
    lattice; rho-T cases at both read points, alpha cases at their one)."""
    def spread(x):
        return float(x.std(ddof=1)) if len(x) > 1 else 0.0
    counts = np.array([p["inflated"].sum() for p in parts], float)
    dens = counts / lattice.area_mm2
    late = np.array([p["inflated_late"].sum() for p in parts], float) / lattice.area_mm2
    vols = np.concatenate([p["v"][p["inflated"]] for p in parts]) * setup.V_c_m3 * 1e9
    rho_T = setup.kind == "rho-T"
    return {
        "case": setup.label,
        "rho_rel": setup.rho_rel if rho_T else None,
        "T_K": setup.T_K if rho_T else None,
        "alpha": None if rho_T else setup.alpha,
        "replicates": len(parts),
        "density_mean_per_mm2": float(dens.mean()),
        "density_std_per_mm2": spread(dens),
        "density_late_mean_per_mm2": float(late.mean()) if rho_T else None,
        "density_late_std_per_mm2": spread(late) if rho_T else None,
        "read_V_star": float(np.mean([p["read_V_star"] for p in parts])),
        "late_V_star": float(np.mean([p["late_V_star"] for p in parts])) if rho_T else None,
        "mean_volume_mm3": float(vols.mean()) if vols.size else None,
        "inflated_fraction": float(counts.mean() / lattice.n_sites),
        "skipped_replicates": int(sum(bool(p["skipped"]) for p in parts)),
    }


def alpha_fit(rows, saturation=0.8):
    """n = S alpha through the origin, over the cases before saturation.

    Cases whose inflated fraction exceeds ``saturation`` are left out (every
    site inflated: n no longer grows with alpha). Returns (S [/mm^2], R^2, used).
    """
    pts = [(r["alpha"], r["density_mean_per_mm2"]) for r in rows
           if r["alpha"] is not None and r["inflated_fraction"] <= saturation]
    if len(pts) < 2:
        return None
    a, n = np.array(pts).T
    S = float(a @ n / (a @ a))
    ss_res = float(np.sum((n - S * a) ** 2))
    ss_tot = float(np.sum((n - n.mean()) ** 2))
    return S, (1.0 - ss_res / ss_tot) if ss_tot > 0 else 1.0, len(pts)


def write_outputs(cfg, folder, setups, cfg_hash, parts_of):
    """results.h5 and summary.csv of every case; ``parts_of(c, setup)`` gives case c's
    replicate results, in replicate order. Returns the summary rows."""
    folder = Path(folder)
    lattice = parameters.lattice(cfg["lattice"])
    R0 = cfg["skin"]["R0_m"]
    rows = []
    with atomic_h5(folder / "results.h5", cfg, "ensemble") as f:
        f.attrs["config_hash"] = cfg_hash
        f.attrs["seed"] = cfg["seed"]
        for c, s in enumerate(setups):
            parts = parts_of(c, s)
            g = f.create_group(f"cases/{s.label}")
            g.attrs["kind"] = s.kind
            for key in ("rho_rel", "T_K", "alpha", "V_c_m3", "P_c_Pa", "v_c", "p_c", "k", "J_s"):
                g.attrs[key] = getattr(s, key)
            row = summarise(lattice, s, parts)
            for key, value in row.items():
                g.attrs[f"summary_{key}"] = np.nan if value is None else value
            rows.append(row)

            # one array per quantity, row r = replicate r: a few datasets per case
            def stack(key):
                return np.stack([np.asarray(p[key]) for p in parts])
            radii = stack("radii")
            add_dataset(g, "volume", stack("v") * s.V_c_m3, "m^3", "blister volumes at the read point")
            add_dataset(g, "volume_late", stack("v_late") * s.V_c_m3, "m^3",
                        "blister volumes at the later read point (alpha: the read point)")
            add_dataset(g, "defect_radius", radii * R0, "m", "defect radii")
            add_dataset(g, "neck_radius", stack("neck") * radii * R0, "m", "neck radii at the read point")
            add_dataset(g, "inflated", stack("inflated"), "1",
                        "1 where the site is past its own critical volume at the read point")
            add_dataset(g, "inflated_late", stack("inflated_late"), "1",
                        "1 where the site is past its own critical volume at the later read point")
            for key, what in (("read_V_star", "V* at the read point"), ("late_V_star", "V* at the later read point")):
                add_dataset(g, key, stack(key), "1", what + " (rho-T: water the gel lost over V_s; alpha: "
                            "injected over the gel's water)")
            for key, what in (("read_t", "time of the read point"), ("late_t", "time of the later read point")):
                add_dataset(g, key, stack(key), "tau", what + " [l V_c/(kappa P_c)]; nan: not integrated")
            add_dataset(g, "skipped", stack("skipped"), "1",
                        "1 where the skip rule answered the replicate without integrating",
                        dtype=np.int8)
            add_dataset(g, "steps", stack("steps"), "1", "accepted time steps", dtype=np.int64)
            add_dataset(g, "seed_spawn_key", [(c, r) for r in range(len(parts))], "1",
                        "SeedSequence(seed, spawn_key=(case, replicate)) drew the radii",
                        dtype=np.int64)
            offsets = np.concatenate([[0], np.cumsum([len(p["history"]) for p in parts])])
            add_dataset(g, "history", np.concatenate([p["history"] for p in parts]), "tau, 1, 1, V_c/tau",
                        "columns: time [l V_c/(kappa P_c)], V*, number inflated, the gel's total "
                        "influx; replicate r's rows are history_offsets[r]:history_offsets[r + 1]")
            add_dataset(g, "history_offsets", offsets, "1", "where each replicate's history starts",
                        dtype=np.int64)
        fit = alpha_fit(rows)
        if fit:
            f.attrs["alpha_fit_S_per_mm2"], f.attrs["alpha_fit_R2"], f.attrs["alpha_fit_cases"] = fit
            log.info("n = S alpha before saturation: S = %.4g /mm^2, R^2 = %.4f (%d cases)", *fit)
    write_summary_csv(folder / "summary.csv", rows)
    return rows


def write_summary_csv(path, rows, columns=SUMMARY_COLUMNS):
    lines = [",".join(columns)]
    for row in rows:
        lines.append(",".join("" if row[k] is None else (f"{row[k]:.10g}" if isinstance(row[k], float)
                                                          else str(row[k])) for k in columns))
    write_text_atomic(path, "\n".join(lines) + "\n")


def stored_rows(path, labels):
    """The summary rows of cases ``labels`` as :func:`write_outputs` stored them."""
    import h5py
    rows = []
    with h5py.File(path, "r") as f:
        for g in (f["cases"][label] for label in labels):
            row = {}
            for key in SUMMARY_COLUMNS:
                value = g.attrs[f"summary_{key}"]
                value = value.item() if isinstance(value, np.generic) else value
                row[key] = None if isinstance(value, float) and np.isnan(value) else value
            rows.append(row)
    return rows


def read_summary(folder):
    """summary.csv as rows of numbers (None where a column does not apply)."""
    with open(Path(folder) / "summary.csv") as fh:
        rows = list(csv.DictReader(fh))
    def value(k, v):
        if k == "case":
            return v
        if v == "":
            return None
        return int(v) if k in ("replicates", "skipped_replicates") else float(v)
    return [{k: value(k, v) for k, v in row.items()} for row in rows]


def read_cases(folder):
    """(cases, config) of a run: per case its attributes, statistics and replicates
    (volume, inflated, history, defect radius), for the figures."""
    import h5py
    cases = []
    with h5py.File(Path(folder) / "results.h5") as f:
        cfg = json.loads(f.attrs["inputs"])
        for label, g in f["cases"].items():
            vol, inflated, radius = g["volume"][()], g["inflated"][()], g["defect_radius"][()]
            hist, at = g["history"][()], g["history_offsets"][()]
            reps = [(vol[r], inflated[r], hist[at[r]:at[r + 1]], radius[r]) for r in range(len(vol))]
            cases.append({"label": label, "kind": g.attrs["kind"], "rho_rel": g.attrs["rho_rel"],
                          "T_K": g.attrs["T_K"], "alpha": g.attrs["alpha"],
                          "n": g.attrs["summary_density_mean_per_mm2"],
                          "n_sd": g.attrs["summary_density_std_per_mm2"],
                          "n_late": g.attrs["summary_density_late_mean_per_mm2"],
                          "n_late_sd": g.attrs["summary_density_late_std_per_mm2"],
                          "vol": g.attrs["summary_mean_volume_mm3"], "reps": reps})
    return cases, cfg
