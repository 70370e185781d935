"""Observations the tool makes itself, to test a calibration against a known truth.

An observed density is the mean of the truth's replicates; its std is a relative
measurement error and the replicates' own seed standard error in quadrature, at least
``floor`` of the cap. The seed part is what the data scatter by: without it, a condition
where half of the replicates blister would claim a precision its data do not have, and
no honest interval could be expected to cover the truth.
"""
import numpy as np


def observed_densities(conditions, values, full_density, relative_error=0.1, floor=0.02):
    """One observation dict per condition ((rho_rel, T_K) pairs) from the per-condition
    replicate values of :func:`blistercli.workflows.calibrate.evaluate` (densities first)
    [1/mm^2]; ``full_density`` is the cap, every defect inflated [1/mm^2]."""
    out = []
    for (rho_rel, T_K), (dens, *_) in zip(conditions, values):
        dens = np.asarray(dens, float)
        seed_se = dens.std(ddof=1) / np.sqrt(dens.size) if dens.size > 1 else 0.0
        std = max(float(np.hypot(relative_error * dens.mean(), seed_se)), floor * full_density)
        out.append({"rho_rel": float(rho_rel), "T_K": float(T_K), "density_per_mm2": float(dens.mean()),
                    "std_per_mm2": std})
    return out
