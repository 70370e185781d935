"""A case's statistics from its replicates: the summary row, and n = S alpha.

Every rho-T count is read at two points of one run (docs/model.md, "Reading the
count"): when the shrinking of the gel stalls (its influx below ``read.stall_fraction``
of its peak; the ``density_stall_*`` columns) and at the end state, where the count no
longer changes (the ``density_late_*`` columns; ``settled_fraction`` says how many
replicates reached one). The ``density_*`` columns give the one ``read.at`` names
(default the end state). An alpha case is read once, when the gel's water is in.
"""
from typing import NamedTuple

import numpy as np


def summarise(lattice, setup, parts, curve=None):
    """A summary row (store.ensemble.SUMMARY_COLUMNS) of one case from its replicates
    (:class:`ReplicateResult`): densities per mm^2 of the lattice, rho-T cases at both
    read points, alpha cases at their one; with the master ``curve``, the case's physical
    magnitudes (:mod:`.magnitudes`)."""
    from blistercli.workflows.ensemble.magnitudes import COLUMNS, case_magnitudes
    def spread(x):
        return float(x.std(ddof=1)) if len(x) > 1 else 0.0
    counts = np.array([p.inflated.sum() for p in parts], float)
    dens = counts / lattice.area_mm2
    late = np.array([p.inflated_late.sum() for p in parts], float) / lattice.area_mm2
    stall = np.array([p.stall_count for p in parts], float) / lattice.area_mm2
    integrated = [p for p in parts if not p.skipped]
    ratio = [p.late_t / p.stall_t for p in integrated if p.stall_t > 0]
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
        "density_stall_mean_per_mm2": float(stall.mean()) if rho_T else None,
        "density_stall_std_per_mm2": spread(stall) if rho_T else None,
        "settled_fraction": float(np.mean([bool(p.settled) for p in parts])) if rho_T else None,
        "end_over_stall_time": float(np.median(ratio)) if rho_T and ratio else None,
        "read_V_star": float(np.mean([p.read_V_star for p in parts])),
        "late_V_star": float(np.mean([p.late_V_star for p in parts])) if rho_T else None,
        "mean_volume_mm3": float(vols.mean()) if vols.size else None,
        "inflated_fraction": float(counts.mean() / lattice.n_sites),
        "skipped_replicates": int(sum(bool(p.skipped) for p in parts)),
        **(case_magnitudes(setup, parts, curve, lattice) if curve is not None else dict.fromkeys(COLUMNS)),
    }


class AlphaFit(NamedTuple):
    """n(alpha) over the cases used: n = S alpha through the origin (eq. 10), beside a power
    law n = A alpha^p, each with its chi^2 per degree of freedom against the seed standard
    errors (nan where a case has no seed spread to weigh it by)."""

    S_per_mm2: float
    R2: float
    cases: int
    alpha_min: float
    alpha_max: float
    line_chi2_per_dof: float
    exponent: float
    exponent_se: float
    power_chi2_per_dof: float
    saturation: float           # cases with a larger inflated fraction were left out


def alpha_fit(rows, saturation=0.8, alpha_max=None):
    """n(alpha) fitted over the cases before saturation (and up to ``alpha_max``).

    Cases whose inflated fraction exceeds ``saturation`` are left out (every site
    inflated: n no longer grows with alpha). S depends on the range fitted when n(alpha)
    is not linear, so the range and the power law's exponent come with it. Returns an
    :class:`AlphaFit`, or None with fewer than two cases.
    """
    pts = [(r["alpha"], r["density_mean_per_mm2"], r["density_std_per_mm2"] / np.sqrt(max(r["replicates"], 1)))
           for r in rows if r["alpha"] is not None and r["inflated_fraction"] <= saturation
           and (alpha_max is None or r["alpha"] <= alpha_max * (1 + 1e-12))]
    if len(pts) < 2:
        return None
    a, n, se = np.array(pts).T
    S = float(a @ n / (a @ a))
    ss_res = float(np.sum((n - S * a) ** 2))
    ss_tot = float(np.sum((n - n.mean()) ** 2))
    R2 = (1.0 - ss_res / ss_tot) if ss_tot > 0 else 1.0
    weighed = bool(np.all(se > 0))
    line = float(np.sum(((n - S * a) / se) ** 2) / (len(a) - 1)) if weighed else np.nan
    p, p_se, power = np.nan, np.nan, np.nan
    if np.all(n > 0) and len(a) >= 3:
        # log-log least squares, weighted by the seed standard error of log n
        w = (n / se) ** 2 if weighed else np.ones_like(n)
        X = np.stack([np.ones_like(a), np.log(a)], axis=1)
        cov = np.linalg.inv(X.T @ (X * w[:, None]))
        coef = cov @ (X.T @ (w * np.log(n)))
        p = float(coef[1])
        if weighed:
            fit = np.exp(X @ coef)
            power = float(np.sum(((n - fit) / se) ** 2) / (len(a) - 2))
            p_se = float(np.sqrt(cov[1, 1] * max(power, 1.0)))
    return AlphaFit(S_per_mm2=S, R2=R2, cases=len(pts), alpha_min=float(a.min()), alpha_max=float(a.max()),
                    line_chi2_per_dof=line, exponent=p, exponent_se=p_se, power_chi2_per_dof=power,
                    saturation=saturation)


def describe_alpha_fit(fit):
    """One sentence: S over its range, and the power law beside it."""
    text = (f"n = S alpha over alpha {fit.alpha_min:g}-{fit.alpha_max:g} ({fit.cases} cases with at most "
            f"{100 * fit.saturation:.0f} % of sites inflated): S = {fit.S_per_mm2:.4g} /mm^2, R^2 = {fit.R2:.3f}")
    if np.isfinite(fit.line_chi2_per_dof):
        text += f", chi^2/dof = {fit.line_chi2_per_dof:.3g} against the seeds' standard errors"
    if np.isfinite(fit.exponent):
        text += f"; n ~ alpha^p with p = {fit.exponent:.3f}"
        if np.isfinite(fit.exponent_se):
            text += f" +- {fit.exponent_se:.3f} (chi^2/dof = {fit.power_chi2_per_dof:.3g})"
    return text


def fit_attrs(rows):
    """results.h5's root attributes for the alpha fit ({} without one)."""
    fit = alpha_fit(rows)
    if not fit:
        return {}
    return {f"alpha_fit_{k}": v for k, v in fit._asdict().items()}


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


def describe_run(spec):
    """What a figure of an ensemble run should say about it, in one line."""
    law = spec.model.skin.describe()
    return (f"{spec.lattice.sites} x {spec.lattice.sites} patch at l = {spec.lattice.spacing_m * 1e3:.3g} mm, "
            f"{spec.replicates} replicates per case, {law}, l/l_c = {spec.l_over_lc:g}")
