"""Delamination of the skin at the neck when G reaches G0 (eq. 4, Fig. 4).

Work in units of the *initial* defect radius R0: v0 = V/R0^3,
p0 = P R0/(mu H), neck ratio n = R/R0 >= 1. For a neck of radius R the state is
on the master curve at v0/n^3 (NOTES note 4), so

    p0 = p_master(v0 / n^3) / n.

The neck does not move while g = G/(mu H) < g0. Once g reaches g0 at
v_d = master-curve volume where g(v_d) = g0, the neck grows keeping g = g0,
i.e. v0/n^3 = v_d: the shape is frozen, R grows like V^(1/3) and P falls like
V^(-1/3). Growth is irreversible (NOTES note 9): n never decreases, so a
deflating blister follows the curve of its larger neck.
"""
import numpy as np
from scipy.optimize import brentq

from .errors import InputError


def onset_volume(curve, g0):
    """Master-curve volume v_d where g first reaches ``g0`` (inf if it never does).

    ``g0`` = G0 / (mu H) [-]. g increases monotonically along the fixed-neck
    curve and saturates near 2.4 at large inflation.
    """
    if not np.isfinite(g0):
        return np.inf
    if g0 < 0:
        raise InputError("G0", f"must be >= 0, got {g0}", "give a non-negative adhesion energy")
    if g0 <= curve.g[0]:
        # g ~ v^4 at small v; no adhesion at all (g0 = 0) peels at once: a tiny positive
        # onset keeps the neck growth law finite
        return float(curve.v[0] * max(g0 / curve.g[0], 1e-40) ** 0.25)
    if g0 >= curve.g[-1]:
        return np.inf
    i = int(np.searchsorted(curve.g, g0))
    return float(brentq(lambda v: float(curve.energy_release_rate(v)) - g0,
                        curve.v[i - 1], curve.v[i], xtol=1e-14, rtol=1e-13))


def neck_ratio(v0, v_d, previous=1.0):
    """Neck radius R/R0 after reaching volume v0 = V/R0^3 (irreversible)."""
    grown = np.cbrt(np.maximum(v0, 0.0) / v_d) if np.isfinite(v_d) else 1.0
    return np.maximum(np.maximum(previous, 1.0), grown)


def pressure(curve, v0, neck):
    """p0 = P R0/(mu H) at v0 = V/R0^3 for a neck ratio ``neck`` = R/R0."""
    return curve.pressure(v0 / neck**3) / neck


def pressure_slope(curve, v0, neck):
    """d p0 / d v0 at fixed neck."""
    return curve.pressure_slope(v0 / neck**3) / neck**4


def loading_curve(curve, v0, g0):
    """P-V curve of a blister inflated monotonically from zero, with delamination.

    Returns ``(p0, neck)`` arrays for the volumes ``v0`` [V/R0^3].
    """
    v0 = np.asarray(v0, float)
    v_d = onset_volume(curve, g0)
    n = neck_ratio(v0, v_d)
    return pressure(curve, v0, n), n


def critical_point(curve, g0):
    """(v_c, p_c): the peak of the delaminating curve (NOTES note 11).

    With early delamination (v_d below the fixed-neck maximum) the pressure
    peaks at the onset; otherwise at the fixed-neck maximum.
    """
    v_d = onset_volume(curve, g0)
    if v_d < curve.v_at_max:
        return v_d, float(curve.pressure(v_d))
    return curve.v_at_max, curve.p_max
