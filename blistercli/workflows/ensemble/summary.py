"""A case's statistics from its replicates: the summary row, and n = S alpha.

Every count is read at two points of one run (docs/model.md, "Reading the count"):
the read point (rho-T: the gel's influx below ``read.stall_fraction`` of its peak,
when the shrinking of the gel stalls; alpha: the gel's water injected) and, for
rho-T cases, a later one (``read.late_stall_fraction``): the ``*_late`` columns say
how much coarsening after the stall moves the count.
"""
import numpy as np


def summarise(lattice, setup, parts):
    """A summary row (store.ensemble.SUMMARY_COLUMNS) of one case from its replicates
    (:class:`ReplicateResult`): densities per mm^2 of the lattice, rho-T cases at both
    read points, alpha cases at their one."""
    def spread(x):
        return float(x.std(ddof=1)) if len(x) > 1 else 0.0
    counts = np.array([p.inflated.sum() for p in parts], float)
    dens = counts / lattice.area_mm2
    late = np.array([p.inflated_late.sum() for p in parts], float) / lattice.area_mm2
    vols = np.concatenate([p.v[p.inflated] for p in parts]) * setup.V_c_m3 * 1e9
    rho_T = setup.kind == "rho-T"
    return {
        "case": setup.label,
        "rho_rel": setup.rho_rel if rho_T else None,
        "T_K": setup.T_K if rho_T else None,
        "alpha": None if rho_T else setup.alpha,
        "replicates": len(parts),
        "density_mean_per_mm2": float(dens.mean()),
        "density_std_per_mm2": spread(dens),
        # the seeds' spread as quantiles, and how many replicates blister at all: near the
        # boundary a case is bimodal (some replicates all-blistered, some bare), which a
        # mean and a standard deviation hide
        "density_q16_per_mm2": float(np.quantile(dens, 0.16)),
        "density_q50_per_mm2": float(np.quantile(dens, 0.50)),
        "density_q84_per_mm2": float(np.quantile(dens, 0.84)),
        "blistering_fraction": float(np.mean(counts > 0)),
        # filled by a prediction that carries a calibration's uncertainty (predict.py)
        "prediction_q16_per_mm2": None, "prediction_q50_per_mm2": None, "prediction_q84_per_mm2": None,
        "prediction_blistering_fraction": None, "prediction_parameter_sets": None,
        "density_late_mean_per_mm2": float(late.mean()) if rho_T else None,
        "density_late_std_per_mm2": spread(late) if rho_T else None,
        "read_V_star": float(np.mean([p.read_V_star for p in parts])),
        "late_V_star": float(np.mean([p.late_V_star for p in parts])) if rho_T else None,
        "mean_volume_mm3": float(vols.mean()) if vols.size else None,
        "inflated_fraction": float(counts.mean() / lattice.n_sites),
        "skipped_replicates": int(sum(bool(p.skipped) for p in parts)),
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


def fit_attrs(rows):
    """results.h5's root attributes for the alpha fit ({} without one)."""
    fit = alpha_fit(rows)
    if not fit:
        return {}
    return {"alpha_fit_S_per_mm2": fit[0], "alpha_fit_R2": fit[1], "alpha_fit_cases": fit[2]}


def pooled(densities_per_set):
    """The prediction columns of one case from its densities [1/mm^2] under each parameter
    set (a list of arrays, one per set, one value per replicate): quantiles and the
    fraction that blister over every replicate of every set together."""
    d = np.concatenate([np.asarray(x, float) for x in densities_per_set])
    return {"prediction_q16_per_mm2": float(np.quantile(d, 0.16)),
            "prediction_q50_per_mm2": float(np.quantile(d, 0.50)),
            "prediction_q84_per_mm2": float(np.quantile(d, 0.84)),
            "prediction_blistering_fraction": float(np.mean(d > 0)),
            "prediction_parameter_sets": len(densities_per_set)}
